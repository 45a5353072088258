//! The design file: the embedded default is valid and every bad field is refused by name.

use nalgebra::Vector3;
use rollaxis::design_file::{self, DEFAULT_DESIGN_TOML, DesignError};
use rollaxis::model::{Coordinates, MountOrientation};

fn refused_field(toml_text: &str) -> String {
    match design_file::parse(toml_text, "test.toml") {
        Err(DesignError::Invalid { field, .. }) => field,
        Err(e) => panic!("expected a field refusal, got: {e}"),
        Ok(_) => panic!("expected a refusal, the design was accepted"),
    }
}

fn syntax_message(toml_text: &str) -> String {
    match design_file::parse(toml_text, "test.toml") {
        Err(DesignError::Syntax { message, .. }) => message,
        Err(e) => panic!("expected a syntax error, got: {e}"),
        Ok(_) => panic!("expected a refusal, the design was accepted"),
    }
}

#[test]
fn default_design_is_the_table_1_example_i_layout() {
    let design = design_file::default_design();
    let s = &design.system;
    assert_eq!(s.powertrain_mounts.len(), 4);
    assert_eq!(s.frame_mounts.len(), 4);
    // Table 1(a): K''_bi = 2 K''_mi.
    for (m, b) in s.powertrain_mounts.iter().zip(&s.frame_mounts) {
        assert_eq!(
            b.element.stiffness_n_per_m,
            2.0 * m.element.stiffness_n_per_m
        );
        assert_eq!(b.element.orientation, MountOrientation::Inertial);
        assert!(m.from_frame.is_none());
        assert_eq!(
            m.from_powertrain.map(|p| p.coordinates),
            Some(Coordinates::Inertial)
        );
    }
    // Conventions: φx alternates +30°, −30°, +30°, −30° for mounts 1–4.
    let phis: Vec<f64> = s
        .powertrain_mounts
        .iter()
        .map(|m| match m.element.orientation {
            MountOrientation::MountingPlane { phi_x_rad } => phi_x_rad.to_degrees(),
            other => panic!("mounting-plane mount expected, got {other:?}"),
        })
        .collect();
    for (phi, expected) in phis.iter().zip([30.0, -30.0, 30.0, -30.0]) {
        assert!((phi - expected).abs() < 1e-12);
    }
    // Eq. (2b): the matrix stores negated products of inertia, so it must be symmetric.
    assert_eq!(
        s.powertrain.inertia_kg_m2,
        s.powertrain.inertia_kg_m2.transpose()
    );
}

#[test]
fn unknown_fields_are_refused_by_name() {
    let text = DEFAULT_DESIGN_TOML.replace("mass_kg = 73.2", "mass_kg = 73.2\nmass_lb = 161.4");
    assert!(syntax_message(&text).contains("mass_lb"));
    let text = DEFAULT_DESIGN_TOML.replacen(
        "orientation = { kind = \"inertial\" }",
        "orientation = { kind = \"inertial\", phi_x_deg = 3.0 }",
        1,
    );
    assert!(syntax_message(&text).contains("phi_x_deg"));
}

#[test]
fn malformed_toml_is_a_syntax_error() {
    let text = DEFAULT_DESIGN_TOML.replace("mass_kg = 73.2", "mass_kg = = 73.2");
    let line = 1 + text
        .lines()
        .position(|l| l.contains("= = 73.2"))
        .expect("the edit is in the text");
    let message = syntax_message(&text);
    assert!(
        message.contains(&format!("line {line}")),
        "line {line}: {message}"
    );
}

#[test]
fn non_positive_mass_and_stiffness_are_refused() {
    let text = DEFAULT_DESIGN_TOML.replace("mass_kg = 23.9", "mass_kg = 0.0");
    assert_eq!(refused_field(&text), "frame.mass_kg");
    let text = DEFAULT_DESIGN_TOML.replacen("[336e3, 336e3, 840e3]", "[336e3, -336e3, 840e3]", 1);
    assert_eq!(
        refused_field(&text),
        "powertrain_mounts[0].stiffness_n_per_m.y"
    );
}

#[test]
fn non_finite_values_are_refused() {
    let text = DEFAULT_DESIGN_TOML.replace("mu2_s = 0.001", "mu2_s = nan");
    assert_eq!(refused_field(&text), "damping.mu2_s");
    let text = DEFAULT_DESIGN_TOML.replace("[-0.166, 0.054, -0.548]", "[-0.166, inf, -0.548]");
    assert_eq!(refused_field(&text), "r_g1_g2_inertial_m.y");
}

#[test]
fn inertia_must_be_symmetric_and_positive_definite() {
    // Iy = 0.678 → 0.0 leaves a matrix with a zero eigenvalue; the moment itself is out of its
    // plausible range, and so named.
    let text = DEFAULT_DESIGN_TOML.replace("[0.0, 0.678, 0.0]", "[0.0, 0.0, 0.0]");
    assert_eq!(refused_field(&text), "frame.inertia_kg_m2[1][1]");
    let text = DEFAULT_DESIGN_TOML.replace("[-0.129, 3.43, 0.073]", "[0.129, 3.43, 0.073]");
    assert_eq!(refused_field(&text), "powertrain.inertia_kg_m2");
}

#[test]
fn a_design_needs_mounts_and_one_position_per_body() {
    let cut = DEFAULT_DESIGN_TOML.find("[[powertrain_mounts]]").unwrap();
    let frame = DEFAULT_DESIGN_TOML.find("# Frame mounts").unwrap();
    let text = format!(
        "{}{}",
        &DEFAULT_DESIGN_TOML[..cut],
        &DEFAULT_DESIGN_TOML[frame..]
    );
    assert_eq!(refused_field(&text), "powertrain_mounts");
    let text = DEFAULT_DESIGN_TOML.replacen(
        "r_g1_inertial_m = [-0.316, -0.197, -0.282]",
        "r_g1_inertial_m = [-0.316, -0.197, -0.282]\nr_g1_tra_m = [0.0, 0.0, 0.0]",
        1,
    );
    assert_eq!(refused_field(&text), "powertrain_mounts[0].r_g1_tra_m");
}

/// The default design with its frame mounts replaced by `[[suspension]]` entries.
fn on_suspension(wheels: &str) -> String {
    let frame = DEFAULT_DESIGN_TOML
        .find("# Frame mounts")
        .expect("frame mounts section");
    format!("{}{wheels}", &DEFAULT_DESIGN_TOML[..frame])
}

const TWO_WHEELS: &str = r#"
[[suspension]]
stiffness_n_per_m = 30e3
damping_n_s_per_m = 1.5e3
r_g2_inertial_m = [1.2, -0.7, -0.2]

[[suspension]]
stiffness_n_per_m = [1e5, 2e5, 30e3]
damping_n_s_per_m = [0.0, 0.0, 1500]
r_g2_tra_m = [1.2, 0.7, -0.2]
"#;

#[test]
fn suspension_is_vertical_or_three_inertial_components() {
    let system = match design_file::parse(&on_suspension(TWO_WHEELS), "test.toml") {
        Ok(system) => system,
        Err(e) => panic!("suspension design refused: {e}"),
    };
    assert!(system.frame_mounts.is_empty());
    let [vertical, full] = system.suspension.as_slice() else {
        panic!("two wheels expected")
    };
    assert_eq!(vertical.stiffness_n_per_m, Vector3::new(0.0, 0.0, 30e3));
    assert_eq!(vertical.damping_n_s_per_m, Vector3::new(0.0, 0.0, 1.5e3));
    assert_eq!(vertical.from_frame.coordinates, Coordinates::Inertial);
    assert_eq!(full.stiffness_n_per_m, Vector3::new(1e5, 2e5, 30e3));
    assert_eq!(full.from_frame.coordinates, Coordinates::Tra);
}

#[test]
fn bad_suspension_fields_are_refused_by_name() {
    let cases = [
        (
            "stiffness_n_per_m = 30e3",
            "stiffness_n_per_m = 0.0",
            "suspension[0].stiffness_n_per_m",
        ),
        (
            "[1e5, 2e5, 30e3]",
            "[1e5, -2e5, 30e3]",
            "suspension[1].stiffness_n_per_m.y",
        ),
        (
            "[1e5, 2e5, 30e3]",
            "[0, 0, 0]",
            "suspension[1].stiffness_n_per_m",
        ),
        (
            "damping_n_s_per_m = 1.5e3",
            "damping_n_s_per_m = nan",
            "suspension[0].damping_n_s_per_m",
        ),
        (
            "[0.0, 0.0, 1500]",
            "[0.0, -1.0, 1500]",
            "suspension[1].damping_n_s_per_m.y",
        ),
        (
            "r_g2_tra_m = [1.2, 0.7, -0.2]",
            "",
            "suspension[1].r_g2_inertial_m",
        ),
        (
            "[1.2, -0.7, -0.2]",
            "[1.2, inf, -0.2]",
            "suspension[0].r_g2_inertial_m.y",
        ),
    ];
    for (from, to, field) in cases {
        assert!(TWO_WHEELS.contains(from), "{from}");
        let text = on_suspension(&TWO_WHEELS.replacen(from, to, 1));
        assert_eq!(refused_field(&text), field, "{from} → {to}");
    }
    let text = on_suspension(&TWO_WHEELS.replacen("= 30e3", "= \"stiff\"", 1));
    assert!(syntax_message(&text).contains("a number (vertical"));
    assert!(
        syntax_message(&on_suspension("[[suspension]]\nstiffness_n_per_m = 1e4\n"))
            .contains("damping_n_s_per_m")
    );
    // Neither frame mounts nor a suspension: the frame would float.
    assert_eq!(refused_field(&on_suspension("")), "frame_mounts");
}
