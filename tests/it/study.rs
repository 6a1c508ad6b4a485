//! The study runner end to end: grids, Parquet output, determinism across threads and shards,
//! interruption and resume, refusal to overwrite, clear errors.

use crate::common::*;
use arrow_array::{Array, Float64Array, StringArray, UInt64Array};
use std::path::{Path, PathBuf};

fn temp_dir(name: &str) -> Scratch {
    crate::common::temp_dir("study", name)
}

/// A study beside a copy of the A300 file, `cases` = 16 × 16 × `n_speed`.
fn write_study(dir: &Path, n_speed: usize, extra: &str) -> PathBuf {
    std::fs::create_dir_all(dir.join("aircraft")).unwrap();
    std::fs::write(dir.join("aircraft/a300.toml"), aircraft_text("a300.toml")).unwrap();
    let text = format!(
        "[study]\nname = \"t\"\naircraft = \"aircraft/a300.toml\"\n{extra}\n\
         [[axis]]\npath = \"cg.x_over_mac\"\nlinspace = [0.1, 0.55, 16]\n\
         [[axis]]\npath = \"horizontal_tail.volume_ratio\"\nlinspace = [0.5, 1.5, 16]\n\
         [[axis]]\npath = \"flight.speed\"\nlinspace = [80.0, 220.0, {n_speed}]\n"
    );
    let p = dir.join("study.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn run(args: &[&str]) -> std::process::Output {
    let out = stabsweep(args);
    assert!(
        !String::from_utf8_lossy(&out.stderr).contains("panicked"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// All rows of a results folder, sorted by case_id, as (case_id, status, static_margin, dr_damping).
fn read_rows(results: &Path) -> Vec<(u64, String, Option<f64>, Option<f64>)> {
    let files = parquet_files(results);
    let mut rows = Vec::new();
    for f in files {
        for b in read_batches(&f) {
            let id = column::<UInt64Array>(&b, "case_id");
            let st = column::<StringArray>(&b, "status");
            let sm = column::<Float64Array>(&b, "static_margin");
            let dr = column::<Float64Array>(&b, "dr_damping");
            for i in 0..b.num_rows() {
                let opt = |a: &Float64Array| (!a.is_null(i)).then(|| a.value(i));
                rows.push((id.value(i), st.value(i).to_string(), opt(&sm), opt(&dr)));
            }
        }
    }
    rows.sort_by_key(|r| r.0);
    rows
}

#[test]
fn run_writes_every_case_with_values_of_analyze() {
    let dir = temp_dir("basic");
    let study = write_study(&dir, 5, "");
    let out = dir.join("out");
    let text = run_study(&study, &out, &[]);
    assert!(
        text.contains("1280 cases") && text.contains("complete:"),
        "{text}"
    );
    let rows = read_rows(&out.join("results"));
    assert_eq!(rows.len(), 1280);
    assert!(
        rows.iter().enumerate().all(|(i, r)| r.0 == i as u64),
        "case_id 0..N, each once"
    );
    // Spot-check a case against a direct analysis: case 1279 = last of every axis.
    let ac = load(
        &aircraft_text("a300.toml"),
        &[
            "cg.x_over_mac=0.55",
            "horizontal_tail.volume_ratio=1.5",
            "flight.speed=220",
        ],
    );
    let a = analyze(&ac);
    let last = &rows[1279];
    assert!(
        (last.2.unwrap() - a.static_margin).abs() < 1e-12,
        "{:?} vs {}",
        last,
        a.static_margin
    );
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["complete"], true);
    assert_eq!(manifest["cases"], 1280);
    assert_eq!(
        manifest["aircraft_text"].as_str(),
        Some(aircraft_text("a300.toml").as_str()),
        "the aircraft as run"
    );
    let total: u64 = manifest["by_status"]
        .as_object()
        .unwrap()
        .values()
        .map(|v| v.as_u64().unwrap())
        .sum();
    assert_eq!(total, 1280);
    // A complete output is not overwritten without --force.
    let again = run(&[
        "run",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(again.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&again.stderr).contains("use --force"));
    let forced = run(&[
        "run",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--force",
    ]);
    assert!(forced.status.success());
    assert_eq!(read_rows(&out.join("results")), rows);
}

#[test]
fn threads_and_shards_give_the_same_rows() {
    let dir = temp_dir("shards");
    let study = write_study(&dir, 9, "");
    let s = study.to_str().unwrap();
    let (one, two, sharded) = (dir.join("one"), dir.join("two"), dir.join("sharded"));
    assert!(
        run(&[
            "run",
            s,
            "--out",
            one.to_str().unwrap(),
            "--threads",
            "1",
            "--quiet"
        ])
        .status
        .success()
    );
    assert!(
        run(&[
            "run",
            s,
            "--out",
            two.to_str().unwrap(),
            "--threads",
            "2",
            "--quiet"
        ])
        .status
        .success()
    );
    for i in 0..3 {
        let r = run(&[
            "run",
            s,
            "--out",
            sharded.to_str().unwrap(),
            "--shard",
            &format!("{i}/3"),
            "--quiet",
        ]);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        let done = sharded.join("manifest.json").exists();
        assert_eq!(
            done,
            i == 2,
            "the manifest appears with the last shard only"
        );
    }
    let a = read_rows(&one.join("results"));
    assert_eq!(a.len(), 16 * 16 * 9);
    assert_eq!(a, read_rows(&two.join("results")));
    assert_eq!(a, read_rows(&sharded.join("results")));
    // Byte for byte, footers included: each chunk's part file is the same in all three runs.
    let files = parquet_files(&one.join("results"));
    assert!(!files.is_empty());
    for f in files {
        let rel = f.strip_prefix(&one).unwrap();
        let bytes = std::fs::read(&f).unwrap();
        for other in [&two, &sharded] {
            assert!(
                bytes == std::fs::read(other.join(rel)).unwrap(),
                "{} differs in {}",
                rel.display(),
                other.display()
            );
        }
    }
}

/// Starts a run, waits until it has finished two chunks, then stops it with `signal`.
/// Returns whether the run was still going when it was stopped.
fn interrupt(s: &str, out: &Path, signal: i32) -> bool {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_stabsweep"))
        .args([
            "run",
            s,
            "--out",
            out.to_str().unwrap(),
            "--quiet",
            "--threads",
            "1",
        ])
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    while !out.join("_chunks").exists()
        || std::fs::read_dir(out.join("_chunks")).unwrap().count() < 2
    {
        std::thread::sleep(std::time::Duration::from_millis(5));
        if t0.elapsed().as_secs() > 60 || child.try_wait().unwrap().is_some() {
            break;
        }
    }
    // SAFETY: sending a signal to our own child process.
    unsafe {
        libc::kill(child.id() as i32, signal);
    }
    let status = child.wait().unwrap();
    !status.success()
}

#[test]
fn interrupted_run_resumes_to_the_same_result() {
    let dir = temp_dir("resume");
    let study = write_study(&dir, 40, "");
    let s = study.to_str().unwrap();
    let full = dir.join("full");
    assert!(
        run(&["run", s, "--out", full.to_str().unwrap(), "--quiet"])
            .status
            .success()
    );
    let reference = read_rows(&full.join("results"));
    // Ctrl-C (SIGINT) and kill -9 (SIGKILL: no chance to clean up).
    for (name, signal) in [("int", libc::SIGINT), ("kill", libc::SIGKILL)] {
        let cut = dir.join(name);
        let stopped = interrupt(s, &cut, signal);
        if stopped {
            assert!(
                !cut.join("manifest.json").exists(),
                "{name}: an interrupted run must not look complete"
            );
            // Without --resume the folder is refused; with it the run completes.
            let refused = run(&["run", s, "--out", cut.to_str().unwrap(), "--quiet"]);
            assert_eq!(refused.status.code(), Some(1), "{name}");
            assert!(String::from_utf8_lossy(&refused.stderr).contains("--resume"));
        } else {
            eprintln!(
                "{name}: the run finished before it could be stopped; resume is still checked"
            );
        }
        let resumed = run(&[
            "run",
            s,
            "--out",
            cut.to_str().unwrap(),
            "--quiet",
            "--resume",
        ]);
        assert!(
            resumed.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&resumed.stderr)
        );
        assert!(cut.join("manifest.json").exists());
        assert_eq!(reference, read_rows(&cut.join("results")), "{name}");
    }
}

#[test]
fn partitioned_output_uses_hive_folders() {
    let dir = temp_dir("hive");
    let study = write_study(&dir, 3, "partition_by = \"flight.speed\"");
    let out = dir.join("out");
    assert!(
        run(&[
            "run",
            study.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet"
        ])
        .status
        .success()
    );
    let mut parts: Vec<String> = std::fs::read_dir(out.join("results"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    parts.sort();
    assert_eq!(
        parts,
        vec!["flight_speed=150", "flight_speed=220", "flight_speed=80"]
    );
    assert_eq!(read_rows(&out.join("results")).len(), 16 * 16 * 3);
}

/// `--time-write` (every case into memory first, then the part files written from it) writes
/// the same files as a streaming run, byte for byte: every column in one chunk of two batches
/// (2,048 rows each), and partitioned (4 chunks of 16 parts). It says how long the write alone
/// took; both runs' manifests time the write.
#[test]
fn time_write_writes_the_same_files_and_times_the_write() {
    let dir = temp_dir("time-write");
    let all_in_one_chunk = "columns = \"all\"\nchunk_size = 4096";
    for (name, extra) in [
        ("plain", all_in_one_chunk),
        ("hive", "partition_by = \"flight.speed\""),
    ] {
        let study = write_study(&dir.join(name), 16, extra);
        let s = study.to_str().unwrap();
        let (streamed, held) = (dir.join(name).join("streamed"), dir.join(name).join("held"));
        let r = run(&["run", s, "--out", streamed.to_str().unwrap(), "--quiet"]);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        assert!(!String::from_utf8_lossy(&r.stdout).contains("write alone"));
        let r = run(&[
            "run",
            s,
            "--out",
            held.to_str().unwrap(),
            "--quiet",
            "--no-summary",
            "--time-write",
        ]);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        let said = String::from_utf8_lossy(&r.stdout);
        let line = said
            .lines()
            .find(|l| l.starts_with("write alone: "))
            .unwrap_or_else(|| panic!("no write-alone line in {said}"));
        let seconds: f64 = line["write alone: ".len()..]
            .split(' ')
            .next()
            .and_then(|x| x.parse().ok())
            .unwrap_or_else(|| panic!("{line}"));
        assert!(
            seconds > 0.0 && line.contains("MB of Arrow batches"),
            "{line}"
        );
        let files = parquet_files(&streamed.join("results"));
        assert_eq!(files.len(), if name == "plain" { 1 } else { 4 * 16 });
        assert_eq!(files.len(), parquet_files(&held.join("results")).len());
        for f in files {
            let rel = f.strip_prefix(&streamed).unwrap();
            assert!(
                std::fs::read(&f).unwrap() == std::fs::read(held.join(rel)).unwrap(),
                "{name}: {} differs",
                rel.display()
            );
        }
        for out in [&streamed, &held] {
            let m: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap())
                    .unwrap();
            let (all, write) = (
                m["compute_seconds"].as_f64().unwrap(),
                m["write_seconds"].as_f64().unwrap(),
            );
            assert!(
                0.0 < write && write < all,
                "{}: {write} of {all} s",
                out.display()
            );
            assert_eq!(m["by_status"], {
                let s: serde_json::Value = serde_json::from_str(
                    &std::fs::read_to_string(streamed.join("manifest.json")).unwrap(),
                )
                .unwrap();
                s["by_status"].clone()
            });
        }
    }
    // A table far beyond the memory (1e10 cases, the most a study may have: 3.7 TiB) is
    // refused before the output folder is touched, even with --force.
    let kept = dir.join("plain").join("streamed");
    let huge = dir.join("huge.toml");
    std::fs::write(
        &huge,
        format!(
            "[study]\nname = \"huge\"\naircraft = \"{}\"\n\
             [[axis]]\npath = \"cg.x_over_mac\"\nlinspace = [0.1, 0.45, 10000]\n\
             [[axis]]\npath = \"horizontal_tail.volume_ratio\"\nlinspace = [0.6, 1.5, 10000]\n\
             [[axis]]\npath = \"flight.speed\"\nlinspace = [90.0, 230.0, 100]\n",
            aircraft_path("a300.toml").display()
        ),
    )
    .unwrap();
    let r = run(&[
        "run",
        huge.to_str().unwrap(),
        "--out",
        kept.to_str().unwrap(),
        "--force",
        "--time-write",
    ]);
    let said = String::from_utf8_lossy(&r.stderr);
    assert!(
        !r.status.success() && said.contains("--time-write") && said.contains("GiB"),
        "{said}"
    );
    assert!(
        kept.join("manifest.json").exists(),
        "the last result was removed"
    );
}

#[test]
fn bad_studies_and_folders_give_clear_errors() {
    let dir = temp_dir("bad");
    let study = write_study(&dir, 3, "");
    let text = std::fs::read_to_string(&study).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        text.replace("path = \"cg.x_over_mac\"", "path = \"cg.x_over_mc\"")
            .replace("linspace = [80.0, 220.0, 3]", "linspace = [80.0, 900.0, 3]"),
    )
    .unwrap();
    let r = run(&["check", bad.to_str().unwrap()]);
    assert_eq!(r.status.code(), Some(2));
    let e = String::from_utf8_lossy(&r.stderr);
    assert!(
        e.contains(
            "bad.toml:6: `axis[0].path`: `cg.x_over_mc`: unknown key; did you mean `cg.x_over_mac`?"
        ),
        "{e}"
    );
    assert!(e.contains("bad.toml:13: `axis[2].linspace`: 900 is out of range for `flight.speed`; allowed 1 < value ≤ 700 m/s"), "{e}");
    // An unwritable output folder is an error with the path, not a panic.
    let r = run(&[
        "run",
        study.to_str().unwrap(),
        "--out",
        "/dev/null/x",
        "--quiet",
    ]);
    assert_eq!(r.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&r.stderr).contains("/dev/null/x"));
    let r = run(&["run", study.to_str().unwrap(), "--shard", "3/3", "--quiet"]);
    assert_eq!(r.status.code(), Some(2));
    // check prints the case count and the columns.
    let ok = run(&["check", study.to_str().unwrap()]);
    let t = String::from_utf8_lossy(&ok.stdout);
    assert!(
        t.contains("cases: 768 = 16 × 16 × 3")
            && t.contains("columns (")
            && t.contains("estimated run time"),
        "{t}"
    );
}

/// What is written is what `schemas/results.json` says (names, types, units).
#[test]
fn written_schema_matches_schemas_results_json() {
    let committed: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root().join("schemas/results.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(committed.to_string(), serde_json::from_str::<serde_json::Value>(&stabsweep::study::columns::results_schema_json()).unwrap().to_string(), "schemas/results.json is stale: run `cargo run -- schema`");
    let dir = temp_dir("schema");
    let study = write_study(&dir, 3, "columns = \"all\"");
    let out = dir.join("out");
    assert!(
        run(&[
            "run",
            study.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet"
        ])
        .status
        .success()
    );
    let f = std::fs::File::open(out.join("results/part-000000.parquet")).unwrap();
    let b = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(f).unwrap();
    let schema = b.schema().clone();
    let kv: Vec<String> = b
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .unwrap()
        .iter()
        .map(|k| k.key.clone())
        .collect();
    for k in [
        "stabsweep.study",
        "stabsweep.study_hash",
        "stabsweep.version",
        "stabsweep.schema_version",
        "stabsweep.lateral_convention",
    ] {
        assert!(kv.contains(&k.to_string()), "file metadata {k}");
    }
    let cols = committed["columns"].as_array().unwrap();
    let axis_cols = [
        "cg_x_over_mac",
        "horizontal_tail_volume_ratio",
        "flight_speed",
    ];
    let written: Vec<&arrow_schema::Field> = schema
        .fields()
        .iter()
        .map(|f| f.as_ref())
        .filter(|f| !axis_cols.contains(&f.name().as_str()))
        .collect();
    assert_eq!(written.len(), cols.len());
    for (f, c) in written.iter().zip(cols) {
        assert_eq!(f.name(), c["name"].as_str().unwrap());
        assert_eq!(
            format!("{:?}", f.data_type()),
            c["arrow_type"].as_str().unwrap(),
            "{}",
            f.name()
        );
        assert_eq!(
            f.metadata().get("unit").map(String::as_str),
            c["unit"].as_str(),
            "{}",
            f.name()
        );
    }
}

/// `analyses = ["static"]` leaves the chapter-4 columns out of the default set.
#[test]
fn analyses_select_result_groups() {
    let dir = temp_dir("analyses");
    let study = write_study(&dir, 3, "analyses = [\"static\"]");
    let out = run(&["check", study.to_str().unwrap()]);
    let t = String::from_utf8_lossy(&out.stdout);
    let cols = t.lines().find(|l| l.starts_with("columns")).unwrap();
    assert!(
        cols.contains("static_margin")
            && !cols.contains("sp_omega0")
            && !cols.contains("level_overall"),
        "{cols}"
    );
    let dyn_only = write_study(&dir.join("d"), 3, "analyses = [\"dynamics\"]");
    let t =
        String::from_utf8_lossy(&run(&["check", dyn_only.to_str().unwrap()]).stdout).to_string();
    let cols = t.lines().find(|l| l.starts_with("columns")).unwrap();
    assert!(
        !cols.contains("static_margin") && cols.contains("sp_omega0") && cols.contains("speed"),
        "{cols}"
    );
}

/// Every output column, read by the collector's typed accessors, equals the key of the
/// serialized record (`analyze --json`): the accessor table is checked against the one
/// definition of the keys and their values. Covers all three shipped aircraft at low and high
/// speed (so that optional values are both present and null), every column of `columns = "all"`.
#[test]
fn collector_columns_equal_the_serialized_record() {
    use arrow_array::cast::AsArray;
    use arrow_array::types::UInt32Type;
    use arrow_array::{BooleanArray, DictionaryArray, UInt8Array};
    use stabsweep::study::columns::{Rows, arrow_schema, columns};
    let study = stabsweep::study::Study::parse(
        "[study]\nname = \"c\"\naircraft = \"a300.toml\"\ncolumns = \"all\"\n\
         [[axis]]\npath = \"flight.speed\"\nvalues = [60.0]\n",
        "c.toml",
    )
    .unwrap();
    let cols = columns(&study).unwrap();
    let schema = arrow_schema(&cols, Default::default());
    let mut analyses = Vec::new();
    for name in ["a300.toml", "cessna172.toml", "learjet24.toml"] {
        for speed in [45.0, 120.0, 230.0] {
            let ac = load(&aircraft_text(name), &[&format!("flight.speed={speed}")]);
            if let Ok(a) = stabsweep::analysis::analyze(
                &ac,
                stabsweep::analysis::Condition {
                    speed,
                    altitude: ac.flight.altitude,
                },
            ) {
                analyses.push((format!("{name} at {speed} m/s"), a));
            }
        }
    }
    assert!(analyses.len() >= 6, "too few analyses: {}", analyses.len());
    let mut rows = Rows::new(&cols, schema, 1, None, 16).unwrap();
    let axis = stabsweep::aircraft::setter::AxisValue::Number(60.0);
    // 150 rows in two batches (more than a record tile of 64, and a partial one at each end),
    // every seventh a failed case (no analysis: all outputs null), the others cycling through
    // the analyses.
    let plan: Vec<Option<usize>> = (0..150)
        .map(|r| (r % 7 != 3).then_some(r % analyses.len()))
        .collect();
    let mut batches = Vec::new();
    for (r, k) in plan.iter().enumerate() {
        let a = k.map(|k| &analyses[k].1);
        rows.push(r as u64, "ok", None, &[&axis], a);
        if r == 99 {
            batches.push(rows.finish().unwrap());
        }
    }
    batches.push(rows.finish().unwrap());
    assert_eq!(batches[0].num_rows() + batches[1].num_rows(), plan.len());
    let jsons: Vec<serde_json::Value> = analyses
        .iter()
        .map(|(_, a)| serde_json::to_value(a).unwrap())
        .collect();
    let (mut nulls, mut values) = (0, 0);
    for (row, k) in plan.iter().enumerate() {
        let (batch, r) = if row < 100 {
            (&batches[0], row)
        } else {
            (&batches[1], row - 100)
        };
        let Some(k) = *k else {
            for c in &cols[4..] {
                let arr = batch.column_by_name(&c.name).unwrap();
                assert!(arr.is_null(r), "column {} of failed row {row}", c.name);
            }
            continue;
        };
        let (what, json) = (&analyses[k].0, &jsons[k]);
        for c in &cols[4..] {
            // Matrices are `<key>_<i>_<j>` of a nested array.
            let expected = json.get(&c.name).cloned().unwrap_or_else(|| {
                let (key, ij) = ["a_long", "b_long", "a_lat", "b_lat"]
                    .iter()
                    .find_map(|k| Some((*k, c.name.strip_prefix(k)?.strip_prefix('_')?)))
                    .unwrap_or_else(|| panic!("column {} is not a record key", c.name));
                let (i, j) = ij.split_once('_').unwrap();
                json[key][i.parse::<usize>().unwrap()][j.parse::<usize>().unwrap()].clone()
            });
            let arr = batch.column_by_name(&c.name).unwrap();
            let got: serde_json::Value = if arr.is_null(r) {
                nulls += 1;
                serde_json::Value::Null
            } else if let Some(x) = arr.as_any().downcast_ref::<Float64Array>() {
                serde_json::json!(x.value(r))
            } else if let Some(x) = arr.as_any().downcast_ref::<UInt8Array>() {
                serde_json::json!(x.value(r))
            } else if let Some(x) = arr.as_any().downcast_ref::<BooleanArray>() {
                serde_json::json!(x.value(r))
            } else if let Some(x) = arr.as_any().downcast_ref::<DictionaryArray<UInt32Type>>() {
                // Texts are collected dictionary-coded: the row's index into the batch's texts.
                let texts = x.values().as_string::<i32>();
                serde_json::json!(texts.value(x.keys().value(r) as usize))
            } else {
                panic!("column {} is of type {}", c.name, arr.data_type());
            };
            values += 1;
            let expected = match expected {
                // Lists are written as one `; `-joined text.
                serde_json::Value::Array(items) => serde_json::json!(
                    items
                        .iter()
                        .map(|s| s.as_str().unwrap().to_string())
                        .collect::<Vec<_>>()
                        .join("; ")
                ),
                e => e,
            };
            assert_eq!(got, expected, "column {} of {what}", c.name);
        }
    }
    assert!(cols.len() > 280, "{} columns", cols.len());
    assert!(
        nulls > 0 && nulls < values,
        "{nulls} nulls of {values} values"
    );
}

/// `check`'s output-size estimate, measured on blocks of the grid encoded as the runner
/// encodes them, agrees with the size of the files the run writes (within 25 %: the sample
/// is 8 blocks of consecutive cases, the run one file per chunk).
#[test]
fn check_estimates_the_output_size_from_a_measured_sample() {
    let dir = temp_dir("estimate");
    // 16 × 16 × 64 = 16,384 cases in chunks of 4,096: four part files.
    let study = write_study(&dir, 64, "chunk_size = 4096");
    let out = dir.join("out");
    run_study(&study, &out, &["--no-summary"]);
    let written: u64 = parquet_files(&out.join("results"))
        .iter()
        .map(|f| std::fs::metadata(f).unwrap().len())
        .sum();
    let ls = stabsweep::cli::load_study(&study).unwrap();
    let cost = stabsweep::study::runner::sample_cost(&ls.study, &ls.aircraft, 4, 1024).unwrap();
    assert_eq!((cost.cases, cost.failed), (4096, 0));
    let estimate = cost.output_bytes(&ls.study);
    let ratio = estimate / written as f64;
    eprintln!("estimated {estimate:.0} B, written {written} B");
    assert!(
        (0.75..1.25).contains(&ratio),
        "estimated {estimate:.0} B, written {written} B"
    );
    assert!(cost.footer_bytes > 0 && cost.seconds_per_case > 0.0);
    // The estimate is what `check` prints.
    let t = String::from_utf8_lossy(&run(&["check", study.to_str().unwrap()]).stdout).to_string();
    assert!(
        t.contains("estimated output: ~") && t.contains("measured on 16384 cases"),
        "{t}"
    );
}
