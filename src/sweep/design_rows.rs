//! From one solved design to its rows: feasibility, γ', the optional score, the `--top` offer and
//! the tallies, shared by every evaluator.

use serde::{Deserialize, Serialize};

use crate::design::parameters::{GammaDesign, Unknown};
use crate::sweep::evaluator::{MAX_SOLVED, ROOT_SLOTS, Root, SolvedBlock, Status};
use crate::sweep::feasibility::{BlockFacts, BlockIn, Feasibility};
use crate::sweep::rows::{RootValues, RowBuffer};
use crate::sweep::score::roll_energy_fraction;
use crate::sweep::top::{RankBy, TopK};
use crate::sweep::variation::Variation;

/// Counts over the designs of a sweep; the rows of a sweep file add up to `rows`.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Tally {
    pub designs: u64,
    /// One per root, plus one per design without a root.
    pub rows: u64,
    pub roots: u64,
    pub feasible_roots: u64,
    /// Designs per status, in the order of `Status::ALL`; recorded as a map from status name to
    /// count ([`status_counts`]), so that records stay readable when a status is added.
    #[serde(with = "status_counts")]
    pub designs_by_status: [u64; Status::ALL.len()],
}

/// `designs_by_status` in a record: `{"roots": 12, …}`. A name missing from a record is a status
/// its writer did not have (0 designs); a name this binary does not know is refused, because the
/// record's designs would no longer add up. Records of older binaries hold a list in the order
/// of their `Status::ALL`, which only ever grew at its end: its first entries.
mod status_counts {
    use std::fmt;

    use serde::de::{self, MapAccess, SeqAccess, Visitor};
    use serde::ser::SerializeMap;
    use serde::{Deserializer, Serializer};

    use crate::sweep::evaluator::Status;

    type Counts = [u64; Status::ALL.len()];

    pub fn serialize<S: Serializer>(counts: &Counts, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(counts.len()))?;
        for (status, n) in Status::ALL.iter().zip(counts) {
            map.serialize_entry(status.name(), n)?;
        }
        map.end()
    }

    struct CountsVisitor;

    impl<'de> Visitor<'de> for CountsVisitor {
        type Value = Counts;

        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            f.write_str("a map from status name to number of designs")
        }

        fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Counts, A::Error> {
            let mut counts = [0; Status::ALL.len()];
            let mut seen = [false; Status::ALL.len()];
            while let Some(name) = map.next_key::<String>()? {
                let Some(status) = Status::from_name(&name) else {
                    let known: Vec<&str> = Status::ALL.iter().map(|s| s.name()).collect();
                    return Err(de::Error::custom(format!(
                        "designs_by_status: unknown status `{name}` (written by a newer \
                         rollaxis?); this one knows {}",
                        known.join(", ")
                    )));
                };
                if std::mem::replace(&mut seen[status.index()], true) {
                    return Err(de::Error::custom(format!(
                        "designs_by_status: status `{name}` twice"
                    )));
                }
                counts[status.index()] = map.next_value()?;
            }
            Ok(counts)
        }

        fn visit_seq<A: SeqAccess<'de>>(self, mut list: A) -> Result<Counts, A::Error> {
            let mut counts = [0; Status::ALL.len()];
            let mut len = 0;
            while let Some(n) = list.next_element::<u64>()? {
                let Some(slot) = counts.get_mut(len) else {
                    return Err(de::Error::custom(format!(
                        "designs_by_status: more statuses than the {} this rollaxis knows \
                         (written by a newer one?)",
                        Status::ALL.len()
                    )));
                };
                *slot = n;
                len += 1;
            }
            Ok(counts)
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Counts, D::Error> {
        deserializer.deserialize_any(CountsVisitor)
    }
}

impl Tally {
    fn count(&mut self, status: Status) {
        self.designs += 1;
        self.designs_by_status[status.index()] += 1;
    }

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
    solved: Vec<Unknown>,
    /// How many of `solved` are locations: the γ' per root.
    locations: usize,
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
        solved: &[Unknown],
        variation: &Variation,
        score: bool,
    ) -> Self {
        Self {
            feasibility,
            solved: solved.to_vec(),
            locations: solved.iter().filter(|p| p.location().is_some()).count(),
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

    fn score(design: &GammaDesign, solved: &[Unknown], solved_values: &[f64]) -> Option<f64> {
        let mut design = design.clone();
        for (p, v) in solved.iter().zip(solved_values) {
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
        tally.count(status);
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
            let solved_values = &root.solved[..solved_count];
            let facts = feasibility.root_facts(swept_values, others_outside, solved_values);
            let values = RootValues {
                index: u8::try_from(i).unwrap_or(u8::MAX),
                lambda_rad2_per_s2: root.lambda_rad2_per_s2,
                solved: solved_values,
                solved_gamma_inertial: &facts.gamma_inertial[..self.locations],
                in_bounds: facts.in_bounds,
                outside_body: facts.outside_body,
                score: judged
                    .design
                    .as_ref()
                    .and_then(|d| Self::score(d, &self.solved, solved_values)),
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

/// The scratch columns of [`RowMaker::record_block`], kept from block to block.
#[derive(Debug, Default)]
pub struct BlockRows {
    facts: BlockFacts,
    /// Ω_TRA of root slot r of design d at `[r * len + d]`.
    omega_hz: Vec<f64>,
    /// The swept values of one design.
    swept: Vec<f64>,
    /// The rows of the block in order: (design in the block, root slot or `None`).
    order: Vec<(usize, Option<u8>)>,
}

impl RowMaker {
    /// Whether [`RowMaker::record_block`] records as [`RowMaker::record`] does: every design is
    /// judged on the base design's feasibility and there is no score, which needs the design.
    pub fn takes_blocks(&self) -> bool {
        !self.score && !self.variation.changes_inertia()
    }

    /// Records every design of a block, as [`RowMaker::record`] records each (the same rows,
    /// tallies and `--top` offers), but column by column: the facts of every root slot at once,
    /// rows built column by column, and a root's `--top` row only when its key enters the list.
    /// Only when [`RowMaker::takes_blocks`].
    pub fn record_block(
        &self,
        block: &SolvedBlock<'_>,
        scratch: &mut BlockRows,
        sinks: &mut Sinks<'_>,
    ) {
        let len = block.len;
        let n = self.solved.len();
        let columns = BlockIn {
            swept: block.swept,
            gamma: block.gamma,
            len,
            slots: ROOT_SLOTS,
        };
        let rows = sinks.rows.as_deref_mut();
        self.feasibility
            .block_facts(columns, rows.is_some(), &mut scratch.facts);
        let facts = &scratch.facts;
        let feasible = |slot: usize, d: usize| facts.feasible[slot * len + d];
        let tally = &mut *sinks.tally;
        for status in block.status {
            tally.count(*status);
        }
        let roots: u64 = block.roots.iter().map(|r| u64::from(*r)).sum();
        let rootless = block.roots.iter().filter(|r| **r == 0).count() as u64;
        tally.roots += roots;
        tally.rows += roots + rootless;
        for (slot, flags) in facts.feasible.chunks_exact(len).enumerate() {
            let feasible = flags
                .iter()
                .zip(block.roots)
                .filter(|(f, roots)| **f && usize::from(**roots) > slot)
                .count();
            tally.feasible_roots += feasible as u64;
        }
        let omega =
            |slot: usize, d: usize| block.lambda[slot * len + d].sqrt() / std::f64::consts::TAU;
        if let Some(top) = sinks.top.as_deref_mut()
            && top.by == RankBy::Omega
        {
            let swept = &mut scratch.swept;
            swept.resize(block.swept.len() / len.max(1), 0.0);
            for d in 0..len {
                for slot in 0..usize::from(block.roots[d]) {
                    let design = block.first + d as u64;
                    if !feasible(slot, d) || !top.admits(omega(slot, d), design, slot as u8) {
                        continue;
                    }
                    for (v, column) in swept.iter_mut().zip(block.swept.chunks_exact(len)) {
                        *v = column[d];
                    }
                    let solved_values: [f64; MAX_SOLVED] = std::array::from_fn(|j| {
                        if j < n {
                            block.gamma[(slot * n + j) * len + d]
                        } else {
                            0.0
                        }
                    });
                    let root = self
                        .feasibility
                        .root_facts(swept, true, &solved_values[..n]);
                    top.offer(
                        design,
                        swept,
                        &RootValues {
                            index: slot as u8,
                            lambda_rad2_per_s2: block.lambda[slot * len + d],
                            solved: &solved_values[..n],
                            solved_gamma_inertial: &root.gamma_inertial[..self.locations],
                            in_bounds: true,
                            outside_body: true,
                            score: None,
                        },
                    );
                }
            }
        }
        if let Some(rows) = rows {
            scratch.order.clear();
            for d in 0..len {
                match block.roots[d] {
                    0 => scratch.order.push((d, None)),
                    roots => scratch.order.extend((0..roots).map(|r| (d, Some(r)))),
                }
            }
            scratch.omega_hz.clear();
            scratch.omega_hz.extend(
                block
                    .lambda
                    .iter()
                    .map(|l| l.sqrt() / std::f64::consts::TAU),
            );
            push_block_rows(rows, block, scratch, self.locations);
        }
    }
}

/// The rows of a block into `rows`, one column at a time (the values [`RowBuffer::push_root`]
/// and [`RowBuffer::push_rootless`] push row by row).
fn push_block_rows(
    rows: &mut RowBuffer,
    block: &SolvedBlock<'_>,
    scratch: &BlockRows,
    locations: usize,
) {
    let len = block.len;
    let n = block.solved;
    let order = &scratch.order;
    let facts = &scratch.facts;
    rows.design
        .extend(order.iter().map(|&(d, _)| block.first + d as u64));
    for (column, values) in rows.swept.iter_mut().zip(block.swept.chunks_exact(len)) {
        column.extend(order.iter().map(|&(d, _)| values[d]));
    }
    rows.has_root.extend(order.iter().map(|(_, r)| r.is_some()));
    rows.root.extend(order.iter().map(|(_, r)| r.unwrap_or(0)));
    rows.status
        .extend(order.iter().map(|&(d, _)| block.status[d]));
    // A root slot's value, or the 0 a row without a root holds.
    let float = |column: &mut Vec<f64>, values: &[f64], stride: usize, j: usize| {
        column.extend(order.iter().map(|&(d, slot)| match slot {
            Some(r) => values[(usize::from(r) * stride + j) * len + d],
            None => 0.0,
        }));
    };
    float(&mut rows.lambda_rad2_per_s2, block.lambda, 1, 0);
    float(&mut rows.omega_hz, &scratch.omega_hz, 1, 0);
    for (j, column) in rows.solved.iter_mut().enumerate() {
        float(column, block.gamma, n, j);
    }
    for (j, column) in rows.solved_gamma_inertial.iter_mut().enumerate() {
        float(column, &facts.gamma_inertial, locations, j);
    }
    let flag = |column: &mut Vec<bool>, value: &dyn Fn(usize) -> bool| {
        column.extend(order.iter().map(|&(d, slot)| match slot {
            Some(r) => value(usize::from(r) * len + d),
            None => false,
        }));
    };
    flag(&mut rows.in_bounds, &|i| facts.in_bounds[i]);
    flag(&mut rows.outside_body, &|i| facts.outside_body[i]);
    flag(&mut rows.feasible, &|i| {
        facts.in_bounds[i] && facts.outside_body[i]
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tally_from(counts: serde_json::Value) -> Result<Tally, serde_json::Error> {
        serde_json::from_value(serde_json::json!({
            "designs": 9, "rows": 9, "roots": 4, "feasible_roots": 2,
            "designs_by_status": counts,
        }))
    }

    /// Recorded by name, read back to the same counts; a name left out counts 0, an unknown
    /// name or a list longer than `Status::ALL` is refused with the name or the count.
    #[test]
    fn status_tallies_are_recorded_by_name() {
        let mut tally = Tally::default();
        for (status, n) in [(Status::Roots, 4), (Status::NonPositiveStiffness, 5)] {
            for _ in 0..n {
                tally.count(status);
            }
        }
        let json = serde_json::to_value(&tally).expect("json");
        assert_eq!(json["designs_by_status"]["non_positive_stiffness"], 5);
        assert_eq!(json["designs_by_status"]["singular"], 0);
        assert_eq!(serde_json::from_value::<Tally>(json).expect("read"), tally);

        let absent = tally_from(serde_json::json!({"roots": 4, "singular": 5})).expect("read");
        let mut expected = [0; Status::ALL.len()];
        expected[Status::Roots.index()] = 4;
        expected[Status::Singular.index()] = 5;
        assert_eq!(absent.designs_by_status, expected);
        let listed = tally_from(serde_json::json!([4, 0, 0, 5])).expect("an oldest record");
        assert_eq!(listed.designs_by_status, expected);

        let unknown = tally_from(serde_json::json!({"roots": 4, "melted": 5})).unwrap_err();
        assert!(
            unknown.to_string().contains("unknown status `melted`"),
            "{unknown}"
        );
        let twice = r#"{"designs": 0, "rows": 0, "roots": 0, "feasible_roots": 0,
                        "designs_by_status": {"roots": 1, "roots": 2}}"#;
        let twice = serde_json::from_str::<Tally>(twice).unwrap_err();
        assert!(twice.to_string().contains("`roots` twice"), "{twice}");
        let long = tally_from(serde_json::json!(vec![0; Status::ALL.len() + 1])).unwrap_err();
        assert!(long.to_string().contains("more statuses"), "{long}");
    }
}
