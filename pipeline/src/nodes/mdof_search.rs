//! `mdof_search`: one design search on the half car's 4-variable or the
//! full car's 6-variable problem (`stages::vehicles::problems`), by one
//! method with one seed: NSGA-II with its population evaluated in parallel
//! (`stages::ga::nsga2_parallel`, bit-identical to the sequential run), or
//! the first `population × generations` points of the Owen-scrambled
//! Sobol' sequence (`stages::qmc::sample_problem`), the GA's quasi-random
//! twin at the same number of evaluations. The output is the archive of
//! every non-dominated design evaluated, in a long table: per design its
//! variables, objectives and body-mode properties (bounce and pitch
//! frequencies, Olley's front/rear ride-frequency ratio; roll frequency
//! for the full car). One node per (model, method, seed).

use super::common::{DesignBoxP, ObjectivesP};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::experiment::vehicle_model::{ModelKind, SearchMethod, VehicleModelSpec};
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::ga::{Nsga2Config, Problem};
use stages::road::RoadInput;
use stages::vehicle::Suspension;
use stages::vehicles::fullcar::{FullCarGrid, FullCarParams};
use stages::vehicles::halfcar::HalfCarGrid;
use stages::vehicles::problems::{
    FULL_CAR_OBJECTIVES, FULL_CAR_VARIABLES, FullCarProblem, HALF_CAR_OBJECTIVES,
    HALF_CAR_VARIABLES, HalfCarProblem,
};
use stages::vehicles::track::Coherence;

/// The stage.
pub struct MdofSearch;

/// The design problem: everything an objective value depends on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProblemP {
    /// Half or full car.
    pub kind: ModelKind,
    /// The whole vehicle at the passive suspension, bars at their lower
    /// bound (the half car is one side of it).
    pub car: FullCarParams,
    /// Left–right coherence (full car; `None` for the half car).
    pub coherence: Option<Coherence>,
    /// Per-axle `(ks, cs)` box.
    pub design_box: DesignBoxP,
    /// Anti-roll bar range \[N·m/rad\] (full car).
    pub anti_roll: Option<[f64; 2]>,
    /// Road, band and quadrature of the objectives.
    pub objectives: ObjectivesP,
}

/// A built problem of either model.
pub enum AnyProblem {
    /// 4 variables, 3 objectives.
    Half(HalfCarProblem),
    /// 6 variables, 4 objectives.
    Full(FullCarProblem),
}

impl Problem for AnyProblem {
    fn n_vars(&self) -> usize {
        match self {
            AnyProblem::Half(p) => p.n_vars(),
            AnyProblem::Full(p) => p.n_vars(),
        }
    }
    fn n_objs(&self) -> usize {
        match self {
            AnyProblem::Half(p) => p.n_objs(),
            AnyProblem::Full(p) => p.n_objs(),
        }
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        match self {
            AnyProblem::Half(p) => p.bounds(),
            AnyProblem::Full(p) => p.bounds(),
        }
    }
    fn evaluate(&self, x: &[f64], out: &mut [f64]) {
        match self {
            AnyProblem::Half(p) => p.evaluate(x, out),
            AnyProblem::Full(p) => p.evaluate(x, out),
        }
    }
}

impl AnyProblem {
    /// Names and units of the design variables.
    pub fn variables(&self) -> Vec<(&'static str, &'static str)> {
        let unit = |n: &str| {
            if n.starts_with("ks") {
                "N/m"
            } else if n.starts_with("cs") {
                "N·s/m"
            } else {
                "N·m/rad"
            }
        };
        let names: &[&'static str] = match self {
            AnyProblem::Half(_) => &HALF_CAR_VARIABLES,
            AnyProblem::Full(_) => &FULL_CAR_VARIABLES,
        };
        names.iter().map(|&n| (n, unit(n))).collect()
    }

    /// Names and units of the objectives.
    pub fn objectives(&self) -> Vec<(&'static str, &'static str)> {
        let unit = |n: &str| match n {
            "comfort" => "m/s²",
            "rattle" => "m",
            "handling" => "dimensionless",
            _ => "rad/(m/s²)",
        };
        let names: &[&'static str] = match self {
            AnyProblem::Half(_) => &HALF_CAR_OBJECTIVES,
            AnyProblem::Full(_) => &FULL_CAR_OBJECTIVES,
        };
        names.iter().map(|&n| (n, unit(n))).collect()
    }

    /// Body-mode properties of design `x`: `(name, value, unit)`.
    pub fn properties(&self, x: &[f64]) -> Vec<(&'static str, f64, &'static str)> {
        let (m, roll) = match self {
            AnyProblem::Half(p) => (p.car(x).body_modes(), None),
            AnyProblem::Full(p) => {
                let (m, r) = p.car(x).body_modes();
                (m, Some(r))
            }
        };
        let mut out = vec![
            ("bounce_hz", m.bounce_hz, "Hz"),
            ("pitch_hz", m.pitch_hz, "Hz"),
            ("front_ride_hz", m.front_ride_hz, "Hz"),
            ("rear_ride_hz", m.rear_ride_hz, "Hz"),
            ("olley_ratio", m.olley_ratio, "dimensionless"),
        ];
        if let Some(r) = roll {
            out.push(("roll_hz", r, "Hz"));
        }
        out
    }
}

impl ProblemP {
    /// The problem of the experiment's `vehicle_model` section.
    pub fn of(exp: &Experiment, vm: &VehicleModelSpec) -> Result<Self, FieldError> {
        let v = &exp.vehicle;
        let passive = Suspension::new(v.passive_ks_n_per_m, v.passive_cs_ns_per_m)
            .map_err(|e| FieldError::new("vehicle.passive_ks_n_per_m", e))?;
        let lo = vm.anti_roll_n_m_per_rad[0];
        let car = vm
            .full_car(passive, passive, (lo, lo))
            .map_err(|e| FieldError::new("vehicle_model", e))?;
        let full = vm.kind == ModelKind::FullCar;
        Ok(Self {
            kind: vm.kind,
            car: *car.params(),
            coherence: full.then(|| vm.coherence.coherence()),
            design_box: DesignBoxP::of(exp),
            anti_roll: full.then_some(vm.anti_roll_n_m_per_rad),
            objectives: ObjectivesP::of(exp),
        })
    }

    /// The `model` column value.
    pub fn model(&self) -> &'static str {
        self.kind.name()
    }

    /// Builds the problem.
    pub fn build(&self) -> Result<AnyProblem, NodeError> {
        let o = &self.objectives;
        let road = RoadInput::new(o.road_s0, o.speed_kmh / 3.6)?;
        let band = o.band()?;
        let space = self.design_box.space()?;
        let full = stages::vehicles::fullcar::FullCar::new(self.car)?;
        Ok(match self.kind {
            ModelKind::HalfCar => {
                let base = full.symmetric_half();
                let grid = HalfCarGrid::new(road, band, o.nodes, base.wheelbase())?;
                AnyProblem::Half(HalfCarProblem::new(base, space, grid)?)
            }
            ModelKind::FullCar => {
                let coherence = self.coherence.unwrap_or(Coherence::Full);
                let grid = FullCarGrid::for_car(&full, road, band, o.nodes, coherence)?;
                let [lo, hi] = self.anti_roll.unwrap_or([0.0, 50e3]);
                AnyProblem::Full(FullCarProblem::new(full, space, (lo, hi), grid)?)
            }
        })
    }
}

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// The problem.
    pub problem: ProblemP,
    /// The method.
    pub method: SearchMethod,
    /// NSGA-II settings (population, generations and seed included); the
    /// Sobol' twin takes `population × generations` points scrambled with
    /// the same seed.
    pub ga: Nsga2Config,
}

/// Output columns and units.
pub const COLUMNS: [(&str, &str); 8] = [
    ("model", "half_car or full_car"),
    ("method", "nsga2 or sobol"),
    ("seed", "GA seed or Sobol' scramble seed"),
    ("design", "index in the archive"),
    ("role", "variable, objective, property or run"),
    ("name", "e.g. ks_front, comfort, olley_ratio, evaluations"),
    ("value", "see unit"),
    ("unit", "unit of value"),
];

/// The variant of a search: `half_car_nsga2_s1`.
pub fn variant(model: &str, method: SearchMethod, seed: u64) -> String {
    format!("{model}_{}_s{seed}", method.name())
}

/// The GA settings of the section: the experiment's `ga` operators with
/// the section's population, generations and `seed`.
pub fn ga_of(exp: &Experiment, vm: &VehicleModelSpec, seed: u64) -> Nsga2Config {
    let g = &exp.ga;
    Nsga2Config {
        population: vm.search.population,
        generations: vm.search.generations,
        sbx_eta: g.sbx_eta,
        crossover_prob: g.crossover_prob,
        mutation_eta: g.mutation_eta,
        mutation_prob: None,
        seed,
    }
}

/// One archive: designs `(x, f)` with their evaluation count, as the
/// long table of [`COLUMNS`].
pub fn archive_table(
    p: &AnyProblem,
    model: &str,
    method: SearchMethod,
    seed: u64,
    designs: &[(Vec<f64>, Vec<f64>)],
    evaluations: usize,
) -> Result<Table, NodeError> {
    let vars = p.variables();
    let objs = p.objectives();
    let mut rows: Vec<(i64, &str, &str, f64, &str)> = vec![];
    rows.push((-1, "run", "evaluations", evaluations as f64, "count"));
    rows.push((-1, "run", "archive_size", designs.len() as f64, "count"));
    for (i, (x, f)) in designs.iter().enumerate() {
        let i = i as i64;
        for ((n, u), v) in vars.iter().zip(x) {
            rows.push((i, "variable", n, *v, u));
        }
        for ((n, u), v) in objs.iter().zip(f) {
            rows.push((i, "objective", n, *v, u));
        }
        for (n, v, u) in p.properties(x) {
            rows.push((i, "property", n, v, u));
        }
    }
    let n = rows.len();
    Ok(Table::builder()
        .with_str("model", vec![model.to_string(); n])
        .with_str("method", vec![method.name().to_string(); n])
        .with_i64("seed", vec![seed as i64; n])
        .with_i64("design", rows.iter().map(|r| r.0).collect())
        .with_str("role", rows.iter().map(|r| r.1.to_string()))
        .with_str("name", rows.iter().map(|r| r.2.to_string()))
        .with_f64("value", rows.iter().map(|r| r.3).collect())
        .with_str("unit", rows.iter().map(|r| r.4.to_string()))
        .build()?)
}

/// The objective vectors of an archive table, by design index.
pub fn archive_objectives(t: &Table) -> Result<Vec<Vec<f64>>, NodeError> {
    let (design, role, value) = (t.i64s("design")?, t.strs("role")?, t.f64s("value")?);
    let mut out: Vec<Vec<f64>> = vec![];
    for ((&d, r), &v) in design.iter().zip(role).zip(value) {
        if r != "objective" {
            continue;
        }
        let d = d as usize;
        if out.len() <= d {
            out.resize(d + 1, vec![]);
        }
        out[d].push(v);
    }
    Ok(out)
}

/// The variable vectors of an archive table, by design index.
pub fn archive_variables(t: &Table) -> Result<Vec<Vec<f64>>, NodeError> {
    let (design, role, value) = (t.i64s("design")?, t.strs("role")?, t.f64s("value")?);
    let mut out: Vec<Vec<f64>> = vec![];
    for ((&d, r), &v) in design.iter().zip(role).zip(value) {
        if r != "variable" {
            continue;
        }
        let d = d as usize;
        if out.len() <= d {
            out.resize(d + 1, vec![]);
        }
        out[d].push(v);
    }
    Ok(out)
}

/// Designs `(x, f)` of an archive.
pub type Designs = Vec<(Vec<f64>, Vec<f64>)>;

/// Runs one search (module doc): the archive's designs and the number of
/// evaluations.
pub fn search(
    p: &AnyProblem,
    method: SearchMethod,
    ga: &Nsga2Config,
    progress: Progress,
) -> Result<(Designs, usize), NodeError> {
    match method {
        SearchMethod::Nsga2 => {
            let r = stages::ga::nsga2_parallel(p, ga, &mut |g| {
                progress(
                    g.generation as f64 / g.generations as f64,
                    &format!("generation {}/{}", g.generation, g.generations),
                )
            })
            .map_err(|e| NodeError::Other(e.to_string()))?;
            Ok((
                r.archive.into_iter().map(|i| (i.x, i.f)).collect(),
                r.evaluations,
            ))
        }
        SearchMethod::Sobol => {
            let n = ga.population * ga.generations;
            let sample = stages::qmc::sample_problem(p, n, ga.seed)?;
            let fs: Vec<Vec<f64>> = sample.iter().map(|s| s.f.clone()).collect();
            let mut keep = stages::pareto::non_dominated_indices(&fs);
            keep.sort_unstable();
            Ok((
                keep.into_iter()
                    .map(|i| (sample[i].x.clone(), sample[i].f.clone()))
                    .collect(),
                n,
            ))
        }
    }
}

impl Stage for MdofSearch {
    const NAME: &'static str = "mdof_search";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str = "half/full-car design search (NSGA-II or scrambled Sobol'): archive of non-dominated designs";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let Some(vm) = &exp.vehicle_model else {
            return Ok(());
        };
        let problem = ProblemP::of(exp, vm)?;
        for &method in &vm.search.methods {
            for seed in vm.search.seeds.values() {
                let p = Params {
                    problem: problem.clone(),
                    method,
                    ga: ga_of(exp, vm, seed),
                };
                dag.add::<MdofSearch>(variant(problem.model(), method, seed), &p, vec![])?;
            }
        }
        Ok(())
    }

    /// The search's individuals over its generations.
    fn work(p: &Params) -> crate::dag::Work {
        crate::dag::Work::evaluations(p.ga.population as f64 * (p.ga.generations as f64 + 1.0))
    }
    fn run(p: Params, _inputs: &Inputs, progress: Progress) -> Result<Output, NodeError> {
        let problem = p.problem.build()?;
        let (designs, evaluations) = search(&problem, p.method, &p.ga, progress)?;
        Ok(Output::table(archive_table(
            &problem,
            p.problem.model(),
            p.method,
            p.ga.seed,
            &designs,
            evaluations,
        )?))
    }
}
