//! Template kernels against the numeric solver on random designs of the kernel's structure:
//! the comparison behind `tests/template_kernels.rs` and `cargo xtask stability`.

use nalgebra::Vector3;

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
    /// A reference root not recovered to 1e-8, or a template root the reference does not have.
    pub failed: bool,
    /// The template kernel refused the design (a degenerate template), with its reason.
    pub refused: Option<KernelApplyError>,
    /// Largest residual of the condition on the assembled model over the template's roots.
    pub max_residual: f64,
}

fn relative_difference(a: &Solution, b: &Solution) -> f64 {
    let scale = b.solved.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    a.solved
        .iter()
        .zip(&b.solved)
        .map(|(x, y)| (x - y).abs() / scale)
        .fold((a.lambda - b.lambda).abs() / b.lambda.abs(), f64::max)
}

/// Compares the real positive roots of both paths on `design`.
pub fn compare(design: &GammaDesign, info: &'static TemplateInfo) -> Comparison {
    // The numeric solver's "no real positive root" is an empty reference set.
    let reference =
        numeric::solve(design, &kernel::template_selection_of(info)).unwrap_or_default();
    let (template, refused) = match kernel::template_roots(design, info) {
        Ok(r) => (r.solutions, None),
        Err(KernelApplyError::NoPositiveRoot(_) | KernelApplyError::ComplexRoots(_)) => {
            (Vec::new(), None)
        }
        Err(e) => (Vec::new(), Some(e)),
    };
    let nearest = |s: &Solution, among: &[Solution]| {
        among
            .iter()
            .map(|t| relative_difference(t, s))
            .fold(f64::INFINITY, f64::min)
    };
    let log10_errors: Vec<f64> = reference
        .iter()
        .map(|r| nearest(r, &template).max(1e-17).log10())
        .collect();
    let missed = log10_errors.iter().any(|e| *e > -8.0);
    let spurious = template.iter().any(|t| nearest(t, &reference) > 1e-8);
    Comparison {
        log10_errors,
        failed: refused.is_none() && (missed || spurious),
        refused,
        max_residual: template.iter().map(|s| s.max_residual).fold(0.0, f64::max),
    }
}
