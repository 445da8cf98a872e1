//! Half car: bounce, pitch and front and rear wheel hop, with the rear wheel
//! on the front wheel's path a wheelbase later.
//!
//! **Model.** One longitudinal half of the vehicle (one side: two corners).
//! Axes after ISO 8855: `x` forward, `z` up; pitch `θ` positive nose down.
//! Coordinates `q = [z, θ, z_f, z_r]` from static equilibrium: body bounce
//! at the centre of gravity \[m\], pitch \[rad\], front and rear wheel
//! \[m\]. The axles are `a` ahead of and `b` behind the CG, wheelbase
//! `L = a + b`; the body points over the axles move `u_f = z − aθ`,
//! `u_r = z + bθ`. Per axle: unsprung mass `m_u`, tyre `k_t` (no damping),
//! spring `k_s`, damper `c_s` (one wheel's values: a thesis corner). With
//! suspension deflections `d_f = u_f − z_f`, `d_r = u_r − z_r`:
//!
//! ```text
//! m z''   = −F_f − F_r                       F_a = k_a d_a + c_a d_a'
//! I_y θ'' =  a F_f − b F_r
//! m_uf z_f'' = F_f − k_tf (z_f − r_f)
//! m_ur z_r'' = F_r − k_tr (z_r − r_r),       r_r(s) = r_f(s − L)
//! ```
//!
//! (the standard 4-DOF half car, e.g. Gillespie 1992, *Fundamentals of
//! Vehicle Dynamics*, ch. 5). In the frequency domain at speed `v` the rear
//! input is `R_r = R_f e^{−jωL/v}`; in the time domain it is the front track
//! a wheelbase later in distance ([`super::track`]).
//!
//! **Decoupling.** In the body-point coordinates `(u_f, u_r)` the body's
//! mass matrix is `(1/L²) [[m b² + I_y, m a b − I_y], [m a b − I_y, m a² + I_y]]`:
//! with `I_y = m a b` (dynamic index `I_y/(m a b) = 1`) it is diagonal and the
//! half car is two quarter cars of sprung mass `m b/L` (front) and `m a/L`
//! (rear), a test of everything here.
//!
//! **Frequency-domain kernel.** Per axle, with `s = k_s + jω c_s`,
//! `P = k_t − ω² m_u` and `D = s + P`, the wheel follows
//! `z_w = (s u + k_t r)/D`. Multiplying each body row by its `D`:
//!
//! ```text
//! N_f = s_f P_f − ω² M11 D_f,   N_r = s_r P_r − ω² M22 D_r,   Q = ω² M12
//! Δ   = N_f N_r − Q² D_f D_r
//! Δ u_f = N_r s_f k_tf R_f + Q D_f s_r k_tr R_r
//! Δ u_r = Q D_r s_f k_tf R_f + N_f s_r k_tr R_r
//! Δ z_f = k_tf R_f [N_r (s_f − ω² M11) − Q² D_r] + Q s_f s_r k_tr R_r
//! Δ z_r = k_tr R_r [N_f (s_r − ω² M22) − Q² D_f] + Q s_f s_r k_tf R_f
//! ```
//!
//! (the wheel rows reduced by `D` exactly: `s² + N = D (s − ω² M_ii)`), so
//! every output is a polynomial numerator over the one denominator `Δ`:
//! one reciprocal per frequency, no complex division and no allocation.
//! The checks: the generic LU solve of [`super::mdof`] (second method) and
//! the quarter cars of the decoupled case.
//!
//! **Outputs** (per unit front road): body points `u_f`, `u_r`; bounce
//! `z = (b u_f + a u_r)/L`; pitch `θ = (u_r − u_f)/L`; seat
//! `z_s = z − x_s θ` at `x_s` ahead of the CG; per axle suspension
//! deflection `u − z_w`, tyre deflection `z_w − r` (dynamic tyre load
//! `k_t (z_w − r)`), unsprung acceleration. Accelerations are `−ω²` times
//! displacements. RMS values integrate `|H|² G` over the band on the
//! quarter car's quadrature ([`super::spectral`]).

use super::car_plant::CarSignals;
use super::corners::run_passive;
use super::mdof::Mdof;
use super::spectral::{Node, omega, quadrature};
use super::track::{Track, segment_speeds};
use super::weighting::{WeFilter, vibration_total_value};
use crate::error::{ModelError, positive, within};
use crate::iso2631::WkFilter;
use crate::road::{Band, Course, RoadInput, synthesize};
use crate::sim::{MAX_DT, rms};
use crate::vehicle::Suspension;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Standard acceleration of gravity \[m/s²\] (static wheel loads).
pub const GRAVITY: f64 = 9.806_65;

/// The parts of one wheel a controller does not change.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Wheel {
    mus: f64,
    kt: f64,
}

impl Wheel {
    /// `mus` unsprung mass \[kg\] and `kt` tyre stiffness \[N/m\], each
    /// finite and > 0.
    pub fn new(mus: f64, kt: f64) -> Result<Self, ModelError> {
        Ok(Self {
            mus: positive("unsprung mass", "mus", mus, "kg")?,
            kt: positive("tire stiffness", "kt", kt, "N/m")?,
        })
    }
    /// The thesis' corner: 45.45 kg, 170 kN/m (reading notes §1).
    pub fn thesis() -> Self {
        Self {
            mus: 45.45,
            kt: 170e3,
        }
    }
    /// Unsprung mass \[kg\].
    pub fn mus(&self) -> f64 {
        self.mus
    }
    /// Tyre stiffness \[N/m\].
    pub fn kt(&self) -> f64 {
        self.kt
    }
}

/// One axle's wheel and suspension (per wheel).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Axle {
    /// Unsprung mass and tyre.
    pub wheel: Wheel,
    /// Spring and damper.
    pub suspension: Suspension,
}

/// The thesis' passive suspension, 26.4 kN/m and 3 kN·s/m.
pub(crate) fn thesis_passive() -> Suspension {
    Suspension::new(26400.0, 3000.0).unwrap_or_else(|_| unreachable!("positive constants"))
}

/// Checks `a + b = L` within 1e-9 relative; the error names the wheelbase.
pub(crate) fn check_wheelbase(a: f64, b: f64, wheelbase: f64) -> Result<(), ModelError> {
    positive("wheelbase", "wheelbase", wheelbase, "m")?;
    if ((a + b) / wheelbase - 1.0).abs() > 1e-9 {
        return Err(ModelError {
            quantity: "wheelbase",
            symbol: "wheelbase",
            value: wheelbase,
            unit: "m",
            allowed: format!(
                "equal to a + b = {} m (a = {a} m, b = {b} m), within 1e-9 relative",
                a + b
            ),
        });
    }
    Ok(())
}

/// A half car (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HalfCar {
    ms: f64,
    iy: f64,
    a: f64,
    b: f64,
    front: Axle,
    rear: Axle,
    seat_x: f64,
}

impl HalfCar {
    /// Validates and builds a half car: sprung mass `ms` \[kg\] and pitch
    /// inertia about the CG `iy` \[kg·m²\] of the half vehicle (> 0); axle
    /// distances from the CG `a` (front), `b` (rear) \[m\] (> 0) that must
    /// sum to `wheelbase` \[m\] (within 1e-9 relative); per-axle wheel and
    /// suspension; seat position `seat_x` \[m\] ahead of the CG, within
    /// `[−L, L]`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        ms: f64,
        iy: f64,
        a: f64,
        b: f64,
        wheelbase: f64,
        front: Axle,
        rear: Axle,
        seat_x: f64,
    ) -> Result<Self, ModelError> {
        positive("sprung mass", "ms", ms, "kg")?;
        positive("pitch inertia", "iy", iy, "kg·m²")?;
        positive("front axle distance from the CG", "a", a, "m")?;
        positive("rear axle distance from the CG", "b", b, "m")?;
        check_wheelbase(a, b, wheelbase)?;
        within(
            "seat position ahead of the CG",
            "seat_x",
            seat_x,
            "m",
            -wheelbase,
            wheelbase,
        )?;
        Ok(Self {
            ms,
            iy,
            a,
            b,
            front,
            rear,
            seat_x,
        })
    }

    /// The documented parameter set: one side of a mid-size SUV built from
    /// the thesis' corner.
    ///
    /// | quantity | value | source |
    /// |---|---|---|
    /// | sprung mass (half vehicle) `ms` | 1009 kg | 2 × 504.5 kg, the thesis' corner: 2018 kg sprung for the car, "about 2 t" |
    /// | `a`, `b`, wheelbase | 1.40, 1.40, 2.80 m | 50/50 static split, so each corner carries the thesis' 504.5 kg; 2.8 m is a mid-size SUV wheelbase |
    /// | pitch inertia `iy` | 1.1 · ms a b = 2175.4 kg·m² | dynamic index `I_y/(m a b)` = 1.1; passenger cars lie near 1 (Gillespie 1992, ch. 5) |
    /// | per wheel `mus`, `kt` | 45.45 kg, 170 kN/m | thesis (reading notes §1) |
    /// | per wheel `ks`, `cs` | 26.4 kN/m, 3.0 kN·s/m | thesis passive baseline |
    /// | seat `x_s` | 0.30 m ahead of the CG | a front seat of a 2.8 m wheelbase (representative) |
    ///
    /// The geometry and inertia are representative values, not one
    /// vehicle's measurements.
    pub fn suv() -> Self {
        let (ms, a, b) = (1009.0, 1.4, 1.4);
        let axle = Axle {
            wheel: Wheel::thesis(),
            suspension: thesis_passive(),
        };
        Self {
            ms,
            iy: 1.1 * ms * a * b,
            a,
            b,
            front: axle,
            rear: axle,
            seat_x: 0.30,
        }
    }

    /// The same car with other suspensions.
    pub fn with_suspensions(&self, front: Suspension, rear: Suspension) -> Self {
        let mut c = *self;
        c.front.suspension = front;
        c.rear.suspension = rear;
        c
    }

    /// The same car with another pitch inertia \[kg·m²\] (> 0).
    pub fn with_pitch_inertia(&self, iy: f64) -> Result<Self, ModelError> {
        Self::new(
            self.ms,
            iy,
            self.a,
            self.b,
            self.wheelbase(),
            self.front,
            self.rear,
            self.seat_x,
        )
    }

    /// The same car with the seat at `seat_x` \[m\] ahead of the CG.
    pub fn with_seat(&self, seat_x: f64) -> Result<Self, ModelError> {
        Self::new(
            self.ms,
            self.iy,
            self.a,
            self.b,
            self.wheelbase(),
            self.front,
            self.rear,
            seat_x,
        )
    }

    /// Sprung mass \[kg\].
    pub fn ms(&self) -> f64 {
        self.ms
    }
    /// Pitch inertia \[kg·m²\].
    pub fn iy(&self) -> f64 {
        self.iy
    }
    /// Front axle distance from the CG \[m\].
    pub fn a(&self) -> f64 {
        self.a
    }
    /// Rear axle distance from the CG \[m\].
    pub fn b(&self) -> f64 {
        self.b
    }
    /// Wheelbase `a + b` \[m\].
    pub fn wheelbase(&self) -> f64 {
        self.a + self.b
    }
    /// Front axle.
    pub fn front(&self) -> Axle {
        self.front
    }
    /// Rear axle.
    pub fn rear(&self) -> Axle {
        self.rear
    }
    /// Seat position ahead of the CG \[m\].
    pub fn seat_x(&self) -> f64 {
        self.seat_x
    }

    /// Static share of the sprung mass on the front and rear axle \[kg\]:
    /// `(ms b/L, ms a/L)`, the quarter cars of the decoupled case.
    pub fn sprung_shares(&self) -> (f64, f64) {
        let l = self.wheelbase();
        (self.ms * self.b / l, self.ms * self.a / l)
    }

    /// Static wheel loads \[N\]: `((ms b/L + m_uf) g, (ms a/L + m_ur) g)`.
    pub fn static_wheel_loads(&self) -> (f64, f64) {
        let (f, r) = self.sprung_shares();
        (
            (f + self.front.wheel.mus) * GRAVITY,
            (r + self.rear.wheel.mus) * GRAVITY,
        )
    }

    /// The body's mass matrix in body-point coordinates `(u_f, u_r)`:
    /// `(M11, M12, M22)` \[kg\] (module doc).
    pub fn body_point_masses(&self) -> (f64, f64, f64) {
        let (m, i, a, b) = (self.ms, self.iy, self.a, self.b);
        let l2 = (a + b) * (a + b);
        (
            (m * b * b + i) / l2,
            (m * a * b - i) / l2,
            (m * a * a + i) / l2,
        )
    }

    /// The linear model `M q'' + C q' + K q = B r` with `q = [z, θ, z_f, z_r]`
    /// and `r = [r_f, r_r]` (module doc).
    pub fn model(&self) -> Mdof {
        let (a, b) = (self.a, self.b);
        let gf = [1.0, -a, -1.0, 0.0];
        let gr = [1.0, b, 0.0, -1.0];
        let (f, r) = (self.front, self.rear);
        let mut k = DMatrix::<f64>::zeros(4, 4);
        let mut c = DMatrix::<f64>::zeros(4, 4);
        for i in 0..4 {
            for j in 0..4 {
                k[(i, j)] = f.suspension.ks() * gf[i] * gf[j] + r.suspension.ks() * gr[i] * gr[j];
                c[(i, j)] = f.suspension.cs() * gf[i] * gf[j] + r.suspension.cs() * gr[i] * gr[j];
            }
        }
        k[(2, 2)] += f.wheel.kt;
        k[(3, 3)] += r.wheel.kt;
        let mut input = DMatrix::<f64>::zeros(4, 2);
        input[(2, 0)] = f.wheel.kt;
        input[(3, 1)] = r.wheel.kt;
        Mdof::new(
            vec![self.ms, self.iy, f.wheel.mus, r.wheel.mus],
            k,
            c,
            input,
        )
    }

    /// Body bounce and pitch frequencies, per-axle ride frequencies and
    /// Olley's front/rear ratio (see [`BodyModes`]).
    pub fn body_modes(&self) -> BodyModes {
        let ride = |x: &Axle| {
            let (ks, kt) = (x.suspension.ks(), x.wheel.kt);
            ks * kt / (ks + kt)
        };
        let (kf, kr) = (ride(&self.front), ride(&self.rear));
        let (mf, mr) = self.sprung_shares();
        body_modes_2dof(self.ms, self.iy, self.a, self.b, kf, kr, mf, mr)
    }
}

/// Undamped body modes of a sprung mass on ride rates (Gillespie 1992,
/// ch. 5, "pitch and bounce"), and Olley's ride-frequency ratio.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BodyModes {
    /// Bounce frequency \[Hz\]: the body mode whose motion centre (node) is
    /// farther from the CG.
    pub bounce_hz: f64,
    /// Pitch frequency \[Hz\]: the mode with the node nearer the CG.
    pub pitch_hz: f64,
    /// Bounce mode's node, ahead of the CG \[m\] (±∞ for pure bounce).
    pub bounce_node_m: f64,
    /// Pitch mode's node, ahead of the CG \[m\].
    pub pitch_node_m: f64,
    /// Front ride frequency `sqrt(K_f / (m b/L)) / 2π` \[Hz\].
    pub front_ride_hz: f64,
    /// Rear ride frequency `sqrt(K_r / (m a/L)) / 2π` \[Hz\].
    pub rear_ride_hz: f64,
    /// Olley's ratio `front_ride_hz / rear_ride_hz`. Olley's flat-ride
    /// guideline (as Gillespie 1992 reports it) puts the front frequency
    /// below the rear (front ride rate about 30 % lower); reported as a
    /// design property, not optimised.
    pub olley_ratio: f64,
}

/// Body modes of a body with mass `m` \[kg\], pitch (or roll) inertia `i`
/// \[kg·m²\] on two ride rates `kf`, `kr` \[N/m\] (spring and tyre in series,
/// `k_s k_t/(k_s + k_t)`) at `a` ahead of and `b` behind the CG:
///
/// ```text
/// K11 = K_f + K_r,  K12 = K_r b − K_f a,  K22 = K_f a² + K_r b²
/// ω² = ½ (K11/m + K22/I) ± sqrt(¼ (K11/m − K22/I)² + K12²/(m I))
/// ```
///
/// `mf`, `mr` are the static mass shares for the ride frequencies.
#[allow(clippy::too_many_arguments)]
pub(crate) fn body_modes_2dof(
    m: f64,
    i: f64,
    a: f64,
    b: f64,
    kf: f64,
    kr: f64,
    mf: f64,
    mr: f64,
) -> BodyModes {
    let (k11, k12, k22) = (kf + kr, kr * b - kf * a, kf * a * a + kr * b * b);
    let (p, q) = (k11 / m, k22 / i);
    let root = (0.25 * (p - q) * (p - q) + k12 * k12 / (m * i)).sqrt();
    let l_hi = 0.5 * (p + q) + root;
    // Cancellation-free smaller root: product of roots = det/(m I).
    let l_lo = (k11 * k22 - k12 * k12) / (m * i) / l_hi;
    let node = |lam: f64| {
        // (K11 − λ m) z + K12 θ = 0 and K12 z + (K22 − λ I) θ = 0: take the
        // better-conditioned row's null vector; node at x = z/θ (z − xθ = 0).
        let (r1, r2) = (
            (k11 - lam * m).abs() + k12.abs(),
            (k22 - lam * i).abs() + k12.abs(),
        );
        let (z, th) = if r1 >= r2 {
            (-k12, k11 - lam * m)
        } else {
            (k22 - lam * i, -k12)
        };
        if th == 0.0 { f64::INFINITY } else { z / th }
    };
    let (n_lo, n_hi) = (node(l_lo), node(l_hi));
    let hz = |l: f64| l.max(0.0).sqrt() / TAU;
    let (bounce, pitch) = if n_lo.abs() >= n_hi.abs() {
        ((l_lo, n_lo), (l_hi, n_hi))
    } else {
        ((l_hi, n_hi), (l_lo, n_lo))
    };
    let ff = (kf / mf).sqrt() / TAU;
    let fr = (kr / mr).sqrt() / TAU;
    BodyModes {
        bounce_hz: hz(bounce.0),
        pitch_hz: hz(pitch.0),
        bounce_node_m: bounce.1,
        pitch_node_m: pitch.1,
        front_ride_hz: ff,
        rear_ride_hz: fr,
        olley_ratio: ff / fr,
    }
}

/// RMS metrics of one axle (per wheel).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct AxleMetrics {
    /// Vertical acceleration of the body point over the axle \[m/s²\].
    pub body_accel_rms: f64,
    /// The same, continuous-`Wk` weighted \[m/s²\].
    pub body_accel_wk_rms: f64,
    /// Suspension deflection (rattle) \[m\].
    pub suspension_deflection_rms: f64,
    /// Tyre deflection \[m\].
    pub tire_deflection_rms: f64,
    /// Dynamic tyre load `k_t ·` tyre deflection \[N\].
    pub dynamic_tire_load_rms: f64,
    /// Dynamic load coefficient: dynamic tyre load over the static wheel
    /// load (dimensionless).
    pub dynamic_load_coefficient: f64,
    /// Unsprung acceleration \[m/s²\].
    pub unsprung_accel_rms: f64,
}

/// One-third-octave `Wk` values (the thesis' eq. 3.1 form), frequency
/// domain only.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ThirdOctave {
    /// Seat vertical acceleration \[m/s²\].
    pub seat: f64,
    /// Body point over the front axle \[m/s²\].
    pub front_body: f64,
    /// Body point over the rear axle \[m/s²\].
    pub rear_body: f64,
}

/// RMS metrics of a half car on one road, frequency or time domain.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct HalfCarMetrics {
    /// Front axle.
    pub front: AxleMetrics,
    /// Rear axle.
    pub rear: AxleMetrics,
    /// Bounce acceleration at the CG \[m/s²\].
    pub bounce_accel_rms: f64,
    /// Pitch acceleration \[rad/s²\].
    pub pitch_accel_rms: f64,
    /// Pitch acceleration, `We` weighted \[rad/s²\].
    pub pitch_accel_we_rms: f64,
    /// Seat vertical acceleration `z'' − x_s θ''` \[m/s²\].
    pub seat_accel_rms: f64,
    /// The same, continuous-`Wk` weighted \[m/s²\].
    pub seat_accel_wk_rms: f64,
    /// ISO 2631-1 vibration total value at the seat \[m/s²\]
    /// ([`vibration_total_value`] of the seat `Wk` and pitch `We` values).
    pub vibration_total_value: f64,
    /// One-third-octave values (frequency domain; `None` in the time
    /// domain).
    pub third_octave: Option<ThirdOctave>,
}

/// Quadrature for one road over one band with the wheelbase delay folded
/// in: build once per (road, band, wheelbase), evaluate many designs
/// ([`HalfCarGrid::evaluate`], about 250 flops and one division per node).
#[derive(Debug, Clone)]
pub struct HalfCarGrid {
    pub(crate) w: Vec<f64>,
    pub(crate) w2: Vec<f64>,
    pub(crate) q: Vec<f64>,
    pub(crate) qt: Vec<f64>,
    pub(crate) qk: Vec<f64>,
    pub(crate) qe: Vec<f64>,
    /// `cos(ωτ)`, `sin(ωτ)` of the delay `τ = L/v`.
    pub(crate) cos: Vec<f64>,
    pub(crate) sin: Vec<f64>,
    road: RoadInput,
    band: Band,
    wheelbase: f64,
}

impl HalfCarGrid {
    /// Default node count, as [`crate::freq::SpectralGrid::DEFAULT_NODES`].
    pub const DEFAULT_NODES: usize = crate::freq::SpectralGrid::DEFAULT_NODES;

    /// Builds the grid for `road` over `band` with about `nodes` nodes and a
    /// rear input delayed by `wheelbase / road.speed()`.
    pub fn new(
        road: RoadInput,
        band: Band,
        nodes: usize,
        wheelbase: f64,
    ) -> Result<Self, ModelError> {
        positive("wheelbase", "wheelbase", wheelbase, "m")?;
        Ok(Self::from_nodes(
            &quadrature(road, band, nodes),
            road,
            band,
            wheelbase,
        ))
    }

    pub(crate) fn from_nodes(nodes: &[Node], road: RoadInput, band: Band, wheelbase: f64) -> Self {
        let tau = wheelbase / road.speed();
        let w: Vec<f64> = nodes.iter().map(omega).collect();
        Self {
            w2: w.iter().map(|w| w * w).collect(),
            cos: w.iter().map(|w| (w * tau).cos()).collect(),
            sin: w.iter().map(|w| (w * tau).sin()).collect(),
            w,
            q: nodes.iter().map(|n| n.q).collect(),
            qt: nodes.iter().map(|n| n.qt).collect(),
            qk: nodes.iter().map(|n| n.qk).collect(),
            qe: nodes.iter().map(|n| n.qe).collect(),
            road,
            band,
            wheelbase,
        }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.w.len()
    }
    /// Whether there are no nodes (never for a valid band).
    pub fn is_empty(&self) -> bool {
        self.w.is_empty()
    }
    /// The road.
    pub fn road(&self) -> RoadInput {
        self.road
    }
    /// The band.
    pub fn band(&self) -> Band {
        self.band
    }
    /// The wheelbase of the delay \[m\].
    pub fn wheelbase(&self) -> f64 {
        self.wheelbase
    }
    /// Node frequencies \[Hz\] (for tests and plots).
    pub fn frequencies(&self) -> Vec<f64> {
        self.w.iter().map(|w| w / TAU).collect()
    }

    /// Every frequency-domain metric of `car` (module doc). The car's
    /// wheelbase should be the grid's; the delay is the grid's.
    pub fn evaluate(&self, car: &HalfCar) -> HalfCarMetrics {
        let s = self.sums(car);
        let (lf, lr) = car.static_wheel_loads();
        let axle = |i: usize, ax: &Axle, load: f64| {
            let y = s[i + 4].sqrt();
            AxleMetrics {
                body_accel_rms: s[i].sqrt(),
                body_accel_wk_rms: s[i + 2].sqrt(),
                suspension_deflection_rms: s[i + 6].sqrt(),
                tire_deflection_rms: y,
                dynamic_tire_load_rms: ax.wheel.kt * y,
                dynamic_load_coefficient: ax.wheel.kt * y / load,
                unsprung_accel_rms: s[i + 8].sqrt(),
            }
        };
        let seat_wk = s[15].sqrt();
        let pitch_we = s[12].sqrt();
        HalfCarMetrics {
            front: axle(0, &car.front, lf),
            rear: axle(1, &car.rear, lr),
            bounce_accel_rms: s[10].sqrt(),
            pitch_accel_rms: s[11].sqrt(),
            pitch_accel_we_rms: pitch_we,
            seat_accel_rms: s[13].sqrt(),
            seat_accel_wk_rms: seat_wk,
            vibration_total_value: vibration_total_value(seat_wk, pitch_we, 0.0),
            third_octave: Some(ThirdOctave {
                seat: s[14].sqrt(),
                front_body: s[16].sqrt(),
                rear_body: s[17].sqrt(),
            }),
        }
    }

    /// The 18 mean squares of [`Self::evaluate`], in the order
    /// `[acc_f, acc_r, acc_wk_f, acc_wk_r, tyre_f, tyre_r, rattle_f,
    /// rattle_r, unsprung_f, unsprung_r, bounce, pitch, pitch_we, seat,
    /// seat_third_octave, seat_wk, acc_third_octave_f, acc_third_octave_r]`.
    pub(crate) fn sums(&self, car: &HalfCar) -> [f64; 18] {
        self.sums_scaled(car, None)
    }

    /// [`Self::sums`] with each node's road PSD scaled by `scale[i]` (the
    /// full car's symmetric part uses `(1 + γ)/2`).
    pub(crate) fn sums_scaled(&self, car: &HalfCar, scale: Option<&[f64]>) -> [f64; 18] {
        let (m11, m12, m22) = car.body_point_masses();
        let (f, r) = (car.front, car.rear);
        let (kf, cf, muf, ktf) = (
            f.suspension.ks(),
            f.suspension.cs(),
            f.wheel.mus,
            f.wheel.kt,
        );
        let (kr, cr, mur, ktr) = (
            r.suspension.ks(),
            r.suspension.cs(),
            r.wheel.mus,
            r.wheel.kt,
        );
        let l = car.wheelbase();
        let (bl, al) = (car.b / l, car.a / l);
        let il = 1.0 / l;
        let (sf_c, sr_c) = ((car.b + car.seat_x) / l, (car.a - car.seat_x) / l);
        let mut acc = [0.0f64; 18];
        for i in 0..self.w.len() {
            let w = self.w[i];
            let w2 = self.w2[i];
            let w4 = w2 * w2;
            // Front axle: s = kf + jω cf, P = ktf − ω² muf, D = s + P.
            let sfi = w * cf;
            let pf = ktf - w2 * muf;
            let dfr = kf + pf;
            let nfr = kf * pf - w2 * m11 * dfr;
            let nfi = sfi * pf - w2 * m11 * sfi;
            // Rear axle.
            let sri = w * cr;
            let pr = ktr - w2 * mur;
            let drr = kr + pr;
            let nrr = kr * pr - w2 * m22 * drr;
            let nri = sri * pr - w2 * m22 * sri;
            let q = w2 * m12;
            let q2 = q * q;
            // Δ = N_f N_r − Q² D_f D_r
            let ddr = dfr * drr - sfi * sri;
            let ddi = dfr * sri + sfi * drr;
            let detr = nfr * nrr - nfi * nri - q2 * ddr;
            let deti = nfr * nri + nfi * nrr - q2 * ddi;
            let inv = 1.0 / (detr * detr + deti * deti);
            // A_f = s_f ktf (R_f = 1), A_r = s_r ktr E with E = e^{−jωτ}.
            let (er, ei) = (self.cos[i], -self.sin[i]);
            let (afr, afi) = (kf * ktf, sfi * ktf);
            let (srk, sik) = (kr * ktr, sri * ktr);
            let arr = srk * er - sik * ei;
            let ari = srk * ei + sik * er;
            // Δ u_f = N_r A_f + Q D_f A_r
            let ufr = nrr * afr - nri * afi + q * (dfr * arr - sfi * ari);
            let ufi = nrr * afi + nri * afr + q * (dfr * ari + sfi * arr);
            // Δ u_r = Q D_r A_f + N_f A_r
            let urr = q * (drr * afr - sri * afi) + nfr * arr - nfi * ari;
            let uri = q * (drr * afi + sri * afr) + nfr * ari + nfi * arr;
            // Δ z_f = ktf [N_r (s_f − ω² M11) − Q² D_r] + Q s_f A_r
            let (xr, xi) = (kf - w2 * m11, sfi);
            let t_r = nrr * xr - nri * xi - q2 * drr;
            let t_i = nrr * xi + nri * xr - q2 * sri;
            let wfr = ktf * t_r + q * (kf * arr - sfi * ari);
            let wfi = ktf * t_i + q * (kf * ari + sfi * arr);
            // Δ z_r = ktr E [N_f (s_r − ω² M22) − Q² D_f] + Q s_r A_f
            let (yr, yi) = (kr - w2 * m22, sri);
            let v_r = nfr * yr - nfi * yi - q2 * dfr;
            let v_i = nfr * yi + nfi * yr - q2 * sfi;
            let wrr = ktr * (v_r * er - v_i * ei) + q * (kr * afr - sri * afi);
            let wri = ktr * (v_r * ei + v_i * er) + q * (kr * afi + sri * afr);
            // Outputs over Δ.
            let rfr = ufr - wfr;
            let rfi = ufi - wfi;
            let rrr = urr - wrr;
            let rri = uri - wri;
            let yfr = wfr - detr;
            let yfi = wfi - deti;
            let yrr = wrr - (detr * er - deti * ei);
            let yri = wri - (detr * ei + deti * er);
            let bnr = bl * ufr + al * urr;
            let bni = bl * ufi + al * uri;
            let ptr = il * (urr - ufr);
            let pti = il * (uri - ufi);
            let str_ = sf_c * ufr + sr_c * urr;
            let sti = sf_c * ufi + sr_c * uri;
            let wq = match scale {
                Some(sc) => inv * sc[i],
                None => inv,
            };
            let wa = w4 * wq;
            let (qi, qti, qki, qei) = (self.q[i], self.qt[i], self.qk[i], self.qe[i]);
            let af = (ufr * ufr + ufi * ufi) * wa;
            let ar = (urr * urr + uri * uri) * wa;
            acc[0] += af * qi;
            acc[1] += ar * qi;
            acc[2] += af * qki;
            acc[3] += ar * qki;
            acc[4] += (yfr * yfr + yfi * yfi) * wq * qi;
            acc[5] += (yrr * yrr + yri * yri) * wq * qi;
            acc[6] += (rfr * rfr + rfi * rfi) * wq * qi;
            acc[7] += (rrr * rrr + rri * rri) * wq * qi;
            acc[8] += (wfr * wfr + wfi * wfi) * wa * qi;
            acc[9] += (wrr * wrr + wri * wri) * wa * qi;
            acc[10] += (bnr * bnr + bni * bni) * wa * qi;
            let pa = (ptr * ptr + pti * pti) * wa;
            acc[11] += pa * qi;
            acc[12] += pa * qei;
            let sa = (str_ * str_ + sti * sti) * wa;
            acc[13] += sa * qi;
            acc[14] += sa * qti;
            acc[15] += sa * qki;
            acc[16] += af * qti;
            acc[17] += ar * qti;
        }
        acc
    }
}

/// Front and rear tracks for a half car: the seed's single-track profile
/// and its copy `wheelbase` later in distance.
pub fn tracks(
    course: &Course,
    dt: f64,
    band: Band,
    seed: u64,
    wheelbase: f64,
) -> Result<(Track, Track), ModelError> {
    let front = Track::from_profile(&synthesize(course, dt, band, seed)?);
    let rear = front.delayed(&segment_speeds(course), wheelbase)?;
    Ok((front, rear))
}

/// Time histories of one axle.
#[derive(Debug, Clone, Default)]
pub struct AxleHistory {
    /// Body-point vertical acceleration \[m/s²\].
    pub body_accel: Vec<f64>,
    /// Suspension deflection \[m\].
    pub suspension_deflection: Vec<f64>,
    /// Tyre deflection \[m\].
    pub tire_deflection: Vec<f64>,
    /// Unsprung acceleration \[m/s²\].
    pub unsprung_accel: Vec<f64>,
}

impl AxleHistory {
    pub(crate) fn with_capacity(n: usize) -> Self {
        Self {
            body_accel: Vec::with_capacity(n),
            suspension_deflection: Vec::with_capacity(n),
            tire_deflection: Vec::with_capacity(n),
            unsprung_accel: Vec::with_capacity(n),
        }
    }

    /// RMS metrics; the `Wk`-filtered body acceleration skips the first
    /// `settle` samples (the filter starts from rest).
    pub fn metrics(&self, dt: f64, kt: f64, static_load: f64, settle: usize) -> AxleMetrics {
        let wk = WkFilter::apply(dt, &self.body_accel);
        let y = rms(&self.tire_deflection);
        AxleMetrics {
            body_accel_rms: rms(&self.body_accel),
            body_accel_wk_rms: rms(&wk[settle.min(wk.len())..]),
            suspension_deflection_rms: rms(&self.suspension_deflection),
            tire_deflection_rms: y,
            dynamic_tire_load_rms: kt * y,
            dynamic_load_coefficient: kt * y / static_load,
            unsprung_accel_rms: rms(&self.unsprung_accel),
        }
    }
}

/// Time histories of a half-car simulation, one entry per sample.
#[derive(Debug, Clone, Default)]
pub struct HalfCarHistory {
    /// Step \[s\].
    pub dt: f64,
    /// Bounce at the CG \[m\].
    pub bounce: Vec<f64>,
    /// Pitch \[rad\] (nose down positive).
    pub pitch: Vec<f64>,
    /// Bounce acceleration \[m/s²\].
    pub bounce_accel: Vec<f64>,
    /// Pitch acceleration \[rad/s²\].
    pub pitch_accel: Vec<f64>,
    /// Seat vertical acceleration \[m/s²\].
    pub seat_accel: Vec<f64>,
    /// Front axle.
    pub front: AxleHistory,
    /// Rear axle.
    pub rear: AxleHistory,
}

impl HalfCarHistory {
    /// Appends one sample: `x` the displacements (bounce, pitch, front and
    /// rear wheel), `acc` their accelerations, `r` the road under the front
    /// and rear wheel \[m\]; `a`, `b` the axle distances from the CG and
    /// `xs` the seat's distance ahead of it \[m\].
    pub(crate) fn push(&mut self, x: &[f64], acc: &[f64], r: &[f64], a: f64, b: f64, xs: f64) {
        self.bounce.push(x[0]);
        self.pitch.push(x[1]);
        self.bounce_accel.push(acc[0]);
        self.pitch_accel.push(acc[1]);
        self.seat_accel.push(acc[0] - xs * acc[1]);
        self.front.body_accel.push(acc[0] - a * acc[1]);
        self.rear.body_accel.push(acc[0] + b * acc[1]);
        self.front
            .suspension_deflection
            .push(x[0] - a * x[1] - x[2]);
        self.rear.suspension_deflection.push(x[0] + b * x[1] - x[3]);
        self.front.tire_deflection.push(x[2] - r[0]);
        self.rear.tire_deflection.push(x[3] - r[1]);
        self.front.unsprung_accel.push(acc[2]);
        self.rear.unsprung_accel.push(acc[3]);
    }

    /// RMS metrics of the histories (the time-domain twin of
    /// [`HalfCarGrid::evaluate`]); filtered signals skip `settle` samples.
    pub fn metrics(&self, car: &HalfCar, settle: usize) -> HalfCarMetrics {
        let (lf, lr) = car.static_wheel_loads();
        let seat_wk = WkFilter::apply(self.dt, &self.seat_accel);
        let pitch_we = WeFilter::apply(self.dt, &self.pitch_accel);
        let k = settle.min(seat_wk.len());
        let (swk, pwe) = (rms(&seat_wk[k..]), rms(&pitch_we[k..]));
        HalfCarMetrics {
            front: self.front.metrics(self.dt, car.front.wheel.kt, lf, settle),
            rear: self.rear.metrics(self.dt, car.rear.wheel.kt, lr, settle),
            bounce_accel_rms: rms(&self.bounce_accel),
            pitch_accel_rms: rms(&self.pitch_accel),
            pitch_accel_we_rms: pwe,
            seat_accel_rms: rms(&self.seat_accel),
            seat_accel_wk_rms: swk,
            vibration_total_value: vibration_total_value(swk, pwe, 0.0),
            third_octave: None,
        }
    }
}

/// Checks that the tracks share one time grid with `dt <= MAX_DT`.
pub(crate) fn check_tracks(tracks: &[&Track]) -> Result<f64, ModelError> {
    let dt = within("time step", "dt", tracks[0].dt, "s", 1e-6, MAX_DT)?;
    let n = tracks[0].elevation.len();
    for t in tracks {
        if t.dt != dt || t.elevation.len() != n {
            return Err(ModelError {
                quantity: "number of track samples",
                symbol: "tracks",
                value: t.elevation.len() as f64,
                unit: "",
                allowed: format!("{n} samples at dt = {dt} s, as the first track"),
            });
        }
    }
    Ok(dt)
}

/// Simulates the passive `car` over `front` and `rear` tracks (one time
/// grid; the rear typically [`Track::delayed`] by the wheelbase) by the
/// exact discretisation from the stationary state (module doc, [`super::mdof`]).
pub fn simulate(car: &HalfCar, front: &Track, rear: &Track) -> Result<HalfCarHistory, ModelError> {
    let dt = check_tracks(&[front, rear])?;
    let n = front.steps();
    let (a, b, xs) = (car.a, car.b, car.seat_x);
    let mut h = HalfCarHistory {
        dt,
        bounce: Vec::with_capacity(n),
        pitch: Vec::with_capacity(n),
        bounce_accel: Vec::with_capacity(n),
        pitch_accel: Vec::with_capacity(n),
        seat_accel: Vec::with_capacity(n),
        front: AxleHistory::with_capacity(n),
        rear: AxleHistory::with_capacity(n),
    };
    run_passive(*car, dt, [front, rear], |_, s: &CarSignals<4, 8, 2>| {
        h.push(&s.x, &s.acc, &s.road, a, b, xs);
    })?;
    Ok(h)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closed_loop::passive_history;
    use crate::freq::{FdMetrics, SpectralGrid};
    use crate::road::Segment;
    use crate::vehicle::{QuarterCar, Vehicle};
    use rustfft::num_complex::Complex64;

    fn rel(a: f64, b: f64) -> f64 {
        (a / b - 1.0).abs()
    }

    fn road() -> RoadInput {
        RoadInput::new(64e-6, 100.0 / 3.6).unwrap()
    }

    /// A half car with unequal axles (so the reduction is not symmetric by
    /// accident).
    fn uneven(iy: Option<f64>) -> HalfCar {
        let front = Axle {
            wheel: Wheel::new(48.0, 180e3).unwrap(),
            suspension: Suspension::new(24000.0, 2600.0).unwrap(),
        };
        let rear = Axle {
            wheel: Wheel::new(42.0, 165e3).unwrap(),
            suspension: Suspension::new(31000.0, 3400.0).unwrap(),
        };
        let (m, a, b) = (1009.0, 1.25, 1.55);
        HalfCar::new(m, iy.unwrap_or(m * a * b), a, b, 2.8, front, rear, 0.3).unwrap()
    }

    fn quarter_cars(car: &HalfCar) -> (QuarterCar, QuarterCar) {
        let (mf, mr) = car.sprung_shares();
        let q = |m: f64, x: Axle| {
            QuarterCar::new(
                Vehicle::new(m, x.wheel.mus, x.wheel.kt).unwrap(),
                x.suspension,
            )
        };
        (q(mf, car.front), q(mr, car.rear))
    }

    fn assert_axle_matches(ax: &AxleMetrics, qc: &FdMetrics, third: f64, tol: f64) {
        for (name, x, y) in [
            ("body accel", ax.body_accel_rms, qc.sprung_accel_rms),
            (
                "body accel Wk",
                ax.body_accel_wk_rms,
                qc.sprung_accel_wk_rms,
            ),
            ("third octave", third, qc.sprung_accel_weighted_rms),
            (
                "rattle",
                ax.suspension_deflection_rms,
                qc.suspension_deflection_rms,
            ),
            ("tyre", ax.tire_deflection_rms, qc.tire_deflection_rms),
            ("unsprung", ax.unsprung_accel_rms, qc.unsprung_accel_rms),
        ] {
            assert!(rel(x, y) < tol, "{name}: half car {x:e}, quarter car {y:e}");
        }
    }

    /// Reduction, frequency domain: with `I_y = m a b` the half car's axle
    /// metrics equal the two quarter cars' (`m b/L`, `m a/L`) of
    /// `freq::SpectralGrid` on the same nodes, within 1e-9 relative, with
    /// the wheelbase delay active (it must not matter: the axles decouple).
    #[test]
    fn decoupled_half_car_is_two_quarter_cars_fd() {
        let car = uneven(None);
        let g = HalfCarGrid::new(road(), Band::THESIS, 4000, car.wheelbase()).unwrap();
        let m = g.evaluate(&car);
        let (qf, qr) = quarter_cars(&car);
        let sg = SpectralGrid::new(road(), Band::THESIS, 4000);
        assert_eq!(sg.len(), g.len());
        let (ff, fr) = (sg.evaluate(&qf), sg.evaluate(&qr));
        let t = m.third_octave.unwrap();
        assert_axle_matches(&m.front, &ff, t.front_body, 1e-9);
        assert_axle_matches(&m.rear, &fr, t.rear_body, 1e-9);
    }

    /// The fused kernel against the generic complex LU solve (second
    /// method, `mdof::Mdof::response` with inputs `[1, e^{−jωτ}]`) on the
    /// same nodes, for a coupled car (dynamic index 1.1): every mean square
    /// within 1e-10 relative.
    #[test]
    fn fused_kernel_matches_generic_solve() {
        let car = uneven(Some(1.1 * 1009.0 * 1.25 * 1.55));
        let nodes = quadrature(road(), Band::THESIS, 2000);
        let g = HalfCarGrid::from_nodes(&nodes, road(), Band::THESIS, car.wheelbase());
        let fused = g.sums(&car);
        let model = car.model();
        let tau = car.wheelbase() / road().speed();
        let (a, b, xs) = (car.a(), car.b(), car.seat_x());
        let mut s = [0.0f64; 18];
        for n in &nodes {
            let w = omega(n);
            let e = Complex64::from_polar(1.0, -w * tau);
            let x = model.response(n.f, &[Complex64::new(1.0, 0.0), e]);
            let (z, th, zf, zr) = (x[0], x[1], x[2], x[3]);
            let uf = z - th * a;
            let ur = z + th * b;
            let w4 = w.powi(4);
            let seat = z - th * xs;
            let vals = [
                (uf.norm_sqr() * w4, n.q),
                (ur.norm_sqr() * w4, n.q),
                (uf.norm_sqr() * w4, n.qk),
                (ur.norm_sqr() * w4, n.qk),
                ((zf - 1.0).norm_sqr(), n.q),
                ((zr - e).norm_sqr(), n.q),
                ((uf - zf).norm_sqr(), n.q),
                ((ur - zr).norm_sqr(), n.q),
                (zf.norm_sqr() * w4, n.q),
                (zr.norm_sqr() * w4, n.q),
                (z.norm_sqr() * w4, n.q),
                (th.norm_sqr() * w4, n.q),
                (th.norm_sqr() * w4, n.qe),
                (seat.norm_sqr() * w4, n.q),
                (seat.norm_sqr() * w4, n.qt),
                (seat.norm_sqr() * w4, n.qk),
                (uf.norm_sqr() * w4, n.qt),
                (ur.norm_sqr() * w4, n.qt),
            ];
            for (k, (v, q)) in vals.iter().enumerate() {
                s[k] += v * q;
            }
        }
        for k in 0..18 {
            assert!(
                rel(fused[k], s[k]) < 1e-10,
                "sum {k}: {} vs {}",
                fused[k],
                s[k]
            );
        }
    }

    /// Reduction, time domain: the decoupled half car on the front track and
    /// its wheelbase-delayed copy against the quarter-car loop of the two
    /// quarter cars on the same two tracks (same delayed rear samples, same
    /// stationary start): every RMS metric within 1e-9 relative.
    #[test]
    fn decoupled_half_car_is_two_quarter_cars_td() {
        let car = uneven(None);
        let course = Course {
            segments: vec![
                Segment::new(64e-6, 100.0, 10.0).unwrap(),
                Segment::new(256e-6, 70.0, 10.0).unwrap(),
            ],
        };
        let (front, rear) = tracks(&course, 1e-3, Band::THESIS, 3, car.wheelbase()).unwrap();
        let h = simulate(&car, &front, &rear).unwrap();
        let m = h.metrics(&car, 0);
        let (qf, qr) = quarter_cars(&car);
        for (qc, track, ax) in [(qf, &front, &m.front), (qr, &rear, &m.rear)] {
            let p = track.to_profile();
            let qh = passive_history(&qc.vehicle, &p, qc.suspension).unwrap();
            let wk = WkFilter::apply(p.dt, &qh.sprung_accel);
            for (name, x, y) in [
                ("body accel", ax.body_accel_rms, rms(&qh.sprung_accel)),
                ("body accel Wk", ax.body_accel_wk_rms, rms(&wk)),
                (
                    "rattle",
                    ax.suspension_deflection_rms,
                    rms(&qh.suspension_deflection),
                ),
                ("tyre", ax.tire_deflection_rms, rms(&qh.tire_deflection)),
                ("unsprung", ax.unsprung_accel_rms, rms(&qh.unsprung_accel)),
            ] {
                assert!(
                    rel(x, y) < 1e-9,
                    "{name}: half car {x:e}, quarter car {y:e}"
                );
            }
        }
    }

    /// Frequency domain against time domain with the wheelbase delay
    /// active (τ = 2.8 m / 27.8 m/s = 0.1 s): the coupled SUV half car on
    /// 5 random roads of 200 s at 100 km/h; every RMS metric's seed mean
    /// within 3 % of the frequency-domain value (found: within 0.11 %).
    /// About 0.8 s in release.
    #[test]
    fn td_matches_fd() {
        fd_vs_td(200.0, 5, 0.03);
    }

    fn fd_vs_td(duration: f64, seeds: u64, tol: f64) {
        let car = HalfCar::suv();
        let road = RoadInput::new(64e-6, 100.0 / 3.6).unwrap();
        let fd = HalfCarGrid::new(road, Band::THESIS, 4000, car.wheelbase())
            .unwrap()
            .evaluate(&car);
        let course = Course {
            segments: vec![Segment::new(64e-6, 100.0, duration).unwrap()],
        };
        let mut td = [0.0; 14];
        for seed in 0..seeds {
            let (f, r) = tracks(&course, 1e-3, Band::THESIS, seed, car.wheelbase()).unwrap();
            let m = simulate(&car, &f, &r).unwrap().metrics(&car, 10_000);
            for (k, v) in flat(&m).iter().enumerate() {
                td[k] += v / seeds as f64;
            }
        }
        for (k, (t, f)) in td.iter().zip(flat(&fd)).enumerate() {
            assert!(rel(*t, f) < tol, "metric {k}: td {t:e}, fd {f:e}");
        }
    }

    fn flat(m: &HalfCarMetrics) -> [f64; 14] {
        [
            m.front.body_accel_rms,
            m.front.body_accel_wk_rms,
            m.front.suspension_deflection_rms,
            m.front.tire_deflection_rms,
            m.front.unsprung_accel_rms,
            m.rear.body_accel_rms,
            m.rear.suspension_deflection_rms,
            m.rear.tire_deflection_rms,
            m.rear.unsprung_accel_rms,
            m.bounce_accel_rms,
            m.pitch_accel_rms,
            m.pitch_accel_we_rms,
            m.seat_accel_rms,
            m.seat_accel_wk_rms,
        ]
    }

    /// Body modes: with `I_y = m a b` the bounce and pitch frequencies are
    /// the two axles' ride frequencies (decoupled, 1e-12); the 2-DOF
    /// eigenvalues' product and sum match `det(K)/(m I)` and the trace
    /// (Vieta); and the 4-DOF undamped model with stiff tyres has the same
    /// two lowest frequencies within 1e-6.
    #[test]
    fn body_modes() {
        let car = uneven(None);
        let bm = car.body_modes();
        let (lo, hi) = (
            bm.front_ride_hz.min(bm.rear_ride_hz),
            bm.front_ride_hz.max(bm.rear_ride_hz),
        );
        let (x, y) = (bm.bounce_hz.min(bm.pitch_hz), bm.bounce_hz.max(bm.pitch_hz));
        assert!(rel(x, lo) < 1e-12 && rel(y, hi) < 1e-12, "{bm:?}");
        let suv = HalfCar::suv().body_modes();
        assert!(
            suv.bounce_node_m.abs() > 1.4 && suv.pitch_node_m.abs() < 1.4,
            "{suv:?}"
        );
        assert!((suv.olley_ratio - 1.0).abs() < 1e-12);
        // Stiff tyres: ride rates → spring rates; compare with the 4-DOF
        // generalized eigenproblem solved through M^{-1/2} K M^{-1/2}.
        let stiff = Axle {
            wheel: Wheel::new(45.45, 1e12).unwrap(),
            suspension: Suspension::new(26400.0, 0.0).unwrap(),
        };
        let c = HalfCar::new(1009.0, 2300.0, 1.3, 1.5, 2.8, stiff, stiff, 0.0).unwrap();
        let m = c.model();
        let mut k = m.stiffness().clone();
        for i in 0..4 {
            for j in 0..4 {
                k[(i, j)] /= (m.mass()[i] * m.mass()[j]).sqrt();
            }
        }
        let mut ev: Vec<f64> = k
            .symmetric_eigen()
            .eigenvalues
            .iter()
            .map(|l| l.sqrt() / TAU)
            .collect();
        ev.sort_by(f64::total_cmp);
        let bm = c.body_modes();
        let (x, y) = (bm.bounce_hz.min(bm.pitch_hz), bm.bounce_hz.max(bm.pitch_hz));
        assert!(
            rel(ev[0], x) < 1e-6 && rel(ev[1], y) < 1e-6,
            "{ev:?} vs {bm:?}"
        );
    }

    /// Bad parameters give errors that name the field.
    #[test]
    fn rejects_bad_parameters() {
        let ax = HalfCar::suv().front();
        let e = HalfCar::new(1009.0, 0.0, 1.4, 1.4, 2.8, ax, ax, 0.3).unwrap_err();
        assert_eq!(e.symbol, "iy");
        assert!(e.to_string().contains("pitch inertia"), "{e}");
        assert_eq!(
            HalfCar::new(1009.0, -5.0, 1.4, 1.4, 2.8, ax, ax, 0.3)
                .unwrap_err()
                .symbol,
            "iy"
        );
        let e = HalfCar::new(1009.0, 2000.0, 1.4, 1.5, 2.8, ax, ax, 0.3).unwrap_err();
        assert_eq!(e.symbol, "wheelbase");
        assert!(e.to_string().contains("a + b = 2.9"), "{e}");
        assert_eq!(
            HalfCar::new(1009.0, 2000.0, 1.4, 1.4, 2.8, ax, ax, 5.0)
                .unwrap_err()
                .symbol,
            "seat_x"
        );
        assert_eq!(Wheel::new(0.0, 1.0).unwrap_err().symbol, "mus");
    }
}
