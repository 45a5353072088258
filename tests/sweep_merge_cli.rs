//! `rollaxis sweep merge` through the binary: the shards of a sweep, given in any order, merge
//! into the file of the unsharded sweep (row for row) with its tallies and `--top` list; parts
//! that do not make up one whole sweep are refused, and nothing is written.

use std::fs;
use std::path::Path;

use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

use crate::common::cli::{
    self, entries, example_ii_sweep, rollaxis_on_threads, stderr, stdout, sweep_json,
};
use crate::common::tables::parquet;

/// The file's key-value metadata.
fn key_values(path: &Path) -> std::collections::BTreeMap<String, String> {
    ParquetRecordBatchReaderBuilder::try_new(fs::File::open(path).expect("parquet"))
        .expect("a valid Parquet file")
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .into_iter()
        .flatten()
        .map(|kv| (kv.key.clone(), kv.value.clone().unwrap_or_default()))
        .collect()
}

/// Writes the whole sweep and its `count` shards; returns the whole sweep's report.
fn whole_and_shards(
    dir: &Path,
    base: &[&str],
    ext: &str,
    count: u64,
) -> (serde_json::Value, Vec<String>) {
    let whole_name = format!("whole.{ext}");
    let mut args = base.to_vec();
    args.extend(["--out", &whole_name]);
    let whole = sweep_json(dir, &args);
    let mut parts = Vec::new();
    for k in 1..=count {
        let name = format!("part{k}.{ext}");
        let shard = format!("{k}/{count}");
        let mut args = base.to_vec();
        args.extend(["--shard", &shard, "--out", &name]);
        sweep_json(dir, &args);
        parts.push(name);
    }
    (whole, parts)
}

const KEYS: [&str; 6] = [
    "rows",
    "roots",
    "feasible_roots",
    "designs_by_status",
    "top_by",
    "top",
];

#[test]
fn shards_in_any_order_merge_into_the_unsharded_sweep() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    // A grid to CSV ranked by Ω_TRA with bounds that make some roots infeasible, and a
    // Latin hypercube to Parquet ranked by score; shards of unequal length (4 does not divide
    // 25 × 27 or 1001).
    let csv_sweep = [
        "sweep",
        "--preset",
        "2",
        "--vary",
        "gy_m3=0.5:1.0:25",
        "--vary",
        "gz_m3=0.6:1.2:27",
        "--bounds",
        "-0.45:0.45",
        "--top",
        "40",
    ];
    let parquet_sweep = example_ii_sweep(&[
        "--lhs", "1001", "--seed", "5", "--top", "25", "--by", "score",
    ]);
    for (base, ext) in [(&csv_sweep[..], "csv"), (&parquet_sweep[..], "parquet")] {
        let (whole, parts) = whole_and_shards(d, base, ext, 4);
        let merged_name = format!("merged.{ext}");
        let mut args = vec!["sweep", "merge"];
        // Out of order.
        args.extend([&parts[2], &parts[0], &parts[3], &parts[1]].map(String::as_str));
        args.extend(["--out", &merged_name]);
        let merged = sweep_json(d, &args);
        assert_eq!(merged["parts"], 4);
        assert_eq!(merged["designs"], whole["designs"]);
        for key in KEYS {
            assert_eq!(merged[key], whole[key], "{ext}: {key}");
        }
        let top = merged["top"].as_array().expect("top");
        assert!(!top.is_empty(), "{ext}: the sweep has feasible roots");
        // The merged top comes from more than one shard, so it is not one part's list.
        let designs: Vec<u64> = top
            .iter()
            .map(|r| r["design"].as_u64().expect("design"))
            .collect();
        let quarter = whole["designs"].as_u64().expect("designs") / 4;
        assert!(designs.iter().any(|&i| i < quarter) && designs.iter().any(|&i| i >= quarter));
        let (merged_file, whole_file) = (d.join(&merged_name), d.join(format!("whole.{ext}")));
        if ext == "csv" {
            assert_eq!(
                fs::read(&merged_file).expect("merged"),
                fs::read(&whole_file).expect("whole")
            );
        } else {
            assert_eq!(parquet(&merged_file), parquet(&whole_file));
            // How the rows were made, as the unsharded sweep says it; only the command differs.
            let (mut m, mut w) = (key_values(&merged_file), key_values(&whole_file));
            let (m_command, w_command) = (
                m.remove("rollaxis.command_line")
                    .expect("merged command line"),
                w.remove("rollaxis.command_line")
                    .expect("whole command line"),
            );
            assert_eq!(m, w);
            assert!(w.contains_key("rollaxis.design_hash"), "{w:?}");
            assert!(m_command.contains("merge") && !w_command.contains("merge"));
        }
        // The merged file is itself the one part of the whole sweep.
        let again = format!("again.{ext}");
        let remerged = sweep_json(d, &["sweep", "merge", &merged_name, "--out", &again]);
        assert_eq!(remerged["top"], whole["top"]);
    }
    let hidden: Vec<String> = entries(d)
        .into_iter()
        .filter(|e| e.starts_with('.'))
        .collect();
    assert!(hidden.is_empty(), "temporary files left: {hidden:?}");
}

/// A refused merge: exit 2, a message with every fragment, no merged file.
fn refused(dir: &Path, parts: &[&str], out: &str, fragments: &[&str]) {
    let mut args = vec!["sweep", "merge"];
    args.extend(parts);
    args.extend(["--out", out]);
    cli::refused(dir, &args, fragments);
}

#[test]
fn parts_that_do_not_make_one_sweep_are_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    // More designs per shard than one batch on two threads (2 × 4 chunks of 4096), so that a
    // time limit of 0 stops a shard with work left.
    let base = example_ii_sweep(&["--random", "120000", "--top", "3"]);
    let (_, parts) = whole_and_shards(d, &base, "csv", 3);
    let p: Vec<&str> = parts.iter().map(String::as_str).collect();

    // Shard 3 of another sweep (other seed).
    let mut other = base.to_vec();
    other.extend(["--seed", "9", "--shard", "3/3", "--out", "other3.csv"]);
    sweep_json(d, &other);
    refused(
        d,
        &[p[0], p[1], "other3.csv"],
        "m.csv",
        &["other3.csv", "another sweep"],
    );
    // The same sweep in another number of shards.
    let mut halves = base.to_vec();
    halves.extend(["--shard", "2/2", "--out", "half2.csv"]);
    sweep_json(d, &halves);
    refused(d, &[p[0], "half2.csv"], "m.csv", &["half2.csv", "2/2"]);
    // Missing and repeated shards.
    refused(d, &[p[2], p[0]], "m.csv", &["shard 2/3 is missing"]);
    refused(d, &[p[0], p[1], p[1], p[2]], "m.csv", &["both shard 2/3"]);
    // An incomplete part: its sweep stopped at the time limit and left only a partial file.
    let mut stopped = base.to_vec();
    stopped.extend([
        "--shard",
        "3/3",
        "--out",
        "late3.csv",
        "--time-limit",
        "0",
        "--json",
    ]);
    let o = rollaxis_on_threads(d, 2, &stopped);
    // An incomplete sweep exits with code 3 (and still reports).
    assert_eq!(o.status.code(), Some(3), "{stopped:?}: {}", stderr(&o));
    let report: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert_eq!(report["complete"], false);
    refused(
        d,
        &[p[0], p[1], "late3.csv"],
        "m.csv",
        &["late3.csv", "incomplete", "--resume"],
    );
    // A part changed after its sweep: one row cut off the end.
    let text = fs::read_to_string(d.join(p[1])).expect("part 2");
    let cut = text[..text.len() - 1].rfind('\n').expect("rows") + 1;
    fs::write(d.join("cut2.csv"), &text[..cut]).expect("cut");
    fs::copy(
        d.join(format!("{}.sweep.json", p[1])),
        d.join("cut2.csv.sweep.json"),
    )
    .expect("record");
    refused(
        d,
        &[p[0], "cut2.csv", p[2]],
        "m.csv",
        &["cut2.csv", "changed"],
    );
    // A file without a record.
    fs::write(d.join("plain.csv"), &text).expect("plain");
    refused(
        d,
        &[p[0], "plain.csv", p[2]],
        "m.csv",
        &["plain.csv", "no readable sweep record"],
    );
    // An input is never replaced, and the merged file has the parts' format.
    refused(d, &p, p[1], &["never replaced"]);
    refused(d, &p, "m.parquet", &["m.parquet", "Csv"]);
}

/// The part record of `part`, changed by `edit` and written back.
fn edit_record(dir: &Path, part: &str, edit: impl FnOnce(&mut serde_json::Value)) {
    let path = dir.join(format!("{part}.sweep.json"));
    let mut record: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(&path).expect("record")).expect("JSON");
    edit(&mut record["summary"]["tally"]["designs_by_status"]);
    fs::write(&path, record.to_string()).expect("record");
}

/// The status tallies of a part record are a map by name: a part written by a binary that did
/// not have a status yet (its name absent, or the list of the oldest records) merges as if that
/// status had no design, and a status this binary does not know is refused, naming it.
#[test]
fn part_records_without_a_status_merge_and_with_an_unknown_one_are_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    // Ranges wide enough for designs with complex roots: more than one nonzero count.
    let base = [
        "sweep",
        "--preset",
        "2",
        "--vary",
        "gy_m3=-3:3",
        "--vary",
        "gz_m3=-3:3",
        "--random",
        "3000",
        "--top",
        "3",
    ];
    let (whole, parts) = whole_and_shards(d, &base, "csv", 3);
    let by_status = whole["designs_by_status"].as_object().expect("tallies");
    assert!(by_status.values().filter(|n| n.as_u64() > Some(0)).count() >= 2);
    // Only the newest status is left out: no Example II design has it.
    assert_eq!(by_status["non_positive_stiffness"], 0, "{whole}");
    edit_record(d, &parts[0], |counts| {
        let counts = counts.as_object_mut().expect("a map by status name");
        assert!(counts.remove("non_positive_stiffness").is_some());
    });
    // The positional list of the oldest records: the statuses of that binary, in its order.
    edit_record(d, &parts[1], |counts| {
        let map = counts.as_object().expect("a map by status name").clone();
        let older = [
            "roots",
            "complex_roots",
            "no_positive_root",
            "singular",
            "no_convergence",
            "unphysical_inertia",
            "not_applicable",
            "overdetermined",
            "underdetermined",
        ]
        .iter()
        .map(|name| map[*name].clone())
        .collect();
        *counts = serde_json::Value::Array(older);
    });
    let p: Vec<&str> = parts.iter().map(String::as_str).collect();
    let mut args = vec!["sweep", "merge"];
    args.extend(&p);
    args.extend(["--out", "merged.csv"]);
    let merged = sweep_json(d, &args);
    for key in KEYS {
        assert_eq!(merged[key], whole[key], "{key}");
    }

    edit_record(d, &parts[2], |counts| {
        counts["melted"] = serde_json::json!(0);
    });
    refused(
        d,
        &p,
        "refused.csv",
        &[p[2], "designs_by_status", "unknown status `melted`"],
    );
}
