//! Whether a solved design can be built: its solved γ lie within the user's bounds, and every mount
//! of the designed set sits outside its body, modelled (as the paper does for Fig. 2) as the
//! rectangular prism with the body's mass and moments of inertia, Eq. (19). Also the inertial γ'
//! of the solved parameters, which is how the paper's tables report locations.

use nalgebra::{Matrix3, Vector3};

use crate::design::layout::sign_pattern;
use crate::design::parameters::{GammaDesign, GammaParameter, MountSet};
use crate::design_file::plausible::short;
use crate::model::RigidBody;
use crate::sweep::evaluator::MAX_SOLVED;
use crate::sweep::parameter::SweepParameter;
use crate::transform::TraFrame;

/// Eq. (19): (ℓx², ℓy², ℓz²) = (6/m) [[−1, 1, 1], [1, −1, 1], [1, 1, −1]] (Ix, Iy, Iz), with the
/// moments of inertia about the body's inertial axes Γ'. `None` when the moments fit no prism
/// (a moment larger than the sum of the other two).
pub fn prism_lengths_m(body: &RigidBody) -> Option<Vector3<f64>> {
    let i = body.inertia_kg_m2;
    let (ix, iy, iz) = (i[(0, 0)], i[(1, 1)], i[(2, 2)]);
    let scale = 6.0 / body.mass_kg;
    let squares = Vector3::new(-ix + iy + iz, ix - iy + iz, ix + iy - iz) * scale;
    squares
        .iter()
        .all(|s| *s > 0.0 && s.is_finite())
        .then(|| squares.map(f64::sqrt))
}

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
}

/// The facts about one root that the sweep reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootFacts {
    pub gamma_inertial: [f64; MAX_SOLVED],
    pub in_bounds: bool,
    pub outside_body: bool,
}

/// Where a parameter sits in the flat γ array of one mount set.
fn slot(p: &GammaParameter) -> usize {
    3 * p.mount + p.axis
}

/// Where the γ of one slot of a design comes from.
#[derive(Debug, Clone, Copy)]
enum Source {
    /// The base design's value.
    Base(f64),
    /// A swept value, by its index.
    Swept(usize),
    /// A solved value, by its index.
    Solved(usize),
}

#[derive(Debug, Clone)]
pub struct Feasibility {
    set: MountSet,
    /// The γ of every mount of the set, flat `[3 * mount + axis]`.
    sources: Vec<Source>,
    solved: Vec<GammaParameter>,
    solved_slots: Vec<usize>,
    /// Mounts with a solved slot (judged per root), each with the index of the solved value
    /// on each axis, and the other mounts (judged once per design).
    solved_mounts: Vec<(usize, [Option<usize>; 3])>,
    other_mounts: Vec<usize>,
    /// s_i ⊙ r_0 in Γ_TRA per mount (Eq. 25), flat like `sources`.
    scale_tra_m: Vec<f64>,
    /// ℜ'ᵀ: Γ_TRA → Γ'.
    to_inertial: Matrix3<f64>,
    /// s_i ⊙ r'_0 per solved parameter: the denominators of γ'.
    inertial_scale_m: Vec<f64>,
    half_lengths_m: Vector3<f64>,
    bounds: Option<(f64, f64)>,
}

impl Feasibility {
    pub fn new(
        design: &GammaDesign,
        swept: &[SweepParameter],
        solved: &[GammaParameter],
        bounds: Option<(f64, f64)>,
    ) -> Result<Self, FeasibilityError> {
        if let Some((lo, hi)) = bounds
            && lo > hi
        {
            return Err(FeasibilityError::Bounds { lo, hi });
        }
        let set = solved.first().map_or(MountSet::Powertrain, |p| p.set);
        if solved.iter().any(|p| p.set != set) {
            return Err(FeasibilityError::MixedSets);
        }
        let (body, body_name, reference) = match set {
            MountSet::Powertrain => (
                &design.base.powertrain,
                "powertrain",
                design.powertrain_reference_tra_m,
            ),
            MountSet::Frame => (&design.base.frame, "frame", design.frame_reference_tra_m),
        };
        let lengths = prism_lengths_m(body).ok_or(FeasibilityError::NoPrism { body: body_name })?;
        let gammas = design.gammas(set);
        let count = gammas.len();
        let mut sources: Vec<Source> = gammas
            .iter()
            .flat_map(|g| g.iter().map(|v| Source::Base(*v)))
            .collect();
        for (i, p) in swept.iter().enumerate() {
            if let Some(g) = p.gamma().filter(|g| g.set == set) {
                sources[slot(&g)] = Source::Swept(i);
            }
        }
        let scale_tra_m = (0..count)
            .flat_map(|i| {
                let s = sign_pattern(i, count).component_mul(&reference);
                [s.x, s.y, s.z]
            })
            .collect();
        let tra = TraFrame::from_inertia(&design.base.powertrain.inertia_kg_m2, design.base.y_axis);
        let to_inertial = tra.rotation.transpose();
        let reference_inertial = to_inertial * reference;
        let inertial_scale_m: Vec<f64> = solved
            .iter()
            .map(|p| sign_pattern(p.mount, count)[p.axis] * reference_inertial[p.axis])
            .collect();
        if inertial_scale_m.contains(&0.0) {
            return Err(FeasibilityError::ZeroReference);
        }
        let solved_slots: Vec<usize> = solved.iter().map(slot).collect();
        for (j, s) in solved_slots.iter().enumerate() {
            sources[*s] = Source::Solved(j);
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
            solved_slots,
            solved_mounts,
            other_mounts,
            scale_tra_m,
            to_inertial,
            inertial_scale_m,
            half_lengths_m: lengths / 2.0,
            bounds,
        })
    }

    /// The same judgement on another design that already holds its swept values (a swept
    /// inertia moves the prism of Eq. 19, Γ_TRA and the references): `facts` then ignores the
    /// swept values it is given.
    pub fn for_design(&self, design: &GammaDesign) -> Result<Self, FeasibilityError> {
        Self::new(design, &[], &self.solved, self.bounds)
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
        solved_gamma: &[f64],
    ) -> RootFacts {
        let in_bounds = self.bounds.is_none_or(|(lo, hi)| {
            solved_gamma[..self.solved_slots.len()]
                .iter()
                .all(|g| (lo..=hi).contains(g))
        });
        let mut outside_body = others_outside;
        let mut gamma_inertial = [0.0; MAX_SOLVED];
        for (m, axes) in &self.solved_mounts {
            let r = self.inertial_location_m(*m, swept_values, solved_gamma);
            outside_body &= self.outside(&r);
            for (r, j) in r.iter().zip(axes) {
                if let Some(j) = *j {
                    gamma_inertial[j] = r / self.inertial_scale_m[j];
                }
            }
        }
        RootFacts {
            gamma_inertial,
            in_bounds,
            outside_body,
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
        solved_gamma: &[f64],
    ) -> [f64; 3] {
        let gamma = |k: usize| match self.sources[3 * mount + k] {
            Source::Base(g) => g,
            Source::Swept(i) => swept_values[i],
            Source::Solved(j) => solved_gamma[j],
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

    /// The facts of random roots against the design itself: its mounts placed by Eq. (25) and
    /// turned into the inertial axes (`GammaDesign::gamma_inertial`), the prism of Eq. (19).
    #[test]
    fn root_facts_are_those_of_the_design_with_the_swept_and_solved_values() {
        let plan = crate::sweep::setup::preset(2).expect("Example II");
        let names = ["gy_m1", "gz_m3", "gx_m4"];
        let swept: Vec<SweepParameter> = names.iter().map(|n| n.parse().expect("name")).collect();
        let solved: Vec<GammaParameter> = ["gy_m2", "gy_m4", "gz_m2", "gz_m4"]
            .iter()
            .map(|n| n.parse().expect("name"))
            .collect();
        let bounds = Some((-0.9, 0.9));
        let feasibility =
            Feasibility::new(&plan.design, &swept, &solved, bounds).expect("feasibility");
        let half = prism_lengths_m(&plan.design.base.powertrain).expect("prism") / 2.0;
        let tra = TraFrame::from_inertia(
            &plan.design.base.powertrain.inertia_kg_m2,
            plan.design.base.y_axis,
        );
        let key = stream_key(5, 0);
        let mut outside_seen = [false; 2];
        for i in 0..400u64 {
            let draw = |k: u64| 2.4 * unit(key, 8 * i + k) - 1.2;
            let swept_values: Vec<f64> = (0..3).map(draw).collect();
            let solved_gamma: Vec<f64> = (3..7).map(draw).collect();
            let mut design = plan.design.clone();
            for (p, v) in swept.iter().zip(&swept_values) {
                design.set(p.gamma().expect("γ"), *v);
            }
            for (p, v) in solved.iter().zip(&solved_gamma) {
                design.set(*p, *v);
            }
            let others = feasibility.design_facts(&swept_values);
            let facts = feasibility.root_facts(&swept_values, others, &solved_gamma);
            let inertial = design.gamma_inertial(MountSet::Powertrain);
            for (j, p) in solved.iter().enumerate() {
                let expected = inertial[p.mount][p.axis].expect("γ'");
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
            let in_bounds = solved_gamma.iter().all(|g| (-0.9..=0.9).contains(g));
            assert_eq!(facts.in_bounds, in_bounds);
        }
        assert_eq!(outside_seen, [true, true], "both verdicts occur");
    }

    /// The written-out product is nalgebra's `ℜ'ᵀ · r`, to the last bit.
    #[test]
    fn inertial_locations_are_the_matrix_product_bit_for_bit() {
        let plan = crate::sweep::setup::preset(2).expect("Example II");
        let solved: Vec<GammaParameter> = ["gy_m2", "gz_m2"]
            .iter()
            .map(|n| n.parse().expect("name"))
            .collect();
        let feasibility = Feasibility::new(&plan.design, &[], &solved, None).expect("feasibility");
        let key = stream_key(6, 1);
        for i in 0..1000u64 {
            let solved_gamma = [
                4.0 * unit(key, 2 * i) - 2.0,
                4.0 * unit(key, 2 * i + 1) - 2.0,
            ];
            for mount in 0..4 {
                let got = feasibility.inertial_location_m(mount, &[], &solved_gamma);
                let gamma: Vec<f64> = (0..3)
                    .map(|k| match feasibility.sources[3 * mount + k] {
                        Source::Base(g) => g,
                        Source::Solved(j) => solved_gamma[j],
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
