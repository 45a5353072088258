//! `cargo xtask test`: the whole test suite in one command — the cargo tests (the test binaries of
//! the packages that use Symbolica single-threaded, since it allows one thread without a licence;
//! the runtime's on every core), then the Python package built from source into a virtual
//! environment (`pip install ./python[test]`, maturin from PyPI) and its pytest suite against the
//! CLI those cargo tests built.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};
use std::time::Instant;

/// The packages whose tests run Symbolica: one test thread, one binary at a time.
const SYMBOLICA_PACKAGES: [&str; 2] = ["derive", "xtask"];

/// Runs `program args` in `dir`; `Err` names the step that failed.
fn step(
    what: &str,
    dir: &Path,
    program: &str,
    args: &[&str],
    env: &[(&str, &OsStr)],
) -> Result<(), String> {
    let start = Instant::now();
    eprintln!("xtask test: {what}");
    let mut command = Command::new(program);
    command.args(args).current_dir(dir);
    for (k, v) in env {
        command.env(k, v);
    }
    let status = command
        .status()
        .map_err(|e| format!("{what}: cannot run {program}: {e}"))?;
    eprintln!("xtask test: {what}: {:.0} s", start.elapsed().as_secs_f64());
    if status.success() {
        Ok(())
    } else {
        Err(format!("{what} failed ({status})"))
    }
}

/// A test binary `cargo test --no-run` built, with the directory of its package (cargo runs
/// tests there).
struct TestBinary {
    executable: PathBuf,
    package_dir: PathBuf,
}

/// Builds every test binary of the workspace in one cargo invocation (one feature resolution, so
/// nothing is compiled twice) and lists them from cargo's JSON messages.
fn build_tests(root: &Path, cargo: &str) -> Result<Vec<TestBinary>, String> {
    eprintln!("xtask test: building the test binaries");
    let output = Command::new(cargo)
        .args([
            "test",
            "--workspace",
            "--no-run",
            "--message-format=json-render-diagnostics",
        ])
        .current_dir(root)
        .stderr(Stdio::inherit())
        .output()
        .map_err(|e| format!("cannot run {cargo}: {e}"))?;
    if !output.status.success() {
        return Err(format!("building the tests failed ({})", output.status));
    }
    let mut binaries = Vec::new();
    for line in String::from_utf8_lossy(&output.stdout).lines() {
        let Ok(message) = serde_json::from_str::<serde_json::Value>(line) else {
            continue;
        };
        let (Some(executable), Some(manifest)) = (
            message["executable"].as_str(),
            message["manifest_path"].as_str(),
        ) else {
            continue;
        };
        if message["reason"] != "compiler-artifact" || message["profile"]["test"] != true {
            continue;
        }
        let package_dir = Path::new(manifest)
            .parent()
            .ok_or_else(|| format!("cargo named a manifest without a directory: {manifest}"))?;
        binaries.push(TestBinary {
            executable: executable.into(),
            package_dir: package_dir.to_path_buf(),
        });
    }
    if binaries.is_empty() {
        return Err("cargo built no test binary".into());
    }
    Ok(binaries)
}

fn uses_symbolica(root: &Path, binary: &TestBinary) -> bool {
    SYMBOLICA_PACKAGES
        .iter()
        .any(|p| binary.package_dir == root.join(p))
}

fn cargo_tests(root: &Path, cargo: &str) -> Result<(), String> {
    let root = root
        .canonicalize()
        .map_err(|e| format!("{}: {e}", root.display()))?;
    for binary in build_tests(&root, cargo)? {
        let name = binary
            .executable
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        let (threads, how): (&[&str], _) = if uses_symbolica(&root, &binary) {
            (&["--test-threads=1"], "one thread: Symbolica")
        } else {
            (&[], "every core")
        };
        step(
            &format!("test binary {name} ({how})"),
            &binary.package_dir,
            &binary.executable.to_string_lossy(),
            threads,
            &[("CARGO_MANIFEST_DIR", binary.package_dir.as_os_str())],
        )?;
    }
    // Doctests never run Symbolica (DEVELOPERS.md); single-threaded all the same.
    step(
        "doctests",
        &root,
        cargo,
        &["test", "--workspace", "--doc", "--", "--test-threads=1"],
        &[],
    )
}

fn run(root: &Path) -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    cargo_tests(root, &cargo)?;
    // The pytest suite compares the package with this CLI (built by the cargo tests above).
    let cli = root.join("target/debug/rollaxis");
    let venv = root.join("target/python-test-venv");
    let python = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
    if !venv.join("bin/python").exists() {
        let venv_text = venv.to_string_lossy();
        step(
            "virtual environment",
            root,
            &python,
            &["-m", "venv", &venv_text],
            &[],
        )?;
    }
    let pip = venv.join("bin/pip");
    let pip = pip.to_string_lossy();
    step(
        "pip install ./python[test]",
        root,
        &pip,
        &["install", "--quiet", "./python[test]"],
        // The extension in the dev profile and in the workspace's target directory: it reuses what
        // the cargo tests compiled instead of a release build from nothing (minutes on 2 cores).
        // A user's `pip install ./python` still builds the release wheel.
        &[
            ("CARGO_TARGET_DIR", root.join("target").as_os_str()),
            ("MATURIN_PEP517_ARGS", OsStr::new("--profile dev")),
        ],
    )?;
    let venv_python = venv.join("bin/python");
    step(
        "pytest python/tests",
        root,
        &venv_python.to_string_lossy(),
        &["-m", "pytest", "-q", "python/tests"],
        &[("ROLLAXIS_BIN", cli.as_os_str())],
    )
}

pub fn main(root: &Path, args: &[String]) -> ExitCode {
    if !args.is_empty() {
        eprintln!("usage: cargo xtask test");
        return ExitCode::from(2);
    }
    match run(root) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
