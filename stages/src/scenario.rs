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
//! for the scenario's band and seed: the left (front) track of a car is the
//! quarter car's profile of the same seed, so the models of one scenario
//! family drive the same road. The rear tracks follow the front ones a
//! wheelbase later at each segment's speed
//! ([`crate::vehicles::track::Track::delayed`]); the full car's right track
//! is drawn with [`Coherence`] across its track width
//! ([`crate::vehicles::track::synthesize_pair`]).
//!
//! Each corner's law is built for that corner's quarter car
//! ([`crate::vehicles::car_plant::CornerModel::corner_vehicle`]), and the
//! lookup-table laws take each corner's [`LookupParts`] (one entry per
//! corner, or one for all). What the run saw is handed to an observer as
//! each corner's quarter-car signals ([`QuarterSignals`], the body point
//! above the wheel) and the command applied there; [`Ran`] says which
//! model and which laws ran.

use crate::closed_loop::run_any;
use crate::error::ModelError;
use crate::hardware::Hardware;
use crate::laws::{AnyLaw, Law, LawSpec, LookupParts};
use crate::plant::{Command, QuarterCarPlant, QuarterSignals};
use crate::pneumatic::{PneumaticCar, PneumaticError, PneumaticPlant};
use crate::road::{Band, Course, synthesize};
use crate::vehicles::axle_lookup::{AxleDesigns, AxleLookup, distances};
use crate::vehicles::car_plant::{CarPlant, CornerModel};
use crate::vehicles::corners::{self, CarLaws, CornerLaws, car_laws, plant_for};
use crate::vehicles::fullcar::FullCar;
use crate::vehicles::halfcar::{self, HalfCar};
use crate::vehicles::preview::{PreviewLaws, RearLqr, no_axle_ahead};
use crate::vehicles::track::{Coherence, Track, segment_speeds, synthesize_pair};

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

    /// The number of controlled corners (dampers).
    pub fn corners(&self) -> usize {
        match self {
            Model::Quarter(_) | Model::Pneumatic(_) => 1,
            Model::Half(_) => 2,
            Model::Full(..) => 4,
        }
    }
}

/// The road of a scenario: a course synthesized at step `dt` \[s\] in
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
    /// The road.
    pub road: Road,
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
    /// Samples run.
    pub samples: usize,
}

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
    /// `observe(n, corners, applied)`: each corner's signals and the
    /// command applied over the step from `n`.
    pub fn run(
        &self,
        mut observe: impl FnMut(usize, &[QuarterSignals], &[Command]),
    ) -> Result<Ran, ScenarioError> {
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
                let p = synthesize(&r.course, r.dt, r.band, r.seed)?;
                let spec = spec.unwrap_or_else(|| unreachable!("refused above"));
                let mut law = spec.build(v, self.parts(0))?;
                let name = law.name();
                let mut plant = QuarterCarPlant::new(*v, &law.designs(), p.dt)?;
                run_any(&mut plant, &p, &mut law, &self.hardware, |n, s| {
                    observe(n, &[s.signals], &[s.applied])
                })?;
                Ok(Ran::new("quarter_car", vec![name], p.steps()))
            }
            Model::Pneumatic(car) => {
                let p = synthesize(&r.course, r.dt, r.band, r.seed)?;
                let spec = spec.unwrap_or_else(|| unreachable!("refused above"));
                let mut law = spec.build(&car.vehicle, self.parts(0))?;
                let name = law.name();
                let mut plant = PneumaticPlant::new(car, &law.designs(), p.dt)?;
                run_any(&mut plant, &p, &mut law, &self.hardware, |n, s| {
                    observe(n, &[s.signals], &[s.applied])
                })?;
                Ok(Ran::new("pneumatic_quarter_car", vec![name], p.steps()))
            }
            Model::Half(car) => {
                let (front, rear) =
                    halfcar::tracks(&r.course, r.dt, r.band, r.seed, car.wheelbase())?;
                self.car::<HalfCar, 4, 8, 2>(*car, [&front, &rear], &mut observe)
            }
            Model::Full(car, coherence) => {
                let p = car.params();
                let front = synthesize_pair(&r.course, r.dt, r.band, r.seed, *coherence, p.track)?;
                let rear = front.delayed(&segment_speeds(&r.course), p.wheelbase)?;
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
        observe: &mut impl FnMut(usize, &[QuarterSignals], &[Command]),
    ) -> Result<Ran, ScenarioError> {
        let parts: Option<[LookupParts; C]> = match self.lookup.len() {
            0 => None,
            _ => Some(std::array::from_fn(|c| {
                *self
                    .parts(c)
                    .unwrap_or_else(|| unreachable!("checked in run"))
            })),
        };
        let speeds = segment_speeds(&self.road.course);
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
        observe: &mut impl FnMut(usize, &[QuarterSignals], &[Command]),
    ) -> Result<Ran, ScenarioError>
    where
        M: CornerModel<N, C> + Copy,
        L: CornerLaws<C>,
    {
        let mut plant: CarPlant<M, N, NS, C> = plant_for(car, laws, self.road.dt)?;
        // The corner views need the plant's geometry only, not its
        // discretisations: a copy serves them while the loop owns the plant.
        let view = plant.clone();
        let mut samples = 0;
        corners::run(&mut plant, tracks, laws, &self.hardware, |n, s, u| {
            let q: [QuarterSignals; C] = std::array::from_fn(|c| view.corner(s, c));
            observe(n, &q, u);
            samples += 1;
        })?;
        Ok(Ran::new(M::NAME, names, samples))
    }
}

impl Ran {
    fn new(model: &'static str, laws: Vec<&'static str>, samples: usize) -> Self {
        Self {
            model,
            laws,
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
            .map(|c| match &model {
                Model::Quarter(v) => Ok(*v),
                Model::Pneumatic(car) => Ok(car.vehicle),
                Model::Half(car) => car.corner_vehicle(c),
                Model::Full(car, _) => car.corner_vehicle(c),
            })
            .map(|v| v.map(|v| lookup_parts(&v)))
            .collect::<Result<Vec<_>, _>>()
            .unwrap();
        Scenario {
            model,
            control,
            lookup,
            classify,
            hardware,
            road: Road {
                course: course(seconds),
                dt: 1e-3,
                band: Band::THESIS,
                seed: 7,
            },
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
        s.run(|_, q, _| acc.push(q[0].outputs.sprung_accel))
            .unwrap();
        let p = synthesize(&s.road.course, 1e-3, Band::THESIS, 7).unwrap();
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
}
