//! The DAG of an experiment: nodes (one stage, one variant, typed params,
//! named inputs) and their content keys.
//!
//! The engine builds it by calling every stage's `expand` in the order of
//! the dispatch table [`crate::nodes::STAGES`]; a stage finds its upstream
//! nodes by `(stage, variant)` with [`DagBuilder::find`]. Node indices are
//! a topological order by construction (a node's inputs exist before it).
//! `plan`'s listing of stages, their nodes and inputs comes from here, so
//! there is no second table to keep in step.

use crate::experiment::Experiment;
pub use crate::experiment::NODE_LIMIT;
use crate::fingerprint::{NodeKey, salt};
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress};
use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::Value;
use std::collections::HashMap;

/// A side table a stage writes ([`Stage::SIDE_TABLES`]).
#[derive(Debug)]
pub struct SideTable {
    /// Its side name in [`crate::stage::Output`] (`states.parquet`).
    pub side: &'static str,
    /// One line: what it holds.
    pub about: &'static str,
    /// Its columns and their units.
    pub columns: &'static [(&'static str, &'static str)],
}

/// A stage (module doc).
pub trait Stage {
    /// Name: lake folder, CLI, labels.
    const NAME: &'static str;
    /// Version: bump when the code changes the output.
    const VERSION: u32;
    /// Compute or presentation.
    const KIND: Kind;
    /// One line: what the stage computes.
    const ABOUT: &'static str;
    /// Columns of the primary output and their units.
    const COLUMNS: &'static [(&'static str, &'static str)];
    /// Side outputs of its inputs the stage reads, by how their names end
    /// (`".svg"`); none by default. They reach `run` through
    /// [`Inputs::sides`]. A side output is a function of its node's key like
    /// the primary table, so reading one keeps the key complete.
    const SIDE_INPUTS: &'static [&'static str] = &[];
    /// Side tables the stage writes beside its primary output (e.g.
    /// `evaluate`'s `states.parquet`), with their columns: documented in
    /// `docs/outputs.md` and checked against what a run writes like
    /// [`Stage::COLUMNS`]. None by default.
    const SIDE_TABLES: &'static [SideTable] = &[];
    /// Top-level parameter fields the key leaves out: where a source node
    /// finds its content (the `profile` stage's `file`), when the content
    /// itself is in the key as its hash. None by default.
    const KEY_EXCLUDES: &'static [&'static str] = &[];
    /// Typed parameters: what the key hashes and the run reads.
    type Params: Serialize + DeserializeOwned;
    /// Adds the stage's nodes (module doc).
    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError>;
    /// Computes one node.
    fn run(params: Self::Params, inputs: &Inputs, progress: Progress) -> Result<Output, NodeError>;
    /// Stable name of a node's primary output below
    /// `data/experiments/<name>/`, from its variant (`""` for a single node).
    fn stable_name(variant: &str) -> String {
        if variant.is_empty() {
            format!("{}.parquet", Self::NAME)
        } else {
            format!("{}/{variant}.parquet", Self::NAME)
        }
    }
    /// Stable name of a side output `side` (e.g. `pareto.png`).
    fn side_name(variant: &str, side: &str) -> String {
        if variant.is_empty() {
            format!("{}/{side}", Self::NAME)
        } else {
            format!("{}/{variant}.{side}", Self::NAME)
        }
    }
    /// The work one node of these parameters asks for, known before it
    /// runs ([`Work`]); nothing by default (a summary, a report).
    fn work(_params: &Self::Params) -> Work {
        Work::default()
    }
}

/// What a node (or an experiment) asks a machine to do, counted before
/// anything runs so that a study far beyond what was meant is refused at
/// load (`crate::experiment::LimitsSpec`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Work {
    /// Time-domain seconds simulated, summed over the runs \[s\] (a run of
    /// the half or full car counts once: its corners step together).
    pub simulated_s: f64,
    /// Evaluations of a design's objectives (frequency domain): GA
    /// individuals times generations, grid points, robust samples.
    pub evaluations: f64,
}

impl std::ops::Add for Work {
    type Output = Work;
    fn add(self, o: Work) -> Work {
        Work {
            simulated_s: self.simulated_s + o.simulated_s,
            evaluations: self.evaluations + o.evaluations,
        }
    }
}

impl Work {
    /// `s` simulated seconds.
    pub fn simulated(s: f64) -> Work {
        Work {
            simulated_s: s,
            evaluations: 0.0,
        }
    }
    /// `n` objective evaluations.
    pub fn evaluations(n: f64) -> Work {
        Work {
            simulated_s: 0.0,
            evaluations: n,
        }
    }
}

fn work_erased<S: Stage>(params: &Value) -> Work {
    serde_json::from_value::<S::Params>(params.clone())
        .map(|p| S::work(&p))
        .unwrap_or_default()
}

/// A stage as the dispatch table holds it (type-erased [`Stage`]).
#[derive(Debug, Clone, Copy)]
pub struct StageEntry {
    /// [`Stage::NAME`].
    pub name: &'static str,
    /// [`Stage::VERSION`].
    pub version: u32,
    /// [`Stage::KIND`].
    pub kind: Kind,
    /// [`Stage::ABOUT`].
    pub about: &'static str,
    /// [`Stage::COLUMNS`].
    pub columns: &'static [(&'static str, &'static str)],
    /// [`Stage::SIDE_INPUTS`].
    pub side_inputs: &'static [&'static str],
    /// [`Stage::SIDE_TABLES`].
    pub side_tables: &'static [SideTable],
    /// [`Stage::expand`].
    pub expand: fn(&Experiment, &mut DagBuilder) -> Result<(), FieldError>,
    /// Deserialises the params and calls [`Stage::run`].
    pub run: fn(&Value, &Inputs, Progress) -> Result<Output, NodeError>,
    /// [`Stage::stable_name`].
    pub stable_name: fn(&str) -> String,
    /// [`Stage::side_name`].
    pub side_name: fn(&str, &str) -> String,
    /// [`Stage::work`].
    pub work: fn(&Value) -> Work,
}

impl PartialEq for StageEntry {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name
    }
}

fn run_erased<S: Stage>(
    params: &Value,
    inputs: &Inputs,
    progress: Progress,
) -> Result<Output, NodeError> {
    let p: S::Params = serde_json::from_value(params.clone()).map_err(|e| NodeError::Params {
        stage: S::NAME,
        message: e.to_string(),
    })?;
    S::run(p, inputs, progress)
}

/// The dispatch-table entry of stage `S`.
pub const fn entry<S: Stage>() -> StageEntry {
    StageEntry {
        name: S::NAME,
        version: S::VERSION,
        kind: S::KIND,
        about: S::ABOUT,
        columns: S::COLUMNS,
        side_inputs: S::SIDE_INPUTS,
        side_tables: S::SIDE_TABLES,
        expand: S::expand,
        run: run_erased::<S>,
        stable_name: S::stable_name,
        side_name: S::side_name,
        work: work_erased::<S>,
    }
}

/// One node of the DAG.
#[derive(Debug, Clone)]
pub struct Node {
    /// Its stage.
    pub stage: &'static StageEntry,
    /// Variant within the stage (`504.5kg_course1_s3`; `""` for a single
    /// node).
    pub variant: String,
    /// `stage/variant`, or `stage` for a single node.
    pub label: String,
    /// Canonical parameters (the stage's `Params` as JSON).
    pub params: Value,
    /// `(role, node index)` of each input.
    pub inputs: Vec<(String, usize)>,
    /// Content key.
    pub key: String,
}

impl Node {
    /// Path of the node's primary output below `data/experiments/<name>/`.
    pub fn stable_name(&self) -> String {
        (self.stage.stable_name)(&self.variant)
    }
    /// Path of the side output `side` below `data/experiments/<name>/`.
    pub fn side_name(&self, side: &str) -> String {
        (self.stage.side_name)(&self.variant, side)
    }
}

/// The expanded experiment.
#[derive(Debug, Clone, Default)]
pub struct Dag {
    /// Nodes in a topological order (inputs before users).
    pub nodes: Vec<Node>,
    /// For a field sweep, each variant's own nodes (empty otherwise): the
    /// variant's outputs are published below its folder under the names
    /// they would have in an experiment of their own.
    pub views: Vec<View>,
}

/// The nodes of one variant of a field sweep inside the merged DAG.
#[derive(Debug, Clone, Default)]
pub struct View {
    /// Folder below the experiment's folder.
    pub dir: String,
    /// `(node index, the node's variant within its own experiment)`.
    pub nodes: Vec<(usize, String)>,
}

impl Dag {
    /// The work every node asks for ([`Stage::work`]), summed.
    pub fn work(&self) -> Work {
        self.nodes
            .iter()
            .map(|n| (n.stage.work)(&n.params))
            .fold(Work::default(), |a, b| a + b)
    }
    /// Index of the node with this label.
    pub fn by_label(&self, label: &str) -> Option<usize> {
        self.nodes.iter().position(|n| n.label == label)
    }

    /// Indices of `target` and everything it depends on, in order.
    pub fn ancestors(&self, target: usize) -> Vec<usize> {
        let mut keep = vec![false; self.nodes.len()];
        keep[target] = true;
        for i in (0..=target).rev() {
            if keep[i] {
                for &(_, j) in &self.nodes[i].inputs {
                    keep[j] = true;
                }
            }
        }
        (0..self.nodes.len()).filter(|&i| keep[i]).collect()
    }

    /// The DAG restricted to the nodes where `keep` is true, renumbered in
    /// the same order. Every input of a kept node must be kept.
    ///
    /// # Panics
    /// If a kept node reads a dropped one (a programming error).
    pub fn retain(self, keep: &[bool]) -> Dag {
        let mut new_index = vec![usize::MAX; self.nodes.len()];
        let mut nodes = vec![];
        for (i, mut n) in self.nodes.into_iter().enumerate() {
            if !keep[i] {
                continue;
            }
            for (role, j) in n.inputs.iter_mut() {
                assert!(
                    new_index[*j] != usize::MAX,
                    "{} keeps {role} but not its node",
                    n.label
                );
                *j = new_index[*j];
            }
            new_index[i] = nodes.len();
            nodes.push(n);
        }
        let views = self
            .views
            .into_iter()
            .map(|v| View {
                dir: v.dir,
                nodes: v
                    .nodes
                    .into_iter()
                    .filter(|(i, _)| keep[*i])
                    .map(|(i, own)| (new_index[i], own))
                    .collect(),
            })
            .collect();
        Dag { nodes, views }
    }

    /// For each node, the nodes that read it.
    pub fn dependents(&self) -> Vec<Vec<usize>> {
        let mut out = vec![vec![]; self.nodes.len()];
        for (i, n) in self.nodes.iter().enumerate() {
            for &(_, j) in &n.inputs {
                out[j].push(i);
            }
        }
        out
    }

    /// Length of the longest path from each node to a sink (0 for a sink):
    /// the scheduler starts the nodes with the longest tail first.
    pub fn heights(&self) -> Vec<usize> {
        let deps = self.dependents();
        let mut h = vec![0usize; self.nodes.len()];
        for i in (0..self.nodes.len()).rev() {
            h[i] = deps[i].iter().map(|&d| h[d] + 1).max().unwrap_or(0);
        }
        h
    }
}

/// Builds a [`Dag`]: stages add nodes, and find their inputs by
/// `(stage, variant)`.
pub struct DagBuilder {
    nodes: Vec<Node>,
    views: Vec<View>,
    index: HashMap<String, usize>,
    entries: &'static [StageEntry],
    salt: String,
}

impl DagBuilder {
    /// An empty DAG over the dispatch table `entries`.
    pub fn new(entries: &'static [StageEntry]) -> Self {
        Self {
            nodes: vec![],
            views: vec![],
            index: HashMap::new(),
            entries,
            salt: salt(),
        }
    }

    /// Adds a node of stage `S`; `inputs` are `(role, node)` pairs from
    /// [`DagBuilder::find`] or earlier `add`s. Fails past [`NODE_LIMIT`].
    ///
    /// # Panics
    /// If `S` is not in the dispatch table, if the variant repeats, or if a
    /// compute node would read a presentation node: programming errors,
    /// caught by the DAG tests.
    pub fn add<S: Stage>(
        &mut self,
        variant: impl Into<String>,
        params: &S::Params,
        inputs: Vec<(String, usize)>,
    ) -> Result<usize, FieldError> {
        if self.nodes.len() >= NODE_LIMIT {
            return Err(FieldError::new(
                "sweep",
                format!(
                    "the experiment expands past {NODE_LIMIT} nodes (the limit): split the sweep into several experiments"
                ),
            ));
        }
        let stage = self
            .entries
            .iter()
            .find(|e| e.name == S::NAME)
            .unwrap_or_else(|| panic!("stage {} is not in the dispatch table", S::NAME));
        let variant = variant.into();
        let params = serde_json::to_value(params)
            .unwrap_or_else(|e| panic!("params of {} do not serialise: {e}", S::NAME));
        // A node whose parameters name a data file reads the file's node
        // (`experiment::events::DataFile`): its content enters the key
        // once, as that node's key, and the file is read once.
        let mut inputs = inputs;
        for f in data_files(&params) {
            let v = f.variant();
            let Some(i) = self.find("profile", &v) else {
                panic!(
                    "{} names data file {v}, which the profile stage did not add",
                    S::NAME
                );
            };
            let role = format!("data@{v}");
            if !inputs.iter().any(|(r, _)| *r == role) {
                inputs.push((role, i));
            }
        }
        for (role, i) in &inputs {
            let from = self.nodes[*i].stage;
            assert!(
                !(stage.kind == Kind::Compute && from.kind == Kind::Presentation),
                "compute stage {} reads presentation stage {} (role {role})",
                S::NAME,
                from.name
            );
        }
        let input_keys: Vec<(String, String)> = inputs
            .iter()
            .map(|(r, i)| (r.clone(), self.nodes[*i].key.clone()))
            .collect();
        let keyed = match (&params, S::KEY_EXCLUDES) {
            (_, []) => None,
            (serde_json::Value::Object(m), ex) => Some(serde_json::Value::Object(
                m.iter()
                    .filter(|(k, _)| !ex.contains(&k.as_str()))
                    .map(|(k, v)| (k.clone(), v.clone()))
                    .collect(),
            )),
            _ => None,
        };
        let key = NodeKey {
            salt: &self.salt,
            stage: S::NAME,
            version: S::VERSION,
            params: keyed.as_ref().unwrap_or(&params),
            inputs: &input_keys,
        }
        .hash();
        let label = if variant.is_empty() {
            S::NAME.to_string()
        } else {
            format!("{}/{variant}", S::NAME)
        };
        let id = self.nodes.len();
        if self.index.contains_key(&label) {
            // The load-time checks refuse repeated list entries with their
            // positions; this is the net under any list they do not know.
            return Err(FieldError::new(
                "sweep",
                format!(
                    "two nodes would both be {label}: a list the experiment expands over repeats an entry; make each entry of the sweep's lists (and of the sections' own lists) distinct"
                ),
            ));
        }
        self.index.insert(label.clone(), id);
        self.nodes.push(Node {
            stage,
            variant,
            label,
            params,
            inputs,
            key,
        });
        Ok(id)
    }

    /// The node of `stage` with `variant`, if added.
    pub fn find(&self, stage: &str, variant: &str) -> Option<usize> {
        let label = if variant.is_empty() {
            stage.to_string()
        } else {
            format!("{stage}/{variant}")
        };
        self.index.get(&label).copied()
    }

    /// Every node of `stage`, in the order added.
    pub fn all(&self, stage: &str) -> Vec<usize> {
        (0..self.nodes.len())
            .filter(|&i| self.nodes[i].stage.name == stage)
            .collect()
    }

    /// The node of `stage` with `variant`, or a panic naming the missing
    /// wiring (an upstream stage did not expand what a later one expects:
    /// a programming error).
    pub fn get(&self, stage: &str, variant: &str) -> usize {
        self.find(stage, variant)
            .unwrap_or_else(|| panic!("no node {stage}/{variant} to wire"))
    }

    /// Node `i` as added so far (its label, key and stable names).
    pub fn node(&self, i: usize) -> &Node {
        &self.nodes[i]
    }

    /// The variant of node `i`.
    pub fn variant(&self, i: usize) -> &str {
        &self.nodes[i].variant
    }

    /// Keeps the nodes where `keep` is true, renumbered in order
    /// ([`Dag::retain`]); later stages then find only what is kept.
    pub fn retain(&mut self, keep: &[bool]) {
        let dag = Dag {
            nodes: std::mem::take(&mut self.nodes),
            views: std::mem::take(&mut self.views),
        }
        .retain(keep);
        self.views = dag.views;
        self.nodes = dag.nodes;
        self.index = self
            .nodes
            .iter()
            .enumerate()
            .map(|(i, n)| (n.label.clone(), i))
            .collect();
    }

    /// The nodes added so far.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// The finished DAG.
    pub fn finish(self) -> Dag {
        Dag {
            nodes: self.nodes,
            views: self.views,
        }
    }

    /// Merges `dag` (one variant of a field sweep, built on its own) into
    /// this builder: a node whose key is already here is shared, any other
    /// is added with its variant prefixed by `dir` when `own` is false
    /// (a node only some variants have), keeping labels unique. Records
    /// the variant's [`View`] and returns, per node of `dag`, its index here.
    pub fn absorb(&mut self, dag: Dag, dir: &str, shared: &dyn Fn(&str) -> bool) -> Vec<usize> {
        let mut by_key: HashMap<String, usize> = self
            .nodes
            .iter()
            .enumerate()
            .map(|(i, n)| (n.key.clone(), i))
            .collect();
        let mut map = Vec::with_capacity(dag.nodes.len());
        let mut view = View {
            dir: dir.to_string(),
            nodes: vec![],
        };
        for n in dag.nodes {
            let own = n.variant.clone();
            let id = match by_key.get(&n.key) {
                Some(&i) => i,
                None => {
                    let variant = if shared(&n.key) {
                        n.variant
                    } else if n.variant.is_empty() {
                        dir.to_string()
                    } else {
                        format!("{dir}/{}", n.variant)
                    };
                    let label = if variant.is_empty() {
                        n.stage.name.to_string()
                    } else {
                        format!("{}/{variant}", n.stage.name)
                    };
                    let inputs = n.inputs.iter().map(|(r, j)| (r.clone(), map[*j])).collect();
                    let id = self.nodes.len();
                    let previous = self.index.insert(label.clone(), id);
                    assert!(previous.is_none(), "node {label} added twice");
                    by_key.insert(n.key.clone(), id);
                    self.nodes.push(Node {
                        stage: n.stage,
                        variant,
                        label,
                        params: n.params,
                        inputs,
                        key: n.key,
                    });
                    id
                }
            };
            map.push(id);
            view.nodes.push((id, own));
        }
        self.views.push(view);
        map
    }
}

/// Every `data_file` object in a parameter tree, in tree order.
fn data_files(v: &serde_json::Value) -> Vec<crate::experiment::events::DataFile> {
    let mut out = vec![];
    let mut stack = vec![v];
    while let Some(v) = stack.pop() {
        match v {
            serde_json::Value::Object(m) => {
                if let Some(f) = m
                    .get("data_file")
                    .and_then(|f| serde_json::from_value(f.clone()).ok())
                    && !out.contains(&f)
                {
                    out.push(f);
                }
                stack.extend(m.values().rev());
            }
            serde_json::Value::Array(a) => stack.extend(a.iter().rev()),
            _ => {}
        }
    }
    out
}
