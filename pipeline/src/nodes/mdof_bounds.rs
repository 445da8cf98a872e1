//! `mdof_bounds`: the normalisation bounds of the half- or full-car design
//! problem. No dense grid exists in 4-D or 6-D, so the bounds are each
//! objective's minimum and maximum over a large Owen-scrambled Sobol'
//! sample of the design box plus its `2^d` corners
//! (`stages::qmc::objective_bounds`; the sample size, the corner count and
//! the seed are in the table). One node per model; every archive's
//! hypervolume is taken in objectives normalised by these bounds.

use super::mdof_search::ProblemP;
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::ga::Problem;

/// The stage.
pub struct MdofBounds;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// The problem.
    pub problem: ProblemP,
    /// Sobol' designs sampled.
    pub samples: usize,
    /// Their scramble seed.
    pub seed: u64,
}

/// Output columns and units.
pub const COLUMNS: [(&str, &str); 8] = [
    ("model", "half_car or full_car"),
    ("objective", "name"),
    ("min", "objective's unit"),
    ("max", "objective's unit"),
    ("unit", "unit of min and max"),
    ("samples", "Sobol' designs evaluated"),
    ("corners", "box corners evaluated besides them"),
    ("seed", "scramble seed"),
];

/// Reads the bounds back: per objective in problem order, `(min, max)`.
pub fn bounds_from(t: &Table) -> Result<(Vec<f64>, Vec<f64>), NodeError> {
    Ok((t.f64s("min")?.to_vec(), t.f64s("max")?.to_vec()))
}

impl Stage for MdofBounds {
    const NAME: &'static str = "mdof_bounds";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str =
        "half/full-car objective bounds from a scrambled Sobol' sample and the box corners";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let Some(vm) = &exp.vehicle_model else {
            return Ok(());
        };
        let problem = ProblemP::of(exp, vm)?;
        let p = Params {
            samples: vm.quality.bounds_samples,
            seed: vm.quality.bounds_seed,
            problem,
        };
        dag.add::<MdofBounds>(p.problem.model(), &p, vec![])?;
        Ok(())
    }

    fn run(p: Params, _inputs: &Inputs, progress: Progress) -> Result<Output, NodeError> {
        let problem = p.problem.build()?;
        progress(0.0, "sampling");
        let b = stages::qmc::objective_bounds(&problem, p.samples, p.seed)?;
        let objs = problem.objectives();
        let n = problem.n_objs();
        Ok(Output::table(
            Table::builder()
                .with_str("model", vec![p.problem.model().to_string(); n])
                .with_str("objective", objs.iter().map(|o| o.0.to_string()))
                .with_f64("min", b.min.clone())
                .with_f64("max", b.max.clone())
                .with_str("unit", objs.iter().map(|o| o.1.to_string()))
                .with_i64("samples", vec![b.samples as i64; n])
                .with_i64("corners", vec![b.corners as i64; n])
                .with_i64("seed", vec![b.seed as i64; n])
                .build()?,
        ))
    }
}
