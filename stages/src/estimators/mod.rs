//! Road estimators: from the measured unsprung acceleration to a road class
//! (a controller state) and, where the method has one, an estimate of the
//! ISO 8608 roughness `S0` itself.
//!
//! Every estimator implements [`RoadEstimator`]: it is fed one sensor sample
//! at a time ([`crate::sensors::Sensor`] output, `None` for a missing
//! sample) together with the [`Conditions`] the car is in at that instant
//! (vehicle, suspension in force, speed), and returns an [`Estimate`].
//!
//! | estimator | file | what it reads | source |
//! |---|---|---|---|
//! | [`table_rule::TableRule`] | `table_rule.rs` | counts of `|u|` above per-state thresholds (the controller's own state machine) | thesis §3.3, Appendix C |
//! | [`rms_corrected::RmsCorrected`] | `rms_corrected.rs` | windowed mean square ÷ model gain at the current design, speed, mass | linear random vibration (Newland 1993, ch. 7) |
//! | [`psd_fit::PsdFit`] | `psd_fit.rs` | Welch periodogram ÷ model FRF, bin by bin, fitted to the ISO 8608 shape | González et al. 2008; Whittle 1953; Welch 1967 |
//!
//! [`filtered::Filtered`] adds hysteresis (on `S0`) and a minimum dwell to
//! any of them; [`policy::EstimatorLaw`] closes the loop as a law of
//! [`crate::closed_loop::run`], and [`policy::Watch`] observes an open-loop
//! run.
//!
//! **States** are the controller's: 1 = class D design, 2 = C, 3 = B,
//! 4 = A ([`crate::controller`]). A roughness estimate maps to a state
//! through the ISO 8608 class of `S0` ([`RoadClass::of`]): A → 4, B → 3,
//! C → 2, D and rougher → 1, i.e. the boundaries C↔D, B↔C and A↔B sit at
//! the class bounds [`CLASS_BOUNDS`] = 128, 32 and 8 × 1e-6 m³.

/// A second implementation of the count rule, for tests only (module doc of
/// [`table_rule`]).
#[cfg(test)]
pub mod count_rule;
pub mod filtered;
pub mod policy;
pub mod psd_fit;
pub mod rms_corrected;
pub mod table_rule;

use crate::error::ModelError;
use crate::road::RoadClass;
use crate::vehicle::{Suspension, Vehicle};

/// `S0` \[m³\] at the boundaries `[C↔D, B↔C, A↔B]`: the ISO 8608 lower
/// bounds of classes D, C and B.
pub const CLASS_BOUNDS: [f64; 3] = [128e-6, 32e-6, 8e-6];

/// What the car is doing while a sample is taken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conditions {
    /// Masses and tire (the sprung mass as currently loaded).
    pub vehicle: Vehicle,
    /// The suspension setting in force when the sample was taken.
    pub suspension: Suspension,
    /// Forward speed \[m/s\].
    pub speed: f64,
}

/// An estimator's output after a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Controller state, 1 = D … 4 = A.
    pub state: usize,
    /// ISO class of the roughness estimate, where there is one.
    pub class: Option<RoadClass>,
    /// Roughness estimate `S0` \[m³\], where the method has one (after its
    /// window has filled).
    pub s0: Option<f64>,
    /// Whether the state was (re)decided at this sample.
    pub decided: bool,
}

/// A road estimator (module doc).
pub trait RoadEstimator {
    /// Sample period it expects \[s\].
    fn sample_period(&self) -> f64;
    /// The latest estimate (with `decided = false`).
    fn estimate(&self) -> Estimate;
    /// Feeds one sample \[m/s²\] (`None`: missing) taken under `at`.
    fn update(&mut self, y: Option<f64>, at: &Conditions) -> Estimate;
    /// Whether [`Estimate::s0`] is ever set (true unless overridden).
    fn provides_s0(&self) -> bool {
        true
    }
}

impl<E: RoadEstimator + ?Sized> RoadEstimator for Box<E> {
    fn sample_period(&self) -> f64 {
        (**self).sample_period()
    }
    fn estimate(&self) -> Estimate {
        (**self).estimate()
    }
    fn update(&mut self, y: Option<f64>, at: &Conditions) -> Estimate {
        (**self).update(y, at)
    }
    fn provides_s0(&self) -> bool {
        (**self).provides_s0()
    }
}

/// Controller state of an ISO class: A → 4, B → 3, C → 2, D..H → 1.
pub fn state_of_class(c: RoadClass) -> usize {
    match c {
        RoadClass::A => 4,
        RoadClass::B => 3,
        RoadClass::C => 2,
        _ => 1,
    }
}

/// State for a roughness `s0` \[m³\] seen from state `current`, with
/// relative hysteresis `h` on the class bounds: boundary `b` (0 = C↔D,
/// 1 = B↔C, 2 = A↔B) counts at `(1 - h) · CLASS_BOUNDS[b]` if `current` is
/// already on its rough side (`current <= b + 1`) and at
/// `(1 + h) · CLASS_BOUNDS[b]` otherwise, the rule
/// [`crate::controller::LookupTable`] applies to its thresholds. `h = 0`
/// gives `state_of_class(RoadClass::of(s0))` except exactly on a bound
/// (where this rule says "not rougher").
pub fn state_of_s0(s0: f64, current: usize, h: f64) -> usize {
    for (b, &bound) in CLASS_BOUNDS.iter().enumerate() {
        let f = if current <= b + 1 { 1.0 - h } else { 1.0 + h };
        if s0 > bound * f {
            return b + 1;
        }
    }
    4
}

/// Validates a count setting (`lo <= v <= hi`), naming `symbol`.
pub(crate) fn count_in(
    quantity: &'static str,
    symbol: &'static str,
    v: usize,
    lo: usize,
    hi: usize,
) -> Result<usize, ModelError> {
    if v < lo || v > hi {
        Err(ModelError {
            quantity,
            symbol,
            value: v as f64,
            unit: "samples",
            allowed: format!("an integer in [{lo}, {hi}]"),
        })
    } else {
        Ok(v)
    }
}

/// A small memo of a per-conditions quantity (gains, FRF tables): exact
/// match on the conditions, at most [`ConditionCache::CAPACITY`] entries
/// (then it starts over), so a slowly varying condition (a lagged
/// stiffness) cannot grow it without bound.
#[derive(Debug, Clone, Default)]
pub(crate) struct ConditionCache<T> {
    entries: Vec<(Conditions, T)>,
}

impl<T> ConditionCache<T> {
    pub(crate) const CAPACITY: usize = 64;

    /// Index of the entry for `at`, computing it with `make` if absent.
    /// Indices stay valid until the cache is cleared, which happens only
    /// inside this call and is reported by `cleared = true`.
    pub(crate) fn index(&mut self, at: &Conditions, make: impl FnOnce() -> T) -> (usize, bool) {
        if let Some(i) = self.entries.iter().position(|(c, _)| c == at) {
            return (i, false);
        }
        let cleared = self.entries.len() >= Self::CAPACITY;
        if cleared {
            self.entries.clear();
        }
        self.entries.push((*at, make()));
        (self.entries.len() - 1, cleared)
    }

    pub(crate) fn get(&self, i: usize) -> &T {
        &self.entries[i].1
    }
}

#[cfg(test)]
pub(crate) mod testkit;

#[cfg(test)]
mod tests {
    use super::*;

    /// With `h = 0` the state is the ISO class's, away from the bounds.
    #[test]
    fn state_of_s0_follows_iso_classes() {
        for c in RoadClass::ALL {
            let s0 = c.geometric_mean();
            for current in 1..=4 {
                assert_eq!(state_of_s0(s0, current, 0.0), state_of_class(c), "{c:?}");
            }
        }
        // 10 % above the B↔C bound: state 2 from state 2 or 3 without
        // hysteresis; with h = 0.2 state 3 stays 3 while 2 stays 2.
        let s0 = 1.1 * 32e-6;
        assert_eq!(state_of_s0(s0, 3, 0.0), 2);
        assert_eq!(state_of_s0(s0, 3, 0.2), 3);
        assert_eq!(state_of_s0(s0, 2, 0.2), 2);
        let s0 = 0.9 * 32e-6;
        assert_eq!(state_of_s0(s0, 2, 0.0), 3);
        assert_eq!(state_of_s0(s0, 2, 0.2), 2);
    }
}
