//! Whether a solved design can be built: its solved values (γ, principal stiffnesses) lie within
//! the user's bounds, and every mount of the designed set sits outside its body, modelled (as the
//! paper does for Fig. 2) as the rectangular prism with the body's mass and moments of inertia,
//! Eq. (19). Also the inertial γ' of the solved locations, which is how the paper's tables report
//! locations. (A solved stiffness ≤ 0 is no mount: the solvers drop such a root, as one with
//! λ_TRA ≤ 0, before it gets here.)

use nalgebra::{Matrix3, Vector3};

use crate::design::layout::sign_pattern;
use crate::design::parameters::{GammaDesign, GammaParameter, MountSet, Unknown};
use crate::design_file::plausible::short;
use crate::sweep::evaluator::MAX_SOLVED;
use crate::sweep::parameter::SweepParameter;
use crate::sweep::wide::{Wide, wide};
use crate::transform::TraFrame;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FeasibilityError {
    #[error("the solved parameters mix powertrain and frame mounts")]
    MixedSets,
    #[error(
        "the {body} inertia fits no rectangular prism (Eq. 19 gives a non-positive squared length)"
    )]
    NoPrism { body: &'static str },
    #[error("the reference location r_0 has a zero inertial component: γ' is undefined")]
    ZeroReference,
    #[error("--bounds: lo must not exceed hi, got {}:{}", short(*.lo), short(*.hi))]
    Bounds { lo: f64, hi: f64 },
    #[error(
        "--bounds `{name}`: not a solved parameter (solved: {solved}); bounds judge solved values only"
    )]
    NotSolved { name: Unknown, solved: String },
    #[error("--bounds `{0}`: given twice")]
    Repeated(Unknown),
}

/// What `--bounds` asks of the solved values: a range for every solved γ (`LO:HI`), and ranges
/// by name (`NAME=LO:HI`: a γ, or a principal stiffness in N/m), a named range taking precedence
/// over the γ one. A solved value without a range is always in bounds.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Bounds {
    pub gamma: Option<(f64, f64)>,
    pub named: Vec<(Unknown, (f64, f64))>,
}

impl Bounds {
    /// One range for every solved γ, as `--bounds LO:HI`.
    pub fn gamma(range: Option<(f64, f64)>) -> Self {
        Self {
            gamma: range,
            named: Vec::new(),
        }
    }

    /// The range each of `solved` must lie in, in its order.
    fn per_value(&self, solved: &[Unknown]) -> Result<Vec<Option<(f64, f64)>>, FeasibilityError> {
        let ranges = self.gamma.iter().chain(self.named.iter().map(|(_, r)| r));
        if let Some(&(lo, hi)) = ranges.into_iter().find(|(lo, hi)| lo > hi) {
            return Err(FeasibilityError::Bounds { lo, hi });
        }
        for (i, (name, _)) in self.named.iter().enumerate() {
            if self.named[..i].iter().any(|(n, _)| n == name) {
                return Err(FeasibilityError::Repeated(*name));
            }
            if !solved.contains(name) {
                return Err(FeasibilityError::NotSolved {
                    name: *name,
                    solved: solved
                        .iter()
                        .map(|p| p.to_string())
                        .collect::<Vec<_>>()
                        .join(", "),
                });
            }
        }
        Ok(solved
            .iter()
            .map(|p| {
                let named = self.named.iter().find(|(n, _)| n == p).map(|(_, r)| *r);
                named.or(self.gamma.filter(|_| p.location().is_some()))
            })
            .collect())
    }
}

/// The facts about one root that the sweep reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootFacts {
    /// γ' of the solved locations, in their order among the solved values (stiffnesses have
    /// none).
    pub gamma_inertial: [f64; MAX_SOLVED],
    pub in_bounds: bool,
    pub outside_body: bool,
}

/// The columns of a block that [`Feasibility::block_facts`] judges, laid out as in
/// [`SolvedBlock`](crate::sweep::evaluator::SolvedBlock), with `slots` root slots per design.
#[derive(Debug, Clone, Copy)]
pub struct BlockIn<'a> {
    pub swept: &'a [f64],
    pub gamma: &'a [f64],
    pub len: usize,
    pub slots: usize,
}

struct BlockFactsJob<'a> {
    feasibility: &'a Feasibility,
    block: BlockIn<'a>,
    inertial: bool,
    facts: &'a mut BlockFacts,
}

impl Wide for BlockFactsJob<'_> {
    #[inline(always)]
    fn run(self) {
        self.feasibility
            .block_facts_now(self.block, self.inertial, self.facts);
    }
}

/// [`Feasibility::block_facts`] of a block: root slot r of design d at `[r * len + d]`, γ' k of
/// that slot (the k-th solved location) at `gamma_inertial[(r * locations + k) * len + d]` (when
/// asked for).
#[derive(Debug, Clone, Default)]
pub struct BlockFacts {
    pub in_bounds: Vec<bool>,
    pub outside_body: Vec<bool>,
    /// Both.
    pub feasible: Vec<bool>,
    pub gamma_inertial: Vec<f64>,
    /// Per design: the mounts that no root moves sit outside the body.
    others_outside: Vec<bool>,
    /// One mount's s ⊙ γ ⊙ r_0 and its r' per design, a column per axis.
    tra: [Vec<f64>; 3],
    inertial: [Vec<f64>; 3],
}

/// Where a parameter sits in the flat γ array of one mount set.
fn slot(p: &GammaParameter) -> usize {
    3 * p.mount + p.axis.index()
}

/// Where the γ of one slot of a design comes from.
#[derive(Debug, Clone, Copy)]
enum Source {
    /// The base design's value.
    Base(f64),
    /// A swept value, by its index.
    Swept(usize),
    /// A solved value, by its index among the solved values.
    Solved(usize),
}

/// What a judgement takes from the design itself: its γ, the scales of Eq. (25) in Γ_TRA and in
/// Γ', ℜ'ᵀ and the prism of Eq. (19).
struct Geometry {
    /// Flat like `Feasibility::sources`.
    gammas: Vec<f64>,
    scale_tra_m: Vec<f64>,
    to_inertial: Matrix3<f64>,
    inertial_scale_m: Vec<f64>,
    half_lengths_m: Vector3<f64>,
}

impl Geometry {
    /// `locations`: (index among the solved values, location) of each solved location.
    fn of(
        design: &GammaDesign,
        set: MountSet,
        locations: &[(usize, GammaParameter)],
    ) -> Result<Self, FeasibilityError> {
        let (body, body_name, reference) = match set {
            MountSet::Powertrain => (
                &design.base.powertrain,
                "powertrain",
                design.powertrain_reference_tra_m,
            ),
            MountSet::Frame => (&design.base.frame, "frame", design.frame_reference_tra_m),
        };
        let lengths = body
            .prism_lengths_m()
            .ok_or(FeasibilityError::NoPrism { body: body_name })?;
        let gammas = design.gammas(set);
        let count = gammas.len();
        let scale_tra_m = (0..count)
            .flat_map(|i| {
                let s = sign_pattern(i, count).component_mul(&reference);
                [s.x, s.y, s.z]
            })
            .collect();
        let tra = TraFrame::from_inertia(&design.base.powertrain.inertia_kg_m2, design.base.y_axis);
        let to_inertial = tra.rotation.matrix().transpose();
        let reference_inertial = to_inertial * reference;
        let inertial_scale_m: Vec<f64> = locations
            .iter()
            .map(|(_, p)| {
                sign_pattern(p.mount, count)[p.axis.index()] * reference_inertial[p.axis.index()]
            })
            .collect();
        if inertial_scale_m.contains(&0.0) {
            return Err(FeasibilityError::ZeroReference);
        }
        Ok(Self {
            gammas: gammas.iter().flat_map(|g| g.iter().copied()).collect(),
            scale_tra_m,
            to_inertial,
            inertial_scale_m,
            half_lengths_m: lengths / 2.0,
        })
    }
}

#[derive(Debug, Clone)]
pub struct Feasibility {
    set: MountSet,
    /// The γ of every mount of the set, flat `[3 * mount + axis]`.
    sources: Vec<Source>,
    solved: Vec<Unknown>,
    /// The range of each solved value, if it has one.
    value_bounds: Vec<Option<(f64, f64)>>,
    /// The number of solved locations: the γ' per root.
    locations: usize,
    /// Mounts with a solved slot (judged per root), each with, on each axis, the index of its
    /// solved γ among the locations (its γ' column), and the other mounts (judged once per
    /// design).
    solved_mounts: Vec<(usize, [Option<usize>; 3])>,
    other_mounts: Vec<usize>,
    /// s_i ⊙ r_0 in Γ_TRA per mount (Eq. 25), flat like `sources`.
    scale_tra_m: Vec<f64>,
    /// ℜ'ᵀ: Γ_TRA → Γ'.
    to_inertial: Matrix3<f64>,
    /// s_i ⊙ r'_0 per solved location: the denominators of γ'.
    inertial_scale_m: Vec<f64>,
    half_lengths_m: Vector3<f64>,
    bounds: Bounds,
}

impl Feasibility {
    pub fn new(
        design: &GammaDesign,
        swept: &[SweepParameter],
        solved: &[Unknown],
        bounds: Bounds,
    ) -> Result<Self, FeasibilityError> {
        let value_bounds = bounds.per_value(solved)?;
        let set = solved.first().map_or(MountSet::Powertrain, |p| p.mount().0);
        if solved.iter().any(|p| p.mount().0 != set) {
            return Err(FeasibilityError::MixedSets);
        }
        // (index among the solved values, location)
        let locations: Vec<(usize, GammaParameter)> = solved
            .iter()
            .enumerate()
            .filter_map(|(j, p)| Some((j, p.location()?)))
            .collect();
        let geometry = Geometry::of(design, set, &locations)?;
        let count = design.gammas(set).len();
        let mut sources: Vec<Source> = geometry.gammas.iter().map(|v| Source::Base(*v)).collect();
        for (i, p) in swept.iter().enumerate() {
            if let Some(g) = p.gamma().filter(|g| g.set == set) {
                sources[slot(&g)] = Source::Swept(i);
            }
        }
        let solved_slots: Vec<usize> = locations.iter().map(|(_, p)| slot(p)).collect();
        for ((j, _), s) in locations.iter().zip(&solved_slots) {
            sources[*s] = Source::Solved(*j);
        }
        let (solved_mounts, other_mounts): (Vec<usize>, Vec<usize>) =
            (0..count).partition(|m| solved_slots.iter().any(|s| s / 3 == *m));
        let solved_mounts = solved_mounts
            .into_iter()
            .map(|m| {
                let axes =
                    std::array::from_fn(|k| solved_slots.iter().position(|s| *s == 3 * m + k));
                (m, axes)
            })
            .collect();
        Ok(Self {
            set,
            sources,
            solved: solved.to_vec(),
            value_bounds,
            locations: locations.len(),
            solved_mounts,
            other_mounts,
            scale_tra_m: geometry.scale_tra_m,
            to_inertial: geometry.to_inertial,
            inertial_scale_m: geometry.inertial_scale_m,
            half_lengths_m: geometry.half_lengths_m,
            bounds,
        })
    }

    /// The same judgement on another design that already holds its swept values (a swept
    /// inertia moves the prism of Eq. 19, Γ_TRA and the references): `facts` then ignores the
    /// swept values it is given.
    pub fn for_design(&self, design: &GammaDesign) -> Result<Self, FeasibilityError> {
        // What the solved values and the bounds fix is this judgement's; only the geometry is
        // the design's (the count of mounts, and so the mounts judged per root, is the same
        // for every design of a sweep; a design with another count is judged afresh).
        if design.gammas(self.set).len() * 3 != self.sources.len() {
            return Self::new(design, &[], &self.solved, self.bounds.clone());
        }
        let locations: Vec<(usize, GammaParameter)> = self
            .solved
            .iter()
            .enumerate()
            .filter_map(|(j, p)| Some((j, p.location()?)))
            .collect();
        let geometry = Geometry::of(design, self.set, &locations)?;
        let mut judged = self.clone();
        for (source, v) in judged.sources.iter_mut().zip(&geometry.gammas) {
            if !matches!(source, Source::Solved(_)) {
                *source = Source::Base(*v);
            }
        }
        judged.scale_tra_m = geometry.scale_tra_m;
        judged.to_inertial = geometry.to_inertial;
        judged.inertial_scale_m = geometry.inertial_scale_m;
        judged.half_lengths_m = geometry.half_lengths_m;
        Ok(judged)
    }

    /// The mount set whose layout is designed.
    pub fn set(&self) -> MountSet {
        self.set
    }

    /// Whether the mounts that no root moves sit outside the body: once per design.
    #[inline]
    pub fn design_facts(&self, swept_values: &[f64]) -> bool {
        self.other_mounts
            .iter()
            .all(|m| self.outside(&self.inertial_location_m(*m, swept_values, &[])))
    }

    /// The facts of one root of a design whose other mounts [`Feasibility::design_facts`]
    /// judged `others_outside`. Inlined into the row maker, which reads the facts in place.
    #[inline]
    pub fn root_facts(
        &self,
        swept_values: &[f64],
        others_outside: bool,
        solved_values: &[f64],
    ) -> RootFacts {
        let in_bounds = self
            .value_bounds
            .iter()
            .zip(solved_values)
            .all(|(b, g)| b.is_none_or(|(lo, hi)| lo <= *g && *g <= hi));
        let mut outside_body = others_outside;
        let mut gamma_inertial = [0.0; MAX_SOLVED];
        for (m, axes) in &self.solved_mounts {
            let r = self.inertial_location_m(*m, swept_values, solved_values);
            outside_body &= self.outside(&r);
            for (r, k) in r.iter().zip(axes) {
                if let Some(k) = *k {
                    gamma_inertial[k] = r / self.inertial_scale_m[k];
                }
            }
        }
        RootFacts {
            gamma_inertial,
            in_bounds,
            outside_body,
        }
    }

    /// [`Feasibility::design_facts`] and [`Feasibility::root_facts`] of every design and root
    /// slot of a block, column by column (as the batched kernel solves the block), with the same
    /// operations in the same order, so the facts are the same bit for bit. `swept` and `gamma`
    /// are laid out as in [`SolvedBlock`](crate::sweep::evaluator::SolvedBlock), `slots` root
    /// slots per design; slots past a design's roots get facts of whatever they hold. γ' (its
    /// divisions) only when `inertial`: a sweep without an output file needs the γ' of its
    /// `--top` rows only.
    pub fn block_facts(&self, block: BlockIn<'_>, inertial: bool, facts: &mut BlockFacts) {
        wide(BlockFactsJob {
            feasibility: self,
            block,
            inertial,
            facts,
        });
    }

    #[inline(always)]
    fn block_facts_now(&self, block: BlockIn<'_>, inertial: bool, facts: &mut BlockFacts) {
        let BlockIn {
            swept,
            gamma,
            len,
            slots,
        } = block;
        let n = self.solved.len();
        let locations = self.locations;
        for column in facts.tra.iter_mut().chain(facts.inertial.iter_mut()) {
            column.resize(len, 0.0);
        }
        facts.others_outside.clear();
        facts.others_outside.resize(len, true);
        for m in &self.other_mounts {
            self.inertial_locations_block(*m, swept, &[], len, facts);
            self.mark_outside(&facts.inertial, &mut facts.others_outside);
        }
        facts.in_bounds.clear();
        facts.in_bounds.resize(slots * len, true);
        facts.outside_body.resize(slots * len, true);
        facts.gamma_inertial.clear();
        facts
            .gamma_inertial
            .resize(if inertial { slots * locations * len } else { 0 }, 0.0);
        for slot in 0..slots {
            let solved = &gamma[slot * n * len..(slot + 1) * n * len];
            let in_bounds = &mut facts.in_bounds[slot * len..(slot + 1) * len];
            for (bounds, column) in self.value_bounds.iter().zip(solved.chunks_exact(len)) {
                if let Some((lo, hi)) = *bounds {
                    for (b, g) in in_bounds.iter_mut().zip(column) {
                        *b &= lo <= *g && *g <= hi;
                    }
                }
            }
            facts.outside_body[slot * len..(slot + 1) * len].copy_from_slice(&facts.others_outside);
            for (m, axes) in &self.solved_mounts {
                self.inertial_locations_block(*m, swept, solved, len, facts);
                let outside = &mut facts.outside_body[slot * len..(slot + 1) * len];
                self.mark_outside(&facts.inertial, outside);
                if !inertial {
                    continue;
                }
                for (r, k) in facts.inertial.iter().zip(axes) {
                    if let Some(k) = *k {
                        let scale = self.inertial_scale_m[k];
                        let column =
                            &mut facts.gamma_inertial[(slot * locations + k) * len..][..len];
                        for (g, r) in column.iter_mut().zip(r) {
                            *g = r / scale;
                        }
                    }
                }
            }
        }
        facts.feasible.clear();
        facts.feasible.extend_from_slice(&facts.in_bounds);
        for (f, o) in facts.feasible.iter_mut().zip(&facts.outside_body) {
            *f &= *o;
        }
    }

    /// [`Feasibility::inertial_location_m`] of one mount for every design of a block, into
    /// `facts.inertial` (one column per inertial axis).
    #[inline(always)]
    fn inertial_locations_block(
        &self,
        mount: usize,
        swept: &[f64],
        solved: &[f64],
        len: usize,
        facts: &mut BlockFacts,
    ) {
        let scale = &self.scale_tra_m[3 * mount..3 * mount + 3];
        for (k, tra) in facts.tra.iter_mut().enumerate() {
            let s = scale[k];
            let from = match self.sources[3 * mount + k] {
                Source::Base(g) => {
                    tra.fill(g * s);
                    continue;
                }
                Source::Swept(i) => &swept[i * len..][..len],
                Source::Solved(j) => &solved[j * len..][..len],
            };
            for (t, g) in tra.iter_mut().zip(from) {
                *t = g * s;
            }
        }
        let m = &self.to_inertial;
        let [t0, t1, t2] = &facts.tra;
        for (i, r) in facts.inertial.iter_mut().enumerate() {
            let (m0, m1, m2) = (m[(i, 0)], m[(i, 1)], m[(i, 2)]);
            for (((r, a), b), c) in r.iter_mut().zip(t0).zip(t1).zip(t2) {
                *r = m0 * a + m1 * b + m2 * c;
            }
        }
    }

    /// Clears the flag of every design whose mount, at the inertial locations `r` (a column per
    /// axis), is not [`Feasibility::outside`] the body.
    #[inline(always)]
    fn mark_outside(&self, r: &[Vec<f64>; 3], flags: &mut [bool]) {
        let [h0, h1, h2] = [0, 1, 2].map(|k| self.half_lengths_m[k]);
        for (((o, x), y), z) in flags.iter_mut().zip(&r[0]).zip(&r[1]).zip(&r[2]) {
            *o &= (x.abs() >= h0) | (y.abs() >= h1) | (z.abs() >= h2);
        }
    }

    /// r' = ℜ'ᵀ (s ⊙ γ ⊙ r_0) of one mount, Eq. (25). Written out: the products and sums of
    /// nalgebra's matrix-vector product in its order (column by column), without its generic
    /// loop, so the values are those of `to_inertial * tra` bit for bit.
    #[inline(always)]
    fn inertial_location_m(
        &self,
        mount: usize,
        swept_values: &[f64],
        solved_values: &[f64],
    ) -> [f64; 3] {
        let gamma = |k: usize| match self.sources[3 * mount + k] {
            Source::Base(g) => g,
            Source::Swept(i) => swept_values[i],
            Source::Solved(j) => solved_values[j],
        };
        let scale = &self.scale_tra_m[3 * mount..3 * mount + 3];
        let tra = [
            gamma(0) * scale[0],
            gamma(1) * scale[1],
            gamma(2) * scale[2],
        ];
        let m = &self.to_inertial;
        std::array::from_fn(|i| m[(i, 0)] * tra[0] + m[(i, 1)] * tra[1] + m[(i, 2)] * tra[2])
    }

    /// On the surface counts as outside: the paper's Example I mounts sit on the faces.
    #[inline(always)]
    fn outside(&self, r: &[f64; 3]) -> bool {
        (0..3).any(|k| r[k].abs() >= self.half_lengths_m[k])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::random::{stream_key, unit};
    use crate::sweep::setup::Plan;

    fn unknowns(locations: &[GammaParameter]) -> Vec<Unknown> {
        locations.iter().copied().collect()
    }

    /// Example II with three swept locations and its kernel's four solved ones.
    fn example_ii_swept_and_solved() -> (Plan, Vec<SweepParameter>, Vec<GammaParameter>) {
        let plan = crate::sweep::setup::preset(2).expect("Example II");
        let swept = ["gy_m1", "gz_m3", "gx_m4"].map(|n| n.parse().expect("name"));
        let solved = ["gy_m2", "gy_m4", "gz_m2", "gz_m4"].map(|n| n.parse().expect("name"));
        (plan, swept.to_vec(), solved.to_vec())
    }

    /// The facts of random roots against the design itself: its mounts placed by Eq. (25) and
    /// turned into the inertial axes (`GammaDesign::gamma_inertial`), the prism of Eq. (19).
    #[test]
    fn root_facts_are_those_of_the_design_with_the_swept_and_solved_values() {
        let (plan, swept, solved) = example_ii_swept_and_solved();
        let bounds = Some((-0.9, 0.9));
        let feasibility = Feasibility::new(
            &plan.design,
            &swept,
            &unknowns(&solved),
            Bounds::gamma(bounds),
        )
        .expect("feasibility");
        let half = plan
            .design
            .base
            .powertrain
            .prism_lengths_m()
            .expect("prism")
            / 2.0;
        let tra = TraFrame::from_inertia(
            &plan.design.base.powertrain.inertia_kg_m2,
            plan.design.base.y_axis,
        );
        let key = stream_key(5, 0);
        let mut outside_seen = [false; 2];
        for i in 0..400u64 {
            let draw = |k: u64| 2.4 * unit(key, 8 * i + k) - 1.2;
            let swept_values: Vec<f64> = (0..3).map(draw).collect();
            let solved_values: Vec<f64> = (3..7).map(draw).collect();
            let mut design = plan.design.clone();
            for (p, v) in swept.iter().zip(&swept_values) {
                design.set(p.gamma().expect("γ"), *v);
            }
            for (p, v) in solved.iter().zip(&solved_values) {
                design.set(*p, *v);
            }
            let others = feasibility.design_facts(&swept_values);
            let facts = feasibility.root_facts(&swept_values, others, &solved_values);
            let inertial = design.gamma_inertial(MountSet::Powertrain);
            for (j, p) in solved.iter().enumerate() {
                let expected = inertial[p.mount][p.axis.index()].expect("γ'");
                let got = facts.gamma_inertial[j];
                assert!(
                    (got - expected).abs() <= 1e-12 * expected.abs().max(1.0),
                    "{p}"
                );
            }
            let margins: Vec<f64> = (0..4)
                .map(|m| {
                    let r = tra.vector_to_inertial(&design.position_tra(MountSet::Powertrain, m));
                    (0..3)
                        .map(|k| r[k].abs() - half[k])
                        .fold(f64::NEG_INFINITY, f64::max)
                })
                .collect();
            // A mount within rounding of a face may go either way.
            if margins.iter().all(|m| m.abs() > 1e-12) {
                let outside = margins.iter().all(|m| *m > 0.0);
                assert_eq!(facts.outside_body, outside, "design {i}: {margins:?}");
                outside_seen[usize::from(outside)] = true;
            }
            let in_bounds = solved_values.iter().all(|g| (-0.9..=0.9).contains(g));
            assert_eq!(facts.in_bounds, in_bounds);
        }
        assert_eq!(outside_seen, [true, true], "both verdicts occur");
    }

    /// The block's columns give the facts of each design and root slot, bit for bit.
    #[test]
    fn block_facts_are_root_facts_bit_for_bit() {
        let (plan, swept, solved) = example_ii_swept_and_solved();
        let key = stream_key(8, 2);
        let (len, slots) = (37, 2);
        let draw = |i: usize| 2.4 * unit(key, i as u64) - 1.2;
        let swept_columns: Vec<f64> = (0..3 * len).map(draw).collect();
        let gamma: Vec<f64> = (0..slots * 4 * len).map(|i| draw(1000 + i)).collect();
        for bounds in [None, Some((-0.9, 0.9))] {
            let feasibility = Feasibility::new(
                &plan.design,
                &swept,
                &unknowns(&solved),
                Bounds::gamma(bounds),
            )
            .expect("feasibility");
            let mut facts = BlockFacts::default();
            let block = BlockIn {
                swept: &swept_columns,
                gamma: &gamma,
                len,
                slots,
            };
            feasibility.block_facts(block, true, &mut facts);
            let mut verdicts = [0; 2];
            for d in 0..len {
                let values: Vec<f64> = (0..3).map(|i| swept_columns[i * len + d]).collect();
                let others = feasibility.design_facts(&values);
                for slot in 0..slots {
                    let g: Vec<f64> = (0..4).map(|j| gamma[(slot * 4 + j) * len + d]).collect();
                    let expected = feasibility.root_facts(&values, others, &g);
                    let at = slot * len + d;
                    assert_eq!(facts.in_bounds[at], expected.in_bounds, "design {d}");
                    assert_eq!(facts.outside_body[at], expected.outside_body, "design {d}");
                    verdicts[usize::from(expected.outside_body)] += 1;
                    for j in 0..4 {
                        let got = facts.gamma_inertial[(slot * 4 + j) * len + d];
                        assert_eq!(got.to_bits(), expected.gamma_inertial[j].to_bits());
                    }
                }
            }
            assert!(
                verdicts.iter().all(|v| *v > 0),
                "both verdicts occur: {verdicts:?}"
            );
        }
    }

    /// A solved stiffness moves no mount and has no γ': a mixed selection's locations get the
    /// facts of the locations alone, its stiffness only its own named range, in the block as
    /// per root.
    #[test]
    fn a_solved_stiffness_is_judged_by_its_named_range_only() {
        let plan = crate::sweep::setup::preset(2).expect("Example II");
        let mixed: Vec<Unknown> = ["gy_m2", "kz_m4_n_per_m", "gz_m2"]
            .iter()
            .map(|n| n.parse::<Unknown>().expect("name"))
            .collect();
        let locations: Vec<GammaParameter> = ["gy_m2", "gz_m2"]
            .iter()
            .map(|n| n.parse().expect("name"))
            .collect();
        let (gamma, stiffness) = ((-0.9, 0.9), (5e5, 9e5));
        let bounds = Bounds {
            gamma: Some(gamma),
            named: vec![(mixed[1], stiffness)],
        };
        let feasibility = Feasibility::new(&plan.design, &[], &mixed, bounds).expect("feasibility");
        let alone = Feasibility::new(
            &plan.design,
            &[],
            &unknowns(&locations),
            Bounds::gamma(Some(gamma)),
        )
        .expect("feasibility");
        let key = stream_key(9, 3);
        let len = 64;
        let draw = |i: usize| unit(key, i as u64);
        // Column j of the block: γ in [-1.2, 1.2], the stiffness in [3e5, 1.1e6] N/m.
        let values: Vec<f64> = (0..3 * len)
            .map(|i| match i / len {
                1 => 3e5 + 8e5 * draw(i),
                _ => 2.4 * draw(i) - 1.2,
            })
            .collect();
        let mut facts = BlockFacts::default();
        let block = BlockIn {
            swept: &[],
            gamma: &values,
            len,
            slots: 1,
        };
        feasibility.block_facts(block, true, &mut facts);
        let mut verdicts = [0; 2];
        for d in 0..len {
            let root = [values[d], values[len + d], values[2 * len + d]];
            let facts_of = feasibility.root_facts(&[], feasibility.design_facts(&[]), &root);
            let of_locations = alone.root_facts(&[], alone.design_facts(&[]), &[root[0], root[2]]);
            let in_range = |(lo, hi): (f64, f64), v: f64| lo <= v && v <= hi;
            let expected = in_range(gamma, root[0])
                && in_range(stiffness, root[1])
                && in_range(gamma, root[2]);
            assert_eq!(facts_of.in_bounds, expected, "design {d}: {root:?}");
            verdicts[usize::from(expected)] += 1;
            assert_eq!(facts_of.outside_body, of_locations.outside_body);
            assert_eq!(
                facts_of.gamma_inertial[..2],
                of_locations.gamma_inertial[..2]
            );
            assert_eq!(facts.in_bounds[d], facts_of.in_bounds);
            assert_eq!(facts.outside_body[d], facts_of.outside_body);
            for k in 0..2 {
                let got = facts.gamma_inertial[k * len + d];
                assert_eq!(got.to_bits(), facts_of.gamma_inertial[k].to_bits());
            }
        }
        assert!(
            verdicts.iter().all(|v| *v > 0),
            "both verdicts: {verdicts:?}"
        );
        let not_solved = Bounds {
            gamma: None,
            named: vec![("kz_m3_n_per_m".parse().expect("name"), stiffness)],
        };
        assert!(matches!(
            Feasibility::new(&plan.design, &[], &mixed, not_solved),
            Err(FeasibilityError::NotSolved { .. })
        ));
    }

    /// The written-out product is nalgebra's `ℜ'ᵀ · r`, to the last bit.
    #[test]
    fn inertial_locations_are_the_matrix_product_bit_for_bit() {
        let plan = crate::sweep::setup::preset(2).expect("Example II");
        let solved: Vec<GammaParameter> = ["gy_m2", "gz_m2"]
            .iter()
            .map(|n| n.parse().expect("name"))
            .collect();
        let feasibility =
            Feasibility::new(&plan.design, &[], &unknowns(&solved), Bounds::default())
                .expect("feasibility");
        let key = stream_key(6, 1);
        for i in 0..1000u64 {
            let solved_values = [
                4.0 * unit(key, 2 * i) - 2.0,
                4.0 * unit(key, 2 * i + 1) - 2.0,
            ];
            for mount in 0..4 {
                let got = feasibility.inertial_location_m(mount, &[], &solved_values);
                let gamma: Vec<f64> = (0..3)
                    .map(|k| match feasibility.sources[3 * mount + k] {
                        Source::Base(g) => g,
                        Source::Solved(j) => solved_values[j],
                        Source::Swept(_) => unreachable!("nothing is swept"),
                    })
                    .collect();
                let s = &feasibility.scale_tra_m[3 * mount..];
                let tra = Vector3::new(gamma[0] * s[0], gamma[1] * s[1], gamma[2] * s[2]);
                let expected = feasibility.to_inertial * tra;
                for k in 0..3 {
                    assert_eq!(got[k].to_bits(), expected[k].to_bits(), "mount {mount}");
                }
            }
        }
    }
}
