//! A sweep set up from its request: the axes and sampling, the plan (preset, kernel or
//! selection on a design), the evaluator and the row maker, all checked before the first design
//! is solved; and its rows in memory as Arrow batches (the Python package's `sweep`).

use std::path::PathBuf;

use arrow_array::RecordBatch;

use crate::design;
use crate::design::numeric::{Condition, FrameCondition, Selection};
use crate::design::parameters::Unknown;
use crate::design_file::plausible::{finite, short};
use crate::model::System;
use crate::output::atomic::OutputError;
use crate::sweep::design_rows::RowMaker;
use crate::sweep::evaluator::DesignEvaluator;
use crate::sweep::feasibility::{Bounds, Feasibility};
use crate::sweep::file::Format;
use crate::sweep::kernel_evaluator::KernelSetupError;
use crate::sweep::parameter::SweepParameter;
use crate::sweep::plane::Plane;
use crate::sweep::provenance::Provenance;
use crate::sweep::run::Sweep;
use crate::sweep::setup::{self, Plan};
use crate::sweep::shard::Shard;
use crate::sweep::space::{DesignSpace, Sampling, SweepAxis};
use crate::sweep::top::RankBy;

use super::error::ReportError;
use super::loaded::{self, Loaded};

/// A sweep as `rollaxis sweep` reads it from its flags (the options of the run itself, such as
/// resuming, are the command's).
#[derive(Debug, Clone, Default)]
pub struct SweepRequest {
    /// A generated kernel by name, applied to the design.
    pub kernel: Option<String>,
    /// One of the paper's examples with its inputs: 2, 3 or 4.
    pub preset: Option<u8>,
    /// The condition of a selection, with `solved`.
    pub condition: Option<Condition>,
    /// The unknowns to solve per design: locations γ and principal stiffnesses (N/m).
    pub solved: Vec<Unknown>,
    /// γ or principal stiffnesses (N/m) of the design set before the sweep.
    pub fix: Vec<(Unknown, f64)>,
    /// The numeric solver instead of the kernel.
    pub numeric: bool,
    /// The swept parameters, `name=lo:hi:count` for a grid, `name=lo:hi` with `random` or `lhs`.
    pub vary: Vec<String>,
    /// N designs drawn uniformly from the ranges.
    pub random: Option<u64>,
    /// N designs by Latin-hypercube sampling of the ranges.
    pub lhs: Option<u64>,
    /// Seed of `random` and `lhs`.
    pub seed: u64,
    /// `lo:hi`: feasible only when every solved γ lies in it; `name=lo:hi`: when the solved γ
    /// or principal stiffness (N/m) `name` does (instead of the γ range for that γ).
    pub bounds: Vec<String>,
    /// The decoupling score per root.
    pub score: bool,
    /// The file every row goes to (.csv or .parquet); it decides the format.
    pub out: Option<PathBuf>,
    /// The heat maps of a grid over two parameters (PNG).
    pub plot: Option<PathBuf>,
    /// Keep the K best feasible roots.
    pub top: Option<usize>,
    /// Rank `top` by the score or by Ω_TRA.
    pub by: Option<By>,
    /// `k/n`: compute only part k of n of the designs.
    pub shard: Option<String>,
    /// The reading of the frame condition (31) for `--preset 4` and `--condition frame`: the
    /// model's or the print's; the print's when `None`, as `solve` reads it.
    pub frame_condition: Option<FrameCondition>,
}

/// What `top` ranks by.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum By {
    Score,
    Omega,
}

fn flag(flag: &'static str, reason: impl ToString) -> ReportError {
    ReportError::Flag {
        flag,
        reason: reason.to_string(),
    }
}

/// `lo:hi`, finite, lo ≤ hi; `Err` is the reason.
fn parse_range(text: &str) -> Result<(f64, f64), String> {
    let parts: Vec<&str> = text.split(':').collect();
    match parts[..] {
        [lo, hi] => {
            let (lo, hi) = (finite(lo)?, finite(hi)?);
            if lo > hi {
                return Err(format!("empty range {}:{} (lo > hi)", short(lo), short(hi)));
            }
            Ok((lo, hi))
        }
        _ => Err(format!("expected lo:hi, got `{text}`")),
    }
}

/// `--bounds`, each `LO:HI` (every solved γ; at most once) or `NAME=LO:HI` (one solved γ or
/// principal stiffness in N/m). Whether each name is solved is the plan's to check.
pub fn parse_bounds_list(texts: &[String]) -> Result<Bounds, ReportError> {
    let mut bounds = Bounds::default();
    for text in texts {
        match text.split_once('=') {
            Some((name, range)) => {
                let name: Unknown = name
                    .trim()
                    .parse()
                    .map_err(|e| flag("--bounds", format!("`{text}`: {e}")))?;
                let range =
                    parse_range(range).map_err(|e| flag("--bounds", format!("`{text}`: {e}")))?;
                bounds.named.push((name, range));
            }
            None if bounds.gamma.is_some() => {
                return Err(flag(
                    "--bounds",
                    format!(
                        "`{text}`: a second LO:HI range for every solved γ; name the parameter (NAME=LO:HI)"
                    ),
                ));
            }
            None => bounds.gamma = Some(parse_range(text).map_err(|e| flag("--bounds", e))?),
        }
    }
    Ok(bounds)
}

/// The plausible magnitude of a swept value (`design_file::plausible`), so that no grid step
/// overflows and no design leaves the ranges a design file may have.
fn check_axis_range(axis: &SweepAxis) -> Result<(), ReportError> {
    for v in [axis.lo, axis.hi] {
        axis.parameter
            .check_plausible(v)
            .map_err(|reason| flag("--vary", format!("`{}`: {reason}", axis.parameter)))?;
    }
    Ok(())
}

pub fn plan(args: &SweepRequest, design: Option<&Loaded>) -> Result<Plan, ReportError> {
    let plan = match (&args.kernel, args.preset) {
        (_, Some(n)) => {
            if design.is_some() {
                return Err(flag(
                    "--preset",
                    "a preset brings its own design; leave out --design or use --kernel",
                ));
            }
            setup::preset(n)
        }
        (Some(name), None) if crate::kernels::find(name).is_none() => {
            match crate::kernels::find_template(name) {
                Some(info) => {
                    let selection = design::kernel::template_selection_of(info);
                    let (system, origin) = fixed_system(args, design, &selection)?;
                    setup::template_on(info, system, origin)
                }
                None => {
                    let available = crate::kernels::KERNELS
                        .iter()
                        .map(|k| k.name)
                        .chain(crate::kernels::TEMPLATE_KERNELS.iter().map(|k| k.name))
                        .collect::<Vec<_>>()
                        .join(", ");
                    let unknown = design::kernel::KernelApplyError::Unknown {
                        name: name.clone(),
                        available,
                    };
                    return Err(KernelSetupError::from(unknown).into());
                }
            }
        }
        (Some(name), None) => {
            let info = design::kernel::find(name).map_err(KernelSetupError::from)?;
            let (system, origin) = fixed_system(args, design, &design::kernel::selection_of(info))?;
            setup::kernel_on(name, system, origin)
        }
        (None, None) => {
            let Some(condition) = args.condition else {
                return Err(flag(
                    "--kernel",
                    "give --kernel NAME, --preset N, or --condition with --solved",
                ));
            };
            let selection = Selection {
                condition,
                solved: args.solved.clone(),
            };
            let (system, origin) = fixed_system(args, design, &selection)?;
            setup::selection_on(selection, system, origin)
        }
    };
    read_frame_condition(plan?, args)
}

/// `--frame-condition` applied as `solve` applies it ([`super::solve::frame_reading`]); a
/// named kernel's plan already has the kernel's own reading.
fn read_frame_condition(plan: Plan, args: &SweepRequest) -> Result<Plan, ReportError> {
    let named = match (args.preset, &args.kernel) {
        (None, Some(name)) => Some((name.as_str(), plan.selection.condition)),
        _ => None,
    };
    let reading =
        super::solve::frame_reading(plan.selection.condition, named, args.frame_condition)?;
    Ok(match reading {
        Some(frame) if named.is_none() => plan.read_frame_condition(frame),
        _ => plan,
    })
}

/// --design (or the embedded one) with --fix applied, as `solve` applies it, and its origin.
fn fixed_system(
    args: &SweepRequest,
    design: Option<&Loaded>,
    selection: &Selection,
) -> Result<(System, String), ReportError> {
    let embedded;
    let loaded = match design {
        Some(l) => l,
        None => {
            embedded = loaded::load(None)?;
            &embedded
        }
    };
    if args.fix.is_empty() {
        return Ok((loaded.design.system.clone(), loaded.origin.clone()));
    }
    let mut gamma = loaded.gamma_design()?;
    super::solve::apply_fixes(&mut gamma, selection, &args.fix, None)?;
    Ok((gamma.system(), loaded.origin.clone()))
}

/// `--plot` needs a grid over two parameters and a PNG path that is not a directory.
fn check_plot(path: &std::path::Path, space: &DesignSpace) -> Result<(), ReportError> {
    if space.sampling() != Sampling::Grid || Plane::axes(space.axes()).is_none() {
        return Err(flag(
            "--plot",
            "heat maps need a grid over exactly two parameters, 2 or more points each \
             (--vary a=lo:hi:n --vary b=lo:hi:m, no --random or --lhs)",
        ));
    }
    check_png(path)
}

/// A plot destination: a `.png` name that is not a directory.
pub fn check_png(path: &std::path::Path) -> Result<(), ReportError> {
    let png = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if !png {
        return Err(OutputError::new(path, "the plot file name must end in .png").into());
    }
    if path.is_dir() {
        return Err(OutputError::new(path, "it is a directory").into());
    }
    Ok(())
}

/// A sweep set up from its flags, checked completely before anything is computed.
pub struct Prepared {
    pub space: DesignSpace,
    pub shard: Shard,
    pub bounds: Bounds,
    pub format: Option<Format>,
    pub plan: Plan,
    pub swept: Vec<SweepParameter>,
    pub evaluator: Box<dyn DesignEvaluator>,
    pub rows: RowMaker,
    pub score: bool,
    pub top_by: Option<RankBy>,
}

/// The `--vary` axes, each within the plausible range of its parameter.
pub fn axes(vary: &[String]) -> Result<Vec<SweepAxis>, ReportError> {
    let axes: Vec<SweepAxis> = vary
        .iter()
        .map(|s| s.parse::<SweepAxis>())
        .collect::<Result<_, _>>()?;
    axes.iter().try_for_each(check_axis_range)?;
    Ok(axes)
}

pub fn prepare(args: &SweepRequest, design: Option<&Loaded>) -> Result<Prepared, ReportError> {
    let axes = axes(&args.vary)?;
    let sampling = match (args.random, args.lhs) {
        (Some(count), _) => Sampling::Random {
            count,
            seed: args.seed,
        },
        (None, Some(count)) => Sampling::LatinHypercube {
            count,
            seed: args.seed,
        },
        (None, None) => Sampling::Grid,
    };
    let space = DesignSpace::new(axes, sampling)?;
    let shard = match &args.shard {
        Some(s) => s.parse::<Shard>()?,
        None => Shard::WHOLE,
    };
    let bounds = parse_bounds_list(&args.bounds)?;
    let format = args.out.as_deref().map(Format::from_path).transpose()?;
    if let Some(path) = &args.plot {
        check_plot(path, &space)?;
    }
    let plan = plan(args, design)?;
    let swept: Vec<SweepParameter> = space.axes().iter().map(|a| a.parameter).collect();
    let variation = plan.variation(swept.clone())?;
    let evaluator = plan.evaluator(args.numeric, &variation)?;
    let score = args.score || args.by == Some(By::Score);
    let feasibility = Feasibility::new(&plan.design, &swept, evaluator.solved(), bounds.clone())?;
    let rows = RowMaker::new(feasibility, evaluator.solved(), &variation, score);
    let top_by = args.top.map(|_| match args.by {
        Some(By::Score) => RankBy::Score,
        Some(By::Omega) => RankBy::Omega,
        None if score => RankBy::Score,
        None => RankBy::Omega,
    });
    Ok(Prepared {
        space,
        shard,
        bounds,
        format,
        plan,
        swept,
        evaluator,
        rows,
        score,
        top_by,
    })
}

impl Prepared {
    pub fn sweep(&self) -> Sweep<'_> {
        Sweep {
            evaluator: self.evaluator.as_ref(),
            rows: &self.rows,
            space: &self.space,
            range: self.shard.range(self.space.len()),
        }
    }

    /// How the rows were made, for the Parquet file's and the Arrow table's metadata.
    pub fn provenance(&self, command_line: String) -> Provenance {
        Provenance {
            command_line,
            sampling: self.space.sampling(),
            design_name: self.plan.origin.clone(),
            design: self.plan.design.system(),
            solver: self.evaluator.name().to_string(),
        }
    }
}

/// The rows of a sweep in memory (the Python package's `sweep`): the Arrow batches of the
/// Parquet file's schema, with its metadata; with --top only the ranked rows, best first.
pub fn table(
    args: &SweepRequest,
    design: Option<&Loaded>,
    command_line: String,
) -> Result<Vec<RecordBatch>, ReportError> {
    let prepared = prepare(args, design)?;
    let sweep = prepared.sweep();
    let metadata = prepared.provenance(command_line).key_values();
    let top = args.top.zip(prepared.top_by);
    sweep.table(top, metadata).map_err(ReportError::SweepTable)
}
