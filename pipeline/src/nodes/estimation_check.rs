//! `estimation_check`: the open-loop check of `rms_corrected` on
//! stationary roads against the analytic values, one row per (speed, mass,
//! design). One node per experiment with an `estimation.check`.
//!
//! Each design of the thesis' selection (D, C, B, A) drives, fixed, the
//! mean road of its own class (`S0` = 256, 64, 16, 4 × 1e-6 m³) for
//! `check.duration_s` at each `estimation.speeds_kmh` (or the speeds of
//! the estimation courses) and sprung mass, on `check.seeds` road seeds,
//! behind an ideal sensor; `rms_corrected` (10.02 s window) reports `Ŝ0`
//! every second once its window is full (`stages::estimators::policy`,
//! open loop).
//!
//! - **Bias**: `bias_pct = 100 (mean Ŝ0 / S0 - 1)` over all estimates; its
//!   95 % interval from the per-seed means (Student t, `n - 1` degrees).
//! - **Spread**: `spread_rel` = sample sd / mean of the estimates (the
//!   overlapping windows all count; their variance is unbiased), against
//!   `spread_analytic = 1/√(B_s T)`, the relative random error of a mean
//!   square over `T` = 10.02 s of a Gaussian process of statistical
//!   bandwidth `B_s = (∫G df)² / ∫G² df` (Bendat & Piersol, *Random Data*,
//!   4th ed. 2010, §8.2; `stages::estimators::rms_corrected`).
//!
//! `unbiased` is `|bias_pct| < 5`, `spread_agrees` is
//! `|spread_rel / spread_analytic - 1| < 0.2`.

use super::common::{VehicleP, designs_from};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::montecarlo::ci95_half;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress};
use crate::table::Table;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use stages::estimators::Conditions;
use stages::estimators::policy::{SpeedSchedule, Watch, open_loop_history};
use stages::estimators::rms_corrected::{
    RmsCorrected, RmsCorrectedSettings, statistical_bandwidth,
};
use stages::road::{Band, Course, Segment, synthesize};
use stages::sensors::SensorSpec;

/// The stage.
pub struct EstimationCheck;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Unsprung mass and tire (the sprung mass is each of `masses`).
    pub vehicle: VehicleP,
    /// Sprung masses \[kg\].
    pub masses: Vec<f64>,
    /// Speeds \[km/h\].
    pub speeds_kmh: Vec<f64>,
    /// Length of each run \[s\].
    pub duration_s: f64,
    /// Road seeds `0..seeds`.
    pub seeds: u64,
    /// Simulation step \[s\].
    pub dt_s: f64,
    /// Band \[Hz\].
    pub band_hz: [f64; 2],
}

/// Output columns and units.
pub const COLUMNS: [(&str, &str); 16] = [
    ("speed_kmh", "km/h"),
    ("mass_kg", "kg"),
    ("design", "D, C, B or A (fixed)"),
    ("s0_m3", "m³, the road's roughness"),
    ("n_seeds", "count"),
    ("n_estimates", "count"),
    ("mean_s0_m3", "m³"),
    ("bias_pct", "%"),
    ("bias_ci95_low_pct", "%"),
    ("bias_ci95_high_pct", "%"),
    (
        "spread_rel",
        "dimensionless, sd / mean of the 10 s-window estimates",
    ),
    ("spread_analytic", "dimensionless, 1/sqrt(B_s T)"),
    ("spread_ratio", "spread_rel / spread_analytic"),
    ("bandwidth_hz", "Hz, statistical bandwidth B_s"),
    ("unbiased", "|bias_pct| < 5"),
    ("spread_agrees", "|spread_ratio - 1| < 0.2"),
];

const CLASS: [&str; 4] = ["D", "C", "B", "A"];
const S0: [f64; 4] = [256e-6, 64e-6, 16e-6, 4e-6];

impl Stage for EstimationCheck {
    const NAME: &'static str = "estimation_check";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str = "rms_corrected in open loop on stationary roads: S0 bias and 10 s-window spread against the analytic value";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let e = &exp.estimation;
        let Some(c) = e.check else {
            return Ok(());
        };
        if e.is_empty() {
            return Ok(());
        }
        let mut speeds = e.speeds_kmh.clone();
        if speeds.is_empty() {
            for name in exp.estimation_courses() {
                for s in super::common::segments_of(exp, &name) {
                    if !speeds.contains(&s.speed_kmh) {
                        speeds.push(s.speed_kmh);
                    }
                }
            }
        }
        let p = Params {
            vehicle: VehicleP::of(exp, 0.0),
            masses: exp.estimation_masses(),
            speeds_kmh: speeds,
            duration_s: c.duration_s,
            seeds: c.seeds,
            dt_s: exp.simulation.dt_s,
            band_hz: exp.objectives.band_hz,
        };
        let inputs = vec![("selection".to_string(), dag.get("selection", ""))];
        dag.add::<EstimationCheck>("", &p, inputs)?;
        Ok(())
    }

    /// Four designs per mass, speed and seed, each `duration_s` long.
    fn work(p: &Params) -> crate::dag::Work {
        crate::dag::Work::simulated(
            4.0 * (p.masses.len() * p.speeds_kmh.len()) as f64 * p.seeds as f64 * p.duration_s,
        )
    }
    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let designs = designs_from(inputs.one("selection")?)?;
        let band = Band::new(p.band_hz[0], p.band_hz[1])?;
        let mut cases = vec![];
        for &v in &p.speeds_kmh {
            for &m in &p.masses {
                for d in 0..4 {
                    cases.push((v, m, d));
                }
            }
        }
        let settings = RmsCorrectedSettings {
            decision_period: 100,
            band,
            ..Default::default()
        };
        let window_s = settings.window as f64 / settings.sample_rate_hz;
        // One stationary open-loop run: the decided estimates.
        let one = |v: f64, m: f64, d: usize, seed: u64| -> Result<Vec<f64>, NodeError> {
            let car = VehicleP { ms: m, ..p.vehicle }.vehicle()?;
            let course = Course {
                segments: vec![Segment::new(S0[d], v, p.duration_s)?],
            };
            let prof = synthesize(&course, p.dt_s, band, seed)?;
            let est = RmsCorrected::new(settings)?;
            let mut watch = Watch::new(
                est,
                SensorSpec::default(),
                seed,
                car,
                SpeedSchedule::constant(v / 3.6)?,
                p.dt_s,
            )?
            .recording();
            open_loop_history(&car, &prof, designs[d], &mut watch)?;
            Ok(watch
                .estimates()
                .iter()
                .filter(|e| e.decided)
                .filter_map(|e| e.s0)
                .collect())
        };
        let results: Vec<Result<Vec<Vec<f64>>, NodeError>> = cases
            .par_iter()
            .map(|&(v, m, d)| (0..p.seeds).map(|s| one(v, m, d, s)).collect())
            .collect();
        let mut o = Out::default();
        for (&(v, m, d), r) in cases.iter().zip(results) {
            let per_seed = r?;
            let all: Vec<f64> = per_seed.iter().flatten().copied().collect();
            let (mean, sd) = mean_sd(&all);
            let rel: Vec<f64> = per_seed
                .iter()
                .map(|x| 100.0 * (mean_sd(x).0 / S0[d] - 1.0))
                .collect();
            let (rm, rsd) = mean_sd(&rel);
            let half = ci95_half(rsd, rel.len() as i64);
            let car = VehicleP { ms: m, ..p.vehicle }.vehicle()?;
            let bs = statistical_bandwidth(
                &Conditions {
                    vehicle: car,
                    suspension: designs[d],
                    speed: v / 3.6,
                },
                band,
            );
            let analytic = 1.0 / (bs * window_s).sqrt();
            let bias = 100.0 * (mean / S0[d] - 1.0);
            let spread = sd / mean;
            o.speed.push(v);
            o.mass.push(m);
            o.design.push(CLASS[d].to_string());
            o.s0.push(S0[d]);
            o.n_seeds.push(per_seed.len() as i64);
            o.n.push(all.len() as i64);
            o.mean.push(mean);
            o.bias.push(bias);
            o.lo.push(rm - half);
            o.hi.push(rm + half);
            o.spread.push(spread);
            o.analytic.push(analytic);
            o.ratio.push(spread / analytic);
            o.bs.push(bs);
            o.unbiased.push(bias.abs() < 5.0);
            o.agrees.push((spread / analytic - 1.0).abs() < 0.2);
        }
        Ok(Output::table(
            Table::builder()
                .with_f64("speed_kmh", o.speed)
                .with_f64("mass_kg", o.mass)
                .with_str("design", o.design)
                .with_f64("s0_m3", o.s0)
                .with_i64("n_seeds", o.n_seeds)
                .with_i64("n_estimates", o.n)
                .with_f64("mean_s0_m3", o.mean)
                .with_f64("bias_pct", o.bias)
                .with_f64("bias_ci95_low_pct", o.lo)
                .with_f64("bias_ci95_high_pct", o.hi)
                .with_f64("spread_rel", o.spread)
                .with_f64("spread_analytic", o.analytic)
                .with_f64("spread_ratio", o.ratio)
                .with_f64("bandwidth_hz", o.bs)
                .with_bool("unbiased", o.unbiased)
                .with_bool("spread_agrees", o.agrees)
                .build()?,
        ))
    }
}

/// Mean and sample standard deviation (NaN for fewer than two values).
fn mean_sd(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, v.sqrt())
}

#[derive(Default)]
struct Out {
    speed: Vec<f64>,
    mass: Vec<f64>,
    design: Vec<String>,
    s0: Vec<f64>,
    n_seeds: Vec<i64>,
    n: Vec<i64>,
    mean: Vec<f64>,
    bias: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    spread: Vec<f64>,
    analytic: Vec<f64>,
    ratio: Vec<f64>,
    bs: Vec<f64>,
    unbiased: Vec<bool>,
    agrees: Vec<bool>,
}
