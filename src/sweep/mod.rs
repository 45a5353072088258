//! Design sweeps: many designs that differ in their fixed parameters, each solved for
//! its decoupling roots, with feasibility and an optional decoupling score, in parallel, streamed
//! to CSV or Parquet, reproducible, shardable and resumable.

pub mod design_rows;
pub mod evaluator;
pub mod feasibility;
pub mod file;
pub mod fingerprint;
pub mod kernel_evaluator;
pub mod merge;
pub mod numeric_evaluator;
pub mod objective_gradient;
pub mod optimize;
pub mod parameter;
pub mod part;
pub mod plane;
pub mod plot;
pub mod provenance;
pub mod random;
pub mod rows;
pub mod run;
pub mod score;
pub mod setup;
pub mod shard;
pub mod space;
pub mod table;
pub mod template_evaluator;
pub mod top;
pub mod variation;
mod wide;
