//! `pneumatic_schedule`: the chamber pressures that realise every design
//! of the lookup table (the `selection` node's mass-invariant designs,
//! Table 3-6) and the passive design on the dual-chamber pneumatic spring,
//! at every sprung mass of the sweep and every volume factor. One node,
//! `pneumatic_schedule.parquet`, one row per (volume factor, design, mass).
//!
//! Per row, with the spring of `stages::pneumatic::spring`:
//! * `p1_pa`, `p2_pa`: the schedule (`DualChamberSpring::schedule`: the two
//!   linear equations of force balance and small-signal stiffness at ride
//!   height);
//! * `ride_height_m`: the deflection at which that charge carries the mass,
//!   found by Newton's method on `F(x) = ms g` (0 by construction: this
//!   checks the schedule's force balance independently);
//! * `stiffness_n_per_m`: eq. (3), `n p1 A1²/V1 + n p2 A2²/V2`, there;
//!   `stiffness_fd_n_per_m`: the central difference `-(F(x+h) - F(x-h))/(2h)`
//!   with `h = 0.1 mm` (truncation `h² |F'''|/6`, below 1e-6 relative here),
//!   and both as % deviation from the design's `ks`;
//! * `load_estimate_kg`: the sprung mass read back from the pressures at
//!   rest, `(p1 A1 - p2 A2 - pa Ar)/g`, and `load_estimate_sd_kg`, its
//!   standard deviation for independent sensor errors of
//!   `pneumatic.pressure_sensor_sd_pa` on `p1`, `p2` and `pa`;
//! * `body_frequency_hz`, `body_damping_ratio`, `road_friendly`: the body
//!   mode of the linear quarter car with that design from its 2-DOF
//!   eigenvalues (`stages::pneumatic::heavy::body_mode`) and the EU
//!   Directive 96/53/EC Annex II check (damped body frequency <= 2.0 Hz,
//!   damping ratio >= 0.2; the directive asks it at maximum load);
//! * `feasible`, `reason`: a design out of reach (a pressure below the
//!   ambient or above the supply) is a row with `feasible = false`, the
//!   pressure it would need and the stiffness range reachable at that mass
//!   — never clipped.

use super::common::{DesignP, designs_from};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::pneumatic::{
    DualChamberSpring, PneumaticError, SpringParams, body_mode, road_friendly,
};
use stages::vehicle::{QuarterCar, Suspension, Vehicle};

/// The stage.
pub struct PneumaticSchedule;

/// Finite-difference step of the stiffness check \[m\].
pub const FD_STEP_M: f64 = 1e-4;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// The spring (dead volumes × 1).
    pub spring: SpringParams,
    /// Volume factors, 1 first.
    pub volume_factors: Vec<f64>,
    /// Sprung masses \[kg\].
    pub masses: Vec<f64>,
    /// The passive design.
    pub passive: DesignP,
    /// Pressure sensor standard deviation \[Pa\].
    pub sensor_sd_pa: f64,
    /// Unsprung mass \[kg\] and tire stiffness \[N/m\] (for the body mode).
    pub unsprung_tire: [f64; 2],
}

/// Output columns and units.
pub const COLUMNS: [(&str, &str); 22] = [
    ("volume_factor", "dead volumes × factor"),
    ("design", "passive or class D, C, B, A"),
    ("ks_n_per_m", "N/m"),
    ("cs_ns_per_m", "N·s/m"),
    ("mass_kg", "kg"),
    ("feasible", "bool"),
    ("p1_pa", "Pa (absolute, bore side)"),
    ("p2_pa", "Pa (absolute, rod side)"),
    (
        "ride_height_m",
        "m (equilibrium deflection from mid-stroke)",
    ),
    ("stiffness_n_per_m", "N/m (eq. 3 at equilibrium)"),
    ("stiffness_fd_n_per_m", "N/m (central difference)"),
    ("stiffness_error_pct", "% of ks"),
    ("stiffness_fd_error_pct", "% of ks"),
    ("load_estimate_kg", "kg"),
    ("load_estimate_sd_kg", "kg"),
    ("reachable_min_n_per_m", "N/m"),
    ("reachable_max_n_per_m", "N/m"),
    (
        "body_frequency_hz",
        "Hz (damped body mode, 2-DOF eigenvalues)",
    ),
    ("body_damping_ratio", "dimensionless"),
    (
        "road_friendly",
        "bool (EU 96/53/EC Annex II: <= 2.0 Hz and >= 0.2)",
    ),
    ("reason", "text (empty when feasible)"),
    ("model", "dual_chamber_polytropic"),
];

/// The designs a pneumatic study switches between: the passive one, then
/// the lookup table's `[D, C, B, A]`, with their names.
pub fn named_designs(
    passive: &DesignP,
    selection: &Table,
) -> Result<Vec<(String, f64, f64)>, NodeError> {
    let mut out = vec![("passive".to_string(), passive.ks, passive.cs)];
    for (name, d) in ["D", "C", "B", "A"].iter().zip(designs_from(selection)?) {
        out.push((name.to_string(), d.ks(), d.cs()));
    }
    Ok(out)
}

/// A pneumatic error as a node error.
pub fn node_error(e: PneumaticError) -> NodeError {
    match e {
        PneumaticError::Model(m) => NodeError::Model(m),
        other => NodeError::Other(other.to_string()),
    }
}

/// The spring of `p` with both dead volumes × `factor`.
pub fn scaled(p: &SpringParams, factor: f64) -> Result<DualChamberSpring, NodeError> {
    Ok(DualChamberSpring::new(SpringParams {
        v1_dead: p.v1_dead * factor,
        v2_dead: p.v2_dead * factor,
        ..*p
    })?)
}

impl Stage for PneumaticSchedule {
    const NAME: &'static str = "pneumatic_schedule";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str = "chamber pressures, ride height and stiffness check of every design at every mass on the pneumatic spring";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let Some(pn) = &exp.pneumatic else {
            return Ok(());
        };
        let v = &exp.vehicle;
        let p = Params {
            spring: pn.params(1.0),
            volume_factors: pn.factors(),
            masses: exp.sweep.mass_kg.clone(),
            passive: DesignP {
                ks: v.passive_ks_n_per_m,
                cs: v.passive_cs_ns_per_m,
            },
            sensor_sd_pa: pn.pressure_sensor_sd_pa,
            unsprung_tire: [v.unsprung_mass_kg, v.tire_stiffness_n_per_m],
        };
        let sel = dag.get("selection", "");
        dag.add::<PneumaticSchedule>("", &p, vec![("selection".into(), sel)])?;
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let designs = named_designs(&p.passive, inputs.one("selection")?)?;
        let mut r = Rows::default();
        for &f in &p.volume_factors {
            let spring = scaled(&p.spring, f)?;
            for (name, ks, cs) in &designs {
                for &m in &p.masses {
                    r.row(&spring, f, name, *ks, *cs, m, p.sensor_sd_pa)?;
                    let car = QuarterCar::new(
                        Vehicle::new(m, p.unsprung_tire[0], p.unsprung_tire[1])?,
                        Suspension::new(*ks, *cs)?,
                    );
                    let mode = body_mode(&car);
                    r.freq.push(mode.damped_hz);
                    r.zeta.push(mode.damping_ratio);
                    r.friendly.push(road_friendly(&mode).passes());
                }
            }
        }
        let n = r.design.len();
        Ok(Output::table(
            Table::builder()
                .with_f64("volume_factor", r.factor)
                .with_str("design", r.design)
                .with_f64("ks_n_per_m", r.ks)
                .with_f64("cs_ns_per_m", r.cs)
                .with_f64("mass_kg", r.mass)
                .with_bool("feasible", r.feasible)
                .with_opt_f64("p1_pa", r.p1)
                .with_opt_f64("p2_pa", r.p2)
                .with_opt_f64("ride_height_m", r.ride)
                .with_opt_f64("stiffness_n_per_m", r.k)
                .with_opt_f64("stiffness_fd_n_per_m", r.kfd)
                .with_opt_f64("stiffness_error_pct", r.kerr)
                .with_opt_f64("stiffness_fd_error_pct", r.kfderr)
                .with_opt_f64("load_estimate_kg", r.load)
                .with_opt_f64("load_estimate_sd_kg", r.load_sd)
                .with_opt_f64("reachable_min_n_per_m", r.lo)
                .with_opt_f64("reachable_max_n_per_m", r.hi)
                .with_f64("body_frequency_hz", r.freq)
                .with_f64("body_damping_ratio", r.zeta)
                .with_bool("road_friendly", r.friendly)
                .with_str("reason", r.reason)
                .with_str("model", vec!["dual_chamber_polytropic".to_string(); n])
                .build()?,
        ))
    }
}

#[derive(Default)]
struct Rows {
    factor: Vec<f64>,
    design: Vec<String>,
    ks: Vec<f64>,
    cs: Vec<f64>,
    mass: Vec<f64>,
    feasible: Vec<bool>,
    p1: Vec<Option<f64>>,
    p2: Vec<Option<f64>>,
    ride: Vec<Option<f64>>,
    k: Vec<Option<f64>>,
    kfd: Vec<Option<f64>>,
    kerr: Vec<Option<f64>>,
    kfderr: Vec<Option<f64>>,
    load: Vec<Option<f64>>,
    load_sd: Vec<Option<f64>>,
    lo: Vec<Option<f64>>,
    hi: Vec<Option<f64>>,
    freq: Vec<f64>,
    zeta: Vec<f64>,
    friendly: Vec<bool>,
    reason: Vec<String>,
}

impl Rows {
    #[allow(clippy::too_many_arguments)]
    fn row(
        &mut self,
        spring: &DualChamberSpring,
        f: f64,
        name: &str,
        ks: f64,
        cs: f64,
        m: f64,
        sd: f64,
    ) -> Result<(), NodeError> {
        self.factor.push(f);
        self.design.push(name.to_string());
        self.ks.push(ks);
        self.cs.push(cs);
        self.mass.push(m);
        let range = spring.stiffness_range(m);
        self.lo.push(range.map(|r| r.0));
        self.hi.push(range.map(|r| r.1));
        let fill_none = |s: &mut Self| {
            for v in [
                &mut s.p1,
                &mut s.p2,
                &mut s.ride,
                &mut s.k,
                &mut s.kfd,
                &mut s.kerr,
                &mut s.kfderr,
                &mut s.load,
                &mut s.load_sd,
            ] {
                v.push(None);
            }
        };
        match spring.schedule(ks, m) {
            Ok(s) => {
                let c = s.charge();
                let Some(x) = spring.equilibrium_deflection(&c, m) else {
                    self.feasible.push(false);
                    fill_none(self);
                    self.reason
                        .push("no equilibrium deflection found for the scheduled charge".into());
                    return Ok(());
                };
                let (p1, p2) = spring.pressures(&c, x);
                let k = spring.stiffness(x, p1, p2);
                let kfd = spring.central_difference_stiffness(&c, x, FD_STEP_M);
                self.feasible.push(true);
                self.p1.push(Some(s.p1));
                self.p2.push(Some(s.p2));
                self.ride.push(Some(x));
                self.k.push(Some(k));
                self.kfd.push(Some(kfd));
                self.kerr.push(Some(100.0 * (k - ks) / ks));
                self.kfderr.push(Some(100.0 * (kfd - ks) / ks));
                self.load.push(Some(spring.load_estimate(p1, p2)));
                self.load_sd.push(Some(spring.load_estimate_sd(sd, sd, sd)));
                self.reason.push(String::new());
            }
            Err(PneumaticError::Infeasible(e)) => {
                self.feasible.push(false);
                fill_none(self);
                self.reason.push(e.to_string());
            }
            Err(e) => return Err(node_error(e)),
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every feasible design of the documented spring at the thesis' masses
    /// is held at ride height with the asked stiffness (eq. 3 and the
    /// central difference within 0.5 %, found: below 1e-4 %), the load is
    /// read back from the pressures within 1e-9 relative; a soft design
    /// out of reach is a row with its reason.
    #[test]
    fn schedule_rows_check_themselves() {
        let spring = DualChamberSpring::passenger_car();
        let mut r = Rows::default();
        for m in [454.5, 504.5, 554.5] {
            for ks in [17600.0, 26400.0, 35200.0] {
                r.row(&spring, 1.0, "x", ks, 3000.0, m, 2500.0).unwrap();
            }
        }
        r.row(&spring, 1.0, "soft", 5000.0, 3000.0, 504.5, 2500.0)
            .unwrap();
        for i in 0..9 {
            assert!(r.feasible[i]);
            assert!(r.kerr[i].unwrap().abs() < 1e-4, "{:?}", r.kerr[i]);
            assert!(r.kfderr[i].unwrap().abs() < 1e-4, "{:?}", r.kfderr[i]);
            assert!(r.ride[i].unwrap().abs() < 1e-9);
            assert!((r.load[i].unwrap() / r.mass[i] - 1.0).abs() < 1e-9);
        }
        assert!(!r.feasible[9]);
        assert!(
            r.reason[9].contains("out of the spring's reach"),
            "{}",
            r.reason[9]
        );
        assert_eq!(r.p1[9], None);
    }
}
