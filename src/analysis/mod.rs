//! What the assembled model says: modes, harmonic responses, decoupling diagnostics and the
//! powertrain–frame coupling.

pub mod coupling;
pub mod coupling_bands;
pub mod diagnostics;
pub mod engine_orders;
pub mod frame_condition;
pub mod frf;
pub mod modal;
pub mod tolerance;
pub mod zero_hz;
