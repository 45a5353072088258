//! `rollaxis align`: the flags of a TRA alignment (`report::align` checks, solves, reports and
//! renders it).

use clap::Args;
use rollaxis::design::alignment::AlignmentUnknown;

pub use rollaxis::report::align::*;

use super::values;

#[derive(Debug, Args)]
pub struct AlignArgs {
    /// The three unknowns, comma-separated: tau, ix2, iy2, iz2, ixy2, ixz2, iyz2 (frame inertia in
    /// kg·m², physical products of inertia; τ dimensionless).
    #[arg(long, value_name = "A,B,C", value_delimiter = ',', required = true)]
    pub solve: Vec<AlignmentUnknown>,
    /// Give a value that is not solved (repeatable): the frame inertia entries default to the
    /// design's, tau has no default.
    #[arg(long = "fix", value_name = "NAME=VALUE", value_parser = values::assignment::<AlignmentUnknown>)]
    pub fix: Vec<(AlignmentUnknown, f64)>,
    /// Also report, per solution, ∂(solved)/∂p for every fixed inertia entry of both bodies,
    /// from the generated alignment kernel's linearised (30a–c), sorted by relative size.
    #[arg(long)]
    pub sensitivity: bool,
}

impl AlignArgs {
    pub fn request(&self) -> AlignRequest {
        AlignRequest {
            solve: self.solve.clone(),
            fix: self.fix.clone(),
            sensitivity: self.sensitivity,
        }
    }
}
