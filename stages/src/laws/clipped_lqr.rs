//! `clipped_lqr`: the linear–quadratic regulator of the active quarter car,
//! applied where the damper can dissipate its force and clipped to the
//! damper's range.
//!
//! **Active problem.** State `x = [z_def, ż_s, y, ż_us]` (stroke, body
//! velocity, tire deflection `y = z_us - r`, wheel velocity), the
//! controllable force `u` \[N\] acting like the damper force (body `-u`,
//! wheel `+u`) beside the spring `ks` and the damper's minimum `c_min`,
//! which is always there:
//!
//! ```text
//! ż_def' = ż_s - ż_us
//! ms z̈_s  = -ks z_def - c_min ż_def - u
//! y'      = ż_us - ṙ
//! mus z̈_us = ks z_def + c_min ż_def + u - kt y
//! ```
//!
//! Cost `J = ∫ oᵀ W o + R u² dt` on the outputs `o = [z̈_s, y, z_def]`
//! (body acceleration, tire deflection, stroke; `W = Wᵀ ⪰ 0`, `R > 0`).
//! With `o = C x + D u` this is the LQR with `Q = CᵀWC`, cross term
//! `N = CᵀWD` and `R̃ = R + DᵀWD`; it is turned into the plain form by
//! `Ã = A - B R̃⁻¹ Nᵀ`, `Q̃ = Q - N R̃⁻¹ Nᵀ`, solved by
//! [`crate::riccati::care`], and `K = R̃⁻¹ (Bᵀ P + Nᵀ)`, `u = -K x`.
//!
//! **Law.** `F = c_min·ż_def + u`, `c = clip(F/ż_def)` where
//! `F·ż_def > 0`, else `c_min`. Signals needed: stroke `z_def`, body and
//! wheel velocities, stroke rate, and the tire deflection, which no sensor
//! measures: with ideal sensors the state observer's value, otherwise
//! reconstructed from the wheel's equation of motion with the wheel
//! accelerometer and the coefficient the law commanded last,
//! `ŷ = -(mus z̈_us - ks z_def - c_prev ż_def)/kt` (exact for an ideal
//! damper with the control rate equal to the simulation rate). In the
//! ideal case `F = c_min ż_def - K x` is formed as one dot product,
//! `F = -(k0 z_def + (k1 - c_min) ż_s + k2 y + (k3 + c_min) ż_us)`. Sources: Tseng & Hedrick, "Semi-active control laws — optimal
//! and sub-optimal", Vehicle System Dynamics 23(1), 1994, 545–569; the
//! clipped-optimal form also equals model-predictive control with a
//! one-step horizon (Giorgetti, Bemporad, Tseng & Hrovat, Int. J. Control
//! 79(5), 2006, 521–533).

use super::{DamperRange, Law, Measured, spring};
use crate::error::{ModelError, positive};
use crate::plant::Command;
use crate::riccati::care;
use crate::vehicle::{Suspension, Vehicle};
use nalgebra::{DMatrix, Matrix3, SymmetricEigen};
use serde::{Deserialize, Serialize};

/// Weights of the LQR cost (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LqrWeights {
    /// `W` on `o = [z̈_s, y, z_def]`, units `(m/s²)⁻²`, `m⁻²`, `m⁻²` on
    /// the diagonal; symmetric positive semi-definite.
    pub q: [[f64; 3]; 3],
    /// Weight `R` on the force \[N⁻²\], > 0.
    pub r: f64,
}

impl LqrWeights {
    /// Diagonal weights on body acceleration, tire deflection and stroke.
    pub fn diagonal(q_accel: f64, q_tire: f64, q_stroke: f64, r: f64) -> Self {
        Self {
            q: [
                [q_accel, 0.0, 0.0],
                [0.0, q_tire, 0.0],
                [0.0, 0.0, q_stroke],
            ],
            r,
        }
    }

    /// Validates `R > 0` (field `lqr.r`) and `W` finite, symmetric and
    /// positive semi-definite (field `lqr.q`; the smallest eigenvalue must
    /// be >= -1e-12·max|W|).
    pub fn validate(&self) -> Result<(), ModelError> {
        positive("LQR force weight", "lqr.r", self.r, "1/N^2")?;
        let w = Matrix3::from_fn(|i, j| self.q[i][j]);
        let scale = w.amax();
        let bad = |value: f64, allowed: &str| ModelError {
            quantity: "LQR output weights",
            symbol: "lqr.q",
            value,
            unit: "",
            allowed: allowed.into(),
        };
        if let Some(v) = w.iter().find(|v| !v.is_finite()) {
            return Err(bad(*v, "a matrix of finite numbers"));
        }
        for i in 0..3 {
            for j in 0..i {
                if (w[(i, j)] - w[(j, i)]).abs() > 1e-12 * scale {
                    return Err(bad(w[(i, j)], "a symmetric matrix"));
                }
            }
        }
        let min = SymmetricEigen::new(w).eigenvalues.min();
        if min < -1e-12 * scale {
            return Err(bad(
                min,
                "positive semi-definite (the value is its smallest eigenvalue)",
            ));
        }
        Ok(())
    }
}

/// Clipped LQR (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClippedLqr {
    design: Suspension,
    range: DamperRange,
    gain: [f64; 4],
    /// `-[k0, k1 - c_min, k2, k3 + c_min]`: the gain of `F` (module doc).
    force_gain: [f64; 4],
    mus: f64,
    inv_kt: f64,
    c_prev: f64,
}

/// The active quarter car's `(A, B, C, D)` on `x = [z_def, ż_s, y, ż_us]`,
/// `o = [z̈_s, y, z_def]` (module doc).
pub(crate) fn active_model(v: &Vehicle, ks: f64, c0: f64) -> [DMatrix<f64>; 4] {
    let (ms, mus, kt) = (v.ms(), v.mus(), v.kt());
    #[rustfmt::skip]
    let a = DMatrix::from_row_slice(4, 4, &[
        0.0, 1.0, 0.0, -1.0,
        -ks / ms, -c0 / ms, 0.0, c0 / ms,
        0.0, 0.0, 0.0, 1.0,
        ks / mus, c0 / mus, -kt / mus, -c0 / mus,
    ]);
    let b = DMatrix::from_row_slice(4, 1, &[0.0, -1.0 / ms, 0.0, 1.0 / mus]);
    #[rustfmt::skip]
    let c = DMatrix::from_row_slice(3, 4, &[
        -ks / ms, -c0 / ms, 0.0, c0 / ms,
        0.0, 0.0, 1.0, 0.0,
        1.0, 0.0, 0.0, 0.0,
    ]);
    let d = DMatrix::from_row_slice(3, 1, &[-1.0 / ms, 0.0, 0.0]);
    [a, b, c, d]
}

/// The LQR gain `K` (1×4, on `x = [z_def, ż_s, y, ż_us]`, N per state
/// unit) of the active problem (module doc).
pub fn lqr_gain(
    vehicle: &Vehicle,
    ks: f64,
    c_min: f64,
    weights: &LqrWeights,
) -> Result<[f64; 4], ModelError> {
    weights.validate()?;
    let [a, b, c, d] = active_model(vehicle, ks, c_min);
    let w = DMatrix::from_fn(3, 3, |i, j| weights.q[i][j]);
    let q = c.transpose() * &w * &c;
    let n = c.transpose() * &w * &d;
    let rt = weights.r + (d.transpose() * &w * &d)[(0, 0)];
    let a_t = &a - &b * n.transpose() / rt;
    let q_t = &q - &n * n.transpose() / rt;
    let q_t = (&q_t + q_t.transpose()) * 0.5;
    let p = care(&a_t, &b, &q_t, &DMatrix::from_element(1, 1, rt))?;
    let k = (b.transpose() * &p + n.transpose()) / rt;
    Ok(std::array::from_fn(|i| k[(0, i)]))
}

impl ClippedLqr {
    /// On `vehicle` with spring `ks` \[N/m\] (> 0), the damper `range` and
    /// the cost `weights` (validated; a problem without a stabilising
    /// solution is an error).
    pub fn new(
        vehicle: Vehicle,
        ks: f64,
        range: DamperRange,
        weights: LqrWeights,
    ) -> Result<Self, ModelError> {
        let ks = spring(ks)?;
        let gain = lqr_gain(&vehicle, ks, range.c_min(), &weights)?;
        let c0 = range.c_min();
        Ok(Self {
            design: Suspension::new(ks, c0)?,
            range,
            gain,
            force_gain: [-gain[0], c0 - gain[1], -gain[2], -(gain[3] + c0)],
            mus: vehicle.mus(),
            inv_kt: 1.0 / vehicle.kt(),
            c_prev: c0,
        })
    }

    /// The state-feedback gain `K` (module doc).
    pub fn gain(&self) -> [f64; 4] {
        self.gain
    }
}

impl Law for ClippedLqr {
    fn designs(&self) -> Vec<Suspension> {
        vec![self.design]
    }
    fn start(&mut self, _period: f64) -> Result<Command, ModelError> {
        self.c_prev = self.range.c_min();
        Ok(Command::Design(0))
    }
    #[inline]
    fn command(&mut self, _tick: usize, m: &Measured) -> Command {
        let zd = m.stroke_vel;
        let y = if m.tire_deflection.is_nan() {
            -(self.mus * m.wheel_accel - self.design.ks() * m.stroke - self.c_prev * zd)
                * self.inv_kt
        } else {
            m.tire_deflection
        };
        let k = &self.force_gain;
        let f = (k[0] * m.stroke + k[1] * m.body_vel) + (k[2] * y + k[3] * m.wheel_vel);
        let c = self.range.realise(f, zd);
        self.c_prev = c;
        Command::Damping { design: 0, c }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::riccati::lyapunov;

    fn vehicle() -> Vehicle {
        Vehicle::new(400.0, 50.0, 250e3).unwrap()
    }

    fn weights() -> LqrWeights {
        LqrWeights::diagonal(1.0, 1e5, 1e3, 1e-6)
    }

    /// Optimality of the gain: for the closed loop `A - BK`, the cost from
    /// `x0` is `x0ᵀ X x0` with `(A-BK)ᵀX + X(A-BK) + M = 0`,
    /// `M = [I; -K]ᵀ [[Q, N], [Nᵀ, R̃]] [I; -K]` (second method: Lyapunov,
    /// not Riccati). Any perturbation of `K` by ±2 % in one entry raises the
    /// cost of every unit initial state; the optimal cost is below the
    /// passive (`K = 0`) one.
    #[test]
    fn gain_minimises_the_cost() {
        let v = vehicle();
        let w = weights();
        let k0 = lqr_gain(&v, 20e3, 300.0, &w).unwrap();
        let [a, b, c, d] = active_model(&v, 20e3, 300.0);
        let wm = DMatrix::from_fn(3, 3, |i, j| w.q[i][j]);
        let cost = |k: &[f64; 4]| {
            let kr = DMatrix::from_row_slice(1, 4, k);
            // o = (C - D K) x, u = -K x
            let oc = &c - &d * &kr;
            let m = oc.transpose() * &wm * &oc + kr.transpose() * &kr * w.r;
            let x = lyapunov(&(&a - &b * &kr), &m).unwrap();
            x.trace()
        };
        let best = cost(&k0);
        for i in 0..4 {
            for s in [0.98, 1.02] {
                let mut k = k0;
                k[i] *= s;
                assert!(cost(&k) > best, "entry {i} × {s}");
            }
        }
        assert!(best < cost(&[0.0; 4]));
    }

    /// The law: inside the range, `c_min` where the force is not
    /// dissipative, and the tire-deflection reconstruction is exact for a
    /// consistent sample.
    #[test]
    fn law_clips_and_reconstructs_tire_deflection() {
        let v = vehicle();
        let r = DamperRange::new(300.0, 3000.0).unwrap();
        let mut law = ClippedLqr::new(v, 20e3, r, weights()).unwrap();
        law.start(1e-3).unwrap();
        // A consistent sample: y = -1 mm, z = 5 mm, ż = 0.1 m/s, c = 300.
        let (y, z, zd, vs) = (-1e-3, 5e-3, 0.1, 0.05);
        let f_body = -20e3 * z - 300.0 * zd;
        let a_us = (250e3 * -y - f_body) / 50.0;
        let m = Measured {
            wheel_accel: a_us,
            stroke: z,
            stroke_vel: zd,
            body_vel: vs,
            wheel_vel: vs - zd,
            tire_deflection: f64::NAN,
            ..Default::default()
        };
        let k = law.gain();
        let u = -(k[0] * z + k[1] * vs + k[2] * y + k[3] * (vs - zd));
        let expect = r.realise(300.0 * zd + u, zd);
        let Command::Damping { c, .. } = law.command(0, &m) else {
            panic!()
        };
        assert!((c - expect).abs() < 1e-9 * c, "{c} vs {expect}");
        assert!((300.0..=3000.0).contains(&c));
        // The observer's tire deflection gives the same coefficient.
        law.start(1e-3).unwrap();
        let observed = Measured {
            tire_deflection: y,
            ..m
        };
        let Command::Damping { c, .. } = law.command(0, &observed) else {
            panic!()
        };
        assert!((c - expect).abs() < 1e-9 * c, "{c} vs {expect}");
    }

    #[test]
    fn rejects_bad_weights() {
        let v = vehicle();
        let r = DamperRange::new(300.0, 3000.0).unwrap();
        let bad_r = LqrWeights::diagonal(1.0, 1e5, 1e3, 0.0);
        assert_eq!(
            ClippedLqr::new(v, 20e3, r, bad_r).unwrap_err().symbol,
            "lqr.r"
        );
        let neg = LqrWeights::diagonal(1.0, -1.0, 1e3, 1e-6);
        assert_eq!(
            ClippedLqr::new(v, 20e3, r, neg).unwrap_err().symbol,
            "lqr.q"
        );
        // Symmetric with positive diagonal but indefinite.
        let mut indef = LqrWeights::diagonal(1.0, 1.0, 1.0, 1e-6);
        indef.q[0][1] = 2.0;
        indef.q[1][0] = 2.0;
        let e = indef.validate().unwrap_err();
        assert_eq!(e.symbol, "lqr.q");
        assert!((e.value + 1.0).abs() < 1e-12, "{e}");
        let mut asym = LqrWeights::diagonal(1.0, 1.0, 1.0, 1e-6);
        asym.q[0][1] = 0.5;
        assert!(asym.validate().is_err());
    }
}
