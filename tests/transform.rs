//! Γ_TRA (Eqs. 3–4): ℜ' is a proper rotation whose first row is the torque roll axis.

use crate::common;

use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use rollaxis::model::{Position, YAxisChoice};
use rollaxis::transform::TraFrame;

const CHOICES: [YAxisChoice; 2] = [YAxisChoice::Horizontal, YAxisChoice::MinimalRotation];

fn table1_inertia() -> Matrix3<f64> {
    common::table1_like().powertrain.inertia_kg_m2
}

fn assert_proper_rotation(r: &Matrix3<f64>) {
    assert!(
        (r * r.transpose() - Matrix3::identity()).amax() < 1e-14,
        "not orthonormal: {r}"
    );
    assert!(
        (r.determinant() - 1.0).abs() < 1e-14,
        "det = {}",
        r.determinant()
    );
}

/// Eq. (3): x̂ is the first column of (M'θ)⁻¹, formed here by an explicit inverse.
fn assert_tra_axis(inertia: &Matrix3<f64>, tra: &TraFrame) {
    let Some(inverse) = inertia.try_inverse() else {
        panic!("test inertia must be invertible");
    };
    let column: Vector3<f64> = inverse.column(0).into_owned();
    let x_hat = tra.tra_axis_inertial();
    assert!(
        x_hat.cross(&column.normalize()).norm() < 1e-12,
        "x̂ = {x_hat}, column = {column}"
    );
    assert!(x_hat.x > 0.0, "x̂ must point along +x'");
}

#[test]
fn table1_frame_is_a_rotation_onto_the_tra() {
    for choice in CHOICES {
        let tra = TraFrame::from_inertia(&table1_inertia(), choice);
        assert_proper_rotation(tra.rotation.matrix());
        assert_tra_axis(&table1_inertia(), &tra);
    }
}

#[test]
fn default_y_axis_is_horizontal() {
    let tra = TraFrame::from_inertia(&table1_inertia(), YAxisChoice::default());
    let y_hat = tra.rotation.matrix().row(1);
    assert_eq!(YAxisChoice::default(), YAxisChoice::Horizontal);
    assert!(
        y_hat[2].abs() < 1e-15,
        "ŷ has a vertical component {}",
        y_hat[2]
    );
    // ŷ points to +y' side: the frame stays close to Γ'.
    assert!(y_hat[1] > 0.0);
}

#[test]
fn minimal_rotation_turns_about_the_common_normal() {
    let tra = TraFrame::from_inertia(&table1_inertia(), YAxisChoice::MinimalRotation);
    let axis = Vector3::x().cross(&tra.tra_axis_inertial());
    // The rotation Γ' → Γ_TRA written in Γ' is ℜ'ᵀ; its axis is left in place.
    assert!((tra.rotation.transpose() * axis - axis).norm() < 1e-15);
}

/// The defining property of the TRA: a torque about x' on the free body spins it about x̂ only.
/// Checked in Γ_TRA, through the transformed inertia rather than through Eq. (3).
#[test]
fn torque_about_driveline_accelerates_about_x_hat_only() {
    for choice in CHOICES {
        let tra = TraFrame::from_inertia(&table1_inertia(), choice);
        let inertia_tra = tra.inertia_to_tra(&table1_inertia());
        let torque_tra = tra.vector_to_tra(&Vector3::x());
        let Some(alpha) = inertia_tra.lu().solve(&torque_tra) else {
            panic!("inertia in Γ_TRA must be invertible");
        };
        assert!(alpha.y.abs() < 1e-13 * alpha.x.abs() && alpha.z.abs() < 1e-13 * alpha.x.abs());
    }
}

#[test]
fn diagonal_inertia_gives_the_inertial_axes() {
    let inertia = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0));
    for choice in CHOICES {
        let tra = TraFrame::from_inertia(&inertia, choice);
        assert!((tra.rotation.matrix() - Matrix3::identity()).amax() < 1e-15);
    }
}

#[test]
fn pi_is_block_rotation_and_positions_round_trip() {
    let tra = TraFrame::from_inertia(&table1_inertia(), YAxisChoice::Horizontal);
    let pi = tra.pi();
    assert!((pi * pi.transpose() - nalgebra::Matrix6::identity()).amax() < 1e-14);
    assert_eq!(
        pi.fixed_view::<3, 3>(0, 0).into_owned(),
        *tra.rotation.matrix()
    );
    assert_eq!(
        pi.fixed_view::<3, 3>(3, 3).into_owned(),
        *tra.rotation.matrix()
    );
    assert_eq!(pi.fixed_view::<3, 3>(0, 3).amax(), 0.0);
    let r_inertial = common::mm(-316.0, -197.0, -282.0);
    let r_tra = tra.position_in_tra(&Position::inertial(r_inertial));
    assert!((tra.vector_to_inertial(&r_tra) - r_inertial).norm() < 1e-15);
    assert_eq!(tra.position_in_tra(&Position::tra(r_tra)), r_tra);
    assert!((r_tra.norm() - r_inertial.norm()).abs() < 1e-15);
}

proptest! {
    #[test]
    fn random_inertias_give_proper_tra_frames(
        edges in (0.1..1.5f64, 0.1..1.5f64, 0.1..1.5f64),
        axis_angle in (-3.0..3.0f64, -3.0..3.0f64, -3.0..3.0f64),
        mass in 10.0..300.0f64,
    ) {
        let body = common::box_body(
            mass,
            Vector3::new(edges.0, edges.1, edges.2),
            nalgebra::Rotation3::new(Vector3::new(axis_angle.0, axis_angle.1, axis_angle.2)),
        );
        for choice in CHOICES {
            let tra = TraFrame::from_inertia(&body.inertia_kg_m2, choice);
            assert_proper_rotation(tra.rotation.matrix());
            assert_tra_axis(&body.inertia_kg_m2, &tra);
        }
        let horizontal = TraFrame::from_inertia(&body.inertia_kg_m2, YAxisChoice::Horizontal);
        prop_assert!(horizontal.rotation[(1, 2)].abs() < 1e-14);
    }
}
