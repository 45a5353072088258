//! The failure contract under adversarial use, through the binary: output paths that
//! are pipes, symlinks, inputs or missing directories; oversized and non-regular design files;
//! implausible quantities; sweep size, resume integrity and exit codes; stdout write errors.

use crate::common::cli;

use std::fs;
use std::io::Read;
use std::path::Path;
use std::process::{Command, Stdio};

use crate::common::cli::{
    command, entries, example_ii_sweep, ok, refused, rollaxis, rollaxis_on_threads, stderr, stdout,
};

fn default_design() -> String {
    ok(Path::new("."), &["design", "--print-default"])
}

fn write_design(dir: &Path, name: &str, text: &str) {
    fs::write(dir.join(name), text).expect("write design");
}

/// The default design with only its first powertrain mount: the powertrain hangs on one
/// point-like spring and is free to rotate about it.
fn one_powertrain_mount() -> String {
    let text = default_design();
    let frame_start = text.find("[[frame_mounts]]").expect("frame mounts");
    let parts: Vec<&str> = text[..frame_start].split("[[powertrain_mounts]]").collect();
    format!(
        "{}[[powertrain_mounts]]{}{}",
        parts[0],
        parts[1],
        &text[frame_start..]
    )
}

fn mkfifo(path: &Path) {
    let status = Command::new("mkfifo").arg(path).status().expect("mkfifo");
    assert!(status.success());
}

#[test]
fn outputs_stream_into_pipes_and_stdout_and_follow_symlinks() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    // Reference CSV in a regular file.
    ok(d, &["frf", "--points", "11", "--out", "ref.csv"]);
    let reference = fs::read(d.join("ref.csv")).expect("ref");

    // `-`: the CSV is all of stdout; the report goes to stderr.
    let o = rollaxis(d, &["frf", "--points", "11", "--out", "-"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(o.stdout, reference);
    assert!(stderr(&o).contains("Peaks"), "{}", stderr(&o));

    // A named pipe is written through, not replaced.
    let fifo = d.join("pipe.csv");
    mkfifo(&fifo);
    let reader_path = fifo.clone();
    let reader = std::thread::spawn(move || {
        let mut bytes = Vec::new();
        fs::File::open(&reader_path)
            .expect("open fifo")
            .read_to_end(&mut bytes)
            .expect("read fifo");
        bytes
    });
    ok(d, &["frf", "--points", "11", "--out", "pipe.csv"]);
    assert_eq!(reader.join().expect("reader"), reference);
    assert!(is_fifo(&fifo), "the pipe is still a pipe");

    // A symlink to a pipe (as `/dev/stdout` is, through /proc) streams into the pipe.
    std::os::unix::fs::symlink("pipe.csv", d.join("to-pipe.csv")).expect("symlink");
    let reader_path = fifo.clone();
    let reader = std::thread::spawn(move || fs::read(&reader_path).expect("read fifo"));
    ok(d, &["frf", "--points", "11", "--out", "to-pipe.csv"]);
    assert_eq!(reader.join().expect("reader"), reference);
    assert!(is_fifo(&fifo));

    // A symlink is followed: its target gets the content, the link stays a link.
    fs::write(d.join("target.csv"), "old").expect("target");
    std::os::unix::fs::symlink("target.csv", d.join("link.csv")).expect("symlink");
    ok(d, &["frf", "--points", "11", "--out", "link.csv"]);
    assert!(
        fs::symlink_metadata(d.join("link.csv"))
            .expect("link")
            .file_type()
            .is_symlink()
    );
    assert_eq!(fs::read(d.join("target.csv")).expect("target"), reference);
}

fn is_fifo(path: &Path) -> bool {
    use std::os::unix::fs::FileTypeExt;
    fs::symlink_metadata(path)
        .expect("metadata")
        .file_type()
        .is_fifo()
}

#[test]
fn an_output_that_is_an_input_is_refused_naming_both_flags() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let design = default_design();
    write_design(d, "d.toml", &design);
    refused(
        d,
        &["frf", "--design", "d.toml", "--out", "d.toml"],
        &["--out", "--design"],
    );
    refused(
        d,
        &["coupling", "--design", "d.toml", "--out", "./d.toml"],
        &["--out", "--design"],
    );
    write_design(d, "c.toml", &design);
    refused(
        d,
        &["frf", "--compare", "c.toml", "--out", "c.toml"],
        &["--out", "--compare"],
    );
    // Through a symlink too, and for a sweep (a design file may be called anything).
    std::os::unix::fs::symlink("d.toml", d.join("alias.csv")).expect("symlink");
    refused(
        d,
        &[
            "sweep",
            "--design",
            "d.toml",
            "--kernel",
            "cond_i_example_ii_n4",
            "--vary",
            "gy_m3=0.5:1:3",
            "--out",
            "alias.csv",
        ],
        &["--out", "--design"],
    );
    assert_eq!(
        fs::read_to_string(d.join("d.toml")).expect("design"),
        design
    );
}

#[test]
fn a_missing_output_directory_is_refused_and_not_created() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    refused(
        d,
        &["frf", "--out", "new/deep/s.csv"],
        &["--out", "does not exist"],
    );
    refused(
        d,
        &[
            "sweep",
            "--preset",
            "2",
            "--vary",
            "gy_m3=0.5:1:3",
            "--out",
            "new/s.csv",
        ],
        &["--out", "does not exist"],
    );
    fs::write(d.join("afile"), "x").expect("file");
    refused(
        d,
        &["example", "1", "--out-dir", "afile"],
        &["--out-dir", "not a directory"],
    );
}

#[test]
fn implausible_quantities_are_refused_with_their_range() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let design = default_design();
    for (from, to, field) in [
        ("mass_kg = 73.2", "mass_kg = 5e-324", "powertrain.mass_kg"),
        (
            "stiffness_n_per_m = [336e3, 336e3, 840e3]",
            "stiffness_n_per_m = [1e308, 336e3, 840e3]",
            "powertrain_mounts[0].stiffness_n_per_m.x",
        ),
        (
            "r_g1_g2_inertial_m = [-0.166, 0.054, -0.548]",
            "r_g1_g2_inertial_m = [-1e300, 0.054, -0.548]",
            "r_g1_g2_inertial_m.x",
        ),
        ("mu2_s = 0.001", "mu2_s = 1e300", "damping.mu2_s"),
    ] {
        assert!(design.contains(from), "{from}");
        write_design(d, "bad.toml", &design.replacen(from, to, 1));
        let err = refused(
            d,
            &["modes", "--design", "bad.toml"],
            &[field, "plausible range"],
        );
        assert!(!err.contains("inf") && !err.contains("NaN"), "{err}");
        // Numbers in messages have at most 6 significant digits.
        assert!(!err.contains("000000"), "{err}");
        fs::remove_file(d.join("bad.toml")).expect("remove");
    }
    refused(
        d,
        &["frf", "--torque-n-m", "1e-320"],
        &["--torque-n-m", "plausible range"],
    );
    refused(
        d,
        &["frf", "--f-max-hz", "1e300"],
        &["--f-max-hz", "plausible range"],
    );
    refused(
        d,
        &["sweep", "--preset", "2", "--vary", "gy_m3=-1e308:1e308:5"],
        &["--vary", "gy_m3", "plausible range"],
    );
}

#[test]
fn eq_19_is_checked_for_every_command() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    // Positive definite, but I_z = 5.0 > I_x + I_y = 4.328: no rigid body has these moments.
    let from = "    [0.027, 0.0, 4.24],";
    let design = default_design();
    assert!(design.contains(from));
    write_design(
        d,
        "tri.toml",
        &design.replacen(from, "    [0.027, 0.0, 5.0],", 1),
    );
    for command in [
        &["design"][..],
        &["modes"],
        &["frf"],
        &["check"],
        &["solve", "--preset", "2"],
    ] {
        let mut args = command.to_vec();
        args.extend(["--design", "tri.toml"]);
        refused(d, &args, &["frame.inertia_kg_m2", "Eq. (19)"]);
    }
}

#[test]
fn a_free_powertrain_is_named_as_the_free_body() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    write_design(d, "one.toml", &one_powertrain_mount());
    let err = refused(
        d,
        &["frf", "--design", "one.toml"],
        &["--f-min-hz", "powertrain is not held"],
    );
    assert!(!err.contains("frame is not held"), "{err}");
    assert!(
        err.contains("g1.theta"),
        "the free rotations are named: {err}"
    );
    for command in [
        &["coupling", "--design", "one.toml"][..],
        &["example", "1", "--design", "one.toml", "--out-dir", "o"],
    ] {
        let err = refused(d, command, &["--f-min-hz", "powertrain is not held"]);
        assert!(!err.contains("frame is not held"), "{err}");
    }
}

#[test]
fn bench_refuses_a_design_and_a_zero_count() {
    let dir = tempfile::tempdir().expect("tempdir");
    refused(
        dir.path(),
        &["bench", "--design", "missing.toml"],
        &["--design"],
    );
    refused(
        dir.path(),
        &["bench", "--sweep-designs", "0"],
        &["--sweep-designs"],
    );
}

#[test]
fn bounds_check_every_fixed_value() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    refused(
        d,
        &["solve", "--preset", "2", "--bounds", "0:0.5"],
        &["--bounds", "preset 2"],
    );
    ok(d, &["solve", "--preset", "2", "--bounds", "-3:3"]);
    // A selection on a design file: its own γ are the fixed values, named with the file.
    write_design(d, "d.toml", &default_design());
    let selection = [
        "solve",
        "--design",
        "d.toml",
        "--condition",
        "powertrain",
        "--solved",
        "gy_m2,gy_m4,gz_m2,gz_m4",
        "--bounds",
    ];
    let err = refused(
        d,
        &[&selection[..], &["0:0.5"]].concat(),
        &["--bounds", "d.toml"],
    );
    assert!(err.contains("is outside --bounds 0:0.5"), "{err}");
    ok(d, &[&selection[..], &["-20:20"]].concat());
    refused(
        d,
        &[
            "solve",
            "--design",
            "d.toml",
            "--kernel",
            "cond_i_odd_mounts_n4",
            "--bounds",
            "-1:1",
        ],
        &["--bounds", "d.toml"],
    );
}

#[test]
fn numbers_in_messages_are_short() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    // Shortest round-trip printing would give 0.30000000000000004 and 1 followed by 300 zeros.
    let err = refused(
        d,
        &[
            "solve",
            "--preset",
            "2",
            "--fix",
            "gy_m3=0.30000000000000004",
            "--bounds",
            "0:0.1",
        ],
        &["--fix", "gy_m3 = 0.3 "],
    );
    assert!(!err.contains("0.30000000000000004"), "{err}");
    refused(
        d,
        &[
            "frf",
            "--f-min-hz",
            "1e5",
            "--f-max-hz",
            "1.0000000000000002e4",
        ],
        &["--f-max-hz", "(100000 Hz), got 10000 Hz"],
    );
    let err = refused(
        d,
        &["solve", "--preset", "2", "--fix", "kz_m2_n_per_m=-1e300"],
        &["--fix", "-1e300"],
    );
    assert!(err.len() < 200, "{err}");
}

#[test]
fn top_zero_is_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    refused(
        dir.path(),
        &[
            "sweep",
            "--preset",
            "2",
            "--vary",
            "gy_m3=0.5:1:3",
            "--top",
            "0",
        ],
        &["--top"],
    );
}

#[test]
fn design_paths_are_read_with_a_bound() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    // A sparse file over the limit is refused without reading it into memory.
    let big = fs::File::create(d.join("big.toml")).expect("big");
    big.set_len(17 << 20).expect("grow");
    refused(d, &["modes", "--design", "big.toml"], &["--design", "MiB"]);
    fs::create_dir(d.join("dir.toml")).expect("dir");
    refused(
        d,
        &["modes", "--design", "dir.toml"],
        &["--design", "not a regular file"],
    );
    // A pipe is a fine design source.
    let fifo = d.join("pipe.toml");
    mkfifo(&fifo);
    let text = default_design();
    let writer = std::thread::spawn(move || fs::write(&fifo, text).expect("write fifo"));
    let from_pipe = ok(d, &["modes", "--design", "pipe.toml"]);
    writer.join().expect("writer");
    assert_eq!(
        from_pipe.lines().skip(1).collect::<Vec<_>>(),
        ok(d, &["modes"]).lines().skip(1).collect::<Vec<_>>()
    );
}

/// More designs than one batch on one thread, so `--time-limit 0` stops with work left.
fn sweep(dir: &Path, name: &str, extra: &[&str]) -> std::process::Output {
    let mut args = example_ii_sweep(&["--random", "60000", "--out", name]);
    args.extend(extra);
    rollaxis_on_threads(dir, 1, &args)
}

#[test]
fn resume_is_verified_and_an_incomplete_sweep_exits_3() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let o = sweep(d, "s.csv", &["--resume"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("no checkpoint"), "{}", stderr(&o));

    let o = sweep(d, "s.csv", &["--time-limit", "0"]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(stdout(&o).contains("--resume"));

    let o = sweep(d, "s.csv", &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--restart"), "{}", stderr(&o));

    // Flip one byte inside the committed part: the resume refuses it.
    let part = d.join(".s.csv.partial");
    let mut bytes = fs::read(&part).expect("partial");
    let i = bytes.len() / 2;
    bytes[i] = if bytes[i] == b'1' { b'2' } else { b'1' };
    fs::write(&part, &bytes).expect("flip");
    let o = sweep(d, "s.csv", &["--resume"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("differs"), "{}", stderr(&o));
    assert!(!d.join("s.csv").exists());

    // --restart starts over and completes.
    let o = sweep(d, "s.csv", &["--restart"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let restarted = fs::read(d.join("s.csv")).expect("restarted");
    let o = sweep(d, "whole.csv", &[]);
    assert!(o.status.success());
    assert_eq!(restarted, fs::read(d.join("whole.csv")).expect("whole"));
    assert!(
        entries(d).iter().all(|e| !e.starts_with('.')),
        "{:?}",
        entries(d)
    );
}

#[test]
fn sigterm_leaves_a_checkpoint_to_resume() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let args = example_ii_sweep(&["--random", "4000000", "--out", "t.csv"]);
    let child = command(d, &args)
        .env("RAYON_NUM_THREADS", "1")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    // Wait for the sweep to be under way (its partial file exists), then stop it.
    let part = d.join(".t.csv.partial");
    for _ in 0..600 {
        if part.exists() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    std::thread::sleep(std::time::Duration::from_millis(500));
    let status = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .expect("kill");
    assert!(status.success());
    let o = child.wait_with_output().expect("wait");
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(d.join(".t.csv.partial.json").exists(), "a final checkpoint");
}

#[test]
fn huge_sweeps_need_yes() {
    let dir = tempfile::tempdir().expect("tempdir");
    refused(
        dir.path(),
        &[
            "sweep",
            "--preset",
            "2",
            "--vary",
            "gy_m3=0:1:1000000",
            "--vary",
            "gz_m3=0:1:1000000",
            "--vary",
            "kz_m1_n_per_m=1e5:1e6:1000000",
            "--top",
            "5",
        ],
        &["--yes", "designs"],
    );
    refused(
        dir.path(),
        &[
            "sweep",
            "--preset",
            "2",
            "--vary",
            "gy_m3=0:1",
            "--lhs",
            "1000000000000",
            "--top",
            "5",
        ],
        &["--yes", "estimated time"],
    );
}

/// Unmounts the file system it names when dropped, also when the test fails.
struct Mounted(std::path::PathBuf);

impl Drop for Mounted {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

/// A 1 MiB tmpfs at `path`, when this process may mount one (root or CAP_SYS_ADMIN).
fn small_file_system(path: &Path) -> Option<Mounted> {
    fs::create_dir(path).expect("mount point");
    let status = Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=1M", "tmpfs"])
        .arg(path)
        .stderr(Stdio::null())
        .status();
    status
        .is_ok_and(|s| s.success())
        .then(|| Mounted(path.to_path_buf()))
}

#[test]
fn an_output_larger_than_its_file_system_is_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let small = dir.path().join("small");
    let Some(_mounted) = small_file_system(&small) else {
        // The decision itself is unit-tested with an injected free space (cli::sweep).
        eprintln!("skipped: cannot mount a tmpfs here");
        return;
    };
    let grid = |n: &str| {
        [
            "sweep",
            "--preset",
            "2",
            "--vary",
            "gy_m3=0.5:1.0:100",
            "--vary",
        ]
        .map(String::from)
        .into_iter()
        .chain([format!("gz_m3=0.6:1.2:{n}"), "--out".into(), "s.csv".into()])
        .collect::<Vec<String>>()
    };
    // 2·10⁴ designs of two roots each: megabytes of CSV for a 1 MiB file system.
    let big = grid("200");
    let big: Vec<&str> = big.iter().map(String::as_str).collect();
    refused(
        &small,
        &big,
        &["--out", "s.csv", "bytes free on its file system"],
    );
    // 100 designs fit, and are written there.
    let fits = grid("1");
    let fits: Vec<&str> = fits.iter().map(String::as_str).collect();
    ok(&small, &fits);
    assert!(small.join("s.csv").is_file());
}

/// On a terminal (a pty from script(1)), stderr states the sweep's size before it starts and
/// the progress bar shows its rate to three significant digits.
#[test]
fn a_terminal_sees_the_estimate_and_a_short_rate() {
    if Command::new("script").arg("--version").output().is_err() {
        eprintln!("skipped: no script(1) to give the sweep a terminal");
        return;
    }
    let dir = tempfile::tempdir().expect("tempdir");
    // Three progress updates (one per 32768 designs) with a rate measured between them.
    let command = format!(
        "'{}' sweep --preset 2 --vary gy_m3=0.5:1:256 --vary gz_m3=0.6:1.2:257 --top 1",
        env!("CARGO_BIN_EXE_rollaxis")
    );
    let o = Command::new("script")
        .args(["-qec", &command, "/dev/null"])
        .current_dir(dir.path())
        .output()
        .expect("script runs");
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{text}");
    assert!(
        text.contains("sweep: 65792 designs, estimated output none, estimated time"),
        "{text}"
    );
    // The bar reads `… 32,768/65,792 designs  RATE designs/s  ETA …`.
    let rates: Vec<&str> = text
        .split("designs  ")
        .skip(1)
        .filter_map(|after| after.split_once(" designs/s").map(|(rate, _)| rate))
        .collect();
    assert!(rates.iter().any(|r| r != &"0"), "a measured rate: {text}");
    for rate in rates {
        let digits: String = rate.chars().filter(char::is_ascii_digit).collect();
        let significant = digits.trim_start_matches('0').trim_end_matches('0');
        assert!(
            significant.len() <= 3 && rate.parse::<f64>().is_ok(),
            "rate `{rate}` in: {text}"
        );
    }
}

#[test]
fn a_failing_stdout_is_an_error() {
    let dir = tempfile::tempdir().expect("tempdir");
    // A file size limit of zero (SIGXFSZ ignored) makes every write to the stdout file fail
    // with EFBIG, as a full disk would; that is not a closed pipe.
    let o = Command::new("sh")
        .arg("-c")
        .arg("trap '' XFSZ; ulimit -f 0; exec \"$0\" modes > report.txt")
        .arg(env!("CARGO_BIN_EXE_rollaxis"))
        .current_dir(dir.path())
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("cannot write the report"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn many_compared_designs_plot() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let design = default_design();
    let mut args = vec!["frf".to_string(), "--points".into(), "41".into()];
    for i in 0..7 {
        let name = format!("a-rather-long-design-name-number-{i}.toml");
        write_design(
            d,
            &name,
            &design.replacen("mass_kg = 73.2", &format!("mass_kg = {}", 60 + 5 * i), 1),
        );
        args.extend(["--compare".to_string(), name]);
    }
    args.extend(["--plot".to_string(), "p.png".to_string()]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    ok(d, &args);
    assert!(fs::metadata(d.join("p.png")).expect("plot").len() > 0);
}

#[test]
fn a_far_family_member_is_not_reported_as_a_miscount() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let minimum = cli::json(d, &["solve", "--preset", "3", "--json"]);
    let nullity = minimum["solutions"][0]["nullity"]
        .as_u64()
        .expect("nullity") as usize;
    let coefficients = vec!["300"; nullity].join(",");
    let o = rollaxis(d, &["solve", "--preset", "3", "--family", &coefficients]);
    if !o.status.success() {
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        // The count given is the family's own: the message must not ask for another count.
        assert!(!err.contains(&format!("not {nullity}")), "{err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn alignment_refusals_say_what_is_wrong() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    refused(
        d,
        &["align", "--solve", "tau,ixy2,ixz2", "--fix", "iy2=1e308"],
        &["--fix", "iy2", "plausible range"],
    );
    let o = rollaxis(d, &["align", "--solve", "tau,iy2,iz2"]);
    if !o.status.success() {
        let err = stderr(&o);
        assert!(!err.contains("0 complex, 0 with"), "{err}");
    }
}
