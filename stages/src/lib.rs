//! # susplab-stages: the domain, as pure functions
//!
//! Everything susplab knows about suspensions lives here: the quarter-car
//! model, ISO 8608 roads, the ISO 2631-1 comfort weighting, exact
//! time-domain stepping, the thesis' four objectives, the multi-objective
//! GA, trade-off selection, threshold derivation and the lookup-table
//! controller; and beyond the thesis the [`plant`] interface, the
//! semi-active control [`laws`] on one [`closed_loop`] simulator with its
//! [`hardware`] (sensors, damper lag, control rate), a run as one value
//! ([`scenario`]: model, law, hardware, road, dispatched once), run [`metrics`] and
//! [`comfort`] bands, road [`estimators`] with [`sensors`], [`robust`]
//! design, the dual-chamber [`pneumatic`] spring, the half and full car
//! ([`vehicles`], [`qmc`]), and event roads, measured profiles and shock
//! metrics ([`events`], [`iso8608`], [`shock`]).
//!
//! **This crate knows nothing about files, Parquet, YAML, rerun or progress
//! bars.** Every function is deterministic: the same inputs (and the same
//! seed, where randomness is involved) give the same bits out, whatever the
//! number of threads (the dense grid evaluates rows in parallel with rayon).
//! Long-running algorithms report through observer callbacks and never
//! print.

pub mod closed_loop;
pub mod comfort;
pub mod comparison;
pub mod controller;
pub mod corner;
pub mod design;
pub mod error;
pub mod estimators;
pub mod evaluation;
pub mod events;
pub mod freq;
pub mod ga;
pub mod hardware;
#[cfg(test)]
mod invariant_points;
pub mod iso2631;
pub mod iso8608;
#[cfg(test)]
mod law_matrix;
pub mod laws;
pub mod metrics;
pub mod objectives;
pub mod pareto;
pub mod plant;
pub mod pneumatic;
pub mod qmc;
pub mod riccati;
pub mod road;
pub mod robust;
pub mod scenario;
pub mod select;
pub mod sensors;
pub mod shock;
pub mod signal;
pub mod sim;
pub mod thresholds;
pub mod vehicle;
pub mod vehicles;

pub use error::ModelError;
pub use road::Band;
