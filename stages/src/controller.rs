//! The lookup-table controller of the thesis (§3.3, Appendix C). Every
//! other controller is a [`crate::laws::Law`]; the lookup table is one too
//! ([`crate::laws::LookupTableLaw`]), which runs it in the one loop with
//! the thesis' optional stiffness lag ([`StiffnessLag`]).
//!
//! Semantics (reading notes §5), at a sample rate of 100 Hz on the unsprung
//! acceleration `u`:
//!
//! 1. A moving window holds the last `window` (1002) samples of `u`.
//! 2. Once the window is full, at every sample and for each of the current
//!    state's three thresholds (C↔D, B↔C, A↔B) count the window's samples
//!    with `|u| > threshold`. A count `>= count_rule` (335, ≈ 1/3 of the
//!    window: `P(|u| > σ) ≈ 0.32` for Gaussian `u`) says "rougher than that
//!    boundary".
//! 3. Temporal deadband: after `deadband` (500) such samples, decide: if the
//!    C↔D count said "rougher" on at least `deadband` of them → state 1
//!    (class D design); else the same for B↔C → state 2; else A↔B → state 3;
//!    else state 4 (class A design). Then clear the counting history (the
//!    window itself is kept) and start over.
//!
//! States are 1 = D, 2 = C, 3 = B, 4 = A; the controller starts in state 3.
//! The window is updated incrementally: the per-threshold counts change by
//! at most one per sample, and are recounted only when the state (and with
//! it the thresholds) changes.
//!
//! **Hysteresis** (optional, beyond the thesis: its "statistical deadband"
//! future work). With `hysteresis = h > 0` a boundary the current state has
//! not crossed counts against `(1 + h) ·` its threshold and a boundary it
//! has crossed against `(1 - h) ·` its threshold, so a road hovering at a
//! boundary no longer flips the state back and forth. `h = 0` is the thesis.
//!
//! The thesis switches `(ks, cs)` instantly. The pneumatic spring is slow, so
//! the lookup-table law can give the stiffness a first-order lag
//! ([`StiffnessLag`], time constant `tau` \[s\], updated at the controller
//! rate); damping still switches at once.

use crate::error::{ModelError, positive};
use crate::sim::Outputs;
use crate::vehicle::Suspension;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// Settings of the lookup-table controller (defaults are Appendix C's).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LookupSettings {
    /// Sample rate of the unsprung acceleration \[Hz\] (100).
    pub sample_rate_hz: f64,
    /// Window length in samples (1002).
    pub window: usize,
    /// Count of window samples above a threshold that says "rougher" (335).
    pub count_rule: usize,
    /// Samples per deadband decision (500).
    pub deadband: usize,
    /// Initial state, 1..=4 (3).
    pub initial_state: usize,
    /// Relative hysteresis on the thresholds, in [0, 1) (0: the thesis).
    pub hysteresis: f64,
}

impl Default for LookupSettings {
    fn default() -> Self {
        Self {
            sample_rate_hz: 100.0,
            window: 1002,
            count_rule: 335,
            deadband: 500,
            initial_state: 3,
            hysteresis: 0.0,
        }
    }
}

/// Thresholds \[m/s²\] per state: `t[state-1] = [C↔D, B↔C, A↔B]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Thresholds(pub [[f64; 3]; 4]);

impl Thresholds {
    /// Validates every threshold finite and > 0 and decreasing within a
    /// state (C↔D > B↔C > A↔B).
    pub fn new(t: [[f64; 3]; 4]) -> Result<Self, ModelError> {
        for row in &t {
            for &v in row {
                positive("controller threshold", "thresholds", v, "m/s^2")?;
            }
            if !(row[0] > row[1] && row[1] > row[2]) {
                return Err(ModelError {
                    quantity: "controller thresholds of a state",
                    symbol: "thresholds",
                    value: row[1],
                    unit: "m/s^2",
                    allowed: "strictly decreasing from C<->D to A<->B".into(),
                });
            }
        }
        Ok(Self(t))
    }
}

/// The lookup-table controller (module doc).
#[derive(Debug, Clone)]
pub struct LookupTable {
    settings: LookupSettings,
    thresholds: Thresholds,
    state: usize,
    window: VecDeque<f64>,
    /// Window samples above each of the current state's thresholds.
    above: [usize; 3],
    /// Samples in the current deadband period, and how many said "rougher"
    /// per boundary.
    period: usize,
    rougher: [usize; 3],
    switches: usize,
}

impl LookupTable {
    /// Builds the controller; settings are validated.
    pub fn new(settings: LookupSettings, thresholds: Thresholds) -> Result<Self, ModelError> {
        positive(
            "controller sample rate",
            "sample_rate_hz",
            settings.sample_rate_hz,
            "Hz",
        )?;
        let count =
            |name: &'static str, v: usize, lo: usize, hi: usize| -> Result<(), ModelError> {
                if v < lo || v > hi {
                    Err(ModelError {
                        quantity: "controller setting",
                        symbol: name,
                        value: v as f64,
                        unit: "samples",
                        allowed: format!("an integer in [{lo}, {hi}]"),
                    })
                } else {
                    Ok(())
                }
            };
        count("window", settings.window, 2, 10_000_000)?;
        count("count_rule", settings.count_rule, 1, settings.window)?;
        count("deadband", settings.deadband, 1, 10_000_000)?;
        count("initial_state", settings.initial_state, 1, 4)?;
        if !(0.0..1.0).contains(&settings.hysteresis) {
            return Err(ModelError {
                quantity: "controller hysteresis",
                symbol: "hysteresis",
                value: settings.hysteresis,
                unit: "",
                allowed: "a number in [0, 1)".into(),
            });
        }
        Ok(Self {
            settings,
            thresholds,
            state: settings.initial_state,
            window: VecDeque::with_capacity(settings.window + 1),
            above: [0; 3],
            period: 0,
            rougher: [0; 3],
            switches: 0,
        })
    }

    /// Number of state changes so far.
    pub fn switches(&self) -> usize {
        self.switches
    }

    /// The current state's thresholds with hysteresis applied: boundary `b`
    /// (0 = C↔D, 1 = B↔C, 2 = A↔B) is crossed when `state <= b + 1`.
    fn thr(&self) -> [f64; 3] {
        let t = self.thresholds.0[self.state - 1];
        let h = self.settings.hysteresis;
        std::array::from_fn(|b| {
            if self.state <= b + 1 {
                t[b] * (1.0 - h)
            } else {
                t[b] * (1.0 + h)
            }
        })
    }

    fn recount(&mut self) {
        let t = self.thr();
        self.above = [0; 3];
        for &u in &self.window {
            for (count, thr) in self.above.iter_mut().zip(t) {
                *count += (u.abs() > thr) as usize;
            }
        }
    }

    /// The Appendix C state machine, the one implementation of it (the
    /// controller, [`crate::laws::LookupTableLaw`] and the road estimator
    /// [`crate::estimators::table_rule::TableRule`] all step it): feeds one
    /// unsprung-acceleration sample `u` \[m/s²\] and returns whether the
    /// state was decided at this sample (the end of a deadband period; the
    /// state may be unchanged). The new state is [`LookupTable::current`].
    pub fn push(&mut self, u: f64) -> bool {
        let t = self.thr();
        self.window.push_back(u);
        for (count, thr) in self.above.iter_mut().zip(t) {
            *count += (u.abs() > thr) as usize;
        }
        if self.window.len() > self.settings.window {
            let old = self.window.pop_front().unwrap_or(0.0);
            for (count, thr) in self.above.iter_mut().zip(t) {
                *count -= (old.abs() > thr) as usize;
            }
        }
        if self.window.len() < self.settings.window {
            return false;
        }
        self.period += 1;
        for b in 0..3 {
            self.rougher[b] += (self.above[b] >= self.settings.count_rule) as usize;
        }
        if self.period < self.settings.deadband {
            return false;
        }
        let need = self.settings.deadband;
        let next = if self.rougher[0] >= need {
            1
        } else if self.rougher[1] >= need {
            2
        } else if self.rougher[2] >= need {
            3
        } else {
            4
        };
        self.period = 0;
        self.rougher = [0; 3];
        if next != self.state {
            self.state = next;
            self.switches += 1;
            self.recount();
        }
        true
    }

    /// The current state, 1 = class D design … 4 = class A.
    pub fn current(&self) -> usize {
        self.state
    }

    /// The settings it was built with.
    pub fn settings(&self) -> &LookupSettings {
        &self.settings
    }
}

impl LookupTable {
    /// Sample period \[s\]: the controller samples the car's outputs at its
    /// own rate.
    pub fn sample_period(&self) -> f64 {
        1.0 / self.settings.sample_rate_hz
    }

    /// The commanded state (1 = class D design … 4 = class A).
    pub fn state(&self) -> usize {
        self.state
    }

    /// Feeds one sample of the outputs (the unsprung acceleration is what
    /// the table reads); returns the commanded state after it.
    pub fn update(&mut self, out: &Outputs) -> usize {
        self.push(out.unsprung_accel);
        self.state
    }
}

/// The stiffness in force under an optional first-order lag towards the
/// target design's stiffness, updated once per controller sample:
/// `k⁺ = k + α (k_target − k)`, `α = 1 − exp(−T/τ)` with `T` the
/// controller's sample period and `τ` the time constant \[s\] (the exact
/// zero-order-hold step of `τ k̇ = k_target − k`). Within 0.5 N/m of the
/// target the stiffness snaps to it, so the set of distinct settings (and
/// the discretisation cache) stays finite. Without a lag the target applies
/// at once. Shared by the lookup-table law
/// ([`crate::laws::LookupTableLaw::with_stiffness_lag`]) and the road
/// estimators' closed loop ([`crate::estimators::policy::EstimatorLaw`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffnessLag {
    alpha: Option<f64>,
    ks_now: f64,
}

impl StiffnessLag {
    /// Starts at `ks0` \[N/m\]; `tick` is the controller's sample period
    /// \[s\], `stiffness_lag_s` the optional time constant \[s\].
    pub fn new(ks0: f64, tick: f64, stiffness_lag_s: Option<f64>) -> Result<Self, ModelError> {
        let alpha = match stiffness_lag_s {
            Some(tau) => {
                positive("stiffness lag time constant", "stiffness_lag_s", tau, "s")?;
                Some(1.0 - (-tick / tau).exp())
            }
            None => None,
        };
        Ok(Self { alpha, ks_now: ks0 })
    }

    /// One controller sample towards `target` \[N/m\]; returns the
    /// stiffness in force.
    pub fn step(&mut self, target: f64) -> f64 {
        self.ks_now = match self.alpha {
            None => target,
            Some(alpha) => {
                let next = self.ks_now + alpha * (target - self.ks_now);
                if (next - target).abs() < 0.5 {
                    target
                } else {
                    next
                }
            }
        };
        self.ks_now
    }

    /// The stiffness in force \[N/m\].
    pub fn ks(&self) -> f64 {
        self.ks_now
    }

    /// Whether the stiffness lags (a time constant was given).
    pub fn lags(&self) -> bool {
        self.alpha.is_some()
    }

    /// The setting in force: the lagged stiffness with `target`'s damping
    /// (the damper switches at once).
    pub fn setting(&self, target: Suspension) -> Suspension {
        Suspension::new(self.ks_now, target.cs()).unwrap_or(target)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::laws::testkit::switching_thresholds as thresholds;

    fn feed(c: &mut LookupTable, amp: f64, n: usize) -> Vec<usize> {
        // A deterministic signal whose |u| exceeds `amp` on exactly half the
        // samples: alternate 2·amp and 0.
        (0..n)
            .map(|i| {
                let u = if i % 2 == 0 { 2.0 * amp } else { 0.0 };
                c.update(&Outputs {
                    unsprung_accel: u,
                    ..Default::default()
                })
            })
            .collect()
    }

    /// Timing of Appendix C: no decision before the window (1002) and one
    /// deadband (500) are full; then the state follows the roughest
    /// boundary that holds on every sample of the period.
    #[test]
    fn decides_after_window_and_deadband() {
        let mut c = LookupTable::new(LookupSettings::default(), thresholds()).unwrap();
        // |u| = 2·16 = 32 on half the samples: above every state-3 threshold
        // on 501 of 1002 samples ≥ 335 → state 1 after 1002 + 500 - 1 samples.
        let s = feed(&mut c, 16.0, 1600);
        assert!(s[..1500].iter().all(|&x| x == 3));
        assert_eq!(s[1501], 1);
        assert_eq!(c.switches(), 1);
    }

    #[test]
    fn quiet_signal_goes_to_state_4() {
        let mut c = LookupTable::new(LookupSettings::default(), thresholds()).unwrap();
        let s = feed(&mut c, 0.1, 1600);
        assert_eq!(*s.last().unwrap(), 4);
    }

    /// Exactly at the count rule: 335 of 1002 above → "rougher"; 334 → not.
    #[test]
    fn count_rule_is_inclusive() {
        for (above, expect) in [(335usize, 3usize), (334, 4)] {
            let mut c = LookupTable::new(LookupSettings::default(), thresholds()).unwrap();
            let mut last = 0;
            for i in 0..1501 {
                // a periodic pattern with exactly `above` large samples per 1002
                let u = if (i % 1002) < above { 5.0 } else { 0.0 };
                last = c.update(&Outputs {
                    unsprung_accel: u,
                    ..Default::default()
                });
            }
            // In state 3, A<->B = 3.75 < 5 < B<->C: only the A<->B count can say rougher.
            assert_eq!(last, expect, "above = {above}");
        }
    }

    /// Hysteresis: a signal just above the B↔C boundary of state 3 moves
    /// the thesis' controller (h = 0) to state 2, but not one with h = 0.1;
    /// and in state 2 a signal just below that boundary keeps h = 0.1 in
    /// state 2 while h = 0 drops back to 3.
    #[test]
    fn hysteresis_holds_the_state_near_a_boundary() {
        let run = |h: f64, start: usize, amp: f64| {
            let s = LookupSettings {
                hysteresis: h,
                initial_state: start,
                ..Default::default()
            };
            let mut c = LookupTable::new(s, thresholds()).unwrap();
            *feed(&mut c, amp, 1600).last().unwrap()
        };
        // feed() puts 2·amp on half the samples; state 3's B<->C is 7.5,
        // state 2's is 8.0.
        assert_eq!(run(0.0, 3, 7.6 / 2.0), 2);
        assert_eq!(run(0.1, 3, 7.6 / 2.0), 3);
        assert_eq!(run(0.0, 2, 7.9 / 2.0), 3);
        assert_eq!(run(0.1, 2, 7.9 / 2.0), 2);
        let bad = LookupSettings {
            hysteresis: 1.5,
            ..Default::default()
        };
        assert!(LookupTable::new(bad, thresholds()).is_err());
    }

    #[test]
    fn rejects_bad_settings() {
        let s = LookupSettings {
            initial_state: 5,
            ..Default::default()
        };
        assert!(LookupTable::new(s, thresholds()).is_err());
        assert!(Thresholds::new([[1.0, 2.0, 3.0]; 4]).is_err());
    }
}
