//! Principal stiffnesses as unknowns: K_mi = ℜ K''_mi ℜᵀ (Eq. 5) is linear in k''_x, k''_y, k''_z,
//! K_mi = Σ_a k''_a P_a with P_a = ℜ e_a e_aᵀ ℜᵀ, so a mount with a solved principal stiffness
//! has its six entries of K_mi replaced by that sum; its orientation (the P_a) stays an input.

use symbolica::prelude::*;

use crate::closed_form::Equation;
use crate::problem::Plane;
use crate::symbols::{
    Axis, MountSet, STIFFNESS_ENTRIES, principal_direction_name, principal_name, stiffness_name,
    var,
};

/// The mount (set, 1-based index) of a principal-stiffness name `kx_m2`, if it is one.
pub fn principal_mount(name: &str, set: MountSet, mounts: usize) -> Option<usize> {
    (1..=mounts).find(|&i| Axis::ALL.iter().any(|&a| principal_name(a, set, i) == name))
}

/// Whether `name` (`kx_m2`, `kz_b1`) is a principal stiffness.
pub fn is_principal(name: &str) -> bool {
    let mut c = name.chars();
    matches!(
        (c.next(), c.next(), c.next(), c.next()),
        (Some('k'), Some('x' | 'y' | 'z'), Some('_'), Some('m' | 'b'))
    ) && c.as_str().parse::<usize>().is_ok()
}

/// Entry `entry` of P_a. In the mounting plane (x'' ∥ x, Eq. 24) P_x = e_x e_xᵀ and P_y, P_z
/// live in the (y, z) block; otherwise every entry is an input.
fn direction(entry: &str, axis: Axis, set: MountSet, index: usize, plane: Plane) -> Atom {
    if plane == Plane::Mounting {
        let x_entry = entry == "kxx";
        let in_x_block = matches!(entry, "kxx" | "kxy" | "kxz");
        match axis {
            Axis::X => return Atom::num(i64::from(x_entry)),
            _ if in_x_block => return Atom::num(0),
            _ => {}
        }
    }
    var(&principal_direction_name(entry, axis, set, index))
}

/// The equations with K_mi of mount `index` written in its principal stiffnesses.
pub fn in_principal_stiffness(
    equations: &[Equation],
    set: MountSet,
    index: usize,
    plane: Plane,
) -> Vec<Equation> {
    equations
        .iter()
        .map(|eq| {
            let residual = STIFFNESS_ENTRIES
                .iter()
                .fold(eq.residual.clone(), |acc, entry| {
                    let sum = Axis::ALL.iter().fold(Atom::num(0), |s, &a| {
                        s + var(&principal_name(a, set, index))
                            * direction(entry, a, set, index, plane)
                    });
                    acc.replace(var(&stiffness_name(entry, set, index)))
                        .with(sum)
                })
                .expand();
            Equation {
                label: eq.label.clone(),
                residual,
            }
        })
        .collect()
}
