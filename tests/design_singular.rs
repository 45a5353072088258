//! A design whose linear system is singular: Example II with mount 4 moved to the lever arm of
//! mount 2. The two have the same stiffness, so the force rows of condition (i) see only the sums
//! of their γ, and no isolated root exists. Library (kernel and numeric) and binary must say so,
//! naming the undetermined combination, never returning numbers.

use crate::common::cli;

use rollaxis::assembly::assemble;
use rollaxis::design::kernel::{self, KernelApplyError};
use rollaxis::design::numeric::{self, NumericError};
use rollaxis::design::parameters::{GammaDesign, MountSet, Unknown};
use rollaxis::design::presets::{self, Preset};
use rollaxis::design::solver::{self, SolveError};

fn p(name: &str) -> Unknown {
    name.parse().expect("a parameter name")
}

/// Example II with γx_m4 = −γx_m2: by the sign pattern of Eq. (25) mount 4 then sits at the x of
/// mount 2.
fn coincident_lever_arms() -> Preset {
    let mut preset = presets::example_ii();
    let gx2 = preset.design.get(p("gx_m2")).expect("γ");
    preset.design.set(p("gx_m4"), -gx2);
    preset
}

fn shifted(design: &GammaDesign, solved: &[Unknown], by: &[f64]) -> GammaDesign {
    let mut d = design.clone();
    for (q, dv) in solved.iter().zip(by) {
        let v = d.get(*q).expect("γ") + dv;
        d.set(*q, v);
    }
    d
}

#[test]
fn coincident_mounts_are_reported_singular_with_the_combination_they_leave_open() {
    let preset = coincident_lever_arms();
    let design = &preset.design;
    let solved = &preset.selection.solved;
    // The premise, on the model: same x, same stiffness in Γ_TRA.
    let a = assemble(&design.system());
    let x = |mount| design.position_tra(MountSet::Powertrain, mount)[0];
    assert!((x(1) - x(3)).abs() <= 1e-15);
    assert!(
        (a.mounts[1].k_tra_n_per_m - a.mounts[3].k_tra_n_per_m).amax()
            <= 1e-9 * a.mounts[1].k_tra_n_per_m.amax()
    );

    let Err(NumericError::Singular {
        solved: named,
        undetermined,
    }) = numeric::solve(design, &preset.selection)
    else {
        panic!("not reported singular");
    };
    assert_eq!(&named, solved);
    assert!(!undetermined.is_empty());
    for d in &undetermined {
        // Exchanging mounts 2 and 4 changes nothing but the quadratic roll row, so what is left
        // open moves them in opposite senses: (gy_m2, gy_m4, gz_m2, gz_m4) = (u, −u, v, −v).
        assert!(
            (d[0] + d[1]).abs() <= 1e-9 && (d[2] + d[3]).abs() <= 1e-9,
            "{d:?}"
        );
        // Along it the force rows (2, 3) of K_g1 e4 do not change at all, at any distance.
        let step: Vec<f64> = d.iter().map(|v| 0.3 * v).collect();
        let moved = assemble(&shifted(design, solved, &step).system());
        for row in [1, 2] {
            let (before, after) = (a.k_g1[(row, 3)], moved.k_g1[(row, 3)]);
            assert!((before - after).abs() <= 1e-9 * a.k_g1.column(3).amax());
        }
    }

    // The kernel for this selection finds its linear system singular too, and the solver that
    // tries it first surfaces the numeric diagnosis.
    let info = kernel::find_for(&preset.selection, 4).expect("a kernel for Example II");
    assert_eq!(
        kernel::solve(design, info).map(|_| ()),
        Err(KernelApplyError::Singular(info.name))
    );
    for result in [
        solver::solve(design, &preset.selection, true),
        solver::solve_with(design, info, true),
    ] {
        assert!(matches!(
            result,
            Err(SolveError::Numeric(NumericError::Singular { .. }))
        ));
    }
}

#[test]
fn the_binary_refuses_a_singular_design_by_name_with_exit_2() {
    let dir = tempfile::tempdir().expect("tempdir");
    // Preset 2 puts every γx at 1: γx_m4 = −1 is the design above.
    for args in [
        vec!["solve", "--preset", "2", "--fix", "gx_m4=-1"],
        vec!["solve", "--preset", "2", "--fix", "gx_m4=-1", "--json"],
        vec![
            "solve",
            "--kernel",
            "cond_i_example_ii_n4",
            "--fix",
            "gx_m1=1",
            "--fix",
            "gx_m2=1",
            "--fix",
            "gx_m3=1",
            "--fix",
            "gx_m4=-1",
            "--json",
        ],
    ] {
        let err = cli::refused(dir.path(), &args, &["singular", "gy_m2", "gy_m4"]);
        assert!(!err.to_lowercase().contains("nan"), "{err}");
    }
}
