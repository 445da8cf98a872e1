//! One simulator loop for every controller: a quarter-car [`QuarterPlant`]
//! driven over a road profile by a [`Law`] through the [`Hardware`]
//! (sensors, control rate, damper lag).
//!
//! **Per simulation step `n`** (step `h`, control every `d` steps):
//!
//! 1. signals at sample `n` from the state, the road and the command that
//!    was in force over the step ending at `n` (what a sensor reads);
//! 2. if `n` is a control sample (`n mod d = 0`): read the sensors, ask the
//!    law for the command of the next control period (held in between);
//! 3. the damper lag turns the commanded coefficient into the applied one
//!    ([`crate::hardware`]); an ideal damper applies the command as is;
//! 4. report the sample (to [`run_observed`]'s sink with the plant's state
//!    at `n`), then step the plant.
//!
//! A design command on an ideal damper runs the exact discretisation of
//! that design, so the lookup table and on-off laws are exact; a
//! coefficient or force runs the force-input path of [`crate::plant`].
//! With ideal hardware and the law at every step, the [`Passive`] and
//! [`LookupTableLaw`] laws reproduce [`crate::sim::simulate`] with
//! [`crate::sim::Passive`] and [`crate::controller::Switched`] (no
//! stiffness lag) bit for bit (tested below).
//!
//! The run starts in the stationary response to the first segment of the
//! car under the law's initial command ([`QuarterPlant::stationary_state`]).
//! It stops with the plant's error at the first sample the plant does not
//! admit ([`QuarterPlant::admits`]: the pneumatic spring past a chamber's
//! reach), so no caller sees values the model does not describe.
//!
//! The loop is generic over the plant: the same laws run on the pneumatic
//! quarter car ([`crate::pneumatic::PneumaticPlant`]; [`plant_history`]
//! records any plant's run). [`run_observed`] also hands its sink the plant
//! and the state at each sample and returns the state the run ends in, so
//! what a plant's state holds beyond the signals is recorded from this one
//! loop: the pneumatic car's pressures, switch records and damper energy
//! ([`crate::pneumatic::PneumaticObserver`]).
//!
//! [`Passive`]: crate::laws::Passive
//! [`LookupTableLaw`]: crate::laws::LookupTableLaw

use crate::error::ModelError;
use crate::hardware::{Hardware, SensorSuite};
use crate::laws::{AnyLaw, Law, LawVisitor};
use crate::plant::{Command, QuarterCarPlant, QuarterPlant, QuarterSignals};
use crate::road::Profile;
use crate::vehicle::Vehicle;

/// What the loop reports at sample `n`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Physical signals at sample `n` (with the command in force over the
    /// step ending at `n`).
    pub signals: QuarterSignals,
    /// Command applied over the step from `n` (after the damper lag).
    pub applied: Command,
    /// Damper coefficient over the step from `n` \[N·s/m\] (its mean over
    /// the step with a lagging damper; NaN for a prescribed force).
    pub damping: f64,
    /// Stiffness over the step from `n` \[N/m\].
    pub ks: f64,
}

/// The damper between law and plant: a first-order lag on the
/// coefficient, or nothing (module doc of [`crate::hardware`]). One per
/// damper: the corner loop ([`crate::vehicles::corners`]) holds one a corner.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Actuator {
    lagged: bool,
    decay: f64,
    mean: f64,
    /// Coefficient at the current sample \[N·s/m\].
    c: f64,
}

/// Within this distance \[N·s/m\] a lagging coefficient snaps to a design's
/// own damping, so the exact path resumes.
const SNAP: f64 = 1e-6;

impl Actuator {
    /// The damper of `hardware` at step `dt` \[s\], starting at coefficient
    /// `c0` \[N·s/m\].
    pub(crate) fn new(hardware: &Hardware, dt: f64, c0: f64) -> Self {
        let (decay, mean) = hardware.damper.step_factors(dt);
        Actuator {
            lagged: !hardware.damper.is_ideal(),
            decay,
            mean,
            c: c0,
        }
    }

    /// The applied command for the step and the coefficient at its end;
    /// `cs(i)` is design `i`'s own damping \[N·s/m\].
    #[inline(always)]
    pub(crate) fn apply(&mut self, cs: impl Fn(usize) -> f64, cmd: Command) -> (Command, Command) {
        if !self.lagged {
            return (cmd, cmd);
        }
        let (design, target, exact) = match cmd {
            Command::Design(i) => (i, cs(i), true),
            Command::Damping { design, c } => (design, c, false),
            Command::Force { .. } => return (cmd, cmd),
        };
        let gap = self.c - target;
        if exact && gap.abs() <= SNAP {
            self.c = target;
            return (cmd, cmd);
        }
        let mean = target + gap * self.mean;
        self.c = target + gap * self.decay;
        (
            Command::Damping { design, c: mean },
            Command::Damping { design, c: self.c },
        )
    }
}

/// The damper coefficient a command holds (`cs(i)`: design `i`'s own
/// damping; NaN for a prescribed force) \[N·s/m\].
#[inline(always)]
pub(crate) fn held_coefficient(cs: impl Fn(usize) -> f64, u: &Command) -> f64 {
    match *u {
        Command::Design(i) => cs(i),
        Command::Damping { c, .. } => c,
        Command::Force { .. } => f64::NAN,
    }
}

fn coefficient<P: QuarterPlant>(plant: &P, u: &Command) -> f64 {
    held_coefficient(|i| plant.design(i).cs(), u)
}

/// Runs `law` on `plant` over `profile` through `hardware`; `sink(n,
/// sample)` observes every sample `n = 0..N-1` (module doc). `plant` must
/// hold the law's designs in the law's order and be discretised at the
/// profile's step.
pub fn run<P, L>(
    plant: &mut P,
    profile: &Profile,
    law: &mut L,
    hardware: &Hardware,
    mut sink: impl FnMut(usize, &Sample),
) -> Result<(), ModelError>
where
    P: QuarterPlant,
    L: Law + ?Sized,
{
    run_observed(plant, profile, law, hardware, |n, s, _, _| sink(n, s))?;
    Ok(())
}

/// [`run`] with the plant in view: `sink(n, sample, plant, state)`
/// observes every sample `n = 0..N-1` with `state` the plant's state there
/// (the one the sample's signals come from, before the step from `n`
/// under `sample.applied`), and the run returns the state it ends in
/// (after the step from the last sample). What a plant's state holds
/// beyond the signals (the pneumatic car's pressures, charges and damper
/// energy, [`crate::pneumatic::PneumaticObserver`]) is recorded from this
/// one loop.
pub fn run_observed<P, L>(
    plant: &mut P,
    profile: &Profile,
    law: &mut L,
    hardware: &Hardware,
    mut sink: impl FnMut(usize, &Sample, &P, &P::State),
) -> Result<P::State, ModelError>
where
    P: QuarterPlant,
    L: Law + ?Sized,
{
    let dt = profile.dt;
    if plant.dt() != dt {
        return Err(ModelError {
            quantity: "time step of the profile",
            symbol: "dt",
            value: dt,
            unit: "s",
            allowed: format!("the plant's step {} s", plant.dt()),
        });
    }
    let every = hardware.decimation(dt)?;
    let period = every as f64 * dt;
    let mut sensors = SensorSuite::new(hardware.sensors, period, plant.sprung_mass())?;
    let ideal_sensors = hardware.sensors.is_ideal();
    let first = law.start(period)?;
    if first.design() >= plant.designs() {
        return Err(ModelError {
            quantity: "design index of the law's initial command",
            symbol: "design",
            value: first.design() as f64,
            unit: "",
            allowed: format!("below the plant's {} designs", plant.designs()),
        });
    }
    let mut actuator = Actuator::new(hardware, dt, coefficient(plant, &first));
    let mut x = plant.stationary_state(profile, &first);
    let r = &profile.elevation;
    let mut cmd = first;
    let mut in_force = first;
    let mut tick = 0usize;
    let mut countdown = 0usize;
    for n in 0..profile.steps() {
        let signals = plant.signals(&x, r[n], &in_force);
        plant.admits(&signals)?;
        if countdown == 0 {
            // Two calls rather than one on a merged value: the ideal
            // readings can then stay in registers when the law is inlined
            // (a reading assembled in memory from two paths costs a
            // store-forwarding stall on the loop's critical path).
            cmd = if ideal_sensors {
                law.command(tick, &sensors.ideal(&signals))
            } else {
                law.command(tick, &sensors.read(&signals))
            };
            tick += 1;
            countdown = every;
        }
        countdown -= 1;
        let (applied, end) = actuator.apply(|i| plant.design(i).cs(), cmd);
        let ks = plant.design(applied.design()).ks();
        sink(
            n,
            &Sample {
                signals,
                applied,
                damping: coefficient(plant, &applied),
                ks,
            },
            plant,
            &x,
        );
        plant.step(&mut x, r[n], r[n + 1], &applied);
        in_force = end;
    }
    Ok(x)
}

/// [`run`] for the law an [`AnyLaw`] holds, dispatched once
/// ([`AnyLaw::visit`]): the loop is compiled for each law, its step fully
/// inlined with the readings in registers.
pub fn run_any<P: QuarterPlant>(
    plant: &mut P,
    profile: &Profile,
    law: &mut AnyLaw,
    hardware: &Hardware,
    sink: impl FnMut(usize, &Sample),
) -> Result<(), ModelError> {
    struct Run<'a, P, S> {
        plant: &'a mut P,
        profile: &'a Profile,
        hardware: &'a Hardware,
        sink: S,
    }
    impl<P: QuarterPlant, S: FnMut(usize, &Sample)> LawVisitor for Run<'_, P, S> {
        type Output = Result<(), ModelError>;
        fn visit<L: Law>(self, law: &mut L) -> Self::Output {
            run(self.plant, self.profile, law, self.hardware, self.sink)
        }
    }
    law.visit(Run {
        plant,
        profile,
        hardware,
        sink,
    })
}

/// Time histories of a closed-loop run, one entry per sample.
#[derive(Debug, Clone, Default)]
pub struct LawHistory {
    /// Step \[s\].
    pub dt: f64,
    /// Sprung acceleration \[m/s²\].
    pub sprung_accel: Vec<f64>,
    /// Unsprung acceleration \[m/s²\].
    pub unsprung_accel: Vec<f64>,
    /// Suspension deflection (stroke) \[m\].
    pub suspension_deflection: Vec<f64>,
    /// Tire deflection \[m\].
    pub tire_deflection: Vec<f64>,
    /// Stroke rate `ż_def` \[m/s\].
    pub stroke_vel: Vec<f64>,
    /// Damper force at the sample \[N\].
    pub damper_force: Vec<f64>,
    /// Damper coefficient over the step from each sample \[N·s/m\].
    pub damping: Vec<f64>,
    /// Stiffness over the step from each sample \[N/m\].
    pub ks: Vec<f64>,
    /// Design index in force over the step from each sample.
    pub design: Vec<u8>,
}

impl LawHistory {
    fn with_capacity(dt: f64, n: usize) -> Self {
        Self {
            dt,
            sprung_accel: Vec::with_capacity(n),
            unsprung_accel: Vec::with_capacity(n),
            suspension_deflection: Vec::with_capacity(n),
            tire_deflection: Vec::with_capacity(n),
            stroke_vel: Vec::with_capacity(n),
            damper_force: Vec::with_capacity(n),
            damping: Vec::with_capacity(n),
            ks: Vec::with_capacity(n),
            design: Vec::with_capacity(n),
        }
    }

    fn push(&mut self, s: &Sample) {
        let o = &s.signals.outputs;
        self.sprung_accel.push(o.sprung_accel);
        self.unsprung_accel.push(o.unsprung_accel);
        self.suspension_deflection.push(o.suspension_deflection);
        self.tire_deflection.push(o.tire_deflection);
        self.stroke_vel.push(s.signals.stroke_vel());
        self.damper_force.push(s.signals.damper_force);
        self.damping.push(s.damping);
        self.ks.push(s.ks);
        self.design.push(s.applied.design() as u8);
    }
}

/// Runs `law` on `plant` ([`run`]) and records every sample. `plant` must
/// hold the law's designs in the law's order (any [`QuarterPlant`]: the
/// linear car, the pneumatic car of [`crate::pneumatic::PneumaticPlant`]).
pub fn plant_history<P: QuarterPlant, L: Law + ?Sized>(
    plant: &mut P,
    profile: &Profile,
    law: &mut L,
    hardware: &Hardware,
) -> Result<LawHistory, ModelError> {
    let mut h = LawHistory::with_capacity(profile.dt, profile.steps());
    run(plant, profile, law, hardware, |_, s| h.push(s))?;
    Ok(h)
}

/// [`plant_history`] for an [`AnyLaw`], through [`run_any`] (the loop
/// compiled for the law held).
pub fn plant_any_history<P: QuarterPlant>(
    plant: &mut P,
    profile: &Profile,
    law: &mut AnyLaw,
    hardware: &Hardware,
) -> Result<LawHistory, ModelError> {
    let mut h = LawHistory::with_capacity(profile.dt, profile.steps());
    run_any(plant, profile, law, hardware, |_, s| h.push(s))?;
    Ok(h)
}

/// Builds the plant for `law` on `vehicle` at the profile's step, runs it
/// ([`run`]) and records every sample.
pub fn simulate_law_history<L: Law + ?Sized>(
    vehicle: &Vehicle,
    profile: &Profile,
    law: &mut L,
    hardware: &Hardware,
) -> Result<LawHistory, ModelError> {
    let mut plant = QuarterCarPlant::new(*vehicle, &law.designs(), profile.dt)?;
    plant_history(&mut plant, profile, law, hardware)
}

/// [`simulate_law_history`] for an [`AnyLaw`], through [`run_any`]
/// (the loop compiled for the law held).
pub fn simulate_any_history(
    vehicle: &Vehicle,
    profile: &Profile,
    law: &mut AnyLaw,
    hardware: &Hardware,
) -> Result<LawHistory, ModelError> {
    let mut plant = QuarterCarPlant::new(*vehicle, &law.designs(), profile.dt)?;
    plant_any_history(&mut plant, profile, law, hardware)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::{LookupSettings, LookupTable, Switched};
    use crate::hardware::Damper;
    use crate::laws::{
        DamperRange, LookupSkyhook, LookupTableLaw, Measured, Passive, SkyhookContinuous,
        SkyhookOnOff,
    };
    use crate::road::{Band, Course, Segment, synthesize};
    use crate::sim::{self, rms};
    use crate::vehicle::Suspension;

    use crate::laws::testkit::{
        switching_designs as designs, switching_thresholds as thresholds, thesis_vehicle,
    };

    /// A road that takes the lookup table through several states.
    fn switching_profile() -> Profile {
        let course = Course {
            segments: vec![
                Segment::new(16e-6, 100.0, 30.0).unwrap(),
                Segment::new(1024e-6, 100.0, 30.0).unwrap(),
                Segment::new(64e-6, 100.0, 30.0).unwrap(),
            ],
        };
        synthesize(&course, 1e-3, Band::THESIS, 3).unwrap()
    }

    /// Holds one command: a law "at constant c".
    struct Hold(Vec<Suspension>, Command);
    impl Law for Hold {
        fn designs(&self) -> Vec<Suspension> {
            self.0.clone()
        }
        fn start(&mut self, _p: f64) -> Result<Command, ModelError> {
            Ok(self.1)
        }
        fn command(&mut self, _t: usize, _m: &Measured) -> Command {
            self.1
        }
    }

    fn same_bits(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
    }

    /// The new loop is the old one: the lookup table through
    /// `LookupTableLaw` against `sim::simulate_history` with `Switched` (no
    /// stiffness lag) on a 90 s three-class course, and `laws::Passive`
    /// against `sim::Passive`: every output and the state sequence bit for
    /// bit.
    #[test]
    fn lookup_and_passive_are_bit_identical_to_sim() {
        let v = thesis_vehicle();
        let p = switching_profile();
        let lut = || LookupTable::new(LookupSettings::default(), thresholds()).unwrap();
        let mut old_pol = Switched::new(lut(), designs(), p.dt, None).unwrap();
        let old = sim::simulate_history(&v, &p, &mut old_pol).unwrap();
        let mut law = LookupTableLaw::new(lut(), designs());
        let new = simulate_law_history(&v, &p, &mut law, &Hardware::IDEAL).unwrap();
        assert!(old_pol.controller.switches() >= 2, "the course must switch");
        assert_eq!(law.controller.switches(), old_pol.controller.switches());
        assert!(same_bits(&old.sprung_accel, &new.sprung_accel));
        assert!(same_bits(&old.unsprung_accel, &new.unsprung_accel));
        assert!(same_bits(
            &old.suspension_deflection,
            &new.suspension_deflection
        ));
        assert!(same_bits(&old.tire_deflection, &new.tire_deflection));
        assert!(same_bits(&old.ks, &new.ks));
        let old_states: Vec<u8> = old.state.iter().map(|s| s - 1).collect();
        assert_eq!(old_states, new.design);

        let s = designs()[2];
        let old = sim::simulate_history(&v, &p, &mut sim::Passive(s)).unwrap();
        let new = simulate_law_history(&v, &p, &mut Passive::new(s), &Hardware::IDEAL).unwrap();
        assert!(same_bits(&old.sprung_accel, &new.sprung_accel));
        assert!(same_bits(&old.tire_deflection, &new.tire_deflection));
    }

    /// `AnyLaw` is only a dispatcher: its run (loop compiled per law), its
    /// `Law` impl (a match per step) and the law itself through `dyn Law`
    /// give the same bits.
    #[test]
    fn any_law_dispatch_changes_nothing() {
        let v = reference_vehicle();
        let p = reference_profile(0.5e-3, 5.0);
        let r = DamperRange::new(300.0, 3000.0).unwrap();
        let law = SkyhookContinuous::new(20e3, r, 2500.0).unwrap();
        let a = simulate_any_history(&v, &p, &mut AnyLaw::from(law), &Hardware::IDEAL).unwrap();
        let b = simulate_law_history(&v, &p, &mut AnyLaw::from(law), &Hardware::IDEAL).unwrap();
        let mut direct = law;
        let d: &mut dyn Law = &mut direct;
        let c = simulate_law_history(&v, &p, d, &Hardware::IDEAL).unwrap();
        assert!(same_bits(&a.sprung_accel, &b.sprung_accel));
        assert!(same_bits(&a.sprung_accel, &c.sprung_accel));
        assert!(same_bits(&a.damping, &c.damping));
    }

    fn reference_vehicle() -> Vehicle {
        Vehicle::new(400.0, 50.0, 250e3).unwrap()
    }

    fn reference_profile(dt: f64, seconds: f64) -> Profile {
        let course = Course {
            segments: vec![Segment::new(256e-6, 72.0, seconds).unwrap()],
        };
        synthesize(&course, dt, Band::THESIS, 8).unwrap()
    }

    fn rms_metrics(h: &[&[f64]; 4]) -> [f64; 4] {
        std::array::from_fn(|i| rms(h[i]))
    }

    fn law_rms(h: &LawHistory) -> [f64; 4] {
        rms_metrics(&[
            &h.sprung_accel,
            &h.suspension_deflection,
            &h.tire_deflection,
            &h.unsprung_accel,
        ])
    }

    fn passive_rms(v: &Vehicle, p: &Profile, s: Suspension) -> [f64; 4] {
        let h = sim::simulate_history(v, p, &mut sim::Passive(s)).unwrap();
        rms_metrics(&[
            &h.sprung_accel,
            &h.suspension_deflection,
            &h.tire_deflection,
            &h.unsprung_accel,
        ])
    }

    /// Must-show, cached on-off path: an on-off table `(ks, c_min), (ks, c)`
    /// held on its second design gives the passive run of `(ks, c)` to
    /// 1e-12 relative on every RMS metric (sprung and unsprung
    /// acceleration, stroke, tire deflection).
    #[test]
    fn constant_c_on_the_cached_path_is_the_passive_run() {
        let v = reference_vehicle();
        let p = reference_profile(0.5e-3, 20.0);
        let (soft, hard) = (
            Suspension::new(20e3, 300.0).unwrap(),
            Suspension::new(20e3, 1500.0).unwrap(),
        );
        let mut law = Hold(vec![soft, hard], Command::Design(1));
        let h = simulate_law_history(&v, &p, &mut law, &Hardware::IDEAL).unwrap();
        let (a, b) = (law_rms(&h), passive_rms(&v, &p, hard));
        for i in 0..4 {
            assert!(
                (a[i] / b[i] - 1.0).abs() <= 1e-12,
                "{i}: {} vs {}",
                a[i],
                b[i]
            );
        }
    }

    /// Must-show, force-input path: a coefficient held at `c = 1500` above
    /// the base design `c_min = 300` against the passive run of
    /// `(ks, 1500)`: the largest relative RMS deviation over the four
    /// metrics is O(dt) (in fact O(dt²), plant module doc): it is below
    /// 1e-3 at 1 ms and falls by more than 3 at 0.5 ms (measured 2.7e-4 ->
    /// 6.6e-5, the unsprung acceleration).
    #[test]
    fn constant_c_on_the_force_path_converges_to_the_passive_run() {
        let v = reference_vehicle();
        let soft = Suspension::new(20e3, 300.0).unwrap();
        let target = Suspension::new(20e3, 1500.0).unwrap();
        let dev = |dt: f64| {
            let p = reference_profile(dt, 20.0);
            let mut law = Hold(
                vec![soft],
                Command::Damping {
                    design: 0,
                    c: 1500.0,
                },
            );
            let h = simulate_law_history(&v, &p, &mut law, &Hardware::IDEAL).unwrap();
            let (a, b) = (law_rms(&h), passive_rms(&v, &p, target));
            (0..4)
                .map(|i| (a[i] / b[i] - 1.0).abs())
                .fold(0.0, f64::max)
        };
        let (e1, e2) = (dev(1e-3), dev(0.5e-3));
        assert!(e1 < 1e-3, "{e1:e}");
        assert!(e1 / e2 > 3.0, "{e1:e} -> {e2:e}");
    }

    /// No algebraic loop: the body acceleration an ADD-type law reads at
    /// sample `n` is the one recorded there, computed with the command in
    /// force over the step ending at `n` (within one rounding: the sensor
    /// multiplies by `1/ms`), not the one its own command causes from `n` on
    /// (which differs on every switch).
    #[test]
    fn a_law_sees_the_last_sample() {
        struct Spy(crate::laws::Add, Vec<f64>);
        impl Law for Spy {
            fn designs(&self) -> Vec<Suspension> {
                self.0.designs()
            }
            fn start(&mut self, p: f64) -> Result<Command, ModelError> {
                self.0.start(p)
            }
            fn command(&mut self, t: usize, m: &Measured) -> Command {
                self.1.push(m.body_accel);
                self.0.command(t, m)
            }
        }
        let v = reference_vehicle();
        let p = reference_profile(0.5e-3, 5.0);
        let r = DamperRange::new(300.0, 3000.0).unwrap();
        let mut spy = Spy(crate::laws::Add::new(20e3, r).unwrap(), vec![]);
        let h = simulate_law_history(&v, &p, &mut spy, &Hardware::IDEAL).unwrap();
        let mut switches = 0;
        for n in 0..h.sprung_accel.len() {
            let (seen, recorded) = (spy.1[n], h.sprung_accel[n]);
            assert!((seen - recorded).abs() <= 2.0 * f64::EPSILON * recorded.abs());
            if n > 0 && h.design[n] != h.design[n - 1] {
                switches += 1;
                // The acceleration right after the switch, with the new
                // damper, at the same state:
                let c = if h.design[n] == 1 { 3000.0 } else { 300.0 };
                let caused = (-20e3 * h.suspension_deflection[n] - c * h.stroke_vel[n]) / 400.0;
                assert!((caused - seen).abs() > 1e-6, "{n}");
            }
        }
        assert!(switches > 100);
    }

    /// The control rate holds the command between control samples: at
    /// 500 Hz on a 2 kHz simulation an on-off law changes its design only
    /// on every fourth sample.
    #[test]
    fn control_rate_holds_commands() {
        let v = reference_vehicle();
        let p = reference_profile(0.5e-3, 5.0);
        let r = DamperRange::new(300.0, 3000.0).unwrap();
        let mut law = SkyhookOnOff::new(20e3, r).unwrap();
        let hw = Hardware {
            control_rate_hz: Some(500.0),
            ..Hardware::IDEAL
        };
        let h = simulate_law_history(&v, &p, &mut law, &hw).unwrap();
        let changes: Vec<usize> = (1..h.design.len())
            .filter(|&n| h.design[n] != h.design[n - 1])
            .collect();
        assert!(changes.len() > 50);
        assert!(changes.iter().all(|n| n % 4 == 0));
    }

    /// A lagging damper: a switch of the commanded coefficient from c_min
    /// to c_max is followed by the exact first-order response, sampled as
    /// the step means (module doc of `hardware`, 1e-9 relative), then snaps
    /// to the exact hard design; a lagging damper that starts settled runs
    /// the exact path (bit for bit the ideal run).
    #[test]
    fn damper_lag_follows_first_order() {
        let v = reference_vehicle();
        let p = reference_profile(0.5e-3, 2.0);
        let soft = Suspension::new(20e3, 300.0).unwrap();
        let hard = Suspension::new(20e3, 3000.0).unwrap();
        let tau = 0.01;
        let hw = Hardware {
            damper: Damper::new(tau).unwrap(),
            ..Hardware::IDEAL
        };
        let mut law = Hold(vec![soft, hard], Command::Design(1));
        // A step command: soft before the run, hard from its first sample.
        struct Step(Vec<Suspension>);
        impl Law for Step {
            fn designs(&self) -> Vec<Suspension> {
                self.0.clone()
            }
            fn start(&mut self, _p: f64) -> Result<Command, ModelError> {
                Ok(Command::Design(0))
            }
            fn command(&mut self, _t: usize, _m: &Measured) -> Command {
                Command::Design(1)
            }
        }
        let h = simulate_law_history(&v, &p, &mut Step(vec![soft, hard]), &hw).unwrap();
        let dt = p.dt;
        for n in 0..200 {
            let t0 = n as f64 * dt;
            // mean of c(t) = 3000 - 2700 e^{-t/τ} over [t0, t0 + dt]
            let mean = 3000.0 - 2700.0 * tau / dt * ((-t0 / tau).exp() - (-(t0 + dt) / tau).exp());
            assert!((h.damping[n] - mean).abs() < 1e-9 * mean, "{n}");
        }
        assert_eq!(*h.damping.last().unwrap(), 3000.0);
        assert_eq!(*h.design.last().unwrap(), 1);
        let settled = Hardware {
            damper: Damper::new(tau).unwrap(),
            ..Hardware::IDEAL
        };
        let a = simulate_law_history(&v, &p, &mut law, &settled).unwrap();
        let b = simulate_law_history(&v, &p, &mut law, &Hardware::IDEAL).unwrap();
        assert!(same_bits(&a.sprung_accel, &b.sprung_accel));
    }

    /// Realistic sensors change a velocity-driven law's run but keep it
    /// close: skyhook continuous with leaky-integrated velocities (0.2 Hz
    /// leak), filtered stroke rate (100 Hz) and small noise stays within
    /// 10 % of the ideal-sensor run's RMS body acceleration; the same seed
    /// gives the same run.
    #[test]
    fn estimated_velocities_stay_close() {
        let v = reference_vehicle();
        let p = reference_profile(0.5e-3, 30.0);
        let r = DamperRange::new(300.0, 3000.0).unwrap();
        let real = Hardware {
            sensors: crate::laws::testkit::realistic_sensors(),
            ..Hardware::IDEAL
        };
        let run = |hw: &Hardware| {
            let mut law = SkyhookContinuous::new(20e3, r, 2500.0).unwrap();
            simulate_law_history(&v, &p, &mut law, hw).unwrap()
        };
        let (ideal, noisy, again) = (run(&Hardware::IDEAL), run(&real), run(&real));
        let (a, b) = (rms(&ideal.sprung_accel), rms(&noisy.sprung_accel));
        assert!(a != b && (b / a - 1.0).abs() < 0.1, "{a} vs {b}");
        assert!(same_bits(&noisy.sprung_accel, &again.sprung_accel));
    }

    /// Lookup + skyhook: the spring is always one of the table's springs
    /// and changes with the classifier's state on a three-class course;
    /// the coefficient stays in the damper's range.
    #[test]
    fn lookup_skyhook_uses_table_springs() {
        let v = thesis_vehicle();
        let p = switching_profile();
        let r = DamperRange::new(300.0, 4500.0).unwrap();
        let lut = LookupTable::new(LookupSettings::default(), thresholds()).unwrap();
        let mut law = LookupSkyhook::new(lut, designs(), r, 2500.0).unwrap();
        let h = simulate_law_history(&v, &p, &mut law, &Hardware::IDEAL).unwrap();
        let springs: Vec<f64> = designs().iter().map(|d| d.ks()).collect();
        assert!(h.ks.iter().all(|k| springs.contains(k)));
        assert!(h.damping.iter().all(|c| (300.0..=4500.0).contains(c)));
        assert!(law.controller.switches() >= 1);
    }
}
