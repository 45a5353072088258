//! `rollaxis check`: how far a design is from decoupling the TRA roll mode — the residuals of
//! conditions (16a) and (16b) on the assembled matrices, the Rayleigh estimate of λ_TRA, P1–P3
//! and det P of Eq. (23), and the compatibility of mounts located from both bodies (Eq. 20).

use serde::Serialize;

use crate::analysis::diagnostics::diagnose;
use crate::analysis::frame_condition::{self, FrameResiduals};
use crate::design::numeric::FrameCondition;

use super::ReportError;
use super::finite;
use super::loaded::Loaded;
use super::table::Table;

#[derive(Debug, Serialize)]
pub struct CheckReport {
    pub design: String,
    /// K_g1 q − λ M_g1 q for the pure TRA roll q (Eq. 16a), six components in Γ_TRA.
    pub residual_16a: [f64; 6],
    pub residual_16a_norm: f64,
    /// K_g2,g1 q (Eq. 16b): the forces the roll puts on the frame.
    pub residual_16b: [f64; 6],
    pub residual_16b_norm: f64,
    /// Rayleigh quotient of the TRA roll, λ_TRA.
    pub lambda_rayleigh_rad2_per_s2: f64,
    /// √λ / 2π; absent when λ ≤ 0.
    pub tra_frequency_hz: Option<f64>,
    /// P1, P2, P3 of Eq. (22a–c).
    pub p: [f64; 3],
    /// det P of Eq. (23a): zero for any P (a 3×3 skew-symmetric matrix), so only round-off shows.
    pub det_p: f64,
    pub compatibility: Option<CompatibilityReport>,
    /// The frame condition (31a–e) of Section 6.2 in both readings.
    pub frame_condition: FrameConditionReport,
}

/// (31a–e) of the design's frame mounts, each reading at its own best λ.
#[derive(Debug, Serialize)]
pub struct FrameConditionReport {
    pub derived: FrameResidualsReport,
    /// Null when the print's assumptions do not hold (`printed_not_applicable` says why).
    pub printed: Option<FrameResidualsReport>,
    pub printed_not_applicable: Option<String>,
}

#[derive(Debug, Serialize)]
pub struct FrameResidualsReport {
    pub lambda_rad2_per_s2: f64,
    /// (31a–e), left side minus right side: N/rad for (31a, b), N·m/rad for (31c–e).
    pub residual_31: [f64; 5],
    /// The x row the print omits (zero in the mounting plane), N/rad.
    pub residual_x_row: f64,
    /// Largest residual relative to the terms of the condition.
    pub max_relative: f64,
}

fn frame_residuals_report(
    origin: &str,
    name: &str,
    r: &FrameResiduals,
) -> Result<FrameResidualsReport, ReportError> {
    finite::check_all(
        origin,
        |i| {
            format!(
                "{name} frame condition residual ({})",
                ["31a", "31b", "31c", "31d", "31e"][i]
            )
        },
        r.residual_31.iter(),
    )?;
    Ok(FrameResidualsReport {
        lambda_rad2_per_s2: finite::check(
            origin,
            || format!("{name} frame λ"),
            r.lambda_rad2_per_s2,
        )?,
        residual_31: r.residual_31,
        residual_x_row: finite::check(origin, || format!("{name} frame x row"), r.x_row)?,
        max_relative: finite::check(
            origin,
            || format!("{name} frame relative residual"),
            r.relative,
        )?,
    })
}

fn frame_condition_report(loaded: &Loaded) -> Result<FrameConditionReport, ReportError> {
    let a = &loaded.assembled;
    let origin = &loaded.origin;
    let derived = match frame_condition::residuals(a, FrameCondition::Derived) {
        Ok(r) => frame_residuals_report(origin, "derived", &r)?,
        Err(e) => unreachable!("the derived frame condition applies to every design: {e}"),
    };
    let (printed, printed_not_applicable) =
        match frame_condition::residuals(a, FrameCondition::Printed) {
            Ok(r) => (Some(frame_residuals_report(origin, "printed", &r)?), None),
            Err(e) => (None, Some(e.to_string())),
        };
    Ok(FrameConditionReport {
        derived,
        printed,
        printed_not_applicable,
    })
}

#[derive(Debug, Serialize)]
pub struct CompatibilityReport {
    /// Indices (0-based, file order) of the powertrain mounts located from both bodies.
    pub mount_index: Vec<usize>,
    /// r_g1,g2 = r_g1,mi − r_g2,mi implied by every mount located from both bodies (Eq. 20), Γ_TRA.
    pub implied_r_g1_g2_m: Vec<[f64; 3]>,
    /// The largest distance between two implied r_g1,g2: zero for a realisable design.
    pub spread_m: f64,
    /// Largest distance between an implied r_g1,g2 and the declared one.
    pub max_deviation_from_declared_m: f64,
}

pub fn report(loaded: &Loaded) -> Result<CheckReport, ReportError> {
    let d = diagnose(&loaded.design.system, &loaded.assembled);
    let origin = &loaded.origin;
    finite::check_all(
        origin,
        |i| format!("residual (16a)[{i}]"),
        d.residual_16a.iter(),
    )?;
    finite::check_all(
        origin,
        |i| format!("residual (16b)[{i}]"),
        d.residual_16b.iter(),
    )?;
    finite::check_all(origin, |i| format!("P{}", i + 1), d.p.iter())?;
    let lambda = finite::check(origin, || "λ_TRA".into(), d.lambda_rayleigh)?;
    let det_p = finite::check(origin, || "det P".into(), d.det_p)?;
    let compatibility = match &d.compatibility {
        None => None,
        Some(c) => {
            for (i, r) in c.implied_r_g1_g2_m.iter().enumerate() {
                finite::check_all(
                    origin,
                    |_| format!("implied r_g1,g2 of entry {i}"),
                    r.iter(),
                )?;
            }
            Some(CompatibilityReport {
                mount_index: c.mount_index.clone(),
                implied_r_g1_g2_m: c.implied_r_g1_g2_m.iter().map(|r| (*r).into()).collect(),
                spread_m: finite::check(origin, || "compatibility spread".into(), c.spread_m)?,
                max_deviation_from_declared_m: finite::check(
                    origin,
                    || "compatibility deviation".into(),
                    c.max_deviation_from_declared_m,
                )?,
            })
        }
    };
    Ok(CheckReport {
        design: loaded.design.name.clone(),
        residual_16a: d.residual_16a.into(),
        residual_16a_norm: d.residual_16a.norm(),
        residual_16b: d.residual_16b.into(),
        residual_16b_norm: d.residual_16b.norm(),
        lambda_rayleigh_rad2_per_s2: lambda,
        tra_frequency_hz: (lambda > 0.0).then(|| lambda.sqrt() / std::f64::consts::TAU),
        p: d.p.into(),
        det_p,
        compatibility,
        frame_condition: frame_condition_report(loaded)?,
    })
}

/// q_TRA is a unit roll (1 rad about x), so the residual rows are forces and moments per radian.
const COMPONENTS: [&str; 6] = [
    "F_x [N/rad]",
    "F_y [N/rad]",
    "F_z [N/rad]",
    "M_x [N·m/rad]",
    "M_y [N·m/rad]",
    "M_z [N·m/rad]",
];

pub fn render(r: &CheckReport) -> String {
    let mut out = format!(
        "Design: {}\n\nDecoupling conditions for the TRA roll (Γ_TRA)\n",
        r.design
    );
    let mut residuals = Table::new(["component", "(16a) K_g1 q − λ M_g1 q", "(16b) K_g2,g1 q"]);
    for (i, c) in COMPONENTS.iter().enumerate() {
        residuals.row([
            c.to_string(),
            format!("{:.6e}", r.residual_16a[i]),
            format!("{:.6e}", r.residual_16b[i]),
        ]);
    }
    residuals.row([
        "norm".to_string(),
        format!("{:.6e}", r.residual_16a_norm),
        format!("{:.6e}", r.residual_16b_norm),
    ]);
    out.push_str(&residuals.to_string());
    let mut scalars = Table::new(["quantity", "value"]);
    scalars.row([
        "λ_TRA (Rayleigh) [rad²/s²]".to_string(),
        format!("{:.6e}", r.lambda_rayleigh_rad2_per_s2),
    ]);
    scalars.row([
        "Ω_TRA [Hz]".to_string(),
        r.tra_frequency_hz
            .map_or("— (λ ≤ 0)".to_string(), |f| format!("{f:.4}")),
    ]);
    for (i, p) in r.p.iter().enumerate() {
        scalars.row([format!("P{} (Eq. 22) [N/rad]", i + 1), format!("{p:.6e}")]);
    }
    scalars.row([
        "det P (Eq. 23a) [N³/rad³]".to_string(),
        format!("{:.6e}", r.det_p),
    ]);
    out.push('\n');
    out.push_str(&scalars.to_string());
    out.push('\n');
    match &r.compatibility {
        None => out.push_str(
            "Compatibility (Eq. 20): no powertrain mount is located from both bodies; nothing to check.\n",
        ),
        Some(c) => {
            out.push_str("Compatibility (Eq. 20): r_g1,g2 implied by mounts located from both bodies\n");
            let mut t = Table::new(["powertrain mount", "x [m]", "y [m]", "z [m]"]);
            for (i, r) in c.mount_index.iter().zip(&c.implied_r_g1_g2_m) {
                t.row([
                    (i + 1).to_string(),
                    format!("{:.5}", r[0]),
                    format!("{:.5}", r[1]),
                    format!("{:.5}", r[2]),
                ]);
            }
            out.push_str(&t.to_string());
            out.push_str(&format!(
                "spread: {:.6e} m, largest deviation from the declared r_g1,g2: {:.6e} m \
                 (both zero for a realisable design)\n",
                c.spread_m, c.max_deviation_from_declared_m
            ));
        }
    }
    out.push_str(&render_frame_condition(&r.frame_condition));
    out
}

fn render_frame_condition(f: &FrameConditionReport) -> String {
    let mut out = String::from(
        "\nFrame condition (31a–e), frame with the powertrain blocked, each reading at its own best λ\n",
    );
    let mut t = Table::new(["equation", "derived (model)", "printed (31a, b as printed)"]);
    let printed = |value: &dyn Fn(&FrameResidualsReport) -> String| {
        f.printed.as_ref().map_or("—".to_string(), value)
    };
    for (i, name) in [
        "(31a) [N/rad]",
        "(31b) [N/rad]",
        "(31c) [N·m/rad]",
        "(31d) [N·m/rad]",
        "(31e) [N·m/rad]",
    ]
    .iter()
    .enumerate()
    {
        t.row([
            name.to_string(),
            format!("{:.6e}", f.derived.residual_31[i]),
            printed(&|p| format!("{:.6e}", p.residual_31[i])),
        ]);
    }
    t.row([
        "x row (not printed) [N/rad]".to_string(),
        format!("{:.6e}", f.derived.residual_x_row),
        printed(&|p| format!("{:.6e}", p.residual_x_row)),
    ]);
    t.row([
        "λ [rad²/s²]".to_string(),
        format!("{:.6e}", f.derived.lambda_rad2_per_s2),
        printed(&|p| format!("{:.6e}", p.lambda_rad2_per_s2)),
    ]);
    t.row([
        "largest / terms".to_string(),
        format!("{:.3e}", f.derived.max_relative),
        printed(&|p| format!("{:.3e}", p.max_relative)),
    ]);
    out.push_str(&t.to_string());
    if let Some(reason) = &f.printed_not_applicable {
        out.push_str(&format!("printed: not applicable: {reason}\n"));
    }
    out
}
