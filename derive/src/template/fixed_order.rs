//! The elimination of a template in a pivot order fixed at gen time (as the minimal-solver
//! generators do): one pivot row per eliminated column, chosen over Z_p, and the fill pattern
//! that order gives — which rows each pivot updates and at which columns. The kernel then runs
//! exactly those updates, on a compact array of the positions the elimination ever touches,
//! with no pivot search and no row swaps; a design whose fixed pivot is small against its column
//! takes the pivoted path instead (the support code's check).
//!
//! The pattern is the union over instances at every prime: an entry that is zero over Z_p at
//! every instance is a cancellation of the model (never a coincidence), and is left at zero.

use std::collections::BTreeSet;

use super::build::{Template, TemplateEquations, times};
use super::field::{Field, PRIMES, Rng};
use super::system::Instance;

/// Instances per prime whose patterns are merged.
const INSTANCES_PER_PRIME: usize = 2;

/// One step of the fixed-order elimination: eliminate column `column` (the step's index) by
/// row `pivot` from the rows `targets`, updating the columns `updates` (> the step's column).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Step {
    pub pivot: usize,
    pub targets: Vec<usize>,
    pub updates: Vec<usize>,
}

/// The fixed-order elimination of a template.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FixedOrder {
    pub steps: Vec<Step>,
}

/// The template's dense rows over Z_p for one instance, as the kernel fills it: a monomial of
/// a shifted equation without a column (an excessive monomial that is not a pivot) is left out.
fn dense(f: Field, instance: &Instance, t: &Template) -> Vec<Vec<u64>> {
    let columns = t.columns();
    t.rows
        .iter()
        .map(|(eq, shift)| {
            let mut row = vec![0u64; columns.len()];
            for (m, c) in &instance[*eq] {
                if let Some(k) = columns.iter().position(|x| *x == times(m, shift)) {
                    row[k] = (row[k] + c) % f.p;
                }
            }
            row
        })
        .collect()
}

/// Eliminates `m` in the order `pivots` (or, when `None`, chooses each pivot by the Markowitz
/// rule: the candidate row with the fewest nonzeros left, ties to the first, other than the
/// row `avoid` gives for the column when there is another candidate); returns the steps.
fn eliminate(
    f: Field,
    mut m: Vec<Vec<u64>>,
    n_elim: usize,
    pivots: Option<&[usize]>,
    avoid: Option<&[usize]>,
) -> Result<Vec<Step>, String> {
    let mut used = vec![false; m.len()];
    let mut steps = Vec::with_capacity(n_elim);
    for k in 0..n_elim {
        let candidates: Vec<usize> = (0..m.len()).filter(|&r| !used[r] && m[r][k] != 0).collect();
        let avoided = avoid
            .map(|a| a[k])
            .filter(|&a| candidates.iter().any(|&r| r != a));
        let pivot = match pivots {
            Some(p) => p[k],
            None => *candidates
                .iter()
                .filter(|&&r| Some(r) != avoided)
                .min_by_key(|&&r| m[r][k..].iter().filter(|&&v| v != 0).count())
                .ok_or_else(|| format!("column {k} of the template has no pivot over Z_p"))?,
        };
        if used[pivot] || m[pivot][k] == 0 {
            return Err(format!(
                "the fixed pivot of column {k} vanishes at an instance over Z_p (p = {})",
                f.p
            ));
        }
        used[pivot] = true;
        let updates: Vec<usize> = (k + 1..m[pivot].len())
            .filter(|&j| m[pivot][j] != 0)
            .collect();
        let inv = f.inv(m[pivot][k]);
        let pivot_row = m[pivot].clone();
        let targets: Vec<usize> = candidates.into_iter().filter(|&r| r != pivot).collect();
        for &r in &targets {
            let factor = f.mul(m[r][k], inv);
            m[r][k] = 0;
            for &j in &updates {
                m[r][j] = f.sub(m[r][j], f.mul(factor, pivot_row[j]));
            }
        }
        steps.push(Step {
            pivot,
            targets,
            updates,
        });
    }
    Ok(steps)
}

/// The fixed pivot order of `t` (Markowitz over Z_p at one instance; with `avoid`, another
/// pivot row than its order's in every column that has one) with the union of the fill
/// patterns it gives at instances over every prime.
pub fn fixed_order(
    system: &dyn TemplateEquations,
    t: &Template,
    seed: u64,
    avoid: Option<&FixedOrder>,
) -> Result<FixedOrder, String> {
    let mut rng = Rng(seed ^ 0x5EED_F1ED);
    let n_elim = t.n_elim();
    let f = Field { p: PRIMES[1] };
    let avoid: Option<Vec<usize>> = avoid.map(|o| o.steps.iter().map(|s| s.pivot).collect());
    let first = eliminate(
        f,
        dense(f, &system.instance(f, &mut rng), t),
        n_elim,
        None,
        avoid.as_deref(),
    )?;
    let pivots: Vec<usize> = first.iter().map(|s| s.pivot).collect();
    let mut targets: Vec<BTreeSet<usize>> = first
        .iter()
        .map(|s| s.targets.iter().copied().collect())
        .collect();
    let mut updates: Vec<BTreeSet<usize>> = first
        .iter()
        .map(|s| s.updates.iter().copied().collect())
        .collect();
    for p in PRIMES {
        let g = Field { p };
        for _ in 0..INSTANCES_PER_PRIME {
            let steps = eliminate(
                g,
                dense(g, &system.instance(g, &mut rng), t),
                n_elim,
                Some(&pivots),
                None,
            )?;
            for (k, s) in steps.iter().enumerate() {
                targets[k].extend(s.targets.iter().copied());
                updates[k].extend(s.updates.iter().copied());
            }
        }
    }
    Ok(FixedOrder {
        steps: pivots
            .iter()
            .zip(targets.into_iter().zip(updates))
            .map(|(&pivot, (t, u))| Step {
                pivot,
                targets: t.into_iter().collect(),
                updates: u.into_iter().collect(),
            })
            .collect(),
    })
}
