//! The hand-written support of the kernels that `cargo xtask gen` writes into `generated/`
//! (the `rollaxis-kernels` crate): solution and registry types, lane arithmetic for one design
//! or a block of designs, the LU, roots and Newton step of the exact-condition kernels, the
//! batched driver, the elimination-template kernels' support and the linearisations of every
//! kernel's equations. The generated code calls these items by name; everything here is
//! ordinary Rust that rustfmt, clippy and rust-analyzer see, with no Symbolica.
//!
//! Only core/std and nalgebra; no allocation on the exact-condition paths, no panics on any
//! input, never NaN in an output.
// Index loops keep several arrays in step as the equations index them, and the lane code
// straight-line; `!(a > b)` is meant where it is written: it holds when either is NaN.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

mod affine;
mod alignment;
mod batch;
pub mod input;
mod kernel;
mod lanes;
mod least_squares;
mod sensitivity;
mod template;

pub use affine::*;
pub use alignment::*;
pub use batch::*;
pub use input::KernelInput;
pub use kernel::*;
pub use lanes::*;
pub use least_squares::*;
pub use sensitivity::*;
pub use template::*;
