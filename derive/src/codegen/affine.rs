//! Kernels for the closed-form selections of [`crate::closed_form`]: entries of A, b0, b1 and
//! of the final quadratic row as optimised straight-line code, an LU of A solving for x0 and
//! x1, the quadratic in λ for x = x0 + λ x1, then one Newton step per root on the full system.
//! The body is generic over the support code's `Lane` type, so that one text serves the scalar
//! kernel (`f64`) and the batched one (a block of designs).

use proc_macro2::TokenStream;
use quote::quote;

use super::evaluator::{Numbers, emit_in, index};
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
) -> (Vec<TokenStream>, Ops) {
    let mut ops = Ops::default();
    let rows = a
        .iter()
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
            ops += sum.ops;
            sum.tokens()
        })
        .collect();
    (rows, ops)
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
    let a: Vec<Vec<Option<usize>>> = plan
        .matrix
        .iter()
        .map(|row| row.iter().map(|e| out.push(e)).collect())
        .collect();
    let b0: Vec<Option<usize>> = plan.rhs_constant.iter().map(|e| out.push(e)).collect();
    let b1: Vec<Option<usize>> = plan.rhs_lambda.iter().map(|e| out.push(e)).collect();
    let fin = push_final_row(&mut out, &plan.final_row);

    let params = check_symbols(out.exprs(), inputs)?;
    let emitted = emit_in(out.exprs(), &params, numbers)?;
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
    let (quadratic, q_ops) = fin.quadratic_coefficients(numbers);
    let (linear, linear_ops) = linear_residuals(&a, &b0, &b1);
    let (f, gradient, d_lambda, f_ops) = fin.value_and_gradient(n);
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

    let tokens = quote! {
        /// The entries of A, b0, b1 and of the final row from the inputs.
        #[inline(always)]
        fn #entries<V: Lane>(p: &[V; #np]) -> [V; #no] {
            #statements
            o
        }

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
    let factor = lu::factor_ops(n);
    let solves = lu::solve_ops(n) + lu::solve_ops(n);
    let roots = Ops::quadratic_roots();
    let newton = Ops::newton_step(n) + lu::solve_ops(n) + linear_ops + f_ops;
    let ops = emitted.ops + factor + solves + q_ops + roots + newton + newton;
    let breakdown = format!(
        "{} for the {} entries of A, b0, b1 and the final row (Symbolica-optimised), {} for the \
         LU of the {n}×{n} matrix and {} for the two solves giving x0 and x1, {} for the \
         quadratic coefficients, {} for the roots, and {} per root for the Newton step \
         (residuals of the linear rows and of the final row from the derived entries, one more \
         solve with the LU, the update)",
        emitted.ops.total(),
        emitted.outputs,
        factor.total(),
        solves.total(),
        q_ops.total(),
        roots.total(),
        newton.total()
    );
    Ok((tokens, ops, breakdown))
}
