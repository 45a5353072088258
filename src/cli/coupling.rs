//! `rollaxis coupling`: the flags of a coupling study (`report::coupling` computes, writes and
//! renders it).

use std::path::PathBuf;

use clap::Args;

pub use rollaxis::report::coupling::*;

use super::coupling_engine::EngineArgs;
use super::frf::GridArgs;
use super::values;

#[derive(Debug, Args)]
pub struct CouplingArgs {
    /// Write the coupling measures and the powertrain responses per frequency as CSV.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Plot the coupling measures and the grounded vs coupled powertrain responses (PNG).
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,
    /// Largest relative error ‖q_e − q0_e‖/‖q_e‖ of the grounded-powertrain model accepted in
    /// its domain of validity.
    #[arg(long, value_name = "TOL", default_value_t = 0.1,
          value_parser = values::positive, allow_hyphen_values = true)]
    pub tolerance: f64,
    #[command(flatten)]
    pub grid: GridArgs,
    #[command(flatten)]
    pub engine: EngineArgs,
}

impl CouplingArgs {
    pub fn request(&self) -> CouplingRequest {
        CouplingRequest {
            out: self.out.clone(),
            plot: self.plot.clone(),
            tolerance: self.tolerance,
            grid: self.grid.request(),
            engine: self.engine.inputs(),
        }
    }
}
