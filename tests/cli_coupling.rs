//! `rollaxis coupling` through the binary: the JSON contract, the domain of validity against the
//! per-frequency error, D q0 against the direct solve, engine orders against the spectrum, the
//! suspension design, atomic CSV/PNG output and bad input.

use std::path::Path;

use crate::common::cli::{entries, f64s, json, ok, refused};
use rollaxis::design_file::DEFAULT_DESIGN_TOML;
use serde_json::Value;

/// The JSON keys of a powertrain response, per DOF with its SI unit (README, `coupling`).
const DOF_KEYS: [&str; 6] = [
    "eps_x_m",
    "eps_y_m",
    "eps_z_m",
    "theta_x_rad",
    "theta_y_rad",
    "theta_z_rad",
];

const FRAME_MOUNT_POINTS: [[f64; 3]; 4] = [
    [-0.283, -0.673, -0.100],
    [-0.283, 0.673, -0.100],
    [0.283, -0.673, -0.100],
    [0.283, 0.673, -0.100],
];

/// The default design with its frame mounts replaced by wheel suspensions at the same points.
fn on_wheels(stiffness: &str, damping: &str) -> String {
    let cut = DEFAULT_DESIGN_TOML
        .find("# Frame mounts")
        .expect("frame mounts section");
    let mut text = DEFAULT_DESIGN_TOML[..cut].to_string();
    for [x, y, z] in FRAME_MOUNT_POINTS {
        text.push_str(&format!(
            "[[suspension]]\nstiffness_n_per_m = {stiffness}\ndamping_n_s_per_m = {damping}\n\
             r_g2_inertial_m = [{x}, {y}, {z}]\n\n"
        ));
    }
    text
}

fn write_design(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).expect("write design");
}

/// Numbers of a per-frequency array, `None` for JSON null.
fn optional(v: &Value) -> Vec<Option<f64>> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| {
            if x.is_null() {
                None
            } else {
                Some(x.as_f64().expect("a number or null"))
            }
        })
        .collect()
}

fn bands(v: &Value) -> Vec<(f64, f64)> {
    v["valid_bands_hz"]
        .as_array()
        .expect("valid_bands_hz")
        .iter()
        .map(|b| {
            let b = f64s(b);
            assert_eq!(b.len(), 2, "[lo, hi]");
            (b[0], b[1])
        })
        .collect()
}

fn inside(bands: &[(f64, f64)], f: f64) -> bool {
    bands.iter().any(|(lo, hi)| *lo <= f && f <= *hi)
}

/// The contract every `coupling --json` must meet, whatever the design.
fn assert_contract(v: &Value, points: usize) {
    let tolerance = v["tolerance"].as_f64().expect("tolerance");
    let f = f64s(&v["frequency_hz"]);
    assert_eq!(f.len(), points);
    let error = optional(&v["grounded_model_error"]);
    for key in [
        "grounded_model_error",
        "d_ee_deviation",
        "d_ec_norm",
        "d_ce_norm",
        "relative_error_vs_direct",
    ] {
        let column = optional(&v[key]);
        assert_eq!(column.len(), points, "{key}");
        assert!(column.iter().flatten().all(|x| x.is_finite() && *x >= 0.0));
    }

    // D q0 = direct, and the reported maximum is the maximum of the column.
    let max = v["max_relative_error_vs_direct"]
        .as_f64()
        .expect("max_relative_error_vs_direct");
    assert!(max <= 1e-10, "max_relative_error_vs_direct = {max:e}");
    let column_max = optional(&v["relative_error_vs_direct"])
        .into_iter()
        .flatten()
        .fold(0.0, f64::max);
    assert_eq!(max, column_max);

    // The domain of validity is exactly the set of grid points within tolerance, in maximal,
    // ordered, disjoint runs whose ends are grid points.
    let b = bands(v);
    for (fi, e) in f.iter().zip(&error) {
        let valid = e.is_some_and(|e| e <= tolerance);
        assert_eq!(
            inside(&b, *fi),
            valid,
            "{fi} Hz: error {e:?}, tolerance {tolerance}"
        );
    }
    for (lo, hi) in &b {
        assert!(lo <= hi);
        assert!(f.contains(lo) && f.contains(hi));
    }
    for w in b.windows(2) {
        let gap = f.iter().filter(|x| w[0].1 < **x && **x < w[1].0).count();
        assert!(gap >= 1, "bands {w:?} touch: they should be one band");
    }

    // Triangle inequality: |‖q_e‖ − ‖q0_e‖| ≤ ‖q_e − q0_e‖, with the magnitudes per DOF (SI,
    // the unit in each key as in the CSV's columns).
    let norm = |model: &str, i: usize| -> f64 {
        DOF_KEYS
            .iter()
            .map(|dof| {
                let x = optional(&v["powertrain_response"][model][*dof])[i].expect("defined");
                x * x
            })
            .sum::<f64>()
            .sqrt()
    };
    for (i, e) in error.iter().enumerate() {
        let Some(e) = e else { continue };
        let (q, q0) = (norm("coupled", i), norm("grounded", i));
        assert!(
            (q - q0).abs() / q <= e * (1.0 + 1e-12) + 1e-15,
            "{} Hz",
            f[i]
        );
    }

    // The table's bands partition the grid (each [lo, hi), the last one [lo, hi]) and report
    // each band's largest value.
    let rows = v["bands"].as_array().expect("bands");
    let mut counted = 0;
    for (k, row) in rows.iter().enumerate() {
        let lo = row["f_low_hz"].as_f64().expect("lo");
        let hi = row["f_high_hz"].as_f64().expect("hi");
        let last = k + 1 == rows.len();
        let members: Vec<usize> = (0..points)
            .filter(|&i| lo <= f[i] && (f[i] < hi || (last && f[i] <= hi)))
            .collect();
        assert_eq!(
            row["points"].as_u64(),
            Some(members.len() as u64),
            "{lo}–{hi}"
        );
        counted += members.len();
        let valid = members.iter().filter(|&&i| inside(&b, f[i])).count();
        assert_eq!(row["valid_points"].as_u64(), Some(valid as u64));
        let largest = row["max_grounded_model_error"].as_f64().expect("max");
        assert!(
            members
                .iter()
                .all(|&i| error[i].is_none_or(|e| e <= largest))
        );
        assert!(members.iter().any(|&i| error[i] == Some(largest)));
    }
    assert_eq!(counted, points);
}

#[test]
fn json_contract_on_the_default_design() {
    let dir = tempfile::tempdir().expect("tempdir");
    let v = json(
        dir.path(),
        &["coupling", "--json", "--points", "281", "--f-max-hz", "56"],
    );
    assert_contract(&v, 281);
    assert_eq!(v["tolerance"], 0.1);
    assert_eq!(v["settings"]["f_end_hz"], 56.0);
    assert!(v["engine"].is_null());
    assert_eq!(v["written"].as_array().map(Vec::len), Some(0));
    // The compliant Table 1 frame matters: the grounded model fails somewhere on the grid.
    assert!(
        optional(&v["grounded_model_error"])
            .iter()
            .flatten()
            .any(|e| *e > 0.1)
    );
}

#[test]
fn a_larger_tolerance_only_widens_the_domain() {
    let dir = tempfile::tempdir().expect("tempdir");
    let run = |tol: &str| {
        json(
            dir.path(),
            &["coupling", "--json", "--points", "141", "--tolerance", tol],
        )
    };
    let (narrow, wide) = (run("0.05"), run("0.5"));
    assert_contract(&narrow, 141);
    assert_contract(&wide, 141);
    let f = f64s(&narrow["frequency_hz"]);
    let (bn, bw) = (bands(&narrow), bands(&wide));
    assert!(f.iter().all(|x| !inside(&bn, *x) || inside(&bw, *x)));
    assert_eq!(narrow["grounded_model_error"], wide["grounded_model_error"]);
    // Strictly wider: the points whose error lies between the two tolerances (there are some on
    // this grid, so the comparison above is not vacuous) are in the wide domain only.
    let between: Vec<f64> = optional(&narrow["grounded_model_error"])
        .iter()
        .zip(&f)
        .filter(|(e, _)| e.is_some_and(|e| 0.05 < e && e <= 0.5))
        .map(|(_, x)| *x)
        .collect();
    assert!(!between.is_empty(), "{narrow}");
    assert!(between.iter().all(|x| inside(&bw, *x) && !inside(&bn, *x)));
}

#[test]
fn engine_orders_agree_with_the_spectrum_at_the_firing_frequency() {
    let dir = tempfile::tempdir().expect("tempdir");
    // 4 cylinders, 4 strokes: 2 firings per revolution, so 900 rpm fires at 30 Hz and its
    // second harmonic is at 60 Hz; both lie on the 0.1 Hz grid.
    let v = json(
        dir.path(),
        &[
            "coupling",
            "--json",
            "--engine-rpm",
            "900",
            "--cylinders",
            "4",
            "--strokes",
            "4",
            "--orders",
            "1,2",
            "--order-torques-n-m",
            "40,10",
            "--run-up-to-rpm",
            "3000",
            "--run-up-points",
            "8",
        ],
    );
    assert_contract(&v, 701);
    let engine = &v["engine"];
    assert_eq!(engine["firing_order"], 2.0);
    let f = f64s(&v["frequency_hz"]);
    let error = optional(&v["grounded_model_error"]);
    let tolerance = v["tolerance"].as_f64().expect("tolerance");
    let idle = engine["idle"]["orders"].as_array().expect("idle orders");
    assert_eq!(idle.len(), 2);
    for (order, (multiple, torque)) in idle.iter().zip([(1.0, 40.0), (2.0, 10.0)]) {
        let hz = order["frequency_hz"].as_f64().expect("frequency");
        assert!((hz - multiple * 900.0 / 60.0 * 2.0).abs() < 1e-9);
        assert_eq!(order["engine_order"], multiple * 2.0);
        assert_eq!(order["torque_n_m"], torque);
        let Some(i) = f.iter().position(|x| (x - hz).abs() < 1e-9) else {
            panic!("{hz} Hz not on the grid")
        };
        // Linear in the torque: the order response is the unit-torque spectrum scaled, by the
        // direct solve (coupled) and Z_ee (grounded) here, by D q0 in the spectrum.
        for model in ["coupled", "grounded"] {
            let per_dof = order[model].as_object().expect("per DOF");
            assert_eq!(per_dof.keys().collect::<Vec<_>>(), DOF_KEYS, "{model}");
            for (dof, magnitude) in per_dof {
                let spectrum = optional(&v["powertrain_response"][model][dof])[i].expect("defined");
                let m = magnitude.as_f64().expect("magnitude");
                assert!(
                    (m - torque * spectrum).abs() <= 1e-9 * m.max(1e-300),
                    "{model} {dof}"
                );
            }
        }
        let e = order["grounded_model_error"].as_f64().expect("error");
        let spectrum_error = error[i].expect("defined");
        assert!((e - spectrum_error).abs() <= 1e-9 * e);
        assert_eq!(order["within_tolerance"], e <= tolerance);
    }
    let run_up = engine["run_up"].as_array().expect("run-up");
    assert_eq!(run_up.len(), 8);
    let rpm: Vec<f64> = run_up
        .iter()
        .map(|s| s["rpm"].as_f64().expect("rpm"))
        .collect();
    assert_eq!((rpm[0], rpm[7]), (900.0, 3000.0));
    assert!(rpm.windows(2).all(|w| (w[1] - w[0] - 300.0).abs() < 1e-9));
    for speed in run_up {
        let fire = speed["firing_frequency_hz"]
            .as_f64()
            .expect("firing frequency");
        assert!((fire - speed["rpm"].as_f64().expect("rpm") / 30.0).abs() < 1e-9);
        for order in speed["orders"].as_array().expect("orders") {
            let multiple = order["multiple"].as_f64().expect("multiple");
            assert!((order["frequency_hz"].as_f64().expect("f") - multiple * fire).abs() < 1e-9);
        }
    }
    let text = ok(dir.path(), &["coupling", "--engine-rpm", "900"]);
    assert!(
        text.contains("Idle 900 rpm (firing frequency 30.00 Hz)"),
        "{text}"
    );
}

#[test]
fn suspension_designs_through_the_binary() {
    let dir = tempfile::tempdir().expect("tempdir");
    write_design(
        dir.path(),
        "wheels.toml",
        &on_wheels("[672e3, 672e3, 1680e3]", "0.0"),
    );
    write_design(
        dir.path(),
        "damped.toml",
        &on_wheels("[672e3, 672e3, 1680e3]", "[150, 150, 800]"),
    );
    write_design(dir.path(), "vertical.toml", &on_wheels("1680e3", "800"));
    let summary = json(dir.path(), &["design", "--design", "wheels.toml", "--json"]);
    assert_eq!(
        (
            summary["frame_mounts"].as_u64(),
            summary["suspension"].as_u64()
        ),
        (Some(0), Some(4))
    );

    // Undamped wheel springs with the frame mounts' stiffness are the frame mounts (they are
    // aligned with the inertial axes): the same coupling, point by point.
    let args = |design: &'static str| ["coupling", "--json", "--points", "141", "--design", design];
    let mounts = json(dir.path(), &["coupling", "--json", "--points", "141"]);
    let wheels = json(dir.path(), &args("wheels.toml"));
    for key in [
        "grounded_model_error",
        "d_ee_deviation",
        "d_ec_norm",
        "d_ce_norm",
    ] {
        for (a, b) in optional(&mounts[key]).iter().zip(optional(&wheels[key])) {
            let (a, b) = (a.expect("defined"), b.expect("defined"));
            assert!(
                (a - b).abs() <= 1e-9 * a.abs().max(1e-12),
                "{key}: {a} vs {b}"
            );
        }
    }
    assert_eq!(bands(&mounts), bands(&wheels));

    // Discrete dampers make the damping non-proportional; D q0 still equals the direct solve.
    let damped = json(dir.path(), &args("damped.toml"));
    assert_contract(&damped, 141);
    assert_ne!(
        damped["grounded_model_error"],
        wheels["grounded_model_error"]
    );

    // Vertical-only wheel springs leave the frame free to slide and yaw: 0 Hz is refused by
    // flag, and the spectrum above it is fine.
    refused(
        dir.path(),
        &args("vertical.toml"),
        &["--f-min-hz", "vertical.toml", "rigid-body"],
    );
    refused(
        dir.path(),
        &["frf", "--design", "vertical.toml", "--out", "v.csv"],
        &["--f-min-hz"],
    );
    let vertical = json(
        dir.path(),
        &[
            "coupling",
            "--json",
            "--design",
            "vertical.toml",
            "--f-min-hz",
            "1",
            "--points",
            "70",
        ],
    );
    assert_eq!(vertical["frequency_hz"][0], 1.0);
    assert!(
        optional(&vertical["grounded_model_error"])
            .iter()
            .all(Option::is_some)
    );
}

#[test]
fn csv_and_plot_are_written_together_and_match_the_json() {
    let dir = tempfile::tempdir().expect("tempdir");
    // A missing output directory is refused, not created (README): the files go into an
    // existing one.
    std::fs::create_dir(dir.path().join("out")).expect("out dir");
    let v = json(
        dir.path(),
        &[
            "coupling",
            "--json",
            "--points",
            "201",
            "--out",
            "out/c.csv",
            "--plot",
            "out/c.png",
        ],
    );
    assert_eq!(entries(&dir.path().join("out")), ["c.csv", "c.png"]);
    assert_eq!(v["written"], serde_json::json!(["out/c.csv", "out/c.png"]));
    let png = std::fs::read(dir.path().join("out/c.png")).expect("png");
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");

    let text = std::fs::read_to_string(dir.path().join("out/c.csv")).expect("csv");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let column = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("column {name}"))
    };
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 201);
    assert!(rows.iter().all(|r| r.len() == header.len()));
    let error = optional(&v["grounded_model_error"]);
    let theta = optional(&v["powertrain_response"]["grounded"]["theta_x_rad"]);
    let b = bands(&v);
    let f = f64s(&v["frequency_hz"]);
    for (i, row) in rows.iter().enumerate() {
        let read = |name: &str| row[column(name)].parse::<f64>().expect("number");
        // serde_json parses floats to within an ulp, Rust's parser exactly.
        let close = |a: f64, b: Option<f64>| b.is_some_and(|b| (a - b).abs() <= 1e-15 * b.abs());
        assert!(close(read("frequency_hz"), Some(f[i])));
        assert!(close(read("grounded_model_error"), error[i]));
        assert!(close(read("theta_x_grounded_rad"), theta[i]));
        assert_eq!(read("valid") == 1.0, inside(&b, f[i]));
    }
}

#[test]
fn a_failed_plot_leaves_no_csv_either() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("blocker"), "a file, not a directory").expect("write");
    refused(
        dir.path(),
        &["coupling", "--out", "c.csv", "--plot", "blocker/c.png"],
        &["blocker"],
    );
}

#[test]
fn bad_input_names_the_flag_or_the_field() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let with_outputs = |extra: &[&'static str]| {
        let mut args = vec!["coupling", "--out", "c.csv", "--plot", "c.png"];
        args.extend_from_slice(extra);
        args
    };
    let cases: [(&[&str], &[&str]); 11] = [
        (&["--tolerance", "0"], &["--tolerance", "positive"]),
        (&["--tolerance", "nan"], &["--tolerance", "finite"]),
        (&["--f-min-hz", "30", "--f-max-hz", "20"], &["--f-max-hz"]),
        (&["--points", "1"], &["--points"]),
        (&["--cylinders", "6"], &["--engine-rpm"]),
        (&["--engine-rpm", "0"], &["--engine-rpm", "positive"]),
        (&["--engine-rpm", "800", "--strokes", "3"], &["--strokes"]),
        (
            &["--engine-rpm", "800", "--cylinders", "0"],
            &["--cylinders"],
        ),
        (
            &["--engine-rpm", "800", "--orders", "1,-2"],
            &["--orders", "positive"],
        ),
        (
            &[
                "--engine-rpm",
                "800",
                "--orders",
                "1,2",
                "--order-torques-n-m",
                "5",
            ],
            &["--order-torques-n-m"],
        ),
        (
            &["--engine-rpm", "800", "--run-up-to-rpm", "800"],
            &["--run-up-to-rpm"],
        ),
    ];
    for (extra, names) in cases {
        refused(d, &with_outputs(extra), names);
    }
    refused(d, &["coupling", "--plot", "c.svg"], &["--plot", "PNG"]);

    let bad_designs = [
        (
            on_wheels("[672e3, -1, 1680e3]", "0.0"),
            "suspension[0].stiffness_n_per_m.y",
        ),
        (on_wheels("0.0", "0.0"), "suspension[0].stiffness_n_per_m"),
        (on_wheels("1680e3", "-5"), "suspension[0].damping_n_s_per_m"),
        (
            on_wheels("1680e3", "[0, 0, inf]"),
            "suspension[0].damping_n_s_per_m.z",
        ),
        (
            on_wheels("1680e3", "0").replace("r_g2_inertial_m", "r_g2_m"),
            "r_g2_m",
        ),
        (on_wheels("\"soft\"", "0"), "stiffness_n_per_m"),
    ];
    let floating = on_wheels("1", "0");
    let floating = floating.split("[[suspension]]").next().expect("head");
    write_design(d, "free.toml", floating);
    refused(
        d,
        &with_outputs(&["--design", "free.toml"]),
        &["frame_mounts", "suspension"],
    );
    for (text, field) in bad_designs {
        write_design(d, "bad.toml", &text);
        refused(
            d,
            &with_outputs(&["--design", "bad.toml"]),
            &["bad.toml", field],
        );
    }
}
