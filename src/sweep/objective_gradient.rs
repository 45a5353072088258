//! The exact gradient of `optimize`'s smooth objectives at one solved root, with respect to the
//! swept (fixed) parameters q, inside a region where the chosen root, its feasibility and the
//! coupled roll mode do not switch.
//!
//! The solved values move with q: ∂(u, λ)/∂q by implicit differentiation at the root, on the
//! kernel's own generated linearisation when a kernel found the root (`design::kernel_sensitivity`),
//! on the assembled model's decoupling condition otherwise (`design::sensitivity`). Ω_TRA = √λ / 2π follows from ∂λ/∂q. The score
//! (the θx energy fraction of the coupled mode with the largest such share, `sweep::score`)
//! goes through the 12-DOF generalized symmetric eigenproblem K φ = λ M φ (Eq. 15), with
//!
//!   dK/dq = ∂K/∂q + Σ_j ∂K/∂u_j ∂u_j/∂q   (and dM likewise),
//!
//! ∂K/∂q and ∂K/∂u_j by central differences of the assembly: exact up to rounding for a location,
//! a stiffness and r_g1,g2 (K is quadratic in one mount's location, Eq. 9, and linear in its
//! stiffnesses, Eq. 5), Richardson-extrapolated for angles and inertia entries. The eigenvector
//! derivative is Fox–Kapoor's modal expansion over all 12 mass-normalised modes (complete, so
//! exact):
//!
//!   dλ_i = φ_iᵀ (dK − λ_i dM) φ_i,
//!   dφ_i = −½ (φ_iᵀ dM φ_i) φ_i + Σ_{j≠i} φ_jᵀ (dK − λ_i dM) φ_i / (λ_i − λ_j) φ_j,
//!
//! and the share e = φ_3 (M φ)_3 / φᵀ M φ is differentiated by the quotient rule. Where the roll
//! mode is not isolated (another mode's θx share or eigenvalue is within rounding of its own) the
//! score has no derivative and none is returned. Response peaks (`peak:DOF`) are left
//! gradient-free: the peak frequency is a grid point of the spectrum and the peaking mode switches.

use nalgebra::{DMatrix, DVector};

use crate::analysis::modal;
use crate::assembly::assemble;
use crate::design::kernel_sensitivity::{self, KernelEquations};
use crate::design::numeric::Selection;
use crate::design::parameters::{GammaDesign, Unknown};
use crate::design::perturb;
use crate::design::sensitivity::{self, Method, SensitivityError, as_parameter, difference};
use crate::sweep::parameter::SweepParameter;

/// θx of the powertrain in the 12-DOF order of Eq. (15).
const THETA_X: usize = 3;

/// Below this gap in θx share (a fraction) or relative eigenvalue gap the roll mode is taken as
/// switching: the derivative's denominators λ_i − λ_j and the choice of the mode both fail.
const MODE_GAP: f64 = 1e-9;

/// The objectives' values and derivatives at one root, in the order of the swept parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectiveGradient {
    /// θx energy fraction of the coupled roll mode, in [0, 1].
    pub score: f64,
    pub d_score: Vec<f64>,
    pub omega_hz: f64,
    pub d_omega_hz: Vec<f64>,
    /// The coupled mode the score follows (ascending in frequency), and its lead in θx share
    /// over the next mode: how far the choice is from switching.
    pub mode: usize,
    pub mode_lead: f64,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NoGradient {
    #[error(
        "the peak objective is gradient-free: its peak sits on a frequency grid point and the \
         peaking mode switches"
    )]
    Peak,
    #[error(
        "a swept powertrain inertia entry turns Γ_TRA, and each design is rebuilt from the \
         source with its γ relative to the new frame: no derivative at fixed γ applies"
    )]
    Rebuilt,
    #[error(
        "a least-squares root is the minimum-norm member of a family of solutions, not an \
         isolated root that moves smoothly with the fixed parameters; use --method nelder-mead"
    )]
    LeastSquares,
    #[error("the condition the evaluator solves is not known (`Problem::with_selection`)")]
    NoCondition,
    #[error("the design of the candidate cannot be built")]
    NoDesign,
    #[error(transparent)]
    Sensitivity(#[from] SensitivityError),
    #[error("the solved value `{0}` is not one of the condition's unknowns")]
    NotSolved(Unknown),
    #[error(
        "the coupled roll mode is not isolated here (θx share lead {lead:.1e}, eigenvalue gap \
         {gap:.1e}): the score switches modes"
    )]
    ModeSwitch { lead: f64, gap: f64 },
}

/// K and M of the 12-DOF model as one vector (K's 144 entries, then M's).
fn stacked(design: &GammaDesign) -> DVector<f64> {
    let a = assemble(&design.system());
    DVector::from_iterator(288, a.k.iter().chain(a.m.iter()).copied())
}

/// d(K, M)/dp at fixed everything else, by the method the parameter's entry into K allows.
fn d_stacked(design: &GammaDesign, p: SweepParameter) -> Result<DVector<f64>, NoGradient> {
    let value = perturb::get(design, p).ok_or(SensitivityError::UnknownParameter(p))?;
    let method = if perturb::residual_is_quadratic(p) {
        Method::ExactDifference
    } else {
        Method::Richardson
    };
    let at = |v: f64| {
        let mut d = design.clone();
        perturb::set(&mut d, p, v);
        stacked(&d)
    };
    Ok(difference(
        &at,
        value,
        perturb::step(design, p, value),
        method,
    ))
}

fn unstack(v: &DVector<f64>) -> (DMatrix<f64>, DMatrix<f64>) {
    (
        DMatrix::from_column_slice(12, 12, &v.as_slice()[..144]),
        DMatrix::from_column_slice(12, 12, &v.as_slice()[144..]),
    )
}

/// The coupled mode with the largest θx share, its share and its lead over the next.
pub fn roll_mode(analysis: &modal::ModalAnalysis) -> Option<(usize, f64, f64)> {
    let shares: Vec<f64> = analysis
        .modes
        .iter()
        .map(|m| m.energy_percent[THETA_X] / 100.0)
        .collect();
    let (i, best) = shares
        .iter()
        .copied()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(&b.1))?;
    let next = shares
        .iter()
        .enumerate()
        .filter(|(j, _)| *j != i)
        .map(|(_, s)| *s)
        .fold(f64::NEG_INFINITY, f64::max);
    Some((i, best, best - next))
}

/// The gradient at the root (`design` with its solved values in place, `lambda`) of
/// `selection`, whose solved values the evaluator reports in the order `solved`, with respect
/// to `swept`; ∂(u, λ)/∂q from `kernel`'s equations when a kernel found the root.
pub fn at_root(
    design: &GammaDesign,
    selection: &Selection,
    solved: &[Unknown],
    lambda: f64,
    swept: &[SweepParameter],
    kernel: Option<&KernelEquations>,
) -> Result<ObjectiveGradient, NoGradient> {
    let roots = match kernel {
        Some(k) => kernel_sensitivity::at_root(design, selection, lambda, swept, k)?,
        None => sensitivity::at_root(design, selection, lambda, swept)?,
    };
    // ∂u_j/∂q_i for the evaluator's solved values, rows by swept parameter.
    let position: Vec<usize> = solved
        .iter()
        .map(|u| {
            selection
                .solved
                .iter()
                .position(|s| s == u)
                .ok_or(NoGradient::NotSolved(*u))
        })
        .collect::<Result<_, _>>()?;
    let d_lambda: Vec<f64>;
    let d_solved: Vec<Vec<f64>>;
    {
        let of = |p: &SweepParameter| {
            roots
                .parameters
                .iter()
                .find(|s| s.parameter == *p)
                .ok_or(SensitivityError::UnknownParameter(*p))
        };
        let found: Vec<_> = swept.iter().map(of).collect::<Result<_, _>>()?;
        d_lambda = found.iter().map(|s| s.d_lambda).collect();
        d_solved = found
            .iter()
            .map(|s| position.iter().map(|&j| s.d_solved[j]).collect())
            .collect();
    }
    let omega_hz = lambda.sqrt() / std::f64::consts::TAU;
    let d_omega_hz = d_lambda
        .iter()
        .map(|d| d / (4.0 * std::f64::consts::PI * lambda.sqrt()))
        .collect();

    let analysis = modal::coupled(&assemble(&design.system()));
    let (i, _, lead) = roll_mode(&analysis).ok_or(NoGradient::NoDesign)?;
    let lambda_i = analysis.modes[i].eigenvalue_rad2_per_s2;
    let largest = analysis
        .modes
        .iter()
        .map(|m| m.eigenvalue_rad2_per_s2)
        .fold(0.0, f64::max);
    let gap = analysis
        .modes
        .iter()
        .enumerate()
        .filter(|(j, _)| *j != i)
        .map(|(_, m)| (lambda_i - m.eigenvalue_rad2_per_s2).abs() / largest)
        .fold(f64::INFINITY, f64::min);
    if lead < MODE_GAP || gap < MODE_GAP {
        return Err(NoGradient::ModeSwitch { lead, gap });
    }
    let a = assemble(&design.system());
    let m = DMatrix::from_column_slice(12, 12, a.m.as_slice());
    let phi: Vec<&DVector<f64>> = analysis.modes.iter().map(|m| &m.shape).collect();
    let phi_i = phi[i];
    let m_phi = &m * phi_i;
    let total = phi_i.dot(&m_phi);
    let score = phi_i[THETA_X] * m_phi[THETA_X] / total;

    let d_by_solved: Vec<DVector<f64>> = solved
        .iter()
        .map(|u| d_stacked(design, as_parameter(*u)))
        .collect::<Result<_, _>>()?;
    let mut d_score = Vec::with_capacity(swept.len());
    for (q, du) in swept.iter().zip(&d_solved) {
        let mut total_d = d_stacked(design, *q)?;
        for (d_u, by_u) in du.iter().zip(&d_by_solved) {
            total_d += by_u * *d_u;
        }
        let (dk, dm) = unstack(&total_d);
        let shifted = &dk - &dm * lambda_i;
        let f = &shifted * phi_i;
        let mut d_phi = phi_i * (-0.5 * phi_i.dot(&(&dm * phi_i)));
        for (j, phi_j) in phi.iter().enumerate() {
            if j != i {
                let eigenvalue_j = analysis.modes[j].eigenvalue_rad2_per_s2;
                d_phi += *phi_j * (phi_j.dot(&f) / (lambda_i - eigenvalue_j));
            }
        }
        let d_m_phi = &dm * phi_i + &m * &d_phi;
        let d_numerator = d_phi[THETA_X] * m_phi[THETA_X] + phi_i[THETA_X] * d_m_phi[THETA_X];
        let d_total = 2.0 * d_phi.dot(&m_phi) + phi_i.dot(&(&dm * phi_i));
        d_score.push(d_numerator / total - score * d_total / total);
    }
    Ok(ObjectiveGradient {
        score,
        d_score,
        omega_hz,
        d_omega_hz,
        mode: i,
        mode_lead: lead,
    })
}

#[cfg(test)]
mod tests {
    use crate::analysis::modal;
    use crate::assembly::assemble;
    use crate::sweep::feasibility::{Bounds, Feasibility};
    use crate::sweep::optimize::{Candidate, Objective, Problem};
    use crate::sweep::parameter::SweepParameter;
    use crate::sweep::space::{DesignSpace, Sampling, SweepAxis};

    use super::{KernelEquations, NoGradient, roll_mode};

    /// The root index and the coupled roll mode of a candidate: what must not switch between
    /// the points of a difference.
    fn branch(problem: &Problem<'_>, c: &Candidate) -> (usize, usize) {
        let design = problem.design(&c.values, &c.solved).expect("design");
        let analysis = modal::coupled(&assemble(&design.system()));
        (c.root, roll_mode(&analysis).expect("modes").0)
    }

    /// The exact gradient of the score and of Ω_TRA against Richardson-extrapolated central
    /// differences of the objective itself (each point solved by the kernel, or the numeric
    /// solver, and judged as the optimiser judges it) at random designs of Example II over two
    /// locations and a stiffness: the solved values' derivatives from the kernel's linearisation
    /// or from the assembled model. A point whose differences see another root or another roll
    /// mode is a switch: skipped and counted, and most points must be compared.
    fn gradient_matches_differences_of_the_objective_on_example_ii(numeric: bool, points: usize) {
        let plan = crate::sweep::setup::preset(2).expect("Example II");
        let axes: Vec<SweepAxis> = ["gy_m3=0.5:1.0", "gz_m3=0.6:1.2", "kz_m2_n_per_m=6e5:1.1e6"]
            .iter()
            .map(|s| s.parse().expect("axis"))
            .collect();
        let swept: Vec<SweepParameter> = axes.iter().map(|a| a.parameter).collect();
        let variation = plan.variation(swept.clone()).expect("variation");
        let evaluator = plan.evaluator(numeric, &variation).expect("evaluator");
        assert_eq!(
            KernelEquations::named(evaluator.name()).is_some(),
            !numeric,
            "{}",
            evaluator.name()
        );
        let feasibility =
            Feasibility::new(&plan.design, &swept, evaluator.solved(), Bounds::default())
                .expect("feasibility");
        let problem = Problem::new(
            evaluator.as_ref(),
            &variation,
            &feasibility,
            &axes,
            Objective::Score,
            None,
        )
        .with_selection(plan.selection.clone());
        let space = DesignSpace::new(
            axes.clone(),
            Sampling::LatinHypercube {
                count: points as u64,
                seed: 11,
            },
        )
        .expect("space");
        let (mut compared, mut switches, mut infeasible) = (0, 0, 0);
        let mut worst = (0.0f64, 0.0f64);
        for k in 0..points {
            let mut x = vec![0.0; axes.len()];
            space.values(k as u64, &mut x);
            let Some(c) = problem.judge(&x) else {
                infeasible += 1;
                continue;
            };
            let g = match problem.gradient(&c) {
                Ok(g) => g,
                Err(NoGradient::ModeSwitch { .. }) => {
                    switches += 1;
                    continue;
                }
                Err(e) => panic!("no gradient at {x:?}: {e}"),
            };
            assert!((g.score - c.objective).abs() <= 1e-12, "{g:?} vs {c:?}");
            assert!((g.omega_hz - c.omega_hz()).abs() <= 1e-9 * c.omega_hz());
            let at = |i: usize, h: f64| {
                let mut y = x.clone();
                y[i] += h;
                problem.judge(&y)
            };
            let mut fd_score = Vec::new();
            let mut fd_omega = Vec::new();
            let mut switched = false;
            for (i, a) in axes.iter().enumerate() {
                let h = 1e-4 * (a.hi - a.lo);
                let ends: Vec<Candidate> = [h, -h, 0.5 * h, -0.5 * h]
                    .iter()
                    .filter_map(|s| at(i, *s))
                    .collect();
                if ends.len() < 4
                    || ends
                        .iter()
                        .any(|e| branch(&problem, e) != branch(&problem, &c))
                {
                    switched = true;
                    break;
                }
                let richardson = |f: &dyn Fn(&Candidate) -> f64| {
                    let wide = (f(&ends[0]) - f(&ends[1])) / (2.0 * h);
                    let narrow = (f(&ends[2]) - f(&ends[3])) / h;
                    (4.0 * narrow - wide) / 3.0
                };
                fd_score.push(richardson(&|e| e.objective));
                fd_omega.push(richardson(&|e| e.omega_hz()));
            }
            if switched {
                switches += 1;
                continue;
            }
            compared += 1;
            // Per unit width of each axis, so that a γ and a stiffness weigh alike.
            let relative = |exact: &[f64], fd: &[f64]| {
                let w = |i: usize| axes[i].hi - axes[i].lo;
                let scale = fd
                    .iter()
                    .enumerate()
                    .map(|(i, d)| (d * w(i)).abs())
                    .fold(0.0, f64::max);
                exact
                    .iter()
                    .zip(fd)
                    .enumerate()
                    .map(|(i, (e, d))| ((e - d) * w(i)).abs() / scale)
                    .fold(0.0, f64::max)
            };
            let (rs, ro) = (
                relative(&g.d_score, &fd_score),
                relative(&g.d_omega_hz, &fd_omega),
            );
            worst = (worst.0.max(rs), worst.1.max(ro));
            assert!(
                rs <= 1e-5,
                "score at {x:?}: {:?} vs {fd_score:?} ({rs:.1e})",
                g.d_score
            );
            assert!(
                ro <= 1e-5,
                "Ω at {x:?}: {:?} vs {fd_omega:?} ({ro:.1e})",
                g.d_omega_hz
            );
        }
        eprintln!(
            "{compared} compared, {switches} near a switch, {infeasible} infeasible; worst \
             relative error score {:.1e}, Ω {:.1e}",
            worst.0, worst.1
        );
        assert!(compared * 4 >= 3 * points, "{compared} of {points}");
    }

    #[test]
    fn the_gradient_on_the_kernel_path_matches_differences_of_the_objective() {
        gradient_matches_differences_of_the_objective_on_example_ii(false, 24);
    }

    /// Fewer points: each is a dozen numeric solves.
    #[test]
    fn the_gradient_on_the_model_path_matches_differences_of_the_objective() {
        gradient_matches_differences_of_the_objective_on_example_ii(true, 8);
    }

    /// The peak objectives have no gradient, and say so.
    #[test]
    fn a_peak_objective_is_gradient_free() {
        let plan = crate::sweep::setup::preset(2).expect("Example II");
        let axes: Vec<SweepAxis> = vec!["gy_m3=0.5:1.0".parse().expect("axis")];
        let swept: Vec<SweepParameter> = axes.iter().map(|a| a.parameter).collect();
        let variation = plan.variation(swept.clone()).expect("variation");
        let evaluator = plan.evaluator(false, &variation).expect("kernel");
        let feasibility =
            Feasibility::new(&plan.design, &swept, evaluator.solved(), Bounds::default())
                .expect("feasibility");
        let problem = Problem::new(
            evaluator.as_ref(),
            &variation,
            &feasibility,
            &axes,
            Objective::Peak(1),
            None,
        )
        .with_selection(plan.selection.clone());
        assert_eq!(problem.gradient_unavailable(), Some(NoGradient::Peak));
    }
}
