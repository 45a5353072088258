//! `cargo xtask gen`: regenerate `generated/` from `xtask/kernels.toml` (derivation, kernels,
//! report; removes files of `generated/` it no longer writes). `cargo xtask gen --check`:
//! regenerate in memory and fail if a file of `generated/` is stale, missing or extra.
//! `cargo xtask test`: every test (cargo tests single-threaded, then the Python package; see `test`).
//! `cargo xtask slurm-test`: a sharded sweep on a one-node Slurm cluster (see `slurm_test`).
//! `cargo xtask stability [designs] [--kernel NAME]… [--fresh-reference]`: the template kernels
//! against the numeric solver on random designs (default 10⁵ per kernel), written to
//! `generated/STABILITY.md` (release build of the runtime only; no Symbolica); with `--kernel`,
//! only those kernels, the other rows kept from the report. The numeric solver's roots are kept
//! in `target/stability-reference/` for the next run (checked on a probe of designs before use);
//! `--fresh-reference` recomputes them.

mod slurm_test;
mod test;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

/// Writes `contents` to `path` through a temporary file in the same directory, so that a
/// failed run never leaves a half-written file.
fn write_atomically(path: &Path, contents: &str) -> std::io::Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, contents)?;
    std::fs::rename(&tmp, path)
}

/// Whether a file on disk differs from what `gen` emits. Line endings do not count: a checkout
/// with CRLF endings (Git's `core.autocrlf` on Windows) holds the same generated text.
fn is_stale(on_disk: &str, generated: &str) -> bool {
    on_disk.replace("\r\n", "\n") != generated.replace("\r\n", "\n")
}

/// Files `cargo xtask stability` writes into `generated/`: not `gen`'s, never extra.
const OTHER_GENERATORS: [&str; 1] = ["generated/STABILITY.md"];

/// The files below `generated/` (paths relative to `root`, `/`-separated, sorted) that `gen`
/// does not write (`written`) and no other generator owns: a kernel family since removed, or a
/// file edited in by hand.
fn extra_files(root: &Path, written: &[&str]) -> Result<Vec<String>, String> {
    fn walk(dir: &Path, root: &Path, out: &mut Vec<String>) -> Result<(), String> {
        let entries =
            std::fs::read_dir(dir).map_err(|e| format!("cannot list {}: {e}", dir.display()))?;
        for entry in entries {
            let path = entry
                .map_err(|e| format!("cannot list {}: {e}", dir.display()))?
                .path();
            if path.is_dir() {
                walk(&path, root, out)?;
            } else if let Ok(relative) = path.strip_prefix(root) {
                let parts: Vec<String> = relative
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy().into_owned())
                    .collect();
                out.push(parts.join("/"));
            }
        }
        Ok(())
    }
    let mut found = Vec::new();
    let dir = root.join("generated");
    if dir.is_dir() {
        walk(&dir, root, &mut found)?;
    }
    found.retain(|f| !written.contains(&f.as_str()) && !OTHER_GENERATORS.contains(&f.as_str()));
    found.sort();
    Ok(found)
}

fn run(check: bool) -> Result<bool, String> {
    let root = workspace_root();
    let spec_path = root.join("xtask/kernels.toml");
    let spec = std::fs::read_to_string(&spec_path)
        .map_err(|e| format!("cannot read {}: {e}", spec_path.display()))?;
    let start = Instant::now();
    let files = rollaxis_derive::generate::generate(&spec)?;
    let elapsed = start.elapsed();
    let written: Vec<&str> = files.iter().map(|f| f.path).collect();
    let extra = extra_files(&root, &written)?;
    let mut stale = Vec::new();
    for f in &files {
        let path = root.join(f.path);
        let current = std::fs::read_to_string(&path).unwrap_or_default();
        if is_stale(&current, &f.contents) {
            stale.push(f.path);
            if !check {
                write_atomically(&path, &f.contents)
                    .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            }
        }
    }
    eprintln!(
        "derived and emitted {} files in {:.2} s (compilation excluded)",
        files.len(),
        elapsed.as_secs_f64()
    );
    if check {
        for s in &stale {
            eprintln!("stale: {s} (run `cargo xtask gen`)");
        }
        for e in &extra {
            eprintln!("extra: {e} (not written by `cargo xtask gen`; it removes the file)");
        }
        return Ok(stale.is_empty() && extra.is_empty());
    }
    for s in &stale {
        eprintln!("wrote {s}");
    }
    for e in &extra {
        let path = root.join(e);
        std::fs::remove_file(&path)
            .map_err(|err| format!("cannot remove {}: {err}", path.display()))?;
        eprintln!("removed {e}");
    }
    Ok(true)
}

/// Runs the runtime's `template_stability` example in release mode; `rest` (`--kernel NAME`…,
/// `--fresh-reference`) goes to it as given, and it checks the names.
fn stability(designs: &str, rest: &[String]) -> ExitCode {
    let root = workspace_root();
    let cache = std::env::var_os("CARGO_TARGET_DIR")
        .map_or_else(|| root.join("target"), PathBuf::from)
        .join("stability-reference");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let status = std::process::Command::new(cargo)
        .current_dir(&root)
        .args([
            "run",
            "--release",
            "--quiet",
            "-p",
            "rollaxis",
            "--example",
            "template_stability",
            "--",
            designs,
            "generated/STABILITY.md",
        ])
        .arg("--reference-cache")
        .arg(&cache)
        .args(rest)
        .status();
    match status {
        Ok(s) if s.success() => ExitCode::SUCCESS,
        Ok(_) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: cannot run cargo: {e}");
            ExitCode::from(2)
        }
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let words: Vec<&str> = args.iter().map(String::as_str).collect();
    let check = match words.as_slice() {
        ["test", rest @ ..] => {
            return test::main(&workspace_root(), &args[args.len() - rest.len()..]);
        }
        ["stability", n, ..] if n.parse::<usize>().is_ok_and(|n| n > 0) => {
            return stability(n, &args[2..]);
        }
        ["stability", ..] => return stability("100000", &args[1..]),
        ["slurm-test"] => {
            return match slurm_test::run(&workspace_root()) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("error: slurm-test: {e}");
                    ExitCode::FAILURE
                }
            };
        }
        ["gen"] => false,
        ["gen", "--check"] => true,
        _ => {
            eprintln!(
                "usage: cargo xtask gen [--check] | cargo xtask test | \
                 cargo xtask stability [designs per kernel] [--kernel NAME]… [--fresh-reference] | \
                 cargo xtask slurm-test"
            );
            return ExitCode::from(2);
        }
    };
    match run(check) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{extra_files, is_stale};

    #[test]
    fn files_gen_does_not_write_are_extra_but_stability_is_not() {
        let root = tempfile::tempdir().expect("temporary directory");
        let generated = root.path().join("generated");
        std::fs::create_dir_all(generated.join("src")).expect("generated/src");
        for f in [
            "Cargo.toml",
            "src/lib.rs",
            "src/old.rs",
            "STABILITY.md",
            "kernels.rs",
        ] {
            std::fs::write(generated.join(f), "").expect("write");
        }
        let written = [
            "generated/Cargo.toml",
            "generated/src/lib.rs",
            "generated/src/new.rs",
        ];
        assert_eq!(
            extra_files(root.path(), &written).expect("listing"),
            ["generated/kernels.rs", "generated/src/old.rs"]
        );
    }

    #[test]
    fn crlf_endings_are_not_stale_but_changed_text_is() {
        let generated = "// @generated\nfn f() {}\n";
        assert!(!is_stale(generated, generated));
        assert!(!is_stale("// @generated\r\nfn f() {}\r\n", generated));
        assert!(is_stale("// @generated\r\nfn g() {}\r\n", generated));
        assert!(is_stale("// @generated\nfn f() {}", generated));
        assert!(is_stale("", generated));
    }
}
