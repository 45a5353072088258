//! The exact-condition kernels' registry types, solutions and errors, and the input check of
//! every flat entry point.

use crate::*;

/// Capacity of [`Solution::positions_m`]: no kernel solves more locations than this.
pub const MAX_SOLVED: usize = 8;

/// Capacity of a null-space basis returned by [`KernelInfo::null_space`].
pub const MAX_NULLITY: usize = 6;

/// A pivot below this, after row and column equilibration, marks the linear system singular.
pub const PIVOT_TOLERANCE: f64 = 1e-12;

/// Which design problem a kernel solves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Problem {
    /// Condition (i), Eq. (16a), for the powertrain mounts (Example II).
    ConditionI,
    /// Least squares of conditions (i) and (ii) with P4 = λ I_x1 held (Example III, Appendix A).
    LeastSquares,
    /// The decoupled-frame conditions (31a–e) for the frame mounts (Example IV).
    Frame,
    /// (31a–e) as printed: the derived rows with the translational ones taking the coupling
    /// stiffness −K_g1,g2 (Eq. 14) in place of K_g2,m (`DERIVATION.md` §6).
    FramePrinted,
}

/// Floating-point operations of one kernel call, counted on the generated code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OperationCount {
    pub additions: usize,
    pub multiplications: usize,
    pub divisions: usize,
    pub square_roots: usize,
}

impl OperationCount {
    pub const fn total(&self) -> usize {
        self.additions + self.multiplications + self.divisions + self.square_roots
    }
}

/// Bad input to a flat entry point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KernelError {
    /// The input slice does not have one value per name in [`KernelInfo::inputs`].
    InputLength { expected: usize, got: usize },
    /// Input `index` (into [`KernelInfo::inputs`]) is NaN or infinite.
    NonFiniteInput { index: usize },
    /// A slice of a batched call does not have the length its layout asks for
    /// ([`BatchOutput`]; every input column holds one value per design).
    BatchLength {
        slice: &'static str,
        expected: usize,
        got: usize,
    },
    /// A batched path was asked for that this CPU cannot run.
    UnavailableInstructionSet(InstructionSet),
}

impl core::fmt::Display for KernelError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            KernelError::InputLength { expected, got } => {
                write!(f, "expected {expected} kernel inputs, got {got}")
            }
            KernelError::NonFiniteInput { index } => {
                write!(f, "kernel input {index} is not a finite number")
            }
            KernelError::BatchLength {
                slice,
                expected,
                got,
            } => write!(
                f,
                "batched kernel: {slice} has length {got}, expected {expected}"
            ),
            KernelError::UnavailableInstructionSet(isa) => {
                write!(f, "batched kernel: this CPU cannot run the {isa:?} path")
            }
        }
    }
}

impl std::error::Error for KernelError {}

/// Every real root λ of the final quadratic with the solved locations that go with it.
///
/// Never NaN: when the linear system is singular, or the result is not finite, `singular` is
/// set and no root is reported. When the quadratic has no real root, `complex_roots` is set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution {
    /// Real roots λ_TRA in rad²/s², ascending; the first `n_roots` entries are meaningful.
    pub lambda_rad2_per_s2: [f64; 2],
    /// Solved locations in metres (Γ_TRA), in the order of [`KernelInfo::solved`], one row
    /// per root; the first `n_solved` entries of a row are meaningful.
    pub positions_m: [[f64; MAX_SOLVED]; 2],
    pub n_solved: usize,
    pub n_roots: usize,
    /// The quadratic in λ has complex roots only.
    pub complex_roots: bool,
    /// The linear system is singular for these inputs (or the quadratic degenerates).
    pub singular: bool,
}

impl Solution {
    pub const fn empty(n_solved: usize) -> Self {
        Self {
            lambda_rad2_per_s2: [0.0; 2],
            positions_m: [[0.0; MAX_SOLVED]; 2],
            n_solved,
            n_roots: 0,
            complex_roots: false,
            singular: false,
        }
    }

    /// The real roots with their solved locations.
    pub fn roots(&self) -> impl Iterator<Item = (f64, &[f64])> + '_ {
        (0..self.n_roots).map(|r| {
            (
                self.lambda_rad2_per_s2[r],
                &self.positions_m[r][..self.n_solved],
            )
        })
    }
}

/// Null-space entry point: inputs as for [`KernelInfo::eval`], the basis written into the array.
pub type NullSpaceFn =
    fn(&[f64], &mut [[f64; MAX_SOLVED]; MAX_NULLITY]) -> Result<bool, KernelError>;

/// One generated kernel: what it solves and how to call it by name.
#[derive(Debug, Clone, Copy)]
pub struct KernelInfo {
    pub name: &'static str,
    pub problem: Problem,
    /// The equations the kernel solves, by the paper's numbers.
    pub equations: &'static str,
    pub n_mounts: usize,
    /// Locations taken as given (inputs), Γ_TRA, metres.
    pub fixed: &'static [&'static str],
    /// Locations solved for, in the order of [`Solution::positions_m`]; λ is always solved.
    pub solved: &'static [&'static str],
    /// Input names in the order of the flat entry point. SI units: stiffness entries of
    /// K_mi in Γ_TRA in N/m, positions in m, inertia entries of Eq. (2b) in kg·m², entries of
    /// the known column K_g2,m q_TRA in N (rows 2–3) and N·m (rows 4–6), γ scales s_· in m.
    pub inputs: &'static [&'static str],
    /// What each input is, in the order of [`KernelInfo::inputs`], with its unit.
    pub input_kinds: &'static [KernelInput],
    pub operation_count: OperationCount,
    /// Generic rank of the derived linear system and its nullity.
    pub rank: usize,
    pub nullity: usize,
    /// Flat entry point: `inputs` in the order of [`KernelInfo::inputs`].
    pub eval: fn(&[f64]) -> Result<Solution, KernelError>,
    /// Structure-of-arrays entry point for many designs per call: bitwise the results of
    /// `eval`, vectorised over blocks of designs on the widest instruction set of this CPU
    /// ([`InstructionSet::best`]).
    pub eval_batch: BatchFn,
    /// `eval_batch` on a chosen instruction set, to compare or time the paths.
    pub eval_batch_on: BatchOnFn,
    /// For rank-deficient problems: a basis of the null space in the solved locations, one
    /// row per basis vector (first `nullity` rows, first `solved.len()` entries). Returns
    /// `Ok(false)` when the basis is not finite at these inputs.
    pub null_space: Option<NullSpaceFn>,
}

pub fn check_inputs<const N: usize>(inputs: &[f64]) -> Result<[f64; N], KernelError> {
    if inputs.len() != N {
        return Err(KernelError::InputLength {
            expected: N,
            got: inputs.len(),
        });
    }
    let mut p = [0.0; N];
    for (index, (slot, value)) in p.iter_mut().zip(inputs).enumerate() {
        if !value.is_finite() {
            return Err(KernelError::NonFiniteInput { index });
        }
        *slot = *value;
    }
    Ok(p)
}
