//! TRA alignment of powertrain and frame (Section 6.1, Eq. 30; Appendix B, Eqs. B1–B9): choose
//! three of τ and the frame's moments and products of inertia so that
//! ρ'_g1 det M'θ_g1 = τ ρ'_g2 det M'θ_g2, which makes the two torque roll axes of Eq. (3) parallel.
//!
//! ρ' det M' is the first column of the adjugate of M'θ (B1–B3), taken here from the cofactors of
//! the matrix itself. In s = 1/τ the conditions adj(M'θ_g2) e1 = s adj(M'θ_g1) e1 are quadratic in
//! every choice of unknowns, so the homotopy of `homotopy` finds all their real solutions.

use std::fmt;
use std::str::FromStr;

use nalgebra::{DVector, Matrix3, Vector3};

use crate::design::homotopy;
use crate::design::polynomial::PolynomialMap;
use crate::model::YAxisChoice;
use crate::transform::TraFrame;

/// One unknown of the alignment: τ or an entry of the frame inertia (kg·m²), named as on the
/// command line. Products of inertia are the physical ones; Eq. (2b) stores them negated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum AlignmentUnknown {
    Tau,
    Ix2,
    Iy2,
    Iz2,
    Ixy2,
    Ixz2,
    Iyz2,
}

impl AlignmentUnknown {
    pub const ALL: [AlignmentUnknown; 7] = [
        AlignmentUnknown::Tau,
        AlignmentUnknown::Ix2,
        AlignmentUnknown::Iy2,
        AlignmentUnknown::Iz2,
        AlignmentUnknown::Ixy2,
        AlignmentUnknown::Ixz2,
        AlignmentUnknown::Iyz2,
    ];

    pub fn name(self) -> &'static str {
        match self {
            AlignmentUnknown::Tau => "tau",
            AlignmentUnknown::Ix2 => "ix2",
            AlignmentUnknown::Iy2 => "iy2",
            AlignmentUnknown::Iz2 => "iz2",
            AlignmentUnknown::Ixy2 => "ixy2",
            AlignmentUnknown::Ixz2 => "ixz2",
            AlignmentUnknown::Iyz2 => "iyz2",
        }
    }
}

impl fmt::Display for AlignmentUnknown {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "`{name}` is not an alignment unknown: expected one of tau, ix2, iy2, iz2, ixy2, ixz2, iyz2"
)]
pub struct UnknownNameError {
    pub name: String,
}

impl FromStr for AlignmentUnknown {
    type Err = UnknownNameError;

    fn from_str(name: &str) -> Result<Self, Self::Err> {
        AlignmentUnknown::ALL
            .into_iter()
            .find(|u| u.name() == name.trim())
            .ok_or_else(|| UnknownNameError {
                name: name.to_string(),
            })
    }
}

/// Moments and (physical) products of inertia of a body in Γ', kg·m².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    pub ix: f64,
    pub iy: f64,
    pub iz: f64,
    pub ixy: f64,
    pub ixz: f64,
    pub iyz: f64,
}

impl Inertia {
    /// Reads the Eq. (2b) matrix (symmetric; the upper triangle is used).
    pub fn from_matrix(m: &Matrix3<f64>) -> Self {
        Self {
            ix: m[(0, 0)],
            iy: m[(1, 1)],
            iz: m[(2, 2)],
            // 0 − x rather than −x: a zero product of inertia stays +0, not −0.
            ixy: 0.0 - m[(0, 1)],
            ixz: 0.0 - m[(0, 2)],
            iyz: 0.0 - m[(1, 2)],
        }
    }

    /// The Eq. (2b) matrix: products of inertia enter negated.
    pub fn matrix(&self) -> Matrix3<f64> {
        #[rustfmt::skip]
        let m = Matrix3::new(
            self.ix, -self.ixy, -self.ixz,
            -self.ixy, self.iy, -self.iyz,
            -self.ixz, -self.iyz, self.iz,
        );
        m
    }

    /// The entry named by an unknown other than τ.
    fn get(&self, u: AlignmentUnknown) -> Option<f64> {
        match u {
            AlignmentUnknown::Tau => None,
            AlignmentUnknown::Ix2 => Some(self.ix),
            AlignmentUnknown::Iy2 => Some(self.iy),
            AlignmentUnknown::Iz2 => Some(self.iz),
            AlignmentUnknown::Ixy2 => Some(self.ixy),
            AlignmentUnknown::Ixz2 => Some(self.ixz),
            AlignmentUnknown::Iyz2 => Some(self.iyz),
        }
    }

    fn set(&mut self, u: AlignmentUnknown, v: f64) {
        match u {
            AlignmentUnknown::Tau => {}
            AlignmentUnknown::Ix2 => self.ix = v,
            AlignmentUnknown::Iy2 => self.iy = v,
            AlignmentUnknown::Iz2 => self.iz = v,
            AlignmentUnknown::Ixy2 => self.ixy = v,
            AlignmentUnknown::Ixz2 => self.ixz = v,
            AlignmentUnknown::Iyz2 => self.iyz = v,
        }
    }

    pub fn is_positive_definite(&self) -> bool {
        self.matrix().cholesky().is_some()
    }
}

/// ρ' det M'θ of Eqs. (B1)–(B3): the first column of adj(M'θ), i.e. the cofactors C_0j of the
/// first row. It is parallel to the TRA direction, the first column of (M'θ)⁻¹ (Eq. 3).
pub fn tra_adjugate_column(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::from_fn(|j, _| {
        let rows = [1, 2];
        let cols: Vec<usize> = (0..3).filter(|c| *c != j).collect();
        let minor = m[(rows[0], cols[0])] * m[(rows[1], cols[1])]
            - m[(rows[0], cols[1])] * m[(rows[1], cols[0])];
        if j % 2 == 0 { minor } else { -minor }
    })
}

/// The angle between the TRA directions (Eq. 3) of two inertia matrices (Γ_cg, kg·m²) in rad:
/// zero when the frame's TRA is aligned with the powertrain's (Eq. 30). atan2 keeps it accurate
/// for nearly parallel axes.
pub fn tra_angle_rad(powertrain: &Matrix3<f64>, frame: &Matrix3<f64>) -> f64 {
    let a = TraFrame::from_inertia(powertrain, YAxisChoice::Horizontal).tra_axis_inertial();
    let b = TraFrame::from_inertia(frame, YAxisChoice::Horizontal).tra_axis_inertial();
    a.cross(&b).norm().atan2(a.dot(&b))
}

/// What to align: the powertrain inertia (fixed), the frame's nominal inertia (the values of the
/// entries that are not solved), τ when it is not solved, and the three unknowns.
#[derive(Debug, Clone, PartialEq)]
pub struct Alignment {
    pub powertrain_inertia_kg_m2: Matrix3<f64>,
    pub frame: Inertia,
    pub tau: Option<f64>,
    pub unknowns: [AlignmentUnknown; 3],
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AlignedFrame {
    pub tau: f64,
    pub frame: Inertia,
    /// Whether the frame inertia is a physical one (positive definite).
    pub positive_definite: bool,
    /// max |ρ'_g1 det M'_g1 − τ ρ'_g2 det M'_g2| relative to |ρ'_g1 det M'_g1|: (B7)–(B9).
    pub residual: f64,
}

/// Why no solution came out: the path tracker's complex and infinite ends, or none at all.
fn no_solution_detail(complex: usize, at_infinity_tau: usize) -> String {
    if complex == 0 && at_infinity_tau == 0 {
        "the equations have no isolated root in these unknowns for this design (they are \
         inconsistent or hold along a whole curve); solve another three"
            .to_string()
    } else {
        format!("{complex} complex, {at_infinity_tau} with τ infinite")
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AlignmentError {
    #[error("`{0}` is listed twice among the unknowns")]
    Repeated(AlignmentUnknown),
    #[error("tau is not among the unknowns, so it needs a value (e.g. --fix tau=1)")]
    TauNotGiven,
    #[error("tau = {0} is out of range: it must be finite and non-zero")]
    TauOutOfRange(f64),
    #[error(
        "`{0}` does not enter (B7)–(B9): the TRA direction, the first column of adj(M'θ), does \
         not depend on it; solve another unknown"
    )]
    DoesNotEnter(AlignmentUnknown),
    #[error(
        "no real solution of (B7)–(B9) for {unknowns}: {}",
        no_solution_detail(*complex, *at_infinity_tau)
    )]
    NoRealSolution {
        unknowns: String,
        complex: usize,
        at_infinity_tau: usize,
    },
}

impl Alignment {
    /// The frame inertia and τ (as s = 1/τ) at a point x of the unknowns.
    fn at(&self, x: &[f64]) -> (Inertia, f64) {
        let mut frame = self.frame;
        let mut s = self.tau.map(|t| 1.0 / t).unwrap_or(f64::NAN);
        for (u, v) in self.unknowns.iter().zip(x) {
            match u {
                AlignmentUnknown::Tau => s = *v,
                _ => frame.set(*u, *v),
            }
        }
        (frame, s)
    }

    /// adj(M'θ_g2) e1 − s adj(M'θ_g1) e1: zero exactly when (B7)–(B9) hold with τ = 1/s.
    fn conditions(&self, x: &[f64]) -> DVector<f64> {
        let (frame, s) = self.at(x);
        let c = tra_adjugate_column(&self.powertrain_inertia_kg_m2);
        let a = tra_adjugate_column(&frame.matrix());
        DVector::from_column_slice((a - c * s).as_slice())
    }

    fn residual(&self, tau: f64, frame: &Inertia) -> f64 {
        let c = tra_adjugate_column(&self.powertrain_inertia_kg_m2);
        let a = tra_adjugate_column(&frame.matrix());
        (c - a * tau).amax() / c.amax()
    }

    /// Every real solution, ascending in τ.
    pub fn solve(&self) -> Result<Vec<AlignedFrame>, AlignmentError> {
        for (i, u) in self.unknowns.iter().enumerate() {
            if self.unknowns[..i].contains(u) {
                return Err(AlignmentError::Repeated(*u));
            }
        }
        let solves_tau = self.unknowns.contains(&AlignmentUnknown::Tau);
        match self.tau {
            _ if solves_tau => {}
            None => return Err(AlignmentError::TauNotGiven),
            Some(t) if !(t.is_finite() && t != 0.0) => {
                return Err(AlignmentError::TauOutOfRange(t));
            }
            Some(_) => {}
        }
        let c = tra_adjugate_column(&self.powertrain_inertia_kg_m2);
        let a = tra_adjugate_column(&self.frame.matrix());
        let inertia_scale = self.frame.matrix().diagonal().abs().mean();
        // τ that matches the (1, 1) cofactors of the nominal frame: a natural size for s = 1/τ.
        let s_nominal = if c[0] != 0.0 && a[0] != 0.0 {
            a[0] / c[0]
        } else {
            1.0
        };
        let center: Vec<f64> = self
            .unknowns
            .iter()
            .map(|u| self.frame.get(*u).unwrap_or(s_nominal))
            .collect();
        let scale: Vec<f64> = self
            .unknowns
            .iter()
            .zip(&center)
            .map(|(u, v)| match u {
                AlignmentUnknown::Tau => s_nominal.abs(),
                _ => v.abs().max(inertia_scale),
            })
            .collect();
        let equations =
            PolynomialMap::from_samples(&|x| self.conditions(x), &center, &scale, 2).normalized();
        for (j, u) in self.unknowns.iter().enumerate() {
            if !equations.depends_on(j) {
                return Err(AlignmentError::DoesNotEnter(*u));
            }
        }
        let mut at_infinity_tau = 0;
        let mut found: Vec<AlignedFrame> = Vec::new();
        let (roots, complex) = homotopy::real_roots(&equations);
        for z in roots {
            let (frame, s) = self.at(&equations.x_of(&z));
            // s = 0 solves adj(M'θ_g2) e1 = 0, a frame inertia with no TRA at all, not τ = ∞.
            // The path tracker lands on it to its accuracy (seen: |s| ≈ 1e-12 |s_nominal|), and
            // |τ| beyond 1e8 times the nominal one would be no design anyway.
            if s.abs() <= 1e-8 * s_nominal.abs() {
                at_infinity_tau += 1;
                continue;
            }
            let tau = 1.0 / s;
            found.push(AlignedFrame {
                tau,
                frame,
                positive_definite: frame.is_positive_definite(),
                residual: self.residual(tau, &frame),
            });
        }
        if found.is_empty() {
            return Err(AlignmentError::NoRealSolution {
                unknowns: self.unknowns.map(|u| u.name()).join(", "),
                complex,
                at_infinity_tau,
            });
        }
        found.sort_by(|a, b| a.tau.total_cmp(&b.tau));
        Ok(found)
    }
}
