//! `rollaxis solve`: a fixed/solved selection of mount locations γ on a design, by a paper
//! preset, by condition and parameter names, or by kernel name; kernel first when one was
//! generated for the selection, every kernel answer cross-checked by the numeric solver, every
//! real root reported with its residual on the assembled model.

use std::path::PathBuf;

use serde::Serialize;

use crate::design::kernel;
use crate::design::numeric::{Condition, FrameCondition, Selection};
use crate::design::parameters::{GammaDesign, GammaParameter, MountSet, Unknown};
use crate::design::presets::{self, Preset};
use crate::design::solver::{self, SolveError, Solved};
use crate::design_file::Design;
use crate::design_file::plausible::short;
use crate::kernels::{self, KernelInfo};
use crate::model::Axis;

use super::error::ReportError;
use super::loaded::Loaded;
use super::saved_design;
use super::sensitivity::{self, SensitivityReport};
use super::solution::{self, SolutionReport, SolvedBy};
use super::table::Table;

/// A selection to solve on a design, as `rollaxis solve` reads it from its flags.
#[derive(Debug, Clone, Default)]
pub struct SolveRequest {
    /// One of the paper's selections: 2 (Example II), 3 (Example III), 4 (Example IV, on the
    /// lowest Example II root).
    pub preset: Option<u32>,
    /// A generated closed-form kernel by name: its selection on the design.
    pub kernel: Option<String>,
    /// The condition to satisfy: powertrain (16a), frame (31a–e) or least-squares (Appendix A).
    pub condition: Option<Condition>,
    /// The reading of the frame condition (31a–e) for the frame condition and preset 4: printed
    /// (the default) or derived.
    pub frame_condition: Option<FrameCondition>,
    /// The unknowns to solve besides λ: locations γ and principal stiffnesses (N/m).
    pub solved: Vec<Unknown>,
    /// γ or principal stiffnesses (N/m) set before solving.
    pub fix: Vec<(Unknown, f64)>,
    /// Least squares: a member of the family of equally good designs, by its coefficients along
    /// the null-space basis; λ_TRA is solved again for it.
    pub family: Vec<f64>,
    /// The numeric solver even where a generated kernel solves the selection.
    pub numeric: bool,
    /// Range of acceptable γ: fixed values must lie in it, solved values outside it are flagged.
    pub bounds: Option<(f64, f64)>,
    /// Write the solved layout of the lowest root (or of `root`) as a design file.
    pub save_design: Option<PathBuf>,
    /// The root `save_design` writes: 0 is the lowest Ω_TRA.
    pub root: Option<usize>,
    /// Per root, the derivatives of Ω_TRA and of the solved values in every fixed parameter.
    pub sensitivity: bool,
}

/// The selection's frame condition read as `--frame-condition` asks ([`frame_reading`]).
fn with_frame_condition(
    mut preset: Preset,
    args: &SolveRequest,
    kernel: Option<&KernelInfo>,
) -> Result<Preset, ReportError> {
    let named = kernel.map(|info| (info.name, kernel::condition_of(info.problem)));
    if let Some(frame) = frame_reading(preset.selection.condition, named, args.frame_condition)? {
        preset.selection.condition = Condition::Frame(frame);
    }
    Ok(preset)
}

/// The reading of the frame condition (31) that `--frame-condition` (`chosen`) asks of a
/// selection of `condition`: `None` for another condition, where the flag is refused; a named
/// kernel's own reading (`kernel`: its name and condition), where the flag is refused when it
/// names the other one; otherwise the chosen reading, printed by default.
pub(super) fn frame_reading(
    condition: Condition,
    kernel: Option<(&str, Condition)>,
    chosen: Option<FrameCondition>,
) -> Result<Option<FrameCondition>, ReportError> {
    let Condition::Frame(_) = condition else {
        return match chosen {
            Some(_) => Err(flag(
                "--frame-condition",
                format!(
                    "applies to the frame condition (--condition frame, --preset 4), not to the {} \
                     condition",
                    condition.name()
                ),
            )),
            None => Ok(None),
        };
    };
    match (kernel, chosen) {
        (Some((name, Condition::Frame(own))), Some(chosen)) if own != chosen => Err(flag(
            "--frame-condition",
            format!(
                "kernel `{name}` solves the {} frame condition, not the {} one: drop one of \
                 --kernel, --frame-condition",
                own.name(),
                chosen.name()
            ),
        )),
        (Some((_, Condition::Frame(own))), _) => Ok(Some(own)),
        (_, chosen) => Ok(Some(chosen.unwrap_or_default())),
    }
}

/// The `solve --json` contract: `example` (the preset, or null), `solutions` ascending by
/// omega_hz.
#[derive(Debug, Serialize)]
pub struct SolveReport {
    pub example: Option<u32>,
    pub design: String,
    pub condition: &'static str,
    /// For the frame condition: `derived` or `printed`; else null.
    pub frame_condition: Option<&'static str>,
    pub solved: Vec<String>,
    #[serde(flatten)]
    pub solved_by: SolvedBy,
    /// With --family: the member's coefficients along the null-space basis; null for the
    /// minimum-norm solutions.
    pub family: Option<Vec<f64>>,
    pub solutions: Vec<SolutionReport>,
    /// The design file written by --save-design, else null.
    pub saved_design: Option<PathBuf>,
    /// With --sensitivity: the method and, per root, the derivatives; absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sensitivity: Option<SensitivityReport>,
    /// The solved layout of each root, in the order of `solutions`.
    #[serde(skip)]
    pub layouts: Vec<Design>,
    #[serde(skip)]
    set: MountSet,
}

fn flag(flag: &'static str, reason: String) -> ReportError {
    ReportError::Flag { flag, reason }
}

/// The preset, the kernel's or the named selection, before `--fix`.
fn selection(
    loaded: &Loaded,
    args: &SolveRequest,
    kernel: Option<&KernelInfo>,
) -> Result<Preset, ReportError> {
    let base = loaded.gamma_design()?;
    if let Some(info) = kernel {
        return Ok(Preset {
            design: base,
            selection: kernel::selection_of(info),
        });
    }
    let Some(n) = args.preset else {
        let Some(condition) = args.condition else {
            return Err(flag(
                "--condition",
                "give --preset N, or --condition with --solved".into(),
            ));
        };
        if args.solved.is_empty() {
            return Err(flag(
                "--solved",
                "name the γ to solve, e.g. --solved gy_m2,gy_m4,gz_m2,gz_m4".into(),
            ));
        }
        return Ok(Preset {
            design: base,
            selection: Selection {
                condition,
                solved: args.solved.clone(),
            },
        });
    };
    match n {
        2 => Ok(presets::example_ii_on(&base)),
        3 => Ok(presets::example_iii_on(&base)),
        _ => {
            let ii =
                presets::example_iv_powertrain_on(&base).map_err(|source| ReportError::Solve {
                    what: format!("{}: Example II, which preset 4 builds on", loaded.origin),
                    source,
                })?;
            Ok(presets::example_iv(&ii))
        }
    }
}

/// `--fix NAME=VALUE` on `design`: refused for a solved unknown, a repeated name, a stiffness
/// that is not positive, a γ outside `bounds` and a mount the design does not have.
pub fn apply_fixes(
    design: &mut GammaDesign,
    selection: &Selection,
    fix: &[(Unknown, f64)],
    bounds: Option<(f64, f64)>,
) -> Result<(), ReportError> {
    for (i, (p, v)) in fix.iter().enumerate() {
        if selection.solved.contains(p) {
            return Err(flag(
                "--fix",
                format!("`{p}` is also solved: a parameter is either fixed or solved"),
            ));
        }
        if fix[..i].iter().any(|(q, _)| q == p) {
            return Err(flag("--fix", format!("`{p}` is fixed twice")));
        }
        if matches!(p, Unknown::Stiffness(_)) && *v <= 0.0 {
            return Err(flag(
                "--fix",
                format!(
                    "{p} = {} is out of range: a stiffness must be positive",
                    short(*v)
                ),
            ));
        }
        if let Some((lo, hi)) = bounds
            && p.location().is_some()
            && !(lo..=hi).contains(v)
        {
            return Err(flag(
                "--fix",
                format!(
                    "{p} = {} is out of range: outside --bounds {}:{}",
                    short(*v),
                    short(lo),
                    short(hi)
                ),
            ));
        }
        if design.set(*p, *v).is_none() {
            return Err(flag(
                "--fix",
                format!("parameter `{p}` does not exist in this design"),
            ));
        }
    }
    Ok(())
}

/// `--bounds` refuses fixed values outside the range, wherever they come from (a preset, the
/// design file, `--fix`): every γ of the solved mount set that is not solved (the first mount is
/// the reference, γ = 1 by definition, Eq. 25). `source` says where the values were fixed.
fn check_fixed_bounds(
    source: &str,
    design: &GammaDesign,
    selection: &Selection,
    (lo, hi): (f64, f64),
) -> Result<(), ReportError> {
    let Some((set, _)) = selection.solved.first().map(|p| p.mount()) else {
        return Ok(());
    };
    for (mount, gamma) in design.gammas(set).iter().enumerate().skip(1) {
        for (axis, &v) in Axis::ALL.into_iter().zip(gamma.iter()) {
            let p = GammaParameter { set, mount, axis };
            if !selection.solved.contains(&Unknown::Location(p)) && !(lo..=hi).contains(&v) {
                return Err(flag(
                    "--bounds",
                    format!(
                        "{p} = {} (fixed by {source}) is outside --bounds {}:{}; \
                         widen the range or --fix {p} inside it",
                        short(v),
                        short(lo),
                        short(hi)
                    ),
                ));
            }
        }
    }
    Ok(())
}

fn named_kernel(name: &str) -> Result<&'static KernelInfo, ReportError> {
    crate::design::kernel::find(name).map_err(|e| ReportError::Solve {
        what: "--kernel".into(),
        source: SolveError::Kernel(e),
    })
}

/// The selection of `args` on `loaded`, solved: the design before solving (with --fix), the
/// selection, the solutions and the description used in messages.
pub fn solve_selection(
    loaded: &Loaded,
    args: &SolveRequest,
) -> Result<(GammaDesign, Selection, Solved, String), ReportError> {
    let kernel = args.kernel.as_deref().map(named_kernel).transpose()?;
    let Preset {
        mut design,
        selection,
    } = with_frame_condition(selection(loaded, args, kernel)?, args, kernel)?;
    apply_fixes(&mut design, &selection, &args.fix, args.bounds)?;
    if let Some(bounds) = args.bounds {
        let source = match args.preset {
            Some(n) => format!("preset {n}"),
            None => loaded.origin.clone(),
        };
        check_fixed_bounds(&source, &design, &selection, bounds)?;
    }
    let names: Vec<String> = selection.solved.iter().map(|p| p.to_string()).collect();
    let what = format!(
        "{}: {} condition, solving {}",
        loaded.origin,
        selection.condition.name(),
        names.join(", ")
    );
    let solved: Solved = match kernel {
        _ if !args.family.is_empty() => solver::solve_family(&design, &selection, &args.family),
        _ if args.numeric => solver::solve_numeric(&design, &selection),
        Some(info) => solver::solve_with(&design, info, true),
        None => solver::solve(&design, &selection, true),
    }
    .map_err(|source| ReportError::Solve {
        what: what.clone(),
        source,
    })?;
    Ok((design, selection, solved, what))
}

pub fn run(loaded: &Loaded, args: &SolveRequest) -> Result<SolveReport, ReportError> {
    let (design, selection, solved, what) = solve_selection(loaded, args)?;
    let names: Vec<String> = selection.solved.iter().map(|p| p.to_string()).collect();
    let sensitivity = args
        .sensitivity
        .then(|| sensitivity::report(&design, &selection, &solved.solutions, &solved.backend))
        .transpose()?;
    let solutions = solved
        .solutions
        .iter()
        .map(|s| solution::report(&what, &selection, s, args.bounds))
        .collect::<Result<Vec<_>, _>>()?;
    let label = format!(
        "{}, {} condition",
        loaded.design.name,
        selection.condition.name()
    );
    let layouts: Vec<Design> = solved
        .solutions
        .iter()
        .enumerate()
        .map(|(k, s)| saved_design::root_design(&label, k, &s.design))
        .collect();
    let saved_design = args
        .save_design
        .as_deref()
        .map(|path| {
            let k = args.root.unwrap_or(0);
            let root = layouts.get(k).ok_or_else(|| {
                flag(
                    "--root",
                    format!(
                        "there is no root {k}: {} root(s), 0 is the lowest",
                        layouts.len()
                    ),
                )
            })?;
            saved_design::save(path, root, &loaded.origin)
        })
        .transpose()?;
    Ok(SolveReport {
        example: args.preset,
        design: loaded.design.name.clone(),
        condition: selection.condition.name(),
        frame_condition: match selection.condition {
            Condition::Frame(f) => Some(f.name()),
            _ => None,
        },
        solved: names,
        solved_by: SolvedBy::of(&solved),
        family: (!args.family.is_empty()).then(|| args.family.clone()),
        solutions,
        saved_design,
        sensitivity,
        layouts,
        set: solution::solved_set(&selection),
    })
}

pub fn render(r: &SolveReport) -> String {
    let condition = match r.frame_condition {
        Some(f) => format!("{} ({f})", r.condition),
        None => r.condition.to_string(),
    };
    let mut out = format!(
        "{}: {} condition, solved {} and λ_TRA: {} real root(s), ascending\n",
        r.design,
        condition,
        r.solved.join(", "),
        r.solutions.len()
    );
    out.push_str(&r.solved_by.render());
    if let Some(c) = &r.family {
        let text: Vec<String> = c.iter().map(|v| v.to_string()).collect();
        out.push_str(&format!(
            "Family member [{}] along the null-space directions below, λ_TRA solved again for it\n",
            text.join(", ")
        ));
    }
    out.push_str(&solution::render(&r.solutions, r.set));
    if let Some(s) = &r.sensitivity {
        out.push_str(&sensitivity::render(s));
    }
    if let Some(path) = &r.saved_design {
        out.push_str(&format!("wrote {}\n", path.display()));
    }
    out
}

/// `solve --list-kernels`: what each generated kernel solves.
#[derive(Debug, Serialize)]
pub struct KernelListing {
    pub kernels: Vec<KernelEntry>,
}

#[derive(Debug, Serialize)]
pub struct KernelEntry {
    pub name: &'static str,
    pub condition: &'static str,
    /// For a frame kernel: the reading of (31a–e) it solves, `derived` or `printed`; else null.
    pub frame_condition: Option<&'static str>,
    pub equations: &'static str,
    pub mounts: usize,
    pub solved: Vec<String>,
    pub rank: usize,
    pub nullity: usize,
}

pub fn list_kernels() -> KernelListing {
    KernelListing {
        kernels: kernels::KERNELS
            .iter()
            .map(|k| KernelEntry {
                name: k.name,
                condition: kernel::condition_of(k.problem).name(),
                frame_condition: match kernel::condition_of(k.problem) {
                    Condition::Frame(f) => Some(f.name()),
                    _ => None,
                },
                equations: k.equations,
                mounts: k.n_mounts,
                solved: kernel::selection_of(k)
                    .solved
                    .iter()
                    .map(|p| p.to_string())
                    .collect(),
                rank: k.rank,
                nullity: k.nullity,
            })
            .collect(),
    }
}

pub fn render_kernels(l: &KernelListing) -> String {
    let mut t = Table::new([
        "kernel",
        "condition",
        "mounts",
        "solved (and λ)",
        "rank",
        "nullity",
    ]);
    for k in &l.kernels {
        t.row([
            k.name.to_string(),
            match k.frame_condition {
                Some(f) => format!("{} ({f})", k.condition),
                None => k.condition.to_string(),
            },
            k.mounts.to_string(),
            k.solved.join(", "),
            k.rank.to_string(),
            k.nullity.to_string(),
        ]);
    }
    t.to_string()
}
