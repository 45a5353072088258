//! Solved layouts written as design files (`solve --save-design`, `example N --save-designs`):
//! the file every command reads, so a solved root feeds `frf --compare`, `check` or `coupling`.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::design::parameters::GammaDesign;
use crate::design_file::{self, Design};
use crate::output::atomic::Staged;

use super::error::ReportError;

/// A design file staged beside `path`, committed by the caller once every output is ready.
/// `origin` is the design it was solved from; like every output, the file is refused when it is
/// an input of the run (`output::destination`: same device and inode, naming both flags).
pub fn stage(path: &Path, design: &Design, origin: &str) -> Result<Staged, ReportError> {
    let text = format!(
        "# Written by rollaxis {}: {}, solved on {origin}.\n{}",
        env!("CARGO_PKG_VERSION"),
        design.name,
        design_file::to_toml(design)
    );
    let mut staged = Staged::new(path)?;
    staged
        .file()
        .write_all(text.as_bytes())
        .map_err(|e| staged.error(e))?;
    Ok(staged)
}

/// Writes one solved layout now.
pub fn save(path: &Path, design: &Design, origin: &str) -> Result<PathBuf, ReportError> {
    Ok(stage(path, design, origin)?.commit()?)
}

/// The solved layout of root `k` (0 = the lowest) as a design named after what was solved.
pub fn root_design(label: &str, k: usize, design: &GammaDesign) -> Design {
    Design {
        name: format!("{label}, root {k}"),
        system: design.system(),
    }
}
