//! `rollaxis sweep --solved` with principal stiffnesses (k'' of Eq. 5) through the binary: the
//! rows of a one-design sweep are the roots `solve` finds, the template kernel and the numeric
//! solver agree design by design, a mixed stiffness + location selection has γ' for its locations
//! only and its stiffness bounds judged, shards merge into the whole sweep, and a stiffness both
//! solved and varied or fixed, or an overdetermined selection, is refused before anything is
//! written.

use std::collections::HashMap;
use std::fs;
use std::path::Path;

use crate::common::cli::{json, ok, refused, sweep_json};
use crate::common::tables::{csv_records, parquet};

const STIFFNESSES: &str = "ky_m2_n_per_m,kz_m2_n_per_m,ky_m4_n_per_m,kz_m4_n_per_m";
const MIXED: &str = "gy_m2,gz_m2,ky_m4_n_per_m,kz_m4_n_per_m";

/// Example II's lowest root as a design file, `dir/ex2.toml`: a decoupled design whose
/// powertrain mounts have the principal stiffnesses (336, 336, 840) N/mm of Table 1.
fn decoupled_design(dir: &Path) -> &'static str {
    ok(
        dir,
        &["solve", "--preset", "2", "--save-design", "ex2.toml"],
    );
    "ex2.toml"
}

/// `rollaxis sweep` of `design` with condition (i) and `solved` solved, then `extra`.
fn selection_sweep<'a>(design: &'a str, solved: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let selection = [
        "sweep",
        "--design",
        design,
        "--condition",
        "powertrain",
        "--solved",
        solved,
    ];
    selection.iter().chain(extra).copied().collect()
}

fn number(row: &HashMap<String, String>, name: &str) -> f64 {
    row[name]
        .parse()
        .unwrap_or_else(|_| panic!("{name} = `{}` is not a number", row[name]))
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300)
}

/// The solved roots of `solve` on the design with `gz_m3` fixed: (λ, solved values by name).
fn solve_roots(
    dir: &Path,
    design: &str,
    gz_m3: &str,
    solved: &str,
) -> Vec<(f64, serde_json::Map<String, serde_json::Value>)> {
    let fix = format!("gz_m3={gz_m3}");
    let report = json(
        dir,
        &[
            "solve",
            "--design",
            design,
            "--condition",
            "powertrain",
            "--solved",
            solved,
            "--fix",
            &fix,
            "--json",
        ],
    );
    report["solutions"]
        .as_array()
        .expect("solutions")
        .iter()
        .map(|s| {
            (
                s["lambda_rad2_per_s2"].as_f64().expect("λ"),
                s["solved"].as_object().expect("solved").clone(),
            )
        })
        .collect()
}

#[test]
fn a_one_design_stiffness_sweep_finds_the_roots_of_solve() {
    let dir = tempfile::tempdir().expect("tempdir");
    let design = decoupled_design(dir.path());
    for gz_m3 in ["0.9", "1.1"] {
        let vary = format!("gz_m3={gz_m3}:{gz_m3}:1");
        let report = sweep_json(
            dir.path(),
            &selection_sweep(design, STIFFNESSES, &["--vary", &vary, "--out", "s.csv"]),
        );
        assert_eq!(report["solver"], "cond_i_stiffness_m2_m4_n4", "{report}");
        let (header, rows) = csv_records(&dir.path().join("s.csv"));
        for name in STIFFNESSES.split(',') {
            assert!(header.iter().any(|h| h == name), "{header:?}");
            assert!(!header.iter().any(|h| *h == format!("{name}_inertial")));
        }
        let roots = solve_roots(dir.path(), design, gz_m3, STIFFNESSES);
        assert_eq!(rows.len(), roots.len(), "gz_m3 = {gz_m3}: {rows:?}");
        for (row, (lambda, solved)) in rows.iter().zip(&roots) {
            assert_eq!(row["status"], "roots");
            assert!(close(number(row, "lambda_rad2_per_s2"), *lambda, 1e-12));
            assert_eq!(solved.len(), 4);
            for (name, value) in solved {
                let v = value.as_f64().expect("N/m");
                assert!(v > 0.0, "a solved stiffness is a mount");
                assert!(close(number(row, name), v, 1e-12), "{name}: {row:?}");
            }
        }
        // At the design's own γ the selection recovers the design's own stiffnesses (Table 1).
        if gz_m3 == "0.9" {
            let row = &rows[0];
            for (name, n_per_m) in [
                ("ky_m2_n_per_m", 336e3),
                ("kz_m2_n_per_m", 840e3),
                ("ky_m4_n_per_m", 336e3),
                ("kz_m4_n_per_m", 840e3),
            ] {
                assert!(close(number(row, name), n_per_m, 1e-9), "{name}: {row:?}");
            }
        }
    }
}

#[test]
fn template_kernel_and_numeric_stiffness_sweeps_agree() {
    let dir = tempfile::tempdir().expect("tempdir");
    let design = decoupled_design(dir.path());
    let base = [
        "sweep",
        "--design",
        design,
        "--vary",
        "gz_m3=0.7:1.2",
        "--vary",
        "gy_m3=0.6:0.8",
        "--random",
        "5",
        "--seed",
        "3",
    ];
    let run = |selection: &[&str], out: &str| {
        let mut args = base.to_vec();
        args.extend(selection);
        args.extend(["--out", out]);
        let report = sweep_json(dir.path(), &args);
        (report, csv_records(&dir.path().join(out)).1)
    };
    let selection = ["--condition", "powertrain", "--solved", STIFFNESSES];
    let (kernel_report, kernel) = run(&selection, "kernel.csv");
    let (named_report, named) = run(&["--kernel", "cond_i_stiffness_m2_m4_n4"], "named.csv");
    let mut numeric_selection = selection.to_vec();
    numeric_selection.push("--numeric");
    let (numeric_report, numeric) = run(&numeric_selection, "numeric.csv");
    assert_eq!(kernel_report["solver"], "cond_i_stiffness_m2_m4_n4");
    assert_eq!(named_report["solver"], "cond_i_stiffness_m2_m4_n4");
    assert_eq!(numeric_report["solver"], "numeric");
    assert_eq!(
        kernel, named,
        "the kernel by name is the kernel of the selection"
    );
    assert_eq!(kernel.len(), numeric.len());
    assert!(kernel.iter().filter(|r| r["status"] == "roots").count() >= 3);
    for (k, n) in kernel.iter().zip(&numeric) {
        assert_eq!(
            (&k["design"], &k["root"], &k["status"]),
            (&n["design"], &n["root"], &n["status"])
        );
        if k["status"] != "roots" {
            continue;
        }
        assert!(close(
            number(k, "lambda_rad2_per_s2"),
            number(n, "lambda_rad2_per_s2"),
            1e-9
        ));
        for name in STIFFNESSES.split(',') {
            assert!(
                close(number(k, name), number(n, name), 1e-8),
                "{name}: {k:?} vs {n:?}"
            );
        }
    }
}

#[test]
fn a_mixed_selection_has_inertial_ratios_for_its_locations_and_bounds_on_its_stiffnesses() {
    let dir = tempfile::tempdir().expect("tempdir");
    let design = decoupled_design(dir.path());
    // Example II's own γ of mount 2 (Table 1's stiffness of mount 4) decouple the design.
    let own = json(dir.path(), &["solve", "--preset", "2", "--json"]);
    let own = &own["solutions"][0]["solved"];
    let base = selection_sweep(design, MIXED, &["--vary", "gz_m3=0.9:1.1:3"]);
    let mut args = base.to_vec();
    args.extend(["--out", "m.parquet"]);
    let report = sweep_json(dir.path(), &args);
    assert_eq!(report["solver"], "cond_i_mixed_stiffness_location_n4");
    let batch = parquet(&dir.path().join("m.parquet"));
    let schema = batch.schema();
    let names: Vec<&str> = schema.fields().iter().map(|f| f.name().as_str()).collect();
    for name in MIXED.split(',') {
        assert!(names.contains(&name), "{names:?}");
    }
    assert!(names.contains(&"gy_m2_inertial") && names.contains(&"gz_m2_inertial"));
    assert!(
        !names
            .iter()
            .any(|n| n.starts_with("k") && n.ends_with("_inertial")),
        "{names:?}"
    );
    let column = |name: &str| {
        batch
            .column_by_name(name)
            .and_then(|c| {
                c.as_any()
                    .downcast_ref::<arrow_array::Float64Array>()
                    .cloned()
            })
            .unwrap_or_else(|| panic!("{name}"))
    };
    let (gz3, gy2, gz2, ky4, kz4) = (
        column("gz_m3"),
        column("gy_m2"),
        column("gz_m2"),
        column("ky_m4_n_per_m"),
        column("kz_m4_n_per_m"),
    );
    let at_own = (0..batch.num_rows())
        .filter(|&i| (gz3.value(i) - 0.9).abs() < 1e-12)
        .find(|&i| close(kz4.value(i), 840e3, 1e-9))
        .expect("a root at the design's own γ with its own stiffness");
    assert!(close(ky4.value(at_own), 336e3, 1e-9));
    assert!(close(
        gy2.value(at_own),
        own["gy_m2"].as_f64().expect("γ"),
        1e-9
    ));
    assert!(close(
        gz2.value(at_own),
        own["gz_m2"].as_f64().expect("γ"),
        1e-9
    ));

    // A stiffness range that excludes Table 1's 840 N/mm makes that root infeasible, and one
    // that contains it keeps it feasible; the γ range leaves the stiffnesses alone.
    for (range, feasible) in [("8.5e5:9e5", false), ("8e5:8.8e5", true)] {
        let bound = format!("kz_m4_n_per_m={range}");
        let mut args = base.to_vec();
        args.extend([
            "--bounds", "-1:1", "--bounds", &bound, "--out", "b.csv", "--top", "5",
        ]);
        let report = sweep_json(dir.path(), &args);
        let (_, rows) = csv_records(&dir.path().join("b.csv"));
        let row = rows
            .iter()
            .find(|r| {
                r["gz_m3"] == "0.9"
                    && r["status"] == "roots"
                    && close(number(r, "kz_m4_n_per_m"), 840e3, 1e-9)
            })
            .expect("the decoupled root");
        assert_eq!(row["in_bounds"], feasible.to_string(), "{range}: {row:?}");
        assert_eq!(row["feasible"], feasible.to_string());
        let top = report["top"].as_array().expect("top");
        assert!(
            top.iter().all(|t| {
                let k = t["solved"]["kz_m4_n_per_m"].as_f64().expect("N/m");
                let (lo, hi) = if feasible { (8e5, 8.8e5) } else { (8.5e5, 9e5) };
                (lo..=hi).contains(&k) && t["feasible"] == true
            }),
            "{top:?}"
        );
        assert!(
            top.iter()
                .all(|t| t["solved_gamma_inertial"].get("kz_m4_n_per_m").is_none())
        );
    }
    refused(
        dir.path(),
        &[&base[..], &["--bounds", "kz_m3_n_per_m=1:2"]].concat(),
        &["--bounds", "kz_m3_n_per_m", "not a solved parameter"],
    );
}

#[test]
fn shards_of_a_stiffness_sweep_merge_into_the_whole_and_other_selections_do_not() {
    let dir = tempfile::tempdir().expect("tempdir");
    let design = decoupled_design(dir.path());
    let base = selection_sweep(design, STIFFNESSES, &["--vary", "gz_m3=0.6:1.2:7"]);
    let with = |extra: &[&'static str]| [&base[..], extra].concat();
    sweep_json(dir.path(), &with(&["--out", "whole.csv"]));
    sweep_json(dir.path(), &with(&["--shard", "1/2", "--out", "p1.csv"]));
    sweep_json(dir.path(), &with(&["--shard", "2/2", "--out", "p2.csv"]));
    ok(
        dir.path(),
        &["sweep", "merge", "p2.csv", "p1.csv", "--out", "merged.csv"],
    );
    assert_eq!(
        fs::read(dir.path().join("merged.csv")).expect("merged"),
        fs::read(dir.path().join("whole.csv")).expect("whole")
    );
    // The same axes with a location solved instead of a stiffness are another sweep.
    let other = selection_sweep(
        design,
        MIXED,
        &[
            "--vary",
            "gz_m3=0.6:1.2:7",
            "--shard",
            "2/2",
            "--out",
            "q2.csv",
        ],
    );
    sweep_json(dir.path(), &other);
    refused(
        dir.path(),
        &["sweep", "merge", "p1.csv", "q2.csv", "--out", "bad.csv"],
        &["q2.csv"],
    );
}

#[test]
fn a_stiffness_both_solved_and_varied_or_fixed_is_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let design = decoupled_design(dir.path());
    let selection = selection_sweep(design, STIFFNESSES, &["--out", "s.csv"]);
    for numeric in [false, true] {
        let mut args = selection.to_vec();
        args.extend(["--vary", "kz_m4_n_per_m=5e5:9e5:3"]);
        if numeric {
            args.push("--numeric");
        }
        let err = refused(
            dir.path(),
            &args,
            &["--vary", "kz_m4_n_per_m", "solves this parameter"],
        );
        let solver = if numeric {
            "numeric solver"
        } else {
            "cond_i_stiffness_m2_m4_n4"
        };
        assert!(err.contains(solver), "{err}");
    }
    let mut args = selection.to_vec();
    args.extend(["--vary", "gz_m3=0.8:1:3", "--fix", "ky_m2_n_per_m=3e5"]);
    refused(
        dir.path(),
        &args,
        &["--fix", "ky_m2_n_per_m", "also solved"],
    );
}

#[test]
fn an_overdetermined_stiffness_selection_is_refused_with_the_counts() {
    let dir = tempfile::tempdir().expect("tempdir");
    // Three stiffnesses and λ_TRA against the five rows of (16a) that mounts in the mounting
    // plane leave (row 1 vanishes identically).
    for numeric in [false, true] {
        let mut args = vec![
            "sweep",
            "--condition",
            "powertrain",
            "--solved",
            "ky_m2_n_per_m,kz_m2_n_per_m,ky_m4_n_per_m",
            "--vary",
            "gz_m3=0.8:1:3",
            "--out",
            "s.parquet",
        ];
        if numeric {
            args.push("--numeric");
        }
        refused(
            dir.path(),
            &args,
            &[
                "overdetermined",
                "5 independent equations for 4 unknowns",
                "solve 1 more",
            ],
        );
    }
}

#[test]
fn a_design_whose_roots_need_a_non_positive_stiffness_has_its_own_status() {
    let dir = tempfile::tempdir().expect("tempdir");
    let design = decoupled_design(dir.path());
    let base = selection_sweep(design, STIFFNESSES, &["--vary", "gz_m3=0.5:0.6:6"]);
    let run = |extra: &[&'static str], out: &str| {
        let args = [&base[..], extra, &["--out", out]].concat();
        sweep_json(dir.path(), &args);
        csv_records(&dir.path().join(out)).1
    };
    let kernel = run(&[], "k.csv");
    let numeric = run(&["--numeric"], "n.csv");
    let statuses = |rows: &[HashMap<String, String>]| -> Vec<String> {
        rows.iter().map(|r| r["status"].clone()).collect()
    };
    assert_eq!(statuses(&kernel), statuses(&numeric));
    let no_mount: Vec<&HashMap<String, String>> = kernel
        .iter()
        .filter(|r| r["status"] == "non_positive_stiffness")
        .collect();
    assert!(
        !no_mount.is_empty() && no_mount.len() < kernel.len(),
        "{kernel:?}"
    );
    for row in &kernel {
        if row["status"] == "roots" {
            assert!(
                STIFFNESSES.split(',').all(|k| number(row, k) > 0.0),
                "{row:?}"
            );
        }
    }
    // The solver of `solve`, on that design, names the same reason.
    for row in no_mount {
        assert!(
            row["lambda_rad2_per_s2"].is_empty(),
            "no root columns: {row:?}"
        );
        let fix = format!("gz_m3={}", row["gz_m3"]);
        let err = refused(
            dir.path(),
            &[
                "solve",
                "--design",
                design,
                "--condition",
                "powertrain",
                "--solved",
                STIFFNESSES,
                "--fix",
                &fix,
                "--numeric",
            ],
            &["with a solved stiffness ≤ 0 (no mount)"],
        );
        assert!(!err.contains(", 0 with a solved stiffness"), "{err}");
    }
}
