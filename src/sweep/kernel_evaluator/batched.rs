//! Designs in blocks: laid out as input columns (structure of arrays), each block solved by one
//! call of a batched kernel that runs several designs per SIMD register, or, for a kernel without
//! a batched variant, by the scalar kernel lane by lane on the same columns. The generated
//! batched kernels return the scalar kernel's results bit for bit, so a sweep reports the same
//! rows either way, and what follows the kernel (feasibility, rows, `--top`) runs over the
//! block's columns for both. On the direct path the swept values are written into the columns in
//! place; on the full path each design's inputs (and r/γ of its solved locations) are looked up
//! as the scalar path looks them up (`KernelEvaluator::inputs`) and written into its lane.

use std::ops::Range;

use super::{Direct, KernelEvaluator, MAX_INPUTS};
use crate::kernels::{BatchFn, BatchOutput, DesignStatus};
use crate::sweep::evaluator::{
    MAX_SOLVED, ROOT_SLOTS, Record, RecordBlock, Root, SolvedBlock, Status,
};
use crate::sweep::space::{BlockScratch, DesignSpace};

/// Designs per kernel call: enough to amortise the call and fill every lane, small enough that
/// the columns of a block stay in the L1/L2 caches.
const BLOCK_DESIGNS: usize = 128;

/// The column buffers of one block, allocated once per range of designs.
struct Block {
    columns: Vec<f64>,
    /// The swept values as columns of the block's length.
    swept: Vec<f64>,
    /// The status of a design that has no kernel inputs (`None`: the kernel's result stands).
    preset: [Option<Status>; BLOCK_DESIGNS],
    /// r/γ of solved location j of design d at `scale_m[j * BLOCK_DESIGNS + d]`.
    scale_m: Vec<f64>,
    lambda: Vec<f64>,
    positions: Vec<f64>,
    kernel_status: [DesignStatus; BLOCK_DESIGNS],
    status: [Status; BLOCK_DESIGNS],
    roots: [u8; BLOCK_DESIGNS],
}

impl KernelEvaluator {
    /// Every design of `designs` in blocks, one [`SolvedBlock`] per block, each solved by one
    /// call of `eval_batch` (should that call fail, by the scalar kernel on each lane); `direct`
    /// is the direct path, `None` the full one.
    pub(super) fn evaluate_blocks_of(
        &self,
        direct: Option<&Direct>,
        eval_batch: BatchFn,
        space: &DesignSpace,
        designs: Range<u64>,
        record: &mut RecordBlock<'_>,
    ) {
        let n_inputs = self.kernel.inputs.len();
        let n_swept = self.variation.swept().len();
        let n_solved = self.solved.len();
        let mut block = Block {
            columns: vec![0.0; n_inputs * BLOCK_DESIGNS],
            swept: vec![0.0; n_swept * BLOCK_DESIGNS],
            preset: [None; BLOCK_DESIGNS],
            scale_m: vec![0.0; n_solved * BLOCK_DESIGNS],
            lambda: vec![0.0; ROOT_SLOTS * BLOCK_DESIGNS],
            positions: vec![0.0; ROOT_SLOTS * MAX_SOLVED * BLOCK_DESIGNS],
            kernel_status: [DesignStatus::default(); BLOCK_DESIGNS],
            status: [Status::Roots; BLOCK_DESIGNS],
            roots: [0; BLOCK_DESIGNS],
        };
        if let Some(direct) = direct {
            // The inputs that no swept value reaches keep the base design's value in every
            // block, and so do the scales.
            for (column, value) in block
                .columns
                .chunks_exact_mut(BLOCK_DESIGNS)
                .zip(&direct.template)
            {
                column.fill(*value);
            }
            for (column, scale) in block
                .scale_m
                .chunks_exact_mut(BLOCK_DESIGNS)
                .zip(&direct.solved_scale_m)
            {
                column.fill(*scale);
            }
        }
        let mut values = vec![0.0; n_swept];
        let mut scratch = BlockScratch::default();
        let mut start = designs.start;
        while start < designs.end {
            let end = designs.end.min(start + BLOCK_DESIGNS as u64);
            let len = (end - start) as usize;
            space.values_block(start, &mut block.swept[..len * n_swept], &mut scratch);
            match direct {
                Some(direct) => block.write_direct(direct, len, &mut values),
                None => block.write_full(self, len, &mut values),
            }
            // The columns have the kernel's count and the block's length, the only two ways a
            // batched call fails; should it fail anyway, the scalar kernel fills the block.
            if !block.solve_batched(eval_batch, n_inputs, len, n_solved) {
                block.solve_lanes(self, n_inputs, len, n_solved);
            }
            record(&SolvedBlock {
                first: start,
                len,
                swept: &block.swept[..len * n_swept],
                status: &block.status[..len],
                roots: &block.roots[..len],
                lambda: &block.lambda[..ROOT_SLOTS * len],
                gamma: &block.positions[..ROOT_SLOTS * n_solved * len],
                solved: n_solved,
            });
            start = end;
        }
    }

    /// [`crate::sweep::evaluator::DesignEvaluator::evaluate_designs`] through [`KernelEvaluator::evaluate_blocks_of`].
    pub(super) fn evaluate_designs_in_blocks(
        &self,
        direct: Option<&Direct>,
        eval_batch: BatchFn,
        space: &DesignSpace,
        designs: Range<u64>,
        record: &mut Record<'_>,
    ) {
        let mut values = vec![0.0; self.variation.swept().len()];
        let mut roots = Vec::new();
        self.evaluate_blocks_of(direct, eval_batch, space, designs, &mut |block| {
            for d in 0..block.len {
                let status = block.design(d, &mut values, &mut roots);
                record(block.first + d as u64, &values, status, &roots);
            }
        });
    }
}

impl Block {
    /// The block through one call of the batched kernel; `false` (nothing solved) when the call
    /// fails.
    fn solve_batched(
        &mut self,
        eval_batch: BatchFn,
        n_inputs: usize,
        len: usize,
        n_solved: usize,
    ) -> bool {
        let columns: [&[f64]; MAX_INPUTS] = std::array::from_fn(|i| {
            self.columns
                .get(i * BLOCK_DESIGNS..i * BLOCK_DESIGNS + len)
                .unwrap_or_default()
        });
        let mut out = BatchOutput {
            lambda_rad2_per_s2: &mut self.lambda[..ROOT_SLOTS * len],
            positions_m: &mut self.positions[..ROOT_SLOTS * n_solved * len],
            status: &mut self.kernel_status[..len],
        };
        if eval_batch(&columns[..n_inputs], &mut out).is_err() {
            return false;
        }
        self.read_roots(len, n_solved);
        true
    }

    /// Direct path: a location's input is one scaled swept column; a swept mount's K_mi
    /// entries are written design by design (and the mounting plane checked).
    fn write_direct(&mut self, direct: &Direct, len: usize, values: &mut [f64]) {
        let swept = &self.swept[..len * values.len()];
        for &(i, input, scale) in &direct.locations {
            let column = &mut self.columns[input * BLOCK_DESIGNS..][..len];
            for (x, v) in column.iter_mut().zip(&swept[i * len..(i + 1) * len]) {
                *x = scale * v;
            }
        }
        for d in 0..len {
            let applicable = direct.mounts.is_empty() || {
                for (v, column) in values.iter_mut().zip(swept.chunks_exact(len)) {
                    *v = column[d];
                }
                let columns = &mut self.columns;
                direct.write_mounts(values, |input, value| {
                    columns[input * BLOCK_DESIGNS + d] = value;
                })
            };
            self.preset[d] = (!applicable).then_some(Status::NotApplicable);
        }
    }

    /// Full path: each design built from its values and its inputs looked up, into its lane. A
    /// design without inputs keeps the previous lane contents (finite inputs of another design)
    /// and its status.
    fn write_full(&mut self, evaluator: &KernelEvaluator, len: usize, values: &mut [f64]) {
        let mut inputs = [0.0; MAX_INPUTS];
        let mut scale_m = [0.0; MAX_SOLVED];
        for d in 0..len {
            for (v, column) in values.iter_mut().zip(self.swept.chunks_exact(len)) {
                *v = column[d];
            }
            self.preset[d] = match evaluator.inputs(values, &mut inputs, &mut scale_m) {
                Ok(n) => {
                    for (column, x) in self
                        .columns
                        .chunks_exact_mut(BLOCK_DESIGNS)
                        .zip(&inputs[..n])
                    {
                        column[d] = *x;
                    }
                    for (column, s) in self.scale_m.chunks_exact_mut(BLOCK_DESIGNS).zip(&scale_m) {
                        column[d] = *s;
                    }
                    None
                }
                Err(status) => Some(status),
            };
        }
    }

    /// The kernel's results read as `KernelEvaluator::solve` reads a scalar solution: r → γ
    /// (a column per division), the status of each design and its roots with λ > 0 moved to the
    /// first slots.
    fn read_roots(&mut self, len: usize, n_solved: usize) {
        let scales = self.scale_m.chunks_exact(BLOCK_DESIGNS).take(n_solved);
        for (column, scale) in self.positions[..ROOT_SLOTS * n_solved * len]
            .chunks_exact_mut(len)
            .zip(scales.cycle())
        {
            for (r, s) in column.iter_mut().zip(scale) {
                *r /= s;
            }
        }
        for d in 0..len {
            let status = self.kernel_status[d];
            let (status, kept) = if let Some(preset) = self.preset[d] {
                (preset, 0)
            } else if status.non_finite_input() || status.singular() {
                (Status::Singular, 0)
            } else if status.complex_roots() && status.n_roots() == 0 {
                (Status::ComplexRoots, 0)
            } else {
                let mut kept = 0;
                for r in 0..status.n_roots().min(ROOT_SLOTS) {
                    if self.lambda[r * len + d] > 0.0 {
                        if kept != r {
                            self.move_root(len, n_solved, d, r, kept);
                        }
                        kept += 1;
                    }
                }
                let status = if kept == 0 {
                    Status::NoPositiveRoot
                } else {
                    Status::Roots
                };
                (status, kept)
            };
            self.status[d] = status;
            self.roots[d] = kept as u8;
        }
    }

    /// Root slot `from` of design `d` into slot `to`.
    fn move_root(&mut self, len: usize, n_solved: usize, d: usize, from: usize, to: usize) {
        self.lambda[to * len + d] = self.lambda[from * len + d];
        for j in 0..n_solved {
            self.positions[(to * n_solved + j) * len + d] =
                self.positions[(from * n_solved + j) * len + d];
        }
    }

    /// The block from the scalar kernel, lane by lane: each design's inputs and r/γ read from
    /// its lane of the columns, solved as [`crate::sweep::evaluator::DesignEvaluator::evaluate`] solves them, its roots
    /// written into the slots that [`Block::read_roots`] fills from a batched call.
    fn solve_lanes(
        &mut self,
        evaluator: &KernelEvaluator,
        n_inputs: usize,
        len: usize,
        n_solved: usize,
    ) {
        let mut inputs = [0.0; MAX_INPUTS];
        let mut scale_m = [0.0; MAX_SOLVED];
        let mut roots: Vec<Root> = Vec::with_capacity(ROOT_SLOTS);
        for d in 0..len {
            if let Some(preset) = self.preset[d] {
                self.status[d] = preset;
                self.roots[d] = 0;
                continue;
            }
            for (x, column) in inputs
                .iter_mut()
                .zip(self.columns.chunks_exact(BLOCK_DESIGNS))
            {
                *x = column[d];
            }
            for (s, column) in scale_m
                .iter_mut()
                .zip(self.scale_m.chunks_exact(BLOCK_DESIGNS))
            {
                *s = column[d];
            }
            roots.clear();
            self.status[d] = evaluator.solve(&inputs[..n_inputs], &scale_m[..n_solved], &mut roots);
            // The closed-form kernels' quadratic in λ: as many roots as slots.
            let kept = roots.len().min(ROOT_SLOTS);
            for (r, root) in roots[..kept].iter().enumerate() {
                self.lambda[r * len + d] = root.lambda_rad2_per_s2;
                for j in 0..n_solved {
                    self.positions[(r * n_solved + j) * len + d] = root.solved[j];
                }
            }
            self.roots[d] = kept as u8;
        }
    }
}
