//! `mdof_lookup_record`: the half car's body motion and wheels on one
//! recorded road (`vehicle_model.lookup.record_seeds`) for every
//! classification side by side (passive, once, per axle), re-simulated
//! from the same parameters and inputs as their `mdof_lookup_run` nodes
//! (deterministic). Writes the histories at 100 Hz as Parquet (`time_s`,
//! `front_road_m`, `rear_road_m`, then `<controller>__<signal>` columns)
//! and one rerun recording with an entity per signal and controller, so the
//! viewer overlays the classifications of a signal: body bounce and pitch,
//! seat acceleration, per axle wheel hop (the wheel's displacement), the
//! suspension deflection and the axle's controller state; for the rear
//! laws (`rear_lqr`, `preview`) also the commanded rear damper coefficient
//! (`<controller>__rear_damping`, N·s/m). A presentation stage.

use super::mdof_lookup_run::{self, inputs_of, modes, params_of, simulate_run};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::recording::{Recording, Series, View, WriteOptions};
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress, Side};
use crate::table::Table;
use serde::{Deserialize, Serialize};

/// The stage.
pub struct MdofLookupRecord;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Every classification's run parameters, passive first.
    pub runs: Vec<mdof_lookup_run::Params>,
    /// Rate of the stored histories \[Hz\].
    pub rate_hz: f64,
}

/// The signals recorded per classification, with units.
pub const SIGNALS: [(&str, &str); 9] = [
    ("bounce", "m"),
    ("pitch", "rad"),
    ("seat_accel", "m/s²"),
    ("front_wheel_hop", "m"),
    ("rear_wheel_hop", "m"),
    ("front_suspension_deflection", "m"),
    ("rear_suspension_deflection", "m"),
    ("front_state", "state 1..4 (0: passive)"),
    ("rear_state", "state 1..4 (0: passive)"),
];

impl Stage for MdofLookupRecord {
    const NAME: &'static str = "mdof_lookup_record";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Presentation;
    const ABOUT: &'static str =
        "half car body motion and wheels on a recorded road, every classification: Parquet, .rrd";
    const COLUMNS: &'static [(&'static str, &'static str)] = &[
        ("time_s", "s"),
        ("front_road_m", "m"),
        ("rear_road_m", "m"),
        ("<controller>__<signal>", "see mdof_lookup_record::SIGNALS"),
    ];
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let Some(l) = exp.vehicle_model.as_ref().and_then(|v| v.lookup.as_ref()) else {
            return Ok(());
        };
        let seeds = exp.sweep.seed.values();
        for &s in &l.record_seeds {
            if !seeds.contains(&s) {
                return Err(FieldError::new(
                    "vehicle_model.lookup.record_seeds",
                    format!("seed {s} is not among sweep.seed: record a seed that is run"),
                ));
            }
        }
        for c in &exp.sweep.course {
            for &s in &l.record_seeds {
                let mut inputs = vec![];
                let mut runs = vec![];
                for m in modes(exp) {
                    for input in inputs_of(dag, m, c, s) {
                        if !inputs.contains(&input) {
                            inputs.push(input);
                        }
                    }
                    runs.push(params_of(exp, m, c, s)?);
                }
                let p = Params {
                    runs,
                    rate_hz: 100.0,
                };
                dag.add::<MdofLookupRecord>(format!("{c}_s{s}"), &p, inputs)?;
            }
        }
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let Some(first) = p.runs.first() else {
            return Err(NodeError::Other("mdof_lookup_record: no run".into()));
        };
        let mut b = Table::builder();
        let mut series = vec![];
        let mut time = vec![];
        let mut stepped = vec![];
        let mut damped = vec![];
        for (i, run) in p.runs.iter().enumerate() {
            let (_, prof, r) = simulate_run(run, inputs)?;
            let h = &r.history;
            let dt = h.dt;
            let step = ((1.0 / (p.rate_hz * dt)).round() as usize).max(1);
            let idx: Vec<usize> = (0..h.bounce.len()).step_by(step).collect();
            let pick = |v: &[f64]| idx.iter().map(|&i| v[i]).collect::<Vec<f64>>();
            let wheel = |susp: &[f64], body: &dyn Fn(usize) -> f64| -> Vec<f64> {
                idx.iter().map(|&k| body(k) - susp[k]).collect()
            };
            let (a, bb) = {
                let c = super::mdof_lookup_design::half_car(&run.problem)?;
                (c.a(), c.b())
            };
            if i == 0 {
                time = idx.iter().map(|&k| k as f64 * dt).collect();
                b = b.with_f64("time_s", time.clone());
                let front = pick(&prof.elevation);
                let speeds: Vec<f64> = run.segments.iter().map(|s| s.speed_kmh / 3.6).collect();
                let rear_track =
                    stages::vehicles::track::Track::from_profile(&prof).delayed(&speeds, a + bb)?;
                let rear = pick(&rear_track.elevation);
                b = b
                    .with_f64("front_road_m", front.clone())
                    .with_f64("rear_road_m", rear.clone());
                series.push(Series::new("road/front", front));
                series.push(Series::new("road/rear", rear));
            }
            let states = |s: &[u8]| idx.iter().map(|&k| s[k] as f64).collect::<Vec<f64>>();
            let fw = wheel(&h.front.suspension_deflection, &|k| {
                h.bounce[k] - a * h.pitch[k]
            });
            let rw = wheel(&h.rear.suspension_deflection, &|k| {
                h.bounce[k] + bb * h.pitch[k]
            });
            let signals: [Vec<f64>; 9] = [
                pick(&h.bounce),
                pick(&h.pitch),
                pick(&h.seat_accel),
                fw,
                rw,
                pick(&h.front.suspension_deflection),
                pick(&h.rear.suspension_deflection),
                states(&r.front_state),
                states(&r.rear_state),
            ];
            let name = run.mode.name();
            for ((sig, _), values) in SIGNALS.iter().zip(signals) {
                b = b.with_f64(&format!("{name}__{sig}"), values.clone());
                series.push(Series::new(format!("{sig}/{name}"), values));
            }
            if !r.rear_damping.is_empty() {
                let c = pick(&r.rear_damping);
                b = b.with_f64(&format!("{name}__rear_damping"), c.clone());
                series.push(Series::new(format!("rear_damping/{name}"), c));
                damped.push(format!("rear_damping/{name}"));
            }
            stepped.push(format!("front_state/{name}"));
            stepped.push(format!("rear_state/{name}"));
        }
        let rec = Recording {
            // Its own application id: the viewer keeps one layout per
            // application, and these entities are not those of `record`.
            application_id: "susplab_half_car".into(),
            recording_id: format!("half_car_{}_s{}", first.course, first.seed),
            time_s: time,
            series,
        };
        // One panel per signal with every classification overlaid, the
        // roads beneath.
        let mut views: Vec<View> = SIGNALS
            .iter()
            .map(|(sig, _)| {
                View::new(
                    *sig,
                    p.runs.iter().map(|r| format!("{sig}/{}", r.mode.name())),
                )
            })
            .collect();
        if !damped.is_empty() {
            views.push(View::new("rear_damping", damped));
        }
        views.push(View::new("road", ["road/front", "road/rear"]));
        Ok(Output::table(b.build()?).with(
            "half_car.rrd",
            Side::Recording(rec, WriteOptions { stepped, views }),
        ))
    }

    fn stable_name(variant: &str) -> String {
        format!("half_car_lookup/timehistory/{variant}.parquet")
    }
    fn side_name(variant: &str, side: &str) -> String {
        match side {
            "half_car.rrd" => format!("rrd/half_car_{variant}.rrd"),
            other => format!("half_car_lookup/{variant}_{other}"),
        }
    }
}
