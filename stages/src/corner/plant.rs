//! The quarter car with a nonlinear corner as a [`QuarterPlant`]:
//! [`NonlinearQuarterPlant`].
//!
//! **Equations** (state `x = [z_s, ż_s, z_us, ż_us]` from static
//! equilibrium, road `z_r`, stroke `s = z_s − z_us`, `v = ṡ`):
//!
//! ```text
//! f    = k_s (z_us − z_s) − F_d(u, v) − F_stop(s, v)      force on the body [N]
//! F_t  = k_t (z_r − z_us)                                 bilateral tyre
//!      = max(0, F_static + k_t (z_r − z_us)) − F_static   unilateral tyre
//! m_s z̈_s = f,    m_us z̈_us = F_t − f
//! ```
//!
//! `F_d` is the damper map's force for the command ([`super::damper`]),
//! `F_stop` the stops' ([`super::stops`]); gravity and the static loads
//! balance at equilibrium, so the airborne wheel's total external force is
//! `−(m_s + m_us)·g` (`F_t = −F_static`).
//!
//! **Two paths, one step.** When the damper is linear (no map, or a map of
//! lines), the step starts and ends with both stops free and the tyre in
//! compression, the plant steps the linear car's exact discretisation
//! ([`QuarterCarPlant`], with each design's damping and each requested
//! coefficient as the map delivers it): the thesis' arithmetic, so such
//! runs do not move. Otherwise the step is integrated by the classical
//! fourth-order Runge–Kutta method in `m = ⌈h / h_max⌉` equal sub-steps
//! (`h` the plant's step, `h_max` [`CornerElements::max_substep_s`],
//! 0.5 ms by default), the road linear between its samples as in the exact
//! path (first-order hold) and the command held over the step. The error
//! is fourth order in the sub-step where the forces are smooth (test:
//! halving it divides the error against the exact solution of a linear
//! car by about 16); across a stop's first contact or a lift-off the
//! forces have a kink and the local error is lower order, which the
//! sub-step bounds. The check at the step's ends misses an excursion that
//! starts and ends inside one step (under 1 ms at 1 kHz).

use super::damper::{DamperModel, Delivery};
use super::stops::StopModel;
use super::{CornerElements, Tyre};
use crate::error::ModelError;
use crate::plant::{Command, Plant, QuarterCarPlant, QuarterPlant, QuarterSignals};
use crate::road::Profile;
use crate::sim::Outputs;
use crate::vehicle::{Suspension, Vehicle};

/// The integrator's longest sub-step by default \[s\] (module doc).
pub const DEFAULT_MAX_SUBSTEP_S: f64 = 5e-4;

/// What the corner's elements do at a sample, for the observers: the
/// stops' force and the tyre's load, from the signals alone.
#[derive(Debug, Clone)]
pub struct CornerWatch {
    stops: Option<StopModel>,
    f_static: f64,
    kt: f64,
    unilateral: bool,
}

impl CornerWatch {
    /// The watch of `elements` on `vehicle`.
    pub fn new(vehicle: &Vehicle, elements: &CornerElements) -> Result<Self, ModelError> {
        Ok(Self {
            stops: match &elements.stops {
                Some(s) => Some(StopModel::new(s).map_err(refused)?),
                None => None,
            },
            f_static: crate::shock::static_tire_load(vehicle),
            kt: vehicle.kt(),
            unilateral: elements.tyre == Tyre::Unilateral,
        })
    }

    /// The stops' force at a sample \[N\] (0 without stops).
    #[inline]
    pub fn stop_force(&self, s: &QuarterSignals) -> f64 {
        match &self.stops {
            Some(m) => m.force(s.outputs.suspension_deflection, s.stroke_vel()),
            None => 0.0,
        }
    }

    /// The tyre's total load at a sample \[N\]: `F_static − k_t·y`, floored
    /// at 0 for the unilateral tyre.
    #[inline]
    pub fn tyre_load(&self, s: &QuarterSignals) -> f64 {
        let f = self.f_static - self.kt * s.outputs.tire_deflection;
        if self.unilateral { f.max(0.0) } else { f }
    }

    /// Whether the wheel is airborne at a sample (unilateral tyre only).
    #[inline]
    pub fn airborne(&self, s: &QuarterSignals) -> bool {
        self.unilateral && self.f_static - self.kt * s.outputs.tire_deflection <= 0.0
    }
}

fn refused(e: super::CornerError) -> ModelError {
    ModelError {
        quantity: "corner element",
        symbol: "corner",
        value: f64::NAN,
        unit: "",
        allowed: e.to_string(),
    }
}

/// The forces at one instant (module doc).
#[derive(Debug, Clone, Copy)]
struct Forces {
    damper: f64,
    body: f64,
    tyre: f64,
}

/// A quarter car with a nonlinear corner (module doc).
#[derive(Debug, Clone)]
pub struct NonlinearQuarterPlant {
    vehicle: Vehicle,
    dt: f64,
    /// The linear car with each design's damping as delivered.
    linear: QuarterCarPlant,
    damper: Option<DamperModel>,
    deliveries: Vec<Delivery>,
    stops: Option<StopModel>,
    unilateral: bool,
    f_static: f64,
    substeps: usize,
    linear_damper: bool,
    integrate_always: bool,
    integrated: usize,
}

impl NonlinearQuarterPlant {
    /// The plant of `vehicle` with the law's `designs`, step `dt` \[s\] and
    /// the corner's `elements`.
    pub fn new(
        vehicle: Vehicle,
        designs: &[Suspension],
        dt: f64,
        elements: &CornerElements,
    ) -> Result<Self, ModelError> {
        let damper = match &elements.damper {
            Some(m) => Some(DamperModel::new(m).map_err(|e| refused(e.under("damper")))?),
            None => None,
        };
        let stops = match &elements.stops {
            Some(s) => Some(StopModel::new(s).map_err(|e| refused(e.under("stops")))?),
            None => None,
        };
        elements.validate().map_err(refused)?;
        let effective = |cs: f64| match &damper {
            None => cs,
            Some(m) => match m.linear_coefficient(cs) {
                Some(c) => c,
                None => {
                    let c = m.equivalent_coefficients();
                    cs.clamp(c[0], c[c.len() - 1])
                }
            },
        };
        let eff: Vec<Suspension> = designs
            .iter()
            .map(|d| Suspension::new(d.ks(), effective(d.cs())))
            .collect::<Result<_, _>>()?;
        let linear = QuarterCarPlant::new(vehicle, &eff, dt)?;
        let deliveries = match &damper {
            Some(m) => designs.iter().map(|d| m.delivery(d.cs())).collect(),
            None => vec![],
        };
        let linear_damper = damper.as_ref().is_none_or(|m| m.lines().is_some());
        Ok(Self {
            vehicle,
            dt,
            linear,
            damper,
            deliveries,
            stops,
            unilateral: elements.tyre == Tyre::Unilateral,
            f_static: crate::shock::static_tire_load(&vehicle),
            substeps: (dt / elements.max_substep_s).ceil().max(1.0) as usize,
            linear_damper,
            integrate_always: false,
            integrated: 0,
        })
    }

    /// Integrates every step, even where the exact path applies (tests of
    /// the integrator), with `m` sub-steps a step.
    pub fn integrating(mut self, m: usize) -> Self {
        self.integrate_always = true;
        self.substeps = m.max(1);
        self
    }

    /// Steps integrated so far (the rest took the exact path).
    pub fn integrated_steps(&self) -> usize {
        self.integrated
    }

    /// The command as the linear car takes it: a requested coefficient as
    /// a linear map delivers it.
    #[inline]
    fn as_linear(&self, u: &Command) -> Command {
        match (*u, &self.damper) {
            (Command::Damping { design, c }, Some(m)) => Command::Damping {
                design,
                c: m.linear_coefficient(c).unwrap_or(c),
            },
            _ => *u,
        }
    }

    /// Whether the exact path holds at state `x`, road `r` (module doc).
    #[inline]
    fn in_region(&self, x: &[f64; 4], r: f64) -> bool {
        self.stops.as_ref().is_none_or(|s| s.free(x[0] - x[2]))
            && (!self.unilateral || self.f_static + self.vehicle.kt() * (r - x[2]) > 0.0)
    }

    #[inline]
    fn damper_force(&self, u: &Command, v: f64) -> f64 {
        match (&self.damper, self.linear_damper) {
            (Some(m), false) => match *u {
                Command::Design(i) | Command::Spring { design: i, .. } => {
                    m.delivered(self.deliveries[i], v)
                }
                Command::Damping { c, .. } => m.nearest(c * v, v),
                Command::Force { design, force } => m.delivered(self.deliveries[design], v) + force,
            },
            _ => match self.as_linear(u) {
                Command::Damping { c, .. } => c * v,
                Command::Force { design, force } => self.linear.design(design).cs() * v + force,
                w => self.linear.design(w.design()).cs() * v,
            },
        }
    }

    #[inline]
    fn forces(&self, x: &[f64; 4], r: f64, u: &Command, ks: f64) -> Forces {
        let (s, v) = (x[0] - x[2], x[1] - x[3]);
        let damper = self.damper_force(u, v);
        let stop = self.stops.as_ref().map_or(0.0, |m| m.force(s, v));
        let kt = self.vehicle.kt();
        let lin = kt * (r - x[2]);
        let tyre = if self.unilateral {
            (self.f_static + lin).max(0.0) - self.f_static
        } else {
            lin
        };
        Forces {
            damper,
            body: ks * (x[2] - x[0]) - damper - stop,
            tyre,
        }
    }

    #[inline]
    fn derivative(&self, x: &[f64; 4], r: f64, u: &Command, ks: f64) -> [f64; 4] {
        let f = self.forces(x, r, u, ks);
        [
            x[1],
            f.body / self.vehicle.ms(),
            x[3],
            (f.tyre - f.body) / self.vehicle.mus(),
        ]
    }

    /// One step by RK4 in `self.substeps` sub-steps (module doc).
    fn integrate(&mut self, x: &mut [f64; 4], r0: f64, r1: f64, u: &Command) {
        self.integrated += 1;
        let ks = self.stiffness(u);
        let m = self.substeps;
        let h = self.dt / m as f64;
        let dr = r1 - r0;
        let road = |t: f64| r0 + dr * t;
        let add = |x: &[f64; 4], k: &[f64; 4], a: f64| -> [f64; 4] {
            std::array::from_fn(|i| x[i] + a * k[i])
        };
        for j in 0..m {
            let (ta, tm, tb) = (
                j as f64 / m as f64,
                (j as f64 + 0.5) / m as f64,
                (j + 1) as f64 / m as f64,
            );
            let k1 = self.derivative(x, road(ta), u, ks);
            let k2 = self.derivative(&add(x, &k1, 0.5 * h), road(tm), u, ks);
            let k3 = self.derivative(&add(x, &k2, 0.5 * h), road(tm), u, ks);
            let k4 = self.derivative(&add(x, &k3, h), road(tb), u, ks);
            for i in 0..4 {
                x[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
            }
        }
    }
}

impl Plant for NonlinearQuarterPlant {
    type State = [f64; 4];
    type Road = f64;
    type Command = Command;
    type Signals = QuarterSignals;

    fn dt(&self) -> f64 {
        self.dt
    }

    /// The linear car's signals where every element is linear at the
    /// sample (bit for bit [`QuarterCarPlant`]'s), else the equations of
    /// the module doc.
    #[inline]
    fn signals(&self, x: &[f64; 4], r: f64, u: &Command) -> QuarterSignals {
        if self.linear_damper && self.in_region(x, r) {
            return self.linear.signals(x, r, &self.as_linear(u));
        }
        let f = self.forces(x, r, u, self.stiffness(u));
        QuarterSignals {
            outputs: Outputs {
                sprung_accel: f.body / self.vehicle.ms(),
                unsprung_accel: (f.tyre - f.body) / self.vehicle.mus(),
                suspension_deflection: x[0] - x[2],
                tire_deflection: x[2] - r,
            },
            body_vel: x[1],
            wheel_vel: x[3],
            damper_force: f.damper,
            suspension_force: f.body,
        }
    }

    #[inline]
    fn step(&mut self, x: &mut [f64; 4], r0: f64, r1: f64, u: &Command) {
        if self.linear_damper && !self.integrate_always && self.in_region(x, r0) {
            let start = *x;
            let lu = self.as_linear(u);
            self.linear.step(x, r0, r1, &lu);
            if self.in_region(x, r1) {
                return;
            }
            *x = start;
        }
        self.integrate(x, r0, r1, u);
    }
}

impl QuarterPlant for NonlinearQuarterPlant {
    fn designs(&self) -> usize {
        self.linear.designs()
    }

    fn sprung_mass(&self) -> f64 {
        self.vehicle.ms()
    }

    fn holds_any_stiffness(&self) -> bool {
        true
    }

    /// Design `i` with its damping as the map delivers it (its equivalent
    /// linear coefficient for a nonlinear map).
    #[inline(always)]
    fn design(&self, i: usize) -> Suspension {
        self.linear.design(i)
    }

    /// The linear car's stationary response to the profile's first
    /// segment, with each design's damping as delivered (for a nonlinear
    /// map its equivalent coefficient: the settling time removes the
    /// transient).
    fn stationary_state(&self, profile: &Profile, u: &Command) -> [f64; 4] {
        self.linear.stationary_state(profile, &self.as_linear(u))
    }
}

#[cfg(test)]
mod tests;
