//! TRA alignment (Section 6.1, B7–B9): the solutions make the TRA directions of Eq. (3) parallel,
//! agree with the printed equations where those can be solved by hand, and are all found.

use crate::common;

use nalgebra::{Matrix2, Matrix3, Rotation3, Vector2, Vector3};
use proptest::prelude::*;
use rollaxis::design::alignment::{
    AlignedFrame, Alignment, AlignmentError, AlignmentUnknown, Inertia, tra_adjugate_column,
};
use rollaxis::design_file;
use rollaxis::model::YAxisChoice;
use rollaxis::transform::TraFrame;

use AlignmentUnknown::{Ix2, Ixy2, Ixz2, Iy2, Iyz2, Iz2, Tau};

fn axis(inertia: &Matrix3<f64>) -> Vector3<f64> {
    TraFrame::from_inertia(inertia, YAxisChoice::Horizontal).tra_axis_inertial()
}

fn table1() -> (Matrix3<f64>, Inertia) {
    let s = design_file::default_system();
    (
        s.powertrain.inertia_kg_m2,
        Inertia::from_matrix(&s.frame.inertia_kg_m2),
    )
}

fn alignment(
    powertrain: Matrix3<f64>,
    frame: Inertia,
    tau: Option<f64>,
    unknowns: [AlignmentUnknown; 3],
) -> Alignment {
    Alignment {
        powertrain_inertia_kg_m2: powertrain,
        frame,
        tau,
        unknowns,
    }
}

/// Each solution: the two TRA axes are parallel (Eq. 3) and the unsolved entries are untouched.
fn assert_aligned(problem: &Alignment, solutions: &[AlignedFrame]) {
    let powertrain_axis = axis(&problem.powertrain_inertia_kg_m2);
    for s in solutions {
        let frame_axis = axis(&s.frame.matrix());
        // 1e-12 for a frame inertia of the powertrain's size; a solution with far larger products
        // of inertia (τ → 0) carries rounding in proportion to them.
        let scale = (s.frame.matrix().amax() / problem.powertrain_inertia_kg_m2.amax()).max(1.0);
        assert!(
            powertrain_axis.cross(&frame_axis).norm() <= 1e-12 * scale,
            "{s:?}: axes {powertrain_axis} vs {frame_axis}"
        );
        assert!(s.residual <= 1e-12 * scale, "{s:?}");
        assert_eq!(s.positive_definite, s.frame.matrix().cholesky().is_some());
        let entries = |f: &Inertia| [f.ix, f.iy, f.iz, f.ixy, f.ixz, f.iyz];
        let names = [Ix2, Iy2, Iz2, Ixy2, Ixz2, Iyz2];
        for ((name, before), after) in names
            .iter()
            .zip(entries(&problem.frame))
            .zip(entries(&s.frame))
        {
            if !problem.unknowns.contains(name) {
                assert_eq!(before, after, "{name} is not solved");
            }
        }
        if let Some(t) = problem.tau {
            assert_eq!(s.tau, t);
        }
    }
}

#[test]
fn the_adjugate_column_is_b1_to_b3_and_parallel_to_the_inverse_column() {
    let (powertrain, frame) = table1();
    for m in [powertrain, frame.matrix()] {
        let i = Inertia::from_matrix(&m);
        // (B1)–(B3) as printed.
        let printed = Vector3::new(
            i.iy * i.iz - i.iyz * i.iyz,
            i.ixz * i.iyz + i.ixy * i.iz,
            i.ixy * i.iyz + i.ixz * i.iy,
        );
        let derived = tra_adjugate_column(&m);
        assert!((derived - printed).amax() <= 1e-14 * printed.amax());
        let inverse = m.try_inverse().expect("positive definite");
        let from_inverse = inverse.column(0) * m.determinant();
        assert!((derived - from_inverse).amax() <= 1e-12 * printed.amax());
    }
}

/// {τ, I_x'y'_g2, I_x'z'_g2} by hand from the print: (B7) gives τ, then (B8)–(B9) are linear.
#[test]
fn tau_ixy_ixz_matches_the_hand_solution_of_the_printed_equations() {
    let (powertrain, frame) = table1();
    let c = Inertia::from_matrix(&powertrain);
    let problem = alignment(powertrain, frame, None, [Tau, Ixy2, Ixz2]);
    let solutions = problem.solve().expect("solvable");
    assert_eq!(solutions.len(), 1);
    assert_aligned(&problem, &solutions);
    let f = frame;
    let tau = (c.iy * c.iz - c.iyz * c.iyz) / (f.iy * f.iz - f.iyz * f.iyz);
    let rhs = Vector2::new(c.ixz * c.iyz + c.ixy * c.iz, c.ixy * c.iyz + c.ixz * c.iy) / tau;
    let products = Matrix2::new(f.iz, f.iyz, f.iyz, f.iy)
        .lu()
        .solve(&rhs)
        .expect("regular");
    let s = &solutions[0];
    assert!((s.tau - tau).abs() <= 1e-12 * tau);
    assert!((s.frame.ixy - products[0]).abs() <= 1e-12 * products.amax());
    assert!((s.frame.ixz - products[1]).abs() <= 1e-12 * products.amax());
}

/// {I_y'z'_g2, τ, I_x'z'_g2} with I_x'y'_g2 = 0 (the Table 1 frame): (B9) gives I_x'z' τ,
/// (B8) then I_y'z', (B7) τ: exactly one solution.
#[test]
fn iyz_tau_ixz_has_exactly_the_hand_solution() {
    let (powertrain, frame) = table1();
    assert_eq!(frame.ixy, 0.0);
    let c = tra_adjugate_column(&powertrain);
    let problem = alignment(powertrain, frame, None, [Iyz2, Tau, Ixz2]);
    let solutions = problem.solve().expect("solvable");
    assert_eq!(solutions.len(), 1);
    assert_aligned(&problem, &solutions);
    let iyz = c[1] * frame.iy / c[2];
    let s_tau = (frame.iy * frame.iz - iyz * iyz) / c[0];
    let s = &solutions[0];
    assert!((s.frame.iyz - iyz).abs() <= 1e-12 * iyz.abs());
    assert!((1.0 / s.tau - s_tau).abs() <= 1e-12 * s_tau.abs());
}

#[test]
fn every_solution_of_other_triples_aligns_the_axes() {
    let (powertrain, frame) = table1();
    for (unknowns, tau) in [
        ([Iyz2, Tau, Ixz2], None),
        ([Tau, Iyz2, Iy2], None),
        ([Iy2, Iz2, Iyz2], Some(0.5)),
        ([Ixz2, Iyz2, Iz2], Some(2.0)),
        ([Tau, Ixz2, Iz2], None),
    ] {
        let problem = alignment(powertrain, frame, tau, unknowns);
        match problem.solve() {
            Ok(solutions) => assert_aligned(&problem, &solutions),
            Err(AlignmentError::NoRealSolution { .. }) => {}
            Err(e) => panic!("{unknowns:?}: {e}"),
        }
    }
}

#[test]
fn unknowns_that_cannot_be_solved_are_refused_by_name() {
    let (powertrain, frame) = table1();
    assert_eq!(
        alignment(powertrain, frame, None, [Tau, Ix2, Ixz2]).solve(),
        Err(AlignmentError::DoesNotEnter(Ix2))
    );
    assert_eq!(
        alignment(powertrain, frame, None, [Ixy2, Ixz2, Iyz2]).solve(),
        Err(AlignmentError::TauNotGiven)
    );
    assert_eq!(
        alignment(powertrain, frame, None, [Tau, Ixz2, Tau]).solve(),
        Err(AlignmentError::Repeated(Tau))
    );
}

/// An aligned frame is a fixed point: aligning it again needs τ unchanged and no other product.
#[test]
fn aligning_an_aligned_frame_changes_nothing() {
    let (powertrain, frame) = table1();
    let first = alignment(powertrain, frame, None, [Tau, Ixy2, Ixz2])
        .solve()
        .expect("solvable");
    let again = alignment(powertrain, first[0].frame, None, [Tau, Ixy2, Ixz2])
        .solve()
        .expect("solvable");
    assert_eq!(again.len(), 1);
    assert!((again[0].tau - first[0].tau).abs() <= 1e-12 * first[0].tau);
    assert!((again[0].frame.ixz - first[0].frame.ixz).abs() <= 1e-12);
    assert!((again[0].frame.ixy - first[0].frame.ixy).abs() <= 1e-12);
}

fn body_inertia() -> impl Strategy<Value = Matrix3<f64>> {
    (
        0.2..1.5f64,
        0.2..1.5f64,
        0.2..1.5f64,
        -3.0..3.0f64,
        -3.0..3.0f64,
        -3.0..3.0f64,
    )
        .prop_map(|(a, b, c, r1, r2, r3)| {
            common::box_body(
                50.0,
                Vector3::new(a, b, c),
                Rotation3::new(Vector3::new(r1, r2, r3)),
            )
            .inertia_kg_m2
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// Random physical bodies: every real solution of any of these triples makes the axes parallel.
    #[test]
    fn random_bodies_align(
        powertrain in body_inertia(),
        frame in body_inertia(),
        which in 0..3usize,
    ) {
        let unknowns = [[Tau, Ixy2, Ixz2], [Iyz2, Tau, Ixz2], [Tau, Iy2, Ixy2]][which];
        let problem = alignment(powertrain, Inertia::from_matrix(&frame), None, unknowns);
        match problem.solve() {
            Ok(solutions) => {
                // With τ fixed by (B7), (B8)–(B9) are linear in the two products with the
                // positive-definite matrix [[Iz, Iyz], [Iyz, Iy]]: exactly one solution.
                prop_assert!(which != 0 || solutions.len() == 1);
                assert_aligned(&problem, &solutions);
            }
            Err(AlignmentError::NoRealSolution { .. }) if which != 0 => {}
            Err(e) => prop_assert!(false, "{e}"),
        }
    }
}
