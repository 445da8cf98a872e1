//! Shock and transient metrics: the additional evaluation methods of
//! ISO 2631-1:1997 (§6.3) for vibration with shocks, and the engineering
//! measures of a response to a road event.
//!
//! All ISO quantities take the frequency-weighted acceleration `a_w(t)`
//! \[m/s²\] (for the vertical axis the `Wk` weighting of
//! [`crate::iso2631::WkFilter`]) sampled at step `dt` \[s\], `T = N dt` its
//! duration. Integrals are rectangle sums `∫ g dt ≈ dt Σ g_n`, exact for a
//! sampled periodic signal over whole periods (the tests use this).
//!
//! ```text
//! a_w      = (1/T ∫_0^T a_w² dt)^(1/2)                       RMS, §6.1 (the basic method)
//! a_w(t0)  = (1/τ ∫_{t0−τ}^{t0} a_w² dt)^(1/2),  τ = 1 s      running RMS, §6.3.1 (linear integration)
//! MTVV     = max_{t0} a_w(t0)                                 maximum transient vibration value, §6.3.1
//! VDV      = (∫_0^T a_w⁴ dt)^(1/4)           [m/s^1.75]       vibration dose value, §6.3.2
//! CF       = max |a_w| / a_w                                  crest factor, §6.2
//! ```
//!
//! The standard defines the running RMS by the rectangular integration over
//! the last `τ` seconds (its "linear integration", with `τ = 1 s`
//! recommended for the MTVV) and admits the exponential average
//! `a_w(t0)² = 1/τ ∫_{−∞}^{t0} a_w² e^{(t−t0)/τ} dt` of ISO 8041 as an
//! alternative that instruments implement; [`mtvv`] uses the rectangular
//! window, [`running_rms_exponential`] gives the other. Before the record
//! starts the signal counts as zero, so the first second's windows are
//! partly empty (they can never exceed the first full window).
//!
//! **When the RMS is not enough** (§6.3.3): the basic method is considered
//! insufficient when `MTVV/a_w > 1.5` or `VDV/(a_w T^(1/4)) > 1.75`
//! ([`MTVV_RATIO_LIMIT`], [`VDV_RATIO_LIMIT`]); §6.2 already flags crest
//! factors above 9. For a pure sine the ratios are 1 and
//! `√2 (3/8)^(1/4) = 1.107`; a single shock in a quiet record raises both
//! far above the limits.
//!
//! **Event response** ([`EventResponse`]): peak |sprung acceleration|, peak
//! |stroke| (suspension deflection), the minimum tyre load
//! `F_t = (ms + mus) g − kt y` (`y = xus − r` the tyre deflection from
//! static equilibrium; `F_t < 0` means lift-off, which the linear model does
//! not enforce), the samples with lift-off, and the settling time of
//! [`settling_time`].

use crate::error::{ModelError, positive, within};
use crate::sim::History;
use crate::vehicle::Vehicle;

/// MTVV/a_w above which ISO 2631-1 §6.3.3 asks for the additional methods.
pub const MTVV_RATIO_LIMIT: f64 = 1.5;
/// VDV/(a_w T^¼) above which ISO 2631-1 §6.3.3 asks for the additional
/// methods.
pub const VDV_RATIO_LIMIT: f64 = 1.75;
/// Crest factor above which the basic method may underestimate (§6.2).
pub const CREST_FACTOR_LIMIT: f64 = 9.0;
/// Integration time of the running RMS for the MTVV \[s\] (§6.3.1).
pub const MTVV_TAU: f64 = 1.0;
/// Standard gravity \[m/s²\] (ISO 80000-3).
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// Vibration dose value `(dt Σ a_w⁴)^(1/4)` \[m/s^1.75\] (module doc).
pub fn vdv(a_w: &[f64], dt: f64) -> f64 {
    (dt * a_w.iter().map(|a| (a * a) * (a * a)).sum::<f64>()).powf(0.25)
}

/// Running RMS with the rectangular window of `tau` \[s\] (`M =
/// max(1, round(tau/dt))` samples): `a_w(t_n) = sqrt((1/M) Σ_{j=n−M+1}^{n}
/// a_j²)`, samples before the record counting as zero (module doc). The
/// running sum is recomputed from scratch every `M` samples, so rounding
/// does not accumulate beyond one window.
pub fn running_rms(a_w: &[f64], dt: f64, tau: f64) -> Vec<f64> {
    let m = (tau / dt).round().max(1.0) as usize;
    let mut out = Vec::with_capacity(a_w.len());
    let mut sum = 0.0;
    for n in 0..a_w.len() {
        if n % m == 0 && n >= m {
            sum = a_w[n + 1 - m..n].iter().map(|a| a * a).sum::<f64>();
        } else if n >= m {
            sum -= a_w[n - m] * a_w[n - m];
        }
        sum += a_w[n] * a_w[n];
        out.push((sum.max(0.0) / m as f64).sqrt());
    }
    out
}

/// Running RMS with exponential averaging of time constant `tau` \[s\]
/// (ISO 8041, the alternative of ISO 2631-1 §6.3.1): the mean square obeys
/// `τ m' = a_w² − m`, integrated exactly for `a_w²` held over each step,
/// `m_n = α m_{n−1} + (1 − α) a_n²`, `α = e^{−dt/τ}`, from `m = 0`.
pub fn running_rms_exponential(a_w: &[f64], dt: f64, tau: f64) -> Vec<f64> {
    let alpha = (-dt / tau).exp();
    let mut m = 0.0;
    a_w.iter()
        .map(|a| {
            m = alpha * m + (1.0 - alpha) * a * a;
            m.sqrt()
        })
        .collect()
}

/// Maximum transient vibration value: the largest rectangular running RMS
/// with `τ = 1 s` \[m/s²\] (module doc).
pub fn mtvv(a_w: &[f64], dt: f64) -> f64 {
    running_rms(a_w, dt, MTVV_TAU)
        .into_iter()
        .fold(0.0, f64::max)
}

/// The ISO 2631-1 measures of one weighted acceleration record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShockMetrics {
    /// RMS `a_w` \[m/s²\].
    pub rms: f64,
    /// Vibration dose value \[m/s^1.75\].
    pub vdv: f64,
    /// Maximum transient vibration value \[m/s²\].
    pub mtvv: f64,
    /// Peak |a_w| \[m/s²\].
    pub peak: f64,
    /// Duration `T = N dt` \[s\].
    pub duration: f64,
}

impl ShockMetrics {
    /// Evaluates `a_w` \[m/s²\] sampled at `dt` \[s\] (> 0); at least one
    /// sample.
    pub fn new(a_w: &[f64], dt: f64) -> Result<Self, ModelError> {
        positive("time step", "dt", dt, "s")?;
        if a_w.is_empty() {
            return Err(ModelError {
                quantity: "number of samples",
                symbol: "a_w",
                value: 0.0,
                unit: "",
                allowed: "at least 1".into(),
            });
        }
        Ok(Self {
            rms: crate::sim::rms(a_w),
            vdv: vdv(a_w, dt),
            mtvv: mtvv(a_w, dt),
            peak: a_w.iter().fold(0.0, |m, a| m.max(a.abs())),
            duration: a_w.len() as f64 * dt,
        })
    }
    /// Crest factor `peak / a_w`.
    pub fn crest_factor(&self) -> f64 {
        self.peak / self.rms
    }
    /// `MTVV / a_w`.
    pub fn mtvv_ratio(&self) -> f64 {
        self.mtvv / self.rms
    }
    /// `VDV / (a_w T^(1/4))`.
    pub fn vdv_ratio(&self) -> f64 {
        self.vdv / (self.rms * self.duration.powf(0.25))
    }
    /// Whether the RMS alone suffices by §6.3.3: both ratios at or below
    /// their limits (1.5 and 1.75).
    pub fn rms_is_sufficient(&self) -> bool {
        self.mtvv_ratio() <= MTVV_RATIO_LIMIT && self.vdv_ratio() <= VDV_RATIO_LIMIT
    }
}

/// Settling time \[s\] of `x` after sample `from`: with the peak
/// `P = max |x|` over the whole slice and the band `ε P` (`fraction` = ε,
/// e.g. 0.05), the time `(m − from) dt` where `m >= from` is the first
/// sample from which `|x_j| <= ε P` for every later sample; `Some(0)` when
/// the response is already inside the band at `from` (or `P = 0`), `None`
/// when the last sample is still outside (the record ends before the
/// response settles: lengthen the run-out). `x` is measured from its
/// settled value, which is 0 for every output of [`History`] once the road
/// is level or at constant grade again.
pub fn settling_time(x: &[f64], dt: f64, from: usize, fraction: f64) -> Option<f64> {
    let peak = x.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
    if peak == 0.0 || from >= x.len() {
        return Some(0.0);
    }
    let band = fraction * peak;
    if x[x.len() - 1].abs() > band {
        return None;
    }
    let last_out = x[from..].iter().rposition(|v| v.abs() > band);
    Some(last_out.map_or(0.0, |k| (k + 1) as f64 * dt))
}

/// Static tyre load `(ms + mus) g` \[N\].
pub fn static_tire_load(vehicle: &Vehicle) -> f64 {
    (vehicle.ms() + vehicle.mus()) * STANDARD_GRAVITY
}

/// Tyre load `(ms + mus) g − kt y` \[N\] for the tyre deflection `y = xus −
/// r` \[m\] from static equilibrium (module doc).
pub fn tire_load(vehicle: &Vehicle, tire_deflection: f64) -> f64 {
    static_tire_load(vehicle) - vehicle.kt() * tire_deflection
}

/// The response to one event, over a window of a simulation history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventResponse {
    /// Peak |sprung acceleration| \[m/s²\].
    pub peak_sprung_accel: f64,
    /// Peak |suspension deflection| (stroke) \[m\].
    pub peak_stroke: f64,
    /// Minimum tyre load \[N\] (negative: the linear tyre pulls, i.e. lift-off).
    pub min_tire_load: f64,
    /// Samples with a tyre load below zero.
    pub lift_off_samples: usize,
    /// Settling time of the sprung acceleration after the event \[s\]
    /// ([`settling_time`]); `None` if it has not settled by the window's end.
    pub accel_settling: Option<f64>,
    /// Settling time of the stroke after the event \[s\].
    pub stroke_settling: Option<f64>,
}

impl EventResponse {
    /// Evaluates `history` over the samples `start..stop`, the event ending
    /// at sample `event_end` (`start <= event_end <= stop`), settling band
    /// `fraction` of each signal's peak in the window (in (0, 1)).
    pub fn new(
        vehicle: &Vehicle,
        history: &History,
        start: usize,
        event_end: usize,
        stop: usize,
        fraction: f64,
    ) -> Result<Self, ModelError> {
        within(
            "settling band",
            "settling_fraction",
            fraction,
            "",
            1e-6,
            0.999_999,
        )?;
        let n = history.sprung_accel.len();
        if !(start < stop && stop <= n && (start..=stop).contains(&event_end)) {
            return Err(ModelError {
                quantity: "event window end",
                symbol: "stop",
                value: stop as f64,
                unit: "samples",
                allowed: format!(
                    "a window start < stop <= {n} containing the event end {event_end} (start {start})"
                ),
            });
        }
        let acc = &history.sprung_accel[start..stop];
        let z = &history.suspension_deflection[start..stop];
        let y = &history.tire_deflection[start..stop];
        let peak = |x: &[f64]| x.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
        let loads = y.iter().map(|&yi| tire_load(vehicle, yi));
        Ok(Self {
            peak_sprung_accel: peak(acc),
            peak_stroke: peak(z),
            min_tire_load: loads.clone().fold(f64::INFINITY, f64::min),
            lift_off_samples: loads.filter(|f| *f < 0.0).count(),
            accel_settling: settling_time(acc, history.dt, event_end - start, fraction),
            stroke_settling: settling_time(z, history.dt, event_end - start, fraction),
        })
    }
}

/// The shock metrics of one part of a run, in the order of
/// [`part_shock`], with units: VDV and MTVV of the weighted sprung
/// acceleration `a_w`, their ratios to its RMS, the §6.3.3 decision
/// (`1` when `MTVV/a_w > 1.5` or `VDV/(a_w T^¼) > 1.75`: the RMS alone
/// underestimates the severity), peak |sprung acceleration| (unweighted),
/// peak |stroke| and the minimum tyre load `(ms + mus) g − kt max y`
/// (negative: lift-off in the linear model).
pub const PART_SHOCK_METRICS: [(&str, &str); 8] = [
    ("vdv", "m/s^1.75"),
    ("mtvv", "m/s²"),
    ("mtvv_ratio", "1"),
    ("vdv_ratio", "1"),
    ("rms_insufficient", "flag"),
    ("peak_sprung_accel", "m/s²"),
    ("peak_stroke", "m"),
    ("min_tire_load", "N"),
];

/// The settling metric of an event part, with its unit: the
/// [`settling_time`] of the sprung acceleration after the event's end,
/// band [`SETTLING_FRACTION`] of its peak in the part; NaN when it has not
/// settled by the part's end.
pub const SETTLING_METRIC: (&str, &str) = ("settling_time_s", "s");

/// The settling band of [`SETTLING_METRIC`]: 5 % of the peak.
pub const SETTLING_FRACTION: f64 = 0.05;

/// The [`PART_SHOCK_METRICS`] of one part: `a_w` its weighted sprung
/// acceleration \[m/s²\], `accel`, `stroke`, `tire_deflection` its sprung
/// acceleration \[m/s²\], suspension and tyre deflections \[m\] (equal
/// lengths, at least one sample), step `dt` \[s\].
pub fn part_shock(
    vehicle: &Vehicle,
    a_w: &[f64],
    accel: &[f64],
    stroke: &[f64],
    tire_deflection: &[f64],
    dt: f64,
) -> Result<[f64; 8], ModelError> {
    let m = ShockMetrics::new(a_w, dt)?;
    let peak = |x: &[f64]| x.iter().fold(0.0, |p: f64, v| p.max(v.abs()));
    let min_load = tire_deflection
        .iter()
        .map(|&y| tire_load(vehicle, y))
        .fold(f64::INFINITY, f64::min);
    Ok([
        m.vdv,
        m.mtvv,
        m.mtvv_ratio(),
        m.vdv_ratio(),
        if m.rms_is_sufficient() { 0.0 } else { 1.0 },
        peak(accel),
        peak(stroke),
        min_load,
    ])
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{SQRT_2, TAU};

    fn sine(a: f64, f: f64, secs: f64, dt: f64) -> Vec<f64> {
        let n = (secs / dt).round() as usize;
        (0..n)
            .map(|i| a * (TAU * f * i as f64 * dt).sin())
            .collect()
    }

    /// A pure sine, A = 0.7 m/s², 2 Hz, 10 s at 1 kHz (whole periods in the
    /// record and in every 1 s window): RMS = A/√2, VDV = A (3T/8)^¼ and
    /// MTVV = A/√2 exactly (to 1e-12 relative: the rectangle sums of sin²
    /// and sin⁴ over whole periods are exact); ratios 1 and √2 (3/8)^¼,
    /// crest factor √2; RMS sufficient.
    #[test]
    fn sine_metrics_are_exact() {
        let (a, t) = (0.7, 10.0);
        let x = sine(a, 2.0, t, 1e-3);
        let m = ShockMetrics::new(&x, 1e-3).unwrap();
        let close = |u: f64, v: f64| (u / v - 1.0).abs() < 1e-12;
        assert!(close(m.rms, a / SQRT_2), "{}", m.rms);
        assert!(close(m.vdv, a * (3.0 * t / 8.0).powf(0.25)), "{}", m.vdv);
        assert!(close(m.mtvv, a / SQRT_2), "{}", m.mtvv);
        assert!(close(m.mtvv_ratio(), 1.0));
        assert!(close(m.vdv_ratio(), SQRT_2 * 0.375f64.powf(0.25)));
        assert!((m.crest_factor() - SQRT_2).abs() < 1e-6);
        assert!(m.rms_is_sufficient());
    }

    /// A sine whose period does not divide the window (1.25 Hz: 1.25
    /// periods per second): the running mean square is
    /// `A²/2 [1 − cos(ω(2t0 − τ)) sin(ωτ)/(ωτ)]`, so
    /// `MTVV = (A/√2) sqrt(1 + |sin ωτ|/(ωτ))` = 1.0618 A/√2; within 1e-5
    /// (the sampled window and t0 grid, O((ω dt)²)).
    #[test]
    fn mtvv_of_a_non_commensurate_sine() {
        let (a, f) = (1.3, 1.25);
        let x = sine(a, f, 20.0, 1e-3);
        let wt = TAU * f * MTVV_TAU;
        let exact = a / SQRT_2 * (1.0 + wt.sin().abs() / wt).sqrt();
        let got = mtvv(&x, 1e-3);
        assert!((got / exact - 1.0).abs() < 1e-5, "{got} vs {exact}");
    }

    /// Exponential running RMS (τ = 1 s) of a steady sine: its mean square
    /// settles to `A²/2 [1 − Re(e^{2jωt}/(1 + 2jωτ))]`, maximum
    /// `A²/2 (1 + 1/sqrt(1 + 4ω²τ²))`; within 1e-3 after 10 τ. A constant
    /// input reaches its level within e^-10.
    #[test]
    fn exponential_running_rms() {
        let (a, f, dt) = (1.0, 0.5, 1e-3);
        let x = sine(a, f, 30.0, dt);
        let r = running_rms_exponential(&x, dt, 1.0);
        let w = TAU * f;
        let exact = (0.5 * a * a * (1.0 + 1.0 / (1.0 + 4.0 * w * w).sqrt())).sqrt();
        let got = r[10_000..].iter().fold(0.0f64, |m, v| m.max(*v));
        assert!((got / exact - 1.0).abs() < 1e-3, "{got} vs {exact}");
        let c = running_rms_exponential(&vec![2.0; 10_000], dt, 1.0);
        assert!((c[c.len() - 1] - 2.0).abs() < 2.0 * (-10.0f64).exp());
    }

    /// A half-sine shock (peak 5 m/s², 0.1 s) in 20 s of quiet (a 0.05
    /// m/s² sine at 2 Hz): VDV⁴ adds the shock's A⁴·3D/8 to the sine's
    /// exactly (1e-9), and both ratios exceed the §6.3.3 limits — the RMS
    /// is not enough; the crest factor exceeds 9.
    #[test]
    fn a_shock_trips_the_ratios() {
        let dt = 1e-3;
        let mut x = sine(0.05, 2.0, 20.0, dt);
        let (peak, d) = (5.0, 0.1);
        let quiet = vdv(&x, dt).powi(4);
        let n0 = 10_000;
        for i in 0..(d / dt) as usize {
            x[n0 + i] += peak * (std::f64::consts::PI * i as f64 * dt / d).sin();
        }
        let m = ShockMetrics::new(&x, dt).unwrap();
        // Cross terms with the sine integrate to (nearly) zero only in
        // sum; compute the expected VDV⁴ exactly from the samples instead
        // of dropping them, and check the pure-shock part analytically.
        let shock: Vec<f64> = (0..(d / dt) as usize)
            .map(|i| peak * (std::f64::consts::PI * i as f64 * dt / d).sin())
            .collect();
        assert!((vdv(&shock, dt).powi(4) / (peak.powi(4) * 3.0 * d / 8.0) - 1.0).abs() < 1e-9);
        assert!(m.vdv.powi(4) > quiet + 0.9 * peak.powi(4) * 3.0 * d / 8.0);
        assert!(m.mtvv_ratio() > MTVV_RATIO_LIMIT, "{}", m.mtvv_ratio());
        assert!(m.vdv_ratio() > VDV_RATIO_LIMIT, "{}", m.vdv_ratio());
        assert!(m.crest_factor() > CREST_FACTOR_LIMIT);
        assert!(!m.rms_is_sufficient());
    }

    /// Settling of `x = P e^{−t/τ}` after the event end: the 5 % band is
    /// reached at `τ ln 20`, to one step; a damped cosine settles once its
    /// envelope is inside the band, no later; a record that ends outside
    /// the band gives `None`.
    #[test]
    fn settling_time_of_constructed_signals() {
        let (dt, tau, from) = (1e-3, 0.4, 300);
        let x: Vec<f64> = (0..5000)
            .map(|n| {
                if n < from {
                    0.0
                } else {
                    2.0 * (-((n - from) as f64) * dt / tau).exp()
                }
            })
            .collect();
        let t = settling_time(&x, dt, from, 0.05).unwrap();
        assert!((t - tau * 20f64.ln()).abs() <= dt, "{t}");
        let (zeta_w, wd) = (1.5, TAU * 1.2);
        let y: Vec<f64> = (0..8000)
            .map(|n| (-zeta_w * n as f64 * dt).exp() * (wd * n as f64 * dt).cos())
            .collect();
        let t = settling_time(&y, dt, 0, 0.05).unwrap();
        assert!(t <= 20f64.ln() / zeta_w + dt && t > 1.0, "{t}");
        assert_eq!(settling_time(&x[..from + 500], dt, from, 0.05), None);
        assert_eq!(settling_time(&[0.0; 10], dt, 0, 0.05), Some(0.0));
    }

    /// Event response on a constructed history: peaks, the minimum tyre
    /// load `(ms + mus) g − kt max(y)` exactly, and the lift-off count (the
    /// samples where `kt y` exceeds the static load).
    #[test]
    fn event_response_of_a_constructed_history() {
        let v = Vehicle::new(500.0, 50.0, 200e3).unwrap();
        let fs = static_tire_load(&v);
        assert!((fs - 550.0 * 9.80665).abs() < 1e-9);
        let dt = 1e-3;
        let n = 2000;
        let t = |i: usize| i as f64 * dt;
        let y_peak = 1.5 * fs / 200e3; // lifts off where y > fs/kt
        let h = History {
            dt,
            sprung_accel: (0..n).map(|i| -3.0 * (TAU * t(i)).sin()).collect(),
            unsprung_accel: vec![0.0; n],
            suspension_deflection: (0..n).map(|i| 0.04 * (TAU * t(i)).cos()).collect(),
            tire_deflection: (0..n).map(|i| y_peak * (TAU * 0.5 * t(i)).sin()).collect(),
            state: vec![0; n],
            ks: vec![0.0; n],
        };
        let r = EventResponse::new(&v, &h, 0, 1000, n, 0.05).unwrap();
        assert!((r.peak_sprung_accel - 3.0).abs() < 1e-9);
        assert!((r.peak_stroke - 0.04).abs() < 1e-12);
        let y_max = h.tire_deflection.iter().fold(f64::MIN, |m, y| m.max(*y));
        assert_eq!(r.min_tire_load, fs - 200e3 * y_max);
        let expect = h
            .tire_deflection
            .iter()
            .filter(|y| 200e3 * **y > fs)
            .count();
        assert_eq!(r.lift_off_samples, expect);
        // sin(πt) > 2/3 on (π − 2 arcsin(2/3))/π = 53.5 % of the first second
        assert!(expect > 525 && expect < 545, "{expect}");
        // a steady sine never settles: its last sample outside the 5 % band
        // (|sin| > 0.05) is 0.05/(2π) s before the window's end
        let t = r.accel_settling.unwrap();
        assert!((t - (1.0 - 0.05 / TAU)).abs() < 2.0 * dt, "{t}");
        assert!(EventResponse::new(&v, &h, 0, 1000, n + 1, 0.05).is_err());
        assert_eq!(
            EventResponse::new(&v, &h, 0, 10, n, 0.0)
                .unwrap_err()
                .symbol,
            "settling_fraction"
        );
    }

    /// `part_shock` against its parts, evaluated separately: a sine of
    /// amplitude 2 m/s² over 4 whole periods gives VDV = A (3T/8)^¼ and
    /// MTVV = A/√2 exactly (rectangle sums over whole periods), ratios 1
    /// and √2 (3/8)^¼, so the RMS suffices (flag 0); one spike in a quiet
    /// record sets the flag.
    #[test]
    fn part_shock_of_a_sine_and_a_spike() {
        let v = Vehicle::new(500.0, 50.0, 200e3).unwrap();
        let dt = 1e-3;
        let n = 4000;
        let a: Vec<f64> = (0..n).map(|i| 2.0 * (TAU * i as f64 * dt).sin()).collect();
        let y: Vec<f64> = (0..n).map(|i| 1e-3 * (i as f64 / n as f64)).collect();
        let m = part_shock(&v, &a, &a, &y, &y, dt).unwrap();
        assert!((m[0] - 2.0 * (3.0 * 4.0 / 8.0f64).powf(0.25)).abs() < 1e-9);
        assert!((m[1] - 2.0 / 2f64.sqrt()).abs() < 1e-9);
        assert!((m[2] - 1.0).abs() < 1e-9);
        assert!((m[3] - 2f64.sqrt() * 0.375f64.powf(0.25)).abs() < 1e-9);
        assert_eq!(m[4], 0.0);
        assert!((m[5] - 2.0).abs() < 1e-9);
        assert_eq!(m[6], y[n - 1]);
        assert_eq!(m[7], static_tire_load(&v) - 200e3 * y[n - 1]);
        let mut spike = vec![0.01; n];
        spike[2000] = 10.0;
        assert_eq!(part_shock(&v, &spike, &spike, &y, &y, dt).unwrap()[4], 1.0);
    }
}
