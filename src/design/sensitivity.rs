//! Sensitivities of a solved design by implicit differentiation: at a root of the selection's
//! equations F(u, λ; p) = K e4 − λ M e4 = 0 (the residual the numeric solver polishes and
//! confirms every root on, Eq. 16a for the powertrain, 31a–e for the frame), whichever backend
//! found it, the solved values u and λ_TRA move with a fixed parameter p as
//!
//!   ∂(u, λ)/∂p = −[∂F/∂u  ∂F/∂λ]⁺ ∂F/∂p,
//!
//! with ∂F/∂λ = −M e4. F has six rows and n + 1 unknowns; the rows are consistent at a root (the
//! perturbed design has a nearby root), so the least-squares solution is the derivative. F is a
//! polynomial of degree ≤ 2 in each location and in r_g1,g2 and linear in each stiffness (Eqs. 5,
//! 9, 20), so a
//! central difference gives ∂F/∂u and ∂F/∂p exactly (up to rounding) at any step; angles and
//! inertia entries enter through sines, cosines and Γ_TRA (Eq. 3) and get a Richardson-extrapolated
//! central difference (error O(h⁴)). This path needs only the assembled model; roots found by
//! a generated kernel have a second, independent one on the kernel's own equations
//! (`kernel_sensitivity`), through the same [`LinearisedRoot`].

use nalgebra::{DMatrix, DVector};

use crate::assembly::assemble;
use crate::design::numeric::{Condition, Selection, condition_residual, roll_columns};
use crate::design::parameters::{GammaDesign, MountSet, Unknown};
use crate::design::perturb;
use crate::sweep::parameter::{Body, SweepParameter};

/// How ∂F/∂p was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Central difference of a residual quadratic in p: exact up to rounding.
    ExactDifference,
    /// Richardson-extrapolated central difference, O(h⁴).
    Richardson,
}

impl Method {
    pub fn name(self) -> &'static str {
        match self {
            Method::ExactDifference => "exact",
            Method::Richardson => "richardson",
        }
    }
}

/// The description of the method, for reports.
pub const METHOD: &str = "implicit differentiation of K e4 − λ M e4 = 0 on the assembled model: \
     ∂(u, λ)/∂p = −[∂F/∂u ∂F/∂λ]⁺ ∂F/∂p, ∂F/∂u and ∂F/∂p by central differences, exact for \
     locations, stiffnesses and r_g1,g2 (F quadratic in each), Richardson-extrapolated for angles and \
     inertia entries";

/// The derivatives of one root with respect to one fixed parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterSensitivity {
    pub parameter: SweepParameter,
    /// The parameter's value in the design (γ, N/m, degrees, kg·m²).
    pub value: f64,
    pub method: Method,
    /// ∂λ_TRA/∂p in rad²/s² per unit of p.
    pub d_lambda: f64,
    /// ∂u/∂p of each solved value, in the order of `Selection::solved`.
    pub d_solved: Vec<f64>,
}

impl ParameterSensitivity {
    /// ∂Ω_TRA/∂p in Hz per unit of p: Ω = √λ / 2π.
    pub fn d_omega_hz(&self, lambda: f64) -> f64 {
        self.d_lambda / (4.0 * std::f64::consts::PI * lambda.sqrt())
    }

    /// The elasticity p/Ω ∂Ω/∂p = p/(2λ) ∂λ/∂p: the relative change of Ω_TRA per relative
    /// change of p.
    pub fn elasticity(&self, lambda: f64) -> f64 {
        self.value * self.d_lambda / (2.0 * lambda)
    }
}

/// The sensitivities of one root.
#[derive(Debug, Clone, PartialEq)]
pub struct RootSensitivity {
    pub lambda: f64,
    /// σ_max/σ_min of [∂F/∂u ∂F/∂λ] with its columns in their typical units: how well the root
    /// is conditioned.
    pub condition_number: f64,
    /// Sorted by the magnitude of the elasticity of Ω_TRA, then of ∂Ω_TRA/∂p.
    pub parameters: Vec<ParameterSensitivity>,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SensitivityError {
    #[error(
        "the model path differentiates the exact conditions (powertrain, frame) only: a \
         least-squares root is the minimum-norm member of a family, not a root of (16a); solve \
         with its kernel for sensitivities on the kernel's normal equations"
    )]
    LeastSquares,
    #[error(
        "the root is not isolated: the Jacobian of the {condition} condition in the solved \
         parameters and λ_TRA has rank {rank} < {unknowns}, so the solved values do not depend \
         smoothly on the fixed ones"
    )]
    NotIsolated {
        condition: &'static str,
        rank: usize,
        unknowns: usize,
    },
    #[error("parameter `{0}` does not exist in this design")]
    UnknownParameter(SweepParameter),
    #[error("the equations of kernel `{kernel}` cannot be linearised at this root: {reason}")]
    Kernel {
        kernel: &'static str,
        reason: String,
    },
}

pub fn as_parameter(u: Unknown) -> SweepParameter {
    match u {
        Unknown::Location(g) => SweepParameter::Gamma(g),
        Unknown::Stiffness(k) => SweepParameter::Stiffness(k),
    }
}

/// The fixed parameters a selection's condition depends on: every parameter of the design that
/// is not solved; for the powertrain condition (16a) only those of the powertrain and its mounts
/// (the frame does not enter it), and r_g1,g2: (16a) does not depend on it either, and its
/// derivatives, exactly zero, are reported rather than left out, since it is named in every
/// design and does move the coupled 12-DOF roll mode.
pub fn fixed_parameters(design: &GammaDesign, selection: &Selection) -> Vec<SweepParameter> {
    let solved: Vec<SweepParameter> = selection.solved.iter().map(|u| as_parameter(*u)).collect();
    let powertrain_only = selection.condition == Condition::Powertrain;
    perturb::all(design)
        .into_iter()
        .filter(|p| !solved.contains(p))
        .filter(|p| {
            !powertrain_only
                || match p {
                    SweepParameter::Inertia(e) => e.body == Body::Powertrain,
                    SweepParameter::Offset { .. } => true,
                    other => {
                        other.mount().map(|(s, _)| s) != Some(MountSet::Frame)
                            && other.gamma().map(|g| g.set) != Some(MountSet::Frame)
                    }
                }
        })
        .collect()
}

/// A central difference of `f` at `x` with step `h`, Richardson-extrapolated (h, h/2) unless the
/// function is known to be quadratic in x.
pub fn difference(f: &dyn Fn(f64) -> DVector<f64>, x: f64, h: f64, method: Method) -> DVector<f64> {
    let central = |h: f64| (f(x + h) - f(x - h)) / (2.0 * h);
    match method {
        Method::ExactDifference => central(h),
        Method::Richardson => (central(0.5 * h) * 4.0 - central(h)) / 3.0,
    }
}

/// How the derivative of a residual (or of the kernel inputs) in `p` is taken.
pub fn method_for(p: SweepParameter) -> Method {
    if perturb::residual_is_quadratic(p) {
        Method::ExactDifference
    } else {
        Method::Richardson
    }
}

/// The residual F of `condition` on `design` at λ.
fn residual(condition: Condition, design: &GammaDesign, lambda: f64) -> DVector<f64> {
    let a = assemble(&design.system());
    DVector::from_column_slice(condition_residual(condition, &a, lambda).0.as_slice())
}

/// ∂F/∂p of `condition` on `design` (a root, λ) for one parameter, by [`difference`].
fn d_residual(
    condition: Condition,
    design: &GammaDesign,
    lambda: f64,
    p: SweepParameter,
) -> Result<(f64, Method, DVector<f64>), SensitivityError> {
    let value = perturb::get(design, p).ok_or(SensitivityError::UnknownParameter(p))?;
    let method = method_for(p);
    let f = |v: f64| {
        let mut d = design.clone();
        perturb::set(&mut d, p, v);
        residual(condition, &d, lambda)
    };
    let h = perturb::step(design, p, value);
    Ok((value, method, difference(&f, value, h, method)))
}

/// The linearised root: [∂F/∂u ∂F/∂λ] with its columns scaled to their typical size (so that
/// the rank and the condition number do not depend on units: γ ≈ 1, N/m, rad²/s²), factorised
/// once for every parameter. Whoever supplies the columns — the assembled model here, a
/// generated kernel's linearised equations in `kernel_sensitivity` — gets the same solve.
pub struct LinearisedRoot {
    svd: nalgebra::SVD<f64, nalgebra::Dyn, nalgebra::Dyn>,
    scale: DVector<f64>,
    /// The weight of each row of F (1 unless equilibrated).
    rows: DVector<f64>,
    pub condition_number: f64,
}

impl LinearisedRoot {
    /// `jacobian` holds ∂F/∂u_j · scale_j in column j and ∂F/∂λ · scale_n in the last.
    pub fn new(
        condition: Condition,
        jacobian: DMatrix<f64>,
        scale: DVector<f64>,
    ) -> Result<Self, SensitivityError> {
        let rows = DVector::from_element(jacobian.nrows(), 1.0);
        let unknowns = jacobian.ncols();
        Self::weighted(jacobian, scale, rows).map_err(|rank| SensitivityError::NotIsolated {
            condition: condition.name(),
            rank,
            unknowns,
        })
    }

    /// As [`LinearisedRoot::new`], each row of F first divided by its largest scaled entry:
    /// for equations whose rows have different units (a kernel's linear rows in N or m, its
    /// final row in N·m²), which would otherwise make the condition number a ratio of units.
    /// A row without any entry keeps weight 1. The solution of the consistent system is the
    /// same; only its conditioning is measured without the units.
    pub fn equilibrated(
        condition: Condition,
        jacobian: DMatrix<f64>,
        scale: DVector<f64>,
    ) -> Result<Self, SensitivityError> {
        let unknowns = jacobian.ncols();
        Self::equilibrated_or_rank(jacobian, scale).map_err(|rank| SensitivityError::NotIsolated {
            condition: condition.name(),
            rank,
            unknowns,
        })
    }

    /// As [`LinearisedRoot::equilibrated`] for equations that are not a [`Condition`] (the
    /// alignment conditions); `Err(rank)` when the Jacobian is rank deficient.
    pub fn equilibrated_or_rank(
        jacobian: DMatrix<f64>,
        scale: DVector<f64>,
    ) -> Result<Self, usize> {
        let rows = DVector::from_iterator(
            jacobian.nrows(),
            jacobian.row_iter().map(|r| {
                let m = r.amax();
                if m > 0.0 && m.is_finite() {
                    1.0 / m
                } else {
                    1.0
                }
            }),
        );
        let weighted = DMatrix::from_fn(jacobian.nrows(), jacobian.ncols(), |i, j| {
            jacobian[(i, j)] * rows[i]
        });
        Self::weighted(weighted, scale, rows)
    }

    /// `Err(rank)` when the (weighted) Jacobian has rank below its number of columns.
    fn weighted(
        jacobian: DMatrix<f64>,
        scale: DVector<f64>,
        rows: DVector<f64>,
    ) -> Result<Self, usize> {
        let unknowns = jacobian.ncols();
        let svd = jacobian.svd(true, true);
        let largest = svd.singular_values.max();
        let smallest = svd.singular_values.min();
        let rank = svd
            .singular_values
            .iter()
            .filter(|s| **s > 1e-10 * largest)
            .count();
        if rank < unknowns {
            return Err(rank);
        }
        Ok(Self {
            svd,
            scale,
            rows,
            condition_number: largest / smallest,
        })
    }

    /// ∂(u, λ)/∂p from ∂F/∂p: the least-squares solution of the consistent system.
    pub fn derivative(&self, d_residual: &DVector<f64>) -> DVector<f64> {
        match self
            .svd
            .solve(&(-d_residual.component_mul(&self.rows)), 0.0)
        {
            Ok(y) => y.component_mul(&self.scale),
            Err(_) => unreachable!("the SVD was computed with both U and Vᵀ"),
        }
    }
}

/// The sensitivities of the root (`design` with the solved values in place, `lambda`) of
/// `selection` with respect to `parameters`.
pub fn at_root(
    design: &GammaDesign,
    selection: &Selection,
    lambda: f64,
    parameters: &[SweepParameter],
) -> Result<RootSensitivity, SensitivityError> {
    let condition = selection.condition;
    if condition == Condition::LeastSquares {
        return Err(SensitivityError::LeastSquares);
    }
    let n = selection.solved.len();
    let mut jacobian = DMatrix::<f64>::zeros(6, n + 1);
    let mut scale = DVector::<f64>::zeros(n + 1);
    for (j, u) in selection.solved.iter().enumerate() {
        let (value, _, column) = d_residual(condition, design, lambda, as_parameter(*u))?;
        scale[j] = match u {
            Unknown::Location(_) => value.abs().max(1.0),
            Unknown::Stiffness(_) => value.abs(),
        };
        jacobian.set_column(j, &(column * scale[j]));
    }
    let (_, m) = roll_columns(condition, &assemble(&design.system()));
    scale[n] = lambda.abs();
    jacobian.set_column(n, &(-m * scale[n]));
    let root = LinearisedRoot::new(condition, jacobian, scale)?;
    let mut out = Vec::with_capacity(parameters.len());
    for p in parameters {
        let (value, method, column) = d_residual(condition, design, lambda, *p)?;
        let x = root.derivative(&column);
        out.push(ParameterSensitivity {
            parameter: *p,
            value,
            method,
            d_lambda: x[n],
            d_solved: x.as_slice()[..n].to_vec(),
        });
    }
    Ok(RootSensitivity {
        lambda,
        condition_number: root.condition_number,
        parameters: sorted(lambda, out),
    })
}

/// `out` sorted by the magnitude of the elasticity of Ω_TRA, then of ∂Ω_TRA/∂p.
pub fn sorted(lambda: f64, mut out: Vec<ParameterSensitivity>) -> Vec<ParameterSensitivity> {
    out.sort_by(|a, b| {
        let key =
            |s: &ParameterSensitivity| (s.elasticity(lambda).abs(), s.d_omega_hz(lambda).abs());
        key(b)
            .partial_cmp(&key(a))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    out
}
