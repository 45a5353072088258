//! What a sweep asks of a solver: given the swept values of one design, every real root with
//! λ_TRA > 0 and the solved values (γ, or N/m for a principal stiffness). Closed-form kernels and the numeric solver both implement it, so
//! the sweep, its tests and `rollaxis bench` run either one unchanged.

use std::ops::Range;

use crate::design::parameters::Unknown;
use crate::sweep::parameter::SweepParameter;
use crate::sweep::space::DesignSpace;

/// Enough for every selection the solvers support (Example III solves seven γ).
pub const MAX_SOLVED: usize = 8;

/// One real root of a design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// λ_TRA in rad²/s², positive.
    pub lambda_rad2_per_s2: f64,
    /// The solved values in the order of [`DesignEvaluator::solved`]: γ (dimensionless), or N/m
    /// for a principal stiffness; entries past it are unused.
    pub solved: [f64; MAX_SOLVED],
}

/// Why a design has the roots it has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// At least one real root with λ > 0.
    Roots,
    /// The roots in λ are complex.
    ComplexRoots,
    /// Real roots, but none with λ > 0 (no vibration mode).
    NoPositiveRoot,
    /// The linear system in the solved locations is singular.
    Singular,
    /// The numeric solver converged from none of its starting points.
    NoConvergence,
    /// A swept inertia matrix is not positive definite, or its moments fit no rigid body (the
    /// squared prism lengths of Eq. (19) are not all positive).
    UnphysicalInertia,
    /// The design is outside the solver's formulation: a zero reference component leaves γ
    /// undefined (Eq. 25), or a mount of the designed set leaves the mounting plane that the
    /// kernel assumes (Eq. 24).
    NotApplicable,
    /// The selection has more independent equations than unknowns on this design (the swept
    /// values changed the count the base design passed).
    Overdetermined,
    /// The selection has fewer independent equations than unknowns on this design.
    Underdetermined,
    /// Real roots with λ > 0, but each with a solved principal stiffness ≤ 0: no rubber mount
    /// has it, so the root is no design (as λ ≤ 0 is no roll mode).
    NonPositiveStiffness,
}

impl Status {
    /// A new status goes at the end: the oldest part records list their tallies in this order
    /// (`sweep::design_rows`).
    pub const ALL: [Status; 10] = [
        Status::Roots,
        Status::ComplexRoots,
        Status::NoPositiveRoot,
        Status::Singular,
        Status::NoConvergence,
        Status::UnphysicalInertia,
        Status::NotApplicable,
        Status::Overdetermined,
        Status::Underdetermined,
        Status::NonPositiveStiffness,
    ];

    /// The position in [`Status::ALL`], which lists the statuses in their order here.
    pub fn index(self) -> usize {
        self as usize
    }

    pub fn name(self) -> &'static str {
        match self {
            Status::Roots => "roots",
            Status::ComplexRoots => "complex_roots",
            Status::NoPositiveRoot => "no_positive_root",
            Status::Singular => "singular",
            Status::NoConvergence => "no_convergence",
            Status::UnphysicalInertia => "unphysical_inertia",
            Status::NotApplicable => "not_applicable",
            Status::Overdetermined => "overdetermined",
            Status::Underdetermined => "underdetermined",
            Status::NonPositiveStiffness => "non_positive_stiffness",
        }
    }

    pub fn from_name(name: &str) -> Option<Status> {
        Status::ALL.into_iter().find(|s| s.name() == name)
    }
}

/// Receives each solved design: its index, swept values, status and roots.
pub type Record<'a> = dyn FnMut(u64, &[f64], Status, &[Root]) + 'a;

/// Root slots per design of a [`SolvedBlock`]: the closed-form kernels' quadratic in λ.
pub const ROOT_SLOTS: usize = 2;

/// Consecutive designs solved together, held as columns (structure of arrays) as a batched
/// kernel computes them, so that what follows the kernel can run over columns too.
#[derive(Debug, Clone, Copy)]
pub struct SolvedBlock<'a> {
    /// The index of the block's first design.
    pub first: u64,
    pub len: usize,
    /// Swept value i of design d at `swept[i * len + d]`.
    pub swept: &'a [f64],
    /// Per design, as [`DesignEvaluator::evaluate`] reports it.
    pub status: &'a [Status],
    /// Per design: its roots with λ > 0 (at most [`ROOT_SLOTS`]), in the first slots.
    pub roots: &'a [u8],
    /// λ of root slot r of design d at `lambda[r * len + d]`.
    pub lambda: &'a [f64],
    /// Solved γ j of root slot r of design d at `gamma[(r * solved + j) * len + d]`.
    pub gamma: &'a [f64],
    pub solved: usize,
}

impl SolvedBlock<'_> {
    /// Design `d` of the block as [`DesignEvaluator::evaluate`] gives it: its swept values into
    /// `values`, its roots into `out`.
    pub fn design(&self, d: usize, values: &mut [f64], out: &mut Vec<Root>) -> Status {
        for (v, column) in values.iter_mut().zip(self.swept.chunks_exact(self.len)) {
            *v = column[d];
        }
        out.clear();
        for r in 0..usize::from(self.roots[d]) {
            let mut root = Root {
                lambda_rad2_per_s2: self.lambda[r * self.len + d],
                solved: [0.0; MAX_SOLVED],
            };
            for (j, g) in root.solved[..self.solved].iter_mut().enumerate() {
                *g = self.gamma[(r * self.solved + j) * self.len + d];
            }
            out.push(root);
        }
        self.status[d]
    }
}

/// Receives each block of designs in order.
pub type RecordBlock<'a> = dyn FnMut(&SolvedBlock<'_>) + 'a;

pub trait DesignEvaluator: Sync {
    /// Shown in reports: the kernel's name, or "numeric".
    fn name(&self) -> &str;

    /// The swept parameters, in the order `evaluate` receives their values.
    fn swept(&self) -> &[SweepParameter];

    /// The solved parameters (locations and principal stiffnesses), in the order of
    /// [`Root::solved`].
    fn solved(&self) -> &[Unknown];

    /// Solves one design. `out` is cleared, then receives the roots ascending in λ.
    fn evaluate(&self, swept_values: &[f64], out: &mut Vec<Root>) -> Status;

    /// Solves designs `designs` of `space` in order, handing each to `record` with its swept
    /// values, status and roots: the results of [`DesignEvaluator::evaluate`], however the
    /// evaluator computes them (a batched kernel solves blocks of designs per call).
    fn evaluate_designs(&self, space: &DesignSpace, designs: Range<u64>, record: &mut Record<'_>) {
        evaluate_one_by_one(self, space, designs, record);
    }

    /// Solves designs `designs` of `space` a block at a time, handing each block to `record`
    /// in order, when the evaluator computes designs in blocks; `false` (and nothing recorded)
    /// when it does not, and [`DesignEvaluator::evaluate_designs`] is the way.
    fn evaluate_blocks(
        &self,
        _space: &DesignSpace,
        _designs: Range<u64>,
        _record: &mut RecordBlock<'_>,
    ) -> bool {
        false
    }
}

/// [`DesignEvaluator::evaluate_designs`] by one [`DesignEvaluator::evaluate`] per design.
pub fn evaluate_one_by_one<E: DesignEvaluator + ?Sized>(
    evaluator: &E,
    space: &DesignSpace,
    designs: Range<u64>,
    record: &mut Record<'_>,
) {
    let mut swept = vec![0.0; evaluator.swept().len()];
    let mut roots = Vec::new();
    for index in designs {
        space.values(index, &mut swept);
        let status = evaluator.evaluate(&swept, &mut roots);
        record(index, &swept, status, &roots);
    }
}

#[cfg(test)]
mod tests {
    use super::Status;

    #[test]
    fn a_status_index_is_its_position_in_all() {
        for (i, s) in Status::ALL.into_iter().enumerate() {
            assert_eq!(s.index(), i, "{s:?}");
        }
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "--vary `{parameter}`: {solver} solves this parameter rather than fixing it; solved: {solved}"
)]
pub struct SweptSolved {
    pub parameter: Unknown,
    pub solver: String,
    pub solved: String,
}

/// A swept γ or principal stiffness must be one the solver keeps fixed.
pub fn check_swept(
    solver: &str,
    solved: &[Unknown],
    swept: &[SweepParameter],
) -> Result<(), SweptSolved> {
    match swept
        .iter()
        .filter_map(SweepParameter::unknown)
        .find(|p| solved.contains(p))
    {
        Some(parameter) => Err(SweptSolved {
            parameter,
            solver: solver.to_string(),
            solved: solved
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
                .join(", "),
        }),
        None => Ok(()),
    }
}
