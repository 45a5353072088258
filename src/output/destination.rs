//! Where an output goes, decided before anything is written: a regular file (a symlink is
//! followed to its target, which is then replaced atomically), a stream that is written through
//! (a named pipe, a terminal, `/dev/stdout`; `-` is stdout), or a refusal. Never an input of the
//! same run (same device and inode), and never into a directory that does not exist.
//!
//! The command line names the flag of every input and output path here once, so a refusal deep
//! in a writer still says which flag it is about.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

/// Why an output file could not be written; names the flag that gave the path when known.
#[derive(Debug, thiserror::Error)]
#[error("{}cannot write {}: {reason}", flag.map(|f| format!("{f}: ")).unwrap_or_default(), path.display())]
pub struct OutputError {
    pub path: PathBuf,
    pub flag: Option<&'static str>,
    pub reason: String,
}

impl OutputError {
    pub fn new(path: &Path, reason: impl ToString) -> Self {
        Self {
            path: path.to_path_buf(),
            flag: flag_of(path),
            reason: reason.to_string(),
        }
    }
}

/// What a destination path turned out to be.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Destination {
    /// A regular file (existing or new), symlinks resolved: written beside it and renamed.
    File(PathBuf),
    /// An existing pipe, terminal or socket: written through, never replaced.
    Stream(PathBuf),
    /// `-`: the process's standard output.
    Stdout,
}

struct Named {
    flag: &'static str,
    path: PathBuf,
}

/// The paths the command line named, by flag: inputs (design files) and outputs (files and
/// output directories).
static INPUTS: Mutex<Vec<Named>> = Mutex::new(Vec::new());
static OUTPUTS: Mutex<Vec<Named>> = Mutex::new(Vec::new());
/// An output went to stdout: the report goes to stderr instead, so the data stays clean.
static STDOUT_TAKEN: AtomicBool = AtomicBool::new(false);

/// Records that `path`, given with `flag`, is read by this run: no output may replace it.
pub fn input(flag: &'static str, path: &Path) {
    if let Ok(mut inputs) = INPUTS.lock() {
        inputs.push(Named {
            flag,
            path: path.to_path_buf(),
        });
    }
}

/// Records that `path` (a file, or a directory of files) was given with `flag`.
pub fn output(flag: &'static str, path: &Path) {
    if let Ok(mut outputs) = OUTPUTS.lock() {
        outputs.push(Named {
            flag,
            path: path.to_path_buf(),
        });
    }
}

/// Forgets the paths of an earlier run in this process.
pub fn reset() {
    for list in [&INPUTS, &OUTPUTS] {
        if let Ok(mut l) = list.lock() {
            l.clear();
        }
    }
    STDOUT_TAKEN.store(false, Ordering::SeqCst);
}

/// Whether an output was written to stdout by this run.
pub fn stdout_taken() -> bool {
    STDOUT_TAKEN.load(Ordering::SeqCst)
}

pub(super) fn take_stdout() {
    STDOUT_TAKEN.store(true, Ordering::SeqCst);
}

/// The flag that named `path` (or its directory), for messages.
pub fn flag_of(path: &Path) -> Option<&'static str> {
    let outputs = OUTPUTS.lock().ok()?;
    outputs
        .iter()
        .find(|o| o.path == path)
        .or_else(|| {
            outputs
                .iter()
                .find(|o| path.parent() == Some(o.path.as_path()))
        })
        .map(|o| o.flag)
}

#[cfg(unix)]
fn identity(meta: &fs::Metadata) -> (u64, u64) {
    use std::os::unix::fs::MetadataExt;
    (meta.dev(), meta.ino())
}

#[cfg(not(unix))]
fn identity(_: &fs::Metadata) -> (u64, u64) {
    (0, 0)
}

/// Refuses `path` when it is (after symlinks) one of the run's inputs.
fn not_an_input(path: &Path) -> Result<(), OutputError> {
    let Ok(meta) = fs::metadata(path) else {
        return Ok(());
    };
    let inputs = INPUTS.lock().map_err(|e| OutputError::new(path, e))?;
    for i in inputs.iter() {
        if fs::metadata(&i.path).is_ok_and(|m| cfg!(unix) && identity(&m) == identity(&meta)) {
            return Err(OutputError::new(
                path,
                format!(
                    "it is the input {} {}; refusing to overwrite an input (choose another \
                     output path)",
                    i.flag,
                    i.path.display()
                ),
            ));
        }
    }
    Ok(())
}

/// Symlinks followed at most this deep (as the kernel's ELOOP limit).
const MAX_LINKS: usize = 40;

/// Decides where `path` goes; see the module comment.
pub fn resolve(path: &Path) -> Result<Destination, OutputError> {
    if path.as_os_str() == "-" {
        return Ok(Destination::Stdout);
    }
    not_an_input(path)?;
    // What the path finally is, as the kernel resolves it: this also sees through the magic
    // links of /proc (`/dev/stdout` → `/proc/self/fd/1` → `pipe:[…]`), which no path names.
    if let Ok(meta) = fs::metadata(path) {
        let kind = meta.file_type();
        if is_stream(&kind) {
            return Ok(Destination::Stream(path.to_path_buf()));
        }
        if kind.is_dir() {
            return Err(OutputError::new(path, "it is a directory"));
        }
        if !kind.is_file() {
            return Err(OutputError::new(
                path,
                "it is neither a regular file nor a pipe or terminal; refusing to replace it",
            ));
        }
    }
    // A regular file or a new one: follow the symlinks by hand to the file to replace.
    let mut current = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        let meta = match fs::symlink_metadata(&current) {
            Ok(meta) => meta,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return new_file(path, current);
            }
            Err(e) => return Err(OutputError::new(path, e)),
        };
        let kind = meta.file_type();
        if kind.is_symlink() {
            let target = fs::read_link(&current).map_err(|e| OutputError::new(path, e))?;
            current = match current.parent() {
                Some(dir) => dir.join(target),
                None => target,
            };
            continue;
        }
        if kind.is_file() {
            return Ok(Destination::File(current));
        }
        // Changed under our feet since the check above: refuse rather than guess.
        return Err(OutputError::new(path, "it is not a regular file"));
    }
    Err(OutputError::new(path, "too many levels of symbolic links"))
}

#[cfg(unix)]
fn is_stream(kind: &fs::FileType) -> bool {
    use std::os::unix::fs::FileTypeExt;
    kind.is_fifo() || kind.is_char_device() || kind.is_socket()
}

#[cfg(not(unix))]
fn is_stream(_: &fs::FileType) -> bool {
    false
}

/// A file that does not exist yet: its directory must.
fn new_file(path: &Path, resolved: PathBuf) -> Result<Destination, OutputError> {
    if resolved.file_name().is_none() {
        return Err(OutputError::new(path, "the path names no file"));
    }
    let parent = match resolved.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    match fs::metadata(parent) {
        Ok(m) if m.is_dir() => Ok(Destination::File(resolved)),
        Ok(_) => Err(OutputError::new(
            path,
            format!("{} is not a directory", parent.display()),
        )),
        Err(_) => Err(OutputError::new(
            path,
            format!(
                "the directory {} does not exist (create it first)",
                parent.display()
            ),
        )),
    }
}
