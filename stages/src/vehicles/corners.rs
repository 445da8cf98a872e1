//! A car with several corners on the one loop: the half and full car of
//! [`crate::vehicles::car_plant`] as a [`CornerPlant`], driven over one
//! road track per wheel by [`CornerLaws`] through the [`Hardware`], one
//! sensor set and one damper per corner ([`run`] iterates the body of
//! [`crate::closed_loop`], whose module doc gives the step).
//!
//! Each corner's sensors read that corner's view
//! ([`CarPlant::corner`]: the body point above the wheel, the wheel, the
//! stroke), the body accelerometer the body point's acceleration itself.
//! At every sample the laws may pass a command on ([`CornerLaws::follow`]:
//! the rear axle taking the state the front axle had a wheelbase back).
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
use crate::closed_loop::Stepper;
pub use crate::closed_loop::{CornerLaws, CornerPlant};
use crate::controller::LookupTable;
use crate::error::ModelError;
use crate::hardware::{Hardware, Measured, SensorSuite};
use crate::laws::{AnyLaw, Law, LawSpec, LookupParts, LookupTableLaw, Passive};
use crate::plant::{Command, Plant};
use crate::vehicle::Suspension;

impl<M: CornerModel<N, C>, const N: usize, const NS: usize, const C: usize> CornerPlant<C>
    for CarPlant<M, N, NS, C>
{
    #[inline(always)]
    fn road_at(r: [f64; C]) -> [f64; C] {
        r
    }
    #[inline(always)]
    fn command_of(u: &[Command; C]) -> &[Command; C] {
        u
    }
    fn table_len(&self, corner: usize) -> usize {
        CarPlant::designs(self, corner)
    }
    #[inline(always)]
    fn own_damping(&self, corner: usize, i: usize) -> f64 {
        CarPlant::design(self, corner, i).cs()
    }
    /// 1: the mass only scales [`SensorSuite::ideal`], which a corner
    /// does not use.
    fn sensor_mass(&self) -> f64 {
        1.0
    }
    /// The corner's own signals, the body point's acceleration as the
    /// body accelerometer's.
    #[inline(always)]
    fn reading(&self, s: &CarSignals<N, NS, C>, corner: usize, _: &SensorSuite) -> Measured {
        let q = CarPlant::corner(self, s, corner);
        Measured::exact(&q, q.outputs.sprung_accel)
    }
}

/// One quarter-car law per corner, each on its own corner's readings.
#[derive(Debug, Clone)]
pub struct PerCorner<L, const C: usize>(pub [L; C]);

impl<L: Law, const C: usize> CornerLaws<C> for PerCorner<L, C> {
    fn designs_of(&self, corner: usize) -> Vec<Suspension> {
        self.0[corner].designs()
    }
    fn start_all(&mut self, period: f64) -> Result<[Command; C], ModelError> {
        let mut out = [Command::Design(0); C];
        for (o, l) in out.iter_mut().zip(self.0.iter_mut()) {
            *o = l.start(period)?;
        }
        Ok(out)
    }
    #[inline]
    fn command_all(&mut self, tick: usize, m: &[Measured; C], out: &mut [Command; C]) {
        for ((o, l), mi) in out.iter_mut().zip(self.0.iter_mut()).zip(m) {
            *o = l.command(tick, mi);
        }
    }
    fn spring_commanded(&self) -> bool {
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
    fn designs_of(&self, corner: usize) -> Vec<Suspension> {
        self.designs[corner].clone()
    }
    fn start_all(&mut self, period: f64) -> Result<[Command; C], ModelError> {
        let first = self.leader.start(period)?;
        self.initial = first.design();
        self.current = self.initial;
        self.history.clear();
        self.back = 0;
        Ok([first; C])
    }
    #[inline]
    fn command_all(&mut self, tick: usize, m: &[Measured; C], out: &mut [Command; C]) {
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
    fn spring_commanded(&self) -> bool {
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
pub fn run<M, L, const N: usize, const NS: usize, const C: usize>(
    plant: &mut CarPlant<M, N, NS, C>,
    tracks: [&Track; C],
    laws: &mut L,
    hardware: &Hardware,
    mut sink: impl FnMut(usize, &CarSignals<N, NS, C>, &[Command; C]),
) -> Result<(), ModelError>
where
    M: CornerModel<N, C>,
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
    if laws.spring_commanded() {
        return Err(ModelError {
            quantity: "stiffness lag of a corner's law",
            symbol: "stiffness_lag_s",
            value: 1.0,
            unit: "",
            allowed: "none on a car plant: it holds its designs' stiffnesses only".into(),
        });
    }
    let mut run = Stepper::start(plant, dt, laws, hardware, |p, u| {
        p.stationary_state(&tracks, u)
    })?;
    let r = tracks.map(|t| &t.elevation[..]);
    let steps = tracks.iter().map(|t| t.steps()).min().unwrap_or(0);
    for n in 0..steps {
        let s = run.sample(&r, n)?;
        sink(n, &s.signals, &s.applied);
        run.step(&r, n, s.road, &s.applied);
    }
    Ok(())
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
    fn designs_of(&self, corner: usize) -> Vec<Suspension> {
        match self {
            CarLaws::PerCorner(l) => l.designs_of(corner),
            CarLaws::Once(l) => l.designs_of(corner),
        }
    }
    fn start_all(&mut self, period: f64) -> Result<[Command; C], ModelError> {
        match self {
            CarLaws::PerCorner(l) => l.start_all(period),
            CarLaws::Once(l) => l.start_all(period),
        }
    }
    #[inline]
    fn command_all(&mut self, tick: usize, m: &[Measured; C], out: &mut [Command; C]) {
        match self {
            CarLaws::PerCorner(l) => l.command_all(tick, m, out),
            CarLaws::Once(l) => l.command_all(tick, m, out),
        }
    }
    fn spring_commanded(&self) -> bool {
        match self {
            CarLaws::PerCorner(l) => l.spring_commanded(),
            CarLaws::Once(l) => l.spring_commanded(),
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
    CarPlant::new(car, std::array::from_fn(|c| laws.designs_of(c)), dt)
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

    /// Sprung acceleration, stroke and tyre deflection of a one-corner
    /// car's run against a quarter car's history, within `tol` of each
    /// one's RMS at every sample.
    fn close(name: &str, got: [&Vec<f64>; 3], want: &crate::closed_loop::LawHistory, tol: f64) {
        for (got, want, what) in [
            (got[0], &want.sprung_accel, "sprung accel"),
            (got[1], &want.suspension_deflection, "stroke"),
            (got[2], &want.tire_deflection, "tyre deflection"),
        ] {
            assert_eq!(got.len(), want.len());
            let scale = rms(want);
            let worst = got
                .iter()
                .zip(want)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(
                worst <= tol * scale,
                "{name}: {what} {worst:e} vs {scale:e}"
            );
        }
    }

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
                close(name, [&acc, &stroke, &tyre], &want, 1e-8);
                assert_eq!(design, want.design, "{name}");
            }
        }
    }

    /// The nonlinear corner on a car is the nonlinear quarter car's: on a
    /// one-corner car with the digressive map of the invariant-point test,
    /// stops at ±1 cm and the unilateral tyre, over a 12 s road three times
    /// the test course's roughness (the stops met and the wheel airborne),
    /// every law's sprung acceleration, stroke and tyre deflection agree
    /// with [`crate::corner::plant::NonlinearQuarterPlant`]'s within 1e-7 of
    /// their RMS at every sample (the same equations summed in another
    /// order; a kink met a rounding error later or earlier), with the same
    /// designs commanded.
    #[test]
    fn one_corner_car_with_a_nonlinear_corner_runs_as_the_quarter_car() {
        use crate::closed_loop::plant_any_history;
        use crate::corner::plant::{CornerWatch, NonlinearQuarterPlant};
        use crate::laws::Law;
        let v = thesis_vehicle();
        let dt = 1e-3;
        let mut p = synthesize(&course(12.0), dt, Band::THESIS, 21).unwrap();
        for z in &mut p.elevation {
            *z *= 3.0;
        }
        let track = Track::from_profile(&p);
        let parts = lookup_parts(&v);
        let mut corner = crate::invariant_points::digressive_corner();
        corner.stops.as_mut().unwrap().travel_m = [-0.01, 0.01];
        corner.tyre = crate::corner::Tyre::Unilateral;
        let watch = CornerWatch::new(&v, &corner, false).unwrap();
        let hw = Hardware::IDEAL;
        for spec in all_laws([300.0, 4500.0]) {
            let law = spec.build(&v, Some(&parts)).unwrap();
            let name = any_name(&law);
            let mut q = NonlinearQuarterPlant::new(v, &law.designs(), dt, &corner).unwrap();
            let want = plant_any_history(&mut q, &p, &mut law.clone(), &hw).unwrap();
            assert!(
                want.tire_deflection.iter().any(|&y| watch.airborne(y)),
                "{name}: never airborne"
            );
            assert!(
                want.suspension_deflection
                    .iter()
                    .any(|&s| watch.touching(s)),
                "{name}: never on a stop"
            );
            let mut laws = PerCorner([law]);
            let mut plant: CarPlant<QuarterCorner, 2, 4, 1> =
                plant_for(QuarterCorner(v), &laws, dt)
                    .unwrap()
                    .with_corner(&corner)
                    .unwrap();
            let (mut acc, mut stroke, mut tyre, mut design) = (vec![], vec![], vec![], vec![]);
            run(&mut plant, [&track], &mut laws, &hw, |_, s, u| {
                acc.push(s.acc[0]);
                stroke.push(s.x[0] - s.x[1]);
                tyre.push(s.x[1] - s.road[0]);
                design.push(u[0].design() as u8);
            })
            .unwrap();
            close(name, [&acc, &stroke, &tyre], &want, 1e-7);
            assert_eq!(design, want.design, "{name}");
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
