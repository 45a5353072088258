//! A design read from its file (or the embedded default) and assembled into Eq. (15).

use std::path::Path;

use crate::assembly::{Assembled, try_assemble};
use crate::design::parameters::GammaDesign;
use crate::design_file::{self, Design};

use super::error::ReportError;

pub struct Loaded {
    pub design: Design,
    /// Where the design came from, for messages: the path or "embedded default design".
    pub origin: String,
    pub assembled: Assembled,
}

pub const EMBEDDED_ORIGIN: &str = "embedded default design";

/// `--design FILE`, or the embedded Table 1 / Example I design when absent.
pub fn load(path: Option<&Path>) -> Result<Loaded, ReportError> {
    match path {
        Some(p) => assemble(design_file::load_design(p)?, p.display().to_string()),
        None => assemble(design_file::default_design(), EMBEDDED_ORIGIN.to_string()),
    }
}

pub fn assemble(design: Design, origin: String) -> Result<Loaded, ReportError> {
    let assembled = try_assemble(&design.system).map_err(|source| ReportError::Assembly {
        origin: origin.clone(),
        source,
    })?;
    Ok(Loaded {
        design,
        origin,
        assembled,
    })
}

impl Loaded {
    /// The design described in γ (Eq. 25) relative to its own first mounts, as the solvers see it.
    pub fn gamma_design(&self) -> Result<GammaDesign, ReportError> {
        GammaDesign::from_system(self.design.system.clone()).ok_or_else(|| ReportError::Flag {
            flag: "--design",
            reason: format!(
                "{}: the first powertrain or frame mount lies on a coordinate plane of Γ_TRA, so \
                 mount locations cannot be written as ratios γ to it (Eq. 25)",
                self.origin
            ),
        })
    }
}

/// A design built by a solver, assembled for analysis under `name`.
pub fn from_gamma(name: &str, design: &GammaDesign, origin: String) -> Result<Loaded, ReportError> {
    assemble(
        Design {
            name: name.to_string(),
            system: design.system(),
        },
        origin,
    )
}
