//! `full_car_record`: the full car's body motion — bounce, pitch and roll
//! with their accelerations and the seat's vertical acceleration — beside
//! the four wheels' signals, on one recorded road of each swept course
//! (`outputs.rrd_seeds` among `sweep.seed`). The car is the experiment's
//! passive full car (`vehicle.passive_*` on every wheel, the anti-roll
//! bars at the lower bound of `vehicle_model.anti_roll_n_m_per_rad`, as
//! the design search's base car); the left track is the course's road of
//! that seed and the right one follows `vehicle_model.coherence`
//! (`stages::vehicles::track::synthesize_pair`), the rear axle meeting both
//! a wheelbase later in distance. Simulated by the exact discretisation of
//! `stages::vehicles::fullcar::simulate` from the stationary state.
//!
//! Writes the histories at 100 Hz as Parquet
//! (`full_car/timehistory/<course>_s<seed>.parquet`: `time_s`, the four
//! tracks' elevations `road_<wheel>_m`, then the [`BODY_SIGNALS`] and per
//! wheel (`LF`, `RF`, `LR`, `RR`) the [`WHEEL_SIGNALS`]) and one rerun
//! recording (`rrd/full_car_<course>_s<seed>.rrd`): panels of one unit
//! each for the body's bounce, pitch and roll, its accelerations, per wheel
//! signal the four wheels overlaid, and the roads beneath. A presentation
//! stage; it reads no other node.

use super::common::{SegmentP, course, segments_of};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::experiment::vehicle_model::ModelKind;
use crate::recording::{Recording, Series, View, WriteOptions};
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress, Side};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::road::Band;
use stages::vehicles::fullcar::{FullCar, FullCarParams, WHEELS, simulate};
use stages::vehicles::track::{Coherence, segment_speeds, synthesize_pair};

/// The stage.
pub struct FullCarRecord;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// The passive full car.
    pub car: FullCarParams,
    /// Left–right coherence of the tracks.
    pub coherence: Coherence,
    /// Course name.
    pub course: String,
    /// Its segments.
    pub segments: Vec<SegmentP>,
    /// Road seed.
    pub seed: u64,
    /// Simulation step \[s\].
    pub dt_s: f64,
    /// Road band \[Hz\].
    pub band_hz: [f64; 2],
    /// Rate of the stored histories \[Hz\].
    pub rate_hz: f64,
}

/// The body's signals, with units.
pub const BODY_SIGNALS: [(&str, &str); 7] = [
    ("bounce", "m"),
    ("pitch", "rad (nose down positive)"),
    ("roll", "rad (left side up positive)"),
    ("bounce_accel", "m/s²"),
    ("pitch_accel", "rad/s²"),
    ("roll_accel", "rad/s²"),
    ("seat_accel", "m/s² (vertical, at the seat)"),
];

/// Each wheel's signals, with units.
pub const WHEEL_SIGNALS: [(&str, &str); 3] = [
    ("suspension_deflection", "m"),
    ("tire_deflection", "m"),
    ("unsprung_accel", "m/s²"),
];

impl Stage for FullCarRecord {
    const NAME: &'static str = "full_car_record";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Presentation;
    const ABOUT: &'static str = "full car body motion (bounce, pitch, roll) beside the four wheels on a recorded road: Parquet, .rrd";
    const COLUMNS: &'static [(&'static str, &'static str)] = &[
        ("time_s", "s"),
        ("road_<wheel>_m", "m: the track under wheel LF, RF, LR, RR"),
        ("<body signal>", "see full_car_record::BODY_SIGNALS"),
        ("<wheel>__<signal>", "see full_car_record::WHEEL_SIGNALS"),
    ];
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let Some(vm) = exp
            .vehicle_model
            .as_ref()
            .filter(|v| v.kind == ModelKind::FullCar)
        else {
            return Ok(());
        };
        let problem = super::mdof_search::ProblemP::of(exp, vm)?;
        let seeds = exp.sweep.seed.values();
        for c in &exp.sweep.course {
            for &s in exp.outputs.rrd_seeds.iter().filter(|s| seeds.contains(s)) {
                let p = Params {
                    car: problem.car,
                    coherence: vm.coherence.coherence(),
                    course: c.clone(),
                    segments: segments_of(exp, c),
                    seed: s,
                    dt_s: exp.simulation.dt_s,
                    band_hz: exp.objectives.band_hz,
                    rate_hz: 100.0,
                };
                dag.add::<FullCarRecord>(format!("{c}_s{s}"), &p, vec![])?;
            }
        }
        Ok(())
    }

    fn run(p: Params, _inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let car = FullCar::new(p.car)?;
        let road = course(&p.segments)?;
        let band = Band::new(p.band_hz[0], p.band_hz[1])?;
        let front = synthesize_pair(&road, p.dt_s, band, p.seed, p.coherence, p.car.track)?;
        let rear = front.delayed(&segment_speeds(&road), car.wheelbase())?;
        let h = simulate(&car, &front, &rear)?;
        let step = ((1.0 / (p.rate_hz * h.dt)).round() as usize).max(1);
        let idx: Vec<usize> = (0..h.bounce.len()).step_by(step).collect();
        let pick = |v: &[f64]| idx.iter().map(|&i| v[i]).collect::<Vec<f64>>();
        let time: Vec<f64> = idx.iter().map(|&k| k as f64 * h.dt).collect();
        let mut b = Table::builder().with_f64("time_s", time.clone());
        let mut series = vec![];
        let tracks = [&front.left, &front.right, &rear.left, &rear.right];
        for (w, t) in WHEELS.iter().zip(tracks) {
            let z = pick(&t.elevation);
            b = b.with_f64(&format!("road_{w}_m"), z.clone());
            series.push(Series::new(format!("road/{w}"), z));
        }
        let body: [&Vec<f64>; 7] = [
            &h.bounce,
            &h.pitch,
            &h.roll,
            &h.bounce_accel,
            &h.pitch_accel,
            &h.roll_accel,
            &h.seat_accel,
        ];
        for ((name, _), v) in BODY_SIGNALS.iter().zip(body) {
            let v = pick(v);
            b = b.with_f64(name, v.clone());
            series.push(Series::new(format!("body/{name}"), v));
        }
        for (w, wh) in WHEELS.iter().zip(&h.wheels) {
            let sig: [&Vec<f64>; 3] = [
                &wh.suspension_deflection,
                &wh.tire_deflection,
                &wh.unsprung_accel,
            ];
            for ((name, _), v) in WHEEL_SIGNALS.iter().zip(sig) {
                let v = pick(v);
                b = b.with_f64(&format!("{w}__{name}"), v.clone());
                series.push(Series::new(format!("{name}/{w}"), v));
            }
        }
        let rec = Recording {
            // Its own application id: one viewer layout per application.
            application_id: "susplab_full_car".into(),
            recording_id: format!("full_car_{}_s{}", p.course, p.seed),
            time_s: time,
            series,
        };
        let body_view = |names: &[&str]| {
            names
                .iter()
                .map(|n| format!("body/{n}"))
                .collect::<Vec<_>>()
        };
        // Panels share a unit: metres apart from radians.
        let mut views = vec![
            View::new("bounce (m)", body_view(&["bounce"])),
            View::new("pitch and roll (rad)", body_view(&["pitch", "roll"])),
            View::new(
                "bounce and seat acceleration (m/s²)",
                body_view(&["bounce_accel", "seat_accel"]),
            ),
            View::new(
                "pitch and roll acceleration (rad/s²)",
                body_view(&["pitch_accel", "roll_accel"]),
            ),
        ];
        for (name, _) in WHEEL_SIGNALS {
            views.push(View::new(
                name,
                WHEELS.iter().map(|w| format!("{name}/{w}")),
            ));
        }
        views.push(View::new(
            "road",
            WHEELS.iter().map(|w| format!("road/{w}")),
        ));
        Ok(Output::table(b.build()?).with(
            "full_car.rrd",
            Side::Recording(
                rec,
                WriteOptions {
                    stepped: vec![],
                    views,
                },
            ),
        ))
    }

    fn stable_name(variant: &str) -> String {
        format!("full_car/timehistory/{variant}.parquet")
    }
    fn side_name(variant: &str, side: &str) -> String {
        match side {
            "full_car.rrd" => format!("rrd/full_car_{variant}.rrd"),
            other => format!("full_car/{variant}_{other}"),
        }
    }
}
