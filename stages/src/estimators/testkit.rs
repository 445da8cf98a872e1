//! Shared fixtures of the estimator tests: the thesis' car and designs, and
//! open-loop runs on stationary roads.

use super::{Conditions, Estimate, RoadEstimator};
use crate::closed_loop::passive_history;
use crate::road::{Band, Course, Segment, synthesize};
use crate::sensors::{Sensor, SensorSpec};
use crate::vehicle::{Suspension, Vehicle};

/// The thesis' Table 3-6 designs, state order (D, C, B, A).
pub fn designs() -> [Suspension; 4] {
    [
        Suspension::new(19278.61, 2022.43).unwrap(),
        Suspension::new(22619.91, 2875.51).unwrap(),
        Suspension::new(28475.96, 3289.28).unwrap(),
        Suspension::new(35200.0, 4500.0).unwrap(),
    ]
}

pub fn vehicle(ms: f64) -> Vehicle {
    Vehicle::new(ms, 45.45, 170e3).unwrap()
}

/// Conditions with design index `d` (0 = D design) at `kmh`.
pub fn conditions(ms: f64, d: usize, kmh: f64) -> Conditions {
    Conditions {
        vehicle: vehicle(ms),
        suspension: designs()[d],
        speed: kmh / 3.6,
    }
}

/// Unsprung acceleration at 1 kHz of the passive car `at` on a stationary
/// road `s0` for `duration` s (road seed `seed`).
pub fn unsprung(at: &Conditions, s0: f64, duration: f64, seed: u64) -> Vec<f64> {
    let course = Course {
        segments: vec![Segment::new(s0, at.speed * 3.6, duration).unwrap()],
    };
    let p = synthesize(&course, 1e-3, Band::THESIS, seed).unwrap();
    passive_history(&at.vehicle, &p, at.suspension)
        .unwrap()
        .unsprung_accel
}

/// Feeds `u` (1 kHz) through `sensor` (seed `seed`) into `est`; returns
/// every estimate.
pub fn run<E: RoadEstimator>(
    est: &mut E,
    at: &Conditions,
    u: &[f64],
    sensor: SensorSpec,
    seed: u64,
) -> Vec<Estimate> {
    let mut s = Sensor::new(sensor, 1e-3, seed).unwrap();
    u.iter()
        .enumerate()
        .filter_map(|(n, &x)| s.feed(n, x))
        .map(|r| est.update(r.value, at))
        .collect()
}

/// The `S0` estimates at decision instants.
pub fn decided_s0(e: &[Estimate]) -> Vec<f64> {
    e.iter()
        .filter(|e| e.decided)
        .filter_map(|e| e.s0)
        .collect()
}

/// Mean and sample standard deviation.
pub fn mean_sd(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, v.sqrt())
}
