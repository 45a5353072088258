//! Building blocks of generated expressions: the list of derived expressions handed to the
//! evaluator with their names and comments, references to its outputs, and sums of products.

use proc_macro2::TokenStream;
use quote::quote;
use symbolica::prelude::*;

use super::evaluator::{Numbers, index, join};
use super::meta::Input;
use crate::symbols::var;

/// Collects the expressions to evaluate, leaving out those that are identically zero, each
/// with the name its value is bound to in the generated code and, for the first of a block,
/// the comment that says what the block is.
#[derive(Default)]
pub struct Outputs {
    exprs: Vec<Atom>,
    names: Vec<String>,
    comments: Vec<(usize, String)>,
}

impl Outputs {
    /// `exprs` as they are (not expanded, zeros kept), named `o<i>`, without comments.
    pub fn unnamed(exprs: &[Atom]) -> Self {
        Self::as_is(exprs, |i| format!("o{i}"))
    }

    /// `exprs` as they are, output i named `name(i)`.
    pub fn as_is(exprs: &[Atom], name: impl Fn(usize) -> String) -> Self {
        Self {
            exprs: exprs.to_vec(),
            names: (0..exprs.len()).map(name).collect(),
            comments: Vec::new(),
        }
    }

    /// The comment before output `i` and the outputs after it.
    pub fn comment_at(&mut self, i: usize, text: impl Into<String>) {
        self.comments.push((i, text.into()));
    }

    /// The output index of `e`, bound to `name`, or `None` when `e` expands to zero.
    pub fn push(&mut self, e: &Atom, name: impl Into<String>) -> Option<usize> {
        let e = e.expand();
        if e.is_zero() {
            return None;
        }
        self.exprs.push(e);
        self.names.push(name.into());
        Some(self.exprs.len() - 1)
    }

    /// The comment before the outputs pushed next (dropped if none is).
    pub fn comment(&mut self, text: impl Into<String>) {
        self.comment_at(self.exprs.len(), text);
    }

    pub fn exprs(&self) -> &[Atom] {
        &self.exprs
    }

    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// (first output, comment) of every block with outputs; of comments before the same
    /// output the last.
    pub fn comments(&self) -> Vec<(usize, String)> {
        let mut sorted = self.comments.clone();
        sorted.sort_by_key(|(i, _)| *i);
        let mut kept: Vec<(usize, String)> = Vec::new();
        for (i, text) in &sorted {
            if *i >= self.exprs.len() {
                continue;
            }
            if kept.last().is_some_and(|(j, _)| j == i) {
                kept.pop();
            }
            kept.push((*i, text.clone()));
        }
        kept
    }
}

/// `o[i]` or the literal zero (`f64`).
pub fn value(slot: Option<usize>) -> TokenStream {
    value_in(slot, Numbers::F64)
}

/// `o[i]` or zero in the arithmetic `numbers`.
pub fn value_in(slot: Option<usize>, numbers: Numbers) -> TokenStream {
    match slot {
        Some(i) => output(i),
        None => numbers.constant(0.0),
    }
}

/// `o[i]`.
pub fn output(i: usize) -> TokenStream {
    let i = index(i);
    quote!(o[#i])
}

/// `name[j]`.
pub fn element(name: &str, j: usize) -> TokenStream {
    let j = index(j);
    let v = super::meta::ident(name);
    quote!(#v[#j])
}

/// The symbols of `outputs` must all be inputs; the evaluator reads them from `p`.
pub fn check_symbols(outputs: &[Atom], inputs: &[Input]) -> Result<Vec<Atom>, String> {
    for e in outputs {
        for s in e.get_all_symbols(false) {
            let name = s.get_stripped_name();
            if !inputs.iter().any(|i| i.name == name) {
                return Err(format!(
                    "expression uses `{name}`, which is not a kernel input"
                ));
            }
        }
    }
    Ok(inputs.iter().map(|i| var(&i.name)).collect())
}

/// A signed sum of products of tokens.
pub struct Sum {
    numbers: Numbers,
    terms: Vec<(bool, TokenStream)>,
}

impl Sum {
    pub fn new(numbers: Numbers) -> Self {
        Self {
            numbers,
            terms: Vec::new(),
        }
    }

    /// Adds the product of `factors`.
    pub fn push(&mut self, factors: Vec<TokenStream>) {
        self.push_signed(false, factors);
    }

    /// Subtracts the product of `factors`.
    pub fn push_negated(&mut self, factors: Vec<TokenStream>) {
        self.push_signed(true, factors);
    }

    fn push_signed(&mut self, negated: bool, factors: Vec<TokenStream>) {
        self.terms.push((negated, join(&factors, quote!(*))));
    }

    pub fn tokens(&self) -> TokenStream {
        if self.terms.is_empty() {
            return self.numbers.constant(0.0);
        }
        let mut out = TokenStream::new();
        for (k, (negated, term)) in self.terms.iter().enumerate() {
            match (k, negated) {
                (0, false) => out.extend(term.clone()),
                (0, true) => out.extend(quote!(-#term)),
                (_, false) => out.extend(quote!(+ #term)),
                (_, true) => out.extend(quote!(- #term)),
            }
        }
        out
    }
}
