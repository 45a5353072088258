//! The 0 Hz rule of `analysis::zero_hz` as a refusal of `--f-min-hz`.

use crate::analysis::frf::FrfSettings;
use crate::analysis::zero_hz;

use super::error::CliError;
use super::loaded::Loaded;

pub fn check_grid(loaded: &Loaded, settings: &FrfSettings) -> Result<(), CliError> {
    zero_hz::check_grid(&loaded.assembled, settings).map_err(|e| CliError::Flag {
        flag: "--f-min-hz",
        reason: format!("{}: {e}", loaded.origin),
    })
}
