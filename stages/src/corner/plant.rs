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
//! runs do not move. The check at the step's ends misses an excursion that
//! starts and ends inside one step (under 1 ms at 1 kHz).
//!
//! **The nonlinear step** ([`Integrator::ExponentialMidpoint`]): in
//! `m = ⌈h / h_max⌉` equal sub-steps of length `τ` (`h` the plant's step,
//! `h_max` [`CornerElements::max_substep_s`], 0.5 ms by default), the
//! linear car of the command's design (its spring, its damping `c` as the
//! map's equivalent coefficient) is stepped exactly, first-order hold on
//! the road as in the exact path, and what it leaves out enters as two
//! forces held over the sub-step at its midpoint:
//!
//! ```text
//! x⁺ = Φ x + Γ1 r_a + Γ2 (r_b − r_a) + Γ_F·F_between(x_m) + Γ_T·F_wheel(x_m)
//! F_between = F_d(v) − c·v + F_stop(s, v)        between the bodies [N]
//! F_wheel   = F_t − k_t (z_r − z_us)             on the wheel [N] (0 bilateral)
//! x_m = x + (τ/2)·f(x, r_a)                      the midpoint, predicted
//! ```
//!
//! `Γ_F`, `Γ_T` are `∫_0^τ exp(A s) ds·b` for `b` a unit force between the
//! bodies and on the wheel ([`input_column`]), `f` the full equations
//! above. It is the exponential integrator of second order whose
//! linear part is exact (exponential time differencing, Cox and Matthews,
//! J. Comput. Phys. 176, 2002, with the nonlinear term at the midpoint; the
//! quarter car's force-input path of [`crate::plant`] is the same step for
//! a coefficient): with every element linear it *is* the exact
//! discretisation (test: bit for bit), and its observed order against RK4
//! at a fine step is 2 ± 0.5 where the forces are smooth (test). Across a
//! stop's first contact, a lift-off or a knee of the map the forces have a
//! kink and the local error is lower order, which the sub-step bounds: the
//! controllers study's metrics at 0.5 ms are within 0.012 % of those at
//! 0.125 ms (`docs/studies/real_damper.md`). The explicit residual is
//! stable while `τ·√(k/m_us)` stays well below 1 for the stiffest stop
//! rate `k` met.
//!
//! [`Integrator::Rk4`], classical fourth-order Runge–Kutta on the same
//! sub-steps, takes a [`Command::Spring`] (a stiffness no design's
//! discretisation holds) and is the tests' second method (fourth order on a
//! linear car: halving the sub-step divides its error by about 16).

use super::damper::{DamperModel, Shape};
use super::stops::StopModel;
use super::{CornerElements, Tyre};
use crate::error::ModelError;
use crate::plant::{Command, Plant, QuarterCarPlant, QuarterPlant, QuarterSignals};
use crate::road::Profile;
use crate::sim::{Discrete, Outputs};
use crate::vehicle::{QuarterCar, Suspension, Vehicle};
use nalgebra::SMatrix;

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
    pub fn new(
        vehicle: &Vehicle,
        elements: &CornerElements,
        rear: bool,
    ) -> Result<Self, ModelError> {
        Ok(Self {
            stops: match elements.stops_at(rear) {
                Some(s) => Some(StopModel::new(s).map_err(refused)?),
                None => None,
            },
            f_static: crate::shock::static_tire_load(vehicle),
            kt: vehicle.kt(),
            unilateral: elements.tyre == Tyre::Unilateral,
        })
    }

    /// The stops' force \[N\] at stroke `s` \[m\], stroke rate `v` \[m/s\]
    /// (0 without stops).
    #[inline]
    pub fn stop_force(&self, s: f64, v: f64) -> f64 {
        self.stops.as_ref().map_or(0.0, |m| m.force(s, v))
    }

    /// The tyre's total load \[N\] at tyre deflection `y` \[m\] (`z_us −
    /// z_r`): `F_static − k_t·y`, floored at 0 for the unilateral tyre.
    #[inline]
    pub fn tyre_load(&self, y: f64) -> f64 {
        let f = self.f_static - self.kt * y;
        if self.unilateral { f.max(0.0) } else { f }
    }

    /// Whether the wheel is airborne at tyre deflection `y` (unilateral
    /// tyre only: the bilateral tyre pulls instead).
    #[inline]
    pub fn airborne(&self, y: f64) -> bool {
        self.unilateral && self.f_static - self.kt * y <= 0.0
    }

    /// Whether stroke `s` \[m\] touches a stop.
    #[inline]
    pub fn touching(&self, s: f64) -> bool {
        self.stops.as_ref().is_some_and(|m| !m.free(s))
    }

    /// Whether the tyre is unilateral.
    pub fn unilateral(&self) -> bool {
        self.unilateral
    }
}

pub(crate) fn refused(e: super::CornerError) -> ModelError {
    ModelError {
        quantity: "corner element",
        symbol: "corner",
        value: f64::NAN,
        unit: "",
        allowed: e.to_string(),
    }
}

/// The damper's law over one step: a characteristic plus a force, a
/// requested coefficient the map delivers as it can, or a line.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Resolved<'a> {
    Shape(&'a Shape, f64),
    Request(&'a DamperModel, f64),
    Line(f64, f64),
}

impl Resolved<'_> {
    #[inline(always)]
    pub(crate) fn at(&self, v: f64) -> f64 {
        match *self {
            Resolved::Shape(s, f) => s.at(v) + f,
            Resolved::Request(m, c) => m.nearest(c * v, v),
            Resolved::Line(c, f) => c * v + f,
        }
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
    /// Each design's characteristic (a nonlinear map only).
    shapes: Vec<Shape>,
    stops: Option<StopModel>,
    unilateral: bool,
    f_static: f64,
    /// The sub-step \[s\] and each sub-step's start, midpoint and end as
    /// fractions of the step (`j/m`, `(j + ½)/m`, `(j + 1)/m`).
    substep: f64,
    fractions: Vec<[f64; 3]>,
    inv_ms: f64,
    inv_mus: f64,
    linear_damper: bool,
    /// The linear car at the sub-step, and each design's force columns
    /// there (the exponential path).
    columns: Vec<Columns>,
    /// Forced integration for tests: every step, by this method.
    forced: Option<Integrator>,
    integrated: usize,
}

/// The integrators (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integrator {
    /// The exponential midpoint step (the default).
    ExponentialMidpoint,
    /// Classical fourth-order Runge–Kutta (the [`Command::Spring`] path, and
    /// the tests' second method).
    Rk4,
}

/// One design's force-input columns at the sub-step: `Γ_F` for a force
/// between the bodies (positive resisting extension) and `Γ_T` for a
/// force up on the wheel.
#[derive(Debug, Clone, Copy)]
struct Columns {
    exact: Discrete,
    cs: f64,
    gf: [f64; 4],
    gt: [f64; 4],
}

impl Columns {
    /// Design `d`'s discretisation and columns on `vehicle` at step `h`.
    fn new(vehicle: Vehicle, d: Suspension, h: f64) -> Self {
        let car = QuarterCar::new(vehicle, d);
        let (ms, mus) = (vehicle.ms(), vehicle.mus());
        Columns {
            exact: Discrete::new(&car, h),
            cs: d.cs(),
            gf: input_column(&car, h, [0.0, -1.0 / ms, 0.0, 1.0 / mus]),
            gt: input_column(&car, h, [0.0, 0.0, 0.0, 1.0 / mus]),
        }
    }
}

/// `∫_0^h exp(A s) ds · b` of `car` at step `h`, the last column of the
/// 5×5 exponential `exp([[A h, b h], [0, 0]])` (as
/// [`crate::plant::force_input_column`], for any input vector `b`).
fn input_column(car: &QuarterCar, h: f64, b: [f64; 4]) -> [f64; 4] {
    let (ms, mus, kt) = (car.vehicle.ms(), car.vehicle.mus(), car.vehicle.kt());
    let (ks, cs) = (car.suspension.ks(), car.suspension.cs());
    let a = [
        [0.0, 1.0, 0.0, 0.0],
        [-ks / ms, -cs / ms, ks / ms, cs / ms],
        [0.0, 0.0, 0.0, 1.0],
        [ks / mus, cs / mus, -(ks + kt) / mus, -cs / mus],
    ];
    let mut m = SMatrix::<f64, 5, 5>::zeros();
    for i in 0..4 {
        for j in 0..4 {
            m[(i, j)] = a[i][j] * h;
        }
        m[(i, 4)] = b[i] * h;
    }
    let e = m.exp();
    std::array::from_fn(|i| e[(i, 4)])
}

/// Each of `m` sub-steps' start, midpoint and end as fractions of the step.
pub(crate) fn fractions(m: usize) -> Vec<[f64; 3]> {
    (0..m)
        .map(|j| {
            [
                j as f64 / m as f64,
                (j as f64 + 0.5) / m as f64,
                (j + 1) as f64 / m as f64,
            ]
        })
        .collect()
}

/// The validated damper map and stops of `elements` (every element
/// checked, the field named).
pub(crate) fn models(
    elements: &CornerElements,
) -> Result<(Option<DamperModel>, Option<StopModel>), ModelError> {
    elements.validate().map_err(refused)?;
    let damper = match &elements.damper {
        Some(m) => Some(DamperModel::new(m).map_err(|e| refused(e.under("damper")))?),
        None => None,
    };
    let stops = match &elements.stops {
        Some(s) => Some(StopModel::new(s).map_err(|e| refused(e.under("stops")))?),
        None => None,
    };
    Ok((damper, stops))
}

/// The linear coefficient a design of damping `cs` \[N·s/m\] runs its
/// linear car with: `cs` without a map; what a map of lines delivers for
/// it; a nonlinear map's equivalent coefficient, `cs` clipped to the
/// settings' range of equivalent coefficients.
pub(crate) fn delivered_cs(damper: Option<&DamperModel>, cs: f64) -> f64 {
    match damper {
        None => cs,
        Some(m) => m.linear_coefficient(cs).unwrap_or_else(|| {
            let c = m.equivalent_coefficients();
            cs.clamp(c[0], c[c.len() - 1])
        }),
    }
}

/// Each design's characteristic on a nonlinear `damper` (none without one).
pub(crate) fn design_shapes(damper: Option<&DamperModel>, designs: &[Suspension]) -> Vec<Shape> {
    match damper {
        Some(m) => designs
            .iter()
            .map(|d| m.shape(m.delivery(d.cs())))
            .collect(),
        None => vec![],
    }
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
        if elements.mr.is_some() {
            return Err(ModelError {
                quantity: "MR damper",
                symbol: "mr",
                value: f64::NAN,
                unit: "",
                allowed: "the MR damper's own plant, MrQuarterPlant (it has a state)".into(),
            });
        }
        if elements.rear_stops.is_some() {
            return Err(ModelError {
                quantity: "rear axle's stops",
                symbol: "rear_stops",
                value: f64::NAN,
                unit: "",
                allowed: "a half or full car (a quarter car has one corner: give `stops`)".into(),
            });
        }
        let (damper, stops) = models(elements)?;
        let eff: Vec<Suspension> = designs
            .iter()
            .map(|d| Suspension::new(d.ks(), delivered_cs(damper.as_ref(), d.cs())))
            .collect::<Result<_, _>>()?;
        let linear = QuarterCarPlant::new(vehicle, &eff, dt)?;
        let substeps = (dt / elements.max_substep_s).ceil().max(1.0) as usize;
        let h = dt / substeps as f64;
        let columns = eff.iter().map(|&d| Columns::new(vehicle, d, h)).collect();
        let shapes = design_shapes(damper.as_ref(), designs);
        let linear_damper = damper.as_ref().is_none_or(|m| m.lines().is_some());
        Ok(Self {
            vehicle,
            dt,
            linear,
            damper,
            shapes,
            stops,
            unilateral: elements.tyre == Tyre::Unilateral,
            f_static: crate::shock::static_tire_load(&vehicle),
            substep: dt / substeps as f64,
            fractions: fractions(substeps),
            inv_ms: 1.0 / vehicle.ms(),
            inv_mus: 1.0 / vehicle.mus(),
            linear_damper,
            columns,
            forced: None,
            integrated: 0,
        })
    }

    /// Integrates every step by `method`, even where the exact path
    /// applies, in `m` sub-steps a step (tests of the integrators).
    pub fn integrating(mut self, method: Integrator, m: usize) -> Self {
        let m = m.max(1);
        let h = self.dt / m as f64;
        let v = self.vehicle;
        self.columns = (0..self.linear.designs())
            .map(|i| Columns::new(v, self.linear.design(i), h))
            .collect();
        self.forced = Some(method);
        self.substep = self.dt / m as f64;
        self.fractions = fractions(m);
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

    /// What the damper does over a step under `u` (module doc of
    /// [`super::damper`]), resolved once for the step's evaluations.
    #[inline]
    fn resolve(&self, u: &Command) -> Resolved<'_> {
        match (&self.damper, self.linear_damper) {
            (Some(m), false) => match *u {
                Command::Design(i) | Command::Spring { design: i, .. } => {
                    Resolved::Shape(&self.shapes[i], 0.0)
                }
                Command::Damping { c, .. } => Resolved::Request(m, c),
                Command::Force { design, force } => Resolved::Shape(&self.shapes[design], force),
            },
            _ => match self.as_linear(u) {
                Command::Damping { c, .. } => Resolved::Line(c, 0.0),
                Command::Force { design, force } => {
                    Resolved::Line(self.linear.design(design).cs(), force)
                }
                w => Resolved::Line(self.linear.design(w.design()).cs(), 0.0),
            },
        }
    }

    #[inline]
    fn forces(&self, x: &[f64; 4], r: f64, d: &Resolved<'_>, ks: f64) -> Forces {
        let (s, v) = (x[0] - x[2], x[1] - x[3]);
        let damper = d.at(v);
        let stop = self.stops.as_ref().map_or(0.0, |m| m.force(s, v));
        let lin = self.vehicle.kt() * (r - x[2]);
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
    fn derivative(&self, x: &[f64; 4], r: f64, d: &Resolved<'_>, ks: f64) -> [f64; 4] {
        self.derivative_of(x, self.forces(x, r, d, ks))
    }

    #[inline]
    fn derivative_of(&self, x: &[f64; 4], f: Forces) -> [f64; 4] {
        [
            x[1],
            f.body * self.inv_ms,
            x[3],
            (f.tyre - f.body) * self.inv_mus,
        ]
    }

    /// One step by the exponential midpoint method in the plant's
    /// sub-steps (module doc); a [`Command::Spring`] (a stiffness no
    /// design holds) by RK4.
    fn integrate(&mut self, x: &mut [f64; 4], r0: f64, r1: f64, u: &Command) {
        if matches!(u, Command::Spring { .. }) || self.forced == Some(Integrator::Rk4) {
            return self.rk4(x, r0, r1, u);
        }
        self.integrated += 1;
        let i = u.design();
        let ks = self.stiffness(u);
        let d = self.resolve(u);
        let col = &self.columns[i];
        let c = col.cs;
        let h = self.substep;
        let dr = r1 - r0;
        for &[ta, tm, tb] in &self.fractions {
            let (ra, rm, rb) = (r0 + dr * ta, r0 + dr * tm, r0 + dr * tb);
            // The midpoint, predicted with every force in force.
            let k1 = self.derivative(x, ra, &d, ks);
            let xm: [f64; 4] = std::array::from_fn(|n| x[n] + 0.5 * h * k1[n]);
            // What the linear car of the design leaves out, held at the
            // midpoint: the damper's force beyond `c·v` plus the stops',
            // between the bodies; the unilateral tyre's correction, on the
            // wheel.
            let (s, v) = (xm[0] - xm[2], xm[1] - xm[3]);
            let f_between = d.at(v) - c * v + self.stops.as_ref().map_or(0.0, |st| st.force(s, v));
            self.held_step(col, x, (ra, rm, rb), &xm, f_between);
        }
    }

    /// A sub-step's end (module doc): the design's linear car (`col`)
    /// stepped exactly from `x` over the road from `ra` to `rb`, plus what
    /// it leaves out held at the predicted midpoint `xm`: `f_between`
    /// between the bodies, and the unilateral tyre's correction at the
    /// midpoint's road `rm` on the wheel.
    #[inline(always)]
    fn held_step(
        &self,
        col: &Columns,
        x: &mut [f64; 4],
        (ra, rm, rb): (f64, f64, f64),
        xm: &[f64; 4],
        f_between: f64,
    ) {
        let f_wheel = if self.unilateral {
            let lin = self.vehicle.kt() * (rm - xm[2]);
            (self.f_static + lin).max(0.0) - self.f_static - lin
        } else {
            0.0
        };
        col.exact.step(x, ra, rb);
        for ((xn, gf), gt) in x.iter_mut().zip(&col.gf).zip(&col.gt) {
            *xn += gf * f_between + gt * f_wheel;
        }
    }

    /// One step by RK4 in the plant's sub-steps (module doc).
    fn rk4(&mut self, x: &mut [f64; 4], r0: f64, r1: f64, u: &Command) {
        self.integrated += 1;
        let ks = self.stiffness(u);
        let d = self.resolve(u);
        let d = &d;
        let h = self.substep;
        let dr = r1 - r0;
        let road = |t: f64| r0 + dr * t;
        let add = |x: &[f64; 4], k: &[f64; 4], a: f64| -> [f64; 4] {
            std::array::from_fn(|i| x[i] + a * k[i])
        };
        for &[ta, tm, tb] in &self.fractions {
            let k1 = self.derivative(x, road(ta), d, ks);
            let k2 = self.derivative(&add(x, &k1, 0.5 * h), road(tm), d, ks);
            let k3 = self.derivative(&add(x, &k2, 0.5 * h), road(tm), d, ks);
            let k4 = self.derivative(&add(x, &k3, h), road(tb), d, ks);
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
        let f = self.forces(x, r, &self.resolve(u), self.stiffness(u));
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
        if self.linear_damper && self.forced.is_none() && self.in_region(x, r0) {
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

mod mr_plant;
pub use mr_plant::{MrCornerState, MrQuarterPlant};

#[cfg(test)]
mod tests;
