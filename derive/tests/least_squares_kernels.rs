//! The least-squares kernels (Example III) against an independent numeric evaluation of the
//! residuals ψ1–ψ7 from the block formulas: J is stationary at the returned locations, (17d)
//! holds at every returned λ, the null-space basis annihilates the numeric Jacobian, and the
//! locations are the minimum-norm member in γ scaling.

// Index loops mirror the matrix formulas of the paper.
#![allow(clippy::needless_range_loop)]

use crate::common::{Lcg, coupling_roll_column, inertial_roll, roll_column};
use crate::generated::{KERNELS, KernelInfo, MAX_NULLITY, MAX_SOLVED, Problem};

fn sample(name: &str, rng: &mut Lcg) -> f64 {
    let stem = name.split('_').next().unwrap_or("");
    match stem {
        "kyy" => rng.range(2.0e5, 6.0e5),
        "kzz" => rng.range(4.0e5, 9.0e5),
        "kyz" => rng.range(-1.5e5, 1.5e5),
        "rx" | "ry" | "rz" => rng.range(-0.45, 0.45),
        "ix" => rng.range(1.8, 2.2),
        "ixy" => rng.range(-0.2, 0.2),
        "ixz" => rng.range(-0.5, 0.5),
        "s" => {
            let s = rng.range(0.1, 0.4);
            if rng.next() < 0.5 { -s } else { s }
        }
        _ => panic!("no sampler for {name}"),
    }
}

struct Case<'a> {
    k: &'a KernelInfo,
    values: Vec<f64>,
}

impl Case<'_> {
    fn get(&self, name: &str, x: &[f64]) -> f64 {
        if let Some(i) = self.k.solved.iter().position(|s| *s == name) {
            return x[i];
        }
        self.k
            .inputs
            .iter()
            .position(|s| *s == name)
            .map_or(0.0, |i| self.values[i])
    }

    /// ψ1–ψ7 at locations x and eigenvalue λ, from the block formulas.
    fn psi(&self, x: &[f64], lambda: f64) -> [f64; 7] {
        let g = |n: &str| self.get(n, x);
        let offset = [g("rx_g1g2"), g("ry_g1g2"), g("rz_g1g2")];
        let (mut ci, mut cii) = ([0.0; 6], [0.0; 6]);
        for i in 1..=self.k.n_mounts {
            let s = |stem: &str| g(&format!("{stem}_m{i}"));
            let kk = [
                [0.0, 0.0, 0.0],
                [0.0, s("kyy"), s("kyz")],
                [0.0, s("kyz"), s("kzz")],
            ];
            let r = [s("rx"), s("ry"), s("rz")];
            let (c1, _) = roll_column(&kk, r);
            let c2 = coupling_roll_column(&kk, r, offset);
            for row in 0..6 {
                ci[row] += c1[row];
                cii[row] += c2[row];
            }
        }
        let inertial = inertial_roll(lambda, g("ix_g1"), g("ixy_g1"), g("ixz_g1"));
        for row in 0..6 {
            ci[row] -= inertial[row];
        }
        [ci[1], ci[2], ci[4], ci[5], cii[3] - ci[3], cii[4], cii[5]]
    }

    fn scales(&self) -> Vec<f64> {
        self.k
            .solved
            .iter()
            .map(|s| self.get(&format!("s_{s}"), &[]))
            .collect()
    }
}

fn ls_kernels() -> impl Iterator<Item = &'static KernelInfo> {
    KERNELS
        .iter()
        .filter(|k| k.problem == Problem::LeastSquares)
}

#[test]
fn least_squares_kernels_return_stationary_minimum_norm_points_that_satisfy_17d() {
    for k in ls_kernels() {
        let n = k.solved.len();
        let mut checked = 0;
        for seed in 0..30 {
            let mut rng = Lcg::new(seed);
            let case = Case {
                k,
                values: k.inputs.iter().map(|nm| sample(nm, &mut rng)).collect(),
            };
            let sol = (k.eval)(&case.values).expect("valid input");
            assert!(!sol.singular, "{} seed {seed}", k.name);
            let mut basis = [[0.0; MAX_SOLVED]; MAX_NULLITY];
            let null = k.null_space.expect("rank deficient");
            assert!(null(&case.values, &mut basis).expect("valid input"));
            for (lambda, x) in sol.roots() {
                // ψ is affine in x: central differences give its Jacobian exactly.
                let psi0 = case.psi(x, lambda);
                let mut jac = vec![[0.0; 7]; n];
                for j in 0..n {
                    let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
                    xp[j] += 1e-3;
                    xm[j] -= 1e-3;
                    let (pp, pm) = (case.psi(&xp, lambda), case.psi(&xm, lambda));
                    for p in 0..7 {
                        jac[j][p] = (pp[p] - pm[p]) / 2e-3;
                    }
                }
                for j in 0..n {
                    let grad: f64 = (0..7).map(|p| jac[j][p] * psi0[p]).sum();
                    let scale: f64 =
                        (0..7).map(|p| (jac[j][p] * psi0[p]).abs()).sum::<f64>() + 1e-300;
                    assert!(
                        grad.abs() / scale < 1e-7,
                        "{} ∂J/∂{} = {grad:e}",
                        k.name,
                        k.solved[j]
                    );
                }
                // (17d): P4 = λ I_x1, i.e. row 4 of condition (i).
                let g = |nm: &str| case.get(nm, x);
                let mut p4 = 0.0;
                let mut p4_scale = 0.0;
                for i in 1..=k.n_mounts {
                    let s = |stem: &str| g(&format!("{stem}_m{i}"));
                    let terms = [
                        s("kyy") * s("rz") * s("rz"),
                        s("kzz") * s("ry") * s("ry"),
                        -2.0 * s("kyz") * s("ry") * s("rz"),
                    ];
                    p4 += terms.iter().sum::<f64>();
                    p4_scale += terms.iter().map(|t| t.abs()).sum::<f64>();
                }
                let row4 = p4 - lambda * g("ix_g1");
                assert!(row4.abs() / (p4_scale + (lambda * g("ix_g1")).abs()) < 1e-9);
                // Minimum norm in γ = r / s: γ is orthogonal to the null space in γ coordinates.
                let s = case.scales();
                for v in basis.iter().take(k.nullity) {
                    let dot: f64 = (0..n).map(|j| (x[j] / s[j]) * (v[j] / s[j])).sum();
                    let size: f64 = (0..n)
                        .map(|j| ((x[j] / s[j]) * (v[j] / s[j])).abs())
                        .sum::<f64>();
                    assert!(
                        dot.abs() <= 1e-9 * size.max(1e-300),
                        "{}: not minimum norm",
                        k.name
                    );
                }
                checked += 1;
            }
            // The basis lies in the null space of the numeric Jacobian of ψ (ψ is affine, so
            // central differences are exact up to rounding).
            let x0 = vec![0.0; n];
            let mut jac = vec![[0.0; 7]; n];
            for j in 0..n {
                let (mut xp, mut xm) = (x0.clone(), x0.clone());
                xp[j] += 1.0;
                xm[j] -= 1.0;
                let (pp, pm) = (case.psi(&xp, 0.0), case.psi(&xm, 0.0));
                for p in 0..7 {
                    jac[j][p] = (pp[p] - pm[p]) / 2.0;
                }
            }
            for v in basis.iter().take(k.nullity) {
                for p in 0..7 {
                    let jv: f64 = (0..n).map(|j| jac[j][p] * v[j]).sum();
                    let size: f64 = (0..n).map(|j| (jac[j][p] * v[j]).abs()).sum();
                    assert!(
                        jv.abs() <= 1e-9 * size.max(1e-300),
                        "{}: basis not null: row {p}: {jv:e} of {size:e}",
                        k.name
                    );
                }
                assert!(v[..n].iter().any(|c| c.abs() > 1e-12), "zero basis vector");
            }
        }
        assert!(checked >= 10, "{}: only {checked} real roots", k.name);
    }
}

#[test]
fn example_iii_registry_entry_reports_rank_four_nullity_three() {
    let k = crate::generated::find("least_squares_example_iii_n4").expect("Example III");
    assert_eq!(k.rank, 4);
    assert_eq!(k.nullity, 3);
    assert_eq!(k.fixed, &["rx_m1", "rz_m1", "rx_m2", "rx_m3", "rx_m4"]);
}
