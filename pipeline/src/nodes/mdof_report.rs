//! `mdof_report`: the half/full-car design comparison as Markdown
//! (`<model>.md` beside the experiment's other outputs): the normalisation
//! bounds with their sample size, each archive's hypervolume with its Monte
//! Carlo error, and NSGA-II minus Sobol' per seed and over the seeds with
//! its 95 % interval and the reference point. Every number is read from
//! the `mdof_bounds` and `mdof_quality` tables of the run.

use super::mdof_bounds::MdofBounds;
use super::mdof_quality::MdofQuality;
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress, Side};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use std::fmt::Write;

/// The stage.
pub struct MdofReport;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// `half_car` or `full_car`.
    pub model: String,
}

/// Output columns and units.
pub const COLUMNS: [(&str, &str); 2] = [("file", "side output"), ("what", "its content")];

/// The Markdown of one model (module doc).
pub fn markdown(model: &str, bounds: &Table, quality: &Table) -> Result<String, NodeError> {
    let mut s = String::new();
    let _ = writeln!(s, "# Design search on the {}\n", model.replace('_', " "));
    let (obj, lo, hi, unit) = (
        bounds.strs("objective")?,
        bounds.f64s("min")?,
        bounds.f64s("max")?,
        bounds.strs("unit")?,
    );
    let samples = bounds.i64s("samples")?.first().copied().unwrap_or(0);
    let corners = bounds.i64s("corners")?.first().copied().unwrap_or(0);
    let _ = writeln!(
        s,
        "Normalisation bounds: {samples} scrambled Sobol' designs and the box's {corners} corners.\n"
    );
    let _ = writeln!(s, "| objective | min | max | unit |\n|---|---|---|---|");
    for i in 0..obj.len() {
        let _ = writeln!(
            s,
            "| {} | {:.6e} | {:.6e} | {} |",
            obj[i], lo[i], hi[i], unit[i]
        );
    }
    let (method, seed, metric, value, se, ci) = (
        quality.strs("method")?,
        quality.i64s("seed")?,
        quality.strs("metric")?,
        quality.f64s("value")?,
        quality.f64s("mc_std_error")?,
        quality.f64s("ci95_half")?,
    );
    let setting = |name: &str| {
        (0..method.len())
            .find(|&i| method[i] == "settings" && metric[i] == name)
            .map_or(f64::NAN, |i| value[i])
    };
    let _ = writeln!(
        s,
        "\nHypervolume in the normalised objectives, box [0, {r}]^m (reference point {r} in every objective), {n} Monte Carlo samples shared by every archive; ± is the Monte Carlo standard error.\n",
        r = setting("reference_point"),
        n = setting("hv_samples")
    );
    let _ = writeln!(
        s,
        "| method | seed | archive size | evaluations | hypervolume | MC s.e. |\n|---|---|---|---|---|---|"
    );
    let find = |m: &str, sd: i64, name: &str| {
        (0..method.len()).find(|&i| method[i] == m && seed[i] == sd && metric[i] == name)
    };
    for i in 0..method.len() {
        if metric[i] != "hypervolume" || seed[i] < 0 {
            continue;
        }
        let size = find(&method[i], seed[i], "archive_size").map_or(f64::NAN, |j| value[j]);
        let ev = find(&method[i], seed[i], "evaluations").map_or(f64::NAN, |j| value[j]);
        let _ = writeln!(
            s,
            "| {} | {} | {size:.0} | {ev:.0} | {:.5} | {:.5} |",
            method[i], seed[i], value[i], se[i]
        );
    }
    let _ = writeln!(
        s,
        "\n| quantity | seeds | mean | 95 % half-width over seeds | MC s.e. of the mean (bound) |\n|---|---|---|---|---|"
    );
    let seeds = setting("seeds");
    for i in 0..method.len() {
        if seed[i] >= 0 || method[i] == "settings" {
            continue;
        }
        let what = if method[i] == "nsga2-sobol" {
            "HV(NSGA-II) − HV(Sobol'), paired by seed".to_string()
        } else {
            format!("HV({})", method[i])
        };
        let _ = writeln!(
            s,
            "| {what} | {seeds:.0} | {:.5} | {} | {:.5} |",
            value[i],
            if ci[i].is_nan() {
                "— (one seed)".to_string()
            } else {
                format!("{:.5}", ci[i])
            },
            se[i]
        );
    }
    Ok(s)
}

impl Stage for MdofReport {
    const NAME: &'static str = "mdof_report";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Presentation;
    const ABOUT: &'static str = "half/full-car design comparison as Markdown";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let Some(vm) = &exp.vehicle_model else {
            return Ok(());
        };
        let model = vm.kind.name();
        let (Some(b), Some(q)) = (
            dag.find(MdofBounds::NAME, model),
            dag.find(MdofQuality::NAME, model),
        ) else {
            return Ok(());
        };
        let p = Params {
            model: model.to_string(),
        };
        dag.add::<MdofReport>(model, &p, vec![("bounds".into(), b), ("quality".into(), q)])?;
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let md = markdown(&p.model, inputs.one("bounds")?, inputs.one("quality")?)?;
        let name = format!("{}.md", p.model);
        Ok(Output {
            table: Table::builder()
                .with_str("file", vec![name.clone()])
                .with_str(
                    "what",
                    vec!["design search: bounds, hypervolume, NSGA-II against Sobol'".to_string()],
                )
                .build()?,
            sides: vec![(name, Side::Text(md))],
        })
    }

    fn side_name(_variant: &str, side: &str) -> String {
        side.to_string()
    }
}
