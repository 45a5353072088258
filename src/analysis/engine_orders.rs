//! Engine-order excitation: the harmonics of the gas and inertia torque of a reciprocating
//! engine, applied as torque about the crankshaft axis.
//!
//! The model's crankshaft axis is the driveline x' (Section 3.1 applies T_x' there), so each
//! harmonic is the unit-torque response of `frf` scaled by its amplitude, at the harmonic's
//! frequency. The torque amplitudes are inputs: they depend on the combustion, which is
//! outside this model. Each harmonic is answered by the coupled 12-DOF model and by the grounded
//! powertrain model of industrial practice (the frame held still, Courteille Eq. 16), so the
//! error of the latter can be read at the frequencies the engine actually excites.

use nalgebra::Vector6;

use crate::analysis::coupling::{PartitionedDynamicStiffness, relative};
use crate::analysis::frf::{self, Complex64, dynamic_stiffness};
use crate::assembly::Assembled;
use crate::design_file::plausible::short;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EngineError {
    #[error("cylinders: must be at least 1")]
    Cylinders,
    #[error("strokes: must be 2 or 4, got {0}")]
    Strokes(u32),
    #[error("rpm: must be positive and finite, got {}", short(*.0))]
    Rpm(f64),
    #[error("points: a run-up needs at least 2 points, got {0}")]
    Points(usize),
    #[error("harmonics[{index}].multiple: must be positive and finite, got {}", short(*.value))]
    Multiple { index: usize, value: f64 },
    #[error("harmonics[{index}].torque_n_m: must be finite, got {}", short(*.value))]
    Torque { index: usize, value: f64 },
}

/// A reciprocating engine with evenly spaced firing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Engine {
    cylinders: u32,
    strokes: u32,
}

impl Engine {
    pub fn new(cylinders: u32, strokes: u32) -> Result<Self, EngineError> {
        if cylinders == 0 {
            return Err(EngineError::Cylinders);
        }
        if strokes != 2 && strokes != 4 {
            return Err(EngineError::Strokes(strokes));
        }
        Ok(Self { cylinders, strokes })
    }

    pub fn cylinders(&self) -> u32 {
        self.cylinders
    }

    pub fn strokes(&self) -> u32 {
        self.strokes
    }

    /// Firings per crankshaft revolution, the firing order: a cylinder fires once every
    /// strokes/2 revolutions.
    pub fn firing_order(&self) -> f64 {
        2.0 * f64::from(self.cylinders) / f64::from(self.strokes)
    }

    pub fn firing_frequency_hz(&self, rpm: f64) -> f64 {
        rpm / 60.0 * self.firing_order()
    }
}

/// One harmonic of the engine torque: `multiple` of the firing frequency (1 = firing order,
/// 0.5 for a half order) with torque amplitude `torque_n_m`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrderHarmonic {
    pub multiple: f64,
    pub torque_n_m: f64,
}

/// The powertrain response (Γ_TRA, m and rad) to one harmonic at one speed. An unbounded
/// response (only possible without damping) has every entry infinite.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderResponse {
    pub harmonic: OrderHarmonic,
    pub frequency_hz: f64,
    /// q_g1 of the coupled powertrain–frame model (direct solve of Eq. 15a).
    pub q_g1: Vector6<Complex64>,
    /// q0_e = Z_ee⁻¹ F_e: the powertrain on a rigid, motionless frame (Courteille Eq. 16).
    pub q_g1_grounded: Vector6<Complex64>,
}

impl OrderResponse {
    /// ‖q_g1 − q0_e‖ / ‖q_g1‖: the relative error of the grounded model at this harmonic, the
    /// measure of [`crate::analysis::coupling::CouplingPoint::grounded_model_error`].
    pub fn grounded_model_error(&self) -> f64 {
        relative((self.q_g1 - self.q_g1_grounded).norm(), self.q_g1.norm())
    }
}

/// Responses at a steady speed, e.g. idle: one per harmonic.
pub fn steady_speed(
    a: &Assembled,
    engine: &Engine,
    rpm: f64,
    harmonics: &[OrderHarmonic],
) -> Result<Vec<OrderResponse>, EngineError> {
    check_rpm(rpm)?;
    check_harmonics(harmonics)?;
    Ok(responses(a, engine, rpm, harmonics))
}

/// Responses at one speed of a run-up.
#[derive(Debug, Clone, PartialEq)]
pub struct RunUpPoint {
    pub rpm: f64,
    pub orders: Vec<OrderResponse>,
}

/// Responses over `points` evenly spaced speeds from `rpm_start` to `rpm_end`.
pub fn run_up(
    a: &Assembled,
    engine: &Engine,
    rpm_start: f64,
    rpm_end: f64,
    points: usize,
    harmonics: &[OrderHarmonic],
) -> Result<Vec<RunUpPoint>, EngineError> {
    check_rpm(rpm_start)?;
    check_rpm(rpm_end)?;
    if points < 2 {
        return Err(EngineError::Points(points));
    }
    check_harmonics(harmonics)?;
    let step = (rpm_end - rpm_start) / (points - 1) as f64;
    Ok((0..points)
        .map(|i| {
            let rpm = rpm_start + step * i as f64;
            RunUpPoint {
                rpm,
                orders: responses(a, engine, rpm, harmonics),
            }
        })
        .collect())
}

fn responses(
    a: &Assembled,
    engine: &Engine,
    rpm: f64,
    harmonics: &[OrderHarmonic],
) -> Vec<OrderResponse> {
    harmonics
        .iter()
        .map(|harmonic| {
            let frequency_hz = harmonic.multiple * engine.firing_frequency_hz(rpm);
            let spectrum = frf::direct_at(a, harmonic.torque_n_m, vec![frequency_hz]);
            OrderResponse {
                harmonic: *harmonic,
                frequency_hz,
                q_g1: spectrum.q_g1[0],
                q_g1_grounded: grounded(a, harmonic.torque_n_m, frequency_hz),
            }
        })
        .collect()
}

fn grounded(a: &Assembled, torque_n_m: f64, frequency_hz: f64) -> Vector6<Complex64> {
    let omega = std::f64::consts::TAU * frequency_hz;
    let z = PartitionedDynamicStiffness::new(&dynamic_stiffness(a, omega));
    let force = frf::driveline_torque(a, torque_n_m).map(|f| Complex64::new(f, 0.0));
    let f_e: Vector6<Complex64> = force.fixed_rows::<6>(0).into_owned();
    z.z_ee
        .lu()
        .solve(&f_e)
        .filter(|q| q.iter().all(|x| x.re.is_finite() && x.im.is_finite()))
        .unwrap_or_else(|| Vector6::repeat(Complex64::new(f64::INFINITY, 0.0)))
}

fn check_rpm(rpm: f64) -> Result<(), EngineError> {
    if rpm.is_finite() && rpm > 0.0 {
        Ok(())
    } else {
        Err(EngineError::Rpm(rpm))
    }
}

fn check_harmonics(harmonics: &[OrderHarmonic]) -> Result<(), EngineError> {
    for (index, h) in harmonics.iter().enumerate() {
        if !(h.multiple.is_finite() && h.multiple > 0.0) {
            return Err(EngineError::Multiple {
                index,
                value: h.multiple,
            });
        }
        if !h.torque_n_m.is_finite() {
            return Err(EngineError::Torque {
                index,
                value: h.torque_n_m,
            });
        }
    }
    Ok(())
}
