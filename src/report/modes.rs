//! `rollaxis modes`: natural frequencies and the kinetic energy distribution of every mode, for
//! the coupled system and for its two decoupled sub-systems (Section 3, item 4 of the model).

use serde::Serialize;

use crate::analysis::modal::{self, ModalAnalysis};

use super::error::ReportError;
use super::finite;
use super::loaded::Loaded;
use super::ordered::OrderedMap;
use super::table::{Table, fixed, short_dof};

/// The `modes --json` contract: `frequencies_hz` (ascending), `modes`, `tra_roll_mode` (0-based
/// index into `modes`) for the coupled 12-DOF system, plus the decoupled sub-systems.
#[derive(Debug, Serialize)]
pub struct ModesReport {
    pub design: String,
    #[serde(flatten)]
    pub coupled: ModalReport,
    pub subsystems: Subsystems,
}

#[derive(Debug, Serialize)]
pub struct Subsystems {
    /// The powertrain on its mounts with the frame held fixed (the rigid-foundation view of
    /// condition (i), Eq. 16a).
    pub powertrain_on_rigid_frame: ModalReport,
    /// The frame on its mounts and the powertrain mounts, with the powertrain held fixed.
    pub frame_with_powertrain_blocked: ModalReport,
}

#[derive(Debug, Serialize)]
pub struct ModalReport {
    pub frequencies_hz: Vec<f64>,
    pub modes: Vec<ModeReport>,
    pub tra_roll_mode: Option<usize>,
}

#[derive(Debug, Serialize)]
pub struct ModeReport {
    pub index: usize,
    pub frequency_hz: f64,
    pub eigenvalue_rad2_per_s2: f64,
    /// The DOF holding the largest share of the mode's kinetic energy.
    pub dominant_dof: String,
    /// Kinetic energy per DOF in percent of the mode's total, keyed by DOF label (`g1.eps_x`, ...).
    pub energy_distribution_percent: OrderedMap<f64>,
    /// Mass-normalised mode shape in Γ_TRA, in the order of the DOF labels (m and rad).
    pub shape: Vec<f64>,
}

pub fn report(loaded: &Loaded) -> Result<ModesReport, ReportError> {
    let a = &loaded.assembled;
    let origin = &loaded.origin;
    Ok(ModesReport {
        design: loaded.design.name.clone(),
        coupled: modal_report(origin, "coupled system", &modal::coupled(a))?,
        subsystems: Subsystems {
            powertrain_on_rigid_frame: modal_report(
                origin,
                "powertrain on a rigid frame",
                &modal::powertrain_on_rigid_frame(a),
            )?,
            frame_with_powertrain_blocked: modal_report(
                origin,
                "frame with the powertrain blocked",
                &modal::frame_with_powertrain_blocked(a),
            )?,
        },
    })
}

fn modal_report(
    origin: &str,
    system: &str,
    analysis: &ModalAnalysis,
) -> Result<ModalReport, ReportError> {
    let mut modes = Vec::with_capacity(analysis.modes.len());
    for (index, mode) in analysis.modes.iter().enumerate() {
        let what = |q: &str| format!("{system}, mode {}: {q}", index + 1);
        let frequency_hz = finite::check(origin, || what("frequency"), mode.frequency_hz)?;
        let eigenvalue = finite::check(origin, || what("eigenvalue"), mode.eigenvalue_rad2_per_s2)?;
        finite::check_all(origin, |_| what("energy"), &mode.energy_percent)?;
        finite::check_all(origin, |_| what("shape"), mode.shape.iter())?;
        let energy: Vec<(String, f64)> = analysis
            .dof_labels
            .iter()
            .map(|l| l.to_string())
            .zip(mode.energy_percent.iter().copied())
            .collect();
        let dominant_dof = energy
            .iter()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(label, _)| label.clone())
            .unwrap_or_default();
        modes.push(ModeReport {
            index,
            frequency_hz,
            eigenvalue_rad2_per_s2: eigenvalue,
            dominant_dof,
            energy_distribution_percent: OrderedMap(energy),
            shape: mode.shape.iter().copied().collect(),
        });
    }
    Ok(ModalReport {
        frequencies_hz: modes.iter().map(|m| m.frequency_hz).collect(),
        modes,
        tra_roll_mode: analysis.tra_roll_mode,
    })
}

/// The human form: one table per system, energy shares in percent per DOF.
pub fn render(report: &ModesReport) -> String {
    let mut out = format!("Design: {}\n\n", report.design);
    let sections = [
        ("Coupled powertrain–frame system", &report.coupled),
        (
            "Powertrain on a rigid frame",
            &report.subsystems.powertrain_on_rigid_frame,
        ),
        (
            "Frame with the powertrain blocked",
            &report.subsystems.frame_with_powertrain_blocked,
        ),
    ];
    for (title, modal) in sections {
        out.push_str(&format!(
            "{title}: natural frequencies and kinetic energy per DOF [%] (Γ_TRA)\n"
        ));
        out.push_str(&render_modal(modal));
        out.push('\n');
    }
    out
}

fn render_modal(modal: &ModalReport) -> String {
    let labels: Vec<String> = modal
        .modes
        .first()
        .map(|m| {
            m.energy_distribution_percent
                .0
                .iter()
                .map(|(k, _)| k.clone())
                .collect()
        })
        .unwrap_or_default();
    let mut table = Table::new(
        ["mode".to_string(), "f [Hz]".to_string()]
            .into_iter()
            .chain(labels.iter().map(|l| short_dof(l))),
    );
    for m in &modal.modes {
        let marker = if modal.tra_roll_mode == Some(m.index) {
            "*"
        } else {
            ""
        };
        table.row(
            [
                format!("{}{marker}", m.index + 1),
                format!("{:.3}", m.frequency_hz),
            ]
            .into_iter()
            .chain(
                m.energy_distribution_percent
                    .0
                    .iter()
                    .map(|(_, e)| fixed(*e, 1)),
            ),
        );
    }
    let mut out = table.to_string();
    if let Some(i) = modal.tra_roll_mode {
        out.push_str(&format!(
            "* mode {}: the roll mode about the TRA (x of Γ_TRA)\n",
            i + 1
        ));
    }
    out
}
