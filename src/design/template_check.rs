//! Template kernels against the numeric solver on random designs of the kernel's structure:
//! the comparison behind `tests/template_kernels.rs` and `cargo xtask stability`.

use nalgebra::{Vector3, Vector6};

use crate::design::kernel::{self, KernelApplyError};
use crate::design::numeric::{self, Solution};
use crate::design::parameters::{GammaDesign, MountSet, Unknown};
use crate::design::presets;
use crate::kernels::{self, Problem, TemplateInfo};
use crate::model::{FrameMount, MountElement, MountOrientation, PowertrainMount};

/// A reproducible uniform generator, so that every run sees the same designs.
#[derive(Debug, Clone)]
pub struct Lcg(pub u64);

impl Lcg {
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// How a random design departs from a generic one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Degeneracy {
    Generic,
    /// Two mounts of the designed set 1e-6 (in γ) apart.
    CoincidentMounts,
    /// One mount 1e-6 times as stiff as the others.
    SoftMount,
}

/// A random design for `info`. A kernel that solves principal stiffnesses gets one near a
/// decoupled design (random stiffness only rarely decouples a random geometry, Eq. 16a): a
/// random design decoupled by a location kernel of the same structure, its fixed γ then moved by
/// up to 2 %, so that the design's own stiffness is near, not at, a root.
pub fn random_design(info: &TemplateInfo, rng: &mut Lcg, degeneracy: Degeneracy) -> GammaDesign {
    let solves_stiffness = kernel::template_selection_of(info)
        .solved
        .iter()
        .any(|u| matches!(u, Unknown::Stiffness(_)));
    if !solves_stiffness {
        return random_geometry(info, rng, degeneracy);
    }
    let locator = kernels::TEMPLATE_KERNELS.iter().find(|k| {
        k.problem == info.problem
            && k.n_mounts == info.n_mounts
            && k.general_plane == info.general_plane
            && !kernel::template_selection_of(k)
                .solved
                .iter()
                .any(|u| matches!(u, Unknown::Stiffness(_)))
    });
    let closed = kernels::KERNELS
        .iter()
        .find(|k| k.problem == info.problem && k.n_mounts == info.n_mounts);
    let set = kernel::template_selection_of(info).solved[0].mount().0;
    for _ in 0..100 {
        let design = random_geometry(info, rng, degeneracy);
        let decoupled = match (locator, closed) {
            (Some(t), _) => kernel::template_roots(&design, t).map(|r| r.solutions),
            (None, Some(k)) if !info.general_plane => kernel::solve(&design, k),
            _ => break,
        };
        let Some(root) = decoupled.ok().and_then(|s| s.into_iter().next()) else {
            continue;
        };
        let mut moved = root.design;
        for g in match set {
            MountSet::Powertrain => moved.powertrain_gamma.iter_mut(),
            MountSet::Frame => moved.frame_gamma.iter_mut(),
        } {
            *g = g.map(|v| v * rng.uniform(0.98, 1.02));
        }
        return moved;
    }
    random_geometry(info, rng, degeneracy)
}

/// A design with the kernel's mount count, every mount different: Example I's element with its
/// stiffness scaled by 0.5–2, principal axes tilted in three angles (general-plane kernels) or
/// rotated about the TRA only (mounting-plane kernels), γ of every mount in 0.5–1.5.
fn random_geometry(info: &TemplateInfo, rng: &mut Lcg, degeneracy: Degeneracy) -> GammaDesign {
    let mut design = presets::example_i();
    let n = info.n_mounts;
    let mut element = |mut e: MountElement| {
        e.stiffness_n_per_m *= rng.uniform(0.5, 2.0);
        e.orientation = if info.general_plane {
            MountOrientation::EulerTra {
                phi_rad: Vector3::new(
                    rng.uniform(-40.0, 40.0).to_radians(),
                    rng.uniform(-20.0, 20.0).to_radians(),
                    rng.uniform(-20.0, 20.0).to_radians(),
                ),
            }
        } else {
            MountOrientation::MountingPlane {
                phi_x_rad: rng.uniform(-60.0, 60.0).to_radians(),
            }
        };
        e
    };
    let frame = matches!(info.problem, Problem::Frame | Problem::FramePrinted);
    let mut elements: Vec<MountElement> = Vec::with_capacity(n);
    let base = if frame {
        design.base.frame_mounts[0].element
    } else {
        design.base.powertrain_mounts[0].element
    };
    for _ in 0..n {
        elements.push(element(base));
    }
    if degeneracy == Degeneracy::SoftMount {
        elements[n - 1].stiffness_n_per_m *= 1e-6;
    }
    if frame {
        let template = design.base.frame_mounts[0];
        design.base.frame_mounts = elements
            .into_iter()
            .map(|element| FrameMount {
                element,
                ..template
            })
            .collect();
    } else {
        let template = design.base.powertrain_mounts[0];
        design.base.powertrain_mounts = elements
            .into_iter()
            .map(|element| PowertrainMount {
                element,
                ..template
            })
            .collect();
    }
    let mut g: Vec<Vector3<f64>> = (0..n)
        .map(|_| {
            Vector3::new(
                rng.uniform(0.5, 1.5),
                rng.uniform(0.5, 1.5),
                rng.uniform(0.5, 1.5),
            )
        })
        .collect();
    if degeneracy == Degeneracy::CoincidentMounts {
        // The last two mounts (fixed or solved, whichever they are) nearly coincide.
        g[n - 1] = g[n - 2] + Vector3::repeat(1e-6);
    }
    if frame {
        design.frame_gamma = g;
    } else {
        design.powertrain_gamma = g;
    }
    design
}

/// One design solved by the template kernel and by the numeric solver.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// Per reference root: log10 of the largest relative difference in λ and the solved γ to
    /// the nearest template root (−17 for an exact match).
    pub log10_errors: Vec<f64>,
    /// A reference root not recovered to its tolerance (1e-8, or what its conditioning allows
    /// when that is wider), or a template root that is not a root of the model.
    pub failed: bool,
    /// The template kernel refused the design (a degenerate template), with its reason.
    pub refused: Option<KernelApplyError>,
    /// Largest residual of the condition on the assembled model over the template's roots.
    pub max_residual: f64,
    /// Reference roots so ill-conditioned that their residuals alone allow a difference above
    /// 1e-8 (compared at that attainable accuracy instead).
    pub ill_conditioned: usize,
    /// Template roots the reference does not have but the assembled model confirms (an
    /// isolated root the path tracker lost, or dropped as "at infinity" far out): see
    /// [`confirmed_by_model`].
    pub reference_missed: usize,
    /// Template roots with a solved location beyond [`PHYSICAL_GAMMA`] (confirmed or not): far
    /// outside any vehicle, however exact.
    pub beyond_physical: usize,
}

/// A solved γ beyond this (in magnitude) is reported apart: mounts ten times the powertrain's
/// extent away from its c.g.
pub const PHYSICAL_GAMMA: f64 = 10.0;

/// The numeric solver's polish from a template root confirms it when it ends within this of it
/// (relative, as [`RECOVERED`]) with the model's residual at most [`POLISHED_RESIDUAL`].
const POLISH_AGREEMENT: f64 = 1e-8;

/// Rounding level of the residual relative to its terms: a few hundred units of rounding of the
/// sums of products that form K e4 − λ M e4.
pub const POLISHED_RESIDUAL: f64 = 1e-13;

/// The recovery tolerance of a reference root (generated/STABILITY.md): relative difference in λ
/// and the solved values.
const RECOVERED: f64 = 1e-8;

/// A real positive root of the reference (the numeric solver), as much of it as the comparison
/// reads, so that `cargo xtask stability` can keep a run's references for the next run.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceRoot {
    /// λ_TRA in rad²/s².
    pub lambda: f64,
    /// The solved values, in the order of the kernel's selection.
    pub solved: Vec<f64>,
    /// The reference's residual on the assembled model relative to its terms.
    pub max_residual: f64,
}

/// The reference of [`compare_with`]: the numeric solver's real positive roots (total-degree
/// homotopy); its "no real positive root" is an empty set.
pub fn reference_roots(design: &GammaDesign, info: &TemplateInfo) -> Vec<ReferenceRoot> {
    numeric::solve(design, &kernel::template_selection_of(info))
        .unwrap_or_default()
        .into_iter()
        .map(|s| ReferenceRoot {
            lambda: s.lambda,
            solved: s.solved,
            max_residual: s.max_residual,
        })
        .collect()
}

/// Relative difference of root a to root b, each as (solved values, λ): λ relative to b's, the
/// solved values relative to the largest of b's and 1.
fn relative_difference((a, a_lambda): (&[f64], f64), (b, b_lambda): (&[f64], f64)) -> f64 {
    let scale = b.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / scale)
        .fold((a_lambda - b_lambda).abs() / b_lambda.abs(), f64::max)
}

/// The condition's residual vector on the assembled model and the size of its terms.
fn condition(problem: Problem, a: &crate::assembly::Assembled, lambda: f64) -> (Vector6<f64>, f64) {
    use crate::design::conditions::{
        condition_i, condition_i_scale, frame_condition, frame_condition_scale,
    };
    match problem {
        Problem::Frame => (frame_condition(a, lambda), frame_condition_scale(a, lambda)),
        Problem::FramePrinted => crate::design::printed_frame::condition(a, lambda),
        Problem::ConditionI | Problem::LeastSquares => {
            (condition_i(a, lambda), condition_i_scale(a, lambda))
        }
    }
}

/// ‖J⁻¹‖ of root `s` in the units of [`relative_difference`] (λ relative to itself, the solved
/// values to the largest of them and 1, residuals relative to the terms): a residual ρ leaves
/// the root uncertain by about ‖J⁻¹‖ ρ. Central differences, exact for the quadratic residuals
/// up to rounding, of second order for the cubic k''·r·r terms.
fn relative_condition(design: &GammaDesign, info: &TemplateInfo, s: &ReferenceRoot) -> f64 {
    let solved = kernel::template_selection_of(info).solved;
    let x_scale = s.solved.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    let residual = |values: &[f64], lambda: f64| {
        let mut d = design.clone();
        for (p, v) in solved.iter().zip(values) {
            d.set(*p, *v);
        }
        condition(
            info.problem,
            &crate::assembly::assemble(&d.system()),
            lambda,
        )
        .0
    };
    let a = crate::assembly::assemble(
        &{
            let mut d = design.clone();
            for (p, v) in solved.iter().zip(&s.solved) {
                d.set(*p, *v);
            }
            d
        }
        .system(),
    );
    let terms = condition(info.problem, &a, s.lambda).1;
    let n = s.solved.len();
    let mut j = nalgebra::DMatrix::<f64>::zeros(6, n + 1);
    for k in 0..=n {
        let (h, scale) = if k < n {
            (1e-5 * x_scale, x_scale)
        } else {
            (1e-5 * s.lambda.abs(), s.lambda.abs())
        };
        let mut plus = s.solved.clone();
        let mut minus = s.solved.clone();
        let (mut lp, mut lm) = (s.lambda, s.lambda);
        if k < n {
            plus[k] += h;
            minus[k] -= h;
        } else {
            lp += h;
            lm -= h;
        }
        let column = (residual(&plus, lp) - residual(&minus, lm)) * (scale / (2.0 * h * terms));
        j.set_column(k, &column);
    }
    let smallest = j
        .singular_values()
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    1.0 / smallest
}

/// Compares the real positive roots of both paths on `design`. A reference root counts as
/// recovered when the nearest template root is within 1e-8, or, for an ill-conditioned root,
/// within the first-order bound 2 ‖J⁻¹‖ (ρ_ref + ρ_template) that both roots' model residuals ρ
/// (at least one rounding unit each) allow: no solver in double precision determines such a
/// root better, the reference included.
pub fn compare(design: &GammaDesign, info: &'static TemplateInfo) -> Comparison {
    compare_with(design, info, &reference_roots(design, info))
}

/// [`compare`] against a reference computed before ([`reference_roots`] of the same design).
pub fn compare_with(
    design: &GammaDesign,
    info: &'static TemplateInfo,
    reference: &[ReferenceRoot],
) -> Comparison {
    let (template, refused) = match kernel::template_roots(design, info) {
        Ok(r) => (r.solutions, None),
        Err(
            KernelApplyError::NoPositiveRoot(_)
            | KernelApplyError::NoMount(_)
            | KernelApplyError::ComplexRoots(_),
        ) => (Vec::new(), None),
        Err(e) => (Vec::new(), Some(e)),
    };
    let nearest = |s: &ReferenceRoot, among: &[Solution]| {
        among
            .iter()
            .map(|t| {
                (
                    relative_difference((&t.solved, t.lambda), (&s.solved, s.lambda)),
                    t.max_residual,
                )
            })
            .fold((f64::INFINITY, 0.0), |a, b| if b.0 < a.0 { b } else { a })
    };
    let floor = |rho: f64| rho.max(f64::EPSILON);
    let (mut missed, mut ill_conditioned) = (false, 0);
    let mut tolerance = Vec::with_capacity(reference.len());
    let log10_errors: Vec<f64> = reference
        .iter()
        .map(|r| {
            let (error, rho) = nearest(r, &template);
            let mut tol = RECOVERED;
            if error > RECOVERED && error.is_finite() {
                let bound = 2.0
                    * relative_condition(design, info, r)
                    * (floor(r.max_residual) + floor(rho));
                if bound > RECOVERED {
                    ill_conditioned += 1;
                    tol = bound;
                }
            }
            tolerance.push(tol);
            missed |= error > tol;
            error.max(1e-17).log10()
        })
        .collect();
    let mut spurious = false;
    let mut reference_missed = 0;
    for t in &template {
        let matched = reference.iter().zip(&tolerance).any(|(r, tol)| {
            relative_difference((&t.solved, t.lambda), (&r.solved, r.lambda)) <= *tol
        });
        if matched {
            continue;
        }
        if confirmed_by_model(design, info, t) {
            reference_missed += 1;
        } else {
            spurious = true;
        }
    }
    let beyond_physical = template.iter().filter(|t| beyond_physical(info, t)).count();
    Comparison {
        log10_errors,
        failed: refused.is_none() && (missed || spurious),
        refused,
        max_residual: template.iter().map(|s| s.max_residual).fold(0.0, f64::max),
        ill_conditioned,
        reference_missed,
        beyond_physical,
    }
}

/// Whether a template root `t` that the reference lacks is a root of the model, by a check that
/// shares nothing with the template but the model: the numeric solver's own polish
/// (Levenberg–Marquardt on the assembled model in the solved values and λ, λ started from the
/// projection of K e4 onto M e4 at t's γ, not from t's λ) converges to t, to
/// [`POLISH_AGREEMENT`] in every solved value and λ, with the residual at rounding level. A point
/// off a root by more than that is moved by the polish (or left with a residual above rounding),
/// the shadow of a complex pair has no root nearby to converge to, and a far root (γ ~ 1e5,
/// λ ~ 1e14 and beyond) is confirmed however ill-conditioned, which a first-order bound
/// ‖J⁻¹‖ ρ on its location from its residual ρ cannot do.
pub fn confirmed_by_model(design: &GammaDesign, info: &TemplateInfo, t: &Solution) -> bool {
    numeric::polish(design, &kernel::template_selection_of(info), &t.solved).is_some_and(|p| {
        p.max_residual <= POLISHED_RESIDUAL
            && relative_difference((&p.solved, p.lambda), (&t.solved, t.lambda)) <= POLISH_AGREEMENT
    })
}

fn beyond_physical(info: &TemplateInfo, t: &Solution) -> bool {
    kernel::template_selection_of(info)
        .solved
        .iter()
        .zip(&t.solved)
        .any(|(p, v)| p.location().is_some() && v.abs() > PHYSICAL_GAMMA)
}
