//! `rollaxis solve`: the flags of a solved selection (`report::solve` solves, reports and
//! renders it).

use std::path::PathBuf;

use clap::Args;
use rollaxis::design::numeric::{Condition, FrameCondition};
use rollaxis::design::parameters::Unknown;

pub use rollaxis::report::solve::*;

use super::values;

#[derive(Debug, Default, Args)]
pub struct SolveArgs {
    /// One of the paper's selections on --design: 2 (Example II), 3 (Example III), 4 (Example IV,
    /// on the lowest Example II root).
    #[arg(long, value_name = "N", value_parser = preset_number,
          conflicts_with_all = ["condition", "solved", "kernel"])]
    pub preset: Option<u32>,
    /// A generated closed-form kernel by name (see --list-kernels): its selection on --design.
    #[arg(long, value_name = "NAME", conflicts_with_all = ["condition", "solved"])]
    pub kernel: Option<String>,
    /// List the generated kernels and the selections they solve, and exit.
    #[arg(long, conflicts_with_all = ["preset", "condition", "solved", "kernel", "fix", "bounds",
                                      "family"])]
    pub list_kernels: bool,
    /// The condition to satisfy: powertrain (16a), frame (31a–e) or least-squares (Appendix A).
    #[arg(long, value_parser = condition_name)]
    pub condition: Option<Condition>,
    /// The reading of the frame condition (31a–e) for --condition frame and --preset 4: printed
    /// (default: the print's signs in (31a, b); numeric solver) or derived (the model's; a
    /// generated kernel where one exists).
    #[arg(long, value_name = "derived|printed", value_parser = frame_condition_name)]
    pub frame_condition: Option<FrameCondition>,
    /// The unknowns to solve, comma-separated: locations γ (g<axis>_<m|b><mount>, e.g. gy_m2,gz_b4)
    /// and principal stiffnesses in N/m (k<axis>_<m|b><mount>_n_per_m); λ is always solved.
    #[arg(long, value_name = "NAMES", value_delimiter = ',')]
    pub solved: Vec<Unknown>,
    /// Set a γ or a principal stiffness (N/m) that is not solved (repeatable); the others keep
    /// the design's (or preset's) value.
    #[arg(long = "fix", value_name = "NAME=VALUE", value_parser = values::assignment::<Unknown>)]
    pub fix: Vec<(Unknown, f64)>,
    /// Least squares: another member of the family of equally good designs, by its coefficients
    /// along the reported null-space basis (one per direction, comma-separated, e.g. 0.1,-0.2,0);
    /// λ_TRA is solved again for the member.
    #[arg(long, value_name = "C1,C2,…", value_delimiter = ',', allow_hyphen_values = true,
          value_parser = values::finite, conflicts_with = "kernel")]
    pub family: Vec<f64>,
    /// Solve with the numeric solver even when a generated kernel solves the selection (a
    /// cross-check; about 4000 times slower than a kernel).
    #[arg(long)]
    pub numeric: bool,
    /// Range of acceptable γ: fixed values must lie in it, solved values outside it are flagged.
    #[arg(long, value_name = "LO:HI", value_parser = values::bounds, allow_hyphen_values = true)]
    pub bounds: Option<(f64, f64)>,
    /// Write the solved layout of the lowest root (or of --root) as a design file.
    #[arg(long, value_name = "FILE.toml")]
    pub save_design: Option<PathBuf>,
    /// The root --save-design writes: 0 is the lowest Ω_TRA (as in the sweep's `root` column).
    #[arg(long, value_name = "K", requires = "save_design")]
    pub root: Option<usize>,
    /// Per root, ∂Ω_TRA/∂p, the elasticity p/Ω ∂Ω/∂p and ∂(solved)/∂p for every fixed
    /// parameter, by implicit differentiation of the condition on the assembled model.
    #[arg(long, conflicts_with = "family")]
    pub sensitivity: bool,
}

pub fn preset_number(s: &str) -> Result<u32, String> {
    match s.trim() {
        "2" => Ok(2),
        "3" => Ok(3),
        "4" => Ok(4),
        _ => Err(format!("`{s}` is not a preset (available: 2, 3, 4)")),
    }
}

pub fn condition_name(s: &str) -> Result<Condition, String> {
    Condition::ALL
        .into_iter()
        .find(|c| c.name() == s.trim())
        .ok_or_else(|| {
            format!("`{s}` is not a condition (available: powertrain, frame, least-squares)")
        })
}

/// `--frame-condition derived|printed`.
pub fn frame_condition_name(s: &str) -> Result<FrameCondition, String> {
    FrameCondition::ALL
        .into_iter()
        .find(|c| c.name() == s.trim())
        .ok_or_else(|| format!("`{s}` is not a frame condition (available: derived, printed)"))
}

impl SolveArgs {
    /// The selection the flags ask for (`--list-kernels` is the command's own).
    pub fn request(&self) -> SolveRequest {
        SolveRequest {
            preset: self.preset,
            kernel: self.kernel.clone(),
            condition: self.condition,
            frame_condition: self.frame_condition,
            solved: self.solved.clone(),
            fix: self.fix.clone(),
            family: self.family.clone(),
            numeric: self.numeric,
            bounds: self.bounds,
            save_design: self.save_design.clone(),
            root: self.root,
            sensitivity: self.sensitivity,
        }
    }
}
