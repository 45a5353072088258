//! The generated closed-form kernels (`generated/kernels.rs`) applied to a `GammaDesign`.
//!
//! Every kernel input is read from the assembled model through the typed descriptor generated
//! with it (`KernelInfo::input_kinds`, read in `design::kernel_input`), so the kernel sees
//! exactly the numbers the numeric path sees; every root is then put back into the design and
//! judged by the residuals of the assembled model, not by the kernel.

use crate::assembly::{Assembled, Located, assemble, locate};
use crate::design::conditions::{
    condition_i, condition_i_scale, frame_condition, frame_condition_scale, least_squares_residuals,
};
use crate::design::kernel_input::{KernelPlan, designed_set};
use crate::design::null_space;
use crate::design::numeric::{Condition, Discarded, FrameCondition, Roots, Selection, Solution};
use crate::design::parameters::{
    GammaDesign, GammaParameter, MountSet, PrincipalStiffness, Unknown,
};
use crate::design::printed_frame::{self, PrintedFrameError};
use crate::kernels::{
    self, KernelError, KernelInfo, KernelInput, MAX_NULLITY, MAX_SOLVED, Problem, TemplateInfo,
    TemplateSolution,
};

/// Why a kernel cannot be applied to a design.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KernelApplyError {
    #[error(
        "no kernel is named `{name}`; available: {available} (details: `rollaxis solve --list-kernels`)"
    )]
    Unknown { name: String, available: String },
    #[error("kernel `{kernel}` is for {expected} mounts, the design has {found}")]
    MountCount {
        kernel: &'static str,
        expected: usize,
        found: usize,
    },
    #[error(
        "kernel `{kernel}` assumes mounts in the mounting plane (k_xy = k_xz = 0, Eq. 24), but \
         {set} mount {mount} has k_xy = {k_xy:.4e} N/m, k_xz = {k_xz:.4e} N/m: use the numeric solver"
    )]
    NotMountingPlane {
        kernel: &'static str,
        set: &'static str,
        mount: usize,
        k_xy: f64,
        k_xz: f64,
    },
    #[error(
        "kernel `{kernel}` takes K_g2,m q_TRA without its first row, which must vanish for \
         powertrain mounts in the mounting plane; it is {value:.4e} N here"
    )]
    PowertrainColumnRow1 { kernel: &'static str, value: f64 },
    #[error("kernel `{kernel}`: {reason}")]
    PrintedFrame {
        kernel: &'static str,
        reason: PrintedFrameError,
    },
    #[error("kernel input `{0}` has no value for this design (it lacks the mount)")]
    UnknownInput(&'static str),
    #[error("kernel `{kernel}`: {reason}")]
    Kernel {
        kernel: &'static str,
        reason: String,
    },
    #[error("kernel `{0}`: the linear system is singular for this design")]
    Singular(&'static str),
    #[error(
        "template kernel `{0}`: the elimination template loses rank, or its action matrix has no \
         converged Schur form, for this design (e.g. two mounts at one point)"
    )]
    TemplateSingular(&'static str),
    #[error(
        "kernel `{0}`: no real root (the quadratic in λ, or the template, has complex roots only)"
    )]
    ComplexRoots(&'static str),
    #[error("kernel `{0}`: no real positive λ_TRA")]
    NoPositiveRoot(&'static str),
    #[error(
        "kernel `{0}`: every real root with λ_TRA > 0 has a solved stiffness ≤ 0, which is no mount"
    )]
    NoMount(&'static str),
}

/// The condition a kernel problem solves.
pub fn condition_of(problem: Problem) -> Condition {
    match problem {
        Problem::ConditionI => Condition::Powertrain,
        Problem::Frame => Condition::Frame(FrameCondition::Derived),
        Problem::FramePrinted => Condition::Frame(FrameCondition::Printed),
        Problem::LeastSquares => Condition::LeastSquares,
    }
}

/// A kernel location name (`ry_m2`, `rz_b4`) as the γ it scales.
pub fn location_parameter(name: &str) -> Option<GammaParameter> {
    let g = format!("g{}", name.strip_prefix('r')?);
    g.parse().ok()
}

/// What the structure check and the input look-up need to know of a kernel, closed-form or
/// template.
#[derive(Debug, Clone, Copy)]
struct Shape {
    name: &'static str,
    problem: Problem,
    n_mounts: usize,
    inputs: &'static [&'static str],
    input_kinds: &'static [KernelInput],
}

impl Shape {
    fn of(info: &KernelInfo) -> Self {
        Self {
            name: info.name,
            problem: info.problem,
            n_mounts: info.n_mounts,
            inputs: info.inputs,
            input_kinds: info.input_kinds,
        }
    }

    fn of_template(info: &TemplateInfo) -> Self {
        Self {
            name: info.name,
            problem: info.problem,
            n_mounts: info.n_mounts,
            inputs: info.inputs,
            input_kinds: info.input_kinds,
        }
    }
}

/// A kernel principal-stiffness name (`kx_m2`, k''_x of mount 2 in N/m) as the unknown it is.
pub fn principal_stiffness(name: &str) -> Option<PrincipalStiffness> {
    PrincipalStiffness::parse(&format!("{name}_n_per_m"))
}

/// A kernel unknown name: a location (`ry_m2`) or a principal stiffness (`kx_m2`).
fn kernel_unknown(name: &str) -> Option<Unknown> {
    location_parameter(name)
        .map(Unknown::Location)
        .or_else(|| principal_stiffness(name).map(Unknown::Stiffness))
}

pub fn selection_for(problem: Problem, solved: &[&str]) -> Selection {
    Selection {
        condition: condition_of(problem),
        solved: solved.iter().filter_map(|n| kernel_unknown(n)).collect(),
    }
}

/// The selection a kernel solves, in γ.
pub fn selection_of(info: &KernelInfo) -> Selection {
    selection_for(info.problem, info.solved)
}

/// The selection a template kernel solves, in γ.
pub fn template_selection_of(info: &TemplateInfo) -> Selection {
    selection_for(info.problem, info.solved)
}

fn same_selection(selection: &Selection, problem: Problem, solved: &[&str]) -> bool {
    let mut wanted = selection.solved.clone();
    wanted.sort();
    let mut have = selection_for(problem, solved).solved;
    have.sort();
    condition_of(problem) == selection.condition && have == wanted
}

/// The kernel called `name`.
pub fn find(name: &str) -> Result<&'static KernelInfo, KernelApplyError> {
    kernels::find(name).ok_or_else(|| KernelApplyError::Unknown {
        name: name.to_string(),
        available: kernels::KERNELS
            .iter()
            .map(|k| k.name)
            .collect::<Vec<_>>()
            .join(", "),
    })
}

/// The kernel solving `selection` for `n_mounts` mounts, if one was generated.
pub fn find_for(selection: &Selection, n_mounts: usize) -> Option<&'static KernelInfo> {
    kernels::KERNELS
        .iter()
        .find(|k| k.n_mounts == n_mounts && same_selection(selection, k.problem, k.solved))
}

/// The template kernel solving `selection` for `n_mounts` mounts, if one was generated.
pub fn find_template_for(selection: &Selection, n_mounts: usize) -> Option<&'static TemplateInfo> {
    kernels::TEMPLATE_KERNELS
        .iter()
        .find(|k| k.n_mounts == n_mounts && same_selection(selection, k.problem, k.solved))
}

/// The kernel's assumption on one mount's K_mi: a mount of the designed set lies in the
/// mounting plane (k_xy = k_xz = 0, Eq. 24) unless the kernel takes those entries as inputs.
/// Mounts of the other set are not the kernel's concern. Built once per mount, checked per
/// design.
#[derive(Debug, Clone, Copy)]
pub struct MountPlaneCheck {
    designed: MountSet,
    takes_off_plane: bool,
    set: MountSet,
}

impl MountPlaneCheck {
    pub fn new(info: &'static KernelInfo, set: MountSet, mount: usize) -> Self {
        let takes_off_plane =
            KernelPlan::new(info.input_kinds, info.problem).takes_off_plane(mount);
        Self {
            designed: designed_set(info.problem),
            takes_off_plane,
            set,
        }
    }

    /// Whether the mount with K_mi = `k` (Γ_TRA) meets the assumption.
    pub fn accepts(&self, k: &nalgebra::Matrix3<f64>) -> bool {
        accepts_stiffness(self.designed, self.takes_off_plane, self.set, k)
    }
}

/// `takes_off_plane`: the kernel takes this mount's k_xy or k_xz (directly, or as principal
/// directions `dkxy_dkx` of a mount written in its principal stiffnesses).
fn accepts_stiffness(
    designed: MountSet,
    takes_off_plane: bool,
    set: MountSet,
    k: &nalgebra::Matrix3<f64>,
) -> bool {
    if set != designed || takes_off_plane {
        return true;
    }
    let scale = k.abs().max();
    k[(0, 1)].abs().max(k[(0, 2)].abs()) <= 1e-12 * scale
}

/// Checks that the design meets the kernel's structural assumptions.
fn check_applicable(
    design: &GammaDesign,
    a: &Located,
    info: Shape,
    plan: &KernelPlan,
) -> Result<(), KernelApplyError> {
    let set = designed_set(info.problem);
    let found = design.gammas(set).len();
    if found != info.n_mounts {
        return Err(KernelApplyError::MountCount {
            kernel: info.name,
            expected: info.n_mounts,
            found,
        });
    }
    let stiffness: Vec<_> = match set {
        MountSet::Powertrain => a.mounts.iter().map(|m| m.k_tra_n_per_m).collect(),
        MountSet::Frame => a.frame_mounts.iter().map(|m| m.k_tra_n_per_m).collect(),
    };
    for (i, k) in stiffness.iter().enumerate() {
        if !accepts_stiffness(set, plan.takes_off_plane(i), set, k) {
            let (k_xy, k_xz) = (k[(0, 1)], k[(0, 2)]);
            return Err(KernelApplyError::NotMountingPlane {
                kernel: info.name,
                set: match set {
                    MountSet::Powertrain => "powertrain",
                    MountSet::Frame => "frame",
                },
                mount: i + 1,
                k_xy,
                k_xz,
            });
        }
    }
    if info.problem == Problem::FramePrinted {
        printed_frame::applicable(&a.frame_mounts, &a.suspension).map_err(|reason| {
            KernelApplyError::PrintedFrame {
                kernel: info.name,
                reason,
            }
        })?;
    }
    if matches!(info.problem, Problem::Frame | Problem::FramePrinted) {
        let value = a.k_g2_m[(0, 3)];
        if value.abs() > 1e-12 * a.k_g2_m.column(3).abs().max() {
            return Err(KernelApplyError::PowertrainColumnRow1 {
                kernel: info.name,
                value,
            });
        }
    }
    Ok(())
}

/// The kernel's flat input vector for `design`, in the order of `info.inputs`.
pub fn inputs_for(
    design: &GammaDesign,
    info: &'static KernelInfo,
) -> Result<Vec<f64>, KernelApplyError> {
    shape_inputs(design, Shape::of(info))
}

fn shape_inputs(design: &GammaDesign, info: Shape) -> Result<Vec<f64>, KernelApplyError> {
    let plan = KernelPlan::new(info.input_kinds, info.problem);
    // The inputs need the located model only, not the matrices of Eq. (15).
    let a = locate(&design.system());
    check_applicable(design, &a, info, &plan)?;
    plan.values(design, &a)
        .map_err(|i| KernelApplyError::UnknownInput(info.inputs[i]))
}

/// Residual of the kernel's condition on the assembled model, relative to its terms.
fn relative_residual(problem: Problem, a: &Assembled, lambda: f64) -> f64 {
    match problem {
        Problem::ConditionI => condition_i(a, lambda).amax() / condition_i_scale(a, lambda),
        Problem::Frame => frame_condition(a, lambda).amax() / frame_condition_scale(a, lambda),
        Problem::FramePrinted => {
            let (residual, terms) = printed_frame::condition(a, lambda);
            residual.amax() / terms
        }
        // λ is fixed by P4 = λ I_x1, row 4 of (16a); the other rows are minimised, not zeroed.
        Problem::LeastSquares => condition_i(a, lambda)[3].abs() / condition_i_scale(a, lambda),
    }
}

/// Runs kernel `info` on `design`; the real positive roots ascend in λ, each checked on the
/// assembled model.
pub fn solve(
    design: &GammaDesign,
    info: &'static KernelInfo,
) -> Result<Vec<Solution>, KernelApplyError> {
    roots(design, info).map(|r| r.solutions)
}

/// [`solve`], with the count of the roots left out (a complex pair is an error, so only roots
/// with λ_TRA ≤ 0 can be).
pub fn roots(design: &GammaDesign, info: &'static KernelInfo) -> Result<Roots, KernelApplyError> {
    let inputs = shape_inputs(design, Shape::of(info))?;
    let out = (info.eval)(&inputs).map_err(|e| KernelApplyError::Kernel {
        kernel: info.name,
        reason: e.to_string(),
    })?;
    if out.singular {
        return Err(KernelApplyError::Singular(info.name));
    }
    if out.complex_roots {
        return Err(KernelApplyError::ComplexRoots(info.name));
    }
    let selection = selection_of(info);
    let null_space_positions = match info.null_space {
        Some(basis_of) => {
            let mut basis = [[0.0; MAX_SOLVED]; MAX_NULLITY];
            match basis_of(&inputs, &mut basis) {
                Ok(true) => Some(basis),
                _ => None,
            }
        }
        None => None,
    };
    let mut solutions = Vec::new();
    let mut non_positive = 0;
    for (lambda, positions) in out.roots() {
        if lambda <= 0.0 {
            non_positive += 1;
            continue;
        }
        let (candidate, gammas, a) = place(design, &selection, positions);
        // In γ the kernel's basis (in metres) is no longer orthonormal; the canonical basis of
        // its span is what the numeric solver reports too.
        let null_space: Vec<Vec<f64>> = null_space_positions
            .map(|basis| {
                let in_gamma: Vec<Vec<f64>> = basis[..info.nullity]
                    .iter()
                    .map(|row| {
                        selection
                            .solved
                            .iter()
                            .zip(row)
                            .map(|(p, r)| r / design.metres_per_gamma(*p))
                            .collect()
                    })
                    .collect();
                null_space::canonical(&in_gamma)
            })
            .unwrap_or_default();
        solutions.push(Solution {
            lambda,
            solved: gammas,
            max_residual: relative_residual(info.problem, &a, lambda),
            rank: info.rank,
            nullity: info.nullity,
            null_space,
            objective: (info.problem == Problem::LeastSquares)
                .then(|| 0.5 * least_squares_residuals(&a, lambda).norm_squared()),
            design: candidate,
        });
    }
    if solutions.is_empty() {
        return Err(KernelApplyError::NoPositiveRoot(info.name));
    }
    Ok(Roots {
        solutions,
        discarded: Discarded {
            complex: 0,
            non_positive,
        },
    })
}

/// The design with the solved `values` in place (locations in metres, stiffnesses in N/m), the
/// unknowns as the selection reports them (γ, N/m), and its model.
fn place(
    design: &GammaDesign,
    selection: &Selection,
    values: &[f64],
) -> (GammaDesign, Vec<f64>, Assembled) {
    let mut candidate = design.clone();
    let mut gammas = Vec::with_capacity(values.len());
    for (p, r) in selection.solved.iter().zip(values) {
        let gamma = r / design.metres_per_gamma(*p);
        candidate.set(*p, gamma);
        gammas.push(gamma);
    }
    let a = assemble(&candidate.system());
    (candidate, gammas, a)
}

/// The template kernel's flat input vector for `design`, in the order of `info.inputs`.
pub fn template_inputs_for(
    design: &GammaDesign,
    info: &'static TemplateInfo,
) -> Result<Vec<f64>, KernelApplyError> {
    shape_inputs(design, Shape::of_template(info))
}

/// Runs template kernel `info` on `design`: every real positive root, ascending in λ, each
/// checked on the assembled model.
pub fn template_roots(
    design: &GammaDesign,
    info: &'static TemplateInfo,
) -> Result<Roots, KernelApplyError> {
    let inputs = template_inputs_for(design, info)?;
    template_roots_of(design, info, (info.eval)(&inputs))
}

/// [`template_roots`] from the kernel's result `out` for `design`'s inputs (one design of a
/// batched call, say).
pub fn template_roots_of(
    design: &GammaDesign,
    info: &'static TemplateInfo,
    out: Result<TemplateSolution, KernelError>,
) -> Result<Roots, KernelApplyError> {
    let selection = template_selection_of(info);
    let mut solutions = Vec::new();
    let discarded = for_each_template_root(info, &selection, out, |lambda, values| {
        let (candidate, gammas, a) = place(design, &selection, values);
        solutions.push(Solution {
            lambda,
            solved: gammas,
            max_residual: relative_residual(info.problem, &a, lambda),
            // Isolated solutions of a square system: the Jacobian has full rank generically.
            rank: info.solved.len(),
            nullity: 0,
            null_space: Vec::new(),
            objective: None,
            design: candidate,
        });
    })?;
    Ok(Roots {
        solutions,
        discarded,
    })
}

/// Calls `each(λ, values)` for every root of the template kernel's answer `out` that
/// [`template_roots_of`] keeps (λ > 0, every solved stiffness > 0), in the kernel's order;
/// `values` are the kernel's own (metres for a location, N/m for a stiffness, in the order of
/// `selection.solved`). A sweep row needs only these, not the root put back into the design
/// and judged on the assembled model, which costs several times the kernel.
pub fn for_each_template_root(
    info: &'static TemplateInfo,
    selection: &Selection,
    out: Result<TemplateSolution, KernelError>,
    mut each: impl FnMut(f64, &[f64]),
) -> Result<Discarded, KernelApplyError> {
    let out = out.map_err(|e| KernelApplyError::Kernel {
        kernel: info.name,
        reason: e.to_string(),
    })?;
    if out.singular {
        return Err(KernelApplyError::TemplateSingular(info.name));
    }
    let mut kept = 0;
    let mut non_positive = 0;
    let mut no_mounts = 0;
    for (lambda, values) in out.roots() {
        // A stiffness ≤ 0 is no mount, as λ ≤ 0 is no roll mode (the numeric solver's rule).
        let no_mount = selection
            .solved
            .iter()
            .zip(values)
            .any(|(u, v)| matches!(u, Unknown::Stiffness(_)) && *v <= 0.0);
        if lambda <= 0.0 {
            non_positive += 1;
            continue;
        }
        if no_mount {
            no_mounts += 1;
            continue;
        }
        each(lambda, values);
        kept += 1;
    }
    if kept == 0 {
        if out.n_roots == 0 && out.n_complex > 0 {
            return Err(KernelApplyError::ComplexRoots(info.name));
        }
        if no_mounts > 0 {
            return Err(KernelApplyError::NoMount(info.name));
        }
        return Err(KernelApplyError::NoPositiveRoot(info.name));
    }
    // `solve` reports both kinds as non-positive roots.
    Ok(Discarded {
        complex: out.n_complex,
        non_positive: non_positive + no_mounts,
    })
}
