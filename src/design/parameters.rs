//! Designs written in the dimensionless locations γ of Eq. (25), and the names of their parameters
//! (`gy_m2`: γ^y of powertrain mount 2; `gz_b4`: γ^z of frame mount 4; `kx_m2_n_per_m`: k''_x of
//! powertrain mount 2), including the unknowns a selection may solve besides λ_TRA.

use std::fmt;
use std::str::FromStr;

use nalgebra::Vector3;

use crate::design::layout::{gamma_from_position, position_from_gamma, sign_pattern};
use crate::model::{Axis, MountElement, Position, System};
use crate::transform::TraFrame;

/// Which set of mounts a parameter belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MountSet {
    /// Powertrain mounts (g1–g2), located from the powertrain c.g.: `_m`.
    Powertrain,
    /// Frame mounts (g2–ground), located from the frame c.g.: `_b`.
    Frame,
}

/// One γ: a component of one mount location.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct GammaParameter {
    pub set: MountSet,
    /// 0-based; shown 1-based as in the paper.
    pub mount: usize,
    /// The component of the location in Γ_TRA.
    pub axis: Axis,
}

impl MountSet {
    /// The letter of the set in parameter names: `m` (powertrain) or `b` (frame).
    pub fn letter(self) -> char {
        match self {
            MountSet::Powertrain => 'm',
            MountSet::Frame => 'b',
        }
    }

    /// A mount as named in parameters: `m2` is powertrain mount 2, `b4` frame mount 4. Returns
    /// the set and the 0-based mount index.
    pub fn parse_mount(text: &str) -> Option<(MountSet, usize)> {
        let (set, number) = if let Some(n) = text.strip_prefix('m') {
            (MountSet::Powertrain, n)
        } else {
            (MountSet::Frame, text.strip_prefix('b')?)
        };
        if number.starts_with('0') {
            return None;
        }
        let mount: usize = number.parse().ok()?;
        Some((set, mount.checked_sub(1)?))
    }
}

impl fmt::Display for GammaParameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "g{}_{}{}", self.axis, self.set.letter(), self.mount + 1)
    }
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{name}` is not a design parameter: expected g<axis>_<set><mount>, e.g. gy_m2 or gz_b4")]
pub struct ParameterNameError {
    pub name: String,
}

impl FromStr for GammaParameter {
    type Err = ParameterNameError;

    fn from_str(name: &str) -> Result<Self, Self::Err> {
        let err = || ParameterNameError {
            name: name.to_string(),
        };
        let rest = name.strip_prefix('g').ok_or_else(err)?;
        let mut chars = rest.chars();
        let axis = chars.next().and_then(Axis::from_name).ok_or_else(err)?;
        let rest = chars.as_str().strip_prefix('_').ok_or_else(err)?;
        let (set, mount) = MountSet::parse_mount(rest).ok_or_else(err)?;
        Ok(GammaParameter { set, mount, axis })
    }
}

/// A principal stiffness k''_x, k''_y or k''_z of one mount element K''_mi (K''_bi), Eq. (5), in
/// N/m: `kz_m2_n_per_m`. With the mount's orientation fixed, K_mi = ℜ K''_mi ℜᵀ is linear in it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PrincipalStiffness {
    pub set: MountSet,
    /// 0-based; shown 1-based as in the paper.
    pub mount: usize,
    /// The principal axis: k''_x, k''_y or k''_z.
    pub axis: Axis,
}

const STIFFNESS_UNIT: &str = "_n_per_m";

impl fmt::Display for PrincipalStiffness {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "k{}_{}{}{STIFFNESS_UNIT}",
            self.axis,
            self.set.letter(),
            self.mount + 1
        )
    }
}

impl PrincipalStiffness {
    /// `kz_m2_n_per_m`; `None` for any other name (the unit is part of the name, so a kernel input
    /// such as `kzz_m2`, an entry of K_mi in Γ_TRA, never reads as one).
    pub fn parse(name: &str) -> Option<Self> {
        let rest = name.strip_prefix('k')?.strip_suffix(STIFFNESS_UNIT)?;
        let (a, mount) = rest.split_once('_')?;
        let mut chars = a.chars();
        let axis = match (chars.next(), chars.next()) {
            (Some(c), None) => Axis::from_name(c)?,
            _ => return None,
        };
        let (set, mount) = MountSet::parse_mount(mount)?;
        Some(Self { set, mount, axis })
    }
}

/// One unknown of a selection besides λ_TRA (which is always solved).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Unknown {
    /// A location γ of Eq. (25), dimensionless: `gy_m2`.
    Location(GammaParameter),
    /// A principal stiffness of a mount element in N/m: `kx_m2_n_per_m`.
    Stiffness(PrincipalStiffness),
}

impl Unknown {
    /// The location, if this unknown is one.
    pub fn location(&self) -> Option<GammaParameter> {
        match self {
            Unknown::Location(p) => Some(*p),
            Unknown::Stiffness(_) => None,
        }
    }

    /// The set and 0-based index of the mount the unknown belongs to.
    pub fn mount(&self) -> (MountSet, usize) {
        match *self {
            Unknown::Location(p) => (p.set, p.mount),
            Unknown::Stiffness(k) => (k.set, k.mount),
        }
    }
}

impl From<GammaParameter> for Unknown {
    fn from(p: GammaParameter) -> Self {
        Unknown::Location(p)
    }
}

impl From<PrincipalStiffness> for Unknown {
    fn from(k: PrincipalStiffness) -> Self {
        Unknown::Stiffness(k)
    }
}

/// Locations collect into a selection's unknowns directly (a selection of γ only).
impl FromIterator<GammaParameter> for Vec<Unknown> {
    fn from_iter<I: IntoIterator<Item = GammaParameter>>(iter: I) -> Self {
        iter.into_iter().map(Unknown::Location).collect()
    }
}

impl fmt::Display for Unknown {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Unknown::Location(p) => p.fmt(f),
            Unknown::Stiffness(k) => k.fmt(f),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "`{name}` is not an unknown a selection can solve: expected a location γ (gy_m2, gz_b4) or a \
     principal stiffness in N/m (kx_m2_n_per_m, kz_b1_n_per_m)"
)]
pub struct UnknownNameError {
    pub name: String,
}

impl FromStr for Unknown {
    type Err = UnknownNameError;

    fn from_str(name: &str) -> Result<Self, Self::Err> {
        if let Ok(p) = name.parse::<GammaParameter>() {
            return Ok(Unknown::Location(p));
        }
        PrincipalStiffness::parse(name)
            .map(Unknown::Stiffness)
            .ok_or_else(|| UnknownNameError {
                name: name.to_string(),
            })
    }
}

/// A system whose mount locations are given by γ (Eq. 25) relative to reference locations.
#[derive(Debug, Clone, PartialEq)]
pub struct GammaDesign {
    /// Everything but the mount locations: bodies, mount elements, r_g1,g2, damping.
    pub base: System,
    /// r_g1,m0 in Γ_TRA: the reference for powertrain mounts (mount 1 of Example I).
    pub powertrain_reference_tra_m: Vector3<f64>,
    /// r_g2,b0 in Γ_TRA: the reference for frame mounts (frame mount 1 of Example I).
    pub frame_reference_tra_m: Vector3<f64>,
    /// γ of each powertrain mount, Γ_TRA.
    pub powertrain_gamma: Vec<Vector3<f64>>,
    /// γ of each frame mount, Γ_TRA.
    pub frame_gamma: Vec<Vector3<f64>>,
}

impl GammaDesign {
    /// Describes `base` in γ relative to its own first mounts, which then have γ = 1 only if the
    /// layout already follows the sign pattern; the other mounts get whatever γ their positions imply.
    pub fn from_system(base: System) -> Option<Self> {
        let tra = TraFrame::from_inertia(&base.powertrain.inertia_kg_m2, base.y_axis);
        let r_g1_g2 = tra.position_in_tra(&base.r_g1_g2);
        let powertrain_positions: Vec<Vector3<f64>> = base
            .powertrain_mounts
            .iter()
            .map(|m| match (m.from_powertrain, m.from_frame) {
                (Some(p), _) => Some(tra.position_in_tra(&p)),
                // Eq. (20): r_g1,mi = r_g2,mi + r_g1,g2.
                (None, Some(p)) => Some(tra.position_in_tra(&p) + r_g1_g2),
                (None, None) => None,
            })
            .collect::<Option<_>>()?;
        let frame_positions: Vec<Vector3<f64>> = base
            .frame_mounts
            .iter()
            .map(|m| tra.position_in_tra(&m.from_frame))
            .collect();
        let powertrain_reference_tra_m = *powertrain_positions.first()?;
        let frame_reference_tra_m = frame_positions
            .first()
            .copied()
            .unwrap_or_else(Vector3::zeros);
        let gammas = |reference: &Vector3<f64>, positions: &[Vector3<f64>]| {
            positions
                .iter()
                .enumerate()
                .map(|(i, r)| {
                    let g = gamma_from_position(reference, i, positions.len(), r);
                    g.iter()
                        .all(Option::is_some)
                        .then(|| Vector3::from_iterator(g.iter().map(|v| v.unwrap_or_default())))
                })
                .collect::<Option<Vec<_>>>()
        };
        Some(Self {
            powertrain_gamma: gammas(&powertrain_reference_tra_m, &powertrain_positions)?,
            frame_gamma: gammas(&frame_reference_tra_m, &frame_positions)?,
            base,
            powertrain_reference_tra_m,
            frame_reference_tra_m,
        })
    }

    /// The design's value of a γ or of a principal stiffness (N/m); `None` when the mount does
    /// not exist.
    pub fn get(&self, p: impl Into<Unknown>) -> Option<f64> {
        match p.into() {
            Unknown::Location(p) => self.gammas(p.set).get(p.mount).map(|g| g[p.axis.index()]),
            Unknown::Stiffness(k) => self
                .element(k.set, k.mount)
                .map(|e| e.stiffness_n_per_m[k.axis.index()]),
        }
    }

    /// Sets one γ or principal stiffness (N/m); `None` when the mount does not exist.
    pub fn set(&mut self, p: impl Into<Unknown>, value: f64) -> Option<()> {
        match p.into() {
            Unknown::Location(p) => {
                let gammas = match p.set {
                    MountSet::Powertrain => &mut self.powertrain_gamma,
                    MountSet::Frame => &mut self.frame_gamma,
                };
                gammas.get_mut(p.mount).map(|g| g[p.axis.index()] = value)
            }
            Unknown::Stiffness(k) => self
                .element_mut(k.set, k.mount)
                .map(|e| e.stiffness_n_per_m[k.axis.index()] = value),
        }
    }

    /// The elastic element of one mount.
    pub fn element(&self, set: MountSet, mount: usize) -> Option<&MountElement> {
        match set {
            MountSet::Powertrain => self.base.powertrain_mounts.get(mount).map(|m| &m.element),
            MountSet::Frame => self.base.frame_mounts.get(mount).map(|m| &m.element),
        }
    }

    pub fn element_mut(&mut self, set: MountSet, mount: usize) -> Option<&mut MountElement> {
        match set {
            MountSet::Powertrain => self
                .base
                .powertrain_mounts
                .get_mut(mount)
                .map(|m| &mut m.element),
            MountSet::Frame => self
                .base
                .frame_mounts
                .get_mut(mount)
                .map(|m| &mut m.element),
        }
    }

    pub fn gammas(&self, set: MountSet) -> &[Vector3<f64>] {
        match set {
            MountSet::Powertrain => &self.powertrain_gamma,
            MountSet::Frame => &self.frame_gamma,
        }
    }

    /// Kernel units per unit of `p`: for a γ the metres of location, s_i r_0 of Eq. (25) for that
    /// component; for a principal stiffness 1, since kernels solve it in N/m like its name.
    pub fn metres_per_gamma(&self, p: impl Into<Unknown>) -> f64 {
        let p = match p.into() {
            Unknown::Location(p) => p,
            Unknown::Stiffness(_) => return 1.0,
        };
        let reference = match p.set {
            MountSet::Powertrain => &self.powertrain_reference_tra_m,
            MountSet::Frame => &self.frame_reference_tra_m,
        };
        sign_pattern(p.mount, self.gammas(p.set).len())[p.axis.index()] * reference[p.axis.index()]
    }

    /// The location in Γ_TRA of one mount, Eq. (25).
    pub fn position_tra(&self, set: MountSet, mount: usize) -> Vector3<f64> {
        let (reference, gammas) = match set {
            MountSet::Powertrain => (&self.powertrain_reference_tra_m, &self.powertrain_gamma),
            MountSet::Frame => (&self.frame_reference_tra_m, &self.frame_gamma),
        };
        position_from_gamma(reference, mount, gammas.len(), &gammas[mount])
    }

    /// The system with every mount placed by its γ. Powertrain mounts are located from the
    /// powertrain only, so the compatibility condition (20) holds by construction.
    pub fn system(&self) -> System {
        let mut system = self.base.clone();
        for (i, mount) in system.powertrain_mounts.iter_mut().enumerate() {
            mount.from_powertrain = Some(Position::tra(self.position_tra(MountSet::Powertrain, i)));
            mount.from_frame = None;
        }
        for (i, mount) in system.frame_mounts.iter_mut().enumerate() {
            mount.from_frame = Position::tra(self.position_tra(MountSet::Frame, i));
        }
        system
    }

    /// The paper's inertial ratios γ' (the primes of its tables): r' = ℜ'ᵀ r divided component-wise
    /// by the same sign pattern times the inertial reference r'_0.
    pub fn gamma_inertial(&self, set: MountSet) -> Vec<[Option<f64>; 3]> {
        let tra = TraFrame::from_inertia(&self.base.powertrain.inertia_kg_m2, self.base.y_axis);
        let reference = match set {
            MountSet::Powertrain => tra.vector_to_inertial(&self.powertrain_reference_tra_m),
            MountSet::Frame => tra.vector_to_inertial(&self.frame_reference_tra_m),
        };
        let count = self.gammas(set).len();
        (0..count)
            .map(|i| {
                let r = tra.vector_to_inertial(&self.position_tra(set, i));
                gamma_from_position(&reference, i, count, &r)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_names_read_back_and_only_locations_and_stiffnesses_are_unknowns() {
        for name in ["gy_m2", "gz_b4", "kx_m2_n_per_m", "kz_b1_n_per_m"] {
            let u: Unknown = name.parse().unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(u.to_string(), name);
        }
        assert_eq!(
            "ky_m3_n_per_m".parse::<Unknown>(),
            Ok(Unknown::Stiffness(PrincipalStiffness {
                set: MountSet::Powertrain,
                mount: 2,
                axis: Axis::Y
            }))
        );
        for bad in [
            "phix_m2_deg",
            "ix1_kg_m2",
            "kyy_m1",
            "kx_m1",
            "kx_m0_n_per_m",
            "",
        ] {
            let e = bad.parse::<Unknown>().expect_err(bad);
            assert!(e.to_string().contains(&format!("`{bad}`")), "{e}");
        }
    }
}
