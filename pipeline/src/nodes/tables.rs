//! `tables`: Tables 4-4..4-30 — Monte Carlo aggregation of every
//! `evaluate` run into mean, 95 % interval and seed count per (course,
//! mass, part, suspension, metric), with the paired per-seed improvement
//! and its interval ([`crate::montecarlo::aggregate`], a polars group-by),
//! and the thesis' published values in labelled columns where the vehicle,
//! the design space and the course are the thesis' own (the course matched
//! by its segments, not its name). The primary table holds the thesis' three
//! metrics; `all_metrics.parquet` beside it holds every metric.

use super::common::SegmentP;
use super::evaluate;
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::published;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress, Side, tagged};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The stage.
pub struct Tables;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Segments of every swept course (for the published join).
    pub courses: BTreeMap<String, Vec<SegmentP>>,
    /// Masses \[kg\].
    pub masses: Vec<f64>,
    /// Whether the thesis' published values compare at all: the vehicle,
    /// the design space and the band are the thesis' own
    /// ([`Experiment::thesis_mismatch`]); the courses are then matched by
    /// their segments. Written only when false, so the keys of the thesis
    /// experiments do not move.
    #[serde(default = "yes", skip_serializing_if = "is_yes")]
    pub published: bool,
}

fn yes() -> bool {
    true
}

fn is_yes(b: &bool) -> bool {
    *b
}

/// Output columns and units (`mean`, `ci95_*`, `published` in the unit of
/// the metric, given in `unit`; improvements in percent).
pub const COLUMNS: [(&str, &str); 16] = [
    ("course", "name"),
    ("mass_kg", "kg"),
    ("part", "segment_<i> or whole"),
    ("suspension", "passive or semi_active"),
    ("metric", "name"),
    ("mean", "unit"),
    ("ci95_low", "unit (null: fewer than 3 seeds)"),
    ("ci95_high", "unit (null: fewer than 3 seeds)"),
    ("n_seeds", "count"),
    ("improvement_pct", "%"),
    ("improvement_ci95_low", "% (null: fewer than 3 seeds)"),
    ("improvement_ci95_high", "% (null: fewer than 3 seeds)"),
    ("published", "unit (thesis value)"),
    ("published_improvement_pct", "% (thesis value)"),
    (
        "published_implied_improvement_pct",
        "% (computed here from the published passive and semi-active values)",
    ),
    ("unit", "unit of the metric"),
];

/// Every evaluate node of the experiment as `(evaluate@variant, node)`.
pub fn evaluate_inputs(dag: &DagBuilder) -> Vec<(String, usize)> {
    dag.all(evaluate::Evaluate::NAME)
        .into_iter()
        .map(|i| (tagged("evaluate", dag.variant(i)), i))
        .collect()
}

/// The per-seed rows of every evaluate input, concatenated in wiring order.
pub fn concatenated(inputs: &Inputs) -> Result<Table, NodeError> {
    let mut all = Table::new();
    for (_, t) in inputs.all("evaluate") {
        all.append(t)?;
    }
    Ok(all)
}

impl Stage for Tables {
    const NAME: &'static str = "tables";
    // 2: the primary table holds the thesis' three metrics only. 3: intervals
    // null below three seeds; the improvement the published values imply.
    const VERSION: u32 = 3;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str = "Tables 4-4..4-30 with Monte Carlo intervals";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    const SIDE_TABLES: &'static [crate::dag::SideTable] = &[crate::dag::SideTable {
        side: "all_metrics.parquet",
        about: "every metric of the runs with its Monte Carlo interval, not only the published tables'",
        columns: &COLUMNS,
    }];
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let p = Params {
            courses: exp
                .sweep
                .course
                .iter()
                .map(|c| (c.clone(), super::common::segments_of(exp, c)))
                .collect(),
            masses: exp.sweep.mass_kg.clone(),
            published: exp.thesis_mismatch().is_none(),
        };
        let inputs = evaluate_inputs(dag);
        dag.add::<Tables>("", &p, inputs)?;
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let all = concatenated(inputs)?;
        let courses = p
            .courses
            .iter()
            .filter(|_| p.published)
            .map(|(k, v)| {
                (
                    k.clone(),
                    v.iter()
                        .map(|s| (s.s0, s.speed_kmh, s.duration_s))
                        .collect(),
                )
            })
            .collect();
        let every = crate::montecarlo::aggregate(&all, &courses)?;
        let table = crate::montecarlo::only_metrics(&every, &published::TABLES_4_METRICS)?;
        Ok(Output::table(table).with("all_metrics.parquet", Side::Table(every)))
    }

    fn stable_name(_variant: &str) -> String {
        "tables_4.parquet".into()
    }
    fn side_name(_variant: &str, side: &str) -> String {
        match side {
            "all_metrics.parquet" => "tables_4_all_metrics.parquet".into(),
            other => format!("tables_4.{other}"),
        }
    }
}
