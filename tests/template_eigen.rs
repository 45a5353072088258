//! The template kernels' eigen step for small action matrices (the real roots of the
//! characteristic polynomial, eigenvectors as null vectors) against nalgebra's Schur form:
//! the same real eigenvalues, the same count of complex ones, eigenvectors that (A − λI) sends
//! to zero, and the Schur form's reading wherever two eigenvalues are close.

use nalgebra::DMatrix;

use rollaxis::design::template_check::Lcg;
use rollaxis::kernels::{
    RealEigenvalues, SMALL_EIGEN_MAX, action_real_eigenvalues, null_vector, small_real_eigenvalues,
};

/// nalgebra's eigenvalues of `a` (row-major n × n): the real parts of those with |Im| at most
/// 1e-6 of the largest |λ| (and 1), ascending, and the number of the others.
fn schur_reading(a: &[f64], n: usize) -> (Vec<f64>, usize) {
    let m = DMatrix::from_row_slice(n, n, a);
    let e = m.complex_eigenvalues();
    let spread = e.iter().fold(1.0_f64, |s, z| s.max(z.norm()));
    let mut real: Vec<f64> = e
        .iter()
        .filter(|z| z.im.abs() <= 1e-6 * spread)
        .map(|z| z.re)
        .collect();
    real.sort_by(f64::total_cmp);
    let complex = n - real.len();
    (real, complex)
}

fn largest(a: &[f64]) -> f64 {
    a.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

/// ‖(A − λI) v‖ / (‖A‖_max ‖v‖), both norms the largest entry.
fn eigen_residual(a: &[f64], n: usize, lambda: f64, v: &[f64]) -> f64 {
    let r = (0..n)
        .map(|row| {
            let s: f64 = (0..n).map(|c| a[row * n + c] * v[c]).sum::<f64>() - lambda * v[row];
            s.abs()
        })
        .fold(0.0_f64, f64::max);
    r / (largest(a).max(lambda.abs()) * largest(&v[..n]))
}

/// Ours against the Schur form on one matrix: the same real eigenvalues (to `tolerance` of the
/// largest entry), the same complex count, and eigenvectors with a small residual.
fn assert_agrees(a: &[f64], n: usize, e: &RealEigenvalues, tolerance: f64, what: &str) {
    let (reference, complex) = schur_reading(a, n);
    assert_eq!(
        e.n_real,
        reference.len(),
        "{what}: real count {e:?} vs {reference:?}"
    );
    assert_eq!(e.n_complex, complex, "{what}: complex count");
    assert_eq!(e.n_real + e.n_complex, n, "{what}");
    let scale = largest(a);
    for (ours, theirs) in e.values[..e.n_real].iter().zip(&reference) {
        assert!(
            (ours - theirs).abs() <= tolerance * scale,
            "{what}: λ {ours} vs Schur {theirs} (scale {scale})"
        );
        let v = null_vector(a, n, *ours).expect("a simple eigenvalue has a null vector");
        let residual = eigen_residual(a, n, *ours, &v);
        assert!(
            residual <= 1e-12,
            "{what}: ‖(A − λI)v‖ = {residual:e} at λ = {ours}"
        );
    }
}

/// Row-major V diag(λ) V⁻¹ for a random V.
fn with_eigenvalues(rng: &mut Lcg, lambda: &[f64]) -> Vec<f64> {
    let n = lambda.len();
    loop {
        let v = DMatrix::from_fn(n, n, |_, _| rng.uniform(-1.0, 1.0));
        let Some(inverse) = v.clone().try_inverse() else {
            continue;
        };
        if v.norm() * inverse.norm() < 1e3 {
            let a =
                &v * DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(lambda)) * inverse;
            return (0..n * n).map(|k| a[(k / n, k % n)]).collect();
        }
    }
}

#[test]
fn random_matrices_have_the_schur_forms_real_eigenvalues_and_complex_count() {
    let mut rng = Lcg(0x5eed_0004);
    for n in 1..=SMALL_EIGEN_MAX {
        let (mut ours, mut complex) = (0, 0);
        for case in 0..2000 {
            let scale = 10f64.powf(rng.uniform(-3.0, 3.0));
            let a: Vec<f64> = (0..n * n).map(|_| scale * rng.uniform(-1.0, 1.0)).collect();
            let what = format!("n = {n}, case {case}");
            if let Some(e) = small_real_eigenvalues(&a, n) {
                ours += 1;
                complex += e.n_complex;
                assert_agrees(&a, n, &e, 1e-11, &what);
            }
            let e = action_real_eigenvalues(&a, n).expect("the Schur form converges");
            assert_agrees(&a, n, &e, 1e-9, &what);
        }
        // Close eigenvalues (the Schur form's cases) are rare in random matrices.
        assert!(
            ours >= 1950,
            "n = {n}: the polynomial answered only {ours} of 2000"
        );
        if n > 1 {
            assert!(
                complex > 0,
                "n = {n}: no complex pair in 2000 random matrices"
            );
        }
    }
}

#[test]
fn separated_eigenvalues_over_three_decades_are_found_to_the_matrixs_precision() {
    let mut rng = Lcg(0x5eed_0006);
    let mut tested = 0;
    for case in 0..500 {
        let mut lambda: Vec<f64> = (0..4)
            .map(|_| {
                let sign = if rng.uniform(0.0, 1.0) < 0.5 {
                    -1.0
                } else {
                    1.0
                };
                sign * 10f64.powf(rng.uniform(-1.5, 1.5))
            })
            .collect();
        lambda.sort_by(f64::total_cmp);
        // Closer pairs (relative to the largest, as the polynomial resolves them) are the
        // Schur form's: the next test.
        let top = lambda.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        if lambda.windows(2).any(|w| w[1] - w[0] < 1e-2 * top) {
            continue;
        }
        tested += 1;
        let a = with_eigenvalues(&mut rng, &lambda);
        let e = small_real_eigenvalues(&a, 4)
            .unwrap_or_else(|| panic!("case {case}: {lambda:?} are not close"));
        assert_eq!(e.n_real, 4, "case {case}: {lambda:?} → {e:?}");
        let scale = largest(&a);
        for (got, want) in e.values.iter().zip(&lambda) {
            // Backward error of a few ε ‖A‖, amplified by κ(V) < 1e3.
            assert!(
                (got - want).abs() <= 1e-10 * scale,
                "case {case}: λ {got} vs {want} (scale {scale})"
            );
        }
    }
    assert!(tested >= 100, "only {tested} of 500 draws were separated");
}

#[test]
fn near_defective_matrices_take_the_schur_forms_reading() {
    let mut rng = Lcg(0x5eed_0008);
    // A Jordan block of λ = 0.7 split by ±√|ε| (real for ε > 0, a complex pair for ε < 0), next
    // to the eigenvalues −1.3 and 2.1, in a random basis.
    for &epsilon in &[
        1e-16, -1e-16, 1e-12, -1e-12, 1e-9, -1e-9, 1e-4, -1e-4, 1e-2, -1e-2,
    ] {
        for case in 0..50 {
            let v = loop {
                let v = DMatrix::from_fn(4, 4, |_, _| rng.uniform(-1.0, 1.0));
                if v.clone()
                    .try_inverse()
                    .is_some_and(|i| v.norm() * i.norm() < 1e2)
                {
                    break v;
                }
            };
            let mut j = DMatrix::<f64>::zeros(4, 4);
            (j[(0, 0)], j[(0, 1)], j[(1, 0)], j[(1, 1)]) = (0.7, 1.0, epsilon, 0.7);
            (j[(2, 2)], j[(3, 3)]) = (-1.3, 2.1);
            let m = &v * j * v.clone().try_inverse().unwrap();
            let a: Vec<f64> = (0..16).map(|k| m[(k / 4, k % 4)]).collect();
            let what = format!("ε = {epsilon:e}, case {case}");
            let half_gap = epsilon.abs().sqrt();
            match small_real_eigenvalues(&a, 4) {
                Some(e) => {
                    assert!(
                        half_gap > 1e-6,
                        "{what}: a split of {half_gap:e} is not for the polynomial"
                    );
                    assert_eq!(e.n_real, if epsilon > 0.0 { 4 } else { 2 }, "{what}: {e:?}");
                    assert_agrees(&a, 4, &e, 1e-9, &what);
                }
                None => assert!(
                    half_gap < 1e-2,
                    "{what}: a split of {half_gap:e} sent to Schur"
                ),
            }
            // Whichever answered, the reading is the Schur form's.
            let e = action_real_eigenvalues(&a, 4).expect("the Schur form converges");
            let (reference, complex) = schur_reading(&a, 4);
            assert_eq!(
                (e.n_real, e.n_complex),
                (reference.len(), complex),
                "{what}"
            );
        }
    }
}
