//! What each kernel input is, parsed once from its generated name (`kyz_m3`, `ixy_g1`,
//! `k24_g2m`, …) into a typed descriptor, so that mapping a design to a kernel's inputs is a
//! `match` per input instead of taking names apart for every design.
//!
//! The generated `KERNELS` carry names only; every kernel's plan is parsed on first use and kept
//! for the life of the process ([`plan`]). A name no descriptor fits is an error then, once.

use std::borrow::Cow;
use std::sync::OnceLock;

use crate::assembly::{Located, mount_stiffness_tra};
use crate::design::kernel::{
    KernelApplyError, StiffnessEntry, location_parameter, principal_stiffness, stiffness_entry,
};
use crate::design::parameters::{
    GammaDesign, GammaParameter, MountSet, PrincipalStiffness, Unknown,
};
use crate::kernels::{KERNELS, Problem, TEMPLATE_KERNELS};
use crate::model::Axis;

/// One of the two rigid bodies: g1 the powertrain, g2 the frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Body {
    Powertrain,
    Frame,
}

/// An entry of the Eq. (2b) inertia layout in Γ_TRA: `ix` = M[3][3], `ixy` = −M[3][4], …
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InertiaEntry {
    Ix,
    Iy,
    Iz,
    Ixy,
    Ixz,
    Iyz,
}

impl InertiaEntry {
    fn parse(name: &str) -> Option<Self> {
        Some(match name {
            "ix" => Self::Ix,
            "iy" => Self::Iy,
            "iz" => Self::Iz,
            "ixy" => Self::Ixy,
            "ixz" => Self::Ixz,
            "iyz" => Self::Iyz,
            _ => return None,
        })
    }

    /// Row and column in the rotational block Θ of M.
    fn position(self) -> (usize, usize) {
        match self {
            Self::Ix => (0, 0),
            Self::Iy => (1, 1),
            Self::Iz => (2, 2),
            Self::Ixy => (0, 1),
            Self::Ixz => (0, 2),
            Self::Iyz => (1, 2),
        }
    }
}

/// What one kernel input is, in the units of `KernelInfo::inputs` (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KernelInput {
    /// An entry of K_mi (K_bi) in Γ_TRA, N/m: `kyz_m3`.
    Stiffness(StiffnessEntry),
    /// A mount location in Γ_TRA, m: `ry_m2`, `rz_b4`.
    Position(GammaParameter),
    /// Metres per unit γ of a location (Eq. 25), m: `s_ry_m1`.
    MetresPerGamma(GammaParameter),
    /// An inertia entry of the Eq. (2b) layout in Γ_TRA, kg·m²: `ixy_g1`.
    Inertia { body: Body, entry: InertiaEntry },
    /// Entry (row, col), 0-based, of the known column K_g2,m q_TRA (Eq. 11), N or N·m: `k24_g2m`.
    KnownColumn { row: usize, col: usize },
    /// A component of r_g1,g2 in Γ_TRA, m: `rx_g1g2`.
    Offset(Axis),
    /// A principal stiffness k'' of one mount (Eq. 5), N/m: `kx_m2`.
    PrincipalStiffness(PrincipalStiffness),
    /// Entry of ∂K_mi/∂k''_principal = ℜ e e ᵀ ℜᵀ in Γ_TRA (Eq. 5), 1: `dkyz_dkx_m2`.
    PrincipalDirection {
        entry: StiffnessEntry,
        principal: Axis,
    },
}

impl KernelInput {
    /// The descriptor a generated input name stands for; `None` for a name none fits.
    pub fn parse(name: &str) -> Option<Self> {
        let (stem, suffix) = name.rsplit_once('_')?;
        if let Some(number) = suffix.strip_prefix('g').filter(|n| n.len() == 1) {
            let body = match number {
                "1" => Body::Powertrain,
                "2" => Body::Frame,
                _ => return None,
            };
            let entry = InertiaEntry::parse(stem)?;
            return Some(Self::Inertia { body, entry });
        }
        if suffix == "g1g2" {
            return Some(Self::Offset(single_axis(stem.strip_prefix('r')?)?));
        }
        if suffix == "g2m" {
            // k24_g2m: row 2, column 4 (1-based) of K_g2,m.
            let digits: Vec<usize> = stem
                .strip_prefix('k')?
                .chars()
                .map(|c| c.to_digit(10).map(|d| d as usize))
                .collect::<Option<_>>()?;
            let [row, col] = digits[..] else { return None };
            let (row, col) = (row.checked_sub(1)?, col.checked_sub(1)?);
            return (row < 6 && col < 6).then_some(Self::KnownColumn { row, col });
        }
        if let Some(k) = principal_stiffness(name) {
            return Some(Self::PrincipalStiffness(k));
        }
        if let Some(entry_principal) = stem.strip_prefix("dk") {
            // dkyz_dkx_m2: entry (y, z) of ∂K_m2/∂k''_x.
            let (entry, principal) = entry_principal.split_once("_dk")?;
            return Some(Self::PrincipalDirection {
                entry: stiffness_entry(&format!("k{entry}_{suffix}"))?,
                principal: single_axis(principal)?,
            });
        }
        if let Some(scaled) = stem.strip_prefix("s_r") {
            let (set, mount) = MountSet::parse_mount(suffix)?;
            let axis = single_axis(scaled)?;
            return Some(Self::MetresPerGamma(GammaParameter { set, mount, axis }));
        }
        if let Some(entry) = stiffness_entry(name) {
            return Some(Self::Stiffness(entry));
        }
        location_parameter(name).map(Self::Position)
    }

    /// The input's value for `design` (located as `a`); `None` when the design lacks the
    /// mount it names.
    pub fn value(self, design: &GammaDesign, a: &Located) -> Option<f64> {
        let has_mount = |set: MountSet, mount: usize| mount < design.gammas(set).len();
        match self {
            Self::Inertia { body, entry } => {
                let m = match body {
                    Body::Powertrain => &a.m_g1,
                    Body::Frame => &a.m_g2,
                };
                let (i, j) = entry.position();
                let theta = m.fixed_view::<3, 3>(3, 3);
                Some(if i == j {
                    theta[(i, j)]
                } else {
                    -theta[(i, j)]
                })
            }
            Self::Offset(axis) => Some(a.r_g1_g2_m[axis.index()]),
            Self::KnownColumn { row, col } => Some(a.k_g2_m[(row, col)]),
            Self::PrincipalStiffness(k) => design.get(Unknown::Stiffness(k)),
            Self::PrincipalDirection { entry, principal } => {
                let mut element = *design.element(entry.set, entry.mount)?;
                element.stiffness_n_per_m = nalgebra::Vector3::zeros();
                element.stiffness_n_per_m[principal.index()] = 1.0;
                Some(mount_stiffness_tra(&element, &a.tra)[(entry.row.index(), entry.col.index())])
            }
            Self::MetresPerGamma(p) => {
                has_mount(p.set, p.mount).then(|| design.metres_per_gamma(p))
            }
            Self::Stiffness(entry) => {
                if !has_mount(entry.set, entry.mount) {
                    return None;
                }
                let k = match entry.set {
                    MountSet::Powertrain => a.mounts.get(entry.mount)?.k_tra_n_per_m,
                    MountSet::Frame => a.frame_mounts.get(entry.mount)?.k_tra_n_per_m,
                };
                Some(k[(entry.row.index(), entry.col.index())])
            }
            Self::Position(p) => has_mount(p.set, p.mount)
                .then(|| design.position_tra(p.set, p.mount)[p.axis.index()]),
        }
    }

    /// The mount of `set` whose k_xy or k_xz (Γ_TRA) this input takes, directly or as a
    /// principal direction: such a mount need not lie in the mounting plane (Eq. 24).
    fn off_plane_mount(self, set: MountSet) -> Option<usize> {
        let entry = match self {
            Self::Stiffness(entry) | Self::PrincipalDirection { entry, .. } => entry,
            _ => return None,
        };
        let off_plane = entry.row == Axis::X && matches!(entry.col, Axis::Y | Axis::Z);
        (entry.set == set && off_plane).then_some(entry.mount)
    }
}

fn single_axis(text: &str) -> Option<Axis> {
    let mut chars = text.chars();
    match (chars.next(), chars.next()) {
        (Some(c), None) => Axis::from_name(c),
        _ => None,
    }
}

/// A kernel's inputs, parsed: the descriptors in the order of its input names, and which
/// mounts of its designed set it takes off the mounting plane.
#[derive(Debug, Clone, PartialEq)]
pub struct KernelPlan {
    pub inputs: Vec<KernelInput>,
    /// Mounts (0-based) of the designed set whose k_xy or k_xz is an input.
    off_plane: Vec<usize>,
}

impl KernelPlan {
    /// Parses `names`; `designed` is the set of mounts the kernel places.
    pub fn parse(
        names: &'static [&'static str],
        designed: MountSet,
    ) -> Result<Self, KernelApplyError> {
        let inputs = names
            .iter()
            .map(|name| KernelInput::parse(name).ok_or(KernelApplyError::UnknownInput(name)))
            .collect::<Result<Vec<_>, _>>()?;
        let mut off_plane: Vec<usize> = inputs
            .iter()
            .filter_map(|i| i.off_plane_mount(designed))
            .collect();
        off_plane.sort_unstable();
        off_plane.dedup();
        Ok(Self { inputs, off_plane })
    }

    /// Whether the kernel takes mount `mount`'s k_xy or k_xz (so it may leave the plane).
    pub fn takes_off_plane(&self, mount: usize) -> bool {
        self.off_plane.binary_search(&mount).is_ok()
    }

    /// The kernel's inputs for `design`, in order.
    pub fn values(&self, design: &GammaDesign, a: &Located) -> Result<Vec<f64>, usize> {
        self.inputs
            .iter()
            .enumerate()
            .map(|(i, input)| input.value(design, a).ok_or(i))
            .collect()
    }
}

type Plans = Vec<(
    &'static [&'static str],
    MountSet,
    Result<KernelPlan, KernelApplyError>,
)>;

/// The plan of a kernel with input names `names` placing mounts of `designed`: a shipped
/// kernel's is parsed once per process (all of them on first use), any other list now.
pub fn plan(
    names: &'static [&'static str],
    designed: MountSet,
) -> Result<Cow<'static, KernelPlan>, KernelApplyError> {
    static PLANS: OnceLock<Plans> = OnceLock::new();
    let plans = PLANS.get_or_init(|| {
        let closed_form = KERNELS.iter().map(|k| (k.inputs, designed_set(k.problem)));
        let template = TEMPLATE_KERNELS
            .iter()
            .map(|k| (k.inputs, designed_set(k.problem)));
        closed_form
            .chain(template)
            .map(|(names, set)| (names, set, KernelPlan::parse(names, set)))
            .collect()
    });
    match plans
        .iter()
        .find(|(n, set, _)| std::ptr::eq(*n, names) && *set == designed)
    {
        Some((_, _, Ok(plan))) => Ok(Cow::Borrowed(plan)),
        Some((_, _, Err(e))) => Err(e.clone()),
        None => KernelPlan::parse(names, designed).map(Cow::Owned),
    }
}

/// The set of mounts a kernel problem places.
pub fn designed_set(problem: Problem) -> MountSet {
    match problem {
        Problem::Frame | Problem::FramePrinted => MountSet::Frame,
        Problem::ConditionI | Problem::LeastSquares => MountSet::Powertrain,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every input of every shipped kernel is one of the descriptors, and its name is that
    /// descriptor's name written out again: the parse loses nothing.
    #[test]
    fn every_shipped_kernel_input_parses_back_to_its_name() {
        let lists = KERNELS
            .iter()
            .map(|k| (k.name, k.inputs, designed_set(k.problem)))
            .chain(
                TEMPLATE_KERNELS
                    .iter()
                    .map(|k| (k.name, k.inputs, designed_set(k.problem))),
            );
        for (kernel, names, set) in lists {
            let plan =
                KernelPlan::parse(names, set).unwrap_or_else(|e| panic!("kernel {kernel}: {e}"));
            for (name, input) in names.iter().zip(&plan.inputs) {
                assert_eq!(&name_of(*input), name, "kernel {kernel}");
            }
        }
    }

    /// The generated naming convention, written independently of the parser.
    fn name_of(input: KernelInput) -> String {
        let axis = |a: Axis| a.name();
        let index = |i: usize| Axis::from_index(i).expect("a Θ entry").name();
        let mount = |set: MountSet, m: usize| format!("{}{}", set.letter(), m + 1);
        let entry = |e: StiffnessEntry| format!("{}{}", axis(e.row), axis(e.col));
        match input {
            KernelInput::Stiffness(e) => format!("k{}_{}", entry(e), mount(e.set, e.mount)),
            KernelInput::Position(p) => format!("r{}_{}", axis(p.axis), mount(p.set, p.mount)),
            KernelInput::MetresPerGamma(p) => {
                format!("s_r{}_{}", axis(p.axis), mount(p.set, p.mount))
            }
            KernelInput::Inertia { body, entry } => {
                let (i, j) = entry.position();
                let which = if i == j {
                    index(i).to_string()
                } else {
                    format!("{}{}", index(i), index(j))
                };
                let body = match body {
                    Body::Powertrain => 1,
                    Body::Frame => 2,
                };
                format!("i{which}_g{body}")
            }
            KernelInput::KnownColumn { row, col } => format!("k{}{}_g2m", row + 1, col + 1),
            KernelInput::Offset(a) => format!("r{}_g1g2", axis(a)),
            KernelInput::PrincipalStiffness(k) => {
                format!("k{}_{}", axis(k.axis), mount(k.set, k.mount))
            }
            KernelInput::PrincipalDirection {
                entry: e,
                principal,
            } => format!(
                "dk{}_dk{}_{}",
                entry(e),
                axis(principal),
                mount(e.set, e.mount)
            ),
        }
    }

    #[test]
    fn names_no_descriptor_fits_are_refused() {
        for name in [
            "kq_m1",
            "k2_g2m",
            "k74_g2m",
            "rw_g1g2",
            "ixx_g1",
            "s_rq_m1",
            "dkyz_dkw_m2",
        ] {
            assert_eq!(KernelInput::parse(name), None, "{name}");
        }
        let names: &'static [&'static str] = &["kyy_m1", "kq_m1"];
        assert_eq!(
            KernelPlan::parse(names, MountSet::Powertrain),
            Err(KernelApplyError::UnknownInput("kq_m1"))
        );
    }

    /// Mounts the kernel takes k_xy or k_xz of (directly or as a principal direction) may leave
    /// the mounting plane; the other set's entries do not exempt the designed set's mounts.
    #[test]
    fn off_plane_mounts_are_those_whose_kxy_or_kxz_is_an_input() {
        let names: &'static [&'static str] =
            &["kxy_m2", "dkxz_dky_m4", "kyz_m1", "kxy_b3", "kyy_m3"];
        let plan = KernelPlan::parse(names, MountSet::Powertrain).unwrap();
        let taken: Vec<usize> = (0..5).filter(|m| plan.takes_off_plane(*m)).collect();
        assert_eq!(taken, [1, 3]);
    }
}
