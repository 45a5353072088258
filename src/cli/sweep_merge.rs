//! `rollaxis sweep merge PART… --out FILE`: the shards of one sweep (`--shard k/n`, e.g. the
//! tasks of a cluster job array) joined into the file the unsharded sweep writes, with the whole
//! sweep's tallies and `--top` list. Every part is checked against its record before a byte is
//! written: the same sweep, each shard once, every shard there, each file as it was finished.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::{Args, Subcommand};
use serde::Serialize;

use rollaxis::design::parameters::Unknown;
use rollaxis::output::atomic::{self, OutputError, Staged};
use rollaxis::sweep::design_rows::Tally;
use rollaxis::sweep::file::Format;
use rollaxis::sweep::file::concat::{self as sweep_concat, Part};
use rollaxis::sweep::part::PartRecord;
use rollaxis::sweep::provenance;
use rollaxis::sweep::rows::Columns;
use rollaxis::sweep::run::Summary;
use rollaxis::sweep::top::{RankBy, TopK};

use super::CliError;
use super::sweep::{SweepArgs, TopRow, by_status, render_counts, render_top, top_rows};

/// `rollaxis sweep`: a sweep, or `merge` of the parts of one.
#[derive(Debug, Args)]
pub struct SweepCommand {
    #[command(subcommand)]
    pub action: Option<SweepAction>,
    #[command(flatten)]
    pub sweep: SweepArgs,
}

#[derive(Debug, Subcommand)]
pub enum SweepAction {
    /// Join the shards of one sweep (each written by `rollaxis sweep --shard k/n --out PART`)
    /// into the file the unsharded sweep writes, with its tallies and --top list.
    Merge(MergeArgs),
}

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The parts, in any order: every shard k/n of one sweep, each once.
    #[arg(required = true, value_name = "PART")]
    pub parts: Vec<PathBuf>,
    /// The merged file, of the parts' format (.csv or .parquet).
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
}

#[derive(Debug, Serialize)]
pub struct MergeReport {
    pub solver: String,
    pub design: String,
    pub sampling: String,
    pub parts: u64,
    pub designs: u64,
    pub rows: u64,
    pub roots: u64,
    pub feasible_roots: u64,
    pub designs_by_status: BTreeMap<&'static str, u64>,
    pub top_by: Option<RankBy>,
    pub top: Option<Vec<TopRow>>,
    pub written: PathBuf,
    pub elapsed_s: f64,
}

fn refuse(reason: impl ToString) -> CliError {
    CliError::SweepMerge {
        reason: reason.to_string(),
    }
}

/// The record of a finished part, or why the path is not one.
fn read_part(path: &Path) -> Result<PartRecord, CliError> {
    let partial = path
        .file_name()
        .map(|n| path.with_file_name(format!(".{}.partial.json", n.to_string_lossy())));
    match std::fs::metadata(path) {
        Err(_) if partial.as_deref().is_some_and(Path::exists) => Err(refuse(format!(
            "{} is incomplete: its sweep stopped before the end; finish it with \
             `rollaxis sweep … --out {} --resume`",
            path.display(),
            path.display()
        ))),
        Err(e) => Err(refuse(format!("cannot read {}: {e}", path.display()))),
        Ok(m) if !m.is_file() => Err(refuse(format!("{} is not a regular file", path.display()))),
        Ok(m) => {
            let record = PartRecord::read(path).map_err(refuse)?;
            if record.bytes != m.len() {
                return Err(refuse(format!(
                    "{} has {} bytes, its sweep record {}: the file changed after its sweep \
                     finished",
                    path.display(),
                    m.len(),
                    record.bytes
                )));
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
) -> Result<Vec<(PathBuf, PartRecord)>, CliError> {
    let (first_path, first) = parts[0].clone();
    for (path, r) in &parts[1..] {
        let differs = |what: &str| {
            refuse(format!(
                "{} is {what} than {}: not a part of the same sweep",
                path.display(),
                first_path.display()
            ))
        };
        if r.sweep != first.sweep || r.designs_total != first.designs_total {
            return Err(differs(
                "from another sweep (other design, solver, swept ranges, sampling, bounds or score)",
            ));
        }
        if r.shard_count != first.shard_count {
            return Err(differs(&format!(
                "shard {}/{}, of another number of shards ({})",
                r.shard_index, r.shard_count, first.shard_count
            )));
        }
        if r.format != first.format {
            return Err(differs("in another format"));
        }
        if top_setting(&r.summary) != top_setting(&first.summary) {
            return Err(differs("of another --top or --by"));
        }
    }
    parts.sort_by_key(|(_, r)| r.shard_index);
    for pair in parts.windows(2) {
        if pair[0].1.shard_index == pair[1].1.shard_index {
            return Err(refuse(format!(
                "{} and {} are both shard {}/{}",
                pair[0].0.display(),
                pair[1].0.display(),
                pair[0].1.shard_index,
                first.shard_count
            )));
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
        let (noun, verb) = if missing.len() == 1 {
            ("shard", "is")
        } else {
            ("shards", "are")
        };
        return Err(refuse(format!(
            "{noun} {} {verb} missing",
            missing.join(", ")
        )));
    }
    let mut next = 0;
    for (path, r) in &parts {
        if r.designs_start != next || r.designs_end < r.designs_start {
            return Err(refuse(format!(
                "{} holds designs {}..{}, expected to start at {next}",
                path.display(),
                r.designs_start,
                r.designs_end
            )));
        }
        next = r.designs_end;
    }
    if next != first.designs_total {
        return Err(refuse(format!(
            "the parts hold {next} of {} designs",
            first.designs_total
        )));
    }
    Ok(parts)
}

fn columns(record: &PartRecord) -> Result<Columns, CliError> {
    let bad = |e: &dyn std::fmt::Display| refuse(format!("a sweep record names {e}"));
    Ok(Columns {
        swept: record
            .swept
            .iter()
            .map(|n| n.parse().map_err(|e| bad(&e)))
            .collect::<Result<_, _>>()?,
        solved: record
            .solved
            .iter()
            .map(|n| n.parse::<Unknown>().map_err(|e| bad(&e)))
            .collect::<Result<_, _>>()?,
        score: record.score,
    })
}

/// The destination must not be one of the parts, nor anything but a regular file.
fn check_out(out: &Path, parts: &[(PathBuf, PartRecord)], format: Format) -> Result<(), CliError> {
    let wanted = Format::from_path(out)?;
    if wanted != format {
        return Err(OutputError::new(
            out,
            format!("the parts are {format:?} files; the merged file must be one too"),
        )
        .into());
    }
    if let Ok(m) = std::fs::symlink_metadata(out) {
        if !m.is_file() {
            return Err(OutputError::new(out, "it exists and is not a regular file").into());
        }
        let same = |p: &Path| std::fs::canonicalize(p).ok() == std::fs::canonicalize(out).ok();
        if let Some((p, _)) = parts.iter().find(|(p, _)| same(p)) {
            return Err(OutputError::new(
                out,
                format!("it is the part {}; an input is never replaced", p.display()),
            )
            .into());
        }
    }
    Ok(())
}

pub fn merge(args: &MergeArgs, design: Option<&Path>) -> Result<MergeReport, CliError> {
    let start = Instant::now();
    if design.is_some() {
        return Err(CliError::Flag {
            flag: "--design",
            reason: "sweep merge takes the design from its parts; leave out --design".into(),
        });
    }
    let parts = args
        .parts
        .iter()
        .map(|p| read_part(p).map(|r| (p.clone(), r)))
        .collect::<Result<Vec<_>, _>>()?;
    let parts = check_parts(parts)?;
    let first = parts[0].1.clone();
    check_out(&args.out, &parts, first.format)?;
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
    let mut file = Staged::new(&args.out)?;
    let inputs: Vec<Part<'_>> = parts
        .iter()
        .map(|(path, r)| Part {
            path,
            rows: r.summary.tally.rows,
        })
        .collect();
    let command_line = provenance::command_line(std::env::args());
    sweep_concat::concatenate(&inputs, first.format, &columns, &command_line, file.file())
        .map_err(refuse)?;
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
    let record_file = record.stage(&args.out)?;
    // The record first: a merged file is never left without the record that vouches for it.
    atomic::commit_all(vec![record_file, file])?;
    let tally = &summary.tally;
    Ok(MergeReport {
        solver: first.solver,
        design: first.design,
        sampling: first.sampling,
        parts: parts.len() as u64,
        designs: first.designs_total,
        rows: tally.rows,
        roots: tally.roots,
        feasible_roots: tally.feasible_roots,
        designs_by_status: by_status(tally),
        top_by: summary.top.as_ref().map(|t| t.by),
        top: summary
            .top
            .as_ref()
            .map(|t| top_rows(t, &first.swept, &first.solved)),
        written: args.out.clone(),
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}

pub fn render(r: &MergeReport) -> String {
    let mut text = format!(
        "Merged {} parts of the sweep of {} with {} ({}): {} designs\n",
        r.parts, r.design, r.solver, r.sampling, r.designs
    );
    text += &render_counts(r.rows, r.roots, r.feasible_roots, &r.designs_by_status);
    if let (Some(top), Some(by)) = (&r.top, r.top_by) {
        text += &render_top(top, by);
    }
    text += &format!("wrote {} in {:.3} s\n", r.written.display(), r.elapsed_s);
    text
}
