//! Sweep rows as CSV: a header naming every column with its unit, then one line per row. A row
//! without a root leaves its root columns empty, so no placeholder number is ever printed.

use std::fmt::Write as _;

use crate::sweep::rows::{Columns, RowBuffer};

pub fn header(columns: &Columns) -> String {
    let mut line = columns.names().join(",");
    line.push('\n');
    line
}

/// The lines of `rows`, ready to append after the header. Floats print in Rust's shortest form
/// that reads back to the same f64.
pub fn encode(rows: &RowBuffer) -> Vec<u8> {
    let mut out = String::with_capacity(rows.len() * 200);
    for i in 0..rows.len() {
        // Writing into a String cannot fail.
        let _ = write!(out, "{}", rows.design[i]);
        for column in &rows.swept {
            let _ = write!(out, ",{}", column[i]);
        }
        let has_root = rows.has_root[i];
        let optional = |out: &mut String, v: &dyn std::fmt::Display| {
            out.push(',');
            if has_root {
                let _ = write!(out, "{v}");
            }
        };
        optional(&mut out, &rows.root[i]);
        let _ = write!(out, ",{}", rows.status[i].name());
        optional(&mut out, &rows.lambda_rad2_per_s2[i]);
        optional(&mut out, &rows.omega_hz[i]);
        for column in rows.solved.iter().chain(&rows.solved_gamma_inertial) {
            optional(&mut out, &column[i]);
        }
        optional(&mut out, &rows.in_bounds[i]);
        optional(&mut out, &rows.outside_body[i]);
        optional(&mut out, &rows.feasible[i]);
        if let Some(score) = rows.score.get(i) {
            out.push(',');
            if let Some(s) = score {
                let _ = write!(out, "{s}");
            }
        }
        out.push('\n');
    }
    out.into_bytes()
}
