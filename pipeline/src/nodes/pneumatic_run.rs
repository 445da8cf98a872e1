//! `pneumatic_run`: one run of thesis ch. 4 with the dual-chamber
//! pneumatic spring in place of the linear `ks` — the passive car and the
//! semi-active car (Appendix C's lookup table over the Table 3-6 designs)
//! over the same road realisation as the `evaluate` node of that (mass,
//! course, seed), with the same RMS metrics per part, in the long schema
//! (`model = pneumatic`). One node per (volume factor, mass, course, seed).
//!
//! The car is `stages::pneumatic::PneumaticPlant` run through the one
//! closed loop with ideal hardware and recorded by its observer
//! (`stages::pneumatic::simulate_pneumatic_run`): the nonlinear force law,
//! the chambers' charges following each design change through the valves
//! (`pneumatic.valving: flow`) or at once (`instant`), and the exponential
//! integrator stated in `stages::pneumatic::quarter` (step: the road's
//! sample period / `pneumatic.substeps`). The laws are `laws::Passive` and
//! the thesis' lookup table (`laws::LookupTableLaw`), with no added
//! stiffness lag: with valves, the lag is the air's.
//!
//! Every part also has the dynamic load coefficient
//! `dynamic_load_coefficient = kt RMS(tire deflection) / ((ms + mus) g)`
//! (`stages::pneumatic::dynamic_load_coefficient`), road holding as trucks
//! measure it.
//!
//! Whole-course rows of the semi-active car also record the switches
//! (`SwitchEvent`): per change of commanded `ks`, the spring-force step
//! and the stored-energy step of switching the air content at once at that
//! deflection, summed (`switch_force_step_abs_sum_n`: `Σ|ΔF|`;
//! `switch_energy_step_sum_j`: `ΣΔE`; `switch_energy_step_abs_sum_j`:
//! `Σ|ΔE|`), with `model = pneumatic` for the polytropic spring and
//! `model = linear` for the linear spring's `-Δk z` and `½ Δk z²` at the
//! same instants, beside the energy the damper dissipated over the run
//! (`damper_energy_j`, `∫ cs (vs - vus)² dt`). This is a comparison, not a
//! closed balance: a polytropic law with `n ≠ γ` exchanges heat, and the
//! valves add and remove air. `outside_stroke_samples` counts samples past
//! the end stops (none are modelled).
//!
//! A selected design the spring cannot reach at this mass (reported by
//! `pneumatic_schedule`) runs no semi-active car: the node records
//! `unreachable_designs` (count) instead. Side output `switches.parquet`:
//! every switch record of the semi-active run.

use super::common::profile_from_table;
use super::common::{designs_from, mass_tag, thresholds_from};
use super::evaluate;
use super::pneumatic_schedule::{node_error, scaled};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress, Side};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::controller::LookupTable;
use stages::evaluation::{self, METRICS};
use stages::hardware::Hardware;
use stages::laws::{LookupTableLaw, Passive};
use stages::pneumatic::{
    Integrator, PneumaticCar, PneumaticRun, SpringParams, Valves, Valving, simulate_pneumatic_run,
};

/// The stage.
pub struct PneumaticRunStage;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// The run as `evaluate` describes it (vehicle, passive design,
    /// controller, course, seed, mass).
    pub run: evaluate::Params,
    /// The spring (dead volumes × 1).
    pub spring: SpringParams,
    /// Dead volumes × this.
    pub volume_factor: f64,
    /// The valves; none: instantaneous charge changes.
    pub valves: Option<Valves>,
    /// Integration steps per road sample.
    pub substeps: usize,
}

/// Output columns and units.
pub const COLUMNS: [(&str, &str); 10] = [
    ("volume_factor", "dead volumes × factor"),
    ("mass_kg", "kg"),
    ("course", "name"),
    ("seed", "road seed"),
    ("part", "segment_<i> or whole"),
    ("suspension", "passive or semi_active"),
    ("metric", "name"),
    ("value", "see unit"),
    (
        "model",
        "pneumatic, or linear for the linear spring's switch steps",
    ),
    ("unit", "unit of value"),
];

/// The variant of volume factor `f`, mass `m`, course `c`, seed `s`.
pub fn variant(f: f64, m: f64, course: &str, seed: u64) -> String {
    format!("v{f}_{}_{course}_s{seed}", mass_tag(m))
}

impl Stage for PneumaticRunStage {
    const NAME: &'static str = "pneumatic_run";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str = "passive and semi-active runs on the pneumatic spring over one road: RMS metrics per part, switch records";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    const SIDE_TABLES: &'static [crate::dag::SideTable] = &[crate::dag::SideTable {
        side: "switches.parquet",
        about: "every spring switch of the semi-active run: where it happened and the force and energy steps of the pneumatic and of a linear spring",
        columns: &[
            ("t_s", "s, time of the decision"),
            ("deflection_m", "m, suspension deflection at the decision"),
            ("ks_from_n_per_m", "N/m, design stiffness before"),
            ("ks_to_n_per_m", "N/m, design stiffness after"),
            (
                "force_step_n",
                "N, F(z, Π*) − F(z, Π) of the pneumatic spring",
            ),
            (
                "energy_step_j",
                "J, E(z, Π*) − E(z, Π) of the pneumatic spring",
            ),
            (
                "linear_force_step_n",
                "N, −(ks_to − ks_from)·z of a linear spring",
            ),
            (
                "linear_energy_step_j",
                "J, ½ (ks_to − ks_from)·z² of a linear spring",
            ),
        ],
    }];
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let Some(pn) = &exp.pneumatic else {
            return Ok(());
        };
        let valves = match pn
            .valving()
            .map_err(|e| FieldError::new("pneumatic.valving", e))?
        {
            Valving::Flow(v) => Some(v),
            Valving::Instant => None,
        };
        for f in pn.factors() {
            for &m in &exp.sweep.mass_kg {
                for c in &exp.sweep.course {
                    for s in exp.sweep.seed.values() {
                        let p = Params {
                            run: evaluate::params_of(exp, m, c, s),
                            spring: pn.params(1.0),
                            volume_factor: f,
                            valves,
                            substeps: pn.substeps,
                        };
                        let inputs = evaluate::inputs_of(dag, c, s);
                        dag.add::<PneumaticRunStage>(variant(f, m, c, s), &p, inputs)?;
                    }
                }
            }
        }
        Ok(())
    }

    /// The linear and the pneumatic car over the course.
    fn work(p: &Params) -> crate::dag::Work {
        crate::dag::Work::simulated(2.0 * p.run.segments.iter().map(|s| s.duration_s).sum::<f64>())
    }
    fn run(p: Params, inputs: &Inputs, progress: Progress) -> Result<Output, NodeError> {
        let e = &p.run;
        let v = e.vehicle.vehicle()?;
        let prof = profile_from_table(inputs.one("road")?)?;
        let designs = designs_from(inputs.one("selection")?)?;
        let thresholds = thresholds_from(inputs.one("thresholds")?)?;
        let spring = scaled(&p.spring, p.volume_factor)?;
        let valving = p.valves.map_or(Valving::Instant, Valving::Flow);
        let car = PneumaticCar::new(v, spring, valving, Integrator::Exponential, p.substeps)?;
        let parts = evaluation::parts(&prof);
        let mut rows = Rows::default();
        progress(0.0, "passive");
        let mut law = Passive::new(e.passive.suspension()?);
        let passive =
            simulate_pneumatic_run(&car, &prof, &mut law, &Hardware::IDEAL).map_err(node_error)?;
        rows.metrics("passive", &passive, &parts, &v);
        rows.push(
            "whole",
            "passive",
            "damper_energy_j",
            passive.damper_energy,
            "J",
            "pneumatic",
        );
        rows.push(
            "whole",
            "passive",
            "outside_stroke_samples",
            passive.outside_stroke as f64,
            "count",
            "pneumatic",
        );
        let unreachable = designs
            .iter()
            .filter(|d| spring.schedule(d.ks(), v.ms()).is_err())
            .count();
        let mut switches = Table::builder()
            .with_f64("t_s", vec![])
            .with_f64("deflection_m", vec![])
            .with_f64("ks_from_n_per_m", vec![])
            .with_f64("ks_to_n_per_m", vec![])
            .with_f64("force_step_n", vec![])
            .with_f64("energy_step_j", vec![])
            .with_f64("linear_force_step_n", vec![])
            .with_f64("linear_energy_step_j", vec![])
            .build()?;
        if unreachable > 0 {
            rows.push(
                "whole",
                "semi_active",
                "unreachable_designs",
                unreachable as f64,
                "count",
                "pneumatic",
            );
        } else {
            progress(0.5, "semi-active");
            let lut = LookupTable::new(e.controller.lookup, thresholds)?;
            let mut law = LookupTableLaw::new(lut, designs);
            let semi = simulate_pneumatic_run(&car, &prof, &mut law, &Hardware::IDEAL)
                .map_err(node_error)?;
            rows.metrics("semi_active", &semi, &parts, &v);
            let ev = &semi.switches;
            let sum = |f: &dyn Fn(&stages::pneumatic::SwitchEvent) -> f64| ev.iter().map(f).sum();
            for (model, fs, es, ea) in [
                (
                    "pneumatic",
                    sum(&|x| x.force_step.abs()),
                    sum(&|x| x.energy_step),
                    sum(&|x| x.energy_step.abs()),
                ),
                (
                    "linear",
                    sum(&|x| x.linear_force_step.abs()),
                    sum(&|x| x.linear_energy_step),
                    sum(&|x| x.linear_energy_step.abs()),
                ),
            ] {
                rows.push(
                    "whole",
                    "semi_active",
                    "switch_count",
                    ev.len() as f64,
                    "count",
                    model,
                );
                rows.push(
                    "whole",
                    "semi_active",
                    "switch_force_step_abs_sum_n",
                    fs,
                    "N",
                    model,
                );
                rows.push(
                    "whole",
                    "semi_active",
                    "switch_energy_step_sum_j",
                    es,
                    "J",
                    model,
                );
                rows.push(
                    "whole",
                    "semi_active",
                    "switch_energy_step_abs_sum_j",
                    ea,
                    "J",
                    model,
                );
            }
            rows.push(
                "whole",
                "semi_active",
                "damper_energy_j",
                semi.damper_energy,
                "J",
                "pneumatic",
            );
            rows.push(
                "whole",
                "semi_active",
                "outside_stroke_samples",
                semi.outside_stroke as f64,
                "count",
                "pneumatic",
            );
            switches = Table::builder()
                .with_f64("t_s", ev.iter().map(|x| x.n as f64 * prof.dt).collect())
                .with_f64("deflection_m", ev.iter().map(|x| x.deflection).collect())
                .with_f64("ks_from_n_per_m", ev.iter().map(|x| x.ks_from).collect())
                .with_f64("ks_to_n_per_m", ev.iter().map(|x| x.ks_to).collect())
                .with_f64("force_step_n", ev.iter().map(|x| x.force_step).collect())
                .with_f64("energy_step_j", ev.iter().map(|x| x.energy_step).collect())
                .with_f64(
                    "linear_force_step_n",
                    ev.iter().map(|x| x.linear_force_step).collect(),
                )
                .with_f64(
                    "linear_energy_step_j",
                    ev.iter().map(|x| x.linear_energy_step).collect(),
                )
                .build()?;
        }
        let n = rows.part.len();
        let table = Table::builder()
            .with_f64("volume_factor", vec![p.volume_factor; n])
            .with_f64("mass_kg", vec![e.mass_kg; n])
            .with_str("course", vec![e.course.clone(); n])
            .with_i64("seed", vec![e.seed as i64; n])
            .with_str("part", rows.part)
            .with_str("suspension", rows.susp)
            .with_str("metric", rows.metric)
            .with_f64("value", rows.value)
            .with_str("model", rows.model)
            .with_str("unit", rows.unit)
            .build()?;
        Ok(Output::table(table).with("switches.parquet", Side::Table(switches)))
    }

    fn side_name(variant: &str, side: &str) -> String {
        match side {
            "switches.parquet" => format!("pneumatic_switches/{variant}.parquet"),
            _ => format!("pneumatic_run/{variant}.{side}"),
        }
    }
}

#[derive(Default)]
struct Rows {
    part: Vec<String>,
    susp: Vec<String>,
    metric: Vec<String>,
    value: Vec<f64>,
    model: Vec<String>,
    unit: Vec<String>,
}

impl Rows {
    fn push(&mut self, part: &str, susp: &str, metric: &str, value: f64, unit: &str, model: &str) {
        self.part.push(part.into());
        self.susp.push(susp.into());
        self.metric.push(metric.into());
        self.value.push(value);
        self.unit.push(unit.into());
        self.model.push(model.into());
    }

    fn metrics(
        &mut self,
        susp: &str,
        run: &PneumaticRun,
        parts: &[evaluation::Part],
        v: &stages::vehicle::Vehicle,
    ) {
        let m = evaluation::part_metrics(&run.history, parts);
        for (part, vals) in parts.iter().zip(m) {
            for ((name, unit), val) in METRICS.iter().zip(vals) {
                self.push(&part.name, susp, name, val, unit, "pneumatic");
            }
            let y = &run.history.tire_deflection[part.start..part.end];
            let dlc = stages::pneumatic::dynamic_load_coefficient(v, y);
            self.push(
                &part.name,
                susp,
                "dynamic_load_coefficient",
                dlc,
                "-",
                "pneumatic",
            );
        }
    }
}
