//! Appendix A: the least-squares normal equations of Example III are rank deficient. ψ depends
//! on the solved locations only through P2, P3, P5, P6, so A = D^T L^T L D has rank 4.

use rollaxis_derive::dense::Dense;
use rollaxis_derive::least_squares::derive;
use rollaxis_derive::linalg::{at_rational_point, generic_rank};
use symbolica::prelude::*;

fn example_iii() -> Vec<String> {
    [
        "ry_m1", "ry_m2", "ry_m3", "ry_m4", "rz_m2", "rz_m3", "rz_m4",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}

fn dense(rows: &[Vec<Atom>]) -> Dense {
    Dense::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j].clone())
}

#[test]
fn normal_matrix_factors_through_the_four_p_sums() {
    let ls = derive(4, &example_iii()).expect("derivation");
    let d = dense(&ls.d);
    let l = dense(&ls.l);
    let a = dense(&ls.a);
    assert_eq!((d.rows(), d.cols()), (4, 7));
    assert_eq!((l.rows(), l.cols()), (7, 4));
    let lt_l = &l.transpose() * &l;
    let factored = &(&d.transpose() * &lt_l) * &d;
    assert!((&a - &factored).is_zero(), "A = D^T L^T L D");
    // L^T L is invertible (L contains the identity rows ψ1–ψ4 up to sign), so rank A = rank D.
    let det = generic_rank(
        &(0..4)
            .map(|i| (0..4).map(|j| lt_l.at(i, j).clone()).collect())
            .collect::<Vec<_>>(),
    )
    .expect("rank");
    assert_eq!(det, 4);
}

#[test]
fn generation_checks_the_factorisation_and_refuses_a_wrong_normal_matrix() {
    // `theorem::normal_equations_factor` is what `gen` requires before the report states it.
    let mut ls = derive(4, &example_iii()).expect("derivation");
    assert!(rollaxis_derive::theorem::normal_equations_factor(&ls).is_ok());
    ls.a[0][0] = &ls.a[0][0] + &Atom::num(1);
    let err = rollaxis_derive::theorem::normal_equations_factor(&ls).expect_err("A was changed");
    assert!(err.contains("A = D^T L^T L D"), "{err}");
}

#[test]
fn example_iii_has_rank_four_and_a_three_dimensional_null_space() {
    let ls = derive(4, &example_iii()).expect("derivation");
    assert_eq!(ls.rank, 4);
    assert_eq!(ls.null_basis.len(), 3);
    let d = dense(&ls.d);
    let a = dense(&ls.a);
    for v in &ls.null_basis {
        let col = Dense::column(v.clone());
        for e in (&d * &col).entries().iter().chain((&a * &col).entries()) {
            assert!(
                e.together().expand().is_zero(),
                "not in the null space: {e}"
            );
        }
    }
}

#[test]
fn normal_matrix_has_rank_four_at_a_rational_point_hence_generically() {
    // Rank at a point bounds the generic rank from below; the factorisation bounds it above.
    let ls = derive(4, &example_iii()).expect("derivation");
    let point = at_rational_point(&ls.a);
    assert!(
        point
            .iter()
            .flatten()
            .all(|e| e.get_all_symbols(false).is_empty())
    );
    assert_eq!(generic_rank(&point).expect("rank"), 4);
}
