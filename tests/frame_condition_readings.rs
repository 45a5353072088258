//! Example IV's frame condition (31a–e) in its two readings — the model's (derived) and the
//! print's, typed in separately — checked on the assembled matrices, the identity that says what
//! the printed (31a, b) are, and the coupled 12-DOF response each layout gives. Every number is
//! computed from the model; none is the paper's.

use crate::common::cli;

use nalgebra::{Matrix6, Vector3, Vector6};
use rollaxis::analysis::{frf, modal};
use rollaxis::assembly::{Assembled, assemble};
use rollaxis::design::conditions::{frame_condition, frame_condition_scale};
use rollaxis::design::coupled_roll;
use rollaxis::design::numeric::{self, FrameCondition, Solution};
use rollaxis::design::parameters::{GammaDesign, GammaParameter};
use rollaxis::design::presets;
use rollaxis::design::printed_frame;

const ROLL: usize = 3;

fn example_ii() -> GammaDesign {
    let ii = presets::example_ii();
    numeric::solve(&ii.design, &ii.selection).expect("Example II solves")[0]
        .design
        .clone()
}

fn example_iv(ii: &GammaDesign, frame: FrameCondition, aligned: bool) -> Vec<Solution> {
    let preset = if aligned {
        presets::example_iv_aligned_with(ii, frame)
            .expect("the alignment solves")
            .0
    } else {
        presets::example_iv_with(ii, frame)
    };
    numeric::solve(&preset.design, &preset.selection).expect("Example IV solves")
}

/// The derived condition on the assembled blocks, relative to its terms.
fn derived_relative(a: &Assembled, lambda: f64) -> f64 {
    frame_condition(a, lambda).amax() / frame_condition_scale(a, lambda)
}

/// The printed condition written with the assembled blocks instead of the typed-in sums: the
/// frame mounts' column K_g2,b e4 with the known column K_g2,m e4 sign-flipped in rows 2 and 3.
fn printed_from_blocks(a: &Assembled, lambda: f64) -> f64 {
    let flip = Matrix6::from_diagonal(&Vector6::new(1.0, -1.0, -1.0, 1.0, 1.0, 1.0));
    let r = (a.k_g2_b + flip * a.k_g2_m).column(ROLL) - a.m_g2.column(ROLL) * lambda;
    let terms = a.k_g2_b.column(ROLL).abs().sum()
        + a.k_g2_m.column(ROLL).abs().sum()
        + lambda * a.m_g2.column(ROLL).abs().sum();
    r.amax() / terms
}

fn printed_typed_in_relative(a: &Assembled, lambda: f64) -> f64 {
    let (r, terms) = printed_frame::condition(a, lambda);
    r.amax() / terms
}

#[test]
fn each_reading_has_roots_satisfying_its_own_equations_and_not_the_others() {
    let ii = example_ii();
    for aligned in [false, true] {
        for s in example_iv(&ii, FrameCondition::Printed, aligned) {
            let a = assemble(&s.design.system());
            assert!(printed_typed_in_relative(&a, s.lambda) <= 1e-9);
            assert!(printed_from_blocks(&a, s.lambda) <= 1e-9);
            assert!(derived_relative(&a, s.lambda) >= 1e-3);
            assert_eq!(s.design.powertrain_gamma, ii.powertrain_gamma);
        }
        for s in example_iv(&ii, FrameCondition::Derived, aligned) {
            let a = assemble(&s.design.system());
            assert!(derived_relative(&a, s.lambda) <= 1e-9);
            assert!(printed_typed_in_relative(&a, s.lambda) >= 1e-3);
            assert!(printed_from_blocks(&a, s.lambda) >= 1e-3);
        }
    }
}

/// The typed-in (31c–e) are rows 4–6 of the derived condition on any design, and (31a, b) are
/// rows 2, 3 of K_g2,b e4 − K_g1,g2 e4, because the first three rows of column 4 of K_g1,g2
/// (Eq. 14) and of K_g2,m (Eq. 11) are one block, Σ K_mi E_g2,mi e1. Under condition (i) that block
/// is −(Σ K_mi)(x̂ × r_g1,g2): what the mounts feel when both bodies roll together.
#[test]
fn printed_31ab_are_the_frame_mounts_balanced_by_the_coupling_block() {
    let ii = example_ii();
    // Example IV's frame mounts are in the mounting plane, as the print writes (31a–e).
    let derived = &example_iv(&ii, FrameCondition::Derived, false)[0];
    let printed = &example_iv(&ii, FrameCondition::Printed, true)[0];
    for design in [&derived.design, &printed.design] {
        let a = assemble(&design.system());
        let scale = a.k_g2_m.column(ROLL).abs().max();
        let coupling: Vector6<f64> = a.k_g1_g2.column(ROLL).into_owned();
        let known: Vector6<f64> = a.k_g2_m.column(ROLL).into_owned();
        for row in 0..3 {
            assert!((coupling[row] - known[row]).abs() <= 1e-12 * scale);
        }
        let lambda = 1.3e5;
        let printed = printed_frame::residuals(&a, lambda);
        let derived = frame_condition(&a, lambda);
        let frame_mounts: Vector6<f64> = a.k_g2_b.column(ROLL).into_owned();
        let residual_scale = frame_mounts.abs().max() + scale;
        for (row, p) in printed.iter().enumerate().skip(2) {
            assert!((p - derived[row + 1]).abs() <= 1e-9 * residual_scale);
        }
        for row in 1..3 {
            let balanced = -(frame_mounts[row] - coupling[row]);
            assert!((printed[row - 1] - balanced).abs() <= 1e-9 * residual_scale);
        }
        // The frame rows of the coupled system with both bodies rolling, q_g1 = q_g2 = e4, are
        // −K_g2,g1 e4 + K_g2 e4: under condition (i) their force rows are the derived ones, not
        // the printed ones (K_g2,g1 e4 starts with rows 1–3 of K_g1 e4, which vanish).
        let both_rolling: Vector6<f64> =
            (a.k_g2() - a.k_g1_g2.transpose()).column(ROLL).into_owned();
        let derived_column: Vector6<f64> = a.k_g2().column(ROLL).into_owned();
        for row in 1..3 {
            assert!((both_rolling[row] - derived_column[row]).abs() <= 1e-9 * residual_scale);
        }
        let k_total: nalgebra::Matrix3<f64> = a.mounts.iter().map(|m| m.k_tra_n_per_m).sum();
        let together = -(k_total * Vector3::x().cross(&a.r_g1_g2_m));
        for row in 0..3 {
            assert!((known[row] - together[row]).abs() <= 1e-9 * scale);
        }
    }
}

/// Peak magnitude in dB of each powertrain DOF, 0–70 Hz, on the default grid.
fn peaks_db(design: &GammaDesign) -> [f64; 6] {
    let s = frf::direct(&assemble(&design.system()), &frf::FrfSettings::default());
    let db = s.magnitude_db();
    std::array::from_fn(|j| db.iter().map(|m| m[j]).fold(f64::NEG_INFINITY, f64::max))
}

/// θx share (powertrain) of the coupled roll mode's kinetic energy, %.
fn roll_share(design: &GammaDesign) -> f64 {
    let c = modal::coupled(&assemble(&design.system()));
    let i = c.tra_roll_mode.expect("a coupled roll mode");
    c.modes[i].energy_percent[ROLL]
}

const EPS_Y: usize = 1;

/// The README's claims: the printed reading's frame mounts lower the powertrain's |ε_y| coupling
/// peak below Example II's, further with the aligned frame TRA; the derived reading's do not.
/// The printed layout pays with a less pure coupled roll than Example II's.
#[test]
fn the_printed_layout_lowers_the_coupling_peak_and_the_derived_one_does_not() {
    let ii = example_ii();
    let ii_peak = peaks_db(&ii)[EPS_Y];
    let lowest = |frame, aligned| example_iv(&ii, frame, aligned)[0].design.clone();
    let printed = lowest(FrameCondition::Printed, false);
    let printed_aligned = lowest(FrameCondition::Printed, true);
    let derived = lowest(FrameCondition::Derived, false);
    let derived_aligned = lowest(FrameCondition::Derived, true);
    let p = peaks_db(&printed)[EPS_Y];
    let pa = peaks_db(&printed_aligned)[EPS_Y];
    assert!(p < ii_peak - 1.0, "printed {p} vs II {ii_peak}");
    assert!(pa < p - 1.0, "aligned {pa} vs {p}");
    let d = peaks_db(&derived)[EPS_Y];
    assert!(d > ii_peak, "derived {d} vs II {ii_peak}");
    assert!(peaks_db(&derived_aligned)[EPS_Y] > pa);
    assert!(roll_share(&printed) < roll_share(&ii));
}

/// The frame-mount condition for a pure coupled roll (`design::coupled_roll`), judged by the
/// coupled response against both readings and Example II.
#[test]
fn the_coupled_roll_condition_gives_a_pure_coupled_roll_and_the_lowest_coupling_peak() {
    let ii = example_ii();
    let derived = &example_iv(&ii, FrameCondition::Derived, false)[0];
    let printed = &example_iv(&ii, FrameCondition::Printed, false)[0];
    let solved = presets::example_iv(&ii).selection.solved;
    let c = coupled_roll::solve(&derived.design, &solved).expect("the coupled roll solves");
    let (design, theta_2, lambda) = (c.design.clone(), c.theta_2, c.lambda);
    assert!(c.max_residual <= 1e-9);
    assert_eq!(design.powertrain_gamma, ii.powertrain_gamma);
    // Independently of the derivation: the 12-DOF eigenproblem of the assembled matrices has a
    // mode at (1 − θ2) λ_1 in which the powertrain rolls about its TRA alone and the frame's roll
    // is θ2 of it.
    let c = modal::coupled(&assemble(&design.system()));
    let mode = c
        .modes
        .iter()
        .find(|m| (m.eigenvalue_rad2_per_s2 - lambda).abs() <= 1e-8 * lambda)
        .expect("the coupled roll mode at (1 − θ2) λ_1");
    let roll = mode.shape[ROLL];
    for dof in (0..6).filter(|d| *d != ROLL) {
        assert!(mode.shape[dof].abs() <= 1e-7 * roll.abs(), "dof {dof}");
    }
    assert!((mode.shape[6 + ROLL] / roll - theta_2).abs() <= 1e-7);
    // Judged by the coupled response, it beats both readings and Example II.
    let peak = peaks_db(&design)[EPS_Y];
    for other in [&ii, &derived.design, &printed.design] {
        assert!(peak < peaks_db(other)[EPS_Y] - 10.0);
        assert!(roll_share(&design) > roll_share(other));
    }
}

#[test]
fn the_coupled_roll_condition_needs_a_decoupled_powertrain() {
    let iv_on_example_i = presets::example_iv(&presets::example_i());
    let result = coupled_roll::solve(&iv_on_example_i.design, &iv_on_example_i.selection.solved);
    assert!(matches!(
        result,
        Err(coupled_roll::CoupledRollError::PowertrainNotDecoupled(r)) if r > 1e-3
    ));
}

/// `sweep --preset 4` reads the frame condition as `solve --preset 4` does (printed unless
/// `--frame-condition derived`): a one-design sweep at the preset's own γy_b3 finds the lowest root
/// that `solve` finds, with the kernel of the same reading; the two readings' roots differ.
#[test]
fn sweep_and_solve_read_the_frame_condition_alike() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let mut lowest = Vec::new();
    for reading in [None, Some("derived"), Some("printed")] {
        let flag: Vec<&str> = reading.map_or(vec![], |r| vec!["--frame-condition", r]);
        let solve = cli::json(
            d,
            &[&["solve", "--preset", "4", "--json"], &flag[..]].concat(),
        );
        let sweep = cli::sweep_json(
            d,
            &[
                &["sweep", "--preset", "4", "--vary", "gy_b3=0.7:0.7:1"],
                &["--top", "1", "--by", "omega"][..],
                &flag[..],
            ]
            .concat(),
        );
        let solved = solve["solutions"][0]["omega_hz"].as_f64().expect("solve Ω");
        let swept = sweep["top"][0]["omega_hz"].as_f64().expect("sweep Ω");
        assert!(
            (solved - swept).abs() <= 1e-9 * solved,
            "{reading:?}: solve {solved} Hz, sweep {swept} Hz"
        );
        assert_eq!(
            solve["frame_condition"].as_str(),
            Some(reading.unwrap_or("printed")),
            "{reading:?}"
        );
        let solver = sweep["solver"].as_str().expect("solver");
        assert_eq!(
            solver.contains("printed"),
            reading != Some("derived"),
            "{solver}"
        );
        lowest.push(solved);
    }
    assert_eq!(lowest[0], lowest[2], "the default is the printed reading");
    assert!(
        (lowest[0] - lowest[1]).abs() > 1e-3 * lowest[0],
        "the readings give different layouts: {lowest:?}"
    );
}

#[test]
fn the_frame_condition_flag_is_refused_where_it_means_nothing() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    cli::refused(
        d,
        &["solve", "--preset", "2", "--frame-condition", "printed"],
        &["--frame-condition", "powertrain"],
    );
    cli::refused(
        d,
        &[
            "sweep",
            "--preset",
            "2",
            "--vary",
            "gy_m3=0.6:0.8:3",
            "--frame-condition",
            "derived",
        ],
        &["--frame-condition", "powertrain"],
    );
    cli::refused(
        d,
        &[
            "sweep",
            "--kernel",
            "frame_example_iv_n4",
            "--vary",
            "gy_b3=0.6:0.8:3",
            "--frame-condition",
            "printed",
        ],
        &["--frame-condition", "frame_example_iv_n4"],
    );
    cli::refused(
        d,
        &[
            "solve",
            "--kernel",
            "frame_example_iv_n4",
            "--frame-condition",
            "printed",
        ],
        &["--frame-condition", "frame_example_iv_n4"],
    );
    cli::refused(
        d,
        &["example", "2", "--frame-condition", "derived"],
        &["--frame-condition", "example 4"],
    );
    cli::refused(
        d,
        &["solve", "--preset", "4", "--frame-condition", "typo"],
        &["--frame-condition", "derived, printed"],
    );
}

/// `check` reports both readings; on a layout solved from one reading its own residual vanishes.
#[test]
fn check_reports_both_readings_of_the_frame_condition() {
    let dir = tempfile::tempdir().expect("tempdir");
    let v = cli::json(dir.path(), &["check", "--json"]);
    let f = &v["frame_condition"];
    assert_eq!(
        f["derived"]["residual_31"]
            .as_array()
            .expect("5 rows")
            .len(),
        5
    );
    // Table 1's frame mounts are aligned with the inertial axes, not in the mounting plane.
    assert!(f["printed"].is_null());
    let why = f["printed_not_applicable"].as_str().expect("the reason");
    assert!(why.contains("mounting plane"), "{why}");
    let ii = example_ii();
    let printed = &example_iv(&ii, FrameCondition::Printed, false)[0];
    let a = assemble(&printed.design.system());
    let own = rollaxis::analysis::frame_condition::residuals(&a, FrameCondition::Printed)
        .expect("printed applies");
    let other = rollaxis::analysis::frame_condition::residuals(&a, FrameCondition::Derived)
        .expect("derived applies");
    assert!((own.lambda_rad2_per_s2 - printed.lambda).abs() <= 1e-9 * printed.lambda);
    assert!(own.relative <= 1e-9);
    assert!(other.relative >= 1e-3);
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 16, ..Default::default() })]

    /// The typed-in (31a–e) are the blocks with the known column's rows 2, 3 negated, for any frame
    /// layout in the mounting plane and any λ: (31a, b) = −rows 2, 3 and (31c–e) = rows 4–6 of
    /// (K_g2,b + S K_g2,m) e4 − λ M_g2 e4, S = diag(1, −1, −1, 1, 1, 1).
    #[test]
    fn typed_in_print_is_the_blocks_with_the_known_column_flipped(
        shifts in proptest::collection::vec(-0.5..0.5f64, 8),
        lambda in 1e4..3e6f64,
    ) {
        let iv = presets::example_iv(&presets::example_ii().design);
        let mut design = iv.design.clone();
        let names = ["gy_b1", "gy_b2", "gy_b3", "gy_b4", "gz_b1", "gz_b2", "gz_b3", "gz_b4"];
        for (name, dv) in names.iter().zip(&shifts) {
            let p: GammaParameter = name.parse().expect("a parameter");
            let v = design.get(p).expect("γ") + dv;
            design.set(p, v);
        }
        let a = assemble(&design.system());
        let flip = Matrix6::from_diagonal(&Vector6::new(1.0, -1.0, -1.0, 1.0, 1.0, 1.0));
        let blocks = (a.k_g2_b + flip * a.k_g2_m).column(ROLL) - a.m_g2.column(ROLL) * lambda;
        let typed = printed_frame::residuals(&a, lambda);
        let scale = a.k_g2_b.column(ROLL).abs().max()
            + a.k_g2_m.column(ROLL).abs().max()
            + lambda * a.m_g2.column(ROLL).abs().max();
        let oriented = [-blocks[1], -blocks[2], blocks[3], blocks[4], blocks[5]];
        for (t, b) in typed.iter().zip(oriented) {
            proptest::prop_assert!((t - b).abs() <= 1e-12 * scale, "{t} vs {b}");
        }
    }
}
