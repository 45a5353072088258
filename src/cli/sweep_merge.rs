//! `rollaxis sweep merge PART… --out FILE`: the flags of a merge (`report::sweep_merge` checks
//! the shards of one sweep, joins them into the file the unsharded sweep writes and reports it).

use std::path::{Path, PathBuf};

use clap::{Args, Subcommand};

use rollaxis::sweep::provenance;

pub use rollaxis::report::sweep_merge::*;

use super::CliError;
use super::sweep::SweepArgs;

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

pub fn merge(args: &MergeArgs, design: Option<&Path>) -> Result<MergeReport, CliError> {
    let command_line = provenance::command_line(std::env::args());
    run(&args.parts, &args.out, &command_line, design)
}
