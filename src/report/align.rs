//! `rollaxis align`: the frame inertia (or τ) that makes the frame's TRA parallel to the
//! powertrain's (Section 6.1, Eq. 30; B7–B9): every real solution for three chosen unknowns, with
//! the check that matters, the angle between the two TRA directions of Eq. (3).

use serde::Serialize;

use crate::design::alignment::{AlignedFrame, Alignment, AlignmentUnknown, Inertia};
use crate::design_file::plausible::short;

use super::ReportError;
use super::align_sensitivity::{self, AlignmentSensitivityReport};
use super::finite;
use super::loaded::Loaded;
use super::ordered::OrderedMap;
use super::solution::{SolutionReport, SolvedBy};
use super::table::{Table, fixed};

/// What `rollaxis align` asks for, each entry named as its flag.
#[derive(Debug, Clone)]
pub struct AlignRequest {
    /// The three unknowns (`--solve`).
    pub solve: Vec<AlignmentUnknown>,
    /// The values that are not solved (`--fix`): the frame inertia entries default to the
    /// design's, τ has none.
    pub fix: Vec<(AlignmentUnknown, f64)>,
    /// Per solution, ∂(solved)/∂p for every fixed inertia entry (`--sensitivity`).
    pub sensitivity: bool,
}

/// Solves the alignment `args` asks for on `loaded`'s design, each input checked first.
pub fn run(loaded: &Loaded, args: &AlignRequest) -> Result<AlignmentReport, ReportError> {
    let flag = |reason: String| ReportError::Flag {
        flag: "--solve",
        reason,
    };
    let [a, b, c] = args.solve[..] else {
        return Err(flag(format!(
            "give exactly three unknowns (B7–B9 are three equations), got {}",
            args.solve.len()
        )));
    };
    let system = &loaded.design.system;
    let mut alignment = Alignment {
        powertrain_inertia_kg_m2: system.powertrain.inertia_kg_m2,
        frame: Inertia::from_matrix(&system.frame.inertia_kg_m2),
        tau: None,
        unknowns: [a, b, c],
    };
    for (u, v) in &args.fix {
        let fix_error = |reason: String| ReportError::Flag {
            flag: "--fix",
            reason,
        };
        if args.solve.contains(u) {
            return Err(fix_error(format!(
                "`{u}` is also in --solve: an unknown is either solved or fixed"
            )));
        }
        let moment = matches!(
            u,
            AlignmentUnknown::Ix2 | AlignmentUnknown::Iy2 | AlignmentUnknown::Iz2
        );
        if moment && *v <= 0.0 {
            return Err(fix_error(format!(
                "{u} = {} is out of range: a moment of inertia must be positive (kg·m²)",
                short(*v)
            )));
        }
        // The design file's plausible range: beyond it (1e308) the (B7)–(B9) coefficients
        // overflow and the solver's diagnosis would be meaningless.
        let range = &crate::design_file::plausible::INERTIA_KG_M2;
        let plausible = match u {
            AlignmentUnknown::Tau => Ok(*v),
            _ if moment => range.check(*v),
            _ => range.check_magnitude(*v),
        };
        plausible.map_err(|reason| fix_error(format!("{u}: {reason}")))?;
        match u {
            AlignmentUnknown::Tau if *v == 0.0 => {
                return Err(fix_error(
                    "tau = 0 is out of range: τ must be non-zero".into(),
                ));
            }
            AlignmentUnknown::Tau => alignment.tau = Some(*v),
            AlignmentUnknown::Ix2 => alignment.frame.ix = *v,
            AlignmentUnknown::Iy2 => alignment.frame.iy = *v,
            AlignmentUnknown::Iz2 => alignment.frame.iz = *v,
            AlignmentUnknown::Ixy2 => alignment.frame.ixy = *v,
            AlignmentUnknown::Ixz2 => alignment.frame.ixz = *v,
            AlignmentUnknown::Iyz2 => alignment.frame.iyz = *v,
        }
    }
    if args.sensitivity {
        // Refused before solving: whether there are sensitivities depends on the unknowns only.
        crate::design::alignment_sensitivity::linearised_kernel(&alignment.unknowns).map_err(
            |e| ReportError::Flag {
                flag: "--sensitivity",
                reason: e.to_string(),
            },
        )?;
    }
    let solutions = alignment.solve().map_err(|source| ReportError::Align {
        what: loaded.origin.clone(),
        source,
    })?;
    if args.sensitivity {
        report_with_sensitivity(&loaded.origin, &alignment, &solutions)
    } else {
        report(&loaded.origin, &alignment, &solutions)
    }
}

/// The `align --json` contract: `solutions`, each with every unknown's value.
#[derive(Debug, Clone, Serialize)]
pub struct AlignmentReport {
    pub design: String,
    pub solved: Vec<&'static str>,
    pub solutions: Vec<AlignmentSolutionReport>,
    /// With --sensitivity: the method and, per solution, the derivatives; absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sensitivity: Option<AlignmentSensitivityReport>,
}

#[derive(Debug, Clone, Serialize)]
pub struct AlignmentSolutionReport {
    /// τ, then the frame inertia ix2 … iyz2 in kg·m² (physical products of inertia).
    #[serde(flatten)]
    pub values: OrderedMap<f64>,
    pub positive_definite: bool,
    /// max |ρ'_g1 det M'_g1 − τ ρ'_g2 det M'_g2| / |ρ'_g1 det M'_g1|, (B7)–(B9).
    pub residual: f64,
    /// Angle between the powertrain and frame TRA directions (Eq. 3).
    pub tra_angle_rad: f64,
}

/// Example IV with the aligned frame inertia.
#[derive(Debug, Clone, Serialize)]
pub struct AlignedReport {
    pub alignment: AlignmentReport,
    /// Which path solved the frame mounts on the aligned frame.
    #[serde(flatten)]
    pub solved_by: SolvedBy,
    pub solutions: Vec<SolutionReport>,
}

fn values_of(tau: f64, f: &Inertia) -> Vec<(String, f64)> {
    AlignmentUnknown::ALL
        .iter()
        .zip([tau, f.ix, f.iy, f.iz, f.ixy, f.ixz, f.iyz])
        .map(|(u, v)| (u.name().to_string(), v))
        .collect()
}

pub fn report(
    origin: &str,
    alignment: &Alignment,
    solutions: &[AlignedFrame],
) -> Result<AlignmentReport, ReportError> {
    let solutions = solutions
        .iter()
        .map(|s| {
            let values = values_of(s.tau, &s.frame);
            finite::check_all(
                origin,
                |i| values[i].0.clone(),
                values.iter().map(|(_, v)| v),
            )?;
            Ok(AlignmentSolutionReport {
                values: OrderedMap(values),
                positive_definite: s.positive_definite,
                residual: finite::check(origin, || "alignment residual".into(), s.residual)?,
                tra_angle_rad: finite::check(
                    origin,
                    || "TRA angle".into(),
                    crate::design::alignment::tra_angle_rad(
                        &alignment.powertrain_inertia_kg_m2,
                        &s.frame.matrix(),
                    ),
                )?,
            })
        })
        .collect::<Result<_, ReportError>>()?;
    Ok(AlignmentReport {
        design: origin.to_string(),
        solved: alignment.unknowns.iter().map(|u| u.name()).collect(),
        solutions,
        sensitivity: None,
    })
}

pub fn render(r: &AlignmentReport) -> String {
    let mut out = format!(
        "TRA alignment of {}: solved {} from (B7)–(B9); * marks the solved values\n",
        r.design,
        r.solved.join(", ")
    );
    let mut t = Table::new(
        ["solution"]
            .into_iter()
            .chain(AlignmentUnknown::ALL.iter().map(|u| u.name()))
            .chain(["pos. def.", "residual", "TRA angle [rad]"]),
    );
    for (i, s) in r.solutions.iter().enumerate() {
        t.row(
            [(i + 1).to_string()]
                .into_iter()
                .chain(s.values.0.iter().map(|(name, v)| {
                    let mark = if r.solved.contains(&name.as_str()) {
                        "*"
                    } else {
                        ""
                    };
                    format!("{mark}{}", fixed(*v, 6))
                }))
                .chain([
                    if s.positive_definite { "yes" } else { "no" }.to_string(),
                    format!("{:.1e}", s.residual),
                    format!("{:.1e}", s.tra_angle_rad),
                ]),
        );
    }
    out.push_str(&t.to_string());
    if let Some(s) = &r.sensitivity {
        out.push_str(&align_sensitivity::render(s));
    }
    out
}

/// `report` with, per solution, the sensitivities of the solved values (`--sensitivity`).
pub fn report_with_sensitivity(
    origin: &str,
    alignment: &Alignment,
    solutions: &[AlignedFrame],
) -> Result<AlignmentReport, ReportError> {
    let mut r = report(origin, alignment, solutions)?;
    r.sensitivity = Some(align_sensitivity::report(alignment, solutions)?);
    Ok(r)
}
