//! `variants`: for an experiment with a field sweep (`sweep.fields`,
//! `crate::experiment::variants`), one node per single-node compute stage
//! (`tables`, `selection`, `controllers`, …) that stacks that stage's table
//! of every variant, with the variant's name, its label and one column per
//! swept field prepended. It is published under the stage's own name
//! (`tables_4.parquet` beside the variant folders), so a study is analysed as
//! one table: `df.group_by("design_space.cs_ns_per_m")`.
//!
//! A swept value that is a number becomes a `f64` column; any other value
//! (a range, a name) its compact JSON text. The nodes are added by the
//! study builder ([`crate::nodes::build`]), not by `expand`: a single
//! experiment has none.

use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress};
use crate::table::{Column, ColumnData, Table};
use serde::{Deserialize, Serialize};

/// The stage.
pub struct Variants;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// The stage whose tables are stacked.
    pub stage: String,
    /// Swept field paths, in column order.
    pub fields: Vec<String>,
    /// Per variant, in input order: folder name, label, one value per field.
    pub rows: Vec<(String, String, Vec<serde_json::Value>)>,
}

/// Output columns (then the stacked stage's own).
pub const COLUMNS: [(&str, &str); 3] = [
    ("variant", "name (folder of the variant)"),
    ("variant_label", "the swept values, as `leaf=value, …`"),
    (
        "<field path>",
        "one column per swept field, in the field's unit",
    ),
];

impl Stage for Variants {
    const NAME: &'static str = "variants";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str =
        "a field sweep's per-variant tables of one stage, stacked with the swept values as columns";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(_exp: &Experiment, _dag: &mut DagBuilder) -> Result<(), FieldError> {
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        // A field is a number column when every variant's value is one.
        let numeric: Vec<bool> = (0..p.fields.len())
            .map(|j| p.rows.iter().all(|(_, _, vs)| vs[j].is_number()))
            .collect();
        let mut all = Table::new();
        for (dir, label, values) in &p.rows {
            let t = inputs.tagged("variant", dir)?;
            let n = t.num_rows();
            let mut cols = vec![
                Column::new("variant", ColumnData::Str(vec![dir.clone(); n])),
                Column::new("variant_label", ColumnData::Str(vec![label.clone(); n])),
            ];
            for ((f, v), &numeric) in p.fields.iter().zip(values).zip(&numeric) {
                let data = if numeric {
                    ColumnData::F64(vec![v.as_f64().unwrap_or(f64::NAN); n])
                } else {
                    let text = match v {
                        serde_json::Value::String(s) => s.clone(),
                        other => other.to_string(),
                    };
                    ColumnData::Str(vec![text; n])
                };
                cols.push(Column::new(f.clone(), data));
            }
            for c in t.columns() {
                if cols.iter().any(|x| x.name == c.name) {
                    return Err(NodeError::Other(format!(
                        "{} has a column {:?}, the name of a swept field",
                        p.stage, c.name
                    )));
                }
                cols.push(c.clone());
            }
            all.append(&Table::from_columns(cols)?)?;
        }
        Ok(Output::table(all))
    }

    /// The stacked stage's own stable name (`tables_4.parquet` for
    /// `tables`), at the top of the study's folder.
    fn stable_name(variant: &str) -> String {
        crate::nodes::stage(variant)
            .map(|s| (s.stable_name)(""))
            .unwrap_or_else(|| format!("{variant}.parquet"))
    }

    fn side_name(variant: &str, side: &str) -> String {
        format!("{variant}.{side}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_stack_with_their_swept_values() {
        let a = Table::builder()
            .with_str("metric", ["x", "y"])
            .with_f64("mean", vec![1.0, 2.0])
            .build()
            .unwrap();
        let b = Table::builder()
            .with_str("metric", ["x"])
            .with_f64("mean", vec![3.0])
            .build()
            .unwrap();
        let items = vec![("variant@v1".to_string(), a), ("variant@v2".to_string(), b)];
        let p = Params {
            stage: "tables".into(),
            fields: vec!["vehicle.k".into(), "design_space.cs".into()],
            rows: vec![
                (
                    "v1".into(),
                    "k=1".into(),
                    vec![1.into(), serde_json::json!([1, 2])],
                ),
                (
                    "v2".into(),
                    "k=2".into(),
                    vec![2.5.into(), serde_json::json!([3, 4])],
                ),
            ],
        };
        let out = Variants::run(p, &Inputs::new(&items), &|_, _| {})
            .unwrap()
            .table;
        assert_eq!(out.num_rows(), 3);
        assert_eq!(out.f64s("vehicle.k").unwrap(), [1.0, 1.0, 2.5]);
        assert_eq!(out.strs("design_space.cs").unwrap()[2], "[3,4]");
        assert_eq!(out.strs("variant").unwrap(), ["v1", "v1", "v2"]);
        assert_eq!(out.f64s("mean").unwrap(), [1.0, 2.0, 3.0]);
    }
}
