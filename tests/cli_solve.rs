//! `example 2–4`, `solve`, `align` and the tour through the binary: the JSON contract of the
//! README, the files of the paper's figures, and physics cross-checks between commands.

use crate::common::cli;

use std::f64::consts::TAU;
use std::path::Path;

use crate::common::cli::{entries, f64s, json, ok, refused};
use serde_json::Value;

const SOLUTION_FIELDS: [&str; 11] = [
    "omega_hz",
    "lambda_rad2_per_s2",
    "gamma_tra",
    "gamma_inertial",
    "max_residual",
    "residual_16a",
    "residual_16b",
    "rank",
    "nullity",
    "objective",
    "null_space",
];

/// The contract of one solution list: every field, ascending Ω, Ω = √λ / 2π, one γ per mount and
/// axis, a vanishing residual.
fn check_solutions(solutions: &Value, mounts: usize) -> Vec<f64> {
    let list = solutions.as_array().expect("solutions");
    assert!(!list.is_empty());
    let mut omegas = Vec::new();
    for s in list {
        for field in SOLUTION_FIELDS {
            assert!(s.get(field).is_some(), "{field} missing in {s}");
        }
        let lambda = s["lambda_rad2_per_s2"].as_f64().expect("λ");
        let omega = s["omega_hz"].as_f64().expect("Ω");
        assert!((omega - lambda.sqrt() / TAU).abs() <= 1e-12 * omega);
        for key in ["gamma_tra", "gamma_inertial"] {
            for axis in ["x", "y", "z"] {
                assert_eq!(s[key][axis].as_array().expect("γ").len(), mounts);
            }
        }
        assert!(s["max_residual"].as_f64().expect("residual") <= 1e-9);
        omegas.push(omega);
    }
    assert!(omegas.windows(2).all(|w| w[0] < w[1]), "{omegas:?}");
    omegas
}

/// The TRA roll mode frequency of a sub-system reported by the example.
fn roll_mode_hz(design: &Value, subsystem: &str) -> f64 {
    let s = &design["modes"]["subsystems"][subsystem];
    let index = s["tra_roll_mode"].as_u64().expect("a roll mode") as usize;
    s["modes"][index]["frequency_hz"].as_f64().expect("f")
}

fn written(v: &Value) -> Vec<String> {
    let mut names: Vec<String> = v["frf"]["written"]
        .as_array()
        .expect("written")
        .iter()
        .map(|p| {
            Path::new(p.as_str().expect("path"))
                .file_name()
                .expect("file")
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    names.sort();
    names
}

#[test]
fn example_2_reports_every_root_and_draws_fig_4() {
    let dir = tempfile::tempdir().expect("tempdir");
    let v = json(dir.path(), &["example", "2", "--json"]);
    assert_eq!(v["example"], 2);
    let omegas = check_solutions(&v["solutions"], 4);
    assert!(v["solutions"][0]["objective"].is_null());
    // The drawn design is the lowest root: its powertrain on a rigid frame rolls at Ω_TRA.
    let ii = &v["designs"][1];
    assert_eq!(ii["modes"]["design"], "Example II");
    let roll = roll_mode_hz(ii, "powertrain_on_rigid_frame");
    assert!(
        (roll - omegas[0]).abs() <= 1e-9 * omegas[0],
        "{roll} vs {omegas:?}"
    );
    // … and condition (i) holds there, as `check` sees it.
    let r = f64s(&ii["check"]["residual_16a"]);
    let scale = v["solutions"][0]["lambda_rad2_per_s2"].as_f64().expect("λ");
    assert!(r.iter().all(|c| c.abs() <= 1e-9 * scale), "{r:?}");
    // What condition (i) alone leaves on the frame, (16b), as the solve and as `check` see it.
    let left = f64s(&v["solutions"][0]["residual_16b"]);
    let checked = f64s(&ii["check"]["residual_16b"]);
    let size = checked.iter().fold(0.0f64, |m, c| m.max(c.abs()));
    assert!(size > 0.0, "condition (ii) is not satisfied by Example II");
    for (a, b) in left.iter().zip(&checked) {
        assert!((a - b).abs() <= 1e-9 * size, "{left:?} vs {checked:?}");
    }
    let files = ["example2_fig4.png", "example2_frf.csv"];
    assert_eq!(written(&v), files);
    assert_eq!(entries(&dir.path().join("out")), files);
    // `solve --preset 2` is the same selection through the other command, by the same path.
    let s = json(dir.path(), &["solve", "--preset", "2", "--json"]);
    assert_eq!(s["example"], 2);
    assert_eq!(s["solutions"], v["solutions"]);
    for key in [
        "backend",
        "cross_check",
        "kernel_skipped",
        "discarded_roots",
    ] {
        assert_eq!(v[key], s[key], "{key}");
    }
    assert!(v["cross_check"].as_f64().expect("a kernel, cross-checked") <= 1e-9);
    for key in ["complex", "non_positive"] {
        assert!(v["discarded_roots"][key].is_u64(), "{key}");
    }
}

#[test]
fn example_2_variants_draw_fig_11() {
    let dir = tempfile::tempdir().expect("tempdir");
    let v = json(
        dir.path(),
        &[
            "example",
            "2",
            "--variant",
            "damping4",
            "--variant",
            "frame-stiff10",
            "--json",
            "--points",
            "71",
        ],
    );
    let fig11 = v["figures"]
        .as_array()
        .expect("figures")
        .iter()
        .find(|f| f["paper_figure"] == "Fig. 11")
        .expect("Fig. 11");
    assert_eq!(fig11["designs"].as_array().expect("designs").len(), 3);
    assert_eq!(
        written(&v),
        [
            "example2_damping4_frf.csv",
            "example2_fig11.png",
            "example2_fig4.png",
            "example2_frame-stiff10_frf.csv",
            "example2_frf.csv",
        ]
    );
    // Damping and frame mounts do not enter condition (i): the same roll mode on a rigid frame.
    let base = roll_mode_hz(&v["designs"][1], "powertrain_on_rigid_frame");
    for d in &v["designs"].as_array().expect("designs")[2..] {
        let f = roll_mode_hz(d, "powertrain_on_rigid_frame");
        assert!((f - base).abs() <= 1e-9 * base);
    }
}

#[test]
fn example_3_reports_the_least_squares_family() {
    let dir = tempfile::tempdir().expect("tempdir");
    let v = json(dir.path(), &["example", "3", "--json", "--points", "71"]);
    check_solutions(&v["solutions"], 4);
    for s in v["solutions"].as_array().expect("solutions") {
        assert!(s["objective"].as_f64().expect("J") >= 0.0);
        let rank = s["rank"].as_u64().expect("rank");
        let nullity = s["nullity"].as_u64().expect("nullity");
        assert_eq!(rank + nullity, 7, "seven γ are solved");
        assert_eq!(
            s["null_space"].as_array().expect("basis").len() as u64,
            nullity
        );
    }
    assert_eq!(written(&v), ["example3_fig5.png", "example3_frf.csv"]);
    // `solve --preset 3` is the same selection, solved by the same path.
    let s = json(dir.path(), &["solve", "--preset", "3", "--json"]);
    for key in ["backend", "cross_check", "kernel_skipped"] {
        assert_eq!(v[key], s[key], "{key}");
    }
    assert!(v["backend"].is_string());
}

fn example_4_derived(dir: &Path) -> Value {
    let args = ["example", "4", "--json", "--points", "71"];
    json(
        dir,
        &[&args[..], &["--frame-condition", "derived"]].concat(),
    )
}

#[test]
fn example_4_solves_the_frame_mounts_with_and_without_alignment() {
    let dir = tempfile::tempdir().expect("tempdir");
    let v = example_4_derived(dir.path());
    assert_eq!(v["frame_condition"], "derived");
    let unaligned = check_solutions(&v["solutions"], 4);
    let aligned = check_solutions(&v["aligned"]["solutions"], 4);
    // The derived reading's γ are frame mounts with which the frame, powertrain blocked, rolls at
    // Ω_TRA.
    for (design, omega) in [
        (&v["designs"][2], unaligned[0]),
        (&v["designs"][3], aligned[0]),
    ] {
        let roll = roll_mode_hz(design, "frame_with_powertrain_blocked");
        assert!((roll - omega).abs() <= 1e-9 * omega, "{roll} vs {omega}");
    }
    for report in [&v, &v["aligned"]] {
        assert!(report["backend"].is_string());
        if report["backend"] != "numeric" {
            assert!(report["cross_check"].as_f64().expect("cross-check") <= 1e-9);
        }
    }
    let alignment = &v["aligned"]["alignment"]["solutions"][0];
    assert!(alignment["tra_angle_rad"].as_f64().expect("angle") <= 1e-12);
    assert_eq!(alignment["positive_definite"], true);
    assert_eq!(
        written(&v),
        [
            "example4_aligned_frf.csv",
            "example4_coupled_roll_aligned_frf.csv",
            "example4_coupled_roll_frf.csv",
            "example4_fig10.png",
            "example4_fig8.png",
            "example4_fig8_frame_conditions.png",
            "example4_fig9.png",
            "example4_fig9_frame_conditions.png",
            "example4_frf.csv",
            "example4_printed_aligned_frf.csv",
            "example4_printed_frf.csv",
        ]
    );
}

/// The default reading is the print's; both readings are reported side by side, each layout
/// satisfying its own equations and not the other's, and the JSON of the other reading is the
/// same solve as the chosen reading in the other run.
#[test]
fn example_4_reports_both_frame_conditions_side_by_side() {
    let dir = tempfile::tempdir().expect("tempdir");
    let v = json(dir.path(), &["example", "4", "--json", "--points", "71"]);
    assert_eq!(v["frame_condition"], "printed");
    assert_eq!(v["backend"], "frame_example_iv_printed_n4");
    assert!(v["cross_check"].as_f64().expect("cross-check") <= 1e-9);
    assert!(v["kernel_skipped"].is_null());
    let other = &v["other_reading"];
    assert_eq!(other["frame_condition"], "derived");
    check_solutions(&v["solutions"], 4);
    check_solutions(&other["solutions"], 4);
    check_solutions(&other["aligned_solutions"], 4);
    let layouts = v["layouts"].as_array().expect("layouts");
    assert_eq!(
        layouts.len(),
        7,
        "Example II, four layouts, two coupled-roll ones"
    );
    assert!(layouts[0]["frame_condition"].is_null());
    assert!(v["notes"].as_array().expect("notes").is_empty());
    for l in &layouts[1..5] {
        let own = l["frame_condition"].as_str().expect("reading");
        let (mine, theirs) = match own {
            "printed" => ("residual_printed", "residual_derived"),
            _ => ("residual_derived", "residual_printed"),
        };
        assert!(l[mine].as_f64().expect("own residual") <= 1e-9, "{l}");
        assert!(l[theirs].as_f64().expect("other residual") >= 1e-3, "{l}");
    }
    let derived_run = example_4_derived(dir.path());
    assert_eq!(derived_run["other_reading"]["solutions"], v["solutions"]);
    assert_eq!(other["solutions"], derived_run["solutions"]);
}

/// Every listed kernel that fits the four-mount default design solves through `--kernel`, and its
/// roots are the numeric solver's (the cross-check the solver makes, reported in the JSON).
#[test]
fn kernels_are_listed_and_each_is_cross_checked_by_the_numeric_solver() {
    let dir = tempfile::tempdir().expect("tempdir");
    let listing = json(dir.path(), &["solve", "--list-kernels", "--json"]);
    let kernels = listing["kernels"].as_array().expect("kernels");
    assert!(!kernels.is_empty());
    let reading = |name: &str| {
        let k = kernels.iter().find(|k| k["name"] == name).expect(name);
        assert_eq!(k["condition"], "frame");
        k["frame_condition"].clone()
    };
    assert_eq!(reading("frame_example_iv_n4"), "derived");
    assert_eq!(reading("frame_example_iv_printed_n4"), "printed");
    let mut solved = 0;
    for k in kernels.iter().filter(|k| k["mounts"] == 4) {
        let name = k["name"].as_str().expect("name");
        let o = cli::rollaxis(dir.path(), &["solve", "--kernel", name, "--json"]);
        if !o.status.success() {
            // A kernel may have no real root on this design; it must say so, not print NaN.
            assert_eq!(o.status.code(), Some(2));
            assert!(o.stdout.is_empty());
            continue;
        }
        let v: Value = serde_json::from_slice(&o.stdout).expect("JSON");
        assert_eq!(v["backend"], name);
        assert!(v["cross_check"].as_f64().expect("cross-check") <= 1e-9);
        assert_eq!(v["solved"], k["solved"]);
        check_solutions(&v["solutions"], 4);
        solved += 1;
    }
    assert!(solved > 0, "no four-mount kernel solved the default design");
    // The preset's selection has a kernel: the preset goes through it as well.
    let preset = json(dir.path(), &["solve", "--preset", "2", "--json"]);
    assert!(preset["cross_check"].as_f64().expect("a kernel was used") <= 1e-9);
    refused(
        dir.path(),
        &["solve", "--kernel", "nope"],
        &["nope", "--list-kernels"],
    );
}

#[test]
fn solve_flags_gamma_outside_the_bounds_and_keeps_the_contract() {
    let dir = tempfile::tempdir().expect("tempdir");
    let args = [
        "solve",
        "--condition",
        "powertrain",
        "--solved",
        "gy_m2,gy_m4,gz_m2,gz_m4",
        "--fix",
        "gy_m3=0.8",
        "--json",
    ];
    let free = json(dir.path(), &args);
    assert!(free["example"].is_null());
    check_solutions(&free["solutions"], 4);
    assert!(free["solutions"][0]["outside_bounds"].is_null());
    assert_eq!(free["solutions"][0]["gamma_tra"]["y"][2], 0.8);
    // Bounds around the lowest root's γ (solved and fixed: `--bounds` refuses a fixed value
    // outside the range) flag nothing there.
    let gamma = &free["solutions"][0]["gamma_tra"];
    let values: Vec<f64> = ["x", "y", "z"]
        .iter()
        .flat_map(|axis| f64s(&gamma[axis]).into_iter().skip(1))
        .collect();
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min) - 1e-6;
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max) + 1e-6;
    let bounds = format!("{lo}:{hi}");
    let mut with_bounds = args.to_vec();
    with_bounds.extend(["--bounds", &bounds]);
    let bounded = json(dir.path(), &with_bounds);
    for (i, s) in bounded["solutions"]
        .as_array()
        .expect("solutions")
        .iter()
        .enumerate()
    {
        let outside = s["outside_bounds"].as_array().expect("flags");
        let expected: Vec<&str> = ["gy_m2", "gy_m4", "gz_m2", "gz_m4"]
            .into_iter()
            .filter(|n| !(lo..=hi).contains(&s["solved"][n].as_f64().expect("value")))
            .collect();
        assert_eq!(outside.len(), expected.len(), "root {i}: {outside:?}");
        if i == 0 {
            assert!(outside.is_empty());
        }
    }
    assert!(entries(dir.path()).is_empty(), "solve writes no files");
}

#[test]
fn align_returns_the_aligned_inertia_and_a_design_with_it_needs_no_change() {
    let dir = tempfile::tempdir().expect("tempdir");
    let v = json(dir.path(), &["align", "--solve", "tau,ixy2,ixz2", "--json"]);
    let s = &v["solutions"][0];
    for key in ["tau", "ix2", "iy2", "iz2", "ixy2", "ixz2", "iyz2"] {
        assert!(s[key].is_number(), "{key}");
    }
    assert!(s["tra_angle_rad"].as_f64().expect("angle") <= 1e-12);
    // Put the aligned products into a design file (Eq. 2b stores them negated): aligning that
    // design again changes no product.
    let ixy = s["ixy2"].as_f64().expect("ixy");
    let ixz = s["ixz2"].as_f64().expect("ixz");
    let toml = ok(dir.path(), &["design", "--print-default"]).replacen(
        "    [3.65, 0.0, 0.027],\n    [0.0, 0.678, 0.0],\n    [0.027, 0.0, 4.24],",
        &format!(
            "    [3.65, {:e}, {:e}],\n    [{:e}, 0.678, 0.0],\n    [{:e}, 0.0, 4.24],",
            -ixy, -ixz, -ixy, -ixz
        ),
        1,
    );
    std::fs::write(dir.path().join("aligned.toml"), toml).expect("write");
    let again = json(
        dir.path(),
        &[
            "align",
            "--solve",
            "tau,ixy2,ixz2",
            "--design",
            "aligned.toml",
            "--json",
        ],
    );
    let t = &again["solutions"][0];
    assert!((t["ixy2"].as_f64().expect("ixy") - ixy).abs() <= 1e-12);
    assert!((t["ixz2"].as_f64().expect("ixz") - ixz).abs() <= 1e-12);
    assert!((t["tau"].as_f64().expect("τ") - s["tau"].as_f64().expect("τ")).abs() <= 1e-12);
}

#[test]
fn the_tour_solves_example_ii_and_draws_it_against_example_i() {
    let dir = tempfile::tempdir().expect("tempdir");
    let text = ok(dir.path(), &[]);
    assert!(text.contains("Example II"), "{text}");
    for name in ["example2_fig4.png", "example2_frf.csv"] {
        assert!(text.contains(&format!("wrote out/{name}")), "{text}");
        assert!(dir.path().join("out").join(name).is_file());
    }
}

#[test]
fn bad_selections_are_refused_by_name() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let selection = ["solve", "--condition", "powertrain", "--solved"];
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        selection.iter().chain(extra).copied().collect()
    };
    refused(d, &with(&["gy_m2,gq_m3"]), &["gq_m3", "--solved"]);
    refused(
        d,
        &with(&["gy_m7,gy_m4,gz_m2,gz_m4"]),
        &["gy_m7", "does not exist"],
    );
    refused(
        d,
        &with(&["gy_m2,gy_m4,gz_m2,gz_m4", "--fix", "gy_m2=1"]),
        &["gy_m2", "fixed or solved"],
    );
    refused(
        d,
        &with(&["gy_m2,gy_m4,gz_m2,gz_m4", "--fix", "gy_m3=NaN"]),
        &["gy_m3", "finite"],
    );
    refused(
        d,
        &with(&[
            "gy_m2,gy_m4,gz_m2,gz_m4",
            "--fix",
            "gy_m3=5",
            "--bounds",
            "-2:2",
        ]),
        &["gy_m3", "out of range"],
    );
    refused(
        d,
        &with(&["gy_m2,gy_m4,gz_m2,gz_m4,gx_m1"]),
        &[
            "underdetermined",
            "powertrain",
            "5 independent equations for 6 unknowns",
        ],
    );
    refused(
        d,
        &with(&["gy_m2,gy_m4,gz_m2"]),
        &[
            "overdetermined",
            "powertrain",
            "5 independent equations for 4 unknowns",
        ],
    );
    refused(
        d,
        &with(&["gy_b2,gy_m4,gz_m2,gz_m4"]),
        &["gy_b2", "does not enter"],
    );
    refused(
        d,
        &["solve", "--preset", "5"],
        &["--preset", "available: 2, 3, 4"],
    );
    refused(d, &["solve"], &["--preset", "--condition"]);
    refused(
        d,
        &["example", "3", "--variant", "damping4"],
        &["--variant", "example 2"],
    );
    refused(
        d,
        &["example", "2", "--variant", "damping5"],
        &["--variant", "damping5"],
    );
}

/// Mount 1 far below and mount 3 far above the c.g. leave the roll row of Example II without a
/// real root (the library test checks this against the paper's elimination).
#[test]
fn a_selection_with_no_real_root_is_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let args = [
        "solve", "--preset", "2", "--fix", "gz_m1=-6", "--fix", "gz_m3=6",
    ];
    refused(dir.path(), &args, &["no real root", "complex"]);
    let mut json = args.to_vec();
    json.push("--json");
    refused(dir.path(), &json, &["no real root"]);
}

#[test]
fn bad_alignments_are_refused_by_name() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    refused(d, &["align", "--solve", "tau,ixy2"], &["--solve", "three"]);
    refused(d, &["align", "--solve", "tau,ixy2,ixq"], &["ixq"]);
    refused(
        d,
        &["align", "--solve", "tau,ix2,ixz2"],
        &["ix2", "does not enter"],
    );
    refused(d, &["align", "--solve", "ixy2,ixz2,iyz2"], &["tau"]);
    refused(
        d,
        &["align", "--solve", "ixy2,ixz2,iyz2", "--fix", "tau=1"],
        &["no real solution", "ixy2, ixz2, iyz2"],
    );
    refused(
        d,
        &["align", "--solve", "tau,ixy2,ixz2", "--fix", "iy2=-1"],
        &["iy2", "out of range"],
    );
    refused(
        d,
        &["align", "--solve", "tau,ixy2,ixz2", "--fix", "ixz2=0.1"],
        &["ixz2", "fixed"],
    );
}

/// `--family`: another member of Example III's family, in the same contract; its components
/// along the reported null-space basis are the coefficients asked for, and P4 = λ I_x1 holds at
/// its own λ (the library test checks J against an independent minimum-norm solution).
#[test]
fn solve_family_returns_the_member_asked_for() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let minimum = json(d, &["solve", "--preset", "3", "--json"]);
    assert!(minimum["family"].is_null());
    let c = [0.1, -0.2, 0.0];
    let member = json(
        d,
        &["solve", "--preset", "3", "--family", "0.1,-0.2,0", "--json"],
    );
    assert_eq!(member["example"], 3);
    assert_eq!(member["backend"], "numeric");
    assert_eq!(f64s(&member["family"]), c);
    check_solutions(&member["solutions"], 4);
    let names: Vec<&str> = member["solved"]
        .as_array()
        .expect("names")
        .iter()
        .map(|n| n.as_str().expect("name"))
        .collect();
    for (m, s) in member["solutions"]
        .as_array()
        .expect("members")
        .iter()
        .zip(minimum["solutions"].as_array().expect("roots"))
    {
        let basis = |v: &Value| -> Vec<Vec<f64>> {
            v["null_space"]
                .as_array()
                .expect("basis")
                .iter()
                .map(f64s)
                .collect()
        };
        for (u, w) in basis(m).iter().zip(basis(s)) {
            assert!(
                u.iter().zip(&w).all(|(a, b)| (a - b).abs() <= 1e-9),
                "one basis"
            );
        }
        assert!(m["objective"].as_f64().expect("J") >= 0.0);
        let gamma: Vec<f64> = names
            .iter()
            .map(|n| m["solved"][n].as_f64().expect("γ"))
            .collect();
        for (v, ck) in m["null_space"].as_array().expect("basis").iter().zip(c) {
            let along: f64 = f64s(v).iter().zip(&gamma).map(|(a, b)| a * b).sum();
            assert!((along - ck).abs() <= 1e-9, "{along} vs {ck}");
        }
    }
    refused(
        d,
        &["solve", "--preset", "3", "--family", "0.1"],
        &["3 coefficient", "not 1"],
    );
    refused(
        d,
        &["solve", "--preset", "2", "--family", "0.1"],
        &["least-squares", "isolated roots"],
    );
    refused(
        d,
        &["solve", "--preset", "3", "--family", "0.1,NaN,0"],
        &["--family", "finite"],
    );
    refused(
        d,
        &[
            "solve",
            "--kernel",
            "cond_i_example_ii_n4",
            "--family",
            "0.1",
        ],
        &["--family", "--kernel"],
    );
}

fn lambdas_and_solved(v: &Value) -> Vec<(f64, Vec<(String, f64)>)> {
    v["solutions"]
        .as_array()
        .expect("solutions")
        .iter()
        .map(|s| {
            let solved = s["solved"]
                .as_object()
                .expect("solved")
                .iter()
                .map(|(k, x)| (k.clone(), x.as_f64().expect("number")))
                .collect();
            (s["lambda_rad2_per_s2"].as_f64().expect("λ"), solved)
        })
        .collect()
}

#[test]
fn solve_numeric_agrees_with_the_kernel_on_example_ii() {
    let dir = tempfile::tempdir().expect("tempdir");
    let kernel = json(dir.path(), &["solve", "--preset", "2", "--json"]);
    let numeric = json(
        dir.path(),
        &["solve", "--preset", "2", "--numeric", "--json"],
    );
    assert_ne!(kernel["backend"], "numeric");
    assert_eq!(numeric["backend"], "numeric");
    assert!(numeric["cross_check"].is_null() && numeric["kernel_skipped"].is_null());
    let (k, n) = (lambdas_and_solved(&kernel), lambdas_and_solved(&numeric));
    assert_eq!(k.len(), n.len());
    for ((lk, sk), (ln, sn)) in k.iter().zip(&n) {
        assert!((lk - ln).abs() <= 1e-9 * ln, "{lk} vs {ln}");
        for ((a, x), (b, y)) in sk.iter().zip(sn) {
            assert_eq!(a, b);
            assert!((x - y).abs() <= 1e-9 * y.abs().max(1.0), "{a}: {x} vs {y}");
        }
    }
}

/// Every γ of the lowest Example II root fixed, its powertrain stiffnesses of mounts 2 and 4
/// solved: the design's own stiffnesses (the embedded design's) are the one root.
/// A kernel answers in its own order of unknowns; the report must name each value by the user's.
#[test]
fn a_kernel_names_its_values_in_the_order_the_user_gave() {
    let dir = tempfile::tempdir().expect("tempdir");
    let solve = |extra: &[&str]| {
        let mut args = vec![
            "solve",
            "--condition",
            "powertrain",
            "--solved",
            "gz_m4,gy_m2,gz_m2,gy_m4",
            "--json",
        ];
        args.extend(extra);
        json(dir.path(), &args)
    };
    let (kernel, numeric) = (solve(&[]), solve(&["--numeric"]));
    assert_eq!(kernel["backend"], "cond_i_example_ii_n4");
    let (k, n) = (lambdas_and_solved(&kernel), lambdas_and_solved(&numeric));
    assert_eq!(k.len(), n.len());
    for ((_, sk), (_, sn)) in k.iter().zip(&n) {
        let mut by_name: Vec<_> = sn.clone();
        by_name.sort_by(|a, b| a.0.cmp(&b.0));
        let mut ours: Vec<_> = sk.clone();
        ours.sort_by(|a, b| a.0.cmp(&b.0));
        for ((a, x), (b, y)) in ours.iter().zip(&by_name) {
            assert_eq!(a, b);
            assert!((x - y).abs() <= 1e-9 * y.abs().max(1.0), "{a}: {x} vs {y}");
        }
    }
}

#[test]
fn stiffness_unknowns_give_back_the_stiffness_of_the_decoupled_design() {
    let dir = tempfile::tempdir().expect("tempdir");
    let ii = json(dir.path(), &["solve", "--preset", "2", "--json"]);
    let root = &ii["solutions"][0];
    let mut fixes = Vec::new();
    for (axis, values) in root["gamma_tra"].as_object().expect("γ") {
        for (i, v) in f64s(values).iter().enumerate() {
            fixes.push(format!("g{axis}_m{}={v:?}", i + 1));
        }
    }
    let names = [
        "ky_m2_n_per_m",
        "kz_m2_n_per_m",
        "ky_m4_n_per_m",
        "kz_m4_n_per_m",
    ];
    let solved = names.join(",");
    let mut args = vec![
        "solve",
        "--condition",
        "powertrain",
        "--solved",
        &solved,
        "--json",
    ];
    for f in &fixes {
        args.extend(["--fix", f.as_str()]);
    }
    let v = json(dir.path(), &args);
    assert_eq!(v["backend"], "cond_i_stiffness_m2_m4_n4", "{v}");
    assert!(v["cross_check"].as_f64().is_some_and(|d| d <= 1e-9), "{v}");
    let found = lambdas_and_solved(&v);
    assert_eq!(found.len(), 1, "{v}");
    let lambda = root["lambda_rad2_per_s2"].as_f64().expect("λ");
    assert!((found[0].0 - lambda).abs() <= 1e-9 * lambda);
    let design = rollaxis::design::presets::example_i();
    for (name, value) in &found[0].1 {
        let p: rollaxis::design::parameters::Unknown = name.parse().expect("a name");
        let own = design.get(p).expect("exists");
        assert!(
            (value - own).abs() <= 1e-8 * own,
            "{name}: {value} vs {own}"
        );
    }
    assert!(
        v["solutions"][0]["max_residual"]
            .as_f64()
            .expect("residual")
            <= 1e-9
    );
}

/// The lowest Example II root with the location of mount 2 and the stiffnesses of mount 4
/// solved (the mixed template kernel, k''·r products): that root is among the kernel's roots.
#[test]
fn a_mixed_stiffness_and_location_selection_is_solved_by_its_template_kernel() {
    let dir = tempfile::tempdir().expect("tempdir");
    let ii = json(dir.path(), &["solve", "--preset", "2", "--json"]);
    let root = &ii["solutions"][0];
    let solved_locations = ["gy_m2", "gz_m2"];
    let mut fixes = Vec::new();
    for (axis, values) in root["gamma_tra"].as_object().expect("γ") {
        for (i, v) in f64s(values).iter().enumerate() {
            let name = format!("g{axis}_m{}", i + 1);
            if !solved_locations.contains(&name.as_str()) {
                fixes.push(format!("{name}={v:?}"));
            }
        }
    }
    let mut args = vec![
        "solve",
        "--condition",
        "powertrain",
        "--solved",
        "gy_m2,gz_m2,ky_m4_n_per_m,kz_m4_n_per_m",
        "--json",
    ];
    for f in &fixes {
        args.extend(["--fix", f.as_str()]);
    }
    let v = json(dir.path(), &args);
    assert_eq!(v["backend"], "cond_i_mixed_stiffness_location_n4", "{v}");
    assert!(v["cross_check"].as_f64().is_some_and(|d| d <= 1e-9), "{v}");
    let lambda = root["lambda_rad2_per_s2"].as_f64().expect("λ");
    let design = rollaxis::design::presets::example_i();
    let own = |name: &str| {
        design
            .get(
                name.parse::<rollaxis::design::parameters::Unknown>()
                    .expect("name"),
            )
            .expect("exists")
    };
    let gamma = |axis: &str| root["gamma_tra"][axis][1].as_f64().expect("γ");
    let found = lambdas_and_solved(&v);
    let matching = found
        .iter()
        .find(|(l, _)| (l - lambda).abs() <= 1e-9 * lambda);
    let (_, values) = matching.unwrap_or_else(|| panic!("Example II's root among {found:?}"));
    for (name, value) in values {
        let expected = match name.as_str() {
            "gy_m2" => gamma("y"),
            "gz_m2" => gamma("z"),
            other => own(other),
        };
        assert!(
            (value - expected).abs() <= 1e-8 * expected.abs().max(1.0),
            "{name}: {value} vs {expected}"
        );
    }
}

#[test]
fn tilted_mounts_refuse_an_overdetermined_selection_and_solve_a_square_one() {
    let dir = tempfile::tempdir().expect("tempdir");
    let design = cli::tilted_design(dir.path());
    let design = design.to_str().expect("utf-8");
    let solve = [
        "solve",
        "--design",
        design,
        "--condition",
        "powertrain",
        "--solved",
    ];
    let with = |names: &'static str| -> Vec<&str> {
        solve.iter().copied().chain([names, "--json"]).collect()
    };
    refused(
        dir.path(),
        &with("gy_m2,gy_m4,gz_m2,gz_m4"),
        &[
            "overdetermined",
            "powertrain",
            "6 independent equations for 5 unknowns",
        ],
    );
    let five = with("gy_m1,gy_m2,gy_m4,gz_m2,gz_m4");
    let v = json(dir.path(), &five);
    // The template kernel answers (its action form separates the roots although ry_m1 takes one
    // value at all four of this mirrored design), confirmed by the numeric solver.
    assert_eq!(v["backend"], "cond_i_general_plane_n4", "{v}");
    assert!(v["kernel_skipped"].is_null(), "{v}");
    assert!(v["cross_check"].as_f64().is_some_and(|d| d <= 1e-9), "{v}");
    let forced: Vec<&str> = five.iter().copied().chain(["--numeric"]).collect();
    let numeric = json(dir.path(), &forced);
    assert_eq!(numeric["backend"], "numeric");
    let (k, n) = (lambdas_and_solved(&v), lambdas_and_solved(&numeric));
    assert_eq!(k.len(), n.len(), "{v} {numeric}");
    for ((lk, sk), (ln, sn)) in k.iter().zip(&n) {
        assert!((lk - ln).abs() <= 1e-8 * ln, "{lk} vs {ln}");
        for ((a, x), (b, y)) in sk.iter().zip(sn) {
            assert_eq!(a, b);
            assert!((x - y).abs() <= 1e-8 * y.abs().max(1.0), "{a}: {x} vs {y}");
        }
    }
    let real = v["solutions"].as_array().expect("solutions").len() as u64
        + v["discarded_roots"]["non_positive"]
            .as_u64()
            .expect("count");
    assert_eq!(
        (real, v["discarded_roots"]["complex"].as_u64()),
        (2, Some(2))
    );
    check_solutions(&v["solutions"], 4);
}

#[test]
fn bad_stiffness_unknowns_are_refused_by_name() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let selection = ["solve", "--condition", "powertrain", "--solved"];
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        selection.iter().chain(extra).copied().collect()
    };
    refused(
        d,
        &with(&["gy_m2,kq_m2_n_per_m,gz_m2,gz_m4"]),
        &["kq_m2_n_per_m", "--solved", "principal stiffness"],
    );
    refused(
        d,
        &with(&["gy_m2,gy_m4,kz_m9_n_per_m,gz_m4"]),
        &["kz_m9_n_per_m", "does not exist"],
    );
    refused(
        d,
        &with(&[
            "gy_m2,gy_m4,kz_m2_n_per_m,gz_m4",
            "--fix",
            "kz_m2_n_per_m=8e5",
        ]),
        &["kz_m2_n_per_m", "fixed or solved"],
    );
    refused(
        d,
        &with(&["gy_m2,gy_m4,gz_m2,gz_m4", "--fix", "kz_m3_n_per_m=-1e5"]),
        &["kz_m3_n_per_m", "positive"],
    );
    refused(
        d,
        &with(&["gy_m2,gy_m4,gz_m2,gz_m4,kz_m2_n_per_m"]),
        &["underdetermined", "5 independent equations for 6 unknowns"],
    );
}
