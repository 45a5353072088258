//! `modes` and `frf`: the reports of `rollaxis modes --json` and `rollaxis frf` as numpy arrays.

use numpy::{Complex64, IntoPyArray, PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rollaxis::design_file::plausible;
use rollaxis::report::frf as report_frf;
use rollaxis::report::modes::{self as report_modes, ModalReport};

use crate::design::Design;
use crate::errors::report_error;

fn matrix<'py>(py: Python<'py>, rows: Vec<Vec<f64>>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    PyArray2::from_vec2(py, &rows).map_err(|e| PyValueError::new_err(e.to_string()))
}

fn modal<'py>(py: Python<'py>, r: &ModalReport) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item(
        "frequencies_hz",
        PyArray1::from_slice(py, &r.frequencies_hz),
    )?;
    let eigen: Vec<f64> = r.modes.iter().map(|m| m.eigenvalue_rad2_per_s2).collect();
    d.set_item("eigenvalues_rad2_per_s2", eigen.into_pyarray(py))?;
    let labels: Vec<&str> = r
        .modes
        .first()
        .map(|m| {
            m.energy_distribution_percent
                .0
                .iter()
                .map(|(l, _)| l.as_str())
                .collect()
        })
        .unwrap_or_default();
    d.set_item("dof", labels)?;
    let energy = r
        .modes
        .iter()
        .map(|m| {
            m.energy_distribution_percent
                .0
                .iter()
                .map(|(_, v)| *v)
                .collect()
        })
        .collect();
    d.set_item("energy_distribution_percent", matrix(py, energy)?)?;
    let shapes = r.modes.iter().map(|m| m.shape.clone()).collect();
    d.set_item("shapes", matrix(py, shapes)?)?;
    let dominant: Vec<&str> = r.modes.iter().map(|m| m.dominant_dof.as_str()).collect();
    d.set_item("dominant_dof", dominant)?;
    d.set_item("tra_roll_mode", r.tra_roll_mode)?;
    Ok(d)
}

/// Natural modes of the coupled 12-DOF system and of its two decoupled sub-systems.
///
/// Returns a dict: `frequencies_hz` (12,), `eigenvalues_rad2_per_s2` (12,), `dof` (the 12 DOF
/// labels), `energy_distribution_percent` (12 modes × 12 DOF, kinetic energy in %), `shapes` (12 modes ×
/// 12 DOF, mass-normalised, m and rad in Γ_TRA), `dominant_dof`, `tra_roll_mode` (0-based index or
/// None), `design` (its name) and `subsystems` with `powertrain_on_rigid_frame` and
/// `frame_with_powertrain_blocked` (the same keys, 6 modes). The numbers are `rollaxis modes --json`'s.
#[pyfunction]
#[pyo3(signature = (design = None))]
pub fn modes<'py>(py: Python<'py>, design: Option<&Design>) -> PyResult<Bound<'py, PyDict>> {
    let loaded = Design::loaded(design)?;
    let r = report_modes::report(&loaded).map_err(report_error)?;
    let d = modal(py, &r.coupled)?;
    d.set_item("design", &r.design)?;
    let sub = PyDict::new(py);
    sub.set_item(
        "powertrain_on_rigid_frame",
        modal(py, &r.subsystems.powertrain_on_rigid_frame)?,
    )?;
    sub.set_item(
        "frame_with_powertrain_blocked",
        modal(py, &r.subsystems.frame_with_powertrain_blocked)?,
    )?;
    d.set_item("subsystems", sub)?;
    Ok(d)
}

/// A refused argument, named as the Python signature names it.
fn refused(name: &str, reason: String) -> PyErr {
    PyValueError::new_err(format!("{name}: {reason}"))
}

/// A finite number that `accept` takes, else the reason from `why`.
fn checked(name: &str, v: f64, accept: fn(f64) -> bool, why: &str) -> PyResult<f64> {
    if !v.is_finite() {
        return Err(refused(name, format!("must be a finite number, got `{v}`")));
    }
    if accept(v) {
        Ok(v)
    } else {
        Err(refused(name, format!("{why}, got {}", plausible::short(v))))
    }
}

/// Each point is a 12×12 complex solve; beyond this a run takes minutes (as the CLI's --points).
const MAX_POINTS: i64 = 1_000_000;

/// Powertrain displacement spectra q_g1 in Γ_TRA for a harmonic torque about the driveline x'.
///
/// Returns a dict: `frequency_hz` (points,), `response` (points, 6) complex in SI (m for
/// eps_x..eps_z, rad for theta_x..theta_z), `magnitude_db` (points, 6: dB re 1 mm / 1 deg, as
/// the CLI's CSV), `dof` (the six component names) and `design`. Same grid and numbers as
/// `rollaxis frf --out`.
#[pyfunction]
#[pyo3(signature = (design = None, f_min_hz = 0.0, f_max_hz = 70.0, points = 701, torque_n_m = 1.0))]
pub fn frf<'py>(
    py: Python<'py>,
    design: Option<&Design>,
    f_min_hz: f64,
    f_max_hz: f64,
    points: i64,
    torque_n_m: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let f_min_hz = checked("f_min_hz", f_min_hz, |v| v >= 0.0, "must not be negative")?;
    let f_max_hz = checked("f_max_hz", f_max_hz, |v| v > 0.0, "must be positive")?;
    if !(2..=MAX_POINTS).contains(&points) {
        return Err(refused(
            "points",
            format!("must be at least 2 and at most {MAX_POINTS}, got {points}"),
        ));
    }
    if torque_n_m == 0.0 {
        return Err(refused(
            "torque_n_m",
            "must not be zero (the response would be identically zero)".to_string(),
        ));
    }
    let torque_n_m = checked("torque_n_m", torque_n_m, |_| true, "")?;
    let settings = report_frf::GridRequest {
        f_min_hz,
        f_max_hz,
        points: points as usize,
        torque_n_m,
    }
    .settings()
    .map_err(report_error)?;
    let loaded = Design::loaded(design)?;
    let spectrum = report_frf::compute(&loaded, &settings).map_err(report_error)?;
    let response: Vec<Complex64> = spectrum
        .spectrum
        .q_g1
        .iter()
        .flat_map(|q| q.iter().copied())
        .collect();
    let n = spectrum.spectrum.frequency_hz.len();
    let d = PyDict::new(py);
    d.set_item("design", &spectrum.name)?;
    d.set_item(
        "frequency_hz",
        PyArray1::from_slice(py, &spectrum.spectrum.frequency_hz),
    )?;
    d.set_item("response", response.into_pyarray(py).reshape([n, 6])?)?;
    let db: Vec<f64> = spectrum.magnitude_db.iter().flatten().copied().collect();
    d.set_item("magnitude_db", db.into_pyarray(py).reshape([n, 6])?)?;
    d.set_item("dof", rollaxis::analysis::frf::DOF_NAMES.to_vec())?;
    Ok(d)
}
