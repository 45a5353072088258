//! Exact conditions: (16a) for the powertrain, (31a–e) for the frame, r(γ, λ) = K e4 − λ M e4.
//!
//! M e4 depends neither on the mount locations nor on the mount stiffnesses, so λ is eliminated by
//! projecting K e4 onto the complement of M e4: K e4 ∥ M e4, polynomial equations in the solved
//! unknowns (Eqs. 26a,b,d,e with (26c) folded in, for Example II): degree two in the locations,
//! degree three where a stiffness and a location of one mount are both solved. The selection is
//! counted first (independent equations against unknowns, λ included on both sides); the homotopy
//! then finds every root, and each real one is polished and confirmed on the assembled model itself
//! by Levenberg–Marquardt in (unknowns, λ).

use nalgebra::{DMatrix, DVector, Vector6};

use super::{
    CONFIRM_TOLERANCE, Condition, Discarded, FrameCondition, NumericError, RANK_TOLERANCE, Roots,
    Selection, Solution, assemble_with, rank_and_null_space, singular, with_gammas,
};
use crate::assembly::{Assembled, assemble};
use crate::design::conditions::{
    condition_i, condition_i_scale, frame_condition, frame_condition_scale,
};
use crate::design::homotopy;
use crate::design::levenberg_marquardt::{self, Problem, Settings, Termination};
use crate::design::parameters::{GammaDesign, Unknown};
use crate::design::polynomial::PolynomialMap;
use crate::design::printed_frame;

const ROLL: usize = 3;

pub(super) fn stiffness_column(condition: Condition, a: &Assembled) -> Vector6<f64> {
    match condition {
        Condition::Frame(FrameCondition::Derived) => a.k_g2().column(ROLL).into_owned(),
        Condition::Frame(FrameCondition::Printed) => printed_frame::column(a),
        _ => a.k_g1.column(ROLL).into_owned(),
    }
}

pub(super) fn mass_column(condition: Condition, a: &Assembled) -> Vector6<f64> {
    match condition {
        Condition::Frame(FrameCondition::Derived) => a.m_g2.column(ROLL).into_owned(),
        Condition::Frame(FrameCondition::Printed) => printed_frame::mass_column(a),
        _ => a.m_g1.column(ROLL).into_owned(),
    }
}

/// The solved condition and the size of its terms: for the model's conditions the ground truth
/// of `conditions`, for the printed frame condition the print's own equations.
pub(super) fn residual(condition: Condition, a: &Assembled, lambda: f64) -> (Vector6<f64>, f64) {
    match condition {
        Condition::Frame(FrameCondition::Derived) => {
            (frame_condition(a, lambda), frame_condition_scale(a, lambda))
        }
        Condition::Frame(FrameCondition::Printed) => printed_frame::condition(a, lambda),
        _ => (condition_i(a, lambda), condition_i_scale(a, lambda)),
    }
}

/// Total degree of K e4 in the solved unknowns: Eᵀ K E (Eq. 9) is quadratic in a mount's location
/// and linear in its stiffnesses, and one mount's terms never multiply another's, so the degree is
/// three exactly when some mount has both a stiffness and a location solved.
fn model_degree(solved: &[Unknown]) -> usize {
    let both = solved.iter().any(|p| {
        matches!(p, Unknown::Stiffness(_))
            && solved
                .iter()
                .any(|q| q.location().is_some() && q.mount() == p.mount())
    });
    if both { 3 } else { 2 }
}

/// The sampling step (and the unit of the scaled offsets z): one γ for a location, the design's
/// own value for a stiffness, so that both kinds of unknown are of order one (N/m next to γ ≈ 1).
pub(super) fn scales(solved: &[Unknown], center: &[f64]) -> Vec<f64> {
    solved
        .iter()
        .zip(center)
        .map(|(p, v)| match p {
            Unknown::Location(_) => 1.0,
            Unknown::Stiffness(_) => v.abs().max(1.0),
        })
        .collect()
}

/// λ from the roll equations at a point where K e4 ∥ M e4: the projection of K e4 onto M e4.
fn lambda_at(condition: Condition, a: &Assembled) -> f64 {
    let m = mass_column(condition, a);
    stiffness_column(condition, a).dot(&m) / m.norm_squared()
}

/// The selection's equations with λ eliminated, in the scaled offsets of the solved unknowns,
/// once the selection is known to determine isolated roots: as many independent equations as
/// unknowns, each unknown entering, the Jacobian regular at generic points.
pub(super) fn equations(
    design: &GammaDesign,
    selection: &Selection,
) -> Result<PolynomialMap, NumericError> {
    let condition = selection.condition;
    if condition == Condition::Frame(FrameCondition::Printed) {
        let a = assemble(&design.system());
        printed_frame::applicable(&a.frame_mounts, &a.suspension)?;
    }
    let name = condition.name();
    let solved = &selection.solved;
    let n = solved.len();
    let m = mass_column(condition, &assemble(&design.system()));
    let center: Vec<f64> = solved.iter().filter_map(|p| design.get(*p)).collect();
    let k = PolynomialMap::from_samples(
        &|g| {
            let a = assemble_with(design, solved, g);
            DVector::from_column_slice(stiffness_column(condition, &a).as_slice())
        },
        &center,
        &scales(solved, &center),
        model_degree(solved),
    );
    if k.coefficients().iter().any(|v| !v.is_finite()) {
        return Err(NumericError::NotFinite(
            "K e4 sampled around the design's locations",
        ));
    }
    // The independent equations orthogonal to M e4: left singular vectors of P C, where C holds
    // the coefficients of K e4 and P = I − m̂ m̂ᵀ.
    let m_hat = m.normalize();
    let projector = DMatrix::<f64>::identity(6, 6)
        - DMatrix::from_column_slice(6, 1, m_hat.as_slice())
            * DMatrix::from_row_slice(1, 6, m_hat.as_slice());
    let projected = &projector * k.coefficients();
    let svd = projected.clone().svd(true, false);
    let largest = svd.singular_values.max();
    let Some(u) = svd.u else {
        let everything: Vec<Vec<f64>> = (0..n)
            .map(|j| (0..n).map(|i| f64::from(u8::from(i == j))).collect())
            .collect();
        return Err(singular(solved, &everything));
    };
    let independent: Vec<usize> = (0..svd.singular_values.len())
        .filter(|i| svd.singular_values[*i] > RANK_TOLERANCE * largest)
        .collect();
    let w = DMatrix::from_fn(independent.len(), 6, |r, c| u[(c, independent[r])]);
    let equations = k.combined(&(w * &projector)).normalized();
    for (j, p) in solved.iter().enumerate() {
        if !equations.depends_on(j) {
            return Err(NumericError::DoesNotEnter(*p, name));
        }
    }
    // Independent equations: the rank of the coefficient matrix, which is the rank of the
    // residuals evaluated at generic points; rows that vanish identically (row 1 of (16a) for
    // mounts in the mounting plane) have no coefficients and do not count. The row along M e4,
    // which gives λ, is one more equation for the one more unknown λ.
    let r = equations.components();
    if r < n {
        return Err(NumericError::Underdetermined {
            condition: name,
            equations: r + 1,
            unknowns: n + 1,
        });
    }
    if r > n {
        return Err(NumericError::Overdetermined {
            condition: name,
            equations: r + 1,
            unknowns: n + 1,
        });
    }
    let (rank, null_space) = generic_rank(&equations);
    if rank < n {
        return Err(singular(solved, &null_space));
    }
    Ok(equations)
}

pub(super) fn solve(design: &GammaDesign, selection: &Selection) -> Result<Roots, NumericError> {
    let solved = &selection.solved;
    let n = solved.len();
    let equations = equations(design, selection)?;
    let (roots, complex) = homotopy::real_roots(&equations);
    let mut non_positive = 0;
    let mut no_mounts = 0;
    let mut not_confirmed = 0;
    let mut not_all_equations = 0;
    let mut found: Vec<Solution> = Vec::new();
    let mut singular_at = None;
    for z in roots {
        let zc = DVector::from_iterator(n, z.iter().map(|v| (*v).into()));
        if equations.eval(&z).amax() > 1e-8 * equations.term_size(&zc) {
            not_all_equations += 1;
            continue;
        }
        let Some(solution) = confirm(design, selection, &equations, &z) else {
            not_confirmed += 1;
            continue;
        };
        // A root with a stiffness ≤ 0 is no mount, as one with λ ≤ 0 is no roll mode.
        let no_mount = solved
            .iter()
            .zip(&solution.solved)
            .any(|(p, v)| matches!(p, Unknown::Stiffness(_)) && *v <= 0.0);
        if solution.lambda <= 0.0 {
            non_positive += 1;
            continue;
        }
        if no_mount {
            no_mounts += 1;
            continue;
        }
        let z_star = equations.z_of(&solution.solved);
        let (rank, null_space) = rank_and_null_space(&equations.jacobian(&z_star));
        if rank < n {
            singular_at = Some(null_space);
            continue;
        }
        let duplicate = found.iter().any(|s| same_root(&equations, s, &solution));
        if !duplicate {
            found.push(Solution {
                rank,
                nullity: n - rank,
                null_space,
                ..solution
            });
        }
    }
    if !found.is_empty() {
        return Ok(Roots {
            solutions: found,
            // `solve` reports both kinds as non-positive roots.
            discarded: Discarded {
                complex,
                non_positive: non_positive + no_mounts,
            },
        });
    }
    if let Some(null_space) = singular_at {
        return Err(singular(solved, &null_space));
    }
    Err(NumericError::NoRealRoot {
        complex,
        non_positive,
        no_mount: no_mounts,
        not_confirmed: not_confirmed + not_all_equations,
    })
}

/// Rank of the equations' Jacobian at generic points, with the null space at the design's own γ
/// (z = 0) unless the rank is larger elsewhere. The solved γ enter polynomially, so a Jacobian
/// rank deficient at generic points is rank deficient everywhere, and then no root is isolated:
/// there is none, or a family of them.
fn generic_rank(equations: &PolynomialMap) -> (usize, Vec<Vec<f64>>) {
    let n = equations.variables();
    let at = |k: usize| {
        let z: Vec<f64> = (0..n)
            .map(|j| 0.5 * (1.3 + 2.1 * j as f64 + 0.9 * k as f64).cos())
            .collect();
        rank_and_null_space(&equations.jacobian(&z))
    };
    let mut best = rank_and_null_space(&equations.jacobian(&vec![0.0; n]));
    for k in 1..3 {
        let other = at(k);
        if other.0 > best.0 {
            best = other;
        }
    }
    best
}

/// Two roots are one when λ and every unknown in its scaled unit agree.
fn same_root(equations: &PolynomialMap, a: &Solution, b: &Solution) -> bool {
    let (za, zb) = (equations.z_of(&a.solved), equations.z_of(&b.solved));
    let size = za.iter().map(|v| v.abs()).fold(1.0, f64::max);
    (a.lambda - b.lambda).abs() <= 1e-7 * a.lambda.abs()
        && za
            .iter()
            .zip(&zb)
            .all(|(x, y)| (x - y).abs() <= 1e-7 * size)
}

/// Polishes a root z of the polynomial on the assembled model in (unknowns, λ) and keeps it only if the
/// model's own residual vanishes relative to its terms. Rank fields are filled in by the caller.
fn confirm(
    design: &GammaDesign,
    selection: &Selection,
    equations: &PolynomialMap,
    z: &[f64],
) -> Option<Solution> {
    let n = selection.solved.len();
    let unit = equations.x_of(&vec![1.0; n]);
    let origin = equations.x_of(&vec![0.0; n]);
    let typical: Vec<f64> = unit
        .iter()
        .zip(&origin)
        .map(|(u, o)| (u - o).abs())
        .collect();
    polish(design, selection, &equations.x_of(z), &typical)
}

/// Levenberg–Marquardt on the assembled model's residual r(u, λ) from the solved values `gamma`
/// (λ starts at the projection of K e4 onto M e4 there, whatever produced `gamma`), with
/// `typical` the unit of each unknown. The polished root when it converged with the model's
/// residual within [`CONFIRM_TOLERANCE`] of its terms. Rank fields are filled in by the caller.
pub(super) fn polish(
    design: &GammaDesign,
    selection: &Selection,
    gamma: &[f64],
    typical: &[f64],
) -> Option<Solution> {
    let condition = selection.condition;
    let solved = &selection.solved;
    let n = solved.len();
    let lambda0 = lambda_at(condition, &assemble_with(design, solved, gamma));
    let f = |x: &DVector<f64>| -> DVector<f64> {
        let a = assemble_with(design, solved, &x.as_slice()[..n]);
        DVector::from_column_slice(residual(condition, &a, x[n]).0.as_slice())
    };
    let typical = DVector::from_fn(n + 1, |i, _| if i < n { typical[i] } else { lambda0.abs() });
    let scale = residual(condition, &assemble_with(design, solved, gamma), lambda0).1;
    let problem = Problem {
        residual: &f,
        typical_x: typical,
        residual_scale: scale,
    };
    let start = DVector::from_iterator(n + 1, gamma.iter().copied().chain([lambda0]));
    let out = levenberg_marquardt::solve(&problem, start, &Settings::default());
    if !matches!(out.termination, Termination::Residual | Termination::Step) {
        return None;
    }
    let values = out.x.as_slice()[..n].to_vec();
    let lambda = out.x[n];
    let candidate = with_gammas(design, solved, &values);
    let (r, terms) = residual(condition, &assemble(&candidate.system()), lambda);
    let relative = r.amax() / terms;
    (relative <= CONFIRM_TOLERANCE && lambda.is_finite()).then_some(Solution {
        lambda,
        solved: values,
        design: candidate,
        max_residual: relative,
        rank: 0,
        nullity: 0,
        null_space: Vec::new(),
        objective: None,
    })
}
