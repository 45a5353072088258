//! What a sweep can vary, by name: a mount location γ (Eq. 25), a principal stiffness of a mount
//! element, a mounting-plane angle (Eq. 24), an entry of a body's inertia matrix (Eq. 2b), or a
//! component of r_g1,g2, the offset between the two bodies' reference points (Eq. 14). The
//! names of the dimensional parameters end in their unit, so that a sweep file's header names it,
//! and never match a kernel input name (`kyy_m1`, `ix_g1` are entries in Γ_TRA, not these).

use std::fmt;
use std::str::FromStr;

use crate::design::parameters::{GammaParameter, MountSet, PrincipalStiffness, Unknown};
use crate::design_file::plausible;
use crate::model::Axis;

/// Which rigid body an inertia entry belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Body {
    /// Body g1, whose inertia defines Γ_TRA (Eq. 3).
    Powertrain,
    /// Body g2.
    Frame,
}

/// An entry of M'θ in the body's inertial axes Γ': a moment (`ix`) or a product of inertia
/// (`ixy`), which enters the Eq. (2b) matrix negated, as in the design file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct InertiaEntry {
    pub body: Body,
    /// Row and column of M'θ, `row <= col`; a moment when equal.
    pub row: Axis,
    pub col: Axis,
}

impl InertiaEntry {
    pub fn is_moment(&self) -> bool {
        self.row == self.col
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum SweepParameter {
    /// γ of a mount location, Γ_TRA, dimensionless: `gy_m2`.
    Gamma(GammaParameter),
    /// A principal stiffness k''_x, k''_y or k''_z of K''_mi (K''_bi) in N/m: `kz_m2_n_per_m`.
    Stiffness(PrincipalStiffness),
    /// φx of a mount in the mounting plane (Eq. 24) or the first Euler angle of Eq. (5), in
    /// degrees: `phix_m2_deg`.
    Angle { set: MountSet, mount: usize },
    /// An inertia entry of body 1 (powertrain) or 2 (frame) in kg·m²: `ix1_kg_m2`, `ixy2_kg_m2`.
    Inertia(InertiaEntry),
    /// A component of r_g1,g2 in Γ_TRA in metres (Eqs. 14, 20): where the powertrain mounts sit
    /// on the frame, `rx_g1g2_m`.
    Offset { axis: Axis },
}

const ANGLE_UNIT: &str = "_deg";
const INERTIA_UNIT: &str = "_kg_m2";
const OFFSET_SUFFIX: &str = "_g1g2_m";

impl SweepParameter {
    /// The mount a stiffness or angle belongs to.
    pub fn mount(&self) -> Option<(MountSet, usize)> {
        match *self {
            SweepParameter::Stiffness(k) => Some((k.set, k.mount)),
            SweepParameter::Angle { set, mount } => Some((set, mount)),
            SweepParameter::Gamma(_)
            | SweepParameter::Inertia(_)
            | SweepParameter::Offset { .. } => None,
        }
    }

    pub fn gamma(&self) -> Option<GammaParameter> {
        match self {
            SweepParameter::Gamma(p) => Some(*p),
            _ => None,
        }
    }

    /// The parameter as a selection's unknown, when a selection can solve it (a location γ or a
    /// principal stiffness).
    pub fn unknown(&self) -> Option<Unknown> {
        match *self {
            SweepParameter::Gamma(p) => Some(Unknown::Location(p)),
            SweepParameter::Stiffness(k) => Some(Unknown::Stiffness(k)),
            SweepParameter::Angle { .. }
            | SweepParameter::Inertia(_)
            | SweepParameter::Offset { .. } => None,
        }
    }

    pub fn inertia(&self) -> Option<InertiaEntry> {
        match self {
            SweepParameter::Inertia(e) => Some(*e),
            _ => None,
        }
    }

    /// Whether every value of the parameter must be positive: stiffnesses and moments of inertia.
    pub fn must_be_positive(&self) -> bool {
        match self {
            SweepParameter::Stiffness(_) => true,
            SweepParameter::Inertia(e) => e.is_moment(),
            SweepParameter::Gamma(_)
            | SweepParameter::Angle { .. }
            | SweepParameter::Offset { .. } => false,
        }
    }

    /// `Err(reason)` unless `value` lies in the parameter's plausible range
    /// (`design_file::plausible`, the range a design file may give the same quantity).
    pub fn check_plausible(&self, value: f64) -> Result<f64, String> {
        match self {
            SweepParameter::Gamma(_) => plausible::GAMMA.check_magnitude(value),
            SweepParameter::Stiffness(_) => plausible::STIFFNESS_N_PER_M.check(value),
            SweepParameter::Angle { .. } => plausible::ANGLE_DEG.check_magnitude(value),
            SweepParameter::Inertia(e) if e.is_moment() => plausible::INERTIA_KG_M2.check(value),
            SweepParameter::Inertia(_) => plausible::INERTIA_KG_M2.check_magnitude(value),
            SweepParameter::Offset { .. } => plausible::POSITION_M.check_magnitude(value),
        }
    }
}

impl fmt::Display for SweepParameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            SweepParameter::Gamma(p) => write!(f, "{p}"),
            SweepParameter::Stiffness(k) => write!(f, "{k}"),
            SweepParameter::Angle { set, mount } => {
                write!(f, "phix_{}{}{ANGLE_UNIT}", set.letter(), mount + 1)
            }
            SweepParameter::Inertia(e) => {
                let axes: String = if e.is_moment() {
                    e.row.to_string()
                } else {
                    format!("{}{}", e.row, e.col)
                };
                let body = match e.body {
                    Body::Powertrain => 1,
                    Body::Frame => 2,
                };
                write!(f, "i{axes}{body}{INERTIA_UNIT}")
            }
            SweepParameter::Offset { axis } => write!(f, "r{axis}{OFFSET_SUFFIX}"),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "`{name}` is not a design parameter: expected a location γ (gy_m2, gz_b4), a principal \
     stiffness in N/m (kx_m2_n_per_m), a mounting-plane angle in degrees (phix_m2_deg), an \
     inertia entry of body 1 or 2 in kg·m² (ix1_kg_m2, ixy2_kg_m2) or a component of r_g1,g2 \
     in Γ_TRA in metres (rx_g1g2_m)"
)]
pub struct SweepParameterError {
    pub name: String,
}

fn angle(name: &str) -> Option<SweepParameter> {
    let mount = name.strip_prefix("phix_")?.strip_suffix(ANGLE_UNIT)?;
    let (set, mount) = MountSet::parse_mount(mount)?;
    Some(SweepParameter::Angle { set, mount })
}

fn inertia(name: &str) -> Option<SweepParameter> {
    let rest = name.strip_prefix('i')?.strip_suffix(INERTIA_UNIT)?;
    let (axes, body) = rest.split_at(rest.len().checked_sub(1)?);
    let body = match body {
        "1" => Body::Powertrain,
        "2" => Body::Frame,
        _ => return None,
    };
    let parsed: Vec<Axis> = axes.chars().map(Axis::from_name).collect::<Option<_>>()?;
    let (row, col) = match parsed[..] {
        [k] => (k, k),
        [r, c] if r < c => (r, c),
        _ => return None,
    };
    Some(SweepParameter::Inertia(InertiaEntry { body, row, col }))
}

fn offset(name: &str) -> Option<SweepParameter> {
    let axis_name = name.strip_prefix('r')?.strip_suffix(OFFSET_SUFFIX)?;
    let mut chars = axis_name.chars();
    let a = Axis::from_name(chars.next()?)?;
    chars
        .next()
        .is_none()
        .then_some(SweepParameter::Offset { axis: a })
}

impl FromStr for SweepParameter {
    type Err = SweepParameterError;

    fn from_str(name: &str) -> Result<Self, Self::Err> {
        if let Ok(p) = name.parse::<GammaParameter>() {
            return Ok(SweepParameter::Gamma(p));
        }
        PrincipalStiffness::parse(name)
            .map(SweepParameter::Stiffness)
            .or_else(|| angle(name))
            .or_else(|| inertia(name))
            .or_else(|| offset(name))
            .ok_or_else(|| SweepParameterError {
                name: name.to_string(),
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_reads_back_as_itself() {
        let mut names = Vec::new();
        for set in ['m', 'b'] {
            for mount in 1..=5 {
                for a in Axis::ALL {
                    names.push(format!("g{a}_{set}{mount}"));
                    names.push(format!("k{a}_{set}{mount}_n_per_m"));
                }
                names.push(format!("phix_{set}{mount}_deg"));
            }
        }
        for body in [1, 2] {
            for axes in ["x", "y", "z", "xy", "xz", "yz"] {
                names.push(format!("i{axes}{body}_kg_m2"));
            }
        }
        for a in Axis::ALL {
            names.push(format!("r{a}_g1g2_m"));
        }
        let mut parsed = Vec::new();
        for name in &names {
            let p: SweepParameter = name.parse().unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(&p.to_string(), name);
            assert!(!parsed.contains(&p), "{name} parses like another name");
            parsed.push(p);
        }
    }

    #[test]
    fn kernel_input_names_and_malformed_names_are_refused() {
        for bad in [
            "kyy_m1",
            "kx_m1",
            "ix_g1",
            "ix1",
            "iyx1_kg_m2",
            "ixx1_kg_m2",
            "ix3_kg_m2",
            "kx_m0_n_per_m",
            "kx_m01_n_per_m",
            "kw_m1_n_per_m",
            "phiy_m1_deg",
            "phix_m1",
            "k24_g2m",
            "rx_g1g2",
            "rxy_g1g2_m",
            "rw_g1g2_m",
            "",
        ] {
            assert!(bad.parse::<SweepParameter>().is_err(), "{bad}");
        }
    }
}
