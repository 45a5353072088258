//! Sweep files joined end to end (`rollaxis sweep merge`): CSV line blocks or Parquet record
//! batches, one part after the other, so memory holds one block or batch whatever the size of
//! the parts. Each part must have the header or schema of the first and the row count its record
//! vouches for.

use std::fs::File;
use std::io::{self, BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};

use arrow_schema::ArrowError;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::errors::ParquetError;

use crate::sweep::file::parquet_writer::ColumnParallelWriter;
use crate::sweep::file::{Format, parquet_format};
use crate::sweep::provenance;
use crate::sweep::rows::Columns;

/// Rows per record batch read from a Parquet part.
const BATCH_ROWS: usize = 1 << 16;

/// A part to append: its file and the rows its record says it has.
pub struct Part<'a> {
    pub path: &'a Path,
    pub rows: u64,
}

/// Why the parts could not be joined: a part that cannot be read, or does not hold what its
/// record says, or the merged file that cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum ConcatError {
    #[error("cannot read {}: {source}", path.display())]
    Open { path: PathBuf, source: io::Error },
    #[error("reading {}: {source}", path.display())]
    Read { path: PathBuf, source: io::Error },
    #[error("reading {}: {source}", path.display())]
    ReadParquet { path: PathBuf, source: ParquetError },
    #[error("reading {}: {source}", path.display())]
    ReadBatch { path: PathBuf, source: ArrowError },
    #[error("{} has other columns than the first part", path.display())]
    OtherColumns { path: PathBuf },
    #[error("{} has other columns than its sweep record names", path.display())]
    NotRecordedColumns { path: PathBuf },
    #[error(
        "{} has {found} rows, its sweep record {recorded}: the file changed after its sweep finished",
        path.display()
    )]
    RowCount {
        path: PathBuf,
        found: u64,
        recorded: u64,
    },
    /// Writing the merged CSV file.
    #[error("{0}")]
    Write(#[from] io::Error),
    /// Writing the merged Parquet file.
    #[error("{0}")]
    WriteParquet(#[from] ParquetError),
}

/// Appends `parts` in order to `out` as one file of `format`; a Parquet file's metadata records
/// `command_line` (the merge's, as the caller quotes it) in place of the first part's.
pub fn concatenate(
    parts: &[Part<'_>],
    format: Format,
    columns: &Columns,
    command_line: &str,
    out: &mut File,
) -> Result<(), ConcatError> {
    match format {
        Format::Csv => csv(parts, out),
        Format::Parquet => parquet(parts, columns, command_line, out),
    }
}

fn open(part: &Part<'_>) -> Result<File, ConcatError> {
    File::open(part.path).map_err(|source| ConcatError::Open {
        path: part.path.to_path_buf(),
        source,
    })
}

fn count_mismatch(part: &Part<'_>, found: u64) -> ConcatError {
    ConcatError::RowCount {
        path: part.path.to_path_buf(),
        found,
        recorded: part.rows,
    }
}

fn csv(parts: &[Part<'_>], out: &mut File) -> Result<(), ConcatError> {
    let mut out = std::io::BufWriter::with_capacity(1 << 20, out);
    let mut first_header: Option<String> = None;
    let mut block = vec![0u8; 1 << 20];
    for part in parts {
        let mut reader = BufReader::with_capacity(1 << 20, open(part)?);
        let fail = |source| ConcatError::Read {
            path: part.path.to_path_buf(),
            source,
        };
        let mut header = String::new();
        reader.read_line(&mut header).map_err(fail)?;
        match &first_header {
            None => {
                out.write_all(header.as_bytes())?;
                first_header = Some(header);
            }
            Some(h) if *h == header => {}
            Some(_) => {
                return Err(ConcatError::OtherColumns {
                    path: part.path.to_path_buf(),
                });
            }
        }
        let mut lines = 0u64;
        loop {
            let n = reader.read(&mut block).map_err(fail)?;
            if n == 0 {
                break;
            }
            lines += block[..n].iter().filter(|&&b| b == b'\n').count() as u64;
            out.write_all(&block[..n])?;
        }
        if lines != part.rows {
            return Err(count_mismatch(part, lines));
        }
    }
    Ok(out.flush()?)
}

/// The first part's key-value metadata (the parts are shards of one sweep, so they agree but
/// for their command lines), with the command line of the merge.
fn merged_metadata(
    first: Option<&Part<'_>>,
    command_line: &str,
) -> Result<Vec<(String, String)>, ConcatError> {
    let Some(part) = first else {
        return Ok(Vec::new());
    };
    let builder = ParquetRecordBatchReaderBuilder::try_new(open(part)?).map_err(|source| {
        ConcatError::ReadParquet {
            path: part.path.to_path_buf(),
            source,
        }
    })?;
    Ok(builder
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .into_iter()
        .flatten()
        .map(|kv| match kv.key.as_str() {
            provenance::COMMAND_LINE_KEY => (kv.key.clone(), command_line.to_string()),
            _ => (kv.key.clone(), kv.value.clone().unwrap_or_default()),
        })
        .collect())
}

fn parquet(
    parts: &[Part<'_>],
    columns: &Columns,
    command_line: &str,
    out: &mut File,
) -> Result<(), ConcatError> {
    let schema = parquet_format::schema(columns);
    let metadata = merged_metadata(parts.first(), command_line)?;
    let mut writer = ColumnParallelWriter::try_new(
        out,
        schema.clone(),
        parquet_format::properties(columns, &metadata),
    )?;
    for part in parts {
        let path = || part.path.to_path_buf();
        let fail = |source| ConcatError::ReadParquet {
            path: path(),
            source,
        };
        let builder = ParquetRecordBatchReaderBuilder::try_new(open(part)?).map_err(fail)?;
        if builder.schema().fields() != schema.fields() {
            return Err(ConcatError::NotRecordedColumns { path: path() });
        }
        let reader = builder.with_batch_size(BATCH_ROWS).build().map_err(fail)?;
        let mut rows = 0u64;
        for batch in reader {
            let batch = batch.map_err(|source| ConcatError::ReadBatch {
                path: path(),
                source,
            })?;
            rows += batch.num_rows() as u64;
            writer.write(&batch)?;
        }
        if rows != part.rows {
            return Err(count_mismatch(part, rows));
        }
    }
    writer.into_inner()?;
    Ok(())
}
