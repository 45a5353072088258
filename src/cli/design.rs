//! `rollaxis design`: print the embedded default design file, or validate a design file and
//! summarise what it describes (`report::design`).

use clap::Args;

use rollaxis::design_file::DEFAULT_DESIGN_TOML;

pub use rollaxis::report::design::*;

#[derive(Debug, Args)]
pub struct DesignArgs {
    /// Print the embedded default design (Table 1, Example I) as a TOML design file to start from.
    #[arg(long)]
    pub print_default: bool,
}

pub fn default_toml() -> &'static str {
    DEFAULT_DESIGN_TOML
}
