//! Modal analysis against hand-derived closed forms and the invariants of K φ = λ M φ.

use crate::common;

use nalgebra::{DMatrix, Vector3};
use proptest::prelude::*;
use rollaxis::analysis::modal::{self, ModalAnalysis};
use rollaxis::assembly::assemble;
use rollaxis::model::{
    Damping, FrameMount, MountElement, MountOrientation, Position, PowertrainMount, RigidBody,
    System, YAxisChoice,
};

fn aligned(k: Vector3<f64>) -> MountElement {
    MountElement {
        stiffness_n_per_m: k,
        orientation: MountOrientation::Inertial,
    }
}

fn diagonal_body(mass_kg: f64, moments: [f64; 3]) -> RigidBody {
    RigidBody::from_moments(mass_kg, moments, [0.0; 3])
}

fn system_with(
    powertrain: RigidBody,
    frame: RigidBody,
    powertrain_mounts: Vec<PowertrainMount>,
    frame_mounts: Vec<FrameMount>,
    r_g1_g2_m: Vector3<f64>,
) -> System {
    System {
        powertrain,
        frame,
        powertrain_mounts,
        frame_mounts,
        suspension: vec![],
        r_g1_g2: Position::inertial(r_g1_g2_m),
        y_axis: YAxisChoice::Horizontal,
        damping: Damping::default(),
    }
}

fn powertrain_mount(k: Vector3<f64>, r_g1_m: Vector3<f64>) -> PowertrainMount {
    PowertrainMount {
        element: aligned(k),
        from_powertrain: Some(Position::inertial(r_g1_m)),
        from_frame: None,
    }
}

fn eigenvalues(analysis: &ModalAnalysis) -> Vec<f64> {
    analysis
        .modes
        .iter()
        .map(|m| m.eigenvalue_rad2_per_s2)
        .collect()
}

fn assert_close_sets(actual: &[f64], expected: &[f64], rel: f64) {
    let mut expected = expected.to_vec();
    expected.sort_by(f64::total_cmp);
    assert_eq!(actual.len(), expected.len());
    let scale = expected.iter().fold(0.0_f64, |a, b| a.max(b.abs()));
    for (a, e) in actual.iter().zip(&expected) {
        assert!((a - e).abs() <= rel * scale, "{actual:?} vs {expected:?}");
    }
}

/// One mount at r = (0, 0, −h) under a body with principal axes along Γ'. Hand derivation: with
/// Δu = ε + θ × r = (εx − h θy, εy + h θx, εz), the strain energy ½ Σ k_j Δu_j² pairs (εy, θx)
/// and (εx, θy); det[[k − λm, k h], [k h, k h² − λ I]] = 0 gives λ = 0 or λ = k (1/m + h²/I),
/// εz gives λ = kz/m, θz is free.
#[test]
fn single_mount_below_the_cg_matches_the_closed_form() {
    let (m, ix, iy, iz) = (73.2, 1.9, 3.4, 3.3);
    let h = 0.28;
    let k = Vector3::new(3.1e5, 4.4e5, 8.4e5);
    let expected = [
        0.0,
        0.0,
        0.0,
        k.z / m,
        k.y * (1.0 / m + h * h / ix),
        k.x * (1.0 / m + h * h / iy),
    ];
    let powertrain = diagonal_body(m, [ix, iy, iz]);
    let r = Vector3::new(0.0, 0.0, -h);

    // The powertrain on a rigid frame is exactly this problem.
    let frame = diagonal_body(20.0, [1.0, 1.0, 1.0]);
    let a = assemble(&system_with(
        powertrain.clone(),
        frame,
        vec![powertrain_mount(k, r)],
        vec![],
        Vector3::zeros(),
    ));
    let rigid = modal::powertrain_on_rigid_frame(&a);
    assert_close_sets(&eigenvalues(&rigid), &expected, 1e-12);

    // Mode shape of the (εy, θx) mode from the first row: θx/εy = (λm − k)/(k h) = h m / I.
    let lambda_y = expected[4];
    let Some(mode) = rigid
        .modes
        .iter()
        .find(|md| (md.eigenvalue_rad2_per_s2 - lambda_y).abs() < 1e-9 * lambda_y)
    else {
        panic!("no mode at λ = {lambda_y}");
    };
    assert!((mode.shape[3] / mode.shape[1] - h * m / ix).abs() < 1e-9 * h * m / ix);
    assert!(
        mode.shape[0].abs() + mode.shape[2].abs() + mode.shape[4].abs() + mode.shape[5].abs()
            < 1e-9
    );

    // A very heavy, very stiffly held frame behaves as the rigid one: the six lowest coupled
    // modes converge to the closed form (the frame enters at relative order k_m/k_b ≈ 1e-8).
    let heavy = diagonal_body(1e6, [1e6, 1e6, 1e6]);
    let frame_mounts = [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)]
        .into_iter()
        .map(|(x, y)| FrameMount {
            element: aligned(Vector3::repeat(1e14)),
            from_frame: Position::inertial(Vector3::new(x, y, -0.1)),
        })
        .collect();
    let a = assemble(&system_with(
        powertrain,
        heavy,
        vec![powertrain_mount(k, r)],
        frame_mounts,
        Vector3::new(0.1, 0.0, -0.5),
    ));
    let coupled = modal::coupled(&a);
    assert_close_sets(&eigenvalues(&coupled)[..6], &expected, 1e-6);
    assert!(coupled.modes[6].eigenvalue_rad2_per_s2 > 1e3 * expected[5]);
}

/// A mount through both c.g.s and a frame mount under the frame c.g.: each translation is the
/// chain m1 – k1 – m2 – k2 – ground, m1 m2 λ² − (k1 m2 + (k1 + k2) m1) λ + k1 k2 = 0; rotations
/// are free. The sub-systems are k1/m1 (frame held) and (k1 + k2)/m2 (powertrain held).
#[test]
fn two_mass_chain_matches_the_closed_form() {
    let (m1, m2) = (73.2, 23.9);
    let k1 = Vector3::new(3.36e5, 5.0e5, 8.4e5);
    let k2 = Vector3::new(6.72e5, 9.0e5, 1.68e6);
    let powertrain = RigidBody {
        mass_kg: m1,
        inertia_kg_m2: common::table1_like().powertrain.inertia_kg_m2,
    };
    let frame = RigidBody {
        mass_kg: m2,
        inertia_kg_m2: common::table1_like().frame.inertia_kg_m2,
    };
    let system = system_with(
        powertrain,
        frame,
        vec![powertrain_mount(k1, Vector3::zeros())],
        vec![FrameMount {
            element: aligned(k2),
            from_frame: Position::inertial(Vector3::zeros()),
        }],
        Vector3::zeros(),
    );
    let a = assemble(&system);
    let mut coupled = vec![0.0; 6];
    let mut rigid_frame = vec![0.0; 3];
    let mut blocked = vec![0.0; 3];
    for j in 0..3 {
        let (a2, a1, a0) = (m1 * m2, -(k1[j] * m2 + (k1[j] + k2[j]) * m1), k1[j] * k2[j]);
        let root = (a1 * a1 - 4.0 * a2 * a0).sqrt();
        coupled.push((-a1 - root) / (2.0 * a2));
        coupled.push((-a1 + root) / (2.0 * a2));
        rigid_frame.push(k1[j] / m1);
        blocked.push((k1[j] + k2[j]) / m2);
    }
    assert_close_sets(&eigenvalues(&modal::coupled(&a)), &coupled, 1e-12);
    assert_close_sets(
        &eigenvalues(&modal::powertrain_on_rigid_frame(&a)),
        &rigid_frame,
        1e-12,
    );
    assert_close_sets(
        &eigenvalues(&modal::frame_with_powertrain_blocked(&a)),
        &blocked,
        1e-12,
    );
}

/// Four vertical-axis mounts in the plane of the c.g. at (±a, ±b, 0): by symmetry roll about x
/// is a mode, λ = 4 kz b² / Ix, so it must be found as the TRA roll mode with all its energy in
/// θx.
#[test]
fn symmetric_planar_layout_has_a_pure_roll_mode() {
    let (ix, a_m, b_m) = (1.9, 0.32, 0.2);
    let k = Vector3::new(3.0e5, 4.0e5, 8.0e5);
    let mounts = [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)]
        .into_iter()
        .map(|(sx, sy)| powertrain_mount(k, Vector3::new(sx * a_m, sy * b_m, 0.0)))
        .collect();
    let a = assemble(&system_with(
        diagonal_body(73.2, [ix, 3.4, 3.3]),
        diagonal_body(20.0, [1.0; 3]),
        mounts,
        vec![],
        Vector3::zeros(),
    ));
    let rigid = modal::powertrain_on_rigid_frame(&a);
    let Some(roll) = rigid.tra_roll_mode else {
        panic!("roll mode not identified: {rigid:?}");
    };
    let mode = &rigid.modes[roll];
    let expected = 4.0 * k.z * b_m * b_m / ix;
    assert!((mode.eigenvalue_rad2_per_s2 - expected).abs() < 1e-12 * expected);
    assert!((mode.energy_percent[3] - 100.0).abs() < 1e-9);
    assert_eq!(rigid.dof_labels[3], "g1.theta_x");
}

#[test]
fn free_system_has_six_zero_frequencies_and_no_nan() {
    let mut system = common::table1_like();
    system.frame_mounts.clear();
    let analysis = modal::coupled(&assemble(&system));
    let f = analysis.frequencies_hz();
    assert!(f.iter().all(|x| x.is_finite() && *x >= 0.0));
    assert!(f[..6].iter().all(|x| *x < 1e-5 * f[11]), "{f:?}");
    assert!(f[6] > 1e-2 * f[11]);
    for mode in &analysis.modes {
        assert!(mode.energy_percent.iter().all(|e| e.is_finite()));
    }
}

#[test]
fn table1_like_labels_and_roll_mode() {
    let a = assemble(&common::table1_like());
    let coupled = modal::coupled(&a);
    assert_eq!(coupled.dof_labels.len(), 12);
    assert_eq!(coupled.dof_labels[0], "g1.eps_x");
    assert_eq!(coupled.dof_labels[11], "g2.theta_z");
    assert_eq!(
        modal::frame_with_powertrain_blocked(&a).dof_labels[0],
        "g2.eps_x"
    );
    let Some(roll) = coupled.tra_roll_mode else {
        panic!("Example-I-like layout should have a roll-dominated mode");
    };
    let shares = &coupled.modes[roll].energy_percent;
    assert!(shares.iter().all(|s| *s <= shares[3]));
}

/// Invariants of one modal analysis against its own M and K.
fn check_modal_invariants(
    analysis: &ModalAnalysis,
    m: &DMatrix<f64>,
    k: &DMatrix<f64>,
) -> Result<(), TestCaseError> {
    let n = m.nrows();
    prop_assert_eq!(analysis.modes.len(), n);
    prop_assert_eq!(analysis.dof_labels.len(), n);
    let lambda_max = analysis.modes[n - 1].eigenvalue_rad2_per_s2;
    for (i, mode) in analysis.modes.iter().enumerate() {
        prop_assert!(mode.eigenvalue_rad2_per_s2 >= 0.0 && mode.frequency_hz.is_finite());
        let sum: f64 = mode.energy_percent.iter().sum();
        prop_assert!((sum - 100.0).abs() < 1e-9, "energy sums to {}", sum);
        let residual = k * &mode.shape - m * &mode.shape * mode.eigenvalue_rad2_per_s2;
        prop_assert!(residual.amax() <= 1e-9 * lambda_max * m.amax() * mode.shape.amax());
        for (j, other) in analysis.modes.iter().enumerate() {
            let product = mode.shape.dot(&(m * &other.shape));
            let expected = if i == j { 1.0 } else { 0.0 };
            prop_assert!(
                (product - expected).abs() < 1e-9,
                "φ{}ᵀ M φ{} = {}",
                i,
                j,
                product
            );
        }
    }
    prop_assert!(
        analysis
            .modes
            .windows(2)
            .all(|w| w[0].frequency_hz <= w[1].frequency_hz)
    );
    Ok(())
}

fn dense<const N: usize>(a: &nalgebra::SMatrix<f64, N, N>) -> DMatrix<f64> {
    DMatrix::from_column_slice(N, N, a.as_slice())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn modes_are_mass_normalised_eigenvectors_with_full_energy(system in common::random_system(false)) {
        let a = assemble(&system);
        check_modal_invariants(&modal::coupled(&a), &dense(&a.m), &dense(&a.k))?;
        check_modal_invariants(&modal::powertrain_on_rigid_frame(&a), &dense(&a.m_g1), &dense(&a.k_g1))?;
        check_modal_invariants(&modal::frame_with_powertrain_blocked(&a), &dense(&a.m_g2), &dense(&a.k_g2()))?;
    }

    #[test]
    fn eigenvalues_do_not_depend_on_the_y_axis_choice(mut system in common::random_system(true)) {
        system.y_axis = YAxisChoice::Horizontal;
        // Eigenvalues, not frequencies: a rigid-body mode's λ is round-off of order ε λ_max, and
        // the square root would magnify it far beyond any relative tolerance.
        let horizontal = eigenvalues(&modal::coupled(&assemble(&system)));
        system.y_axis = YAxisChoice::MinimalRotation;
        let minimal = eigenvalues(&modal::coupled(&assemble(&system)));
        for (h, m) in horizontal.iter().zip(&minimal) {
            prop_assert!((h - m).abs() <= 1e-9 * horizontal[11], "{:?} vs {:?}", horizontal, minimal);
        }
    }
}
