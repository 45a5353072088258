//! The singular-P theorem of Section 4.2: with the compatibility condition (20), condition (i)
//! forces P = 0, so (23) has no solution with λ ≠ 0 and full decoupling is impossible.
//! Every statement is checked on the conditions derived from the block formulas.

use rollaxis_derive::compatibility::{eq23_identity, eq23_rhs, skew_p, substitute};
use rollaxis_derive::conditions::{condition_i, condition_ii, in_mounting_plane};
use rollaxis_derive::dense::Dense;
use rollaxis_derive::model::Mount;
use rollaxis_derive::symbols::{Body, LAMBDA, MountSet, var};
use symbolica::prelude::*;

fn zero(e: &Atom) -> bool {
    e.expand().is_zero()
}

#[test]
fn singular_p_is_skew_symmetric_for_fully_populated_mounts() {
    let mounts = Mount::symbolic_set(MountSet::Powertrain, 4);
    let compat = substitute(&condition_ii(&mounts), &mounts);
    let sum = &compat.p_matrix + &compat.p_matrix.transpose();
    assert!(sum.is_zero(), "P + P^T = {:?}", sum.expanded());
    // The extracted matrix is exactly the printed layout of (23a) built from P1..P3.
    assert!((&compat.p_matrix - &skew_p(&compat.p)).is_zero());
}

#[test]
fn singular_p_determinant_vanishes_for_symbolic_entries() {
    let p = [var("p1"), var("p2"), var("p3")];
    assert!(zero(&skew_p(&p).det3()));
    // A generic 3×3 matrix is not singular: the determinant test can fail.
    let generic = Dense::from_fn(3, 3, |i, j| var(&format!("a{i}{j}")));
    assert!(!zero(&generic.det3()));
}

#[test]
fn singular_p_determinant_vanishes_for_the_derived_p() {
    let mounts = Mount::symbolic_set(MountSet::Powertrain, 4);
    let compat = substitute(&condition_ii(&mounts), &mounts);
    assert!(zero(&compat.p_matrix.det3()));
}

#[test]
fn singular_p_rows_1_to_3_of_16b_equal_rows_1_to_3_of_16a() {
    let mounts = Mount::symbolic_set(MountSet::Powertrain, 4);
    let ci = condition_i(&mounts, Body::Powertrain);
    let cii = condition_ii(&mounts);
    for row in 0..3 {
        assert!(zero(&(&cii[row] - &ci[row])), "row {}", row + 1);
        assert!(
            !zero(&ci[row]),
            "row {} must not be trivially zero",
            row + 1
        );
    }
    // Rows 4–6 differ before (20): they involve r_g2,mi.
    assert!(!zero(&(&cii[3] - &ci[3])));
}

#[test]
fn singular_p_entries_are_rows_1_to_3_of_condition_i_so_17a_c_force_p_zero() {
    let mounts = Mount::symbolic_set(MountSet::Powertrain, 4);
    let ci = condition_i(&mounts, Body::Powertrain);
    let compat = substitute(&condition_ii(&mounts), &mounts);
    for k in 0..3 {
        assert!(
            zero(&(&compat.p[k] - &ci[k])),
            "P{} vs (17{})",
            k + 1,
            ['a', 'b', 'c'][k]
        );
    }
}

#[test]
fn singular_p_eq23_identity_holds_for_fully_populated_mounts() {
    let mounts = Mount::symbolic_set(MountSet::Powertrain, 4);
    let ci = condition_i(&mounts, Body::Powertrain);
    let compat = substitute(&condition_ii(&mounts), &mounts);
    for (j, e) in eq23_identity(&compat, &ci, Body::Powertrain)
        .iter()
        .enumerate()
    {
        assert!(zero(e), "row {}: {e}", j + 4);
    }
}

#[test]
fn singular_p_eq23_identity_holds_per_mount_hence_for_any_n() {
    // One mount at a time: condition (i) minus its inertial part is a sum over mounts, so a
    // per-mount identity (with the inertial term added once) proves it for every N.
    for index in 1..=3 {
        let mount = vec![Mount::symbolic(MountSet::Powertrain, index)];
        let ci = condition_i(&mount, Body::Powertrain);
        let compat = substitute(&condition_ii(&mount), &mount);
        for e in eq23_identity(&compat, &ci, Body::Powertrain) {
            assert!(zero(&e));
        }
    }
    for n in [1, 2, 3, 5] {
        let mounts = Mount::symbolic_set(MountSet::Powertrain, n);
        let ci = condition_i(&mounts, Body::Powertrain);
        let compat = substitute(&condition_ii(&mounts), &mounts);
        for e in eq23_identity(&compat, &ci, Body::Powertrain) {
            assert!(zero(&e), "N = {n}");
        }
    }
}

#[test]
fn singular_p_eq23_identity_holds_in_the_mounting_plane() {
    let mounts = Mount::symbolic_set(MountSet::Powertrain, 4);
    let ci: Vec<Atom> = condition_i(&mounts, Body::Powertrain)
        .iter()
        .map(|e| in_mounting_plane(e, &mounts))
        .collect();
    let cii: Vec<Atom> = condition_ii(&mounts)
        .iter()
        .map(|e| in_mounting_plane(e, &mounts))
        .collect();
    assert!(zero(&ci[0]), "(17a) is null in the mounting plane");
    let compat = substitute(&cii, &mounts);
    assert!(zero(&compat.p[0]), "P1 vanishes in the mounting plane");
    for e in eq23_identity(&compat, &ci, Body::Powertrain) {
        assert!(zero(&e));
    }
}

#[test]
fn singular_p_forces_lambda_zero_for_positive_definite_inertia() {
    // With P = 0, (23) reads 0 = λ M_θ e_1. Its first row is λ e_1^T M_θ e_1 = λ I_x1, and
    // e_1^T M e_1 > 0 for every positive definite M, so λ = 0: no decoupled roll mode.
    let rhs = eq23_rhs(Body::Powertrain);
    let m = rollaxis_derive::model::inertia(Body::Powertrain);
    let quadratic_form = (&(&Dense::unit(3, 0).transpose() * &m) * &Dense::unit(3, 0))
        .at(0, 0)
        .clone();
    assert!(zero(&(rhs.at(0, 0) - &var(LAMBDA) * &quadratic_form)));
    let lhs_with_p_zero = &skew_p(&[Atom::num(0), Atom::num(0), Atom::num(0)])
        * &Dense::column(rollaxis_derive::compatibility::offset().to_vec());
    assert!(lhs_with_p_zero.is_zero());
}

#[test]
fn singular_p_every_step_of_the_reported_proof_holds() {
    // The steps the report prints and generation requires, computed by `theorem`: the tests
    // above check the same statements with controls that can fail.
    let steps = rollaxis_derive::theorem::singular_p_steps();
    assert_eq!(steps.len(), 7);
    for step in &steps {
        assert!(step.holds, "{}", step.statement);
    }
    let proof = rollaxis_derive::theorem::singular_p().expect("every step holds");
    assert!(proof.statements().eq(steps.iter().map(|s| s.statement)));
}
