//! `mdof_lookup_run`: one run of the half car over one road realisation
//! under one classification (`stages::vehicles::axle_lookup`): the passive
//! car, the lookup table classified once on the front axle (the rear
//! switched a wheelbase later), or classified per axle. The front track is
//! the `road` node's profile (events laid on as for the quarter car), the
//! rear its copy a wheelbase later in distance. Per part (each segment and
//! the whole course) the metrics of `stages::vehicles::axle_lookup::LOOKUP_METRICS`
//! in the long schema. One node per (classification, course, seed), on the
//! same `road` nodes as every other run, so the three are paired seed by
//! seed. The modes `rear_lqr` and `preview` run the lookup table classified
//! once with the rear damper driven by the rear corner's clipped LQR,
//! without or with the front axle's road as preview
//! (`stages::vehicles::preview`).

use super::common::SegmentP;
use super::mdof_lookup_design::{half_car, lookup_from};
use super::mdof_search::ProblemP;
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::experiment::vehicle_model::Classification;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::controller::LookupSettings;
use stages::evaluation::{class_state, parts};
use stages::road::Profile;
use stages::vehicles::axle_lookup::{
    AxleLookup, LOOKUP_METRICS, LookupRun, part_metrics, simulate,
};
use stages::vehicles::halfcar::HalfCar;
use stages::vehicles::track::Track;

/// The stage.
pub struct MdofLookupRun;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// The problem (its car at the passive suspension is the baseline).
    pub problem: ProblemP,
    /// Classification.
    pub mode: Classification,
    /// The lookup table's settings (`None` for the passive car).
    pub settings: Option<LookupSettings>,
    /// Course name.
    pub course: String,
    /// Its segments.
    pub segments: Vec<SegmentP>,
    /// Road seed.
    pub seed: u64,
    /// The rear damper law (modes `rear_lqr`, `preview`; absent otherwise,
    /// so the other runs keep their keys).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rear_law: Option<stages::vehicles::preview::RearLqr>,
}

/// Output columns and units.
pub const COLUMNS: [(&str, &str); 9] = [
    ("controller", "passive, once, per_axle, rear_lqr or preview"),
    ("mass_kg", "sprung mass of the whole vehicle, kg"),
    ("course", "name"),
    ("seed", "road seed"),
    ("part", "segment_<i> or whole"),
    (
        "metric",
        "name: stages::vehicles::axle_lookup::LOOKUP_METRICS",
    ),
    ("value", "see unit"),
    ("model", "half_car"),
    ("unit", "unit of value"),
];

/// The variant of classification `mode` on course `c`, seed `s`.
pub fn variant(mode: Classification, course: &str, seed: u64) -> String {
    format!("{}_{course}_s{seed}", mode.name())
}

/// Every classification the experiment runs: the passive car first.
pub fn modes(exp: &Experiment) -> Vec<Classification> {
    let Some(l) = exp.vehicle_model.as_ref().and_then(|v| v.lookup.as_ref()) else {
        return vec![];
    };
    std::iter::once(Classification::Passive)
        .chain(l.modes.iter().copied())
        .collect()
}

/// The parameters of a run.
pub fn params_of(
    exp: &Experiment,
    mode: Classification,
    course: &str,
    seed: u64,
) -> Result<Params, FieldError> {
    let vm = exp
        .vehicle_model
        .as_ref()
        .ok_or_else(|| FieldError::new("vehicle_model", "absent"))?;
    Ok(Params {
        problem: ProblemP::of(exp, vm)?,
        mode,
        settings: (mode != Classification::Passive).then(|| exp.controller.lookup()),
        course: course.to_string(),
        segments: super::common::segments_of(exp, course),
        seed,
        rear_law: match mode {
            Classification::RearLqr | Classification::Preview => {
                let l = vm
                    .lookup
                    .as_ref()
                    .and_then(|l| l.rear_lqr)
                    .unwrap_or_default();
                Some(l.law(mode == Classification::Preview))
            }
            _ => None,
        },
    })
}

/// The inputs of a run.
pub fn inputs_of(
    dag: &DagBuilder,
    mode: Classification,
    course: &str,
    seed: u64,
) -> Vec<(String, usize)> {
    let mut v = vec![(
        "road".to_string(),
        dag.get("road", &super::road::variant(course, seed)),
    )];
    if mode != Classification::Passive {
        v.push((
            "design".into(),
            dag.get("mdof_lookup_design", super::mdof_lookup_design::VARIANT),
        ));
    }
    v
}

/// Runs `p` on its road: the car, the profile, the run.
pub fn simulate_run(
    p: &Params,
    inputs: &Inputs,
) -> Result<(HalfCar, Profile, LookupRun), NodeError> {
    let car = half_car(&p.problem)?;
    let (prof, _) = super::events::course_profile(inputs, &p.segments)?;
    let front = Track::from_profile(&prof);
    let speeds: Vec<f64> = p.segments.iter().map(|s| s.speed_kmh / 3.6).collect();
    let rear = front.delayed(&speeds, car.wheelbase())?;
    let lookup = match p.settings {
        Some(settings) => {
            let (designs, tf, tr) = lookup_from(inputs.one("design")?)?;
            AxleLookup {
                settings,
                front: tf,
                rear: tr,
                designs,
            }
        }
        None => {
            // Never read by the passive run.
            let t = stages::controller::Thresholds::new([[3.0, 2.0, 1.0]; 4])?;
            let s = car.front().suspension;
            AxleLookup {
                settings: LookupSettings::default(),
                front: t,
                rear: t,
                designs: stages::vehicles::axle_lookup::AxleDesigns {
                    front: [s; 4],
                    rear: [s; 4],
                },
            }
        }
    };
    let run = match &p.rear_law {
        Some(law) => {
            stages::vehicles::preview::simulate(&car, &lookup, law, &front, &rear, &speeds)?
        }
        None => simulate(&car, &lookup, p.mode, &front, &rear, &speeds)?,
    };
    Ok((car, prof, run))
}

impl Stage for MdofLookupRun {
    const NAME: &'static str = "mdof_lookup_run";
    // 2: the rear-law modes (rear_lqr, preview) and their rows
    // rear_damping_mean and rear_body_accel_rms; the other modes' rows are
    // unchanged.
    const VERSION: u32 = 2;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str = "half car over one road: passive, lookup table classified once or per axle, or once with the rear damper a clipped LQR without or with the front road as preview; metrics per part";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        for mode in modes(exp) {
            for c in &exp.sweep.course {
                for s in exp.sweep.seed.values() {
                    let p = params_of(exp, mode, c, s)?;
                    dag.add::<MdofLookupRun>(variant(mode, c, s), &p, inputs_of(dag, mode, c, s))?;
                }
            }
        }
        Ok(())
    }

    /// One run of the car over the course.
    fn work(p: &Params) -> crate::dag::Work {
        crate::dag::Work::simulated(p.segments.iter().map(|s| s.duration_s).sum())
    }
    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let (car, prof, run) = simulate_run(&p, inputs)?;
        let n = run.front_state.len();
        let mut cls = vec![0u8; n];
        for (i, w) in prof.segment_starts.windows(2).enumerate() {
            let c = class_state(p.segments.get(i).map_or(0.0, |s| s.s0));
            for v in &mut cls[w[0].min(n)..w[1].min(n)] {
                *v = c;
            }
        }
        let ps = parts(&prof);
        let ranges: Vec<(usize, usize)> = ps.iter().map(|x| (x.start, x.end)).collect();
        let values = part_metrics(&car, &run, &ranges, &cls);
        let controlled = p.mode != Classification::Passive;
        let (mut part, mut metric, mut value, mut unit) = (vec![], vec![], vec![], vec![]);
        for (pt, vals) in ps.iter().zip(&values) {
            for (i, ((name, u), x)) in LOOKUP_METRICS.iter().zip(vals).enumerate() {
                // The controller's behaviour only for a controlled car.
                // A lag without front switches is undefined: no row.
                if (i >= 11 && !controlled) || !x.is_finite() {
                    continue;
                }
                part.push(pt.name.clone());
                metric.push(name.to_string());
                value.push(*x);
                unit.push(u.to_string());
            }
        }
        // The rear laws' mean commanded coefficient and the RMS body
        // acceleration at the rear point (the acceleration their cost
        // weights) per part.
        if !run.rear_damping.is_empty() {
            let acc = &run.history.rear.body_accel;
            for (pt, &(s, e)) in ps.iter().zip(&ranges) {
                let c = &run.rear_damping[s.min(e)..e.min(run.rear_damping.len())];
                let a = &acc[s.min(e)..e.min(acc.len())];
                for (m, v, u) in [
                    (
                        "rear_damping_mean",
                        c.iter().sum::<f64>() / c.len().max(1) as f64,
                        "N·s/m",
                    ),
                    ("rear_body_accel_rms", stages::sim::rms(a), "m/s²"),
                ] {
                    part.push(pt.name.clone());
                    metric.push(m.to_string());
                    value.push(v);
                    unit.push(u.to_string());
                }
            }
        }
        let n = part.len();
        Ok(Output::table(
            Table::builder()
                .with_str("controller", vec![p.mode.name().to_string(); n])
                .with_f64("mass_kg", vec![p.problem.car.ms; n])
                .with_str("course", vec![p.course.clone(); n])
                .with_i64("seed", vec![p.seed as i64; n])
                .with_str("part", part)
                .with_str("metric", metric)
                .with_f64("value", value)
                .with_str("model", vec!["half_car".to_string(); n])
                .with_str("unit", unit)
                .build()?,
        ))
    }
}
