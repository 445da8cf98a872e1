//! The Slurm executor's failure paths against the fake scheduler of
//! `tests/slurm/fake/` (bash scripts standing in for `sbatch`, `squeue`,
//! `scontrol` and `scancel`, first on the PATH of the `susplab` they run):
//! forgotten jobs, a failed `sbatch` mid-submission, a scheduler that stops
//! answering. They run in the default suite, on any machine with bash.

use crate::support::*;

/// How long one `susplab` run against the fake may take [s]: every run
/// here ends in a few seconds, so this bound only ends a hang.
const RUN_LIMIT_S: u64 = 60;

/// A fake scheduler's state folder, and a scratch folder to run in.
struct Fake {
    dir: tempfile::TempDir,
    state: PathBuf,
}

impl Fake {
    fn new() -> Self {
        let dir = tempfile::tempdir().unwrap();
        let state = dir.path().join("fake-slurm");
        std::fs::create_dir_all(&state).unwrap();
        Fake { dir, state }
    }

    fn path(&self) -> &Path {
        self.dir.path()
    }

    fn data(&self) -> PathBuf {
        self.path().join("data")
    }

    /// Sets (`Some`) or removes (`None`) a switch file of the fake.
    fn set(&self, switch: &str, value: Option<&str>) {
        let p = self.state.join(switch);
        match value {
            Some(v) => std::fs::write(p, v).unwrap(),
            None => {
                let _ = std::fs::remove_file(p);
            }
        }
    }

    /// `susplab --data data ARGS` with the fake scheduler first on PATH and
    /// a 2 s limit for an unanswering scheduler. A run that has not ended
    /// after [`RUN_LIMIT_S`] is killed and fails the test (a wait that
    /// never gives up is the failure the unanswering test looks for).
    fn run(&self, args: &[&str]) -> Output {
        let fake = repo().join("tests/slurm/fake");
        let path = format!(
            "{}:{}",
            fake.display(),
            std::env::var("PATH").unwrap_or_default()
        );
        let child = bin()
            .current_dir(self.path())
            .env("PATH", path)
            .env("FAKE_SLURM_DIR", &self.state)
            .env("SUSPLAB_SLURM_UNANSWERED_S", "2")
            .args(["--data", "data"])
            .args(args)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("susplab runs");
        let pid = child.id().to_string();
        let (ended, watch) = std::sync::mpsc::channel::<()>();
        let watchdog = std::thread::spawn(move || {
            let late = watch
                .recv_timeout(std::time::Duration::from_secs(RUN_LIMIT_S))
                .is_err();
            if late {
                let _ = std::process::Command::new("kill")
                    .args(["-KILL", &pid])
                    .status();
            }
            late
        });
        let out = child.wait_with_output().expect("susplab ends");
        let _ = ended.send(());
        let killed = watchdog.join().unwrap();
        assert!(
            !killed,
            "susplab {args:?} had not ended after {RUN_LIMIT_S} s and was killed; stderr: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        out
    }

    fn status(&self) -> String {
        String::from_utf8_lossy(&self.run(&["status"]).stdout).into_owned()
    }

    /// `JobState` of a job as the fake holds it (forgotten or not).
    fn job_state(&self, id: &str) -> String {
        let s = std::fs::read_to_string(self.state.join("jobs").join(format!("{id}.state")))
            .unwrap_or_else(|e| panic!("job {id}: {e}"));
        s.split_whitespace().next().unwrap().to_string()
    }

    /// Every job id the fake was given, in order.
    fn job_ids(&self) -> Vec<u64> {
        let mut ids: Vec<u64> = std::fs::read_dir(self.state.join("jobs"))
            .map(|rd| {
                rd.flatten()
                    .filter_map(|e| {
                        e.file_name()
                            .to_string_lossy()
                            .strip_suffix(".state")
                            .and_then(|i| i.parse().ok())
                    })
                    .collect()
            })
            .unwrap_or_default();
        ids.sort();
        ids
    }
}

/// The recorded submissions of `quick`, oldest first.
fn records(data: &Path) -> Vec<Value> {
    let mut recs: Vec<(String, Value)> = std::fs::read_dir(data.join("experiments/quick/slurm"))
        .map(|rd| {
            rd.flatten()
                .filter(|e| e.path().extension().is_some_and(|x| x == "json"))
                .map(|e| {
                    let v: Value =
                        serde_json::from_slice(&std::fs::read(e.path()).unwrap()).unwrap();
                    (v["submission"].as_str().unwrap().to_string(), v)
                })
                .collect()
        })
        .unwrap_or_default();
    recs.sort_by_key(|(id, _)| {
        let (ms, pid) = id.split_once('-').unwrap();
        (ms.parse::<u64>().unwrap(), pid.parse::<u64>().unwrap())
    });
    recs.into_iter().map(|(_, v)| v).collect()
}

/// `status` line of job `id`.
fn status_line<'a>(status: &'a str, id: &str) -> &'a str {
    status
        .lines()
        .find(|l| l.trim_start().starts_with(&format!("{id} ")))
        .unwrap_or_else(|| panic!("job {id} in {status}"))
}

fn assert_matches_local(fake: &Fake) {
    let local = local_quick();
    let a = content_hashes(&local.path().join("data/experiments/quick"));
    assert!(!a.is_empty());
    assert_eq!(a, content_hashes(&fake.data().join("experiments/quick")));
}

/// Jobs the scheduler has forgotten (as after `MinJobAge`) are decided by
/// their lake files: `status` says "done" for those whose output is there
/// and "unknown ... and its output is missing" for the one whose lake file
/// was removed, never "finished"; a run whose earlier submission is
/// forgotten, and a wait whose jobs are forgotten as soon as they end (a
/// lone publish job among them: `squeue -j` of one forgotten id answers
/// `Invalid job id`), still finish.
#[test]
fn slurm_fake_forgotten_jobs_are_decided_by_the_lake() {
    let fake = Fake::new();
    let exp = write_quick_variant(fake.path(), "quick.yaml", |t| t);
    let e = exp.to_str().unwrap();
    let o = fake.run(&["run", "--executor", "slurm", e]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rec = &records(&fake.data())[0];
    let jobs = rec["jobs"].as_array().unwrap();
    assert_eq!(jobs.len(), 18, "{rec}");
    // The scheduler forgets every ended job; one node's output goes.
    fake.set("forget", Some(""));
    let victim = jobs.last().unwrap();
    let key = victim["key"].as_str().unwrap();
    let file = lake_files(&fake.data())
        .into_iter()
        .find(|p| p.file_name().unwrap().to_string_lossy() == format!("{key}.parquet"))
        .expect("the victim's lake file");
    std::fs::remove_file(&file).unwrap();
    let st = fake.status();
    assert!(!st.contains("finished"), "{st}");
    for j in jobs {
        let line = status_line(&st, j["job_id"].as_str().unwrap());
        if j == victim {
            assert!(
                line.ends_with(&format!(
                    "{} unknown to the scheduler (forgotten after MinJobAge?) and its output is missing",
                    j["label"].as_str().unwrap()
                )),
                "{line}"
            );
        } else {
            assert!(
                line.contains("done: forgotten by the scheduler, its output is in the lake"),
                "{line}"
            );
        }
    }
    let publish = status_line(&st, rec["publish"]["job_id"].as_str().unwrap());
    assert!(
        publish.contains("done: forgotten by the scheduler"),
        "{publish}"
    );
    // The re-run asks `squeue -j` about the one earlier publish job (still
    // queued?): forgotten, `Invalid job id` is an answer, not a failure. It
    // computes the missing node; its jobs are forgotten as soon as they
    // end and the wait decides them by the lake.
    let o = fake.run(&["run", "--executor", "slurm", e]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("1 of 1 node jobs succeeded"),
        "{}",
        stderr(&o)
    );
    // Everything cached: the lone publish job, forgotten at once.
    let t0 = std::time::Instant::now();
    let o = fake.run(&["run", "--executor", "slurm", e]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        !stderr(&o).contains("no answer"),
        "a forgotten job is an answer: {}",
        stderr(&o)
    );
    assert!(t0.elapsed().as_secs() < 10, "{:?}", t0.elapsed());
    let st = fake.status();
    assert!(st.contains("quick: complete"), "{st}");
    assert_matches_local(&fake);
}

/// A node job that fails and is then forgotten before the wait asks how it
/// ended (and its dependents, cancelled, likewise) is reported as unknown
/// to the scheduler with its output missing; the nodes that do not need it
/// complete.
#[test]
fn slurm_fake_forgotten_failed_job_is_reported_missing() {
    let fake = Fake::new();
    let exp = write_quick_variant(fake.path(), "f.yaml", |t| {
        t + "selection:\n  rules:\n    - {class: D, targets: [min, ignore, min, ignore], max_suspension_rms_m: 0.0001, combine: max}\n    - {class: C, targets: [ignore, ignore, min, !near 0.333], weights: [0, 0, 1, 1]}\n    - {class: B, targets: [!near 0.667, !near 0.333, min, !near 0.667], weights: [1, 0.5, 0.5, 1]}\n    - {class: A, targets: [max, min, ignore, max]}\n"
    });
    fake.set("forget", Some(""));
    let o = fake.run(&["run", "--executor", "slurm", exp.to_str().unwrap()]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    let line = err
        .lines()
        .find(|l| l.trim_start().starts_with("selection:"))
        .unwrap_or_else(|| panic!("selection reported in {err}"));
    assert!(
        line.contains(
            "is unknown to the scheduler (forgotten after MinJobAge?) and its output is missing, log "
        ),
        "{line}"
    );
    let log = line.rsplit("log ").next().unwrap().trim();
    let text = std::fs::read_to_string(log).unwrap();
    assert!(
        text.contains("no design of the 504.5 kg Pareto set"),
        "{text}"
    );
    assert!(err.contains("thresholds: job "), "{err}");
    for done in ["road/short_s0:", "grid/504.5kg:", "pareto/504.5kg:"] {
        assert!(!err.contains(done), "{done} not failed: {err}");
    }
    let st = fake.status();
    assert!(st.contains("quick: failed"), "{st}");
}

/// `sbatch` refusing the 3rd job of a submission: the error names the node
/// and sbatch's message, the two jobs already queued are cancelled (none is
/// left pending to run unrecorded), the aborted submission is recorded and
/// shown by `status`; running again submits everything and gives the
/// decoded results of a local run.
#[test]
fn slurm_fake_failed_sbatch_cancels_the_queued_jobs() {
    let fake = Fake::new();
    let exp = write_quick_variant(fake.path(), "quick.yaml", |t| t);
    let e = exp.to_str().unwrap();
    let plan: Value = serde_json::from_slice(&fake.run(&["plan", "--json", e]).stdout).unwrap();
    let third = plan["nodes"][2]["label"].as_str().unwrap().to_string();
    fake.set("sbatch_fail_at", Some("3"));
    let o = fake.run(&["run", "--executor", "slurm", e]);
    let err = stderr(&o);
    assert!(!o.status.success(), "{err}");
    assert!(
        err.contains(&format!("sbatch refused the job of {third}: sbatch: error: Batch job submission failed: Job violates accounting/QOS policy")),
        "{err}"
    );
    let ids = fake.job_ids();
    assert_eq!(ids, vec![100, 101], "two jobs were queued");
    for id in &ids {
        assert_eq!(fake.job_state(&id.to_string()), "CANCELLED", "job {id}");
    }
    assert!(err.contains("were cancelled (100,101)"), "{err}");
    let recs = records(&fake.data());
    assert_eq!(recs.len(), 1, "{recs:?}");
    assert!(recs[0]["publish"].is_null(), "{}", recs[0]);
    let aborted = recs[0]["aborted"].as_str().unwrap_or_default();
    assert!(aborted.contains(&third), "{}", recs[0]);
    let st = fake.status();
    assert!(st.contains("aborted: sbatch refused"), "{st}");
    assert!(
        status_line(&st, "100").ends_with("CANCELLED (exit 0:0)"),
        "{st}"
    );
    // Nothing ran: the re-run submits and computes every node.
    assert!(lake_files(&fake.data()).is_empty());
    fake.set("sbatch_fail_at", None);
    let o = fake.run(&["run", "--executor", "slurm", e]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("18 of 18 node jobs succeeded"),
        "{}",
        stderr(&o)
    );
    assert!(fake.status().contains("quick: complete"));
    assert_matches_local(&fake);
}

/// The scheduler answers the wait's first poll (every job pending) and then
/// stops answering: `run --executor slurm` exits non-zero after the limit
/// (`SUSPLAB_SLURM_UNANSWERED_S=2`, not 120 s) with the documented error
/// naming every job that had not ended; once the scheduler answers again a
/// later run finishes with a local run's results.
#[test]
fn slurm_fake_unanswering_scheduler_ends_the_wait_after_the_limit() {
    let fake = Fake::new();
    let exp = write_quick_variant(fake.path(), "quick.yaml", |t| t);
    let e = exp.to_str().unwrap();
    fake.set("hold", Some(""));
    fake.set("answers_left", Some("1"));
    let t0 = std::time::Instant::now();
    let o = fake.run(&["run", "--executor", "slurm", e]);
    let took = t0.elapsed();
    let err = stderr(&o);
    assert!(!o.status.success(), "{err}");
    assert!(took.as_secs() < 15, "{took:?}: {err}");
    assert!(err.contains("slurm: no answer yet"), "{err}");
    assert!(
        err.contains("the scheduler has not answered for 2 s")
            && err.contains("Unable to contact slurm controller")
            && err.contains("19 of 19 jobs had not ended"),
        "{err}"
    );
    let rec = &records(&fake.data())[0];
    for j in rec["jobs"]
        .as_array()
        .unwrap()
        .iter()
        .chain([&rec["publish"]])
    {
        let named = format!(
            "{} {}",
            j["job_id"].as_str().unwrap(),
            j["label"].as_str().unwrap()
        );
        assert!(err.contains(&named), "{named} in {err}");
    }
    fake.set("hold", None);
    fake.set("answers_left", None);
    let o = fake.run(&["run", "--executor", "slurm", e]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(fake.status().contains("quick: complete"));
    assert_matches_local(&fake);
}
