//! What a sweep's files say about themselves: Parquet compressed with zstd, `status`
//! dictionary-encoded, `rollaxis.*` key-value metadata naming the command, sampling, seed,
//! design and kernel; swept columns in `--vary` order in the file and in the JSON; `--plot`
//! heat maps of a two-parameter grid, refused for other sweeps.

use std::collections::HashMap;
use std::fs::File;

use crate::common::cli::{json, ok, refused};
use parquet::basic::{Compression, Encoding};
use parquet::file::reader::{FileReader, SerializedFileReader};

fn metadata(path: &std::path::Path) -> (HashMap<String, String>, SerializedFileReader<File>) {
    let reader = SerializedFileReader::new(File::open(path).expect("open")).expect("parquet");
    let kv = reader
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .map(|kv| {
            kv.iter()
                .map(|e| (e.key.clone(), e.value.clone().unwrap_or_default()))
                .collect()
        })
        .unwrap_or_default();
    (kv, reader)
}

#[test]
fn parquet_is_compressed_and_says_how_it_was_made() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let args = [
        "sweep",
        "--preset",
        "2",
        "--vary",
        "gz_m3=0.6:1.2",
        "--vary",
        "gy_m3=0.5:1.0",
        "--lhs",
        "500",
        "--seed",
        "11",
        "--out",
        "s.parquet",
    ];
    ok(d, &args);
    let (kv, reader) = metadata(&d.join("s.parquet"));
    assert_eq!(kv["rollaxis.version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(kv["rollaxis.sampling"], "lhs");
    assert_eq!(kv["rollaxis.seed"], "11");
    assert_eq!(kv["rollaxis.designs"], "500");
    assert_eq!(kv["rollaxis.kernel"], "cond_i_example_ii_n4");
    assert_eq!(kv["rollaxis.design_name"], "Example II preset");
    assert_eq!(kv["rollaxis.design_hash"].len(), 16);
    assert!(
        kv["rollaxis.command_line"].ends_with(&args.join(" ")),
        "{}",
        kv["rollaxis.command_line"]
    );
    let schema = reader.metadata().file_metadata().schema_descr();
    let names: Vec<String> = (0..schema.num_columns())
        .map(|i| schema.column(i).name().to_string())
        .collect();
    assert_eq!(&names[..3], ["design", "gz_m3", "gy_m3"]);
    let group = reader.metadata().row_group(0);
    for (i, name) in names.iter().enumerate() {
        let column = group.column(i);
        assert!(
            matches!(column.compression(), Compression::ZSTD(_)),
            "{name}"
        );
        let dictionary = column.encodings().any(|e| e == Encoding::RLE_DICTIONARY);
        assert_eq!(dictionary, name == "status", "{name}");
    }
    // A design file of its own gives another design hash; the same design the same one.
    std::fs::write(
        d.join("stiff.toml"),
        rollaxis::design_file::DEFAULT_DESIGN_TOML.replacen(
            "336e3, 336e3, 840e3",
            "336e3, 336e3, 900e3",
            1,
        ),
    )
    .expect("write");
    let on = |design: &str, out: &str| {
        ok(
            d,
            &[
                "sweep",
                "--kernel",
                "cond_i_example_ii_n4",
                "--design",
                design,
                "--vary",
                "gy_m3=0.5:1.0:3",
                "--out",
                out,
            ],
        );
        metadata(&d.join(out)).0["rollaxis.design_hash"].clone()
    };
    let default_file = d.join("default.toml");
    std::fs::write(&default_file, rollaxis::design_file::DEFAULT_DESIGN_TOML).expect("write");
    assert_ne!(
        on("stiff.toml", "a.parquet"),
        on("default.toml", "b.parquet")
    );
    assert_eq!(
        on("default.toml", "c.parquet"),
        on("default.toml", "b.parquet")
    );
}

#[test]
fn swept_columns_follow_the_vary_order_everywhere() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let text = ok(
        d,
        &[
            "sweep",
            "--preset",
            "2",
            "--vary",
            "gz_m3=0.6:1.2:3",
            "--vary",
            "gy_m3=0.5:1.0:3",
            "--out",
            "s.csv",
            "--top",
            "3",
            "--json",
        ],
    );
    let header = std::fs::read_to_string(d.join("s.csv")).expect("csv");
    assert!(header.starts_with("design,gz_m3,gy_m3,"), "{header}");
    // The JSON text itself (a parsed serde_json map would sort its keys).
    let blocks: Vec<&str> = text.split("\"swept\": {").skip(1).collect();
    assert_eq!(blocks.len(), 3);
    for block in blocks {
        let (z, y) = (block.find("\"gz_m3\""), block.find("\"gy_m3\""));
        assert!(z.is_some() && y.is_some() && z < y, "{block}");
    }
}

#[test]
fn plot_draws_a_two_parameter_grid_and_refuses_other_sweeps() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let r = json(
        d,
        &[
            "sweep",
            "--preset",
            "2",
            "--vary",
            "gy_m3=0.5:1.0:11",
            "--vary",
            "gz_m3=0.6:1.2:9",
            "--score",
            "--bounds",
            "-0.45:0.45",
            "--plot",
            "p.png",
            "--json",
        ],
    );
    assert_eq!(r["plot"].as_str(), Some("p.png"));
    let png = std::fs::read(d.join("p.png")).expect("png");
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let plot = ["--plot", "q.png"];
    let refuse = |extra: &[&str], names: &[&str]| {
        let mut args = vec!["sweep", "--preset", "2"];
        args.extend_from_slice(extra);
        args.extend_from_slice(&plot);
        refused(d, &args, names);
    };
    refuse(&["--vary", "gy_m3=0.5:1.0:11"], &["--plot", "two"]);
    refuse(
        &[
            "--vary",
            "gy_m3=0.5:1.0",
            "--vary",
            "gz_m3=0.6:1.2",
            "--lhs",
            "100",
        ],
        &["--plot"],
    );
    refused(
        d,
        &[
            "sweep",
            "--preset",
            "2",
            "--vary",
            "gy_m3=0.5:1.0:3",
            "--vary",
            "gz_m3=0.6:1.2:3",
            "--plot",
            "q.svg",
        ],
        &["q.svg", ".png"],
    );
}
