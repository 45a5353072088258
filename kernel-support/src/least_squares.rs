//! The least-squares kernels' normal equations (Gram matrix) and roots (Example III).

use crate::*;

/// D D^T for a fixed-size R×C matrix. Entry (j, i) is entry (i, j): the same products (a
/// product does not depend on the order of its factors) summed in the same order.
#[inline(always)]
pub fn gram<V: Lane, const R: usize, const C: usize>(d: &[[V; C]; R]) -> [[V; R]; R] {
    let mut g = [[V::splat(0.0); R]; R];
    for i in 0..R {
        for j in i..R {
            let mut s = d[i][0] * d[j][0];
            for k in 1..C {
                s = s + d[i][k] * d[j][k];
            }
            g[i][j] = s;
            g[j][i] = s;
        }
    }
    g
}

/// A least-squares kernel's entries `o` and the minimum-norm locations x0 + λ x1 of its normal
/// equations at λ, for one design or a block; where `regular` does not hold a solve was
/// singular and the rest is not meaningful.
pub struct MinimumNorm<V: Lane, const O: usize, const N: usize> {
    pub o: [V; O],
    pub x0: [V; N],
    pub x1: [V; N],
    pub regular: V::Mask,
}

/// The least-squares kernels' roots: every real root λ of qa λ² + qb λ + qc = 0 (ascending)
/// with its locations x0 + λ x1, as the exact-condition kernels' [`AffineRoots`] and with the
/// flags of [`Solution`]: singular where a solve was (`regular` false), the quadratic
/// degenerates or a reported value is not finite; complex where the quadratic has no real root.
#[inline(always)]
pub fn least_squares_roots<V: Lane, const N: usize>(
    regular: V::Mask,
    quadratic: [V; 3],
    x0: &[V; N],
    x1: &[V; N],
) -> AffineRoots<V, N> {
    let zero = V::splat(0.0);
    let q = quadratic_roots(quadratic[0], quadratic[1], quadratic[2]);
    // A second root exists only with a first, so valid roots fill the slots in order.
    let swap = q.valid[1] & q.lambda[1].lt(q.lambda[0]);
    let mut lambda = [
        V::select(swap, q.lambda[1], q.lambda[0]),
        V::select(swap, q.lambda[0], q.lambda[1]),
    ];
    let mut x = [[zero; N]; 2];
    let mut finite = regular & !q.degenerate;
    for r in 0..2 {
        let mut root_finite = lambda[r].is_finite();
        for j in 0..N {
            x[r][j] = x0[j] + lambda[r] * x1[j];
            root_finite = root_finite & x[r][j].is_finite();
        }
        finite = finite & (!q.valid[r] | root_finite);
    }
    let mut valid = [V::mask(false); 2];
    for r in 0..2 {
        valid[r] = q.valid[r] & finite;
        lambda[r] = V::select(valid[r], lambda[r], zero);
        for j in 0..N {
            x[r][j] = V::select(valid[r], x[r][j], zero);
        }
    }
    AffineRoots {
        lambda,
        x,
        valid,
        complex: q.complex & finite,
        singular: !finite,
    }
}
