//! Elimination templates for selections that have finitely many solutions but no closed form
//! (the linear+quadratic shape of [`crate::closed_form`]): the generic solution count and a
//! quotient basis from Gröbner bases over Z_p ([`ideal`]), the template ([`build`]), and the
//! refusals of selections without a finite answer.

pub mod build;
pub mod field;
pub mod fixed_order;
pub mod ideal;
pub mod system;

use crate::closed_form::Equation;
use ideal::Shape;
use system::PolySystem;

/// Seed of every random instance, so that `cargo xtask gen` is deterministic.
const SEED: u64 = 0x2014_1107;

/// A selection solved by an elimination template.
#[derive(Debug, Clone)]
pub struct TemplatePlan {
    pub system: PolySystem,
    pub template: build::Template,
    /// The template's elimination in a pivot order fixed at gen time.
    pub order: fixed_order::FixedOrder,
    /// A second fixed order whose pivot row differs from `order`'s in every column that has
    /// another candidate: the kernel tries it when a pivot of `order` is too small for a design.
    pub alternative: fixed_order::FixedOrder,
}

impl TemplatePlan {
    pub fn solutions(&self) -> usize {
        self.template.basis.len()
    }
}

/// Why a selection has no finite answer.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum NoTemplate {
    PositiveDimensional {
        dimension: usize,
        free: Vec<String>,
    },
    Inconsistent {
        independent: usize,
        unknowns: usize,
    },
    /// Finitely many solutions, but the template kernel misses the stability targets.
    Unstable {
        solutions: usize,
        reason: String,
    },
    Failed(String),
}

impl std::fmt::Display for NoTemplate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NoTemplate::PositiveDimensional { dimension, free } => write!(
                f,
                "positive-dimensional: the solutions form a set of dimension {dimension}; {} stay free",
                free.join(", ")
            ),
            NoTemplate::Inconsistent {
                independent,
                unknowns,
            } => write!(
                f,
                "overdetermined: {independent} independent equations for {unknowns} unknowns (with λ) have no solution for generic inputs"
            ),
            NoTemplate::Unstable { solutions, reason } => write!(
                f,
                "{solutions} solutions, but the template kernel misses the stability targets \
                 (median ≤ −12, p99 ≤ −8, failure rate ≤ 1e-4; generated/STABILITY.md): {reason}"
            ),
            NoTemplate::Failed(e) => write!(f, "{e}"),
        }
    }
}

/// The template of `equations` in `solved` (and λ), or why there is none.
pub fn plan(equations: &[Equation], solved: &[String]) -> Result<TemplatePlan, NoTemplate> {
    let system = PolySystem::new(equations, solved).map_err(NoTemplate::Failed)?;
    match ideal::generic_shape(&system, SEED).map_err(NoTemplate::Failed)? {
        Shape::Finite { basis } => {
            let template = build::build(&system, &basis, SEED).map_err(NoTemplate::Failed)?;
            let order = fixed_order::fixed_order(&system, &template, SEED, None)
                .map_err(NoTemplate::Failed)?;
            let alternative = fixed_order::fixed_order(&system, &template, SEED, Some(&order))
                .map_err(NoTemplate::Failed)?;
            Ok(TemplatePlan {
                system,
                template,
                order,
                alternative,
            })
        }
        Shape::PositiveDimensional { dimension, free } => {
            Err(NoTemplate::PositiveDimensional { dimension, free })
        }
        Shape::Inconsistent {
            independent,
            unknowns,
        } => Err(NoTemplate::Inconsistent {
            independent,
            unknowns,
        }),
    }
}
