//! Vector-valued polynomials of a given total degree, recovered exactly from samples of a function.
//!
//! The decoupling residuals are such polynomials in the unknowns: K e4 carries Eᵀ K E with E linear
//! in the positions (Eq. 9) and K_mi = ℜ K''_mi ℜᵀ linear in the principal stiffnesses (Eq. 5), so
//! degree two in the locations γ and degree three when a stiffness and a location of the same
//! mount are both unknown (k r r terms). The alignment conditions (B7)–(B9) are quadratic in the
//! frame inertia and 1/τ. Sampling the model itself on the simplex lattice {α : |α| ≤ d} gives
//! every coefficient through forward differences (exact for degree ≤ d), so the polynomial is the
//! model's own, not a retyped formula, and it can be evaluated at complex points for continuation.

use std::collections::HashMap;
use std::ops::{Add, Mul};

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// f(x) for x = center + scale ⊙ z, written in the scaled offset z as Σ_α c_α z^α over every
/// monomial of total degree ≤ `degree`.
#[derive(Debug, Clone, PartialEq)]
pub struct PolynomialMap {
    center: Vec<f64>,
    scale: Vec<f64>,
    /// Exponents of each monomial, ascending in total degree (the constant first).
    monomials: Vec<Vec<u8>>,
    /// One row per component, one column per monomial.
    coefficients: DMatrix<f64>,
}

/// Coefficients below this fraction of a component's largest coefficient are rounding, not terms.
const ZERO_COEFFICIENT: f64 = 1e-11;

/// Every exponent vector of `n` variables with total degree ≤ `degree`, ascending in degree.
fn monomials(n: usize, degree: usize) -> Vec<Vec<u8>> {
    let mut all = vec![vec![0u8; n]];
    let mut layer = vec![vec![0u8; n]];
    for _ in 0..degree {
        let mut next: Vec<Vec<u8>> = Vec::new();
        for m in &layer {
            // Raise only at or after the last raised variable: each monomial once.
            let first = m.iter().rposition(|e| *e > 0).unwrap_or(0);
            for j in first..n {
                let mut r = m.clone();
                r[j] += 1;
                next.push(r);
            }
        }
        all.extend(next.iter().cloned());
        layer = next;
    }
    all
}

fn total(m: &[u8]) -> usize {
    m.iter().map(|e| usize::from(*e)).sum()
}

/// Coefficient of x^b in the binomial polynomial C(x, a) = x (x − 1) ⋯ (x − a + 1) / a!.
fn binomial_coefficient(a: u8, b: u8) -> f64 {
    // C(x, a) a! is the falling factorial; its coefficients are signed Stirling numbers s(a, b).
    let mut c = vec![1.0f64];
    for k in 0..a {
        let mut next = vec![0.0; c.len() + 1];
        for (i, v) in c.iter().enumerate() {
            next[i + 1] += v;
            next[i] -= f64::from(k) * v;
        }
        c = next;
    }
    let factorial: f64 = (1..=a).map(f64::from).product();
    c.get(usize::from(b)).copied().unwrap_or(0.0) / factorial
}

fn choose(a: u8, b: u8) -> f64 {
    (0..b).fold(1.0, |acc, i| acc * f64::from(a - i) / f64::from(i + 1))
}

/// Every β ≤ α componentwise.
fn below(alpha: &[u8]) -> Vec<Vec<u8>> {
    let mut out = vec![Vec::new()];
    for &a in alpha {
        out = out
            .into_iter()
            .flat_map(|p| {
                (0..=a).map(move |b| {
                    let mut q = p.clone();
                    q.push(b);
                    q
                })
            })
            .collect();
    }
    out
}

/// z^α for every monomial, from the powers of each variable.
fn monomial_values<T>(monomials: &[Vec<u8>], z: &[T], one: T) -> Vec<T>
where
    T: Copy + Mul<Output = T>,
{
    let degree = monomials.last().map_or(0, |m| total(m));
    let powers: Vec<Vec<T>> = z
        .iter()
        .map(|&v| {
            let mut p = vec![one; degree + 1];
            for k in 1..=degree {
                p[k] = p[k - 1] * v;
            }
            p
        })
        .collect();
    monomials
        .iter()
        .map(|m| {
            m.iter()
                .enumerate()
                .fold(one, |acc, (j, e)| acc * powers[j][usize::from(*e)])
        })
        .collect()
}

/// ∂z^α/∂z_j for every monomial and variable (`[monomial][j]`).
fn monomial_gradients<T>(monomials: &[Vec<u8>], z: &[T], one: T, zero: T) -> Vec<Vec<T>>
where
    T: Copy + Mul<Output = T> + From<f64>,
{
    monomials
        .iter()
        .map(|m| {
            (0..z.len())
                .map(|j| {
                    if m[j] == 0 {
                        return zero;
                    }
                    let mut v = T::from(f64::from(m[j]));
                    for (i, e) in m.iter().enumerate() {
                        let power = if i == j { e - 1 } else { *e };
                        for _ in 0..power {
                            v = v * z[i];
                        }
                    }
                    v * one
                })
                .collect()
        })
        .collect()
}

fn combine<T>(row: impl Iterator<Item = f64>, values: &[T], zero: T) -> T
where
    T: Copy + Add<Output = T> + Mul<Output = T> + From<f64>,
{
    row.zip(values)
        .fold(zero, |acc, (c, v)| acc + T::from(c) * *v)
}

impl PolynomialMap {
    /// Samples `f` at z = α for every α with |α| ≤ `degree` (1 + n + … points: C(n + d, d)) and
    /// recovers its coefficients by forward differences. Exact when `f` has total degree ≤ `degree`.
    pub fn from_samples(
        f: &dyn Fn(&[f64]) -> DVector<f64>,
        center: &[f64],
        scale: &[f64],
        degree: usize,
    ) -> Self {
        let n = center.len();
        let monomials = monomials(n, degree);
        let samples: HashMap<&[u8], DVector<f64>> = monomials
            .iter()
            .map(|alpha| {
                let x: Vec<f64> = (0..n)
                    .map(|j| center[j] + f64::from(alpha[j]) * scale[j])
                    .collect();
                (alpha.as_slice(), f(&x))
            })
            .collect();
        let m = samples[monomials[0].as_slice()].len();
        // Newton form on the lattice: f(z) = Σ_α Δ^α f(0) Π_j C(z_j, α_j).
        let differences: Vec<DVector<f64>> = monomials
            .iter()
            .map(|alpha| {
                below(alpha).iter().fold(DVector::zeros(m), |acc, beta| {
                    let sign = if (total(alpha) - total(beta)).is_multiple_of(2) {
                        1.0
                    } else {
                        -1.0
                    };
                    let weight: f64 = alpha
                        .iter()
                        .zip(beta)
                        .map(|(a, b)| choose(*a, *b))
                        .product();
                    acc + &samples[beta.as_slice()] * (sign * weight)
                })
            })
            .collect();
        let mut coefficients = DMatrix::zeros(m, monomials.len());
        for (a, alpha) in monomials.iter().enumerate() {
            for (b, beta) in monomials.iter().enumerate() {
                if beta.iter().zip(alpha).any(|(b, a)| b > a) {
                    continue;
                }
                let weight: f64 = alpha
                    .iter()
                    .zip(beta)
                    .map(|(a, b)| binomial_coefficient(*a, *b))
                    .product();
                if weight != 0.0 {
                    let column = coefficients.column(b) + &differences[a] * weight;
                    coefficients.set_column(b, &column);
                }
            }
        }
        Self {
            center: center.to_vec(),
            scale: scale.to_vec(),
            monomials,
            coefficients,
        }
    }

    pub fn variables(&self) -> usize {
        self.center.len()
    }

    pub fn components(&self) -> usize {
        self.coefficients.nrows()
    }

    /// The unscaled point x of a scaled offset z.
    pub fn x_of(&self, z: &[f64]) -> Vec<f64> {
        (0..self.variables())
            .map(|j| self.center[j] + self.scale[j] * z[j])
            .collect()
    }

    /// The scaled offset z of a point x.
    pub fn z_of(&self, x: &[f64]) -> Vec<f64> {
        (0..self.variables())
            .map(|j| (x[j] - self.center[j]) / self.scale[j])
            .collect()
    }

    /// W f: the components replaced by linear combinations of them (rows of `w`).
    pub fn combined(&self, w: &DMatrix<f64>) -> Self {
        Self {
            coefficients: w * &self.coefficients,
            ..self.clone()
        }
    }

    /// All coefficients: one row per component, one column per monomial, ascending in degree.
    pub fn coefficients(&self) -> &DMatrix<f64> {
        &self.coefficients
    }

    /// Each component divided by the size of its coefficients (components that are identically
    /// zero are left as they are).
    pub fn normalized(&self) -> Self {
        let mut out = self.clone();
        for mut row in out.coefficients.row_iter_mut() {
            let size = row.amax();
            if size > 0.0 {
                row /= size;
            }
        }
        out
    }

    /// Columns of the monomials of total degree `d`.
    fn columns_of_degree(&self, d: usize) -> Vec<usize> {
        (0..self.monomials.len())
            .filter(|&c| total(&self.monomials[c]) == d)
            .collect()
    }

    /// An equivalent system (an orthogonal recombination of the components, so the same roots) in
    /// which as many components as possible have low degree: fewer continuation paths (Bézout
    /// count). From the top degree down, the components that still reach that degree are
    /// recombined so that as many as possible lose it.
    pub fn degree_separated(&self) -> Self {
        let m = self.components();
        let top = self.monomials.last().map_or(0, |x| total(x));
        let mut current = self.coefficients.clone();
        let mut rows: Vec<usize> = (0..m).collect();
        for d in (2..=top).rev() {
            let columns = self.columns_of_degree(d);
            let block = DMatrix::from_fn(rows.len(), columns.len() + rows.len(), |r, c| {
                columns.get(c).map_or(0.0, |&col| current[(rows[r], col)])
            });
            let svd = block.svd(true, false);
            let Some(u) = svd.u else {
                return self.clone();
            };
            let largest = svd.singular_values.max();
            let sub = DMatrix::from_fn(rows.len(), current.ncols(), |r, c| current[(rows[r], c)]);
            let mixed = u.transpose() * sub;
            for (r, &row) in rows.iter().enumerate() {
                current.set_row(row, &mixed.row(r));
            }
            // Rows beyond the rank of the block have no terms of degree d left.
            let rank = svd
                .singular_values
                .iter()
                .filter(|s| **s > ZERO_COEFFICIENT * largest.max(f64::MIN_POSITIVE))
                .count();
            rows = rows[rank.min(rows.len())..].to_vec();
            if rows.is_empty() {
                break;
            }
        }
        Self {
            coefficients: current,
            ..self.clone()
        }
        .normalized()
    }

    /// Total degree of component k, ignoring rounding-level coefficients.
    pub fn degree(&self, k: usize) -> usize {
        let row = self.coefficients.row(k);
        let tiny = ZERO_COEFFICIENT * row.amax();
        (0..self.monomials.len())
            .filter(|&c| row[c].abs() > tiny)
            .map(|c| total(&self.monomials[c]))
            .max()
            .unwrap_or(0)
    }

    /// Whether any component depends on variable j.
    pub fn depends_on(&self, j: usize) -> bool {
        (0..self.components()).any(|k| {
            let row = self.coefficients.row(k);
            let tiny = ZERO_COEFFICIENT * row.amax();
            (0..self.monomials.len()).any(|c| self.monomials[c][j] > 0 && row[c].abs() > tiny)
        })
    }

    fn eval_generic<T>(&self, z: &[T], one: T, zero: T) -> Vec<T>
    where
        T: Copy + Add<Output = T> + Mul<Output = T> + From<f64>,
    {
        let values = monomial_values(&self.monomials, z, one);
        (0..self.components())
            .map(|k| combine(self.coefficients.row(k).iter().copied(), &values, zero))
            .collect()
    }

    fn jacobian_generic<T>(&self, z: &[T], one: T, zero: T) -> Vec<Vec<T>>
    where
        T: Copy + Add<Output = T> + Mul<Output = T> + From<f64>,
    {
        let gradients = monomial_gradients(&self.monomials, z, one, zero);
        (0..self.components())
            .map(|k| {
                let row = self.coefficients.row(k);
                (0..z.len())
                    .map(|j| {
                        let column: Vec<T> = gradients.iter().map(|g| g[j]).collect();
                        combine(row.iter().copied(), &column, zero)
                    })
                    .collect()
            })
            .collect()
    }

    /// f at the scaled offset z.
    pub fn eval(&self, z: &[f64]) -> DVector<f64> {
        DVector::from_vec(self.eval_generic(z, 1.0, 0.0))
    }

    /// ∂f/∂z at the scaled offset z.
    pub fn jacobian(&self, z: &[f64]) -> DMatrix<f64> {
        let rows = self.jacobian_generic(z, 1.0, 0.0);
        DMatrix::from_fn(self.components(), z.len(), |k, j| rows[k][j])
    }

    /// f at a complex scaled offset z.
    pub fn eval_complex(&self, z: &DVector<Complex64>) -> DVector<Complex64> {
        let one = Complex64::from(1.0);
        DVector::from_vec(self.eval_generic(z.as_slice(), one, Complex64::from(0.0)))
    }

    /// ∂f/∂z at a complex scaled offset z.
    pub fn jacobian_complex(&self, z: &DVector<Complex64>) -> DMatrix<Complex64> {
        let one = Complex64::from(1.0);
        let rows = self.jacobian_generic(z.as_slice(), one, Complex64::from(0.0));
        DMatrix::from_fn(self.components(), z.len(), |k, j| rows[k][j])
    }

    /// The largest sum of the magnitudes of the terms of one component at z: the scale against
    /// which a residual counts as zero.
    pub fn term_size(&self, z: &DVector<Complex64>) -> f64 {
        let magnitude: Vec<f64> = z.iter().map(|c| c.norm()).collect();
        let values = monomial_values(&self.monomials, &magnitude, 1.0);
        (0..self.components())
            .map(|k| {
                combine(
                    self.coefficients.row(k).iter().map(|c| c.abs()),
                    &values,
                    0.0,
                )
            })
            .fold(0.0, f64::max)
    }

    /// The value and the Jacobian with respect to (z0, z) of each component homogenised to `degrees[k]`
    /// (≥ its own degree): z0^d f_k(z / z0), the form that follows roots to infinity.
    pub fn homogeneous(
        &self,
        degrees: &[usize],
        z0: Complex64,
        z: &DVector<Complex64>,
    ) -> (DVector<Complex64>, DMatrix<Complex64>) {
        let n = z.len();
        let one = Complex64::from(1.0);
        let zero = Complex64::from(0.0);
        let values = monomial_values(&self.monomials, z.as_slice(), one);
        let gradients = monomial_gradients(&self.monomials, z.as_slice(), one, zero);
        let mut value = DVector::zeros(self.components());
        let mut jac = DMatrix::zeros(self.components(), n + 1);
        for k in 0..self.components() {
            let d = degrees[k];
            for (c, m) in self.monomials.iter().enumerate() {
                let coefficient = self.coefficients[(k, c)];
                let e = total(m);
                if coefficient == 0.0 || e > d {
                    continue;
                }
                let c0 = Complex64::from(coefficient);
                let power = (d - e) as u32;
                value[k] += c0 * z0.powu(power) * values[c];
                if power > 0 {
                    jac[(k, 0)] +=
                        c0 * Complex64::from(f64::from(power)) * z0.powu(power - 1) * values[c];
                }
                for j in 0..n {
                    jac[(k, j + 1)] += c0 * z0.powu(power) * gradients[c][j];
                }
            }
        }
        (value, jac)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> impl Fn(&[f64]) -> DVector<f64> {
        |x: &[f64]| {
            DVector::from_vec(vec![
                3.0 + 2.0 * x[0] - x[1] * x[2] + 0.5 * x[0] * x[0],
                x[2] * x[2] - 7.0 * x[1],
            ])
        }
    }

    /// k r r terms, as a stiffness and a location of one mount make, plus a pure cube.
    fn cubic() -> impl Fn(&[f64]) -> DVector<f64> {
        |x: &[f64]| {
            DVector::from_vec(vec![
                x[0] * x[1] * x[1] - 2.0 * x[2] + 0.25,
                x[2] * x[2] * x[2] - x[0] * x[1] + 4.0 * x[1] * x[2] * x[0],
            ])
        }
    }

    #[test]
    fn recovers_a_quadratic_exactly_away_from_the_samples() {
        let f = sample();
        let q = PolynomialMap::from_samples(&f, &[0.3, -1.0, 2.0], &[0.5, 2.0, 1.5], 2);
        for x in [[1.7, 0.2, -3.0], [-10.0, 4.0, 0.25]] {
            let z = q.z_of(&x);
            let direct = f(&x);
            assert!((q.eval(&z) - &direct).amax() <= 1e-12 * direct.amax());
            let back = q.x_of(&z);
            assert!(back.iter().zip(x).all(|(a, b)| (a - b).abs() < 1e-12));
            let zc = DVector::from_iterator(3, z.iter().map(|v| Complex64::new(*v, 0.0)));
            let fc = q.eval_complex(&zc);
            assert!(
                fc.iter()
                    .zip(direct.iter())
                    .all(|(c, r)| (c.re - r).abs() < 1e-9)
            );
        }
        assert_eq!(q.degree(0), 2);
        assert_eq!(q.degree(1), 2);
        assert!(q.depends_on(0) && q.depends_on(1) && q.depends_on(2));
    }

    #[test]
    fn recovers_a_cubic_exactly_and_a_quadratic_sample_of_it_does_not() {
        let f = cubic();
        let q = PolynomialMap::from_samples(&f, &[0.1, -0.4, 0.7], &[2.0, 0.5, 1.0], 3);
        for x in [[1.3, -2.2, 0.4], [-3.0, 0.9, 2.5]] {
            let direct = f(&x);
            assert!((q.eval(&q.z_of(&x)) - &direct).amax() <= 1e-11 * direct.amax());
        }
        assert_eq!((q.degree(0), q.degree(1)), (3, 3));
        let low = PolynomialMap::from_samples(&f, &[0.1, -0.4, 0.7], &[2.0, 0.5, 1.0], 2);
        let x = [1.3, -2.2, 0.4];
        assert!((low.eval(&low.z_of(&x)) - f(&x)).amax() > 1e-3);
    }

    #[test]
    fn jacobian_and_homogeneous_form_match_the_polynomial() {
        let q = PolynomialMap::from_samples(&cubic(), &[0.0; 3], &[1.0; 3], 3);
        let z = [0.4, -0.7, 1.1];
        let jac = q.jacobian(&z);
        let h = 1e-6;
        for j in 0..3 {
            let mut p = z;
            let mut m = z;
            p[j] += h;
            m[j] -= h;
            let column = (q.eval(&p) - q.eval(&m)) / (2.0 * h);
            assert!((column - jac.column(j)).amax() < 1e-8);
        }
        // z0^d f(z / z0) at z0 = 1 is f itself, at z0 = 2 it is 2^d f(z / 2).
        let zc = DVector::from_iterator(3, z.iter().map(|v| Complex64::new(*v, 0.0)));
        let (value, _) = q.homogeneous(&[3, 3], Complex64::from(2.0), &zc);
        let half = q.eval(&[0.2, -0.35, 0.55]) * 8.0;
        assert!(
            value
                .iter()
                .zip(half.iter())
                .all(|(a, b)| (a.re - b).abs() < 1e-12)
        );
    }

    #[test]
    fn monomials_are_each_counted_once() {
        let m = monomials(3, 3);
        assert_eq!(m.len(), 20);
        for (i, a) in m.iter().enumerate() {
            assert!(!m[..i].contains(a));
        }
    }
}
