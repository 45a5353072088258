//! The derivation's integration tests, one test binary (as the runtime crate's `tests/tests.rs`):
//! each file of `tests/` is a module here, the helpers in `common/` compiled once for all; the
//! generated kernels are the crate `rollaxis-kernels`. Symbolica allows one thread without a
//! licence, so run `cargo test -p rollaxis-derive -- --test-threads=1`; one module with
//! `cargo test -p rollaxis-derive --test tests <module>:: -- --test-threads=1`.

mod common;

use rollaxis_kernels as generated;

mod alignment;
mod classification;
mod kernels;
mod least_squares;
mod least_squares_kernels;
mod operation_counts;
mod printed;
mod singular_p;
mod snapshots;
mod symbols;
mod templates;
