//! Hysteresis and a minimum dwell around any road estimator.
//!
//! [`Filtered`] passes every sample to the inner estimator and keeps its own
//! output state. At each of the inner estimator's decisions it proposes
//!
//! - with hysteresis `h > 0`: the state of the inner `S0` estimate seen from
//!   the filter's current state, boundaries moved to `(1 ∓ h)` times the
//!   class bounds ([`super::state_of_s0`], the rule the thesis' controller
//!   applies to its thresholds, here on the roughness itself); the adjusted
//!   bounds stay ordered for `h < 0.6` (`4 (1 - h) > 1 + h`, the class
//!   bounds being a factor 4 apart);
//! - otherwise: the inner estimator's state;
//!
//! and switches to the proposal only if at least `min_dwell_s` seconds
//! (counted in samples, delivered or missing) have passed since its last
//! switch. The initial state has no dwell.
//!
//! An estimator without an `S0` estimate ([`super::table_rule::TableRule`])
//! takes a dwell but no hysteresis here: its own `hysteresis` setting is
//! the thesis-style one on thresholds, and asking for both is rejected.
//! The inner estimator is not told the filtered state: the filter changes
//! what is applied, not how the road is read.
//!
//! A minimum dwell much longer than the body period also keeps the switched
//! system stable (average dwell time: J. P. Hespanha, A. S. Morse (1999),
//! "Stability of switched systems with average dwell-time", *Proc. 38th
//! IEEE CDC*, 2655–2660).

use super::{Conditions, Estimate, RoadEstimator, state_of_s0};
use crate::error::{ModelError, non_negative};
use serde::{Deserialize, Serialize};

/// Options of [`Filtered`] (defaults: none).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct FilterSettings {
    /// Relative hysteresis on the class bounds, in [0, 0.6).
    pub hysteresis: f64,
    /// Minimum time between switches \[s\] (>= 0).
    pub min_dwell_s: f64,
}

/// An estimator with hysteresis and dwell (module doc).
#[derive(Debug, Clone)]
pub struct Filtered<E: RoadEstimator> {
    inner: E,
    settings: FilterSettings,
    dwell: usize,
    since: usize,
    state: usize,
    switches: usize,
}

impl<E: RoadEstimator> Filtered<E> {
    /// Wraps `inner`; validates the settings against it.
    pub fn new(inner: E, settings: FilterSettings) -> Result<Self, ModelError> {
        let h = settings.hysteresis;
        if !(0.0..0.6).contains(&h) {
            return Err(ModelError {
                quantity: "estimator hysteresis",
                symbol: "hysteresis",
                value: h,
                unit: "",
                allowed: "a number in [0, 0.6)".into(),
            });
        }
        if h > 0.0 && !inner.provides_s0() {
            return Err(ModelError {
                quantity: "estimator hysteresis",
                symbol: "hysteresis",
                value: h,
                unit: "",
                allowed: "0 for an estimator without an S0 estimate (the count rule has its own \
                          hysteresis setting)"
                    .into(),
            });
        }
        let dwell_s = non_negative("minimum dwell", "min_dwell_s", settings.min_dwell_s, "s")?;
        let dwell = (dwell_s / inner.sample_period() - 1e-9).ceil().max(0.0) as usize;
        let state = inner.estimate().state;
        Ok(Self {
            inner,
            settings,
            dwell,
            since: usize::MAX / 2,
            state,
            switches: 0,
        })
    }

    /// The wrapped estimator.
    pub fn inner(&self) -> &E {
        &self.inner
    }

    /// Switches of the filtered state so far.
    pub fn switches(&self) -> usize {
        self.switches
    }

    /// The dwell in samples.
    pub fn dwell_samples(&self) -> usize {
        self.dwell
    }
}

impl<E: RoadEstimator> RoadEstimator for Filtered<E> {
    fn sample_period(&self) -> f64 {
        self.inner.sample_period()
    }

    fn provides_s0(&self) -> bool {
        self.inner.provides_s0()
    }

    fn estimate(&self) -> Estimate {
        Estimate {
            state: self.state,
            decided: false,
            ..self.inner.estimate()
        }
    }

    fn update(&mut self, y: Option<f64>, at: &Conditions) -> Estimate {
        let e = self.inner.update(y, at);
        self.since = self.since.saturating_add(1);
        if e.decided {
            let h = self.settings.hysteresis;
            let proposed = match e.s0 {
                Some(s0) if h > 0.0 => state_of_s0(s0, self.state, h),
                _ => e.state,
            };
            if proposed != self.state && self.since >= self.dwell {
                self.state = proposed;
                self.since = 0;
                self.switches += 1;
            }
        }
        Estimate {
            state: self.state,
            ..e
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::count_rule::CountRule;
    use super::super::rms_corrected::{RmsCorrected, RmsCorrectedSettings};
    use super::super::testkit::{conditions, run, unsprung};
    use super::*;
    use crate::controller::{LookupSettings, Thresholds};
    use crate::road::RoadClass;
    use crate::sensors::SensorSpec;

    /// Replays a list of `S0` values, one decision per sample.
    struct Script(Vec<f64>, usize);
    impl RoadEstimator for Script {
        fn sample_period(&self) -> f64 {
            0.01
        }
        fn estimate(&self) -> Estimate {
            Estimate {
                state: 3,
                class: None,
                s0: None,
                decided: false,
            }
        }
        fn update(&mut self, _y: Option<f64>, _at: &Conditions) -> Estimate {
            let s0 = self.0[self.1 % self.0.len()];
            self.1 += 1;
            Estimate {
                state: state_of_s0(s0, 3, 0.0),
                class: Some(RoadClass::of(s0)),
                s0: Some(s0),
                decided: true,
            }
        }
    }

    fn switches(settings: FilterSettings, script: Vec<f64>, n: usize) -> (usize, Vec<usize>) {
        let at = conditions(504.5, 2, 100.0);
        let mut f = Filtered::new(Script(script, 0), settings).unwrap();
        let states = (0..n).map(|_| f.update(Some(0.0), &at).state).collect();
        (f.switches(), states)
    }

    /// A roughness alternating 5 % either side of the B↔C bound flips the
    /// bare estimator at every decision; with `h = 0.1` it stays in state 3
    /// throughout (the bound counts at 1.1 × 32e-6 from there).
    #[test]
    fn hysteresis_stops_flipping_at_a_bound() {
        let script = vec![1.05 * 32e-6, 0.95 * 32e-6];
        let (bare, _) = switches(FilterSettings::default(), script.clone(), 1000);
        assert_eq!(bare, 1000);
        let (held, states) = switches(
            FilterSettings {
                hysteresis: 0.1,
                ..Default::default()
            },
            script,
            1000,
        );
        assert_eq!(held, 0);
        assert!(states.iter().all(|&s| s == 3));
    }

    /// A dwell of 2 s at 100 Hz on a proposal that alternates every sample:
    /// switches at samples 0, 201, 402, 603, 804 (the first sample after the
    /// dwell whose proposal differs), never closer than 200 samples.
    #[test]
    fn dwell_spaces_switches() {
        let (n, states) = switches(
            FilterSettings {
                min_dwell_s: 2.0,
                ..Default::default()
            },
            vec![1.05 * 32e-6, 0.95 * 32e-6],
            1000,
        );
        assert_eq!(n, 5);
        let changes: Vec<usize> = (1..states.len())
            .filter(|&i| states[i] != states[i - 1])
            .collect();
        assert!(
            changes.windows(2).all(|w| w[1] - w[0] >= 200),
            "{changes:?}"
        );
    }

    /// On a road exactly at the B↔C bound (32e-6, open loop, B design,
    /// decisions every second) the bare RMS-corrected estimator flips often;
    /// `h = 0.25` (≈ 3 standard deviations of the 10 s estimate) switches at
    /// most twice in 300 s.
    #[test]
    fn hysteresis_on_a_real_signal() {
        let at = conditions(454.5, 2, 100.0);
        let u = unsprung(&at, 32e-6, 300.0, 21);
        let s = RmsCorrectedSettings {
            decision_period: 100,
            ..Default::default()
        };
        let count = |h: f64| {
            let mut f = Filtered::new(
                RmsCorrected::new(s).unwrap(),
                FilterSettings {
                    hysteresis: h,
                    ..Default::default()
                },
            )
            .unwrap();
            run(&mut f, &at, &u, SensorSpec::default(), 0);
            f.switches()
        };
        let (bare, held) = (count(0.0), count(0.25));
        assert!(bare >= 20, "bare {bare}");
        assert!(held <= 2, "held {held}");
    }

    #[test]
    fn rejects_bad_settings() {
        let inner = || RmsCorrected::new(RmsCorrectedSettings::default()).unwrap();
        let e = Filtered::new(
            inner(),
            FilterSettings {
                min_dwell_s: -1.0,
                ..Default::default()
            },
        )
        .unwrap_err();
        assert_eq!(e.symbol, "min_dwell_s");
        assert!(e.to_string().contains("-1 s"), "{e}");
        let e = Filtered::new(
            inner(),
            FilterSettings {
                hysteresis: 0.6,
                ..Default::default()
            },
        )
        .unwrap_err();
        assert_eq!(e.symbol, "hysteresis");
        let t = Thresholds::new([[20.0, 10.0, 5.0]; 4]).unwrap();
        let cr = CountRule::new(LookupSettings::default(), t).unwrap();
        let e = Filtered::new(
            cr.clone(),
            FilterSettings {
                hysteresis: 0.1,
                ..Default::default()
            },
        )
        .unwrap_err();
        assert_eq!(e.symbol, "hysteresis");
        assert!(
            Filtered::new(
                cr,
                FilterSettings {
                    min_dwell_s: 10.0,
                    ..Default::default()
                }
            )
            .is_ok()
        );
    }
}
