//! A second, independent implementation of the thesis' count rule (§3.3,
//! Appendix C) as a road estimator, compiled for tests only: the estimator
//! that runs is [`super::table_rule::TableRule`], the controller's own state
//! machine; the tests below hold the two against each other and against
//! [`crate::controller::LookupTable`], sample for sample.
//!
//! At each sample `u` of the unsprung acceleration (100 Hz):
//!
//! 1. A moving window holds the last `W` (1002) samples.
//! 2. Once it is full, for each of the current state's thresholds
//!    `T_b` (`b` = C↔D, B↔C, A↔B) count the window samples with
//!    `|u| > T_b`; a count `>= K` (335) says "rougher than boundary `b`".
//! 3. After `P` (500) full-window samples, decide: state 1 if boundary C↔D
//!    said "rougher" on all `P` of them, else state 2 if B↔C did, else
//!    state 3 if A↔B did, else state 4; clear the period's tallies (not the
//!    window) and recount the window against the new state's thresholds.
//!
//! With hysteresis `h` a boundary the state has crossed counts against
//! `(1 - h) T_b`, one it has not against `(1 + h) T_b` (the controller
//! module's rule). Settings and thresholds are the controller's own types
//! and are validated by the same rules.
//!
//! A **missing** sample is skipped: the window, the counts and the deadband
//! period stay as they are (the thesis never sees one). The estimator has
//! no `S0` estimate: [`Estimate::s0`] is `None`.

use super::{Conditions, Estimate, RoadEstimator};
use crate::controller::{LookupSettings, LookupTable, Thresholds};
use crate::error::ModelError;
use std::collections::VecDeque;

/// The count-rule estimator (module doc).
#[derive(Debug, Clone)]
pub struct CountRule {
    settings: LookupSettings,
    thresholds: Thresholds,
    state: usize,
    window: VecDeque<f64>,
    above: [usize; 3],
    period: usize,
    rougher: [usize; 3],
    switches: usize,
}

impl CountRule {
    /// Builds the estimator; the settings are validated as for
    /// [`LookupTable::new`].
    pub fn new(settings: LookupSettings, thresholds: Thresholds) -> Result<Self, ModelError> {
        LookupTable::new(settings, thresholds)?;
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

    /// State changes so far.
    pub fn switches(&self) -> usize {
        self.switches
    }

    /// The current state's thresholds with hysteresis (module doc).
    fn limits(&self) -> [f64; 3] {
        let t = self.thresholds.0[self.state - 1];
        let h = self.settings.hysteresis;
        let mut out = [0.0; 3];
        for (b, o) in out.iter_mut().enumerate() {
            *o = if self.state <= b + 1 {
                t[b] * (1.0 - h)
            } else {
                t[b] * (1.0 + h)
            };
        }
        out
    }

    fn recount(&mut self) {
        let t = self.limits();
        self.above = [0; 3];
        for &u in &self.window {
            for (count, &thr) in self.above.iter_mut().zip(&t) {
                *count += usize::from(u.abs() > thr);
            }
        }
    }

    fn estimate_now(&self, decided: bool) -> Estimate {
        Estimate {
            state: self.state,
            class: None,
            s0: None,
            decided,
        }
    }
}

impl RoadEstimator for CountRule {
    fn sample_period(&self) -> f64 {
        1.0 / self.settings.sample_rate_hz
    }

    fn estimate(&self) -> Estimate {
        self.estimate_now(false)
    }

    fn provides_s0(&self) -> bool {
        false
    }

    fn update(&mut self, y: Option<f64>, _at: &Conditions) -> Estimate {
        let Some(u) = y else {
            return self.estimate_now(false);
        };
        let t = self.limits();
        let a = u.abs();
        self.window.push_back(u);
        for (count, &thr) in self.above.iter_mut().zip(&t) {
            *count += usize::from(a > thr);
        }
        if self.window.len() > self.settings.window
            && let Some(old) = self.window.pop_front()
        {
            for (count, &thr) in self.above.iter_mut().zip(&t) {
                *count -= usize::from(old.abs() > thr);
            }
        }
        if self.window.len() < self.settings.window {
            return self.estimate_now(false);
        }
        self.period += 1;
        for b in 0..3 {
            if self.above[b] >= self.settings.count_rule {
                self.rougher[b] += 1;
            }
        }
        if self.period < self.settings.deadband {
            return self.estimate_now(false);
        }
        let need = self.settings.deadband;
        let next = (0..3)
            .find(|&b| self.rougher[b] >= need)
            .map_or(4, |b| b + 1);
        self.period = 0;
        self.rougher = [0; 3];
        if next != self.state {
            self.state = next;
            self.switches += 1;
            self.recount();
        }
        self.estimate_now(true)
    }
}

#[cfg(test)]
mod tests {
    use super::super::policy::{EstimatorLaw, SpeedSchedule, Watch, closed_loop_history};
    use super::super::table_rule::TableRule;
    use super::super::testkit::{self, designs, vehicle};
    use super::*;
    use crate::closed_loop::run;
    use crate::hardware::Hardware;
    use crate::laws::{Law, LookupTableLaw};
    use crate::plant::QuarterCarPlant;
    use crate::road::{Band, Course, Segment, synthesize};
    use crate::sensors::SensorSpec;
    use crate::sim::{History, Outputs};
    use crate::thresholds::{Placement, derive};
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn thesis_thresholds(ms: f64) -> Thresholds {
        let v = vehicle(ms);
        Thresholds::new(derive(
            &v,
            &designs(),
            Placement::ClassBound,
            100.0 / 3.6,
            Band::THESIS,
        ))
        .unwrap()
    }

    /// A long random signal with class changes: Gaussian samples whose
    /// standard deviation jumps every 15–90 s among levels spread over and
    /// between the classes (including levels close to the thresholds, where
    /// the rule flips), 2 hours at 100 Hz.
    fn random_signal(t: &Thresholds, seed: u64) -> Vec<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let base = t.0[2];
        let mut levels = vec![];
        for b in base {
            for f in [0.55, 0.95, 1.0, 1.05, 1.5] {
                levels.push(b * f);
            }
        }
        levels.push(base[0] * 2.5);
        let mut out = Vec::with_capacity(720_000);
        while out.len() < 720_000 {
            let sigma = levels[rng.random_range(0..levels.len())];
            let len = rng.random_range(1500..9000);
            for _ in 0..len {
                let u1 = 1.0 - rng.random::<f64>();
                let u2 = rng.random::<f64>();
                out.push(sigma * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos());
            }
        }
        out
    }

    /// The must-show equivalence: fed the same samples, `CountRule`,
    /// `LookupTable` and the estimator that runs (`TableRule`, the
    /// controller's state machine) give the same state (and `TableRule` the
    /// same estimate as `CountRule`) at every one of 720,000 samples,
    /// without and with hysteresis and from every initial state, and the
    /// signal makes them switch often (so the check has teeth).
    #[test]
    fn reproduces_lookup_table_sample_for_sample() {
        let t = thesis_thresholds(504.5);
        let at = testkit::conditions(504.5, 0, 100.0);
        for (seed, h) in [(1u64, 0.0), (2, 0.1), (3, 0.25)] {
            let u = random_signal(&t, seed);
            for initial_state in 1..=4 {
                let s = LookupSettings {
                    hysteresis: h,
                    initial_state,
                    ..Default::default()
                };
                let mut lut = LookupTable::new(s, t).unwrap();
                let mut est = CountRule::new(s, t).unwrap();
                let mut prod = TableRule::new(s, t).unwrap();
                for (i, &x) in u.iter().enumerate() {
                    let a = lut.update(&Outputs {
                        unsprung_accel: x,
                        ..Default::default()
                    });
                    let e = est.update(Some(x), &at);
                    assert_eq!(a, e.state, "sample {i}, h {h}, start {initial_state}");
                    assert_eq!(
                        prod.update(Some(x), &at),
                        e,
                        "sample {i}, h {h}, start {initial_state}"
                    );
                }
                assert_eq!(lut.switches(), est.switches());
                assert_eq!(prod.switches(), est.switches());
                assert!(est.switches() > 40, "only {} switches", est.switches());
            }
        }
    }

    /// Missing samples are skipped: interleaving `None`s into the estimator
    /// that runs (`TableRule`) leaves the estimates of the delivered samples
    /// those of `CountRule` fed without gaps.
    #[test]
    fn missing_samples_are_skipped() {
        let t = thesis_thresholds(504.5);
        let at = testkit::conditions(504.5, 0, 100.0);
        let u = random_signal(&t, 9);
        let mut a = CountRule::new(LookupSettings::default(), t).unwrap();
        let mut b = TableRule::new(LookupSettings::default(), t).unwrap();
        for (i, &x) in u.iter().take(200_000).enumerate() {
            if i % 7 == 3 {
                let e = b.update(None, &at);
                assert!(!e.decided);
            }
            assert_eq!(a.update(Some(x), &at), b.update(Some(x), &at));
        }
    }

    /// Closed loop through the simulator: `EstimatorLaw(TableRule)` with
    /// an ideal sensor against the lookup-table law on a course that
    /// visits A, D, C and B at two speeds, without and with hysteresis and
    /// with a 2 s stiffness lag: identical state histories and bit-identical
    /// stiffnesses and accelerations at every one of 160,000 steps.
    #[test]
    fn closed_loop_matches_switched_lookup_table() {
        let v = vehicle(454.5);
        let t = thesis_thresholds(454.5);
        let course = Course {
            segments: vec![
                Segment::new(4e-6, 100.0, 40.0).unwrap(),
                Segment::new(256e-6, 100.0, 40.0).unwrap(),
                Segment::new(64e-6, 60.0, 40.0).unwrap(),
                Segment::new(16e-6, 100.0, 40.0).unwrap(),
            ],
        };
        let p = synthesize(&course, 1e-3, Band::THESIS, 4).unwrap();
        for (h, lag) in [(0.0, None), (0.1, None), (0.0, Some(2.0))] {
            let s = LookupSettings {
                hysteresis: h,
                ..Default::default()
            };
            let lut = LookupTable::new(s, t).unwrap();
            let mut law = LookupTableLaw::new(lut.clone(), designs()).with_stiffness_lag(lag);
            let mut plant = QuarterCarPlant::new(v, &law.designs(), p.dt).unwrap();
            let mut reference = History::with_capacity(p.dt, p.steps());
            run(&mut plant, &p, &mut law, &Hardware::IDEAL, |_, s| {
                reference.push(&s.signals.outputs, s.applied.design() as u8 + 1, s.ks)
            })
            .unwrap();
            let est = TableRule::new(s, t).unwrap();
            let speeds = SpeedSchedule::from_course(&course, &p).unwrap();
            let watch = Watch::new(est, SensorSpec::default(), 7, v, speeds, 1e-3).unwrap();
            let mut pol = EstimatorLaw::new(watch, designs(), 1e-3)
                .unwrap()
                .with_stiffness_lag(lag)
                .unwrap();
            let h2 = closed_loop_history(&v, &p, &mut pol).unwrap();
            assert_eq!(reference.state, h2.state);
            assert!(
                reference
                    .ks
                    .iter()
                    .zip(&h2.ks)
                    .all(|(a, b)| a.to_bits() == b.to_bits())
            );
            if lag.is_some() {
                // The lag is really in force: some sample runs between designs.
                let ends: Vec<f64> = designs().iter().map(|d| d.ks()).collect();
                assert!(h2.ks.iter().any(|k| !ends.contains(k)));
            }
            assert!(
                reference
                    .unsprung_accel
                    .iter()
                    .zip(&h2.unsprung_accel)
                    .all(|(a, b)| a.to_bits() == b.to_bits())
            );
            let visited: std::collections::BTreeSet<u8> = h2.state.iter().copied().collect();
            assert!(visited.len() >= 3, "states visited {visited:?}");
            assert_eq!(
                law.controller.switches(),
                pol.watch().estimator().switches()
            );
        }
    }
}
