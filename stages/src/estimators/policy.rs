//! An estimator in the simulation loop: sensor → estimator → design.
//!
//! [`Watch`] is a sensor and an estimator watching a run: at every
//! simulation sample `n` it feeds the true unsprung acceleration to its
//! [`Sensor`]; at the sensor's sampling instants the reading goes to the
//! estimator together with the [`Conditions`] (vehicle, the setting in
//! force while the sample was taken, the speed of the course segment at
//! `n`). Two uses:
//!
//! - **closed loop** ([`EstimatorLaw`], a [`Law`] of the one loop
//!   [`crate::closed_loop::run`], at every simulation step): the design of
//!   the estimator's state is commanded from `n` on (`designs[state - 1]`),
//!   so the estimator sees the consequences of its own choices, as the
//!   thesis' controller does;
//! - **open loop**: one fixed design runs ([`crate::laws::Passive`]) and the
//!   watch observes the loop's samples ([`Watch::observe`]).
//!
//! Either way the estimator's state is the controller state (1 = D … 4 = A),
//! so confusion matrices can be read off the states recorded. The switch
//! is instantaneous (as in the thesis) unless
//! [`EstimatorLaw::with_stiffness_lag`] gives the stiffness the first-order
//! lag of [`crate::laws::LookupTableLaw`] ([`StiffnessLag`], stepped at
//! every sensor sample; the law then commands [`Command::Spring`] between
//! designs).
//!
//! With an ideal sensor and [`super::table_rule::TableRule`] this is the
//! lookup-table law, step for step (tested there).

use super::{Conditions, Estimate, RoadEstimator};
use crate::closed_loop::run;
use crate::controller::StiffnessLag;
use crate::error::{ModelError, positive};
use crate::hardware::Hardware;
use crate::laws::{Law, Measured, Passive};
use crate::plant::{Command, QuarterCarPlant};
use crate::road::{Course, Profile};
use crate::sensors::{Sensor, SensorSpec};
use crate::sim::History;
use crate::vehicle::{Suspension, Vehicle};

/// Speed per course segment, by first simulation sample.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedSchedule {
    /// `(first sample, speed [m/s])`, first samples increasing from 0.
    steps: Vec<(usize, f64)>,
}

impl SpeedSchedule {
    /// One speed \[m/s\] throughout.
    pub fn constant(speed: f64) -> Result<Self, ModelError> {
        positive("speed", "speed", speed, "m/s")?;
        Ok(Self {
            steps: vec![(0, speed)],
        })
    }

    /// The speeds of `course`'s segments at `profile`'s segment starts
    /// (the profile synthesized from that course).
    pub fn from_course(course: &Course, profile: &Profile) -> Result<Self, ModelError> {
        if course.segments.is_empty() || profile.segment_starts.len() != course.segments.len() + 1 {
            return Err(ModelError {
                quantity: "number of course segments",
                symbol: "segments",
                value: course.segments.len() as f64,
                unit: "",
                allowed: format!(
                    "the profile's {} segments",
                    profile.segment_starts.len().saturating_sub(1)
                ),
            });
        }
        Ok(Self {
            steps: course
                .segments
                .iter()
                .zip(&profile.segment_starts)
                .map(|(s, &n)| (n, s.road.speed()))
                .collect(),
        })
    }

    /// Speed \[m/s\] at sample `n`.
    pub fn at(&self, n: usize) -> f64 {
        let i = self.steps.partition_point(|&(start, _)| start <= n);
        self.steps[i.saturating_sub(1)].1
    }
}

/// A sensor and an estimator watching a run (module doc).
#[derive(Debug, Clone)]
pub struct Watch<E: RoadEstimator> {
    estimator: E,
    sensor: Sensor,
    vehicle: Vehicle,
    speeds: SpeedSchedule,
    last: Estimate,
    estimates: Vec<Estimate>,
    record: bool,
}

impl<E: RoadEstimator> Watch<E> {
    /// `estimator` fed by a sensor of `sensor` on `vehicle` at simulation
    /// step `dt` \[s\]; `seed` seeds the sensor noise. The sensor's rate
    /// must be the estimator's.
    pub fn new(
        estimator: E,
        sensor: SensorSpec,
        seed: u64,
        vehicle: Vehicle,
        speeds: SpeedSchedule,
        dt: f64,
    ) -> Result<Self, ModelError> {
        let sensor = Sensor::new(sensor, dt, seed)?;
        let (ts, te) = (sensor.sample_period(), estimator.sample_period());
        if (ts / te - 1.0).abs() > 1e-9 {
            return Err(ModelError {
                quantity: "sensor sample rate",
                symbol: "sensor.sample_rate_hz",
                value: 1.0 / ts,
                unit: "Hz",
                allowed: format!("the estimator's rate {} Hz", 1.0 / te),
            });
        }
        let last = estimator.estimate();
        Ok(Self {
            estimator,
            sensor,
            vehicle,
            speeds,
            last,
            estimates: Vec::new(),
            record: false,
        })
    }

    /// Also keep every estimate (one per sensor sample) for inspection.
    pub fn recording(mut self) -> Self {
        self.record = true;
        self
    }

    /// Sample `n`: the true unsprung acceleration `wheel_accel` \[m/s²\]
    /// with `suspension` in force. Returns whether the sensor sampled
    /// (and the estimator updated) here.
    #[inline]
    pub fn observe(&mut self, n: usize, wheel_accel: f64, suspension: Suspension) -> bool {
        let Some(r) = self.sensor.feed(n, wheel_accel) else {
            return false;
        };
        let at = Conditions {
            vehicle: self.vehicle,
            suspension,
            speed: self.speeds.at(n),
        };
        self.last = self.estimator.update(r.value, &at);
        if self.record {
            self.estimates.push(self.last);
        }
        true
    }

    /// The estimator's state (1 = D … 4 = A).
    pub fn state(&self) -> usize {
        self.last.state
    }

    /// The estimates recorded so far (empty unless [`Self::recording`]).
    pub fn estimates(&self) -> &[Estimate] {
        &self.estimates
    }

    /// The estimator.
    pub fn estimator(&self) -> &E {
        &self.estimator
    }

    /// The sensor's sample period \[s\].
    pub fn sample_period(&self) -> f64 {
        self.sensor.sample_period()
    }
}

/// The closed loop: a [`Watch`] whose state selects the design (module
/// doc). The law runs at every simulation step (the sensor samples at its
/// own rate from there).
#[derive(Debug, Clone)]
pub struct EstimatorLaw<E: RoadEstimator> {
    watch: Watch<E>,
    designs: [Suspension; 4],
    dt: f64,
    lag: StiffnessLag,
}

impl<E: RoadEstimator> EstimatorLaw<E> {
    /// The estimator's state selects `designs[state - 1]` (`designs[0]` is
    /// the class D design); `dt` is the simulation step \[s\] the watch
    /// was made for.
    pub fn new(watch: Watch<E>, designs: [Suspension; 4], dt: f64) -> Result<Self, ModelError> {
        let ks0 = designs[watch.state().clamp(1, 4) - 1].ks();
        let lag = StiffnessLag::new(ks0, watch.sample_period(), None)?;
        Ok(Self {
            watch,
            designs,
            dt,
            lag,
        })
    }

    /// A first-order lag of time constant `stiffness_lag_s` \[s\] on the
    /// stiffness changes, stepped at every sensor sample as
    /// [`crate::laws::LookupTableLaw`] steps it at every controller update
    /// ([`StiffnessLag`]); the damping still switches at once. With an
    /// ideal sensor at the controller's rate, `TableRule` under this lag
    /// is the lookup-table law with the same lag, step for step.
    pub fn with_stiffness_lag(mut self, stiffness_lag_s: Option<f64>) -> Result<Self, ModelError> {
        self.lag = StiffnessLag::new(self.lag.ks(), self.watch.sample_period(), stiffness_lag_s)?;
        Ok(self)
    }

    /// The watch (its estimator and recorded estimates).
    pub fn watch(&self) -> &Watch<E> {
        &self.watch
    }

    fn index(&self) -> usize {
        self.watch.state().clamp(1, 4) - 1
    }

    /// The command of the estimator's state with the stiffness in force.
    #[inline]
    fn command_now(&self) -> Command {
        let i = self.index();
        if self.lag.ks().to_bits() == self.designs[i].ks().to_bits() {
            Command::Design(i)
        } else {
            Command::Spring {
                design: i,
                ks: self.lag.ks(),
            }
        }
    }
}

impl<E: RoadEstimator> Law for EstimatorLaw<E> {
    fn designs(&self) -> Vec<Suspension> {
        self.designs.to_vec()
    }
    fn start(&mut self, period: f64) -> Result<Command, ModelError> {
        if (period / self.dt - 1.0).abs() > 1e-12 {
            return Err(ModelError {
                quantity: "control period of the estimator law",
                symbol: "control_rate_hz",
                value: 1.0 / period,
                unit: "Hz",
                allowed: format!(
                    "the simulation rate {} Hz (the sensor samples from there)",
                    1.0 / self.dt
                ),
            });
        }
        Ok(self.command_now())
    }
    #[inline]
    fn command(&mut self, tick: usize, m: &Measured) -> Command {
        let applied = self.lag.setting(self.designs[self.index()]);
        if self.watch.observe(tick, m.wheel_accel, applied) {
            self.lag.step(self.designs[self.index()].ks());
        }
        self.command_now()
    }
    fn commands_spring(&self) -> bool {
        self.lag.lags()
    }
}

/// Runs `law` on the linear car `vehicle` over `profile` with ideal
/// hardware ([`crate::closed_loop::run`]) and records the thesis
/// simulator's history, the setting id the estimator's state.
pub fn closed_loop_history<E: RoadEstimator>(
    vehicle: &Vehicle,
    profile: &Profile,
    law: &mut EstimatorLaw<E>,
) -> Result<History, ModelError> {
    let mut plant = QuarterCarPlant::new(*vehicle, &law.designs(), profile.dt)?;
    let mut h = History::with_capacity(profile.dt, profile.steps());
    run(&mut plant, profile, law, &Hardware::IDEAL, |_, s| {
        h.push(&s.signals.outputs, s.applied.design() as u8 + 1, s.ks)
    })?;
    Ok(h)
}

/// The open loop: `design` on the linear car `vehicle` over `profile`
/// ([`crate::laws::Passive`], ideal hardware) with `watch` observing every
/// sample; the history's setting id is the estimator's state.
pub fn open_loop_history<E: RoadEstimator>(
    vehicle: &Vehicle,
    profile: &Profile,
    design: Suspension,
    watch: &mut Watch<E>,
) -> Result<History, ModelError> {
    let mut law = Passive::new(design);
    let mut plant = QuarterCarPlant::new(*vehicle, &law.designs(), profile.dt)?;
    let mut h = History::with_capacity(profile.dt, profile.steps());
    run(&mut plant, profile, &mut law, &Hardware::IDEAL, |n, s| {
        watch.observe(n, s.signals.outputs.unsprung_accel, design);
        h.push(&s.signals.outputs, watch.state() as u8, s.ks)
    })?;
    Ok(h)
}

#[cfg(test)]
mod tests {
    use super::super::rms_corrected::{RmsCorrected, RmsCorrectedSettings};
    use super::super::testkit;
    use super::*;
    use crate::closed_loop::simulate_law_history;
    use crate::controller::{LookupSettings, LookupTable, Thresholds};
    use crate::laws::LookupTableLaw;
    use crate::road::{Band, Segment, synthesize};
    use crate::thresholds::{Placement, derive};

    /// Where the thesis' controller flips, the RMS-corrected estimator does
    /// not: the light car (454.5 kg) at 40 km/h on a class-D road
    /// (256e-6) for 300 s, thresholds at the class bounds derived for
    /// 504.5 kg at 100 km/h (the table a user gets by default). The count
    /// rule flips between states 1 and 2 all the way (found 40 switches);
    /// `RmsCorrected` in closed loop switches once, to state 1, and stays.
    #[test]
    fn rms_corrected_removes_the_flipping_at_40_kmh() {
        let v = testkit::vehicle(454.5);
        let t = Thresholds::new(derive(
            &testkit::vehicle(504.5),
            &testkit::designs(),
            Placement::ClassBound,
            100.0 / 3.6,
            Band::THESIS,
        ))
        .unwrap();
        let course = Course {
            segments: vec![Segment::new(256e-6, 40.0, 300.0).unwrap()],
        };
        let p = synthesize(&course, 1e-3, Band::THESIS, 0).unwrap();
        let flips = |s: &[u8]| s.windows(2).filter(|w| w[0] != w[1]).count();
        let lut = LookupTable::new(LookupSettings::default(), t).unwrap();
        let mut sw = LookupTableLaw::new(lut, testkit::designs());
        let thesis = simulate_law_history(&v, &p, &mut sw, &Hardware::IDEAL).unwrap();
        assert!(flips(&thesis.design) >= 20, "{}", flips(&thesis.design));
        let est = RmsCorrected::new(RmsCorrectedSettings::default()).unwrap();
        let speeds = SpeedSchedule::from_course(&course, &p).unwrap();
        let watch = Watch::new(est, SensorSpec::default(), 0, v, speeds, 1e-3).unwrap();
        let mut pol = EstimatorLaw::new(watch, testkit::designs(), 1e-3).unwrap();
        let h = closed_loop_history(&v, &p, &mut pol).unwrap();
        assert_eq!(flips(&h.state), 1);
        assert_eq!(*h.state.last().unwrap(), 1);
    }

    /// Open loop: the fixed design is applied whatever the estimator says,
    /// and the recorded estimates are one per sensor sample.
    #[test]
    fn open_loop_keeps_the_design() {
        let v = testkit::vehicle(504.5);
        let course = Course {
            segments: vec![Segment::new(256e-6, 100.0, 30.0).unwrap()],
        };
        let p = synthesize(&course, 1e-3, Band::THESIS, 2).unwrap();
        let a = testkit::designs()[3];
        let est = RmsCorrected::new(RmsCorrectedSettings::default()).unwrap();
        let mut watch = Watch::new(
            est,
            SensorSpec::default(),
            0,
            v,
            SpeedSchedule::from_course(&course, &p).unwrap(),
            1e-3,
        )
        .unwrap()
        .recording();
        let h = open_loop_history(&v, &p, a, &mut watch).unwrap();
        assert!(h.ks.iter().all(|&k| k == a.ks()));
        assert_eq!(*h.state.last().unwrap(), 1);
        assert_eq!(watch.estimates().len(), 3000);
        let wrong = Watch::new(
            RmsCorrected::new(RmsCorrectedSettings {
                sample_rate_hz: 50.0,
                ..Default::default()
            })
            .unwrap(),
            SensorSpec::default(),
            0,
            v,
            SpeedSchedule::constant(27.0).unwrap(),
            1e-3,
        );
        assert_eq!(wrong.unwrap_err().symbol, "sensor.sample_rate_hz");
    }

    #[test]
    fn speed_schedule_follows_segments() {
        let course = Course {
            segments: vec![
                Segment::new(4e-6, 36.0, 2.0).unwrap(),
                Segment::new(4e-6, 72.0, 3.0).unwrap(),
            ],
        };
        let p = synthesize(&course, 1e-3, Band::THESIS, 0).unwrap();
        let s = SpeedSchedule::from_course(&course, &p).unwrap();
        assert_eq!(s.at(0), 10.0);
        assert_eq!(s.at(1999), 10.0);
        assert_eq!(s.at(2000), 20.0);
        assert_eq!(s.at(10_000), 20.0);
        assert!(SpeedSchedule::constant(-1.0).is_err());
    }
}
