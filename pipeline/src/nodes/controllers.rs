//! `controllers`: every control law of `controllers.laws` against the
//! baseline entry, and the thesis pipeline's lookup table, aggregated over
//! the road seeds. One node per experiment, `controllers.parquet`, one row
//! per (controller, course, mass, part, metric): the one table of what a
//! controller did.
//!
//! For each group the seeds give `x_1..x_n`: `mean`, its 95 % interval
//! `x̄ ± t_{0.975,n-1} s/√n` (`ci95_low`, `ci95_high`; null below three seeds),
//! `min` and `max` over the seeds, and `n_seeds`; `baseline` is the
//! baseline entry's mean of the same group; `improvement_pct` is the mean
//! over seeds of the per-seed paired `100 (b_i - x_i) / b_i` (`b_i` the
//! baseline on the same road), with its own 95 % interval — null where the
//! baseline value is 0 (counts of a passive damper) or where there is no
//! baseline. For the metrics of [`HIGHER_IS_BETTER`] (the minimum
//! tyre load) it is `100 (x_i - b_i) / |b_i|`, so a positive improvement
//! is better than the baseline for every metric. The group-by runs in polars (`Table::group_stats`), as
//! for the thesis tables (`crate::montecarlo`). `comfort` is the
//! ISO 2631-1 Annex C band of the mean weighted RMS (indicative, vertical
//! axis only), on `sprung_accel_weighted_rms` rows.
//!
//! **The thesis' lookup table.** Where the experiment runs the thesis
//! pipeline ([`thesis_rows`]), the semi-active car of every `evaluate` run
//! joins as the entry [`THESIS_ENTRY`] (law `lookup_table`) with the
//! controller metrics of `evaluate` (`nodes::evaluate::CONTROLLER_METRICS`:
//! state switches per part, the time from a segment's start to the
//! segment's class state, the class state itself). Its rows have no
//! baseline: the passive car has no states to compare. The lookup laws of
//! `controllers.laws` carry the same three metrics (`control_run`), so one
//! law has one set of metric names wherever it ran.
//!
//! **Why `min` and `max` columns** (and not an `n_reached` metric): the
//! time to the class state is NaN on a seed whose run never reaches the
//! state. A NaN `max` says exactly that, `min` says how fast the best seed
//! was, and both are worth having for every other metric too (the worst
//! seed's comfort, the largest switch count), in the same row as the mean
//! they qualify. A count metric would say how many seeds reached the state
//! but would be a second row for one question, and only for one metric.
//! `min` leaves NaN seeds out (NaN when every seed is NaN); `max` is NaN
//! as soon as one seed is.

use super::evaluate::CONTROLLER_METRICS;
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::montecarlo::interval;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress};
use crate::table::{Column, ColumnData, Table};
use serde::{Deserialize, Serialize};
use stages::scenario::QUARTER_CORNER;
use std::collections::BTreeMap;

/// The stage.
pub struct Controllers;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// `(name, law)` of every entry, in file order.
    pub entries: Vec<(String, String)>,
    /// The baseline entry.
    pub baseline: String,
}

/// The entry name of the thesis pipeline's semi-active car (the
/// `suspension` of its `evaluate` rows); reserved in `controllers.laws`.
pub use crate::experiment::controllers::THESIS_ENTRY;

/// The law of [`THESIS_ENTRY`].
pub const THESIS_LAW: &str = "lookup_table";

/// Output columns and units.
pub const COLUMNS: [(&str, &str); 20] = [
    ("controller", "entry name"),
    ("law", "law of the entry"),
    ("course", "name"),
    ("mass_kg", "kg"),
    ("part", "segment_<i> or whole"),
    ("metric", "name"),
    ("mean", "see unit"),
    ("ci95_low", "see unit (null: fewer than 3 seeds)"),
    ("ci95_high", "see unit (null: fewer than 3 seeds)"),
    ("min", "see unit; over the seeds with a value"),
    (
        "max",
        "see unit; NaN: some seed has none (e.g. never reached the state)",
    ),
    ("n_seeds", "count"),
    ("baseline", "the baseline entry's mean, see unit"),
    ("improvement_pct", "%"),
    ("improvement_ci95_low", "% (null: fewer than 3 seeds)"),
    ("improvement_ci95_high", "% (null: fewer than 3 seeds)"),
    ("comfort", "ISO 2631-1 band (indicative)"),
    (
        "model",
        "quarter_car, half_car or full_car (the thesis entry: quarter_car)",
    ),
    (
        "corner",
        "wheel on a quarter car, else the car's corner (control_run's corner)",
    ),
    ("unit", "unit of mean"),
];

impl Stage for Controllers {
    const NAME: &'static str = "controllers";
    // 2: improvements of higher-is-better metrics (minimum tyre load) have
    // the sign of "better". 3: `min` and `max` over the seeds; the thesis
    // pipeline's lookup table as the entry `semi_active` (what was
    // `controller.parquet`); the lookup laws' time to the class state.
    // 4: the runs' model and corner as group keys (laws on a car).
    const VERSION: u32 = 4;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str = "every control law against the baseline, and the thesis' lookup table: means, intervals, extremes, paired improvements";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let thesis = if thesis_rows(exp) {
            super::tables::evaluate_inputs(dag)
        } else {
            vec![]
        };
        if exp.controllers.laws.is_empty() && thesis.is_empty() {
            return Ok(());
        }
        let laws = exp
            .controller_laws()
            .map_err(|(f, m)| FieldError::new(f, m))?;
        let mut inputs = vec![];
        for r in super::control_run::runs(exp)? {
            let (m, c, s) = (r.mass_kg, r.course.as_str(), r.seed);
            let v = super::evaluate::variant(m, c, s);
            let node = dag.get(
                "control_run",
                &super::control_run::variant(&r.name, m, c, s),
            );
            inputs.push((format!("run@{}@{v}", r.name), node));
        }
        let mut entries: Vec<(String, String)> = laws
            .iter()
            .map(|(n, l)| (n.clone(), l.law_name().to_string()))
            .collect();
        if !thesis.is_empty() {
            entries.push((THESIS_ENTRY.into(), THESIS_LAW.into()));
        }
        inputs.extend(thesis);
        let p = Params {
            entries,
            baseline: exp.controller_baseline().unwrap_or_default(),
        };
        dag.add::<Controllers>("", &p, inputs)?;
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        Ok(Output::table(summarise(&p, inputs)?))
    }
}

/// Whether the thesis pipeline's lookup table joins the table: always
/// without a `controllers:` section (the table is then the thesis' alone)
/// or without `targets`; with both, only where a target is a thesis stage
/// that runs `evaluate` anyway (`evaluate`, `tables`). So
/// `targets: [controllers]` over a controllers section keeps the thesis'
/// 2 × mass × course × seed runs out, as it keeps its design stages out.
pub fn thesis_rows(exp: &Experiment) -> bool {
    exp.controllers.laws.is_empty()
        || exp.targets.is_empty()
        || exp
            .targets
            .iter()
            .any(|t| t == super::evaluate::Evaluate::NAME || t == super::tables::Tables::NAME)
}

/// The rows of `t` (a `controllers` table) whose `controller` is, or (with
/// `keep = false`) is not, [`THESIS_ENTRY`], in their order.
pub fn rows_of_thesis(t: &Table, keep: bool) -> Result<Table, NodeError> {
    let mask: Vec<bool> = t
        .strs("controller")?
        .iter()
        .map(|c| (c == THESIS_ENTRY) == keep)
        .collect();
    let pick = |d: &ColumnData| -> ColumnData {
        fn sel<T: Clone>(v: &[T], mask: &[bool]) -> Vec<T> {
            v.iter()
                .zip(mask)
                .filter(|(_, k)| **k)
                .map(|(x, _)| x.clone())
                .collect()
        }
        match d {
            ColumnData::F64(v) => ColumnData::F64(sel(v, &mask)),
            ColumnData::OptF64(v) => ColumnData::OptF64(sel(v, &mask)),
            ColumnData::I64(v) => ColumnData::I64(sel(v, &mask)),
            ColumnData::Bool(v) => ColumnData::Bool(sel(v, &mask)),
            ColumnData::Str(v) => ColumnData::Str(sel(v, &mask)),
        }
    };
    Ok(Table::from_columns(
        t.columns()
            .iter()
            .map(|c| Column::new(c.name.clone(), pick(&c.data)))
            .collect(),
    )?)
}

/// The `corner` of a run table that has none (module doc of
/// [`summarise`]'s callers: `mdof_lookup`).
pub const WHOLE_CAR: &str = "car";

/// Metrics where a larger value is better: their improvement is
/// `100 (x - b) / |b|`.
pub const HIGHER_IS_BETTER: [&str; 1] = ["min_tire_load"];

/// Group key: (controller, course, mass bits, part, metric, model,
/// corner).
type Key = (String, String, u64, String, String, String, String);

/// A per-seed row: controller, course, mass bits, seed, part, metric,
/// value, model, corner.
type SeedRow = (
    String,
    String,
    u64,
    i64,
    String,
    String,
    f64,
    String,
    String,
);

pub(crate) fn summarise(p: &Params, inputs: &Inputs) -> Result<Table, NodeError> {
    // Every per-seed row, with its controller; the baseline's values by
    // (course, mass, seed, part, metric).
    let (mut ctl, mut course, mut mass, mut part, mut metric, mut value) =
        (vec![], vec![], vec![], vec![], vec![], vec![]);
    let mut units: BTreeMap<String, String> = BTreeMap::new();
    let (mut model, mut corner) = (vec![], vec![]);
    type BaseKey = (String, u64, i64, String, String, String, String);
    let mut base: BTreeMap<BaseKey, f64> = BTreeMap::new();
    let mut rows: Vec<SeedRow> = vec![];
    for (tag, t) in inputs.all("run") {
        let name = tag.split_once('@').map_or(tag, |(n, _)| n).to_string();
        let (c, m, s, pt, me, v, u) = (
            t.strs("course")?,
            t.f64s("mass_kg")?,
            t.i64s("seed")?,
            t.strs("part")?,
            t.strs("metric")?,
            t.f64s("value")?,
            t.strs("unit")?,
        );
        // A run table without corners (`mdof_lookup_run`'s, whose metrics
        // name their axle) is one of the whole car.
        let mo = t.strs("model")?;
        let co = match t.column("corner") {
            Some(_) => t.strs("corner")?.to_vec(),
            None => vec![WHOLE_CAR.to_string(); t.num_rows()],
        };
        for i in 0..t.num_rows() {
            units.entry(me[i].clone()).or_insert_with(|| u[i].clone());
            if name == p.baseline {
                base.insert(
                    (
                        c[i].clone(),
                        m[i].to_bits(),
                        s[i],
                        pt[i].clone(),
                        me[i].clone(),
                        mo[i].clone(),
                        co[i].clone(),
                    ),
                    v[i],
                );
            }
            rows.push((
                name.clone(),
                c[i].clone(),
                m[i].to_bits(),
                s[i],
                pt[i].clone(),
                me[i].clone(),
                v[i],
                mo[i].clone(),
                co[i].clone(),
            ));
        }
    }
    // The thesis pipeline's semi-active car: its controller metrics.
    let thesis_metrics: Vec<&str> = CONTROLLER_METRICS.iter().map(|m| m.0).collect();
    for (_, t) in inputs.all("evaluate") {
        let (c, m, s, pt, su, me, v, u) = (
            t.strs("course")?,
            t.f64s("mass_kg")?,
            t.i64s("seed")?,
            t.strs("part")?,
            t.strs("suspension")?,
            t.strs("metric")?,
            t.f64s("value")?,
            t.strs("unit")?,
        );
        for i in 0..t.num_rows() {
            if su[i] != THESIS_ENTRY || !thesis_metrics.contains(&me[i].as_str()) {
                continue;
            }
            units.entry(me[i].clone()).or_insert_with(|| u[i].clone());
            rows.push((
                THESIS_ENTRY.to_string(),
                c[i].clone(),
                m[i].to_bits(),
                s[i],
                pt[i].clone(),
                me[i].clone(),
                v[i],
                "quarter_car".to_string(),
                QUARTER_CORNER.to_string(),
            ));
        }
    }
    // Extremes over the seeds: `min` of the values there are, `max` NaN
    // as soon as one seed is NaN (module doc).
    let mut extremes: BTreeMap<Key, (f64, f64)> = BTreeMap::new();
    for (n, c, m, _, pt, me, v, mo, co) in &rows {
        let e = extremes
            .entry((
                n.clone(),
                c.clone(),
                *m,
                pt.clone(),
                me.clone(),
                mo.clone(),
                co.clone(),
            ))
            .or_insert((f64::NAN, f64::NEG_INFINITY));
        e.0 = e.0.min(*v);
        e.1 = if v.is_nan() || e.1.is_nan() {
            f64::NAN
        } else {
            e.1.max(*v)
        };
    }
    let (mut ic, mut icourse, mut imass, mut ipart, mut imetric, mut ival) =
        (vec![], vec![], vec![], vec![], vec![], vec![]);
    let (mut imodel, mut icorner) = (vec![], vec![]);
    for (n, c, m, s, pt, me, v, mo, co) in &rows {
        ctl.push(n.clone());
        course.push(c.clone());
        mass.push(f64::from_bits(*m));
        part.push(pt.clone());
        metric.push(me.clone());
        value.push(*v);
        model.push(mo.clone());
        corner.push(co.clone());
        let bkey = (
            c.clone(),
            *m,
            *s,
            pt.clone(),
            me.clone(),
            mo.clone(),
            co.clone(),
        );
        if n != THESIS_ENTRY
            && let Some(&b) = base.get(&bkey)
            && b != 0.0
        {
            ic.push(n.clone());
            icourse.push(c.clone());
            imass.push(f64::from_bits(*m));
            ipart.push(pt.clone());
            imetric.push(me.clone());
            imodel.push(mo.clone());
            icorner.push(co.clone());
            ival.push(if HIGHER_IS_BETTER.contains(&me.as_str()) {
                100.0 * (v - b) / b.abs()
            } else {
                100.0 * (b - v) / b
            });
        }
    }
    let keys = [
        "controller",
        "course",
        "mass_kg",
        "part",
        "metric",
        "model",
        "corner",
    ];
    let all = Table::builder()
        .with_str("controller", ctl)
        .with_str("course", course)
        .with_f64("mass_kg", mass)
        .with_str("part", part)
        .with_str("metric", metric)
        .with_str("model", model)
        .with_str("corner", corner)
        .with_f64("value", value)
        .build()?;
    let imp = Table::builder()
        .with_str("controller", ic)
        .with_str("course", icourse)
        .with_f64("mass_kg", imass)
        .with_str("part", ipart)
        .with_str("metric", imetric)
        .with_str("model", imodel)
        .with_str("corner", icorner)
        .with_f64("improvement", ival)
        .build()?;
    let stats = all.group_stats(&keys, "value")?;
    let istats = imp.group_stats(&keys, "improvement")?;
    let key_of = |t: &Table, i: usize| -> Result<Key, NodeError> {
        Ok((
            t.strs("controller")?[i].clone(),
            t.strs("course")?[i].clone(),
            t.f64s("mass_kg")?[i].to_bits(),
            t.strs("part")?[i].clone(),
            t.strs("metric")?[i].clone(),
            t.strs("model")?[i].clone(),
            t.strs("corner")?[i].clone(),
        ))
    };
    let mut ilookup: BTreeMap<Key, (f64, f64, i64)> = BTreeMap::new();
    for i in 0..istats.num_rows() {
        let (mean, sd, n) = (
            istats.f64s("mean")?[i],
            istats.f64s("std")?[i],
            istats.i64s("n")?[i],
        );
        ilookup.insert(key_of(&istats, i)?, (mean, sd, n));
    }
    let mut means: BTreeMap<Key, f64> = BTreeMap::new();
    for i in 0..stats.num_rows() {
        means.insert(key_of(&stats, i)?, stats.f64s("mean")?[i]);
    }
    // Rows in file order of the controllers, then the group order.
    let order: BTreeMap<&str, usize> = p
        .entries
        .iter()
        .enumerate()
        .map(|(i, (n, _))| (n.as_str(), i))
        .collect();
    let mut idx: Vec<usize> = (0..stats.num_rows()).collect();
    let sc = stats.strs("controller")?;
    idx.sort_by_key(|&i| (order.get(sc[i].as_str()).copied().unwrap_or(usize::MAX), i));
    let law_of: BTreeMap<&str, &str> = p
        .entries
        .iter()
        .map(|(n, l)| (n.as_str(), l.as_str()))
        .collect();
    let mut out = Out::default();
    for i in idx {
        let k = key_of(&stats, i)?;
        let (mean, sd, n) = (
            stats.f64s("mean")?[i],
            stats.f64s("std")?[i],
            stats.i64s("n")?[i],
        );
        let ci = interval(mean, sd, n);
        let bkey = (
            p.baseline.clone(),
            k.1.clone(),
            k.2,
            k.3.clone(),
            k.4.clone(),
            k.5.clone(),
            k.6.clone(),
        );
        let imp = ilookup.get(&k).copied();
        let (mn, mx) = extremes.get(&k).copied().unwrap_or((f64::NAN, f64::NAN));
        out.controller.push(k.0.clone());
        out.law
            .push(law_of.get(k.0.as_str()).copied().unwrap_or("").to_string());
        out.course.push(k.1.clone());
        out.mass.push(f64::from_bits(k.2));
        out.part.push(k.3.clone());
        out.comfort.push(if k.4 == "sprung_accel_weighted_rms" {
            stages::comfort::comfort_label(mean)
        } else {
            String::new()
        });
        out.unit.push(units.get(&k.4).cloned().unwrap_or_default());
        out.metric.push(k.4);
        out.model.push(k.5);
        out.corner.push(k.6);
        out.mean.push(mean);
        out.lo.push(ci.0);
        out.hi.push(ci.1);
        out.n.push(n);
        out.min.push(mn);
        out.max.push(mx);
        out.baseline.push(if k.0 == THESIS_ENTRY {
            None
        } else {
            means.get(&bkey).copied()
        });
        out.imp.push(imp.map(|x| x.0));
        let imp_ci = imp.map(|x| interval(x.0, x.1, x.2));
        out.imp_lo.push(imp_ci.and_then(|c| c.0));
        out.imp_hi.push(imp_ci.and_then(|c| c.1));
    }
    Ok(Table::builder()
        .with_str("controller", out.controller)
        .with_str("law", out.law)
        .with_str("course", out.course)
        .with_f64("mass_kg", out.mass)
        .with_str("part", out.part)
        .with_str("metric", out.metric)
        .with_f64("mean", out.mean)
        .with_opt_f64("ci95_low", out.lo)
        .with_opt_f64("ci95_high", out.hi)
        .with_f64("min", out.min)
        .with_f64("max", out.max)
        .with_i64("n_seeds", out.n)
        .with_opt_f64("baseline", out.baseline)
        .with_opt_f64("improvement_pct", out.imp)
        .with_opt_f64("improvement_ci95_low", out.imp_lo)
        .with_opt_f64("improvement_ci95_high", out.imp_hi)
        .with_str("comfort", out.comfort)
        .with_str("model", out.model)
        .with_str("corner", out.corner)
        .with_str("unit", out.unit)
        .build()?)
}

#[derive(Default)]
struct Out {
    controller: Vec<String>,
    law: Vec<String>,
    course: Vec<String>,
    mass: Vec<f64>,
    part: Vec<String>,
    metric: Vec<String>,
    mean: Vec<f64>,
    lo: Vec<Option<f64>>,
    hi: Vec<Option<f64>>,
    min: Vec<f64>,
    max: Vec<f64>,
    n: Vec<i64>,
    baseline: Vec<Option<f64>>,
    imp: Vec<Option<f64>>,
    imp_lo: Vec<Option<f64>>,
    imp_hi: Vec<Option<f64>>,
    comfort: Vec<String>,
    model: Vec<String>,
    corner: Vec<String>,
    unit: Vec<String>,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One seed's weighted RMS on each corner of a car.
    fn car_table(seed: i64, aw: [f64; 2]) -> Table {
        Table::builder()
            .with_f64("mass_kg", vec![2018.0; 2])
            .with_str("course", vec!["r".to_string(); 2])
            .with_i64("seed", vec![seed; 2])
            .with_str("part", vec!["whole".to_string(); 2])
            .with_str("metric", vec!["sprung_accel_weighted_rms".to_string(); 2])
            .with_f64("value", aw.to_vec())
            .with_str("model", vec!["full_car".to_string(); 2])
            .with_str("corner", vec!["LF".to_string(), "RR".to_string()])
            .with_str("unit", vec!["m/s²".to_string(); 2])
            .build()
            .unwrap()
    }

    /// On a car each corner is its own group, paired with the baseline's
    /// same corner on the same seed: a law 10 % better at the front left
    /// and 50 % worse at the rear right is not averaged into one number.
    #[test]
    fn a_car_pairs_corner_with_corner() {
        let items = vec![
            ("run@base@a".to_string(), car_table(0, [1.0, 2.0])),
            ("run@base@b".to_string(), car_table(1, [2.0, 4.0])),
            ("run@law@a".to_string(), car_table(0, [0.9, 3.0])),
            ("run@law@b".to_string(), car_table(1, [1.8, 6.0])),
        ];
        let p = Params {
            entries: vec![
                ("base".into(), "passive".into()),
                ("law".into(), "sh_add".into()),
            ],
            baseline: "base".into(),
        };
        let t = summarise(&p, &Inputs::new(&items)).unwrap();
        let (ctl, corner) = (t.strs("controller").unwrap(), t.strs("corner").unwrap());
        let imp = t.opt_f64s("improvement_pct").unwrap();
        let at = |c: &str, k: &str| {
            (0..t.num_rows())
                .find(|&i| ctl[i] == c && corner[i] == k)
                .unwrap()
        };
        assert_eq!(t.num_rows(), 4);
        let (lf, rr) = (at("law", "LF"), at("law", "RR"));
        assert!((imp[lf].unwrap() - 10.0).abs() < 1e-9, "{:?}", imp[lf]);
        assert!((imp[rr].unwrap() + 50.0).abs() < 1e-9, "{:?}", imp[rr]);
        assert_eq!(t.strs("model").unwrap()[lf], "full_car");
        assert_eq!(t.opt_f64s("baseline").unwrap()[rr], Some(3.0));
    }

    fn run_table(seed: i64, aw: f64, count: f64) -> Table {
        Table::builder()
            .with_f64("mass_kg", vec![400.0; 2])
            .with_str("course", vec!["r".to_string(); 2])
            .with_i64("seed", vec![seed; 2])
            .with_str("part", vec!["whole".to_string(); 2])
            .with_str(
                "metric",
                vec![
                    "sprung_accel_weighted_rms".to_string(),
                    "stiffness_switches".to_string(),
                ],
            )
            .with_f64("value", vec![aw, count])
            .with_str("model", vec!["quarter_car".to_string(); 2])
            .with_str("corner", vec![QUARTER_CORNER.to_string(); 2])
            .with_str("unit", vec!["m/s²".to_string(), "count".to_string()])
            .build()
            .unwrap()
    }

    /// Paired improvements against values worked by hand: baseline aw
    /// 1.0 and 2.0 on seeds 0 and 1, the law 0.9 and 1.5: per-seed
    /// improvements 10 % and 25 %, mean 17.5 %; two seeds give no interval.
    #[test]
    fn improvements_are_paired_per_seed() {
        let items = vec![
            ("run@base@a".to_string(), run_table(0, 1.0, 0.0)),
            ("run@base@b".to_string(), run_table(1, 2.0, 0.0)),
            ("run@sky@a".to_string(), run_table(0, 0.9, 3.0)),
            ("run@sky@b".to_string(), run_table(1, 1.5, 5.0)),
        ];
        let p = Params {
            entries: vec![
                ("base".into(), "passive".into()),
                ("sky".into(), "skyhook_on_off".into()),
            ],
            baseline: "base".into(),
        };
        let t = summarise(&p, &Inputs::new(&items)).unwrap();
        let ctl = t.strs("controller").unwrap();
        let met = t.strs("metric").unwrap();
        let row = (0..t.num_rows())
            .find(|&i| ctl[i] == "sky" && met[i] == "sprung_accel_weighted_rms")
            .unwrap();
        let imp = t.opt_f64s("improvement_pct").unwrap()[row].unwrap();
        assert!((imp - 17.5).abs() < 1e-12, "{imp}");
        // Two seeds: no interval (fewer than MIN_SEEDS_FOR_CI).
        let hi = t.opt_f64s("improvement_ci95_high").unwrap()[row];
        assert_eq!(hi, None);
        assert_eq!(t.opt_f64s("baseline").unwrap()[row], Some(1.5));
        assert!((t.f64s("mean").unwrap()[row] - 1.2).abs() < 1e-12);
        assert_eq!(t.strs("law").unwrap()[row], "skyhook_on_off");
        assert!(t.strs("comfort").unwrap()[row].contains("indicative"));
        // A count the baseline never has: no improvement, but a mean.
        let row = (0..t.num_rows())
            .find(|&i| ctl[i] == "sky" && met[i] == "stiffness_switches")
            .unwrap();
        assert_eq!(t.opt_f64s("improvement_pct").unwrap()[row], None);
        assert_eq!(t.f64s("mean").unwrap()[row], 4.0);
        // File order: the baseline's rows first.
        assert_eq!(ctl[0], "base");
        // Extremes over the two seeds.
        assert_eq!(t.f64s("min").unwrap()[row], 3.0);
        assert_eq!(t.f64s("max").unwrap()[row], 5.0);
    }

    /// Which rows the node reads: the thesis' runs without a section, both
    /// without targets or with a thesis target, the laws' alone under
    /// `targets: [controllers]`.
    #[test]
    fn the_thesis_rows_join_where_the_thesis_pipeline_runs() {
        let laws = "controllers:\n  laws:\n    - {name: p, law: passive, cs_ns_per_m: 3000}\n    - {name: s, law: skyhook_on_off}\n";
        let roles = |text: &str| -> (usize, usize) {
            let exp = Experiment::parse(text, std::path::Path::new("t.yaml")).unwrap();
            let d = crate::nodes::build(&exp).unwrap();
            let n = &d.nodes[d.by_label("controllers").unwrap()];
            let count = |r: &str| n.inputs.iter().filter(|(x, _)| x.starts_with(r)).count();
            (count("evaluate@"), count("run@"))
        };
        assert_eq!(roles("name: t\n"), (180, 0));
        assert_eq!(roles(&format!("name: t\n{laws}")), (180, 2 * 3 * 3 * 20));
        assert_eq!(
            roles(&format!("name: t\ntargets: [controllers]\n{laws}")),
            (0, 2 * 3 * 3 * 20)
        );
        assert_eq!(
            roles(&format!("name: t\ntargets: [tables, controllers]\n{laws}")),
            (180, 2 * 3 * 3 * 20)
        );
    }

    /// An `evaluate` table of one seed: the semi-active car's switches
    /// over the whole course and its time to the class state on segment 1,
    /// and a passive row that must stay out.
    fn evaluate_table(seed: i64, switches: f64, time_s: f64) -> Table {
        Table::builder()
            .with_f64("mass_kg", vec![504.5; 3])
            .with_str("course", vec!["c".to_string(); 3])
            .with_i64("seed", vec![seed; 3])
            .with_str("part", ["whole", "segment_1", "whole"])
            .with_str("suspension", ["semi_active", "semi_active", "passive"])
            .with_str(
                "metric",
                ["switches", "time_to_class_state_s", "sprung_accel_rms"],
            )
            .with_f64("value", vec![switches, time_s, 1.0])
            .with_str("model", vec!["quarter_car".to_string(); 3])
            .with_str("unit", ["count", "s", "m/s²"])
            .build()
            .unwrap()
    }

    /// The thesis' lookup table beside a law: its rows come last, without
    /// a baseline; by hand: switches {4, 8} → mean 6, min 4, max 8; time
    /// to the class state {2.5, never} → min 2.5, max NaN, mean NaN.
    #[test]
    fn thesis_rows_join_with_extremes() {
        let items = vec![
            ("run@base@a".to_string(), run_table(0, 1.0, 0.0)),
            ("run@base@b".to_string(), run_table(1, 2.0, 0.0)),
            ("evaluate@a".to_string(), evaluate_table(0, 4.0, 2.5)),
            ("evaluate@b".to_string(), evaluate_table(1, 8.0, f64::NAN)),
        ];
        let p = Params {
            entries: vec![
                ("base".into(), "passive".into()),
                (THESIS_ENTRY.into(), THESIS_LAW.into()),
            ],
            baseline: "base".into(),
        };
        let t = summarise(&p, &Inputs::new(&items)).unwrap();
        let ctl = t.strs("controller").unwrap();
        let met = t.strs("metric").unwrap();
        let thesis: Vec<usize> = (0..t.num_rows())
            .filter(|&i| ctl[i] == THESIS_ENTRY)
            .collect();
        assert_eq!(thesis.len(), 2, "passive evaluate rows stay out");
        assert!(
            thesis.iter().all(|&i| i >= t.num_rows() - 2),
            "after the laws"
        );
        let (mean, mn, mx) = (
            t.f64s("mean").unwrap(),
            t.f64s("min").unwrap(),
            t.f64s("max").unwrap(),
        );
        let sw = *thesis.iter().find(|&&i| met[i] == "switches").unwrap();
        assert_eq!((mean[sw], mn[sw], mx[sw]), (6.0, 4.0, 8.0));
        assert_eq!(t.strs("law").unwrap()[sw], "lookup_table");
        assert_eq!(t.strs("unit").unwrap()[sw], "count");
        assert_eq!(t.opt_f64s("baseline").unwrap()[sw], None);
        assert_eq!(t.opt_f64s("improvement_pct").unwrap()[sw], None);
        let tt = *thesis
            .iter()
            .find(|&&i| met[i] == "time_to_class_state_s")
            .unwrap();
        assert_eq!(mn[tt], 2.5);
        assert!(mx[tt].is_nan() && mean[tt].is_nan());
        assert_eq!(t.i64s("n_seeds").unwrap()[tt], 2);
        // Split again by entry.
        assert_eq!(rows_of_thesis(&t, true).unwrap().num_rows(), 2);
        assert_eq!(
            rows_of_thesis(&t, false).unwrap().num_rows(),
            t.num_rows() - 2
        );
    }
}
