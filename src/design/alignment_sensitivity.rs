//! Sensitivities of a TRA alignment (Section 6.1, Eqs. 30a–c = B7–B9): how far τ and the solved
//! frame inertia entries u move when a fixed inertia entry p of either body moves. A solution
//! solves F(u; p) = ρ'_n1,g1 det M'_g1 − τ ρ'_n1,g2 det M'_g2 = 0, three equations in three
//! unknowns, so
//!
//!   ∂u/∂p = −(∂F/∂u)⁻¹ ∂F/∂p,
//!
//! with ∂F/∂u and ∂F/∂p from the generated linearisation of the alignment kernel that solves the
//! same three unknowns (`AlignmentInfo::jacobian`: (30a–c) as straight-line code in forward
//! mode). The kernel's inputs are the inertia entries in the bodies' inertial axes, which are the
//! design's own parameters (`iy1_kg_m2`, `ixy2_kg_m2`, physical products of inertia), so no
//! chain rule is needed; I_x' enters neither TRA direction (it is not in the first column of the
//! adjugate), so its derivatives are exactly zero and reported as such. The solve is the same
//! [`LinearisedRoot`] as for the decoupling kernels, its columns scaled to the unknowns' typical
//! sizes and its rows equilibrated.

use nalgebra::{DMatrix, DVector};

use crate::design::alignment::{AlignedFrame, Alignment, AlignmentUnknown, Inertia};
use crate::design::kernel_input::axis;
use crate::design::sensitivity::LinearisedRoot;
use crate::kernels::{ALIGNMENT_KERNELS, AlignmentInfo, JacobianError, KernelInput, input};
use crate::model::Axis;
use crate::sweep::parameter::{Body, InertiaEntry, SweepParameter};

/// The derivatives of one alignment solution with respect to one fixed inertia entry.
#[derive(Debug, Clone, PartialEq)]
pub struct AlignmentParameterSensitivity {
    pub parameter: SweepParameter,
    /// Its value in kg·m² (products of inertia physical, not negated).
    pub value: f64,
    /// ∂u/∂p of each unknown in the order of `Alignment::unknowns` (τ per kg·m², kg·m² per
    /// kg·m²).
    pub d_solved: Vec<f64>,
    /// max_j |∂u_j/∂p| size_p / size_j: the relative change of the solved values when p moves
    /// by its typical size (|p|, at least its body's mean moment of inertia, so that a product
    /// of inertia that is zero still ranks), size_j the unknown's (|τ|; for an inertia entry
    /// |u_j|, at least the frame's mean moment of inertia). The sort key.
    pub relative: f64,
}

/// The sensitivities of one alignment solution.
#[derive(Debug, Clone, PartialEq)]
pub struct AlignmentSensitivity {
    /// The generated kernel whose equations were linearised.
    pub kernel: &'static str,
    /// σ_max/σ_min of ∂F/∂u with its columns in the unknowns' typical sizes and its rows
    /// equilibrated.
    pub condition_number: f64,
    /// Sorted by `relative`, largest first.
    pub parameters: Vec<AlignmentParameterSensitivity>,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AlignmentSensitivityError {
    #[error(
        "no generated alignment kernel solves {{{unknowns}}}, so (30a–c) have no linearisation \
         for them; the generated sets are {available}"
    )]
    NoKernel { unknowns: String, available: String },
    #[error("the equations of kernel `{kernel}` cannot be linearised at this solution: {source}")]
    Kernel {
        kernel: &'static str,
        source: JacobianError,
    },
    #[error(
        "the solution is not isolated: ∂(30a–c)/∂u has rank {rank} < 3, so the solved values do \
         not depend smoothly on the fixed inertia entries"
    )]
    NotIsolated { rank: usize },
}

/// The runtime unknown named `tau` or `ixy_g2_inertial` by the kernels.
fn unknown_of(name: &str) -> Option<AlignmentUnknown> {
    let short = match name.strip_suffix("_g2_inertial") {
        Some(stem) => format!("{stem}2"),
        None => name.to_string(),
    };
    short.parse().ok()
}

/// The generated kernel that solves the same three unknowns (in any order).
pub fn kernel_for(unknowns: &[AlignmentUnknown; 3]) -> Option<&'static AlignmentInfo> {
    ALIGNMENT_KERNELS.iter().find(|k| {
        k.unknowns.len() == 3
            && k.unknowns
                .iter()
                .all(|n| unknown_of(n).is_some_and(|u| unknowns.contains(&u)))
    })
}

/// [`kernel_for`], or why there is none: the unknowns that have a generated linearisation.
pub fn linearised_kernel(
    unknowns: &[AlignmentUnknown; 3],
) -> Result<&'static AlignmentInfo, AlignmentSensitivityError> {
    kernel_for(unknowns).ok_or_else(|| AlignmentSensitivityError::NoKernel {
        unknowns: unknowns.map(|u| u.name()).join(", "),
        available: ALIGNMENT_KERNELS
            .iter()
            .map(|k| {
                let names: Vec<String> = k
                    .unknowns
                    .iter()
                    .map(|n| unknown_of(n).map_or_else(|| n.to_string(), |u| u.to_string()))
                    .collect();
                format!("{{{}}}", names.join(", "))
            })
            .collect::<Vec<_>>()
            .join(", "),
    })
}

/// The design parameter a [`KernelInput::InertialInertia`] is; `None` for any other input.
fn parameter_of(input: KernelInput) -> Option<InertiaEntry> {
    match input {
        KernelInput::InertialInertia { body, entry } => {
            let (row, col) = entry.position();
            Some(InertiaEntry {
                body: match body {
                    input::Body::Powertrain => Body::Powertrain,
                    input::Body::Frame => Body::Frame,
                },
                row: axis(row),
                col: axis(col),
            })
        }
        _ => None,
    }
}

/// The value of `e` (kg·m², physical products of inertia).
fn value_of(e: InertiaEntry, powertrain: &Inertia, frame: &Inertia) -> f64 {
    let i = match e.body {
        Body::Powertrain => powertrain,
        Body::Frame => frame,
    };
    match (e.row, e.col) {
        (Axis::X, Axis::X) => i.ix,
        (Axis::Y, Axis::Y) => i.iy,
        (Axis::Z, Axis::Z) => i.iz,
        (Axis::X, Axis::Y) => i.ixy,
        (Axis::X, Axis::Z) => i.ixz,
        _ => i.iyz,
    }
}

/// The value of unknown `u` at `solution`.
fn solved_value(u: AlignmentUnknown, solution: &AlignedFrame) -> f64 {
    let f = &solution.frame;
    match u {
        AlignmentUnknown::Tau => solution.tau,
        AlignmentUnknown::Ix2 => f.ix,
        AlignmentUnknown::Iy2 => f.iy,
        AlignmentUnknown::Iz2 => f.iz,
        AlignmentUnknown::Ixy2 => f.ixy,
        AlignmentUnknown::Ixz2 => f.ixz,
        AlignmentUnknown::Iyz2 => f.iyz,
    }
}

/// The sensitivities of `solution` of `alignment` to every fixed inertia entry of both bodies,
/// on the equations of the generated kernel that solves the same unknowns.
pub fn at_solution(
    alignment: &Alignment,
    solution: &AlignedFrame,
) -> Result<AlignmentSensitivity, AlignmentSensitivityError> {
    let kernel = linearised_kernel(&alignment.unknowns)?;
    let linearise_error = |source| AlignmentSensitivityError::Kernel {
        kernel: kernel.name,
        source,
    };
    let powertrain = Inertia::from_matrix(&alignment.powertrain_inertia_kg_m2);
    let inputs: Vec<InertiaEntry> = kernel
        .input_kinds
        .iter()
        .map(|k| parameter_of(*k).expect("alignment kernel inputs are inertial inertia entries"))
        .collect();
    let p: Vec<f64> = inputs
        .iter()
        .map(|e| value_of(*e, &powertrain, &solution.frame))
        .collect();
    // The kernel's unknowns in its order, and where each of the request's sits among them.
    let unknowns: Vec<AlignmentUnknown> = kernel
        .unknowns
        .iter()
        .map(|n| unknown_of(n).expect("alignment kernel unknowns are runtime unknowns"))
        .collect();
    let order: Vec<usize> = alignment
        .unknowns
        .iter()
        .map(|u| unknowns.iter().position(|k| k == u).expect("same set"))
        .collect();
    let u: Vec<f64> = unknowns
        .iter()
        .map(|k| solved_value(*k, solution))
        .collect();
    let f = (kernel.jacobian)(&p, &u).map_err(linearise_error)?;
    let inertia_scale = alignment.frame.matrix().diagonal().abs().mean();
    let powertrain_scale = alignment.powertrain_inertia_kg_m2.diagonal().abs().mean();
    let size = DVector::from_iterator(
        3,
        unknowns.iter().zip(&u).map(|(k, v)| match k {
            AlignmentUnknown::Tau => v.abs(),
            _ => v.abs().max(inertia_scale),
        }),
    );
    let jacobian = DMatrix::from_fn(f.rows, 3, |i, j| f.d_unknown(i, j) * size[j]);
    let root = LinearisedRoot::equilibrated_or_rank(jacobian, size.clone())
        .map_err(|rank| AlignmentSensitivityError::NotIsolated { rank })?;
    let mut out: Vec<AlignmentParameterSensitivity> = inputs
        .iter()
        .enumerate()
        .map(|(k, e)| {
            let column = DVector::from_iterator(f.rows, (0..f.rows).map(|i| f.d_input(i, k)));
            (*e, p[k], root.derivative(&column))
        })
        // I_x' of either body does not enter (30a–c): exactly zero.
        .chain([Body::Powertrain, Body::Frame].into_iter().map(|body| {
            let e = InertiaEntry {
                body,
                row: Axis::X,
                col: Axis::X,
            };
            (
                e,
                value_of(e, &powertrain, &solution.frame),
                DVector::zeros(3),
            )
        }))
        .map(|(e, value, x)| {
            let body_scale = match e.body {
                Body::Powertrain => powertrain_scale,
                Body::Frame => inertia_scale,
            };
            let size_p = value.abs().max(body_scale);
            AlignmentParameterSensitivity {
                parameter: SweepParameter::Inertia(e),
                value,
                d_solved: order.iter().map(|&j| x[j]).collect(),
                relative: (0..3)
                    .map(|j| (size_p * x[j] / size[j]).abs())
                    .fold(0.0, f64::max),
            }
        })
        .collect();
    out.sort_by(|a, b| b.relative.total_cmp(&a.relative));
    Ok(AlignmentSensitivity {
        kernel: kernel.name,
        condition_number: root.condition_number,
        parameters: out,
    })
}
