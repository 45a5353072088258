//! The rows a sweep produces: one per real root of each design, or one row saying why a design
//! has none. Kept column by column so the writers can hand whole columns to Parquet.

use serde::{Deserialize, Serialize};

use crate::design::parameters::{GammaParameter, Unknown};
use crate::sweep::evaluator::Status;
use crate::sweep::parameter::SweepParameter;

/// The column layout of one sweep; every name carries its unit (γ and fractions are
/// dimensionless and carry none).
#[derive(Debug, Clone, PartialEq)]
pub struct Columns {
    pub swept: Vec<SweepParameter>,
    /// Solved locations γ and principal stiffnesses (N/m), in the solver's order.
    pub solved: Vec<Unknown>,
    pub score: bool,
}

impl Columns {
    pub const DESIGN: &'static str = "design";
    pub const ROOT: &'static str = "root";
    pub const STATUS: &'static str = "status";
    pub const LAMBDA: &'static str = "lambda_rad2_per_s2";
    pub const OMEGA: &'static str = "omega_hz";
    pub const IN_BOUNDS: &'static str = "in_bounds";
    pub const OUTSIDE_BODY: &'static str = "outside_body";
    pub const FEASIBLE: &'static str = "feasible";
    pub const SCORE: &'static str = "roll_energy_fraction";

    /// The solved locations, each with its index among the solved values: the γ' columns (a
    /// stiffness has no inertial ratio).
    pub fn inertial(&self) -> impl Iterator<Item = (usize, GammaParameter)> + '_ {
        self.solved
            .iter()
            .enumerate()
            .filter_map(|(j, p)| Some((j, p.location()?)))
    }

    /// Header order: design, swept parameters, root, status, λ, Ω, solved values (γ in Γ_TRA,
    /// stiffnesses in N/m), solved γ' (inertial, locations only), feasibility, score.
    pub fn names(&self) -> Vec<String> {
        let mut names = vec![Self::DESIGN.to_string()];
        names.extend(self.swept.iter().map(|p| p.to_string()));
        names.extend([Self::ROOT, Self::STATUS, Self::LAMBDA, Self::OMEGA].map(String::from));
        names.extend(self.solved.iter().map(|p| p.to_string()));
        names.extend(self.inertial().map(|(_, p)| format!("{p}_inertial")));
        names.extend([Self::IN_BOUNDS, Self::OUTSIDE_BODY, Self::FEASIBLE].map(String::from));
        if self.score {
            names.push(Self::SCORE.to_string());
        }
        names
    }
}

/// One row, owned: the `--top` summary and checkpoints keep these.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    pub design: u64,
    pub swept: Vec<f64>,
    pub root: Option<u8>,
    pub status: String,
    pub lambda_rad2_per_s2: Option<f64>,
    pub omega_hz: Option<f64>,
    /// Every solved value, in the order of [`Columns::solved`]. Part records and checkpoints of
    /// older binaries call it `solved_gamma`.
    #[serde(alias = "solved_gamma")]
    pub solved: Vec<f64>,
    /// γ' of the solved locations, in the order of [`Columns::inertial`].
    pub solved_gamma_inertial: Vec<f64>,
    pub in_bounds: Option<bool>,
    pub outside_body: Option<bool>,
    pub feasible: Option<bool>,
    pub roll_energy_fraction: Option<f64>,
}

/// What a root row adds to the design's columns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootValues<'a> {
    pub index: u8,
    pub lambda_rad2_per_s2: f64,
    /// Every solved value (γ, or N/m for a stiffness).
    pub solved: &'a [f64],
    /// γ' of the solved locations only, in the order of [`Columns::inertial`].
    pub solved_gamma_inertial: &'a [f64],
    pub in_bounds: bool,
    pub outside_body: bool,
    pub score: Option<f64>,
}

impl RootValues<'_> {
    pub fn omega_hz(&self) -> f64 {
        self.lambda_rad2_per_s2.sqrt() / std::f64::consts::TAU
    }

    pub fn feasible(&self) -> bool {
        self.in_bounds && self.outside_body
    }
}

/// Rows column by column. Root columns of a row without a root hold 0 and are marked absent in
/// `has_root`; the writers turn them into nulls (Parquet) or empty fields (CSV), never numbers.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RowBuffer {
    pub design: Vec<u64>,
    /// One column per swept parameter.
    pub swept: Vec<Vec<f64>>,
    pub has_root: Vec<bool>,
    pub root: Vec<u8>,
    pub status: Vec<Status>,
    pub lambda_rad2_per_s2: Vec<f64>,
    pub omega_hz: Vec<f64>,
    /// One column per solved value.
    pub solved: Vec<Vec<f64>>,
    /// One column per solved location ([`Columns::inertial`]).
    pub solved_gamma_inertial: Vec<Vec<f64>>,
    pub in_bounds: Vec<bool>,
    pub outside_body: Vec<bool>,
    pub feasible: Vec<bool>,
    /// Empty unless the sweep computes the score; `None` where a root's modes could not be
    /// computed.
    pub score: Vec<Option<f64>>,
}

impl RowBuffer {
    /// Room for `rows` rows in every column.
    pub fn with_capacity(columns: &Columns, rows: usize) -> Self {
        let column = || Vec::with_capacity(rows);
        Self {
            design: Vec::with_capacity(rows),
            swept: (0..columns.swept.len()).map(|_| column()).collect(),
            has_root: Vec::with_capacity(rows),
            root: Vec::with_capacity(rows),
            status: Vec::with_capacity(rows),
            lambda_rad2_per_s2: column(),
            omega_hz: column(),
            solved: (0..columns.solved.len()).map(|_| column()).collect(),
            solved_gamma_inertial: columns.inertial().map(|_| column()).collect(),
            in_bounds: Vec::with_capacity(rows),
            outside_body: Vec::with_capacity(rows),
            feasible: Vec::with_capacity(rows),
            score: if columns.score {
                Vec::with_capacity(rows)
            } else {
                Vec::new()
            },
        }
    }

    pub fn len(&self) -> usize {
        self.design.len()
    }

    pub fn is_empty(&self) -> bool {
        self.design.is_empty()
    }

    fn push_design(&mut self, design: u64, swept: &[f64], status: Status) {
        self.design.push(design);
        for (column, v) in self.swept.iter_mut().zip(swept) {
            column.push(*v);
        }
        self.status.push(status);
    }

    pub fn push_root(&mut self, design: u64, swept: &[f64], root: &RootValues<'_>, score: bool) {
        self.push_design(design, swept, Status::Roots);
        self.has_root.push(true);
        self.root.push(root.index);
        self.lambda_rad2_per_s2.push(root.lambda_rad2_per_s2);
        self.omega_hz.push(root.omega_hz());
        for (column, v) in self.solved.iter_mut().zip(root.solved) {
            column.push(*v);
        }
        for (column, v) in self
            .solved_gamma_inertial
            .iter_mut()
            .zip(root.solved_gamma_inertial)
        {
            column.push(*v);
        }
        self.in_bounds.push(root.in_bounds);
        self.outside_body.push(root.outside_body);
        self.feasible.push(root.feasible());
        if score {
            self.score.push(root.score);
        }
    }

    /// A design without a real positive root: one row with the reason and no root columns.
    pub fn push_rootless(&mut self, design: u64, swept: &[f64], status: Status, score: bool) {
        self.push_design(design, swept, status);
        self.has_root.push(false);
        self.root.push(0);
        self.lambda_rad2_per_s2.push(0.0);
        self.omega_hz.push(0.0);
        for column in self
            .solved
            .iter_mut()
            .chain(self.solved_gamma_inertial.iter_mut())
        {
            column.push(0.0);
        }
        self.in_bounds.push(false);
        self.outside_body.push(false);
        self.feasible.push(false);
        if score {
            self.score.push(None);
        }
    }
}

impl Row {
    pub fn from_root(design: u64, swept: &[f64], root: &RootValues<'_>) -> Self {
        Self {
            design,
            swept: swept.to_vec(),
            root: Some(root.index),
            status: Status::Roots.name().to_string(),
            lambda_rad2_per_s2: Some(root.lambda_rad2_per_s2),
            omega_hz: Some(root.omega_hz()),
            solved: root.solved.to_vec(),
            solved_gamma_inertial: root.solved_gamma_inertial.to_vec(),
            in_bounds: Some(root.in_bounds),
            outside_body: Some(root.outside_body),
            feasible: Some(root.feasible()),
            roll_energy_fraction: root.score,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A row of a selection that solves a location and a stiffness: the record keeps both under
    /// `solved`, and a record of an older binary (`solved_gamma`) reads back to the same row.
    #[test]
    fn a_row_keeps_its_solved_values_under_solved_and_reads_the_older_name() {
        let solved = [0.37, 8.4e5];
        let root = RootValues {
            index: 1,
            lambda_rad2_per_s2: 2.5e3,
            solved: &solved,
            solved_gamma_inertial: &[0.41],
            in_bounds: true,
            outside_body: false,
            score: None,
        };
        let row = Row::from_root(7, &[0.9], &root);
        let mut json = serde_json::to_value(&row).expect("json");
        assert_eq!(json["solved"], serde_json::json!(solved));
        assert!(json.get("solved_gamma").is_none(), "{json}");
        let values = json
            .as_object_mut()
            .expect("object")
            .remove("solved")
            .expect("solved");
        json["solved_gamma"] = values;
        let older: Row = serde_json::from_value(json).expect("an older record");
        assert_eq!(older, row);
    }
}
