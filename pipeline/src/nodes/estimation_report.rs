//! `estimation_report`: what a person reads of `estimation_summary` and
//! `estimation_check`, as `estimation.md`. A presentation stage.
//!
//! 1. **Where the thesis' controller flips**: the baseline's (closed
//!    loop, first sensor case) segments with false switches, by speed and
//!    mass.
//! 2. **Per estimator, sensor and loop**: false switches per hour over all
//!    speeds and masses (worst group), the share of time in the class
//!    state, the mean detection delay, the largest paired delay against
//!    the baseline over every (speed, mass, class change), missed changes,
//!    and the comfort change; an estimator *removes the flipping* where its
//!    false switches are zero in every group where the baseline's are not,
//!    and *does not delay* where every paired delay difference is at most
//!    one decision period (`controller.deadband_s`).
//! 3. **Diagonal of the confusion matrix** per estimator, sensor and loop
//!    (pooled over speeds and masses: mean of the group means).
//! 4. **The open-loop check** of `rms_corrected`.

use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress, Side};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt::Write;

/// The stage.
pub struct EstimationReport;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Experiment name (the title).
    pub experiment: String,
    /// One decision period \[s\].
    pub decision_period_s: f64,
    /// The baseline `(estimator, sensor, loop)`.
    pub baseline: (String, String, String),
}

impl Stage for EstimationReport {
    const NAME: &'static str = "estimation_report";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Presentation;
    const ABOUT: &'static str = "estimation.md: where the thesis' controller flips, every estimator's switches, delays and confusion, the open-loop check";
    const COLUMNS: &'static [(&'static str, &'static str)] =
        &[("file", "file name"), ("what", "text"), ("bytes", "bytes")];
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let Some(s) = dag.find("estimation_summary", "") else {
            return Ok(());
        };
        let mut inputs = vec![("summary".to_string(), s)];
        if let Some(c) = dag.find("estimation_check", "") {
            inputs.push(("check".into(), c));
        }
        let e = &exp.estimation;
        let loops = e.loops();
        let lp = if loops.contains(&crate::experiment::estimation::LoopKind::Closed) {
            "closed"
        } else {
            loops[0].name()
        };
        let p = Params {
            experiment: exp.name.clone(),
            decision_period_s: exp
                .controller
                .deadband_s
                .unwrap_or(exp.controller.lookup().deadband as f64 / 100.0),
            baseline: (
                e.baseline().unwrap_or_default(),
                e.sensors()[0].name.clone(),
                lp.to_string(),
            ),
        };
        dag.add::<EstimationReport>("", &p, inputs)?;
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let rows = rows_of(inputs.one("summary")?)?;
        let check = inputs.one("check").ok();
        let md = markdown(&p, &rows, check)?;
        let n = md.len() as i64;
        Ok(Output {
            table: Table::builder()
                .with_str("file", vec!["estimation.md".to_string()])
                .with_str(
                    "what",
                    vec!["road estimators against the thesis' controller".to_string()],
                )
                .with_i64("bytes", vec![n])
                .build()?,
            sides: vec![("estimation.md".into(), Side::Text(md))],
        })
    }

    fn stable_name(_variant: &str) -> String {
        "estimation/index.parquet".into()
    }
    fn side_name(_variant: &str, side: &str) -> String {
        match side {
            "estimation.md" => "estimation.md".into(),
            other => format!("estimation/{other}"),
        }
    }
}

/// One row of the summary.
#[derive(Debug, Clone)]
struct Row {
    est: String,
    sensor: String,
    lp: String,
    speed: f64,
    mass: f64,
    part: String,
    metric: String,
    mean: f64,
    lo: f64,
    hi: f64,
    n: i64,
    diff: Option<f64>,
    pct: Option<f64>,
}

fn rows_of(t: &Table) -> Result<Vec<Row>, NodeError> {
    let (e, s, l, sp, m, pt, me) = (
        t.strs("estimator")?,
        t.strs("sensor")?,
        t.strs("loop")?,
        t.f64s("speed_kmh")?,
        t.f64s("mass_kg")?,
        t.strs("part")?,
        t.strs("metric")?,
    );
    let (mean, lo, hi, n, d, pc) = (
        t.f64s("mean")?,
        t.f64s("ci95_low")?,
        t.f64s("ci95_high")?,
        t.i64s("n_seeds")?,
        t.opt_f64s("difference")?,
        t.opt_f64s("change_pct")?,
    );
    Ok((0..t.num_rows())
        .map(|i| Row {
            est: e[i].clone(),
            sensor: s[i].clone(),
            lp: l[i].clone(),
            speed: sp[i],
            mass: m[i],
            part: pt[i].clone(),
            metric: me[i].clone(),
            mean: mean[i],
            lo: lo[i],
            hi: hi[i],
            n: n[i],
            diff: d[i],
            pct: pc[i],
        })
        .collect())
}

fn interval(r: &Row, digits: usize) -> String {
    if r.lo.is_finite() {
        format!("{:.d$} [{:.d$}, {:.d$}]", r.mean, r.lo, r.hi, d = digits)
    } else {
        format!("{:.d$}", r.mean, d = digits)
    }
}

const CLASS: [&str; 5] = ["", "D", "C", "B", "A"];

fn markdown(p: &Params, rows: &[Row], check: Option<&Table>) -> Result<String, NodeError> {
    let mut md = String::new();
    let (be, bs, bl) = (&p.baseline.0, &p.baseline.1, &p.baseline.2);
    let _ = writeln!(
        md,
        "# Road estimators: {}\n\nBaseline (the thesis' controller): `{be}` behind sensor `{bs}`, {bl} loop. One decision period: {} s. Intervals: 95 % over the seeds.\n",
        p.experiment, p.decision_period_s
    );
    let is_base = |r: &Row| &r.est == be && &r.sensor == bs && &r.lp == bl;
    let class_of: BTreeMap<(u64, u64, String), f64> = rows
        .iter()
        .filter(|r| is_base(r) && r.metric == "class_state")
        .map(|r| {
            (
                (r.speed.to_bits(), r.mass.to_bits(), r.part.clone()),
                r.mean,
            )
        })
        .collect();
    let class = |r: &Row| {
        class_of
            .get(&(r.speed.to_bits(), r.mass.to_bits(), r.part.clone()))
            .map_or("", |&c| CLASS[(c as usize).min(4)])
    };
    // 1. Where the baseline flips.
    let _ = writeln!(
        md,
        "## Where the thesis' controller flips\n\nSegments where `{be}` switches away from the segment's class state (false switches per segment, mean over seeds).\n\n| speed km/h | mass kg | segment | class | false switches | switches |\n|---|---|---|---|---|---|"
    );
    let mut flips: BTreeMap<(u64, u64, String), f64> = BTreeMap::new();
    for r in rows
        .iter()
        .filter(|r| is_base(r) && r.metric == "false_switches" && r.part != "whole")
    {
        if r.mean > 0.0 {
            flips.insert(
                (r.speed.to_bits(), r.mass.to_bits(), r.part.clone()),
                r.mean,
            );
            let sw = rows
                .iter()
                .find(|x| {
                    is_base(x)
                        && x.metric == "switches"
                        && x.part == r.part
                        && x.speed == r.speed
                        && x.mass == r.mass
                })
                .map_or(String::new(), |x| interval(x, 1));
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {} | {sw} |",
                r.speed,
                r.mass,
                r.part,
                class(r),
                interval(r, 1)
            );
        }
    }
    if flips.is_empty() {
        let _ = writeln!(md, "| — | — | — | — | none | — |");
    }
    // 2. Per estimator, sensor, loop.
    let _ = writeln!(
        md,
        "\n## Every estimator against the thesis' controller\n\nOver all speeds and masses: the worst group's false switches per hour, the mean share of time in the class state, the mean detection delay after a class change, the paired delay difference to the baseline (mean over speeds, masses and changes, and the largest), missed changes (seeds × changes), and the mean paired change of the weighted RMS body acceleration (whole course). *Removes flipping*: zero false switches wherever the baseline has some; *on time*: no paired delay difference above one decision period.\n\n| estimator | sensor | loop | false switches/h (worst) | in class state | delay s (mean) | extra delay s (mean) | max extra delay s | missed | comfort change % | removes flipping | on time |\n|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    let mut combos: Vec<(String, String, String)> = vec![];
    for r in rows {
        let c = (r.est.clone(), r.sensor.clone(), r.lp.clone());
        if !combos.contains(&c) {
            combos.push(c);
        }
    }
    let mean_of = |v: &[f64]| {
        if v.is_empty() {
            f64::NAN
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    };
    for (e, s, l) in &combos {
        let of = |metric: &str| -> Vec<&Row> {
            rows.iter()
                .filter(|r| &r.est == e && &r.sensor == s && &r.lp == l && r.metric == metric)
                .collect()
        };
        let fsh: Vec<f64> = of("false_switches_per_h").iter().map(|r| r.mean).collect();
        let worst = fsh.iter().copied().fold(0.0f64, f64::max);
        let share = mean_of(
            &of("correct_share")
                .iter()
                .map(|r| r.mean)
                .collect::<Vec<_>>(),
        );
        let delays = of("detection_delay_s");
        let delay = mean_of(
            &delays
                .iter()
                .map(|r| r.mean)
                .filter(|x| x.is_finite())
                .collect::<Vec<_>>(),
        );
        let mean_extra = mean_of(&delays.iter().filter_map(|r| r.diff).collect::<Vec<_>>());
        let extra = delays
            .iter()
            .filter_map(|r| r.diff)
            .fold(f64::NEG_INFINITY, f64::max);
        let missed: f64 = of("missed").iter().map(|r| r.mean * r.n as f64).sum();
        let comfort = mean_of(
            &of("sprung_accel_weighted_rms")
                .iter()
                .filter(|r| r.part == "whole")
                .filter_map(|r| r.pct)
                .collect::<Vec<_>>(),
        );
        let removes = flips.keys().all(|(v, m, part)| {
            of("false_switches").iter().any(|r| {
                r.speed.to_bits() == *v
                    && r.mass.to_bits() == *m
                    && &r.part == part
                    && r.mean == 0.0
            })
        });
        let on_time = extra <= p.decision_period_s + 1e-9;
        let yes = |b: bool| if b { "yes" } else { "no" };
        let _ = writeln!(
            md,
            "| {e} | {s} | {l} | {worst:.1} | {share:.3} | {delay:.1} | {} | {} | {missed:.0} | {} | {} | {} |",
            if mean_extra.is_finite() {
                format!("{mean_extra:+.1}")
            } else {
                "—".into()
            },
            if extra.is_finite() {
                format!("{extra:.1}")
            } else {
                "—".into()
            },
            if comfort.is_finite() {
                format!("{comfort:+.1}")
            } else {
                "—".into()
            },
            if flips.is_empty() {
                "—"
            } else {
                yes(removes)
            },
            if extra.is_finite() {
                yes(on_time)
            } else {
                "—"
            },
        );
    }
    // 3. Confusion diagonals.
    let _ = writeln!(
        md,
        "\n## Share of time in the class state, by true class\n\nThe diagonal of the confusion matrix (`share_true<t>_est<t>`), mean over speeds and masses; the full matrices are the `share_true<t>_est<e>` rows of `estimation_summary.parquet`.\n\n| estimator | sensor | loop | D | C | B | A |\n|---|---|---|---|---|---|---|"
    );
    for (e, s, l) in &combos {
        let mut cells = vec![];
        for t in 1..=4 {
            let m = format!("share_true{t}_est{t}");
            let v: Vec<f64> = rows
                .iter()
                .filter(|r| &r.est == e && &r.sensor == s && &r.lp == l && r.metric == m)
                .map(|r| r.mean)
                .collect();
            let x = mean_of(&v);
            cells.push(if x.is_finite() {
                format!("{x:.3}")
            } else {
                "—".into()
            });
        }
        let _ = writeln!(md, "| {e} | {s} | {l} | {} |", cells.join(" | "));
    }
    // 4. The open-loop check.
    if let Some(t) = check {
        let _ = writeln!(
            md,
            "\n## Open-loop check of `rms_corrected` on stationary roads\n\nEach design on the mean road of its class; bias of the mean `Ŝ0` (95 % interval over seeds) and the relative spread of the 10 s-window estimates against `1/√(B_s T)`.\n\n| speed km/h | mass kg | design | bias % | spread | analytic | ratio | B_s Hz |\n|---|---|---|---|---|---|---|---|"
        );
        let (sp, m, d, b, lo, hi, s, a, ra, bs) = (
            t.f64s("speed_kmh")?,
            t.f64s("mass_kg")?,
            t.strs("design")?,
            t.f64s("bias_pct")?,
            t.f64s("bias_ci95_low_pct")?,
            t.f64s("bias_ci95_high_pct")?,
            t.f64s("spread_rel")?,
            t.f64s("spread_analytic")?,
            t.f64s("spread_ratio")?,
            t.f64s("bandwidth_hz")?,
        );
        for i in 0..t.num_rows() {
            let _ = writeln!(
                md,
                "| {} | {} | {} | {:+.2} [{:+.2}, {:+.2}] | {:.4} | {:.4} | {:.2} | {:.1} |",
                sp[i], m[i], d[i], b[i], lo[i], hi[i], s[i], a[i], ra[i], bs[i]
            );
        }
        let worst = b.iter().fold(0.0f64, |w, x| w.max(x.abs()));
        let (rmin, rmax) = ra
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
        let _ = writeln!(
            md,
            "\nLargest |bias|: {worst:.2} %; spread ratio {rmin:.2} .. {rmax:.2}."
        );
    }
    Ok(md)
}
