//! `rollaxis modes` and `rollaxis check` through the binary: the JSON contract and the physics
//! it must satisfy (ascending spectra, energy bookkeeping, Rayleigh bounds, compatibility).

use crate::common::cli::{f64s, json, ok};
use rollaxis::design_file::DEFAULT_DESIGN_TOML;
use serde_json::Value;

/// Every mode's energy shares add up to the whole, and the listed frequencies are the modes'.
fn assert_modal_block(block: &Value, dof: usize, label_prefix: &str) {
    let frequencies = f64s(&block["frequencies_hz"]);
    assert_eq!(frequencies.len(), dof);
    assert!(frequencies.iter().all(|f| f.is_finite() && *f > 0.0));
    assert!(
        frequencies.windows(2).all(|w| w[0] <= w[1]),
        "ascending: {frequencies:?}"
    );
    let modes = block["modes"].as_array().expect("modes");
    assert_eq!(modes.len(), dof);
    for (i, m) in modes.iter().enumerate() {
        let f = m["frequency_hz"].as_f64().expect("frequency");
        assert_eq!(f, frequencies[i]);
        let lambda = m["eigenvalue_rad2_per_s2"].as_f64().expect("eigenvalue");
        let omega = std::f64::consts::TAU * f;
        assert!((omega * omega - lambda).abs() <= 1e-9 * lambda, "ω² = λ");
        let energy = m["energy_distribution_percent"]
            .as_object()
            .expect("energy map");
        assert_eq!(energy.len(), dof);
        assert!(energy.keys().all(|k| k.starts_with(label_prefix)));
        let total: f64 = energy.values().map(|v| v.as_f64().expect("share")).sum();
        assert!(
            (total - 100.0).abs() < 1e-6,
            "mode {i}: energy sums to {total}"
        );
        assert_eq!(m["shape"].as_array().expect("shape").len(), dof);
    }
}

#[test]
fn modes_json_has_the_contract_fields_and_consistent_physics() {
    let dir = tempfile::tempdir().expect("tempdir");
    let v = json(dir.path(), &["modes", "--json"]);
    assert_modal_block(&v, 12, "g");
    let coupled_keys: Vec<&String> = v["modes"][0]["energy_distribution_percent"]
        .as_object()
        .expect("map")
        .keys()
        .collect();
    assert!(coupled_keys.iter().any(|k| *k == "g1.eps_x"));
    assert!(coupled_keys.iter().any(|k| *k == "g2.theta_z"));
    assert_modal_block(&v["subsystems"]["powertrain_on_rigid_frame"], 6, "g1.");
    assert_modal_block(&v["subsystems"]["frame_with_powertrain_blocked"], 6, "g2.");

    // The TRA roll mode is the one that rolls the powertrain about the TRA the most.
    let roll = v["tra_roll_mode"].as_u64().expect("a roll mode") as usize;
    let roll_share = |m: &Value| {
        m["energy_distribution_percent"]["g1.theta_x"]
            .as_f64()
            .expect("share")
    };
    let modes = v["modes"].as_array().expect("modes");
    assert!(
        modes
            .iter()
            .all(|m| roll_share(m) <= roll_share(&modes[roll]))
    );
}

#[test]
fn rayleigh_estimate_lies_within_the_powertrain_spectrum() {
    // λ_TRA is the Rayleigh quotient of the pure roll on (K_g1, M_g1): it must fall between the
    // extreme eigenvalues of the powertrain-on-rigid-frame sub-system that `modes` computes.
    let dir = tempfile::tempdir().expect("tempdir");
    let check = json(dir.path(), &["check", "--json"]);
    let modes = json(dir.path(), &["modes", "--json"]);
    let lambda = check["lambda_rayleigh_rad2_per_s2"].as_f64().expect("λ");
    let f = f64s(&modes["subsystems"]["powertrain_on_rigid_frame"]["frequencies_hz"]);
    let omega2 = |f: f64| (std::f64::consts::TAU * f).powi(2);
    assert!(omega2(f[0]) <= lambda && lambda <= omega2(f[5]));
    let f_tra = check["tra_frequency_hz"].as_f64().expect("Ω_TRA");
    assert!((omega2(f_tra) - lambda).abs() <= 1e-9 * lambda);
}

#[test]
fn check_json_reports_residuals_consistent_with_their_definition() {
    let dir = tempfile::tempdir().expect("tempdir");
    let v = json(dir.path(), &["check", "--json"]);
    let r16a = f64s(&v["residual_16a"]);
    let r16b = f64s(&v["residual_16b"]);
    let p = f64s(&v["p"]);
    assert_eq!((r16a.len(), r16b.len(), p.len()), (6, 6, 3));
    let scale = r16a
        .iter()
        .chain(&r16b)
        .fold(0.0_f64, |s, x| s.max(x.abs()));
    assert!(scale > 0.0, "the baseline is not decoupled");
    // The Rayleigh λ makes the residual orthogonal to the roll q = e_θx.
    assert!(r16a[3].abs() <= 1e-9 * scale);
    // M_g1 q has no translational part, so rows 1–3 of (16a), (16b) and P coincide.
    for i in 0..3 {
        assert!((r16a[i] - p[i]).abs() <= 1e-9 * scale);
        assert!((r16b[i] - p[i]).abs() <= 1e-9 * scale);
    }
    let norm = r16a.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!((v["residual_16a_norm"].as_f64().expect("norm") - norm).abs() <= 1e-9 * norm);
    // P is skew-symmetric of odd order: det P vanishes up to round-off.
    let p_scale = p.iter().fold(0.0_f64, |s, x| s.max(x.abs()));
    assert!(v["det_p"].as_f64().expect("det P").abs() <= 1e-9 * p_scale.powi(3));
    assert!(
        v["compatibility"].is_null(),
        "no mount is located from both bodies"
    );
}

/// The default design with every powertrain mount also located from the frame, through
/// r'_g2,mi = r'_g1,mi − r'_g1,g2 (Eq. 20), and `shift_m` added to the first mount's x'.
fn located_from_both_bodies(shift_m: f64) -> String {
    let r_g1_g2 = [-0.166, 0.054, -0.548];
    assert!(DEFAULT_DESIGN_TOML.contains("r_g1_g2_inertial_m = [-0.166, 0.054, -0.548]"));
    let mut out = String::new();
    let mut first = true;
    for line in DEFAULT_DESIGN_TOML.lines() {
        out.push_str(line);
        out.push('\n');
        if let Some(rest) = line.strip_prefix("r_g1_inertial_m = [") {
            let r: Vec<f64> = rest
                .trim_end_matches(']')
                .split(',')
                .map(|s| s.trim().parse().expect("number"))
                .collect();
            let shift = if first { shift_m } else { 0.0 };
            first = false;
            out.push_str(&format!(
                "r_g2_inertial_m = [{}, {}, {}]\n",
                r[0] - r_g1_g2[0] + shift,
                r[1] - r_g1_g2[1],
                r[2] - r_g1_g2[2]
            ));
        }
    }
    assert!(
        !first,
        "the default design locates its mounts from the powertrain"
    );
    out
}

#[test]
fn compatibility_spread_measures_how_far_mounts_disagree() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("both.toml");
    let path_str = path.to_str().expect("utf8 path");

    std::fs::write(&path, located_from_both_bodies(0.0)).expect("write");
    let v = json(dir.path(), &["check", "--json", "--design", path_str]);
    let c = &v["compatibility"];
    assert_eq!(c["mount_index"], serde_json::json!([0, 1, 2, 3]));
    assert!(c["spread_m"].as_f64().expect("spread") < 1e-12);
    assert!(c["max_deviation_from_declared_m"].as_f64().expect("dev") < 1e-12);

    // Moving one mount's frame-side location by δ moves its implied r_g1,g2 by δ: Γ_TRA is a
    // rotation of Γ', so the distance is the same in either.
    let delta_m = 0.012;
    std::fs::write(&path, located_from_both_bodies(delta_m)).expect("write");
    let v = json(dir.path(), &["check", "--json", "--design", path_str]);
    let spread = v["compatibility"]["spread_m"].as_f64().expect("spread");
    assert!((spread - delta_m).abs() < 1e-12, "spread {spread}");
    let text = ok(dir.path(), &["check", "--design", path_str]);
    assert!(text.contains("Compatibility (Eq. 20)"));
}

/// The tables print what the JSON reports: the coupled system's rows (mode, frequency, energy
/// shares that add up to the whole within rounding) with the roll mode marked, and the Rayleigh
/// λ_TRA with Ω_TRA = √λ / 2π.
#[test]
fn human_tables_print_the_json_values_and_mark_the_roll_mode() {
    let dir = tempfile::tempdir().expect("tempdir");
    let modes = ok(dir.path(), &["modes"]);
    let v = json(dir.path(), &["modes", "--json"]);
    let roll = v["tra_roll_mode"].as_u64().expect("roll mode") as usize;
    let coupled: Vec<&str> = modes
        .lines()
        .skip_while(|l| !l.starts_with("mode   f [Hz]"))
        .skip(2)
        .take_while(|l| !l.starts_with('*'))
        .collect();
    assert_eq!(coupled.len(), 12, "{modes}");
    for (i, (row, f)) in coupled.iter().zip(f64s(&v["frequencies_hz"])).enumerate() {
        let fields: Vec<&str> = row.split_whitespace().collect();
        let mark = if i == roll { "*" } else { "" };
        assert_eq!(fields[0], format!("{}{mark}", i + 1), "{row}");
        assert_eq!(fields[1], format!("{f:.3}"), "{row}");
        let shares: Vec<f64> = fields[2..].iter().map(|x| x.parse().expect("%")).collect();
        assert_eq!(shares.len(), 12, "{row}");
        // Twelve shares each rounded to 0.1 %.
        assert!(
            (shares.iter().sum::<f64>() - 100.0).abs() <= 12.0 * 0.05 + 1e-9,
            "{row}"
        );
    }
    assert!(modes.contains(&format!(
        "* mode {}: the roll mode about the TRA (x of Γ_TRA)",
        roll + 1
    )));

    let check = ok(dir.path(), &["check"]);
    let c = json(dir.path(), &["check", "--json"]);
    let lambda = c["lambda_rayleigh_rad2_per_s2"].as_f64().expect("λ");
    let omega_hz = c["tra_frequency_hz"].as_f64().expect("Ω");
    assert!((omega_hz - lambda.sqrt() / std::f64::consts::TAU).abs() <= 1e-12 * omega_hz);
    let value = |label: &str| {
        check
            .lines()
            .find(|l| l.starts_with(label))
            .and_then(|l| l.split_whitespace().last())
            .unwrap_or_else(|| panic!("no `{label}` in:\n{check}"))
            .to_string()
    };
    assert_eq!(value("λ_TRA (Rayleigh) [rad²/s²]"), format!("{lambda:.6e}"));
    assert_eq!(value("Ω_TRA [Hz]"), format!("{omega_hz:.4}"));
    for text in [&modes, &check] {
        assert!(!text.to_lowercase().contains("nan"));
    }
}
