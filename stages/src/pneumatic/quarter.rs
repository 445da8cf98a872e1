//! The quarter car with the pneumatic force law in place of `ks·x`.
//!
//! ## Equations
//!
//! States `x = [xs, vs, xus, vus]` from static equilibrium as in
//! [`crate::sim`], plus the two chamber charges `Π = [Π1, Π2]`
//! ([`super::spring::Charge`]). With `z = xs - xus`, the spring force
//! `F(z, Π)` of [`DualChamberSpring::force_at`] and `W = ms g` (the weight
//! the schedule holds at ride height):
//!
//! ```text
//! ms  vs'  = F(z, Π) - W + cs (vus - vs)
//! mus vus' = kt (r - xus) - (F(z, Π) - W) - cs (vus - vs)
//! Π_i'     = n R T ṁ_i Π_i / (p_i V_i)        (valve flow, super::valve)
//! ```
//!
//! Between valve actions `Π` is constant and the chambers follow
//! `p V^n = const`. A control law ([`crate::laws`], e.g.
//! [`crate::laws::Passive`] or the thesis' lookup table
//! [`crate::laws::LookupTableLaw`]) commands a design `(ks, cs)` at every
//! control sample through the one closed loop on this car as a plant
//! ([`super::plant::PneumaticPlant`]); the design's
//! [`super::spring::Schedule`] gives the target charge. With
//! [`Valving::Instant`] the charge jumps to the target at the decision (the
//! thesis' instantaneous switch, now with the real force law); with
//! [`Valving::Flow`] the valves drive it there at the rate air can flow.
//! Damping switches at once in both. What a run records beyond the loop's
//! samples (pressures, switch records, damper energy) is
//! [`super::record`]'s.
//!
//! ## Integrator
//!
//! Exact stepping no longer applies. [`Integrator::Exponential`] (default)
//! splits the spring force into the design's linear part and a residual,
//! `F - W = -k0 z + N`, with `k0` the commanded design's `ks`, and steps
//!
//! ```text
//! x[k+1] = Φ x[k] + Γ1 u[k] + Γ2 (u[k+1] - u[k]),   u = [r, N]
//! ```
//!
//! with the same first-order-hold exponential as [`crate::sim`] (`Φ`, `Γ1`,
//! `Γ2` from the 8×8 augmented matrix exponential for the linear car with
//! `(k0, cs)`; road and residual linear within the step). The road's end
//! value is known; the residual's is extrapolated from the last two steps,
//! `N[k+1] ≈ 2 N[k] - N[k-1]`, and the charges advance by two-step
//! Adams–Bashforth, `Π[k+1] = Π[k] + h (3/2 Π'[k] - 1/2 Π'[k-1])`: an
//! explicit exponential multistep method of order 2 (Hochbruck & Ostermann
//! 2010, "Exponential integrators", *Acta Numerica* 19, §2.5). After a
//! switch (the residual or the charge jumps) the first step holds `N`
//! constant and uses Euler for `Π`. When the spring is nearly linear `N` is
//! nearly zero and the scheme is the exact discretisation. One force
//! evaluation (two `powf`) per step.
//!
//! [`Integrator::Rk4`] is classical fourth-order Runge–Kutta on all six
//! states with the road linear within the step: four force evaluations per
//! step, the reference the default is checked against.
//!
//! The step is the profile's sample period divided by `substeps`. Tests:
//! the default at 1 ms against RK4 at 0.1 ms, and against itself at 0.25 ms.
//!
//! Both schemes live in one kernel (the integrator's constants and a
//! `Copy` state of `x`, `Π`, the valves' transition and the multistep
//! memory), which the control-law plant [`super::plant::PneumaticPlant`]
//! steps, with the damper coefficient (or a force) as an input of the
//! step.

use super::spring::{Charge, DualChamberSpring};
use super::valve::Valves;
use crate::error::{ModelError, within};
use crate::sim::MAX_DT;
use crate::vehicle::Vehicle;
use nalgebra::SMatrix;

/// How the chamber charges follow a design change.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Valving {
    /// The charge jumps to the new design's schedule at the decision.
    Instant,
    /// Valves drive the charge toward the schedule at the rate air flows.
    Flow(Valves),
}

/// Time-stepping scheme (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integrator {
    /// Exponential (linear part exact) with second-order explicit
    /// correction; one force evaluation per step.
    Exponential,
    /// Classical RK4 on all states; four force evaluations per step.
    Rk4,
}

/// A quarter car on a dual-chamber pneumatic spring.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PneumaticCar {
    /// Masses and tire.
    pub vehicle: Vehicle,
    /// The spring.
    pub spring: DualChamberSpring,
    /// How charges follow design changes.
    pub valving: Valving,
    /// Time-stepping scheme.
    pub integrator: Integrator,
    substeps: usize,
}

impl PneumaticCar {
    /// Validates `substeps` (integration steps per profile sample) in
    /// `1..=1000`.
    pub fn new(
        vehicle: Vehicle,
        spring: DualChamberSpring,
        valving: Valving,
        integrator: Integrator,
        substeps: usize,
    ) -> Result<Self, ModelError> {
        within(
            "integration substeps per sample",
            "substeps",
            substeps as f64,
            "-",
            1.0,
            1000.0,
        )?;
        Ok(Self {
            vehicle,
            spring,
            valving,
            integrator,
            substeps,
        })
    }
    /// Integration steps per profile sample.
    pub fn substeps(&self) -> usize {
        self.substeps
    }
}

/// First-order-hold discretisation of the linear car `(k0, cs)` with inputs
/// `u = [r, N]` (module doc).
#[derive(Debug, Clone, Copy)]
pub(crate) struct ExpDisc {
    phi: [[f64; 4]; 4],
    /// Columns: `Γ1 r`, `Γ1 N`, `Γ2 r`, `Γ2 N` per state row.
    gam: [[f64; 4]; 4],
    /// The force-input column `Γ_F = ∫_0^h exp(A s) ds · b_F`,
    /// `b_F = [0, -1/ms, 0, 1/mus]ᵀ` of a damper force `F̄` held over the
    /// step (positive in the sense of `c·ż_def`): `b_F = -b_N`, so
    /// `Γ_F = -(Γ1 N)` (the zero-order-hold column of the residual).
    gf: [f64; 4],
}

impl ExpDisc {
    pub(crate) fn new(v: &Vehicle, k0: f64, cs: f64, h: f64) -> Self {
        let (ms, mus, kt) = (v.ms(), v.mus(), v.kt());
        let a = [
            [0.0, 1.0, 0.0, 0.0],
            [-k0 / ms, -cs / ms, k0 / ms, cs / ms],
            [0.0, 0.0, 0.0, 1.0],
            [k0 / mus, cs / mus, -(k0 + kt) / mus, -cs / mus],
        ];
        let b = [
            [0.0, 0.0],
            [0.0, 1.0 / ms],
            [0.0, 0.0],
            [kt / mus, -1.0 / mus],
        ];
        let mut m = SMatrix::<f64, 8, 8>::zeros();
        for i in 0..4 {
            for j in 0..4 {
                m[(i, j)] = a[i][j] * h;
            }
            for j in 0..2 {
                m[(i, 4 + j)] = b[i][j] * h;
            }
        }
        m[(4, 6)] = 1.0;
        m[(5, 7)] = 1.0;
        let e = m.exp();
        let mut phi = [[0.0; 4]; 4];
        let mut gam = [[0.0; 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                phi[i][j] = e[(i, j)];
                gam[i][j] = e[(i, 4 + j)];
            }
        }
        Self {
            phi,
            gam,
            gf: std::array::from_fn(|i| -gam[i][1]),
        }
    }

    #[inline(always)]
    fn step(&self, x: &[f64; 4], r0: f64, dr: f64, n0: f64, dn: f64) -> [f64; 4] {
        let p = &self.phi;
        let g = &self.gam;
        std::array::from_fn(|i| {
            p[i][0] * x[0]
                + p[i][1] * x[1]
                + p[i][2] * x[2]
                + p[i][3] * x[3]
                + g[i][0] * r0
                + g[i][1] * n0
                + g[i][2] * dr
                + g[i][3] * dn
        })
    }
}

/// The spring evaluated at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Eval {
    pub(crate) z: f64,
    pub(crate) p: [f64; 2],
    pub(crate) v: [f64; 2],
    pub(crate) force: f64,
}

/// The part of the car's state the integrator advances, a `Copy` value:
/// the mechanical state, the charges, the valves' transition (`from`,
/// `target`: the valve openings are a function of the charge and these two)
/// and the exponential multistep method's memory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Core {
    /// `[xs, vs, xus, vus]` from static equilibrium.
    pub(crate) x: [f64; 4],
    /// Charges `[Π1, Π2]` \[Pa\].
    pub(crate) c: [f64; 2],
    /// Charge at the last change of target (start of the transition).
    pub(crate) from: [f64; 2],
    /// The charge the valves are driving toward.
    pub(crate) target: [f64; 2],
    /// Residual and charge rates of the previous step, if still valid.
    pub(crate) prev: Option<(f64, [f64; 2])>,
}

impl Core {
    /// State `x` with charge `c` in place and settled (no transition, no
    /// step history).
    pub(crate) fn settled(x: [f64; 4], c: [f64; 2]) -> Self {
        Self {
            x,
            c,
            from: c,
            target: c,
            prev: None,
        }
    }

    /// A change of the commanded spring: the valves start from the current
    /// charge toward `target`; with `instant` the charge is replaced at
    /// once. The residual `N = F - W + k0 z` changes definition with `k0`,
    /// so the multistep memory is dropped.
    pub(crate) fn retarget(&mut self, target: [f64; 2], instant: bool) {
        self.from = self.c;
        self.target = target;
        if instant {
            self.c = self.target;
        }
        self.prev = None;
    }
}

/// What the damper does over one step, beside the spring (see
/// [`super::plant`] for the coefficient path's formulas).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum DamperInput {
    /// The design's own coefficient `cs`, inside `Φ`.
    Design,
    /// Coefficient `c` \[N·s/m\] instead of `cs`; `dc = c - cs`.
    Coefficient {
        /// The coefficient \[N·s/m\].
        c: f64,
        /// `c - cs` \[N·s/m\].
        dc: f64,
    },
    /// A force \[N\] in parallel with the design's damper, held over the
    /// step.
    Force(f64),
}

/// The integrator's constants: the car, the integration step and the
/// weight, and the midpoint-prediction factors of the coefficient path
/// ([`super::plant::PneumaticPlant`] steps with them).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Kernel {
    pub(crate) car: PneumaticCar,
    /// Integration step `h = dt / substeps` \[s\].
    pub(crate) h: f64,
    /// `W = ms g` \[N\].
    pub(crate) weight: f64,
    /// `(h/2)(1/ms + 1/mus)` \[s/kg\].
    half_m: f64,
    /// `(h/2)·kt/mus` \[1/s\].
    half_kt_mus: f64,
}

impl Kernel {
    /// The constants of `car` at sample period `dt` (validated: `1e-6 <=
    /// dt <= MAX_DT`).
    pub(crate) fn new(car: &PneumaticCar, dt: f64) -> Result<Self, ModelError> {
        within("time step", "dt", dt, "s", 1e-6, MAX_DT)?;
        let h = dt / car.substeps as f64;
        let v = &car.vehicle;
        let ms = v.ms();
        Ok(Self {
            car: *car,
            h,
            weight: ms * super::G,
            half_m: 0.5 * h * (1.0 / ms + 1.0 / v.mus()),
            half_kt_mus: 0.5 * h * v.kt() / v.mus(),
        })
    }

    #[inline]
    pub(crate) fn evaluate(&self, x: &[f64; 4], c: &[f64; 2]) -> Eval {
        let s = &self.car.spring;
        let z = x[0] - x[2];
        let (v1, v2) = s.volumes(z);
        let (p1, p2) = s.pressures(
            &Charge {
                pi1: c[0],
                pi2: c[1],
            },
            z,
        );
        Eval {
            z,
            p: [p1, p2],
            v: [v1, v2],
            force: s.force(p1, p2),
        }
    }

    /// The damper's work over one integration step \[J\], trapezoidal in
    /// the power `F_d ż_def` between the stroke rates `v0` and `v1` \[m/s\]
    /// at its ends: `½ h c (v0² + v1²)` for a coefficient `c` (the design's
    /// `cs` or `damper`'s), `½ h (cs (v0² + v1²) + F (v0 + v1))` with a
    /// force `F` in parallel.
    #[inline(always)]
    pub(crate) fn damper_work(&self, cs: f64, damper: DamperInput, v0: f64, v1: f64) -> f64 {
        match damper {
            DamperInput::Design => 0.5 * self.h * cs * (v0 * v0 + v1 * v1),
            DamperInput::Coefficient { c, .. } => 0.5 * self.h * c * (v0 * v0 + v1 * v1),
            DamperInput::Force(f) => 0.5 * self.h * (cs * (v0 * v0 + v1 * v1) + f * (v0 + v1)),
        }
    }

    /// Rates of the charges \[Pa/s\] at evaluation `e` (zero without valves).
    #[inline]
    fn charge_rates(&self, s: &Core, c: &[f64; 2], e: &Eval) -> [f64; 2] {
        match &self.car.valving {
            Valving::Instant => [0.0, 0.0],
            Valving::Flow(v) => {
                let sp = &self.car.spring;
                let (n, ps, pa) = (sp.n(), sp.p_supply(), sp.p_ambient());
                v.charge_rates(n, *c, s.from, s.target, e.p, e.v, ps, pa)
            }
        }
    }

    /// One exponential step (module doc) of `s` from road `ra` with road
    /// increment `dr`, on the discretisation `d` of the design `(k0, cs)`,
    /// `e` the spring at `s`; `damper` adds the coefficient's or the
    /// force's difference from `cs` as a force input held over the step.
    /// (Eight arguments: each is a distinct input of the hot step, and a
    /// struct around them would only move them through memory.) Always
    /// inlined into the plant's step, the loop's body (measured: +5 % on
    /// the pneumatic skyhook loop left out of line).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub(crate) fn step_exponential(
        &self,
        s: &mut Core,
        d: &ExpDisc,
        k0: f64,
        e: &Eval,
        ra: f64,
        dr: f64,
        damper: DamperInput,
    ) {
        let resid = e.force - self.weight + k0 * e.z;
        let rate = self.charge_rates(s, &s.c, e);
        let (dn, c_next) = match s.prev {
            Some((n_prev, r_prev)) => (
                resid - n_prev,
                [
                    s.c[0] + self.h * (1.5 * rate[0] - 0.5 * r_prev[0]),
                    s.c[1] + self.h * (1.5 * rate[1] - 0.5 * r_prev[1]),
                ],
            ),
            None => (0.0, [s.c[0] + self.h * rate[0], s.c[1] + self.h * rate[1]]),
        };
        let mut x = d.step(&s.x, ra, dr, resid, dn);
        match damper {
            DamperInput::Design => {}
            DamperInput::Coefficient { c, dc } => {
                // Midpoint stroke rate from the accelerations at the step's
                // start with `c` in force (super::plant module doc):
                // F̄ = (c - cs)(a - b c).
                let zd = s.x[1] - s.x[3];
                let a =
                    zd + (self.half_m * (e.force - self.weight) - self.half_kt_mus * (ra - s.x[2]));
                let b = self.half_m * zd;
                let mid = a - b * c;
                for (xi, g) in x.iter_mut().zip(&d.gf) {
                    *xi += (g * dc) * mid;
                }
            }
            DamperInput::Force(f) => {
                for (xi, g) in x.iter_mut().zip(&d.gf) {
                    *xi += g * f;
                }
            }
        }
        s.x = x;
        s.c = c_next;
        s.prev = Some((resid, rate));
    }

    #[inline]
    fn rhs(&self, s: &Core, y: &[f64; 6], r: f64, cs: f64, damper: DamperInput) -> [f64; 6] {
        let x = [y[0], y[1], y[2], y[3]];
        let c = [y[4], y[5]];
        let e = self.evaluate(&x, &c);
        let v = &self.car.vehicle;
        let f = match damper {
            DamperInput::Design => e.force - self.weight + cs * (y[3] - y[1]),
            DamperInput::Coefficient { c, .. } => e.force - self.weight + c * (y[3] - y[1]),
            DamperInput::Force(force) => e.force - self.weight + cs * (y[3] - y[1]) - force,
        };
        let rate = self.charge_rates(s, &c, &e);
        [
            y[1],
            f / v.ms(),
            y[3],
            (v.kt() * (r - y[2]) - f) / v.mus(),
            rate[0],
            rate[1],
        ]
    }

    /// One classical RK4 step of `s` on all six states, damper `cs` (or
    /// `damper`'s coefficient / added force).
    pub(crate) fn step_rk4(&self, s: &mut Core, cs: f64, ra: f64, dr: f64, damper: DamperInput) {
        let h = self.h;
        let y = [s.x[0], s.x[1], s.x[2], s.x[3], s.c[0], s.c[1]];
        let add = |y: &[f64; 6], k: &[f64; 6], sc: f64| -> [f64; 6] {
            std::array::from_fn(|i| y[i] + sc * k[i])
        };
        let k1 = self.rhs(s, &y, ra, cs, damper);
        let k2 = self.rhs(s, &add(&y, &k1, 0.5 * h), ra + 0.5 * dr, cs, damper);
        let k3 = self.rhs(s, &add(&y, &k2, 0.5 * h), ra + 0.5 * dr, cs, damper);
        let k4 = self.rhs(s, &add(&y, &k3, h), ra + dr, cs, damper);
        let y1: [f64; 6] =
            std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        s.x = [y1[0], y1[1], y1[2], y1[3]];
        s.c = [y1[4], y1[5]];
    }
}

/// The deflections `(z_lo, z_hi)` \[m\] between which both chamber volumes
/// of `car`'s spring are positive, with 1e-9 m to spare:
/// `z_lo = -V1(0)/A1`, `z_hi = V2(0)/A2`.
pub(crate) fn open_deflections(car: &PneumaticCar) -> (f64, f64) {
    let spring = car.spring;
    let (v10, v20) = spring.ride_height_volumes();
    (-v10 / spring.a1() + 1e-9, v20 / spring.a2() - 1e-9)
}

/// The error of a deflection `z` \[m\] outside `open` (a chamber volume
/// would vanish).
pub(crate) fn closed_chamber(z: f64, open: (f64, f64)) -> ModelError {
    let (z_lo, z_hi) = open;
    ModelError {
        quantity: "suspension deflection",
        symbol: "x",
        value: z,
        unit: "m",
        allowed: format!("inside ({z_lo:.4}, {z_hi:.4}), where both chamber volumes are positive"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closed_loop::simulate_law_history;
    use crate::hardware::Hardware;
    use crate::laws::{Law, Measured, Passive};
    use crate::plant::Command;
    use crate::pneumatic::PneumaticError;
    use crate::pneumatic::record::{PneumaticRun, linear_switch_events, simulate_pneumatic_run};
    use crate::pneumatic::spring::SpringParams;
    use crate::road::Profile;
    use crate::road::{Band, Course, Segment, synthesize};
    use crate::sim::rms;
    use crate::vehicle::Suspension;

    fn vehicle() -> Vehicle {
        Vehicle::new(504.5, 45.45, 170e3).unwrap()
    }

    /// Switches between two designs every `period` control ticks (every
    /// `period` samples with ideal hardware), starting on the first.
    struct Toggle(Suspension, Suspension, usize);
    impl Law for Toggle {
        fn designs(&self) -> Vec<Suspension> {
            vec![self.0, self.1]
        }
        fn start(&mut self, _period: f64) -> Result<Command, ModelError> {
            Ok(Command::Design(0))
        }
        fn command(&mut self, tick: usize, _m: &Measured) -> Command {
            Command::Design((tick / self.2) % 2)
        }
    }

    /// `law` on `car` over `p`, recorded ([`simulate_pneumatic_run`]).
    fn pneumatic(car: &PneumaticCar, p: &Profile, law: &mut impl Law) -> PneumaticRun {
        simulate_pneumatic_run(car, p, law, &Hardware::IDEAL).unwrap()
    }

    /// A nearly linear spring: piston areas and volumes so large that
    /// `A z / V ≈ 1e-4` at a centimetre of deflection (0.2 m² pistons,
    /// 20 m³ chambers, pressures ≈ 5 MPa). A mathematical limit, not a
    /// design.
    fn near_linear() -> DualChamberSpring {
        DualChamberSpring::new(SpringParams {
            a1: 0.2,
            a2: 0.198,
            v1_dead: 20.0,
            v2_dead: 20.0,
            stroke: 0.5,
            n: 1.4,
            p_ambient: 101_325.0,
            p_supply: 20e6,
        })
        .unwrap()
    }

    /// RMS sprung acceleration, suspension and tyre deflection.
    fn metrics(sprung: &[f64], stroke: &[f64], tire: &[f64]) -> [f64; 3] {
        [rms(sprung), rms(stroke), rms(tire)]
    }

    fn run_metrics(r: &PneumaticRun) -> [f64; 3] {
        let h = &r.history;
        metrics(
            &h.sprung_accel,
            &h.suspension_deflection,
            &h.tire_deflection,
        )
    }

    fn road(seconds: f64, seed: u64) -> Profile {
        let course = Course {
            segments: vec![
                Segment::new(64e-6, 100.0, 0.5 * seconds).unwrap(),
                Segment::new(256e-6, 100.0, 0.5 * seconds).unwrap(),
            ],
        };
        synthesize(&course, 1e-3, Band::THESIS, seed).unwrap()
    }

    /// With a nearly linear spring and instantaneous pressure changes the
    /// nonlinear time domain reproduces the exact linear one (the linear
    /// plant through the same closed loop, `Passive` and the same two-design
    /// toggle): RMS sprung acceleration, suspension and tire deflection
    /// within 1 % (found: below 1e-4), for both integrators; the switch
    /// records match the linear `-Δk z` and `½ Δk z²` within 1 %.
    #[test]
    fn near_linear_spring_reproduces_linear_simulation() {
        let v = vehicle();
        let p = road(20.0, 3);
        let a = Suspension::new(17600.0, 1500.0).unwrap();
        let b = Suspension::new(35200.0, 4500.0).unwrap();
        for integrator in [Integrator::Exponential, Integrator::Rk4] {
            let car = PneumaticCar::new(v, near_linear(), Valving::Instant, integrator, 1).unwrap();
            let linear = |law: &mut dyn Law| {
                let h = simulate_law_history(&v, &p, law, &Hardware::IDEAL).unwrap();
                let m = metrics(
                    &h.sprung_accel,
                    &h.suspension_deflection,
                    &h.tire_deflection,
                );
                (h, m)
            };
            let (_, lin) = linear(&mut Passive::new(a));
            let pn = pneumatic(&car, &p, &mut Passive::new(a));
            for (l, q) in lin.iter().zip(run_metrics(&pn)) {
                assert!(
                    (q / l - 1.0).abs() < 1e-2,
                    "{integrator:?} passive: {q} vs {l}"
                );
                assert!(
                    (q / l - 1.0).abs() < 1e-4,
                    "{integrator:?} passive: {q} vs {l}"
                );
            }
            let (lin, lin_metrics) = linear(&mut Toggle(a, b, 1000));
            let pn = pneumatic(&car, &p, &mut Toggle(a, b, 1000));
            for (l, q) in lin_metrics.iter().zip(run_metrics(&pn)) {
                assert!(
                    (q / l - 1.0).abs() < 1e-2,
                    "{integrator:?} toggle: {q} vs {l}"
                );
            }
            assert_eq!(pn.switches.len(), 19);
            let lin_events = linear_switch_events(&lin.ks, &lin.suspension_deflection);
            assert_eq!(lin_events.len(), 19);
            for (l, q) in lin_events.iter().zip(&pn.switches) {
                assert_eq!((l.n, l.ks_from, l.ks_to), (q.n, q.ks_from, q.ks_to));
            }
            for ev in &pn.switches {
                let scale = ev.linear_force_step.abs().max(1e-3);
                assert!((ev.force_step - ev.linear_force_step).abs() < 1e-2 * scale);
                let escale = ev.linear_energy_step.abs().max(1e-6);
                assert!((ev.energy_step - ev.linear_energy_step).abs() < 1e-2 * escale);
            }
            assert!(
                pn.history
                    .ks
                    .iter()
                    .all(|k| (k / 17600.0 - 1.0).abs() < 1e-9 || (k / 35200.0 - 1.0).abs() < 1e-9)
            );
        }
    }

    /// Integrator error with the realistic passenger spring, valve flow
    /// (independent and load-holding valves) and a toggle every 2 s, so
    /// transitions are under way much of the time: the default
    /// (exponential, 1 ms) against RK4 at 0.1 ms, and against itself at
    /// 0.25 ms. RMS metrics within 1e-4 relative, pointwise deflection
    /// within 1e-3 of its RMS, damper energy within 1e-4 (found: RMS
    /// ≈ 3e-6, pointwise ≈ 1.7e-4, damper energy ≈ 2.5e-5).
    #[test]
    fn integrator_error_against_finer_steps() {
        for load_holding in [false, true] {
            integrator_error_case(load_holding);
        }
    }

    fn integrator_error_case(load_holding: bool) {
        let v = vehicle();
        let p = road(8.0, 5);
        let a = Suspension::new(17600.0, 1500.0).unwrap();
        let b = Suspension::new(35200.0, 4500.0).unwrap();
        let spring = DualChamberSpring::passenger_car();
        let valves = Valving::Flow(
            super::super::valve::Valves::reference_set().with_load_holding(load_holding),
        );
        let run = |integrator, substeps| {
            let car = PneumaticCar::new(v, spring, valves, integrator, substeps).unwrap();
            pneumatic(&car, &p, &mut Toggle(a, b, 2000))
        };
        let coarse = run(Integrator::Exponential, 1);
        let fine = run(Integrator::Exponential, 4);
        let reference = run(Integrator::Rk4, 10);
        for other in [&fine, &reference] {
            for (c, f) in run_metrics(&coarse).iter().zip(run_metrics(other)) {
                assert!((c / f - 1.0).abs() < 1e-4, "{c} vs {f}");
            }
            let scale = rms(&other.history.suspension_deflection);
            let worst = coarse
                .history
                .suspension_deflection
                .iter()
                .zip(&other.history.suspension_deflection)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(worst < 1e-3 * scale, "worst {worst:e} vs rms {scale:e}");
            let ek = (coarse.damper_energy / other.damper_energy - 1.0).abs();
            assert!(ek < 1e-4, "damper energy {ek}");
        }
        // The stiffness lags the design: right after a switch to the stiff
        // design the recorded ks is still near the soft one.
        let ks = &coarse.history.ks;
        assert!(
            ks[2001] < 20000.0 && ks[3999] > 35000.0,
            "{} {}",
            ks[2001],
            ks[3999]
        );
        assert_eq!(coarse.outside_stroke, 0);
    }

    /// A design the spring cannot reach at this mass stops the run with the
    /// typed error; a car with no integration step per sample is refused.
    #[test]
    fn unreachable_design_is_an_error() {
        let v = vehicle();
        let p = road(1.0, 1);
        let car = PneumaticCar::new(
            v,
            DualChamberSpring::passenger_car(),
            Valving::Instant,
            Integrator::Exponential,
            1,
        )
        .unwrap();
        let soft = Suspension::new(5000.0, 3000.0).unwrap();
        match simulate_pneumatic_run(&car, &p, &mut Passive::new(soft), &Hardware::IDEAL) {
            Err(PneumaticError::Infeasible(e)) => assert_eq!(e.chamber, 2),
            other => panic!("{other:?}"),
        }
        assert!(PneumaticCar::new(v, car.spring, car.valving, car.integrator, 0).is_err());
    }
}
