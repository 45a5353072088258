//! Sweep rows as Parquet columns (Arrow record batches). Root columns are null on rows without a
//! root. The values are mostly distinct floats, so only the status column is dictionary-encoded;
//! pages are zstd-compressed, statistics kept per column chunk, and the file's key-value metadata
//! says how it was made (`sweep::provenance`).

use std::sync::Arc;

use arrow_array::{
    ArrayRef, BooleanArray, Float64Array, RecordBatch, StringArray, UInt8Array, UInt64Array,
};
use arrow_buffer::NullBuffer;
use arrow_schema::{ArrowError, DataType, Field, Schema, SchemaRef};
use parquet::basic::{Compression, ZstdLevel};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::{EnabledStatistics, WriterProperties};
use parquet::schema::types::ColumnPath;

use crate::sweep::rows::{Columns, RowBuffer};

pub fn schema(columns: &Columns) -> SchemaRef {
    // Types in the order of `Columns::names`.
    let mut types = vec![(DataType::UInt64, false)];
    types.extend(columns.swept.iter().map(|_| (DataType::Float64, false)));
    types.extend([
        (DataType::UInt8, true),
        (DataType::Utf8, false),
        (DataType::Float64, true),
        (DataType::Float64, true),
    ]);
    let solved = columns.solved.len() + columns.inertial().count();
    types.extend((0..solved).map(|_| (DataType::Float64, true)));
    types.extend(std::iter::repeat_n((DataType::Boolean, true), 3));
    if columns.score {
        types.push((DataType::Float64, true));
    }
    let fields: Vec<Field> = columns
        .names()
        .iter()
        .zip(types)
        .map(|(name, (data_type, nullable))| Field::new(name, data_type, nullable))
        .collect();
    Arc::new(Schema::new(fields))
}

pub fn properties(columns: &Columns, metadata: &[(String, String)]) -> WriterProperties {
    let key_values = metadata
        .iter()
        .map(|(k, v)| KeyValue::new(k.clone(), v.clone()))
        .collect();
    WriterProperties::builder()
        // zstd at its default level: the solved γ and Ω of neighbouring designs share their
        // leading bytes, which the default (uncompressed) file stores over and over.
        .set_compression(Compression::ZSTD(ZstdLevel::default()))
        .set_key_value_metadata(Some(key_values))
        .set_dictionary_enabled(false)
        .set_column_dictionary_enabled(ColumnPath::from(Columns::STATUS), true)
        .set_statistics_enabled(EnabledStatistics::Chunk)
        // Bounds the rows held in memory; checkpoints also close a row group.
        .set_max_row_group_row_count(Some(1 << 17))
        .set_created_by(format!(
            "rollaxis {} sweep ({} columns)",
            env!("CARGO_PKG_VERSION"),
            columns.names().len()
        ))
        .build()
}

/// The columns move into the arrays (no copy); the validity of the root columns is built once.
pub fn encode(schema: &SchemaRef, rows: RowBuffer) -> Result<RecordBatch, ArrowError> {
    let roots = NullBuffer::from(rows.has_root.as_slice());
    let float = |values: Vec<f64>| -> ArrayRef {
        Arc::new(Float64Array::new(values.into(), Some(roots.clone())))
    };
    let boolean = |values: &[bool]| -> ArrayRef {
        Arc::new(BooleanArray::new(values.into(), Some(roots.clone())))
    };
    let mut arrays: Vec<ArrayRef> = vec![Arc::new(UInt64Array::from(rows.design))];
    arrays.extend(
        rows.swept
            .into_iter()
            .map(|c| Arc::new(Float64Array::from(c)) as ArrayRef),
    );
    arrays.push(Arc::new(UInt8Array::new(
        rows.root.into(),
        Some(roots.clone()),
    )));
    arrays.push(Arc::new(StringArray::from_iter_values(
        rows.status.iter().map(|s| s.name()),
    )));
    arrays.push(float(rows.lambda_rad2_per_s2));
    arrays.push(float(rows.omega_hz));
    arrays.extend(
        rows.solved
            .into_iter()
            .chain(rows.solved_gamma_inertial)
            .map(float),
    );
    arrays.push(boolean(&rows.in_bounds));
    arrays.push(boolean(&rows.outside_body));
    arrays.push(boolean(&rows.feasible));
    if schema.fields().len() > arrays.len() {
        arrays.push(Arc::new(Float64Array::from(rows.score)));
    }
    RecordBatch::try_new(schema.clone(), arrays)
}
