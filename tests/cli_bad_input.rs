//! Bad input through the binary: exit code 2, one message naming the field or flag and the
//! reason, no panic, and no output file (not even a temporary one) left behind.

use crate::common::cli::refused;
use rollaxis::design_file::DEFAULT_DESIGN_TOML;

/// The default design with `from` replaced by `to` (which must occur).
fn edited(from: &str, to: &str) -> String {
    assert!(DEFAULT_DESIGN_TOML.contains(from), "{from}");
    DEFAULT_DESIGN_TOML.replacen(from, to, 1)
}

/// The default design without any table of the given array-of-tables name.
fn without(table: &str) -> String {
    let header = format!("[[{table}]]");
    let mut out = String::new();
    let mut skipping = false;
    for line in DEFAULT_DESIGN_TOML.lines() {
        if line.starts_with('[') {
            skipping = line == header;
        }
        if !skipping {
            out.push_str(line);
            out.push('\n');
        }
    }
    assert!(!out.contains(&header));
    out
}

fn refused_design(toml: &str, names: &[&str]) {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("bad.toml"), toml).expect("write");
    let mut all = vec!["bad.toml"];
    all.extend_from_slice(names);
    for command in [
        &[
            "frf", "--design", "bad.toml", "--out", "o.csv", "--plot", "o.png",
        ][..],
        &["modes", "--design", "bad.toml", "--json"],
        &["check", "--design", "bad.toml"],
        &["design", "--design", "bad.toml"],
        &["example", "1", "--design", "bad.toml"],
    ] {
        refused(dir.path(), command, &all);
    }
}

#[test]
fn non_positive_mass() {
    refused_design(
        &edited("mass_kg = 73.2", "mass_kg = 0.0"),
        &["powertrain.mass_kg", "positive"],
    );
    refused_design(
        &edited("mass_kg = 23.9", "mass_kg = -23.9"),
        &["frame.mass_kg", "positive"],
    );
}

#[test]
fn non_positive_stiffness() {
    refused_design(
        &edited("[336e3, 336e3, 840e3]", "[336e3, 0.0, 840e3]"),
        &["powertrain_mounts[0].stiffness_n_per_m.y", "positive"],
    );
    refused_design(
        &edited("[672e3, 672e3, 1680e3]", "[672e3, 672e3, -1680e3]"),
        &["frame_mounts[0].stiffness_n_per_m.z", "positive"],
    );
}

#[test]
fn inertia_that_is_not_positive_definite() {
    // Symmetric, positive diagonal, but an off-diagonal product larger than the moments allow.
    refused_design(
        &edited("[3.65, 0.0, 0.027]", "[3.65, 0.0, 5.0]").replacen(
            "[0.027, 0.0, 4.24]",
            "[5.0, 0.0, 4.24]",
            1,
        ),
        &["frame.inertia_kg_m2", "positive definite"],
    );
}

#[test]
fn nan_and_infinite_values() {
    refused_design(
        &edited("mass_kg = 73.2", "mass_kg = nan"),
        &["powertrain.mass_kg", "finite"],
    );
    refused_design(
        &edited("[336e3, 336e3, 840e3]", "[inf, 336e3, 840e3]"),
        &["powertrain_mounts[0].stiffness_n_per_m.x", "finite"],
    );
    refused_design(
        &edited(
            "r_g1_g2_inertial_m = [-0.166, 0.054, -0.548]",
            "r_g1_g2_inertial_m = [-0.166, -inf, -0.548]",
        ),
        &["r_g1_g2_inertial_m.y", "finite"],
    );
}

#[test]
fn zero_mounts() {
    refused_design(&without("powertrain_mounts"), &["powertrain_mounts"]);
    refused_design(&without("frame_mounts"), &["frame_mounts"]);
}

#[test]
fn malformed_toml() {
    refused_design(&edited("mass_kg = 73.2", "mass_kg = "), &["mass_kg"]);
    refused_design(&edited("[powertrain]", "[powertrain"), &["line"]);
}

#[test]
fn unknown_field() {
    refused_design(
        &edited("mass_kg = 73.2", "mass_kg = 73.2\nmass_lb = 161.4"),
        &["mass_lb"],
    );
}

#[test]
fn missing_design_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    refused(
        dir.path(),
        &["modes", "--design", "absent.toml"],
        &["absent.toml"],
    );
}

#[test]
fn bad_flag_values() {
    let dir = tempfile::tempdir().expect("tempdir");
    let frf = |extra: &[&'static str]| {
        let mut args = vec!["frf", "--out", "o.csv", "--plot", "o.png"];
        args.extend_from_slice(extra);
        args
    };
    let cases: &[(&[&str], &[&str])] = &[
        (&["--points", "-5"], &["--points", "at least 2"]),
        (&["--points", "0"], &["--points"]),
        (&["--points", "many"], &["--points"]),
        (&["--f-max-hz", "NaN"], &["--f-max-hz", "finite", "NaN"]),
        (&["--f-max-hz", "inf"], &["--f-max-hz", "finite"]),
        (&["--f-min-hz", "-1"], &["--f-min-hz", "negative"]),
        (
            &["--f-min-hz", "30", "--f-max-hz", "30"],
            &["--f-max-hz", "--f-min-hz"],
        ),
        (&["--f-min-hz", "40", "--f-max-hz", "10"], &["--f-max-hz"]),
        (&["--torque-n-m", "0"], &["--torque-n-m", "zero"]),
    ];
    for (extra, names) in cases {
        refused(dir.path(), &frf(extra), names);
    }
    refused(dir.path(), &["frf", "--plot", "o.svg"], &["--plot", "PNG"]);
    refused(
        dir.path(),
        &["frf", "--out", "same.png", "--plot", "same.png"],
        &["--plot"],
    );
    refused(
        dir.path(),
        &["design", "--print-default", "--design", "x.toml"],
        &["--print-default"],
    );
    refused(
        dir.path(),
        &["example", "1", "--points", "-3"],
        &["--points"],
    );
}

#[test]
fn unwritable_output() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("file"), "a file, not a directory").expect("write");
    refused(
        dir.path(),
        &["frf", "--out", "file/o.csv", "--plot", "o.png"],
        &["file/o.csv"],
    );
    // The CSV would be writable; the plot is not, so neither appears.
    refused(
        dir.path(),
        &["frf", "--out", "o.csv", "--plot", "file/o.png"],
        &["file/o.png"],
    );
    std::fs::create_dir(dir.path().join("d.csv")).expect("mkdir");
    refused(
        dir.path(),
        &["frf", "--out", "d.csv"],
        &["d.csv", "directory"],
    );
}
