//! `mdof_lookup`: the half car's lookup-table runs aggregated over the road
//! seeds, each classification against the passive car on the same roads.
//! The aggregation is the controllers comparison's (`nodes::controllers`):
//! per (controller, course, part, metric) the mean over seeds with its 95 %
//! Student-t interval, the minimum and maximum over the seeds, and the paired improvement `100 (b_i − x_i)/b_i`
//! over the seeds (`b_i` the passive car on road `i`) with its own
//! interval; counts and shares that the passive car does not have
//! (switches, disagreement) get a mean and interval but no improvement.
//! One node per experiment, `model` = `half_car`. With both rear laws
//! (`rear_lqr`, `preview`) the preview is also paired with its no-preview
//! twin on the same roads: rows with controller `preview_vs_rear_lqr`
//! (baseline and improvement against `rear_lqr`).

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

/// The `law` column value of controller `c`.
fn law_of(c: &str) -> String {
    match c {
        "passive" => c.to_string(),
        "rear_lqr" | "preview" => format!("lookup_once_{c}"),
        _ => format!("lookup_{c}"),
    }
}

/// The `preview` rows of `pair` (paired against `rear_lqr`), renamed
/// `preview_vs_rear_lqr`.
fn preview_rows(pair: &Table) -> Result<Table, NodeError> {
    let keep: Vec<usize> = {
        let c = pair.strs("controller")?;
        (0..pair.num_rows())
            .filter(|&i| c[i] == "preview")
            .collect()
    };
    let cols = pair
        .columns()
        .iter()
        .map(|c| {
            let data = match &c.data {
                ColumnData::Str(_) if c.name == "controller" => {
                    ColumnData::Str(vec!["preview_vs_rear_lqr".into(); keep.len()])
                }
                ColumnData::Str(v) => ColumnData::Str(keep.iter().map(|&i| v[i].clone()).collect()),
                ColumnData::F64(v) => ColumnData::F64(keep.iter().map(|&i| v[i]).collect()),
                ColumnData::OptF64(v) => ColumnData::OptF64(keep.iter().map(|&i| v[i]).collect()),
                ColumnData::I64(v) => ColumnData::I64(keep.iter().map(|&i| v[i]).collect()),
                ColumnData::Bool(v) => ColumnData::Bool(keep.iter().map(|&i| v[i]).collect()),
            };
            Column::new(c.name.clone(), data)
        })
        .collect();
    Ok(Table::from_columns(cols)?)
}

impl Stage for MdofLookup {
    const NAME: &'static str = "mdof_lookup";
    // 2: `min` and `max` over the seeds (the controllers summary's columns).
    const VERSION: u32 = 2;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str = "half-car lookup table, once and per axle, and the rear laws (rear_lqr, preview), against the passive car, and preview against rear_lqr: means, intervals, paired improvements";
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
                .map(|c| (c.clone(), law_of(c)))
                .collect(),
            baseline: p.controllers.first().cloned().unwrap_or_default(),
        };
        let mut t = summarise(&s, inputs)?;
        let has = |c: &str| p.controllers.iter().any(|x| x == c);
        if has("rear_lqr") && has("preview") {
            let twin = Summary {
                entries: vec![
                    ("rear_lqr".into(), law_of("rear_lqr")),
                    ("preview".into(), law_of("preview")),
                ],
                baseline: "rear_lqr".into(),
            };
            let pair = summarise(&twin, inputs)?;
            t.append(&preview_rows(&pair)?)?;
        }
        // The half car's runs are of the whole car (their metrics name the
        // axle): the summary's corner column says nothing here.
        let cols = t
            .into_columns()
            .into_iter()
            .filter(|c| c.name != "corner")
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
