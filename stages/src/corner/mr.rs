//! A magnetorheological (MR) damper: the modified Bouc–Wen model of
//! Spencer, Dyke, Sain and Carlson (1997, "Phenomenological model for
//! magnetorheological dampers", J. Eng. Mech. 123(3), 230–238), its
//! parameters' dependence on the coil's voltage, the coil's first-order
//! lag, an integrator for its stiff hysteretic state, and the inverse model
//! through which a law's request becomes a voltage.
//!
//! **Equations** (SI units; `x` the damper's stroke \[m\], positive in
//! extension, `ẋ = v` \[m/s\]; `y` the internal displacement \[m\], `z` the
//! hysteretic variable \[m\], `u` the coil's filtered voltage \[V\], `V` the
//! commanded voltage):
//!
//! ```text
//! F  = c1(u)·ẏ + k1·(x − x0)                         damper force [N]
//! ẏ  = (α(u)·z + c0(u)·ẋ + k0·(x − y)) / (c0(u) + c1(u))
//! ż  = −γ·|ẋ − ẏ|·z·|z|^(n−1) − β·(ẋ − ẏ)·|z|^n + A·(ẋ − ẏ)
//! u̇  = −η·(u − V)                                    coil lag
//! α(u) = α_a + α_b·u,  c0(u) = c0_a + c0_b·u,  c1(u) = c1_a + c1_b·u
//! ```
//!
//! `F` resists extension (`F·v > 0` on a loop), the convention of
//! [`super::damper`]. In a vehicle the accumulator's preload `k1·x0` is
//! part of the static balance (the car rests at its ride height with it),
//! so the plants apply `F + k1·x0`: [`Mr::force`].
//!
//! **Parameters** ([`MrParameters::SPENCER_1997`]): the published set
//! identified on the prototype damper (Spencer et al. 1997, Table 1),
//! converted to SI: `c0a` 21.0 N·s/cm, `c0b` 3.50 N·s/(cm·V), `k0` 46.9
//! N/cm, `c1a` 283 N·s/cm, `c1b` 2.95 N·s/(cm·V), `k1` 5.00 N/cm, `x0`
//! 14.3 cm, `αa` 140 N/cm, `αb` 695 N/(cm·V), `γ = β` 363 cm⁻², `A` 301,
//! `n` 2, `η` 190 s⁻¹, identified for 0–2.25 V.
//!
//! **Vehicle scale** ([`MrDamper::force_scale`]): the prototype was built
//! for structures; its forces are of a passenger-car damper's order (about
//! 0.1–1 kN of yield force), but its band is not a given car's. A scale
//! `κ` multiplies every force parameter (`c0a`, `c0b`, `c1a`, `c1b`, `k0`,
//! `k1`, `αa`, `αb`) and leaves the displacement ones (`γ`, `β`, `A`, `n`,
//! `x0`) and the lag: the same loops in shape, `κ` times the force.
//! [`Mr::band`] gives the scaled damper's equivalent coefficient at 0 V and
//! at the highest voltage, the band it stands in for.
//!
//! **The hysteretic state is stiff**: near saturation `z` relaxes at a rate
//! of `n·(β + γ)·|ẋ − ẏ|·|z|^(n−1)`, about 10⁵ s⁻¹ at 1 m/s of stroke
//! rate. Written in the relative displacement `q = x − y` instead of time,
//! its equation for `n = 2` and a fixed direction of `q` is autonomous,
//! `dz/dq = A − β z² − γ·sgn(dq)·z|z|`, a Riccati equation with a closed
//! solution ([`hysteresis`]: `tanh`, linear or `tan` arcs, matched where
//! `z` changes sign): `z` is advanced exactly for a given change of `q`,
//! however fast it saturates. What remains is the internal displacement
//! `y`, stepped by the trapezoidal rule (second order, A-stable) with `z`
//! at the step's end taken from the exact arc, the one scalar unknown
//! found by Newton's method (the residual is strictly increasing, so the
//! root is unique); the coil's `u` is stepped exactly, `u(t) = V + (u₀ −
//! V)·e^{−ηt}`. A step that holds a reversal of `ẋ − ẏ` is split there
//! ([`Mr::advance`]). Tests: the force's error falls about four times per
//! halving of the step; the loops agree with RK4 on the full equations at
//! 1 µs within 0.5 % of the peak force. Only `n = 2` is taken (Spencer et
//! al.'s and the vehicle-scale identifications that follow them); another
//! `n` is refused by name.
//!
//! **What a law gets** ([`Mr::voltage_for_force`], [`Mr::voltage_for_design`]):
//! - a design (the on-off laws' soft and hard design, the lookup table's
//!   states, a passive car): the voltage whose equivalent linear
//!   coefficient (equal energy per cycle on a sine of stroke-velocity
//!   amplitude [`REFERENCE_VELOCITY_M_PER_S`] at [`REFERENCE_FREQUENCY_HZ`],
//!   the steady cycle of the model) equals the design's `cs`,
//!   interpolated in a table over the voltage range, clipped to it;
//! - a requested coefficient `c` (continuous skyhook, hybrid, clipped
//!   LQR): the request `F* = c·v` at the present state goes through the
//!   **inverse model**: the model's force at the present `(x, v, y, z)` is
//!   evaluated with `u = 0` and `u = V_max` (it is nearly linear in `u`:
//!   `c1/(c0 + c1)` stays between 0.91 and 0.93 over 0–2.25 V), and the
//!   voltage is the linear interpolation between them that meets `F*`,
//!   clipped to `[0, V_max]` (a request of the wrong sign or below the
//!   0-V force gets 0 V, one above the `V_max` force gets `V_max`). The
//!   coil lag then delays the voltage; the inverse does not anticipate it.

use super::CornerError;
use serde::{Deserialize, Serialize};

/// The stroke-velocity amplitude of the equivalent-coefficient cycle
/// \[m/s\] (as [`super::damper`]'s reference velocity).
pub const REFERENCE_VELOCITY_M_PER_S: f64 = 0.3;
/// The equivalent-coefficient cycle's frequency \[Hz\] (Spencer et al.'s
/// test frequency; 0.3 m/s at 2.5 Hz is a stroke amplitude of 19.1 mm).
pub const REFERENCE_FREQUENCY_HZ: f64 = 2.5;

/// The modified Bouc–Wen parameters in SI units (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MrParameters {
    /// `c0a` \[N·s/m\].
    pub c0a_ns_per_m: f64,
    /// `c0b` \[N·s/(m·V)\].
    pub c0b_ns_per_m_v: f64,
    /// `k0` \[N/m\].
    pub k0_n_per_m: f64,
    /// `c1a` \[N·s/m\].
    pub c1a_ns_per_m: f64,
    /// `c1b` \[N·s/(m·V)\].
    pub c1b_ns_per_m_v: f64,
    /// `k1` \[N/m\] (the accumulator).
    pub k1_n_per_m: f64,
    /// `x0` \[m\] (the accumulator's initial displacement).
    pub x0_m: f64,
    /// `αa` \[N/m\].
    pub alpha_a_n_per_m: f64,
    /// `αb` \[N/(m·V)\].
    pub alpha_b_n_per_m_v: f64,
    /// `γ` \[1/m²\].
    pub gamma_per_m2: f64,
    /// `β` \[1/m²\].
    pub beta_per_m2: f64,
    /// `A` \[–\].
    pub a: f64,
    /// `n` \[–\] (2 only).
    pub n: f64,
    /// `η` \[1/s\], the coil's lag rate.
    pub eta_per_s: f64,
}

impl MrParameters {
    /// Spencer et al. (1997), Table 1, in SI (module doc).
    pub const SPENCER_1997: MrParameters = MrParameters {
        c0a_ns_per_m: 2100.0,
        c0b_ns_per_m_v: 350.0,
        k0_n_per_m: 4690.0,
        c1a_ns_per_m: 28300.0,
        c1b_ns_per_m_v: 295.0,
        k1_n_per_m: 500.0,
        x0_m: 0.143,
        alpha_a_n_per_m: 14000.0,
        alpha_b_n_per_m_v: 69500.0,
        gamma_per_m2: 3.63e6,
        beta_per_m2: 3.63e6,
        a: 301.0,
        n: 2.0,
        eta_per_s: 190.0,
    };

    /// The parameters with every force parameter times `k` (module doc).
    pub fn scaled(self, k: f64) -> Self {
        Self {
            c0a_ns_per_m: k * self.c0a_ns_per_m,
            c0b_ns_per_m_v: k * self.c0b_ns_per_m_v,
            k0_n_per_m: k * self.k0_n_per_m,
            c1a_ns_per_m: k * self.c1a_ns_per_m,
            c1b_ns_per_m_v: k * self.c1b_ns_per_m_v,
            k1_n_per_m: k * self.k1_n_per_m,
            alpha_a_n_per_m: k * self.alpha_a_n_per_m,
            alpha_b_n_per_m_v: k * self.alpha_b_n_per_m_v,
            ..self
        }
    }
}

fn spencer() -> MrParameters {
    MrParameters::SPENCER_1997
}

fn one() -> f64 {
    1.0
}

fn spencer_max_voltage() -> f64 {
    2.25
}

/// An MR damper at a corner (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MrDamper {
    /// The model's parameters (Spencer et al. 1997 if absent).
    #[serde(default = "spencer")]
    pub parameters: MrParameters,
    /// `κ`, the factor on every force parameter (module doc).
    #[serde(default = "one")]
    pub force_scale: f64,
    /// The highest voltage the driver gives \[V\] (2.25 V, the top of the
    /// published identification, if absent).
    #[serde(default = "spencer_max_voltage")]
    pub max_voltage_v: f64,
}

impl Default for MrDamper {
    fn default() -> Self {
        Self {
            parameters: MrParameters::SPENCER_1997,
            force_scale: 1.0,
            max_voltage_v: spencer_max_voltage(),
        }
    }
}

/// The damper's internal state: `y` \[m\], `z` \[m\], `u` \[V\].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MrState {
    /// Internal displacement \[m\].
    pub y: f64,
    /// Hysteretic variable \[m\].
    pub z: f64,
    /// The coil's filtered voltage \[V\].
    pub u: f64,
}

/// A validated MR damper (module doc).
#[derive(Debug, Clone)]
pub struct Mr {
    p: MrParameters,
    v_max: f64,
    /// Equivalent coefficients \[N·s/m\] at `voltages`, increasing.
    c_eq: Vec<f64>,
    voltages: Vec<f64>,
}

fn err(field: &str, message: String) -> CornerError {
    CornerError {
        field: field.into(),
        message,
    }
}

/// `z` after a change `dq` \[m\] of the relative displacement `q = x − y`
/// from `z0`, for `n = 2` (module doc), and `dz/dq` there. Every arc of
/// `dz/dq = A − b z²` (`b = β + γ` where `z` has the sign of `dq`, `β − γ`
/// where it has the other) in closed form.
pub fn hysteresis(p: &MrParameters, z0: f64, dq: f64) -> (f64, f64) {
    if dq == 0.0 {
        return (z0, 0.0);
    }
    // Symmetry: z(−dq) from −z0 is −z(dq).
    let (s, z0, dq) = if dq > 0.0 {
        (1.0, z0, dq)
    } else {
        (-1.0, -z0, -dq)
    };
    let (a, with, against) = (
        p.a,
        p.beta_per_m2 + p.gamma_per_m2,
        p.beta_per_m2 - p.gamma_per_m2,
    );
    let mut z = z0;
    let mut left = dq;
    if z < 0.0 {
        // The arc against the motion, up to z = 0.
        let (z1, used) = arc(a, against, z, left, true);
        z = z1;
        left -= used;
    }
    if left > 0.0 {
        z = arc(a, with, z.max(0.0), left, false).0;
    }
    let slope = if z >= 0.0 {
        a - with * z * z
    } else {
        a - against * z * z
    };
    (s * z, slope)
}

/// Follows `dz/dq = A − b z²` from `z0` over at most `dq > 0`; with
/// `stop_at_zero` (an arc from `z0 < 0`), only until `z = 0`. Returns the
/// end and the `q` used.
fn arc(a: f64, b: f64, z0: f64, dq: f64, stop_at_zero: bool) -> (f64, f64) {
    if b > 0.0 {
        let zs = (a / b).sqrt();
        let rate = (a * b).sqrt();
        let r = (z0 / zs).clamp(-1.0, 1.0);
        if r >= 1.0 {
            return (zs, dq);
        }
        let phi = r.atanh();
        if stop_at_zero {
            let to_zero = -phi / rate;
            if to_zero <= dq {
                return (0.0, to_zero);
            }
        }
        (zs * (phi + rate * dq).tanh(), dq)
    } else if b == 0.0 {
        if stop_at_zero {
            let to_zero = -z0 / a;
            if to_zero <= dq {
                return (0.0, to_zero);
            }
        }
        (z0 + a * dq, dq)
    } else {
        let zc = (a / -b).sqrt();
        let rate = (a * -b).sqrt();
        let phi = (z0 / zc).atan();
        if stop_at_zero {
            let to_zero = -phi / rate;
            if to_zero <= dq {
                return (0.0, to_zero);
            }
        }
        // Only reached against the motion (z < 0), where the arc meets 0
        // before its pole.
        (zc * (phi + rate * dq).tan(), dq)
    }
}

impl Mr {
    /// Validates `d` (fields named relative to it, `parameters.a`).
    pub fn new(d: &MrDamper) -> Result<Self, CornerError> {
        Self::check(d)?;
        let q = &d.parameters;
        let mut m = Self {
            p: q.scaled(d.force_scale),
            v_max: d.max_voltage_v,
            c_eq: vec![],
            voltages: vec![],
        };
        let v_max = m.v_max;
        let n = 12;
        m.voltages = (0..=n).map(|i| v_max * i as f64 / n as f64).collect();
        m.c_eq = m
            .voltages
            .iter()
            .map(|&v| {
                m.equivalent_coefficient(v, REFERENCE_VELOCITY_M_PER_S, REFERENCE_FREQUENCY_HZ)
            })
            .collect();
        if m.c_eq.windows(2).any(|w| w[1] <= w[0]) {
            return Err(err(
                "parameters",
                format!(
                    "the equivalent coefficient does not grow with the voltage ({:?} N·s/m \
                     at 0..{v_max} V): a damper harder at a lower voltage cannot be commanded",
                    m.c_eq
                ),
            ));
        }
        Ok(m)
    }

    /// The parameter checks of [`Mr::new`] alone (no voltage table: what
    /// a load-time validation needs), fields named as there.
    pub fn check(d: &MrDamper) -> Result<(), CornerError> {
        let q = &d.parameters;
        let k = d.force_scale;
        if !(k.is_finite() && k > 0.0) {
            return Err(err(
                "force_scale",
                format!("{k}: the force scale must be a finite number > 0"),
            ));
        }
        let v_max = d.max_voltage_v;
        if !(v_max.is_finite() && v_max > 0.0) {
            return Err(err(
                "max_voltage_v",
                format!("{v_max} V: the highest voltage must be > 0"),
            ));
        }
        let named = [
            ("c0a_ns_per_m", q.c0a_ns_per_m, true),
            ("c0b_ns_per_m_v", q.c0b_ns_per_m_v, false),
            ("k0_n_per_m", q.k0_n_per_m, false),
            ("c1a_ns_per_m", q.c1a_ns_per_m, true),
            ("c1b_ns_per_m_v", q.c1b_ns_per_m_v, false),
            ("k1_n_per_m", q.k1_n_per_m, false),
            ("alpha_a_n_per_m", q.alpha_a_n_per_m, false),
            ("alpha_b_n_per_m_v", q.alpha_b_n_per_m_v, false),
            ("gamma_per_m2", q.gamma_per_m2, false),
            ("a", q.a, true),
            ("eta_per_s", q.eta_per_s, true),
        ];
        for (f, v, positive) in named {
            let bad = !v.is_finite() || v < 0.0 || (positive && v == 0.0);
            if bad {
                let need = if positive { "> 0" } else { ">= 0" };
                return Err(err(
                    &format!("parameters.{f}"),
                    format!(
                        "{v}: must be a finite number {need} (a damping, stiffness, yield \
                         or rate of the modified Bouc–Wen model; a negative one would add energy)"
                    ),
                ));
            }
        }
        if !q.beta_per_m2.is_finite() || q.beta_per_m2 + q.gamma_per_m2 <= 0.0 {
            return Err(err(
                "parameters.beta_per_m2",
                format!(
                    "{}: β + γ must be > 0 (the hysteretic variable must saturate)",
                    q.beta_per_m2
                ),
            ));
        }
        if !q.x0_m.is_finite() {
            return Err(err(
                "parameters.x0_m",
                format!("{}: must be a finite number", q.x0_m),
            ));
        }
        if q.n != 2.0 {
            return Err(err(
                "parameters.n",
                format!(
                    "{}: only n = 2 is taken (the hysteretic state's exact update is for n = 2, \
                     Spencer et al.'s value); give n: 2",
                    q.n
                ),
            ));
        }
        Ok(())
    }

    /// The scaled parameters.
    pub fn parameters(&self) -> &MrParameters {
        &self.p
    }

    /// The highest voltage \[V\].
    pub fn max_voltage(&self) -> f64 {
        self.v_max
    }

    /// The equivalent coefficients at 0 V and at the highest voltage
    /// \[N·s/m\] (module doc).
    pub fn band(&self) -> [f64; 2] {
        [self.c_eq[0], self.c_eq[self.c_eq.len() - 1]]
    }

    /// `(α, c0, c1)` at the coil's voltage `u`.
    #[inline]
    fn at(&self, u: f64) -> (f64, f64, f64) {
        let p = &self.p;
        (
            p.alpha_a_n_per_m + p.alpha_b_n_per_m_v * u,
            p.c0a_ns_per_m + p.c0b_ns_per_m_v * u,
            p.c1a_ns_per_m + p.c1b_ns_per_m_v * u,
        )
    }

    /// `ẏ` \[m/s\] at stroke `x`, rate `v`, state `s` (module doc).
    #[inline]
    fn y_rate(&self, s: &MrState, x: f64, v: f64) -> f64 {
        let (alpha, c0, c1) = self.at(s.u);
        (alpha * s.z + c0 * v + self.p.k0_n_per_m * (x - s.y)) / (c0 + c1)
    }

    /// The force a vehicle's plant applies \[N\]: Spencer et al.'s `F` plus
    /// the accumulator's preload `k1·x0` (module doc), at stroke `x` \[m\]
    /// from the static position and stroke rate `v` \[m/s\].
    #[inline]
    pub fn force(&self, s: &MrState, x: f64, v: f64) -> f64 {
        let (_, _, c1) = self.at(s.u);
        c1 * self.y_rate(s, x, v) + self.p.k1_n_per_m * x
    }

    /// Spencer et al.'s force itself, with the preload: `c1·ẏ + k1·(x − x0)`.
    pub fn published_force(&self, s: &MrState, x: f64, v: f64) -> f64 {
        self.force(s, x, v) - self.p.k1_n_per_m * self.p.x0_m
    }

    /// Advances `s` over `t` \[s\] along a stroke going from `(x0, v0)` to
    /// `(x1, v1)` (linear in between) under commanded voltage `volt`
    /// (module doc: `z` exact in `q`, `y` by the trapezoidal rule, `u`
    /// exact). Where the relative motion `ẋ − ẏ` reverses inside the step
    /// (the hysteresis turns onto its other branch: `dz/dq` jumps from
    /// about 0 at saturation to `A`), the step is split at the reversal,
    /// found by regula falsi (Illinois) on `ẋ − ẏ` at the end of the first
    /// part, the stroke there from the cubic Hermite path through both
    /// ends, so that each part follows one branch (without the split the
    /// error of the steps that hold a reversal is first order).
    pub fn advance(&self, s: &mut MrState, a: (f64, f64), b: (f64, f64), volt: f64, t: f64) {
        let start = *s;
        let (w0, dq) = self.trapezoid(s, a, b, volt, t);
        let w1 = b.1 - self.y_rate(s, b.0, b.1);
        // Reversed: the rate changed sign, or the net motion went against
        // the starting rate (the other branch then pulls the end rate back).
        if w0 * w1 < 0.0 || w0 * dq < 0.0 {
            // The stroke at a fraction of the step: the cubic Hermite
            // path through both ends' strokes and rates, so that a part's
            // stroke change and its rates agree (`Δx = ∫v` to third order:
            // the relative motion `q` is a small difference of the two).
            let dx = b.0 - a.0;
            let at = |f: f64| {
                let (h0, h1, h2, h3) = (
                    f * f * (3.0 - 2.0 * f),
                    f * (1.0 - f) * (1.0 - f) * t,
                    f * f * (f - 1.0) * t,
                    6.0 * f * (1.0 - f) / t,
                );
                (
                    a.0 + h0 * dx + h1 * a.1 + h2 * b.1,
                    h3 * dx + (1.0 - f) * (1.0 - 3.0 * f) * a.1 + f * (3.0 * f - 2.0) * b.1,
                )
            };
            // The reversal by the Illinois variant of regula falsi on the
            // relative rate at the end of the first part.
            let (mut lo, mut hi, mut w_lo, mut w_hi) = (0.0, 1.0, w0, w1);
            let mut f = lo - w_lo * (hi - lo) / (w_hi - w_lo);
            let mut side = 0;
            for _ in 0..6 {
                *s = start;
                let m = at(f);
                self.trapezoid(s, a, m, volt, f * t);
                let w = m.1 - self.y_rate(s, m.0, m.1);
                if w * w_lo > 0.0 {
                    (lo, w_lo) = (f, w);
                    if side == -1 {
                        w_hi *= 0.5;
                    }
                    side = -1;
                } else {
                    (hi, w_hi) = (f, w);
                    if side == 1 {
                        w_lo *= 0.5;
                    }
                    side = 1;
                }
                f = lo - w_lo * (hi - lo) / (w_hi - w_lo);
            }
            *s = start;
            let m = at(f);
            self.trapezoid(s, a, m, volt, f * t);
            self.trapezoid(s, m, b, volt, (1.0 - f) * t);
        }
    }

    /// One trapezoidal step (module doc); returns `ẋ − ẏ` at its start and
    /// the change of `q`.
    fn trapezoid(
        &self,
        s: &mut MrState,
        (x0, v0): (f64, f64),
        (x1, v1): (f64, f64),
        volt: f64,
        t: f64,
    ) -> (f64, f64) {
        let u1 = volt + (s.u - volt) * (-self.p.eta_per_s * t).exp();
        let yd0 = self.y_rate(s, x0, v0);
        let (alpha1, c01, c11) = self.at(u1);
        let k0 = self.p.k0_n_per_m;
        let den = c01 + c11;
        let dx = x1 - x0;
        // Residual r(dy) = dy − (t/2)(ẏ0 + ẏ1(dy)), strictly increasing.
        let mut dy = t * yd0;
        let mut last = f64::INFINITY;
        for _ in 0..30 {
            let (z, g) = hysteresis(&self.p, s.z, dx - dy);
            let yd1 = (alpha1 * z + c01 * v1 + k0 * (x1 - s.y - dy)) / den;
            let r = dy - 0.5 * t * (yd0 + yd1);
            let dr = 1.0 + 0.5 * t * (alpha1 * g + k0) / den;
            let step = r / dr;
            dy -= step;
            // Converged, or at the rounding floor (a root on the kink
            // between the two branches, `dq = 0`, alternates there).
            if step.abs() <= 1e-13 * dy.abs() + 1e-18 || step.abs() >= last {
                break;
            }
            last = step.abs();
        }
        s.z = hysteresis(&self.p, s.z, dx - dy).0;
        s.y += dy;
        s.u = u1;
        (v0 - yd0, dx - dy)
    }

    /// The state at rest at stroke `x` under a steady voltage `volt`: no
    /// internal spring force, no hysteresis.
    pub fn rest(&self, x: f64, volt: f64) -> MrState {
        MrState {
            y: x,
            z: 0.0,
            u: volt,
        }
    }

    /// The equivalent linear coefficient \[N·s/m\] at voltage `volt` held
    /// (the coil settled): the steady cycle's dissipated energy over a sine
    /// of stroke-velocity amplitude `v_amp` \[m/s\] at `f` \[Hz\], divided by
    /// that of a unit linear damper, `π·X·V` (the third of three cycles;
    /// 400 steps a cycle).
    pub fn equivalent_coefficient(&self, volt: f64, v_amp: f64, f: f64) -> f64 {
        let w = 2.0 * std::f64::consts::PI * f;
        let amp = v_amp / w;
        let per = 400;
        let dt = 1.0 / (f * per as f64);
        let mut s = self.rest(0.0, volt);
        let path = |k: usize| {
            let t = k as f64 * dt;
            (amp * (w * t).sin(), v_amp * (w * t).cos())
        };
        let mut energy = 0.0;
        let mut prev = path(0);
        let mut f_prev = self.force(&s, prev.0, prev.1);
        for k in 1..=3 * per {
            let next = path(k);
            self.advance(&mut s, prev, next, volt, dt);
            let f_next = self.force(&s, next.0, next.1);
            if k > 2 * per {
                energy += 0.5 * (f_prev * prev.1 + f_next * next.1) * dt;
            }
            prev = next;
            f_prev = f_next;
        }
        energy / (std::f64::consts::PI * amp * v_amp)
    }

    /// The voltage for a design of damping `cs` \[N·s/m\] (module doc):
    /// the equivalent-coefficient table inverted linearly, clipped.
    pub fn voltage_for_design(&self, cs: f64) -> f64 {
        let c = &self.c_eq;
        let last = c.len() - 1;
        if cs <= c[0] {
            return 0.0;
        }
        if cs >= c[last] {
            return self.v_max;
        }
        let k = c.partition_point(|&x| x <= cs) - 1;
        let l = (cs - c[k]) / (c[k + 1] - c[k]);
        self.voltages[k] + l * (self.voltages[k + 1] - self.voltages[k])
    }

    /// The inverse model (module doc): the voltage whose force at the
    /// present state meets the request `f_req` \[N\], clipped.
    #[inline]
    pub fn voltage_for_force(&self, s: &MrState, x: f64, v: f64, f_req: f64) -> f64 {
        let lo = self.force(&MrState { u: 0.0, ..*s }, x, v);
        let hi = self.force(
            &MrState {
                u: self.v_max,
                ..*s
            },
            x,
            v,
        );
        let span = hi - lo;
        if span.abs() < 1e-12 {
            return 0.0;
        }
        (self.v_max * (f_req - lo) / span).clamp(0.0, self.v_max)
    }
}

/// One loop of the damper on a sine stroke: time \[s\], stroke \[m\],
/// stroke rate \[m/s\] and Spencer et al.'s force \[N\] at every step.
#[derive(Debug, Clone, Default)]
pub struct Loop {
    /// Time \[s\].
    pub t: Vec<f64>,
    /// Stroke \[m\].
    pub x: Vec<f64>,
    /// Stroke rate \[m/s\].
    pub v: Vec<f64>,
    /// Force with the preload, `c1·ẏ + k1·(x − x0)` \[N\].
    pub force: Vec<f64>,
}

/// The damper under `x = X·sin(2πft)` from rest at `x = 0` with the coil
/// settled at `volt`, `cycles` cycles in steps of `dt` \[s\] (the
/// force–displacement and force–velocity loops of Spencer et al.'s tests:
/// 2.5 Hz, 15 mm).
pub fn sine_loop(m: &Mr, volt: f64, amplitude_m: f64, f_hz: f64, cycles: f64, dt: f64) -> Loop {
    let w = 2.0 * std::f64::consts::PI * f_hz;
    let n = (cycles / (f_hz * dt)).round() as usize;
    let at = |k: usize| {
        let t = k as f64 * dt;
        (
            t,
            amplitude_m * (w * t).sin(),
            amplitude_m * w * (w * t).cos(),
        )
    };
    let mut s = m.rest(0.0, volt);
    let mut out = Loop::default();
    let (t0, x0, v0) = at(0);
    let mut prev = (x0, v0);
    let push = |o: &mut Loop, s: &MrState, t: f64, x: f64, v: f64| {
        o.t.push(t);
        o.x.push(x);
        o.v.push(v);
        o.force.push(m.published_force(s, x, v));
    };
    push(&mut out, &s, t0, x0, v0);
    for k in 1..=n {
        let (t, x, v) = at(k);
        m.advance(&mut s, prev, (x, v), volt, dt);
        push(&mut out, &s, t, x, v);
        prev = (x, v);
    }
    out
}

#[cfg(test)]
mod tests;
