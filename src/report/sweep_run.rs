//! A sweep run to its end: the rows streamed to `--out` with a checkpoint and the file's record,
//! the `--top` list and the heat maps, refused up front when its output would not fit on its disk
//! or (unconfirmed) when it is very large. Flags are parsed and checked completely
//! ([`super::sweep::prepare`]), and the output path opened, before the first design is solved,
//! so bad input costs nothing and leaves nothing behind.

use std::collections::BTreeMap;
use std::fmt::Display;
use std::path::{Path, PathBuf};
use std::time::Duration;

use serde::Serialize;

use crate::design::parameters::Unknown;
use crate::design_file::plausible::short;
use crate::output::atomic::{OutputError, Staged};
use crate::sweep::design_rows::Tally;
use crate::sweep::evaluator::Status;
use crate::sweep::file::Encoder;
use crate::sweep::fingerprint::SweepIdentity;
use crate::sweep::parameter::SweepParameter;
use crate::sweep::part::PartRecord;
use crate::sweep::plane::Plane;
use crate::sweep::plot as sweep_plot;
use crate::sweep::rows::Row;
use crate::sweep::run::{Options, Outcome, OutputPlan, Sweep};
use crate::sweep::setup::Plan;
use crate::sweep::shard::Shard;
use crate::sweep::space::DesignSpace;
use crate::sweep::top::{RankBy, TopK};

use super::ReportError;
use super::loaded::Loaded;
use super::ordered::OrderedMap;
use super::sweep::{Prepared, SweepRequest, prepare};
use super::table::Table;

/// How a sweep runs, beside what it computes ([`SweepRequest`]).
#[derive(Debug, Clone, Default)]
pub struct RunRequest {
    /// Continue from the checkpoint of an interrupted run into the output (`--resume`).
    pub resume: bool,
    /// Discard such a checkpoint and start over (`--restart`).
    pub restart: bool,
    /// Run a sweep beyond the size or the estimated time that needs confirming (`--yes`).
    pub yes: bool,
    /// Stop at the first checkpoint after this many seconds (`--time-limit`).
    pub time_limit_s: Option<f64>,
    /// The command line, as the output file's provenance records it.
    pub command_line: String,
}

fn flag(flag: &'static str, reason: impl ToString) -> ReportError {
    ReportError::Flag {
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

fn estimate(sweep: &Sweep<'_>, encoder: Option<&Encoder>) -> Result<Estimate, ReportError> {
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
fn check_fits(
    path: &Path,
    output_bytes: f64,
    free: f64,
    described: &str,
) -> Result<(), ReportError> {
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
fn guard(args: &SweepRequest, run: &RunRequest, e: &Estimate) -> Result<(), ReportError> {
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
    if !run.yes && (e.designs > MAX_DESIGNS_WITHOUT_YES || e.time_s > MAX_SECONDS_WITHOUT_YES) {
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
fn plot(prepared: &Prepared, path: &std::path::Path) -> Result<PathBuf, ReportError> {
    let batches = prepared
        .sweep()
        .table(None, Vec::new())
        .map_err(ReportError::SweepTable)?;
    let plane = Plane::from_rows(prepared.space.axes(), &batches, prepared.score)
        .map_err(ReportError::SweepTable)?;
    let title = format!(
        "Sweep of {} with {}",
        prepared.plan.origin,
        prepared.evaluator.name()
    );
    let file = Staged::new(path)?;
    sweep_plot::render_png(file.temp_path(), &title, &plane).map_err(|e| file.error(e))?;
    Ok(file.commit()?)
}

/// Runs the sweep `args` asks for to its end (or `run`'s time limit), writing its rows and record
/// when it has an output, and reports it.
pub fn run(
    args: &SweepRequest,
    run: &RunRequest,
    design: Option<&Loaded>,
) -> Result<SweepReport, ReportError> {
    let prepared = prepare(args, design)?;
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
            encoder: Encoder::new(*format, sweep.columns())
                .with_metadata(prepared.provenance(run.command_line.clone()).key_values()),
            resume: run.resume,
            restart: run.restart,
            fingerprint: identity.file(*shard, *format),
        }),
        _ => None,
    };
    let estimate = estimate(&sweep, output.as_ref().map(|o| &o.encoder))?;
    guard(args, run, &estimate)?;
    let options = Options {
        top: args.top.zip(*top_by),
        progress: true,
        time_limit: run.time_limit_s.map(Duration::from_secs_f64),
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
