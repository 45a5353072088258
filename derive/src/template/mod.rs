//! Elimination templates for selections that have finitely many solutions but no closed form
//! (the linear+quadratic shape of [`crate::closed_form`]): the generic solution count and a
//! quotient basis from Gröbner bases over Z_p ([`ideal`]), the unknowns solved from the
//! equations linear in every unknown before the template ([`linear`]), the template
//! ([`build`]), the quartic that replaces the template where λ and one more unknown can be
//! eliminated too ([`conics`]), and the refusals of selections without a finite answer.

pub mod build;
pub mod conics;
pub mod field;
pub mod fixed_order;
pub mod ideal;
pub mod linear;
pub mod system;

use crate::closed_form::Equation;
use build::TemplateEquations;
use field::{Field, Rng};
use ideal::Shape;
use system::{Instance, Monomial, PolySystem};

/// Seed of every random instance, so that `cargo xtask gen` is deterministic.
const SEED: u64 = 0x2014_1107;

/// A selection solved by an elimination template.
#[derive(Debug, Clone)]
pub struct TemplatePlan {
    pub system: PolySystem,
    /// The unknowns solved from the linear equations first, when the selection has such
    /// equations: the template is then built on the reduced equations in the kept unknowns.
    pub reduction: Option<linear::Reduction>,
    pub template: build::Template,
    /// The template's elimination in a pivot order fixed at gen time.
    pub order: fixed_order::FixedOrder,
    /// A second fixed order whose pivot row differs from `order`'s in every column that has
    /// another candidate: the kernel tries it when a pivot of `order` is too small for a design.
    pub alternative: fixed_order::FixedOrder,
    /// The reduced equations as two conics after λ (the kernel's fast path: a quartic instead
    /// of the template's eigen step), when their structure allows it.
    pub conics: Option<conics::Conics>,
}

impl TemplatePlan {
    pub fn solutions(&self) -> usize {
        self.template.basis.len()
    }

    /// The template's unknowns (indices into `system.unknowns`).
    pub fn template_unknowns(&self) -> Vec<usize> {
        match &self.reduction {
            Some(r) => r.kept.clone(),
            None => (0..self.system.n_unknowns()).collect(),
        }
    }

    /// Per template equation, the monomials of its terms (in the template's unknowns), in the
    /// order of its coefficients.
    pub fn template_terms(&self) -> Vec<Vec<Monomial>> {
        match &self.reduction {
            Some(r) => r
                .equations
                .iter()
                .map(|e| e.iter().map(|(m, _)| m.clone()).collect())
                .collect(),
            None => self
                .system
                .equations
                .iter()
                .map(|e| e.terms.iter().map(|(m, _)| m.clone()).collect())
                .collect(),
        }
    }

    /// A random instance of the template's equations over Z_p.
    pub fn template_instance(&self, f: Field, rng: &mut Rng) -> Instance {
        template_equations(&self.system, self.reduction.as_ref()).instance(f, rng)
    }
}

/// The equations the template is built on.
fn template_equations<'a>(
    system: &'a PolySystem,
    reduction: Option<&'a linear::Reduction>,
) -> Box<dyn TemplateEquations + 'a> {
    match reduction {
        Some(reduction) => Box::new(linear::Reduced { system, reduction }),
        None => Box::new(system.clone()),
    }
}

/// The template on the reduced equations when the selection has a linear elimination whose
/// template builds, else on its own equations.
fn template_of(
    system: &PolySystem,
    basis: &[Monomial],
) -> Result<(Option<linear::Reduction>, build::Template), String> {
    if let Some(r) = linear::reduction(system, basis, SEED) {
        let projected: Option<Vec<Monomial>> =
            basis.iter().map(|m| linear::project(m, &r)).collect();
        if let Some(b) = projected {
            let reduced = linear::Reduced {
                system,
                reduction: &r,
            };
            if let Ok(t) = build::build(&reduced, &b, SEED) {
                return Ok((Some(r), t));
            }
        }
    }
    Ok((None, build::build(system, basis, SEED)?))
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
            let (reduction, template) = template_of(&system, &basis).map_err(NoTemplate::Failed)?;
            let eqs = template_equations(&system, reduction.as_ref());
            let order = fixed_order::fixed_order(eqs.as_ref(), &template, SEED, None)
                .map_err(NoTemplate::Failed)?;
            let alternative = fixed_order::fixed_order(eqs.as_ref(), &template, SEED, Some(&order))
                .map_err(NoTemplate::Failed)?;
            drop(eqs);
            let conics = reduction
                .as_ref()
                .and_then(|r| conics::conics(&system, r, template.basis.len(), SEED));
            Ok(TemplatePlan {
                system,
                reduction,
                template,
                order,
                alternative,
                conics,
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
