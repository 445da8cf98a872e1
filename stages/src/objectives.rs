//! The thesis' four objectives over the `(ks, cs)` design space, their
//! extremes (Table 3-1) and normalisation (eqs. 3.4–3.7), and the dense-grid
//! map of the design space into objective space.
//!
//! Objectives (thesis §3.2.2, reading notes §3), all frequency domain over
//! the band (default 0.05–30 Hz) for one road input:
//!
//! | # | name | quantity | unit | sense |
//! |---|------|----------|------|-------|
//! | 1 | comfort  | one-third-octave `Wk`-weighted RMS sprung acceleration | m/s² | minimise |
//! | 2 | rattle   | RMS suspension deflection | m | minimise |
//! | 3 | handling | RMS tire deflection | m | minimise |
//! | 4 | natural frequency | undamped sprung natural frequency | Hz | maximise |
//!
//! Normalisation: `n_j = (o_j - min_j) / (max_j - min_j)` with the extremes
//! over the design box, so `n_j ∈ [0, 1]` and 0 is each objective's minimum.

use crate::error::{ModelError, positive};
use crate::freq::SpectralGrid;
use crate::vehicle::{QuarterCar, Suspension, Vehicle};
use serde::{Deserialize, Serialize};

/// Names of the objectives in order.
pub const NAMES: [&str; 4] = ["comfort", "rattle", "handling", "natural_frequency"];

/// Whether each objective is maximised (only the natural frequency).
pub const MAXIMISE: [bool; 4] = [false, false, false, true];

/// The rectangular `(ks, cs)` design box.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DesignSpace {
    /// Stiffness range \[N/m\].
    pub ks: (f64, f64),
    /// Damping range \[N·s/m\].
    pub cs: (f64, f64),
}

impl DesignSpace {
    /// Validates `0 < lo < hi` for both ranges.
    pub fn new(ks: (f64, f64), cs: (f64, f64)) -> Result<Self, ModelError> {
        for (name, (lo, hi), unit) in [
            ("design_space.ks", ks, "N/m"),
            ("design_space.cs", cs, "N·s/m"),
        ] {
            positive("design-space lower bound", name, lo, unit)?;
            if !(hi.is_finite() && hi > lo) {
                return Err(ModelError {
                    quantity: "design-space upper bound",
                    symbol: name,
                    value: hi,
                    unit,
                    allowed: format!("a finite number greater than the lower bound {lo}"),
                });
            }
        }
        Ok(Self { ks, cs })
    }

    /// Clamps a design into the box.
    pub fn clamp(&self, ks: f64, cs: f64) -> (f64, f64) {
        (
            ks.clamp(self.ks.0, self.ks.1),
            cs.clamp(self.cs.0, self.cs.1),
        )
    }
}

/// Raw objective values `[comfort, rattle, handling, natural_frequency]`.
pub fn evaluate(vehicle: &Vehicle, s: Suspension, grid: &SpectralGrid) -> [f64; 4] {
    let m = grid.evaluate(&QuarterCar::new(*vehicle, s));
    [
        m.sprung_accel_weighted_rms,
        m.suspension_deflection_rms,
        m.tire_deflection_rms,
        m.natural_frequency_hz,
    ]
}

/// Where each objective takes its minimum and maximum over the box (Table
/// 3-1), with the values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Extremes {
    /// Minimum value per objective.
    pub min: [f64; 4],
    /// Maximum value per objective.
    pub max: [f64; 4],
    /// `(ks, cs)` of each minimum.
    pub argmin: [(f64, f64); 4],
    /// `(ks, cs)` of each maximum.
    pub argmax: [(f64, f64); 4],
}

impl Extremes {
    /// Normalised objectives (eqs. 3.4–3.7).
    pub fn normalise(&self, raw: &[f64; 4]) -> [f64; 4] {
        let mut n = [0.0; 4];
        for j in 0..4 {
            let span = self.max[j] - self.min[j];
            n[j] = if span > 0.0 {
                (raw[j] - self.min[j]) / span
            } else {
                0.0
            };
        }
        n
    }
}

/// The design box sampled on an `n × n` grid (ks outer, cs inner), with raw
/// objectives at every node.
#[derive(Debug, Clone)]
pub struct DenseGrid {
    /// Stiffness of each design \[N/m\].
    pub ks: Vec<f64>,
    /// Damping of each design \[N·s/m\].
    pub cs: Vec<f64>,
    /// Raw objectives of each design.
    pub objectives: Vec<[f64; 4]>,
}

/// Evaluates the `n × n` grid over `space` (`n >= 2`), rows in parallel
/// (rayon); the result does not depend on the number of threads.
pub fn dense_grid(
    vehicle: &Vehicle,
    space: &DesignSpace,
    grid: &SpectralGrid,
    n: usize,
) -> DenseGrid {
    use rayon::prelude::*;
    let n = n.max(2);
    let at = |i: usize, lo: f64, hi: f64| lo + (hi - lo) * i as f64 / (n - 1) as f64;
    let rows: Vec<Vec<(f64, f64, [f64; 4])>> = (0..n)
        .into_par_iter()
        .map(|i| {
            let ks = at(i, space.ks.0, space.ks.1);
            let row: Vec<Suspension> = (0..n)
                .map(|j| {
                    Suspension::new(ks, at(j, space.cs.0, space.cs.1))
                        .unwrap_or_else(|_| unreachable!("the box is validated positive"))
                })
                .collect();
            row.iter()
                .zip(grid.evaluate_many(vehicle, &row))
                .map(|(s, m)| {
                    let o = [
                        m.sprung_accel_weighted_rms,
                        m.suspension_deflection_rms,
                        m.tire_deflection_rms,
                        m.natural_frequency_hz,
                    ];
                    (ks, s.cs(), o)
                })
                .collect()
        })
        .collect();
    let mut out = DenseGrid {
        ks: Vec::with_capacity(n * n),
        cs: Vec::with_capacity(n * n),
        objectives: Vec::with_capacity(n * n),
    };
    for (ks, cs, o) in rows.into_iter().flatten() {
        out.ks.push(ks);
        out.cs.push(cs);
        out.objectives.push(o);
    }
    out
}

/// Extremes of every objective over the box: the best node of `dense`, then
/// a bounded pattern search (steps halved from the grid spacing down to
/// 1e-7 of the range) so interior optima such as the minimum tire
/// deflection are located to well under 0.01 N·s/m.
pub fn extremes(
    vehicle: &Vehicle,
    space: &DesignSpace,
    grid: &SpectralGrid,
    dense: &DenseGrid,
) -> Extremes {
    let n = (dense.ks.len() as f64).sqrt().round().max(2.0);
    let mut ex = Extremes {
        min: [0.0; 4],
        max: [0.0; 4],
        argmin: [(0.0, 0.0); 4],
        argmax: [(0.0, 0.0); 4],
    };
    for j in 0..4 {
        for maximise in [false, true] {
            let sign = if maximise { -1.0 } else { 1.0 };
            let f = |ks: f64, cs: f64| {
                sign * evaluate(
                    vehicle,
                    Suspension::new(ks, cs).unwrap_or_else(|_| unreachable!()),
                    grid,
                )[j]
            };
            let best = (0..dense.ks.len())
                .min_by(|&a, &b| {
                    (sign * dense.objectives[a][j]).total_cmp(&(sign * dense.objectives[b][j]))
                })
                .unwrap_or(0);
            let (mut x, mut y) = (dense.ks[best], dense.cs[best]);
            let mut fx = f(x, y);
            let (mut hx, mut hy) = (
                (space.ks.1 - space.ks.0) / (n - 1.0),
                (space.cs.1 - space.cs.0) / (n - 1.0),
            );
            while hx > 1e-7 * (space.ks.1 - space.ks.0) {
                let mut moved = false;
                for (dx, dy) in [(hx, 0.0), (-hx, 0.0), (0.0, hy), (0.0, -hy)] {
                    let (cx, cy) = space.clamp(x + dx, y + dy);
                    let fc = f(cx, cy);
                    if fc < fx {
                        (x, y, fx) = (cx, cy, fc);
                        moved = true;
                    }
                }
                if !moved {
                    hx *= 0.5;
                    hy *= 0.5;
                }
            }
            if maximise {
                ex.max[j] = -fx;
                ex.argmax[j] = (x, y);
            } else {
                ex.min[j] = fx;
                ex.argmin[j] = (x, y);
            }
        }
    }
    ex
}

/// Objectives in minimisation form for dominance: the natural frequency is
/// negated.
pub fn as_minimised(raw: &[f64; 4]) -> [f64; 4] {
    [raw[0], raw[1], raw[2], -raw[3]]
}

/// Normalised objectives in minimisation form (`1 - n4` for the natural
/// frequency), each in [0, 1]: the space in which hypervolume and IGD are
/// reported, with reference point (1, 1, 1, 1).
pub fn normalised_minimised(ex: &Extremes, raw: &[f64; 4]) -> [f64; 4] {
    let n = ex.normalise(raw);
    [n[0], n[1], n[2], 1.0 - n[3]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::{Band, RoadInput};

    fn setup(ms: f64) -> (Vehicle, DesignSpace, SpectralGrid) {
        (
            Vehicle::new(ms, 45.45, 170e3).unwrap(),
            DesignSpace::new((17600.0, 35200.0), (1500.0, 4500.0)).unwrap(),
            SpectralGrid::new(
                RoadInput::new(256e-6, 100.0 / 3.6).unwrap(),
                Band::THESIS,
                2000,
            ),
        )
    }

    /// Table 3-1: corners of every extreme as the thesis lists them, and the
    /// minimum tire deflection at ks = 17600 N/m with cs ≈ 2800–2950 N·s/m,
    /// rising with mass (reading notes §7). The exact optimum sits about 1.8 %
    /// below the thesis' GA values (published 2850.1, 2894.4, 2933.4): the
    /// optimum is flat and a GA stops near it. Tolerance: the notes' range
    /// widened by 2 % at the low end (2744 N·s/m).
    #[test]
    fn table_3_1_corners() {
        let mut last_cs = 0.0;
        for ms in [454.5, 504.5, 554.5] {
            let (v, space, grid) = setup(ms);
            let dense = dense_grid(&v, &space, &grid, 21);
            let ex = extremes(&v, &space, &grid, &dense);
            let hi = (35200.0, 4500.0);
            let lo = (17600.0, 1500.0);
            assert_eq!(ex.argmax[0], hi, "comfort max");
            assert_eq!(ex.argmin[0], lo, "comfort min");
            assert_eq!(ex.argmax[1], lo, "rattle max");
            assert_eq!(ex.argmin[1], hi, "rattle min");
            assert_eq!(ex.argmax[2], (35200.0, 1500.0), "handling max");
            assert_eq!(ex.argmax[3].0, 35200.0, "natural frequency max");
            assert_eq!(ex.argmin[3].0, 17600.0, "natural frequency min");
            let (ks, cs) = ex.argmin[2];
            assert_eq!(ks, 17600.0, "handling min ks at {ms}");
            assert!(
                (2744.0..=2950.0).contains(&cs),
                "handling min cs {cs} at {ms}"
            );
            assert!(cs > last_cs);
            last_cs = cs;
        }
    }
}
