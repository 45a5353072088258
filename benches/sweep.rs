//! Criterion benches for the cases `rollaxis bench` reports, on the same prepared designs
//! (`BenchCase` of the command's harness, `src/cli/bench/harness.rs`): the Example II kernel
//! scalar and batched, the kernel evaluator, the numeric solver, and a sweep on all cores.

use std::hint::black_box;

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use rollaxis::sweep::evaluator::DesignEvaluator;

// The binary's harness on the library's public API, compiled into this bench as well; the
// criterion cases use its prepared designs, not `rollaxis bench`'s report.
#[allow(dead_code, reason = "the criterion benches time a part of the harness")]
#[path = "../src/cli/bench/harness.rs"]
mod harness;

use harness::BenchCase;

fn benches(c: &mut Criterion) {
    let case = BenchCase::new(1024).expect("Example II benchmark designs");
    let mut group = c.benchmark_group("example_ii");
    group.throughput(Throughput::Elements(case.designs() as u64));
    group.bench_function("kernel_scalar", |b| b.iter(|| case.run_scalar()));
    let mut buffers = case.batch_buffers();
    group.bench_function("kernel_batched", |b| {
        b.iter(|| case.run_batched(&mut buffers))
    });
    let mut roots = Vec::new();
    group.bench_function("kernel_evaluator", |b| {
        b.iter(|| case.run_evaluator(&mut roots))
    });
    group.finish();

    let mut group = c.benchmark_group("example_ii_numeric");
    group.sample_size(10);
    group.throughput(Throughput::Elements(1));
    let mut next = 0;
    group.bench_function("numeric_solver", |b| {
        b.iter_batched(
            || {
                next = (next + 1) % case.swept_values.len();
                case.swept_values[next].clone()
            },
            |v| black_box(case.numeric.evaluate(&v, &mut roots)),
            BatchSize::SmallInput,
        )
    });
    group.finish();

    let sweep_designs = 1 << 18;
    let mut group = c.benchmark_group("sweep_all_cores");
    group.sample_size(10);
    group.throughput(Throughput::Elements(sweep_designs));
    group.bench_function("top_100", |b| {
        b.iter(|| black_box(case.sweep(sweep_designs).expect("sweep")))
    });
    group.finish();
}

criterion_group!(sweep_benches, benches);
criterion_main!(sweep_benches);
