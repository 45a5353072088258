//! One entry point for a design selection: the closed-form kernel when one was generated for it
//! and the design meets its assumptions, the numeric solver otherwise — and with `cross_check`,
//! both, so that every kernel answer shown to a user has been confirmed by the model.

use crate::design::kernel::{self, KernelApplyError};
use crate::design::null_space;
use crate::design::numeric::{self, Discarded, NumericError, Roots, Selection, Solution};
use crate::design::parameters::{GammaDesign, MountSet};
use crate::kernels::{KernelInfo, TemplateInfo};

/// Which path produced the solutions.
#[derive(Debug, Clone, Copy)]
pub enum Backend {
    Kernel(&'static KernelInfo),
    /// An elimination-template kernel (selections with finitely many roots, no closed form).
    Template(&'static TemplateInfo),
    Numeric,
}

impl Backend {
    pub fn name(&self) -> &'static str {
        match self {
            Backend::Kernel(k) => k.name,
            Backend::Template(k) => k.name,
            Backend::Numeric => "numeric",
        }
    }
}

#[derive(Debug, Clone)]
pub struct Solved {
    pub backend: Backend,
    /// Ascending in λ.
    pub solutions: Vec<Solution>,
    /// Roots the backend found but returns no design for.
    pub discarded: Discarded,
    /// With a kernel and `cross_check`: the largest relative difference in λ and γ between the
    /// kernel's roots and the numeric solver's.
    pub cross_check: Option<f64>,
    /// Why the kernel path was not taken, when a kernel exists for the selection.
    pub kernel_skipped: Option<KernelApplyError>,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    #[error(transparent)]
    Kernel(#[from] KernelApplyError),
    #[error(transparent)]
    Numeric(#[from] NumericError),
    #[error(
        "the kernel and the numeric solver disagree (kernel λ {kernel:?}, numeric λ {numeric:?}): \
         please report this design"
    )]
    Disagreement { kernel: Vec<f64>, numeric: Vec<f64> },
    #[error(
        "{kernel}, but the numeric solver solves this design ({roots} root(s)): solve the \
         selection without naming the kernel"
    )]
    KernelSingular {
        kernel: KernelApplyError,
        roots: usize,
    },
}

fn mount_count(design: &GammaDesign, selection: &Selection) -> usize {
    let set = match selection.condition {
        numeric::Condition::Frame(_) => MountSet::Frame,
        _ => MountSet::Powertrain,
    };
    design.gammas(set).len()
}

/// Largest relative difference between matched roots, or `None` when the root sets differ.
fn difference(a: &[Solution], b: &[Solution]) -> Option<f64> {
    if a.len() != b.len() {
        return None;
    }
    let mut worst = 0.0f64;
    for (x, y) in a.iter().zip(b) {
        worst = worst.max((x.lambda - y.lambda).abs() / y.lambda.abs());
        let scale = y.solved.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        for (p, q) in x.solved.iter().zip(&y.solved) {
            worst = worst.max((p - q).abs() / scale);
        }
    }
    Some(worst)
}

/// The largest difference between a kernel's roots and the numeric solver's, which must agree
/// to 1e-9.
fn agreement(
    design: &GammaDesign,
    selection: &Selection,
    solutions: &[Solution],
) -> Result<f64, SolveError> {
    let numeric = numeric::solve(design, selection)?;
    match difference(solutions, &numeric) {
        Some(d) if d <= 1e-9 => Ok(d),
        _ => Err(SolveError::Disagreement {
            kernel: solutions.iter().map(|s| s.lambda).collect(),
            numeric: numeric.iter().map(|s| s.lambda).collect(),
        }),
    }
}

/// Solves `selection` on `design`, kernel first.
pub fn solve(
    design: &GammaDesign,
    selection: &Selection,
    cross_check: bool,
) -> Result<Solved, SolveError> {
    let n_mounts = mount_count(design, selection);
    let Some(info) = kernel::find_for(selection, n_mounts) else {
        if let Some(template) = kernel::find_template_for(selection, n_mounts) {
            let kernel_order = kernel::template_selection_of(template);
            return solve_with_template(design, template, cross_check)
                .map(|s| in_order_of(s, &kernel_order, selection))
                .or_else(|e| match e {
                    SolveError::Kernel(
                        reason @ (KernelApplyError::NotMountingPlane { .. }
                        | KernelApplyError::TemplateSingular(_)),
                    ) => Ok(numeric_only(
                        numeric::roots(design, selection)?,
                        Some(reason),
                    )),
                    other => Err(other),
                });
        }
        return Ok(numeric_only(numeric::roots(design, selection)?, None));
    };
    let kernel_order = kernel::selection_of(info);
    solve_with(design, info, cross_check)
        .map(|s| in_order_of(s, &kernel_order, selection))
        .or_else(|e| match e {
            SolveError::Kernel(
                reason @ (KernelApplyError::NotMountingPlane { .. }
                | KernelApplyError::PowertrainColumnRow1 { .. }
                | KernelApplyError::PrintedFrame { .. }),
            )
            | SolveError::KernelSingular { kernel: reason, .. } => Ok(numeric_only(
                numeric::roots(design, selection)?,
                Some(reason),
            )),
            other => Err(other),
        })
}

/// A kernel reports the solved values in its own order; the caller's selection may name the
/// same unknowns in another.
fn in_order_of(mut solved: Solved, kernel_order: &Selection, selection: &Selection) -> Solved {
    let at: Vec<usize> = selection
        .solved
        .iter()
        .map(|u| {
            kernel_order
                .solved
                .iter()
                .position(|k| k == u)
                .expect("a matching kernel solves the same unknowns")
        })
        .collect();
    let permute = |v: &[f64]| -> Vec<f64> { at.iter().map(|&i| v[i]).collect() };
    for s in &mut solved.solutions {
        s.solved = permute(&s.solved);
        if !s.null_space.is_empty() {
            let rows: Vec<Vec<f64>> = s.null_space.iter().map(|r| permute(r)).collect();
            s.null_space = null_space::canonical(&rows);
        }
    }
    solved
}

/// Solves `selection` with the numeric solver alone, whether or not a kernel was generated for it
/// (`solve --numeric`, the cross-check of a kernel from the outside).
pub fn solve_numeric(design: &GammaDesign, selection: &Selection) -> Result<Solved, SolveError> {
    Ok(numeric_only(numeric::roots(design, selection)?, None))
}

/// A kernel's "singular" says only that its own elimination broke down; the numeric solver says
/// why (the undetermined combination of solved γ), or finds that the design is solvable after all.
fn diagnose_singular(
    design: &GammaDesign,
    info: &'static KernelInfo,
    kernel: KernelApplyError,
) -> SolveError {
    match numeric::solve(design, &kernel::selection_of(info)) {
        Ok(roots) => SolveError::KernelSingular {
            kernel,
            roots: roots.len(),
        },
        Err(e) => SolveError::Numeric(e),
    }
}

/// Solves with the named kernel; with `cross_check` the numeric solver must agree to 1e-9.
pub fn solve_with(
    design: &GammaDesign,
    info: &'static KernelInfo,
    cross_check: bool,
) -> Result<Solved, SolveError> {
    let Roots {
        solutions,
        discarded,
    } = kernel::roots(design, info).map_err(|e| match e {
        KernelApplyError::Singular(_) => diagnose_singular(design, info, e),
        other => SolveError::Kernel(other),
    })?;
    let cross_check = if cross_check {
        Some(agreement(design, &kernel::selection_of(info), &solutions)?)
    } else {
        None
    };
    Ok(Solved {
        backend: Backend::Kernel(info),
        solutions,
        discarded,
        cross_check,
        kernel_skipped: None,
    })
}

/// Solves with the template kernel `info`; with `cross_check` the numeric solver must find the
/// same roots to 1e-9.
pub fn solve_with_template(
    design: &GammaDesign,
    info: &'static TemplateInfo,
    cross_check: bool,
) -> Result<Solved, SolveError> {
    let Roots {
        solutions,
        discarded,
    } = kernel::template_roots(design, info)?;
    let cross_check = if cross_check {
        Some(agreement(
            design,
            &kernel::template_selection_of(info),
            &solutions,
        )?)
    } else {
        None
    };
    Ok(Solved {
        backend: Backend::Template(info),
        solutions,
        discarded,
        cross_check,
        kernel_skipped: None,
    })
}

fn numeric_only(roots: Roots, kernel_skipped: Option<KernelApplyError>) -> Solved {
    Solved {
        backend: Backend::Numeric,
        solutions: roots.solutions,
        discarded: roots.discarded,
        cross_check: None,
        kernel_skipped,
    }
}

/// Another member of the least-squares family ([`numeric::solve_family`]). The kernels give the
/// minimum-norm member only, so the numeric solver answers, λ solved again for the member.
pub fn solve_family(
    design: &GammaDesign,
    selection: &Selection,
    coefficients: &[f64],
) -> Result<Solved, SolveError> {
    Ok(numeric_only(
        numeric::family_roots(design, selection, coefficients)?,
        None,
    ))
}
