//! Section 4 diagnostics against identities derived from the block formulas and against the
//! printed Eq. (22), typed in as an independent expression.

use crate::common;

use nalgebra::Vector3;
use proptest::prelude::*;
use rollaxis::analysis::diagnostics::diagnose;
use rollaxis::assembly::{Assembled, assemble};
use rollaxis::model::{Position, System};

/// Eq. (22) as printed, from the entries of K_mi and r_g1,mi.
fn p_eq22(a: &Assembled) -> Vector3<f64> {
    a.mounts.iter().fold(Vector3::zeros(), |p, m| {
        let k = &m.k_tra_n_per_m;
        let (ky, kz, kxy, kxz, kyz) = (k[(1, 1)], k[(2, 2)], k[(0, 1)], k[(0, 2)], k[(1, 2)]);
        let r = &m.r_g1_m;
        p + Vector3::new(
            kxz * r.y - kxy * r.z,
            kyz * r.y - ky * r.z,
            kz * r.y - kyz * r.z,
        )
    })
}

/// Every mount located from the powertrain only, so Eq. (20) holds for all of them.
fn compatible(mut system: System) -> System {
    for mount in &mut system.powertrain_mounts {
        if mount.from_powertrain.is_some() {
            mount.from_frame = None;
        }
    }
    system
}

fn check_identities(system: &System) -> Result<(), TestCaseError> {
    let a = assemble(system);
    let d = diagnose(system, &a);
    let scale = a.k.amax();
    let tol = 1e-11 * scale;

    // Rows 1–3 of (16a) and (16b) are the same sums, same sign (see `Diagnostics::residual_16b`).
    prop_assert!(
        (d.residual_16a.fixed_rows::<3>(0) - d.residual_16b.fixed_rows::<3>(0)).amax() <= tol
    );
    prop_assert!(
        (d.p - p_eq22(&a)).amax() <= tol,
        "P = {} vs Eq. (22) {}",
        d.p,
        p_eq22(&a)
    );
    prop_assert!(d.p == d.residual_16a.fixed_rows::<3>(0).into_owned());
    prop_assert!(
        d.det_p.abs() <= 1e-12 * d.p.norm().powi(3),
        "det P = {}",
        d.det_p
    );
    // The Rayleigh quotient zeroes the roll row of (16a) by construction.
    prop_assert!(d.residual_16a[3].abs() <= tol);
    prop_assert!(
        (d.lambda_rayleigh - a.k_g1[(3, 3)] / a.m_g1[(3, 3)]).abs()
            <= 1e-12 * d.lambda_rayleigh.abs()
    );
    Ok(())
}

/// With r_g2,mi = r_g1,mi − r_g1,g2 (Eq. 20), E_g2 = E_g1 − E(r_g1,g2) and the rows 4–6 of the
/// two conditions are tied: (16b)₄₋₆ = (16a)₄₋₆ + λ Mθ e_x − P r_g1,g2, with P of Eq. (23a).
/// When both conditions hold this is Eq. (23b), P r_g1,g2 = λ {Ix, −Ixy, −Ixz}ᵀ.
fn check_eq23_identity(system: &System) -> Result<(), TestCaseError> {
    let a = assemble(system);
    let d = diagnose(system, &a);
    let m_theta_x: Vector3<f64> = a.m_g1.fixed_view::<3, 1>(3, 3).into_owned();
    let p_matrix = rollaxis::assembly::skew(&d.p);
    let expected =
        d.residual_16a.fixed_rows::<3>(3) + m_theta_x * d.lambda_rayleigh - p_matrix * a.r_g1_g2_m;
    let scale = a.k.amax() * (1.0 + a.r_g1_g2_m.norm());
    prop_assert!((d.residual_16b.fixed_rows::<3>(3) - expected).amax() <= 1e-11 * scale);
    Ok(())
}

#[test]
fn table1_like_identities() {
    let system = common::table1_like();
    check_identities(&system).unwrap_or_else(|e| panic!("{e}"));
    check_eq23_identity(&system).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        diagnose(&system, &assemble(&system))
            .compatibility
            .is_none()
    );
}

#[test]
fn design_from_one_body_has_zero_spread_and_fig2_like_design_does_not() {
    let system = common::table1_like();
    let a = assemble(&system);
    let both = common::located_from_both_bodies(&system);
    let Some(c) = diagnose(&both, &assemble(&both)).compatibility else {
        panic!("mounts located from both bodies must be checked");
    };
    assert_eq!(c.mount_index, vec![0, 1, 2, 3]);
    assert!(
        c.spread_m < 1e-15 && c.max_deviation_from_declared_m < 1e-15,
        "{c:?}"
    );

    // Fig. 2: mount 1 sits on the −y side of the frame instead of the +y side it has from the
    // powertrain. Its implied r_g1,g2 moves by the flip, 2 |r_g2,m1 · ŷ|; the others stay put.
    let mut fig2 = both.clone();
    let flipped = Vector3::new(
        a.mounts[0].r_g2_m.x,
        -a.mounts[0].r_g2_m.y,
        a.mounts[0].r_g2_m.z,
    );
    fig2.powertrain_mounts[0].from_frame = Some(Position::tra(flipped));
    let Some(c) = diagnose(&fig2, &assemble(&fig2)).compatibility else {
        panic!("mounts located from both bodies must be checked");
    };
    let expected = 2.0 * a.mounts[0].r_g2_m.y.abs();
    assert!(
        (c.spread_m - expected).abs() < 1e-12,
        "{} vs {expected}",
        c.spread_m
    );
    assert!((c.max_deviation_from_declared_m - expected).abs() < 1e-12);
    assert!((c.implied_r_g1_g2_m[1] - a.r_g1_g2_m).norm() < 1e-15);
}

/// The symmetric planar layout of the modal tests: roll is an exact mode, so (16a) holds with
/// λ = 4 kz b²/Ix and P = 0.
#[test]
fn exactly_decoupled_powertrain_has_zero_residual_16a() {
    use rollaxis::model::{
        Damping, MountElement, MountOrientation, PowertrainMount, RigidBody, YAxisChoice,
    };
    let (ix, b) = (1.9, 0.2);
    let kz = 8.4e5;
    let system = System {
        powertrain: RigidBody::from_moments(73.2, [ix, 3.4, 3.3], [0.0; 3]),
        frame: RigidBody::from_moments(23.9, [3.6, 0.7, 4.2], [0.0; 3]),
        powertrain_mounts: [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)]
            .into_iter()
            .map(|(sx, sy)| PowertrainMount {
                element: MountElement {
                    stiffness_n_per_m: Vector3::new(3e5, 3e5, kz),
                    orientation: MountOrientation::Inertial,
                },
                from_powertrain: Some(Position::inertial(Vector3::new(0.3 * sx, b * sy, 0.0))),
                from_frame: None,
            })
            .collect(),
        frame_mounts: vec![],
        suspension: vec![],
        r_g1_g2: Position::inertial(Vector3::new(0.1, 0.05, -0.4)),
        y_axis: YAxisChoice::Horizontal,
        damping: Damping::default(),
    };
    let a = assemble(&system);
    let d = diagnose(&system, &a);
    let expected = 4.0 * kz * b * b / ix;
    assert!((d.lambda_rayleigh - expected).abs() < 1e-12 * expected);
    assert!(d.residual_16a.amax() < 1e-9, "{}", d.residual_16a);
    assert_eq!(d.p, Vector3::zeros());
    // The frame still feels the roll: with P = 0, Eq. (23b) leaves (16b)₄₋₆ = λ Mθ e_x ≠ 0.
    assert!(d.residual_16b.fixed_rows::<3>(3).norm() > 0.5 * expected * ix);
    check_eq23_identity(&system).unwrap_or_else(|e| panic!("{e}"));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn identities_hold_on_random_designs(system in common::random_system(false)) {
        check_identities(&system)?;
    }

    #[test]
    fn eq23_identity_holds_on_random_compatible_designs(system in common::random_system(false)) {
        check_eq23_identity(&compatible(system))?;
    }
}
