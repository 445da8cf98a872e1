//! Monte Carlo aggregation of per-seed evaluations into Tables 4-4..4-30.
//!
//! For every (course, mass, part, suspension, metric) the seeds give a sample
//! `x_1..x_n`; the table reports the mean, the 95 % confidence interval of
//! the mean `x̄ ± t_{0.975, n-1} s / √n` (Student's t, `s` the sample
//! standard deviation), and `n`. Semi-active rows also get the mean over
//! seeds of the per-seed improvement `100 (passive - semi) / passive` and
//! its interval. The group-by runs in polars ([`Table::group_stats`]).
//! Published values join as labelled columns where the course is one of the
//! thesis' own.

use crate::published;
use crate::stage::NodeError;
use crate::table::Table;
use std::collections::BTreeMap;

/// Two-sided 97.5 % quantile of Student's t with `dof` degrees of freedom.
///
/// Exact table values for 1–30 dof (to 4 decimals, the standard table),
/// then the Cornish–Fisher expansion `z + (z³+z)/(4ν) + (5z⁵+16z³+3z)/(96ν²)`,
/// accurate to 1e-4 beyond 30.
pub fn t975(dof: usize) -> f64 {
    const T: [f64; 30] = [
        12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281, 2.2010,
        2.1788, 2.1604, 2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860, 2.0796, 2.0739,
        2.0687, 2.0639, 2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423,
    ];
    if dof == 0 {
        return f64::NAN;
    }
    if dof <= 30 {
        return T[dof - 1];
    }
    let z: f64 = 1.959_963_984_540_054;
    let v = dof as f64;
    z + (z.powi(3) + z) / (4.0 * v)
        + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * v * v)
}

/// Fewest samples for which a 95 % interval is reported. With two seeds
/// `t_{0.975, 1}` = 12.71 makes an interval wider than most effects (and
/// below zero for an RMS); with one there is no spread at all.
pub const MIN_SEEDS_FOR_CI: i64 = 3;

/// Half-width of the 95 % interval of a mean of `n` samples with sample
/// standard deviation `sd`: `t_{0.975, n-1} sd / √n`; NaN for
/// `n <` [`MIN_SEEDS_FOR_CI`] (tables that carry `n_seeds` write such
/// intervals as null: see [`interval`]).
pub fn ci95_half(sd: f64, n: i64) -> f64 {
    if n >= MIN_SEEDS_FOR_CI {
        t975(n as usize - 1) * sd / (n as f64).sqrt()
    } else {
        f64::NAN
    }
}

/// The 95 % interval `mean ± ci95_half(sd, n)` as table cells: `None`
/// (a null in Parquet, "not reported") for `n <` [`MIN_SEEDS_FOR_CI`].
pub fn interval(mean: f64, sd: f64, n: i64) -> (Option<f64>, Option<f64>) {
    if n < MIN_SEEDS_FOR_CI {
        return (None, None);
    }
    let h = ci95_half(sd, n);
    (Some(mean - h), Some(mean + h))
}

/// Aggregates the concatenated `evaluate` tables (module doc). `courses`
/// maps course name → segments `(S0, km/h, s)` for the published join.
pub fn aggregate(
    all: &Table,
    courses: &BTreeMap<String, Vec<(f64, f64, f64)>>,
) -> Result<Table, NodeError> {
    // Per-seed improvements first: passive and semi rows of the same
    // (course, mass, seed, part, metric).
    let (mass, course, seed, part, susp, metric, value) = (
        all.f64s("mass_kg")?,
        all.strs("course")?,
        all.i64s("seed")?,
        all.strs("part")?,
        all.strs("suspension")?,
        all.strs("metric")?,
        all.f64s("value")?,
    );
    let mut passive: BTreeMap<(String, u64, i64, String, String), f64> = BTreeMap::new();
    for i in 0..all.num_rows() {
        if susp[i] == "passive" {
            passive.insert(
                (
                    course[i].clone(),
                    mass[i].to_bits(),
                    seed[i],
                    part[i].clone(),
                    metric[i].clone(),
                ),
                value[i],
            );
        }
    }
    let mut imp = Table::builder();
    let (mut ic, mut im, mut ip, mut imet, mut iv) = (vec![], vec![], vec![], vec![], vec![]);
    for i in 0..all.num_rows() {
        if susp[i] != "semi_active" {
            continue;
        }
        if let Some(&pv) = passive.get(&(
            course[i].clone(),
            mass[i].to_bits(),
            seed[i],
            part[i].clone(),
            metric[i].clone(),
        )) {
            ic.push(course[i].clone());
            im.push(mass[i]);
            ip.push(part[i].clone());
            imet.push(metric[i].clone());
            iv.push(100.0 * (pv - value[i]) / pv);
        }
    }
    imp = imp
        .with_str("course", ic)
        .with_f64("mass_kg", im)
        .with_str("part", ip)
        .with_str("metric", imet)
        .with_f64("improvement", iv);
    let imp = imp.build()?;
    let stats = all.group_stats(
        &["course", "mass_kg", "part", "suspension", "metric"],
        "value",
    )?;
    let istats = imp.group_stats(&["course", "mass_kg", "part", "metric"], "improvement")?;
    type GroupKey = (String, u64, String, String);
    let mut ilookup: BTreeMap<GroupKey, (f64, f64, i64)> = BTreeMap::new();
    {
        let (c, m, p, me, mean, sd, n) = (
            istats.strs("course")?,
            istats.f64s("mass_kg")?,
            istats.strs("part")?,
            istats.strs("metric")?,
            istats.f64s("mean")?,
            istats.f64s("std")?,
            istats.i64s("n")?,
        );
        for i in 0..istats.num_rows() {
            ilookup.insert(
                (c[i].clone(), m[i].to_bits(), p[i].clone(), me[i].clone()),
                (mean[i], sd[i], n[i]),
            );
        }
    }
    let (c, m, p, s, me, mean, sd, n) = (
        stats.strs("course")?,
        stats.f64s("mass_kg")?,
        stats.strs("part")?,
        stats.strs("suspension")?,
        stats.strs("metric")?,
        stats.f64s("mean")?,
        stats.f64s("std")?,
        stats.i64s("n")?,
    );
    let rows = stats.num_rows();
    let mut implied_col: Vec<Option<f64>> = Vec::with_capacity(rows);
    let mut out = (
        vec![],
        vec![],
        vec![],
        vec![],
        vec![],
        vec![],
        vec![],
        vec![],
        vec![],
        vec![],
        vec![],
        vec![],
        vec![],
    );
    for i in 0..rows {
        let ci = interval(mean[i], sd[i], n[i]);
        let (imp_mean, imp_lo, imp_hi) = match (
            s[i].as_str(),
            ilookup.get(&(c[i].clone(), m[i].to_bits(), p[i].clone(), me[i].clone())),
        ) {
            ("semi_active", Some(&(im, isd, inn))) => {
                let (lo, hi) = interval(im, isd, inn);
                (Some(im), lo, hi)
            }
            _ => (None, None, None),
        };
        let thesis = courses
            .get(&c[i])
            .and_then(|segs| published::thesis_course(segs));
        let col = published::TABLES_4_METRICS.iter().position(|x| *x == me[i]);
        let row = thesis.and_then(|tc| published::table_4(tc, m[i], &p[i]));
        let (pubv, pubimp, implied) = match (row, col) {
            (Some(r), Some(j)) if s[i] == "passive" => (Some(r.4[j]), None, None),
            (Some(r), Some(j)) => (
                Some(r.5[j]),
                Some(r.6[j]),
                Some(published::implied_improvement(r.4[j], r.5[j]).0),
            ),
            _ => (None, None, None),
        };
        out.0.push(c[i].clone());
        out.1.push(m[i]);
        out.2.push(p[i].clone());
        out.3.push(s[i].clone());
        out.4.push(me[i].clone());
        out.5.push(mean[i]);
        out.6.push(ci.0);
        out.7.push(ci.1);
        out.8.push(n[i]);
        out.9.push(imp_mean);
        out.10.push((imp_lo, imp_hi));
        out.11.push(pubv);
        out.12.push(pubimp);
        implied_col.push(implied);
    }
    let units = units_of(all, &out.4)?;
    Ok(Table::builder()
        .with_str("course", out.0)
        .with_f64("mass_kg", out.1)
        .with_str("part", out.2)
        .with_str("suspension", out.3)
        .with_str("metric", out.4)
        .with_f64("mean", out.5)
        .with_opt_f64("ci95_low", out.6)
        .with_opt_f64("ci95_high", out.7)
        .with_i64("n_seeds", out.8)
        .with_opt_f64("improvement_pct", out.9)
        .with_opt_f64("improvement_ci95_low", out.10.iter().map(|x| x.0).collect())
        .with_opt_f64(
            "improvement_ci95_high",
            out.10.iter().map(|x| x.1).collect(),
        )
        .with_opt_f64("published", out.11)
        .with_opt_f64("published_improvement_pct", out.12)
        .with_opt_f64("published_implied_improvement_pct", implied_col)
        .with_str("unit", units)
        .build()?)
}

/// The unit of each metric in `metrics`, from the `unit` column of the
/// per-seed rows (empty where none is given).
fn units_of(all: &Table, metrics: &[String]) -> Result<Vec<String>, NodeError> {
    let mut unit: BTreeMap<&str, &str> = BTreeMap::new();
    if all.column("unit").is_some() {
        for (m, u) in all.strs("metric")?.iter().zip(all.strs("unit")?) {
            unit.entry(m.as_str()).or_insert(u.as_str());
        }
    }
    Ok(metrics
        .iter()
        .map(|m| unit.get(m.as_str()).copied().unwrap_or("").to_string())
        .collect())
}

/// The rows of `t` whose `metric` is one of `metrics`, in order.
pub fn only_metrics(t: &Table, metrics: &[&str]) -> Result<Table, NodeError> {
    use crate::table::{Column, ColumnData};
    let keep: Vec<bool> = t
        .strs("metric")?
        .iter()
        .map(|m| metrics.contains(&m.as_str()))
        .collect();
    fn pick<T: Clone>(v: &[T], keep: &[bool]) -> Vec<T> {
        v.iter()
            .zip(keep)
            .filter(|(_, k)| **k)
            .map(|(x, _)| x.clone())
            .collect()
    }
    let cols = t
        .columns()
        .iter()
        .map(|c| {
            let data = match &c.data {
                ColumnData::F64(v) => ColumnData::F64(pick(v, &keep)),
                ColumnData::OptF64(v) => ColumnData::OptF64(pick(v, &keep)),
                ColumnData::I64(v) => ColumnData::I64(pick(v, &keep)),
                ColumnData::Bool(v) => ColumnData::Bool(pick(v, &keep)),
                ColumnData::Str(v) => ColumnData::Str(pick(v, &keep)),
            };
            Column::new(c.name.clone(), data)
        })
        .collect();
    Ok(Table::from_columns(cols)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Student's t quantiles against the standard table (1, 19, 30 dof) and
    /// the expansion against the exact 60- and 120-dof values 2.0003, 1.9799
    /// (1e-4).
    #[test]
    fn t_quantiles() {
        assert_eq!(t975(1), 12.7062);
        assert_eq!(t975(19), 2.0930);
        assert!((t975(60) - 2.0003).abs() < 1e-4);
        assert!((t975(120) - 1.9799).abs() < 1e-4);
    }

    /// The interval by hand for three samples {1, 2, 6}: mean 3, sd
    /// √7 = 2.6458, half-width t(2) · sd/√3 = 4.3027 · 1.5275 = 6.5725;
    /// none for two samples or one.
    #[test]
    fn intervals_need_three_samples() {
        let sd = 7f64.sqrt();
        let h = ci95_half(sd, 3);
        assert!((h - 4.3027 * sd / 3f64.sqrt()).abs() < 1e-12, "{h}");
        let (lo, hi) = interval(3.0, sd, 3);
        assert!((lo.unwrap() - (3.0 - h)).abs() < 1e-12);
        assert!((hi.unwrap() - (3.0 + h)).abs() < 1e-12);
        assert!(ci95_half(sd, 2).is_nan() && ci95_half(0.0, 1).is_nan());
        assert_eq!(interval(3.0, sd, 2), (None, None));
        assert_eq!(interval(3.0, 0.0, 1), (None, None));
    }
}
