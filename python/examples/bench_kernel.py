"""rollaxis.kernel("cond_i_example_ii_n4") on 10^6 designs from numpy, against a plain numpy
implementation of the same solve (the stacked 4×4 linear solve in the solved locations, then the
quadratic in λ) — the baseline a Python user would otherwise write — and, in the same run, against
`batched_ns_per_design` of `rollaxis bench --json` (the batched kernel on cache-resident designs,
one thread) when the CLI is found (`ROLLAXIS_BIN`, or `rollaxis` on PATH).

    python python/examples/bench_kernel.py [designs]

It times three ways of calling: new outputs with the previous result dropped (what a loop over
batches does: the package recycles the freed result's memory), new outputs with every earlier
result kept alive (memory fresh from the operating system each call), and `out=` (the arrays of
an earlier result overwritten in place).

Per design it prints wall time (what you wait) and process CPU time (every thread's, so on a
loaded machine it leaves out the time other programs had the cores; with RAYON_NUM_THREADS=1
it is the figure to compare with the single-threaded bench). All figures are medians.
"""

import json
import os
import shutil
import subprocess
import sys
import time

import numpy as np

import rollaxis
from numpy_condition_i import numpy_solve

N = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
REPEAT = 5

kernel = rollaxis.kernel("cond_i_example_ii_n4")
base = dict(kernel.inputs_for())
rng = np.random.default_rng(7)
columns = {name: v * rng.uniform(0.9, 1.1, N) for name, v in base.items()}
cli = os.environ.get("ROLLAXIS_BIN") or shutil.which("rollaxis")


def timed(f):
    wall, cpu = time.perf_counter(), time.process_time()
    out = f()
    return time.perf_counter() - wall, time.process_time() - cpu, out


def median(values):
    return sorted(values)[len(values) // 2]


def bench_batched_ns():
    report = subprocess.run(
        [cli, "bench", "--sweep-designs", "1000", "--json"], capture_output=True, text=True, check=True
    )
    return json.loads(report.stdout)["batched_ns_per_design"]


walls, cpus, reuse_walls, reuse_cpus, kept_walls, kept_cpus, benches = [], [], [], [], [], [], []
reused = kernel(columns)
out = None
for _ in range(REPEAT):
    out = None  # the previous result dropped before the call, as `out = kernel(columns)` in a loop does after it
    wall, cpu, out = timed(lambda: kernel(columns))
    walls.append(1e9 * wall / N)
    cpus.append(1e9 * cpu / N)
    wall, cpu, _ = timed(lambda: kernel(columns, out=reused))
    reuse_walls.append(1e9 * wall / N)
    reuse_cpus.append(1e9 * cpu / N)
    if cli:
        benches.append(bench_batched_ns())
kept = []
for _ in range(REPEAT):
    wall, cpu, result = timed(lambda: kernel(columns))
    kept.append(result)
    kept_walls.append(1e9 * wall / N)
    kept_cpus.append(1e9 * cpu / N)
del kept
numpy_runs = [timed(lambda: numpy_solve(columns)) for _ in range(3)]
numpy_wall, numpy_cpu = median([r[0] for r in numpy_runs]), median([r[1] for r in numpy_runs])
numpy_roots = numpy_runs[0][2][0]

threads = os.environ.get("RAYON_NUM_THREADS", f"all ({os.cpu_count()})")
print(f"designs: {N}, repetitions: {REPEAT} (medians), threads: {threads}")
print(f"rollaxis.kernel (batched, GIL released): {median(walls):.1f} ns/design wall, {median(cpus):.1f} CPU")
print(f"... earlier results kept alive (memory from the OS): {median(kept_walls):.1f} ns/design wall, {median(kept_cpus):.1f} CPU")
print(f"... into the arrays of an earlier result (out=): {median(reuse_walls):.1f} ns/design wall, {median(reuse_cpus):.1f} CPU")
if benches:
    b = median(benches)
    print(f"rollaxis bench batched_ns_per_design (same run): {b:.1f}")
    print(f"kernel from numpy / bench: {median(walls) / b:.2f}x wall, {median(cpus) / b:.2f}x CPU; results kept: {median(kept_walls) / b:.2f}x wall, {median(kept_cpus) / b:.2f}x CPU; with out=: {median(reuse_walls) / b:.2f}x wall, {median(reuse_cpus) / b:.2f}x CPU")
print(f"plain numpy (stacked 4x4 solve + quadratic): {1e9 * numpy_wall / N:.1f} ns/design wall, {1e9 * numpy_cpu / N:.1f} CPU")
print(f"numpy / kernel: {numpy_wall * 1e9 / N / median(walls):.1f}x; designs with 2 real roots: {(out['n_roots'] == 2).mean():.3f}")
both = out["n_roots"] == 2
gap = np.abs(numpy_roots[:, both] - out["lambda_rad2_per_s2"][:, both]) / np.abs(out["lambda_rad2_per_s2"][:, both])
print(f"largest relative difference in λ, numpy vs kernel: {gap.max():.1e}")
