//! The frame on a wheel suspension (Courteille et al. 2005, Eq. 9): the assembled springs and
//! dampers against the energy they store and dissipate, against equivalent frame mounts, and the
//! response paths (D q0, modal superposition) against the direct solve under non-proportional
//! damping.

use crate::common;

use nalgebra::{DMatrix, SVector, Vector3};
use proptest::prelude::*;
use rollaxis::analysis::coupling::{coupling_at, coupling_spectrum};
use rollaxis::analysis::frf::{self, Complex64, ComplexVector12, FrfSettings};
use rollaxis::analysis::modal;
use rollaxis::assembly::{Assembled, Matrix12, assemble};
use rollaxis::model::{MountOrientation, System, WheelSuspension};

type Vector12 = SVector<f64, 12>;

fn smallest_eigenvalue(m: &Matrix12) -> f64 {
    DMatrix::from_column_slice(12, 12, m.as_slice())
        .symmetric_eigenvalues()
        .min()
}

fn asymmetry(m: &Matrix12) -> f64 {
    (m - m.transpose()).amax()
}

/// Σ_k ½ u'_kᵀ diag(d'_k) u'_k with u'_k the frame's displacement at wheel k in Γ', computed by
/// the cross product (ε + θ × r) rather than through the assembled matrices.
fn wheel_quadratic_form(
    a: &Assembled,
    system: &System,
    q: &Vector12,
    diagonal: impl Fn(&WheelSuspension) -> Vector3<f64>,
) -> f64 {
    let epsilon = q.fixed_rows::<3>(6).into_owned();
    let theta = q.fixed_rows::<3>(9).into_owned();
    system
        .suspension
        .iter()
        .map(|wheel| {
            let r = a.tra.position_in_tra(&wheel.from_frame);
            let u_inertial = a.tra.rotation.transpose() * (epsilon + theta.cross(&r));
            0.5 * diagonal(wheel).dot(&u_inertial.component_mul(&u_inertial))
        })
        .sum()
}

fn without_suspension(system: &System) -> System {
    let mut bare = system.clone();
    bare.suspension.clear();
    bare
}

fn driveline(a: &Assembled) -> ComplexVector12 {
    frf::driveline_torque(a, 1.0).map(|f| Complex64::new(f, 0.0))
}

/// The Table 1 design on four damped wheels under the frame-mount points, no frame mounts.
fn table1_on_damped_wheels() -> System {
    let mut system = common::frame_mounts_as_suspension(&common::table1_like());
    for wheel in &mut system.suspension {
        wheel.damping_n_s_per_m = Vector3::new(300.0, 300.0, 1500.0);
    }
    system
}

#[test]
fn suspension_with_the_frame_mount_stiffness_gives_the_same_matrices() {
    let mounts = common::table1_like();
    assert!(
        mounts
            .frame_mounts
            .iter()
            .all(|b| b.element.orientation == MountOrientation::Inertial)
    );
    for scale in [1.0, 100.0] {
        let mut stiff = mounts.clone();
        for b in &mut stiff.frame_mounts {
            b.element.stiffness_n_per_m *= scale;
        }
        let on_mounts = assemble(&stiff);
        let on_wheels = assemble(&common::frame_mounts_as_suspension(&stiff));
        let k_scale = on_mounts.k.amax();
        assert!((on_mounts.k - on_wheels.k).amax() <= 1e-12 * k_scale);
        assert!((on_mounts.c - on_wheels.c).amax() <= 1e-12 * on_mounts.c.amax());
        assert_eq!(on_mounts.m, on_wheels.m);
        assert!((on_mounts.k_g2() - on_wheels.k_g2()).amax() <= 1e-12 * k_scale);
        let f = FrfSettings::default();
        for (a, b) in frf::direct(&on_mounts, &f)
            .q_g1
            .iter()
            .zip(&frf::direct(&on_wheels, &f).q_g1)
        {
            assert!((a - b).norm() <= 1e-9 * a.norm());
        }
    }
}

#[test]
fn vertical_wheel_springs_leave_the_frame_free_in_the_horizontal_plane() {
    let mut system = common::frame_mounts_as_suspension(&common::table1_like());
    for wheel in &mut system.suspension {
        wheel.stiffness_n_per_m = Vector3::new(0.0, 0.0, 1.68e6);
    }
    let a = assemble(&system);
    let analysis = modal::coupled(&a);
    assert_eq!(
        analysis.rigid_body_modes(),
        3,
        "{:?}",
        analysis.frequencies_hz()
    );
    let restrained = modal::coupled(&assemble(&table1_on_damped_wheels()));
    assert_eq!(restrained.rigid_body_modes(), 0);
    let mut floating = system.clone();
    floating.suspension.clear();
    assert_eq!(modal::coupled(&assemble(&floating)).rigid_body_modes(), 6);

    // Sliding along x', y' and yawing about z' with both bodies moving as one store no energy;
    // heaving does.
    let inertial = |v: Vector3<f64>| a.tra.rotation * v;
    let energy = |epsilon: Vector3<f64>, theta: Vector3<f64>| {
        let q = common::rigid_motion_of_both_bodies(&a.r_g1_g2_m, &epsilon, &theta);
        (q.transpose() * a.k * q)[0]
    };
    let zero = Vector3::zeros();
    let heave = energy(inertial(Vector3::z()), zero);
    assert!(heave > 0.0);
    for (epsilon, theta) in [
        (inertial(Vector3::x()), zero),
        (inertial(Vector3::y()), zero),
        (zero, inertial(Vector3::z())),
    ] {
        assert!(energy(epsilon, theta).abs() <= 1e-12 * heave);
    }
}

#[test]
fn non_proportional_damping_couples_the_modes_and_modal_superposition_still_agrees() {
    let a = assemble(&table1_on_damped_wheels());
    let modes = modal::coupled(&a).modes;
    let phi = DMatrix::from_fn(12, 12, |i, r| modes[r].shape[i]);
    let c = DMatrix::from_column_slice(12, 12, a.c.as_slice());
    let modal_damping = phi.transpose() * c * &phi;
    let diagonal = modal_damping.diagonal().amax();
    let off_diagonal = (&modal_damping - DMatrix::from_diagonal(&modal_damping.diagonal())).amax();
    assert!(
        off_diagonal > 1e-2 * diagonal,
        "ΦᵀCΦ is nearly diagonal ({off_diagonal:e} vs {diagonal:e}): the test would not test the full modal solve"
    );

    let settings = FrfSettings::default();
    let direct = frf::direct(&a, &settings);
    let by_modes = frf::modal_superposition(&a, &settings);
    for ((f, d), m) in direct
        .frequency_hz
        .iter()
        .zip(&direct.q_g1)
        .zip(&by_modes.q_g1)
    {
        assert!((d - m).norm() <= 1e-9 * d.norm(), "{f} Hz");
    }
    let spectrum = coupling_spectrum(&a, &settings);
    assert!(spectrum.points.iter().all(Option::is_some));
    assert!(spectrum.max_relative_error_vs_direct() <= 1e-10);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// K and C stay symmetric and positive semi-definite, and the suspension's share of them is
    /// exactly the energy its springs store and the power its dampers dissipate.
    #[test]
    fn suspension_blocks_are_the_wheel_energies(
        system in common::random_system_on_suspension(),
        q in prop::collection::vec(-1.0..1.0f64, 12),
    ) {
        let a = assemble(&system);
        let k_scale = a.k.amax();
        let c_scale = a.c.amax();
        prop_assert!(asymmetry(&a.k) <= 1e-12 * k_scale);
        prop_assert!(asymmetry(&a.c) <= 1e-12 * c_scale);
        prop_assert!(smallest_eigenvalue(&a.k) >= -1e-9 * k_scale);
        prop_assert!(smallest_eigenvalue(&a.c) >= -1e-9 * c_scale);

        let q = Vector12::from_column_slice(&q);
        let bare = assemble(&without_suspension(&system));
        let stored = 0.5 * (q.transpose() * (a.k - bare.k) * q)[0];
        let springs = wheel_quadratic_form(&a, &system, &q, |w| w.stiffness_n_per_m);
        prop_assert!((stored - springs).abs() <= 1e-9 * k_scale * q.norm_squared());

        let q_g2 = q.fixed_rows::<6>(6).into_owned();
        let dissipated = 0.5 * (q_g2.transpose() * a.c_g2_s * q_g2)[0];
        let dampers = wheel_quadratic_form(&a, &system, &q, |w| w.damping_n_s_per_m);
        prop_assert!((dissipated - dampers).abs() <= 1e-9 * c_scale.max(1.0) * q.norm_squared());
        let rayleigh = a.m * system.damping.mu1_per_s + a.k * system.damping.mu2_s;
        let discrete = a.c - rayleigh;
        prop_assert!(discrete.fixed_view::<6, 12>(0, 0).amax() <= 1e-12 * c_scale);
        prop_assert!((discrete.fixed_view::<6, 6>(6, 6) - a.c_g2_s).amax() <= 1e-12 * c_scale);
    }

    #[test]
    fn d_times_q0_equals_the_direct_solve_on_suspension(
        system in common::random_system_on_suspension(),
        f in 0.3..70.0f64,
        force in prop::collection::vec(-1.0..1.0f64, 12),
    ) {
        let a = assemble(&system);
        let omega = std::f64::consts::TAU * f;
        let force = ComplexVector12::from_iterator(force.iter().map(|x| Complex64::new(*x, -0.5 * x)));
        let e = common::d_q0_error_vs_direct(&a, omega, &force)?;
        prop_assert!(e <= 1e-10, "relative difference {:e}", e);
        let Some(torque) = coupling_at(&a, omega, &driveline(&a)) else {
            return Err(TestCaseError::fail("D undefined at a damped frequency"));
        };
        prop_assert_eq!(torque.blocked.q0_c, nalgebra::Vector6::zeros());
    }

    #[test]
    fn modal_equals_direct_on_suspension(
        system in common::random_system_on_suspension(),
        f0 in 0.2..60.0f64,
    ) {
        let settings = FrfSettings { torque_n_m: 1.0, f_start_hz: f0, f_end_hz: f0 + 10.0, points: 7 };
        let a = assemble(&system);
        let direct = frf::direct(&a, &settings);
        let by_modes = frf::modal_superposition(&a, &settings);
        for (d, m) in direct.q_g1.iter().zip(&by_modes.q_g1) {
            let e = (d - m).norm() / d.norm();
            prop_assert!(e <= 1e-9, "{:e}", e);
        }
    }
}
