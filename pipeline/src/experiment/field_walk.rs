//! The generated bad-input test: every numeric field and every list of a
//! set of shipped experiments that together write every section (the
//! thesis, controllers, events, half car, pneumatic spring, road
//! estimation, robust design, a field sweep), each changed in one way at
//! a time — a duplicate list entry, NaN, ±infinity, 0, −1, 1e12 and a
//! 1000× unit slip — and loaded and planned as `plan` does
//! ([`Experiment::parse`], then [`crate::nodes::build`]).
//!
//! What must hold for every change: no panic; a refusal names the field
//! and its `line:column`; NaN and the infinities are always refused; a
//! duplicate in a list that is a set (masses, courses, seeds, laws,
//! recordings, …) is refused. Values that stay valid (0 for a seed, 1e12
//! for a seed's start) may be accepted: they are then a plan like any
//! other, and its size is bounded by the node and work limits before any
//! list of it is built.

use super::Experiment;
use serde_yaml_ng::Value as Y;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

/// The shipped experiments walked: together they write every section.
const FILES: [&str; 8] = [
    "quick",
    "controllers_reference",
    "events",
    "half_car",
    "pneumatic",
    "road_estimation_reduced",
    "robust_design",
    "range_study",
];

/// Lists whose entries must be distinct (generalised paths).
const SETS: [&str; 15] = [
    "sweep.mass_kg",
    "sweep.course",
    "sweep.seed",
    "outputs.rrd_seeds",
    "controllers.mass_kg",
    "controllers.laws",
    "vehicle_model.search.methods",
    "vehicle_model.search.seeds",
    "vehicle_model.lookup.modes",
    "vehicle_model.lookup.record_seeds",
    "estimation.speeds_kmh",
    "estimation.loops",
    "estimation.sensors",
    "estimation.estimators",
    "acknowledge",
];

#[derive(Clone, Copy, Debug)]
enum Change {
    Duplicate,
    Value(f64),
    Times(f64),
}

/// One step into a document.
#[derive(Clone, Debug)]
enum Step {
    Key(String),
    Index(usize),
}

/// A place in a document: its steps and its dotted path.
#[derive(Clone, Debug)]
struct Place {
    steps: Vec<Step>,
    path: String,
}

/// Every place of a number and of a non-empty list in `v`, in document
/// order.
fn places(v: &Y, here: &Place, numbers: &mut Vec<Place>, lists: &mut Vec<Place>) {
    let into = |step: Step, text: String| {
        let mut steps = here.steps.clone();
        steps.push(step);
        Place { steps, path: text }
    };
    match v {
        Y::Number(_) => numbers.push(here.clone()),
        Y::Sequence(items) => {
            if !items.is_empty() {
                lists.push(here.clone());
            }
            for (i, x) in items.iter().enumerate() {
                let p = into(Step::Index(i), format!("{}[{i}]", here.path));
                places(x, &p, numbers, lists);
            }
        }
        Y::Mapping(m) => {
            for (k, x) in m {
                let Some(k) = k.as_str() else { continue };
                let text = if here.path.is_empty() {
                    k.to_string()
                } else {
                    format!("{}.{k}", here.path)
                };
                places(x, &into(Step::Key(k.to_string()), text), numbers, lists);
            }
        }
        Y::Tagged(t) => places(&t.value, here, numbers, lists),
        _ => {}
    }
}

fn at<'a>(mut cur: &'a mut Y, steps: &[Step]) -> &'a mut Y {
    for s in steps {
        if let Y::Tagged(t) = cur {
            cur = &mut t.value;
        }
        cur = match s {
            Step::Key(k) => cur.get_mut(k.as_str()),
            Step::Index(i) => cur.get_mut(*i),
        }
        .expect("a place of the document");
    }
    if let Y::Tagged(t) = cur {
        cur = &mut t.value;
    }
    cur
}

/// `x` written as the number at `node` is: an integer where the file
/// writes one (a count stays a count; only non-finite values cannot).
fn like(node: &Y, x: f64) -> Y {
    let integer = node.as_i64().is_some() || node.as_u64().is_some();
    if integer && x.is_finite() && x.fract() == 0.0 && x.abs() < 9.0e18 {
        Y::from(x as i64)
    } else {
        Y::from(x)
    }
}

fn changed(doc: &Y, place: &Place, change: Change) -> String {
    let mut d = doc.clone();
    let node = at(&mut d, &place.steps);
    match change {
        Change::Duplicate => {
            if let Y::Sequence(items) = node {
                let first = items[0].clone();
                items.push(first);
            }
        }
        Change::Value(x) => *node = like(node, x),
        Change::Times(k) => {
            let x = node.as_f64().unwrap_or(0.0);
            *node = like(node, x * k);
        }
    }
    serde_yaml_ng::to_string(&d).expect("a document prints")
}

fn generalised(path: &str) -> String {
    let mut out = String::new();
    let mut depth = 0;
    for c in path.chars() {
        match c {
            '[' => depth += 1,
            ']' => depth -= 1,
            _ if depth == 0 => out.push(c),
            _ => {}
        }
    }
    out
}

/// Loads and plans `text`: `Ok(())`, or the error's line.
fn plan(text: &str, path: &Path) -> Result<(), String> {
    let exp = Experiment::parse(text, path).map_err(|e| match e.location {
        Some(_) => e.to_string(),
        None => format!("no line:column: {e}"),
    })?;
    crate::nodes::build(&exp).map_err(|e| format!("{}: {}", e.field, e.message))?;
    Ok(())
}

#[test]
fn every_number_and_list_survives_every_bad_value() {
    use rayon::prelude::*;
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../experiments");
    let changes = [
        Change::Value(f64::NAN),
        Change::Value(f64::INFINITY),
        Change::Value(f64::NEG_INFINITY),
        Change::Value(0.0),
        Change::Value(-1.0),
        Change::Value(1e12),
        Change::Times(1000.0),
    ];
    let mut cases = vec![];
    for name in FILES {
        let path = dir.join(format!("{name}.yaml"));
        let text = std::fs::read_to_string(&path).unwrap();
        plan(&text, &path).unwrap_or_else(|e| panic!("{name} as shipped: {e}"));
        let doc: Y = serde_yaml_ng::from_str(&text).unwrap();
        // The document as the changes print it plans as the file does.
        let printed = serde_yaml_ng::to_string(&doc).unwrap();
        plan(&printed, &path).unwrap_or_else(|e| panic!("{name} reprinted: {e}"));
        let (mut numbers, mut lists) = (vec![], vec![]);
        let root = Place {
            steps: vec![],
            path: String::new(),
        };
        places(&doc, &root, &mut numbers, &mut lists);
        for p in &numbers {
            for c in changes {
                cases.push((path.clone(), doc.clone(), p.clone(), c));
            }
        }
        for p in &lists {
            cases.push((path.clone(), doc.clone(), p.clone(), Change::Duplicate));
        }
    }
    assert!(cases.len() > 1000, "{} cases", cases.len());
    let refused = std::sync::atomic::AtomicUsize::new(0);
    let failures: Vec<String> = cases
        .par_iter()
        .filter_map(|(path, doc, p, c)| {
            let text = changed(doc, p, *c);
            let got = catch_unwind(AssertUnwindSafe(|| plan(&text, path)));
            let what = format!("{}: {} {c:?}", path.display(), p.path);
            match got {
                Err(_) => Some(format!("{what}: panicked")),
                Ok(Ok(())) => {
                    let must = match c {
                        Change::Value(x) => !x.is_finite(),
                        Change::Duplicate => SETS.contains(&generalised(&p.path).as_str()),
                        Change::Times(_) => false,
                    };
                    must.then(|| format!("{what}: accepted"))
                }
                Ok(Err(e)) if e.starts_with("no line:column") => Some(format!("{what}: {e}")),
                Ok(Err(e)) => {
                    if std::env::var_os("FIELD_WALK_SHOW").is_some() {
                        eprintln!("{what}: {e}");
                    }
                    refused.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    None
                }
            }
        })
        .collect();
    let refused = refused.into_inner();
    eprintln!("{} changes, {refused} refused at load or plan", cases.len());
    // NaN and ±inf alone are three sevenths of the numeric changes.
    assert!(
        refused * 7 > cases.len() * 3,
        "{refused} of {}",
        cases.len()
    );
    assert!(
        failures.is_empty(),
        "{} of {} changes:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}
