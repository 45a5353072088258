//! A template kernel's equations in its (scaled) coefficients and unknowns as straight-line
//! code, for the Newton polish and the residual check: the residuals with the Jacobian, and
//! the largest residual relative to its equation's terms. Each monomial is the product of its
//! unknowns left to right, and each sum runs in the order of the terms, as an evaluation from
//! exponent tables would.

use proc_macro2::TokenStream;
use quote::quote;

use super::evaluator::index;
use crate::template::system::{Monomial, PolySystem};

/// `c[k]` times the monomial `m` (`exponents`), with a constant factor `times` (> 1) if any.
fn term(k: usize, exponents: &[u32], times: Option<u32>) -> TokenStream {
    let k = index(k);
    let mut code = quote!(c[#k]);
    if let Some(e) = times {
        let e = proc_macro2::Literal::f64_unsuffixed(f64::from(e));
        code = quote!(#code * #e);
    }
    let factors: Vec<TokenStream> = exponents
        .iter()
        .enumerate()
        .flat_map(|(i, &e)| {
            let i = index(i);
            (0..e).map(move |_| quote!(u[#i]))
        })
        .collect();
    match factors.split_first() {
        None => code,
        Some((first, [])) => quote!(#code * #first),
        Some((first, rest)) => quote!(#code * (#first #(* #rest)*)),
    }
}

fn sum(terms: &[TokenStream]) -> TokenStream {
    if terms.is_empty() {
        quote!(0.0_f64)
    } else {
        quote!(#(#terms)+*)
    }
}

/// Per equation, its terms as (coefficient index, monomial).
fn equations(system: &PolySystem) -> Vec<Vec<(usize, &Monomial)>> {
    let mut k = 0;
    system
        .equations
        .iter()
        .map(|eq| {
            eq.terms
                .iter()
                .map(|(m, _)| {
                    k += 1;
                    (k - 1, m)
                })
                .collect()
        })
        .collect()
}

/// Body of `fn(c, u) -> (f, j)`: the residuals and the Jacobian (row-major).
pub fn residuals_body(system: &PolySystem) -> TokenStream {
    let n = system.n_unknowns();
    let mut lines = Vec::new();
    for (e, terms) in equations(system).iter().enumerate() {
        let values: Vec<TokenStream> = terms.iter().map(|(k, m)| term(*k, m, None)).collect();
        let value = sum(&values);
        let ei = index(e);
        lines.push(quote!(f[#ei] = #value;));
        for i in 0..n {
            let derivative: Vec<TokenStream> = terms
                .iter()
                .filter(|(_, m)| m[i] > 0)
                .map(|(k, m)| {
                    let mut d = (*m).clone();
                    d[i] -= 1;
                    term(*k, &d, Some(m[i]).filter(|&x| x > 1))
                })
                .collect();
            if !derivative.is_empty() {
                let value = sum(&derivative);
                let ii = index(i);
                lines.push(quote!(j[#ei][#ii] = #value;));
            }
        }
    }
    quote! {
        let mut f = [0.0_f64; MAX_TEMPLATE_EQUATIONS];
        let mut j = [[0.0_f64; MAX_TEMPLATE_UNKNOWNS]; MAX_TEMPLATE_EQUATIONS];
        #(#lines)*
        (f, j)
    }
}

/// Body of `fn(c, u) -> f64`: the largest residual, each relative to the sum of its terms'
/// magnitudes.
pub fn relative_residual_body(system: &PolySystem) -> TokenStream {
    let mut lines = Vec::new();
    let mut largest = quote!(0.0_f64);
    for (e, terms) in equations(system).iter().enumerate() {
        let names: Vec<proc_macro2::Ident> = terms
            .iter()
            .map(|(k, _)| quote::format_ident!("t{}", k))
            .collect();
        for ((k, m), v) in terms.iter().zip(&names) {
            let value = term(*k, m, None);
            lines.push(quote!(let #v = #value;));
        }
        let r = quote::format_ident!("r{}", e);
        let f = sum(&names.iter().map(|v| quote!(#v)).collect::<Vec<_>>());
        let s = sum(&names.iter().map(|v| quote!(#v.abs())).collect::<Vec<_>>());
        lines.push(quote!(let #r = relative_residual(#f, #s);));
        largest = quote!(#largest.max(#r));
    }
    quote! {
        #(#lines)*
        #largest
    }
}
