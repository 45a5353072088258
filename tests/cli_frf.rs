//! `rollaxis frf` through the binary: the CSV table, the PNG plot, overlays, and the agreement
//! of the reported peaks, the dB columns and the complex SI columns with each other.

use std::path::Path;

use crate::common::cli::{entries, json, ok};

struct Csv {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

fn read_csv(path: &Path) -> Csv {
    let text = std::fs::read_to_string(path).expect("csv written");
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|x| x.parse::<f64>().unwrap_or_else(|_| panic!("number: {x}")))
                .collect()
        })
        .collect();
    Csv { header, rows }
}

fn column(csv: &Csv, name: &str) -> usize {
    csv.header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("column {name} in {:?}", csv.header))
}

#[test]
fn csv_has_one_row_per_point_and_db_agrees_with_the_complex_response() {
    let dir = tempfile::tempdir().expect("tempdir");
    let args = [
        "frf",
        "--out",
        "r.csv",
        "--points",
        "141",
        "--f-min-hz",
        "2",
        "--f-max-hz",
        "65",
    ];
    ok(dir.path(), &args);
    let csv = read_csv(&dir.path().join("r.csv"));
    assert_eq!(csv.rows.len(), 141);
    assert!(csv.rows.iter().all(|r| r.len() == csv.header.len()));
    assert!(csv.rows.iter().flatten().all(|x| x.is_finite()));

    let f = column(&csv, "frequency_hz");
    assert_eq!(csv.rows[0][f], 2.0);
    assert!((csv.rows[140][f] - 65.0).abs() < 1e-9);
    let step = 63.0 / 140.0;
    assert!(
        csv.rows
            .windows(2)
            .all(|w| (w[1][f] - w[0][f] - step).abs() < 1e-9)
    );

    // dB re 1 mm / 1 deg from the complex SI columns, recomputed here.
    let dofs = [
        ("eps_x", "1mm", "m", 1e3),
        ("eps_y", "1mm", "m", 1e3),
        ("eps_z", "1mm", "m", 1e3),
        ("theta_x", "1deg", "rad", 180.0 / std::f64::consts::PI),
        ("theta_y", "1deg", "rad", 180.0 / std::f64::consts::PI),
        ("theta_z", "1deg", "rad", 180.0 / std::f64::consts::PI),
    ];
    for (dof, reference, unit, scale) in dofs {
        let db = column(&csv, &format!("{dof}_db_re_{reference}"));
        let re = column(&csv, &format!("{dof}_re_{unit}"));
        let im = column(&csv, &format!("{dof}_im_{unit}"));
        for row in &csv.rows {
            let magnitude = row[re].hypot(row[im]) * scale;
            assert!((20.0 * magnitude.log10() - row[db]).abs() < 1e-9, "{dof}");
        }
    }
}

#[test]
fn json_peaks_are_the_maxima_of_the_written_table_and_the_plot_is_a_png() {
    let dir = tempfile::tempdir().expect("tempdir");
    // A missing output directory is refused, not created (README): the plot goes into an
    // existing one.
    std::fs::create_dir(dir.path().join("sub")).expect("sub dir");
    let v = json(
        dir.path(),
        &["frf", "--json", "--out", "a.csv", "--plot", "sub/a.png"],
    );
    assert_eq!(v["settings"]["points"], 701);
    assert_eq!(v["settings"]["f_end_hz"], 70.0);
    let written: Vec<&str> = v["written"]
        .as_array()
        .expect("written")
        .iter()
        .map(|p| p.as_str().expect("path"))
        .collect();
    assert_eq!(written, ["a.csv", "sub/a.png"]);

    let png = std::fs::read(dir.path().join("sub/a.png")).expect("plot written");
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    // IHDR: width and height, big-endian, right after the signature and chunk header.
    let width = u32::from_be_bytes([png[16], png[17], png[18], png[19]]);
    let height = u32::from_be_bytes([png[20], png[21], png[22], png[23]]);
    assert!(width > height && height >= 600, "{width}×{height}");

    let csv = read_csv(&dir.path().join("a.csv"));
    let f = column(&csv, "frequency_hz");
    let peaks = &v["designs"][0]["peaks"];
    for (dof, reference) in [("eps_y", "1mm"), ("theta_x", "1deg"), ("theta_z", "1deg")] {
        let c = column(&csv, &format!("{dof}_db_re_{reference}"));
        let best = csv
            .rows
            .iter()
            .max_by(|a, b| a[c].total_cmp(&b[c]))
            .expect("rows");
        // serde_json's default parser may differ from Rust's in the last ulp.
        let close = |json: &serde_json::Value, x: f64| {
            (json.as_f64().expect("number") - x).abs() <= 1e-12 * x.abs().max(1.0)
        };
        assert!(close(&peaks[dof]["magnitude_db"], best[c]), "{dof}");
        assert!(close(&peaks[dof]["frequency_hz"], best[f]), "{dof}");
    }
    assert_eq!(
        entries(dir.path()),
        ["a.csv", "sub"],
        "no temporary files remain"
    );
    assert_eq!(entries(&dir.path().join("sub")), ["a.png"]);
}

#[test]
fn response_scales_linearly_with_the_torque() {
    // The model is linear: doubling the torque adds 20 log10 2 dB to every component.
    let dir = tempfile::tempdir().expect("tempdir");
    let one = json(dir.path(), &["frf", "--json", "--points", "71"]);
    let two = json(
        dir.path(),
        &["frf", "--json", "--points", "71", "--torque-n-m", "2"],
    );
    let gain = 20.0 * 2.0_f64.log10();
    for dof in ["eps_x", "eps_y", "eps_z", "theta_x", "theta_y", "theta_z"] {
        let a = &one["designs"][0]["peaks"][dof];
        let b = &two["designs"][0]["peaks"][dof];
        assert_eq!(a["frequency_hz"], b["frequency_hz"]);
        let d = b["magnitude_db"].as_f64().expect("dB") - a["magnitude_db"].as_f64().expect("dB");
        assert!((d - gain).abs() < 1e-9, "{dof}: {d}");
    }
}

#[test]
fn compare_overlays_further_designs() {
    let dir = tempfile::tempdir().expect("tempdir");
    let stiff = rollaxis::design_file::DEFAULT_DESIGN_TOML
        .replace(
            "name = \"Example I (baseline, Table 1)\"",
            "name = \"stiffer frame mounts\"",
        )
        .replace("[672e3, 672e3, 1680e3]", "[1344e3, 1344e3, 3360e3]");
    std::fs::write(dir.path().join("stiff.toml"), stiff).expect("write");
    std::fs::write(
        dir.path().join("same.toml"),
        rollaxis::design_file::DEFAULT_DESIGN_TOML,
    )
    .expect("write");
    let v = json(
        dir.path(),
        &[
            "frf",
            "--json",
            "--plot",
            "cmp.png",
            "--compare",
            "stiff.toml",
            "--compare",
            "same.toml",
        ],
    );
    let designs = v["designs"].as_array().expect("designs");
    assert_eq!(designs.len(), 3);
    assert_eq!(designs[1]["name"], "stiffer frame mounts");
    assert_eq!(designs[1]["origin"], "stiff.toml");
    // The same design read from a file responds exactly as the embedded one.
    assert_eq!(designs[0]["peaks"], designs[2]["peaks"]);
    assert_ne!(designs[0]["peaks"], designs[1]["peaks"]);
    assert!(dir.path().join("cmp.png").exists());
}
