//! The identity of a sweep's rows, hashed: a checkpoint or a part file of another sweep is not
//! resumed or merged with this one.

use crate::sweep::feasibility::Bounds;
use crate::sweep::file::Format;
use crate::sweep::provenance;
use crate::sweep::run::CHUNK_DESIGNS;
use crate::sweep::setup::Plan;
use crate::sweep::shard::Shard;
use crate::sweep::space::DesignSpace;

/// Everything that determines the rows of the whole sweep, as text; the shard, format and
/// chunking only decide which of them a file holds and how.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SweepIdentity(Vec<String>);

impl SweepIdentity {
    /// The solver (kernel name or `numeric`), the plan's base design and selection, the axes
    /// and sampling of `space`, and the row options: the bounds and the score column. (A sweep
    /// with a γ range only keeps the fingerprint it had before ranges could be named.)
    pub fn new(
        solver: &str,
        plan: &Plan,
        space: &DesignSpace,
        bounds: &Bounds,
        score: bool,
    ) -> Self {
        let mut row_options = format!("{:?} {score}", bounds.gamma);
        if !bounds.named.is_empty() {
            row_options += &format!(" {:?}", bounds.named);
        }
        Self(vec![
            solver.to_string(),
            format!("{:?}", plan.design),
            format!("{:?}", plan.selection),
            space
                .axes()
                .iter()
                .map(|a| a.to_string())
                .collect::<Vec<_>>()
                .join(" "),
            space.sampling().to_string(),
            row_options,
        ])
    }

    /// The fingerprint of the whole sweep, shared by its shards (the part record's `sweep`).
    pub fn sweep(&self) -> String {
        fingerprint(&self.0)
    }

    /// The fingerprint of one output file: the sweep, its shard, format and chunk size, which
    /// a resumed run must match.
    pub fn file(&self, shard: Shard, format: Format) -> String {
        let mut parts = self.0.clone();
        parts.extend([shard.to_string(), format!("{format:?} {CHUNK_DESIGNS}")]);
        fingerprint(&parts)
    }
}

fn fingerprint(parts: &[String]) -> String {
    format!("rollaxis-sweep-v3-{:016x}", provenance::hash(parts))
}
