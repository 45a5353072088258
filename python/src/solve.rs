//! `solve`: the report of `rollaxis solve --json`, each solution with its solved layout as a
//! `Design`.

use std::collections::BTreeMap;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rollaxis::design::numeric::Condition;
use rollaxis::design::parameters::{Unknown, UnknownNameError};
use rollaxis::design_file::plausible::short;
use rollaxis::report::solve::{self as report_solve, SolveRequest};

use crate::design::Design;
use crate::errors::report_error;

/// A location γ (`gy_m2`) or a principal stiffness in N/m (`ky_m2_n_per_m`), as `--solved`;
/// a refusal names the `argument` it came from.
pub(crate) fn parameter(argument: &str, name: &str) -> PyResult<Unknown> {
    name.parse()
        .map_err(|e: UnknownNameError| PyValueError::new_err(format!("{argument}: {e}")))
}

pub(crate) fn condition(name: &str) -> PyResult<Condition> {
    Condition::ALL
        .into_iter()
        .find(|c| c.name() == name)
        .ok_or_else(|| {
            PyValueError::new_err(format!(
                "condition: `{name}` is not a condition (available: powertrain, frame, least-squares)"
            ))
        })
}

/// Solves a selection on a design: mount locations γ (Eq. 25) and principal stiffnesses of
/// mount elements (N/m); λ_TRA is always solved.
///
/// Give `preset` (2, 3 or 4: the paper's Examples II–IV), or `kernel` (a generated kernel's name,
/// see `kernels()`), or `condition` ("powertrain", "frame", "least-squares") with `solved` (γ
/// names such as ["gy_m2", "gz_m4"], or stiffnesses such as "ky_m2_n_per_m"). `fix` sets γ or
/// stiffnesses that are not solved ({"gy_m3": 0.8}),
/// `bounds` = (lo, hi) refuses fixed γ of the solved mount set outside the range (from the
/// preset, the design or `fix`) and flags solved ones outside it, `family` picks another member of a
/// least-squares family by its null-space coefficients. `numeric=True` solves with the numeric
/// solver even where a generated kernel exists (`solve --numeric`: `backend` is "numeric").
///
/// Returns the dict of `rollaxis solve --json` (the same numbers): `solutions` ascending in
/// Ω_TRA, each with `omega_hz`, `lambda_rad2_per_s2`, `gamma_tra`, `positions_tra_m`, `residual_16a`, …, and
/// `design`: the solved layout as a `Design`. Raises `ValueError` naming the refused input.
#[pyfunction]
#[pyo3(signature = (design = None, preset = None, condition = None, solved = None, fix = None,
                    kernel = None, bounds = None, family = None, numeric = false))]
#[allow(clippy::too_many_arguments)]
pub fn solve<'py>(
    py: Python<'py>,
    design: Option<&Design>,
    preset: Option<u32>,
    condition: Option<&str>,
    solved: Option<Vec<String>>,
    fix: Option<BTreeMap<String, f64>>,
    kernel: Option<String>,
    bounds: Option<(f64, f64)>,
    family: Option<Vec<f64>>,
    numeric: bool,
) -> PyResult<Bound<'py, PyDict>> {
    if preset.is_some() && (condition.is_some() || solved.is_some() || kernel.is_some()) {
        return Err(PyValueError::new_err(
            "preset: a preset brings its own selection; leave out condition, solved and kernel",
        ));
    }
    if let Some(p) = preset
        && !(2..=4).contains(&p)
    {
        return Err(PyValueError::new_err(format!(
            "preset: `{p}` is not a preset (available: 2, 3, 4)"
        )));
    }
    if let Some((lo, hi)) = bounds
        && !(lo.is_finite() && hi.is_finite() && lo <= hi)
    {
        return Err(PyValueError::new_err(format!(
            "bounds: expected finite lo <= hi, got ({}, {})",
            short(lo),
            short(hi)
        )));
    }
    let args = SolveRequest {
        preset,
        kernel,
        condition: condition.map(self::condition).transpose()?,
        solved: solved
            .unwrap_or_default()
            .iter()
            .map(|n| parameter("solved", n))
            .collect::<PyResult<_>>()?,
        fix: fix
            .unwrap_or_default()
            .iter()
            .map(|(n, v)| Ok((parameter("fix", n)?, *v)))
            .collect::<PyResult<_>>()?,
        family: family.unwrap_or_default(),
        bounds,
        numeric,
        ..SolveRequest::default()
    };
    let loaded = Design::loaded(design)?;
    let report = report_solve::run(&loaded, &args).map_err(report_error)?;
    let out = pythonize::pythonize(py, &report)
        .map_err(|e| PyValueError::new_err(e.to_string()))?
        .cast_into::<PyDict>()?;
    let solutions = out
        .get_item("solutions")?
        .ok_or_else(|| PyValueError::new_err("no solutions in the report"))?
        .cast_into::<PyList>()?;
    for (s, layout) in solutions.iter().zip(report.layouts) {
        s.set_item(
            "design",
            Design {
                inner: layout,
                origin: loaded.origin.clone(),
            },
        )?;
    }
    Ok(out)
}
