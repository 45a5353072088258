//! The final row F = c + g·x + Σ h_jk x_j x_k + d λ of a closed-form selection: its
//! coefficients among the evaluator outputs, its quadratic in λ along x = x0 + λ x1, and its
//! value and gradient at a given (x, λ) for the Newton step.

use proc_macro2::TokenStream;
use quote::quote;

use super::evaluator::Numbers;
use super::terms::{Outputs, Sum, element, output};
use crate::closed_form::QuadraticRow;

/// Output slots of the final row's coefficients.
pub struct FinalRowSlots {
    pub c: Option<usize>,
    pub g: Vec<Option<usize>>,
    /// (j, k, h_jk) with j ≤ k.
    pub h: Vec<(usize, usize, Option<usize>)>,
    pub d: Option<usize>,
}

/// The coefficients among the outputs, named `f_c`, `f_g<j>`, `f_h<j>_<k>` and `f_d`.
pub fn push_final_row(out: &mut Outputs, row: &QuadraticRow) -> FinalRowSlots {
    out.comment(format!(
        "{}: F = c + g·x + Σ h_jk x_j x_k + d λ, its coefficients",
        row.label
    ));
    FinalRowSlots {
        c: out.push(&row.constant, "f_c"),
        g: row
            .linear
            .iter()
            .enumerate()
            .map(|(j, e)| out.push(e, format!("f_g{j}")))
            .collect(),
        h: row
            .quadratic
            .iter()
            .map(|(j, k, e)| (*j, *k, out.push(e, format!("f_h{j}_{k}"))))
            .collect(),
        d: out.push(&row.lambda, "f_d"),
    }
}

impl FinalRowSlots {
    /// `let qa; let qb; let qc;`: the coefficients of F(x0 + λ x1) = qa λ² + qb λ + qc.
    pub fn quadratic_coefficients(&self, numbers: Numbers) -> TokenStream {
        let x = element;
        let two = numbers.constant(2.0);
        let (mut qa, mut qb, mut qc) = (Sum::new(numbers), Sum::new(numbers), Sum::new(numbers));
        if let Some(d) = self.d {
            qb.push(vec![output(d)]);
        }
        if let Some(c) = self.c {
            qc.push(vec![output(c)]);
        }
        for (j, gj) in self.g.iter().enumerate() {
            if let Some(s) = gj {
                qb.push(vec![output(*s), x("x1", j)]);
                qc.push(vec![output(*s), x("x0", j)]);
            }
        }
        for &(j, k, hjk) in &self.h {
            let Some(s) = hjk else { continue };
            let hv = output(s);
            qa.push(vec![hv.clone(), x("x1", j), x("x1", k)]);
            qc.push(vec![hv.clone(), x("x0", j), x("x0", k)]);
            if j == k {
                qb.push(vec![two.clone(), hv, x("x0", j), x("x1", j)]);
            } else {
                qb.push(vec![hv.clone(), x("x0", j), x("x1", k)]);
                qb.push(vec![hv, x("x1", j), x("x0", k)]);
            }
        }
        let (ta, tb, tc) = (qa.tokens(), qb.tokens(), qc.tokens());
        quote! {
            let qa = #ta;
            let qb = #tb;
            let qc = #tc;
        }
    }

    /// F(x, λ) at the root `x`, `l` (tokens of the lane type) from the derived coefficients,
    /// its gradient in x (one entry per solved location) and its coefficient of λ.
    pub fn value_and_gradient(&self, n: usize) -> (TokenStream, Vec<TokenStream>, TokenStream) {
        let numbers = Numbers::Lanes;
        let x = |j: usize| element("x", j);
        let mut f = Sum::new(numbers);
        let mut gradient: Vec<Sum> = (0..n).map(|_| Sum::new(numbers)).collect();
        if let Some(c) = self.c {
            f.push(vec![output(c)]);
        }
        for (j, gj) in self.g.iter().enumerate() {
            if let Some(s) = gj {
                f.push(vec![output(*s), x(j)]);
                gradient[j].push(vec![output(*s)]);
            }
        }
        for &(j, k, hjk) in &self.h {
            let Some(s) = hjk else { continue };
            f.push(vec![output(s), x(j), x(k)]);
            if j == k {
                gradient[j].push(vec![numbers.constant(2.0), output(s), x(j)]);
            } else {
                gradient[j].push(vec![output(s), x(k)]);
                gradient[k].push(vec![output(s), x(j)]);
            }
        }
        if let Some(d) = self.d {
            f.push(vec![output(d), quote!(l)]);
        }
        let d_lambda = match self.d {
            Some(d) => output(d),
            None => numbers.constant(0.0),
        };
        (
            f.tokens(),
            gradient.iter().map(Sum::tokens).collect(),
            d_lambda,
        )
    }
}
