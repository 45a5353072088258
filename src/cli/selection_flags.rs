//! The selection flags that `tolerance` and `optimize` take as `solve` and `sweep` do: a preset,
//! a kernel by name, or a condition with the unknowns to solve, fixed values, and the solver.

use clap::Args;

use rollaxis::design::numeric::Condition;
use rollaxis::design::parameters::Unknown;

use super::solve;
use super::values;

#[derive(Debug, Args)]
pub struct SelectionFlags {
    /// One of the paper's selections: 2 (Example II), 3 (Example III), 4 (Example IV).
    #[arg(long, value_name = "N", value_parser = solve::preset_number,
          conflicts_with_all = ["condition", "solved", "kernel"])]
    pub preset: Option<u32>,
    /// A generated kernel by name (see `solve --list-kernels`).
    #[arg(long, value_name = "NAME", conflicts_with_all = ["condition", "solved"])]
    pub kernel: Option<String>,
    /// The condition to satisfy, as `solve --condition`.
    #[arg(long, value_parser = solve::condition_name)]
    pub condition: Option<Condition>,
    /// The unknowns to solve, comma-separated, as `solve --solved`.
    #[arg(long, value_name = "NAMES", value_delimiter = ',')]
    pub solved: Vec<Unknown>,
    /// A fixed γ or stiffness (N/m), as `solve --fix` (repeatable).
    #[arg(long = "fix", value_name = "NAME=VALUE", value_parser = values::assignment::<Unknown>)]
    pub fix: Vec<(Unknown, f64)>,
    /// The numeric solver even where a generated kernel exists.
    #[arg(long)]
    pub numeric: bool,
}
