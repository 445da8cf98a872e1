//! Quarter-car parameters with validating constructors.
//!
//! The model is the two-degree-of-freedom quarter car of the thesis (ch. 2,
//! eqs. 2.1–2.2 as corrected in the reading notes §1), all quantities in SI
//! units and measured from static equilibrium:
//!
//! ```text
//! ms  xs''  = ks (xus - xs) + cs (xus' - xs')
//! mus xus'' = kt (r - xus) - ks (xus - xs) - cs (xus' - xs')
//! ```
//!
//! `ms` sprung mass \[kg\], `mus` unsprung mass \[kg\], `ks` suspension
//! stiffness \[N/m\], `cs` suspension damping \[N·s/m\], `kt` tire stiffness
//! \[N/m\] (tire damping is zero). The suspension pair `(ks, cs)` is what a
//! controller switches, so it is a value of its own: [`Suspension`].

use crate::error::{ModelError, non_negative, positive};
use serde::{Deserialize, Serialize};

/// The part of the car a controller does not change: masses and tire.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Vehicle {
    ms: f64,
    mus: f64,
    kt: f64,
}

impl Vehicle {
    /// Validates and builds a vehicle: `ms`, `mus` in kg and `kt` in N/m,
    /// each finite and > 0.
    pub fn new(ms: f64, mus: f64, kt: f64) -> Result<Self, ModelError> {
        Ok(Self {
            ms: positive("sprung mass", "ms", ms, "kg")?,
            mus: positive("unsprung mass", "mus", mus, "kg")?,
            kt: positive("tire stiffness", "kt", kt, "N/m")?,
        })
    }
    /// Sprung mass \[kg\].
    pub fn ms(&self) -> f64 {
        self.ms
    }
    /// Unsprung mass \[kg\].
    pub fn mus(&self) -> f64 {
        self.mus
    }
    /// Tire stiffness \[N/m\].
    pub fn kt(&self) -> f64 {
        self.kt
    }
    /// The same vehicle with another sprung mass.
    pub fn with_ms(&self, ms: f64) -> Result<Self, ModelError> {
        Self::new(ms, self.mus, self.kt)
    }
}

/// A suspension setting: stiffness `ks` \[N/m\] (> 0) and damping `cs`
/// \[N·s/m\] (>= 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Suspension {
    ks: f64,
    cs: f64,
}

impl Suspension {
    /// Validates and builds a suspension setting.
    pub fn new(ks: f64, cs: f64) -> Result<Self, ModelError> {
        Ok(Self {
            ks: positive("suspension stiffness", "ks", ks, "N/m")?,
            cs: non_negative("suspension damping", "cs", cs, "N·s/m")?,
        })
    }
    /// Stiffness \[N/m\].
    pub fn ks(&self) -> f64 {
        self.ks
    }
    /// Damping \[N·s/m\].
    pub fn cs(&self) -> f64 {
        self.cs
    }
}

/// A whole quarter car: a [`Vehicle`] fitted with a [`Suspension`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct QuarterCar {
    /// Masses and tire.
    pub vehicle: Vehicle,
    /// Spring and damper.
    pub suspension: Suspension,
}

impl QuarterCar {
    /// Assembles a car from validated parts.
    pub fn new(vehicle: Vehicle, suspension: Suspension) -> Self {
        Self {
            vehicle,
            suspension,
        }
    }

    /// Undamped natural frequencies \[Hz\] of the 2-DOF system (`cs` set to
    /// zero), lower (body) first.
    ///
    /// Solves `det(K - ω² M) = 0` with `M = diag(ms, mus)` and
    /// `K = [[ks, -ks], [-ks, ks + kt]]`, i.e. the quadratic in `λ = ω²`
    /// `ms mus λ² - (ms (ks + kt) + mus ks) λ + ks kt = 0`; the smaller root
    /// is taken with the cancellation-free form `λ1 = 2c / (b + sqrt(b² - 4ac))`.
    /// Thesis objective 4 (reading notes §1).
    pub fn natural_frequencies_hz(&self) -> (f64, f64) {
        let (ms, mus, kt) = (self.vehicle.ms, self.vehicle.mus, self.vehicle.kt);
        let ks = self.suspension.ks;
        let a = ms * mus;
        let b = ms * (ks + kt) + mus * ks;
        let c = ks * kt;
        let disc = (b * b - 4.0 * a * c).max(0.0).sqrt();
        let lam_hi = (b + disc) / (2.0 * a);
        let lam_lo = 2.0 * c / (b + disc);
        let tau = std::f64::consts::TAU;
        (lam_lo.sqrt() / tau, lam_hi.sqrt() / tau)
    }

    /// The sprung (body) undamped natural frequency \[Hz\]: the lower root of
    /// [`Self::natural_frequencies_hz`].
    pub fn sprung_natural_frequency_hz(&self) -> f64 {
        self.natural_frequencies_hz().0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_non_positive_and_nan() {
        let e = Vehicle::new(-1.0, 45.45, 170e3).unwrap_err();
        assert_eq!(e.symbol, "ms");
        assert!(e.to_string().contains("-1 kg"), "{e}");
        assert!(Vehicle::new(454.5, 0.0, 170e3).is_err());
        assert!(Vehicle::new(454.5, 45.45, f64::NAN).is_err());
        assert!(Suspension::new(0.0, 3000.0).is_err());
        assert!(Suspension::new(26400.0, -1.0).is_err());
        assert!(Suspension::new(26400.0, 0.0).is_ok());
    }

    /// Against the two single-DOF limits: with `kt -> inf` the body mode is
    /// `sqrt(ks/ms)`, and the product of the two eigenvalues is
    /// `ks kt / (ms mus)` (Vieta). Tolerance 1e-12 relative.
    #[test]
    fn natural_frequency_matches_vieta_and_limit() {
        let v = Vehicle::new(454.5, 45.45, 170e3).unwrap();
        let car = QuarterCar::new(v, Suspension::new(26400.0, 3000.0).unwrap());
        let (f1, f2) = car.natural_frequencies_hz();
        let tau = std::f64::consts::TAU;
        let prod = (f1 * tau).powi(2) * (f2 * tau).powi(2);
        let expect = 26400.0 * 170e3 / (454.5 * 45.45);
        assert!((prod / expect - 1.0).abs() < 1e-12);
        let stiff = QuarterCar::new(
            Vehicle::new(454.5, 45.45, 1e15).unwrap(),
            Suspension::new(26400.0, 0.0).unwrap(),
        );
        let f_body = (26400.0f64 / 454.5).sqrt() / tau;
        assert!((stiff.sprung_natural_frequency_hz() / f_body - 1.0).abs() < 1e-9);
        assert!(f1 > 1.0 && f1 < 1.3, "{f1}");
    }
}
