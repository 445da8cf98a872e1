//! `susplab compare A B`: two experiments (or two variants of one field
//! sweep) side by side, from their published per-seed tables.
//!
//! For every (controller, mass, course, part, metric) that both hold, each
//! side's improvement over its passive baseline, per seed
//! `d_i = 100 (x_passive,i − x_i) / x_passive,i` \[%\] (the thesis
//! controller's from `evaluate/`, every law's against the experiment's
//! baseline from `control_run/`), its mean and 95 % interval
//! `d̄ ± t_{0.975,n−1} s/√n`, and the difference B − A:
//!
//! * **paired** when both sides ran exactly the same roads (the same road
//!   node key for every seed, read from the published `road/` links): the
//!   interval of the mean of the per-seed differences, which cancels the
//!   road-to-road variation the two share;
//! * **unpaired** otherwise: `d̄_B − d̄_A ± t_{0.975,ν} √(s_A²/n_A + s_B²/n_B)`
//!   with the conservative `ν = min(n_A, n_B) − 1` (Welch's interval with
//!   the smallest admissible degrees of freedom).
//!
//! Fewer than two seeds give a mean and no interval, said as such.

use crate::lake::Lake;
use crate::montecarlo::{ci95_half, t975};
use crate::table::Table;
use stages::scenario::QUARTER_CORNER;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The metrics compared when none is named.
pub const DEFAULT_METRICS: [&str; 5] = [
    "sprung_accel_rms",
    "sprung_accel_weighted_rms",
    "suspension_deflection_rms",
    "tire_deflection_rms",
    "dynamic_tire_load_rms",
];

/// `(controller, mass bits, course, part, metric)`.
type Key = (String, u64, String, String, String);

/// One side: per key, `seed → (improvement %, road key)`.
#[derive(Debug, Default)]
pub struct Side {
    /// Folder read.
    pub dir: PathBuf,
    /// The baseline entry of its `controllers:` section, if it has one.
    pub baseline: Option<String>,
    /// Per-seed improvements.
    pub runs: BTreeMap<Key, BTreeMap<i64, (f64, Option<String>)>>,
}

fn read(path: &Path) -> Result<Table, String> {
    Lake::read_path(path)
        .map(|(t, _, _)| t)
        .map_err(|e| e.to_string())
}

fn parquet_files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "parquet"))
        .collect();
    v.sort();
    v
}

/// The road node key a published run used: the lake file its `road/`
/// link points at.
fn road_key(dir: &Path, course: &str, seed: i64) -> Option<String> {
    let link = dir.join("road").join(format!("{course}_s{seed}.parquet"));
    let target = std::fs::read_link(&link).ok()?;
    Some(target.file_stem()?.to_string_lossy().into_owned())
}

/// The baseline entry of the `controllers` node that published into `dir`
/// (`data/experiments/<name>` or a sweep variant's folder below it), read
/// from the run's `manifest.json`: the node `controllers`, or
/// `controllers/<variant>` for a variant, holds it in its parameters.
fn controllers_baseline(dir: &Path) -> Result<String, String> {
    let (manifest, node) = if dir.join("manifest.json").is_file() {
        (dir.join("manifest.json"), "controllers".to_string())
    } else {
        let variant = dir
            .file_name()
            .map(|v| v.to_string_lossy().into_owned())
            .unwrap_or_default();
        let parent = dir.parent().unwrap_or(Path::new(""));
        (
            parent.join("manifest.json"),
            format!("controllers/{variant}"),
        )
    };
    let text = std::fs::read_to_string(&manifest).map_err(|e| {
        format!(
            "{}: {e}: the run's manifest names the controllers' baseline; run the experiment first",
            manifest.display()
        )
    })?;
    let json: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| format!("{}: not a manifest: {e}", manifest.display()))?;
    json.get("nodes")
        .and_then(|n| n.get(&node))
        .and_then(|n| n.get("params"))
        .and_then(|p| p.get("baseline"))
        .and_then(|b| b.as_str())
        .map(str::to_string)
        .ok_or_else(|| {
            format!(
                "{}: no node `{node}` with a baseline: is {} the folder of a run with a `controllers:` section?",
                manifest.display(),
                dir.display()
            )
        })
}

impl Side {
    /// Reads the per-seed tables of the results folder `dir`.
    pub fn load(dir: &Path) -> Result<Side, String> {
        let mut side = Side {
            dir: dir.to_path_buf(),
            ..Side::default()
        };
        // The thesis controller against the passive car.
        for f in parquet_files(&dir.join("evaluate")) {
            let t = read(&f)?;
            let col = |e: crate::table::TableError| format!("{}: {e}", f.display());
            let (m, c, s, p, su, me, v) = (
                t.f64s("mass_kg").map_err(col)?,
                t.strs("course").map_err(col)?,
                t.i64s("seed").map_err(col)?,
                t.strs("part").map_err(col)?,
                t.strs("suspension").map_err(col)?,
                t.strs("metric").map_err(col)?,
                t.f64s("value").map_err(col)?,
            );
            let mut passive = BTreeMap::new();
            for i in 0..t.num_rows() {
                if su[i] == "passive" {
                    passive.insert((p[i].clone(), me[i].clone()), v[i]);
                }
            }
            for i in 0..t.num_rows() {
                if su[i] != "semi_active" {
                    continue;
                }
                if let Some(&b) = passive.get(&(p[i].clone(), me[i].clone()))
                    && b != 0.0
                {
                    side.runs
                        .entry((
                            "thesis controller".into(),
                            m[i].to_bits(),
                            c[i].clone(),
                            p[i].clone(),
                            me[i].clone(),
                        ))
                        .or_default()
                        .insert(s[i], (100.0 * (b - v[i]) / b, road_key(dir, &c[i], s[i])));
                }
            }
        }
        // Every control law against the baseline law.
        let runs = parquet_files(&dir.join("control_run"));
        if !runs.is_empty() {
            let baseline = controllers_baseline(dir)?;
            side.baseline = Some(baseline.clone());
            // (controller, mass, course, seed, part, metric) → value
            let mut vals: BTreeMap<(String, u64, String, i64, String, String), f64> =
                BTreeMap::new();
            for f in runs {
                let t = read(&f)?;
                let col = |e: crate::table::TableError| format!("{}: {e}", f.display());
                let (m, c, s, p, me, v) = (
                    t.f64s("mass_kg").map_err(col)?,
                    t.strs("course").map_err(col)?,
                    t.i64s("seed").map_err(col)?,
                    t.strs("part").map_err(col)?,
                    t.strs("metric").map_err(col)?,
                    t.f64s("value").map_err(col)?,
                );
                if t.num_rows() == 0 {
                    continue;
                }
                // A car's corners are parts of their own, `<corner>/<part>`
                // (a quarter car's one corner, or a table from before the
                // column, keeps the part's name).
                let corner = match t.column("corner") {
                    Some(_) => t.strs("corner").map_err(col)?.to_vec(),
                    None => vec![QUARTER_CORNER.to_string(); t.num_rows()],
                };
                let part = |i: usize| -> String {
                    if corner[i] == QUARTER_CORNER {
                        p[i].clone()
                    } else {
                        format!("{}/{}", corner[i], p[i])
                    }
                };
                let stem = f
                    .file_stem()
                    .map(|x| x.to_string_lossy().into_owned())
                    .unwrap_or_default();
                let tail = format!(
                    "_{}",
                    crate::nodes::evaluate::variant(m[0], &c[0], s[0] as u64)
                );
                let Some(name) = stem.strip_suffix(&tail) else {
                    continue;
                };
                for i in 0..t.num_rows() {
                    vals.insert(
                        (
                            name.to_string(),
                            m[i].to_bits(),
                            c[i].clone(),
                            s[i],
                            part(i),
                            me[i].clone(),
                        ),
                        v[i],
                    );
                }
            }
            for ((name, m, c, s, p, me), v) in &vals {
                if *name == baseline {
                    continue;
                }
                if let Some(&b) =
                    vals.get(&(baseline.clone(), *m, c.clone(), *s, p.clone(), me.clone()))
                    && b != 0.0
                {
                    side.runs
                        .entry((name.clone(), *m, c.clone(), p.clone(), me.clone()))
                        .or_default()
                        .insert(*s, (100.0 * (b - v) / b, road_key(dir, c, *s)));
                }
            }
        }
        if side.runs.is_empty() {
            return Err(format!(
                "{}: no per-seed results (evaluate/ or control_run/): run the experiment first",
                dir.display()
            ));
        }
        Ok(side)
    }
}

/// Sample standard deviation (NaN below 2 samples).
fn sd(x: &[f64]) -> f64 {
    let n = x.len();
    if n < 2 {
        return f64::NAN;
    }
    let m = x.iter().sum::<f64>() / n as f64;
    (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
}

/// Mean, 95 % half-width (NaN below 2 samples), count.
fn stats(x: &[f64]) -> (f64, f64, usize) {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    (mean, ci95_half(sd(x), n as i64), n)
}

fn cell(mean: f64, half: f64, n: usize) -> String {
    if n < 2 || !half.is_finite() {
        format!("{mean:+.1} (n={n}, no interval)")
    } else {
        format!("{mean:+.1} [{:+.1}, {:+.1}]", mean - half, mean + half)
    }
}

/// One compared row.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Controller (`thesis controller` for the lookup table of `evaluate`).
    pub controller: String,
    /// Sprung mass \[kg\].
    pub mass_kg: f64,
    /// Course.
    pub course: String,
    /// Part.
    pub part: String,
    /// Metric.
    pub metric: String,
    /// A's mean improvement and 95 % half-width \[%\], seeds.
    pub a: (f64, f64, usize),
    /// B's.
    pub b: (f64, f64, usize),
    /// B − A and its half-width \[%\].
    pub diff: (f64, f64),
    /// Whether the difference is paired (module doc).
    pub paired: bool,
}

/// Compares two sides (module doc) on `metrics` and `part`.
pub fn compare(a: &Side, b: &Side, metrics: &[String], part: &str) -> Vec<Row> {
    let mut out = vec![];
    for (k, ra) in &a.runs {
        let (ctl, m, c, p, me) = k;
        if p != part || !metrics.iter().any(|x| x == me) {
            continue;
        }
        let Some(rb) = b.runs.get(k) else { continue };
        let xa: Vec<f64> = ra.values().map(|v| v.0).collect();
        let xb: Vec<f64> = rb.values().map(|v| v.0).collect();
        let paired = ra.len() == rb.len()
            && ra.len() > 1
            && ra.iter().all(|(s, (_, road))| {
                road.is_some() && rb.get(s).is_some_and(|(_, r2)| r2 == road)
            });
        let diff = if paired {
            let d: Vec<f64> = ra.iter().map(|(s, (va, _))| rb[s].0 - va).collect();
            let (mean, half, _) = stats(&d);
            (mean, half)
        } else {
            let (ma, na) = (stats(&xa).0, xa.len());
            let (mb, nb) = (stats(&xb).0, xb.len());
            let half = if na > 1 && nb > 1 {
                t975(na.min(nb) - 1)
                    * (sd(&xa).powi(2) / na as f64 + sd(&xb).powi(2) / nb as f64).sqrt()
            } else {
                f64::NAN
            };
            (mb - ma, half)
        };
        out.push(Row {
            controller: ctl.clone(),
            mass_kg: f64::from_bits(*m),
            course: c.clone(),
            part: p.clone(),
            metric: me.clone(),
            a: stats(&xa),
            b: stats(&xb),
            diff,
            paired,
        });
    }
    out
}

/// The rows as a Markdown table with a header naming both sides.
pub fn markdown(a: &Side, b: &Side, rows: &[Row]) -> String {
    let name = |s: &Side| match &s.baseline {
        Some(b) => format!("{} (the laws' baseline: entry `{b}`)", s.dir.display()),
        None => s.dir.display().to_string(),
    };
    let (a_name, b_name) = (name(a), name(b));
    let mut s = format!(
        "Improvement over the baseline [%] (the thesis controller's over the passive car; each control law's over its side's baseline entry), mean over seeds [95 % interval]; B − A paired seed by seed where both ran the same roads.\n\nA = {a_name}, B = {b_name}\n\n| controller | mass [kg] | course | metric | A | B | B − A | |\n|---|---:|---|---|---:|---:|---:|---|\n"
    );
    for r in rows {
        let d = if r.diff.1.is_finite() {
            format!(
                "{:+.1} [{:+.1}, {:+.1}]",
                r.diff.0,
                r.diff.0 - r.diff.1,
                r.diff.0 + r.diff.1
            )
        } else {
            format!("{:+.1} (no interval)", r.diff.0)
        };
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {d} | {} |\n",
            r.controller,
            r.mass_kg,
            r.course,
            r.metric,
            cell(r.a.0, r.a.1, r.a.2),
            cell(r.b.0, r.b.1, r.b.2),
            if r.paired { "paired" } else { "unpaired" }
        ));
    }
    if rows.is_empty() {
        s.push_str("\n(no controller, mass, course and metric in common)\n");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn side(values: &[(i64, f64, &str)]) -> Side {
        let mut s = Side::default();
        let k: Key = (
            "c".into(),
            504.5f64.to_bits(),
            "course1".into(),
            "whole".into(),
            "sprung_accel_rms".into(),
        );
        for &(seed, v, road) in values {
            s.runs
                .entry(k.clone())
                .or_default()
                .insert(seed, (v, Some(road.to_string())));
        }
        s
    }

    /// Worked by hand: A = 10, 20, 30 and B = 12, 23, 31 on the same roads
    /// give differences 2, 3, 1: mean 2, sd 1, half-width 4.3027/√3.
    #[test]
    fn paired_difference_by_hand() {
        let a = side(&[(0, 10.0, "r0"), (1, 20.0, "r1"), (2, 30.0, "r2")]);
        let b = side(&[(0, 12.0, "r0"), (1, 23.0, "r1"), (2, 31.0, "r2")]);
        let m = vec!["sprung_accel_rms".to_string()];
        let r = &compare(&a, &b, &m, "whole")[0];
        assert!(r.paired);
        assert!((r.diff.0 - 2.0).abs() < 1e-12);
        assert!((r.diff.1 - 4.3027 / 3f64.sqrt()).abs() < 1e-9);
        assert!((r.a.0 - 20.0).abs() < 1e-12);
        // Other roads: unpaired, sd 10 and 9.539 → √((100 + 91)/3) · t(2).
        let c = side(&[(0, 12.0, "x0"), (1, 23.0, "x1"), (2, 31.0, "x2")]);
        let r = &compare(&a, &c, &m, "whole")[0];
        assert!(!r.paired);
        let want = 4.3027 * ((100.0 + sd(&[12.0, 23.0, 31.0]).powi(2)) / 3.0).sqrt();
        assert!((r.diff.1 - want).abs() < 1e-9, "{} {want}", r.diff.1);
        assert!(r.diff.1 > 4.3027 / 3f64.sqrt());
    }

    #[test]
    fn one_seed_has_no_interval() {
        let a = side(&[(0, 10.0, "r0")]);
        let m = vec!["sprung_accel_rms".to_string()];
        let r = &compare(&a, &a, &m, "whole")[0];
        assert!(!r.paired);
        assert!(markdown(&a, &a, std::slice::from_ref(r)).contains("n=1, no interval"));
    }
}
