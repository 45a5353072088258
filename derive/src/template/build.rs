//! The elimination template of a finite selection (Kukelova et al., ECCV 2008): the equations
//! multiplied by monomials (shifts) so that, after Gaussian elimination of the columns
//! "excessive | reducible", every reducible monomial (every unknown times a basis monomial, and
//! every unknown itself, when not in the basis) is a linear combination of the basis monomials
//! modulo the ideal. Found on one random instance over Z_p, pruned greedily (a row stays only if
//! the template fails without it), checked on instances over the other primes.
//!
//! Why two action unknowns and not one: a design may give one unknown the same value at every
//! solution (mounts 1 and 3 tilted by the Euler angles
//! (30°, 12°, 5°), 2 and 4 by the mirrored angles, fix ry_m1 at all four), and then the
//! multiplication matrix of that unknown is a multiple of the identity, whose eigenvectors say
//! nothing. The kernel acts with a fixed linear form of two unknowns instead (the pair with the
//! smallest template), which separates the solutions unless both unknowns coincide at two of
//! them; the multiplication matrices of all unknowns would be safer still but more than double
//! the template (169×173 against 70×74 for the tilted four-mount selection on all six unknowns).
//! Its three linear rows are now solved first ([`super::linear`]), so ry_m1 is no longer a
//! template unknown, but a kept unknown may be constant over the solutions of another design.

use super::field::{Field, PRIMES, Rng, pivot_columns};
use super::ideal::{grevlex, monomials_of_degree};
use super::system::{Instance, Monomial, PolySystem};

/// The equations a template is built on: the selection's own, or the reduced ones of its linear
/// elimination ([`super::linear`]), with their random instances over Z_p.
pub trait TemplateEquations {
    fn n_unknowns(&self) -> usize;
    /// Per equation, its total degree.
    fn degrees(&self) -> Vec<u32>;
    fn instance(&self, f: Field, rng: &mut Rng) -> Instance;
}

impl TemplateEquations for PolySystem {
    fn n_unknowns(&self) -> usize {
        PolySystem::n_unknowns(self)
    }

    fn degrees(&self) -> Vec<u32> {
        self.equations.iter().map(|e| e.degree()).collect()
    }

    fn instance(&self, f: Field, rng: &mut Rng) -> Instance {
        PolySystem::instance(self, f, rng)
    }
}

/// A template: rows are shifted equations, columns `excessive ++ reducible ++ basis`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Template {
    /// Indices in `PolySystem::unknowns` of the unknowns whose multiplication matrices the
    /// template gives (the action form combines them).
    pub actions: Vec<usize>,
    pub basis: Vec<Monomial>,
    pub reducible: Vec<Monomial>,
    /// Excessive monomials kept: each is a pivot of the elimination.
    pub excessive: Vec<Monomial>,
    /// (equation index, shift monomial).
    pub rows: Vec<(usize, Monomial)>,
}

impl Template {
    pub fn columns(&self) -> Vec<Monomial> {
        let mut c = self.excessive.clone();
        c.extend(self.reducible.iter().cloned());
        c.extend(self.basis.iter().cloned());
        c
    }

    pub fn n_elim(&self) -> usize {
        self.excessive.len() + self.reducible.len()
    }
}

/// The product of two monomials.
pub fn times(a: &[u32], b: &[u32]) -> Monomial {
    a.iter().zip(b).map(|(x, y)| x + y).collect()
}

fn unit(n: usize, i: usize) -> Monomial {
    (0..n).map(|j| u32::from(j == i)).collect()
}

/// The monomials that must be expressed in the basis: every action unknown times every basis
/// monomial (the multiplication matrices), and every unknown (the read-out).
fn reducible_for(n: usize, basis: &[Monomial], actions: &[usize]) -> Vec<Monomial> {
    let mut r: Vec<Monomial> = actions
        .iter()
        .flat_map(|&i| basis.iter().map(move |b| times(&unit(n, i), b)))
        .chain((0..n).map(|i| unit(n, i)))
        .filter(|m| !basis.contains(m))
        .collect();
    r.sort_by(|x, y| grevlex(y, x));
    r.dedup();
    r
}

/// The sparse rows of `rows` over the columns `excessive ++ reducible ++ basis`, or `None` if a
/// monomial of a row has no column.
fn matrix(
    instance: &Instance,
    rows: &[(usize, Monomial)],
    columns: &[Monomial],
) -> Option<Vec<Vec<(usize, u64)>>> {
    rows.iter()
        .map(|(eq, shift)| {
            instance[*eq]
                .iter()
                .map(|(m, c)| {
                    let at = times(m, shift);
                    columns.iter().position(|x| *x == at).map(|k| (k, *c))
                })
                .collect()
        })
        .collect()
}

/// The template on `rows` with the excessive columns that are pivots, if every reducible column
/// is a pivot after the excessive ones.
fn try_rows(
    f: Field,
    instance: &Instance,
    rows: &[(usize, Monomial)],
    basis: &[Monomial],
    reducible: &[Monomial],
    actions: &[usize],
) -> Option<Template> {
    let mut excessive: Vec<Monomial> = rows
        .iter()
        .flat_map(|(eq, shift)| instance[*eq].iter().map(move |(m, _)| times(m, shift)))
        .filter(|m| !basis.contains(m) && !reducible.contains(m))
        .collect();
    excessive.sort_by(|x, y| grevlex(y, x));
    excessive.dedup();
    let mut columns = excessive.clone();
    columns.extend(reducible.iter().cloned());
    columns.extend(basis.iter().cloned());
    let m = matrix(instance, rows, &columns)?;
    let n_e = excessive.len();
    let pivots = pivot_columns(f, &m, columns.len(), n_e + reducible.len());
    if pivots.iter().filter(|&&c| c >= n_e).count() != reducible.len() {
        return None;
    }
    let kept: Vec<Monomial> = pivots
        .iter()
        .filter(|&&c| c < n_e)
        .map(|&c| excessive[c].clone())
        .collect();
    Some(Template {
        actions: actions.to_vec(),
        basis: basis.to_vec(),
        reducible: reducible.to_vec(),
        excessive: kept,
        rows: rows.to_vec(),
    })
}

/// Whether `t` works on `instance`: the same rows give the same kept columns.
fn holds(f: Field, instance: &Instance, t: &Template) -> bool {
    try_rows(f, instance, &t.rows, &t.basis, &t.reducible, &t.actions).as_ref() == Some(t)
}

/// The template from every shift up to the lowest total degree that works (up to +3), unpruned.
fn unpruned(
    system: &dyn TemplateEquations,
    basis: &[Monomial],
    actions: &[usize],
    instance: &Instance,
    f: Field,
) -> Option<Template> {
    let n = system.n_unknowns();
    let reducible = reducible_for(n, basis, actions);
    let degrees = system.degrees();
    let top = reducible
        .iter()
        .map(|m| m.iter().sum::<u32>())
        .chain(degrees.iter().copied())
        .max()
        .unwrap_or(1);
    (top..=top + 3).find_map(|degree| {
        let rows: Vec<(usize, Monomial)> = degrees
            .iter()
            .enumerate()
            .flat_map(|(i, &d)| {
                let room = degree.saturating_sub(d);
                (0..=room)
                    .flat_map(move |d| monomials_of_degree(n, d))
                    .map(move |s| (i, s))
            })
            .collect();
        try_rows(f, instance, &rows, basis, &reducible, actions)
    })
}

/// Greedy pruning, in blocks first: a row (block) goes if the template holds without it.
fn pruned(mut best: Template, instance: &Instance, f: Field) -> Template {
    for block in [16usize, 4, 1] {
        let mut end = best.rows.len();
        while end > 0 {
            let start = end.saturating_sub(block);
            let mut trial = best.rows.clone();
            trial.drain(start..end);
            if let Some(t) = try_rows(
                f,
                instance,
                &trial,
                &best.basis,
                &best.reducible,
                &best.actions,
            ) {
                best = t;
            }
            end = start;
        }
    }
    best
}

/// Pairs of action unknowns pruned: the smallest unpruned templates (pruning is the expensive
/// step of `cargo xtask gen`).
const PRUNED_CANDIDATES: usize = 3;

/// The template of a finite selection: of every pair of unknowns as the actions, the
/// [`PRUNED_CANDIDATES`] with the smallest unpruned templates are pruned and the smallest result
/// kept (ties: the first pair); checked on instances over every prime.
pub fn build(
    system: &dyn TemplateEquations,
    basis: &[Monomial],
    seed: u64,
) -> Result<Template, String> {
    let f = Field { p: PRIMES[1] };
    let mut rng = Rng(seed);
    let instance = system.instance(f, &mut rng);
    let n = system.n_unknowns();
    let size = |t: &Template| t.rows.len() * t.columns().len();
    let mut candidates: Vec<Template> = (0..n)
        .flat_map(|a| (a + 1..n).map(move |b| [a, b]))
        .filter_map(|pair| unpruned(system, basis, &pair, &instance, f))
        .collect();
    candidates.sort_by_key(size);
    let best = candidates
        .into_iter()
        .take(PRUNED_CANDIDATES)
        .map(|t| pruned(t, &instance, f))
        .min_by_key(size);
    let t = best.ok_or("no elimination template up to shifts of degree +3")?;
    for p in PRIMES {
        let g = Field { p };
        for _ in 0..2 {
            let check = system.instance(g, &mut rng);
            if !holds(g, &check, &t) {
                return Err(format!(
                    "the template found at p = {} fails on another instance at p = {p}",
                    f.p
                ));
            }
        }
    }
    Ok(t)
}
