//! The coupling matrix D (Courteille et al. 2005, Eq. 17) against the direct coupled solve and
//! against the limits the theory predicts.

use crate::common;

use nalgebra::Vector3;
use proptest::prelude::*;
use rollaxis::analysis::coupling::{
    ComplexVector6, CouplingSpectrum, coupling_at, coupling_spectrum, domain_of_validity,
};
use rollaxis::analysis::frf::{Complex64, ComplexVector12, FrfSettings};
use rollaxis::assembly::assemble;
use rollaxis::model::{
    Damping, FrameMount, MountElement, MountOrientation, Position, PowertrainMount, RigidBody,
    System, YAxisChoice,
};

const CORNERS: [(f64, f64); 4] = [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)];

fn aligned(k: Vector3<f64>) -> MountElement {
    MountElement {
        stiffness_n_per_m: k,
        orientation: MountOrientation::Inertial,
    }
}

/// Diagonal powertrain inertia (Γ_TRA = Γ') and four mounts in the c.g. plane at (±a, ±b, 0):
/// roll about x satisfies (16a) exactly (λ = 4 kz b² / Ix). Located from the frame at
/// (±a2, c, z2), all on the +y side (the Fig. 2 kind of design), the frame rows vanish too:
/// Σ kz r_y,g1 (r_y,g2, −r_x,g2, 0) = 0, so (16b) holds. Located from the powertrain only,
/// Eq. (20) applies and (16b) cannot hold (Section 4.2).
fn roll_decoupled(unrealisable: bool) -> System {
    let k = Vector3::new(3.0e5, 3.5e5, 8.4e5);
    System {
        powertrain: RigidBody::from_moments(73.2, [1.9, 3.4, 3.3], [0.0; 3]),
        frame: RigidBody::from_moments(23.9, [3.6, 0.7, 4.2], [0.0; 3]),
        powertrain_mounts: CORNERS
            .iter()
            .map(|(sx, sy)| PowertrainMount {
                element: aligned(k),
                from_powertrain: Some(Position::inertial(Vector3::new(0.3 * sx, 0.2 * sy, 0.0))),
                from_frame: unrealisable
                    .then(|| Position::inertial(Vector3::new(0.25 * sx, 0.4, -0.3))),
            })
            .collect(),
        frame_mounts: CORNERS
            .iter()
            .map(|(sx, sy)| FrameMount {
                element: aligned(k * 2.0),
                from_frame: Position::inertial(Vector3::new(0.28 * sx, 0.67 * sy, -0.1)),
            })
            .collect(),
        suspension: vec![],
        r_g1_g2: Position::inertial(Vector3::new(-0.17, 0.05, -0.55)),
        y_axis: YAxisChoice::Horizontal,
        damping: Damping::default(),
    }
}

fn roll() -> ComplexVector6 {
    let mut q = ComplexVector6::zeros();
    q[3] = Complex64::new(1.0, 0.0);
    q
}

fn assert_valid_bands(spectrum: &CouplingSpectrum, tolerance: f64) {
    let bands = domain_of_validity(spectrum, tolerance);
    let inside = |f: f64| bands.iter().any(|b| b.f_low_hz <= f && f <= b.f_high_hz);
    for (f, point) in spectrum.frequency_hz.iter().zip(&spectrum.points) {
        let valid = point
            .as_ref()
            .is_some_and(|p| p.grounded_model_error <= tolerance);
        assert_eq!(inside(*f), valid, "{f} Hz, tolerance {tolerance}");
    }
    assert!(bands.windows(2).all(|w| w[0].f_high_hz < w[1].f_low_hz));
}

#[test]
fn heavy_stiffly_held_frame_recovers_the_grounded_powertrain() {
    let mut system = common::table1_like();
    system.frame = RigidBody {
        mass_kg: 1e6,
        inertia_kg_m2: system.frame.inertia_kg_m2 * 1e6,
    };
    for mount in &mut system.frame_mounts {
        mount.element.stiffness_n_per_m = Vector3::repeat(1e14);
    }
    let spectrum = coupling_spectrum(&assemble(&system), &FrfSettings::default());
    for point in spectrum.points.iter() {
        let Some(p) = point else {
            panic!("grounded system must have D everywhere")
        };
        assert!(p.d_ee_deviation < 1e-6, "‖D_ee − I‖ = {}", p.d_ee_deviation);
        assert!(p.d_ce_norm < 1e-6, "‖D_ce‖ = {}", p.d_ce_norm);
        assert!(p.grounded_model_error < 1e-6);
    }
    let bands = domain_of_validity(&spectrum, 1e-6);
    assert_eq!(bands.len(), 1);
    assert_eq!(
        (bands[0].f_low_hz, bands[0].f_high_hz),
        (0.0, spectrum.frequency_hz[700])
    );
}

#[test]
fn fully_decoupled_design_keeps_roll_to_itself() {
    let a = assemble(&roll_decoupled(true));
    let force = ComplexVector12::from_fn(|i, _| {
        if i == 3 {
            Complex64::new(1.0, 0.0)
        } else {
            Complex64::new(0.0, 0.0)
        }
    });
    for f in [0.0, 5.0, 17.3, 40.0, 70.0] {
        let Some(c) = coupling_at(&a, std::f64::consts::TAU * f, &force) else {
            panic!("D undefined at {f} Hz")
        };
        let scale = c.d.d_ee.norm();
        assert!(
            (c.d.d_ee * roll() - roll()).norm() < 1e-12 * scale,
            "{f} Hz: D_ee q_TRA ≠ q_TRA"
        );
        assert!(
            (c.d.d_ce * roll()).norm() < 1e-12 * scale,
            "{f} Hz: D_ce q_TRA ≠ 0"
        );
        // Condition (16a) makes the blocked response pure roll.
        assert!(c.blocked.q0_e.norm() - c.blocked.q0_e[3].norm() < 1e-12 * c.blocked.q0_e.norm());
    }
    let spectrum = coupling_spectrum(&a, &FrfSettings::default());
    assert!(
        spectrum
            .points
            .iter()
            .flatten()
            .all(|p| p.grounded_model_error < 1e-10)
    );

    // The realisable layout with the same powertrain mounts: the frame does respond.
    let realisable = coupling_spectrum(&assemble(&roll_decoupled(false)), &FrfSettings::default());
    let worst = realisable
        .points
        .iter()
        .flatten()
        .map(|p| p.grounded_model_error)
        .fold(0.0, f64::max);
    assert!(worst > 1e-3, "worst grounded-model error {worst}");
}

#[test]
fn table1_like_domain_of_validity_is_consistent() {
    let spectrum = coupling_spectrum(&assemble(&common::table1_like()), &FrfSettings::default());
    assert!(spectrum.max_relative_error_vs_direct() < 1e-10);
    for tolerance in [1e-3, 1e-2, 0.05, 0.1, 0.3, 1.0] {
        assert_valid_bands(&spectrum, tolerance);
    }
}

fn complex_vector(values: &[(f64, f64)]) -> ComplexVector12 {
    ComplexVector12::from_iterator(values.iter().map(|(re, im)| Complex64::new(*re, *im)))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// D q0 rebuilds the coupled response from the blocked bodies for any force on either body.
    #[test]
    fn d_times_q0_equals_the_direct_solve(
        system in common::random_system(false),
        f in 0.3..70.0f64,
        force in prop::collection::vec((-1.0..1.0f64, -1.0..1.0f64), 12),
    ) {
        let a = assemble(&system);
        let omega = std::f64::consts::TAU * f;
        let force = complex_vector(&force);
        let e = common::d_q0_error_vs_direct(&a, omega, &force)?;
        prop_assert!(e <= 1e-10, "relative difference {:e}", e);
    }

    #[test]
    fn domain_of_validity_marks_exactly_the_valid_points(system in common::random_system(false), tolerance in 1e-4..1.0f64) {
        let settings = FrfSettings { f_start_hz: 0.5, points: 36, ..FrfSettings::default() };
        let spectrum = coupling_spectrum(&assemble(&system), &settings);
        assert_valid_bands(&spectrum, tolerance);
    }
}
