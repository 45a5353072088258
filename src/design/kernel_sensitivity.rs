//! Sensitivities of a root found by a generated kernel, from the kernel's own equations: the
//! generated linearisation (`EQUATION_JACOBIANS`: the kernel's entry code in forward mode) gives
//! ∂F/∂(u, λ) and ∂F/∂p at the root for every kernel input p, and the chain rule carries ∂F/∂p
//! to the design's parameters q through the map design → kernel inputs (Γ_TRA-frame stiffness
//! entries, locations, inertia entries, …):
//!
//!   ∂F/∂q = Σ_k ∂F/∂p_k ∂p_k/∂q + Σ_j ∂F/∂r_j γ_j ∂s_j/∂q,
//!
//! with r_j = s_j γ_j the solved locations in metres (Eq. 25). ∂p/∂q is a central difference of
//! that map, exact where the map is polynomial of degree ≤ 2 in q (locations, stiffnesses,
//! r_g1,g2) and Richardson-extrapolated where it goes through sines, cosines and Γ_TRA (angles,
//! inertia entries), as on the model path. The same [`LinearisedRoot`] then solves for
//! ∂(γ, λ)/∂q, its rows equilibrated (a kernel's rows have different units). This path never touches the assembled model's residual; the model path
//! (`sensitivity::at_root`) never touches the kernel: two independent paths to one derivative.

use std::cell::Cell;

use nalgebra::{DMatrix, DVector};

use crate::assembly::locate;
use crate::design::kernel::{condition_of, selection_for};
use crate::design::kernel_input::KernelPlan;
use crate::design::numeric::Selection;
use crate::design::parameters::{GammaDesign, Unknown};
use crate::design::perturb;
use crate::design::sensitivity::{
    LinearisedRoot, ParameterSensitivity, RootSensitivity, SensitivityError, as_parameter,
    difference, method_for, sorted,
};
use crate::kernels::{
    JacobianInfo, KERNELS, KernelInfo, KernelInput, Problem, TEMPLATE_KERNELS, TemplateInfo,
    find_jacobian,
};
use crate::sweep::parameter::SweepParameter;

/// A generated kernel's equations: what the kernel path needs of a kernel.
#[derive(Debug, Clone, Copy)]
pub struct KernelEquations {
    pub name: &'static str,
    pub problem: Problem,
    pub inputs: &'static [&'static str],
    /// What each input is, in the order of `inputs`.
    pub input_kinds: &'static [KernelInput],
    pub solved: &'static [&'static str],
    pub jacobian: &'static JacobianInfo,
}

impl KernelEquations {
    /// The linearisation of closed-form or least-squares kernel `info`; `None` when it has none.
    pub fn of_kernel(info: &'static KernelInfo) -> Option<Self> {
        Self::new(
            info.name,
            info.problem,
            info.inputs,
            info.input_kinds,
            info.solved,
        )
    }

    /// The linearisation of template kernel `info`; `None` when it has none.
    pub fn of_template(info: &'static TemplateInfo) -> Option<Self> {
        Self::new(
            info.name,
            info.problem,
            info.inputs,
            info.input_kinds,
            info.solved,
        )
    }

    fn new(
        name: &'static str,
        problem: Problem,
        inputs: &'static [&'static str],
        input_kinds: &'static [KernelInput],
        solved: &'static [&'static str],
    ) -> Option<Self> {
        find_jacobian(name).map(|jacobian| Self {
            name,
            problem,
            inputs,
            input_kinds,
            solved,
            jacobian,
        })
    }

    /// The linearisation of the shipped closed-form, least-squares or template kernel `name`
    /// (e.g. a sweep evaluator's kernel); `None` for any other name ("numeric").
    pub fn named(name: &str) -> Option<Self> {
        if let Some(k) = KERNELS.iter().find(|k| k.name == name) {
            return Self::of_kernel(k);
        }
        Self::of_template(TEMPLATE_KERNELS.iter().find(|k| k.name == name)?)
    }
}

fn kernel_error(kernel: &KernelEquations, reason: impl ToString) -> SensitivityError {
    SensitivityError::Kernel {
        kernel: kernel.name,
        reason: reason.to_string(),
    }
}

/// The kernel inputs of `design`, then the metres per unit γ of the solved values (1 for a
/// stiffness): everything of a design the kernel's equations depend on at fixed γ.
fn kernel_point(
    plan: &KernelPlan,
    solved: &[Unknown],
    design: &GammaDesign,
) -> Result<DVector<f64>, usize> {
    let a = locate(&design.system());
    let mut v = plan.values(design, &a)?;
    v.extend(solved.iter().map(|u| design.metres_per_gamma(*u)));
    Ok(DVector::from_vec(v))
}

/// The sensitivities of the root (`design` with the solved values in place, `lambda`) of
/// `selection`, found by `kernel`, with respect to `parameters`, on the kernel's own
/// equations.
pub fn at_root(
    design: &GammaDesign,
    selection: &Selection,
    lambda: f64,
    parameters: &[SweepParameter],
    kernel: &KernelEquations,
) -> Result<RootSensitivity, SensitivityError> {
    let plan = KernelPlan::new(kernel.input_kinds, kernel.problem);
    // The kernel's unknowns in its own order; the report's are the selection's.
    let unknowns = selection_for(kernel.problem, kernel.solved).solved;
    let order: Vec<usize> = selection
        .solved
        .iter()
        .map(|u| unknowns.iter().position(|k| k == u))
        .collect::<Option<_>>()
        .ok_or_else(|| kernel_error(kernel, "the kernel solves other values"))?;
    let n = unknowns.len();
    let n_inputs = kernel.inputs.len();
    let point = kernel_point(&plan, &unknowns, design)
        .map_err(|i| kernel_error(kernel, format!("no value for input `{}`", kernel.inputs[i])))?;
    let gammas: Vec<f64> = unknowns
        .iter()
        .map(|u| {
            design
                .get(*u)
                .ok_or(SensitivityError::UnknownParameter(as_parameter(*u)))
        })
        .collect::<Result<_, _>>()?;
    let solved: Vec<f64> = (0..n).map(|j| gammas[j] * point[n_inputs + j]).collect();
    let f = (kernel.jacobian.jacobian)(&point.as_slice()[..n_inputs], &solved, lambda)
        .map_err(|e| kernel_error(kernel, e))?;
    // Columns in γ (∂F/∂γ_j = s_j ∂F/∂r_j) and λ, scaled as on the model path.
    let mut jacobian = DMatrix::<f64>::zeros(f.rows, n + 1);
    let mut scale = DVector::<f64>::zeros(n + 1);
    for j in 0..n {
        scale[j] = match unknowns[j] {
            Unknown::Location(_) => gammas[j].abs().max(1.0),
            Unknown::Stiffness(_) => gammas[j].abs(),
        };
        for i in 0..f.rows {
            jacobian[(i, j)] = f.d_unknown(i, j) * point[n_inputs + j] * scale[j];
        }
    }
    scale[n] = lambda.abs();
    for i in 0..f.rows {
        jacobian[(i, n)] = f.d_unknown(i, n) * scale[n];
    }
    let root = LinearisedRoot::equilibrated(condition_of(kernel.problem), jacobian, scale)?;
    let mut out = Vec::with_capacity(parameters.len());
    for p in parameters {
        let value = perturb::get(design, *p).ok_or(SensitivityError::UnknownParameter(*p))?;
        let method = method_for(*p);
        // Perturbing a value never removes a mount, so the map reads every perturbed design;
        // should it not, the input it missed is reported rather than differenced.
        let missed = Cell::new(None);
        let at = |v: f64| {
            let mut d = design.clone();
            perturb::set(&mut d, *p, v);
            kernel_point(&plan, &unknowns, &d).unwrap_or_else(|i| {
                missed.set(Some(i));
                point.clone()
            })
        };
        let h = perturb::step(design, *p, value);
        let d_point = difference(&at, value, h, method);
        if let Some(i) = missed.get() {
            return Err(kernel_error(
                kernel,
                format!("no value for input `{}` when `{p}` moves", kernel.inputs[i]),
            ));
        }
        let column = DVector::from_iterator(
            f.rows,
            (0..f.rows).map(|i| {
                let through_inputs: f64 = (0..n_inputs).map(|k| f.d_input(i, k) * d_point[k]).sum();
                let through_scales: f64 = (0..n)
                    .map(|j| f.d_unknown(i, j) * gammas[j] * d_point[n_inputs + j])
                    .sum();
                through_inputs + through_scales
            }),
        );
        let x = root.derivative(&column);
        out.push(ParameterSensitivity {
            parameter: *p,
            value,
            method,
            d_lambda: x[n],
            d_solved: order.iter().map(|&j| x[j]).collect(),
        });
    }
    Ok(RootSensitivity {
        lambda,
        condition_number: root.condition_number,
        parameters: sorted(lambda, out),
    })
}
