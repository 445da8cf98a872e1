//! Full car: bounce, pitch, roll and four wheels, with an anti-roll bar per
//! axle, on the left and right tracks of one road.
//!
//! **Model.** Coordinates `q = [z, θ, φ, z_LF, z_RF, z_LR, z_RR]` from
//! static equilibrium (ISO 8855 axes: pitch `θ` nose down, roll `φ` left
//! side up). Corner `i` sits at `x_i` (`a` front, `−b` rear) and `y_i`
//! (`+B/2` left, `−B/2` right) with one track width `B` for both axles (so
//! the rear wheels run in the front wheels' paths). Its body point moves
//! `u_i = z − x_i θ + y_i φ` and the suspension deflects `d_i = u_i − z_i`.
//! Potential energy (per corner spring `k_s`, tyre `k_t`; per axle
//! anti-roll bar of roll stiffness `K_arb` \[N·m/rad\], acting on the
//! left–right deflection difference) and dissipation:
//!
//! ```text
//! V = Σ_i ½ k_s,i d_i² + Σ_axles ½ (K_arb / B²) (d_L − d_R)² + Σ_i ½ k_t,i (z_i − r_i)²
//! R = Σ_i ½ c_s,i d_i'²
//! T = ½ m z'² + ½ I_y θ'² + ½ I_x φ'² + Σ_i ½ m_u,i z_i'²
//! ```
//!
//! (for pure body roll `d_L − d_R = B φ`, so the bar adds `K_arb` to the
//! roll stiffness). Inputs `r = [r_LF, r_RF, r_LR, r_RR]`: the left and
//! right tracks at the front axle and their copies a wheelbase later in
//! distance ([`super::track`]), with cross spectrum `G_LR = γ(n) G` between
//! left and right.
//!
//! **Frequency domain, symmetric kernel.** The car is laterally symmetric
//! by construction (per-axle parameters equal left and right, CG on the
//! centre line), so its motion splits exactly into a symmetric part
//! (bounce, pitch, equal wheel motions) driven by `(r_L + r_R)/2` and an
//! antisymmetric part (roll, opposite wheel motions) driven by
//! `(r_L − r_R)/2`. For tracks with equal PSD `G` and real cross spectrum
//! `γ G` these two inputs are uncorrelated, with PSDs `G (1 + γ)/2` and
//! `G (1 − γ)/2`. The symmetric part is the half car of one side (`m/2`,
//! `I_y/2`, one corner per axle) evaluated by the half car's kernel; the
//! antisymmetric part is, per side, a body of inertia `I_x/2` with corner
//! arms `h = B/2` on springs `k_s + 2 K_arb/B²`. With
//! `s_a = k_a + jω c_a`, `P_a = k_t,a − ω² m_u,a`, `D_a = s_a + P_a` and the
//! rear anti input `E = e^{−jωL/v}`:
//!
//! ```text
//! Δ = −ω² (I_x/2) D_f D_r + h² s_f P_f D_r + h² s_r P_r D_f
//! Δ φ   = h s_f k_tf D_r + h s_r k_tr E D_f
//! Δ w_f = h² s_f k_tf D_r + h² s_f s_r k_tr E + k_tf (h² s_r P_r − ω² (I_x/2) D_r)
//! Δ w_r = h² s_r k_tr E D_f + h² s_f s_r k_tf + k_tr E (h² s_f P_f − ω² (I_x/2) D_f)
//! ```
//!
//! (wheel rows reduced by their `D` exactly). A wheel's response is the sum
//! of the two parts, so its PSD is the sum of theirs; left and right wheels
//! of one axle have equal PSDs. A seat at `(x_s, y_s)` moves
//! `z − x_s θ + y_s φ`.
//!
//! **Frequency domain, general cross-spectral evaluation**
//! ([`FullCar::cross_spectral_metrics`], the second method): per frequency
//! the 7 × 7 complex system is solved for the left track's unit input
//! (`[1, 0, E, 0]`) and the right's (`[0, 1, 0, E]`), giving each output's
//! `H_L`, `H_R`; its PSD is
//! `G (|H_L|² + |H_R|² + 2 γ Re(H_L H_R*))`.
//!
//! **Roll gradient** (steady cornering, Gillespie 1992, *Fundamentals of
//! Vehicle Dynamics*, ch. 8): `φ/a_y = m h / (K_φ − m g h)` \[rad per m/s²\]
//! with `h` the CG height above the roll axis and
//! `K_φ = Σ_axles (k_s B²/2 + K_arb)` the suspension roll stiffness (the
//! tyres' compliance is left out, as in that formula). Multiply by
//! `g · 180/π` for degrees per g.

use super::car_plant::CarSignals;
use super::corners::run_passive;
use super::halfcar::{
    Axle, AxleHistory, AxleMetrics, BodyModes, GRAVITY, HalfCar, HalfCarGrid, Wheel, check_tracks,
    check_wheelbase, thesis_passive,
};
use super::mdof::Mdof;
use super::spectral::{omega, quadrature};
use super::track::{Coherence, Track, TrackPair};
use super::weighting::{WeFilter, vibration_total_value};
use crate::error::{ModelError, non_negative, positive, within};
use crate::iso2631::WkFilter;
use crate::road::{Band, RoadInput};
use crate::sim::rms;
use crate::vehicle::Suspension;
use nalgebra::DMatrix;
use rustfft::num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Wheel order of every per-wheel array: left front, right front, left
/// rear, right rear.
pub const WHEELS: [&str; 4] = ["LF", "RF", "LR", "RR"];

/// Full-car parameters (module doc); validated by [`FullCar::new`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FullCarParams {
    /// Sprung mass \[kg\].
    pub ms: f64,
    /// Pitch inertia about the CG \[kg·m²\].
    pub iy: f64,
    /// Roll inertia about the CG \[kg·m²\].
    pub ix: f64,
    /// Front axle distance ahead of the CG \[m\].
    pub a: f64,
    /// Rear axle distance behind the CG \[m\].
    pub b: f64,
    /// Wheelbase \[m\]; must equal `a + b`.
    pub wheelbase: f64,
    /// Track width (both axles) \[m\].
    pub track: f64,
    /// Front corners (per wheel).
    pub front: Axle,
    /// Rear corners (per wheel).
    pub rear: Axle,
    /// Front anti-roll bar roll stiffness \[N·m/rad\] (≥ 0).
    pub anti_roll_front: f64,
    /// Rear anti-roll bar roll stiffness \[N·m/rad\] (≥ 0).
    pub anti_roll_rear: f64,
    /// Seat position ahead of the CG \[m\].
    pub seat_x: f64,
    /// Seat position left of the centre line \[m\].
    pub seat_y: f64,
    /// CG height above the roll axis \[m\] (roll gradient only).
    pub roll_arm: f64,
}

/// A validated full car.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FullCar {
    p: FullCarParams,
}

impl FullCar {
    /// Validates: masses and inertias > 0, `a`, `b`, `track` > 0,
    /// `a + b = wheelbase` (1e-9 relative), anti-roll stiffnesses ≥ 0,
    /// `|seat_x| ≤ L`, `|seat_y| ≤ B/2`, `roll_arm ≥ 0`.
    pub fn new(p: FullCarParams) -> Result<Self, ModelError> {
        positive("sprung mass", "ms", p.ms, "kg")?;
        positive("pitch inertia", "iy", p.iy, "kg·m²")?;
        positive("roll inertia", "ix", p.ix, "kg·m²")?;
        positive("front axle distance from the CG", "a", p.a, "m")?;
        positive("rear axle distance from the CG", "b", p.b, "m")?;
        check_wheelbase(p.a, p.b, p.wheelbase)?;
        positive("track width", "track", p.track, "m")?;
        non_negative(
            "front anti-roll stiffness",
            "anti_roll_front",
            p.anti_roll_front,
            "N·m/rad",
        )?;
        non_negative(
            "rear anti-roll stiffness",
            "anti_roll_rear",
            p.anti_roll_rear,
            "N·m/rad",
        )?;
        within(
            "seat position ahead of the CG",
            "seat_x",
            p.seat_x,
            "m",
            -p.wheelbase,
            p.wheelbase,
        )?;
        let half = 0.5 * p.track;
        within(
            "seat position left of the centre line",
            "seat_y",
            p.seat_y,
            "m",
            -half,
            half,
        )?;
        non_negative("CG height above the roll axis", "roll_arm", p.roll_arm, "m")?;
        Ok(Self { p })
    }

    /// The documented parameter set: the SUV of [`HalfCar::suv`] on both
    /// sides.
    ///
    /// | quantity | value | source |
    /// |---|---|---|
    /// | `ms` | 2018 kg | 4 × the thesis' 504.5 kg corner ("about 2 t") |
    /// | `a`, `b`, wheelbase | 1.40, 1.40, 2.80 m | as [`HalfCar::suv`] |
    /// | `iy` | 4350.8 kg·m² | dynamic index 1.1, as [`HalfCar::suv`] |
    /// | `ix` | 852.6 kg·m² | roll radius of gyration 0.65 m (about 0.4 × track), representative |
    /// | track `B` | 1.62 m | mid-size SUV, representative |
    /// | corners | 45.45 kg, 170 kN/m, 26.4 kN/m, 3 kN·s/m | thesis |
    /// | anti-roll bars | 30 / 15 kN·m/rad front / rear | front-biased passenger-car practice, representative |
    /// | seat | 0.30 m ahead, 0.37 m left of the CG | left-hand-drive driver's seat, representative |
    /// | roll arm `h` | 0.55 m | CG above the roll axis, representative (roll gradient 6.0 °/g) |
    pub fn suv() -> Self {
        let axle = Axle {
            wheel: Wheel::thesis(),
            suspension: thesis_passive(),
        };
        let ms = 2018.0;
        Self {
            p: FullCarParams {
                ms,
                iy: 1.1 * ms * 1.4 * 1.4,
                ix: ms * 0.65 * 0.65,
                a: 1.4,
                b: 1.4,
                wheelbase: 2.8,
                track: 1.62,
                front: axle,
                rear: axle,
                anti_roll_front: 30e3,
                anti_roll_rear: 15e3,
                seat_x: 0.30,
                seat_y: 0.37,
                roll_arm: 0.55,
            },
        }
    }

    /// The parameters.
    pub fn params(&self) -> &FullCarParams {
        &self.p
    }

    /// The same car with other suspensions and anti-roll bars
    /// (`anti_roll` front, rear \[N·m/rad\], ≥ 0).
    pub fn with_design(
        &self,
        front: Suspension,
        rear: Suspension,
        anti_roll: (f64, f64),
    ) -> Result<Self, ModelError> {
        let mut p = self.p;
        p.front.suspension = front;
        p.rear.suspension = rear;
        p.anti_roll_front = anti_roll.0;
        p.anti_roll_rear = anti_roll.1;
        Self::new(p)
    }

    /// Wheelbase \[m\].
    pub fn wheelbase(&self) -> f64 {
        self.p.a + self.p.b
    }

    /// The symmetric part: the half car of one side (`m/2`, `I_y/2`, one
    /// corner per axle, the seat's `x`).
    pub fn symmetric_half(&self) -> HalfCar {
        let p = &self.p;
        HalfCar::new(
            0.5 * p.ms,
            0.5 * p.iy,
            p.a,
            p.b,
            self.wheelbase(),
            p.front,
            p.rear,
            p.seat_x,
        )
        .unwrap_or_else(|_| unreachable!("derived from validated parameters"))
    }

    /// Static wheel loads per wheel, front and rear \[N\].
    pub fn static_wheel_loads(&self) -> (f64, f64) {
        self.symmetric_half().static_wheel_loads()
    }

    /// Suspension roll stiffness `K_φ = Σ_axles (k_s B²/2 + K_arb)`
    /// \[N·m/rad\].
    pub fn roll_stiffness(&self) -> f64 {
        let p = &self.p;
        let b2 = p.track * p.track;
        p.front.suspension.ks() * b2 / 2.0
            + p.rear.suspension.ks() * b2 / 2.0
            + p.anti_roll_front
            + p.anti_roll_rear
    }

    /// Roll gradient `m h / (K_φ − m g h)` \[rad per m/s²\] (module doc);
    /// `+∞` when the roll stiffness does not exceed `m g h`.
    pub fn roll_gradient(&self) -> f64 {
        let mh = self.p.ms * self.p.roll_arm;
        let net = self.roll_stiffness() - mh * GRAVITY;
        if net > 0.0 { mh / net } else { f64::INFINITY }
    }

    /// Body bounce and pitch modes (of the symmetric half) and the roll
    /// frequency `sqrt(Σ_axles K_s K_t/(K_s + K_t) / I_x) / 2π` \[Hz\], with
    /// per-axle suspension roll stiffness `K_s = k_s B²/2 + K_arb` and tyre
    /// roll stiffness `K_t = k_t B²/2` in series.
    pub fn body_modes(&self) -> (BodyModes, f64) {
        let p = &self.p;
        let b2 = p.track * p.track / 2.0;
        let axle = |x: &Axle, arb: f64| {
            let ks = x.suspension.ks() * b2 + arb;
            let kt = x.wheel.kt() * b2;
            ks * kt / (ks + kt)
        };
        let k = axle(&p.front, p.anti_roll_front) + axle(&p.rear, p.anti_roll_rear);
        (self.symmetric_half().body_modes(), (k / p.ix).sqrt() / TAU)
    }

    /// Corner geometry: the stroke (suspension deflection) of corner `i`
    /// (order of [`WHEELS`]) is `G_i · q` with `G_i = [1, −x_i, y_i, 0…,
    /// −1 (wheel i), …]`, `(x_i, y_i)` the corner's position from the CG
    /// (`x` forward, `y` left, pitch nose down and roll left up positive).
    pub fn stroke_rows(&self) -> [[f64; 7]; 4] {
        let p = &self.p;
        let h = 0.5 * p.track;
        std::array::from_fn(|i| {
            let (x, y) = match i {
                0 => (p.a, h),
                1 => (p.a, -h),
                2 => (-p.b, h),
                _ => (-p.b, -h),
            };
            let mut g = [0.0; 7];
            g[0] = 1.0;
            g[1] = -x;
            g[2] = y;
            g[3 + i] = -1.0;
            g
        })
    }

    /// The linear model `M q'' + C q' + K q = B r`, `q` and `r` in the order
    /// of the module doc.
    pub fn model(&self) -> Mdof {
        let p = &self.p;
        let (f, r) = (p.front.suspension, p.rear.suspension);
        self.corner_model(&[f, f, r, r])
    }

    /// [`FullCar::model`] with suspension `s[i]` at corner `i` (order of
    /// [`WHEELS`]) instead of the axles' own: the model a semi-active car
    /// runs while its corners hold different settings. With every corner on
    /// its axle's suspension it is [`FullCar::model`], value for value.
    pub fn corner_model(&self, corners: &[Suspension; 4]) -> Mdof {
        let p = &self.p;
        let rows = self.stroke_rows();
        let axle = |i: usize| if i < 2 { &p.front } else { &p.rear };
        let mut k = DMatrix::<f64>::zeros(7, 7);
        let mut c = DMatrix::<f64>::zeros(7, 7);
        for (i, g) in rows.iter().enumerate() {
            let (ks, cs) = (corners[i].ks(), corners[i].cs());
            for r in 0..7 {
                for s in 0..7 {
                    k[(r, s)] += ks * g[r] * g[s];
                    c[(r, s)] += cs * g[r] * g[s];
                }
            }
            k[(3 + i, 3 + i)] += axle(i).wheel.kt();
        }
        for (l, arb) in [(0usize, p.anti_roll_front), (2, p.anti_roll_rear)] {
            let diff: Vec<f64> = (0..7).map(|j| rows[l][j] - rows[l + 1][j]).collect();
            let kb = arb / (p.track * p.track);
            for r in 0..7 {
                for s in 0..7 {
                    k[(r, s)] += kb * diff[r] * diff[s];
                }
            }
        }
        let mut input = DMatrix::<f64>::zeros(7, 4);
        for i in 0..4 {
            input[(3 + i, i)] = axle(i).wheel.kt();
        }
        let mass = vec![
            p.ms,
            p.iy,
            p.ix,
            p.front.wheel.mus(),
            p.front.wheel.mus(),
            p.rear.wheel.mus(),
            p.rear.wheel.mus(),
        ];
        Mdof::new(mass, k, c, input)
    }

    /// Frequency-domain metrics by the general cross-spectral evaluation
    /// (module doc): a 7 × 7 complex solve per node, about 4000 nodes; slow
    /// (milliseconds), the reference for [`FullCarGrid`].
    pub fn cross_spectral_metrics(
        &self,
        road: RoadInput,
        band: Band,
        nodes: usize,
        coherence: Coherence,
    ) -> Result<FullCarMetrics, ModelError> {
        coherence.validate()?;
        let p = &self.p;
        let model = self.model();
        let tau = self.wheelbase() / road.speed();
        let h = 0.5 * p.track;
        let corner_xy = [(p.a, h), (p.a, -h), (-p.b, h), (-p.b, -h)];
        let mut s = Sums::default();
        let one = Complex64::new(1.0, 0.0);
        let zero = Complex64::new(0.0, 0.0);
        for n in quadrature(road, band, nodes) {
            let w = omega(&n);
            let e = Complex64::from_polar(1.0, -w * tau);
            let g = coherence.gamma(n.f / road.speed(), p.track);
            let hl = model.response(n.f, &[one, zero, e, zero]);
            let hr = model.response(n.f, &[zero, one, zero, e]);
            let rin_l = [one, zero, e, zero];
            let rin_r = [zero, one, zero, e];
            // |H_L|² + |H_R|² + 2γ Re(H_L H_R*), in the form that cannot go
            // negative by rounding: γ |H_L + H_R|² + (1 − γ)(|H_L|² + |H_R|²).
            let psd = |yl: Complex64, yr: Complex64| {
                g * (yl + yr).norm_sqr() + (1.0 - g) * (yl.norm_sqr() + yr.norm_sqr())
            };
            let w4 = w.powi(4);
            for (i, &(x, y)) in corner_xy.iter().enumerate() {
                let ul = hl[0] - hl[1] * x + hl[2] * y;
                let ur = hr[0] - hr[1] * x + hr[2] * y;
                let acc = psd(ul, ur) * w4;
                s.wheel[i][0] += acc * n.q;
                s.wheel[i][1] += acc * n.qk;
                s.wheel[i][2] += psd(ul - hl[3 + i], ur - hr[3 + i]) * n.q;
                s.wheel[i][3] += psd(hl[3 + i] - rin_l[i], hr[3 + i] - rin_r[i]) * n.q;
                s.wheel[i][4] += psd(hl[3 + i], hr[3 + i]) * w4 * n.q;
            }
            s.bounce += psd(hl[0], hr[0]) * w4 * n.q;
            let pitch = psd(hl[1], hr[1]) * w4;
            s.pitch += pitch * n.q;
            s.pitch_we += pitch * n.qe;
            let roll = psd(hl[2], hr[2]) * w4;
            s.roll += roll * n.q;
            s.roll_we += roll * n.qe;
            let seat = psd(
                hl[0] - hl[1] * p.seat_x + hl[2] * p.seat_y,
                hr[0] - hr[1] * p.seat_x + hr[2] * p.seat_y,
            ) * w4;
            s.seat += seat * n.q;
            s.seat_wk += seat * n.qk;
            s.seat_third += seat * n.qt;
        }
        Ok(s.metrics(self))
    }
}

/// Mean squares of the full car, before the square roots.
#[derive(Debug, Clone, Copy, Default)]
struct Sums {
    /// Per wheel: body accel, body accel Wk, rattle, tyre, unsprung accel.
    wheel: [[f64; 5]; 4],
    bounce: f64,
    pitch: f64,
    pitch_we: f64,
    roll: f64,
    roll_we: f64,
    seat: f64,
    seat_wk: f64,
    seat_third: f64,
}

impl Sums {
    fn metrics(&self, car: &FullCar) -> FullCarMetrics {
        let (lf, lr) = car.static_wheel_loads();
        let p = &car.p;
        let wheels = std::array::from_fn(|i| {
            let (kt, load) = if i < 2 {
                (p.front.wheel.kt(), lf)
            } else {
                (p.rear.wheel.kt(), lr)
            };
            let w = &self.wheel[i];
            let y = w[3].sqrt();
            AxleMetrics {
                body_accel_rms: w[0].sqrt(),
                body_accel_wk_rms: w[1].sqrt(),
                suspension_deflection_rms: w[2].sqrt(),
                tire_deflection_rms: y,
                dynamic_tire_load_rms: kt * y,
                dynamic_load_coefficient: kt * y / load,
                unsprung_accel_rms: w[4].sqrt(),
            }
        });
        let (swk, pwe, rwe) = (
            self.seat_wk.sqrt(),
            self.pitch_we.sqrt(),
            self.roll_we.sqrt(),
        );
        FullCarMetrics {
            wheels,
            bounce_accel_rms: self.bounce.sqrt(),
            pitch_accel_rms: self.pitch.sqrt(),
            pitch_accel_we_rms: pwe,
            roll_accel_rms: self.roll.sqrt(),
            roll_accel_we_rms: rwe,
            seat_accel_rms: self.seat.sqrt(),
            seat_accel_wk_rms: swk,
            vibration_total_value: vibration_total_value(swk, pwe, rwe),
            seat_third_octave_rms: if self.seat_third.is_nan() {
                None
            } else {
                Some(self.seat_third.sqrt())
            },
        }
    }
}

/// RMS metrics of a full car on one road, frequency or time domain.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct FullCarMetrics {
    /// Per wheel in [`WHEELS`] order (body point over the wheel, rattle,
    /// tyre, unsprung).
    pub wheels: [AxleMetrics; 4],
    /// Bounce acceleration at the CG \[m/s²\].
    pub bounce_accel_rms: f64,
    /// Pitch acceleration \[rad/s²\].
    pub pitch_accel_rms: f64,
    /// Pitch acceleration, `We` weighted \[rad/s²\].
    pub pitch_accel_we_rms: f64,
    /// Roll acceleration \[rad/s²\].
    pub roll_accel_rms: f64,
    /// Roll acceleration, `We` weighted \[rad/s²\].
    pub roll_accel_we_rms: f64,
    /// Seat vertical acceleration `z'' − x_s θ'' + y_s φ''` \[m/s²\].
    pub seat_accel_rms: f64,
    /// The same, continuous-`Wk` weighted \[m/s²\].
    pub seat_accel_wk_rms: f64,
    /// ISO 2631-1 vibration total value at the seat: seat `Wk`, pitch and
    /// roll `We` with factors 0.40 and 0.63 m/rad \[m/s²\].
    pub vibration_total_value: f64,
    /// One-third-octave `Wk` seat value \[m/s²\] (frequency domain only).
    pub seat_third_octave_rms: Option<f64>,
}

/// Quadrature for one road, band, wheelbase, track width and coherence:
/// the symmetric half car's grid plus the per-node PSD splits
/// `(1 ± γ)/2` (module doc). Build once, evaluate many designs.
#[derive(Debug, Clone)]
pub struct FullCarGrid {
    half: HalfCarGrid,
    sym: Vec<f64>,
    anti: Vec<f64>,
    track: f64,
    coherence: Coherence,
}

impl FullCarGrid {
    /// Builds the grid (about `nodes` nodes) for `road` over `band`, a
    /// rear delay of `wheelbase / speed` and the coherence `γ(f/v)` across
    /// `track` \[m\].
    pub fn new(
        road: RoadInput,
        band: Band,
        nodes: usize,
        wheelbase: f64,
        track: f64,
        coherence: Coherence,
    ) -> Result<Self, ModelError> {
        coherence.validate()?;
        positive("track width", "track", track, "m")?;
        let half = HalfCarGrid::new(road, band, nodes, wheelbase)?;
        let gam: Vec<f64> = half
            .w
            .iter()
            .map(|w| {
                coherence
                    .gamma(w / TAU / road.speed(), track)
                    .clamp(0.0, 1.0)
            })
            .collect();
        Ok(Self {
            sym: gam.iter().map(|g| 0.5 * (1.0 + g)).collect(),
            anti: gam.iter().map(|g| 0.5 * (1.0 - g)).collect(),
            half,
            track,
            coherence,
        })
    }

    /// A grid for `car`'s wheelbase and track.
    pub fn for_car(
        car: &FullCar,
        road: RoadInput,
        band: Band,
        nodes: usize,
        coherence: Coherence,
    ) -> Result<Self, ModelError> {
        Self::new(road, band, nodes, car.wheelbase(), car.p.track, coherence)
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.half.len()
    }
    /// Whether there are no nodes.
    pub fn is_empty(&self) -> bool {
        self.half.is_empty()
    }
    /// The coherence model.
    pub fn coherence(&self) -> Coherence {
        self.coherence
    }
    /// The track width of the coherence \[m\].
    pub fn track(&self) -> f64 {
        self.track
    }

    /// All frequency-domain metrics of `car` (symmetric kernel, module
    /// doc). The car's wheelbase and track should be the grid's.
    pub fn evaluate(&self, car: &FullCar) -> FullCarMetrics {
        let half = car.symmetric_half();
        let s = self.half.sums_scaled(&half, Some(&self.sym));
        let a = self.anti_sums(car);
        let mut t = Sums::default();
        // sym index → (front, rear) pairs: acc 0/1, acc_wk 2/3, tyre 4/5,
        // rattle 6/7, unsprung 8/9.
        for (i, axle) in [(0usize, 0usize), (1, 0), (2, 1), (3, 1)] {
            let w = &mut t.wheel[i];
            w[0] = s[axle] + a[axle];
            w[1] = s[2 + axle] + a[2 + axle];
            w[2] = s[6 + axle] + a[6 + axle];
            w[3] = s[4 + axle] + a[4 + axle];
            w[4] = s[8 + axle] + a[8 + axle];
        }
        t.bounce = s[10];
        t.pitch = s[11];
        t.pitch_we = s[12];
        t.roll = a[10];
        t.roll_we = a[11];
        t.seat = s[13] + a[12];
        t.seat_third = s[14] + a[13];
        t.seat_wk = s[15] + a[14];
        t.metrics(car)
    }

    /// Mean squares of the antisymmetric part: `[acc_f, acc_r, acc_wk_f,
    /// acc_wk_r, tyre_f, tyre_r, rattle_f, rattle_r, unsprung_f,
    /// unsprung_r, roll, roll_we, seat, seat_third_octave, seat_wk]`.
    fn anti_sums(&self, car: &FullCar) -> [f64; 15] {
        let p = &car.p;
        let g = &self.half;
        let h = 0.5 * p.track;
        let h2 = h * h;
        let j = 0.5 * p.ix;
        let b2 = p.track * p.track;
        let kf = p.front.suspension.ks() + 2.0 * p.anti_roll_front / b2;
        let kr = p.rear.suspension.ks() + 2.0 * p.anti_roll_rear / b2;
        let (cf, cr) = (p.front.suspension.cs(), p.rear.suspension.cs());
        let (muf, ktf) = (p.front.wheel.mus(), p.front.wheel.kt());
        let (mur, ktr) = (p.rear.wheel.mus(), p.rear.wheel.kt());
        let ys = p.seat_y;
        let mut acc = [0.0f64; 15];
        for i in 0..g.w.len() {
            let (w, w2) = (g.w[i], g.w2[i]);
            let w4 = w2 * w2;
            let (er, ei) = (g.cos[i], -g.sin[i]);
            let sfi = w * cf;
            let sri = w * cr;
            let pf = ktf - w2 * muf;
            let pr = ktr - w2 * mur;
            let (dfr, dfi) = (kf + pf, sfi);
            let (drr, dri) = (kr + pr, sri);
            // D_f D_r
            let ddr = dfr * drr - dfi * dri;
            let ddi = dfr * dri + dfi * drr;
            // s_f P_f D_r and s_r P_r D_f
            let (spf_r, spf_i) = (kf * pf, sfi * pf);
            let (spr_r, spr_i) = (kr * pr, sri * pr);
            let a1r = spf_r * drr - spf_i * dri;
            let a1i = spf_r * dri + spf_i * drr;
            let a2r = spr_r * dfr - spr_i * dfi;
            let a2i = spr_r * dfi + spr_i * dfr;
            let detr = -w2 * j * ddr + h2 * (a1r + a2r);
            let deti = -w2 * j * ddi + h2 * (a1i + a2i);
            let inv = 1.0 / (detr * detr + deti * deti);
            // s_f k_tf D_r and s_r k_tr E D_f
            let (skf_r, skf_i) = (kf * ktf, sfi * ktf);
            let b1r = skf_r * drr - skf_i * dri;
            let b1i = skf_r * dri + skf_i * drr;
            let (ser, sei) = (
                kr * ktr * er - sri * ktr * ei,
                kr * ktr * ei + sri * ktr * er,
            );
            let b2r = ser * dfr - sei * dfi;
            let b2i = ser * dfi + sei * dfr;
            // Δ φ
            let phr = h * (b1r + b2r);
            let phi = h * (b1i + b2i);
            // s_f s_r
            let ssr = kf * kr - sfi * sri;
            let ssi = kf * sri + sfi * kr;
            // Δ w_f = h² s_f k_tf D_r + h² s_f s_r k_tr E + k_tf (h² s_r P_r − ω² J D_r)
            let (sser, ssei) = (ssr * er - ssi * ei, ssr * ei + ssi * er);
            let wfr = h2 * b1r + h2 * ktr * sser + ktf * (h2 * spr_r - w2 * j * drr);
            let wfi = h2 * b1i + h2 * ktr * ssei + ktf * (h2 * spr_i - w2 * j * dri);
            // Δ w_r = h² s_r k_tr E D_f + h² s_f s_r k_tf + k_tr E (h² s_f P_f − ω² J D_f)
            let (xr, xi) = (h2 * spf_r - w2 * j * dfr, h2 * spf_i - w2 * j * dfi);
            let wrr = h2 * b2r + h2 * ktf * ssr + ktr * (xr * er - xi * ei);
            let wri = h2 * b2i + h2 * ktf * ssi + ktr * (xr * ei + xi * er);
            // outputs over Δ
            let (ufr, ufi) = (h * phr, h * phi); // body point, both axles: h φ
            let rfr = ufr - wfr;
            let rfi = ufi - wfi;
            let rrr = ufr - wrr;
            let rri = ufi - wri;
            let yfr = wfr - detr;
            let yfi = wfi - deti;
            let yrr = wrr - (detr * er - deti * ei);
            let yri = wri - (detr * ei + deti * er);
            let wq = inv * self.anti[i];
            let wa = w4 * wq;
            let (qi, qti, qki, qei) = (g.q[i], g.qt[i], g.qk[i], g.qe[i]);
            let ab = (ufr * ufr + ufi * ufi) * wa;
            acc[0] += ab * qi;
            acc[1] += ab * qi;
            acc[2] += ab * qki;
            acc[3] += ab * qki;
            acc[4] += (yfr * yfr + yfi * yfi) * wq * qi;
            acc[5] += (yrr * yrr + yri * yri) * wq * qi;
            acc[6] += (rfr * rfr + rfi * rfi) * wq * qi;
            acc[7] += (rrr * rrr + rri * rri) * wq * qi;
            acc[8] += (wfr * wfr + wfi * wfi) * wa * qi;
            acc[9] += (wrr * wrr + wri * wri) * wa * qi;
            let ra = (phr * phr + phi * phi) * wa;
            acc[10] += ra * qi;
            acc[11] += ra * qei;
            let sa = ra * ys * ys;
            acc[12] += sa * qi;
            acc[13] += sa * qti;
            acc[14] += sa * qki;
        }
        acc
    }
}

/// Time histories of a full-car simulation, one entry per sample.
#[derive(Debug, Clone, Default)]
pub struct FullCarHistory {
    /// Step \[s\].
    pub dt: f64,
    /// Bounce at the CG \[m\].
    pub bounce: Vec<f64>,
    /// Pitch \[rad\] (nose down positive).
    pub pitch: Vec<f64>,
    /// Roll \[rad\] (left side up positive).
    pub roll: Vec<f64>,
    /// Bounce acceleration \[m/s²\].
    pub bounce_accel: Vec<f64>,
    /// Pitch acceleration \[rad/s²\].
    pub pitch_accel: Vec<f64>,
    /// Roll acceleration \[rad/s²\].
    pub roll_accel: Vec<f64>,
    /// Seat vertical acceleration \[m/s²\].
    pub seat_accel: Vec<f64>,
    /// Per wheel in [`WHEELS`] order.
    pub wheels: [AxleHistory; 4],
}

impl FullCarHistory {
    /// RMS metrics (the time-domain twin of [`FullCarGrid::evaluate`]);
    /// filtered signals skip the first `settle` samples.
    pub fn metrics(&self, car: &FullCar, settle: usize) -> FullCarMetrics {
        let (lf, lr) = car.static_wheel_loads();
        let p = &car.p;
        let wheels = std::array::from_fn(|i| {
            let (kt, load) = if i < 2 {
                (p.front.wheel.kt(), lf)
            } else {
                (p.rear.wheel.kt(), lr)
            };
            self.wheels[i].metrics(self.dt, kt, load, settle)
        });
        let seat = WkFilter::apply(self.dt, &self.seat_accel);
        let pitch = WeFilter::apply(self.dt, &self.pitch_accel);
        let roll = WeFilter::apply(self.dt, &self.roll_accel);
        let k = settle.min(seat.len());
        let (swk, pwe, rwe) = (rms(&seat[k..]), rms(&pitch[k..]), rms(&roll[k..]));
        FullCarMetrics {
            wheels,
            bounce_accel_rms: rms(&self.bounce_accel),
            pitch_accel_rms: rms(&self.pitch_accel),
            pitch_accel_we_rms: pwe,
            roll_accel_rms: rms(&self.roll_accel),
            roll_accel_we_rms: rwe,
            seat_accel_rms: rms(&self.seat_accel),
            seat_accel_wk_rms: swk,
            vibration_total_value: vibration_total_value(swk, pwe, rwe),
            seat_third_octave_rms: None,
        }
    }
}

/// Simulates the passive `car` with `front` the two tracks at the front
/// axle and `rear` the same a wheelbase later ([`TrackPair::delayed`]), by
/// the exact discretisation from the stationary state.
pub fn simulate(
    car: &FullCar,
    front: &TrackPair,
    rear: &TrackPair,
) -> Result<FullCarHistory, ModelError> {
    let inputs: [&Track; 4] = [&front.left, &front.right, &rear.left, &rear.right];
    let dt = check_tracks(&inputs)?;
    let n = front.left.steps();
    let p = car.p;
    let h = 0.5 * p.track;
    let corner = [(p.a, h), (p.a, -h), (-p.b, h), (-p.b, -h)];
    let mut out = FullCarHistory {
        dt,
        bounce: Vec::with_capacity(n),
        pitch: Vec::with_capacity(n),
        roll: Vec::with_capacity(n),
        bounce_accel: Vec::with_capacity(n),
        pitch_accel: Vec::with_capacity(n),
        roll_accel: Vec::with_capacity(n),
        seat_accel: Vec::with_capacity(n),
        wheels: std::array::from_fn(|_| AxleHistory::with_capacity(n)),
    };
    run_passive(*car, dt, inputs, |_, s: &CarSignals<7, 14, 4>| {
        let (x, a, r) = (&s.x, &s.acc, &s.road);
        out.bounce.push(x[0]);
        out.pitch.push(x[1]);
        out.roll.push(x[2]);
        out.bounce_accel.push(a[0]);
        out.pitch_accel.push(a[1]);
        out.roll_accel.push(a[2]);
        out.seat_accel
            .push(a[0] - p.seat_x * a[1] + p.seat_y * a[2]);
        for (i, &(cx, cy)) in corner.iter().enumerate() {
            let w = &mut out.wheels[i];
            w.body_accel.push(a[0] - cx * a[1] + cy * a[2]);
            w.suspension_deflection
                .push(x[0] - cx * x[1] + cy * x[2] - x[3 + i]);
            w.tire_deflection.push(x[3 + i] - r[i]);
            w.unsprung_accel.push(a[3 + i]);
        }
    })?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::{Course, Segment};
    use crate::vehicles::halfcar::HalfCarMetrics;
    use crate::vehicles::track::{segment_speeds, synthesize_pair};

    fn rel(a: f64, b: f64) -> f64 {
        (a / b - 1.0).abs()
    }

    fn road() -> RoadInput {
        RoadInput::new(64e-6, 100.0 / 3.6).unwrap()
    }

    /// An uneven car: different axles, bars and an off-centre seat.
    fn uneven() -> FullCar {
        let mut p = *FullCar::suv().params();
        p.a = 1.25;
        p.b = 1.55;
        p.front = Axle {
            wheel: Wheel::new(48.0, 180e3).unwrap(),
            suspension: Suspension::new(24000.0, 2600.0).unwrap(),
        };
        p.rear = Axle {
            wheel: Wheel::new(42.0, 165e3).unwrap(),
            suspension: Suspension::new(31000.0, 3400.0).unwrap(),
        };
        p.anti_roll_front = 25e3;
        p.anti_roll_rear = 8e3;
        FullCar::new(p).unwrap()
    }

    fn flat(m: &FullCarMetrics) -> Vec<f64> {
        let mut v = vec![
            m.bounce_accel_rms,
            m.pitch_accel_rms,
            m.pitch_accel_we_rms,
            m.roll_accel_rms,
            m.roll_accel_we_rms,
            m.seat_accel_rms,
            m.seat_accel_wk_rms,
        ];
        for w in &m.wheels {
            v.extend([
                w.body_accel_rms,
                w.body_accel_wk_rms,
                w.suspension_deflection_rms,
                w.tire_deflection_rms,
                w.unsprung_accel_rms,
            ]);
        }
        v
    }

    /// The symmetric/antisymmetric kernel against the general
    /// cross-spectral 7 × 7 solve (second method), for an uneven car with
    /// the exponential coherence and the wheelbase delay: every metric
    /// within 1e-9 relative.
    #[test]
    fn symmetric_kernel_matches_cross_spectral_solve() {
        let car = uneven();
        let coh = Coherence::Exponential { rho: 2.0 };
        let fast = FullCarGrid::for_car(&car, road(), Band::THESIS, 2000, coh)
            .unwrap()
            .evaluate(&car);
        let slow = car
            .cross_spectral_metrics(road(), Band::THESIS, 2000, coh)
            .unwrap();
        for (k, (x, y)) in flat(&fast).iter().zip(flat(&slow)).enumerate() {
            assert!(rel(*x, y) < 1e-9, "metric {k}: fast {x:e}, general {y:e}");
        }
        assert!(
            rel(
                fast.seat_third_octave_rms.unwrap(),
                slow.seat_third_octave_rms.unwrap()
            ) < 1e-9
        );
    }

    /// Fully correlated tracks: a laterally symmetric car does not roll
    /// (frequency domain: roll RMS exactly 0 in the symmetric kernel and
    /// below 1e-9 of the pitch RMS in the general solve; time domain below
    /// 1e-9 of the pitch RMS), and its bounce, pitch and wheel metrics are
    /// the half car's of one side within 1e-9.
    #[test]
    fn symmetric_car_on_correlated_tracks_does_not_roll() {
        let car = uneven();
        let fd = FullCarGrid::for_car(&car, road(), Band::THESIS, 4000, Coherence::Full)
            .unwrap()
            .evaluate(&car);
        assert_eq!(fd.roll_accel_rms, 0.0);
        let general = car
            .cross_spectral_metrics(road(), Band::THESIS, 1000, Coherence::Full)
            .unwrap();
        assert!(
            general.roll_accel_rms < 1e-9 * general.pitch_accel_rms,
            "{}",
            general.roll_accel_rms
        );
        let half = car.symmetric_half();
        let hm: HalfCarMetrics = HalfCarGrid::new(road(), Band::THESIS, 4000, car.wheelbase())
            .unwrap()
            .evaluate(&half);
        for (x, y) in [
            (fd.bounce_accel_rms, hm.bounce_accel_rms),
            (fd.pitch_accel_rms, hm.pitch_accel_rms),
            (
                fd.wheels[0].tire_deflection_rms,
                hm.front.tire_deflection_rms,
            ),
            (
                fd.wheels[3].suspension_deflection_rms,
                hm.rear.suspension_deflection_rms,
            ),
        ] {
            assert!(rel(x, y) < 1e-9, "{x} vs {y}");
        }
        let course = Course {
            segments: vec![Segment::new(256e-6, 100.0, 10.0).unwrap()],
        };
        let pair = synthesize_pair(&course, 1e-3, Band::THESIS, 1, Coherence::Full, 1.62).unwrap();
        let rear = pair
            .delayed(&segment_speeds(&course), car.wheelbase())
            .unwrap();
        let h = simulate(&car, &pair, &rear).unwrap();
        let (roll, pitch) = (rms(&h.roll), rms(&h.pitch));
        assert!(roll < 1e-9 * pitch, "roll {roll:e}, pitch {pitch:e}");
    }

    /// Frequency domain against time domain with the wheelbase delay and
    /// partially coherent tracks (exponential, ρ = 2): the SUV on 5 random
    /// roads of 200 s at 100 km/h; every RMS metric's seed mean within 3 %
    /// of the frequency-domain value (found: within 1.1 %, the largest the
    /// `We`-weighted roll). About 0.9 s in release.
    #[test]
    fn td_matches_fd() {
        let car = FullCar::suv();
        let coh = Coherence::Exponential { rho: 2.0 };
        let fd = FullCarGrid::for_car(&car, road(), Band::THESIS, 4000, coh)
            .unwrap()
            .evaluate(&car);
        let course = Course {
            segments: vec![Segment::new(64e-6, 100.0, 200.0).unwrap()],
        };
        let seeds = 5;
        let mut td = vec![0.0; flat(&fd).len()];
        for seed in 0..seeds {
            let pair = synthesize_pair(&course, 1e-3, Band::THESIS, seed, coh, 1.62).unwrap();
            let rear = pair
                .delayed(&segment_speeds(&course), car.wheelbase())
                .unwrap();
            let m = simulate(&car, &pair, &rear).unwrap().metrics(&car, 10_000);
            for (k, v) in flat(&m).iter().enumerate() {
                td[k] += v / seeds as f64;
            }
        }
        for (k, (t, f)) in td.iter().zip(flat(&fd)).enumerate() {
            assert!(rel(*t, f) < 0.03, "metric {k}: td {t:e}, fd {f:e}");
        }
    }

    /// The generic model's static roll stiffness is the documented
    /// `K_φ = Σ (k_s B²/2 + K_arb)`: with the wheels held (tyres very
    /// stiff), a roll moment `M` gives `φ = M / K_φ` (1e-6); and the roll
    /// gradient of the SUV is 6.0 °/g.
    #[test]
    fn roll_stiffness_and_gradient() {
        let mut p = *uneven().params();
        for ax in [&mut p.front, &mut p.rear] {
            ax.wheel = Wheel::new(ax.wheel.mus(), 1e12).unwrap();
        }
        let car = FullCar::new(p).unwrap();
        let m = car.model();
        let k = m.stiffness().clone();
        let mut f = nalgebra::DVector::<f64>::zeros(7);
        f[2] = 1000.0;
        let q = k.lu().solve(&f).unwrap();
        assert!(rel(q[2], 1000.0 / car.roll_stiffness()) < 1e-6, "{}", q[2]);
        let deg_per_g = FullCar::suv().roll_gradient() * GRAVITY * 180.0 / std::f64::consts::PI;
        assert!((deg_per_g - 6.03).abs() < 0.01, "{deg_per_g}");
    }

    /// Bad parameters name their field.
    #[test]
    fn rejects_bad_parameters() {
        let base = *FullCar::suv().params();
        let bad = |f: &dyn Fn(&mut FullCarParams)| {
            let mut p = base;
            f(&mut p);
            FullCar::new(p).unwrap_err().symbol
        };
        assert_eq!(bad(&|p| p.iy = 0.0), "iy");
        assert_eq!(bad(&|p| p.ix = -1.0), "ix");
        assert_eq!(bad(&|p| p.wheelbase = 2.9), "wheelbase");
        assert_eq!(bad(&|p| p.anti_roll_rear = -1.0), "anti_roll_rear");
        assert_eq!(bad(&|p| p.seat_y = 1.0), "seat_y");
        assert_eq!(
            FullCarGrid::new(
                road(),
                Band::THESIS,
                100,
                2.8,
                1.6,
                Coherence::Constant { gamma: 1.5 }
            )
            .unwrap_err()
            .symbol,
            "coherence"
        );
    }
}
