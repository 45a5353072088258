//! What a design file describes, summarised after it validated and assembled: masses, mount
//! counts, the TRA frame's x̂ and ŷ choice, r_g1,g2.

use serde::Serialize;

use crate::model::{Coordinates, YAxisChoice};

use super::loaded::Loaded;
use super::table::Table;

#[derive(Debug, Serialize)]
pub struct DesignSummary {
    pub design: String,
    pub origin: String,
    pub powertrain_mass_kg: f64,
    pub frame_mass_kg: f64,
    pub powertrain_mounts: usize,
    pub frame_mounts: usize,
    /// Wheel suspensions holding the frame (`[[suspension]]`).
    pub suspension: usize,
    /// Powertrain mounts located from both bodies: their compatibility is what `check` tests.
    pub mounts_located_from_both_bodies: usize,
    pub y_axis: &'static str,
    /// x̂ of Γ_TRA (Eq. 3) written in the inertial axes Γ'.
    pub tra_axis_inertial: [f64; 3],
    /// r_g1,g2 in Γ_TRA (Eq. 20).
    pub r_g1_g2_tra_m: [f64; 3],
    pub r_g1_g2_given_in: &'static str,
}

pub fn summary(loaded: &Loaded) -> DesignSummary {
    let s = &loaded.design.system;
    DesignSummary {
        design: loaded.design.name.clone(),
        origin: loaded.origin.clone(),
        powertrain_mass_kg: s.powertrain.mass_kg,
        frame_mass_kg: s.frame.mass_kg,
        powertrain_mounts: s.powertrain_mounts.len(),
        frame_mounts: s.frame_mounts.len(),
        suspension: s.suspension.len(),
        mounts_located_from_both_bodies: s
            .powertrain_mounts
            .iter()
            .filter(|m| m.from_powertrain.is_some() && m.from_frame.is_some())
            .count(),
        y_axis: match s.y_axis {
            YAxisChoice::Horizontal => "horizontal",
            YAxisChoice::MinimalRotation => "minimal-rotation",
        },
        tra_axis_inertial: loaded.assembled.tra.tra_axis_inertial().into(),
        r_g1_g2_tra_m: loaded.assembled.r_g1_g2_m.into(),
        r_g1_g2_given_in: match s.r_g1_g2.coordinates {
            Coordinates::Tra => "tra",
            Coordinates::Inertial => "inertial",
        },
    }
}

pub fn render(s: &DesignSummary) -> String {
    let v = |r: [f64; 3], digits: usize| {
        format!("[{:.digits$}, {:.digits$}, {:.digits$}]", r[0], r[1], r[2])
    };
    let mut t = Table::new(["quantity", "value"]);
    t.row(["origin".to_string(), s.origin.clone()]);
    t.row([
        "powertrain mass [kg]".to_string(),
        format!("{}", s.powertrain_mass_kg),
    ]);
    t.row([
        "frame mass [kg]".to_string(),
        format!("{}", s.frame_mass_kg),
    ]);
    t.row([
        "powertrain mounts".to_string(),
        s.powertrain_mounts.to_string(),
    ]);
    t.row(["frame mounts".to_string(), s.frame_mounts.to_string()]);
    t.row(["wheel suspensions".to_string(), s.suspension.to_string()]);
    t.row([
        "mounts located from both bodies".to_string(),
        s.mounts_located_from_both_bodies.to_string(),
    ]);
    t.row(["ŷ of Γ_TRA".to_string(), s.y_axis.to_string()]);
    t.row([
        "TRA axis x̂ in Γ' (Eq. 3)".to_string(),
        v(s.tra_axis_inertial, 5),
    ]);
    t.row(["r_g1,g2 in Γ_TRA [m]".to_string(), v(s.r_g1_g2_tra_m, 4)]);
    format!("Design: {} (valid)\n{t}", s.design)
}
