//! `rollaxis frf`: the displacement spectrum of the powertrain (q_g1 in Γ_TRA) under a harmonic
//! torque about the driveline, as a table of peaks, a CSV file and the six-panel plot of Fig. 4,
//! optionally overlaying further designs.

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::analysis::frf::{self, DOF_NAMES, FrfSettings, Spectrum};
use crate::analysis::zero_hz;
use crate::design_file::plausible::short;
use crate::output::atomic::{self, Staged};
use crate::output::{frf_csv, frf_plot};

use super::error::ReportError;
use super::loaded::Loaded;
use super::ordered::OrderedMap;
use super::table::{Table, fixed, short_dof};

/// The excitation and the frequency grid as asked for (`--f-min-hz`, `--f-max-hz`, `--points`,
/// `--torque-n-m`), before they are checked against each other.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridRequest {
    pub f_min_hz: f64,
    pub f_max_hz: f64,
    pub points: usize,
    pub torque_n_m: f64,
}

impl GridRequest {
    /// The grid from `f_min_hz` to `f_max_hz` (both included), refused when it is empty.
    pub fn settings(&self) -> Result<FrfSettings, ReportError> {
        if self.f_max_hz <= self.f_min_hz {
            return Err(ReportError::Flag {
                flag: "--f-max-hz",
                reason: format!(
                    "must be above --f-min-hz ({} Hz), got {} Hz",
                    short(self.f_min_hz),
                    short(self.f_max_hz)
                ),
            });
        }
        Ok(FrfSettings {
            torque_n_m: self.torque_n_m,
            f_start_hz: self.f_min_hz,
            f_end_hz: self.f_max_hz,
            points: self.points,
        })
    }
}

/// A grid from 0 Hz on a design with rigid-body modes (`analysis::zero_hz`), refused as
/// `--f-min-hz`.
pub fn check_zero_hz(loaded: &Loaded, settings: &FrfSettings) -> Result<(), ReportError> {
    zero_hz::check_grid(&loaded.assembled, settings).map_err(|e| ReportError::Flag {
        flag: "--f-min-hz",
        reason: format!("{}: {e}", loaded.origin),
    })
}

/// One design's response, checked to hold no NaN.
pub struct DesignSpectrum {
    pub name: String,
    pub origin: String,
    pub spectrum: Spectrum,
    /// |q_g1| in dB re 1 mm / 1 deg; −∞ only for an exactly vanishing component.
    pub magnitude_db: Vec<[f64; 6]>,
}

/// The direct complex solve of Eq. (15) at every frequency (exact also with structural damping).
pub fn compute(loaded: &Loaded, settings: &FrfSettings) -> Result<DesignSpectrum, ReportError> {
    check_zero_hz(loaded, settings)?;
    let spectrum = frf::direct(&loaded.assembled, settings);
    let magnitude_db = spectrum.magnitude_db();
    let not_finite = |quantity: String| ReportError::NotFinite {
        origin: loaded.origin.clone(),
        quantity,
    };
    for (i, (q, db)) in spectrum.q_g1.iter().zip(&magnitude_db).enumerate() {
        let f = spectrum.frequency_hz[i];
        if q.iter().any(|z| !(z.re.is_finite() && z.im.is_finite()))
            || db.iter().any(|v| v.is_nan() || *v == f64::INFINITY)
        {
            return Err(not_finite(format!("the response at {f} Hz")));
        }
    }
    Ok(DesignSpectrum {
        name: loaded.design.name.clone(),
        origin: loaded.origin.clone(),
        spectrum,
        magnitude_db,
    })
}

#[derive(Debug, Serialize)]
pub struct FrfReport {
    pub settings: SettingsReport,
    pub designs: Vec<DesignPeaks>,
    /// Files written, in the order CSV, plot.
    pub written: Vec<PathBuf>,
}

#[derive(Debug, Serialize)]
pub struct SettingsReport {
    pub torque_n_m: f64,
    pub f_start_hz: f64,
    pub f_end_hz: f64,
    pub points: usize,
}

#[derive(Debug, Serialize)]
pub struct DesignPeaks {
    pub name: String,
    pub origin: String,
    /// The largest magnitude of each component of q_g1 and where it occurs.
    pub peaks: OrderedMap<Peak>,
}

#[derive(Debug, Clone, Copy, Serialize)]
pub struct Peak {
    pub frequency_hz: f64,
    /// dB re 1 mm for ε, dB re 1 deg for θ.
    pub magnitude_db: f64,
}

pub fn peaks(s: &DesignSpectrum) -> DesignPeaks {
    let peaks = DOF_NAMES
        .iter()
        .enumerate()
        .map(|(dof, name)| {
            let (i, db) = frf::peak(&s.magnitude_db, dof).unwrap_or((0, f64::NEG_INFINITY));
            let frequency_hz = s.spectrum.frequency_hz.get(i).copied().unwrap_or(0.0);
            (
                name.to_string(),
                Peak {
                    frequency_hz,
                    magnitude_db: db,
                },
            )
        })
        .collect();
    DesignPeaks {
        name: s.name.clone(),
        origin: s.origin.clone(),
        peaks: OrderedMap(peaks),
    }
}

pub fn settings_report(s: &FrfSettings) -> SettingsReport {
    SettingsReport {
        torque_n_m: s.torque_n_m,
        f_start_hz: s.f_start_hz,
        f_end_hz: s.f_end_hz,
        points: s.points,
    }
}

/// Refuses output paths that cannot work before anything is computed or written.
pub fn check_paths(csv: Option<&Path>, plot: Option<&Path>) -> Result<(), ReportError> {
    if let Some(p) = plot {
        let png = p.extension().is_some_and(|e| e.eq_ignore_ascii_case("png"));
        if !png {
            return Err(ReportError::Flag {
                flag: "--plot",
                reason: format!("{}: the plot is written as PNG; name it *.png", p.display()),
            });
        }
    }
    if let (Some(c), Some(p)) = (csv, plot)
        && c == p
    {
        return Err(ReportError::Flag {
            flag: "--plot",
            reason: format!("{} is also the --out file", p.display()),
        });
    }
    Ok(())
}

/// Writes the CSV of the first design and the plot of all of them; both files appear together
/// or not at all.
pub fn write_outputs(
    spectra: &[DesignSpectrum],
    settings: &FrfSettings,
    csv: Option<&Path>,
    plot: Option<&Path>,
) -> Result<Vec<PathBuf>, ReportError> {
    let all: Vec<&DesignSpectrum> = spectra.iter().collect();
    let csvs: Vec<(&DesignSpectrum, &Path)> = csv
        .into_iter()
        .zip(spectra.first())
        .map(|(p, s)| (s, p))
        .collect();
    let plots: Vec<Plot<'_>> = plot
        .into_iter()
        .map(|path| Plot {
            spectra: &all,
            path,
            caption: None,
        })
        .collect();
    write_files(&csvs, &plots, settings)
}

/// One plot: the designs it overlays, where it goes, and what it shows (e.g. the paper's figure).
pub struct Plot<'a> {
    pub spectra: &'a [&'a DesignSpectrum],
    pub path: &'a Path,
    pub caption: Option<&'a str>,
}

/// Writes every CSV (one design each) and every plot (overlaying its designs); all the files
/// appear together or none of them does.
pub fn write_files(
    csvs: &[(&DesignSpectrum, &Path)],
    plots: &[Plot<'_>],
    settings: &FrfSettings,
) -> Result<Vec<PathBuf>, ReportError> {
    let mut staged = Vec::new();
    for (spectrum, path) in csvs {
        let mut file = Staged::new(path)?;
        let mut writer = std::io::BufWriter::new(file.file());
        let written = frf_csv::write(
            &mut writer,
            &spectrum.spectrum.frequency_hz,
            &spectrum.spectrum.q_g1,
            &spectrum.magnitude_db,
        );
        drop(writer);
        written.map_err(|e| file.error(e))?;
        staged.push(file);
    }
    for plot in plots {
        let file = Staged::new(plot.path)?;
        let curves: Vec<frf_plot::Curve<'_>> = plot
            .spectra
            .iter()
            .map(|s| frf_plot::Curve {
                label: &s.name,
                frequency_hz: &s.spectrum.frequency_hz,
                magnitude_db: &s.magnitude_db,
            })
            .collect();
        let title = format!(
            "{}Powertrain displacement q_g1 in Γ_TRA, {} N·m torque about the driveline x′",
            plot.caption.map(|c| format!("{c}: ")).unwrap_or_default(),
            settings.torque_n_m
        );
        frf_plot::render_png(file.temp_path(), &title, &curves).map_err(|e| file.error(e))?;
        staged.push(file);
    }
    Ok(atomic::commit_all(staged)?)
}

pub fn render(report: &FrfReport) -> String {
    let s = &report.settings;
    let mut out = format!(
        "Peaks of the powertrain response q_g1 (Γ_TRA) to {} N·m about x', {}–{} Hz, {} points\n",
        s.torque_n_m, s.f_start_hz, s.f_end_hz, s.points
    );
    let mut t = Table::new(
        ["component".to_string()]
            .into_iter()
            .chain(report.designs.iter().map(|d| d.name.clone())),
    );
    for (dof, name) in DOF_NAMES.iter().enumerate() {
        let unit = if dof < 3 { "dB re 1 mm" } else { "dB re 1 deg" };
        t.row(
            [format!("|{}| [{unit}] @ [Hz]", short_dof(name))]
                .into_iter()
                .chain(report.designs.iter().map(|d| {
                    let p = d.peaks.0[dof].1;
                    format!(
                        "{} @ {}",
                        fixed(p.magnitude_db, 1),
                        fixed(p.frequency_hz, 2)
                    )
                })),
        );
    }
    out.push_str(&t.to_string());
    for path in &report.written {
        out.push_str(&format!("wrote {}\n", path.display()));
    }
    out
}
