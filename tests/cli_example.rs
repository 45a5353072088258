//! `rollaxis example 1`, the no-argument tour and `rollaxis design` through the binary.

use std::path::Path;

use rollaxis::analysis::frf::{self, FrfSettings};
use rollaxis::assembly::assemble;
use rollaxis::design::conditions::{condition_i, condition_i_scale};
use rollaxis::design::parameters::{GammaDesign, GammaParameter, MountSet};
use rollaxis::design::presets;
use rollaxis::model::Axis;
use serde_json::Value;

use crate::common::cli::{entries, f64s, json, ok, refused};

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
    refused(dir.path(), &["example", "99"], &["99", "available: 1"]);
}

/// Example I with the powertrain mount γ (Γ_TRA) of a reported root.
fn design_of_root(root: &Value) -> GammaDesign {
    let mut design = presets::example_i();
    for axis in Axis::ALL {
        let name = axis.to_string();
        for (mount, gamma) in f64s(&root["gamma_tra"][&name]).into_iter().enumerate() {
            let p = GammaParameter {
                set: MountSet::Powertrain,
                mount,
                axis,
            };
            design
                .set(p, gamma)
                .expect("a powertrain mount of Example I");
        }
    }
    design
}

/// The residual of condition (i) (Eq. 16a) on the assembled model, relative to its terms.
fn condition_i_relative(design: &GammaDesign, lambda: f64) -> f64 {
    let a = assemble(&design.system());
    condition_i(&a, lambda).amax() / condition_i_scale(&a, lambda)
}

/// A spectrum file of the tour against the direct solve on the design it names: the header, the
/// grid of the conventions, each complex amplitude, and its dB value re 1 mm (ε) or 1 deg (θ).
fn assert_spectrum_file(path: &Path, design: &GammaDesign) {
    let text = std::fs::read_to_string(path).expect("csv");
    let mut lines = text.lines();
    let mut header = vec!["frequency_hz".to_string()];
    let dofs = ["eps_x", "eps_y", "eps_z", "theta_x", "theta_y", "theta_z"];
    let unit = |j: usize| if j < 3 { ("1mm", "m") } else { ("1deg", "rad") };
    header.extend(
        dofs.iter()
            .enumerate()
            .map(|(j, d)| format!("{d}_db_re_{}", unit(j).0)),
    );
    for (j, d) in dofs.iter().enumerate() {
        header.extend(["re", "im"].map(|part| format!("{d}_{part}_{}", unit(j).1)));
    }
    assert_eq!(
        lines.next().map(|h| h.split(',').collect::<Vec<_>>()),
        Some(header.iter().map(String::as_str).collect())
    );
    let settings = FrfSettings::default();
    let expected = frf::direct(&assemble(&design.system()), &settings);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().expect("a number")).collect())
        .collect();
    assert_eq!(rows.len(), settings.points);
    for (row, (f, q)) in rows
        .iter()
        .zip(expected.frequency_hz.iter().zip(&expected.q_g1))
    {
        assert_eq!(row[0], *f, "{}", path.display());
        for j in 0..6 {
            let (re, im) = (row[7 + 2 * j], row[8 + 2 * j]);
            let close = |x: f64, y: f64| (x - y).abs() <= 1e-9 * q[j].norm();
            assert!(
                close(re, q[j].re) && close(im, q[j].im),
                "{}: {row:?} at {f} Hz, dof {j}: {}",
                path.display(),
                q[j]
            );
            let per_unit = if j < 3 {
                1e3
            } else {
                180.0 / std::f64::consts::PI
            };
            let db = 20.0 * (re.hypot(im) * per_unit).log10();
            assert!(
                (row[1 + j] - db).abs() <= 1e-9,
                "{}: dB at {f} Hz, dof {j}",
                path.display()
            );
        }
    }
}

/// The no-argument tour: Example I and Example II on the embedded design. Each root of Example II
/// decouples the roll on the assembled model, the powertrain on a rigid frame then has a pure
/// roll mode at Ω_TRA, the text prints the JSON's Ω_TRA, and each file written is the spectrum of
/// the design it names.
#[test]
fn the_tour_solves_example_ii_and_writes_the_spectra_of_both_designs() {
    let dir = tempfile::tempdir().expect("tempdir");
    let text = ok(dir.path(), &[]);
    let reports = json(tempfile::tempdir().expect("tempdir").path(), &["--json"]);
    let [one, two] = reports
        .as_array()
        .expect("one report per example")
        .as_slice()
    else {
        panic!("the tour runs Examples I and II: {reports}");
    };
    assert_eq!((&one["example"], &two["example"]), (&1.into(), &2.into()));

    // Example I is not decoupled: the check below can fail.
    let example_i = presets::example_i();
    let rayleigh = one["designs"][0]["check"]["lambda_rayleigh_rad2_per_s2"]
        .as_f64()
        .expect("λ (Rayleigh)");
    assert!(condition_i_relative(&example_i, rayleigh) > 1e-3);
    let roots = two["solutions"].as_array().expect("roots");
    assert!(!roots.is_empty(), "{two}");
    let mut previous = 0.0;
    for (k, root) in roots.iter().enumerate() {
        let lambda = root["lambda_rad2_per_s2"].as_f64().expect("λ");
        let omega_hz = root["omega_hz"].as_f64().expect("Ω");
        assert!(lambda > 0.0 && omega_hz > previous, "ascending in Ω_TRA");
        previous = omega_hz;
        assert!((omega_hz - lambda.sqrt() / std::f64::consts::TAU).abs() <= 1e-12 * omega_hz);
        let design = design_of_root(root);
        let residual = condition_i_relative(&design, lambda);
        assert!(residual <= 1e-9, "root {k}: residual {residual:e}");
        let printed = format!(
            "Root {} of {}{}: Ω_TRA = {omega_hz:.3} Hz, λ_TRA = {lambda:.6e} rad²/s²",
            k + 1,
            roots.len(),
            if k == 0 { " (lowest)" } else { "" }
        );
        assert!(text.contains(&printed), "`{printed}` not in:\n{text}");
    }

    // The drawn (lowest) root: the powertrain on a rigid frame has a pure roll about the TRA at
    // Ω_TRA (Eq. 16a is the eigenproblem of that sub-system); Example I's roll mode is not pure.
    let rigid = |report: &Value, design: usize| {
        report["designs"][design]["modes"]["subsystems"]["powertrain_on_rigid_frame"].clone()
    };
    let roll_energy = |sub: &Value| {
        let mode = &sub["modes"][sub["tra_roll_mode"].as_u64().expect("roll mode") as usize];
        (
            mode["frequency_hz"].as_f64().expect("f"),
            mode["energy_distribution_percent"]["g1.theta_x"]
                .as_f64()
                .expect("θx"),
        )
    };
    let (f_roll, theta_x) = roll_energy(&rigid(two, 1));
    let omega_hz = roots[0]["omega_hz"].as_f64().expect("Ω");
    assert!(
        (f_roll - omega_hz).abs() <= 1e-9 * omega_hz,
        "{f_roll} vs {omega_hz}"
    );
    assert!((theta_x - 100.0).abs() <= 1e-6, "θx energy {theta_x} %");
    assert!(roll_energy(&rigid(one, 0)).1 < 99.0);

    let drawn = design_of_root(&roots[0]);
    for (name, design) in [
        ("example1_frf.csv", &example_i),
        ("example2_frf.csv", &drawn),
    ] {
        assert!(text.contains(&format!("wrote out/{name}")), "{text}");
        assert_spectrum_file(&dir.path().join("out").join(name), design);
    }
    for name in ["example1_frf.png", "example2_fig4.png"] {
        assert!(text.contains(&format!("wrote out/{name}")), "{text}");
        let png = std::fs::read(dir.path().join("out").join(name)).expect("png");
        assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"), "{name} is a PNG");
    }
    assert_eq!(
        entries(&dir.path().join("out")),
        [
            "example1_frf.csv",
            "example1_frf.png",
            "example2_fig4.png",
            "example2_frf.csv"
        ]
    );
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
