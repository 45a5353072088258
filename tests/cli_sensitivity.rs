//! `solve --sensitivity` through the binary: the report's shape and two identities of the model
//! that the implicit derivatives must reproduce. Scaling every fixed stiffness by c scales λ by
//! c and leaves the solved γ (Euler: Σ k ∂λ/∂k = λ, so the stiffness elasticities of Ω sum to
//! ½, and Σ k ∂γ/∂k = 0); scaling the powertrain's whole inertia by c keeps Γ_TRA and scales λ
//! by 1/c (the inertia elasticities sum to −½).

use std::path::Path;

use crate::common::cli::{json, ok, refused};

/// The coupled roll mode's θx share of the saved `best.toml`, read back by `modes`, is the
/// score the optimiser reported.
fn assert_saved_share(d: &Path, objective: f64) {
    let modes = json(d, &["modes", "--design", "best.toml", "--json"]);
    let share = modes["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| {
            m["energy_distribution_percent"]["g1.theta_x"]
                .as_f64()
                .unwrap()
        })
        .fold(0.0, f64::max);
    assert!(
        (share / 100.0 - objective).abs() <= 1e-6,
        "{share} vs {objective}"
    );
}

/// `optimize` of Example II over `gy_m3`, then `extra`.
fn optimize_gy_m3(extra: &[&'static str]) -> Vec<&'static str> {
    ["optimize", "--preset", "2", "--vary", "gy_m3=0.5:1.0"]
        .iter()
        .chain(extra)
        .copied()
        .collect()
}

/// On Example II by both paths (the kernel's equations, the assembled model) and on Example
/// III's least squares by its kernel (whose minimisers scale the same way: ψ scales with the
/// stiffnesses, so its minimisers do not move and P4 = λ I_x1 scales λ).
#[test]
fn sensitivities_obey_the_scaling_identities_and_are_sorted() {
    for (args, source) in [
        (&["--preset", "2"][..], "kernel"),
        (&["--preset", "2", "--numeric"][..], "model"),
        (&["--preset", "3"][..], "kernel"),
    ] {
        let mut command = vec!["solve", "--sensitivity", "--json"];
        command.extend(args);
        scaling_identities(&json(Path::new("."), &command), source);
    }
}

fn scaling_identities(r: &serde_json::Value, source: &str) {
    let s = &r["sensitivity"];
    assert_eq!(s["source"], source);
    assert_eq!(s["kernel"].is_string(), source == "kernel");
    assert!(
        s["method"]
            .as_str()
            .unwrap()
            .contains("implicit differentiation")
    );
    let roots = s["roots"].as_array().unwrap();
    assert_eq!(roots.len(), r["solutions"].as_array().unwrap().len());
    for (k, root) in roots.iter().enumerate() {
        let omega = r["solutions"][k]["omega_hz"].as_f64().unwrap();
        assert!((root["omega_hz"].as_f64().unwrap() - omega).abs() <= 1e-12 * omega);
        let params = root["parameters"].as_array().unwrap();
        let elasticity = |p: &serde_json::Value| p["elasticity"].as_f64().unwrap();
        for w in params.windows(2) {
            assert!(elasticity(&w[0]).abs() >= elasticity(&w[1]).abs());
        }
        let (mut stiffness_sum, mut inertia_sum) = (0.0, 0.0);
        let mut gamma_drift = vec![0.0f64; params[0]["d_solved"].as_object().unwrap().len()];
        for p in params {
            let name = p["name"].as_str().unwrap();
            if name.ends_with("_n_per_m") {
                stiffness_sum += elasticity(p);
                let value = p["value"].as_f64().unwrap();
                for (j, (_, d)) in p["d_solved"].as_object().unwrap().iter().enumerate() {
                    gamma_drift[j] += value * d.as_f64().unwrap();
                }
            }
            if name.ends_with("1_kg_m2") {
                inertia_sum += elasticity(p);
            }
        }
        assert!(
            (stiffness_sum - 0.5).abs() <= 1e-9,
            "{source}, root {k}: {stiffness_sum}"
        );
        assert!(
            (inertia_sum + 0.5).abs() <= 1e-7,
            "{source}, root {k}: {inertia_sum}"
        );
        assert!(
            gamma_drift.iter().all(|d| d.abs() <= 1e-9),
            "{source}: {gamma_drift:?}"
        );
    }
}

/// r_g1,g2 places the powertrain mounts on the frame (Eq. 20): it is a fixed parameter of every
/// design, with derivatives exactly zero for the powertrain condition (16a), which holds only
/// the powertrain, and nonzero ones for the frame condition; Ω = √λ/2π ties its columns.
#[test]
fn the_offset_is_reported_zero_for_the_powertrain_and_nonzero_for_the_frame() {
    for (preset, frame) in [("2", false), ("4", true)] {
        let r = json(
            Path::new("."),
            &["solve", "--preset", preset, "--sensitivity", "--json"],
        );
        for root in r["sensitivity"]["roots"].as_array().unwrap() {
            let lambda = root["lambda_rad2_per_s2"].as_f64().unwrap();
            let offsets: Vec<&serde_json::Value> = root["parameters"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|p| p["name"].as_str().unwrap().ends_with("_g1g2_m"))
                .collect();
            assert_eq!(offsets.len(), 3, "preset {preset}");
            for p in offsets {
                let f = |k: &str| p[k].as_f64().unwrap();
                assert_eq!(p["derivative"], "exact");
                let d_omega =
                    f("d_lambda_rad2_per_s2") / (4.0 * std::f64::consts::PI * lambda.sqrt());
                assert!((f("d_omega_hz") - d_omega).abs() <= 1e-12 * d_omega.abs());
                let elasticity = f("value") * f("d_lambda_rad2_per_s2") / (2.0 * lambda);
                assert!((f("elasticity") - elasticity).abs() <= 1e-12 * elasticity.abs());
                let d_solved = p["d_solved"].as_object().unwrap();
                if !frame {
                    assert_eq!(f("d_lambda_rad2_per_s2"), 0.0, "{}", p["name"]);
                    assert!(d_solved.values().all(|d| d.as_f64() == Some(0.0)));
                }
            }
        }
    }
    let r = json(
        Path::new("."),
        &["solve", "--preset", "4", "--sensitivity", "--json"],
    );
    let moved = r["sensitivity"]["roots"][0]["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["name"].as_str().unwrap().ends_with("_g1g2_m"))
        .filter(|p| p["d_lambda_rad2_per_s2"].as_f64().unwrap() != 0.0)
        .count();
    assert!(moved > 0, "no offset moves the frame root");
}

/// A tolerance on r_g1,g2 of a powertrain design leaves Ω_TRA exactly where it is (both ways)
/// and spreads the coupled roll mode's θx share, first order and Monte Carlo alike.
#[test]
fn offset_tolerances_move_the_coupled_roll_mode_but_not_the_powertrain_omega() {
    let r = json(
        Path::new("."),
        &[
            "tolerance",
            "--preset",
            "2",
            "--tol",
            "r*_g1g2=±0.002",
            "--samples",
            "2000",
            "--json",
        ],
    );
    assert_eq!(r["tolerances"].as_array().unwrap().len(), 3);
    let omega = &r["omega_hz"];
    assert_eq!(omega["first_order"]["std"].as_f64(), Some(0.0));
    assert_eq!(omega["monte_carlo"]["std"].as_f64(), Some(0.0));
    let roll = &r["roll_energy_fraction"];
    let (fo, mc) = (
        roll["first_order"]["std"].as_f64().unwrap(),
        roll["monte_carlo"]["std"].as_f64().unwrap(),
    );
    assert!(fo > 0.0);
    assert!((mc / fo - 1.0).abs() <= 0.06, "std ratio {}", mc / fo);
}

/// The model path differentiates the exact conditions only: a least-squares root solved
/// numerically is refused (its kernel gives the sensitivities, above).
#[test]
fn least_squares_sensitivities_on_the_model_path_are_refused_naming_the_flag() {
    refused(
        Path::new("."),
        &["solve", "--preset", "3", "--numeric", "--sensitivity"],
        &["--sensitivity", "least-squares"],
    );
}

/// For tolerances small enough that the responses are linear over them, the first-order spread
/// (the linearisation at the nominal design) and the Monte Carlo spread of the same uniform
/// distributions agree; 2000 samples estimate a standard deviation to about 1.6 % (1/√(2N)).
#[test]
fn first_order_and_monte_carlo_tolerance_statistics_agree_for_small_tolerances() {
    let dir = tempfile::tempdir().unwrap();
    let r = json(
        dir.path(),
        &[
            "tolerance",
            "--preset",
            "2",
            "--tol",
            "gy_m*=±0.0005",
            "--tol",
            "k*_m*=+-0.1%",
            "--samples",
            "2000",
            "--seed",
            "3",
            "--plot",
            "tol.png",
            "--json",
        ],
    );
    let names: Vec<&str> = r["tolerances"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["name"].as_str().unwrap())
        .collect();
    // Four γy of the powertrain mounts (solved ones included) and their twelve stiffnesses.
    assert_eq!(names.len(), 16, "{names:?}");
    assert!(
        names
            .iter()
            .all(|n| n.starts_with("gy_m") || n.contains("_m"))
    );
    assert!(!names.iter().any(|n| n.contains("_b")), "{names:?}");
    for key in ["omega_hz", "roll_energy_fraction"] {
        let s = &r[key];
        let (fo, mc) = (&s["first_order"], &s["monte_carlo"]);
        let ratio = mc["std"].as_f64().unwrap() / fo["std"].as_f64().unwrap();
        assert!((ratio - 1.0).abs() <= 0.06, "{key}: std ratio {ratio}");
        let standard_error = fo["std"].as_f64().unwrap() / 2000f64.sqrt();
        let offset = (mc["mean"].as_f64().unwrap() - fo["mean"].as_f64().unwrap()).abs();
        assert!(
            offset <= 4.0 * standard_error,
            "{key}: mean off by {offset}"
        );
    }
    let residual = &r["residual"];
    let ratio = residual["monte_carlo"]["rms"].as_f64().unwrap()
        / residual["first_order"]["std"].as_f64().unwrap();
    assert!((ratio - 1.0).abs() <= 0.06, "residual RMS ratio {ratio}");
    assert!(residual["nominal"].as_f64().unwrap() <= 1e-9);
    let png = std::fs::read(dir.path().join("tol.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn bad_tolerances_are_refused_naming_the_flag_and_reason() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = ["tolerance", "--preset", "2"];
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        base.iter().chain(extra).copied().collect()
    };
    refused(
        d,
        &with(&["--tol", "gq_m9=±1"]),
        &["--tol", "gq_m9", "matches no parameter"],
    );
    refused(d, &with(&["--tol", "gy_m3=0.1"]), &["--tol", "±"]);
    refused(d, &with(&["--tol", "kz_m2=±150%"]), &["--tol", "positive"]);
    refused(
        d,
        &with(&["--tol", "gy_m*=±0.1", "--tol", "gy_m3=±1"]),
        &["--tol", "gy_m3", "both"],
    );
    refused(
        d,
        &with(&["--tol", "iy1_kg_m2=±90%", "--samples", "50"]),
        &["--tol", "Eq. 19"],
    );
    refused(
        d,
        &with(&["--tol", "gy_m3=±0.1", "--samples", "1"]),
        &["--samples"],
    );
    refused(
        d,
        &with(&["--tol", "gy_m3=±0.1", "--plot", "tol.svg"]),
        &["tol.svg", ".png"],
    );
    refused(
        d,
        &with(&["--tol", "gy_m3=±0.1", "--root", "7"]),
        &["--root"],
    );
}

/// Tolerances wider than a built part deviates are refused naming the `--tol` entry and the
/// limit (`design_file::plausible`), and one just inside each limit is analysed: a relative
/// tolerance at most 100 % of the value, a location at most γ ± 1 (one reference distance,
/// Eq. 25), r_g1,g2 at most the reference distance |r_0| (0.74 m for Example II), and the
/// as-built range within the design file's range (φx of Example II's mount 1 is 30°, so ±300°
/// stays within ±360° and ±400° does not).
#[test]
fn implausible_tolerances_are_refused_naming_the_entry_and_the_limit() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let with = |tol: &'static str| {
        [
            "tolerance",
            "--preset",
            "2",
            "--tol",
            tol,
            "--samples",
            "20",
        ]
    };
    let wider = "wider than a tolerance";
    let cases: [(&str, &str, &[&str]); 5] = [
        (
            "gy_m*=±100%",
            "gy_m*=±10000%",
            &[wider, "10000 %", "at most 100 %"],
        ),
        (
            "gy_m3=±1",
            "gy_m3=±1e3",
            &[wider, "gy_m3 ± 1000", "± 1 in γ", "Eq. 25"],
        ),
        ("gy_m3=±1", "gy_m3=±1.001", &[wider, "± 1 in γ"]),
        (
            "rz_g1g2_m=±0.7",
            "rz_g1g2_m=±1e3",
            &[wider, "± 1000 m", "reference distance"],
        ),
        (
            "phix_m1_deg=±300",
            "phix_m1_deg=±400",
            &["as built", "plausible range"],
        ),
    ];
    for (inside, outside, reasons) in cases {
        ok(d, &with(inside));
        let entry = outside.split('=').next().unwrap();
        let names: Vec<&str> = ["--tol", entry].iter().chain(reasons).copied().collect();
        refused(d, &with(outside), &names);
    }
}

/// The optimiser's best design is feasible (checked again from the design file it writes: the
/// condition holds there, its roll mode has the reported θx share, Ω_TRA is in the band), and
/// never worse than the best design of the sweep it started from.
#[test]
fn optimize_returns_a_feasible_design_not_worse_than_its_best_start() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let r = json(
        d,
        &[
            "optimize",
            "--preset",
            "2",
            "--vary",
            "gy_m3=0.5:1.0",
            "--vary",
            "gz_m3=0.6:1.2",
            "--omega-band-hz",
            "30:36",
            "--bounds",
            "-1.5:1.5",
            "--sweep-designs",
            "32",
            "--starts",
            "2",
            "--max-iterations",
            "25",
            "--save-design",
            "best.toml",
            "--json",
        ],
    );
    let best = &r["best"];
    let objective = best["objective"].as_f64().unwrap();
    assert!(objective >= r["best_of_sweep"]["objective"].as_f64().unwrap());
    for run in r["runs"].as_array().unwrap() {
        assert!(
            run["best_objective"].as_f64().unwrap() >= run["start_objective"].as_f64().unwrap()
        );
    }
    let omega = best["omega_hz"].as_f64().unwrap();
    assert!((30.0..=36.0).contains(&omega), "{omega}");
    for (name, v) in best["values"].as_object().unwrap() {
        let v = v.as_f64().unwrap();
        let (lo, hi) = if name == "gy_m3" {
            (0.5, 1.0)
        } else {
            (0.6, 1.2)
        };
        assert!((lo..=hi).contains(&v), "{name} = {v}");
    }
    for (_, v) in best["solved"].as_object().unwrap() {
        assert!(v.as_f64().unwrap().abs() <= 1.5);
    }
    let evaluations = r["evaluations"].as_u64().unwrap();
    let run_evaluations: u64 = r["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|run| run["evaluations"].as_u64().unwrap())
        .sum();
    assert_eq!(evaluations, 32 + run_evaluations);
    // The saved layout, read back: decoupled (16a), its λ_TRA the reported one, its coupled roll
    // mode as pure as the score says.
    let check = json(d, &["check", "--design", "best.toml", "--json"]);
    let tra = check["tra_frequency_hz"].as_f64().unwrap();
    assert!((tra - omega).abs() <= 1e-6 * omega, "{tra} vs {omega}");
    assert_saved_share(d, objective);
}

#[test]
fn bad_optimize_input_is_refused_naming_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    refused(
        d,
        &optimize_gy_m3(&["--objective", "purity"]),
        &["--objective", "purity", "available"],
    );
    refused(
        d,
        &optimize_gy_m3(&["--objective", "peak:eps_w"]),
        &["--objective", "peak:eps_y"],
    );
    refused(
        d,
        &optimize_gy_m3(&["--omega-band-hz", "40:30"]),
        &["--omega-band-hz", "empty band"],
    );
    refused(
        d,
        &optimize_gy_m3(&["--omega-band-hz", "30"]),
        &["--omega-band-hz", "lo:hi"],
    );
    refused(
        d,
        &optimize_gy_m3(&["--vary", "gz_m3=1.2:0.6"]),
        &["--vary", "gz_m3"],
    );
    refused(
        d,
        &optimize_gy_m3(&["--vary", "gz_m3=0.6:1.2:5"]),
        &["--vary", "grid"],
    );
    refused(
        d,
        &optimize_gy_m3(&["--sweep-designs", "0"]),
        &["--sweep-designs"],
    );
    refused(
        d,
        &optimize_gy_m3(&["--omega-band-hz", "1000:2000"]),
        &["--vary", "Ω_TRA band"],
    );
}

/// The gradient runs (L-BFGS on the exact gradient) on Example II over two locations and a
/// stiffness: every run uses the gradient, each run's result is in the box and not worse than
/// its start, the best not worse than the sweep's best, and the evaluations add up (designs
/// judged: the sweep's and the runs'; gradients counted apart). The saved design's roll mode
/// has the reported share.
#[test]
fn optimize_with_gradients_is_feasible_and_not_worse_than_its_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let r = json(
        d,
        &[
            "optimize",
            "--preset",
            "2",
            "--vary",
            "gy_m3=0.5:1.0",
            "--vary",
            "gz_m3=0.6:1.2",
            "--vary",
            "kz_m2_n_per_m=6e5:1.1e6",
            "--method",
            "gradient",
            "--sweep-designs",
            "40",
            "--starts",
            "3",
            "--max-iterations",
            "30",
            "--save-design",
            "best.toml",
            "--json",
        ],
    );
    let objective = r["best"]["objective"].as_f64().unwrap();
    assert!(objective >= r["best_of_sweep"]["objective"].as_f64().unwrap());
    let runs = r["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 3);
    let mut improved = false;
    for run in runs {
        assert_eq!(run["method"], "gradient", "{run}");
        assert!(run["gradient_evaluations"].as_u64().unwrap() >= 1);
        let (start, best) = (
            run["start_objective"].as_f64().unwrap(),
            run["best_objective"].as_f64().unwrap(),
        );
        assert!(best >= start, "{run}");
        improved |= best > start;
    }
    assert!(improved, "no gradient run improved on its start: {r}");
    let ranges = [
        ("gy_m3", 0.5, 1.0),
        ("gz_m3", 0.6, 1.2),
        ("kz_m2_n_per_m", 6e5, 1.1e6),
    ];
    for (name, lo, hi) in ranges {
        let v = r["best"]["values"][name].as_f64().unwrap();
        assert!((lo..=hi).contains(&v), "{name} = {v}");
    }
    let sum = |key: &str| -> u64 { runs.iter().map(|run| run[key].as_u64().unwrap()).sum() };
    assert_eq!(r["evaluations"].as_u64().unwrap(), 40 + sum("evaluations"));
    assert_eq!(
        r["gradient_evaluations"].as_u64().unwrap(),
        sum("gradient_evaluations")
    );
    assert_saved_share(d, objective);
}

/// `--method` takes three names, and the gradient only for an objective and a condition that
/// have one (not a peak, not a least-squares family).
#[test]
fn bad_optimize_methods_are_refused_naming_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    refused(
        d,
        &optimize_gy_m3(&["--method", "newton"]),
        &["--method", "newton", "nelder-mead, gradient, auto"],
    );
    refused(
        d,
        &optimize_gy_m3(&[
            "--method",
            "gradient",
            "--objective",
            "peak:eps_y",
            "--sweep-designs",
            "4",
        ]),
        &["--method", "gradient-free"],
    );
    refused(
        d,
        &[
            "optimize",
            "--preset",
            "3",
            "--vary",
            "kz_m1_n_per_m=3e5:6e5",
            "--method",
            "gradient",
        ],
        &["--method", "least-squares", "nelder-mead"],
    );
}

/// `optimize --bounds` reads as `sweep --bounds`: a named range takes precedence over the range
/// of every solved γ (here it lies outside it), the best design respects both, and the report
/// gives both.
#[test]
fn optimize_takes_named_bounds_as_the_sweep_does() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let run = |bounds: &[&'static str]| {
        let mut args = vec![
            "optimize",
            "--preset",
            "2",
            "--vary",
            "gy_m3=0.5:1.0",
            "--vary",
            "gz_m3=0.6:1.2",
            "--sweep-designs",
            "32",
            "--starts",
            "2",
            "--max-iterations",
            "25",
            "--json",
        ];
        args.extend(bounds);
        json(d, &args)
    };
    let free = run(&[]);
    let r = run(&["--bounds", "-0.5:0.5", "--bounds", "gz_m4=-1:-0.5"]);
    assert_eq!(r["bounds"], serde_json::json!([-0.5, 0.5]));
    assert_eq!(
        r["named_bounds"],
        serde_json::json!({"gz_m4": [-1.0, -0.5]})
    );
    // The bounds make some designs of the same first sweep infeasible.
    let feasible = |r: &serde_json::Value| r["sweep_feasible"].as_u64().unwrap();
    assert!(feasible(&r) < feasible(&free), "{r}\n{free}");
    for c in [&r["best"], &r["best_of_sweep"]] {
        for (name, v) in c["solved"].as_object().unwrap() {
            let v = v.as_f64().unwrap();
            let (lo, hi) = if name == "gz_m4" {
                (-1.0, -0.5)
            } else {
                (-0.5, 0.5)
            };
            assert!((lo..=hi).contains(&v), "{name} = {v}: {c}");
        }
    }
}

/// A bad `--bounds` gets the sweep's own message from `optimize`.
#[test]
fn bad_optimize_bounds_are_refused_with_the_sweeps_message() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // Each with what the message names: the range or the entry, and the reason.
    let cases: [(&[&str], &[&str]); 6] = [
        (&["1:0"], &["1:0", "empty range"]),
        (&["-1:1", "-2:2"], &["-2:2", "second"]),
        (&["gq_m2=0:1"], &["gq_m2"]),
        (
            &["kz_m3_n_per_m=1:2"],
            &["kz_m3_n_per_m", "not a solved parameter"],
        ),
        (&["gy_m2=0:1", "gy_m2=0:2"], &["gy_m2", "twice"]),
        (&["gy_m2=0:x"], &["gy_m2=0:x", "not a number"]),
    ];
    for (bounds, names) in cases {
        let mut optimize = vec!["optimize", "--preset", "2", "--vary", "gy_m3=0.5:1.0"];
        let mut sweep = vec!["sweep", "--preset", "2", "--vary", "gy_m3=0.5:1.0:3"];
        for b in bounds {
            optimize.extend(["--bounds", b]);
            sweep.extend(["--bounds", b]);
        }
        let names: Vec<&str> = ["--bounds"].iter().chain(names).copied().collect();
        let from_sweep = refused(d, &sweep, &names);
        let from_optimize = refused(d, &optimize, &names);
        assert_eq!(from_optimize, from_sweep, "{bounds:?}");
    }
}
