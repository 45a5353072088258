//! The files of `rollaxis coupling`: the per-frequency CSV and the plot, written atomically.

use std::path::{Path, PathBuf};

use crate::output::atomic::{self, Staged};
use crate::output::coupling_csv::{self, CsvRow};
use crate::output::coupling_plot::{self, CouplingPlot, ResponsePanel, Series};

use crate::analysis::coupling::FrequencyBand;
use crate::analysis::coupling_bands::{Measures, inside};
use crate::analysis::frf::{self, DOF_NAMES};

use super::ReportError;
use super::table::short_dof;

/// What the files show: a coupling study of one design on its grid.
pub struct Study<'a> {
    pub design: &'a str,
    pub torque_n_m: f64,
    pub tolerance: f64,
    pub frequency_hz: &'a [f64],
    /// The domain of validity of the grounded-powertrain model.
    pub valid: &'a [FrequencyBand],
    /// One per frequency.
    pub measures: &'a [Measures],
}

/// The translation (ε_x, ε_y or ε_z) with the largest coupled peak: the one the plot shows.
fn largest_translation(measures: &[Measures]) -> usize {
    (0..3)
        .max_by(|&a, &b| {
            let peak = |j: usize| {
                measures
                    .iter()
                    .filter_map(|m| m.coupled.map(|q| q[j]))
                    .fold(0.0, f64::max)
            };
            peak(a).total_cmp(&peak(b))
        })
        .unwrap_or(0)
}

/// Writes the CSV and the plot; both appear together or not at all.
pub fn write(
    study: &Study<'_>,
    csv: Option<&Path>,
    plot: Option<&Path>,
) -> Result<Vec<PathBuf>, ReportError> {
    let mut staged = Vec::new();
    if let Some(path) = csv {
        let mut file = Staged::new(path)?;
        let rows = study
            .frequency_hz
            .iter()
            .zip(study.measures)
            .map(|(&frequency_hz, m)| CsvRow {
                frequency_hz,
                measures: [
                    m.grounded_model_error,
                    m.d_ee_deviation,
                    m.d_ec_norm,
                    m.d_ce_norm,
                    m.relative_error_vs_direct,
                ],
                valid: inside(study.valid, frequency_hz),
                coupled: m.coupled,
                grounded: m.grounded,
            });
        let mut writer = std::io::BufWriter::new(file.file());
        let written = coupling_csv::write(&mut writer, rows);
        drop(writer);
        written.map_err(|e| file.error(e))?;
        staged.push(file);
    }
    if let Some(path) = plot {
        let file = Staged::new(path)?;
        draw(study, file.temp_path()).map_err(|e| file.error(e))?;
        staged.push(file);
    }
    Ok(atomic::commit_all(staged)?)
}

fn draw(study: &Study<'_>, path: &Path) -> Result<(), String> {
    let measures = study.measures;
    let db = |get: fn(&Measures) -> Option<[f64; 6]>, j: usize| -> Vec<Option<f64>> {
        measures
            .iter()
            .map(|m| get(m).map(|q| frf::magnitude_db(j, q[j])))
            .collect()
    };
    let column = |get: fn(&Measures) -> Option<f64>| measures.iter().map(get).collect::<Vec<_>>();
    let valid_bands_hz: Vec<[f64; 2]> = study
        .valid
        .iter()
        .map(|b| [b.f_low_hz, b.f_high_hz])
        .collect();
    let t = largest_translation(measures);
    let (theta_x, translation) = (3, t);
    let panel = |j: usize, unit: &'static str| ResponsePanel {
        title: format!(
            "Powertrain |{}|: grounded vs coupled",
            short_dof(DOF_NAMES[j])
        ),
        unit,
        coupled_db: db(|m| m.coupled, j),
        grounded_db: db(|m| m.grounded, j),
    };
    let title = format!(
        "Powertrain–frame coupling of {}, {} N·m about x′ (valid band: error ≤ {})",
        study.design, study.torque_n_m, study.tolerance
    );
    coupling_plot::render_png(
        path,
        &CouplingPlot {
            title: &title,
            frequency_hz: study.frequency_hz,
            measures: &[
                Series {
                    label: "‖q_e − q0_e‖/‖q_e‖",
                    values: &column(|m| m.grounded_model_error),
                },
                Series {
                    label: "‖D_ee − I‖",
                    values: &column(|m| m.d_ee_deviation),
                },
                Series {
                    label: "‖D_ec‖",
                    values: &column(|m| m.d_ec_norm),
                },
                Series {
                    label: "‖D_ce‖",
                    values: &column(|m| m.d_ce_norm),
                },
            ],
            tolerance: study.tolerance,
            valid_bands_hz: &valid_bands_hz,
            responses: [
                panel(theta_x, "dB re 1 deg"),
                panel(translation, "dB re 1 mm"),
            ],
        },
    )
}
