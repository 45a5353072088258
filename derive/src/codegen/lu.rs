//! The LU factorisation and solve of the exact-condition kernels as straight-line code for one
//! matrix size: every index a constant, so that the optimiser keeps the matrix in registers and
//! vectorises the lane type's arithmetic. (The same algorithm written with loops over a const
//! generic size is not unrolled inside a large kernel, and its indexed memory traffic costs more
//! than the arithmetic.) Equilibration of rows and columns, then Gaussian elimination with
//! partial pivoting by compare-and-swap down each column: a select per entry, no branch.
//! Likewise the pivoted solve of the least-squares kernels (`pivoted_solve_<n>_<m>`), whose
//! arithmetic is that of a textbook elimination.

use proc_macro2::{Ident, TokenStream};
use quote::quote;

use super::count::{self, Counts};
use super::evaluator::index;
use super::meta::ident;

pub fn factor_ident(n: usize) -> Ident {
    ident(&format!("lu_factor_{n}"))
}

pub fn solve_ident(n: usize) -> Ident {
    ident(&format!("lu_solve_{n}"))
}

/// `m[i][j]`
fn at(i: usize, j: usize) -> TokenStream {
    let (i, j) = (index(i), index(j));
    quote!(m[#i][#j])
}

/// `s` raised to each |entry| in turn, by a select (a NaN entry is passed over).
fn running_max(entries: impl Iterator<Item = TokenStream>) -> TokenStream {
    entries
        .map(|e| {
            quote! {
                let v = #e.abs();
                s = V::select(v.gt(s), v, s);
            }
        })
        .collect()
}

/// Row (`rows = true`) or column equilibration of line `i`.
fn equilibrate(n: usize, i: usize, rows: bool) -> TokenStream {
    let entry = |k: usize| if rows { at(i, k) } else { at(k, i) };
    let first = entry(0);
    let maxima = running_max((1..n).map(entry));
    let scaled: Vec<TokenStream> = (0..n).map(entry).collect();
    let il = index(i);
    let inv = if rows {
        quote!(row_inv)
    } else {
        quote!(col_inv)
    };
    quote! {
        let mut s = #first.abs();
        #maxima
        let nonzero = s.gt(zero);
        regular = regular & nonzero;
        #inv[#il] = one / V::select(nonzero, s, one);
        #( #scaled = #scaled * #inv[#il]; )*
    }
}

/// `lu_factor_<n>` and `lu_solve_<n>` for the support code's `Lu<V, n>`.
pub fn functions(n: usize) -> TokenStream {
    let (factor, solve) = (factor_function(n), solve_function(n));
    quote!(#factor #solve)
}

/// `lu_factor_<n>`.
fn factor_function(n: usize) -> TokenStream {
    let nl = index(n);
    let factor = factor_ident(n);
    let rows: Vec<TokenStream> = (0..n).map(|i| equilibrate(n, i, true)).collect();
    let columns: Vec<TokenStream> = (0..n).map(|j| equilibrate(n, j, false)).collect();
    let mut elimination = TokenStream::new();
    for k in 0..n {
        let kl = index(k);
        let pivot = at(k, k);
        for i in k + 1..n {
            let il = index(i);
            let below = at(i, k);
            let interchanges: Vec<TokenStream> = (k..n)
                .map(|j| {
                    let (upper, lower) = (at(k, j), at(i, j));
                    quote! {
                        let (upper, lower) = (#upper, #lower);
                        #upper = V::select(swap, lower, upper);
                        #lower = V::select(swap, upper, lower);
                    }
                })
                .collect();
            // Only columns k.. move: the multipliers left of k stay with their row
            // positions, which is the order the solve replays the interchanges in.
            elimination.extend(quote! {
                let swap = #below.abs().gt(#pivot.abs());
                swaps[#kl][#il] = swap;
                #(#interchanges)*
            });
        }
        elimination.extend(quote! {
            let usable = #pivot.abs().gt(V::splat(PIVOT_TOLERANCE));
            regular = regular & usable;
            let inv = one / V::select(usable, #pivot, one);
            #pivot = inv;
        });
        for i in k + 1..n {
            let below = at(i, k);
            let updates: Vec<TokenStream> = (k + 1..n)
                .map(|j| {
                    let (e, upper) = (at(i, j), at(k, j));
                    quote!(#e = #e - f * #upper;)
                })
                .collect();
            elimination.extend(quote! {
                let f = #below * inv;
                #below = f;
                #(#updates)*
            });
        }
    }

    let factor_doc = format!(
        " The LU of an equilibrated {n}×{n} matrix with partial pivoting, one per lane; a zero \
         row or column or a pivot below [`PIVOT_TOLERANCE`] clears `regular`, and the offending \
         scale is replaced by 1 so that every lane stays finite."
    );
    quote! {
        #[doc = #factor_doc]
        #[inline(always)]
        fn #factor<V: Lane>(a: [[V; #nl]; #nl]) -> Lu<V, #nl> {
            let zero = V::splat(0.0);
            let one = V::splat(1.0);
            let mut m = a;
            let mut regular = V::mask(true);
            let mut swaps = [[V::mask(false); #nl]; #nl];
            let mut row_inv = [one; #nl];
            let mut col_inv = [one; #nl];
            #(#rows)*
            #(#columns)*
            #elimination
            Lu { lu: m, swaps, row_inv, col_inv, regular }
        }
    }
}

/// `lu_solve_<n>`.
fn solve_function(n: usize) -> TokenStream {
    let nl = index(n);
    let factor = factor_ident(n);
    let solve = solve_ident(n);
    let y = |i: usize| {
        let i = index(i);
        quote!(y[#i])
    };
    let lu = |i: usize, j: usize| {
        let (i, j) = (index(i), index(j));
        quote!(lu.lu[#i][#j])
    };
    let mut substitution = TokenStream::new();
    for i in 0..n {
        let (yi, il) = (y(i), index(i));
        substitution.extend(quote!(#yi = b[#il] * lu.row_inv[#il];));
    }
    for k in 0..n {
        let (yk, kl) = (y(k), index(k));
        for i in k + 1..n {
            let (yi, il) = (y(i), index(i));
            substitution.extend(quote! {
                let (upper, lower) = (#yk, #yi);
                #yk = V::select(lu.swaps[#kl][#il], lower, upper);
                #yi = V::select(lu.swaps[#kl][#il], upper, lower);
            });
        }
        for i in k + 1..n {
            let (yi, l) = (y(i), lu(i, k));
            substitution.extend(quote!(#yi = #yi - #l * #yk;));
        }
    }
    for k in (0..n).rev() {
        let yk = y(k);
        let terms: Vec<TokenStream> = (k + 1..n)
            .map(|j| {
                let (u, yj) = (lu(k, j), y(j));
                quote!(- #u * #yj)
            })
            .collect();
        let inv = lu(k, k);
        substitution.extend(quote!(#yk = (#yk #(#terms)*) * #inv;));
    }
    for j in 0..n {
        let (yj, jl) = (y(j), index(j));
        substitution.extend(quote!(#yj = #yj * lu.col_inv[#jl];));
    }

    let solve_doc = format!(" x with A x = b for A factored by [`{factor}`].");
    quote! {
        #[doc = #solve_doc]
        #[inline(always)]
        fn #solve<V: Lane>(lu: &Lu<V, #nl>, b: &[V; #nl]) -> [V; #nl] {
            let mut y = [V::splat(0.0); #nl];
            #substitution
            y
        }
    }
}

/// Operations and decisions of `lu_factor_<n>`, counted on its text.
pub fn factor_counts(n: usize) -> Counts {
    count::of(&factor_function(n)).expect("the emitted LU parses")
}

/// Operations and decisions of `lu_solve_<n>`, counted on its text.
pub fn solve_counts(n: usize) -> Counts {
    count::of(&solve_function(n)).expect("the emitted LU solve parses")
}

pub fn pivoted_solve_ident(n: usize, m: usize) -> Ident {
    ident(&format!("pivoted_solve_{n}_{m}"))
}

/// The largest |entry| of line `i` (a row, or a column when `rows` is false) into `s`, as
/// `f64::max` from zero (a NaN entry is passed over), then its reciprocal into `#inv`; a zero
/// line clears `regular`.
fn pivoted_scale(n: usize, i: usize, rows: bool, inv: TokenStream) -> TokenStream {
    let entry = |k: usize| if rows { at_a(i, k) } else { at_a(k, i) };
    let maxima = running_max((0..n).map(entry));
    quote! {
        let mut s = zero;
        #maxima
        let nonzero = s.gt(zero);
        regular = regular & nonzero;
        #inv = one / V::select(nonzero, s, one);
    }
}

/// `a[i][j]`
fn at_a(i: usize, j: usize) -> TokenStream {
    let (i, j) = (index(i), index(j));
    quote!(a[#i][#j])
}

/// `b[i][j]`
fn at_b(i: usize, j: usize) -> TokenStream {
    let (i, j) = (index(i), index(j));
    quote!(b[#i][#j])
}

/// `pivoted_solve_<n>_<m>(a, b) -> regular`: A X = B in place (X overwrites B) for the
/// least-squares kernels, as straight-line code for one size. The arithmetic is the textbook
/// one these kernels have always had, operation for operation: row equilibration (of A and B),
/// column equilibration (of A), Gaussian elimination with partial pivoting (the first row of
/// largest |entry| becomes the pivot row, swapped in whole with the current one; each
/// multiplier a division by the pivot), back substitution dividing by the pivots, unscaling.
/// (The exact-condition kernels' `lu_factor_<n>` multiplies by inverted pivots and pivots by
/// compare-and-swap, which rounds differently.) Decisions are masks and selects, so that the
/// same text runs for one design, a block of designs and in forward mode; where `regular`
/// is cleared (a zero line, a pivot below [`PIVOT_TOLERANCE`]) the offending scale or pivot
/// is replaced by 1 and the lane computes on, finite where its inputs are.
pub fn pivoted_solve(n: usize, m: usize) -> TokenStream {
    let (nl, ml) = (index(n), index(m));
    let name = pivoted_solve_ident(n, m);
    let mut body = TokenStream::new();
    for i in 0..n {
        body.extend(pivoted_scale(n, i, true, quote!(let inv)));
        let scaled: Vec<TokenStream> = (0..n)
            .map(|j| at_a(i, j))
            .chain((0..m).map(|j| at_b(i, j)))
            .collect();
        body.extend(quote!(#( #scaled = #scaled * inv; )*));
    }
    for j in 0..n {
        let jl = index(j);
        body.extend(pivoted_scale(n, j, false, quote!(col_inv[#jl])));
        let scaled: Vec<TokenStream> = (0..n).map(|i| at_a(i, j)).collect();
        body.extend(quote!(#( #scaled = #scaled * col_inv[#jl]; )*));
    }
    for k in 0..n {
        let kl = index(k);
        let diagonal = at_a(k, k);
        // chosen[i]: row i holds the first largest |entry| below the pivot (strictly larger
        // than every row before it, and no later row strictly larger).
        let larger: Vec<TokenStream> = (k + 1..n)
            .map(|i| {
                let (e, c) = (at_a(i, k), ident(&format!("larger_{i}")));
                quote! {
                    let v = #e.abs();
                    let #c = v.gt(best);
                    best = V::select(#c, v, best);
                }
            })
            .collect();
        let mut step = quote! {
            let mut best = #diagonal.abs();
            #(#larger)*
            let usable = best.gt(V::splat(PIVOT_TOLERANCE));
            regular = regular & usable;
        };
        for i in k + 1..n {
            let chosen = ident(&format!("chosen_{i}"));
            let later: Vec<Ident> = (i + 1..n).map(|l| ident(&format!("larger_{l}"))).collect();
            let this = ident(&format!("larger_{i}"));
            let swaps: Vec<TokenStream> = (k..n)
                .map(|j| (at_a(k, j), at_a(i, j)))
                .chain((0..m).map(|j| (at_b(k, j), at_b(i, j))))
                .map(|(upper, lower)| {
                    quote! {
                        let (upper, lower) = (#upper, #lower);
                        #upper = V::select(#chosen, lower, upper);
                        #lower = V::select(#chosen, upper, lower);
                    }
                })
                .collect();
            step.extend(quote! {
                let #chosen = #this #(& !#later)*;
                #(#swaps)*
            });
        }
        step.extend(quote! {
            pivots[#kl] = V::select(usable, #diagonal, one);
        });
        for i in k + 1..n {
            let below = at_a(i, k);
            let updates: Vec<TokenStream> = (k + 1..n)
                .map(|j| (at_a(i, j), at_a(k, j)))
                .chain((0..m).map(|j| (at_b(i, j), at_b(k, j))))
                .map(|(e, upper)| quote!(#e = #e - f * #upper;))
                .collect();
            step.extend(quote! {
                let f = #below / pivots[#kl];
                #(#updates)*
            });
        }
        body.extend(quote!({ #step }));
    }
    for k in (0..n).rev() {
        let kl = index(k);
        for c in 0..m {
            let e = at_b(k, c);
            let terms: Vec<TokenStream> = (k + 1..n)
                .map(|j| {
                    let (u, x) = (at_a(k, j), at_b(j, c));
                    quote!(- #u * #x)
                })
                .collect();
            body.extend(quote!(#e = (#e #(#terms)*) / pivots[#kl];));
        }
    }
    for j in 0..n {
        let jl = index(j);
        let unscaled: Vec<TokenStream> = (0..m).map(|c| at_b(j, c)).collect();
        body.extend(quote!(#( #unscaled = #unscaled * col_inv[#jl]; )*));
    }
    let doc = format!(
        " A X = B in place for a {n}×{n} A and {m} right-hand sides, the pivoted elimination of \
         the least-squares kernels; false (per lane) where A is singular to working precision."
    );
    quote! {
        #[doc = #doc]
        #[inline(always)]
        fn #name<V: Lane>(a: &mut [[V; #nl]; #nl], b: &mut [[V; #ml]; #nl]) -> V::Mask {
            let zero = V::splat(0.0);
            let one = V::splat(1.0);
            let mut regular = V::mask(true);
            let mut col_inv = [one; #nl];
            let mut pivots = [one; #nl];
            #body
            regular
        }
    }
}

/// Operations of `pivoted_solve_<n>_<m>`, counted on its text.
pub fn pivoted_solve_ops(n: usize, m: usize) -> super::ops::Ops {
    count::ops(&pivoted_solve(n, m)).expect("the emitted pivoted solve parses")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::codegen::ops::{Decisions, Ops};

    /// The counts on the emitted text against the textbook count of the algorithm: a division
    /// per scale and per pivot, the scaling, (n − k − 1) multipliers and (n − k − 1)² updates
    /// at step k; the solve's row scaling, substitutions and column scaling; the running
    /// maxima, compare-and-swaps and pivot tests of the factor and the replayed interchanges.
    #[test]
    fn lu_counts_are_the_textbook_counts() {
        for n in 2..=6 {
            let mut factor = Ops {
                divisions: 3 * n,
                multiplications: 2 * n * n,
                ..Ops::default()
            };
            let mut decisions = Decisions {
                selects: 2 * n * n + n,
                comparisons: 2 * n * n + n,
            };
            for k in 0..n {
                let below = n - k - 1;
                factor.multiplications += below + below * below;
                factor.additions += below * below;
                decisions.comparisons += below;
                decisions.selects += 2 * below * (n - k);
            }
            assert_eq!(factor_counts(n).ops, factor, "n = {n}");
            assert_eq!(factor_counts(n).decisions, decisions, "n = {n}");
            let solve = Ops {
                multiplications: 3 * n + n * (n - 1),
                additions: n * (n - 1),
                ..Ops::default()
            };
            assert_eq!(solve_counts(n).ops, solve, "n = {n}");
            let replayed = Decisions {
                selects: n * (n - 1),
                comparisons: 0,
            };
            assert_eq!(solve_counts(n).decisions, replayed, "n = {n}");
        }
    }

    /// The pivoted solve's count against the textbook elimination: 2n scale divisions, the
    /// scaling of A and B, at step k (n − k − 1) multipliers by division and their updates of
    /// the rows below over the columns right of k and the m right-hand sides, the back
    /// substitution with a division per entry, the unscaling.
    #[test]
    fn pivoted_solve_count_is_the_textbook_count() {
        for (n, m) in [(2, 1), (3, 2), (4, 2), (5, 3)] {
            let mut ops = Ops {
                divisions: 2 * n,
                multiplications: n * (n + m) + n * n + n * m,
                ..Ops::default()
            };
            for k in 0..n {
                let below = n - k - 1;
                ops.divisions += below;
                ops.multiplications += below * (below + m);
                ops.additions += below * (below + m);
                ops.multiplications += m * below;
                ops.additions += m * below;
                ops.divisions += m;
            }
            assert_eq!(pivoted_solve_ops(n, m), ops, "n = {n}, m = {m}");
        }
    }
}
