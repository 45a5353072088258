//! Sensitivities by implicit differentiation against central differences of re-solved designs:
//! the perturbed design is solved again from scratch (kernel or numeric solver), its root nearest
//! to the nominal one matched, and (λ, u) differenced. Agreement to 1e-6 relative to the size of
//! the derivative (in units of the parameter's step scale and of λ and γ), on roots whose
//! Jacobian is well conditioned.

use rollaxis::design::numeric::{Condition, Selection};
use rollaxis::design::parameters::{GammaDesign, Unknown};
use rollaxis::design::perturb;
use rollaxis::design::presets;
use rollaxis::design::sensitivity::{self, SensitivityError};
use rollaxis::design::solver;
use rollaxis::sweep::parameter::SweepParameter;
use rollaxis::sweep::random;

/// (λ, u) of every root of `selection` on `design`.
fn roots(design: &GammaDesign, selection: &Selection, numeric: bool) -> Vec<(f64, Vec<f64>)> {
    let solved = if numeric {
        solver::solve_numeric(design, selection)
    } else {
        solver::solve(design, selection, false)
    }
    .unwrap_or_else(|e| panic!("{e}"));
    solved
        .solutions
        .into_iter()
        .map(|s| (s.lambda, s.solved))
        .collect()
}

fn nearest(roots: &[(f64, Vec<f64>)], lambda: f64) -> (f64, Vec<f64>) {
    roots
        .iter()
        .min_by(|a, b| (a.0 - lambda).abs().total_cmp(&(b.0 - lambda).abs()))
        .cloned()
        .unwrap_or_else(|| panic!("no root near λ = {lambda}"))
}

/// `design` with the solved values of a root in place.
fn with_solved(design: &GammaDesign, selection: &Selection, solved: &[f64]) -> GammaDesign {
    let mut at = design.clone();
    for (u, v) in selection.solved.iter().zip(solved) {
        at.set(*u, *v);
    }
    at
}

/// λ of the lowest root (kernel) and the design there.
fn lowest_root(design: &GammaDesign, selection: &Selection) -> (f64, GammaDesign) {
    let (lambda, solved) = roots(design, selection, false)[0].clone();
    (lambda, with_solved(design, selection, &solved))
}

/// Example IV on the lowest Example II root, as `presets` builds it.
fn example_iv() -> presets::Preset {
    let lowest = presets::example_iv_powertrain_on(&presets::example_i()).expect("Example II");
    presets::example_iv(&lowest)
}

/// Compares the implicit derivatives of every root with central differences of re-solved
/// designs for `parameters` (all fixed ones when empty); returns the worst relative error.
fn compare(
    design: &GammaDesign,
    selection: &Selection,
    numeric: bool,
    only: &[SweepParameter],
) -> f64 {
    let parameters = if only.is_empty() {
        sensitivity::fixed_parameters(design, selection)
    } else {
        only.to_vec()
    };
    let mut worst = 0.0f64;
    let mut compared = 0;
    for (lambda, solved) in roots(design, selection, numeric) {
        let at = with_solved(design, selection, &solved);
        let s = sensitivity::at_root(&at, selection, lambda, &parameters)
            .unwrap_or_else(|e| panic!("{e}"));
        if s.condition_number > 1e6 {
            continue;
        }
        compared += 1;
        let u_scale: Vec<f64> = solved.iter().map(|v| v.abs().max(1.0)).collect();
        let rows: Vec<(f64, Vec<f64>, Vec<f64>)> = s
            .parameters
            .iter()
            .map(|p| {
                // Step: 2e-5 of the parameter's scale: the re-solved difference is only O(h²) accurate
                // (products of inertia turn Γ_TRA; their second derivatives are large).
                let h = 0.02 * perturb::step(&at, p.parameter, p.value);
                let solve_at = |v: f64| {
                    let mut d = at.clone();
                    perturb::set(&mut d, p.parameter, v);
                    nearest(&roots(&d, selection, numeric), lambda)
                };
                let (lp, up) = solve_at(p.value + h);
                let (lm, um) = solve_at(p.value - h);
                let unit = h * 1e3;
                let mut implicit = vec![p.d_lambda * unit / lambda];
                let mut differenced = vec![(lp - lm) / (2.0 * h) * unit / lambda];
                for j in 0..solved.len() {
                    implicit.push(p.d_solved[j] * unit / u_scale[j]);
                    differenced.push((up[j] - um[j]) / (2.0 * h) * unit / u_scale[j]);
                }
                let size = differenced.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                (size, implicit, differenced)
            })
            .collect();
        let largest = rows.iter().fold(0.0f64, |m, r| m.max(r.0));
        for ((size, implicit, differenced), p) in rows.into_iter().zip(&s.parameters) {
            let floor = size.max(1e-3 * largest);
            for (a, b) in implicit.iter().zip(&differenced) {
                let e = (a - b).abs() / floor;
                assert!(e <= 1e-6, "{}: implicit {a} vs re-solved {b}", p.parameter);
                worst = worst.max(e);
            }
        }
    }
    assert!(compared > 0, "no well-conditioned root to compare");
    worst
}

#[test]
fn example_ii_kernel_roots_on_random_designs_match_re_solved_differences() {
    let key = random::stream_key(15, 1);
    for i in 0..3 {
        let mut preset = presets::example_ii();
        let d = &mut preset.design;
        let draw = |k: u64| random::unit(key, 8 * i + k);
        d.set("gy_m3".parse::<Unknown>().unwrap(), 0.5 + 0.5 * draw(0));
        d.set("gz_m3".parse::<Unknown>().unwrap(), 0.6 + 0.6 * draw(1));
        for (name, k) in [("kz_m2_n_per_m", 2), ("ky_m3_n_per_m", 3)] {
            let p: SweepParameter = name.parse().unwrap();
            let v = perturb::get(d, p).unwrap();
            perturb::set(d, p, v * (0.7 + 0.6 * draw(k)));
        }
        let worst = compare(&preset.design, &preset.selection, false, &[]);
        assert!(
            worst <= 1e-6,
            "design {i}: worst relative difference {worst:e}"
        );
    }
}

#[test]
fn numeric_backend_with_solved_stiffnesses_matches_re_solved_differences() {
    // Example II's lowest root, then its stiffnesses of mounts 2 and 4 solved (and λ) with the
    // numeric solver: the equations are linear in k'', so that design is the one root.
    let ii = presets::example_ii();
    let decoupled = solver::solve(&ii.design, &ii.selection, false)
        .unwrap()
        .solutions[0]
        .design
        .clone();
    let selection = Selection {
        condition: Condition::Powertrain,
        solved: [
            "ky_m2_n_per_m",
            "kz_m2_n_per_m",
            "ky_m4_n_per_m",
            "kz_m4_n_per_m",
        ]
        .iter()
        .map(|n| n.parse::<Unknown>().unwrap())
        .collect(),
    };
    let only: Vec<SweepParameter> = [
        "gy_m3",
        "gz_m2",
        "kx_m1_n_per_m",
        "phix_m3_deg",
        "ixz1_kg_m2",
    ]
    .iter()
    .map(|n| n.parse().unwrap())
    .collect();
    let worst = compare(&decoupled, &selection, true, &only);
    assert!(worst <= 1e-6, "worst relative difference {worst:e}");
}

#[test]
fn frame_condition_roots_match_re_solved_differences() {
    let iv = example_iv();
    let only: Vec<SweepParameter> = [
        "gy_b3",
        "gz_m3",
        "kz_b1_n_per_m",
        "phix_b2_deg",
        "iz2_kg_m2",
    ]
    .iter()
    .map(|n| n.parse().unwrap())
    .collect();
    let worst = compare(&iv.design, &iv.selection, false, &only);
    assert!(worst <= 1e-6, "worst relative difference {worst:e}");
}

#[test]
fn least_squares_roots_are_refused_with_the_reason() {
    let iii = presets::example_iii();
    let e = sensitivity::at_root(&iii.design, &iii.selection, 1.0, &[]).unwrap_err();
    assert_eq!(e, SensitivityError::LeastSquares);
}

fn offsets() -> Vec<SweepParameter> {
    ["rx_g1g2_m", "ry_g1g2_m", "rz_g1g2_m"]
        .iter()
        .map(|n| n.parse().unwrap())
        .collect()
}

#[test]
fn frame_condition_offset_derivatives_are_nonzero_and_match_re_solved_differences() {
    // r_g1,g2 places the powertrain mounts on the frame (Eq. 20), so the frame condition moves
    // with it; the implicit derivative is checked against re-solved designs by both backends.
    let iv = example_iv();
    let fixed = sensitivity::fixed_parameters(&iv.design, &iv.selection);
    assert!(offsets().iter().all(|p| fixed.contains(p)), "{fixed:?}");
    let (lambda, at) = lowest_root(&iv.design, &iv.selection);
    let s = sensitivity::at_root(&at, &iv.selection, lambda, &offsets()).unwrap();
    let moved = s
        .parameters
        .iter()
        .filter(|p| p.d_lambda != 0.0 && p.d_solved.iter().any(|d| *d != 0.0))
        .count();
    assert!(
        moved > 0,
        "no offset moves the frame root: {:?}",
        s.parameters
    );
    for numeric in [false, true] {
        let worst = compare(&iv.design, &iv.selection, numeric, &offsets());
        assert!(
            worst <= 1e-6,
            "numeric {numeric}: worst relative difference {worst:e}"
        );
    }
}

#[test]
fn powertrain_condition_reports_the_offset_with_exactly_zero_derivatives() {
    // (16a) holds only the powertrain and its mounts: r_g1,g2 is reported, not left out, and its
    // derivatives vanish exactly (the perturbed residual is the same number).
    let ii = presets::example_ii();
    let fixed = sensitivity::fixed_parameters(&ii.design, &ii.selection);
    assert!(offsets().iter().all(|p| fixed.contains(p)), "{fixed:?}");
    let (lambda, at) = lowest_root(&ii.design, &ii.selection);
    let s = sensitivity::at_root(&at, &ii.selection, lambda, &fixed).unwrap();
    for p in s
        .parameters
        .iter()
        .filter(|p| offsets().contains(&p.parameter))
    {
        assert_eq!(p.d_lambda, 0.0, "{}", p.parameter);
        assert!(p.d_solved.iter().all(|d| *d == 0.0), "{}", p.parameter);
    }
    // And a parameter of the powertrain does move the root, so the zeros are not the solve's.
    assert!(s.parameters.iter().any(|p| p.d_lambda != 0.0));
}
