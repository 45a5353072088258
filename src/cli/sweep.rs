//! `rollaxis sweep`: the flags of a sweep (`report::sweep` checks and prepares it,
//! `report::sweep_run` runs, writes and renders it).

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use rollaxis::design::numeric::{Condition, FrameCondition};
use rollaxis::design::parameters::Unknown;
use rollaxis::report::sweep::{self as request, SweepRequest};
use rollaxis::sweep::provenance;

pub use rollaxis::report::sweep_run::{self, *};

use super::CliError;
use super::loaded::Loaded;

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

impl SweepArgs {
    /// How the run goes: `--resume`, `--restart`, `--yes`, `--time-limit`, and the command line
    /// for the file's provenance.
    pub fn run_request(&self) -> RunRequest {
        RunRequest {
            resume: self.resume,
            restart: self.restart,
            yes: self.yes,
            time_limit_s: self.time_limit,
            command_line: provenance::command_line(std::env::args()),
        }
    }
}

pub fn run(args: &SweepArgs, design: Option<&Loaded>) -> Result<SweepReport, CliError> {
    sweep_run::run(&args.request(), &args.run_request(), design)
}
