//! Natural modes of the coupled system (Eq. 15) and of the two decoupled sub-systems (Eqs. 10, 13),
//! with the kinetic energy distribution that measures how decoupled each mode is.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use crate::assembly::{Assembled, COUPLED_DOF_LABELS};

/// Index of θx (roll about the TRA) within one body's six DOF.
const ROLL_DOF: usize = 3;

#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    pub frequency_hz: f64,
    /// λ = ω²; never negative (see [`ModalAnalysis`]).
    pub eigenvalue_rad2_per_s2: f64,
    /// φ with φᵀ M φ = 1; its largest-magnitude entry is positive, to make the sign reproducible.
    pub shape: DVector<f64>,
    /// Kinetic energy share of each DOF, 100 φ_j (M φ)_j / φᵀ M φ. The shares sum to 100; with
    /// products of inertia an individual share can be slightly negative.
    pub energy_percent: Vec<f64>,
}

/// The modes of K φ = λ M φ, ascending in frequency.
///
/// K is positive semi-definite by construction (sums of Gᵀ K_mi G with positive mount
/// stiffnesses), so a negative λ can only be round-off around a rigid-body mode: it is clamped
/// to zero, which keeps frequencies and responses free of NaN.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalAnalysis {
    pub dof_labels: Vec<&'static str>,
    pub modes: Vec<Mode>,
    /// The mode dominated by roll about the TRA of the first body listed: the mode with the
    /// largest θx energy share, provided θx is also that mode's largest share; otherwise `None`.
    pub tra_roll_mode: Option<usize>,
}

/// λ at or below this fraction of the largest λ is a rigid-body mode: round-off leaves such a λ
/// near 1e-16 λ_max, while a physical mode this low would be 10⁻⁵ of the highest frequency.
const RIGID_BODY_RELATIVE_EIGENVALUE: f64 = 1e-10;

impl ModalAnalysis {
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.modes.iter().map(|m| m.frequency_hz).collect()
    }

    /// The number of rigid-body modes: motions no mount or wheel spring resists, e.g. a frame on
    /// vertical-only wheel springs sliding and yawing in the horizontal plane. With one, K is
    /// singular and the static (0 Hz) response is not unique.
    pub fn rigid_body_modes(&self) -> usize {
        let largest = self
            .modes
            .iter()
            .map(|m| m.eigenvalue_rad2_per_s2)
            .fold(0.0, f64::max);
        self.modes
            .iter()
            .filter(|m| m.eigenvalue_rad2_per_s2 <= RIGID_BODY_RELATIVE_EIGENVALUE * largest)
            .count()
    }
}

/// The 12-DOF coupled system, M and K of Eq. (15b,c).
///
/// # Panics
/// If M is not positive definite, which a validated `System` rules out.
pub fn coupled(a: &Assembled) -> ModalAnalysis {
    solve(
        DMatrix::from_column_slice(12, 12, a.m.as_slice()),
        DMatrix::from_column_slice(12, 12, a.k.as_slice()),
        COUPLED_DOF_LABELS.to_vec(),
    )
}

/// The powertrain on a rigid frame: M_g1 and K_g1 (Eq. 10), the model of condition (16a).
///
/// # Panics
/// As [`coupled`].
pub fn powertrain_on_rigid_frame(a: &Assembled) -> ModalAnalysis {
    solve(
        DMatrix::from_column_slice(6, 6, a.m_g1.as_slice()),
        DMatrix::from_column_slice(6, 6, a.k_g1.as_slice()),
        COUPLED_DOF_LABELS[..6].to_vec(),
    )
}

/// The frame with the powertrain held still: M_g2 and K_g2 = K_g2,m + K_g2,b (Eq. 13), plus the
/// wheel springs K_g2,s of a suspension.
///
/// # Panics
/// As [`coupled`].
pub fn frame_with_powertrain_blocked(a: &Assembled) -> ModalAnalysis {
    solve(
        DMatrix::from_column_slice(6, 6, a.m_g2.as_slice()),
        DMatrix::from_column_slice(6, 6, a.k_g2().as_slice()),
        COUPLED_DOF_LABELS[6..].to_vec(),
    )
}

/// Reduces K φ = λ M φ to the standard symmetric problem with M = L Lᵀ: (L⁻¹ K L⁻ᵀ) y = λ y,
/// φ = L⁻ᵀ y. The eigenvectors y are orthonormal, so the φ come out mass-normalised.
fn solve(m: DMatrix<f64>, k: DMatrix<f64>, dof_labels: Vec<&'static str>) -> ModalAnalysis {
    let n = m.nrows();
    let l = match m.clone().cholesky() {
        Some(cholesky) => cholesky.l(),
        None => panic!("mass matrix is not positive definite; validate the System first"),
    };
    let l_inv = match l.solve_lower_triangular(&DMatrix::identity(n, n)) {
        Some(l_inv) => l_inv,
        None => panic!("mass matrix is not positive definite; validate the System first"),
    };
    let a = &l_inv * k * l_inv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let eigen = SymmetricEigen::new(a);

    let mut modes: Vec<Mode> = (0..n)
        .map(|j| {
            let lambda = eigen.eigenvalues[j].max(0.0);
            let shape = oriented(l_inv.tr_mul(&eigen.eigenvectors.column(j)));
            Mode {
                frequency_hz: lambda.sqrt() / std::f64::consts::TAU,
                eigenvalue_rad2_per_s2: lambda,
                energy_percent: energy_percent(&m, &shape),
                shape,
            }
        })
        .collect();
    modes.sort_by(|a, b| {
        a.eigenvalue_rad2_per_s2
            .total_cmp(&b.eigenvalue_rad2_per_s2)
    });
    let tra_roll_mode = roll_mode(&modes);
    ModalAnalysis {
        dof_labels,
        modes,
        tra_roll_mode,
    }
}

fn oriented(shape: DVector<f64>) -> DVector<f64> {
    let largest = shape.iamax();
    if shape[largest] < 0.0 { -shape } else { shape }
}

fn energy_percent(m: &DMatrix<f64>, shape: &DVector<f64>) -> Vec<f64> {
    let m_phi = m * shape;
    let total = shape.dot(&m_phi);
    shape
        .iter()
        .zip(m_phi.iter())
        .map(|(phi, m_phi)| 100.0 * phi * m_phi / total)
        .collect()
}

fn roll_mode(modes: &[Mode]) -> Option<usize> {
    let roll_share = |mode: &Mode| mode.energy_percent[ROLL_DOF];
    let (index, mode) = modes
        .iter()
        .enumerate()
        .max_by(|(_, a), (_, b)| roll_share(a).total_cmp(&roll_share(b)))?;
    let dominant = mode
        .energy_percent
        .iter()
        .all(|&share| share <= roll_share(mode));
    dominant.then_some(index)
}
