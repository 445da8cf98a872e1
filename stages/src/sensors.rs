//! The unsprung accelerometer as a real part: sample rate, white noise,
//! bias, quantisation with saturation and a dropout, all seeded.
//!
//! **Signal chain**, per output sample `k` taken at simulation sample
//! `n = k d` (time `t = n dt`):
//!
//! ```text
//! a_k  = u(n dt)                          point sample, no anti-alias filter
//! b_k  = a_k + bias + σ ξ_k               ξ_k ~ N(0, 1), one per output sample
//! c_k  = q · clamp(round(b_k / q), -2^(B-1), 2^(B-1) - 1)   (if quantised)
//! y_k  = c_k                              outside the dropout window
//!      = y_(last before the window)       inside it, mode `stuck` (0 if none)
//!      = missing                          inside it, mode `missing`
//! ```
//!
//! - **Rate.** The simulation runs at `1/dt` (1 kHz in the thesis); the
//!   sensor keeps every `d`-th sample, `d = (1/dt) / f_s`, which must be an
//!   integer. **No anti-alias filter is applied**: the synthesized roads are
//!   band-limited to the objectives' band (at most 30 Hz, [`crate::road`]),
//!   so at 100 Hz nothing of the road response aliases, and this is how the
//!   thesis' controller reads the signal ([`crate::laws::LookupTableLaw`]
//!   samples it the same way). Sensor noise is generated at the output
//!   rate, i.e. already band-limited to the Nyquist band `[0, f_s/2]`.
//! - **Noise.** Either an RMS `σ` \[m/s²\] or a one-sided noise density `ρ`
//!   \[(m/s²)/√Hz\] as data sheets quote it, converted over the Nyquist band
//!   of the output samples: `σ = ρ √(f_s / 2)`. (A white sequence of
//!   variance `σ²` at rate `f_s` has the one-sided density `2σ²/f_s` on
//!   `[0, f_s/2]`.) Example: 150 µg/√Hz = 1.471e-3 (m/s²)/√Hz gives
//!   `σ` = 0.0104 m/s² at 100 Hz.
//! - **Quantisation.** `B` bits over `±R` \[m/s²\]: step `q = 2R / 2^B`,
//!   mid-tread rounding, two's-complement codes, so the output saturates at
//!   `-R` and `R - q`. For a signal spanning many steps the rounding error
//!   is uniform with variance `q²/12` (Widrow & Kollár, *Quantization Noise*,
//!   2008, ch. 4), which [`Sensor::noise_variance`] includes.
//! - **Dropout.** During `[start, start + duration)` the part either holds
//!   its last output (`stuck`) or delivers nothing (`missing`; estimators
//!   then skip the sample). Noise is drawn for every output sample whether
//!   or not it is delivered, so the noise stream of one seed is the same
//!   with and without a dropout (common random numbers across faults).
//! - **Seeding.** Gaussian deviates by the Box–Muller transform from one
//!   `ChaCha8Rng::seed_from_u64(seed)` stream, two per pair of uniforms,
//!   consumed in output-sample order. The seed is a Monte Carlo variable
//!   like the road seed.

use crate::error::{ModelError, non_negative, positive};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Standard gravity \[m/s²\] (ISO 80000-3), for specifications in g.
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// White measurement noise: none, an RMS, or a noise density (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Noise {
    /// No noise.
    #[default]
    None,
    /// Standard deviation of the noise at the output rate \[m/s²\].
    Rms(f64),
    /// One-sided noise density \[(m/s²)/√Hz\]; `σ = ρ √(f_s/2)`.
    Density(f64),
}

/// A quantiser of `bits` bits over `±range` \[m/s²\] (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Quantiser {
    /// Resolution in bits, 1..=32.
    pub bits: u32,
    /// Full scale `R` \[m/s²\]: the output spans `[-R, R - q]`.
    pub range: f64,
}

impl Quantiser {
    /// Step `q = 2R / 2^B` \[m/s²\].
    pub fn step(&self) -> f64 {
        2.0 * self.range / 2f64.powi(self.bits as i32)
    }

    /// Rounds `x` \[m/s²\] to the nearest code and saturates (module doc).
    pub fn apply(&self, x: f64) -> f64 {
        let q = self.step();
        let half = 2f64.powi(self.bits as i32 - 1);
        (x / q).round().clamp(-half, half - 1.0) * q
    }
}

/// What the part delivers during a dropout.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DropoutMode {
    /// Repeats its last output before the window.
    Stuck,
    /// Delivers no samples.
    Missing,
}

/// A dropout over `[start_s, start_s + duration_s)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Dropout {
    /// Start \[s\] (>= 0).
    pub start_s: f64,
    /// Duration \[s\] (>= 0).
    pub duration_s: f64,
    /// Stuck or missing.
    pub mode: DropoutMode,
}

/// Specification of the unsprung accelerometer (module doc); the default is
/// an ideal part at 100 Hz.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorSpec {
    /// Output rate `f_s` \[Hz\] (100); `1/dt` must be an integer multiple.
    pub sample_rate_hz: f64,
    /// White noise.
    pub noise: Noise,
    /// Constant bias \[m/s²\] (0).
    pub bias: f64,
    /// Optional quantiser.
    pub quantiser: Option<Quantiser>,
    /// Optional dropout.
    pub dropout: Option<Dropout>,
}

impl Default for SensorSpec {
    fn default() -> Self {
        Self {
            sample_rate_hz: 100.0,
            noise: Noise::None,
            bias: 0.0,
            quantiser: None,
            dropout: None,
        }
    }
}

impl SensorSpec {
    /// A realistic MEMS part: `density` µg/√Hz noise, `bias_mg` mg bias,
    /// `bits` bits over `±range_g` g, at 100 Hz (e.g. 150, 10, 16, 16).
    pub fn mems(density_ug: f64, bias_mg: f64, bits: u32, range_g: f64) -> Self {
        Self {
            noise: Noise::Density(density_ug * 1e-6 * STANDARD_GRAVITY),
            bias: bias_mg * 1e-3 * STANDARD_GRAVITY,
            quantiser: Some(Quantiser {
                bits,
                range: range_g * STANDARD_GRAVITY,
            }),
            ..Self::default()
        }
    }

    /// Checks every field (the error names it) and the decimation from a
    /// simulation step `dt` \[s\]; returns the decimation `d`.
    pub fn validate(&self, dt: f64) -> Result<usize, ModelError> {
        positive("simulation time step", "dt", dt, "s")?;
        let fs = positive(
            "sensor sample rate",
            "sensor.sample_rate_hz",
            self.sample_rate_hz,
            "Hz",
        )?;
        let ratio = 1.0 / (dt * fs);
        let d = ratio.round();
        if d < 1.0 || (ratio - d).abs() > 1e-6 * ratio {
            return Err(ModelError {
                quantity: "sensor sample rate",
                symbol: "sensor.sample_rate_hz",
                value: fs,
                unit: "Hz",
                allowed: format!(
                    "the simulation rate {} Hz divided by a whole number",
                    1.0 / dt
                ),
            });
        }
        match self.noise {
            Noise::None => {}
            Noise::Rms(s) => {
                non_negative("sensor noise RMS", "sensor.noise.rms", s, "m/s^2")?;
            }
            Noise::Density(r) => {
                non_negative(
                    "sensor noise density",
                    "sensor.noise.density",
                    r,
                    "(m/s^2)/sqrt(Hz)",
                )?;
            }
        }
        if !self.bias.is_finite() {
            return Err(ModelError {
                quantity: "sensor bias",
                symbol: "sensor.bias",
                value: self.bias,
                unit: "m/s^2",
                allowed: "a finite number".into(),
            });
        }
        if let Some(q) = self.quantiser {
            if !(1..=32).contains(&q.bits) {
                return Err(ModelError {
                    quantity: "quantiser resolution",
                    symbol: "sensor.quantiser.bits",
                    value: q.bits as f64,
                    unit: "bits",
                    allowed: "an integer in [1, 32]".into(),
                });
            }
            positive(
                "quantiser full scale",
                "sensor.quantiser.range",
                q.range,
                "m/s^2",
            )?;
        }
        if let Some(dr) = self.dropout {
            non_negative("dropout start", "sensor.dropout.start_s", dr.start_s, "s")?;
            non_negative(
                "dropout duration",
                "sensor.dropout.duration_s",
                dr.duration_s,
                "s",
            )?;
        }
        Ok(d as usize)
    }

    /// Noise standard deviation at the output rate \[m/s²\]: `σ`, or
    /// `ρ √(f_s/2)` for a density (module doc).
    pub fn noise_sd(&self) -> f64 {
        match self.noise {
            Noise::None => 0.0,
            Noise::Rms(s) => s,
            Noise::Density(r) => r * (0.5 * self.sample_rate_hz).sqrt(),
        }
    }

    /// Variance of the zero-mean measurement error \[m²/s⁴\]: white noise
    /// `σ²` plus, when quantised, `q²/12` (module doc). The bias is not
    /// included.
    pub fn noise_variance(&self) -> f64 {
        let q = self.quantiser.map_or(0.0, |q| q.step());
        self.noise_sd().powi(2) + q * q / 12.0
    }
}

/// One delivered (or missing) output sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reading {
    /// Output sample index `k`.
    pub index: usize,
    /// Time \[s\].
    pub time: f64,
    /// The value \[m/s²\], `None` for a missing sample.
    pub value: Option<f64>,
}

/// A running accelerometer (module doc).
#[derive(Debug, Clone)]
pub struct Sensor {
    spec: SensorSpec,
    dt: f64,
    decimation: usize,
    sigma: f64,
    rng: ChaCha8Rng,
    spare: Option<f64>,
    last: f64,
    next_index: usize,
}

impl Sensor {
    /// Validates `spec` for simulation step `dt` \[s\] and seeds the noise.
    pub fn new(spec: SensorSpec, dt: f64, seed: u64) -> Result<Self, ModelError> {
        let decimation = spec.validate(dt)?;
        Ok(Self {
            spec,
            dt,
            decimation,
            sigma: spec.noise_sd(),
            rng: ChaCha8Rng::seed_from_u64(seed),
            spare: None,
            last: 0.0,
            next_index: 0,
        })
    }

    /// The specification.
    pub fn spec(&self) -> &SensorSpec {
        &self.spec
    }

    /// Output sample period `d dt` \[s\].
    pub fn sample_period(&self) -> f64 {
        self.decimation as f64 * self.dt
    }

    /// Simulation samples per output sample `d`.
    pub fn decimation(&self) -> usize {
        self.decimation
    }

    /// See [`SensorSpec::noise_variance`].
    pub fn noise_variance(&self) -> f64 {
        self.spec.noise_variance()
    }

    /// Standard normal deviate (Box–Muller, pairs cached).
    fn gauss(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        // u1 in (0, 1] so ln(u1) is finite.
        let u1 = 1.0 - self.rng.random::<f64>();
        let u2 = self.rng.random::<f64>();
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (TAU * u2).sin_cos();
        self.spare = Some(r * s);
        r * c
    }

    /// Feeds the true value `x` \[m/s²\] at simulation sample `n`; returns
    /// the reading when `n` is a sampling instant (`n` multiple of `d`).
    /// Call it for every `n` in order (or at least for every sampling
    /// instant, in order).
    pub fn feed(&mut self, n: usize, x: f64) -> Option<Reading> {
        if !n.is_multiple_of(self.decimation) {
            return None;
        }
        let t = n as f64 * self.dt;
        let noise = if self.sigma > 0.0 {
            self.sigma * self.gauss()
        } else {
            0.0
        };
        let mut y = x + self.spec.bias + noise;
        if let Some(q) = self.spec.quantiser {
            y = q.apply(y);
        }
        let index = self.next_index;
        self.next_index += 1;
        let value = match self.spec.dropout {
            Some(d) if t >= d.start_s && t < d.start_s + d.duration_s => match d.mode {
                DropoutMode::Stuck => Some(self.last),
                DropoutMode::Missing => None,
            },
            _ => {
                self.last = y;
                Some(y)
            }
        };
        Some(Reading {
            index,
            time: t,
            value,
        })
    }

    /// Samples a whole history `x` (at step `dt`) through a fresh sensor:
    /// one entry per output sample.
    pub fn measure_series(
        spec: SensorSpec,
        dt: f64,
        seed: u64,
        x: &[f64],
    ) -> Result<Vec<Option<f64>>, ModelError> {
        let mut s = Self::new(spec, dt, seed)?;
        Ok(x.iter()
            .enumerate()
            .filter_map(|(n, &v)| s.feed(n, v).map(|r| r.value))
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err_symbol(spec: SensorSpec) -> &'static str {
        spec.validate(1e-3).unwrap_err().symbol
    }

    /// Every bad field is rejected with its own name.
    #[test]
    fn rejects_bad_fields_by_name() {
        let base = SensorSpec::default();
        assert_eq!(
            err_symbol(SensorSpec {
                noise: Noise::Rms(-0.1),
                ..base
            }),
            "sensor.noise.rms"
        );
        assert_eq!(
            err_symbol(SensorSpec {
                noise: Noise::Density(f64::NAN),
                ..base
            }),
            "sensor.noise.density"
        );
        for bits in [0, 33] {
            let e = SensorSpec {
                quantiser: Some(Quantiser { bits, range: 10.0 }),
                ..base
            }
            .validate(1e-3)
            .unwrap_err();
            assert_eq!(e.symbol, "sensor.quantiser.bits");
            assert!(e.to_string().contains("[1, 32]"), "{e}");
        }
        assert_eq!(
            err_symbol(SensorSpec {
                quantiser: Some(Quantiser {
                    bits: 16,
                    range: 0.0
                }),
                ..base
            }),
            "sensor.quantiser.range"
        );
        // 300 Hz does not divide 1 kHz; 2 kHz is above it.
        for fs in [300.0, 2000.0, -100.0] {
            assert_eq!(
                err_symbol(SensorSpec {
                    sample_rate_hz: fs,
                    ..base
                }),
                "sensor.sample_rate_hz"
            );
        }
        assert_eq!(
            err_symbol(SensorSpec {
                bias: f64::INFINITY,
                ..base
            }),
            "sensor.bias"
        );
        assert_eq!(
            err_symbol(SensorSpec {
                dropout: Some(Dropout {
                    start_s: 1.0,
                    duration_s: -1.0,
                    mode: DropoutMode::Stuck
                }),
                ..base
            }),
            "sensor.dropout.duration_s"
        );
        assert_eq!(base.validate(1e-3).unwrap(), 10);
        assert_eq!(base.validate(2e-3).unwrap(), 5);
    }

    /// The density conversion `σ = ρ √(f_s/2)` against the sample standard
    /// deviation of 200,000 noise samples (relative standard error of a
    /// sample sd: 1/√(2N) = 0.16 %; tolerance 1 %), zero mean within 4
    /// standard errors, and the bias added exactly.
    #[test]
    fn noise_density_and_bias() {
        let spec = SensorSpec {
            noise: Noise::Density(150e-6 * STANDARD_GRAVITY),
            bias: 0.1,
            ..SensorSpec::default()
        };
        let sigma = 150e-6 * STANDARD_GRAVITY * 50f64.sqrt();
        assert!((spec.noise_sd() / sigma - 1.0).abs() < 1e-15);
        assert!((sigma - 0.0104).abs() < 1e-4, "{sigma}");
        let n = 200_000;
        let y = Sensor::measure_series(spec, 1e-3, 5, &vec![0.0; 10 * n]).unwrap();
        assert_eq!(y.len(), n);
        let v: Vec<f64> = y.iter().map(|v| v.unwrap() - 0.1).collect();
        let mean = v.iter().sum::<f64>() / n as f64;
        let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
        assert!(mean.abs() < 4.0 * sigma / (n as f64).sqrt(), "{mean}");
        assert!((sd / sigma - 1.0).abs() < 0.01, "{sd} vs {sigma}");
        // Lag-1 correlation of white noise: |r1| < 4/√N.
        let r1 = v.windows(2).map(|w| w[0] * w[1]).sum::<f64>() / (n as f64 * sd * sd);
        assert!(r1.abs() < 4.0 / (n as f64).sqrt(), "{r1}");
    }

    /// Quantiser: codes, saturation at `-R` and `R - q`, and the rounding
    /// error of a slow ramp over many steps has variance `q²/12` (2 %).
    #[test]
    fn quantiser_rounds_saturates_and_has_q2_over_12() {
        let q = Quantiser {
            bits: 16,
            range: 16.0 * STANDARD_GRAVITY,
        };
        let step = q.step();
        assert!((step - 2.0 * 16.0 * STANDARD_GRAVITY / 65536.0).abs() < 1e-18);
        assert_eq!(q.apply(0.3 * step), 0.0);
        assert_eq!(q.apply(0.7 * step), step);
        assert_eq!(q.apply(-2.6 * step), -3.0 * step);
        assert_eq!(q.apply(1e6), 32767.0 * step);
        assert_eq!(q.apply(-1e6), -32768.0 * step);
        assert!((q.apply(-1e6) + q.range).abs() < 1e-12);
        let n = 100_000;
        let e2 = (0..n)
            .map(|i| {
                let x = -20.0 + 40.0 * (i as f64 + 0.5) / n as f64 * 1.000_37;
                (q.apply(x) - x).powi(2)
            })
            .sum::<f64>()
            / n as f64;
        assert!((e2 / (step * step / 12.0) - 1.0).abs() < 0.02, "{e2}");
        let spec = SensorSpec {
            quantiser: Some(q),
            noise: Noise::Rms(0.2),
            ..SensorSpec::default()
        };
        assert!((spec.noise_variance() - (0.04 + step * step / 12.0)).abs() < 1e-15);
    }

    /// Decimation keeps the samples at `n = k d` unchanged (ideal part).
    #[test]
    fn decimation_takes_point_samples() {
        let x: Vec<f64> = (0..1000).map(|i| (i as f64 * 0.37).sin()).collect();
        let y = Sensor::measure_series(SensorSpec::default(), 1e-3, 0, &x).unwrap();
        assert_eq!(y.len(), 100);
        for (k, v) in y.iter().enumerate() {
            assert_eq!(v.unwrap(), x[10 * k]);
        }
    }

    /// Dropouts: exactly the samples with `t` in `[1.0, 1.5)` s are stuck at
    /// the last value before 1.0 s, or missing; the noise stream after the
    /// window is the same as without a dropout.
    #[test]
    fn dropout_stuck_and_missing() {
        let x: Vec<f64> = (0..3000).map(|i| i as f64).collect();
        let base = SensorSpec {
            noise: Noise::Rms(0.5),
            ..SensorSpec::default()
        };
        let clean = Sensor::measure_series(base, 1e-3, 3, &x).unwrap();
        for mode in [DropoutMode::Stuck, DropoutMode::Missing] {
            let spec = SensorSpec {
                dropout: Some(Dropout {
                    start_s: 1.0,
                    duration_s: 0.5,
                    mode,
                }),
                ..base
            };
            let y = Sensor::measure_series(spec, 1e-3, 3, &x).unwrap();
            for k in 0..300 {
                let inside = (100..150).contains(&k);
                match (inside, mode) {
                    (false, _) => assert_eq!(y[k], clean[k], "k {k}"),
                    (true, DropoutMode::Stuck) => assert_eq!(y[k], clean[99], "k {k}"),
                    (true, DropoutMode::Missing) => assert_eq!(y[k], None, "k {k}"),
                }
            }
        }
    }

    #[test]
    fn same_seed_same_bits() {
        let spec = SensorSpec {
            noise: Noise::Rms(1.0),
            ..SensorSpec::default()
        };
        let x = vec![0.0; 5000];
        let a = Sensor::measure_series(spec, 1e-3, 11, &x).unwrap();
        let b = Sensor::measure_series(spec, 1e-3, 11, &x).unwrap();
        let c = Sensor::measure_series(spec, 1e-3, 12, &x).unwrap();
        assert_eq!(a, b);
        assert_ne!(a, c);
    }
}
