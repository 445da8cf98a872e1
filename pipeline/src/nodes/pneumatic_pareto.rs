//! `pneumatic_pareto`: NSGA-II over the experiment's design box and the
//! thesis' four objectives with the dual-chamber spring's feasibility as a
//! constraint (`stages::pneumatic::FeasibleDesignProblem`, ranked by Deb's
//! constrained domination): a design whose pressure schedule leaves
//! `[p_ambient, p_supply]` at a constraint mass (and, with
//! `pneumatic.ga.road_friendly`, one whose body mode fails EU 96/53/EC at
//! the heaviest constraint mass) loses to every feasible design and is
//! never archived.
//!
//! Two kinds of node, one per lookup table (`pneumatic.ga`):
//! * `pneumatic_pareto/single_<m>kg`: the GA at the nominal mass, each
//!   design constrained at **every** sweep mass (one table used at all
//!   loads);
//! * `pneumatic_pareto/load_<m>kg`, per sweep mass: the GA at that load,
//!   constrained at that load only (the table the controller picks when the
//!   load estimate says `m`).
//!
//! The archive is written in the schema of `pareto`, so the existing
//! `selection` and `thresholds` stages build each table's designs and
//! thresholds from it; their nodes are added here as the variants
//! `selection/pneumatic_<table>` and `thresholds/pneumatic_<table>` (picks
//! and thresholds at that table's mass; the thesis' keys do not move).
//! The normalising extremes are the `extremes` node of that mass (same
//! box).

use super::common::{DesignBoxP, ObjectivesP, VehicleP, mass_tag};
use super::pneumatic_schedule::scaled;
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress, tagged};
use serde::{Deserialize, Serialize};
use stages::design::DesignProblem;
use stages::pneumatic::{FeasibleDesignProblem, SpringParams};

/// The stage.
pub struct PneumaticPareto;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Vehicle at the GA's mass.
    pub vehicle: VehicleP,
    /// Design box.
    pub design_space: DesignBoxP,
    /// Objective evaluation.
    pub objectives: ObjectivesP,
    /// NSGA-II settings (the experiment's `ga`).
    pub ga: stages::ga::Nsga2Config,
    /// The constraining spring (dead volumes × `pneumatic.ga.volume_factor`).
    pub spring: SpringParams,
    /// Sprung masses \[kg\] at which every design must be reachable.
    pub constraint_masses: Vec<f64>,
    /// Also require the road-friendly body mode at the heaviest of them.
    pub road_friendly: bool,
}

/// One lookup table of `pneumatic.ga`: its name (`single` or
/// `load_<m>kg`), the mass it is designed at \[kg\], and the masses its
/// designs must be reachable at.
pub fn tables(exp: &Experiment) -> Vec<(String, f64, Vec<f64>)> {
    let Some(g) = exp.pneumatic.as_ref().and_then(|p| p.ga.as_ref()) else {
        return vec![];
    };
    let masses = &exp.sweep.mass_kg;
    let mut t = vec![("single".to_string(), g.nominal(masses), masses.clone())];
    for &m in masses {
        t.push((format!("load_{}", mass_tag(m)), m, vec![m]));
    }
    t
}

/// The variant of `selection` and `thresholds` of table `name`.
pub fn variant(name: &str) -> String {
    format!("pneumatic_{name}")
}

impl Stage for PneumaticPareto {
    const NAME: &'static str = "pneumatic_pareto";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str = "NSGA-II archive with the pneumatic spring's reach (and optionally the road-friendly body mode) as a constraint, per lookup table";
    const COLUMNS: &'static [(&'static str, &'static str)] = &super::pareto::COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let Some(pn) = &exp.pneumatic else {
            return Ok(());
        };
        let Some(g) = &pn.ga else {
            return Ok(());
        };
        for (name, m, constraint_masses) in tables(exp) {
            let p = Params {
                vehicle: VehicleP::of(exp, m),
                design_space: DesignBoxP::of(exp),
                objectives: ObjectivesP::of(exp),
                ga: exp.nsga2_config(),
                spring: pn.params(g.volume_factor),
                constraint_masses,
                road_friendly: g.road_friendly,
            };
            let ex = dag.get("extremes", &mass_tag(m));
            let node = dag.add::<PneumaticPareto>(name.clone(), &p, vec![])?;
            let sel = super::selection::Params {
                rules: exp.selection.rules.clone(),
                cap_road_s0: exp.selection.cap_road_s0,
                masses: vec![m],
                vehicle: super::selection::UnsprungP {
                    mus: exp.vehicle.unsprung_mass_kg,
                    kt: exp.vehicle.tire_stiffness_n_per_m,
                },
                objectives: ObjectivesP::of(exp),
                designs: None,
            };
            let s = dag.add::<super::selection::Selection>(
                variant(&name),
                &sel,
                vec![
                    (tagged("pareto", &mass_tag(m)), node),
                    (tagged("extremes", &mass_tag(m)), ex),
                ],
            )?;
            let t = &exp.thresholds;
            let th = super::thresholds::Params {
                spec: super::thresholds::SpecP {
                    source: t.source,
                    placement: t.placement,
                    speed_kmh: t.speed_kmh,
                    given: t.values,
                },
                vehicle: VehicleP::of(exp, m),
                band_hz: exp.objectives.band_hz,
                masses: vec![m],
            };
            dag.add::<super::thresholds::Thresholds>(
                variant(&name),
                &th,
                vec![("selection".into(), s)],
            )?;
        }
        Ok(())
    }

    /// The GA's individuals over its generations.
    fn work(p: &Params) -> crate::dag::Work {
        crate::dag::Work::evaluations(p.ga.population as f64 * (p.ga.generations as f64 + 1.0))
    }
    fn run(p: Params, _inputs: &Inputs, progress: Progress) -> Result<Output, NodeError> {
        let (v, sp, g) = (
            p.vehicle.vehicle()?,
            p.design_space.space()?,
            p.objectives.grid()?,
        );
        let problem = FeasibleDesignProblem {
            inner: DesignProblem {
                vehicle: v,
                space: sp,
                grid: &g,
            },
            spring: scaled(&p.spring, 1.0)?,
            masses: p.constraint_masses.clone(),
            road_friendly: p.road_friendly,
        };
        let res = stages::ga::nsga2(&problem, &p.ga, &mut |r| {
            progress(
                r.generation as f64 / r.generations.max(1) as f64,
                &format!(
                    "generation {}/{}, archive {}",
                    r.generation, r.generations, r.archive_len
                ),
            );
        })
        .map_err(|e| NodeError::Other(e.to_string()))?;
        if res.archive.is_empty() {
            return Err(NodeError::Other(format!(
                "no design of the box is feasible on the spring at {:?} kg{}: widen design_space or change the spring",
                p.constraint_masses,
                if p.road_friendly {
                    " with a road-friendly body mode"
                } else {
                    ""
                }
            )));
        }
        let table = super::pareto::archive_table(&res, |f, j| {
            let sign = if j == 3 { -1.0 } else { 1.0 };
            sign * f[j]
        })?;
        Ok(Output::table(table))
    }
}
