//! `pneumatic_transitions`: how long the valves take to move the spring
//! from each design of the lookup table to each other, and the first-order
//! lag that best fits it, beside the experiment's `stiffness_lag_s`. One
//! node, `pneumatic_transitions.parquet`, one row per (mass, from, to).
//!
//! Each transition is `stages::pneumatic::rig_transition`: the spring held
//! at ride height, both chambers' supply and exhaust valves driven toward
//! the target design's schedule (ISO 6358 flow, RK4 at
//! `pneumatic.transition_dt_s` for `pneumatic.transition_duration_s`).
//! `t95_s` is the time after which the ride-height stiffness stays within
//! 5 % of the change from its target (`Transition::settling_time`);
//! `tau_fit_s` the least-squares first-order lag over `t <= 2 t95`
//! (`Transition::first_order_fit`) with its RMS residual, also as % of the
//! stiffness change; a true first-order lag would have `t95 = 3.0 τ`.
//! `force_error_max_n` is the largest departure of the ride-height force
//! from the static load during the transition (what would move the body).

use super::common::DesignP;
use super::pneumatic_schedule::{named_designs, scaled};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::pneumatic::{G, PneumaticError, SpringParams, Valves, rig_transition};

/// The stage.
pub struct PneumaticTransitions;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// The spring (dead volumes × 1).
    pub spring: SpringParams,
    /// The valves.
    pub valves: Valves,
    /// Sprung masses \[kg\].
    pub masses: Vec<f64>,
    /// The passive design (not switched to; carried for the design names).
    pub passive: DesignP,
    /// The experiment's first-order stiffness lag \[s\], if any.
    pub stiffness_lag_s: Option<f64>,
    /// Sample period \[s\].
    pub dt_s: f64,
    /// Record length \[s\].
    pub duration_s: f64,
}

/// Output columns and units.
pub const COLUMNS: [(&str, &str); 14] = [
    ("mass_kg", "kg"),
    ("from", "class D, C, B, A"),
    ("to", "class D, C, B, A"),
    ("ks_from_n_per_m", "N/m"),
    ("ks_to_n_per_m", "N/m"),
    ("t95_s", "s (null: not settled within the record)"),
    ("tau_fit_s", "s"),
    ("t95_over_tau", "dimensionless (3.0 for a first-order lag)"),
    ("fit_rms_residual_n_per_m", "N/m"),
    ("fit_rms_residual_pct", "% of |ks_to - ks_from|"),
    ("force_error_max_n", "N"),
    (
        "stiffness_lag_s",
        "s (the experiment's first-order lag; null: none)",
    ),
    ("reason", "text (empty when both designs are reachable)"),
    ("model", "iso6358_valves"),
];

impl Stage for PneumaticTransitions {
    const NAME: &'static str = "pneumatic_transitions";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str =
        "flow-limited transition between every pair of designs and its best-fit first-order lag";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let Some(pn) = &exp.pneumatic else {
            return Ok(());
        };
        let v = &exp.vehicle;
        let p = Params {
            spring: pn.params(1.0),
            valves: pn
                .valves()
                .map_err(|e| FieldError::new("pneumatic.valve_band", e))?,
            masses: exp.sweep.mass_kg.clone(),
            passive: DesignP {
                ks: v.passive_ks_n_per_m,
                cs: v.passive_cs_ns_per_m,
            },
            stiffness_lag_s: exp.controller.stiffness_lag_s,
            dt_s: pn.transition_dt_s,
            duration_s: pn.transition_duration_s,
        };
        let sel = dag.get("selection", "");
        dag.add::<PneumaticTransitions>("", &p, vec![("selection".into(), sel)])?;
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let designs = named_designs(&p.passive, inputs.one("selection")?)?;
        let spring = scaled(&p.spring, 1.0)?;
        let table: Vec<_> = designs.into_iter().skip(1).collect();
        let mut r = Rows::default();
        for &m in &p.masses {
            for a in &table {
                for b in &table {
                    if a.0 == b.0 || a.1 == b.1 {
                        continue;
                    }
                    r.mass.push(m);
                    r.from.push(a.0.clone());
                    r.to.push(b.0.clone());
                    r.k0.push(a.1);
                    r.k1.push(b.1);
                    match rig_transition(&spring, &p.valves, m, a.1, b.1, p.dt_s, p.duration_s) {
                        Ok(t) => {
                            let fit = t.first_order_fit();
                            let t95 = t.settling_time(0.95);
                            let w = m * G;
                            let ferr = t.force.iter().map(|f| (f - w).abs()).fold(0.0, f64::max);
                            r.t95.push(t95);
                            r.tau.push(Some(fit.tau));
                            r.ratio.push(t95.map(|x| x / fit.tau));
                            r.res.push(Some(fit.rms_residual));
                            r.res_pct
                                .push(Some(100.0 * fit.rms_residual / (b.1 - a.1).abs()));
                            r.ferr.push(Some(ferr));
                            r.reason.push(String::new());
                        }
                        Err(PneumaticError::Infeasible(e)) => {
                            for v in [
                                &mut r.t95,
                                &mut r.tau,
                                &mut r.ratio,
                                &mut r.res,
                                &mut r.res_pct,
                                &mut r.ferr,
                            ] {
                                v.push(None);
                            }
                            r.reason.push(e.to_string());
                        }
                        Err(PneumaticError::Model(e)) => return Err(e.into()),
                    }
                }
            }
        }
        let n = r.mass.len();
        Ok(Output::table(
            Table::builder()
                .with_f64("mass_kg", r.mass)
                .with_str("from", r.from)
                .with_str("to", r.to)
                .with_f64("ks_from_n_per_m", r.k0)
                .with_f64("ks_to_n_per_m", r.k1)
                .with_opt_f64("t95_s", r.t95)
                .with_opt_f64("tau_fit_s", r.tau)
                .with_opt_f64("t95_over_tau", r.ratio)
                .with_opt_f64("fit_rms_residual_n_per_m", r.res)
                .with_opt_f64("fit_rms_residual_pct", r.res_pct)
                .with_opt_f64("force_error_max_n", r.ferr)
                .with_opt_f64("stiffness_lag_s", vec![p.stiffness_lag_s; n])
                .with_str("reason", r.reason)
                .with_str("model", vec!["iso6358_valves".to_string(); n])
                .build()?,
        ))
    }
}

#[derive(Default)]
struct Rows {
    mass: Vec<f64>,
    from: Vec<String>,
    to: Vec<String>,
    k0: Vec<f64>,
    k1: Vec<f64>,
    t95: Vec<Option<f64>>,
    tau: Vec<Option<f64>>,
    ratio: Vec<Option<f64>>,
    res: Vec<Option<f64>>,
    res_pct: Vec<Option<f64>>,
    ferr: Vec<Option<f64>>,
    reason: Vec<String>,
}
