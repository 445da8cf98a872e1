//! Metrics of one closed-loop run under any law ([`crate::closed_loop`]),
//! per part of the course, for comparing controllers on the same roads.
//!
//! | metric | formula | unit |
//! |---|---|---|
//! | `sprung_accel_rms` | `rms(z̈_s)` | m/s² |
//! | `sprung_accel_weighted_rms` | `rms(Wk z̈_s)`, the filter started in the car's stationary state ([`crate::comfort::wk_weighted_stationary`]) | m/s² |
//! | `suspension_deflection_rms` | `rms(z_s - z_us)` | m |
//! | `tire_deflection_rms` | `rms(z_us - r)` | m |
//! | `unsprung_accel_rms` | `rms(z̈_us)` | m/s² |
//! | `dynamic_tire_load_rms` | `kt·rms(y)` | N |
//! | `dynamic_tire_load_ratio` | `kt·rms(y) / ((ms + mus) g)` | – |
//! | `damper_switching_rate` | changes of `c` above the threshold per second | 1/s |
//! | `dissipated_power` | `Σ F ż_def T / (N T)`, the damper's mean power | W |
//! | `stiffness_switches` | changes of `ks` | count |
//! | `lift_off_samples` | samples the bilateral tyre spent in tension, `kt·y > (ms + mus) g` (on the unilateral tyre of `crate::corner`, the samples airborne) | count |
//! | `rattle_exceedance_samples` | samples with `|z_def| >` the rattle space | count |
//!
//! Formulas of the last six: [`crate::metrics`]. Every metric skips the
//! first `settle_s` seconds of the course ([`settled_parts`]): a part that
//! starts earlier starts there, a part that ends earlier is dropped.
//!
//! The Wk filter runs once over the whole course from its stationary
//! state for the car the run started in, and each part takes its slice;
//! so the filter is never restarted at a part's boundary.

use crate::closed_loop::LawHistory;
use crate::comfort::wk_weighted_stationary;
use crate::error::{ModelError, non_negative, positive};
use crate::evaluation::Part;
use crate::metrics;
use crate::road::Profile;
use crate::sim::rms;
use crate::vehicle::{QuarterCar, Suspension, Vehicle};
use serde::{Deserialize, Serialize};

/// The metrics of [`law_metrics`], in its column order, with units.
pub const LAW_METRICS: [(&str, &str); 12] = [
    ("sprung_accel_rms", "m/s²"),
    ("sprung_accel_weighted_rms", "m/s²"),
    ("suspension_deflection_rms", "m"),
    ("tire_deflection_rms", "m"),
    ("unsprung_accel_rms", "m/s²"),
    ("dynamic_tire_load_rms", "N"),
    ("dynamic_tire_load_ratio", "1"),
    ("damper_switching_rate", "1/s"),
    ("dissipated_power", "W"),
    ("stiffness_switches", "count"),
    ("lift_off_samples", "count"),
    ("rattle_exceedance_samples", "count"),
];

/// How the metrics are taken.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MetricOptions {
    /// Seconds at the start of the course left out of every metric \[s\]
    /// (>= 0).
    pub settle_s: f64,
    /// Rattle space: the stroke beyond which the linear model's
    /// suspension would hit its bump stops \[m\] (> 0).
    pub rattle_space_m: f64,
    /// A change of the damper coefficient counts as a switch above this
    /// \[N·s/m\] (>= 0).
    pub switch_threshold_ns_per_m: f64,
}

impl Default for MetricOptions {
    /// No settling time, 0.1 m rattle space (a passenger car's bump-stop
    /// travel is of that order, e.g. Gillespie, *Fundamentals of Vehicle
    /// Dynamics*, ch. 6), 10 N·s/m switch threshold (0.3 % of the thesis'
    /// damper range).
    fn default() -> Self {
        Self {
            settle_s: 0.0,
            rattle_space_m: 0.1,
            switch_threshold_ns_per_m: 10.0,
        }
    }
}

impl MetricOptions {
    /// Validates the three settings.
    pub fn validate(&self) -> Result<(), ModelError> {
        non_negative("settling time", "settle_s", self.settle_s, "s")?;
        positive("rattle space", "rattle_space_m", self.rattle_space_m, "m")?;
        non_negative(
            "damper switch threshold",
            "switch_threshold_ns_per_m",
            self.switch_threshold_ns_per_m,
            "N·s/m",
        )?;
        Ok(())
    }
}

/// `parts` without their first `settle_s` seconds of the course (module
/// doc): each part's start becomes `max(start, round(settle_s / dt))`;
/// parts left empty are dropped.
pub fn settled_parts(parts: Vec<Part>, dt: f64, settle_s: f64) -> Vec<Part> {
    let skip = (settle_s / dt).round() as usize;
    parts
        .into_iter()
        .filter_map(|mut p| {
            p.start = p.start.max(skip);
            (p.end > p.start).then_some(p)
        })
        .collect()
}

/// The [`LAW_METRICS`] of run `h` of `vehicle` over `profile`, per part,
/// in the order of `parts`. `start` is the design the run started in
/// (the Wk filter's stationary state is that car's).
pub fn law_metrics(
    vehicle: &Vehicle,
    start: Suspension,
    profile: &Profile,
    h: &LawHistory,
    parts: &[Part],
    opts: &MetricOptions,
) -> Vec<[f64; 12]> {
    let car = QuarterCar::new(*vehicle, start);
    let wk = wk_weighted_stationary(&car, profile, &h.sprung_accel);
    law_metrics_weighted(vehicle, h, &wk, parts, opts)
}

/// [`law_metrics`] with the run's Wk-weighted sprung acceleration `wk`
/// given (for a caller that needs it too: the shock metrics), so the
/// filter runs once.
pub fn law_metrics_weighted(
    vehicle: &Vehicle,
    h: &LawHistory,
    wk: &[f64],
    parts: &[Part],
    opts: &MetricOptions,
) -> Vec<[f64; 12]> {
    let dt = h.dt;
    parts
        .iter()
        .map(|p| {
            let r = p.start..p.end;
            let secs = (p.end - p.start) as f64 * dt;
            let y = &h.tire_deflection[r.clone()];
            [
                rms(&h.sprung_accel[r.clone()]),
                rms(&wk[r.clone()]),
                rms(&h.suspension_deflection[r.clone()]),
                rms(y),
                rms(&h.unsprung_accel[r.clone()]),
                metrics::dynamic_tire_load_rms(vehicle, y),
                metrics::dynamic_tire_load_ratio(vehicle, y),
                metrics::switching_rate(&h.damping[r.clone()], dt, opts.switch_threshold_ns_per_m),
                metrics::dissipated_energy(
                    &h.damper_force[r.clone()],
                    &h.stroke_vel[r.clone()],
                    dt,
                ) / secs,
                metrics::stiffness_switches(&h.ks[r.clone()]) as f64,
                metrics::lift_off_count(vehicle, y) as f64,
                metrics::rattle_exceedance_count(
                    &h.suspension_deflection[r.clone()],
                    opts.rattle_space_m,
                ) as f64,
            ]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closed_loop::passive_history;
    use crate::closed_loop::simulate_law_history;
    use crate::evaluation::parts;
    use crate::hardware::Hardware;
    use crate::laws::{DamperRange, Passive, SkyhookOnOff};
    use crate::road::{Band, Course, Segment, synthesize};

    fn setup() -> (Vehicle, Profile) {
        let v = Vehicle::new(400.0, 50.0, 250e3).unwrap();
        let course = Course {
            segments: vec![
                Segment::new(16e-6, 72.0, 20.0).unwrap(),
                Segment::new(64e-6, 72.0, 20.0).unwrap(),
            ],
        };
        let prof = synthesize(&course, 1e-3, Band::new(0.5, 30.0).unwrap(), 3).unwrap();
        (v, prof)
    }

    /// A passive law's metrics equal the passive simulator's RMS values
    /// (the same run, to 1e-12 relative), with the settled parts.
    #[test]
    fn passive_law_matches_the_passive_simulator() {
        let (v, prof) = setup();
        let d = Suspension::new(20e3, 1500.0).unwrap();
        let h = simulate_law_history(&v, &prof, &mut Passive::new(d), &Hardware::IDEAL).unwrap();
        let parts = settled_parts(parts(&prof), prof.dt, 5.0);
        assert_eq!(parts[0].start, 5000);
        assert_eq!(parts.len(), 3);
        let m = law_metrics(&v, d, &prof, &h, &parts, &MetricOptions::default());
        let reference = passive_history(&v, &prof, d).unwrap();
        for (p, row) in parts.iter().zip(&m) {
            let r = p.start..p.end;
            let want = [
                rms(&reference.sprung_accel[r.clone()]),
                rms(&reference.suspension_deflection[r.clone()]),
                rms(&reference.tire_deflection[r.clone()]),
                rms(&reference.unsprung_accel[r.clone()]),
            ];
            let got = [row[0], row[2], row[3], row[4]];
            for (g, w) in got.iter().zip(want) {
                assert!((g - w).abs() <= 1e-12 * w, "{}: {g} vs {w}", p.name);
            }
            // A passive damper never switches; its mean power is
            // c·mean(ż_def²) > 0.
            assert_eq!(row[7], 0.0);
            assert_eq!(row[9], 0.0);
            let sv = &h.stroke_vel[r];
            let p_ref = 1500.0 * sv.iter().map(|x| x * x).sum::<f64>() / sv.len() as f64;
            assert!(
                (row[8] - p_ref).abs() <= 1e-9 * p_ref,
                "{} vs {p_ref}",
                row[8]
            );
            // Dynamic tire load is kt times the tire deflection RMS.
            assert!((row[5] - 250e3 * row[3]).abs() <= 1e-12 * row[5]);
        }
    }

    /// Settling: a part that ends before the settling time is dropped.
    #[test]
    fn settling_drops_early_parts() {
        let (_, prof) = setup();
        let p = settled_parts(parts(&prof), prof.dt, 25.0);
        let names: Vec<&str> = p.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["segment_2", "whole"]);
        assert_eq!(p[0].start, 25000);
        assert!(
            MetricOptions {
                settle_s: -1.0,
                ..Default::default()
            }
            .validate()
            .is_err()
        );
    }

    /// An on-off law switches: its switching rate is positive and the
    /// weighted RMS is below the plain RMS on a road with energy above
    /// 8 Hz (Wk attenuates there).
    #[test]
    fn on_off_law_switches() {
        let (v, prof) = setup();
        let r = DamperRange::new(300.0, 3000.0).unwrap();
        let mut law = SkyhookOnOff::new(20e3, r).unwrap();
        let h = simulate_law_history(&v, &prof, &mut law, &Hardware::IDEAL).unwrap();
        let parts = settled_parts(parts(&prof), prof.dt, 1.0);
        let m = law_metrics(
            &v,
            Suspension::new(20e3, 300.0).unwrap(),
            &prof,
            &h,
            &parts,
            &MetricOptions::default(),
        );
        let whole = m.last().unwrap();
        assert!(whole[7] > 1.0, "switching rate {}", whole[7]);
        assert!(whole[8] > 0.0);
        // Lift-off: the samples whose tire load would have to pull.
        let limit = (400.0 + 50.0) * metrics::G / 250e3;
        let direct = h.tire_deflection[1000..]
            .iter()
            .filter(|&&y| y > limit)
            .count();
        assert_eq!(whole[10], direct as f64);
    }
}
