//! `mdof_lookup_report`: the half car's lookup table on both axles as
//! Markdown (`half_car_lookup.md`): the per-axle designs and thresholds,
//! then per course (whole course) each classification's paired
//! improvement over the passive car with its 95 % interval, and the
//! controller's behaviour (switches per axle, axle disagreement, time in
//! the class state, the rear's lag behind a front switch), and with both
//! rear laws a line per course pairing the preview with its no-preview
//! twin (`preview_vs_rear_lqr`). Every number is
//! read from the `mdof_lookup_design` and `mdof_lookup` tables of the run.

use super::common::nan_for_null;
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress, Side};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use std::fmt::Write;

/// The stage.
pub struct MdofLookupReport;

/// Parameters (none: everything is read from the inputs).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {}

/// The ride and road-holding metrics shown with their improvements.
const RIDE: [&str; 7] = [
    "vibration_total_value",
    "seat_accel_wk_rms",
    "pitch_accel_we_rms",
    "front_suspension_deflection_rms",
    "rear_suspension_deflection_rms",
    "front_dynamic_load_coefficient",
    "rear_dynamic_load_coefficient",
];

/// The controller's behaviour, shown as means with intervals.
const BEHAVIOUR: [&str; 6] = [
    "front_switches",
    "rear_switches",
    "axle_disagreement_share",
    "front_class_state_share",
    "rear_class_state_share",
    "rear_lag_samples",
];

/// The controller value of the preview-against-twin rows.
const PAIR: &str = "preview_vs_rear_lqr";

/// The metrics of the preview line.
const PAIRED: [(&str, &str); 6] = [
    ("vibration_total_value", "vibration total value"),
    ("rear_body_accel_rms", "rear body-point acceleration"),
    ("pitch_accel_we_rms", "pitch `We`"),
    ("rear_suspension_deflection_rms", "rear rattle"),
    ("rear_dynamic_load_coefficient", "rear dynamic load"),
    ("seat_accel_wk_rms", "seat `Wk`"),
];

/// The Markdown (module doc).
pub fn markdown(design: &Table, summary: &Table) -> Result<String, NodeError> {
    let mut s = String::new();
    let _ = writeln!(s, "# Lookup table on both axles of the half car\n");
    let _ = writeln!(
        s,
        "Designs per state and axle (picked from the NSGA-II archive by the selection rules) and each axle's thresholds on its unsprung acceleration \\[m/s²\\].\n"
    );
    let _ = writeln!(
        s,
        "| state | class | axle | archive design | ks [N/m] | cs [N·s/m] | C↔D | B↔C | A↔B |\n|---|---|---|---|---|---|---|---|---|"
    );
    let (st, cl, ax, ad) = (
        design.i64s("state")?,
        design.strs("class")?,
        design.strs("axle")?,
        design.i64s("archive_design")?,
    );
    let (ks, cs, t1, t2, t3) = (
        design.f64s("ks_n_per_m")?,
        design.f64s("cs_ns_per_m")?,
        design.f64s("threshold_cd")?,
        design.f64s("threshold_bc")?,
        design.f64s("threshold_ab")?,
    );
    for i in 0..design.num_rows() {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {:.0} | {:.0} | {:.3} | {:.3} | {:.3} |",
            st[i], cl[i], ax[i], ad[i], ks[i], cs[i], t1[i], t2[i], t3[i]
        );
    }
    let (ctl, course, part, metric) = (
        summary.strs("controller")?,
        summary.strs("course")?,
        summary.strs("part")?,
        summary.strs("metric")?,
    );
    let (mean, lo, hi, n) = (
        summary.f64s("mean")?,
        &nan_for_null(summary.opt_f64s("ci95_low")?),
        &nan_for_null(summary.opt_f64s("ci95_high")?),
        summary.i64s("n_seeds")?,
    );
    let (imp, ilo, ihi) = (
        summary.opt_f64s("improvement_pct")?,
        summary.opt_f64s("improvement_ci95_low")?,
        summary.opt_f64s("improvement_ci95_high")?,
    );
    let mut courses: Vec<&str> = course.iter().map(|c| c.as_str()).collect();
    courses.dedup();
    courses.sort_unstable();
    courses.dedup();
    let mut ctls: Vec<&str> = vec![];
    for c in ctl {
        if c != "passive" && c != PAIR && !ctls.contains(&c.as_str()) {
            ctls.push(c);
        }
    }
    let find = |c: &str, co: &str, m: &str| {
        (0..summary.num_rows())
            .find(|&i| ctl[i] == c && course[i] == co && part[i] == "whole" && metric[i] == m)
    };
    for co in courses {
        let seeds = find("passive", co, RIDE[0]).map_or(0, |i| n[i]);
        let _ = writeln!(
            s,
            "\n## {co}, whole course\n\nImprovement over the passive car, % (positive is better), paired by road seed, 95 % interval over {seeds} seeds.\n"
        );
        let _ = writeln!(
            s,
            "| metric | passive mean | {} |\n|---|---|{}",
            ctls.join(" | "),
            "---|".repeat(ctls.len())
        );
        for m in RIDE {
            let base = find("passive", co, m).map_or(String::new(), |i| format!("{:.5}", mean[i]));
            let cells: Vec<String> = ctls
                .iter()
                .map(|c| match find(c, co, m) {
                    Some(i) => match (imp[i], ilo[i], ihi[i]) {
                        (Some(x), Some(a), Some(b)) => format!("{x:+.2} [{a:+.2}, {b:+.2}]"),
                        _ => "–".into(),
                    },
                    None => "–".into(),
                })
                .collect();
            let _ = writeln!(s, "| {m} | {base} | {} |", cells.join(" | "));
        }
        let _ = writeln!(
            s,
            "\nController behaviour (mean [95 % interval] over the seeds; shares of the samples; lag in samples of 1 ms).\n"
        );
        let _ = writeln!(
            s,
            "| quantity | {} |\n|---|{}",
            ctls.join(" | "),
            "---|".repeat(ctls.len())
        );
        for m in BEHAVIOUR {
            let cells: Vec<String> = ctls
                .iter()
                .map(|c| match find(c, co, m) {
                    Some(i) if lo[i].is_finite() => {
                        format!("{:.4} [{:.4}, {:.4}]", mean[i], lo[i], hi[i])
                    }
                    Some(i) => format!("{:.4}", mean[i]),
                    None => "–".into(),
                })
                .collect();
            let _ = writeln!(s, "| {m} | {} |", cells.join(" | "));
        }
        if find(PAIR, co, PAIRED[0].0).is_some() {
            let cells: Vec<String> = PAIRED
                .iter()
                .filter_map(|(m, label)| {
                    let i = find(PAIR, co, m)?;
                    match (imp[i], ilo[i], ihi[i]) {
                        (Some(x), Some(a), Some(b)) => {
                            Some(format!("{label} {x:+.2} [{a:+.2}, {b:+.2}]"))
                        }
                        _ => None,
                    }
                })
                .collect();
            let coef = |c: &str| {
                find(c, co, "rear_damping_mean")
                    .map_or("–".to_string(), |i| format!("{:.0}", mean[i]))
            };
            let _ = writeln!(
                s,
                "\nPreview against its no-preview twin (`rear_lqr`), % (positive: the preview is better), paired by road seed, 95 % interval: {}. Mean rear coefficient \\[N·s/m\\]: rear_lqr {}, preview {}.",
                cells.join("; "),
                coef("rear_lqr"),
                coef("preview")
            );
        }
    }
    Ok(s)
}

impl Stage for MdofLookupReport {
    const NAME: &'static str = "mdof_lookup_report";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Presentation;
    const ABOUT: &'static str = "half-car lookup table on both axles: `half_car_lookup.md`";
    const COLUMNS: &'static [(&'static str, &'static str)] =
        &[("file", "side output"), ("what", "its content")];
    type Params = Params;

    fn expand(_exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let (Some(d), Some(t)) = (
            dag.find("mdof_lookup_design", super::mdof_lookup_design::VARIANT),
            dag.find("mdof_lookup", ""),
        ) else {
            return Ok(());
        };
        dag.add::<MdofLookupReport>(
            "",
            &Params {},
            vec![("design".into(), d), ("summary".into(), t)],
        )?;
        Ok(())
    }

    fn run(_p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let md = markdown(inputs.one("design")?, inputs.one("summary")?)?;
        let name = "half_car_lookup.md".to_string();
        Ok(Output {
            table: Table::builder()
                .with_str("file", vec![name.clone()])
                .with_str(
                    "what",
                    vec!["half-car lookup table: designs, thresholds, improvements".to_string()],
                )
                .build()?,
            sides: vec![(name, Side::Text(md))],
        })
    }

    fn side_name(_variant: &str, side: &str) -> String {
        side.to_string()
    }
}
