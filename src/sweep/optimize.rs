//! Choosing fixed parameters within their ranges so that a solved design is best: the roots of
//! each candidate come from the sweep's evaluator (kernel or numeric solver), each root is judged
//! as the sweep judges it (`--bounds`, mounts outside the body) and, with a band, by Ω_TRA; the
//! candidate's value is its best feasible root's objective. Multi-start: a short Latin-hypercube
//! sweep of the box, then a local run from each of its best designs.
//!
//! The score is smooth wherever the chosen root, its feasibility and the coupled roll mode do not
//! switch, and there `sweep::objective_gradient` gives its exact gradient (implicit
//! differentiation of the root, Fox–Kapoor through the 12-DOF eigenproblem). The gradient run is
//! L-BFGS (argmin) with an Armijo backtracking line search in the variables z of the smooth
//! change x = lo + (hi − lo)(1 + sin z)/2, which keeps every candidate in the box without a
//! projection; an Ω_TRA band enters as a quadratic penalty on the root chosen without it (from
//! ∂λ/∂q), and only candidates inside the band count as results. Where the objective switches the
//! function has a kink, not a gradient: the line search then stalls, and a run ends when its step
//! falls below [`STALLED_STEP`] or when the gradient is undefined; the best candidate it judged
//! stays. The peak objectives, piecewise by construction (a grid point of the spectrum, the
//! peaking mode switches), least-squares conditions (a minimum-norm member of a family, not an
//! isolated root), a swept powertrain inertia entry (its designs are rebuilt in the turned
//! Γ_TRA) and starts without a gradient run bounded Nelder–Mead (argmin), with a penalty outside
//! the box and on designs without a feasible root.

use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

use argmin::core::{CostFunction, Error, Executor, Gradient, State};
use argmin::solver::linesearch::BacktrackingLineSearch;
use argmin::solver::linesearch::condition::ArmijoCondition;
use argmin::solver::neldermead::NelderMead;
use argmin::solver::quasinewton::LBFGS;
use rayon::prelude::*;

use crate::analysis::frf::{self, DOF_NAMES, FrfSettings};
use crate::assembly::assemble;
use crate::design::kernel_sensitivity::KernelEquations;
use crate::design::numeric::{Condition, Selection};
use crate::design::parameters::GammaDesign;
use crate::sweep::evaluator::{DesignEvaluator, Root};
use crate::sweep::feasibility::Feasibility;
use crate::sweep::objective_gradient::{self, NoGradient, ObjectiveGradient};
use crate::sweep::score::roll_energy_fraction;
use crate::sweep::space::{DesignSpace, Sampling, SpaceError, SweepAxis};
use crate::sweep::variation::Variation;

/// What is optimised.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Objective {
    /// Maximise the θx energy fraction of the coupled roll mode (`sweep --score`).
    Score,
    /// Minimise the peak in dB (re 1 mm, 1 deg) of one DOF of the FRF of the coupled model under
    /// the `frf` defaults (1 N·m about x', 0–70 Hz, 701 points).
    Peak(usize),
}

impl std::str::FromStr for Objective {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let s = s.trim();
        if s == "score" {
            return Ok(Objective::Score);
        }
        if let Some(dof) = s.strip_prefix("peak:")
            && let Some(i) = DOF_NAMES.iter().position(|d| *d == dof)
        {
            return Ok(Objective::Peak(i));
        }
        Err(format!(
            "`{s}` is not an objective (available: score, peak:{})",
            DOF_NAMES.join(", peak:")
        ))
    }
}

impl std::fmt::Display for Objective {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Objective::Score => write!(f, "score"),
            Objective::Peak(i) => write!(f, "peak:{}", DOF_NAMES[*i]),
        }
    }
}

impl Objective {
    /// Whether larger values are better.
    pub fn maximises(self) -> bool {
        self == Objective::Score
    }

    fn value(self, design: &GammaDesign) -> Option<f64> {
        match self {
            Objective::Score => roll_energy_fraction(design),
            Objective::Peak(dof) => {
                let spectrum =
                    frf::modal_superposition(&assemble(&design.system()), &FrfSettings::default());
                let (_, peak) = frf::peak(&spectrum.magnitude_db(), dof)?;
                peak.is_finite().then_some(peak)
            }
        }
    }
}

/// The local method of each run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    NelderMead,
    /// L-BFGS on the exact gradient; refused for an objective without one.
    Gradient,
    /// The gradient where the objective has one, Nelder–Mead otherwise.
    Auto,
}

impl std::str::FromStr for Method {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim() {
            "nelder-mead" => Ok(Method::NelderMead),
            "gradient" => Ok(Method::Gradient),
            "auto" => Ok(Method::Auto),
            other => Err(format!(
                "`{other}` is not a method (available: nelder-mead, gradient, auto)"
            )),
        }
    }
}

impl Method {
    pub fn name(self) -> &'static str {
        match self {
            Method::NelderMead => "nelder-mead",
            Method::Gradient => "gradient",
            Method::Auto => "auto",
        }
    }
}

/// A judged candidate: the swept values and its best feasible root.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    pub values: Vec<f64>,
    /// 0 = the lowest root of the design.
    pub root: usize,
    pub lambda: f64,
    pub solved: Vec<f64>,
    /// The objective in its own sense (score, or dB).
    pub objective: f64,
}

impl Candidate {
    pub fn omega_hz(&self) -> f64 {
        self.lambda.sqrt() / (2.0 * std::f64::consts::PI)
    }
}

pub struct Problem<'a> {
    pub evaluator: &'a dyn DesignEvaluator,
    pub variation: &'a Variation,
    pub feasibility: &'a Feasibility,
    pub axes: &'a [SweepAxis],
    pub objective: Objective,
    /// Ω_TRA of the chosen root must lie in [lo, hi] Hz.
    pub band_hz: Option<(f64, f64)>,
    /// The condition the evaluator solves, for gradients; none without it.
    selection: Option<Selection>,
    /// The evaluator's kernel, whose linearisation gives the solved values' derivatives.
    kernel: Option<KernelEquations>,
    evaluations: AtomicU64,
    gradients: AtomicU64,
}

/// Costs of candidates outside the box or without a feasible root: above any objective, and
/// growing with the distance to the box so that the simplex is pushed back into it.
const INFEASIBLE: f64 = 1e6;

impl<'a> Problem<'a> {
    pub fn new(
        evaluator: &'a dyn DesignEvaluator,
        variation: &'a Variation,
        feasibility: &'a Feasibility,
        axes: &'a [SweepAxis],
        objective: Objective,
        band_hz: Option<(f64, f64)>,
    ) -> Self {
        Self {
            evaluator,
            variation,
            feasibility,
            axes,
            objective,
            band_hz,
            selection: None,
            kernel: KernelEquations::named(evaluator.name()),
            evaluations: AtomicU64::new(0),
            gradients: AtomicU64::new(0),
        }
    }

    /// Gradients from the condition `selection`, which the evaluator solves.
    pub fn with_selection(mut self, selection: Selection) -> Self {
        self.selection = Some(selection);
        self
    }

    /// Designs solved and judged so far.
    pub fn evaluations(&self) -> u64 {
        self.evaluations.load(Ordering::Relaxed)
    }

    /// Gradients computed so far.
    pub fn gradient_evaluations(&self) -> u64 {
        self.gradients.load(Ordering::Relaxed)
    }

    /// Why the objective has no gradient on any candidate, if it has none.
    pub fn gradient_unavailable(&self) -> Option<NoGradient> {
        if let Objective::Peak(_) = self.objective {
            Some(NoGradient::Peak)
        } else if self.variation.rebuilds() {
            Some(NoGradient::Rebuilt)
        } else if self.selection.is_none() {
            Some(NoGradient::NoCondition)
        } else if self
            .selection
            .as_ref()
            .is_some_and(|s| s.condition == Condition::LeastSquares)
        {
            Some(NoGradient::LeastSquares)
        } else {
            None
        }
    }

    /// The exact gradient of the score and Ω_TRA at the candidate's root, with respect to the
    /// swept values.
    pub fn gradient(&self, c: &Candidate) -> Result<ObjectiveGradient, NoGradient> {
        if let Some(why) = self.gradient_unavailable() {
            return Err(why);
        }
        let Some(selection) = &self.selection else {
            return Err(NoGradient::NoCondition);
        };
        self.gradients.fetch_add(1, Ordering::Relaxed);
        let design = self
            .design(&c.values, &c.solved)
            .ok_or(NoGradient::NoDesign)?;
        objective_gradient::at_root(
            &design,
            selection,
            self.evaluator.solved(),
            c.lambda,
            self.variation.swept(),
            self.kernel.as_ref(),
        )
    }

    /// The design of `values` with the solved values of a root in place.
    pub fn design(&self, values: &[f64], solved: &[f64]) -> Option<GammaDesign> {
        let mut design = self.variation.design(values).ok()?;
        for (p, v) in self.evaluator.solved().iter().zip(solved) {
            design.set(*p, *v);
        }
        Some(design)
    }

    /// The best feasible root of the design of `values` (inside the box), if any.
    pub fn judge(&self, values: &[f64]) -> Option<Candidate> {
        self.judge_in(values, self.band_hz)
    }

    /// As [`Problem::judge`], with Ω_TRA in `band_hz` when one is given.
    pub fn judge_in(&self, values: &[f64], band_hz: Option<(f64, f64)>) -> Option<Candidate> {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        let mut roots: Vec<Root> = Vec::new();
        self.evaluator.evaluate(values, &mut roots);
        if roots.is_empty() {
            return None;
        }
        let own;
        let feasibility = if self.variation.changes_inertia() {
            own = self
                .feasibility
                .for_design(&self.variation.design(values).ok()?)
                .ok()?;
            &own
        } else {
            self.feasibility
        };
        let n = self.evaluator.solved().len();
        let others_outside = feasibility.design_facts(values);
        let mut best: Option<Candidate> = None;
        for (k, root) in roots.iter().enumerate() {
            let solved = &root.solved[..n];
            let facts = feasibility.root_facts(values, others_outside, solved);
            let omega = root.lambda_rad2_per_s2.sqrt() / (2.0 * std::f64::consts::PI);
            let in_band = band_hz.is_none_or(|(lo, hi)| (lo..=hi).contains(&omega));
            if !(facts.in_bounds && facts.outside_body && in_band) {
                continue;
            }
            let Some(objective) = self
                .design(values, solved)
                .and_then(|d| self.objective.value(&d))
            else {
                continue;
            };
            let better = best.as_ref().is_none_or(|b| {
                if self.objective.maximises() {
                    objective > b.objective
                } else {
                    objective < b.objective
                }
            });
            if better {
                best = Some(Candidate {
                    values: values.to_vec(),
                    root: k,
                    lambda: root.lambda_rad2_per_s2,
                    solved: solved.to_vec(),
                    objective,
                });
            }
        }
        best
    }

    /// Distance outside the box, in units of each axis' width.
    fn outside(&self, values: &[f64]) -> f64 {
        self.axes
            .iter()
            .zip(values)
            .map(|(a, v)| {
                ((a.lo - v).max(v - a.hi).max(0.0)) / (a.hi - a.lo).max(f64::MIN_POSITIVE)
            })
            .sum()
    }
}

/// One run's cost function: the objective (negated when it is maximised), or a penalty outside
/// the box (no design is solved there) and for a design without a feasible root. It counts the
/// designs it solves (runs go in parallel).
struct Cost<'p, 'a> {
    problem: &'p Problem<'a>,
    calls: &'p AtomicU64,
}

impl CostFunction for Cost<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, values: &Self::Param) -> Result<f64, Error> {
        let outside = self.problem.outside(values);
        if outside > 0.0 {
            return Ok(INFEASIBLE * (1.0 + outside));
        }
        self.calls.fetch_add(1, Ordering::Relaxed);
        Ok(match self.problem.judge(values) {
            Some(c) if self.problem.objective.maximises() => -c.objective,
            Some(c) => c.objective,
            None => INFEASIBLE,
        })
    }
}

/// The change of variables of the gradient runs: z ∈ ℝ onto [lo, hi], smooth and onto.
fn in_box(axes: &[SweepAxis], z: &[f64]) -> Vec<f64> {
    axes.iter()
        .zip(z)
        .map(|(a, z)| a.lo + (a.hi - a.lo) * 0.5 * (1.0 + z.sin()))
        .collect()
}

/// The inverse of [`in_box`] on its principal branch.
fn from_box(axes: &[SweepAxis], x: &[f64]) -> Vec<f64> {
    axes.iter()
        .zip(x)
        .map(|(a, x)| {
            (2.0 * (x - a.lo) / (a.hi - a.lo) - 1.0)
                .clamp(-1.0, 1.0)
                .asin()
        })
        .collect()
}

/// Weight of the squared distance outside an Ω_TRA band, in band widths, against the score (a
/// fraction): a tenth of a band width outside costs 0.01, far more than the score varies over a
/// run's neighbourhood.
const BAND_WEIGHT: f64 = 1.0;

/// A gradient run ends when its line search shrinks the step in z (radians) below this: there
/// the objective has a kink (a switch of root, feasibility or mode), not a slope.
pub const STALLED_STEP: f64 = 1e-9;

/// One gradient run's cost in z: the negated score of the root chosen without the band, plus
/// the band penalty; without a feasible root, [`INFEASIBLE`] (the line search then shrinks its
/// step). It keeps the best candidate it judged that satisfies everything, the band included.
struct Smooth<'p, 'a> {
    problem: &'p Problem<'a>,
    calls: &'p AtomicU64,
    gradients: &'p AtomicU64,
    /// The last candidate judged, for the gradient at the point the line search accepts.
    last: Mutex<Option<Candidate>>,
    /// Where the last gradient was taken: the line search's base point.
    base: Mutex<Vec<f64>>,
    best: &'p Mutex<Option<Candidate>>,
}

impl Smooth<'_, '_> {
    fn band_excess(&self, omega_hz: f64) -> (f64, f64) {
        match self.problem.band_hz {
            Some((lo, hi)) if omega_hz < lo => ((lo - omega_hz) / (hi - lo), -1.0 / (hi - lo)),
            Some((lo, hi)) if omega_hz > hi => ((omega_hz - hi) / (hi - lo), 1.0 / (hi - lo)),
            _ => (0.0, 0.0),
        }
    }

    fn judged(&self, x: &[f64]) -> Option<Candidate> {
        if let Ok(last) = self.last.lock()
            && let Some(c) = last.as_ref()
            && c.values == x
        {
            return Some(c.clone());
        }
        self.calls.fetch_add(1, Ordering::Relaxed);
        let c = self.problem.judge_in(x, None);
        if let Some(c) = &c {
            let (excess, _) = self.band_excess(c.omega_hz());
            if let Ok(mut best) = self.best.lock()
                && excess == 0.0
                && best
                    .as_ref()
                    .is_none_or(|b| better(self.problem.objective, c, b))
            {
                *best = Some(c.clone());
            }
        }
        if let Ok(mut last) = self.last.lock() {
            last.clone_from(&c);
        }
        c
    }
}

impl CostFunction for Smooth<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, z: &Self::Param) -> Result<f64, Error> {
        if let Ok(base) = self.base.lock()
            && base.len() == z.len()
            && base
                .iter()
                .zip(z)
                .all(|(b, z)| (b - z).abs() < STALLED_STEP)
        {
            return Err(Error::msg("the line search stalled at a kink"));
        }
        Ok(match self.judged(&in_box(self.problem.axes, z)) {
            Some(c) => -c.objective + BAND_WEIGHT * self.band_excess(c.omega_hz()).0.powi(2),
            None => INFEASIBLE,
        })
    }
}

impl Gradient for Smooth<'_, '_> {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;

    fn gradient(&self, z: &Self::Param) -> Result<Vec<f64>, Error> {
        let axes = self.problem.axes;
        let c = self
            .judged(&in_box(axes, z))
            .ok_or_else(|| Error::msg("no feasible root"))?;
        self.gradients.fetch_add(1, Ordering::Relaxed);
        let g = self.problem.gradient(&c).map_err(Error::new)?;
        if let Ok(mut base) = self.base.lock() {
            base.clone_from(z);
        }
        let (excess, d_excess) = self.band_excess(c.omega_hz());
        Ok(axes
            .iter()
            .zip(z)
            .enumerate()
            .map(|(i, (a, z))| {
                let d_cost =
                    -g.d_score[i] + BAND_WEIGHT * 2.0 * excess * d_excess * g.d_omega_hz[i];
                d_cost * 0.5 * (a.hi - a.lo) * z.cos()
            })
            .collect())
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Latin-hypercube designs of the first sweep.
    pub sweep_designs: u64,
    pub seed: u64,
    /// Local runs (gradient or Nelder–Mead), from the best distinct designs of the sweep.
    pub starts: usize,
    /// Iterations per run.
    pub max_iterations: u64,
    /// The first simplex: the start and one step of this fraction of each axis' width.
    pub simplex_fraction: f64,
    /// Starts are at least this far apart (Euclidean, in units of each axis' width), so that
    /// the runs explore different basins rather than one cluster of good designs.
    pub start_separation: f64,
    pub method: Method,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            sweep_designs: 1000,
            seed: 0,
            starts: 8,
            max_iterations: 150,
            simplex_fraction: 0.05,
            start_separation: 0.2,
            method: Method::Auto,
        }
    }
}

/// One local run.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// `NelderMead` or `Gradient`: what the run used.
    pub method: Method,
    pub start: Candidate,
    pub best: Candidate,
    pub iterations: u64,
    /// Designs solved and judged.
    pub evaluations: u64,
    pub gradient_evaluations: u64,
    /// Why a gradient run ended early or fell back to Nelder–Mead.
    pub note: Option<String>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The best of all runs (never worse than the best start).
    pub best: Candidate,
    pub best_of_sweep: Candidate,
    pub sweep_designs: u64,
    pub sweep_feasible: u64,
    pub runs: Vec<Run>,
    /// Every design solved: the sweep's and the runs'.
    pub evaluations: u64,
    /// Every gradient computed (each at a design already counted in `evaluations`).
    pub gradient_evaluations: u64,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OptimizeError {
    #[error(
        "none of the {designs} designs of the first sweep has a feasible root{}: widen --vary, \
         --bounds or --omega-band-hz, or sweep more designs (--sweep-designs)",
        if *banded { " in the Ω_TRA band" } else { "" }
    )]
    NoFeasibleStart { designs: u64, banded: bool },
    #[error("the gradient method is not available: {0}")]
    NoGradient(NoGradient),
    #[error("{0}")]
    Space(SpaceError),
}

fn better(objective: Objective, a: &Candidate, b: &Candidate) -> bool {
    if objective.maximises() {
        a.objective > b.objective
    } else {
        a.objective < b.objective
    }
}

/// The best `count` of `ranked` (best first) that lie `separation` apart, filled up with the
/// next best when too few do.
fn distinct(
    axes: &[SweepAxis],
    ranked: Vec<Candidate>,
    count: usize,
    separation: f64,
) -> Vec<Candidate> {
    let distance = |a: &Candidate, b: &Candidate| {
        axes.iter()
            .zip(a.values.iter().zip(&b.values))
            .map(|(axis, (x, y))| ((x - y) / (axis.hi - axis.lo)).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let mut chosen: Vec<Candidate> = Vec::with_capacity(count);
    let mut rest = Vec::new();
    for c in ranked {
        if chosen.len() < count && chosen.iter().all(|s| distance(s, &c) >= separation) {
            chosen.push(c);
        } else {
            rest.push(c);
        }
    }
    let missing = count.saturating_sub(chosen.len());
    chosen.extend(rest.into_iter().take(missing));
    chosen
}

/// The first simplex at `x`: one vertex per axis a step of `fraction` of its width away, towards
/// the inside of the box.
fn simplex(axes: &[SweepAxis], x: &[f64], fraction: f64) -> Vec<Vec<f64>> {
    let mut out = vec![x.to_vec()];
    for (j, a) in axes.iter().enumerate() {
        let step = fraction * (a.hi - a.lo);
        let mut v = x.to_vec();
        v[j] = if x[j] + step <= a.hi {
            x[j] + step
        } else {
            x[j] - step
        };
        out.push(v);
    }
    out
}

pub fn optimize(problem: &Problem<'_>, settings: &Settings) -> Result<Outcome, OptimizeError> {
    let gradient = match settings.method {
        Method::NelderMead => false,
        Method::Gradient => match problem.gradient_unavailable() {
            Some(why) => return Err(OptimizeError::NoGradient(why)),
            None => true,
        },
        Method::Auto => problem.gradient_unavailable().is_none(),
    };
    let axes: Vec<SweepAxis> = problem
        .axes
        .iter()
        .map(|a| SweepAxis {
            count: None,
            ..a.clone()
        })
        .collect();
    let space = DesignSpace::new(
        axes,
        Sampling::LatinHypercube {
            count: settings.sweep_designs,
            seed: settings.seed,
        },
    )
    .map_err(OptimizeError::Space)?;
    let dims = problem.axes.len();
    let mut found: Vec<Candidate> = (0..settings.sweep_designs)
        .into_par_iter()
        .filter_map(|i| {
            let mut values = vec![0.0; dims];
            space.values(i, &mut values);
            problem.judge(&values)
        })
        .collect();
    let sweep_feasible = found.len() as u64;
    found.sort_by(|a, b| {
        if better(problem.objective, a, b) {
            std::cmp::Ordering::Less
        } else if better(problem.objective, b, a) {
            std::cmp::Ordering::Greater
        } else {
            std::cmp::Ordering::Equal
        }
    });
    let Some(best_of_sweep) = found.first().cloned() else {
        return Err(OptimizeError::NoFeasibleStart {
            designs: settings.sweep_designs,
            banded: problem.band_hz.is_some(),
        });
    };
    let starts = distinct(
        problem.axes,
        found,
        settings.starts,
        settings.start_separation,
    );
    let runs: Vec<Run> = starts
        .par_iter()
        .map(|start| {
            if !gradient {
                return nelder_mead(problem, settings, start, None);
            }
            match problem.gradient(start) {
                Ok(_) => gradient_run(problem, settings, start),
                Err(why) => nelder_mead(
                    problem,
                    settings,
                    start,
                    Some(format!("no gradient at the start ({why})")),
                ),
            }
        })
        .collect();
    let best = runs
        .iter()
        .map(|r| &r.best)
        .fold(best_of_sweep.clone(), |b, c| {
            if better(problem.objective, c, &b) {
                c.clone()
            } else {
                b
            }
        });
    Ok(Outcome {
        best,
        best_of_sweep,
        sweep_designs: settings.sweep_designs,
        sweep_feasible,
        runs,
        evaluations: problem.evaluations(),
        gradient_evaluations: problem.gradient_evaluations(),
    })
}

/// One bounded Nelder–Mead run from `start`.
fn nelder_mead(
    problem: &Problem<'_>,
    settings: &Settings,
    start: &Candidate,
    note: Option<String>,
) -> Run {
    let calls = AtomicU64::new(0);
    let cost = Cost {
        problem,
        calls: &calls,
    };
    let solver = NelderMead::new(simplex(
        problem.axes,
        &start.values,
        settings.simplex_fraction,
    ))
    .with_sd_tolerance(1e-12)
    .unwrap_or_else(|_| unreachable!("a positive tolerance is accepted"));
    let result = Executor::new(cost, solver)
        .configure(|s| s.max_iters(settings.max_iterations))
        .run();
    let (end, iterations) = match result {
        Ok(r) => (r.state().get_best_param().cloned(), r.state().get_iter()),
        Err(_) => (None, 0),
    };
    let best = end
        .and_then(|x: Vec<f64>| problem.judge(&x))
        .filter(|c| !better(problem.objective, start, c))
        .unwrap_or_else(|| start.clone());
    Run {
        method: Method::NelderMead,
        start: start.clone(),
        best,
        iterations,
        evaluations: calls.load(Ordering::Relaxed) + 1,
        gradient_evaluations: 0,
        note,
    }
}

/// One L-BFGS run from `start` (which has a gradient) in the variables of [`in_box`].
fn gradient_run(problem: &Problem<'_>, settings: &Settings, start: &Candidate) -> Run {
    let calls = AtomicU64::new(0);
    // The check at the start counted one gradient.
    let gradients = AtomicU64::new(1);
    let found = Mutex::new(None);
    let smooth = Smooth {
        problem,
        calls: &calls,
        gradients: &gradients,
        last: Mutex::new(None),
        base: Mutex::new(Vec::new()),
        best: &found,
    };
    let z0 = from_box(problem.axes, &start.values);
    let armijo = ArmijoCondition::new(1e-4).unwrap_or_else(|_| unreachable!("1e-4 lies in (0, 1)"));
    let line_search = BacktrackingLineSearch::new(armijo)
        .rho(0.5)
        .unwrap_or_else(|_| unreachable!("0.5 lies in (0, 1)"));
    let solver = LBFGS::new(line_search, 7);
    let result = Executor::new(smooth, solver)
        .configure(|s| s.param(z0).max_iters(settings.max_iterations))
        .run();
    let (iterations, note) = match result {
        Ok(r) => (r.state().get_iter(), None),
        Err(e) => (
            gradients.load(Ordering::Relaxed).saturating_sub(2),
            Some(e.to_string()),
        ),
    };
    let best = found
        .into_inner()
        .ok()
        .flatten()
        .filter(|c| !better(problem.objective, start, c))
        .unwrap_or_else(|| start.clone());
    Run {
        method: Method::Gradient,
        start: start.clone(),
        best,
        iterations,
        evaluations: calls.load(Ordering::Relaxed),
        gradient_evaluations: gradients.load(Ordering::Relaxed),
        note,
    }
}

#[cfg(test)]
mod tests {
    use super::{from_box, in_box};
    use crate::sweep::space::SweepAxis;

    /// The change of variables of the gradient runs maps every z into the box (so no candidate
    /// is solved outside it, whatever step the line search tries) and inverts on its branch.
    #[test]
    fn the_change_of_variables_stays_in_the_box_and_inverts() {
        let axes: Vec<SweepAxis> = ["gy_m3=0.5:1.0", "kz_m2_n_per_m=6e5:1.1e6"]
            .iter()
            .map(|s| s.parse().expect("axis"))
            .collect();
        for k in -40..=40 {
            let z = [0.37 * f64::from(k), -1.3 * f64::from(k)];
            let x = in_box(&axes, &z);
            for (a, v) in axes.iter().zip(&x) {
                assert!((a.lo..=a.hi).contains(v), "{v} outside {}:{}", a.lo, a.hi);
            }
            let back = in_box(&axes, &from_box(&axes, &x));
            for ((a, v), w) in axes.iter().zip(&x).zip(&back) {
                assert!((v - w).abs() <= 1e-12 * (a.hi - a.lo), "{v} vs {w}");
            }
        }
    }
}
