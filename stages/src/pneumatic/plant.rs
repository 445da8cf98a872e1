//! The pneumatic quarter car ([`super::quarter`]) as a [`Plant`] and
//! [`QuarterPlant`], so every control law runs on it through the one loop
//! [`crate::closed_loop::run`].
//!
//! **Design table.** [`PneumaticPlant`] holds the table of designs a law
//! names ([`crate::laws::Law::designs`]), each with the target charge
//! `Π*_i` of its pressure schedule ([`super::DualChamberSpring::schedule`]
//! at the car's sprung mass) and the exponential integrator's
//! discretisation of the linear car `(ks_i, cs_i)` at the integration step
//! `h = dt / substeps` (`Φ_i`, `Γ1_i`, `Γ2_i`, inputs `[r, N]`, module doc
//! of [`super::quarter`]). Every design is checked against the spring's
//! reach when the plant is built ([`PneumaticPlant::new`]), so a law
//! naming an unreachable design is refused before the run, whether it
//! would switch to that design or not.
//!
//! **State** ([`PneumaticState`], a `Copy` value, so one plant runs many
//! simulations): the mechanical state `x = [xs, vs, xus, vus]`, the charges
//! `Π = [Π1, Π2]`, the valves' transition (the charge `Π_from` at the last
//! change of target and the target `Π*`: the valve openings are a function
//! of `Π`, `Π_from`, `Π*`, [`super::Valves::openings`]), the multistep
//! memory of the exponential integrator (`N[k-1]`, `Π'[k-1]`, or none right
//! after a change of spring), the index of the design whose spring is
//! commanded, and the spring evaluated at `(x, Π)` (`z`, `p_i`, `V_i`,
//! `F(z, Π)`): a cache, so that the signals at a sample and the step from
//! it share one force evaluation (two `powf`). The state is only made by [`QuarterPlant::stationary_state`] and
//! [`Plant::step`], which keep the cache equal to the spring at `(x, Π)`.
//! It also carries the energy the damper has taken since the start,
//! `E_d = ∫ F_d ż_def dt` \[J\], by the trapezoidal rule on the
//! integration steps: per step `h`, with the stroke rates `ż0`, `ż1` at its
//! ends, `E_d += ½ h c (ż0² + ż1²)` for the coefficient `c` in force (`cs`
//! or a [`Command::Damping`]'s), `½ h (cs (ż0² + ż1²) + F (ż0 + ż1))` with a
//! [`Command::Force`]'s `F` ([`PneumaticState::damper_energy`]).
//!
//! **Commands** (`W = ms g`, `z = xs - xus`, `ż_def = vs - vus`):
//!
//! * [`Command::Design`]`(i)`: the car runs design `i`. If `ks_i` differs
//!   from the commanded spring's ([`PneumaticPlant::changes_spring`]), the
//!   valves start a transition `Π_from = Π`, `Π* = Π*_i` and the
//!   multistep memory is dropped (the residual `N = F - W + k0 z` changes
//!   definition with `k0`); with [`Valving::Instant`] the charge jumps,
//!   `Π = Π*_i`. A new design with the same `ks` (an on-off law's soft and
//!   hard design) changes only the damper. The step is then
//!   `x⁺ = Φ_i x + Γ1_i [r, N] + Γ2_i Δ[r, N]` with `Π` by Adams–Bashforth
//!   (or RK4).
//! * [`Command::Damping`]` { design, c }`: the spring of `design` as above
//!   and the damper coefficient `c` \[N·s/m\] in place of `cs`. As in the
//!   linear plant ([`crate::plant`], force-input path), the part `cs` stays
//!   inside `Φ` and the rest enters as a force held over the step at its
//!   midpoint value, predicted from the accelerations at the step's start
//!   with `c` in force:
//!
//!   ```text
//!   x⁺ += Γ_F F̄,   Γ_F = ∫_0^h exp(A s) ds · b_F = -Γ1_N,   b_F = [0, -1/ms, 0, 1/mus]ᵀ
//!   F̄  = (c - cs)·(ż_def + (h/2) z̈_def⁺)
//!   (h/2) z̈_def⁺ = (h/2)(1/ms + 1/mus)(F(z, Π) - W - c ż_def) - (h/2)(kt/mus)(r - xus)
//!   ```
//!
//!   (`Γ1_N` the zero-order-hold column of the residual input, whose
//!   `b_N = [0, 1/ms, 0, -1/mus]ᵀ = -b_F`). The step's error from `F̄`
//!   is `O(h³)` for a coefficient held over the step (the linear plant's
//!   argument), the same order as the exponential integrator's own. With
//!   [`Integrator::Rk4`] `c` replaces `cs` in the right-hand side. With
//!   `c = cs` the path gives the design path's bits (tested). *Stability:*
//!   explicit in `F̄`, as the linear plant: `h·|c - cs|/m_e ≪ 1`,
//!   `m_e = ms·mus/(ms + mus)` (0.11 for the thesis car at 4500 N·s/m and
//!   1 ms).
//! * [`Command::Force`]` { design, force }`: the design's spring and damper
//!   plus `force` \[N\] in parallel with the damper, `F̄ = force` held over
//!   the step (RK4: subtracted from the suspension force).
//!
//! **Signals** at a sample ([`QuarterSignals`], the fields
//! [`crate::plant::QuarterCarPlant`] fills), with the command `u` in force
//! over the step that ended there: damper force `F_d = cs ż_def`
//! (`c ż_def`, `cs ż_def + force`), suspension force on the body
//! `f = F(z, Π) - W - F_d` (the pneumatic force law in place of
//! `ks (xus - xs)`), sprung acceleration `f / ms`, unsprung acceleration
//! `(kt (r - xus) - f) / mus`, suspension deflection `z`, tyre deflection
//! `xus - r`, body and wheel velocities `vs`, `vus`.
//!
//! **Start** ([`QuarterPlant::stationary_state`]): the linear car's
//! stationary state for the initial design
//! ([`crate::sim::stationary_state`]; with the commanded coefficient for a
//! [`Command::Damping`], as the linear plant), with that design's charge in
//! the chambers, no transition under way and no damper energy.
//!
//! **What a run records.** The loop's samples ([`plant_history`],
//! [`simulate_pneumatic_law`]) carry the signals; the stiffness the loop
//! records ([`crate::closed_loop::Sample::ks`]) is the commanded design's
//! `ks`, whereas with [`Valving::Flow`] the charge's ride-height stiffness
//! lags it ([`PneumaticPlant::charge_over_step`]). The chamber pressures,
//! that stiffness, the switch records and the damper energy are the
//! [`super::PneumaticObserver`]'s, on the same loop
//! ([`crate::closed_loop::run_observed`], [`super::simulate_pneumatic_run`]).
//! The pipeline's `pneumatic_run` values, first recorded from a loop of the
//! car's own, stay bit for bit (the golden tests of the pneumatic and the
//! heavy-vehicle experiments).
//!
//! **Past the chambers' reach.** [`Plant::step`] cannot fail: a deflection
//! at which a chamber volume vanishes would give NaN pressures from then on.
//! The plant refuses such a sample instead ([`QuarterPlant::admits`]), so
//! [`crate::closed_loop::run`] stops there with the deflection and the open
//! range `(-V1(0)/A1, V2(0)/A2)` (1 nm to spare) in the error.

use super::PneumaticError;
use super::quarter::{
    Core, DamperInput, Eval, ExpDisc, Integrator, Kernel, PneumaticCar, Valving, closed_chamber,
    open_deflections,
};
use super::spring::Charge;
use crate::closed_loop::{LawHistory, plant_any_history, plant_history};
use crate::error::ModelError;
use crate::hardware::Hardware;
use crate::laws::{AnyLaw, Law};
use crate::plant::{Command, MAX_DESIGNS, Plant, QuarterPlant, QuarterSignals};
use crate::road::Profile;
use crate::sim::{Outputs, stationary_state};
use crate::vehicle::{QuarterCar, Suspension};

/// Why the pneumatic plant never sees [`Command::Spring`]: its stiffness
/// moves with the chambers' charge (the valves are its lag), and the loop
/// refuses a law that commands a stiffness of its own on it.
const NO_SPRING: &str = "a spring command on the pneumatic plant (the loop refuses it)";

/// The state of a [`PneumaticPlant`] (module doc): mechanical state,
/// charges, valve transition, multistep memory, commanded design, the
/// spring evaluated there and the damper energy so far.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PneumaticState {
    core: Core,
    design: usize,
    eval: Eval,
    damper_energy: f64,
}

impl PneumaticState {
    /// The mechanical state `[xs, vs, xus, vus]` (from static equilibrium).
    pub fn x(&self) -> [f64; 4] {
        self.core.x
    }
    /// The chambers' current charge.
    pub fn charge(&self) -> Charge {
        Charge {
            pi1: self.core.c[0],
            pi2: self.core.c[1],
        }
    }
    /// The charge the valves are driving toward.
    pub fn target(&self) -> Charge {
        Charge {
            pi1: self.core.target[0],
            pi2: self.core.target[1],
        }
    }
    /// Chamber pressures `(p1, p2)` \[Pa\].
    pub fn pressures(&self) -> (f64, f64) {
        (self.eval.p[0], self.eval.p[1])
    }
    /// Spring force `F(z, Π)` \[N\] (it carries `W = ms g` at ride height).
    pub fn spring_force(&self) -> f64 {
        self.eval.force
    }
    /// Suspension deflection `z = xs - xus` \[m\].
    pub fn deflection(&self) -> f64 {
        self.eval.z
    }
    /// Index of the design whose spring is commanded.
    pub fn design(&self) -> usize {
        self.design
    }
    /// Energy the damper has taken since the start, `∫ F_d ż_def dt` \[J\]
    /// (trapezoidal rule on the integration steps, module doc).
    pub fn damper_energy(&self) -> f64 {
        self.damper_energy
    }
}

/// One design of the table: the design, its target charge and its
/// discretisation.
#[derive(Debug, Clone, Copy)]
struct PlantDesign {
    suspension: Suspension,
    charge: [f64; 2],
    disc: ExpDisc,
}

/// The pneumatic quarter car as a [`QuarterPlant`] (module doc).
#[derive(Debug, Clone)]
pub struct PneumaticPlant {
    kernel: Kernel,
    dt: f64,
    designs: Vec<PlantDesign>,
    /// Deflections \[m\] strictly inside which both chamber volumes are
    /// positive ([`super::quarter`]'s `open_deflections`).
    open: (f64, f64),
}

impl PneumaticPlant {
    /// `car` with the table `designs` (1 to [`MAX_DESIGNS`]) at sample
    /// period `dt` \[s\] (`1e-6 <= dt <= 2e-3`; the integration step is
    /// `dt / substeps`). Errors: the step or the table size out of range, a
    /// design the spring cannot reach at the car's sprung mass.
    pub fn new(
        car: &PneumaticCar,
        designs: &[Suspension],
        dt: f64,
    ) -> Result<Self, PneumaticError> {
        let kernel = Kernel::new(car, dt)?;
        if designs.is_empty() || designs.len() > MAX_DESIGNS {
            return Err(ModelError {
                quantity: "number of designs of a plant",
                symbol: "designs",
                value: designs.len() as f64,
                unit: "",
                allowed: format!("an integer in [1, {MAX_DESIGNS}]"),
            }
            .into());
        }
        let ms = car.vehicle.ms();
        let designs = designs
            .iter()
            .map(|&s| {
                let sch = car.spring.schedule(s.ks(), ms)?;
                Ok(PlantDesign {
                    suspension: s,
                    charge: [sch.p1, sch.p2],
                    disc: ExpDisc::new(&car.vehicle, s.ks(), s.cs(), kernel.h),
                })
            })
            .collect::<Result<Vec<_>, PneumaticError>>()?;
        Ok(Self {
            kernel,
            dt,
            designs,
            open: open_deflections(car),
        })
    }

    /// The car (vehicle, spring, valving, integrator).
    pub fn car(&self) -> &PneumaticCar {
        &self.kernel.car
    }

    /// The target charge of design `i` (its pressure schedule at ride
    /// height).
    pub fn design_charge(&self, i: usize) -> Charge {
        let c = self.designs[i].charge;
        Charge {
            pi1: c[0],
            pi2: c[1],
        }
    }

    /// Whether commanding design `i` at `st` changes the spring: `ks_i`
    /// differs from the commanded design's (then the valves start a
    /// transition, module doc).
    #[inline(always)]
    pub fn changes_spring(&self, st: &PneumaticState, i: usize) -> bool {
        self.designs[i].suspension.ks() != self.designs[st.design].suspension.ks()
    }

    /// The charge in force over the step from `st` under design `i`:
    /// design `i`'s target `Π*_i` when the command changes the spring with
    /// [`Valving::Instant`], else the charge of `st` (with
    /// [`Valving::Flow`] the valves move it only during the step).
    pub fn charge_over_step(&self, st: &PneumaticState, i: usize) -> Charge {
        if self.kernel.car.valving == Valving::Instant && self.changes_spring(st, i) {
            self.design_charge(i)
        } else {
            st.charge()
        }
    }
}

impl Plant for PneumaticPlant {
    type State = PneumaticState;
    type Road = f64;
    type Command = Command;
    type Signals = QuarterSignals;

    fn dt(&self) -> f64 {
        self.dt
    }

    /// The signals of the module doc.
    #[inline(always)]
    fn signals(&self, st: &PneumaticState, r: f64, u: &Command) -> QuarterSignals {
        let e = &st.eval;
        let x = &st.core.x;
        let w = self.kernel.weight;
        let v = &self.kernel.car.vehicle;
        // cs·(vus - vs) = -(cs·(vs - vus)) exactly: `f = F - W + cs (vus - vs)`
        // is `F - W - F_d` to the bit.
        let (f_susp, fd) = match *u {
            Command::Design(i) => {
                let cs = self.designs[i].suspension.cs();
                (e.force - w + cs * (x[3] - x[1]), cs * (x[1] - x[3]))
            }
            Command::Damping { c, .. } => (e.force - w + c * (x[3] - x[1]), c * (x[1] - x[3])),
            Command::Force { design, force } => {
                let cs = self.designs[design].suspension.cs();
                (
                    e.force - w + cs * (x[3] - x[1]) - force,
                    cs * (x[1] - x[3]) + force,
                )
            }
            Command::Spring { .. } => unreachable!("{NO_SPRING}"),
        };
        QuarterSignals {
            outputs: Outputs {
                sprung_accel: f_susp / v.ms(),
                unsprung_accel: (v.kt() * (r - x[2]) - f_susp) / v.mus(),
                suspension_deflection: e.z,
                tire_deflection: x[2] - r,
            },
            body_vel: x[1],
            wheel_vel: x[3],
            damper_force: fd,
            suspension_force: f_susp,
        }
    }

    /// The step of the module doc. Always inlined: the loop is compiled
    /// once per law, and where a crate compiles it for several (the
    /// observer's passive and lookup-table runs) LLVM would otherwise keep
    /// the step out of line, the state going through memory every sample
    /// (measured: +20 % on a recorded 10 s run).
    #[inline(always)]
    fn step(&mut self, st: &mut PneumaticState, r0: f64, r1: f64, u: &Command) {
        let k = &self.kernel;
        let i = u.design();
        if i != st.design {
            if self.changes_spring(st, i) {
                let instant = k.car.valving == Valving::Instant;
                st.core.retarget(self.designs[i].charge, instant);
                if instant {
                    st.eval = k.evaluate(&st.core.x, &st.core.c);
                }
            }
            st.design = i;
        }
        let d = &self.designs[i];
        let cs = d.suspension.cs();
        let damper = match *u {
            Command::Design(_) => DamperInput::Design,
            Command::Damping { c, .. } => DamperInput::Coefficient { c, dc: c - cs },
            Command::Force { force, .. } => DamperInput::Force(force),
            Command::Spring { .. } => unreachable!("{NO_SPRING}"),
        };
        let m = k.car.substeps();
        let dr = (r1 - r0) / m as f64;
        let stroke_rate = |c: &Core| c.x[1] - c.x[3];
        match k.car.integrator {
            Integrator::Exponential => {
                let k0 = d.suspension.ks();
                for j in 0..m {
                    let ra = r0 + dr * j as f64;
                    let v0 = stroke_rate(&st.core);
                    k.step_exponential(&mut st.core, &d.disc, k0, &st.eval, ra, dr, damper);
                    st.eval = k.evaluate(&st.core.x, &st.core.c);
                    st.damper_energy += k.damper_work(cs, damper, v0, stroke_rate(&st.core));
                }
            }
            Integrator::Rk4 => {
                for j in 0..m {
                    let ra = r0 + dr * j as f64;
                    let v0 = stroke_rate(&st.core);
                    k.step_rk4(&mut st.core, cs, ra, dr, damper);
                    st.damper_energy += k.damper_work(cs, damper, v0, stroke_rate(&st.core));
                }
                st.eval = k.evaluate(&st.core.x, &st.core.c);
            }
        }
    }
}

impl QuarterPlant for PneumaticPlant {
    fn designs(&self) -> usize {
        self.designs.len()
    }

    fn sprung_mass(&self) -> f64 {
        self.kernel.car.vehicle.ms()
    }

    #[inline(always)]
    fn design(&self, i: usize) -> Suspension {
        self.designs[i].suspension
    }

    /// Refuses a deflection outside the chambers' reach (or NaN), with the
    /// deflection and the open range in the error (module doc).
    #[inline(always)]
    fn admits(&self, signals: &QuarterSignals) -> Result<(), ModelError> {
        let z = signals.outputs.suspension_deflection;
        if z > self.open.0 && z < self.open.1 {
            Ok(())
        } else {
            Err(closed_chamber(z, self.open))
        }
    }

    /// The linear car's [`crate::sim::stationary_state`] for the command's
    /// design (with its coefficient for a [`Command::Damping`]; rest if the
    /// profile has no harmonics), with that design's charge in place
    /// (module doc).
    fn stationary_state(&self, profile: &Profile, u: &Command) -> PneumaticState {
        let i = u.design();
        let d = &self.designs[i];
        let s = match *u {
            Command::Damping { c, .. } if c.is_finite() && c >= 0.0 => {
                Suspension::new(d.suspension.ks(), c).unwrap_or(d.suspension)
            }
            _ => d.suspension,
        };
        let car = QuarterCar::new(self.kernel.car.vehicle, s);
        let x = stationary_state(&car, profile).unwrap_or([0.0; 4]);
        let core = Core::settled(x, d.charge);
        PneumaticState {
            eval: self.kernel.evaluate(&core.x, &core.c),
            core,
            design: i,
            damper_energy: 0.0,
        }
    }
}

/// Runs `law` on `car` over `profile` through `hardware` (the plant built
/// from the law's designs at the profile's step, [`crate::closed_loop::run`])
/// and records every sample. Errors: a design out of the spring's reach, the
/// loop's own errors, among them (from the plant) a deflection at which a
/// chamber volume vanishes.
pub fn simulate_pneumatic_law<L: Law + ?Sized>(
    car: &PneumaticCar,
    profile: &Profile,
    law: &mut L,
    hardware: &Hardware,
) -> Result<LawHistory, PneumaticError> {
    let mut plant = PneumaticPlant::new(car, &law.designs(), profile.dt)?;
    Ok(plant_history(&mut plant, profile, law, hardware)?)
}

/// [`simulate_pneumatic_law`] for an [`AnyLaw`], through
/// [`crate::closed_loop::run_any`] (the loop compiled for the law held).
pub fn simulate_pneumatic_any(
    car: &PneumaticCar,
    profile: &Profile,
    law: &mut AnyLaw,
    hardware: &Hardware,
) -> Result<LawHistory, PneumaticError> {
    let mut plant = PneumaticPlant::new(car, &law.designs(), profile.dt)?;
    Ok(plant_any_history(&mut plant, profile, law, hardware)?)
}

/// Fixtures shared by the tests of this module and of
/// [`crate::invariant_points`].
#[cfg(test)]
pub(crate) mod testkit {
    use super::super::spring::{DualChamberSpring, SpringParams};
    use super::super::valve::Valves;
    use super::*;
    use crate::vehicle::Vehicle;

    /// The thesis car's documented spring, `experiments/pneumatic.yaml`'s
    /// `pneumatic:` section as written there (ISO 15552 100/25 mm
    /// cylinder, 200 mm stroke, 6.7 L / 0.45 L dead volumes, `n` 1.4,
    /// 1000 kPa gauge supply).
    pub(crate) fn thesis_spring() -> DualChamberSpring {
        DualChamberSpring::new(SpringParams {
            a1: 7.853981634e-3,
            a2: 7.363107782e-3,
            v1_dead: 6.7e-3,
            v2_dead: 0.45e-3,
            stroke: 0.2,
            n: 1.4,
            p_ambient: 101_325.0,
            p_supply: 1_101_325.0,
        })
        .unwrap()
    }

    /// The file's valving: flow through the reference valves
    /// ([`Valves::reference_set`]) with load holding.
    pub(crate) fn thesis_flow() -> Valving {
        Valving::Flow(Valves::reference_set().with_load_holding(true))
    }

    /// `vehicle` on the thesis spring with `valving`, exponential
    /// integrator, one step per sample (the pipeline's default).
    pub(crate) fn thesis_car(vehicle: Vehicle, valving: Valving) -> PneumaticCar {
        PneumaticCar::new(
            vehicle,
            thesis_spring(),
            valving,
            Integrator::Exponential,
            1,
        )
        .unwrap()
    }
}

#[cfg(test)]
mod tests {
    use super::testkit::{thesis_car, thesis_flow, thesis_spring};
    use super::*;
    use crate::closed_loop::simulate_any_history;
    use crate::laws::Passive;
    use crate::laws::testkit::{ANY_LAWS, all_laws, any_name, lookup_parts, thesis_vehicle};
    use crate::pneumatic::simulate_pneumatic_run;
    use crate::road::{Band, Course, Segment, synthesize};
    use crate::sim::rms;

    fn same_bits(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
    }

    /// Holds one command.
    struct Hold(Vec<Suspension>, Command);
    impl Law for Hold {
        fn designs(&self) -> Vec<Suspension> {
            self.0.clone()
        }
        fn start(&mut self, _p: f64) -> Result<Command, ModelError> {
            Ok(self.1)
        }
        fn command(&mut self, _t: usize, _m: &crate::laws::Measured) -> Command {
            self.1
        }
    }

    fn class_c(dt: f64, seconds: f64) -> Profile {
        let course = Course {
            segments: vec![Segment::new(256e-6, 100.0, seconds).unwrap()],
        };
        synthesize(&course, dt, Band::THESIS, 8).unwrap()
    }

    /// The coefficient is an input of the step that leaves the design path
    /// alone: `Damping { c: cs }` and `Force { force: 0 }` on a design give
    /// the design command's bits, for both integrators.
    #[test]
    fn coefficient_equal_to_the_designs_is_the_design_path() {
        let v = thesis_vehicle();
        let p = class_c(1e-3, 10.0);
        let s = Suspension::new(26400.0, 1500.0).unwrap();
        for integrator in [Integrator::Exponential, Integrator::Rk4] {
            let car = PneumaticCar::new(v, thesis_spring(), thesis_flow(), integrator, 1).unwrap();
            let run = |u: Command| {
                simulate_pneumatic_law(&car, &p, &mut Hold(vec![s], u), &Hardware::IDEAL).unwrap()
            };
            let a = run(Command::Design(0));
            for u in [
                Command::Damping {
                    design: 0,
                    c: 1500.0,
                },
                Command::Force {
                    design: 0,
                    force: 0.0,
                },
            ] {
                let b = run(u);
                assert!(same_bits(&a.sprung_accel, &b.sprung_accel), "{u:?}");
                assert!(same_bits(&a.unsprung_accel, &b.unsprung_accel), "{u:?}");
                assert!(
                    same_bits(&a.suspension_deflection, &b.suspension_deflection),
                    "{u:?}"
                );
            }
        }
    }

    /// Coefficient path: `c = 3000` held on the design `(ks, 300)` against
    /// the design `(ks, 3000)` on the pneumatic spring: the largest
    /// deflection deviation over 20 s relative to its RMS is below 1e-3 at
    /// 1 ms and falls by ≈ 4 at 0.5 ms (second order; measured 4.0e-4 ->
    /// 9.8e-5, order 2.03).
    #[test]
    fn coefficient_path_converges_second_order() {
        let v = thesis_vehicle();
        let car = thesis_car(v, thesis_flow());
        let (base, target) = (
            Suspension::new(26400.0, 300.0).unwrap(),
            Suspension::new(26400.0, 3000.0).unwrap(),
        );
        let err = |dt: f64| {
            let p = class_c(dt, 20.0);
            let hw = &Hardware::IDEAL;
            let exact =
                simulate_pneumatic_law(&car, &p, &mut Hold(vec![target], Command::Design(0)), hw)
                    .unwrap();
            let u = Command::Damping {
                design: 0,
                c: 3000.0,
            };
            let forced = simulate_pneumatic_law(&car, &p, &mut Hold(vec![base], u), hw).unwrap();
            let worst = exact
                .suspension_deflection
                .iter()
                .zip(&forced.suspension_deflection)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            worst / rms(&exact.suspension_deflection)
        };
        let (e1, e2) = (err(1e-3), err(0.5e-3));
        let order = (e1 / e2).log2();
        println!("coefficient path: {e1:.3e} -> {e2:.3e}, order {order:.2}");
        assert!(e1 < 1e-3, "error at 1 ms: {e1:e}");
        assert!(
            order > 1.7 && order < 2.3,
            "order {order}: {e1:e} -> {e2:e}"
        );
    }

    /// Every law of `AnyLaw` (the exhaustive chain of `laws::testkit`, both
    /// damper ranges) on the thesis car with the documented spring and flow
    /// valving over 20 s of a class C road at 100 km/h: finite results and
    /// RMS sprung and unsprung acceleration, stroke and tyre deflection
    /// within a factor of 2 of the linear car's under the same law (found:
    /// within 5 %, the largest the stroke under ADD and clipped LQR on the
    /// wide range, +4.5 %). Prints the table with `--nocapture`.
    #[test]
    fn every_law_runs_on_the_pneumatic_spring() {
        let v = thesis_vehicle();
        let car = thesis_car(v, thesis_flow());
        let p = class_c(1e-3, 20.0);
        let parts = lookup_parts(&v);
        let mut names = vec![];
        println!("law | damper | RMS pneumatic / linear: z̈_s, z̈_us, z_def, y");
        for damper in [[1500.0, 4500.0], [300.0, 4500.0]] {
            for spec in all_laws(damper) {
                let build = || spec.build(&v, Some(&parts)).unwrap();
                let mut law = build();
                let name = any_name(&law);
                names.push(name);
                let pn = simulate_pneumatic_any(&car, &p, &mut law, &Hardware::IDEAL).unwrap();
                let lin = simulate_any_history(&v, &p, &mut build(), &Hardware::IDEAL).unwrap();
                let series = |h: &LawHistory| {
                    [
                        h.sprung_accel.clone(),
                        h.unsprung_accel.clone(),
                        h.suspension_deflection.clone(),
                        h.tire_deflection.clone(),
                    ]
                };
                let (a, b) = (series(&pn), series(&lin));
                let ratios: Vec<f64> = (0..4)
                    .map(|i| {
                        assert!(
                            a[i].iter().all(|x| x.is_finite()),
                            "{name} {damper:?}: signal {i} not finite"
                        );
                        rms(&a[i]) / rms(&b[i])
                    })
                    .collect();
                println!("{name} | {damper:?} | {ratios:.4?}");
                for r in ratios {
                    assert!((0.5..=2.0).contains(&r), "{name} {damper:?}: ratio {r}");
                }
            }
        }
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), ANY_LAWS, "every law of AnyLaw once: {names:?}");
    }

    /// A design out of the spring's reach, an empty table and a step above
    /// `MAX_DT` are refused when the plant is built.
    #[test]
    fn rejects_unreachable_designs_and_bad_tables() {
        let car = thesis_car(thesis_vehicle(), Valving::Instant);
        let ok = Suspension::new(26400.0, 1500.0).unwrap();
        let soft = Suspension::new(5000.0, 3000.0).unwrap();
        match PneumaticPlant::new(&car, &[ok, soft], 1e-3) {
            Err(PneumaticError::Infeasible(e)) => assert_eq!(e.chamber, 2),
            other => panic!("{other:?}"),
        }
        match PneumaticPlant::new(&car, &[], 1e-3) {
            Err(PneumaticError::Model(e)) => assert_eq!(e.symbol, "designs"),
            other => panic!("{other:?}"),
        }
        match PneumaticPlant::new(&car, &[ok], 5e-3) {
            Err(PneumaticError::Model(e)) => assert_eq!(e.symbol, "dt"),
            other => panic!("{other:?}"),
        }
    }

    /// Past the chambers' reach the loop itself stops: the soft 26.4 kN/m
    /// spring at 300 N·s/m on a road of 2048e-6 m³ (the bound of classes E and F) at 72 km/h
    /// strokes beyond the chambers. `closed_loop::run` on the plant returns
    /// the deflection error at the first sample outside the open range,
    /// every sample it reported before is finite and inside it with both
    /// chamber volumes positive, at the refused deflection a chamber is
    /// within 2 nm of closing (or closed) by the spring's volumes, and the
    /// recorded run (`simulate_pneumatic_run`) stops with the same error as
    /// `PneumaticError::Model` (what the pipeline maps to a model error).
    #[test]
    fn the_loop_stops_past_the_chambers_reach() {
        let car = thesis_car(thesis_vehicle(), Valving::Instant);
        let soft = Suspension::new(26400.0, 300.0).unwrap();
        let course = Course {
            segments: vec![Segment::new(2048e-6, 72.0, 20.0).unwrap()],
        };
        let p = synthesize(&course, 1e-3, Band::THESIS, 1).unwrap();
        let open = open_deflections(&car);
        // Chamber lengths `V_i(z)/A_i` [m] from the spring's volumes.
        let spring = car.spring;
        let lengths = |z: f64| {
            let (v1, v2) = spring.volumes(z);
            (v1 / spring.a1(), v2 / spring.a2())
        };
        let mut plant = PneumaticPlant::new(&car, &[soft], p.dt).unwrap();
        let mut seen = 0usize;
        let err = crate::closed_loop::run(
            &mut plant,
            &p,
            &mut Passive::new(soft),
            &Hardware::IDEAL,
            |_, s| {
                let z = s.signals.outputs.suspension_deflection;
                assert!(z.is_finite() && z > open.0 && z < open.1, "{z}");
                let (l1, l2) = lengths(z);
                assert!(l1 > 0.0 && l2 > 0.0, "{z}: {l1} {l2}");
                assert!(s.signals.outputs.sprung_accel.is_finite());
                seen += 1;
            },
        )
        .expect_err("the stroke passes the chambers' reach");
        assert!(seen > 0 && seen < p.steps(), "{seen} of {}", p.steps());
        assert_eq!(err.quantity, "suspension deflection", "{err}");
        assert!(!(err.value > open.0 && err.value < open.1), "{err}");
        let (l1, l2) = lengths(err.value);
        assert!(l1.min(l2) < 2e-9, "{err}: {l1} {l2}");
        let recorded = simulate_pneumatic_run(&car, &p, &mut Passive::new(soft), &Hardware::IDEAL)
            .expect_err("the recorded run stops there too");
        assert_eq!(recorded, PneumaticError::Model(err));
    }
}
