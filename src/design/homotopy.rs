//! Every isolated root of a square polynomial system (the decoupling residuals: degree two or
//! three), by total-degree homotopy continuation.
//!
//! H(w, t) = (1 − t) g G(w) + t F(w) with G_i = z_i^{d_i} − z0^{d_i} (d_i the degree of F_i) starts
//! from the ∏ d_i known roots of G and follows each to t = 1. With a generic complex g no path
//! meets a singularity for t < 1, so the endpoints include every isolated root of F (Bézout).
//! The system is homogenised, w = (z0, z) on a random affine chart, so that roots escaping to
//! infinity end at z0 = 0 on a bounded path instead of running off. This is what lets the solvers
//! report *all* real roots instead of the ones some starting guess happened to reach.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use crate::design::polynomial::PolynomialMap;

/// The "gamma trick" constant: any complex number off the real axis avoids singular paths with
/// probability one; a fixed value keeps runs reproducible.
const GAMMA_ANGLE_RAD: f64 = 2.170_112_934;

/// |z0| below this fraction of |w|: the path is heading to a root at infinity (z is scaled to
/// order one, so a finite root this far out is no design).
const AT_INFINITY: f64 = 1e-7;

/// Newton from a path's end may refine it, not go somewhere else: a larger total move means the
/// end was no root.
const POLISH_REACH: f64 = 1e-4;

/// Residual, relative to the largest term of F at z, above which a path's end is not a root.
const ROOT_TOLERANCE: f64 = 1e-9;

/// Two endpoints closer than this (relative) are the same root.
const SAME_ROOT: f64 = 1e-8;

const MIN_STEP: f64 = 1e-13;

/// A root of F found at the end of a path, polished by Newton's method on F.
#[derive(Debug, Clone, PartialEq)]
pub struct Root {
    pub z: DVector<Complex64>,
    /// max |F_i(z)| after polishing (F as given, e.g. normalised).
    pub residual: f64,
}

impl Root {
    /// Largest imaginary part relative to the size of z.
    pub fn imaginary_part(&self) -> f64 {
        let size = 1.0 + self.z.iter().map(|c| c.norm()).fold(0.0, f64::max);
        self.z.iter().map(|c| c.im.abs()).fold(0.0, f64::max) / size
    }
}

/// The distinct finite roots of the square system `f` (as many components as variables).
///
/// A simple root is the end of exactly one path; if one is reached twice a path jumped onto
/// another, and every path is tracked again with smaller steps.
pub fn roots(system: &PolynomialMap) -> Vec<Root> {
    let f = &system.degree_separated();
    let n = f.variables();
    let degrees: Vec<usize> = (0..f.components()).map(|k| f.degree(k)).collect();
    if f.components() != n || degrees.contains(&0) {
        return Vec::new();
    }
    let h = Homotopy::new(f, &degrees);
    let starts = start_points(&degrees);
    let mut max_step = 0.1;
    loop {
        let ends: Vec<Root> = starts
            .iter()
            .filter_map(|z| h.track(h.on_chart(z), max_step))
            .map(|w| h.affine(&w))
            .filter_map(|z| polish(f, z))
            .filter(|r| r.residual <= ROOT_TOLERANCE * f.term_size(&r.z))
            .collect();
        let mut distinct: Vec<Root> = Vec::new();
        let mut jumped = false;
        for r in ends {
            match distinct.iter().find(|d| same(&d.z, &r.z)) {
                Some(d) => jumped |= is_simple(f, &d.z),
                None => distinct.push(r),
            }
        }
        if !jumped || max_step < 1e-3 {
            return distinct;
        }
        max_step *= 0.25;
    }
}

/// A root whose imaginary part is below this (relative to its size) is real.
const REAL_TOLERANCE: f64 = 1e-7;

/// The real roots among [`roots`], polished by Newton's method in real arithmetic (so no trace
/// of an imaginary part is left), and the number of complex roots.
pub fn real_roots(f: &PolynomialMap) -> (Vec<Vec<f64>>, usize) {
    let mut complex = 0;
    let mut real = Vec::new();
    for root in roots(f) {
        if root.imaginary_part() > REAL_TOLERANCE {
            complex += 1;
            continue;
        }
        let mut z: Vec<f64> = root.z.iter().map(|c| c.re).collect();
        for _ in 0..3 {
            let Some(dz) = f.jacobian(&z).lu().solve(&(-f.eval(&z))) else {
                break;
            };
            for (v, d) in z.iter_mut().zip(dz.iter()) {
                *v += d;
            }
        }
        real.push(z);
    }
    (real, complex)
}

fn same(a: &DVector<Complex64>, b: &DVector<Complex64>) -> bool {
    (a - b).norm() <= SAME_ROOT * (1.0 + a.norm())
}

fn is_simple(f: &PolynomialMap, z: &DVector<Complex64>) -> bool {
    let sv = f.jacobian_complex(z).singular_values();
    sv.min() > 1e-8 * sv.max()
}

/// Every combination of d_i-th roots of unity.
fn start_points(degrees: &[usize]) -> Vec<DVector<Complex64>> {
    let mut points = vec![Vec::new()];
    for &d in degrees {
        let unity: Vec<Complex64> = (0..d)
            .map(|k| Complex64::from_polar(1.0, std::f64::consts::TAU * k as f64 / d as f64))
            .collect();
        points = points
            .into_iter()
            .flat_map(|p| {
                unity.iter().map(move |u| {
                    let mut q = p.clone();
                    q.push(*u);
                    q
                })
            })
            .collect();
    }
    points.into_iter().map(DVector::from_vec).collect()
}

struct Homotopy<'a> {
    f: &'a PolynomialMap,
    degrees: &'a [usize],
    g: Complex64,
    /// The affine chart a·w = 1.
    chart: DVector<Complex64>,
}

impl<'a> Homotopy<'a> {
    fn new(f: &'a PolynomialMap, degrees: &'a [usize]) -> Self {
        let n = f.variables();
        let chart = DVector::from_fn(n + 1, |i, _| {
            Complex64::from_polar(1.0, 0.7 + 2.3 * i as f64) / ((n + 1) as f64).sqrt()
        });
        Self {
            f,
            degrees,
            g: Complex64::from_polar(1.0, GAMMA_ANGLE_RAD),
            chart,
        }
    }

    /// (1, z) scaled onto the chart.
    fn on_chart(&self, z: &DVector<Complex64>) -> DVector<Complex64> {
        let w = DVector::from_iterator(
            z.len() + 1,
            std::iter::once(Complex64::from(1.0)).chain(z.iter().copied()),
        );
        let s = self.chart.dot(&w);
        w / s
    }

    /// z = w_z / z0 (the tracker has dropped paths with z0 → 0).
    fn affine(&self, w: &DVector<Complex64>) -> DVector<Complex64> {
        let z0 = w[0];
        w.rows(1, w.len() - 1).map(|c| c / z0)
    }

    /// G and its Jacobian with respect to w.
    fn start(&self, w: &DVector<Complex64>) -> (DVector<Complex64>, DMatrix<Complex64>) {
        let n = w.len() - 1;
        let mut value = DVector::zeros(n);
        let mut jac = DMatrix::zeros(n, n + 1);
        for i in 0..n {
            let d = self.degrees[i] as u32;
            let df = Complex64::from(f64::from(d));
            value[i] = w[i + 1].powu(d) - w[0].powu(d);
            jac[(i, 0)] = -df * w[0].powu(d - 1);
            jac[(i, i + 1)] = df * w[i + 1].powu(d - 1);
        }
        (value, jac)
    }

    /// H(w, t) with the chart equation last, its Jacobian in w, and ∂H/∂t.
    fn at(
        &self,
        w: &DVector<Complex64>,
        t: f64,
    ) -> (DVector<Complex64>, DMatrix<Complex64>, DVector<Complex64>) {
        let n = w.len() - 1;
        let (g_value, g_jac) = self.start(w);
        let (f_value, f_jac) = self
            .f
            .homogeneous(self.degrees, w[0], &w.rows(1, n).into_owned());
        let s = self.g * (1.0 - t);
        let tt = Complex64::from(t);
        let mut value = DVector::zeros(n + 1);
        let mut jac = DMatrix::zeros(n + 1, n + 1);
        let mut d_t = DVector::zeros(n + 1);
        value
            .rows_mut(0, n)
            .copy_from(&(&g_value * s + &f_value * tt));
        value[n] = self.chart.dot(w) - Complex64::from(1.0);
        jac.view_mut((0, 0), (n, n + 1))
            .copy_from(&(g_jac * s + f_jac * tt));
        jac.set_row(n, &self.chart.transpose());
        d_t.rows_mut(0, n).copy_from(&(f_value - g_value * self.g));
        (value, jac, d_t)
    }

    /// dw/dt = −H_w⁻¹ H_t along the path.
    fn tangent(&self, w: &DVector<Complex64>, t: f64) -> Option<DVector<Complex64>> {
        let (_, jac, d_t) = self.at(w, t);
        jac.lu().solve(&(-d_t))
    }

    /// Newton on H(·, t); `Some` only when it converges within three contracting steps, the test
    /// that keeps a step from landing on a neighbouring path.
    fn correct(&self, mut w: DVector<Complex64>, t: f64) -> Option<DVector<Complex64>> {
        let mut previous = f64::INFINITY;
        for _ in 0..3 {
            let (value, jac, _) = self.at(&w, t);
            let dw = jac.lu().solve(&(-value))?;
            let size = dw.norm();
            if size > 0.5 * previous {
                return None;
            }
            w += &dw;
            if size <= 1e-11 * w.norm() {
                return Some(w);
            }
            previous = size;
        }
        None
    }

    fn predict(&self, w: &DVector<Complex64>, t: f64, dt: f64) -> Option<DVector<Complex64>> {
        let half = Complex64::from(0.5 * dt);
        let full = Complex64::from(dt);
        let two = Complex64::from(2.0);
        let k1 = self.tangent(w, t)?;
        let k2 = self.tangent(&(w + &k1 * half), t + 0.5 * dt)?;
        let k3 = self.tangent(&(w + &k2 * half), t + 0.5 * dt)?;
        let k4 = self.tangent(&(w + &k3 * full), t + dt)?;
        Some(w + (k1 + k2 * two + k3 * two + k4) * Complex64::from(dt / 6.0))
    }

    /// Follows one path from t = 0 to t = 1 with a fourth-order Runge–Kutta predictor and a
    /// Newton corrector, halving the step on any doubt.
    fn track(&self, mut w: DVector<Complex64>, max_step: f64) -> Option<DVector<Complex64>> {
        let mut t = 0.0;
        let mut dt: f64 = 0.25 * max_step;
        let mut successes = 0;
        while t < 1.0 {
            dt = dt.min(1.0 - t).min(max_step);
            let step = self
                .predict(&w, t, dt)
                .filter(|p| (p - &w).norm() <= 0.1 * w.norm())
                .and_then(|p| self.correct(p, t + dt));
            match step {
                Some(next) => {
                    w = next;
                    t = if dt >= 1.0 - t { 1.0 } else { t + dt };
                    successes += 1;
                    if successes >= 3 {
                        dt *= 2.0;
                        successes = 0;
                    }
                }
                None => {
                    dt *= 0.5;
                    successes = 0;
                    if dt < MIN_STEP {
                        // A singular endpoint slows the corrector; Newton on F finishes the job.
                        break;
                    }
                }
            }
            let finite = w.iter().all(|c| c.re.is_finite() && c.im.is_finite());
            if !finite || w[0].norm() < AT_INFINITY * w.norm() {
                return None;
            }
        }
        Some(w)
    }
}

/// Newton on F itself from the path's end (quadratic convergence at a simple root, linear at a
/// multiple one, hence the generous iteration count); `None` if it had to go far.
fn polish(f: &PolynomialMap, start: DVector<Complex64>) -> Option<Root> {
    let mut z = start.clone();
    let residual = |z: &DVector<Complex64>| {
        f.eval_complex(z)
            .iter()
            .map(|c| c.norm())
            .fold(0.0, f64::max)
    };
    let mut best = residual(&z);
    for _ in 0..60 {
        let Some(dz) = f.jacobian_complex(&z).lu().solve(&(-f.eval_complex(&z))) else {
            break;
        };
        let next = &z + &dz;
        let r = residual(&next);
        if !(r.is_finite() && r <= best) {
            break;
        }
        z = next;
        best = r;
        if dz.norm() <= 1e-15 * (1.0 + z.norm()) {
            break;
        }
    }
    ((&z - &start).norm() <= POLISH_REACH * (1.0 + start.norm()))
        .then_some(Root { z, residual: best })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (x − 1)(x − 2) = 0, (y + 3) x − 2 y = 0: x = 1 gives y = 3; x = 2 leaves 6 = 0, so that
    /// branch of the Bézout count lies at infinity.
    #[test]
    fn finds_the_roots_of_a_small_system_and_drops_the_ones_at_infinity() {
        let f = |x: &[f64]| {
            DVector::from_vec(vec![
                (x[0] - 1.0) * (x[0] - 2.0),
                (x[1] + 3.0) * x[0] - 2.0 * x[1],
            ])
        };
        let q = PolynomialMap::from_samples(&f, &[0.0, 0.0], &[1.0, 1.0], 2);
        let found = roots(&q);
        assert_eq!(found.len(), 1, "{found:?}");
        let r = &found[0];
        assert!(r.residual < 1e-12, "{r:?}");
        assert!(r.imaginary_part() < 1e-9);
        let x = q.x_of(&[r.z[0].re, r.z[1].re]);
        assert!(
            (x[0] - 1.0).abs() < 1e-9 && (x[1] - 3.0).abs() < 1e-9,
            "{x:?}"
        );
    }

    /// F_i = (a_i·x − b_i)(c_i·x − d_i): each of the 2³ choices of one factor per equation is a
    /// linear system, so all eight roots are known independently of the homotopy.
    #[test]
    fn finds_all_bezout_roots_of_a_product_system() {
        let coefficient = |k: usize| ((k as f64) * 1.618 + 0.3).sin() * 2.0;
        // Diagonally dominant rows, so that every mix of rows of a and c is regular.
        let dominant = |offset: usize, diagonal: f64| {
            DMatrix::from_fn(3, 3, move |i, j| {
                0.4 * coefficient(offset + 3 * i + j) + if i == j { diagonal } else { 0.0 }
            })
        };
        let a = dominant(0, 2.5);
        let c = dominant(40, -2.5);
        let b = DVector::from_fn(3, |i, _| coefficient(90 + i));
        let d = DVector::from_fn(3, |i, _| coefficient(95 + i));
        let f = {
            let (a, b, c, d) = (a.clone(), b.clone(), c.clone(), d.clone());
            move |x: &[f64]| {
                let x = DVector::from_column_slice(x);
                let left = &a * &x - &b;
                let right = &c * &x - &d;
                left.component_mul(&right)
            }
        };
        let q = PolynomialMap::from_samples(&f, &[0.0; 3], &[1.0; 3], 2);
        let found = roots(&q);
        assert_eq!(found.len(), 8);
        for choice in 0..8usize {
            let pick = |m: &DMatrix<f64>, n: &DMatrix<f64>, i: usize| {
                if choice >> i & 1 == 0 {
                    m.row(i).into_owned()
                } else {
                    n.row(i).into_owned()
                }
            };
            let rows: Vec<_> = (0..3).map(|i| pick(&a, &c, i)).collect();
            let m = DMatrix::from_rows(&rows);
            let rhs = DVector::from_fn(3, |i, _| if choice >> i & 1 == 0 { b[i] } else { d[i] });
            let x = m.lu().solve(&rhs).expect("regular");
            let hit = found.iter().any(|r| {
                r.imaginary_part() < 1e-9
                    && (0..3).all(|i| (r.z[i].re - x[i]).abs() <= 1e-9 * (1.0 + x.amax()))
            });
            assert!(hit, "root {x} of choice {choice} not found");
        }
    }

    /// (x − 1)(x − 2)(x + ½) = 0, y = x² − 1: a cubic (as a stiffness times two lever arms makes)
    /// with three roots known in closed form, and three of the six Bézout paths at infinity.
    #[test]
    fn finds_the_roots_of_a_cubic_system() {
        let f = |x: &[f64]| {
            DVector::from_vec(vec![
                (x[0] - 1.0) * (x[0] - 2.0) * (x[0] + 0.5),
                x[1] - x[0] * x[0] + 1.0,
            ])
        };
        let q = PolynomialMap::from_samples(&f, &[0.2, 0.1], &[1.0, 1.0], 3);
        let (real, complex) = real_roots(&q);
        assert_eq!((real.len(), complex), (3, 0), "{real:?}");
        for x in [1.0, 2.0, -0.5] {
            let hit = real.iter().any(|z| {
                let p = q.x_of(z);
                (p[0] - x).abs() < 1e-10 && (p[1] - (x * x - 1.0)).abs() < 1e-10
            });
            assert!(hit, "root x = {x} not found in {real:?}");
        }
    }

    /// x² + y² = 4, x y = 1 has four real roots; x² + y² = 1, x y = 1 has four complex ones.
    #[test]
    fn tells_real_from_complex_roots() {
        for (radius2, real) in [(4.0, 4), (1.0, 0)] {
            let f = move |x: &[f64]| {
                DVector::from_vec(vec![x[0] * x[0] + x[1] * x[1] - radius2, x[0] * x[1] - 1.0])
            };
            let q = PolynomialMap::from_samples(&f, &[0.1, -0.2], &[1.0, 1.0], 2);
            let found = roots(&q);
            assert_eq!(found.len(), 4);
            let real_count = found.iter().filter(|r| r.imaginary_part() < 1e-9).count();
            assert_eq!(real_count, real);
            assert!(found.iter().all(|r| r.residual < 1e-12));
        }
    }
}
