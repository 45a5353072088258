//! A generated closed-form kernel as a sweep evaluator.
//!
//! Kernels work in positions (Γ_TRA, metres) and take the stiffness and inertia entries of the
//! assembled model; a sweep works in γ and in the parameters of the design file. Two paths lead
//! from the swept values to the kernel inputs:
//! - direct: every input is that of the base design (`design::kernel`, computed once) except the
//!   swept ones, which are written in place: a γ is one input times the constant r/γ of Eq. (25),
//!   a stiffness or angle changes only the entries of its own mount's K_mi (Eq. 24);
//! - full: when a swept value reaches inputs that are not its own (an inertia entry moves Γ_TRA
//!   and the inertia inputs; a powertrain mount moves the known column K_g2,m q_TRA of Eq. 11), the
//!   design is built from the values (`Variation::design`) and every input looked up again.
//!
//! Either way the designs are solved in blocks (`batched`): a kernel with a batched variant solves
//! a block per call, one without runs the scalar kernel on each design of the block, and what
//! follows the kernel runs over the block's columns.

use std::ops::Range;

use crate::assembly::mount_stiffness_tra;
use crate::design::kernel::{self, KernelApplyError, MountPlaneCheck};
use crate::design::kernel_input;
use crate::design::parameters::{GammaParameter, MountSet, Unknown};
use crate::kernels::{KernelInfo, KernelInput};
use crate::model::MountElement;
use crate::sweep::evaluator::{
    DesignEvaluator, MAX_SOLVED, Record, RecordBlock, Root, Status, SweptSolved, check_swept,
};
use crate::sweep::parameter::SweepParameter;
use crate::sweep::space::DesignSpace;
use crate::sweep::variation::{Variation, set_element};
use crate::transform::TraFrame;

mod batched;

/// Room for the inputs of every kernel, so one call needs no allocation.
pub const MAX_INPUTS: usize = 64;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KernelSetupError {
    #[error(transparent)]
    Apply(#[from] KernelApplyError),
    #[error("kernel {kernel} has {inputs} inputs, more than the {MAX_INPUTS} a sweep call holds")]
    TooManyInputs { kernel: &'static str, inputs: usize },
    #[error("kernel {kernel}: {parameter} has a zero reference component r_0, so γ is undefined")]
    ZeroScale {
        kernel: &'static str,
        parameter: GammaParameter,
    },
    #[error(transparent)]
    Setup(#[from] SweptSolved),
}

/// A mount whose element is swept: the base element, the swept values that change it, and the
/// entries of its K_mi that the kernel takes.
#[derive(Debug, Clone)]
struct MountInputs {
    set: MountSet,
    mount: usize,
    element: MountElement,
    /// (index of the swept value, parameter).
    changes: Vec<(usize, SweepParameter)>,
    /// (input, row, column of K_mi).
    entries: Vec<(usize, usize, usize)>,
    plane: MountPlaneCheck,
}

/// The direct path.
#[derive(Debug, Clone)]
struct Direct {
    /// The inputs of the base design.
    template: Vec<f64>,
    /// (index of the swept value, input, r/γ) of every swept γ that is a kernel input; a swept γ
    /// that is none (a frame γ under a powertrain kernel) only the score sees.
    locations: Vec<(usize, usize, f64)>,
    mounts: Vec<MountInputs>,
    /// Γ_TRA of the base design, for mounts aligned with the inertial axes.
    tra: TraFrame,
    /// r/γ of each solved location.
    solved_scale_m: Vec<f64>,
}

impl Direct {
    /// `None` when some swept value reaches inputs other than its own.
    fn new(
        kernel: &'static KernelInfo,
        variation: &Variation,
        template: Vec<f64>,
        solved_scale_m: Vec<f64>,
    ) -> Option<Self> {
        let design = variation.base();
        let swept = variation.swept();
        // Eq. (11) sums K_g2,m q_TRA over the powertrain mounts: it moves with every powertrain
        // mount's element and location.
        let known_column = kernel
            .input_kinds
            .iter()
            .any(|i| matches!(i, KernelInput::KnownColumn { .. }));
        let moves_powertrain = swept.iter().any(|p| {
            p.gamma().map(|g| g.set).or(p.mount().map(|(set, _)| set)) == Some(MountSet::Powertrain)
        });
        // r_g1,g2 reaches its own inputs and every K_g2,m column: the full path assembles them.
        let moves_offset = swept
            .iter()
            .any(|p| matches!(p, SweepParameter::Offset { .. }));
        if variation.changes_inertia() || moves_offset || (known_column && moves_powertrain) {
            return None;
        }
        let locations = swept
            .iter()
            .enumerate()
            .filter_map(|(i, p)| {
                let g = p.gamma()?;
                let input = kernel
                    .input_kinds
                    .iter()
                    .position(|i| kernel_input::location(*i) == Some(g))?;
                Some((i, input, design.metres_per_gamma(g)))
            })
            .collect();
        let mut mounts: Vec<MountInputs> = Vec::new();
        for (i, p) in swept.iter().enumerate() {
            let Some((set, mount)) = p.mount() else {
                continue;
            };
            if let Some(m) = mounts.iter_mut().find(|m| (m.set, m.mount) == (set, mount)) {
                m.changes.push((i, *p));
                continue;
            }
            let element = match set {
                MountSet::Powertrain => design.base.powertrain_mounts.get(mount).map(|m| m.element),
                MountSet::Frame => design.base.frame_mounts.get(mount).map(|m| m.element),
            };
            // `Variation::new` checked that the mount exists.
            let Some(element) = element else { continue };
            let entries = kernel
                .input_kinds
                .iter()
                .enumerate()
                .filter_map(|(input, i)| {
                    let (s, m, row, col) = kernel_input::stiffness_entry(*i)?;
                    ((s, m) == (set, mount)).then_some((input, row.index(), col.index()))
                })
                .collect();
            mounts.push(MountInputs {
                set,
                mount,
                element,
                changes: vec![(i, *p)],
                entries,
                plane: MountPlaneCheck::new(kernel, set, mount),
            });
        }
        Some(Self {
            template,
            locations,
            mounts,
            tra: TraFrame::from_inertia(&design.base.powertrain.inertia_kg_m2, design.base.y_axis),
            solved_scale_m,
        })
    }

    /// `None` when a swept mount leaves the kernel's mounting plane.
    fn inputs(&self, values: &[f64], inputs: &mut [f64; MAX_INPUTS]) -> Option<usize> {
        let n = self.template.len();
        inputs[..n].copy_from_slice(&self.template);
        self.write_swept(values, |input, value| inputs[input] = value)
            .then_some(n)
    }

    /// Writes the inputs that the swept values change (the others are the template's); `false`
    /// when a swept mount leaves the kernel's mounting plane.
    fn write_swept(&self, values: &[f64], mut write: impl FnMut(usize, f64)) -> bool {
        for &(i, input, scale) in &self.locations {
            write(input, scale * values[i]);
        }
        self.write_mounts(values, write)
    }

    /// The stiffness part of [`Direct::write_swept`]: the entries of every swept mount's K_mi.
    fn write_mounts(&self, values: &[f64], mut write: impl FnMut(usize, f64)) -> bool {
        for m in &self.mounts {
            let mut element = m.element;
            for &(i, p) in &m.changes {
                set_element(&mut element, p, values[i]);
            }
            let k = mount_stiffness_tra(&element, &self.tra);
            if !m.plane.accepts(&k) {
                return false;
            }
            for &(input, row, col) in &m.entries {
                write(input, k[(row, col)]);
            }
        }
        true
    }
}

pub struct KernelEvaluator {
    kernel: &'static KernelInfo,
    variation: Variation,
    solved: Vec<GammaParameter>,
    /// `solved` as the sweep's unknowns (a closed form solves locations only).
    unknowns: Vec<Unknown>,
    /// `None`: every design takes the full path.
    direct: Option<Direct>,
}

impl KernelEvaluator {
    pub fn new(
        kernel: &'static KernelInfo,
        variation: &Variation,
    ) -> Result<Self, KernelSetupError> {
        let solved: Vec<GammaParameter> = kernel::selection_of(kernel)
            .solved
            .iter()
            .filter_map(Unknown::location)
            .collect();
        let unknowns: Vec<Unknown> = solved.iter().copied().collect();
        check_swept(
            &format!("kernel {}", kernel.name),
            &unknowns,
            variation.swept(),
        )?;
        if kernel.inputs.len() > MAX_INPUTS {
            return Err(KernelSetupError::TooManyInputs {
                kernel: kernel.name,
                inputs: kernel.inputs.len(),
            });
        }
        // Mount count, mounting-plane assumption and every input, on the base design.
        let template = kernel::inputs_for(variation.base(), kernel)?;
        let solved_scale_m: Vec<f64> = solved
            .iter()
            .map(|p| variation.base().metres_per_gamma(*p))
            .collect();
        if let Some(i) = solved_scale_m.iter().position(|s| *s == 0.0) {
            return Err(KernelSetupError::ZeroScale {
                kernel: kernel.name,
                parameter: solved[i],
            });
        }
        Ok(Self {
            kernel,
            direct: Direct::new(kernel, variation, template, solved_scale_m),
            variation: variation.clone(),
            solved,
            unknowns,
        })
    }

    pub fn kernel(&self) -> &'static KernelInfo {
        self.kernel
    }

    /// Whether the designs take the direct path (see the module documentation).
    pub fn is_direct(&self) -> bool {
        self.direct.is_some()
    }

    /// The flat kernel inputs of one design and r/γ of its solved locations; returns how many
    /// of `inputs` are used, or the status of a design that has no inputs.
    pub fn inputs(
        &self,
        swept_values: &[f64],
        inputs: &mut [f64; MAX_INPUTS],
        solved_scale_m: &mut [f64; MAX_SOLVED],
    ) -> Result<usize, Status> {
        let solved = self.solved.len();
        if let Some(direct) = &self.direct {
            solved_scale_m[..solved].copy_from_slice(&direct.solved_scale_m);
            return direct
                .inputs(swept_values, inputs)
                .ok_or(Status::NotApplicable);
        }
        let design = self.variation.design(swept_values)?;
        for (scale, p) in solved_scale_m.iter_mut().zip(&self.solved) {
            *scale = design.metres_per_gamma(*p);
        }
        if solved_scale_m[..solved].contains(&0.0) {
            return Err(Status::NotApplicable);
        }
        // Mount count and inputs are those of the base design; only the mounting plane can fail.
        let values = kernel::inputs_for(&design, self.kernel).map_err(|_| Status::NotApplicable)?;
        inputs[..values.len()].copy_from_slice(&values);
        Ok(values.len())
    }

    /// Solves the kernel on prepared inputs.
    fn solve(&self, inputs: &[f64], solved_scale_m: &[f64], out: &mut Vec<Root>) -> Status {
        // The inputs are finite (validated design, finite sweep values) and of the kernel's
        // length, which are the only two ways the flat entry point fails.
        let Ok(solution) = (self.kernel.eval)(inputs) else {
            return Status::Singular;
        };
        if solution.singular {
            return Status::Singular;
        }
        if solution.complex_roots && solution.n_roots == 0 {
            return Status::ComplexRoots;
        }
        for (lambda, positions) in solution.roots() {
            let gamma = positions.iter().zip(solved_scale_m).map(|(r, s)| r / s);
            push_positive_root(lambda, gamma, out);
        }
        status_of_roots(out)
    }
}

/// Keeps a root with λ > 0 (a vibration mode) with its solved γ (r divided by r/γ).
fn push_positive_root(lambda: f64, solved_values: impl Iterator<Item = f64>, out: &mut Vec<Root>) {
    if lambda > 0.0 {
        let mut root = Root {
            lambda_rad2_per_s2: lambda,
            solved: [0.0; MAX_SOLVED],
        };
        for (slot, g) in root.solved.iter_mut().zip(solved_values) {
            *slot = g;
        }
        out.push(root);
    }
}

fn status_of_roots(roots: &[Root]) -> Status {
    if roots.is_empty() {
        Status::NoPositiveRoot
    } else {
        Status::Roots
    }
}

impl DesignEvaluator for KernelEvaluator {
    fn name(&self) -> &str {
        self.kernel.name
    }

    fn swept(&self) -> &[SweepParameter] {
        self.variation.swept()
    }

    fn solved(&self) -> &[Unknown] {
        &self.unknowns
    }

    fn evaluate(&self, swept_values: &[f64], out: &mut Vec<Root>) -> Status {
        out.clear();
        let mut inputs = [0.0; MAX_INPUTS];
        let mut scales = [0.0; MAX_SOLVED];
        match self.inputs(swept_values, &mut inputs, &mut scales) {
            Ok(n) => self.solve(&inputs[..n], &scales[..self.solved.len()], out),
            Err(status) => status,
        }
    }

    fn evaluate_designs(&self, space: &DesignSpace, designs: Range<u64>, record: &mut Record<'_>) {
        self.evaluate_designs_in_blocks(
            self.direct.as_ref(),
            self.kernel.eval_batch,
            space,
            designs,
            record,
        );
    }

    fn evaluate_blocks(
        &self,
        space: &DesignSpace,
        designs: Range<u64>,
        record: &mut RecordBlock<'_>,
    ) -> bool {
        self.evaluate_blocks_of(
            self.direct.as_ref(),
            self.kernel.eval_batch,
            space,
            designs,
            record,
        );
        true
    }
}
