//! `rollaxis optimize`: the flags of an optimisation (`report::optimize` sweeps, runs, saves and
//! renders it).

use std::path::PathBuf;

use clap::Args;

use rollaxis::sweep::optimize::{Method, Objective};

pub use rollaxis::report::optimize::*;

use super::selection_flags::SelectionFlags;
use rollaxis::report::sweep::SweepRequest;

#[derive(Debug, Args)]
pub struct OptimizeArgs {
    #[command(flatten)]
    pub selection: SelectionFlags,
    /// A parameter to choose and its range, `name=lo:hi` (repeatable; names as `sweep --vary`).
    #[arg(
        long,
        value_name = "NAME=LO:HI",
        required = true,
        allow_hyphen_values = true
    )]
    pub vary: Vec<String>,
    /// score (maximise the coupled roll's θx energy fraction) or peak:DOF (minimise the FRF peak
    /// of eps_x … theta_z in dB under the frf defaults).
    #[arg(long, value_name = "score|peak:DOF", default_value = "score")]
    pub objective: Objective,
    /// Only roots with Ω_TRA in lo:hi Hz count.
    #[arg(long, value_name = "LO:HI", allow_hyphen_values = true)]
    pub omega_band_hz: Option<String>,
    /// Feasible only when every solved γ lies in [lo, hi] (`LO:HI`), and a named solved γ or
    /// principal stiffness in N/m in its own range (`NAME=LO:HI`, instead of LO:HI for it);
    /// repeatable, as `sweep --bounds`.
    #[arg(long, value_name = "[NAME=]LO:HI", allow_hyphen_values = true)]
    pub bounds: Vec<String>,
    /// Latin-hypercube designs of the first sweep.
    #[arg(long, value_name = "N", default_value_t = 1000)]
    pub sweep_designs: u64,
    /// Local runs (gradient or Nelder–Mead), from the best distinct designs of the sweep.
    #[arg(long, value_name = "K", default_value_t = 8)]
    pub starts: usize,
    /// Iterations per local run.
    #[arg(long, value_name = "N", default_value_t = 150)]
    pub max_iterations: u64,
    /// The local runs: gradient (L-BFGS on the exact gradient; the score only), nelder-mead, or
    /// auto (the gradient where the objective has one).
    #[arg(long, value_name = "nelder-mead|gradient|auto", default_value = "auto")]
    pub method: Method,
    /// Seed of the first sweep.
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,
    /// Write the best design (its solved root in place) as a design file.
    #[arg(long, value_name = "FILE.toml")]
    pub save_design: Option<PathBuf>,
}

impl OptimizeArgs {
    pub fn request(&self) -> OptimizeRequest {
        let flags = &self.selection;
        OptimizeRequest {
            selection: SweepRequest {
                kernel: flags.kernel.clone(),
                preset: flags.preset.and_then(|n| u8::try_from(n).ok()),
                condition: flags.condition,
                solved: flags.solved.clone(),
                fix: flags.fix.clone(),
                numeric: flags.numeric,
                ..SweepRequest::default()
            },
            vary: self.vary.clone(),
            objective: self.objective,
            omega_band_hz: self.omega_band_hz.clone(),
            bounds: self.bounds.clone(),
            sweep_designs: self.sweep_designs,
            starts: self.starts,
            max_iterations: self.max_iterations,
            method: self.method,
            seed: self.seed,
            save_design: self.save_design.clone(),
        }
    }
}
