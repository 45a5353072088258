//! `align --sensitivity`: per solution, ∂u/∂p of τ and the solved frame inertia entries for every
//! fixed inertia entry of both bodies, sorted by the largest relative change, from the generated
//! alignment kernel's linearised equations (`design::alignment_sensitivity`).

use serde::Serialize;

use crate::design::alignment::{AlignedFrame, Alignment};
use crate::design::alignment_sensitivity::{AlignmentSensitivity, at_solution};

use super::error::ReportError;
use super::ordered::OrderedMap;
use super::table::Table;

/// Rows of the table per solution; the JSON has every parameter.
const TABLE_ROWS: usize = 12;

#[derive(Debug, Clone, Serialize)]
pub struct AlignmentSensitivityReport {
    /// Always `kernel`: the generated linearisation of the alignment kernel.
    pub source: &'static str,
    pub kernel: &'static str,
    pub method: String,
    pub solutions: Vec<SolutionSensitivityReport>,
}

#[derive(Debug, Clone, Serialize)]
pub struct SolutionSensitivityReport {
    /// 0 = the first solution of `solutions`.
    pub solution: usize,
    /// σ_max/σ_min of the scaled, equilibrated ∂(30a–c)/∂u.
    pub condition_number: f64,
    pub parameters: Vec<AlignmentParameterReport>,
}

#[derive(Debug, Clone, Serialize)]
pub struct AlignmentParameterReport {
    pub name: String,
    /// kg·m², physical products of inertia.
    pub value: f64,
    /// The largest relative change of a solved value when p moves by its typical size (|p|, at
    /// least its body's mean moment of inertia): the sort key.
    pub relative: f64,
    /// ∂u/∂p of each solved value (τ per kg·m², kg·m² per kg·m²).
    pub d_solved: OrderedMap<f64>,
}

fn method(kernel: &str) -> String {
    format!(
        "implicit differentiation of (30a–c) = (B7–B9) as linearised for kernel `{kernel}`: \
         ∂u/∂p = −(∂F/∂u)⁻¹ ∂F/∂p with ∂F/∂u and ∂F/∂p from its generated linearisation (the \
         equations' code in forward mode); p are the inertia entries in the bodies' inertial \
         axes, the design's own parameters"
    )
}

fn solution_report(
    alignment: &Alignment,
    k: usize,
    s: &AlignmentSensitivity,
) -> SolutionSensitivityReport {
    SolutionSensitivityReport {
        solution: k,
        condition_number: s.condition_number,
        parameters: s
            .parameters
            .iter()
            .map(|p| AlignmentParameterReport {
                name: p.parameter.to_string(),
                value: p.value,
                relative: p.relative,
                d_solved: OrderedMap(
                    alignment
                        .unknowns
                        .iter()
                        .zip(&p.d_solved)
                        .map(|(u, d)| (u.name().to_string(), *d))
                        .collect(),
                ),
            })
            .collect(),
    }
}

fn flag(reason: String) -> ReportError {
    ReportError::Flag {
        flag: "--sensitivity",
        reason,
    }
}

/// The sensitivities of every solution of `alignment`.
pub fn report(
    alignment: &Alignment,
    solutions: &[AlignedFrame],
) -> Result<AlignmentSensitivityReport, ReportError> {
    let mut kernel = "";
    let solutions = solutions
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let r = at_solution(alignment, s).map_err(|e| flag(format!("solution {k}: {e}")))?;
            kernel = r.kernel;
            Ok(solution_report(alignment, k, &r))
        })
        .collect::<Result<Vec<_>, ReportError>>()?;
    let finite = solutions.iter().all(|s| {
        s.parameters
            .iter()
            .all(|p| p.relative.is_finite() && p.d_solved.0.iter().all(|(_, v)| v.is_finite()))
    });
    if !finite {
        return Err(flag(
            "a derivative is not a finite number for this design (the solution is degenerate)"
                .into(),
        ));
    }
    Ok(AlignmentSensitivityReport {
        source: "kernel",
        kernel,
        method: method(kernel),
        solutions,
    })
}

pub fn render(r: &AlignmentSensitivityReport) -> String {
    let mut out = format!("Sensitivities, {} path ({})\n", r.source, r.method);
    for s in &r.solutions {
        out.push_str(&format!(
            "solution {}: condition number {:.2e}; the {} largest relative changes of {}\n",
            s.solution + 1,
            s.condition_number,
            TABLE_ROWS.min(s.parameters.len()),
            s.parameters.len()
        ));
        let solved: Vec<String> = s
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
            ["parameter", "value", "relative"]
                .into_iter()
                .map(String::from)
                .chain(solved),
        );
        for p in s.parameters.iter().take(TABLE_ROWS) {
            t.row(
                [
                    p.name.clone(),
                    format!("{:.6e}", p.value),
                    format!("{:.3e}", p.relative),
                ]
                .into_iter()
                .chain(p.d_solved.0.iter().map(|(_, d)| format!("{d:+.4e}"))),
            );
        }
        out.push_str(&t.to_string());
    }
    out
}
