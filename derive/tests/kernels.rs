//! The generated kernels against an independent numeric evaluation of the block formulas:
//! every real root must make the residuals of (16a) — or of the frame conditions (31) — vanish.
//! Also: kernels with interchanged solved sets reproduce each other, and bad input is reported.

// Index loops mirror the matrix formulas of the paper.
#![allow(clippy::needless_range_loop)]

use crate::common::{Lcg, inertial_roll, roll_column};
use crate::generated::{KERNELS, KernelError, KernelInfo, Problem, find};

fn sample(name: &str, rng: &mut Lcg) -> f64 {
    let stem = name.split('_').next().unwrap_or("");
    match stem {
        "kxx" | "kyy" => rng.range(2.0e5, 6.0e5),
        "kzz" => rng.range(4.0e5, 9.0e5),
        "kyz" => rng.range(-1.5e5, 1.5e5),
        "rx" | "ry" | "rz" => rng.range(-0.45, 0.45),
        "ix" => rng.range(1.8, 2.2),
        "ixy" => rng.range(-0.2, 0.2),
        "ixz" => rng.range(-0.5, 0.5),
        "k24" | "k34" => rng.range(-2.0e4, 2.0e4),
        "k44" | "k54" | "k64" => rng.range(-5.0e3, 5.0e3),
        _ => panic!("no sampler for input {name}"),
    }
}

fn inputs(k: &KernelInfo, seed: u64) -> Vec<f64> {
    let mut rng = Lcg::new(seed);
    k.inputs.iter().map(|n| sample(n, &mut rng)).collect()
}

fn lookup(k: &KernelInfo, values: &[f64], solved: &[f64], name: &str) -> f64 {
    if let Some(i) = k.solved.iter().position(|s| *s == name) {
        return solved[i];
    }
    k.inputs
        .iter()
        .position(|s| *s == name)
        .map_or(0.0, |i| values[i])
}

/// Residual rows 1–6 of the roll condition, divided by the magnitude of their terms.
fn relative_residual(k: &KernelInfo, values: &[f64], lambda: f64, solved: &[f64]) -> f64 {
    let frame = matches!(k.problem, Problem::Frame | Problem::FramePrinted);
    let (letter, body) = if frame { ('b', "g2") } else { ('m', "g1") };
    let get = |n: &str| lookup(k, values, solved, n);
    let mut total = [0.0; 6];
    let mut scale = 0.0;
    for i in 1..=k.n_mounts {
        let s = |stem: &str| get(&format!("{stem}_{letter}{i}"));
        let kk = [
            [s("kxx"), 0.0, 0.0],
            [0.0, s("kyy"), s("kyz")],
            [0.0, s("kyz"), s("kzz")],
        ];
        let (col, sc) = roll_column(&kk, [s("rx"), s("ry"), s("rz")]);
        for r in 0..6 {
            total[r] += col[r];
        }
        scale += sc;
    }
    let inertial = inertial_roll(
        lambda,
        get(&format!("ix_{body}")),
        get(&format!("ixy_{body}")),
        get(&format!("ixz_{body}")),
    );
    scale += inertial.iter().map(|v| v.abs()).sum::<f64>();
    for r in 0..6 {
        total[r] -= inertial[r];
        if frame && r > 0 {
            // The print's (31a, b) carry K^24_g2,m, K^34_g2,m with the sign opposite to the
            // model's frame rows; (31c–e) with the model's.
            let printed_sign = if k.problem == Problem::FramePrinted && r < 3 {
                -1.0
            } else {
                1.0
            };
            let known = printed_sign * get(&format!("k{}4_g2m", r + 1));
            total[r] += known;
            scale += known.abs();
        }
    }
    total.iter().map(|v| v.abs()).fold(0.0, f64::max) / scale
}

#[test]
fn every_real_root_of_every_closed_form_kernel_satisfies_its_conditions() {
    for k in KERNELS
        .iter()
        .filter(|k| k.problem != Problem::LeastSquares)
    {
        let mut checked = 0;
        for seed in 0..40 {
            let values = inputs(k, seed);
            let sol = (k.eval)(&values).expect("valid input");
            assert!(!sol.singular, "{} seed {seed} singular", k.name);
            for (lambda, x) in sol.roots() {
                let res = relative_residual(k, &values, lambda, x);
                assert!(
                    res < 1e-9,
                    "{} seed {seed}: λ = {lambda}, residual {res:e}",
                    k.name
                );
                // The check has teeth: a slightly wrong λ leaves a visible residual.
                let off = relative_residual(k, &values, lambda * (1.0 + 1e-4) + 1e-3, x);
                assert!(
                    off > 1e3 * res.max(1e-15),
                    "{}: residual insensitive to λ",
                    k.name
                );
                checked += 1;
            }
        }
        assert!(
            checked >= 20,
            "{}: only {checked} real roots in 40 samples",
            k.name
        );
    }
}

#[test]
fn refined_roots_are_backward_stable() {
    // The Newton step after the closed form leaves residuals at rounding level on every root.
    // The closed form alone reaches ~5e-14 on the worst of these samples, 2e-11 for
    // `cond_i_front_y_rear_z_n4` (and 2e-9 on designs drawn from the model).
    for k in KERNELS
        .iter()
        .filter(|k| k.problem != Problem::LeastSquares)
    {
        let mut worst = 0.0f64;
        for seed in 0..20_000 {
            let values = inputs(k, seed);
            let sol = (k.eval)(&values).expect("valid input");
            for (lambda, x) in sol.roots() {
                worst = worst.max(relative_residual(k, &values, lambda, x));
            }
        }
        assert!(worst < 1e-14, "{}: worst residual {worst:e}", k.name);
    }
}

#[test]
fn interchanged_selections_reproduce_each_other() {
    // Solve Example II, then give its answer for mounts 2 and 4 to the kernel that solves
    // mounts 1 and 3: it must return the original mounts 1 and 3 at the same λ.
    let a = find("cond_i_example_ii_n4").expect("kernel");
    let b = find("cond_i_odd_mounts_n4").expect("kernel");
    let mut reproduced = 0;
    for seed in 0..20 {
        let values = inputs(a, 100 + seed);
        let sol = (a.eval)(&values).expect("valid input");
        for (lambda, x) in sol.roots() {
            let b_inputs: Vec<f64> = b.inputs.iter().map(|n| lookup(a, &values, x, n)).collect();
            let sol_b = (b.eval)(&b_inputs).expect("valid input");
            let hit = sol_b
                .roots()
                .find(|(l, _)| ((l - lambda) / lambda).abs() < 1e-8);
            let Some((_, xb)) = hit else {
                panic!("seed {seed}: λ = {lambda} not reproduced: {sol_b:?}");
            };
            for (name, v) in b.solved.iter().zip(xb) {
                let original = lookup(a, &values, x, name);
                assert!((v - original).abs() < 1e-8, "{name}: {v} vs {original}");
            }
            reproduced += 1;
        }
    }
    assert!(reproduced >= 10);
}

#[test]
fn bad_input_is_an_error_and_degenerate_input_is_flagged_not_nan() {
    let k = find("cond_i_example_ii_n4").expect("kernel");
    assert_eq!(
        (k.eval)(&[1.0; 3]),
        Err(KernelError::InputLength {
            expected: k.inputs.len(),
            got: 3
        })
    );
    let mut values = inputs(k, 7);
    values[4] = f64::NAN;
    assert_eq!(
        (k.eval)(&values),
        Err(KernelError::NonFiniteInput { index: 4 })
    );
    let zeros = vec![0.0; k.inputs.len()];
    let sol = (k.eval)(&zeros).expect("valid input");
    assert!(sol.singular && sol.n_roots == 0);
    assert!(
        sol.lambda_rad2_per_s2
            .iter()
            .chain(sol.positions_m.iter().flatten())
            .all(|v| v.is_finite())
    );
}

#[test]
fn registry_lists_the_paper_selections_with_their_sets() {
    let ii = find("cond_i_example_ii_n4").expect("Example II");
    assert_eq!(ii.solved, &["ry_m2", "ry_m4", "rz_m2", "rz_m4"]);
    assert_eq!(
        ii.fixed,
        &[
            "rx_m1", "ry_m1", "rz_m1", "rx_m2", "rx_m3", "ry_m3", "rz_m3", "rx_m4"
        ]
    );
    let iv = find("frame_example_iv_n4").expect("Example IV");
    assert_eq!(iv.problem, Problem::Frame);
    assert_eq!(iv.solved, &["ry_b2", "ry_b4", "rz_b2", "rz_b4"]);
    let printed = find("frame_example_iv_printed_n4").expect("Example IV as printed");
    assert_eq!(printed.problem, Problem::FramePrinted);
    assert_eq!(printed.solved, iv.solved);
    for k in KERNELS {
        assert_eq!(k.rank + k.nullity, k.solved.len(), "{}", k.name);
        assert!(k.operation_count.total() > 0);
    }
}
