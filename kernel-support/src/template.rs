//! The elimination-template kernels' support: tables, fill, pivoting, the action matrix's
//! real eigenpairs, Newton steps and the batched driver.

use crate::*;

/// Capacity of [`TemplateSolution`]: unknowns (solved names, then λ).
pub const MAX_TEMPLATE_UNKNOWNS: usize = 8;

/// Capacity of [`TemplateSolution`]: real roots.
pub const MAX_TEMPLATE_ROOTS: usize = 8;

/// What a template unknown measures, for the non-dimensionalisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnknownKind {
    /// A location in metres: scaled by the largest fixed location.
    Length,
    /// λ in rad²/s²: scaled by k L² / I from the largest stiffness and inertia inputs.
    Lambda,
    /// A principal stiffness in N/m: scaled by the largest stiffness input.
    Stiffness,
}

/// A monomial of the template read in the quotient basis: a basis entry, or a reducible
/// monomial expressed in the basis by the elimination.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reduced {
    Basis(usize),
    Reducible(usize),
}

/// The static tables of one elimination template (built at gen time over Z_p).
#[derive(Debug)]
pub struct TemplateTables {
    pub unknowns: &'static [UnknownKind],
    pub n_equations: usize,
    pub n_rows: usize,
    pub n_cols: usize,
    /// Excessive + reducible columns (each a pivot of the elimination), then the basis.
    pub n_elim: usize,
    pub n_reducible: usize,
    /// (row, column, coefficient index): the scatter of the coefficients into the template.
    pub fill: &'static [(u16, u16, u16)],
    /// The elimination in the two pivot orders fixed at gen time (straight-line code), tried
    /// in turn: the reducible monomials in the basis (`n_reducible × n_basis`, row-major) and
    /// the smallest pivot ratio, or `Err` with it when a pivot is below [`FIXED_PIVOT_RATIO`] of
    /// its column or below the rank tolerance (then the next order, or the pivoted path, decides).
    pub eliminate: [TemplateElimination; 2],
    /// The coefficients in the non-dimensional unknowns (raw coefficients, the unknowns'
    /// scales), each equation normalised by its largest; `None` if an equation's terms vanish.
    pub scaled:
        fn(&[f64], &[f64; MAX_TEMPLATE_UNKNOWNS]) -> Option<[f64; MAX_TEMPLATE_COEFFICIENTS]>,
    /// Residuals and Jacobian (row-major) of the (scaled) equations at `u`.
    pub residuals: TemplateResiduals,
    /// Largest residual of the (scaled) equations at `u`, each relative to the sum of its terms.
    pub relative_residual:
        fn(&[f64; MAX_TEMPLATE_COEFFICIENTS], &[f64; MAX_TEMPLATE_UNKNOWNS]) -> f64,
    /// Action unknown k times basis monomial j at `k * basis + j`: the multiplication matrices.
    pub multiplication: &'static [Reduced],
    /// Every unknown of the template as one of its monomials.
    pub readout: &'static [Reduced],
    /// The unknowns solved from the linear equations before the template, if any: the template
    /// is then on the reduced equations, in the kept unknowns.
    pub reduction: Option<TemplateReduction>,
    /// The reduced equations as two conics after λ, when their structure allows it: the fast
    /// path that replaces the template's elimination and eigen step by a quartic.
    pub conics: Option<TemplateConics>,
    /// Inputs that are fixed locations / stiffness entries / inertia entries (for the scales).
    pub length_inputs: &'static [u16],
    pub stiffness_inputs: &'static [u16],
    pub inertia_inputs: &'static [u16],
}

/// The unknowns of a template kernel solved from its equations that are linear in every
/// unknown: affine functions of the kept ones, substituted into the other equations, whose
/// expansion in the kept unknowns is the template's system.
#[derive(Debug)]
pub struct TemplateReduction {
    /// The template's unknowns (indices into [`TemplateTables::unknowns`]), in its order.
    pub kept: &'static [u8],
    /// The unknowns solved from the linear equations, in the order of their affine forms.
    pub eliminated: &'static [u8],
    /// The linear equations' coefficients as (row, column, coefficient index): row i the i-th
    /// linear equation, columns the eliminated unknowns, the constant, the kept unknowns.
    pub linear_fill: &'static [(u8, u8, u16)],
    /// The template's coefficients from the equations' and the affine forms, each reduced
    /// equation normalised by its largest; `None` if one vanishes.
    pub reduce: fn(
        &[f64; MAX_TEMPLATE_COEFFICIENTS],
        &AffineForms,
    ) -> Option<[f64; MAX_TEMPLATE_COEFFICIENTS]>,
}

/// Coefficient slots of a conic kernel's row: 1, x, y, λ, x², x y, y².
pub const CONIC_SLOTS: usize = 7;

/// The three reduced equations of a conic kernel, one row of [`CONIC_SLOTS`] each.
pub type ConicRows<V> = [[V; CONIC_SLOTS]; 3];

/// A template kernel whose three reduced equations are a λ + q(x, y) = 0 (a a number, q of
/// degree ≤ 2 in two locations x, y; generated/DERIVATION.md §7a): the row with the largest |a|
/// gives λ, the other two with λ eliminated are two conics, and their resultant in y is a
/// quartic in x.
#[derive(Debug)]
pub struct TemplateConics {
    /// The rows from the template's coefficients.
    pub rows: fn(&[f64; MAX_TEMPLATE_COEFFICIENTS]) -> ConicRows<f64>,
    /// Positions of x, y and λ among the kept unknowns.
    pub x: usize,
    pub y: usize,
    pub w: usize,
}

/// Why a conic kernel's design left the quartic for the template (which then answers it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConicFallback {
    /// No row has a λ coefficient above the rank tolerance, or a conic vanishes.
    NoLambdaRow,
    /// The quartic's leading coefficient is (nearly) zero: a solution at infinity in x.
    LeadingCoefficient,
    /// Two real roots of the quartic are close (a near-double root, or a complex pair of small
    /// imaginary part): the eigen step of the template tells them apart.
    CloseRoots,
    /// The linear coefficient E(x) of y vanishes at a root: two solutions share that x.
    SharedX,
    /// A root failed the polish or the residual check, or two polished to the same solution.
    RootRejected,
}

/// Which path a template kernel's design took.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConicPath {
    /// The kernel has no conic form, or the pivoted elimination was asked for.
    NotApplicable,
    /// The quartic answered.
    Solved,
    /// The template answered, for this reason.
    Fallback(ConicFallback),
}

/// Per eliminated unknown, its affine form in the kept unknowns: the constant at 0, kept unknown
/// j at 1 + j.
pub type AffineForms = [[f64; MAX_TEMPLATE_UNKNOWNS]; MAX_TEMPLATE_UNKNOWNS];

/// The affine forms of the eliminated unknowns from the (scaled) linear equations, by LU with
/// partial pivoting of their eliminated columns; `None` if a pivot is below the rank tolerance
/// of the rows' largest entry (a design these rows do not determine: the numeric solver decides).
pub(crate) fn affine_forms(
    r: &TemplateReduction,
    c: &[f64; MAX_TEMPLATE_COEFFICIENTS],
    forms: &mut AffineForms,
) -> bool {
    // The shipped sizes as constants, so that the loops unroll.
    match (r.eliminated.len(), r.kept.len()) {
        (3, 3) => affine_forms_in(r, c, 3, 3, forms),
        (2, 3) => affine_forms_in(r, c, 2, 3, forms),
        (e, nk) => affine_forms_in(r, c, e, nk, forms),
    }
}

/// [`affine_forms`] for `e` eliminated and `nk` kept unknowns, into the first `e` rows of `a`.
#[inline(always)]
pub(crate) fn affine_forms_in(
    r: &TemplateReduction,
    c: &[f64; MAX_TEMPLATE_COEFFICIENTS],
    e: usize,
    nk: usize,
    a: &mut AffineForms,
) -> bool {
    const N: usize = MAX_TEMPLATE_UNKNOWNS;
    // Row i: [A_E | b | A_K] of linear equation i.
    let mut m = [[0.0_f64; 2 * N]; N];
    let mut largest = 0.0_f64;
    for &(i, col, k) in r.linear_fill {
        let v = c[usize::from(k)];
        m[usize::from(i)][usize::from(col)] = v;
        largest = largest.max(v.abs());
    }
    let width = e + 1 + nk;
    for k in 0..e {
        let best = (k..e).fold(k, |b, i| if m[i][k].abs() > m[b][k].abs() { i } else { b });
        if !(m[best][k].abs() > TEMPLATE_PIVOT_TOLERANCE * largest) {
            return false;
        }
        m.swap(k, best);
        let pivot = m[k];
        for (i, row) in m.iter_mut().enumerate().take(e) {
            if i != k && row[k] != 0.0 {
                let factor = row[k] / pivot[k];
                for col in k..width {
                    row[col] -= factor * pivot[col];
                }
            }
        }
    }
    // x_E = −(b + A_K x_K) / diag after the Gauss–Jordan sweep.
    for (k, form) in a.iter_mut().enumerate().take(e) {
        for (x, v) in form.iter_mut().zip(&m[k][e..width]) {
            *x = -v / m[k][k];
        }
    }
    true
}

/// A template's elimination in one fixed pivot order: (the template's coefficients, the
/// reducible monomials in the basis) → the smallest pivot ratio, `Err` if too small.
pub type TemplateElimination =
    fn(&[f64; MAX_TEMPLATE_COEFFICIENTS], &mut [f64; MAX_TEMPLATE_REDUCED]) -> Result<f64, f64>;

/// A template's equations at `u` (scaled coefficients, non-dimensional unknowns): the residuals
/// and the Jacobian (row-major).
pub type TemplateResiduals = fn(
    &[f64; MAX_TEMPLATE_COEFFICIENTS],
    &[f64; MAX_TEMPLATE_UNKNOWNS],
) -> ([f64; MAX_TEMPLATE_EQUATIONS], TemplateJacobian);

/// The Jacobian of a template's equations, row-major.
pub type TemplateJacobian = [[f64; MAX_TEMPLATE_UNKNOWNS]; MAX_TEMPLATE_EQUATIONS];

/// Every real solution of a template kernel.
///
/// Never NaN: roots that do not survive the polish (not finite, or not a zero of the
/// equations) are dropped and counted in `rejected`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TemplateSolution {
    /// Unknowns of root r: solved names in [`TemplateInfo::solved`] order, then λ (rad²/s²).
    pub values: [[f64; MAX_TEMPLATE_UNKNOWNS]; MAX_TEMPLATE_ROOTS],
    pub n_unknowns: usize,
    /// Real roots, ascending in λ.
    pub n_roots: usize,
    /// Eigenvalues of the action matrix that are not real (complex solutions).
    pub n_complex: usize,
    /// Real eigenvalues whose root failed the polish or the residual check.
    pub rejected: usize,
    /// The template lost rank for these inputs (a degenerate design): no root is reported.
    pub singular: bool,
    /// The smallest pivot of the fixed-order elimination relative to the largest entry of its
    /// column (1 when each is its column's largest; 0 when the pivoted path was asked for, or
    /// taken because a root of the fixed order failed its polish), of the first order that
    /// passed, or the larger of the two orders' when neither did: below [`FIXED_PIVOT_RATIO`]
    /// the design took the partially pivoted elimination instead.
    pub fixed_pivot_ratio: f64,
    /// The conic fast path's outcome (`fixed_pivot_ratio` is 1 where it answered: no template
    /// elimination ran).
    pub conics: ConicPath,
}

impl TemplateSolution {
    pub const fn empty(n_unknowns: usize) -> Self {
        Self {
            values: [[0.0; MAX_TEMPLATE_UNKNOWNS]; MAX_TEMPLATE_ROOTS],
            n_unknowns,
            n_roots: 0,
            n_complex: 0,
            rejected: 0,
            singular: false,
            fixed_pivot_ratio: 0.0,
            conics: ConicPath::NotApplicable,
        }
    }

    /// The real roots: (λ, solved values).
    pub fn roots(&self) -> impl Iterator<Item = (f64, &[f64])> + '_ {
        let n = self.n_unknowns;
        (0..self.n_roots).map(move |r| (self.values[r][n - 1], &self.values[r][..n - 1]))
    }
}

/// One generated template kernel: what it solves and how to call it by name.
#[derive(Debug, Clone, Copy)]
pub struct TemplateInfo {
    pub name: &'static str,
    pub problem: Problem,
    pub n_mounts: usize,
    /// Whether the kernel takes the full K_mi (k_xy, k_xz inputs) or assumes the mounting plane.
    pub general_plane: bool,
    pub fixed: &'static [&'static str],
    pub solved: &'static [&'static str],
    pub inputs: &'static [&'static str],
    /// What each input is, in the order of [`TemplateInfo::inputs`], with its unit.
    pub input_kinds: &'static [KernelInput],
    /// Generic number of solutions over C (the size of the action matrix).
    pub solutions: usize,
    /// Template rows × columns.
    pub template_size: (usize, usize),
    /// The unknowns whose multiplication matrices make the action matrix.
    pub actions: &'static [&'static str],
    pub eval: fn(&[f64]) -> Result<TemplateSolution, KernelError>,
    /// The same kernel with the partially pivoted elimination for every design (the path a
    /// design whose fixed-order pivot is too small takes), for cross-checks.
    pub eval_pivoted: fn(&[f64]) -> Result<TemplateSolution, KernelError>,
    /// Batched: the coefficients of a block of designs (4 on AVX2) at a time, the rest per
    /// design; bit for bit [`TemplateInfo::eval`]'s results, on the best instruction set.
    pub eval_batch: TemplateBatchFn,
    /// [`TemplateInfo::eval_batch`] on a chosen instruction set.
    pub eval_batch_on: TemplateBatchOnFn,
}

/// Capacity of a template's equations (condition (i) has six rows). The capacities are sized
/// to the shipped kernels with a margin: every array of them is zeroed per design.
pub const MAX_TEMPLATE_EQUATIONS: usize = 8;

/// Capacity of a template's columns (the widest template is 20 columns).
pub(crate) const MAX_TEMPLATE_COLUMNS: usize = 256;

/// Capacity of a template's coefficients (the largest system has 51).
pub const MAX_TEMPLATE_COEFFICIENTS: usize = 64;

/// Capacity of the reducible monomials in the basis, n_reducible × n_basis (at most 20 here).
pub const MAX_TEMPLATE_REDUCED: usize = 32;

/// A pivot below this, relative to the largest entry of its column as filled, marks the template
/// rank deficient (for the linear rows: relative to their largest entry). Relative to the column,
/// not to the whole template: the test is then the one on the template with every column scaled
/// to a largest entry of one (the pivots of the row operations scale with their column, the
/// choice of a pivot row by magnitude within a column does not change), so a monomial whose
/// coefficients are all small is not read as a lost rank. With one mount 1e-6 as stiff (the
/// "soft" designs of generated/STABILITY.md) the reduced equations of
/// `cond_i_same_mount_x_and_y_n4` carry the soft mount's 1/k from its eliminated location
/// next to its k, and the test against the template's largest entry refused nearly all of them.
pub(crate) const TEMPLATE_PIVOT_TOLERANCE: f64 = 1e-11;

/// A fixed-order pivot below this fraction of the largest entry of its column sends the design
/// to the partially pivoted elimination: each step then grows the entries by at most
/// 1 + 1/ratio, as threshold pivoting in sparse LU codes bounds it. Far looser than their usual
/// 0.1: on the 70×74 template the tilted four-mount selection had before its linear rows were
/// solved first, the Markowitz order's smallest pivot was below 4e-4 of its column for half the
/// designs (below 1e-6 for about 5 %), and the digits a small pivot costs the action
/// matrix come back in the Newton polish on the equations themselves (the roots of the fixed and
/// the pivoted path differ by 2e-11 at most on 1000 random designs per kernel;
/// generated/STABILITY.md measures the result).
pub const FIXED_PIVOT_RATIO: f64 = 1e-6;

/// QR sweeps allowed for the action matrix's Schur form (a few dozen suffice when it converges).
pub(crate) const MAX_SCHUR_ITERATIONS: usize = 1000;

/// Weights of the action form w₀ u_a + w₁ u_b over the two (non-dimensional) action unknowns: of
/// order one, no small integer ratio, so that solutions that differ in u_a or u_b get distinct
/// eigenvalues. One unknown alone is not enough: mounts 1 and 3
/// tilted by the Euler angles (30°, 12°, 5°), 2 and 4 by the mirrored angles, give ry_m1 one value at all four solutions, a fourfold eigenvalue whose eigenvectors (and
/// nalgebra's Schur iteration) say nothing.
pub(crate) const ACTION_WEIGHTS: [f64; 2] = [0.754_877_666_2, -0.569_840_291_0];

/// An eigenvalue with |Im| above this (relative, non-dimensional) is a complex solution.
pub(crate) const IMAGINARY_TOLERANCE: f64 = 1e-6;

/// A polished root whose residual exceeds this fraction of its equation's terms (Σ |c m(u)|) is
/// not a root. Relative to the terms, not to the normalised coefficients: a root far out (λ
/// 1e9 times its scale, as some frame designs have) has terms of that size, and rounding alone
/// leaves a residual far above any absolute tolerance there.
pub(crate) const ROOT_RESIDUAL_TOLERANCE: f64 = 1e-10;

/// |f| relative to the sum of its terms' magnitudes `s` (|f| itself when every term vanishes).
#[inline(always)]
pub fn relative_residual(f: f64, s: f64) -> f64 {
    if s > 0.0 { f.abs() / s } else { f.abs() }
}

/// Whether a fixed-order pivot passes: not below [`FIXED_PIVOT_RATIO`] of the largest other
/// entry of its column (`column`), nor below the rank tolerance of the largest entry of its
/// column as filled (`reference`); `smallest` tracks the ratio.
#[inline(always)]
pub fn fixed_pivot(pivot: f64, column: f64, reference: f64, smallest: &mut f64) -> bool {
    let ratio = if column > 0.0 {
        (pivot.abs() / column).min(1.0)
    } else {
        1.0
    };
    *smallest = smallest.min(ratio);
    ratio >= FIXED_PIVOT_RATIO && pivot.abs() > TEMPLATE_PIVOT_TOLERANCE * reference
}

/// Solves the square system `a x = b` in place (`b` becomes x) by Gaussian elimination with
/// partial pivoting; `false` if a pivot vanishes.
pub(crate) fn solve_square(
    a: &mut [[f64; MAX_TEMPLATE_UNKNOWNS]; MAX_TEMPLATE_EQUATIONS],
    b: &mut [f64; MAX_TEMPLATE_EQUATIONS],
    n: usize,
) -> bool {
    // The shipped sizes (five or six unknowns with λ) as constants, so that the loops unroll.
    match n {
        6 => solve_square_in(a, b, 6),
        5 => solve_square_in(a, b, 5),
        _ => solve_square_in(a, b, n),
    }
}

/// [`solve_square`] for `n` unknowns.
#[inline(always)]
pub(crate) fn solve_square_in(
    a: &mut [[f64; MAX_TEMPLATE_UNKNOWNS]; MAX_TEMPLATE_EQUATIONS],
    b: &mut [f64; MAX_TEMPLATE_EQUATIONS],
    n: usize,
) -> bool {
    for k in 0..n {
        let best = (k..n).fold(k, |m, r| if a[r][k].abs() > a[m][k].abs() { r } else { m });
        if !(a[best][k].abs() > 0.0) {
            return false;
        }
        a.swap(k, best);
        b.swap(k, best);
        for r in k + 1..n {
            let factor = a[r][k] / a[k][k];
            if factor != 0.0 {
                for c in k + 1..n {
                    a[r][c] -= factor * a[k][c];
                }
                b[r] -= factor * b[k];
            }
        }
    }
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|c| a[k][c] * b[c]).sum();
        b[k] = (b[k] - s) / a[k][k];
    }
    true
}

/// A Newton step no larger than this (relative, per non-dimensional unknown) leaves an error of
/// its square: a second step would change nothing.
pub(crate) const NEWTON_CONVERGED: f64 = 1e-9;

/// A root whose largest residual is at most this fraction of its equation's terms (Σ |c m(u)|)
/// is polished: rounding in the sums alone leaves residuals of a few units of 1e-16 there, so a
/// Newton step would move it by rounding.
pub(crate) const POLISHED_RESIDUAL: f64 = 4.0 * f64::EPSILON;

/// One Newton step on the equations (least squares if there are more equations than unknowns);
/// whether it was no larger than [`NEWTON_CONVERGED`].
pub(crate) fn template_newton(
    t: &TemplateTables,
    c: &[f64; MAX_TEMPLATE_COEFFICIENTS],
    u: &mut [f64; MAX_TEMPLATE_UNKNOWNS],
) -> bool {
    let (mut f, mut j) = (t.residuals)(c, u);
    let (m, n) = (t.n_equations, t.unknowns.len());
    let mut converged = true;
    let mut apply = |u: &mut [f64], step: &[f64]| {
        for (x, d) in u.iter_mut().zip(step) {
            converged &= d.abs() <= NEWTON_CONVERGED * (1.0 + x.abs());
            *x -= d;
        }
    };
    if m == n {
        if solve_square(&mut j, &mut f, n) {
            apply(&mut u[..n], &f[..n]);
            return converged;
        }
        return false;
    }
    let jm = nalgebra::DMatrix::from_fn(m, n, |r, k| j[r][k]);
    let fv = nalgebra::DVector::from_fn(m, |r, _| f[r]);
    if let Ok(step) = jm.svd(true, true).solve(&fv, 1e-14) {
        apply(&mut u[..n], step.as_slice());
        return converged;
    }
    false
}

/// The eigenvector of `a` (n × n, row-major) for the (simple, real) eigenvalue `shift`: the null
/// vector of a − shift·I by Gaussian elimination with complete pivoting, whose last pivot is the
/// one that vanishes; `None` if an earlier pivot vanishes too (no simple eigenvalue). A fraction
/// of an SVD's cost, and as accurate for a simple eigenvalue; the Newton polish refines it anyway.
pub fn null_vector(a: &[f64], n: usize, shift: f64) -> Option<[f64; MAX_TEMPLATE_ROOTS]> {
    if n == 0 || n > MAX_TEMPLATE_ROOTS || a.len() < n * n {
        return None;
    }
    // The small action matrices on a small buffer (zeroing the largest one costs more than the
    // elimination of a 4 × 4), with their size a constant so that the loops unroll.
    if n <= SMALL_EIGEN_MAX {
        let mut b = [0.0_f64; SMALL_EIGEN_MAX * SMALL_EIGEN_MAX];
        return match n {
            4 => null_vector_in(a, 4, shift, &mut b),
            3 => null_vector_in(a, 3, shift, &mut b),
            _ => null_vector_in(a, n, shift, &mut b),
        };
    }
    let mut b = [0.0_f64; MAX_TEMPLATE_ROOTS * MAX_TEMPLATE_ROOTS];
    null_vector_in(a, n, shift, &mut b)
}

/// [`null_vector`] on the work array `b` (at least n × n).
#[inline(always)]
pub(crate) fn null_vector_in(
    a: &[f64],
    n: usize,
    shift: f64,
    b: &mut [f64],
) -> Option<[f64; MAX_TEMPLATE_ROOTS]> {
    for r in 0..n {
        for c in 0..n {
            b[r * n + c] = a[r * n + c] - if r == c { shift } else { 0.0 };
        }
    }
    let mut column = [0usize; MAX_TEMPLATE_ROOTS];
    for (k, c) in column.iter_mut().enumerate() {
        *c = k;
    }
    for k in 0..n.saturating_sub(1) {
        let (mut pr, mut pc, mut best) = (k, k, -1.0);
        for r in k..n {
            for c in k..n {
                if b[r * n + c].abs() > best {
                    (pr, pc, best) = (r, c, b[r * n + c].abs());
                }
            }
        }
        if !(best > 0.0) {
            return None;
        }
        for c in 0..n {
            b.swap(k * n + c, pr * n + c);
        }
        for r in 0..n {
            b.swap(r * n + k, r * n + pc);
        }
        column.swap(k, pc);
        for r in k + 1..n {
            let factor = b[r * n + k] / b[k * n + k];
            for c in k + 1..n {
                b[r * n + c] -= factor * b[k * n + c];
            }
        }
    }
    let mut y = [0.0_f64; MAX_TEMPLATE_ROOTS];
    y[n - 1] = 1.0;
    for k in (0..n - 1).rev() {
        let s: f64 = (k + 1..n).map(|j| b[k * n + j] * y[j]).sum();
        y[k] = -s / b[k * n + k];
    }
    let mut v = [0.0_f64; MAX_TEMPLATE_ROOTS];
    for (k, &c) in column.iter().take(n).enumerate() {
        v[c] = y[k];
    }
    Some(v)
}

/// The elimination with partial pivoting over the dense template: the reducible monomials in
/// the basis into `tr`, or `false` if the template lost rank.
pub(crate) fn pivoted_elimination(
    t: &TemplateTables,
    c: &[f64; MAX_TEMPLATE_COEFFICIENTS],
    tr: &mut [f64; MAX_TEMPLATE_REDUCED],
) -> bool {
    let (rows, cols) = (t.n_rows, t.n_cols);
    let mut m = vec![0.0_f64; rows * cols];
    for &(r, col, k) in t.fill {
        m[usize::from(r) * cols + usize::from(col)] += c[usize::from(k)];
    }
    // Each pivot column's largest entry as filled: the reference of its rank test.
    let reference: Vec<f64> = (0..t.n_elim)
        .map(|col| (0..rows).fold(0.0_f64, |a, r| a.max(m[r * cols + col].abs())))
        .collect();
    for col in 0..t.n_elim {
        let (best, value) = (col..rows)
            .map(|r| (r, m[r * cols + col].abs()))
            .fold((col, -1.0), |a, b| if b.1 > a.1 { b } else { a });
        if !(value > TEMPLATE_PIVOT_TOLERANCE * reference[col]) {
            return false;
        }
        if best != col {
            for j in 0..cols {
                m.swap(best * cols + j, col * cols + j);
            }
        }
        // The template is sparse (each row one shifted equation): the update runs over the pivot
        // row's nonzero entries only, which leaves every result as the dense update gives it.
        let pivot = m[col * cols + col];
        let mut nonzero = [0u16; MAX_TEMPLATE_COLUMNS];
        let mut n_nonzero = 0;
        for j in col + 1..cols {
            if m[col * cols + j] != 0.0 {
                nonzero[n_nonzero] = j as u16;
                n_nonzero += 1;
            }
        }
        let (top, below) = m.split_at_mut((col + 1) * cols);
        let pivot_row = &top[col * cols..];
        for row in below.chunks_exact_mut(cols) {
            // Most rows have no entry in this column: test before dividing.
            if row[col] != 0.0 {
                let factor = row[col] / pivot;
                for &j in &nonzero[..n_nonzero] {
                    let j = usize::from(j);
                    row[j] -= factor * pivot_row[j];
                }
            }
        }
    }
    // Reducible monomial i = Σ_b tr[i][b] · basis b, by back substitution.
    let n_basis = cols - t.n_elim;
    let n_excessive = t.n_elim - t.n_reducible;
    for i in (0..t.n_reducible).rev() {
        let row = n_excessive + i;
        let pivot = m[row * cols + row];
        for b in 0..n_basis {
            let mut s = m[row * cols + t.n_elim + b];
            for j in i + 1..t.n_reducible {
                s += m[row * cols + n_excessive + j] * tr[j * n_basis + b];
            }
            tr[i * n_basis + b] = -s / pivot;
        }
    }
    true
}

/// The eigenvalues of the action matrix `a` (n × n, row-major) from its real Schur form, on
/// the stack for the sizes the shipped templates have; `None` if the Schur iteration does not
/// converge. nalgebra's plain `complex_eigenvalues` iterates without bound; a Schur form that
/// does not converge is a template this design degrades, answered by the numeric solver instead.
pub(crate) fn action_eigenvalues(
    a: &[f64],
    n: usize,
) -> Option<([nalgebra::Complex<f64>; MAX_TEMPLATE_ROOTS], usize)> {
    macro_rules! schur {
        ($m:expr) => {{
            let schur = nalgebra::linalg::Schur::try_new($m, f64::EPSILON, MAX_SCHUR_ITERATIONS)?;
            let mut out = [nalgebra::Complex::new(0.0, 0.0); MAX_TEMPLATE_ROOTS];
            for (o, e) in out.iter_mut().zip(schur.complex_eigenvalues().iter()) {
                *o = *e;
            }
            Some((out, n))
        }};
    }
    match n {
        1 => schur!(nalgebra::Matrix1::from_row_slice(a)),
        2 => schur!(nalgebra::Matrix2::from_row_slice(a)),
        3 => schur!(nalgebra::Matrix3::from_row_slice(a)),
        4 => schur!(nalgebra::Matrix4::from_row_slice(a)),
        _ => schur!(nalgebra::DMatrix::from_row_slice(n, n, a)),
    }
}

/// The largest action matrix whose real eigenvalues come from its characteristic polynomial;
/// larger ones take nalgebra's Schur form.
pub const SMALL_EIGEN_MAX: usize = 4;

/// Two roots of the characteristic polynomial closer than this (relative to the largest entry of
/// the action matrix; estimated at the extremum between them) send the matrix to the Schur form:
/// there a near-double real root and a complex pair of small imaginary part look alike, and the
/// Schur form with [`IMAGINARY_TOLERANCE`] tells them apart as it always has. Far above that
/// tolerance, so that every pair whose reading could differ goes there.
pub(crate) const CLUSTER_TOLERANCE: f64 = 1e-4;

/// Iterations of the bracketed Newton–bisection on one monotone interval (bisection alone needs
/// 64 at most: an f64 interval halves to a point in fewer).
pub(crate) const MAX_BRACKET_ITERATIONS: usize = 100;

/// The real eigenvalues of a small matrix and the number of the others.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RealEigenvalues {
    /// The first `n_real`, ascending.
    pub values: [f64; MAX_TEMPLATE_ROOTS],
    pub n_real: usize,
    /// Eigenvalues that are not real (in conjugate pairs).
    pub n_complex: usize,
}

/// p(x) and p'(x) of the monic polynomial xᵈ + Σ_{k<d} c_k x^k (Horner).
#[inline(always)]
pub(crate) fn monic_value(c: &[f64], d: usize, x: f64) -> (f64, f64) {
    let (mut p, mut dp) = (1.0, 0.0);
    for k in (0..d).rev() {
        dp = dp * x + p;
        p = p * x + c[k];
    }
    (p, dp)
}

/// The root of the monic polynomial in (lo, hi), where it is monotone and changes sign (`p_lo`,
/// `p_hi` its values at the ends): Newton steps from `start` (or the secant's zero when that is
/// not inside), kept inside the bracket, bisection when one would leave it; converged when a step
/// is at most `tolerance` of the larger of |x| and `unit` (roots near zero are determined to that
/// absolute precision).
#[inline(always)]
pub(crate) fn bracketed_root(
    c: &[f64],
    d: usize,
    (mut lo, mut hi): (f64, f64),
    (p_lo, p_hi): (f64, f64),
    (tolerance, unit): (f64, f64),
    start: f64,
) -> f64 {
    let mut x = start;
    if !(x > lo && x < hi) {
        x = lo - p_lo * (hi - lo) / (p_hi - p_lo);
    }
    if !(x > lo && x < hi) {
        x = 0.5 * (lo + hi);
    }
    for _ in 0..MAX_BRACKET_ITERATIONS {
        let (p, dp) = monic_value(c, d, x);
        if p == 0.0 {
            return x;
        }
        if (p < 0.0) == (p_lo < 0.0) {
            lo = x;
        } else {
            hi = x;
        }
        let step = p / dp;
        if step.abs() <= tolerance * x.abs().max(unit) {
            return x - step;
        }
        let newton = x - step;
        x = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if x <= lo || x >= hi {
            return x;
        }
    }
    x
}

/// The real roots (ascending, into `roots`) of the monic polynomial of degree `d` whose roots lie
/// inside ±`bound`: the roots of its derivative split ±bound into intervals on which it is
/// monotone, and each interval over which it changes sign holds one root (a quadratic's roots in
/// closed form). With `clusters`, `None` when two roots lie within [`CLUSTER_TOLERANCE`] of an
/// extremum (estimated from p and p'' there: p ≈ p(x₀) + p''(x₀) (x − x₀)²/2).
pub(crate) fn monic_real_roots(
    c: &[f64],
    d: usize,
    bound: f64,
    clusters: bool,
    roots: &mut [f64; SMALL_EIGEN_MAX],
) -> Option<usize> {
    if d == 1 {
        roots[0] = -c[0];
        return Some(1);
    }
    if d == 2 {
        // x² + c₁x + c₀: half the gap is √|c₁²/4 − c₀|; the larger root without cancellation.
        let half = 0.5 * c[1];
        let discriminant = half * half - c[0];
        if clusters && !(discriminant.abs().sqrt() > CLUSTER_TOLERANCE) {
            return None;
        }
        if !(discriminant >= 0.0) {
            return Some(0);
        }
        let q = -half - discriminant.sqrt().copysign(half);
        let (x, y) = if q == 0.0 { (0.0, 0.0) } else { (q, c[0] / q) };
        (roots[0], roots[1]) = (x.min(y), x.max(y));
        return Some(2);
    }
    // p'/d, monic.
    let mut derivative = [0.0_f64; SMALL_EIGEN_MAX];
    for k in 0..d - 1 {
        derivative[k] = (k + 1) as f64 * c[k + 1] / d as f64;
    }
    let mut critical = [0.0_f64; SMALL_EIGEN_MAX];
    let n_critical = monic_real_roots(&derivative, d - 1, bound, false, &mut critical)?;
    // The eigenvalues to a few rounding units; the extrema (which only split ±bound and locate
    // clusters, where p is flat to second order) to a last Newton step of 1e-6, which leaves an
    // error of about its square: far inside the cluster tolerance.
    let convergence = if clusters {
        (4.0 * f64::EPSILON, 1e-8 * bound)
    } else {
        (1e-6, 1e-3 * bound)
    };
    let mut n = 0;
    let mut lo = -bound;
    let mut p_lo = monic_value(c, d, lo).0;
    // Half the gap between the roots next to the extremum at lo (none at −bound).
    let mut gap_lo = f64::INFINITY;
    for j in 0..=n_critical {
        let hi = if j < n_critical {
            critical[j].clamp(lo, bound)
        } else {
            bound
        };
        let (p_hi, _) = monic_value(c, d, hi);
        let mut gap_hi = f64::INFINITY;
        if j < n_critical {
            // p'' = d · (p'/d)' at the extremum.
            let curvature = d as f64 * monic_value(&derivative, d - 1, hi).1;
            gap_hi = (2.0 * p_hi / curvature).abs().sqrt();
            if clusters && !(gap_hi > CLUSTER_TOLERANCE) {
                return None;
            }
        }
        if p_hi == 0.0 {
            roots[n] = hi;
            n += 1;
        } else if (p_lo < 0.0) != (p_hi < 0.0) && p_lo != 0.0 {
            // Newton from the root of the parabola p(x₀) + p''(x₀) (x − x₀)²/2 at the nearer
            // extremum: a few steps fewer than from the secant, whose end at ±bound may be far.
            let start = if gap_lo <= gap_hi {
                lo + gap_lo
            } else {
                hi - gap_hi
            };
            // The degree a constant, so that Horner's loops unroll (d ≥ 3 here).
            let (bracket, ends) = ((lo, hi), (p_lo, p_hi));
            roots[n] = match d {
                4 => bracketed_root(c, 4, bracket, ends, convergence, start),
                3 => bracketed_root(c, 3, bracket, ends, convergence, start),
                _ => bracketed_root(c, d, bracket, ends, convergence, start),
            };
            n += 1;
        }
        (lo, p_lo, gap_lo) = (hi, p_hi, gap_hi);
    }
    Some(n)
}

/// The characteristic polynomial of the D × D matrix `b` (D ≥ 2), monic (x^k at k), by
/// Faddeev–LeVerrier: M₁ = I; c_{D−k} = −tr(B M_k)/k; M_{k+1} = B M_k + c_{D−k} I. The last
/// product only for its trace (its diagonal).
#[inline(always)]
pub(crate) fn characteristic_polynomial<const D: usize>(
    b: &[[f64; SMALL_EIGEN_MAX]; SMALL_EIGEN_MAX],
) -> [f64; SMALL_EIGEN_MAX] {
    let mut c = [0.0_f64; SMALL_EIGEN_MAX];
    let mut m = [[0.0_f64; D]; D];
    for (k, row) in m.iter_mut().enumerate() {
        row[k] = 1.0;
    }
    for k in 1..D {
        let mut bm = [[0.0_f64; D]; D];
        for r in 0..D {
            for col in 0..D {
                bm[r][col] = (0..D).map(|j| b[r][j] * m[j][col]).sum();
            }
        }
        let trace: f64 = (0..D).map(|j| bm[j][j]).sum();
        c[D - k] = -trace / k as f64;
        m = bm;
        for (j, row) in m.iter_mut().enumerate() {
            row[j] += c[D - k];
        }
    }
    let trace: f64 = (0..D)
        .map(|r| (0..D).map(|j| b[r][j] * m[j][r]).sum::<f64>())
        .sum();
    c[0] = -trace / D as f64;
    c
}

/// The real eigenvalues of `a` (n × n, row-major, n ≤ [`SMALL_EIGEN_MAX`]) as the real roots of
/// its characteristic polynomial (Faddeev–LeVerrier on b = a / max |a_ij|, whose eigenvalues lie
/// inside ±‖b‖_∞); `None` when the matrix is not finite or two roots are
/// close ([`CLUSTER_TOLERANCE`]): the caller's Schur form decides those. About a tenth of the
/// Schur form's work, which also accumulates the orthogonal factor nobody reads here.
pub fn small_real_eigenvalues(a: &[f64], n: usize) -> Option<RealEigenvalues> {
    if n == 0 || n > SMALL_EIGEN_MAX || a.len() < n * n {
        return None;
    }
    let s = a[..n * n].iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if !(s > 0.0 && s.is_finite()) {
        return None;
    }
    let mut values = [0.0_f64; MAX_TEMPLATE_ROOTS];
    if n == 1 {
        values[0] = a[0];
        return Some(RealEigenvalues {
            values,
            n_real: 1,
            n_complex: 0,
        });
    }
    const N: usize = SMALL_EIGEN_MAX;
    let mut b = [[0.0_f64; N]; N];
    for r in 0..n {
        for col in 0..n {
            b[r][col] = a[r * n + col] / s;
        }
    }
    // The size a constant, so that the products unroll.
    let c = match n {
        4 => characteristic_polynomial::<4>(&b),
        3 => characteristic_polynomial::<3>(&b),
        _ => characteristic_polynomial::<2>(&b),
    };
    // |λ| ≤ ‖b‖_∞ ≥ 1: ±bound is strictly outside every root.
    let row_sum = |r: &[f64; N]| r[..n].iter().map(|x| x.abs()).sum::<f64>();
    let bound = 1.0625 * b[..n].iter().map(row_sum).fold(0.0_f64, f64::max);
    let mut roots = [0.0_f64; N];
    let n_real = monic_real_roots(&c, n, bound, true, &mut roots)?;
    for (v, r) in values.iter_mut().zip(&roots[..n_real]) {
        *v = r * s;
    }
    Some(RealEigenvalues {
        values,
        n_real,
        n_complex: n - n_real,
    })
}

/// The real eigenvalues of the action matrix: from its characteristic polynomial up to
/// [`SMALL_EIGEN_MAX`], else (and when that reports close roots) from its Schur form, reading
/// an eigenvalue with |Im| ≤ [`IMAGINARY_TOLERANCE`] of the largest |λ| (and 1) as real; `None`
/// if the Schur iteration does not converge.
pub fn action_real_eigenvalues(a: &[f64], n: usize) -> Option<RealEigenvalues> {
    if let Some(e) = small_real_eigenvalues(a, n) {
        return Some(e);
    }
    let (eigenvalues, n_eigenvalues) = action_eigenvalues(a, n)?;
    let eigenvalues = &eigenvalues[..n_eigenvalues];
    let spread = eigenvalues.iter().fold(1.0_f64, |s, e| s.max(e.norm()));
    let mut out = RealEigenvalues {
        values: [0.0; MAX_TEMPLATE_ROOTS],
        n_real: 0,
        n_complex: 0,
    };
    for e in eigenvalues {
        if e.im.abs() > IMAGINARY_TOLERANCE * spread {
            out.n_complex += 1;
        } else {
            out.values[out.n_real] = e.re;
            out.n_real += 1;
        }
    }
    out.values[..out.n_real].sort_by(f64::total_cmp);
    Some(out)
}

/// The template kernel: non-dimensionalise, fill, eliminate (in the fixed order, or with
/// partial pivoting when a fixed pivot is too small or `pivoted` asks for it), build the action
/// matrix, take its real eigenvalues and eigenvectors, read the unknowns, polish each root by
/// one or two Newton steps on the equations, check the residuals, sort by λ.
pub fn solve_template(
    t: &TemplateTables,
    p: &[f64],
    raw: &[f64],
    pivoted: bool,
) -> TemplateSolution {
    let n = t.unknowns.len();
    let mut out = TemplateSolution::empty(n);
    let largest = |idx: &[u16]| {
        idx.iter()
            .map(|&i| p[usize::from(i)].abs())
            .fold(0.0, f64::max)
    };
    let length = Some(largest(t.length_inputs))
        .filter(|l| *l > 0.0)
        .unwrap_or(1.0);
    let (k, i) = (largest(t.stiffness_inputs), largest(t.inertia_inputs));
    let lambda = if k > 0.0 && i > 0.0 {
        k * length * length / i
    } else {
        1.0
    };
    let mut scales = [1.0_f64; MAX_TEMPLATE_UNKNOWNS];
    for (s, u) in scales.iter_mut().zip(t.unknowns) {
        *s = match u {
            UnknownKind::Length => length,
            UnknownKind::Lambda => lambda,
            UnknownKind::Stiffness => Some(k).filter(|k| *k > 0.0).unwrap_or(1.0),
        };
    }
    // Scaled coefficients, each equation normalised by its largest coefficient.
    let Some(c) = (t.scaled)(raw, &scales) else {
        out.singular = true;
        return out;
    };
    // The template's coefficients: the reduced equations', each normalised by its largest.
    let mut forms = [[0.0_f64; MAX_TEMPLATE_UNKNOWNS]; MAX_TEMPLATE_UNKNOWNS];
    let ct = match &t.reduction {
        None => c,
        Some(r) => {
            if !affine_forms(r, &c, &mut forms) {
                out.singular = true;
                return out;
            }
            let Some(ct) = (r.reduce)(&c, &forms) else {
                out.singular = true;
                return out;
            };
            ct
        }
    };
    if let (Some(conics), false) = (&t.conics, pivoted) {
        let mut n_found = 0;
        match solve_conics(t, conics, &c, &ct, &forms, &mut out, &mut n_found) {
            Ok(()) => {
                out.conics = ConicPath::Solved;
                out.fixed_pivot_ratio = 1.0;
                return finish(out, n_found, &scales);
            }
            Err(reason) => {
                out = TemplateSolution::empty(n);
                out.conics = ConicPath::Fallback(reason);
            }
        }
    }
    let mut tr = [0.0_f64; MAX_TEMPLATE_REDUCED];
    let mut fixed = Err(0.0_f64);
    if !pivoted {
        for eliminate in t.eliminate {
            let ratio = fixed.err().unwrap_or(0.0);
            fixed = eliminate(&ct, &mut tr).map_err(|r| r.max(ratio));
            if fixed.is_ok() {
                break;
            }
        }
    }
    match fixed {
        Ok(ratio) => out.fixed_pivot_ratio = ratio,
        Err(ratio) => {
            out.fixed_pivot_ratio = ratio;
            if !pivoted_elimination(t, &ct, &mut tr) {
                out.singular = true;
                return out;
            }
        }
    }
    let n_basis = t.n_cols - t.n_elim;
    let reduced = |r: Reduced, v: &[f64]| -> f64 {
        match r {
            Reduced::Basis(b) => v[b],
            Reduced::Reducible(i) => (0..n_basis).map(|b| tr[i * n_basis + b] * v[b]).sum(),
        }
    };
    // Action matrix: (w₀ u_a + w₁ u_b) · basis = A · basis, so the basis vector at a solution is a right
    // eigenvector of A for the action form's value there.
    // A small matrix on a small buffer: zeroing the largest costs more than its eigenvalues.
    let mut small = [0.0_f64; SMALL_EIGEN_MAX * SMALL_EIGEN_MAX];
    let mut large;
    let a: &mut [f64] = if n_basis <= SMALL_EIGEN_MAX {
        &mut small
    } else {
        large = [0.0_f64; MAX_TEMPLATE_ROOTS * MAX_TEMPLATE_ROOTS];
        &mut large
    };
    for row in 0..n_basis {
        for col in 0..n_basis {
            a[row * n_basis + col] = ACTION_WEIGHTS
                .iter()
                .enumerate()
                .take(t.multiplication.len() / n_basis)
                .map(|(k, w)| {
                    let entry: f64 = match t.multiplication[k * n_basis + row] {
                        Reduced::Basis(b) => f64::from(u8::from(b == col)),
                        Reduced::Reducible(r) => tr[r * n_basis + col],
                    };
                    w * entry
                })
                .sum();
        }
    }
    if !a[..n_basis * n_basis].iter().all(|v| v.is_finite()) {
        out.singular = true;
        return out;
    }
    let Some(eigenvalues) = action_real_eigenvalues(&a[..n_basis * n_basis], n_basis) else {
        out.singular = true;
        return out;
    };
    out.n_complex = eigenvalues.n_complex;
    // The roots go straight into the result (non-dimensional until the end).
    let mut n_found = 0;
    for &e in &eigenvalues.values[..eigenvalues.n_real] {
        let Some(v) = null_vector(a, n_basis, e) else {
            out.rejected += 1;
            continue;
        };
        let v = &v[..n_basis];
        // The basis ascends in grevlex: entry 0 is the monomial 1.
        let one = v[0];
        if one.abs() < 1e-12 * v.iter().fold(0.0_f64, |m, x| m.max(x.abs())) {
            out.rejected += 1;
            continue;
        }
        let mut basis = [0.0_f64; MAX_TEMPLATE_ROOTS];
        for (b, x) in basis.iter_mut().zip(v) {
            *b = x / one;
        }
        let mut u = [0.0_f64; MAX_TEMPLATE_UNKNOWNS];
        for (x, &r) in u.iter_mut().zip(t.readout) {
            *x = reduced(r, &basis[..n_basis]);
        }
        match polished_root(t, &c, &forms, u) {
            Some(u) => {
                push_root(&mut out, &mut n_found, &u[..n]);
            }
            None => out.rejected += 1,
        }
    }
    // A real eigenvalue whose root fails the polish after a fixed-order elimination may be the
    // price of a small fixed pivot: the pivoted path decides for that design.
    if out.rejected > 0 && !pivoted {
        let mut again = solve_template(t, p, raw, true);
        again.conics = out.conics;
        return again;
    }
    finish(out, n_found, &scales)
}

/// The first `n_found` roots of `out` sorted by λ and in their units.
pub(crate) fn finish(
    mut out: TemplateSolution,
    n_found: usize,
    scales: &[f64; MAX_TEMPLATE_UNKNOWNS],
) -> TemplateSolution {
    let n = out.n_unknowns;
    let found = &mut out.values[..n_found];
    found.sort_by(|x, y| x[n - 1].total_cmp(&y[n - 1]));
    for u in found.iter_mut() {
        for (x, s) in u[..n].iter_mut().zip(scales) {
            *x *= s;
        }
    }
    out.n_roots = n_found;
    out
}

/// The root whose template unknowns are `u` (all unknowns when there is no reduction; the kept
/// ones in their order otherwise): the eliminated unknowns from their affine forms, then no, one
/// or two Newton steps on the (scaled) equations and the residual check; `None` if it fails them.
#[inline(always)]
pub(crate) fn polished_root(
    t: &TemplateTables,
    c: &[f64; MAX_TEMPLATE_COEFFICIENTS],
    forms: &AffineForms,
    mut u: [f64; MAX_TEMPLATE_UNKNOWNS],
) -> Option<[f64; MAX_TEMPLATE_UNKNOWNS]> {
    let n = t.unknowns.len();
    if let Some(r) = &t.reduction {
        let kept = u;
        for (j, &k) in r.kept.iter().enumerate() {
            u[usize::from(k)] = kept[j];
        }
        for (form, &e) in forms.iter().zip(r.eliminated) {
            u[usize::from(e)] = form[0]
                + (0..r.kept.len())
                    .map(|j| form[1 + j] * kept[j])
                    .sum::<f64>();
        }
    }
    // No step where the root already solves the equations to rounding (a step there only
    // moves it by rounding; its residual check is then this one); a second only where the
    // first still moved the root.
    let residual = (t.relative_residual)(c, &u);
    let polished = residual <= POLISHED_RESIDUAL;
    if !polished && !template_newton(t, c, &mut u) {
        template_newton(t, c, &mut u);
    }
    if !(polished || (t.relative_residual)(c, &u) <= ROOT_RESIDUAL_TOLERANCE)
        || !u[..n].iter().all(|x| x.is_finite())
    {
        return None;
    }
    Some(u)
}

/// Adds the root `u` (non-dimensional) to the first `n_found` of `out` unless it is one of them
/// to 1e-9 (relative) or `out` is full; whether it was a duplicate.
pub(crate) fn push_root(out: &mut TemplateSolution, n_found: &mut usize, u: &[f64]) -> bool {
    let duplicate = out.values[..*n_found].iter().any(|g| {
        g.iter()
            .zip(u.iter())
            .all(|(x, y)| (x - y).abs() <= 1e-9 * (1.0 + x.abs()))
    });
    if !duplicate && *n_found < MAX_TEMPLATE_ROOTS {
        out.values[*n_found][..u.len()].copy_from_slice(u);
        *n_found += 1;
    }
    duplicate
}

/// The quartic's leading coefficient below this fraction of its largest marks a solution at
/// infinity in x (or one so far out, beyond ~1e9 of the length scale, that the template's
/// eigen step is the better judge): the template answers.
pub(crate) const CONIC_LEADING_TOLERANCE: f64 = 1e-9;

/// E(x), the coefficient of y in the combination of the conics without y², below this fraction
/// of its terms' magnitudes at a root marks two solutions that share x (D(x) vanishes there
/// too, so y = −D/E is not determined): the template answers.
pub(crate) const CONIC_SHARED_X_TOLERANCE: f64 = 1e-8;

/// The resultant in y of two conics [1, x, y, x², x y, y²]: the quartic D² − E F (coefficient
/// of x^k at k), D (x⁰…x²) and E (x⁰, x¹), with D = a₁c₂ − a₂c₁, E = a₁b₂ − a₂b₁,
/// F = b₁c₂ − b₂c₁ for Cᵢ = aᵢ y² + bᵢ(x) y + cᵢ(x); a₂C₁ − a₁C₂ = −(E y + D). Straight-line,
/// generic over `Lane`.
#[inline(always)]
pub(crate) fn conic_resultant<V: Lane>(c1: &[V; 6], c2: &[V; 6]) -> ([V; 5], [V; 3], [V; 2]) {
    let (a1, a2) = (c1[5], c2[5]);
    let (b1, b2) = ([c1[2], c1[4]], [c2[2], c2[4]]);
    let (k1, k2) = ([c1[0], c1[1], c1[3]], [c2[0], c2[1], c2[3]]);
    let d = [
        a1 * k2[0] - a2 * k1[0],
        a1 * k2[1] - a2 * k1[1],
        a1 * k2[2] - a2 * k1[2],
    ];
    let e = [a1 * b2[0] - a2 * b1[0], a1 * b2[1] - a2 * b1[1]];
    let f = [
        b1[0] * k2[0] - b2[0] * k1[0],
        b1[0] * k2[1] + b1[1] * k2[0] - b2[0] * k1[1] - b2[1] * k1[0],
        b1[0] * k2[2] + b1[1] * k2[1] - b2[0] * k1[2] - b2[1] * k1[1],
        b1[1] * k2[2] - b2[1] * k1[2],
    ];
    let two = V::splat(2.0);
    let p = [
        d[0] * d[0] - e[0] * f[0],
        two * d[0] * d[1] - (e[0] * f[1] + e[1] * f[0]),
        d[1] * d[1] + two * d[0] * d[2] - (e[0] * f[2] + e[1] * f[1]),
        two * d[1] * d[2] - (e[0] * f[3] + e[1] * f[2]),
        d[2] * d[2] - e[1] * f[3],
    ];
    (p, d, e)
}

/// The conic fast path: λ eliminated by the row with the largest |λ coefficient|, the two
/// conics' resultant in y, its real roots x, per root y = −D(x)/E(x), λ from the eliminating row,
/// the eliminated unknowns from their affine forms and the template's polish on the equations.
/// The roots (non-dimensional, unsorted) into `out`, or why the template must answer (then
/// `out`'s roots are to be discarded).
pub(crate) fn solve_conics(
    t: &TemplateTables,
    conics: &TemplateConics,
    c: &[f64; MAX_TEMPLATE_COEFFICIENTS],
    ct: &[f64; MAX_TEMPLATE_COEFFICIENTS],
    forms: &AffineForms,
    out: &mut TemplateSolution,
    n_found: &mut usize,
) -> Result<(), ConicFallback> {
    // The rows are normalised by their largest coefficient, so their scale is one.
    let q = (conics.rows)(ct);
    let pivot = (0..3).fold(0, |b, e| if q[e][3].abs() > q[b][3].abs() { e } else { b });
    let r = &q[pivot];
    if !(r[3].abs() > TEMPLATE_PIVOT_TOLERANCE) {
        return Err(ConicFallback::NoLambdaRow);
    }
    let mut conic = [[0.0_f64; 6]; 2];
    for (k, e) in (0..3).filter(|&e| e != pivot).enumerate() {
        let factor = q[e][3] / r[3];
        for (x, s) in conic[k].iter_mut().zip([0, 1, 2, 4, 5, 6]) {
            *x = q[e][s] - factor * r[s];
        }
        let norm = conic[k].iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        if !(norm > 0.0 && norm.is_finite()) {
            return Err(ConicFallback::NoLambdaRow);
        }
        for x in &mut conic[k] {
            *x /= norm;
        }
    }
    let (p, d, e) = conic_resultant(&conic[0], &conic[1]);
    let largest = p.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if !(p[4].abs() > CONIC_LEADING_TOLERANCE * largest && largest.is_finite()) {
        return Err(ConicFallback::LeadingCoefficient);
    }
    let monic = [p[0] / p[4], p[1] / p[4], p[2] / p[4], p[3] / p[4]];
    // Fujiwara's bound on the roots' magnitudes, a little outside.
    let bound = 2.0
        * 1.0625
        * monic[3]
            .abs()
            .max(monic[2].abs().sqrt())
            .max(monic[1].abs().cbrt())
            .max((0.5 * monic[0]).abs().sqrt().sqrt());
    let mut roots = [0.0_f64; SMALL_EIGEN_MAX];
    let Some(n_real) = monic_real_roots(&monic, 4, bound.max(f64::MIN_POSITIVE), true, &mut roots)
    else {
        return Err(ConicFallback::CloseRoots);
    };
    let [c1, c2] = &conic;
    for &x in &roots[..n_real] {
        let ex = e[0] + e[1] * x;
        let terms = (c1[5] * (c2[2] + c2[4] * x)).abs() + (c2[5] * (c1[2] + c1[4] * x)).abs();
        if !(ex.abs() > CONIC_SHARED_X_TOLERANCE * terms) {
            return Err(ConicFallback::SharedX);
        }
        let y = -(d[0] + d[1] * x + d[2] * x * x) / ex;
        let mut u = [0.0_f64; MAX_TEMPLATE_UNKNOWNS];
        u[conics.x] = x;
        u[conics.y] = y;
        u[conics.w] =
            -(r[0] + r[1] * x + r[2] * y + r[4] * x * x + r[5] * x * y + r[6] * y * y) / r[3];
        let Some(u) = polished_root(t, c, forms, u) else {
            return Err(ConicFallback::RootRejected);
        };
        if push_root(out, n_found, &u[..t.unknowns.len()]) {
            return Err(ConicFallback::RootRejected);
        }
    }
    out.n_complex = (t.n_cols - t.n_elim) - n_real;
    Ok(())
}

/// One result per design of a batched template call: what [`TemplateInfo::eval`] returns for it.
pub type TemplateBatchResult = Result<TemplateSolution, KernelError>;

/// Batched template entry point: one input column per name in [`TemplateInfo::inputs`], each
/// holding one value per design, and one result per design (`out.len()` designs), equal to
/// [`TemplateInfo::eval`]'s design by design, bit for bit, on every instruction set.
pub type TemplateBatchFn = fn(&[&[f64]], &mut [TemplateBatchResult]) -> Result<(), KernelError>;

/// [`TemplateBatchFn`] on a chosen instruction set (an error if this CPU does not have it).
pub type TemplateBatchOnFn =
    fn(&[&[f64]], &mut [TemplateBatchResult], InstructionSet) -> Result<(), KernelError>;

/// A template kernel with NP inputs and NC coefficients for the batched driver: its
/// coefficients as one lane-generic function (a trait, as for `AffineLanes`, so that they are
/// inlined into the AVX2 copy of the driver) and its tables.
pub trait TemplateLanes<const NP: usize, const NC: usize> {
    fn coefficients<V: Lane>(p: &[V; NP]) -> [V; NC];
    fn tables() -> &'static TemplateTables;
}

/// The widest block of any instruction set (AVX-512's 8 lanes).
pub(crate) const MAX_BLOCK_LANES: usize = 8;

/// The rest of one design after its coefficients `raw`: what the scalar kernel does with them,
/// the same function on the same values (its inputs' finiteness checked as `check_inputs` does).
#[inline(always)]
pub(crate) fn template_design(
    tables: &TemplateTables,
    p: &[f64],
    raw: &[f64],
) -> TemplateBatchResult {
    match p.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(KernelError::NonFiniteInput { index }),
        None => Ok(solve_template(tables, p, raw, false)),
    }
}

/// Runs template kernel `K` over the designs: the coefficients of `B::LANES` designs at a time
/// in one block, then per design the rest of the scalar kernel (the normalisation, the linear
/// rows, the conic fast path or the template, the polish: its branches differ by design); the
/// designs after the last full block one by one with the `f64` coefficients.
#[inline(always)]
pub(crate) fn template_blocks<
    const NP: usize,
    const NC: usize,
    K: TemplateLanes<NP, NC>,
    B: Block,
>(
    columns: &[&[f64]; NP],
    out: &mut [TemplateBatchResult],
) {
    let n = out.len();
    let full = n - n % B::LANES;
    // Per lane its inputs and coefficients, zeroed once: every block overwrites its lanes.
    let mut lane = [0.0_f64; MAX_BLOCK_LANES];
    let mut p_lanes = [[0.0_f64; NP]; MAX_BLOCK_LANES];
    let mut raw_lanes = [[0.0_f64; NC]; MAX_BLOCK_LANES];
    for d0 in (0..full).step_by(B::LANES) {
        let mut p = [B::splat(0.0); NP];
        for (v, column) in p.iter_mut().zip(columns) {
            *v = B::load(column, d0);
        }
        let raw = K::coefficients::<B>(&p);
        for (i, v) in p.iter().enumerate() {
            v.store(&mut lane, 0);
            for (design, x) in p_lanes.iter_mut().zip(lane).take(B::LANES) {
                design[i] = x;
            }
        }
        for (k, v) in raw.iter().enumerate() {
            v.store(&mut lane, 0);
            for (design, x) in raw_lanes.iter_mut().zip(lane).take(B::LANES) {
                design[k] = x;
            }
        }
        for (l, result) in out[d0..d0 + B::LANES].iter_mut().enumerate() {
            *result = template_design(K::tables(), &p_lanes[l], &raw_lanes[l]);
        }
    }
    for (d, result) in out.iter_mut().enumerate().skip(full) {
        let mut p = [0.0; NP];
        for (v, column) in p.iter_mut().zip(columns) {
            *v = column[d];
        }
        let raw = K::coefficients::<f64>(&p);
        *result = template_design(K::tables(), &p, &raw);
    }
}

/// [`template_blocks`] compiled for AVX2 and FMA, the coefficients of 4 designs at a time.
///
/// # Safety
/// The CPU must support AVX2 and FMA. Nothing else is required: the body is safe code.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
pub(crate) unsafe fn template_blocks_avx2<
    const NP: usize,
    const NC: usize,
    K: TemplateLanes<NP, NC>,
>(
    columns: &[&[f64]; NP],
    out: &mut [TemplateBatchResult],
) {
    template_blocks::<NP, NC, K, F64x4>(columns, out);
}

/// [`template_blocks`] compiled for AVX-512, the coefficients of 8 designs at a time.
///
/// # Safety
/// The CPU must support AVX-512F. Nothing else is required: the body is safe code.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
pub(crate) unsafe fn template_blocks_avx512<
    const NP: usize,
    const NC: usize,
    K: TemplateLanes<NP, NC>,
>(
    columns: &[&[f64]; NP],
    out: &mut [TemplateBatchResult],
) {
    template_blocks::<NP, NC, K, F64x8>(columns, out);
}

/// Checks the shapes, then runs the blocks of template kernel `K` on instruction set `isa` if
/// this CPU has it.
#[inline(always)]
pub fn dispatch_template_batch<const NP: usize, const NC: usize, K: TemplateLanes<NP, NC>>(
    columns: &[&[f64]],
    out: &mut [TemplateBatchResult],
    isa: InstructionSet,
) -> Result<(), KernelError> {
    let columns: &[&[f64]; NP] = columns.try_into().map_err(|_| KernelError::InputLength {
        expected: NP,
        got: columns.len(),
    })?;
    if let Some(column) = columns.iter().find(|c| c.len() != out.len()) {
        return Err(KernelError::BatchLength {
            slice: "input column",
            expected: out.len(),
            got: column.len(),
        });
    }
    if !isa.is_available() {
        return Err(KernelError::UnavailableInstructionSet(isa));
    }
    match isa {
        InstructionSet::Baseline => template_blocks::<NP, NC, K, F64x2>(columns, out),
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `template_blocks_avx2` requires only that the CPU supports AVX2 and FMA, and
        // `is_available` has just detected both on the CPU this code runs on.
        InstructionSet::Avx2Fma => unsafe { template_blocks_avx2::<NP, NC, K>(columns, out) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `template_blocks_avx512` requires only that the CPU supports AVX-512F, and
        // `is_available` has just detected it on the CPU this code runs on.
        InstructionSet::Avx512F => unsafe { template_blocks_avx512::<NP, NC, K>(columns, out) },
        #[cfg(not(target_arch = "x86_64"))]
        _ => return Err(KernelError::UnavailableInstructionSet(isa)),
    }
    Ok(())
}
