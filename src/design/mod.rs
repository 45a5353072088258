//! Design solvers: choose which mount parameters to solve so that the decoupling conditions hold
//! (Sections 5–6), by closed-form kernels or numerically.

pub mod alignment;
pub mod alignment_sensitivity;
pub mod conditions;
pub mod coupled_roll;
pub mod homotopy;
pub mod kernel;
pub mod kernel_input;
pub mod kernel_sensitivity;
pub mod layout;
pub mod levenberg_marquardt;
pub mod null_space;
pub mod numeric;
pub mod parameters;
pub mod perturb;
pub mod polynomial;
pub mod presets;
pub mod printed_frame;
pub mod sensitivity;
pub mod solver;
pub mod template_check;
