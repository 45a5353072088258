//! A selection solved as `solve` solves it, one of its roots built with tolerances
//! (`analysis::tolerance`): first order and Monte Carlo side by side, a histogram plot.

use std::path::PathBuf;

use serde::Serialize;

use crate::analysis::tolerance::{self, ResponseStudy, Study, ToleranceSpec};
use crate::design::numeric::Condition;
use crate::output::atomic::Staged;
use crate::output::tolerance_plot::{self, Panel};

use super::ReportError;
use super::loaded::Loaded;
use super::solve::{self, SolveRequest};
use super::table::Table;

const MAX_SAMPLES: u64 = 10_000_000;

/// What `rollaxis tolerance` asks for: the selection (as `solve`), the root, the tolerances, the
/// Monte Carlo draws and an optional plot.
#[derive(Debug, Clone)]
pub struct ToleranceRequest {
    /// The selection and its solver; its output and report fields are not used.
    pub selection: SolveRequest,
    /// The root that is built: 0 is the lowest Ω_TRA.
    pub root: usize,
    pub tolerances: Vec<ToleranceSpec>,
    pub samples: u64,
    pub seed: u64,
    pub plot: Option<PathBuf>,
}

#[derive(Debug, Serialize)]
pub struct ToleranceReport {
    pub design: String,
    pub condition: &'static str,
    pub backend: &'static str,
    pub root: usize,
    pub samples: u64,
    pub seed: u64,
    /// Every toleranced parameter is uniform on [nominal − half_width, nominal + half_width].
    pub distribution: &'static str,
    pub tolerances: Vec<ToleranceEntry>,
    pub omega_hz: ResponseReport,
    pub roll_energy_fraction: ResponseReport,
    /// |K e4 − λ M e4|₂ of the solved condition relative to its terms; `first_order.std` is the
    /// first-order root mean square.
    pub residual: ResponseReport,
    pub plot: Option<PathBuf>,
}

#[derive(Debug, Serialize)]
pub struct ToleranceEntry {
    pub name: String,
    pub nominal: f64,
    pub half_width: f64,
}

#[derive(Debug, Serialize)]
pub struct FirstOrder {
    pub mean: f64,
    pub std: f64,
}

#[derive(Debug, Serialize)]
pub struct MonteCarlo {
    pub mean: f64,
    pub std: f64,
    pub rms: f64,
    pub p05: f64,
    pub p95: f64,
}

#[derive(Debug, Serialize)]
pub struct ResponseReport {
    pub nominal: f64,
    pub first_order: FirstOrder,
    pub monte_carlo: MonteCarlo,
}

fn flag(flag: &'static str, reason: String) -> ReportError {
    ReportError::Flag { flag, reason }
}

fn percentile(sorted: &[f64], q: f64) -> f64 {
    let i = ((sorted.len() - 1) as f64 * q).round() as usize;
    sorted[i]
}

fn response(s: &ResponseStudy) -> ResponseReport {
    let mut sorted = s.samples.clone();
    sorted.sort_by(f64::total_cmp);
    ResponseReport {
        nominal: s.nominal,
        first_order: FirstOrder {
            mean: s.first_order.mean,
            std: s.first_order.std,
        },
        monte_carlo: MonteCarlo {
            mean: s.monte_carlo.mean,
            std: s.monte_carlo.std,
            rms: s.monte_carlo_rms,
            p05: percentile(&sorted, 0.05),
            p95: percentile(&sorted, 0.95),
        },
    }
}

fn plot(path: &std::path::Path, title: &str, study: &Study) -> Result<PathBuf, ReportError> {
    let panels = [
        Panel {
            caption: "Ω_TRA as built [Hz]",
            study: &study.omega_hz,
            normal: true,
        },
        Panel {
            caption: "θx energy fraction of the coupled roll mode",
            study: &study.roll_fraction,
            normal: true,
        },
        Panel {
            caption: "condition residual |K e4 − λ M e4| / terms",
            study: &study.residual,
            normal: false,
        },
    ];
    let file = Staged::new(path)?;
    tolerance_plot::render_png(file.temp_path(), title, &panels).map_err(|e| file.error(e))?;
    Ok(file.commit()?)
}

pub fn run(loaded: &Loaded, args: &ToleranceRequest) -> Result<ToleranceReport, ReportError> {
    if !(2..=MAX_SAMPLES).contains(&args.samples) {
        return Err(flag(
            "--samples",
            format!("{} is out of range: 2 … {MAX_SAMPLES}", args.samples),
        ));
    }
    if let Some(path) = &args.plot {
        super::sweep::check_png(path)?;
    }
    let (_, selection, solved, _) = solve::solve_selection(loaded, &args.selection)?;
    if selection.condition == Condition::LeastSquares {
        return Err(flag(
            "--condition",
            "tolerances are analysed for the exact conditions (powertrain, frame): a \
             least-squares root does not make its residual vanish"
                .into(),
        ));
    }
    let root = solved.solutions.get(args.root).ok_or_else(|| {
        flag(
            "--root",
            format!(
                "there is no root {}: {} root(s), 0 is the lowest",
                args.root,
                solved.solutions.len()
            ),
        )
    })?;
    let tolerances = tolerance::resolve(&root.design, &args.tolerances)
        .map_err(|e| flag("--tol", e.to_string()))?;
    let study = tolerance::study(
        selection.condition,
        &root.design,
        tolerances,
        args.samples,
        args.seed,
    )
    .map_err(|e| flag("--tol", e.to_string()))?;
    let all_finite = [&study.omega_hz, &study.roll_fraction, &study.residual]
        .iter()
        .all(|s| {
            s.samples.iter().all(|v| v.is_finite())
                && s.first_order.std.is_finite()
                && s.monte_carlo.std.is_finite()
        });
    if !all_finite {
        return Err(flag(
            "--tol",
            "a toleranced design gives no finite response (the tolerances are too wide for this \
             design)"
                .into(),
        ));
    }
    let title = format!(
        "{}: root {} of the {} condition built with tolerances, {} samples",
        loaded.design.name,
        args.root,
        selection.condition.name(),
        args.samples
    );
    let plotted = args
        .plot
        .as_deref()
        .map(|p| plot(p, &title, &study))
        .transpose()?;
    Ok(ToleranceReport {
        design: loaded.design.name.clone(),
        condition: selection.condition.name(),
        backend: solved.backend.name(),
        root: args.root,
        samples: args.samples,
        seed: args.seed,
        distribution: "uniform",
        tolerances: study
            .tolerances
            .iter()
            .map(|t| ToleranceEntry {
                name: t.parameter.to_string(),
                nominal: t.nominal,
                half_width: t.half_width,
            })
            .collect(),
        omega_hz: response(&study.omega_hz),
        roll_energy_fraction: response(&study.roll_fraction),
        residual: response(&study.residual),
        plot: plotted,
    })
}

/// Monte Carlo spread over first-order spread; `—` where first order has none (a response that
/// no toleranced parameter moves, such as Ω_TRA of the powertrain condition under r_g1,g2).
fn spread_ratio(monte_carlo: f64, first_order: f64) -> String {
    if first_order > 0.0 {
        format!("{:.3}", monte_carlo / first_order)
    } else {
        "—".to_string()
    }
}

pub fn render(r: &ToleranceReport) -> String {
    let mut out = format!(
        "{}: root {} of the {} condition ({}), {} parameter(s) uniform within their tolerance, \
         {} Monte Carlo samples (seed {})\n",
        r.design,
        r.root,
        r.condition,
        r.backend,
        r.tolerances.len(),
        r.samples,
        r.seed
    );
    let mut t = Table::new([
        "response",
        "nominal",
        "first order mean ± std",
        "Monte Carlo mean ± std",
        "MC 5 % … 95 %",
        "std MC / first order",
    ]);
    let row = |t: &mut Table, name: &str, s: &ResponseReport| {
        t.row([
            name.to_string(),
            format!("{:.6e}", s.nominal),
            format!("{:.6e} ± {:.3e}", s.first_order.mean, s.first_order.std),
            format!("{:.6e} ± {:.3e}", s.monte_carlo.mean, s.monte_carlo.std),
            format!("{:.4e} … {:.4e}", s.monte_carlo.p05, s.monte_carlo.p95),
            spread_ratio(s.monte_carlo.std, s.first_order.std),
        ]);
    };
    row(&mut t, "Ω_TRA [Hz]", &r.omega_hz);
    row(&mut t, "θx energy fraction", &r.roll_energy_fraction);
    t.row([
        "residual (RMS)".to_string(),
        format!("{:.3e}", r.residual.nominal),
        format!("{:.3e}", r.residual.first_order.std),
        format!("{:.3e}", r.residual.monte_carlo.rms),
        format!(
            "{:.3e} … {:.3e}",
            r.residual.monte_carlo.p05, r.residual.monte_carlo.p95
        ),
        format!(
            "{} (RMS)",
            spread_ratio(r.residual.monte_carlo.rms, r.residual.first_order.std)
        ),
    ]);
    out.push_str(&t.to_string());
    if let Some(p) = &r.plot {
        out.push_str(&format!("plotted {}\n", p.display()));
    }
    out
}
