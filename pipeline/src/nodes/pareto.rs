//! `pareto`: one NSGA-II run per mass over `(ks, cs)` with the thesis' four
//! objectives (`stages::design::DesignProblem`), returning the archive of
//! every non-dominated design it evaluated (reading notes §4) and which of
//! them are in the final population.

use super::common::{DesignBoxP, OBJ_COLS, ObjectivesP, VehicleP, mass_tag};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::design::DesignProblem;

/// The stage.
pub struct Pareto;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Vehicle.
    pub vehicle: VehicleP,
    /// Design box.
    pub design_space: DesignBoxP,
    /// Objective evaluation.
    pub objectives: ObjectivesP,
    /// NSGA-II settings.
    pub ga: stages::ga::Nsga2Config,
}

/// Output columns and units.
pub const COLUMNS: [(&str, &str); 8] = [
    ("ks", "N/m"),
    ("cs", "N·s/m"),
    (OBJ_COLS[0], "m/s²"),
    (OBJ_COLS[1], "m"),
    (OBJ_COLS[2], "m"),
    (OBJ_COLS[3], "Hz"),
    ("in_final_population", "bool"),
    ("evaluations", "count"),
];

impl Stage for Pareto {
    const NAME: &'static str = "pareto";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str = "NSGA-II archive of non-dominated designs, per mass";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        for &m in &exp.sweep.mass_kg {
            let p = Params {
                vehicle: VehicleP::of(exp, m),
                design_space: DesignBoxP::of(exp),
                objectives: ObjectivesP::of(exp),
                ga: exp.nsga2_config(),
            };
            dag.add::<Pareto>(mass_tag(m), &p, vec![])?;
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
        let problem = DesignProblem {
            vehicle: v,
            space: sp,
            grid: &g,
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
        let table = archive_table(&res, |f, j| {
            let sign = if j == 3 { -1.0 } else { 1.0 };
            sign * f[j]
        })?;
        Ok(Output::table(table))
    }
}

/// The archive of a GA run on the `(ks, cs)` design problem as the
/// `pareto` table: `ks`, `cs`, the four raw objectives (`raw(f, j)` turns
/// the GA's minimised objective vector into objective `j`'s raw value),
/// whether each design is in the final population, and the evaluation
/// count. Shared by `pareto`, `pneumatic_pareto` and `robust_pareto`.
pub(crate) fn archive_table(
    res: &stages::ga::Nsga2Result,
    raw: impl Fn(&[f64], usize) -> f64,
) -> Result<Table, NodeError> {
    let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<u64>>();
    let final_pop: std::collections::HashSet<Vec<u64>> =
        res.population.iter().map(|i| bits(&i.x)).collect();
    let mut b = Table::builder()
        .with_f64("ks", res.archive.iter().map(|i| i.x[0]).collect())
        .with_f64("cs", res.archive.iter().map(|i| i.x[1]).collect());
    for (j, c) in OBJ_COLS.iter().enumerate() {
        b = b.with_f64(c, res.archive.iter().map(|i| raw(&i.f, j)).collect());
    }
    Ok(b.with_bool(
        "in_final_population",
        res.archive
            .iter()
            .map(|i| final_pop.contains(&bits(&i.x)))
            .collect(),
    )
    .with_i64(
        "evaluations",
        vec![res.evaluations as i64; res.archive.len()],
    )
    .build()?)
}
