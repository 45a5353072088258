//! Physically plausible ranges of every quantity a user can give (design file or flag), in SI.
//! They are wide (a toy model to a ship's engine) but keep every derived quantity finite: the
//! squared frequencies k/m and k·r²/I stay within about 1e-30…1e30, so no eigenvalue, decibel or
//! grid step overflows or underflows. The README lists the same table.

/// A closed interval with its unit, for messages.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub lo: f64,
    pub hi: f64,
    pub unit: &'static str,
}

impl Range {
    const fn new(lo: f64, hi: f64, unit: &'static str) -> Self {
        Self { lo, hi, unit }
    }

    /// `Err(reason)` naming the range when `value` lies outside it (or is not finite).
    pub fn check(&self, value: f64) -> Result<f64, String> {
        let why = if !value.is_finite() {
            "must be a finite number"
        } else if self.lo > 0.0 && value <= 0.0 {
            "must be positive"
        } else if value < 0.0 {
            "must not be negative"
        } else if (self.lo..=self.hi).contains(&value) {
            return Ok(value);
        } else {
            "is outside the plausible range"
        };
        Err(format!(
            "{why}, got {}; the plausible range is {:e} … {:e} {}",
            short(value),
            self.lo,
            self.hi,
            self.unit
        ))
    }

    /// As [`Range::check`] for a magnitude: the sign is free, zero is allowed.
    pub fn check_magnitude(&self, value: f64) -> Result<f64, String> {
        if value.is_finite() && value.abs() <= self.hi {
            Ok(value)
        } else {
            Err(format!(
                "{}, got {}; the plausible range is −{:e} … {:e} {}",
                if value.is_finite() {
                    "is outside the plausible range"
                } else {
                    "must be a finite number"
                },
                short(value),
                self.hi,
                self.hi,
                self.unit
            ))
        }
    }
}

/// A finite number read from text (a flag's value, a sweep's range); Rust's own parser lets
/// `NaN` and `inf` through.
pub fn finite(text: &str) -> Result<f64, String> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("must be a finite number, got `{text}`"))
    }
}

/// A number for a message: at most 6 significant digits, in exponent form when very large or
/// very small.
pub fn short(value: f64) -> String {
    if !value.is_finite() || value == 0.0 {
        return value.to_string();
    }
    let exponent = value.abs().log10().floor() as i32;
    if (-4..6).contains(&exponent) {
        let decimals = usize::try_from(5 - exponent).unwrap_or(0);
        trim_zeros(&format!("{value:.decimals$}"))
    } else {
        let text = format!("{value:.5e}");
        let (mantissa, power) = text.split_once('e').unwrap_or((&text, "0"));
        format!("{}e{power}", trim_zeros(mantissa))
    }
}

fn trim_zeros(text: &str) -> String {
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text.to_string()
    }
}

/// Mass of a body.
pub const MASS_KG: Range = Range::new(1e-6, 1e9, "kg");
/// A moment of inertia (diagonal entry); products of inertia are bounded by the same magnitude.
pub const INERTIA_KG_M2: Range = Range::new(1e-12, 1e9, "kg·m²");
/// A principal stiffness of a mount element or a wheel spring.
pub const STIFFNESS_N_PER_M: Range = Range::new(1e-3, 1e12, "N/m");
/// A wheel damper coefficient.
pub const DAMPING_N_S_PER_M: Range = Range::new(0.0, 1e9, "N·s/m");
/// A position component (mount or c.g. location).
pub const POSITION_M: Range = Range::new(0.0, 1e3, "m");
/// An angle of orientation.
pub const ANGLE_DEG: Range = Range::new(0.0, 360.0, "°");
/// Proportional damping: the mass coefficient μ1 and the stiffness coefficient μ2.
pub const MU1_PER_S: Range = Range::new(0.0, 1e4, "1/s");
pub const MU2_S: Range = Range::new(0.0, 1.0, "s");
/// Structural loss factor η.
pub const LOSS_FACTOR: Range = Range::new(0.0, 10.0, "");
/// A mount location ratio γ (Eq. 25): positions over positions.
pub const GAMMA: Range = Range::new(0.0, 1e6, "");
/// A harmonic torque amplitude (sign free).
pub const TORQUE_N_M: Range = Range::new(1e-6, 1e9, "N·m");
/// An analysis frequency.
pub const FREQUENCY_HZ: Range = Range::new(1e-3, 1e6, "Hz");
/// An engine speed.
pub const SPEED_RPM: Range = Range::new(1e-3, 1e6, "rpm");
/// A relative tolerance (`--tol p=±W%`) as a fraction of the value: a part built more than its
/// own value off is another design, not a tolerance.
pub const TOLERANCE_FRACTION_MAX: f64 = 1.0;
/// An absolute tolerance on a location γ (`--tol gy_m3=±W`): γ = 1 is the mount's reference
/// distance s r_0 from the c.g. (Eq. 25), so a wider tolerance moves a mount by more than the
/// distance the layout is written in.
pub const TOLERANCE_GAMMA_MAX: f64 = 1.0;
/// An absolute tolerance on a component of r_g1,g2 (`--tol rz_g1g2_m=±W`), in reference
/// distances |r_0| of the design (Eq. 25), for the same reason as [`TOLERANCE_GAMMA_MAX`].
pub const TOLERANCE_OFFSET_REFERENCES_MAX: f64 = 1.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_keep_six_significant_digits() {
        assert_eq!(short(1e-320), "9.99989e-321");
        assert_eq!(short(1e308), "1e308");
        assert_eq!(short(73.2), "73.2");
        assert_eq!(short(1.0 / 3.0), "0.333333");
        assert_eq!(short(-1234.56789), "-1234.57");
        assert!(MASS_KG.check(5e-324).is_err());
        assert!(MASS_KG.check(73.2).is_ok());
        assert!(POSITION_M.check_magnitude(0.0).is_ok());
        assert!(POSITION_M.check_magnitude(-2e3).is_err());
    }
}
