//! The coupling study of a spectrum as a table: per grid point the measures of Courteille's D
//! that are defined and finite, membership in the domain of validity of the grounded-powertrain
//! model, and the largest value of each measure per frequency band of round width.

use serde::Serialize;

use crate::analysis::coupling::{CouplingPoint, CouplingSpectrum, FrequencyBand};
use crate::analysis::frf::Complex64;

/// Measures of one grid point, `None` where D is undefined or a value is not finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measures {
    pub grounded_model_error: Option<f64>,
    pub d_ee_deviation: Option<f64>,
    pub d_ec_norm: Option<f64>,
    pub d_ce_norm: Option<f64>,
    pub relative_error_vs_direct: Option<f64>,
    /// |q_e| per DOF (m, rad; Γ_TRA).
    pub coupled: Option<[f64; 6]>,
    /// |q0_e| per DOF.
    pub grounded: Option<[f64; 6]>,
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

fn magnitudes(q: &nalgebra::Vector6<Complex64>) -> Option<[f64; 6]> {
    let m: [f64; 6] = std::array::from_fn(|j| q[j].norm());
    m.iter().all(|x| x.is_finite()).then_some(m)
}

impl Measures {
    pub fn of(point: Option<&CouplingPoint>) -> Self {
        Self {
            grounded_model_error: point.and_then(|p| finite(p.grounded_model_error)),
            d_ee_deviation: point.and_then(|p| finite(p.d_ee_deviation)),
            d_ec_norm: point.and_then(|p| finite(p.d_ec_norm)),
            d_ce_norm: point.and_then(|p| finite(p.d_ce_norm)),
            relative_error_vs_direct: point.and_then(|p| finite(p.relative_error_vs_direct)),
            coupled: point.and_then(|p| magnitudes(&p.q_e)),
            grounded: point.and_then(|p| magnitudes(&p.q0_e)),
        }
    }

    /// The measures of every grid point of `spectrum`.
    pub fn of_spectrum(spectrum: &CouplingSpectrum) -> Vec<Self> {
        spectrum
            .points
            .iter()
            .map(|p| Self::of(p.as_ref()))
            .collect()
    }
}

/// Whether `f` lies in one of the closed bands (the domain of validity).
pub fn inside(bands: &[FrequencyBand], f: f64) -> bool {
    bands.iter().any(|b| b.f_low_hz <= f && f <= b.f_high_hz)
}

/// One band of the table: the grid points with f_low_hz ≤ f < f_high_hz (the last band also
/// holds f = f_high_hz).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BandStatistics {
    pub f_low_hz: f64,
    pub f_high_hz: f64,
    pub points: usize,
    /// Points of the band inside the domain of validity.
    pub valid_points: usize,
    pub max_grounded_model_error: Option<f64>,
    pub max_d_ee_deviation: Option<f64>,
    pub max_d_ec_norm: Option<f64>,
    pub max_d_ce_norm: Option<f64>,
}

/// The table's bands over `frequency_hz` (ascending): equal widths of 1, 2 or 5 × 10ᵏ Hz, at
/// most [`MAX_BANDS`] of them; bands without a grid point are left out.
pub fn band_statistics(
    frequency_hz: &[f64],
    measures: &[Measures],
    valid: &[FrequencyBand],
) -> Vec<BandStatistics> {
    let f = frequency_hz;
    let (Some(&first), Some(&last)) = (f.first(), f.last()) else {
        return Vec::new();
    };
    let width = band_width_hz(last - first);
    let base = (first / width).floor() * width;
    let count = (((last - base) / width).ceil() as usize).max(1);
    let edge = |k: usize| base + width * k as f64;
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); count];
    for (i, &fi) in f.iter().enumerate() {
        // The division only guesses; the edges as reported decide, so that
        // f_low_hz ≤ f < f_high_hz holds exactly.
        let mut band = (((fi - base) / width).floor().max(0.0) as usize).min(count - 1);
        while band > 0 && fi < edge(band) {
            band -= 1;
        }
        while band + 1 < count && fi >= edge(band + 1) {
            band += 1;
        }
        members[band].push(i);
    }
    let largest = |indices: &[usize], get: fn(&Measures) -> Option<f64>| {
        indices
            .iter()
            .filter_map(|&i| get(&measures[i]))
            .reduce(f64::max)
    };
    members
        .iter()
        .enumerate()
        .filter(|(_, indices)| !indices.is_empty())
        .map(|(band, indices)| BandStatistics {
            f_low_hz: edge(band).max(first),
            f_high_hz: edge(band + 1).min(last),
            points: indices.len(),
            valid_points: indices.iter().filter(|&&i| inside(valid, f[i])).count(),
            max_grounded_model_error: largest(indices, |m| m.grounded_model_error),
            max_d_ee_deviation: largest(indices, |m| m.d_ee_deviation),
            max_d_ec_norm: largest(indices, |m| m.d_ec_norm),
            max_d_ce_norm: largest(indices, |m| m.d_ce_norm),
        })
        .collect()
}

/// At most this many bands, so that the table fits a terminal.
pub const MAX_BANDS: f64 = 14.0;

fn band_width_hz(span_hz: f64) -> f64 {
    let raw = (span_hz / MAX_BANDS).max(f64::MIN_POSITIVE);
    let decade = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * decade)
        .find(|w| *w >= raw * (1.0 - 1e-12))
        .unwrap_or(10.0 * decade)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn band_widths_are_round_and_at_most_fourteen_bands() {
        for span in [0.3, 7.0, 49.5, 70.0, 100.0, 1234.0] {
            let w = band_width_hz(span);
            assert!(span / w <= MAX_BANDS + 1e-9, "{span}: {w}");
            let mantissa = w / 10f64.powf(w.log10().floor());
            assert!(
                [1.0, 2.0, 5.0].iter().any(|m| (mantissa - m).abs() < 1e-9),
                "{span}: {w}"
            );
        }
        assert_eq!(band_width_hz(70.0), 5.0);
    }
}
