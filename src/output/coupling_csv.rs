//! The coupling table: one row per frequency with the coupling measures of Courteille's D and the
//! powertrain response magnitudes of the coupled and the grounded model (SI: m, rad; Γ_TRA).

use std::io::{self, Write};

use crate::assembly::{DOF_NAMES, DOF_SI_UNITS};

/// The measure columns, in the order of [`CsvRow::measures`]; all dimensionless.
pub const MEASURES: [&str; 5] = [
    "grounded_model_error",
    "d_ee_deviation",
    "d_ec_norm",
    "d_ce_norm",
    "relative_error_vs_direct",
];

/// One frequency; `None` (D undefined there) is written as an empty field, never as NaN.
#[derive(Debug, Clone, Copy)]
pub struct CsvRow {
    pub frequency_hz: f64,
    pub measures: [Option<f64>; 5],
    /// Inside the domain of validity of the grounded model.
    pub valid: bool,
    /// |q_e| of the coupled model per DOF.
    pub coupled: Option<[f64; 6]>,
    /// |q0_e| of the grounded model per DOF.
    pub grounded: Option<[f64; 6]>,
}

pub fn header() -> String {
    let mut columns = vec!["frequency_hz".to_string()];
    columns.extend(MEASURES.iter().map(|m| m.to_string()));
    columns.push("valid".to_string());
    for model in ["coupled", "grounded"] {
        for (dof, unit) in DOF_NAMES.iter().zip(DOF_SI_UNITS) {
            columns.push(format!("{dof}_{model}_{unit}"));
        }
    }
    columns.join(",")
}

pub fn write(out: &mut impl Write, rows: impl IntoIterator<Item = CsvRow>) -> io::Result<()> {
    writeln!(out, "{}", header())?;
    let field = |out: &mut dyn Write, v: Option<f64>| match v.filter(|x| x.is_finite()) {
        Some(x) => write!(out, ",{x:e}"),
        None => write!(out, ","),
    };
    for row in rows {
        write!(out, "{}", row.frequency_hz)?;
        for m in row.measures {
            field(out, m)?;
        }
        write!(out, ",{}", u8::from(row.valid))?;
        for q in [row.coupled, row.grounded] {
            for j in 0..6 {
                field(out, q.map(|q| q[j]))?;
            }
        }
        writeln!(out)?;
    }
    out.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn undefined_and_non_finite_values_are_empty_fields() {
        let row = CsvRow {
            frequency_hz: 2.5,
            measures: [
                Some(0.25),
                None,
                Some(f64::INFINITY),
                Some(f64::NAN),
                Some(1e-16),
            ],
            valid: false,
            coupled: Some([1e-6; 6]),
            grounded: None,
        };
        let mut buf = Vec::new();
        write(&mut buf, [row]).expect("write");
        let text = String::from_utf8(buf).expect("utf8");
        let lines: Vec<&str> = text.lines().collect();
        let width = lines[0].split(',').count();
        assert_eq!(width, 1 + 5 + 1 + 12);
        let fields: Vec<&str> = lines[1].split(',').collect();
        assert_eq!(fields.len(), width);
        assert_eq!(&fields[..7], ["2.5", "2.5e-1", "", "", "", "1e-16", "0"]);
        assert!(fields[13..].iter().all(|f| f.is_empty()));
        assert!(!text.to_lowercase().contains("nan") && !text.contains("inf"));
    }
}
