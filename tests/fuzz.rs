//! A fuzzer for the design-file loader and the flag parsers: byte- and token-level
//! mutations of the embedded design file and of valid flag vectors. Through the library loader
//! it asserts no panic and that every refusal names its field; through the binary, no panic, exit
//! 0 or 2, a message naming a field or flag, and no file changed in the working directory other
//! than the outputs the flags name.
//!
//! Bounded in the normal test run; `FUZZ_CASES=N` (loader) and `FUZZ_BINARY_CASES=N` (binary)
//! raise the counts, e.g. `FUZZ_CASES=1000000 cargo test --release -p rollaxis --test fuzz`.

use crate::common::cli;

use std::collections::BTreeMap;
use std::fs;
use std::path::Path;
use std::time::SystemTime;

use proptest::prelude::*;
use rollaxis::design_file::{DEFAULT_DESIGN_TOML, DesignError, parse_design};

fn cases(var: &str, default: u32) -> u32 {
    std::env::var(var)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Values that break parsers and physics: zero, signs, extremes, non-numbers, wrong types, and
/// specs of `tolerance` and `optimize` that are well formed but out of range or unknown.
const NASTY: [&str; 28] = [
    "0",
    "-0.0",
    "-1",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "5e-324",
    "1e-320",
    "nan",
    "inf",
    "-inf",
    "\"x\"",
    "[]",
    "[1, 2]",
    "true",
    "{}",
    "99999999999999999999",
    "1e3",
    "0.5",
    "-",
    "''",
    "\"\"",
    "gy_m*=±1e308",
    "k*_m*=±100%",
    "r*_g1g2=±1e3",
    "peak:theta_q",
    "1:0",
    "rz_g1g2_m=-1e308:1e308",
];

#[derive(Debug, Clone)]
enum Mutation {
    /// Byte level: flip a bit, drop, insert or overwrite a byte at a position (scaled to the
    /// text's length).
    Flip(usize, u8),
    Drop(usize),
    Insert(usize, u8),
    /// Token level: a number replaced by a nasty value, a line dropped or doubled, two lines
    /// swapped.
    Number(usize, usize),
    DropLine(usize),
    DoubleLine(usize),
    SwapLines(usize, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 0..8u8).prop_map(|(i, b)| Mutation::Flip(i, b)),
        any::<usize>().prop_map(Mutation::Drop),
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Mutation::Insert(i, b)),
        (any::<usize>(), 0..NASTY.len()).prop_map(|(i, v)| Mutation::Number(i, v)),
        (any::<usize>(), 0..NASTY.len()).prop_map(|(i, v)| Mutation::Number(i, v)),
        any::<usize>().prop_map(Mutation::DropLine),
        any::<usize>().prop_map(Mutation::DoubleLine),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
    ]
}

/// Spans of numbers in the text (outside comments).
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    let mut comment = false;
    while i < bytes.len() {
        let c = bytes[i];
        if c == b'\n' {
            comment = false;
        } else if c == b'#' {
            comment = true;
        }
        let starts = !comment
            && (c.is_ascii_digit() || c == b'-')
            && (i == 0 || !bytes[i - 1].is_ascii_alphanumeric() && bytes[i - 1] != b'_');
        if starts {
            let start = i;
            while i < bytes.len()
                && (bytes[i].is_ascii_alphanumeric() || b".-+".contains(&bytes[i]))
            {
                i += 1;
            }
            spans.push((start, i));
        } else {
            i += 1;
        }
    }
    spans
}

fn apply(text: &str, mutations: &[Mutation]) -> Vec<u8> {
    let mut bytes = text.as_bytes().to_vec();
    for m in mutations {
        let lines =
            |b: &[u8]| -> Vec<Vec<u8>> { b.split(|&c| c == b'\n').map(<[u8]>::to_vec).collect() };
        match *m {
            Mutation::Flip(i, bit) if !bytes.is_empty() => {
                let n = bytes.len();
                bytes[i % n] ^= 1 << bit;
            }
            Mutation::Drop(i) if !bytes.is_empty() => {
                let n = bytes.len();
                bytes.remove(i % n);
            }
            Mutation::Insert(i, b) => {
                let n = bytes.len() + 1;
                bytes.insert(i % n, b);
            }
            Mutation::Number(i, v) => {
                let current = String::from_utf8_lossy(&bytes).into_owned();
                let spans = number_spans(&current);
                if let Some(&(s, e)) = spans.get(i % spans.len().max(1)) {
                    bytes = format!("{}{}{}", &current[..s], NASTY[v], &current[e..]).into_bytes();
                }
            }
            Mutation::DropLine(i) => {
                let mut l = lines(&bytes);
                let n = l.len();
                l.remove(i % n);
                bytes = l.join(&b'\n');
            }
            Mutation::DoubleLine(i) => {
                let mut l = lines(&bytes);
                let n = l.len();
                let line = l[i % n].clone();
                l.insert(i % n, line);
                bytes = l.join(&b'\n');
            }
            Mutation::SwapLines(a, b) => {
                let mut l = lines(&bytes);
                let n = l.len();
                l.swap(a % n, b % n);
                bytes = l.join(&b'\n');
            }
            _ => {}
        }
    }
    bytes
}

/// A refusal names where it is: a field of the file, or (TOML syntax) the line.
fn names_its_place(e: &DesignError) -> bool {
    let text = e.to_string();
    match e {
        DesignError::Invalid { field, .. } => !field.is_empty() && text.contains(field.as_str()),
        DesignError::Syntax { .. } => text.contains("line ") || text.contains('`'),
        DesignError::Read { .. } | DesignError::NotADesignFile { .. } => true,
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: cases("FUZZ_CASES", 3000),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn mutated_design_files_are_loaded_or_refused_by_field(
        mutations in prop::collection::vec(mutation(), 1..4)
    ) {
        let bytes = apply(DEFAULT_DESIGN_TOML, &mutations);
        let Ok(text) = String::from_utf8(bytes) else { return Ok(()) };
        match parse_design(&text, "fuzz.toml") {
            Ok(design) => {
                // A design that passed every plausibility check yields finite physics.
                if let Ok(assembled) = rollaxis::assembly::try_assemble(&design.system) {
                    let modes = rollaxis::analysis::modal::coupled(&assembled);
                    prop_assert!(modes.frequencies_hz().iter().all(|f| f.is_finite()));
                }
            }
            Err(e) => prop_assert!(names_its_place(&e), "{e}"),
        }
    }
}

/// Valid command lines, each with the outputs it may write; `tolerance` and `optimize` with
/// small counts, so that a case costs about what the others do.
const COMMANDS: [&[&str]; 11] = [
    &["modes"],
    &["check"],
    &["design"],
    &["frf", "--points", "5", "--f-max-hz", "60", "--out", "o.csv"],
    &[
        "frf",
        "--points",
        "5",
        "--torque-n-m",
        "2",
        "--plot",
        "o.png",
    ],
    &["coupling", "--points", "5", "--tolerance", "0.1"],
    &["solve", "--preset", "2", "--bounds", "-3:3"],
    &[
        "sweep",
        "--preset",
        "2",
        "--vary",
        "gy_m3=0.5:1:3",
        "--top",
        "2",
        "--out",
        "s.csv",
    ],
    &["align", "--solve", "iy2,iz2,iyz2", "--fix", "tau=1"],
    &[
        "tolerance",
        "--preset",
        "2",
        "--tol",
        "gy_m*=±0.005",
        "--tol",
        "rz_g1g2_m=±1%",
        "--samples",
        "20",
        "--plot",
        "t.png",
    ],
    &[
        "optimize",
        "--preset",
        "2",
        "--vary",
        "gy_m3=0.5:1",
        "--vary",
        "gz_m3=0.6:1.2",
        "--objective",
        "score",
        "--omega-band-hz",
        "20:60",
        "--sweep-designs",
        "20",
        "--starts",
        "1",
        "--max-iterations",
        "5",
        "--save-design",
        "b.toml",
    ],
];

const FLAGS: [&str; 25] = [
    "--json",
    "--points",
    "--f-min-hz",
    "--f-max-hz",
    "--torque-n-m",
    "--out",
    "--plot",
    "--bounds",
    "--top",
    "--vary",
    "--fix",
    "--shard",
    "--seed",
    "--resume",
    "--restart",
    "--design",
    "--tol",
    "--samples",
    "--root",
    "--objective",
    "--omega-band-hz",
    "--sweep-designs",
    "--starts",
    "--max-iterations",
    "--save-design",
];

#[derive(Debug, Clone)]
enum FlagMutation {
    Replace(usize, usize),
    Drop(usize),
    InsertFlag(usize, usize),
    InsertValue(usize, usize),
}

fn flag_mutation() -> impl Strategy<Value = FlagMutation> {
    prop_oneof![
        (any::<usize>(), 0..NASTY.len()).prop_map(|(i, v)| FlagMutation::Replace(i, v)),
        any::<usize>().prop_map(FlagMutation::Drop),
        (any::<usize>(), 0..FLAGS.len()).prop_map(|(i, f)| FlagMutation::InsertFlag(i, f)),
        (any::<usize>(), 0..NASTY.len()).prop_map(|(i, v)| FlagMutation::InsertValue(i, v)),
    ]
}

fn mutate_flags(base: &[&str], mutations: &[FlagMutation]) -> Vec<String> {
    let mut args: Vec<String> = base.iter().map(|s| s.to_string()).collect();
    for m in mutations {
        let n = args.len();
        match *m {
            // The command name stays: the point is its flags.
            FlagMutation::Replace(i, v) if n > 1 => args[1 + i % (n - 1)] = NASTY[v].to_string(),
            FlagMutation::Drop(i) if n > 1 => {
                args.remove(1 + i % (n - 1));
            }
            FlagMutation::InsertFlag(i, f) => args.insert(1 + i % n, FLAGS[f].to_string()),
            FlagMutation::InsertValue(i, v) => args.insert(1 + i % n, NASTY[v].to_string()),
            _ => {}
        }
    }
    args
}

/// Name, size and modification time of everything in `dir`.
fn snapshot(dir: &Path) -> BTreeMap<String, (u64, Option<SystemTime>)> {
    fs::read_dir(dir)
        .expect("dir")
        .map(|e| {
            let e = e.expect("entry");
            let m = e.metadata().expect("metadata");
            (
                e.file_name().to_string_lossy().into_owned(),
                (m.len(), m.modified().ok()),
            )
        })
        .collect()
}

/// The outputs a command line names (`--out X`, `--plot X`, `--save-design X`): the only paths
/// it may change. A
/// finished `sweep --out X` also leaves its record `X.sweep.json` beside it (for `sweep merge`).
fn intended(args: &[String]) -> Vec<String> {
    let sweep = args.first().is_some_and(|c| c == "sweep");
    args.windows(2)
        .filter(|w| ["--out", "--plot", "--save-design"].contains(&w[0].as_str()))
        .flat_map(|w| {
            let path = w[1].trim_start_matches("./").to_string();
            let record = (sweep && w[0] == "--out").then(|| format!("{path}.sweep.json"));
            std::iter::once(path).chain(record)
        })
        .collect()
}

/// A number printed as NaN or infinite: a token `NaN`, `nan`, `inf`, `-inf` or `infinity`
/// between separators (JSON would have `null`; the tables must never show one).
fn prints_a_non_finite_number(out: &str) -> bool {
    out.split(|c: char| !(c.is_alphanumeric() || c == '.' || c == '-' || c == '+'))
        .any(|t| {
            let t = t.trim_start_matches(['-', '+']).to_ascii_lowercase();
            t == "nan" || t == "inf" || t == "infinity"
        })
}

fn names_a_flag_or_field(message: &str) -> bool {
    message.contains("--")
        || message.contains("field `")
        || message.contains("line ")
        || message.contains("subcommand")
        || message.contains("argument")
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: cases("FUZZ_BINARY_CASES", 40),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn mutated_command_lines_exit_0_or_2_and_touch_only_their_outputs(
        command in 0..COMMANDS.len(),
        flags in prop::collection::vec(flag_mutation(), 0..3),
        design in prop::collection::vec(mutation(), 0..3),
    ) {
        let dir = tempfile::tempdir().expect("tempdir");
        let d = dir.path();
        fs::write(d.join("d.toml"), apply(DEFAULT_DESIGN_TOML, &design)).expect("design");
        let mut args = mutate_flags(COMMANDS[command], &flags);
        let uses_design = !design.is_empty() && !args.iter().any(|a| a == "--design");
        if uses_design && !args.iter().any(|a| a == "--preset") {
            args.extend(["--design".to_string(), "d.toml".to_string()]);
        }
        let before = snapshot(d);
        let argv: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = cli::rollaxis(d, &argv);
        let err = cli::stderr(&o);
        prop_assert!(!err.contains("panicked"), "{args:?}: {err}");
        let code = o.status.code();
        prop_assert!(code == Some(0) || code == Some(2), "{args:?}: exit {code:?}: {err}");
        let after = snapshot(d);
        let outputs = intended(&args);
        if code == Some(2) {
            prop_assert!(err.starts_with("error:"), "{args:?}: {err}");
            prop_assert!(names_a_flag_or_field(&err), "{args:?}: {err}");
            prop_assert_eq!(&before, &after, "{:?}: a refused run changed files", args);
        } else {
            let out = String::from_utf8_lossy(&o.stdout);
            prop_assert!(!prints_a_non_finite_number(&out), "{args:?}: {out}");
            for (name, state) in &after {
                prop_assert!(
                    before.get(name) == Some(state) || outputs.contains(name),
                    "{:?}: `{}` changed but is no output", args, name
                );
            }
            prop_assert!(before.keys().all(|k| after.contains_key(k)), "{args:?}: a file vanished");
        }
    }
}
