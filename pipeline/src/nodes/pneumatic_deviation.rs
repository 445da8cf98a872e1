//! `pneumatic_deviation`: how far each Tables 4-x cell moves when the
//! linear spring becomes the pneumatic one, over the road seeds, at every
//! volume factor (the volume sweep). One node,
//! `pneumatic_deviation.parquet`, one row per (volume factor, mass, course,
//! part, suspension, metric).
//!
//! For each seed `i` the linear value `l_i` is the `evaluate` node's (same
//! mass, course, seed, part, suspension, metric: the thesis pipeline's own
//! number) and `q_i` the `pneumatic_run` node's; for the switch records
//! (`switch_*`) the linear value is the linear spring's step at the same
//! switch instants, from the same `pneumatic_run` node. Reported:
//! `linear_mean`, `pneumatic_mean`, and the mean over seeds of the paired
//! `deviation_pct = 100 (q_i - l_i) / l_i` with its 95 % interval
//! `x̄ ± t_{0.975,n-1} s/√n` (NaN for one seed), grouped in polars
//! (`Table::group_stats`). On switch rows `damper_energy_j` is the mean
//! energy the damper dissipated over the semi-active pneumatic run, the
//! quantity the switch energy sums stand beside. Cells with `l_i = 0` are
//! left out. The linear runs' `dynamic_load_coefficient` is
//! `kt RMS(tire deflection) / ((ms + mus) g)` of the `evaluate` node's tire
//! deflection RMS, the formula the pneumatic runs use.

use super::pneumatic_run;
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::montecarlo::ci95_half;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The stage.
pub struct PneumaticDeviation;

/// Parameters (everything is in the inputs).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Volume factors, 1 first.
    pub volume_factors: Vec<f64>,
    /// Unsprung mass \[kg\] and tire stiffness \[N/m\] (for the linear
    /// runs' dynamic load coefficient).
    pub unsprung_tire: [f64; 2],
}

/// Output columns and units.
pub const COLUMNS: [(&str, &str); 14] = [
    ("volume_factor", "dead volumes × factor"),
    ("mass_kg", "kg"),
    ("course", "name"),
    ("part", "segment_<i> or whole"),
    ("suspension", "passive or semi_active"),
    ("metric", "name"),
    ("linear_mean", "see unit"),
    ("pneumatic_mean", "see unit"),
    (
        "deviation_pct",
        "% (pneumatic - linear)/linear, mean over seeds",
    ),
    ("deviation_ci95_low", "%"),
    ("deviation_ci95_high", "%"),
    ("n_seeds", "count"),
    (
        "damper_energy_j",
        "J (switch rows: semi-active damper energy)",
    ),
    ("unit", "unit of the means"),
];

/// (factor bits, mass bits, course, seed, part, suspension, metric).
type Cell = (u64, u64, String, i64, String, String, String);

impl Stage for PneumaticDeviation {
    const NAME: &'static str = "pneumatic_deviation";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str = "deviation of every Tables 4-x cell between the linear and the pneumatic spring, per volume factor, with Monte Carlo intervals";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let Some(pn) = &exp.pneumatic else {
            return Ok(());
        };
        let factors = pn.factors();
        let mut inputs = vec![];
        for &m in &exp.sweep.mass_kg {
            for c in &exp.sweep.course {
                for s in exp.sweep.seed.values() {
                    let v = super::evaluate::variant(m, c, s);
                    inputs.push((format!("evaluate@{v}"), dag.get("evaluate", &v)));
                    for &f in &factors {
                        let w = pneumatic_run::variant(f, m, c, s);
                        inputs.push((format!("run@{w}"), dag.get("pneumatic_run", &w)));
                    }
                }
            }
        }
        let p = Params {
            volume_factors: factors,
            unsprung_tire: [
                exp.vehicle.unsprung_mass_kg,
                exp.vehicle.tire_stiffness_n_per_m,
            ],
        };
        dag.add::<PneumaticDeviation>("", &p, inputs)?;
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        Ok(Output::table(deviations(inputs, p.unsprung_tire)?))
    }
}

fn deviations(inputs: &Inputs, unsprung_tire: [f64; 2]) -> Result<Table, NodeError> {
    let [mus, kt] = unsprung_tire;
    let mut units: BTreeMap<String, String> = BTreeMap::new();
    // Linear values of the thesis cells: (mass, course, seed, part, susp, metric).
    let mut lin: BTreeMap<(u64, String, i64, String, String, String), f64> = BTreeMap::new();
    for (_, t) in inputs.all("evaluate") {
        let (m, c, s, pt, su, me, v) = (
            t.f64s("mass_kg")?,
            t.strs("course")?,
            t.i64s("seed")?,
            t.strs("part")?,
            t.strs("suspension")?,
            t.strs("metric")?,
            t.f64s("value")?,
        );
        for i in 0..t.num_rows() {
            let key = (
                m[i].to_bits(),
                c[i].clone(),
                s[i],
                pt[i].clone(),
                su[i].clone(),
                me[i].clone(),
            );
            if me[i] == "tire_deflection_rms" {
                let dlc = kt * v[i] / ((m[i] + mus) * stages::pneumatic::G);
                let mut k = key.clone();
                k.5 = "dynamic_load_coefficient".into();
                lin.insert(k, dlc);
            }
            lin.insert(key, v[i]);
        }
    }
    let mut pneu: BTreeMap<Cell, f64> = BTreeMap::new();
    let mut lin_switch: BTreeMap<Cell, f64> = BTreeMap::new();
    let mut damper: BTreeMap<(u64, u64, String, i64), f64> = BTreeMap::new();
    for (_, t) in inputs.all("run") {
        let (f, m, c, s, pt, su, me, v, mo, u) = (
            t.f64s("volume_factor")?,
            t.f64s("mass_kg")?,
            t.strs("course")?,
            t.i64s("seed")?,
            t.strs("part")?,
            t.strs("suspension")?,
            t.strs("metric")?,
            t.f64s("value")?,
            t.strs("model")?,
            t.strs("unit")?,
        );
        for i in 0..t.num_rows() {
            units.entry(me[i].clone()).or_insert_with(|| u[i].clone());
            let cell = (
                f[i].to_bits(),
                m[i].to_bits(),
                c[i].clone(),
                s[i],
                pt[i].clone(),
                su[i].clone(),
                me[i].clone(),
            );
            if me[i] == "damper_energy_j" && su[i] == "semi_active" {
                damper.insert((f[i].to_bits(), m[i].to_bits(), c[i].clone(), s[i]), v[i]);
            }
            if mo[i] == "linear" {
                lin_switch.insert(cell, v[i]);
            } else {
                pneu.insert(cell, v[i]);
            }
        }
    }
    let mut r = Pairs::default();
    for (cell, &q) in &pneu {
        let (f, m, c, s, pt, su, me) = cell;
        let l = if me.starts_with("switch_") {
            lin_switch.get(cell).copied()
        } else {
            lin.get(&(*m, c.clone(), *s, pt.clone(), su.clone(), me.clone()))
                .copied()
        };
        let Some(l) = l else { continue };
        if l == 0.0 {
            continue;
        }
        r.f.push(f64::from_bits(*f));
        r.m.push(f64::from_bits(*m));
        r.c.push(c.clone());
        r.pt.push(pt.clone());
        r.su.push(su.clone());
        r.me.push(me.clone());
        r.l.push(l);
        r.q.push(q);
        r.d.push(100.0 * (q - l) / l);
        r.e.push(if me.starts_with("switch_") {
            damper.get(&(*f, *m, c.clone(), *s)).copied()
        } else {
            None
        });
    }
    let all = Table::builder()
        .with_f64("volume_factor", r.f)
        .with_f64("mass_kg", r.m)
        .with_str("course", r.c)
        .with_str("part", r.pt)
        .with_str("suspension", r.su)
        .with_str("metric", r.me)
        .with_f64("linear", r.l)
        .with_f64("pneumatic", r.q)
        .with_f64("deviation", r.d)
        .with_opt_f64("damper", r.e)
        .build()?;
    let keys = [
        "volume_factor",
        "mass_kg",
        "course",
        "part",
        "suspension",
        "metric",
    ];
    let sl = all.group_stats(&keys, "linear")?;
    let sq = all.group_stats(&keys, "pneumatic")?;
    let sd = all.group_stats(&keys, "deviation")?;
    let se = all.group_stats(&keys, "damper")?;
    let n = sd.num_rows();
    let (mean, std, cnt) = (sd.f64s("mean")?, sd.f64s("std")?, sd.i64s("n")?);
    let half: Vec<f64> = (0..n).map(|i| ci95_half(std[i], cnt[i])).collect();
    let emean = se.f64s("mean")?;
    let en = se.i64s("n")?;
    let unit: Vec<String> = sd
        .strs("metric")?
        .iter()
        .map(|m| units.get(m).cloned().unwrap_or_default())
        .collect();
    Ok(Table::builder()
        .with_f64("volume_factor", sd.f64s("volume_factor")?.to_vec())
        .with_f64("mass_kg", sd.f64s("mass_kg")?.to_vec())
        .with_str("course", sd.strs("course")?.to_vec())
        .with_str("part", sd.strs("part")?.to_vec())
        .with_str("suspension", sd.strs("suspension")?.to_vec())
        .with_str("metric", sd.strs("metric")?.to_vec())
        .with_f64("linear_mean", sl.f64s("mean")?.to_vec())
        .with_f64("pneumatic_mean", sq.f64s("mean")?.to_vec())
        .with_f64("deviation_pct", mean.to_vec())
        .with_f64(
            "deviation_ci95_low",
            (0..n).map(|i| mean[i] - half[i]).collect(),
        )
        .with_f64(
            "deviation_ci95_high",
            (0..n).map(|i| mean[i] + half[i]).collect(),
        )
        .with_i64("n_seeds", cnt.to_vec())
        .with_opt_f64(
            "damper_energy_j",
            (0..n).map(|i| (en[i] > 0).then_some(emean[i])).collect(),
        )
        .with_str("unit", unit)
        .build()?)
}

#[derive(Default)]
struct Pairs {
    f: Vec<f64>,
    m: Vec<f64>,
    c: Vec<String>,
    pt: Vec<String>,
    su: Vec<String>,
    me: Vec<String>,
    l: Vec<f64>,
    q: Vec<f64>,
    d: Vec<f64>,
    e: Vec<Option<f64>>,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(seed: i64, v: f64) -> Table {
        Table::builder()
            .with_f64("mass_kg", vec![500.0])
            .with_str("course", vec!["r".to_string()])
            .with_i64("seed", vec![seed])
            .with_str("part", vec!["whole".to_string()])
            .with_str("suspension", vec!["passive".to_string()])
            .with_str("metric", vec!["tire_deflection_rms".to_string()])
            .with_f64("value", vec![v])
            .build()
            .unwrap()
    }

    fn run(seed: i64, v: f64) -> Table {
        Table::builder()
            .with_f64("volume_factor", vec![1.0])
            .with_f64("mass_kg", vec![500.0])
            .with_str("course", vec!["r".to_string()])
            .with_i64("seed", vec![seed])
            .with_str("part", vec!["whole".to_string()])
            .with_str("suspension", vec!["passive".to_string()])
            .with_str("metric", vec!["tire_deflection_rms".to_string()])
            .with_f64("value", vec![v])
            .with_str("model", vec!["pneumatic".to_string()])
            .with_str("unit", vec!["m".to_string()])
            .build()
            .unwrap()
    }

    /// Paired deviations against values worked by hand: linear 1.0 and
    /// 2.0, pneumatic 1.1 and 2.4 on seeds 0 and 1: deviations 10 % and
    /// 20 %, mean 15 %, sd 7.071; two seeds give no interval.
    #[test]
    fn deviations_are_paired_per_seed() {
        let items = vec![
            ("evaluate@a".to_string(), eval(0, 1.0)),
            ("evaluate@b".to_string(), eval(1, 2.0)),
            ("run@a".to_string(), run(0, 1.1)),
            ("run@b".to_string(), run(1, 2.4)),
        ];
        let t = deviations(&Inputs::new(&items), [50.0, 2e5]).unwrap();
        assert_eq!(t.num_rows(), 1);
        let d = t.f64s("deviation_pct").unwrap()[0];
        assert!((d - 15.0).abs() < 1e-9, "{d}");
        // Two seeds: no interval (fewer than MIN_SEEDS_FOR_CI).
        assert!(t.f64s("deviation_ci95_high").unwrap()[0].is_nan());
        assert!((t.f64s("linear_mean").unwrap()[0] - 1.5).abs() < 1e-12);
        assert!((t.f64s("pneumatic_mean").unwrap()[0] - 1.75).abs() < 1e-12);
        assert_eq!(t.opt_f64s("damper_energy_j").unwrap()[0], None);
    }
}
