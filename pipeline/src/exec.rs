//! The executor: plans which nodes are cached and why the others are not,
//! runs the missing ones on a ready queue, writes each output atomically to
//! the lake, and keeps the experiment's manifest and stable names.
//!
//! **Scheduling.** A node starts as soon as every input exists: `--jobs`
//! workers take ready nodes from a queue ordered by the length of the
//! longest path below them (a critical-path heuristic), so `evaluate` never
//! waits for `ga_quality`. Each worker runs its node on a rayon pool of its
//! own ([`WorkerPool`]), so a stage's inner parallelism works and the node's
//! CPU time is exact (the sum of that pool's thread CPU clocks). When a node
//! fails, the nodes that need it are skipped and every independent branch
//! still finishes and is cached; the run then reports every failure.
//!
//! **Crash safety.** A node's output becomes visible only by an atomic
//! rename of a complete file, side outputs first and the primary Parquet
//! last, so a killed run leaves every finished node reusable and no partial
//! file under a final name.
//!
//! **The manifest** (`data/experiments/<name>/manifest.json`) is written
//! when a run starts — every node it will need, with its key, params and
//! inputs, status `running` — and again when it ends (`complete` or
//! `failed`, with the failures). `gc` keeps every key of every manifest and
//! every key with a live claim ([`crate::claims`]), so it never deletes what
//! a running experiment has made or is making. `plan` diffs against the
//! manifest (or, for a node this experiment never computed, against the
//! newest other manifest that has a node of that label) to say *why* a node
//! is stale.

use crate::claims::{Attempt, Claims};
use crate::dag::{Dag, Node};
use crate::experiment::Experiment;
use crate::fsutil::{link_atomic, write_atomic};
use crate::lake::{Lake, LakeError, Provenance};
use crate::progress::Observer;
use crate::stage::{InputSide, Inputs, NodeError, Side};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::collections::{BTreeMap, BinaryHeap};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

/// The commit this binary was built from (empty when unknown).
pub const GIT_COMMIT: &str = env!("SUSPLAB_GIT_COMMIT");

/// Errors of a run.
#[derive(Debug, thiserror::Error)]
pub enum ExecError {
    /// Nodes failed; every failure, in DAG order.
    #[error("{} node(s) failed:\n{}", .0.len(), .0.iter().map(|f| format!("  {}: {}", f.label, f.error)).collect::<Vec<_>>().join("\n"))]
    Failed(Vec<Failure>),
    /// The lake failed.
    #[error(transparent)]
    Lake(#[from] LakeError),
    /// Other I/O.
    #[error("{path}: {source}")]
    Io {
        /// Path.
        path: PathBuf,
        /// Cause.
        #[source]
        source: std::io::Error,
    },
    /// A requested node does not exist or cannot run.
    #[error("{0}")]
    Request(String),
}

/// One failed (or skipped) node.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Failure {
    /// Node label.
    pub label: String,
    /// What went wrong.
    pub error: String,
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> ExecError + '_ {
    move |source| ExecError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// One node as the manifest remembers it.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ManifestNode {
    /// Stage name.
    pub stage: String,
    /// Stage version.
    pub version: u32,
    /// Key.
    pub key: String,
    /// Parameters.
    pub params: Value,
    /// Input role → key.
    pub inputs: BTreeMap<String, String>,
    /// Stable name below the experiment folder.
    pub stable_name: String,
}

/// Where the last run of an experiment stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum RunState {
    /// Started, not finished (or killed).
    #[default]
    Running,
    /// Every node computed.
    Complete,
    /// Some nodes failed.
    Failed,
}

/// Who ran it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct RunInfo {
    /// Host name.
    pub host: String,
    /// Process id.
    pub pid: u32,
    /// Start, ms since the Unix epoch.
    pub started_unix_ms: u64,
    /// End, ms since the Unix epoch (absent while running).
    pub finished_unix_ms: Option<u64>,
    /// susplab version.
    pub susplab_version: String,
    /// Commit of the binary.
    pub git_commit: String,
}

/// The experiment's manifest.
#[derive(Debug, Clone, Serialize, Deserialize, Default)]
pub struct Manifest {
    /// Experiment name.
    pub experiment: String,
    /// State of its last run.
    #[serde(default)]
    pub state: RunState,
    /// Who ran it.
    #[serde(default)]
    pub run: RunInfo,
    /// Failures of the last run.
    #[serde(default)]
    pub failures: Vec<Failure>,
    /// Plausibility warnings of the experiment.
    #[serde(default)]
    pub warnings: Vec<String>,
    /// Label → node.
    pub nodes: BTreeMap<String, ManifestNode>,
}

/// Where a run reads and writes.
pub struct Workspace {
    /// `data/`.
    pub data: PathBuf,
    /// The lake under it.
    pub lake: Lake,
    /// Claims under it.
    pub claims: Claims,
    /// Input tables this process has decoded and verified.
    inputs: InputCache,
}

/// Largest total size of the decoded input tables a process keeps for
/// the nodes that read them after the first \[bytes\] (an estimate: 8
/// bytes a cell).
const INPUT_CACHE_BYTES: usize = 256 << 20;

/// The input tables this process has read from the lake, decoded and
/// checked against their content hash, kept for the next node that reads
/// them: an input read by many nodes (a thesis road, read by the run of
/// every mass) is then decoded and verified once per run, not once per
/// reader. A node's file is content-addressed (its key fixes its values),
/// so an entry never goes stale; the least recently read go first past
/// [`INPUT_CACHE_BYTES`].
struct InputCache {
    inner: Mutex<InputCacheInner>,
    /// [`INPUT_CACHE_BYTES`], smaller in tests.
    budget: usize,
}

impl Default for InputCache {
    fn default() -> Self {
        Self {
            inner: Mutex::default(),
            budget: INPUT_CACHE_BYTES,
        }
    }
}

#[derive(Default)]
struct InputCacheInner {
    tables: BTreeMap<String, (Arc<Table>, usize, u64)>,
    bytes: usize,
    clock: u64,
}

impl InputCache {
    fn get(&self, key: &str) -> Option<Arc<Table>> {
        let mut c = self.inner.lock().ok()?;
        c.clock += 1;
        let now = c.clock;
        c.tables.get_mut(key).map(|(t, _, used)| {
            *used = now;
            Arc::clone(t)
        })
    }

    /// Keeps `table` (shared, not copied) unless it alone would take more
    /// than half the budget.
    fn put(&self, key: &str, table: &Arc<Table>) {
        let size = table.num_rows() * table.columns().len() * 8;
        if size > self.budget / 2 {
            return;
        }
        let Ok(mut c) = self.inner.lock() else {
            return;
        };
        while c.bytes + size > self.budget {
            let Some(oldest) = c
                .tables
                .iter()
                .min_by_key(|(_, (_, _, used))| *used)
                .map(|(k, _)| k.clone())
            else {
                break;
            };
            if let Some((_, b, _)) = c.tables.remove(&oldest) {
                c.bytes -= b;
            }
        }
        c.clock += 1;
        let now = c.clock;
        if let Some((_, b, _)) = c
            .tables
            .insert(key.to_string(), (Arc::clone(table), size, now))
        {
            c.bytes -= b;
        }
        c.bytes += size;
    }
}

impl Workspace {
    /// A workspace rooted at `data`.
    pub fn new(data: impl Into<PathBuf>) -> Self {
        let data = data.into();
        Self {
            lake: Lake::new(data.clone()),
            claims: Claims::new(&data),
            data,
            inputs: InputCache::default(),
        }
    }
    /// `data/experiments/<name>`.
    pub fn experiment_dir(&self, name: &str) -> PathBuf {
        self.data.join("experiments").join(name)
    }
    /// Reads an experiment's manifest (empty if none or unreadable: a run
    /// rewrites it; what must not guess uses [`Workspace::read_manifest`]).
    pub fn manifest(&self, name: &str) -> Manifest {
        self.read_manifest(name).ok().flatten().unwrap_or_default()
    }
    /// Reads an experiment's manifest: `Ok(None)` when the experiment has
    /// no folder, an error naming the file and the cause when the folder
    /// exists but its manifest is missing, unreadable, not a manifest, or
    /// names another experiment.
    pub fn read_manifest(&self, name: &str) -> Result<Option<Manifest>, String> {
        let dir = self.experiment_dir(name);
        if !dir.is_dir() {
            return Ok(None);
        }
        let path = dir.join("manifest.json");
        let bytes = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let m: Manifest = serde_json::from_slice(&bytes)
            .map_err(|e| format!("{}: not a manifest ({e})", path.display()))?;
        if m.experiment != name {
            return Err(format!(
                "{}: names experiment {:?}, not {name:?}",
                path.display(),
                m.experiment
            ));
        }
        Ok(Some(m))
    }
    fn experiment_names(&self) -> Vec<String> {
        let Ok(rd) = std::fs::read_dir(self.data.join("experiments")) else {
            return vec![];
        };
        let mut names: Vec<String> = rd
            .filter_map(|e| e.ok())
            .filter(|e| e.file_type().is_ok_and(|t| t.is_dir()))
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }
    /// Every experiment whose manifest reads.
    pub fn manifests(&self) -> Vec<Manifest> {
        self.experiment_names()
            .iter()
            .filter_map(|n| self.read_manifest(n).ok().flatten())
            .collect()
    }
    /// Every experiment folder whose manifest cannot be read, with why.
    pub fn unreadable_manifests(&self) -> Vec<(String, String)> {
        self.experiment_names()
            .into_iter()
            .filter_map(|n| self.read_manifest(&n).err().map(|e| (n, e)))
            .collect()
    }
    /// Path of a side output of a node.
    pub fn side_path(&self, stage: &str, key: &str, name: &str) -> PathBuf {
        self.lake
            .lake_dir()
            .join(stage)
            .join(format!("{key}.{name}"))
    }
}

/// A node's cache status.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    /// Output present and valid.
    Cached,
    /// Must run, with the reasons.
    Stale(Vec<String>),
}

/// The plan of one experiment.
pub struct Plan {
    /// Per node, its status.
    pub status: Vec<Status>,
}

/// Decides every node's status and explains the stale ones.
pub fn plan(ws: &Workspace, exp: &Experiment, dag: &Dag, force: &[String]) -> Plan {
    let own = ws.manifest(&exp.name);
    let others: Vec<Manifest> = ws
        .manifests()
        .into_iter()
        .filter(|m| m.experiment != exp.name)
        .collect();
    let mut status = Vec::with_capacity(dag.nodes.len());
    for n in &dag.nodes {
        let mut why = vec![];
        if force.iter().any(|f| f == n.stage.name) {
            why.push(format!("stage {} forced", n.stage.name));
        }
        match ws.lake.is_valid(n.stage.name, &n.key) {
            Ok(true) => {}
            Ok(false) => {
                let (old, whose) = match own.nodes.get(&n.label) {
                    Some(o) => (Some(o), None),
                    None => match others
                        .iter()
                        .rev()
                        .find_map(|m| m.nodes.get(&n.label).map(|o| (o, &m.experiment)))
                    {
                        Some((o, e)) => (Some(o), Some(e.as_str())),
                        None => (None, None),
                    },
                };
                let mut reasons = explain(n, dag, old);
                if let Some(e) = whose {
                    for r in &mut reasons {
                        *r = format!("{r} (against its last computation, by experiment {e})");
                    }
                }
                why.extend(reasons);
            }
            Err(e) => why.push(format!("lake file corrupt, recomputing: {e}")),
        }
        status.push(if why.is_empty() {
            Status::Cached
        } else {
            Status::Stale(why)
        });
    }
    Plan { status }
}

fn explain(n: &Node, dag: &Dag, old: Option<&ManifestNode>) -> Vec<String> {
    let Some(old) = old else {
        return vec!["new node: never computed in this experiment".into()];
    };
    let mut why = vec![];
    if old.key == n.key {
        why.push("output missing from the lake (deleted or never finished)".into());
        return why;
    }
    if old.version != n.stage.version {
        why.push(format!(
            "stage version {} → {}",
            old.version, n.stage.version
        ));
    }
    why.extend(crate::fingerprint::diff_params(&old.params, &n.params, 5));
    for (role, i) in &n.inputs {
        let k = &dag.nodes[*i].key;
        match old.inputs.get(role) {
            Some(ok) if ok == k => {}
            Some(_) => why.push(format!(
                "input {role} ({}:{}…) changed",
                dag.nodes[*i].stage.name,
                &k[..8]
            )),
            None => why.push(format!("new input {role}")),
        }
    }
    if why.len() > 8 {
        let more = why.len() - 6;
        why.truncate(6);
        why.push(format!("… and {more} more changes"));
    }
    if why.is_empty() {
        why.push("key scheme changed (salt: scheme version or numeric crate versions)".into());
    }
    why
}

/// Options of a run.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Stages to recompute even if cached.
    pub force: Vec<String>,
    /// Run only the node with this key (or unique key prefix) or label; its
    /// inputs must be in the lake. Returns at once if it already is.
    pub only: Option<String>,
    /// Worker threads (0: one per core).
    pub jobs: usize,
    /// Plausibility warnings of the experiment, kept in the manifest.
    pub warnings: Vec<String>,
}

/// What a run did.
#[derive(Debug, Clone, Default)]
pub struct Summary {
    /// Nodes computed.
    pub computed: usize,
    /// Nodes reused.
    pub cached: usize,
    /// Nodes another runner computed while this one waited.
    pub by_others: usize,
    /// CPU seconds per stage (computed nodes only).
    pub stage_cpu_seconds: BTreeMap<String, f64>,
    /// Wall seconds of the run.
    pub wall_seconds: f64,
    /// Why the manifest could not be updated, when the data folder is
    /// read-only and nothing had to be computed (the run still succeeds:
    /// every result was cached and is unchanged).
    pub manifest_not_updated: Option<String>,
    /// Nodes whose lake file the plan had as cached but whose decoded
    /// values did not match their content hash (tampered or corrupt):
    /// recomputed, with the reason.
    pub failed_verification: Vec<(String, String)>,
}

/// Verification on use: every node the plan has as cached is decoded in
/// full and its values checked against the content hash in its footer
/// ([`Lake::read`]; `plan` itself reads footers only). A file that fails is
/// a missing output: its node becomes stale and is recomputed. Returns the
/// nodes that failed, with the reason.
fn verify_cached(ws: &Workspace, dag: &Dag, plan: &mut Plan) -> Vec<(String, String)> {
    use rayon::prelude::*;
    let bad: Vec<(usize, String)> = plan
        .status
        .par_iter()
        .enumerate()
        .filter(|(_, s)| matches!(s, Status::Cached))
        .filter_map(|(i, _)| {
            let n = &dag.nodes[i];
            ws.lake
                .read(n.stage.name, &n.key)
                .err()
                .map(|e| (i, e.to_string()))
        })
        .collect();
    bad.into_iter()
        .map(|(i, e)| {
            plan.status[i] = Status::Stale(vec![format!(
                "lake file failed verification, recomputing: {e}"
            )]);
            (dag.nodes[i].label.clone(), e)
        })
        .collect()
}

/// A worker's private rayon pool, whose threads' CPU clocks it knows: a
/// node runs on it (with whatever inner parallelism its stage uses), and
/// its CPU time is the sum of the pool threads' CPU clocks over the node —
/// exact, since no other node runs on that pool meanwhile.
pub struct WorkerPool {
    pool: Option<rayon::ThreadPool>,
    clocks: std::sync::Arc<Mutex<Vec<libc::clockid_t>>>,
}

impl WorkerPool {
    /// A pool of `threads` threads.
    pub fn new(threads: usize) -> Self {
        let clocks = std::sync::Arc::new(Mutex::new(vec![]));
        let c = clocks.clone();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads.max(1))
            .start_handler(move |_| {
                if let Some(id) = this_thread_clock()
                    && let Ok(mut v) = c.lock()
                {
                    v.push(id);
                }
            })
            .build()
            .ok();
        // Make sure every thread has registered its clock before use.
        if let Some(p) = &pool {
            let n = p.current_num_threads();
            let t0 = Instant::now();
            while clocks.lock().map(|v| v.len()).unwrap_or(n) < n
                && t0.elapsed() < Duration::from_secs(2)
            {
                std::thread::yield_now();
            }
        }
        Self { pool, clocks }
    }

    /// CPU seconds used by the pool's threads so far.
    pub fn cpu_seconds(&self) -> f64 {
        let clocks = self.clocks.lock().map(|v| v.clone()).unwrap_or_default();
        if clocks.is_empty() {
            return wall_seconds();
        }
        clocks.iter().map(|&c| clock_seconds(c)).sum()
    }

    /// Runs `f` on the pool (or on the calling thread if it could not be
    /// built); returns its result and its CPU seconds.
    pub fn run<T: Send>(&self, f: impl FnOnce() -> T + Send) -> (T, f64) {
        let c0 = self.cpu_seconds();
        let out = match &self.pool {
            Some(p) => p.install(f),
            None => f(),
        };
        (out, self.cpu_seconds() - c0)
    }
}

fn wall_seconds() -> f64 {
    static START: std::sync::OnceLock<Instant> = std::sync::OnceLock::new();
    START.get_or_init(Instant::now).elapsed().as_secs_f64()
}

/// The CPU clock of the calling thread (Linux).
fn this_thread_clock() -> Option<libc::clockid_t> {
    #[cfg(target_os = "linux")]
    {
        let mut c: libc::clockid_t = 0;
        // SAFETY: pthread_self is always valid for the calling thread; the
        // out-pointer is a valid clockid_t.
        (unsafe { libc::pthread_getcpuclockid(libc::pthread_self(), &mut c) } == 0).then_some(c)
    }
    #[cfg(not(target_os = "linux"))]
    {
        None
    }
}

fn clock_seconds(clock: libc::clockid_t) -> f64 {
    #[cfg(target_os = "linux")]
    {
        let mut ts = libc::timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: a valid out-pointer to a timespec.
        if unsafe { libc::clock_gettime(clock, &mut ts) } == 0 {
            return ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9;
        }
    }
    let _ = clock;
    wall_seconds()
}

/// A test hook that makes interruption deterministic: with
/// `SUSPLAB_TEST_PAUSE_AFTER=N` and `SUSPLAB_TEST_PAUSE_FILE=P`, once `N`
/// nodes have finished no new node starts until the file `P` exists; the
/// run writes `P.paused` when it stops there. Unset in normal use.
struct PausePoint {
    after: usize,
    release: PathBuf,
}

impl PausePoint {
    fn from_env() -> Option<Self> {
        let after = std::env::var("SUSPLAB_TEST_PAUSE_AFTER")
            .ok()?
            .parse()
            .ok()?;
        let release = PathBuf::from(std::env::var_os("SUSPLAB_TEST_PAUSE_FILE")?);
        Some(Self { after, release })
    }
    fn wait_if_due(&self, finished: usize) {
        if finished < self.after || self.release.exists() {
            return;
        }
        let mut marker = self.release.clone().into_os_string();
        marker.push(".paused");
        let _ = std::fs::write(&marker, b"");
        while !self.release.exists() {
            std::thread::sleep(Duration::from_millis(10));
        }
    }
}

/// A test hook that holds one node mid-run: with
/// `SUSPLAB_TEST_PAUSE_NODE=LABEL` and `SUSPLAB_TEST_PAUSE_FILE=P`, the
/// node `LABEL`, once claimed, does not start its stage until `P` exists,
/// and writes `P.paused` when it stops there. It lets a test kill a node's
/// process (or its batch job) while the node runs, without a race. Unset in
/// normal use.
fn pause_in_node(label: &str) {
    let (Some(node), Some(release)) = (
        std::env::var_os("SUSPLAB_TEST_PAUSE_NODE"),
        std::env::var_os("SUSPLAB_TEST_PAUSE_FILE"),
    ) else {
        return;
    };
    if node == label {
        PausePoint {
            after: 0,
            release: PathBuf::from(release),
        }
        .wait_if_due(0);
    }
}

/// What happened to one node.
enum Outcome {
    Computed(f64),
    ByOther,
    Failed(String),
}

struct Queue {
    ready: BinaryHeap<(usize, std::cmp::Reverse<usize>)>,
    waiting_inputs: Vec<usize>,
    outcome: Vec<Option<Result<(), String>>>,
    running: usize,
    left: usize,
    finished: usize,
}

/// Runs the experiment (module doc).
pub fn run(
    ws: &Workspace,
    exp: &Experiment,
    dag: &Dag,
    opts: &RunOptions,
    obs: &dyn Observer,
) -> Result<Summary, ExecError> {
    if let Some(target) = &opts.only {
        return run_single(ws, exp, dag, target, opts, obs);
    }
    let t0 = Instant::now();
    let mut plan = plan(ws, exp, dag, &opts.force);
    let failed_verification = verify_cached(ws, dag, &mut plan);
    let todo: Vec<bool> = plan
        .status
        .iter()
        .map(|s| matches!(s, Status::Stale(_)))
        .collect();
    let total = todo.iter().filter(|t| **t).count();
    // A read-only data folder still serves a fully cached run: the manifest
    // write is then the only write, and its failure is reported, not fatal.
    let mut manifest_not_updated = None;
    let read_only = |e: &ExecError| {
        matches!(e, ExecError::Io { source, .. }
            if matches!(source.kind(), std::io::ErrorKind::ReadOnlyFilesystem | std::io::ErrorKind::PermissionDenied))
    };
    match write_manifest(ws, exp, dag, RunState::Running, &[], None, &opts.warnings) {
        Ok(()) => {}
        Err(e) if total == 0 && read_only(&e) => manifest_not_updated = Some(e.to_string()),
        Err(e) => return Err(e),
    }
    obs.start(total, dag.nodes.len() - total);

    let heights = dag.heights();
    let dependents = dag.dependents();
    let mut q = Queue {
        ready: BinaryHeap::new(),
        waiting_inputs: vec![0; dag.nodes.len()],
        outcome: vec![None; dag.nodes.len()],
        running: 0,
        left: total,
        finished: 0,
    };
    for (i, n) in dag.nodes.iter().enumerate() {
        if !todo[i] {
            q.outcome[i] = Some(Ok(()));
            continue;
        }
        q.waiting_inputs[i] = n.inputs.iter().filter(|(_, j)| todo[*j]).count();
        if q.waiting_inputs[i] == 0 {
            q.ready.push((heights[i], std::cmp::Reverse(i)));
        }
    }
    let state = Mutex::new(q);
    let cv = Condvar::new();
    let results: Mutex<Vec<(usize, Outcome)>> = Mutex::new(vec![]);
    let pause = PausePoint::from_env();
    let jobs = if opts.jobs == 0 {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    } else {
        opts.jobs
    };
    let heartbeat_stop = Mutex::new(false);
    let heartbeat_cv = Condvar::new();
    let held: Mutex<BTreeMap<String, String>> = Mutex::new(BTreeMap::new());

    std::thread::scope(|scope| {
        // Lease renewal for every claim this run holds.
        scope.spawn(|| {
            let mut stop = heartbeat_stop.lock().unwrap_or_else(|e| e.into_inner());
            while !*stop {
                let (s, _) = heartbeat_cv
                    .wait_timeout(stop, ws.claims.lease() / 3)
                    .unwrap_or_else(|e| e.into_inner());
                stop = s;
                if let Ok(h) = held.lock() {
                    for (key, label) in h.iter() {
                        let _ = ws.claims.renew(key, label);
                    }
                }
            }
        });
        let workers: Vec<_> = (0..jobs.min(total.max(1)))
            .map(|_| {
                scope.spawn(|| {
                    let pool = WorkerPool::new(jobs);
                    loop {
                        let i = {
                            let mut g = state.lock().unwrap_or_else(|e| e.into_inner());
                            loop {
                                if g.left == 0 {
                                    cv.notify_all();
                                    return;
                                }
                                if let Some(p) = &pause {
                                    let finished = g.finished;
                                    if finished >= p.after && !p.release.exists() {
                                        drop(g);
                                        p.wait_if_due(finished);
                                        g = state.lock().unwrap_or_else(|e| e.into_inner());
                                        continue;
                                    }
                                }
                                if let Some((_, std::cmp::Reverse(i))) = g.ready.pop() {
                                    g.running += 1;
                                    break i;
                                }
                                g = cv.wait(g).unwrap_or_else(|e| e.into_inner());
                            }
                        };
                        let n = &dag.nodes[i];
                        let outcome = match claim_and_run(ws, exp, dag, i, obs, &held, &pool, false)
                        {
                            Ok(o) => o,
                            Err(e) => Outcome::Failed(e.to_string()),
                        };
                        let mut g = state.lock().unwrap_or_else(|e| e.into_inner());
                        g.running -= 1;
                        g.left -= 1;
                        g.finished += 1;
                        let ok = !matches!(outcome, Outcome::Failed(_));
                        g.outcome[i] = Some(if ok { Ok(()) } else { Err(String::new()) });
                        let mut skipped = vec![];
                        if ok {
                            for &d in &dependents[i] {
                                if todo[d] {
                                    g.waiting_inputs[d] -= 1;
                                    if g.waiting_inputs[d] == 0 {
                                        g.ready.push((heights[d], std::cmp::Reverse(d)));
                                    }
                                }
                            }
                        } else {
                            // Skip everything downstream of the failure.
                            let mut stack: Vec<usize> = dependents[i].clone();
                            while let Some(d) = stack.pop() {
                                if todo[d] && g.outcome[d].is_none() {
                                    g.outcome[d] = Some(Err(String::new()));
                                    g.left -= 1;
                                    skipped.push(d);
                                    stack.extend(dependents[d].iter().copied());
                                }
                            }
                        }
                        drop(g);
                        cv.notify_all();
                        let mut r = results.lock().unwrap_or_else(|e| e.into_inner());
                        for d in skipped {
                            r.push((
                                d,
                                Outcome::Failed(format!("skipped: input {} failed", n.label)),
                            ));
                        }
                        r.push((i, outcome));
                    }
                })
            })
            .collect();
        for w in workers {
            let _ = w.join();
        }
        *heartbeat_stop.lock().unwrap_or_else(|e| e.into_inner()) = true;
        heartbeat_cv.notify_all();
    });
    obs.finish();

    let mut summary = Summary {
        cached: dag.nodes.len() - total,
        failed_verification,
        ..Default::default()
    };
    let mut results = results.into_inner().unwrap_or_else(|e| e.into_inner());
    results.sort_by_key(|(i, _)| *i);
    let mut failures = vec![];
    for (i, o) in results {
        match o {
            Outcome::Computed(cpu) => {
                summary.computed += 1;
                *summary
                    .stage_cpu_seconds
                    .entry(dag.nodes[i].stage.name.to_string())
                    .or_default() += cpu;
            }
            Outcome::ByOther => summary.by_others += 1,
            Outcome::Failed(error) => failures.push(Failure {
                label: dag.nodes[i].label.clone(),
                error,
            }),
        }
    }
    match publish(ws, exp, dag) {
        Ok(()) => {}
        Err(e) if total == 0 && read_only(&e) => {
            manifest_not_updated.get_or_insert_with(|| e.to_string());
        }
        Err(e) => return Err(e),
    }
    let state = if failures.is_empty() {
        RunState::Complete
    } else {
        RunState::Failed
    };
    if manifest_not_updated.is_none() {
        match write_manifest(
            ws,
            exp,
            dag,
            state,
            &failures,
            Some(crate::claims::now_ms()),
            &opts.warnings,
        ) {
            Ok(()) => {}
            Err(e) if total == 0 && read_only(&e) => manifest_not_updated = Some(e.to_string()),
            Err(e) => return Err(e),
        }
    }
    summary.manifest_not_updated = manifest_not_updated;
    summary.wall_seconds = t0.elapsed().as_secs_f64();
    if failures.is_empty() {
        Ok(summary)
    } else {
        Err(ExecError::Failed(failures))
    }
}

/// `run --node`: one node, reading only its own inputs; returns at once
/// when the node is already in the lake. Does not publish.
fn run_single(
    ws: &Workspace,
    exp: &Experiment,
    dag: &Dag,
    target: &str,
    opts: &RunOptions,
    obs: &dyn Observer,
) -> Result<Summary, ExecError> {
    let hits: Vec<usize> = (0..dag.nodes.len())
        .filter(|&i| dag.nodes[i].key.starts_with(target) || dag.nodes[i].label == target)
        .collect();
    let [i] = hits[..] else {
        return Err(ExecError::Request(format!(
            "{} nodes match {target:?}: give a longer key prefix or a label (see `susplab plan`)",
            hits.len()
        )));
    };
    let n = &dag.nodes[i];
    let forced = opts.force.iter().any(|f| f == n.stage.name);
    if !forced && matches!(ws.lake.is_valid(n.stage.name, &n.key), Ok(true)) {
        return Ok(Summary {
            cached: 1,
            ..Default::default()
        });
    }
    for (role, j) in &n.inputs {
        let m = &dag.nodes[*j];
        // An input claimed by a live runner (another submission's job) is
        // waited for rather than refused.
        while !matches!(ws.lake.is_valid(m.stage.name, &m.key), Ok(true))
            && ws
                .claims
                .read(&m.key)
                .is_some_and(|c| c.is_live(crate::claims::now_ms()))
        {
            std::thread::sleep(Duration::from_millis(100));
        }
        if !matches!(ws.lake.is_valid(m.stage.name, &m.key), Ok(true)) {
            return Err(ExecError::Request(format!(
                "input {role} ({}) of {} is not in the lake: run it first",
                m.label, n.label
            )));
        }
    }
    obs.start(1, 0);
    let held: Mutex<BTreeMap<String, String>> = Mutex::new(BTreeMap::new());
    let pool = WorkerPool::new(if opts.jobs == 0 {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    } else {
        opts.jobs
    });
    // The claim's lease is renewed while the node runs, as in `run`: a
    // batch job's node may take longer than one lease.
    let stop = Mutex::new(false);
    let stop_cv = Condvar::new();
    let out = std::thread::scope(|scope| {
        scope.spawn(|| {
            let mut g = stop.lock().unwrap_or_else(|e| e.into_inner());
            while !*g {
                g = stop_cv
                    .wait_timeout(g, ws.claims.lease() / 3)
                    .unwrap_or_else(|e| e.into_inner())
                    .0;
                if let Ok(h) = held.lock() {
                    for (key, label) in h.iter() {
                        let _ = ws.claims.renew(key, label);
                    }
                }
            }
        });
        let out = claim_and_run(ws, exp, dag, i, obs, &held, &pool, !forced);
        *stop.lock().unwrap_or_else(|e| e.into_inner()) = true;
        stop_cv.notify_all();
        out
    });
    obs.finish();
    match out? {
        Outcome::Computed(cpu) => Ok(Summary {
            computed: 1,
            stage_cpu_seconds: BTreeMap::from([(n.stage.name.to_string(), cpu)]),
            ..Default::default()
        }),
        Outcome::ByOther => Ok(Summary {
            by_others: 1,
            ..Default::default()
        }),
        Outcome::Failed(error) => Err(ExecError::Failed(vec![Failure {
            label: n.label.clone(),
            error,
        }])),
    }
}

/// Claims node `i`, runs it unless another runner already made or is
/// making it, and releases the claim. With `recheck`, a node found in the
/// lake once claimed (another runner finished it between the caller's look
/// and the claim) is not run again.
#[allow(clippy::too_many_arguments)]
fn claim_and_run(
    ws: &Workspace,
    exp: &Experiment,
    dag: &Dag,
    i: usize,
    obs: &dyn Observer,
    held: &Mutex<BTreeMap<String, String>>,
    pool: &WorkerPool,
    recheck: bool,
) -> Result<Outcome, ExecError> {
    let n = &dag.nodes[i];
    loop {
        match ws
            .claims
            .try_claim(&n.key, &n.label)
            .map_err(io(&ws.data))?
        {
            Attempt::Claimed => {
                if recheck && matches!(ws.lake.is_valid(n.stage.name, &n.key), Ok(true)) {
                    ws.claims.release(&n.key);
                    return Ok(Outcome::ByOther);
                }
                break;
            }
            Attempt::Held(_) => {
                // Another runner computes it: wait for its file or its end.
                while ws
                    .claims
                    .read(&n.key)
                    .is_some_and(|c| c.is_live(crate::claims::now_ms()))
                {
                    if matches!(ws.lake.is_valid(n.stage.name, &n.key), Ok(true)) {
                        return Ok(Outcome::ByOther);
                    }
                    std::thread::sleep(Duration::from_millis(50));
                }
                if matches!(ws.lake.is_valid(n.stage.name, &n.key), Ok(true)) {
                    return Ok(Outcome::ByOther);
                }
            }
        }
    }
    if let Ok(mut h) = held.lock() {
        h.insert(n.key.clone(), n.label.clone());
    }
    pause_in_node(&n.label);
    let (result, cpu) = pool.run(|| run_node(ws, exp, dag, i, obs));
    if let Ok(mut h) = held.lock() {
        h.remove(&n.key);
    }
    ws.claims.release(&n.key);
    Ok(match result {
        Ok(()) => Outcome::Computed(cpu),
        Err(e) => Outcome::Failed(e.to_string()),
    })
}

/// Reads node `i`'s inputs, runs its stage, writes its outputs.
fn run_node(
    ws: &Workspace,
    exp: &Experiment,
    dag: &Dag,
    i: usize,
    obs: &dyn Observer,
) -> Result<(), ExecError> {
    let n = &dag.nodes[i];
    let wall0 = Instant::now();
    obs.node_started(&n.label);
    let result = (|| {
        let mut inputs: Vec<(String, Arc<Table>)> = Vec::with_capacity(n.inputs.len());
        for (role, j) in &n.inputs {
            let m = &dag.nodes[*j];
            if let Some(t) = ws.inputs.get(&m.key) {
                inputs.push((role.clone(), t));
                continue;
            }
            let t = match ws.lake.read(m.stage.name, &m.key) {
                Ok((t, _)) => t,
                // A file whose footer looked fine but whose data does not
                // decode (or match its content hash): recompute it here.
                Err(LakeError::Corrupt { .. }) => {
                    run_node(ws, exp, dag, *j, obs)?;
                    ws.lake.read(m.stage.name, &m.key)?.0
                }
                Err(e) => return Err(e.into()),
            };
            let t = Arc::new(t);
            ws.inputs.put(&m.key, &t);
            inputs.push((role.clone(), t));
        }
        let sides = input_sides(ws, dag, n)?;
        let progress = |f: f64, msg: &str| obs.node_progress(&n.label, f, msg);
        let out = (n.stage.run)(&n.params, &Inputs::shared(&inputs, &sides), &progress).map_err(
            |e: NodeError| {
                ExecError::Failed(vec![Failure {
                    label: n.label.clone(),
                    error: e.to_string(),
                }])
            },
        )?;
        let prov = Provenance {
            experiment: exp.name.clone(),
            stage: n.stage.name.to_string(),
            key: n.key.clone(),
            params_json: crate::fingerprint::canonical(&n.params),
            input_keys: n
                .inputs
                .iter()
                .map(|(_, j)| dag.nodes[*j].key.clone())
                .collect(),
            susplab_version: env!("CARGO_PKG_VERSION").to_string(),
            git_commit: (!GIT_COMMIT.is_empty()).then(|| GIT_COMMIT.to_string()),
        };
        // Side outputs first, the primary file last: its presence means the
        // node is complete.
        for (name, side) in &out.sides {
            let path = ws.side_path(n.stage.name, &n.key, name);
            match side {
                Side::Table(t) => {
                    write_atomic(&path, &Lake::encode(t, &prov)?).map_err(io(&path))?
                }
                Side::Text(s) => write_atomic(&path, s.as_bytes()).map_err(io(&path))?,
                Side::Bytes(b) => write_atomic(&path, b).map_err(io(&path))?,
                Side::Recording(rec, opts) => {
                    if let Some(dir) = path.parent() {
                        std::fs::create_dir_all(dir).map_err(io(dir))?;
                    }
                    crate::recording::write_rrd_with(&path, rec, opts)
                        .map_err(|e| ExecError::Request(format!("{}: {e}", path.display())))?;
                }
            }
        }
        ws.lake.write(&out.table, &prov)?;
        Ok(())
    })();
    obs.node_finished(&n.label, result.is_ok(), wall0.elapsed().as_secs_f64());
    result
}

/// The side outputs of `n`'s inputs whose names end as its stage asks
/// (`Stage::SIDE_INPUTS`), per input in wiring order and by name. Nothing
/// is listed for a stage that asks for none.
fn input_sides(ws: &Workspace, dag: &Dag, n: &Node) -> Result<Vec<InputSide>, ExecError> {
    let wanted = n.stage.side_inputs;
    let mut out = vec![];
    if wanted.is_empty() {
        return Ok(out);
    }
    let mut listings: BTreeMap<&str, Vec<String>> = BTreeMap::new();
    for (role, j) in &n.inputs {
        let m = &dag.nodes[*j];
        let names = listings.entry(m.stage.name).or_insert_with(|| {
            let dir = ws.lake.lake_dir().join(m.stage.name);
            let mut v: Vec<String> = std::fs::read_dir(dir)
                .into_iter()
                .flatten()
                .flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect();
            v.sort();
            v
        });
        let prefix = format!("{}.", m.key);
        for f in names.iter() {
            let Some(side) = f.strip_prefix(&prefix) else {
                continue;
            };
            if side != "parquet" && wanted.iter().any(|w| side.ends_with(w)) {
                let path = ws.side_path(m.stage.name, &m.key, side);
                let bytes = std::fs::read(&path).map_err(io(&path))?;
                out.push(InputSide {
                    role: role.clone(),
                    name: side.to_string(),
                    bytes,
                });
            }
        }
    }
    Ok(out)
}

/// Writes the manifest: every node of the DAG, the run's state and
/// failures.
pub fn write_manifest(
    ws: &Workspace,
    exp: &Experiment,
    dag: &Dag,
    state: RunState,
    failures: &[Failure],
    finished: Option<u64>,
    warnings: &[String],
) -> Result<(), ExecError> {
    let dir = ws.experiment_dir(&exp.name);
    let started = if state == RunState::Running {
        crate::claims::now_ms()
    } else {
        ws.manifest(&exp.name).run.started_unix_ms
    };
    let manifest = Manifest {
        experiment: exp.name.clone(),
        state,
        run: RunInfo {
            host: crate::claims::host_name(),
            pid: std::process::id(),
            started_unix_ms: started,
            finished_unix_ms: finished,
            susplab_version: env!("CARGO_PKG_VERSION").to_string(),
            git_commit: GIT_COMMIT.to_string(),
        },
        failures: failures.to_vec(),
        warnings: warnings.to_vec(),
        nodes: dag
            .nodes
            .iter()
            .map(|n| {
                (
                    n.label.clone(),
                    ManifestNode {
                        stage: n.stage.name.into(),
                        version: n.stage.version,
                        key: n.key.clone(),
                        params: n.params.clone(),
                        inputs: n
                            .inputs
                            .iter()
                            .map(|(r, j)| (r.clone(), dag.nodes[*j].key.clone()))
                            .collect(),
                        stable_name: n.stable_name(),
                    },
                )
            })
            .collect(),
    };
    let path = dir.join("manifest.json");
    let bytes = serde_json::to_vec_pretty(&manifest).unwrap_or_default();
    write_atomic(&path, &bytes).map_err(io(&path))
}

/// Points the experiment's stable names at every node output (and side
/// output) that is in the lake.
pub fn publish(ws: &Workspace, exp: &Experiment, dag: &Dag) -> Result<(), ExecError> {
    let dir = ws.experiment_dir(&exp.name);
    // Side outputs per key: every `<key>.<name>` beside the primary file.
    let mut side: BTreeMap<String, Vec<String>> = BTreeMap::new();
    let mut stages: Vec<&str> = dag.nodes.iter().map(|n| n.stage.name).collect();
    stages.sort();
    stages.dedup();
    for st in stages {
        let Ok(rd) = std::fs::read_dir(ws.lake.lake_dir().join(st)) else {
            continue;
        };
        for f in rd.flatten() {
            let name = f.file_name().to_string_lossy().into_owned();
            if let Some((key, suffix)) = name.split_once('.')
                && suffix != "parquet"
                && key.len() == 64
                && !suffix.ends_with(".tmp")
            {
                side.entry(key.to_string())
                    .or_default()
                    .push(suffix.to_string());
            }
        }
    }
    // A field sweep: each variant's nodes in its folder under their own
    // names; the nodes of no variant (the stacked tables) at the top.
    let mut targets: Vec<(usize, PathBuf, String)> = vec![];
    let mut in_view = vec![false; dag.nodes.len()];
    for v in &dag.views {
        for (i, own) in &v.nodes {
            in_view[*i] = true;
            targets.push((*i, dir.join(&v.dir), own.clone()));
        }
    }
    for (i, n) in dag.nodes.iter().enumerate() {
        if !in_view[i] {
            targets.push((i, dir.clone(), n.variant.clone()));
        }
    }
    for (i, base, own) in targets {
        let n = &dag.nodes[i];
        let path = ws.lake.path_of(n.stage.name, &n.key);
        if !path.exists() {
            continue;
        }
        link_atomic(&path, &base.join((n.stage.stable_name)(&own))).map_err(io(&base))?;
        for suffix in side.get(&n.key).into_iter().flatten() {
            let aux = ws.side_path(n.stage.name, &n.key, suffix);
            link_atomic(&aux, &base.join((n.stage.side_name)(&own, suffix))).map_err(io(&base))?;
        }
    }
    Ok(())
}

/// What `gc` found.
#[derive(Debug, Default)]
pub struct GcReport {
    /// Files removed (or that would be).
    pub removed: Vec<PathBuf>,
    /// Bytes freed.
    pub bytes: u64,
    /// Files kept because a live claim covers them.
    pub kept_claimed: usize,
}

/// Deletes lake files that no manifest references and no live claim
/// covers; temporaries only when no live claim covers their key and they
/// are older than a lease.
///
/// **Never on doubt.** When a manifest or a claim that decides what is live
/// cannot be read, nothing is deleted (dry run or not): the error names each
/// file and how to repair or remove it.
pub fn gc(ws: &Workspace, dry_run: bool) -> Result<GcReport, ExecError> {
    let mut doubts: Vec<String> = ws
        .unreadable_manifests()
        .into_iter()
        .map(|(name, why)| {
            format!(
                "{why}; run the experiment again to rewrite it (`susplab run <file of {name}>`), or remove {} if it is no longer wanted",
                ws.experiment_dir(&name).display()
            )
        })
        .collect();
    doubts.extend(ws.claims.unreadable().into_iter().map(|p| {
        format!(
            "{}: not a claim; if no susplab process is running, remove it",
            p.display()
        )
    }));
    if !doubts.is_empty() {
        return Err(ExecError::Request(format!(
            "gc deletes nothing: what is live cannot be decided:\n  {}",
            doubts.join("\n  ")
        )));
    }
    let mut keep: std::collections::HashSet<String> = ws
        .manifests()
        .into_iter()
        .flat_map(|m| m.nodes.into_values().map(|n| n.key))
        .collect();
    let claimed = ws.claims.live_keys();
    let mut report = GcReport::default();
    let dir = ws.lake.lake_dir();
    let Ok(stages) = std::fs::read_dir(&dir) else {
        return Ok(report);
    };
    for st in stages.flatten() {
        let Ok(files) = std::fs::read_dir(st.path()) else {
            continue;
        };
        for f in files.flatten() {
            let name = f.file_name().to_string_lossy().into_owned();
            let key = name
                .trim_start_matches('.')
                .split('.')
                .next()
                .unwrap_or("")
                .to_string();
            let temp = name.starts_with('.') && name.ends_with(".tmp");
            if claimed.contains(&key) {
                report.kept_claimed += 1;
                continue;
            }
            if temp {
                let young = f
                    .metadata()
                    .and_then(|m| m.modified())
                    .ok()
                    .and_then(|t| t.elapsed().ok())
                    .is_none_or(|age| age < ws.claims.lease());
                if young {
                    continue;
                }
            } else if keep.contains(&key) {
                continue;
            }
            report.bytes += f.metadata().map(|m| m.len()).unwrap_or(0);
            if !dry_run {
                std::fs::remove_file(f.path()).map_err(io(&f.path()))?;
            }
            report.removed.push(f.path());
        }
    }
    if !dry_run {
        ws.claims.sweep();
    }
    keep.clear();
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The input cache hands back what it was given, keeps within its
    /// budget by dropping the least recently read table first, keeps no
    /// table larger than half of it, and hands out the table it holds
    /// (shared, not a copy).
    #[test]
    fn input_cache_keeps_the_recently_read_within_its_budget() {
        let table = |v: f64| {
            Arc::new(
                Table::builder()
                    .with_f64("x", vec![v; 100])
                    .build()
                    .unwrap(),
            )
        };
        let cache = InputCache {
            inner: Mutex::default(),
            budget: 4 * 800,
        };
        for (k, v) in [("a", 1.0), ("b", 2.0), ("c", 3.0), ("d", 4.0)] {
            cache.put(k, &table(v));
        }
        assert_eq!(cache.get("a"), Some(table(1.0)));
        cache.put("e", &table(5.0));
        assert_eq!(cache.get("b"), None, "the least recently read goes first");
        for (k, v) in [("a", 1.0), ("c", 3.0), ("d", 4.0), ("e", 5.0)] {
            assert_eq!(cache.get(k), Some(table(v)), "{k}");
        }
        let (one, two) = (cache.get("a").unwrap(), cache.get("a").unwrap());
        assert!(Arc::ptr_eq(&one, &two), "one table, shared");
        let big = table(0.0);
        let big = Arc::new(
            Table::builder()
                .with_f64("x", vec![big.f64s("x").unwrap()[0]; 201])
                .build()
                .unwrap(),
        );
        cache.put("big", &big);
        assert_eq!(cache.get("big"), None, "over half of the budget");
        assert!(cache.inner.lock().unwrap().bytes <= 4 * 800);
    }

    /// A stage that asks for side outputs gets those of its inputs whose
    /// names end as asked, per input and by name; temporaries, Parquet
    /// sides and other nodes' files are not read.
    #[test]
    fn side_outputs_reach_a_stage_that_reads_them() {
        let exp =
            Experiment::parse(crate::experiment::EMBEDDED_DEFAULT, Path::new("q.yaml")).unwrap();
        let dag = crate::nodes::build(&exp).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let ws = Workspace::new(dir.path());
        let node = |label: &str| &dag.nodes[dag.by_label(label).unwrap()];
        let (report, figures, html) = (node("report"), node("figures"), node("html"));
        let write = |n: &Node, name: &str, text: &str| {
            let p = ws.side_path(n.stage.name, &n.key, name);
            std::fs::create_dir_all(p.parent().unwrap()).unwrap();
            std::fs::write(p, text).unwrap();
        };
        write(report, "tables.md", "# t");
        write(figures, "pareto_504.5kg.svg", "<svg/>");
        write(figures, "overlay.svg", "<svg>o</svg>");
        write(figures, "all.parquet", "not read");
        let tmp = ws
            .lake
            .lake_dir()
            .join("figures")
            .join(format!(".{}.x.svg.1.tmp", figures.key));
        std::fs::write(tmp, "half").unwrap();
        write(node("grid/504.5kg"), "x.svg", "another node");
        let sides = input_sides(&ws, &dag, html).unwrap();
        let got: Vec<(&str, &str, &[u8])> = sides
            .iter()
            .map(|s| (s.role.as_str(), s.name.as_str(), s.bytes.as_slice()))
            .collect();
        assert_eq!(
            got,
            vec![
                ("report", "tables.md", &b"# t"[..]),
                ("figures", "overlay.svg", &b"<svg>o</svg>"[..]),
                ("figures", "pareto_504.5kg.svg", &b"<svg/>"[..]),
            ]
        );
        // A stage that asks for none reads nothing.
        assert!(input_sides(&ws, &dag, report).unwrap().is_empty());
        let inputs = Inputs::with_sides(&[], &sides);
        assert_eq!(inputs.side("report", "tables.md").unwrap(), b"# t");
        assert!(inputs.side("report", "nope.md").is_err());
        assert_eq!(inputs.sides("figures").len(), 2);
    }
}
