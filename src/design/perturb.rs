//! Any named design parameter (a location γ, a principal stiffness, a mounting-plane angle, an
//! inertia entry, a component of r_g1,g2: the names of `sweep --vary`) read and set on a design
//! in γ, in place. Mounts
//! keep their γ, so their locations in Γ_TRA stay put; an inertia entry of the powertrain then
//! turns Γ_TRA (Eq. 3) and the mounts with it, which is what "holding the layout" means for the
//! decoupling conditions, written in Γ_TRA.

use crate::design::parameters::{GammaDesign, MountSet};
use crate::model::{Axis, MountOrientation, Position, RigidBody};
use crate::sweep::parameter::{Body, InertiaEntry, SweepParameter};
use crate::transform::TraFrame;

fn body(design: &GammaDesign, b: Body) -> &RigidBody {
    match b {
        Body::Powertrain => &design.base.powertrain,
        Body::Frame => &design.base.frame,
    }
}

/// Products of inertia enter the Eq. (2b) matrix negated.
fn inertia_sign(e: InertiaEntry) -> f64 {
    if e.is_moment() { 1.0 } else { -1.0 }
}

/// r_g1,g2 in the design's Γ_TRA, whichever coordinates the design file gave it in.
fn offset_tra_m(design: &GammaDesign) -> nalgebra::Vector3<f64> {
    let s = &design.base;
    TraFrame::from_inertia(&s.powertrain.inertia_kg_m2, s.y_axis).position_in_tra(&s.r_g1_g2)
}

/// The design's value of `p` (γ, N/m, degrees, kg·m², m); `None` when the design has no such
/// parameter (no such mount, or an angle of a mount aligned with the inertial axes).
pub fn get(design: &GammaDesign, p: SweepParameter) -> Option<f64> {
    match p {
        SweepParameter::Gamma(g) => design.get(g),
        SweepParameter::Stiffness(k) => design.get(k),
        SweepParameter::Angle { set, mount } => match design.element(set, mount)?.orientation {
            MountOrientation::MountingPlane { phi_x_rad } => Some(phi_x_rad.to_degrees()),
            MountOrientation::EulerTra { phi_rad } => Some(phi_rad.x.to_degrees()),
            MountOrientation::Inertial => None,
        },
        SweepParameter::Inertia(e) => Some(
            inertia_sign(e) * body(design, e.body).inertia_kg_m2[(e.row.index(), e.col.index())],
        ),
        SweepParameter::Offset { axis } => Some(offset_tra_m(design)[axis.index()]),
    }
}

/// Sets `p` to `value` in the units of [`get`]; `None` where [`get`] has none.
pub fn set(design: &mut GammaDesign, p: SweepParameter, value: f64) -> Option<()> {
    match p {
        SweepParameter::Gamma(g) => design.set(g, value),
        SweepParameter::Stiffness(k) => design.set(k, value),
        SweepParameter::Angle { set, mount } => {
            match &mut design.element_mut(set, mount)?.orientation {
                MountOrientation::MountingPlane { phi_x_rad } => *phi_x_rad = value.to_radians(),
                MountOrientation::EulerTra { phi_rad } => phi_rad.x = value.to_radians(),
                MountOrientation::Inertial => return None,
            }
            Some(())
        }
        SweepParameter::Inertia(e) => {
            let body = match e.body {
                Body::Powertrain => &mut design.base.powertrain,
                Body::Frame => &mut design.base.frame,
            };
            let entry = inertia_sign(e) * value;
            let (row, col) = (e.row.index(), e.col.index());
            body.inertia_kg_m2[(row, col)] = entry;
            body.inertia_kg_m2[(col, row)] = entry;
            Some(())
        }
        // Written in Γ_TRA: the powertrain mounts stay put on the powertrain (`GammaDesign::system`
        // places them from it), so only where they sit on the frame moves (Eq. 20).
        SweepParameter::Offset { axis } => {
            let mut r = offset_tra_m(design);
            r[axis.index()] = value;
            design.base.r_g1_g2 = Position::tra(r);
            Some(())
        }
    }
}

/// Every parameter of `design` by name: γ, principal stiffnesses and angles of each mount of
/// both sets, the six inertia entries of each body and the three components of r_g1,g2.
pub fn all(design: &GammaDesign) -> Vec<SweepParameter> {
    use crate::design::parameters::{GammaParameter, PrincipalStiffness};
    let mut out = Vec::new();
    for set in [MountSet::Powertrain, MountSet::Frame] {
        for mount in 0..design.gammas(set).len() {
            for axis in Axis::ALL {
                out.push(SweepParameter::Gamma(GammaParameter { set, mount, axis }));
            }
            for axis in Axis::ALL {
                out.push(SweepParameter::Stiffness(PrincipalStiffness {
                    set,
                    mount,
                    axis,
                }));
            }
            out.push(SweepParameter::Angle { set, mount });
        }
    }
    for b in [Body::Powertrain, Body::Frame] {
        use Axis::{X, Y, Z};
        for (row, col) in [(X, X), (Y, Y), (Z, Z), (X, Y), (X, Z), (Y, Z)] {
            out.push(SweepParameter::Inertia(InertiaEntry { body: b, row, col }));
        }
    }
    out.extend(Axis::ALL.map(|axis| SweepParameter::Offset { axis }));
    out.retain(|p| get(design, *p).is_some());
    out
}

/// Whether the decoupling residual K e4 − λ M e4 is a polynomial of degree ≤ 2 in `p` alone
/// (Eq. 9: Eᵀ K E quadratic in one mount's location, and so in r_g1,g2, which shifts every
/// powertrain mount's location on the frame, Eq. 20; Eq. 5: K_mi linear in its principal
/// stiffnesses), so that a central difference gives its derivative exactly. Angles enter
/// through sines and cosines, inertia entries through Γ_TRA (Eq. 3).
pub fn residual_is_quadratic(p: SweepParameter) -> bool {
    matches!(
        p,
        SweepParameter::Gamma(_) | SweepParameter::Stiffness(_) | SweepParameter::Offset { .. }
    )
}

/// A step for differences in `p`: a thousandth of its size, with a floor in its own unit (γ of
/// order one, a tenth of a degree, a thousandth of the body's largest moment for a product, a
/// tenth of a millimetre for r_g1,g2).
pub fn step(design: &GammaDesign, p: SweepParameter, value: f64) -> f64 {
    let floor = match p {
        SweepParameter::Gamma(_) => 1.0,
        SweepParameter::Stiffness(_) => 1.0,
        SweepParameter::Angle { .. } => 100.0,
        SweepParameter::Inertia(e) => {
            let m = body(design, e.body).inertia_kg_m2;
            m[(0, 0)].max(m[(1, 1)]).max(m[(2, 2)])
        }
        SweepParameter::Offset { .. } => 0.1,
    };
    1e-3 * value.abs().max(floor)
}
