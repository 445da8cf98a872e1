//! `mdof_lookup`: the half car's lookup-table runs aggregated over the road
//! seeds, each classification against the passive car on the same roads.
//! The aggregation is the controllers comparison's (`nodes::controllers`):
//! per (controller, course, part, metric) the mean over seeds with its 95 %
//! Student-t interval, the minimum and maximum over the seeds, and the paired improvement `100 (b_i − x_i)/b_i`
//! over the seeds (`b_i` the passive car on road `i`) with its own
//! interval; counts and shares that the passive car does not have
//! (switches, disagreement) get a mean and interval but no improvement.
//! One node per experiment, `model` = `half_car`.

use super::controllers::{COLUMNS as SUMMARY_COLUMNS, Params as Summary, summarise};
use super::mdof_lookup_run::{modes, variant};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress};
use crate::table::{Column, ColumnData, Table};
use serde::{Deserialize, Serialize};

/// The stage.
pub struct MdofLookup;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// The classifications, passive first.
    pub controllers: Vec<String>,
}

impl Stage for MdofLookup {
    const NAME: &'static str = "mdof_lookup";
    // 2: `min` and `max` over the seeds (the controllers summary's columns).
    const VERSION: u32 = 2;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str = "half-car lookup table, once and per axle, against the passive car: means, intervals, paired improvements";
    const COLUMNS: &'static [(&'static str, &'static str)] = &SUMMARY_COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let ms = modes(exp);
        if ms.is_empty() {
            return Ok(());
        }
        let mut inputs = vec![];
        for &m in &ms {
            for c in &exp.sweep.course {
                for s in exp.sweep.seed.values() {
                    let v = variant(m, c, s);
                    inputs.push((
                        format!("run@{}@{c}_s{s}", m.name()),
                        dag.get("mdof_lookup_run", &v),
                    ));
                }
            }
        }
        let p = Params {
            controllers: ms.iter().map(|m| m.name().to_string()).collect(),
        };
        dag.add::<MdofLookup>("", &p, inputs)?;
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let s = Summary {
            entries: p
                .controllers
                .iter()
                .map(|c| {
                    let law = if c == "passive" {
                        c.clone()
                    } else {
                        format!("lookup_{c}")
                    };
                    (c.clone(), law)
                })
                .collect(),
            baseline: p.controllers.first().cloned().unwrap_or_default(),
        };
        let t = summarise(&s, inputs)?;
        let cols = t
            .into_columns()
            .into_iter()
            .map(|c| {
                if c.name == "model" {
                    Column::new("model", ColumnData::Str(vec!["half_car".into(); c.len()]))
                } else {
                    c
                }
            })
            .collect();
        Ok(Output::table(Table::from_columns(cols)?))
    }
}
