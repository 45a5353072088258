//! Kernels for the closed-form selections of [`crate::closed_form`]: entries of A, b0, b1 and
//! of the final quadratic row as optimised straight-line code, an LU of A solving for x0 and
//! x1, the quadratic in λ for x = x0 + λ x1, then one Newton step per root on the full system.
//! The body is generic over the support code's `Lane` type, so that one text serves the scalar
//! kernel (`f64`) and the batched one (a block of designs).

use proc_macro2::TokenStream;
use quote::quote;

use super::count;
use super::evaluator::{Numbers, emit_outputs, index};
use super::final_row::push_final_row;
use super::lu;
use super::meta::{Input, ident};
use super::ops::Ops;
use super::terms::{Outputs, Sum, check_symbols, element, output, value_in};
use crate::closed_form::AffineSystem;

/// A x − b0 − λ b1 for each linear row, skipping the entries that are identically zero.
fn linear_residuals(
    a: &[Vec<Option<usize>>],
    b0: &[Option<usize>],
    b1: &[Option<usize>],
) -> Vec<TokenStream> {
    a.iter()
        .zip(b0.iter().zip(b1))
        .map(|(row, (c, l))| {
            let mut sum = Sum::new(Numbers::Lanes);
            for (j, entry) in row.iter().enumerate() {
                if let Some(s) = entry {
                    sum.push(vec![output(*s), element("x", j)]);
                }
            }
            if let Some(s) = c {
                sum.push_negated(vec![output(*s)]);
            }
            if let Some(s) = l {
                sum.push_negated(vec![quote!(l), output(*s)]);
            }
            sum.tokens()
        })
        .collect()
}

/// `<name>_lanes<V: Lane>(p) -> AffineRoots<V, N>` (the kernel for one design or a block),
/// `<name>_residuals` (its equations at a root) and the scalar `<name>_core(p) -> Solution`,
/// with the operation count and a breakdown by stage.
pub fn core(
    name: &str,
    plan: &AffineSystem,
    inputs: &[Input],
) -> Result<(TokenStream, Ops, String), String> {
    let n = plan.solved.len();
    let numbers = Numbers::Lanes;
    let mut out = Outputs::default();
    let rows = &plan.linear_rows;
    let a: Vec<Vec<Option<usize>>> = plan
        .matrix
        .iter()
        .enumerate()
        .map(|(i, row)| {
            out.comment(format!("{}: row {} of A", rows[i], i + 1));
            row.iter()
                .enumerate()
                .map(|(j, e)| out.push(e, format!("a{i}_{j}")))
                .collect()
        })
        .collect();
    let rhs = |out: &mut Outputs, b: &[symbolica::prelude::Atom], name: &str| {
        out.comment(format!(
            "{name} of A x = b0 + λ b1, rows {}",
            rows.join(", ")
        ));
        b.iter()
            .enumerate()
            .map(|(i, e)| out.push(e, format!("{name}_{i}")))
            .collect::<Vec<_>>()
    };
    let b0 = rhs(&mut out, &plan.rhs_constant, "b0");
    let b1 = rhs(&mut out, &plan.rhs_lambda, "b1");
    let fin = push_final_row(&mut out, &plan.final_row);

    let params = check_symbols(out.exprs(), inputs)?;
    let emitted = emit_outputs(&out, &params, numbers)?;
    let statements = &emitted.statements;

    let a_rows: Vec<TokenStream> = a
        .iter()
        .map(|row| {
            let v: Vec<TokenStream> = row.iter().map(|s| value_in(*s, numbers)).collect();
            quote!([#(#v),*])
        })
        .collect();
    let b0_values: Vec<TokenStream> = b0.iter().map(|s| value_in(*s, numbers)).collect();
    let b1_values: Vec<TokenStream> = b1.iter().map(|s| value_in(*s, numbers)).collect();
    let quadratic = fin.quadratic_coefficients(numbers);
    let linear = linear_residuals(&a, &b0, &b1);
    let (f, gradient, d_lambda) = fin.value_and_gradient(n);
    let n_lit = index(n);
    let np = index(inputs.len());
    let no = index(emitted.outputs);
    let entries = ident(&format!("{name}_entries"));
    let jacobian = ident(&super::sensitivity::jacobian_name(name));
    let lanes = ident(&format!("{name}_lanes"));
    let residuals = ident(&format!("{name}_residuals"));
    let scalar = ident(&format!("{name}_core"));
    let factor = lu::factor_ident(n);
    let solve = lu::solve_ident(n);

    let entries_fn = quote! {
        /// The entries of A, b0, b1 and of the final row from the inputs.
        #[inline(always)]
        fn #entries<V: Lane>(p: &[V; #np]) -> [V; #no] {
            #statements
            o
        }
    };
    let residuals_fn = quote! {
        /// The kernel's equations at (x, λ), from the derived entries `o`.
        #[inline(always)]
        fn #residuals<V: Lane>(o: &[V; #no], x: &[V; #n_lit], l: V) -> Residuals<V, #n_lit> {
            Residuals {
                linear: [#(#linear),*],
                f: #f,
                gradient: [#(#gradient),*],
                d_lambda: #d_lambda,
            }
        }
    };
    let tokens = quote! {
        #entries_fn

        /// The kernel for one design (`V = f64`) or a block of designs (`V = F64x2` …).
        #[inline(always)]
        fn #lanes<V: Lane>(p: &[V; #np]) -> AffineRoots<V, #n_lit> {
            let o = #entries(p);
            let lu = #factor([#(#a_rows),*]);
            let x0 = #solve(&lu, &[#(#b0_values),*]);
            let x1 = #solve(&lu, &[#(#b1_values),*]);
            #quadratic
            let start = closed_form_roots(&x0, &x1, [qa, qb, qc]);
            let at_roots = [
                #residuals(&o, &start.x[0], start.q.lambda[0]),
                #residuals(&o, &start.x[1], start.q.lambda[1]),
            ];
            let corrections = [
                #solve(&lu, &at_roots[0].linear),
                #solve(&lu, &at_roots[1].linear),
            ];
            refine_roots(&lu, &x1, start, at_roots, corrections)
        }

        #residuals_fn

        fn #scalar(p: &[f64; #np]) -> Solution {
            #lanes::<f64>(p).to_solution()
        }

        fn #jacobian(
            inputs: &[f64],
            solved: &[f64],
            lambda: f64,
        ) -> Result<EquationJacobian, JacobianError> {
            affine_jacobian(inputs, solved, lambda, #entries::<Dual>, #residuals::<Dual>)
        }
    };
    // Counted on the emitted text, but for the support code's roots and Newton update.
    let entries_ops = count::ops(&entries_fn)?;
    let factor = lu::factor_counts(n).ops;
    let solve = lu::solve_counts(n).ops;
    let solves = solve + solve;
    let q_ops = count::ops(&quadratic)?;
    let roots = Ops::quadratic_roots();
    let newton = Ops::newton_step(n) + solve + count::ops(&residuals_fn)?;
    let ops = entries_ops + factor + solves + q_ops + roots + newton + newton;
    let breakdown = format!(
        "{} for the {} entries of A, b0, b1 and the final row (Symbolica-optimised), {} for the \
         LU of the {n}×{n} matrix and {} for the two solves giving x0 and x1, {} for the \
         quadratic coefficients, {} for the roots, and {} per root for the Newton step \
         (residuals of the linear rows and of the final row from the derived entries, one more \
         solve with the LU, the update)",
        entries_ops.total(),
        emitted.outputs,
        factor.total(),
        solves.total(),
        q_ops.total(),
        roots.total(),
        newton.total()
    );
    Ok((tokens, ops, breakdown))
}
