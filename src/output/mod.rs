//! Files the CLI writes: FRF and coupling tables (CSV) and plots (PNG), sweep tables (CSV,
//! Parquet); always written atomically, never left half-written.

pub mod atomic;
pub mod coupling_csv;
pub mod coupling_plot;
pub mod destination;
pub mod font;
pub mod frf_csv;
pub mod frf_plot;
pub mod spectrum_chart;
pub mod sweep_concat;
pub mod sweep_csv;
pub mod sweep_file;
pub mod sweep_parquet;
pub mod sweep_plot;
pub mod tolerance_plot;
