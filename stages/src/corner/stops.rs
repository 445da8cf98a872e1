//! Bump and rebound stops: nonlinear springs past a free travel, with
//! their own damping.
//!
//! **Geometry.** The stroke `s = z_s − z_us` \[m\] is measured from the
//! static ride position, positive in extension. The stops sit at
//! `travel_m = [s_bump, s_rebound]`, `s_bump < 0 < s_rebound`: the bump
//! stop is met at `s ≤ s_bump`, with penetration `d = s_bump − s`, the
//! rebound stop at `s ≥ s_rebound`, `d = s − s_rebound`.
//!
//! **Force** (positive resisting extension, as the damper's): the stop's
//! spring `k(d)` (a force–deflection table through `(0, 0)`,
//! interpolated monotonically, or the progressive polynomial
//! `k1·d + k2·d² + k3·d³`) plus its damping `c_stop·ḋ`, never pulling:
//! `F = max(0, k(d) + c_stop·ṡ)` in rebound, `F = −max(0, k(d) − c_stop·ṡ)`
//! in bump. Its potential energy (for the energy checks) is `∫_0^d k`.

use super::CornerError;
use super::curve::Curve;
use serde::{Deserialize, Serialize};

/// A stop's spring (module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "form", rename_all = "snake_case", deny_unknown_fields)]
pub enum StopSpring {
    /// `k1·d + k2·d² + k3·d³`.
    Polynomial {
        /// \[N/m\].
        k1_n_per_m: f64,
        /// \[N/m²\].
        #[serde(default)]
        k2_n_per_m2: f64,
        /// \[N/m³\].
        #[serde(default)]
        k3_n_per_m3: f64,
    },
    /// Measured force against penetration.
    Table {
        /// Penetration \[m\], strictly increasing, from 0.
        deflection_m: Vec<f64>,
        /// Force \[N\], non-negative and non-decreasing.
        force_n: Vec<f64>,
    },
}

/// The stops of a corner (module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stops {
    /// Where the bump and the rebound stop are met \[m\]: `[s_bump,
    /// s_rebound]`, stroke from the static ride position, bump negative.
    pub travel_m: [f64; 2],
    /// The bump stop's spring.
    pub bump: StopSpring,
    /// The rebound stop's spring.
    pub rebound: StopSpring,
    /// Damping while a stop is engaged \[N·s/m\].
    #[serde(default)]
    pub damping_ns_per_m: f64,
}

#[derive(Debug, Clone)]
enum Spring {
    Poly(f64, f64, f64),
    Table(Curve),
}

impl Spring {
    #[inline]
    fn force(&self, d: f64) -> f64 {
        match self {
            Spring::Poly(k1, k2, k3) => d * (k1 + d * (k2 + d * k3)),
            Spring::Table(c) => c.at(d).max(0.0),
        }
    }

    /// `∫_0^d k` (the table's by the trapezoid rule on 2000 steps).
    fn energy(&self, d: f64) -> f64 {
        match self {
            Spring::Poly(k1, k2, k3) => d * d * (k1 / 2.0 + d * (k2 / 3.0 + d * k3 / 4.0)),
            Spring::Table(_) => {
                let n = 2000;
                let h = d / n as f64;
                (0..n)
                    .map(|j| 0.5 * h * (self.force(j as f64 * h) + self.force((j + 1) as f64 * h)))
                    .sum()
            }
        }
    }
}

/// Validated stops (module doc).
#[derive(Debug, Clone)]
pub struct StopModel {
    bump_at: f64,
    rebound_at: f64,
    bump: Spring,
    rebound: Spring,
    c: f64,
}

fn err(field: String, message: String) -> CornerError {
    CornerError { field, message }
}

fn spring(side: &str, s: &StopSpring) -> Result<Spring, CornerError> {
    let at = |f: &str| format!("{side}.{f}");
    match s {
        StopSpring::Polynomial {
            k1_n_per_m,
            k2_n_per_m2,
            k3_n_per_m3,
        } => {
            for (f, v) in [
                ("k1_n_per_m", *k1_n_per_m),
                ("k2_n_per_m2", *k2_n_per_m2),
                ("k3_n_per_m3", *k3_n_per_m3),
            ] {
                if !v.is_finite() || v < 0.0 {
                    return Err(err(
                        at(f),
                        format!(
                            "{v}: a stop's coefficients are finite and >= 0 (a progressive spring)"
                        ),
                    ));
                }
            }
            if *k1_n_per_m + *k2_n_per_m2 + *k3_n_per_m3 <= 0.0 {
                return Err(err(
                    at("k1_n_per_m"),
                    "a stop needs a coefficient > 0".into(),
                ));
            }
            Ok(Spring::Poly(*k1_n_per_m, *k2_n_per_m2, *k3_n_per_m3))
        }
        StopSpring::Table {
            deflection_m,
            force_n,
        } => {
            if deflection_m.len() != force_n.len() {
                return Err(err(
                    at("force_n"),
                    format!(
                        "{} forces for {} deflections: one per deflection",
                        force_n.len(),
                        deflection_m.len()
                    ),
                ));
            }
            for (j, (&d, &f)) in deflection_m.iter().zip(force_n).enumerate() {
                if !d.is_finite() || d < 0.0 {
                    return Err(err(
                        at(&format!("deflection_m[{j}]")),
                        format!("{d}: penetrations are finite and >= 0"),
                    ));
                }
                if !f.is_finite() || f < 0.0 || (d == 0.0 && f != 0.0) {
                    return Err(err(
                        at(&format!("force_n[{j}]")),
                        format!("{f} N: a stop's force is finite, >= 0 and zero at first contact"),
                    ));
                }
                if j > 0 && d <= deflection_m[j - 1] {
                    return Err(err(
                        at(&format!("deflection_m[{j}]")),
                        format!(
                            "{d} m after {} m: deflections must be strictly increasing",
                            deflection_m[j - 1]
                        ),
                    ));
                }
                if j > 0 && f < force_n[j - 1] {
                    return Err(err(
                        at(&format!("force_n[{j}]")),
                        format!(
                            "{f} N after {} N: a stop's force does not fall as it is pushed further",
                            force_n[j - 1]
                        ),
                    ));
                }
            }
            let (mut x, mut y) = (deflection_m.clone(), force_n.clone());
            if x.first() != Some(&0.0) {
                x.insert(0, 0.0);
                y.insert(0, 0.0);
            }
            Ok(Spring::Table(
                Curve::new(x, y).map_err(|e| err(at("deflection_m"), e.to_string()))?,
            ))
        }
    }
}

impl StopModel {
    /// Validates `s` (fields named relative to the stops: `travel_m`, `bump.force_n[2]`).
    pub fn new(s: &Stops) -> Result<Self, CornerError> {
        let [b, r] = s.travel_m;
        if !b.is_finite() || !r.is_finite() {
            return Err(err(
                "travel_m".into(),
                "the stops' travel must be finite".into(),
            ));
        }
        if b > 0.0 && r < 0.0 {
            return Err(err(
                "travel_m".into(),
                format!(
                    "[{b}, {r}] looks swapped: write [bump, rebound], the bump stop's stroke negative \
                     (compression) and the rebound stop's positive (extension), e.g. [{r}, {b}]"
                ),
            ));
        }
        if b >= 0.0 || r <= 0.0 {
            return Err(err(
                "travel_m".into(),
                format!(
                    "[{b}, {r}]: each stop needs a free travel > 0 from the static ride position: \
                     the bump stop at a negative stroke, the rebound stop at a positive one"
                ),
            ));
        }
        if !s.damping_ns_per_m.is_finite() || s.damping_ns_per_m < 0.0 {
            return Err(err(
                "damping_ns_per_m".into(),
                format!(
                    "{}: a stop's damping is finite and >= 0",
                    s.damping_ns_per_m
                ),
            ));
        }
        Ok(Self {
            bump_at: b,
            rebound_at: r,
            bump: spring("bump", &s.bump)?,
            rebound: spring("rebound", &s.rebound)?,
            c: s.damping_ns_per_m,
        })
    }

    /// Whether stroke `s` touches neither stop.
    #[inline]
    pub fn free(&self, s: f64) -> bool {
        s > self.bump_at && s < self.rebound_at
    }

    /// The stops' force at stroke `s`, stroke rate `sd` \[N\] (module doc).
    #[inline]
    pub fn force(&self, s: f64, sd: f64) -> f64 {
        if s >= self.rebound_at {
            (self.rebound.force(s - self.rebound_at) + self.c * sd).max(0.0)
        } else if s <= self.bump_at {
            -(self.bump.force(self.bump_at - s) - self.c * sd).max(0.0)
        } else {
            0.0
        }
    }

    /// The stops' potential energy at stroke `s` \[J\].
    pub fn energy(&self, s: f64) -> f64 {
        if s >= self.rebound_at {
            self.rebound.energy(s - self.rebound_at)
        } else if s <= self.bump_at {
            self.bump.energy(self.bump_at - s)
        } else {
            0.0
        }
    }

    /// `[s_bump, s_rebound]` \[m\].
    pub fn travel(&self) -> [f64; 2] {
        [self.bump_at, self.rebound_at]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stops(travel: [f64; 2]) -> Stops {
        Stops {
            travel_m: travel,
            bump: StopSpring::Table {
                deflection_m: vec![0.0, 0.01, 0.02, 0.03],
                force_n: vec![0.0, 500.0, 2000.0, 6000.0],
            },
            rebound: StopSpring::Polynomial {
                k1_n_per_m: 1e5,
                k2_n_per_m2: 0.0,
                k3_n_per_m3: 1e8,
            },
            damping_ns_per_m: 0.0,
        }
    }

    #[test]
    fn forces_by_side() {
        let m = StopModel::new(&stops([-0.07, 0.05])).unwrap();
        assert_eq!(m.force(0.0, 1.0), 0.0);
        assert!(m.free(0.049) && !m.free(0.05) && !m.free(-0.07));
        assert!((m.force(-0.09, 0.0) + 2000.0).abs() < 1e-9);
        let d: f64 = 0.01;
        assert!((m.force(0.06, 0.0) - (1e5 * d + 1e8 * d.powi(3))).abs() < 1e-9);
        assert!((m.energy(0.06) - (0.5e5 * d * d + 0.25e8 * d.powi(4))).abs() < 1e-12);
    }

    #[test]
    fn bad_stops_name_their_field() {
        let f = |s: Stops| StopModel::new(&s).unwrap_err().field;
        assert_eq!(f(stops([0.07, -0.05])), "travel_m");
        assert!(
            StopModel::new(&stops([0.07, -0.05]))
                .unwrap_err()
                .message
                .contains("swapped")
        );
        assert_eq!(f(stops([0.0, 0.05])), "travel_m");
        let mut s = stops([-0.07, 0.05]);
        s.bump = StopSpring::Table {
            deflection_m: vec![0.0, 0.02, 0.01],
            force_n: vec![0.0, 1.0, 2.0],
        };
        assert_eq!(f(s), "bump.deflection_m[2]");
    }
}
