//! Counter-based randomness for sweeps: every sample is a pure function of (seed, axis, design
//! index), so a design's values do not depend on the thread, the shard or the chunk that computes
//! it. That is what makes shards union to the whole and a resumed sweep equal an uninterrupted one.

/// SplitMix64's output function: a bijective 64-bit mixer with full avalanche.
#[inline(always)]
pub fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

/// The key of one stream of a seed; distinct streams give independent sequences.
pub fn stream_key(seed: u64, stream: u64) -> u64 {
    mix(seed ^ mix(stream))
}

/// Output `index` of the SplitMix64 generator seeded with `key`: random access into the stream.
#[inline(always)]
pub fn hash(key: u64, index: u64) -> u64 {
    mix(key.wrapping_add(index.wrapping_mul(GOLDEN)))
}

/// A uniform number in [0, 1) with 53 random bits: output `index` of stream `key`.
#[inline(always)]
pub fn unit(key: u64, index: u64) -> f64 {
    (hash(key, index) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A keyed permutation of 0..n, evaluated one element at a time in constant memory: a balanced
/// Feistel network over the smallest power-of-four domain that holds n, cycle-walked back into
/// 0..n. A Feistel network is a bijection whatever its round function, and cycle walking keeps
/// it one on the subset, so every stratum of a Latin hypercube is used exactly once.
#[derive(Debug, Clone, Copy)]
pub struct Permutation {
    n: u64,
    half_bits: u32,
    round_keys: [u64; ROUNDS],
}

const ROUNDS: usize = 4;

impl Permutation {
    pub fn new(n: u64, key: u64) -> Self {
        let mut half_bits = 1;
        while half_bits < 32 && (1u64 << (2 * half_bits)) < n {
            half_bits += 1;
        }
        Self {
            n,
            half_bits,
            round_keys: std::array::from_fn(|r| stream_key(key, r as u64)),
        }
    }

    #[inline(always)]
    fn feistel(&self, x: u64) -> u64 {
        let mask = (1u64 << self.half_bits) - 1;
        let (mut left, mut right) = (x >> self.half_bits, x & mask);
        for key in self.round_keys {
            let f = hash(key, right) & mask;
            (left, right) = (right, left ^ f);
        }
        (left << self.half_bits) | right
    }

    /// π(i) for i < n.
    pub fn apply(&self, i: u64) -> u64 {
        let mut x = self.feistel(i);
        while x >= self.n {
            x = self.feistel(x);
        }
        x
    }

    /// π(first + j) into `out[j]`, the values of `apply`. The first Feistel pass over the whole
    /// block has no dependence from one index to the next, so it runs several indices per SIMD
    /// register; the indices that cycle-walk are gathered into `walk` and passed through the
    /// network together again, until every one has landed in 0..n.
    pub fn apply_block(&self, first: u64, out: &mut [u64], walk: &mut Walk) {
        for (j, x) in out.iter_mut().enumerate() {
            *x = first + j as u64;
        }
        wide(Feistel {
            permutation: self,
            values: out,
        });
        // Whether an index walks on is a coin toss: the gathering writes every index and
        // advances past the walking ones only, without a branch to mispredict.
        walk.values.resize(out.len(), 0);
        walk.at.resize(out.len(), 0);
        let mut kept = 0;
        for (j, x) in out.iter().enumerate() {
            walk.values[kept] = *x;
            walk.at[kept] = j;
            kept += usize::from(*x >= self.n);
        }
        walk.values.truncate(kept);
        walk.at.truncate(kept);
        while !walk.values.is_empty() {
            wide(Feistel {
                permutation: self,
                values: &mut walk.values,
            });
            // A value still outside 0..n is overwritten by a later pass.
            let mut kept = 0;
            for i in 0..walk.values.len() {
                let (x, j) = (walk.values[i], walk.at[i]);
                out[j] = x;
                walk.values[kept] = x;
                walk.at[kept] = j;
                kept += usize::from(x >= self.n);
            }
            walk.values.truncate(kept);
            walk.at.truncate(kept);
        }
    }
}

/// Scratch space of [`Permutation::apply_block`]: the indices still cycle-walking.
#[derive(Debug, Default)]
pub struct Walk {
    values: Vec<u64>,
    at: Vec<usize>,
}

/// Outputs `first..first + out.len()` of stream `key` as [`unit`]s, several per SIMD register.
pub fn units(key: u64, first: u64, out: &mut [f64]) {
    wide(Units { key, first, out });
}

/// A loop over a block that [`wide`] compiles for the widest integer SIMD.
trait Wide {
    /// Must be `#[inline(always)]`, so that its body is compiled with the caller's features.
    fn run(self);
}

/// One Feistel pass over every value in place.
struct Feistel<'a> {
    permutation: &'a Permutation,
    values: &'a mut [u64],
}

impl Wide for Feistel<'_> {
    #[inline(always)]
    fn run(self) {
        for x in self.values.iter_mut() {
            *x = self.permutation.feistel(*x);
        }
    }
}

struct Units<'a> {
    key: u64,
    first: u64,
    out: &'a mut [f64],
}

impl Wide for Units<'_> {
    #[inline(always)]
    fn run(self) {
        for (j, u) in self.out.iter_mut().enumerate() {
            *u = unit(self.key, self.first + j as u64);
        }
    }
}

/// Runs `job` compiled for AVX-512 (F and DQ: 64-bit multiplies and u64 → f64 conversions in
/// 8-lane registers) when the CPU has it, else for baseline x86-64. Integer arithmetic is exact,
/// so both give the same values.
#[inline(always)]
fn wide(job: impl Wide) {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx512f") && std::is_x86_feature_detected!("avx512dq") {
        // SAFETY: `wide_avx512` requires only that the CPU supports AVX-512F and AVX-512DQ,
        // both just detected on the CPU this code runs on.
        unsafe { wide_avx512(job) };
        return;
    }
    job.run();
}

/// [`Wide::run`] inlined into a function compiled with AVX-512F and DQ.
///
/// # Safety
/// The CPU must support AVX-512F and AVX-512DQ. Nothing else is required: the job is safe code.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq")]
unsafe fn wide_avx512(job: impl Wide) {
    job.run();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn permutation_is_a_bijection_for_awkward_sizes() {
        for n in [1u64, 2, 3, 5, 17, 64, 65, 1000] {
            let p = Permutation::new(n, 42);
            let mut seen = vec![false; n as usize];
            for i in 0..n {
                let j = p.apply(i) as usize;
                assert!(!seen[j], "n = {n}: {j} hit twice");
                seen[j] = true;
            }
        }
    }

    #[test]
    fn a_block_is_the_permutation_element_by_element() {
        let p = Permutation::new(1000, 3);
        let mut block = vec![0; 300];
        p.apply_block(650, &mut block, &mut Walk::default());
        for (j, x) in block.iter().enumerate() {
            assert_eq!(*x, p.apply(650 + j as u64));
        }
    }

    #[test]
    fn a_block_of_units_is_the_stream_element_by_element() {
        let key = stream_key(11, 3);
        let mut block = vec![0.0; 77];
        units(key, 1_000_003, &mut block);
        for (j, u) in block.iter().enumerate() {
            assert_eq!(u.to_bits(), unit(key, 1_000_003 + j as u64).to_bits());
        }
    }

    #[test]
    fn units_are_in_the_half_open_interval_and_spread() {
        let key = stream_key(7, 0);
        let values: Vec<f64> = (0..10_000).map(|i| unit(key, i)).collect();
        assert!(values.iter().all(|u| (0.0..1.0).contains(u)));
        let mean = values.iter().sum::<f64>() / values.len() as f64;
        assert!((mean - 0.5).abs() < 0.02, "mean {mean}");
    }
}
