//! `sweep`: the rows of `rollaxis sweep --out FILE.parquet` as a `pyarrow.Table`, handed over
//! through the Arrow C data interface (no copy, no file).

use arrow_pyarrow::{IntoPyArrow, Table};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rollaxis::report::sweep::{self as report_sweep, By, SweepRequest};

use crate::design::Design;
use crate::errors::report_error;

/// `name=lo:hi[:count]` from a range given as text ("0.5:1.0:51") or a tuple (lo, hi[, count]).
fn axis(name: &str, range: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(text) = range.extract::<String>() {
        return Ok(format!("{name}={text}"));
    }
    if let Ok((lo, hi, count)) = range.extract::<(f64, f64, u64)>() {
        return Ok(format!("{name}={lo}:{hi}:{count}"));
    }
    if let Ok((lo, hi)) = range.extract::<(f64, f64)>() {
        return Ok(format!("{name}={lo}:{hi}"));
    }
    Err(PyValueError::new_err(format!(
        "vary: `{name}`: give \"lo:hi[:count]\" or a tuple (lo, hi[, count])"
    )))
}

fn py_option<T: ToString>(v: Option<T>) -> String {
    v.map_or_else(|| "None".to_string(), |v| v.to_string())
}

fn py_bool(v: bool) -> String {
    if v { "True" } else { "False" }.to_string()
}

/// The call as Python would print it, for the table's `rollaxis.command_line`.
fn python_call(arguments: &[(&str, String)]) -> String {
    let text: Vec<String> = arguments.iter().map(|(k, v)| format!("{k}={v}")).collect();
    format!("rollaxis.sweep({})", text.join(", "))
}

/// Solves many designs: a grid (ranges with a count), `random=N` or `lhs=N` draws (ranges
/// without one, `seed`) over the swept parameters of `vary`, an ordered dict such as
/// `{"gy_m3": (0.5, 1.0, 51), "gz_m3": "0.6:1.2:61"}` (the names of `rollaxis sweep --vary`).
///
/// `preset` (2, 3, 4) or `kernel` (a generated kernel's name, on `design`) selects what is solved;
/// `numeric=True` uses the numeric solver instead. `bounds=(lo, hi)` makes solved γ outside the
/// range infeasible, `score=True` adds `roll_energy_fraction`, `top=K` keeps only the K best
/// feasible roots (by `by`: "omega", or "score"), best first; `shard=(k, n)` computes part k of n.
///
/// Returns a `pyarrow.Table` with the columns, types and rows of the Parquet file of the same
/// sweep (swept columns in `vary` order); its schema metadata says how it was made
/// (`rollaxis.command_line`, `rollaxis.kernel`, `rollaxis.design_hash`, …). The GIL is released
/// while the sweep runs on all cores.
#[pyfunction]
#[pyo3(signature = (vary, design = None, preset = None, kernel = None, lhs = None, random = None,
                    seed = 0, score = false, bounds = None, top = None, by = None, numeric = false,
                    shard = None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep<'py>(
    py: Python<'py>,
    vary: &Bound<'py, PyDict>,
    design: Option<&Design>,
    preset: Option<u8>,
    kernel: Option<String>,
    lhs: Option<u64>,
    random: Option<u64>,
    seed: u64,
    score: bool,
    bounds: Option<(f64, f64)>,
    top: Option<usize>,
    by: Option<&str>,
    numeric: bool,
    shard: Option<(u64, u64)>,
) -> PyResult<Bound<'py, PyAny>> {
    let vary = vary
        .iter()
        .map(|(k, v)| axis(&k.extract::<String>()?, &v))
        .collect::<PyResult<Vec<_>>>()?;
    let by = match by {
        None => None,
        Some("omega") => Some(By::Omega),
        Some("score") => Some(By::Score),
        Some(other) => {
            return Err(PyValueError::new_err(format!(
                "by: `{other}` is not a ranking (available: omega, score)"
            )));
        }
    };
    if preset.is_some() && kernel.is_some() {
        return Err(PyValueError::new_err(
            "preset: give either preset or kernel, not both",
        ));
    }
    if preset.is_none() && kernel.is_none() {
        return Err(PyValueError::new_err(
            "kernel: give kernel=NAME or preset=N",
        ));
    }
    if random.is_some() && lhs.is_some() {
        return Err(PyValueError::new_err(
            "lhs: give either random or lhs, not both",
        ));
    }
    let call = python_call(&[
        ("vary", format!("{vary:?}")),
        (
            "design",
            py_option(design.map(|d| format!("{:?}", d.origin))),
        ),
        ("preset", py_option(preset)),
        (
            "kernel",
            py_option(kernel.as_ref().map(|k| format!("{k:?}"))),
        ),
        ("lhs", py_option(lhs)),
        ("random", py_option(random)),
        ("seed", seed.to_string()),
        ("score", py_bool(score)),
        (
            "bounds",
            py_option(bounds.map(|(lo, hi)| format!("({lo}, {hi})"))),
        ),
        ("top", py_option(top)),
        (
            "by",
            py_option(by.map(|b| format!("{:?}", format!("{b:?}").to_lowercase()))),
        ),
        ("numeric", py_bool(numeric)),
        (
            "shard",
            py_option(shard.map(|(k, n)| format!("({k}, {n})"))),
        ),
    ]);
    let args = SweepRequest {
        kernel,
        preset,
        numeric,
        vary,
        random,
        lhs,
        seed,
        bounds: bounds
            .map(|(lo, hi)| format!("{lo}:{hi}"))
            .into_iter()
            .collect(),
        score,
        top,
        by,
        shard: shard.map(|(k, n)| format!("{k}/{n}")),
        ..SweepRequest::default()
    };
    let loaded = design.map(|d| Design::loaded(Some(d))).transpose()?;
    let batches = py
        .detach(|| report_sweep::table(&args, loaded.as_ref(), call))
        .map_err(report_error)?;
    let schema = batches
        .first()
        .map(|b| b.schema())
        .ok_or_else(|| PyValueError::new_err("the sweep produced no table"))?;
    Table::try_new(batches, schema)
        .map_err(|e| PyValueError::new_err(e.to_string()))?
        .into_pyarrow(py)
}
