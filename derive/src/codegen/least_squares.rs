//! The kernel of a least-squares selection (Example III): the reduced 4×4 normal equations
//! L^T L p = −L^T c(λ) for p = (P2, P3, P5, P6), the minimum-norm locations in γ scaling that
//! realise p, D_γ γ = p − p_fixed with D_γ = D S, then (17d) as a quadratic in λ.

use proc_macro2::TokenStream;
use quote::quote;
use symbolica::prelude::*;

use super::count;
use super::evaluator::{Numbers, emit_outputs, index};
use super::final_row::push_final_row;
use super::lu;
use super::meta::{Input, ident};
use super::ops::Ops;
use super::terms::{Outputs, check_symbols, value, value_in};
use crate::least_squares::LeastSquares;
use crate::symbols::{scale_name, var};

fn lit_rows(slots: &[Vec<Option<usize>>]) -> Vec<TokenStream> {
    slots
        .iter()
        .map(|row| {
            let v: Vec<TokenStream> = row.iter().map(|s| value_in(*s, LANES)).collect();
            quote!([#(#v),*])
        })
        .collect()
}

/// The entries and the minimum-norm solve are generic over the support code's `Lane` type, so
/// that the kernel (`f64`), its batched variant (a block of designs) and its linearisation
/// (forward mode) run the same code.
const LANES: Numbers = Numbers::Lanes;

/// The tokens of a least-squares kernel with its operation count, their breakdown by stage and
/// the size (n, right-hand sides) of its pivoted solves.
pub struct Core {
    pub tokens: TokenStream,
    pub ops: Ops,
    pub breakdown: String,
    pub solve: (usize, usize),
}

/// `<name>_affine<V>(p)` (the entries and x0, x1 of the minimum-norm locations x0 + λ x1),
/// `<name>_lanes<V>(p)` (the kernel for one design or a block of designs, as the exact-condition
/// kernels' `_lanes`), `<name>_core(p) -> Solution`, `<name>_final_row` ((17d) at a point) and
/// the linearisation entry point.
pub fn core(name: &str, ls: &LeastSquares, inputs: &[Input]) -> Result<Core, String> {
    let n = ls.solved.len();
    let m = ls.l[0].len();
    let mut out = Outputs::default();
    // G = L^T L and h = −L^T c(λ).
    let g: Vec<Vec<Option<usize>>> = (0..m)
        .map(|i| {
            out.comment(format!(
                "L^T L p = −L^T (c0 + λ c1), the reduced normal equations: row {} of L^T L",
                i + 1
            ));
            (0..m)
                .map(|j| {
                    let e =
                        ls.l.iter()
                            .fold(Atom::num(0), |acc, row| acc + &row[i] * &row[j]);
                    out.push(&e, format!("g{i}_{j}"))
                })
                .collect()
        })
        .collect();
    let h = |c: &[Atom], out: &mut Outputs, name: &str| -> Vec<Option<usize>> {
        out.comment(format!("{name} = −L^T {}", name.replace('h', "c")));
        (0..m)
            .map(|i| {
                let e =
                    ls.l.iter()
                        .zip(c)
                        .fold(Atom::num(0), |acc, (row, ck)| acc - &row[i] * ck);
                out.push(&e, format!("{name}_{i}"))
            })
            .collect()
    };
    let h0 = h(&ls.c0, &mut out, "h0");
    let h1 = h(&ls.c1, &mut out, "h1");
    // D_γ = D S and p at x = 0.
    let scales: Vec<Atom> = ls.solved.iter().map(|s| var(&scale_name(s))).collect();
    let dg: Vec<Vec<Option<usize>>> =
        ls.d.iter()
            .enumerate()
            .map(|(i, row)| {
                out.comment(format!("D_γ = D S, row {}", i + 1));
                row.iter()
                    .zip(&scales)
                    .enumerate()
                    .map(|(j, (e, s))| out.push(&(e * s), format!("dg{i}_{j}")))
                    .collect()
            })
            .collect();
    let x: Vec<Atom> = ls.solved.iter().map(|s| var(s)).collect();
    out.comment("p_fixed: (P2, P3, P5, P6) at x = 0");
    let p_fixed: Vec<Option<usize>> =
        ls.p.iter()
            .enumerate()
            .map(|(i, e)| {
                let z = x.iter().fold(e.clone(), |acc, v| {
                    acc.replace(v.clone()).with(Atom::num(0))
                });
                out.push(&z, format!("p_fixed{i}"))
            })
            .collect();
    let fin = push_final_row(&mut out, &ls.final_row);

    let params = check_symbols(out.exprs(), inputs)?;
    let emitted = emit_outputs(&out, &params, LANES)?;
    let statements = &emitted.statements;
    let g_rows = lit_rows(&g);
    let h_rows: Vec<TokenStream> = h0
        .iter()
        .zip(&h1)
        .map(|(a, b)| {
            let (a, b) = (value_in(*a, LANES), value_in(*b, LANES));
            quote!([#a, #b])
        })
        .collect();
    let dg_rows = lit_rows(&dg);
    let w_rows: Vec<TokenStream> = (0..m)
        .map(|i| {
            let il = index(i);
            let pf = value_in(p_fixed[i], LANES);
            quote!([h[#il][0] - #pf, h[#il][1]])
        })
        .collect();
    let scale_index = |j: usize| -> Result<TokenStream, String> {
        let name = scale_name(&ls.solved[j]);
        let k = inputs
            .iter()
            .position(|i| i.name == name)
            .ok_or(format!("missing input {name}"))?;
        let k = index(k);
        Ok(quote!(p[#k]))
    };
    let mut x0 = Vec::new();
    let mut x1 = Vec::new();
    for j in 0..n {
        let s = scale_index(j)?;
        let jl = index(j);
        let rows: Vec<_> = (0..m).map(index).collect();
        x0.push(quote!(#s * (#(dg[#rows][#jl] * w[#rows][0])+*)));
        x1.push(quote!(#s * (#(dg[#rows][#jl] * w[#rows][1])+*)));
    }
    let n_lit = index(n);
    let np = index(inputs.len());
    let no = index(emitted.outputs);
    let quadratic = fin.quadratic_coefficients(LANES);
    let (f, _, _) = fin.value_and_gradient(n);
    let affine = ident(&format!("{name}_affine"));
    let lanes = ident(&format!("{name}_lanes"));
    let scalar = ident(&format!("{name}_core"));
    let final_row = ident(&format!("{name}_final_row"));
    let jacobian = ident(&super::sensitivity::jacobian_name(name));
    let solve = lu::pivoted_solve_ident(m, 2);
    let system = ident(&format!("{name}_system"));
    let minimum_norm = ident(&format!("{name}_minimum_norm"));
    let roots = ident(&format!("{name}_roots"));
    let block_lanes = ident(&format!("{name}_block_lanes"));
    let ml = index(m);
    let system_fn = quote! {
        /// The entries and the reduced normal equations L^T L p = −L^T (c0 + λ c1): the matrix
        /// and the two right-hand sides.
        #[inline(always)]
        fn #system<V: Lane>(p: &[V; #np]) -> ([V; #no], [[V; #ml]; #ml], [[V; 2]; #ml]) {
            #statements
            let g = [#(#g_rows),*];
            let h = [#(#h_rows),*];
            (o, g, h)
        }
    };
    let minimum_norm_fn = quote! {
        /// The minimum-norm locations x0 + λ x1 from the entries and the solution `h` of the
        /// reduced normal equations (`reduced`: that solve was regular).
        #[inline(always)]
        fn #minimum_norm<V: Lane>(
            p: &[V; #np],
            o: [V; #no],
            h: [[V; 2]; #ml],
            reduced: V::Mask,
        ) -> MinimumNorm<V, #no, #n_lit> {
            let dg = [#(#dg_rows),*];
            let mut m = gram(&dg);
            let mut w = [#(#w_rows),*];
            let minimum_norm = #solve(&mut m, &mut w);
            MinimumNorm {
                o,
                x0: [#(#x0),*],
                x1: [#(#x1),*],
                regular: reduced & minimum_norm,
            }
        }
    };
    let tokens = quote! {
        #system_fn

        #minimum_norm_fn

        /// The entries and the minimum-norm locations x0 + λ x1 of the normal equations at λ.
        #[inline(always)]
        fn #affine<V: Lane>(p: &[V; #np]) -> MinimumNorm<V, #no, #n_lit> {
            let (o, mut g, mut h) = #system(p);
            let reduced = #solve(&mut g, &mut h);
            #minimum_norm(p, o, h, reduced)
        }

        /// (17d) along the minimum-norm locations: its real roots.
        #[inline(always)]
        fn #roots<V: Lane>(minimum_norm: MinimumNorm<V, #no, #n_lit>) -> AffineRoots<V, #n_lit> {
            let MinimumNorm { o, x0, x1, regular } = minimum_norm;
            #quadratic
            least_squares_roots(regular, [qa, qb, qc], &x0, &x1)
        }

        /// The kernel for one design (`V = f64`) or a block of designs (`V = F64x2` …).
        #[inline(always)]
        fn #lanes<V: Lane>(p: &[V; #np]) -> AffineRoots<V, #n_lit> {
            #roots(#affine(p))
        }

        /// The kernel on a block, taking the previous block's solution of the reduced normal
        /// equations where this block's system has its bits (the same operations on the same
        /// values: bitwise the same result).
        #[inline(always)]
        fn #block_lanes<B: Block>(
            p: &[B; #np],
            memo: &mut Option<ReducedSolve<B, #ml>>,
        ) -> AffineRoots<B, #n_lit> {
            let (o, g, h) = #system(p);
            let solved = match memo.take() {
                Some(previous) if previous.solves(&g, &h) => previous,
                _ => {
                    let (mut matrix, mut solution) = (g, h);
                    let regular = #solve(&mut matrix, &mut solution);
                    ReducedSolve { g, h, solution, regular }
                }
            };
            let (solution, regular) = (solved.solution, solved.regular);
            *memo = Some(solved);
            #roots(#minimum_norm(p, o, solution, regular))
        }

        fn #scalar(p: &[f64; #np]) -> Solution {
            #lanes::<f64>(p).to_solution()
        }

        /// (17d) at (x, λ), from the entries `o`.
        #[inline(always)]
        fn #final_row<V: Lane>(o: &[V; #no], x: &[V; #n_lit], l: V) -> V {
            #f
        }

        fn #jacobian(
            inputs: &[f64],
            solved: &[f64],
            lambda: f64,
        ) -> Result<EquationJacobian, JacobianError> {
            least_squares_jacobian(inputs, solved, lambda, #affine::<Dual>, #final_row::<Dual>)
        }
    };
    // Counted on the emitted text, but for the support code's Gram matrix and roots.
    let entries_ops = count::ops(&system_fn)?;
    let reduced = lu::pivoted_solve_ops(m, 2);
    let min_norm = Ops::gram(m, n) + count::ops(&minimum_norm_fn)? + reduced;
    let q_ops = count::ops(&quadratic)?;
    let roots = Ops::quadratic_and_locations(n);
    let ops = entries_ops + reduced + min_norm + q_ops + roots;
    let breakdown = format!(
        "{} for the {} entries of L^T L, −L^T c, D_γ, p_fixed and (17d) (Symbolica-optimised), {} \
         for the reduced {m}×{m} normal equations, {} for the minimum-norm locations (Gram matrix \
         and a {m}×{m} solve), {} for the quadratic coefficients, {} for the roots and locations",
        entries_ops.total(),
        emitted.outputs,
        reduced.total(),
        min_norm.total(),
        q_ops.total(),
        roots.total()
    );
    Ok(Core {
        tokens,
        ops,
        breakdown,
        solve: (m, 2),
    })
}

/// The body of `<name>_null_space`: with the pivot columns of the symbolic reduced echelon
/// form of D, each basis vector sets one free location to 1 and solves D_pivot y = −D_free for
/// the pivot locations (a fixed-size solve, which is better conditioned than evaluating the
/// symbolic rational entries). Also the size of its pivoted solve.
pub fn null_space(
    ls: &LeastSquares,
    inputs: &[Input],
) -> Result<(TokenStream, Ops, (usize, usize)), String> {
    let n = ls.solved.len();
    let free: Vec<usize> = ls
        .null_basis
        .iter()
        .map(|v| {
            v.iter()
                .position(|e| e.is_one())
                .ok_or("basis vector without a free unit")
        })
        .collect::<Result<_, _>>()?;
    let pivots: Vec<usize> = (0..n).filter(|j| !free.contains(j)).collect();
    if pivots.len() != ls.d.len() {
        return Err("pivot columns do not match the rank".into());
    }
    let mut out = Outputs::default();
    let d: Vec<Vec<Option<usize>>> =
        ls.d.iter()
            .enumerate()
            .map(|(i, row)| {
                out.comment(format!("D, row {}", i + 1));
                row.iter()
                    .enumerate()
                    .map(|(j, e)| out.push(e, format!("d{i}_{j}")))
                    .collect()
            })
            .collect();
    let params = check_symbols(out.exprs(), inputs)?;
    let emitted = emit_outputs(&out, &params, Numbers::F64)?;
    let statements = &emitted.statements;
    let a_rows: Vec<TokenStream> = d
        .iter()
        .map(|row| {
            let v: Vec<TokenStream> = pivots.iter().map(|&j| value(row[j])).collect();
            quote!([#(#v),*])
        })
        .collect();
    let b_rows: Vec<TokenStream> = d
        .iter()
        .map(|row| {
            let v: Vec<TokenStream> = free
                .iter()
                .map(|&j| {
                    let e = value(row[j]);
                    quote!(-(#e))
                })
                .collect();
            quote!([#(#v),*])
        })
        .collect();
    let mut assigns = TokenStream::new();
    for (k, &f) in free.iter().enumerate() {
        let (kl, fl) = (index(k), index(f));
        assigns.extend(quote!(basis[#kl][#fl] = 1.0;));
        for (r, &pj) in pivots.iter().enumerate() {
            let (rl, pl) = (index(r), index(pj));
            assigns.extend(quote!(basis[#kl][#pl] = b[#rl][#kl];));
        }
    }
    let size = (pivots.len(), free.len());
    let solve = lu::pivoted_solve_ident(size.0, size.1);
    let tokens = quote! {
        #statements
        *basis = [[0.0; MAX_SOLVED]; MAX_NULLITY];
        let mut a = [#(#a_rows),*];
        let mut b = [#(#b_rows),*];
        if !#solve(&mut a, &mut b) {
            return Ok(false);
        }
        #assigns
        Ok(true)
    };
    let ops = count::ops(&tokens)? + lu::pivoted_solve_ops(size.0, size.1);
    Ok((tokens, ops, size))
}
