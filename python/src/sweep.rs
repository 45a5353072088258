//! `sweep`: the rows of `rollaxis sweep --out FILE.parquet` as a `pyarrow.Table`, handed over
//! through the Arrow C data interface (no copy, no file).

use std::collections::BTreeMap;

use arrow_pyarrow::{IntoPyArrow, Table};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rollaxis::design::parameters::Unknown;
use rollaxis::report::sweep::{self as report_sweep, By, SweepRequest};

use crate::design::Design;
use crate::errors::report_error;
use crate::solve::{condition as condition_named, parameter};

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

/// One `bounds` entry as `rollaxis sweep --bounds` reads it: "lo:hi" or "name=lo:hi" as text,
/// (lo, hi) for every solved γ, or {name: (lo, hi) or "lo:hi"} for named ranges.
fn bound_texts(entry: &Bound<'_, PyAny>, out: &mut Vec<String>) -> PyResult<()> {
    let range = |range: &Bound<'_, PyAny>| -> PyResult<String> {
        if let Ok(text) = range.extract::<String>() {
            return Ok(text);
        }
        let (lo, hi) = range.extract::<(f64, f64)>().map_err(|_| {
            PyValueError::new_err(format!(
                "bounds: `{range}`: give \"lo:hi\" or a tuple (lo, hi)"
            ))
        })?;
        Ok(format!("{lo:?}:{hi:?}"))
    };
    if let Ok(named) = entry.cast::<PyDict>() {
        for (name, r) in named.iter() {
            let name = name
                .extract::<String>()
                .map_err(|_| PyValueError::new_err(format!("bounds: `{name}` is not a name")))?;
            out.push(format!("{name}={}", range(&r)?));
        }
        return Ok(());
    }
    out.push(range(entry)?);
    Ok(())
}

/// `bounds`: one entry ([`bound_texts`]) or a list of them, as the repeated flag.
fn bounds_texts(bounds: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<String>> {
    let mut out = Vec::new();
    let Some(bounds) = bounds else {
        return Ok(out);
    };
    match bounds.cast::<PyList>() {
        Ok(list) => {
            for entry in list.iter() {
                bound_texts(&entry, &mut out)?;
            }
        }
        Err(_) => bound_texts(bounds, &mut out)?,
    }
    Ok(out)
}

fn py_option<T: ToString>(v: Option<T>) -> String {
    v.map_or_else(|| "None".to_string(), |v| v.to_string())
}

fn py_bool(v: bool) -> String {
    if v { "True" } else { "False" }.to_string()
}

/// `["gy_m2", "kz_m4_n_per_m"]`, as Python prints a list of names.
fn py_names(names: &[Unknown]) -> String {
    let quoted: Vec<String> = names
        .iter()
        .map(|n| format!("{:?}", n.to_string()))
        .collect();
    format!("[{}]", quoted.join(", "))
}

/// `{"gy_m3": 0.8}`, as Python prints a dict.
fn py_fix(fix: &[(Unknown, f64)]) -> String {
    let pairs: Vec<String> = fix
        .iter()
        .map(|(n, v)| format!("{:?}: {v:?}", n.to_string()))
        .collect();
    format!("{{{}}}", pairs.join(", "))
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
/// What is solved, as `rollaxis sweep` takes it: `preset` (2, 3, 4), or `kernel` (a generated
/// kernel's name, on `design`), or `condition` ("powertrain", "frame", "least-squares") with
/// `solved` (locations γ such as "gy_m2" and principal stiffnesses in N/m such as
/// "kz_m4_n_per_m"; the kernel generated for that selection). `fix` sets γ or stiffnesses of
/// `design` before the sweep ({"gy_m3": 0.8}; not with a preset); `numeric=True` uses the numeric
/// solver instead of the kernel.
///
/// `bounds` makes solved values outside their ranges infeasible: (lo, hi) or "lo:hi" for every
/// solved γ, {name: (lo, hi)} or "name=lo:hi" for one solved γ or stiffness (N/m), or a list of
/// these (as the repeated `--bounds`). `score=True` adds `roll_energy_fraction`, `top=K` keeps
/// only the K best feasible roots (by `by`: "omega", or "score"), best first; `shard=(k, n)`
/// computes part k of n.
///
/// Returns a `pyarrow.Table` with the columns, types and rows of the Parquet file of the same
/// sweep (swept columns in `vary` order); its schema metadata says how it was made
/// (`rollaxis.command_line`, `rollaxis.kernel`, `rollaxis.design_hash`, …). The GIL is released
/// while the sweep runs on all cores. Raises `ValueError` naming the refused argument.
#[pyfunction]
#[pyo3(signature = (vary, design = None, preset = None, kernel = None, condition = None,
                    solved = None, fix = None, lhs = None, random = None, seed = 0, score = false,
                    bounds = None, top = None, by = None, numeric = false, shard = None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep<'py>(
    py: Python<'py>,
    vary: &Bound<'py, PyDict>,
    design: Option<&Design>,
    preset: Option<u8>,
    kernel: Option<String>,
    condition: Option<&str>,
    solved: Option<Vec<String>>,
    fix: Option<BTreeMap<String, f64>>,
    lhs: Option<u64>,
    random: Option<u64>,
    seed: u64,
    score: bool,
    bounds: Option<&Bound<'py, PyAny>>,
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
    let selection = condition.is_some() || solved.is_some();
    if selection && (preset.is_some() || kernel.is_some()) {
        let given = if preset.is_some() { "preset" } else { "kernel" };
        return Err(PyValueError::new_err(format!(
            "condition: {given} brings its own selection; leave out condition and solved"
        )));
    }
    if condition.is_some() != solved.is_some() {
        return Err(PyValueError::new_err(
            "solved: condition and solved go together",
        ));
    }
    if preset.is_some() && fix.is_some() {
        return Err(PyValueError::new_err(
            "fix: a preset brings its own fixed γ; use kernel or condition with solved on a design",
        ));
    }
    if preset.is_none() && kernel.is_none() && !selection {
        return Err(PyValueError::new_err(
            "kernel: give kernel=NAME, preset=N, or condition with solved",
        ));
    }
    let condition = condition.map(condition_named).transpose()?;
    let solved = solved
        .unwrap_or_default()
        .iter()
        .map(|n| parameter("solved", n))
        .collect::<PyResult<Vec<_>>>()?;
    let fix = fix
        .unwrap_or_default()
        .iter()
        .map(|(n, v)| Ok((parameter("fix", n)?, *v)))
        .collect::<PyResult<Vec<_>>>()?;
    let bounds = bounds_texts(bounds)?;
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
        (
            "condition",
            py_option(condition.map(|c| format!("{:?}", c.name()))),
        ),
        ("solved", py_option(selection.then(|| py_names(&solved)))),
        ("fix", py_option((!fix.is_empty()).then(|| py_fix(&fix)))),
        ("lhs", py_option(lhs)),
        ("random", py_option(random)),
        ("seed", seed.to_string()),
        ("score", py_bool(score)),
        (
            "bounds",
            py_option((!bounds.is_empty()).then(|| format!("{bounds:?}"))),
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
        condition,
        solved,
        fix,
        numeric,
        vary,
        random,
        lhs,
        seed,
        bounds,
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
