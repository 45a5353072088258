//! The block formulas of Eqs. (6)–(15) against independent physics: strain energy from the mount
//! deformations, rigid-body motions, and the mount rotation of Eq. (5).

use crate::common;

use nalgebra::{Matrix3, SMatrix, SVector, SymmetricEigen, Vector3};
use proptest::prelude::*;
use rollaxis::assembly::{
    Assembled, AssemblyError, assemble, mount_stiffness_tra, skew, try_assemble,
};
use rollaxis::model::{MountElement, MountOrientation, System, YAxisChoice};
use rollaxis::transform::TraFrame;

fn eigenvalues_12(a: &SMatrix<f64, 12, 12>) -> Vec<f64> {
    let mut values: Vec<f64> = SymmetricEigen::new(*a)
        .eigenvalues
        .iter()
        .copied()
        .collect();
    values.sort_by(f64::total_cmp);
    values
}

/// ½ Σ Δuᵀ K_mi Δu over all mounts, with the deformation Δu of each mount taken from the rigid
/// motion of the two bodies as ε + θ × r (cross products, not the E matrices of Eq. 8).
fn strain_energy(a: &Assembled, q: &SVector<f64, 12>) -> f64 {
    let eps1 = q.fixed_rows::<3>(0).into_owned();
    let theta1 = q.fixed_rows::<3>(3).into_owned();
    let eps2 = q.fixed_rows::<3>(6).into_owned();
    let theta2 = q.fixed_rows::<3>(9).into_owned();
    let powertrain: f64 = a
        .mounts
        .iter()
        .map(|m| {
            let du = (eps1 + theta1.cross(&m.r_g1_m)) - (eps2 + theta2.cross(&m.r_g2_m));
            0.5 * du.dot(&(m.k_tra_n_per_m * du))
        })
        .sum();
    let frame: f64 = a
        .frame_mounts
        .iter()
        .map(|b| {
            let du = eps2 + theta2.cross(&b.r_g2_m);
            0.5 * du.dot(&(b.k_tra_n_per_m * du))
        })
        .sum();
    powertrain + frame
}

/// ½ Σ m|v|² + ½ ωᵀ M'θ ω of both bodies, in Γ' (q rotated back with ℜ'ᵀ).
fn kinetic_energy(system: &System, a: &Assembled, v: &SVector<f64, 12>) -> f64 {
    let body = |mass: f64, inertia: &Matrix3<f64>, offset: usize| {
        let velocity = a
            .tra
            .vector_to_inertial(&v.fixed_rows::<3>(offset).into_owned());
        let omega = a
            .tra
            .vector_to_inertial(&v.fixed_rows::<3>(offset + 3).into_owned());
        0.5 * mass * velocity.norm_squared() + 0.5 * omega.dot(&(inertia * omega))
    };
    body(
        system.powertrain.mass_kg,
        &system.powertrain.inertia_kg_m2,
        0,
    ) + body(system.frame.mass_kg, &system.frame.inertia_kg_m2, 6)
}

#[test]
fn skew_moves_a_point_by_theta_cross_r() {
    let r = Vector3::new(0.3, -0.2, 0.7);
    let theta = Vector3::new(-0.01, 0.02, 0.005);
    assert!((skew(&r) * theta - theta.cross(&r)).norm() < 1e-17);
    assert_eq!(skew(&r), -skew(&r).transpose());
    // Eq. (7): the moment of a force R applied at r is r × R = Eᵀ R.
    let force = Vector3::new(3.0, -1.0, 2.0);
    assert!((skew(&r).transpose() * force - r.cross(&force)).norm() < 1e-15);
}

#[test]
fn eq24_mounting_plane_matrix_equals_eq5_with_zero_phi_y_phi_z() {
    let tra = TraFrame::from_inertia(
        &common::table1_like().powertrain.inertia_kg_m2,
        YAxisChoice::Horizontal,
    );
    let k = common::n_per_mm(336.0, 336.0, 840.0);
    for phi_deg in [-90.0_f64, -45.0, -30.0, 0.0, 10.0, 30.0, 60.0, 135.0] {
        let phi = phi_deg.to_radians();
        let eq24 = mount_stiffness_tra(
            &MountElement {
                stiffness_n_per_m: k,
                orientation: MountOrientation::MountingPlane { phi_x_rad: phi },
            },
            &tra,
        );
        let eq5 = mount_stiffness_tra(
            &MountElement {
                stiffness_n_per_m: k,
                orientation: MountOrientation::EulerTra {
                    phi_rad: Vector3::new(phi, 0.0, 0.0),
                },
            },
            &tra,
        );
        assert!(
            (eq24 - eq5).amax() < 1e-9 * k.amax(),
            "φx = {phi_deg}°: {eq24} vs {eq5}"
        );
        // In the mounting plane x'' ∥ x: kxy = kxz = 0 (Section 5.1).
        assert_eq!((eq24[(0, 1)], eq24[(0, 2)]), (0.0, 0.0));
    }
}

#[test]
fn inertially_aligned_mount_is_diagonal_in_inertial_axes() {
    let tra = TraFrame::from_inertia(
        &common::table1_like().powertrain.inertia_kg_m2,
        YAxisChoice::Horizontal,
    );
    let k = common::n_per_mm(672.0, 672.0, 1680.0);
    let k_tra = mount_stiffness_tra(
        &MountElement {
            stiffness_n_per_m: k,
            orientation: MountOrientation::Inertial,
        },
        &tra,
    );
    let k_inertial = tra.rotation.transpose() * k_tra * tra.rotation;
    assert!((k_inertial - Matrix3::from_diagonal(&k)).amax() < 1e-9 * k.amax());
}

/// Eq. (5) spans the proper rotations: the angles read back from ℜ' itself (its last row and
/// first column fix φy, φx, φz) reproduce the inertially aligned mount (conventions: frame mounts).
#[test]
fn eq5_with_angles_of_the_tra_rotation_equals_the_inertially_aligned_mount() {
    for choice in [YAxisChoice::Horizontal, YAxisChoice::MinimalRotation] {
        let tra = TraFrame::from_inertia(&common::table1_like().powertrain.inertia_kg_m2, choice);
        let r = tra.rotation;
        let phi_rad = Vector3::new(
            (-r[(2, 1)]).atan2(r[(2, 2)]),
            r[(2, 0)].asin(),
            (-r[(1, 0)]).atan2(r[(0, 0)]),
        );
        let k = common::n_per_mm(672.0, 500.0, 1680.0);
        let euler = mount_stiffness_tra(
            &MountElement {
                stiffness_n_per_m: k,
                orientation: MountOrientation::EulerTra { phi_rad },
            },
            &tra,
        );
        let inertial = mount_stiffness_tra(
            &MountElement {
                stiffness_n_per_m: k,
                orientation: MountOrientation::Inertial,
            },
            &tra,
        );
        assert!(
            (euler - inertial).amax() < 1e-9 * k.amax(),
            "{euler} vs {inertial}"
        );
    }
}

#[test]
fn free_system_has_six_zero_modes_that_are_rigid_motions() {
    let mut system = common::table1_like();
    system.frame_mounts.clear();
    let a = assemble(&system);
    let values = eigenvalues_12(&a.k);
    let scale = values[11];
    assert!(
        values[..6].iter().all(|v| v.abs() < 1e-10 * scale),
        "{values:?}"
    );
    assert!(
        values[6] > 1e-3 * scale,
        "only six zero eigenvalues expected: {values:?}"
    );
    // The null space is the rigid motion of the joined bodies (Eq. 20 ties the mount ends).
    for (eps, theta) in [
        (Vector3::new(1.0, 0.0, 0.0), Vector3::zeros()),
        (Vector3::new(0.0, -0.3, 0.2), Vector3::zeros()),
        (Vector3::zeros(), Vector3::new(0.0, 0.0, 1.0)),
        (Vector3::new(0.1, 0.2, 0.3), Vector3::new(0.4, -0.5, 0.6)),
    ] {
        let q = common::rigid_motion_of_both_bodies(&a.r_g1_g2_m, &eps, &theta);
        assert!(
            (a.k * q).amax() < 1e-9 * scale * q.amax(),
            "K q = {}",
            a.k * q
        );
    }
}

#[test]
fn mount_located_from_both_bodies_consistently_changes_nothing() {
    let system = common::table1_like();
    let a = assemble(&system);
    let both = common::located_from_both_bodies(&system);
    let mut from_frame_only = both.clone();
    for mount in &mut from_frame_only.powertrain_mounts {
        mount.from_powertrain = None;
    }
    for other in [both, from_frame_only] {
        let b = assemble(&other);
        assert!((a.k - b.k).amax() < 1e-12 * a.k.amax());
    }
}

#[test]
fn unlocated_mount_is_an_error_not_a_panic() {
    let mut system = common::table1_like();
    system.powertrain_mounts[2].from_powertrain = None;
    assert_eq!(
        try_assemble(&system).err(),
        Some(AssemblyError::UnlocatedMount { index: 2 })
    );
}

#[test]
fn damping_is_rayleigh() {
    let system = common::table1_like();
    let a = assemble(&system);
    let expected = a.m * system.damping.mu1_per_s + a.k * system.damping.mu2_s;
    assert_eq!(a.c, expected);
    assert_eq!(a.loss_factor, None);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn eq24_equals_eq5_for_any_angle_and_stiffness(
        phi in -3.2..3.2f64, kx in 1e3..1e7f64, ky in 1e3..1e7f64, kz in 1e3..1e7f64,
    ) {
        let tra = TraFrame::from_inertia(&Matrix3::identity(), YAxisChoice::Horizontal);
        let k = Vector3::new(kx, ky, kz);
        let eq24 = mount_stiffness_tra(&MountElement { stiffness_n_per_m: k, orientation: MountOrientation::MountingPlane { phi_x_rad: phi } }, &tra);
        let eq5 = mount_stiffness_tra(&MountElement { stiffness_n_per_m: k, orientation: MountOrientation::EulerTra { phi_rad: Vector3::new(phi, 0.0, 0.0) } }, &tra);
        prop_assert!((eq24 - eq5).amax() < 1e-9 * k.amax());
    }

    #[test]
    fn mount_rotation_keeps_principal_stiffnesses(system in common::random_system(false)) {
        let a = assemble(&system);
        for (given, resolved) in system.powertrain_mounts.iter().zip(&a.mounts) {
            let k = resolved.k_tra_n_per_m;
            let mut principal: Vec<f64> = SymmetricEigen::new(k).eigenvalues.iter().copied().collect();
            principal.sort_by(f64::total_cmp);
            let mut expected: Vec<f64> = given.element.stiffness_n_per_m.iter().copied().collect();
            expected.sort_by(f64::total_cmp);
            prop_assert!((k - k.transpose()).amax() <= 1e-12 * k.amax());
            for (p, e) in principal.iter().zip(&expected) {
                prop_assert!((p - e).abs() < 1e-9 * expected[2], "{principal:?} vs {expected:?}");
            }
        }
    }

    #[test]
    fn matrices_are_symmetric_and_semi_definite(system in common::random_system(false)) {
        let a = assemble(&system);
        let k_scale = a.k.amax();
        prop_assert!((a.k - a.k.transpose()).amax() <= 1e-12 * k_scale);
        prop_assert!((a.m - a.m.transpose()).amax() <= 1e-12 * a.m.amax());
        let k_values = eigenvalues_12(&a.k);
        prop_assert!(k_values[0] > -1e-10 * k_values[11], "K not PSD: {k_values:?}");
        let m_values = eigenvalues_12(&a.m);
        prop_assert!(m_values[0] > 0.0, "M not positive definite: {m_values:?}");
    }

    /// ½ qᵀ K q and ½ vᵀ M v are the strain and kinetic energies of the physical motion, which
    /// fixes every block of K and M including the signs of the coupling blocks.
    #[test]
    fn quadratic_forms_are_the_physical_energies(
        system in common::random_system(false),
        q in prop::array::uniform12(-1.0..1.0f64),
    ) {
        let a = assemble(&system);
        let q = SVector::<f64, 12>::from_row_slice(&q);
        let strain = strain_energy(&a, &q);
        let quadratic = 0.5 * (q.transpose() * a.k * q)[0];
        prop_assert!((quadratic - strain).abs() <= 1e-10 * a.k.amax() * q.norm_squared(), "{quadratic} vs {strain}");
        let kinetic = kinetic_energy(&system, &a, &q);
        let mass_form = 0.5 * (q.transpose() * a.m * q)[0];
        prop_assert!((mass_form - kinetic).abs() <= 1e-12 * a.m.amax() * q.norm_squared());
    }

    #[test]
    fn rigid_motion_without_frame_mounts_stores_no_energy(
        mut system in common::random_system(false),
        eps in prop::array::uniform3(-1.0..1.0f64),
        theta in prop::array::uniform3(-1.0..1.0f64),
    ) {
        // Rigid motion of the pair only exists when every mount satisfies Eq. (20).
        for mount in &mut system.powertrain_mounts {
            if mount.from_powertrain.is_some() {
                mount.from_frame = None;
            }
        }
        system.frame_mounts.clear();
        let a = assemble(&system);
        let q = common::rigid_motion_of_both_bodies(&a.r_g1_g2_m, &Vector3::from(eps), &Vector3::from(theta));
        prop_assert!((a.k * q).amax() <= 1e-9 * a.k.amax() * q.amax());
    }
}
