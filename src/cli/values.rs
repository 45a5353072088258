//! Parsers for numeric flags: clap reports their errors with the flag's name, so each one only
//! has to say why a value is refused.

pub use rollaxis::design_file::plausible::finite;
use rollaxis::design_file::plausible::{self, short};

pub fn non_negative(s: &str) -> Result<f64, String> {
    let v = finite(s)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("must not be negative, got {}", short(v)))
    }
}

pub fn positive(s: &str) -> Result<f64, String> {
    let v = finite(s)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(format!("must be positive, got {}", short(v)))
    }
}

pub fn non_zero(s: &str) -> Result<f64, String> {
    let v = finite(s)?;
    if v != 0.0 {
        Ok(v)
    } else {
        Err("must not be zero (the response would be identically zero)".to_string())
    }
}

/// A torque amplitude, sign free, within the plausible range (`design_file::plausible`).
pub fn torque_n_m(s: &str) -> Result<f64, String> {
    let v = non_zero(s)?;
    plausible::TORQUE_N_M
        .check(v.abs())
        .map(|_| v)
        .map_err(|e| {
            if v < 0.0 {
                format!("|{}|: {e}", short(v))
            } else {
                e
            }
        })
}

/// A frequency in the plausible range.
pub fn frequency_hz(s: &str) -> Result<f64, String> {
    plausible::FREQUENCY_HZ.check(finite(s)?)
}

/// A lower frequency: zero or a frequency in the plausible range.
pub fn frequency_or_zero_hz(s: &str) -> Result<f64, String> {
    match non_negative(s)? {
        0.0 => Ok(0.0),
        v => plausible::FREQUENCY_HZ.check(v),
    }
}

/// An engine speed in the plausible range.
pub fn speed_rpm(s: &str) -> Result<f64, String> {
    plausible::SPEED_RPM.check(finite(s)?)
}

/// A count of at least one (`--top 0` would report nothing).
pub fn at_least_one(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(0) => Err("must be at least 1, got 0".to_string()),
        Ok(n) => Ok(n),
        Err(_) => Err(format!("`{s}` is not a whole number ≥ 1")),
    }
}

/// A frequency grid needs both ends.
pub fn points(s: &str) -> Result<usize, String> {
    let v: i128 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a whole number"))?;
    if v < 2 {
        return Err(format!("must be at least 2, got {v}"));
    }
    usize::try_from(v)
        .ok()
        .filter(|&n| n <= MAX_POINTS)
        .ok_or_else(|| format!("must be at most {MAX_POINTS}, got {v}"))
}

/// `NAME=VALUE` with a finite value; the name is parsed by `T` (a γ or an alignment unknown).
pub fn assignment<T: std::str::FromStr>(s: &str) -> Result<(T, f64), String>
where
    T::Err: std::fmt::Display,
{
    let (name, value) = s
        .split_once('=')
        .ok_or_else(|| format!("`{s}` is not NAME=VALUE"))?;
    let name = name.trim().parse::<T>().map_err(|e| e.to_string())?;
    let value = finite(value).map_err(|e| format!("{}: {e}", s.trim()))?;
    Ok((name, value))
}

/// `LO:HI`, both finite, LO < HI.
pub fn bounds(s: &str) -> Result<(f64, f64), String> {
    let (lo, hi) = s
        .split_once(':')
        .ok_or_else(|| format!("`{s}` is not LO:HI"))?;
    let (lo, hi) = (finite(lo)?, finite(hi)?);
    if lo < hi {
        Ok((lo, hi))
    } else {
        Err(format!(
            "the lower bound {} must be below the upper bound {}",
            short(lo),
            short(hi)
        ))
    }
}

/// Each point is a 12×12 complex solve; beyond this a run takes minutes and the CSV gigabytes.
const MAX_POINTS: usize = 1_000_000;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_what_would_print_nan_or_an_empty_grid() {
        assert!(finite("NaN").is_err());
        assert!(finite("inf").is_err());
        assert!(finite("-Infinity").is_err());
        assert!(positive("0").is_err());
        assert!(non_negative("-1e-9").is_err());
        assert!(non_zero("0.0").is_err());
        assert!(points("-5").is_err());
        assert!(points("1").is_err());
        assert!(points("1.5").is_err());
        assert_eq!(points("701"), Ok(701));
        assert_eq!(positive(" 70 "), Ok(70.0));
        assert_eq!(bounds("-2:3.5"), Ok((-2.0, 3.5)));
        assert!(bounds("3:1").is_err());
        assert!(bounds("1").is_err());
        assert!(bounds("0:nan").is_err());
        assert_eq!(
            assignment::<String>("gy_m2=0.5"),
            Ok(("gy_m2".to_string(), 0.5))
        );
        assert!(assignment::<String>("gy_m2").is_err());
        assert!(assignment::<String>("gy_m2=inf").is_err());
    }
}
