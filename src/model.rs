//! The physical system of Sections 2–3 of the paper: a rigid powertrain (body g1) on N mounts on a
//! rigid frame (body g2), which sits on frame mounts to ground (or on a wheel suspension, the
//! chassis of Courteille et al. 2005). SI units throughout.
//!
//! These types say *what* the system is; `transform` says how it looks in Γ_TRA and `assembly`
//! turns it into the 12×12 matrices of Eq. (15).

use nalgebra::{Matrix3, Vector3};

mod axis;

pub use axis::Axis;

/// A rigid body: mass and rotational inertia about its centre of gravity.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidBody {
    pub mass_kg: f64,
    /// Inertia matrix M'θ in the body's inertial coordinates Γ'_gj, laid out as Eq. (2b):
    /// `[[Ix, -Ixy, -Ixz], [-Ixy, Iy, -Iyz], [-Ixz, -Iyz, Iz]]` (products of inertia enter negated).
    pub inertia_kg_m2: Matrix3<f64>,
}

impl RigidBody {
    /// Builds the Eq. (2b) matrix from moments and products of inertia.
    pub fn from_moments(mass_kg: f64, [ix, iy, iz]: [f64; 3], [ixy, ixz, iyz]: [f64; 3]) -> Self {
        #[rustfmt::skip]
        let inertia_kg_m2 = Matrix3::new(
             ix, -ixy, -ixz,
            -ixy,  iy, -iyz,
            -ixz, -iyz,  iz,
        );
        Self {
            mass_kg,
            inertia_kg_m2,
        }
    }

    /// The edges of the homogeneous rectangular prism with this mass and these moments, Eq. (19):
    /// (ℓx², ℓy², ℓz²) = (6/m) [[−1, 1, 1], [1, −1, 1], [1, 1, −1]] (Ix, Iy, Iz), with the
    /// moments about the body's inertial axes Γ'. `None` when the moments fit no prism (a moment
    /// larger than the sum of the other two).
    pub fn prism_lengths_m(&self) -> Option<Vector3<f64>> {
        let i = self.inertia_kg_m2;
        let (ix, iy, iz) = (i[(0, 0)], i[(1, 1)], i[(2, 2)]);
        let scale = 6.0 / self.mass_kg;
        let squares = Vector3::new(-ix + iy + iz, ix - iy + iz, ix + iy - iz) * scale;
        squares
            .iter()
            .all(|s| *s > 0.0 && s.is_finite())
            .then(|| squares.map(f64::sqrt))
    }
}

/// The coordinate system a vector is written in. Both bodies share the powertrain's Γ_TRA.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coordinates {
    /// Γ_TRA: x along the torque roll axis of the powertrain (Eq. 3).
    Tra,
    /// Γ': the inertial axes (x' along the driveline, z' vertical).
    Inertial,
}

/// A position vector together with the coordinates it is written in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Position {
    pub coordinates: Coordinates,
    pub r_m: Vector3<f64>,
}

impl Position {
    pub fn tra(r_m: Vector3<f64>) -> Self {
        Self {
            coordinates: Coordinates::Tra,
            r_m,
        }
    }

    pub fn inertial(r_m: Vector3<f64>) -> Self {
        Self {
            coordinates: Coordinates::Inertial,
            r_m,
        }
    }
}

/// How a mount's principal axes Γ''_mi sit relative to the system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MountOrientation {
    /// Euler angles (φx, φy, φz) from Γ''_mi to Γ_TRA, Eq. (5).
    EulerTra { phi_rad: Vector3<f64> },
    /// In the mounting plane (x'' ∥ x): a rotation φx about the TRA axis only, Eq. (24).
    MountingPlane { phi_x_rad: f64 },
    /// Principal axes parallel to the inertial axes (Γ''_mi = Γ'); built from ℜ' itself.
    Inertial,
}

/// The elastic element of a mount: principal translational stiffnesses (torsional stiffness is
/// neglected, Section 3.1) and the orientation of the principal axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MountElement {
    /// Diagonal of K''_mi: (k''_x, k''_y, k''_z) in Γ''_mi.
    pub stiffness_n_per_m: Vector3<f64>,
    pub orientation: MountOrientation,
}

/// A powertrain mount (g1–g2). Its elastic centre may be located from the powertrain, from the
/// frame, or from both; the compatibility condition (20), r_g2,mi = r_g1,mi − r_g1,g2, supplies
/// the missing one. Giving both reproduces the (possibly unrealisable) designs of Fig. 2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowertrainMount {
    pub element: MountElement,
    /// r_g1,mi: from the powertrain c.g. to the mount's elastic centre.
    pub from_powertrain: Option<Position>,
    /// r_g2,mi: from the frame c.g. to the mount's elastic centre.
    pub from_frame: Option<Position>,
}

/// A frame mount (g2–ground), located from the frame c.g. (r_g2,bi).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameMount {
    pub element: MountElement,
    pub from_frame: Position,
}

/// A wheel suspension (frame–ground): a spring and a viscous damper in parallel along each
/// inertial axis, at a point located from the frame c.g. (Courteille et al. 2005, Eq. 9).
/// A zero component leaves that direction unrestrained, e.g. a vertical-only wheel spring.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelSuspension {
    /// (k_x', k_y', k_z') along the inertial axes Γ' (z' vertical).
    pub stiffness_n_per_m: Vector3<f64>,
    /// (c_x', c_y', c_z') along the inertial axes Γ'. Unlike the Rayleigh damping of Eq. (15a)
    /// these dampers are discrete, so they make the damping non-proportional.
    pub damping_n_s_per_m: Vector3<f64>,
    /// r_g2,sk: from the frame c.g. to the wheel's spring point.
    pub from_frame: Position,
}

/// Which horizontal-ish vector completes the TRA frame (ARCHITECTURE.md, Conventions).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum YAxisChoice {
    /// ŷ = normalise(ẑ' × x̂): ŷ stays horizontal. The paper's convention.
    #[default]
    Horizontal,
    /// The minimal rotation taking x' onto x̂ carries y' to ŷ.
    MinimalRotation,
}

/// Damping of Eq. (15): C = μ1 M + μ2 K, optionally with structural damping (1 + iη) K.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Damping {
    /// μ1 in 1/s.
    pub mu1_per_s: f64,
    /// μ2 in s.
    pub mu2_s: f64,
    /// Structural loss factor η (dimensionless); `None` for viscous damping only.
    pub loss_factor: Option<f64>,
}

impl Default for Damping {
    fn default() -> Self {
        Self {
            mu1_per_s: 1e-3,
            mu2_s: 1e-3,
            loss_factor: None,
        }
    }
}

/// The coupled powertrain–frame system of Fig. 1(a).
#[derive(Debug, Clone, PartialEq)]
pub struct System {
    pub powertrain: RigidBody,
    pub frame: RigidBody,
    pub powertrain_mounts: Vec<PowertrainMount>,
    pub frame_mounts: Vec<FrameMount>,
    /// Wheel suspensions holding the frame, instead of or besides the frame mounts.
    pub suspension: Vec<WheelSuspension>,
    /// r_g1,g2: from the powertrain c.g. to the frame c.g. (Eq. 20).
    pub r_g1_g2: Position,
    pub y_axis: YAxisChoice,
    pub damping: Damping,
}
