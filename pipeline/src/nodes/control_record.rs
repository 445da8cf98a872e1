//! `control_record`: time histories of every controller of
//! `controllers.laws` on one recorded road (`outputs.rrd_seeds`), side by
//! side: re-simulated from the same parameters and inputs as their
//! `control_run` nodes (deterministic, milliseconds per run). Writes the
//! histories at 100 Hz as Parquet (`time_s`, `road_m` — the road the
//! tyre follows, with `road_raw_m` the profile beside it where the tyre
//! envelops an obstacle — then
//! `<controller>__<signal>` columns and `<controller>__design`, the index
//! of the law's design in force, whose `ks` and damping are the `ks` and
//! `damping` columns) and one rerun recording with an entity per
//! controller and signal, so the viewer overlays the controllers of a
//! signal, the design index a step line. On a car (`vehicle_model`) each
//! corner is a controller trace of its own, `<controller>_<corner>` (the
//! road column is the front left track). A presentation stage.

use super::control_run::{self, inputs_of, params_of};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::recording::{Recording, Series, View, WriteOptions};
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress, Side};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::scenario::QUARTER_CORNER;

/// The stage.
pub struct ControlRecord;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// `(name, run parameters)` of every controller, in file order.
    pub runs: Vec<(String, control_run::Params)>,
    /// Rate of the stored histories \[Hz\].
    pub rate_hz: f64,
}

/// The signals recorded per controller, with units.
pub const SIGNALS: [(&str, &str); 5] = [
    ("sprung_accel", "m/s²"),
    ("suspension_deflection", "m"),
    ("dynamic_tire_load", "N"),
    ("damping", "N·s/m"),
    ("ks", "N/m"),
];

impl Stage for ControlRecord {
    const NAME: &'static str = "control_record";
    // 2: the recording's layout, name and own application id (the table is unchanged).
    // 3: the design in force of every controller, in the table and the recording.
    const VERSION: u32 = 3;
    const KIND: Kind = Kind::Presentation;
    const ABOUT: &'static str =
        "every controller's time histories on a recorded road: Parquet, .rrd";
    const COLUMNS: &'static [(&'static str, &'static str)] = &[
        ("time_s", "s"),
        (
            "road_m",
            "m (the road the tyre follows: enveloped where controllers.corner.enveloping applies)",
        ),
        (
            "road_raw_m",
            "m (with enveloping only: the profile under the contact point)",
        ),
        (
            "<controller>__<signal>",
            "see control_record::SIGNALS (<controller>_<corner> on a car)",
        ),
        (
            "<controller>__design",
            "index of the law's design in force (0 = first)",
        ),
    ];
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        if exp.controllers.laws.is_empty() {
            return Ok(());
        }
        let laws = exp
            .controller_laws()
            .map_err(|(f, m)| FieldError::new(f, m))?;
        let seeds = exp.sweep.seed.values();
        for m in control_run::masses(exp) {
            for c in &exp.sweep.course {
                for &s in exp.outputs.rrd_seeds.iter().filter(|s| seeds.contains(s)) {
                    let mut inputs = vec![];
                    let mut runs = vec![];
                    for (name, law) in &laws {
                        for input in inputs_of(dag, law, c, s) {
                            if !inputs.contains(&input) {
                                inputs.push(input);
                            }
                        }
                        runs.push((name.clone(), params_of(exp, law, m, c, s)?));
                    }
                    let p = Params {
                        runs,
                        rate_hz: 100.0,
                    };
                    dag.add::<ControlRecord>(super::evaluate::variant(m, c, s), &p, inputs)?;
                }
            }
        }
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let Some((_, first)) = p.runs.first() else {
            return Err(NodeError::Other("control_record: no controller".into()));
        };
        let (raw, spans) = super::events::course_profile(inputs, &first.segments)?;
        let prof = super::events::followed(raw.clone(), &spans, &first.segments, first.envelope_m)?;
        let dt = prof.dt;
        let step = ((1.0 / (p.rate_hz * dt)).round() as usize).max(1);
        let idx: Vec<usize> = (0..prof.steps()).step_by(step).collect();
        let pick = |v: &[f64]| idx.iter().map(|&i| v[i]).collect::<Vec<f64>>();
        let time: Vec<f64> = idx.iter().map(|&i| i as f64 * dt).collect();
        // The road channel is the road the tyre follows; with enveloping
        // on, the profile under the contact point beside it.
        let mut b = Table::builder()
            .with_f64("time_s", time.clone())
            .with_f64("road_m", pick(&prof.elevation));
        let mut series = vec![Series::new("road/elevation", pick(&prof.elevation))];
        if first.envelope_m.is_some() {
            b = b.with_f64("road_raw_m", pick(&raw.elevation));
            series.push(Series::new("road/profile", pick(&raw.elevation)));
        }
        // On a car every corner is a trace of its own, `<entry>_<corner>`.
        let mut labels = vec![];
        for (name, run) in &p.runs {
            let (_, corners) = control_run::simulate(run, &prof, inputs)?;
            for cr in &corners {
                let (v, h) = (&cr.vehicle, &cr.history);
                let label = if cr.name == QUARTER_CORNER {
                    name.clone()
                } else {
                    format!("{name}_{}", cr.name)
                };
                let load: Vec<f64> = h.tire_deflection.iter().map(|y| -v.kt() * y).collect();
                let signals: [&[f64]; 5] = [
                    &h.sprung_accel,
                    &h.suspension_deflection,
                    &load,
                    &h.damping,
                    &h.ks,
                ];
                for ((sig, _), x) in SIGNALS.iter().zip(signals) {
                    let values = pick(x);
                    b = b.with_f64(&format!("{label}__{sig}"), values.clone());
                    series.push(Series::new(format!("{sig}/{label}"), values));
                }
                let design: Vec<u8> = idx.iter().map(|&i| h.design[i]).collect();
                b = b.with_i64(
                    &format!("{label}__design"),
                    design.iter().map(|&d| i64::from(d)).collect(),
                );
                series.push(Series::from_states(format!("design/{label}"), design));
                labels.push(label);
            }
        }
        let id = format!(
            "controllers_{}kg_{}_s{}",
            first.mass_kg, first.course, first.seed
        );
        let rec = Recording {
            // Not `susplab`: the viewer keeps one layout per application, and this
            // recording's entities differ from those of `record`'s.
            application_id: "susplab_controllers".into(),
            recording_id: id,
            time_s: time,
            series,
        };
        let stepped = labels
            .iter()
            .flat_map(|n| [format!("ks/{n}"), format!("design/{n}")])
            .collect();
        // One panel per signal with every controller overlaid (the stiffness last of them),
        // the road beneath.
        let mut views: Vec<View> = SIGNALS
            .iter()
            .map(|(sig, _)| View::new(*sig, labels.iter().map(|n| format!("{sig}/{n}"))))
            .collect();
        views.push(View::new(
            "design",
            labels.iter().map(|n| format!("design/{n}")),
        ));
        // The followed road, and with enveloping the profile under the point.
        let road: &[&str] = if first.envelope_m.is_some() {
            &["road/elevation", "road/profile"]
        } else {
            &["road/elevation"]
        };
        views.push(View::new("road", road.iter().copied()));
        Ok(Output::table(b.build()?).with(
            "controllers.rrd",
            Side::Recording(rec, WriteOptions { stepped, views }),
        ))
    }

    fn stable_name(variant: &str) -> String {
        format!("controllers/timehistory/{variant}.parquet")
    }
    fn side_name(variant: &str, side: &str) -> String {
        match side {
            "controllers.rrd" => format!("rrd/controllers_{variant}.rrd"),
            other => format!("controllers/{variant}_{other}"),
        }
    }
}
