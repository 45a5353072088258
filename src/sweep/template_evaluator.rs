//! An elimination-template kernel (`TEMPLATE_KERNELS`) as a sweep evaluator: the selection's own
//! generated solver per design, and the numeric solver for a design the template cannot take (a
//! degenerate template, or a mount outside the mounting plane it assumes), as `solve` does. A
//! sweep's designs go to the batched kernel in blocks; each design's result is the scalar
//! kernel's, bit for bit, so the rows are those of one call per design. A row carries λ and the
//! solved values only, so a root is not put back into the design and judged on the assembled
//! model as `solve` does (that cost several times the kernel per root).

use std::ops::Range;

use crate::design::kernel::{self, KernelApplyError};
use crate::design::numeric::{Discarded, Selection};
use crate::design::parameters::{GammaDesign, Unknown};
use crate::kernels::{
    KernelError, MAX_SOLVED, TemplateBatchResult, TemplateInfo, TemplateSolution,
};
use crate::sweep::evaluator::{DesignEvaluator, Record, Root, Status, check_swept};
use crate::sweep::numeric_evaluator::{NumericEvaluator, NumericSetupError};
use crate::sweep::parameter::SweepParameter;
use crate::sweep::space::DesignSpace;
use crate::sweep::variation::Variation;

/// Designs per batched call: enough to fill the blocks, few enough to stay in the cache.
const DESIGNS_PER_CALL: usize = 64;

/// One design of a block on its way through the batched kernel.
enum Pending {
    /// The swept values do not make a design: its status.
    Refused(Status),
    /// The design has no inputs for the kernel: why.
    NoInputs(KernelApplyError),
    /// The design and its inputs, solved at this position of the batched call.
    Solved(Box<GammaDesign>, usize),
}

pub struct TemplateEvaluator {
    info: &'static TemplateInfo,
    /// The kernel's unknowns, in the order of its roots' values.
    selection: Selection,
    variation: Variation,
    /// Answers the designs the template refuses; also checks the selection as a sweep needs it
    /// (no solved parameter swept).
    fallback: NumericEvaluator,
}

impl TemplateEvaluator {
    pub fn new(
        info: &'static TemplateInfo,
        variation: &Variation,
    ) -> Result<Self, NumericSetupError> {
        let selection = kernel::template_selection_of(info);
        // Named as the solver the user chose, before its fallback would name itself.
        check_swept(
            &format!("kernel {}", info.name),
            &selection.solved,
            variation.swept(),
        )?;
        Ok(Self {
            info,
            selection: selection.clone(),
            variation: variation.clone(),
            fallback: NumericEvaluator::new(variation, selection)?,
        })
    }
}

impl DesignEvaluator for TemplateEvaluator {
    fn name(&self) -> &str {
        self.info.name
    }

    fn swept(&self) -> &[SweepParameter] {
        self.variation.swept()
    }

    fn solved(&self) -> &[Unknown] {
        self.fallback.solved()
    }

    fn evaluate(&self, swept_values: &[f64], out: &mut Vec<Root>) -> Status {
        out.clear();
        let design = match self.variation.design(swept_values) {
            Ok(design) => design,
            Err(status) => return status,
        };
        let answer = kernel::template_inputs_for(&design, self.info)
            .and_then(|inputs| self.roots_of(&design, (self.info.eval)(&inputs), out));
        self.status_of(swept_values, answer, out)
    }

    fn evaluate_designs(&self, space: &DesignSpace, designs: Range<u64>, record: &mut Record<'_>) {
        let (info, n_swept) = (self.info, self.swept().len());
        let mut swept = vec![0.0; n_swept * DESIGNS_PER_CALL];
        let mut columns = vec![Vec::with_capacity(DESIGNS_PER_CALL); info.inputs.len()];
        let mut results: Vec<TemplateBatchResult> = Vec::with_capacity(DESIGNS_PER_CALL);
        let mut pending = Vec::with_capacity(DESIGNS_PER_CALL);
        let mut roots = Vec::new();
        let mut first = designs.start;
        while first < designs.end {
            let last = designs.end.min(first + DESIGNS_PER_CALL as u64);
            pending.clear();
            columns.iter_mut().for_each(Vec::clear);
            let mut n_solved = 0;
            for (k, index) in (first..last).enumerate() {
                let values = &mut swept[k * n_swept..(k + 1) * n_swept];
                space.values(index, values);
                pending.push(match self.variation.design(values) {
                    Err(status) => Pending::Refused(status),
                    Ok(design) => match kernel::template_inputs_for(&design, info) {
                        Err(e) => Pending::NoInputs(e),
                        Ok(inputs) => {
                            for (column, v) in columns.iter_mut().zip(inputs) {
                                column.push(v);
                            }
                            n_solved += 1;
                            Pending::Solved(Box::new(design), n_solved - 1)
                        }
                    },
                });
            }
            let slices: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
            results.clear();
            results.resize(
                n_solved,
                Err(KernelError::InputLength {
                    expected: 0,
                    got: 0,
                }),
            );
            if let Err(e) = (info.eval_batch)(&slices, &mut results) {
                // The columns are the kernel's own shape: no design of this block has a result.
                results.iter_mut().for_each(|r| *r = Err(e));
            }
            for (k, (index, design)) in (first..last).zip(pending.drain(..)).enumerate() {
                let values = &swept[k * n_swept..(k + 1) * n_swept];
                roots.clear();
                let status = match design {
                    Pending::Refused(status) => status,
                    Pending::NoInputs(e) => self.status_of(values, Err(e), &mut roots),
                    Pending::Solved(design, at) => {
                        let answer = self.roots_of(&design, results[at], &mut roots);
                        self.status_of(values, answer, &mut roots)
                    }
                };
                record(index, values, status, &roots);
            }
            first = last;
        }
    }
}

impl TemplateEvaluator {
    /// The roots `kernel::template_roots` keeps from the kernel's answer `out`, written into
    /// `roots` as a row reads them (γ by the same division as the design's own placement),
    /// without the assembled-model check a row does not carry.
    fn roots_of(
        &self,
        design: &GammaDesign,
        out: Result<TemplateSolution, KernelError>,
        roots: &mut Vec<Root>,
    ) -> Result<Discarded, KernelApplyError> {
        let solved = &self.selection.solved;
        kernel::for_each_template_root(self.info, &self.selection, out, |lambda, values| {
            let mut gammas = [0.0; MAX_SOLVED];
            for ((gamma, p), r) in gammas.iter_mut().zip(solved).zip(values) {
                *gamma = r / design.metres_per_gamma(*p);
            }
            roots.push(Root {
                lambda_rad2_per_s2: lambda,
                solved: gammas,
            });
        })
    }

    /// The status of a design from the template's answer (its roots already in `out`), the
    /// numeric solver's where the template cannot answer it (as [`DesignEvaluator::evaluate`]
    /// reports them).
    fn status_of(
        &self,
        swept_values: &[f64],
        answer: Result<Discarded, KernelApplyError>,
        out: &mut Vec<Root>,
    ) -> Status {
        match answer {
            Ok(_) => Status::Roots,
            Err(KernelApplyError::NoPositiveRoot(_)) => Status::NoPositiveRoot,
            Err(KernelApplyError::NoMount(_)) => Status::NonPositiveStiffness,
            Err(KernelApplyError::ComplexRoots(_)) => Status::ComplexRoots,
            Err(_) => self.fallback.evaluate(swept_values, out),
        }
    }
}
