//! A run as one value: the vehicle model, the law, the hardware and the
//! road, from which the plant and the law are built and dispatched once
//! ([`Scenario::run`]), so no caller matches on a model's or a law's name.
//!
//! | model | plant | roads | law |
//! |---|---|---|---|
//! | [`Model::Quarter`] | [`crate::plant::QuarterCarPlant`] | one profile | the [`LawSpec`] itself |
//! | [`Model::Pneumatic`] | [`crate::pneumatic::PneumaticPlant`] | one profile | the [`LawSpec`] itself |
//! | [`Model::Half`] | [`crate::vehicles::car_plant::HalfCarPlant`] | front, rear a wheelbase later | per corner or classified once ([`Classify`]) |
//! | [`Model::Full`] | [`crate::vehicles::car_plant::FullCarPlant`] | left and right with a coherence, rear a wheelbase later | per corner or classified once |
//!
//! On the cars the rear laws ([`Control::RearLqr`]: the lookup table on the
//! front axle, the rear dampers by the clipped LQR with or without the
//! front road as preview) run too; the quarter cars refuse them, naming the
//! law and the model.
//!
//! The road is the course's ISO 8608 synthesis ([`crate::road::synthesize`])
//! for the scenario's band and seed ([`Road`]), or a profile given as the
//! front track ([`GivenRoad`]: the pipeline's `road` node with its events):
//! the left (front) track of a car is the quarter car's profile of the same
//! seed, so the models of one scenario family drive the same road. The
//! rear tracks follow the front ones a wheelbase later at each segment's
//! speed ([`crate::vehicles::track::Track::delayed`]); the full car's right
//! track is drawn from the front track's own lines with [`Coherence`]
//! across its track width ([`crate::vehicles::track::pair_from_profile`]).
//! A given road that is the synthesis of its seed runs exactly as
//! [`Road`] (test).
//!
//! Each corner's law is built for that corner's quarter car
//! ([`crate::vehicles::car_plant::CornerModel::corner_vehicle`]), and the
//! lookup-table laws take each corner's [`LookupParts`] (one entry per
//! corner, or one for all). What the run saw is handed to an observer as
//! each corner's quarter-car signals ([`QuarterSignals`], the body point
//! above the wheel) and the command applied there; [`Ran`] says which
//! model and which laws ran.

use crate::closed_loop::{Sample, held_coefficient, run_any};
use crate::corner::CornerElements;
use crate::corner::plant::{MrQuarterPlant, NonlinearQuarterPlant};
use crate::error::ModelError;
use crate::hardware::Hardware;
use crate::laws::{AnyLaw, Law, LawSpec, LookupParts};
use crate::plant::QuarterCarPlant;
use crate::pneumatic::{PneumaticCar, PneumaticError, PneumaticPlant};
use crate::road::{Band, Course, Profile, synthesize};
use crate::vehicle::{Suspension, Vehicle};
use crate::vehicles::axle_lookup::{AxleDesigns, AxleLookup, distances};
use crate::vehicles::car_plant::{CarPlant, CornerModel};
use crate::vehicles::corners::{self, CarLaws, CornerLaws, car_laws, plant_for};
use crate::vehicles::fullcar::FullCar;
use crate::vehicles::halfcar::HalfCar;
use crate::vehicles::preview::{PreviewLaws, RearLqr, no_axle_ahead};
use crate::vehicles::track::{Coherence, Track, pair_from_profile, segment_speeds};
use std::borrow::Cow;

pub use crate::vehicles::corners::Classify;

/// The vehicle model of a scenario.
#[derive(Debug, Clone)]
pub enum Model {
    /// The linear quarter car (the thesis' model).
    Quarter(crate::vehicle::Vehicle),
    /// The quarter car on a dual-chamber pneumatic spring.
    Pneumatic(PneumaticCar),
    /// The half car (bounce and pitch, front and rear axle).
    Half(HalfCar),
    /// The full car (bounce, pitch, roll, four wheels), with the coherence
    /// of its left and right tracks.
    Full(FullCar, Coherence),
}

impl Model {
    /// The model's name, as the tables write it.
    pub fn name(&self) -> &'static str {
        match self {
            Model::Quarter(_) => "quarter_car",
            Model::Pneumatic(_) => "pneumatic_quarter_car",
            Model::Half(_) => HalfCar::NAME,
            Model::Full(..) => FullCar::NAME,
        }
    }

    /// The quarter car corner `c`'s law is designed for (the model's own
    /// on a quarter car; [`CornerModel::corner_vehicle`] on a car).
    pub fn corner_vehicle(&self, c: usize) -> Result<Vehicle, ModelError> {
        match self {
            Model::Quarter(v) => Ok(*v),
            Model::Pneumatic(car) => Ok(car.vehicle),
            Model::Half(car) => car.corner_vehicle(c),
            Model::Full(car, _) => car.corner_vehicle(c),
        }
    }

    /// The name of each corner, as the tables write it ([`QUARTER_CORNER`]
    /// on a quarter car).
    pub fn corner_names(&self) -> Vec<&'static str> {
        match self {
            Model::Quarter(_) | Model::Pneumatic(_) => vec![QUARTER_CORNER],
            Model::Half(_) => <HalfCar as CornerModel<4, 2>>::CORNERS.to_vec(),
            Model::Full(..) => <FullCar as CornerModel<7, 4>>::CORNERS.to_vec(),
        }
    }

    /// Whether corner `c` runs behind another (a rear wheel of a car: it
    /// takes [`CornerElements::rear_stops`]).
    pub fn rear(&self, c: usize) -> bool {
        match self {
            Model::Quarter(_) | Model::Pneumatic(_) => false,
            Model::Half(car) => CornerModel::<4, 2>::ahead(car)[c].is_some(),
            Model::Full(car, _) => CornerModel::<7, 4>::ahead(car)[c].is_some(),
        }
    }

    /// The number of controlled corners (dampers).
    pub fn corners(&self) -> usize {
        match self {
            Model::Quarter(_) | Model::Pneumatic(_) => 1,
            Model::Half(_) => 2,
            Model::Full(..) => 4,
        }
    }
}

/// The road of a scenario synthesized: a course at step `dt` \[s\] in
/// `band` from `seed` (module doc).
#[derive(Debug, Clone)]
pub struct Road {
    /// The course (segments of class and speed).
    pub course: Course,
    /// Simulation step \[s\].
    pub dt: f64,
    /// Spatial frequency band of the synthesis.
    pub band: Band,
    /// Road seed.
    pub seed: u64,
}

/// A road given as its (left) front track: the profile a caller rendered
/// (the pipeline's `road` node, events laid on), the speed of each of its
/// segments \[m/s\] and the seed its lines were drawn from. The rear
/// tracks follow a wheelbase later at those speeds; the full car's right
/// track is drawn from the profile's own lines with the scenario's
/// coherence and `seed` ([`crate::vehicles::track::pair_from_profile`]),
/// so a given profile that is the synthesis of `seed` makes the same car
/// run as [`Road`] does.
#[derive(Debug, Clone)]
pub struct GivenRoad {
    /// The front (left) track.
    pub profile: Profile,
    /// Speed of each segment \[m/s\].
    pub speeds: Vec<f64>,
    /// The seed of the profile's lines.
    pub seed: u64,
}

/// Where a scenario's road comes from.
#[derive(Debug, Clone)]
pub enum Roads {
    /// Synthesized from the course ([`Road`]).
    Synthesized(Road),
    /// Given as the front track ([`GivenRoad`]).
    Given(GivenRoad),
}

impl From<Road> for Roads {
    fn from(r: Road) -> Self {
        Roads::Synthesized(r)
    }
}

impl Roads {
    /// The front (left) track's profile.
    fn front(&self) -> Result<Cow<'_, Profile>, ModelError> {
        Ok(match self {
            Roads::Synthesized(r) => Cow::Owned(synthesize(&r.course, r.dt, r.band, r.seed)?),
            Roads::Given(g) => Cow::Borrowed(&g.profile),
        })
    }

    /// Each segment's speed \[m/s\].
    fn speeds(&self) -> Vec<f64> {
        match self {
            Roads::Synthesized(r) => segment_speeds(&r.course),
            Roads::Given(g) => g.speeds.clone(),
        }
    }

    /// The road seed.
    fn seed(&self) -> u64 {
        match self {
            Roads::Synthesized(r) => r.seed,
            Roads::Given(g) => g.seed,
        }
    }

    /// The simulation step \[s\].
    pub fn dt(&self) -> f64 {
        match self {
            Roads::Synthesized(r) => r.dt,
            Roads::Given(g) => g.profile.dt,
        }
    }
}

/// What controls a scenario's dampers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Control {
    /// A quarter-car law on every corner (built for each corner's quarter
    /// car; on a car per corner or the lookup table classified once).
    Law(LawSpec),
    /// The lookup table classified once on the front axle, the rear
    /// dampers driven by the rear corner's clipped LQR, with or without
    /// the front road as preview ([`crate::vehicles::preview`]): a car
    /// with an axle ahead of another; refused on the quarter cars.
    RearLqr(RearLqr),
}

impl Control {
    /// The name of the law, as the tables write it.
    pub fn name(&self) -> &'static str {
        match self {
            Control::Law(l) => l.law_name(),
            Control::RearLqr(r) if r.preview => "preview",
            Control::RearLqr(_) => "rear_lqr",
        }
    }
}

/// One run: model, law, hardware and road (module doc).
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The vehicle.
    pub model: Model,
    /// The law of the dampers.
    pub control: Control,
    /// The lookup-table inputs: one per corner, or one for every corner
    /// (empty when the law needs none).
    pub lookup: Vec<LookupParts>,
    /// How a car's corners share the road classification (ignored on a
    /// quarter car).
    pub classify: Classify,
    /// Sensors, control rate and damper.
    pub hardware: Hardware,
    /// The corner's damper map, stops and tyre ([`CornerElements`]; the
    /// default is the thesis' linear corner).
    pub corner: CornerElements,
    /// The road.
    pub road: Roads,
}

/// What a run says of itself.
#[derive(Debug, Clone, PartialEq)]
pub struct Ran {
    /// The model that ran, as the arm that ran it names it (the plant's
    /// own name for a car).
    pub model: &'static str,
    /// The law of each corner (the built law's name, `lookup_table` for
    /// the corners of a table classified once).
    pub laws: Vec<&'static str>,
    /// The name of each corner (`front`, `rear`; the full car's wheels;
    /// [`QUARTER_CORNER`] on a quarter car).
    pub corners: Vec<&'static str>,
    /// Each corner's designs, as its plant holds them: the index of a
    /// [`Command`] names one of them.
    pub designs: Vec<Vec<Suspension>>,
    /// Samples run.
    pub samples: usize,
}

/// The one corner of a quarter car, as the tables name it.
pub const QUARTER_CORNER: &str = "wheel";

/// Why a scenario could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// A parameter, a pairing or a sample the model refuses.
    #[error("{0}")]
    Model(#[from] ModelError),
    /// The pneumatic spring cannot hold a design, or left its reach.
    #[error("{0}")]
    Pneumatic(#[from] PneumaticError),
}

impl Scenario {
    /// The lookup inputs of corner `c` (module doc).
    fn parts(&self, c: usize) -> Option<&LookupParts> {
        match self.lookup.len() {
            0 => None,
            1 => self.lookup.first(),
            _ => self.lookup.get(c),
        }
    }

    /// Builds the plant and the laws, runs them on the one loop
    /// ([`crate::closed_loop`]) and hands every sample `n` to
    /// `observe(n, corners)`: each corner's [`Sample`] (its quarter-car
    /// signals, the command applied over the step from `n`, the damper
    /// coefficient and the stiffness over that step).
    pub fn run(&self, mut observe: impl FnMut(usize, &[Sample])) -> Result<Ran, ScenarioError> {
        let n = self.model.corners();
        if self.lookup.len() > 1 && self.lookup.len() != n {
            return Err(ModelError {
                quantity: "lookup-table inputs per corner",
                symbol: "lookup",
                value: self.lookup.len() as f64,
                unit: "",
                allowed: format!("one, or one per corner of the {} ({n})", self.model.name()),
            }
            .into());
        }
        let r = &self.road;
        if !self.corner.is_linear() && matches!(self.model, Model::Pneumatic(_)) {
            return Err(ModelError {
                quantity: "nonlinear corner (damper map, stops, unilateral tyre)",
                symbol: "corner",
                value: f64::NAN,
                unit: "",
                allowed: "the linear, half and full car: the pneumatic spring's plant holds no damper map, stops or unilateral tyre yet".into(),
            }
            .into());
        }
        let spec = match (&self.control, &self.model) {
            (Control::Law(spec), _) => Some(spec),
            (Control::RearLqr(_), Model::Quarter(_) | Model::Pneumatic(_)) => {
                let law = format!("the rear law {}", self.control.name());
                return Err(no_axle_ahead(&law, self.model.name()).into());
            }
            (Control::RearLqr(_), _) => None,
        };
        match &self.model {
            Model::Quarter(v) => {
                let p = r.front()?;
                let spec = spec.unwrap_or_else(|| unreachable!("refused above"));
                let mut law = spec.build(v, self.parts(0))?;
                let (name, designs) = (law.name(), law.designs());
                let observe = |n, s: &Sample| observe(n, std::slice::from_ref(s));
                if self.corner.is_linear() {
                    let mut plant = QuarterCarPlant::new(*v, &designs, p.dt)?;
                    run_any(&mut plant, &p, &mut law, &self.hardware, observe)?;
                } else if self.corner.mr.is_some() {
                    let mut plant = MrQuarterPlant::new(*v, &designs, p.dt, &self.corner)?;
                    run_any(&mut plant, &p, &mut law, &self.hardware, observe)?;
                } else {
                    let mut plant = NonlinearQuarterPlant::new(*v, &designs, p.dt, &self.corner)?;
                    run_any(&mut plant, &p, &mut law, &self.hardware, observe)?;
                }
                Ok(Ran::one("quarter_car", name, designs, p.steps()))
            }
            Model::Pneumatic(car) => {
                let p = r.front()?;
                let spec = spec.unwrap_or_else(|| unreachable!("refused above"));
                let mut law = spec.build(&car.vehicle, self.parts(0))?;
                let (name, designs) = (law.name(), law.designs());
                let mut plant = PneumaticPlant::new(car, &designs, p.dt)?;
                run_any(&mut plant, &p, &mut law, &self.hardware, |n, s| {
                    observe(n, std::slice::from_ref(s))
                })?;
                Ok(Ran::one("pneumatic_quarter_car", name, designs, p.steps()))
            }
            Model::Half(car) => {
                let p = r.front()?;
                let front = Track::from_profile(&p);
                let rear = front.delayed(&r.speeds(), car.wheelbase())?;
                self.car::<HalfCar, 4, 8, 2>(*car, [&front, &rear], &mut observe)
            }
            Model::Full(car, coherence) => {
                let (p, speeds, left) = (car.params(), r.speeds(), r.front()?);
                let front = pair_from_profile(&left, &speeds, r.seed(), *coherence, p.track)?;
                let rear = front.delayed(&speeds, p.wheelbase)?;
                self.car::<FullCar, 7, 14, 4>(
                    *car,
                    [&front.left, &front.right, &rear.left, &rear.right],
                    &mut observe,
                )
            }
        }
    }

    /// A car's run: the laws per corner or classified once, on its plant.
    fn car<M: CornerModel<N, C> + Copy, const N: usize, const NS: usize, const C: usize>(
        &self,
        car: M,
        tracks: [&Track; C],
        observe: &mut impl FnMut(usize, &[Sample]),
    ) -> Result<Ran, ScenarioError> {
        let parts: Option<[LookupParts; C]> = match self.lookup.len() {
            0 => None,
            _ => Some(std::array::from_fn(|c| {
                *self
                    .parts(c)
                    .unwrap_or_else(|| unreachable!("checked in run"))
            })),
        };
        let speeds = self.road.speeds();
        match self.control {
            Control::Law(spec) => {
                let distance =
                    (self.classify == Classify::Once).then(|| distances(tracks[0], &speeds));
                let mut laws = car_laws(&car, &spec, parts.as_ref(), self.classify, distance)?;
                let names = match &laws {
                    CarLaws::PerCorner(l) => l.0.iter().map(AnyLaw::name).collect(),
                    CarLaws::Once(_) => vec!["lookup_table"; C],
                };
                self.car_run::<M, _, N, NS, C>(car, tracks, &mut laws, names, observe)
            }
            Control::RearLqr(rear) => {
                let x = car.corner_x();
                let back = (0..C).find(|&c| x[c] < x[0]).unwrap_or(0);
                let (Some(front), Some(behind)) = (self.parts(0), self.parts(back)) else {
                    return Err(ModelError {
                        quantity: "lookup-table inputs",
                        symbol: "lookup",
                        value: 0.0,
                        unit: "",
                        allowed: format!(
                            "the front and rear axle's for the rear law {}",
                            self.control.name()
                        ),
                    }
                    .into());
                };
                let lookup = AxleLookup {
                    settings: front.settings,
                    front: front.thresholds,
                    rear: behind.thresholds,
                    designs: AxleDesigns {
                        front: front.designs,
                        rear: behind.designs,
                    },
                };
                let mut laws = PreviewLaws::new(&car, &lookup, &rear, tracks, &speeds)?;
                let names = vec![self.control.name(); C];
                self.car_run::<M, _, N, NS, C>(car, tracks, &mut laws, names, observe)
            }
        }
    }

    /// `laws` on `car` through the one loop, each sample handed on as
    /// the corners' views.
    fn car_run<M, L, const N: usize, const NS: usize, const C: usize>(
        &self,
        car: M,
        tracks: [&Track; C],
        laws: &mut L,
        names: Vec<&'static str>,
        observe: &mut impl FnMut(usize, &[Sample]),
    ) -> Result<Ran, ScenarioError>
    where
        M: CornerModel<N, C> + Copy,
        L: CornerLaws<C>,
    {
        let mut plant: CarPlant<M, N, NS, C> = plant_for(car, laws, self.road.dt())?;
        if !self.corner.is_linear() {
            plant = plant.with_corner(&self.corner)?;
        }
        // The corner views need the plant's geometry only, not its
        // discretisations: a copy serves them while the loop owns the plant.
        let view = plant.clone();
        let designs = (0..C)
            .map(|c| (0..view.designs(c)).map(|i| view.design(c, i)).collect())
            .collect();
        let mut samples = 0;
        corners::run(&mut plant, tracks, laws, &self.hardware, |n, s, u| {
            let q: [Sample; C] = std::array::from_fn(|c| {
                let applied = u[c];
                Sample {
                    signals: view.corner(s, c),
                    applied,
                    // A car holds its designs' stiffnesses only (a law
                    // that commands a spring is refused by the loop).
                    damping: held_coefficient(|i| view.design(c, i).cs(), &applied),
                    ks: view.design(c, applied.design()).ks(),
                }
            });
            observe(n, &q);
            samples += 1;
        })?;
        Ok(Ran {
            model: M::NAME,
            laws: names,
            corners: M::CORNERS.to_vec(),
            designs,
            samples,
        })
    }
}

impl Ran {
    fn one(
        model: &'static str,
        law: &'static str,
        designs: Vec<Suspension>,
        samples: usize,
    ) -> Self {
        Self {
            model,
            laws: vec![law],
            corners: vec![QUARTER_CORNER],
            designs: vec![designs],
            samples,
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::laws::testkit::{lookup_parts, realistic_hardware, thesis_vehicle};
    use crate::vehicles::car_plant::testkit::course;

    /// `law` on `model` with each corner's lookup inputs from its own
    /// quarter car, over the test course of `seconds` (seed 7, 1 kHz).
    pub(crate) fn scenario(
        model: Model,
        control: Control,
        classify: Classify,
        hardware: Hardware,
        seconds: f64,
    ) -> Scenario {
        let lookup = (0..model.corners())
            .map(|c| model.corner_vehicle(c).map(|v| lookup_parts(&v)))
            .collect::<Result<Vec<_>, _>>()
            .unwrap();
        Scenario {
            model,
            control,
            lookup,
            classify,
            hardware,
            corner: CornerElements::default(),
            road: Road {
                course: course(seconds),
                dt: 1e-3,
                band: Band::THESIS,
                seed: 7,
            }
            .into(),
        }
    }

    /// The scenario is the run its parts make by hand: the quarter car's
    /// lookup table through `Scenario::run` gives, bit for bit, the
    /// closed loop's record of the same law, plant and road.
    #[test]
    fn a_scenario_is_the_run_of_its_parts() {
        let v = thesis_vehicle();
        let s = scenario(
            Model::Quarter(v),
            Control::Law(LawSpec::LookupTable),
            Classify::PerCorner,
            realistic_hardware(),
            20.0,
        );
        let mut acc = vec![];
        s.run(|_, q| acc.push(q[0].signals.outputs.sprung_accel))
            .unwrap();
        let p = synthesize(&course(20.0), 1e-3, Band::THESIS, 7).unwrap();
        let mut law = LawSpec::LookupTable.build(&v, Some(&s.lookup[0])).unwrap();
        let want =
            crate::closed_loop::simulate_any_history(&v, &p, &mut law, &realistic_hardware())
                .unwrap();
        assert_eq!(acc.len(), want.sprung_accel.len());
        assert!(
            acc.iter()
                .zip(&want.sprung_accel)
                .all(|(a, b)| a.to_bits() == b.to_bits())
        );
    }

    /// Every sample of `s`'s run, per corner, as bits.
    fn bits(s: &Scenario) -> (Ran, Vec<u64>) {
        let mut out = vec![];
        let ran = s
            .run(|_, q| {
                for c in q {
                    let o = &c.signals.outputs;
                    out.extend(
                        [o.sprung_accel, o.tire_deflection, c.damping, c.ks].map(f64::to_bits),
                    );
                }
            })
            .unwrap();
        (ran, out)
    }

    /// A road given as the synthesis of its seed runs every model exactly
    /// as the synthesized road does (the half car's rear track delayed,
    /// the full car's right track drawn from the given profile's own
    /// lines): the pipeline's `road` node then drives the cars the tests
    /// here drive.
    #[test]
    fn a_given_road_runs_as_its_synthesis() {
        let v = thesis_vehicle();
        let suv = FullCar::suv();
        let coherence = Coherence::Exponential { rho: 2.0 };
        for model in [
            Model::Quarter(v),
            Model::Half(suv.symmetric_half()),
            Model::Full(suv, coherence),
        ] {
            let synth = scenario(
                model,
                Control::Law(LawSpec::SkyhookOnOff {
                    ks: 20_000.0,
                    damper: [300.0, 4_000.0],
                }),
                Classify::PerCorner,
                realistic_hardware(),
                8.0,
            );
            let Roads::Synthesized(r) = &synth.road else {
                unreachable!()
            };
            let given = Scenario {
                road: Roads::Given(GivenRoad {
                    profile: synthesize(&r.course, r.dt, r.band, r.seed).unwrap(),
                    speeds: segment_speeds(&r.course),
                    seed: r.seed,
                }),
                ..synth.clone()
            };
            let (ran, want) = bits(&synth);
            let (ran_given, got) = bits(&given);
            assert_eq!(ran, ran_given);
            assert_eq!(ran.corners.len(), synth.model.corners());
            assert_eq!(ran.designs.len(), synth.model.corners());
            assert!(!want.is_empty());
            assert!(want == got, "{}: the given road ran otherwise", ran.model);
        }
    }
}

#[cfg(test)]
mod corner_tests {
    use super::tests::scenario;
    use super::*;
    use crate::corner::damper::{DamperMap, Setting, Variable};
    use crate::corner::stops::{StopSpring, Stops};
    use crate::laws::testkit::{realistic_hardware, thesis_vehicle};

    fn bits(s: &Scenario) -> Vec<u64> {
        let mut out = vec![];
        s.run(|_, q| {
            for c in q {
                let o = &c.signals.outputs;
                out.extend([o.sprung_accel, o.tire_deflection, c.damping].map(f64::to_bits));
            }
        })
        .unwrap();
        out
    }

    fn spring(k: f64) -> StopSpring {
        StopSpring::Polynomial {
            k1_n_per_m: k,
            k2_n_per_m2: 0.0,
            k3_n_per_m3: 0.0,
        }
    }

    /// On every model the nonlinear corner with linear elements (a damper
    /// map of two lines equal to the laws' range, stops far out of reach,
    /// the bilateral tyre) runs the linear car bit for bit, for an on-off,
    /// a continuous and a passive law under realistic hardware; with the
    /// stops within reach and the unilateral tyre the half and full car
    /// run otherwise. The pneumatic car refuses a nonlinear corner, naming
    /// it.
    #[test]
    fn linear_elements_leave_every_model_as_it_was() {
        let v = thesis_vehicle();
        let suv = FullCar::suv();
        let lines = CornerElements {
            damper: Some(DamperMap {
                settings: vec![
                    Setting::Linear { c_ns_per_m: 1500.0 },
                    Setting::Linear { c_ns_per_m: 4500.0 },
                ],
                variable: Variable::Continuous,
                reference_velocity_m_per_s: 0.3,
            }),
            stops: Some(Stops {
                travel_m: [-0.5, 0.5],
                bump: spring(1e5),
                rebound: spring(1e5),
                damping_ns_per_m: 0.0,
            }),
            ..CornerElements::default()
        };
        let near = CornerElements {
            stops: Some(Stops {
                travel_m: [-0.005, 0.005],
                bump: spring(1e5),
                rebound: spring(1e5),
                damping_ns_per_m: 0.0,
            }),
            tyre: crate::corner::Tyre::Unilateral,
            ..CornerElements::default()
        };
        let laws = [
            LawSpec::ShAdd {
                ks: 26400.0,
                damper: [1500.0, 4500.0],
                crossover_hz: 1.5,
            },
            LawSpec::SkyhookContinuous {
                ks: 26400.0,
                damper: [1500.0, 4500.0],
                c_sky: 4000.0,
            },
            LawSpec::Passive {
                ks: 26400.0,
                cs: 3000.0,
            },
        ];
        for model in [
            Model::Quarter(v),
            Model::Half(suv.symmetric_half()),
            Model::Full(suv, Coherence::Exponential { rho: 2.0 }),
        ] {
            for law in laws {
                let base = scenario(
                    model.clone(),
                    Control::Law(law),
                    Classify::PerCorner,
                    realistic_hardware(),
                    6.0,
                );
                let want = bits(&base);
                let with = Scenario {
                    corner: lines.clone(),
                    ..base.clone()
                };
                assert!(bits(&with) == want, "{} {}", model.name(), law.law_name());
                let moved = Scenario {
                    corner: near.clone(),
                    ..base.clone()
                };
                assert!(
                    bits(&moved) != want,
                    "{} {}: nothing moved",
                    model.name(),
                    law.law_name()
                );
            }
        }
        let pneumatic = scenario(
            Model::Pneumatic(crate::pneumatic::plant::testkit::thesis_car(
                v,
                crate::pneumatic::plant::testkit::thesis_flow(),
            )),
            Control::Law(laws[2]),
            Classify::PerCorner,
            Hardware::IDEAL,
            2.0,
        );
        let e = Scenario {
            corner: near,
            ..pneumatic
        }
        .run(|_, _| {})
        .unwrap_err();
        assert!(e.to_string().contains("pneumatic"), "{e}");
    }

    /// The rear axle's stops on a car: `rear_stops` equal to `stops` runs
    /// as `stops` alone, bit for bit; rear stops within reach move the run
    /// of the half car with the front's far away. The quarter car refuses
    /// `rear_stops`, naming them.
    #[test]
    fn the_rear_axle_takes_its_own_stops() {
        let suv = FullCar::suv();
        let stops = |t: f64| Stops {
            travel_m: [-t, t],
            bump: spring(2e5),
            rebound: spring(2e5),
            damping_ns_per_m: 0.0,
        };
        let base = scenario(
            Model::Half(suv.symmetric_half()),
            Control::Law(LawSpec::Passive {
                ks: 26400.0,
                cs: 3000.0,
            }),
            Classify::PerCorner,
            Hardware::IDEAL,
            6.0,
        );
        let with = |front: f64, rear: Option<f64>| Scenario {
            corner: CornerElements {
                stops: Some(stops(front)),
                rear_stops: rear.map(stops),
                ..CornerElements::default()
            },
            ..base.clone()
        };
        let far = bits(&with(0.5, None));
        assert!(bits(&with(0.5, Some(0.5))) == far);
        let near = bits(&with(0.5, Some(0.004)));
        assert!(near != far, "the rear stops changed nothing");
        let quarter = scenario(
            Model::Quarter(thesis_vehicle()),
            base.control,
            Classify::PerCorner,
            Hardware::IDEAL,
            2.0,
        );
        let e = Scenario {
            corner: CornerElements {
                stops: Some(stops(0.1)),
                rear_stops: Some(stops(0.1)),
                ..CornerElements::default()
            },
            ..quarter
        }
        .run(|_, _| {})
        .unwrap_err();
        assert!(e.to_string().contains("rear_stops"), "{e}");
    }
}
