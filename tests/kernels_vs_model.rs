//! The generated closed-form kernels against the numeric model: both paths share nothing but the
//! model, so agreement here checks the symbolic derivation, the code generator and the numeric
//! solver against each other, and every kernel root must make the assembled residuals vanish.

use proptest::prelude::*;
use rollaxis::assembly::assemble;
use rollaxis::design::conditions::{frame_condition, frame_condition_scale};
use rollaxis::design::kernel::{self, KernelApplyError};
use rollaxis::design::numeric::{self, FrameCondition, Solution};
use rollaxis::design::parameters::GammaDesign;
use rollaxis::design::presets;
use rollaxis::design::printed_frame;
use rollaxis::kernels;
use rollaxis::model::MountOrientation;

fn kernel(name: &str) -> &'static kernels::KernelInfo {
    kernels::find(name).unwrap_or_else(|| panic!("kernel {name} is generated"))
}

/// Every kernel root has a numeric root with the same λ and γ (relative 1e-9), and vice versa.
fn assert_same_roots(kernel_roots: &[Solution], numeric_roots: &[Solution]) {
    assert_eq!(
        kernel_roots.len(),
        numeric_roots.len(),
        "kernel λ {:?} vs numeric λ {:?}",
        kernel_roots.iter().map(|s| s.lambda).collect::<Vec<_>>(),
        numeric_roots.iter().map(|s| s.lambda).collect::<Vec<_>>()
    );
    for (k, n) in kernel_roots.iter().zip(numeric_roots) {
        assert!(
            (k.lambda - n.lambda).abs() <= 1e-9 * n.lambda.abs(),
            "λ {} vs {}",
            k.lambda,
            n.lambda
        );
        let scale = n.solved.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        for (a, b) in k.solved.iter().zip(&n.solved) {
            assert!(
                (a - b).abs() <= 1e-9 * scale,
                "γ {a} vs {b}; residuals kernel {:e} numeric {:e}",
                k.max_residual,
                n.max_residual
            );
        }
    }
}

#[test]
fn example_ii_kernel_agrees_with_the_numeric_solver_and_zeroes_condition_i() {
    let preset = presets::example_ii();
    let info = kernel("cond_i_example_ii_n4");
    assert_eq!(kernel::selection_of(info), preset.selection);
    let by_kernel = kernel::solve(&preset.design, info).expect("Example II has real roots");
    let by_model = numeric::solve(&preset.design, &preset.selection).expect("numeric roots");
    assert_same_roots(&by_kernel, &by_model);
    for s in &by_kernel {
        assert!(
            s.max_residual <= 1e-9,
            "residual of (16a) {}",
            s.max_residual
        );
    }
}

#[test]
fn interchanged_selections_return_the_same_design() {
    let preset = presets::example_ii();
    let solution = &kernel::solve(&preset.design, kernel("cond_i_example_ii_n4")).unwrap()[0];
    // Fix the Example II solution and solve mounts 1 and 3 instead: the design must come back.
    for other in ["cond_i_odd_mounts_n4", "cond_i_front_y_rear_z_n4"] {
        let info = kernel(other);
        let roots = kernel::solve(&solution.design, info).unwrap();
        let same = roots
            .iter()
            .find(|r| (r.lambda - solution.lambda).abs() <= 1e-9 * solution.lambda);
        let same =
            same.unwrap_or_else(|| panic!("{other}: λ {} not among {roots:?}", solution.lambda));
        for (p, g) in kernel::selection_of(info).solved.iter().zip(&same.solved) {
            let expected = solution.design.get(*p).unwrap();
            assert!(
                (g - expected).abs() <= 1e-9 * expected.abs().max(1.0),
                "{other} {p}: {g} vs {expected}"
            );
        }
    }
}

#[test]
fn example_iv_frame_kernel_agrees_with_the_numeric_solver() {
    let ii = presets::example_ii();
    let powertrain = &kernel::solve(&ii.design, kernel("cond_i_example_ii_n4")).unwrap()[0];
    let iv = presets::example_iv(&powertrain.design);
    let info = kernel("frame_example_iv_n4");
    assert_eq!(kernel::selection_of(info), iv.selection);
    let by_kernel = kernel::solve(&iv.design, info).unwrap();
    let by_model = numeric::solve(&iv.design, &iv.selection).unwrap();
    assert_same_roots(&by_kernel, &by_model);
    for s in &by_kernel {
        assert!(
            s.max_residual <= 1e-9,
            "residual of (31) {}",
            s.max_residual
        );
    }
}

/// The printed reading's kernel, generated from the frame rows with the coupling stiffness of
/// Eq. (14) in the translational rows, against the numeric solver of the typed-in (31a–e); its
/// roots satisfy the typed-in equations and not the derived ones.
#[test]
fn example_iv_printed_frame_kernel_agrees_with_the_numeric_solver_of_the_print() {
    let ii = presets::example_ii();
    let powertrain = &kernel::solve(&ii.design, kernel("cond_i_example_ii_n4")).unwrap()[0];
    let iv = presets::example_iv_with(&powertrain.design, FrameCondition::Printed);
    let info = kernel("frame_example_iv_printed_n4");
    assert_eq!(kernel::selection_of(info), iv.selection);
    let by_kernel = kernel::solve(&iv.design, info).unwrap();
    let by_model = numeric::solve(&iv.design, &iv.selection).unwrap();
    assert!(!by_kernel.is_empty());
    assert_same_roots(&by_kernel, &by_model);
    for s in &by_kernel {
        let a = assemble(&s.design.system());
        let (printed, terms) = printed_frame::condition(&a, s.lambda);
        assert!(printed.amax() <= 1e-9 * terms, "printed (31) {printed}");
        let derived = frame_condition(&a, s.lambda).amax() / frame_condition_scale(&a, s.lambda);
        assert!(derived >= 1e-3, "derived (31) {derived:e}");
    }
    // The two readings' kernels give different layouts on the same design.
    let derived = kernel::solve(&iv.design, kernel("frame_example_iv_n4")).unwrap();
    assert!((derived[0].lambda - by_kernel[0].lambda).abs() > 1e-3 * derived[0].lambda);
}

#[test]
fn kernels_refuse_mounts_outside_the_mounting_plane() {
    let mut preset = presets::example_ii();
    preset.design.base.powertrain_mounts[2].element.orientation = MountOrientation::Inertial;
    let err = kernel::solve(&preset.design, kernel("cond_i_example_ii_n4")).unwrap_err();
    assert!(
        matches!(err, KernelApplyError::NotMountingPlane { mount: 3, .. }),
        "{err}"
    );
}

/// Example II with every mount different: stiffness, angle and the fixed γ drawn at random.
fn perturbed_example_ii(k_scale: [f64; 4], phi_deg: [f64; 4], fixed: [f64; 4]) -> GammaDesign {
    let mut preset = presets::example_ii();
    for (i, m) in preset.design.base.powertrain_mounts.iter_mut().enumerate() {
        m.element.stiffness_n_per_m *= k_scale[i];
        m.element.orientation = MountOrientation::MountingPlane {
            phi_x_rad: phi_deg[i].to_radians(),
        };
    }
    for (name, v) in ["gy_m1", "gy_m3", "gz_m1", "gz_m3"].iter().zip(fixed) {
        preset.design.set(
            name.parse::<rollaxis::design::parameters::Unknown>()
                .unwrap(),
            v,
        );
    }
    preset.design
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn kernel_and_numeric_solver_agree_on_random_designs(
        k_scale in prop::array::uniform4(0.5..2.0f64),
        phi_deg in prop::array::uniform4(-60.0..60.0f64),
        fixed in prop::array::uniform4(0.4..1.6f64),
    ) {
        let design = perturbed_example_ii(k_scale, phi_deg, fixed);
        let selection = presets::example_ii().selection;
        let by_kernel = kernel::solve(&design, kernel("cond_i_example_ii_n4"));
        let by_model = numeric::solve(&design, &selection);
        match (by_kernel, by_model) {
            (Ok(k), Ok(n)) => {
                assert_same_roots(&k, &n);
                for s in &k {
                    prop_assert!(s.max_residual <= 1e-9, "residual {}", s.max_residual);
                }
            }
            // Both paths must agree that there is no real positive root.
            (Err(_), Err(_)) => {}
            (k, n) => prop_assert!(false, "kernel {k:?} vs numeric {n:?}"),
        }
    }
}

/// A design with `n` mounts in the set the kernel solves for, every mount different.
fn design_for(
    info: &kernels::KernelInfo,
    k_scale: &[f64],
    phi_deg: &[f64],
    gammas: &[f64],
) -> GammaDesign {
    let mut design = presets::example_i();
    let frame = matches!(
        info.problem,
        kernels::Problem::Frame | kernels::Problem::FramePrinted
    );
    let n = info.n_mounts;
    let element = |i: usize, mut e: rollaxis::model::MountElement| {
        e.stiffness_n_per_m *= k_scale[i];
        e.orientation = MountOrientation::MountingPlane {
            phi_x_rad: phi_deg[i].to_radians(),
        };
        e
    };
    if frame {
        let template = design.base.frame_mounts[0];
        design.base.frame_mounts = (0..n)
            .map(|i| rollaxis::model::FrameMount {
                element: element(i, template.element),
                ..template
            })
            .collect();
    } else {
        let template = design.base.powertrain_mounts[0];
        design.base.powertrain_mounts = (0..n)
            .map(|i| rollaxis::model::PowertrainMount {
                element: element(i, template.element),
                ..template
            })
            .collect();
    }
    let g: Vec<nalgebra::Vector3<f64>> = (0..n)
        .map(|i| nalgebra::Vector3::new(gammas[3 * i], gammas[3 * i + 1], gammas[3 * i + 2]))
        .collect();
    if frame {
        design.frame_gamma = g;
    } else {
        design.powertrain_gamma = g;
    }
    design
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Every generated exact-condition kernel, for its own mount count and solved set.
    #[test]
    fn every_kernel_agrees_with_the_numeric_solver(
        k_scale in prop::collection::vec(0.5..2.0f64, 5),
        phi_deg in prop::collection::vec(-60.0..60.0f64, 5),
        gammas in prop::collection::vec(0.5..1.5f64, 15),
    ) {
        for info in kernels::KERNELS.iter().filter(|k| k.problem != kernels::Problem::LeastSquares) {
            let design = design_for(info, &k_scale, &phi_deg, &gammas);
            let by_kernel = kernel::solve(&design, info);
            let by_model = numeric::solve(&design, &kernel::selection_of(info));
            match (by_kernel, by_model) {
                (Ok(k), Ok(n)) => {
                    assert_same_roots(&k, &n);
                    for s in &k {
                        prop_assert!(s.max_residual <= 1e-9, "{}: residual {}", info.name, s.max_residual);
                    }
                }
                (Err(_), Err(_)) => {}
                (k, n) => prop_assert!(false, "{}: kernel {k:?} vs numeric {n:?}", info.name),
            }
        }
    }
}
