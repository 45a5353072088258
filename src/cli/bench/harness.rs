//! `rollaxis bench`: the Example II kernel against the numeric solver on the same designs, in the
//! same run, and the sweep throughput on all cores; the Example III least-squares kernel and its
//! sweep likewise. Medians over repetitions, so a preempted
//! repetition on a shared machine does not move the result. A harness on the library's public
//! API, not part of it: the binary's `bench` command and the criterion benches
//! (`benches/sweep.rs`, which include this file) time the same prepared designs.

use std::hint::black_box;
use std::ops::Range;
use std::time::Instant;

use serde::Serialize;

use rollaxis::kernels::{
    BatchFn, BatchOutput, DesignStatus, InstructionSet, KernelError, KernelInfo,
};
use rollaxis::sweep::design_rows::RowMaker;
use rollaxis::sweep::evaluator::{DesignEvaluator, MAX_SOLVED, Root};
use rollaxis::sweep::feasibility::{Bounds, Feasibility};
use rollaxis::sweep::file::{Encoder, Format};
use rollaxis::sweep::kernel_evaluator::{KernelEvaluator, MAX_INPUTS};
use rollaxis::sweep::numeric_evaluator::NumericEvaluator;
use rollaxis::sweep::parameter::SweepParameter;
use rollaxis::sweep::rows::Columns;
use rollaxis::sweep::run::{Options, Outcome, OutputPlan, Sweep};
use rollaxis::sweep::setup::{self, PlanError};
use rollaxis::sweep::space::{DesignSpace, Sampling, SweepAxis};
use rollaxis::sweep::top::RankBy;
use rollaxis::sweep::variation::Variation;

/// The benchmark designs: Example II with its four fixed lateral and vertical locations varied by
/// up to ±20 % around the paper's values (Latin hypercube, fixed seed).
pub const AXES: [&str; 4] = [
    "gy_m1=0.8:1.2",
    "gz_m1=0.8:1.2",
    "gy_m3=0.56:0.84",
    "gz_m3=0.72:1.08",
];

/// The Example III benchmark designs: its five fixed locations (γx_m1..4 and γz_m1, Section 5.3)
/// varied by up to ±20 % around the paper's values, as for Example II.
pub const EXAMPLE_III_AXES: [&str; 5] = [
    "gx_m1=1.0:1.5",
    "gx_m2=0.72:1.08",
    "gx_m3=0.8:1.2",
    "gx_m4=0.72:1.08",
    "gz_m1=1.12:1.68",
];

/// Designs of the Example III sweep: a fixed count, so that its rate compares across runs
/// whatever `--sweep-designs` is.
const EXAMPLE_III_SWEEP_DESIGNS: u64 = 1 << 19;

#[derive(Debug, Clone, Serialize)]
pub struct BenchReport {
    pub kernel: String,
    /// The generated kernel's flat entry point on prepared inputs.
    pub kernel_ns_per_design: f64,
    /// The kernel with the sweep's γ → r mapping and root unpacking around it.
    pub evaluator_ns_per_design: f64,
    /// The batched (structure-of-arrays) kernel on the same prepared inputs, one call for all
    /// designs.
    pub batched_ns_per_design: f64,
    /// The instruction set the batched kernel ran on (the widest this CPU has).
    pub batched_instruction_set: String,
    /// kernel / batched, both measured above.
    pub batched_speedup_over_scalar: f64,
    pub numeric_ns_per_design: f64,
    /// numeric / kernel, both measured above.
    pub kernel_speedup_over_numeric: f64,
    /// The elimination-template kernel of the tilted-mount Example II selection
    /// (`cond_i_general_plane_n4`), timed on its own random designs; `None` if not generated.
    pub template_kernel: Option<String>,
    pub template_ns_per_design: Option<f64>,
    /// Its batched variant (`TemplateInfo::eval_batch`) on the same designs in one call.
    pub template_batched_ns_per_design: Option<f64>,
    /// numeric / template on the same designs, both measured in this run.
    pub template_speedup_over_numeric: Option<f64>,
    /// The `lhs_top` case of `sweep_cases`: its designs and median rate.
    pub sweep_designs: u64,
    pub sweep_designs_per_s: f64,
    /// sweep_designs_per_s / (threads × 1e9 / batched_ns_per_design): the share of the batched
    /// kernel's throughput on every thread that the sweep keeps.
    pub sweep_efficiency: f64,
    /// The direct-path sweeps of the same designs, each the median of its repetitions:
    /// `lhs_top` (the sweep above), `random_top`, `grid_top`, `lhs_parquet` (rows zstd-encoded
    /// into a Parquet file) and `lhs_top_one_thread` (one thread against one kernel thread, the
    /// ratio that other load on the machine moves least).
    pub sweep_cases: Vec<SweepCase>,
    /// The Example III least-squares kernel (`least_squares_example_iii_n4`), scalar flat entry
    /// point, on its own prepared designs ([`EXAMPLE_III_AXES`]).
    pub least_squares_ns_per_design: f64,
    /// Its batched kernel on the same prepared designs, one call for all of them (as
    /// `batched_ns_per_design`).
    pub least_squares_batched_ns_per_design: f64,
    /// A Latin-hypercube sweep of those axes with `--top 100` on all threads, through the
    /// sweep's code path (median over consecutive parts, as `sweep_cases`).
    pub example_iii_sweep_designs_per_s: f64,
    pub threads: usize,
    pub designs: usize,
    pub numeric_designs: usize,
    pub repetitions: usize,
}

/// One timed sweep of [`BenchReport::sweep_cases`].
#[derive(Debug, Clone, Serialize)]
pub struct SweepCase {
    pub name: &'static str,
    pub designs: u64,
    pub threads: usize,
    pub designs_per_s: f64,
    /// designs_per_s / (threads × 1e9 / batched_ns_per_design).
    pub efficiency: f64,
    /// CPU time of the process (every thread, user and system) per design.
    pub cpu_ns_per_design: f64,
    /// batched_ns_per_design / cpu_ns_per_design: the kernel's share of the CPU time the sweep
    /// takes, which other load on a shared machine does not move (it takes wall time, not CPU
    /// time, from the sweep's threads).
    pub cpu_efficiency: f64,
}

#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    #[error("{0}")]
    Plan(#[from] PlanError),
    #[error("Example {0} has no generated kernel in this build")]
    NoKernel(u8),
    #[error("benchmark setup: {0}")]
    Setup(String),
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n == 0 {
        return 0.0;
    }
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// Median over `repetitions` of the time per item of `pass` over `items` items.
fn per_item_ns(repetitions: usize, items: usize, mut pass: impl FnMut()) -> f64 {
    let times = (0..repetitions)
        .map(|_| {
            let start = Instant::now();
            pass();
            start.elapsed().as_nanos() as f64 / items as f64
        })
        .collect();
    median(times)
}

pub struct BenchSettings {
    pub designs: usize,
    pub numeric_designs: usize,
    pub repetitions: usize,
    pub sweep_designs: u64,
    /// Parts of each sweep case timed one by one (the median counts).
    pub sweep_repetitions: usize,
}

impl Default for BenchSettings {
    fn default() -> Self {
        Self {
            designs: 4096,
            numeric_designs: 8,
            repetitions: 15,
            sweep_designs: 2_000_000,
            sweep_repetitions: 16,
        }
    }
}

fn setup_error(e: impl std::fmt::Display) -> BenchError {
    BenchError::Setup(e.to_string())
}

fn space(axes: &[&str], count: u64) -> Result<DesignSpace, BenchError> {
    sampled_space(axes, Sampling::LatinHypercube { count, seed: 1 })
}

/// `axes` sampled as `sampling` (a grid gets about `count` points).
fn sampled_space(axes: &[&str], sampling: Sampling) -> Result<DesignSpace, BenchError> {
    let mut axes: Vec<SweepAxis> = axes
        .iter()
        .map(|s| s.parse())
        .collect::<Result<_, _>>()
        .map_err(setup_error)?;
    if let Sampling::Grid = sampling {
        for a in &mut axes {
            a.count = Some(GRID_POINTS_PER_AXIS);
        }
    }
    DesignSpace::new(axes, sampling).map_err(setup_error)
}

/// 38⁴ ≈ 2.1 · 10⁶ grid designs, the size of the default sampled sweeps.
const GRID_POINTS_PER_AXIS: u64 = 38;

/// The benchmark's designs, prepared once for every measured path: the swept values, the
/// scalar kernel's flat inputs and the same inputs as batched columns. `rollaxis bench` and the
/// criterion benches (`benches/sweep.rs`) both time these.
pub struct BenchCase {
    /// The swept axes of its designs.
    axes: &'static [&'static str],
    pub kernel: &'static KernelInfo,
    pub evaluator: KernelEvaluator,
    pub numeric: NumericEvaluator,
    pub swept_values: Vec<Vec<f64>>,
    inputs: Vec<([f64; MAX_INPUTS], usize)>,
    columns: Vec<Vec<f64>>,
    plan: setup::Plan,
    variation: Variation,
}

/// Output buffers of a batched call over every design of a [`BenchCase`].
pub struct BatchBuffers {
    lambda: Vec<f64>,
    positions: Vec<f64>,
    status: Vec<DesignStatus>,
}

impl BenchCase {
    /// Example II on [`AXES`].
    pub fn new(designs: usize) -> Result<Self, BenchError> {
        Self::of_preset(2, &AXES, designs)
    }

    /// `designs` Latin-hypercube designs of `axes` on the paper's Example `preset`, solved by
    /// its kernel.
    pub fn of_preset(
        preset: u8,
        axes: &'static [&'static str],
        designs: usize,
    ) -> Result<Self, BenchError> {
        let plan = setup::preset(preset)?;
        let kernel = plan.kernel.ok_or(BenchError::NoKernel(preset))?;
        let space = space(axes, designs as u64)?;
        let swept: Vec<SweepParameter> = space.axes().iter().map(|a| a.parameter).collect();
        let variation = plan.variation(swept)?;
        let evaluator = KernelEvaluator::new(kernel, &variation).map_err(setup_error)?;
        let numeric =
            NumericEvaluator::new(&variation, plan.selection.clone()).map_err(setup_error)?;
        let mut values = vec![0.0; variation.swept().len()];
        let swept_values: Vec<Vec<f64>> = (0..space.len())
            .map(|i| {
                space.values(i, &mut values);
                values.clone()
            })
            .collect();
        let mut scales = [0.0; MAX_SOLVED];
        let inputs: Vec<([f64; MAX_INPUTS], usize)> = swept_values
            .iter()
            .map(|v| {
                let mut x = [0.0; MAX_INPUTS];
                let n = evaluator.inputs(v, &mut x, &mut scales).map_err(|s| {
                    BenchError::Setup(format!("a benchmark design is {}", s.name()))
                })?;
                Ok((x, n))
            })
            .collect::<Result<_, BenchError>>()?;
        let columns = (0..kernel.inputs.len())
            .map(|i| inputs.iter().map(|(x, _)| x[i]).collect())
            .collect();
        Ok(Self {
            axes,
            kernel,
            evaluator,
            numeric,
            swept_values,
            inputs,
            columns,
            plan,
            variation,
        })
    }

    pub fn designs(&self) -> usize {
        self.inputs.len()
    }

    /// The scalar kernel's flat entry point on every prepared design.
    pub fn run_scalar(&self) {
        for (x, n) in &self.inputs {
            let _ = black_box((self.kernel.eval)(black_box(&x[..*n])));
        }
    }

    pub fn batch_buffers(&self) -> BatchBuffers {
        let n = self.designs();
        BatchBuffers {
            lambda: vec![0.0; 2 * n],
            positions: vec![0.0; 2 * self.kernel.solved.len() * n],
            status: vec![DesignStatus::default(); n],
        }
    }

    /// One batched call over every prepared design.
    pub fn run_batched(&self, buffers: &mut BatchBuffers) -> Result<(), KernelError> {
        let eval_batch: BatchFn = self.kernel.eval_batch;
        let columns: Vec<&[f64]> = self.columns.iter().map(Vec::as_slice).collect();
        let mut out = BatchOutput {
            lambda_rad2_per_s2: &mut buffers.lambda,
            positions_m: &mut buffers.positions,
            status: &mut buffers.status,
        };
        let result = eval_batch(black_box(&columns), &mut out);
        black_box(&out.status);
        result
    }

    /// The kernel evaluator (γ → r mapping, kernel, root unpacking) on every design.
    pub fn run_evaluator(&self, roots: &mut Vec<Root>) {
        for v in &self.swept_values {
            black_box(self.evaluator.evaluate(black_box(v), roots));
        }
    }

    /// A sweep of `count` Latin-hypercube designs over the same axes with a `--top 100`
    /// summary, on all cores.
    #[allow(
        dead_code,
        reason = "timed by the criterion benches (benches/sweep.rs)"
    )]
    pub fn sweep(&self, count: u64) -> Result<Outcome, BenchError> {
        let space = space(self.axes, count)?;
        self.sweep_space(&space, 0..space.len(), None)
    }

    /// A sweep of designs `range` of `space` with a `--top 100` summary, its rows written to
    /// `output` if given.
    fn sweep_space(
        &self,
        space: &DesignSpace,
        range: Range<u64>,
        output: Option<OutputPlan<'_>>,
    ) -> Result<Outcome, BenchError> {
        let feasibility = Feasibility::new(
            &self.plan.design,
            self.variation.swept(),
            self.evaluator.solved(),
            Bounds::default(),
        )
        .map_err(setup_error)?;
        let rows = RowMaker::new(feasibility, self.evaluator.solved(), &self.variation, false);
        let sweep = Sweep {
            evaluator: &self.evaluator,
            rows: &rows,
            space,
            range,
        };
        let options = Options {
            top: Some((100, RankBy::Omega)),
            progress: false,
            time_limit: None,
        };
        sweep.run(&options, output).map_err(setup_error)
    }

    /// The median rate of one sweep case over `repetitions` consecutive parts of `space` (as
    /// the kernel's time is a median of short runs: a part that other load on the machine
    /// preempted does not move it), and the designs swept.
    fn sweep_case(
        &self,
        name: &'static str,
        space: &DesignSpace,
        parquet: bool,
        repetitions: usize,
    ) -> Result<CaseTiming, BenchError> {
        let directory = tempfile::tempdir().map_err(setup_error)?;
        let destination = directory.path().join("bench.parquet");
        let parts = repetitions.max(1) as u64;
        let mut rates = Vec::new();
        let mut cpu_ns = Vec::new();
        let mut designs = 0;
        for part in 0..parts {
            let range = space.len() * part / parts..space.len() * (part + 1) / parts;
            let output = parquet.then(|| OutputPlan {
                destination: &destination,
                encoder: Encoder::new(Format::Parquet, self.columns()),
                resume: false,
                restart: true,
                fingerprint: name.to_string(),
            });
            let cpu_start = process_cpu_ns();
            let outcome = self.sweep_space(space, range, output)?;
            let done = outcome.designs_done as f64;
            cpu_ns.push((process_cpu_ns() - cpu_start) / done);
            designs += outcome.designs_done;
            rates.push(done / outcome.elapsed.as_secs_f64());
            if parquet {
                std::fs::remove_file(&destination).map_err(setup_error)?;
            }
        }
        Ok(CaseTiming {
            designs_per_s: median(rates),
            cpu_ns_per_design: median(cpu_ns),
            designs,
        })
    }

    fn columns(&self) -> Columns {
        Columns {
            swept: self.variation.swept().to_vec(),
            solved: self.evaluator.solved().to_vec(),
            score: false,
        }
    }

    /// Every case of [`BenchReport::sweep_cases`]; the first is `lhs_top`.
    fn sweep_cases(
        &self,
        settings: &BenchSettings,
        batched_ns: f64,
    ) -> Result<Vec<SweepCase>, BenchError> {
        let count = settings.sweep_designs;
        let lhs = space(self.axes, count)?;
        let random = sampled_space(self.axes, Sampling::Random { count, seed: 1 })?;
        let grid = sampled_space(self.axes, Sampling::Grid)?;
        let parquet = space(self.axes, count.div_ceil(4))?;
        let repetitions = settings.sweep_repetitions;
        let threads = rayon::current_num_threads();
        let one_thread = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .map_err(setup_error)?;
        let cases: [(&'static str, &DesignSpace, bool, usize); 5] = [
            ("lhs_top", &lhs, false, threads),
            ("random_top", &random, false, threads),
            ("grid_top", &grid, false, threads),
            ("lhs_parquet", &parquet, true, threads),
            ("lhs_top_one_thread", &lhs, false, 1),
        ];
        cases
            .into_iter()
            .map(|(name, space, parquet, threads)| {
                let timing = if threads == 1 {
                    one_thread.install(|| self.sweep_case(name, space, parquet, repetitions))?
                } else {
                    self.sweep_case(name, space, parquet, repetitions)?
                };
                let rate = timing.designs_per_s;
                Ok(SweepCase {
                    name,
                    designs: timing.designs,
                    threads,
                    designs_per_s: rate,
                    efficiency: rate / (threads as f64 * 1e9 / batched_ns),
                    cpu_ns_per_design: timing.cpu_ns_per_design,
                    cpu_efficiency: batched_ns / timing.cpu_ns_per_design,
                })
            })
            .collect()
    }
}

/// Medians of one sweep case's parts.
struct CaseTiming {
    designs_per_s: f64,
    cpu_ns_per_design: f64,
    designs: u64,
}

/// CPU time of this process so far (all threads).
fn process_cpu_ns() -> f64 {
    let t = rustix::time::clock_gettime(rustix::time::ClockId::ProcessCPUTime);
    t.tv_sec as f64 * 1e9 + t.tv_nsec as f64
}

/// The tilted-mount Example II template kernel and the numeric solver on the same random designs
/// of its structure, the template kernel also batched.
struct TemplateTiming {
    name: String,
    scalar_ns: f64,
    batched_ns: f64,
    numeric_ns: f64,
}

/// [`TemplateTiming`], medians.
fn template_timing(settings: &BenchSettings) -> Result<Option<TemplateTiming>, BenchError> {
    use rollaxis::design::kernel::{template_inputs_for, template_selection_of};
    use rollaxis::design::template_check::{Degeneracy, Lcg, random_design};
    let Some(info) = rollaxis::kernels::find_template("cond_i_general_plane_n4") else {
        return Ok(None);
    };
    let mut rng = Lcg(1);
    let designs: Vec<_> = (0..256)
        .map(|_| random_design(info, &mut rng, Degeneracy::Generic))
        .collect();
    let inputs: Vec<Vec<f64>> = designs
        .iter()
        .map(|d| template_inputs_for(d, info))
        .collect::<Result<_, _>>()
        .map_err(setup_error)?;
    let template_ns = per_item_ns(settings.repetitions, inputs.len(), || {
        for i in &inputs {
            let _ = black_box((info.eval)(black_box(i)));
        }
    });
    let columns: Vec<Vec<f64>> = (0..info.inputs.len())
        .map(|k| inputs.iter().map(|i| i[k]).collect())
        .collect();
    let columns: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
    let mut results = vec![
        Err(KernelError::InputLength {
            expected: 0,
            got: 0
        });
        inputs.len()
    ];
    (info.eval_batch)(&columns, &mut results).map_err(setup_error)?;
    let batched_ns = per_item_ns(settings.repetitions, inputs.len(), || {
        let _ = black_box((info.eval_batch)(black_box(&columns), &mut results));
    });
    let selection = template_selection_of(info);
    let count = settings.numeric_designs.clamp(1, designs.len());
    let numeric_times: Vec<f64> = designs[..count]
        .iter()
        .map(|d| {
            let start = Instant::now();
            let _ = black_box(rollaxis::design::numeric::solve(black_box(d), &selection));
            start.elapsed().as_nanos() as f64
        })
        .collect();
    Ok(Some(TemplateTiming {
        name: info.name.to_string(),
        scalar_ns: template_ns,
        batched_ns,
        numeric_ns: median(numeric_times),
    }))
}

pub fn run(settings: &BenchSettings) -> Result<BenchReport, BenchError> {
    let case = BenchCase::new(settings.designs)?;
    let n = case.designs();
    let kernel_ns = per_item_ns(settings.repetitions, n, || case.run_scalar());
    let mut buffers = case.batch_buffers();
    let mut failed = None;
    let batched_ns = per_item_ns(settings.repetitions, n, || {
        if let Err(e) = case.run_batched(&mut buffers) {
            failed = Some(e);
        }
    });
    if let Some(e) = failed {
        return Err(BenchError::Setup(format!("batched kernel: {e}")));
    }
    let mut roots = Vec::new();
    let evaluator_ns = per_item_ns(settings.repetitions, n, || case.run_evaluator(&mut roots));
    let numeric_count = settings.numeric_designs.min(n).max(1);
    let numeric_times: Vec<f64> = case.swept_values[..numeric_count]
        .iter()
        .map(|v| {
            let start = Instant::now();
            black_box(case.numeric.evaluate(black_box(v), &mut roots));
            start.elapsed().as_nanos() as f64
        })
        .collect();
    let numeric_ns = median(numeric_times);
    let sweep_cases = case.sweep_cases(settings, batched_ns)?;
    let lhs_top = &sweep_cases[0];
    let sweep_designs_per_s = lhs_top.designs_per_s;
    let threads = rayon::current_num_threads();
    let template = template_timing(settings)?;
    let example_iii = BenchCase::of_preset(3, &EXAMPLE_III_AXES, settings.designs)?;
    let least_squares_ns = per_item_ns(settings.repetitions, example_iii.designs(), || {
        example_iii.run_scalar()
    });
    let mut buffers = example_iii.batch_buffers();
    let least_squares_batched_ns = per_item_ns(settings.repetitions, example_iii.designs(), || {
        if let Err(e) = example_iii.run_batched(&mut buffers) {
            failed = Some(e);
        }
    });
    if let Some(e) = failed {
        return Err(BenchError::Setup(format!(
            "batched least-squares kernel: {e}"
        )));
    }
    let example_iii_sweep = example_iii.sweep_case(
        "example_iii_lhs_top",
        &space(&EXAMPLE_III_AXES, EXAMPLE_III_SWEEP_DESIGNS)?,
        false,
        settings.sweep_repetitions,
    )?;
    Ok(BenchReport {
        kernel: case.kernel.name.to_string(),
        kernel_ns_per_design: kernel_ns,
        evaluator_ns_per_design: evaluator_ns,
        batched_ns_per_design: batched_ns,
        batched_instruction_set: format!("{:?}", InstructionSet::best()),
        batched_speedup_over_scalar: kernel_ns / batched_ns,
        numeric_ns_per_design: numeric_ns,
        kernel_speedup_over_numeric: numeric_ns / kernel_ns,
        template_kernel: template.as_ref().map(|t| t.name.clone()),
        template_ns_per_design: template.as_ref().map(|t| t.scalar_ns),
        template_batched_ns_per_design: template.as_ref().map(|t| t.batched_ns),
        template_speedup_over_numeric: template.as_ref().map(|t| t.numeric_ns / t.scalar_ns),
        sweep_designs: lhs_top.designs,
        sweep_designs_per_s,
        sweep_efficiency: lhs_top.efficiency,
        sweep_cases,
        least_squares_ns_per_design: least_squares_ns,
        least_squares_batched_ns_per_design: least_squares_batched_ns,
        example_iii_sweep_designs_per_s: example_iii_sweep.designs_per_s,
        threads,
        designs: n,
        numeric_designs: numeric_count,
        repetitions: settings.repetitions,
    })
}
