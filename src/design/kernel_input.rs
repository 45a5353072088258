//! A generated kernel's inputs read off a design. Every kernel lists what each input is
//! (`KernelInfo::input_kinds`, typed descriptors the derivation emits beside the names), so
//! mapping a design to a kernel's inputs is a `match` per descriptor.

use crate::assembly::{Located, mount_stiffness_tra};
use crate::design::parameters::{
    GammaDesign, GammaParameter, MountSet, PrincipalStiffness, Unknown,
};
use crate::kernels::input::{self, Body};
use crate::kernels::{KernelInput, Problem};
use crate::model::Axis;

/// The runtime's axis for a descriptor's.
pub fn axis(a: input::Axis) -> Axis {
    match a {
        input::Axis::X => Axis::X,
        input::Axis::Y => Axis::Y,
        input::Axis::Z => Axis::Z,
    }
}

/// The runtime's mount set for a descriptor's.
pub fn mount_set(s: input::MountSet) -> MountSet {
    match s {
        input::MountSet::Powertrain => MountSet::Powertrain,
        input::MountSet::Frame => MountSet::Frame,
    }
}

/// The location a [`KernelInput::Position`] is, as the γ it scales; `None` for any other input.
pub fn location(input: KernelInput) -> Option<GammaParameter> {
    match input {
        KernelInput::Position {
            set,
            mount,
            axis: a,
        } => Some(GammaParameter {
            set: mount_set(set),
            mount,
            axis: axis(a),
        }),
        _ => None,
    }
}

/// The mount and the entry (row, col) of K_mi a [`KernelInput::Stiffness`] is; `None` for any
/// other input.
pub fn stiffness_entry(input: KernelInput) -> Option<(MountSet, usize, Axis, Axis)> {
    match input {
        KernelInput::Stiffness {
            set,
            mount,
            row,
            col,
        } => Some((mount_set(set), mount, axis(row), axis(col))),
        _ => None,
    }
}

/// The input's value for `design` (located as `a`); `None` when the design lacks the mount it
/// names.
pub fn value(input: KernelInput, design: &GammaDesign, a: &Located) -> Option<f64> {
    let has_mount = |set: MountSet, mount: usize| mount < design.gammas(set).len();
    let gamma = |set, mount, a| GammaParameter {
        set: mount_set(set),
        mount,
        axis: axis(a),
    };
    match input {
        KernelInput::Inertia { body, entry } => {
            let m = match body {
                Body::Powertrain => &a.m_g1,
                Body::Frame => &a.m_g2,
            };
            let (i, j) = entry.position();
            let theta = m.fixed_view::<3, 3>(3, 3);
            let value = theta[(i.index(), j.index())];
            // Eq. (2b): the products of inertia enter Θ negated.
            Some(if i == j { value } else { -value })
        }
        // M'_θ in the body's own inertial coordinates, as the design gives it.
        KernelInput::InertialInertia { body, entry } => {
            let m = match body {
                Body::Powertrain => &design.base.powertrain.inertia_kg_m2,
                Body::Frame => &design.base.frame.inertia_kg_m2,
            };
            let (i, j) = entry.position();
            let value = m[(i.index(), j.index())];
            Some(if i == j { value } else { -value })
        }
        KernelInput::Offset { axis: o } => Some(a.r_g1_g2_m[axis(o).index()]),
        // Column 4 of K_g2,m is K_g2,m q_TRA (Eq. 11).
        KernelInput::KnownColumn { row } => (row < 6).then(|| a.k_g2_m[(row, 3)]),
        KernelInput::PrincipalStiffness {
            set,
            mount,
            axis: k,
        } => design.get(Unknown::Stiffness(PrincipalStiffness {
            set: mount_set(set),
            mount,
            axis: axis(k),
        })),
        KernelInput::PrincipalDirection {
            set,
            mount,
            row,
            col,
            principal,
        } => {
            let mut element = *design.element(mount_set(set), mount)?;
            element.stiffness_n_per_m = nalgebra::Vector3::zeros();
            element.stiffness_n_per_m[axis(principal).index()] = 1.0;
            Some(mount_stiffness_tra(&element, &a.tra)[(row.index(), col.index())])
        }
        KernelInput::MetresPerGamma {
            set,
            mount,
            axis: s,
        } => {
            has_mount(mount_set(set), mount).then(|| design.metres_per_gamma(gamma(set, mount, s)))
        }
        KernelInput::Stiffness {
            set,
            mount,
            row,
            col,
        } => {
            let set = mount_set(set);
            if !has_mount(set, mount) {
                return None;
            }
            let k = match set {
                MountSet::Powertrain => a.mounts.get(mount)?.k_tra_n_per_m,
                MountSet::Frame => a.frame_mounts.get(mount)?.k_tra_n_per_m,
            };
            Some(k[(row.index(), col.index())])
        }
        KernelInput::Position {
            set,
            mount,
            axis: p,
        } => has_mount(mount_set(set), mount)
            .then(|| design.position_tra(mount_set(set), mount)[axis(p).index()]),
    }
}

/// The mount of `set` whose k_xy or k_xz (Γ_TRA) this input takes, directly or as a principal
/// direction: such a mount need not lie in the mounting plane (Eq. 24).
fn off_plane_mount(input: KernelInput, designed: MountSet) -> Option<usize> {
    let (set, mount, row, col) = match input {
        KernelInput::Stiffness {
            set,
            mount,
            row,
            col,
        }
        | KernelInput::PrincipalDirection {
            set,
            mount,
            row,
            col,
            ..
        } => (set, mount, row, col),
        _ => return None,
    };
    let off_plane = row == input::Axis::X && matches!(col, input::Axis::Y | input::Axis::Z);
    (mount_set(set) == designed && off_plane).then_some(mount)
}

/// A kernel's inputs: the descriptors in the order of its input names, and the set of mounts
/// it places.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KernelPlan {
    pub inputs: &'static [KernelInput],
    designed: MountSet,
}

impl KernelPlan {
    /// The plan of a kernel with descriptors `inputs` solving `problem`.
    pub fn new(inputs: &'static [KernelInput], problem: Problem) -> Self {
        Self {
            inputs,
            designed: designed_set(problem),
        }
    }

    /// Whether the kernel takes mount `mount`'s k_xy or k_xz (so it may leave the plane).
    pub fn takes_off_plane(&self, mount: usize) -> bool {
        self.inputs
            .iter()
            .any(|i| off_plane_mount(*i, self.designed) == Some(mount))
    }

    /// The kernel's inputs for `design`, in order; `Err(i)` when input `i` has no value.
    pub fn values(&self, design: &GammaDesign, a: &Located) -> Result<Vec<f64>, usize> {
        self.inputs
            .iter()
            .enumerate()
            .map(|(i, input)| value(*input, design, a).ok_or(i))
            .collect()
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
    use crate::kernels::{ALIGNMENT_KERNELS, KERNELS, TEMPLATE_KERNELS};

    /// Every input of every shipped kernel: its descriptor, written out in the naming
    /// convention independently of the derivation, is its name, and its unit is the unit the
    /// name's quantity has. A descriptor that denotes another quantity than its name fails.
    #[test]
    fn every_shipped_descriptor_is_the_quantity_its_name_says() {
        let lists = KERNELS
            .iter()
            .map(|k| (k.name, k.inputs, k.input_kinds))
            .chain(
                TEMPLATE_KERNELS
                    .iter()
                    .map(|k| (k.name, k.inputs, k.input_kinds)),
            )
            .chain(
                ALIGNMENT_KERNELS
                    .iter()
                    .map(|k| (k.name, k.inputs, k.input_kinds)),
            );
        let mut count = 0;
        for (kernel, names, kinds) in lists {
            assert_eq!(names.len(), kinds.len(), "kernel {kernel}");
            for (name, input) in names.iter().zip(kinds) {
                assert_eq!(&name_of(*input), name, "kernel {kernel}");
                assert_eq!(input.unit(), unit_of(name), "kernel {kernel}, input {name}");
                count += 1;
            }
        }
        assert!(count > 100, "{count} inputs");
    }

    /// The generated naming convention, written independently of the derivation.
    fn name_of(input: KernelInput) -> String {
        let a = |x: input::Axis| axis(x).name();
        let mount =
            |set: input::MountSet, m: usize| format!("{}{}", mount_set(set).letter(), m + 1);
        match input {
            KernelInput::Stiffness {
                set,
                mount: m,
                row,
                col,
            } => format!("k{}{}_{}", a(row), a(col), mount(set, m)),
            KernelInput::Position {
                set,
                mount: m,
                axis,
            } => {
                format!("r{}_{}", a(axis), mount(set, m))
            }
            KernelInput::MetresPerGamma {
                set,
                mount: m,
                axis,
            } => {
                format!("s_r{}_{}", a(axis), mount(set, m))
            }
            KernelInput::Inertia { body, entry } => inertia_name(body, entry),
            KernelInput::InertialInertia { body, entry } => {
                format!("{}_inertial", inertia_name(body, entry))
            }
            KernelInput::KnownColumn { row } => format!("k{}4_g2m", row + 1),
            KernelInput::Offset { axis } => format!("r{}_g1g2", a(axis)),
            KernelInput::PrincipalStiffness {
                set,
                mount: m,
                axis,
            } => {
                format!("k{}_{}", a(axis), mount(set, m))
            }
            KernelInput::PrincipalDirection {
                set,
                mount: m,
                row,
                col,
                principal,
            } => format!(
                "dk{}{}_dk{}_{}",
                a(row),
                a(col),
                a(principal),
                mount(set, m)
            ),
        }
    }

    /// `ixy_g1`: I_xy of body g1.
    fn inertia_name(body: Body, entry: input::InertiaEntry) -> String {
        let (i, j) = entry.position();
        let which = if i == j {
            axis(i).name().to_string()
        } else {
            format!("{}{}", axis(i).name(), axis(j).name())
        };
        let body = match body {
            Body::Powertrain => 1,
            Body::Frame => 2,
        };
        format!("i{which}_g{body}")
    }

    /// The unit of the quantity a name stands for, from the paper's symbols: k_·· stiffness,
    /// k_g2m its column (forces in rows 1–3, moments in 4–6), r and s_r lengths, i inertia,
    /// ∂K/∂k'' a ratio.
    fn unit_of(name: &str) -> &'static str {
        if name.starts_with("dk") {
            "1"
        } else if let Some(row) = name.strip_suffix("4_g2m").and_then(|k| k.strip_prefix('k')) {
            if row < "4" { "N" } else { "N·m" }
        } else if name.starts_with('k') {
            "N/m"
        } else if name.starts_with('i') {
            "kg·m²"
        } else {
            "m"
        }
    }

    /// Mounts the kernel takes k_xy or k_xz of (directly or as a principal direction) may leave
    /// the mounting plane; the other set's entries do not exempt the designed set's mounts.
    #[test]
    fn off_plane_mounts_are_those_whose_kxy_or_kxz_is_an_input() {
        use input::{Axis::*, MountSet as Set};
        static INPUTS: [KernelInput; 5] = [
            KernelInput::Stiffness {
                set: Set::Powertrain,
                mount: 1,
                row: X,
                col: Y,
            },
            KernelInput::PrincipalDirection {
                set: Set::Powertrain,
                mount: 3,
                row: X,
                col: Z,
                principal: Y,
            },
            KernelInput::Stiffness {
                set: Set::Powertrain,
                mount: 0,
                row: Y,
                col: Z,
            },
            KernelInput::Stiffness {
                set: Set::Frame,
                mount: 2,
                row: X,
                col: Y,
            },
            KernelInput::Stiffness {
                set: Set::Powertrain,
                mount: 2,
                row: Y,
                col: Y,
            },
        ];
        let plan = KernelPlan::new(&INPUTS, Problem::ConditionI);
        let taken: Vec<usize> = (0..5).filter(|m| plan.takes_off_plane(*m)).collect();
        assert_eq!(taken, [1, 3]);
        // The same inputs for a frame kernel: only frame mount 3's k_xy counts.
        let plan = KernelPlan::new(&INPUTS, Problem::Frame);
        let taken: Vec<usize> = (0..5).filter(|m| plan.takes_off_plane(*m)).collect();
        assert_eq!(taken, [2]);
    }
}
