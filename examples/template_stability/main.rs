//! `cargo xtask stability` runs this (release build): every template kernel against the numeric
//! solver on random designs of its structure, plus near-degenerate ones, and writes
//! `generated/STABILITY.md` (through a temporary file, so it is never half-written).
//!
//! Usage: `template_stability <designs per kernel> <output path> [--kernel NAME]…
//! [--reference-cache DIR] [--fresh-reference]`. With `--kernel`, only the named kernels are
//! run; every other kernel keeps its row of the report already at the output path (and is run
//! when it has none), so that a long run can be done kernel by kernel. With `--reference-cache`,
//! the numeric solver's roots are kept in DIR and reused (see `reference_cache`);
//! `--fresh-reference` recomputes them all (and refreshes the cache).

mod reference_cache;

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use rayon::prelude::*;

use rollaxis::design::parameters::GammaDesign;
use rollaxis::design::template_check::{
    Degeneracy, Lcg, PHYSICAL_GAMMA, compare_with, random_design,
};
use rollaxis::kernels::{TEMPLATE_KERNELS, TemplateInfo};

use reference_cache::ReferenceCache;

/// The targets generated/STABILITY.md states: median and 99th percentile of log10 relative
/// error, failure rate.
const MEDIAN_TARGET: f64 = -12.0;
const P99_TARGET: f64 = -8.0;
const FAILURE_TARGET: f64 = 1e-4;

struct Tally {
    designs: usize,
    errors: Vec<f64>,
    failures: usize,
    refused: usize,
    ill_conditioned: usize,
    reference_missed: usize,
    beyond_physical: usize,
}

/// The designs are drawn in sequence (the same for a seed whatever the thread count).
fn draw(
    info: &'static TemplateInfo,
    designs: usize,
    degeneracy: Degeneracy,
    seed: u64,
) -> Vec<GammaDesign> {
    let mut rng = Lcg(seed);
    (0..designs)
        .map(|_| random_design(info, &mut rng, degeneracy))
        .collect()
}

/// The designs compared on every core, their references from `cache` where it has them.
fn run(info: &'static TemplateInfo, drawn: &[GammaDesign], cache: &mut ReferenceCache) -> Tally {
    let references = cache.references(drawn, info);
    let comparisons: Vec<_> = drawn
        .par_iter()
        .zip(&references)
        .map(|(d, r)| compare_with(d, info, r))
        .collect();
    let mut t = Tally {
        designs: drawn.len(),
        errors: Vec::new(),
        failures: 0,
        refused: 0,
        ill_conditioned: 0,
        reference_missed: 0,
        beyond_physical: 0,
    };
    for c in comparisons {
        t.errors.extend(c.log10_errors);
        t.failures += usize::from(c.failed);
        t.refused += usize::from(c.refused.is_some());
        t.ill_conditioned += c.ill_conditioned;
        t.reference_missed += c.reference_missed;
        t.beyond_physical += c.beyond_physical;
    }
    t.errors.sort_by(f64::total_cmp);
    t
}

fn quantile(sorted: &[f64], q: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    let i = ((sorted.len() - 1) as f64 * q).round() as usize;
    Some(sorted[i])
}

fn fmt(v: Option<f64>) -> String {
    v.map_or_else(|| "—".to_string(), |x| format!("{x:.1}"))
}

/// The command line.
struct Args<'a> {
    designs: usize,
    path: &'a str,
    /// The kernels to run (all when empty).
    kernels: Vec<&'a str>,
    reference_cache: Option<&'a Path>,
    fresh_reference: bool,
}

fn parse(args: &[String]) -> Result<Args<'_>, String> {
    let usage = "usage: template_stability <designs per kernel> <output path> [--kernel NAME]… \
                 [--reference-cache DIR] [--fresh-reference]";
    let (Some(designs), Some(path)) = (
        args.first()
            .and_then(|a| a.parse::<usize>().ok())
            .filter(|n| *n > 0),
        args.get(1),
    ) else {
        return Err(usage.to_string());
    };
    let mut parsed = Args {
        designs,
        path,
        kernels: Vec::new(),
        reference_cache: None,
        fresh_reference: false,
    };
    let mut rest = args[2..].iter();
    while let Some(flag) = rest.next() {
        if flag == "--fresh-reference" {
            parsed.fresh_reference = true;
            continue;
        }
        if flag == "--reference-cache" {
            let dir = rest
                .next()
                .ok_or_else(|| format!("--reference-cache needs a directory; {usage}"))?;
            parsed.reference_cache = Some(Path::new(dir));
            continue;
        }
        let (true, Some(name)) = (flag == "--kernel", rest.next()) else {
            return Err(format!("unexpected argument `{flag}`; {usage}"));
        };
        if !TEMPLATE_KERNELS.iter().any(|k| k.name == name) {
            let names: Vec<&str> = TEMPLATE_KERNELS.iter().map(|k| k.name).collect();
            return Err(format!(
                "--kernel: no template kernel `{name}` (template kernels: {})",
                names.join(", ")
            ));
        }
        parsed.kernels.push(name.as_str());
    }
    Ok(parsed)
}

/// The rows of a report, by kernel name (the first cell, in backticks).
fn report_rows(report: &str) -> Vec<(&str, &str)> {
    report
        .lines()
        .filter_map(|line| {
            let name = line.strip_prefix("| `")?.split('`').next()?;
            Some((name, line))
        })
        .collect()
}

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Args {
        designs,
        path,
        kernels: selected,
        reference_cache,
        fresh_reference,
    } = match parse(&args) {
        Ok(parsed) => parsed,
        Err(e) => {
            eprintln!("{e}");
            return std::process::ExitCode::from(2);
        }
    };
    let previous = if selected.is_empty() {
        String::new()
    } else {
        std::fs::read_to_string(path).unwrap_or_default()
    };
    let kept = report_rows(&previous);
    let mut out = String::new();
    out.push_str("<!-- @generated by `cargo xtask stability` — do not edit -->\n");
    out.push_str("# Stability of the elimination-template kernels\n\n");
    let _ = writeln!(
        out,
        "Each template kernel against the numeric solver (total-degree homotopy, the reference) on \
         the random designs of its structure counted under \"designs\" (Example I's element, stiffness × 0.5–2, \
         principal axes tilted in three angles for general-plane kernels or rotated about the TRA \
         for mounting-plane ones, γ in 0.5–1.5), and on a hundredth as many near-degenerate designs of \
         each kind \
         (two mounts 1e-6 apart in γ; one mount 1e-6 as stiff). Error: log10 of the largest \
         relative difference in λ and the solved γ between a reference root and the nearest \
         template root, over all real positive reference roots. A design fails when a reference \
         root is not recovered to 1e-8 (or, for a root so ill-conditioned that the two roots' \
         residuals on the assembled model allow more, to the first-order bound 2 ‖J⁻¹‖ (ρ_ref + \
         ρ_template): counted under \"ill-conditioned\") or the template returns a root that is \
         not one of the model; a template root the reference lacks is counted under \"reference \
         misses\", not as a failure, when the assembled model confirms it: the numeric solver's own polish \
         (Levenberg–Marquardt on the assembled model in the solved values and λ, λ started from \
         the projection of K e4 onto M e4 at the root's γ) converges to it, to 1e-8 in every \
         solved value and λ, with a residual ≤ 1e-13 of the terms (mostly real roots far out, \
         γ ~ 1e4–1e6, λ ~ 1e13–1e16, that the reference's homotopy drops as \"at infinity\"). \
         Template roots with a solved |γ| > {PHYSICAL_GAMMA} (confirmed or not) are counted under \
         \"beyond |γ| {PHYSICAL_GAMMA}\"; γ of Eq. (25) is in units of the first mount's \
         coordinates, so how far out that is depends on the layout (a count, not a test: most of \
         the frame kernel's roots are counted there). A design the template refuses (rank loss) goes to the numeric solver at run time \
         and is counted apart. Targets: median ≤ {MEDIAN_TARGET}, p99 ≤ {P99_TARGET}, failure \
         rate ≤ {FAILURE_TARGET:e}. Each row is from the last run of its kernel (`cargo xtask \
         stability [designs] --kernel NAME` re-runs one and keeps the other rows).\n"
    );
    out.push_str(
        "| kernel | solutions | template | action matrix | designs | roots | median | p99 | failure rate | refused | ill-conditioned | reference misses | beyond \\|γ\\| 10 | near-degenerate: failures / refused | targets |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for info in TEMPLATE_KERNELS {
        let previous_row = kept.iter().find(|(name, _)| *name == info.name);
        if let (false, Some((_, row))) = (selected.contains(&info.name), previous_row) {
            out.push_str(row);
            out.push('\n');
            continue;
        }
        let start = Instant::now();
        let generic_designs = draw(info, designs, Degeneracy::Generic, 0x5EED);
        let mut cache = ReferenceCache::open(reference_cache, info, !fresh_reference);
        cache.probe(&generic_designs, info);
        let generic = run(info, &generic_designs, &mut cache);
        let coincident = run(
            info,
            &draw(info, designs / 100, Degeneracy::CoincidentMounts, 0xC0C0),
            &mut cache,
        );
        let soft = run(
            info,
            &draw(info, designs / 100, Degeneracy::SoftMount, 0x50F7),
            &mut cache,
        );
        if let Err(e) = cache.save() {
            eprintln!("{}: reference cache not written: {e}", info.name);
        }
        let (median, p99) = (
            quantile(&generic.errors, 0.5),
            quantile(&generic.errors, 0.99),
        );
        let rate = generic.failures as f64 / generic.designs as f64;
        let met = median.is_some_and(|m| m <= MEDIAN_TARGET)
            && p99.is_some_and(|p| p <= P99_TARGET)
            && rate <= FAILURE_TARGET;
        let _ = writeln!(
            out,
            "| `{}` | {} | {}×{} | {}×{} | {} | {} | {} | {} | {:.1e} | {} | {} | {} | {} | coincident {} / {}, soft {} / {} | {} |",
            info.name,
            info.solutions,
            info.template_size.0,
            info.template_size.1,
            info.solutions,
            info.solutions,
            generic.designs,
            generic.errors.len(),
            fmt(median),
            fmt(p99),
            rate,
            generic.refused,
            generic.ill_conditioned,
            generic.reference_missed,
            generic.beyond_physical,
            coincident.failures,
            coincident.refused,
            soft.failures,
            soft.refused,
            if met { "met" } else { "MISSED" }
        );
        eprintln!("{}: {:.1} s", info.name, start.elapsed().as_secs_f64());
    }
    let tmp = format!("{path}.tmp");
    if let Err(e) = std::fs::write(&tmp, &out).and_then(|()| std::fs::rename(&tmp, path)) {
        eprintln!("cannot write {path}: {e}");
        return std::process::ExitCode::from(2);
    }
    std::process::ExitCode::SUCCESS
}
