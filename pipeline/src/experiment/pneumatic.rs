//! The `pneumatic:` section: the dual-chamber pneumatic spring the thesis'
//! switched `ks` stands for (`stages::pneumatic`), its valves, the
//! integration of the nonlinear quarter car, and an optional sweep of the
//! dead volumes.
//!
//! ```yaml
//! pneumatic:                      # every field optional: {} is the documented spring
//!   a1_m2: 7.853982e-3            # bore-side piston area (ISO 15552 100 mm bore)
//!   a2_m2: 7.363108e-3            # rod-side annulus (25 mm rod)
//!   v1_dead_m3: 6.7e-3            # dead volumes (reservoirs included)
//!   v2_dead_m3: 0.45e-3
//!   stroke_m: 0.2
//!   n: 1.4                        # polytropic index, 1 (isothermal) .. 1.4 (adiabatic)
//!   p_ambient_pa: 101325
//!   p_supply_pa: 1101325
//!   valving: flow                 # or instant (the charge jumps at the decision)
//!   volume_factors: [0.9, 1.25]   # dead volumes × each factor, beside × 1
//! ```
//!
//! The defaults are `stages::pneumatic::DualChamberSpring::passenger_car`
//! and `stages::pneumatic::Valves::reference_set` with load holding (their
//! sources are in those docs). Validation at load: the spring's own ranges
//! (areas and volumes > 0, `n ∈ [1, 1.4]`, supply above ambient), the
//! valves', every volume factor, and that the passive design is reachable
//! at every sprung mass of the sweep with every volume factor (the passive
//! design is known at load; the selected designs are known only after the
//! selection runs, so `pneumatic_schedule` reports those it cannot reach as
//! rows with the reason, and `pneumatic_run` runs no semi-active car on
//! them).

use serde::{Deserialize, Serialize};
use stages::ModelError;
use stages::pneumatic::{DualChamberSpring, Orifice, SpringParams, Valves, Valving};

/// How the chamber charges follow a design change.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ValvingKind {
    /// Through the valves, at the rate air flows (ISO 6358).
    Flow,
    /// At once (the thesis' instantaneous switch, with the real force law).
    Instant,
}

/// The `pneumatic:` section (module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PneumaticSpec {
    /// Bore-side piston area `A1` \[m²\].
    pub a1_m2: f64,
    /// Rod-side (annulus) piston area `A2` \[m²\], `0 < A2 <= A1`.
    pub a2_m2: f64,
    /// Bore-side dead volume \[m³\].
    pub v1_dead_m3: f64,
    /// Rod-side dead volume \[m³\].
    pub v2_dead_m3: f64,
    /// Stroke \[m\]; ride height is mid-stroke.
    pub stroke_m: f64,
    /// Polytropic index \[-\], in `[1, 1.4]`.
    pub n: f64,
    /// Ambient pressure \[Pa\] (absolute).
    pub p_ambient_pa: f64,
    /// Supply pressure \[Pa\] (absolute), above the ambient.
    pub p_supply_pa: f64,
    /// `flow` or `instant`.
    pub valving: ValvingKind,
    /// Sonic conductance of each supply valve \[m³/(s·Pa)\].
    pub supply_conductance_m3_per_s_pa: f64,
    /// Sonic conductance of each exhaust valve \[m³/(s·Pa)\].
    pub exhaust_conductance_m3_per_s_pa: f64,
    /// Critical pressure ratio `b` of the valves \[-\], in `[0, 1)`.
    pub critical_ratio: f64,
    /// Temperature of the air flowing \[K\].
    pub air_temperature_k: f64,
    /// Relative charge error at which a valve is fully open \[-\], `(0, 1]`.
    pub valve_band: f64,
    /// Coordinate the two chambers so the load stays carried.
    pub load_holding: bool,
    /// Integration steps per road sample.
    pub substeps: usize,
    /// Rig transitions: duration \[s\] of each record.
    pub transition_duration_s: f64,
    /// Rig transitions: sample period \[s\].
    pub transition_dt_s: f64,
    /// Standard deviation of each pressure sensor \[Pa\], for the error of
    /// the load estimate from the chamber pressures at rest.
    pub pressure_sensor_sd_pa: f64,
    /// Dead volumes × each factor, run beside × 1 (empty: no sweep).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub volume_factors: Vec<f64>,
    /// The constrained GA and the per-load lookup tables (none by default).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ga: Option<PneumaticGa>,
}

/// `pneumatic.ga`: NSGA-II over the experiment's design box with the
/// spring's reach at the table's masses as a constraint
/// (`stages::pneumatic::FeasibleDesignProblem`), one lookup table per
/// sprung mass and one designed at the nominal mass, both run on the same
/// roads (`nodes::pneumatic_pareto`, `nodes::pneumatic_mass_table`).
///
/// ```yaml
/// pneumatic:
///   ga:
///     volume_factor: 1        # the spring whose reach constrains the GA
///     road_friendly: true     # EU 96/53/EC body mode at the heaviest load a table serves
///     nominal_mass_kg: 4500   # the single-mass table's mass (default: the middle sweep mass)
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PneumaticGa {
    /// Dead volumes × this factor for the constraining spring \[-\].
    pub volume_factor: f64,
    /// Also require the road-friendly body mode at the heaviest load a
    /// table serves.
    pub road_friendly: bool,
    /// Mass the single-mass table is designed at \[kg\] (default: the
    /// middle of the sweep's masses in increasing order).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nominal_mass_kg: Option<f64>,
}

impl Default for PneumaticGa {
    fn default() -> Self {
        Self {
            volume_factor: 1.0,
            road_friendly: false,
            nominal_mass_kg: None,
        }
    }
}

impl PneumaticGa {
    /// The single-mass table's mass \[kg\]: the given one, or the middle of
    /// `masses` sorted (the lower middle for an even count).
    pub fn nominal(&self, masses: &[f64]) -> f64 {
        self.nominal_mass_kg.unwrap_or_else(|| {
            let mut m = masses.to_vec();
            m.sort_by(f64::total_cmp);
            m[(m.len() - 1) / 2]
        })
    }
}

impl Default for PneumaticSpec {
    fn default() -> Self {
        let s = *DualChamberSpring::passenger_car().params();
        let v = Valves::reference_set();
        Self {
            a1_m2: s.a1,
            a2_m2: s.a2,
            v1_dead_m3: s.v1_dead,
            v2_dead_m3: s.v2_dead,
            stroke_m: s.stroke,
            n: s.n,
            p_ambient_pa: s.p_ambient,
            p_supply_pa: s.p_supply,
            valving: ValvingKind::Flow,
            supply_conductance_m3_per_s_pa: v.supply().conductance(),
            exhaust_conductance_m3_per_s_pa: v.exhaust().conductance(),
            critical_ratio: v.supply().critical_ratio(),
            air_temperature_k: v.temperature(),
            valve_band: v.band(),
            load_holding: true,
            substeps: 1,
            transition_duration_s: 10.0,
            transition_dt_s: 1e-3,
            // 0.25 % of a 0-10 bar full scale (a common transducer class).
            pressure_sensor_sd_pa: 2500.0,
            volume_factors: vec![],
            ga: None,
        }
    }
}

impl PneumaticSpec {
    /// The spring's parameters with both dead volumes × `factor`.
    pub fn params(&self, factor: f64) -> SpringParams {
        SpringParams {
            a1: self.a1_m2,
            a2: self.a2_m2,
            v1_dead: self.v1_dead_m3 * factor,
            v2_dead: self.v2_dead_m3 * factor,
            stroke: self.stroke_m,
            n: self.n,
            p_ambient: self.p_ambient_pa,
            p_supply: self.p_supply_pa,
        }
    }

    /// The validated spring with both dead volumes × `factor`.
    pub fn spring(&self, factor: f64) -> Result<DualChamberSpring, ModelError> {
        DualChamberSpring::new(self.params(factor))
    }

    /// The validated valves.
    pub fn valves(&self) -> Result<Valves, ModelError> {
        let s = Orifice::new(self.supply_conductance_m3_per_s_pa, self.critical_ratio)?;
        let e = Orifice::new(self.exhaust_conductance_m3_per_s_pa, self.critical_ratio)?;
        Ok(Valves::new(s, e, self.air_temperature_k, self.valve_band)?
            .with_load_holding(self.load_holding))
    }

    /// How charges follow design changes.
    pub fn valving(&self) -> Result<Valving, ModelError> {
        Ok(match self.valving {
            ValvingKind::Flow => Valving::Flow(self.valves()?),
            ValvingKind::Instant => Valving::Instant,
        })
    }

    /// The volume factors run: 1, then the sweep's (in file order, 1 not
    /// repeated).
    pub fn factors(&self) -> Vec<f64> {
        let mut f = vec![1.0];
        for &x in &self.volume_factors {
            if !f.contains(&x) {
                f.push(x);
            }
        }
        f
    }

    /// Checks the section against the sweep's sprung masses and the passive
    /// design (module doc). Errors are `(dotted field, message)`.
    pub fn validate(&self, masses: &[f64], passive_ks: f64) -> Result<(), (String, String)> {
        let at = |e: &ModelError| {
            let f = match e.symbol {
                "a1" => "a1_m2",
                "a2" => "a2_m2",
                "v1_dead" => "v1_dead_m3",
                "v2_dead" => "v2_dead_m3",
                "stroke" => "stroke_m",
                "n" => "n",
                "p_ambient" => "p_ambient_pa",
                "p_supply" => "p_supply_pa",
                "temperature" => "air_temperature_k",
                "band" => "valve_band",
                "b" | "critical_ratio" => "critical_ratio",
                _ => "supply_conductance_m3_per_s_pa",
            };
            format!("pneumatic.{f}")
        };
        self.spring(1.0).map_err(|e| (at(&e), e.to_string()))?;
        Orifice::new(self.exhaust_conductance_m3_per_s_pa, self.critical_ratio).map_err(|e| {
            let f = if e.symbol == "b" || e.symbol == "critical_ratio" {
                "pneumatic.critical_ratio".to_string()
            } else {
                "pneumatic.exhaust_conductance_m3_per_s_pa".to_string()
            };
            (f, e.to_string())
        })?;
        self.valves().map_err(|e| (at(&e), e.to_string()))?;
        if !(1..=1000).contains(&self.substeps) {
            return Err((
                "pneumatic.substeps".into(),
                format!(
                    "{} integration steps per sample: use 1 .. 1000 (1: the road's step)",
                    self.substeps
                ),
            ));
        }
        // Bounded: one switch's transient is seconds; an hour is far past
        // any, and keeps the transition's samples countable.
        stages::error::within(
            "transition duration",
            "transition_duration_s",
            self.transition_duration_s,
            "s",
            1e-3,
            3600.0,
        )
        .map_err(|e| ("pneumatic.transition_duration_s".into(), e.to_string()))?;
        stages::error::within(
            "transition sample period",
            "transition_dt_s",
            self.transition_dt_s,
            "s",
            1e-5,
            0.1 * self.transition_duration_s,
        )
        .map_err(|e| ("pneumatic.transition_dt_s".into(), e.to_string()))?;
        let samples = self.transition_duration_s / self.transition_dt_s;
        if samples > 1e7 {
            return Err((
                "pneumatic.transition_dt_s".into(),
                format!(
                    "{} s over {} s is {samples:.0} samples per transition: at most 10,000,000; give a coarser step or a shorter transition_duration_s",
                    self.transition_dt_s, self.transition_duration_s
                ),
            ));
        }
        if !(self.pressure_sensor_sd_pa.is_finite() && self.pressure_sensor_sd_pa >= 0.0) {
            return Err((
                "pneumatic.pressure_sensor_sd_pa".into(),
                format!(
                    "{} Pa: give a finite standard deviation >= 0",
                    self.pressure_sensor_sd_pa
                ),
            ));
        }
        for (i, &f) in self.volume_factors.iter().enumerate() {
            let field = format!("pneumatic.volume_factors[{i}]");
            if !(f.is_finite() && f > 0.0) {
                return Err((
                    field,
                    format!(
                        "{f} makes the dead volumes {} and {} m³: a volume must be > 0; give a factor > 0",
                        self.v1_dead_m3 * f,
                        self.v2_dead_m3 * f
                    ),
                ));
            }
            self.spring(f).map_err(|e| (field.clone(), e.to_string()))?;
        }
        if let Some(g) = &self.ga {
            if !(g.volume_factor.is_finite() && g.volume_factor > 0.0) {
                return Err((
                    "pneumatic.ga.volume_factor".into(),
                    format!(
                        "{} makes the dead volumes {} and {} m³: a volume must be > 0; give a factor > 0",
                        g.volume_factor,
                        self.v1_dead_m3 * g.volume_factor,
                        self.v2_dead_m3 * g.volume_factor
                    ),
                ));
            }
            self.spring(g.volume_factor)
                .map_err(|e| ("pneumatic.ga.volume_factor".to_string(), e.to_string()))?;
            if let Some(m) = g.nominal_mass_kg
                && !masses.contains(&m)
            {
                return Err((
                    "pneumatic.ga.nominal_mass_kg".into(),
                    format!(
                        "{m} kg is not a mass of the sweep: give one of sweep.mass_kg {masses:?} (its Pareto set and extremes are the ones computed)"
                    ),
                ));
            }
        }
        for (j, f) in self.factors().into_iter().enumerate() {
            let spring = self.spring(f).map_err(|e| (at(&e), e.to_string()))?;
            for &m in masses {
                if let Err(e) = spring.schedule(passive_ks, m) {
                    let field = match self.volume_factors.iter().position(|&x| x == f) {
                        Some(i) if j > 0 => format!("pneumatic.volume_factors[{i}]"),
                        _ => "pneumatic".to_string(),
                    };
                    return Err((
                        field,
                        format!(
                            "the passive design cannot be reached with dead volumes × {f}: {e}; change the volumes, the supply pressure or vehicle.passive_ks_n_per_m"
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Plausibility warnings: corners of the design box the spring cannot
    /// reach at a sprung mass (selected designs there will be reported as
    /// unreachable).
    pub fn warnings(&self, masses: &[f64], ks_box: [f64; 2]) -> Vec<(String, String)> {
        let mut w = vec![];
        for f in self.factors() {
            let Ok(spring) = self.spring(f) else { continue };
            for &m in masses {
                match spring.stiffness_range(m) {
                    Some((lo, hi)) if lo <= ks_box[0] && hi >= ks_box[1] => {}
                    r => w.push((
                        "design_space.ks_n_per_m".to_string(),
                        format!(
                            "with dead volumes × {f} the spring reaches ks in {} at {m} kg, not all of [{}, {}] N/m: designs outside it are reported unreachable",
                            r.map_or("nothing".to_string(), |(a, b)| format!("[{a:.0}, {b:.0}] N/m")),
                            ks_box[0],
                            ks_box[1]
                        ),
                    )),
                }
            }
        }
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The defaults are the documented spring and valves; the documented
    /// spring reaches the thesis' passive design at its three masses.
    #[test]
    fn defaults_are_the_documented_spring() {
        let p = PneumaticSpec::default();
        assert_eq!(
            p.spring(1.0).unwrap(),
            DualChamberSpring::passenger_car(),
            "spring"
        );
        assert!(p.validate(&[454.5, 504.5, 554.5], 26400.0).is_ok());
        assert!(
            p.warnings(&[454.5, 504.5, 554.5], [17600.0, 35200.0])
                .is_empty()
        );
        assert_eq!(p.factors(), vec![1.0]);
    }

    /// Each bad value names its own field.
    #[test]
    fn bad_values_name_their_field() {
        let ok = PneumaticSpec::default();
        let field = |p: PneumaticSpec| p.validate(&[504.5], 26400.0).unwrap_err().0;
        assert_eq!(
            field(PneumaticSpec {
                v1_dead_m3: 0.0,
                ..ok.clone()
            }),
            "pneumatic.v1_dead_m3"
        );
        assert_eq!(
            field(PneumaticSpec {
                n: 1.5,
                ..ok.clone()
            }),
            "pneumatic.n"
        );
        assert_eq!(
            field(PneumaticSpec {
                p_supply_pa: 9e4,
                ..ok.clone()
            }),
            "pneumatic.p_supply_pa"
        );
        assert_eq!(
            field(PneumaticSpec {
                volume_factors: vec![1.25, -1.0],
                ..ok.clone()
            }),
            "pneumatic.volume_factors[1]"
        );
        // Dead volumes × 4: the passive 26.4 kN/m is out of reach.
        assert_eq!(
            field(PneumaticSpec {
                volume_factors: vec![4.0],
                ..ok.clone()
            }),
            "pneumatic.volume_factors[0]"
        );
        let e = PneumaticSpec {
            p_supply_pa: 3e5,
            ..ok
        }
        .validate(&[504.5], 26400.0)
        .unwrap_err();
        assert_eq!(e.0, "pneumatic");
        assert!(e.1.contains("out of the spring's reach"), "{}", e.1);
    }
}
