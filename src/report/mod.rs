//! The results of the commands as data: a design loaded from its file and assembled, and the
//! serialisable reports of its modes, spectrum, solved selections and sweeps, each with its
//! text rendering. The command line (`src/cli/`) prints them as tables or JSON; the Python
//! bindings return them as dicts and Arrow tables. No flag parsing here: requests are plain
//! structs, failures a typed [`ReportError`] whose message names the input.

pub mod align;
pub mod align_sensitivity;
pub mod check;
pub mod coupling;
pub mod coupling_engine;
pub mod coupling_files;
pub mod design;
pub mod error;
pub mod example;
pub mod finite;
pub mod frf;
pub mod loaded;
pub mod modes;
pub mod optimize;
pub mod ordered;
pub mod saved_design;
pub mod sensitivity;
pub mod solution;
pub mod solve;
pub mod sweep;
pub mod sweep_merge;
pub mod sweep_run;
pub mod table;
pub mod tolerance;

pub use error::ReportError;
