//! Sweeps of stiffnesses, angles and inertias through the binary: every row equals `rollaxis
//! solve` on a design file written with that row's values, an unphysical inertia is a row with a
//! status, and bad parameters are refused before anything is written.

use std::fs;
use std::path::Path;

use rollaxis::design_file::DEFAULT_DESIGN_TOML;

use crate::common::cli::{self, json, ok};
use crate::common::tables::csv_records;

fn number(row: &std::collections::HashMap<String, String>, name: &str) -> f64 {
    row[name]
        .parse()
        .unwrap_or_else(|_| panic!("{name} = `{}` is not a number", row[name]))
}

/// Replaces the `n`th (0-based) occurrence of `old` in `text`.
fn replace_nth(text: &str, old: &str, n: usize, new: &str) -> String {
    let (at, _) = text
        .match_indices(old)
        .nth(n)
        .unwrap_or_else(|| panic!("`{old}` occurs fewer than {} times", n + 1));
    format!("{}{new}{}", &text[..at], &text[at + old.len()..])
}

const MOUNT_STIFFNESS: &str = "stiffness_n_per_m = [336e3, 336e3, 840e3]";
const INERTIA_ROWS: &str = "    [1.94, -0.129, -0.415],\n    [-0.129, 3.43, 0.073],";

/// Every root row of the sweep in `csv` equals the roots `solve_args` report on the design file
/// `design_for(row)`: same count, same λ, same solved γ.
fn assert_rows_equal_solve(
    dir: &Path,
    csv: &Path,
    design_for: impl Fn(&std::collections::HashMap<String, String>) -> String,
    solve_args: &[&str],
) {
    let rows = csv_records(csv).1;
    let designs: std::collections::BTreeSet<String> =
        rows.iter().map(|r| r["design"].clone()).collect();
    assert!(designs.len() > 1, "the sweep has {} designs", designs.len());
    for design in designs {
        let roots: Vec<_> = rows.iter().filter(|r| r["design"] == design).collect();
        assert!(
            roots.iter().all(|r| r["status"] == "roots"),
            "design {design}: {roots:?}"
        );
        let file = dir.join(format!("design{design}.toml"));
        fs::write(&file, design_for(roots[0])).expect("design file");
        let mut args = vec!["solve", "--design", file.to_str().expect("utf-8 path")];
        args.extend(solve_args);
        args.push("--json");
        let solved = json(dir, &args);
        let solutions = solved["solutions"].as_array().expect("solutions");
        assert_eq!(solutions.len(), roots.len(), "design {design}: {solved}");
        for (row, solution) in roots.iter().zip(solutions) {
            let (a, b) = (
                number(row, "lambda_rad2_per_s2"),
                solution["lambda_rad2_per_s2"].as_f64().expect("λ"),
            );
            assert!((a - b).abs() <= 1e-12 * b, "design {design}: λ {a} vs {b}");
            let gammas = solution["solved"].as_object().expect("solved γ");
            assert!(!gammas.is_empty());
            for (name, value) in gammas {
                let (a, b) = (number(row, name), value.as_f64().expect("γ"));
                assert!(
                    (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
                    "design {design}: {name} {a} vs {b}"
                );
            }
        }
    }
}

#[test]
fn a_stiffness_and_angle_sweep_row_is_the_solve_of_that_design_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let base = dir.path().join("base.toml");
    fs::write(&base, DEFAULT_DESIGN_TOML).expect("design file");
    let kernel = "cond_i_example_ii_n4";
    ok(
        dir.path(),
        &[
            "sweep",
            "--kernel",
            kernel,
            "--design",
            "base.toml",
            "--vary",
            "kz_m2_n_per_m=6e5:1e6:3",
            "--vary",
            "phix_m3_deg=20:40:2",
            "--out",
            "s.csv",
        ],
    );
    assert_rows_equal_solve(
        dir.path(),
        &dir.path().join("s.csv"),
        |row| {
            let stiffness = replace_nth(
                DEFAULT_DESIGN_TOML,
                MOUNT_STIFFNESS,
                1,
                &format!(
                    "stiffness_n_per_m = [336e3, 336e3, {}]",
                    row["kz_m2_n_per_m"]
                ),
            );
            replace_nth(
                &stiffness,
                "phi_x_deg = 30.0",
                1,
                &format!("phi_x_deg = {}", row["phix_m3_deg"]),
            )
        },
        &["--kernel", kernel],
    );
}

#[test]
fn an_inertia_sweep_row_is_the_solve_of_that_design_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    ok(
        dir.path(),
        &[
            "sweep",
            "--preset",
            "2",
            "--vary",
            "ixy1_kg_m2=0.05:0.2:3",
            "--vary",
            "iy1_kg_m2=3.2:3.6:2",
            "--out",
            "s.csv",
        ],
    );
    // Eq. (2b): the matrix holds the products of inertia negated.
    assert_rows_equal_solve(
        dir.path(),
        &dir.path().join("s.csv"),
        |row| {
            let (ixy, iy) = (&row["ixy1_kg_m2"], &row["iy1_kg_m2"]);
            DEFAULT_DESIGN_TOML.replace(
                INERTIA_ROWS,
                &format!("    [1.94, -{ixy}, -0.415],\n    [-{ixy}, {iy}, 0.073],"),
            )
        },
        &["--preset", "2"],
    );
}

#[test]
fn unphysical_inertias_are_rows_with_a_status() {
    let dir = tempfile::tempdir().expect("tempdir");
    let report = json(
        dir.path(),
        &[
            "sweep",
            "--preset",
            "2",
            "--vary",
            "ixy1_kg_m2=0:3:7",
            "--out",
            "s.csv",
            "--json",
        ],
    );
    let rows = csv_records(&dir.path().join("s.csv")).1;
    let unphysical = rows
        .iter()
        .filter(|r| r["status"] == "unphysical_inertia")
        .count() as u64;
    assert!(unphysical > 0 && unphysical < 7, "{rows:?}");
    assert_eq!(
        report["designs_by_status"]["unphysical_inertia"].as_u64(),
        Some(unphysical)
    );
    // A design that is not positive definite has no root columns, and never NaN.
    for row in &rows {
        assert!(row.values().all(|v| !v.contains("NaN")), "{row:?}");
        if row["status"] == "unphysical_inertia" {
            assert!(row["lambda_rad2_per_s2"].is_empty(), "{row:?}");
        }
    }
}

#[test]
fn bad_parameters_are_refused_naming_them() {
    for (vary, expected) in [
        (
            "kq_m2_n_per_m=1e5:2e5:3",
            &["kq_m2_n_per_m", "not a design parameter"][..],
        ),
        ("kz_m2=1e5:2e5:3", &["kz_m2", "not a design parameter"]),
        ("kz_m2_n_per_m=0:2e5:3", &["kz_m2_n_per_m", "positive"]),
        ("kz_m2_n_per_m=-1e5:2e5:3", &["kz_m2_n_per_m", "positive"]),
        ("kz_m2_n_per_m=2e5:1e5:3", &["kz_m2_n_per_m", "empty"]),
        ("kz_m2_n_per_m=1e5:2e5:0", &["kz_m2_n_per_m", "empty"]),
        ("ix1_kg_m2=0:2:3", &["ix1_kg_m2", "positive"]),
        (
            "kz_m7_n_per_m=1e5:2e5:3",
            &["kz_m7_n_per_m", "no such mount"],
        ),
        ("phix_b1_deg=0:20:3", &["phix_b1_deg", "inertial"]),
        (
            "ixy3_kg_m2=0:1:3",
            &["ixy3_kg_m2", "not a design parameter"],
        ),
    ] {
        let dir = tempfile::tempdir().expect("tempdir");
        let args = ["sweep", "--preset", "2", "--vary", vary, "--out", "s.csv"];
        cli::refused(dir.path(), &args, expected);
    }
}
