//! The sweep's output file, written in one pass and resumable.
//!
//! Rows stream into a hidden partial file beside the destination (`.NAME.partial`); after each
//! batch of chunks the data is flushed and synced and a checkpoint (`.NAME.partial.json`: how far
//! the sweep got, the byte length of the complete part, and for Parquet the footer that makes that
//! part a valid file) replaces the previous one atomically. The destination appears only by
//! renaming the finished file, so it is never partial; `--resume` truncates the partial file to
//! its checkpoint (whatever an interruption appended after it) and carries on.

use std::fs::{self, File, OpenOptions};
use std::hash::Hasher;
use std::io::{BufWriter, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use arrow_array::RecordBatch;
use arrow_schema::{ArrowError, SchemaRef};
use parquet::arrow::ArrowSchemaConverter;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::file::metadata::{FileMetaData, ParquetMetaData, ParquetMetaDataWriter};
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::output::atomic::{OutputError, Staged};
use crate::output::destination::{self, Destination};
use crate::sweep::rows::{Columns, RowBuffer};
use parquet_writer::ColumnParallelWriter;

pub mod concat;
pub mod csv_format;
pub mod parquet_format;
pub mod parquet_writer;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Format {
    Csv,
    Parquet,
}

impl Format {
    pub fn from_path(path: &Path) -> Result<Format, OutputError> {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("csv") => Ok(Format::Csv),
            Some(e) if e.eq_ignore_ascii_case("parquet") => Ok(Format::Parquet),
            _ => Err(OutputError::new(
                path,
                "the file name must end in .csv or .parquet",
            )),
        }
    }
}

/// Rows encoded for the file, produced in parallel by the workers.
pub enum Encoded {
    Csv(Vec<u8>),
    Parquet(RecordBatch),
}

/// Turns rows into file content; shared by the workers.
pub struct Encoder {
    format: Format,
    columns: Columns,
    schema: SchemaRef,
    /// Key-value metadata of a Parquet file (how it was made).
    metadata: Vec<(String, String)>,
}

impl Encoder {
    pub fn new(format: Format, columns: Columns) -> Self {
        let schema = parquet_format::schema(&columns);
        Self {
            format,
            columns,
            schema,
            metadata: Vec::new(),
        }
    }

    /// The Parquet file's key-value metadata (CSV has none: see `csv_format`).
    pub fn with_metadata(mut self, metadata: Vec<(String, String)>) -> Self {
        self.metadata = metadata;
        self
    }

    pub fn schema(&self) -> &SchemaRef {
        &self.schema
    }

    pub fn encode(&self, rows: RowBuffer) -> Result<Encoded, ArrowError> {
        match self.format {
            Format::Csv => Ok(Encoded::Csv(csv_format::encode(&rows))),
            Format::Parquet => parquet_format::encode(&self.schema, rows).map(Encoded::Parquet),
        }
    }
}

/// The partial file, hashing every byte written to it: the checkpoint records the hash of the
/// committed prefix, and a resume that reads a different prefix is refused.
struct Hashed {
    file: File,
    hasher: twox_hash::XxHash3_64,
}

impl Write for Hashed {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.file.write(buf)?;
        self.hasher.write(&buf[..n]);
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

impl Hashed {
    fn new(file: File) -> Self {
        Self {
            file,
            hasher: twox_hash::XxHash3_64::default(),
        }
    }
}

/// The hash of the first `bytes` of `file` (read from its start), and the hasher to go on with.
fn hash_prefix(file: &mut File, bytes: u64) -> std::io::Result<twox_hash::XxHash3_64> {
    file.seek(SeekFrom::Start(0))?;
    let mut hasher = twox_hash::XxHash3_64::default();
    let mut reader = (&mut *file).take(bytes);
    let mut buffer = vec![0u8; 1 << 20];
    loop {
        let n = reader.read(&mut buffer)?;
        if n == 0 {
            break;
        }
        hasher.write(&buffer[..n]);
    }
    Ok(hasher)
}

enum Writer {
    // Boxed: the hasher's state is a few hundred bytes.
    Csv(BufWriter<Box<Hashed>>),
    Parquet(Box<ColumnParallelWriter<Hashed>>),
}

/// The state saved at a checkpoint. `S` is the sweep's own running summary.
#[derive(Debug, Clone, Serialize, serde::Deserialize)]
pub struct Checkpoint<S> {
    /// Identifies the sweep (inputs, solver, sampling, shard, format): a resume of another sweep
    /// is refused.
    pub fingerprint: String,
    /// Designs of the shard completed, in order.
    pub designs_done: u64,
    /// Length of the complete part of the partial file.
    pub bytes: u64,
    /// XXH3-64 of the complete part, in hex: a resume verifies it before appending.
    pub prefix_hash: String,
    /// Parquet: the footer (metadata, length, magic) that closes the complete part, in hex.
    pub footer_hex: Option<String>,
    pub summary: S,
}

pub struct SweepFile {
    destination: PathBuf,
    partial: PathBuf,
    checkpoint: PathBuf,
    format: Format,
    schema: SchemaRef,
    columns: Columns,
    writer: Writer,
}

fn hidden_sibling(destination: &Path, suffix: &str) -> Result<PathBuf, OutputError> {
    let name = destination
        .file_name()
        .ok_or_else(|| OutputError::new(destination, "the path names no file"))?;
    let parent = match destination.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    Ok(parent.join(format!(".{}{suffix}", name.to_string_lossy())))
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

fn unhex(text: &str) -> Option<Vec<u8>> {
    (0..text.len())
        .step_by(2)
        .map(|i| {
            text.get(i..i + 2)
                .and_then(|h| u8::from_str_radix(h, 16).ok())
        })
        .collect()
}

/// The regular file a sweep writes (a symlink resolved to its target): a sweep file goes through
/// a resumable partial file and a rename, which a pipe or stdout cannot take.
fn regular_destination(destination: &Path) -> Result<PathBuf, OutputError> {
    match destination::resolve(destination)? {
        Destination::File(file) => Ok(file),
        Destination::Stream(_) | Destination::Stdout => Err(OutputError::new(
            destination,
            "a sweep writes a resumable file and renames it into place; give a regular file \
             (pipe a CSV sweep through a file, or use `frf --out -` for spectra)",
        )),
    }
}

impl SweepFile {
    /// Starts a new file. An interrupted run's checkpoint is kept (and this run refused) unless
    /// `restart` discards it. Fails (and creates nothing) when the destination cannot be written.
    pub fn create(
        destination: &Path,
        encoder: &Encoder,
        restart: bool,
    ) -> Result<Self, OutputError> {
        let target = regular_destination(destination)?;
        let partial = hidden_sibling(&target, ".partial")?;
        let checkpoint = hidden_sibling(&target, ".partial.json")?;
        if checkpoint.exists() && !restart {
            return Err(OutputError::new(
                destination,
                format!(
                    "an interrupted sweep left its checkpoint {}; continue it with --resume or \
                     discard it with --restart",
                    checkpoint.display()
                ),
            ));
        }
        let _ = fs::remove_file(&checkpoint);
        let file = File::create(&partial).map_err(|e| OutputError::new(destination, e))?;
        let mut this = Self::open(&target, partial, checkpoint, encoder, Hashed::new(file))?;
        if let Writer::Csv(w) = &mut this.writer {
            w.write_all(csv_format::header(&encoder.columns).as_bytes())
                .map_err(|e| OutputError::new(destination, e))?;
        }
        Ok(this)
    }

    fn open(
        destination: &Path,
        partial: PathBuf,
        checkpoint: PathBuf,
        encoder: &Encoder,
        file: Hashed,
    ) -> Result<Self, OutputError> {
        let writer = match encoder.format {
            Format::Csv => Writer::Csv(BufWriter::with_capacity(1 << 20, Box::new(file))),
            Format::Parquet => Writer::Parquet(Box::new(
                ColumnParallelWriter::try_new(
                    file,
                    encoder.schema.clone(),
                    parquet_format::properties(&encoder.columns, &encoder.metadata),
                )
                .map_err(|e| OutputError::new(destination, e))?,
            )),
        };
        Ok(Self {
            destination: destination.to_path_buf(),
            partial,
            checkpoint,
            format: encoder.format,
            schema: encoder.schema.clone(),
            columns: encoder.columns.clone(),
            writer,
        })
    }

    /// Reopens the partial file of an interrupted run of the same sweep. An error when there is
    /// no checkpoint, when it belongs to another sweep, or when the partial file lost or changed
    /// part of what its checkpoint vouches for.
    pub fn resume<S: DeserializeOwned>(
        given: &Path,
        encoder: &Encoder,
        fingerprint: &str,
    ) -> Result<(Self, Checkpoint<S>), OutputError> {
        let target = regular_destination(given)?;
        let destination = target.as_path();
        let partial = hidden_sibling(destination, ".partial")?;
        let checkpoint_path = hidden_sibling(destination, ".partial.json")?;
        let refuse = |reason: String| OutputError::new(given, format!("--resume: {reason}"));
        let text = fs::read_to_string(&checkpoint_path).map_err(|e| {
            refuse(format!(
                "no checkpoint {} to continue from ({e}); run without --resume to start",
                checkpoint_path.display()
            ))
        })?;
        let saved: Checkpoint<S> = serde_json::from_str(&text).map_err(|e| {
            refuse(format!(
                "the checkpoint {} is unreadable: {e}",
                checkpoint_path.display()
            ))
        })?;
        if saved.fingerprint != fingerprint {
            return Err(refuse(
                "the partial file belongs to a different sweep (other inputs, sampling, shard or \
                 format); rerun without --resume to start over"
                    .to_string(),
            ));
        }
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .open(&partial)
            .map_err(|e| refuse(format!("the partial file cannot be opened: {e}")))?;
        let length = file
            .metadata()
            .map_err(|e| OutputError::new(destination, e))?
            .len();
        if length < saved.bytes {
            return Err(refuse(format!(
                "the partial file has {length} bytes, fewer than the {} its checkpoint holds; \
                 rerun without --resume to start over",
                saved.bytes
            )));
        }
        let hasher =
            hash_prefix(&mut file, saved.bytes).map_err(|e| OutputError::new(destination, e))?;
        if format!("{:016x}", hasher.finish()) != saved.prefix_hash {
            return Err(refuse(format!(
                "the partial file {} differs from what its checkpoint recorded (its first {} \
                 bytes do not hash to the saved value): it was changed or damaged; rerun with \
                 --restart to start over",
                partial.display(),
                saved.bytes
            )));
        }
        // Whatever follows the checkpoint is an interrupted batch: drop it.
        file.set_len(saved.bytes)
            .map_err(|e| OutputError::new(destination, e))?;
        let this = match encoder.format {
            Format::Csv => {
                let mut file = file;
                file.seek(SeekFrom::End(0))
                    .map_err(|e| OutputError::new(destination, e))?;
                let file = Hashed { file, hasher };
                Self::open(destination, partial, checkpoint_path, encoder, file)?
            }
            Format::Parquet => {
                let footer =
                    saved.footer_hex.as_deref().and_then(unhex).ok_or_else(|| {
                        refuse("the checkpoint has no valid Parquet footer".into())
                    })?;
                Self::reopen_parquet(
                    destination,
                    partial,
                    checkpoint_path,
                    encoder,
                    file,
                    &footer,
                )?
            }
        };
        Ok((this, saved))
    }

    /// A Parquet file cannot be appended to, so the complete part (closed with its checkpointed
    /// footer) is copied, row group by row group, into a new writer.
    fn reopen_parquet(
        destination: &Path,
        partial: PathBuf,
        checkpoint: PathBuf,
        encoder: &Encoder,
        mut old: File,
        footer: &[u8],
    ) -> Result<Self, OutputError> {
        let fail =
            |e: &dyn std::fmt::Display| OutputError::new(destination, format!("--resume: {e}"));
        old.seek(SeekFrom::End(0)).map_err(|e| fail(&e))?;
        old.write_all(footer).map_err(|e| fail(&e))?;
        let copy = hidden_sibling(destination, ".partial.resuming")?;
        let file = File::create(&copy).map_err(|e| fail(&e))?;
        let mut this = Self::open(
            destination,
            copy.clone(),
            checkpoint,
            encoder,
            Hashed::new(file),
        )?;
        let builder = ParquetRecordBatchReaderBuilder::try_new(old).map_err(|e| fail(&e))?;
        let groups = builder.metadata().num_row_groups();
        for group in 0..groups {
            let rows = builder.metadata().row_group(group).num_rows();
            let reader = ParquetRecordBatchReaderBuilder::try_new(
                File::open(&partial).map_err(|e| fail(&e))?,
            )
            .map_err(|e| fail(&e))?
            .with_row_groups(vec![group])
            .with_batch_size(usize::try_from(rows).unwrap_or(usize::MAX).max(1))
            .build()
            .map_err(|e| fail(&e))?;
            for batch in reader {
                let batch = batch.map_err(|e| fail(&e))?;
                this.write(Encoded::Parquet(batch))?;
            }
            if let Writer::Parquet(w) = &mut this.writer {
                w.flush().map_err(|e| fail(&e))?;
            }
        }
        fs::rename(&copy, &partial).map_err(|e| fail(&e))?;
        this.partial = partial;
        Ok(this)
    }

    pub fn write(&mut self, encoded: Encoded) -> Result<(), OutputError> {
        let destination = &self.destination;
        match (&mut self.writer, encoded) {
            (Writer::Csv(w), Encoded::Csv(bytes)) => w
                .write_all(&bytes)
                .map_err(|e| OutputError::new(destination, e)),
            (Writer::Parquet(w), Encoded::Parquet(batch)) => w
                .write(&batch)
                .map_err(|e| OutputError::new(destination, e)),
            _ => Err(OutputError::new(
                destination,
                "rows encoded for another format",
            )),
        }
    }

    /// Makes everything written so far durable and records it as the resume point.
    pub fn checkpoint<S: Serialize>(
        &mut self,
        fingerprint: &str,
        designs_done: u64,
        summary: &S,
    ) -> Result<(), OutputError> {
        let destination = self.destination.clone();
        let fail = |e: &dyn std::fmt::Display| OutputError::new(&destination, e.to_string());
        let (bytes, prefix_hash, footer_hex) = match &mut self.writer {
            Writer::Csv(w) => {
                w.flush().map_err(|e| fail(&e))?;
                let hashed = w.get_ref();
                hashed.file.sync_data().map_err(|e| fail(&e))?;
                let bytes = hashed.file.metadata().map_err(|e| fail(&e))?.len();
                (bytes, hashed.hasher.finish(), None)
            }
            Writer::Parquet(w) => {
                w.flush().map_err(|e| fail(&e))?;
                w.sync().map_err(|e| fail(&e))?;
                w.inner().file.sync_data().map_err(|e| fail(&e))?;
                let footer = footer(&self.schema, &self.columns, w.flushed_row_groups())
                    .map_err(|e| fail(&e))?;
                let hash = w.inner().hasher.finish();
                (w.bytes_written() as u64, hash, Some(hex(&footer)))
            }
        };
        let state = Checkpoint {
            fingerprint: fingerprint.to_string(),
            designs_done,
            bytes,
            prefix_hash: format!("{prefix_hash:016x}"),
            footer_hex,
            summary,
        };
        let text = serde_json::to_string(&state).map_err(|e| fail(&e))?;
        let mut staged = Staged::new(&self.checkpoint)?;
        staged
            .file()
            .write_all(text.as_bytes())
            .map_err(|e| staged.error(e))?;
        staged.commit()?;
        Ok(())
    }

    /// Closes the file and renames it over the destination; the checkpoint goes.
    pub fn finish(self) -> Result<PathBuf, OutputError> {
        let destination = self.destination;
        let fail = |e: &dyn std::fmt::Display| OutputError::new(&destination, e.to_string());
        let file = match self.writer {
            Writer::Csv(w) => w.into_inner().map_err(|e| fail(&e.error()))?.file,
            // Writes the footer, then hands back the file.
            Writer::Parquet(w) => w.into_inner().map_err(|e| fail(&e))?.file,
        };
        file.sync_all().map_err(|e| fail(&e))?;
        drop(file);
        fs::rename(&self.partial, &destination).map_err(|e| fail(&e))?;
        let _ = fs::remove_file(&self.checkpoint);
        Ok(destination)
    }

    pub fn format(&self) -> Format {
        self.format
    }
}

/// The footer that closes the row groups flushed so far into a valid Parquet file.
fn footer(
    schema: &SchemaRef,
    columns: &Columns,
    row_groups: &[parquet::file::metadata::RowGroupMetaData],
) -> Result<Vec<u8>, parquet::errors::ParquetError> {
    let descriptor = Arc::new(ArrowSchemaConverter::new().convert(schema)?);
    let rows = row_groups.iter().map(|g| g.num_rows()).sum();
    let created_by = parquet_format::properties(columns, &[])
        .created_by()
        .to_string();
    let file_metadata = FileMetaData::new(1, rows, Some(created_by), None, descriptor, None);
    let metadata = ParquetMetaData::new(file_metadata, row_groups.to_vec());
    let mut bytes = Vec::new();
    ParquetMetaDataWriter::new(&mut bytes, &metadata).finish()?;
    Ok(bytes)
}
