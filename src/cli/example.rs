//! `rollaxis example N`: the flags of a worked example of the paper (`report::example` solves,
//! reports, draws and renders it).

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use rollaxis::design::numeric::FrameCondition;

pub use rollaxis::report::example::*;

use super::frf::GridArgs;
use super::solve;

#[derive(Debug, Args)]
pub struct ExampleArgs {
    /// Which example of the paper to run.
    #[arg(value_name = "N", value_parser = example_number)]
    pub number: u32,
    /// Directory for the spectrum CSV files and plots (created if missing).
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub out_dir: PathBuf,
    /// Section 7 alternatives to Example II, drawn with it as Fig. 11 (example 2 only; repeatable).
    #[arg(long, value_enum, value_name = "VARIANT")]
    pub variant: Vec<VariantFlag>,
    /// Also write every solved layout (each root) as a design file into DIR:
    /// example<N>_root<k>.toml, k = 0 the lowest (Example IV also example4_aligned_root<k>.toml).
    #[arg(long, value_name = "DIR")]
    pub save_designs: Option<PathBuf>,
    /// Example 4: the reading of the frame condition (31a–e) solved and drawn as Figs. 8–10:
    /// printed (default) or derived; the other is reported and drawn beside it.
    #[arg(long, value_name = "derived|printed", value_parser = solve::frame_condition_name)]
    pub frame_condition: Option<FrameCondition>,
    #[command(flatten)]
    pub grid: GridArgs,
}

fn example_number(s: &str) -> Result<u32, String> {
    let available = || {
        EXAMPLES
            .iter()
            .map(|e| e.number.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let n: u32 = s.trim().parse().map_err(|_| {
        format!(
            "`{s}` is not an example number (available: {})",
            available()
        )
    })?;
    if EXAMPLES.iter().any(|e| e.number == n) {
        Ok(n)
    } else {
        Err(format!(
            "there is no example {n} (available: {})",
            available()
        ))
    }
}

impl ExampleArgs {
    /// The Section 7 alternatives asked for.
    pub fn variants(&self) -> Vec<Variant> {
        self.variant.iter().map(|v| v.variant()).collect()
    }
}

/// `--variant`: the alternatives of Section 7 (Fig. 11), applied to the Example II design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum VariantFlag {
    /// μ1 and μ2 four times as large (4C).
    Damping4,
    /// Frame mounts ten times as stiff (10 K''_bi).
    FrameStiff10,
}

impl VariantFlag {
    fn variant(self) -> Variant {
        match self {
            VariantFlag::Damping4 => Variant::Damping4,
            VariantFlag::FrameStiff10 => Variant::FrameStiff10,
        }
    }
}
