//! Running the `rollaxis` binary from the tests.

use std::path::Path;
use std::process::{Command, Output};

pub fn rollaxis(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rollaxis"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the rollaxis binary runs")
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Runs and insists on success, returning stdout.
pub fn ok(dir: &Path, args: &[&str]) -> String {
    let o = rollaxis(dir, args);
    assert!(
        o.status.success(),
        "rollaxis {args:?} failed ({:?}): {}",
        o.status.code(),
        stderr(&o)
    );
    stdout(&o)
}

pub fn json(dir: &Path, args: &[&str]) -> serde_json::Value {
    let text = ok(dir, args);
    serde_json::from_str(&text)
        .unwrap_or_else(|e| panic!("rollaxis {args:?}: not JSON ({e}):\n{text}"))
}

pub fn f64s(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

/// The names of everything in `dir`, sorted.
pub fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("readable dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Runs `args` in `dir` and checks the failure contract; returns stderr.
pub fn refused(dir: &Path, args: &[&str], names: &[&str]) -> String {
    let before = entries(dir);
    let o = rollaxis(dir, args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "rollaxis {args:?}: {err}");
    assert!(o.stdout.is_empty(), "nothing on stdout");
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.starts_with("error:"), "{err}");
    for name in names {
        assert!(
            err.contains(name),
            "rollaxis {args:?}: `{name}` not in: {err}"
        );
    }
    assert_eq!(entries(dir), before, "rollaxis {args:?} left files behind");
    err
}

/// The embedded design with its powertrain mounts tilted in two angles, (30°, 12°, 5°) on mounts
/// 1 and 3 and the negated angles on 2 and 4 (fully populated K_mi), written to `dir/tilted.toml`.
pub fn tilted_design(dir: &Path) -> std::path::PathBuf {
    let toml = ok(dir, &["design", "--print-default"])
        .replace(
            r#"orientation = { kind = "mounting-plane", phi_x_deg = 30.0 }"#,
            r#"orientation = { kind = "euler-tra", phi_deg = [30, 12, 5] }"#,
        )
        .replace(
            r#"orientation = { kind = "mounting-plane", phi_x_deg = -30.0 }"#,
            r#"orientation = { kind = "euler-tra", phi_deg = [-30, -12, -5] }"#,
        );
    assert_eq!(
        toml.matches(r#"kind = "euler-tra""#).count(),
        4,
        "four tilted mounts"
    );
    let path = dir.join("tilted.toml");
    std::fs::write(&path, toml).expect("writable");
    path
}
