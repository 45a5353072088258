//! The designs of a sweep as functions of the swept values. A location γ, a stiffness or an angle
//! changes one design in place. An entry of the powertrain inertia moves Γ_TRA (Eq. 3) and with it
//! every reference of γ, so such a design is rebuilt from the source system, the way `rollaxis
//! solve` builds a design from a design file: mounts stay where the source puts them, and the
//! swept γ are relative to the rebuilt design.

use crate::design::parameters::{GammaDesign, MountSet, PrincipalStiffness};
use crate::design::perturb;
use crate::model::{MountElement, MountOrientation, RigidBody, System};
use crate::sweep::evaluator::Status;
use crate::sweep::parameter::{Body, InertiaEntry, SweepParameter};

/// Puts a preset's fixed γ (and frame-mount angles) in place on a design described in γ; the
/// identity for a kernel on a design file. By value: a sweep places each rebuilt design.
pub type Place = fn(GammaDesign) -> GammaDesign;

/// The design of a source system: described in γ relative to its own first mounts, then placed.
/// `None` when a first mount has a zero component in Γ_TRA (γ undefined, Eq. 25).
pub fn rebuild(source: &System, place: Place) -> Option<GammaDesign> {
    GammaDesign::from_system(source.clone()).map(place)
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VariationError {
    #[error(
        "the design cannot be described in γ (Eq. 25): a component of its first mount's location is zero"
    )]
    NotInGamma,
    #[error("--vary `{0}`: the design has no such mount")]
    NoSuchMount(SweepParameter),
    #[error(
        "--vary `{0}`: this mount's principal axes are the inertial axes (orientation \
         `inertial`), so it has no mounting-plane angle; give it a `mounting-plane` or `euler-tra` \
         orientation in the design file"
    )]
    NoAngle(SweepParameter),
}

#[derive(Debug, Clone)]
pub struct Variation {
    /// Mount locations as the design file (or preset) gives them.
    source: System,
    place: Place,
    /// The design at the source's own values: `rebuild(source, place)`.
    base: GammaDesign,
    swept: Vec<SweepParameter>,
}

fn element_mut(system: &mut System, set: MountSet, mount: usize) -> Option<&mut MountElement> {
    match set {
        MountSet::Powertrain => system
            .powertrain_mounts
            .get_mut(mount)
            .map(|m| &mut m.element),
        MountSet::Frame => system.frame_mounts.get_mut(mount).map(|m| &mut m.element),
    }
}

/// Sets a swept stiffness (N/m) or angle (degrees) on a mount element; `false` for any other
/// parameter, and for an angle of a mount aligned with the inertial axes.
pub fn set_element(element: &mut MountElement, p: SweepParameter, value: f64) -> bool {
    match (p, &mut element.orientation) {
        (SweepParameter::Stiffness(k), _) => element.stiffness_n_per_m[k.axis.index()] = value,
        (SweepParameter::Angle { .. }, MountOrientation::MountingPlane { phi_x_rad }) => {
            *phi_x_rad = value.to_radians();
        }
        (SweepParameter::Angle { .. }, MountOrientation::EulerTra { phi_rad }) => {
            phi_rad.x = value.to_radians();
        }
        _ => return false,
    }
    true
}

/// Sets an entry of M'θ in the Eq. (2b) layout: products of inertia enter negated.
fn set_inertia(system: &mut System, e: InertiaEntry, value: f64) {
    let body = match e.body {
        Body::Powertrain => &mut system.powertrain,
        Body::Frame => &mut system.frame,
    };
    let entry = if e.is_moment() { value } else { -value };
    let (row, col) = (e.row.index(), e.col.index());
    body.inertia_kg_m2[(row, col)] = entry;
    body.inertia_kg_m2[(col, row)] = entry;
}

/// Positive definite, with moments that some rigid body has (Eq. 19 fits a prism).
fn physical(body: &RigidBody) -> bool {
    body.inertia_kg_m2.cholesky().is_some() && body.prism_lengths_m().is_some()
}

impl Variation {
    /// Checks that every swept parameter exists in the design and can take values.
    pub fn new(
        source: System,
        place: Place,
        swept: Vec<SweepParameter>,
    ) -> Result<Self, VariationError> {
        let base = rebuild(&source, place).ok_or(VariationError::NotInGamma)?;
        let mut probe = base.base.clone();
        for p in &swept {
            match *p {
                SweepParameter::Gamma(g) => {
                    base.get(g).ok_or(VariationError::NoSuchMount(*p))?;
                }
                SweepParameter::Stiffness(PrincipalStiffness { set, mount, .. })
                | SweepParameter::Angle { set, mount } => {
                    let element = element_mut(&mut probe, set, mount)
                        .ok_or(VariationError::NoSuchMount(*p))?;
                    if !set_element(element, *p, 1.0) {
                        return Err(VariationError::NoAngle(*p));
                    }
                }
                SweepParameter::Inertia(_) | SweepParameter::Offset { .. } => {}
            }
        }
        Ok(Self {
            source,
            place,
            base,
            swept,
        })
    }

    /// The design at the source's values, before any swept value is set.
    pub fn base(&self) -> &GammaDesign {
        &self.base
    }

    pub fn swept(&self) -> &[SweepParameter] {
        &self.swept
    }

    /// A powertrain inertia entry is swept: Γ_TRA moves, every design is rebuilt.
    pub fn rebuilds(&self) -> bool {
        self.swept
            .iter()
            .any(|p| p.inertia().is_some_and(|e| e.body == Body::Powertrain))
    }

    /// An inertia entry of either body is swept.
    pub fn changes_inertia(&self) -> bool {
        self.swept.iter().any(|p| p.inertia().is_some())
    }

    /// The design with the swept `values` (in the order of [`Variation::swept`]) in place.
    /// `UnphysicalInertia` or `NotApplicable` (γ undefined in the rebuilt Γ_TRA) when there is
    /// none.
    pub fn design(&self, values: &[f64]) -> Result<GammaDesign, Status> {
        let inertia = || {
            self.swept
                .iter()
                .zip(values)
                .filter_map(|(p, v)| p.inertia().map(|e| (e, *v)))
        };
        let checked = |system: &System| {
            let physical = inertia().all(|(e, _)| match e.body {
                Body::Powertrain => physical(&system.powertrain),
                Body::Frame => physical(&system.frame),
            });
            if physical {
                Ok(())
            } else {
                Err(Status::UnphysicalInertia)
            }
        };
        let mut design = if self.rebuilds() {
            let mut source = self.source.clone();
            inertia().for_each(|(e, v)| set_inertia(&mut source, e, v));
            checked(&source)?;
            rebuild(&source, self.place).ok_or(Status::NotApplicable)?
        } else {
            let mut design = self.base.clone();
            inertia().for_each(|(e, v)| set_inertia(&mut design.base, e, v));
            checked(&design.base)?;
            design
        };
        // After the rebuild: a preset's placement sets frame-mount angles that a sweep overrides.
        for (p, v) in self.swept.iter().zip(values) {
            match (p.gamma(), p.mount()) {
                (Some(g), _) => {
                    design.set(g, *v);
                }
                (None, None) if matches!(p, SweepParameter::Offset { .. }) => {
                    perturb::set(&mut design, *p, *v);
                }
                (None, Some((set, mount))) => {
                    if let Some(element) = element_mut(&mut design.base, set, mount) {
                        set_element(element, *p, *v);
                    }
                }
                (None, None) => {}
            }
        }
        Ok(design)
    }
}
