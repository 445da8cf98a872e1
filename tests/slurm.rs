//! The Slurm executor against a real one-node cluster.

use crate::support::*;

/// The Slurm tests are not in the default run: the runner lists them as
/// ignored with the reason, and `make test-external` (which `.ci/run` calls
/// after starting the cluster) runs them.
///
/// Fails the test unless the Slurm cluster (`make slurm-up`) answers: a
/// Slurm test that runs must be able to check what it claims.
fn require_slurm(test: &str) {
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
    if let Some(why) = why {
        panic!(
            "{test}: needs a Slurm cluster but {why}; start a one-node cluster with `make slurm-up`"
        )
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
#[ignore = "needs a Slurm cluster: make slurm-up, then make test-external"]
fn slurm_quick_matches_a_local_run() {
    require_slurm("slurm_quick_matches_a_local_run");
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
#[ignore = "needs a Slurm cluster: make slurm-up, then make test-external"]
fn slurm_failure_is_reported_and_resubmission_finishes() {
    require_slurm("slurm_failure_is_reported_and_resubmission_finishes");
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

/// A node's job cancelled while the node runs (`scancel`; the node is held
/// at the test pause point, claimed, so the cancel always hits a running
/// node): the submitter names the node, the job's state, its exit code and
/// its log, reports the dependents as skipped and exits 1; every node that
/// does not depend on it completes; a re-submission computes only what is
/// missing and the results decode identical to a local run's.
#[test]
#[ignore = "needs a Slurm cluster: make slurm-up, then make test-external"]
fn slurm_job_cancelled_mid_run_is_reported_and_resubmission_finishes() {
    require_slurm("slurm_job_cancelled_mid_run_is_reported_and_resubmission_finishes");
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
#[ignore = "needs a Slurm cluster: make slurm-up, then make test-external"]
fn slurm_concurrent_submissions_compute_each_node_once() {
    require_slurm("slurm_concurrent_submissions_compute_each_node_once");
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
/// on the one-node cluster of a 2-core machine (docs/slurm.md, "Overhead per
/// node"); like the other Slurm tests it is ignored in the default run and
/// fails, run, without a cluster.
#[test]
#[ignore = "needs a Slurm cluster: make slurm-up, then make test-external"]
fn slurm_thesis_matches_a_local_run() {
    require_slurm("slurm_thesis_matches_a_local_run");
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
