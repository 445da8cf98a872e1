//! The design problem with the pneumatic spring's feasibility as a
//! constraint: the thesis' four objectives over `(ks, cs)`
//! ([`crate::design::DesignProblem`]) whose designs must be realisable by
//! the dual-chamber spring at every sprung mass the lookup table will be
//! used at, and optionally road-friendly (EU 96/53/EC Annex II) at the
//! heaviest of them (the directive's maximum load).
//! NSGA-II ranks it by Deb's constrained domination
//! ([`crate::ga::Problem::constraint_violation`]).
//!
//! **Violation.** For design `x = (ks, cs)` and the constraint masses
//! `m_1..m_k`, the total violation is dimensionless,
//!
//! `V(x) = Σ_i r(ks, m_i) + f(ks, cs, max_i m_i)`,
//!
//! * reach: `r = max(0, k_lo - ks, ks - k_hi) / ks` with `[k_lo, k_hi]` the
//!   stiffness range the spring reaches while holding `m_i` at ride height
//!   ([`DualChamberSpring::stiffness_range`]: `p2` from the ambient to the
//!   supply-limited bound, the stiffness linear and increasing in `p2`), so
//!   `r = 0` exactly when [`DualChamberSpring::schedule`] finds both
//!   pressures within `[pa, ps]`; a mass the supply cannot carry at all
//!   gives `r = 1` (no stiffness realises it);
//! * road-friendly, when asked: `f = max(0, 0.2 - ζ)/0.2 + max(0, f_d - 2.0
//!   Hz)/2.0 Hz` with `ζ` and `f_d` the damping ratio and damped frequency
//!   of the body mode of the linear quarter car at the heaviest constraint
//!   mass from its 2-DOF
//!   eigenvalues ([`super::heavy::body_mode`]); 0 when the design passes
//!   both conditions ([`super::heavy::road_friendly`]).
//!
//! `V = 0` is feasible; a design with smaller `V` beats one with larger `V`
//! in the GA's ranking, and feasible ones are compared by Pareto dominance
//! on the objectives (Deb 2000; Deb et al. 2002, §VI). The objectives are
//! those of the wrapped problem, unchanged.

use super::heavy::{MAX_BODY_FREQUENCY_HZ, MIN_DAMPING_RATIO, body_mode};
use super::spring::DualChamberSpring;
use crate::design::DesignProblem;
use crate::ga::Problem;
use crate::vehicle::{QuarterCar, Suspension, Vehicle};

/// [`DesignProblem`] constrained by the spring's reach (module doc).
pub struct FeasibleDesignProblem<'a> {
    /// The unconstrained problem (vehicle at the GA's mass, box, grid).
    pub inner: DesignProblem<'a>,
    /// The spring that has to realise every design.
    pub spring: DualChamberSpring,
    /// Sprung masses \[kg\] at which every design must be reachable.
    pub masses: Vec<f64>,
    /// Also require the road-friendly body mode at the heaviest of them.
    pub road_friendly: bool,
}

impl FeasibleDesignProblem<'_> {
    /// Reach violation of `ks` \[N/m\] at `ms` \[kg\] (module doc, `r`).
    pub fn reach_violation(&self, ks: f64, ms: f64) -> f64 {
        match self.spring.stiffness_range(ms) {
            Some((lo, hi)) => (lo - ks).max(ks - hi).max(0.0) / ks,
            None => 1.0,
        }
    }

    /// Road-friendly violation of `(ks, cs)` at `ms` \[kg\] (module doc,
    /// `f`); 0 when not asked for.
    pub fn road_friendly_violation(&self, ks: f64, cs: f64, ms: f64) -> f64 {
        if !self.road_friendly {
            return 0.0;
        }
        let v = self.inner.vehicle;
        let (Ok(veh), Ok(s)) = (Vehicle::new(ms, v.mus(), v.kt()), Suspension::new(ks, cs)) else {
            return f64::INFINITY;
        };
        let mode = body_mode(&QuarterCar::new(veh, s));
        (MIN_DAMPING_RATIO - mode.damping_ratio).max(0.0) / MIN_DAMPING_RATIO
            + (mode.damped_hz - MAX_BODY_FREQUENCY_HZ).max(0.0) / MAX_BODY_FREQUENCY_HZ
    }
}

impl Problem for FeasibleDesignProblem<'_> {
    fn n_vars(&self) -> usize {
        self.inner.n_vars()
    }
    fn n_objs(&self) -> usize {
        self.inner.n_objs()
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        self.inner.bounds()
    }
    fn evaluate(&self, x: &[f64], out: &mut [f64]) {
        self.inner.evaluate(x, out)
    }
    /// `V(x)` of the module doc, on the design clamped into the box (as the
    /// objectives are).
    fn constraint_violation(&self, x: &[f64]) -> f64 {
        let (ks, cs) = self.inner.space.clamp(x[0], x[1]);
        let reach: f64 = self
            .masses
            .iter()
            .map(|&m| self.reach_violation(ks, m))
            .sum();
        let heaviest = self.masses.iter().copied().fold(f64::NAN, f64::max);
        if heaviest.is_nan() {
            return reach;
        }
        reach + self.road_friendly_violation(ks, cs, heaviest)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::freq::SpectralGrid;
    use crate::ga::{Nsga2Config, nsga2};
    use crate::objectives::DesignSpace;
    use crate::pneumatic::G;

    fn grid() -> SpectralGrid {
        SpectralGrid::new(
            crate::road::RoadInput::new(256e-6, 100.0 / 3.6).unwrap(),
            crate::road::Band::THESIS,
            400,
        )
    }

    /// The reach violation is zero exactly where the schedule succeeds, and
    /// its size is the relative distance to the hand-computed range edge:
    /// with `p2 = pa`, `p1 = (ms g + pa A1)/A1`... checked against
    /// `k = n (p1 A1²/V1 + p2 A2²/V2)` evaluated here independently.
    #[test]
    fn reach_violation_matches_schedule_and_hand_range() {
        let g = grid();
        let spring = DualChamberSpring::passenger_car();
        let p = *spring.params();
        let problem = FeasibleDesignProblem {
            inner: DesignProblem {
                vehicle: Vehicle::new(504.5, 45.45, 192_000.0).unwrap(),
                space: DesignSpace::new((5_000.0, 80_000.0), (1_000.0, 6_000.0)).unwrap(),
                grid: &g,
            },
            spring,
            masses: vec![504.5],
            road_friendly: false,
        };
        // Lower edge by hand: p2 = pa, p1 from the force balance
        // p1 A1 - p2 A2 - pa (A1 - A2) = ms g, volumes at mid-stroke.
        let (v1, v2) = (
            p.v1_dead + p.a1 * p.stroke / 2.0,
            p.v2_dead + p.a2 * p.stroke / 2.0,
        );
        let pa = p.p_ambient;
        let p1 = (504.5 * G + pa * (p.a1 - p.a2) + pa * p.a2) / p.a1;
        let k_lo = p.n * (p1 * p.a1 * p.a1 / v1 + pa * p.a2 * p.a2 / v2);
        let below = 0.9 * k_lo;
        assert!((problem.reach_violation(below, 504.5) - 0.1 / 0.9).abs() < 1e-9);
        assert!(spring.schedule(below, 504.5).is_err());
        for ks in [1.0001 * k_lo, 26_400.0, 35_200.0] {
            assert_eq!(problem.reach_violation(ks, 504.5), 0.0, "{ks}");
            assert!(spring.schedule(ks, 504.5).is_ok(), "{ks}");
        }
        let (_, hi) = spring.stiffness_range(504.5).unwrap();
        assert!(problem.reach_violation(1.01 * hi, 504.5) > 0.0);
        assert!(spring.schedule(1.01 * hi, 504.5).is_err());
        // A mass the supply cannot carry: 1.
        assert_eq!(problem.reach_violation(26_400.0, 1e5), 1.0);
    }

    /// Road-friendly violation: zero for the truck's 30 kN·s/m passive
    /// damper at 6,750 kg (ζ = 0.213, 1.10 Hz, the experiment's documented
    /// baseline) and positive, by the formula, for a 17 kN·s/m one
    /// (ζ ≈ 0.12 there).
    #[test]
    fn road_friendly_violation_follows_the_body_mode() {
        let g = grid();
        let problem = FeasibleDesignProblem {
            inner: DesignProblem {
                vehicle: Vehicle::new(4500.0, 500.0, 1.75e6).unwrap(),
                space: DesignSpace::new((200_000.0, 600_000.0), (10_000.0, 60_000.0)).unwrap(),
                grid: &g,
            },
            spring: DualChamberSpring::truck_corner(),
            masses: vec![6750.0],
            road_friendly: true,
        };
        assert_eq!(
            problem.road_friendly_violation(400_000.0, 30_000.0, 6750.0),
            0.0
        );
        let v = problem.road_friendly_violation(400_000.0, 17_000.0, 6750.0);
        let mode = body_mode(&QuarterCar::new(
            Vehicle::new(6750.0, 500.0, 1.75e6).unwrap(),
            Suspension::new(400_000.0, 17_000.0).unwrap(),
        ));
        assert!((mode.damping_ratio - 0.12).abs() < 0.01, "{mode:?}");
        assert!((v - (0.2 - mode.damping_ratio) / 0.2).abs() < 1e-12, "{v}");
    }

    /// The constrained GA archives only designs the spring reaches at every
    /// constraint mass, although the box reaches far beyond; with a box the
    /// spring covers, the constraint is inactive and the run is the
    /// unconstrained one bit for bit.
    #[test]
    fn constrained_ga_keeps_only_reachable_designs() {
        let g = grid();
        let spring = DualChamberSpring::passenger_car();
        let vehicle = Vehicle::new(504.5, 45.45, 192_000.0).unwrap();
        let cfg = Nsga2Config {
            population: 24,
            generations: 15,
            seed: 3,
            ..Nsga2Config::default()
        };
        let masses = vec![454.5, 504.5, 554.5];
        let wide = DesignSpace::new((5_000.0, 80_000.0), (500.0, 6_000.0)).unwrap();
        let problem = FeasibleDesignProblem {
            inner: DesignProblem {
                vehicle,
                space: wide,
                grid: &g,
            },
            spring,
            masses: masses.clone(),
            road_friendly: false,
        };
        let res = nsga2(&problem, &cfg, &mut |_| {}).unwrap();
        assert!(!res.archive.is_empty());
        for i in &res.archive {
            for &m in &masses {
                assert!(spring.schedule(i.x[0], m).is_ok(), "{:?} at {m}", i.x);
            }
        }
        let free = nsga2(
            &DesignProblem {
                vehicle,
                space: wide,
                grid: &g,
            },
            &cfg,
            &mut |_| {},
        )
        .unwrap();
        assert!(
            free.archive
                .iter()
                .any(|i| masses.iter().any(|&m| spring.schedule(i.x[0], m).is_err())),
            "the unconstrained archive leaves the spring's reach"
        );
        let covered = DesignSpace::new((17_600.0, 35_200.0), (1_000.0, 6_000.0)).unwrap();
        let a = nsga2(
            &FeasibleDesignProblem {
                inner: DesignProblem {
                    vehicle,
                    space: covered,
                    grid: &g,
                },
                spring,
                masses,
                road_friendly: false,
            },
            &cfg,
            &mut |_| {},
        )
        .unwrap();
        let b = nsga2(
            &DesignProblem {
                vehicle,
                space: covered,
                grid: &g,
            },
            &cfg,
            &mut |_| {},
        )
        .unwrap();
        let bits = |r: &crate::ga::Nsga2Result| {
            r.archive
                .iter()
                .flat_map(|i| i.x.iter().chain(&i.f).map(|v| v.to_bits()))
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&a), bits(&b));
    }
}
