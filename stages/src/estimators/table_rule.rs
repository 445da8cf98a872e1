//! The thesis' count rule (§3.3, Appendix C) as a road estimator: the
//! lookup-table controller's own state machine
//! ([`crate::controller::LookupTable::push`]) behind [`RoadEstimator`], so
//! that Appendix C exists once.
//!
//! At each sample `u` of the unsprung acceleration (100 Hz) the window of
//! the last `W` samples is counted against the current state's thresholds
//! and, every deadband period of `P` full-window samples, the state is
//! decided (module doc of [`crate::controller`]). A **missing** sample is
//! skipped: the window, the counts and the deadband period stay as they are
//! (the thesis never sees one). The estimator has no `S0` estimate:
//! [`Estimate::s0`] is `None`.
//!
//! A second, independent implementation of the same rule
//! (`estimators::count_rule`, compiled for tests only) is checked against
//! this one sample for sample on long random signals.

use super::{Conditions, Estimate, RoadEstimator};
use crate::controller::{LookupSettings, LookupTable, Thresholds};
use crate::error::ModelError;

/// The count-rule estimator (module doc).
#[derive(Debug, Clone)]
pub struct TableRule {
    table: LookupTable,
}

impl TableRule {
    /// Builds the estimator; the settings are validated by
    /// [`LookupTable::new`].
    pub fn new(settings: LookupSettings, thresholds: Thresholds) -> Result<Self, ModelError> {
        Ok(Self {
            table: LookupTable::new(settings, thresholds)?,
        })
    }

    /// State changes so far.
    pub fn switches(&self) -> usize {
        self.table.switches()
    }

    fn estimate_now(&self, decided: bool) -> Estimate {
        Estimate {
            state: self.table.current(),
            class: None,
            s0: None,
            decided,
        }
    }
}

impl RoadEstimator for TableRule {
    fn sample_period(&self) -> f64 {
        1.0 / self.table.settings().sample_rate_hz
    }

    fn estimate(&self) -> Estimate {
        self.estimate_now(false)
    }

    fn provides_s0(&self) -> bool {
        false
    }

    fn update(&mut self, y: Option<f64>, _at: &Conditions) -> Estimate {
        match y {
            Some(u) => {
                let decided = self.table.push(u);
                self.estimate_now(decided)
            }
            None => self.estimate_now(false),
        }
    }
}
