//! # The dual-chamber pneumatic spring, its pressure schedule, its valves and
//! the nonlinear quarter car it makes
//!
//! The thesis treats the suspension spring as a linear `ks` that switches
//! instantly; the element it was written for is the dual-chamber pneumatic
//! spring of Yin et al. (thesis §1.4): a double-acting cylinder whose two
//! chambers are pressurised independently, so load and stiffness can be set
//! separately. This module owns that spring's state equations and what
//! follows from them:
//!
//! | file | owns |
//! |---|---|
//! | [`spring`] | geometry, force `F(x, p1, p2)`, small-signal stiffness, the polytropic potential, the pressure schedule, the load estimate |
//! | [`valve`] | ISO 6358 valve flow, the chamber pressure rates, the flow-limited transition between two designs and its fitted first-order lag |
//! | [`quarter`] | the quarter car with the pneumatic force law and its integrator |
//! | [`plant`] | that car as a [`crate::plant::QuarterPlant`], so every control law of [`crate::laws`] runs on it through [`crate::closed_loop::run`] |
//! | [`record`] | what a run on it records beyond the loop's samples (pressures, the charge's stiffness, the force / energy step at every switch, damper energy), observed on the one loop |
//! | [`feasible`] | the design problem with the spring's reach (and optionally the road-friendly body mode) as a constraint for the GA |
//! | [`heavy`] | 2-DOF eigen-analysis (body-mode frequency and damping ratio), the EU 96/53/EC road-friendly check, the dynamic load coefficient |
//!
//! **Conventions.** Pressures are absolute \[Pa\]. The deflection `x` is the
//! suspension deflection of [`crate::sim`], `x = xs - xus` \[m\], positive in
//! extension, zero at ride height; the spring force `F` \[N\] pushes the body
//! up. The bore-side chamber (1) grows with `x`, the rod-side chamber (2)
//! shrinks. Between valve actions each chamber's air obeys `p·V^n = const`.
//!
//! Like the rest of `stages`, nothing here does I/O; every result is a pure
//! function of its inputs.

pub mod feasible;
pub mod heavy;
pub mod plant;
pub mod quarter;
pub mod record;
pub mod spring;
pub mod valve;

pub use feasible::FeasibleDesignProblem;
pub use heavy::{BodyMode, RoadFriendly, body_mode, dynamic_load_coefficient, road_friendly};
pub use plant::{PneumaticPlant, PneumaticState, simulate_pneumatic_any, simulate_pneumatic_law};
pub use quarter::{Integrator, PneumaticCar, Valving};
pub use record::{
    PneumaticObserver, PneumaticRun, SwitchEvent, linear_switch_events, simulate_pneumatic_run,
};
pub use spring::{Charge, DualChamberSpring, Infeasible, Schedule, SpringParams};
pub use valve::{FirstOrderFit, Orifice, Transition, Valves, rig_transition};

use crate::error::ModelError;

/// Standard acceleration of gravity \[m/s²\] (CGPM 1901; ISO 80000-3).
pub const G: f64 = 9.80665;

/// Specific gas constant of dry air \[J/(kg·K)\] (ISO 2533:1975).
pub const R_AIR: f64 = 287.05;

/// Why a pneumatic computation could not be done.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PneumaticError {
    /// A parameter out of its range.
    #[error("{0}")]
    Model(#[from] ModelError),
    /// A design the spring cannot reach at that sprung mass.
    #[error("{0}")]
    Infeasible(#[from] Infeasible),
}
