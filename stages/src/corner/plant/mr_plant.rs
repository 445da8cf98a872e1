//! The quarter car with an MR damper ([`super::super::mr`]) at its corner,
//! with the corner's stops and tyre: [`MrQuarterPlant`].
//!
//! The state is the car's and the damper's ([`MrCornerState`]). Every step
//! is integrated (the damper has a state of its own, so no exact linear
//! step applies), by the exponential midpoint step of [`super`]: in each
//! sub-step the linear car of the command's design (its spring, its
//! damping the design's coefficient clipped to the MR damper's band) is
//! stepped exactly and the rest enters as a force held at the predicted
//! midpoint,
//!
//! ```text
//! F_between = F_MR(x_m, v_m, d_m) − c·v_m + F_stop(s_m, v_m) + (k_u − k_s)·s_m
//! ```
//!
//! where `d_m` is the damper's state advanced to the midpoint along the
//! predicted stroke ([`Mr::advance`]) and `k_u` the stiffness the command
//! holds (a [`Command::Spring`] between designs; `k_s` the design's). After
//! the car's sub-step the damper's state is advanced from the sub-step's
//! start along the stroke the car took. The commanded voltage is held over
//! the plant's step: a design's voltage ([`Mr::voltage_for_design`]), or,
//! for a requested coefficient `c`, the inverse model's for `c·v` at the
//! step's start ([`Mr::voltage_for_force`]).

use super::{Forces, NonlinearQuarterPlant, refused};
use crate::corner::CornerElements;
use crate::corner::mr::{Mr, MrState};
use crate::error::ModelError;
use crate::plant::{Command, Plant, QuarterPlant, QuarterSignals};
use crate::road::Profile;
use crate::sim::Outputs;
use crate::vehicle::{Suspension, Vehicle};

/// The car's state `[z_s, ż_s, z_us, ż_us]` and the MR damper's.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MrCornerState {
    /// The quarter car's state (as [`crate::plant::QuarterCarPlant`]'s).
    pub car: [f64; 4],
    /// The damper's internal state.
    pub damper: MrState,
}

/// A quarter car with an MR damper (module doc).
#[derive(Debug, Clone)]
pub struct MrQuarterPlant {
    /// The corner without its damper: the linear car, the stops, the tyre
    /// and the sub-step's force columns.
    inner: NonlinearQuarterPlant,
    mr: Mr,
    /// Each design's voltage \[V\].
    volts: Vec<f64>,
}

impl MrQuarterPlant {
    /// The plant of `vehicle` with the law's `designs`, step `dt` \[s\] and
    /// the corner's `elements` (whose `mr` is the damper).
    pub fn new(
        vehicle: Vehicle,
        designs: &[Suspension],
        dt: f64,
        elements: &CornerElements,
    ) -> Result<Self, ModelError> {
        elements.validate().map_err(refused)?;
        let Some(spec) = &elements.mr else {
            return Err(ModelError {
                quantity: "MR damper",
                symbol: "mr",
                value: f64::NAN,
                unit: "",
                allowed: "a corner with `mr` (the MR damper's plant)".into(),
            });
        };
        let mr = Mr::new(spec).map_err(|e| refused(e.under("mr")))?;
        let [lo, hi] = mr.band();
        let eff: Vec<Suspension> = designs
            .iter()
            .map(|d| Suspension::new(d.ks(), d.cs().clamp(lo, hi)))
            .collect::<Result<_, _>>()?;
        let volts = designs
            .iter()
            .map(|d| mr.voltage_for_design(d.cs()))
            .collect();
        let without = CornerElements {
            mr: None,
            ..elements.clone()
        };
        let mut inner = NonlinearQuarterPlant::new(vehicle, &eff, dt, &without)?;
        inner.linear_damper = false;
        Ok(Self { inner, mr, volts })
    }

    /// The same plant in `m` sub-steps a step (tests of convergence).
    pub fn with_substeps(mut self, m: usize) -> Self {
        self.inner = self
            .inner
            .integrating(super::Integrator::ExponentialMidpoint, m);
        self
    }

    /// The damper model.
    pub fn damper(&self) -> &Mr {
        &self.mr
    }

    /// The voltage \[V\] and the force added in parallel \[N\] under `u` at
    /// stroke `s`, rate `v`, damper state `d` (module doc).
    #[inline]
    fn voltage(&self, u: &Command, d: &MrState, s: f64, v: f64) -> (f64, f64) {
        match *u {
            Command::Design(i) | Command::Spring { design: i, .. } => (self.volts[i], 0.0),
            Command::Damping { c, .. } => (self.mr.voltage_for_force(d, s, v, c * v), 0.0),
            Command::Force { design, force } => (self.volts[design], force),
        }
    }

    /// The damper's, the body's and the tyre's force at the car's state
    /// `x`, the damper's `d`, road `r` (the damper's force plus `extra`).
    #[inline]
    fn forces(&self, x: &[f64; 4], d: &MrState, r: f64, ks: f64, extra: f64) -> Forces {
        let n = &self.inner;
        let (s, v) = (x[0] - x[2], x[1] - x[3]);
        let damper = self.mr.force(d, s, v) + extra;
        let stop = n.stops.as_ref().map_or(0.0, |m| m.force(s, v));
        let lin = n.vehicle.kt() * (r - x[2]);
        let tyre = if n.unilateral {
            (n.f_static + lin).max(0.0) - n.f_static
        } else {
            lin
        };
        Forces {
            damper,
            body: ks * (x[2] - x[0]) - damper - stop,
            tyre,
        }
    }
}

impl Plant for MrQuarterPlant {
    type State = MrCornerState;
    type Road = f64;
    type Command = Command;
    type Signals = QuarterSignals;

    fn dt(&self) -> f64 {
        self.inner.dt
    }

    fn signals(&self, x: &MrCornerState, r: f64, u: &Command) -> QuarterSignals {
        let c = &x.car;
        let extra = match *u {
            Command::Force { force, .. } => force,
            _ => 0.0,
        };
        let Forces { damper, body, tyre } = self.forces(c, &x.damper, r, self.stiffness(u), extra);
        let v = &self.inner.vehicle;
        QuarterSignals {
            outputs: Outputs {
                sprung_accel: body / v.ms(),
                unsprung_accel: (tyre - body) / v.mus(),
                suspension_deflection: c[0] - c[2],
                tire_deflection: c[2] - r,
            },
            body_vel: c[1],
            wheel_vel: c[3],
            damper_force: damper,
            suspension_force: body,
        }
    }

    fn step(&mut self, x: &mut MrCornerState, r0: f64, r1: f64, u: &Command) {
        let i = u.design();
        let ks = self.stiffness(u);
        let ks_design = self.inner.linear.design(i).ks();
        let (s0, v0) = (x.car[0] - x.car[2], x.car[1] - x.car[3]);
        let (volt, extra) = self.voltage(u, &x.damper, s0, v0);
        let n = &self.inner;
        let col = &n.columns[i];
        let c = col.cs;
        let h = n.substep;
        let dr = r1 - r0;
        for &[ta, tm, tb] in &n.fractions {
            let (ra, rm, rb) = (r0 + dr * ta, r0 + dr * tm, r0 + dr * tb);
            let car = &mut x.car;
            let (sa, va) = (car[0] - car[2], car[1] - car[3]);
            let k1 = n.derivative_of(car, self.forces(car, &x.damper, ra, ks, extra));
            let xm: [f64; 4] = std::array::from_fn(|j| car[j] + 0.5 * h * k1[j]);
            let (sm, vm) = (xm[0] - xm[2], xm[1] - xm[3]);
            let mut dm = x.damper;
            self.mr.advance(&mut dm, (sa, va), (sm, vm), volt, 0.5 * h);
            let f_between = self.mr.force(&dm, sm, vm) + extra - c * vm
                + n.stops.as_ref().map_or(0.0, |st| st.force(sm, vm))
                + (ks - ks_design) * sm;
            n.held_step(col, car, (ra, rm, rb), &xm, f_between);
            let (sb, vb) = (car[0] - car[2], car[1] - car[3]);
            self.mr.advance(&mut x.damper, (sa, va), (sb, vb), volt, h);
        }
    }
}

#[cfg(test)]
mod tests;

impl QuarterPlant for MrQuarterPlant {
    fn designs(&self) -> usize {
        self.inner.designs()
    }

    fn sprung_mass(&self) -> f64 {
        self.inner.vehicle.ms()
    }

    fn holds_any_stiffness(&self) -> bool {
        true
    }

    /// Design `i` with its damping clipped to the MR damper's band.
    #[inline(always)]
    fn design(&self, i: usize) -> Suspension {
        self.inner.design(i)
    }

    /// The linear car's stationary response to the profile's first segment
    /// (each design's damping clipped to the band), the damper at rest
    /// there with its coil settled at the command's voltage: the settling
    /// time removes the transient.
    fn stationary_state(&self, profile: &Profile, u: &Command) -> MrCornerState {
        let car = self.inner.stationary_state(profile, u);
        let s = car[0] - car[2];
        let volt = match *u {
            Command::Damping { design, .. } => self.volts[design],
            w => self.volts[w.design()],
        };
        MrCornerState {
            car,
            damper: self.mr.rest(s, volt),
        }
    }
}
