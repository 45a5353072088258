//! `rollaxis sweep merge`: the shards of one sweep joined into one file (`sweep::merge`), with
//! the whole sweep's tallies and `--top` list, reported.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;

use crate::sweep::merge::{self, Merged};
use crate::sweep::top::RankBy;

use super::ReportError;
use super::sweep_run::{TopRow, by_status, render_counts, render_top, top_rows};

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

/// Merges the finished shards `parts` of one sweep into `out` (`sweep::merge`) and reports the
/// whole sweep; `design` must be absent (the parts bring theirs), `command_line` is the merge's,
/// for the merged file's provenance.
pub fn run(
    parts: &[PathBuf],
    out: &Path,
    command_line: &str,
    design: Option<&Path>,
) -> Result<MergeReport, ReportError> {
    let start = Instant::now();
    if design.is_some() {
        return Err(ReportError::Flag {
            flag: "--design",
            reason: "sweep merge takes the design from its parts; leave out --design".into(),
        });
    }
    let Merged {
        record,
        parts,
        summary,
    } = merge::merge(parts, out, command_line)?;
    let tally = &summary.tally;
    Ok(MergeReport {
        solver: record.solver,
        design: record.design,
        sampling: record.sampling,
        parts: parts as u64,
        designs: record.designs_total,
        rows: tally.rows,
        roots: tally.roots,
        feasible_roots: tally.feasible_roots,
        designs_by_status: by_status(tally),
        top_by: summary.top.as_ref().map(|t| t.by),
        top: summary
            .top
            .as_ref()
            .map(|t| top_rows(t, &record.swept, &record.solved)),
        written: out.to_path_buf(),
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
