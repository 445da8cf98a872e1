//! `warnings`: the experiment's plausibility warnings
//! ([`crate::experiment::warnings`]) as a table, so that they are stored
//! with the results they qualify: the reports (`tables.md`,
//! `controllers.md`, `report.html`) read it and print each warning next to
//! the tables of its scope, with the file's reason where `acknowledge:`
//! expects it. One node per experiment (per variant of a field sweep),
//! expanded after the compute stages, so that a check runs only on what
//! the DAG uses; a table with no rows says there was none.

use crate::dag::{DagBuilder, Stage};
use crate::experiment::warnings::{DESIGN_BOX_STAGES, THRESHOLD_STAGES, Uses};
use crate::experiment::{Experiment, Scope, Warning};
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress};
use crate::table::Table;
use serde::{Deserialize, Serialize};

/// The stage.
pub struct Warnings;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// The warnings, in the order the checks ran.
    pub warnings: Vec<Warning>,
}

/// Output columns.
pub const COLUMNS: [(&str, &str); 5] = [
    ("field", "dotted path of the field warned about"),
    ("message", "what is implausible, with the values"),
    (
        "scope",
        "tables it qualifies, comma-separated: all, designs, thresholds, runs",
    ),
    (
        "acknowledged",
        "true where the file's `acknowledge:` expects it",
    ),
    ("reason", "the file's reason (empty where not acknowledged)"),
];

/// What the DAG built so far uses (the compute stages, after `targets`).
pub fn warnings_of(exp: &Experiment, dag: &DagBuilder) -> Vec<Warning> {
    let roads: Vec<String> = dag
        .all("road")
        .into_iter()
        .map(|i| dag.variant(i).to_string())
        .collect();
    let course = |c: &str| {
        let prefix = format!("{c}_s");
        roads.iter().any(|v| v.starts_with(&prefix))
    };
    exp.warnings(&Uses {
        design_box: DESIGN_BOX_STAGES.iter().any(|s| !dag.all(s).is_empty()),
        thresholds: THRESHOLD_STAGES.iter().any(|s| !dag.all(s).is_empty()),
        course: &course,
        seeds: !roads.is_empty(),
    })
}

impl Stage for Warnings {
    const NAME: &'static str = "warnings";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Presentation;
    const ABOUT: &'static str =
        "the experiment's plausibility warnings, acknowledged or not, with the tables they qualify";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let p = Params {
            warnings: warnings_of(exp, dag),
        };
        dag.add::<Warnings>("", &p, vec![])?;
        Ok(())
    }

    fn run(p: Params, _inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let w = &p.warnings;
        let t = Table::builder()
            .with_str("field", w.iter().map(|x| x.field.clone()))
            .with_str("message", w.iter().map(|x| x.message.clone()))
            .with_str(
                "scope",
                w.iter().map(|x| {
                    x.scope
                        .iter()
                        .map(|s| s.name())
                        .collect::<Vec<_>>()
                        .join(",")
                }),
            )
            .with_bool(
                "acknowledged",
                w.iter().map(|x| x.acknowledged.is_some()).collect(),
            )
            .with_str(
                "reason",
                w.iter().map(|x| x.acknowledged.clone().unwrap_or_default()),
            )
            .build()?;
        Ok(Output::table(t))
    }
}

/// The warnings of a `warnings` table.
pub fn read(t: &Table) -> Result<Vec<Warning>, NodeError> {
    let (f, m, s, a, r) = (
        t.strs("field")?,
        t.strs("message")?,
        t.strs("scope")?,
        t.bools("acknowledged")?,
        t.strs("reason")?,
    );
    let scope = |text: &str| -> Vec<Scope> {
        text.split(',')
            .filter_map(|n| {
                [Scope::All, Scope::Designs, Scope::Thresholds, Scope::Runs]
                    .into_iter()
                    .find(|s| s.name() == n)
            })
            .collect()
    };
    Ok((0..t.num_rows())
        .map(|i| Warning {
            field: f[i].clone(),
            message: m[i].clone(),
            scope: scope(&s[i]),
            acknowledged: a[i].then(|| r[i].clone()),
        })
        .collect())
}

/// The warnings of the optional input `warnings` that qualify the tables
/// of any of `scopes`, as Markdown block quotes, to print next to those
/// tables (empty when there are none). Warnings of scope `All` are left to
/// [`header`], once at the top.
pub fn notes(inputs: &Inputs, scopes: &[Scope]) -> Result<String, NodeError> {
    let Ok(t) = inputs.one(Warnings::NAME) else {
        return Ok(String::new());
    };
    let mut s = String::new();
    for w in read(t)?
        .iter()
        .filter(|w| !w.scope.contains(&Scope::All) && w.scope.iter().any(|x| scopes.contains(x)))
    {
        s.push_str(&note(w));
    }
    Ok(s)
}

/// The top of a report: the warnings that qualify every table, and a
/// line saying where the others are printed (empty without warnings).
pub fn header(inputs: &Inputs) -> Result<String, NodeError> {
    let Ok(t) = inputs.one(Warnings::NAME) else {
        return Ok(String::new());
    };
    let all = read(t)?;
    if all.is_empty() {
        return Ok(String::new());
    }
    let acknowledged = all.iter().filter(|w| w.acknowledged.is_some()).count();
    let mut s = format!(
        "*Warnings:* {} about this experiment's input, {acknowledged} of them acknowledged in the file with a reason (all in `warnings.parquet`); each is printed above the tables it qualifies.\n\n",
        all.len()
    );
    let everywhere: Vec<&Warning> = all
        .iter()
        .filter(|w| w.scope.contains(&Scope::All))
        .collect();
    for w in &everywhere {
        s.push_str(&note(w));
    }
    Ok(s)
}

/// One warning as a Markdown block quote of its own (a blank line after
/// it, so that two do not merge into one paragraph).
pub fn note(w: &Warning) -> String {
    match &w.acknowledged {
        Some(why) => format!(
            "> *Warning, acknowledged:* `{}`: {}. *Why it is intended:* {why}\n\n",
            w.field, w.message
        ),
        None => format!("> *Warning:* `{}`: {}.\n\n", w.field, w.message),
    }
}

/// Wires the `warnings` node (when the DAG has one) as an input named
/// `warnings`.
pub fn input(dag: &DagBuilder) -> Option<(String, usize)> {
    dag.find(Warnings::NAME, "")
        .map(|i| (Warnings::NAME.to_string(), i))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stage::Kind;
    use serde_yaml_ng::Value as Yaml;
    use std::path::Path;

    /// The compute nodes' keys of the experiment `text` at `path`.
    fn compute_keys(text: &str, path: &Path) -> Option<Vec<String>> {
        let exp = Experiment::parse(text, path).ok()?;
        let dag = crate::nodes::build(&exp).ok()?;
        let mut k: Vec<String> = dag
            .nodes
            .iter()
            .filter(|n| n.stage.kind == Kind::Compute)
            .map(|n| n.key.clone())
            .collect();
        k.sort();
        Some(k)
    }

    /// `text` with `section.field` set to `value`.
    fn with(text: &str, section: &str, field: &str, value: Yaml) -> String {
        let mut doc: Yaml = serde_yaml_ng::from_str(text).unwrap();
        let m = doc.as_mapping_mut().unwrap();
        let key = Yaml::String(section.into());
        if !m.contains_key(&key) {
            m.insert(key.clone(), Yaml::Mapping(Default::default()));
        }
        m.get_mut(&key)
            .and_then(Yaml::as_mapping_mut)
            .unwrap()
            .insert(Yaml::String(field.into()), value);
        serde_yaml_ng::to_string(&doc).unwrap()
    }

    /// What [`Uses`] says is used is what the DAG reads, on every shipped
    /// experiment: moving the design box moves a compute node's key
    /// exactly when a stage of [`DESIGN_BOX_STAGES`] is in the DAG, and
    /// moving the thresholds' speed exactly when a stage of
    /// [`THRESHOLD_STAGES`] is (whose checks run where the thresholds are
    /// derived, not given).
    /// (So a check skipped as unused is about a field no result depends
    /// on.)
    #[test]
    fn checks_skipped_as_unused_are_about_fields_no_node_reads() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments");
        let mut files: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
            .collect();
        files.sort();
        assert!(files.len() >= 18, "{}", files.len());
        let (mut boxes, mut thresholds) = ([0, 0], [0, 0]);
        for f in &files {
            let text = std::fs::read_to_string(f).unwrap();
            let exp = Experiment::parse(&text, f).unwrap();
            let dag = crate::nodes::build(&exp).unwrap();
            let has = |s: &str| dag.nodes.iter().any(|n| n.stage.name == s);
            let base = compute_keys(&text, f).unwrap();
            let b = exp.design_space.ks_n_per_m;
            let moved_box = with(
                &text,
                "design_space",
                "ks_n_per_m",
                serde_yaml_ng::to_value([b[0] * 1.01, b[1] * 0.99]).unwrap(),
            );
            let uses_box = DESIGN_BOX_STAGES.iter().any(|s| has(s));
            if exp.variants.is_empty() {
                let moved = compute_keys(&moved_box, f).unwrap();
                assert_eq!(moved != base, uses_box, "{}: design box", f.display());
                boxes[usize::from(uses_box)] += 1;
            }
            let speed = exp.thresholds.speed_kmh;
            let moved_speed = with(
                &text,
                "thresholds",
                "speed_kmh",
                serde_yaml_ng::to_value(speed * 0.9).unwrap(),
            );
            let moved = compute_keys(&moved_speed, f).unwrap();
            let uses_thresholds = THRESHOLD_STAGES.iter().any(|s| has(s));
            assert_eq!(
                moved != base,
                uses_thresholds,
                "{}: thresholds",
                f.display()
            );
            thresholds[usize::from(uses_thresholds)] += 1;
        }
        // Both answers occur among the shipped experiments.
        assert!(boxes[0] > 0 && boxes[1] > 0, "{boxes:?}");
        assert!(thresholds[0] > 0 && thresholds[1] > 0, "{thresholds:?}");
    }

    /// The table holds every warning and reads back to the same values.
    #[test]
    fn warnings_round_trip_through_their_table() {
        let w = vec![
            Warning {
                field: "sweep.seed".into(),
                message: "2 road seed(s)".into(),
                scope: vec![Scope::Runs],
                acknowledged: Some("a smoke test".into()),
            },
            Warning {
                field: "thresholds.speed_kmh".into(),
                message: "derived at 100 km/h".into(),
                scope: vec![Scope::Thresholds, Scope::Runs],
                acknowledged: None,
            },
        ];
        let out = Warnings::run(
            Params {
                warnings: w.clone(),
            },
            &Inputs::new(&[]),
            &|_, _| {},
        )
        .unwrap();
        let back = read(&out.table).unwrap();
        assert_eq!(back, w);
        assert!(back[1].qualifies(Scope::Thresholds) && !back[1].qualifies(Scope::Designs));
        assert!(note(&back[0]).contains("*Why it is intended:* a smoke test"));
    }
}
