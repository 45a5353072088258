//! Fixed parameters chosen within ranges for the best feasible solved design
//! (`sweep::optimize`): a short Latin-hypercube sweep, then L-BFGS on the exact gradient (the
//! score) or bounded Nelder–Mead (peaks) from its best designs.

use std::path::PathBuf;

use serde::Serialize;

use crate::design_file::plausible::finite;
use crate::sweep::feasibility::Feasibility;
use crate::sweep::optimize::{
    self, Candidate, Method, Objective, OptimizeError, Problem, Settings,
};
use crate::sweep::parameter::SweepParameter;
use crate::sweep::space::SweepAxis;

use super::ReportError;
use super::loaded::Loaded;
use super::ordered::OrderedMap;
use super::saved_design;
use super::sweep::{self, SweepRequest};

/// What `rollaxis optimize` asks for, each entry named and parsed as its flag.
#[derive(Debug, Clone)]
pub struct OptimizeRequest {
    /// The selection and its solver (`kernel`, `preset`, `condition`, `solved`, `fix`,
    /// `numeric`); its other fields are not used.
    pub selection: SweepRequest,
    /// `name=lo:hi` per parameter to choose (`--vary`).
    pub vary: Vec<String>,
    pub objective: Objective,
    /// `lo:hi` in Hz (`--omega-band-hz`).
    pub omega_band_hz: Option<String>,
    /// `[NAME=]LO:HI` each (`--bounds`).
    pub bounds: Vec<String>,
    pub sweep_designs: u64,
    pub starts: usize,
    pub max_iterations: u64,
    pub method: Method,
    pub seed: u64,
    pub save_design: Option<PathBuf>,
}

#[derive(Debug, Serialize)]
pub struct CandidateReport {
    pub values: OrderedMap<f64>,
    pub root: usize,
    pub omega_hz: f64,
    pub lambda_rad2_per_s2: f64,
    pub solved: OrderedMap<f64>,
    pub objective: f64,
}

#[derive(Debug, Serialize)]
pub struct RunReport {
    pub method: &'static str,
    pub start_objective: f64,
    pub best_objective: f64,
    pub iterations: u64,
    pub evaluations: u64,
    pub gradient_evaluations: u64,
    /// Why a gradient run ended before converging, or fell back to Nelder–Mead.
    pub note: Option<String>,
}

#[derive(Debug, Serialize)]
pub struct OptimizeReport {
    pub design: String,
    pub solver: String,
    pub objective: String,
    /// Whether the objective is maximised (score) or minimised (a peak).
    pub maximise: bool,
    pub omega_band_hz: Option<(f64, f64)>,
    /// The range of every solved γ (`--bounds LO:HI`).
    pub bounds: Option<(f64, f64)>,
    /// The ranges by name (`--bounds NAME=LO:HI`; N/m for a stiffness), in flag order.
    pub named_bounds: OrderedMap<(f64, f64)>,
    pub method: String,
    pub sweep_designs: u64,
    pub sweep_feasible: u64,
    pub best_of_sweep: CandidateReport,
    pub runs: Vec<RunReport>,
    /// Designs solved and judged: the sweep's and every run's.
    pub evaluations: u64,
    /// Gradients computed (each at a design counted in `evaluations`).
    pub gradient_evaluations: u64,
    pub best: CandidateReport,
    pub saved_design: Option<PathBuf>,
}

fn method_text(method: Method) -> String {
    let local = match method {
        Method::NelderMead => "bounded Nelder–Mead (argmin)",
        Method::Gradient => {
            "L-BFGS (argmin) on the exact gradient in x = lo + (hi − lo)(1 + sin z)/2"
        }
        Method::Auto => {
            "L-BFGS (argmin) on the exact gradient where the objective has one, bounded \
             Nelder–Mead otherwise"
        }
    };
    format!(
        "Latin-hypercube sweep, then {local} from its best designs; a candidate's value is its \
         best feasible root's"
    )
}

fn flag(flag: &'static str, reason: String) -> ReportError {
    ReportError::Flag { flag, reason }
}

/// `--omega-band-hz lo:hi`: finite, 0 ≤ lo < hi.
fn band(text: &str) -> Result<(f64, f64), ReportError> {
    let (lo, hi) = text.split_once(':').ok_or_else(|| {
        flag(
            "--omega-band-hz",
            format!("expected lo:hi in Hz, got `{text}`"),
        )
    })?;
    let number = |s: &str| finite(s).map_err(|e| flag("--omega-band-hz", e));
    let (lo, hi) = (number(lo)?, number(hi)?);
    if lo < 0.0 {
        return Err(flag("--omega-band-hz", format!("{lo} Hz is negative")));
    }
    if lo >= hi {
        return Err(flag(
            "--omega-band-hz",
            format!("empty band {lo}:{hi} (lo must be below hi)"),
        ));
    }
    Ok((lo, hi))
}

fn candidate(names: &[String], solved: &[String], c: &Candidate) -> CandidateReport {
    let pairs =
        |n: &[String], v: &[f64]| OrderedMap(n.iter().cloned().zip(v.iter().copied()).collect());
    CandidateReport {
        values: pairs(names, &c.values),
        root: c.root,
        omega_hz: c.omega_hz(),
        lambda_rad2_per_s2: c.lambda,
        solved: pairs(solved, &c.solved),
        objective: c.objective,
    }
}

pub fn run(args: &OptimizeRequest, design: Option<&Loaded>) -> Result<OptimizeReport, ReportError> {
    let axes: Vec<SweepAxis> = sweep::axes(&args.vary)?;
    if let Some(a) = axes.iter().find(|a| a.count.is_some()) {
        return Err(flag(
            "--vary",
            format!("`{}`: give a range name=lo:hi, not a grid", a.parameter),
        ));
    }
    if let Some(a) = axes.iter().find(|a| a.lo >= a.hi) {
        return Err(flag(
            "--vary",
            format!(
                "`{}`: empty range {}:{} (lo must be below hi)",
                a.parameter, a.lo, a.hi
            ),
        ));
    }
    let band_hz = args.omega_band_hz.as_deref().map(band).transpose()?;
    let bounds = sweep::parse_bounds_list(&args.bounds)?;
    for (name, v, lo) in [
        ("--sweep-designs", args.sweep_designs, 1),
        ("--starts", args.starts as u64, 1),
        ("--max-iterations", args.max_iterations, 1),
    ] {
        if v < lo || v > 10_000_000 {
            return Err(flag(name, format!("{v} is out of range: 1 … 10000000")));
        }
    }
    let flags = &args.selection;
    if flags.preset.is_some() && !flags.fix.is_empty() {
        return Err(flag(
            "--fix",
            "a preset fixes its own values; use --condition with --solved to fix others".into(),
        ));
    }
    if flags.condition.is_some() == flags.solved.is_empty() {
        return Err(flag(
            "--condition",
            "--condition and --solved go together".into(),
        ));
    }
    let plan = sweep::plan(flags, design)?;
    let swept: Vec<SweepParameter> = axes.iter().map(|a| a.parameter).collect();
    let variation = plan.variation(swept.clone())?;
    let evaluator = plan.evaluator(flags.numeric, &variation)?;
    let feasibility = Feasibility::new(&plan.design, &swept, evaluator.solved(), bounds.clone())?;
    let problem = Problem::new(
        evaluator.as_ref(),
        &variation,
        &feasibility,
        &axes,
        args.objective,
        band_hz,
    )
    .with_selection(plan.selection.clone());
    let settings = Settings {
        sweep_designs: args.sweep_designs,
        seed: args.seed,
        starts: args.starts,
        max_iterations: args.max_iterations,
        method: args.method,
        ..Settings::default()
    };
    let outcome = optimize::optimize(&problem, &settings).map_err(|e| match e {
        OptimizeError::NoGradient(_) => flag("--method", e.to_string()),
        _ => flag("--vary", e.to_string()),
    })?;
    let names: Vec<String> = swept.iter().map(|p| p.to_string()).collect();
    let solved: Vec<String> = evaluator.solved().iter().map(|p| p.to_string()).collect();
    let saved_design = args
        .save_design
        .as_deref()
        .map(|path| {
            let best = &outcome.best;
            let Some(layout) = problem.design(&best.values, &best.solved) else {
                unreachable!("the best candidate's design was built when it was judged")
            };
            let label = format!("{} optimised for {}", plan.origin, args.objective);
            saved_design::save(
                path,
                &saved_design::root_design(&label, best.root, &layout),
                &plan.origin,
            )
        })
        .transpose()?;
    Ok(OptimizeReport {
        design: plan.origin.clone(),
        solver: evaluator.name().to_string(),
        objective: args.objective.to_string(),
        maximise: args.objective.maximises(),
        omega_band_hz: band_hz,
        bounds: bounds.gamma,
        named_bounds: OrderedMap(
            bounds
                .named
                .iter()
                .map(|(name, range)| (name.to_string(), *range))
                .collect(),
        ),
        method: method_text(args.method),
        sweep_designs: outcome.sweep_designs,
        sweep_feasible: outcome.sweep_feasible,
        best_of_sweep: candidate(&names, &solved, &outcome.best_of_sweep),
        runs: outcome
            .runs
            .iter()
            .map(|r| RunReport {
                method: r.method.name(),
                start_objective: r.start.objective,
                best_objective: r.best.objective,
                iterations: r.iterations,
                evaluations: r.evaluations,
                gradient_evaluations: r.gradient_evaluations,
                note: r.note.clone(),
            })
            .collect(),
        evaluations: outcome.evaluations,
        gradient_evaluations: outcome.gradient_evaluations,
        best: candidate(&names, &solved, &outcome.best),
        saved_design,
    })
}

fn render_candidate(c: &CandidateReport) -> String {
    let list = |m: &OrderedMap<f64>| {
        m.0.iter()
            .map(|(n, v)| format!("{n} = {v:.6}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    format!(
        "  {}\n  root {}: Ω_TRA = {:.4} Hz, solved {}\n",
        list(&c.values),
        c.root,
        c.omega_hz,
        list(&c.solved)
    )
}

pub fn render(r: &OptimizeReport) -> String {
    let sense = if r.maximise { "maximised" } else { "minimised" };
    let mut out = format!(
        "{}: {} {sense} with {} ({})\n",
        r.design, r.objective, r.solver, r.method
    );
    if let Some((lo, hi)) = r.omega_band_hz {
        out.push_str(&format!("Ω_TRA band {lo}–{hi} Hz\n"));
    }
    out.push_str(&format!(
        "first sweep: {} designs, {} with a feasible root; best {} = {:.6}\n",
        r.sweep_designs, r.sweep_feasible, r.objective, r.best_of_sweep.objective
    ));
    for (k, run) in r.runs.iter().enumerate() {
        out.push_str(&format!(
            "run {k} ({}): {:.6} → {:.6} in {} iterations, {} evaluations, {} gradients{}\n",
            run.method,
            run.start_objective,
            run.best_objective,
            run.iterations,
            run.evaluations,
            run.gradient_evaluations,
            run.note
                .as_deref()
                .map(|n| format!(" ({n})"))
                .unwrap_or_default()
        ));
    }
    out.push_str(&format!(
        "best {} = {:.6} after {} evaluations and {} gradients:\n",
        r.objective, r.best.objective, r.evaluations, r.gradient_evaluations
    ));
    out.push_str(&render_candidate(&r.best));
    if let Some(p) = &r.saved_design {
        out.push_str(&format!("wrote {}\n", p.display()));
    }
    out
}
