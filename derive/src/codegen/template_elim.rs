//! A template's elimination in a fixed pivot order as straight-line code: every entry the
//! elimination touches has its place in a local array indexed by constants (which the compiler
//! keeps in registers and stack slots: no index gathers), the fill reads the coefficients, each
//! step checks its pivot against its column and updates exactly the entries of the fill
//! pattern, and the back substitution writes the reducible monomials in the basis. An entry's
//! first value is assigned, never added to a zeroed array, and updates whose result is never
//! read are dropped at gen time. The operations and their order are those of the elimination
//! over a compact array, so the results are the same. Assignments, not one `let` per update:
//! thousands of nested `let` scopes overflow the compiler's debug-info builder.

use std::collections::{BTreeMap, BTreeSet};

use proc_macro2::TokenStream;
use quote::quote;

use super::evaluator::index;
use crate::template::TemplatePlan;
use crate::template::fixed_order::FixedOrder;

/// One statement: the local it defines (`None` for a check that may return), the locals it
/// reads, and its code.
struct Statement {
    defines: Option<String>,
    reads: Vec<String>,
    code: TokenStream,
}

/// The straight-line statements of the elimination and back substitution.
struct Emitter {
    statements: Vec<Statement>,
    /// Slots holding a value (the others are zero).
    written: BTreeSet<usize>,
}

impl Emitter {
    fn slot_name(s: usize) -> String {
        format!("m{s}")
    }

    /// A read of slot `s`: its entry, or zero if nothing was written there.
    fn read(&self, s: usize, reads: &mut Vec<String>) -> TokenStream {
        if self.written.contains(&s) {
            reads.push(Self::slot_name(s));
            let s = index(s);
            quote!(m[#s])
        } else {
            quote!(0.0_f64)
        }
    }

    /// `place = value;`, defining `name` for the liveness pass.
    fn define(&mut self, name: String, reads: Vec<String>, place: TokenStream, value: TokenStream) {
        self.statements.push(Statement {
            defines: Some(name),
            reads,
            code: quote!(#place = #value;),
        });
    }

    fn define_slot(&mut self, s: usize, reads: Vec<String>, value: TokenStream) {
        let i = index(s);
        self.define(Self::slot_name(s), reads, quote!(m[#i]), value);
        self.written.insert(s);
    }
}

/// The body of the elimination in `order` (`c`: the template's coefficients, `tr`: the
/// reducible monomials in the basis, row-major), given the slot of every touched (row, column)
/// and the fill (slot, coefficient index). Each pivot's rank test is against the largest entry
/// of its column as filled (the template's columns equilibrated, see `fixed_pivot`).
pub fn elimination_body(
    plan: &TemplatePlan,
    order: &FixedOrder,
    at: &BTreeMap<(usize, usize), usize>,
    fill: &[(usize, usize)],
) -> Result<TokenStream, String> {
    let t = &plan.template;
    let slot = |r: usize, c: usize| -> Result<usize, String> {
        at.get(&(r, c))
            .copied()
            .ok_or_else(|| format!("template entry ({r}, {c}) has no slot"))
    };
    let mut e = Emitter {
        statements: Vec::new(),
        written: BTreeSet::new(),
    };
    // The fill: every slot the sum of its coefficients, in the fill's order.
    let mut sums: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for &(s, k) in fill {
        sums.entry(s).or_default().push(k);
    }
    let column_of: BTreeMap<usize, usize> = at.iter().map(|(&(_, c), &s)| (s, c)).collect();
    // Per column, its distinct entries as filled (each a sum of coefficients).
    let mut entries: BTreeMap<usize, BTreeSet<Vec<usize>>> = BTreeMap::new();
    let sum = |ks: &[usize]| {
        let terms = ks.iter().map(|&k| {
            let k = index(k);
            quote!(c[#k])
        });
        quote!(#(#terms)+*)
    };
    for (s, ks) in sums {
        if let Some(&col) = column_of.get(&s) {
            entries.entry(col).or_default().insert(ks.clone());
        }
        e.define_slot(s, Vec::new(), sum(&ks));
    }
    // The column's rank reference: the largest magnitude of its entries as filled.
    let references: BTreeMap<usize, TokenStream> = entries
        .into_iter()
        .map(|(col, set)| {
            let magnitudes = set.iter().map(|ks| {
                let v = sum(ks);
                quote!((#v).abs())
            });
            (col, quote!(0.0_f64#(.max(#magnitudes))*))
        })
        .collect();
    for (k, step) in order.steps.iter().enumerate() {
        let mut reads = Vec::new();
        let reference = references
            .get(&k)
            .cloned()
            .ok_or_else(|| format!("template column {k} has no entry"))?;
        let pivot = e.read(slot(step.pivot, k)?, &mut reads);
        let mut column = quote!(0.0_f64);
        for &r in &step.targets {
            let v = e.read(slot(r, k)?, &mut reads);
            column = quote!(#column.max(#v.abs()));
        }
        e.statements.push(Statement {
            defines: None,
            reads,
            code: quote! {
                if !fixed_pivot(#pivot, #column, #reference, &mut smallest) {
                    return Err(smallest);
                }
            },
        });
        for &r in &step.targets {
            let factor = format!("f{k}_{r}");
            let mut reads = Vec::new();
            let entry = e.read(slot(r, k)?, &mut reads);
            let p = e.read(slot(step.pivot, k)?, &mut reads);
            // One factor at a time: `f` is read only by this row's updates.
            e.define(factor.clone(), reads, quote!(f), quote!(#entry / #p));
            for &j in &step.updates {
                let (d, pc) = (slot(r, j)?, slot(step.pivot, j)?);
                let mut reads = vec![factor.clone()];
                let source = e.read(pc, &mut reads);
                let value = if e.written.contains(&d) {
                    let old = e.read(d, &mut reads);
                    quote!(#old - f * #source)
                } else {
                    quote!(-(f * #source))
                };
                e.define_slot(d, reads, value);
            }
        }
    }
    // Back substitution: reducible i is the pivot row of column n_excessive + i.
    let n_excessive = t.excessive.len();
    let n_reducible = t.reducible.len();
    let n_basis = t.basis.len();
    let entry = |i: usize, c: usize| at.get(&(order.steps[n_excessive + i].pivot, c)).copied();
    let tr_name = |i: usize, b: usize| format!("t{i}_{b}");
    let tr_place = |i: usize, b: usize| {
        let k = index(i * n_basis + b);
        quote!(tr[#k])
    };
    let mut outputs = Vec::new();
    for i in (0..n_reducible).rev() {
        let pivot_slot =
            entry(i, n_excessive + i).ok_or_else(|| format!("reducible {i} has no pivot slot"))?;
        for b in 0..n_basis {
            let mut reads = Vec::new();
            let mut terms = Vec::new();
            if let Some(s) = entry(i, n_excessive + n_reducible + b) {
                terms.push(e.read(s, &mut reads));
            }
            for j in i + 1..n_reducible {
                if let Some(s) = entry(i, n_excessive + j) {
                    let m = e.read(s, &mut reads);
                    reads.push(tr_name(j, b));
                    let t = tr_place(j, b);
                    terms.push(quote!(#m * #t));
                }
            }
            let p = e.read(pivot_slot, &mut reads);
            let value = if terms.is_empty() {
                quote!(0.0_f64)
            } else {
                quote!(-(#(#terms)+*) / #p)
            };
            e.define(tr_name(i, b), reads, tr_place(i, b), value);
            outputs.push(tr_name(i, b));
        }
    }
    let mut live: BTreeSet<String> = outputs.into_iter().collect();
    // Backwards: a definition nothing later reads is dropped.
    let mut kept = Vec::new();
    let mut factors = false;
    for s in e.statements.into_iter().rev() {
        if let Some(d) = &s.defines {
            if !live.remove(d) {
                continue;
            }
            factors |= d.starts_with('f');
        }
        live.extend(s.reads.iter().cloned());
        kept.push(s.code);
    }
    kept.reverse();
    let n_slots = index(at.len());
    let factor = if factors {
        quote!(let mut f: f64;)
    } else {
        TokenStream::new()
    };
    Ok(quote! {
        let mut smallest = 1.0_f64;
        let mut m = [0.0_f64; #n_slots];
        #factor
        #(#kept)*
        Ok(smallest)
    })
}
