//! The `controllers:` section: a named list of control laws, each run on
//! the same roads (same courses, masses and seeds) as the thesis' passive
//! car, and compared with a baseline entry seed by seed.
//!
//! ```yaml
//! controllers:
//!   baseline: nominal               # a passive entry (default: the first one)
//!   damper_ns_per_m: [300, 3000]    # default range (default: design_space.cs_ns_per_m)
//!   ks_n_per_m: 20000               # default fixed spring (default: vehicle.passive_ks_n_per_m)
//!   metrics: {settle_s: 10, rattle_space_m: 0.1, switch_threshold_ns_per_m: 10}
//!   hardware: {control_rate_hz: 1000, damper_bandwidth_hz: 0, sensors: {...}}
//!   laws:
//!     - {name: nominal, law: passive, cs_ns_per_m: 1500}
//!     - {name: sky, law: skyhook_continuous, c_sky_ns_per_m: 2500}
//!     - {name: table, law: lookup_table}
//! ```
//!
//! Every entry resolves to a [`LawSpec`] with all its parameters explicit
//! (what the cache key hashes); a parameter a law does not take is an
//! error, so a typo cannot silently fall back to a default.

use serde::{Deserialize, Serialize};
use stages::comparison::MetricOptions;
use stages::hardware::{Channel, Damper, Hardware, Sensors, VelocityEstimate};
use stages::laws::{LawSpec, LqrWeights};

/// The entry name under which `controllers.parquet` holds the thesis
/// pipeline's semi-active car (the `suspension` of its `evaluate` rows),
/// so no entry of `controllers.laws` may take it.
pub const THESIS_ENTRY: &str = "semi_active";

/// The laws an entry may name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LawKind {
    /// A fixed design.
    Passive,
    /// The thesis' lookup table (Appendix C).
    LookupTable,
    /// Skyhook on-off.
    SkyhookOnOff,
    /// Continuous skyhook.
    SkyhookContinuous,
    /// Groundhook on-off.
    GroundhookOnOff,
    /// Hybrid skyhook–groundhook.
    Hybrid,
    /// Acceleration-driven damper (on-off).
    Add,
    /// Mixed skyhook–ADD (on-off).
    ShAdd,
    /// Clipped LQR.
    ClippedLqr,
    /// Lookup-table stiffness, continuous-skyhook damping.
    LookupSkyhook,
}

/// LQR weights: `q_accel`, `q_tire`, `q_stroke` on the diagonal of `Q`
/// (body acceleration \[1/(m/s²)²\], tire deflection \[1/m²\], stroke
/// \[1/m²\]) or the full symmetric `q` matrix; `r` the force weight
/// \[1/N²\] (> 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LqrSpec {
    /// Weight on body acceleration².
    #[serde(default)]
    pub q_accel: f64,
    /// Weight on tire deflection².
    #[serde(default)]
    pub q_tire: f64,
    /// Weight on stroke².
    #[serde(default)]
    pub q_stroke: f64,
    /// Full output weight matrix (replaces the diagonal).
    #[serde(default)]
    pub q: Option<[[f64; 3]; 3]>,
    /// Force weight.
    pub r: f64,
}

/// One entry of `controllers.laws`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerEntry {
    /// Name: a column value of `controllers.parquet`. Letters, digits, `_`, `-`.
    pub name: String,
    /// Which law.
    pub law: LawKind,
    /// Fixed spring \[N/m\] (default: the section's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ks_n_per_m: Option<f64>,
    /// Damping of a passive entry \[N·s/m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cs_ns_per_m: Option<f64>,
    /// Damper range \[N·s/m\] (default: the section's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damper_ns_per_m: Option<[f64; 2]>,
    /// Skyhook gain \[N·s/m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c_sky_ns_per_m: Option<f64>,
    /// Hybrid gain `G` \[N·s/m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gain_ns_per_m: Option<f64>,
    /// Hybrid blend `α` in \[0, 1\] (1: skyhook).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    /// SH-ADD crossover \[Hz\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crossover_hz: Option<f64>,
    /// Clipped-LQR weights.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lqr: Option<LqrSpec>,
}

/// Sensors of the controllers' hardware (defaults: ideal).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorsSpec {
    /// Body accelerometer noise and bias \[m/s²\].
    pub body_accel: Channel,
    /// Wheel accelerometer noise and bias \[m/s²\].
    pub wheel_accel: Channel,
    /// Stroke sensor noise and bias \[m\].
    pub stroke: Channel,
    /// `ideal` (the model's velocities) or `filtered` (leaky integration
    /// of the accelerometers, filtered difference of the stroke).
    pub velocity: VelocitySource,
    /// Integrator leak corner \[Hz\] (filtered velocities).
    pub leak_hz: f64,
    /// Low-pass corner of the stroke differentiator \[Hz\] (filtered
    /// velocities; none: plain backward difference).
    pub stroke_rate_cutoff_hz: Option<f64>,
    /// Seed of the noise.
    pub seed: u64,
}

/// Where the laws' velocities come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VelocitySource {
    /// The model's true velocities.
    Ideal,
    /// Estimated from the sensors.
    Filtered,
}

impl Default for SensorsSpec {
    fn default() -> Self {
        Self {
            body_accel: Channel::EXACT,
            wheel_accel: Channel::EXACT,
            stroke: Channel::EXACT,
            velocity: VelocitySource::Ideal,
            leak_hz: 0.1,
            stroke_rate_cutoff_hz: None,
            seed: 0,
        }
    }
}

/// Damper dynamics, sensors and control rate (defaults: ideal, the law
/// at every simulation step).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct HardwareSpec {
    /// Control rate \[Hz\] (none: every simulation step).
    pub control_rate_hz: Option<f64>,
    /// Damper bandwidth \[Hz\] of its first-order lag (0: ideal).
    pub damper_bandwidth_hz: f64,
    /// The sensors.
    pub sensors: SensorsSpec,
}

impl HardwareSpec {
    /// The domain value; errors name their symbol.
    pub fn hardware(&self) -> Result<Hardware, stages::ModelError> {
        let damper = if self.damper_bandwidth_hz == 0.0 {
            Damper::IDEAL
        } else {
            Damper::from_bandwidth_hz(self.damper_bandwidth_hz)?
        };
        let s = &self.sensors;
        let sensors = Sensors {
            body_accel: s.body_accel,
            wheel_accel: s.wheel_accel,
            stroke: s.stroke,
            velocity: match s.velocity {
                VelocitySource::Ideal => VelocityEstimate::Ideal,
                VelocitySource::Filtered => VelocityEstimate::Filtered {
                    leak_hz: s.leak_hz,
                    stroke_rate_cutoff_hz: s.stroke_rate_cutoff_hz,
                },
            },
            seed: s.seed,
        };
        sensors.validate()?;
        Ok(Hardware {
            damper,
            sensors,
            control_rate_hz: self.control_rate_hz,
        })
    }
}

/// The `controllers:` section (module doc). Empty `laws`: no controller
/// comparison is run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct ControllersSpec {
    /// Name of the baseline entry, a passive law (default: the first
    /// passive entry).
    pub baseline: Option<String>,
    /// Default damper range \[N·s/m\] (default: `design_space.cs_ns_per_m`).
    pub damper_ns_per_m: Option<[f64; 2]>,
    /// Default fixed spring \[N/m\] (default: `vehicle.passive_ks_n_per_m`).
    pub ks_n_per_m: Option<f64>,
    /// Sprung masses the laws run at \[kg\] (default: `sweep.mass_kg`;
    /// each must be one of them).
    pub mass_kg: Option<Vec<f64>>,
    /// How the metrics are taken.
    pub metrics: MetricOptions,
    /// Damper, sensors, control rate.
    pub hardware: HardwareSpec,
    /// The laws.
    pub laws: Vec<ControllerEntry>,
    /// The nonlinear corner the laws run on (`experiment::corner`; the
    /// thesis' linear corner if absent).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub corner: Option<super::corner::CornerSpec>,
}

/// A field error: `(dotted path, message)`.
pub type FieldErr = (String, String);

impl ControllerEntry {
    /// The fields an entry of law `self.law` takes besides `name`, `law`.
    fn takes(&self) -> &'static [&'static str] {
        match self.law {
            LawKind::Passive => &["ks_n_per_m", "cs_ns_per_m"],
            LawKind::LookupTable => &[],
            LawKind::SkyhookOnOff | LawKind::GroundhookOnOff | LawKind::Add => {
                &["ks_n_per_m", "damper_ns_per_m"]
            }
            LawKind::SkyhookContinuous => &["ks_n_per_m", "damper_ns_per_m", "c_sky_ns_per_m"],
            LawKind::Hybrid => &["ks_n_per_m", "damper_ns_per_m", "gain_ns_per_m", "alpha"],
            LawKind::ShAdd => &["ks_n_per_m", "damper_ns_per_m", "crossover_hz"],
            LawKind::ClippedLqr => &["ks_n_per_m", "damper_ns_per_m", "lqr"],
            LawKind::LookupSkyhook => &["damper_ns_per_m", "c_sky_ns_per_m"],
        }
    }

    fn given(&self) -> Vec<&'static str> {
        let mut g = vec![];
        let mut put = |on: bool, f: &'static str| {
            if on {
                g.push(f)
            }
        };
        put(self.ks_n_per_m.is_some(), "ks_n_per_m");
        put(self.cs_ns_per_m.is_some(), "cs_ns_per_m");
        put(self.damper_ns_per_m.is_some(), "damper_ns_per_m");
        put(self.c_sky_ns_per_m.is_some(), "c_sky_ns_per_m");
        put(self.gain_ns_per_m.is_some(), "gain_ns_per_m");
        put(self.alpha.is_some(), "alpha");
        put(self.crossover_hz.is_some(), "crossover_hz");
        put(self.lqr.is_some(), "lqr");
        g
    }

    /// The entry as a resolved law: `ks` and `damper` the section's
    /// defaults. `at` is the entry's path (`controllers.laws[2]`).
    pub fn resolve(&self, at: &str, ks: f64, damper: [f64; 2]) -> Result<LawSpec, FieldErr> {
        let law = serde_json::to_value(self.law)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default();
        for f in self.given() {
            if !self.takes().contains(&f) {
                let takes = self.takes();
                return Err((
                    format!("{at}.{f}"),
                    format!(
                        "law {law} takes no {f}: {}",
                        if takes.is_empty() {
                            "it takes no parameters (its designs and thresholds come from the thesis pipeline)".to_string()
                        } else {
                            format!("its parameters are {}", takes.join(", "))
                        }
                    ),
                ));
            }
        }
        let need = |v: Option<f64>, f: &str, what: &str| {
            v.ok_or_else(|| (format!("{at}.{f}"), format!("law {law} needs {f}: {what}")))
        };
        let ks = self.ks_n_per_m.unwrap_or(ks);
        let damper = self.damper_ns_per_m.unwrap_or(damper);
        Ok(match self.law {
            LawKind::Passive => LawSpec::Passive {
                ks,
                cs: need(
                    self.cs_ns_per_m,
                    "cs_ns_per_m",
                    "the damping in N·s/m, e.g. 1500",
                )?,
            },
            LawKind::LookupTable => LawSpec::LookupTable,
            LawKind::SkyhookOnOff => LawSpec::SkyhookOnOff { ks, damper },
            LawKind::GroundhookOnOff => LawSpec::GroundhookOnOff { ks, damper },
            LawKind::Add => LawSpec::Add { ks, damper },
            LawKind::SkyhookContinuous => LawSpec::SkyhookContinuous {
                ks,
                damper,
                c_sky: need(
                    self.c_sky_ns_per_m,
                    "c_sky_ns_per_m",
                    "the skyhook gain in N·s/m, e.g. 2500",
                )?,
            },
            LawKind::Hybrid => LawSpec::Hybrid {
                ks,
                damper,
                gain: need(
                    self.gain_ns_per_m,
                    "gain_ns_per_m",
                    "the gain G in N·s/m, e.g. 2500",
                )?,
                alpha: need(self.alpha, "alpha", "the blend in [0, 1], e.g. 0.5")?,
            },
            LawKind::ShAdd => LawSpec::ShAdd {
                ks,
                damper,
                crossover_hz: need(
                    self.crossover_hz,
                    "crossover_hz",
                    "the crossover frequency in Hz, e.g. 1.5",
                )?,
            },
            LawKind::ClippedLqr => {
                let l = self.lqr.ok_or_else(|| {
                    (
                        format!("{at}.lqr"),
                        format!(
                            "law {law} needs lqr: its weights, e.g. {{q_accel: 1, q_tire: 1.0e5, q_stroke: 0, r: 1.0e-6}}"
                        ),
                    )
                })?;
                let mut weights = LqrWeights::diagonal(l.q_accel, l.q_tire, l.q_stroke, l.r);
                if let Some(q) = l.q {
                    weights.q = q;
                }
                LawSpec::ClippedLqr {
                    ks,
                    damper,
                    weights,
                }
            }
            LawKind::LookupSkyhook => LawSpec::LookupSkyhook {
                damper,
                c_sky: need(
                    self.c_sky_ns_per_m,
                    "c_sky_ns_per_m",
                    "the skyhook gain in N·s/m, e.g. 2500",
                )?,
            },
        })
    }
}

/// The YAML path of the parameter a law's constructor refused (its
/// `ModelError` symbol) within entry `at`.
pub fn field_of_symbol(at: &str, symbol: &str) -> String {
    let f = match symbol {
        "c_min" | "c_max" => "damper_ns_per_m",
        "ks" => "ks_n_per_m",
        "cs" => "cs_ns_per_m",
        "c_sky" => "c_sky_ns_per_m",
        "gain" => "gain_ns_per_m",
        "alpha" => "alpha",
        "crossover_hz" => "crossover_hz",
        s if s.starts_with("lqr") => "lqr",
        _ => "law",
    };
    format!("{at}.{f}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(yaml: &str) -> ControllerEntry {
        serde_yaml_ng::from_str(yaml).unwrap()
    }

    #[test]
    fn entries_resolve_with_the_section_defaults() {
        let e = entry("{name: s, law: skyhook_continuous, c_sky_ns_per_m: 2500}");
        assert_eq!(
            e.resolve("c", 20e3, [300.0, 3000.0]).unwrap(),
            LawSpec::SkyhookContinuous {
                ks: 20e3,
                damper: [300.0, 3000.0],
                c_sky: 2500.0
            }
        );
        let e = entry("{name: w, law: add, damper_ns_per_m: [300, 4500]}");
        assert_eq!(
            e.resolve("c", 20e3, [300.0, 3000.0]).unwrap(),
            LawSpec::Add {
                ks: 20e3,
                damper: [300.0, 4500.0]
            }
        );
    }

    #[test]
    fn stray_and_missing_parameters_are_refused() {
        let e = entry("{name: a, law: add, c_sky_ns_per_m: 2500}");
        let (f, m) = e
            .resolve("controllers.laws[1]", 1.0, [1.0, 2.0])
            .unwrap_err();
        assert_eq!(f, "controllers.laws[1].c_sky_ns_per_m");
        assert!(m.contains("law add takes no c_sky_ns_per_m"), "{m}");
        let e = entry("{name: h, law: hybrid, gain_ns_per_m: 2500}");
        let (f, m) = e.resolve("x", 1.0, [1.0, 2.0]).unwrap_err();
        assert_eq!(f, "x.alpha");
        assert!(m.contains("needs alpha"), "{m}");
        let e = entry("{name: t, law: lookup_table, ks_n_per_m: 1}");
        assert!(e.resolve("x", 1.0, [1.0, 2.0]).is_err());
    }

    #[test]
    fn unknown_laws_are_a_parse_error() {
        let e = serde_yaml_ng::from_str::<ControllerEntry>("{name: a, law: skyhok}").unwrap_err();
        assert!(e.to_string().contains("skyhook_on_off"), "{e}");
    }
}
