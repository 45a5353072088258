//! `rollaxis frf`: the flags of the displacement spectrum (`report::frf` computes, writes and
//! renders it).

use std::path::PathBuf;

use clap::Args;
use rollaxis::analysis::frf::FrfSettings;

pub use rollaxis::report::frf::*;

use super::CliError;
use super::values;

#[derive(Debug, Args)]
pub struct FrfArgs {
    /// Write the spectrum of --design as CSV (dB and complex SI values per frequency).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Draw the six-panel spectrum plot (PNG) of --design and every --compare design.
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,
    /// Another design file to overlay on the plot and the peak table (repeatable).
    #[arg(long, value_name = "FILE")]
    pub compare: Vec<PathBuf>,
    #[command(flatten)]
    pub grid: GridArgs,
}

/// The excitation and the frequency grid.
#[derive(Debug, Clone, Args)]
pub struct GridArgs {
    /// Lowest frequency [Hz].
    #[arg(long, value_name = "HZ", default_value_t = FrfSettings::default().f_start_hz,
          value_parser = values::frequency_or_zero_hz, allow_hyphen_values = true)]
    pub f_min_hz: f64,
    /// Highest frequency [Hz].
    #[arg(long, value_name = "HZ", default_value_t = FrfSettings::default().f_end_hz,
          value_parser = values::frequency_hz, allow_hyphen_values = true)]
    pub f_max_hz: f64,
    /// Number of equally spaced frequencies, both ends included.
    #[arg(long, value_name = "N", default_value_t = FrfSettings::default().points,
          value_parser = values::points, allow_hyphen_values = true)]
    pub points: usize,
    /// Amplitude of the harmonic torque about the driveline axis x' [N·m].
    #[arg(long, value_name = "N_M", default_value_t = FrfSettings::default().torque_n_m,
          value_parser = values::torque_n_m, allow_hyphen_values = true)]
    pub torque_n_m: f64,
}

impl GridArgs {
    pub fn request(&self) -> GridRequest {
        GridRequest {
            f_min_hz: self.f_min_hz,
            f_max_hz: self.f_max_hz,
            points: self.points,
            torque_n_m: self.torque_n_m,
        }
    }

    pub fn settings(&self) -> Result<FrfSettings, CliError> {
        self.request().settings()
    }
}
