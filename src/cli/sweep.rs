//! `rollaxis sweep`: many designs at once. Flags are parsed and checked completely (the
//! library's `report::sweep::prepare`), and the output path opened, before the first design is
//! solved, so bad input costs nothing and leaves nothing behind.

use std::collections::BTreeMap;
use std::fmt::Display;
use std::path::{Path, PathBuf};
use std::time::Duration;

use clap::{Args, ValueEnum};
use serde::Serialize;

use rollaxis::design::numeric::{Condition, FrameCondition};
use rollaxis::design::parameters::Unknown;
use rollaxis::design_file::plausible::short;
use rollaxis::output::atomic::{OutputError, Staged};
use rollaxis::report::sweep::{self as request, Prepared, SweepRequest, prepare};
use rollaxis::sweep::design_rows::Tally;
use rollaxis::sweep::evaluator::Status;
use rollaxis::sweep::file::Encoder;
use rollaxis::sweep::fingerprint::SweepIdentity;
use rollaxis::sweep::parameter::SweepParameter;
use rollaxis::sweep::part::PartRecord;
use rollaxis::sweep::plane::Plane;
use rollaxis::sweep::plot as sweep_plot;
use rollaxis::sweep::provenance;
use rollaxis::sweep::rows::Row;
use rollaxis::sweep::run::{Options, Outcome, OutputPlan, Sweep};
use rollaxis::sweep::setup::Plan;
use rollaxis::sweep::shard::Shard;
use rollaxis::sweep::space::DesignSpace;
use rollaxis::sweep::top::{RankBy, TopK};

use super::CliError;
use super::loaded::Loaded;
use super::ordered::OrderedMap;
use super::table::Table;

#[derive(Debug, Default, Args)]
pub struct SweepArgs {
    /// A generated kernel by name (closed-form or elimination-template, see `solve
    /// --list-kernels`), applied to --design.
    #[arg(long, value_name = "NAME", conflicts_with_all = ["preset", "condition", "solved"])]
    pub kernel: Option<String>,
    /// One of the paper's examples with its inputs: 2, 3 or 4. Uses its kernel when one exists.
    #[arg(long, value_name = "N", conflicts_with_all = ["condition", "solved", "fix"])]
    pub preset: Option<u8>,
    /// The condition of a selection, as `solve --condition`: powertrain (16a), frame (31a–e) or
    /// least-squares (Appendix A); with --solved. The kernel generated for it is used, or with
    /// --numeric the numeric solver.
    #[arg(long, value_parser = super::solve::condition_name, requires = "solved")]
    pub condition: Option<Condition>,
    /// The unknowns to solve per design, comma-separated, as `solve --solved`: locations γ
    /// (`gy_m2`) and principal stiffnesses in N/m (`kz_m4_n_per_m`), each a column of the rows.
    #[arg(
        long,
        value_name = "NAMES",
        value_delimiter = ',',
        requires = "condition"
    )]
    pub solved: Vec<Unknown>,
    /// Set a γ or a principal stiffness (N/m) of --design before the sweep (repeatable); not
    /// with --preset, which brings its own fixed γ.
    #[arg(long = "fix", value_name = "NAME=VALUE", value_parser = super::values::assignment::<Unknown>)]
    pub fix: Vec<(Unknown, f64)>,
    /// Solve every design with the numeric solver instead of the kernel (slow; a cross-check).
    #[arg(long)]
    pub numeric: bool,
    /// A swept parameter: `name=lo:hi:count` for a grid, `name=lo:hi` with --random or --lhs.
    /// Repeatable. Names: a location γ (`gy_m2`, `gz_b4`; Eq. 25); a principal stiffness k''
    /// of a mount element in N/m (`kx_m2_n_per_m`, `kz_b1_n_per_m`; positive); a mount's
    /// mounting-plane angle φx in degrees (`phix_m3_deg`; Eq. 24); an inertia entry of body 1
    /// (powertrain) or 2 (frame) in its inertial axes in kg·m² (`ix1_kg_m2`, `ixy1_kg_m2`,
    /// `iyz2_kg_m2`; products of inertia as in Eq. 2b, entering the matrix negated).
    #[arg(long, value_name = "NAME=LO:HI[:N]", required = true)]
    pub vary: Vec<String>,
    /// N designs drawn uniformly from the ranges.
    #[arg(long, value_name = "N", conflicts_with = "lhs")]
    pub random: Option<u64>,
    /// N designs by Latin-hypercube sampling of the ranges.
    #[arg(long, value_name = "N")]
    pub lhs: Option<u64>,
    /// Seed of --random and --lhs; the same seed gives the same designs.
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,
    /// Feasible only when every solved γ lies in [lo, hi] (`LO:HI`), and a named solved γ or
    /// principal stiffness in N/m in its own range (`NAME=LO:HI`, instead of LO:HI for it);
    /// repeatable.
    #[arg(long, value_name = "[NAME=]LO:HI", allow_hyphen_values = true)]
    pub bounds: Vec<String>,
    /// Compute the decoupling score (θx energy fraction of the roll mode, 12-DOF model) per root.
    #[arg(long)]
    pub score: bool,
    /// Write every row to this file, .csv or .parquet.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Heat maps over the two swept parameters of a grid (PNG): Ω_TRA of each design's lowest
    /// feasible root, and its score with --score; designs without a feasible root are masked.
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,
    /// Report the K best feasible roots (K ≥ 1).
    #[arg(long, value_name = "K", value_parser = super::values::at_least_one)]
    pub top: Option<usize>,
    /// Rank --top by the score (highest first; implies --score) or by Ω_TRA (lowest first).
    #[arg(long, value_enum, requires = "top")]
    pub by: Option<By>,
    /// Compute only part k of n (1-based) of the designs; the parts' rows union to the whole.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// The frame condition (31) of `--preset 4` or `--condition frame` as derived from the model
    /// or as printed (31a–e); default printed, as `solve` reads it.
    #[arg(long, value_name = "derived|printed", value_parser = super::solve::frame_condition_name)]
    pub frame_condition: Option<FrameCondition>,
    /// Continue the interrupted sweep into --out from its last checkpoint (an error when there
    /// is none, or when the partial file no longer matches it).
    #[arg(long, requires = "out")]
    pub resume: bool,
    /// Discard the checkpoint of an interrupted sweep into --out and start over (without it, a
    /// run that finds a checkpoint is refused).
    #[arg(long, requires = "out", conflicts_with = "resume")]
    pub restart: bool,
    /// Run a sweep of more than 10^10 designs or an estimated run over 24 h.
    #[arg(long)]
    pub yes: bool,
    /// Stop at the first checkpoint after this many seconds, leaving --out resumable.
    #[arg(long, value_name = "SECONDS", requires = "out", value_parser = super::values::non_negative)]
    pub time_limit: Option<f64>,
}

/// What `--top` ranks by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum By {
    Score,
    Omega,
}

impl SweepArgs {
    /// The sweep the flags ask for; the run's own options (`--resume`, `--yes`, …) stay here.
    pub fn request(&self) -> SweepRequest {
        SweepRequest {
            kernel: self.kernel.clone(),
            preset: self.preset,
            condition: self.condition,
            solved: self.solved.clone(),
            fix: self.fix.clone(),
            numeric: self.numeric,
            vary: self.vary.clone(),
            random: self.random,
            lhs: self.lhs,
            seed: self.seed,
            bounds: self.bounds.clone(),
            score: self.score,
            out: self.out.clone(),
            plot: self.plot.clone(),
            top: self.top,
            by: self.by.map(|b| match b {
                By::Score => request::By::Score,
                By::Omega => request::By::Omega,
            }),
            shard: self.shard.clone(),
            frame_condition: self.frame_condition,
        }
    }
}

fn flag(flag: &'static str, reason: impl ToString) -> CliError {
    CliError::Flag {
        flag,
        reason: reason.to_string(),
    }
}

/// Sweeps beyond these need `--yes`: a typo in a count should not start a run of days.
const MAX_DESIGNS_WITHOUT_YES: u64 = 10_000_000_000;
const MAX_SECONDS_WITHOUT_YES: f64 = 24.0 * 3600.0;
/// Designs timed before the run to estimate it.
const CALIBRATION_DESIGNS: u64 = 256;

/// What the run will cost, before it starts.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Estimate {
    pub designs: u64,
    pub output_bytes: Option<f64>,
    pub time_s: f64,
}

fn estimate(sweep: &Sweep<'_>, encoder: Option<&Encoder>) -> Result<Estimate, CliError> {
    let designs = sweep.range.end - sweep.range.start;
    let calibration = sweep
        .calibrate(encoder, CALIBRATION_DESIGNS)
        .map_err(|e| flag("--out", e))?;
    let threads = rayon::current_num_threads().max(1) as f64;
    Ok(Estimate {
        designs,
        output_bytes: encoder.map(|_| calibration.bytes_per_design * designs as f64),
        time_s: calibration.seconds_per_design * designs as f64 / threads,
    })
}

/// Free bytes on the file system of `path`'s directory, when the system tells.
fn free_bytes(path: &Path) -> Option<f64> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let stat = rustix::fs::statvfs(dir).ok()?;
    Some(stat.f_bavail as f64 * stat.f_frsize as f64)
}

/// Refuses an output estimated at `output_bytes` on a file system with `free` bytes left: it
/// would fill the disk and fail late, after hours of work.
fn check_fits(path: &Path, output_bytes: f64, free: f64, described: &str) -> Result<(), CliError> {
    if output_bytes > free {
        return Err(flag(
            "--out",
            format!(
                "{}: {described}, more than the {} bytes free on its file system",
                path.display(),
                short(free)
            ),
        ));
    }
    Ok(())
}

/// Refuses a run that cannot fit on its disk, or (without `--yes`) one that is very large.
fn guard(args: &SweepArgs, e: &Estimate) -> Result<(), CliError> {
    let described = format!(
        "{} designs, estimated output {}, estimated time {} s",
        e.designs,
        e.output_bytes
            .map_or("none".to_string(), |b| format!("{} bytes", short(b))),
        short(e.time_s)
    );
    if let (Some(path), Some(bytes)) = (&args.out, e.output_bytes)
        && let Some(free) = free_bytes(path)
    {
        check_fits(path, bytes, free, &described)?;
    }
    if !args.yes && (e.designs > MAX_DESIGNS_WITHOUT_YES || e.time_s > MAX_SECONDS_WITHOUT_YES) {
        return Err(flag(
            "--yes",
            format!(
                "{described}: more than {} designs or 24 h needs --yes (or fewer designs: \
                 --vary counts, --random/--lhs N, --shard)",
                short(MAX_DESIGNS_WITHOUT_YES as f64)
            ),
        ));
    }
    if std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        eprintln!("sweep: {described}");
    }
    Ok(())
}

#[derive(Debug, Serialize)]
pub struct TopRow {
    pub design: u64,
    pub root: Option<u8>,
    pub omega_hz: Option<f64>,
    pub lambda_rad2_per_s2: Option<f64>,
    /// In --vary order, as the file's columns.
    pub swept: OrderedMap<f64>,
    pub solved: OrderedMap<f64>,
    pub solved_gamma_inertial: OrderedMap<f64>,
    pub in_bounds: Option<bool>,
    pub outside_body: Option<bool>,
    pub feasible: Option<bool>,
    pub roll_energy_fraction: Option<f64>,
}

#[derive(Debug, Serialize)]
pub struct SweepReport {
    pub solver: String,
    pub design: String,
    pub sampling: String,
    pub shard: String,
    /// Designs of this shard, and how many of them are done.
    pub designs: u64,
    pub designs_done: u64,
    pub complete: bool,
    pub rows: u64,
    pub roots: u64,
    pub feasible_roots: u64,
    pub designs_by_status: BTreeMap<&'static str, u64>,
    pub top_by: Option<RankBy>,
    pub top: Option<Vec<TopRow>>,
    pub written: Option<PathBuf>,
    /// The heat maps written by --plot.
    pub plot: Option<PathBuf>,
    /// A partial file was left for --resume.
    pub resumable: bool,
    pub elapsed_s: f64,
    /// Designs computed by this run per second of its wall time.
    pub designs_per_s: f64,
    pub threads: usize,
    /// The estimate made before the run (calibrated on its first designs).
    pub estimate: Option<Estimate>,
}

fn named<P: Display>(names: &[P], values: &[f64], suffix: &str) -> OrderedMap<f64> {
    OrderedMap(
        names
            .iter()
            .zip(values)
            .map(|(p, v)| (format!("{p}{suffix}"), *v))
            .collect(),
    )
}

fn top_row<S: Display, G: Display>(row: &Row, swept: &[S], solved: &[G]) -> TopRow {
    TopRow {
        design: row.design,
        root: row.root,
        omega_hz: row.omega_hz,
        lambda_rad2_per_s2: row.lambda_rad2_per_s2,
        swept: named(swept, &row.swept, ""),
        solved: named(solved, &row.solved, ""),
        solved_gamma_inertial: named(solved, &row.solved_gamma_inertial, "_inertial"),
        in_bounds: row.in_bounds,
        outside_body: row.outside_body,
        feasible: row.feasible,
        roll_energy_fraction: row.roll_energy_fraction,
    }
}

/// The `--top` list as reported, with the columns' names.
pub fn top_rows<S: Display, G: Display>(top: &TopK, swept: &[S], solved: &[G]) -> Vec<TopRow> {
    top.entries
        .iter()
        .map(|e| top_row(&e.row, swept, solved))
        .collect()
}

pub fn by_status(tally: &Tally) -> BTreeMap<&'static str, u64> {
    Status::ALL
        .iter()
        .zip(tally.designs_by_status)
        .map(|(s, n)| (s.name(), n))
        .collect()
}

/// The heat maps of a finished grid sweep: its rows again, in memory (a grid of a plot's size
/// costs milliseconds with a kernel), then drawn into a staged file.
fn plot(prepared: &Prepared, path: &std::path::Path) -> Result<PathBuf, CliError> {
    let batches = prepared
        .sweep()
        .table(None, Vec::new())
        .map_err(CliError::SweepTable)?;
    let plane = Plane::from_rows(prepared.space.axes(), &batches, prepared.score)
        .map_err(CliError::SweepTable)?;
    let title = format!(
        "Sweep of {} with {}",
        prepared.plan.origin,
        prepared.evaluator.name()
    );
    let file = Staged::new(path)?;
    sweep_plot::render_png(file.temp_path(), &title, &plane).map_err(|e| file.error(e))?;
    Ok(file.commit()?)
}

pub fn run(args: &SweepArgs, design: Option<&Loaded>) -> Result<SweepReport, CliError> {
    let prepared = prepare(&args.request(), design)?;
    let Prepared {
        space,
        shard,
        bounds,
        format,
        plan,
        swept,
        evaluator,
        score,
        top_by,
        ..
    } = &prepared;
    let sweep = prepared.sweep();
    let identity = SweepIdentity::new(evaluator.name(), plan, space, bounds, *score);
    let output = match (&args.out, format) {
        (Some(path), Some(format)) => Some(OutputPlan {
            destination: path,
            encoder: Encoder::new(*format, sweep.columns()).with_metadata(
                prepared
                    .provenance(provenance::command_line(std::env::args()))
                    .key_values(),
            ),
            resume: args.resume,
            restart: args.restart,
            fingerprint: identity.file(*shard, *format),
        }),
        _ => None,
    };
    let estimate = estimate(&sweep, output.as_ref().map(|o| &o.encoder))?;
    guard(args, &estimate)?;
    let options = Options {
        top: args.top.zip(*top_by),
        progress: true,
        time_limit: args.time_limit.map(Duration::from_secs_f64),
    };
    let outcome = sweep.run(&options, output)?;
    if let (Some(path), Some(format)) = (&outcome.written, *format) {
        let bytes = std::fs::metadata(path)
            .map_err(|e| OutputError::new(path, e))?
            .len();
        let record = PartRecord {
            sweep: identity.sweep(),
            shard_index: shard.index,
            shard_count: shard.count,
            designs_start: sweep.range.start,
            designs_end: sweep.range.end,
            designs_total: space.len(),
            format,
            bytes,
            solver: evaluator.name().to_string(),
            design: plan.origin.clone(),
            sampling: space.sampling().to_string(),
            swept: swept.iter().map(|p| p.to_string()).collect(),
            solved: evaluator.solved().iter().map(|p| p.to_string()).collect(),
            score: *score,
            summary: outcome.summary.clone(),
        };
        record.stage(path)?.commit()?;
    }
    let plotted = args
        .plot
        .as_deref()
        .filter(|_| outcome.designs_done == outcome.designs_total)
        .map(|path| plot(&prepared, path))
        .transpose()?;
    let mut report = report(
        plan,
        evaluator.name(),
        space,
        *shard,
        swept,
        evaluator.solved(),
        &outcome,
    );
    report.plot = plotted;
    report.estimate = Some(estimate);
    Ok(report)
}

fn report(
    plan: &Plan,
    solver: &str,
    space: &DesignSpace,
    shard: Shard,
    swept: &[SweepParameter],
    solved: &[Unknown],
    outcome: &Outcome,
) -> SweepReport {
    let tally = &outcome.summary.tally;
    let elapsed_s = outcome.elapsed.as_secs_f64();
    SweepReport {
        solver: solver.to_string(),
        design: plan.origin.clone(),
        sampling: space.sampling().to_string(),
        shard: shard.to_string(),
        designs: outcome.designs_total,
        designs_done: outcome.designs_done,
        complete: outcome.designs_done == outcome.designs_total,
        rows: tally.rows,
        roots: tally.roots,
        feasible_roots: tally.feasible_roots,
        designs_by_status: by_status(tally),
        top_by: outcome.summary.top.as_ref().map(|t| t.by),
        top: outcome
            .summary
            .top
            .as_ref()
            .map(|t| top_rows(t, swept, solved)),
        written: outcome.written.clone(),
        plot: None,
        resumable: outcome.resumable,
        elapsed_s,
        designs_per_s: if elapsed_s > 0.0 {
            outcome.designs_this_run as f64 / elapsed_s
        } else {
            0.0
        },
        threads: rayon::current_num_threads(),
        estimate: None,
    }
}

pub fn render(r: &SweepReport) -> String {
    let mut text = format!(
        "Sweep of {} with {} ({}, shard {}): {} of {} designs{}\n",
        r.design,
        r.solver,
        r.sampling,
        r.shard,
        r.designs_done,
        r.designs,
        if r.complete { "" } else { " (stopped early)" }
    );
    text += &render_counts(r.rows, r.roots, r.feasible_roots, &r.designs_by_status);
    if let (Some(top), Some(by)) = (&r.top, r.top_by) {
        text += &render_top(top, by);
    }
    if let Some(path) = &r.plot {
        text += &format!("plotted {}\n", path.display());
    }
    match (&r.written, r.resumable) {
        (Some(path), _) => text += &format!("wrote {}\n", path.display()),
        (None, true) => text += "partial output kept; rerun with --resume to continue\n",
        _ => {}
    }
    text += &format!(
        "{:.3} s, {:.0} designs/s on {} threads\n",
        r.elapsed_s, r.designs_per_s, r.threads
    );
    text
}

/// The `--top` table, best first.
pub fn render_top(top: &[TopRow], by: RankBy) -> String {
    let mut text = String::new();
    let by = match by {
        RankBy::Score => "decoupling score",
        RankBy::Omega => "lowest Ω_TRA",
    };
    text += &format!("top {} feasible roots by {by}:\n", top.len());
    if let Some(first) = top.first() {
        let mut headers = vec!["design".to_string(), "root".to_string()];
        headers.extend(first.swept.0.iter().map(|(k, _)| k.clone()));
        headers.push("Ω_TRA [Hz]".to_string());
        headers.extend(first.solved.0.iter().map(|(k, _)| k.clone()));
        headers.push("score".to_string());
        let mut t = Table::new(headers);
        for row in top {
            let mut cells = vec![
                row.design.to_string(),
                row.root.map_or(String::new(), |k| k.to_string()),
            ];
            cells.extend(row.swept.0.iter().map(|(_, v)| format!("{v:.4}")));
            cells.push(row.omega_hz.map_or(String::new(), |v| format!("{v:.3}")));
            cells.extend(row.solved.0.iter().map(|(_, v)| format!("{v:.4}")));
            cells.push(
                row.roll_energy_fraction
                    .map_or("-".to_string(), |v| format!("{v:.5}")),
            );
            t.row(cells);
        }
        text += &t.to_string();
    }
    text
}

/// Rows, roots and designs per status.
pub fn render_counts(
    rows: u64,
    roots: u64,
    feasible_roots: u64,
    designs_by_status: &BTreeMap<&'static str, u64>,
) -> String {
    let statuses: Vec<String> = designs_by_status
        .iter()
        .filter(|(_, n)| **n > 0)
        .map(|(s, n)| format!("{s} {n}"))
        .collect();
    format!(
        "rows {rows}, real roots {roots}, feasible roots {feasible_roots}\ndesigns by status: {}\n",
        statuses.join(", ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The decision behind the free-space refusal, with the free space injected (the binary
    /// test on a small tmpfs needs the right to mount one).
    #[test]
    fn an_output_larger_than_the_free_space_is_refused() {
        let path = Path::new("out/s.parquet");
        let refused = check_fits(path, 2.5e6, 1.048576e6, "10000 designs")
            .expect_err("2.5 MB does not fit in 1 MiB");
        let message = refused.to_string();
        assert!(message.contains("--out"), "{message}");
        assert!(message.contains("out/s.parquet"), "{message}");
        assert!(message.contains("1.04858e6 bytes free"), "{message}");
        assert!(check_fits(path, 1.0e6, 1.048576e6, "4000 designs").is_ok());
        assert!(check_fits(path, 1.048576e6, 1.048576e6, "exactly").is_ok());
    }
}
