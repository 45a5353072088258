//! The kernel spec file `xtask/kernels.toml`: which problems, mount counts and solved sets to
//! generate kernels for, and which selections to record as refused.

use serde::Deserialize;

use crate::problem::Plane;

/// The design problem of a kernel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ProblemKind {
    /// Condition (i) for the powertrain mounts (Example II).
    ConditionI,
    /// Least squares of conditions (i) and (ii), P4 = λ I_x1 held (Example III).
    LeastSquares,
    /// The decoupled-frame conditions (31) for the frame mounts (Example IV).
    Frame,
    /// (31) as printed: the translational rows with the coupling stiffness −K_g1,g2 (Eq. 14).
    FramePrinted,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KernelSpec {
    pub name: String,
    pub problem: ProblemKind,
    pub mounts: usize,
    #[serde(default)]
    pub plane: Plane,
    pub solved: Vec<String>,
    /// Where the selection comes from, for the documentation.
    #[serde(default)]
    pub note: String,
    /// In `[[refused]]` only: a selection with finitely many solutions whose template kernel
    /// misses the stability targets of `cargo xtask stability`, and by how much.
    #[serde(default)]
    pub unstable: Option<String>,
}

/// A TRA alignment selection (Eqs. 30, B7–B9): three unknowns among τ and the frame inertia.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AlignmentSpec {
    pub name: String,
    pub unknowns: Vec<String>,
    #[serde(default)]
    pub note: String,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpecFile {
    #[serde(default)]
    pub kernel: Vec<KernelSpec>,
    /// Selections that must be refused; the refusals are recorded in DERIVATION.md.
    #[serde(default)]
    pub refused: Vec<KernelSpec>,
    #[serde(default)]
    pub alignment: Vec<AlignmentSpec>,
}

impl SpecFile {
    pub fn parse(text: &str) -> Result<Self, String> {
        toml::from_str(text).map_err(|e| format!("kernels.toml: {e}"))
    }
}
