//! The generated linearisations of the TRA alignment kernels' equations (30a–c)
//! (`AlignmentInfo::jacobian`) against the kernels themselves: at every real solution of random
//! inertia pairs, −(∂F/∂u)⁻¹ ∂F/∂p from the generated derivatives must equal the central
//! difference of the kernel's solution in each input (re-running the kernel's closed form,
//! Richardson-extrapolated), and `design::alignment_sensitivity` must report the same in the
//! request's order. Then `align --sensitivity` through the binary: against a re-solve with one
//! fixed entry moved (`--fix`), and against the scaling identities of (30a–c).
//!
//! "Well conditioned": the condition number `alignment_sensitivity` reports for the scaled,
//! equilibrated ∂F/∂u is at most [`WELL_CONDITIONED`]; solutions above it, and solutions whose
//! branch the perturbed kernel no longer reports, are counted and skipped, never silently.

use std::path::Path;

use nalgebra::{DMatrix, DVector};
use rollaxis::design::alignment::{AlignedFrame, Alignment, AlignmentUnknown, Inertia};
use rollaxis::design::alignment_sensitivity::at_solution;
use rollaxis::kernels::{ALIGNMENT_KERNELS, AlignmentInfo};
use rollaxis::sweep::random;

use crate::common::cli::{json, refused};

const WELL_CONDITIONED: f64 = 1e4;

/// Relative agreement required, against the solution's largest scaled derivative.
const AGREEMENT: f64 = 1e-6;

/// Random inertia pairs per kernel.
const DESIGNS: u64 = 40;

/// Difference step in kg·m² (the inputs are of order 1 kg·m²) where the solution moves at most
/// as fast as its inputs.
const STEP: f64 = 1e-3;

fn unknown(name: &str) -> AlignmentUnknown {
    let short = name.strip_suffix("_g2_inertial").map(|s| format!("{s}2"));
    short
        .as_deref()
        .unwrap_or(name)
        .parse()
        .unwrap_or_else(|_| panic!("kernel unknown {name} has a runtime counterpart"))
}

fn entry_mut<'a>(i: &'a mut Inertia, which: &str) -> &'a mut f64 {
    match which {
        "ix" => &mut i.ix,
        "iy" => &mut i.iy,
        "iz" => &mut i.iz,
        "ixy" => &mut i.ixy,
        "ixz" => &mut i.ixz,
        "iyz" => &mut i.iyz,
        other => panic!("no inertia entry {other}"),
    }
}

fn input(powertrain: &mut Inertia, frame: &mut Inertia, name: &str) -> f64 {
    let (which, body) = name
        .strip_suffix("_inertial")
        .and_then(|n| n.rsplit_once('_'))
        .unwrap_or_else(|| panic!("alignment input {name}"));
    match body {
        "g1" => *entry_mut(powertrain, which),
        "g2" => *entry_mut(frame, which),
        other => panic!("no body {other}"),
    }
}

/// The frame and τ of a kernel solution `row` (in the kernel's unknown order).
fn aligned(kernel: &AlignmentInfo, frame: &Inertia, row: &[f64; 3]) -> AlignedFrame {
    let mut f = *frame;
    let mut tau = f64::NAN;
    for (n, v) in kernel.unknowns.iter().zip(row) {
        match n.strip_suffix("_g2_inertial") {
            Some(which) => *entry_mut(&mut f, which) = *v,
            None => tau = *v,
        }
    }
    AlignedFrame {
        tau,
        frame: f,
        positive_definite: f.is_positive_definite(),
        residual: 0.0,
    }
}

/// The kernel's solution nearest to `row` at inputs `p`, in the unknowns' `size`s: `None` when
/// the kernel reports none or another solution is nearly as close (the branch is not told
/// apart at this step).
fn nearest(kernel: &AlignmentInfo, p: &[f64], row: &[f64; 3], size: &[f64; 3]) -> Option<[f64; 3]> {
    let s = (kernel.eval)(p).expect("finite inputs of the right length");
    let distance = |r: &[f64; 3]| {
        (0..3)
            .map(|j| ((r[j] - row[j]) / size[j]).abs())
            .fold(0.0, f64::max)
    };
    let mut by_distance: Vec<[f64; 3]> = s.solutions().to_vec();
    by_distance.sort_by(|a, b| distance(a).total_cmp(&distance(b)));
    match by_distance[..] {
        [] => None,
        [only] => Some(only),
        [first, second, ..] => (distance(&first) <= 0.1 * distance(&second)).then_some(first),
    }
}

#[derive(Default, Debug)]
struct Tally {
    checked: usize,
    ill_conditioned: usize,
    branch_lost: usize,
}

fn check(kernel: &AlignmentInfo, seed: u64) -> Tally {
    let key = random::stream_key(seed, 0);
    let mut tally = Tally::default();
    for design in 0..DESIGNS {
        let u = |i: u64| random::unit(key, design * 100 + i);
        let mut powertrain = Inertia {
            ix: 1.5 + 3.0 * u(0),
            iy: 1.5 + 3.0 * u(1),
            iz: 1.5 + 3.0 * u(2),
            ixy: 0.8 * u(3) - 0.4,
            ixz: 0.8 * u(4) - 0.4,
            iyz: 0.8 * u(5) - 0.4,
        };
        let mut frame = Inertia {
            ix: 0.6 + 3.9 * u(6),
            iy: 0.6 + 3.9 * u(7),
            iz: 0.6 + 3.9 * u(8),
            ixy: 0.6 * u(9) - 0.3,
            ixz: 0.6 * u(10) - 0.3,
            iyz: 0.6 * u(11) - 0.3,
        };
        let p: Vec<f64> = kernel
            .inputs
            .iter()
            .map(|n| input(&mut powertrain, &mut frame, n))
            .collect();
        let solutions = (kernel.eval)(&p).expect("finite inputs of the right length");
        let unknowns: Vec<AlignmentUnknown> = kernel.unknowns.iter().map(|n| unknown(n)).collect();
        // The request in reverse order: the runtime must map it onto the kernel's.
        let alignment = Alignment {
            powertrain_inertia_kg_m2: powertrain.matrix(),
            frame,
            tau: None,
            unknowns: [unknowns[2], unknowns[1], unknowns[0]],
        };
        for row in solutions.solutions() {
            let f = (kernel.jacobian)(&p, row).unwrap_or_else(|e| panic!("{}: {e}", kernel.name));
            assert_eq!(
                (f.rows, f.n_solved, f.columns),
                (3, 3, 3),
                "{}",
                kernel.name
            );
            // F vanishes at the kernel's solution, relative to the size of its terms.
            for i in 0..3 {
                let terms: f64 = (0..3)
                    .map(|j| (f.d_unknown(i, j) * row[j]).abs())
                    .sum::<f64>()
                    + (0..p.len())
                        .map(|k| (f.d_input(i, k) * p[k]).abs())
                        .sum::<f64>();
                assert!(
                    f.residual[i].abs() <= 1e-9 * terms,
                    "{}: (30a–c) residual {} against terms {terms}",
                    kernel.name,
                    f.residual[i]
                );
            }
            let by_runtime = at_solution(&alignment, &aligned(kernel, &frame, row))
                .unwrap_or_else(|e| panic!("{}: {e}", kernel.name));
            if by_runtime.condition_number > WELL_CONDITIONED {
                tally.ill_conditioned += 1;
                continue;
            }
            let ju = DMatrix::from_fn(3, 3, |i, j| f.d_unknown(i, j));
            let lu = ju.lu();
            let size: [f64; 3] = core::array::from_fn(|j| match unknowns[j] {
                AlignmentUnknown::Tau => row[j].abs(),
                _ => row[j].abs().max(1.0),
            });
            let analytic: Vec<DVector<f64>> = (0..p.len())
                .map(|k| {
                    let column = DVector::from_fn(3, |i, _| -f.d_input(i, k));
                    lu.solve(&column).expect("well conditioned")
                })
                .collect();
            let largest = analytic
                .iter()
                .flat_map(|x| (0..3).map(move |j| (x[j] / size[j]).abs()))
                .fold(0.0, f64::max);
            // Near a pole of the closed form the solution moves fast and bends fast: the step
            // shrinks with the largest scaled derivative.
            let step = STEP / largest.max(1.0);
            let mut differences = Vec::with_capacity(p.len());
            for k in 0..p.len() {
                let at = |h: f64| {
                    let mut q = p.clone();
                    q[k] += h;
                    nearest(kernel, &q, row, &size)
                };
                let central = |h: f64| -> Option<[f64; 3]> {
                    let (a, b) = (at(h)?, at(-h)?);
                    Some(core::array::from_fn(|j| (a[j] - b[j]) / (2.0 * h)))
                };
                let (Some(d1), Some(d2)) = (central(step), central(0.5 * step)) else {
                    break;
                };
                differences.push(core::array::from_fn::<f64, 3, _>(|j| {
                    (4.0 * d2[j] - d1[j]) / 3.0
                }));
            }
            if differences.len() < p.len() {
                tally.branch_lost += 1;
                continue;
            }
            for (k, (x, d)) in analytic.iter().zip(&differences).enumerate() {
                for j in 0..3 {
                    let error = ((x[j] - d[j]) / size[j]).abs();
                    assert!(
                        error <= AGREEMENT * largest,
                        "{}: ∂{}/∂{} = {} by the linearisation, {} by differences (scaled \
                         error {error:e}, largest {largest:e})",
                        kernel.name,
                        kernel.unknowns[j],
                        kernel.inputs[k],
                        x[j],
                        d[j]
                    );
                }
                // The runtime's report, in the request's (reversed) order and by parameter name.
                let name = kernel.inputs[k]
                    .strip_suffix("_inertial")
                    .map(|n| n.replace("_g", "") + "_kg_m2")
                    .expect("inertial name");
                let reported = by_runtime
                    .parameters
                    .iter()
                    .find(|s| s.parameter.to_string() == name)
                    .unwrap_or_else(|| panic!("{}: {name} reported", kernel.name));
                for j in 0..3 {
                    let error = ((reported.d_solved[2 - j] - x[j]) / size[j]).abs();
                    assert!(
                        error <= 1e-9 * largest,
                        "{}: runtime ∂{}/∂{name} = {}, linearisation {}",
                        kernel.name,
                        kernel.unknowns[j],
                        reported.d_solved[2 - j],
                        x[j]
                    );
                }
            }
            tally.checked += 1;
        }
    }
    tally
}

#[test]
fn alignment_linearisations_match_central_differences_of_the_kernels() {
    for (i, kernel) in ALIGNMENT_KERNELS.iter().enumerate() {
        let tally = check(kernel, 0xa11e + i as u64);
        eprintln!("{}: {tally:?}", kernel.name);
        let skipped = tally.ill_conditioned + tally.branch_lost;
        assert!(
            tally.checked >= 20 && 4 * skipped <= tally.checked + skipped,
            "{}: too few well-conditioned solutions checked: {tally:?}",
            kernel.name
        );
    }
}

fn value(solution: &serde_json::Value, name: &str) -> f64 {
    solution[name]
        .as_f64()
        .unwrap_or_else(|| panic!("{name} in {solution}"))
}

/// One `align --json` run of `solve` with `extra` flags: the solutions and the sensitivity.
fn align(solve: &str, extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["align", "--solve", solve, "--json"];
    args.extend(extra);
    json(Path::new("."), &args)
}

/// Re-solving with one fixed frame entry moved by ±h moves the solved values by h ∂u/∂p, and
/// (30a–c) are homogeneous: scaling the powertrain inertia by c scales τ by c² and leaves the
/// frame alone (Σ_p1 p ∂τ/∂p = 2τ, Σ_p1 p ∂u/∂p = 0), scaling the whole frame by c scales τ by
/// 1/c² and the solved entries by c (Σ_p2 p ∂τ/∂p = −2τ, Σ_p2 p ∂u/∂p = u over the fixed ones).
#[test]
fn align_sensitivity_matches_a_re_solve_and_the_scaling_identities() {
    for (solve, moved) in [("tau,ixy2,ixz2", "iz2"), ("iyz2,tau,ixz2", "iy2")] {
        let r = align(solve, &["--sensitivity"]);
        let s = &r["sensitivity"];
        assert_eq!(s["source"], "kernel");
        assert!(s["kernel"].as_str().unwrap().starts_with("align_"));
        let unknowns: Vec<&str> = solve.split(',').collect();
        let solutions = r["solutions"].as_array().unwrap();
        let reports = s["solutions"].as_array().unwrap();
        assert_eq!(reports.len(), solutions.len());
        assert!(!solutions.is_empty());
        let base = &solutions[0];
        let params = reports[0]["parameters"].as_array().unwrap();
        // Six powertrain entries and the frame's four fixed ones (τ is solved).
        assert_eq!(params.len(), 10, "{solve}");
        for w in params.windows(2) {
            assert!(w[0]["relative"].as_f64().unwrap() >= w[1]["relative"].as_f64().unwrap());
        }
        let d = |p: &serde_json::Value, u: &str| p["d_solved"][u].as_f64().unwrap();
        for u in &unknowns {
            let own = value(base, u);
            let (mut powertrain, mut frame) = (0.0, 0.0);
            for p in params {
                let name = p["name"].as_str().unwrap();
                let term = p["value"].as_f64().unwrap() * d(p, u);
                if name.ends_with("1_kg_m2") {
                    powertrain += term;
                } else {
                    frame += term;
                }
            }
            let (want_powertrain, want_frame) = if *u == "tau" {
                (2.0 * own, -2.0 * own)
            } else {
                (0.0, own)
            };
            let size = own.abs().max(1.0);
            assert!(
                (powertrain - want_powertrain).abs() <= 1e-9 * size,
                "{solve}: Σ_p1 p ∂{u}/∂p = {powertrain}, want {want_powertrain}"
            );
            assert!(
                (frame - want_frame).abs() <= 1e-9 * size,
                "{solve}: Σ_p2 p ∂{u}/∂p = {frame}, want {want_frame}"
            );
        }
        // The re-solve.
        let p = params
            .iter()
            .find(|p| p["name"] == format!("{moved}_kg_m2"))
            .unwrap_or_else(|| panic!("{moved} reported"));
        let v = value(base, moved);
        let h = 1e-4 * v;
        let at = |x: f64| {
            let fix = format!("{moved}={x}");
            align(solve, &["--fix", &fix])["solutions"][0].clone()
        };
        let (plus, minus) = (at(v + h), at(v - h));
        for u in &unknowns {
            let re_solved = (value(&plus, u) - value(&minus, u)) / (2.0 * h);
            let size = value(base, u).abs().max(1.0);
            assert!(
                (re_solved - d(p, u)).abs() <= 1e-6 * size,
                "{solve}: ∂{u}/∂{moved} = {} reported, {re_solved} by re-solving",
                d(p, u)
            );
        }
    }
}

#[test]
fn align_sensitivity_without_a_generated_kernel_is_refused() {
    refused(
        Path::new("."),
        &[
            "align",
            "--solve",
            "ixy2,ixz2,iyz2",
            "--fix",
            "tau=4",
            "--sensitivity",
        ],
        &[
            "--sensitivity",
            "no generated alignment kernel",
            "{tau, ixy2, ixz2}",
        ],
    );
}
