//! Example III: the total least squares of conditions (i) and (ii), Appendix A.
//!
//! For each λ the minimum-norm minimiser γ*(λ) of J = ½‖ψ‖² over the solved γ; λ then solves
//! P4(γ*(λ)) = λ I_x1 (row 4 of (16a)), a quadratic in λ when γ*(λ) is affine. Another member
//! of the family, γ*(λ) + Σ c_k n_k, has its own λ from the same row.

use nalgebra::DVector;

use super::{
    Discarded, NumericError, RANK_TOLERANCE, Roots, Selection, Solution, assemble_with,
    gamma_jacobian, rank_and_null_space, with_gammas,
};
use crate::assembly::{Assembled, assemble};
use crate::design::conditions::{condition_i, condition_i_scale, least_squares_residuals};
use crate::design::parameters::{GammaDesign, Unknown};

/// A minimiser of J(γ; λ) over the solved γ at fixed λ: the minimum-norm one plus `family` along
/// the canonical null-space basis (none: the minimum-norm one), with the rank of ψ's Jacobian and
/// that basis. Gauss–Newton steps with the pseudo-inverse: ψ is affine in γ when the x locations
/// are fixed, so one step is exact and the second confirms it; otherwise the fixed point is a
/// stationary point of J with those null-space coefficients.
fn least_squares_at(
    design: &GammaDesign,
    solved: &[Unknown],
    lambda: f64,
    family: &[f64],
) -> Result<Member, NumericError> {
    let psi =
        |a: &Assembled| DVector::from_column_slice(least_squares_residuals(a, lambda).as_slice());
    let mut values: Vec<f64> = solved.iter().filter_map(|p| design.get(*p)).collect();
    let mut rank = 0;
    let mut null_space = Vec::new();
    for step in 0..4 {
        let jac = gamma_jacobian(design, solved, &values, &psi);
        let f = psi(&assemble_with(design, solved, &values));
        if !(jac.iter().chain(f.iter()).all(|v| v.is_finite())) {
            return Err(NumericError::NotFinite("ψ or its Jacobian"));
        }
        (rank, null_space) = rank_and_null_space(&jac);
        // The family is defined at the design's own γ; a later step that sees another nullity
        // has left the region where ψ is affine, which is not a miscount of coefficients.
        if !family.is_empty() && family.len() != null_space.len() {
            return Err(if step == 0 {
                NumericError::FamilyLength {
                    given: family.len(),
                    nullity: null_space.len(),
                }
            } else {
                NumericError::FamilyLeftRegime {
                    given: family.len(),
                    nullity: null_space.len(),
                }
            });
        }
        // Minimum-norm γ among the minimisers of the linearised J: γ = J⁺ (J γ_c − ψ(γ_c)).
        let target = &jac * DVector::from_column_slice(&values) - f;
        let svd = jac.svd(true, true);
        let largest = svd.singular_values.max();
        let Ok(mut next) = svd.solve(&target, RANK_TOLERANCE * largest) else {
            break;
        };
        for (c, n) in family.iter().zip(&null_space) {
            next += DVector::from_column_slice(n) * *c;
        }
        let moved = next
            .iter()
            .zip(&values)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        values = next.as_slice().to_vec();
        if moved <= 1e-13 * (1.0 + values.iter().map(|v| v.abs()).fold(0.0, f64::max)) {
            break;
        }
    }
    Ok(Member {
        values,
        rank,
        null_space,
    })
}

struct Member {
    values: Vec<f64>,
    rank: usize,
    null_space: Vec<Vec<f64>>,
}

fn objective(design: &GammaDesign, solved: &[Unknown], values: &[f64], lambda: f64) -> f64 {
    0.5 * least_squares_residuals(&assemble_with(design, solved, values), lambda).norm_squared()
}

/// Relative excess of J over the minimum-norm solution's that still counts as the same minimum.
const SAME_MINIMUM: f64 = 1e-9;

/// λ from three samples of the roll row g(λ) = P4(γ(λ)) − λ I_x1, polished by secant steps on
/// the model itself, where γ(λ) is the minimiser with null-space coefficients `family` (none: the
/// minimum-norm one).
pub(super) fn solve(
    design: &GammaDesign,
    selection: &Selection,
    family: &[f64],
) -> Result<Roots, NumericError> {
    let solved = &selection.solved;
    let n = solved.len();
    let roll_row = |lambda: f64| -> Result<(f64, f64, Member), NumericError> {
        let member = least_squares_at(design, solved, lambda, family)?;
        let a = assemble_with(design, solved, &member.values);
        let roll = condition_i(&a, lambda)[3];
        Ok((roll, condition_i_scale(&a, lambda), member))
    };
    let base = assemble(&design.system());
    let lambda_scale = base.k_g1[(3, 3)] / base.m_g1[(3, 3)];
    let samples = [0.0, lambda_scale, 2.0 * lambda_scale];
    let g = samples
        .iter()
        .map(|l| roll_row(*l).map(|r| r.0))
        .collect::<Result<Vec<f64>, _>>()?;
    // g(λ) = c0 + c1 λ + c2 λ² through the three samples.
    let h = lambda_scale;
    let c0 = g[0];
    let c2 = (g[2] - 2.0 * g[1] + g[0]) / (2.0 * h * h);
    let c1 = (g[1] - g[0]) / h - c2 * h;
    let (roots, complex): (Vec<f64>, usize) = if c2.abs() <= 1e-14 * (c1.abs() * h) {
        (vec![-c0 / c1], 0)
    } else {
        let disc = c1 * c1 - 4.0 * c2 * c0;
        if disc < 0.0 {
            (vec![], 2)
        } else {
            let q = -0.5 * (c1 + c1.signum() * disc.sqrt());
            (vec![q / c2, c0 / q], 0)
        }
    };
    let mut non_positive = 0;
    let mut found = Vec::new();
    for mut lambda in roots {
        if !(lambda.is_finite() && lambda > 0.0) {
            non_positive += 1;
            continue;
        }
        // Secant polish on the model: exact when γ(λ) is affine, a correction otherwise.
        let mut prev = (lambda * (1.0 + 1e-6), roll_row(lambda * (1.0 + 1e-6))?.0);
        for _ in 0..8 {
            let current = roll_row(lambda)?.0;
            if current == prev.1 {
                break;
            }
            let next = lambda - current * (lambda - prev.0) / (current - prev.1);
            prev = (lambda, current);
            if (next - lambda).abs() <= 1e-15 * lambda.abs() {
                lambda = next;
                break;
            }
            lambda = next;
        }
        let (r, terms, member) = roll_row(lambda)?;
        let j = objective(design, solved, &member.values, lambda);
        if !family.is_empty() {
            let minimum_norm = least_squares_at(design, solved, lambda, &[])?;
            let minimum = objective(design, solved, &minimum_norm.values, lambda);
            // Round-off in ψ is of the order of ε times its terms, which bounds J from below.
            let floor = (f64::EPSILON * terms).powi(2);
            if j - minimum > SAME_MINIMUM * minimum + floor {
                return Err(NumericError::NotInFamily {
                    lambda,
                    objective: j,
                    minimum,
                });
            }
        }
        found.push(Solution {
            lambda,
            design: with_gammas(design, solved, &member.values),
            solved: member.values,
            max_residual: r.abs() / terms,
            rank: member.rank,
            nullity: n - member.rank.min(n),
            null_space: member.null_space,
            objective: Some(j),
        });
    }
    if found.is_empty() {
        return Err(NumericError::NoRealRoot {
            complex,
            non_positive,
            no_mount: 0,
            not_confirmed: 0,
        });
    }
    Ok(Roots {
        solutions: found,
        discarded: Discarded {
            complex,
            non_positive,
        },
    })
}
