//! `robust_pareto`: NSGA-II on the robust objectives of
//! `stages::robust::RobustProblem` at `robust.mass_kg`: each objective a
//! robust statistic (mean + k·σ or a quantile) over `robust.samples`
//! perturbed cars with common random numbers, normalised by the nominal
//! car's extremes over the design box (the `extremes` node of that mass,
//! Table 3-1, so robust and nominal values share one scale).
//!
//! The archive is written in the schema of `pareto`, its objective columns
//! mapped back from the robust normalised values `r` to the raw scale,
//! `raw_j = min_j + n_j (max_j - min_j)` with `n = r` for comfort, rattle,
//! handling and `n = 1 - r` for the natural frequency (the GA minimises
//! `1 - n4`): a reader that normalises with the same extremes (the
//! `selection` stage) sees the robust values themselves. So the existing
//! `selection` and `thresholds` stages rebuild the class designs and the
//! lookup table from the robust set; their nodes are added here as the
//! variants `selection/robust` and `thresholds/robust` (the thesis'
//! `selection` and `thresholds` keys do not move).

use super::common::{DesignBoxP, ObjectivesP, VehicleP, extremes_from, mass_tag};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress, tagged};
use serde::{Deserialize, Serialize};
use stages::robust::{RobustProblem, RobustSpec};

/// The stage.
pub struct RobustPareto;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Nominal vehicle.
    pub vehicle: VehicleP,
    /// Design box.
    pub design_space: DesignBoxP,
    /// Objective evaluation.
    pub objectives: ObjectivesP,
    /// NSGA-II settings (the experiment's `ga`).
    pub ga: stages::ga::Nsga2Config,
    /// Stochastic parameters, samples, seed, statistic.
    pub robust: RobustSpec,
}

/// The variant of the selection and thresholds rebuilt from the robust set.
pub const VARIANT: &str = "robust";

impl Stage for RobustPareto {
    const NAME: &'static str = "robust_pareto";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str = "NSGA-II archive of the robust objectives (mean + k·sd or a quantile over perturbed cars), on the raw scale of pareto";
    const COLUMNS: &'static [(&'static str, &'static str)] = &super::pareto::COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let Some(r) = &exp.robust else {
            return Ok(());
        };
        let m = r.mass_kg;
        let p = Params {
            vehicle: VehicleP::of(exp, m),
            design_space: DesignBoxP::of(exp),
            objectives: ObjectivesP::of(exp),
            ga: exp.nsga2_config(),
            robust: RobustSpec {
                stochastic: r.stochastic,
                samples: r.samples,
                seed: r.seed,
                statistic: r.statistic,
            },
        };
        let ex = dag.get("extremes", &mass_tag(m));
        let node = dag.add::<RobustPareto>(mass_tag(m), &p, vec![("extremes".into(), ex)])?;
        // The selection and thresholds of the robust set, on this mass.
        let sel = super::selection::Params {
            rules: exp.selection.rules.clone(),
            cap_road_s0: exp.selection.cap_road_s0,
            masses: vec![m],
            vehicle: super::selection::UnsprungP {
                mus: exp.vehicle.unsprung_mass_kg,
                kt: exp.vehicle.tire_stiffness_n_per_m,
            },
            objectives: ObjectivesP::of(exp),
            // The robust set's own picks, never the pinned designs.
            designs: None,
        };
        let s = dag.add::<super::selection::Selection>(
            VARIANT,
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
            vehicle: VehicleP::of(exp, t.mass_kg),
            band_hz: exp.objectives.band_hz,
            masses: vec![m],
        };
        dag.add::<super::thresholds::Thresholds>(VARIANT, &th, vec![("selection".into(), s)])?;
        Ok(())
    }

    /// The GA's individuals over its generations, each on every sample.
    fn work(p: &Params) -> crate::dag::Work {
        crate::dag::Work::evaluations(
            p.ga.population as f64 * (p.ga.generations as f64 + 1.0) * p.robust.samples as f64,
        )
    }
    fn run(p: Params, inputs: &Inputs, progress: Progress) -> Result<Output, NodeError> {
        let (v, sp, g) = (
            p.vehicle.vehicle()?,
            p.design_space.space()?,
            p.objectives.grid()?,
        );
        let ex = extremes_from(inputs.one("extremes")?)?;
        let problem = RobustProblem::new(v, sp, &g, ex, &p.robust)?;
        let res = stages::ga::nsga2(&problem, &p.ga, &mut |r| {
            progress(
                r.generation as f64 / r.generations.max(1) as f64,
                &format!("generation {}/{}", r.generation, r.generations),
            );
        })
        .map_err(|e| NodeError::Other(e.to_string()))?;
        // The GA minimises normalised objectives (the natural frequency as
        // 1 − n); the table holds raw values, as `pareto`'s does.
        let table = super::pareto::archive_table(&res, |f, j| {
            let n = if j == 3 { 1.0 - f[3] } else { f[j] };
            ex.min[j] + n * (ex.max[j] - ex.min[j])
        })?;
        Ok(Output::table(table))
    }
}
