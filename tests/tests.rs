//! The runtime crate's integration tests, one test binary (as ripgrep's `tests/tests.rs`): each
//! file of `tests/` is a module here, and the helpers in `common/` are compiled once for all.
//! Every module shares this process, so no test may change process-wide state (environment,
//! current directory, rayon's global pool); the binary runs as a child process with its own.
//! Run one module with `cargo test -p rollaxis --test tests <module>::`.

mod common;

mod alignment;
mod alignment_kernels;
mod alignment_sensitivity;
mod assembly;
mod batched_kernels;
mod batched_template_kernels;
mod cli_bad_input;
mod cli_coupling;
mod cli_example;
mod cli_frf;
mod cli_hardening;
mod cli_modes_check;
mod cli_saved_design;
mod cli_sensitivity;
mod cli_solve;
mod coupling;
mod design_examples;
mod design_family;
mod design_file;
mod design_singular;
mod diagnostics;
mod engine_orders;
mod frame_condition_readings;
mod frf;
mod fuzz;
mod kernel_sensitivity;
mod kernels_vs_model;
mod levenberg_marquardt;
mod modal;
mod numeric_unknowns;
mod sensitivity;
mod suspension;
mod sweep_cli;
mod sweep_evaluators;
mod sweep_files;
mod sweep_merge_cli;
mod sweep_parameters_cli;
mod sweep_stiffness_cli;
mod template_eigen;
mod template_kernels;
mod transform;
