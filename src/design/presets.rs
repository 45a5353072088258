//! The paper's Examples II–IV as inputs: which γ are fixed at which values and which are solved
//! (Table 2 and ARCHITECTURE.md, Conventions), the TRA alignment of Section 6.1 that Example IV is also
//! run with, and the alternatives of Section 7. The solutions are computed, never stored.

use crate::design::alignment::{
    AlignedFrame, Alignment, AlignmentError, AlignmentUnknown, Inertia,
};
use crate::design::numeric::{Condition, FrameCondition, NumericError, Selection};
use crate::design::parameters::{GammaDesign, GammaParameter, MountSet, Unknown};
use crate::design::solver::{self, SolveError, Solved};
use crate::design_file;
use crate::model::{Axis, MountOrientation};

/// A preset: the starting design with its fixed γ in place, and what to solve.
#[derive(Debug, Clone, PartialEq)]
pub struct Preset {
    pub design: GammaDesign,
    pub selection: Selection,
}

fn parameters(names: &[&str]) -> Vec<Unknown> {
    names
        .iter()
        .map(|n| match n.parse::<Unknown>() {
            Ok(p) => p,
            Err(e) => unreachable!("preset parameter names are constants: {e}"),
        })
        .collect()
}

/// Example I (Table 1) described in γ: r_g1,m0 and r_g2,b0 are its first mounts, in Γ_TRA.
pub fn example_i() -> GammaDesign {
    match GammaDesign::from_system(design_file::default_system()) {
        Some(d) => d,
        None => unreachable!("the embedded Example I locates every mount on non-zero axes"),
    }
}

fn set_all(design: &mut GammaDesign, set: MountSet, axis: Axis, values: [f64; 4]) {
    for (mount, v) in values.into_iter().enumerate() {
        design.set(GammaParameter { set, mount, axis }, v);
    }
}

/// Example II on the embedded Example I.
pub fn example_ii() -> Preset {
    example_ii_on(&example_i())
}

/// Example II (Section 5.2) on `base`: condition (i) only. γx = 1; γy_m1 = 1, γy_m3 = 0.7,
/// γz_m1 = 1, γz_m3 = 0.9; solved γy_m2, γy_m4, γz_m2, γz_m4 and λ.
pub fn example_ii_on(base: &GammaDesign) -> Preset {
    let mut design = base.clone();
    place_example_ii(&mut design);
    Preset {
        design,
        selection: Selection {
            condition: Condition::Powertrain,
            solved: parameters(&["gy_m2", "gy_m4", "gz_m2", "gz_m4"]),
        },
    }
}

/// The fixed γ of [`example_ii_on`] set on `design`: a sweep places every rebuilt design so.
pub fn place_example_ii(design: &mut GammaDesign) {
    set_all(design, MountSet::Powertrain, Axis::X, [1.0; 4]);
    for (mount, axis, v) in [
        (0, Axis::Y, 1.0),
        (2, Axis::Y, 0.7),
        (0, Axis::Z, 1.0),
        (2, Axis::Z, 0.9),
    ] {
        let set = MountSet::Powertrain;
        design.set(GammaParameter { set, mount, axis }, v);
    }
}

/// Example III on the embedded Example I.
pub fn example_iii() -> Preset {
    example_iii_on(&example_i())
}

/// Example III (Section 5.3) on `base`: least squares of conditions (i) and (ii).
/// γx = (1.25, 0.9, 1.0, 0.9), γz_m1 = 1.4; solved γy_m1..4, γz_m2..4 and λ.
pub fn example_iii_on(base: &GammaDesign) -> Preset {
    let mut design = base.clone();
    place_example_iii(&mut design);
    Preset {
        design,
        selection: Selection {
            condition: Condition::LeastSquares,
            solved: parameters(&[
                "gy_m1", "gy_m2", "gy_m3", "gy_m4", "gz_m2", "gz_m3", "gz_m4",
            ]),
        },
    }
}

/// The fixed γ of [`example_iii_on`] set on `design`: a sweep places every rebuilt design so.
pub fn place_example_iii(design: &mut GammaDesign) {
    let set = MountSet::Powertrain;
    set_all(design, set, Axis::X, [1.25, 0.9, 1.0, 0.9]);
    let gz_m1 = GammaParameter {
        set,
        mount: 0,
        axis: Axis::Z,
    };
    design.set(gz_m1, 1.4);
}

/// Example IV (Section 6.2): frame mounts from the decoupled frame model, on the powertrain mounts
/// of `powertrain` (the solved Example II design). Frame mounts in the mounting plane with
/// φx_b = +10°, −10°, +10°, −10° (the alternation is assumed, ARCHITECTURE.md, Conventions); γx_b = 1,
/// γy_b1 = 1, γy_b3 = 0.7, γz_b1 = 1, γz_b3 = 0.9; solved γy_b2, γy_b4, γz_b2, γz_b4 and λ,
/// from the derived frame condition (kernel `frame_example_iv_n4`).
pub fn example_iv(powertrain: &GammaDesign) -> Preset {
    example_iv_with(powertrain, FrameCondition::Derived)
}

/// Example II solved on `base` as every workflow that continues from it solves it: the kernel
/// first, each of its roots cross-checked by the numeric solver (the numeric solver alone where
/// no kernel applies); roots ascending in Ω_TRA.
pub fn solved_example_ii_on(base: &GammaDesign) -> Result<(Preset, Solved), SolveError> {
    let preset = example_ii_on(base);
    let solved = solver::solve(&preset.design, &preset.selection, true)?;
    Ok((preset, solved))
}

/// The design Example IV builds on (Section 6.2): the lowest root of Example II solved on
/// `base` ([`solved_example_ii_on`]), as the paper continues from it.
pub fn example_iv_powertrain_on(base: &GammaDesign) -> Result<GammaDesign, SolveError> {
    let (_, solved) = solved_example_ii_on(base)?;
    solved
        .solutions
        .into_iter()
        .next()
        .map(|lowest| lowest.design)
        // The solvers report no roots as an error; an empty list is the same answer.
        .ok_or(SolveError::Numeric(NumericError::NoRealRoot {
            complex: 0,
            non_positive: 0,
            no_mount: 0,
            not_confirmed: 0,
        }))
}

/// [`example_iv`] solved from the frame condition `frame`: the model's or the print's (31a–e).
pub fn example_iv_with(powertrain: &GammaDesign, frame: FrameCondition) -> Preset {
    let mut design = powertrain.clone();
    for (i, mount) in design.base.frame_mounts.iter_mut().enumerate() {
        let sign = if i.is_multiple_of(2) { 1.0 } else { -1.0 };
        mount.element.orientation = MountOrientation::MountingPlane {
            phi_x_rad: (sign * 10.0_f64).to_radians(),
        };
    }
    set_all(&mut design, MountSet::Frame, Axis::X, [1.0; 4]);
    for (name, v) in [
        ("gy_b1", 1.0),
        ("gy_b3", 0.7),
        ("gz_b1", 1.0),
        ("gz_b3", 0.9),
    ] {
        design.set(parameters(&[name])[0], v);
    }
    Preset {
        design,
        selection: Selection {
            condition: Condition::Frame(frame),
            solved: parameters(&["gy_b2", "gy_b4", "gz_b2", "gz_b4"]),
        },
    }
}

/// The TRA alignment Example IV is run with (Section 6.1): τ, I_x'y'_g2 and I_x'z'_g2 solved from
/// (B7)–(B9), the other frame inertia entries as in `design`.
pub fn tra_alignment(design: &GammaDesign) -> Alignment {
    Alignment {
        powertrain_inertia_kg_m2: design.base.powertrain.inertia_kg_m2,
        frame: Inertia::from_matrix(&design.base.frame.inertia_kg_m2),
        tau: None,
        unknowns: [
            AlignmentUnknown::Tau,
            AlignmentUnknown::Ixy2,
            AlignmentUnknown::Ixz2,
        ],
    }
}

/// Example IV with the aligned frame inertia: the frame of `powertrain` gets the inertia of the
/// first positive-definite solution of [`tra_alignment`] (the first solution if none is), then
/// the frame mounts are solved as in [`example_iv`].
pub fn example_iv_aligned(
    powertrain: &GammaDesign,
) -> Result<(Preset, AlignedFrame), AlignmentError> {
    example_iv_aligned_with(powertrain, FrameCondition::Derived)
}

/// [`example_iv_aligned`] solved from the frame condition `frame`.
pub fn example_iv_aligned_with(
    powertrain: &GammaDesign,
    frame: FrameCondition,
) -> Result<(Preset, AlignedFrame), AlignmentError> {
    let solutions = tra_alignment(powertrain).solve()?;
    let chosen = solutions
        .iter()
        .find(|s| s.positive_definite)
        .unwrap_or(&solutions[0]);
    let mut aligned = powertrain.clone();
    aligned.base.frame.inertia_kg_m2 = chosen.frame.matrix();
    Ok((example_iv_with(&aligned, frame), *chosen))
}

/// Section 7, Fig. 11: the damping C = μ1 M + μ2 K with μ1 and μ2 scaled by `factor` (4C).
pub fn with_damping_scaled(design: &GammaDesign, factor: f64) -> GammaDesign {
    let mut d = design.clone();
    d.base.damping.mu1_per_s *= factor;
    d.base.damping.mu2_s *= factor;
    d
}

/// Section 7, Fig. 11: every frame mount's principal stiffnesses K''_bi scaled by `factor` (10 K''_bi).
pub fn with_frame_stiffness_scaled(design: &GammaDesign, factor: f64) -> GammaDesign {
    let mut d = design.clone();
    for mount in &mut d.base.frame_mounts {
        mount.element.stiffness_n_per_m *= factor;
    }
    d
}
