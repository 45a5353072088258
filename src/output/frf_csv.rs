//! The FRF table: one row per frequency, magnitudes in the paper's plotted units (dB re 1 mm,
//! dB re 1 deg) followed by the complex response in SI (m, rad), all in Γ_TRA.

use std::io::{self, Write};

use nalgebra::Vector6;

use crate::analysis::frf::{Complex64, DOF_NAMES};

/// The header row; the unit of every column is part of its name.
pub fn header() -> String {
    let mut columns = vec!["frequency_hz".to_string()];
    for (i, dof) in DOF_NAMES.iter().enumerate() {
        let reference = if i < 3 { "1mm" } else { "1deg" };
        columns.push(format!("{dof}_db_re_{reference}"));
    }
    for (i, dof) in DOF_NAMES.iter().enumerate() {
        let unit = if i < 3 { "m" } else { "rad" };
        columns.push(format!("{dof}_re_{unit}"));
        columns.push(format!("{dof}_im_{unit}"));
    }
    columns.join(",")
}

/// Writes header and rows. The caller guarantees that the slices have equal length and every
/// value is finite or an exact-zero magnitude (−inf dB), so nothing here can print NaN.
pub fn write(
    out: &mut impl Write,
    frequency_hz: &[f64],
    q_g1: &[Vector6<Complex64>],
    magnitude_db: &[[f64; 6]],
) -> io::Result<()> {
    writeln!(out, "{}", header())?;
    for ((f, q), db) in frequency_hz.iter().zip(q_g1).zip(magnitude_db) {
        write!(out, "{f}")?;
        for value in db {
            write!(out, ",{value}")?;
        }
        for z in q.iter() {
            // Shortest round-trip form with an exponent: micrometres would otherwise print as
            // long runs of zeros.
            write!(out, ",{:e},{:e}", z.re, z.im)?;
        }
        writeln!(out)?;
    }
    out.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_row_has_as_many_fields_as_the_header() {
        let q = Vector6::from_fn(|i, _| Complex64::new(1e-3 * (i as f64 + 1.0), -2e-4));
        let mut buf = Vec::new();
        write(&mut buf, &[0.0, 1.0], &[q, q], &[[-1.0; 6], [2.0; 6]]).expect("write");
        let text = String::from_utf8(buf).expect("utf8");
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3);
        let width = lines[0].split(',').count();
        assert_eq!(width, 1 + 6 + 12);
        assert!(lines.iter().all(|l| l.split(',').count() == width));
        let fields: Vec<f64> = lines[1]
            .split(',')
            .map(|s| s.parse().expect("number"))
            .collect();
        assert_eq!(fields[7], 1e-3, "eps_x real part round-trips exactly");
    }
}
