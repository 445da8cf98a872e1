//! The one simulation loop: a plant of `C` controlled corners
//! ([`CornerPlant`]) driven over one road track per corner by the laws of
//! those corners ([`CornerLaws`]) through the [`Hardware`] (sensors,
//! control rate, damper lag), one sensor set and one damper per corner.
//! A quarter car ([`QuarterPlant`]: the linear and the pneumatic car) is a
//! one-corner plant and a [`Law`] a one-corner controller (blanket impls);
//! the half and full car of [`crate::vehicles::car_plant`] are 2- and
//! 4-corner plants, which the adapters of [`crate::vehicles::corners`]
//! drive with one law per corner or the road classified once.
//!
//! **Per simulation step `n`** (step `h`, control every `d` steps):
//!
//! 1. signals at sample `n` from the state, the roads and the commands
//!    that were in force over the step ending at `n` (what a sensor
//!    reads); the plant may refuse the sample ([`CornerPlant::admit`]);
//! 2. if `n` is a control sample (`n mod d = 0`): each corner's sensors
//!    read ([`CornerPlant::reading`], plus their noise), the laws return
//!    the commands of the next control period (held in between);
//! 3. at every sample the laws may pass a command from one corner to
//!    another ([`CornerLaws::follow`]: a car's rear axle taking the state
//!    its front axle had a wheelbase back);
//! 4. each corner's damper lag turns its command into the applied one
//!    ([`crate::hardware`]); an ideal damper applies the command as is;
//! 5. report the sample, then step the plant.
//!
//! The body is `Stepper::sample` and `Stepper::step`; every driver only
//! iterates them: [`run`], [`run_observed`] and [`run_pair`] on a quarter
//! car, [`crate::vehicles::corners::run`] on a car. Noisy sensors draw
//! from one stream per corner (seed `seed + corner`).
//!
//! A design command on an ideal damper runs the exact discretisation of
//! that design, so the lookup table and on-off laws are exact; a
//! coefficient or force runs the force-input path of [`crate::plant`].
//! With ideal hardware and the law at every step this is the thesis'
//! simulator: the [`Passive`] and [`LookupTableLaw`] laws (with or without
//! its stiffness lag, [`Command::Spring`]) give the thesis' tables of
//! `6494af3` value for value (the golden tests), and the design path is
//! exact against a fine RK4 (tested below).
//!
//! **The lock-step pair** ([`run_pair`]): two runs over one profile, each
//! advanced one sample at a time in one loop (the thesis' passive and
//! switched car), bit for bit two separate runs; both share [`run`]'s
//! sample and step.
//!
//! The run starts in the stationary response to the first segment of the
//! car under the laws' initial commands ([`QuarterPlant::stationary_state`],
//! the car's own for a car).
//! It stops with the plant's error at the first sample the plant does not
//! admit ([`QuarterPlant::admits`]: the pneumatic spring past a chamber's
//! reach), so no caller sees values the model does not describe.
//!
//! The same laws run on the pneumatic quarter car ([`crate::pneumatic::PneumaticPlant`]; [`plant_history`]
//! records any plant's run). [`run_observed`] also hands its sink the plant
//! and the state at each sample and returns the state the run ends in, so
//! what a plant's state holds beyond the signals is recorded from this one
//! loop: the pneumatic car's pressures, switch records and damper energy
//! ([`crate::pneumatic::PneumaticObserver`]).
//!
//! [`Passive`]: crate::laws::Passive
//! [`LookupTableLaw`]: crate::laws::LookupTableLaw

use crate::error::ModelError;
use crate::hardware::{Hardware, Measured, SensorSuite};
use crate::laws::{AnyLaw, Law, LawVisitor, Passive};
use crate::plant::{Command, Plant, QuarterCarPlant, QuarterPlant, QuarterSignals};
use crate::road::Profile;
use crate::sim::History;
use crate::vehicle::{Suspension, Vehicle};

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
            // A spring command never meets a lagging damper: the loop
            // refuses the pair before the first step.
            Command::Force { .. } | Command::Spring { .. } => return (cmd, cmd),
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
        Command::Design(i) | Command::Spring { design: i, .. } => cs(i),
        Command::Damping { c, .. } => c,
        Command::Force { .. } => f64::NAN,
    }
}

fn coefficient<P: QuarterPlant>(plant: &P, u: &Command) -> f64 {
    held_coefficient(|i| plant.design(i).cs(), u)
}

/// The loop's view of a plant with `C` controlled corners (module doc):
/// each corner has its table of designs, a road track, a damper command
/// and a set of sensors. A quarter car ([`QuarterPlant`]: the linear and
/// the pneumatic car) is a one-corner plant; the half and full car of
/// [`crate::vehicles::car_plant`] have 2 and 4 corners.
pub trait CornerPlant<const C: usize>: Plant {
    /// The plant's road input from the corners' elevations \[m\].
    fn road_at(r: [f64; C]) -> Self::Road;
    /// The plant's command from the corners' commands.
    fn command_of(u: &[Command; C]) -> &Self::Command;
    /// The number of designs in corner `corner`'s table.
    fn table_len(&self, corner: usize) -> usize;
    /// Design `i`'s own damping at corner `corner` \[N·s/m\] (the damper
    /// lag starts from and snaps to it).
    fn own_damping(&self, corner: usize, i: usize) -> f64;
    /// Whether the model holds at a sample (module doc); every sample by
    /// default.
    #[inline(always)]
    fn admit(&self, signals: &Self::Signals) -> Result<(), ModelError> {
        let _ = signals;
        Ok(())
    }
    /// Whether the plant accepts [`Command::Spring`] at every corner.
    fn any_stiffness(&self) -> bool {
        false
    }
    /// The mass \[kg\] the sensors' ideal body acceleration of a quarter
    /// car divides the suspension force by ([`SensorSuite::ideal`]; 1 for
    /// a car, whose corners read the body point's acceleration itself).
    fn sensor_mass(&self) -> f64;
    /// What ideal sensors read at corner `corner` (`suite`: that corner's
    /// sensors, whose noise the loop adds for real sensors).
    fn reading(&self, signals: &Self::Signals, corner: usize, suite: &SensorSuite) -> Measured;
}

impl<Q: QuarterPlant> CornerPlant<1> for Q {
    #[inline(always)]
    fn road_at(r: [f64; 1]) -> f64 {
        r[0]
    }
    #[inline(always)]
    fn command_of(u: &[Command; 1]) -> &Command {
        &u[0]
    }
    fn table_len(&self, _corner: usize) -> usize {
        QuarterPlant::designs(self)
    }
    #[inline(always)]
    fn own_damping(&self, _corner: usize, i: usize) -> f64 {
        self.design(i).cs()
    }
    #[inline(always)]
    fn admit(&self, signals: &QuarterSignals) -> Result<(), ModelError> {
        QuarterPlant::admits(self, signals)
    }
    fn any_stiffness(&self) -> bool {
        QuarterPlant::holds_any_stiffness(self)
    }
    fn sensor_mass(&self) -> f64 {
        self.sprung_mass()
    }
    #[inline(always)]
    fn reading(&self, signals: &QuarterSignals, _corner: usize, suite: &SensorSuite) -> Measured {
        suite.ideal(signals)
    }
}

/// The controllers of a plant's `C` corners as the loop reaches them:
/// every controller is a [`Law`] (a quarter-car law is a one-corner
/// controller, below); the car adapters of [`crate::vehicles::corners`]
/// lift laws to a car's corners (one law per corner, the road classified
/// once, the rear preview law).
pub trait CornerLaws<const C: usize> {
    /// The design table corner `corner`'s commands refer to.
    fn designs_of(&self, corner: usize) -> Vec<Suspension>;
    /// Prepares a run with control period `period` \[s\]; the commands in
    /// force before the first sample.
    fn start_all(&mut self, period: f64) -> Result<[Command; C], ModelError>;
    /// Updates `out` at control sample `tick` from each corner's readings.
    fn command_all(&mut self, tick: usize, m: &[Measured; C], out: &mut [Command; C]);
    /// Called at every sample `n` after [`CornerLaws::command_all`]: may
    /// pass a command from one corner to another (nothing by default).
    #[inline(always)]
    fn follow(&mut self, _n: usize, _out: &mut [Command; C]) {}
    /// Whether a corner's law commands [`Command::Spring`].
    fn spring_commanded(&self) -> bool;
}

impl<L: Law + ?Sized> CornerLaws<1> for L {
    fn designs_of(&self, _corner: usize) -> Vec<Suspension> {
        self.designs()
    }
    fn start_all(&mut self, period: f64) -> Result<[Command; 1], ModelError> {
        Ok([self.start(period)?])
    }
    #[inline(always)]
    fn command_all(&mut self, tick: usize, m: &[Measured; 1], out: &mut [Command; 1]) {
        out[0] = self.command(tick, &m[0]);
    }
    fn spring_commanded(&self) -> bool {
        self.commands_spring()
    }
}

/// What [`Stepper::sample`] observed at one sample: the signals and the
/// commands applied over the step from it.
pub(crate) struct Sampled<S, const C: usize> {
    pub(crate) signals: S,
    pub(crate) applied: [Command; C],
    /// The corners' road elevations at the sample \[m\].
    pub(crate) road: [f64; C],
}

/// One run in progress: the plant and the laws, the hardware in between,
/// the state and the commands. The loop's body (module doc), which every
/// driver shares: [`run`], [`run_observed`] and [`run_pair`] on a quarter
/// car, [`crate::vehicles::corners::run`] on a car.
pub(crate) struct Stepper<'a, P: CornerPlant<C>, L: CornerLaws<C> + ?Sized, const C: usize> {
    plant: &'a mut P,
    law: &'a mut L,
    sensors: [SensorSuite; C],
    ideal_sensors: bool,
    actuators: [Actuator; C],
    x: P::State,
    every: usize,
    cmd: [Command; C],
    /// The commands the dampers end the current step at (in force from
    /// the next sample).
    end: [Command; C],
    in_force: [Command; C],
    tick: usize,
    countdown: usize,
}

impl<'a, P: CornerPlant<C>, L: CornerLaws<C> + ?Sized, const C: usize> Stepper<'a, P, L, C> {
    /// Checks the run (roads at step `dt` \[s\]) and starts it in the
    /// state `init` gives for the laws' initial commands.
    pub(crate) fn start(
        plant: &'a mut P,
        dt: f64,
        law: &'a mut L,
        hardware: &Hardware,
        init: impl FnOnce(&P, &[Command; C]) -> P::State,
    ) -> Result<Self, ModelError> {
        if plant.dt() != dt {
            return Err(ModelError {
                quantity: "time step of the road",
                symbol: "dt",
                value: dt,
                unit: "s",
                allowed: format!("the plant's step {} s", plant.dt()),
            });
        }
        if law.spring_commanded() && !plant.any_stiffness() {
            return Err(ModelError {
                quantity: "stiffness lag of the law",
                symbol: "stiffness_lag_s",
                value: 1.0,
                unit: "",
                allowed: "none on this plant: it holds its designs' stiffnesses only".into(),
            });
        }
        if law.spring_commanded() && !hardware.damper.is_ideal() {
            return Err(ModelError {
                quantity: "stiffness lag of the law",
                symbol: "stiffness_lag_s",
                value: 1.0,
                unit: "",
                allowed: "none with a lagging damper (the two lags are not modelled together)"
                    .into(),
            });
        }
        let every = hardware.decimation(dt)?;
        let period = every as f64 * dt;
        let mut sensors = Vec::with_capacity(C);
        for c in 0..C {
            // One noise stream per corner: seed `seed + corner`.
            let mut spec = hardware.sensors;
            spec.seed = spec.seed.wrapping_add(c as u64);
            sensors.push(SensorSuite::new(spec, period, plant.sensor_mass())?);
        }
        let sensors: [SensorSuite; C] = sensors
            .try_into()
            .unwrap_or_else(|_| unreachable!("one sensor set per corner"));
        let ideal_sensors = hardware.sensors.is_ideal();
        let first = law.start_all(period)?;
        for (c, u) in first.iter().enumerate() {
            if u.design() >= plant.table_len(c) {
                return Err(ModelError {
                    quantity: "design index of a law's initial command",
                    symbol: "design",
                    value: u.design() as f64,
                    unit: "",
                    allowed: format!("below corner {c}'s {} designs", plant.table_len(c)),
                });
            }
        }
        let actuators = std::array::from_fn(|c| {
            Actuator::new(
                hardware,
                dt,
                held_coefficient(|i| plant.own_damping(c, i), &first[c]),
            )
        });
        let x = init(plant, &first);
        Ok(Self {
            plant,
            law,
            sensors,
            ideal_sensors,
            actuators,
            x,
            every,
            cmd: first,
            end: first,
            in_force: first,
            tick: 0,
            countdown: 0,
        })
    }

    /// Sample `n` (roads `r`, one per corner): the signals there, the
    /// laws' commands at a control sample and the dampers (module doc),
    /// before the step.
    #[inline(always)]
    pub(crate) fn sample(
        &mut self,
        r: &[&[f64]; C],
        n: usize,
    ) -> Result<Sampled<P::Signals, C>, ModelError> {
        let plant = &*self.plant;
        let road: [f64; C] = std::array::from_fn(|c| r[c][n]);
        let signals = plant.signals(&self.x, P::road_at(road), P::command_of(&self.in_force));
        plant.admit(&signals)?;
        if self.countdown == 0 {
            // Two calls rather than one on a merged value: the ideal
            // readings can then stay in registers when the law is inlined
            // (a reading assembled in memory from two paths costs a
            // store-forwarding stall on the loop's critical path).
            if self.ideal_sensors {
                let m = std::array::from_fn(|c| plant.reading(&signals, c, &self.sensors[c]));
                self.law.command_all(self.tick, &m, &mut self.cmd);
            } else {
                let m = std::array::from_fn(|c| {
                    let truth = plant.reading(&signals, c, &self.sensors[c]);
                    self.sensors[c].measure(truth)
                });
                self.law.command_all(self.tick, &m, &mut self.cmd);
            }
            self.tick += 1;
            self.countdown = self.every;
        }
        self.countdown -= 1;
        self.law.follow(n, &mut self.cmd);
        let mut applied = self.cmd;
        let dampers = self.end.iter_mut().zip(self.actuators.iter_mut());
        for (c, (a, (end, actuator))) in applied.iter_mut().zip(dampers).enumerate() {
            (*a, *end) = actuator.apply(|i| plant.own_damping(c, i), *a);
        }
        Ok(Sampled {
            signals,
            applied,
            road,
        })
    }

    /// The step from sample `n` (road `r0` there) under `applied`.
    #[inline(always)]
    pub(crate) fn step(&mut self, r: &[&[f64]; C], n: usize, r0: [f64; C], applied: &[Command; C]) {
        let r1 = P::road_at(std::array::from_fn(|c| r[c][n + 1]));
        // A small state is stepped as a local value: it then stays in
        // registers across the step (stepped in place in the struct, the
        // linear car's went through the stack with stalled store-to-load
        // forwarding, 30 % on the thesis pair). A large one (the pneumatic
        // car's) is stepped in place, which its copy would cost more than.
        if std::mem::size_of::<P::State>() <= 64 {
            let mut x = self.x;
            self.plant
                .step(&mut x, P::road_at(r0), r1, P::command_of(applied));
            self.x = x;
        } else {
            self.plant
                .step(&mut self.x, P::road_at(r0), r1, P::command_of(applied));
        }
        self.in_force = self.end;
    }
}

/// A quarter car's run in progress ([`Stepper`] on one corner), whose
/// samples carry the damping and stiffness over the step.
struct QuarterRun<'a, P: QuarterPlant, L: Law + ?Sized>(Stepper<'a, P, L, 1>, [f64; 1]);

impl<'a, P: QuarterPlant, L: Law + ?Sized> QuarterRun<'a, P, L> {
    fn start(
        plant: &'a mut P,
        profile: &Profile,
        law: &'a mut L,
        hardware: &Hardware,
    ) -> Result<Self, ModelError> {
        Stepper::start(plant, profile.dt, law, hardware, |p, u| {
            p.stationary_state(profile, &u[0])
        })
        .map(|s| Self(s, [0.0]))
    }

    #[inline(always)]
    fn sample(&mut self, r: &[&[f64]; 1], n: usize) -> Result<Sample, ModelError> {
        let s = self.0.sample(r, n)?;
        self.1 = s.road;
        let plant = &*self.0.plant;
        let applied = s.applied[0];
        Ok(Sample {
            signals: s.signals,
            applied,
            damping: coefficient(plant, &applied),
            ks: plant.stiffness(&applied),
        })
    }

    #[inline(always)]
    fn step(&mut self, r: &[&[f64]; 1], n: usize, sample: &Sample) {
        let r0 = self.1;
        self.0.step(r, n, r0, &[sample.applied]);
    }

    #[inline(always)]
    fn advance(&mut self, r: &[&[f64]; 1], n: usize) -> Result<Sample, ModelError> {
        let sample = self.sample(r, n)?;
        self.step(r, n, &sample);
        Ok(sample)
    }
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
    let mut run = QuarterRun::start(plant, profile, law, hardware)?;
    let r = [&profile.elevation[..]];
    for n in 0..profile.steps() {
        let sample = run.advance(&r, n)?;
        sink(n, &sample);
    }
    Ok(())
}

/// [`run`] with the plant in view: `sink(n, sample, plant, state)`
/// observes every sample `n = 0..N-1` with `state` the plant's state there
/// (the one the sample's signals come from, before the step from `n`
/// under `sample.applied`), and the run returns the state it ends in
/// (after the step from the last sample). What a plant's state holds
/// beyond the signals (the pneumatic car's pressures, charges and damper
/// energy) is recorded from this one loop.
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
    let mut run = QuarterRun::start(plant, profile, law, hardware)?;
    let r = [&profile.elevation[..]];
    for n in 0..profile.steps() {
        let sample = run.sample(&r, n)?;
        sink(n, &sample, run.0.plant, &run.0.x);
        run.step(&r, n, &sample);
    }
    Ok(run.0.x)
}

/// [`run`] for two laws on two plants over one profile, both advanced one
/// sample at a time in the same loop (the lock-step pair): each run
/// performs exactly the operations of its own [`run`] call, so each sink
/// sees what a separate run would give, bit for bit (tested); what changes
/// is only that the two runs' serial dependency chains (the state update,
/// some 25 cycles of latency a step) overlap in the processor. The thesis
/// runs its passive and its switched car this way. `observe` gets the
/// simulated time \[s\] once per simulated second.
#[allow(clippy::too_many_arguments)]
pub fn run_pair<PA, LA, PB, LB>(
    profile: &Profile,
    hardware: &Hardware,
    (plant_a, law_a): (&mut PA, &mut LA),
    (plant_b, law_b): (&mut PB, &mut LB),
    mut sink_a: impl FnMut(usize, &Sample),
    mut sink_b: impl FnMut(usize, &Sample),
    observe: &mut dyn FnMut(f64),
) -> Result<(), ModelError>
where
    PA: QuarterPlant,
    LA: Law + ?Sized,
    PB: QuarterPlant,
    LB: Law + ?Sized,
{
    let dt = profile.dt;
    let every = ((1.0 / dt).round() as usize).max(1);
    let mut a = QuarterRun::start(plant_a, profile, law_a, hardware)?;
    let mut b = QuarterRun::start(plant_b, profile, law_b, hardware)?;
    let r = [&profile.elevation[..]];
    for n in 0..profile.steps() {
        if n % every == 0 {
            observe(n as f64 * dt);
        }
        let sa = a.advance(&r, n)?;
        let sb = b.advance(&r, n)?;
        sink_a(n, &sa);
        sink_b(n, &sb);
    }
    Ok(())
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
    /// An empty history of step `dt` \[s\] with room for `n` samples.
    pub fn with_capacity(dt: f64, n: usize) -> Self {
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

    /// Appends sample `s`.
    pub fn push(&mut self, s: &Sample) {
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

/// The passive linear car `design` on `vehicle` over `profile` ([`run`]
/// with [`crate::laws::Passive`], ideal hardware), recorded as the thesis
/// simulator's [`History`] (setting id 0).
pub fn passive_history(
    vehicle: &Vehicle,
    profile: &Profile,
    design: Suspension,
) -> Result<History, ModelError> {
    let mut law = Passive::new(design);
    let mut plant = QuarterCarPlant::new(*vehicle, &law.designs(), profile.dt)?;
    let mut h = History::with_capacity(profile.dt, profile.steps());
    run(&mut plant, profile, &mut law, &Hardware::IDEAL, |_, s| {
        h.push(&s.signals.outputs, 0, s.ks)
    })?;
    Ok(h)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::{LookupSettings, LookupTable};
    use crate::freq::SpectralGrid;
    use crate::hardware::Damper;
    use crate::iso2631::WkFilter;
    use crate::laws::{
        DamperRange, LookupSkyhook, LookupTableLaw, Measured, Passive, SkyhookContinuous,
        SkyhookOnOff,
    };
    use crate::road::{Band, Course, RoadInput, Segment, synthesize};
    use crate::sim::{rms, stationary_state};
    use crate::vehicle::QuarterCar;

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
        let h = passive_history(v, p, s).unwrap();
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
    /// Switches between its two designs every `.2` control samples.
    struct Toggle(Suspension, Suspension, usize);
    impl Law for Toggle {
        fn designs(&self) -> Vec<Suspension> {
            vec![self.0, self.1]
        }
        fn start(&mut self, _p: f64) -> Result<Command, ModelError> {
            Ok(Command::Design(0))
        }
        fn command(&mut self, n: usize, _m: &Measured) -> Command {
            Command::Design((n / self.2) % 2)
        }
    }

    fn light_car() -> Vehicle {
        Vehicle::new(454.5, 45.45, 170e3).unwrap()
    }

    /// Two runs in lock step ([`run_pair`]) give each run's own samples bit
    /// for bit, and the progress observer sees each simulated second once.
    #[test]
    fn lockstep_pair_equals_separate_runs() {
        let course = Course {
            segments: vec![
                Segment::new(64e-6, 100.0, 20.0).unwrap(),
                Segment::new(256e-6, 60.0, 20.0).unwrap(),
            ],
        };
        let p = synthesize(&course, 1e-3, Band::THESIS, 7).unwrap();
        let v = light_car();
        let soft = Suspension::new(15000.0, 1200.0).unwrap();
        let hard = Suspension::new(40000.0, 3500.0).unwrap();
        let sep_a =
            simulate_law_history(&v, &p, &mut Passive::new(soft), &Hardware::IDEAL).unwrap();
        let sep_b =
            simulate_law_history(&v, &p, &mut Toggle(soft, hard, 250), &Hardware::IDEAL).unwrap();
        let (mut a, mut b) = (
            LawHistory::with_capacity(p.dt, p.steps()),
            LawHistory::with_capacity(p.dt, p.steps()),
        );
        let mut pa = QuarterCarPlant::new(v, &[soft], p.dt).unwrap();
        let mut pb = QuarterCarPlant::new(v, &[soft, hard], p.dt).unwrap();
        let mut seen = 0;
        run_pair(
            &p,
            &Hardware::IDEAL,
            (&mut pa, &mut Passive::new(soft)),
            (&mut pb, &mut Toggle(soft, hard, 250)),
            |_, s| a.push(s),
            |_, s| b.push(s),
            &mut |_| seen += 1,
        )
        .unwrap();
        assert_eq!(seen, 40);
        for (x, y) in [(&a, &sep_a), (&b, &sep_b)] {
            assert!(same_bits(&x.sprung_accel, &y.sprung_accel));
            assert!(same_bits(&x.unsprung_accel, &y.unsprung_accel));
            assert!(same_bits(
                &x.suspension_deflection,
                &y.suspension_deflection
            ));
            assert!(same_bits(&x.tire_deflection, &y.tire_deflection));
            assert!(same_bits(&x.ks, &y.ks));
            assert_eq!(x.design, y.design);
        }
        assert!(b.design.contains(&1));
    }

    /// Exactness of the design path, with switching: against classical
    /// RK4 at a 40× finer step on the same piecewise-linear road (second
    /// method). Max deviation of the suspension deflection below 1e-6 of
    /// its RMS over 5 s.
    #[test]
    fn exact_stepping_matches_fine_rk4_with_switching() {
        let v = light_car();
        let a = Suspension::new(17600.0, 1500.0).unwrap();
        let b = Suspension::new(35200.0, 4500.0).unwrap();
        let course = Course {
            segments: vec![Segment::new(256e-6, 100.0, 5.0).unwrap()],
        };
        let p = synthesize(&course, 1e-3, Band::THESIS, 9).unwrap();
        let h = simulate_law_history(&v, &p, &mut Toggle(a, b, 250), &Hardware::IDEAL).unwrap();
        let x = stationary_state(&QuarterCar::new(v, a), &p).unwrap();
        let worst = fine_rk4_worst(&v, &p, x, &h.suspension_deflection, |n| {
            let s = if (n / 250) % 2 == 0 { a } else { b };
            (s.ks(), s.cs())
        });
        let scale = rms(&h.suspension_deflection);
        assert!(worst < 1e-6 * scale, "worst {worst:e}, rms {scale:e}");
    }

    /// The reference for the exact steps: RK4 at a 40× finer step of the
    /// linear quarter car `v` over `p` from `x` (road linear within a
    /// step, `(ks, cs)` of step `n` from `spring(n)`); the largest gap to
    /// `deflection` \[m\] over the samples.
    fn fine_rk4_worst(
        v: &Vehicle,
        p: &Profile,
        mut x: [f64; 4],
        deflection: &[f64],
        spring: impl Fn(usize) -> (f64, f64),
    ) -> f64 {
        let sub = 40;
        let hstep = p.dt / sub as f64;
        let deriv = |x: &[f64; 4], r: f64, ks: f64, cs: f64| {
            let f = ks * (x[2] - x[0]) + cs * (x[3] - x[1]);
            [x[1], f / v.ms(), x[3], (v.kt() * (r - x[2]) - f) / v.mus()]
        };
        let mut worst = 0.0f64;
        for (n, &want) in deflection.iter().enumerate().take(p.steps()) {
            worst = worst.max((x[0] - x[2] - want).abs());
            let (ks, cs) = spring(n);
            let (r0, r1) = (p.elevation[n], p.elevation[n + 1]);
            for k in 0..sub {
                let r = |t: f64| r0 + (r1 - r0) * t;
                let t0 = k as f64 / sub as f64;
                let th = 0.5 / sub as f64;
                let k1 = deriv(&x, r(t0), ks, cs);
                let x2: [f64; 4] = std::array::from_fn(|i| x[i] + 0.5 * hstep * k1[i]);
                let k2 = deriv(&x2, r(t0 + th), ks, cs);
                let x3: [f64; 4] = std::array::from_fn(|i| x[i] + 0.5 * hstep * k2[i]);
                let k3 = deriv(&x3, r(t0 + th), ks, cs);
                let x4: [f64; 4] = std::array::from_fn(|i| x[i] + hstep * k3[i]);
                let k4 = deriv(&x4, r(t0 + 2.0 * th), ks, cs);
                for i in 0..4 {
                    x[i] += hstep / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
            }
        }
        worst
    }

    /// A spring command (the lookup table's stiffness lag) is the exact
    /// discretisation of its own pair: against RK4 at a 40× finer step
    /// with the stiffness the run recorded at each step, below 1e-6 of the
    /// deflection's RMS; and some steps run between designs.
    #[test]
    fn spring_commands_are_exact() {
        let v = thesis_vehicle();
        let p = switching_profile();
        let lut = LookupTable::new(LookupSettings::default(), thresholds()).unwrap();
        let mut law = LookupTableLaw::new(lut, designs()).with_stiffness_lag(Some(0.5));
        let h = simulate_law_history(&v, &p, &mut law, &Hardware::IDEAL).unwrap();
        let ends: Vec<f64> = designs().iter().map(|d| d.ks()).collect();
        let between = h.ks.iter().filter(|k| !ends.contains(k)).count();
        assert!(between > 10, "{between} steps between designs");
        let first = Suspension::new(h.ks[0], designs()[h.design[0] as usize].cs()).unwrap();
        let x = stationary_state(&QuarterCar::new(v, first), &p).unwrap();
        let worst = fine_rk4_worst(&v, &p, x, &h.suspension_deflection, |n| {
            (h.ks[n], h.damping[n])
        });
        let scale = rms(&h.suspension_deflection);
        assert!(worst < 1e-6 * scale, "worst {worst:e}, rms {scale:e}");
    }

    /// The lookup table's stiffness lag is first order: after a switch,
    /// each 10 ms controller update moves `ks` by the factor
    /// `1 - exp(-T/τ)` of the remaining gap (τ = 1 s), and the law is
    /// refused on a plant that holds only its designs' stiffnesses and with
    /// a lagging damper.
    #[test]
    fn stiffness_lag_is_first_order_and_refused_where_not_modelled() {
        let v = thesis_vehicle();
        let p = switching_profile();
        let lut = || LookupTable::new(LookupSettings::default(), thresholds()).unwrap();
        let mut law = LookupTableLaw::new(lut(), designs()).with_stiffness_lag(Some(1.0));
        let h = simulate_law_history(&v, &p, &mut law, &Hardware::IDEAL).unwrap();
        let alpha = 1.0 - (-0.01f64).exp();
        let n = h.design.windows(2).position(|w| w[0] != w[1]).unwrap() + 1;
        let target = designs()[h.design[n] as usize].ks();
        let k0 = h.ks[n - 1];
        assert_eq!(
            h.damping[n],
            designs()[h.design[n] as usize].cs(),
            "damping at once"
        );
        for i in 0..50 {
            let want = target - (target - k0) * (1.0 - alpha).powi(i as i32 + 1);
            let got = &h.ks[n + 10 * i..n + 10 * (i + 1)];
            // Held between controller updates.
            assert!(
                got.iter().all(|&k| (k - want).abs() < 1e-6),
                "tick {i}: {got:?} vs {want}"
            );
        }
        let lagged = Hardware {
            damper: Damper::new(0.01).unwrap(),
            ..Hardware::IDEAL
        };
        let mut law = LookupTableLaw::new(lut(), designs()).with_stiffness_lag(Some(1.0));
        let e = simulate_law_history(&v, &p, &mut law, &lagged).unwrap_err();
        assert_eq!(e.symbol, "stiffness_lag_s");
    }

    /// Frequency domain against time domain (issue #2): the passive car on
    /// a 200 s random road, Monte Carlo over 5 seeds; every RMS metric's
    /// seed mean within 3 % of the frequency-domain value (they agree to a
    /// few tenths of a percent: stationary start, first-order hold).
    /// Weighted acceleration: the time-domain Wk filter against both the
    /// continuous-Wk and the one-third-octave frequency-domain values.
    #[test]
    fn time_domain_matches_frequency_domain() {
        let v = light_car();
        let s = Suspension::new(26400.0, 3000.0).unwrap();
        let car = QuarterCar::new(v, s);
        let fd = SpectralGrid::new(
            RoadInput::new(64e-6, 100.0 / 3.6).unwrap(),
            Band::THESIS,
            4000,
        )
        .evaluate(&car);
        let course = Course {
            segments: vec![Segment::new(64e-6, 100.0, 200.0).unwrap()],
        };
        let mut sums = [0.0; 5];
        let seeds = 5;
        for seed in 0..seeds {
            let p = synthesize(&course, 1e-3, Band::THESIS, seed).unwrap();
            let h = passive_history(&v, &p, s).unwrap();
            let wk = WkFilter::apply(p.dt, &h.sprung_accel);
            let td = [
                rms(&h.sprung_accel),
                rms(&wk[10_000..]),
                rms(&h.suspension_deflection),
                rms(&h.tire_deflection),
                rms(&h.unsprung_accel),
            ];
            for i in 0..5 {
                sums[i] += td[i] / seeds as f64;
            }
        }
        let fdv = [
            fd.sprung_accel_rms,
            fd.sprung_accel_wk_rms,
            fd.suspension_deflection_rms,
            fd.tire_deflection_rms,
            fd.unsprung_accel_rms,
        ];
        for i in 0..5 {
            assert!(
                (sums[i] / fdv[i] - 1.0).abs() < 0.03,
                "metric {i}: td {} fd {}",
                sums[i],
                fdv[i]
            );
        }
        assert!((sums[1] / fd.sprung_accel_weighted_rms - 1.0).abs() < 0.03);
    }
}
