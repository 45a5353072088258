//! A Parquet writer that encodes the column chunks of a row group in parallel (rayon), one task
//! per column, and writes the same bytes as the parquet crate's sequential `ArrowWriter`.
//!
//! Arrow → Parquet encoding and the zstd pages cost a sweep about twenty times the kernel per
//! design; on the one thread that writes they bound the wall rate of a Parquet sweep. The
//! columns of a row group are independent until they are spliced into the file, so each column's
//! writer takes its slice of every batch on its own task, and the chunks are appended in schema
//! order when the row group closes. The file is `ArrowWriter`'s byte for byte because every
//! column writer sees the same slices in the same order (row groups split where `ArrowWriter`
//! splits them: at the properties' row limit, the only limit the sweep's properties set) and the
//! file writer and the column writers' factory are `ArrowWriter`'s own
//! (`ArrowWriter::into_serialized_writer`, which also stores the Arrow schema in the metadata).

use std::io::Write;

use arrow_array::RecordBatch;
use arrow_schema::SchemaRef;
use parquet::arrow::ArrowWriter;
use parquet::arrow::arrow_writer::{ArrowColumnWriter, ArrowRowGroupWriterFactory, compute_leaves};
use parquet::errors::{ParquetError, Result};
use parquet::file::metadata::RowGroupMetaData;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use rayon::prelude::*;

/// The row group being filled: one writer per column, and the rows it holds.
struct RowGroup {
    writers: Vec<ArrowColumnWriter>,
    rows: usize,
}

pub struct ColumnParallelWriter<W: Write + Send> {
    file: SerializedFileWriter<W>,
    factory: ArrowRowGroupWriterFactory,
    schema: SchemaRef,
    max_rows: Option<usize>,
    in_progress: Option<RowGroup>,
}

impl<W: Write + Send> ColumnParallelWriter<W> {
    /// Fails, as `ArrowWriter::try_new` does, when the file cannot be started; and for
    /// properties whose row groups `ArrowWriter` would split by other rules than a row count
    /// (a byte limit, content-defined chunking), or a nested schema: this writer does not
    /// reproduce those.
    pub fn try_new(file: W, schema: SchemaRef, properties: WriterProperties) -> Result<Self> {
        if properties.max_row_group_bytes().is_some()
            || properties.content_defined_chunking().is_some()
        {
            return Err(ParquetError::General(
                "row groups split by bytes or content are not written in parallel".into(),
            ));
        }
        let max_rows = properties.max_row_group_row_count();
        let (file, factory) = ArrowWriter::try_new(file, schema.clone(), Some(properties))?
            .into_serialized_writer()?;
        let leaves = file.schema_descr().num_columns();
        if leaves != schema.fields().len() {
            return Err(ParquetError::General(format!(
                "{} fields map to {leaves} Parquet columns: only a flat schema is written in \
                 parallel",
                schema.fields().len()
            )));
        }
        Ok(Self {
            file,
            factory,
            schema,
            max_rows,
            in_progress: None,
        })
    }

    /// Encodes `batch`, closing a row group whenever it reaches the row limit (a batch may span
    /// several), as `ArrowWriter::write` does.
    pub fn write(&mut self, batch: &RecordBatch) -> Result<()> {
        let mut remaining = batch.clone();
        while remaining.num_rows() > 0 {
            let group = match &mut self.in_progress {
                Some(group) => group,
                empty => empty.insert(RowGroup {
                    writers: self
                        .factory
                        .create_column_writers(self.file.flushed_row_groups().len())?,
                    rows: 0,
                }),
            };
            let room = self.max_rows.map_or(usize::MAX, |max| max - group.rows);
            let take = remaining.num_rows().min(room);
            let part = remaining.slice(0, take);
            remaining = remaining.slice(take, remaining.num_rows() - take);
            let fields = self.schema.fields();
            group
                .writers
                .par_iter_mut()
                .zip(part.columns())
                .zip(fields.as_ref())
                .try_for_each(|((writer, array), field)| {
                    compute_leaves(field, array)?
                        .iter()
                        .try_for_each(|leaf| writer.write(leaf))
                })?;
            group.rows += take;
            if self.max_rows.is_some_and(|max| group.rows >= max) {
                self.flush()?;
            }
        }
        Ok(())
    }

    /// Closes the row group being filled (its last pages compressed in parallel) and appends
    /// its column chunks to the file in schema order.
    pub fn flush(&mut self) -> Result<()> {
        let Some(group) = self.in_progress.take() else {
            return Ok(());
        };
        let chunks = group
            .writers
            .into_par_iter()
            .map(ArrowColumnWriter::close)
            .collect::<Result<Vec<_>>>()?;
        let mut row_group = self.file.next_row_group()?;
        for chunk in chunks {
            chunk.append_to_row_group(&mut row_group)?;
        }
        row_group.close()?;
        Ok(())
    }

    /// Flushes the file writer's buffer into `W`.
    pub fn sync(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }

    pub fn flushed_row_groups(&self) -> &[RowGroupMetaData] {
        self.file.flushed_row_groups()
    }

    pub fn bytes_written(&self) -> usize {
        self.file.bytes_written()
    }

    pub fn inner(&self) -> &W {
        self.file.inner()
    }

    /// Closes the last row group, writes the footer and hands back `W`.
    pub fn into_inner(mut self) -> Result<W> {
        self.flush()?;
        self.file.into_inner()
    }
}

#[cfg(test)]
mod tests {
    use super::ColumnParallelWriter;
    use crate::design::parameters::{GammaParameter, MountSet, Unknown};
    use crate::model::Axis;
    use crate::sweep::evaluator::Status;
    use crate::sweep::file::parquet_format;
    use crate::sweep::parameter::SweepParameter;
    use crate::sweep::rows::{Columns, RootValues, RowBuffer};
    use parquet::arrow::ArrowWriter;
    use parquet::file::properties::WriterProperties;

    fn gamma(mount: usize, axis: Axis) -> GammaParameter {
        GammaParameter {
            set: MountSet::Powertrain,
            mount,
            axis,
        }
    }

    /// Chunks of rows as a sweep makes them: lengths that differ from chunk to chunk, designs
    /// without a root (null root columns) among them, values that do not repeat.
    fn chunks(columns: &Columns, count: usize) -> Vec<RowBuffer> {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut design = 0;
        (0..count)
            .map(|c| {
                let designs = 3000 + 997 * (c % 5);
                let mut rows = RowBuffer::with_capacity(columns, 2 * designs);
                for _ in 0..designs {
                    let swept: Vec<f64> = columns.swept.iter().map(|_| next() - 0.5).collect();
                    let roots = (next() * 3.0) as u8;
                    if roots == 0 {
                        rows.push_rootless(design, &swept, Status::NoPositiveRoot, false);
                    }
                    for index in 0..roots {
                        let solved_values: Vec<f64> =
                            columns.solved.iter().map(|_| next()).collect();
                        let inertial: Vec<f64> = solved_values.iter().map(|g| 2.0 * g).collect();
                        let root = RootValues {
                            index,
                            lambda_rad2_per_s2: 1e3 * next(),
                            solved: &solved_values,
                            solved_gamma_inertial: &inertial,
                            in_bounds: next() < 0.5,
                            outside_body: next() < 0.5,
                            score: None,
                        };
                        rows.push_root(design, &swept, &root, false);
                    }
                    design += 1;
                }
                rows
            })
            .collect()
    }

    /// Two swept γ, two solved γ.
    fn sweep_columns() -> Columns {
        Columns {
            swept: vec![
                SweepParameter::Gamma(gamma(0, Axis::Y)),
                SweepParameter::Gamma(gamma(2, Axis::Z)),
            ],
            solved: vec![
                Unknown::Location(gamma(1, Axis::Y)),
                Unknown::Location(gamma(1, Axis::Z)),
            ],
            score: false,
        }
    }

    /// The file `ArrowWriter` writes and the file the parallel writer writes, from the same
    /// batches and properties.
    fn both(properties: &WriterProperties, count: usize) -> (Vec<u8>, Vec<u8>, usize) {
        let columns = sweep_columns();
        let schema = parquet_format::schema(&columns);
        let batches: Vec<_> = chunks(&columns, count)
            .into_iter()
            .map(|rows| parquet_format::encode(&schema, rows).expect("batch"))
            .collect();
        let mut sequential =
            ArrowWriter::try_new(Vec::new(), schema.clone(), Some(properties.clone()))
                .expect("sequential writer");
        let mut parallel = ColumnParallelWriter::try_new(Vec::new(), schema, properties.clone())
            .expect("parallel writer");
        for batch in &batches {
            sequential.write(batch).expect("sequential write");
            parallel.write(batch).expect("parallel write");
        }
        let groups = sequential.flushed_row_groups().len();
        (
            sequential.into_inner().expect("sequential close"),
            parallel.into_inner().expect("parallel close"),
            groups,
        )
    }

    #[test]
    fn the_sweep_file_is_arrow_writers_byte_for_byte() {
        let properties = parquet_format::properties(&sweep_columns(), &[("k".into(), "v".into())]);
        // About 3 · 10⁵ rows (2.2 · 10⁵ designs, 4/3 rows each): two full row groups of 2¹⁷
        // rows, each closed inside a batch, and a rest.
        let (sequential, parallel, groups) = both(&properties, 45);
        assert_eq!(groups, 2, "row groups closed before the end");
        assert_eq!(sequential.len(), parallel.len());
        assert!(sequential == parallel, "the files differ");
    }

    #[test]
    fn small_row_groups_split_batches_as_arrow_writer_does() {
        let properties = WriterProperties::builder()
            .set_max_row_group_row_count(Some(1000))
            .build();
        let (sequential, parallel, groups) = both(&properties, 4);
        assert!(groups > 10, "{groups} row groups");
        assert!(sequential == parallel, "the files differ");
    }

    #[test]
    fn byte_limited_row_groups_are_refused() {
        let properties = WriterProperties::builder()
            .set_max_row_group_bytes(Some(1 << 20))
            .build();
        let schema = parquet_format::schema(&sweep_columns());
        assert!(ColumnParallelWriter::try_new(Vec::new(), schema, properties).is_err());
    }
}
