//! The numeric solver (`design::numeric::solve`) as a sweep evaluator: slow, general, and the
//! independent reference that the kernels are measured and checked against.

use crate::design::numeric::{self, NumericError, Selection, Solution};
use crate::design::parameters::Unknown;
use crate::sweep::evaluator::{
    DesignEvaluator, MAX_SOLVED, Root, Status, SweptSolved, check_swept,
};
use crate::sweep::parameter::SweepParameter;
use crate::sweep::variation::Variation;

pub struct NumericEvaluator {
    variation: Variation,
    selection: Selection,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NumericSetupError {
    #[error(transparent)]
    Setup(#[from] SweptSolved),
    #[error("the selection solves {0} parameters; sweeps support at most {MAX_SOLVED}")]
    TooManySolved(usize),
    #[error("the selection solves `{0}` twice")]
    Repeated(Unknown),
}

impl NumericEvaluator {
    pub fn new(variation: &Variation, selection: Selection) -> Result<Self, NumericSetupError> {
        if selection.solved.len() > MAX_SOLVED {
            return Err(NumericSetupError::TooManySolved(selection.solved.len()));
        }
        let solved = &selection.solved;
        if let Some(i) = (1..solved.len()).find(|&i| solved[..i].contains(&solved[i])) {
            return Err(NumericSetupError::Repeated(solved[i]));
        }
        check_swept("the numeric solver", solved, variation.swept())?;
        Ok(Self {
            variation: variation.clone(),
            selection,
        })
    }
}

/// A solver's solution as a sweep row's root (its solved values in the selection's order).
pub(crate) fn root_of(s: &Solution) -> Root {
    let mut solved_values = [0.0; MAX_SOLVED];
    solved_values[..s.solved.len()].copy_from_slice(&s.solved);
    Root {
        lambda_rad2_per_s2: s.lambda,
        solved: solved_values,
    }
}

impl DesignEvaluator for NumericEvaluator {
    fn name(&self) -> &str {
        "numeric"
    }

    fn swept(&self) -> &[SweepParameter] {
        self.variation.swept()
    }

    fn solved(&self) -> &[Unknown] {
        &self.selection.solved
    }

    fn evaluate(&self, swept_values: &[f64], out: &mut Vec<Root>) -> Status {
        out.clear();
        let design = match self.variation.design(swept_values) {
            Ok(design) => design,
            Err(status) => return status,
        };
        match numeric::solve(&design, &self.selection) {
            Ok(solutions) => {
                // The solver reports only converged roots with λ > 0, ascending in λ.
                out.extend(solutions.iter().map(root_of));
                Status::Roots
            }
            // The more specific reason first: roll modes exist, but none on buildable mounts.
            Err(NumericError::NoRealRoot { no_mount, .. }) if no_mount > 0 => {
                Status::NonPositiveStiffness
            }
            Err(NumericError::NoRealRoot { non_positive, .. }) if non_positive > 0 => {
                Status::NoPositiveRoot
            }
            Err(NumericError::NoRealRoot { complex, .. }) if complex > 0 => Status::ComplexRoots,
            Err(NumericError::Singular { .. }) => Status::Singular,
            Err(NumericError::Overdetermined { .. }) => Status::Overdetermined,
            Err(NumericError::Underdetermined { .. }) => Status::Underdetermined,
            // Roots the model did not confirm; and selection errors (unknown or repeated names),
            // which `new` and the plan's check on the base design have ruled out.
            Err(_) => Status::NoConvergence,
        }
    }
}
