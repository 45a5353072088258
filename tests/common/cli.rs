//! Running the `rollaxis` binary from the tests.

use std::path::Path;
use std::process::{Command, Output};

/// The binary with `args`, run in `dir`.
pub fn command(dir: &Path, args: &[&str]) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_rollaxis"));
    command.args(args).current_dir(dir);
    command
}

pub fn rollaxis(dir: &Path, args: &[&str]) -> Output {
    command(dir, args)
        .output()
        .expect("the rollaxis binary runs")
}

/// Runs on `threads` rayon threads: set in the child's environment, never in this process's,
/// which every test module shares.
pub fn rollaxis_on_threads(dir: &Path, threads: usize, args: &[&str]) -> Output {
    command(dir, args)
        .env("RAYON_NUM_THREADS", threads.to_string())
        .output()
        .expect("the rollaxis binary runs")
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Insists on success, returning stdout.
fn succeeded(args: &[&str], o: Output) -> String {
    assert!(
        o.status.success(),
        "rollaxis {args:?} failed ({:?}): {}",
        o.status.code(),
        stderr(&o)
    );
    stdout(&o)
}

/// Runs and insists on success, returning stdout.
pub fn ok(dir: &Path, args: &[&str]) -> String {
    succeeded(args, rollaxis(dir, args))
}

pub fn ok_on_threads(dir: &Path, threads: usize, args: &[&str]) -> String {
    succeeded(args, rollaxis_on_threads(dir, threads, args))
}

fn parsed(args: &[&str], text: &str) -> serde_json::Value {
    serde_json::from_str(text)
        .unwrap_or_else(|e| panic!("rollaxis {args:?}: not JSON ({e}):\n{text}"))
}

pub fn json(dir: &Path, args: &[&str]) -> serde_json::Value {
    parsed(args, &ok(dir, args))
}

/// `args` and `--json` on two rayon threads (a sweep's rows do not depend on the count; the
/// tests that compare counts choose them), parsed.
pub fn sweep_json(dir: &Path, args: &[&str]) -> serde_json::Value {
    let mut all = args.to_vec();
    all.push("--json");
    parsed(&all, &ok_on_threads(dir, 2, &all))
}

/// `rollaxis sweep` of Example II (preset 2) over γ^y and γ^z of mount 3 in their ranges,
/// without the sampling (`--random N`, `--lhs N`) or the outputs.
pub const EXAMPLE_II_SWEEP: [&str; 7] = [
    "sweep",
    "--preset",
    "2",
    "--vary",
    "gy_m3=0.5:1.0",
    "--vary",
    "gz_m3=0.6:1.2",
];

/// [`EXAMPLE_II_SWEEP`] followed by `extra`.
pub fn example_ii_sweep<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    EXAMPLE_II_SWEEP.iter().chain(extra).copied().collect()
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
