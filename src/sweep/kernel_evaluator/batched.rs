//! The direct path through a batched kernel: designs are laid out as input columns (structure of
//! arrays) in blocks, and each block is solved by one call that runs several designs per SIMD
//! register. The generated batched kernels return the scalar kernel's results bit for bit, so a
//! sweep reports the same rows either way.

use std::ops::Range;

use super::{Direct, KernelEvaluator, MAX_INPUTS, push_positive_root, status_of_roots};
use crate::kernels::{BatchFn, BatchOutput, DesignStatus};
use crate::sweep::evaluator::{MAX_SOLVED, Record, Root, Status, evaluate_one_by_one};
use crate::sweep::space::{BlockScratch, DesignSpace};

/// Designs per kernel call: enough to amortise the call and fill every lane, small enough that
/// the columns of a block stay in the L1/L2 caches.
const BLOCK_DESIGNS: usize = 128;

/// The column buffers of one block, allocated once per range of designs.
struct Block {
    columns: Vec<f64>,
    /// The swept values as columns of the block's length.
    swept: Vec<f64>,
    applicable: [bool; BLOCK_DESIGNS],
    lambda: Vec<f64>,
    positions: Vec<f64>,
    status: [DesignStatus; BLOCK_DESIGNS],
}

impl KernelEvaluator {
    pub(super) fn evaluate_batched(
        &self,
        direct: &Direct,
        eval_batch: BatchFn,
        space: &DesignSpace,
        designs: Range<u64>,
        record: &mut Record<'_>,
    ) {
        let n_inputs = direct.template.len();
        let n_swept = self.variation.swept().len();
        let n_solved = self.solved.len();
        // The inputs that no swept value reaches keep the base design's value in every block.
        let mut columns = vec![0.0; n_inputs * BLOCK_DESIGNS];
        for (column, value) in columns
            .chunks_exact_mut(BLOCK_DESIGNS)
            .zip(&direct.template)
        {
            column.fill(*value);
        }
        let mut block = Block {
            columns,
            swept: vec![0.0; n_swept * BLOCK_DESIGNS],
            applicable: [false; BLOCK_DESIGNS],
            lambda: vec![0.0; 2 * BLOCK_DESIGNS],
            positions: vec![0.0; 2 * MAX_SOLVED * BLOCK_DESIGNS],
            status: [DesignStatus::default(); BLOCK_DESIGNS],
        };
        let mut values = vec![0.0; n_swept];
        let mut roots = Vec::new();
        let mut scratch = BlockScratch::default();
        let mut start = designs.start;
        while start < designs.end {
            let end = designs.end.min(start + BLOCK_DESIGNS as u64);
            let len = (end - start) as usize;
            let swept = &mut block.swept[..len * n_swept];
            space.values_block(start, swept, &mut scratch);
            // Swept values are columns too: a location's input is one scaled column.
            for &(i, input, scale) in &direct.locations {
                let column = &mut block.columns[input * BLOCK_DESIGNS..][..len];
                for (x, v) in column.iter_mut().zip(&swept[i * len..(i + 1) * len]) {
                    *x = scale * v;
                }
            }
            for d in 0..len {
                block.applicable[d] = direct.mounts.is_empty() || {
                    gather(swept, len, d, &mut values);
                    let columns = &mut block.columns;
                    direct.write_mounts(self.kernel, &values, |input, value| {
                        columns[input * BLOCK_DESIGNS + d] = value;
                    })
                };
            }
            let columns: [&[f64]; MAX_INPUTS] = std::array::from_fn(|i| {
                block
                    .columns
                    .get(i * BLOCK_DESIGNS..i * BLOCK_DESIGNS + len)
                    .unwrap_or_default()
            });
            let mut out = BatchOutput {
                lambda_rad2_per_s2: &mut block.lambda[..2 * len],
                positions_m: &mut block.positions[..2 * n_solved * len],
                status: &mut block.status[..len],
            };
            // The columns have the kernel's count and the block's length, the only two ways a
            // batched call fails; should it fail anyway, the scalar path gives the same rows.
            if eval_batch(&columns[..n_inputs], &mut out).is_err() {
                evaluate_one_by_one(self, space, start..end, record);
                start = end;
                continue;
            }
            // r → γ for every root slot of the block at once, a column per division.
            for (column, scale) in block.positions[..2 * n_solved * len]
                .chunks_exact_mut(len)
                .zip(direct.solved_scale_m.iter().cycle())
            {
                for r in column.iter_mut() {
                    *r /= scale;
                }
            }
            for d in 0..len {
                roots.clear();
                let status = if block.applicable[d] {
                    let gamma = &block.positions;
                    read_design(
                        block.status[d],
                        |r| block.lambda[r * len + d],
                        |r, j| gamma[(r * n_solved + j) * len + d],
                        n_solved,
                        &mut roots,
                    )
                } else {
                    Status::NotApplicable
                };
                gather(&block.swept[..len * n_swept], len, d, &mut values);
                record(start + d as u64, &values, status, &roots);
            }
            start = end;
        }
    }
}

/// The swept values of design `d` of a block held as columns of length `len`.
fn gather(columns: &[f64], len: usize, d: usize, values: &mut [f64]) {
    for (v, column) in values.iter_mut().zip(columns.chunks_exact(len)) {
        *v = column[d];
    }
}

/// One design of a batched call, read as `KernelEvaluator::solve` reads a scalar solution;
/// `gamma(r, j)` is solved γ j of root r.
fn read_design(
    status: DesignStatus,
    lambda: impl Fn(usize) -> f64,
    gamma: impl Fn(usize, usize) -> f64,
    n_solved: usize,
    out: &mut Vec<Root>,
) -> Status {
    if status.non_finite_input() || status.singular() {
        return Status::Singular;
    }
    if status.complex_roots() && status.n_roots() == 0 {
        return Status::ComplexRoots;
    }
    for r in 0..status.n_roots() {
        push_positive_root(lambda(r), (0..n_solved).map(|j| gamma(r, j)), out);
    }
    status_of_roots(out)
}
