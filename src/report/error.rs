//! Every way a report can fail. All of them are the caller's input (a design, a named input, an
//! output path) or a design the physics cannot answer for; each message names the culprit.

use crate::assembly::AssemblyError;
use crate::design::alignment::AlignmentError;
use crate::design::solver::SolveError;
use crate::design_file::DesignError;
use crate::output::atomic::OutputError;
use crate::sweep::feasibility::FeasibilityError;
use crate::sweep::kernel_evaluator::KernelSetupError;
use crate::sweep::merge::MergeError;
use crate::sweep::run::RunError;
use crate::sweep::setup::PlanError;
use crate::sweep::shard::ShardError;
use crate::sweep::space::SpaceError;
use crate::sweep::table::TableError;

#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error(transparent)]
    Design(#[from] DesignError),
    #[error("{origin}: {source}")]
    Assembly {
        origin: String,
        source: AssemblyError,
    },
    #[error(transparent)]
    Output(#[from] OutputError),
    /// An input refused, named as the command line names it (`--fix`, `--bounds`); the Python
    /// bindings say which of their arguments it is.
    #[error("{flag}: {reason}")]
    Flag { flag: &'static str, reason: String },
    /// A design selection the solver cannot answer; `what` names the design and the selection.
    #[error("{what}: {source}")]
    Solve { what: String, source: SolveError },
    #[error("{what}: {source}")]
    Align {
        what: String,
        source: AlignmentError,
    },
    /// The swept axes or their sampling.
    #[error(transparent)]
    SweepSpace(#[from] SpaceError),
    #[error(transparent)]
    Shard(#[from] ShardError),
    /// What a sweep solves: its preset, kernel or selection on its design.
    #[error(transparent)]
    SweepPlan(#[from] PlanError),
    #[error(transparent)]
    KernelSetup(#[from] KernelSetupError),
    #[error(transparent)]
    Feasibility(#[from] FeasibilityError),
    /// The rows of a sweep in memory, or their heat map, could not be built.
    #[error(transparent)]
    SweepTable(#[from] TableError),
    /// Parts of a sweep that cannot be merged into one file, or the merged file not written.
    #[error(transparent)]
    SweepMerge(#[from] MergeError),
    #[error(transparent)]
    SweepRun(#[from] RunError),
    /// A failure of `rollaxis bench`, whose harness lives with the command above the library.
    #[error(transparent)]
    Bench(Box<dyn std::error::Error + Send + Sync>),
    /// A computed quantity came out NaN or infinite: the design is degenerate (e.g. singular).
    #[error("{origin}: {quantity} is not finite; the design is degenerate")]
    NotFinite { origin: String, quantity: String },
    /// A report that serde could not write as JSON.
    #[error("cannot write the report as JSON: {0}")]
    Json(#[from] serde_json::Error),
}

impl ReportError {
    /// Exit status of the command line for every failure: the caller asked for something that
    /// cannot be done as given.
    pub const EXIT_CODE: u8 = 2;
}
