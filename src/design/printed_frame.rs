//! The frame condition of Section 6.2 as printed, Eqs. (31a–e), typed in from the print as an
//! expression of its own: the sums over the frame mounts of k_y, k_z, k_yz and r_g2,bi, and the
//! known column K^n4_g2,m of the powertrain mounts (Eq. 11) on the right-hand sides.
//!
//! The print's (31a, b) carry K^24_g2,m and K^34_g2,m with the sign opposite to the model's
//! (`generated/DERIVATION.md` §6); (31c–e) agree with it. The print writes the frame mounts in the
//! mounting plane (k_xy = k_xz = 0) on a frame held by its mounts alone, and has no x row.

use nalgebra::Vector6;

use crate::assembly::{Assembled, ResolvedFrameMount, ResolvedSuspension};

/// Frame mounts whose k_xy, k_xz exceed this fraction of their largest entry are outside the
/// mounting plane the print assumes.
const MOUNTING_PLANE_TOLERANCE: f64 = 1e-12;

/// Why the printed (31a–e) do not describe a design.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PrintedFrameError {
    #[error(
        "the printed frame condition (31a–e) holds for frame mounts in the mounting plane \
         (k_xy = k_xz = 0), but frame mount {mount} has k_xy = {k_xy:.4e} N/m, k_xz = \
         {k_xz:.4e} N/m: use --frame-condition derived"
    )]
    NotMountingPlane { mount: usize, k_xy: f64, k_xz: f64 },
    #[error(
        "the printed frame condition (31a–e) has the frame on its mounts alone, but the design \
         has {0} wheel suspension entries: use --frame-condition derived"
    )]
    Suspension(usize),
}

/// Refuses a design the printed equations do not describe.
pub fn applicable(
    frame_mounts: &[ResolvedFrameMount],
    suspension: &[ResolvedSuspension],
) -> Result<(), PrintedFrameError> {
    if !suspension.is_empty() {
        return Err(PrintedFrameError::Suspension(suspension.len()));
    }
    for (i, m) in frame_mounts.iter().enumerate() {
        let k = &m.k_tra_n_per_m;
        let (k_xy, k_xz) = (k[(0, 1)], k[(0, 2)]);
        if k_xy.abs().max(k_xz.abs()) > MOUNTING_PLANE_TOLERANCE * k.abs().max() {
            return Err(PrintedFrameError::NotMountingPlane {
                mount: i + 1,
                k_xy,
                k_xz,
            });
        }
    }
    Ok(())
}

/// The frame-mount sums of the left-hand sides of (31a–e), each with its terms' size.
fn sums(a: &Assembled) -> ([f64; 5], [f64; 5]) {
    let mut sum = [0.0; 5];
    let mut size = [0.0; 5];
    for m in &a.frame_mounts {
        let k = &m.k_tra_n_per_m;
        let (ky, kz, kyz) = (k[(1, 1)], k[(2, 2)], k[(1, 2)]);
        let (rx, ry, rz) = (m.r_g2_m.x, m.r_g2_m.y, m.r_g2_m.z);
        let terms: [&[f64]; 5] = [
            &[ky * rz, -kyz * ry],
            &[-kz * ry, kyz * rz],
            &[ky * rz * rz, kz * ry * ry, -2.0 * kyz * ry * rz],
            &[kyz * rx * rz, -kz * rx * ry],
            &[kyz * rx * ry, -ky * rx * rz],
        ];
        for (row, t) in terms.iter().enumerate() {
            sum[row] += t.iter().sum::<f64>();
            size[row] += t.iter().map(|v| v.abs()).sum::<f64>();
        }
    }
    (sum, size)
}

/// I_x2, I_x'y'-type products I_xy2, I_xz2 of the frame in Γ_TRA (Eq. 2b layout: M_θ holds the
/// products negated).
fn frame_inertia(a: &Assembled) -> [f64; 3] {
    [a.m_g2[(3, 3)], -a.m_g2[(3, 4)], -a.m_g2[(3, 5)]]
}

/// (31a–e) as printed, left side minus right side at λ:
///
/// (31a) Σ (k_y r_z − k_yz r_y) + K^24_g2,m, (31b) Σ (−k_z r_y + k_yz r_z) + K^34_g2,m,
/// (31c) Σ (k_y r_z² + k_z r_y² − 2 k_yz r_y r_z) − λ I_x2 + K^44_g2,m,
/// (31d) Σ (k_yz r_x r_z − k_z r_x r_y) + λ I_xy2 + K^54_g2,m,
/// (31e) Σ (k_yz r_x r_y − k_y r_x r_z) + λ I_xz2 + K^64_g2,m,
/// with r = r_g2,bi and the sums over the frame mounts.
pub fn residuals(a: &Assembled, lambda: f64) -> [f64; 5] {
    let (sum, _) = sums(a);
    let [ix, ixy, ixz] = frame_inertia(a);
    let known = |row: usize| a.k_g2_m[(row, 3)];
    [
        sum[0] + known(1),
        sum[1] + known(2),
        sum[2] - lambda * ix + known(3),
        sum[3] + lambda * ixy + known(4),
        sum[4] + lambda * ixz + known(5),
    ]
}

/// Size of the terms of each printed equation at λ: the scale its residual is relative to.
fn term_sizes(a: &Assembled, lambda: f64) -> [f64; 5] {
    let (_, size) = sums(a);
    let [ix, ixy, ixz] = frame_inertia(a);
    let lam = lambda.abs();
    let known = |row: usize| a.k_g2_m[(row, 3)].abs();
    [
        size[0] + known(1),
        size[1] + known(2),
        size[2] + lam * ix.abs() + known(3),
        size[3] + lam * ixy.abs() + known(4),
        size[4] + lam * ixz.abs() + known(5),
    ]
}

/// The printed equations as a column s(γ) with residual s − λ M_g2 e4, the form the exact solver
/// eliminates λ from: the rows of (31a–e) at λ = 0, and the model's x row, which the print omits
/// (K^14_g2,m: zero for powertrain mounts in the mounting plane, so a design where it is not has
/// no root of the printed condition).
pub fn column(a: &Assembled) -> Vector6<f64> {
    let r = residuals(a, 0.0);
    Vector6::new(a.k_g2_m[(0, 3)], r[0], r[1], r[2], r[3], r[4])
}

/// M_g2 e4 in the orientation of [`column`]: the coefficients of −λ in (31c–e), none in (31a, b).
pub fn mass_column(a: &Assembled) -> Vector6<f64> {
    let [ix, ixy, ixz] = frame_inertia(a);
    Vector6::new(0.0, 0.0, 0.0, ix, -ixy, -ixz)
}

/// [`column`] − λ [`mass_column`], and the size of all its terms together: the scale the derived
/// condition is judged by too (`conditions::frame_condition_scale`).
pub fn condition(a: &Assembled, lambda: f64) -> (Vector6<f64>, f64) {
    let terms = term_sizes(a, lambda).iter().sum::<f64>() + a.k_g2_m[(0, 3)].abs();
    (column(a) - mass_column(a) * lambda, terms)
}
