//! `grid`: the dense `n × n` grid over the `(ks, cs)` box with the four raw
//! objectives at every node and its non-dominated flags (four objectives,
//! and the three of the thesis' Pareto surfaces). For two design variables
//! this is the exact answer the GA archive is held against.

use super::common::{DesignBoxP, OBJ_COLS, ObjectivesP, VehicleP, mass_tag};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::objectives;

/// The stage.
pub struct Grid;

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
    /// Points per axis.
    pub n: usize,
}

/// Output columns and units.
pub const COLUMNS: [(&str, &str); 8] = [
    ("ks", "N/m"),
    ("cs", "N·s/m"),
    (OBJ_COLS[0], "m/s²"),
    (OBJ_COLS[1], "m"),
    (OBJ_COLS[2], "m"),
    (OBJ_COLS[3], "Hz"),
    ("non_dominated_4", "bool"),
    ("non_dominated_3", "bool"),
];

impl Stage for Grid {
    const NAME: &'static str = "grid";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str = "dense (ks, cs) grid with raw objectives, per mass";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        for &m in &exp.sweep.mass_kg {
            let p = Params {
                vehicle: VehicleP::of(exp, m),
                design_space: DesignBoxP::of(exp),
                objectives: ObjectivesP::of(exp),
                n: exp.grid.n,
            };
            dag.add::<Grid>(mass_tag(m), &p, vec![])?;
        }
        Ok(())
    }

    /// `n²` designs.
    fn work(p: &Params) -> crate::dag::Work {
        crate::dag::Work::evaluations((p.n as f64).powi(2))
    }
    fn run(p: Params, _inputs: &Inputs, progress: Progress) -> Result<Output, NodeError> {
        let (v, sp, g) = (
            p.vehicle.vehicle()?,
            p.design_space.space()?,
            p.objectives.grid()?,
        );
        progress(0.0, "evaluating grid");
        let dense = objectives::dense_grid(&v, &sp, &g, p.n);
        progress(0.7, "non-dominated sets");
        let pts4: Vec<Vec<f64>> = dense
            .objectives
            .iter()
            .map(|o| objectives::as_minimised(o).to_vec())
            .collect();
        let pts3: Vec<Vec<f64>> = dense.objectives.iter().map(|o| o[..3].to_vec()).collect();
        let mut nd4 = vec![false; pts4.len()];
        for i in stages::pareto::non_dominated_indices(&pts4) {
            nd4[i] = true;
        }
        let mut nd3 = vec![false; pts3.len()];
        for i in stages::pareto::non_dominated_indices(&pts3) {
            nd3[i] = true;
        }
        let mut b = Table::builder()
            .with_f64("ks", dense.ks.clone())
            .with_f64("cs", dense.cs.clone());
        for (j, c) in OBJ_COLS.iter().enumerate() {
            b = b.with_f64(c, dense.objectives.iter().map(|o| o[j]).collect());
        }
        let table = b
            .with_bool("non_dominated_4", nd4)
            .with_bool("non_dominated_3", nd3)
            .build()?;
        Ok(Output::table(table))
    }
}
