//! `estimation_summary`: every `estimation_run` aggregated over the seeds,
//! one row per (estimator, sensor, loop, speed, mass, course, part,
//! metric), and paired against the baseline entry (the thesis'
//! controller: the `estimation.baseline` estimator behind the first
//! sensor case, in closed loop) on the same road.
//!
//! For each group the seeds give `x_1..x_n` (nulls, i.e. undetected
//! class changes, left out; `missed` counts them): `mean`, its 95 %
//! interval `x̄ ± t_{0.975,n-1} s/√n` (`ci95_low`, `ci95_high`; NaN for one
//! seed), `n_seeds`; `baseline` the baseline's mean of the same (speed,
//! mass, course, part, metric); `difference` the mean over seeds of the
//! paired `x_i - b_i` with its interval, and `change_pct` the mean of the
//! paired `100 (x_i - b_i) / b_i` where `b_i ≠ 0` (null otherwise). The
//! confusion matrix of a group is its `share_true<t>_est<e>` rows. The
//! group-bys run in polars (`Table::group_stats`).

use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::experiment::estimation::LoopKind;
use crate::montecarlo::ci95_half;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The stage.
pub struct EstimationSummary;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// `(name, kind)` of every estimator, in file order.
    pub estimators: Vec<(String, String)>,
    /// Sensor case names, in file order.
    pub sensors: Vec<String>,
    /// The baseline: `(estimator, sensor, loop)`.
    pub baseline: (String, String, String),
}

/// Output columns and units.
pub const COLUMNS: [(&str, &str); 20] = [
    ("estimator", "entry name"),
    ("kind", "count_rule, rms_corrected or psd_fit"),
    ("sensor", "sensor case name"),
    ("loop", "closed or open"),
    ("speed_kmh", "km/h (NaN: the course's own, unequal speeds)"),
    ("mass_kg", "kg"),
    ("course", "name"),
    ("part", "segment_<i> or whole"),
    ("metric", "name (estimation_run)"),
    ("mean", "see unit"),
    ("ci95_low", "see unit"),
    ("ci95_high", "see unit"),
    ("n_seeds", "count of seeds with a value"),
    ("baseline", "the thesis' controller's mean, see unit"),
    ("difference", "paired mean of x - baseline, see unit"),
    ("difference_ci95_low", "see unit"),
    ("difference_ci95_high", "see unit"),
    (
        "change_pct",
        "paired mean of 100 (x - baseline) / baseline, %",
    ),
    ("model", "quarter_car"),
    ("unit", "unit of mean"),
];

/// The input role tag of run `r`: `<estimator>@<sensor>@<loop>@<variant>`.
pub fn tag(r: &super::estimation_run::Run) -> String {
    format!(
        "{}@{}@{}@{}",
        r.estimator.name,
        r.sensor.name,
        r.loop_kind.name(),
        r.variant()
    )
}

impl Stage for EstimationSummary {
    const NAME: &'static str = "estimation_summary";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str = "every road estimator over the seeds: means, intervals, paired differences against the thesis' controller";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let e = &exp.estimation;
        if e.is_empty() {
            return Ok(());
        }
        let mut inputs = vec![];
        for r in super::estimation_run::runs(exp) {
            let node = dag.get("estimation_run", &r.variant());
            inputs.push((format!("run@{}", tag(&r)), node));
        }
        let loops = e.loops();
        let base_loop = if loops.contains(&LoopKind::Closed) {
            LoopKind::Closed
        } else {
            loops[0]
        };
        let p = Params {
            estimators: e
                .estimators
                .iter()
                .map(|x| {
                    let k = serde_json::to_value(x.kind)
                        .ok()
                        .and_then(|v| v.as_str().map(str::to_string))
                        .unwrap_or_default();
                    (x.name.clone(), k)
                })
                .collect(),
            sensors: e.sensors().iter().map(|s| s.name.clone()).collect(),
            baseline: (
                e.baseline().unwrap_or_default(),
                e.sensors()[0].name.clone(),
                base_loop.name().to_string(),
            ),
        };
        dag.add::<EstimationSummary>("", &p, inputs)?;
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        Ok(Output::table(summarise(&p, inputs)?))
    }
}

/// The speed key of a value (NaN-safe for the group-by).
fn speed_key(v: f64) -> String {
    if v.is_nan() {
        "own".into()
    } else {
        format!("{v}")
    }
}

/// Group key: (estimator, sensor, loop, speed, mass bits, course, part, metric).
type Key = (String, String, String, String, u64, String, String, String);

/// One per-seed value: its group key, seed and value.
type Obs = (Key, i64, Option<f64>);

const KEYS: [&str; 8] = [
    "estimator",
    "sensor",
    "loop",
    "speed",
    "mass_kg",
    "course",
    "part",
    "metric",
];

fn summarise(p: &Params, inputs: &Inputs) -> Result<Table, NodeError> {
    let mut units: BTreeMap<String, String> = BTreeMap::new();
    let mut speeds: BTreeMap<String, f64> = BTreeMap::new();
    // Baseline values by (speed, mass, course, seed, part, metric).
    type Pair = (String, u64, String, i64, String, String);
    let mut base: BTreeMap<Pair, f64> = BTreeMap::new();
    let mut rows: Vec<Obs> = vec![];
    for (tag, t) in inputs.all("run") {
        let mut it = tag.split('@');
        let (est, sen, lp) = (
            it.next().unwrap_or_default().to_string(),
            it.next().unwrap_or_default().to_string(),
            it.next().unwrap_or_default().to_string(),
        );
        let is_base = (est.as_str(), sen.as_str(), lp.as_str())
            == (
                p.baseline.0.as_str(),
                p.baseline.1.as_str(),
                p.baseline.2.as_str(),
            );
        let (sp, m, c, s, pt, me, v, u) = (
            t.f64s("speed_kmh")?,
            t.f64s("mass_kg")?,
            t.strs("course")?,
            t.i64s("seed")?,
            t.strs("part")?,
            t.strs("metric")?,
            t.opt_f64s("value")?,
            t.strs("unit")?,
        );
        for i in 0..t.num_rows() {
            units.entry(me[i].clone()).or_insert_with(|| u[i].clone());
            let sk = speed_key(sp[i]);
            speeds.insert(sk.clone(), sp[i]);
            if is_base && let Some(x) = v[i] {
                base.insert(
                    (
                        sk.clone(),
                        m[i].to_bits(),
                        c[i].clone(),
                        s[i],
                        pt[i].clone(),
                        me[i].clone(),
                    ),
                    x,
                );
            }
            rows.push((
                (
                    est.clone(),
                    sen.clone(),
                    lp.clone(),
                    sk,
                    m[i].to_bits(),
                    c[i].clone(),
                    pt[i].clone(),
                    me[i].clone(),
                ),
                s[i],
                v[i],
            ));
        }
    }
    let table_of = |sel: &dyn Fn(&Obs) -> Option<f64>| {
        let mut cols: [Vec<String>; 7] = Default::default();
        let (mut mass, mut val) = (vec![], vec![]);
        for r in &rows {
            let k = &r.0;
            let x = sel(r);
            for (col, s) in cols
                .iter_mut()
                .zip([&k.0, &k.1, &k.2, &k.3, &k.5, &k.6, &k.7])
            {
                col.push(s.clone());
            }
            mass.push(f64::from_bits(k.4));
            val.push(x);
        }
        let [e, s, l, sp, c, pt, me] = cols;
        Table::builder()
            .with_str("estimator", e)
            .with_str("sensor", s)
            .with_str("loop", l)
            .with_str("speed", sp)
            .with_f64("mass_kg", mass)
            .with_str("course", c)
            .with_str("part", pt)
            .with_str("metric", me)
            .with_opt_f64("value", val)
            .build()
    };
    let paired = |r: &Obs| -> Option<(f64, f64)> {
        let k = &r.0;
        let b = base.get(&(k.3.clone(), k.4, k.5.clone(), r.1, k.6.clone(), k.7.clone()))?;
        Some((r.2?, *b))
    };
    let all = table_of(&|r| r.2)?;
    let diff = table_of(&|r| paired(r).map(|(x, b)| x - b))?;
    let pct = table_of(&|r| {
        paired(r)
            .filter(|(_, b)| *b != 0.0)
            .map(|(x, b)| 100.0 * (x - b) / b)
    })?;
    let stats = all.group_stats(&KEYS, "value")?;
    let dstats = diff.group_stats(&KEYS, "value")?;
    let pstats = pct.group_stats(&KEYS, "value")?;
    let key_of = |t: &Table, i: usize| -> Result<Key, NodeError> {
        Ok((
            t.strs("estimator")?[i].clone(),
            t.strs("sensor")?[i].clone(),
            t.strs("loop")?[i].clone(),
            t.strs("speed")?[i].clone(),
            t.f64s("mass_kg")?[i].to_bits(),
            t.strs("course")?[i].clone(),
            t.strs("part")?[i].clone(),
            t.strs("metric")?[i].clone(),
        ))
    };
    let lookup = |t: &Table| -> Result<BTreeMap<Key, (f64, f64, i64)>, NodeError> {
        let mut out = BTreeMap::new();
        for i in 0..t.num_rows() {
            out.insert(
                key_of(t, i)?,
                (t.f64s("mean")?[i], t.f64s("std")?[i], t.i64s("n")?[i]),
            );
        }
        Ok(out)
    };
    let (means, dmap, pmap) = (lookup(&stats)?, lookup(&dstats)?, lookup(&pstats)?);
    let est_order: BTreeMap<&str, usize> = p
        .estimators
        .iter()
        .enumerate()
        .map(|(i, (n, _))| (n.as_str(), i))
        .collect();
    let sen_order: BTreeMap<&str, usize> = p
        .sensors
        .iter()
        .enumerate()
        .map(|(i, n)| (n.as_str(), i))
        .collect();
    let kind_of: BTreeMap<&str, &str> = p
        .estimators
        .iter()
        .map(|(n, k)| (n.as_str(), k.as_str()))
        .collect();
    let mut keys: Vec<&Key> = means.keys().collect();
    keys.sort_by_key(|k| {
        (
            est_order.get(k.0.as_str()).copied().unwrap_or(usize::MAX),
            sen_order.get(k.1.as_str()).copied().unwrap_or(usize::MAX),
            (*k).clone(),
        )
    });
    let mut o = Out::default();
    for k in keys {
        let (mean, sd, n) = means[k];
        let half = ci95_half(sd, n);
        let bkey: Key = (
            p.baseline.0.clone(),
            p.baseline.1.clone(),
            p.baseline.2.clone(),
            k.3.clone(),
            k.4,
            k.5.clone(),
            k.6.clone(),
            k.7.clone(),
        );
        let nonempty = |m: Option<&(f64, f64, i64)>| m.copied().filter(|x| x.2 > 0);
        let d = nonempty(dmap.get(k));
        let pc = nonempty(pmap.get(k));
        o.est.push(k.0.clone());
        o.kind
            .push(kind_of.get(k.0.as_str()).copied().unwrap_or("").to_string());
        o.sensor.push(k.1.clone());
        o.lp.push(k.2.clone());
        o.speed.push(speeds.get(&k.3).copied().unwrap_or(f64::NAN));
        o.mass.push(f64::from_bits(k.4));
        o.course.push(k.5.clone());
        o.part.push(k.6.clone());
        o.unit.push(units.get(&k.7).cloned().unwrap_or_default());
        o.metric.push(k.7.clone());
        o.mean.push(mean);
        o.lo.push(mean - half);
        o.hi.push(mean + half);
        o.n.push(n);
        o.baseline.push(nonempty(means.get(&bkey)).map(|x| x.0));
        o.diff.push(d.map(|x| x.0));
        o.diff_lo.push(d.map(|x| x.0 - ci95_half(x.1, x.2)));
        o.diff_hi.push(d.map(|x| x.0 + ci95_half(x.1, x.2)));
        o.pct.push(pc.map(|x| x.0));
    }
    let rows = o.est.len();
    Ok(Table::builder()
        .with_str("estimator", o.est)
        .with_str("kind", o.kind)
        .with_str("sensor", o.sensor)
        .with_str("loop", o.lp)
        .with_f64("speed_kmh", o.speed)
        .with_f64("mass_kg", o.mass)
        .with_str("course", o.course)
        .with_str("part", o.part)
        .with_str("metric", o.metric)
        .with_f64("mean", o.mean)
        .with_f64("ci95_low", o.lo)
        .with_f64("ci95_high", o.hi)
        .with_i64("n_seeds", o.n)
        .with_opt_f64("baseline", o.baseline)
        .with_opt_f64("difference", o.diff)
        .with_opt_f64("difference_ci95_low", o.diff_lo)
        .with_opt_f64("difference_ci95_high", o.diff_hi)
        .with_opt_f64("change_pct", o.pct)
        .with_str("model", vec!["quarter_car".to_string(); rows])
        .with_str("unit", o.unit)
        .build()?)
}

#[derive(Default)]
struct Out {
    est: Vec<String>,
    kind: Vec<String>,
    sensor: Vec<String>,
    lp: Vec<String>,
    speed: Vec<f64>,
    mass: Vec<f64>,
    course: Vec<String>,
    part: Vec<String>,
    metric: Vec<String>,
    mean: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    n: Vec<i64>,
    baseline: Vec<Option<f64>>,
    diff: Vec<Option<f64>>,
    diff_lo: Vec<Option<f64>>,
    diff_hi: Vec<Option<f64>>,
    pct: Vec<Option<f64>>,
    unit: Vec<String>,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run_table(seed: i64, delay: Option<f64>) -> Table {
        Table::builder()
            .with_f64("mass_kg", vec![454.5])
            .with_f64("speed_kmh", vec![40.0])
            .with_str("course", vec!["c".to_string()])
            .with_i64("seed", vec![seed])
            .with_str("part", vec!["segment_2".to_string()])
            .with_str("metric", vec!["detection_delay_s".to_string()])
            .with_opt_f64("value", vec![delay])
            .with_str("unit", vec!["s".to_string()])
            .build()
            .unwrap()
    }

    /// Paired differences against values worked by hand: baseline delays
    /// 10 and 20 s on seeds 0 and 1, the other estimator 12 and 21 s:
    /// differences 2 and 1 (mean 1.5), changes 20 % and 5 % (mean 12.5);
    /// an undetected change (null) is left out of the mean.
    #[test]
    fn differences_are_paired_per_seed() {
        let items = vec![
            ("run@t@ideal@closed@a".to_string(), run_table(0, Some(10.0))),
            ("run@t@ideal@closed@b".to_string(), run_table(1, Some(20.0))),
            ("run@r@ideal@closed@a".to_string(), run_table(0, Some(12.0))),
            ("run@r@ideal@closed@b".to_string(), run_table(1, Some(21.0))),
            ("run@r@ideal@closed@c".to_string(), run_table(2, None)),
        ];
        let p = Params {
            estimators: vec![
                ("t".into(), "count_rule".into()),
                ("r".into(), "rms_corrected".into()),
            ],
            sensors: vec!["ideal".into()],
            baseline: ("t".into(), "ideal".into(), "closed".into()),
        };
        let t = summarise(&p, &Inputs::new(&items)).unwrap();
        let est = t.strs("estimator").unwrap();
        assert_eq!(est[0], "t");
        let r = (0..t.num_rows()).find(|&i| est[i] == "r").unwrap();
        assert_eq!(t.i64s("n_seeds").unwrap()[r], 2);
        assert!((t.f64s("mean").unwrap()[r] - 16.5).abs() < 1e-12);
        assert_eq!(t.opt_f64s("baseline").unwrap()[r], Some(15.0));
        let d = t.opt_f64s("difference").unwrap()[r].unwrap();
        assert!((d - 1.5).abs() < 1e-12, "{d}");
        let c = t.opt_f64s("change_pct").unwrap()[r].unwrap();
        assert!((c - 12.5).abs() < 1e-12, "{c}");
        assert_eq!(t.strs("kind").unwrap()[r], "rms_corrected");
    }
}
