//! Operation counts of generated code, kept next to the code that emits it so that the count in
//! each kernel's documentation is the count of what the kernel executes.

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

    /// `pivoted_solve_<n>_<m>` (`super::lu::pivoted_solve`): equilibration, elimination with
    /// partial pivoting, back substitution and unscaling.
    pub fn solve(n: usize, m: usize) -> Ops {
        let mut ops = Ops {
            divisions: 2 * n,
            multiplications: n * (n + m) + n * n + n * m,
            ..Ops::default()
        };
        for k in 0..n {
            let below = n - k - 1;
            ops.divisions += below;
            ops.multiplications += below * (below + m);
            ops.additions += below * (below + m);
            ops.multiplications += m * below;
            ops.additions += m * below;
            ops.divisions += m;
        }
        ops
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
