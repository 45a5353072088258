//! Snapshots of the derived equations and of generated code, reviewed and committed. A change
//! in the derivation or in the code generator shows up here as a diff to review.

use rollaxis_derive::compatibility::substitute;
use rollaxis_derive::conditions::{condition_i, condition_ii};
use rollaxis_derive::least_squares::derive;
use rollaxis_derive::model::Mount;
use rollaxis_derive::symbols::{Body, MountSet, display};

fn lines(items: impl IntoIterator<Item = (String, String)>) -> String {
    items
        .into_iter()
        .map(|(k, v)| format!("{k}: {v}\n"))
        .collect()
}

#[test]
fn snapshot_conditions_for_two_fully_populated_mounts() {
    let mounts = Mount::symbolic_set(MountSet::Powertrain, 2);
    let ci = condition_i(&mounts, Body::Powertrain);
    let cii = condition_ii(&mounts);
    let compat = substitute(&cii, &mounts);
    let mut out = Vec::new();
    for (k, e) in ci.iter().enumerate() {
        out.push((format!("(16a) row {}", k + 1), display(e)));
    }
    for (k, e) in cii.iter().enumerate() {
        out.push((format!("(16b) row {}", k + 1), display(e)));
    }
    for (k, e) in compat.eq21.iter().enumerate() {
        out.push((format!("(21{})", ["a", "b", "c"][k]), display(e)));
    }
    for (k, e) in compat.p.iter().enumerate() {
        out.push((format!("P{}", k + 1), display(e)));
    }
    insta::assert_snapshot!(lines(out));
}

#[test]
fn snapshot_least_squares_residuals_of_example_iii() {
    let solved = [
        "ry_m1", "ry_m2", "ry_m3", "ry_m4", "rz_m2", "rz_m3", "rz_m4",
    ]
    .map(String::from);
    let ls = derive(4, &solved).expect("derivation");
    let mut out: Vec<(String, String)> = ls
        .residuals
        .iter()
        .zip(&ls.residuals_in_p)
        .map(|(r, p)| (r.label.clone(), display(p)))
        .collect();
    out.push(("rank".into(), ls.rank.to_string()));
    for (k, row) in ls.d.iter().enumerate() {
        let cells: Vec<String> = row.iter().map(display).collect();
        out.push((format!("D row {}", k + 1), cells.join(", ")));
    }
    insta::assert_snapshot!(lines(out));
}

fn function_source(file: &str, name: &str) -> String {
    let start = ["(", "<"]
        .iter()
        .find_map(|open| file.find(&format!("fn {name}{open}")))
        .unwrap_or_else(|| panic!("no function {name}"));
    let end = file[start..]
        .find("\n}\n")
        .map_or(file.len(), |e| start + e + 3);
    file[start..end].to_string()
}

#[test]
fn snapshot_generated_example_ii_kernel() {
    let spec = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../xtask/kernels.toml"
    ))
    .expect("spec");
    let files = rollaxis_derive::generate::generate(&spec).expect("generation");
    let kernels = files
        .iter()
        .find(|f| f.path == "generated/src/condition_i.rs")
        .expect("condition_i.rs");
    let source: String = [
        "cond_i_example_ii_n4_entries",
        "cond_i_example_ii_n4_lanes",
        "cond_i_example_ii_n4_residuals",
        "cond_i_example_ii_n4_equation_jacobian",
    ]
    .iter()
    .map(|f| function_source(&kernels.contents, f))
    .collect();
    insta::assert_snapshot!(source);
}
