//! From what the user chose (a preset or a kernel, a design, the solver) to the pieces of a sweep:
//! the design in γ, the selection, and the evaluator. Shared by `rollaxis sweep` and `bench`.

use crate::design;
use crate::design::numeric::{self, Condition, FrameCondition, Selection};
use crate::design::parameters::{GammaDesign, MountSet};
use crate::design::presets;
use crate::design::solver::SolveError;
use crate::design_file;
use crate::kernels::{KernelInfo, TemplateInfo};
use crate::model::{Position, System};
use crate::sweep::evaluator::DesignEvaluator;
use crate::sweep::kernel_evaluator::{KernelEvaluator, KernelSetupError};
use crate::sweep::numeric_evaluator::{NumericEvaluator, NumericSetupError};
use crate::sweep::parameter::SweepParameter;
use crate::sweep::template_evaluator::TemplateEvaluator;
use crate::sweep::variation::{Place, Variation, VariationError, rebuild};
use crate::transform::TraFrame;

/// What to solve on which design.
#[derive(Debug, Clone)]
pub struct Plan {
    /// What the design is, for reports: "Example II preset" or the design's origin.
    pub origin: String,
    /// The system a sweep varies, mounts located as its design file (or preset) locates them.
    pub source: System,
    /// How the design is made from a (varied) source: a preset's fixed γ in place.
    pub place: Place,
    /// `rebuild(source, place)`.
    pub design: GammaDesign,
    pub selection: Selection,
    /// The closed-form kernel for the selection, if one was generated.
    pub kernel: Option<&'static KernelInfo>,
    /// Without a closed form: the elimination-template kernel for the selection, if one was
    /// generated.
    pub template: Option<&'static TemplateInfo>,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    #[error("--preset {0}: sweeps run the paper's Examples 2, 3 and 4")]
    UnknownPreset(u8),
    #[error("--preset 4 needs the solved Example II design, and it has no solution: {0}")]
    ExampleIi(SolveError),
    #[error("{0}")]
    Kernel(#[from] KernelSetupError),
    #[error("{0}")]
    Numeric(#[from] NumericSetupError),
    #[error("{0}")]
    Variation(#[from] VariationError),
    #[error(
        "no generated kernel solves the {condition} condition in {solved} for {mounts} mounts: \
         add --numeric to solve each design with the numeric solver"
    )]
    NoKernel {
        condition: &'static str,
        solved: String,
        mounts: usize,
    },
    /// The selection cannot be solved on the base design: checked before the first design.
    #[error("{what}: {source}")]
    Selection {
        what: String,
        source: numeric::NumericError,
    },
}

/// The system of `design` with every mount located in the inertial axes: a source whose mounts
/// stay where they are in the vehicle when a swept powertrain inertia turns Γ_TRA.
fn located_in_vehicle(design: &GammaDesign) -> System {
    let tra = TraFrame::from_inertia(&design.base.powertrain.inertia_kg_m2, design.base.y_axis);
    let inertial =
        |p: &Position| Position::inertial(tra.vector_to_inertial(&tra.position_in_tra(p)));
    let mut system = design.system();
    for m in &mut system.powertrain_mounts {
        m.from_powertrain = m.from_powertrain.as_ref().map(inertial);
    }
    for m in &mut system.frame_mounts {
        m.from_frame = inertial(&m.from_frame);
    }
    system
}

fn example_ii_place(mut d: GammaDesign) -> GammaDesign {
    presets::place_example_ii(&mut d);
    d
}

fn example_iii_place(mut d: GammaDesign) -> GammaDesign {
    presets::place_example_iii(&mut d);
    d
}

fn example_iv_place(d: GammaDesign) -> GammaDesign {
    presets::example_iv(&d).design
}

fn as_described(d: GammaDesign) -> GammaDesign {
    d
}

/// The paper's Example N (2, 3, 4) with its inputs; the kernel that matches it, if any. Presets
/// 2 and 3 vary the embedded Example I; preset 4 varies the lowest Example II root, its mounts
/// fixed in the vehicle.
pub fn preset(number: u8) -> Result<Plan, PlanError> {
    let (source, place, selection): (System, Place, Selection) = match number {
        2 => (
            design_file::default_system(),
            example_ii_place,
            presets::example_ii().selection,
        ),
        3 => (
            design_file::default_system(),
            example_iii_place,
            presets::example_iii().selection,
        ),
        4 => {
            // Presets continue from the lowest root, as the paper does.
            let ii = presets::example_iv_powertrain_on(&presets::example_i())
                .map_err(PlanError::ExampleIi)?;
            (
                located_in_vehicle(&ii),
                example_iv_place,
                presets::example_iv(&ii).selection,
            )
        }
        n => return Err(PlanError::UnknownPreset(n)),
    };
    let design = rebuild(&source, place).ok_or(VariationError::NotInGamma)?;
    Ok(Plan {
        origin: format!(
            "Example {} preset",
            ["", "", "II", "III", "IV"][number as usize]
        ),
        kernel: design::kernel::find_for(&selection, designed_mounts(&design, &selection)),
        template: None,
        source,
        place,
        design,
        selection,
    })
}

/// A named kernel on a design (the embedded Example I when `system` is `None`), described in γ
/// relative to its own first mounts.
pub fn kernel_on(name: &str, system: System, origin: String) -> Result<Plan, PlanError> {
    let kernel = design::kernel::find(name).map_err(KernelSetupError::from)?;
    let design = rebuild(&system, as_described).ok_or(VariationError::NotInGamma)?;
    let selection = design::kernel::selection_of(kernel);
    Ok(Plan {
        origin,
        source: system,
        place: as_described,
        design,
        selection,
        kernel: Some(kernel),
        template: None,
    })
}

/// A named elimination-template kernel on a design, as [`kernel_on`].
pub fn template_on(
    info: &'static TemplateInfo,
    system: System,
    origin: String,
) -> Result<Plan, PlanError> {
    let design = rebuild(&system, as_described).ok_or(VariationError::NotInGamma)?;
    Ok(Plan {
        origin,
        source: system,
        place: as_described,
        design,
        selection: design::kernel::template_selection_of(info),
        kernel: None,
        template: Some(info),
    })
}

/// The number of mounts in the set `selection` designs.
fn designed_mounts(design: &GammaDesign, selection: &Selection) -> usize {
    selection
        .solved
        .first()
        .map_or(0, |p| design.gammas(p.mount().0).len())
}

/// A selection (`--condition`, `--solved`) on a design described in γ relative to its own first
/// mounts, with the generated kernel that solves it when there is one.
pub fn selection_on(
    selection: Selection,
    system: System,
    origin: String,
) -> Result<Plan, PlanError> {
    let design = rebuild(&system, as_described).ok_or(VariationError::NotInGamma)?;
    let mounts = designed_mounts(&design, &selection);
    let kernel = design::kernel::find_for(&selection, mounts);
    let template = kernel
        .is_none()
        .then(|| design::kernel::find_template_for(&selection, mounts))
        .flatten();
    Ok(Plan {
        origin,
        source: system,
        place: as_described,
        kernel,
        template,
        design,
        selection,
    })
}

impl Plan {
    /// The plan with its frame condition read as `frame` (Eq. 31: the model's rows or the
    /// print's (31a–e)) and the kernel generated for that reading; a plan of another condition is
    /// returned as it is.
    pub fn read_frame_condition(mut self, frame: FrameCondition) -> Plan {
        let Condition::Frame(own) = self.selection.condition else {
            return self;
        };
        if own != frame {
            self.selection.condition = Condition::Frame(frame);
            let mounts = designed_mounts(&self.design, &self.selection);
            self.kernel = design::kernel::find_for(&self.selection, mounts);
            self.template = self
                .kernel
                .is_none()
                .then(|| design::kernel::find_template_for(&self.selection, mounts))
                .flatten();
        }
        self
    }

    /// The mount set the selection designs.
    pub fn set(&self) -> MountSet {
        self.selection
            .solved
            .first()
            .map_or(MountSet::Powertrain, |p| p.mount().0)
    }

    /// The designs of a sweep of `swept` on this plan.
    pub fn variation(&self, swept: Vec<SweepParameter>) -> Result<Variation, PlanError> {
        Ok(Variation::new(self.source.clone(), self.place, swept)?)
    }

    /// The kernel when there is one and `numeric` is false; the numeric solver otherwise.
    pub fn evaluator(
        &self,
        numeric: bool,
        variation: &Variation,
    ) -> Result<Box<dyn DesignEvaluator>, PlanError> {
        match (self.kernel, self.template) {
            (Some(kernel), _) if !numeric => Ok(Box::new(KernelEvaluator::new(kernel, variation)?)),
            (None, Some(template)) if !numeric => {
                self.check_selection()?;
                Ok(Box::new(TemplateEvaluator::new(template, variation)?))
            }
            (None, None) if !numeric => {
                // A selection no solver could answer says so (with the counts) before it is
                // told to try the numeric one.
                self.check_selection()?;
                Err(PlanError::NoKernel {
                    condition: self.selection.condition.name(),
                    solved: self.solved_names(),
                    mounts: self.design.gammas(self.set()).len(),
                })
            }
            _ => {
                self.check_selection()?;
                Ok(Box::new(NumericEvaluator::new(
                    variation,
                    self.selection.clone(),
                )?))
            }
        }
    }

    /// An overdetermined or underdetermined selection is refused before the sweep starts.
    fn check_selection(&self) -> Result<(), PlanError> {
        numeric::check(&self.design, &self.selection).map_err(|source| PlanError::Selection {
            what: format!(
                "{}: {} condition, solving {}",
                self.origin,
                self.selection.condition.name(),
                self.solved_names()
            ),
            source,
        })
    }

    fn solved_names(&self) -> String {
        self.selection
            .solved
            .iter()
            .map(|p| p.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    }
}
