//! Unknowns solved from the equations that are linear in every unknown, before the template:
//! condition (i) of a location selection has three such rows (17a–c), so three locations are
//! affine functions of the others at every solution, and the template needs only the rest
//! (the quotient ring is the same: C[x]/(L, N) ≅ C[x_K]/(N with x_E = P x_K + p)). At run time
//! the support code solves the linear rows for the eliminated unknowns (a |E| × |E| LU with
//! partial pivoting, right-hand sides the constant and every kept unknown), and generated
//! straight-line code expands the other equations' terms in the kept unknowns; the template is
//! built on that reduced system, and the Newton polish still runs on the full equations.
//!
//! Over Z_p the same reduction runs on each random instance, so the template is built and
//! checked on exactly the systems the kernel fills.

use super::build::TemplateEquations;
use super::field::{Field, PRIMES, Rng, pivot_columns};
use super::system::{Instance, Monomial, PolySystem};

/// One product of a reduced coefficient: the original coefficient `coefficient` (flat,
/// equation-major) times, per factor, the entry `position` (0: the constant, 1 + j: kept
/// unknown j) of the affine form of eliminated unknown `form`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Product {
    pub coefficient: usize,
    pub factors: Vec<(usize, usize)>,
}

/// The linear elimination of a selection.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Reduction {
    /// Unknowns the template solves (indices into `PolySystem::unknowns`), ascending.
    pub kept: Vec<usize>,
    /// Unknowns solved from the linear equations, in the order of their affine forms.
    pub eliminated: Vec<usize>,
    /// The equations linear in every unknown, one per eliminated unknown.
    pub linear: Vec<usize>,
    /// The template's equations: per reduced equation, its terms (a monomial in the kept
    /// unknowns and the products whose sum is its coefficient).
    pub equations: Vec<Vec<(Monomial, Vec<Product>)>>,
}

/// Whether every term of `terms` has total degree at most one.
fn is_linear(terms: &[(Monomial, symbolica::prelude::Atom)]) -> bool {
    terms.iter().all(|(m, _)| m.iter().sum::<u32>() <= 1)
}

/// The coefficients of one instance, flat in the order of the system's terms (zero where the
/// instance has no such monomial).
pub fn flat(system: &PolySystem, instance: &Instance) -> Vec<u64> {
    system
        .equations
        .iter()
        .zip(instance)
        .flat_map(|(eq, terms)| {
            eq.terms
                .iter()
                .map(move |(m, _)| terms.iter().find(|(t, _)| t == m).map_or(0, |(_, c)| *c))
        })
        .collect()
}

/// The flat index of each equation's first term.
fn first_terms(system: &PolySystem) -> Vec<usize> {
    let mut k = 0;
    system
        .equations
        .iter()
        .map(|e| {
            k += e.terms.len();
            k - e.terms.len()
        })
        .collect()
}

/// The linear rows over the columns `[unknown 0 … unknown n−1, constant]` of one instance.
fn linear_rows(system: &PolySystem, linear: &[usize], c: &[u64]) -> Vec<Vec<u64>> {
    let n = system.n_unknowns();
    let first = first_terms(system);
    linear
        .iter()
        .map(|&e| {
            let mut row = vec![0u64; n + 1];
            for (k, (m, _)) in system.equations[e].terms.iter().enumerate() {
                let col = m.iter().position(|&x| x == 1).unwrap_or(n);
                row[col] = c[first[e] + k];
            }
            row
        })
        .collect()
}

/// The affine forms of the eliminated unknowns over Z_p (`form[i][0]` the constant,
/// `form[i][1 + j]` the coefficient of kept unknown j), or `None` if the linear rows are
/// singular in the eliminated columns at this instance.
pub fn affine_forms(
    f: Field,
    system: &PolySystem,
    r: &Reduction,
    c: &[u64],
) -> Option<Vec<Vec<u64>>> {
    let n = system.n_unknowns();
    let rows = linear_rows(system, &r.linear, c);
    let e = r.eliminated.len();
    // [A_E | b | A_K], eliminated to [I | −p | −P].
    let mut m: Vec<Vec<u64>> = rows
        .iter()
        .map(|row| {
            let mut out: Vec<u64> = r.eliminated.iter().map(|&i| row[i]).collect();
            out.push(row[n]);
            out.extend(r.kept.iter().map(|&i| row[i]));
            out
        })
        .collect();
    for k in 0..e {
        let p = (k..e).find(|&i| m[i][k] != 0)?;
        m.swap(k, p);
        let inv = f.inv(m[k][k]);
        let pivot: Vec<u64> = m[k].iter().map(|&v| f.mul(v, inv)).collect();
        for (i, row) in m.iter_mut().enumerate() {
            if i != k && row[k] != 0 {
                let factor = row[k];
                for (x, &pv) in row.iter_mut().zip(&pivot) {
                    *x = f.sub(*x, f.mul(factor, pv));
                }
            }
        }
        m[k] = pivot;
    }
    Some(
        m.iter()
            .map(|row| row[e..].iter().map(|&v| f.sub(0, v)).collect())
            .collect(),
    )
}

/// The reduced equations' terms of one instance over Z_p, or `None` if its linear rows are
/// singular.
pub fn reduced_instance(
    f: Field,
    system: &PolySystem,
    r: &Reduction,
    instance: &Instance,
) -> Option<Instance> {
    let c = flat(system, instance);
    let forms = affine_forms(f, system, r, &c)?;
    Some(
        r.equations
            .iter()
            .map(|terms| {
                terms
                    .iter()
                    .map(|(m, products)| {
                        let v = products.iter().fold(0u64, |acc, p| {
                            let term = p
                                .factors
                                .iter()
                                .fold(c[p.coefficient], |x, &(i, pos)| f.mul(x, forms[i][pos]));
                            (acc + term) % f.p
                        });
                        (m.clone(), v)
                    })
                    .filter(|(_, v)| *v != 0)
                    .collect()
            })
            .collect(),
    )
}

/// The expansion of one term (coefficient `k`, monomial `m`) in the kept unknowns: each
/// eliminated factor replaced by its affine form.
fn expand(k: usize, m: &[u32], kept: &[usize], eliminated: &[usize]) -> Vec<(Monomial, Product)> {
    let nk = kept.len();
    let mut base: Monomial = kept.iter().map(|&i| m[i]).collect();
    let mut out = vec![(
        std::mem::take(&mut base),
        Product {
            coefficient: k,
            factors: Vec::new(),
        },
    )];
    for (form, &i) in eliminated.iter().enumerate() {
        for _ in 0..m[i] {
            out = out
                .into_iter()
                .flat_map(|(mono, p)| {
                    (0..=nk).map(move |pos| {
                        let mut mono = mono.clone();
                        if pos > 0 {
                            mono[pos - 1] += 1;
                        }
                        let mut p = p.clone();
                        p.factors.push((form, pos));
                        (mono, p)
                    })
                })
                .collect();
        }
    }
    out
}

/// Instances per prime on which the linear rows must be regular in the eliminated columns.
const CHECKS_PER_PRIME: usize = 2;

/// The linear elimination of `system`, when it has equations linear in every unknown that
/// determine as many unknowns outside the quotient basis `basis` (pivot columns over Z_p, the
/// first unknowns first) and leaves at least two unknowns for the template's action form.
pub fn reduction(system: &PolySystem, basis: &[Monomial], seed: u64) -> Option<Reduction> {
    let n = system.n_unknowns();
    let linear: Vec<usize> = (0..system.equations.len())
        .filter(|&e| is_linear(&system.equations[e].terms))
        .collect();
    if linear.is_empty() || n.saturating_sub(linear.len()) < 2 {
        return None;
    }
    let in_basis = |i: usize| basis.iter().any(|b| b[i] > 0);
    let candidates: Vec<usize> = (0..n).filter(|&i| !in_basis(i)).collect();
    let f = Field { p: PRIMES[1] };
    let mut rng = Rng(seed ^ 0x11AE_A500);
    let c = flat(system, &system.instance(f, &mut rng));
    let rows = linear_rows(system, &linear, &c);
    let sparse: Vec<Vec<(usize, u64)>> = rows
        .iter()
        .map(|row| {
            candidates
                .iter()
                .enumerate()
                .map(|(j, &i)| (j, row[i]))
                .filter(|(_, v)| *v != 0)
                .collect()
        })
        .collect();
    let pivots = pivot_columns(f, &sparse, candidates.len(), candidates.len());
    if pivots.len() != linear.len() {
        return None;
    }
    let eliminated: Vec<usize> = pivots.iter().map(|&j| candidates[j]).collect();
    let kept: Vec<usize> = (0..n).filter(|i| !eliminated.contains(i)).collect();
    let first = first_terms(system);
    let equations = (0..system.equations.len())
        .filter(|e| !linear.contains(e))
        .map(|e| {
            let mut terms: Vec<(Monomial, Vec<Product>)> = Vec::new();
            for (k, (m, _)) in system.equations[e].terms.iter().enumerate() {
                for (mono, p) in expand(first[e] + k, m, &kept, &eliminated) {
                    match terms.iter_mut().find(|(t, _)| *t == mono) {
                        Some((_, ps)) => ps.push(p),
                        None => terms.push((mono, vec![p])),
                    }
                }
            }
            terms
        })
        .collect();
    let r = Reduction {
        kept,
        eliminated,
        linear,
        equations,
    };
    for p in PRIMES {
        let g = Field { p };
        for _ in 0..CHECKS_PER_PRIME {
            let c = flat(system, &system.instance(g, &mut rng));
            affine_forms(g, system, &r, &c)?;
        }
    }
    Some(r)
}

/// The reduced system as the template builder sees it.
pub struct Reduced<'a> {
    pub system: &'a PolySystem,
    pub reduction: &'a Reduction,
}

impl TemplateEquations for Reduced<'_> {
    fn n_unknowns(&self) -> usize {
        self.reduction.kept.len()
    }

    fn degrees(&self) -> Vec<u32> {
        self.reduction
            .equations
            .iter()
            .map(|terms| terms.iter().map(|(m, _)| m.iter().sum()).max().unwrap_or(0))
            .collect()
    }

    fn instance(&self, f: Field, rng: &mut Rng) -> Instance {
        // A singular instance (probability ~|E|/p) is skipped for the next one.
        loop {
            let full = self.system.instance(f, rng);
            if let Some(r) = reduced_instance(f, self.system, self.reduction, &full) {
                return r;
            }
        }
    }
}

/// `m` (over every unknown) restricted to the kept unknowns, if it has no eliminated one.
pub fn project(m: &[u32], r: &Reduction) -> Option<Monomial> {
    if r.eliminated.iter().any(|&i| m[i] > 0) {
        return None;
    }
    Some(r.kept.iter().map(|&i| m[i]).collect())
}
