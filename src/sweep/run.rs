//! The sweep driver: designs in fixed-size chunks, chunks in parallel (rayon) in batches, each
//! batch written in design order while the next is computed. Chunk boundaries depend only on the
//! design indices, never on the thread count, so the output is the same on any machine; memory
//! holds two batches, whatever the number of designs.

use std::io::IsTerminal;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use arrow_schema::ArrowError;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::output::atomic::OutputError;
use crate::sweep::design_rows::{BlockRows, RowMaker, Sinks, Tally};
use crate::sweep::evaluator::DesignEvaluator;
use crate::sweep::file::{Encoded, Encoder, SweepFile};
use crate::sweep::rows::{Columns, RowBuffer};
use crate::sweep::space::DesignSpace;
use crate::sweep::top::{RankBy, TopK};

/// Designs per chunk: large enough to amortise the scheduling, small enough to balance two cores
/// and to keep a batch of rows in a few megabytes.
pub const CHUNK_DESIGNS: u64 = 4096;

/// Chunks per thread in one batch (between two writes).
const CHUNKS_PER_THREAD: u64 = 4;

/// Checkpoints cost a sync of the partial file: at most one per interval (and one when a time
/// limit stops the sweep). A resumed sweep repeats at most this much work.
const CHECKPOINT_INTERVAL: Duration = Duration::from_secs(2);

/// The running result of a sweep; a checkpoint saves it so that a resumed sweep reports the
/// same as an uninterrupted one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub tally: Tally,
    pub top: Option<TopK>,
}

pub struct OutputPlan<'a> {
    pub destination: &'a Path,
    pub encoder: Encoder,
    pub resume: bool,
    /// Discard the checkpoint of an interrupted run instead of refusing to start.
    pub restart: bool,
    /// Identifies the sweep in its checkpoints.
    pub fingerprint: String,
}

pub struct Options {
    pub top: Option<(usize, RankBy)>,
    pub progress: bool,
    /// Stop at the first checkpoint after this long, leaving a partial file to `--resume`.
    pub time_limit: Option<Duration>,
}

#[derive(Debug, Clone)]
pub struct Outcome {
    pub summary: Summary,
    /// Designs of the shard done (by this run and any it resumed).
    pub designs_done: u64,
    pub designs_total: u64,
    /// Designs computed by this run.
    pub designs_this_run: u64,
    pub elapsed: Duration,
    pub written: Option<PathBuf>,
    /// The partial file left for `--resume` when the time limit stopped the sweep.
    pub resumable: bool,
}

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error("encoding rows for {path}: {source}")]
    Encode { path: PathBuf, source: ArrowError },
}

/// What one design costs, measured on a few before a sweep starts.
#[derive(Debug, Clone, Copy)]
pub struct Calibration {
    /// Wall time on one thread.
    pub seconds_per_design: f64,
    pub bytes_per_design: f64,
}

pub struct Sweep<'a> {
    pub evaluator: &'a dyn DesignEvaluator,
    pub rows: &'a RowMaker,
    pub space: &'a DesignSpace,
    /// The designs of this shard.
    pub range: Range<u64>,
}

pub(crate) struct ChunkOut {
    pub(crate) encoded: Option<Encoded>,
    pub(crate) top: Option<TopK>,
    tally: Tally,
}

impl Sweep<'_> {
    pub fn columns(&self) -> Columns {
        Columns {
            swept: self.evaluator.swept().to_vec(),
            solved: self.evaluator.solved().to_vec(),
            score: self.rows.scores(),
        }
    }

    pub(crate) fn chunk(
        &self,
        designs: Range<u64>,
        encoder: Option<&Encoder>,
        top: Option<&TopK>,
    ) -> Result<ChunkOut, ArrowError> {
        let columns = self.columns();
        // Two roots per design at most for the closed-form kernels: no regrowth of the columns.
        let capacity = 2 * (designs.end - designs.start) as usize;
        let mut rows = encoder.map(|_| RowBuffer::with_capacity(&columns, capacity));
        let mut top = top.cloned();
        let mut tally = Tally::default();
        let mut scratch = BlockRows::default();
        let blocks = self.rows.takes_blocks()
            && self
                .evaluator
                .evaluate_blocks(self.space, designs.clone(), &mut |block| {
                    let mut sinks = Sinks {
                        rows: rows.as_mut(),
                        top: top.as_mut(),
                        tally: &mut tally,
                    };
                    self.rows.record_block(block, &mut scratch, &mut sinks);
                });
        if !blocks {
            self.evaluator.evaluate_designs(
                self.space,
                designs,
                &mut |index, swept, status, roots| {
                    let mut sinks = Sinks {
                        rows: rows.as_mut(),
                        top: top.as_mut(),
                        tally: &mut tally,
                    };
                    self.rows.record(index, swept, status, roots, &mut sinks);
                },
            );
        }
        let encoded = match (encoder, rows) {
            (Some(e), Some(r)) => Some(e.encode(r)?),
            _ => None,
        };
        Ok(ChunkOut {
            encoded,
            top,
            tally,
        })
    }

    /// Times the first `designs` of the shard (rows encoded, nothing written) to estimate the
    /// whole run before it starts.
    pub fn calibrate(
        &self,
        encoder: Option<&Encoder>,
        designs: u64,
    ) -> Result<Calibration, ArrowError> {
        let designs = designs.clamp(1, (self.range.end - self.range.start).max(1));
        let start = Instant::now();
        let end = (self.range.start + designs).min(self.range.end);
        let out = self.chunk(self.range.start..end, encoder, None)?;
        let bytes = match out.encoded {
            Some(Encoded::Csv(b)) => b.len(),
            // In memory, uncompressed: an upper bound of the Parquet pages.
            Some(Encoded::Parquet(batch)) => batch.get_array_memory_size(),
            None => 0,
        };
        let per_design = designs as f64;
        Ok(Calibration {
            seconds_per_design: start.elapsed().as_secs_f64() / per_design,
            bytes_per_design: bytes as f64 / per_design,
        })
    }

    pub fn run(
        &self,
        options: &Options,
        output: Option<OutputPlan<'_>>,
    ) -> Result<Outcome, RunError> {
        let start = Instant::now();
        let mut summary = Summary {
            tally: Tally::default(),
            top: options.top.map(|(k, by)| TopK::new(k, by)),
        };
        let mut next = self.range.start;
        let mut file = None;
        if let Some(plan) = &output {
            file = Some(if plan.resume {
                let (f, checkpoint) = SweepFile::resume::<Summary>(
                    plan.destination,
                    &plan.encoder,
                    &plan.fingerprint,
                )?;
                summary = checkpoint.summary;
                next = self.range.start + checkpoint.designs_done;
                f
            } else {
                SweepFile::create(plan.destination, &plan.encoder, plan.restart)?
            });
        }
        let resumed_at = next;
        let total = self.range.end - self.range.start;
        let progress = progress_bar(options.progress, total, next - self.range.start);
        let threads = rayon::current_num_threads() as u64;
        let batch_designs = CHUNK_DESIGNS * CHUNKS_PER_THREAD * threads;
        let encoder = output.as_ref().map(|p| &p.encoder);
        let mut last_checkpoint = Instant::now();
        let interrupted = interruption_flag();
        let destination = || {
            output
                .as_ref()
                .map(|p| p.destination.to_path_buf())
                .unwrap_or_default()
        };
        // Batch k is computed while batch k − 1 is written (its zstd pages are the costly part
        // of a Parquet sweep): the writing worker joins the computation when it is done.
        // `written` is where the file, the summary and a checkpoint stand.
        let mut written = next;
        let mut pending: Option<(u64, Vec<Result<ChunkOut, ArrowError>>)> = None;
        let mut stop = false;
        loop {
            // Checked before each batch but the first, as an unpipelined sweep checks after it.
            stop = stop
                || (next > resumed_at
                    && next < self.range.end
                    && (options
                        .time_limit
                        .is_some_and(|limit| start.elapsed() >= limit)
                        || interrupted.load(Ordering::Relaxed)));
            let batch = (!stop && next < self.range.end)
                .then(|| next..next.saturating_add(batch_designs).min(self.range.end));
            if batch.is_none() && pending.is_none() {
                break;
            }
            // Roots that cannot enter the list as it stands are turned away in the chunks.
            let so_far = summary.top.as_ref().map(TopK::for_part_of);
            let (absorbed, computed) = rayon::join(
                || -> Result<Option<u64>, RunError> {
                    let Some((end, outs)) = pending.take() else {
                        return Ok(None);
                    };
                    for out in outs {
                        let out = out.map_err(|source| RunError::Encode {
                            path: destination(),
                            source,
                        })?;
                        summary.tally.add(&out.tally);
                        if let (Some(all), Some(part)) = (summary.top.as_mut(), out.top) {
                            all.merge(part);
                        }
                        if let (Some(f), Some(encoded)) = (file.as_mut(), out.encoded) {
                            f.write(encoded)?;
                        }
                    }
                    Ok(Some(end))
                },
                || {
                    batch.clone().map(|b| {
                        let chunks: Vec<Range<u64>> = b
                            .clone()
                            .step_by(CHUNK_DESIGNS as usize)
                            .map(|s| s..(s + CHUNK_DESIGNS).min(b.end))
                            .collect();
                        let outs: Vec<Result<ChunkOut, ArrowError>> = chunks
                            .into_par_iter()
                            .map(|c| self.chunk(c, encoder, so_far.as_ref()))
                            .collect();
                        (b.end, outs)
                    })
                },
            );
            if let Some(end) = computed.as_ref().map(|c| c.0) {
                next = end;
            }
            pending = computed;
            let Some(end) = absorbed? else {
                continue;
            };
            written = end;
            // A stop still writes the batch computed meanwhile, then checkpoints there.
            let last = stop && pending.is_none();
            if let (Some(f), Some(plan)) = (file.as_mut(), &output)
                && (last || last_checkpoint.elapsed() >= CHECKPOINT_INTERVAL)
                && written < self.range.end
            {
                f.checkpoint(&plan.fingerprint, written - self.range.start, &summary)?;
                last_checkpoint = Instant::now();
            }
            progress.set_position(written - self.range.start);
        }
        let stopped_early = written < self.range.end;
        let next = written;
        progress.finish_and_clear();
        let written = match file {
            Some(f) if !stopped_early => Some(f.finish()?),
            _ => None,
        };
        Ok(Outcome {
            summary,
            designs_done: next - self.range.start,
            designs_total: total,
            designs_this_run: next - resumed_at,
            elapsed: start.elapsed(),
            written,
            resumable: stopped_early && output.is_some(),
        })
    }
}

/// A rate for the bar: three significant digits are all a fluctuating rate has.
pub fn three_significant(x: f64) -> String {
    if !x.is_finite() || x <= 0.0 {
        return "0".to_string();
    }
    let exponent = x.log10().floor() as i32;
    let unit = 10f64.powi(exponent - 2);
    let rounded = (x / unit).round() * unit;
    let decimals = usize::try_from(2 - exponent).unwrap_or(0);
    format!("{rounded:.decimals$}")
}

/// Set by SIGINT or SIGTERM: the sweep stops after its current batch with a final checkpoint
/// (as `--time-limit` does) instead of dying mid-batch. A second signal still kills at once.
fn interruption_flag() -> Arc<AtomicBool> {
    let flag = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        // Without the handler (it cannot be installed) a signal kills the run as before, and
        // the last regular checkpoint is what --resume finds.
        let _ = signal_hook::flag::register_conditional_shutdown(signal, 1, flag.clone());
        let _ = signal_hook::flag::register(signal, flag.clone());
    }
    flag
}

/// A bar with rate and ETA on a terminal; nothing when stderr is a pipe or a file.
fn progress_bar(wanted: bool, total: u64, done: u64) -> ProgressBar {
    if !wanted || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {human_pos}/{human_len} designs  {rate}  ETA {eta}")
    {
        bar.set_style(style.with_key(
            "rate",
            |state: &ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = write!(w, "{} designs/s", three_significant(state.per_sec()));
            },
        ));
    }
    bar.set_position(done);
    bar
}

#[cfg(test)]
mod tests {
    #[test]
    fn rates_keep_three_significant_digits() {
        assert_eq!(super::three_significant(123_456.7), "123000");
        assert_eq!(super::three_significant(0.012345), "0.0123");
        assert_eq!(super::three_significant(9.876), "9.88");
    }
}
