//! Solved layouts as design files (`solve --save-design`, `example N --save-designs`): a saved
//! root, loaded by the other commands, is the design that was solved — its λ_TRA is the Rayleigh
//! quotient of `check`, its (16a) residual vanishes, and its γ are the solved γ.

use crate::common::cli::{entries, f64s, json, refused};
use serde_json::Value;

/// The γ of every mount, Γ_TRA, axis-major as in the JSON.
fn gammas(solution: &Value) -> Vec<f64> {
    ["x", "y", "z"]
        .iter()
        .flat_map(|a| f64s(&solution["gamma_tra"][a]))
        .collect()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(1.0)
}

/// `check` and an unsolved `solve` on the saved file reproduce the root that was saved.
fn reproduces(dir: &std::path::Path, file: &str, root: &Value) {
    let check = json(dir, &["check", "--design", file, "--json"]);
    let lambda = root["lambda_rad2_per_s2"].as_f64().expect("λ");
    let rayleigh = check["lambda_rayleigh_rad2_per_s2"]
        .as_f64()
        .expect("Rayleigh λ");
    assert!(close(rayleigh, lambda, 1e-9), "{rayleigh} vs {lambda}");
    // (16a) in N/rad and N·m/rad: round-off against the terms k·r ~ 1e6 N/m × 0.3 m of Table 1.
    let r16a = check["residual_16a_norm"].as_f64().expect("residual");
    assert!(r16a <= 1e-6, "(16a) residual {r16a}");
}

#[test]
fn solve_saves_the_root_it_is_asked_for() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let all = json(d, &["solve", "--preset", "2", "--json"]);
    let roots = all["solutions"].as_array().expect("roots").clone();
    assert!(roots.len() >= 2, "Example II has several roots");
    for k in [0, roots.len() - 1] {
        let file = format!("root{k}.toml");
        let k_text = k.to_string();
        let mut args = vec!["solve", "--preset", "2", "--save-design", &file, "--json"];
        if k > 0 {
            args.extend(["--root", &k_text]);
        }
        let r = json(d, &args);
        assert_eq!(r["saved_design"].as_str(), Some(file.as_str()));
        reproduces(d, &file, &roots[k]);
        // Solving Example II again on the saved design: its mounts 2 and 4 are already where
        // the root put them, so the root is among the solutions (γ and λ).
        let again = json(d, &["solve", "--preset", "2", "--design", &file, "--json"]);
        let found = again["solutions"]
            .as_array()
            .expect("roots")
            .iter()
            .any(|s| {
                close(
                    s["lambda_rad2_per_s2"].as_f64().expect("λ"),
                    roots[k]["lambda_rad2_per_s2"].as_f64().expect("λ"),
                    1e-9,
                ) && gammas(s)
                    .iter()
                    .zip(gammas(&roots[k]))
                    .all(|(a, b)| close(*a, b, 1e-8))
            });
        assert!(found, "root {k} not reproduced from {file}");
    }
}

#[test]
fn positions_in_metres_agree_with_gamma_and_the_inertial_axes() {
    let dir = tempfile::tempdir().expect("tempdir");
    let r = json(dir.path(), &["solve", "--preset", "2", "--json"]);
    for s in r["solutions"].as_array().expect("roots") {
        let tra: Vec<Vec<f64>> = ["x", "y", "z"]
            .iter()
            .map(|a| f64s(&s["positions_tra_m"][a]))
            .collect();
        let inertial: Vec<Vec<f64>> = ["x", "y", "z"]
            .iter()
            .map(|a| f64s(&s["positions_inertial_m"][a]))
            .collect();
        let mounts = tra[0].len();
        for i in 0..mounts {
            // A rotation keeps lengths (Γ_TRA and Γ' differ by ℜ').
            let norm = |v: &[Vec<f64>]| (0..3).map(|a| v[a][i] * v[a][i]).sum::<f64>().sqrt();
            assert!(close(norm(&tra), norm(&inertial), 1e-12));
            // Eq. (25): r = s_i γ r_0 component-wise, with mount 1 the reference (γ = 1 there).
            for a in 0..3 {
                let axis = ["x", "y", "z"][a];
                let g = f64s(&s["gamma_tra"][axis]);
                let r0 = tra[a][0] / g[0];
                assert!(
                    close(tra[a][i].abs(), (g[i] * r0).abs(), 1e-12),
                    "mount {i} axis {axis}"
                );
            }
        }
    }
}

#[test]
fn example_saves_every_root() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let r = json(
        d,
        &[
            "example",
            "2",
            "--out-dir",
            "out",
            "--save-designs",
            "designs",
            "--json",
        ],
    );
    let saved: Vec<&str> = r["saved_designs"]
        .as_array()
        .expect("list")
        .iter()
        .map(|p| p.as_str().expect("path"))
        .collect();
    let roots = r["solutions"].as_array().expect("roots");
    assert_eq!(saved.len(), roots.len());
    for (k, (file, root)) in saved.iter().zip(roots).enumerate() {
        assert!(file.ends_with(&format!("example2_root{k}.toml")), "{file}");
        reproduces(d, file, root);
    }
    // The saved lowest root feeds `frf --compare` like any design file.
    json(d, &["frf", "--compare", saved[0], "--json"]);
}

#[test]
fn bad_save_requests_are_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    refused(
        d,
        &[
            "solve",
            "--preset",
            "2",
            "--save-design",
            "a.toml",
            "--root",
            "99",
        ],
        &["--root"],
    );
    std::fs::write(
        d.join("mine.toml"),
        rollaxis::design_file::DEFAULT_DESIGN_TOML,
    )
    .expect("write");
    refused(
        d,
        &[
            "solve",
            "--preset",
            "2",
            "--design",
            "mine.toml",
            "--save-design",
            "mine.toml",
        ],
        &["--save-design", "--design mine.toml", "input"],
    );
    // A hard link is the same file under another name: refused too, the input intact.
    std::fs::hard_link(d.join("mine.toml"), d.join("alias.toml")).expect("link");
    std::fs::copy(d.join("mine.toml"), d.join("example2_root0.toml")).expect("copy");
    refused(
        d,
        &[
            "example",
            "2",
            "--design",
            "example2_root0.toml",
            "--save-designs",
            ".",
            "--out-dir",
            "out",
        ],
        &["--save-designs", "--design example2_root0.toml"],
    );
    refused(
        d,
        &[
            "solve",
            "--design",
            "mine.toml",
            "--condition",
            "powertrain",
            "--solved",
            "gy_m2,gy_m4,gz_m2,gz_m4",
            "--save-design",
            "alias.toml",
        ],
        &["--save-design", "--design mine.toml"],
    );
    assert_eq!(
        std::fs::read_to_string(d.join("alias.toml")).expect("read"),
        rollaxis::design_file::DEFAULT_DESIGN_TOML
    );
    std::fs::create_dir(d.join("sub")).expect("dir");
    refused(
        d,
        &["solve", "--preset", "2", "--save-design", "sub"],
        &["sub"],
    );
    assert_eq!(entries(&d.join("sub")), Vec::<String>::new());
}
