//! The closed loop of a car with several corners: a [`CornerPlant`] (the
//! half and full car of [`crate::vehicles::car_plant`]) driven over one
//! road track per wheel by [`CornerLaws`] through the [`Hardware`], one
//! sensor set and one damper per corner.
//!
//! **Per simulation step `n`** (step `h`, control every `d` steps), as the
//! quarter car's [`crate::closed_loop`]:
//!
//! 1. signals at sample `n` from the state, the roads and the commands in
//!    force over the step ending at `n`;
//! 2. at a control sample (`n mod d = 0`): each corner's sensors read that
//!    corner's view ([`CornerPlant::corner`]: body point, wheel, stroke) and
//!    the laws return one command per corner;
//! 3. at every sample the laws may pass a command on
//!    ([`CornerLaws::follow`]: the rear axle taking the state the front
//!    axle had a wheelbase back);
//! 4. each corner's damper lag turns its command into the applied one;
//!    the sample is reported, the plant stepped.
//!
//! **Laws per corner.** A law written for the quarter car ([`Law`]) runs on
//! a car through an adapter:
//!
//! - [`PerCorner`]: one law value per corner, each reading only its own
//!   corner (the lookup table classifies the road per corner; a half car's
//!   corners are its axles, so this is `per_axle` there);
//! - [`ClassifyOnce`]: the thesis' lookup table on the first corner (the
//!   left front wheel) classifies the road once; corners on its axle take
//!   its state at once, corners a wheelbase behind take the state it had
//!   when it stood where they stand now (distance driven `s_j <= s_n − L`;
//!   before they reach the start, the initial state). Only a law that
//!   classifies the road can lead: [`car_laws`] refuses the others.
//!
//! Each corner's law is designed for the corner's quarter car
//! ([`CornerModel::corner_vehicle`]: its static share of the sprung mass,
//! its wheel and tyre), so a law that needs the car's parameters (clipped
//! LQR) sees the corner it controls. Noisy sensors draw from one stream per
//! corner (seed `seed + corner`), so the corners' noises are independent.

use super::car_plant::{CarPlant, CarSignals, CornerModel};
use super::track::Track;
use crate::closed_loop::{Actuator, held_coefficient};
use crate::controller::LookupTable;
use crate::error::ModelError;
use crate::hardware::{Hardware, Measured, SensorSuite};
use crate::laws::{AnyLaw, Law, LawSpec, LookupParts, LookupTableLaw, Passive};
use crate::plant::{Command, Plant, QuarterSignals};
use crate::vehicle::Suspension;

/// A plant with `C` controllable corners (module doc).
pub trait CornerPlant<const C: usize>: Plant<Road = [f64; C], Command = [Command; C]> {
    /// The number of designs of corner `corner`'s table.
    fn designs(&self, corner: usize) -> usize;
    /// Design `i` of corner `corner`.
    fn design(&self, corner: usize, i: usize) -> Suspension;
    /// Corner `c`'s view of the signals, as a quarter car's.
    fn corner(&self, s: &Self::Signals, c: usize) -> QuarterSignals;
    /// The state at `t = 0`: the stationary response to the tracks'
    /// initial stretches with `u` in force.
    fn stationary_state(&self, tracks: &[&Track; C], u: &[Command; C]) -> Self::State;
}

impl<M: CornerModel<N, C>, const N: usize, const NS: usize, const C: usize> CornerPlant<C>
    for CarPlant<M, N, NS, C>
{
    fn designs(&self, corner: usize) -> usize {
        CarPlant::designs(self, corner)
    }
    fn design(&self, corner: usize, i: usize) -> Suspension {
        CarPlant::design(self, corner, i)
    }
    #[inline]
    fn corner(&self, s: &Self::Signals, c: usize) -> QuarterSignals {
        CarPlant::corner(self, s, c)
    }
    fn stationary_state(&self, tracks: &[&Track; C], u: &[Command; C]) -> [f64; NS] {
        CarPlant::stationary_state(self, tracks, u)
    }
}

/// The controllers of a car's `C` corners (module doc).
pub trait CornerLaws<const C: usize> {
    /// The design table corner `corner`'s commands refer to.
    fn designs(&self, corner: usize) -> Vec<Suspension>;
    /// Prepares a run with control period `period` \[s\]; the commands in
    /// force before the first sample.
    fn start(&mut self, period: f64) -> Result<[Command; C], ModelError>;
    /// Updates `out` at control sample `tick` from each corner's readings.
    fn command(&mut self, tick: usize, m: &[Measured; C], out: &mut [Command; C]);
    /// Called at every sample `n` after [`CornerLaws::command`]: may pass
    /// a command from one corner to another (nothing by default).
    #[inline(always)]
    fn follow(&mut self, _n: usize, _out: &mut [Command; C]) {}
    /// Whether a corner's law commands [`Command::Spring`] (a stiffness
    /// between its designs'), which a car plant does not hold: [`run`]
    /// refuses such laws before the first step.
    fn commands_spring(&self) -> bool {
        false
    }
}

/// One quarter-car law per corner, each on its own corner's readings.
#[derive(Debug, Clone)]
pub struct PerCorner<L, const C: usize>(pub [L; C]);

impl<L: Law, const C: usize> CornerLaws<C> for PerCorner<L, C> {
    fn designs(&self, corner: usize) -> Vec<Suspension> {
        self.0[corner].designs()
    }
    fn start(&mut self, period: f64) -> Result<[Command; C], ModelError> {
        let mut out = [Command::Design(0); C];
        for (o, l) in out.iter_mut().zip(self.0.iter_mut()) {
            *o = l.start(period)?;
        }
        Ok(out)
    }
    #[inline]
    fn command(&mut self, tick: usize, m: &[Measured; C], out: &mut [Command; C]) {
        for ((o, l), mi) in out.iter_mut().zip(self.0.iter_mut()).zip(m) {
            *o = l.command(tick, mi);
        }
    }
    fn commands_spring(&self) -> bool {
        self.0.iter().any(Law::commands_spring)
    }
}

/// The lookup table classifying the road once, on the first corner, the
/// corners behind it following a wheelbase later (module doc).
#[derive(Debug, Clone)]
pub struct ClassifyOnce<const C: usize> {
    leader: LookupTableLaw,
    designs: [Vec<Suspension>; C],
    behind: [bool; C],
    distance: Vec<f64>,
    wheelbase: f64,
    history: Vec<u8>,
    initial: usize,
    current: usize,
    back: usize,
}

impl<const C: usize> ClassifyOnce<C> {
    /// `leader` on corner 0; state `s` of corner `i` is `designs[i][s]`;
    /// `behind[i]` marks the corners a `wheelbase` \[m\] behind the leader;
    /// `distance[n]` is the distance driven at sample `n` \[m\].
    pub fn new(
        leader: LookupTableLaw,
        designs: [Vec<Suspension>; C],
        behind: [bool; C],
        distance: Vec<f64>,
        wheelbase: f64,
    ) -> Self {
        Self {
            leader,
            designs,
            behind,
            distance,
            wheelbase,
            history: vec![],
            initial: 0,
            current: 0,
            back: 0,
        }
    }

    /// The state of the corners behind the leader at sample `n`: the
    /// leader's a wheelbase back (its state of this sample recorded first).
    /// [`CornerLaws::follow`] applies it; the preview law picks its rear
    /// damper law by it.
    #[inline]
    pub(crate) fn behind_state(&mut self, n: usize) -> usize {
        self.history.push(self.current as u8);
        state_a_wheelbase_back(
            &self.distance,
            n,
            self.wheelbase,
            self.initial,
            &self.history,
            &mut self.back,
        )
    }

    /// Distance driven at each sample \[m\].
    pub(crate) fn distance(&self) -> &[f64] {
        &self.distance
    }

    /// The wheelbase the corners behind follow at \[m\].
    pub(crate) fn wheelbase(&self) -> f64 {
        self.wheelbase
    }
}

impl<const C: usize> CornerLaws<C> for ClassifyOnce<C> {
    fn designs(&self, corner: usize) -> Vec<Suspension> {
        self.designs[corner].clone()
    }
    fn start(&mut self, period: f64) -> Result<[Command; C], ModelError> {
        let first = self.leader.start(period)?;
        self.initial = first.design();
        self.current = self.initial;
        self.history.clear();
        self.back = 0;
        Ok([first; C])
    }
    #[inline]
    fn command(&mut self, tick: usize, m: &[Measured; C], out: &mut [Command; C]) {
        self.current = self.leader.command(tick, &m[0]).design();
        for (o, &behind) in out.iter_mut().zip(&self.behind) {
            if !behind {
                *o = Command::Design(self.current);
            }
        }
    }
    #[inline]
    fn follow(&mut self, n: usize, out: &mut [Command; C]) {
        let s = self.behind_state(n);
        for (o, &behind) in out.iter_mut().zip(&self.behind) {
            if behind {
                *o = Command::Design(s);
            }
        }
    }
    fn commands_spring(&self) -> bool {
        self.leader.commands_spring()
    }
}

/// The leader's state at the last sample `j <= n` with `dist[j] <= dist[n]
/// − l` (`initial` before any), `j` advanced monotonically from its last
/// value.
pub(crate) fn state_a_wheelbase_back(
    dist: &[f64],
    n: usize,
    l: f64,
    initial: usize,
    leader: &[u8],
    j: &mut usize,
) -> usize {
    let target = dist[n] - l;
    if target < 0.0 {
        return initial;
    }
    while *j < n && dist[*j + 1] <= target {
        *j += 1;
    }
    leader[*j] as usize
}

/// Runs `laws` on `plant` over one track per wheel through `hardware`;
/// `sink(n, signals, applied)` observes every sample `n = 0..N-1` (module
/// doc). The plant must hold each corner's law designs in the law's order
/// and be discretised at the tracks' step.
pub fn run<P, L, const C: usize>(
    plant: &mut P,
    tracks: [&Track; C],
    laws: &mut L,
    hardware: &Hardware,
    mut sink: impl FnMut(usize, &P::Signals, &[Command; C]),
) -> Result<(), ModelError>
where
    P: CornerPlant<C>,
    L: CornerLaws<C> + ?Sized,
{
    let dt = plant.dt();
    if let Some(t) = tracks.iter().find(|t| t.dt != dt) {
        return Err(ModelError {
            quantity: "time step of a track",
            symbol: "dt",
            value: t.dt,
            unit: "s",
            allowed: format!("the plant's step {dt} s"),
        });
    }
    if laws.commands_spring() {
        return Err(ModelError {
            quantity: "stiffness lag of a corner's law",
            symbol: "stiffness_lag_s",
            value: 1.0,
            unit: "",
            allowed: "none on a car plant: it holds its designs' stiffnesses only".into(),
        });
    }
    let every = hardware.decimation(dt)?;
    let period = every as f64 * dt;
    let mut sensors = Vec::with_capacity(C);
    for c in 0..C {
        let mut spec = hardware.sensors;
        spec.seed = spec.seed.wrapping_add(c as u64);
        // The mass only scales `SensorSuite::ideal`, which a corner does
        // not use (its truth is the body-point acceleration itself).
        sensors.push(SensorSuite::new(spec, period, 1.0)?);
    }
    let ideal_sensors = hardware.sensors.is_ideal();
    let first = laws.start(period)?;
    for (c, u) in first.iter().enumerate() {
        if u.design() >= plant.designs(c) {
            return Err(ModelError {
                quantity: "design index of a corner law's initial command",
                symbol: "design",
                value: u.design() as f64,
                unit: "",
                allowed: format!("below corner {c}'s {} designs", plant.designs(c)),
            });
        }
    }
    let mut actuators: [Actuator; C] = std::array::from_fn(|c| {
        Actuator::new(
            hardware,
            dt,
            held_coefficient(|i| plant.design(c, i).cs(), &first[c]),
        )
    });
    let mut x = plant.stationary_state(&tracks, &first);
    let steps = tracks.iter().map(|t| t.steps()).min().unwrap_or(0);
    let mut cmd = first;
    let mut in_force = first;
    let mut applied = first;
    let mut m = [Measured::default(); C];
    let mut tick = 0usize;
    let mut countdown = 0usize;
    for n in 0..steps {
        let r0: [f64; C] = std::array::from_fn(|c| tracks[c].elevation[n]);
        let signals = plant.signals(&x, r0, &in_force);
        if countdown == 0 {
            for (c, (mc, suite)) in m.iter_mut().zip(sensors.iter_mut()).enumerate() {
                let truth = truth(&plant.corner(&signals, c));
                *mc = if ideal_sensors {
                    truth
                } else {
                    suite.measure(truth)
                };
            }
            laws.command(tick, &m, &mut cmd);
            tick += 1;
            countdown = every;
        }
        countdown -= 1;
        laws.follow(n, &mut cmd);
        for c in 0..C {
            let (a, end) = actuators[c].apply(|i| plant.design(c, i).cs(), cmd[c]);
            applied[c] = a;
            in_force[c] = end;
        }
        sink(n, &signals, &applied);
        let r1: [f64; C] = std::array::from_fn(|c| tracks[c].elevation[n + 1]);
        plant.step(&mut x, r0, r1, &applied);
    }
    Ok(())
}

/// What ideal sensors read at a corner: its own signals, the body point's
/// acceleration as the body accelerometer's.
#[inline(always)]
fn truth(s: &QuarterSignals) -> Measured {
    Measured::exact(s, s.outputs.sprung_accel)
}

/// How a car's corners share the road classification of a lookup law.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Classify {
    /// Every corner its own law ([`PerCorner`]).
    PerCorner,
    /// The first corner's lookup table for all, the rear a wheelbase later
    /// ([`ClassifyOnce`]).
    Once,
}

/// The laws of a car built from one law specification (module doc).
#[derive(Debug, Clone)]
pub enum CarLaws<const C: usize> {
    /// One law per corner.
    PerCorner(PerCorner<AnyLaw, C>),
    /// The lookup table classifying once.
    Once(Box<ClassifyOnce<C>>),
}

impl<const C: usize> CornerLaws<C> for CarLaws<C> {
    fn designs(&self, corner: usize) -> Vec<Suspension> {
        match self {
            CarLaws::PerCorner(l) => l.designs(corner),
            CarLaws::Once(l) => l.designs(corner),
        }
    }
    fn start(&mut self, period: f64) -> Result<[Command; C], ModelError> {
        match self {
            CarLaws::PerCorner(l) => l.start(period),
            CarLaws::Once(l) => l.start(period),
        }
    }
    #[inline]
    fn command(&mut self, tick: usize, m: &[Measured; C], out: &mut [Command; C]) {
        match self {
            CarLaws::PerCorner(l) => l.command(tick, m, out),
            CarLaws::Once(l) => l.command(tick, m, out),
        }
    }
    fn commands_spring(&self) -> bool {
        match self {
            CarLaws::PerCorner(l) => l.commands_spring(),
            CarLaws::Once(l) => l.commands_spring(),
        }
    }
    #[inline]
    fn follow(&mut self, n: usize, out: &mut [Command; C]) {
        if let CarLaws::Once(l) = self {
            l.follow(n, out)
        }
    }
}

/// The passive `car` over one track per wheel (all at step `dt` \[s\]):
/// the corner loop ([`run`]) with each corner's own suspension as a
/// [`crate::laws::Passive`] law, on ideal hardware, on the passive plant
/// ([`CarPlant::passive`], the passive car's summation). `sink(n, signals)`
/// sees every sample.
pub fn run_passive<M: CornerModel<N, C>, const N: usize, const NS: usize, const C: usize>(
    car: M,
    dt: f64,
    tracks: [&Track; C],
    mut sink: impl FnMut(usize, &CarSignals<N, NS, C>),
) -> Result<(), ModelError> {
    let mut laws = PerCorner(car.own_suspensions().map(Passive::new));
    let mut plant = CarPlant::<M, N, NS, C>::passive(car, dt)?;
    run(
        &mut plant,
        tracks,
        &mut laws,
        &Hardware::IDEAL,
        |n, s, _| sink(n, s),
    )
}

/// The laws of `spec` on `car`: built for each corner's quarter car
/// (`lookup[c]`: the lookup laws' inputs of corner `c`), per corner or
/// classified once (`distance[n]`: distance driven at sample `n` \[m\]).
/// Refused, naming the law and the model: classifying once with a law
/// other than the lookup table, or without the distance driven.
pub fn car_laws<M: CornerModel<N, C>, const N: usize, const C: usize>(
    car: &M,
    spec: &LawSpec,
    lookup: Option<&[LookupParts; C]>,
    classify: Classify,
    distance: Option<Vec<f64>>,
) -> Result<CarLaws<C>, ModelError> {
    let refuse = |why: &str| ModelError {
        quantity: "classification of the road",
        symbol: "classification",
        value: f64::NAN,
        unit: "",
        allowed: format!(
            "per_corner for law {} on the {}: {why}",
            spec.law_name(),
            M::NAME
        ),
    };
    if classify == Classify::Once {
        if *spec != LawSpec::LookupTable {
            return Err(refuse("only the lookup table classifies the road once"));
        }
        let (Some(parts), Some(distance)) = (lookup, distance) else {
            return Err(refuse(
                "classifying once needs the lookup inputs and the distance driven",
            ));
        };
        let x = car.corner_x();
        let lead = x[0];
        let behind = x.map(|xi| xi < lead);
        let wheelbase = x.iter().fold(0.0f64, |w, &xi| w.max(lead - xi));
        let lut = LookupTable::new(parts[0].settings, parts[0].thresholds)?;
        return Ok(CarLaws::Once(Box::new(ClassifyOnce::new(
            LookupTableLaw::new(lut, parts[0].designs),
            std::array::from_fn(|c| parts[c].designs.to_vec()),
            behind,
            distance,
            wheelbase,
        ))));
    }
    let mut laws = Vec::with_capacity(C);
    for c in 0..C {
        let v = car.corner_vehicle(c)?;
        laws.push(spec.build(&v, lookup.map(|l| &l[c]))?);
    }
    let laws: [AnyLaw; C] = laws
        .try_into()
        .unwrap_or_else(|_| unreachable!("one law per corner"));
    Ok(CarLaws::PerCorner(PerCorner(laws)))
}

/// The plant for `laws` on `car` at step `dt` \[s\]: each corner's table
/// the designs its law commands.
pub fn plant_for<M: CornerModel<N, C>, L, const N: usize, const NS: usize, const C: usize>(
    car: M,
    laws: &L,
    dt: f64,
) -> Result<CarPlant<M, N, NS, C>, ModelError>
where
    L: CornerLaws<C> + ?Sized,
{
    CarPlant::new(car, std::array::from_fn(|c| laws.designs(c)), dt)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closed_loop::simulate_any_history;
    use crate::laws::testkit::{
        all_laws, any_name, lookup_parts, realistic_hardware, thesis_vehicle,
    };
    use crate::road::{Band, synthesize};
    use crate::sim::rms;
    use crate::vehicles::car_plant::testkit::{QuarterCorner, course};

    /// The corner loop on a one-corner car is the quarter car's loop
    /// ([`crate::closed_loop`] on [`crate::plant::QuarterCarPlant`]: another
    /// state order, another stationary solve, the force-input path in
    /// closed form): for every law, with ideal and realistic hardware
    /// (20 Hz damper, 500 Hz control, noisy sensors with the same seed),
    /// sprung acceleration, stroke and tyre deflection agree within 1e-8 of
    /// their RMS at every sample of a 12 s road, and the designs commanded
    /// are the same at every sample.
    #[test]
    fn one_corner_car_runs_as_the_quarter_car() {
        let v = thesis_vehicle();
        let dt = 1e-3;
        let p = synthesize(&course(12.0), dt, Band::THESIS, 21).unwrap();
        let track = Track::from_profile(&p);
        let parts = lookup_parts(&v);
        for hw in [Hardware::IDEAL, realistic_hardware()] {
            for spec in all_laws([300.0, 4500.0]) {
                let law = spec.build(&v, Some(&parts)).unwrap();
                let name = any_name(&law);
                let want = simulate_any_history(&v, &p, &mut law.clone(), &hw).unwrap();
                let mut laws = PerCorner([law]);
                let mut plant: CarPlant<QuarterCorner, 2, 4, 1> =
                    plant_for(QuarterCorner(v), &laws, dt).unwrap();
                let (mut acc, mut stroke, mut tyre, mut design) = (vec![], vec![], vec![], vec![]);
                run(&mut plant, [&track], &mut laws, &hw, |_, s, u| {
                    acc.push(s.acc[0]);
                    stroke.push(s.x[0] - s.x[1]);
                    tyre.push(s.x[1] - s.road[0]);
                    design.push(u[0].design() as u8);
                })
                .unwrap();
                for (got, want, what) in [
                    (&acc, &want.sprung_accel, "sprung accel"),
                    (&stroke, &want.suspension_deflection, "stroke"),
                    (&tyre, &want.tire_deflection, "tyre deflection"),
                ] {
                    assert_eq!(got.len(), want.len());
                    let scale = rms(want);
                    let worst = got
                        .iter()
                        .zip(want)
                        .map(|(a, b)| (a - b).abs())
                        .fold(0.0, f64::max);
                    assert!(
                        worst <= 1e-8 * scale,
                        "{name}: {what} {worst:e} vs {scale:e}"
                    );
                }
                assert_eq!(design, want.design, "{name}");
            }
        }
    }

    /// The realistic sensors draw one noise stream per corner: corners 0
    /// and 1 of a car read different noise (seeds `seed`, `seed + 1`).
    #[test]
    fn corners_draw_their_own_noise() {
        let mut hw = realistic_hardware();
        hw.control_rate_hz = None;
        let period = 1e-3;
        let read = |c: u64| {
            let mut spec = hw.sensors;
            spec.seed = spec.seed.wrapping_add(c);
            let mut s = SensorSuite::new(spec, period, 1.0).unwrap();
            (0..4)
                .map(|_| s.measure(Measured::default()).body_accel)
                .collect::<Vec<_>>()
        };
        let (a, b) = (read(0), read(1));
        assert_ne!(a, b);
    }

    /// `state_a_wheelbase_back`: the initial state until the wheel
    /// reaches the start, then the leader's state from `l` back.
    #[test]
    fn the_follower_reads_a_wheelbase_back() {
        let dist: Vec<f64> = (0..10).map(|k| k as f64).collect();
        let leader = [1u8, 1, 2, 2, 3, 3, 0, 0, 1, 1];
        let mut j = 0;
        let got: Vec<usize> = (0..10)
            .map(|n| state_a_wheelbase_back(&dist, n, 3.0, 9, &leader, &mut j))
            .collect();
        assert_eq!(got, vec![9, 9, 9, 1, 1, 2, 2, 3, 3, 0]);
    }
}
