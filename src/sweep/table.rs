//! A whole sweep as Arrow record batches in memory (the Python package's `sweep`): the columns
//! and types of the Parquet file, built by the same chunks in the same order, so the table equals
//! the file row for row.

use std::collections::HashMap;
use std::sync::Arc;

use arrow_array::{Array, RecordBatch, UInt8Array, UInt64Array};
use arrow_schema::Schema;
use rayon::prelude::*;

use crate::sweep::file::{Encoded, Encoder, Format};
use crate::sweep::run::{CHUNK_DESIGNS, Sweep};
use crate::sweep::top::{RankBy, TopK};

impl Sweep<'_> {
    /// Every row (or, with `top`, the ranked rows, best first), the schema carrying `metadata`.
    pub fn table(
        &self,
        top: Option<(usize, RankBy)>,
        metadata: Vec<(String, String)>,
    ) -> Result<Vec<RecordBatch>, String> {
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
            .collect::<Result<Vec<_>, _>>()?;
        let mut batches = Vec::with_capacity(outs.len());
        for out in outs {
            if let Some(Encoded::Parquet(batch)) = out.encoded {
                batches.push(
                    batch
                        .with_schema(schema.clone())
                        .map_err(|e| e.to_string())?,
                );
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
                .ok_or("the design column is not UInt64")?;
            let roots = batch
                .column_by_name(crate::sweep::rows::Columns::ROOT)
                .and_then(|c| c.as_any().downcast_ref::<UInt8Array>())
                .ok_or("the root column is not UInt8")?;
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
        let one =
            arrow_select::concat::concat_batches(&schema, &rows).map_err(|e| e.to_string())?;
        Ok(vec![one])
    }
}
