//! TRA alignment (30a–c): the derived conditions against the print, and every kernel solution
//! against an independent numeric inverse of the inertia matrices: the two TRA directions
//! (first columns of the inverses, Eq. 3) must be parallel.

// Index loops mirror the matrix formulas of the paper.
#![allow(clippy::needless_range_loop)]

use crate::common::{Lcg, M3};
use crate::generated::{ALIGNMENT_KERNELS, AlignmentInfo};
use rollaxis_derive::alignment::solve;
use rollaxis_derive::compare::alignment;

#[test]
fn derived_b1_b3_and_30a_c_agree_with_the_print() {
    for c in alignment() {
        assert!(
            c.verdict.agrees(),
            "{} {}",
            c.equation,
            c.verdict.describe()
        );
    }
}

#[test]
fn the_moment_ix_does_not_enter_and_cannot_be_an_unknown() {
    let err = solve(&[
        "tau".into(),
        "ix_g2_inertial".into(),
        "iy_g2_inertial".into(),
    ])
    .unwrap_err();
    assert!(err.contains("ix_g2_inertial"), "{err}");
}

/// Eq. (2b) matrix from the named entries.
fn inertia(get: &dyn Fn(&str) -> f64, g: &str) -> M3 {
    let e = |s: &str| get(&format!("{s}_{g}_inertial"));
    [
        [e("ix"), -e("ixy"), -e("ixz")],
        [-e("ixy"), e("iy"), -e("iyz")],
        [-e("ixz"), -e("iyz"), e("iz")],
    ]
}

/// First column of the inverse by Gauss–Jordan elimination (no adjugate involved).
fn tra_direction(m: &M3) -> [f64; 3] {
    let mut a = *m;
    let mut b = [1.0, 0.0, 0.0];
    for k in 0..3 {
        let p = (k..3)
            .max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))
            .unwrap_or(k);
        a.swap(k, p);
        b.swap(k, p);
        for i in 0..3 {
            if i != k {
                let f = a[i][k] / a[k][k];
                for j in 0..3 {
                    a[i][j] -= f * a[k][j];
                }
                b[i] -= f * b[k];
            }
        }
    }
    [b[0] / a[0][0], b[1] / a[1][1], b[2] / a[2][2]]
}

fn sample(name: &str, rng: &mut Lcg) -> f64 {
    if name.starts_with("ix_") || name.starts_with("iy_") || name.starts_with("iz_") {
        rng.range(2.0, 4.0)
    } else {
        rng.range(-0.4, 0.4)
    }
}

fn check(k: &AlignmentInfo) -> usize {
    let mut found = 0;
    for seed in 0..30 {
        let mut rng = Lcg::new(seed);
        let values: Vec<f64> = k.inputs.iter().map(|n| sample(n, &mut rng)).collect();
        let sol = (k.eval)(&values).expect("valid input");
        for s in sol.solutions() {
            let get = |n: &str| {
                if let Some(i) = k.unknowns.iter().position(|u| *u == n) {
                    return s[i];
                }
                k.inputs
                    .iter()
                    .position(|i| *i == n)
                    .map_or(0.0, |i| values[i])
            };
            let (d1, d2) = (
                tra_direction(&inertia(&get, "g1")),
                tra_direction(&inertia(&get, "g2")),
            );
            let cross = [
                d1[1] * d2[2] - d1[2] * d2[1],
                d1[2] * d2[0] - d1[0] * d2[2],
                d1[0] * d2[1] - d1[1] * d2[0],
            ];
            let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            let sine = norm(cross) / (norm(d1) * norm(d2));
            assert!(
                sine < 1e-9,
                "{} seed {seed}: directions not parallel (sin = {sine:e})",
                k.name
            );
            found += 1;
        }
    }
    found
}

#[test]
fn every_alignment_solution_makes_the_two_tra_directions_parallel() {
    for k in ALIGNMENT_KERNELS {
        assert!(check(k) >= 20, "{}: too few solutions", k.name);
    }
}

#[test]
fn alignment_kernels_flag_vanishing_denominators_instead_of_returning_nan() {
    // With I_x'y'_g2 = I_y'z'_g2 = 0 (the original frame) the set {τ, I_y', I_z'} has a zero
    // denominator (Appendix B): no solution, flagged as degenerate.
    let k = ALIGNMENT_KERNELS
        .iter()
        .find(|k| k.name == "align_tau_iy_iz")
        .expect("kernel");
    let values: Vec<f64> = k
        .inputs
        .iter()
        .map(|n| match *n {
            "ixy_g2_inertial" | "iyz_g2_inertial" => 0.0,
            n if n.starts_with("ix_") || n.starts_with("iy_") || n.starts_with("iz_") => 3.0,
            _ => 0.1,
        })
        .collect();
    let sol = (k.eval)(&values).expect("valid input");
    assert_eq!(sol.n_solutions, 0);
    assert!(sol.degenerate);
    assert!(sol.values.iter().flatten().all(|v| v.is_finite()));
}
