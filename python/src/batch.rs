//! A batched kernel over many designs, written straight into the caller's output arrays.
//!
//! Why chunks: the kernel's output layout puts root r of design d at `[r * n + d]`, so one call
//! over 10⁶ designs writes ten rows of megabytes at once, beside the 20-odd input columns it
//! reads. A chunk of designs reads its slice of each input column in place, writes into a
//! cache-resident buffer in the kernel's layout, and copies each output row to its place in the
//! caller's arrays. Chunks are independent, so they also run on every core (rayon); the thread
//! that computes a chunk is the first to touch its share of new output pages.

use rayon::prelude::*;
use rollaxis::kernels::{BatchFn, BatchOutput, DesignStatus, KernelError};

/// Designs per kernel call: a chunk's outputs (84 bytes a design) and its input slices fit in L2.
const CHUNK_DESIGNS: usize = 2048;

/// The output rows of n designs, in the layout of the Python result: `lambda` (2 rows of n),
/// `positions` (2 · solved rows of n), then one entry per design for the roots and the flags
/// (bytes: numpy's bool is one byte, and only 0 or 1 is written).
pub struct Rows<'a> {
    pub lambda: &'a mut [f64],
    pub positions: &'a mut [f64],
    pub n_roots: &'a mut [u8],
    pub complex_roots: &'a mut [u8],
    pub singular: &'a mut [u8],
    pub non_finite_input: &'a mut [u8],
}

/// One chunk's share of every output row.
struct ChunkRows<'a> {
    first: usize,
    rows: Vec<&'a mut [f64]>,
    n_roots: &'a mut [u8],
    complex_roots: &'a mut [u8],
    singular: &'a mut [u8],
    non_finite_input: &'a mut [u8],
}

/// A chunk's cache-resident outputs, in the kernel's layout, reused from chunk to chunk on one
/// thread.
#[derive(Default)]
struct Scratch {
    lambda: Vec<f64>,
    positions: Vec<f64>,
    status: Vec<DesignStatus>,
}

/// Splits every output row of `n` designs into chunks of [`CHUNK_DESIGNS`].
fn chunk_rows(rows: Rows<'_>, n: usize) -> Vec<ChunkRows<'_>> {
    let mut per_row: Vec<std::slice::ChunksMut<'_, f64>> = rows
        .lambda
        .chunks_mut(n.max(1))
        .chain(rows.positions.chunks_mut(n.max(1)))
        .map(|row| row.chunks_mut(CHUNK_DESIGNS))
        .collect();
    rows.n_roots
        .chunks_mut(CHUNK_DESIGNS)
        .zip(rows.complex_roots.chunks_mut(CHUNK_DESIGNS))
        .zip(rows.singular.chunks_mut(CHUNK_DESIGNS))
        .zip(rows.non_finite_input.chunks_mut(CHUNK_DESIGNS))
        .enumerate()
        .map(
            |(c, (((n_roots, complex_roots), singular), non_finite_input))| ChunkRows {
                first: c * CHUNK_DESIGNS,
                rows: per_row
                    .iter_mut()
                    .map(|r| r.next().unwrap_or_default())
                    .collect(),
                n_roots,
                complex_roots,
                singular,
                non_finite_input,
            },
        )
        .collect()
}

fn run_chunk(
    batch: BatchFn,
    columns: &[&[f64]],
    chunk: ChunkRows<'_>,
    scratch: &mut Scratch,
) -> Result<(), KernelError> {
    let m = chunk.n_roots.len();
    let range = chunk.first..chunk.first + m;
    let rows = chunk.rows.len();
    scratch.lambda.resize(2 * m, 0.0);
    scratch.positions.resize((rows - 2) * m, 0.0);
    scratch.status.resize(m, DesignStatus::default());
    let inputs: Vec<&[f64]> = columns.iter().map(|c| &c[range.clone()]).collect();
    batch(
        &inputs,
        &mut BatchOutput {
            lambda_rad2_per_s2: &mut scratch.lambda,
            positions_m: &mut scratch.positions,
            status: &mut scratch.status,
        },
    )?;
    let results = scratch.lambda.chunks(m).chain(scratch.positions.chunks(m));
    for (row, result) in chunk.rows.into_iter().zip(results) {
        row.copy_from_slice(result);
    }
    for (d, s) in scratch.status.iter().enumerate() {
        chunk.n_roots[d] = s.n_roots() as u8;
        chunk.complex_roots[d] = s.complex_roots().into();
        chunk.singular[d] = s.singular().into();
        chunk.non_finite_input[d] = s.non_finite_input().into();
    }
    Ok(())
}

/// Runs `batch` on `n` designs (`columns`, one per kernel input, each of length n) into `rows`,
/// chunk by chunk on every core. Every entry of `rows` is written.
pub fn run(
    batch: BatchFn,
    columns: &[&[f64]],
    n: usize,
    rows: Rows<'_>,
) -> Result<(), KernelError> {
    chunk_rows(rows, n)
        .into_par_iter()
        .try_for_each_init(Scratch::default, |scratch, chunk| {
            run_chunk(batch, columns, chunk, scratch)
        })
}
