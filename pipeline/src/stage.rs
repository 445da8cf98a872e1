//! The values a stage works with: its input tables by role ([`Inputs`]),
//! its output ([`Output`], [`Side`]), its errors ([`NodeError`],
//! [`FieldError`]) and its kind ([`Kind`]). The trait itself,
//! [`crate::dag::Stage`], lives with the DAG it expands into.
//!
//! A stage is one module under `crate::nodes` implementing
//! [`crate::dag::Stage`]:
//!
//! * `NAME` and `VERSION` (bump the version when the stage's code changes
//!   its output; the golden test of per-stage output digests enforces it);
//! * a typed `Params` struct (serde): exactly what the stage reads. Its
//!   canonical JSON *is* what the node key hashes, and the same struct is
//!   deserialised again when the node runs, so a parameter cannot be read
//!   under a name it was not written under;
//! * `expand`: adds the stage's nodes to the DAG from the experiment,
//!   looking its upstream nodes up by `(stage, variant)` and naming each
//!   input by a role; it validates everything the stage will check, so a
//!   bad value is refused at load time and never after upstream work;
//! * `run`: the computation, from its params and its input tables, looked
//!   up by role ([`Inputs`]); it returns its primary table and named side
//!   outputs ([`Output`]), and does no I/O;
//! * the names its outputs are published under in the experiment folder.
//!
//! The engine (`dag`, `exec`) knows stages only through the dispatch table
//! `crate::nodes::STAGES` of [`crate::dag::StageEntry`] values built by
//! [`crate::dag::entry`].
//!
//! A stage is either [`Kind::Compute`] (results) or [`Kind::Presentation`]
//! (figures, recordings, reports): **presentation never feeds a result** —
//! the DAG builder refuses an edge from a presentation node into a compute
//! node, so a plotting change can never move a number.

use crate::recording::{Recording, WriteOptions};
use crate::table::{Table, TableError};

/// Compute or presentation (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Produces results other stages may read.
    Compute,
    /// Produces figures, recordings or reports; nothing reads its output
    /// but other presentation stages.
    Presentation,
}

/// Progress callback of a running node: fraction done in [0, 1] and a
/// short message.
pub type Progress<'a> = &'a (dyn Fn(f64, &str) + Sync);

/// Errors of a stage run.
#[derive(Debug, thiserror::Error)]
pub enum NodeError {
    /// The node's parameters do not deserialise into the stage's `Params`
    /// (a lake or manifest written by another version).
    #[error("bad parameters for stage {stage}: {message}")]
    Params {
        /// Stage name.
        stage: &'static str,
        /// serde's message.
        message: String,
    },
    /// A domain value is out of range.
    #[error(transparent)]
    Model(#[from] stages::ModelError),
    /// An input table lacks what the stage needs.
    #[error("input table: {0}")]
    Table(#[from] TableError),
    /// An input role the stage asked for is not wired.
    #[error("missing input {0}")]
    MissingInput(String),
    /// Something else the stage cannot do.
    #[error("{0}")]
    Other(String),
}

/// A field of the experiment file that a stage refuses at expansion, with
/// its dotted path (e.g. `controller.count_rule`) and the message.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldError {
    /// Dotted path in the experiment document.
    pub field: String,
    /// What is wrong and how to fix it.
    pub message: String,
}

impl FieldError {
    /// A field error.
    pub fn new(field: impl Into<String>, message: impl std::fmt::Display) -> Self {
        Self {
            field: field.into(),
            message: message.to_string(),
        }
    }
}

/// A side output of a node, stored beside its primary Parquet as
/// `<key>.<name>` (the name carries the extension).
#[derive(Debug)]
pub enum Side {
    /// A Parquet table (`name` ends in `.parquet`).
    Table(Table),
    /// A text file (Markdown, HTML, SVG).
    Text(String),
    /// A binary file (PNG).
    Bytes(Vec<u8>),
    /// A rerun recording (`name` ends in `.rrd`).
    Recording(Recording, WriteOptions),
}

/// What a node produces: its primary table (its presence in the lake marks
/// the node complete) and named side outputs.
#[derive(Debug, Default)]
pub struct Output {
    /// The node's table.
    pub table: Table,
    /// `(name, content)` of each side output.
    pub sides: Vec<(String, Side)>,
}

impl Output {
    /// An output with only a primary table.
    pub fn table(table: Table) -> Self {
        Self {
            table,
            sides: vec![],
        }
    }
    /// Adds a side output.
    pub fn with(mut self, name: impl Into<String>, side: Side) -> Self {
        self.sides.push((name.into(), side));
        self
    }
}

/// A side output of an input node, for a stage that declares it reads
/// such files (`Stage::SIDE_INPUTS`).
#[derive(Debug, Clone)]
pub struct InputSide {
    /// Role of the input it belongs to (`record@504.5kg_course1_s0`).
    pub role: String,
    /// Its name as the input node wrote it (`timehistory.svg`).
    pub name: String,
    /// Its content.
    pub bytes: Vec<u8>,
}

/// The input tables of a running node, by role. A role is a name
/// (`selection`) optionally tagged with the variant it stands for
/// (`pareto@504.5kg`); tagged inputs are looked up by their tag, never by
/// position. Side outputs of the inputs are there only for a stage that
/// asks for them.
pub struct Inputs<'a> {
    items: Vec<(&'a str, &'a Table)>,
    sides: &'a [InputSide],
}

impl<'a> Inputs<'a> {
    /// Wraps `(role, table)` pairs.
    pub fn new(items: &'a [(String, Table)]) -> Self {
        Self {
            items: items.iter().map(|(r, t)| (r.as_str(), t)).collect(),
            sides: &[],
        }
    }
    /// Wraps `(role, table)` pairs of tables shared with the engine's
    /// input cache, and the side outputs read with them.
    pub fn shared(items: &'a [(String, std::sync::Arc<Table>)], sides: &'a [InputSide]) -> Self {
        Self {
            items: items.iter().map(|(r, t)| (r.as_str(), &**t)).collect(),
            sides,
        }
    }
    /// Wraps `(role, table)` pairs and the side outputs read with them.
    pub fn with_sides(items: &'a [(String, Table)], sides: &'a [InputSide]) -> Self {
        Self {
            items: items.iter().map(|(r, t)| (r.as_str(), t)).collect(),
            sides,
        }
    }
    /// The side outputs of the input `role` (a full role, tag included),
    /// as `(name, content)` in name order.
    pub fn sides(&self, role: &str) -> Vec<(&'a str, &'a [u8])> {
        self.sides
            .iter()
            .filter(|s| s.role == role)
            .map(|s| (s.name.as_str(), s.bytes.as_slice()))
            .collect()
    }
    /// The side output `name` of the input `role`.
    pub fn side(&self, role: &str, name: &str) -> Result<&'a [u8], NodeError> {
        self.sides
            .iter()
            .find(|s| s.role == role && s.name == name)
            .map(|s| s.bytes.as_slice())
            .ok_or_else(|| NodeError::MissingInput(format!("{role} (side output {name})")))
    }
    /// The roles of every input, in wiring order.
    pub fn roles(&self) -> Vec<&'a str> {
        self.items.iter().map(|(r, _)| *r).collect()
    }
    /// The input of `role` (untagged).
    pub fn one(&self, role: &str) -> Result<&'a Table, NodeError> {
        self.items
            .iter()
            .find(|(r, _)| *r == role)
            .map(|(_, t)| *t)
            .ok_or_else(|| NodeError::MissingInput(role.to_string()))
    }
    /// The input of `role` tagged `tag` (`role@tag`).
    pub fn tagged(&self, role: &str, tag: &str) -> Result<&'a Table, NodeError> {
        let want = tagged(role, tag);
        self.one(&want)
    }
    /// Every input of `role`, with its tag, in wiring order.
    pub fn all(&self, role: &str) -> Vec<(&'a str, &'a Table)> {
        self.items
            .iter()
            .filter_map(|(r, t)| {
                r.split_once('@')
                    .filter(|(base, _)| *base == role)
                    .map(|(_, tag)| (tag, *t))
            })
            .collect()
    }
}

/// The role name `role@tag`.
pub fn tagged(role: &str, tag: &str) -> String {
    format!("{role}@{tag}")
}
