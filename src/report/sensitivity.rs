//! `solve --sensitivity`: per root, ∂Ω_TRA/∂p, the elasticity p/Ω ∂Ω/∂p and ∂(solved)/∂p for
//! every fixed parameter, sorted by the magnitude of the elasticity: on the kernel's own
//! linearised equations when a generated kernel found the roots (`design::kernel_sensitivity`),
//! on the assembled model otherwise (`design::sensitivity`).

use serde::Serialize;

use crate::design::kernel_sensitivity::{self, KernelEquations};
use crate::design::numeric::{Selection, Solution};
use crate::design::parameters::GammaDesign;
use crate::design::sensitivity::{self, METHOD, RootSensitivity};
use crate::design::solver::Backend;

use super::error::ReportError;
use super::ordered::OrderedMap;
use super::table::Table;

/// Rows of the table per root; the JSON has every parameter.
const TABLE_ROWS: usize = 12;

#[derive(Debug, Serialize)]
pub struct SensitivityReport {
    /// `kernel` (the generated linearisation of the kernel that found the roots) or `model`
    /// (implicit differentiation on the assembled model).
    pub source: &'static str,
    /// The kernel, on the kernel path.
    pub kernel: Option<&'static str>,
    pub method: String,
    pub roots: Vec<RootReport>,
}

/// The kernel path's description, for kernel `k`.
fn kernel_method(k: &KernelEquations) -> String {
    format!(
        "implicit differentiation of the equations of kernel `{}` ({}): ∂(u, λ)/∂p = \
         −[∂F/∂u ∂F/∂λ]⁻¹ ∂F/∂p with ∂F/∂(u, λ) and ∂F/∂(kernel inputs) from its generated \
         linearisation (its entry code in forward mode), chained to the design's parameters \
         through the map design → kernel inputs: exact central differences for locations, \
         stiffnesses and r_g1,g2, Richardson-extrapolated for angles and inertia entries",
        k.name, k.jacobian.equations
    )
}

/// The kernel whose equations give the sensitivities of roots found by `backend`.
fn kernel_of(backend: &Backend) -> Option<KernelEquations> {
    match backend {
        Backend::Kernel(k) => KernelEquations::of_kernel(k),
        Backend::Template(k) => KernelEquations::of_template(k),
        Backend::Numeric => None,
    }
}

#[derive(Debug, Serialize)]
pub struct RootReport {
    /// 0 = lowest Ω_TRA, as in `solutions`.
    pub root: usize,
    pub omega_hz: f64,
    pub lambda_rad2_per_s2: f64,
    /// σ_max/σ_min of the scaled Jacobian [∂F/∂u ∂F/∂λ].
    pub condition_number: f64,
    pub parameters: Vec<ParameterReport>,
}

#[derive(Debug, Serialize)]
pub struct ParameterReport {
    pub name: String,
    pub value: f64,
    /// `exact` (central difference of a residual — on the kernel path: of the kernel inputs —
    /// polynomial of degree ≤ 2 in p) or `richardson`.
    pub derivative: &'static str,
    /// ∂Ω_TRA/∂p in Hz per unit of p.
    pub d_omega_hz: f64,
    /// p/Ω ∂Ω/∂p.
    pub elasticity: f64,
    /// ∂λ_TRA/∂p in rad²/s² per unit of p.
    pub d_lambda_rad2_per_s2: f64,
    /// ∂u/∂p of each solved value, per unit of p.
    pub d_solved: OrderedMap<f64>,
}

fn flag(reason: String) -> ReportError {
    ReportError::Flag {
        flag: "--sensitivity",
        reason,
    }
}

fn root_report(selection: &Selection, k: usize, s: &RootSensitivity) -> RootReport {
    let lambda = s.lambda;
    RootReport {
        root: k,
        omega_hz: lambda.sqrt() / (2.0 * std::f64::consts::PI),
        lambda_rad2_per_s2: lambda,
        condition_number: s.condition_number,
        parameters: s
            .parameters
            .iter()
            .map(|p| ParameterReport {
                name: p.parameter.to_string(),
                value: p.value,
                derivative: p.method.name(),
                d_omega_hz: p.d_omega_hz(lambda),
                elasticity: p.elasticity(lambda),
                d_lambda_rad2_per_s2: p.d_lambda,
                d_solved: OrderedMap(
                    selection
                        .solved
                        .iter()
                        .zip(&p.d_solved)
                        .map(|(u, d)| (u.to_string(), *d))
                        .collect(),
                ),
            })
            .collect(),
    }
}

/// The sensitivities of every solution of `selection` on `design` (the design before solving:
/// its fixed parameters are the ones differentiated), found by `backend`.
pub fn report(
    design: &GammaDesign,
    selection: &Selection,
    solutions: &[Solution],
    backend: &Backend,
) -> Result<SensitivityReport, ReportError> {
    let parameters = sensitivity::fixed_parameters(design, selection);
    let kernel = kernel_of(backend);
    let roots = solutions
        .iter()
        .enumerate()
        .map(|(k, s)| {
            match &kernel {
                Some(equations) => kernel_sensitivity::at_root(
                    &s.design,
                    selection,
                    s.lambda,
                    &parameters,
                    equations,
                ),
                None => sensitivity::at_root(&s.design, selection, s.lambda, &parameters),
            }
            .map(|r| root_report(selection, k, &r))
            .map_err(|e| flag(format!("root {k}: {e}")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let finite = roots.iter().all(|r| {
        r.parameters.iter().all(|p| {
            p.d_omega_hz.is_finite()
                && p.elasticity.is_finite()
                && p.d_solved.0.iter().all(|(_, v)| v.is_finite())
        })
    });
    if !finite {
        return Err(flag(
            "a derivative is not a finite number for this design (overflow in the model)".into(),
        ));
    }
    Ok(SensitivityReport {
        source: if kernel.is_some() { "kernel" } else { "model" },
        kernel: kernel.map(|k| k.name),
        method: kernel
            .as_ref()
            .map_or_else(|| METHOD.to_string(), kernel_method),
        roots,
    })
}

pub fn render(r: &SensitivityReport) -> String {
    let mut out = format!("Sensitivities, {} path ({})\n", r.source, r.method);
    for root in &r.roots {
        out.push_str(&format!(
            "root {}: Ω_TRA = {:.4} Hz, condition number {:.2e}; the {} largest elasticities of {}\n",
            root.root,
            root.omega_hz,
            root.condition_number,
            TABLE_ROWS.min(root.parameters.len()),
            root.parameters.len()
        ));
        let solved: Vec<String> = root
            .parameters
            .first()
            .map(|p| {
                p.d_solved
                    .0
                    .iter()
                    .map(|(n, _)| format!("∂{n}/∂p"))
                    .collect()
            })
            .unwrap_or_default();
        let mut t = Table::new(
            ["parameter", "value", "∂Ω/∂p [Hz/unit]", "p/Ω ∂Ω/∂p"]
                .into_iter()
                .map(String::from)
                .chain(solved),
        );
        for p in root.parameters.iter().take(TABLE_ROWS) {
            t.row(
                [
                    p.name.clone(),
                    format!("{:.6e}", p.value),
                    format!("{:+.4e}", p.d_omega_hz),
                    format!("{:+.4e}", p.elasticity),
                ]
                .into_iter()
                .chain(p.d_solved.0.iter().map(|(_, d)| format!("{d:+.3e}"))),
            );
        }
        out.push_str(&t.to_string());
    }
    out
}
