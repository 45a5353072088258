//! The derivation against the paper's printed equations (typed in independently in
//! `printed`): symbolic equality where the print is right, and a named assertion of each
//! difference where it is not.

use rollaxis_derive::compare::{
    Comparison, Verdict, derived_varsigma, frame, frame_read, gamma_conditions, general_conditions,
    least_squares, normal_equations,
};
use rollaxis_derive::least_squares::{LeastSquares, derive};
use rollaxis_derive::printed;
use rollaxis_derive::problem::{FrameReading, coupling_against_known};
use rollaxis_derive::symbols::parse_expr;
use symbolica::prelude::*;

fn example_iii() -> LeastSquares {
    let solved = [
        "ry_m1", "ry_m2", "ry_m3", "ry_m4", "rz_m2", "rz_m3", "rz_m4",
    ]
    .map(String::from);
    derive(4, &solved).expect("derivation")
}

fn find<'a>(all: &'a [Comparison], name: &str) -> &'a Comparison {
    all.iter()
        .find(|c| c.equation == name)
        .unwrap_or_else(|| panic!("no comparison {name}"))
}

/// Asserts that `name` differs from the derivation by exactly `difference` (derived − factor ×
/// printed, the difference itself typed in here from the comparison, not from the paper).
fn assert_difference(all: &[Comparison], name: &str, factor: i64, difference: &str) {
    let c = find(all, name);
    let expected = parse_expr(difference);
    let actual = (&c.derived - &(Atom::num(factor) * &c.printed)).expand();
    assert!((&actual - &expected).expand().is_zero(), "{name}: {actual}");
    assert!(
        !c.verdict.agrees(),
        "{name} must be reported as a difference"
    );
}

#[test]
fn printed_17_18_21_22_28_agree_for_fully_populated_mounts() {
    for n in [3, 4] {
        for c in general_conditions(n) {
            assert!(
                c.verdict.agrees(),
                "N = {n}: {} {}",
                c.equation,
                c.verdict.describe()
            );
        }
    }
    let all = general_conditions(4);
    // (17c) is printed with both sides negated; the same equation.
    assert!(matches!(
        find(&all, "(17c)").verdict,
        Verdict::SameUpToFactor(_)
    ));
    assert!(matches!(find(&all, "(17d)").verdict, Verdict::Identical));
}

#[test]
fn printed_26_and_27_agree_up_to_sign_and_the_factor_rx_m0() {
    for c in gamma_conditions() {
        assert!(
            c.verdict.agrees(),
            "{} {}",
            c.equation,
            c.verdict.describe()
        );
    }
}

#[test]
fn printed_psi5_of_section_5_3_has_the_wrong_sign_on_ry_p3() {
    let all = least_squares(&example_iii());
    assert_difference(&all, "ψ5 (Section 5.3)", 1, "-2*ry_g1g2*P3");
    assert!(find(&all, "ψ5 (Appendix A, A-5)").verdict.agrees());
}

#[test]
fn printed_psi6_of_section_5_3_has_the_wrong_relative_sign_of_p5_and_rx_p3() {
    let all = least_squares(&example_iii());
    assert_difference(&all, "ψ6 (Section 5.3)", 1, "-2*P5");
    assert!(find(&all, "ψ6 (Appendix A, A-6)").verdict.agrees());
    for k in [1, 2, 3, 4, 7] {
        assert!(find(&all, &format!("ψ{k} (Section 5.3)")).verdict.agrees());
    }
}

#[test]
fn printed_29_and_a13_agree() {
    let all = least_squares(&example_iii());
    for c in all
        .iter()
        .filter(|c| c.equation.starts_with("(29") || c.equation.starts_with("(A-13)"))
    {
        assert!(
            c.verdict.agrees(),
            "{} {}",
            c.equation,
            c.verdict.describe()
        );
    }
}

#[test]
fn printed_a10_has_dp6_where_the_derivation_has_dp5() {
    let all = least_squares(&example_iii());
    assert_difference(&all, "(A-10) ς_n3", 1, "rx_g1g2*(dP6 - dP5)");
    for name in ["(A-8) ς_n0", "(A-9) ς_n2", "(A-11) ς_n5", "(A-12) ς_n6"] {
        assert!(find(&all, name).verdict.agrees(), "{name}");
    }
}

#[test]
fn printed_a14_a21_are_right_except_through_a10() {
    let ls = example_iii();
    // With the derived ς the combination formulas –(A-21) reproduce A_γ and Y_γ.
    for c in normal_equations(&ls, &derived_varsigma(&ls), "derived ς") {
        assert!(
            c.verdict.agrees(),
            "{} {}",
            c.equation,
            c.verdict.describe()
        );
    }
    // With ς exactly as printed every A_nj and Y_n is off ...
    let printed_all = normal_equations(&ls, &printed::varsigma(), "printed ς");
    assert!(printed_all.iter().all(|c| !c.verdict.agrees()));
    // ... and correcting alone repairs all of them.
    let mut repaired = printed::varsigma().to_vec();
    repaired[2] = derived_varsigma(&ls)[2].clone();
    for c in normal_equations(&ls, &repaired, "printed ς with (A-10) corrected") {
        assert!(
            c.verdict.agrees(),
            "{} {}",
            c.equation,
            c.verdict.describe()
        );
    }
}

#[test]
fn printed_31a_31b_have_the_opposite_sign_of_the_known_column() {
    let all = frame(4);
    assert_difference(&all, "(31a)", -1, "2*k24_g2m");
    assert_difference(&all, "(31b)", -1, "2*k34_g2m");
    for name in ["(31c)", "(31d)", "(31e)"] {
        assert!(find(&all, name).verdict.agrees(), "{name}");
    }
}

#[test]
fn coupling_stiffness_negates_the_translational_rows_of_the_known_column_only() {
    // Rows 1–3 of −K_g1,g2 q_TRA are −(K E_g2 e_x) for any K and independent r_g1, r_g2; the
    // rotational rows depend on r_g1,mi, so they are no multiple of K_g2,m q_TRA.
    let signs = coupling_against_known(2);
    assert_eq!(signs, [Some(-1), Some(-1), Some(-1), None, None, None]);
}

#[test]
fn printed_31_is_the_frame_condition_with_the_coupling_stiffness_in_the_translational_rows() {
    let all = frame_read(4, FrameReading::CouplingTranslation);
    assert_eq!(all.len(), 5);
    for c in &all {
        assert!(
            c.verdict.agrees(),
            "{} {}",
            c.equation,
            c.verdict.describe()
        );
    }
}
