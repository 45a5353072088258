//! The numeric design solver: any selection of γ to solve, on the assembled model itself.
//!
//! It shares nothing with the closed-form kernels but the model, so the two check each other,
//! and it is the baseline that `rollaxis bench` measures the kernels against.

mod exact;
mod least_squares;

use nalgebra::{DMatrix, DVector, Vector6};

use crate::assembly::{Assembled, assemble};
use crate::design::conditions::{condition_i, condition_ii};
use crate::design::null_space::{RANK_TOLERANCE, rank_and_null_space};
use crate::design::parameters::{GammaDesign, Unknown};

/// Which decoupling condition a selection is solved for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Condition {
    /// Condition (i), Eq. (16a): the powertrain on a rigid foundation (Example II).
    Powertrain,
    /// Eqs. (31a–e): the frame on its mounts with the powertrain blocked (Example IV), in the
    /// model's form or as printed.
    Frame(FrameCondition),
    /// Total least squares of conditions (i) and (ii), Appendix A (Example III).
    LeastSquares,
}

impl Condition {
    pub const ALL: [Condition; 3] = [
        Condition::Powertrain,
        Condition::Frame(FrameCondition::Derived),
        Condition::LeastSquares,
    ];

    /// The name used on the command line and in messages.
    pub fn name(self) -> &'static str {
        match self {
            Condition::Powertrain => "powertrain",
            Condition::Frame(_) => "frame",
            Condition::LeastSquares => "least-squares",
        }
    }
}

/// The two readings of the frame condition (31a–e), which differ in the sign of the known column
/// K_g2,m q_TRA in (31a, b) (`generated/DERIVATION.md` §6).
///
/// The default is the print's: judged by the coupled 12-DOF response of Example IV, its frame
/// mounts lower the powertrain's |ε_y| coupling peak below Example II's (and further with the
/// aligned frame TRA), which the derived reading does not (README, "Example IV").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FrameCondition {
    /// K_g2 e4 − λ M_g2 e4 = 0 with K_g2 = K_g2,m + K_g2,b, from the block formulas (11), (12):
    /// the frame, powertrain blocked, rolls purely about its own c.g. axis.
    Derived,
    /// (31a–e) as printed, typed in separately ([`crate::design::printed_frame`]).
    #[default]
    Printed,
}

impl FrameCondition {
    pub const ALL: [FrameCondition; 2] = [FrameCondition::Derived, FrameCondition::Printed];

    /// The name used on the command line (`--frame-condition`) and in reports.
    pub fn name(self) -> &'static str {
        match self {
            FrameCondition::Derived => "derived",
            FrameCondition::Printed => "printed",
        }
    }
}

/// What is solved: a condition, the unknowns (locations γ and principal stiffnesses of mount
/// elements), and λ_TRA (always unknown).
#[derive(Debug, Clone, PartialEq)]
pub struct Selection {
    pub condition: Condition,
    pub solved: Vec<Unknown>,
}

/// One solution of a selection.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// λ_TRA in rad²/s².
    pub lambda: f64,
    /// The solved values (γ dimensionless, stiffnesses in N/m), in the order of `Selection::solved`.
    pub solved: Vec<f64>,
    /// The design with the solved γ in place.
    pub design: GammaDesign,
    /// Largest residual of the solved condition relative to the size of its terms (for least
    /// squares: of the row P4 = λ I_x1 that fixes λ).
    pub max_residual: f64,
    /// Rank of the linear system in the solved γ at the solution: the Jacobian of the conditions
    /// with λ eliminated (exact conditions), of ψ (least squares).
    pub rank: usize,
    /// Number of solved γ minus the rank: the dimension of the family of equally good designs.
    pub nullity: usize,
    /// An orthonormal basis of that family's directions in the solved γ (`nullity` vectors):
    /// moving along them changes nothing to first order (for least squares: leaves J unchanged).
    pub null_space: Vec<Vec<f64>>,
    /// J = ½ψᵀψ for least squares, `None` for exact conditions.
    pub objective: Option<f64>,
}

impl Solution {
    /// Ω_TRA = √λ / 2π in Hz.
    pub fn omega_hz(&self) -> f64 {
        self.lambda.sqrt() / (2.0 * std::f64::consts::PI)
    }

    /// The solved γ outside the user's bounds `(lo, hi)` on locations, in the order of
    /// `selection.solved` (the bounds are for γ; stiffnesses are not bounded by them).
    pub fn outside_bounds(&self, selection: &Selection, (lo, hi): (f64, f64)) -> Vec<Unknown> {
        selection
            .solved
            .iter()
            .zip(&self.solved)
            .filter(|(p, v)| p.location().is_some() && !(lo..=hi).contains(*v))
            .map(|(p, _)| *p)
            .collect()
    }

    /// K_g1 e4 − λ M_g1 e4 (16a) and K_g2,g1 e4 (16b) of the solved design on the assembled
    /// model, whichever condition was solved: (16b) is what condition (i) alone leaves on the
    /// frame. Rows 1–3 in N/rad, rows 4–6 in N·m/rad.
    pub fn residuals_16(&self) -> (Vector6<f64>, Vector6<f64>) {
        let a = assemble(&self.design.system());
        (condition_i(&a, self.lambda), condition_ii(&a))
    }
}

/// The residual r(u, λ) = K e4 − λ M e4 of an exact condition on the assembled model (the
/// equations the numeric solver polishes and confirms its roots on) and the size of its terms.
/// For least squares: the residual of condition (i).
pub fn condition_residual(condition: Condition, a: &Assembled, lambda: f64) -> (Vector6<f64>, f64) {
    exact::residual(condition, a, lambda)
}

/// Polishes a candidate root `values` (in the order of `selection.solved`) of an exact condition
/// on the assembled model, as the solver polishes its own path ends: Levenberg–Marquardt in the
/// solved unknowns and λ, λ starting at the projection K e4 · M e4 / |M e4|² at `values`. The
/// polished root when it converged with the residual within 1e-9 of the terms, `None` otherwise
/// and for least squares (whose roots do not zero a residual). Rank fields are left empty.
pub fn polish(design: &GammaDesign, selection: &Selection, values: &[f64]) -> Option<Solution> {
    if selection.condition == Condition::LeastSquares || values.len() != selection.solved.len() {
        return None;
    }
    let typical = exact::scales(&selection.solved, values);
    exact::polish(design, selection, values, &typical)
}

/// The roll columns (K e4, M e4) of the condition's stiffness and inertia: λ_TRA of a design
/// that is not decoupled is the projection K e4 · M e4 / |M e4|² (for M e4 ∥ e4 the Rayleigh
/// quotient of the TRA roll).
pub fn roll_columns(condition: Condition, a: &Assembled) -> (Vector6<f64>, Vector6<f64>) {
    (
        exact::stiffness_column(condition, a),
        exact::mass_column(condition, a),
    )
}

/// Roots a solve found but returns no design for: the "complex roots" flag of a solve that has
/// real ones as well.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Discarded {
    pub complex: usize,
    /// Real roots with λ_TRA ≤ 0: no roll mode.
    pub non_positive: usize,
}

/// Every real root with λ_TRA > 0, ascending in λ, and what was left out.
#[derive(Debug, Clone, PartialEq)]
pub struct Roots {
    pub solutions: Vec<Solution>,
    pub discarded: Discarded,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NumericError {
    #[error("parameter `{0}` does not exist in this design")]
    UnknownParameter(Unknown),
    #[error("parameter `{0}` is listed twice among the solved parameters")]
    Repeated(Unknown),
    #[error("no parameter is selected to be solved")]
    NothingSolved,
    #[error("parameter `{0}` does not enter the {1} condition, so it cannot be solved from it")]
    DoesNotEnter(Unknown, &'static str),
    /// Counts include λ_TRA: among the unknowns, and as the equation along M e4 that gives it.
    #[error(
        "the selection is underdetermined: the {condition} condition gives {equations} independent \
         equations for {unknowns} unknowns (the {} solved parameters and λ_TRA): fix {} of them",
         unknowns - 1, unknowns - equations
    )]
    Underdetermined {
        condition: &'static str,
        equations: usize,
        unknowns: usize,
    },
    #[error(
        "the selection is overdetermined: the {condition} condition gives {equations} independent \
         equations for {unknowns} unknowns (the {} solved parameters and λ_TRA): solve {} more",
         unknowns - 1, equations - unknowns
    )]
    Overdetermined {
        condition: &'static str,
        equations: usize,
        unknowns: usize,
    },
    #[error(
        "no real root with λ_TRA > 0 and every solved stiffness > 0: {complex} complex, \
         {non_positive} with λ_TRA ≤ 0, {no_mount} with a solved stiffness ≤ 0 (no mount), \
         {not_confirmed} not confirmed by the assembled model"
    )]
    NoRealRoot {
        complex: usize,
        non_positive: usize,
        /// Real roots with λ_TRA > 0 but a solved principal stiffness ≤ 0.
        no_mount: usize,
        not_confirmed: usize,
    },
    /// The Jacobian of the conditions in the solved γ is rank deficient everywhere (or at every
    /// root): no isolated design exists, only none or a family.
    #[error(
        "the linear system in the solved parameters is singular for this design: to first order \
         the condition does not change along {} ({} combination(s)), so no root is isolated \
         (two mounts with the same stiffness at the same lever arm act as one; a vanishing lever \
         arm takes a mount out of the moment rows)", combinations(solved, undetermined),
         undetermined.len()
    )]
    Singular {
        solved: Vec<Unknown>,
        /// Orthonormal directions in the solved γ (their order) that the condition does not see,
        /// at the design's own γ.
        undetermined: Vec<Vec<f64>>,
    },
    #[error(transparent)]
    PrintedFrame(#[from] crate::design::printed_frame::PrintedFrameError),
    #[error(
        "{0} is not a finite number for this design: a mount location or stiffness is too large \
         for floating point"
    )]
    NotFinite(&'static str),
    #[error(
        "a family member exists only for the least-squares condition: the {0} condition has \
         isolated roots"
    )]
    FamilyNeedsLeastSquares(&'static str),
    #[error(
        "the least-squares family has {nullity} direction(s) (the nullity of ψ in the solved \
         parameters): give {nullity} coefficient(s), not {given}"
    )]
    FamilyLength { given: usize, nullity: usize },
    #[error(
        "the {given} family coefficient(s) move the design where ψ has nullity {nullity} \
         instead of {given}: the family is a straight line only near the minimum-norm design; \
         give smaller coefficients"
    )]
    FamilyLeftRegime { given: usize, nullity: usize },
    #[error(
        "the family member at λ_TRA = {lambda:.6e} rad²/s² is not a minimiser (J = {objective:.9e}, \
         {:.1e} relative above the minimum-norm solution's): ψ is not affine in the solved \
         parameters for this design, so its null space is no family of equal designs",
        (objective - minimum) / minimum
    )]
    NotInFamily {
        lambda: f64,
        objective: f64,
        minimum: f64,
    },
}

/// Null-space directions as readable combinations of the solved parameters, each with its
/// largest coefficient scaled to one: `gy_m2 − gy_m4 + 0.624 gz_m2 − 0.624 gz_m4`.
fn combinations(solved: &[Unknown], directions: &[Vec<f64>]) -> String {
    let one = |direction: &[f64]| {
        let largest = direction.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let lead = direction
            .iter()
            .find(|v| v.abs() > 1e-6 * largest)
            .map_or(1.0, |v| v.signum());
        let mut text = String::new();
        for (p, v) in solved.iter().zip(direction) {
            let c = lead * v / largest;
            if c.abs() <= 1e-6 {
                continue;
            }
            let sign = match (text.is_empty(), c < 0.0) {
                (true, false) => "",
                (true, true) => "−",
                (false, false) => " + ",
                (false, true) => " − ",
            };
            let magnitude = if (c.abs() - 1.0).abs() <= 1e-6 {
                String::new()
            } else {
                format!("{:.3} ", c.abs())
            };
            text.push_str(&format!("{sign}{magnitude}{p}"));
        }
        text
    };
    directions
        .iter()
        .map(|d| one(d))
        .collect::<Vec<_>>()
        .join("; ")
}

/// The `Singular` error for a null space in the solved γ.
fn singular(solved: &[Unknown], null_space: &[Vec<f64>]) -> NumericError {
    NumericError::Singular {
        solved: solved.to_vec(),
        undetermined: null_space.to_vec(),
    }
}

/// Residuals of the assembled model above this fraction of their terms are not a solution.
const CONFIRM_TOLERANCE: f64 = 1e-9;

fn check_selection(design: &GammaDesign, selection: &Selection) -> Result<(), NumericError> {
    if selection.solved.is_empty() {
        return Err(NumericError::NothingSolved);
    }
    for (i, p) in selection.solved.iter().enumerate() {
        design.get(*p).ok_or(NumericError::UnknownParameter(*p))?;
        if selection.solved[..i].contains(p) {
            return Err(NumericError::Repeated(*p));
        }
    }
    Ok(())
}

/// Refuses a design whose assembled matrices overflow: every later step (SVD, continuation)
/// would work on NaN.
fn check_finite(design: &GammaDesign) -> Result<(), NumericError> {
    let a = assemble(&design.system());
    let matrices = [&a.k_g1, &a.m_g1, &a.k_g1_g2, &a.k_g2(), &a.m_g2];
    if matrices.iter().all(|m| m.iter().all(|v| v.is_finite())) {
        Ok(())
    } else {
        Err(NumericError::NotFinite(
            "the assembled stiffness or inertia",
        ))
    }
}

fn with_gammas(design: &GammaDesign, solved: &[Unknown], values: &[f64]) -> GammaDesign {
    let mut d = design.clone();
    for (p, v) in solved.iter().zip(values) {
        d.set(*p, *v);
    }
    d
}

fn assemble_with(design: &GammaDesign, solved: &[Unknown], values: &[f64]) -> Assembled {
    assemble(&with_gammas(design, solved, values).system())
}

/// Central-difference Jacobian with respect to the solved γ; exact for the residuals here, which
/// are polynomials of degree two in the positions (see `levenberg_marquardt`).
fn gamma_jacobian(
    design: &GammaDesign,
    solved: &[Unknown],
    values: &[f64],
    residual: &dyn Fn(&Assembled) -> DVector<f64>,
) -> DMatrix<f64> {
    let rows = residual(&assemble_with(design, solved, values)).len();
    let mut jac = DMatrix::zeros(rows, values.len());
    for j in 0..values.len() {
        let h = 1e-3 * values[j].abs().max(1.0);
        let mut plus = values.to_vec();
        let mut minus = values.to_vec();
        plus[j] += h;
        minus[j] -= h;
        let fp = residual(&assemble_with(design, solved, &plus));
        let fm = residual(&assemble_with(design, solved, &minus));
        jac.set_column(j, &((fp - fm) / (2.0 * h)));
    }
    jac
}

/// Solves `selection` on `design` numerically: every real root with λ_TRA > 0, ascending in λ.
/// For least squares each root is the minimum-norm member of its family of minimisers.
pub fn solve(design: &GammaDesign, selection: &Selection) -> Result<Vec<Solution>, NumericError> {
    roots(design, selection).map(|r| r.solutions)
}

/// [`solve`], with the count of the roots left out.
pub fn roots(design: &GammaDesign, selection: &Selection) -> Result<Roots, NumericError> {
    check_selection(design, selection)?;
    check_finite(design)?;
    let found = match selection.condition {
        Condition::Powertrain | Condition::Frame(_) => exact::solve(design, selection)?,
        Condition::LeastSquares => least_squares::solve(design, selection, &[])?,
    };
    Ok(ascending(found))
}

/// Checks that `selection` determines isolated roots on `design` without solving it: known,
/// distinct unknowns, finite matrices and, for the exact conditions, as many independent
/// equations as unknowns (λ included), each unknown entering, no direction the condition misses.
/// The errors are those [`solve`] would return before looking for roots.
pub fn check(design: &GammaDesign, selection: &Selection) -> Result<(), NumericError> {
    check_selection(design, selection)?;
    check_finite(design)?;
    match selection.condition {
        Condition::Powertrain | Condition::Frame(_) => {
            exact::equations(design, selection).map(|_| ())
        }
        Condition::LeastSquares => Ok(()),
    }
}

fn ascending(mut roots: Roots) -> Roots {
    roots
        .solutions
        .sort_by(|a, b| a.lambda.total_cmp(&b.lambda));
    roots
}

/// Another member of the least-squares family (Example III): at every λ the minimisers of J are
/// γ*(λ) + Σ c_k n_k, the minimum-norm γ* plus `coefficients` c along the reported null-space
/// basis n_k. Moving along n_k changes P4 (the one condition quadratic in γ), so P4 = λ I_x1 no
/// longer holds at the old λ: λ is solved again for the member, which is then a minimiser of
/// J(·; λ) with P4 = λ I_x1, exactly as the minimum-norm roots are. Every root, ascending in λ;
/// zero coefficients give back [`solve`].
pub fn solve_family(
    design: &GammaDesign,
    selection: &Selection,
    coefficients: &[f64],
) -> Result<Vec<Solution>, NumericError> {
    family_roots(design, selection, coefficients).map(|r| r.solutions)
}

/// [`solve_family`], with the count of the roots left out.
pub fn family_roots(
    design: &GammaDesign,
    selection: &Selection,
    coefficients: &[f64],
) -> Result<Roots, NumericError> {
    check_selection(design, selection)?;
    check_finite(design)?;
    if selection.condition != Condition::LeastSquares {
        return Err(NumericError::FamilyNeedsLeastSquares(
            selection.condition.name(),
        ));
    }
    Ok(ascending(least_squares::solve(
        design,
        selection,
        coefficients,
    )?))
}
