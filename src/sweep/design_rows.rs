//! From one solved design to its rows: feasibility, γ', the optional score, the `--top` offer and
//! the tallies, shared by every evaluator.

use serde::{Deserialize, Serialize};

use crate::design::parameters::{GammaDesign, GammaParameter};
use crate::sweep::evaluator::{Root, Status};
use crate::sweep::feasibility::Feasibility;
use crate::sweep::rows::{RootValues, RowBuffer};
use crate::sweep::score::roll_energy_fraction;
use crate::sweep::top::TopK;
use crate::sweep::variation::Variation;

/// Counts over the designs of a sweep; the rows of a sweep file add up to `rows`.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Tally {
    pub designs: u64,
    /// One per root, plus one per design without a root.
    pub rows: u64,
    pub roots: u64,
    pub feasible_roots: u64,
    /// Designs per status, in the order of `Status::ALL`.
    pub designs_by_status: [u64; Status::ALL.len()],
}

impl Tally {
    pub fn add(&mut self, other: &Tally) {
        self.designs += other.designs;
        self.rows += other.rows;
        self.roots += other.roots;
        self.feasible_roots += other.feasible_roots;
        for (a, b) in self
            .designs_by_status
            .iter_mut()
            .zip(other.designs_by_status)
        {
            *a += b;
        }
    }
}

/// Where one design's rows go: the file's buffer, the ranking, or both.
pub struct Sinks<'a> {
    pub rows: Option<&'a mut RowBuffer>,
    pub top: Option<&'a mut TopK>,
    pub tally: &'a mut Tally,
}

pub struct RowMaker {
    feasibility: Feasibility,
    solved: Vec<GammaParameter>,
    variation: Variation,
    score: bool,
}

/// What the rows of one design with roots are judged on. Boxed: a design is large, and this is
/// moved once per design, where the common case (neither box) must cost nothing.
struct Judged {
    /// The design's own judgement, when a swept inertia moves it; else the base design's.
    feasibility: Option<Box<Feasibility>>,
    /// The design with the swept values, when the score needs it.
    design: Option<Box<GammaDesign>>,
}

impl RowMaker {
    /// `feasibility` judges the base design; with a swept inertia every design gets its own.
    pub fn new(
        feasibility: Feasibility,
        solved: &[GammaParameter],
        variation: &Variation,
        score: bool,
    ) -> Self {
        Self {
            feasibility,
            solved: solved.to_vec(),
            variation: variation.clone(),
            score,
        }
    }

    pub fn scores(&self) -> bool {
        self.score
    }

    fn judge(&self, swept_values: &[f64]) -> Result<Judged, Status> {
        let per_design = self.variation.changes_inertia();
        if !per_design && !self.score {
            return Ok(Judged {
                feasibility: None,
                design: None,
            });
        }
        let design = self.variation.design(swept_values)?;
        let feasibility = if per_design {
            Some(Box::new(
                self.feasibility
                    .for_design(&design)
                    .map_err(|_| Status::NotApplicable)?,
            ))
        } else {
            None
        };
        Ok(Judged {
            feasibility,
            design: self.score.then(|| Box::new(design)),
        })
    }

    fn score(design: &GammaDesign, solved: &[GammaParameter], solved_gamma: &[f64]) -> Option<f64> {
        let mut design = design.clone();
        for (p, v) in solved.iter().zip(solved_gamma) {
            design.set(*p, *v);
        }
        roll_energy_fraction(&design)
    }

    /// Records design `index`.
    pub fn record(
        &self,
        index: u64,
        swept_values: &[f64],
        status: Status,
        roots: &[Root],
        sinks: &mut Sinks<'_>,
    ) {
        // A design with roots always reports `Roots`; evaluators leave `out` empty otherwise.
        let (status, judged) = match (roots.is_empty(), status) {
            (true, Status::Roots) => (Status::NoPositiveRoot, None),
            (true, status) => (status, None),
            (false, _) => match self.judge(swept_values) {
                Ok(judged) => (Status::Roots, Some(judged)),
                Err(status) => (status, None),
            },
        };
        let tally = &mut *sinks.tally;
        tally.designs += 1;
        let position = Status::ALL.iter().position(|s| *s == status).unwrap_or(0);
        tally.designs_by_status[position] += 1;
        let Some(judged) = judged else {
            tally.rows += 1;
            if let Some(rows) = sinks.rows.as_deref_mut() {
                rows.push_rootless(index, swept_values, status, self.scores());
            }
            return;
        };
        let solved_count = self.solved.len();
        let feasibility = judged.feasibility.as_deref().unwrap_or(&self.feasibility);
        let others_outside = feasibility.design_facts(swept_values);
        for (i, root) in roots.iter().enumerate() {
            let solved_gamma = &root.solved_gamma[..solved_count];
            let facts = feasibility.root_facts(swept_values, others_outside, solved_gamma);
            let values = RootValues {
                index: u8::try_from(i).unwrap_or(u8::MAX),
                lambda_rad2_per_s2: root.lambda_rad2_per_s2,
                solved_gamma,
                solved_gamma_inertial: &facts.gamma_inertial[..solved_count],
                in_bounds: facts.in_bounds,
                outside_body: facts.outside_body,
                score: judged
                    .design
                    .as_ref()
                    .and_then(|d| Self::score(d, &self.solved, solved_gamma)),
            };
            tally.rows += 1;
            tally.roots += 1;
            if values.feasible() {
                tally.feasible_roots += 1;
            }
            if let Some(rows) = sinks.rows.as_deref_mut() {
                rows.push_root(index, swept_values, &values, self.scores());
            }
            if let Some(top) = sinks.top.as_deref_mut() {
                top.offer(index, swept_values, &values);
            }
        }
    }
}
