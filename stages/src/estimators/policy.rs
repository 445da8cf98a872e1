//! An estimator in the simulation loop: sensor → estimator → design.
//!
//! [`EstimatorPolicy`] is a [`Policy`] for [`crate::sim::simulate`]. At
//! every simulation sample `n` it feeds the true unsprung acceleration to
//! its [`Sensor`]; at the sensor's sampling instants the reading goes to
//! the estimator together with the [`Conditions`] (vehicle, the setting in
//! force while the sample was taken, the speed of the course segment at
//! `n`). Then:
//!
//! - **closed loop**: the design of the estimator's state is applied from
//!   `n` on (`designs[state - 1]`), so the estimator sees the consequences
//!   of its own choices, as the thesis' controller does;
//! - **open loop**: one fixed design is applied throughout and the
//!   estimator only watches.
//!
//! Either way the history's setting id is the estimator's state, so
//! confusion matrices can be read off [`crate::sim::History::state`]. The
//! switch is instantaneous (as in the thesis) unless
//! [`EstimatorPolicy::with_stiffness_lag`] gives the stiffness the
//! first-order lag of [`crate::controller::Switched`].
//!
//! With an ideal sensor and [`super::table_rule::TableRule`] this is the
//! same loop as `Switched`, step for step (tested there).

use super::{Conditions, Estimate, RoadEstimator};
use crate::controller::StiffnessLag;
use crate::error::{ModelError, positive};
use crate::road::{Course, Profile};
use crate::sensors::{Sensor, SensorSpec};
use crate::sim::{Outputs, Policy};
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

/// Sensor + estimator as a simulation policy (module doc).
#[derive(Debug, Clone)]
pub struct EstimatorPolicy<E: RoadEstimator> {
    estimator: E,
    sensor: Sensor,
    vehicle: Vehicle,
    designs: [Suspension; 4],
    fixed: Option<Suspension>,
    speeds: SpeedSchedule,
    last: Estimate,
    estimates: Vec<Estimate>,
    record: bool,
    lag: StiffnessLag,
}

impl<E: RoadEstimator> EstimatorPolicy<E> {
    #[allow(clippy::too_many_arguments)]
    fn build(
        estimator: E,
        sensor: SensorSpec,
        seed: u64,
        vehicle: Vehicle,
        designs: [Suspension; 4],
        fixed: Option<Suspension>,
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
        let lag = StiffnessLag::new(
            fixed.unwrap_or(designs[last.state.clamp(1, 4) - 1]).ks(),
            ts,
            None,
        )?;
        Ok(Self {
            estimator,
            sensor,
            vehicle,
            designs,
            fixed,
            speeds,
            last,
            estimates: Vec::new(),
            record: false,
            lag,
        })
    }

    /// A first-order lag of time constant `stiffness_lag_s` \[s\] on the
    /// stiffness changes of the closed loop, stepped at every sensor sample
    /// as [`crate::controller::Switched`] steps it at every controller
    /// sample ([`StiffnessLag`]); the damping still switches at once. With
    /// an ideal sensor at the controller's rate, `TableRule` under this lag
    /// is `Switched` with the same lag, step for step.
    pub fn with_stiffness_lag(mut self, stiffness_lag_s: Option<f64>) -> Result<Self, ModelError> {
        self.lag = StiffnessLag::new(self.lag.ks(), self.sensor.sample_period(), stiffness_lag_s)?;
        Ok(self)
    }

    /// Closed loop: the estimator's state selects `designs[state - 1]`
    /// (`designs[0]` is the class D design). `seed` seeds the sensor noise;
    /// `dt` is the simulation step \[s\].
    pub fn closed_loop(
        estimator: E,
        sensor: SensorSpec,
        seed: u64,
        vehicle: Vehicle,
        designs: [Suspension; 4],
        speeds: SpeedSchedule,
        dt: f64,
    ) -> Result<Self, ModelError> {
        Self::build(estimator, sensor, seed, vehicle, designs, None, speeds, dt)
    }

    /// Open loop: `design` throughout; the estimator only watches.
    pub fn open_loop(
        estimator: E,
        sensor: SensorSpec,
        seed: u64,
        vehicle: Vehicle,
        design: Suspension,
        speeds: SpeedSchedule,
        dt: f64,
    ) -> Result<Self, ModelError> {
        Self::build(
            estimator,
            sensor,
            seed,
            vehicle,
            [design; 4],
            Some(design),
            speeds,
            dt,
        )
    }

    /// Also keep every estimate (one per sensor sample) for inspection.
    pub fn recording(mut self) -> Self {
        self.record = true;
        self
    }

    /// The estimates recorded so far (empty unless [`Self::recording`]).
    pub fn estimates(&self) -> &[Estimate] {
        &self.estimates
    }

    /// The estimator.
    pub fn estimator(&self) -> &E {
        &self.estimator
    }

    fn target(&self) -> Suspension {
        self.fixed
            .unwrap_or(self.designs[self.last.state.clamp(1, 4) - 1])
    }

    fn applied(&self) -> Suspension {
        self.lag.setting(self.target())
    }
}

impl<E: RoadEstimator> Policy for EstimatorPolicy<E> {
    fn decide(&mut self, n: usize, out: &Outputs) -> (Suspension, u8) {
        if let Some(r) = self.sensor.feed(n, out.unsprung_accel) {
            let at = Conditions {
                vehicle: self.vehicle,
                suspension: self.applied(),
                speed: self.speeds.at(n),
            };
            self.last = self.estimator.update(r.value, &at);
            self.lag.step(self.target().ks());
            if self.record {
                self.estimates.push(self.last);
            }
        }
        (self.applied(), self.last.state as u8)
    }

    fn decide_initial(&mut self) -> (Suspension, u8) {
        (self.applied(), self.last.state as u8)
    }
}

#[cfg(test)]
mod tests {
    use super::super::rms_corrected::{RmsCorrected, RmsCorrectedSettings};
    use super::super::testkit;
    use super::*;
    use crate::controller::{LookupSettings, LookupTable, Switched, Thresholds};
    use crate::road::{Band, Segment, synthesize};
    use crate::sim::simulate_history;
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
        let mut sw = Switched::new(lut, testkit::designs(), 1e-3, None).unwrap();
        let thesis = simulate_history(&v, &p, &mut sw).unwrap();
        assert!(flips(&thesis.state) >= 20, "{}", flips(&thesis.state));
        let est = RmsCorrected::new(RmsCorrectedSettings::default()).unwrap();
        let speeds = SpeedSchedule::from_course(&course, &p).unwrap();
        let mut pol = EstimatorPolicy::closed_loop(
            est,
            SensorSpec::default(),
            0,
            v,
            testkit::designs(),
            speeds,
            1e-3,
        )
        .unwrap();
        let h = simulate_history(&v, &p, &mut pol).unwrap();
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
        let mut pol = EstimatorPolicy::open_loop(
            est,
            SensorSpec::default(),
            0,
            v,
            a,
            SpeedSchedule::from_course(&course, &p).unwrap(),
            1e-3,
        )
        .unwrap()
        .recording();
        let h = simulate_history(&v, &p, &mut pol).unwrap();
        assert!(h.ks.iter().all(|&k| k == a.ks()));
        assert_eq!(*h.state.last().unwrap(), 1);
        assert_eq!(pol.estimates().len(), 3000);
        let wrong = EstimatorPolicy::open_loop(
            RmsCorrected::new(RmsCorrectedSettings {
                sample_rate_hz: 50.0,
                ..Default::default()
            })
            .unwrap(),
            SensorSpec::default(),
            0,
            v,
            a,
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
