//! `rollaxis example 1`, the no-argument tour and `rollaxis design` through the binary.

use crate::common::cli::{entries, f64s, json, ok, rollaxis, stderr};

#[test]
fn example_1_reports_the_default_design_and_writes_into_out() {
    let dir = tempfile::tempdir().expect("tempdir");
    let v = json(dir.path(), &["example", "1", "--json"]);
    assert_eq!(v["example"], 1);
    // Nothing is solved: the solve fields are there, and null.
    assert_eq!(v["solutions"].as_array().map(Vec::len), Some(0));
    for key in [
        "backend",
        "cross_check",
        "kernel_skipped",
        "discarded_roots",
        "aligned",
    ] {
        assert!(v[key].is_null(), "{key}");
    }
    let design = &v["designs"][0];
    // The example is the same analysis as the single commands on the same design.
    let modes = json(dir.path(), &["modes", "--json"]);
    let check = json(dir.path(), &["check", "--json"]);
    assert_eq!(design["modes"]["frequencies_hz"], modes["frequencies_hz"]);
    assert_eq!(design["check"]["residual_16b"], check["residual_16b"]);
    assert_eq!(f64s(&design["modes"]["frequencies_hz"]).len(), 12);
    assert_eq!(
        entries(&dir.path().join("out")),
        ["example1_frf.csv", "example1_frf.png"]
    );
    let csv = std::fs::read_to_string(dir.path().join("out/example1_frf.csv")).expect("csv");
    assert_eq!(csv.lines().count(), 1 + 701);
}

#[test]
fn unknown_example_is_refused_with_the_available_ones() {
    let dir = tempfile::tempdir().expect("tempdir");
    let o = rollaxis(dir.path(), &["example", "99"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("available: 1"), "{}", stderr(&o));
    assert!(entries(dir.path()).is_empty());
}

#[test]
fn the_tour_runs_without_arguments_and_says_what_it_wrote() {
    let dir = tempfile::tempdir().expect("tempdir");
    let text = ok(dir.path(), &[]);
    assert!(text.contains("TRA"));
    for name in ["example1_frf.csv", "example1_frf.png"] {
        assert!(text.contains(&format!("wrote out/{name}")), "{text}");
        assert!(dir.path().join("out").join(name).is_file());
    }
}

#[test]
fn printed_default_design_reads_back_as_the_same_system() {
    let dir = tempfile::tempdir().expect("tempdir");
    let toml = ok(dir.path(), &["design", "--print-default"]);
    std::fs::write(dir.path().join("printed.toml"), &toml).expect("write");
    let from_file = json(dir.path(), &["modes", "--json", "--design", "printed.toml"]);
    let embedded = json(dir.path(), &["modes", "--json"]);
    assert_eq!(from_file["frequencies_hz"], embedded["frequencies_hz"]);

    let summary = json(
        dir.path(),
        &["design", "--json", "--design", "printed.toml"],
    );
    assert_eq!(summary["powertrain_mounts"], 4);
    assert_eq!(summary["frame_mounts"], 4);
    // x̂ of Γ_TRA is a unit vector along +x' (Eq. 3 and the conventions).
    let x = f64s(&summary["tra_axis_inertial"]);
    assert!((x.iter().map(|c| c * c).sum::<f64>() - 1.0).abs() < 1e-12);
    assert!(x[0] > 0.0);
    // r_g1,g2 keeps its length in Γ_TRA (ℜ' is a rotation).
    let r = f64s(&summary["r_g1_g2_tra_m"]);
    let length = |v: &[f64]| v.iter().map(|c| c * c).sum::<f64>().sqrt();
    assert!((length(&r) - length(&[-0.166, 0.054, -0.548])).abs() < 1e-12);
}
