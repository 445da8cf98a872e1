//! ISO 8608 road roughness: spectra, road courses and the synthesis of
//! seeded random profiles.
//!
//! **Spectrum** (Wong's form of ISO 8608, thesis eq. 3.2; reading notes §2).
//! Spatial frequency `Ω` in cycles/m, reference `Ω0 = 1/(2π)` cycles/m,
//! roughness `S0 = S(Ω0)` in m²/(cycles/m) = m³:
//!
//! ```text
//! S(Ω) = S0 (Ω/Ω0)^-2     for Ω <= Ω0
//! S(Ω) = S0 (Ω/Ω0)^-1.5   for Ω >  Ω0
//! ```
//!
//! At speed `V` \[m/s\] the temporal spectrum is `G(f) = S(f/V) / V`
//! \[m²/Hz\] (eqs. 3.3–3.4).
//!
//! **Synthesis** (eqs. 3.5–3.6). A course is a list of segments
//! `{S0, V, duration}` sampled at step `dt`. All segments share one temporal
//! harmonic grid `f_k = k Δf`, `Δf = 1/(N dt)` with `N` the number of samples
//! of the whole course, so the profile does not repeat within the course,
//! and one set of phases `θ_k` (uniform on `[0, 2π)`, drawn in order of `k`
//! from a ChaCha8 stream seeded by the road seed). Segment `i` carries the
//! harmonics with `f_k` in the band (default 0.05–30 Hz) with amplitudes
//!
//! ```text
//! A_ik = sqrt(2 Δf G_i(f_k)) = sqrt(2 ΔΩ_i S_i(k ΔΩ_i)),   ΔΩ_i = Δf / V_i
//! r_i(t_n) = Σ_k A_ik sin(2π k n / N + θ_k)
//! ```
//!
//! which on the uniform grid is exactly an inverse real DFT: with
//! `Y_k = (A_ik / 2)(sin θ_k - j cos θ_k)` on bins `k_lo..=k_hi` and the
//! Hermitian completion implied, `r_n = Σ_k Y_k e^{2πjkn/N} + c.c.`, one
//! complex-to-real FFT (realfft, half the work of a complex transform),
//! tested against the direct sum. Where the segment changes, the next segment is shifted by a constant
//! so the profile is continuous at the join (a constant elevation offset
//! does not change deflections or accelerations once its kink has passed).

use crate::error::{ModelError, positive};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rustfft::FftPlanner;
use rustfft::num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Reference spatial frequency `Ω0 = 1/(2π)` cycles/m.
pub const OMEGA0: f64 = 1.0 / TAU;

/// ISO 8608 road classes with their geometric-mean roughness and class
/// bounds (reading notes §2; Table 2-1 with its G and H typos fixed).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum RoadClass {
    A,
    B,
    C,
    D,
    E,
    F,
    G,
    H,
}

impl RoadClass {
    /// All classes from smoothest to roughest.
    pub const ALL: [RoadClass; 8] = [
        RoadClass::A,
        RoadClass::B,
        RoadClass::C,
        RoadClass::D,
        RoadClass::E,
        RoadClass::F,
        RoadClass::G,
        RoadClass::H,
    ];

    /// Geometric-mean roughness `S0` \[m³\]: 4e-6 × 4^index.
    pub fn geometric_mean(self) -> f64 {
        4e-6 * 4f64.powi(self as i32)
    }

    /// Lower and upper class bound of `S0` \[m³\] (A starts at 0, H is
    /// unbounded): bounds are at 8e-6 × 4^i.
    pub fn bounds(self) -> (f64, f64) {
        let i = self as i32;
        let lo = if i == 0 { 0.0 } else { 8e-6 * 4f64.powi(i - 1) };
        let hi = if i == 7 {
            f64::INFINITY
        } else {
            8e-6 * 4f64.powi(i)
        };
        (lo, hi)
    }

    /// The class whose bounds contain `s0`.
    pub fn of(s0: f64) -> RoadClass {
        *Self::ALL
            .iter()
            .find(|c| s0 < c.bounds().1)
            .unwrap_or(&RoadClass::H)
    }

    /// Parses `"A"`..`"H"` (case-insensitive).
    pub fn parse(s: &str) -> Option<RoadClass> {
        Self::ALL
            .iter()
            .copied()
            .find(|c| c.letter().eq_ignore_ascii_case(s))
    }

    /// The class letter.
    pub fn letter(self) -> &'static str {
        ["A", "B", "C", "D", "E", "F", "G", "H"][self as usize]
    }
}

/// Spatial road PSD `S(Ω)` \[m³\] for roughness `s0` \[m³\] at spatial
/// frequency `omega` \[cycles/m\] (module doc).
#[inline]
pub fn spatial_psd(s0: f64, omega: f64) -> f64 {
    let x = omega / OMEGA0;
    if x <= 1.0 {
        s0 / (x * x)
    } else {
        s0 / (x * x.sqrt())
    }
}

/// Temporal road PSD `G(f) = S(f/V)/V` \[m²/Hz\] at speed `speed` \[m/s\].
#[inline]
pub fn temporal_psd(s0: f64, speed: f64, f: f64) -> f64 {
    spatial_psd(s0, f / speed) / speed
}

/// Variance of the road elevation over a spatial band, `∫ S(Ω) dΩ` \[m²\],
/// in closed form: `S0 Ω0² (1/a - 1/b)` below `Ω0` and
/// `2 S0 Ω0^1.5 (a^-0.5 - b^-0.5)` above.
pub fn spatial_band_variance(s0: f64, omega_lo: f64, omega_hi: f64) -> f64 {
    let low = |a: f64, b: f64| s0 * OMEGA0 * OMEGA0 * (1.0 / a - 1.0 / b);
    let high = |a: f64, b: f64| 2.0 * s0 * OMEGA0.powf(1.5) * (a.powf(-0.5) - b.powf(-0.5));
    if omega_hi <= OMEGA0 {
        low(omega_lo, omega_hi)
    } else if omega_lo >= OMEGA0 {
        high(omega_lo, omega_hi)
    } else {
        low(omega_lo, OMEGA0) + high(OMEGA0, omega_hi)
    }
}

/// Converts km/h to m/s.
pub fn kmh_to_mps(v: f64) -> f64 {
    v / 3.6
}

/// Frequency band \[Hz\] of the objectives and of the synthesized road.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Band {
    /// Lower edge \[Hz\].
    pub lo: f64,
    /// Upper edge \[Hz\].
    pub hi: f64,
}

impl Band {
    /// The thesis' band, 0.05–30 Hz (§3.2.5).
    pub const THESIS: Band = Band { lo: 0.05, hi: 30.0 };

    /// Validates `0 < lo < hi`.
    pub fn new(lo: f64, hi: f64) -> Result<Self, ModelError> {
        positive("band lower edge", "band.lo", lo, "Hz")?;
        positive("band upper edge", "band.hi", hi, "Hz")?;
        if hi <= lo {
            return Err(ModelError {
                quantity: "band upper edge",
                symbol: "band.hi",
                value: hi,
                unit: "Hz",
                allowed: format!("greater than the lower edge {lo} Hz"),
            });
        }
        Ok(Self { lo, hi })
    }
}

/// A road at constant roughness and speed: the input of the frequency-domain
/// evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RoadInput {
    s0: f64,
    speed: f64,
}

impl RoadInput {
    /// `s0` roughness \[m³\] (> 0), `speed` \[m/s\] (> 0).
    pub fn new(s0: f64, speed: f64) -> Result<Self, ModelError> {
        Ok(Self {
            s0: positive("road roughness", "S0", s0, "m^3")?,
            speed: positive("speed", "speed", speed, "m/s")?,
        })
    }
    /// Roughness \[m³\].
    pub fn s0(&self) -> f64 {
        self.s0
    }
    /// Speed \[m/s\].
    pub fn speed(&self) -> f64 {
        self.speed
    }
    /// Temporal PSD \[m²/Hz\] at `f` \[Hz\].
    pub fn psd(&self, f: f64) -> f64 {
        temporal_psd(self.s0, self.speed, f)
    }
}

/// One segment of a road course.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// Roughness and speed.
    pub road: RoadInput,
    /// Duration \[s\] (> 0).
    pub duration: f64,
}

impl Segment {
    /// Validates and builds a segment: `s0` \[m³\], `speed_kmh` \[km/h\],
    /// `duration` \[s\].
    pub fn new(s0: f64, speed_kmh: f64, duration: f64) -> Result<Self, ModelError> {
        positive("speed", "speed_kmh", speed_kmh, "km/h")?;
        Ok(Self {
            road: RoadInput::new(s0, kmh_to_mps(speed_kmh))?,
            duration: positive("segment duration", "duration_s", duration, "s")?,
        })
    }
}

/// An ordered list of segments driven one after another.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Course {
    /// The segments in driving order.
    pub segments: Vec<Segment>,
}

/// A synthesized course profile on a uniform time grid.
#[derive(Debug, Clone)]
pub struct Profile {
    /// Time step \[s\].
    pub dt: f64,
    /// Road elevation \[m\] at `t_n = n dt`, `n = 0..N`, plus one extra
    /// sample at `t_N` so a first-order hold can close the last step.
    pub elevation: Vec<f64>,
    /// Index of the first sample of each segment, and `N` at the end.
    pub segment_starts: Vec<usize>,
    /// The harmonic grid and phases, enough to evaluate the profile's
    /// stationary response exactly (see [`Profile::harmonics`]).
    pub harmonics: Harmonics,
}

/// The spectral content of a profile: per segment, amplitude and phase of
/// each harmonic `f_k = k Δf`, and the constant offset added for continuity.
#[derive(Debug, Clone)]
pub struct Harmonics {
    /// `Δf` \[Hz\].
    pub df: f64,
    /// Number of samples `N` of the period.
    pub n: usize,
    /// First harmonic index in the band.
    pub k_lo: usize,
    /// Phases `θ_k` for `k = k_lo..=k_hi`.
    pub phases: Vec<f64>,
    /// Per segment: amplitudes `A_ik` for `k = k_lo..=k_hi` \[m\].
    pub amplitudes: Vec<Vec<f64>>,
    /// Per segment: constant elevation offset \[m\].
    pub offsets: Vec<f64>,
}

impl Profile {
    /// Number of simulated steps (`N`).
    pub fn steps(&self) -> usize {
        self.elevation.len() - 1
    }
}

/// Draws the phases `θ_1..θ_kmax` (uniform on `[0, 2π)`) for `seed`.
fn draw_phases(seed: u64, k_hi: usize) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..k_hi).map(|_| rng.random::<f64>() * TAU).collect()
}

/// Synthesizes a course at step `dt` \[s\] with harmonics in `band`, phases
/// from `seed` (module doc for the method).
pub fn synthesize(course: &Course, dt: f64, band: Band, seed: u64) -> Result<Profile, ModelError> {
    positive("time step", "dt", dt, "s")?;
    if course.segments.is_empty() {
        return Err(ModelError {
            quantity: "number of course segments",
            symbol: "segments",
            value: 0.0,
            unit: "",
            allowed: "at least 1".into(),
        });
    }
    let mut starts = Vec::with_capacity(course.segments.len() + 1);
    let mut n = 0usize;
    for s in &course.segments {
        starts.push(n);
        n += (s.duration / dt).round().max(1.0) as usize;
    }
    starts.push(n);
    let df = 1.0 / (n as f64 * dt);
    let k_lo = ((band.lo / df).ceil() as usize).max(1);
    let k_hi = ((band.hi / df).floor() as usize).min(n / 2 - 1);
    let all_phases = draw_phases(seed, k_hi.max(1));
    let phases: Vec<f64> = if k_hi >= k_lo {
        all_phases[k_lo - 1..k_hi].to_vec()
    } else {
        vec![]
    };

    let mut amplitudes = Vec::with_capacity(course.segments.len());
    for seg in &course.segments {
        let (s0, v) = (seg.road.s0(), seg.road.speed());
        amplitudes.push(
            (k_lo..=k_hi)
                .map(|k| (2.0 * df * temporal_psd(s0, v, k as f64 * df)).sqrt())
                .collect(),
        );
    }
    let harmonics = Harmonics {
        df,
        n,
        k_lo,
        phases,
        amplitudes,
        offsets: vec![0.0; course.segments.len()],
    };
    Ok(render(harmonics, dt, starts))
}

/// The inverse real FFT of length `n`, planned once per thread and length.
/// Planning computes the twiddle factors (a few thousand `sin_cos` per
/// length) and chooses the algorithm from the length alone, so a cached
/// plan transforms exactly as a fresh one would; the 180 road renders of a
/// thesis run share three lengths.
fn inverse_plan(n: usize) -> std::sync::Arc<dyn realfft::ComplexToReal<f64>> {
    thread_local! {
        static PLANNER: std::cell::RefCell<realfft::RealFftPlanner<f64>> =
            std::cell::RefCell::new(realfft::RealFftPlanner::new());
    }
    PLANNER.with(|p| p.borrow_mut().plan_fft_inverse(n))
}

/// Turns harmonics into a profile on the grid `t_n = n dt`: one inverse FFT
/// of length `N` per distinct amplitude shape (segments whose amplitudes are
/// a scalar multiple of an earlier segment's reuse its transform), then the
/// continuity offsets at each join (module doc). `segment_starts` holds the
/// first sample of each segment and `N` last. The offsets in `h` are
/// recomputed.
pub fn render(mut h: Harmonics, dt: f64, segment_starts: Vec<usize>) -> Profile {
    let n = h.n;
    let c2r = inverse_plan(n);
    let mut elevation = vec![0.0; n + 1];
    // (segment whose transform is cached, its transform)
    let mut cache: Vec<(usize, Vec<f64>)> = Vec::new();
    let mut spectrum = c2r.make_input_vec();
    let mut offset = 0.0;
    let segments = h.amplitudes.len();
    for i in 0..segments {
        // Reuse a transform when this segment's amplitudes are a constant
        // multiple of a cached one (same speed, other roughness).
        let found = cache.iter().enumerate().find_map(|(ci, (j, _))| {
            let (a, b) = (&h.amplitudes[*j], &h.amplitudes[i]);
            let s = b.first().zip(a.first()).map(|(x, y)| x / y)?;
            a.iter()
                .zip(b)
                .all(|(x, y)| (x * s - y).abs() <= 1e-15 * y.abs())
                .then_some((s, ci))
        });
        let (scale, ci) = match found {
            Some(hit) => hit,
            None => {
                spectrum
                    .iter_mut()
                    .for_each(|c| *c = Complex64::new(0.0, 0.0));
                for (j, (&a, &th)) in h.amplitudes[i].iter().zip(&h.phases).enumerate() {
                    let (s, c) = th.sin_cos();
                    spectrum[h.k_lo + j] = Complex64::new(0.5 * a * s, -0.5 * a * c);
                }
                let mut out = vec![0.0; n];
                // Bins 0 and N/2 are zero, so the transform's input checks
                // cannot fail; an error would be a bug in the bin layout.
                c2r.process(&mut spectrum, &mut out)
                    .unwrap_or_else(|e| unreachable!("c2r input: {e}"));
                cache.push((i, out));
                (1.0, cache.len() - 1)
            }
        };
        let unit = &cache[ci].1;
        let (a, b) = (segment_starts[i], segment_starts[i + 1]);
        if i > 0 {
            // Continuity: this segment's first sample equals what the
            // previous segment's formula gives there.
            offset = elevation[a] - scale * unit[a];
        }
        for (e, u) in elevation[a..b].iter_mut().zip(&unit[a..b]) {
            *e = scale * u + offset;
        }
        // Provisional closing sample, overwritten by the next segment's
        // first sample (which continuity makes equal to it); for the last
        // segment the periodic continuation.
        elevation[b] = scale * unit[b % n] + offset;
        h.offsets[i] = offset;
    }
    Profile {
        dt,
        elevation,
        segment_starts,
        harmonics: h,
    }
}

/// The same profile by the direct sum of sinusoids (eq. 3.5), sample by
/// sample: `O(N K)`, for testing the FFT path. The phase argument is reduced
/// exactly (`k n mod N`) so the sum is accurate to rounding.
pub fn direct_sum(h: &Harmonics, segment: usize, sample: usize) -> f64 {
    let n = h.n as u128;
    h.amplitudes[segment]
        .iter()
        .zip(&h.phases)
        .enumerate()
        .map(|(j, (&a, &th))| {
            let k = (h.k_lo + j) as u128;
            let m = (k * sample as u128 % n) as f64;
            a * (TAU * m / h.n as f64 + th).sin()
        })
        .sum::<f64>()
        + h.offsets[segment]
}

/// Welch estimate of a one-sided PSD \[unit²/Hz\]: Hann windows of
/// `nperseg` samples with 50 % overlap, each periodogram scaled by
/// `2 / (fs Σ w²)` (one-sided, DC and Nyquist not doubled). Returns
/// `(frequencies, psd)` for bins `1..nperseg/2`.
pub fn welch_psd(x: &[f64], dt: f64, nperseg: usize) -> (Vec<f64>, Vec<f64>) {
    let step = nperseg / 2;
    let w: Vec<f64> = (0..nperseg)
        .map(|i| 0.5 - 0.5 * (TAU * i as f64 / nperseg as f64).cos())
        .collect();
    let wss: f64 = w.iter().map(|v| v * v).sum();
    let mut planner = FftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(nperseg);
    let mut acc = vec![0.0; nperseg / 2];
    let mut count = 0usize;
    let mut start = 0;
    let mut buf = vec![Complex64::new(0.0, 0.0); nperseg];
    while start + nperseg <= x.len() {
        let seg = &x[start..start + nperseg];
        let mean = seg.iter().sum::<f64>() / nperseg as f64;
        for (b, (&v, &wi)) in buf.iter_mut().zip(seg.iter().zip(&w)) {
            *b = Complex64::new((v - mean) * wi, 0.0);
        }
        fft.process(&mut buf);
        for (a, b) in acc.iter_mut().zip(&buf) {
            *a += b.norm_sqr();
        }
        count += 1;
        start += step;
    }
    let fs = 1.0 / dt;
    let scale = 2.0 / (fs * wss * count.max(1) as f64);
    let freqs = (1..nperseg / 2)
        .map(|i| i as f64 * fs / nperseg as f64)
        .collect();
    let psd = acc[1..].iter().map(|a| a * scale).collect();
    (freqs, psd)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn course(segs: &[(f64, f64, f64)]) -> Course {
        Course {
            segments: segs
                .iter()
                .map(|&(s, v, d)| Segment::new(s, v, d).unwrap())
                .collect(),
        }
    }

    #[test]
    fn classes_match_notes() {
        let means = [4.0, 16.0, 64.0, 256.0, 1024.0, 4096.0, 16384.0, 65536.0];
        for (c, m) in RoadClass::ALL.iter().zip(means) {
            assert!((c.geometric_mean() / (m * 1e-6) - 1.0).abs() < 1e-12);
            let (lo, hi) = c.bounds();
            assert!(lo < c.geometric_mean() && c.geometric_mean() < hi);
        }
        assert_eq!(RoadClass::D.bounds(), (128e-6, 512e-6));
        assert_eq!(RoadClass::of(140e-6), RoadClass::D);
        assert_eq!(RoadClass::of(45e-6), RoadClass::C);
        assert_eq!(RoadClass::parse("b"), Some(RoadClass::B));
    }

    /// Closed-form band variance against a fine numerical integral of the
    /// PSD (trapezoid on a log grid, 200k points): 1e-6 relative.
    #[test]
    fn band_variance_closed_form() {
        let (a, b) = (0.002f64, 1.1f64);
        let n = 200_000;
        let (la, lb) = (a.ln(), b.ln());
        let mut s = 0.0;
        for i in 0..n {
            let (u0, u1) = (
                la + (lb - la) * i as f64 / n as f64,
                la + (lb - la) * (i + 1) as f64 / n as f64,
            );
            let g = |u: f64| spatial_psd(1e-4, u.exp()) * u.exp();
            s += 0.5 * (g(u0) + g(u1)) * (u1 - u0);
        }
        let exact = spatial_band_variance(1e-4, a, b);
        assert!((s / exact - 1.0).abs() < 1e-6, "{s} vs {exact}");
    }

    /// FFT synthesis against the direct sum of sinusoids, on every sample of
    /// a 2-segment course with a roughness step: max |difference| ≤ 1e-9 ×
    /// the profile's RMS (issue #2).
    #[test]
    fn fft_equals_direct_sum() {
        let c = course(&[(16e-6, 100.0, 4.0), (256e-6, 100.0, 4.0)]);
        let p = synthesize(&c, 1e-3, Band::THESIS, 7).unwrap();
        let rms =
            (p.elevation.iter().map(|v| v * v).sum::<f64>() / p.elevation.len() as f64).sqrt();
        let mut worst = 0.0f64;
        for seg in 0..2 {
            for n in p.segment_starts[seg]..p.segment_starts[seg + 1] {
                let d = direct_sum(&p.harmonics, seg, n);
                worst = worst.max((d - p.elevation[n]).abs());
            }
        }
        assert!(worst <= 1e-9 * rms, "worst {worst}, rms {rms}");
    }

    /// The profile joins continuously: the jump at the join is no larger
    /// than the largest step inside the segments.
    #[test]
    fn course_is_continuous_at_joins() {
        let c = course(&[(4e-6, 100.0, 20.0), (256e-6, 100.0, 20.0)]);
        let p = synthesize(&c, 1e-3, Band::THESIS, 3).unwrap();
        let j = p.segment_starts[1];
        let jump = (p.elevation[j] - p.elevation[j - 1]).abs();
        let max_inner = p.elevation[j..]
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max);
        assert!(jump <= max_inner, "jump {jump} vs inner steps {max_inner}");
    }

    /// Over the full period the sample variance equals Σ A²/2 exactly
    /// (Parseval), and that sum approximates ∫S(Ω)dΩ over the band within
    /// 1 % (issue #2).
    #[test]
    fn variance_matches_spectrum() {
        // Point-sampled amplitudes (eq. 3.6) carry a Riemann-sum error of
        // about 1/(2 k_lo) at the steep low end of the band, so the check uses
        // a course long enough for k_lo = 0.05 Hz / Δf = 100.
        let v_kmh = 100.0;
        let c = course(&[(64e-6, v_kmh, 2000.0)]);
        let p = synthesize(&c, 1e-2, Band::THESIS, 11).unwrap();
        let x = &p.elevation[..p.steps()];
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / x.len() as f64;
        let v = kmh_to_mps(v_kmh);
        let target = spatial_band_variance(64e-6, 0.05 / v, 30.0 / v);
        assert!(
            (var / target - 1.0).abs() < 0.01,
            "var {var}, target {target}"
        );
    }

    /// A Welch PSD of the synthesized profile follows the target level and
    /// the ISO slopes: -2 below f0 = Ω0 V and -1.5 above (least-squares
    /// log-log fit, slopes within ±0.1, level within 15 % on average).
    #[test]
    fn welch_psd_follows_target_slope() {
        let c = course(&[(64e-6, 100.0, 600.0)]);
        let dt = 1e-2; // 100 Hz is plenty for a 30 Hz band and keeps the test fast
        let p = synthesize(&c, dt, Band::THESIS, 5).unwrap();
        let (f, s) = welch_psd(&p.elevation[..p.steps()], dt, 4096);
        let v = kmh_to_mps(100.0);
        let fit = |lo: f64, hi: f64| {
            let pts: Vec<(f64, f64)> = f
                .iter()
                .zip(&s)
                .filter(|(fi, _)| **fi >= lo && **fi <= hi)
                .map(|(fi, si)| (fi.ln(), si.ln()))
                .collect();
            let n = pts.len() as f64;
            let (mx, my) = (
                pts.iter().map(|p| p.0).sum::<f64>() / n,
                pts.iter().map(|p| p.1).sum::<f64>() / n,
            );
            let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
            let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
            sxy / sxx
        };
        let f0 = OMEGA0 * v;
        let low = fit(0.3, 0.7 * f0);
        let high = fit(1.5 * f0, 25.0);
        assert!((low + 2.0).abs() < 0.1, "low slope {low}");
        assert!((high + 1.5).abs() < 0.1, "high slope {high}");
        let ratio: f64 = f
            .iter()
            .zip(&s)
            .filter(|(fi, _)| **fi > 0.5 && **fi < 25.0)
            .map(|(fi, si)| (si / temporal_psd(64e-6, v, *fi)).ln())
            .sum::<f64>()
            / f.iter().filter(|fi| **fi > 0.5 && **fi < 25.0).count() as f64;
        assert!(ratio.abs() < 0.15, "mean log level ratio {ratio}");
    }

    #[test]
    fn same_seed_same_bits() {
        let c = course(&[(16e-6, 80.0, 5.0)]);
        let a = synthesize(&c, 1e-3, Band::THESIS, 42).unwrap();
        let b = synthesize(&c, 1e-3, Band::THESIS, 42).unwrap();
        let d = synthesize(&c, 1e-3, Band::THESIS, 43).unwrap();
        assert!(
            a.elevation
                .iter()
                .zip(&b.elevation)
                .all(|(x, y)| x.to_bits() == y.to_bits())
        );
        assert!(a.elevation != d.elevation);
    }

    #[test]
    fn rejects_bad_segments() {
        assert!(Segment::new(f64::NAN, 100.0, 10.0).is_err());
        assert!(
            Segment::new(4e-6, 0.0, 10.0)
                .unwrap_err()
                .to_string()
                .contains("speed_kmh")
        );
        assert!(Segment::new(4e-6, 100.0, -1.0).is_err());
    }
}
