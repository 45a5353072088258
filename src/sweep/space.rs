//! The designs of a sweep: ranges of fixed parameters and how they are sampled (grid, random,
//! Latin hypercube). Design `i` of a space is a pure function of `i`, so any subset of designs
//! (a chunk, a shard) can be produced without the others.

use std::fmt;
use std::str::FromStr;

use crate::design_file::plausible::short;
use crate::sweep::parameter::SweepParameter;
use crate::sweep::random::{Permutation, Walk, stream_key, unit, units};

/// One swept parameter: `name=lo:hi` (random, Latin hypercube) or `name=lo:hi:count` (grid).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepAxis {
    pub parameter: SweepParameter,
    pub lo: f64,
    pub hi: f64,
    /// Grid points including both ends; `None` for sampled axes.
    pub count: Option<u64>,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpaceError {
    #[error("--vary `{spec}`: {reason}")]
    Axis { spec: String, reason: String },
    #[error("--vary: no parameter to sweep; give at least one --vary name=lo:hi[:count]")]
    NoAxes,
    #[error("--vary: `{0}` is swept twice")]
    Repeated(SweepParameter),
    #[error("--vary `{0}`: a grid axis needs a point count, `name=lo:hi:count`")]
    MissingCount(SweepParameter),
    #[error(
        "--vary `{0}`: a point count belongs to a grid; with --random or --lhs give `name=lo:hi`"
    )]
    CountWithSampling(SweepParameter),
    #[error("{flag}: the sweep would be empty (0 designs)")]
    Empty { flag: &'static str },
    #[error("the grid has more than 2^64 designs")]
    TooLarge,
}

impl FromStr for SweepAxis {
    type Err = SpaceError;

    fn from_str(spec: &str) -> Result<Self, Self::Err> {
        let err = |reason: &str| SpaceError::Axis {
            spec: spec.to_string(),
            reason: reason.to_string(),
        };
        let (name, range) = spec
            .split_once('=')
            .ok_or_else(|| err("expected name=lo:hi or name=lo:hi:count"))?;
        let parameter: SweepParameter = name.trim().parse().map_err(|e| err(&format!("{e}")))?;
        let parts: Vec<&str> = range.split(':').collect();
        if !(2..=3).contains(&parts.len()) {
            return Err(err("expected lo:hi or lo:hi:count"));
        }
        let number = |s: &str| -> Result<f64, SpaceError> {
            match s.trim().parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(err(&format!("`{s}` is not a finite number"))),
            }
        };
        let (lo, hi) = (number(parts[0])?, number(parts[1])?);
        if hi < lo {
            return Err(err("the range is empty (hi < lo)"));
        }
        if parameter.must_be_positive() && lo <= 0.0 {
            return Err(err(&format!(
                "{} must be positive; the range starts at {}",
                match parameter {
                    SweepParameter::Stiffness(_) => "a stiffness",
                    _ => "a moment of inertia",
                },
                short(lo)
            )));
        }
        let count = match parts.get(2) {
            None => None,
            Some(c) => {
                let n: u64 = c
                    .trim()
                    .parse()
                    .map_err(|_| err(&format!("`{c}` is not a whole number of points")))?;
                if n == 0 {
                    return Err(err("the range is empty (0 points)"));
                }
                if n > 1 && lo == hi {
                    return Err(err(
                        "lo = hi gives the same point over and over; use count 1",
                    ));
                }
                Some(n)
            }
        };
        if count.is_none() && lo == hi {
            return Err(err("a sampled range needs lo < hi"));
        }
        Ok(SweepAxis {
            parameter,
            lo,
            hi,
            count,
        })
    }
}

impl fmt::Display for SweepAxis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}={}:{}", self.parameter, self.lo, self.hi)?;
        match self.count {
            Some(n) => write!(f, ":{n}"),
            None => Ok(()),
        }
    }
}

/// How the designs are drawn from the axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sampling {
    /// Every combination of the axes' points; the last axis varies fastest.
    Grid,
    /// `count` independent uniform draws.
    Random { count: u64, seed: u64 },
    /// `count` designs whose projection on every axis hits each of `count` equal strata once.
    LatinHypercube { count: u64, seed: u64 },
}

impl fmt::Display for Sampling {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Sampling::Grid => write!(f, "grid"),
            Sampling::Random { count, seed } => write!(f, "random {count} seed {seed}"),
            Sampling::LatinHypercube { count, seed } => write!(f, "lhs {count} seed {seed}"),
        }
    }
}

#[derive(Debug, Clone)]
pub struct DesignSpace {
    axes: Vec<SweepAxis>,
    sampling: Sampling,
    len: u64,
    /// Per axis: the key of its random stream (random and Latin hypercube sampling).
    keys: Vec<u64>,
    /// Per axis: the stratum permutation (Latin hypercube sampling).
    permutations: Vec<Permutation>,
}

impl DesignSpace {
    pub fn new(axes: Vec<SweepAxis>, sampling: Sampling) -> Result<Self, SpaceError> {
        if axes.is_empty() {
            return Err(SpaceError::NoAxes);
        }
        for (i, a) in axes.iter().enumerate() {
            if axes[..i].iter().any(|b| b.parameter == a.parameter) {
                return Err(SpaceError::Repeated(a.parameter));
            }
            match (sampling, a.count) {
                (Sampling::Grid, None) => return Err(SpaceError::MissingCount(a.parameter)),
                (Sampling::Random { .. } | Sampling::LatinHypercube { .. }, Some(_)) => {
                    return Err(SpaceError::CountWithSampling(a.parameter));
                }
                _ => {}
            }
        }
        let len = match sampling {
            Sampling::Grid => axes.iter().try_fold(1u64, |n, a| {
                n.checked_mul(a.count.unwrap_or(1))
                    .ok_or(SpaceError::TooLarge)
            })?,
            Sampling::Random { count, .. } => nonzero(count, "--random")?,
            Sampling::LatinHypercube { count, .. } => nonzero(count, "--lhs")?,
        };
        let (keys, permutations) = match sampling {
            Sampling::Grid => (Vec::new(), Vec::new()),
            Sampling::Random { seed, .. } => (
                (0..axes.len() as u64)
                    .map(|d| stream_key(seed, d))
                    .collect(),
                Vec::new(),
            ),
            // The permutations take their keys from streams the uniform offsets do not use.
            Sampling::LatinHypercube { count, seed } => {
                let axes = axes.len() as u64;
                (
                    (0..axes).map(|d| stream_key(seed, d)).collect(),
                    (0..axes)
                        .map(|d| Permutation::new(count, stream_key(seed, axes + d)))
                        .collect(),
                )
            }
        };
        Ok(Self {
            axes,
            sampling,
            len,
            keys,
            permutations,
        })
    }

    pub fn axes(&self) -> &[SweepAxis] {
        &self.axes
    }

    pub fn sampling(&self) -> Sampling {
        self.sampling
    }

    /// Number of designs.
    pub fn len(&self) -> u64 {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The axis values of design `index` (< `len`), in the order of the axes.
    pub fn values(&self, index: u64, out: &mut [f64]) {
        match self.sampling {
            Sampling::Grid => {
                let mut rest = index;
                for (a, v) in self.axes.iter().zip(out.iter_mut()).rev() {
                    let n = a.count.unwrap_or(1);
                    let k = rest % n;
                    rest /= n;
                    *v = grid_point(a, k);
                }
            }
            Sampling::Random { .. } => {
                for ((a, v), key) in self.axes.iter().zip(out.iter_mut()).zip(&self.keys) {
                    *v = a.lo + (a.hi - a.lo) * unit(*key, index);
                }
            }
            Sampling::LatinHypercube { count, .. } => {
                for (d, (a, v)) in self.axes.iter().zip(out.iter_mut()).enumerate() {
                    let stratum = self.permutations[d].apply(index) as f64;
                    let u = unit(self.keys[d], index);
                    *v = a.lo + (a.hi - a.lo) * ((stratum + u) / count as f64);
                }
            }
        }
    }
}

/// Point `k` of a grid axis: both ends included.
fn grid_point(axis: &SweepAxis, k: u64) -> f64 {
    match axis.count.unwrap_or(1) {
        1 => axis.lo,
        n => axis.lo + (axis.hi - axis.lo) * (k as f64 / (n - 1) as f64),
    }
}

/// Scratch space of [`DesignSpace::values_block`].
#[derive(Debug, Default)]
pub struct BlockScratch {
    /// Grid digits, or Latin-hypercube strata.
    integers: Vec<u64>,
    units: Vec<f64>,
    walk: Walk,
}

impl DesignSpace {
    /// The axis values of designs `first`, `first + 1`, … as columns: axis d of design
    /// `first + j` at `out[d * len + j]`, `len = out.len() / axes` (each what `values` gives).
    /// A grid counts its points up like an odometer instead of dividing the index per design;
    /// random and Latin-hypercube samples are drawn a column at a time, several per register.
    pub fn values_block(&self, first: u64, out: &mut [f64], scratch: &mut BlockScratch) {
        let len = out.len() / self.axes.len();
        if len == 0 {
            return;
        }
        match self.sampling {
            Sampling::Grid => {
                let digits = &mut scratch.integers;
                digits.clear();
                let mut rest = first;
                for a in self.axes.iter().rev() {
                    let n = a.count.unwrap_or(1);
                    digits.push(rest % n);
                    rest /= n;
                }
                digits.reverse();
                for j in 0..len {
                    for (d, a) in self.axes.iter().enumerate() {
                        out[d * len + j] = grid_point(a, digits[d]);
                    }
                    for (digit, a) in digits.iter_mut().zip(&self.axes).rev() {
                        *digit += 1;
                        if *digit < a.count.unwrap_or(1) {
                            break;
                        }
                        *digit = 0;
                    }
                }
            }
            Sampling::Random { .. } => {
                for ((column, a), key) in out.chunks_exact_mut(len).zip(&self.axes).zip(&self.keys)
                {
                    units(*key, first, column);
                    for v in column.iter_mut() {
                        *v = a.lo + (a.hi - a.lo) * *v;
                    }
                }
            }
            Sampling::LatinHypercube { count, .. } => {
                let strata = &mut scratch.integers;
                strata.resize(len, 0);
                scratch.units.resize(len, 0.0);
                for (d, (column, a)) in out.chunks_exact_mut(len).zip(&self.axes).enumerate() {
                    self.permutations[d].apply_block(first, strata, &mut scratch.walk);
                    units(self.keys[d], first, &mut scratch.units);
                    for ((v, stratum), u) in column.iter_mut().zip(&*strata).zip(&scratch.units) {
                        *v = a.lo + (a.hi - a.lo) * ((*stratum as f64 + u) / count as f64);
                    }
                }
            }
        }
    }
}

fn nonzero(count: u64, flag: &'static str) -> Result<u64, SpaceError> {
    if count == 0 {
        Err(SpaceError::Empty { flag })
    } else {
        Ok(count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axes(specs: &[&str]) -> Vec<SweepAxis> {
        specs.iter().map(|s| s.parse().expect("axis")).collect()
    }

    #[test]
    fn grid_hits_both_ends_and_counts_the_product() {
        let space = DesignSpace::new(
            axes(&["gy_m3=0.5:1.0:3", "gz_m3=0.6:1.2:4"]),
            Sampling::Grid,
        )
        .expect("space");
        assert_eq!(space.len(), 12);
        let mut v = [0.0; 2];
        space.values(0, &mut v);
        assert_eq!(v, [0.5, 0.6]);
        space.values(11, &mut v);
        assert_eq!(v, [1.0, 1.2]);
        space.values(1, &mut v);
        assert_eq!(v[0], 0.5, "the last axis varies fastest");
    }

    #[test]
    fn latin_hypercube_uses_every_stratum_once_per_axis() {
        let n = 257;
        let space = DesignSpace::new(
            axes(&["gy_m3=0.5:1.0", "gz_m3=-1:3"]),
            Sampling::LatinHypercube { count: n, seed: 9 },
        )
        .expect("space");
        for (d, (lo, hi)) in [(0.5, 1.0), (-1.0, 3.0)].into_iter().enumerate() {
            let mut hits = vec![0u32; n as usize];
            let mut v = [0.0; 2];
            for i in 0..n {
                space.values(i, &mut v);
                let stratum = ((v[d] - lo) / (hi - lo) * n as f64).floor() as usize;
                hits[stratum.min(n as usize - 1)] += 1;
            }
            assert!(hits.iter().all(|&h| h == 1), "axis {d}: {hits:?}");
        }
    }

    #[test]
    fn a_block_holds_the_values_of_each_design() {
        for sampling in [
            Sampling::Grid,
            Sampling::Random {
                count: 500,
                seed: 4,
            },
            Sampling::LatinHypercube {
                count: 500,
                seed: 4,
            },
        ] {
            let specs: &[&str] = if sampling == Sampling::Grid {
                &["gy_m3=0.5:1.0:20", "gz_m3=0.6:1.2:25"]
            } else {
                &["gy_m3=0.5:1.0", "gz_m3=0.6:1.2"]
            };
            let space = DesignSpace::new(axes(specs), sampling).expect("space");
            let mut block = vec![0.0; 2 * 130];
            space.values_block(370, &mut block, &mut BlockScratch::default());
            let mut v = [0.0; 2];
            for j in 0..130 {
                space.values(370 + j as u64, &mut v);
                let column = [block[j], block[130 + j]];
                assert_eq!(
                    column.map(f64::to_bits),
                    v.map(f64::to_bits),
                    "{sampling}: design {}",
                    370 + j
                );
            }
        }
    }

    #[test]
    fn refuses_empty_and_inconsistent_ranges() {
        for bad in [
            "gy_m3=1:0.5:3",
            "gy_m3=0.5:1:0",
            "gy_m3=1:1:5",
            "gy_m3",
            "gq_m3=0:1:2",
            "kz_m2_n_per_m=0:8e5:3",
            "kz_m2_n_per_m=-1e5:8e5",
            "ix1_kg_m2=0:2",
            "kyy_m2=1e5:8e5:3",
        ] {
            assert!(bad.parse::<SweepAxis>().is_err(), "{bad}");
        }
        for good in [
            "ixy1_kg_m2=-0.2:0.2",
            "phix_m2_deg=-45:45",
            "kz_m2_n_per_m=6e5:1e6",
        ] {
            assert!(good.parse::<SweepAxis>().is_ok(), "{good}");
        }
        let sampled = axes(&["gy_m3=0.5:1.0"]);
        assert!(DesignSpace::new(sampled.clone(), Sampling::Grid).is_err());
        assert!(DesignSpace::new(sampled, Sampling::Random { count: 0, seed: 1 }).is_err());
    }
}
