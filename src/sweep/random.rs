//! Counter-based randomness for sweeps: every sample is a pure function of (seed, axis, design
//! index), so a design's values do not depend on the thread, the shard or the chunk that computes
//! it. That is what makes shards union to the whole and a resumed sweep equal an uninterrupted one.

use std::sync::Arc;

use crate::sweep::wide::{Wide, wide};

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
#[derive(Debug, Clone)]
pub struct Permutation {
    n: u64,
    half_bits: u32,
    round_keys: [u64; ROUNDS],
    /// The round functions tabulated, `[round][right]`, when a half has at most
    /// [`TABLE_HALF_BITS`] bits: a block then looks each round up instead of hashing it.
    rounds: Option<Arc<[[u16; TABLE_LEN]; ROUNDS]>>,
}

const ROUNDS: usize = 4;

/// Halves up to 12 bits (up to 2²⁴ strata): four tables of 4096 entries, 32 KiB, stay in L1.
const TABLE_HALF_BITS: u32 = 12;
const TABLE_LEN: usize = 1 << TABLE_HALF_BITS;

impl Permutation {
    pub fn new(n: u64, key: u64) -> Self {
        let mut half_bits = 1;
        while half_bits < 32 && (1u64 << (2 * half_bits)) < n {
            half_bits += 1;
        }
        let round_keys = std::array::from_fn(|r| stream_key(key, r as u64));
        let mask = (1u64 << half_bits) - 1;
        let rounds =
            (half_bits <= TABLE_HALF_BITS).then(|| {
                Arc::new(round_keys.map(|key| {
                    std::array::from_fn(|right| (hash(key, right as u64) & mask) as u16)
                }))
            });
        Self {
            n,
            half_bits,
            round_keys,
            rounds,
        }
    }

    /// [`Permutation::feistel`] by the tabulated rounds. Four rounds of (l, r) → (r, l ⊕ F(r))
    /// are l ⊕= F₁(r), r ⊕= F₂(l), l ⊕= F₃(r), r ⊕= F₄(l): no swaps, and the designs of a block
    /// are independent, so the look-ups of many overlap.
    fn feistel_tabulated(&self, rounds: &[[u16; TABLE_LEN]; ROUNDS], values: &mut [u64]) {
        let h = self.half_bits;
        let mask = (1u64 << h) - 1;
        // Every index is below 2^h ≤ TABLE_LEN; the mask lets the compiler see it.
        let f = |table: &[u16; TABLE_LEN], i: u64| u64::from(table[i as usize & (TABLE_LEN - 1)]);
        let [f1, f2, f3, f4] = rounds;
        for x in values.iter_mut() {
            let (mut left, mut right) = (*x >> h, *x & mask);
            left ^= f(f1, right);
            right ^= f(f2, left);
            left ^= f(f3, right);
            right ^= f(f4, left);
            *x = (left << h) | right;
        }
    }

    /// One Feistel pass over every value of a block, tabulated or hashed.
    fn feistel_block(&self, values: &mut [u64]) {
        match &self.rounds {
            Some(rounds) => self.feistel_tabulated(rounds, values),
            None => wide(Feistel {
                permutation: self,
                values,
            }),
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
    /// block has no dependence from one index to the next, so the look-ups of many indices
    /// overlap (or, without tables, several run per SIMD register); the indices that cycle-walk are gathered into `walk` and passed through the
    /// network together again, until every one has landed in 0..n.
    pub fn apply_block(&self, first: u64, out: &mut [u64], walk: &mut Walk) {
        for (j, x) in out.iter_mut().enumerate() {
            *x = first + j as u64;
        }
        self.feistel_block(out);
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
            self.feistel_block(&mut walk.values);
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

    /// Blocks of a permutation small enough for tables and of one too large for them, against
    /// the hashed rounds of `apply`.
    #[test]
    fn tabulated_and_hashed_rounds_agree() {
        for n in [5u64, 3000, (1 << 24) - 7, (1 << 24) + 1] {
            let p = Permutation::new(n, 77);
            assert_eq!(p.rounds.is_some(), n <= 1 << 24, "n = {n}");
            let first = n / 3;
            let mut block = vec![0; 200.min(n - first) as usize];
            p.apply_block(first, &mut block, &mut Walk::default());
            for (j, x) in block.iter().enumerate() {
                let i = first + j as u64;
                assert_eq!(*x, p.apply(i), "n = {n}, index {i}");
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
