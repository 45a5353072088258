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

#[derive(Debug, Clone)]
pub struct Feasibility {
    set: MountSet,
    /// γ of every mount of the set in the base design, flat `[3 * mount + axis]`.
    base_gamma: Vec<f64>,
    /// Slots of the swept γ that belong to the set (`None`: the other set, or not a γ).
    swept_slots: Vec<Option<usize>>,
    solved: Vec<GammaParameter>,
    solved_slots: Vec<usize>,
    /// s_i ⊙ r_0 in Γ_TRA per mount (Eq. 25), flat like `base_gamma`.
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
        let base_gamma = gammas.iter().flat_map(|g| g.iter().copied()).collect();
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
        Ok(Self {
            set,
            base_gamma,
            swept_slots: swept
                .iter()
                .map(|p| p.gamma().filter(|g| g.set == set).map(|g| slot(&g)))
                .collect(),
            solved: solved.to_vec(),
            solved_slots: solved.iter().map(slot).collect(),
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

    /// `gamma` is scratch space; it ends up holding the inertial locations r' of the set's mounts.
    pub fn facts(
        &self,
        swept_values: &[f64],
        solved_gamma: &[f64],
        gamma: &mut Vec<f64>,
    ) -> RootFacts {
        gamma.clear();
        gamma.extend_from_slice(&self.base_gamma);
        for (s, v) in self.swept_slots.iter().zip(swept_values) {
            if let Some(s) = s {
                gamma[*s] = *v;
            }
        }
        for (s, v) in self.solved_slots.iter().zip(solved_gamma) {
            gamma[*s] = *v;
        }
        let in_bounds = self.bounds.is_none_or(|(lo, hi)| {
            solved_gamma[..self.solved_slots.len()]
                .iter()
                .all(|g| (lo..=hi).contains(g))
        });
        // r' = ℜ'ᵀ (s ⊙ γ ⊙ r_0), Eq. (25), written in place of γ mount by mount.
        for (g, scale) in gamma
            .chunks_exact_mut(3)
            .zip(self.scale_tra_m.chunks_exact(3))
        {
            let tra = Vector3::new(g[0] * scale[0], g[1] * scale[1], g[2] * scale[2]);
            g.copy_from_slice((self.to_inertial * tra).as_slice());
        }
        // On the surface counts as outside: the paper's Example I mounts sit on the faces.
        let outside_body = gamma
            .chunks_exact(3)
            .all(|r| (0..3).any(|k| r[k].abs() >= self.half_lengths_m[k]));
        let mut gamma_inertial = [0.0; MAX_SOLVED];
        for (j, s) in self.solved_slots.iter().enumerate() {
            gamma_inertial[j] = gamma[*s] / self.inertial_scale_m[j];
        }
        RootFacts {
            gamma_inertial,
            in_bounds,
            outside_body,
        }
    }
}
