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
//! The controller is updated at control samples `k` with `k mod d = 0`,
//! `d = round(T_ctl / T)` (`T_ctl` the controller's sample period, `T` the
//! control period).
//!
//! **Stiffness lag** (the thesis' switched car, optional,
//! [`LookupTableLaw::with_stiffness_lag`]): the stiffness in force follows
//! the state's design through a first-order lag stepped at every
//! controller update, `k⁺ = k + α (k_s − k)`, `α = 1 − exp(−d T/τ)`
//! ([`StiffnessLag`], which snaps within 0.5 N/m); the damping switches at
//! once. While the stiffness is between designs the law commands
//! [`Command::Spring`] (state `s`'s damping with the lagged stiffness),
//! which the linear car discretises exactly on first use; at a design's
//! own stiffness it commands the design.

use super::{Law, Measured};
use crate::controller::{LookupTable, StiffnessLag};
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
    /// The stiffness lag's time constant \[s\], if any.
    stiffness_lag_s: Option<f64>,
    /// The lag itself, made at [`Law::start`] (its step needs the control
    /// period).
    lag: Option<StiffnessLag>,
}

impl LookupTableLaw {
    /// `designs[s - 1]` is applied in state `s`.
    pub fn new(controller: LookupTable, designs: [Suspension; 4]) -> Self {
        Self {
            controller,
            designs,
            decimation: 1,
            stiffness_lag_s: None,
            lag: None,
        }
    }

    /// With a first-order lag of time constant `tau` \[s\] on the
    /// stiffness (module doc; `None`: none). The value is checked when the
    /// run starts.
    pub fn with_stiffness_lag(mut self, tau: Option<f64>) -> Self {
        self.stiffness_lag_s = tau;
        self
    }

    /// The command of state `s` with the stiffness in force (module doc).
    #[inline(always)]
    fn command_of(&self, state: usize) -> Command {
        match &self.lag {
            Some(lag) if lag.ks().to_bits() != self.designs[state - 1].ks().to_bits() => {
                Command::Spring {
                    design: state - 1,
                    ks: lag.ks(),
                }
            }
            _ => Command::Design(state - 1),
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
        let state = self.controller.state();
        self.lag = match self.stiffness_lag_s {
            Some(tau) => Some(StiffnessLag::new(
                self.designs[state - 1].ks(),
                self.decimation as f64 * period,
                Some(tau),
            )?),
            None => None,
        };
        Ok(self.command_of(state))
    }
    #[inline]
    fn command(&mut self, tick: usize, m: &Measured) -> Command {
        if tick.is_multiple_of(self.decimation) {
            let state = self.controller.update(&as_outputs(m));
            if let Some(lag) = &mut self.lag {
                lag.step(self.designs[state - 1].ks());
            }
        }
        self.command_of(self.controller.state())
    }
    fn commands_spring(&self) -> bool {
        self.stiffness_lag_s.is_some()
    }
}
