//! The numeric solver on selections beyond mount locations: principal stiffnesses (K_mi linear in
//! k'', Eq. 5), mixed stiffness + location selections (degree three), fully populated K_mi
//! (mounts tilted in two angles), and the count of equations against unknowns that refuses a
//! selection before it is solved.

use crate::common;

use nalgebra::{DVector, Vector3};
use rollaxis::assembly::assemble;
use rollaxis::design::conditions::{condition_i, condition_i_scale};
use rollaxis::design::numeric::{self, Condition, NumericError, Selection, Solution};
use rollaxis::design::parameters::{GammaDesign, Unknown};
use rollaxis::design::polynomial::PolynomialMap;
use rollaxis::model::MountOrientation;

fn unknowns(names: &[&str]) -> Vec<Unknown> {
    names
        .iter()
        .map(|n| n.parse::<Unknown>().unwrap_or_else(|e| panic!("{e}")))
        .collect()
}

fn powertrain(names: &[&str]) -> Selection {
    Selection {
        condition: Condition::Powertrain,
        solved: unknowns(names),
    }
}

/// Table 1 with the powertrain mounts tilted in two angles: (30°, 12°, 5°) on mounts 1 and 3,
/// the negated angles on 2 and 4, so every K_mi is fully populated in Γ_TRA.
fn tilted() -> GammaDesign {
    let mut system = common::table1_like();
    for (i, m) in system.powertrain_mounts.iter_mut().enumerate() {
        let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
        m.element.orientation = MountOrientation::EulerTra {
            phi_rad: Vector3::new(30.0f64, 12.0, 5.0).map(|d| sign * d.to_radians()),
        };
    }
    GammaDesign::from_system(system).expect("γ defined")
}

/// (16a) on the assembled matrices of the solved design, relative to its terms.
fn residual_16a(s: &Solution) -> f64 {
    let a = assemble(&s.design.system());
    condition_i(&a, s.lambda).amax() / condition_i_scale(&a, s.lambda)
}

/// The tilted design at its lowest root of the five-location selection, and that root's λ.
fn decoupled_tilted() -> (GammaDesign, f64) {
    let five = powertrain(&["gy_m1", "gy_m2", "gy_m4", "gz_m2", "gz_m4"]);
    let located = numeric::solve(&tilted(), &five).expect("roots");
    (located[0].design.clone(), located[0].lambda)
}

#[test]
fn tilted_mounts_count_six_equations_and_refuse_four_locations() {
    let design = tilted();
    let four = powertrain(&["gy_m2", "gy_m4", "gz_m2", "gz_m4"]);
    let expected = NumericError::Overdetermined {
        condition: "powertrain",
        equations: 6,
        unknowns: 5,
    };
    assert_eq!(numeric::check(&design, &four), Err(expected.clone()));
    assert_eq!(numeric::solve(&design, &four), Err(expected));
    // The same selection in the mounting plane: row 1 of (16a) vanishes identically and the
    // selection is square.
    let plane = GammaDesign::from_system(common::table1_like()).expect("γ defined");
    assert_eq!(numeric::check(&plane, &four), Ok(()));
}

#[test]
fn tilted_mounts_with_five_locations_have_four_roots_two_real() {
    let design = tilted();
    let five = powertrain(&["gy_m1", "gy_m2", "gy_m4", "gz_m2", "gz_m4"]);
    let roots = numeric::roots(&design, &five).expect("solvable");
    let real = roots.solutions.len() + roots.discarded.non_positive;
    assert_eq!((real, roots.discarded.complex), (2, 2), "{roots:?}");
    for s in &roots.solutions {
        assert!(residual_16a(s) <= 1e-9, "{}", residual_16a(s));
        assert_eq!(s.rank, 5);
    }
}

/// At a decoupled design the design's own stiffnesses solve the stiffness selection: the solver
/// must give them back (one root: the equations are linear in k'').
#[test]
fn stiffness_unknowns_recover_the_stiffness_of_a_decoupled_design() {
    let (decoupled, lambda) = decoupled_tilted();
    let stiffness = powertrain(&[
        "ky_m2_n_per_m",
        "kz_m2_n_per_m",
        "ky_m4_n_per_m",
        "kz_m4_n_per_m",
        "kx_m1_n_per_m",
    ]);
    let found = numeric::solve(&decoupled, &stiffness).expect("roots");
    assert_eq!(found.len(), 1, "{found:?}");
    let s = &found[0];
    assert!(residual_16a(s) <= 1e-9);
    assert!((s.lambda - lambda).abs() <= 1e-9 * s.lambda);
    for (p, v) in stiffness.solved.iter().zip(&s.solved) {
        let own = decoupled.get(*p).expect("exists");
        assert!((v - own).abs() <= 1e-8 * own, "{p}: {v} vs {own}");
    }
    // Moving a stiffness off the decoupled value is seen: the same selection from there
    // returns the decoupled value again, not the start.
    let mut moved = decoupled.clone();
    moved.set(stiffness.solved[1], 1.3 * s.solved[1]);
    let again = numeric::solve(&moved, &stiffness).expect("roots");
    assert!((again[0].solved[1] - s.solved[1]).abs() <= 1e-8 * s.solved[1]);
}

/// A stiffness and the locations of the same mount make k r r terms (degree three): the decoupled
/// design is among the roots, every root satisfies (16a) on the model, and every root differs.
#[test]
fn a_mixed_stiffness_and_location_selection_finds_the_decoupled_design_among_its_roots() {
    let (decoupled, _) = decoupled_tilted();
    let mixed = powertrain(&[
        "gy_m2",
        "gz_m2",
        "ky_m2_n_per_m",
        "kz_m2_n_per_m",
        "kx_m2_n_per_m",
    ]);
    let roots = numeric::solve(&decoupled, &mixed).expect("roots");
    let own: Vec<f64> = mixed
        .solved
        .iter()
        .map(|p| decoupled.get(*p).expect("exists"))
        .collect();
    let hit = roots.iter().any(|s| {
        s.solved
            .iter()
            .zip(&own)
            .all(|(v, o)| (v - o).abs() <= 1e-7 * o.abs().max(1.0))
    });
    assert!(hit, "{own:?} not among {roots:?}");
    for s in &roots {
        assert!(residual_16a(s) <= 1e-9);
        assert!(
            s.solved[2..].iter().all(|k| *k > 0.0),
            "stiffness ≤ 0 returned"
        );
    }
}

/// K e4 of the assembled model in (gy_m2, gz_m2, kz_m2): degree three, and the polynomial
/// sampled on the lattice equals the model at random points far from the samples; a degree-two
/// sample of the same function does not (the k r r terms are real).
#[test]
fn the_sampled_degree_three_polynomial_is_the_models_own() {
    let design = tilted();
    let solved = unknowns(&["gy_m2", "gz_m2", "kz_m2_n_per_m"]);
    let k_e4 = |x: &[f64]| {
        let mut d = design.clone();
        for (p, v) in solved.iter().zip(x) {
            d.set(*p, *v);
        }
        DVector::from_column_slice(assemble(&d.system()).k_g1.column(3).as_slice())
    };
    let center: Vec<f64> = solved
        .iter()
        .map(|p| design.get(*p).expect("exists"))
        .collect();
    let scale = [1.0, 1.0, center[2]];
    let cubic = PolynomialMap::from_samples(&k_e4, &center, &scale, 3);
    let quadratic = PolynomialMap::from_samples(&k_e4, &center, &scale, 2);
    let mut quadratic_error = 0.0f64;
    for k in 0..20 {
        let t = f64::from(k);
        let x = [
            2.5 * (1.3 * t + 0.2).sin(),
            -1.7 * (0.7 * t + 1.1).cos(),
            center[2] * (1.0 + 0.9 * (2.1 * t).sin()),
        ];
        let direct = k_e4(&x);
        let size = direct.amax();
        let error = (cubic.eval(&cubic.z_of(&x)) - &direct).amax();
        assert!(error <= 1e-10 * size, "{error} of {size} at {x:?}");
        quadratic_error =
            quadratic_error.max((quadratic.eval(&quadratic.z_of(&x)) - &direct).amax() / size);
    }
    assert!(quadratic_error > 1e-3, "{quadratic_error}");
}

#[test]
fn too_many_unknowns_are_underdetermined_with_both_counts() {
    let plane = GammaDesign::from_system(common::table1_like()).expect("γ defined");
    let six = powertrain(&["gy_m2", "gy_m4", "gz_m2", "gz_m4", "kz_m2_n_per_m"]);
    let expected = NumericError::Underdetermined {
        condition: "powertrain",
        equations: 5,
        unknowns: 6,
    };
    assert_eq!(numeric::check(&plane, &six), Err(expected.clone()));
    let message = expected.to_string();
    assert!(
        message.contains("5 independent equations for 6 unknowns"),
        "{message}"
    );
}
