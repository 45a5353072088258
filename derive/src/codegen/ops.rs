//! Operation counts. The emitted code is counted on its text (`super::count`); the constants
//! here are those of the hand-written support code the kernels call (`*.rs.in`: the roots of
//! the quadratic, the Newton update, the Gram matrix), which is not emitted and so cannot be
//! counted from the emission.

use std::ops::{Add, AddAssign};

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Ops {
    pub additions: usize,
    pub multiplications: usize,
    pub divisions: usize,
    pub square_roots: usize,
}

impl Ops {
    pub fn total(&self) -> usize {
        self.additions + self.multiplications + self.divisions + self.square_roots
    }

    /// `quadratic_roots` of the lane-generic support code, and the half gap between the roots
    /// that bounds the Newton steps in `affine_roots`.
    pub fn quadratic_roots() -> Ops {
        Ops {
            additions: 3,
            multiplications: 5,
            divisions: 2,
            square_roots: 1,
        }
    }

    /// One root's Newton step in `affine_roots`, without the residuals (counted on the
    /// generated code) and the solve: x = x0 + λ x1 and the bordered update of λ and x.
    pub fn newton_step(n: usize) -> Ops {
        Ops {
            additions: 5 * n + 1,
            multiplications: 4 * n,
            divisions: 1,
            ..Ops::default()
        }
    }

    /// `gram::<r, c>` of the support code: the entries on and above the diagonal.
    pub fn gram(r: usize, c: usize) -> Ops {
        let entries = r * (r + 1) / 2;
        Ops {
            multiplications: entries * c,
            additions: entries * (c - 1),
            ..Ops::default()
        }
    }

    /// `quadratic_roots` plus the locations x0 + λ x1 for two roots of `least_squares_roots`.
    pub fn quadratic_and_locations(n: usize) -> Ops {
        Ops {
            additions: 2 + 2 * n,
            multiplications: 4 + 2 * n,
            divisions: 2,
            square_roots: 1,
        }
    }
}

impl Add for Ops {
    type Output = Ops;
    fn add(self, o: Ops) -> Ops {
        Ops {
            additions: self.additions + o.additions,
            multiplications: self.multiplications + o.multiplications,
            divisions: self.divisions + o.divisions,
            square_roots: self.square_roots + o.square_roots,
        }
    }
}

impl AddAssign for Ops {
    fn add_assign(&mut self, o: Ops) {
        *self = *self + o;
    }
}

/// The selects (bitwise blends) and comparisons of the lane-generic code, which [`Ops`] does
/// not count: pivoting, root classification and the finiteness checks. On a vector unit they
/// are instructions like the arithmetic (`vblendvpd`, `vcmppd`), so a bound on the batched
/// kernels' time counts them (`DERIVATION.md` §7).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Decisions {
    pub selects: usize,
    /// Comparisons, `is_finite` included (|x| < ∞).
    pub comparisons: usize,
}

impl Decisions {
    /// `quadratic_roots`: √max(disc, 0), the guarded divisors and the linear root; the complex,
    /// q ≠ 0, a ≠ 0 tests and the finiteness of q/a.
    pub fn quadratic_roots() -> Decisions {
        Decisions {
            selects: 4,
            comparisons: 4,
        }
    }

    /// `refine_roots` for n locations: per root the step's finiteness and size and the kept
    /// update (λ and x); the ascending order; per root the finiteness of λ and x and the zeroed
    /// invalid root.
    pub fn refine_roots(n: usize) -> Decisions {
        Decisions {
            selects: 2 * (n + 1) + 2 * (n + 1) + 2 * (n + 1),
            comparisons: 2 * 2 + 1 + 2 * (n + 1),
        }
    }

    /// `batch_blocks` around an affine kernel with `inputs` inputs and n locations: the
    /// finiteness of every input and the zeroed outputs of both roots.
    pub fn batch_driver(inputs: usize, n: usize) -> Decisions {
        Decisions {
            selects: 2 * (n + 1),
            comparisons: inputs,
        }
    }
}

impl Add for Decisions {
    type Output = Decisions;
    fn add(self, o: Decisions) -> Decisions {
        Decisions {
            selects: self.selects + o.selects,
            comparisons: self.comparisons + o.comparisons,
        }
    }
}
