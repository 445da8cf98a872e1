//! The Slurm executor: `susplab run --executor slurm`.
//!
//! This module owns the hand-over of a planned DAG to Slurm: one batch job
//! per stale node, each running `susplab run --node KEY` against the same
//! data folder, the DAG's edges as `--dependency=afterok:<ids>`, and a final
//! `susplab publish` job (`afterany`) that writes the stable names and the
//! final manifest. It records each submission in its own file,
//! `data/experiments/<name>/slurm/<submission>.json` (written once,
//! atomically, so concurrent submitters never share a file; the last
//! submission is the greatest id), waits for it by polling `squeue`
//! and `scontrol show job` (no accounting database is needed), reports a
//! failed job with its node, exit code and log, and asks on Ctrl-C whether
//! to `scancel` what it submitted.
//!
//! Failure paths:
//! - *A job the scheduler has forgotten.* Slurm drops an ended job after
//!   `MinJobAge` (300 s by default): `squeue` no longer lists it and
//!   `scontrol show job` answers `Invalid job id specified`, so how it ended
//!   is unknown. Such a job's node is decided by its lake file: present, the
//!   node is done; absent, the wait reports it failed and `susplab status`
//!   reports it "unknown to the scheduler (forgotten after MinJobAge?) and
//!   its output is missing", never finished. A forgotten publish job is
//!   decided likewise by the manifest it writes.
//! - *A failed `sbatch` mid-submission* (a full queue, a bad partition):
//!   every job this submission had queued is `scancel`led, so none runs
//!   without a record or a publish job; the submission is recorded with why
//!   it was aborted (`status` shows it) and the error names the node and
//!   sbatch's message. Running again submits everything again.
//! - *A scheduler that does not answer.* The wait polls on for
//!   [`UNANSWERED_LIMIT_S`], then ends with an error naming every job that
//!   had not ended (they may still run; a later run submits only what is
//!   missing). The environment variable `SUSPLAB_SLURM_UNANSWERED_S`
//!   ([`UNANSWERED_ENV`]: whole seconds; other values are ignored) overrides
//!   the limit, for tests.
//!
//! `tests/slurm/fake/` holds a fake `sbatch`, `squeue`, `scontrol` and
//! `scancel` that run the jobs on this machine and can be told to do each of
//! the above; the `slurm_fake` tests use it, the `slurm` tests a real cluster.
//!
//! Concurrency rests on the claims of `claims.rs`: a node whose key is
//! claimed by a live runner is not submitted but waited for (its dependents'
//! jobs wait for the input in `run --node`), a node still queued by an
//! earlier submission is depended on rather than submitted again, and two
//! jobs of one node from two submitters compute it once (the second waits
//! for the first one's claim).

use crate::dag::Dag;
use crate::exec::{self, ExecError, RunState, Status, Workspace};
use crate::experiment::Experiment;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, HashMap};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Options of `run --executor slurm`.
#[derive(Debug, Clone, Default)]
pub struct SlurmOptions {
    /// `--partition`.
    pub partition: Option<String>,
    /// `--account`.
    pub account: Option<String>,
    /// `--time`.
    pub time: Option<String>,
    /// `--mem`.
    pub mem: Option<String>,
    /// `--cpus-per-task`.
    pub cpus_per_task: Option<u32>,
    /// Further `sbatch` arguments, passed as given.
    pub sbatch_args: Vec<String>,
    /// Print the job ids and return without waiting.
    pub no_wait: bool,
    /// Print no progress.
    pub quiet: bool,
}

/// One submitted job.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Job {
    /// Node label (or `publish`).
    pub label: String,
    /// Node key (empty for the publish job).
    pub key: String,
    /// Slurm job id.
    pub job_id: String,
    /// Its log.
    pub log: PathBuf,
}

/// A submission as its record `slurm/<submission>.json` holds it.
#[derive(Debug, Clone, Serialize, Deserialize, Default)]
pub struct Submission {
    /// Experiment name.
    pub experiment: String,
    /// Submission id, `<ms since the Unix epoch>-<submitter pid>` (unique
    /// on one host even for submitters started in the same millisecond):
    /// the record's and the log folder's name.
    pub submission: String,
    /// Node jobs, in submission order.
    pub jobs: Vec<Job>,
    /// Jobs of an earlier submission this one depends on (label → id).
    #[serde(default)]
    pub reused: BTreeMap<String, String>,
    /// The publish job.
    pub publish: Option<Job>,
    /// Why the submission was aborted before it was complete (a failed
    /// `sbatch`), and what became of the jobs it had queued.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aborted: Option<String>,
}

fn records_dir(ws: &Workspace, name: &str) -> PathBuf {
    ws.experiment_dir(name).join("slurm")
}

/// Orders submission ids by time, then submitter.
fn id_order(id: &str) -> (u64, u64) {
    let (ms, pid) = id.split_once('-').unwrap_or((id, "0"));
    (ms.parse().unwrap_or(0), pid.parse().unwrap_or(0))
}

/// Every recorded submission of an experiment, oldest first.
pub fn submissions(ws: &Workspace, name: &str) -> Vec<Submission> {
    let Ok(rd) = std::fs::read_dir(records_dir(ws, name)) else {
        return vec![];
    };
    let mut subs: Vec<Submission> = rd
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().ends_with(".json"))
        .filter_map(|e| std::fs::read(e.path()).ok())
        .filter_map(|b| serde_json::from_slice::<Submission>(&b).ok())
        .collect();
    // A record of the earlier layout, one `slurm.json` per experiment.
    if let Some(old) = std::fs::read(ws.experiment_dir(name).join("slurm.json"))
        .ok()
        .and_then(|b| serde_json::from_slice::<Submission>(&b).ok())
    {
        subs.push(old);
    }
    subs.sort_by_key(|s| id_order(&s.submission));
    subs
}

/// The last submission of an experiment, if any.
pub fn last_submission(ws: &Workspace, name: &str) -> Option<Submission> {
    submissions(ws, name).pop()
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> ExecError + '_ {
    move |source| ExecError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn req(msg: impl Into<String>) -> ExecError {
    ExecError::Request(msg.into())
}

/// Single-quotes a word for `sh`.
fn sh(word: &str) -> String {
    format!("'{}'", word.replace('\'', r"'\''"))
}

fn absolute(p: &Path) -> Result<PathBuf, ExecError> {
    std::path::absolute(p).map_err(io(p))
}

/// A Slurm client command that failed.
#[derive(Debug)]
enum SlurmError {
    /// It could not be started: why.
    NotRun(String),
    /// It exited non-zero: its command line, exit status and stderr.
    Failed {
        cmd: String,
        status: String,
        stderr: String,
    },
}

impl SlurmError {
    /// What the command said (its stderr), or why it did not run.
    fn message(&self) -> &str {
        match self {
            SlurmError::NotRun(why) => why,
            SlurmError::Failed { stderr, .. } => stderr,
        }
    }

    /// Whether the scheduler answered that it does not know the job asked
    /// about (an ended job is forgotten after `MinJobAge`).
    fn invalid_job_id(&self) -> bool {
        matches!(self, SlurmError::Failed { stderr, .. } if stderr.contains("Invalid job id specified"))
    }
}

impl std::fmt::Display for SlurmError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SlurmError::NotRun(why) => f.write_str(why),
            SlurmError::Failed {
                cmd,
                status,
                stderr,
            } => write!(
                f,
                "`{cmd}` failed ({status}): {stderr}; check that the cluster is up (`sinfo`)"
            ),
        }
    }
}

/// Runs a Slurm client command and returns its stdout.
fn slurm_try(program: &str, args: &[String]) -> Result<String, SlurmError> {
    let out = Command::new(program).args(args).output().map_err(|e| {
        SlurmError::NotRun(format!(
            "cannot run `{program}`: {e}; install the Slurm client tools and put them on PATH \
             (on this machine: `make slurm-up` starts a one-node cluster)"
        ))
    })?;
    if !out.status.success() {
        return Err(SlurmError::Failed {
            cmd: format!("{program} {}", args.join(" ")),
            status: out.status.to_string(),
            stderr: String::from_utf8_lossy(&out.stderr).trim().to_string(),
        });
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// [`slurm_try`] with its failure as an [`ExecError`].
fn slurm_cmd(program: &str, args: &[String]) -> Result<String, ExecError> {
    slurm_try(program, args).map_err(|e| req(e.to_string()))
}

/// How long [`wait`] goes on polling a scheduler that does not answer
/// before it gives up \[s\]: three times Slurm's default `MessageTimeout`
/// (10 s) over several polls, so one slow answer is not a failure.
pub const UNANSWERED_LIMIT_S: u64 = 120;

/// The environment variable that overrides [`UNANSWERED_LIMIT_S`] (whole
/// seconds; other values are ignored), so tests need not wait two minutes.
pub const UNANSWERED_ENV: &str = "SUSPLAB_SLURM_UNANSWERED_S";

/// [`UNANSWERED_LIMIT_S`], or its override [`UNANSWERED_ENV`] \[s\].
fn unanswered_limit_s() -> u64 {
    std::env::var(UNANSWERED_ENV)
        .ok()
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or(UNANSWERED_LIMIT_S)
}

/// Job ids of jobs still known to the scheduler and not finished; an error
/// when `squeue` does not answer (then nothing is known to have ended).
fn live_jobs(ids: &[String]) -> Result<HashMap<String, String>, ExecError> {
    if ids.is_empty() {
        return Ok(HashMap::new());
    }
    let out = match slurm_try(
        "squeue",
        &[
            "-h".into(),
            "-j".into(),
            ids.join(","),
            "-o".into(),
            "%i %T".into(),
        ],
    ) {
        Ok(out) => out,
        // `squeue -j` of one id the scheduler has forgotten is an error
        // (of several ids, it leaves the forgotten ones out): an answer.
        Err(e) if e.invalid_job_id() => String::new(),
        Err(e) => return Err(req(e.to_string())),
    };
    Ok(out
        .lines()
        .filter_map(|l| l.split_once(' '))
        .filter(|(_, s)| matches!(*s, "PENDING" | "RUNNING" | "CONFIGURING" | "COMPLETING"))
        .map(|(i, s)| (i.to_string(), s.to_string()))
        .collect())
}

/// What the scheduler says of a job `squeue` no longer lists as live.
#[derive(Debug, Clone, PartialEq)]
enum JobEnd {
    /// `scontrol show job` answered.
    Known {
        /// `JobState`.
        state: String,
        /// `ExitCode`.
        code: String,
        /// Cancelled because a dependency failed.
        dependency: bool,
    },
    /// The scheduler no longer knows the job (it forgets an ended job after
    /// `MinJobAge`): how it ended is unknown, the lake decides.
    Forgotten,
    /// The scheduler did not answer.
    Unanswered(String),
}

/// How a job ended, from `scontrol show job`.
fn job_end(id: &str) -> JobEnd {
    let out = match slurm_try(
        "scontrol",
        &["show".into(), "job".into(), "-o".into(), id.into()],
    ) {
        Ok(out) => out,
        Err(e) if e.invalid_job_id() => return JobEnd::Forgotten,
        Err(e) => return JobEnd::Unanswered(e.to_string()),
    };
    let field = |name: &str| {
        out.split_whitespace()
            .find_map(|w| w.strip_prefix(name))
            .unwrap_or("UNKNOWN")
            .to_string()
    };
    JobEnd::Known {
        state: field("JobState="),
        code: field("ExitCode="),
        dependency: out.contains("Reason=Dependency") || out.contains("DependencyNeverSatisfied"),
    }
}

/// What `status` and the wait say of a job the scheduler has forgotten and
/// whose output is missing.
const FORGOTTEN_MISSING: &str =
    "unknown to the scheduler (forgotten after MinJobAge?) and its output is missing";

/// Whether a node's lake file is present and valid, found by its key alone
/// (a key names one node, whatever its stage).
fn in_lake(ws: &Workspace, key: &str) -> bool {
    let Ok(rd) = std::fs::read_dir(ws.lake.lake_dir()) else {
        return false;
    };
    rd.flatten().any(|e| {
        let stage = e.file_name().to_string_lossy().into_owned();
        matches!(ws.lake.is_valid(&stage, key), Ok(true))
    })
}

/// Whether the manifest of `name` is final (written by `publish`, or by a
/// later run), so that a forgotten publish job is known to have run.
fn manifest_final(ws: &Workspace, name: &str) -> bool {
    ws.read_manifest(name)
        .ok()
        .flatten()
        .is_some_and(|m| m.state != RunState::Running)
}

fn write_record(ws: &Workspace, sub: &Submission) -> Result<(), ExecError> {
    let path = records_dir(ws, &sub.experiment).join(format!("{}.json", sub.submission));
    crate::fsutil::write_atomic(&path, &serde_json::to_vec_pretty(sub).unwrap_or_default())
        .map_err(io(&path))
}

/// A failed `sbatch` for `label` mid-submission: cancels every job `sub`
/// had queued (else they would run with no record and no publish job),
/// records the aborted submission and returns the error.
fn abort(ws: &Workspace, sub: &mut Submission, label: &str, e: &SlurmError) -> ExecError {
    let ids: Vec<String> = sub.jobs.iter().map(|j| j.job_id.clone()).collect();
    let cancelled = if ids.is_empty() {
        "no job had been queued".to_string()
    } else {
        match slurm_try("scancel", &ids) {
            Ok(_) => format!(
                "the {} jobs it had queued were cancelled ({})",
                ids.len(),
                ids.join(",")
            ),
            Err(c) => format!(
                "cancelling the {} jobs it had queued failed ({c}): `scancel {}` stops them",
                ids.len(),
                ids.join(" ")
            ),
        }
    };
    let why = format!("sbatch refused the job of {label}: {}", e.message());
    sub.aborted = Some(format!("{why}; {cancelled}"));
    let recorded = match write_record(ws, sub) {
        Ok(()) => String::new(),
        Err(w) => format!(" (the record could not be written: {w})"),
    };
    req(format!(
        "{why}; submission {} was aborted and {cancelled}{recorded}. Fix the cause (queue \
         limits, partition, account) and run `susplab run --executor slurm` again: it submits \
         every node that is not in the lake",
        sub.submission
    ))
}

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

extern "C" fn on_sigint(_: libc::c_int) {
    INTERRUPTED.store(true, Ordering::SeqCst);
}

/// Submits the stale nodes of `dag` and (unless `no_wait`) waits for them.
pub fn submit(
    ws: &Workspace,
    exp: &Experiment,
    dag: &Dag,
    experiment_file: &Path,
    warnings: &[String],
    opts: &SlurmOptions,
) -> Result<(), ExecError> {
    let exe = std::env::current_exe().map_err(|e| req(format!("cannot locate susplab: {e}")))?;
    let data = absolute(&ws.data)?;
    let file = absolute(experiment_file)?;
    let plan = exec::plan(ws, exp, dag, &[]);
    exec::write_manifest(ws, exp, dag, RunState::Running, &[], None, warnings)?;

    let submission = format!("{}-{}", crate::claims::now_ms(), std::process::id());
    let log_dir = data.join("slurm").join(&submission);
    std::fs::create_dir_all(&log_dir).map_err(io(&log_dir))?;

    // Node jobs of earlier submissions still queued or running, by key. A
    // submission's node jobs have all ended once its publish job (afterany
    // on every one of them) has, so only those with a live publish job are
    // asked about.
    let earlier = submissions(ws, &exp.name);
    let publish_ids: Vec<String> = earlier
        .iter()
        .filter_map(|s| s.publish.as_ref().map(|p| p.job_id.clone()))
        .collect();
    let open = live_jobs(&publish_ids)?;
    let prev_jobs: Vec<&Job> = earlier
        .iter()
        .filter(|s| {
            s.publish
                .as_ref()
                .is_some_and(|p| open.contains_key(&p.job_id))
        })
        .flat_map(|s| &s.jobs)
        .collect();
    let prev_ids: Vec<String> = prev_jobs.iter().map(|j| j.job_id.clone()).collect();
    let live = live_jobs(&prev_ids)?;
    let prev_live: HashMap<&str, &str> = prev_jobs
        .iter()
        .filter(|j| live.contains_key(&j.job_id))
        .map(|j| (j.key.as_str(), j.job_id.as_str()))
        .collect();

    let mut common: Vec<String> = vec!["--parsable".into()];
    let mut add = |flag: &str, v: &Option<String>| {
        if let Some(v) = v {
            common.push(format!("--{flag}={v}"));
        }
    };
    add("partition", &opts.partition);
    add("account", &opts.account);
    add("time", &opts.time);
    add("mem", &opts.mem);
    add("cpus-per-task", &opts.cpus_per_task.map(|n| n.to_string()));
    common.extend(opts.sbatch_args.iter().cloned());

    let mut sub = Submission {
        experiment: exp.name.clone(),
        submission: submission.clone(),
        ..Default::default()
    };
    // Node index → the job that makes it (this or an earlier submission).
    let mut job_of: Vec<Option<String>> = vec![None; dag.nodes.len()];
    let now = crate::claims::now_ms();
    for (i, n) in dag.nodes.iter().enumerate() {
        if matches!(plan.status[i], Status::Cached) {
            continue;
        }
        if let Some(id) = prev_live.get(n.key.as_str()) {
            job_of[i] = Some(id.to_string());
            sub.reused.insert(n.label.clone(), id.to_string());
            continue;
        }
        if ws.claims.read(&n.key).is_some_and(|c| c.is_live(now)) {
            // Being computed by another runner: its dependents wait for it.
            continue;
        }
        let deps: Vec<String> = n
            .inputs
            .iter()
            .filter_map(|(_, j)| job_of[*j].clone())
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .collect();
        let log = log_dir.join(format!("{}.out", n.label.replace('/', "_")));
        let cmd = format!(
            "exec {} --data {} run {} --node {}",
            sh(&exe.to_string_lossy()),
            sh(&data.to_string_lossy()),
            sh(&file.to_string_lossy()),
            n.key
        );
        let mut args = common.clone();
        args.push(format!("--job-name=susplab:{}", n.label));
        args.push(format!("--output={}", log.display()));
        if !deps.is_empty() {
            args.push(format!("--dependency=afterok:{}", deps.join(":")));
            args.push("--kill-on-invalid-dep=yes".into());
        }
        args.push(format!("--wrap={cmd}"));
        let out = match slurm_try("sbatch", &args) {
            Ok(out) => out,
            Err(e) => return Err(abort(ws, &mut sub, &n.label, &e)),
        };
        let id = out.trim().split(';').next().unwrap_or("").to_string();
        job_of[i] = Some(id.clone());
        sub.jobs.push(Job {
            label: n.label.clone(),
            key: n.key.clone(),
            job_id: id,
            log,
        });
    }
    // The publish job: after every node job, whatever their outcome.
    let mut all: Vec<String> = job_of.iter().flatten().cloned().collect();
    all.sort();
    all.dedup();
    let log = log_dir.join("publish.out");
    let mut args = common.clone();
    args.push(format!("--job-name=susplab:publish:{}", exp.name));
    args.push(format!("--output={}", log.display()));
    if !all.is_empty() {
        args.push(format!("--dependency=afterany:{}", all.join(":")));
    }
    args.push(format!(
        "--wrap=exec {} --data {} -q publish {}",
        sh(&exe.to_string_lossy()),
        sh(&data.to_string_lossy()),
        sh(&file.to_string_lossy())
    ));
    let id = match slurm_try("sbatch", &args) {
        Ok(out) => out.trim().to_string(),
        Err(e) => return Err(abort(ws, &mut sub, "publish", &e)),
    };
    sub.publish = Some(Job {
        label: "publish".into(),
        key: String::new(),
        job_id: id.split(';').next().unwrap_or("").to_string(),
        log,
    });
    write_record(ws, &sub)?;

    if opts.no_wait {
        for j in sub.jobs.iter().chain(&sub.publish) {
            println!("{}\t{}", j.job_id, j.label);
        }
        for (label, id) in &sub.reused {
            println!("{id}\t{label} (earlier submission)");
        }
        return Ok(());
    }
    wait(ws, exp, dag, &sub, opts)
}

/// One poll of the jobs in `pending`: the live ones, and how each other one
/// ended into `ended`; an error when the scheduler does not answer (a job
/// whose end it did not tell stays pending).
fn poll(
    pending: &[String],
    ended: &mut BTreeMap<String, JobEnd>,
) -> Result<HashMap<String, String>, String> {
    let live = live_jobs(pending).map_err(|e| e.to_string())?;
    for id in pending.iter().filter(|i| !live.contains_key(*i)) {
        match job_end(id) {
            JobEnd::Unanswered(e) => return Err(e),
            end => {
                ended.insert(id.clone(), end);
            }
        }
    }
    Ok(live)
}

/// Waits for a submission; returns the failed nodes as an error.
fn wait(
    ws: &Workspace,
    exp: &Experiment,
    dag: &Dag,
    sub: &Submission,
    opts: &SlurmOptions,
) -> Result<(), ExecError> {
    unsafe {
        libc::signal(
            libc::SIGINT,
            on_sigint as extern "C" fn(libc::c_int) as libc::sighandler_t,
        );
    }
    let t0 = Instant::now();
    let limit_s = unanswered_limit_s();
    let total = sub.jobs.len() + sub.reused.len();
    // Every node job waited for: this submission's, and those of earlier
    // ones it depends on (their logs from their records, when found).
    let earlier: HashMap<String, Job> = submissions(ws, &exp.name)
        .into_iter()
        .flat_map(|s| s.jobs)
        .map(|j| (j.job_id.clone(), j))
        .collect();
    let mut node_jobs: Vec<Job> = sub.jobs.clone();
    for (label, id) in &sub.reused {
        node_jobs.push(earlier.get(id).cloned().unwrap_or_else(|| {
            Job {
                label: label.clone(),
                key: dag
                    .nodes
                    .iter()
                    .find(|n| &n.label == label)
                    .map(|n| n.key.clone())
                    .unwrap_or_default(),
                job_id: id.clone(),
                log: PathBuf::new(),
            }
        }));
    }
    let mut ids: Vec<String> = node_jobs.iter().map(|j| j.job_id.clone()).collect();
    ids.extend(sub.publish.iter().map(|j| j.job_id.clone()));
    let names: HashMap<&str, &str> = node_jobs
        .iter()
        .chain(&sub.publish)
        .map(|j| (j.job_id.as_str(), j.label.as_str()))
        .collect();
    let mut ended: BTreeMap<String, JobEnd> = BTreeMap::new();
    let mut last = (usize::MAX, 0);
    let mut answered = Instant::now();
    loop {
        if INTERRUPTED.load(Ordering::SeqCst) {
            return interrupted(sub);
        }
        let pending: Vec<String> = ids
            .iter()
            .filter(|i| !ended.contains_key(*i))
            .cloned()
            .collect();
        let live = match poll(&pending, &mut ended) {
            Ok(live) => {
                answered = Instant::now();
                live
            }
            Err(e) if answered.elapsed() < Duration::from_secs(limit_s) => {
                if !opts.quiet {
                    eprintln!("slurm: no answer yet ({e}); polling again");
                }
                std::thread::sleep(Duration::from_secs(limit_s.clamp(1, 2)));
                continue;
            }
            Err(e) => {
                let open: Vec<String> = ids
                    .iter()
                    .filter(|i| !ended.contains_key(*i))
                    .map(|i| format!("{i} {}", names.get(i.as_str()).unwrap_or(&"?")))
                    .collect();
                return Err(req(format!(
                    "the scheduler has not answered for {limit_s} s ({e}); {} of {} jobs had not \
                     ended ({}): they may still run. Every node that finished is in the lake; \
                     once `sinfo` answers, `susplab run --executor slurm` again submits only \
                     what is missing",
                    open.len(),
                    ids.len(),
                    open.join(", ")
                )));
            }
        };
        let running = live.values().filter(|s| *s == "RUNNING").count();
        let done = node_jobs
            .iter()
            .filter(|j| ended.contains_key(&j.job_id))
            .count();
        if !opts.quiet && (done, running) != last {
            eprintln!(
                "slurm: {done}/{total} node jobs done, {running} running ({:.1}s)",
                t0.elapsed().as_secs_f64()
            );
            last = (done, running);
        }
        if ended.len() == ids.len() {
            break;
        }
        std::thread::sleep(Duration::from_millis(300));
    }
    let mut failures = Vec::new();
    for Job {
        label,
        key,
        job_id: id,
        log,
    } in &node_jobs
    {
        let end = &ended[id];
        if matches!(end, JobEnd::Known { state, .. } if state == "COMPLETED") {
            continue;
        }
        // A job that did not complete (or is forgotten) may still have left
        // its node in the lake: another job of the node computed it, or the
        // job was cancelled after writing.
        if in_lake(ws, key) {
            continue;
        }
        let log = if log.as_os_str().is_empty() {
            "its log is in an earlier submission's folder".to_string()
        } else {
            format!("log {}", log.display())
        };
        let error = match end {
            JobEnd::Known {
                state,
                code,
                dependency: true,
            } if state == "CANCELLED" && code == "0:0" => {
                let missing: Vec<&str> = dag
                    .nodes
                    .iter()
                    .find(|n| &n.key == key)
                    .into_iter()
                    .flat_map(|n| &n.inputs)
                    .map(|(_, i)| &dag.nodes[*i])
                    .filter(|m| !matches!(ws.lake.is_valid(m.stage.name, &m.key), Ok(true)))
                    .map(|m| m.label.as_str())
                    .collect();
                if missing.is_empty() {
                    "skipped: an input's job failed".to_string()
                } else {
                    format!(
                        "skipped: input {} is missing (its job failed or was skipped)",
                        missing.join(", ")
                    )
                }
            }
            JobEnd::Known { state, code, .. } => {
                format!("job {id} {state}, exit code {code}, {log}")
            }
            JobEnd::Forgotten => format!("job {id} is {FORGOTTEN_MISSING}, {log}"),
            JobEnd::Unanswered(e) => format!("job {id}: no answer from the scheduler ({e}), {log}"),
        };
        failures.push(exec::Failure {
            label: label.clone(),
            error,
        });
    }
    if let Some(p) = &sub.publish {
        let how = match &ended[&p.job_id] {
            JobEnd::Known { state, .. } if state == "COMPLETED" => None,
            JobEnd::Known { state, code, .. } => Some(format!("ended {state} (exit code {code})")),
            // Forgotten: it ran if it wrote the manifest.
            JobEnd::Forgotten if manifest_final(ws, &exp.name) => None,
            JobEnd::Forgotten => Some(
                "is unknown to the scheduler (forgotten after MinJobAge?) and the manifest is \
                 not final"
                    .to_string(),
            ),
            JobEnd::Unanswered(e) => Some(format!("is not known ({e})")),
        };
        if let Some(how) = how
            && failures.is_empty()
        {
            return Err(req(format!(
                "the publish job {} of {} {how}; see {} and re-run `susplab publish` on the \
                 experiment",
                p.job_id,
                exp.name,
                p.log.display()
            )));
        }
    }
    if !opts.quiet {
        eprintln!(
            "slurm: {} of {} node jobs succeeded in {:.1}s; results in {}",
            total - failures.len(),
            total,
            t0.elapsed().as_secs_f64(),
            ws.experiment_dir(&exp.name).display()
        );
    }
    if failures.is_empty() {
        Ok(())
    } else {
        Err(ExecError::Failed(failures))
    }
}

fn interrupted(sub: &Submission) -> Result<(), ExecError> {
    let ids: Vec<String> = sub
        .jobs
        .iter()
        .chain(&sub.publish)
        .map(|j| j.job_id.clone())
        .collect();
    let ask = std::io::stdin().is_terminal() && std::io::stderr().is_terminal();
    if ask {
        eprint!(
            "\ninterrupted: cancel the {} submitted jobs with scancel? [y/N] ",
            ids.len()
        );
        let mut answer = String::new();
        let _ = std::io::stdin().read_line(&mut answer);
        if answer.trim().eq_ignore_ascii_case("y") || answer.trim().eq_ignore_ascii_case("yes") {
            slurm_cmd("scancel", &ids)?;
            return Err(req(format!(
                "interrupted: cancelled jobs {}",
                ids.join(",")
            )));
        }
    }
    Err(req(format!(
        "interrupted: jobs {} keep running; `susplab status` shows them, `scancel {}` stops them",
        ids.join(","),
        ids.join(" ")
    )))
}

/// `susplab publish`: stable names for every node in the lake and the final
/// manifest state (complete, or failed with the nodes that are missing).
pub fn publish(
    ws: &Workspace,
    exp: &Experiment,
    dag: &Dag,
    warnings: &[String],
) -> Result<(), ExecError> {
    exec::publish(ws, exp, dag)?;
    let missing: Vec<exec::Failure> = dag
        .nodes
        .iter()
        .filter(|n| !matches!(ws.lake.is_valid(n.stage.name, &n.key), Ok(true)))
        .map(|n| exec::Failure {
            label: n.label.clone(),
            error: "not in the lake: its job failed or was skipped (see `susplab status`)".into(),
        })
        .collect();
    let state = if missing.is_empty() {
        RunState::Complete
    } else {
        RunState::Failed
    };
    exec::write_manifest(
        ws,
        exp,
        dag,
        state,
        &missing,
        Some(crate::claims::now_ms()),
        warnings,
    )?;
    if missing.is_empty() {
        Ok(())
    } else {
        Err(ExecError::Failed(missing))
    }
}

/// Lines for `susplab status`: the jobs of the last submission. A job the
/// scheduler no longer knows is decided by its output (the node's lake
/// file, the publish job's final manifest), never taken as finished.
pub fn status_lines(ws: &Workspace, name: &str) -> Vec<String> {
    let Some(sub) = last_submission(ws, name) else {
        return vec![];
    };
    let mut ids: Vec<String> = sub.jobs.iter().map(|j| j.job_id.clone()).collect();
    ids.extend(sub.publish.iter().map(|j| j.job_id.clone()));
    let mut lines = vec![format!(
        "    slurm submission {} ({} jobs, logs in {}):",
        sub.submission,
        ids.len(),
        ws.data.join("slurm").join(&sub.submission).display()
    )];
    if let Some(why) = &sub.aborted {
        lines.push(format!("      aborted: {why}"));
    }
    let live = live_jobs(&ids);
    if let Err(e) = &live {
        lines.push(format!(
            "      the scheduler does not answer ({e}): job states are not known"
        ));
    }
    for j in sub.jobs.iter().chain(&sub.publish) {
        let publish = j.key.is_empty();
        let output = || {
            if publish {
                manifest_final(ws, name)
            } else {
                in_lake(ws, &j.key)
            }
        };
        let end = match &live {
            Ok(live) => match live.get(&j.job_id) {
                Some(s) => {
                    lines.push(format!("      {} {} {s}", j.job_id, j.label));
                    continue;
                }
                None => job_end(&j.job_id),
            },
            Err(e) => JobEnd::Unanswered(e.to_string()),
        };
        let state = match end {
            JobEnd::Known { state, code, .. } => format!("{state} (exit {code})"),
            JobEnd::Forgotten => match (output(), publish) {
                (true, false) => {
                    "done: forgotten by the scheduler, its output is in the lake".to_string()
                }
                (true, true) => {
                    "done: forgotten by the scheduler, the manifest is final".to_string()
                }
                (false, false) => FORGOTTEN_MISSING.to_string(),
                (false, true) => "unknown to the scheduler (forgotten after MinJobAge?) and the \
                                  manifest is not final (`susplab publish` writes it)"
                    .to_string(),
            },
            JobEnd::Unanswered(_) => format!(
                "state not known (no answer from the scheduler); {}",
                match (output(), publish) {
                    (true, false) => "its output is in the lake",
                    (false, false) => "its output is missing",
                    (true, true) => "the manifest is final",
                    (false, true) => "the manifest is not final",
                }
            ),
        };
        lines.push(format!("      {} {} {state}", j.job_id, j.label));
    }
    lines
}
