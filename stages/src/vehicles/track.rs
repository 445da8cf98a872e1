//! Wheel-path inputs of the larger models: the rear axle's delayed copy of
//! the front track, and a second (right) track of the same road with a
//! stated coherence to the first.
//!
//! **Track.** The road elevation under one wheel on the simulation's time
//! grid (`N + 1` samples, as [`crate::road::Profile`]) together with the
//! spectral description of its initial stretch ([`Spectrum`]), from which
//! the simulators compute the exact stationary start.
//!
//! **Wheelbase delay in distance.** The car covers `s(t) = ∫ v dt`; with the
//! speed `v_i` of segment `i` held over each sample step,
//! `s_{n+1} = s_n + v(n) dt`. The rear wheel sees the front's profile at
//! distance `s − L`: its sample `n` is the front track at `s_n − L`,
//! linearly interpolated between the two front samples around it (the
//! first-order hold the simulators assume). Before the start (`s_n < L`)
//! the car is taken to have driven the first segment at its speed `v_0`, so
//! the rear sample is the first segment's harmonic sum at time
//! `(s_n − L)/v_0 < 0`, evaluated exactly. At constant speed this is the
//! delay `τ = L/v` of the frequency domain's `e^{−jωτ}`; when the speed
//! changes it stays defined (a delay in time would not be: the front and
//! rear see the same ground). The rear's initial spectrum is the front's
//! with every harmonic delayed by `τ_0 = L/v_0`.
//!
//! **Two tracks.** The left track is the single-track profile of
//! [`crate::road::synthesize`] (the same seed gives the same bits). The
//! right track shares its harmonics through a coherence `γ(n) ∈ [0, 1]`
//! at spatial frequency `n = f/v` \[cycles/m\]: harmonic `k` of segment `i`
//! with amplitude `A_ik`, left phase `θ_k` and an independent phase `φ_k`
//! (uniform, from stream 1 of the same ChaCha8 seed; the left track uses
//! stream 0) is
//!
//! ```text
//! right_ik = A_ik [ γ_ik sin(ω_k t + θ_k) + sqrt(1 − γ_ik²) sin(ω_k t + φ_k) ]
//! ```
//!
//! so both tracks have the ISO 8608 spectrum `G(f)` and their cross
//! spectrum is `G_LR(f) = γ G(f)` (real: the road is statistically the
//! same seen from either side). `γ` here is the *coherence function* in
//! the sense of the normalised cross spectrum; measurements usually report
//! its square. Splitting a track into a part shared by both paths and an
//! independent part is the method of Liu, Wang, Shan & He (2015),
//! "Construction of road roughness in left and right wheel paths based on
//! PSD and coherence function", *Mech. Syst. Signal Process.*,
//! doi:10.1016/j.ymssp.2015.01.034; here the left track stays exactly the
//! single-track profile.
//! Each part is rendered by [`crate::road::render`] (so each is continuous
//! across segment joins, and so is their sum).
//!
//! **Coherence models** ([`Coherence`]): the two limits (fully correlated:
//! right = left; independent: `γ = 0`), a constant, and the exponential
//! model `γ(n) = exp(−ρ n B)` in the dimensionless product of spatial
//! frequency and track width `B` (the "exponential" family among the
//! analytic models fitted to measured parallel tracks by Múčka, "Model of
//! coherence function of road unevenness in parallel tracks for vehicle
//! simulation", *Vehicle System Dynamics*; coherence falls with `n B` as
//! for an isotropic surface, Dodds & Robson 1973, *J. Sound Vib.* 31(2),
//! 175–183). `ρ` is an input; no fitted value is built in.

use crate::error::{ModelError, non_negative, positive, within};
use crate::road::{Band, Course, Harmonics, Profile, render, synthesize};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rustfft::num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// The spectral content of a track's initial stretch:
/// `r(t) = offset + Σ_j Im(c_j e^{jω_j t})`, `ω_j = 2π (k_lo + j) Δf`.
/// Valid for `t <= 0` (the stationary past) and until the first change of
/// segment reaches the wheel.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Harmonic spacing `Δf` \[Hz\].
    pub df: f64,
    /// Index of the first harmonic.
    pub k_lo: usize,
    /// Complex amplitudes `c_j` \[m\].
    pub amplitudes: Vec<Complex64>,
    /// Constant elevation \[m\].
    pub offset: f64,
}

impl Spectrum {
    /// The first segment of a profile: `c_j = A_0j e^{jθ_j}` (so
    /// `Im(c_j e^{jωt}) = A_0j sin(ωt + θ_j)`, eq. 3.5).
    pub fn from_profile(p: &Profile) -> Spectrum {
        let h = &p.harmonics;
        let amps = h.amplitudes.first().map(Vec::as_slice).unwrap_or(&[]);
        Spectrum {
            df: h.df,
            k_lo: h.k_lo,
            amplitudes: amps
                .iter()
                .zip(&h.phases)
                .map(|(&a, &th)| Complex64::from_polar(a, th))
                .collect(),
            offset: h.offsets.first().copied().unwrap_or(0.0),
        }
    }

    /// Elevation \[m\] at time `t` \[s\] by the direct sum. The phasors
    /// `e^{jω_j t}` are advanced by the step `e^{j 2π Δf t}` and re-anchored
    /// by an exact `sin_cos` every 32 harmonics (rounding stays near 1e-15
    /// relative).
    pub fn eval(&self, t: f64) -> f64 {
        let step = Complex64::from_polar(1.0, TAU * self.df * t);
        let mut sum = 0.0;
        let mut z = Complex64::new(1.0, 0.0);
        for (j, c) in self.amplitudes.iter().enumerate() {
            if j % 32 == 0 {
                z = Complex64::from_polar(1.0, TAU * (self.k_lo + j) as f64 * self.df * t);
            } else {
                z *= step;
            }
            sum += (c * z).im;
        }
        self.offset + sum
    }

    /// The same content delayed by `tau` \[s\]: `c_j e^{−jω_j τ}`.
    pub fn delayed(&self, tau: f64) -> Spectrum {
        Spectrum {
            df: self.df,
            k_lo: self.k_lo,
            amplitudes: self
                .amplitudes
                .iter()
                .enumerate()
                .map(|(j, c)| {
                    let w = TAU * (self.k_lo + j) as f64 * self.df;
                    c * Complex64::from_polar(1.0, -w * tau)
                })
                .collect(),
            offset: self.offset,
        }
    }
}

/// The road under one wheel (module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// Time step \[s\].
    pub dt: f64,
    /// Elevation \[m\] at `t_n = n dt`, `n = 0..=N`.
    pub elevation: Vec<f64>,
    /// First sample of each segment, and `N` last (as the profile's).
    pub segment_starts: Vec<usize>,
    /// Content of the initial stretch, for the stationary start.
    pub initial: Spectrum,
}

impl Track {
    /// The track of a single-track profile (the same samples).
    pub fn from_profile(p: &Profile) -> Track {
        Track {
            dt: p.dt,
            elevation: p.elevation.clone(),
            segment_starts: p.segment_starts.clone(),
            initial: Spectrum::from_profile(p),
        }
    }

    /// Number of steps `N`.
    pub fn steps(&self) -> usize {
        self.elevation.len().saturating_sub(1)
    }

    /// This track seen `distance` \[m\] later (the rear axle, `distance` the
    /// wheelbase), for segment speeds `speeds` \[m/s\] (one per segment, in
    /// order; [`segment_speeds`]); module doc for the interpolation in
    /// distance and the stationary past.
    pub fn delayed(&self, speeds: &[f64], distance: f64) -> Result<Track, ModelError> {
        non_negative("delay distance", "wheelbase", distance, "m")?;
        let segments = self.segment_starts.len().saturating_sub(1);
        if speeds.len() != segments {
            return Err(ModelError {
                quantity: "number of segment speeds",
                symbol: "speeds",
                value: speeds.len() as f64,
                unit: "",
                allowed: format!("equal to the number of segments, {segments}"),
            });
        }
        for &v in speeds {
            positive("speed", "speed", v, "m/s")?;
        }
        let n = self.steps();
        let dt = self.dt;
        let mut s = Vec::with_capacity(n + 1);
        s.push(0.0);
        let mut seg = 0;
        for k in 0..n {
            while seg + 1 < segments && k >= self.segment_starts[seg + 1] {
                seg += 1;
            }
            s.push(s[k] + speeds[seg] * dt);
        }
        let v0 = speeds[0];
        let e = &self.elevation;
        let mut out = Vec::with_capacity(n + 1);
        let mut j = 0usize;
        for &sk in &s {
            let target = sk - distance;
            if target < 0.0 {
                out.push(self.initial.eval(target / v0));
                continue;
            }
            while j + 1 < n && s[j + 1] <= target {
                j += 1;
            }
            let alpha = (target - s[j]) / (s[j + 1] - s[j]);
            out.push(e[j] + alpha * (e[j + 1] - e[j]));
        }
        Ok(Track {
            dt,
            elevation: out,
            segment_starts: self.segment_starts.clone(),
            initial: self.initial.delayed(distance / v0),
        })
    }

    /// A [`Profile`] with this track's samples and segment starts, for the
    /// quarter-car simulator: its harmonics hold one row, the initial
    /// stretch (amplitudes `|c_j|`, phases `arg c_j`, offset), which is all
    /// [`crate::sim::stationary_state`] reads.
    pub fn to_profile(&self) -> Profile {
        Profile {
            dt: self.dt,
            elevation: self.elevation.clone(),
            segment_starts: self.segment_starts.clone(),
            harmonics: Harmonics {
                df: self.initial.df,
                n: self.steps(),
                k_lo: self.initial.k_lo,
                phases: self.initial.amplitudes.iter().map(|c| c.arg()).collect(),
                amplitudes: vec![self.initial.amplitudes.iter().map(|c| c.norm()).collect()],
                offsets: vec![self.initial.offset],
            },
        }
    }
}

/// Segment speeds \[m/s\] of a course, in driving order.
pub fn segment_speeds(course: &Course) -> Vec<f64> {
    course.segments.iter().map(|s| s.road.speed()).collect()
}

/// Coherence between the left and right tracks (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Coherence {
    /// `γ = 1`: both tracks identical.
    Full,
    /// `γ = 0`: independent tracks.
    Independent,
    /// `γ` constant over frequency, in `[0, 1]`.
    Constant {
        /// The coherence `γ`.
        gamma: f64,
    },
    /// `γ(n) = exp(−ρ n B)`, `n` \[cycles/m\], `B` the track width \[m\].
    Exponential {
        /// Decay rate `ρ` (dimensionless, ≥ 0).
        rho: f64,
    },
}

impl Coherence {
    /// Checks the parameters: `γ ∈ [0, 1]`, `ρ ≥ 0` (finite).
    pub fn validate(&self) -> Result<(), ModelError> {
        match *self {
            Coherence::Constant { gamma } => {
                within("track coherence", "coherence", gamma, "", 0.0, 1.0).map(|_| ())
            }
            Coherence::Exponential { rho } => {
                non_negative("coherence decay rate", "coherence.rho", rho, "").map(|_| ())
            }
            _ => Ok(()),
        }
    }

    /// `γ` at spatial frequency `n` \[cycles/m\] for track width
    /// `track_width` \[m\].
    pub fn gamma(&self, n: f64, track_width: f64) -> f64 {
        match *self {
            Coherence::Full => 1.0,
            Coherence::Independent => 0.0,
            Coherence::Constant { gamma } => gamma,
            Coherence::Exponential { rho } => (-rho * n * track_width).exp(),
        }
    }
}

/// Left and right tracks of one road.
#[derive(Debug, Clone)]
pub struct TrackPair {
    /// Left wheel path: the single-track profile of the seed.
    pub left: Track,
    /// Right wheel path (module doc).
    pub right: Track,
}

impl TrackPair {
    /// Both tracks delayed by `distance` \[m\] (the rear axle).
    pub fn delayed(&self, speeds: &[f64], distance: f64) -> Result<TrackPair, ModelError> {
        Ok(TrackPair {
            left: self.left.delayed(speeds, distance)?,
            right: self.right.delayed(speeds, distance)?,
        })
    }
}

/// Synthesizes the two tracks of `course` (step `dt` \[s\], `band`,
/// `seed`) with `coherence` across `track_width` \[m\] (module doc).
pub fn synthesize_pair(
    course: &Course,
    dt: f64,
    band: Band,
    seed: u64,
    coherence: Coherence,
    track_width: f64,
) -> Result<TrackPair, ModelError> {
    let left = synthesize(course, dt, band, seed)?;
    pair_from_profile(&left, &segment_speeds(course), seed, coherence, track_width)
}

/// The two tracks of a given left profile: `left` itself, and a right
/// track drawn from `left`'s own lines (its harmonics) with `coherence`
/// across `track_width` \[m\] and independent phases from `seed`
/// (module doc), each segment's spatial frequency from its speed in
/// `speeds` \[m/s\]. [`synthesize_pair`] is this on the course's
/// synthesis. What `left` carries beyond its lines (events laid on it)
/// stays on the left track.
pub fn pair_from_profile(
    left: &Profile,
    speeds: &[f64],
    seed: u64,
    coherence: Coherence,
    track_width: f64,
) -> Result<TrackPair, ModelError> {
    coherence.validate()?;
    positive("track width", "track_width", track_width, "m")?;
    let h = &left.harmonics;
    if speeds.len() != h.amplitudes.len() {
        return Err(ModelError {
            quantity: "segment speeds of a given track",
            symbol: "speeds",
            value: speeds.len() as f64,
            unit: "",
            allowed: format!("one per segment of the profile ({})", h.amplitudes.len()),
        });
    }
    let dt = left.dt;
    let lt = Track::from_profile(left);
    if coherence == Coherence::Full {
        return Ok(TrackPair {
            right: lt.clone(),
            left: lt,
        });
    }
    let k_hi = h.k_lo + h.phases.len();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(1);
    let indep: Vec<f64> = (1..k_hi.max(2))
        .map(|_| rng.random::<f64>() * TAU)
        .collect();
    let phi: Vec<f64> = if h.phases.is_empty() {
        vec![]
    } else {
        indep[h.k_lo - 1..k_hi - 1].to_vec()
    };
    let (mut coh, mut inc) = (Vec::new(), Vec::new());
    for (i, amps) in h.amplitudes.iter().enumerate() {
        let (mut c, mut s) = (
            Vec::with_capacity(amps.len()),
            Vec::with_capacity(amps.len()),
        );
        for (j, &a) in amps.iter().enumerate() {
            let n = (h.k_lo + j) as f64 * h.df / speeds[i];
            let g = coherence.gamma(n, track_width).clamp(0.0, 1.0);
            c.push(a * g);
            s.push(a * (1.0 - g * g).sqrt());
        }
        coh.push(c);
        inc.push(s);
    }
    let part = |phases: Vec<f64>, amplitudes: Vec<Vec<f64>>| {
        render(
            Harmonics {
                df: h.df,
                n: h.n,
                k_lo: h.k_lo,
                phases,
                amplitudes,
                offsets: vec![0.0; h.offsets.len()],
            },
            dt,
            left.segment_starts.clone(),
        )
    };
    let any = |v: &Vec<Vec<f64>>| v.iter().flatten().any(|&a| a != 0.0);
    let mut elevation = vec![0.0; left.elevation.len()];
    let mut initial = vec![Complex64::new(0.0, 0.0); h.phases.len()];
    if any(&coh) {
        let p = part(h.phases.clone(), coh.clone());
        elevation
            .iter_mut()
            .zip(&p.elevation)
            .for_each(|(e, v)| *e += v);
    }
    if any(&inc) {
        let p = part(phi.clone(), inc.clone());
        elevation
            .iter_mut()
            .zip(&p.elevation)
            .for_each(|(e, v)| *e += v);
    }
    for (j, c) in initial.iter_mut().enumerate() {
        *c = Complex64::from_polar(coh[0][j], h.phases[j])
            + Complex64::from_polar(inc[0][j], phi[j]);
    }
    Ok(TrackPair {
        left: lt,
        right: Track {
            dt,
            elevation,
            segment_starts: left.segment_starts.clone(),
            initial: Spectrum {
                df: h.df,
                k_lo: h.k_lo,
                amplitudes: initial,
                offset: 0.0,
            },
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::{Segment, direct_sum};
    use rustfft::FftPlanner;

    fn course(segs: &[(f64, f64, f64)]) -> Course {
        Course {
            segments: segs
                .iter()
                .map(|&(s, v, d)| Segment::new(s, v, d).unwrap())
                .collect(),
        }
    }

    /// At constant speed the delayed track is the front's harmonic sum at
    /// `t − L/v`: against the direct sum of the delayed spectrum on every
    /// sample of a 4 s course (the interpolation error of a 30 Hz band at
    /// 1 kHz: max deviation below 1 % of the profile RMS), and exactly (to
    /// rounding) on the samples before the start.
    #[test]
    fn delay_at_constant_speed_is_a_time_shift() {
        let c = course(&[(64e-6, 100.0, 4.0)]);
        let p = synthesize(&c, 1e-3, Band::THESIS, 4).unwrap();
        let t = Track::from_profile(&p);
        let v = 100.0 / 3.6;
        let l = 2.8;
        let rear = t.delayed(&segment_speeds(&c), l).unwrap();
        let rms =
            (p.elevation.iter().map(|x| x * x).sum::<f64>() / p.elevation.len() as f64).sqrt();
        let pre = (l / (v * 1e-3)).ceil() as usize;
        let mut worst = 0.0f64;
        for n in 0..p.steps() {
            let exact = rear.initial.eval(n as f64 * 1e-3);
            let d = (exact - rear.elevation[n]).abs();
            if n < pre {
                assert!(d < 1e-12 * rms.max(1e-30) + 1e-15, "pre-start {n}: {d}");
            }
            worst = worst.max(d);
        }
        assert!(worst < 0.01 * rms, "worst {worst:e}, rms {rms:e}");
        // Spectrum::from_profile reproduces the FFT samples (direct sum).
        for n in [0, 17, 1234] {
            let a = t.initial.eval(n as f64 * 1e-3);
            assert!((a - direct_sum(&p.harmonics, 0, n)).abs() < 1e-12);
        }
    }

    /// When the speed changes the rear sample is the front one at the same
    /// distance: on a course at 100 then 50 km/h, a rear sample whose
    /// distance lands exactly on a front sample equals it.
    #[test]
    fn delay_follows_distance_across_speed_change() {
        let c = course(&[(64e-6, 100.0, 2.0), (64e-6, 50.0, 2.0)]);
        let p = synthesize(&c, 1e-3, Band::THESIS, 5).unwrap();
        let t = Track::from_profile(&p);
        let speeds = segment_speeds(&c);
        // In the slow segment a step covers v2 dt = 50/3.6 mm; choose the
        // delay as a whole number (250) of slow steps, so a rear sample 300
        // steps into the slow segment reads the front sample 250 steps
        // earlier (still in the slow segment).
        let step2 = speeds[1] * 1e-3;
        let rear = t.delayed(&speeds, 250.0 * step2).unwrap();
        let k = p.segment_starts[1] + 300;
        assert!((rear.elevation[k] - p.elevation[k - 250]).abs() < 1e-12);
        assert!(t.delayed(&speeds[..1], 1.0).is_err());
    }

    /// Welch estimate of the real part of the cross spectrum over the auto
    /// spectrum, averaged over a frequency range.
    fn coherence_estimate(l: &[f64], r: &[f64], dt: f64, lo: f64, hi: f64) -> f64 {
        let nseg = 4096;
        let fft = FftPlanner::<f64>::new().plan_fft_forward(nseg);
        let w: Vec<f64> = (0..nseg)
            .map(|i| 0.5 - 0.5 * (TAU * i as f64 / nseg as f64).cos())
            .collect();
        let (mut sll, mut srr, mut slr) = (0.0, 0.0, 0.0);
        let mut start = 0;
        while start + nseg <= l.len() {
            let mut a: Vec<Complex64> = (0..nseg)
                .map(|i| Complex64::new(l[start + i] * w[i], 0.0))
                .collect();
            let mut b: Vec<Complex64> = (0..nseg)
                .map(|i| Complex64::new(r[start + i] * w[i], 0.0))
                .collect();
            fft.process(&mut a);
            fft.process(&mut b);
            for k in 1..nseg / 2 {
                let f = k as f64 / (nseg as f64 * dt);
                if f >= lo && f < hi {
                    sll += a[k].norm_sqr();
                    srr += b[k].norm_sqr();
                    slr += (a[k] * b[k].conj()).re;
                }
            }
            start += nseg / 2;
        }
        slr / (sll * srr).sqrt()
    }

    /// The synthesized pair has the stated coherence: for a constant
    /// γ = 0.6 the band-averaged estimate over a 600 s road is within 0.05
    /// of it; the right track's variance is within 5 % of the left's;
    /// the limits give identical (γ = 1) and uncorrelated (|γ̂| < 0.05)
    /// tracks; the exponential model's estimate in a band follows
    /// exp(−ρ n B) at the band's centre within 0.06.
    #[test]
    fn pair_has_the_stated_coherence() {
        let c = course(&[(64e-6, 72.0, 600.0)]);
        let dt = 1e-2;
        let band = Band::THESIS;
        let b = 1.6;
        let pair =
            synthesize_pair(&c, dt, band, 21, Coherence::Constant { gamma: 0.6 }, b).unwrap();
        let (l, r) = (&pair.left.elevation, &pair.right.elevation);
        let g = coherence_estimate(l, r, dt, 0.2, 20.0);
        assert!((g - 0.6).abs() < 0.05, "estimate {g}");
        let var = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64;
        assert!((var(r) / var(l) - 1.0).abs() < 0.05);
        // left is exactly the single-track profile
        let single = synthesize(&c, dt, band, 21).unwrap();
        assert_eq!(pair.left.elevation, single.elevation);

        let full = synthesize_pair(&c, dt, band, 21, Coherence::Full, b).unwrap();
        assert_eq!(full.left.elevation, full.right.elevation);
        let ind = synthesize_pair(&c, dt, band, 21, Coherence::Independent, b).unwrap();
        let g0 = coherence_estimate(&ind.left.elevation, &ind.right.elevation, dt, 0.2, 20.0);
        assert!(g0.abs() < 0.05, "independent estimate {g0}");

        let rho = 2.0;
        let ex = synthesize_pair(&c, dt, band, 21, Coherence::Exponential { rho }, b).unwrap();
        let v = 20.0; // 72 km/h
        for (lo, hi) in [(0.5f64, 1.0), (2.0, 4.0), (6.0, 12.0)] {
            let fc = (lo * hi).sqrt();
            let expect = (-rho * fc / v * b).exp();
            let est = coherence_estimate(&ex.left.elevation, &ex.right.elevation, dt, lo, hi);
            assert!(
                (est - expect).abs() < 0.06,
                "{lo}-{hi} Hz: {est} vs {expect}"
            );
        }
    }

    /// The right track's stationary spectrum reproduces its samples at the
    /// start (direct sum against the rendered samples, 1e-9 of the RMS).
    #[test]
    fn right_initial_spectrum_matches_samples() {
        let c = course(&[(256e-6, 100.0, 3.0), (16e-6, 60.0, 3.0)]);
        let pair = synthesize_pair(
            &c,
            1e-3,
            Band::THESIS,
            2,
            Coherence::Exponential { rho: 1.5 },
            1.6,
        )
        .unwrap();
        let r = &pair.right;
        let rms =
            (r.elevation.iter().map(|x| x * x).sum::<f64>() / r.elevation.len() as f64).sqrt();
        for n in [0usize, 1, 500, 2999] {
            let d = (r.initial.eval(n as f64 * 1e-3) - r.elevation[n]).abs();
            assert!(d < 1e-9 * rms, "sample {n}: {d:e}");
        }
    }

    #[test]
    fn coherence_is_validated() {
        let e = Coherence::Constant { gamma: 1.2 }.validate().unwrap_err();
        assert_eq!(e.symbol, "coherence");
        assert!(e.to_string().contains("[0, 1]"), "{e}");
        assert!(Coherence::Constant { gamma: -0.1 }.validate().is_err());
        assert!(Coherence::Exponential { rho: -1.0 }.validate().is_err());
        let c = course(&[(64e-6, 100.0, 1.0)]);
        assert!(
            synthesize_pair(
                &c,
                1e-3,
                Band::THESIS,
                1,
                Coherence::Constant { gamma: 2.0 },
                1.6
            )
            .is_err()
        );
    }
}
