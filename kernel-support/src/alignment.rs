//! The TRA alignment kernels' (Eqs. 30a–c) solutions and registry type.

use crate::*;

/// Capacity of [`AlignmentSolution::values`].
pub const MAX_ALIGNMENT_SOLUTIONS: usize = 4;

/// Every finite real solution of the TRA alignment conditions (30a–c) for three unknowns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AlignmentSolution {
    /// One row per solution, in the order of [`AlignmentInfo::unknowns`]; the first
    /// `n_solutions` rows are meaningful.
    pub values: [[f64; 3]; MAX_ALIGNMENT_SOLUTIONS],
    pub n_solutions: usize,
    /// A solution branch was not finite at these inputs (a vanishing denominator).
    pub degenerate: bool,
}

impl AlignmentSolution {
    pub const fn empty() -> Self {
        Self {
            values: [[0.0; 3]; MAX_ALIGNMENT_SOLUTIONS],
            n_solutions: 0,
            degenerate: false,
        }
    }

    pub fn push(&mut self, v: [f64; 3]) {
        if v.iter().all(|x| x.is_finite()) && self.n_solutions < MAX_ALIGNMENT_SOLUTIONS {
            self.values[self.n_solutions] = v;
            self.n_solutions += 1;
        } else {
            self.degenerate = true;
        }
    }

    /// The solutions found.
    pub fn solutions(&self) -> &[[f64; 3]] {
        &self.values[..self.n_solutions]
    }
}

/// One generated TRA alignment kernel.
#[derive(Debug, Clone, Copy)]
pub struct AlignmentInfo {
    pub name: &'static str,
    /// The three unknowns among `tau` and the frame inertia entries (inertial coordinates).
    pub unknowns: &'static [&'static str],
    /// Input names in the order of the flat entry point (inertial coordinates, kg·m²).
    pub inputs: &'static [&'static str],
    /// What each of `inputs` is (`KernelInput::InertialInertia`).
    pub input_kinds: &'static [KernelInput],
    pub operation_count: OperationCount,
    pub eval: fn(&[f64]) -> Result<AlignmentSolution, KernelError>,
    /// (30a–c) linearised at a solution: (inputs, the unknowns in `unknowns` order) → F,
    /// ∂F/∂u and ∂F/∂p (no λ column), for the sensitivities of the solution.
    pub jacobian: AlignmentJacobianFn,
}
