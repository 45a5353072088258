//! Files the CLI writes: FRF and coupling tables (CSV) and plots (PNG); always written
//! atomically, never left half-written. The sweep's own files (CSV, Parquet, the plane plot)
//! live with the sweep (`sweep::file`, `sweep::plot`), on top of `atomic` and `destination`.

pub mod atomic;
pub mod coupling_csv;
pub mod coupling_plot;
pub mod destination;
pub mod font;
pub mod frf_csv;
pub mod frf_plot;
pub mod spectrum_chart;
pub mod tolerance_plot;
