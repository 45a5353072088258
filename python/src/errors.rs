//! Failures as Python exceptions: a bad design is a `DesignError` (a `ValueError`) whose message
//! names the field, as the CLI's does; every other refusal is a `ValueError` with the report's
//! text (the CLI prints the same).

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rollaxis::design_file;
use rollaxis::report::ReportError;

create_exception!(
    rollaxis,
    DesignError,
    PyValueError,
    "A design file or text was refused; the message names the field and the reason."
);

/// The CLI's message, but a path that cannot be read is named as the `path` argument, not as
/// the command-line flags that give it there.
pub fn design_error(e: design_file::DesignError) -> PyErr {
    use design_file::DesignError as E;
    DesignError::new_err(match e {
        E::Read { origin, source } => {
            format!("path {origin}: cannot read the design file: {source}")
        }
        E::NotADesignFile { origin, reason } => format!("path {origin}: {reason}"),
        other => other.to_string(),
    })
}

pub fn report_error(e: ReportError) -> PyErr {
    match e {
        ReportError::Design(d) => design_error(d),
        other => PyValueError::new_err(other.to_string()),
    }
}
