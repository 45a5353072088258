//! `rollaxis align`: the flags of a TRA alignment and its solve (`report::align` reports and
//! renders it).

use clap::Args;
use rollaxis::design::alignment::{Alignment, AlignmentUnknown, Inertia};
use rollaxis::design_file::plausible::short;

pub use rollaxis::report::align::*;

use super::CliError;
use super::loaded::Loaded;
use super::values;

#[derive(Debug, Args)]
pub struct AlignArgs {
    /// The three unknowns, comma-separated: tau, ix2, iy2, iz2, ixy2, ixz2, iyz2 (frame inertia in
    /// kg·m², physical products of inertia; τ dimensionless).
    #[arg(long, value_name = "A,B,C", value_delimiter = ',', required = true)]
    pub solve: Vec<AlignmentUnknown>,
    /// Give a value that is not solved (repeatable): the frame inertia entries default to the
    /// design's, tau has no default.
    #[arg(long = "fix", value_name = "NAME=VALUE", value_parser = values::assignment::<AlignmentUnknown>)]
    pub fix: Vec<(AlignmentUnknown, f64)>,
    /// Also report, per solution, ∂(solved)/∂p for every fixed inertia entry of both bodies,
    /// from the generated alignment kernel's linearised (30a–c), sorted by relative size.
    #[arg(long)]
    pub sensitivity: bool,
}

pub fn run(loaded: &Loaded, args: &AlignArgs) -> Result<AlignmentReport, CliError> {
    let flag = |reason: String| CliError::Flag {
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
        let fix_error = |reason: String| CliError::Flag {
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
        let range = &rollaxis::design_file::plausible::INERTIA_KG_M2;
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
        rollaxis::design::alignment_sensitivity::linearised_kernel(&alignment.unknowns).map_err(
            |e| CliError::Flag {
                flag: "--sensitivity",
                reason: e.to_string(),
            },
        )?;
    }
    let solutions = alignment.solve().map_err(|source| CliError::Align {
        what: loaded.origin.clone(),
        source,
    })?;
    if args.sensitivity {
        report_with_sensitivity(&loaded.origin, &alignment, &solutions)
    } else {
        report(&loaded.origin, &alignment, &solutions)
    }
}
