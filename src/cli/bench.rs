//! `rollaxis bench`: speed of the Example II kernel, the numeric solver and a sweep, and of the
//! Example III least-squares kernel and its sweep, measured in one run (the harness in
//! `bench/harness.rs`). Build with `--release` for numbers worth quoting.

mod harness;

use clap::Args;

use harness::{BenchReport, BenchSettings};

use super::CliError;
use super::table::Table;

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Designs in the sweep measurement.
    #[arg(long, value_name = "N", default_value_t = 2_000_000,
          value_parser = clap::value_parser!(u64).range(1..))]
    pub sweep_designs: u64,
}

pub fn run(args: &BenchArgs) -> Result<BenchReport, CliError> {
    let settings = BenchSettings {
        sweep_designs: args.sweep_designs,
        ..BenchSettings::default()
    };
    harness::run(&settings).map_err(|e| CliError::Bench(Box::new(e)))
}

pub fn render(r: &BenchReport) -> String {
    let ns = |v: f64| format!("{v:.1}");
    let mut t = Table::new(["measurement", "median"]);
    t.row([
        format!("kernel {} [ns/design]", r.kernel),
        ns(r.kernel_ns_per_design),
    ]);
    t.row([
        "kernel with γ ↔ r mapping [ns/design]".to_string(),
        ns(r.evaluator_ns_per_design),
    ]);
    t.row([
        format!("batched kernel, {} [ns/design]", r.batched_instruction_set),
        ns(r.batched_ns_per_design),
    ]);
    t.row([
        "batched speed-up over scalar".to_string(),
        format!("{:.1}×", r.batched_speedup_over_scalar),
    ]);
    t.row([
        "numeric solver [ns/design]".to_string(),
        ns(r.numeric_ns_per_design),
    ]);
    t.row([
        "kernel speed-up over numeric".to_string(),
        format!("{:.0}×", r.kernel_speedup_over_numeric),
    ]);
    if let (Some(name), Some(ns_t), Some(speedup)) = (
        &r.template_kernel,
        r.template_ns_per_design,
        r.template_speedup_over_numeric,
    ) {
        t.row([format!("template kernel {name} [ns/design]"), ns(ns_t)]);
        if let Some(ns_b) = r.template_batched_ns_per_design {
            t.row([
                format!("template kernel {name} batched [ns/design]"),
                ns(ns_b),
            ]);
        }
        t.row([
            "template speed-up over numeric (same designs)".to_string(),
            format!("{speedup:.0}×"),
        ]);
    }
    for case in &r.sweep_cases {
        let efficiency = format!(
            ", {:.0} % of threads × batched kernel; kernel {:.0} % of its CPU time",
            100.0 * case.efficiency,
            100.0 * case.cpu_efficiency
        );
        t.row([
            format!(
                "sweep {}, {} designs, {} threads [designs/s]",
                case.name, case.designs, case.threads
            ),
            format!("{:.3e}{efficiency}", case.designs_per_s),
        ]);
    }
    t.row([
        "least-squares kernel, Example III (scalar) [ns/design]".to_string(),
        ns(r.least_squares_ns_per_design),
    ]);
    t.row([
        "least-squares kernel, Example III (batched) [ns/design]".to_string(),
        ns(r.least_squares_batched_ns_per_design),
    ]);
    t.row([
        format!(
            "sweep Example III, lhs_top, {} threads [designs/s]",
            r.threads
        ),
        format!("{:.3e}", r.example_iii_sweep_designs_per_s),
    ]);
    format!(
        "Benchmark on {} threads: {} designs × {} repetitions (numeric: {} designs)\n{t}",
        r.threads, r.designs, r.repetitions, r.numeric_designs
    )
}
