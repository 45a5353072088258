//! `import rollaxis`: the runtime crate from Python. Every function returns what the command of
//! the same name prints with `--json` (the same report, so the same numbers), with arrays as numpy
//! arrays, sweeps as `pyarrow.Table` (Arrow C data interface, no copy) and the generated batched
//! kernels on numpy columns with the GIL released.

mod analysis;
mod batch;
mod design;
mod errors;
mod kernel;
mod output_memory;
mod solve;
mod sweep;

use pyo3::prelude::*;

#[pymodule]
fn _rollaxis(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("DesignError", py.get_type::<errors::DesignError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<design::Design>()?;
    m.add_class::<kernel::Kernel>()?;
    m.add_function(wrap_pyfunction!(analysis::modes, m)?)?;
    m.add_function(wrap_pyfunction!(analysis::frf, m)?)?;
    m.add_function(wrap_pyfunction!(solve::solve, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(kernel::kernels, m)?)?;
    m.add_function(wrap_pyfunction!(kernel::kernel, m)?)?;
    Ok(())
}
