//! `lookup_skyhook`: the thesis' last future-work line — stiffness from the
//! lookup table, damping by continuous skyhook within the damper's range.
//!
//! Formula: the lookup-table controller ([`super::lookup_table`]) picks
//! state `s` from the wheel acceleration and with it the spring `ks_s` of
//! design `s`; the damper follows continuous skyhook on that spring:
//! `c = clip(c_sky·ż_s/ż_def)` where `ż_s·ż_def > 0`, else `c_min`.
//! Signals needed: wheel acceleration `z̈_us` (classification), body
//! velocity `ż_s`, stroke rate `ż_def`. Sources: the thesis (Appendix C
//! and its future work), Karnopp, Crosby & Harwood 1974 (skyhook).
//!
//! The law's design table is `(ks_s, c_min)` for `s = 1..4`, so the damper
//! command runs on the force-input path above `c_min` of the spring in
//! force.

use super::lookup_table::{as_outputs, decimation};
use super::{DamperRange, Law, Measured};
use crate::controller::LookupTable;
use crate::error::{ModelError, positive};
use crate::plant::Command;
use crate::vehicle::Suspension;

/// Lookup-table stiffness with continuous-skyhook damping (module doc).
#[derive(Debug, Clone)]
pub struct LookupSkyhook {
    /// The classifier (its switch count is the law's stiffness switches).
    pub controller: LookupTable,
    designs: [Suspension; 4],
    range: DamperRange,
    c_sky: f64,
    decimation: usize,
}

impl LookupSkyhook {
    /// The springs of `designs[s - 1]` (their damping is replaced by
    /// `c_min`), the damper `range`, the skyhook gain `c_sky` \[N·s/m\]
    /// (> 0).
    pub fn new(
        controller: LookupTable,
        designs: [Suspension; 4],
        range: DamperRange,
        c_sky: f64,
    ) -> Result<Self, ModelError> {
        let mut springs = designs;
        for (s, d) in springs.iter_mut().zip(designs) {
            *s = Suspension::new(d.ks(), range.c_min())?;
        }
        Ok(Self {
            controller,
            designs: springs,
            range,
            c_sky: positive("skyhook gain", "c_sky", c_sky, "N·s/m")?,
            decimation: 1,
        })
    }
}

impl Law for LookupSkyhook {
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
        Command::Damping {
            design: self.controller.state() - 1,
            c: self.range.realise(self.c_sky * m.body_vel, m.stroke_vel),
        }
    }
}
