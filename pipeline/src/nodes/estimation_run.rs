//! `estimation_run`: one road estimator behind one sensor case over one
//! road realisation, in closed loop (its state picks the design among the
//! thesis' four, `stages::estimators::policy`) or open loop (one fixed
//! design), with the ride metrics and the estimator's behaviour per part
//! in the long schema. One node per (estimator, sensor, loop, speed, mass,
//! course, seed). The course is the named course with every segment's
//! speed replaced by the run's (or its own speeds); its road comes from a
//! `road` node, the thesis' own where the segments are the same, so a
//! `count_rule` run with an ideal sensor in closed loop drives exactly the
//! road `evaluate` drives. The sensor's noise is seeded by the road seed:
//! every estimator of one (sensor, seed) reads the same noise. In closed
//! loop the experiment's `controller.stiffness_lag_s`, if any, lags every
//! estimator's stiffness changes as it lags the thesis' controller's.
//!
//! **Metrics** (the segment's *class state* is the controller state of
//! its ISO 8608 class, `stages::evaluation::class_state`):
//!
//! - per part (`segment_<i>`, `whole`): the five ride metrics of
//!   `stages::evaluation::METRICS`, `switches`, `false_switches` (switches
//!   that leave the class state of the segment they happen in);
//! - per segment whose class state differs from the previous segment's (a
//!   class change at a known time): `detection_delay_s`, seconds from the
//!   segment's start until the estimator first holds the new class state
//!   (null if it never does within the segment), and `missed` (1 if never);
//! - `whole`: `switches_per_h`, `false_switches_per_h`, `correct_share`
//!   (share of the time in the class state), and the confusion matrix as
//!   `share_true<t>_est<e>`, the share of the time on class-state-`t` road
//!   spent in state `e` (rows `t` that the course visits).
//!
//! Side output `states.parquet`: the state sequence, run-length coded, as
//! `evaluate` writes it.

use super::common::profile_from_table;
use super::common::{SegmentP, VehicleP, designs_from, mass_tag, segments_of, thresholds_from};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::experiment::estimation::{EstimatorEntry, EstimatorKind, LoopKind, SensorCase};
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress, Side};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::controller::LookupSettings;
use stages::estimators::filtered::{FilterSettings, Filtered};
use stages::estimators::policy::{
    EstimatorLaw, SpeedSchedule, Watch, closed_loop_history, open_loop_history,
};
use stages::estimators::psd_fit::{PsdFit, PsdFitSettings};
use stages::estimators::rms_corrected::{
    RmsCorrected, RmsCorrectedSettings, unsprung_variance_per_s0,
};
use stages::estimators::table_rule::TableRule;
use stages::estimators::{Conditions, RoadEstimator};
use stages::evaluation::{self, METRICS};
use stages::road::{Band, RoadClass};
use stages::sensors::SensorSpec;
use stages::sim::History;
use stages::vehicle::{Suspension, Vehicle};

/// The stage.
pub struct EstimationRun;

/// An estimator, resolved (no name: renaming an entry recomputes nothing).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EstimatorP {
    /// Which estimator.
    pub kind: EstimatorKind,
    /// The count rule's settings (the experiment's `controller`, with
    /// the entry's hysteresis where it gives one); `count_rule` only.
    pub lookup: Option<LookupSettings>,
    /// Hysteresis on the class bounds of `S0` (not `count_rule`).
    pub hysteresis: f64,
    /// Minimum dwell \[s\].
    pub min_dwell_s: f64,
    /// Whether the estimator is told the noise variance.
    pub known_noise: bool,
    /// The spectral estimators' window and decision period \[s\], the
    /// experiment's `controller.window_s` and `controller.deadband_s`
    /// (`rms_corrected`, `psd_fit`); absent at the thesis' 10.02 s and 5 s,
    /// which they take by default, so those runs keep their keys.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub timing: Option<Timing>,
}

/// A spectral estimator's window and decision period \[s\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Timing {
    /// Window \[s\].
    pub window_s: f64,
    /// Decision period \[s\].
    pub period_s: f64,
}

impl Timing {
    /// The controller's timing, in seconds.
    fn of(l: &LookupSettings) -> Self {
        Self {
            window_s: l.window as f64 / l.sample_rate_hz,
            period_s: l.deadband as f64 / l.sample_rate_hz,
        }
    }
}

impl EstimatorP {
    /// The entry resolved against the experiment.
    pub fn of(exp: &Experiment, e: &EstimatorEntry) -> Self {
        let lookup = (e.kind == EstimatorKind::CountRule).then(|| {
            let mut l = exp.controller.lookup();
            if e.hysteresis > 0.0 {
                l.hysteresis = e.hysteresis;
            }
            l
        });
        Self {
            kind: e.kind,
            lookup,
            hysteresis: if e.kind == EstimatorKind::CountRule {
                0.0
            } else {
                e.hysteresis
            },
            min_dwell_s: e.min_dwell_s,
            known_noise: e.known_noise && e.kind != EstimatorKind::CountRule,
            timing: {
                let t = Timing::of(&exp.controller.lookup());
                (e.kind != EstimatorKind::CountRule && t != Timing::of(&LookupSettings::default()))
                    .then_some(t)
            },
        }
    }

    /// The estimator for a sensor of rate `fs` \[Hz\] and error variance
    /// `noise_variance` \[m²/s⁴\], over the objectives' `band`. Windows
    /// and decision periods are [`EstimatorP::timing`] (default the
    /// thesis' 10.02 s and 5 s) at `fs`; `psd_fit`'s Welch segment keeps
    /// its share of the window.
    pub fn build(
        &self,
        thresholds: Option<stages::controller::Thresholds>,
        fs: f64,
        noise_variance: f64,
        band: Band,
    ) -> Result<Box<dyn RoadEstimator>, NodeError> {
        let nv = if self.known_noise {
            noise_variance
        } else {
            0.0
        };
        let scale = |n: usize| ((n as f64) * fs / 100.0).round().max(2.0) as usize;
        // A changed timing at the sensor's rate (samples of `fs`).
        let at = |s: f64| (s * fs).round().max(2.0) as usize;
        let (window, period) = match self.timing {
            Some(t) => (Some(at(t.window_s)), Some(at(t.period_s))),
            None => (None, None),
        };
        let inner: Box<dyn RoadEstimator> = match self.kind {
            EstimatorKind::CountRule => {
                let l = self
                    .lookup
                    .ok_or_else(|| NodeError::Other("count_rule without settings".into()))?;
                let t = thresholds
                    .ok_or_else(|| NodeError::Other("count_rule without thresholds".into()))?;
                Box::new(TableRule::new(l, t)?)
            }
            EstimatorKind::RmsCorrected => {
                let d = RmsCorrectedSettings::default();
                Box::new(RmsCorrected::new(RmsCorrectedSettings {
                    sample_rate_hz: fs,
                    window: window.unwrap_or_else(|| scale(d.window)),
                    decision_period: period.unwrap_or_else(|| scale(d.decision_period)),
                    noise_variance: nv,
                    band,
                    ..d
                })?)
            }
            EstimatorKind::PsdFit => {
                let d = PsdFitSettings::default();
                Box::new(PsdFit::new(PsdFitSettings {
                    sample_rate_hz: fs,
                    window: window.unwrap_or_else(|| scale(d.window)),
                    segment: match window {
                        Some(w) => {
                            ((w * d.segment) as f64 / d.window as f64).round().max(2.0) as usize
                        }
                        None => scale(d.segment),
                    },
                    decision_period: period.unwrap_or_else(|| scale(d.decision_period)),
                    noise_variance: nv,
                    ..d
                })?)
            }
        };
        if self.hysteresis == 0.0 && self.min_dwell_s == 0.0 {
            return Ok(inner);
        }
        Ok(Box::new(Filtered::new(
            inner,
            FilterSettings {
                hysteresis: self.hysteresis,
                min_dwell_s: self.min_dwell_s,
            },
        )?))
    }
}

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Vehicle.
    pub vehicle: VehicleP,
    /// The estimator.
    pub estimator: EstimatorP,
    /// The sensor case (its name is not read).
    pub sensor: SensorCase,
    /// Closed or open loop.
    pub loop_kind: LoopKind,
    /// State of the fixed design (open loop only).
    pub open_state: Option<usize>,
    /// Band of the roads and of the gains \[Hz\].
    pub band_hz: [f64; 2],
    /// Course name.
    pub course: String,
    /// Its segments as driven.
    pub segments: Vec<SegmentP>,
    /// The speed the course is driven at \[km/h\] (none: its own).
    pub speed_kmh: Option<f64>,
    /// Road and sensor seed.
    pub seed: u64,
    /// Sprung mass \[kg\].
    pub mass_kg: f64,
    /// The experiment's first-order lag on stiffness changes \[s\]
    /// (`controller.stiffness_lag_s`), in closed loop only: the spring's
    /// physics, whichever estimator picks the design. Absent when none, so
    /// the keys of runs without a lag are as before.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness_lag_s: Option<f64>,
}

/// Output columns and units.
pub const COLUMNS: [(&str, &str); 9] = [
    ("mass_kg", "kg"),
    (
        "speed_kmh",
        "km/h (NaN: the course's own speeds, not all equal)",
    ),
    ("course", "name"),
    ("seed", "road and sensor seed"),
    ("part", "segment_<i> or whole"),
    ("metric", "name"),
    ("value", "see unit (null: not detected)"),
    ("model", "quarter_car"),
    ("unit", "unit of value"),
];

/// Tag of a speed in variants: `40kmh`, or `own`.
pub fn speed_tag(v: Option<f64>) -> String {
    v.map_or("own".to_string(), |v| format!("{v}kmh"))
}

/// The variant of one run.
#[allow(clippy::too_many_arguments)]
pub fn variant(
    est: &str,
    sensor: &str,
    lp: LoopKind,
    v: Option<f64>,
    m: f64,
    course: &str,
    seed: u64,
) -> String {
    format!(
        "{est}_{sensor}_{}_{}_{}_{course}_s{seed}",
        lp.name(),
        speed_tag(v),
        mass_tag(m)
    )
}

/// One run of the study, in expansion order: estimator, sensor, loop,
/// speed, mass, course, seed.
#[derive(Debug, Clone)]
pub struct Run {
    /// Estimator entry.
    pub estimator: EstimatorEntry,
    /// Sensor case.
    pub sensor: SensorCase,
    /// Loop.
    pub loop_kind: LoopKind,
    /// Speed override \[km/h\].
    pub speed_kmh: Option<f64>,
    /// Sprung mass \[kg\].
    pub mass_kg: f64,
    /// Course.
    pub course: String,
    /// Seed.
    pub seed: u64,
}

impl Run {
    /// Its variant.
    pub fn variant(&self) -> String {
        variant(
            &self.estimator.name,
            &self.sensor.name,
            self.loop_kind,
            self.speed_kmh,
            self.mass_kg,
            &self.course,
            self.seed,
        )
    }
}

/// Every run of the experiment's `estimation` section (empty without
/// estimators).
pub fn runs(exp: &Experiment) -> Vec<Run> {
    let e = &exp.estimation;
    if e.is_empty() {
        return vec![];
    }
    let speeds: Vec<Option<f64>> = if e.speeds_kmh.is_empty() {
        vec![None]
    } else {
        e.speeds_kmh.iter().map(|&v| Some(v)).collect()
    };
    let mut out = vec![];
    for est in &e.estimators {
        for s in e.sensors() {
            for lp in e.loops() {
                for &v in &speeds {
                    for m in exp.estimation_masses() {
                        for c in exp.estimation_courses() {
                            for seed in exp.estimation_seeds() {
                                out.push(Run {
                                    estimator: est.clone(),
                                    sensor: s.clone(),
                                    loop_kind: lp,
                                    speed_kmh: v,
                                    mass_kg: m,
                                    course: c.clone(),
                                    seed,
                                });
                            }
                        }
                    }
                }
            }
        }
    }
    out
}

/// The segments of course `c` driven at `v` (its own speeds for `None`).
pub fn driven_segments(exp: &Experiment, c: &str, v: Option<f64>) -> Vec<SegmentP> {
    let mut segs = segments_of(exp, c);
    if let Some(v) = v {
        for s in &mut segs {
            s.speed_kmh = v;
        }
    }
    segs
}

/// The `road` node of course `c` driven at `v`, seed `s`: the thesis'
/// own where the segments are unchanged, else one added here (variant
/// `<course>@<speed>_s<seed>`).
pub fn road_node(
    exp: &Experiment,
    dag: &mut DagBuilder,
    c: &str,
    v: Option<f64>,
    s: u64,
) -> Result<usize, FieldError> {
    let p = super::road::Params {
        course: driven_segments(exp, c, v),
        dt_s: exp.simulation.dt_s,
        band_hz: exp.objectives.band_hz,
        seed: s,
    };
    let value = serde_json::to_value(&p).map_err(|e| FieldError::new("estimation", e))?;
    if let Some(i) = dag.find("road", &super::road::variant(c, s))
        && dag.node(i).params == value
    {
        return Ok(i);
    }
    let own = super::road::variant(&format!("{c}@{}", speed_tag(v)), s);
    if let Some(i) = dag.find("road", &own) {
        return Ok(i);
    }
    dag.add::<super::road::Road>(own, &p, vec![])
}

/// The parameters of run `r`.
pub fn params_of(exp: &Experiment, r: &Run) -> Params {
    let e = &exp.estimation;
    Params {
        vehicle: VehicleP::of(exp, r.mass_kg),
        estimator: EstimatorP::of(exp, &r.estimator),
        sensor: SensorCase {
            name: String::new(),
            ..r.sensor.clone()
        },
        loop_kind: r.loop_kind,
        open_state: (r.loop_kind == LoopKind::Open).then(|| {
            e.open_loop_design
                .unwrap_or(crate::experiment::estimation::DesignClass::B)
                .state()
        }),
        band_hz: exp.objectives.band_hz,
        course: r.course.clone(),
        segments: driven_segments(exp, &r.course, r.speed_kmh),
        speed_kmh: r.speed_kmh,
        seed: r.seed,
        mass_kg: r.mass_kg,
        stiffness_lag_s: match r.loop_kind {
            LoopKind::Closed => exp.controller.stiffness_lag_s,
            LoopKind::Open => None,
        },
    }
}

/// The class-A signal RMS \[m/s²\]: the A design on the class-A mean road
/// (`S0` = 4e-6 m³) at `speed` \[m/s\], from the frequency domain.
pub fn class_a_rms(v: &Vehicle, a_design: Suspension, speed: f64, band: Band) -> f64 {
    let at = Conditions {
        vehicle: *v,
        suspension: a_design,
        speed,
    };
    (RoadClass::A.geometric_mean() * unsprung_variance_per_s0(&at, band)).sqrt()
}

/// Simulates run `p`: the history, the profile and the sensor used.
pub fn simulate(
    p: &Params,
    inputs: &Inputs,
) -> Result<(History, stages::road::Profile, SensorSpec), NodeError> {
    let v = p.vehicle.vehicle()?;
    let prof = profile_from_table(inputs.one("road")?)?;
    let designs = designs_from(inputs.one("selection")?)?;
    let thresholds = match p.estimator.kind {
        EstimatorKind::CountRule => Some(thresholds_from(inputs.one("thresholds")?)?),
        _ => None,
    };
    let band = Band::new(p.band_hz[0], p.band_hz[1])?;
    let course = super::common::course(&p.segments)?;
    let speeds = SpeedSchedule::from_course(&course, &prof)?;
    let sigma_a = class_a_rms(&v, designs[3], speeds.at(0), band);
    let sensor = p.sensor.spec(sigma_a);
    let est = p.estimator.build(
        thresholds,
        sensor.sample_rate_hz,
        sensor.noise_variance(),
        band,
    )?;
    let mut watch = Watch::new(est, sensor, p.seed, v, speeds, prof.dt)?;
    let h = match p.open_state {
        None => {
            let mut law = EstimatorLaw::new(watch, designs, prof.dt)?
                .with_stiffness_lag(p.stiffness_lag_s)?;
            closed_loop_history(&v, &prof, &mut law)?
        }
        Some(state) => {
            let d = designs[state.clamp(1, 4) - 1];
            open_loop_history(&v, &prof, d, &mut watch)?
        }
    };
    Ok((h, prof, sensor))
}

/// Switches and false switches (leaving the class state `truth[k]` of
/// the sample they happen at) of `states[a..b]`, counted at samples
/// `a+1..b`.
pub fn switch_counts(states: &[u8], truth: &[u8], a: usize, b: usize) -> (usize, usize) {
    let (mut all, mut false_) = (0, 0);
    for k in (a + 1)..b {
        if states[k] != states[k - 1] {
            all += 1;
            if states[k - 1] == truth[k] {
                false_ += 1;
            }
        }
    }
    (all, false_)
}

impl Stage for EstimationRun {
    const NAME: &'static str = "estimation_run";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str = "one road estimator behind one sensor over one road, closed or open loop: ride metrics, switches, detection delays, confusion shares";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    const SIDE_TABLES: &'static [crate::dag::SideTable] = &[crate::dag::SideTable {
        side: "states.parquet",
        about: "the estimator-driven table's state over time, run-length coded",
        columns: &super::evaluate::STATES_COLUMNS,
    }];
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        for r in runs(exp) {
            let p = params_of(exp, &r);
            // A spectral estimator at the controller's changed timing: built
            // here once per run's rate, so an impossible window is refused at
            // plan, naming the field.
            if p.estimator.timing.is_some() {
                let band = stages::road::Band::new(p.band_hz[0], p.band_hz[1])
                    .map_err(|e| FieldError::new("objectives.band_hz", e))?;
                p.estimator
                    .build(None, p.sensor.sample_rate_hz, 0.0, band)
                    .map_err(|e| {
                        FieldError::new(
                            "controller.window_s",
                            format!(
                                "estimator {:?} ({:?}) at the controller's window and dead band: {e}",
                                r.estimator.name, r.estimator.kind
                            ),
                        )
                    })?;
            }
            let road = road_node(exp, dag, &r.course, r.speed_kmh, r.seed)?;
            let mut inputs = vec![
                ("road".to_string(), road),
                ("selection".to_string(), dag.get("selection", "")),
            ];
            if r.estimator.kind == EstimatorKind::CountRule {
                inputs.push(("thresholds".into(), dag.get("thresholds", "")));
            }
            dag.add::<EstimationRun>(r.variant(), &p, inputs)?;
        }
        Ok(())
    }

    /// One run over the course.
    fn work(p: &Params) -> crate::dag::Work {
        crate::dag::Work::simulated(p.segments.iter().map(|s| s.duration_s).sum())
    }
    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let (h, prof, _) = simulate(&p, inputs)?;
        let parts = evaluation::parts(&prof);
        let nseg = parts.len() - 1;
        let n = h.state.len();
        let mut truth = vec![0u8; n];
        let class: Vec<u8> = p
            .segments
            .iter()
            .map(|s| evaluation::class_state(s.s0))
            .collect();
        for (i, part) in parts.iter().take(nseg).enumerate() {
            truth[part.start..part.end].fill(class[i]);
        }
        let mut rows = Rows::default();
        let metrics = evaluation::part_metrics(&h, &parts);
        for (i, (part, vals)) in parts.iter().zip(metrics).enumerate() {
            for ((m, unit), val) in METRICS.iter().zip(vals) {
                rows.push(&part.name, m, Some(val), unit);
            }
            let (sw, fs) = switch_counts(&h.state, &truth, part.start, part.end);
            rows.push(&part.name, "switches", Some(sw as f64), "count");
            rows.push(&part.name, "false_switches", Some(fs as f64), "count");
            if i < nseg {
                rows.push(
                    &part.name,
                    "class_state",
                    Some(class[i] as f64),
                    "state 1..4",
                );
                if i > 0 && class[i] != class[i - 1] {
                    let t = evaluation::time_to_state(
                        &h.state[part.start..part.end],
                        class[i],
                        prof.dt,
                    );
                    rows.push(&part.name, "detection_delay_s", t, "s");
                    rows.push(
                        &part.name,
                        "missed",
                        Some(f64::from(u8::from(t.is_none()))),
                        "count",
                    );
                }
            }
        }
        let hours = n as f64 * prof.dt / 3600.0;
        let (sw, fs) = switch_counts(&h.state, &truth, 0, n);
        rows.push("whole", "switches_per_h", Some(sw as f64 / hours), "1/h");
        rows.push(
            "whole",
            "false_switches_per_h",
            Some(fs as f64 / hours),
            "1/h",
        );
        let correct = h.state.iter().zip(&truth).filter(|(a, b)| a == b).count();
        rows.push(
            "whole",
            "correct_share",
            Some(correct as f64 / n.max(1) as f64),
            "share",
        );
        for t in 1..=4u8 {
            let on = truth.iter().filter(|&&x| x == t).count();
            if on == 0 {
                continue;
            }
            for e in 1..=4u8 {
                let k = h
                    .state
                    .iter()
                    .zip(&truth)
                    .filter(|&(&s, &x)| x == t && s == e)
                    .count();
                rows.push(
                    "whole",
                    &format!("share_true{t}_est{e}"),
                    Some(k as f64 / on as f64),
                    "share",
                );
            }
        }
        let speed = p.speed_kmh.unwrap_or_else(|| {
            let v0 = p.segments.first().map_or(f64::NAN, |s| s.speed_kmh);
            if p.segments.iter().all(|s| s.speed_kmh == v0) {
                v0
            } else {
                f64::NAN
            }
        });
        let k = rows.part.len();
        let table = Table::builder()
            .with_f64("mass_kg", vec![p.mass_kg; k])
            .with_f64("speed_kmh", vec![speed; k])
            .with_str("course", vec![p.course.clone(); k])
            .with_i64("seed", vec![p.seed as i64; k])
            .with_str("part", rows.part)
            .with_str("metric", rows.metric)
            .with_opt_f64("value", rows.value)
            .with_str("model", vec!["quarter_car".to_string(); k])
            .with_str("unit", rows.unit)
            .build()?;
        let runs = evaluation::run_lengths(&h.state);
        let r = runs.len();
        let dt = prof.dt;
        let states = Table::builder()
            .with_f64("mass_kg", vec![p.mass_kg; r])
            .with_str("course", vec![p.course.clone(); r])
            .with_i64("seed", vec![p.seed as i64; r])
            .with_f64("t_start_s", runs.iter().map(|r| r.0 as f64 * dt).collect())
            .with_f64("t_end_s", runs.iter().map(|r| r.1 as f64 * dt).collect())
            .with_i64("state", runs.iter().map(|r| r.2 as i64).collect())
            .build()?;
        Ok(Output::table(table).with("states.parquet", Side::Table(states)))
    }

    fn side_name(variant: &str, side: &str) -> String {
        match side {
            "states.parquet" => format!("estimation_states/{variant}.parquet"),
            _ => format!("estimation_run/{variant}.{side}"),
        }
    }
}

#[derive(Default)]
struct Rows {
    part: Vec<String>,
    metric: Vec<String>,
    value: Vec<Option<f64>>,
    unit: Vec<String>,
}

impl Rows {
    fn push(&mut self, part: &str, metric: &str, value: Option<f64>, unit: &str) {
        self.part.push(part.into());
        self.metric.push(metric.into());
        self.value.push(value);
        self.unit.push(unit.into());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Switches that leave the class state are false, those that reach or
    /// move between wrong states are not: truth 1 throughout, states
    /// 1 2 1 2 2 3 → four switches, 1→2 twice false.
    #[test]
    fn false_switches_leave_the_class_state() {
        let s = [1u8, 2, 1, 2, 2, 3];
        let t = [1u8; 6];
        assert_eq!(switch_counts(&s, &t, 0, 6), (4, 2));
        // A class change at sample 3 (truth 1 → 3): 1→2 at 3 is no longer
        // leaving the class state.
        let t = [1u8, 1, 1, 3, 3, 3];
        assert_eq!(switch_counts(&s, &t, 0, 6), (4, 1));
    }
}
