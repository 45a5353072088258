//! A whole sweep as Arrow record batches in memory (the Python package's `sweep`): the columns
//! and types of the Parquet file, built by the same chunks in the same order, so the table equals
//! the file row for row.

use std::collections::HashMap;
use std::sync::Arc;

use arrow_array::{Array, RecordBatch, UInt8Array, UInt64Array};
use arrow_schema::{ArrowError, Schema};
use rayon::prelude::*;

use crate::sweep::file::{Encoded, Encoder, Format};
use crate::sweep::run::{CHUNK_DESIGNS, Sweep};
use crate::sweep::top::{RankBy, TopK};

/// Why the rows of a sweep in memory, or the plane of a grid sweep drawn from them, could not be
/// built.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// A chunk's rows could not be encoded as an Arrow batch (the encoder's reason).
    #[error("{0}")]
    Encode(ArrowError),
    /// Arrow refused the batches (a schema with the metadata, or their concatenation).
    #[error("{0}")]
    Arrow(#[from] ArrowError),
    /// A column of the sweep's own schema is missing or of another type than it writes.
    #[error("the {column} column is not {expected}")]
    ColumnType {
        column: &'static str,
        expected: &'static str,
    },
    /// A column the plane reads is missing or of another type than expected.
    #[error("the sweep table has no column `{0}` of the expected type")]
    MissingColumn(&'static str),
    /// A plane is drawn from a grid over exactly two parameters.
    #[error("a plane needs two grid axes of 2 or more points")]
    NotAPlane,
    /// More grid designs than this machine can index.
    #[error("{0}")]
    GridSize(#[from] std::num::TryFromIntError),
    /// A row whose design index is not a design of the grid.
    #[error("a design index outside the grid")]
    DesignOutsideGrid,
}

impl Sweep<'_> {
    /// Every row (or, with `top`, the ranked rows, best first), the schema carrying `metadata`.
    pub fn table(
        &self,
        top: Option<(usize, RankBy)>,
        metadata: Vec<(String, String)>,
    ) -> Result<Vec<RecordBatch>, TableError> {
        let encoder = Encoder::new(Format::Parquet, self.columns());
        let schema = Arc::new(Schema::new_with_metadata(
            encoder.schema().fields().clone(),
            metadata.into_iter().collect::<HashMap<_, _>>(),
        ));
        let chunks: Vec<_> = (self.range.start..self.range.end)
            .step_by(CHUNK_DESIGNS as usize)
            .map(|s| s..(s + CHUNK_DESIGNS).min(self.range.end))
            .collect();
        let mut ranked = top.map(|(k, by)| TopK::new(k, by));
        let outs = chunks
            .into_par_iter()
            .map(|c| self.chunk(c, Some(&encoder), ranked.as_ref()))
            .collect::<Result<Vec<_>, _>>()
            .map_err(TableError::Encode)?;
        let mut batches = Vec::with_capacity(outs.len());
        for out in outs {
            if let Some(Encoded::Parquet(batch)) = out.encoded {
                batches.push(batch.with_schema(schema.clone())?);
            }
            if let (Some(all), Some(part)) = (ranked.as_mut(), out.top) {
                all.merge(part);
            }
        }
        let Some(ranked) = ranked else {
            return Ok(if batches.is_empty() {
                vec![RecordBatch::new_empty(schema)]
            } else {
                batches
            });
        };
        // (design, root) → the row holding it; chunks are in design order.
        let mut at = HashMap::new();
        for (b, batch) in batches.iter().enumerate() {
            let designs = batch
                .column(0)
                .as_any()
                .downcast_ref::<UInt64Array>()
                .ok_or(TableError::ColumnType {
                    column: crate::sweep::rows::Columns::DESIGN,
                    expected: "UInt64",
                })?;
            let roots = batch
                .column_by_name(crate::sweep::rows::Columns::ROOT)
                .and_then(|c| c.as_any().downcast_ref::<UInt8Array>())
                .ok_or(TableError::ColumnType {
                    column: crate::sweep::rows::Columns::ROOT,
                    expected: "UInt8",
                })?;
            for i in 0..batch.num_rows() {
                if roots.is_valid(i) {
                    at.insert((designs.value(i), roots.value(i)), (b, i));
                }
            }
        }
        let rows = ranked
            .entries
            .iter()
            .filter_map(|e| e.row.root.and_then(|r| at.get(&(e.row.design, r))))
            .map(|&(b, i)| batches[b].slice(i, 1))
            .collect::<Vec<_>>();
        Ok(vec![arrow_select::concat::concat_batches(&schema, &rows)?])
    }
}
