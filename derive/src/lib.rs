//! Symbolic derivation of the TRA decoupling conditions of Liette, Dreyer and Singh (2014) from
//! the matrix model (Eqs. 6–15), and code generation of closed-form design kernels (Symbolica).
//!
//! Equation numbers refer to the paper. Every condition is derived from the block formulas;
//! the printed equations live in [`printed`] and are only compared against.

pub mod alignment;
pub mod artefact;
pub mod closed_form;
pub mod codegen;
pub mod compare;
pub mod compatibility;
pub mod conditions;
pub mod dense;
pub mod generate;
pub mod least_squares;
pub mod linalg;
pub mod model;
pub mod preamble;
pub mod principal;
pub mod printed;
pub mod problem;
pub mod report;
pub mod selection;
pub mod spec;
pub mod specialise;
pub mod symbols;
pub mod template;
pub mod theorem;
