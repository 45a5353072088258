//! Harmonic response to the driveline torque: modal superposition against the direct solve, a
//! hand-derived two-DOF torsional chain, and independence from the choice of ŷ.

use crate::common;

use nalgebra::{Vector3, Vector6};
use proptest::prelude::*;
use rollaxis::analysis::frf::{self, Complex64, FrfSettings, Spectrum};
use rollaxis::assembly::assemble;
use rollaxis::model::{
    Damping, FrameMount, MountElement, MountOrientation, Position, PowertrainMount, RigidBody,
    System, YAxisChoice,
};

fn relative_difference(a: &Vector6<Complex64>, b: &Vector6<Complex64>) -> f64 {
    (a - b).norm() / b.norm()
}

fn assert_paths_agree(system: &System, settings: &FrfSettings, rel: f64) {
    let a = assemble(system);
    let direct = frf::direct(&a, settings);
    let modal = frf::modal_superposition(&a, settings);
    assert_eq!(direct.frequency_hz, modal.frequency_hz);
    assert_eq!(direct.q_g1.len(), settings.points);
    for ((f, d), m) in direct
        .frequency_hz
        .iter()
        .zip(&direct.q_g1)
        .zip(&modal.q_g1)
    {
        let e = relative_difference(m, d);
        assert!(e <= rel, "{f} Hz: relative difference {e:e}");
    }
}

/// The same design with every input written in Γ' (mounts aligned with Γ'), so nothing in it
/// refers to ŷ.
fn table1_in_inertial_terms() -> System {
    let mut system = common::table1_like();
    for mount in &mut system.powertrain_mounts {
        mount.element.orientation = MountOrientation::Inertial;
    }
    system
}

/// Spectra rotated back to Γ': q' = Π'ᵀ q.
fn inertial_spectrum(system: &System, settings: &FrfSettings) -> Vec<Vector6<Complex64>> {
    let a = assemble(system);
    let pi_t = a.tra.pi().transpose().map(|x| Complex64::new(x, 0.0));
    frf::direct(&a, settings)
        .q_g1
        .iter()
        .map(|q| pi_t * q)
        .collect()
}

#[test]
fn default_settings_are_the_conventions() {
    let s = FrfSettings::default();
    assert_eq!(
        (s.torque_n_m, s.f_start_hz, s.f_end_hz, s.points),
        (1.0, 0.0, 70.0, 701)
    );
    let f = s.frequencies_hz();
    assert_eq!((f[0], f.len()), (0.0, 701));
    assert!((f[700] - 70.0).abs() < 1e-12 && (f[1] - 0.1).abs() < 1e-12);
}

#[test]
fn modal_and_direct_agree_on_every_frequency() {
    let mut system = common::table1_like();
    assert_paths_agree(&system, &FrfSettings::default(), 1e-9);
    system.damping.loss_factor = Some(0.15);
    assert_paths_agree(&system, &FrfSettings::default(), 1e-9);
    system.damping = Damping {
        mu1_per_s: 0.0,
        mu2_s: 0.0,
        loss_factor: Some(0.05),
    };
    assert_paths_agree(
        &system,
        &FrfSettings {
            f_start_hz: 0.5,
            ..FrfSettings::default()
        },
        1e-9,
    );
}

#[test]
fn free_system_gives_no_nan_and_agrees_away_from_zero_hz() {
    let mut system = common::table1_like();
    system.frame_mounts.clear();
    let a = assemble(&system);
    for spectrum in [
        frf::direct(&a, &FrfSettings::default()),
        frf::modal_superposition(&a, &FrfSettings::default()),
    ] {
        assert!(
            spectrum
                .q_g1
                .iter()
                .flatten()
                .all(|x| !x.re.is_nan() && !x.im.is_nan())
        );
        assert!(
            spectrum
                .magnitude_db()
                .iter()
                .flatten()
                .all(|x| !x.is_nan())
        );
    }
    // The torque spins the free system at 0 Hz without bound.
    assert!(
        frf::modal_superposition(&a, &FrfSettings::default()).q_g1[0][3]
            .re
            .is_infinite()
    );
    assert_paths_agree(
        &system,
        &FrfSettings {
            f_start_hz: 0.1,
            ..FrfSettings::default()
        },
        1e-9,
    );
}

/// Both bodies' c.g.s coincide and every mount lies in their common horizontal plane,
/// symmetric in x and y, with diagonal inertias. Roll about x then moves each mount point by
/// θx y vertically only, so roll is a two-DOF torsional chain, k_r = Σ kz y²: with
/// s = 1 + iη + iωμ2, z11 = k_r1 s − ω²I1 + iωμ1 I1, z12 = −k_r1 s,
/// z22 = (k_r1 + k_r2) s − ω²I2 + iωμ1 I2, and θx,g1 = T z22 / (z11 z22 − z12²). Nothing else moves.
#[test]
fn symmetric_planar_design_is_a_torsional_chain() {
    let (i1, i2) = (1.9, 3.6);
    let (b1, b2) = (0.2, 0.65);
    let (kz1, kz2) = (8.4e5, 1.68e6);
    let corners = [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)];
    let element = |kz: f64| MountElement {
        stiffness_n_per_m: Vector3::new(3.4e5, 3.4e5, kz),
        orientation: MountOrientation::Inertial,
    };
    let damping = Damping {
        mu1_per_s: 1e-3,
        mu2_s: 1e-3,
        loss_factor: Some(0.1),
    };
    let system = System {
        powertrain: RigidBody::from_moments(73.2, [i1, 3.4, 3.3], [0.0; 3]),
        frame: RigidBody::from_moments(23.9, [i2, 0.7, 4.2], [0.0; 3]),
        powertrain_mounts: corners
            .iter()
            .map(|(sx, sy)| PowertrainMount {
                element: element(kz1),
                from_powertrain: Some(Position::inertial(Vector3::new(0.3 * sx, b1 * sy, 0.0))),
                from_frame: None,
            })
            .collect(),
        frame_mounts: corners
            .iter()
            .map(|(sx, sy)| FrameMount {
                element: element(kz2),
                from_frame: Position::inertial(Vector3::new(0.28 * sx, b2 * sy, 0.0)),
            })
            .collect(),
        suspension: vec![],
        r_g1_g2: Position::inertial(Vector3::zeros()),
        y_axis: YAxisChoice::Horizontal,
        damping,
    };
    let settings = FrfSettings {
        torque_n_m: 2.5,
        ..FrfSettings::default()
    };
    let (kr1, kr2) = (4.0 * kz1 * b1 * b1, 4.0 * kz2 * b2 * b2);
    let a = assemble(&system);
    for spectrum in [
        frf::direct(&a, &settings),
        frf::modal_superposition(&a, &settings),
    ] {
        for (f, q) in spectrum.frequency_hz.iter().zip(&spectrum.q_g1) {
            let w = std::f64::consts::TAU * f;
            let s = Complex64::new(1.0, 0.1 + w * damping.mu2_s);
            let inertia = |i: f64| Complex64::new(-w * w * i, w * damping.mu1_per_s * i);
            let z11 = s * kr1 + inertia(i1);
            let z12 = -s * kr1;
            let z22 = s * (kr1 + kr2) + inertia(i2);
            let theta = z22 * settings.torque_n_m / (z11 * z22 - z12 * z12);
            assert!(
                (q[3] - theta).norm() <= 1e-9 * theta.norm(),
                "{f} Hz: {} vs {theta}",
                q[3]
            );
            let others = q.norm_squared() - q[3].norm_sqr();
            assert!(
                others.sqrt() <= 1e-9 * theta.norm(),
                "{f} Hz: roll is not decoupled: {q}"
            );
        }
    }
}

#[test]
fn inertial_design_spectra_do_not_depend_on_y_axis() {
    let settings = FrfSettings::default();
    let mut system = table1_in_inertial_terms();
    system.y_axis = YAxisChoice::Horizontal;
    let horizontal = inertial_spectrum(&system, &settings);
    system.y_axis = YAxisChoice::MinimalRotation;
    let minimal = inertial_spectrum(&system, &settings);
    for (h, m) in horizontal.iter().zip(&minimal) {
        assert!(relative_difference(m, h) < 1e-9);
    }
}

#[test]
fn magnitude_db_is_re_1_mm_and_1_deg() {
    let one = Complex64::new(1.0, 0.0);
    let deg = one * 1.0_f64.to_radians();
    let unit = Vector6::new(
        one * 1e-3,
        one * 1e-3,
        Complex64::new(0.0, 1e-3),
        deg,
        deg,
        -deg,
    );
    let spectrum = Spectrum {
        frequency_hz: vec![1.0, 2.0],
        q_g1: vec![unit, unit * Complex64::new(0.0, 10.0)],
    };
    let db = spectrum.magnitude_db();
    assert!(db[0].iter().all(|x| x.abs() < 1e-12), "{:?}", db[0]);
    assert!(
        db[1].iter().all(|x| (x - 20.0).abs() < 1e-12),
        "{:?}",
        db[1]
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn modal_equals_direct_on_random_designs(system in common::random_system(false), f0 in 0.2..60.0f64) {
        let settings = FrfSettings { torque_n_m: 1.0, f_start_hz: f0, f_end_hz: f0 + 10.0, points: 7 };
        let a = assemble(&system);
        let direct = frf::direct(&a, &settings);
        let modal = frf::modal_superposition(&a, &settings);
        for (d, m) in direct.q_g1.iter().zip(&modal.q_g1) {
            prop_assert!(relative_difference(m, d) <= 1e-9, "{:e}", relative_difference(m, d));
        }
    }

    #[test]
    fn random_inertial_designs_do_not_depend_on_y_axis(mut system in common::random_system(true), f0 in 0.2..60.0f64) {
        let settings = FrfSettings { torque_n_m: 1.0, f_start_hz: f0, f_end_hz: f0 + 10.0, points: 5 };
        system.y_axis = YAxisChoice::Horizontal;
        let horizontal = inertial_spectrum(&system, &settings);
        system.y_axis = YAxisChoice::MinimalRotation;
        let minimal = inertial_spectrum(&system, &settings);
        for (h, m) in horizontal.iter().zip(&minimal) {
            prop_assert!(relative_difference(m, h) < 1e-9, "{:e}", relative_difference(m, h));
        }
    }
}
