//! `controllers_report`: what a person reads of the `controllers` table —
//! per course and mass a trade-off figure (comfort, the weighted RMS body
//! acceleration, against road holding, the dynamic tire load ratio, over
//! the whole course; every controller a point with its 95 % intervals as
//! whiskers, the passive entries joined as a curve in order of damping),
//! and `controllers.md`, the table of improvements with intervals. A
//! presentation stage.

use super::common::nan_for_null;
use crate::dag::{DagBuilder, Stage};
use crate::experiment::{Experiment, Scope};
use crate::plot::{Figure, PALETTE, Panel, Series, Style};
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress, Side};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::scenario::QUARTER_CORNER;
use std::fmt::Write;

/// The stage.
pub struct ControllersReport;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Experiment name (the title).
    pub experiment: String,
    /// Passive entries with their damping \[N·s/m\], joined as a curve.
    pub passive: Vec<(String, f64)>,
}

/// The metrics of the markdown table, with their headers.
const SHOWN: [(&str, &str); 5] = [
    ("sprung_accel_weighted_rms", "a_w"),
    ("dynamic_tire_load_ratio", "DLC"),
    ("suspension_deflection_rms", "stroke RMS"),
    ("damper_switching_rate", "switches"),
    ("dissipated_power", "power"),
];

impl Stage for ControllersReport {
    const NAME: &'static str = "controllers_report";
    // 2: the shared plot's legend margin follows its labels. 3: the
    // experiment's warnings first.
    const VERSION: u32 = 3;
    const KIND: Kind = Kind::Presentation;
    const ABOUT: &'static str =
        "controllers.md and a comfort / road-holding trade-off figure per course";
    const COLUMNS: &'static [(&'static str, &'static str)] =
        &[("file", "file name"), ("what", "text"), ("bytes", "bytes")];
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        // Without a `controllers:` section the table is the thesis' lookup
        // table alone, which `tables.md` shows.
        let Some(c) = dag.find("controllers", "") else {
            return Ok(());
        };
        if exp.controllers.laws.is_empty() {
            return Ok(());
        }
        let laws = exp
            .controller_laws()
            .map_err(|(f, m)| FieldError::new(f, m))?;
        let passive = laws
            .iter()
            .filter_map(|(n, l)| match l {
                stages::laws::LawSpec::Passive { cs, .. } => Some((n.clone(), *cs)),
                _ => None,
            })
            .collect();
        let p = Params {
            experiment: exp.name.clone(),
            passive,
        };
        let mut inputs = vec![("controllers".into(), c)];
        inputs.extend(super::warnings::input(dag));
        dag.add::<ControllersReport>("", &p, inputs)?;
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let t = inputs.one("controllers")?;
        let rows = Rows::of(t)?;
        let mut out = Output::default();
        let mut index: (Vec<String>, Vec<String>, Vec<i64>) = (vec![], vec![], vec![]);
        for case in rows.cases() {
            let svg = trade_off(&p, &rows, &case);
            let name = format!("trade_off_{}.svg", case.file());
            index.0.push(name.clone());
            index
                .1
                .push(format!("comfort against road holding, {}", case.label()));
            index.2.push(svg.len() as i64);
            out.sides.push((name, Side::Text(svg)));
        }
        let head = headline(&rows);
        index.0.push("headline.md".into());
        index
            .1
            .push("improvement of comfort and road holding per law and course".into());
        index.2.push(head.len() as i64);
        out.sides.push(("headline.md".into(), Side::Text(head)));
        let warned = super::warnings::header(inputs)?
            + &super::warnings::notes(inputs, &[Scope::Thresholds, Scope::Runs])?;
        let md = markdown(&p, &rows, &warned);
        index.0.push("controllers.md".into());
        index.1.push("improvements over the baseline".into());
        index.2.push(md.len() as i64);
        out.sides.push(("controllers.md".into(), Side::Text(md)));
        out.table = Table::builder()
            .with_str("file", index.0)
            .with_str("what", index.1)
            .with_i64("bytes", index.2)
            .build()?;
        Ok(out)
    }

    fn stable_name(_variant: &str) -> String {
        "controllers/index.parquet".into()
    }
    fn side_name(_variant: &str, side: &str) -> String {
        match side {
            "controllers.md" => "controllers.md".into(),
            "headline.md" => "controllers_headline.md".into(),
            other => format!("controllers/{other}"),
        }
    }
}

/// One row of the `controllers` table.
struct Row {
    controller: String,
    law: String,
    course: String,
    mass: f64,
    part: String,
    metric: String,
    mean: f64,
    lo: f64,
    hi: f64,
    n: i64,
    imp: Option<(f64, f64, f64)>,
    comfort: String,
    unit: String,
    corner: String,
}

struct Rows(Vec<Row>);

impl Rows {
    /// The rows of the laws of `controllers.laws` (the thesis' lookup
    /// table's rows are `tables.md`'s).
    fn of(t: &Table) -> Result<Self, NodeError> {
        let t = &super::controllers::rows_of_thesis(t, false)?;
        let (c, l, co, m, pt, me) = (
            t.strs("controller")?,
            t.strs("law")?,
            t.strs("course")?,
            t.f64s("mass_kg")?,
            t.strs("part")?,
            t.strs("metric")?,
        );
        let (mean, lo, hi, n) = (
            t.f64s("mean")?,
            &nan_for_null(t.opt_f64s("ci95_low")?),
            &nan_for_null(t.opt_f64s("ci95_high")?),
            t.i64s("n_seeds")?,
        );
        let (imp, ilo, ihi) = (
            t.opt_f64s("improvement_pct")?,
            t.opt_f64s("improvement_ci95_low")?,
            t.opt_f64s("improvement_ci95_high")?,
        );
        let (comfort, unit) = (t.strs("comfort")?, t.strs("unit")?);
        let corner = t.strs("corner")?;
        Ok(Rows(
            (0..t.num_rows())
                .map(|i| Row {
                    controller: c[i].clone(),
                    law: l[i].clone(),
                    course: co[i].clone(),
                    mass: m[i],
                    part: pt[i].clone(),
                    metric: me[i].clone(),
                    mean: mean[i],
                    lo: lo[i],
                    hi: hi[i],
                    n: n[i],
                    imp: imp[i]
                        .map(|x| (x, ilo[i].unwrap_or(f64::NAN), ihi[i].unwrap_or(f64::NAN))),
                    comfort: comfort[i].clone(),
                    unit: unit[i].clone(),
                    corner: corner[i].clone(),
                })
                .collect(),
        ))
    }

    /// (course, mass, corner) cases, in first-seen order.
    fn cases(&self) -> Vec<Case> {
        let mut out: Vec<Case> = vec![];
        for r in &self.0 {
            let case = Case {
                course: r.course.clone(),
                mass: r.mass,
                corner: r.corner.clone(),
            };
            if !out.contains(&case) {
                out.push(case);
            }
        }
        out
    }

    /// Controllers in row order.
    fn controllers(&self) -> Vec<(String, String)> {
        let mut out: Vec<(String, String)> = vec![];
        for r in &self.0 {
            if !out.iter().any(|(c, _)| *c == r.controller) {
                out.push((r.controller.clone(), r.law.clone()));
            }
        }
        out
    }

    fn get(&self, ctl: &str, case: &Case, part: &str, metric: &str) -> Option<&Row> {
        self.0.iter().find(|r| {
            r.controller == ctl
                && r.course == case.course
                && r.mass == case.mass
                && r.corner == case.corner
                && r.part == part
                && r.metric == metric
        })
    }
}

/// What one table and one figure show: a course at a mass, on one corner
/// of a car (a quarter car's one corner is not named).
#[derive(Debug, Clone, PartialEq)]
struct Case {
    course: String,
    mass: f64,
    corner: String,
}

impl Case {
    /// `course, mass kg`, then `, corner` on a car.
    fn label(&self) -> String {
        let mut s = format!("{}, {} kg", self.course, self.mass);
        if self.corner != QUARTER_CORNER {
            let _ = write!(s, ", {}", self.corner);
        }
        s
    }

    /// `course_masskg`, then `_corner` on a car.
    fn file(&self) -> String {
        let mut s = format!("{}_{}kg", self.course, self.mass);
        if self.corner != QUARTER_CORNER {
            let _ = write!(s, "_{}", self.corner);
        }
        s
    }
}

/// The trade-off figure of one (course, mass): x the dynamic tire load
/// ratio, y the weighted RMS body acceleration, whole course.
fn trade_off(p: &Params, rows: &Rows, case: &Case) -> String {
    let at = |c: &str, m: &str| rows.get(c, case, "whole", m);
    let mut series = vec![];
    let mut curve: Vec<(f64, f64, f64)> = p
        .passive
        .iter()
        .filter_map(|(n, cs)| {
            Some((
                *cs,
                at(n, "dynamic_tire_load_ratio")?.mean,
                at(n, "sprung_accel_weighted_rms")?.mean,
            ))
        })
        .collect();
    curve.sort_by(|a, b| a.0.total_cmp(&b.0));
    if curve.len() > 1 {
        series.push(Series {
            label: "passive designs, joined in order of damping".into(),
            x: curve.iter().map(|c| c.1).collect(),
            y: curve.iter().map(|c| c.2).collect(),
            color: [120, 120, 120],
            style: Style::Line,
        });
    }
    for (k, (name, _law)) in rows.controllers().iter().enumerate() {
        let (Some(x), Some(y)) = (
            at(name, "dynamic_tire_load_ratio"),
            at(name, "sprung_accel_weighted_rms"),
        ) else {
            continue;
        };
        let color = PALETTE[k % PALETTE.len()];
        // The point and its two 95 % whiskers as one line series each.
        series.push(Series {
            label: name.clone(),
            x: vec![x.mean],
            y: vec![y.mean],
            color,
            style: Style::Annotated,
        });
        if x.lo.is_finite() && y.lo.is_finite() {
            series.push(Series {
                label: String::new(),
                x: vec![x.lo, x.hi],
                y: vec![y.mean, y.mean],
                color,
                style: Style::Line,
            });
            series.push(Series {
                label: String::new(),
                x: vec![x.mean, x.mean],
                y: vec![y.lo, y.hi],
                color,
                style: Style::Line,
            });
        }
    }
    Figure {
        title: format!(
            "{}: comfort against road holding, {}",
            p.experiment,
            case.label()
        ),
        xlabel: "dynamic tire load ratio rms(F_dyn)/F_static (1)".into(),
        panels: vec![Panel {
            title: "mean over seeds, whiskers: 95 % interval".into(),
            ylabel: "weighted RMS body acceleration a_w (m/s²)".into(),
            series,
            ..Default::default()
        }],
        width: 900,
        panel_height: 560,
        ..Default::default()
    }
    .svg()
}

/// The `controllers` table as the Markdown section `tables.md` carries
/// (the body of `controllers.md`, headed at level `##`).
pub fn section(t: &Table) -> Result<String, NodeError> {
    let rows = Rows::of(t)?;
    let body = body(&rows);
    Ok(format!(
        "## Controllers against the baseline\n\n{}",
        body.replace("\n## ", "\n### ")
    ))
}

/// `controllers.md`: per (course, mass), one line per controller.
/// `warned`: the experiment's warnings that qualify it, printed first.
fn markdown(p: &Params, rows: &Rows, warned: &str) -> String {
    format!(
        "# {}: controllers against the baseline\n\n{warned}{}",
        p.experiment,
        body(rows)
    )
}

fn body(rows: &Rows) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Whole course after the settling time. Each cell: the mean over seeds [95 % interval], then the paired improvement over the baseline in % [95 % interval] (positive: better than the baseline; for `switches` and `power` higher is only different). Comfort band: ISO 2631-1 Annex C, indicative (vertical axis only).\n"
    );
    for case in rows.cases() {
        let _ = writeln!(s, "## {}\n", case.label());
        let mut head = "| controller | law | n |".to_string();
        let mut rule = "|---|---|---|".to_string();
        for (m, h) in SHOWN {
            let unit = rows
                .0
                .iter()
                .find(|r| r.metric == m)
                .map(|r| r.unit.as_str())
                .unwrap_or("");
            let _ = write!(head, " {h} ({unit}) |");
            rule.push_str("---|");
        }
        head.push_str(" comfort |");
        rule.push_str("---|");
        let _ = writeln!(s, "{head}\n{rule}");
        for (name, law) in rows.controllers() {
            let Some(first) = rows.get(&name, &case, "whole", SHOWN[0].0) else {
                continue;
            };
            let _ = write!(s, "| {name} | {law} | {} |", first.n);
            for (m, _) in SHOWN {
                match rows.get(&name, &case, "whole", m) {
                    Some(r) => {
                        let _ = write!(s, " {} [{}, {}]", g(r.mean), g(r.lo), g(r.hi));
                        if let Some((i, lo, hi)) = r.imp {
                            let _ = write!(s, "; {i:+.1} % [{lo:+.1}, {hi:+.1}]");
                        }
                        s.push_str(" |");
                    }
                    None => s.push_str(" – |"),
                }
            }
            let band = first.comfort.split(" (indicative").next().unwrap_or("");
            let _ = writeln!(s, " {band} |");
        }
        s.push('\n');
    }
    s
}

/// The headline table: one line per controller, one column per (course,
/// mass), each cell the paired improvement over the baseline of the
/// weighted RMS body acceleration and of the dynamic tire load ratio,
/// whole course, with 95 % intervals.
fn headline(rows: &Rows) -> String {
    let cases = rows.cases();
    let mut s = String::from("| controller | law |");
    let mut rule = String::from("|---|---|");
    for case in &cases {
        let _ = write!(s, " {}: a_w / DLC improvement (%) |", case.label());
        rule.push_str("---|");
    }
    let _ = writeln!(s, "\n{rule}");
    let cell = |r: Option<&Row>| match r.and_then(|r| r.imp) {
        Some((i, lo, hi)) => format!("{i:+.1} [{lo:+.1}, {hi:+.1}]"),
        None => "–".into(),
    };
    for (name, law) in rows.controllers() {
        let _ = write!(s, "| {name} | {law} |");
        for case in &cases {
            let aw = rows.get(&name, case, "whole", "sprung_accel_weighted_rms");
            let dlc = rows.get(&name, case, "whole", "dynamic_tire_load_ratio");
            let _ = write!(s, " {} / {} |", cell(aw), cell(dlc));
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

#[cfg(test)]
mod tests {
    use super::g;

    #[test]
    fn four_significant_digits() {
        assert_eq!(g(1.23456), "1.235");
        assert_eq!(g(0.012345), "0.01235");
        assert_eq!(g(1234.5), "1234");
        assert_eq!(g(123456.0), "1.235e5");
        assert_eq!(g(f64::NAN), "–");
    }
}
