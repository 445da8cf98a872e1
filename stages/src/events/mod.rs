//! Discrete road events — bumps, potholes, steps, ramps, swept sines and
//! measured profiles — and the composition of courses that mix them freely
//! with random segments.
//!
//! **Parts.** A course is an ordered list of [`Part`]s: random segments
//! ([`RandomSegment`], thesis or ISO 8608 spectrum, see [`crate::iso8608`])
//! and event segments ([`EventSegment`]: a [`Shape`] driven at a constant
//! speed, with a flat lead-in and run-out in seconds). The shapes and their
//! formulas are in [`shapes`], measured profiles in [`measured`].
//!
//! **Sample counts.** A random segment keeps `max(1, round(duration/dt))`
//! samples, as in [`crate::road::synthesize`]. An event segment gets
//! `max(1, ceil(duration/dt))` samples, `duration = lead_in + L/V + run_out`,
//! so its shape always completes inside its own samples.
//!
//! **Composition** ([`compose`]). The random parts are synthesized over the
//! whole course as in [`crate::iso8608::synthesize`]: one harmonic grid
//! `Δf = 1/(N dt)` over all `N` samples, one set of phases; event segments
//! carry zero amplitudes, so across an event the random profile stays at the
//! constant level it had at the join (the renderer's continuity offsets).
//! Events are then **added on top of that level**, and each event's end
//! level (a step's height, a ramp's rise, a chirp's last value, a measured
//! profile's last elevation relative to its first) is carried on to every
//! later sample:
//!
//! ```text
//! r[n] = r_random[n] + Σ_{events j before n's segment} r_j(L_j) + r_i(s_n)   (n in event i)
//! s_n = V_i ((n − a_i) dt − lead_in_i)
//! ```
//!
//! Every shape starts at 0 and ends at its end level, so the course is
//! continuous at every join. The random parts depend on `N`: adding an event
//! changes the harmonic grid, so the random stretches of a mixed course are
//! not those of the same random segments driven alone (they are with the
//! same statistics). A course of random parts only is bit-identical to
//! [`crate::road::synthesize`] (thesis form, one band; tested).
//!
//! **Stationary start.** The simulator starts from the stationary response
//! to the *first* segment's harmonics plus its offset
//! ([`crate::sim::stationary_state`]). For a random-first course that is the
//! start of today's courses. For an event-first course the first segment's
//! amplitudes are zero, so the start state is the car at rest in static
//! equilibrium on level road at the first sample's elevation (0): exact for
//! events that start level, with zero slope — give them a lead-in. A chirp
//! without taper or a ramp at `t = 0` starts with a slope, and the response
//! begins with the transient of that kink.
//!
//! **Per-part spans.** [`ComposedCourse::spans`] gives each part's samples
//! and, for events, the samples where the shape is active (from the first
//! with `s > 0` to the first with `s >= L`), for event metrics such as the
//! settling time in [`crate::shock`].

pub mod envelope;
pub mod measured;
pub mod shapes;

use crate::error::{ModelError, non_negative, positive};
use crate::iso8608::{RandomSegment, RoadSpectrum, course_harmonics};
use crate::road::{self, Profile};
pub use measured::{MeasuredProfile, MeasuredShape, Track};
pub use shapes::{Bump, Chirp, Edge, Flat, Pothole, Ramp, Shape, Step, Sweep};

/// An event shape driven at a constant speed, after a flat lead-in and
/// followed by a flat run-out (at the shape's end level).
#[derive(Debug, Clone, PartialEq)]
pub struct EventSegment {
    shape: Shape,
    speed: f64,
    lead_in: f64,
    run_out: f64,
}

impl EventSegment {
    /// `speed_kmh` \[km/h\] > 0; `lead_in_s`, `run_out_s` \[s\] >= 0.
    pub fn new(
        shape: Shape,
        speed_kmh: f64,
        lead_in_s: f64,
        run_out_s: f64,
    ) -> Result<Self, ModelError> {
        positive("speed", "speed_kmh", speed_kmh, "km/h")?;
        Ok(Self {
            shape,
            speed: road::kmh_to_mps(speed_kmh),
            lead_in: non_negative("event lead-in", "lead_in_s", lead_in_s, "s")?,
            run_out: non_negative("event run-out", "run_out_s", run_out_s, "s")?,
        })
    }
    /// The shape.
    pub fn shape(&self) -> &Shape {
        &self.shape
    }
    /// The shape, moved out (a measured one is not copied).
    pub fn into_shape(self) -> Shape {
        self.shape
    }
    /// Speed \[m/s\].
    pub fn speed(&self) -> f64 {
        self.speed
    }
    /// Lead-in \[s\].
    pub fn lead_in(&self) -> f64 {
        self.lead_in
    }
    /// Run-out \[s\].
    pub fn run_out(&self) -> f64 {
        self.run_out
    }
    /// `lead_in + L/V + run_out` \[s\].
    pub fn duration(&self) -> f64 {
        self.lead_in + self.shape.length(self.speed) / self.speed + self.run_out
    }
    /// `max(1, ceil(duration/dt))` samples (module doc); the `1e-9` keeps a
    /// duration that is a whole number of steps up to rounding from taking
    /// one more.
    pub fn samples(&self, dt: f64) -> usize {
        (self.duration() / dt - 1e-9).ceil().max(1.0) as usize
    }

    /// Checks what depends on `dt`: a chirp must stay below the Nyquist
    /// frequency `1/(2 dt)`.
    fn check(&self, dt: f64) -> Result<(), ModelError> {
        if let Shape::Chirp(c) = &self.shape {
            let nyquist = 0.5 / dt;
            if c.max_frequency() >= nyquist {
                return Err(ModelError {
                    quantity: "chirp frequency",
                    symbol: "f_end_hz",
                    value: c.max_frequency(),
                    unit: "Hz",
                    allowed: format!("below the Nyquist frequency 1/(2 dt) = {nyquist} Hz"),
                });
            }
        }
        Ok(())
    }

    /// The shape's elevation at the `count` samples `τ_k = k dt` from the
    /// segment start, its end level, and the active samples `(first, end)`
    /// relative to the segment start (module doc).
    fn render(&self, count: usize, dt: f64) -> (Vec<f64>, f64, (usize, usize)) {
        let v = self.speed;
        let len = self.shape.length(v);
        let s = |k: usize| v * (k as f64 * dt - self.lead_in);
        // first sample with s > 0 and first with s >= L (s grows with k)
        let first = (0..count).find(|&k| s(k) > 0.0).unwrap_or(count);
        let end = (first..count).find(|&k| s(k) >= len).unwrap_or(count);
        let mut out = vec![0.0; count];
        let fill = |out: &mut [f64], f: &dyn Fn(f64) -> f64| -> f64 {
            for (k, o) in out.iter_mut().enumerate().take(end).skip(first) {
                *o = f(s(k));
            }
            f(len)
        };
        let end_level = match &self.shape {
            Shape::Flat(_) => 0.0,
            Shape::Bump(b) => fill(&mut out, &|x| b.elevation(x)),
            Shape::Pothole(p) => fill(&mut out, &|x| p.elevation(x)),
            Shape::Step(st) => fill(&mut out, &|x| st.elevation(x)),
            Shape::Ramp(r) => fill(&mut out, &|x| r.elevation(x)),
            Shape::Chirp(c) => {
                let t0 = first as f64 * dt - self.lead_in;
                out[first..end].copy_from_slice(&c.samples(t0, dt, end - first));
                c.elevation_at_time(c.duration())
            }
            Shape::Measured(m) => {
                let inside: Vec<f64> = (first..end).map(s).collect();
                let (vals, end_level) = m.sample(v * dt, &inside);
                out[first..end].copy_from_slice(&vals);
                end_level
            }
        };
        out[end..].iter_mut().for_each(|e| *e = end_level);
        (out, end_level, (first, end))
    }
}

/// One part of a course.
#[derive(Debug, Clone, PartialEq)]
pub enum Part {
    /// Stationary random road.
    Random(RandomSegment),
    /// A discrete event.
    Event(EventSegment),
}

impl Part {
    /// Number of samples at step `dt` (module doc).
    pub fn samples(&self, dt: f64) -> usize {
        match self {
            Part::Random(r) => r.samples(dt),
            Part::Event(e) => e.samples(dt),
        }
    }
}

/// Where an event shape is active, in course samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EventSpan {
    /// The shape's name ([`Shape::name`]).
    pub name: &'static str,
    /// First sample with `s > 0`.
    pub first: usize,
    /// First sample with `s >= L` (the shape is complete; the segment's end
    /// if it never is).
    pub end: usize,
}

/// The samples of one part.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Span {
    /// First sample.
    pub start: usize,
    /// One past the last sample.
    pub end: usize,
    /// For an event part, where its shape is active.
    pub event: Option<EventSpan>,
}

/// A composed course: the profile the simulator drives and the parts'
/// spans.
#[derive(Debug, Clone)]
pub struct ComposedCourse {
    /// Elevation, segment starts (one per part) and the random harmonics
    /// (zero amplitudes for events; each part's offset is the level at its
    /// start, so [`road::direct_sum`] reproduces the random parts).
    pub profile: Profile,
    /// One span per part.
    pub spans: Vec<Span>,
}

/// Composes `parts` at step `dt` \[s\], random phases from `seed` (module
/// doc for the method and the continuity rule).
pub fn compose(parts: &[Part], dt: f64, seed: u64) -> Result<ComposedCourse, ModelError> {
    positive("time step", "dt", dt, "s")?;
    if parts.is_empty() {
        return Err(ModelError {
            quantity: "number of course parts",
            symbol: "parts",
            value: 0.0,
            unit: "",
            allowed: "at least 1".into(),
        });
    }
    let mut starts = Vec::with_capacity(parts.len() + 1);
    let mut n = 0usize;
    for p in parts {
        if let Part::Event(e) = p {
            e.check(dt)?;
        }
        starts.push(n);
        n += p.samples(dt);
    }
    starts.push(n);
    let spectra: Vec<Option<(RoadSpectrum, f64)>> = parts
        .iter()
        .map(|p| match p {
            Part::Random(r) => Some((r.spectrum, r.speed)),
            Part::Event(_) => None,
        })
        .collect();
    let h = course_harmonics(&spectra, n, dt, seed);
    let profile = if spectra.iter().any(Option::is_some) {
        road::render(h, dt, starts.clone())
    } else {
        Profile {
            dt,
            elevation: vec![0.0; n + 1],
            segment_starts: starts.clone(),
            harmonics: h,
        }
    };
    let events: Vec<Option<&EventSegment>> = parts
        .iter()
        .map(|p| match p {
            Part::Random(_) => None,
            Part::Event(e) => Some(e),
        })
        .collect();
    add_events(profile, &events)
}

/// Lays the events on a rendered random profile: `events[i]` is `None`
/// for a random part (its samples keep their elevation, raised by the
/// level the events before it carried on) and the event of an event part,
/// whose samples (zero in `random`) get the shape on top of that level
/// (module doc, "Composition"). `random` is the rendering of the course's
/// harmonics ([`road::render`]), with one segment per part whose sample
/// counts are those of [`Part::samples`] (checked: an error names
/// `segment_starts` otherwise). [`compose`] is this on the profile it
/// renders, so a caller that stores the harmonics and renders them again
/// gets the same course bit for bit.
pub fn add_events(
    random: Profile,
    events: &[Option<&EventSegment>],
) -> Result<ComposedCourse, ModelError> {
    let mut profile = random;
    let dt = profile.dt;
    let starts = profile.segment_starts.clone();
    let bad = |i: usize| ModelError {
        quantity: "samples of a course part",
        symbol: "segment_starts",
        value: i as f64,
        unit: "",
        allowed: "one segment per part, an event part as long as its samples at dt".into(),
    };
    if starts.len() != events.len() + 1 || profile.elevation.len() != starts[events.len()] + 1 {
        return Err(bad(events.len()));
    }
    for (i, e) in events.iter().enumerate() {
        if let Some(e) = e {
            e.check(dt)?;
            if starts[i + 1] - starts[i] != e.samples(dt) {
                return Err(bad(i));
            }
        }
    }
    let mut level = 0.0;
    let mut spans = Vec::with_capacity(events.len());
    for (i, p) in events.iter().enumerate() {
        let (a, b) = (starts[i], starts[i + 1]);
        // The last part also writes the closing sample N.
        let stop = if i + 1 == events.len() { b + 1 } else { b };
        profile.harmonics.offsets[i] += level;
        match p {
            None => {
                profile.elevation[a..stop]
                    .iter_mut()
                    .for_each(|e| *e += level);
                spans.push(Span {
                    start: a,
                    end: b,
                    event: None,
                });
            }
            Some(ev) => {
                let (values, end_level, (first, end)) = ev.render(stop - a, dt);
                for (e, v) in profile.elevation[a..stop].iter_mut().zip(&values) {
                    *e += level + v;
                }
                level += end_level;
                spans.push(Span {
                    start: a,
                    end: b,
                    event: Some(EventSpan {
                        name: ev.shape.name(),
                        first: a + first.min(b - a),
                        end: a + end.min(b - a),
                    }),
                });
            }
        }
    }
    Ok(ComposedCourse { profile, spans })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closed_loop::passive_history;
    use crate::freq::frf;
    use crate::iso8608::{ISO_BAND, IsoSpectrum, ThesisSpectrum};
    use crate::road::{Band, Course, Segment, direct_sum};
    use crate::sim::{History, stationary_state};
    use crate::vehicle::{QuarterCar, Suspension, Vehicle};
    use measured::{MeasuredLike, measured_like_csv};

    fn car() -> (Vehicle, Suspension) {
        (
            Vehicle::new(504.5, 45.45, 170e3).unwrap(),
            Suspension::new(26400.0, 3000.0).unwrap(),
        )
    }

    fn thesis(s0: f64, kmh: f64, secs: f64) -> Part {
        let sp = RoadSpectrum::Thesis(ThesisSpectrum::new(s0, Band::THESIS).unwrap());
        Part::Random(RandomSegment::new(sp, kmh, secs).unwrap())
    }

    fn event(shape: Shape, kmh: f64, lead: f64, out: f64) -> Part {
        Part::Event(EventSegment::new(shape, kmh, lead, out).unwrap())
    }

    fn fnv(x: &[f64]) -> u64 {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for v in x {
            for b in v.to_bits().to_le_bytes() {
                h ^= b as u64;
                h = h.wrapping_mul(0x0100_0000_01b3);
            }
        }
        h
    }

    /// Pins today's random synthesis: FNV-1a over the elevation bits of two
    /// courses, computed with `road::synthesize` before the event and ISO
    /// modules existed. The pipeline's cached results depend on these bits;
    /// a change here means every cached road is stale.
    #[test]
    fn road_synthesis_is_unchanged() {
        let c1 = Course {
            segments: vec![
                Segment::new(4e-6, 100.0, 30.0).unwrap(),
                Segment::new(256e-6, 100.0, 30.0).unwrap(),
            ],
        };
        let c2 = Course {
            segments: vec![
                Segment::new(45e-6, 100.0, 20.0).unwrap(),
                Segment::new(45e-6, 60.0, 20.0).unwrap(),
                Segment::new(140e-6, 80.0, 7.3).unwrap(),
            ],
        };
        let p1 = road::synthesize(&c1, 1e-3, Band::THESIS, 1).unwrap();
        let p2 = road::synthesize(&c2, 1e-3, Band::THESIS, 7).unwrap();
        assert_eq!(p1.elevation.len(), 60_001);
        assert_eq!(p2.elevation.len(), 47_301);
        assert_eq!(fnv(&p1.elevation), 0xb131_9c3d_b6ed_1890);
        assert_eq!(fnv(&p2.elevation), 0xd4bd_19eb_c2fd_a66f);
        // The composer on the same random parts gives the same bits.
        let parts: Vec<Part> = c2
            .segments
            .iter()
            .map(|s| Part::Random(RandomSegment::from_thesis(s, Band::THESIS)))
            .collect();
        let c = compose(&parts, 1e-3, 7).unwrap();
        assert_eq!(fnv(&c.profile.elevation), 0xd4bd_19eb_c2fd_a66f);
        assert_eq!(c.profile.segment_starts, p2.segment_starts);
    }

    /// A mixed course (random, kerb step, random, bump, ISO random) is
    /// continuous at every join (no jump larger than the largest step inside
    /// the parts), carries the step's height on (to rounding), and its random
    /// parts still equal the direct sum of their harmonics with the
    /// carried level in their offsets (1e-9 × RMS).
    #[test]
    fn mixed_course_is_continuous_and_carries_levels() {
        let iso = RoadSpectrum::Iso(IsoSpectrum::new(256e-6, 2.0, ISO_BAND.0, ISO_BAND.1).unwrap());
        let parts = [
            thesis(64e-6, 100.0, 2.0),
            event(Shape::Step(Step::new(0.1, 0.3).unwrap()), 30.0, 0.2, 0.5),
            thesis(64e-6, 100.0, 2.0),
            event(Shape::Bump(Bump::new(0.07, 3.0).unwrap()), 30.0, 0.1, 0.4),
            Part::Random(RandomSegment::new(iso, 72.0, 2.0).unwrap()),
        ];
        let c = compose(&parts, 1e-3, 3).unwrap();
        let r = &c.profile.elevation;
        let steps: Vec<f64> = r.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
        let starts = &c.profile.segment_starts;
        let inner = (0..steps.len())
            .filter(|n| !starts[1..starts.len() - 1].contains(&(n + 1)))
            .map(|n| steps[n])
            .fold(0.0, f64::max);
        for &j in &starts[1..starts.len() - 1] {
            assert!(
                steps[j - 1] <= inner,
                "jump {} at {j}, inner {inner}",
                steps[j - 1]
            );
        }
        let step = c.spans[1];
        let ev = step.event.unwrap();
        assert_eq!(ev.name, "step");
        for n in ev.end..step.end {
            assert!((r[n] - r[step.start] - 0.1).abs() < 1e-15);
        }
        let rms = (r.iter().map(|v| v * v).sum::<f64>() / r.len() as f64).sqrt();
        for seg in [0, 2, 4] {
            for (n, rn) in r.iter().enumerate().take(starts[seg + 1]).skip(starts[seg]) {
                let d = direct_sum(&c.profile.harmonics, seg, n);
                assert!((d - rn).abs() <= 1e-9 * rms, "seg {seg} n {n}");
            }
        }
    }

    /// `add_events` on the course's harmonics rendered again (offsets
    /// cleared, as a reader of stored harmonics has them) gives the
    /// composed course bit for bit, and refuses parts whose sample counts
    /// do not match the profile's segments.
    #[test]
    fn add_events_on_rerendered_harmonics_is_compose() {
        let step = Shape::Step(Step::new(0.1, 0.3).unwrap());
        let bump = Shape::Bump(Bump::new(0.07, 3.0).unwrap());
        let parts = [
            thesis(64e-6, 100.0, 2.0),
            event(step, 30.0, 0.2, 0.5),
            thesis(16e-6, 60.0, 1.5),
            event(bump, 30.0, 0.1, 0.4),
        ];
        let c = compose(&parts, 1e-3, 5).unwrap();
        let mut h = c.profile.harmonics.clone();
        h.offsets.iter_mut().for_each(|o| *o = 0.0);
        let random = road::render(h, 1e-3, c.profile.segment_starts.clone());
        let events: Vec<Option<&EventSegment>> = parts
            .iter()
            .map(|p| match p {
                Part::Event(e) => Some(e),
                Part::Random(_) => None,
            })
            .collect();
        let again = add_events(random.clone(), &events).unwrap();
        assert_eq!(fnv(&again.profile.elevation), fnv(&c.profile.elevation));
        assert_eq!(again.profile.harmonics.offsets, c.profile.harmonics.offsets);
        assert_eq!(again.spans, c.spans);
        let wrong = [events[0], events[3], events[2], events[1]];
        assert_eq!(
            add_events(random, &wrong).unwrap_err().symbol,
            "segment_starts"
        );
    }

    /// Event-first course: the start state is rest (all zero), so every
    /// output is exactly zero over the flat lead-in.
    #[test]
    fn event_first_course_starts_at_rest() {
        let (v, s) = car();
        let c = compose(
            &[event(
                Shape::Bump(Bump::new(0.05, 1.0).unwrap()),
                30.0,
                0.5,
                1.0,
            )],
            1e-3,
            0,
        )
        .unwrap();
        assert_eq!(
            stationary_state(&QuarterCar::new(v, s), &c.profile),
            Some([0.0; 4])
        );
        let h = passive_history(&v, &c.profile, s).unwrap();
        let first = c.spans[0].event.unwrap().first;
        assert_eq!(first, 501);
        assert!(h.sprung_accel[..first].iter().all(|a| *a == 0.0));
        assert!(h.tire_deflection[..first].iter().all(|a| *a == 0.0));
        assert!(h.sprung_accel[first + 10].abs() > 0.0);
    }

    /// The chirp response per one-third-octave band (0.63–16 Hz centres)
    /// against the transfer function: a slow exponential sweep (0.5–20 Hz,
    /// 300 s, 1 cm) drives the passive car; in each band the time-domain RMS
    /// of the sprung acceleration, suspension deflection and tyre deflection
    /// over the samples whose instantaneous frequency lies in the band is
    /// compared with the quasi-stationary value
    /// `sqrt(mean_n A² |H(f(t_n))|² / 2)` from `freq::frf`. Within 3 %.
    #[test]
    fn chirp_band_rms_matches_transfer_function() {
        let (v, s) = car();
        let car = QuarterCar::new(v, s);
        let chirp = Chirp::new(0.01, 0.5, 20.0, 300.0, Sweep::Exponential, 2.0).unwrap();
        let dt = 1e-3;
        let c = compose(&[event(Shape::Chirp(chirp), 50.0, 0.0, 1.0)], dt, 0).unwrap();
        let h = passive_history(&v, &c.profile, s).unwrap();
        let mut worst = 0.0f64;
        for k in -2..=12 {
            let fc = 10f64.powf(k as f64 / 10.0);
            let (lo, hi) = (fc * 10f64.powf(-0.05), fc * 10f64.powf(0.05));
            let a = (chirp.time_at(lo).unwrap() / dt).ceil() as usize;
            let b = (chirp.time_at(hi).unwrap() / dt).floor() as usize;
            let band_rms =
                |x: &[f64]| (x[a..b].iter().map(|v| v * v).sum::<f64>() / (b - a) as f64).sqrt();
            let mut fd = [0.0; 3];
            for n in a..b {
                let f = chirp.frequency(n as f64 * dt);
                let g = frf(&car, f);
                let amp2 = 0.5 * chirp.amplitude().powi(2);
                fd[0] += amp2 * g.accel_s.norm_sqr();
                fd[1] += amp2 * g.z.norm_sqr();
                fd[2] += amp2 * g.y.norm_sqr();
            }
            let td = [
                band_rms(&h.sprung_accel),
                band_rms(&h.suspension_deflection),
                band_rms(&h.tire_deflection),
            ];
            for i in 0..3 {
                let fdi = (fd[i] / (b - a) as f64).sqrt();
                let err = (td[i] / fdi - 1.0).abs();
                worst = worst.max(err);
                assert!(
                    err < 0.03,
                    "fc {fc:.2} Hz, output {i}: td {} fd {fdi}",
                    td[i]
                );
            }
        }
        assert!(worst < 0.03, "worst {worst}");
    }

    /// A long, low bump (8 cm × 3 m) at 1 km/h: quasi-static, the body
    /// follows the profile — `|x_s − r| = |z + y| <= 1 %` of the height at
    /// every sample.
    #[test]
    fn slow_bump_is_quasi_static() {
        let (v, s) = car();
        let c = compose(
            &[event(
                Shape::Bump(Bump::new(0.08, 3.0).unwrap()),
                1.0,
                1.0,
                2.0,
            )],
            1e-3,
            0,
        )
        .unwrap();
        let h = passive_history(&v, &c.profile, s).unwrap();
        let worst = h
            .suspension_deflection
            .iter()
            .zip(&h.tire_deflection)
            .map(|(z, y)| (z + y).abs())
            .fold(0.0, f64::max);
        assert!(worst <= 0.01 * 0.08, "max |xs - r| = {worst:e} m");
        // and it does rise with the bump: x_s peaks near the crest
        let crest = (0..h.tire_deflection.len())
            .map(|n| c.profile.elevation[n] + h.suspension_deflection[n] + h.tire_deflection[n])
            .fold(0.0, f64::max);
        assert!((crest / 0.08 - 1.0).abs() < 0.01, "{crest}");
    }

    /// Superposition: with a fixed design the response to two bumps equals
    /// the sum of the responses to each (the other replaced by flat road of
    /// the same length), every output, 1e-9 of its peak.
    #[test]
    fn two_bumps_superpose() {
        let (v, s) = car();
        let b1 = Bump::new(0.06, 0.8).unwrap();
        let b2 = Bump::new(0.04, 2.0).unwrap();
        let e1 = |b: Shape| event(b, 30.0, 0.5, 1.0);
        let e2 = |b: Shape| event(b, 30.0, 0.3, 3.0);
        let flat = |len: f64| Shape::Flat(Flat::new(len).unwrap());
        let run = |parts: &[Part]| -> History {
            let c = compose(parts, 1e-3, 0).unwrap();
            passive_history(&v, &c.profile, s).unwrap()
        };
        let both = run(&[e1(Shape::Bump(b1)), e2(Shape::Bump(b2))]);
        let one = run(&[e1(Shape::Bump(b1)), e2(flat(2.0))]);
        let two = run(&[e1(flat(0.8)), e2(Shape::Bump(b2))]);
        let sig = |h: &History| {
            [
                h.sprung_accel.clone(),
                h.unsprung_accel.clone(),
                h.suspension_deflection.clone(),
                h.tire_deflection.clone(),
            ]
        };
        let (sb, s1, s2) = (sig(&both), sig(&one), sig(&two));
        for i in 0..4 {
            assert_eq!(sb[i].len(), s1[i].len());
            let peak = sb[i].iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let worst = (0..sb[i].len())
                .map(|n| (sb[i][n] - s1[i][n] - s2[i][n]).abs())
                .fold(0.0, f64::max);
            assert!(
                worst <= 1e-9 * peak,
                "output {i}: {worst:e} vs peak {peak:e}"
            );
        }
    }

    /// A measured segment in a course, compared sample by sample with the
    /// sine it samples (differences to an interior reference sample, since
    /// the shape's zero is the filtered level at the file's first point,
    /// where the held end value biases the filter): coarse points (0.1 m at
    /// 10 mm output spacing, no filter) within twice the linear-interpolation
    /// bound h²/8·|z''| = 2e-5 m (both samples of a difference carry it);
    /// fine points (1 mm at 40 mm output spacing, the
    /// anti-alias filter on, the sine deep in its pass band) within 0.1 % of
    /// the amplitude, 1e-5 m.
    #[test]
    fn measured_segment_follows_its_profile() {
        let wave = 5.0; // m
        let amp = 0.01;
        let zf = |x: f64| amp * (std::f64::consts::TAU * x / wave).sin();
        for (h, kmh, dt, tol) in [(0.1f64, 36.0, 1e-3, 4e-5), (1e-3, 72.0, 2e-3, 1e-5)] {
            let x: Vec<f64> = (0..=(20.0 / h).round() as usize)
                .map(|i| i as f64 * h)
                .collect();
            let z: Vec<f64> = x.iter().map(|&xi| zf(xi)).collect();
            let p = MeasuredProfile::new(x, z, None).unwrap();
            let shape = Shape::Measured(MeasuredShape::new(p, Track::Left).unwrap());
            let c = compose(&[event(shape, kmh, 0.05, 0.1)], dt, 0).unwrap();
            let ev = c.spans[0].event.unwrap();
            let speed = kmh / 3.6;
            let s = |n: usize| speed * (n as f64 * dt - 0.05);
            // Away from the ends (the filter reaches 0.64 m, 16 output
            // samples, into the held end values).
            let margin = 40;
            let r0 = ev.first + margin;
            let e = &c.profile.elevation;
            let mut worst = 0.0f64;
            for n in r0..ev.end - margin {
                let d = (e[n] - e[r0]) - (zf(s(n)) - zf(s(r0)));
                worst = worst.max(d.abs());
            }
            assert!(worst < tol, "h {h}: {worst:e}");
        }
    }

    /// A generated measured-like file, parsed and driven: no warnings, the
    /// course starts at rest and the response is finite and non-trivial.
    #[test]
    fn generated_measured_course_runs() {
        let (v, s) = car();
        let sp = IsoSpectrum::new(256e-6, 2.0, ISO_BAND.0, ISO_BAND.1).unwrap();
        let text = measured_like_csv(&MeasuredLike::new(100.0, 0.05, 0.2, sp, false, 9).unwrap());
        let p = MeasuredProfile::parse_csv(&text).unwrap();
        assert!(p.warnings().is_empty());
        let shape = Shape::Measured(MeasuredShape::new(p, Track::Left).unwrap());
        let c = compose(&[event(shape, 50.0, 0.2, 1.0)], 1e-3, 0).unwrap();
        let h = passive_history(&v, &c.profile, s).unwrap();
        let rms = crate::sim::rms(&h.sprung_accel);
        assert!(rms.is_finite() && rms > 0.05, "{rms}");
    }

    #[test]
    fn rejects_bad_events() {
        let bump = || Shape::Bump(Bump::new(0.05, 1.0).unwrap());
        assert_eq!(
            EventSegment::new(bump(), 0.0, 0.0, 0.0).unwrap_err().symbol,
            "speed_kmh"
        );
        assert_eq!(
            EventSegment::new(bump(), 30.0, -1.0, 0.0)
                .unwrap_err()
                .symbol,
            "lead_in_s"
        );
        assert_eq!(
            EventSegment::new(bump(), 30.0, 0.0, f64::NAN)
                .unwrap_err()
                .symbol,
            "run_out_s"
        );
        let fast = Chirp::new(0.01, 1.0, 300.0, 10.0, Sweep::Linear, 0.0).unwrap();
        let e = compose(&[event(Shape::Chirp(fast), 50.0, 0.0, 0.0)], 2e-3, 0).unwrap_err();
        assert_eq!(e.symbol, "f_end_hz");
        assert!(e.to_string().contains("250 Hz"), "{e}");
        assert_eq!(compose(&[], 1e-3, 0).unwrap_err().symbol, "parts");
        assert_eq!(
            compose(&[event(bump(), 30.0, 0.0, 0.0)], 0.0, 0)
                .unwrap_err()
                .symbol,
            "dt"
        );
    }
}
