//! `solve --sensitivity` through the binary: the report's shape and two identities of the model
//! that the implicit derivatives must reproduce. Scaling every fixed stiffness by c scales λ by
//! c and leaves the solved γ (Euler: Σ k ∂λ/∂k = λ, so the stiffness elasticities of Ω sum to
//! ½, and Σ k ∂γ/∂k = 0); scaling the powertrain's whole inertia by c keeps Γ_TRA and scales λ
//! by 1/c (the inertia elasticities sum to −½).

mod cli_support;

use std::path::Path;

use cli_support::{json, refused};

#[test]
fn example_ii_sensitivities_obey_the_scaling_identities_and_are_sorted() {
    let r = json(
        Path::new("."),
        &["solve", "--preset", "2", "--sensitivity", "--json"],
    );
    let s = &r["sensitivity"];
    assert!(
        s["method"]
            .as_str()
            .unwrap()
            .contains("implicit differentiation")
    );
    let roots = s["roots"].as_array().unwrap();
    assert_eq!(roots.len(), r["solutions"].as_array().unwrap().len());
    for (k, root) in roots.iter().enumerate() {
        let omega = r["solutions"][k]["omega_hz"].as_f64().unwrap();
        assert!((root["omega_hz"].as_f64().unwrap() - omega).abs() <= 1e-12 * omega);
        let params = root["parameters"].as_array().unwrap();
        let elasticity = |p: &serde_json::Value| p["elasticity"].as_f64().unwrap();
        for w in params.windows(2) {
            assert!(elasticity(&w[0]).abs() >= elasticity(&w[1]).abs());
        }
        let (mut stiffness_sum, mut inertia_sum) = (0.0, 0.0);
        let mut gamma_drift = [0.0f64; 4];
        for p in params {
            let name = p["name"].as_str().unwrap();
            if name.ends_with("_n_per_m") {
                stiffness_sum += elasticity(p);
                let value = p["value"].as_f64().unwrap();
                for (j, (_, d)) in p["d_solved"].as_object().unwrap().iter().enumerate() {
                    gamma_drift[j] += value * d.as_f64().unwrap();
                }
            }
            if name.ends_with("1_kg_m2") {
                inertia_sum += elasticity(p);
            }
        }
        assert!(
            (stiffness_sum - 0.5).abs() <= 1e-9,
            "root {k}: {stiffness_sum}"
        );
        assert!((inertia_sum + 0.5).abs() <= 1e-7, "root {k}: {inertia_sum}");
        assert!(
            gamma_drift.iter().all(|d| d.abs() <= 1e-9),
            "{gamma_drift:?}"
        );
    }
}

#[test]
fn least_squares_sensitivities_are_refused_naming_the_flag() {
    refused(
        Path::new("."),
        &["solve", "--preset", "3", "--sensitivity"],
        &["--sensitivity", "least-squares"],
    );
}
