//! `mdof_quality`: how good each search's archive is, and NSGA-II against
//! its quasi-random twin.
//!
//! Every archive of the model's `mdof_search` nodes is normalised by the
//! `mdof_bounds` table, `n_j = (f_j − min_j)/(max_j − min_j)`, and its
//! hypervolume is estimated by Monte Carlo in the box `[0, r]^m` with the
//! reference point `r` (`vehicle_model.quality.reference` in every
//! normalised objective; points outside the box add nothing, points below
//! 0 count as if on its face) from `hv_samples` uniform samples shared by
//! every archive (common random numbers, `stages::pareto::HvMonteCarlo`):
//! `HV = V p̂` with Monte Carlo standard error `V √(p̂(1 − p̂)/N)`.
//!
//! **GA against Sobol'.** For each seed run by both methods, the paired
//! difference `D_s = HV(nsga2, s) − HV(sobol, s)` with its
//! common-random-numbers standard error. Over the `S` seeds: the mean
//! difference with the Student-t 95 % half-width `t_{0.975,S−1} sd/√S`
//! (the seed-to-seed spread already contains the Monte Carlo noise), and
//! a bound on the Monte Carlo standard error of that mean, `Σ se_s / S`
//! (every archive shares the samples, so their errors are correlated and
//! `√(Σ se_s²)/S` would understate it; the standard deviation of a sum is
//! at most the sum of the standard deviations). The same
//! for each method's mean hypervolume. The reference point, the sample
//! counts and the number of seeds are rows of the table (`method =
//! settings`), so the statement of the comparison travels with it.

use super::mdof_bounds::{MdofBounds, bounds_from};
use super::mdof_search::{MdofSearch, archive_objectives, variant};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::experiment::vehicle_model::SearchMethod;
use crate::montecarlo::ci95_half;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress, tagged};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::pareto::HvMonteCarlo;

/// The stage.
pub struct MdofQuality;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// `half_car` or `full_car`.
    pub model: String,
    /// The archives, as `(method, seed)`, in input order.
    pub archives: Vec<(SearchMethod, u64)>,
    /// Reference point, each normalised objective.
    pub reference: f64,
    /// Monte Carlo samples.
    pub hv_samples: usize,
    /// Their seed.
    pub hv_seed: u64,
}

/// Output columns and units.
pub const COLUMNS: [(&str, &str); 8] = [
    ("model", "half_car or full_car"),
    (
        "method",
        "nsga2, sobol, nsga2-sobol (paired difference) or settings",
    ),
    (
        "seed",
        "search seed; -1 for the mean over seeds and for settings",
    ),
    (
        "metric",
        "hypervolume, hv_difference, archive_size, evaluations, or a setting",
    ),
    ("value", "see unit (a mean over seeds where seed = -1)"),
    (
        "mc_std_error",
        "Monte Carlo standard error of value (seed = -1: an upper bound; NaN where none)",
    ),
    (
        "ci95_half",
        "Student-t 95 % half-width over seeds (seed = -1 rows; NaN otherwise)",
    ),
    ("unit", "unit of value"),
];

#[derive(Default)]
struct Rows {
    method: Vec<String>,
    seed: Vec<i64>,
    metric: Vec<String>,
    value: Vec<f64>,
    se: Vec<f64>,
    ci: Vec<f64>,
    unit: Vec<String>,
}

impl Rows {
    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        method: &str,
        seed: i64,
        metric: &str,
        value: f64,
        se: f64,
        ci: f64,
        unit: &str,
    ) {
        self.method.push(method.into());
        self.seed.push(seed);
        self.metric.push(metric.into());
        self.value.push(value);
        self.se.push(se);
        self.ci.push(ci);
        self.unit.push(unit.into());
    }
}

/// Mean, sample standard deviation and count.
fn mean_sd(x: &[f64]) -> (f64, f64, i64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let var = if x.len() > 1 {
        x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0)
    } else {
        f64::NAN
    };
    (m, var.sqrt(), x.len() as i64)
}

impl Stage for MdofQuality {
    const NAME: &'static str = "mdof_quality";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str = "half/full-car archives: hypervolume with Monte Carlo error, NSGA-II minus Sobol' over seeds";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let Some(vm) = &exp.vehicle_model else {
            return Ok(());
        };
        let model = vm.kind.name();
        let mut inputs = vec![("bounds".to_string(), dag.get(MdofBounds::NAME, model))];
        let mut archives = vec![];
        for &method in &vm.search.methods {
            for seed in vm.search.seeds.values() {
                let v = variant(model, method, seed);
                inputs.push((tagged("archive", &v), dag.get(MdofSearch::NAME, &v)));
                archives.push((method, seed));
            }
        }
        let p = Params {
            model: model.to_string(),
            archives,
            reference: vm.quality.reference,
            hv_samples: vm.quality.hv_samples,
            hv_seed: vm.quality.hv_seed,
        };
        dag.add::<MdofQuality>(model, &p, inputs)?;
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, progress: Progress) -> Result<Output, NodeError> {
        let bounds = inputs.one("bounds")?;
        let (lo, hi) = bounds_from(bounds)?;
        let samples_bounds = bounds.i64s("samples")?.first().copied().unwrap_or(0);
        let corners = bounds.i64s("corners")?.first().copied().unwrap_or(0);
        let m = lo.len();
        let norm = |f: &[f64]| -> Vec<f64> {
            f.iter()
                .zip(lo.iter().zip(&hi))
                .map(|(&v, (&a, &b))| if b > a { (v - a) / (b - a) } else { 0.0 })
                .collect()
        };
        let mut sets: Vec<Vec<Vec<f64>>> = vec![];
        let mut meta: Vec<(i64, f64)> = vec![];
        for &(method, seed) in &p.archives {
            let t = inputs.tagged("archive", &variant(&p.model, method, seed))?;
            let fs = archive_objectives(t)?;
            let (names, vals) = (t.strs("name")?, t.f64s("value")?);
            let evals = names
                .iter()
                .zip(vals)
                .find(|(n, _)| n.as_str() == "evaluations")
                .map_or(f64::NAN, |(_, v)| *v);
            meta.push((fs.len() as i64, evals));
            sets.push(fs.iter().map(|f| norm(f)).collect());
        }
        progress(0.2, "hypervolume");
        let r = vec![p.reference; m];
        let refs: Vec<&[Vec<f64>]> = sets.iter().map(Vec::as_slice).collect();
        let hv = HvMonteCarlo::new(&refs, &r, &vec![0.0; m], p.hv_samples, p.hv_seed);
        let nan = f64::NAN;
        let mut rows = Rows::default();
        let mut by_method: std::collections::BTreeMap<&str, (Vec<f64>, Vec<f64>)> =
            Default::default();
        for (i, &(method, seed)) in p.archives.iter().enumerate() {
            let e = hv.estimate(i);
            let s = seed as i64;
            rows.push(
                method.name(),
                s,
                "hypervolume",
                e.value,
                e.std_error,
                nan,
                "normalised",
            );
            rows.push(
                method.name(),
                s,
                "archive_size",
                meta[i].0 as f64,
                nan,
                nan,
                "count",
            );
            rows.push(
                method.name(),
                s,
                "evaluations",
                meta[i].1,
                nan,
                nan,
                "count",
            );
            let entry = by_method.entry(method.name()).or_default();
            entry.0.push(e.value);
            entry.1.push(e.std_error);
        }
        for (method, (v, se)) in &by_method {
            let (mean, sd, n) = mean_sd(v);
            let mc = se.iter().sum::<f64>() / n as f64;
            rows.push(
                method,
                -1,
                "hypervolume",
                mean,
                mc,
                ci95_half(sd, n),
                "normalised",
            );
        }
        let (mut d, mut dse) = (vec![], vec![]);
        for (i, &(method, seed)) in p.archives.iter().enumerate() {
            if method != SearchMethod::Nsga2 {
                continue;
            }
            let Some(j) = p
                .archives
                .iter()
                .position(|&(m2, s2)| m2 == SearchMethod::Sobol && s2 == seed)
            else {
                continue;
            };
            let e = hv.diff(i, j);
            rows.push(
                "nsga2-sobol",
                seed as i64,
                "hv_difference",
                e.value,
                e.std_error,
                nan,
                "normalised",
            );
            d.push(e.value);
            dse.push(e.std_error);
        }
        if !d.is_empty() {
            let (mean, sd, n) = mean_sd(&d);
            let mc = dse.iter().sum::<f64>() / n as f64;
            rows.push(
                "nsga2-sobol",
                -1,
                "hv_difference",
                mean,
                mc,
                ci95_half(sd, n),
                "normalised",
            );
        }
        let seeds = by_method.values().map(|v| v.0.len()).max().unwrap_or(0);
        for (metric, value, unit) in [
            (
                "reference_point",
                p.reference,
                "normalised, every objective",
            ),
            ("hv_samples", p.hv_samples as f64, "count"),
            ("hv_box_volume", hv.box_volume(), "normalised"),
            ("bounds_samples", samples_bounds as f64, "count"),
            ("bounds_corners", corners as f64, "count"),
            ("seeds", seeds as f64, "count"),
        ] {
            rows.push("settings", -1, metric, value, nan, nan, unit);
        }
        let n = rows.value.len();
        Ok(Output::table(
            Table::builder()
                .with_str("model", vec![p.model.clone(); n])
                .with_str("method", rows.method)
                .with_i64("seed", rows.seed)
                .with_str("metric", rows.metric)
                .with_f64("value", rows.value)
                .with_f64("mc_std_error", rows.se)
                .with_f64("ci95_half", rows.ci)
                .with_str("unit", rows.unit)
                .build()?,
        ))
    }
}
