//! susplab's integration tests: one binary, each test in its own scratch
//! directory, driving the real `susplab` executable where the behaviour is
//! the command line's.

use serde_json::Value;
use stages::freq::SpectralGrid;
use stages::road::{Band, RoadInput};
use stages::vehicle::{QuarterCar, Suspension, Vehicle};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use susplab::lake::Lake;
use susplab::published;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_susplab"))
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn run_in(dir: &Path, args: &[&str]) -> Output {
    bin()
        .current_dir(dir)
        .args(["--data", "data"])
        .args(args)
        .output()
        .expect("susplab runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `N computed, M cached` from a run's closing line.
fn counts(o: &Output) -> (usize, usize) {
    let s = stderr(o);
    let line = s
        .lines()
        .find(|l| l.contains(" computed, "))
        .unwrap_or_else(|| panic!("no summary in {s}"));
    let nums: Vec<usize> = line
        .split(|c: char| !c.is_ascii_digit())
        .filter(|t| !t.is_empty())
        .take(2)
        .map(|t| t.parse().unwrap())
        .collect();
    (nums[0], nums[1])
}

/// `plan FILE` refuses the file before anything runs: exit 2 and one
/// line of stderr holding every string of `expect` (a location, a field,
/// a limit).
fn assert_refused(dir: &Path, file: &Path, name: &str, expect: &[&str]) {
    let o = run_in(dir, &["plan", file.to_str().unwrap()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{name}: {e}");
    assert_eq!(e.trim_end().lines().count(), 1, "{name}: one line: {e}");
    for x in expect {
        assert!(e.contains(x), "{name}: expected {x:?} in {e}");
    }
}

fn lake_files(data: &Path) -> Vec<PathBuf> {
    let mut out = vec![];
    let Ok(stages) = std::fs::read_dir(data.join("lake")) else {
        return out;
    };
    for s in stages.flatten() {
        for f in std::fs::read_dir(s.path()).unwrap().flatten() {
            out.push(f.path());
        }
    }
    out.sort();
    out
}

fn write_quick_variant(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let text = std::fs::read_to_string(repo().join("experiments/quick.yaml")).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, edit(text)).unwrap();
    path
}

// ------------------------------------------------------------- metrics

#[test]
fn metrics_json_has_exactly_the_documented_keys() {
    let o = bin()
        .args([
            "metrics",
            "--mass-kg",
            "454.5",
            "--ks",
            "26400",
            "--cs",
            "3000",
            "--roughness",
            "4e-6",
            "--speed-kmh",
            "100",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort();
    assert_eq!(
        keys,
        [
            "natural_frequency_hz",
            "sprung_accel_rms",
            "sprung_accel_weighted_rms",
            "suspension_deflection_rms",
            "tire_deflection_rms",
            "unsprung_accel_rms"
        ]
    );
    // Against the library directly (the CLI must not post-process).
    let car = QuarterCar::new(
        Vehicle::new(454.5, 45.45, 170e3).unwrap(),
        Suspension::new(26400.0, 3000.0).unwrap(),
    );
    let m = SpectralGrid::new(
        RoadInput::new(4e-6, 100.0 / 3.6).unwrap(),
        Band::THESIS,
        SpectralGrid::DEFAULT_NODES,
    )
    .evaluate(&car);
    assert_eq!(
        v["tire_deflection_rms"].as_f64().unwrap(),
        m.tire_deflection_rms
    );
    assert_eq!(
        v["natural_frequency_hz"].as_f64().unwrap(),
        m.natural_frequency_hz
    );
}

/// Bad input: one line naming the value and the allowed range, non-zero exit.
#[test]
fn metrics_rejects_bad_input() {
    let base = [
        "metrics",
        "--mass-kg",
        "454.5",
        "--ks",
        "26400",
        "--cs",
        "3000",
        "--roughness",
        "4e-6",
        "--speed-kmh",
        "100",
    ];
    let cases: [(&str, &str, &str); 3] = [
        ("--mass-kg", "-1", "-1 kg"),
        ("--speed-kmh", "0", "0 km/h"),
        ("--roughness", "NaN", "NaN"),
    ];
    for (flag, value, shown) in cases {
        let mut args: Vec<&str> = base.to_vec();
        let i = args.iter().position(|a| *a == flag).unwrap();
        args[i + 1] = value;
        let o = bin().args(&args).output().unwrap();
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}: {e}");
        assert_eq!(e.trim().lines().count(), 1, "one line: {e}");
        assert!(
            e.contains(flag) && e.contains(shown) && e.contains("must be"),
            "{e}"
        );
    }
    let o = bin().args(base).arg("--frobnicate").output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--frobnicate"));
    assert_eq!(stderr(&o).trim().lines().count(), 1, "{}", stderr(&o));
}

// ------------------------------------------------------------- thesis tables

/// Passive rows of Tables 4-4..4-30 in the frequency domain against the
/// published values: within 5 % plus half a unit of the last printed digit
/// (4 decimals), all 81 cells; a whole course is the mean square of its two
/// equal-length segments.
#[test]
fn passive_rows_of_tables_4_4_to_4_30_match_frequency_domain() {
    let mut failures = vec![];
    let mut cells = 0;
    for row in published::TABLES_4.iter() {
        let (table, course, mass, part, pass) = (row.0, row.1, row.2, row.3, row.4);
        let segs = published::COURSES.iter().find(|c| c.0 == course).unwrap().1;
        let car = QuarterCar::new(
            Vehicle::new(mass, 45.45, 170e3).unwrap(),
            Suspension::new(26400.0, 3000.0).unwrap(),
        );
        let fd: Vec<[f64; 3]> = segs
            .iter()
            .map(|(s0, v)| {
                let m =
                    SpectralGrid::new(RoadInput::new(*s0, v / 3.6).unwrap(), Band::THESIS, 4000)
                        .evaluate(&car);
                [
                    m.sprung_accel_rms,
                    m.suspension_deflection_rms,
                    m.tire_deflection_rms,
                ]
            })
            .collect();
        let value = |j: usize| match part {
            "segment_1" => fd[0][j],
            "segment_2" => fd[1][j],
            _ => ((fd[0][j].powi(2) + fd[1][j].powi(2)) / 2.0).sqrt(),
        };
        for (j, &published_value) in pass.iter().enumerate() {
            cells += 1;
            let tol = 0.05 * published_value + 0.5e-4;
            if (value(j) - published_value).abs() > tol {
                failures.push(format!(
                    "Table 4-{table} {}: computed {:.5}, published {published_value}",
                    published::TABLES_4_METRICS[j],
                    value(j)
                ));
            }
        }
    }
    assert_eq!(cells, 81);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

// ------------------------------------------------------------- pipeline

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

/// The content hashes of every Parquet table under an experiment folder
/// (decoded values, not file bytes, which carry provenance), by stable name.
fn content_hashes(exp_dir: &Path) -> std::collections::BTreeMap<String, String> {
    let mut out = std::collections::BTreeMap::new();
    let mut stack = vec![exp_dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "parquet") {
                let (t, _, _) = Lake::read_path(&p).unwrap();
                let name = p
                    .strip_prefix(exp_dir)
                    .unwrap()
                    .to_string_lossy()
                    .into_owned();
                out.insert(name, t.fingerprint());
            }
        }
    }
    out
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

/// Inputs that cannot run are refused at load time (exit 2, one line with
/// file:line:column, the field, the value and the limit), before any node.
#[test]
fn impossible_inputs_are_refused_before_anything_runs() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &str, &[&str]); 5] = [
        (
            "long.yaml",
            "name: x\ncourses:\n  c:\n    - {s0: 1.0e-5, speed_kmh: 50, duration_s: 1.0e9}\nsweep:\n  course: [c]\n",
            &["long.yaml:3:3", "courses.c", "16777216 samples"],
        ),
        (
            "count.yaml",
            "name: x\ncontroller:\n  window: 100\n  count_rule: 335\n",
            &["count.yaml:4:3", "controller.count_rule", "335", "[1, 100]"],
        ),
        (
            "hyst.yaml",
            "name: x\ncontroller:\n  hysteresis: 1.0\n",
            &["hyst.yaml:3:3", "controller.hysteresis", "[0, 1)"],
        ),
        (
            "seeds.yaml",
            "name: x\nsweep:\n  seed: {count: 100000000}\n",
            &["seeds.yaml:3:3", "sweep.seed", "limit"],
        ),
        (
            "twice.yaml",
            "name: x\nobjectives:\n  speed_kmh: 100\nthresholds:\n  speed_kmh: -5\n",
            &["twice.yaml:5:3", "thresholds.speed_kmh", "-5"],
        ),
    ];
    for (name, text, expect) in cases {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        let o = run_in(dir.path(), &["plan", "--verbose", p.to_str().unwrap()]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{name}: one line: {e}");
        for x in expect {
            assert!(e.contains(x), "{name}: expected {x:?} in {e}");
        }
        let o = run_in(dir.path(), &["-q", "run", p.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{name}");
        assert!(
            !dir.path().join("data/lake").exists(),
            "{name}: nothing ran"
        );
    }
}

/// Every bad controller entry is refused before anything runs, in one line
/// naming the file, line and column, the field and the allowed values.
#[test]
fn controller_laws_refuse_bad_parameters() {
    let dir = tempfile::tempdir().unwrap();
    let head = "name: x\ncontrollers:\n  laws:\n    - {name: p, law: passive, cs_ns_per_m: 3000}\n";
    let cases: [(&str, &str, &[&str]); 9] = [
        (
            "law.yaml",
            "    - {name: b, law: skyhok}\n",
            &["law.yaml:5:", "skyhook_on_off"],
        ),
        (
            "gain.yaml",
            "    - {name: b, law: skyhook_continuous, c_sky_ns_per_m: 0}\n",
            &[
                "gain.yaml:5:",
                "controllers.laws[1].c_sky_ns_per_m",
                "c_sky",
            ],
        ),
        (
            "range.yaml",
            "    - {name: b, law: add, damper_ns_per_m: [3000, 300]}\n",
            &[
                "range.yaml:5:",
                "controllers.laws[1].damper_ns_per_m",
                "greater than c_min",
            ],
        ),
        (
            "cross.yaml",
            "    - {name: b, law: sh_add, crossover_hz: -1}\n",
            &[
                "cross.yaml:5:",
                "controllers.laws[1].crossover_hz",
                "crossover",
            ],
        ),
        (
            "r.yaml",
            "    - {name: b, law: clipped_lqr, lqr: {q_accel: 1, q_tire: 1, r: 0}}\n",
            &["r.yaml:5:", "controllers.laws[1].lqr", "lqr.r"],
        ),
        (
            "q.yaml",
            "    - {name: b, law: clipped_lqr, lqr: {q: [[1, 0, 0], [0, -1, 0], [0, 0, 1]], r: 1.0e-6}}\n",
            &[
                "q.yaml:5:",
                "controllers.laws[1].lqr",
                "positive semi-definite",
            ],
        ),
        (
            "missing.yaml",
            "    - {name: b, law: hybrid, gain_ns_per_m: 2500}\n",
            &[
                "missing.yaml:5:",
                "controllers.laws[1].alpha",
                "needs alpha",
            ],
        ),
        (
            "stray.yaml",
            "    - {name: b, law: add, c_sky_ns_per_m: 2500}\n",
            &["stray.yaml:5:", "takes no c_sky_ns_per_m"],
        ),
        (
            "twice.yaml",
            "    - {name: p, law: add}\n",
            &["twice.yaml:5:", "controllers.laws[1].name", "listed twice"],
        ),
    ];
    for (name, entry, expect) in cases {
        let p = dir.path().join(name);
        std::fs::write(&p, format!("{head}{entry}")).unwrap();
        let o = run_in(dir.path(), &["plan", "--verbose", p.to_str().unwrap()]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{name}: one line: {e}");
        for x in expect {
            assert!(e.contains(x), "{name}: expected {x:?} in {e}");
        }
    }
    assert!(!dir.path().join("data/lake").exists(), "nothing ran");
}

/// The refusals above take well under a second (a sweep of 10⁸ seeds once
/// took more than 20 s to plan). Timed, so not in the default suite:
/// `make check-timing`.
#[test]
#[ignore = "timed; run with `make check-timing`"]
fn impossible_inputs_are_refused_in_under_a_second() {
    let dir = tempfile::tempdir().unwrap();
    for text in [
        "name: x\nsweep:\n  seed: {count: 100000000}\n",
        "name: x\ncourses:\n  c:\n    - {s0: 1.0e-5, speed_kmh: 50, duration_s: 1.0e9}\nsweep:\n  course: [c]\n",
        "name: x\ncontroller:\n  window: 100\n  count_rule: 335\n",
        "name: x\ncontroller:\n  hysteresis: 1.0\n",
    ] {
        let p = dir.path().join("x.yaml");
        std::fs::write(&p, text).unwrap();
        let t0 = std::time::Instant::now();
        let o = run_in(dir.path(), &["plan", "--verbose", p.to_str().unwrap()]);
        let secs = t0.elapsed().as_secs_f64();
        assert_eq!(o.status.code(), Some(2));
        assert!(secs < 1.0, "{secs:.3} s for {text}");
    }
}

unsafe extern "C" {
    #[link_name = "kill"]
    fn libc_kill(pid: i32, sig: i32) -> i32;
}

/// Bad experiment files: one clear error each, with file, line and column
/// where they exist, exit code 2, and the lake untouched.
#[test]
fn bad_experiment_files_are_reported_and_change_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let good = write_quick_variant(dir.path(), "good.yaml", |t| t);
    assert!(
        run_in(dir.path(), &["run", good.to_str().unwrap()])
            .status
            .success()
    );
    let snapshot = lake_files(&dir.path().join("data"));
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        (
            "syntax.yaml",
            "name: x\nga: [1, 2\n".into(),
            vec!["syntax.yaml:"],
        ),
        (
            "unknown.yaml",
            "name: x\nvehicle:\n  unsprung_mas_kg: 40\n".into(),
            vec!["unknown.yaml:3:", "did you mean `unsprung_mass_kg`"],
        ),
        (
            "type.yaml",
            "name: x\ngrid:\n  n: many\n".into(),
            vec!["type.yaml:3:"],
        ),
        (
            "negative.yaml",
            "name: x\nsweep:\n  mass_kg: [-5]\n".into(),
            vec!["negative.yaml:3:", "sweep.mass_kg[0]", "-5 kg", "must be"],
        ),
        (
            "empty.yaml",
            "name: x\nsweep:\n  seed: []\n".into(),
            vec!["empty.yaml", "sweep.seed", "empty"],
        ),
    ];
    for (name, text, expect) in cases {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        let o = run_in(dir.path(), &["run", p.to_str().unwrap()]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {e}");
        for x in expect {
            assert!(e.contains(x), "{name}: expected {x:?} in {e}");
        }
    }
    let o = run_in(dir.path(), &["run", "missing.yaml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("missing.yaml") && stderr(&o).contains("cannot read"));
    assert_eq!(lake_files(&dir.path().join("data")), snapshot);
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

// ------------------------------------------------------------- controllers

/// `quick` with a controllers section: every law on the same roads, the
/// summary paired against the baseline, its report and recording; the
/// baseline's own improvement is 0 and a law equal to the baseline in all
/// but name computes nothing new.
#[test]
fn controllers_run_on_the_same_roads() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "c.yaml", |t| {
        t + "controllers:\n  baseline: base\n  metrics: {settle_s: 5}\n  laws:\n    - {name: base, law: passive, cs_ns_per_m: 3000}\n    - {name: same, law: passive, cs_ns_per_m: 3000}\n    - {name: table, law: lookup_table}\n    - {name: sky, law: skyhook_continuous, c_sky_ns_per_m: 4000}\n"
    });
    let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/quick");
    let (t, _, _) = Lake::read_path(&out.join("controllers.parquet")).unwrap();
    let (ctl, part, metric) = (
        t.strs("controller").unwrap(),
        t.strs("part").unwrap(),
        t.strs("metric").unwrap(),
    );
    let (imp, n) = (
        t.opt_f64s("improvement_pct").unwrap(),
        t.i64s("n_seeds").unwrap(),
    );
    let mean = t.f64s("mean").unwrap();
    let row = |c: &str, m: &str| {
        (0..t.num_rows())
            .find(|&i| ctl[i] == c && part[i] == "whole" && metric[i] == m)
            .unwrap_or_else(|| panic!("no row {c} {m}"))
    };
    for c in ["base", "same", "table", "sky"] {
        assert_eq!(n[row(c, "sprung_accel_weighted_rms")], 2, "{c}");
    }
    assert_eq!(imp[row("base", "sprung_accel_weighted_rms")], Some(0.0));
    assert_eq!(imp[row("same", "dynamic_tire_load_ratio")], Some(0.0));
    // Skyhook on this road is better for comfort than the firm passive car.
    let sky = imp[row("sky", "sprung_accel_weighted_rms")].unwrap();
    assert!(sky > 5.0, "skyhook comfort improvement {sky} %");
    // The lookup table switches its spring; the passive car never does.
    assert!(mean[row("table", "stiffness_switches")] >= 1.0);
    assert_eq!(mean[row("base", "stiffness_switches")], 0.0);
    // Parts start after the settling time: the first segment is 25 s long.
    assert!(part.iter().any(|p| p == "segment_1"));
    let md = std::fs::read_to_string(out.join("controllers.md")).unwrap();
    assert!(md.contains("| sky | skyhook_continuous | 2 |"), "{md}");
    let tables = std::fs::read_to_string(out.join("tables.md")).unwrap();
    assert!(
        tables.contains("## Controllers against the baseline")
            && tables.contains("| sky | skyhook_continuous | 2 |"),
        "tables.md carries the controllers' section"
    );
    let svg = std::fs::read_to_string(out.join("controllers/trade_off_short_504.5kg.svg")).unwrap();
    assert!(
        svg.contains("dynamic tire load ratio") && svg.contains("\nsky\n</text>"),
        "labels as text"
    );
    let rrd = out.join("rrd/controllers_504.5kg_short_s0.rrd");
    let counts = susplab::recording::rrd_row_counts(&rrd).unwrap();
    for e in [
        "sprung_accel/sky",
        "dynamic_tire_load/table",
        "ks/table",
        "road/elevation",
    ] {
        assert_eq!(counts.get(e).copied(), Some(6000), "{e}: {counts:?}");
    }
    let layout = susplab::recording::rrd_layout(&rrd).unwrap();
    assert_eq!(
        layout.recording_name.as_deref(),
        Some("controllers_504.5kg_short_s0")
    );
    assert_eq!(
        layout.views[0].series,
        [
            "sprung_accel/base",
            "sprung_accel/same",
            "sprung_accel/table",
            "sprung_accel/sky"
        ]
    );
    // `same` is `base` under another name: its runs share base's keys.
    let o = run_in(dir.path(), &["plan", "--json", exp.to_str().unwrap()]);
    let plan: Value = serde_json::from_slice(&o.stdout).unwrap();
    let key = |label: &str| {
        plan["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .find(|n| n["label"] == label)
            .map(|n| n["key"].clone())
            .unwrap()
    };
    assert_eq!(
        key("control_run/same_504.5kg_short_s1"),
        key("control_run/base_504.5kg_short_s1")
    );
}

/// An ISO 8608 segment's road has the variance of its spectrum over its
/// spatial band, and a controllers-only target runs no design stage.
#[test]
fn iso_roads_and_targets() {
    let dir = tempfile::tempdir().unwrap();
    let exp = dir.path().join("iso.yaml");
    std::fs::write(
        &exp,
        "name: iso\nvehicle: {unsprung_mass_kg: 50, tire_stiffness_n_per_m: 250000}\n\
         courses:\n  r:\n    - {gd_n0: 256.0e-6, waviness: 2, band_cycles_per_m: [0.011, 2.83], speed_kmh: 72, duration_s: 200}\n\
         sweep: {mass_kg: [400], course: [r], seed: [0]}\noutputs: {rrd_seeds: []}\ntargets: [controllers]\n\
         controllers:\n  laws:\n    - {name: p, law: passive, ks_n_per_m: 20000, cs_ns_per_m: 1500}\n",
    )
    .unwrap();
    let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/iso");
    let mut stages: Vec<String> = std::fs::read_dir(dir.path().join("data/lake"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    stages.sort();
    assert_eq!(
        stages,
        [
            "control_run",
            "controllers",
            "controllers_report",
            "html",
            "road"
        ]
    );
    let page = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        page.contains("id=\"controllers\"") && page.contains("<svg"),
        "controllers section"
    );
    // The road's lines are the ISO spectrum on the DFT grid f_k = k/T:
    // A_k² / 2 = G(f_k) Δf with G(f) = Gd(f/V)/V, Gd(n) = Gd(n0)(n/n0)^-2,
    // over the temporal band V·[n_lo, n_hi] (to 1e-12). Their sum, the
    // variance, is the band integral Gd(n0) n0² (1/n_lo - 1/n_hi) up to
    // the rectangle rule's excess at the steep low edge, about
    // G(f_lo)Δf/2 relative to the integral (1.1 % here): within 1.5 %.
    let (road, _, _) = Lake::read_path(&out.join("road/r_s0.parquet")).unwrap();
    let (a, f) = (
        road.f64s("amplitude_m").unwrap(),
        road.f64s("f_hz").unwrap(),
    );
    let (v, df): (f64, f64) = (20.0, 1.0 / 200.0);
    assert!(
        (f[0] - (0.011 * v / df).ceil() * df).abs() < 1e-9,
        "first line {}",
        f[0]
    );
    assert!((f[f.len() - 1] - (2.83 * v / df).floor() * df).abs() < 1e-9);
    for (ak, fk) in a.iter().zip(f) {
        let g = 256e-6 * (fk / v / 0.1).powi(-2) / v;
        assert!(
            (ak * ak / 2.0 / (g * df) - 1.0).abs() < 1e-12,
            "line at {fk} Hz"
        );
    }
    let var: f64 = a.iter().map(|x| x * x / 2.0).sum();
    let want = 256e-6 * 0.01 * (1.0 / 0.011 - 1.0 / 2.83);
    assert!(
        (var / want - 1.0).abs() < 0.015,
        "variance {var} against {want}"
    );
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

/// A run whose results no real car would give (a class-H-and-beyond road
/// at 130 km/h) ends with warnings that name the value, the limit and what
/// to check; the plain `quick` run has none.
#[test]
fn implausible_results_are_flagged_after_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "rough.yaml", |t| {
        t.replace(
            "{s0: 256.0e-6, speed_kmh: 100, duration_s: 30}",
            "{s0: 16000.0e-6, speed_kmh: 130, duration_s: 30}",
        )
    });
    let o = run_in(dir.path(), &["run", exp.to_str().unwrap()]);
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        err.lines()
            .any(|l| l.starts_with("warning: implausible result")
                && l.contains("above 1 g")
                && l.contains("check `vehicle`")),
        "{err}"
    );
    assert!(err.contains("the tyre would leave the road"), "{err}");
    let plain = write_quick_variant(dir.path(), "plain.yaml", |t| t);
    let o = run_in(dir.path(), &["run", plain.to_str().unwrap()]);
    assert!(
        o.status.success() && !stderr(&o).contains("implausible"),
        "{}",
        stderr(&o)
    );
}

/// `show`, `status` and `gc --dry-run` on a finished run.
#[test]
fn show_status_and_gc() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "q.yaml", |t| t);
    assert!(
        run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()])
            .status
            .success()
    );
    let o = run_in(
        dir.path(),
        &["show", "data/experiments/quick/tables_4.parquet"],
    );
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success() && s.contains("stage: tables") && s.contains("improvement_pct"),
        "{s}"
    );
    // Two seeds: tables.md gives means without the meaningless interval.
    let md = std::fs::read_to_string(dir.path().join("data/experiments/quick/tables.md")).unwrap();
    assert!(
        md.contains("(2 road seeds; too few for a 95 % interval: means only)")
            && md.contains("(no interval)")
            && !md.contains("road seeds; mean [95 % CI]"),
        "{md}"
    );
    // Other outputs are described, not called corrupt; node labels and
    // stage names resolve or say what to give instead.
    let o = run_in(dir.path(), &["show", "data/experiments/quick/tables.md"]);
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success() && s.contains("Markdown report") && s.contains("sections: "),
        "{s}{}",
        stderr(&o)
    );
    let label = std::fs::read_dir(dir.path().join("data/experiments/quick/evaluate"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().replace(".parquet", ""))
        .next()
        .unwrap();
    let o = run_in(dir.path(), &["show", &format!("quick/evaluate/{label}")]);
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success() && s.contains("stage: evaluate"),
        "{s}{}",
        stderr(&o)
    );
    let o = run_in(dir.path(), &["show", "evaluate"]);
    assert!(
        !o.status.success()
            && stderr(&o).contains("a stage with")
            && stderr(&o).contains("node label"),
        "{}",
        stderr(&o)
    );
    let o = run_in(dir.path(), &["status"]);
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("quick: complete: 17 nodes, 17 in the lake")
    );
    // An orphan is collected, referenced files are kept.
    let orphan = dir
        .path()
        .join("data/lake/road")
        .join(format!("{}.parquet", "0".repeat(64)));
    std::fs::write(&orphan, b"x").unwrap();
    let o = run_in(dir.path(), &["gc", "--dry-run"]);
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(
        s.contains(&"0".repeat(64)) && s.contains("would free 1 files"),
        "{s}"
    );
    assert!(orphan.exists());
    let o = run_in(dir.path(), &["gc"]);
    assert!(o.status.success() && !orphan.exists());
    assert_eq!(
        counts(&run_in(dir.path(), &["run", exp.to_str().unwrap()])).0,
        0
    );
}

// ------------------------------------------------------------- thesis criteria

/// Checks the reading notes' §7 criteria on an experiment's outputs;
/// returns the failures.
fn thesis_failures(exp_dir: &Path, passive_tol: f64, last_digit: f64) -> Vec<String> {
    let (t4, _, _) = Lake::read_path(&exp_dir.join("tables_4.parquet")).unwrap();
    let mut fails = vec![];
    let (susp, metric, mean, publ, imp, pimp) = (
        t4.strs("suspension").unwrap(),
        t4.strs("metric").unwrap(),
        t4.f64s("mean").unwrap(),
        t4.opt_f64s("published").unwrap(),
        t4.opt_f64s("improvement_pct").unwrap(),
        t4.opt_f64s("published_improvement_pct").unwrap(),
    );
    let (course, mass, part) = (
        t4.strs("course").unwrap(),
        t4.f64s("mass_kg").unwrap(),
        t4.strs("part").unwrap(),
    );
    let (mut passive_cells, mut sign_cells) = (0, 0);
    for i in 0..t4.num_rows() {
        let cell = format!(
            "{} {} kg {} {} {}",
            course[i], mass[i], part[i], susp[i], metric[i]
        );
        if susp[i] == "passive"
            && let Some(p) = publ[i]
        {
            passive_cells += 1;
            if (mean[i] - p).abs() > passive_tol * p + last_digit {
                fails.push(format!("{cell}: mean {:.5} vs published {p}", mean[i]));
            }
        }
        if let (Some(pi), Some(mi)) = (pimp[i], imp[i])
            && pi.abs() >= 3.0
        {
            sign_cells += 1;
            if pi.signum() != mi.signum() {
                fails.push(format!(
                    "{cell}: improvement {mi:.2} % has the wrong sign (published {pi} %)"
                ));
            }
        }
    }
    if passive_cells != 81 {
        fails.push(format!(
            "{passive_cells} passive cells with a published value, expected 81"
        ));
    }
    if sign_cells == 0 {
        fails.push("no semi-active cell was compared".into());
    }
    // The mass-invariant designs (Table 3-6) against the published ones:
    // damping within 3 %, stiffness within 2 % for C, B and A. (D's
    // published stiffness, 19278.61 N/m, is 9 % above the exact optimum of
    // its rule, which sits on the ks = 17600 N/m bound: not checked.)
    let (sel, _, _) = Lake::read_path(&exp_dir.join("selection.parquet")).unwrap();
    let (scope, class, ks, cs) = (
        sel.strs("scope").unwrap(),
        sel.strs("class").unwrap(),
        sel.f64s("ks").unwrap(),
        sel.f64s("cs").unwrap(),
    );
    for i in 0..sel.num_rows() {
        if scope[i] != "all_masses" {
            continue;
        }
        let p = published::SELECTION
            .iter()
            .find(|r| r.0 == 0.0 && r.1 == class[i])
            .unwrap();
        if (cs[i] / p.3 - 1.0).abs() > 0.03 {
            fails.push(format!(
                "Table 3-6 class {}: cs {:.1} vs published {}",
                class[i], cs[i], p.3
            ));
        }
        if class[i] != "D" && (ks[i] / p.2 - 1.0).abs() > 0.02 {
            fails.push(format!(
                "Table 3-6 class {}: ks {:.1} vs published {}",
                class[i], ks[i], p.2
            ));
        }
    }
    // Class-state entry within 30 s on the A and D segments of course 1, and
    // switch counts reported for every course.
    let mut evaluated = 0;
    for f in std::fs::read_dir(exp_dir.join("evaluate"))
        .unwrap()
        .flatten()
    {
        let (t, _, _) = Lake::read_path(&f.path()).unwrap();
        let (c, p, m, v) = (
            t.strs("course").unwrap(),
            t.strs("part").unwrap(),
            t.strs("metric").unwrap(),
            t.f64s("value").unwrap(),
        );
        let mut has_switches = false;
        for i in 0..t.num_rows() {
            has_switches |= m[i] == "switches" && p[i] == "whole";
            // NaN (never entered) fails too.
            let entered_in_time = v[i] <= 30.0;
            if c[i] == "course1" && m[i] == "time_to_class_state_s" && !entered_in_time {
                fails.push(format!(
                    "{}: {} entered its class state after {} s",
                    f.path().display(),
                    p[i],
                    v[i]
                ));
            }
        }
        if !has_switches {
            fails.push(format!("{}: no switch count", f.path().display()));
        }
        evaluated += 1;
    }
    if evaluated == 0 {
        fails.push("no evaluate outputs".into());
    }
    // The lookup table's switches over the seeds: in `controllers.parquet`
    // (entry `semi_active`), and no second table under another name.
    if exp_dir.join("controller.parquet").exists() {
        fails.push("a controller.parquet beside controllers.parquet".into());
    }
    match Lake::read_path(&exp_dir.join("controllers.parquet")) {
        Ok((c, _, _)) => {
            let (ctl, p, m) = (
                c.strs("controller").unwrap(),
                c.strs("part").unwrap(),
                c.strs("metric").unwrap(),
            );
            if !(0..c.num_rows())
                .any(|i| ctl[i] == "semi_active" && p[i] == "whole" && m[i] == "switches")
            {
                fails.push("controllers.parquet: no switch count of the lookup table".into());
            }
        }
        Err(e) => fails.push(format!("controllers.parquet: {e}")),
    }
    fails
}

/// §7 on a reduced thesis run (8 seeds, coarse reference grid, the full
/// GA): passive rows within 5 % plus half a unit of the last published digit
/// (fewer seeds scatter more), improvement signs, class-state entry within
/// 30 s, switch counts. The full run is checked by `make thesis-check`.
#[test]
fn thesis_criteria_on_a_reduced_run() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(repo().join("experiments/thesis.yaml")).unwrap();
    let text = text
        .replace("seed: {count: 20}", "seed: {count: 8}")
        .replace("n: 200", "n: 40");
    let p = dir.path().join("thesis.yaml");
    std::fs::write(&p, text).unwrap();
    let o = run_in(dir.path(), &["-q", "run", p.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let fails = thesis_failures(&dir.path().join("data/experiments/thesis"), 0.05, 0.5e-4);
    assert!(fails.is_empty(), "{}", fails.join("\n"));
}

/// The full reproduction's criteria, on the outputs of `make thesis`
/// (`make thesis-check`): §7, and the GA archive's hypervolume within 1 %
/// of the dense grid's for each mass.
#[test]
#[ignore = "reads the outputs of `make thesis`; run with `make thesis-check`"]
fn thesis_check_full_run() {
    let exp_dir = repo().join("data/experiments/thesis");
    let mut fails = thesis_failures(&exp_dir, 0.05, 0.0);
    for f in std::fs::read_dir(exp_dir.join("ga_quality"))
        .unwrap()
        .flatten()
    {
        let (t, _, _) = Lake::read_path(&f.path()).unwrap();
        let d = t.f64s("hv_rel_diff").unwrap()[0];
        if d.abs() > 0.01 {
            fails.push(format!(
                "{}: hypervolume differs from the grid's by {:.2} %",
                f.path().display(),
                100.0 * d
            ));
        }
    }
    assert!(fails.is_empty(), "{}", fails.join("\n"));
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

/// Nothing in a results column is typed in: change a vehicle parameter in
/// the experiment and every results table moves.
#[test]
fn every_table_moves_with_the_vehicle() {
    let dir = tempfile::tempdir().unwrap();
    let a = write_quick_variant(dir.path(), "a.yaml", |t| t);
    let b = write_quick_variant(dir.path(), "b.yaml", |t| {
        t.replace("name: quick", "name: quick_kt") + "vehicle:\n  tire_stiffness_n_per_m: 190000\n"
    });
    for e in [&a, &b] {
        assert!(
            run_in(dir.path(), &["-q", "run", e.to_str().unwrap()])
                .status
                .success()
        );
    }
    let read = |exp: &str, file: &str| {
        Lake::read_path(&dir.path().join("data/experiments").join(exp).join(file))
            .unwrap()
            .0
    };
    let checks: [(&str, &str); 8] = [
        ("tables_4.parquet", "mean"),
        ("selection.parquet", "ks"),
        ("thresholds.parquet", "model_class_mean"),
        ("extremes/504.5kg.parquet", "value"),
        ("grid/504.5kg.parquet", "handling_m"),
        ("pareto/504.5kg.parquet", "handling_m"),
        ("ga_quality/504.5kg.parquet", "hv_grid"),
        ("evaluate/504.5kg_short_s0.parquet", "value"),
    ];
    for (file, col) in checks {
        let (x, y) = (read("quick", file), read("quick_kt", file));
        let (x, y) = (x.f64s(col).unwrap(), y.f64s(col).unwrap());
        let n = x.len().min(y.len());
        assert!(n > 0);
        let moved = x[..n].iter().zip(&y[..n]).filter(|(p, q)| p != q).count();
        assert!(
            moved * 2 > n,
            "{file}.{col}: only {moved} of {n} values moved"
        );
    }
    let md =
        std::fs::read_to_string(dir.path().join("data/experiments/quick_kt/tables.md")).unwrap();
    assert!(md.contains("Table 3-1") && md.contains("published"));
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

// ------------------------------------------------------------- the cache cannot lie

/// The CPU features the FFT and BLAS-like kernels choose code by at run
/// time: digests are valid per class of CPU.
fn cpu_class() -> String {
    #[cfg(target_arch = "x86_64")]
    {
        let f = [
            ("sse4.1", std::arch::is_x86_feature_detected!("sse4.1")),
            ("avx", std::arch::is_x86_feature_detected!("avx")),
            ("avx2", std::arch::is_x86_feature_detected!("avx2")),
            ("fma", std::arch::is_x86_feature_detected!("fma")),
            ("avx512f", std::arch::is_x86_feature_detected!("avx512f")),
        ];
        let on: Vec<&str> = f.iter().filter(|x| x.1).map(|x| x.0).collect();
        format!("x86_64 {}", on.join(" "))
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        std::env::consts::ARCH.to_string()
    }
}

/// Every node of `quick`: its stage, the stage's version and the content
/// hash of its primary output, against `tests/golden/quick_outputs.tsv`. A
/// stage whose output changed while its `VERSION` did not fails here (bump
/// the version); a deliberate change is recorded with `make golden`. The
/// digests hold for one CPU class (the FFT picks SIMD code at run time): on
/// another class the test says so and checks nothing.
#[test]
fn stage_outputs_match_their_versions() {
    let golden_path = repo().join("tests/golden/quick_outputs.tsv");
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "q.yaml", |t| t);
    assert!(
        run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()])
            .status
            .success()
    );
    let manifest: Value = serde_json::from_slice(
        &std::fs::read(dir.path().join("data/experiments/quick/manifest.json")).unwrap(),
    )
    .unwrap();
    let mut rows = vec![];
    for (label, n) in manifest["nodes"].as_object().unwrap() {
        let stage = n["stage"].as_str().unwrap();
        let key = n["key"].as_str().unwrap();
        let (t, _, _) = Lake::read_path(
            &dir.path()
                .join("data/lake")
                .join(stage)
                .join(format!("{key}.parquet")),
        )
        .unwrap();
        rows.push(format!(
            "{label}\t{stage}\t{}\t{}",
            n["version"],
            t.fingerprint()
        ));
    }
    let text = format!("cpu\t{}\n{}\n", cpu_class(), rows.join("\n"));
    if std::env::var_os("SUSPLAB_REFRESH_GOLDEN").is_some() {
        std::fs::create_dir_all(golden_path.parent().unwrap()).unwrap();
        std::fs::write(&golden_path, &text).unwrap();
        return;
    }
    let golden = std::fs::read_to_string(&golden_path)
        .expect("tests/golden/quick_outputs.tsv (make golden)");
    let class = golden
        .lines()
        .next()
        .unwrap_or("")
        .trim_start_matches("cpu\t")
        .to_string();
    if class != cpu_class() {
        eprintln!(
            "stage digests were recorded on `{class}`, this CPU is `{}`: not compared",
            cpu_class()
        );
        return;
    }
    let old: std::collections::BTreeMap<&str, (&str, &str, &str)> = golden
        .lines()
        .skip(1)
        .filter_map(|l| {
            let f: Vec<&str> = l.split('\t').collect();
            (f.len() == 4).then(|| (f[0], (f[1], f[2], f[3])))
        })
        .collect();
    let mut problems = vec![];
    for r in &rows {
        let f: Vec<&str> = r.split('\t').collect();
        match old.get(f[0]) {
            None => problems.push(format!("{}: new node, not in the golden file (make golden)", f[0])),
            Some((_, v, d)) if *v == f[2] && *d != f[3] => problems.push(format!(
                "{}: the output of stage {} changed but its VERSION ({v}) did not: bump it, then `make golden`",
                f[0], f[1]
            )),
            Some((_, v, d)) if *v != f[2] && *d != f[3] => {
                problems.push(format!("{}: stage {} is now version {} (was {v}): record it with `make golden`", f[0], f[1], f[2]))
            }
            _ => {}
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    assert_eq!(
        old.len(),
        rows.len(),
        "nodes removed since the golden file (make golden)"
    );
}

/// The engine's module graph has no cycle: `stage` ← `dag` ← `nodes` ←
/// `exec` ← `cli`, with leaves below (module doc of `lib.rs`). Read from
/// the `crate::…` paths of each top-level module's files.
#[test]
fn pipeline_modules_import_no_cycle() {
    let src = repo().join("pipeline/src");
    let mut edges: std::collections::BTreeMap<String, std::collections::BTreeSet<String>> =
        Default::default();
    let mut files = vec![];
    let mut stack = vec![src.clone()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                files.push(p);
            }
        }
    }
    for f in &files {
        let rel = f.strip_prefix(&src).unwrap();
        let module = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy()
            .trim_end_matches(".rs")
            .to_string();
        if module == "lib" || module == "main" {
            continue;
        }
        let text = std::fs::read_to_string(f).unwrap();
        // Outside doc comments and tests.
        let code: String = text
            .split("#[cfg(test)]")
            .next()
            .unwrap()
            .lines()
            .filter(|l| !l.trim_start().starts_with("//"))
            .collect::<Vec<_>>()
            .join("\n");
        for (i, _) in code.match_indices("crate::") {
            let rest = &code[i + 7..];
            let name: String = rest
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            if !name.is_empty() && name != module {
                edges.entry(module.clone()).or_default().insert(name);
            }
        }
        edges.entry(module).or_default();
    }
    // Depth-first search for a back edge.
    fn visit(
        m: &str,
        edges: &std::collections::BTreeMap<String, std::collections::BTreeSet<String>>,
        state: &mut std::collections::BTreeMap<String, u8>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        match state.get(m) {
            Some(2) => return None,
            Some(1) => {
                let mut cycle = path.clone();
                cycle.push(m.to_string());
                return Some(cycle);
            }
            _ => {}
        }
        state.insert(m.to_string(), 1);
        path.push(m.to_string());
        for n in edges.get(m).into_iter().flatten() {
            if let Some(c) = visit(n, edges, state, path) {
                return Some(c);
            }
        }
        path.pop();
        state.insert(m.to_string(), 2);
        None
    }
    let mut state = Default::default();
    for m in edges.keys() {
        if let Some(c) = visit(m, &edges, &mut state, &mut vec![]) {
            panic!("module cycle: {}", c.join(" → "));
        }
    }
    assert!(edges.len() > 10, "{edges:?}");
}

/// A node this experiment never computed is explained against its last
/// computation by another experiment (same label), naming the parameter.
#[test]
fn plan_explains_against_another_experiment() {
    let dir = tempfile::tempdir().unwrap();
    let a = write_quick_variant(dir.path(), "a.yaml", |t| t);
    assert!(
        run_in(dir.path(), &["-q", "run", a.to_str().unwrap()])
            .status
            .success()
    );
    let b = write_quick_variant(dir.path(), "b.yaml", |t| {
        t.replace("name: quick", "name: other") + "vehicle:\n  tire_stiffness_n_per_m: 190000\n"
    });
    let o = run_in(dir.path(), &["plan", "--verbose", b.to_str().unwrap()]);
    let s = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        s.contains("parameter vehicle.kt changed 170000.0 → 190000.0 (against its last computation, by experiment quick)"),
        "{s}"
    );
    // Nodes the two share are cached for the new experiment already.
    assert!(
        s.lines()
            .any(|l| l.starts_with("  cached") && l.contains("road/short_s0")),
        "{s}"
    );
}

// ------------------------------------------------------------- slurm

/// Whether the Slurm cluster (`make slurm-up`) answers. Prints why a test
/// skips; with `SUSPLAB_REQUIRE_SLURM=1` (set by `.ci/run` once the cluster
/// is up) a missing cluster fails the test instead.
fn slurm_up(test: &str) -> bool {
    // A node that is finishing another test's job reports `completing` for a
    // few seconds; it still takes work. A node in another state is asked
    // again for up to 30 s; a cluster that does not answer is not retried.
    let usable = ["idle", "mix", "alloc", "completing"];
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(30);
    let why = loop {
        let (why, retry) = match Command::new("sinfo").args(["-h", "-o", "%T"]).output() {
            Err(_) => (Some("sbatch/sinfo are not on PATH".to_string()), false),
            Ok(o) if !o.status.success() => (
                Some(format!(
                    "the cluster does not answer: {}",
                    String::from_utf8_lossy(&o.stderr).trim()
                )),
                false,
            ),
            Ok(o) => {
                let s = String::from_utf8_lossy(&o.stdout).into_owned();
                let bad = !usable.iter().any(|st| s.contains(st));
                (
                    bad.then(|| format!("no usable node (sinfo: {})", s.trim())),
                    bad,
                )
            }
        };
        if !retry || std::time::Instant::now() >= deadline {
            break why;
        }
        std::thread::sleep(std::time::Duration::from_millis(500));
    };
    match why {
        None => true,
        Some(why) if std::env::var("SUSPLAB_REQUIRE_SLURM").is_ok_and(|v| v == "1") => {
            panic!("{test}: Slurm required but {why}; start it with `make slurm-up`")
        }
        Some(why) => {
            eprintln!("SKIPPED {test}: {why}; start a one-node cluster with `make slurm-up`");
            false
        }
    }
}

/// Node logs of every submission in a data folder.
fn slurm_logs(data: &Path) -> Vec<(PathBuf, String)> {
    let mut out = vec![];
    for sub in std::fs::read_dir(data.join("slurm")).unwrap().flatten() {
        if !sub.path().is_dir() {
            continue;
        }
        for f in std::fs::read_dir(sub.path()).unwrap().flatten() {
            let text = std::fs::read_to_string(f.path()).unwrap_or_default();
            out.push((f.path(), text));
        }
    }
    out
}

fn node_count(dir: &Path, exp: &str) -> usize {
    let o = run_in(dir, &["plan", "--json", exp]);
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    v["nodes"].as_array().unwrap().len()
}

/// `quick` through Slurm gives the same decoded results as a local run;
/// `status` shows the jobs; a second submission submits nothing new.
#[test]
fn slurm_quick_matches_a_local_run() {
    if !slurm_up("slurm_quick_matches_a_local_run") {
        return;
    }
    let local = tempfile::tempdir().unwrap();
    let o = run_in(local.path(), &["-q", "run"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "quick.yaml", |t| t);
    let o = run_in(
        dir.path(),
        &["run", "--executor", "slurm", exp.to_str().unwrap()],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("node jobs done"), "{}", stderr(&o));
    let a = content_hashes(&local.path().join("data/experiments/quick"));
    let b = content_hashes(&dir.path().join("data/experiments/quick"));
    assert!(!a.is_empty());
    assert_eq!(a, b);
    let st = String::from_utf8_lossy(&run_in(dir.path(), &["status"]).stdout).into_owned();
    assert!(st.contains("quick: complete"), "{st}");
    assert!(
        st.contains("slurm submission") && st.contains("COMPLETED"),
        "{st}"
    );
    // Everything cached: only the publish job is submitted.
    let o = run_in(
        dir.path(),
        &[
            "run",
            "--executor",
            "slurm",
            "--no-wait",
            exp.to_str().unwrap(),
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert_eq!(out.lines().count(), 1, "{out}");
    assert!(out.contains("publish"), "{out}");
}

/// A failing node is reported with its label, exit code and log; the
/// branches that do not need it complete; after fixing the input a
/// re-submission finishes the experiment.
#[test]
fn slurm_failure_is_reported_and_resubmission_finishes() {
    if !slurm_up("slurm_failure_is_reported_and_resubmission_finishes") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "f.yaml", |t| {
        t + "selection:\n  rules:\n    - {class: D, targets: [min, ignore, min, ignore], max_suspension_rms_m: 0.0001, combine: max}\n    - {class: C, targets: [ignore, ignore, min, !near 0.333], weights: [0, 0, 1, 1]}\n    - {class: B, targets: [!near 0.667, !near 0.333, min, !near 0.667], weights: [1, 0.5, 0.5, 1]}\n    - {class: A, targets: [max, min, ignore, max]}\n"
    });
    let e = exp.to_str().unwrap();
    let o = run_in(dir.path(), &["run", "--executor", "slurm", e]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    let line = err
        .lines()
        .find(|l| l.trim_start().starts_with("selection:"))
        .unwrap_or_else(|| panic!("selection reported in {err}"));
    assert!(line.contains("exit code 1:0"), "{line}");
    let log = line.rsplit("log ").next().unwrap().trim();
    let text = std::fs::read_to_string(log).unwrap();
    assert!(
        text.contains("no design of the 504.5 kg Pareto set"),
        "{text}"
    );
    assert!(err.contains("thresholds: skipped"), "{err}");
    let plan =
        String::from_utf8_lossy(&run_in(dir.path(), &["plan", "--verbose", e]).stdout).into_owned();
    for done in [
        "road/short_s0",
        "grid/504.5kg",
        "pareto/504.5kg",
        "invariance",
    ] {
        assert!(
            plan.lines()
                .any(|l| l.starts_with("  cached") && l.split_whitespace().nth(2) == Some(done)),
            "{done} cached:\n{plan}"
        );
    }
    let st = String::from_utf8_lossy(&run_in(dir.path(), &["status"]).stdout).into_owned();
    assert!(st.contains("quick: failed"), "{st}");
    // Fix the input and submit again: only the missing nodes run.
    write_quick_variant(dir.path(), "f.yaml", |t| t);
    let o = run_in(dir.path(), &["run", "--executor", "slurm", e]);
    assert!(o.status.success(), "{}", stderr(&o));
    let st = String::from_utf8_lossy(&run_in(dir.path(), &["status"]).stdout).into_owned();
    assert!(st.contains("quick: complete"), "{st}");
    let local = local_quick();
    assert_eq!(
        content_hashes(&local.path().join("data/experiments/quick")),
        content_hashes(&dir.path().join("data/experiments/quick"))
    );
}

/// A data folder holding a local run of the embedded `quick`.
fn local_quick() -> tempfile::TempDir {
    let local = tempfile::tempdir().unwrap();
    let o = run_in(local.path(), &["-q", "run"]);
    assert!(o.status.success(), "{}", stderr(&o));
    local
}

/// The recorded Slurm submissions of experiment `exp` in a data folder.
fn slurm_records(data: &Path, exp: &str) -> Vec<Value> {
    let Ok(rd) = std::fs::read_dir(data.join("experiments").join(exp).join("slurm")) else {
        return vec![];
    };
    rd.flatten()
        .filter(|e| e.path().extension().is_some_and(|x| x == "json"))
        .map(|e| serde_json::from_slice(&std::fs::read(e.path()).unwrap()).unwrap())
        .collect()
}

/// Writes the release file of a test pause point when dropped, so a
/// failing test does not leave a batch job held forever.
struct Release(PathBuf);

impl Drop for Release {
    fn drop(&mut self) {
        let _ = std::fs::write(&self.0, b"");
    }
}

/// A node's job cancelled while the node runs (`scancel`; the node is held
/// at the test pause point, claimed, so the cancel always hits a running
/// node): the submitter names the node, the job's state, its exit code and
/// its log, reports the dependents as skipped and exits 1; every node that
/// does not depend on it completes; a re-submission computes only what is
/// missing and the results decode identical to a local run's.
#[test]
fn slurm_job_cancelled_mid_run_is_reported_and_resubmission_finishes() {
    if !slurm_up("slurm_job_cancelled_mid_run_is_reported_and_resubmission_finishes") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "quick.yaml", |t| t);
    let e = exp.to_str().unwrap();
    let data = dir.path().join("data");
    let release = Release(dir.path().join("release"));
    let victim = "pareto/504.5kg";
    let child = bin()
        .current_dir(dir.path())
        .env("SUSPLAB_TEST_PAUSE_NODE", victim)
        .env("SUSPLAB_TEST_PAUSE_FILE", &release.0)
        .args(["--data", "data", "run", "--executor", "slurm", e])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let marker = dir.path().join("release.paused");
    let t0 = std::time::Instant::now();
    let job = loop {
        let job = slurm_records(&data, "quick").iter().find_map(|r| {
            r["jobs"].as_array().unwrap().iter().find_map(|j| {
                (j["label"] == victim).then(|| j["job_id"].as_str().unwrap().to_string())
            })
        });
        if let Some(job) = job.filter(|_| marker.exists()) {
            break job;
        }
        assert!(
            t0.elapsed().as_secs() < 120,
            "{victim} never reached its pause point"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    let o = Command::new("scancel").arg(&job).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let o = child.wait_with_output().unwrap();
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    let line = err
        .lines()
        .find(|l| l.trim_start().starts_with(&format!("{victim}:")))
        .unwrap_or_else(|| panic!("{victim} reported in {err}"));
    assert!(
        line.contains(&format!("job {job} CANCELLED")) && line.contains("exit code "),
        "{line}"
    );
    let log = line.rsplit("log ").next().unwrap().trim();
    assert!(Path::new(log).is_file(), "{line}");
    for skipped in ["selection: skipped", "tables: skipped", "report: skipped"] {
        assert!(err.contains(skipped), "{skipped} in {err}");
    }
    assert!(
        err.contains(&format!(
            "ga_quality/504.5kg: skipped: input {victim} is missing"
        )),
        "{err}"
    );
    let plan =
        String::from_utf8_lossy(&run_in(dir.path(), &["plan", "--verbose", e]).stdout).into_owned();
    for done in [
        "road/short_s0",
        "road/short_s1",
        "grid/504.5kg",
        "extremes/504.5kg",
        "invariance",
    ] {
        assert!(
            plan.lines()
                .any(|l| l.starts_with("  cached") && l.split_whitespace().nth(2) == Some(done)),
            "{done} cached:\n{plan}"
        );
    }
    // The cancelled job's claim died with its process: the re-submission
    // takes it over and runs only the 12 missing nodes (the victim and
    // the 11 that read it, the report page among them).
    let o = run_in(dir.path(), &["run", "--executor", "slurm", e]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("12 of 12 node jobs succeeded"),
        "{}",
        stderr(&o)
    );
    let local = local_quick();
    assert_eq!(
        content_hashes(&local.path().join("data/experiments/quick")),
        content_hashes(&dir.path().join("data/experiments/quick"))
    );
    drop(release);
}

/// Two submissions of one experiment at once: every node is computed once.
#[test]
fn slurm_concurrent_submissions_compute_each_node_once() {
    if !slurm_up("slurm_concurrent_submissions_compute_each_node_once") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "quick.yaml", |t| t);
    let e = exp.to_str().unwrap();
    let spawn = || {
        bin()
            .current_dir(dir.path())
            .args(["--data", "data", "run", "--executor", "slurm", e])
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (a, b) = (spawn(), spawn());
    for c in [a, b] {
        let o = c.wait_with_output().unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let data = dir.path().join("data");
    // Each submitter kept its own record and log folder.
    let mut ids: Vec<String> = slurm_records(&data, "quick")
        .iter()
        .map(|r| r["submission"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(ids.len(), 2, "{ids:?}");
    assert_ne!(ids[0], ids[1]);
    // `status` shows the later one.
    ids.sort_by_key(|id| {
        let (ms, pid) = id.split_once('-').unwrap();
        (ms.parse::<u64>().unwrap(), pid.parse::<u64>().unwrap())
    });
    let st = String::from_utf8_lossy(&run_in(dir.path(), &["status"]).stdout).into_owned();
    assert!(
        st.contains(&format!("slurm submission {}", ids[1])),
        "{ids:?} {st}"
    );
    let local = local_quick();
    assert_eq!(
        content_hashes(&local.path().join("data/experiments/quick")),
        content_hashes(&data.join("experiments/quick"))
    );
    // Every node's stage ran in exactly one job of the two submissions
    // (the other job of the node found it claimed or in the lake).
    let logs = slurm_logs(&data);
    let mut runs: std::collections::BTreeMap<String, usize> = Default::default();
    for (p, t) in &logs {
        let name = p.file_stem().unwrap().to_string_lossy().into_owned();
        if name != "publish" {
            *runs.entry(name).or_default() += usize::from(t.contains("susplab: 1 computed"));
        }
    }
    let n = node_count(dir.path(), e);
    assert_eq!(runs.len(), n, "{runs:?}");
    assert!(runs.values().all(|c| *c == 1), "{runs:?} in {logs:#?}");
}

/// The thesis reproduction (268 nodes, 20 seeds) through Slurm gives the
/// same decoded results, table by table, as a local run. About two minutes
/// on the one-node cluster of a 2-core machine (README, "Overhead per
/// node"); like the other Slurm tests it skips without a cluster, and fails
/// without one under `SUSPLAB_REQUIRE_SLURM=1`.
#[test]
fn slurm_thesis_matches_a_local_run() {
    if !slurm_up("slurm_thesis_matches_a_local_run") {
        return;
    }
    let exp = repo().join("experiments/thesis.yaml");
    let e = exp.to_str().unwrap();
    let local = tempfile::tempdir().unwrap();
    let o = run_in(local.path(), &["-q", "run", e]);
    assert!(o.status.success(), "{}", stderr(&o));
    let dir = tempfile::tempdir().unwrap();
    let o = run_in(dir.path(), &["run", "--executor", "slurm", e]);
    assert!(o.status.success(), "{}", stderr(&o));
    let n = node_count(dir.path(), e);
    assert!(
        stderr(&o).contains(&format!("{n} of {n} node jobs succeeded")),
        "{}",
        stderr(&o)
    );
    let a = content_hashes(&local.path().join("data/experiments/thesis"));
    let b = content_hashes(&dir.path().join("data/experiments/thesis"));
    assert!(a.len() > 200, "{} tables", a.len());
    assert_eq!(a, b);
}

// ------------------------------------------------------------- report.html

/// The text content of `svg`, after checking that its tags nest.
fn svg_text(svg: &str) -> Result<String, String> {
    let mut stack: Vec<String> = vec![];
    let mut text = String::new();
    let mut rest = svg;
    while let Some(lt) = rest.find('<') {
        text.push_str(&rest[..lt]);
        let gt = rest[lt..].find('>').ok_or("unclosed tag")? + lt;
        let tag = &rest[lt + 1..gt];
        rest = &rest[gt + 1..];
        if let Some(name) = tag.strip_prefix('/') {
            let open = stack.pop().ok_or(format!("stray </{name}>"))?;
            if open != name.trim() {
                return Err(format!("<{open}> closed by </{name}>"));
            }
        } else if !tag.ends_with('/') && !tag.starts_with('!') && !tag.starts_with('?') {
            stack.push(tag.split_whitespace().next().unwrap_or("").to_string());
        }
    }
    if stack.is_empty() {
        Ok(text)
    } else {
        Err(format!("unclosed {stack:?}"))
    }
}

/// `susplab report` on `quick`: the page exists where it says; every
/// inline SVG nests and carries its axis labels with units as text; every
/// table header of tables.md is a header of the page, the published
/// columns marked; every link points at a file beside it; nothing is
/// loaded from elsewhere.
#[test]
fn report_html_has_every_table_figure_and_file() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "q.yaml", |t| t);
    let o = run_in(dir.path(), &["-q", "report", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let printed = String::from_utf8_lossy(&o.stdout).trim().to_string();
    let exp_dir = dir.path().join("data/experiments/quick");
    let page = exp_dir.join("report.html");
    assert_eq!(
        Path::new(&printed).canonicalize().unwrap(),
        page.canonicalize().unwrap()
    );
    let html = std::fs::read_to_string(&page).unwrap();

    // Figures: the design-space ones and the recorded run's.
    let svgs: Vec<&str> = html
        .match_indices("<svg")
        .map(|(i, _)| {
            let end = html[i..].find("</svg>").expect("closed svg") + i + "</svg>".len();
            &html[i..end]
        })
        .collect();
    assert!(svgs.len() >= 4, "{} inline SVGs", svgs.len());
    let units = [
        "(m/s²)",
        "(m)",
        "(s)",
        "(–)",
        "(N·s/m)",
        "(N/m)",
        "(%)",
        "(m³)",
        "(cycles/m)",
        "(kN/m)",
        "(kN·s/m)",
    ];
    for (k, s) in svgs.iter().enumerate() {
        let text = svg_text(s).unwrap_or_else(|e| panic!("SVG {k}: {e}"));
        let labelled = units.iter().map(|u| text.matches(u).count()).sum::<usize>();
        assert!(
            labelled >= 2,
            "SVG {k} lacks x and y labels with units: {}",
            &text[..text.len().min(300)]
        );
    }
    assert!(html.contains("Time (s)") && html.contains("Acceleration (m/s²)"));

    // Tables: every header cell of tables.md.
    let md = std::fs::read_to_string(exp_dir.join("tables.md")).unwrap();
    let lines: Vec<&str> = md.lines().collect();
    let mut headers = 0;
    for w in lines.windows(2) {
        if w[0].starts_with('|') && w[1].starts_with("|---") {
            for cell in w[0].trim_matches('|').split('|').map(str::trim) {
                let esc = cell.replace('&', "&amp;").replace('<', "&lt;");
                assert!(
                    html.contains(&format!("<th>{esc}</th>"))
                        || html.contains(&format!("<th class=\"published\">{esc}</th>")),
                    "header {cell:?} missing"
                );
                headers += 1;
            }
        }
    }
    assert!(headers > 30, "{headers} headers");
    assert!(html.contains("<th class=\"published\">published ks</th>"));

    // Links: every one resolves beside the page; nothing from elsewhere.
    let mut links = 0;
    for (i, _) in html.match_indices("href=\"") {
        let target = &html[i + 6..i + 6 + html[i + 6..].find('"').unwrap()];
        if target.starts_with('#') {
            continue;
        }
        assert!(!target.contains("://"), "external link {target}");
        assert!(exp_dir.join(target).exists(), "broken link {target}");
        links += 1;
    }
    assert!(links > 15, "{links} links");
    for needle in [
        "rrd/504.5kg_short_s0.rrd",
        "tables_4.parquet",
        "manifest.json",
    ] {
        assert!(html.contains(&format!("href=\"{needle}\"")), "{needle}");
    }
    assert!(!html.contains(" src=") && !html.contains("<link"));
    assert!(
        html.contains("\nname: quick\n") && html.contains("\nsweep:\n"),
        "resolved YAML missing"
    );
}

/// Whether headless Chromium can be driven: Debian's chromium and
/// chromium-driver and selenium for python3. Prints why a test skips; with
/// `SUSPLAB_REQUIRE_BROWSER=1` (set by `.ci/run`) a missing piece fails the
/// test instead.
fn browser_ready(test: &str) -> bool {
    let mut missing = vec![];
    for bin in ["/usr/bin/chromium", "/usr/bin/chromedriver"] {
        if !Path::new(bin).exists() {
            missing.push(bin.to_string());
        }
    }
    let selenium = Command::new("python3")
        .args(["-c", "import selenium"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !selenium {
        missing.push("python3's selenium".into());
    }
    if missing.is_empty() {
        return true;
    }
    let why = format!("{} missing", missing.join(", "));
    if std::env::var("SUSPLAB_REQUIRE_BROWSER").is_ok_and(|v| v == "1") {
        panic!(
            "{test}: a browser is required but {why}; apt-get install chromium chromium-driver; pip install selenium"
        );
    }
    eprintln!(
        "SKIPPED {test}: {why} (apt-get install chromium chromium-driver; pip install selenium)"
    );
    false
}

/// `report.html` of `quick` in headless Chromium: no console error, no
/// broken image, every inline SVG rendered; a screenshot in the scratch
/// folder (tests/browser/check_report.py).
#[test]
fn report_html_renders_in_chromium() {
    if !browser_ready("report_html_renders_in_chromium") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "q.yaml", |t| t);
    let o = run_in(dir.path(), &["-q", "report", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let page = dir.path().join("data/experiments/quick/report.html");
    let shot = dir.path().join("look/report.png");
    let o = Command::new("python3")
        .arg(repo().join("tests/browser/check_report.py"))
        .arg(&page)
        .arg(&shot)
        .output()
        .expect("python3 on PATH");
    let out = String::from_utf8_lossy(&o.stdout);
    eprintln!("{out}");
    assert!(o.status.success(), "{out}\n{}", stderr(&o));
    assert!(
        out.contains("load time: ") && out.lines().last() == Some("ok"),
        "{out}"
    );
    let png = std::fs::read(&shot).unwrap();
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n") && png.len() > 10_000);
}

// ---- Field sweeps, comparison and the newcomer-mistake corpus ----

/// A sweep over the tire with three values shares every node the tire
/// does not reach (the roads), says so in `plan`, publishes each variant in
/// its folder and one stacked `tables_4.parquet` with the swept column; two
/// variants compare paired (same roads).
#[test]
fn a_field_sweep_shares_nodes_and_compares_paired() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "tiresweep.yaml", |t| {
        t.replace("name: quick", "name: tiresweep").replace(
            "  seed: [0, 1]\n",
            "  seed: [0, 1, 2]\n  fields:\n    vehicle.tire_stiffness_n_per_m: [150000, 170000, 190000]\n",
        )
    });
    let e = exp.to_str().unwrap();
    let plan = run_in(dir.path(), &["plan", e]);
    let text = String::from_utf8_lossy(&plan.stdout).into_owned();
    assert!(plan.status.success(), "{}", stderr(&plan));
    assert!(
        text.contains("3 variants (sweep.fields)")
            && text.contains("3 are shared by every variant"),
        "{text}"
    );
    let run = run_in(dir.path(), &["run", e]);
    assert!(run.status.success(), "{}", stderr(&run));
    let out = dir.path().join("data/experiments/tiresweep");
    for v in ["150000", "170000", "190000"] {
        assert!(
            out.join(format!("tire_stiffness_n_per_m-{v}/tables.md"))
                .is_file(),
            "{v}"
        );
    }
    // Another tire is not the thesis' car: its report says so.
    let md = std::fs::read_to_string(out.join("tire_stiffness_n_per_m-150000/tables.md")).unwrap();
    assert!(
        md.contains(
            "**Not the thesis' car:** the thesis' published columns are left out: vehicle differ(s)"
        ),
        "{md}"
    );
    let md = std::fs::read_to_string(out.join("tire_stiffness_n_per_m-170000/tables.md")).unwrap();
    assert!(!md.contains("Not the thesis' car"), "{md}");
    let (t, _, _) = Lake::read_path(&out.join("tables_4.parquet")).unwrap();
    let mut tires: Vec<u64> = t
        .f64s("vehicle.tire_stiffness_n_per_m")
        .unwrap()
        .iter()
        .map(|x| x.to_bits())
        .collect();
    tires.sort();
    tires.dedup();
    assert_eq!(tires.len(), 3);
    let cmp = run_in(
        dir.path(),
        &[
            "compare",
            "tiresweep/tire_stiffness_n_per_m-150000",
            "tiresweep/tire_stiffness_n_per_m-190000",
            "--metric",
            "tire_deflection_rms",
        ],
    );
    let text = String::from_utf8_lossy(&cmp.stdout).into_owned();
    assert!(cmp.status.success(), "{}", stderr(&cmp));
    assert!(
        text.contains("| thesis controller | 504.5 | short | tire_deflection_rms |"),
        "{text}"
    );
    assert!(text.contains("| paired |"), "{text}");
    // A second run computes nothing.
    let again = run_in(dir.path(), &["run", e]);
    assert_eq!(counts(&again).0, 0);
}

/// Pinned designs (`selection.designs`) and thresholds (`source: given`)
/// are the ones the controller uses: the `selection` table's Table 3-6
/// rows and the `thresholds` table's `used` column are exactly the file's.
#[test]
fn pinned_designs_and_thresholds_are_used() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "pinned.yaml", |t| {
        t.replace("name: quick", "name: pinned")
            + "selection:\n  designs: [[17600, 2000], [22500, 2800], [28400, 3200], [35200, 4500]]\n\
               thresholds:\n  source: given\n  values: [[20, 10, 5], [16, 8, 4], [15, 7.5, 3.75], [12, 6, 3]]\n"
    });
    let run = run_in(dir.path(), &["run", exp.to_str().unwrap()]);
    assert!(run.status.success(), "{}", stderr(&run));
    // The run ends with its headline, where the tables are, and a word on
    // its size (two seeds).
    let err = stderr(&run);
    assert!(
        err.contains(
            "headline: improvement of the semi-active car over passive [%], whole course, 504.5 kg"
        ),
        "{err}"
    );
    assert!(
        err.contains("short      sprung_accel_rms") && err.contains("(2 seed(s): no interval)"),
        "{err}"
    );
    assert!(
        err.contains("pinned/tables.md") && err.contains("a smoke test, not a result"),
        "{err}"
    );
    let out = dir.path().join("data/experiments/pinned");
    let (sel, _, _) = Lake::read_path(&out.join("selection.parquet")).unwrap();
    let scope = sel.strs("scope").unwrap();
    let rows: Vec<(f64, f64)> = (0..sel.num_rows())
        .filter(|&i| scope[i] == "all_masses")
        .map(|i| (sel.f64s("ks").unwrap()[i], sel.f64s("cs").unwrap()[i]))
        .collect();
    assert_eq!(
        rows,
        [
            (17600.0, 2000.0),
            (22500.0, 2800.0),
            (28400.0, 3200.0),
            (35200.0, 4500.0)
        ]
    );
    let (th, _, _) = Lake::read_path(&out.join("thresholds.parquet")).unwrap();
    let table = th.strs("table").unwrap();
    let used: Vec<f64> = (0..th.num_rows())
        .filter(|&i| table[i] == "3-8")
        .map(|i| th.f64s("used").unwrap()[i])
        .collect();
    assert_eq!(
        used,
        [
            20.0, 10.0, 5.0, 16.0, 8.0, 4.0, 15.0, 7.5, 3.75, 12.0, 6.0, 3.0
        ]
    );
    let md = std::fs::read_to_string(out.join("tables.md")).unwrap();
    assert!(
        md.contains("| Table 3-6 | pinned | D | 17600.00 | 2000.00 |"),
        "{md}"
    );
}

/// Every file of `tests/mistakes/` is a mistake a newcomer makes, with the
/// one-line message it must get (`# expect:`) and whether it is an error
/// (exit 2 before any stage runs, with `file:line:col`) or a plausibility
/// warning (printed; an error under `--strict`).
#[test]
fn newcomer_mistakes_get_their_one_line_message() {
    let corpus = repo().join("tests/mistakes");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&corpus)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    files.sort();
    assert!(files.len() >= 15, "{}", files.len());
    let dir = tempfile::tempdir().unwrap();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let header = |k: &str| {
            text.lines()
                .find_map(|l| l.strip_prefix(&format!("# {k}: ")))
                .unwrap_or_else(|| panic!("{}: no `# {k}:` line", f.display()))
                .to_string()
        };
        let (kind, expect) = (header("kind"), header("expect"));
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        let file = f.to_str().unwrap();
        let o = run_in(dir.path(), &["plan", file]);
        let err = stderr(&o);
        match kind.as_str() {
            "error" => {
                assert_eq!(o.status.code(), Some(2), "{name}: {err}");
                let lines: Vec<&str> = err.lines().filter(|l| !l.starts_with("warning")).collect();
                assert_eq!(lines.len(), 1, "{name}: one line: {err}");
                assert!(
                    lines[0].contains(&expect),
                    "{name}: want {expect:?} in {err}"
                );
                let at = lines[0].split(&format!("{name}:")).nth(1).unwrap_or("");
                let loc: Vec<&str> = at.splitn(3, ':').collect();
                assert!(
                    loc.len() == 3
                        && loc[0].parse::<usize>().is_ok()
                        && loc[1].parse::<usize>().is_ok(),
                    "{name}: no file:line:col in {err}"
                );
            }
            "warning" => {
                assert!(o.status.success(), "{name}: {err}");
                assert!(
                    err.lines()
                        .any(|l| l.starts_with("warning:") && l.contains(&expect)),
                    "{name}: want warning {expect:?} in {err}"
                );
                let strict = run_in(dir.path(), &["--strict", "plan", file]);
                assert_eq!(strict.status.code(), Some(2), "{name} --strict");
            }
            k => panic!("{name}: kind {k}"),
        }
    }
    // None reached a stage.
    assert!(lake_files(&dir.path().join("data")).is_empty());
}

// ------------------------------------------------- half car and full car

/// The shipped half- and full-car experiments load and validate (`plan`
/// exits 0 and lists their search nodes, and no thesis stage).
#[test]
fn vehicle_model_experiments_validate() {
    let dir = tempfile::tempdir().unwrap();
    for (file, model, searches) in [
        ("half_car.yaml", "half_car", 2),
        ("full_car.yaml", "full_car", 2),
        ("half_car_compare.yaml", "half_car", 20),
        ("full_car_compare.yaml", "full_car", 20),
    ] {
        let p = repo().join("experiments").join(file);
        let o = run_in(dir.path(), &["plan", p.to_str().unwrap(), "--json"]);
        assert!(o.status.success(), "{file}: {}", stderr(&o));
        let plan = String::from_utf8_lossy(&o.stdout);
        assert_eq!(
            plan.matches(&format!("mdof_search/{model}_")).count(),
            searches,
            "{file}"
        );
        assert!(plan.contains(&format!("mdof_quality/{model}")), "{file}");
        assert!(
            !plan.contains("\"evaluate/"),
            "{file}: thesis stages pruned"
        );
    }
    assert!(!dir.path().join("data/lake").exists(), "nothing ran");
}

/// Each bad vehicle_model value is one line naming file:line:column, the
/// field and the fix, exit 2, before anything runs.
#[test]
fn vehicle_model_refuses_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let head = "name: x\ntargets: [mdof_quality]\nvehicle_model:\n  kind: full_car\n";
    let cases: [(&str, &str, &[&str]); 5] = [
        (
            "inertia.yaml",
            "  pitch_inertia_kg_m2: 0\n",
            &[
                "inertia.yaml:5:3",
                "vehicle_model.pitch_inertia_kg_m2",
                "pitch inertia",
            ],
        ),
        (
            "negative.yaml",
            "  pitch_inertia_kg_m2: -10\n",
            &["negative.yaml:5:3", "vehicle_model.pitch_inertia_kg_m2"],
        ),
        (
            "axles.yaml",
            "  front_axle_m: 1.2\n  rear_axle_m: 1.4\n  wheelbase_m: 2.8\n",
            &[
                "axles.yaml:7:3",
                "vehicle_model.wheelbase_m",
                "1.2 + 1.4 = 2.6 m",
            ],
        ),
        (
            "gamma.yaml",
            "  coherence: {model: constant, gamma: 1.5}\n",
            &["gamma.yaml:5:", "vehicle_model.coherence.gamma", "[0, 1]"],
        ),
        (
            "kind.yaml",
            "  seat_x_m: 0.3\n  kindd: half_car\n",
            &["kind.yaml:6:", "kindd"],
        ),
    ];
    for (name, body, expect) in cases {
        let p = dir.path().join(name);
        std::fs::write(&p, format!("{head}{body}")).unwrap();
        assert_refused(dir.path(), &p, name, expect);
    }
    assert!(!dir.path().join("data/lake").exists(), "nothing ran");
}

/// A reduced half-car run (NSGA-II 12 × 5 and Sobol' at the same 60
/// evaluations, two seeds, a 256-design bounds sample) writes the
/// archives, the bounds, the quality table and the report, every table
/// with its `model` column; the Sobol' archive's evaluations equal the
/// GA's; each hypervolume lies in the reference box with a positive Monte
/// Carlo error; the paired differences average to the summary row.
#[test]
fn half_car_reduced_run_writes_archive_and_quality() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("hc.yaml");
    std::fs::write(
        &p,
        "name: hc\ntargets: [mdof_quality]\nobjectives: {nodes: 400}\nvehicle_model:\n  kind: half_car\n  search: {seeds: [1, 2], population: 12, generations: 5}\n  quality: {bounds_samples: 256, hv_samples: 20000}\n",
    )
    .unwrap();
    let o = run_in(dir.path(), &["-q", "run", p.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/hc");
    let read = |rel: &str| {
        let (t, _, _) = Lake::read_path(&out.join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"));
        assert!(
            t.num_rows() > 0 && t.strs("model").unwrap().iter().all(|v| v == "half_car"),
            "{rel}"
        );
        t
    };
    for method in ["nsga2", "sobol"] {
        for seed in [1, 2] {
            let a = read(&format!("mdof_search/half_car_{method}_s{seed}.parquet"));
            let names = a.strs("name").unwrap();
            for n in ["ks_front", "cs_rear", "comfort", "handling", "olley_ratio"] {
                assert!(names.iter().any(|x| x == n), "{method}: {n}");
            }
            let ev = names.iter().position(|n| n == "evaluations").unwrap();
            assert_eq!(a.f64s("value").unwrap()[ev], 60.0, "{method} s{seed}");
        }
    }
    read("mdof_bounds/half_car.parquet");
    let q = read("mdof_quality/half_car.parquet");
    let (seed, metric, value, se) = (
        q.i64s("seed").unwrap(),
        q.strs("metric").unwrap(),
        q.f64s("value").unwrap(),
        q.f64s("mc_std_error").unwrap(),
    );
    let mut diffs = vec![];
    let mut summary = None;
    for i in 0..q.num_rows() {
        let (s, k, v) = (seed[i], metric[i].as_str(), value[i]);
        if k == "hypervolume" && s > 0 {
            assert!(v > 0.0 && v <= 1.1f64.powi(3), "{s}: {v}");
            assert!(se[i] > 0.0);
        }
        if k == "hv_difference" {
            if s > 0 {
                diffs.push(v);
            } else {
                summary = Some(v);
            }
        }
    }
    assert_eq!(diffs.len(), 2);
    let mean = (diffs[0] + diffs[1]) / 2.0;
    assert!((summary.unwrap() - mean).abs() < 1e-15);
    let md = std::fs::read_to_string(out.join("half_car.md")).unwrap();
    assert!(md.contains("HV(NSGA-II) − HV(Sobol')"), "{md}");
}

// ------------------------------------------------------------- the pneumatic spring

/// `quick` with 10 s segments and a `pneumatic:` section (`extra` is the
/// section's body, indented by two spaces).
fn pneumatic_variant(dir: &Path, name: &str, extra: &str) -> PathBuf {
    write_quick_variant(dir, name, |t| {
        format!(
            "{}pneumatic:\n{extra}",
            t.replace("duration_s: 30", "duration_s: 10").replace(
                "name: quick",
                &format!("name: {}", name.trim_end_matches(".yaml"))
            )
        )
    })
}

/// The shipped pneumatic experiments validate and expand.
#[test]
fn pneumatic_experiments_validate() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["pneumatic.yaml", "heavy_vehicle.yaml"] {
        let p = repo().join("experiments").join(name);
        if name == "heavy_vehicle.yaml" && !p.exists() {
            continue;
        }
        let o = run_in(dir.path(), &["plan", p.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(0), "{name}: {}", stderr(&o));
        let plan = String::from_utf8_lossy(&o.stdout).into_owned();
        assert!(plan.contains("pneumatic_schedule"), "{name}");
    }
}

/// Each bad value of the section is refused before anything runs, in one
/// line naming the file, line and column and the field: a volume <= 0, `n`
/// outside [1, 1.4], a supply below the ambient, a volume factor <= 0, and
/// a design the spring cannot reach (the passive one, known at load).
#[test]
fn pneumatic_bad_inputs_are_located() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &str, &[&str]); 5] = [
        (
            "vol.yaml",
            "  v1_dead_m3: 0\n",
            &[":2", "pneumatic.v1_dead_m3", "m^3"],
        ),
        ("n.yaml", "  n: 1.5\n", &["pneumatic.n", "[1, 1.4]"]),
        (
            "supply.yaml",
            "  p_supply_pa: 90000\n",
            &["pneumatic.p_supply_pa", "above the ambient"],
        ),
        (
            "factor.yaml",
            "  volume_factors: [1.25, -1]\n",
            &["pneumatic.volume_factors[1]", "> 0"],
        ),
        (
            "reach.yaml",
            "  p_supply_pa: 800000\n",
            &[
                "field `pneumatic`",
                "out of the spring's reach",
                "reaches ks in",
            ],
        ),
    ];
    for (name, body, expect) in cases {
        let p = pneumatic_variant(dir.path(), name, body);
        let text = std::fs::read_to_string(&p).unwrap();
        let line = text.lines().count();
        let o = run_in(dir.path(), &["plan", p.to_str().unwrap()]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{name}: one line: {e}");
        // The section is the file's last two lines: the error points into it.
        let at_value = format!("{name}:{line}:");
        let at_section = format!("{name}:{}:1", line - 1);
        assert!(
            e.contains(&at_value) || e.contains(&at_section),
            "{name}: expected {at_value} or {at_section} in {e}"
        );
        for x in expect.iter().filter(|x| !x.starts_with(':')) {
            assert!(e.contains(x), "{name}: expected {x:?} in {e}");
        }
        let o = run_in(dir.path(), &["-q", "run", p.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{name}");
        assert!(
            !dir.path().join("data/lake").exists(),
            "{name}: nothing ran"
        );
    }
}

/// A reduced pneumatic run at pipeline level (20 s course, two seeds):
/// the documented spring's schedule holds every selected design at ride
/// height with its stiffness (eq. 3 and the central difference within
/// 0.5 %) and the report is written; a spring with volumes so large that it
/// is nearly linear, with instantaneous charge changes, reproduces the
/// linear `evaluate` numbers within 1 % on every Tables 4-x metric, part
/// and suspension (found: below 1e-4 %).
#[test]
fn pneumatic_reduced_run_checks_schedule_and_linear_limit() {
    let dir = tempfile::tempdir().unwrap();
    let p = pneumatic_variant(dir.path(), "pn_doc.yaml", "  volume_factors: [1.25]\n");
    let o = run_in(dir.path(), &["-q", "run", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/pn_doc");
    let (t, _, _) = Lake::read_path(&out.join("pneumatic_schedule.parquet")).unwrap();
    let ok = t.bools("feasible").unwrap();
    let design = t.strs("design").unwrap();
    let factor = t.f64s("volume_factor").unwrap();
    assert_eq!(t.num_rows(), 2 * 5);
    for i in 0..t.num_rows() {
        assert!(
            ok[i],
            "{} × {}: {}",
            design[i],
            factor[i],
            t.strs("reason").unwrap()[i]
        );
        for col in ["stiffness_error_pct", "stiffness_fd_error_pct"] {
            let e = t.opt_f64s(col).unwrap()[i].unwrap();
            assert!(e.abs() < 0.5, "{col} {} × {}: {e} %", design[i], factor[i]);
        }
    }
    let md = std::fs::read_to_string(out.join("pneumatic/pneumatic.md")).unwrap();
    for s in [
        "Pressure schedule",
        "Transitions",
        "Deviation",
        "Switch records",
        "Volume sweep",
    ] {
        assert!(md.contains(s), "{s} missing from pneumatic.md");
    }
    let (tr, _, _) = Lake::read_path(&out.join("pneumatic_transitions.parquet")).unwrap();
    assert_eq!(tr.num_rows(), 12);
    assert!(
        tr.opt_f64s("tau_fit_s")
            .unwrap()
            .iter()
            .all(|x| x.is_some_and(|t| t > 0.0))
    );

    let p = pneumatic_variant(
        dir.path(),
        "pn_lin.yaml",
        "  a1_m2: 0.2\n  a2_m2: 0.198\n  v1_dead_m3: 20\n  v2_dead_m3: 20\n  stroke_m: 0.5\n  p_supply_pa: 2.0e7\n  valving: instant\n",
    );
    let o = run_in(dir.path(), &["-q", "run", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/pn_lin");
    let (d, _, _) = Lake::read_path(&out.join("pneumatic_deviation.parquet")).unwrap();
    let metric = d.strs("metric").unwrap();
    let dev = d.f64s("deviation_pct").unwrap();
    let mut checked = 0;
    for i in 0..d.num_rows() {
        if stages::evaluation::METRICS
            .iter()
            .any(|(m, _)| *m == metric[i])
        {
            assert!(dev[i].abs() < 1.0, "{}: {} %", metric[i], dev[i]);
            checked += 1;
        }
    }
    // 5 metrics × 3 parts × 2 suspensions.
    assert_eq!(checked, 30);
}

/// `pneumatic.ga` at two masses (454.5 and 554.5 kg) on the spring with
/// volumes × 2, whose reach at 554.5 kg (below 26.7 kN/m) cuts into the
/// design box: every archived design of the constrained GA has a pressure
/// schedule within [ambient, supply] at each mass its table serves
/// (checked here with the spring's own `schedule`, not the GA's violation),
/// while the unconstrained `pareto` archive leaves the reach; the
/// mass-table comparison pairs both tables' runs on the same roads, and its
/// means are the published `evaluate` variants' own numbers (recomputed
/// here to 1e-12).
#[test]
fn pneumatic_constrained_ga_and_mass_table() {
    let dir = tempfile::tempdir().unwrap();
    let p = write_quick_variant(dir.path(), "pn_ga.yaml", |t| {
        format!(
            "{}pneumatic:\n  ga:\n    volume_factor: 2.0\n",
            t.replace("duration_s: 30", "duration_s: 10")
                .replace("mass_kg: [504.5]", "mass_kg: [454.5, 554.5]")
                .replace("name: quick", "name: pn_ga")
        )
    });
    let o = run_in(dir.path(), &["-q", "run", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/pn_ga");
    let base = stages::pneumatic::DualChamberSpring::passenger_car();
    let sp = *base.params();
    let spring = base
        .with_dead_volumes(2.0 * sp.v1_dead, 2.0 * sp.v2_dead)
        .unwrap();
    let masses = [454.5, 554.5];
    for (file, at) in [
        ("single", &masses[..]),
        ("load_454.5kg", &masses[..1]),
        ("load_554.5kg", &masses[1..]),
    ] {
        let (t, _, _) =
            Lake::read_path(&out.join(format!("pneumatic_pareto/{file}.parquet"))).unwrap();
        assert!(t.num_rows() > 0, "{file}");
        for &ks in t.f64s("ks").unwrap() {
            for &m in at {
                assert!(spring.schedule(ks, m).is_ok(), "{file}: {ks} N/m at {m} kg");
            }
        }
    }
    let (free, _, _) = Lake::read_path(&out.join("pareto/554.5kg.parquet")).unwrap();
    assert!(
        free.f64s("ks")
            .unwrap()
            .iter()
            .any(|&ks| spring.schedule(ks, 554.5).is_err()),
        "the unconstrained archive leaves the reach"
    );
    let (t, _, _) = Lake::read_path(&out.join("pneumatic_mass_table.parquet")).unwrap();
    // 2 masses × 1 course × 3 parts × (5 metrics + DLC).
    assert_eq!(t.num_rows(), 2 * 3 * 6);
    assert!(t.i64s("n_seeds").unwrap().iter().all(|&n| n == 2));
    assert!(
        t.f64s("wrong_table_probability")
            .unwrap()
            .iter()
            .all(|&x| x < 1e-6)
    );
    let (m, pt, me, sched) = (
        t.f64s("mass_kg").unwrap(),
        t.strs("part").unwrap(),
        t.strs("metric").unwrap(),
        t.f64s("scheduled_mean").unwrap(),
    );
    let i = (0..t.num_rows())
        .find(|&i| m[i] == 554.5 && pt[i] == "whole" && me[i] == "sprung_accel_rms")
        .unwrap();
    let mut vals = vec![];
    for seed in [0, 1] {
        let (e, _, _) = Lake::read_path(&out.join(format!(
            "evaluate/pneumatic_load_554.5kg_short_s{seed}.parquet"
        )))
        .unwrap();
        let (pt, su, me, v) = (
            e.strs("part").unwrap(),
            e.strs("suspension").unwrap(),
            e.strs("metric").unwrap(),
            e.f64s("value").unwrap(),
        );
        vals.extend((0..e.num_rows()).filter_map(|j| {
            (pt[j] == "whole" && su[j] == "semi_active" && me[j] == "sprung_accel_rms")
                .then_some(v[j])
        }));
    }
    assert_eq!(vals.len(), 2);
    assert!((sched[i] - (vals[0] + vals[1]) / 2.0).abs() < 1e-12);
    let md = std::fs::read_to_string(out.join("pneumatic/pneumatic.md")).unwrap();
    assert!(md.contains("Constrained GA"), "{md}");
    assert!(md.contains("| load_554.5kg |"), "{md}");
}

/// Bad `pneumatic.ga` values are refused at load in one located line.
#[test]
fn pneumatic_ga_bad_inputs_are_located() {
    let dir = tempfile::tempdir().unwrap();
    for (name, body, field) in [
        (
            "gavol.yaml",
            "  ga:\n    volume_factor: 0\n",
            "pneumatic.ga.volume_factor",
        ),
        (
            "ganom.yaml",
            "  ga:\n    nominal_mass_kg: 700\n",
            "pneumatic.ga.nominal_mass_kg",
        ),
    ] {
        let p = pneumatic_variant(dir.path(), name, body);
        let line = std::fs::read_to_string(&p).unwrap().lines().count();
        let o = run_in(dir.path(), &["plan", p.to_str().unwrap()]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{name}: {e}");
        assert!(e.contains(&format!("{name}:{line}:")), "{name}: {e}");
        assert!(e.contains(field), "{name}: {e}");
    }
}

// ------------------------------------------------------------- road events

/// The shipped events experiment loads and plans: every law on every event
/// course, its measured profile read relative to the experiment file.
#[test]
fn events_experiment_validates() {
    let dir = tempfile::tempdir().unwrap();
    let exp = repo().join("experiments/events.yaml");
    let o = run_in(dir.path(), &["plan", "--json", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let plan: Value = serde_json::from_slice(&o.stdout).unwrap();
    let labels: Vec<&str> = plan["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|n| n["label"].as_str())
        .collect();
    for c in [
        "speed_bump",
        "pothole",
        "kerb_step",
        "chirp",
        "measured",
        "mixed",
    ] {
        for law in ["passive", "lookup_table", "clipped_lqr", "wide_sh_add"] {
            let l = format!("control_run/{law}_504.5kg_{c}_s0");
            assert!(labels.contains(&l.as_str()), "no {l}");
        }
        let rec = format!("control_record/504.5kg_{c}_s0");
        assert!(labels.contains(&rec.as_str()), "no {rec}");
    }
    assert!(labels.contains(&"events_report"));
}

/// Bad event segments and bad profile files are refused before anything
/// runs, in one line naming file:line:col, the field and the fix; a bad
/// profile file's message carries the file's own line number.
#[test]
fn bad_events_are_refused_in_one_line() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("bad.csv"),
        "distance_m,elevation_m\n0,0\n1,0.01\n0.5,0\n2,0\n",
    )
    .unwrap();
    let seg = |s: &str| format!("name: x\ncourses:\n  c:\n    - {s}\nsweep:\n  course: [c]\n");
    let cases: [(&str, String, &[&str]); 6] = [
        (
            "neg.yaml",
            seg("{event: bump, height_m: 0.08, length_m: -3, speed_kmh: 30, duration_s: 6}"),
            &["neg.yaml:4:37", "courses.c[0].length_m", "-3", "> 0"],
        ),
        (
            "kind.yaml",
            seg("{event: bumpp, height_m: 0.08, speed_kmh: 30}"),
            &[
                "kind.yaml:4:",
                "bumpp",
                "`bump`",
                "`pothole`",
                "`chirp`",
                "`measured`",
            ],
        ),
        (
            "chirp.yaml",
            seg(
                "{event: chirp, amplitude_m: 0.01, f_start_hz: 5, f_end_hz: 2, sweep_s: 10, speed_kmh: 30, duration_s: 12}",
            ),
            &[
                "chirp.yaml:4:",
                "courses.c[0].f_end_hz",
                "must exceed f_start_hz",
            ],
        ),
        (
            "csv.yaml",
            seg("{event: measured, file: bad.csv, speed_kmh: 30, duration_s: 6}"),
            &[
                "csv.yaml:4:25",
                "courses.c[0].file",
                "bad.csv: line 4",
                "increase strictly",
            ],
        ),
        (
            "short.yaml",
            seg("{event: bump, height_m: 0.08, length_m: 3.7, speed_kmh: 30, duration_s: 0.5}"),
            &["short.yaml:4:", "courses.c[0].duration_s", "0.9440 s"],
        ),
        (
            "stray.yaml",
            seg("{s0: 1.0e-5, depth_m: 0.1, speed_kmh: 30, duration_s: 6}"),
            &["stray.yaml:4:", "courses.c[0].depth_m", "add `event:`"],
        ),
    ];
    for (name, text, expect) in cases {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        let o = run_in(dir.path(), &["-q", "run", p.to_str().unwrap()]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{name}: one line: {e}");
        for x in expect {
            assert!(e.contains(x), "{name}: expected {x:?} in {e}");
        }
        assert!(
            !dir.path().join("data/lake").exists(),
            "{name}: nothing ran"
        );
    }
}

/// A reduced events experiment (no lookup law, so no GA): the shock
/// metrics are in the controllers table for every law and event course,
/// the settling time only on event segments; `events.md` and its headline
/// are written. Pipeline-level physics: a bump at 1 km/h is quasi-static
/// (`|x_s − r| = |z + y| <= 1 %` of the height in the recorded 100 Hz
/// histories, the check of `stages::events::tests::slow_bump_is_quasi_static`
/// through the whole pipeline); the superposition of two bumps is checked
/// at stage level only (`stages::events::tests::two_bumps_superpose`).
/// The measured profile's bytes are in the key: a changed comment line
/// makes its runs stale and no other.
#[test]
fn reduced_events_run_has_shock_metrics() {
    let dir = tempfile::tempdir().unwrap();
    let csv: String = std::iter::once("distance_m,elevation_m\n".to_string())
        .chain((0..=100).map(|i| {
            let x = i as f64 * 0.05;
            format!(
                "{x:.2},{:.6}\n",
                0.01 * (std::f64::consts::TAU * x / 2.5).sin()
            )
        }))
        .collect();
    std::fs::create_dir(dir.path().join("profiles")).unwrap();
    std::fs::write(dir.path().join("profiles/p.csv"), &csv).unwrap();
    let exp = dir.path().join("ev.yaml");
    std::fs::write(
        &exp,
        "name: ev\ncourses:\n\
         \x20 bump: [{event: bump, height_m: 0.08, length_m: 3.7, speed_kmh: 30, lead_in_s: 0.2, duration_s: 3}]\n\
         \x20 slow: [{event: bump, height_m: 0.08, length_m: 3.0, speed_kmh: 1, lead_in_s: 0.2, duration_s: 13}]\n\
         \x20 step: [{event: step, height_m: 0.1, ramp_m: 0.05, speed_kmh: 10, duration_s: 3}]\n\
         \x20 meas: [{event: measured, file: profiles/p.csv, speed_kmh: 36, duration_s: 2}]\n\
         \x20 mixed:\n\
         \x20   - {s0: 64.0e-6, speed_kmh: 50, duration_s: 3}\n\
         \x20   - {event: pothole, depth_m: 0.05, length_m: 0.6, edge_length_m: 0.1, speed_kmh: 50, duration_s: 2}\n\
         sweep: {mass_kg: [504.5], course: [bump, slow, step, meas, mixed], seed: [0]}\n\
         outputs: {rrd_seeds: [0]}\ntargets: [controllers]\n\
         controllers:\n  laws:\n    - {name: p, law: passive, cs_ns_per_m: 3000}\n\
         \x20   - {name: sky, law: skyhook_continuous, c_sky_ns_per_m: 4000}\n",
    )
    .unwrap();
    let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/ev");
    let (t, _, _) = Lake::read_path(&out.join("controllers.parquet")).unwrap();
    let (ctl, course, part, metric, unit, mean) = (
        t.strs("controller").unwrap(),
        t.strs("course").unwrap(),
        t.strs("part").unwrap(),
        t.strs("metric").unwrap(),
        t.strs("unit").unwrap(),
        t.f64s("mean").unwrap(),
    );
    let get = |c: &str, co: &str, pt: &str, m: &str| {
        (0..t.num_rows())
            .find(|&i| ctl[i] == c && course[i] == co && part[i] == pt && metric[i] == m)
            .map(|i| (mean[i], unit[i].as_str()))
    };
    let shock = [
        ("vdv", "m/s^1.75"),
        ("mtvv", "m/s²"),
        ("mtvv_ratio", "1"),
        ("vdv_ratio", "1"),
        ("rms_insufficient", "flag"),
        ("peak_sprung_accel", "m/s²"),
        ("peak_stroke", "m"),
        ("min_tire_load", "N"),
    ];
    for c in ["p", "sky"] {
        for (co, pt) in [
            ("bump", "segment_1"),
            ("step", "segment_1"),
            ("meas", "segment_1"),
            ("mixed", "segment_2"),
        ] {
            for (m, u) in shock {
                let (v, got) = get(c, co, pt, m).unwrap_or_else(|| panic!("{c} {co} {pt} {m}"));
                assert_eq!(got, u, "{m}");
                assert!(v.is_finite(), "{c} {co} {m} = {v}");
            }
            let (ts, _) = get(c, co, pt, "settling_time_s").unwrap();
            assert!(ts.is_finite() && ts >= 0.0, "{c} {co} settling {ts}");
            assert!(get(c, co, "whole", "vdv").is_some());
        }
        // a random segment has the ISO metrics but no settling time
        assert!(get(c, "mixed", "segment_1", "vdv").is_some());
        assert!(get(c, "mixed", "segment_1", "settling_time_s").is_none());
        // a shock in a quiet record: the RMS is not enough (§6.3.3)
        assert_eq!(
            get(c, "bump", "segment_1", "rms_insufficient").unwrap().0,
            1.0
        );
    }
    // The flag is the §6.3.3 rule on the two ratios (one seed: the mean
    // is the value).
    for c in ["p", "sky"] {
        for co in ["bump", "step", "meas", "mixed"] {
            let v = |m: &str| get(c, co, "whole", m).unwrap().0;
            let rule = v("mtvv_ratio") > 1.5 || v("vdv_ratio") > 1.75;
            assert_eq!(
                v("rms_insufficient"),
                if rule { 1.0 } else { 0.0 },
                "{c} {co}"
            );
        }
    }
    let md = std::fs::read_to_string(out.join("events.md")).unwrap();
    assert!(md.contains("## bump, 504.5 kg (segment_1)") && md.contains("| sky |"));
    let head = std::fs::read_to_string(out.join("events_headline.md")).unwrap();
    assert!(head.contains("| sky |"), "{head}");
    // Quasi-static at 1 km/h, on the recorded histories.
    let (h, _, _) =
        Lake::read_path(&out.join("controllers/timehistory/504.5kg_slow_s0.parquet")).unwrap();
    let (z, load) = (
        h.f64s("p__suspension_deflection").unwrap(),
        h.f64s("p__dynamic_tire_load").unwrap(),
    );
    let worst = z
        .iter()
        .zip(load)
        .map(|(z, f)| (z - f / 170e3).abs())
        .fold(0.0, f64::max);
    assert!(worst <= 0.01 * 0.08, "max |xs - r| = {worst:e} m");
    // The profile's bytes are in the key; its path is not.
    let keys = || {
        let o = run_in(dir.path(), &["plan", "--json", exp.to_str().unwrap()]);
        let plan: Value = serde_json::from_slice(&o.stdout).unwrap();
        plan["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| (n["label"].as_str().unwrap().to_string(), n["key"].clone()))
            .collect::<std::collections::BTreeMap<_, _>>()
    };
    let before = keys();
    std::fs::write(
        dir.path().join("profiles/p.csv"),
        format!("# edited\n{csv}"),
    )
    .unwrap();
    let after = keys();
    for (label, k) in &before {
        let moved = after[label] != *k;
        let measured = label.contains("meas_s0")
            || ["controllers", "controllers_report", "events_report", "html"]
                .contains(&label.as_str());
        assert_eq!(moved, measured, "{label}");
    }
}

/// A profile in millimetres by mistake is a warning naming its file and
/// line; `--strict` makes it an error before anything runs.
#[test]
fn millimetre_profiles_are_flagged() {
    let dir = tempfile::tempdir().unwrap();
    let csv: String = (0..=200)
        .map(|i| {
            let x = i as f64 * 0.05;
            format!(
                "{x:.2},{:.3}\n",
                10.0 * (std::f64::consts::TAU * x / 2.5).sin()
            )
        })
        .collect();
    std::fs::write(dir.path().join("mm.csv"), csv).unwrap();
    let exp = dir.path().join("mm.yaml");
    std::fs::write(
        &exp,
        "name: mm\ncourses:\n  c:\n    - {event: measured, file: mm.csv, speed_kmh: 36, duration_s: 2}\nsweep:\n  course: [c]\n",
    )
    .unwrap();
    let o = run_in(dir.path(), &["plan", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("courses.c[0].file") && e.contains("mm.csv: line ") && e.contains("millimetres"),
        "{e}"
    );
    let o = run_in(
        dir.path(),
        &["--strict", "-q", "run", exp.to_str().unwrap()],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!dir.path().join("data/lake").exists());
}

// ------------------------------------------------- road estimation

/// The road-estimation experiments load, and each bad estimation input
/// is refused before anything runs in one line naming file:line:column
/// and the field.
#[test]
fn estimation_experiments_validate_and_bad_inputs_are_located() {
    let dir = tempfile::tempdir().unwrap();
    for f in ["road_estimation.yaml", "road_estimation_reduced.yaml"] {
        let p = repo().join("experiments").join(f);
        let o = run_in(dir.path(), &["plan", p.to_str().unwrap()]);
        assert!(o.status.success(), "{f}: {}", stderr(&o));
    }
    let head = "name: x\nestimation:\n  estimators:\n    - {name: t, kind: count_rule}\n";
    let cases: [(&str, String, &[&str]); 4] = [
        (
            "noise.yaml",
            format!(
                "{head}  sensors:\n    - {{name: ideal}}\n    - {{name: bad, noise_rms_m_s2: -0.1}}\n"
            ),
            &[
                "noise.yaml:7:19",
                "estimation.sensors[1].noise_rms_m_s2",
                "-0.1",
            ],
        ),
        (
            "dwell.yaml",
            "name: x\nestimation:\n  estimators:\n    - {name: t, kind: count_rule}\n    - {name: r, kind: rms_corrected, min_dwell_s: -2}\n".into(),
            &["dwell.yaml:5:38", "estimation.estimators[1].min_dwell_s", "-2"],
        ),
        (
            "hyst.yaml",
            "name: x\nestimation:\n  estimators:\n    - {name: r, kind: rms_corrected, hysteresis: 0.7}\n".into(),
            &["hyst.yaml:4:38", "estimation.estimators[0].hysteresis", "[0, 0.6)"],
        ),
        (
            "course.yaml",
            format!("{head}  courses: [nowhere]\n"),
            &["course.yaml:5:13", "estimation.courses[0]", "unknown course"],
        ),
    ];
    for (name, text, expect) in cases {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        assert_refused(dir.path(), &p, name, expect);
    }
    assert!(!dir.path().join("data/lake").exists(), "nothing ran");
}

/// The reduced road-estimation benchmark (experiments/
/// road_estimation_reduced.yaml) end to end. With an ideal sensor, in
/// closed loop at the course's own speed, the count rule with the
/// pipeline's thresholds reproduces the thesis' controller of the same
/// experiment exactly: the same state runs as `evaluate`'s, the same
/// switches as the thesis' lookup table in `controllers.parquet`, and bit-identical ride metrics. In open
/// loop on stationary roads `rms_corrected` is unbiased within 5 % at
/// every speed, mass and design of the benchmark.
#[test]
fn reduced_estimation_benchmark() {
    let dir = tempfile::tempdir().unwrap();
    let exp = repo().join("experiments/road_estimation_reduced.yaml");
    let t0 = std::time::Instant::now();
    let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    eprintln!(
        "reduced estimation benchmark: {:.1} s",
        t0.elapsed().as_secs_f64()
    );
    let out = dir.path().join("data/experiments/road_estimation_reduced");
    let read = |p: &str| Lake::read_path(&out.join(p)).unwrap().0;
    let ctl = read("controllers.parquet");
    let mut compared = 0;
    for m in ["454.5", "554.5"] {
        let mut switches = 0.0;
        for s in [0, 1] {
            let ev = read(&format!("evaluate/{m}kg_classes_s{s}.parquet"));
            let run = read(&format!(
                "estimation_run/thesis_ideal_closed_100kmh_{m}kg_classes_s{s}.parquet"
            ));
            let a = read(&format!("states/{m}kg_classes_s{s}.parquet"));
            let b = read(&format!(
                "estimation_states/thesis_ideal_closed_100kmh_{m}kg_classes_s{s}.parquet"
            ));
            assert_eq!(a.i64s("state").unwrap(), b.i64s("state").unwrap());
            assert_eq!(a.f64s("t_start_s").unwrap(), b.f64s("t_start_s").unwrap());
            assert!(
                a.num_rows() > 3,
                "the controller switches: {}",
                a.num_rows()
            );
            let (ep, es, em, ev_) = (
                ev.strs("part").unwrap(),
                ev.strs("suspension").unwrap(),
                ev.strs("metric").unwrap(),
                ev.f64s("value").unwrap(),
            );
            let (rp, rm, rv) = (
                run.strs("part").unwrap(),
                run.strs("metric").unwrap(),
                run.opt_f64s("value").unwrap(),
            );
            for i in 0..ev.num_rows() {
                if es[i] != "semi_active" || em[i] == "time_to_class_state_s" {
                    continue;
                }
                let j = (0..run.num_rows())
                    .find(|&j| rp[j] == ep[i] && rm[j] == em[i])
                    .unwrap_or_else(|| panic!("no {} {} in the estimation run", ep[i], em[i]));
                assert_eq!(
                    rv[j].map(f64::to_bits),
                    Some(ev_[i].to_bits()),
                    "{m} kg seed {s}: {} {}",
                    ep[i],
                    em[i]
                );
                compared += 1;
            }
            let j = (0..run.num_rows())
                .find(|&j| rp[j] == "whole" && rm[j] == "switches")
                .unwrap();
            switches += rv[j].unwrap();
        }
        // The thesis' lookup table's mean switches over the seeds of that mass.
        let (cc, cm, cp, cme, cv) = (
            ctl.strs("controller").unwrap(),
            ctl.f64s("mass_kg").unwrap(),
            ctl.strs("part").unwrap(),
            ctl.strs("metric").unwrap(),
            ctl.f64s("mean").unwrap(),
        );
        let i = (0..ctl.num_rows())
            .find(|&i| {
                cc[i] == "semi_active"
                    && cm[i].to_string() == m
                    && cp[i] == "whole"
                    && cme[i] == "switches"
            })
            .expect("controller row");
        assert_eq!(cv[i], switches / 2.0, "{m} kg: controller switches");
    }
    assert!(compared >= 4 * 6 * 5, "{compared} values compared");
    let check = read("estimation_check.parquet");
    let bias = check.f64s("bias_pct").unwrap();
    assert_eq!(check.num_rows(), 2 * 2 * 4);
    for (i, b) in bias.iter().enumerate() {
        assert!(b.abs() < 5.0, "row {i}: bias {b} %");
    }
    assert!(check.bools("unbiased").unwrap().iter().all(|&u| u));
    let md = std::fs::read_to_string(out.join("estimation.md")).unwrap();
    assert!(md.contains("## Where the thesis' controller flips"), "{md}");
    let sum = read("estimation_summary.parquet");
    assert!(sum.num_rows() > 0);
}

/// Robust designs on the quick experiment: bad stochastic inputs are
/// located one-line errors; a small robust study rebuilds the selection
/// and thresholds from the robust Pareto set as their own variants and
/// compares nominal and robust designs on the perturbed population.
#[test]
fn robust_designs_validate_and_run() {
    let dir = tempfile::tempdir().unwrap();
    let p = repo().join("experiments/robust_design.yaml");
    let o = run_in(dir.path(), &["plan", p.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let cases: [(&str, &str, &[&str]); 2] = [
        (
            "spread.yaml",
            "name: x\nsweep: {mass_kg: [504.5]}\nrobust:\n  stochastic:\n    ms: {relative_normal: {sd: -0.1}}\n",
            &["spread.yaml:5:5", "robust.stochastic.ms", "-0.1"],
        ),
        (
            "samples.yaml",
            "name: x\nsweep: {mass_kg: [504.5]}\nrobust:\n  samples: 5000\n",
            &["samples.yaml:4:3", "robust.samples", "limit is 1024"],
        ),
    ];
    for (name, text, expect) in cases {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        assert_refused(dir.path(), &p, name, expect);
    }
    let exp = write_quick_variant(dir.path(), "r.yaml", |t| {
        t + "targets: [robust_evaluate, thresholds]\nrobust:\n  mass_kg: 504.5\n  stochastic:\n    ms: {relative_normal: {sd: 0.08}}\n    cs: {relative_uniform: {half_width: 0.15}}\n  samples: 4\n  population: 200\n"
    });
    let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/quick");
    for f in [
        "selection/robust.parquet",
        "thresholds/robust.parquet",
        "selection.parquet",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    let (t, _, _) = Lake::read_path(&out.join("robust_evaluate.parquet")).unwrap();
    assert_eq!(t.num_rows(), 2 * 4 * 4);
    let (w, lo, hi) = (
        t.f64s("worst").unwrap(),
        t.f64s("worst_ci95_low").unwrap(),
        t.f64s("worst_ci95_high").unwrap(),
    );
    for i in 0..t.num_rows() {
        assert!(lo[i] <= w[i] && w[i] <= hi[i], "row {i}");
    }
    assert!(t.i64s("n_cars").unwrap().iter().all(|&n| n == 200));
}

// ------------------------------------------------- the half car's lookup table on both axles

/// A reduced lookup-table run on the half car (NSGA-II 24 × 6 archive,
/// one 2 × 20 s course from class A to class D at 100 and 60 km/h, two
/// road seeds, one recorded): the design table holds both axles' four
/// states, each picked from the archive, with thresholds decreasing C↔D >
/// B↔C > A↔B; the summary pairs `once` and `per_axle` with the passive car
/// on both seeds (`n_seeds` 2), the passive car's improvement is 0, the
/// controller counts have no improvement; `once` switches the rear as
/// often as the front with a lag of about `L/v` (0.1 s at 100 km/h, 0.168 s
/// at 60 km/h: between 100 and 170 samples); the recording holds every
/// classification's bounce, pitch and wheel hop.
#[test]
fn half_car_lookup_reduced_run() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("hl.yaml");
    std::fs::write(
        &p,
        "name: hl\ntargets: [mdof_lookup]\nobjectives: {nodes: 400}\n\
         courses:\n  ad:\n    - {s0: 4.0e-6, speed_kmh: 100, duration_s: 20}\n    - {s0: 256.0e-6, speed_kmh: 60, duration_s: 20}\n\
         sweep: {mass_kg: [504.5], course: [ad], seed: [0, 1]}\n\
         vehicle_model:\n  kind: half_car\n  search: {methods: [nsga2], seeds: [1], population: 24, generations: 6}\n  quality: {bounds_samples: 256, hv_samples: 2000}\n  lookup: {modes: [once, per_axle], record_seeds: [0]}\n",
    )
    .unwrap();
    let o = run_in(dir.path(), &["-q", "run", p.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/hl");
    let (d, _, _) = Lake::read_path(&out.join("mdof_lookup_design/half_car.parquet")).unwrap();
    assert_eq!(d.num_rows(), 8);
    let (cd, bc, ab) = (
        d.f64s("threshold_cd").unwrap(),
        d.f64s("threshold_bc").unwrap(),
        d.f64s("threshold_ab").unwrap(),
    );
    for i in 0..8 {
        assert!(cd[i] > bc[i] && bc[i] > ab[i] && ab[i] > 0.0, "row {i}");
    }
    let (a, _, _) = Lake::read_path(&out.join("mdof_search/half_car_nsga2_s1.parquet")).unwrap();
    let size = a
        .strs("name")
        .unwrap()
        .iter()
        .position(|n| n == "archive_size")
        .unwrap();
    let size = a.f64s("value").unwrap()[size] as i64;
    assert!(
        d.i64s("archive_design")
            .unwrap()
            .iter()
            .all(|&i| (0..size).contains(&i))
    );
    let (t, _, _) = Lake::read_path(&out.join("mdof_lookup.parquet")).unwrap();
    assert!(t.strs("model").unwrap().iter().all(|m| m == "half_car"));
    let (ctl, part, met) = (
        t.strs("controller").unwrap(),
        t.strs("part").unwrap(),
        t.strs("metric").unwrap(),
    );
    let (mean, n, imp) = (
        t.f64s("mean").unwrap(),
        t.i64s("n_seeds").unwrap(),
        t.opt_f64s("improvement_pct").unwrap(),
    );
    let row = |c: &str, m: &str| {
        (0..t.num_rows())
            .find(|&i| ctl[i] == c && part[i] == "whole" && met[i] == m)
            .unwrap_or_else(|| panic!("{c} {m}"))
    };
    for c in ["passive", "once", "per_axle"] {
        let i = row(c, "vibration_total_value");
        assert_eq!(n[i], 2, "{c}");
        assert!(imp[i].is_some(), "{c}");
    }
    assert_eq!(imp[row("passive", "seat_accel_wk_rms")], Some(0.0));
    let i = row("once", "front_switches");
    assert!(imp[i].is_none());
    assert_eq!(mean[i], mean[row("once", "rear_switches")]);
    if mean[i] > 0.0 {
        let lag = mean[row("once", "rear_lag_samples")];
        assert!((100.0..=170.0).contains(&lag), "lag {lag}");
    }
    let rrd = out.join("rrd/half_car_ad_s0.rrd");
    let rows = susplab::recording::rrd_row_counts(&rrd).unwrap();
    for e in [
        "bounce/passive",
        "pitch/once",
        "front_wheel_hop/per_axle",
        "rear_state/once",
    ] {
        assert!(rows.keys().any(|k| k.contains(e)), "{e}: {rows:?}");
    }
}

/// The lookup section's bad values are one line naming file:line:column
/// and the field, exit 2, before anything runs: the full car, a mode
/// listed twice, an archive seed the search does not run.
#[test]
fn half_car_lookup_refuses_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &str, &[&str]); 3] = [
        (
            "full.yaml",
            "  kind: full_car\n  lookup: {modes: [once]}\n",
            &["full.yaml:6:3", "vehicle_model.lookup", "half_car"],
        ),
        (
            "twice.yaml",
            "  kind: half_car\n  lookup:\n    modes: [once, once]\n",
            &["twice.yaml:7:5", "vehicle_model.lookup.modes"],
        ),
        (
            "seed.yaml",
            "  kind: half_car\n  lookup:\n    archive_seed: 7\n",
            &[
                "seed.yaml:7:5",
                "vehicle_model.lookup.archive_seed",
                "search.seeds",
            ],
        ),
    ];
    for (name, body, expect) in cases {
        let p = dir.path().join(name);
        std::fs::write(
            &p,
            format!(
                "name: x\ntargets: [mdof_lookup]\nsweep: {{seed: [0]}}\nvehicle_model:\n{body}"
            ),
        )
        .unwrap();
        assert_refused(dir.path(), &p, name, expect);
    }
    assert!(!dir.path().join("data/lake").exists(), "nothing ran");
}

/// Every `make <target>` the README, ARCHITECTURE and the docs name is a
/// target of the Makefile (a lost target is a broken instruction).
#[test]
fn documented_make_targets_exist() {
    let makefile = std::fs::read_to_string(repo().join("Makefile")).unwrap();
    let targets: std::collections::BTreeSet<&str> = makefile
        .lines()
        .filter(|l| !l.starts_with(['\t', '#', '.', ' ']))
        .filter_map(|l| l.split_once(':').map(|(t, _)| t))
        .flat_map(|t| t.split_whitespace())
        .collect();
    let mut docs = vec![repo().join("README.md"), repo().join("ARCHITECTURE.md")];
    for e in std::fs::read_dir(repo().join("docs")).unwrap() {
        docs.push(e.unwrap().path());
    }
    let mut missing = Vec::new();
    for doc in &docs {
        let text = std::fs::read_to_string(doc).unwrap();
        for (i, _) in text.match_indices("make ") {
            if i > 0 && text.as_bytes()[i - 1].is_ascii_alphanumeric() {
                continue;
            }
            let before = &text[..i];
            // Only code: `make x` in backticks or a line of a shell block.
            let quoted = before.ends_with('`') || before.ends_with("\n") || before.ends_with("$ ");
            if !quoted {
                continue;
            }
            let name: String = text[i + 5..]
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '-' || *c == '_')
                .collect();
            if !name.is_empty() && !name.contains('=') && !targets.contains(name.as_str()) {
                missing.push(format!("{}: make {name}", doc.display()));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "targets named but not in the Makefile: {missing:#?}"
    );
}

/// With no sensor noise and the experiment's own thresholds (derived or
/// published, whichever it names), the `count_rule` road estimator in
/// closed loop is the thesis' controller: on every shipped experiment that
/// runs the controller (`evaluate` nodes), every course and mass, road
/// seed 0, the same state runs as `evaluate`'s side output and
/// bit-identical ride metrics and switch counts. Each experiment runs
/// pruned to `evaluate` and `estimation_run`, with its `estimation`
/// section replaced by the count rule behind an ideal sensor at the
/// courses' own speeds, in one data folder (shared nodes run once).
#[test]
fn count_rule_is_the_controller_on_every_shipped_experiment() {
    let dir = tempfile::tempdir().unwrap();
    let exps = repo().join("experiments");
    // The measured profile of the event courses is relative to the file.
    std::os::unix::fs::symlink(exps.join("profiles"), dir.path().join("profiles")).unwrap();
    let mut names: Vec<String> = std::fs::read_dir(&exps)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".yaml"))
        .collect();
    names.sort();
    let mut checked: Vec<(String, usize, usize)> = Vec::new();
    for file in &names {
        let text = std::fs::read_to_string(exps.join(file)).unwrap();
        let mut doc: serde_yaml_ng::Value = serde_yaml_ng::from_str(&text).unwrap();
        let m = doc.as_mapping_mut().unwrap();
        // Only experiments whose own targets reach the thesis' controller.
        if let Some(t) = m.get("targets") {
            let t: Vec<String> = serde_yaml_ng::from_value(t.clone()).unwrap();
            let reaches = [
                "evaluate",
                "controller",
                "tables",
                "report",
                "record",
                "figures",
            ];
            if !t.iter().any(|x| reaches.contains(&x.as_str())) {
                continue;
            }
        }
        let name = m.get("name").unwrap().as_str().unwrap().to_string();
        let y = |s: &str| serde_yaml_ng::from_str::<serde_yaml_ng::Value>(s).unwrap();
        m.insert(y("targets"), y("[evaluate, estimation_run]"));
        m.insert(
            y("estimation"),
            y("{loops: [closed], sensors: [{name: ideal}], estimators: [{name: thesis, kind: count_rule}], seeds: [0]}"),
        );
        let sweep = m
            .entry(y("sweep"))
            .or_insert_with(|| y("{}"))
            .as_mapping_mut()
            .unwrap();
        sweep.insert(y("seed"), y("[0]"));
        m.entry(y("outputs"))
            .or_insert_with(|| y("{}"))
            .as_mapping_mut()
            .unwrap()
            .insert(y("rrd_seeds"), y("[]"));
        let variant = dir.path().join(file);
        std::fs::write(&variant, serde_yaml_ng::to_string(&doc).unwrap()).unwrap();
        let o = run_in(dir.path(), &["-q", "run", variant.to_str().unwrap()]);
        assert!(o.status.success(), "{file}: {}", stderr(&o));
        let out = dir.path().join("data/experiments").join(&name);
        let read = |p: &Path| Lake::read_path(p).unwrap().0;
        let mut runs = 0;
        let mut values = 0;
        // A field sweep publishes each variant in its own folder.
        let mut roots = vec![out.clone()];
        for e in std::fs::read_dir(&out).unwrap() {
            let p = e.unwrap().path();
            if p.join("states").is_dir() {
                roots.push(p);
            }
        }
        let states: Vec<(PathBuf, PathBuf)> = roots
            .iter()
            .filter(|r| r.join("states").is_dir())
            .flat_map(|r| {
                std::fs::read_dir(r.join("states"))
                    .unwrap()
                    .map(move |e| (r.clone(), e.unwrap().path()))
            })
            .collect();
        for (out, path) in states {
            let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
            // evaluate's own runs are <mass>kg_<course>_s0; other stages'
            // variants (another table's designs and thresholds, e.g. the
            // pneumatic mass-scheduled table's) are prefixed and have no
            // estimation twin.
            if !stem.starts_with(|c: char| c.is_ascii_digit()) {
                continue;
            }
            let a = read(&path);
            let b = read(
                &out.join("estimation_states")
                    .join(format!("thesis_ideal_closed_own_{stem}.parquet")),
            );
            assert_eq!(
                a.i64s("state").unwrap(),
                b.i64s("state").unwrap(),
                "{file}: {stem}"
            );
            assert_eq!(
                a.f64s("t_start_s").unwrap(),
                b.f64s("t_start_s").unwrap(),
                "{file}: {stem}"
            );
            let ev = read(&out.join("evaluate").join(format!("{stem}.parquet")));
            let run = read(
                &out.join("estimation_run")
                    .join(format!("thesis_ideal_closed_own_{stem}.parquet")),
            );
            let (ep, es, em, evv) = (
                ev.strs("part").unwrap(),
                ev.strs("suspension").unwrap(),
                ev.strs("metric").unwrap(),
                ev.f64s("value").unwrap(),
            );
            let (rp, rm, rv) = (
                run.strs("part").unwrap(),
                run.strs("metric").unwrap(),
                run.opt_f64s("value").unwrap(),
            );
            for i in 0..ev.num_rows() {
                if es[i] != "semi_active" || em[i] == "time_to_class_state_s" {
                    continue;
                }
                let Some(j) = (0..run.num_rows()).find(|&j| rp[j] == ep[i] && rm[j] == em[i])
                else {
                    continue;
                };
                assert_eq!(
                    rv[j].map(f64::to_bits),
                    Some(evv[i].to_bits()),
                    "{file}: {stem}: {} {}",
                    ep[i],
                    em[i]
                );
                values += 1;
            }
            runs += 1;
        }
        assert!(runs > 0, "{file}: no evaluate run");
        checked.push((file.clone(), runs, values));
    }
    eprintln!("count rule against the controller: {checked:?}");
    let files: Vec<&str> = checked.iter().map(|c| c.0.as_str()).collect();
    for f in [
        "thesis.yaml",
        "thesis_lag.yaml",
        "thesis_hysteresis.yaml",
        "thesis_published.yaml",
    ] {
        assert!(files.contains(&f), "{f} was not checked: {files:?}");
    }
}

// ------------------------------------------- one controllers.parquet (fold)

/// Per (course, mass, part, metric) of the semi-active car's controller
/// metrics in the `evaluate` runs of `out`: the per-seed values.
fn thesis_controller_values(
    out: &Path,
) -> std::collections::BTreeMap<(String, u64, String, String), Vec<f64>> {
    let mut by: std::collections::BTreeMap<(String, u64, String, String), Vec<f64>> =
        Default::default();
    for f in std::fs::read_dir(out.join("evaluate")).unwrap().flatten() {
        let (t, _, _) = Lake::read_path(&f.path()).unwrap();
        let (c, m, p, su, me, v) = (
            t.strs("course").unwrap(),
            t.f64s("mass_kg").unwrap(),
            t.strs("part").unwrap(),
            t.strs("suspension").unwrap(),
            t.strs("metric").unwrap(),
            t.f64s("value").unwrap(),
        );
        for i in 0..t.num_rows() {
            if su[i] == "semi_active"
                && ["switches", "time_to_class_state_s", "class_state"].contains(&me[i].as_str())
            {
                by.entry((c[i].clone(), m[i].to_bits(), p[i].clone(), me[i].clone()))
                    .or_default()
                    .push(v[i]);
            }
        }
    }
    by
}

/// The thesis pipeline's lookup table is published once, in
/// `controllers.parquet` (no `controller.parquet`): entry `semi_active`,
/// law `lookup_table`, no baseline. Its statistics are recomputed here from
/// the `evaluate` per-seed rows: mean `Σx/n`; 95 % interval
/// `± t_{0.975,1} s/√2` with `t = 12.706204736174707` (two seeds, sample
/// `s`); `min` over the seeds with a value; `max` NaN when a seed never
/// reached the state. Tolerance 1e-12 relative.
#[test]
fn thesis_lookup_table_is_published_in_controllers_parquet() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "q.yaml", |t| t);
    let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/quick");
    assert!(!out.join("controller.parquet").exists());
    let mut names = vec![];
    let mut stack = vec![dir.path().join("data")];
    while let Some(d) = stack.pop() {
        for f in std::fs::read_dir(&d).unwrap().flatten() {
            if f.path().is_dir() {
                stack.push(f.path());
            }
            names.push(f.file_name().to_string_lossy().into_owned());
        }
    }
    assert!(
        !names
            .iter()
            .any(|n| n == "controller.parquet" || n == "controller")
    );
    let (t, _, _) = Lake::read_path(&out.join("controllers.parquet")).unwrap();
    let (ctl, law, course, mass, part, metric) = (
        t.strs("controller").unwrap(),
        t.strs("law").unwrap(),
        t.strs("course").unwrap(),
        t.f64s("mass_kg").unwrap(),
        t.strs("part").unwrap(),
        t.strs("metric").unwrap(),
    );
    let (mean, lo, hi, mn, mx, n) = (
        t.f64s("mean").unwrap(),
        t.opt_f64s("ci95_low").unwrap(),
        t.opt_f64s("ci95_high").unwrap(),
        t.f64s("min").unwrap(),
        t.f64s("max").unwrap(),
        t.i64s("n_seeds").unwrap(),
    );
    let (base, imp, model, unit) = (
        t.opt_f64s("baseline").unwrap(),
        t.opt_f64s("improvement_pct").unwrap(),
        t.strs("model").unwrap(),
        t.strs("unit").unwrap(),
    );
    let want = thesis_controller_values(&out);
    assert_eq!(t.num_rows(), want.len(), "one row per group, nothing else");
    let close =
        |a: f64, b: f64| (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-12 * (1.0 + b.abs());
    let mut nan_max = 0;
    for i in 0..t.num_rows() {
        assert_eq!(
            (ctl[i].as_str(), law[i].as_str()),
            ("semi_active", "lookup_table")
        );
        assert_eq!(model[i], "quarter_car");
        assert_eq!((base[i], imp[i]), (None, None), "no baseline");
        let key = (
            course[i].clone(),
            mass[i].to_bits(),
            part[i].clone(),
            metric[i].clone(),
        );
        let xs = &want[&key];
        assert_eq!(xs.len(), 2);
        assert_eq!(n[i], 2);
        let m = xs.iter().sum::<f64>() / 2.0;
        assert!(close(mean[i], m), "{key:?}: mean {} vs {m}", mean[i]);
        // Two seeds: no interval (fewer than three).
        assert_eq!((lo[i], hi[i]), (None, None), "{key:?}");
        let finite: Vec<f64> = xs.iter().copied().filter(|x| !x.is_nan()).collect();
        let want_min = finite.iter().copied().fold(f64::NAN, f64::min);
        let want_max = if finite.len() < xs.len() {
            f64::NAN
        } else {
            finite.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        };
        assert!(
            close(mn[i], want_min),
            "{key:?}: min {} vs {want_min}",
            mn[i]
        );
        assert!(
            close(mx[i], want_max),
            "{key:?}: max {} vs {want_max}",
            mx[i]
        );
        nan_max += mx[i].is_nan() as usize;
        let u = match metric[i].as_str() {
            "switches" => "count",
            "time_to_class_state_s" => "s",
            _ => "state 1..4",
        };
        assert_eq!(unit[i], u);
    }
    eprintln!(
        "thesis lookup-table rows: {}, max NaN: {nan_max}",
        t.num_rows()
    );
    let md = std::fs::read_to_string(out.join("tables.md")).unwrap();
    assert!(md.contains("## Controller behaviour"), "{md}");
    assert!(!md.contains("## Controllers against the baseline"), "{md}");
    assert!(
        !out.join("controllers.md").exists(),
        "no laws, no controllers.md"
    );
}

/// An experiment with the thesis pipeline and a `controllers:` section has
/// one `controllers.parquet` with both row sets; the `lookup_table` law
/// carries the thesis rows' metrics, and with the default (ideal) hardware
/// it switches exactly as the thesis' semi-active car on the same roads.
/// An entry may not take the thesis' entry name.
#[test]
fn thesis_and_laws_share_one_controllers_table() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "c.yaml", |t| {
        t + "controllers:\n  laws:\n    - {name: base, law: passive, cs_ns_per_m: 3000}\n    - {name: table, law: lookup_table}\n"
    });
    let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/quick");
    assert!(!out.join("controller.parquet").exists());
    let (t, _, _) = Lake::read_path(&out.join("controllers.parquet")).unwrap();
    let (ctl, law, part, metric, mean) = (
        t.strs("controller").unwrap(),
        t.strs("law").unwrap(),
        t.strs("part").unwrap(),
        t.strs("metric").unwrap(),
        t.f64s("mean").unwrap(),
    );
    let mut entries: Vec<(&str, &str)> = (0..t.num_rows())
        .map(|i| (ctl[i].as_str(), law[i].as_str()))
        .collect();
    entries.dedup();
    assert_eq!(
        entries,
        [
            ("base", "passive"),
            ("table", "lookup_table"),
            ("semi_active", "lookup_table")
        ]
    );
    let metrics_of = |c: &str| {
        let mut m: Vec<(&str, &str)> = (0..t.num_rows())
            .filter(|&i| ctl[i] == c)
            .map(|i| (part[i].as_str(), metric[i].as_str()))
            .filter(|(_, m)| ["switches", "time_to_class_state_s", "class_state"].contains(m))
            .collect();
        m.sort();
        m
    };
    assert_eq!(metrics_of("table"), metrics_of("semi_active"));
    assert!(metrics_of("base").is_empty(), "a passive law has no states");
    for (p, m) in metrics_of("semi_active") {
        let at = |c: &str| {
            (0..t.num_rows())
                .find(|&i| ctl[i] == c && part[i] == p && metric[i] == m)
                .map(|i| mean[i])
                .unwrap()
        };
        let (a, b) = (at("table"), at("semi_active"));
        assert!(
            a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
            "{p} {m}: {a} vs {b}"
        );
    }
    let md = std::fs::read_to_string(out.join("controllers.md")).unwrap();
    assert!(!md.contains("semi_active"), "{md}");
    let tables = std::fs::read_to_string(out.join("tables.md")).unwrap();
    assert!(
        tables.contains("## Controller behaviour")
            && tables.contains("## Controllers against the baseline")
    );

    let bad = write_quick_variant(dir.path(), "bad.yaml", |t| {
        t + "controllers:\n  laws:\n    - {name: base, law: passive, cs_ns_per_m: 3000}\n    - {name: semi_active, law: lookup_table}\n"
    });
    let o = run_in(dir.path(), &["plan", bad.to_str().unwrap()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("bad.yaml:") && e.contains("controllers.laws[1].name"),
        "{e}"
    );
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
}

// ------------------------------------------------- the rear axle's preview law on the half car

/// The rear law with and without preview on the thesis' three courses,
/// reduced (NSGA-II 24 × 6 archive, three road seeds — the fewest with
/// an interval — one recorded): the
/// summary pairs `rear_lqr` and `preview` with the passive car and, as
/// `preview_vs_rear_lqr`, the preview with its twin on the same roads
/// (`n_seeds` 3, an improvement with its interval on every course and
/// ride metric); the mean commanded rear coefficient lies in the default
/// range [300, 4500] N·s/m; `half_car_lookup.md` has the preview line per
/// course; the recording holds the rear coefficient of both laws. The
/// paired improvements are printed (the sign is a result, not asserted).
#[test]
fn half_car_preview_reduced_run() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("hp.yaml");
    std::fs::write(
        &p,
        "name: hp\ntargets: [mdof_lookup]\nobjectives: {nodes: 400}\n\
         sweep: {mass_kg: [504.5], seed: [0, 1, 2]}\n\
         vehicle_model:\n  kind: half_car\n  search: {methods: [nsga2], seeds: [1], population: 24, generations: 6}\n  quality: {bounds_samples: 256, hv_samples: 2000}\n  lookup: {modes: [rear_lqr, preview], record_seeds: [0]}\n",
    )
    .unwrap();
    let o = run_in(dir.path(), &["-q", "run", p.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/hp");
    let (t, _, _) = Lake::read_path(&out.join("mdof_lookup.parquet")).unwrap();
    let (ctl, course, part, met) = (
        t.strs("controller").unwrap(),
        t.strs("course").unwrap(),
        t.strs("part").unwrap(),
        t.strs("metric").unwrap(),
    );
    let (mean, n, imp, lo, hi) = (
        t.f64s("mean").unwrap(),
        t.i64s("n_seeds").unwrap(),
        t.opt_f64s("improvement_pct").unwrap(),
        t.opt_f64s("improvement_ci95_low").unwrap(),
        t.opt_f64s("improvement_ci95_high").unwrap(),
    );
    let row = |c: &str, co: &str, m: &str| {
        (0..t.num_rows())
            .find(|&i| ctl[i] == c && course[i] == co && part[i] == "whole" && met[i] == m)
            .unwrap_or_else(|| panic!("{c} {co} {m}"))
    };
    for co in ["course1", "course2", "course3"] {
        for c in ["rear_lqr", "preview"] {
            let i = row(c, co, "vibration_total_value");
            assert_eq!(n[i], 3);
            assert!(imp[i].is_some(), "{c} {co}");
            let i = row(c, co, "rear_damping_mean");
            assert!((300.0..=4500.0).contains(&mean[i]), "{c} {co}: {}", mean[i]);
        }
        for m in [
            "vibration_total_value",
            "pitch_accel_we_rms",
            "rear_suspension_deflection_rms",
            "rear_dynamic_load_coefficient",
        ] {
            let i = row("preview_vs_rear_lqr", co, m);
            assert_eq!(n[i], 3);
            let (x, a, b) = (imp[i].unwrap(), lo[i].unwrap(), hi[i].unwrap());
            assert!(a <= x && x <= b && x.is_finite(), "{co} {m}");
            eprintln!("preview vs rear_lqr {co} {m}: {x:+.2} [{a:+.2}, {b:+.2}] %");
        }
    }
    let md = std::fs::read_to_string(out.join("half_car_lookup.md")).unwrap();
    assert_eq!(
        md.matches("Preview against its no-preview twin").count(),
        3,
        "{md}"
    );
    let rows =
        susplab::recording::rrd_row_counts(&out.join("rrd/half_car_course1_s0.rrd")).unwrap();
    for e in [
        "rear_damping/preview",
        "rear_damping/rear_lqr",
        "bounce/passive",
    ] {
        assert!(rows.keys().any(|k| k.contains(e)), "{e}: {rows:?}");
    }
}

/// The rear law's bad values are one line naming file:line:column and the
/// field, exit 2, before anything runs: a force weight of 0, a negative
/// tyre weight, a damper range upside down, settings without a rear mode.
#[test]
fn half_car_preview_refuses_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &str, &[&str]); 4] = [
        (
            "r.yaml",
            "  lookup:\n    modes: [preview]\n    rear_lqr:\n      r: 0\n",
            &["r.yaml:9:7", "vehicle_model.lookup.rear_lqr.r", "> 0"],
        ),
        (
            "q.yaml",
            "  lookup:\n    modes: [rear_lqr]\n    rear_lqr: {q_tire: -1}\n",
            &["q.yaml:", "vehicle_model.lookup.rear_lqr.q_tire", ">= 0"],
        ),
        (
            "c.yaml",
            "  lookup:\n    modes: [preview]\n    rear_lqr: {damper_ns_per_m: [3000, 300]}\n",
            &[
                "c.yaml:",
                "vehicle_model.lookup.rear_lqr.damper_ns_per_m",
                "c_min",
            ],
        ),
        (
            "m.yaml",
            "  lookup:\n    modes: [once]\n    rear_lqr: {r: 1.0e-6}\n",
            &[
                "m.yaml:8:5",
                "vehicle_model.lookup.rear_lqr",
                "lookup.modes",
            ],
        ),
    ];
    for (name, body, expect) in cases {
        let p = dir.path().join(name);
        std::fs::write(
            &p,
            format!(
                "name: x\ntargets: [mdof_lookup]\nsweep: {{seed: [0]}}\nvehicle_model:\n  kind: half_car\n{body}"
            ),
        )
        .unwrap();
        assert_refused(dir.path(), &p, name, expect);
    }
    assert!(!dir.path().join("data/lake").exists(), "nothing ran");
}

// ------------------------------------------------- the full car's recording

/// The full car's time histories: on a course of two segments (one seed)
/// the recording holds bounce, pitch, roll, their accelerations and the
/// seat beside every wheel's signals, in Parquet and in a decodable `.rrd`.
/// The documented car is laterally symmetric, so on fully correlated tracks
/// it does not roll (|roll| below 1e-12 rad while the body bounces by
/// millimetres), and on the exponential coherence model it does.
#[test]
fn full_car_records_body_motion_and_wheels() {
    let dir = tempfile::tempdir().unwrap();
    let mut roll_rms = vec![];
    for (name, coherence) in [
        ("fc_full", "{model: full}"),
        ("fc_exp", "{model: exponential, rho: 2.0}"),
    ] {
        let p = dir.path().join(format!("{name}.yaml"));
        std::fs::write(
            &p,
            format!(
                "name: {name}\ntargets: [mdof_bounds]\ncourses:\n  two:\n    - {{s0: 16.0e-6, speed_kmh: 72, duration_s: 10}}\n    - {{s0: 64.0e-6, speed_kmh: 50, duration_s: 10}}\nsweep: {{course: [two], seed: [0]}}\nvehicle_model:\n  kind: full_car\n  coherence: {coherence}\n  quality: {{bounds_samples: 64, hv_samples: 1000}}\n"
            ),
        )
        .unwrap();
        let o = run_in(dir.path(), &["-q", "run", p.to_str().unwrap()]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let out = dir.path().join("data/experiments").join(name);
        let (t, _, _) = Lake::read_path(&out.join("full_car/timehistory/two_s0.parquet")).unwrap();
        assert_eq!(t.num_rows(), 2000, "20 s at 100 Hz");
        for c in [
            "time_s",
            "road_LF_m",
            "road_RR_m",
            "bounce",
            "pitch",
            "roll",
        ] {
            assert!(t.column(c).is_some(), "{name}: {c}");
        }
        for w in ["LF", "RF", "LR", "RR"] {
            for s in ["suspension_deflection", "tire_deflection", "unsprung_accel"] {
                assert!(t.column(&format!("{w}__{s}")).is_some(), "{name}: {w} {s}");
            }
        }
        let rms = |c: &str| {
            let v = t.f64s(c).unwrap();
            (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
        };
        assert!(rms("bounce") > 1e-3, "{name}: bounce {}", rms("bounce"));
        roll_rms.push(rms("roll"));
        let rows =
            susplab::recording::rrd_row_counts(&out.join("rrd/full_car_two_s0.rrd")).unwrap();
        for e in [
            "body/roll",
            "body/seat_accel",
            "tire_deflection/LF",
            "road/RR",
        ] {
            assert!(rows.keys().any(|k| k.contains(e)), "{name}: {e}: {rows:?}");
        }
    }
    assert!(roll_rms[0] < 1e-12, "full coherence: roll {}", roll_rms[0]);
    assert!(
        roll_rms[1] > 1e-4,
        "exponential coherence: roll {}",
        roll_rms[1]
    );
}
