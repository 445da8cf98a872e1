//! `control_run`: one run of one control law of `controllers.laws` over
//! one road realisation (`stages::closed_loop` through the experiment's
//! hardware), with the metrics of `stages::comparison` per part in the
//! long schema, then per part the shock metrics of `stages::shock`
//! ([`metric_list`]); a lookup law (`lookup_table`, `lookup_skyhook`) then
//! adds the controller metrics of `evaluate` ([`lookup_rows`]). One node
//! per (controller, mass, course, seed), on the same
//! `road` nodes as `evaluate`, so every law is paired seed by seed with
//! every other. The key holds the resolved law, not its name: renaming an
//! entry recomputes nothing.

use super::common::{SegmentP, VehicleP, designs_from, segments_of, thresholds_from};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::experiment::vehicle_model::ModelKind;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::closed_loop::LawHistory;
use stages::comfort::wk_weighted_stationary;
use stages::comparison::{LAW_METRICS, MetricOptions, law_metrics_weighted, settled_parts};
use stages::controller::LookupSettings;
use stages::corner::CornerElements;
use stages::corner::plant::CornerWatch;
use stages::evaluation;
use stages::events::envelope::ENVELOPED;
use stages::hardware::Hardware;
use stages::laws::{LawSpec, LookupParts};
use stages::road::Profile;
use stages::scenario::{Classify, Control, GivenRoad, Model, Roads, Scenario};
use stages::vehicle::{QuarterCar, Suspension, Vehicle};
use stages::vehicles::fullcar::{FullCar, FullCarParams};
use stages::vehicles::track::Coherence;

/// The stage.
pub struct ControlRun;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Vehicle.
    pub vehicle: VehicleP,
    /// The law, resolved.
    pub law: LawSpec,
    /// The lookup table's settings (lookup laws only).
    pub lookup: Option<LookupSettings>,
    /// Damper, sensors, control rate.
    pub hardware: Hardware,
    /// How the metrics are taken.
    pub metrics: MetricOptions,
    /// Course name.
    pub course: String,
    /// Its segments.
    pub segments: Vec<SegmentP>,
    /// Road seed.
    pub seed: u64,
    /// Sprung mass \[kg\] (the whole vehicle's on a car).
    pub mass_kg: f64,
    /// The car the laws run on per corner (`vehicle_model`); absent on the
    /// quarter car, so its keys do not carry it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub car: Option<CarP>,
    /// The nonlinear corner (`controllers.corner`); absent on the thesis'
    /// linear corner, so its keys do not carry it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub corner: Option<CornerElements>,
    /// The tyre's contact patch \[m\] over the course's short obstacles
    /// (`controllers.corner.enveloping`); absent for point contact and on
    /// courses without an enveloped event, so those keys do not carry it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub envelope_m: Option<f64>,
}

/// A car of `vehicle_model` as the laws see it: the whole vehicle at the
/// experiment's passive suspension on every axle, the anti-roll bars at
/// the lower end of their range, and (full car) the coherence of its two
/// tracks. Each corner's law is built for the corner's quarter car
/// (`stages::vehicles::car_plant::CornerModel::corner_vehicle`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CarP {
    /// Half or full car.
    pub kind: ModelKind,
    /// The whole vehicle (the half car is one side of it).
    pub car: FullCarParams,
    /// Left–right coherence (full car; `None` for the half car).
    pub coherence: Option<Coherence>,
}

impl CarP {
    /// The car of the experiment's `vehicle_model`, if any.
    pub fn of(exp: &Experiment) -> Result<Option<Self>, FieldError> {
        let Some(vm) = &exp.vehicle_model else {
            return Ok(None);
        };
        let p = super::mdof_search::ProblemP::of(exp, vm)?;
        Ok(Some(Self {
            kind: p.kind,
            car: p.car,
            coherence: p.coherence,
        }))
    }

    /// The scenario's model.
    pub fn model(&self) -> Result<Model, NodeError> {
        let full = FullCar::new(self.car)?;
        Ok(match (self.kind, self.coherence) {
            (ModelKind::HalfCar, _) => Model::Half(full.symmetric_half()),
            (ModelKind::FullCar, Some(c)) => Model::Full(full, c),
            (ModelKind::FullCar, None) => {
                return Err(NodeError::Other(
                    "a full car without the coherence of its tracks".into(),
                ));
            }
        })
    }
}

/// Output columns and units.
pub const COLUMNS: [(&str, &str); 9] = [
    ("mass_kg", "kg (the whole vehicle's on a car)"),
    ("course", "name"),
    ("seed", "road seed"),
    ("part", "segment_<i> or whole, after the settling time"),
    (
        "metric",
        "name: control_run::metric_list (law, shock, settling)",
    ),
    ("value", "see unit"),
    ("model", "quarter_car, half_car or full_car"),
    (
        "corner",
        "wheel (quarter car); front, rear (half car); LF, RF, LR, RR (full car)",
    ),
    ("unit", "unit of value"),
];

/// Every metric of the table, with its unit, in row order within a part:
/// `stages::comparison::LAW_METRICS`, then `stages::shock::PART_SHOCK_METRICS`
/// (VDV \[m/s^1.75\], MTVV \[m/s²\], MTVV/a_w, VDV/(a_w T^¼), the ISO 2631-1
/// §6.3.3 flag for ratios above 1.5 or 1.75, peak sprung acceleration
/// \[m/s²\], peak stroke \[m\], minimum tyre load \[N\], floored at 0 on the
/// unilateral tyre), then on the segment part of an event
/// `stages::shock::SETTLING_METRIC` \[s\]; a run on a nonlinear corner
/// (`controllers.corner`) adds [`CORNER_METRICS`] for every part after the
/// rest ([`corner_rows`]).
pub fn metric_list() -> Vec<(&'static str, &'static str)> {
    LAW_METRICS
        .iter()
        .chain(&stages::shock::PART_SHOCK_METRICS)
        .chain(std::iter::once(&stages::shock::SETTLING_METRIC))
        .chain(&CORNER_METRICS)
        .copied()
        .collect()
}

/// The controller metrics of a lookup law's run, as `evaluate` takes them
/// for the thesis' semi-active car (`nodes::evaluate::CONTROLLER_METRICS`),
/// in its row order: `switches` over the whole course, then per segment
/// the time from the segment's start until the design in force is the
/// segment's class state (`stages::evaluation::time_to_state` on
/// `design + 1`, the law's state; NaN if never) \[s\], that class state
/// (`class_state`, 1..4) and the switches within the segment (changes
/// between consecutive samples, `stages::evaluation::switches`). The parts
/// are the course's own, from its first sample: the settling time of the
/// other metrics does not apply, so the numbers compare with `evaluate`'s.
/// `(part, metric, value, unit)` rows.
pub fn lookup_rows(
    prof: &stages::road::Profile,
    segments: &[SegmentP],
    design: &[u8],
) -> Vec<(String, &'static str, f64, &'static str)> {
    let states: Vec<u8> = design.iter().map(|d| d + 1).collect();
    let parts = evaluation::parts(prof);
    let units = |name: &str| {
        super::evaluate::CONTROLLER_METRICS
            .iter()
            .find(|m| m.0 == name)
            .map_or("", |m| m.1)
    };
    let mut out = vec![(
        "whole".to_string(),
        "switches",
        evaluation::switches(&states) as f64,
        units("switches"),
    )];
    for (part, seg) in parts.iter().zip(segments) {
        let target = evaluation::class_state(seg.s0);
        let end = part.end.min(states.len());
        let slice = &states[part.start.min(end)..end];
        let t = evaluation::time_to_state(slice, target, prof.dt).unwrap_or(f64::NAN);
        for (name, x) in [
            ("time_to_class_state_s", t),
            ("class_state", target as f64),
            ("switches", evaluation::switches(slice) as f64),
        ] {
            out.push((part.name.clone(), name, x, units(name)));
        }
    }
    out
}

/// The nonlinear corner's metrics ([`CORNER_METRICS`]) of history `h`
/// per part: time airborne (samples the unilateral tyre carried no load,
/// times the step; 0 on the bilateral tyre, whose lift-off is
/// `lift_off_samples`) \[s\], time on a stop \[s\] and the largest stop
/// force \[N\] (`stages::corner::plant::CornerWatch`).
pub fn corner_rows(
    w: &CornerWatch,
    h: &LawHistory,
    parts: &[evaluation::Part],
) -> Vec<(String, &'static str, f64, &'static str)> {
    let mut out = vec![];
    for pt in parts {
        let end = pt.end.min(h.tire_deflection.len());
        let r = pt.start.min(end)..end;
        let air = r
            .clone()
            .filter(|&i| w.airborne(h.tire_deflection[i]))
            .count();
        let touch = r
            .clone()
            .filter(|&i| w.touching(h.suspension_deflection[i]))
            .count();
        let peak = r
            .map(|i| {
                w.stop_force(h.suspension_deflection[i], h.stroke_vel[i])
                    .abs()
            })
            .fold(0.0, f64::max);
        for (name, x) in [
            ("time_airborne_s", air as f64 * h.dt),
            ("stop_contact_s", touch as f64 * h.dt),
            ("stop_force_peak_n", peak),
        ] {
            let unit = CORNER_METRICS
                .iter()
                .find(|m| m.0 == name)
                .map_or("", |m| m.1);
            out.push((pt.name.clone(), name, x, unit));
        }
    }
    out
}

/// The metrics a run on a nonlinear corner adds per part ([`corner_rows`]).
pub const CORNER_METRICS: [(&str, &str); 3] = [
    ("time_airborne_s", "s"),
    ("stop_contact_s", "s"),
    ("stop_force_peak_n", "N"),
];

/// The variant of controller `name` on mass `m`, course `c`, seed `s`.
pub fn variant(name: &str, m: f64, course: &str, seed: u64) -> String {
    format!("{name}_{}", super::evaluate::variant(m, course, seed))
}

/// One corner of a run: its name, the quarter car its law was built for,
/// the design it started in and what it did.
pub struct CornerRun {
    /// `wheel` on a quarter car, else the car's corner name.
    pub name: &'static str,
    /// The corner's quarter car.
    pub vehicle: Vehicle,
    /// Whether it runs behind another corner (a car's rear wheel).
    pub rear: bool,
    /// The design the run started in.
    pub start: Suspension,
    /// Every sample.
    pub history: LawHistory,
}

/// The scenario of `p` over `prof` (the road node's profile with the
/// course's events, seed `p.seed`): the law on the quarter car, or on
/// every corner of `p.car`.
pub fn scenario(p: &Params, prof: &Profile, inputs: &Inputs) -> Result<Scenario, NodeError> {
    let model = match &p.car {
        None => Model::Quarter(p.vehicle.vehicle()?),
        Some(car) => car.model()?,
    };
    let lookup = match p.lookup {
        Some(settings) if p.law.needs_lookup() => vec![LookupParts {
            settings,
            thresholds: thresholds_from(inputs.one("thresholds")?)?,
            designs: designs_from(inputs.one("selection")?)?,
        }],
        _ => vec![],
    };
    Ok(Scenario {
        model,
        control: Control::Law(p.law),
        lookup,
        classify: Classify::PerCorner,
        hardware: p.hardware,
        corner: p.corner.clone().unwrap_or_default(),
        road: Roads::Given(GivenRoad {
            profile: prof.clone(),
            speeds: p.segments.iter().map(|s| s.speed_kmh / 3.6).collect(),
            seed: p.seed,
        }),
    })
}

/// Runs the scenario of `p` ([`scenario`]); the model that ran and every
/// corner's record (shared with the recording stage).
pub fn simulate(
    p: &Params,
    prof: &Profile,
    inputs: &Inputs,
) -> Result<(&'static str, Vec<CornerRun>), NodeError> {
    let sc = scenario(p, prof, inputs)?;
    let corners = sc.model.corners();
    let mut hs: Vec<LawHistory> = (0..corners)
        .map(|_| LawHistory::with_capacity(prof.dt, prof.steps()))
        .collect();
    let ran = sc
        .run(|_, q| hs.iter_mut().zip(q).for_each(|(h, s)| h.push(s)))
        .map_err(|e| NodeError::Other(e.to_string()))?;
    let mut out = Vec::with_capacity(corners);
    for (c, history) in hs.into_iter().enumerate() {
        let designs = &ran.designs[c];
        let first = history.design.first().copied().unwrap_or(0) as usize;
        out.push(CornerRun {
            name: ran.corners[c],
            vehicle: sc.model.corner_vehicle(c)?,
            rear: sc.model.rear(c),
            start: designs[first.min(designs.len() - 1)],
            history,
        });
    }
    Ok((ran.model, out))
}

/// The parameters of controller `law` on mass `m`, course `c`, seed `s`.
pub fn params_of(
    exp: &Experiment,
    law: &LawSpec,
    m: f64,
    c: &str,
    s: u64,
) -> Result<Params, FieldError> {
    Ok(Params {
        vehicle: VehicleP::of(exp, m),
        law: *law,
        lookup: law.needs_lookup().then(|| exp.controller.lookup()),
        hardware: exp
            .controllers
            .hardware
            .hardware()
            .map_err(|e| FieldError::new("controllers.hardware", e))?,
        metrics: exp.controllers.metrics,
        course: c.to_string(),
        segments: segments_of(exp, c),
        seed: s,
        mass_kg: m,
        car: CarP::of(exp)?,
        corner: exp
            .controllers
            .corner
            .as_ref()
            .map(|c| c.elements(exp.controllers.metrics.rattle_space_m)),
        envelope_m: envelope_of(exp, c),
    })
}

/// The contact patch \[m\] the tyre envelops course `c`'s short obstacles
/// with: `controllers.corner.enveloping` where the course holds an
/// enveloped event (`stages::events::envelope::ENVELOPED`), else none.
pub fn envelope_of(exp: &Experiment, c: &str) -> Option<f64> {
    let length = exp.controllers.corner.as_ref()?.enveloping.length()?;
    segments_of(exp, c)
        .iter()
        .any(|s| {
            s.event
                .as_ref()
                .is_some_and(|e| ENVELOPED.contains(&e.shape.name()))
        })
        .then_some(length)
}

/// The masses the laws run at: `controllers.mass_kg` (default
/// `sweep.mass_kg`) on the quarter car, the whole vehicle's
/// `vehicle_model.sprung_mass_kg` on a car.
pub fn masses(exp: &Experiment) -> Vec<f64> {
    match &exp.vehicle_model {
        Some(vm) => vec![vm.sprung_mass_kg],
        None => exp.controller_masses(),
    }
}

/// The inputs of a run of `law` on course `c`, seed `s`.
pub fn inputs_of(dag: &DagBuilder, law: &LawSpec, c: &str, s: u64) -> Vec<(String, usize)> {
    let mut inputs = vec![(
        "road".to_string(),
        dag.get("road", &super::road::variant(c, s)),
    )];
    if law.needs_lookup() {
        inputs.push(("selection".into(), dag.get("selection", "")));
        inputs.push(("thresholds".into(), dag.get("thresholds", "")));
    }
    inputs
}

/// A law of `controllers.laws` that cannot be built for some corner of
/// the experiment's car (`vehicle_model`), refused at plan naming law,
/// model and corner; every corner's law is built as its run builds it.
fn refused_on_the_car(exp: &Experiment) -> Result<(), FieldError> {
    let Some(car) = CarP::of(exp)? else {
        return Ok(());
    };
    if exp.controllers.laws.is_empty() {
        return Ok(());
    }
    let model = car
        .model()
        .map_err(|e| FieldError::new("vehicle_model", e.to_string()))?;
    let laws = exp
        .controller_laws()
        .map_err(|(f, m)| FieldError::new(f, m))?;
    for (i, (name, law)) in laws.iter().enumerate() {
        for (c, corner) in (0..model.corners()).zip(model.corner_names()) {
            let built = model
                .corner_vehicle(c)
                .map_err(stages::scenario::ScenarioError::from)
                .and_then(|v| Ok(law.build(&v, None)?));
            if let Err(e) = built {
                return Err(FieldError::new(
                    format!("controllers.laws[{i}]"),
                    format!(
                        "law {} ({name:?}) on the {}'s {corner} corner: {e}",
                        law.law_name(),
                        model.name()
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// One run of the comparison: controller name, law, mass, course, seed.
pub struct Run {
    /// Entry name.
    pub name: String,
    /// Its law.
    pub law: LawSpec,
    /// Sprung mass \[kg\].
    pub mass_kg: f64,
    /// Course name.
    pub course: String,
    /// Road seed.
    pub seed: u64,
}

/// Every run of the experiment's `controllers` section, in the order the
/// stages add them: controller (file order), mass, course, seed. Empty
/// without controllers.
pub fn runs(exp: &Experiment) -> Result<Vec<Run>, FieldError> {
    if exp.controllers.laws.is_empty() {
        return Ok(vec![]);
    }
    let laws = exp
        .controller_laws()
        .map_err(|(f, m)| FieldError::new(f, m))?;
    let mut out = vec![];
    for (name, law) in &laws {
        for m in masses(exp) {
            for c in &exp.sweep.course {
                for seed in exp.sweep.seed.values() {
                    out.push(Run {
                        name: name.clone(),
                        law: *law,
                        mass_kg: m,
                        course: c.clone(),
                        seed,
                    });
                }
            }
        }
    }
    Ok(out)
}

impl Stage for ControlRun {
    const NAME: &'static str = "control_run";
    // 2: the shock metrics of `stages::shock` per part (and the settling
    // time of event parts) after the law metrics. 3: the lookup laws'
    // switches, time to the class state and class state ([`lookup_rows`]).
    // 4: through `stages::scenario` on every model, a `corner` column.
    const VERSION: u32 = 4;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str =
        "one control law over one road: comfort, road holding, damper activity, shocks per part";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        refused_on_the_car(exp)?;
        for r in runs(exp)? {
            let (m, c, s) = (r.mass_kg, r.course.as_str(), r.seed);
            let p = params_of(exp, &r.law, m, c, s)?;
            dag.add::<ControlRun>(variant(&r.name, m, c, s), &p, inputs_of(dag, &r.law, c, s))?;
        }
        Ok(())
    }

    /// One run over the course.
    fn work(p: &Params) -> crate::dag::Work {
        crate::dag::Work::simulated(p.segments.iter().map(|s| s.duration_s).sum())
    }
    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let (raw, spans) = super::events::course_profile(inputs, &p.segments)?;
        let prof = super::events::followed(raw, &spans, &p.segments, p.envelope_m)?;
        let (model, corners) = simulate(&p, &prof, inputs)?;
        let parts = settled_parts(evaluation::parts(&prof), prof.dt, p.metrics.settle_s);
        let (mut part, mut metric, mut value, mut unit) = (vec![], vec![], vec![], vec![]);
        let mut corner = vec![];
        for cr in &corners {
            let (v, h) = (&cr.vehicle, &cr.history);
            // The Wk filter starts stationary on the corner's quarter car
            // over the front track's lines: on a car an initial condition
            // only, which the settling time leaves out.
            let a_w =
                wk_weighted_stationary(&QuarterCar::new(*v, cr.start), &prof, &h.sprung_accel);
            let values = law_metrics_weighted(v, h, &a_w, &parts, &p.metrics);
            let mut shock = super::events::shock_rows(v, &a_w, h, &parts, &spans)?.into_iter();
            let mut row = |pt: &str, name: &str, x: f64, u: &str| {
                part.push(pt.to_string());
                metric.push(name.to_string());
                value.push(x);
                unit.push(u.to_string());
                corner.push(cr.name.to_string());
            };
            let watch = match &p.corner {
                Some(el) => Some(CornerWatch::new(v, el, cr.rear)?),
                None => None,
            };
            // The unilateral tyre never pulls: its least load is 0.
            let floor = watch.as_ref().is_some_and(CornerWatch::unilateral);
            let mut pending = shock.next();
            for (pt, vals) in parts.iter().zip(&values) {
                for ((name, u), x) in LAW_METRICS.iter().zip(vals) {
                    row(&pt.name, name, *x, u);
                }
                while let Some((sp, name, x, u)) = pending.take_if(|r| r.0 == pt.name) {
                    let x = if floor && name == "min_tire_load" {
                        x.max(0.0)
                    } else {
                        x
                    };
                    row(&sp, name, x, u);
                    pending = shock.next();
                }
            }
            if p.law.needs_lookup() {
                for (pt, name, x, u) in lookup_rows(&prof, &p.segments, &h.design) {
                    row(&pt, name, x, u);
                }
            }
            if let Some(w) = &watch {
                for (pt, name, x, u) in corner_rows(w, h, &parts) {
                    row(&pt, name, x, u);
                }
            }
        }
        let n = part.len();
        Ok(Output::table(
            Table::builder()
                .with_f64("mass_kg", vec![p.mass_kg; n])
                .with_str("course", vec![p.course.clone(); n])
                .with_i64("seed", vec![p.seed as i64; n])
                .with_str("part", part)
                .with_str("metric", metric)
                .with_f64("value", value)
                .with_str("model", vec![model.to_string(); n])
                .with_str("corner", corner)
                .with_str("unit", unit)
                .build()?,
        ))
    }
}
