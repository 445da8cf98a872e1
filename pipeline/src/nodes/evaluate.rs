//! `evaluate`: one run of thesis ch. 4 — the passive baseline and the
//! semi-active car (Appendix C's lookup table over the Table 3-6 designs)
//! over one road realisation, with RMS metrics per part observed as the
//! pair runs (`stages::evaluation::simulate_pair_metrics`; the record
//! stage keeps the histories with `simulate_pair`) and the controller's
//! behaviour, in the long schema. One node per (mass, course, seed). Side output: the controller
//! state sequence, run-length coded (`states.parquet`).

use super::common::{
    DesignP, SegmentP, VehicleP, designs_from, mass_tag, segments_of, thresholds_from,
};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress, Side};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::controller::{LookupSettings, Thresholds};
use stages::evaluation::{self, METRICS, PairRun, SemiActive};
use stages::vehicle::Suspension;

/// Columns of the side table `states.parquet`: the lookup table's state
/// sequence, run-length coded.
pub const STATES_COLUMNS: [(&str, &str); 6] = [
    ("mass_kg", "kg"),
    ("course", "name"),
    ("seed", "road seed"),
    ("t_start_s", "s, first sample of the run of equal states"),
    ("t_end_s", "s, one past its last sample"),
    ("state", "lookup-table state 1..4"),
];

/// The stage.
pub struct Evaluate;

/// The lookup-table controller's settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerP {
    /// Appendix C's timing and count rules.
    #[serde(flatten)]
    pub lookup: LookupSettings,
    /// Optional first-order lag of the stiffness change \[s\].
    pub stiffness_lag_s: Option<f64>,
}

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Vehicle.
    pub vehicle: VehicleP,
    /// Passive baseline design.
    pub passive: DesignP,
    /// Controller settings.
    pub controller: ControllerP,
    /// Course name.
    pub course: String,
    /// Its segments.
    pub segments: Vec<SegmentP>,
    /// Road seed.
    pub seed: u64,
    /// Sprung mass \[kg\] (the vehicle's).
    pub mass_kg: f64,
}

/// Output columns of the per-seed long table and their units.
pub const COLUMNS: [(&str, &str); 9] = [
    ("mass_kg", "kg"),
    ("course", "name"),
    ("seed", "road seed"),
    ("part", "segment_<i> or whole"),
    ("suspension", "passive or semi_active"),
    ("metric", "name"),
    ("value", "see unit"),
    ("model", "quarter_car"),
    ("unit", "unit of value"),
];

/// Controller metrics of the `evaluate` tables, with units.
pub const CONTROLLER_METRICS: [(&str, &str); 3] = [
    ("switches", "count"),
    ("time_to_class_state_s", "s"),
    ("class_state", "state 1..4"),
];

/// The variant of mass `m`, course `c`, seed `s`.
pub fn variant(m: f64, course: &str, seed: u64) -> String {
    format!("{}_{course}_s{seed}", mass_tag(m))
}

/// The evaluate parameters of one run (shared with the recording stage).
pub fn params_of(exp: &Experiment, m: f64, course: &str, seed: u64) -> Params {
    let v = &exp.vehicle;
    Params {
        vehicle: VehicleP::of(exp, m),
        passive: DesignP {
            ks: v.passive_ks_n_per_m,
            cs: v.passive_cs_ns_per_m,
        },
        controller: ControllerP {
            lookup: exp.controller.lookup(),
            stiffness_lag_s: exp.controller.stiffness_lag_s,
        },
        course: course.to_string(),
        segments: segments_of(exp, course),
        seed,
        mass_kg: m,
    }
}

/// The inputs of one run: its road, the selection and the thresholds.
pub fn inputs_of(dag: &DagBuilder, course: &str, seed: u64) -> Vec<(String, usize)> {
    vec![
        (
            "road".into(),
            dag.get("road", &super::road::variant(course, seed)),
        ),
        ("selection".into(), dag.get("selection", "")),
        ("thresholds".into(), dag.get("thresholds", "")),
    ]
}

/// Checks the controller settings as the simulation will, with stand-in
/// thresholds and designs (those are checked where they are made).
fn validate_controller(exp: &Experiment) -> Result<(), FieldError> {
    let d = Suspension::new(26400.0, 3000.0).map_err(|e| FieldError::new("vehicle", e))?;
    let th = Thresholds::new([[3.0, 2.0, 1.0]; 4]).map_err(|e| FieldError::new("thresholds", e))?;
    let semi = SemiActive {
        lookup: exp.controller.lookup(),
        thresholds: th,
        designs: [d; 4],
        stiffness_lag_s: exp.controller.stiffness_lag_s,
    };
    semi.validate(exp.simulation.dt_s)
        .map_err(|e| FieldError::new(format!("controller.{}", e.symbol), e))
}

/// The controller of a run from its params and inputs.
fn semi_active(p: &Params, inputs: &Inputs) -> Result<SemiActive, NodeError> {
    Ok(SemiActive {
        lookup: p.controller.lookup,
        thresholds: thresholds_from(inputs.one("thresholds")?)?,
        designs: designs_from(inputs.one("selection")?)?,
        stiffness_lag_s: p.controller.stiffness_lag_s,
    })
}

/// Simulates one run from its params and inputs, keeping both histories
/// (the record stage's).
pub fn simulate(
    p: &Params,
    inputs: &Inputs,
    progress: Progress,
) -> Result<(stages::road::Profile, PairRun), NodeError> {
    let v = p.vehicle.vehicle()?;
    let (prof, _) = super::events::course_profile(inputs, &p.segments)?;
    let semi = semi_active(p, inputs)?;
    let run =
        evaluation::simulate_pair(&v, p.passive.suspension()?, &semi, &prof, &mut |f, what| {
            progress(f, what)
        })?;
    Ok((prof, run))
}

impl Stage for Evaluate {
    const NAME: &'static str = "evaluate";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str = "passive and semi-active runs over one road: RMS metrics per part";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    const SIDE_TABLES: &'static [crate::dag::SideTable] = &[crate::dag::SideTable {
        side: "states.parquet",
        about: "the semi-active car's lookup-table state over time, run-length coded",
        columns: &STATES_COLUMNS,
    }];
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        validate_controller(exp)?;
        for &m in &exp.sweep.mass_kg {
            for c in &exp.sweep.course {
                for s in exp.sweep.seed.values() {
                    let inputs = inputs_of(dag, c, s);
                    dag.add::<Evaluate>(variant(m, c, s), &params_of(exp, m, c, s), inputs)?;
                }
            }
        }
        Ok(())
    }

    /// The passive and the switched car over the course.
    fn work(p: &Params) -> crate::dag::Work {
        crate::dag::Work::simulated(2.0 * p.segments.iter().map(|s| s.duration_s).sum::<f64>())
    }
    fn run(p: Params, inputs: &Inputs, progress: Progress) -> Result<Output, NodeError> {
        // The metrics are observed as the pair runs (no histories kept).
        let v = p.vehicle.vehicle()?;
        let (prof, _) = super::events::course_profile(inputs, &p.segments)?;
        let semi = semi_active(&p, inputs)?;
        let parts = evaluation::parts(&prof);
        let nseg = parts.len() - 1;
        let run = evaluation::simulate_pair_metrics(
            &v,
            p.passive.suspension()?,
            &semi,
            &prof,
            &parts,
            &mut |f, what| progress(f, what),
        )?;
        let mut rows = Rows::default();
        for (name, metrics) in [("passive", run.passive), ("semi_active", run.semi_active)] {
            for (part, vals) in parts.iter().zip(metrics) {
                for ((m, unit), val) in METRICS.iter().zip(vals) {
                    rows.push(&part.name, name, m, val, unit);
                }
            }
        }
        // Controller behaviour: switches, and per segment the time from the
        // segment's start until the controller first holds the segment's
        // class state (NaN if it never does).
        let states = &run.state;
        rows.push(
            "whole",
            "semi_active",
            "switches",
            run.switches as f64,
            "count",
        );
        for (i, part) in parts.iter().take(nseg).enumerate() {
            let target = evaluation::class_state(p.segments[i].s0);
            let slice = &states[part.start..part.end];
            let t = evaluation::time_to_state(slice, target, prof.dt).unwrap_or(f64::NAN);
            rows.push(&part.name, "semi_active", "time_to_class_state_s", t, "s");
            rows.push(
                &part.name,
                "semi_active",
                "class_state",
                target as f64,
                "state 1..4",
            );
            rows.push(
                &part.name,
                "semi_active",
                "switches",
                evaluation::switches(slice) as f64,
                "count",
            );
        }
        let n = rows.part.len();
        let table = Table::builder()
            .with_f64("mass_kg", vec![p.mass_kg; n])
            .with_str("course", vec![p.course.clone(); n])
            .with_i64("seed", vec![p.seed as i64; n])
            .with_str("part", rows.part)
            .with_str("suspension", rows.susp)
            .with_str("metric", rows.metric)
            .with_f64("value", rows.value)
            .with_str("model", vec!["quarter_car".to_string(); n])
            .with_str("unit", rows.unit)
            .build()?;
        // State sequence, run-length coded.
        let runs = evaluation::run_lengths(states);
        let k = runs.len();
        let dt = prof.dt;
        let states = Table::builder()
            .with_f64("mass_kg", vec![p.mass_kg; k])
            .with_str("course", vec![p.course.clone(); k])
            .with_i64("seed", vec![p.seed as i64; k])
            .with_f64("t_start_s", runs.iter().map(|r| r.0 as f64 * dt).collect())
            .with_f64("t_end_s", runs.iter().map(|r| r.1 as f64 * dt).collect())
            .with_i64("state", runs.iter().map(|r| r.2 as i64).collect())
            .build()?;
        Ok(Output::table(table).with("states.parquet", Side::Table(states)))
    }

    fn side_name(variant: &str, side: &str) -> String {
        match side {
            "states.parquet" => format!("states/{variant}.parquet"),
            _ => format!("evaluate/{variant}.{side}"),
        }
    }
}

#[derive(Default)]
struct Rows {
    part: Vec<String>,
    susp: Vec<String>,
    metric: Vec<String>,
    value: Vec<f64>,
    unit: Vec<String>,
}

impl Rows {
    fn push(&mut self, part: &str, susp: &str, metric: &str, value: f64, unit: &str) {
        self.part.push(part.into());
        self.susp.push(susp.into());
        self.metric.push(metric.into());
        self.value.push(value);
        self.unit.push(unit.into());
    }
}
