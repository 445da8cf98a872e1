//! `robust_evaluate`: the nominal designs (the thesis' `selection`) and
//! the robust ones (`selection/robust`, from `robust_pareto`) on one
//! population of `robust.population` perturbed cars, drawn with seed
//! `robust.seed + 1` (independent of the GA's samples; the same cars for
//! every design: common random numbers). One row per (source, class,
//! objective).
//!
//! Per design and objective (`stages::objectives::evaluate` on the
//! experiment's objective road: weighted RMS body acceleration, RMS
//! suspension and tire deflection, body natural frequency) over the
//! population: `nominal` (the unperturbed car), `mean`, and the worst-case
//! quantile `worst`: the 95th percentile for the three minimised
//! objectives, the 5th for the natural frequency (the maximised one),
//! Hyndman–Fan type 7. Its 95 % interval is distribution-free, between the
//! order statistics of ranks `n q ∓ 1.96 √(n q (1 - q))` (rounded out,
//! 1-based; W. J. Conover, *Practical Nonparametric Statistics*, 3rd ed.
//! 1999, §3.2, the normal approximation to the binomial).
//! `change_pct` on a robust row is `100 (worst - worst_nominal_design) /
//! worst_nominal_design` for the same class and objective.

use super::common::{ObjectivesP, VehicleP, designs_from};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::objectives;
use stages::robust::{Samples, Stochastic, quantile_sorted};

/// The stage.
pub struct RobustEvaluate;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Nominal vehicle.
    pub vehicle: VehicleP,
    /// Objective evaluation.
    pub objectives: ObjectivesP,
    /// The stochastic parameters.
    pub stochastic: Stochastic,
    /// Perturbed cars.
    pub population: usize,
    /// Seed of the population.
    pub seed: u64,
}

/// Output columns and units.
pub const COLUMNS: [(&str, &str); 14] = [
    ("source", "nominal or robust design set"),
    ("class", "D, C, B or A"),
    ("ks", "N/m"),
    ("cs", "N·s/m"),
    (
        "objective",
        "comfort, rattle, handling or natural_frequency",
    ),
    ("nominal", "see unit: the unperturbed car"),
    ("mean", "see unit"),
    (
        "quantile",
        "probability of the worst-case quantile (0.95; 0.05 for natural_frequency)",
    ),
    ("worst", "see unit"),
    ("worst_ci95_low", "see unit"),
    ("worst_ci95_high", "see unit"),
    (
        "change_pct",
        "% of the nominal design's worst (robust rows)",
    ),
    ("n_cars", "count"),
    ("unit", "unit of the values"),
];

const UNITS: [&str; 4] = ["m/s²", "m", "m", "Hz"];
const CLASS: [&str; 4] = ["D", "C", "B", "A"];

impl Stage for RobustEvaluate {
    const NAME: &'static str = "robust_evaluate";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str = "nominal against robust designs on a population of perturbed cars: worst-case (95th percentile) objectives with intervals";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let Some(r) = &exp.robust else {
            return Ok(());
        };
        let p = Params {
            vehicle: VehicleP::of(exp, r.mass_kg),
            objectives: ObjectivesP::of(exp),
            stochastic: r.stochastic,
            population: r.population,
            seed: r.seed.wrapping_add(1),
        };
        let inputs = vec![
            ("nominal".to_string(), dag.get("selection", "")),
            (
                "robust".to_string(),
                dag.get("selection", super::robust_pareto::VARIANT),
            ),
        ];
        dag.add::<RobustEvaluate>("", &p, inputs)?;
        Ok(())
    }

    /// Each perturbed car with each of the (at most eight) designs compared.
    fn work(p: &Params) -> crate::dag::Work {
        crate::dag::Work::evaluations(8.0 * p.population as f64)
    }
    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let v = p.vehicle.vehicle()?;
        let g = p.objectives.grid()?;
        // Samples::draw holds at most MAX_SAMPLES; a larger population is
        // drawn in blocks, seeds seed + k · 1000003.
        let mut blocks = vec![];
        let mut left = p.population;
        let mut k = 0u64;
        while left > 0 {
            let n = left.min(stages::robust::MAX_SAMPLES);
            blocks.push(Samples::draw(
                p.stochastic,
                n,
                p.seed.wrapping_add(k * 1_000_003),
            )?);
            left -= n;
            k += 1;
        }
        let mut o = Out::default();
        let mut nominal_worst = [[0.0; 4]; 4];
        for source in ["nominal", "robust"] {
            let designs = designs_from(inputs.one(source)?)?;
            for (c, d) in designs.iter().enumerate() {
                let nom = objectives::evaluate(&v, *d, &g);
                let mut vals: Vec<[f64; 4]> = Vec::with_capacity(p.population);
                for b in &blocks {
                    for i in 0..b.len() {
                        let car = b.car(i, &v, *d)?;
                        vals.push(objectives::evaluate(&car.vehicle, car.suspension, &g));
                    }
                }
                for j in 0..4 {
                    let mut x: Vec<f64> = vals.iter().map(|r| r[j]).collect();
                    x.sort_by(f64::total_cmp);
                    let q = if j == 3 { 0.05 } else { 0.95 };
                    let worst = quantile_sorted(&x, q);
                    let (lo, hi) = order_interval(&x, q);
                    let change = if source == "nominal" {
                        nominal_worst[c][j] = worst;
                        None
                    } else {
                        Some(100.0 * (worst - nominal_worst[c][j]) / nominal_worst[c][j])
                    };
                    o.source.push(source.to_string());
                    o.class.push(CLASS[c].to_string());
                    o.ks.push(d.ks());
                    o.cs.push(d.cs());
                    o.objective.push(objectives::NAMES[j].to_string());
                    o.nominal.push(nom[j]);
                    o.mean.push(x.iter().sum::<f64>() / x.len() as f64);
                    o.q.push(q);
                    o.worst.push(worst);
                    o.lo.push(lo);
                    o.hi.push(hi);
                    o.change.push(change);
                    o.n.push(x.len() as i64);
                    o.unit.push(UNITS[j].to_string());
                }
            }
        }
        Ok(Output::table(
            Table::builder()
                .with_str("source", o.source)
                .with_str("class", o.class)
                .with_f64("ks", o.ks)
                .with_f64("cs", o.cs)
                .with_str("objective", o.objective)
                .with_f64("nominal", o.nominal)
                .with_f64("mean", o.mean)
                .with_f64("quantile", o.q)
                .with_f64("worst", o.worst)
                .with_f64("worst_ci95_low", o.lo)
                .with_f64("worst_ci95_high", o.hi)
                .with_opt_f64("change_pct", o.change)
                .with_i64("n_cars", o.n)
                .with_str("unit", o.unit)
                .build()?,
        ))
    }
}

/// The distribution-free 95 % interval of the `q`-quantile of the sorted
/// `x` (module doc): order statistics of ranks `n q ∓ 1.96 √(n q (1-q))`.
pub fn order_interval(x: &[f64], q: f64) -> (f64, f64) {
    let n = x.len() as f64;
    let h = 1.96 * (n * q * (1.0 - q)).sqrt();
    let lo = ((n * q - h).floor().max(1.0) as usize).min(x.len());
    let hi = ((n * q + h).ceil().max(1.0) as usize).min(x.len());
    (x[lo - 1], x[hi - 1])
}

#[derive(Default)]
struct Out {
    source: Vec<String>,
    class: Vec<String>,
    ks: Vec<f64>,
    cs: Vec<f64>,
    objective: Vec<String>,
    nominal: Vec<f64>,
    mean: Vec<f64>,
    q: Vec<f64>,
    worst: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    change: Vec<Option<f64>>,
    n: Vec<i64>,
    unit: Vec<String>,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On 1..=100 the 95th percentile's ranks are 95 ∓ 4.27: 90 and 100.
    #[test]
    fn order_interval_by_hand() {
        let x: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(order_interval(&x, 0.95), (90.0, 100.0));
        assert_eq!(order_interval(&x, 0.05), (1.0, 10.0));
    }
}
