//! Reading the tables the binary writes (sweep CSV and Parquet files) back in the tests.

use std::collections::HashMap;
use std::fs;
use std::path::Path;

use arrow_array::RecordBatch;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

/// CSV as a header and records of fields.
pub fn csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text =
        fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines
        .next()
        .expect("header")
        .split(',')
        .map(String::from)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

/// CSV as a header and rows that map the header's names to the fields.
pub fn csv_records(path: &Path) -> (Vec<String>, Vec<HashMap<String, String>>) {
    let (header, rows) = csv(path);
    let records = rows
        .into_iter()
        .map(|row| header.iter().cloned().zip(row).collect())
        .collect();
    (header, records)
}

/// The whole Parquet file as one record batch (a batch size above its row count).
pub fn parquet(path: &Path) -> RecordBatch {
    let mut batches: Vec<RecordBatch> =
        ParquetRecordBatchReaderBuilder::try_new(fs::File::open(path).expect("parquet"))
            .expect("a valid Parquet file")
            .with_batch_size(1 << 20)
            .build()
            .expect("reader")
            .collect::<Result<_, _>>()
            .expect("batches");
    assert_eq!(batches.len(), 1, "{}", path.display());
    batches.remove(0)
}
