//! `rollaxis tolerance`: a selection solved as `solve` solves it, its root built with
//! tolerances (`analysis::tolerance`), first order and Monte Carlo side by side, a histogram plot.

use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use rollaxis::analysis::tolerance::{self, ResponseStudy, Study, ToleranceSpec};
use rollaxis::design::numeric::{Condition, FrameCondition};
use rollaxis::output::atomic::Staged;
use rollaxis::output::tolerance_plot::{self, Panel};

use super::CliError;
use super::loaded::Loaded;
use super::selection_flags::SelectionFlags;
use super::solve::{self, SolveRequest};
use super::table::Table;

const MAX_SAMPLES: u64 = 10_000_000;

#[derive(Debug, Args)]
pub struct ToleranceArgs {
    #[command(flatten)]
    pub selection: SelectionFlags,
    /// The reading of the frame condition, as `solve --frame-condition`.
    #[arg(long, value_name = "derived|printed", value_parser = solve::frame_condition_name)]
    pub frame_condition: Option<FrameCondition>,
    /// The root that is built: 0 is the lowest Ω_TRA.
    #[arg(long, value_name = "K", default_value_t = 0)]
    pub root: usize,
    /// A tolerance PATTERN=±WIDTH (or +-WIDTH; WIDTH% of the value): each parameter whose name
    /// matches (`*` for any characters) is drawn uniformly within nominal ± WIDTH (repeatable).
    #[arg(
        long = "tol",
        value_name = "PATTERN=±WIDTH",
        required = true,
        allow_hyphen_values = true
    )]
    pub tol: Vec<ToleranceSpec>,
    /// Monte Carlo samples.
    #[arg(long, value_name = "N", default_value_t = 2000)]
    pub samples: u64,
    /// Seed of the Monte Carlo draws.
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,
    /// Histograms of the three responses with the first-order prediction (PNG).
    #[arg(long, value_name = "FILE.png")]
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

fn flag(flag: &'static str, reason: String) -> CliError {
    CliError::Flag { flag, reason }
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

fn plot(path: &std::path::Path, title: &str, study: &Study) -> Result<PathBuf, CliError> {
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

pub fn run(loaded: &Loaded, args: &ToleranceArgs) -> Result<ToleranceReport, CliError> {
    if !(2..=MAX_SAMPLES).contains(&args.samples) {
        return Err(flag(
            "--samples",
            format!("{} is out of range: 2 … {MAX_SAMPLES}", args.samples),
        ));
    }
    if let Some(path) = &args.plot {
        rollaxis::report::sweep::check_png(path)?;
    }
    let flags = &args.selection;
    let solve_args = SolveRequest {
        preset: flags.preset,
        kernel: flags.kernel.clone(),
        condition: flags.condition,
        frame_condition: args.frame_condition,
        solved: flags.solved.clone(),
        fix: flags.fix.clone(),
        numeric: flags.numeric,
        ..SolveRequest::default()
    };
    let (_, selection, solved, _) = solve::solve_selection(loaded, &solve_args)?;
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
    let tolerances =
        tolerance::resolve(&root.design, &args.tol).map_err(|e| flag("--tol", e.to_string()))?;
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
