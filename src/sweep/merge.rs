//! The shards of one sweep (`--shard k/n`, e.g. the tasks of a cluster job array) joined into the
//! file the unsharded sweep writes, with the whole sweep's tallies and `--top` list. Every part
//! is checked against its record before a byte is written: the same sweep, each shard once, every
//! shard there, each file as it was finished.

use std::path::{Path, PathBuf};

use crate::design::parameters::{Unknown, UnknownNameError};
use crate::output::atomic::{self, OutputError, Staged};
use crate::sweep::design_rows::Tally;
use crate::sweep::file::Format;
use crate::sweep::file::concat::{self, ConcatError, Part};
use crate::sweep::parameter::SweepParameterError;
use crate::sweep::part::{PartRecord, RecordError};
use crate::sweep::rows::Columns;
use crate::sweep::run::Summary;
use crate::sweep::top::{RankBy, TopK};

/// Why the parts do not make one sweep, or could not be joined, or the merged file not written.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    #[error("sweep merge: {0}")]
    Parts(#[from] PartsError),
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// A part that is not a finished shard of the sweep the first part belongs to.
#[derive(Debug, thiserror::Error)]
pub enum PartsError {
    #[error(
        "{} is incomplete: its sweep stopped before the end; finish it with \
         `rollaxis sweep … --out {} --resume`",
        path.display(),
        path.display()
    )]
    Incomplete { path: PathBuf },
    #[error("cannot read {}: {source}", path.display())]
    Unreadable {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{} is not a regular file", path.display())]
    NotAFile { path: PathBuf },
    #[error(transparent)]
    Record(#[from] RecordError),
    #[error(
        "{} has {bytes} bytes, its sweep record {recorded}: the file changed after its sweep \
         finished",
        path.display()
    )]
    Changed {
        path: PathBuf,
        bytes: u64,
        recorded: u64,
    },
    #[error(
        "{} is {difference} than {}: not a part of the same sweep",
        path.display(),
        first.display()
    )]
    OtherSweep {
        path: PathBuf,
        first: PathBuf,
        difference: Difference,
    },
    #[error("{} and {} are both shard {shard}/{shards}", a.display(), b.display())]
    SameShard {
        a: PathBuf,
        b: PathBuf,
        shard: u64,
        shards: u64,
    },
    #[error("{} {} missing", if missing.len() == 1 { "shard" } else { "shards" }, Missing(missing))]
    MissingShards { missing: Vec<String> },
    #[error(
        "{} holds designs {start}..{end}, expected to start at {expected}",
        path.display()
    )]
    Gap {
        path: PathBuf,
        start: u64,
        end: u64,
        expected: u64,
    },
    #[error("the parts hold {held} of {total} designs")]
    Short { held: u64, total: u64 },
    #[error("a sweep record names {0}")]
    SweptName(#[from] SweepParameterError),
    #[error("a sweep record names {0}")]
    SolvedName(#[from] UnknownNameError),
    #[error(transparent)]
    Concat(#[from] ConcatError),
}

/// "1/3 is" or "1/3, 2/3 are": the missing shards and the verb that agrees with them.
struct Missing<'a>(&'a [String]);

impl std::fmt::Display for Missing<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let verb = if self.0.len() == 1 { "is" } else { "are" };
        write!(f, "{} {verb}", self.0.join(", "))
    }
}

/// How a part differs from the first one.
#[derive(Debug)]
pub enum Difference {
    Sweep,
    ShardCount { shard: u64, shards: u64, first: u64 },
    Format,
    Top,
}

impl std::fmt::Display for Difference {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Difference::Sweep => f.write_str(
                "from another sweep (other design, solver, swept ranges, sampling, bounds or score)",
            ),
            Difference::ShardCount {
                shard,
                shards,
                first,
            } => write!(
                f,
                "shard {shard}/{shards}, of another number of shards ({first})"
            ),
            Difference::Format => f.write_str("in another format"),
            Difference::Top => f.write_str("of another --top or --by"),
        }
    }
}

/// The merged sweep: the first part's record (whose sweep it is), the number of parts and the
/// whole sweep's summary.
pub struct Merged {
    pub record: PartRecord,
    pub parts: usize,
    pub summary: Summary,
}

/// The record of a finished part, or why the path is not one.
fn read_part(path: &Path) -> Result<PartRecord, PartsError> {
    let partial = path
        .file_name()
        .map(|n| path.with_file_name(format!(".{}.partial.json", n.to_string_lossy())));
    match std::fs::metadata(path) {
        Err(_) if partial.as_deref().is_some_and(Path::exists) => Err(PartsError::Incomplete {
            path: path.to_path_buf(),
        }),
        Err(source) => Err(PartsError::Unreadable {
            path: path.to_path_buf(),
            source,
        }),
        Ok(m) if !m.is_file() => Err(PartsError::NotAFile {
            path: path.to_path_buf(),
        }),
        Ok(m) => {
            let record = PartRecord::read(path)?;
            if record.bytes != m.len() {
                return Err(PartsError::Changed {
                    path: path.to_path_buf(),
                    bytes: m.len(),
                    recorded: record.bytes,
                });
            }
            Ok(record)
        }
    }
}

fn top_setting(summary: &Summary) -> Option<(usize, RankBy)> {
    summary.top.as_ref().map(|t| (t.k, t.by))
}

/// Orders the parts by shard and checks that they are exactly the shards of one sweep.
fn check_parts(
    mut parts: Vec<(PathBuf, PartRecord)>,
) -> Result<Vec<(PathBuf, PartRecord)>, PartsError> {
    let (first_path, first) = parts[0].clone();
    for (path, r) in &parts[1..] {
        let differs = |difference| PartsError::OtherSweep {
            path: path.clone(),
            first: first_path.clone(),
            difference,
        };
        if r.sweep != first.sweep || r.designs_total != first.designs_total {
            return Err(differs(Difference::Sweep));
        }
        if r.shard_count != first.shard_count {
            return Err(differs(Difference::ShardCount {
                shard: r.shard_index,
                shards: r.shard_count,
                first: first.shard_count,
            }));
        }
        if r.format != first.format {
            return Err(differs(Difference::Format));
        }
        if top_setting(&r.summary) != top_setting(&first.summary) {
            return Err(differs(Difference::Top));
        }
    }
    parts.sort_by_key(|(_, r)| r.shard_index);
    for pair in parts.windows(2) {
        if pair[0].1.shard_index == pair[1].1.shard_index {
            return Err(PartsError::SameShard {
                a: pair[0].0.clone(),
                b: pair[1].0.clone(),
                shard: pair[0].1.shard_index,
                shards: first.shard_count,
            });
        }
    }
    let missing: Vec<String> = (1..=first.shard_count)
        .filter(|k| {
            parts
                .binary_search_by_key(k, |(_, r)| r.shard_index)
                .is_err()
        })
        .map(|k| format!("{k}/{}", first.shard_count))
        .collect();
    if !missing.is_empty() {
        return Err(PartsError::MissingShards { missing });
    }
    let mut next = 0;
    for (path, r) in &parts {
        if r.designs_start != next || r.designs_end < r.designs_start {
            return Err(PartsError::Gap {
                path: path.clone(),
                start: r.designs_start,
                end: r.designs_end,
                expected: next,
            });
        }
        next = r.designs_end;
    }
    if next != first.designs_total {
        return Err(PartsError::Short {
            held: next,
            total: first.designs_total,
        });
    }
    Ok(parts)
}

fn columns(record: &PartRecord) -> Result<Columns, PartsError> {
    Ok(Columns {
        swept: record
            .swept
            .iter()
            .map(|n| n.parse())
            .collect::<Result<_, _>>()?,
        solved: record
            .solved
            .iter()
            .map(|n| n.parse::<Unknown>())
            .collect::<Result<_, _>>()?,
        score: record.score,
    })
}

/// The destination must not be one of the parts, nor anything but a regular file.
fn check_out(
    out: &Path,
    parts: &[(PathBuf, PartRecord)],
    format: Format,
) -> Result<(), OutputError> {
    let wanted = Format::from_path(out)?;
    if wanted != format {
        return Err(OutputError::new(
            out,
            format!("the parts are {format:?} files; the merged file must be one too"),
        ));
    }
    if let Ok(m) = std::fs::symlink_metadata(out) {
        if !m.is_file() {
            return Err(OutputError::new(out, "it exists and is not a regular file"));
        }
        let same = |p: &Path| std::fs::canonicalize(p).ok() == std::fs::canonicalize(out).ok();
        if let Some((p, _)) = parts.iter().find(|(p, _)| same(p)) {
            return Err(OutputError::new(
                out,
                format!("it is the part {}; an input is never replaced", p.display()),
            ));
        }
    }
    Ok(())
}

/// Joins the finished shards `parts` (in any order; at least one) of one sweep into `out`, with
/// its record; a Parquet file's metadata records `command_line` (the merge's, as the caller
/// quotes it). Nothing is written unless every part checks out.
pub fn merge(parts: &[PathBuf], out: &Path, command_line: &str) -> Result<Merged, MergeError> {
    let parts = parts
        .iter()
        .map(|p| read_part(p).map(|r| (p.clone(), r)))
        .collect::<Result<Vec<_>, _>>()?;
    let parts = check_parts(parts)?;
    let first = parts[0].1.clone();
    check_out(out, &parts, first.format)?;
    let columns = columns(&first)?;

    let mut summary = Summary {
        tally: Tally::default(),
        top: top_setting(&first.summary).map(|(k, by)| TopK::new(k, by)),
    };
    for (_, r) in &parts {
        summary.tally.add(&r.summary.tally);
        if let (Some(all), Some(part)) = (summary.top.as_mut(), r.summary.top.clone()) {
            all.merge(part);
        }
    }
    let mut file = Staged::new(out)?;
    let inputs: Vec<Part<'_>> = parts
        .iter()
        .map(|(path, r)| Part {
            path,
            rows: r.summary.tally.rows,
        })
        .collect();
    concat::concatenate(&inputs, first.format, &columns, command_line, file.file())
        .map_err(PartsError::from)?;
    let bytes = std::fs::metadata(file.temp_path())
        .map_err(|e| file.error(e))?
        .len();
    let record = PartRecord {
        shard_index: 1,
        shard_count: 1,
        designs_start: 0,
        designs_end: first.designs_total,
        bytes,
        summary: summary.clone(),
        ..first.clone()
    };
    let record_file = record.stage(out)?;
    // The record first: a merged file is never left without the record that vouches for it.
    atomic::commit_all(vec![record_file, file])?;
    Ok(Merged {
        record: first,
        parts: parts.len(),
        summary,
    })
}
