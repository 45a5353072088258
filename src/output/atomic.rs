//! All-or-nothing output files: content goes to a temporary file beside the destination and is
//! renamed into place only once complete, so an error or a crash never leaves a half-written file.
//! A pipe, a terminal or `-` (stdout) gets the complete content streamed into it at commit
//! instead (see [`super::destination`]).

use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use tempfile::NamedTempFile;

use super::destination::{self, Destination};
// Where the error of every output lives: beside the flag registry that names its path.
pub use super::destination::OutputError;

/// A file being written: it exists only as a temporary file until [`Staged::commit`].
/// Dropping it without committing deletes the temporary file.
#[derive(Debug)]
pub struct Staged {
    temp: NamedTempFile,
    /// The path as given, for messages and reports.
    destination: PathBuf,
    target: Destination,
}

impl Staged {
    /// Opens a temporary file in the directory of the destination (symlinks followed: a rename
    /// is atomic only within one file system), or in the system's temporary directory for a
    /// stream. The directory must exist. The temporary name keeps the destination's extension
    /// because some writers (the PNG encoder) choose the format by it.
    pub fn new(destination: &Path) -> Result<Self, OutputError> {
        let target = destination::resolve(destination)?;
        let (parent, name) = match &target {
            Destination::File(file) => (
                match file.parent() {
                    Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
                    _ => PathBuf::from("."),
                },
                file.file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default(),
            ),
            Destination::Stream(_) | Destination::Stdout => {
                (std::env::temp_dir(), "rollaxis-stream".to_string())
            }
        };
        let suffix = destination
            .extension()
            .map(|e| format!(".{}", e.to_string_lossy()))
            .unwrap_or_default();
        let prefix = format!(".{name}.");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(&suffix);
        // A temporary file is private (0600) by default; the result is an ordinary output file,
        // so it gets the mode any new file gets (0666 less the umask).
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(fs::Permissions::from_mode(0o666));
        }
        let temp = builder
            .tempfile_in(&parent)
            .map_err(|e| OutputError::new(destination, os_reason(&e)))?;
        Ok(Self {
            temp,
            destination: destination.to_path_buf(),
            target,
        })
    }

    /// Where the content goes until commit (for writers that want a path, not a handle).
    pub fn temp_path(&self) -> &Path {
        self.temp.path()
    }

    pub fn file(&mut self) -> &mut fs::File {
        self.temp.as_file_mut()
    }

    /// Wraps a write failure with the destination's name.
    pub fn error(&self, reason: impl ToString) -> OutputError {
        OutputError::new(&self.destination, reason)
    }

    /// Flushes the content to disk and renames it over the destination (the target of a
    /// symlink), or streams it into a pipe or stdout.
    pub fn commit(self) -> Result<PathBuf, OutputError> {
        let destination = self.destination;
        let fail = |e: &io::Error| OutputError::new(&destination, os_reason(e));
        match &self.target {
            Destination::File(file) => {
                self.temp.as_file().sync_all().map_err(|e| fail(&e))?;
                self.temp.persist(file).map_err(|e| fail(&e.error))?;
            }
            Destination::Stream(stream) => {
                let mut content = fs::File::open(self.temp.path()).map_err(|e| fail(&e))?;
                let mut sink = fs::OpenOptions::new()
                    .write(true)
                    .open(stream)
                    .map_err(|e| fail(&e))?;
                io::copy(&mut content, &mut sink).map_err(|e| fail(&e))?;
            }
            Destination::Stdout => {
                let mut content = fs::File::open(self.temp.path()).map_err(|e| fail(&e))?;
                let mut stdout = io::stdout().lock();
                io::copy(&mut content, &mut stdout).map_err(|e| fail(&e))?;
                io::Write::flush(&mut stdout).map_err(|e| fail(&e))?;
                destination::take_stdout();
            }
        }
        Ok(destination)
    }
}

/// The operating system's reason alone: tempfile appends ` at path "<temporary name>"`, which
/// means nothing to the user and does not expose the inner error any other way.
fn os_reason(e: &io::Error) -> String {
    let text = e.to_string();
    match text.find(" at path \"") {
        Some(cut) => text[..cut].to_string(),
        None => text,
    }
}

/// Commits several staged files together, after all of them were written: a failure while
/// writing any one of them leaves none of them behind.
pub fn commit_all(staged: Vec<Staged>) -> Result<Vec<PathBuf>, OutputError> {
    staged.into_iter().map(Staged::commit).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    fn write_bytes(destination: &Path, bytes: &[u8]) -> Result<PathBuf, OutputError> {
        let mut staged = Staged::new(destination)?;
        staged
            .file()
            .write_all(bytes)
            .map_err(|e| staged.error(e))?;
        staged.commit()
    }

    #[cfg(unix)]
    #[test]
    fn committed_file_has_the_mode_of_any_new_file() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().expect("tempdir");
        let ordinary = dir.path().join("ordinary.csv");
        fs::File::create(&ordinary).expect("create");
        let staged = write_bytes(&dir.path().join("staged.csv"), b"x").expect("commit");
        let mode = |p: &Path| fs::metadata(p).expect("metadata").permissions().mode() & 0o777;
        assert_eq!(mode(&staged), mode(&ordinary));
    }

    #[test]
    fn dropped_staged_file_leaves_nothing_behind() {
        let dir = tempfile::tempdir().expect("tempdir");
        let destination = dir.path().join("a.csv");
        let staged = Staged::new(&destination).expect("stage");
        let temp = staged.temp_path().to_path_buf();
        assert!(temp.exists());
        assert_eq!(temp.extension(), destination.extension());
        drop(staged);
        assert!(!temp.exists());
        assert!(!destination.exists());
    }

    #[test]
    fn committed_file_has_the_full_content_and_no_temporary_remains() {
        let dir = tempfile::tempdir().expect("tempdir");
        let destination = dir.path().join("b.txt");
        write_bytes(&destination, b"first").expect("write");
        write_bytes(&destination, b"second, longer").expect("overwrite");
        assert_eq!(fs::read(&destination).expect("read"), b"second, longer");
        let entries = fs::read_dir(dir.path()).expect("list").count();
        assert_eq!(entries, 1, "only the destination remains");
    }

    #[test]
    fn a_directory_is_not_a_destination() {
        let dir = tempfile::tempdir().expect("tempdir");
        assert!(Staged::new(dir.path()).is_err());
    }
}
