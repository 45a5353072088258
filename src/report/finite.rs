//! Nothing non-finite is ever printed: every number on its way out passes through here.

use super::error::ReportError;

pub fn check(
    origin: &str,
    quantity: impl FnOnce() -> String,
    value: f64,
) -> Result<f64, ReportError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ReportError::NotFinite {
            origin: origin.to_string(),
            quantity: quantity(),
        })
    }
}

pub fn check_all<'a>(
    origin: &str,
    quantity: impl Fn(usize) -> String,
    values: impl IntoIterator<Item = &'a f64>,
) -> Result<(), ReportError> {
    for (i, v) in values.into_iter().enumerate() {
        check(origin, || quantity(i), *v)?;
    }
    Ok(())
}
