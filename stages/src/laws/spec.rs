//! A law as data: [`LawSpec`] names a law of this module with every
//! parameter it needs resolved (spring, damper range, gains), so that it
//! can be hashed into a cache key, serialised with a run and turned into a
//! runnable [`AnyLaw`] by [`LawSpec::build`]. The experiment file's
//! controller entries resolve to one of these.
//!
//! The lookup-table laws need the thesis' selected designs and thresholds,
//! which are results of earlier stages; [`LawSpec::build`] takes them as
//! a [`LookupParts`] and refuses to build such a law without them.

use super::{
    Add, AnyLaw, ClippedLqr, DamperRange, GroundhookOnOff, Hybrid, LookupSkyhook, LookupTableLaw,
    LqrWeights, Passive, ShAdd, SkyhookContinuous, SkyhookOnOff,
};
use crate::controller::{LookupSettings, LookupTable, Thresholds};
use crate::error::ModelError;
use crate::vehicle::{Suspension, Vehicle};
use serde::{Deserialize, Serialize};

/// A law with its parameters resolved. Coefficients in N·s/m, springs in
/// N/m, the SH-ADD crossover in Hz.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "law", rename_all = "snake_case", deny_unknown_fields)]
pub enum LawSpec {
    /// A fixed design `(ks, cs)`.
    Passive {
        /// Spring \[N/m\].
        ks: f64,
        /// Damping \[N·s/m\].
        cs: f64,
    },
    /// The thesis' lookup table over the selected designs.
    LookupTable,
    /// Skyhook on-off on spring `ks` with damper `[c_min, c_max]`.
    SkyhookOnOff {
        /// Spring \[N/m\].
        ks: f64,
        /// Damper range \[N·s/m\].
        damper: [f64; 2],
    },
    /// Continuous skyhook with gain `c_sky`.
    SkyhookContinuous {
        /// Spring \[N/m\].
        ks: f64,
        /// Damper range \[N·s/m\].
        damper: [f64; 2],
        /// Skyhook gain \[N·s/m\].
        c_sky: f64,
    },
    /// Groundhook on-off.
    GroundhookOnOff {
        /// Spring \[N/m\].
        ks: f64,
        /// Damper range \[N·s/m\].
        damper: [f64; 2],
    },
    /// Hybrid skyhook–groundhook with gain `G` and blend `α`.
    Hybrid {
        /// Spring \[N/m\].
        ks: f64,
        /// Damper range \[N·s/m\].
        damper: [f64; 2],
        /// Gain `G` \[N·s/m\].
        gain: f64,
        /// Blend `α` in `[0, 1]`.
        alpha: f64,
    },
    /// Acceleration-driven damper (on-off).
    Add {
        /// Spring \[N/m\].
        ks: f64,
        /// Damper range \[N·s/m\].
        damper: [f64; 2],
    },
    /// Mixed skyhook–ADD (on-off) with crossover `f_c` \[Hz\].
    ShAdd {
        /// Spring \[N/m\].
        ks: f64,
        /// Damper range \[N·s/m\].
        damper: [f64; 2],
        /// Crossover \[Hz\].
        crossover_hz: f64,
    },
    /// Clipped LQR on the active problem.
    ClippedLqr {
        /// Spring \[N/m\].
        ks: f64,
        /// Damper range \[N·s/m\].
        damper: [f64; 2],
        /// Output weights and force weight.
        weights: LqrWeights,
    },
    /// Lookup-table stiffness with continuous-skyhook damping.
    LookupSkyhook {
        /// Damper range \[N·s/m\].
        damper: [f64; 2],
        /// Skyhook gain \[N·s/m\].
        c_sky: f64,
    },
}

/// What the lookup-table laws need from the thesis pipeline: the
/// controller's settings and thresholds (Tables 3-7/3-8) and the selected
/// designs A..D (Table 3-6).
#[derive(Debug, Clone, Copy)]
pub struct LookupParts {
    /// Appendix C's timing and count rules.
    pub settings: LookupSettings,
    /// Thresholds per state.
    pub thresholds: Thresholds,
    /// Designs of states 1..4.
    pub designs: [Suspension; 4],
}

impl LawSpec {
    /// The law's name in the experiment file.
    pub fn law_name(&self) -> &'static str {
        match self {
            LawSpec::Passive { .. } => "passive",
            LawSpec::LookupTable => "lookup_table",
            LawSpec::SkyhookOnOff { .. } => "skyhook_on_off",
            LawSpec::SkyhookContinuous { .. } => "skyhook_continuous",
            LawSpec::GroundhookOnOff { .. } => "groundhook_on_off",
            LawSpec::Hybrid { .. } => "hybrid",
            LawSpec::Add { .. } => "add",
            LawSpec::ShAdd { .. } => "sh_add",
            LawSpec::ClippedLqr { .. } => "clipped_lqr",
            LawSpec::LookupSkyhook { .. } => "lookup_skyhook",
        }
    }

    /// Whether the law needs the thesis' designs and thresholds.
    pub fn needs_lookup(&self) -> bool {
        matches!(self, LawSpec::LookupTable | LawSpec::LookupSkyhook { .. })
    }

    /// Whether the spring is fixed (every law but the lookup laws).
    pub fn fixed_spring(&self) -> bool {
        !self.needs_lookup()
    }

    /// Builds the law for `vehicle`; `lookup` must be given for the lookup
    /// laws. Every parameter is validated by the law's constructor, so the
    /// error names the offending symbol (`c_sky`, `c_max`, `lqr.q`, ...).
    pub fn build(
        &self,
        vehicle: &Vehicle,
        lookup: Option<&LookupParts>,
    ) -> Result<AnyLaw, ModelError> {
        let range = |d: &[f64; 2]| DamperRange::new(d[0], d[1]);
        let parts = || {
            lookup.ok_or_else(|| ModelError {
                quantity: "lookup-table inputs",
                symbol: "law",
                value: f64::NAN,
                unit: "",
                allowed: "a run of the thesis pipeline (selected designs and thresholds)".into(),
            })
        };
        Ok(match *self {
            LawSpec::Passive { ks, cs } => Passive::new(Suspension::new(ks, cs)?).into(),
            LawSpec::LookupTable => {
                let p = parts()?;
                let lut = LookupTable::new(p.settings, p.thresholds)?;
                LookupTableLaw::new(lut, p.designs).into()
            }
            LawSpec::SkyhookOnOff { ks, damper } => SkyhookOnOff::new(ks, range(&damper)?)?.into(),
            LawSpec::SkyhookContinuous { ks, damper, c_sky } => {
                SkyhookContinuous::new(ks, range(&damper)?, c_sky)?.into()
            }
            LawSpec::GroundhookOnOff { ks, damper } => {
                GroundhookOnOff::new(ks, range(&damper)?)?.into()
            }
            LawSpec::Hybrid {
                ks,
                damper,
                gain,
                alpha,
            } => Hybrid::new(ks, range(&damper)?, gain, alpha)?.into(),
            LawSpec::Add { ks, damper } => Add::new(ks, range(&damper)?)?.into(),
            LawSpec::ShAdd {
                ks,
                damper,
                crossover_hz,
            } => ShAdd::new(ks, range(&damper)?, crossover_hz)?.into(),
            LawSpec::ClippedLqr {
                ks,
                damper,
                weights,
            } => ClippedLqr::new(*vehicle, ks, range(&damper)?, weights)?.into(),
            LawSpec::LookupSkyhook { damper, c_sky } => {
                let p = parts()?;
                let lut = LookupTable::new(p.settings, p.thresholds)?;
                LookupSkyhook::new(lut, p.designs, range(&damper)?, c_sky)?.into()
            }
        })
    }

    /// Validates the parameters as [`LawSpec::build`] will, with stand-in
    /// lookup parts for the lookup laws (their own inputs are checked
    /// where they are made).
    pub fn validate(&self, vehicle: &Vehicle, settings: LookupSettings) -> Result<(), ModelError> {
        let stand_in = LookupParts {
            settings,
            thresholds: Thresholds::new([[3.0, 2.0, 1.0]; 4])?,
            designs: [Suspension::new(26400.0, 3000.0)?; 4],
        };
        self.build(vehicle, Some(&stand_in)).map(|_| ())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn car() -> Vehicle {
        Vehicle::new(400.0, 50.0, 250e3).unwrap()
    }

    #[test]
    fn specs_round_trip_and_build() {
        let d = [300.0, 3000.0];
        let specs = [
            LawSpec::Passive {
                ks: 20e3,
                cs: 1500.0,
            },
            LawSpec::SkyhookOnOff {
                ks: 20e3,
                damper: d,
            },
            LawSpec::SkyhookContinuous {
                ks: 20e3,
                damper: d,
                c_sky: 2500.0,
            },
            LawSpec::GroundhookOnOff {
                ks: 20e3,
                damper: d,
            },
            LawSpec::Hybrid {
                ks: 20e3,
                damper: d,
                gain: 2500.0,
                alpha: 0.5,
            },
            LawSpec::Add {
                ks: 20e3,
                damper: d,
            },
            LawSpec::ShAdd {
                ks: 20e3,
                damper: d,
                crossover_hz: 1.5,
            },
            LawSpec::ClippedLqr {
                ks: 20e3,
                damper: d,
                weights: LqrWeights::diagonal(1.0, 1e5, 0.0, 1e-6),
            },
        ];
        for s in specs {
            let json = serde_json::to_string(&s).unwrap();
            assert!(
                json.contains(&format!("\"law\":\"{}\"", s.law_name())),
                "{json}"
            );
            let back: LawSpec = serde_json::from_str(&json).unwrap();
            assert_eq!(back, s);
            assert!(s.build(&car(), None).is_ok(), "{}", s.law_name());
        }
    }

    #[test]
    fn lookup_laws_need_their_inputs() {
        let e = LawSpec::LookupTable.build(&car(), None).unwrap_err();
        assert!(e.to_string().contains("thesis pipeline"), "{e}");
        let s = LookupSettings::default();
        assert!(LawSpec::LookupTable.validate(&car(), s).is_ok());
        let bad = LawSpec::LookupSkyhook {
            damper: [300.0, 3000.0],
            c_sky: 0.0,
        };
        assert_eq!(bad.validate(&car(), s).unwrap_err().symbol, "c_sky");
    }

    #[test]
    fn bad_parameters_name_their_symbol() {
        let v = car();
        let sym = |s: LawSpec| s.build(&v, None).unwrap_err().symbol;
        assert_eq!(
            sym(LawSpec::SkyhookOnOff {
                ks: 20e3,
                damper: [3000.0, 300.0]
            }),
            "c_max"
        );
        assert_eq!(
            sym(LawSpec::ShAdd {
                ks: 20e3,
                damper: [300.0, 3000.0],
                crossover_hz: 0.0
            }),
            "crossover_hz"
        );
        assert_eq!(
            sym(LawSpec::ClippedLqr {
                ks: 20e3,
                damper: [300.0, 3000.0],
                weights: LqrWeights::diagonal(1.0, 1.0, 1.0, 0.0)
            }),
            "lqr.r"
        );
        assert_eq!(
            sym(LawSpec::ClippedLqr {
                ks: 20e3,
                damper: [300.0, 3000.0],
                weights: LqrWeights::diagonal(1.0, -1.0, 1.0, 1e-6)
            }),
            "lqr.q"
        );
    }
}
