//! A grid sweep over two parameters as a plane: per design, the lowest feasible root's Ω_TRA
//! and its score, `None` where the design has no feasible root (what `sweep --plot` masks).

use arrow_array::{Array, BooleanArray, Float64Array, RecordBatch, UInt64Array};

use crate::sweep::rows::Columns;
use crate::sweep::space::SweepAxis;
use crate::sweep::table::TableError;

/// A grid axis of the plane: (name, lo, hi, points).
pub type PlaneAxis = (String, f64, f64, u64);

#[derive(Debug, Clone, PartialEq)]
pub struct Plane {
    /// The first and the second swept parameter.
    pub x: PlaneAxis,
    pub y: PlaneAxis,
    /// Per design, `x` index major (the grid's order: the last --vary fastest).
    pub omega_hz: Vec<Option<f64>>,
    /// The score of the same root, when the sweep scores.
    pub score: Option<Vec<Option<f64>>>,
}

fn axis(a: &SweepAxis) -> Option<PlaneAxis> {
    Some((a.parameter.to_string(), a.lo, a.hi, a.count?))
}

fn column<'a, T: 'static>(batch: &'a RecordBatch, name: &'static str) -> Result<&'a T, TableError> {
    batch
        .column_by_name(name)
        .and_then(|c| c.as_any().downcast_ref::<T>())
        .ok_or(TableError::MissingColumn(name))
}

impl Plane {
    /// `None` unless the axes are two grid axes of at least two points each.
    pub fn axes(axes: &[SweepAxis]) -> Option<(PlaneAxis, PlaneAxis)> {
        match axes {
            [a, b] => {
                let (x, y) = (axis(a)?, axis(b)?);
                (x.3 >= 2 && y.3 >= 2).then_some((x, y))
            }
            _ => None,
        }
    }

    /// The plane of a whole grid sweep's rows (every design of the grid, in design order).
    pub fn from_rows(
        axes: &[SweepAxis],
        batches: &[RecordBatch],
        score: bool,
    ) -> Result<Self, TableError> {
        let (x, y) = Self::axes(axes).ok_or(TableError::NotAPlane)?;
        let designs = usize::try_from(x.3 * y.3)?;
        let mut omega_hz: Vec<Option<f64>> = vec![None; designs];
        let mut scores: Vec<Option<f64>> = vec![None; designs];
        for batch in batches {
            let design = column::<UInt64Array>(batch, Columns::DESIGN)?;
            let omega = column::<Float64Array>(batch, Columns::OMEGA)?;
            let feasible = column::<BooleanArray>(batch, Columns::FEASIBLE)?;
            let score_column = if score {
                Some(column::<Float64Array>(batch, Columns::SCORE)?)
            } else {
                None
            };
            for i in 0..batch.num_rows() {
                if !(feasible.is_valid(i) && feasible.value(i)) {
                    continue;
                }
                let d = usize::try_from(design.value(i))?;
                let slot = omega_hz.get_mut(d).ok_or(TableError::DesignOutsideGrid)?;
                if slot.is_none_or(|o| omega.value(i) < o) {
                    *slot = Some(omega.value(i));
                    scores[d] = score_column.and_then(|c| c.is_valid(i).then(|| c.value(i)));
                }
            }
        }
        Ok(Self {
            x,
            y,
            omega_hz,
            score: score.then_some(scores),
        })
    }
}
