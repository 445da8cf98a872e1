//! `lookup_table`: the thesis' lookup-table controller (§3.3, Appendix C;
//! [`crate::controller::LookupTable`]) as a [`Law`].
//!
//! Formula: the controller classifies the road from a window of the wheel
//! acceleration at its own sample rate (100 Hz) and commands state
//! `s ∈ {1, 2, 3, 4}`; the law commands design `s - 1` of the four
//! selected designs `(ks_s, cs_s)`, each discretised exactly. Signals
//! needed: wheel acceleration `z̈_us` only (no absolute velocity). Source:
//! the thesis, Appendix C; reading notes §5.
//!
//! With the control rate equal to the simulation rate this is
//! [`crate::controller::Switched`] without stiffness lag, bit for bit
//! (tested in [`crate::closed_loop`]). The controller is updated at control
//! samples `k` with `k mod d = 0`, `d = round(T_ctl / T)` (`T_ctl` the
//! controller's sample period, `T` the control period).

use super::{Law, Measured};
use crate::controller::LookupTable;
use crate::error::ModelError;
use crate::plant::Command;
use crate::sim::Outputs;
use crate::vehicle::Suspension;

/// The lookup-table controller as a law (module doc).
#[derive(Debug, Clone)]
pub struct LookupTableLaw {
    /// The controller (its switch count is the law's stiffness switches).
    pub controller: LookupTable,
    designs: [Suspension; 4],
    decimation: usize,
}

impl LookupTableLaw {
    /// `designs[s - 1]` is applied in state `s`.
    pub fn new(controller: LookupTable, designs: [Suspension; 4]) -> Self {
        Self {
            controller,
            designs,
            decimation: 1,
        }
    }
}

/// The controller's view of the readings: the thesis simulator's outputs.
#[inline(always)]
pub(crate) fn as_outputs(m: &Measured) -> Outputs {
    Outputs {
        sprung_accel: m.body_accel,
        unsprung_accel: m.wheel_accel,
        suspension_deflection: m.stroke,
        tire_deflection: m.tire_deflection,
    }
}

/// `round(controller period / control period)`, at least 1.
pub(crate) fn decimation(controller_period: f64, period: f64) -> usize {
    (controller_period / period).round().max(1.0) as usize
}

impl Law for LookupTableLaw {
    fn designs(&self) -> Vec<Suspension> {
        self.designs.to_vec()
    }
    fn start(&mut self, period: f64) -> Result<Command, ModelError> {
        self.decimation = decimation(self.controller.sample_period(), period);
        Ok(Command::Design(self.controller.state() - 1))
    }
    #[inline]
    fn command(&mut self, tick: usize, m: &Measured) -> Command {
        if tick.is_multiple_of(self.decimation) {
            self.controller.update(&as_outputs(m));
        }
        Command::Design(self.controller.state() - 1)
    }
}
