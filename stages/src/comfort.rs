//! Comfort beyond the weighting itself: the ISO 2631-1 comfort bands of a
//! weighted RMS acceleration, and a `Wk` filter that starts in the car's
//! stationary state instead of at rest.
//!
//! **Comfort bands** (ISO 2631-1:1997, Annex C (informative), C.2.3,
//! "Comfort reactions to vibration environments"). The standard gives
//! approximate indications of likely reactions of passengers in public
//! transport to the overall weighted vibration total value `a_v`
//! \[m/s²\]; the bands overlap on purpose:
//!
//! | `a_v` \[m/s²\] | reaction |
//! |---|---|
//! | < 0.315 | not uncomfortable |
//! | 0.315 – 0.63 | a little uncomfortable |
//! | 0.5 – 1 | fairly uncomfortable |
//! | 0.8 – 1.6 | uncomfortable |
//! | 1.25 – 2.5 | very uncomfortable |
//! | > 2 | extremely uncomfortable |
//!
//! Here only the vertical seat axis is simulated (`a_w` of `Wk`, no
//! lateral, fore-aft or rotational axes, no seat), so the label is
//! **indicative**: it places the vertical weighted RMS on the scale, it is
//! not the standard's vibration total value. (The values were checked
//! against the standard's list as reproduced in the ride-comfort
//! literature; the standard itself is not freely available.)
//!
//! **Stationary start of `Wk`.** [`crate::iso2631::WkFilter::apply`] starts
//! from rest, so the first seconds of a stationary input carry the
//! filter's start-up transient (its 0.4 Hz high-pass decays in ≈ 0.6 s per
//! e-fold) and bias the first segment's weighted RMS. For an input that is
//! a sum of sinusoids `x[n] = Σ_k Im(X_k e^{jω_k n T})`, each direct-form-II
//! transposed section `(b, a)` with response `H(z)` has in its stationary
//! state at `n = 0`
//!
//! ```text
//! s0[0] = y[0] - b0 x[0],    s1[0] = b2 x[-1] - a2 y[-1]
//! x[m] = Σ_k Im(X_k e^{jω_k m T}),   y[m] = Σ_k Im(H(e^{jω_k T}) X_k e^{jω_k m T})
//! ```
//!
//! and the next section sees `H X_k`. For the car, `X_k` is the sprung
//! acceleration's phasor on the first segment's harmonics,
//! `X_k = H_as(f_k)·A_k e^{jθ_k}` (the same FRF evaluation as
//! [`crate::sim::stationary_state`]).

use crate::freq::frf;
use crate::iso2631::WkFilter;
use crate::road::Profile;
use crate::vehicle::QuarterCar;
use rustfft::num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// A comfort reaction of ISO 2631-1:1997 Annex C.2.3 (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum ComfortReaction {
    /// `a_v < 0.315` m/s².
    NotUncomfortable,
    /// 0.315 – 0.63 m/s².
    ALittleUncomfortable,
    /// 0.5 – 1 m/s².
    FairlyUncomfortable,
    /// 0.8 – 1.6 m/s².
    Uncomfortable,
    /// 1.25 – 2.5 m/s².
    VeryUncomfortable,
    /// `a_v > 2` m/s².
    ExtremelyUncomfortable,
}

/// The bands `(reaction, lower, upper)` \[m/s²\] of Annex C.2.3; the first
/// is open below (`< 0.315`), the last open above (`> 2`), the others
/// closed ("x to y").
pub const COMFORT_BANDS: [(ComfortReaction, f64, f64); 6] = [
    (ComfortReaction::NotUncomfortable, 0.0, 0.315),
    (ComfortReaction::ALittleUncomfortable, 0.315, 0.63),
    (ComfortReaction::FairlyUncomfortable, 0.5, 1.0),
    (ComfortReaction::Uncomfortable, 0.8, 1.6),
    (ComfortReaction::VeryUncomfortable, 1.25, 2.5),
    (ComfortReaction::ExtremelyUncomfortable, 2.0, f64::INFINITY),
];

impl ComfortReaction {
    /// The standard's wording.
    pub fn wording(self) -> &'static str {
        match self {
            ComfortReaction::NotUncomfortable => "not uncomfortable",
            ComfortReaction::ALittleUncomfortable => "a little uncomfortable",
            ComfortReaction::FairlyUncomfortable => "fairly uncomfortable",
            ComfortReaction::Uncomfortable => "uncomfortable",
            ComfortReaction::VeryUncomfortable => "very uncomfortable",
            ComfortReaction::ExtremelyUncomfortable => "extremely uncomfortable",
        }
    }
}

/// The one or two overlapping reactions whose band holds `a_w` \[m/s²\]
/// (module doc), mildest first; empty for a negative or NaN value.
pub fn comfort_reactions(a_w: f64) -> Vec<ComfortReaction> {
    let last = COMFORT_BANDS.len() - 1;
    COMFORT_BANDS
        .iter()
        .enumerate()
        .filter(|&(i, &(_, lo, hi))| match i {
            0 => a_w >= 0.0 && a_w < hi,
            i if i == last => a_w > lo,
            _ => a_w >= lo && a_w <= hi,
        })
        .map(|(_, &(r, _, _))| r)
        .collect()
}

/// A one-line label for `a_w` \[m/s²\], e.g. `"a little uncomfortable to
/// fairly uncomfortable (indicative: ISO 2631-1 Annex C, vertical axis
/// only)"`.
pub fn comfort_label(a_w: f64) -> String {
    let r = comfort_reactions(a_w);
    let words = match r.as_slice() {
        [] => return "no comfort band (negative or not a number)".into(),
        [one] => one.wording().to_string(),
        [lo, .., hi] => format!("{} to {}", lo.wording(), hi.wording()),
    };
    format!("{words} (indicative: ISO 2631-1 Annex C, vertical axis only)")
}

/// The `Wk` filter at step `dt` \[s\] in its stationary state at `n = 0`
/// for the input `x[n] = Σ Im(X e^{j 2π f n dt})` over `lines` of
/// `(f [Hz], X)` (module doc).
pub fn wk_stationary(dt: f64, lines: &[(f64, Complex64)]) -> WkFilter {
    let mut filter = WkFilter::new(dt);
    let mut phasors: Vec<Complex64> = lines.iter().map(|l| l.1).collect();
    for sec in filter.sections.iter_mut() {
        let (b, a) = (sec.b, sec.a);
        let mut s = [0.0; 2];
        for (x, &(f, _)) in phasors.iter_mut().zip(lines) {
            let back = Complex64::from_polar(1.0, -TAU * f * dt);
            let back2 = back * back;
            let h = (b[0] + b[1] * back + b[2] * back2) / (1.0 + a[0] * back + a[1] * back2);
            let y = h * *x;
            s[0] += y.im - b[0] * x.im;
            s[1] += b[2] * (*x * back).im - a[1] * (y * back).im;
            *x = y;
        }
        sec.s = s;
    }
    filter
}

/// The sprung acceleration's lines `(f_k, H_as(f_k) A_k e^{jθ_k})` of
/// `car` on the first segment of `profile` (module doc); empty without
/// harmonics.
pub fn sprung_accel_lines(car: &QuarterCar, profile: &Profile) -> Vec<(f64, Complex64)> {
    let h = &profile.harmonics;
    let Some(amps) = h.amplitudes.first() else {
        return vec![];
    };
    amps.iter()
        .zip(&h.phases)
        .enumerate()
        .map(|(j, (&a, &th))| {
            let f = (h.k_lo + j) as f64 * h.df;
            (f, frf(car, f).accel_s * Complex64::from_polar(a, th))
        })
        .collect()
}

/// `Wk`-weights the sprung acceleration `accel` of a run of `car` over
/// `profile`, the filter starting in the car's stationary state
/// ([`wk_stationary`] on [`sprung_accel_lines`]). For a run under a
/// control law, `car` is the linear car the run started in.
pub fn wk_weighted_stationary(car: &QuarterCar, profile: &Profile, accel: &[f64]) -> Vec<f64> {
    let mut f = wk_stationary(profile.dt, &sprung_accel_lines(car, profile));
    accel.iter().map(|&v| f.step(v)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closed_loop::passive_history;
    use crate::road::{Band, Course, Segment, synthesize};
    use crate::sim::rms;
    use crate::vehicle::{Suspension, Vehicle};

    #[test]
    fn bands_follow_annex_c() {
        use ComfortReaction::*;
        assert_eq!(comfort_reactions(0.2), vec![NotUncomfortable]);
        assert_eq!(comfort_reactions(0.315), vec![ALittleUncomfortable]);
        assert_eq!(
            comfort_reactions(0.55),
            vec![ALittleUncomfortable, FairlyUncomfortable]
        );
        assert_eq!(comfort_reactions(0.7), vec![FairlyUncomfortable]);
        assert_eq!(
            comfort_reactions(0.9),
            vec![FairlyUncomfortable, Uncomfortable]
        );
        assert_eq!(comfort_reactions(1.1), vec![Uncomfortable]);
        assert_eq!(
            comfort_reactions(1.5),
            vec![Uncomfortable, VeryUncomfortable]
        );
        assert_eq!(comfort_reactions(2.0), vec![VeryUncomfortable]);
        assert_eq!(
            comfort_reactions(2.2),
            vec![VeryUncomfortable, ExtremelyUncomfortable]
        );
        assert_eq!(comfort_reactions(3.0), vec![ExtremelyUncomfortable]);
        assert!(comfort_reactions(f64::NAN).is_empty());
        assert_eq!(
            comfort_label(0.55),
            "a little uncomfortable to fairly uncomfortable \
             (indicative: ISO 2631-1 Annex C, vertical axis only)"
        );
        // Every non-negative value has a band, and never more than two.
        for i in 0..4000 {
            let n = comfort_reactions(i as f64 * 1e-3).len();
            assert!((1..=2).contains(&n));
        }
    }

    /// The stationary state is exact for a multi-tone input: the filter's
    /// output from sample 0 equals `Σ Im(H_Wk(e^{jωT}) X e^{jωnT})` (the
    /// discrete cascade's response, product of the sections' `H`) to 1e-10
    /// (rounding over 3,000 steps; measured 5e-12; amplitudes ≈ 1), while the filter from rest is off by more
    /// than 1 % at the start.
    #[test]
    fn stationary_start_is_exact_for_tones() {
        let dt = 1e-3;
        let lines = [
            (0.3, Complex64::from_polar(1.0, 0.4)),
            (1.7, Complex64::from_polar(0.5, -1.0)),
            (6.0, Complex64::from_polar(0.8, 2.0)),
            (23.0, Complex64::from_polar(0.3, 0.1)),
        ];
        let rest = WkFilter::new(dt);
        let response = |f: f64| {
            let back = Complex64::from_polar(1.0, -TAU * f * dt);
            rest.sections
                .iter()
                .fold(Complex64::new(1.0, 0.0), |acc, s| {
                    acc * (s.b[0] + s.b[1] * back + s.b[2] * back * back)
                        / (1.0 + s.a[0] * back + s.a[1] * back * back)
                })
        };
        let mut stat = wk_stationary(dt, &lines);
        let mut cold = WkFilter::new(dt);
        let (mut worst, mut worst_cold) = (0.0f64, 0.0f64);
        for n in 0..3000 {
            let t = n as f64 * dt;
            let x: f64 = lines
                .iter()
                .map(|(f, a)| (a * Complex64::from_polar(1.0, TAU * f * t)).im)
                .sum();
            let expect: f64 = lines
                .iter()
                .map(|(f, a)| (response(*f) * a * Complex64::from_polar(1.0, TAU * f * t)).im)
                .sum();
            worst = worst.max((stat.step(x) - expect).abs());
            if n < 500 {
                worst_cold = worst_cold.max((cold.step(x) - expect).abs());
            }
        }
        assert!(worst < 1e-10, "stationary start off by {worst:e}");
        assert!(worst_cold > 1e-2, "rest start off by only {worst_cold:e}");
    }

    /// On a car: the passive quarter car's sprung acceleration on a
    /// single-segment random road (periodic, so a filter pre-rolled through
    /// the run's last 30 s is in its stationary state: second method). The
    /// stationary-start output equals the pre-rolled one within 1e-3 of the
    /// weighted RMS on the first 2 s, where the filter from rest deviates by
    /// more than 1e-2.
    #[test]
    fn stationary_start_matches_a_pre_rolled_filter() {
        let v = Vehicle::new(400.0, 50.0, 250e3).unwrap();
        let car = QuarterCar::new(v, Suspension::new(20e3, 1500.0).unwrap());
        let course = Course {
            segments: vec![Segment::new(256e-6, 72.0, 60.0).unwrap()],
        };
        let p = synthesize(&course, 1e-3, Band::THESIS, 6).unwrap();
        let h = passive_history(&v, &p, car.suspension).unwrap();
        let a = &h.sprung_accel;
        let n = a.len();
        let mut pre = WkFilter::new(p.dt);
        for &x in &a[n - 30_000..] {
            pre.step(x);
        }
        let reference: Vec<f64> = a[..2000].iter().map(|&x| pre.step(x)).collect();
        let stat = wk_weighted_stationary(&car, &p, &a[..2000]);
        let cold = WkFilter::apply(p.dt, &a[..2000]);
        let scale = rms(&reference);
        let dev = |y: &[f64]| {
            y.iter()
                .zip(&reference)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
                / scale
        };
        assert!(dev(&stat) < 1e-3, "stationary {:e}", dev(&stat));
        assert!(dev(&cold) > 1e-2, "from rest {:e}", dev(&cold));
    }
}
