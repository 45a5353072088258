//! Γ_TRA, the coordinates of the torque roll axis (Eqs. 3–4), and the transformations into it.
//!
//! Everything downstream (assembly, analysis, design) works in Γ_TRA; this module is the only place
//! that knows how Γ_TRA sits in the inertial axes Γ'.

use nalgebra::{Matrix3, Matrix6, Rotation3, Vector3};

use crate::model::{Coordinates, Position, YAxisChoice};

/// The rotation ℜ' of Eq. (4) between Γ' and Γ_TRA.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraFrame {
    /// ℜ': rows x̂, ŷ, ẑ written in Γ', so that a vector transforms as r = ℜ' r'; a proper
    /// rotation by construction (orthonormal rows, ẑ = x̂ × ŷ).
    pub rotation: Rotation3<f64>,
}

impl TraFrame {
    /// Builds Γ_TRA for a body with inertia M'θ (Eq. 2b layout, in Γ').
    ///
    /// x̂ is the TRA direction of Eq. (3): the first column of (M'θ)⁻¹, normalised, pointing along
    /// +x'. ŷ follows `y_axis` (ARCHITECTURE.md, Conventions) and ẑ = x̂ × ŷ.
    ///
    /// The first column of (M'θ)⁻¹ is taken from the adjugate, (row 2) × (row 3) of the symmetric
    /// M'θ: it is proportional to the inverse's column without forming the inverse, so an
    /// ill-conditioned inertia cannot blow it up. `M'θ` must be positive definite (a validated
    /// `System`); for a degenerate matrix the axis falls back to x' instead of producing NaN.
    pub fn from_inertia(inertia_kg_m2: &Matrix3<f64>, y_axis: YAxisChoice) -> TraFrame {
        let row = |i: usize| -> Vector3<f64> { inertia_kg_m2.row(i).transpose() };
        let x_hat = oriented_unit(row(1).cross(&row(2)), Vector3::x());
        let (y_hat, z_hat) = match y_axis {
            YAxisChoice::Horizontal => horizontal_y(&x_hat),
            YAxisChoice::MinimalRotation => minimal_rotation_y(&x_hat),
        };
        TraFrame {
            rotation: Rotation3::from_matrix_unchecked(Matrix3::from_rows(&[
                x_hat.transpose(),
                y_hat.transpose(),
                z_hat.transpose(),
            ])),
        }
    }

    /// x̂, the TRA direction, written in Γ'.
    pub fn tra_axis_inertial(&self) -> Vector3<f64> {
        self.rotation.matrix().row(0).transpose()
    }

    /// r = ℜ' r'.
    pub fn vector_to_tra(&self, v_inertial: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * v_inertial
    }

    /// r' = ℜ'ᵀ r (ℜ' is orthonormal).
    pub fn vector_to_inertial(&self, v_tra: &Vector3<f64>) -> Vector3<f64> {
        self.rotation.transpose() * v_tra
    }

    /// The position vector written in Γ_TRA, whichever coordinates it was given in.
    pub fn position_in_tra(&self, p: &Position) -> Vector3<f64> {
        match p.coordinates {
            Coordinates::Tra => p.r_m,
            Coordinates::Inertial => self.vector_to_tra(&p.r_m),
        }
    }

    /// Mθ = ℜ' M'θ ℜ'ᵀ, the rotational block of M = Π' M' Π'ᵀ (Section 3.1).
    pub fn inertia_to_tra(&self, inertia_inertial: &Matrix3<f64>) -> Matrix3<f64> {
        self.rotation * inertia_inertial * self.rotation.transpose()
    }

    /// Π' = diag(ℜ', ℜ'), acting on a generalized vector {ε, θ} or force {F, T}.
    pub fn pi(&self) -> Matrix6<f64> {
        let mut pi = Matrix6::zeros();
        pi.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(self.rotation.matrix());
        pi.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(self.rotation.matrix());
        pi
    }
}

/// Normalises `v` and turns it to the side of `reference`; `fallback` when `v` has no direction.
fn oriented_unit(v: Vector3<f64>, reference: Vector3<f64>) -> Vector3<f64> {
    match v.try_normalize(f64::EPSILON) {
        Some(u) if u.dot(&reference) < 0.0 => -u,
        Some(u) => u,
        None => reference,
    }
}

/// ŷ = normalise(ẑ' × x̂): ŷ has no vertical component, so "y" stays a lateral direction.
fn horizontal_y(x_hat: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    match Vector3::z().cross(x_hat).try_normalize(f64::EPSILON) {
        Some(y_hat) => (y_hat, x_hat.cross(&y_hat)),
        // A vertical TRA has no horizontal normal direction that is distinguished; the minimal
        // rotation still gives a well-defined right-handed frame.
        None => minimal_rotation_y(x_hat),
    }
}

/// The rotation about x' × x̂ that takes x' onto x̂ carries y' and z' to ŷ and ẑ.
fn minimal_rotation_y(x_hat: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let x_prime = Vector3::x();
    let axis = x_prime.cross(x_hat);
    let sin = axis.norm();
    let cos = x_prime.dot(x_hat);
    let rotate = |v: Vector3<f64>| -> Vector3<f64> {
        if sin <= f64::EPSILON {
            // x̂ = x' (x̂ is oriented along +x'): no rotation.
            return v;
        }
        let n = axis / sin;
        // Rodrigues' formula.
        v * cos + n.cross(&v) * sin + n * n.dot(&v) * (1.0 - cos)
    };
    (rotate(Vector3::y()), rotate(Vector3::z()))
}
