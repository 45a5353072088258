//! `rollaxis sweep` through the binary: row accounting, shards, resume, determinism across
//! thread counts, the `--top` summary against the file, condition (i) on sampled rows, Parquet
//! against CSV, and bad input.

use std::fs;
use std::path::Path;

use arrow_array::{Array, Float64Array, RecordBatch, StringArray, UInt64Array};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use rollaxis::assembly::assemble;
use rollaxis::design::conditions::{condition_i, condition_i_scale};
use rollaxis::design::parameters::GammaParameter;
use rollaxis::design::presets::example_ii;

use crate::common::cli::{
    self, EXAMPLE_II_SWEEP, entries, example_ii_sweep, ok_on_threads, rollaxis_on_threads, stderr,
    stdout, sweep_json,
};
use crate::common::tables::csv;

const GRID: [&str; 6] = [
    "sweep",
    "--preset",
    "2",
    "--vary",
    "gy_m3=0.5:1.0:21",
    "--vary",
];

/// A sweep stopped by `--time-limit`: incomplete, resumable, exit code 3.
fn stopped_with_threads(dir: &Path, threads: usize, args: &[&str]) -> String {
    let o = rollaxis_on_threads(dir, threads, args);
    assert_eq!(
        o.status.code(),
        Some(3),
        "rollaxis {args:?}: {}",
        stderr(&o)
    );
    stdout(&o)
}

fn grid(z_points: &str) -> Vec<String> {
    GRID.iter()
        .map(|s| s.to_string())
        .chain([format!("gz_m3=0.6:1.2:{z_points}")])
        .collect()
}

fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

#[test]
fn rows_account_for_every_design_and_root() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut args = grid("31");
    args.extend(["--out".into(), "s.csv".into()]);
    let r = sweep_json(dir.path(), &strs(&args));
    let (header, rows) = csv(&dir.path().join("s.csv"));
    assert!(
        header.iter().any(|h| h == "omega_hz") && header.iter().any(|h| h == "lambda_rad2_per_s2")
    );
    assert_eq!(r["designs"], 21 * 31);
    assert_eq!(rows.len() as u64, r["rows"].as_u64().expect("rows"));
    let (d, st, root) = (
        column(&header, "design"),
        column(&header, "status"),
        column(&header, "root"),
    );
    let mut per_design = vec![0u64; 21 * 31];
    let mut rootless = 0;
    for row in &rows {
        assert_eq!(row.len(), header.len(), "every row has every field");
        let design: usize = row[d].parse().expect("design index");
        if row[st] == "roots" {
            assert_eq!(row[root].parse::<u64>().expect("root"), per_design[design]);
            per_design[design] += 1;
        } else {
            assert!(row[root].is_empty(), "a rootless row has no root number");
            rootless += 1;
            per_design[design] = u64::MAX;
        }
    }
    assert!(per_design.iter().all(|&n| n > 0), "every design appears");
    let roots: u64 = per_design.iter().filter(|&&n| n != u64::MAX).sum();
    assert_eq!(roots, r["roots"].as_u64().expect("roots"));
    assert_eq!(roots + rootless, rows.len() as u64);
    // Rows come in design order.
    let designs: Vec<usize> = rows.iter().map(|r| r[d].parse().expect("index")).collect();
    assert!(designs.windows(2).all(|w| w[0] <= w[1]));
}

#[test]
fn shards_union_to_the_whole_sweep() {
    let dir = tempfile::tempdir().expect("tempdir");
    for sampling in [vec![], vec!["--random", "700", "--seed", "3"]] {
        let base: Vec<&str> = if sampling.is_empty() {
            vec![
                "sweep",
                "--preset",
                "2",
                "--vary",
                "gy_m3=0.5:1.0:25",
                "--vary",
                "gz_m3=0.6:1.2:27",
            ]
        } else {
            EXAMPLE_II_SWEEP.to_vec()
        };
        let mut whole = base.clone();
        whole.extend(&sampling);
        whole.extend(["--out", "whole.csv"]);
        ok_on_threads(dir.path(), 2, &whole);
        let mut parts = String::new();
        for k in 1..=3 {
            let name = format!("part{k}.csv");
            let shard = format!("{k}/3");
            let mut args = base.clone();
            args.extend(&sampling);
            args.extend(["--shard", &shard, "--out", &name]);
            ok_on_threads(dir.path(), 2, &args);
            let text = fs::read_to_string(dir.path().join(&name)).expect("part");
            let body = text.split_once('\n').expect("header").1;
            assert!(!body.is_empty(), "shard {k} has rows");
            parts += body;
        }
        let whole = fs::read_to_string(dir.path().join("whole.csv")).expect("whole");
        assert_eq!(
            whole.split_once('\n').expect("header").1,
            parts,
            "{sampling:?}"
        );
    }
}

#[test]
fn output_is_identical_on_one_and_two_threads() {
    let dir = tempfile::tempdir().expect("tempdir");
    let base = example_ii_sweep(&["--lhs", "40000", "--seed", "11", "--top", "20"]);
    let mut outs = Vec::new();
    for threads in [1, 2] {
        let name = format!("t{threads}.csv");
        let mut args = base.to_vec();
        args.extend(["--out", &name, "--json"]);
        let text = ok_on_threads(dir.path(), threads, &args);
        let r: serde_json::Value = serde_json::from_str(&text).expect("json");
        assert_eq!(r["threads"], threads);
        outs.push((
            fs::read(dir.path().join(&name)).expect("csv"),
            r["top"].clone(),
        ));
    }
    assert!(
        outs[0] == outs[1],
        "file and --top differ between 1 and 2 threads"
    );
}

#[test]
fn top_is_the_best_feasible_rows_of_the_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut args = grid("41");
    args.extend(["--out", "s.csv", "--top", "15", "--bounds", "-0.5:0.6"].map(String::from));
    let r = sweep_json(dir.path(), &strs(&args));
    let (header, rows) = csv(&dir.path().join("s.csv"));
    let (f, om, d) = (
        column(&header, "feasible"),
        column(&header, "omega_hz"),
        column(&header, "design"),
    );
    let mut feasible: Vec<(f64, u64)> = rows
        .iter()
        .filter(|r| r[f] == "true")
        .map(|r| (r[om].parse().expect("omega"), r[d].parse().expect("design")))
        .collect();
    assert!(
        feasible.len() > 15,
        "the bounds leave enough feasible roots"
    );
    assert!(feasible.len() < rows.len(), "the bounds exclude some roots");
    feasible.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let top: Vec<(f64, u64)> = r["top"]
        .as_array()
        .expect("top")
        .iter()
        .map(|t| {
            assert_eq!(t["feasible"], true);
            let solved = t["solved"].as_object().expect("solved");
            assert!(
                solved
                    .values()
                    .all(|g| (-0.5..=0.6).contains(&g.as_f64().expect("γ")))
            );
            (
                t["omega_hz"].as_f64().expect("omega"),
                t["design"].as_u64().expect("design"),
            )
        })
        .collect();
    // serde_json reads floats back to within an ulp or so: compare designs exactly, Ω closely.
    let designs = |v: &[(f64, u64)]| v.iter().map(|t| t.1).collect::<Vec<_>>();
    assert_eq!(designs(&top), designs(&feasible[..15]));
    for (t, f) in top.iter().zip(&feasible) {
        assert!((t.0 - f.0).abs() <= 1e-12 * f.0, "{t:?} vs {f:?}");
    }
}

/// The rows of a sweep file rebuild designs that satisfy condition (i) on the assembled model.
fn assert_condition_i(header: &[String], rows: &[Vec<String>], sample_every: usize) -> usize {
    let preset = example_ii();
    let parameters = |names: &[&str]| -> Vec<(usize, GammaParameter)> {
        names
            .iter()
            .map(|n| (column(header, n), n.parse().expect("name")))
            .collect()
    };
    let swept = parameters(&["gy_m3", "gz_m3"]);
    let solved = parameters(&["gy_m2", "gy_m4", "gz_m2", "gz_m4"]);
    let (st, lam) = (
        column(header, "status"),
        column(header, "lambda_rad2_per_s2"),
    );
    let mut checked = 0;
    for row in rows
        .iter()
        .step_by(sample_every)
        .filter(|r| r[st] == "roots")
    {
        let mut design = preset.design.clone();
        for (c, p) in swept.iter().chain(&solved) {
            design.set(*p, row[*c].parse().expect("γ"));
        }
        let lambda: f64 = row[lam].parse().expect("λ");
        let a = assemble(&design.system());
        let residual = condition_i(&a, lambda).amax() / condition_i_scale(&a, lambda);
        assert!(residual < 1e-9, "row {row:?}: residual {residual:e}");
        checked += 1;
    }
    checked
}

#[test]
fn kernel_and_numeric_rows_satisfy_condition_i() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut args = grid("11");
    args.extend(["--out", "k.csv"].map(String::from));
    ok_on_threads(dir.path(), 2, &strs(&args));
    let (header, rows) = csv(&dir.path().join("k.csv"));
    assert!(assert_condition_i(&header, &rows, 7) >= 20);
    let numeric = [
        "sweep",
        "--preset",
        "2",
        "--numeric",
        "--vary",
        "gy_m3=0.6:0.8:2",
        "--vary",
        "gz_m3=0.8:1.0:2",
        "--out",
        "n.csv",
    ];
    ok_on_threads(dir.path(), 2, &numeric);
    let (header, rows) = csv(&dir.path().join("n.csv"));
    assert!(assert_condition_i(&header, &rows, 1) >= 4);
}

fn batches(path: &Path) -> Vec<RecordBatch> {
    ParquetRecordBatchReaderBuilder::try_new(fs::File::open(path).expect("parquet"))
        .expect("a valid Parquet file")
        .build()
        .expect("reader")
        .collect::<Result<_, _>>()
        .expect("batches")
}

/// Every row of a Parquet sweep file, each field printed as CSV prints it ("" for null).
fn parquet_rows(path: &Path) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    for batch in batches(path) {
        for i in 0..batch.num_rows() {
            let row = batch
                .columns()
                .iter()
                .map(|c| {
                    if c.is_null(i) {
                        return String::new();
                    }
                    if let Some(a) = c.as_any().downcast_ref::<Float64Array>() {
                        a.value(i).to_string()
                    } else if let Some(a) = c.as_any().downcast_ref::<UInt64Array>() {
                        a.value(i).to_string()
                    } else if let Some(a) = c.as_any().downcast_ref::<StringArray>() {
                        a.value(i).to_string()
                    } else if let Some(a) = c.as_any().downcast_ref::<arrow_array::UInt8Array>() {
                        a.value(i).to_string()
                    } else if let Some(a) = c.as_any().downcast_ref::<arrow_array::BooleanArray>() {
                        a.value(i).to_string()
                    } else {
                        panic!("unexpected column type {:?}", c.data_type())
                    }
                })
                .collect();
            rows.push(row);
        }
    }
    rows
}

#[test]
fn parquet_holds_the_same_rows_as_csv() {
    let dir = tempfile::tempdir().expect("tempdir");
    for out in ["s.csv", "s.parquet"] {
        let mut args = grid("13");
        args.extend(["--score".into(), "--out".into(), out.into()]);
        ok_on_threads(dir.path(), 2, &strs(&args));
    }
    let (header, rows) = csv(&dir.path().join("s.csv"));
    let schema = batches(&dir.path().join("s.parquet"))[0].schema();
    let names: Vec<String> = schema.fields().iter().map(|f| f.name().clone()).collect();
    assert_eq!(names, header);
    assert_eq!(parquet_rows(&dir.path().join("s.parquet")), rows);
}

/// The hidden partial file of an output.
fn partial(dir: &Path, name: &str) -> std::path::PathBuf {
    dir.join(format!(".{name}.partial"))
}

#[test]
fn resume_after_an_interruption_equals_an_uninterrupted_run() {
    let dir = tempfile::tempdir().expect("tempdir");
    // More designs than one batch on one thread (4 chunks of 4096), so that the time limit stops
    // the sweep with work left.
    let base = example_ii_sweep(&["--random", "60000", "--seed", "2", "--top", "5"]);
    for name in ["r.csv", "r.parquet"] {
        let whole = format!("whole-{name}");
        let mut args = base.to_vec();
        args.extend(["--out", &whole, "--json"]);
        let reference: serde_json::Value =
            serde_json::from_str(&ok_on_threads(dir.path(), 2, &args)).expect("json");

        let mut first = base.to_vec();
        first.extend(["--out", name, "--time-limit", "0", "--json"]);
        let stopped: serde_json::Value =
            serde_json::from_str(&stopped_with_threads(dir.path(), 1, &first)).expect("json");
        assert_eq!(stopped["complete"], false);
        assert_eq!(stopped["resumable"], true);
        assert!(
            !dir.path().join(name).exists(),
            "no destination before the sweep ends"
        );
        // An interruption in the middle of the next batch leaves bytes past the checkpoint.
        let part = partial(dir.path(), name);
        let mut bytes = fs::read(&part).expect("partial file");
        let complete = bytes.len();
        bytes.extend_from_slice(b"123,0.5,0.61,0,roots,1.0");
        fs::write(&part, &bytes).expect("interrupt");

        let mut resume = base.to_vec();
        resume.extend(["--out", name, "--resume", "--json"]);
        let resumed: serde_json::Value =
            serde_json::from_str(&ok_on_threads(dir.path(), 2, &resume)).expect("json");
        assert_eq!(resumed["complete"], true);
        for key in [
            "rows",
            "roots",
            "feasible_roots",
            "designs_by_status",
            "top",
        ] {
            assert_eq!(resumed[key], reference[key], "{name}: {key}");
        }
        if name.ends_with(".csv") {
            assert_eq!(
                fs::read(dir.path().join(name)).expect("resumed"),
                fs::read(dir.path().join(&whole)).expect("whole")
            );
        } else {
            assert_eq!(
                parquet_rows(&dir.path().join(name)),
                parquet_rows(&dir.path().join(&whole))
            );
        }
        assert!(complete > 0);
        assert!(!part.exists(), "the partial file is gone once renamed");
    }
    let left: Vec<String> = entries(dir.path())
        .into_iter()
        .filter(|e| e.starts_with('.'))
        .collect();
    assert!(left.is_empty(), "hidden files left: {left:?}");
}

#[test]
fn a_partial_file_cut_short_of_its_checkpoint_is_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let base = example_ii_sweep(&["--random", "60000", "--out", "c.csv"]);
    let mut first = base.to_vec();
    first.extend(["--time-limit", "0"]);
    stopped_with_threads(dir.path(), 1, &first);
    let part = partial(dir.path(), "c.csv");
    let bytes = fs::read(&part).expect("partial");
    fs::write(&part, &bytes[..bytes.len() / 2]).expect("truncate");
    let mut resume = base.to_vec();
    resume.push("--resume");
    let o = rollaxis_on_threads(dir.path(), 2, &resume);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--resume"), "{}", stderr(&o));
    assert!(!dir.path().join("c.csv").exists());
    // Another sweep's partial file is not resumed either.
    let mut other = base.to_vec();
    other[10] = "c.csv";
    other[6] = "gz_m3=0.6:1.3";
    other.push("--resume");
    let o = rollaxis_on_threads(dir.path(), 2, &other);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("different sweep"), "{}", stderr(&o));
}

/// A refused sweep: exit 2, a message naming the culprit, nothing written.
fn refused(args: &[&str], names: &[&str]) {
    let dir = tempfile::tempdir().expect("tempdir");
    cli::refused(dir.path(), args, names);
}

#[test]
fn bad_input_is_refused_before_anything_is_written() {
    let sweep = |extra: &[&'static str]| -> Vec<&'static str> {
        let mut a = vec!["sweep", "--preset", "2"];
        a.extend(extra);
        a
    };
    refused(
        &sweep(&["--vary", "gy_m3=1.0:0.5:11", "--out", "a.csv"]),
        &["gy_m3", "empty"],
    );
    refused(
        &sweep(&["--vary", "gy_m3=0.5:1.0:0", "--out", "a.csv"]),
        &["gy_m3", "empty"],
    );
    refused(
        &sweep(&["--vary", "gy_m3=0.5:1.0", "--random", "0", "--out", "a.csv"]),
        &["--random", "empty"],
    );
    refused(
        &sweep(&["--vary", "gy_m2=0.5:1.0:3", "--out", "a.csv"]),
        &["gy_m2", "solves"],
    );
    refused(
        &sweep(&["--vary", "gy_m7=0.5:1.0:3", "--out", "a.csv"]),
        &["gy_m7", "no such mount"],
    );
    refused(
        &sweep(&["--vary", "height=0.5:1.0:3", "--out", "a.csv"]),
        &["height", "not a design parameter"],
    );
    refused(
        &sweep(&[
            "--vary",
            "gy_m3=0.5:1.0:3",
            "--shard",
            "4/3",
            "--out",
            "a.csv",
        ]),
        &["--shard", "between 1 and 3"],
    );
    refused(
        &sweep(&["--vary", "gy_m3=0.5:1.0:3", "--shard", "0/3"]),
        &["--shard"],
    );
    refused(
        &sweep(&["--vary", "gy_m3=0.5:1.0:3", "--out", "a.txt"]),
        &["a.txt", ".csv or .parquet"],
    );
    refused(
        &sweep(&["--vary", "gy_m3=0.5:1.0:3", "--bounds", "2:1"]),
        &["--bounds"],
    );
    refused(
        &[
            "sweep",
            "--kernel",
            "no_such_kernel",
            "--vary",
            "gy_m3=0.5:1.0:3",
        ],
        &["no_such_kernel", "cond_i_example_ii_n4"],
    );
    // A directory where a file is expected, and a path below a regular file.
    let dir = tempfile::tempdir().expect("tempdir");
    fs::write(dir.path().join("file"), "x").expect("file");
    for out in ["file/s.csv", "."] {
        let o = rollaxis_on_threads(
            dir.path(),
            2,
            &[
                "sweep",
                "--preset",
                "2",
                "--vary",
                "gy_m3=0.5:1.0:3",
                "--out",
                out,
            ],
        );
        assert_eq!(o.status.code(), Some(2), "{out}: {}", stderr(&o));
        assert!(stderr(&o).contains("cannot write"), "{}", stderr(&o));
        assert_eq!(entries(dir.path()), vec!["file".to_string()]);
    }
}

fn top_roots(v: &serde_json::Value) -> Vec<(u64, f64, Vec<f64>)> {
    v["top"]
        .as_array()
        .expect("top")
        .iter()
        .map(|r| {
            let solved = r["solved"]
                .as_object()
                .expect("solved")
                .values()
                .map(|x| x.as_f64().expect("γ"))
                .collect();
            (
                r["design"].as_u64().expect("design"),
                r["lambda_rad2_per_s2"].as_f64().expect("λ"),
                solved,
            )
        })
        .collect()
}

/// The `--top` lists of two sweeps of the same designs: the same designs, λ and solved γ within
/// `relative` (of γ or 1, whichever is larger).
fn assert_same_roots(a: &serde_json::Value, b: &serde_json::Value, relative: f64) {
    let (ra, rb) = (top_roots(a), top_roots(b));
    assert_eq!(ra.len(), rb.len(), "{a} {b}");
    for ((da, la, sa), (db, lb, sb)) in ra.iter().zip(&rb) {
        assert_eq!(da, db);
        assert!((la - lb).abs() <= relative * lb, "{la} vs {lb}");
        assert_eq!(sa.len(), sb.len());
        for (x, y) in sa.iter().zip(sb) {
            assert!((x - y).abs() <= relative * y.abs().max(1.0), "{x} vs {y}");
        }
    }
}

/// A selection by condition and names picks the generated kernel for it; `--numeric` solves the
/// same selection on the same designs to the same roots.
#[test]
fn sweep_by_condition_and_solved_names_uses_the_kernel_and_the_numeric_solver_agrees() {
    let dir = tempfile::tempdir().expect("tempdir");
    let args = [
        "sweep",
        "--condition",
        "powertrain",
        "--solved",
        "gy_m2,gy_m4,gz_m2,gz_m4",
        "--fix",
        "gy_m3=0.8",
        "--vary",
        "gz_m3=0.8:1.0:3",
        "--top",
        "20",
    ];
    let kernel = sweep_json(dir.path(), &args);
    assert_ne!(kernel["solver"], "numeric");
    let mut numeric_args = args.to_vec();
    numeric_args.push("--numeric");
    let numeric = sweep_json(dir.path(), &numeric_args);
    assert_eq!(numeric["solver"], "numeric");
    let k = top_roots(&kernel);
    assert!(k.len() >= 2, "{kernel}");
    assert_eq!(kernel["roots"], numeric["roots"]);
    assert_same_roots(&kernel, &numeric, 1e-9);
    // The fixed γ is the one the rows were solved with: gy_m3 = 0.8 differs from the design's.
    let mut unfixed = args.to_vec();
    unfixed.drain(5..7);
    let other = top_roots(&sweep_json(dir.path(), &unfixed));
    assert!((other[0].1 - k[0].1).abs() > 1e-6 * k[0].1);
}

#[test]
fn tilted_mounts_sweep_a_square_selection_numerically_and_refuse_the_others_up_front() {
    let designs = tempfile::tempdir().expect("tempdir");
    let design = cli::tilted_design(designs.path());
    let design = design.to_str().expect("utf-8");
    refused(
        &[
            "sweep",
            "--design",
            design,
            "--kernel",
            "cond_i_example_ii_n4",
            "--numeric",
            "--vary",
            "gy_m3=0.5:1.0:3",
            "--out",
            "s.csv",
        ],
        &["overdetermined", "6 independent equations for 5 unknowns"],
    );
    let five = [
        "sweep",
        "--design",
        design,
        "--condition",
        "powertrain",
        "--solved",
        "gy_m1,gy_m2,gy_m4,gz_m2,gz_m4",
        "--vary",
        "gz_m3=0.95:1.05:2",
    ];
    let dir = tempfile::tempdir().expect("tempdir");
    // The template kernel of the selection answers, by its name too, with the numeric
    // solver's rows.
    let mut by_selection = five.to_vec();
    by_selection.extend(["--top", "10"]);
    let template = sweep_json(dir.path(), &by_selection);
    assert_eq!(template["solver"], "cond_i_general_plane_n4", "{template}");
    let by_name = sweep_json(
        dir.path(),
        &[
            "sweep",
            "--design",
            design,
            "--kernel",
            "cond_i_general_plane_n4",
            "--vary",
            "gz_m3=0.95:1.05:2",
            "--top",
            "10",
        ],
    );
    assert_eq!(by_name["top"], template["top"]);
    let mut numeric = five.to_vec();
    numeric.extend(["--numeric", "--top", "10"]);
    let v = sweep_json(dir.path(), &numeric);
    assert_same_roots(&template, &v, 1e-8);
    assert_eq!(v["designs_by_status"]["roots"], 2, "{v}");
    let top = v["top"].as_array().expect("top");
    assert!(!top.is_empty());
    // Each root reported is a decoupled design: condition (i) on the assembled model.
    let base = rollaxis::design_file::load(std::path::Path::new(design)).expect("design");
    let mut d = rollaxis::design::parameters::GammaDesign::from_system(base).expect("γ");
    for row in top {
        for (name, value) in row["swept"].as_object().expect("swept") {
            d.set(
                name.parse::<GammaParameter>().expect("γ"),
                value.as_f64().expect("x"),
            );
        }
        for (name, value) in row["solved"].as_object().expect("solved") {
            d.set(
                name.parse::<GammaParameter>().expect("γ"),
                value.as_f64().expect("x"),
            );
        }
        let a = assemble(&d.system());
        let lambda = row["lambda_rad2_per_s2"].as_f64().expect("λ");
        assert!(condition_i(&a, lambda).amax() <= 1e-8 * condition_i_scale(&a, lambda));
    }
}

#[test]
fn bad_selection_flags_of_a_sweep_are_refused_by_name() {
    let base = [
        "sweep",
        "--vary",
        "gz_m3=0.8:1.0:3",
        "--condition",
        "powertrain",
        "--solved",
    ];
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        base.iter().chain(extra).copied().collect()
    };
    refused(&with(&["gy_m2,gq_m4"]), &["gq_m4"]);
    refused(
        &with(&["gy_m2,gy_m4,gz_m2,gz_m4", "--fix", "gy_m2=1"]),
        &["gy_m2", "fixed or solved"],
    );
    refused(
        &with(&["gy_m2,gy_m4,gz_m2,kz_m7_n_per_m", "--numeric"]),
        &["kz_m7_n_per_m", "does not exist"],
    );
    refused(
        &[
            "sweep",
            "--preset",
            "2",
            "--fix",
            "gy_m3=0.8",
            "--vary",
            "gz_m3=0.8:1.0:3",
        ],
        &["--fix"],
    );
}
