//! The design problem of thesis §3.2 as the GA sees it, and the two rules
//! that compare designs across sprung masses (§3.2.5).
//!
//! * [`DesignProblem`]: the four objectives of a `(ks, cs)` design, as a
//!   [`crate::ga::Problem`] (all minimised: the natural frequency is
//!   negated, [`crate::objectives::as_minimised`]).
//! * [`invariance_spreads`]: for designs evaluated under several masses,
//!   the largest spread (max − min across masses) of each normalised
//!   objective, over every design and over the designs whose normalised
//!   handling is below a bound under every mass (the thesis' "handling
//!   < 0.3" region, where the Pareto sets agree within ±2 %).
//! * [`mass_invariant_pick`]: Table 3-6's one design per class for all
//!   masses — of the per-mass picks of a class, the one with the smallest
//!   normalised handling (the first mass on a tie).

use crate::freq::SpectralGrid;
use crate::ga::Problem;
use crate::objectives::{self, DesignSpace};
use crate::vehicle::{Suspension, Vehicle};

/// The thesis' design problem for one vehicle on one objective road.
#[derive(Debug, Clone)]
pub struct DesignProblem<'a> {
    /// The vehicle (sprung mass included).
    pub vehicle: Vehicle,
    /// The `(ks, cs)` box.
    pub space: DesignSpace,
    /// Frequency grid of the objective road and band.
    pub grid: &'a SpectralGrid,
}

impl Problem for DesignProblem<'_> {
    fn n_vars(&self) -> usize {
        2
    }
    fn n_objs(&self) -> usize {
        4
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (
            vec![self.space.ks.0, self.space.cs.0],
            vec![self.space.ks.1, self.space.cs.1],
        )
    }
    /// Objectives of `x = [ks, cs]` (clamped into the box), minimised form.
    fn evaluate(&self, x: &[f64], out: &mut [f64]) {
        let (ks, cs) = self.space.clamp(x[0], x[1]);
        let s =
            Suspension::new(ks, cs).unwrap_or_else(|_| unreachable!("clamped into a positive box"));
        out.copy_from_slice(&objectives::as_minimised(&objectives::evaluate(
            &self.vehicle,
            s,
            self.grid,
        )));
    }
    /// Four designs per pass over the grid ([`SpectralGrid::evaluate_many`]),
    /// bit-identical to [`Problem::evaluate`] design by design.
    fn evaluate_batch(&self, xs: &[Vec<f64>], out: &mut [Vec<f64>]) {
        let designs: Vec<Suspension> = xs
            .iter()
            .map(|x| {
                let (ks, cs) = self.space.clamp(x[0], x[1]);
                Suspension::new(ks, cs)
                    .unwrap_or_else(|_| unreachable!("clamped into a positive box"))
            })
            .collect();
        for (m, o) in self
            .grid
            .evaluate_many(&self.vehicle, &designs)
            .iter()
            .zip(out.iter_mut())
        {
            o.copy_from_slice(&objectives::as_minimised(&[
                m.sprung_accel_weighted_rms,
                m.suspension_deflection_rms,
                m.tire_deflection_rms,
                m.natural_frequency_hz,
            ]));
        }
    }
}

/// Spreads of the normalised objectives between masses (module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct Spreads {
    /// Largest spread per objective where handling < the bound everywhere.
    pub where_handling_below: [f64; 4],
    /// Largest spread per objective over every design.
    pub everywhere: [f64; 4],
    /// Designs inside the handling region.
    pub designs_in_region: usize,
    /// Designs compared.
    pub designs: usize,
}

/// `norms[m][i]`: normalised objectives of design `i` under mass `m` (the
/// same designs in the same order for every mass). `below`: the bound on
/// normalised handling (objective index 2).
pub fn invariance_spreads(norms: &[Vec<[f64; 4]>], below: f64) -> Spreads {
    let n = norms.first().map(|v| v.len()).unwrap_or(0);
    let mut spread = [0.0f64; 4];
    let mut count = 0usize;
    let mut spread_all = [0.0f64; 4];
    for i in 0..n {
        let inside = norms.iter().all(|nm| nm[i][2] < below);
        for j in 0..4 {
            let vals: Vec<f64> = norms.iter().map(|nm| nm[i][j]).collect();
            let s = vals.iter().cloned().fold(f64::MIN, f64::max)
                - vals.iter().cloned().fold(f64::MAX, f64::min);
            spread_all[j] = spread_all[j].max(s);
            if inside {
                spread[j] = spread[j].max(s);
            }
        }
        count += inside as usize;
    }
    Spreads {
        where_handling_below: spread,
        everywhere: spread_all,
        designs_in_region: count,
        designs: n,
    }
}

/// Index of the mass whose pick has the smallest normalised handling:
/// `handling[m]` is the normalised handling of one class's pick under mass
/// `m`. `None` for an empty slice.
pub fn mass_invariant_pick(handling: &[f64]) -> Option<usize> {
    (0..handling.len()).min_by(|&a, &b| handling[a].total_cmp(&handling[b]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spreads_by_hand() {
        // Two masses, three designs; design 1 leaves the handling region.
        let norms = vec![
            vec![
                [0.1, 0.2, 0.1, 0.5],
                [0.3, 0.3, 0.5, 0.5],
                [0.0, 0.0, 0.2, 0.0],
            ],
            vec![
                [0.15, 0.2, 0.12, 0.4],
                [0.1, 0.9, 0.2, 0.5],
                [0.0, 0.05, 0.25, 0.0],
            ],
        ];
        let s = invariance_spreads(&norms, 0.3);
        assert_eq!(s.designs, 3);
        assert_eq!(s.designs_in_region, 2);
        let close = |a: [f64; 4], b: [f64; 4]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-15);
        assert!(
            close(s.where_handling_below, [0.05, 0.05, 0.05, 0.1]),
            "{s:?}"
        );
        assert!(close(s.everywhere, [0.2, 0.6, 0.3, 0.1]), "{s:?}");
    }

    #[test]
    fn pick_prefers_lowest_handling_then_first() {
        assert_eq!(mass_invariant_pick(&[0.3, 0.1, 0.2]), Some(1));
        assert_eq!(mass_invariant_pick(&[0.1, 0.1]), Some(0));
        assert_eq!(mass_invariant_pick(&[]), None);
    }

    /// The adapter returns the objectives of the clamped design, natural
    /// frequency negated.
    #[test]
    fn problem_matches_objectives() {
        use crate::road::{Band, RoadInput};
        let g = SpectralGrid::new(
            RoadInput::new(256e-6, 100.0 / 3.6).unwrap(),
            Band::THESIS,
            400,
        );
        let v = Vehicle::new(504.5, 45.45, 170e3).unwrap();
        let space = DesignSpace::new((17600.0, 35200.0), (1500.0, 4500.0)).unwrap();
        let p = DesignProblem {
            vehicle: v,
            space,
            grid: &g,
        };
        let mut out = [0.0; 4];
        p.evaluate(&[50000.0, 3000.0], &mut out);
        let raw = objectives::evaluate(&v, Suspension::new(35200.0, 3000.0).unwrap(), &g);
        assert_eq!(out[..3], raw[..3]);
        assert_eq!(out[3], -raw[3]);
    }
}
