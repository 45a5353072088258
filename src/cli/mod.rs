//! The `rollaxis` command line. Every command computes its whole report before printing or
//! writing anything, so a failure leaves neither partial output nor files behind.

mod align;
mod bench;
mod coupling;
mod coupling_engine;
mod design;
mod example;
mod frf;
mod optimize;
mod selection_flags;
mod solve;
mod sweep;
mod sweep_merge;
mod tolerance;
mod tour;
mod values;

use std::ffi::OsString;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use serde::Serialize;

use rollaxis::output::destination;
// The reports the commands print, as the library computes them; the submodules name them as
// `super::loaded`, `super::table`.
use rollaxis::report::{check, loaded, modes, table};

/// Every failure of a command is one of the library's report errors; all exit with code 2.
use rollaxis::report::ReportError as CliError;

#[derive(Debug, Parser)]
#[command(
    name = "rollaxis",
    version,
    about = "Powertrain mount design by torque roll axis decoupling on a compliant frame",
    long_about = "Powertrain mount design by torque roll axis (TRA) decoupling on a compliant frame \
                  (Liette, Dreyer & Singh 2014). Without a command: a short tour on the embedded \
                  default design, writing into ./out/."
)]
struct Cli {
    /// Design file (TOML). Default: the embedded Table 1 / Example I design.
    #[arg(long, global = true, value_name = "FILE")]
    design: Option<PathBuf>,
    /// Print machine-readable JSON instead of tables.
    #[arg(long, global = true)]
    json: bool,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Natural frequencies and kinetic energy distribution of the coupled system and its two
    /// decoupled sub-systems; marks the TRA roll mode.
    Modes,
    /// Displacement spectra of the powertrain in Γ_TRA for a harmonic torque (Fig. 4).
    Frf(frf::FrfArgs),
    /// Decoupling diagnostics: residuals of (16a)/(16b), λ_TRA, P and det P, compatibility (20).
    Check,
    /// Print the embedded default design, or validate --design and summarise it.
    Design(design::DesignArgs),
    /// Run one of the paper's examples (1–4): solve it from its inputs, print a Table 3-like
    /// report, write the spectrum CSV files and the paper's comparison plots into --out-dir.
    Example(example::ExampleArgs),
    /// Solve a selection of mount locations γ (a paper preset, or a condition and the γ to solve)
    /// on --design: every real root with λ_TRA > 0, confirmed on the assembled model.
    Solve(solve::SolveArgs),
    /// A solved layout built with tolerances: Ω_TRA, the coupled roll's θx energy fraction and
    /// the condition residual, first order and Monte Carlo side by side.
    Tolerance(tolerance::ToleranceArgs),
    /// Choose fixed parameters within --vary ranges for the best feasible solved design (the
    /// coupled roll's purity, or an FRF peak), optionally with Ω_TRA in a band.
    Optimize(optimize::OptimizeArgs),
    /// Frame inertia (or τ) that aligns the frame's TRA with the powertrain's (Eq. 30, B7–B9).
    Align(align::AlignArgs),
    /// Powertrain–frame coupling (coupling matrix D): per-frequency measures, the domain of
    /// validity of the grounded-powertrain model, and optionally engine-order responses.
    Coupling(coupling::CouplingArgs),
    /// Solve many designs: grid, random or Latin-hypercube sweeps of fixed γ, streamed to CSV or
    /// Parquet, with feasibility, an optional decoupling score and a --top summary.
    #[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
    Sweep(sweep_merge::SweepCommand),
    /// Time the Example II kernel, the numeric solver on the same designs, and a sweep on all
    /// cores (medians; use a release build).
    Bench(bench::BenchArgs),
}

/// Parses the arguments, runs the command, prints the result; exit code 2 on any error.
pub(crate) fn main() -> ExitCode {
    run(std::env::args_os())
}

/// Exit status of a sweep that stopped before its last design (`--time-limit`, SIGINT or
/// SIGTERM) and left its output resumable: the report is printed, but the job is not done.
pub const INCOMPLETE_EXIT_CODE: u8 = 3;

/// Tells the output writers which flag named which path, and which files are inputs.
fn register_paths(cli: &Cli) {
    use rollaxis::output::destination::{input, output};
    destination::reset();
    if let Some(design) = &cli.design {
        input("--design", design);
    }
    match &cli.command {
        Some(Command::Frf(args)) => {
            args.compare.iter().for_each(|p| input("--compare", p));
            args.out.iter().for_each(|p| output("--out", p));
            args.plot.iter().for_each(|p| output("--plot", p));
        }
        Some(Command::Coupling(args)) => {
            args.out.iter().for_each(|p| output("--out", p));
            args.plot.iter().for_each(|p| output("--plot", p));
        }
        Some(Command::Sweep(command)) => match &command.action {
            Some(sweep_merge::SweepAction::Merge(args)) => {
                args.parts.iter().for_each(|p| input("PART", p));
                output("--out", &args.out);
            }
            None => {
                command.sweep.out.iter().for_each(|p| output("--out", p));
                command.sweep.plot.iter().for_each(|p| output("--plot", p));
            }
        },
        Some(Command::Solve(args)) => {
            args.save_design
                .iter()
                .for_each(|p| output("--save-design", p));
        }
        Some(Command::Tolerance(args)) => {
            args.plot.iter().for_each(|p| output("--plot", p));
        }
        Some(Command::Optimize(args)) => {
            args.save_design
                .iter()
                .for_each(|p| output("--save-design", p));
        }
        Some(Command::Example(args)) => {
            output("--out-dir", &args.out_dir);
            args.save_designs
                .iter()
                .for_each(|p| output("--save-designs", p));
        }
        _ => {}
    }
}

/// Writes the report; a failure other than a closed pipe (`rollaxis modes | head`, the reader's
/// choice) is an error: a full disk must not pass for success.
fn print(text: &str) -> Result<(), std::io::Error> {
    let result = if destination::stdout_taken() {
        // stdout carries the data (`--out -`): the report goes beside it.
        let mut stderr = std::io::stderr().lock();
        stderr
            .write_all(text.as_bytes())
            .and_then(|()| stderr.flush())
    } else {
        let mut stdout = std::io::stdout().lock();
        stdout
            .write_all(text.as_bytes())
            .and_then(|()| stdout.flush())
    };
    match result {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => other,
    }
}

fn run(args: impl IntoIterator<Item = impl Into<OsString> + Clone>) -> ExitCode {
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            // clap prints help and version to stdout (exit 0) and usage errors to stderr (exit 2).
            let _ = e.print();
            return ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(CliError::EXIT_CODE));
        }
    };
    register_paths(&cli);
    match execute(&cli) {
        Ok((text, code)) => match print(&text) {
            Ok(()) => ExitCode::from(code),
            Err(e) => {
                eprintln!("error: cannot write the report to stdout: {e}");
                ExitCode::from(CliError::EXIT_CODE)
            }
        },
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(CliError::EXIT_CODE)
        }
    }
}

/// Runs the command and returns everything it prints, with the exit status.
fn execute(cli: &Cli) -> Result<(String, u8), CliError> {
    let mut code = 0;
    report(cli, &mut code).map(|text| (text, code))
}

/// Runs the command and returns everything it prints; `code` is set for a run that did not
/// fail but did not finish either.
fn report(cli: &Cli, code: &mut u8) -> Result<String, CliError> {
    let design = cli.design.as_deref();
    let json = cli.json;
    match &cli.command {
        None => tour::run(design, json),
        Some(Command::Modes) => {
            let r = modes::report(&loaded::load(design)?)?;
            output(json, &r, modes::render)
        }
        Some(Command::Check) => {
            let r = check::report(&loaded::load(design)?)?;
            output(json, &r, check::render)
        }
        Some(Command::Frf(args)) => {
            let settings = args.grid.settings()?;
            frf::check_paths(args.out.as_deref(), args.plot.as_deref())?;
            let mut all = vec![loaded::load(design)?];
            for path in &args.compare {
                all.push(loaded::load(Some(path))?);
            }
            let spectra = all
                .iter()
                .map(|l| frf::compute(l, &settings))
                .collect::<Result<Vec<_>, _>>()?;
            let written = frf::write_outputs(
                &spectra,
                &settings,
                args.out.as_deref(),
                args.plot.as_deref(),
            )?;
            let r = frf::FrfReport {
                settings: frf::settings_report(&settings),
                designs: spectra.iter().map(frf::peaks).collect(),
                written,
            };
            output(json, &r, frf::render)
        }
        Some(Command::Design(args)) if args.print_default => {
            if design.is_some() {
                return Err(CliError::Flag {
                    flag: "--print-default",
                    reason: "prints the embedded design; leave out --design".to_string(),
                });
            }
            let text = design::default_toml();
            if json {
                json_text(&serde_json::json!({ "design_toml": text }))
            } else {
                Ok(text.to_string())
            }
        }
        Some(Command::Design(_)) => {
            let r = design::summary(&loaded::load(design)?);
            output(json, &r, design::render)
        }
        Some(Command::Bench(args)) => {
            if design.is_some() {
                return Err(CliError::Flag {
                    flag: "--design",
                    reason: "bench times the Example II kernel on the paper's own designs (the \
                             same in every run, so results compare); it takes no design file"
                        .to_string(),
                });
            }
            let r = bench::run(args)?;
            output(json, &r, bench::render)
        }
        Some(Command::Sweep(sweep_merge::SweepCommand {
            action: Some(sweep_merge::SweepAction::Merge(args)),
            ..
        })) => {
            let r = sweep_merge::merge(args, design)?;
            output(json, &r, sweep_merge::render)
        }
        Some(Command::Sweep(command)) => {
            let loaded = design.map(|p| loaded::load(Some(p))).transpose()?;
            let r = sweep::run(&command.sweep, loaded.as_ref())?;
            if !r.complete {
                *code = INCOMPLETE_EXIT_CODE;
            }
            output(json, &r, sweep::render)
        }
        Some(Command::Example(args)) => {
            let base = loaded::load(design)?;
            let variants = args.variants();
            let example = example::find(args.number, &variants, args.frame_condition)?;
            let r = example::run(
                example,
                &base,
                &args.out_dir,
                &variants,
                args.frame_condition,
                &args.grid.settings()?,
                args.save_designs.as_deref(),
            )?;
            output(json, &r, example::render)
        }
        Some(Command::Solve(args)) if args.list_kernels => {
            output(json, &solve::list_kernels(), solve::render_kernels)
        }
        Some(Command::Solve(args)) => {
            let r = solve::run(&loaded::load(design)?, &args.request())?;
            output(json, &r, solve::render)
        }
        Some(Command::Tolerance(args)) => {
            let r = tolerance::run(&loaded::load(design)?, &args.request())?;
            output(json, &r, tolerance::render)
        }
        Some(Command::Optimize(args)) => {
            let loaded = design.map(|p| loaded::load(Some(p))).transpose()?;
            let r = optimize::run(&args.request(), loaded.as_ref())?;
            output(json, &r, optimize::render)
        }
        Some(Command::Align(args)) => {
            let r = align::run(&loaded::load(design)?, &args.request())?;
            output(json, &r, align::render)
        }
        Some(Command::Coupling(args)) => {
            let r = coupling::run(&loaded::load(design)?, &args.request())?;
            output(json, &r, coupling::render)
        }
    }
}

fn output<T: Serialize>(
    json: bool,
    report: &T,
    render: fn(&T) -> String,
) -> Result<String, CliError> {
    if json {
        json_text(report)
    } else {
        Ok(render(report))
    }
}

fn json_text<T: Serialize>(value: &T) -> Result<String, CliError> {
    let mut text = serde_json::to_string_pretty(value)?;
    text.push('\n');
    Ok(text)
}
