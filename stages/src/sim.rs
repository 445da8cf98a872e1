//! The exact discretisation of the linear quarter car with switchable
//! `(ks, cs)`, the thesis simulator's outputs and their record
//! ([`History`]). The loop that steps it is [`crate::closed_loop`]'s (the
//! linear car as [`crate::plant::QuarterCarPlant`]).
//!
//! **State space.** `x = [xs, vs, xus, vus]`, input road elevation `r`:
//!
//! ```text
//! x' = A x + B r,   A = [[0, 1, 0, 0],
//!                        [-ks/ms, -cs/ms, ks/ms, cs/ms],
//!                        [0, 0, 0, 1],
//!                        [ks/mus, cs/mus, -(ks+kt)/mus, -cs/mus]],
//!                   B = [0, 0, 0, kt/mus]ᵀ
//! ```
//!
//! **Discretisation** (first-order hold on `r`: the road is linear between
//! samples, reading notes §2). With step `h`, the 6×6 exponential
//!
//! ```text
//! exp([[A h, B h, 0], [0, 0, 1], [0, 0, 0]]) = [[Φ, Γ1, Γ2], [0, 1, 1], [0, 0, 1]]
//! x[n+1] = Φ x[n] + Γ1 r[n] + Γ2 (r[n+1] - r[n])
//! ```
//!
//! is exact for a piecewise-linear road (nalgebra's Padé scaling-and-squaring
//! `exp`). `(ks, cs)` may change between steps: each distinct pair is
//! discretised once and cached, and the state carries over unchanged (the
//! masses' positions and velocities are continuous through a switch).
//!
//! **Outputs** at each sample: sprung acceleration
//! `(ks (xus-xs) + cs (vus-vs))/ms`, unsprung acceleration
//! `(kt (r-xus) - ks (xus-xs) - cs (vus-vs))/mus`, suspension deflection
//! `z = xs - xus`, tire deflection `y = xus - r`.
//!
//! **Initial state.** The simulation starts in the exact stationary response
//! to the first segment's harmonics (each harmonic's FRF evaluated at t = 0),
//! so there is no start-up transient to discard.

use crate::freq::frf;
use crate::road::Profile;
use crate::vehicle::QuarterCar;
use nalgebra::SMatrix;
use std::f64::consts::TAU;

/// Discrete-time model of one `(ks, cs)` at one step.
#[derive(Debug, Clone, Copy)]
pub struct Discrete {
    phi: [[f64; 4]; 4],
    g1: [f64; 4],
    g2: [f64; 4],
}

impl Discrete {
    /// Discretises `car` at step `dt` \[s\] (module doc).
    pub fn new(car: &QuarterCar, dt: f64) -> Self {
        let (ms, mus, kt) = (car.vehicle.ms(), car.vehicle.mus(), car.vehicle.kt());
        let (ks, cs) = (car.suspension.ks(), car.suspension.cs());
        let mut m = SMatrix::<f64, 6, 6>::zeros();
        let a = [
            [0.0, 1.0, 0.0, 0.0],
            [-ks / ms, -cs / ms, ks / ms, cs / ms],
            [0.0, 0.0, 0.0, 1.0],
            [ks / mus, cs / mus, -(ks + kt) / mus, -cs / mus],
        ];
        for i in 0..4 {
            for j in 0..4 {
                m[(i, j)] = a[i][j] * dt;
            }
        }
        m[(3, 4)] = kt / mus * dt;
        m[(4, 5)] = 1.0;
        let e = m.exp();
        let mut phi = [[0.0; 4]; 4];
        let (mut g1, mut g2) = ([0.0; 4], [0.0; 4]);
        for i in 0..4 {
            for j in 0..4 {
                phi[i][j] = e[(i, j)];
            }
            g1[i] = e[(i, 4)];
            g2[i] = e[(i, 5)];
        }
        Self { phi, g1, g2 }
    }

    /// One step: `x <- Φ x + Γ1 r0 + Γ2 (r1 - r0)`.
    #[inline(always)]
    pub fn step(&self, x: &mut [f64; 4], r0: f64, r1: f64) {
        let dr = r1 - r0;
        let p = &self.phi;
        let n0 = p[0][0] * x[0]
            + p[0][1] * x[1]
            + p[0][2] * x[2]
            + p[0][3] * x[3]
            + self.g1[0] * r0
            + self.g2[0] * dr;
        let n1 = p[1][0] * x[0]
            + p[1][1] * x[1]
            + p[1][2] * x[2]
            + p[1][3] * x[3]
            + self.g1[1] * r0
            + self.g2[1] * dr;
        let n2 = p[2][0] * x[0]
            + p[2][1] * x[1]
            + p[2][2] * x[2]
            + p[2][3] * x[3]
            + self.g1[2] * r0
            + self.g2[2] * dr;
        let n3 = p[3][0] * x[0]
            + p[3][1] * x[1]
            + p[3][2] * x[2]
            + p[3][3] * x[3]
            + self.g1[3] * r0
            + self.g2[3] * dr;
        *x = [n0, n1, n2, n3];
    }
}

/// Outputs at one sample (module doc).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Outputs {
    /// Sprung acceleration \[m/s²\].
    pub sprung_accel: f64,
    /// Unsprung acceleration \[m/s²\].
    pub unsprung_accel: f64,
    /// Suspension deflection `xs - xus` \[m\].
    pub suspension_deflection: f64,
    /// Tire deflection `xus - r` \[m\].
    pub tire_deflection: f64,
}

/// Time histories of a simulation, one entry per sample `n = 0..N-1`.
#[derive(Debug, Clone, Default)]
pub struct History {
    /// Step \[s\].
    pub dt: f64,
    /// Sprung acceleration \[m/s²\].
    pub sprung_accel: Vec<f64>,
    /// Unsprung acceleration \[m/s²\].
    pub unsprung_accel: Vec<f64>,
    /// Suspension deflection \[m\].
    pub suspension_deflection: Vec<f64>,
    /// Tire deflection \[m\].
    pub tire_deflection: Vec<f64>,
    /// Setting id for the step from each sample (the controller state,
    /// 1 = D … 4 = A; 0 for the passive car).
    pub state: Vec<u8>,
    /// Stiffness in force during the step from each sample \[N/m\].
    pub ks: Vec<f64>,
}

/// Largest time step accepted \[s\]: the comfort filter's 100 Hz section
/// needs a rate well above 200 Hz.
pub const MAX_DT: f64 = 2e-3;

impl History {
    /// An empty history of step `dt` \[s\] with room for `n` samples.
    pub fn with_capacity(dt: f64, n: usize) -> Self {
        Self {
            dt,
            sprung_accel: Vec::with_capacity(n),
            unsprung_accel: Vec::with_capacity(n),
            suspension_deflection: Vec::with_capacity(n),
            tire_deflection: Vec::with_capacity(n),
            state: Vec::with_capacity(n),
            ks: Vec::with_capacity(n),
        }
    }

    /// Appends one sample: its outputs, the setting's id and its
    /// stiffness \[N/m\].
    #[inline(always)]
    pub fn push(&mut self, out: &Outputs, id: u8, ks: f64) {
        self.sprung_accel.push(out.sprung_accel);
        self.unsprung_accel.push(out.unsprung_accel);
        self.suspension_deflection.push(out.suspension_deflection);
        self.tire_deflection.push(out.tire_deflection);
        self.state.push(id);
        self.ks.push(ks);
    }
}

/// The stationary state at `t = 0` for the first segment's harmonics:
/// `x(0) = Σ_k A_k Im(H_x(f_k) e^{jθ_k})` for displacements and
/// `Σ_k A_k Im(jω_k H_x(f_k) e^{jθ_k})` for velocities (plus the segment's
/// constant offset on both displacements).
pub fn stationary_state(car: &QuarterCar, profile: &Profile) -> Option<[f64; 4]> {
    let h = &profile.harmonics;
    let amps = h.amplitudes.first()?;
    let mut x = [0.0; 4];
    for (j, (&a, &th)) in amps.iter().zip(&h.phases).enumerate() {
        let f = (h.k_lo + j) as f64 * h.df;
        let w = TAU * f;
        let hf = frf(car, f);
        let e = rustfft::num_complex::Complex64::from_polar(a, th);
        let xs = hf.xs * e;
        let xus = hf.xus * e;
        x[0] += xs.im;
        x[1] += (xs * rustfft::num_complex::Complex64::new(0.0, w)).im;
        x[2] += xus.im;
        x[3] += (xus * rustfft::num_complex::Complex64::new(0.0, w)).im;
    }
    x[0] += h.offsets[0];
    x[2] += h.offsets[0];
    Some(x)
}

/// Root mean square of a slice (`sqrt(mean(x²))`; 0 for an empty slice).
pub fn rms(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}
