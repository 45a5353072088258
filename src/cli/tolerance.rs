//! `rollaxis tolerance`: the flags of a tolerance study (`report::tolerance` solves, samples,
//! plots and renders it).

use std::path::PathBuf;

use clap::Args;

use rollaxis::analysis::tolerance::ToleranceSpec;
use rollaxis::design::numeric::FrameCondition;

pub use rollaxis::report::tolerance::*;

use super::selection_flags::SelectionFlags;
use super::solve::{self, SolveRequest};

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

impl ToleranceArgs {
    pub fn request(&self) -> ToleranceRequest {
        let flags = &self.selection;
        ToleranceRequest {
            selection: SolveRequest {
                preset: flags.preset,
                kernel: flags.kernel.clone(),
                condition: flags.condition,
                frame_condition: self.frame_condition,
                solved: flags.solved.clone(),
                fix: flags.fix.clone(),
                numeric: flags.numeric,
                ..SolveRequest::default()
            },
            root: self.root,
            tolerances: self.tol.clone(),
            samples: self.samples,
            seed: self.seed,
            plot: self.plot.clone(),
        }
    }
}
