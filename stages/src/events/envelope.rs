//! Tyre enveloping: the road a tyre follows over a short obstacle is not
//! the profile under its contact point but the profile filtered over its
//! contact patch.
//!
//! **Filter** ([`envelope`]): the moving average over a length `L` \[m\]
//! (250 mm in the IRI procedure's tyre model, ASTM E1926 / Sayers 1995),
//! centred on the contact point, of the profile as the simulator drives it
//! (linear between samples). At a constant speed `V` over a part, that is
//! the average over the time window `L/V`,
//!
//! ```text
//! r_env(t) = (1 / T) ∫_{t − T/2}^{t + T/2} r(τ) dτ,   T = L / V
//! ```
//!
//! taken exactly on the piecewise-linear profile (the running integral is
//! piecewise quadratic). Its gain on a sine of wavelength `λ` is
//! `sinc(L/λ) = sin(πL/λ) / (πL/λ)` (test), and it turns a step into a
//! ramp of the patch's length (test). Outside the profile the road is
//! held at its end values.
//!
//! **Where it applies** ([`ENVELOPED`]): the short obstacles (bump,
//! pothole, step) and measured profiles; not the chirp, a test signal whose
//! amplitude must reach the wheel unchanged, nor random road (its spectrum
//! is the road the thesis' point-contact tyre follows), nor flat road or a
//! ramp (a long slope, which the average leaves unchanged but at its two
//! kinks). Each enveloped part is averaged at its own speed; its lead-in
//! and run-out should be longer than half the patch, so that the window
//! does not reach into its neighbours (a load-time check in the
//! pipeline).

use super::Span;
use crate::error::{ModelError, positive};
use crate::road::Profile;

/// The event shapes a tyre envelops (module doc), by [`super::Shape::name`].
pub const ENVELOPED: [&str; 4] = ["bump", "pothole", "step", "measured"];

/// Whether a part of `span` is enveloped (module doc).
pub fn enveloped(span: &Span) -> bool {
    span.event.is_some_and(|e| ENVELOPED.contains(&e.name))
}

/// The road the tyre follows (module doc): `profile` with every enveloped
/// part (`spans`, at `speeds_m_per_s` per part) replaced by its moving
/// average over `length_m` \[m\]; the other parts unchanged.
pub fn envelope(
    profile: &Profile,
    spans: &[Span],
    speeds_m_per_s: &[f64],
    length_m: f64,
) -> Result<Profile, ModelError> {
    positive("contact patch length", "length_m", length_m, "m")?;
    let dt = profile.dt;
    let e = &profile.elevation;
    let last = e.len() - 1;
    // Running integral at the samples, by the trapezoid (exact on the
    // piecewise-linear profile).
    let mut c = Vec::with_capacity(e.len());
    c.push(0.0);
    for k in 0..last {
        c.push(c[k] + 0.5 * dt * (e[k] + e[k + 1]));
    }
    // ∫_0^t r, the profile held at its ends outside [0, t_N].
    let integral = |t: f64| -> f64 {
        if t <= 0.0 {
            return t * e[0];
        }
        let t_end = last as f64 * dt;
        if t >= t_end {
            return c[last] + (t - t_end) * e[last];
        }
        let k = ((t / dt).floor() as usize).min(last - 1);
        let tau = t - k as f64 * dt;
        c[k] + e[k] * tau + (e[k + 1] - e[k]) * tau * tau / (2.0 * dt)
    };
    let mut out = profile.clone();
    for (i, span) in spans.iter().enumerate() {
        if !enveloped(span) {
            continue;
        }
        let v = speeds_m_per_s[i];
        positive("speed of an enveloped part", "speed", v, "m/s")?;
        let w = 0.5 * length_m / v;
        let stop = if i + 1 == spans.len() {
            span.end + 1
        } else {
            span.end
        };
        for n in span.start..stop.min(e.len()) {
            let t = n as f64 * dt;
            out.elevation[n] = (integral(t + w) - integral(t - w)) / (2.0 * w);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::super::{EventSegment, Part, Pothole, Shape, Step, compose};
    use super::*;

    /// A profile of one enveloped part holding `f(t)` (a sine or a step),
    /// at speed `v`.
    fn part(f: impl Fn(f64) -> f64, seconds: f64, dt: f64) -> (Profile, Vec<Span>) {
        let n = (seconds / dt).round() as usize;
        let elevation: Vec<f64> = (0..=n).map(|k| f(k as f64 * dt)).collect();
        let mut p = compose(
            &[Part::Event(
                EventSegment::new(
                    Shape::Step(Step::new(0.01, 0.01).unwrap()),
                    36.0,
                    0.5,
                    seconds - 0.5,
                )
                .unwrap(),
            )],
            dt,
            0,
        )
        .unwrap();
        let spans = vec![Span {
            end: n,
            ..p.spans[0]
        }];
        p.profile.elevation = elevation;
        p.profile.segment_starts = vec![0, n];
        (p.profile, spans)
    }

    /// On a sine of wavelength λ the followed road's amplitude is the
    /// moving average's gain `sin(πL/λ)/(πL/λ)` times the profile's,
    /// within 0.1 % (the profile is linear between 1 ms samples).
    #[test]
    fn a_sine_is_scaled_by_the_sinc_of_the_patch() {
        let (v, dt, l) = (10.0, 1e-3, 0.25);
        for lambda in [0.3, 0.5, 1.0, 2.0, 5.0] {
            let w = 2.0 * std::f64::consts::PI * v / lambda;
            let (p, spans) = part(|t| 0.01 * (w * t).sin(), 2.0, dt);
            let env = envelope(&p, &spans, &[v], l).unwrap();
            // Amplitude over whole periods in the middle, by projection.
            let (a, b) = (500, 1500);
            let (mut s, mut cpart) = (0.0, 0.0);
            for k in a..b {
                let t = k as f64 * dt;
                s += env.elevation[k] * (w * t).sin();
                cpart += env.elevation[k] * (w * t).cos();
            }
            let amp = 2.0 * (s * s + cpart * cpart).sqrt() / (b - a) as f64;
            let x = std::f64::consts::PI * l / lambda;
            let want = 0.01 * (x.sin() / x).abs();
            assert!(
                (amp - want).abs() <= 1e-3 * 0.01,
                "λ {lambda}: {amp} vs {want}"
            );
        }
    }

    /// A step becomes a ramp of the patch's length: 0 before `L/2` ahead
    /// of the edge, the full height `L/2` after it, linear between.
    #[test]
    fn a_step_becomes_a_ramp_of_the_patch_length() {
        let (v, dt, l, h) = (5.0, 1e-3, 0.25, 0.1);
        let edge = 0.7;
        let (p, spans) = part(|t| if t < edge { 0.0 } else { h }, 1.5, dt);
        let env = envelope(&p, &spans, &[v], l).unwrap();
        let half = 0.5 * l / v;
        for (k, z) in env.elevation.iter().enumerate() {
            let t = k as f64 * dt;
            // The sampled step is linear over the sample before the edge.
            let want = ((t - (edge - dt / 2.0) + half) / (2.0 * half)).clamp(0.0, 1.0) * h;
            assert!((z - want).abs() <= 0.02 * h, "t {t}: {z} vs {want}");
        }
    }

    /// A sharp-edged pothole shorter than the patch, after a random
    /// stretch: the followed road's deepest point is the depth times the
    /// pothole's share of the patch (`0.05 · 0.2/0.25`, within one sample's
    /// travel of the pothole's width, `V·dt/L` of the depth: the sampled
    /// edges are linear over a sample), and
    /// the random part is left as it was, bit for bit.
    #[test]
    fn a_short_pothole_is_shallower_and_random_road_untouched() {
        use crate::iso8608::{RandomSegment, RoadSpectrum, ThesisSpectrum};
        use crate::road::Band;
        let pothole = Shape::Pothole(Pothole::new(0.05, 0.2, crate::events::Edge::Sharp).unwrap());
        let sp = RoadSpectrum::Thesis(ThesisSpectrum::new(64e-6, Band::THESIS).unwrap());
        let parts = [
            Part::Random(RandomSegment::new(sp, 50.0, 2.0).unwrap()),
            Part::Event(EventSegment::new(pothole, 50.0, 0.5, 1.0).unwrap()),
        ];
        let c = compose(&parts, 1e-3, 3).unwrap();
        let v = 50.0 / 3.6;
        let env = envelope(&c.profile, &c.spans, &[v, v], 0.25).unwrap();
        let r = c.spans[1].start..c.spans[1].end;
        let level = c.profile.elevation[r.start];
        let depth = |e: &[f64]| e[r.clone()].iter().map(|z| level - z).fold(0.0, f64::max);
        assert!((depth(&c.profile.elevation) - 0.05).abs() < 1e-9);
        let want = 0.05 * 0.2 / 0.25;
        let tol = 0.05 * v * 1e-3 / 0.25;
        assert!(
            (depth(&env.elevation) - want).abs() <= tol,
            "{}",
            depth(&env.elevation)
        );
        assert_eq!(
            env.elevation[..c.spans[0].end],
            c.profile.elevation[..c.spans[0].end]
        );
        assert!(envelope(&c.profile, &c.spans, &[v, v], 0.0).is_err());
    }
}
