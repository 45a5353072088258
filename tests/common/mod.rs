//! Helpers shared by the test modules: systems built directly from the model types (not a
//! preset, not the design file), [`cli`] for running the `rollaxis` binary and [`tables`] for
//! reading the files it writes.

pub mod cli;
pub mod tables;

use nalgebra::{Matrix3, Rotation3, Vector3};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use rollaxis::analysis::coupling::coupling_at;
use rollaxis::analysis::frf::{ComplexVector12, dynamic_stiffness};
use rollaxis::assembly::Assembled;
use rollaxis::model::{
    Coordinates, Damping, FrameMount, MountElement, MountOrientation, Position, PowertrainMount,
    RigidBody, System, WheelSuspension, YAxisChoice,
};

pub fn mm(x: f64, y: f64, z: f64) -> Vector3<f64> {
    Vector3::new(x, y, z) * 1e-3
}

pub fn n_per_mm(x: f64, y: f64, z: f64) -> Vector3<f64> {
    Vector3::new(x, y, z) * 1e3
}

/// `system` with every powertrain mount also located from the frame, where its assembly puts it
/// (r_g2,mi of Eq. 20 in Γ_TRA): the two locations agree.
pub fn located_from_both_bodies(system: &System) -> System {
    let a = rollaxis::assembly::assemble(system);
    let mut both = system.clone();
    for (mount, resolved) in both.powertrain_mounts.iter_mut().zip(&a.mounts) {
        mount.from_frame = Some(Position::tra(resolved.r_g2_m));
    }
    both
}

/// Table 1(a) bodies with the Example I layout of Table 1(b): powertrain mounts in the mounting
/// plane at ±30°, frame mounts aligned with the inertial axes, all positions inertial.
pub fn table1_like() -> System {
    #[rustfmt::skip]
    let powertrain = RigidBody {
        mass_kg: 73.2,
        inertia_kg_m2: Matrix3::new(
            1.94, -0.129, -0.415,
            -0.129, 3.43, 0.073,
            -0.415, 0.073, 3.39,
        ),
    };
    #[rustfmt::skip]
    let frame = RigidBody {
        mass_kg: 23.9,
        inertia_kg_m2: Matrix3::new(
            3.65, 0.0, 0.027,
            0.0, 0.678, 0.0,
            0.027, 0.0, 4.24,
        ),
    };
    let k_m = n_per_mm(336.0, 336.0, 840.0);
    let powertrain_mounts = [
        (30.0_f64, mm(-316.0, -197.0, -282.0)),
        (-30.0, mm(-316.0, 197.0, -282.0)),
        (30.0, mm(316.0, -197.0, -282.0)),
        (-30.0, mm(316.0, 197.0, -282.0)),
    ]
    .into_iter()
    .map(|(phi_deg, r)| PowertrainMount {
        element: MountElement {
            stiffness_n_per_m: k_m,
            orientation: MountOrientation::MountingPlane {
                phi_x_rad: phi_deg.to_radians(),
            },
        },
        from_powertrain: Some(Position::inertial(r)),
        from_frame: None,
    })
    .collect();
    let frame_mounts = [
        mm(-283.0, -673.0, -100.0),
        mm(-283.0, 673.0, -100.0),
        mm(283.0, -673.0, -100.0),
        mm(283.0, 673.0, -100.0),
    ]
    .into_iter()
    .map(|r| FrameMount {
        element: MountElement {
            stiffness_n_per_m: k_m * 2.0,
            orientation: MountOrientation::Inertial,
        },
        from_frame: Position::inertial(r),
    })
    .collect();
    System {
        powertrain,
        frame,
        powertrain_mounts,
        frame_mounts,
        suspension: vec![],
        r_g1_g2: Position::inertial(mm(-166.0, 54.0, -548.0)),
        y_axis: YAxisChoice::Horizontal,
        damping: Damping::default(),
    }
}

/// A rigid body whose inertia is that of a uniform box of the given edge lengths, turned by the
/// given rotation: always a physically possible inertia (triangle inequalities hold).
pub fn box_body(mass_kg: f64, edges_m: Vector3<f64>, rotation: Rotation3<f64>) -> RigidBody {
    let e2 = edges_m.component_mul(&edges_m);
    let principal = Vector3::new(e2.y + e2.z, e2.x + e2.z, e2.x + e2.y) * (mass_kg / 12.0);
    RigidBody {
        mass_kg,
        inertia_kg_m2: rotation.matrix()
            * Matrix3::from_diagonal(&principal)
            * rotation.matrix().transpose(),
    }
}

/// Two bodies rigidly joined by the powertrain mounts, relative to their common motion.
pub fn rigid_motion_of_both_bodies(
    r_g1_g2_m: &Vector3<f64>,
    epsilon: &Vector3<f64>,
    theta: &Vector3<f64>,
) -> nalgebra::SVector<f64, 12> {
    let mut q = nalgebra::SVector::<f64, 12>::zeros();
    q.fixed_rows_mut::<3>(0).copy_from(epsilon);
    q.fixed_rows_mut::<3>(3).copy_from(theta);
    q.fixed_rows_mut::<3>(6)
        .copy_from(&(epsilon + theta.cross(r_g1_g2_m)));
    q.fixed_rows_mut::<3>(9).copy_from(theta);
    q
}

fn vec3(range: std::ops::Range<f64>) -> impl Strategy<Value = Vector3<f64>> {
    (range.clone(), range.clone(), range).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

fn rotation() -> impl Strategy<Value = Rotation3<f64>> {
    vec3(-3.0..3.0).prop_map(Rotation3::new)
}

fn body(mass: std::ops::Range<f64>) -> impl Strategy<Value = RigidBody> {
    (mass, vec3(0.1..1.5), rotation()).prop_map(|(m, edges, r)| box_body(m, edges, r))
}

fn orientation(inertial_only: bool) -> BoxedStrategy<MountOrientation> {
    if inertial_only {
        return Just(MountOrientation::Inertial).boxed();
    }
    prop_oneof![
        vec3(-3.2..3.2).prop_map(|phi_rad| MountOrientation::EulerTra { phi_rad }),
        (-1.6..1.6).prop_map(|phi_x_rad| MountOrientation::MountingPlane { phi_x_rad }),
        Just(MountOrientation::Inertial),
    ]
    .boxed()
}

fn element(inertial_only: bool) -> impl Strategy<Value = MountElement> {
    (vec3(1e4..2e6), orientation(inertial_only)).prop_map(|(stiffness_n_per_m, orientation)| {
        MountElement {
            stiffness_n_per_m,
            orientation,
        }
    })
}

fn position(inertial_only: bool) -> BoxedStrategy<Position> {
    let coordinates = if inertial_only {
        Just(Coordinates::Inertial).boxed()
    } else {
        prop_oneof![Just(Coordinates::Tra), Just(Coordinates::Inertial)].boxed()
    };
    (coordinates, vec3(-0.8..0.8))
        .prop_map(|(coordinates, r_m)| Position { coordinates, r_m })
        .boxed()
}

/// Where a random powertrain mount is located from: the powertrain, the frame, or both.
fn powertrain_mount(inertial_only: bool) -> impl Strategy<Value = PowertrainMount> {
    (
        element(inertial_only),
        position(inertial_only),
        position(inertial_only),
        0..3u8,
    )
        .prop_map(|(element, a, b, which)| PowertrainMount {
            element,
            from_powertrain: (which != 1).then_some(a),
            from_frame: (which != 0).then_some(b),
        })
}

fn frame_mount(inertial_only: bool) -> impl Strategy<Value = FrameMount> {
    (element(inertial_only), position(inertial_only)).prop_map(|(element, from_frame)| FrameMount {
        element,
        from_frame,
    })
}

fn damping() -> impl Strategy<Value = Damping> {
    (1e-4..1e-2, 1e-4..2e-3, proptest::option::of(0.0..0.3)).prop_map(
        |(mu1_per_s, mu2_s, loss_factor)| Damping {
            mu1_per_s,
            mu2_s,
            loss_factor,
        },
    )
}

/// Random coupled systems: 1–5 powertrain mounts, 0–5 frame mounts (0 = a free system).
/// With `inertial_only`, every input is written in Γ' so the design does not depend on ŷ.
pub fn random_system(inertial_only: bool) -> impl Strategy<Value = System> {
    (
        body(20.0..200.0),
        body(5.0..100.0),
        prop::collection::vec(powertrain_mount(inertial_only), 1..6),
        prop::collection::vec(frame_mount(inertial_only), 0..6),
        position(inertial_only),
        prop_oneof![
            Just(YAxisChoice::Horizontal),
            Just(YAxisChoice::MinimalRotation)
        ],
        damping(),
    )
        .prop_map(
            |(powertrain, frame, powertrain_mounts, frame_mounts, r_g1_g2, y_axis, damping)| {
                System {
                    powertrain,
                    frame,
                    powertrain_mounts,
                    frame_mounts,
                    suspension: vec![],
                    r_g1_g2,
                    y_axis,
                    damping,
                }
            },
        )
}

/// A wheel: vertical only or three components, damped or not, located anywhere on the frame.
fn wheel() -> impl Strategy<Value = WheelSuspension> {
    let stiffness = prop_oneof![
        (1e4..2e6f64).prop_map(|kz| Vector3::new(0.0, 0.0, kz)),
        vec3(1e4..2e6),
    ];
    let damping = prop_oneof![Just(Vector3::zeros()), vec3(0.0..5e3)];
    (stiffness, damping, position(false)).prop_map(
        |(stiffness_n_per_m, damping_n_s_per_m, from_frame)| WheelSuspension {
            stiffness_n_per_m,
            damping_n_s_per_m,
            from_frame,
        },
    )
}

/// Random systems of [`random_system`] whose frame also sits on 1–4 wheel suspensions.
pub fn random_system_on_suspension() -> impl Strategy<Value = System> {
    (random_system(false), prop::collection::vec(wheel(), 1..5)).prop_map(|(mut system, wheels)| {
        system.suspension = wheels;
        system
    })
}

/// The frame mounts of `system` replaced by undamped wheel springs of the same stiffness at the
/// same points; exact when the frame mounts are aligned with the inertial axes.
pub fn frame_mounts_as_suspension(system: &System) -> System {
    let mut on_wheels = system.clone();
    on_wheels.suspension = system
        .frame_mounts
        .iter()
        .map(|b| WheelSuspension {
            stiffness_n_per_m: b.element.stiffness_n_per_m,
            damping_n_s_per_m: Vector3::zeros(),
            from_frame: b.from_frame,
        })
        .collect();
    on_wheels.frame_mounts.clear();
    on_wheels
}

/// The relative difference between the response through the coupling matrix, D q0 (Courteille
/// et al. 2005), and the direct solve Z(ω)⁻¹ F; a failure where either is undefined (at a damped
/// frequency neither should be).
pub fn d_q0_error_vs_direct(
    a: &Assembled,
    omega_rad_per_s: f64,
    force: &ComplexVector12,
) -> Result<f64, TestCaseError> {
    let Some(c) = coupling_at(a, omega_rad_per_s, force) else {
        return Err(TestCaseError::fail("D undefined at a damped frequency"));
    };
    let Some(direct) = dynamic_stiffness(a, omega_rad_per_s).lu().solve(force) else {
        return Err(TestCaseError::fail("Z singular at a damped frequency"));
    };
    Ok((c.q - direct).norm() / direct.norm())
}
