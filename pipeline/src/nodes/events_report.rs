//! `events_report`: the shock metrics of the `controllers` table on the
//! courses with a road event, as a person reads them. `events.md` holds
//! one table per (course, mass): every controller's VDV, MTVV, the two
//! ISO 2631-1 ratios with the verdict of §6.3.3, the peak body
//! acceleration and stroke, the minimum tyre load and the settling time,
//! on the event's segment (the first segment part with a settling time);
//! `headline.md` one line per controller with the paired improvement of
//! the VDV and of the minimum tyre load over the baseline per course
//! (positive: better). Means over the seeds. A presentation stage; it
//! exists only when a swept course has an event.

use super::common::segments_of;
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress, Side};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt::Write;

/// The stage.
pub struct EventsReport;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Experiment name (the title).
    pub experiment: String,
    /// The swept courses with an event, in sweep order.
    pub courses: Vec<String>,
}

/// The columns of each course's table: metric and header.
const SHOWN: [(&str, &str); 9] = [
    ("vdv", "VDV (m/s^1.75)"),
    ("mtvv", "MTVV (m/s²)"),
    ("mtvv_ratio", "MTVV/a_w"),
    ("vdv_ratio", "VDV/(a_w T^¼)"),
    ("rms_insufficient", "RMS not enough"),
    ("peak_sprung_accel", "peak accel (m/s²)"),
    ("peak_stroke", "peak stroke (m)"),
    ("min_tire_load", "min tyre load (N)"),
    ("settling_time_s", "settling (s)"),
];

impl Stage for EventsReport {
    const NAME: &'static str = "events_report";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Presentation;
    const ABOUT: &'static str =
        "events.md: VDV, MTVV, peaks, tyre load and settling per controller on the event courses";
    const COLUMNS: &'static [(&'static str, &'static str)] =
        &[("file", "file name"), ("what", "text"), ("bytes", "bytes")];
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let Some(c) = dag.find("controllers", "") else {
            return Ok(());
        };
        if exp.controllers.laws.is_empty() {
            return Ok(());
        }
        let courses: Vec<String> = exp
            .sweep
            .course
            .iter()
            .filter(|c| super::events::has_events(&segments_of(exp, c)))
            .cloned()
            .collect();
        if courses.is_empty() {
            return Ok(());
        }
        let p = Params {
            experiment: exp.name.clone(),
            courses,
        };
        dag.add::<EventsReport>("", &p, vec![("controllers".into(), c)])?;
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let t = inputs.one("controllers")?;
        let rows = Rows::of(t)?;
        let md = markdown(&p, &rows);
        let head = headline(&p, &rows);
        let table = Table::builder()
            .with_str(
                "file",
                vec!["events.md".to_string(), "headline.md".to_string()],
            )
            .with_str(
                "what",
                vec![
                    "shock metrics per controller and event course".to_string(),
                    "improvement of VDV and minimum tyre load per controller and course"
                        .to_string(),
                ],
            )
            .with_i64("bytes", vec![md.len() as i64, head.len() as i64])
            .build()?;
        Ok(Output {
            table,
            sides: vec![
                ("events.md".into(), Side::Text(md)),
                ("headline.md".into(), Side::Text(head)),
            ],
        })
    }

    fn stable_name(_variant: &str) -> String {
        "events/index.parquet".into()
    }
    fn side_name(_variant: &str, side: &str) -> String {
        match side {
            "events.md" => "events.md".into(),
            "headline.md" => "events_headline.md".into(),
            other => format!("events/{other}"),
        }
    }
}

/// (controller, course, mass bits, part, metric) → (mean, improvement).
type Cells = BTreeMap<(String, String, u64, String, String), (f64, Option<f64>)>;

/// The `controllers` table by key, the controllers in table order, the
/// masses, and each (course, mass)'s event part.
struct Rows {
    cells: Cells,
    controllers: Vec<String>,
    masses: Vec<u64>,
    event_part: BTreeMap<(String, u64), String>,
}

impl Rows {
    /// The laws' rows (the thesis' lookup table carries no shock metrics).
    fn of(t: &Table) -> Result<Self, NodeError> {
        let t = &super::controllers::rows_of_thesis(t, false)?;
        let (ctl, course, mass, part, metric, mean, imp) = (
            t.strs("controller")?,
            t.strs("course")?,
            t.f64s("mass_kg")?,
            t.strs("part")?,
            t.strs("metric")?,
            t.f64s("mean")?,
            t.opt_f64s("improvement_pct")?,
        );
        let mut r = Rows {
            cells: BTreeMap::new(),
            controllers: vec![],
            masses: vec![],
            event_part: BTreeMap::new(),
        };
        for i in 0..t.num_rows() {
            if !r.controllers.contains(&ctl[i]) {
                r.controllers.push(ctl[i].clone());
            }
            let m = mass[i].to_bits();
            if !r.masses.contains(&m) {
                r.masses.push(m);
            }
            if metric[i] == "settling_time_s" && part[i].starts_with("segment_") {
                let key = (course[i].clone(), m);
                let e = r.event_part.entry(key).or_insert_with(|| part[i].clone());
                if segment_index(&part[i]) < segment_index(e) {
                    *e = part[i].clone();
                }
            }
            r.cells.insert(
                (
                    ctl[i].clone(),
                    course[i].clone(),
                    m,
                    part[i].clone(),
                    metric[i].clone(),
                ),
                (mean[i], imp[i]),
            );
        }
        Ok(r)
    }

    fn get(&self, ctl: &str, course: &str, m: u64, metric: &str) -> Option<(f64, Option<f64>)> {
        let part = self.event_part.get(&(course.to_string(), m))?;
        self.cells
            .get(&(
                ctl.to_string(),
                course.to_string(),
                m,
                part.clone(),
                metric.to_string(),
            ))
            .copied()
    }
}

fn segment_index(part: &str) -> usize {
    part.strip_prefix("segment_")
        .and_then(|i| i.parse().ok())
        .unwrap_or(usize::MAX)
}

fn markdown(p: &Params, rows: &Rows) -> String {
    let mut s = format!(
        "# {}: road events and shock metrics\n\nOn each course's event segment (lead-in, the event, the run-out), means over the road seeds. VDV and MTVV of the Wk-weighted body acceleration (ISO 2631-1 §6.3); \"RMS not enough\" is the fraction of seeds where MTVV/a_w > 1.5 or VDV/(a_w T^¼) > 1.75 (§6.3.3). Peaks of the unweighted body acceleration and of the stroke; minimum tyre load (negative: the linear tyre would lift off); settling time of the body acceleration to 5 % of its peak after the event's end.\n",
        p.experiment
    );
    for c in &p.courses {
        for &m in &rows.masses {
            let Some(part) = rows.event_part.get(&(c.clone(), m)) else {
                continue;
            };
            let _ = write!(
                s,
                "\n## {c}, {} kg ({part})\n\n| controller |",
                f64::from_bits(m)
            );
            let mut rule = String::from("|---|");
            for (_, h) in SHOWN {
                let _ = write!(s, " {h} |");
                rule.push_str("---|");
            }
            let _ = writeln!(s, "\n{rule}");
            for ctl in &rows.controllers {
                let _ = write!(s, "| {ctl} |");
                for (metric, _) in SHOWN {
                    let v = rows.get(ctl, c, m, metric).map_or(f64::NAN, |x| x.0);
                    let _ = write!(s, " {} |", g(v));
                }
                s.push('\n');
            }
        }
    }
    s
}

fn headline(p: &Params, rows: &Rows) -> String {
    let mut s = String::from("| controller |");
    let mut rule = String::from("|---|");
    for c in &p.courses {
        for &m in &rows.masses {
            let _ = write!(
                s,
                " {c}, {} kg: VDV / min tyre load (%) |",
                f64::from_bits(m)
            );
            rule.push_str("---|");
        }
    }
    let _ = writeln!(s, "\n{rule}");
    let pct = |x: Option<(f64, Option<f64>)>| match x.and_then(|x| x.1) {
        Some(i) if i.is_finite() => format!("{i:+.1}"),
        _ => "–".into(),
    };
    for ctl in &rows.controllers {
        let _ = write!(s, "| {ctl} |");
        for c in &p.courses {
            for &m in &rows.masses {
                let _ = write!(
                    s,
                    " {} / {} |",
                    pct(rows.get(ctl, c, m, "vdv")),
                    pct(rows.get(ctl, c, m, "min_tire_load"))
                );
            }
        }
        s.push('\n');
    }
    s
}

/// Four significant digits.
fn g(x: f64) -> String {
    if !x.is_finite() {
        return "–".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let mag = x.abs().log10().floor() as i32;
    if !(-3..5).contains(&mag) {
        return format!("{x:.3e}");
    }
    let d = (3 - mag).max(0) as usize;
    format!("{x:.d$}")
}
