//! A grid that includes 0 Hz needs a design without rigid-body modes: with one, K is singular and
//! the static response is not unique, so a direct solve there would return round-off, not physics.

use crate::analysis::frf::FrfSettings;
use crate::analysis::modal;
use crate::assembly::Assembled;

/// A grid from 0 Hz on a design that moves freely.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "the design has {rigid_body_modes} rigid-body mode(s) ({free_motion}), so its response at \
     0 Hz is not defined; start the grid above 0 Hz"
)]
pub struct UndefinedAtZeroHz {
    pub rigid_body_modes: usize,
    /// Which body is not held along which DOF, e.g. "the frame is not held in g2.eps_z".
    pub free_motion: String,
}

/// Refuses a grid that starts at 0 Hz when the design has rigid-body modes.
pub fn check_grid(a: &Assembled, settings: &FrfSettings) -> Result<(), UndefinedAtZeroHz> {
    if settings.f_start_hz > 0.0 {
        return Ok(());
    }
    let modes = modal::coupled(a);
    match modes.rigid_body_modes() {
        0 => Ok(()),
        rigid_body_modes => Err(UndefinedAtZeroHz {
            rigid_body_modes,
            free_motion: free_motion(&modes),
        }),
    }
}

/// Which body moves freely, and along which of its DOF, from the rigid-body mode shapes. Their
/// kinetic energy shares summed over all rigid-body modes are those of the M-orthogonal
/// projector onto the null space of K, so they do not depend on how a repeated zero eigenvalue
/// picked its basis.
fn free_motion(modes: &modal::ModalAnalysis) -> String {
    let rigid: Vec<&modal::Mode> = modes.modes[..modes.rigid_body_modes()].iter().collect();
    let share = |dof: usize| rigid.iter().map(|m| m.energy_percent[dof]).sum::<f64>();
    let total: f64 = (0..modes.dof_labels.len()).map(share).sum();
    let bodies = [
        ("the powertrain is", 0..6),
        ("the frame is", 6..modes.dof_labels.len()),
    ];
    let parts: Vec<String> = bodies
        .into_iter()
        .filter_map(|(body, dofs)| {
            let free: Vec<&str> = dofs
                .filter(|&j| share(j) > 0.05 * total)
                .map(|j| modes.dof_labels[j])
                .collect();
            (!free.is_empty()).then(|| format!("{body} not held in {}", free.join(", ")))
        })
        .collect();
    parts.join("; ")
}
