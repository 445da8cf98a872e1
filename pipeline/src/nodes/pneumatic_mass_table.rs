//! `pneumatic_mass_table`: a lookup table with the sprung mass as an input
//! against a single-mass table, on the same roads. One node,
//! `pneumatic_mass_table.parquet`, one row per (mass, course, part, metric).
//!
//! The tables are those of `pneumatic_pareto` (the constrained GA): the
//! **single** table is designed at the nominal mass and is reachable at
//! every load; the **mass-scheduled** controller holds one table per sweep
//! mass (`load_<m>kg`, each designed and thresholded at its load, reachable
//! there) and uses the one whose mass is nearest the load estimate read
//! from the chamber pressures at rest (`(p1 A1 - p2 A2 - pa Ar)/g`, the
//! spring as its own load cell). Both run through the thesis' `evaluate`
//! stage (linear car, same controller settings, same road and seed); those
//! nodes are added here as the variants `evaluate/pneumatic_single_<run>`
//! and `evaluate/pneumatic_load_<run>` (the thesis' keys do not move).
//!
//! The load estimate's error is Gaussian with the standard deviation
//! `σ_m = sqrt((A1 σp)² + (A2 σp)² + (Ar σp)²)/g` of independent pressure
//! sensors (`pneumatic.pressure_sensor_sd_pa`;
//! `DualChamberSpring::load_estimate_sd`), so the controller picks another
//! load's table with probability
//! `P = ½ erfc(d₊/(√2 σ_m)) + ½ erfc(d₋/(√2 σ_m))`, `d±` the half-gaps to
//! the neighbouring table masses (0 where there is none):
//! `wrong_table_probability`. The runs use the table of the true load,
//! which is the controller's choice with probability `1 - P`.
//!
//! Per row, over the seeds `i` (semi-active values `s_i` single, `l_i`
//! scheduled, `p_i` passive, the same road): the means, each table's
//! improvement over passive `100 (p_i - x_i)/p_i` and the paired gain of
//! the scheduled table `100 (s_i - l_i)/s_i` (positive: the mass input
//! helps), each a mean with its 95 % Student-t interval
//! `x̄ ± t_{0.975,n-1} s/√n` (NaN for one seed). Metrics: the five RMS
//! metrics of Tables 4-x and the dynamic load coefficient
//! `kt RMS(tire deflection)/((ms + mus) g)` (road holding for trucks).

use super::common::mass_tag;
use super::pneumatic_pareto::{self, tables};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::montecarlo::ci95_half;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress, tagged};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::pneumatic::{DualChamberSpring, SpringParams};
use std::collections::BTreeMap;

/// The stage.
pub struct PneumaticMassTable;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// The spring (for the load estimate's error).
    pub spring: SpringParams,
    /// Pressure sensor standard deviation \[Pa\].
    pub sensor_sd_pa: f64,
    /// The table masses \[kg\] (the sweep's).
    pub masses: Vec<f64>,
    /// Unsprung mass \[kg\] and tire stiffness \[N/m\] (dynamic load
    /// coefficient).
    pub unsprung_tire: [f64; 2],
}

/// Output columns and units.
pub const COLUMNS: [(&str, &str); 20] = [
    ("mass_kg", "kg"),
    ("course", "name"),
    ("part", "segment_<i> or whole"),
    ("metric", "name"),
    ("passive_mean", "see unit"),
    ("single_mean", "see unit (single-mass table)"),
    ("scheduled_mean", "see unit (mass-scheduled table)"),
    ("single_improvement_pct", "% over passive, mean over seeds"),
    ("single_improvement_ci95_low", "%"),
    ("single_improvement_ci95_high", "%"),
    (
        "scheduled_improvement_pct",
        "% over passive, mean over seeds",
    ),
    ("scheduled_improvement_ci95_low", "%"),
    ("scheduled_improvement_ci95_high", "%"),
    (
        "scheduled_gain_pct",
        "% (single - scheduled)/single, paired, mean over seeds",
    ),
    ("scheduled_gain_ci95_low", "%"),
    ("scheduled_gain_ci95_high", "%"),
    ("n_seeds", "count"),
    ("load_estimate_sd_kg", "kg"),
    ("wrong_table_probability", "probability"),
    ("unit", "unit of the means"),
];

/// `erfc(x)` by the Chebyshev fit of Press et al., *Numerical Recipes*
/// (2nd ed., §6.2, `erfcc`): fractional error below 1.2e-7 everywhere.
pub fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 { r } else { 2.0 - r }
}

/// Probability (module doc) that a Gaussian load estimate of standard
/// deviation `sd` \[kg\] about `masses[i]` lies nearer another table mass.
pub fn wrong_table_probability(masses: &[f64], i: usize, sd: f64) -> f64 {
    let m = masses[i];
    let tail = |gap: f64| {
        if sd > 0.0 {
            0.5 * erfc(0.5 * gap / (std::f64::consts::SQRT_2 * sd))
        } else {
            0.0
        }
    };
    let up = masses
        .iter()
        .filter(|&&x| x > m)
        .fold(f64::INFINITY, |a, &x| a.min(x - m));
    let down = masses
        .iter()
        .filter(|&&x| x < m)
        .fold(f64::INFINITY, |a, &x| a.min(m - x));
    [up, down]
        .into_iter()
        .filter(|g| g.is_finite())
        .map(tail)
        .sum()
}

/// The evaluate variant of one run of table `which` (`single` or `load`).
fn run_variant(which: &str, m: f64, course: &str, seed: u64) -> String {
    format!(
        "pneumatic_{which}_{}",
        super::evaluate::variant(m, course, seed)
    )
}

impl Stage for PneumaticMassTable {
    const NAME: &'static str = "pneumatic_mass_table";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str = "lookup table with the sprung mass as an input against a single-mass table on the same roads, paired intervals";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let Some(pn) = &exp.pneumatic else {
            return Ok(());
        };
        if pn.ga.is_none() {
            return Ok(());
        }
        let single = pneumatic_pareto::variant(&tables(exp)[0].0);
        let mut inputs = vec![];
        for &m in &exp.sweep.mass_kg {
            let load = pneumatic_pareto::variant(&format!("load_{}", mass_tag(m)));
            for c in &exp.sweep.course {
                for s in exp.sweep.seed.values() {
                    let road = dag.get("road", &super::road::variant(c, s));
                    let p = super::evaluate::params_of(exp, m, c, s);
                    for (which, table) in [("single", &single), ("load", &load)] {
                        let v = run_variant(which, m, c, s);
                        let i = dag.add::<super::evaluate::Evaluate>(
                            v.clone(),
                            &p,
                            vec![
                                ("road".into(), road),
                                ("selection".into(), dag.get("selection", table)),
                                ("thresholds".into(), dag.get("thresholds", table)),
                            ],
                        )?;
                        inputs.push((tagged(which, &v), i));
                    }
                }
            }
        }
        let p = Params {
            spring: pn.params(1.0),
            sensor_sd_pa: pn.pressure_sensor_sd_pa,
            masses: exp.sweep.mass_kg.clone(),
            unsprung_tire: [
                exp.vehicle.unsprung_mass_kg,
                exp.vehicle.tire_stiffness_n_per_m,
            ],
        };
        dag.add::<PneumaticMassTable>("", &p, inputs)?;
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let sd = DualChamberSpring::new(p.spring)?.load_estimate_sd(
            p.sensor_sd_pa,
            p.sensor_sd_pa,
            p.sensor_sd_pa,
        );
        Ok(Output::table(compare(inputs, &p, sd)?))
    }
}

/// (mass bits, course, part, metric) → seed → value.
type Cells = BTreeMap<(u64, String, String, String), BTreeMap<i64, f64>>;

/// Semi-active (and passive) values of the `evaluate` tables of `role`,
/// with the dynamic load coefficient added.
fn collect(
    inputs: &Inputs,
    role: &str,
    [mus, kt]: [f64; 2],
    units: &mut BTreeMap<String, String>,
) -> Result<(Cells, Cells), NodeError> {
    let (mut semi, mut passive) = (Cells::new(), Cells::new());
    for (_, t) in inputs.all(role) {
        let (m, c, s, pt, su, me, v, u) = (
            t.f64s("mass_kg")?,
            t.strs("course")?,
            t.i64s("seed")?,
            t.strs("part")?,
            t.strs("suspension")?,
            t.strs("metric")?,
            t.f64s("value")?,
            t.strs("unit")?,
        );
        for i in 0..t.num_rows() {
            if !stages::evaluation::METRICS
                .iter()
                .any(|(name, _)| *name == me[i])
            {
                continue;
            }
            let into = if su[i] == "passive" {
                &mut passive
            } else {
                &mut semi
            };
            let key = (m[i].to_bits(), c[i].clone(), pt[i].clone(), me[i].clone());
            into.entry(key.clone()).or_default().insert(s[i], v[i]);
            units.insert(me[i].clone(), u[i].clone());
            if me[i] == "tire_deflection_rms" {
                let dlc = kt * v[i] / ((m[i] + mus) * stages::pneumatic::G);
                let mut k = key;
                k.3 = "dynamic_load_coefficient".into();
                into.entry(k).or_default().insert(s[i], dlc);
            }
        }
    }
    units.insert("dynamic_load_coefficient".into(), "dimensionless".into());
    Ok((semi, passive))
}

/// Mean and 95 % half-width of `x`.
fn mean_ci(x: &[f64]) -> (f64, f64) {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    let sd = if n > 1 {
        (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
    } else {
        f64::NAN
    };
    (mean, ci95_half(sd, n as i64))
}

/// The comparison table (module doc).
fn compare(inputs: &Inputs, p: &Params, sd: f64) -> Result<Table, NodeError> {
    let mut units = BTreeMap::new();
    let (single, passive) = collect(inputs, "single", p.unsprung_tire, &mut units)?;
    let (load, _) = collect(inputs, "load", p.unsprung_tire, &mut units)?;
    let mut cols: BTreeMap<&str, Vec<f64>> = BTreeMap::new();
    let (mut course, mut part, mut metric, mut unit, mut n_seeds) =
        (vec![], vec![], vec![], vec![], vec![]);
    for (key, s) in &single {
        let (Some(l), Some(pa)) = (load.get(key), passive.get(key)) else {
            return Err(NodeError::Other(format!(
                "{key:?}: no mass-scheduled or passive run on the same road"
            )));
        };
        let mut xs = (vec![], vec![], vec![], vec![], vec![], vec![]);
        for (seed, &sv) in s {
            let (Some(&lv), Some(&pv)) = (l.get(seed), pa.get(seed)) else {
                return Err(NodeError::Other(format!("{key:?}: seed {seed} unpaired")));
            };
            xs.0.push(pv);
            xs.1.push(sv);
            xs.2.push(lv);
            xs.3.push(100.0 * (pv - sv) / pv);
            xs.4.push(100.0 * (pv - lv) / pv);
            xs.5.push(100.0 * (sv - lv) / sv);
        }
        let mass = f64::from_bits(key.0);
        let i = p
            .masses
            .iter()
            .position(|&x| x == mass)
            .ok_or_else(|| NodeError::Other(format!("{mass} kg is not a table mass")))?;
        let mut push = |name: &'static str, v: f64| cols.entry(name).or_default().push(v);
        push("mass_kg", mass);
        push("passive_mean", mean_ci(&xs.0).0);
        push("single_mean", mean_ci(&xs.1).0);
        push("scheduled_mean", mean_ci(&xs.2).0);
        for (name, x) in [
            ("single_improvement", &xs.3),
            ("scheduled_improvement", &xs.4),
            ("scheduled_gain", &xs.5),
        ] {
            let (m, h) = mean_ci(x);
            let [a, b, c]: [&'static str; 3] = match name {
                "single_improvement" => [
                    "single_improvement_pct",
                    "single_improvement_ci95_low",
                    "single_improvement_ci95_high",
                ],
                "scheduled_improvement" => [
                    "scheduled_improvement_pct",
                    "scheduled_improvement_ci95_low",
                    "scheduled_improvement_ci95_high",
                ],
                _ => [
                    "scheduled_gain_pct",
                    "scheduled_gain_ci95_low",
                    "scheduled_gain_ci95_high",
                ],
            };
            push(a, m);
            push(b, m - h);
            push(c, m + h);
        }
        push("load_estimate_sd_kg", sd);
        push(
            "wrong_table_probability",
            wrong_table_probability(&p.masses, i, sd),
        );
        course.push(key.1.clone());
        part.push(key.2.clone());
        metric.push(key.3.clone());
        unit.push(units.get(&key.3).cloned().unwrap_or_default());
        n_seeds.push(s.len() as i64);
    }
    let mut b = Table::builder();
    for (name, _) in COLUMNS {
        b = match name {
            "course" => b.with_str(name, course.clone()),
            "part" => b.with_str(name, part.clone()),
            "metric" => b.with_str(name, metric.clone()),
            "unit" => b.with_str(name, unit.clone()),
            "n_seeds" => b.with_i64(name, n_seeds.clone()),
            _ => b.with_f64(name, cols.remove(name).unwrap_or_default()),
        };
    }
    Ok(b.build()?)
}

/// The designs of a `selection` table (scope `all_masses`): `(class, ks,
/// cs)` in D, C, B, A order.
fn table_designs(t: &Table) -> Result<Vec<(String, f64, f64)>, NodeError> {
    let d = super::common::designs_from(t)?;
    Ok(["D", "C", "B", "A"]
        .iter()
        .zip(d)
        .map(|(c, s)| (c.to_string(), s.ks(), s.cs()))
        .collect())
}

/// The metrics `pneumatic.md` shows, with their headings.
const SHOWN: [(&str, &str); 4] = [
    ("sprung_accel_rms", "RMS accel."),
    ("sprung_accel_weighted_rms", "weighted accel."),
    ("suspension_deflection_rms", "stroke RMS"),
    ("dynamic_load_coefficient", "DLC"),
];

/// The `pneumatic.md` section of the constrained GA and the mass-scheduled
/// table: each table's designs (`selections`: table name and its
/// `selection/pneumatic_<table>` output), then per mass and course the
/// whole-course improvement over passive of both tables and the paired gain.
pub fn markdown(
    md: &mut String,
    t: &Table,
    selections: &[(&str, &Table)],
) -> Result<(), NodeError> {
    use std::fmt::Write;
    let _ = writeln!(
        md,
        "## Constrained GA and a lookup table with the sprung mass as an input\n\nNSGA-II with the spring's reach (and, if asked, the EU 96/53/EC body mode) as a constraint (constrained domination). `single`: the table designed at the nominal mass, reachable at every load; `load_<m>kg`: the table designed at that load, reachable there, picked by the load estimate from the chamber pressures at rest.\n\n| table | D [N/m, N·s/m] | C | B | A |\n|---|---|---|---|---|"
    );
    for (name, s) in selections {
        let d = table_designs(s)?;
        let cells: Vec<String> = d
            .iter()
            .map(|(_, k, c)| format!("{k:.0}, {c:.0}"))
            .collect();
        let _ = writeln!(md, "| {name} | {} |", cells.join(" | "));
    }
    let (m, c, pt, me) = (
        t.f64s("mass_kg")?,
        t.strs("course")?,
        t.strs("part")?,
        t.strs("metric")?,
    );
    let g = |col: &str| t.f64s(col);
    let (si, sl, sh) = (
        g("single_improvement_pct")?,
        g("single_improvement_ci95_low")?,
        g("single_improvement_ci95_high")?,
    );
    let (li, ll, lh) = (
        g("scheduled_improvement_pct")?,
        g("scheduled_improvement_ci95_low")?,
        g("scheduled_improvement_ci95_high")?,
    );
    let (gi, gl, gh) = (
        g("scheduled_gain_pct")?,
        g("scheduled_gain_ci95_low")?,
        g("scheduled_gain_ci95_high")?,
    );
    let (sd, wrong) = (g("load_estimate_sd_kg")?, g("wrong_table_probability")?);
    if let (Some(s), Some(w)) = (sd.first(), wrong.iter().copied().reduce(f64::max)) {
        let _ = writeln!(
            md,
            "\nLoad estimate ± {s:.1} kg (1 σ, pressure sensors); probability of picking another load's table at most {w:.3e}.\n"
        );
    }
    let _ = writeln!(
        md,
        "Whole course, semi-active, mean over seeds with 95 % interval [%]: improvement over passive with the single table / with the mass-scheduled table / paired gain of the scheduled table over the single one (positive: the mass input helps).\n\n| mass [kg] | course | metric | single | scheduled | gain |\n|---|---|---|---|---|---|"
    );
    for (metric, head) in SHOWN {
        for i in 0..t.num_rows() {
            if pt[i] != "whole" || me[i] != metric {
                continue;
            }
            let _ = writeln!(
                md,
                "| {} | {} | {head} | {:+.2} [{:+.2}, {:+.2}] | {:+.2} [{:+.2}, {:+.2}] | {:+.2} [{:+.2}, {:+.2}] |",
                m[i], c[i], si[i], sl[i], sh[i], li[i], ll[i], lh[i], gi[i], gl[i], gh[i]
            );
        }
    }
    md.push('\n');
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `erfc` against tabulated values (Abramowitz & Stegun Table 7.1):
    /// erfc(0) = 1, erfc(1) = 0.157299207, erfc(2) = 0.004677735,
    /// erfc(-1) = 1.842700793; relative 2e-7.
    #[test]
    fn erfc_matches_the_table() {
        for (x, want) in [
            (0.0, 1.0),
            (1.0, 0.157_299_207),
            (2.0, 0.004_677_735),
            (-1.0, 1.842_700_793),
        ] {
            assert!(((erfc(x) - want) / want).abs() < 2e-7, "{x}: {}", erfc(x));
        }
    }

    /// A table mass with neighbours 1.96 σ·2 away on both sides is
    /// mistaken with probability 2 · 0.025 = 0.05 (the normal quantile);
    /// one neighbour gives half that; no neighbour, or σ = 0, gives 0.
    #[test]
    fn wrong_table_probability_is_the_normal_tail() {
        let sd = 10.0;
        let gap = 2.0 * 1.959_963_985 * sd;
        let m = [100.0, 100.0 + gap, 100.0 + 2.0 * gap];
        assert!((wrong_table_probability(&m, 1, sd) - 0.05).abs() < 1e-7);
        assert!((wrong_table_probability(&m, 0, sd) - 0.025).abs() < 1e-7);
        assert_eq!(wrong_table_probability(&[100.0], 0, sd), 0.0);
        assert_eq!(wrong_table_probability(&m, 1, 0.0), 0.0);
    }

    fn eval(mass: f64, seed: i64, passive: f64, semi: f64) -> Table {
        Table::builder()
            .with_f64("mass_kg", vec![mass; 2])
            .with_str("course", vec!["c".to_string(); 2])
            .with_i64("seed", vec![seed; 2])
            .with_str("part", vec!["whole".to_string(); 2])
            .with_str(
                "suspension",
                vec!["passive".to_string(), "semi_active".to_string()],
            )
            .with_str("metric", vec!["sprung_accel_rms".to_string(); 2])
            .with_f64("value", vec![passive, semi])
            .with_str("model", vec!["quarter_car".to_string(); 2])
            .with_str("unit", vec!["m/s²".to_string(); 2])
            .build()
            .unwrap()
    }

    /// Paired statistics by hand: passive 1.0 on both seeds, single 0.9 and
    /// 0.8, scheduled 0.81 and 0.76: improvements 10/20 % and 19/24 %, gains
    /// 10/5 %; mean 7.5 %; two seeds give no interval.
    #[test]
    fn paired_gain_by_hand() {
        let items = vec![
            ("single@a".to_string(), eval(500.0, 0, 1.0, 0.9)),
            ("single@b".to_string(), eval(500.0, 1, 1.0, 0.8)),
            ("load@a".to_string(), eval(500.0, 0, 1.0, 0.81)),
            ("load@b".to_string(), eval(500.0, 1, 1.0, 0.76)),
        ];
        let inputs = Inputs::new(&items);
        let p = Params {
            spring: *DualChamberSpring::passenger_car().params(),
            sensor_sd_pa: 2500.0,
            masses: vec![500.0],
            unsprung_tire: [50.0, 2e5],
        };
        let t = compare(&inputs, &p, 3.0).unwrap();
        let col = |c: &str| t.f64s(c).unwrap()[0];
        assert_eq!(t.num_rows(), 1);
        assert!((col("single_improvement_pct") - 15.0).abs() < 1e-9);
        assert!((col("scheduled_improvement_pct") - 21.5).abs() < 1e-9);
        assert!((col("scheduled_gain_pct") - 7.5).abs() < 1e-9);
        // Two seeds: no interval (fewer than MIN_SEEDS_FOR_CI).
        assert!(col("scheduled_gain_ci95_high").is_nan());
        assert!((col("scheduled_mean") - 0.785).abs() < 1e-12);
        assert_eq!(col("wrong_table_probability"), 0.0);
    }
}
