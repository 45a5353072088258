//! The record a finished sweep leaves beside its `--out` (`NAME.sweep.json`): which sweep the file
//! belongs to, which shard of it, how long the file is, and the sweep's summary (tallies and
//! `--top`). `rollaxis sweep merge` reads it to check that parts fit together and to merge their
//! summaries without reading the rows twice.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::output::atomic::{OutputError, Staged};
use crate::sweep::file::Format;
use crate::sweep::run::Summary;

/// Why a sweep file has no record that can be trusted.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    #[error(
        "{} has no readable sweep record {} ({source}): not a finished `rollaxis sweep --out` file",
        output.display(),
        record.display()
    )]
    Missing {
        output: PathBuf,
        record: PathBuf,
        source: std::io::Error,
    },
    #[error(
        "the sweep record {} of {} is unreadable: {source}",
        record.display(),
        output.display()
    )]
    Malformed {
        output: PathBuf,
        record: PathBuf,
        source: serde_json::Error,
    },
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PartRecord {
    /// Identifies the whole sweep (inputs, solver, sampling, bounds, score), the same for every
    /// shard of it.
    pub sweep: String,
    /// 1-based shard index and the number of shards.
    pub shard_index: u64,
    pub shard_count: u64,
    /// The design indices of this part, `designs_start..designs_end`, of `designs_total`.
    pub designs_start: u64,
    pub designs_end: u64,
    pub designs_total: u64,
    pub format: Format,
    /// Length of the finished file: a file replaced or cut since no longer matches.
    pub bytes: u64,
    pub solver: String,
    pub design: String,
    pub sampling: String,
    /// Column names of the swept and solved parameters, in file order.
    pub swept: Vec<String>,
    pub solved: Vec<String>,
    pub score: bool,
    pub summary: Summary,
}

/// Where the record of the sweep file `output` lives.
pub fn record_path(output: &Path) -> PathBuf {
    let mut name = output.as_os_str().to_os_string();
    name.push(".sweep.json");
    PathBuf::from(name)
}

impl PartRecord {
    /// Stages the record of `output` (committed with the file it describes).
    pub fn stage(&self, output: &Path) -> Result<Staged, OutputError> {
        let path = record_path(output);
        let text = serde_json::to_string_pretty(self).map_err(|e| OutputError::new(&path, e))?;
        let mut staged = Staged::new(&path)?;
        staged
            .file()
            .write_all(text.as_bytes())
            .map_err(|e| staged.error(e))?;
        Ok(staged)
    }

    /// The record of `output`, or why there is none that can be trusted.
    pub fn read(output: &Path) -> Result<Self, RecordError> {
        let record = record_path(output);
        let text = fs::read_to_string(&record).map_err(|source| RecordError::Missing {
            output: output.to_path_buf(),
            record: record.clone(),
            source,
        })?;
        serde_json::from_str(&text).map_err(|source| RecordError::Malformed {
            output: output.to_path_buf(),
            record,
            source,
        })
    }
}
