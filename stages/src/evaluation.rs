//! One evaluation run of the thesis (ch. 4): the passive and the
//! semi-active car over the same road, RMS metrics per part of the course,
//! and the controller's behaviour.
//!
//! The rules that turn two simulated histories into the thesis' tables live
//! here, beside the simulator, so the engine only stores what they return:
//!
//! * **Parts** of a course: each segment (`segment_1`, `segment_2`, …) and
//!   the whole course (`whole`), as sample ranges `[start, end)`.
//! * **Metrics** per part ([`METRICS`]): RMS sprung acceleration
//!   (unweighted, as Tables 4-4..4-30 report it), RMS ISO 2631-1
//!   Wk-weighted sprung acceleration (the filter runs over the whole course
//!   from rest and is then cut into parts), RMS suspension and tire
//!   deflection, RMS unsprung acceleration. `RMS = sqrt(mean(x²))`.
//! * **Class state** of a segment: the controller state whose design the
//!   segment's ISO 8608 class calls for (A → 4, B → 3, C → 2, D and rougher
//!   → 1; reading notes §5).
//! * **Time to class state**: seconds from a segment's start until the
//!   controller first holds that state (`None` if it never does within the
//!   segment).
//! * **Switches**: changes of the controller state between consecutive
//!   samples.
//! * **Run lengths**: the state sequence as `(start, end, state)` runs.

use crate::closed_loop::{Sample, run_pair};
use crate::controller::{LookupSettings, LookupTable, Thresholds};
use crate::error::ModelError;
use crate::hardware::Hardware;
use crate::iso2631::WkFilter;
use crate::laws::{Law, LookupTableLaw, Passive};
use crate::plant::QuarterCarPlant;
use crate::road::{Profile, RoadClass};
use crate::sim::History;
use crate::vehicle::{Suspension, Vehicle};

/// Metrics reported per part and suspension, in this order, with units.
pub const METRICS: [(&str, &str); 5] = [
    ("sprung_accel_rms", "m/s²"),
    ("sprung_accel_weighted_rms", "m/s²"),
    ("suspension_deflection_rms", "m"),
    ("tire_deflection_rms", "m"),
    ("unsprung_accel_rms", "m/s²"),
];

/// A named sample range `[start, end)` of a course.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Part {
    /// `segment_<i>` (1-based) or `whole`.
    pub name: String,
    /// First sample.
    pub start: usize,
    /// One past the last sample.
    pub end: usize,
}

/// The parts of a profile: every segment, then the whole course.
pub fn parts(profile: &Profile) -> Vec<Part> {
    let starts = &profile.segment_starts;
    let nseg = starts.len().saturating_sub(1);
    let mut out: Vec<Part> = (0..nseg)
        .map(|i| Part {
            name: format!("segment_{}", i + 1),
            start: starts[i],
            end: starts[i + 1],
        })
        .collect();
    out.push(Part {
        name: "whole".into(),
        start: 0,
        end: profile.steps(),
    });
    out
}

/// The [`METRICS`] of `h` over each part, in the order of `parts`
/// ([`PartMetrics`] fed with the recorded samples).
pub fn part_metrics(h: &History, parts: &[Part]) -> Vec<[f64; 5]> {
    let mut m = PartMetrics::new(h.dt, parts);
    for n in 0..h.sprung_accel.len() {
        m.observe(
            n,
            h.sprung_accel[n],
            h.suspension_deflection[n],
            h.tire_deflection[n],
            h.unsprung_accel[n],
        );
    }
    m.finish()
}

/// [`part_metrics`] of two histories of one profile.
pub fn part_metrics_pair(
    a: &History,
    b: &History,
    parts: &[Part],
) -> (Vec<[f64; 5]>, Vec<[f64; 5]>) {
    (part_metrics(a, parts), part_metrics(b, parts))
}

/// The [`METRICS`] of one run per part, accumulated sample by sample as
/// the run goes (an observer of the loop; [`part_metrics`] feeds it a
/// recorded history): the `Wk` filter runs from rest over the whole run
/// (sample 0 first), and each part's five sums of squares add their
/// samples in sample order, so the result is the same bit for bit whether
/// it observes a run or reads its record (tested). `RMS = sqrt(Σx²/n)`
/// over the part's `n` samples (0 for an empty part).
#[derive(Debug, Clone)]
pub struct PartMetrics {
    wk: WkFilter,
    ranges: Vec<(usize, usize)>,
    sums: Vec<[f64; 5]>,
}

impl PartMetrics {
    /// A fresh accumulator for `parts` of a run at step `dt` \[s\].
    pub fn new(dt: f64, parts: &[Part]) -> Self {
        Self {
            wk: WkFilter::new(dt),
            ranges: parts.iter().map(|p| (p.start, p.end)).collect(),
            sums: vec![[0.0; 5]; parts.len()],
        }
    }

    /// Sample `n` (observed in order from 0): sprung acceleration
    /// \[m/s²\], suspension and tyre deflection \[m\], unsprung
    /// acceleration \[m/s²\].
    #[inline(always)]
    pub fn observe(&mut self, n: usize, sprung: f64, stroke: f64, tyre: f64, unsprung: f64) {
        let w = self.wk.step(sprung);
        let v = [sprung, w, stroke, tyre, unsprung];
        for (&(a, b), acc) in self.ranges.iter().zip(&mut self.sums) {
            if n >= a && n < b {
                for j in 0..5 {
                    acc[j] += v[j] * v[j];
                }
            }
        }
    }

    /// The RMS values per part, in the order of the parts.
    pub fn finish(self) -> Vec<[f64; 5]> {
        self.ranges
            .iter()
            .zip(self.sums)
            .map(|(&(a, b), acc)| {
                let n = (b - a) as f64;
                std::array::from_fn(|j| if b > a { (acc[j] / n).sqrt() } else { 0.0 })
            })
            .collect()
    }
}

/// The controller state (1 = D … 4 = A) whose design a road of roughness
/// `s0` \[m³\] calls for: its ISO 8608 class, with every class rougher than
/// D mapped to D's state.
pub fn class_state(s0: f64) -> u8 {
    match RoadClass::of(s0) {
        RoadClass::A => 4,
        RoadClass::B => 3,
        RoadClass::C => 2,
        _ => 1,
    }
}

/// Seconds from the start of `states` until it first equals `target`
/// (`states[k]` is the state during sample `k`, step `dt` \[s\]); `None` if
/// it never does.
pub fn time_to_state(states: &[u8], target: u8, dt: f64) -> Option<f64> {
    states
        .iter()
        .position(|&s| s == target)
        .map(|k| k as f64 * dt)
}

/// Number of changes between consecutive samples of `states`.
pub fn switches(states: &[u8]) -> usize {
    states.windows(2).filter(|w| w[0] != w[1]).count()
}

/// `states` as runs `(start, end, state)` with `end` exclusive, covering
/// every sample in order.
pub fn run_lengths(states: &[u8]) -> Vec<(usize, usize, u8)> {
    let mut out = vec![];
    let mut start = 0usize;
    for i in 1..=states.len() {
        if i == states.len() || states[i] != states[start] {
            out.push((start, i, states[start]));
            start = i;
        }
    }
    out
}

/// The thesis' controller as one value: Appendix C's lookup table over its
/// four designs (`designs[state-1]`), with an optional first-order lag on
/// the stiffness change \[s\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SemiActive {
    /// Timing and count rules.
    pub lookup: LookupSettings,
    /// Thresholds per state.
    pub thresholds: Thresholds,
    /// Designs of states 1..4 (D, C, B, A).
    pub designs: [Suspension; 4],
    /// Optional stiffness lag time constant \[s\].
    pub stiffness_lag_s: Option<f64>,
}

impl SemiActive {
    /// The controller as a law on the linear car, with its stiffness lag.
    pub fn law(&self) -> Result<LookupTableLaw, ModelError> {
        let lut = LookupTable::new(self.lookup, self.thresholds)?;
        Ok(LookupTableLaw::new(lut, self.designs).with_stiffness_lag(self.stiffness_lag_s))
    }

    /// Checks every setting the simulation will check, so a bad value is
    /// refused before any simulation runs (`dt` the simulation step \[s\]).
    pub fn validate(&self, dt: f64) -> Result<(), ModelError> {
        self.law()?.start(dt)?;
        Ok(())
    }
}

/// Both runs of one evaluation over one road.
#[derive(Debug, Clone)]
pub struct PairRun {
    /// The passive car.
    pub passive: History,
    /// The semi-active car.
    pub semi_active: History,
    /// State changes of the lookup table over the run.
    pub switches: usize,
}

/// Simulates the passive design and the semi-active car over `profile`,
/// on the linear car with ideal hardware, the law at every step (the
/// thesis' simulator). The histories' setting id is 0 for the passive car
/// and the controller state (design index + 1) for the semi-active one.
/// `progress(t)` receives the simulated time as a fraction of the course
/// in [0, 1].
pub fn simulate_pair(
    vehicle: &Vehicle,
    passive: Suspension,
    semi: &SemiActive,
    profile: &Profile,
    progress: &mut dyn FnMut(f64, &str),
) -> Result<PairRun, ModelError> {
    let n = profile.steps();
    let dt = profile.dt;
    let (mut hp, mut hs) = (History::with_capacity(dt, n), History::with_capacity(dt, n));
    let switches = pair(
        vehicle,
        passive,
        semi,
        profile,
        progress,
        |_, s| hp.push(&s.signals.outputs, 0, s.ks),
        |_, s| hs.push(&s.signals.outputs, s.applied.design() as u8 + 1, s.ks),
    )?;
    Ok(PairRun {
        passive: hp,
        semi_active: hs,
        switches,
    })
}

/// What an evaluation reports of its two runs, observed as they go
/// ([`simulate_pair_metrics`]).
#[derive(Debug, Clone)]
pub struct PairMetrics {
    /// The passive car's [`METRICS`] per part.
    pub passive: Vec<[f64; 5]>,
    /// The semi-active car's [`METRICS`] per part.
    pub semi_active: Vec<[f64; 5]>,
    /// The controller state (design index + 1) per sample.
    pub state: Vec<u8>,
    /// State changes of the lookup table over the run.
    pub switches: usize,
}

/// [`simulate_pair`] observed instead of recorded: the [`METRICS`] per
/// part of `parts` ([`PartMetrics`] on each car) and the semi-active car's
/// state per sample, without the histories (bit for bit
/// [`part_metrics_pair`] of [`simulate_pair`]'s histories, tested).
pub fn simulate_pair_metrics(
    vehicle: &Vehicle,
    passive: Suspension,
    semi: &SemiActive,
    profile: &Profile,
    parts: &[Part],
    progress: &mut dyn FnMut(f64, &str),
) -> Result<PairMetrics, ModelError> {
    let (mut mp, mut ms) = (
        PartMetrics::new(profile.dt, parts),
        PartMetrics::new(profile.dt, parts),
    );
    let mut state = Vec::with_capacity(profile.steps());
    let observe = |m: &mut PartMetrics, n: usize, s: &Sample| {
        let o = &s.signals.outputs;
        m.observe(
            n,
            o.sprung_accel,
            o.suspension_deflection,
            o.tire_deflection,
            o.unsprung_accel,
        )
    };
    let switches = pair(
        vehicle,
        passive,
        semi,
        profile,
        progress,
        |n, s| observe(&mut mp, n, s),
        |n, s| {
            observe(&mut ms, n, s);
            state.push(s.applied.design() as u8 + 1);
        },
    )?;
    Ok(PairMetrics {
        passive: mp.finish(),
        semi_active: ms.finish(),
        state,
        switches,
    })
}

/// The passive car and the lookup-table car in lock step over `profile`
/// (the thesis' pair, module doc); the sinks see each car's samples; the
/// table's switches are returned.
fn pair(
    vehicle: &Vehicle,
    passive: Suspension,
    semi: &SemiActive,
    profile: &Profile,
    progress: &mut dyn FnMut(f64, &str),
    sink_passive: impl FnMut(usize, &Sample),
    sink_semi: impl FnMut(usize, &Sample),
) -> Result<usize, ModelError> {
    let dt = profile.dt;
    let total = profile.steps() as f64 * dt;
    let mut passive_law = Passive::new(passive);
    let mut semi_law = semi.law()?;
    let mut passive_plant = QuarterCarPlant::new(*vehicle, &passive_law.designs(), dt)?;
    let mut semi_plant = QuarterCarPlant::new(*vehicle, &semi_law.designs(), dt)?;
    // Both cars in one loop (bit-identical to two runs; faster).
    run_pair(
        profile,
        &Hardware::IDEAL,
        (&mut passive_plant, &mut passive_law),
        (&mut semi_plant, &mut semi_law),
        sink_passive,
        sink_semi,
        &mut |t| progress(t / total, "passive and semi-active"),
    )?;
    Ok(semi_law.controller.switches())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closed_loop::passive_history;
    use crate::sim;

    #[test]
    fn class_states_follow_the_iso_classes() {
        // Class geometric means and a value past each bound.
        assert_eq!(class_state(4e-6), 4);
        assert_eq!(class_state(16e-6), 3);
        assert_eq!(class_state(64e-6), 2);
        assert_eq!(class_state(256e-6), 1);
        assert_eq!(class_state(4096e-6), 1);
        // Bounds at 8, 32, 128 (×1e-6): just below stays in the smoother class.
        assert_eq!(class_state(7.9e-6), 4);
        assert_eq!(class_state(8.1e-6), 3);
        assert_eq!(class_state(127e-6), 2);
        assert_eq!(class_state(129e-6), 1);
    }

    #[test]
    fn runs_switches_and_time_to_state() {
        let s = [3u8, 3, 3, 4, 4, 3, 1, 1];
        assert_eq!(
            run_lengths(&s),
            vec![(0, 3, 3), (3, 5, 4), (5, 6, 3), (6, 8, 1)]
        );
        assert_eq!(switches(&s), 3);
        assert_eq!(time_to_state(&s, 4, 0.01), Some(0.03));
        assert_eq!(time_to_state(&s, 2, 0.01), None);
        assert!(run_lengths(&[]).is_empty());
        assert_eq!(switches(&[2]), 0);
        // Runs cover every sample once.
        let total: usize = run_lengths(&s).iter().map(|r| r.1 - r.0).sum();
        assert_eq!(total, s.len());
    }

    #[test]
    fn parts_cover_segments_and_whole() {
        use crate::road::{Band, Course, Segment, synthesize};
        let course = Course {
            segments: vec![
                Segment::new(4e-6, 100.0, 1.0).unwrap(),
                Segment::new(256e-6, 100.0, 2.0).unwrap(),
            ],
        };
        let p = synthesize(&course, 1e-3, Band::THESIS, 1).unwrap();
        let ps = parts(&p);
        assert_eq!(ps.len(), 3);
        assert_eq!((ps[0].start, ps[0].end), (0, 1000));
        assert_eq!((ps[1].start, ps[1].end), (1000, 3000));
        assert_eq!(ps[2].name, "whole");
        assert_eq!((ps[2].start, ps[2].end), (0, 3000));
    }

    /// A road of two stretches `(s0 [m³], speed [km/h], duration [s])`
    /// at 1 kHz from `seed`, and the thesis car (504.5 kg).
    fn two_stretches(stretches: [(f64, f64, f64); 2], seed: u64) -> (Profile, Vehicle) {
        use crate::road::{Band, Course, Segment, synthesize};
        let course = Course {
            segments: stretches
                .iter()
                .map(|&(s0, v, d)| Segment::new(s0, v, d).unwrap())
                .collect(),
        };
        let p = synthesize(&course, 1e-3, Band::THESIS, seed).unwrap();
        (p, Vehicle::new(504.5, 45.45, 170e3).unwrap())
    }

    /// The whole-course RMS is the root of the sample-weighted mean of the
    /// segments' mean squares (to rounding): a consistency check of the
    /// part cuts on a real run.
    #[test]
    fn whole_is_the_weighted_mean_square_of_segments() {
        let (p, v) = two_stretches([(16e-6, 100.0, 3.0), (64e-6, 60.0, 2.0)], 4);
        let h = passive_history(&v, &p, Suspension::new(26400.0, 3000.0).unwrap()).unwrap();
        let ps = parts(&p);
        let m = part_metrics(&h, &ps);
        // Bit-identical to one `sim::rms` per slice.
        let wk = WkFilter::apply(h.dt, &h.sprung_accel);
        for (k, part) in ps.iter().enumerate() {
            let r = |x: &[f64]| sim::rms(&x[part.start..part.end]);
            let want = [
                r(&h.sprung_accel),
                r(&wk),
                r(&h.suspension_deflection),
                r(&h.tire_deflection),
                r(&h.unsprung_accel),
            ];
            #[allow(clippy::needless_range_loop)]
            for j in 0..5 {
                assert_eq!(m[k][j].to_bits(), want[j].to_bits(), "part {k} metric {j}");
            }
        }
        #[allow(clippy::needless_range_loop)]
        for j in 0..5 {
            let ms = (m[0][j].powi(2) * 3000.0 + m[1][j].powi(2) * 2000.0) / 5000.0;
            assert!((ms.sqrt() / m[2][j] - 1.0).abs() < 1e-12, "metric {j}");
        }
    }

    /// Observing the pair as it runs gives, bit for bit, the metrics of
    /// its recorded histories, the same states and the same switches (the
    /// thesis' evaluation, on a two-segment course that makes the table
    /// switch).
    #[test]
    fn observed_pair_is_the_recorded_pair() {
        use crate::laws::testkit::{switching_designs, switching_thresholds};
        let (p, v) = two_stretches([(256e-6, 100.0, 25.0), (16e-6, 100.0, 25.0)], 3);
        let semi = SemiActive {
            lookup: LookupSettings::default(),
            thresholds: switching_thresholds(),
            designs: switching_designs(),
            stiffness_lag_s: None,
        };
        let passive = Suspension::new(26400.0, 3000.0).unwrap();
        let ps = parts(&p);
        let run = simulate_pair(&v, passive, &semi, &p, &mut |_, _| {}).unwrap();
        let seen = simulate_pair_metrics(&v, passive, &semi, &p, &ps, &mut |_, _| {}).unwrap();
        let (mp, ms) = part_metrics_pair(&run.passive, &run.semi_active, &ps);
        let bits = |m: &[[f64; 5]]| m.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&seen.passive), bits(&mp));
        assert_eq!(bits(&seen.semi_active), bits(&ms));
        assert_eq!(seen.state, run.semi_active.state);
        assert_eq!(seen.switches, run.switches);
        assert!(seen.switches > 0, "the table never switched");
    }
}
