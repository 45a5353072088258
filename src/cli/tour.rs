//! `rollaxis` without a command: the examples of `example::EXAMPLES` marked for the tour (the
//! baseline, and Example II solved and drawn against it) on the base design, writing into ./out/.

use std::path::Path;

use rollaxis::analysis::frf::FrfSettings;

use super::CliError;
use super::example::{self, EXAMPLES};
use super::loaded;

const OUT_DIR: &str = "out";

pub fn run(design: Option<&Path>, json: bool) -> Result<String, CliError> {
    let base = loaded::load(design)?;
    // The spectrum grid of the conventions (1 N·m, 0–70 Hz).
    let grid = FrfSettings::default();
    let reports = EXAMPLES
        .iter()
        .filter(|e| e.in_tour)
        .map(|e| example::run(e, &base, Path::new(OUT_DIR), &[], None, &grid, None))
        .collect::<Result<Vec<_>, _>>()?;
    if json {
        return super::json_text(&reports);
    }
    let mut out = format!(
        "rollaxis: a short tour on {} ({})\n\
         Commands: modes, frf, check, design, example N, solve, align; `rollaxis --help` for \
         more.\n\n",
        base.design.name, base.origin
    );
    for r in &reports {
        out.push_str(&example::render(r));
        out.push('\n');
    }
    Ok(out)
}
