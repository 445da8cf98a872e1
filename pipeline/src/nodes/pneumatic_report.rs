//! `pneumatic_report`: `pneumatic.md`, the pneumatic spring's tables as
//! Markdown — the pressure schedule, the flow-limited transitions against
//! their best-fit first-order lags, the deviation of every whole-course
//! Tables 4-x cell from the linear spring, the switch records beside the
//! damper's energy, and the volume sweep. It draws what exists (a targeted
//! experiment may keep only some of the three compute stages).

use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress, Side};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use std::fmt::Write;

/// The stage.
pub struct PneumaticReport;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Experiment name (the title).
    pub experiment: String,
}

/// The Tables 4-x metrics shown, with their headers.
const SHOWN: [(&str, &str); 5] = [
    ("sprung_accel_weighted_rms", "a_w"),
    ("sprung_accel_rms", "a RMS"),
    ("suspension_deflection_rms", "stroke RMS"),
    ("tire_deflection_rms", "tire defl. RMS"),
    ("dynamic_load_coefficient", "DLC"),
];

impl Stage for PneumaticReport {
    const NAME: &'static str = "pneumatic_report";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Presentation;
    const ABOUT: &'static str = "pneumatic.md: schedule, transitions, deviations from the linear spring, switch records, volume sweep";
    const COLUMNS: &'static [(&'static str, &'static str)] =
        &[("file", "file name"), ("what", "text"), ("bytes", "bytes")];
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let mut inputs = vec![];
        for s in [
            "pneumatic_schedule",
            "pneumatic_transitions",
            "pneumatic_deviation",
        ] {
            if let Some(i) = dag.find(s, "") {
                inputs.push((s.to_string(), i));
            }
        }
        if let Some(i) = dag.find("pneumatic_mass_table", "") {
            inputs.push(("pneumatic_mass_table".into(), i));
            for (name, _, _) in super::pneumatic_pareto::tables(exp) {
                let v = super::pneumatic_pareto::variant(&name);
                inputs.push((
                    crate::stage::tagged("designs", &name),
                    dag.get("selection", &v),
                ));
            }
        }
        if inputs.is_empty() {
            return Ok(());
        }
        let p = Params {
            experiment: exp.name.clone(),
        };
        dag.add::<PneumaticReport>("", &p, inputs)?;
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let mut md = format!("# The pneumatic spring — {}\n\n", p.experiment);
        if let Ok(t) = inputs.one("pneumatic_schedule") {
            schedule(&mut md, t)?;
        }
        if let Ok(t) = inputs.one("pneumatic_transitions") {
            transitions(&mut md, t)?;
        }
        if let Ok(t) = inputs.one("pneumatic_deviation") {
            deviation(&mut md, t)?;
        }
        if let Ok(t) = inputs.one("pneumatic_mass_table") {
            let designs = inputs.all("designs");
            super::pneumatic_mass_table::markdown(&mut md, t, &designs)?;
        }
        let table = Table::builder()
            .with_str("file", vec!["pneumatic.md".to_string()])
            .with_str("what", vec!["the pneumatic spring's tables".to_string()])
            .with_i64("bytes", vec![md.len() as i64])
            .build()?;
        Ok(Output::table(table).with("pneumatic.md", Side::Text(md)))
    }

    fn stable_name(_variant: &str) -> String {
        "pneumatic/index.parquet".into()
    }

    fn side_name(_variant: &str, side: &str) -> String {
        format!("pneumatic/{side}")
    }
}

fn opt(v: Option<f64>, digits: usize) -> String {
    match v {
        Some(x) if x.is_finite() => format!("{x:.digits$}"),
        _ => "—".into(),
    }
}

fn schedule(md: &mut String, t: &Table) -> Result<(), NodeError> {
    let (f, d, ks, m, ok) = (
        t.f64s("volume_factor")?,
        t.strs("design")?,
        t.f64s("ks_n_per_m")?,
        t.f64s("mass_kg")?,
        t.bools("feasible")?,
    );
    let (p1, p2, x, k, kfd) = (
        t.opt_f64s("p1_pa")?,
        t.opt_f64s("p2_pa")?,
        t.opt_f64s("ride_height_m")?,
        t.opt_f64s("stiffness_error_pct")?,
        t.opt_f64s("stiffness_fd_error_pct")?,
    );
    let (load, sd, reason) = (
        t.opt_f64s("load_estimate_kg")?,
        t.opt_f64s("load_estimate_sd_kg")?,
        t.strs("reason")?,
    );
    let (bf, bz, rf) = (
        t.f64s("body_frequency_hz")?,
        t.f64s("body_damping_ratio")?,
        t.bools("road_friendly")?,
    );
    let _ = writeln!(
        md,
        "## Pressure schedule\n\nChamber pressures (absolute) that hold each design at ride height with its stiffness; the stiffness of eq. (3) at the equilibrium and its central-difference check, as deviation from the design's `ks`; the sprung mass read back from the pressures at rest (± one standard deviation from the pressure sensors); the body mode of the design (damped frequency, damping ratio; EU 96/53/EC Annex II road-friendly: ≤ 2.0 Hz and ≥ 0.2, required at maximum load).\n\n| volumes × | design | ks [N/m] | mass [kg] | p1 [kPa] | p2 [kPa] | ride height [µm] | k eq. 3 [%] | k central diff. [%] | load estimate [kg] | body mode [Hz, ζ] | road-friendly | reachable |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for i in 0..t.num_rows() {
        let _ = writeln!(
            md,
            "| {} | {} | {:.0} | {} | {} | {} | {} | {} | {} | {} | {:.2} Hz, {:.3} | {} | {} |",
            f[i],
            d[i],
            ks[i],
            m[i],
            opt(p1[i].map(|v| v / 1e3), 1),
            opt(p2[i].map(|v| v / 1e3), 1),
            opt(x[i].map(|v| v * 1e6), 3),
            opt(k[i], 5),
            opt(kfd[i], 5),
            match (load[i], sd[i]) {
                (Some(l), Some(s)) => format!("{l:.1} ± {s:.1}"),
                _ => "—".into(),
            },
            bf[i],
            bz[i],
            if rf[i] { "yes" } else { "no" },
            if ok[i] {
                "yes".to_string()
            } else {
                format!("no: {}", reason[i])
            }
        );
    }
    md.push('\n');
    Ok(())
}

fn transitions(md: &mut String, t: &Table) -> Result<(), NodeError> {
    let (m, a, b, k0, k1) = (
        t.f64s("mass_kg")?,
        t.strs("from")?,
        t.strs("to")?,
        t.f64s("ks_from_n_per_m")?,
        t.f64s("ks_to_n_per_m")?,
    );
    let (t95, tau, ratio, res, ferr, lag, reason) = (
        t.opt_f64s("t95_s")?,
        t.opt_f64s("tau_fit_s")?,
        t.opt_f64s("t95_over_tau")?,
        t.opt_f64s("fit_rms_residual_pct")?,
        t.opt_f64s("force_error_max_n")?,
        t.opt_f64s("stiffness_lag_s")?,
        t.strs("reason")?,
    );
    let _ = writeln!(
        md,
        "## Transitions at the rate air can flow\n\nEach switch between two designs of the lookup table at the rig (spring held at ride height): time to settle within 5 % of the stiffness change, the best-fit first-order lag τ (a true first-order lag has t95 = 3.0 τ), its RMS residual as % of the change, the largest force departure from the load during the switch, and the experiment's `controller.stiffness_lag_s` for comparison.\n\n| mass [kg] | from → to | ks [N/m] | t95 [s] | τ fit [s] | t95/τ | fit residual [%] | max force error [N] | stiffness_lag_s [s] |\n|---|---|---|---|---|---|---|---|---|"
    );
    for i in 0..t.num_rows() {
        if !reason[i].is_empty() {
            let _ = writeln!(
                md,
                "| {} | {} → {} | {:.0} → {:.0} | unreachable: {} | | | | | |",
                m[i], a[i], b[i], k0[i], k1[i], reason[i]
            );
            continue;
        }
        let _ = writeln!(
            md,
            "| {} | {} → {} | {:.0} → {:.0} | {} | {} | {} | {} | {} | {} |",
            m[i],
            a[i],
            b[i],
            k0[i],
            k1[i],
            opt(t95[i], 3),
            opt(tau[i], 3),
            opt(ratio[i], 2),
            opt(res[i], 2),
            opt(ferr[i], 0),
            lag[i].map_or("none".to_string(), |x| format!("{x}"))
        );
    }
    md.push('\n');
    Ok(())
}

fn deviation(md: &mut String, t: &Table) -> Result<(), NodeError> {
    let (f, m, c, pt, su, me) = (
        t.f64s("volume_factor")?,
        t.f64s("mass_kg")?,
        t.strs("course")?,
        t.strs("part")?,
        t.strs("suspension")?,
        t.strs("metric")?,
    );
    let (l, q, d, lo, hi, e) = (
        t.f64s("linear_mean")?,
        t.f64s("pneumatic_mean")?,
        t.f64s("deviation_pct")?,
        t.f64s("deviation_ci95_low")?,
        t.f64s("deviation_ci95_high")?,
        t.opt_f64s("damper_energy_j")?,
    );
    let find = |fac: f64, mass: f64, course: &str, susp: &str, metric: &str| {
        (0..t.num_rows()).find(|&i| {
            f[i] == fac
                && m[i] == mass
                && c[i] == course
                && pt[i] == "whole"
                && su[i] == susp
                && me[i] == metric
        })
    };
    let cell = |i: Option<usize>| match i {
        Some(i) => format!("{:+.2} [{:+.2}, {:+.2}]", d[i], lo[i], hi[i]),
        None => "—".into(),
    };
    let mut factors: Vec<f64> = f.to_vec();
    factors.sort_by(f64::total_cmp);
    factors.dedup();
    let mut cases: Vec<(f64, String)> = (0..t.num_rows()).map(|i| (m[i], c[i].clone())).collect();
    cases.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    cases.dedup();
    let head: Vec<&str> = SHOWN.iter().map(|s| s.1).collect();
    let _ = writeln!(
        md,
        "## Deviation from the linear spring (Tables 4-x, whole course)\n\nMean over the road seeds of the paired `100 (pneumatic − linear)/linear` [%] with its 95 % interval; the linear numbers are the `evaluate` stage's. Dead volumes × 1. (Every part and metric: `pneumatic_deviation.parquet`.)\n\n| mass [kg] | course | suspension | {} |\n|---|---|---|{}",
        head.join(" | "),
        "---|".repeat(SHOWN.len())
    );
    for (mass, course) in &cases {
        for susp in ["passive", "semi_active"] {
            let cells: Vec<String> = SHOWN
                .iter()
                .map(|(metric, _)| cell(find(1.0, *mass, course, susp, metric)))
                .collect();
            let _ = writeln!(md, "| {mass} | {course} | {susp} | {} |", cells.join(" | "));
        }
    }
    let _ = writeln!(
        md,
        "\n## Switch records (semi-active, whole course, dead volumes × 1)\n\nSums over the run of the spring-force step (absolute, `abs ΔF`) and the stored-energy step `ΔE` of each switch (pneumatic: polytropic `p·dV` potential; linear: `½ Δk z²` at the same instants), means over seeds, beside the energy the damper dissipated. A comparison, not a balance: the polytropic air exchanges heat and the valves move air.\n\n| mass [kg] | course | switches | Σ abs ΔF pneumatic [N] | Σ abs ΔF linear [N] | ΣΔE pneumatic [J] | ΣΔE linear [J] | Σ abs ΔE pneumatic [J] | damper energy [J] |\n|---|---|---|---|---|---|---|---|---|"
    );
    for (mass, course) in &cases {
        let g = |metric: &str| find(1.0, *mass, course, "semi_active", metric);
        let (Some(n), Some(fs), Some(es), Some(ea)) = (
            g("switch_count"),
            g("switch_force_step_abs_sum_n"),
            g("switch_energy_step_sum_j"),
            g("switch_energy_step_abs_sum_j"),
        ) else {
            continue;
        };
        let _ = writeln!(
            md,
            "| {mass} | {course} | {:.1} | {:.0} | {:.0} | {:.2} | {:.2} | {:.2} | {} |",
            q[n],
            q[fs],
            l[fs],
            q[es],
            l[es],
            q[ea],
            opt(e[fs], 0)
        );
    }
    if factors.len() > 1 {
        let _ = writeln!(
            md,
            "\n## Volume sweep\n\nThe same deviations [%] with both dead volumes scaled (whole course, semi-active; — where the spring cannot reach a selected design at that mass: see the schedule).\n\n| volumes × | mass [kg] | course | {} |\n|---|---|---|{}",
            head.join(" | "),
            "---|".repeat(SHOWN.len())
        );
        for fac in &factors {
            for (mass, course) in &cases {
                let cells: Vec<String> = SHOWN
                    .iter()
                    .map(|(metric, _)| cell(find(*fac, *mass, course, "semi_active", metric)))
                    .collect();
                let _ = writeln!(md, "| {fac} | {mass} | {course} | {} |", cells.join(" | "));
            }
        }
    }
    md.push('\n');
    Ok(())
}
