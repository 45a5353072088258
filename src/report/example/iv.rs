//! Example IV (Section 6.2): the frame mounts solved from both readings of the frame condition
//! (31a–e) and from the coupled-roll condition, without and with the aligned frame TRA.

use serde::Serialize;

use crate::design::alignment::AlignedFrame;
use crate::design::coupled_roll;
use crate::design::numeric::FrameCondition;
use crate::design::parameters::{GammaDesign, MountSet};
use crate::design::presets::{self, Preset};
use crate::design::solver::Solved;
use crate::report::ReportError;
use crate::report::align::{self, AlignedReport};
use crate::report::loaded::{self, Loaded};
use crate::report::solution::{SolutionReport, SolvedBy};

use super::layouts::{Layout, Reading};
use super::{Figure, Inputs, Worked, origin, reports, saved_layouts, solve};

/// One reading of the frame condition solved for Example IV, without and with the aligned frame
/// TRA.
struct FrameSolve {
    frame: FrameCondition,
    unaligned: (Preset, Solved),
    aligned: (Preset, Solved),
}

fn solve_frame(
    base: &Loaded,
    ii: &GammaDesign,
    frame: FrameCondition,
) -> Result<(FrameSolve, AlignedFrame), ReportError> {
    let unaligned = presets::example_iv_with(ii, frame);
    let solved = solve(&iv_origin(base, frame, false), &unaligned)?;
    let (aligned, aligned_frame) =
        presets::example_iv_aligned_with(ii, frame).map_err(|source| ReportError::Align {
            what: origin("the frame TRA alignment of Example IV", base),
            source,
        })?;
    let aligned_solved = solve(&iv_origin(base, frame, true), &aligned)?;
    Ok((
        FrameSolve {
            frame,
            unaligned: (unaligned, solved),
            aligned: (aligned, aligned_solved),
        },
        aligned_frame,
    ))
}

fn iv_label(frame: FrameCondition, aligned: bool) -> String {
    let tra = if aligned {
        "aligned TRA"
    } else {
        "TRA not aligned"
    };
    format!("Example IV ({} frame condition, {tra})", frame.name())
}

fn coupled_roll_label(aligned: bool) -> String {
    let tra = if aligned {
        "aligned TRA"
    } else {
        "TRA not aligned"
    };
    format!("Example IV (coupled-roll frame condition, {tra})")
}

fn iv_origin(base: &Loaded, frame: FrameCondition, aligned: bool) -> String {
    origin(&iv_label(frame, aligned), base)
}

/// Example IV in both readings of (31a–e): the chosen one is the example's solve and figures
/// (Figs. 8–10), the other is drawn beside it against Example II.
pub(super) fn example_4(base: &Loaded, inputs: &Inputs) -> Result<Worked, ReportError> {
    let ii = &presets::example_iv_powertrain_on(&base.gamma_design()?).map_err(|source| {
        ReportError::Solve {
            what: origin("Example II", base),
            source,
        }
    })?;
    let other = match inputs.frame {
        FrameCondition::Derived => FrameCondition::Printed,
        FrameCondition::Printed => FrameCondition::Derived,
    };
    let (chosen, frame) = solve_frame(base, ii, inputs.frame)?;
    let (second, _) = solve_frame(base, ii, other)?;
    let mut designs = vec![
        loaded::assemble(base.design.clone(), base.origin.clone())?,
        loaded::from_gamma("Example II", ii, origin("Example II", base))?,
    ];
    let mut layouts = Vec::new();
    for s in [&chosen, &second] {
        for (aligned, (_, solved)) in [(false, &s.unaligned), (true, &s.aligned)] {
            let lowest_root = &solved.solutions[0];
            designs.push(loaded::from_gamma(
                &iv_label(s.frame, aligned),
                &lowest_root.design,
                iv_origin(base, s.frame, aligned),
            )?);
            layouts.push(Layout {
                design: designs.len() - 1,
                reading: Reading::Frame(s.frame),
                aligned,
                lambda: lowest_root.lambda,
                design_gamma: lowest_root.design.clone(),
            });
        }
    }
    // The condition for a pure coupled roll, from the derived layouts (one root each).
    let derived = if chosen.frame == FrameCondition::Derived {
        &chosen
    } else {
        &second
    };
    let mut notes = Vec::new();
    let mut coupled_roll_designs = Vec::new();
    for (aligned, (preset, solved)) in [(false, &derived.unaligned), (true, &derived.aligned)] {
        match coupled_roll::solve(&solved.solutions[0].design, &preset.selection.solved) {
            Ok(c) => {
                let label = coupled_roll_label(aligned);
                designs.push(loaded::from_gamma(&label, &c.design, origin(&label, base))?);
                coupled_roll_designs.push(designs.len() - 1);
                layouts.push(Layout {
                    design: designs.len() - 1,
                    reading: Reading::CoupledRoll,
                    aligned,
                    lambda: c.lambda,
                    design_gamma: c.design,
                });
            }
            Err(e) => notes.push(format!("{}: {e}", coupled_roll_label(aligned))),
        }
    }
    let alignment = presets::tra_alignment(ii);
    let suffix = |f: FrameCondition| match f == inputs.frame {
        true => String::new(),
        false => format!("_{}", f.name()),
    };
    let (unaligned, solved) = &chosen.unaligned;
    let (aligned_preset, aligned) = &chosen.aligned;
    let (second_unaligned, second_solved) = &second.unaligned;
    let (second_aligned_preset, second_aligned) = &second.aligned;
    Ok(Worked {
        designs,
        csv: vec![
            (2, "example4_frf.csv".into()),
            (3, "example4_aligned_frf.csv".into()),
            (4, format!("example4{}_frf.csv", suffix(other))),
            (5, format!("example4{}_aligned_frf.csv", suffix(other))),
        ]
        .into_iter()
        .chain(
            coupled_roll_designs
                .iter()
                .zip(["", "_aligned"])
                .map(|(i, tra)| (*i, format!("example4_coupled_roll{tra}_frf.csv"))),
        )
        .collect(),
        figures: vec![
            Figure {
                file: "example4_fig8.png".into(),
                paper_figure: "Fig. 8",
                designs: vec![1, 2],
            },
            Figure {
                file: "example4_fig9.png".into(),
                paper_figure: "Fig. 9",
                designs: vec![2, 3],
            },
            Figure {
                file: "example4_fig10.png".into(),
                paper_figure: "Fig. 10",
                designs: vec![0, 3],
            },
            Figure {
                file: "example4_fig8_frame_conditions.png".into(),
                paper_figure: "Fig. 8 style, every frame condition",
                designs: with_coupled_roll(vec![1, 2, 4], &layouts, false),
            },
            Figure {
                file: "example4_fig9_frame_conditions.png".into(),
                paper_figure: "Fig. 9 style, every frame condition with the aligned TRA",
                designs: with_coupled_roll(vec![1, 3, 5], &layouts, true),
            },
        ],
        solutions: reports(
            &iv_origin(base, inputs.frame, false),
            unaligned,
            &solved.solutions,
        )?,
        solved_by: SolvedBy::of(solved),
        solved_set: MountSet::Frame,
        aligned: Some(AlignedReport {
            alignment: align::report(&base.origin, &alignment, &[frame])?,
            solved_by: SolvedBy::of(aligned),
            solutions: reports(
                &iv_origin(base, inputs.frame, true),
                aligned_preset,
                &aligned.solutions,
            )?,
        }),
        other_reading: Some(OtherReading {
            frame_condition: other.name(),
            solved_by: SolvedBy::of(second_solved),
            solutions: reports(
                &iv_origin(base, other, false),
                second_unaligned,
                &second_solved.solutions,
            )?,
            aligned_solved_by: SolvedBy::of(second_aligned),
            aligned_solutions: reports(
                &iv_origin(base, other, true),
                second_aligned_preset,
                &second_aligned.solutions,
            )?,
        }),
        layouts,
        notes,
        layout: None,
        saved: [
            saved_layouts(
                "example4",
                &iv_label(inputs.frame, false),
                &solved.solutions,
            ),
            saved_layouts(
                "example4_aligned",
                &iv_label(inputs.frame, true),
                &aligned.solutions,
            ),
        ]
        .concat(),
    })
}

/// `designs` and the coupled-roll layout of the same frame inertia, when one was found.
fn with_coupled_roll(mut designs: Vec<usize>, layouts: &[Layout], aligned: bool) -> Vec<usize> {
    designs.extend(
        layouts
            .iter()
            .filter(|l| matches!(l.reading, Reading::CoupledRoll) && l.aligned == aligned)
            .map(|l| l.design),
    );
    designs
}

/// Example IV's other reading of (31a–e), solved like the chosen one.
#[derive(Debug, Serialize)]
pub struct OtherReading {
    pub frame_condition: &'static str,
    #[serde(flatten)]
    pub solved_by: SolvedBy,
    pub solutions: Vec<SolutionReport>,
    pub aligned_solved_by: SolvedBy,
    pub aligned_solutions: Vec<SolutionReport>,
}
