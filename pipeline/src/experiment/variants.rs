//! Sweeps over any field: `sweep.fields` maps a dotted field path to a
//! list of values, and each combination is a *variant* — the experiment
//! file as if that combination had been written into it.
//!
//! ```yaml
//! sweep:
//!   mass_kg: [504.5]
//!   fields:
//!     design_space.cs_ns_per_m: [[1000, 3500], [500, 7000]]
//!     vehicle.tire_stiffness_n_per_m: [150000, 170000]
//!   mode: cartesian          # or zip: the i-th value of every field together
//!   names: [a, b, c, d]      # optional folder names of the variants
//! ```
//!
//! A variant is built by writing its values into the parsed YAML document
//! (creating a section that the file leaves at its defaults), removing the
//! field sweep, and loading the result exactly as a file is loaded, so a
//! variant validates — and fails — as a hand-written file would. Errors are
//! reported at the sweep entry that produced the variant.
//!
//! Paths are the dotted paths of `susplab defaults` with `[i]` for a list
//! item (`courses.course1[0].speed_kmh`, `controllers.laws[2].c_max`).
//! `name`, `description`, `targets` and `sweep` itself cannot be swept
//! (mass, course and seed have their own axes in `sweep`). The engine
//! expands every variant and merges their DAGs by node key, so a node that
//! does not depend on the swept values is computed once for all of them
//! (`crate::nodes::build`).

use super::{Experiment, ExperimentError};
use serde::{Deserialize, Serialize};
use serde_yaml_ng::Value as Yaml;
use std::path::Path;

/// Most variants one experiment may expand to.
pub const VARIANT_LIMIT: usize = 64;

/// How the value lists of `sweep.fields` combine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SweepMode {
    /// Every combination, the first field varying slowest (fields in
    /// alphabetical order of their paths).
    #[default]
    Cartesian,
    /// The i-th value of every field together (lists of equal length).
    Zip,
}

/// One variant of a field sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    /// Folder name below the experiment's folder (`sweep.names`, or derived
    /// from the values).
    pub dir: String,
    /// Human-readable `leaf=value, …`.
    pub label: String,
    /// `(field path, value)` of each swept field.
    pub values: Vec<(String, serde_json::Value)>,
    /// The experiment with those values.
    pub exp: Experiment,
}

fn leaf(path: &str) -> &str {
    let p = path.rsplit('.').next().unwrap_or(path);
    p.split('[').next().unwrap_or(p)
}

/// `750`, `[750,6750]`, `"x"` → a compact text for labels.
fn compact(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// A folder-safe rendering of a value: numbers as written, lists joined
/// by `_`, anything else reduced to `[A-Za-z0-9._-]`.
fn dir_part(v: &serde_json::Value) -> String {
    let raw = match v {
        serde_json::Value::Array(a) => a.iter().map(dir_part).collect::<Vec<_>>().join("_"),
        other => compact(other),
    };
    raw.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// One step of a field path.
enum Step<'a> {
    Key(&'a str),
    Index(usize),
}

fn steps(path: &str) -> Result<Vec<Step<'_>>, String> {
    let mut out = vec![];
    for part in path.split('.') {
        let (key, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if key.is_empty() {
            return Err(format!(
                "`{path}` is not a field path (write e.g. `design_space.cs_ns_per_m` or `courses.course1[0].speed_kmh`)"
            ));
        }
        out.push(Step::Key(key));
        while !rest.is_empty() {
            let close = rest
                .find(']')
                .ok_or_else(|| format!("`{path}`: unclosed `[`"))?;
            let i: usize = rest[1..close]
                .parse()
                .map_err(|_| format!("`{path}`: `{}` is not a list index", &rest[1..close]))?;
            out.push(Step::Index(i));
            rest = &rest[close + 1..];
        }
    }
    Ok(out)
}

/// Writes `value` at `path` in `doc`, creating mappings the file leaves at
/// their defaults; a list item must exist in the file.
fn set(doc: &mut Yaml, path: &str, value: Yaml) -> Result<(), String> {
    let steps = steps(path)?;
    let mut at = doc;
    for (n, s) in steps.iter().enumerate() {
        let last = n + 1 == steps.len();
        at = match s {
            Step::Key(k) => {
                if at.is_null() {
                    *at = Yaml::Mapping(Default::default());
                }
                let Yaml::Mapping(m) = at else {
                    return Err(format!(
                        "`{path}`: `{k}` is below a value that is not a section"
                    ));
                };
                let key = Yaml::String((*k).to_string());
                if !m.contains_key(&key) {
                    m.insert(key.clone(), Yaml::Null);
                }
                m.get_mut(&key).expect("inserted")
            }
            Step::Index(i) => {
                let Yaml::Sequence(seq) = at else {
                    return Err(format!(
                        "`{path}`: the file does not write this list out; write it in the file to sweep one of its items"
                    ));
                };
                let len = seq.len();
                seq.get_mut(*i).ok_or_else(|| {
                    format!("`{path}`: the list has {len} items in the file (index {i})")
                })?
            }
        };
        if last {
            *at = value;
            return Ok(());
        }
    }
    Ok(())
}

fn refused(path: &str) -> Option<&'static str> {
    let head = path.split(['.', '[']).next().unwrap_or(path);
    match head {
        "name" | "description" => Some("the name and description are the study's, not a variant's"),
        "targets" => Some("targets select stages for the whole study"),
        "sweep" => Some(
            "masses, courses and seeds have their own axes: sweep.mass_kg, sweep.course, sweep.seed",
        ),
        _ => None,
    }
}

/// The combinations of `fields` in `mode` (module doc), as indices into
/// each field's list.
fn combinations(lens: &[usize], mode: SweepMode) -> Result<Vec<Vec<usize>>, (usize, String)> {
    match mode {
        SweepMode::Zip => {
            let n = lens[0];
            if let Some(i) = lens.iter().position(|&l| l != n) {
                return Err((
                    i,
                    format!(
                        "mode zip needs lists of one length: this one has {} values, the first has {n}",
                        lens[i]
                    ),
                ));
            }
            Ok((0..n).map(|j| vec![j; lens.len()]).collect())
        }
        SweepMode::Cartesian => {
            let mut out: Vec<Vec<usize>> = vec![vec![]];
            for &l in lens {
                out = out
                    .into_iter()
                    .flat_map(|c| {
                        (0..l).map(move |j| {
                            let mut c = c.clone();
                            c.push(j);
                            c
                        })
                    })
                    .collect();
            }
            Ok(out)
        }
    }
}

/// Expands the field sweep of `exp`, parsed from `text` at `path` (module
/// doc); empty when the file sweeps no field.
pub fn expand(exp: &Experiment, text: &str, path: &Path) -> Result<Vec<Variant>, ExperimentError> {
    let sw = &exp.sweep;
    if sw.fields.is_empty() {
        if !sw.names.is_empty() {
            return Err(ExperimentError::at(
                path,
                text,
                "sweep.names".into(),
                "names the variants of sweep.fields, which is empty: remove it or add fields"
                    .into(),
            ));
        }
        return Ok(vec![]);
    }
    let err = |field: String, message: String| ExperimentError::at(path, text, field, message);
    let fields: Vec<(&String, &Vec<serde_json::Value>)> = sw.fields.iter().collect();
    for (f, vals) in &fields {
        let at = format!("sweep.fields.{f}");
        if let Some(why) = refused(f) {
            return Err(err(at, format!("`{f}` cannot be swept: {why}")));
        }
        steps(f).map_err(|m| err(at.clone(), m))?;
        if vals.is_empty() {
            return Err(err(at, "give at least one value".into()));
        }
    }
    let lens: Vec<usize> = fields.iter().map(|(_, v)| v.len()).collect();
    let combos = combinations(&lens, sw.mode)
        .map_err(|(i, m)| err(format!("sweep.fields.{}", fields[i].0), m))?;
    if combos.len() > VARIANT_LIMIT {
        return Err(err(
            "sweep.fields".into(),
            format!(
                "{} variants, more than the limit of {VARIANT_LIMIT}: split the study or use mode: zip",
                combos.len()
            ),
        ));
    }
    if !sw.names.is_empty() && sw.names.len() != combos.len() {
        return Err(err(
            "sweep.names".into(),
            format!(
                "{} names for {} variants: give one name per variant, in expansion order",
                sw.names.len(),
                combos.len()
            ),
        ));
    }
    let doc: Yaml = serde_yaml_ng::from_str(text).map_err(|e| {
        err(
            "sweep.fields".into(),
            format!("cannot re-read the file: {e}"),
        )
    })?;
    let mut out: Vec<Variant> = vec![];
    for (n, combo) in combos.iter().enumerate() {
        let mut d = doc.clone();
        if let Some(Yaml::Mapping(s)) = d.get_mut("sweep") {
            for k in ["fields", "mode", "names"] {
                s.remove(k);
            }
        }
        let mut values = vec![];
        for ((f, vals), &j) in fields.iter().zip(combo) {
            let v = &vals[j];
            let y: Yaml = serde_yaml_ng::to_value(v)
                .map_err(|e| err(format!("sweep.fields.{f}[{j}]"), e.to_string()))?;
            set(&mut d, f, y).map_err(|m| err(format!("sweep.fields.{f}"), m))?;
            values.push(((*f).clone(), v.clone()));
        }
        let label = values
            .iter()
            .map(|(f, v)| format!("{}={}", leaf(f), compact(v)))
            .collect::<Vec<_>>()
            .join(", ");
        let dir = match sw.names.get(n) {
            Some(name) => {
                if name.is_empty()
                    || !name
                        .chars()
                        .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
                {
                    return Err(err(
                        format!("sweep.names[{n}]"),
                        format!(
                            "{name:?}: a variant name is a folder name: letters, digits, '-' and '_'"
                        ),
                    ));
                }
                name.clone()
            }
            None => values
                .iter()
                .map(|(f, v)| format!("{}-{}", leaf(f), dir_part(v)))
                .collect::<Vec<_>>()
                .join("__"),
        };
        if let Some(o) = out.iter().find(|o| o.dir == dir) {
            return Err(err(
                "sweep.fields".into(),
                format!(
                    "variants `{}` and `{label}` would share the folder {dir}: give sweep.names",
                    o.label
                ),
            ));
        }
        let patched = serde_yaml_ng::to_string(&d).map_err(|e| {
            err(
                "sweep.fields".into(),
                format!("cannot write the variant: {e}"),
            )
        })?;
        let vexp = Experiment::parse(&patched, path).map_err(|e| {
            // Point at the sweep entry the variant came from.
            // By the field the variant's error names, else by the section
            // a serde message names ("in `vehicle`: unknown field …").
            let hit = |pick: &dyn Fn(&str) -> bool| {
                fields
                    .iter()
                    .zip(combo)
                    .find(|((f, _), _)| pick(f))
                    .map(|((f, _), j)| format!("sweep.fields.{f}[{j}]"))
            };
            let blame = match e.field.as_deref() {
                Some(bad) => hit(&|f| bad.starts_with(f)),
                None => hit(&|f| {
                    let head = f.split(['.', '[']).next().unwrap_or(f);
                    e.message.contains(&format!("`{head}`"))
                }),
            }
            .or_else(|| {
                (fields.len() == 1).then(|| format!("sweep.fields.{}[{}]", fields[0].0, combo[0]))
            })
            .unwrap_or_else(|| "sweep.fields".into());
            let what = e
                .field
                .map(|f| format!("field `{f}`: "))
                .unwrap_or_default();
            err(blame, format!("variant `{label}`: {what}{}", e.message))
        })?;
        out.push(Variant {
            dir,
            label,
            values,
            exp: vexp,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Experiment, ExperimentError> {
        Experiment::parse(text, Path::new("s.yaml"))
    }

    const BASE: &str = "name: s\nsweep:\n  mass_kg: [504.5]\n  seed: [0]\n";

    #[test]
    fn cartesian_and_zip_expand_in_order() {
        let e = parse(&format!(
            "{BASE}  fields:\n    vehicle.tire_stiffness_n_per_m: [150000, 170000]\n    design_space.cs_ns_per_m: [[1000, 3500], [500, 7000]]\n"
        ))
        .unwrap();
        assert_eq!(e.variants.len(), 4);
        // Fields in path order: design_space first, varying slowest.
        assert_eq!(
            e.variants[1].label,
            "cs_ns_per_m=[1000,3500], tire_stiffness_n_per_m=170000"
        );
        assert_eq!(
            e.variants[1].dir,
            "cs_ns_per_m-1000_3500__tire_stiffness_n_per_m-170000"
        );
        assert_eq!(e.variants[3].exp.design_space.cs_ns_per_m, [500.0, 7000.0]);
        assert_eq!(e.variants[3].exp.vehicle.tire_stiffness_n_per_m, 170000.0);
        // A variant has no field sweep of its own, and keeps the rest.
        assert!(e.variants[0].exp.sweep.fields.is_empty());
        assert_eq!(e.variants[0].exp.sweep.mass_kg, [504.5]);
        let z = parse(&format!(
            "{BASE}  mode: zip\n  names: [soft, hard]\n  fields:\n    vehicle.tire_stiffness_n_per_m: [150000, 170000]\n    vehicle.unsprung_mass_kg: [40, 50]\n"
        ))
        .unwrap();
        assert_eq!(z.variants.len(), 2);
        assert_eq!(z.variants[1].dir, "hard");
        assert_eq!(z.variants[1].exp.vehicle.unsprung_mass_kg, 50.0);
    }

    /// An unchanged value gives the base experiment back.
    #[test]
    fn a_variant_is_the_file_with_its_values_written_in() {
        let base = parse(BASE).unwrap();
        let e = parse(&format!(
            "{BASE}  fields:\n    vehicle.tire_stiffness_n_per_m: [{}]\n",
            base.vehicle.tire_stiffness_n_per_m
        ))
        .unwrap();
        let mut v = e.variants[0].exp.clone();
        v.variants.clear();
        assert_eq!(v, base);
    }

    #[test]
    fn bad_sweeps_are_refused_where_they_are_written() {
        let cases = [
            (
                "  fields:\n    vehicle.tire_stifness: [1]\n",
                "sweep.fields.vehicle.tire_stifness[0]",
                "unknown field",
            ),
            (
                "  fields:\n    controller.stiffness_lag_s: [2, .nan]\n",
                "sweep.fields.controller.stiffness_lag_s[1]",
                "NaN is not a finite number",
            ),
            (
                "  fields:\n    design_space.cs_ns_per_m: [[1500, .inf]]\n",
                "sweep.fields.design_space.cs_ns_per_m[0][1]",
                "inf is not a finite number",
            ),
            (
                "  fields:\n    sweep.mass_kg: [[400]]\n",
                "sweep.fields.sweep.mass_kg",
                "own axes",
            ),
            (
                "  fields:\n    vehicle.tire_stiffness_n_per_m: [-5]\n",
                "sweep.fields.vehicle.tire_stiffness_n_per_m[0]",
                "variant `tire_stiffness_n_per_m=-5`",
            ),
            (
                "  mode: zip\n  fields:\n    vehicle.tire_stiffness_n_per_m: [1, 2]\n    vehicle.unsprung_mass_kg: [40]\n",
                "sweep.fields.vehicle.unsprung_mass_kg",
                "one length",
            ),
            (
                "  names: [a]\n  fields:\n    vehicle.unsprung_mass_kg: [40, 50]\n",
                "sweep.names",
                "1 names for 2 variants",
            ),
            (
                "  fields:\n    courses.course1[0].speed_kmh: [50]\n",
                "sweep.fields.courses.course1[0].speed_kmh",
                "write it in the file",
            ),
        ];
        for (tail, field, needle) in cases {
            let e = parse(&format!("{BASE}{tail}")).unwrap_err();
            assert_eq!(e.field.as_deref(), Some(field), "{tail}: {e}");
            assert!(e.to_string().contains(needle), "{tail}: {e}");
            assert!(e.location.is_some(), "{tail}: {e}");
        }
    }
}
