//! `rollaxis coupling`: how much of the powertrain's response comes from the frame (Courteille et
//! al. 2005, Eqs. 16–17), frequency by frequency: the coupling measures, the domain of validity
//! of the grounded-powertrain model for a tolerance, the check of D q0 against the direct solve,
//! and optionally the engine-order responses of both models.

use std::path::PathBuf;

use serde::Serialize;

use crate::analysis::coupling;
use crate::analysis::coupling_bands::{self, BandStatistics, Measures};
use crate::assembly::{DOF_NAMES, DOF_SI_UNITS};

use super::ReportError;
use super::coupling_engine::{self, EngineInputs, EngineReport};
use super::coupling_files;
use super::frf::{self, GridRequest, SettingsReport};
use super::loaded::Loaded;
use super::ordered::OrderedMap;
use super::table::Table;

/// A coupling study as asked for (`rollaxis coupling`'s flags).
#[derive(Debug, Clone)]
pub struct CouplingRequest {
    /// The per-frequency CSV.
    pub out: Option<PathBuf>,
    /// The plot (PNG).
    pub plot: Option<PathBuf>,
    /// Largest relative error of the grounded-powertrain model in its domain of validity.
    pub tolerance: f64,
    pub grid: GridRequest,
    pub engine: EngineInputs,
}

/// The `coupling --json` contract. Per-frequency arrays hold `null` where D is undefined.
#[derive(Debug, Serialize)]
pub struct CouplingReport {
    pub design: String,
    pub origin: String,
    pub settings: SettingsReport,
    pub tolerance: f64,
    /// The largest ‖D q0 − q‖/‖q‖ over the grid, q from the direct 12×12 solve.
    pub max_relative_error_vs_direct: Option<f64>,
    /// The domain of validity: maximal runs of grid points with grounded_model_error ≤ tolerance.
    pub valid_bands_hz: Vec<[f64; 2]>,
    pub frequency_hz: Vec<f64>,
    /// ‖q_e − q0_e‖/‖q_e‖: the relative error of the grounded powertrain model.
    pub grounded_model_error: Vec<Option<f64>>,
    /// ‖D_ee − I‖ (spectral norm).
    pub d_ee_deviation: Vec<Option<f64>>,
    /// ‖D_ec‖.
    pub d_ec_norm: Vec<Option<f64>>,
    /// ‖D_ce‖.
    pub d_ce_norm: Vec<Option<f64>>,
    /// ‖D q0 − q‖/‖q‖ per frequency.
    pub relative_error_vs_direct: Vec<Option<f64>>,
    pub powertrain_response: ResponseReport,
    /// The rows of the table: the largest value of each measure per frequency band.
    pub bands: Vec<BandStatistics>,
    pub engine: Option<EngineReport>,
    /// Files written, in the order CSV, plot.
    pub written: Vec<PathBuf>,
}

/// |q_e| of the coupled model and |q0_e| of the grounded one per DOF (Γ_TRA), keyed by the DOF
/// and its unit: `eps_x_m` … `theta_z_rad`.
#[derive(Debug, Serialize)]
pub struct ResponseReport {
    pub coupled: OrderedMap<Vec<Option<f64>>>,
    pub grounded: OrderedMap<Vec<Option<f64>>>,
}

pub fn run(loaded: &Loaded, args: &CouplingRequest) -> Result<CouplingReport, ReportError> {
    let settings = args.grid.settings()?;
    frf::check_paths(args.out.as_deref(), args.plot.as_deref())?;
    frf::check_zero_hz(loaded, &settings)?;
    let engine_request = args.engine.request(settings.torque_n_m)?;

    let spectrum = coupling::coupling_spectrum(&loaded.assembled, &settings);
    let valid = coupling::domain_of_validity(&spectrum, args.tolerance);
    let measures = Measures::of_spectrum(&spectrum);
    let engine = engine_request
        .map(|request| coupling_engine::report(loaded, &request, args.tolerance))
        .transpose()?;

    let column = |get: fn(&Measures) -> Option<f64>| measures.iter().map(get).collect::<Vec<_>>();
    let response = |get: fn(&Measures) -> Option<[f64; 6]>| {
        OrderedMap(
            DOF_NAMES
                .iter()
                .zip(DOF_SI_UNITS)
                .enumerate()
                .map(|(j, (name, unit))| {
                    let values = measures.iter().map(|m| get(m).map(|q| q[j])).collect();
                    (format!("{name}_{unit}"), values)
                })
                .collect(),
        )
    };
    let mut report = CouplingReport {
        design: loaded.design.name.clone(),
        origin: loaded.origin.clone(),
        settings: frf::settings_report(&settings),
        tolerance: args.tolerance,
        max_relative_error_vs_direct: Some(spectrum.max_relative_error_vs_direct())
            .filter(|x| x.is_finite()),
        bands: coupling_bands::band_statistics(&spectrum.frequency_hz, &measures, &valid),
        valid_bands_hz: valid.iter().map(|b| [b.f_low_hz, b.f_high_hz]).collect(),
        frequency_hz: spectrum.frequency_hz.clone(),
        grounded_model_error: column(|m| m.grounded_model_error),
        d_ee_deviation: column(|m| m.d_ee_deviation),
        d_ec_norm: column(|m| m.d_ec_norm),
        d_ce_norm: column(|m| m.d_ce_norm),
        relative_error_vs_direct: column(|m| m.relative_error_vs_direct),
        powertrain_response: ResponseReport {
            coupled: response(|m| m.coupled),
            grounded: response(|m| m.grounded),
        },
        engine,
        written: Vec::new(),
    };
    report.written = coupling_files::write(
        &coupling_files::Study {
            design: &report.design,
            torque_n_m: settings.torque_n_m,
            tolerance: args.tolerance,
            frequency_hz: &spectrum.frequency_hz,
            valid: &valid,
            measures: &measures,
        },
        args.out.as_deref(),
        args.plot.as_deref(),
    )?;
    Ok(report)
}

fn sci(x: Option<f64>) -> String {
    x.map_or_else(|| "–".to_string(), |v| format!("{v:.2e}"))
}

pub fn render(r: &CouplingReport) -> String {
    let s = &r.settings;
    let mut out = format!(
        "Powertrain–frame coupling (Courteille Eq. 17, q = D q0) of {}: {} N·m about x', \
         {}–{} Hz, {} points\n",
        r.design, s.torque_n_m, s.f_start_hz, s.f_end_hz, s.points
    );
    let step_hz = (s.f_end_hz - s.f_start_hz) / (s.points.max(2) - 1) as f64;
    let hz = |f: f64, resolution_hz: f64| {
        let digits = (-resolution_hz.log10()).ceil().clamp(0.0, 9.0) as usize;
        format!("{f:.digits$}")
    };
    let mut t = Table::new([
        "band [Hz]",
        "‖q_e−q0_e‖/‖q_e‖",
        "‖D_ee−I‖",
        "‖D_ec‖",
        "‖D_ce‖",
        "within tolerance",
    ]);
    for b in &r.bands {
        t.row([
            format!(
                "{}–{}",
                hz(b.f_low_hz, step_hz.min(1.0)),
                hz(b.f_high_hz, step_hz.min(1.0))
            ),
            sci(b.max_grounded_model_error),
            sci(b.max_d_ee_deviation),
            sci(b.max_d_ec_norm),
            sci(b.max_d_ce_norm),
            format!("{}/{}", b.valid_points, b.points),
        ]);
    }
    out.push_str("Largest value per band (q_e coupled, q0_e grounded powertrain):\n");
    out.push_str(&t.to_string());
    let bands: Vec<String> = r
        .valid_bands_hz
        .iter()
        .map(|[lo, hi]| format!("{}–{} Hz", hz(*lo, step_hz), hz(*hi, step_hz)))
        .collect();
    out.push_str(&format!(
        "Grounded-powertrain model within {} of the coupled one: {}\n",
        r.tolerance,
        if bands.is_empty() {
            "nowhere on the grid".to_string()
        } else {
            bands.join(", ")
        }
    ));
    out.push_str(&format!(
        "Largest relative difference between D q0 and the direct solve: {}\n",
        sci(r.max_relative_error_vs_direct)
    ));
    if let Some(engine) = &r.engine {
        out.push('\n');
        out.push_str(&coupling_engine::render(engine));
    }
    for path in &r.written {
        out.push_str(&format!("wrote {}\n", path.display()));
    }
    out
}
