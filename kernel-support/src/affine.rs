//! The lane-generic LU, roots and Newton step of the exact-condition kernels.

use crate::*;

/// An LU factorisation of an equilibrated N×N matrix, one per lane, kept so that the Newton
/// step can solve with the same matrix again. Computed and used by the straight-line
/// `lu_factor_<N>` and `lu_solve_<N>` emitted for each size in use.
pub struct Lu<V: Lane, const N: usize> {
    /// U on and above the diagonal (diagonal inverted), the multipliers of L below it.
    pub lu: [[V; N]; N],
    /// `swaps[k][i]`: rows k and i were interchanged while pivoting column k.
    pub swaps: [[V::Mask; N]; N],
    pub row_inv: [V; N],
    pub col_inv: [V; N],
    /// The matrix is regular to working precision.
    pub regular: V::Mask,
}

/// Real roots of a λ² + b λ + c = 0 by the cancellation-free formula
/// q = −(b + sign(b) √(b² − 4ac))/2, λ = c/q and q/a; `valid[r]` marks the roots that exist.
/// A vanishing a leaves the linear root c/q; b = 0 and b² = 4ac with a ≠ 0 the double root 0.
pub struct QuadraticRoots<V: Lane> {
    pub lambda: [V; 2],
    pub valid: [V::Mask; 2],
    pub complex: V::Mask,
    /// a = b = 0: no λ is determined.
    pub degenerate: V::Mask,
}

#[inline(always)]
pub(crate) fn quadratic_roots<V: Lane>(a: V, b: V, c: V) -> QuadraticRoots<V> {
    let zero = V::splat(0.0);
    let one = V::splat(1.0);
    let disc = b * b - V::splat(4.0) * a * c;
    let complex = disc.lt(zero);
    // √max(disc, 0): a complex lane computes on, harmlessly, and is flagged.
    let root = V::select(complex, zero, disc).sqrt();
    let q = V::splat(-0.5) * (b + root.copysign(b));
    let q_nonzero = q.ne(zero);
    let a_nonzero = a.ne(zero);
    let by_q = c / V::select(q_nonzero, q, one);
    let by_a = q / V::select(a_nonzero, a, one);
    QuadraticRoots {
        lambda: [V::select(q_nonzero, by_q, zero), by_a],
        valid: [
            !complex & (q_nonzero | a_nonzero),
            !complex & q_nonzero & a_nonzero & by_a.is_finite(),
        ],
        complex,
        degenerate: !complex & !q_nonzero & !a_nonzero,
    }
}

/// The affine kernels' output for one design (`f64`) or one block of designs.
pub struct AffineRoots<V: Lane, const N: usize> {
    /// λ of each root, ascending among the valid ones; 0 where not valid.
    pub lambda: [V; 2],
    /// Locations x at each root; 0 where not valid.
    pub x: [[V; N]; 2],
    pub valid: [V::Mask; 2],
    pub complex: V::Mask,
    /// Singular linear system, degenerate quadratic, or a non-finite result.
    pub singular: V::Mask,
}

/// Residuals of one root (x, λ) on the kernel's own equations, each evaluated directly from
/// the derived entries: the linear rows A x − b0 − λ b1, the final row F(x, λ), its gradient
/// in x and its coefficient of λ.
pub struct Residuals<V: Lane, const N: usize> {
    pub linear: [V; N],
    pub f: V,
    pub gradient: [V; N],
    pub d_lambda: V,
}

#[inline(always)]
pub(crate) fn dot<V: Lane, const N: usize>(a: &[V; N], b: &[V; N]) -> V {
    let mut s = a[0] * b[0];
    for j in 1..N {
        s = s + a[j] * b[j];
    }
    s
}

/// The closed-form roots: every real root λ of the final quadratic qa λ² + qb λ + qc (from
/// x = x0 + λ x1) and its locations, before refinement.
pub struct ClosedFormRoots<V: Lane, const N: usize> {
    pub q: QuadraticRoots<V>,
    pub x: [[V; N]; 2],
}

#[inline(always)]
pub fn closed_form_roots<V: Lane, const N: usize>(
    x0: &[V; N],
    x1: &[V; N],
    quadratic: [V; 3],
) -> ClosedFormRoots<V, N> {
    let q = quadratic_roots(quadratic[0], quadratic[1], quadratic[2]);
    let mut x = [[V::splat(0.0); N]; 2];
    for r in 0..2 {
        for j in 0..N {
            x[r][j] = x0[j] + q.lambda[r] * x1[j];
        }
    }
    ClosedFormRoots { q, x }
}

/// One Newton step per root on the full system in (x, λ), from the residuals of the kernel's
/// own equations at the closed-form roots and A⁻¹ times their linear rows (`corrections`);
/// then the roots in ascending order, and the flags.
///
/// Why the step: x0 and λ x1 can be 10⁴ times larger than x and cancel, and the quadratic's
/// coefficients are sums of terms far larger than F itself, so the closed-form root carries a
/// relative error of ~10⁻¹³ in λ that becomes ~10⁻⁹ in x. The residuals come from the derived
/// entries (no expanded coefficients) and the step reuses the LU of A (bordered form:
/// δx = −A⁻¹r + x1 δλ, (∇F·x1 + d) δλ = ∇F·A⁻¹r − F), which brings the residuals to rounding
/// level. A step is kept only where it is finite and stays within half the distance to the
/// other root (near a double root Newton may jump).
#[inline(always)]
pub fn refine_roots<V: Lane, const N: usize>(
    lu: &Lu<V, N>,
    x1: &[V; N],
    start: ClosedFormRoots<V, N>,
    residuals: [Residuals<V, N>; 2],
    corrections: [[V; N]; 2],
) -> AffineRoots<V, N> {
    let zero = V::splat(0.0);
    let q = start.q;
    let both = q.valid[0] & q.valid[1];
    let half_gap = V::splat(0.5) * (q.lambda[1] - q.lambda[0]).abs();
    let mut lambda = q.lambda;
    let mut x = start.x;
    for r in 0..2 {
        let e = &residuals[r];
        let y = &corrections[r];
        let step = (dot(&e.gradient, y) - e.f) / (dot(&e.gradient, x1) + e.d_lambda);
        let keep = step.is_finite() & (!both | step.abs().lt(half_gap));
        lambda[r] = V::select(keep, lambda[r] + step, lambda[r]);
        for j in 0..N {
            x[r][j] = V::select(keep, x[r][j] - y[j] + x1[j] * step, x[r][j]);
        }
    }
    let swap = both & lambda[1].lt(lambda[0]);
    let (low, high) = (lambda[0], lambda[1]);
    lambda = [V::select(swap, high, low), V::select(swap, low, high)];
    for j in 0..N {
        let (low, high) = (x[0][j], x[1][j]);
        x[0][j] = V::select(swap, high, low);
        x[1][j] = V::select(swap, low, high);
    }
    let mut finite = lu.regular & !q.degenerate;
    for r in 0..2 {
        let mut root_finite = lambda[r].is_finite();
        for j in 0..N {
            root_finite = root_finite & x[r][j].is_finite();
        }
        finite = finite & (!q.valid[r] | root_finite);
    }
    let singular = !finite;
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
        singular,
    }
}

impl<const N: usize> AffineRoots<f64, N> {
    pub fn to_solution(&self) -> Solution {
        const {
            assert!(
                N <= MAX_SOLVED,
                "a kernel solves more locations than MAX_SOLVED"
            )
        };
        let mut s = Solution::empty(N);
        if self.singular {
            s.singular = true;
            return s;
        }
        s.complex_roots = self.complex;
        // A second root exists only with a first, so valid roots fill the slots in order.
        for r in 0..2 {
            if self.valid[r] {
                s.lambda_rad2_per_s2[r] = self.lambda[r];
                for (slot, v) in s.positions_m[r].iter_mut().zip(&self.x[r]) {
                    *slot = *v;
                }
                s.n_roots += 1;
            }
        }
        s
    }
}
