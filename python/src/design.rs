//! `rollaxis.Design`: a validated design (the TOML design file of every command).

use std::path::PathBuf;

use pyo3::prelude::*;
use rollaxis::design_file;
use rollaxis::report::loaded::{self, EMBEDDED_ORIGIN, Loaded};

use crate::errors::{design_error, report_error};

/// A validated design: bodies, mounts, damping and layout, as in a design file (SI units).
///
/// Build one with `Design.default()`, `Design.load(path)` or `Design.from_toml(text)`; write it
/// back with `to_toml()`. Every function of the package takes one (default: the embedded
/// Table 1 / Example I design).
#[pyclass(module = "rollaxis", frozen, eq, skip_from_py_object)]
#[derive(Clone)]
pub struct Design {
    pub inner: design_file::Design,
    /// Where it came from, for messages: a path, "embedded default design" or "<text>".
    pub origin: String,
}

/// Two designs are equal when their contents are, wherever they came from.
impl PartialEq for Design {
    fn eq(&self, other: &Self) -> bool {
        self.inner == other.inner
    }
}

#[pymethods]
impl Design {
    /// The embedded default design: the paper's Table 1 with the Example I layout.
    #[staticmethod]
    fn default() -> Self {
        Self {
            inner: design_file::default_design(),
            origin: EMBEDDED_ORIGIN.to_string(),
        }
    }

    /// Reads and validates a design file; raises `DesignError` naming the field on bad input.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        Ok(Self {
            inner: design_file::load_design(&path).map_err(design_error)?,
            origin: path.display().to_string(),
        })
    }

    /// Parses and validates design TOML text; raises `DesignError` naming the field.
    #[staticmethod]
    #[pyo3(signature = (text, origin = "<text>"))]
    fn from_toml(text: &str, origin: &str) -> PyResult<Self> {
        Ok(Self {
            inner: design_file::parse_design(text, origin).map_err(design_error)?,
            origin: origin.to_string(),
        })
    }

    /// The design as design-file TOML, which `from_toml` and every command read back.
    fn to_toml(&self) -> String {
        design_file::to_toml(&self.inner)
    }

    /// Writes `to_toml()` to `path`.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        std::fs::write(&path, self.to_toml()).map_err(|e| {
            pyo3::exceptions::PyOSError::new_err(format!("cannot write {}: {e}", path.display()))
        })
    }

    /// The name the design is shown under.
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    fn __repr__(&self) -> String {
        format!("Design({:?}, from {})", self.inner.name, self.origin)
    }
}

impl Design {
    /// The design (default: the embedded one) assembled into Eq. (15).
    pub fn loaded(design: Option<&Design>) -> PyResult<Loaded> {
        let d = design.cloned().unwrap_or_else(Self::default);
        loaded::assemble(d.inner, d.origin).map_err(report_error)
    }
}
