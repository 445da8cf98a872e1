//! ISO 2631-1:1997 frequency weighting `Wk` (vertical whole-body vibration,
//! seated comfort): the one-third-octave table of the thesis' Appendix B and
//! the continuous filter of the standard, analog and discretised.
//!
//! Continuous weighting (ISO 2631-1 Annex A; reading notes §3), `s = jω`:
//!
//! ```text
//! Wk(s) = Hh(s) · Hl(s) · Ht(s) · Hs(s)
//! Hh = s² / (s² + √2 ω1 s + ω1²)                     high-pass, f1 = 0.4 Hz
//! Hl = ω2² / (s² + √2 ω2 s + ω2²)                    low-pass,  f2 = 100 Hz
//! Ht = (1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²)         a–v transition, f3 = f4 = 12.5 Hz, Q4 = 0.63
//! Hs = (s² + s ω5/Q5 + ω5²) / (s² + s ω6/Q6 + ω6²)   upward step, f5 = 2.37, Q5 = 0.91, f6 = 3.35, Q6 = 0.91
//! ```
//!
//! The discrete filter ([`WkFilter`]) is the cascade of the four sections,
//! each turned into a biquad by the bilinear transform with its critical
//! frequency pre-warped, so each section's pole (and zero) frequency is exact
//! at the sampling rate used. At 1 kHz the cascade's gain departs from the
//! analog one by less than 0.2 % below 30 Hz (tested).

use std::f64::consts::{PI, SQRT_2, TAU};

/// One-third-octave centre frequencies \[Hz\] and `Wk` weights of ISO
/// 2631-1:1997 Table 3, as listed in the thesis' Appendix B (0.1–31.5 Hz).
/// These are standard input data, not results.
pub const WK_THIRD_OCTAVE: [(f64, f64); 26] = [
    (0.1, 0.0321),
    (0.125, 0.0486),
    (0.16, 0.079),
    (0.2, 0.121),
    (0.25, 0.182),
    (0.315, 0.263),
    (0.4, 0.352),
    (0.5, 0.418),
    (0.63, 0.459),
    (0.8, 0.477),
    (1.0, 0.482),
    (1.25, 0.484),
    (1.6, 0.494),
    (2.0, 0.531),
    (2.5, 0.631),
    (3.15, 0.804),
    (4.0, 0.967),
    (5.0, 1.039),
    (6.3, 1.054),
    (8.0, 1.036),
    (10.0, 0.988),
    (12.5, 0.902),
    (16.0, 0.768),
    (20.0, 0.636),
    (25.0, 0.513),
    (31.5, 0.405),
];

/// Lower and upper edge factors of a one-third-octave band as the thesis
/// uses them: `[0.89 fc, 1.12 fc]` (§3.2.2).
pub const BAND_EDGES: (f64, f64) = (0.89, 1.12);

/// Parameters of the continuous `Wk` weighting \[Hz and dimensionless Q\].
const F1: f64 = 0.4;
const F2: f64 = 100.0;
const F3: f64 = 12.5;
const F4: f64 = 12.5;
const Q4: f64 = 0.63;
const F5: f64 = 2.37;
const Q5: f64 = 0.91;
const F6: f64 = 3.35;
const Q6: f64 = 0.91;

#[derive(Clone, Copy)]
struct C(f64, f64);
impl C {
    fn mul(self, o: C) -> C {
        C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn div(self, o: C) -> C {
        let d = o.0 * o.0 + o.1 * o.1;
        C(
            (self.0 * o.0 + self.1 * o.1) / d,
            (self.1 * o.0 - self.0 * o.1) / d,
        )
    }
    fn abs(self) -> f64 {
        self.0.hypot(self.1)
    }
}

/// `|Wk(j 2π f)|`, the gain of the continuous ISO 2631-1 comfort weighting
/// at frequency `f` \[Hz\] (dimensionless).
pub fn wk_gain(f: f64) -> f64 {
    let w = TAU * f;
    let (w1, w2, w3, w4, w5, w6) = (TAU * F1, TAU * F2, TAU * F3, TAU * F4, TAU * F5, TAU * F6);
    // s = jw, s² = -w²
    let s2 = -w * w;
    let hh = C(s2, 0.0).div(C(s2 + w1 * w1, SQRT_2 * w1 * w));
    let hl = C(w2 * w2, 0.0).div(C(s2 + w2 * w2, SQRT_2 * w2 * w));
    let ht = C(1.0, w / w3).div(C(1.0 - w * w / (w4 * w4), w / (Q4 * w4)));
    let hs = C(s2 + w5 * w5, w * w5 / Q5).div(C(s2 + w6 * w6, w * w6 / Q6));
    hh.mul(hl).mul(ht).mul(hs).abs()
}

/// Squared third-octave weight seen by a spectral line at `f` \[Hz\]:
/// `Σ_i W_i² · 1[0.89 fc_i <= f < 1.12 fc_i]`. Integrating a PSD against it
/// gives the thesis' frequency-domain comfort measure
/// `Σ_i (W_i a_i)²`, `a_i² = ∫_{0.89 fc}^{1.12 fc} S_a df` (eq. 3.1).
/// Adjacent bands overlap by a hair (1.12 fc_i > 0.89 fc_{i+1}); the sum
/// counts the overlap in both, as the thesis' formula does.
pub fn third_octave_weight_sq(f: f64) -> f64 {
    WK_THIRD_OCTAVE
        .iter()
        .filter(|(fc, _)| f >= BAND_EDGES.0 * fc && f < BAND_EDGES.1 * fc)
        .map(|(_, w)| w * w)
        .sum()
}

/// A direct-form-II-transposed biquad `(b0 + b1 z⁻¹ + b2 z⁻²)/(1 + a1 z⁻¹ + a2 z⁻²)`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Biquad {
    pub(crate) b: [f64; 3],
    pub(crate) a: [f64; 2],
    pub(crate) s: [f64; 2],
}

impl Biquad {
    /// Bilinear transform of `(n2 s² + n1 s + n0)/(d2 s² + d1 s + d0)` with
    /// `s = k (1 - z⁻¹)/(1 + z⁻¹)`, `k = ω_c / tan(ω_c T / 2)` (pre-warped at ω_c).
    fn bilinear(n: [f64; 3], d: [f64; 3], wc: f64, dt: f64) -> Self {
        let k = wc / (wc * dt / 2.0).tan();
        let k2 = k * k;
        // n = [n0, n1, n2]
        let nb0 = n[2] * k2 + n[1] * k + n[0];
        let nb1 = 2.0 * (n[0] - n[2] * k2);
        let nb2 = n[2] * k2 - n[1] * k + n[0];
        let da0 = d[2] * k2 + d[1] * k + d[0];
        let da1 = 2.0 * (d[0] - d[2] * k2);
        let da2 = d[2] * k2 - d[1] * k + d[0];
        Self {
            b: [nb0 / da0, nb1 / da0, nb2 / da0],
            a: [da1 / da0, da2 / da0],
            s: [0.0; 2],
        }
    }
    #[inline]
    fn step(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.s[0];
        self.s[0] = self.b[1] * x - self.a[0] * y + self.s[1];
        self.s[1] = self.b[2] * x - self.a[1] * y;
        y
    }
    fn gain(&self, f: f64, dt: f64) -> f64 {
        let th = TAU * f * dt;
        let z1 = C(th.cos(), -th.sin());
        let z2 = z1.mul(z1);
        let num = C(
            self.b[0] + self.b[1] * z1.0 + self.b[2] * z2.0,
            self.b[1] * z1.1 + self.b[2] * z2.1,
        );
        let den = C(
            1.0 + self.a[0] * z1.0 + self.a[1] * z2.0,
            self.a[0] * z1.1 + self.a[1] * z2.1,
        );
        num.div(den).abs()
    }
}

/// The `Wk` weighting as a causal discrete-time filter at step `dt` \[s\]:
/// four pre-warped bilinear biquads in cascade (see the module doc).
#[derive(Debug, Clone)]
pub struct WkFilter {
    pub(crate) sections: [Biquad; 4],
    dt: f64,
}

impl WkFilter {
    /// Builds the filter for a sampling step `dt` \[s\]; `dt` must be well
    /// below `1 / (2 f2) = 5 ms` for the low-pass section to exist, which the
    /// caller guarantees (the simulator validates `dt <= 2 ms`).
    pub fn new(dt: f64) -> Self {
        let (w1, w2, w3, w4, w5, w6) = (TAU * F1, TAU * F2, TAU * F3, TAU * F4, TAU * F5, TAU * F6);
        let hh = Biquad::bilinear([0.0, 0.0, 1.0], [w1 * w1, SQRT_2 * w1, 1.0], w1, dt);
        // The 100 Hz low-pass is pre-warped at its corner only if below Nyquist.
        let wc2 = w2.min(0.9 * PI / dt);
        let hl = Biquad::bilinear([w2 * w2, 0.0, 0.0], [w2 * w2, SQRT_2 * w2, 1.0], wc2, dt);
        let ht = Biquad::bilinear(
            [1.0, 1.0 / w3, 0.0],
            [1.0, 1.0 / (Q4 * w4), 1.0 / (w4 * w4)],
            w4,
            dt,
        );
        let hs = Biquad::bilinear(
            [w5 * w5, w5 / Q5, 1.0],
            [w6 * w6, w6 / Q6, 1.0],
            w5.max(w6),
            dt,
        );
        Self {
            sections: [hh, hl, ht, hs],
            dt,
        }
    }
    /// Filters one sample.
    #[inline]
    pub fn step(&mut self, x: f64) -> f64 {
        let mut y = x;
        for s in &mut self.sections {
            y = s.step(y);
        }
        y
    }
    /// Filters a whole signal from rest.
    pub fn apply(dt: f64, x: &[f64]) -> Vec<f64> {
        let mut f = Self::new(dt);
        x.iter().map(|&v| f.step(v)).collect()
    }
    /// [`WkFilter::apply`] of two signals in one loop: each output equals
    /// its own `apply` bit for bit; the two filters' recursions (serial,
    /// latency-bound) overlap in the processor.
    pub fn apply_pair(dt: f64, a: &[f64], b: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let (mut fa, mut fb) = (Self::new(dt), Self::new(dt));
        let n = a.len().min(b.len());
        let (mut ya, mut yb) = (Vec::with_capacity(a.len()), Vec::with_capacity(b.len()));
        for i in 0..n {
            ya.push(fa.step(a[i]));
            yb.push(fb.step(b[i]));
        }
        ya.extend(a[n..].iter().map(|&v| fa.step(v)));
        yb.extend(b[n..].iter().map(|&v| fb.step(v)));
        (ya, yb)
    }
    /// Gain of the discrete cascade at `f` \[Hz\].
    pub fn gain(&self, f: f64) -> f64 {
        self.sections.iter().map(|s| s.gain(f, self.dt)).product()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paired filter equals two single runs bit for bit, also for
    /// signals of different lengths.
    #[test]
    fn apply_pair_equals_two_applies() {
        let a: Vec<f64> = (0..5000).map(|i| (i as f64 * 0.013).sin()).collect();
        let b: Vec<f64> = (0..4000).map(|i| (i as f64 * 0.071).cos() * 2.0).collect();
        let (ya, yb) = WkFilter::apply_pair(1e-3, &a, &b);
        let bits = |v: &[f64]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&ya), bits(&WkFilter::apply(1e-3, &a)));
        assert_eq!(bits(&yb), bits(&WkFilter::apply(1e-3, &b)));
    }

    /// Continuous `Wk` against the published table (Appendix B / ISO 2631-1
    /// Table 3), 0.5–20 Hz: within 3 % (the issue's tolerance); in fact the
    /// table is the filter rounded to three digits, so 0.5 % holds.
    #[test]
    fn analog_gain_matches_appendix_b() {
        for &(f, w) in WK_THIRD_OCTAVE
            .iter()
            .filter(|(f, _)| *f >= 0.5 && *f <= 20.0)
        {
            let g = wk_gain(f);
            assert!(
                (g / w - 1.0).abs() < 0.005,
                "f = {f} Hz: filter {g}, table {w}"
            );
        }
        // Notes §3 spot values.
        for (f, w) in [(0.5, 0.418), (1.0, 0.482), (5.0, 1.039), (12.5, 0.902)] {
            assert!((wk_gain(f) / w - 1.0).abs() < 0.005);
        }
    }

    /// The discrete cascade at 1 kHz against the analog filter: within 0.2 %
    /// from 0.05 to 30 Hz; and a filtered sinusoid's steady amplitude equals
    /// the discrete gain (second method: time domain against frequency
    /// response) within 0.1 %.
    #[test]
    fn discrete_filter_tracks_analog() {
        let dt = 1e-3;
        let filt = WkFilter::new(dt);
        let mut f = 0.05;
        while f <= 30.0 {
            let (gd, ga) = (filt.gain(f), wk_gain(f));
            assert!(
                (gd / ga - 1.0).abs() < 2e-3,
                "f = {f}: discrete {gd}, analog {ga}"
            );
            f *= 1.1;
        }
        let f0 = 5.0;
        let n = 20_000;
        let x: Vec<f64> = (0..n).map(|i| (TAU * f0 * i as f64 * dt).sin()).collect();
        let y = WkFilter::apply(dt, &x);
        let tail = &y[n / 2..];
        let rms = (tail.iter().map(|v| v * v).sum::<f64>() / tail.len() as f64).sqrt();
        let amp = rms * SQRT_2;
        assert!(
            (amp / filt.gain(f0) - 1.0).abs() < 1e-3,
            "{amp} vs {}",
            filt.gain(f0)
        );
    }

    #[test]
    fn third_octave_weights_pick_their_band() {
        assert!((third_octave_weight_sq(1.0) - 0.482f64.powi(2)).abs() < 1e-12);
        assert_eq!(third_octave_weight_sq(0.05), 0.0);
        assert_eq!(third_octave_weight_sq(40.0), 0.0);
    }
}
