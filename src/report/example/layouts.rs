//! Example IV's side-by-side table: every layout of the frame conditions against Example II, with
//! both readings' residuals of (31a–e) and the coupled 12-DOF response each layout gives.

use serde::Serialize;

use crate::analysis::{frame_condition, modal};
use crate::design::numeric::FrameCondition;
use crate::design::parameters::{GammaDesign, MountSet};

use crate::report::ReportError;
use crate::report::finite;
use crate::report::frf::{self, DesignSpectrum};
use crate::report::loaded::Loaded;
use crate::report::solution::PerAxis;
use crate::report::table::Table;

/// A frame-mount layout of Example IV: which reading solved it, and its lowest root.
pub(super) struct Layout {
    /// Index into `Worked::designs`.
    pub(super) design: usize,
    pub(super) reading: Reading,
    pub(super) aligned: bool,
    /// λ of the condition solved: λ_TRA of the blocked frame, or the coupled roll mode's.
    pub(super) lambda: f64,
    pub(super) design_gamma: GammaDesign,
}

/// Which condition put a layout's frame mounts where they are.
#[derive(Clone, Copy)]
pub(super) enum Reading {
    Frame(FrameCondition),
    /// `design::coupled_roll`: the pure roll of the coupled system.
    CoupledRoll,
}

impl Reading {
    pub(super) fn name(self) -> &'static str {
        match self {
            Reading::Frame(f) => f.name(),
            Reading::CoupledRoll => "coupled-roll",
        }
    }
}

/// One row of Example IV's side-by-side table: a layout (or Example II, the reference), the
/// residuals of both readings' equations at its λ_TRA, and what the coupled 12-DOF system does
/// with it.
#[derive(Debug, Serialize)]
pub struct LayoutReport {
    pub design: String,
    /// `derived`, `printed`, `coupled-roll`, or null for Example II.
    pub frame_condition: Option<&'static str>,
    pub aligned: bool,
    /// √λ / 2π of the condition solved: Ω_TRA of the blocked frame, or for `coupled-roll` the
    /// coupled roll mode's frequency (null for Example II).
    pub omega_hz: Option<f64>,
    /// γ' of the frame mounts (null for Example II).
    pub gamma_inertial: Option<PerAxis<Option<f64>>>,
    /// Largest residual of each reading's (31a–e) relative to its terms: at this layout's λ_TRA,
    /// or for `coupled-roll` at each reading's own best λ.
    pub residual_derived: Option<f64>,
    pub residual_printed: Option<f64>,
    /// Peak of the powertrain's |ε_x|, |ε_y|, |ε_z| in the coupled response (dB re 1 mm) and
    /// where it lies (Hz).
    pub peak_translation_db: [f64; 3],
    pub peak_translation_hz: [f64; 3],
    /// θx share of the powertrain (g1.theta_x) of the coupled TRA roll mode's kinetic energy, %;
    /// null when no coupled mode is dominated by the roll.
    pub coupled_roll_theta_x_percent: Option<f64>,
}

/// The row of design `d` with spectrum `spectrum`: a layout, or (`None`) the reference.
pub(super) fn report(
    d: &Loaded,
    spectrum: &DesignSpectrum,
    layout: Option<&Layout>,
) -> Result<LayoutReport, ReportError> {
    // A blocked-frame layout is judged at its own λ_TRA; a coupled-roll one, which has none, at
    // each reading's own best λ.
    let relative = |frame: FrameCondition, l: &Layout| {
        match l.reading {
            Reading::Frame(_) => frame_condition::residuals_at(&d.assembled, frame, l.lambda),
            Reading::CoupledRoll => frame_condition::residuals(&d.assembled, frame),
        }
        .ok()
        .map(|r| r.relative)
    };
    let peaks = frf::peaks(spectrum).peaks.0;
    let mut peak_translation_db = [0.0; 3];
    let mut peak_translation_hz = [0.0; 3];
    for (j, (_, peak)) in peaks.iter().take(3).enumerate() {
        peak_translation_db[j] = finite::check(
            &d.origin,
            || format!("peak of translation {j}"),
            peak.magnitude_db,
        )?;
        peak_translation_hz[j] = peak.frequency_hz;
    }
    let coupled = modal::coupled(&d.assembled);
    Ok(LayoutReport {
        design: d.design.name.clone(),
        frame_condition: layout.map(|l| l.reading.name()),
        aligned: layout.is_some_and(|l| l.aligned),
        omega_hz: layout.map(|l| l.lambda.sqrt() / std::f64::consts::TAU),
        gamma_inertial: layout
            .map(|l| PerAxis::from_mounts(&l.design_gamma.gamma_inertial(MountSet::Frame))),
        residual_derived: layout.and_then(|l| relative(FrameCondition::Derived, l)),
        residual_printed: layout.and_then(|l| relative(FrameCondition::Printed, l)),
        peak_translation_db,
        peak_translation_hz,
        coupled_roll_theta_x_percent: coupled
            .tra_roll_mode
            .map(|i| coupled.modes[i].energy_percent[ROLL_DOF]),
    })
}

/// θx of the powertrain among the twelve coupled DOF.
const ROLL_DOF: usize = 3;

/// Example IV's side-by-side table: each layout's Ω_TRA, frame γ', both readings' residuals and
/// the coupled response it gives, against Example II.
pub(super) fn render(layouts: &[LayoutReport]) -> String {
    let mut t = Table::new([
        "layout",
        "Ω [Hz]",
        "γ'y_b (1–4)",
        "γ'z_b (1–4)",
        "derived (31) resid.",
        "printed (31) resid.",
        "|ε_x| peak [dB]",
        "|ε_y| peak [dB] @ Hz",
        "|ε_z| peak [dB]",
        "coupled roll θx [%]",
    ]);
    let gammas = |v: &[Option<f64>]| {
        v.iter()
            .map(|g| g.map_or("—".to_string(), |g| format!("{g:.3}")))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let or_dash = |v: Option<f64>, f: &dyn Fn(f64) -> String| v.map_or("—".to_string(), f);
    for l in layouts {
        t.row([
            l.design.clone(),
            or_dash(l.omega_hz, &|v| format!("{v:.2}")),
            l.gamma_inertial
                .as_ref()
                .map_or("—".to_string(), |g| gammas(&g.y)),
            l.gamma_inertial
                .as_ref()
                .map_or("—".to_string(), |g| gammas(&g.z)),
            or_dash(l.residual_derived, &|v| format!("{v:.1e}")),
            or_dash(l.residual_printed, &|v| format!("{v:.1e}")),
            format!("{:.1}", l.peak_translation_db[0]),
            format!(
                "{:.1} @ {:.1}",
                l.peak_translation_db[1], l.peak_translation_hz[1]
            ),
            format!("{:.1}", l.peak_translation_db[2]),
            or_dash(l.coupled_roll_theta_x_percent, &|v| format!("{v:.2}")),
        ]);
    }
    format!(
        "\nExample IV layouts of each frame condition against Example II (lowest roots; Ω: \
         Ω_TRA of the blocked frame, for coupled-roll the coupled roll mode; residuals relative to \
         the terms, at the layout's λ_TRA, for coupled-roll at each reading's best λ; peaks and \
         roll share of the coupled 12-DOF response)\n{t}"
    )
}
