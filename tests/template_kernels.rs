//! The generated elimination-template kernels against the numeric solver: both paths share
//! nothing but the model, so the same real positive roots (λ and γ to 1e-8 relative) on random
//! designs check the Gröbner analysis, the template, its code and the numeric solver against each
//! other; every template root must zero the condition on the assembled matrices.

use crate::common;

use rollaxis::design::kernel::{self, KernelApplyError};
use rollaxis::design::numeric;
use rollaxis::design::parameters::GammaDesign;
use rollaxis::design::solver;
use rollaxis::design::template_check::{self, Degeneracy, Lcg, compare, random_design};
use rollaxis::kernels;
use rollaxis::model::MountOrientation;

/// Designs per kernel: 10³ in an optimised build (`cargo test --release`); the unoptimised
/// numeric reference is ~50× slower, so a debug build compares 40. The stability report
/// (`cargo xtask stability`) runs 10⁵.
const DESIGNS: usize = if cfg!(debug_assertions) { 40 } else { 1000 };

#[test]
fn every_template_kernel_agrees_with_the_numeric_solver_on_random_designs() {
    assert!(!kernels::TEMPLATE_KERNELS.is_empty());
    for info in kernels::TEMPLATE_KERNELS {
        let mut rng = Lcg(0x2014_1107);
        let (mut with_roots, mut failures) = (0usize, Vec::new());
        for case in 0..DESIGNS {
            let design = random_design(info, &mut rng, Degeneracy::Generic);
            let c = compare(&design, info);
            assert!(
                c.max_residual <= 1e-9,
                "{} case {case}: residual on the assembled model {:e}",
                info.name,
                c.max_residual
            );
            if c.failed || c.refused.is_some() {
                failures.push((case, c.clone()));
            }
            if !c.log10_errors.is_empty() {
                with_roots += 1;
            }
        }
        // The reference is itself a path tracker: allow one disagreement in a thousand designs.
        assert!(
            failures.len() * 1000 <= DESIGNS.max(1000),
            "{}: {} of {DESIGNS} designs disagree: {:?}",
            info.name,
            failures.len(),
            &failures[..failures.len().min(3)]
        );
        assert!(
            with_roots * 4 >= DESIGNS,
            "{}: only {with_roots} of {DESIGNS} designs have a real positive root",
            info.name
        );
    }
}

#[test]
fn a_tilted_design_skips_a_mounting_plane_template_kernel_with_the_reason() {
    let info = kernels::TEMPLATE_KERNELS
        .iter()
        .find(|k| !k.general_plane)
        .expect("a mounting-plane template kernel is generated");
    let mut rng = Lcg(7);
    let mut design = random_design(info, &mut rng, Degeneracy::Generic);
    design.base.powertrain_mounts[1].element.orientation = MountOrientation::EulerTra {
        phi_rad: nalgebra::Vector3::new(0.3, 0.2, 0.1),
    };
    assert!(matches!(
        kernel::template_roots(&design, info),
        Err(KernelApplyError::NotMountingPlane { .. })
    ));
    let selection = kernel::template_selection_of(info);
    // The numeric solver answers (or refuses by itself); the template is skipped with its reason.
    if let Ok(s) = solver::solve(&design, &selection, false) {
        assert_eq!(s.backend.name(), "numeric");
        assert!(matches!(
            s.kernel_skipped,
            Some(KernelApplyError::NotMountingPlane { .. })
        ));
    }
}

#[test]
fn the_solver_picks_the_template_kernel_and_the_numeric_solver_confirms_it() {
    for info in kernels::TEMPLATE_KERNELS {
        let mut rng = Lcg(11);
        let selection = kernel::template_selection_of(info);
        assert_eq!(
            kernel::find_template_for(&selection, info.n_mounts).map(|k| k.name),
            Some(info.name)
        );
        let design = (0..200)
            .map(|_| random_design(info, &mut rng, Degeneracy::Generic))
            .find(|d| kernel::template_roots(d, info).is_ok())
            .expect("some random design has a real positive root");
        let solved = solver::solve(&design, &selection, true).expect("cross-checked");
        assert_eq!(solved.backend.name(), info.name);
        assert!(solved.cross_check.is_some_and(|d| d <= 1e-9));
    }
}

/// The tilted design (the one `common::cli::tilted_design` writes as a file): (30°, 12°, 5°) on
/// mounts 1 and 3, the mirrored angles on 2 and 4.
fn tilted() -> GammaDesign {
    let mut system = common::table1_like();
    for (i, m) in system.powertrain_mounts.iter_mut().enumerate() {
        let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
        m.element.orientation = MountOrientation::EulerTra {
            phi_rad: nalgebra::Vector3::new(30.0f64, 12.0, 5.0).map(|d| sign * d.to_radians()),
        };
    }
    GammaDesign::from_system(system).expect("γ defined")
}

/// The mirrored mounts give ry_m1 one value at every root, so a single action unknown ry_m1 has a
/// fourfold eigenvalue and no eigenvectors to read; the kernel's two-unknown action form must
/// still return exactly the numeric solver's real roots.
#[test]
fn the_tilted_design_of_issue_9_gets_the_numeric_solvers_roots_from_its_template_kernel() {
    let design = tilted();
    let info = kernels::find_template("cond_i_general_plane_n4").expect("generated");
    let reference = numeric::solve(&design, &kernel::template_selection_of(info)).expect("roots");
    assert_eq!(reference.len(), 2, "{reference:?}");
    let gy_m1 = reference[0].solved[0];
    assert!(
        reference
            .iter()
            .all(|r| (r.solved[0] - gy_m1).abs() <= 1e-9 * gy_m1.abs()),
        "ry_m1 is one value at the real roots: {reference:?}"
    );
    let found = kernel::template_roots(&design, info).expect("the template answers");
    assert_eq!(found.solutions.len(), reference.len(), "{found:?}");
    for (t, r) in found.solutions.iter().zip(&reference) {
        assert!(
            (t.lambda - r.lambda).abs() <= 1e-8 * r.lambda,
            "{} vs {}",
            t.lambda,
            r.lambda
        );
        for (x, y) in t.solved.iter().zip(&r.solved) {
            assert!((x - y).abs() <= 1e-8 * y.abs().max(1.0), "{x} vs {y}");
        }
        assert!(t.max_residual <= 1e-9, "{}", t.max_residual);
    }
    assert_eq!(found.discarded.complex, 2);
    let inputs = kernel::template_inputs_for(&design, info).expect("inputs");
    let solution = (info.eval)(&inputs).expect("kernel");
    assert_eq!(
        solution.conics,
        kernels::ConicPath::Solved,
        "the quartic answers it"
    );
    let c = compare(&design, info);
    assert!(!c.failed && c.refused.is_none(), "{c:?}");
}

/// The eliminations of a template kernel: the two fixed pivot orders (most designs) and the
/// partially pivoted one (a design with a pivot below `FIXED_PIVOT_RATIO` of its column in both).
/// On the mixed stiffness + location kernel's 18×20 template: the tilted location kernels' 9×13
/// ones are skipped by the conic fast path on nearly every design (tested below). On random designs: one on the fixed path gets the pivoted kernel's roots to
/// 1e-10, one on the pivoted path (if any) exactly what the forced pivoted kernel gives, and the
/// kernel as well as the forced pivoted kernel agree with the numeric solver (`compare`).
#[test]
fn the_fixed_order_and_the_pivoted_elimination_give_the_numeric_solvers_roots() {
    let info = kernels::find_template("cond_i_mixed_stiffness_location_n4").expect("generated");
    let mut rng = Lcg(0x0F1E_D0DE);
    let (mut fixed, mut pivoted) = (0usize, 0usize);
    // The kernel with the pivoted elimination for every design, compared as a kernel of its own.
    let forced: &'static kernels::TemplateInfo = Box::leak(Box::new(kernels::TemplateInfo {
        eval: info.eval_pivoted,
        ..*info
    }));
    for _ in 0..2000 {
        if fixed >= 3 {
            break;
        }
        let design = random_design(info, &mut rng, Degeneracy::Generic);
        let inputs = kernel::template_inputs_for(&design, info).expect("inputs");
        let a = (info.eval)(&inputs).expect("kernel");
        let b = (info.eval_pivoted)(&inputs).expect("pivoted kernel");
        let on_fixed_path = a.fixed_pivot_ratio >= kernels::FIXED_PIVOT_RATIO;
        if on_fixed_path && fixed >= 3 || !on_fixed_path && pivoted >= 1 {
            continue;
        }
        if on_fixed_path {
            fixed += 1;
            assert_eq!(a.n_roots, b.n_roots, "{a:?} vs {b:?}");
            for (x, y) in a.roots().zip(b.roots()) {
                assert!(
                    (x.0 - y.0).abs() <= 1e-10 * y.0.abs(),
                    "λ {} vs {}",
                    x.0,
                    y.0
                );
                for (p, q) in x.1.iter().zip(y.1) {
                    assert!((p - q).abs() <= 1e-10 * q.abs(), "{p} vs {q}");
                }
            }
        } else {
            pivoted += 1;
            assert_eq!(
                a.values, b.values,
                "the fallback is the pivoted elimination"
            );
        }
        for kernel in [info, forced] {
            let c = compare(&design, kernel);
            assert!(!c.failed && c.refused.is_none(), "{c:?}");
        }
    }
    assert!(
        fixed >= 3,
        "{fixed} designs on the fixed path, {pivoted} pivoted"
    );
}

/// A template root the numeric reference lacks is a root of the model only when the model says
/// so. The tilted frame kernel's random designs (the stability report's seed) have real roots
/// far out (|γ| > 1e5) that the reference's homotopy drops as "at infinity": the numeric
/// solver's polish from such a root stays on it, so it is confirmed. The same root moved by
/// 1e-6 (relative) in its largest solved value, and the design's root nearest the c.g. moved
/// so, are points the model does not confirm (the polish returns to the root, 1e-6 away).
#[test]
fn the_model_confirms_a_far_template_root_and_not_a_perturbed_one() {
    let info = kernels::find_template("frame_general_plane_n4").expect("generated");
    let mut rng = Lcg(0x5EED);
    let far_out = |s: &numeric::Solution| s.solved.iter().any(|v| v.abs() > 1e5);
    let (design, far) = (0..5000)
        .find_map(|_| {
            let design = random_design(info, &mut rng, Degeneracy::Generic);
            let roots = kernel::template_roots(&design, info).ok()?.solutions;
            let far = roots.into_iter().find(|s| far_out(s))?;
            Some((design, far))
        })
        .expect("a design with a far real root");
    assert!(far.max_residual <= 1e-9, "{far:?}");
    let reference =
        numeric::solve(&design, &kernel::template_selection_of(info)).unwrap_or_default();
    assert!(
        !reference
            .iter()
            .any(|r| (r.lambda - far.lambda).abs() <= 1e-6 * far.lambda),
        "the reference reaches this root: {:?}",
        reference.iter().map(|r| r.lambda).collect::<Vec<_>>()
    );
    assert!(
        template_check::confirmed_by_model(&design, info, &far),
        "{far:?}"
    );
    let moved = |s: &numeric::Solution| {
        let mut m = s.clone();
        let i = (0..m.solved.len())
            .max_by(|a, b| m.solved[*a].abs().total_cmp(&m.solved[*b].abs()))
            .expect("solved values");
        m.solved[i] *= 1.0 + 1e-6;
        m
    };
    assert!(!template_check::confirmed_by_model(
        &design,
        info,
        &moved(&far)
    ));
    let size = |s: &numeric::Solution| s.solved.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let near = kernel::template_roots(&design, info)
        .expect("roots")
        .solutions
        .into_iter()
        .min_by(|a, b| size(a).total_cmp(&size(b)))
        .expect("a root near the design");
    assert!(template_check::confirmed_by_model(&design, info, &near));
    assert!(!template_check::confirmed_by_model(
        &design,
        info,
        &moved(&near)
    ));
}

/// The conic fast path (λ eliminated, a quartic instead of the template's eigen step) of the
/// tilted location and frame kernels: on random designs nearly every design takes it, and its
/// roots are the template's (the kernel with the pivoted elimination, which never takes the
/// fast path) to 1e-10 and the numeric solver's (`compare`); a design that leaves it says why
/// and still gets the numeric solver's roots from the template.
#[test]
fn the_conic_fast_path_gives_the_templates_and_the_numeric_solvers_roots() {
    let designs = if cfg!(debug_assertions) { 20 } else { 300 };
    for name in [
        "cond_i_general_plane_n4",
        "cond_i_general_plane_n3",
        "cond_i_general_plane_n5",
        "frame_general_plane_n4",
    ] {
        let info = kernels::find_template(name).expect("generated");
        let forced: &'static kernels::TemplateInfo = Box::leak(Box::new(kernels::TemplateInfo {
            eval: info.eval_pivoted,
            ..*info
        }));
        let mut rng = Lcg(0xC0_41C5);
        let (mut solved, mut fallbacks) = (0usize, Vec::new());
        for _ in 0..designs {
            let design = random_design(info, &mut rng, Degeneracy::Generic);
            let inputs = kernel::template_inputs_for(&design, info).expect("inputs");
            let a = (info.eval)(&inputs).expect("kernel");
            let b = (info.eval_pivoted)(&inputs).expect("pivoted kernel");
            assert_eq!(b.conics, kernels::ConicPath::NotApplicable);
            match a.conics {
                kernels::ConicPath::Solved => {
                    solved += 1;
                    assert_eq!(a.n_roots, b.n_roots, "{name}: {a:?} vs {b:?}");
                    assert_eq!(a.n_complex, b.n_complex, "{name}");
                    for (x, y) in a.roots().zip(b.roots()) {
                        assert!(
                            (x.0 - y.0).abs() <= 1e-10 * y.0.abs(),
                            "{name}: λ {} vs {}",
                            x.0,
                            y.0
                        );
                        for (p, q) in x.1.iter().zip(y.1) {
                            assert!(
                                (p - q).abs() <= 1e-10 * q.abs().max(1e-3),
                                "{name}: {p} vs {q}"
                            );
                        }
                    }
                }
                kernels::ConicPath::Fallback(reason) => fallbacks.push(reason),
                kernels::ConicPath::NotApplicable => panic!("{name} has a conic form"),
            }
            for kernel in [info, forced] {
                let c = compare(&design, kernel);
                assert!(!c.failed && c.refused.is_none(), "{name}: {c:?}");
            }
        }
        assert!(
            solved * 100 >= designs * 95,
            "{name}: {solved} of {designs}, {fallbacks:?}"
        );
    }
}

/// A degenerate design must leave the fast path, never return a wrong root: with one mount 1e-6
/// as stiff (the stability report's "soft" designs) the solutions in that mount's locations run
/// off towards |γ| ~ 1/k, and the quartic's leading coefficient falls below its tolerance of
/// the largest (a solution at infinity in x). Such a design is answered by the template, with
/// the reason, and the roots are the numeric solver's.
#[test]
fn a_soft_mount_design_leaves_the_conic_fast_path_for_the_template_with_the_reason() {
    for name in ["cond_i_general_plane_n4", "frame_general_plane_n4"] {
        let info = kernels::find_template(name).expect("generated");
        let mut rng = Lcg(5);
        let mut fallbacks = 0;
        for _ in 0..5 {
            let design = random_design(info, &mut rng, Degeneracy::SoftMount);
            let inputs = kernel::template_inputs_for(&design, info).expect("inputs");
            let a = (info.eval)(&inputs).expect("kernel");
            if a.conics == kernels::ConicPath::Fallback(kernels::ConicFallback::LeadingCoefficient)
            {
                fallbacks += 1;
                assert!(a.values.iter().flatten().all(|x| x.is_finite()), "{a:?}");
                let c = compare(&design, info);
                assert!(!c.failed && c.refused.is_none(), "{name}: {c:?}");
            }
        }
        assert!(
            fallbacks >= 3,
            "{name}: {fallbacks} of 5 soft designs left the fast path"
        );
    }
}

/// A sweep of a template selection records for each design exactly the roots
/// `kernel::template_roots` gives that design (λ and the solved values, bit for bit, on the
/// batched path and one design at a time), though it skips putting each root back into the
/// design and judging it on the assembled model: the test does that, on every kernel.
#[test]
fn a_template_sweep_records_the_template_roots_of_each_design() {
    use rollaxis::kernels::Problem;
    use rollaxis::sweep::evaluator::{Root, Status};
    use rollaxis::sweep::parameter::SweepParameter;
    use rollaxis::sweep::setup;
    use rollaxis::sweep::space::{DesignSpace, Sampling, SweepAxis};

    let mut rng = Lcg(41);
    for info in kernels::TEMPLATE_KERNELS {
        // A design with real positive roots: sweeps about it have some.
        let plan = (0..50)
            .map(|_| random_design(info, &mut rng, Degeneracy::Generic))
            .map(|d| setup::template_on(info, d.system(), "test".into()).expect("plan"))
            .find(|plan| kernel::template_roots(&plan.design, info).is_ok())
            .expect("a design with roots");
        let selection = kernel::template_selection_of(info);
        let set = if matches!(info.problem, Problem::Frame | Problem::FramePrinted) {
            'b'
        } else {
            'm'
        };
        // Two γ of the designed set that the kernel does not solve, ±3 % about the design's (a
        // stiffness kernel's random design is near a decoupled one), in the plan's γ (relative to its own
        // first mounts).
        let axes: Vec<SweepAxis> = ["gy", "gz", "gx"]
            .iter()
            .flat_map(|a| [3, 1].map(|mount| format!("{a}_{set}{mount}")))
            .filter_map(|name| {
                let p = name.parse::<SweepParameter>().expect("a γ").gamma()?;
                let own = plan.design.get(p).expect("the design's γ");
                let (lo, hi) = (0.97 * own, 1.03 * own);
                (!selection.solved.contains(&p.into())).then(|| {
                    format!("{name}={}:{}", lo.min(hi), lo.max(hi))
                        .parse()
                        .expect("axis")
                })
            })
            .take(2)
            .collect();
        assert_eq!(axes.len(), 2, "{}", info.name);
        let swept: Vec<SweepParameter> = axes.iter().map(|a| a.parameter).collect();
        let space = DesignSpace::new(axes, Sampling::Random { count: 40, seed: 7 }).expect("space");
        let variation = plan.variation(swept).expect("variation");
        let evaluator = plan.evaluator(false, &variation).expect("the template");
        assert_eq!(evaluator.name(), info.name);
        let mut recorded: Vec<(Vec<f64>, Status, Vec<Root>)> = Vec::new();
        evaluator.evaluate_designs(&space, 0..space.len(), &mut |_, values, status, roots| {
            recorded.push((values.to_vec(), status, roots.to_vec()));
        });
        assert_eq!(recorded.len() as u64, space.len());
        let (mut one, mut compared) = (Vec::new(), 0);
        for (values, status, roots) in &recorded {
            assert_eq!(evaluator.evaluate(values, &mut one), *status, "{values:?}");
            assert_eq!(&one, roots, "one design at a time: {values:?}");
            let Ok(design) = variation.design(values) else {
                continue;
            };
            let Ok(found) = kernel::template_roots(&design, info) else {
                continue;
            };
            assert_eq!(*status, Status::Roots);
            assert_eq!(roots.len(), found.solutions.len(), "{values:?}");
            for (row, s) in roots.iter().zip(&found.solutions) {
                assert_eq!(row.lambda_rad2_per_s2.to_bits(), s.lambda.to_bits());
                assert_eq!(row.solved[..s.solved.len()], s.solved[..], "{values:?}");
                assert!(s.max_residual <= 1e-6, "{}: {}", info.name, s.max_residual);
                compared += 1;
            }
        }
        assert!(compared >= 10, "{}: {compared} roots compared", info.name);
    }
}
