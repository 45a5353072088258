//! Harmonic response of the powertrain to a torque about the driveline (Eq. 15a with
//! F'_g1 = {0 0 0 T_x' 0 0}ᵀ), by a direct complex solve and by modal superposition.
//!
//! The two paths share only the assembled matrices, so their agreement checks the modal analysis.

use nalgebra::{Matrix6, SMatrix, SVector, Vector6};
pub use num_complex::Complex64;

use crate::analysis::modal;
use crate::assembly::Assembled;

pub type ComplexMatrix12 = SMatrix<Complex64, 12, 12>;
pub type ComplexVector12 = SVector<Complex64, 12>;

/// The excitation and the frequency grid (defaults from ARCHITECTURE.md, Conventions).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrfSettings {
    /// Amplitude of the harmonic torque about the inertial x' axis.
    pub torque_n_m: f64,
    pub f_start_hz: f64,
    pub f_end_hz: f64,
    /// Number of grid points, both ends included.
    pub points: usize,
}

impl Default for FrfSettings {
    fn default() -> Self {
        Self {
            torque_n_m: 1.0,
            f_start_hz: 0.0,
            f_end_hz: 70.0,
            points: 701,
        }
    }
}

impl FrfSettings {
    /// The evenly spaced grid from `f_start_hz` to `f_end_hz`.
    pub fn frequencies_hz(&self) -> Vec<f64> {
        match self.points {
            0 => Vec::new(),
            1 => vec![self.f_start_hz],
            n => {
                let step = (self.f_end_hz - self.f_start_hz) / (n - 1) as f64;
                (0..n).map(|i| self.f_start_hz + step * i as f64).collect()
            }
        }
    }
}

/// Powertrain displacement amplitudes q_g1 = {ε, θ} in Γ_TRA (m, rad), one per frequency.
///
/// Where the response is unbounded (a rigid-body mode driven at 0 Hz, e.g. a frame that is not
/// fully restrained) every entry is infinite; no entry is ever NaN.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    pub frequency_hz: Vec<f64>,
    pub q_g1: Vec<Vector6<Complex64>>,
}

/// The components of q_g1, as the spectrum's columns name them.
pub use crate::assembly::DOF_NAMES;

/// An amplitude of component `dof` of q_g1 (m or rad) in dB re 1 mm for ε, dB re 1 deg for θ,
/// as plotted in the paper's Figs. 4, 5, 8. A zero amplitude gives −∞.
pub fn magnitude_db(dof: usize, amplitude: f64) -> f64 {
    const MM_PER_M: f64 = 1e3;
    let scale = if dof < 3 {
        MM_PER_M
    } else {
        180.0 / std::f64::consts::PI
    };
    20.0 * (amplitude * scale).log10()
}

/// The largest magnitude of component `dof` over a spectrum's grid (NaN ignored): its index
/// and its value, `None` for an empty grid.
pub fn peak(magnitude_db: &[[f64; 6]], dof: usize) -> Option<(usize, f64)> {
    magnitude_db
        .iter()
        .map(|m| m[dof])
        .enumerate()
        .filter(|(_, v)| !v.is_nan())
        .max_by(|a, b| a.1.total_cmp(&b.1))
}

impl Spectrum {
    /// |q_g1| per component in dB ([`magnitude_db`]), one row per frequency.
    pub fn magnitude_db(&self) -> Vec<[f64; 6]> {
        self.q_g1
            .iter()
            .map(|q| std::array::from_fn(|j| magnitude_db(j, q[j].norm())))
            .collect()
    }
}

/// F = {Π' F'_g1, 0}: the torque T about x' on the powertrain, written in Γ_TRA (Eq. 15a).
pub fn driveline_torque(a: &Assembled, torque_n_m: f64) -> SVector<f64, 12> {
    let torque_tra = a.tra.rotation.matrix().column(0) * torque_n_m;
    let mut f = SVector::<f64, 12>::zeros();
    f.fixed_rows_mut::<3>(3).copy_from(&torque_tra);
    f
}

/// Z(ω) = K(1 + iη) − ω² M + iω C, the dynamic stiffness of Eq. (15a) at circular frequency ω.
pub fn dynamic_stiffness(a: &Assembled, omega_rad_per_s: f64) -> ComplexMatrix12 {
    let eta = a.loss_factor.unwrap_or(0.0);
    let w = omega_rad_per_s;
    a.k.zip_zip_map(&a.m, &a.c, |k, m, c| {
        Complex64::new(k - w * w * m, eta * k + w * c)
    })
}

/// Solves Z(ω) q = F at every frequency of the grid.
pub fn direct(a: &Assembled, s: &FrfSettings) -> Spectrum {
    direct_at(a, s.torque_n_m, s.frequencies_hz())
}

/// Solves Z(ω) q = F at the given frequencies (any order, any spacing).
pub fn direct_at(a: &Assembled, torque_n_m: f64, frequency_hz: Vec<f64>) -> Spectrum {
    let force = driveline_torque(a, torque_n_m).map(|f| Complex64::new(f, 0.0));
    spectrum(frequency_hz, |omega| {
        dynamic_stiffness(a, omega).lu().solve(&force)
    })
}

/// q = Φ p with (Λ(1 + iη) − ω² I + iω ΦᵀCΦ) p = ΦᵀF, Φ the mass-normalised undamped modes.
///
/// Exact, not an approximation: the 12 modes span every DOF. With Rayleigh damping alone
/// (C = μ1 M + μ2 K) ΦᵀCΦ is diagonal and the sum runs mode by mode,
/// q = Σ_r φ_r φ_rᵀ F / (λ_r(1 + iη) − ω² + iω c_r). The discrete dampers of a wheel suspension
/// couple the modes, so then the 12×12 modal system is solved in full; at ω = 0 damping drops
/// out and the mode-by-mode sum is exact again.
pub fn modal_superposition(a: &Assembled, s: &FrfSettings) -> Spectrum {
    let force = driveline_torque(a, s.torque_n_m);
    let eta = a.loss_factor.unwrap_or(0.0);
    let modes = modal::coupled(a).modes;
    let phi = SMatrix::<f64, 12, 12>::from_fn(|i, r| modes[r].shape[i]);
    let lambda = SVector::<f64, 12>::from_fn(|r, _| modes[r].eigenvalue_rad2_per_s2);
    let modal_force = phi.transpose() * force;
    let modal_damping = phi.transpose() * a.c * phi;
    // A mode whose φᵀF is round-off: at 0 Hz it must be left out, not divided 0/0 into NaN.
    let undriven = |r: usize| modal_force[r].abs() <= 1e-12 * phi.column(r).norm() * force.norm();
    let proportional = a.c_g2_s == Matrix6::zeros();
    let to_complex = |x: f64| Complex64::new(x, 0.0);
    spectrum(s.frequencies_hz(), |omega| {
        if proportional || omega == 0.0 {
            let mut p = ComplexVector12::zeros();
            for r in 0..12 {
                let d = Complex64::new(
                    lambda[r] - omega * omega,
                    lambda[r] * eta + omega * modal_damping[(r, r)],
                );
                if d == Complex64::new(0.0, 0.0) {
                    // A rigid-body mode at 0 Hz: unbounded if the torque drives it, else absent.
                    if undriven(r) {
                        continue;
                    }
                    return None;
                }
                p[r] = to_complex(modal_force[r]) / d;
            }
            Some(phi.map(to_complex) * p)
        } else {
            let z_modal = ComplexMatrix12::from_fn(|r, c| {
                let stiffness = if r == c {
                    Complex64::new(lambda[r] - omega * omega, lambda[r] * eta)
                } else {
                    Complex64::new(0.0, 0.0)
                };
                stiffness + Complex64::new(0.0, omega * modal_damping[(r, c)])
            });
            let p = z_modal.lu().solve(&modal_force.map(to_complex))?;
            Some(phi.map(to_complex) * p)
        }
    })
}

/// Evaluates `response(ω)` on the grid, keeping q_g1; `None` or a non-finite entry marks an
/// unbounded response.
fn spectrum(frequency_hz: Vec<f64>, response: impl Fn(f64) -> Option<ComplexVector12>) -> Spectrum {
    let q_g1 = frequency_hz
        .iter()
        .map(|f| {
            let omega = std::f64::consts::TAU * f;
            match response(omega) {
                Some(q) if q.iter().all(|x| x.re.is_finite() && x.im.is_finite()) => {
                    q.fixed_rows::<6>(0).into_owned()
                }
                _ => Vector6::repeat(Complex64::new(f64::INFINITY, 0.0)),
            }
        })
        .collect();
    Spectrum { frequency_hz, q_g1 }
}
