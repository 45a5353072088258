//! How far a design's frame mounts are from the frame condition (31a–e) of Section 6.2, in both
//! readings: the model's K_g2 e4 − λ M_g2 e4 (`design::conditions`) and the print's equations
//! (`design::printed_frame`), each at its own best λ.

use crate::assembly::Assembled;
use crate::design::conditions::{frame_condition, frame_condition_scale};
use crate::design::numeric::FrameCondition;
use crate::design::printed_frame::{self, PrintedFrameError};

/// Residuals of one reading of (31a–e) for a design, forces per radian (31a, b) in N/rad and
/// moments (31c–e) in N·m/rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameResiduals {
    /// The λ minimising the residual (the projection of the stiffness column onto M_g2 e4), and
    /// λ_TRA itself when the condition holds.
    pub lambda_rad2_per_s2: f64,
    /// (31a–e), left side minus right side, in the print's orientation for both readings.
    pub residual_31: [f64; 5],
    /// The x row, which the print omits: K_g2 e4 row 1 (zero in the mounting plane).
    pub x_row: f64,
    /// Largest residual relative to the size of the condition's terms.
    pub relative: f64,
}

/// The residuals of reading `frame` of (31a–e) at λ (the printed one only where the print's
/// assumptions hold).
pub fn residuals_at(
    a: &Assembled,
    frame: FrameCondition,
    lambda: f64,
) -> Result<FrameResiduals, PrintedFrameError> {
    let (r, scale) = match frame {
        // (31a, b) are rows 2, 3 of K_g2 e4 − λ M_g2 e4 negated (their left sides are the frame
        // mounts' column with the opposite sign); (31c–e) are rows 4–6 as they stand.
        FrameCondition::Derived => {
            let r = frame_condition(a, lambda);
            let oriented = nalgebra::Vector6::new(r[0], -r[1], -r[2], r[3], r[4], r[5]);
            (oriented, frame_condition_scale(a, lambda))
        }
        FrameCondition::Printed => {
            printed_frame::applicable(&a.frame_mounts, &a.suspension)?;
            printed_frame::condition(a, lambda)
        }
    };
    Ok(FrameResiduals {
        lambda_rad2_per_s2: lambda,
        residual_31: [r[1], r[2], r[3], r[4], r[5]],
        x_row: r[0],
        relative: r.amax() / scale,
    })
}

/// [`residuals_at`] at the reading's own best λ: λ = (s · m) / (m · m), s the reading's stiffness
/// column and m = M_g2 e4.
pub fn residuals(
    a: &Assembled,
    frame: FrameCondition,
) -> Result<FrameResiduals, PrintedFrameError> {
    let m = printed_frame::mass_column(a);
    let s = match frame {
        FrameCondition::Derived => a.k_g2().column(3).into_owned(),
        FrameCondition::Printed => {
            printed_frame::applicable(&a.frame_mounts, &a.suspension)?;
            printed_frame::column(a)
        }
    };
    residuals_at(a, frame, s.dot(&m) / m.norm_squared())
}
