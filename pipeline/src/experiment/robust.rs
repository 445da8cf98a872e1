//! The `robust:` section: designs that survive parameter uncertainty. The
//! GA optimises a robust statistic of the thesis' normalised objectives
//! over `samples` perturbed cars per design (common random numbers,
//! `stages::robust`), normalised by the nominal car's extremes over the
//! design box (the `extremes` stage, Table 3-1, of `mass_kg`); the
//! selection and the thresholds are rebuilt from that robust Pareto set;
//! and the nominal and the robust designs are compared on a population of
//! `population` perturbed cars drawn independently of the GA's.
//!
//! ```yaml
//! robust:
//!   mass_kg: 504.5
//!   stochastic:                  # each fixed | normal | uniform | relative_normal | relative_uniform
//!     ms: {relative_normal: {sd: 0.08}}       # sprung mass
//!     kt: {relative_uniform: {half_width: 0.1}} # tire stiffness
//!     cs: {relative_uniform: {half_width: 0.15}} # damper tolerance
//!     ks: {relative_normal: {sd: 0.05}}       # spring rate
//!   statistic: {mean_plus_k_sigma: {k: 1.645}} # or {quantile: {q: 0.95}}
//!   samples: 16                  # per design, at most stages::robust::MAX_SAMPLES
//!   seed: 0
//!   population: 500              # perturbed cars of the comparison
//! ```

use serde::{Deserialize, Serialize};
use stages::robust::{MAX_SAMPLES, Statistic, Stochastic};

/// Most perturbed cars in the comparison population.
pub const MAX_POPULATION: usize = 100_000;

/// The `robust:` section (module doc); absent: nothing runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobustDesignSpec {
    /// The sprung mass \[kg\] of the robust GA, one of `sweep.mass_kg`.
    pub mass_kg: f64,
    /// The stochastic parameters (each distribution a one-key map in
    /// YAML).
    #[serde(with = "serde_yaml_ng::with::singleton_map_recursive")]
    pub stochastic: Stochastic,
    /// The robust statistic (a one-key map in YAML).
    #[serde(with = "serde_yaml_ng::with::singleton_map_recursive")]
    pub statistic: Statistic,
    /// Samples per design.
    pub samples: usize,
    /// Seed of the GA's common random numbers (the population uses
    /// `seed + 1`).
    pub seed: u64,
    /// Perturbed cars of the nominal-against-robust comparison.
    pub population: usize,
}

impl Default for RobustDesignSpec {
    fn default() -> Self {
        Self {
            mass_kg: 504.5,
            stochastic: Stochastic::default(),
            statistic: Statistic::MeanPlusKSigma { k: 1.645 },
            samples: 16,
            seed: 0,
            population: 500,
        }
    }
}

impl RobustDesignSpec {
    /// Every perturbed car is a car: the lowest value each spread can
    /// give (`Distribution::lowest`, four standard deviations below for a
    /// normal spread) stays above zero at the nominal sprung mass and tire
    /// and at the box's softest spring and damper. An absolute spread
    /// wider than its nominal would otherwise fail in the robust GA's
    /// node, after the stages before it ran.
    pub fn validate_reach(
        &self,
        tire: f64,
        ks_min: f64,
        cs_min: f64,
    ) -> Result<(), (String, String)> {
        let s = &self.stochastic;
        for (d, x0, field, what, unit) in [
            (s.ms, self.mass_kg, "ms", "sprung mass", "kg"),
            (s.kt, tire, "kt", "tire stiffness", "N/m"),
            (
                s.ks,
                ks_min,
                "ks",
                "spring rate of the softest design",
                "N/m",
            ),
            (s.cs, cs_min, "cs", "damping of the softest design", "N·s/m"),
        ] {
            let low = d.lowest(x0);
            if low <= 0.0 {
                return Err((
                    format!("robust.stochastic.{field}"),
                    format!(
                        "this spread takes the {what} from {x0} {unit} down to {low} {unit}: a perturbed car would have a negative or zero {what}; narrow the spread (a relative one, e.g. {{relative_normal: {{sd: 0.08}}}}, scales with the value)"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Checks the section; errors name the field.
    pub fn validate(&self, sweep_masses: &[f64]) -> Result<(), (String, String)> {
        self.stochastic.validate().map_err(|e| {
            let f = e.symbol.trim_start_matches("stochastic.");
            (format!("robust.stochastic.{f}"), e.to_string())
        })?;
        self.statistic
            .validate()
            .map_err(|e| ("robust.statistic".to_string(), e.to_string()))?;
        if !(1..=MAX_SAMPLES).contains(&self.samples) {
            return Err((
                "robust.samples".into(),
                format!(
                    "{} stochastic samples per design: the limit is {MAX_SAMPLES} (each costs a frequency-domain evaluation of every design the GA tries); give 1 .. {MAX_SAMPLES}, e.g. 16",
                    self.samples
                ),
            ));
        }
        if !(10..=MAX_POPULATION).contains(&self.population) {
            return Err((
                "robust.population".into(),
                format!(
                    "{} perturbed cars: give 10 .. {MAX_POPULATION} (a 95th percentile needs a few hundred)",
                    self.population
                ),
            ));
        }
        if !sweep_masses.contains(&self.mass_kg) {
            return Err((
                "robust.mass_kg".into(),
                format!(
                    "{} kg is not in sweep.mass_kg {sweep_masses:?}: the robust GA is normalised by that mass's extremes",
                    self.mass_kg
                ),
            ));
        }
        Ok(())
    }
}
