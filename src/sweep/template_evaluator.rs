//! An elimination-template kernel (`TEMPLATE_KERNELS`) as a sweep evaluator: the selection's own
//! generated solver per design, and the numeric solver for a design the template cannot take (a
//! degenerate template, or a mount outside the mounting plane it assumes), as `solve` does.

use crate::design::kernel::{self, KernelApplyError};
use crate::design::parameters::Unknown;
use crate::kernels::TemplateInfo;
use crate::sweep::evaluator::{DesignEvaluator, Root, Status, check_swept};
use crate::sweep::numeric_evaluator::{NumericEvaluator, NumericSetupError, root_of};
use crate::sweep::parameter::SweepParameter;
use crate::sweep::variation::Variation;

pub struct TemplateEvaluator {
    info: &'static TemplateInfo,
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
        match kernel::template_roots(&design, self.info) {
            Ok(roots) => {
                out.extend(roots.solutions.iter().map(root_of));
                Status::Roots
            }
            Err(KernelApplyError::NoPositiveRoot(_)) => Status::NoPositiveRoot,
            Err(KernelApplyError::NoMount(_)) => Status::NonPositiveStiffness,
            Err(KernelApplyError::ComplexRoots(_)) => Status::ComplexRoots,
            Err(_) => self.fallback.evaluate(swept_values, out),
        }
    }
}
