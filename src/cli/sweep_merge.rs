//! `rollaxis sweep merge PART… --out FILE`: the flags and the report of `sweep::merge`, which
//! checks the shards of one sweep and joins them into the file the unsharded sweep writes.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::{Args, Subcommand};
use serde::Serialize;

use rollaxis::sweep::merge::{self as sweep_merge, Merged};
use rollaxis::sweep::provenance;
use rollaxis::sweep::top::RankBy;

use super::CliError;
use super::sweep::{SweepArgs, TopRow, by_status, render_counts, render_top, top_rows};

/// `rollaxis sweep`: a sweep, or `merge` of the parts of one.
#[derive(Debug, Args)]
pub struct SweepCommand {
    #[command(subcommand)]
    pub action: Option<SweepAction>,
    #[command(flatten)]
    pub sweep: SweepArgs,
}

#[derive(Debug, Subcommand)]
pub enum SweepAction {
    /// Join the shards of one sweep (each written by `rollaxis sweep --shard k/n --out PART`)
    /// into the file the unsharded sweep writes, with its tallies and --top list.
    Merge(MergeArgs),
}

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The parts, in any order: every shard k/n of one sweep, each once.
    #[arg(required = true, value_name = "PART")]
    pub parts: Vec<PathBuf>,
    /// The merged file, of the parts' format (.csv or .parquet).
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
}

#[derive(Debug, Serialize)]
pub struct MergeReport {
    pub solver: String,
    pub design: String,
    pub sampling: String,
    pub parts: u64,
    pub designs: u64,
    pub rows: u64,
    pub roots: u64,
    pub feasible_roots: u64,
    pub designs_by_status: BTreeMap<&'static str, u64>,
    pub top_by: Option<RankBy>,
    pub top: Option<Vec<TopRow>>,
    pub written: PathBuf,
    pub elapsed_s: f64,
}

pub fn merge(args: &MergeArgs, design: Option<&Path>) -> Result<MergeReport, CliError> {
    let start = Instant::now();
    if design.is_some() {
        return Err(CliError::Flag {
            flag: "--design",
            reason: "sweep merge takes the design from its parts; leave out --design".into(),
        });
    }
    let command_line = provenance::command_line(std::env::args());
    let Merged {
        record,
        parts,
        summary,
    } = sweep_merge::merge(&args.parts, &args.out, &command_line)?;
    let tally = &summary.tally;
    Ok(MergeReport {
        solver: record.solver,
        design: record.design,
        sampling: record.sampling,
        parts: parts as u64,
        designs: record.designs_total,
        rows: tally.rows,
        roots: tally.roots,
        feasible_roots: tally.feasible_roots,
        designs_by_status: by_status(tally),
        top_by: summary.top.as_ref().map(|t| t.by),
        top: summary
            .top
            .as_ref()
            .map(|t| top_rows(t, &record.swept, &record.solved)),
        written: args.out.clone(),
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}

pub fn render(r: &MergeReport) -> String {
    let mut text = format!(
        "Merged {} parts of the sweep of {} with {} ({}): {} designs\n",
        r.parts, r.design, r.solver, r.sampling, r.designs
    );
    text += &render_counts(r.rows, r.roots, r.feasible_roots, &r.designs_by_status);
    if let (Some(top), Some(by)) = (&r.top, r.top_by) {
        text += &render_top(top, by);
    }
    text += &format!("wrote {} in {:.3} s\n", r.written.display(), r.elapsed_s);
    text
}
