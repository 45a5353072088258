//! From a kernel spec to a classified selection: the derived equations of its problem, the
//! fixed set (every other location), and the closed form or the refusal.

use symbolica::prelude::*;

use crate::closed_form::{AffineSystem, Classification, Refusal, classify};
use crate::codegen::meta::Input;
use crate::principal::{in_principal_stiffness, principal_mount};
use crate::problem::{
    ConditionSystem, FrameReading, frame_condition, frame_condition_read, powertrain_condition_i,
};
use crate::spec::{KernelSpec, ProblemKind};
use crate::symbols::{
    Axis, Body, InertiaEntry, STIFFNESS_ENTRIES, coupling_column_name, inertia_name, offset_name,
    position_name, principal_direction_name, principal_name, scale_name, stiffness_name,
};
use rollaxis_kernel_support::KernelInput;

/// A spec resolved against its derived equations.
pub struct Selection {
    pub spec: KernelSpec,
    pub system: ConditionSystem,
    pub fixed: Vec<String>,
}

impl Selection {
    pub fn new(spec: &KernelSpec) -> Result<Self, String> {
        let system = match spec.problem {
            ProblemKind::ConditionI | ProblemKind::LeastSquares => {
                powertrain_condition_i(spec.mounts, spec.plane)
            }
            ProblemKind::Frame => frame_condition(spec.mounts, spec.plane),
            ProblemKind::FramePrinted => {
                frame_condition_read(spec.mounts, spec.plane, FrameReading::CouplingTranslation)
            }
        };
        let mut system = system;
        let all = system.position_names();
        let mut decomposed: Vec<usize> = Vec::new();
        for s in &spec.solved {
            match principal_mount(s, system.set, spec.mounts) {
                Some(i) if !decomposed.contains(&i) => decomposed.push(i),
                Some(_) => {}
                None if all.contains(s) => {}
                None => {
                    return Err(format!(
                        "kernel `{}`: `{s}` is neither a location ({}) nor a principal stiffness \
                         (kx_{}1, …) of this problem",
                        spec.name,
                        all.join(", "),
                        system.set.letter()
                    ));
                }
            }
        }
        for i in decomposed {
            system.equations = in_principal_stiffness(&system.equations, system.set, i, spec.plane);
        }
        let fixed = all
            .into_iter()
            .filter(|p| !spec.solved.contains(p))
            .collect();
        Ok(Self {
            spec: spec.clone(),
            system,
            fixed,
        })
    }

    pub fn classify(&self) -> Classification {
        classify(&self.system.equations, &self.spec.solved)
    }

    /// Whether some solved unknown is a principal stiffness (not a location).
    pub fn solves_stiffness(&self) -> bool {
        let positions = self.system.position_names();
        self.spec.solved.iter().any(|s| !positions.contains(s))
    }

    pub fn closed_form(&self) -> Result<AffineSystem, Refusal> {
        if self.solves_stiffness() {
            return Err(Refusal {
                reason: "principal stiffnesses are solved (the closed-form kernels take \
                         location unknowns only)"
                    .to_string(),
                blocking: vec![],
            });
        }
        match self.classify() {
            Classification::ClosedForm(plan) => Ok(*plan),
            Classification::Refused(r) => Err(r),
        }
    }

    /// Kernel inputs in a fixed order: stiffness entries (mount-major), every fixed location,
    /// inertia entries, r_g1,g2, the known column of K_g2,m, then (with `scales`) the metres
    /// per unit γ of each solved location — each only if some expression in `used` contains
    /// it, except the fixed locations and the scales, which are always inputs. Each input's
    /// descriptor is what its name is built from.
    pub fn inputs(&self, used: &[Atom], scales: bool) -> Vec<Input> {
        let appears = |name: &str| {
            let s = crate::symbols::sym(name);
            used.iter().any(|e| e.contains_symbol(s))
        };
        let body = match self.spec.problem {
            ProblemKind::Frame | ProblemKind::FramePrinted => Body::Frame,
            _ => Body::Powertrain,
        };
        let mut inputs: Vec<Input> = Vec::new();
        for m in &self.system.mounts {
            let (set, mount) = (m.set, m.index - 1);
            for (e, (row, col)) in STIFFNESS_ENTRIES.iter().zip(STIFFNESS_AXES) {
                let n = stiffness_name(e, m.set, m.index);
                if appears(&n) {
                    let (row, col) = (row, col);
                    let kind = KernelInput::Stiffness {
                        set,
                        mount,
                        row,
                        col,
                    };
                    inputs.push(Input::of_kind(n, kind));
                }
            }
            // A mount written in its principal stiffnesses: the fixed ones and the directions.
            for a in Axis::ALL {
                let n = principal_name(a, m.set, m.index);
                let axis = a;
                if appears(&n) && !self.spec.solved.contains(&n) {
                    let kind = KernelInput::PrincipalStiffness { set, mount, axis };
                    inputs.push(Input::of_kind(n, kind));
                }
                for (e, (row, col)) in STIFFNESS_ENTRIES.iter().zip(STIFFNESS_AXES) {
                    let n = principal_direction_name(e, a, m.set, m.index);
                    if appears(&n) {
                        let kind = KernelInput::PrincipalDirection {
                            set,
                            mount,
                            row,
                            col,
                            principal: axis,
                        };
                        inputs.push(Input::of_kind(n, kind));
                    }
                }
            }
        }
        // The fixed locations in the order of `fixed` (mount-major, x, y, z).
        for m in &self.system.mounts {
            for a in Axis::ALL {
                let n = position_name(a, m.set, m.index);
                if self.fixed.contains(&n) {
                    let kind = KernelInput::Position {
                        set: m.set,
                        mount: m.index - 1,
                        axis: a,
                    };
                    inputs.push(Input::of_kind(n, kind));
                }
            }
        }
        for e in InertiaEntry::ALL {
            let n = inertia_name(e, body);
            if appears(&n) {
                let kind = KernelInput::Inertia { body, entry: e };
                inputs.push(Input::of_kind(n, kind));
            }
        }
        for a in Axis::ALL {
            let n = offset_name(a);
            if appears(&n) {
                let kind = KernelInput::Offset { axis: a };
                inputs.push(Input::of_kind(n, kind));
            }
        }
        for r in 1..=6 {
            let n = coupling_column_name(r);
            if appears(&n) {
                inputs.push(Input::of_kind(n, KernelInput::KnownColumn { row: r - 1 }));
            }
        }
        if scales {
            // In the order of the solved locations.
            for s in &self.spec.solved {
                let location = self.system.mounts.iter().find_map(|m| {
                    Axis::ALL
                        .into_iter()
                        .find(|a| position_name(*a, m.set, m.index) == *s)
                        .map(|a| (m, a))
                });
                if let Some((m, a)) = location {
                    let kind = KernelInput::MetresPerGamma {
                        set: m.set,
                        mount: m.index - 1,
                        axis: a,
                    };
                    inputs.push(Input::of_kind(scale_name(s), kind));
                }
            }
        }
        inputs
    }
}

/// Row and column of each of [`STIFFNESS_ENTRIES`] in K_mi.
const STIFFNESS_AXES: [(Axis, Axis); 6] = [
    (Axis::X, Axis::X),
    (Axis::Y, Axis::Y),
    (Axis::Z, Axis::Z),
    (Axis::X, Axis::Y),
    (Axis::X, Axis::Z),
    (Axis::Y, Axis::Z),
];

/// Every expression of a closed-form plan, to decide which inputs it needs.
pub fn plan_expressions(plan: &AffineSystem) -> Vec<Atom> {
    let mut v: Vec<Atom> = plan.matrix.iter().flatten().cloned().collect();
    v.extend(plan.rhs_constant.iter().cloned());
    v.extend(plan.rhs_lambda.iter().cloned());
    v.push(plan.final_row.constant.clone());
    v.extend(plan.final_row.linear.iter().cloned());
    v.extend(plan.final_row.quadratic.iter().map(|(_, _, e)| e.clone()));
    v.push(plan.final_row.lambda.clone());
    v
}
