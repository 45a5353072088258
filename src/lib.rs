//! rollaxis: powertrain mounting systems designed by torque roll axis (TRA) decoupling on a compliant
//! frame (Liette, Dreyer & Singh 2014). Modules follow the physics: `model` → `transform` (Γ_TRA) →
//! `assembly` (Eqs. 6–15) → `analysis` (modes, responses, diagnostics) → `design` (solvers, with the
//! generated closed-form `kernels`) → `sweep`; `report` turns them into the commands' results and
//! `output` writes files. The command line lives in the binary (`src/main.rs`, `src/cli/`); see
//! ARCHITECTURE.md for the layers.

pub mod analysis;
pub mod assembly;
pub mod design;
pub mod design_file;
pub mod kernels;
pub mod model;
pub mod output;
pub mod report;
pub mod sweep;
pub mod transform;
