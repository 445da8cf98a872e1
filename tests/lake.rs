//! The lake and the cache: reuse and invalidation, crashes, concurrent runs, claims, identical bytes, readers in other languages.

use crate::support::*;

/// A second run recomputes nothing and rewrites no lake file; changing one
/// parameter recomputes exactly the nodes downstream of it, and `plan` says
/// why.
#[test]
fn cache_reuse_and_explained_invalidation() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "q.yaml", |t| t);
    let o = run_in(dir.path(), &["run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (computed, cached) = counts(&o);
    assert_eq!(cached, 0);
    let before: Vec<(PathBuf, std::time::SystemTime)> = lake_files(&dir.path().join("data"))
        .into_iter()
        .map(|p| (p.clone(), p.metadata().unwrap().modified().unwrap()))
        .collect();
    let o = run_in(dir.path(), &["run", exp.to_str().unwrap()]);
    assert_eq!(counts(&o), (0, computed));
    for (p, t) in &before {
        assert_eq!(
            p.metadata().unwrap().modified().unwrap(),
            *t,
            "{} rewritten",
            p.display()
        );
    }

    // Change the controller's count rule: only evaluate, the aggregates and
    // the recordings (which re-simulate) depend on it.
    let exp2 = write_quick_variant(dir.path(), "q.yaml", |t| {
        t + "controller:\n  count_rule: 300\n"
    });
    let o = run_in(dir.path(), &["plan", exp2.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let plan: Value = serde_json::from_slice(&o.stdout).unwrap();
    let stale: Vec<&Value> = plan["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|n| !n["cached"].as_bool().unwrap())
        .collect();
    let stages: Vec<&str> = stale.iter().map(|n| n["stage"].as_str().unwrap()).collect();
    assert!(
        stages.iter().all(|s| [
            "evaluate",
            "tables",
            "controllers",
            "record",
            "report",
            "figures",
            "html"
        ]
        .contains(s)),
        "{stages:?}"
    );
    assert_eq!(stages.iter().filter(|s| **s == "evaluate").count(), 2);
    let why = stale.iter().find(|n| n["stage"] == "evaluate").unwrap()["reasons"].to_string();
    assert!(
        why.contains("parameter controller.count_rule changed 335 → 300"),
        "{why}"
    );
    let why = stale.iter().find(|n| n["stage"] == "tables").unwrap()["reasons"].to_string();
    assert!(
        why.contains("input evaluate@") && why.contains("changed"),
        "{why}"
    );
    let o = run_in(dir.path(), &["run", exp2.to_str().unwrap()]);
    assert_eq!(counts(&o).0, stale.len(), "{}", stderr(&o));
}

/// Starts `susplab run` on `exp` in `dir`, held at the test pause point
/// after `after` finished nodes; returns the child and the release file.
fn run_paused(dir: &Path, exp: &Path, after: usize, jobs: &str) -> (std::process::Child, PathBuf) {
    let release = dir.join(format!("release-{after}"));
    let child = bin()
        .current_dir(dir)
        .env("SUSPLAB_TEST_PAUSE_AFTER", after.to_string())
        .env("SUSPLAB_TEST_PAUSE_FILE", &release)
        .args([
            "--data",
            "data",
            "-q",
            "run",
            exp.to_str().unwrap(),
            "--jobs",
            jobs,
        ])
        .spawn()
        .unwrap();
    let mut marker = release.clone().into_os_string();
    marker.push(".paused");
    let t0 = std::time::Instant::now();
    while !Path::new(&marker).exists() {
        assert!(
            t0.elapsed().as_secs() < 120,
            "the run never reached its pause point"
        );
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    (child, release)
}

/// `kill -9` midway, then a rerun: it completes, reuses every node finished
/// before the kill, and no lake file is partial. The run is held at a pause
/// point, so the kill always hits a running process (no race).
#[test]
fn kill_nine_midway_loses_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "k.yaml", |t| {
        t.replace("seed: [0, 1]", "seed: {count: 6}")
    });
    let data = dir.path().join("data");
    let (mut child, _release) = run_paused(dir.path(), &exp, 5, "2");
    unsafe {
        libc_kill(child.id() as i32, 9);
    }
    let status = child.wait().unwrap();
    assert!(!status.success(), "killed while paused");
    let mut finished = 0;
    for p in lake_files(&data) {
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        if name.starts_with('.') {
            continue; // a temporary file, never under a final name
        }
        if name.ends_with(".parquet") {
            Lake::read_path(&p).unwrap_or_else(|e| panic!("partial file under a final name: {e}"));
            if name.len() == 64 + ".parquet".len() {
                finished += 1;
            }
        }
    }
    assert!(finished >= 5, "{finished} nodes finished before the kill");
    let o = run_in(dir.path(), &["run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (_, cached) = counts(&o);
    assert_eq!(cached, finished, "every finished node is reused");
    // The killed run's claims were taken over at once (same host, dead pid).
}

/// `gc` while the thesis experiment (two seeds) is running: nothing the
/// run made or will make is deleted, an unrelated orphan is, and the run
/// finishes with results identical to an undisturbed run.
#[test]
fn gc_during_a_running_experiment() {
    let thesis = |d: &Path| {
        let text = std::fs::read_to_string(repo().join("experiments/thesis.yaml")).unwrap();
        let p = d.join("thesis.yaml");
        std::fs::write(&p, text.replace("seed: {count: 20}", "seed: {count: 2}")).unwrap();
        p
    };
    let quiet = tempfile::tempdir().unwrap();
    let exp = thesis(quiet.path());
    let o = run_in(quiet.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));

    let dir = tempfile::tempdir().unwrap();
    let exp = thesis(dir.path());
    std::fs::create_dir_all(dir.path().join("data/lake/road")).unwrap();
    let orphan = dir
        .path()
        .join("data/lake/road")
        .join(format!("{}.parquet", "0".repeat(64)));
    std::fs::write(&orphan, b"x").unwrap();
    let (mut child, release) = run_paused(dir.path(), &exp, 12, "2");
    let o = run_in(dir.path(), &["gc"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let gc_out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(!orphan.exists(), "the orphan is collected: {gc_out}");
    assert!(
        gc_out.contains("freed 1 files"),
        "only the orphan goes: {gc_out}"
    );
    std::fs::write(&release, b"").unwrap();
    assert!(child.wait().unwrap().success());
    let name = "thesis";
    let a = content_hashes(&quiet.path().join("data/experiments").join(name));
    let b = content_hashes(&dir.path().join("data/experiments").join(name));
    assert!(a.len() > 20, "{} tables", a.len());
    assert_eq!(a, b);
}

/// A node that fails does not stop independent branches: they finish and
/// are cached; the run exits 1 and lists every failed and skipped node.
#[test]
fn failures_do_not_stop_independent_branches() {
    let dir = tempfile::tempdir().unwrap();
    // No design can keep RMS suspension deflection under 0.1 mm on road D.
    let exp = write_quick_variant(dir.path(), "f.yaml", |t| {
        t + "selection:\n  rules:\n    - {class: D, targets: [min, ignore, min, ignore], max_suspension_rms_m: 0.0001, combine: max}\n    - {class: C, targets: [ignore, ignore, min, !near 0.333], weights: [0, 0, 1, 1]}\n    - {class: B, targets: [!near 0.667, !near 0.333, min, !near 0.667], weights: [1, 0.5, 0.5, 1]}\n    - {class: A, targets: [max, min, ignore, max]}\n"
    });
    let o = run_in(dir.path(), &["run", exp.to_str().unwrap()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("selection: no design of the 504.5 kg Pareto set satisfies the class D rule"),
        "{e}"
    );
    for skipped in [
        "thresholds: skipped",
        "evaluate/504.5kg_short_s0: skipped",
        "tables: skipped",
        "report: skipped",
        // The Pareto figures mark the selected designs.
        "figures: skipped",
    ] {
        assert!(e.contains(skipped), "{skipped} in {e}");
    }
    // The branches that do not need the selection finished and are cached.
    let plan = String::from_utf8_lossy(
        &run_in(dir.path(), &["plan", "--verbose", exp.to_str().unwrap()]).stdout,
    )
    .into_owned();
    for done in [
        "road/short_s0",
        "road/short_s1",
        "grid/504.5kg",
        "pareto/504.5kg",
        "ga_quality/504.5kg",
        "invariance",
    ] {
        assert!(
            plan.lines()
                .any(|l| l.starts_with("  cached") && l.split_whitespace().nth(2) == Some(done)),
            "{done} cached:\n{plan}"
        );
    }
    let o = run_in(dir.path(), &["status"]);
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("quick: failed"),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
}

/// Same experiment, same seeds: byte-identical Parquet files (this writer
/// puts no timestamps in them).
#[test]
fn same_inputs_same_bytes() {
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    for d in [&a, &b] {
        let exp = write_quick_variant(d.path(), "q.yaml", |t| t);
        assert!(
            run_in(d.path(), &["-q", "run", exp.to_str().unwrap()])
                .status
                .success()
        );
    }
    let fa = lake_files(&a.path().join("data"));
    let fb = lake_files(&b.path().join("data"));
    assert_eq!(fa.len(), fb.len());
    let mut compared = 0;
    for (x, y) in fa.iter().zip(&fb) {
        assert_eq!(x.file_name(), y.file_name());
        if x.extension().is_some_and(|e| e == "parquet" || e == "md") {
            assert_eq!(
                std::fs::read(x).unwrap(),
                std::fs::read(y).unwrap(),
                "{}",
                x.display()
            );
            compared += 1;
        }
    }
    assert!(compared > 10);
}

/// The `.rrd` recordings decode back with rerun's own reader to the number
/// of rows logged: 100 Hz over the 60 s quick course.
#[test]
fn recordings_decode_to_rows_logged() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "q.yaml", |t| t);
    assert!(
        run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()])
            .status
            .success()
    );
    let rrd = dir
        .path()
        .join("data/experiments/quick/rrd/504.5kg_short_s0.rrd");
    let counts = susplab::recording::rrd_row_counts(&rrd).unwrap();
    for e in [
        "road/elevation",
        "passive/sprung_accel",
        "semi_active/sprung_accel",
        "semi_active/controller_state",
        "passive/tire_deflection",
    ] {
        assert_eq!(counts.get(e).copied(), Some(6000), "{e}: {counts:?}");
    }
    // Named after the run; one panel per signal with both cars, the road last.
    let layout = susplab::recording::rrd_layout(&rrd).unwrap();
    assert_eq!(layout.recording_name.as_deref(), Some("504.5kg_short_s0"));
    let titles: Vec<&str> = layout.views.iter().map(|v| v.title.as_str()).collect();
    assert_eq!(titles[0], "sprung_accel");
    assert_eq!(
        layout.views[0].series,
        ["passive/sprung_accel", "semi_active/sprung_accel"]
    );
    assert_eq!(titles.last(), Some(&"road"));
    assert!(layout.linked_time_axes);
}

/// Python readers: every stable name reads with polars and pandas
/// (pyarrow), provenance included. Needs `pip install polars pandas
/// pyarrow` (done by `.ci/run`).
#[test]
fn python_reads_the_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "q.yaml", |t| t);
    assert!(
        run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()])
            .status
            .success()
    );
    let o = Command::new("python3")
        .arg(repo().join("tests/python/read_lake.py"))
        .arg(dir.path().join("data"))
        .output()
        .expect("python3 on PATH");
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{out}\n{}", stderr(&o));
    assert!(out.contains(" passed, 0 failed"), "{out}");
}

/// `run --node` (what a batch job runs) keeps its claim alive while its
/// node runs: held at the test pause point for six leases, the claim is
/// still live, then the node finishes and its claim is gone.
#[test]
fn run_node_renews_its_claim_while_it_runs() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "q.yaml", |t| t);
    let release = Release(dir.path().join("release"));
    let mut child = bin()
        .current_dir(dir.path())
        .env("SUSPLAB_LEASE_S", "0.5")
        .env("SUSPLAB_TEST_PAUSE_NODE", "grid/504.5kg")
        .env("SUSPLAB_TEST_PAUSE_FILE", &release.0)
        .args(["--data", "data", "-q", "run", exp.to_str().unwrap()])
        .args(["--node", "grid/504.5kg"])
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    while !dir.path().join("release.paused").exists() {
        assert!(t0.elapsed().as_secs() < 60, "never paused");
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    std::thread::sleep(std::time::Duration::from_secs(3));
    let claims: Vec<PathBuf> = std::fs::read_dir(dir.path().join("data/claims"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "claim"))
        .collect();
    assert_eq!(claims.len(), 1, "{claims:?}");
    let info: Value = serde_json::from_slice(&std::fs::read(&claims[0]).unwrap()).unwrap();
    let now_ms = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .as_millis() as u64;
    assert!(
        info["expires_unix_ms"].as_u64().unwrap() > now_ms,
        "lease lapsed while the node ran: {info}"
    );
    drop(release);
    assert!(child.wait().unwrap().success());
    assert!(!claims[0].exists(), "claim released");
}

/// A truncated lake file is reported by `plan` and recomputed by `run`;
/// `run --node KEY` recomputes exactly one node whose inputs are present.
#[test]
fn corrupt_files_are_recomputed_and_single_nodes_run() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "q.yaml", |t| t);
    assert!(
        run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()])
            .status
            .success()
    );
    let plan: Value = serde_json::from_slice(
        &run_in(dir.path(), &["plan", exp.to_str().unwrap(), "--json"]).stdout,
    )
    .unwrap();
    let node = |stage: &str| {
        plan["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .find(|n| n["stage"] == stage)
            .unwrap()
            .clone()
    };
    let road = node("road");
    let path = dir
        .path()
        .join("data/lake/road")
        .join(format!("{}.parquet", road["key"].as_str().unwrap()));
    let bytes = std::fs::read(&path).unwrap();
    std::fs::write(&path, &bytes[..bytes.len() / 2]).unwrap();
    let o = run_in(dir.path(), &["plan", "--verbose", exp.to_str().unwrap()]);
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(s.contains("corrupt"), "{s}");
    let o = run_in(dir.path(), &["run", exp.to_str().unwrap()]);
    assert_eq!(counts(&o).0, 1, "{}", stderr(&o));
    Lake::read_path(&path).unwrap();
    assert_eq!(
        std::fs::read(&path).unwrap(),
        bytes,
        "recomputed bytes equal the original"
    );

    let eval = node("evaluate");
    let key = eval["key"].as_str().unwrap();
    let epath = dir
        .path()
        .join("data/lake/evaluate")
        .join(format!("{key}.parquet"));
    std::fs::remove_file(&epath).unwrap();
    let o = run_in(
        dir.path(),
        &["run", exp.to_str().unwrap(), "--node", &key[..16]],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(counts(&o).0, 1);
    assert!(epath.exists());
    let o = run_in(
        dir.path(),
        &["run", exp.to_str().unwrap(), "--node", "ffffffffffff"],
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("0 nodes match"));
}

/// Two runs of the same experiment at once on one data folder: both
/// succeed, and every lake file is whole and identical to a lone run's.
#[test]
fn concurrent_runs_do_not_clobber() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "q.yaml", |t| t);
    let spawn = || {
        bin()
            .current_dir(dir.path())
            .args(["--data", "data", "-q", "run", exp.to_str().unwrap()])
            .spawn()
            .unwrap()
    };
    let (mut a, mut b) = (spawn(), spawn());
    assert!(a.wait().unwrap().success() && b.wait().unwrap().success());
    let lone = tempfile::tempdir().unwrap();
    let exp2 = write_quick_variant(lone.path(), "q.yaml", |t| t);
    assert!(
        run_in(lone.path(), &["-q", "run", exp2.to_str().unwrap()])
            .status
            .success()
    );
    let (x, y) = (
        lake_files(&dir.path().join("data")),
        lake_files(&lone.path().join("data")),
    );
    assert_eq!(
        x.iter().map(|p| p.file_name()).collect::<Vec<_>>(),
        y.iter().map(|p| p.file_name()).collect::<Vec<_>>()
    );
    for (p, q) in x.iter().zip(&y) {
        if p.extension().is_some_and(|e| e == "parquet") {
            assert_eq!(
                std::fs::read(p).unwrap(),
                std::fs::read(q).unwrap(),
                "{}",
                p.display()
            );
        }
    }
}

unsafe extern "C" {
    #[link_name = "kill"]
    fn libc_kill(pid: i32, sig: i32) -> i32;
}

/// `gc` never deletes on doubt: with a manifest that is garbage, truncated,
/// empty or another experiment's, or a claim that does not read, `gc` and
/// `gc --dry-run` delete nothing and name the file; `status` lists the
/// experiment as unreadable. With the manifest restored, `gc` runs.
#[test]
fn gc_deletes_nothing_on_doubt() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "q.yaml", |t| t);
    let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let data = dir.path().join("data");
    let manifest = data.join("experiments/quick/manifest.json");
    let good = std::fs::read(&manifest).unwrap();
    let before = lake_files(&data);
    assert!(before.len() > 10);
    // A second experiment's files are what gc would remove if it guessed.
    let other = write_quick_variant(dir.path(), "o.yaml", |t| {
        t.replace("name: quick", "name: other")
            .replace("seed: [0, 1]", "seed: [7]")
            .replace("rrd_seeds: [0]", "rrd_seeds: [7]")
    });
    let o = run_in(dir.path(), &["-q", "run", other.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let before = lake_files(&data);
    let cases: [(&str, &[u8]); 4] = [
        ("garbage", b"\x00\x01 not json"),
        ("truncated", &good[..good.len() / 2]),
        ("empty", b""),
        (
            "another experiment",
            br#"{"experiment": "someone_else", "nodes": {}}"#,
        ),
    ];
    for (what, bytes) in cases {
        std::fs::write(&manifest, bytes).unwrap();
        for args in [&["gc", "--dry-run"][..], &["gc"][..]] {
            let o = run_in(dir.path(), args);
            let e = stderr(&o);
            assert!(!o.status.success(), "{what}: {args:?} succeeded");
            assert!(e.contains("gc deletes nothing"), "{what}: {e}");
            assert!(e.contains("quick/manifest.json"), "{what}: {e}");
            assert_eq!(lake_files(&data), before, "{what}: {args:?} deleted files");
        }
        let o = run_in(dir.path(), &["status"]);
        let out = String::from_utf8_lossy(&o.stdout);
        assert!(out.contains("quick: manifest unreadable"), "{what}: {out}");
        assert!(out.contains("other: complete"), "{what}: {out}");
    }
    std::fs::write(&manifest, &good).unwrap();
    // A claim that does not read.
    let claims = data.join("claims");
    std::fs::create_dir_all(&claims).unwrap();
    let bad = claims.join("0123abcd.claim");
    std::fs::write(&bad, b"{ torn").unwrap();
    let o = run_in(dir.path(), &["gc"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("0123abcd.claim"), "{}", stderr(&o));
    assert_eq!(lake_files(&data), before);
    std::fs::remove_file(&bad).unwrap();
    // Nothing in doubt: gc runs, and both experiments' files stay live.
    let o = run_in(dir.path(), &["gc"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(lake_files(&data), before);
}

/// Rewrites the lake file at `path` with one value of its first `f64`
/// column changed and its footer metadata (provenance, content hash) kept:
/// a file whose values were tampered with.
fn tamper(path: &Path) {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use susplab::table::{ColumnData, Table};
    let reader = SerializedFileReader::new(std::fs::File::open(path).unwrap()).unwrap();
    let kv: Vec<_> = reader
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .cloned()
        .unwrap_or_default()
        .into_iter()
        .filter(|k| k.key != "ARROW:schema")
        .collect();
    let (t, _, _) = Lake::read_path(path).unwrap();
    let mut cols = t.into_columns();
    let c = cols
        .iter_mut()
        .find(|c| matches!(c.data, ColumnData::F64(_)))
        .expect("an f64 column");
    if let ColumnData::F64(v) = &mut c.data {
        v[0] += 1.0;
    }
    let batch = Table::from_columns(cols)
        .unwrap()
        .to_record_batch()
        .unwrap();
    let props = parquet::file::properties::WriterProperties::builder()
        .set_key_value_metadata(Some(kv))
        .build();
    let real = std::fs::canonicalize(path).unwrap();
    let mut w = parquet::arrow::ArrowWriter::try_new(
        std::fs::File::create(&real).unwrap(),
        batch.schema(),
        Some(props),
    )
    .unwrap();
    w.write(&batch).unwrap();
    w.close().unwrap();
}

/// Verification on use: a lake file whose values were changed but whose
/// metadata was kept passes `plan` (footers only), fails `susplab verify`,
/// and is recomputed by the next `run`, which says so; afterwards every
/// table is what it was and `verify` passes.
#[test]
fn tampered_lake_files_are_detected_and_recomputed() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "q.yaml", |t| t);
    let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/quick");
    let before = content_hashes(&out);
    let o = run_in(dir.path(), &["verify"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stdout));
    let target = out.join("tables_4.parquet");
    tamper(&target);
    // The footer still claims the old content.
    let o = run_in(dir.path(), &["plan", exp.to_str().unwrap()]);
    assert!(o.status.success());
    let o = run_in(dir.path(), &["verify"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(1), "{text}");
    assert!(
        text.contains("FAILED") && text.contains("1 failed"),
        "{text}"
    );
    let o = run_in(dir.path(), &["run", exp.to_str().unwrap()]);
    let e = stderr(&o);
    assert!(o.status.success(), "{e}");
    assert!(e.contains("recomputed tables"), "{e}");
    assert!(e.contains("failed verification"), "{e}");
    assert_eq!(content_hashes(&out), before);
    let o = run_in(dir.path(), &["verify"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stdout));
}

/// A read-only data folder still serves: with `data/` bind-mounted
/// read-only (a user and mount namespace, `unshare -rm`, so that root's
/// permission bypass does not hide it), a fully cached `run` and `report`
/// exit 0 and say that the manifest could not be updated; a run that has
/// something to compute fails.
#[test]
fn a_cached_run_on_a_read_only_data_folder_succeeds() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "q.yaml", |t| t);
    let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let other = write_quick_variant(dir.path(), "o.yaml", |t| {
        t.replace("seed: [0, 1]", "seed: [5]")
    });
    let data = dir.path().join("data");
    let bin = env!("CARGO_BIN_EXE_susplab");
    let script = format!(
        "set -u; mount --bind {d} {d} && mount -o remount,bind,ro {d} || exit 90; \
         touch {d}/probe 2>/dev/null && echo WRITABLE; \
         {bin} -q --data {d} run {e}; echo run=$?; \
         {bin} -q --data {d} report {e}; echo report=$?; \
         {bin} -q --data {d} run {o}; echo fresh=$?",
        d = data.display(),
        e = exp.display(),
        o = other.display()
    );
    let o = Command::new("unshare")
        .args(["-rm", "sh", "-c", &script])
        .current_dir(dir.path())
        .output()
        .expect("unshare (util-linux) runs");
    let out = String::from_utf8_lossy(&o.stdout);
    let err = stderr(&o);
    assert_ne!(
        o.status.code(),
        Some(90),
        "read-only bind mount failed: {err}"
    );
    assert!(
        !out.contains("WRITABLE"),
        "the data folder was not read-only"
    );
    assert!(out.contains("run=0"), "{out}\n{err}");
    assert!(out.contains("report=0"), "{out}\n{err}");
    assert!(
        !out.contains("fresh=0"),
        "a run with work to do on a read-only folder succeeded: {out}"
    );
    assert!(err.contains("manifest.json could not be updated"), "{err}");
}

/// A measured profile of `n` points at `dx` m, a 2 cm sine of 5 m
/// wavelength, as CSV.
fn sine_profile_csv(n: usize, dx: f64) -> String {
    let mut s = String::with_capacity(n * 24);
    for i in 0..n {
        let x = i as f64 * dx;
        let z = 0.02 * (std::f64::consts::TAU * x / 5.0).sin();
        s.push_str(&format!("{x:.4},{z:.6}\n"));
    }
    s
}

/// An experiment driving the measured profile `file` with two laws over
/// two seeds (a random lead-in segment before the event).
fn measured_experiment(name: &str, file: &str, duration_s: f64) -> String {
    format!(
        "name: {name}\ntargets: [controllers]\ncourses:\n  m:\n    - {{s0: 16.0e-6, speed_kmh: 72, duration_s: 2}}\n    - {{event: measured, file: {file}, speed_kmh: 72, lead_in_s: 0.5, duration_s: {duration_s}}}\n\
         sweep: {{mass_kg: [504.5], course: [m], seed: [0, 1]}}\noutputs: {{rrd_seeds: []}}\n\
         controllers:\n  baseline: passive\n  metrics: {{settle_s: 0}}\n  laws:\n    - {{name: passive, law: passive, cs_ns_per_m: 3000}}\n    - {{name: sky, law: skyhook_on_off}}\n"
    )
}

/// A measured profile is an input, not a parameter: the file is read into
/// one content-addressed `profile` node, which every run driving it reads;
/// no node's parameters hold its points (the manifest stays small), the
/// same bytes under another name keep every key (nothing reruns), and
/// other bytes make new keys.
#[test]
fn a_measured_profile_is_one_content_addressed_node() {
    let dir = tempfile::tempdir().unwrap();
    let csv = sine_profile_csv(20_000, 0.01);
    std::fs::write(dir.path().join("road.csv"), &csv).unwrap();
    std::fs::write(dir.path().join("copy.csv"), &csv).unwrap();
    let exp = dir.path().join("m.yaml");
    std::fs::write(&exp, measured_experiment("m", "road.csv", 12.0)).unwrap();
    let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let lake = dir.path().join("data/lake");
    let profiles: Vec<_> = std::fs::read_dir(lake.join("profile"))
        .unwrap()
        .flatten()
        .filter(|e| e.path().extension().is_some_and(|x| x == "parquet"))
        .collect();
    assert_eq!(profiles.len(), 1, "one profile node");
    let (t, _, _) = Lake::read_path(&profiles[0].path()).unwrap();
    assert_eq!(t.num_rows(), 20_000);
    let manifest =
        std::fs::read_to_string(dir.path().join("data/experiments/m/manifest.json")).unwrap();
    assert!(
        manifest.len() < 200_000 && !manifest.contains("distance_m\":["),
        "the points are in no node's parameters ({} bytes)",
        manifest.len()
    );
    let v: Value = serde_json::from_str(&manifest).unwrap();
    let nodes = v["nodes"].as_object().unwrap();
    let runs: Vec<_> = nodes
        .iter()
        .filter(|(l, _)| l.starts_with("control_run/"))
        .collect();
    assert_eq!(runs.len(), 4);
    // The same bytes under another name: the same keys, no run to redo
    // (only the report, which quotes the experiment file, changes).
    let to_run = |stage: &str| -> String {
        let o = run_in(dir.path(), &["plan", exp.to_str().unwrap()]);
        assert!(o.status.success(), "{}", stderr(&o));
        let out = String::from_utf8_lossy(&o.stdout).into_owned();
        let line = out
            .lines()
            .find(|l| l.trim_start().starts_with(&format!("{stage} ")))
            .unwrap_or_else(|| panic!("no {stage} line in {out}"));
        line.split_whitespace().nth(3).unwrap().to_string()
    };
    std::fs::write(&exp, measured_experiment("m", "copy.csv", 12.0)).unwrap();
    for stage in ["profile", "road", "control_run", "controllers"] {
        assert_eq!(to_run(stage), "0", "{stage}");
    }
    // Other bytes: a new profile node, and the runs that drive it rerun.
    std::fs::write(
        dir.path().join("copy.csv"),
        sine_profile_csv(20_000, 0.0101),
    )
    .unwrap();
    assert_eq!(to_run("profile"), "1");
    assert_eq!(to_run("control_run"), "4");
}

/// The largest child's peak resident memory so far \[bytes\].
fn children_peak_rss() -> u64 {
    // SAFETY: getrusage writes the struct it is given, nothing else.
    let mut ru: libc::rusage = unsafe { std::mem::zeroed() };
    let rc = unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, &mut ru) };
    assert_eq!(rc, 0);
    ru.ru_maxrss as u64 * 1024
}

/// A 95 MB measured profile driven by 10 runs (5 laws × 2 seeds): the
/// lake holds it once (one `profile` node; the run tables do not grow with
/// it), and the run's peak resident memory stays under 500 MB
/// (`getrusage` of the child; the points are not in 10 nodes' parameters,
/// nor decoded by every node at once).
#[test]
#[ignore = "writes and reads a 95 MB file; run with `make check-memory`"]
fn a_95_mb_profile_is_held_once() {
    let dir = tempfile::tempdir().unwrap();
    // 1 mm spacing: 5 km of road, 250 s at 72 km/h, ~19 bytes a line.
    let csv = sine_profile_csv(5_000_000, 0.001);
    let bytes = csv.len();
    assert!(bytes >= 90_000_000, "{bytes}");
    std::fs::write(dir.path().join("long.csv"), &csv).unwrap();
    drop(csv);
    let exp = dir.path().join("big.yaml");
    std::fs::write(
        &exp,
        "name: big\ntargets: [controllers]\ncourses:\n  m:\n    - {event: measured, file: long.csv, speed_kmh: 72, lead_in_s: 0.5, duration_s: 251}\n\
         sweep: {mass_kg: [504.5], course: [m], seed: [0, 1]}\noutputs: {rrd_seeds: []}\n\
         controllers:\n  baseline: passive\n  metrics: {settle_s: 0}\n  laws:\n    - {name: passive, law: passive, cs_ns_per_m: 3000}\n    - {name: sky, law: skyhook_on_off}\n    - {name: ground, law: groundhook_on_off}\n    - {name: add, law: add}\n    - {name: sh_add, law: sh_add, crossover_hz: 1.5}\n",
    )
    .unwrap();
    let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let peak = children_peak_rss();
    let lake = dir.path().join("data/lake");
    let size_of = |stage: &str| -> (usize, u64) {
        let files: Vec<_> = std::fs::read_dir(lake.join(stage))
            .unwrap()
            .flatten()
            .filter(|e| e.path().extension().is_some_and(|x| x == "parquet"))
            .collect();
        let total = files.iter().map(|f| f.metadata().unwrap().len()).sum();
        (files.len(), total)
    };
    let (n_profile, _) = size_of("profile");
    let (n_runs, run_bytes) = size_of("control_run");
    assert_eq!((n_profile, n_runs), (1, 10));
    assert!(
        run_bytes < 10 * 1_000_000,
        "the run tables hold no copy of the profile: {run_bytes} bytes"
    );
    eprintln!(
        "{bytes} byte profile, 10 runs: peak resident memory {:.0} MB",
        peak as f64 / 1e6
    );
    assert!(peak < 500_000_000, "peak resident memory {peak} bytes");
}
