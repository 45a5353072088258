//! Every kernel's own equations linearised in forward mode (dual numbers).

use crate::*;

/// A number with its derivative in one direction: forward-mode differentiation of the kernels'
/// straight-line entry code. Run on it, the code that evaluates a kernel's entries from its
/// inputs gives the entries and their exact derivatives (to rounding) with respect to the
/// seeded input, in the same operations; comparisons and selects act on the value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual {
    pub v: f64,
    pub d: f64,
}

impl Dual {
    #[inline(always)]
    pub const fn constant(v: f64) -> Self {
        Self { v, d: 0.0 }
    }

    #[inline(always)]
    pub const fn seed(v: f64) -> Self {
        Self { v, d: 1.0 }
    }
}

impl core::ops::Add for Dual {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self {
            v: self.v + o.v,
            d: self.d + o.d,
        }
    }
}

impl core::ops::Sub for Dual {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self {
            v: self.v - o.v,
            d: self.d - o.d,
        }
    }
}

impl core::ops::Mul for Dual {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Self {
            v: self.v * o.v,
            d: self.d * o.v + self.v * o.d,
        }
    }
}

impl core::ops::Div for Dual {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        let v = self.v / o.v;
        Self {
            v,
            d: (self.d - v * o.d) / o.v,
        }
    }
}

impl core::ops::Neg for Dual {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self {
            v: -self.v,
            d: -self.d,
        }
    }
}

impl Lane for Dual {
    type Mask = bool;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        Self::constant(v)
    }
    #[inline(always)]
    fn mask(v: bool) -> bool {
        v
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        let v = self.v.sqrt();
        Self {
            v,
            d: self.d / (2.0 * v),
        }
    }
    #[inline(always)]
    fn abs(self) -> Self {
        if self.v < 0.0 { -self } else { self }
    }
    #[inline(always)]
    fn copysign(self, sign: Self) -> Self {
        if self.v.is_sign_negative() == sign.v.is_sign_negative() {
            self
        } else {
            -self
        }
    }
    #[inline(always)]
    fn gt(self, other: Self) -> bool {
        self.v > other.v
    }
    #[inline(always)]
    fn lt(self, other: Self) -> bool {
        self.v < other.v
    }
    #[inline(always)]
    fn ne(self, other: Self) -> bool {
        self.v != other.v
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        self.v.is_finite() && self.d.is_finite()
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m { a } else { b }
    }
}

/// The linearisation of a kernel's own equations F(u, λ; p) = 0 at a point (u, λ): the
/// derivatives the sensitivities of a root need, ∂(u, λ)/∂p = −[∂F/∂u ∂F/∂λ]⁻¹ ∂F/∂p.
#[derive(Debug, Clone, PartialEq)]
pub struct EquationJacobian {
    /// Equations (rows of F).
    pub rows: usize,
    /// Solved values u (λ comes after them, where the equations have one).
    pub n_solved: usize,
    /// Columns of `d_unknowns`: `n_solved + 1` with λ, `n_solved` without (alignment).
    pub columns: usize,
    pub n_inputs: usize,
    /// F at (u, λ): zero to rounding at a root.
    pub residual: Vec<f64>,
    /// ∂F_i/∂u_j at `[i * columns + j]`, ∂F_i/∂λ at `j = n_solved` where there is a λ.
    pub d_unknowns: Vec<f64>,
    /// ∂F_i/∂p_k at `[i * n_inputs + k]`, p in the order of the kernel's inputs.
    pub d_inputs: Vec<f64>,
}

impl EquationJacobian {
    pub fn zeros(rows: usize, n_solved: usize, n_inputs: usize) -> Self {
        Self::with_columns(rows, n_solved, n_solved + 1, n_inputs)
    }

    pub fn with_columns(rows: usize, n_solved: usize, columns: usize, n_inputs: usize) -> Self {
        Self {
            rows,
            n_solved,
            columns,
            n_inputs,
            residual: vec![0.0; rows],
            d_unknowns: vec![0.0; rows * columns],
            d_inputs: vec![0.0; rows * n_inputs],
        }
    }

    /// ∂F_i/∂u_j (j = `n_solved`: ∂F_i/∂λ).
    pub fn d_unknown(&self, i: usize, j: usize) -> f64 {
        self.d_unknowns[i * self.columns + j]
    }

    /// ∂F_i/∂p_k.
    pub fn d_input(&self, i: usize, k: usize) -> f64 {
        self.d_inputs[i * self.n_inputs + k]
    }
}

/// Why a kernel's equations could not be linearised at a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JacobianError {
    Input(KernelError),
    /// The point does not have one value per name in the kernel's `solved`.
    SolvedLength {
        expected: usize,
        got: usize,
    },
    /// A solved value or λ is NaN or infinite.
    NonFinitePoint,
    /// The kernel's own linear system is singular at these inputs (least squares: its
    /// normal equations), so its equations have no derivative there.
    Singular,
}

impl core::fmt::Display for JacobianError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            JacobianError::Input(e) => e.fmt(f),
            JacobianError::SolvedLength { expected, got } => {
                write!(f, "expected {expected} solved values, got {got}")
            }
            JacobianError::NonFinitePoint => write!(f, "a solved value or λ is not finite"),
            JacobianError::Singular => write!(f, "the kernel's linear system is singular"),
        }
    }
}

impl std::error::Error for JacobianError {}

/// Linearisation entry point: (inputs in the order of the kernel's `inputs`, solved values in
/// the order of its `solved` — metres, N/m —, λ) → the Jacobians of its equations there.
pub type JacobianFn = fn(&[f64], &[f64], f64) -> Result<EquationJacobian, JacobianError>;

/// The equations of one generated kernel (closed-form, least-squares or template), linearised.
#[derive(Debug, Clone, Copy)]
pub struct JacobianInfo {
    /// The kernel's name in `KERNELS` or `TEMPLATE_KERNELS`.
    pub kernel: &'static str,
    /// What F is, for reports.
    pub equations: &'static str,
    pub jacobian: JacobianFn,
}

/// The checked point (u, λ) of a linearisation.
pub(crate) fn check_point<const N: usize>(
    solved: &[f64],
    lambda: f64,
) -> Result<[f64; N], JacobianError> {
    if solved.len() != N {
        return Err(JacobianError::SolvedLength {
            expected: N,
            got: solved.len(),
        });
    }
    if !lambda.is_finite() || solved.iter().any(|v| !v.is_finite()) {
        return Err(JacobianError::NonFinitePoint);
    }
    Ok(core::array::from_fn(|j| solved[j]))
}

/// The inputs as constants, input `k` seeded (none for `k = P`).
pub(crate) fn seeded<const P: usize>(p: &[f64; P], k: usize) -> [Dual; P] {
    core::array::from_fn(|i| {
        if i == k {
            Dual::seed(p[i])
        } else {
            Dual::constant(p[i])
        }
    })
}

/// The point as constants, unknown `j` seeded (λ for `j = N`, none for `j > N`).
pub(crate) fn seeded_point<const N: usize>(
    x: &[f64; N],
    lambda: f64,
    j: usize,
) -> ([Dual; N], Dual) {
    let u = core::array::from_fn(|i| {
        if i == j {
            Dual::seed(x[i])
        } else {
            Dual::constant(x[i])
        }
    });
    let l = if j == N {
        Dual::seed(lambda)
    } else {
        Dual::constant(lambda)
    };
    (u, l)
}

/// The closed-form kernels' equations F = (A x − b0 − λ b1, final row), linearised: the
/// entries (`entries`, the kernel's own straight-line code) and the equations at the point
/// (`residuals`, the Newton step's) in forward mode, once per unknown and once per input.
pub fn affine_jacobian<const P: usize, const N: usize, const O: usize>(
    inputs: &[f64],
    solved: &[f64],
    lambda: f64,
    entries: fn(&[Dual; P]) -> [Dual; O],
    residuals: fn(&[Dual; O], &[Dual; N], Dual) -> Residuals<Dual, N>,
) -> Result<EquationJacobian, JacobianError> {
    let p = check_inputs::<P>(inputs).map_err(JacobianError::Input)?;
    let x = check_point::<N>(solved, lambda)?;
    let mut out = EquationJacobian::zeros(N + 1, N, P);
    // Row i of F: the linear rows, then the final row.
    let row = |r: &Residuals<Dual, N>, i: usize| if i < N { r.linear[i] } else { r.f };
    let o = entries(&seeded(&p, P));
    for j in 0..=N {
        let (u, l) = seeded_point(&x, lambda, j);
        let r = residuals(&o, &u, l);
        for i in 0..=N {
            out.residual[i] = row(&r, i).v;
            out.d_unknowns[i * (N + 1) + j] = row(&r, i).d;
        }
    }
    let (u, l) = seeded_point(&x, lambda, N + 1);
    for k in 0..P {
        let r = residuals(&entries(&seeded(&p, k)), &u, l);
        for i in 0..=N {
            out.d_inputs[i * P + k] = row(&r, i).d;
        }
    }
    Ok(out)
}

/// The least-squares kernels' equations: x − (x0 + λ x1) = 0, where x0 + λ x1 is the
/// minimum-norm solution of the normal equations at λ as the kernel computes it (`affine`: the
/// entries, the reduced normal equations and the minimum-norm solve, straight-line code and
/// pivoted solves run in forward mode), and the final row (17d) at (x, λ) (`final_row`).
pub fn least_squares_jacobian<const P: usize, const N: usize, const O: usize>(
    inputs: &[f64],
    solved: &[f64],
    lambda: f64,
    affine: fn(&[Dual; P]) -> MinimumNorm<Dual, O, N>,
    final_row: fn(&[Dual; O], &[Dual; N], Dual) -> Dual,
) -> Result<EquationJacobian, JacobianError> {
    let p = check_inputs::<P>(inputs).map_err(JacobianError::Input)?;
    let x = check_point::<N>(solved, lambda)?;
    let mut out = EquationJacobian::zeros(N + 1, N, P);
    let MinimumNorm { o, x0, x1, regular } = affine(&seeded(&p, P));
    if !regular {
        return Err(JacobianError::Singular);
    }
    for i in 0..N {
        out.residual[i] = x[i] - x0[i].v - lambda * x1[i].v;
        out.d_unknowns[i * (N + 1) + i] = 1.0;
        out.d_unknowns[i * (N + 1) + N] = -x1[i].v;
    }
    for j in 0..=N {
        let (u, l) = seeded_point(&x, lambda, j);
        let f = final_row(&o, &u, l);
        out.residual[N] = f.v;
        out.d_unknowns[N * (N + 1) + j] = f.d;
    }
    let (u, l) = seeded_point(&x, lambda, N + 1);
    for k in 0..P {
        let MinimumNorm { o, x0, x1, regular } = affine(&seeded(&p, k));
        if !regular {
            return Err(JacobianError::Singular);
        }
        for i in 0..N {
            out.d_inputs[i * P + k] = -(x0[i].d + lambda * x1[i].d);
        }
        out.d_inputs[N * P + k] = final_row(&o, &u, l).d;
    }
    Ok(out)
}

/// The template kernels' equations (the selection's polynomial system, linear in its
/// coefficients c(p)): ∂F/∂(u, λ) from the kernel's own Jacobian code, ∂F/∂p_k as F with the
/// coefficients replaced by ∂c/∂p_k (the coefficient code in forward mode).
pub fn template_jacobian<const P: usize, const C: usize>(
    inputs: &[f64],
    solved: &[f64],
    lambda: f64,
    n_equations: usize,
    coefficients: fn(&[Dual; P]) -> [Dual; C],
    residuals: TemplateResiduals,
) -> Result<EquationJacobian, JacobianError> {
    let p = check_inputs::<P>(inputs).map_err(JacobianError::Input)?;
    let n = solved.len();
    if n + 1 > MAX_TEMPLATE_UNKNOWNS {
        return Err(JacobianError::SolvedLength {
            expected: MAX_TEMPLATE_UNKNOWNS - 1,
            got: n,
        });
    }
    if !lambda.is_finite() || solved.iter().any(|v| !v.is_finite()) {
        return Err(JacobianError::NonFinitePoint);
    }
    let mut u = [0.0; MAX_TEMPLATE_UNKNOWNS];
    u[..n].copy_from_slice(solved);
    u[n] = lambda;
    let mut c = [0.0; MAX_TEMPLATE_COEFFICIENTS];
    for (slot, v) in c.iter_mut().zip(coefficients(&seeded(&p, P))) {
        *slot = v.v;
    }
    let mut out = EquationJacobian::zeros(n_equations, n, P);
    let (f, j) = residuals(&c, &u);
    for i in 0..n_equations {
        out.residual[i] = f[i];
        for k in 0..=n {
            out.d_unknowns[i * (n + 1) + k] = j[i][k];
        }
    }
    for k in 0..P {
        let mut dc = [0.0; MAX_TEMPLATE_COEFFICIENTS];
        for (slot, v) in dc.iter_mut().zip(coefficients(&seeded(&p, k))) {
            *slot = v.d;
        }
        let (df, _) = residuals(&dc, &u);
        for i in 0..n_equations {
            out.d_inputs[i * P + k] = df[i];
        }
    }
    Ok(out)
}

/// Linearisation entry point of an alignment kernel: (inputs in the order of its `inputs`,
/// the unknowns in the order of its `unknowns`: τ, kg·m²) → the Jacobians of (30a–c) there.
/// The equations have no λ: `columns == n_solved`.
pub type AlignmentJacobianFn = fn(&[f64], &[f64]) -> Result<EquationJacobian, JacobianError>;

/// The alignment kernels' equations (30a–c) F(u; p) = ρ'_n1,g1 det M'_g1 − τ ρ'_n1,g2 det M'_g2,
/// linearised: their straight-line code over (p, u) in forward mode, once per input and once per
/// unknown seeded. `Q` is `P + N`.
pub fn alignment_jacobian<const P: usize, const N: usize, const Q: usize>(
    inputs: &[f64],
    solved: &[f64],
    equations: fn(&[Dual; Q]) -> [Dual; N],
) -> Result<EquationJacobian, JacobianError> {
    let p = check_inputs::<P>(inputs).map_err(JacobianError::Input)?;
    let x = check_point::<N>(solved, 0.0)?;
    let point: [f64; Q] = core::array::from_fn(|i| if i < P { p[i] } else { x[i - P] });
    let mut out = EquationJacobian::with_columns(N, N, N, P);
    for k in 0..Q {
        let f = equations(&seeded(&point, k));
        for i in 0..N {
            out.residual[i] = f[i].v;
            if k < P {
                out.d_inputs[i * P + k] = f[i].d;
            } else {
                out.d_unknowns[i * N + k - P] = f[i].d;
            }
        }
    }
    Ok(out)
}
