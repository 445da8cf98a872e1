//! Hardware between a control law and the car: the damper's bandwidth, the
//! sensors and the estimation of the velocities a law needs, and the
//! control rate.
//!
//! **Damper.** A real controllable damper does not reach a commanded
//! coefficient at once. [`Damper`] gives the coefficient a first-order lag
//! with time constant `τ` \[s\] (`τ = 0`: ideal; a bandwidth `f_b` \[Hz\]
//! gives `τ = 1/(2π f_b)`):
//!
//! ```text
//! τ ċ = c_cmd - c           (c_cmd held between control samples)
//! c[n+1] = c_cmd + (c[n] - c_cmd)·e^{-h/τ}                    (exact)
//! c̄[n]  = c_cmd + (c[n] - c_cmd)·(τ/h)(1 - e^{-h/τ})          (mean over the step)
//! ```
//!
//! The step's mean `c̄` drives the force-input path; the force stays
//! `c·ż_def`, so a lagging damper still only dissipates (a lag on the
//! force instead could push). The lag acts on coefficients only: a
//! prescribed force (check-only laws) is applied as commanded. Once `c` is
//! within 1e-6 N·s/m of a design command's own `cs`, it snaps to it and
//! the exact design path resumes.
//!
//! **Sensors** ([`Sensors`]), read once per control sample: a body and a
//! wheel accelerometer and a stroke sensor, each `measured = true + bias +
//! σ·w`, `w` standard-normal white noise (Box–Muller on a ChaCha8 stream
//! seeded by `seed`; three draws per sample, body, wheel, stroke, whenever
//! any channel is noisy). Velocities are either the model's true state
//! ([`VelocityEstimate::Ideal`]) or estimated causally at the control
//! period `T` ([`VelocityEstimate::Filtered`]):
//!
//! ```text
//! body, wheel velocity: leaky integration of the accelerometer, 1/(s + ω_L),
//!     bilinear (trapezoidal) form, ω_L = 2π f_leak:
//!     v[k] = ((1 - ω_L T/2) v[k-1] + (T/2)(a[k] + a[k-1])) / (1 + ω_L T/2)
//! stroke rate: backward difference of the stroke sensor, low-passed at
//!     ω_d = 2π f_d (backward Euler of ω_d s/(s + ω_d); pure difference without f_d):
//!     ż[k] = (ż[k-1] + ω_d (z[k] - z[k-1])) / (1 + ω_d T)
//! ```
//!
//! No sensor measures the tire deflection: with ideal sensors the law gets
//! the true value (an ideal state observer), with estimated velocities NaN.
//!
//! The leak removes the drift a bias would cause (a bias `b` settles at
//! `b/ω_L`) at the cost of phase lead below `f_leak`. The estimators start
//! from the true values at `t = 0` (the car starts in its stationary state;
//! the estimator is taken as settled with it).
//!
//! **No algebraic loop.** The closed loop reads the sensors at sample `n`
//! from the signals computed with the command that was in force over the
//! step ending at `n` (see [`crate::plant`]), and the law's command applies
//! from `n` on: a law never sees the acceleration it is about to cause.

use crate::error::{ModelError, non_negative, positive};
use crate::plant::QuarterSignals;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// What a law ([`crate::laws::Law`]) sees at one control sample: the sensor readings and the
/// velocity estimates of [`crate::hardware`] (the true signals with ideal
/// sensors).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Measured {
    /// Body acceleration `z̈_s` \[m/s²\] (body accelerometer).
    pub body_accel: f64,
    /// Wheel acceleration `z̈_us` \[m/s²\] (wheel accelerometer).
    pub wheel_accel: f64,
    /// Stroke `z_def = z_s - z_us` \[m\] (stroke sensor).
    pub stroke: f64,
    /// Body velocity `ż_s` \[m/s\].
    pub body_vel: f64,
    /// Wheel velocity `ż_us` \[m/s\].
    pub wheel_vel: f64,
    /// Stroke rate `ż_def` \[m/s\].
    pub stroke_vel: f64,
    /// Tire deflection `y = z_us - r` \[m\] from an ideal state observer
    /// (ideal sensors); NaN when the velocities are estimated, since no
    /// sensor measures it.
    pub tire_deflection: f64,
}

impl Measured {
    /// What exact sensors and an ideal observer read from `s`, with the body
    /// acceleration `body_accel` \[m/s²\] (the quarter car forms it from
    /// the suspension force, a car's corner reads its body point's).
    #[inline(always)]
    pub fn exact(s: &QuarterSignals, body_accel: f64) -> Measured {
        Measured {
            body_accel,
            wheel_accel: s.outputs.unsprung_accel,
            stroke: s.outputs.suspension_deflection,
            body_vel: s.body_vel,
            wheel_vel: s.wheel_vel,
            stroke_vel: s.body_vel - s.wheel_vel,
            tire_deflection: s.outputs.tire_deflection,
        }
    }
}

/// Longest damper time constant accepted \[s\].
pub const MAX_DAMPER_LAG_S: f64 = 10.0;

/// The controllable damper's dynamics: a first-order lag on its
/// coefficient (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Damper {
    time_constant_s: f64,
}

impl Damper {
    /// An ideal damper: the commanded coefficient holds at once.
    pub const IDEAL: Damper = Damper {
        time_constant_s: 0.0,
    };

    /// A damper with lag time constant `τ` \[s\], `0 <= τ <= 10` (0: ideal).
    pub fn new(time_constant_s: f64) -> Result<Self, ModelError> {
        let t = non_negative(
            "damper time constant",
            "damper.time_constant_s",
            time_constant_s,
            "s",
        )?;
        if t > MAX_DAMPER_LAG_S {
            return Err(ModelError {
                quantity: "damper time constant",
                symbol: "damper.time_constant_s",
                value: t,
                unit: "s",
                allowed: format!("a finite number in [0, {MAX_DAMPER_LAG_S}]"),
            });
        }
        Ok(Self { time_constant_s: t })
    }

    /// A damper of bandwidth `f_b` \[Hz\] (> 0): `τ = 1/(2π f_b)`.
    pub fn from_bandwidth_hz(f_b: f64) -> Result<Self, ModelError> {
        let f = positive("damper bandwidth", "damper.bandwidth_hz", f_b, "Hz")?;
        Self::new(1.0 / (TAU * f))
    }

    /// The lag time constant \[s\] (0: ideal).
    pub fn time_constant_s(&self) -> f64 {
        self.time_constant_s
    }

    /// Whether the damper is ideal.
    pub fn is_ideal(&self) -> bool {
        self.time_constant_s == 0.0
    }

    /// The per-step factors `(e^{-h/τ}, (τ/h)(1 - e^{-h/τ}))` of the exact
    /// lag at step `h` \[s\] (module doc); `(0, 0)` when ideal.
    pub fn step_factors(&self, h: f64) -> (f64, f64) {
        if self.is_ideal() {
            return (0.0, 0.0);
        }
        let x = h / self.time_constant_s;
        let e = (-x).exp();
        // (1 - e^{-x})/x without cancellation for small x.
        let mean = -(-x).exp_m1() / x;
        (e, mean)
    }
}

/// One sensor channel: additive white noise and a constant bias.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Channel {
    /// Standard deviation of the white noise per sample (unit of the
    /// channel), >= 0.
    pub noise_rms: f64,
    /// Constant bias (unit of the channel).
    pub bias: f64,
}

impl Default for Channel {
    fn default() -> Self {
        Self::EXACT
    }
}

impl Channel {
    /// No noise, no bias.
    pub const EXACT: Channel = Channel {
        noise_rms: 0.0,
        bias: 0.0,
    };

    fn validate(
        &self,
        name: &'static str,
        bias_name: &'static str,
        unit: &'static str,
    ) -> Result<(), ModelError> {
        non_negative("sensor noise", name, self.noise_rms, unit)?;
        if !self.bias.is_finite() {
            return Err(ModelError {
                quantity: "sensor bias",
                symbol: bias_name,
                value: self.bias,
                unit,
                allowed: "a finite number".into(),
            });
        }
        Ok(())
    }

    fn is_exact(&self) -> bool {
        self.noise_rms == 0.0 && self.bias == 0.0
    }
}

/// How the velocities a law needs are obtained (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum VelocityEstimate {
    /// The model's true body and wheel velocities (an ideal observer).
    Ideal,
    /// Leaky integration of the accelerometers and differentiation of the
    /// stroke sensor.
    Filtered {
        /// Leak corner `f_leak` of the integrators \[Hz\], >= 0 (0: pure
        /// trapezoidal integration, which drifts with any bias).
        leak_hz: f64,
        /// Low-pass corner of the stroke differentiator \[Hz\], > 0; `None`
        /// for the plain backward difference.
        stroke_rate_cutoff_hz: Option<f64>,
    },
}

/// The sensor set of the car (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sensors {
    /// Body accelerometer \[m/s²\].
    pub body_accel: Channel,
    /// Wheel accelerometer \[m/s²\].
    pub wheel_accel: Channel,
    /// Stroke (suspension deflection) sensor \[m\].
    pub stroke: Channel,
    /// Source of the velocities.
    pub velocity: VelocityEstimate,
    /// Seed of the noise stream.
    pub seed: u64,
}

impl Sensors {
    /// Exact sensors and true velocities.
    pub const IDEAL: Sensors = Sensors {
        body_accel: Channel::EXACT,
        wheel_accel: Channel::EXACT,
        stroke: Channel::EXACT,
        velocity: VelocityEstimate::Ideal,
        seed: 0,
    };

    /// Validates every channel and the estimator corners.
    pub fn validate(&self) -> Result<(), ModelError> {
        self.body_accel.validate(
            "sensors.body_accel.noise_rms",
            "sensors.body_accel.bias",
            "m/s^2",
        )?;
        self.wheel_accel.validate(
            "sensors.wheel_accel.noise_rms",
            "sensors.wheel_accel.bias",
            "m/s^2",
        )?;
        self.stroke
            .validate("sensors.stroke.noise_rms", "sensors.stroke.bias", "m")?;
        if let VelocityEstimate::Filtered {
            leak_hz,
            stroke_rate_cutoff_hz,
        } = self.velocity
        {
            non_negative("integrator leak corner", "sensors.leak_hz", leak_hz, "Hz")?;
            if let Some(f) = stroke_rate_cutoff_hz {
                positive(
                    "stroke differentiator corner",
                    "sensors.stroke_rate_cutoff_hz",
                    f,
                    "Hz",
                )?;
            }
        }
        Ok(())
    }

    /// Whether the law sees the true signals (no noise, no bias, true
    /// velocities).
    pub fn is_ideal(&self) -> bool {
        self.velocity == VelocityEstimate::Ideal
            && self.body_accel.is_exact()
            && self.wheel_accel.is_exact()
            && self.stroke.is_exact()
    }
}

/// Everything between law and car for one run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Hardware {
    /// The damper's dynamics.
    pub damper: Damper,
    /// The sensors.
    pub sensors: Sensors,
    /// Control rate \[Hz\]; `None` runs the law at every simulation step.
    /// Its period must be a whole number of steps.
    pub control_rate_hz: Option<f64>,
}

impl Hardware {
    /// Ideal damper and sensors, the law at every step.
    pub const IDEAL: Hardware = Hardware {
        damper: Damper::IDEAL,
        sensors: Sensors::IDEAL,
        control_rate_hz: None,
    };

    /// The number of simulation steps `dt` \[s\] per control sample: the
    /// control period `1/f_c` must be a whole number (within 1e-6) of steps,
    /// at least one.
    pub fn decimation(&self, dt: f64) -> Result<usize, ModelError> {
        let Some(rate) = self.control_rate_hz else {
            return Ok(1);
        };
        let rate = positive("control rate", "control_rate_hz", rate, "Hz")?;
        let ratio = 1.0 / (rate * dt);
        let k = ratio.round();
        if k < 1.0 || (ratio - k).abs() > 1e-6 * k {
            return Err(ModelError {
                quantity: "control rate",
                symbol: "control_rate_hz",
                value: rate,
                unit: "Hz",
                allowed: format!(
                    "the simulation rate {} Hz divided by a whole number",
                    1.0 / dt
                ),
            });
        }
        Ok(k as usize)
    }
}

/// Standard-normal draws by the Box–Muller transform, two per pair of
/// uniforms.
#[derive(Debug, Clone)]
struct Gaussian {
    rng: ChaCha8Rng,
    spare: Option<f64>,
}

impl Gaussian {
    fn new(seed: u64) -> Self {
        Self {
            rng: ChaCha8Rng::seed_from_u64(seed),
            spare: None,
        }
    }
    fn draw(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        // u1 in (0, 1] so ln u1 is finite.
        let u1 = 1.0 - self.rng.random::<f64>();
        let u2 = self.rng.random::<f64>();
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (TAU * u2).sin_cos();
        self.spare = Some(r * s);
        r * c
    }
}

/// The sensors and estimators of one run, at the control period `T`.
#[derive(Debug, Clone)]
pub struct SensorSuite {
    spec: Sensors,
    period: f64,
    inv_ms: f64,
    noise: Option<Gaussian>,
    started: bool,
    last: Measured,
}

impl SensorSuite {
    /// Sensors `spec` read every `period` \[s\] on a car of sprung mass
    /// `ms` \[kg\].
    pub fn new(spec: Sensors, period: f64, ms: f64) -> Result<Self, ModelError> {
        spec.validate()?;
        positive("control period", "control_period", period, "s")?;
        let ms = positive("sprung mass", "ms", ms, "kg")?;
        let noisy = spec.body_accel.noise_rms > 0.0
            || spec.wheel_accel.noise_rms > 0.0
            || spec.stroke.noise_rms > 0.0;
        Ok(Self {
            spec,
            period,
            inv_ms: 1.0 / ms,
            noise: noisy.then(|| Gaussian::new(spec.seed)),
            started: false,
            last: Measured::default(),
        })
    }

    /// The true signals as an ideal sensor set and state observer read
    /// them. The body acceleration is formed as `f · (1/ms)`, within one
    /// rounding of `outputs.sprung_accel = f / ms`: a division less on the
    /// control loop's critical path (the wheel acceleration is the
    /// simulator's own value, so the lookup table sees exactly what the
    /// thesis simulator gives it).
    #[inline(always)]
    pub fn ideal(&self, s: &QuarterSignals) -> Measured {
        Measured::exact(s, s.suspension_force * self.inv_ms)
    }

    /// Reads the sensors at one control sample (module doc for the
    /// estimators).
    pub fn read(&mut self, s: &QuarterSignals) -> Measured {
        let truth = self.ideal(s);
        self.measure(truth)
    }

    /// Reads the sensors on the true values `truth` (a corner of a
    /// multi-corner car, whose body-point acceleration is not a force over
    /// one mass): noise, bias and velocity estimates as [`SensorSuite::read`].
    pub fn measure(&mut self, truth: Measured) -> Measured {
        let (wb, ww, wz) = match &mut self.noise {
            Some(g) => (g.draw(), g.draw(), g.draw()),
            None => (0.0, 0.0, 0.0),
        };
        let sp = &self.spec;
        let mut m = Measured {
            body_accel: truth.body_accel + sp.body_accel.bias + sp.body_accel.noise_rms * wb,
            wheel_accel: truth.wheel_accel + sp.wheel_accel.bias + sp.wheel_accel.noise_rms * ww,
            stroke: truth.stroke + sp.stroke.bias + sp.stroke.noise_rms * wz,
            ..truth
        };
        if let VelocityEstimate::Filtered {
            leak_hz,
            stroke_rate_cutoff_hz,
        } = sp.velocity
        {
            // No sensor measures the tire deflection.
            m.tire_deflection = f64::NAN;
            if self.started {
                let t = self.period;
                let wl = TAU * leak_hz;
                let (p, q) = (1.0 - 0.5 * wl * t, 1.0 / (1.0 + 0.5 * wl * t));
                let l = &self.last;
                m.body_vel = (p * l.body_vel + 0.5 * t * (m.body_accel + l.body_accel)) * q;
                m.wheel_vel = (p * l.wheel_vel + 0.5 * t * (m.wheel_accel + l.wheel_accel)) * q;
                let dz = m.stroke - l.stroke;
                m.stroke_vel = match stroke_rate_cutoff_hz {
                    None => dz / t,
                    Some(f) => {
                        let wd = TAU * f;
                        (l.stroke_vel + wd * dz) / (1.0 + wd * t)
                    }
                };
            }
            // The first sample keeps the true velocities (module doc).
        }
        self.started = true;
        self.last = m;
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::Outputs;

    fn signals(a_s: f64, a_us: f64, z: f64, vs: f64, vus: f64) -> QuarterSignals {
        QuarterSignals {
            outputs: Outputs {
                sprung_accel: a_s,
                unsprung_accel: a_us,
                suspension_deflection: z,
                tire_deflection: 0.0,
            },
            body_vel: vs,
            wheel_vel: vus,
            damper_force: 0.0,
            suspension_force: a_s,
        }
    }

    /// The lag factors against the closed form: after one step the
    /// coefficient has moved by `1 - e^{-h/τ}` of the gap, and the step mean
    /// is the integral of the exponential (midpoint quadrature with 10⁵
    /// panels, 1e-9 relative).
    #[test]
    fn damper_lag_factors() {
        let d = Damper::from_bandwidth_hz(10.0).unwrap();
        let tau = 1.0 / (TAU * 10.0);
        assert!((d.time_constant_s() - tau).abs() < 1e-15);
        let h = 1e-3;
        let (e, mean) = d.step_factors(h);
        assert!((e - (-h / tau).exp()).abs() < 1e-15);
        let n = 100_000;
        let q: f64 = (0..n)
            .map(|i| (-((i as f64 + 0.5) * h / n as f64) / tau).exp())
            .sum::<f64>()
            / n as f64;
        assert!((mean / q - 1.0).abs() < 1e-9, "{mean} vs {q}");
        assert_eq!(Damper::IDEAL.step_factors(h), (0.0, 0.0));
        assert_eq!(
            Damper::new(-1.0).unwrap_err().symbol,
            "damper.time_constant_s"
        );
        assert!(Damper::new(11.0).is_err());
        assert!(Damper::from_bandwidth_hz(0.0).is_err());
    }

    /// The leaky integrator on a sinusoidal acceleration `a = ω V cos ωt`
    /// tracks `V sin ωt` with the analog `1/(s + ω_L)` response's gain and
    /// phase, within the bilinear transform's warping (0.2 % at 2 Hz,
    /// T = 1 ms); the stroke difference tracks the stroke rate within
    /// `ωT/2` of phase.
    #[test]
    fn velocity_estimators_track_a_sinusoid() {
        let f = 2.0;
        let w = TAU * f;
        let t = 1e-3;
        let leak = 0.1;
        let spec = Sensors {
            velocity: VelocityEstimate::Filtered {
                leak_hz: leak,
                stroke_rate_cutoff_hz: None,
            },
            ..Sensors::IDEAL
        };
        let mut s = SensorSuite::new(spec, t, 1.0).unwrap();
        let wl = TAU * leak;
        // Analog steady state of 1/(s + ω_L) on a = ω cos ωt: jω/(jω + ω_L) · sin.
        let h = rustfft::num_complex::Complex64::new(0.0, w)
            / rustfft::num_complex::Complex64::new(wl, w);
        let mut worst_v = 0.0f64;
        let mut worst_z = 0.0f64;
        let n = 60_000;
        for k in 0..n {
            let tk = k as f64 * t;
            let sig = signals(w * (w * tk).cos(), 0.0, -(w * tk).cos() / w, 0.0, 0.0);
            let m = s.read(&sig);
            if k > 50_000 {
                let expect = h.norm() * (w * tk + h.arg()).sin();
                worst_v = worst_v.max((m.body_vel - expect).abs());
                worst_z = worst_z.max((m.stroke_vel - (w * tk).sin()).abs());
            }
        }
        assert!(worst_v < 2e-3, "velocity {worst_v}");
        assert!(worst_z < 0.5 * w * t * 1.01, "stroke rate {worst_z}");
    }

    /// Noise is seeded (same seed, same readings; other seed, others) and
    /// has the stated standard deviation (5 % over 20,000 samples); the bias
    /// shifts the mean.
    #[test]
    fn noise_is_seeded_with_its_rms_and_bias() {
        let spec = Sensors {
            body_accel: Channel {
                noise_rms: 0.2,
                bias: 0.05,
            },
            seed: 11,
            ..Sensors::IDEAL
        };
        let read = |seed: u64| {
            let mut s = SensorSuite::new(Sensors { seed, ..spec }, 1e-3, 1.0).unwrap();
            (0..20_000)
                .map(|_| s.read(&signals(0.0, 0.0, 0.0, 0.0, 0.0)).body_accel)
                .collect::<Vec<_>>()
        };
        let (a, b, c) = (read(11), read(11), read(12));
        assert_eq!(a, b);
        assert_ne!(a, c);
        let mean = a.iter().sum::<f64>() / a.len() as f64;
        let sd = (a.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / a.len() as f64).sqrt();
        assert!((mean - 0.05).abs() < 0.01, "mean {mean}");
        assert!((sd / 0.2 - 1.0).abs() < 0.05, "sd {sd}");
        assert!(!spec.is_ideal() && Sensors::IDEAL.is_ideal());
    }

    #[test]
    fn control_rate_must_divide_the_step_rate() {
        let hw = |r| Hardware {
            control_rate_hz: Some(r),
            ..Hardware::IDEAL
        };
        assert_eq!(hw(1000.0).decimation(0.5e-3).unwrap(), 2);
        assert_eq!(Hardware::IDEAL.decimation(0.5e-3).unwrap(), 1);
        assert_eq!(
            hw(300.0).decimation(0.5e-3).unwrap_err().symbol,
            "control_rate_hz"
        );
        assert!(hw(4000.0).decimation(0.5e-3).is_err());
        assert!(hw(-1.0).decimation(0.5e-3).is_err());
    }
}
