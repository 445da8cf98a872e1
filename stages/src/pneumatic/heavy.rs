//! Heavy-vehicle helpers: the body mode from the damped 2-DOF eigenvalues,
//! the EU "road-friendly" suspension check, and the dynamic load
//! coefficient.
//!
//! **Body mode.** The quarter car's state matrix `A` ([`crate::sim`]) has
//! two complex-conjugate pairs `λ = -ζ ω ± j ω sqrt(1 - ζ²)`; the body mode
//! is the pair of smaller `|λ|`. Its natural frequency is `ω = |λ|`, its
//! damped frequency `Im λ`, its damping ratio `ζ = -Re λ / |λ|`. An
//! overdamped body mode (two real eigenvalues `λa`, `λb`, the two of
//! smallest magnitude) has `ω = sqrt(λa λb)`, `ζ = -(λa + λb)/(2ω) >= 1`.
//!
//! **Road-friendly suspension** (Council Directive 96/53/EC, Annex II,
//! Appendix 1, equivalence to air suspension): with the vehicle at its
//! maximum load, the sprung mass' frequency in free transient vertical
//! vibration at most 2.0 Hz, and its mean damping ratio more than 20 % of
//! critical. [`road_friendly`] applies both to the damped body mode (the
//! frequency of a free transient is the damped one). The Directive's third
//! condition (damping with the dampers removed at most half of that) is not
//! modelled: the quarter car has no damping besides the damper.
//!
//! **Dynamic load coefficient** (Sweatman 1983; Cebon, *Handbook of Vehicle-
//! Road Interaction*, 1999): `DLC = RMS(F_dyn) / F_static`, the tire's
//! dynamic force `F_dyn = kt (r - xus) = -kt y` about its static load
//! `F_static = (ms + mus) g`.

use super::G;
use crate::error::{ModelError, positive};
use crate::sim::rms;
use crate::vehicle::{QuarterCar, Suspension, Vehicle};
use nalgebra::Matrix4;
use std::f64::consts::TAU;

/// Largest body frequency of a road-friendly suspension \[Hz\] (96/53/EC).
pub const MAX_BODY_FREQUENCY_HZ: f64 = 2.0;
/// Smallest body damping ratio of a road-friendly suspension (96/53/EC).
pub const MIN_DAMPING_RATIO: f64 = 0.2;

/// The body (sprung) mode of a quarter car.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyMode {
    /// Natural frequency `|λ| / 2π` \[Hz\].
    pub natural_hz: f64,
    /// Damped frequency `Im λ / 2π` \[Hz\] (0 when overdamped).
    pub damped_hz: f64,
    /// Damping ratio `-Re λ / |λ|`.
    pub damping_ratio: f64,
}

/// Outcome of the road-friendly check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadFriendly {
    /// Damped body frequency <= 2.0 Hz.
    pub frequency_ok: bool,
    /// Damping ratio >= 0.2.
    pub damping_ok: bool,
}

impl RoadFriendly {
    /// Both conditions hold.
    pub fn passes(&self) -> bool {
        self.frequency_ok && self.damping_ok
    }
}

/// The body mode of `car` from the eigenvalues of its 4×4 state matrix
/// (module doc; nalgebra's real Schur decomposition).
pub fn body_mode(car: &QuarterCar) -> BodyMode {
    let (ms, mus, kt) = (car.vehicle.ms(), car.vehicle.mus(), car.vehicle.kt());
    let (ks, cs) = (car.suspension.ks(), car.suspension.cs());
    #[rustfmt::skip]
    let a = Matrix4::new(
        0.0, 1.0, 0.0, 0.0,
        -ks / ms, -cs / ms, ks / ms, cs / ms,
        0.0, 0.0, 0.0, 1.0,
        ks / mus, cs / mus, -(ks + kt) / mus, -cs / mus,
    );
    let mut ev: Vec<_> = a.complex_eigenvalues().iter().copied().collect();
    ev.sort_by(|x, y| x.norm().total_cmp(&y.norm()));
    let first = ev[0];
    let scale = ev.iter().map(|l| l.norm()).fold(0.0, f64::max);
    if first.im.abs() > 1e-12 * scale {
        let w = first.norm();
        BodyMode {
            natural_hz: w / TAU,
            damped_hz: first.im.abs() / TAU,
            damping_ratio: -first.re / w,
        }
    } else {
        let (la, lb) = (first.re, ev[1].re);
        let w = (la * lb).sqrt();
        BodyMode {
            natural_hz: w / TAU,
            damped_hz: 0.0,
            damping_ratio: -(la + lb) / (2.0 * w),
        }
    }
}

/// EU 96/53/EC Annex II check of a body mode (module doc): damped
/// frequency `<= 2.0 Hz` and damping ratio `>= 0.2`. Apply it to the car at
/// its maximum load.
pub fn road_friendly(mode: &BodyMode) -> RoadFriendly {
    RoadFriendly {
        frequency_ok: mode.damped_hz <= MAX_BODY_FREQUENCY_HZ,
        damping_ok: mode.damping_ratio >= MIN_DAMPING_RATIO,
    }
}

/// The smallest damping `cs` \[N·s/m\] that gives the body mode of
/// `vehicle` with stiffness `ks` \[N/m\] a damping ratio of at least `zeta`,
/// by bisection on `cs ∈ [0, cs_max]` (60 halvings) — the body-mode ratio
/// grows with `cs` over that range for a car whose tire is stiffer than
/// its spring. `None` if `cs_max` is not enough.
pub fn damping_for_ratio(
    vehicle: &Vehicle,
    ks: f64,
    zeta: f64,
    cs_max: f64,
) -> Result<Option<f64>, ModelError> {
    positive("damping ratio", "zeta", zeta, "-")?;
    positive("largest damping searched", "cs_max", cs_max, "N·s/m")?;
    let ratio = |cs: f64| -> Result<f64, ModelError> {
        Ok(body_mode(&QuarterCar::new(*vehicle, Suspension::new(ks, cs)?)).damping_ratio)
    };
    if ratio(cs_max)? < zeta {
        return Ok(None);
    }
    let (mut lo, mut hi) = (0.0, cs_max);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if ratio(mid)? >= zeta {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(Some(hi))
}

/// Dynamic load coefficient `kt · RMS(y) / ((ms + mus) g)` of a tire
/// deflection history `y = xus - r` \[m\] measured from static equilibrium
/// (module doc).
pub fn dynamic_load_coefficient(vehicle: &Vehicle, tire_deflection: &[f64]) -> f64 {
    vehicle.kt() * rms(tire_deflection) / ((vehicle.ms() + vehicle.mus()) * G)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closed_loop::simulate_law_history;
    use crate::freq::SpectralGrid;
    use crate::hardware::Hardware;
    use crate::laws::Passive;
    use crate::road::{Band, Course, RoadInput, Segment, synthesize};

    fn thesis_car(cs: f64) -> QuarterCar {
        QuarterCar::new(
            Vehicle::new(504.5, 45.45, 170e3).unwrap(),
            Suspension::new(26400.0, cs).unwrap(),
        )
    }

    /// Against the undamped natural frequency of `vehicle.rs` (as cs → 0
    /// the eigen natural frequency tends to it: 1e-6 relative at
    /// cs = 1 N·s/m) and, for light damping, against the modal
    /// approximation `ζ ≈ φᵀCφ / (2 ω φᵀMφ)` with the undamped body mode
    /// shape `φ = [1, (ks - ω² ms)/ks]` (first-order perturbation; within
    /// 1 % at ζ ≈ 0.02). The rigid-tire limit is the single-DOF
    /// `ζ = cs / (2 sqrt(ks ms))` (1e-6 at kt = 1e11 N/m: the physical
    /// deviation is O(ks/kt) ≈ 3e-7, the eigensolver's ≈ eps ‖A‖/|λ| ≈ 3e-8).
    #[test]
    fn eigen_body_mode_against_references() {
        let car = thesis_car(1.0);
        let m = body_mode(&car);
        let f_undamped = car.sprung_natural_frequency_hz();
        assert!((m.natural_hz / f_undamped - 1.0).abs() < 1e-6);

        let cs = 150.0;
        let car = thesis_car(cs);
        let m = body_mode(&car);
        let w = TAU * car.sprung_natural_frequency_hz();
        let (ms, mus, ks) = (504.5, 45.45, 26400.0);
        let r = (ks - w * w * ms) / ks;
        let modal = cs * (1.0 - r).powi(2) / (2.0 * w * (ms + mus * r * r));
        assert!(
            (m.damping_ratio / modal - 1.0).abs() < 1e-2,
            "{} {modal}",
            m.damping_ratio
        );
        assert!(m.damping_ratio > 0.01 && m.damping_ratio < 0.05);
        let expect_damped = m.natural_hz * (1.0 - m.damping_ratio.powi(2)).sqrt();
        assert!((m.damped_hz / expect_damped - 1.0).abs() < 1e-9);

        let rigid = QuarterCar::new(
            Vehicle::new(504.5, 45.45, 1e11).unwrap(),
            Suspension::new(26400.0, 3000.0).unwrap(),
        );
        let sdof = 3000.0 / (2.0 * (26400.0f64 * 504.5).sqrt());
        let zr = body_mode(&rigid).damping_ratio;
        assert!((zr / sdof - 1.0).abs() < 1e-6, "{zr} vs {sdof}");
    }

    /// The truck corner at maximum load (6750 kg = 4500 kg + 50 %, 500 kg
    /// unsprung, 400 kN/m, 1.75 MN/m): the 17 kN·s/m damper gives ζ ≈ 0.12
    /// (fails the 0.2 criterion), the smallest passing damper is found by
    /// bisection (≈ 28.2 kN·s/m) and the chosen 30 kN·s/m passes with
    /// ζ ≈ 0.213 and a damped body frequency ≈ 1.10 Hz; unladen (2250 kg)
    /// the same damper gives ζ ≈ 0.38.
    #[test]
    fn truck_damper_that_is_road_friendly() {
        let laden = Vehicle::new(6750.0, 500.0, 1.75e6).unwrap();
        let m17 = body_mode(&QuarterCar::new(
            laden,
            Suspension::new(400e3, 17e3).unwrap(),
        ));
        assert!((m17.damping_ratio - 0.12).abs() < 0.01, "{m17:?}");
        assert!(!road_friendly(&m17).passes() && road_friendly(&m17).frequency_ok);
        let cs_min = damping_for_ratio(&laden, 400e3, 0.2, 200e3)
            .unwrap()
            .unwrap();
        let at_min = body_mode(&QuarterCar::new(
            laden,
            Suspension::new(400e3, cs_min).unwrap(),
        ));
        assert!((at_min.damping_ratio - 0.2).abs() < 1e-9);
        assert!(cs_min > 20e3 && cs_min < 30e3, "{cs_min}");
        let chosen = body_mode(&QuarterCar::new(
            laden,
            Suspension::new(400e3, 30e3).unwrap(),
        ));
        assert!(road_friendly(&chosen).passes(), "{chosen:?}");
        assert!(
            chosen.damped_hz > 1.0 && chosen.damped_hz < 1.2,
            "{chosen:?}"
        );
        assert!((chosen.damping_ratio - 0.213).abs() < 0.005, "{chosen:?}");
        let unladen = Vehicle::new(2250.0, 500.0, 1.75e6).unwrap();
        let m = body_mode(&QuarterCar::new(
            unladen,
            Suspension::new(400e3, 30e3).unwrap(),
        ));
        assert!(m.damping_ratio > 0.2, "{m:?}");
        assert_eq!(damping_for_ratio(&laden, 400e3, 0.2, 1e3).unwrap(), None);
    }

    /// DLC from a time-domain run against the frequency-domain RMS tire
    /// deflection (second method): 200 s of class-B road at 80 km/h, the
    /// truck corner with the road-friendly damper; within 3 % (a single
    /// realisation scatters ~1 %).
    #[test]
    fn dynamic_load_coefficient_time_vs_frequency() {
        let v = Vehicle::new(4500.0, 500.0, 1.75e6).unwrap();
        let s = Suspension::new(400e3, 30e3).unwrap();
        let course = Course {
            segments: vec![Segment::new(64e-6, 80.0, 200.0).unwrap()],
        };
        let p = synthesize(&course, 1e-3, Band::THESIS, 11).unwrap();
        let h = simulate_law_history(&v, &p, &mut Passive::new(s), &Hardware::IDEAL).unwrap();
        let dlc_td = dynamic_load_coefficient(&v, &h.tire_deflection);
        let fd = SpectralGrid::new(
            RoadInput::new(64e-6, 80.0 / 3.6).unwrap(),
            Band::THESIS,
            4000,
        )
        .evaluate(&QuarterCar::new(v, s));
        let dlc_fd = v.kt() * fd.tire_deflection_rms / ((v.ms() + v.mus()) * G);
        assert!((dlc_td / dlc_fd - 1.0).abs() < 0.03, "{dlc_td} vs {dlc_fd}");
        assert!(dlc_fd > 0.005 && dlc_fd < 0.3, "{dlc_fd}");
    }
}
