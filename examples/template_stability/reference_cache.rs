//! The numeric solver's roots of a run, kept for the next: the reference (total-degree homotopy)
//! is nearly all of a stability run's time (about 4 ms per design against microseconds for the
//! template and its checks), and it does not change when only the template kernels do. A
//! kernel's references live in `<dir>/<kernel>.txt`, one line per design, keyed by a hash of the
//! design (so a design drawn differently, e.g. by a changed locator kernel, is solved afresh),
//! every number as the bits of its f64 (so a cached run is the uncached run bit for bit).
//!
//! A change to the numeric solver or the model would make the cache stale without changing a
//! key, so before a cache is used its first designs are solved again and compared bit for bit
//! ([`PROBE_DESIGNS`]); any difference discards the kernel's cache. `--fresh-reference` ignores
//! the cache altogether.

use std::collections::HashMap;
use std::hash::{DefaultHasher, Hash, Hasher};
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use rollaxis::design::parameters::GammaDesign;
use rollaxis::design::template_check::{ReferenceRoot, reference_roots};
use rollaxis::kernels::TemplateInfo;

/// Cached designs solved again before the cache is trusted.
pub const PROBE_DESIGNS: usize = 200;

pub struct ReferenceCache {
    path: Option<PathBuf>,
    roots: HashMap<u64, Vec<ReferenceRoot>>,
    added: usize,
}

/// The key of a design: a hash of its every field (`Debug` prints each f64 so that it reads
/// back to the same bits).
pub fn design_key(design: &GammaDesign) -> u64 {
    let mut h = DefaultHasher::new();
    format!("{design:?}").hash(&mut h);
    h.finish()
}

fn encode(key: u64, roots: &[ReferenceRoot]) -> String {
    let mut line = format!("{key:016x}");
    for r in roots {
        line.push_str(&format!(
            " {:016x},{:016x}",
            r.lambda.to_bits(),
            r.max_residual.to_bits()
        ));
        for v in &r.solved {
            line.push_str(&format!(",{:016x}", v.to_bits()));
        }
    }
    line
}

fn decode(line: &str) -> Option<(u64, Vec<ReferenceRoot>)> {
    let mut fields = line.split(' ');
    let key = u64::from_str_radix(fields.next()?, 16).ok()?;
    let roots = fields
        .map(|root| {
            let bits: Vec<f64> = root
                .split(',')
                .map(|b| u64::from_str_radix(b, 16).ok().map(f64::from_bits))
                .collect::<Option<_>>()?;
            let [lambda, max_residual, solved @ ..] = bits.as_slice() else {
                return None;
            };
            Some(ReferenceRoot {
                lambda: *lambda,
                solved: solved.to_vec(),
                max_residual: *max_residual,
            })
        })
        .collect::<Option<_>>()?;
    Some((key, roots))
}

impl ReferenceCache {
    /// The cache of `info` in `dir` (`None`: no cache, every reference computed); unless `load`,
    /// it starts empty and what the run computes replaces it. A file that does not parse is
    /// ignored, with a message.
    pub fn open(dir: Option<&Path>, info: &TemplateInfo, load: bool) -> Self {
        let path = dir.map(|d| d.join(format!("{}.txt", info.name)));
        let mut roots = HashMap::new();
        let text = path
            .as_ref()
            .filter(|_| load)
            .and_then(|p| std::fs::read_to_string(p).ok());
        if let Some(text) = text {
            match text.lines().map(decode).collect::<Option<Vec<_>>>() {
                Some(entries) => roots.extend(entries),
                None => eprintln!("{}: reference cache unreadable, ignored", info.name),
            }
        }
        Self {
            path,
            roots,
            added: 0,
        }
    }

    /// Solves the first [`PROBE_DESIGNS`] cached designs of `designs` again; the cache is
    /// dropped unless every one agrees bit for bit.
    pub fn probe(&mut self, designs: &[GammaDesign], info: &'static TemplateInfo) {
        let cached: Vec<(&GammaDesign, &Vec<ReferenceRoot>)> = designs
            .iter()
            .filter_map(|d| self.roots.get(&design_key(d)).map(|r| (d, r)))
            .take(PROBE_DESIGNS)
            .collect();
        let disagree = cached
            .par_iter()
            .position_first(|(d, r)| reference_roots(d, info) != **r);
        if let Some(i) = disagree {
            eprintln!(
                "{}: the cached reference of probe design {i} is not the numeric solver's: cache discarded",
                info.name
            );
            self.roots.clear();
        } else if !cached.is_empty() {
            eprintln!(
                "{}: reference cache confirmed on {} designs",
                info.name,
                cached.len()
            );
        }
    }

    /// The reference roots of every design, from the cache or the numeric solver (in parallel).
    pub fn references(
        &mut self,
        designs: &[GammaDesign],
        info: &'static TemplateInfo,
    ) -> Vec<Vec<ReferenceRoot>> {
        let keys: Vec<u64> = designs.iter().map(design_key).collect();
        let references: Vec<Vec<ReferenceRoot>> = designs
            .par_iter()
            .zip(&keys)
            .map(|(d, k)| {
                self.roots
                    .get(k)
                    .cloned()
                    .unwrap_or_else(|| reference_roots(d, info))
            })
            .collect();
        for (k, r) in keys.into_iter().zip(&references) {
            if let std::collections::hash_map::Entry::Vacant(e) = self.roots.entry(k) {
                e.insert(r.clone());
                self.added += 1;
            }
        }
        references
    }

    /// Writes the cache (through a temporary file) when a run added to it.
    pub fn save(&self) -> std::io::Result<()> {
        let (Some(path), true) = (&self.path, self.added > 0) else {
            return Ok(());
        };
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir)?;
        }
        let mut keys: Vec<&u64> = self.roots.keys().collect();
        keys.sort();
        let mut text = String::new();
        for k in keys {
            text.push_str(&encode(*k, &self.roots[k]));
            text.push('\n');
        }
        let tmp = path.with_extension("txt.tmp");
        std::fs::write(&tmp, text)?;
        std::fs::rename(&tmp, path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_reads_back_to_the_same_bits() {
        let roots = vec![
            ReferenceRoot {
                lambda: 1.234_567_890_123e5,
                solved: vec![-0.1, f64::MIN_POSITIVE, 3.0e300],
                max_residual: 1e-16,
            },
            ReferenceRoot {
                lambda: 7.0,
                solved: vec![],
                max_residual: 0.0,
            },
        ];
        assert_eq!(decode(&encode(42, &roots)), Some((42, roots)));
        assert_eq!(decode(&encode(7, &[])), Some((7, vec![])));
        assert_eq!(decode("zz 1,2"), None);
    }
}
