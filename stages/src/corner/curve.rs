//! A monotone piecewise-cubic curve through measured points: the damper
//! maps' and the end stops' tables.
//!
//! **Method.** Piecewise cubic Hermite interpolation with the
//! shape-preserving slopes of Fritsch and Carlson (SIAM J. Numer. Anal.
//! 17(2), 1980, 238–246) in the three-point form of Fritsch and Butland
//! (SIAM J. Sci. Stat. Comput. 5(2), 1984): at an interior point `i` with
//! secants `δ_{i-1}`, `δ_i` of the same sign, the slope is their weighted
//! harmonic mean
//!
//! ```text
//! d_i = (w1 + w2) / (w1/δ_{i-1} + w2/δ_i),  w1 = 2h_i + h_{i-1},  w2 = h_i + 2h_{i-1}
//! ```
//!
//! and `d_i = 0` where the secants differ in sign or one is zero (a local
//! extremum of the data stays one of the curve). The end slopes are the
//! one-sided three-point estimate, set to zero if its sign differs from
//! the end secant's and to `3δ` if it exceeds three times a secant of the
//! other sign's neighbour. On each interval the curve is then monotone
//! and stays between its end values: no overshoot between points, so a
//! force of one sign never changes sign between two points of that sign.
//!
//! **Outside the points** the curve continues as the straight line of its
//! end slope (`d_0`, `d_n`), so a damper or a stop met beyond its last
//! measured point keeps its last measured rate.

use crate::error::ModelError;
use serde::{Deserialize, Serialize};

/// A curve through points `(x_i, y_i)`, `x` strictly increasing (module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Points", into = "Points")]
pub struct Curve {
    x: Vec<f64>,
    y: Vec<f64>,
    /// Slope at each point.
    d: Vec<f64>,
}

/// The points of a [`Curve`], as files write them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Points {
    /// Abscissae, strictly increasing.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
}

impl TryFrom<Points> for Curve {
    type Error = ModelError;
    fn try_from(p: Points) -> Result<Self, ModelError> {
        Curve::new(p.x, p.y)
    }
}

impl From<Curve> for Points {
    fn from(c: Curve) -> Self {
        Points { x: c.x, y: c.y }
    }
}

fn refuse(quantity: &'static str, value: f64, allowed: &str) -> ModelError {
    ModelError {
        quantity,
        symbol: "points",
        value,
        unit: "",
        allowed: allowed.into(),
    }
}

impl Curve {
    /// The curve through `(x_i, y_i)`: at least two points, every value
    /// finite, `x` strictly increasing.
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Result<Self, ModelError> {
        if x.len() != y.len() {
            return Err(refuse(
                "number of ordinates of a table",
                y.len() as f64,
                &format!("one per abscissa ({})", x.len()),
            ));
        }
        if x.len() < 2 {
            return Err(refuse(
                "number of points of a table",
                x.len() as f64,
                "at least 2",
            ));
        }
        if let Some(v) = x.iter().chain(&y).find(|v| !v.is_finite()) {
            return Err(refuse("table value", *v, "a finite number"));
        }
        if let Some(w) = x.windows(2).find(|w| w[1] <= w[0]) {
            return Err(refuse(
                "table abscissa",
                w[1],
                &format!("strictly greater than the point before it ({})", w[0]),
            ));
        }
        let d = slopes(&x, &y);
        Ok(Self { x, y, d })
    }

    /// The straight line `y = k·x` through `x` (a linear table).
    pub fn line(k: f64, x: Vec<f64>) -> Result<Self, ModelError> {
        let y = x.iter().map(|v| k * v).collect();
        Self::new(x, y)
    }

    /// The points' abscissae.
    pub fn xs(&self) -> &[f64] {
        &self.x
    }

    /// The points' ordinates.
    pub fn ys(&self) -> &[f64] {
        &self.y
    }

    /// The curve at `t` (module doc: cubic Hermite inside, the end slope's
    /// line outside).
    #[inline]
    pub fn at(&self, t: f64) -> f64 {
        let n = self.x.len();
        if t <= self.x[0] {
            return self.y[0] + self.d[0] * (t - self.x[0]);
        }
        if t >= self.x[n - 1] {
            return self.y[n - 1] + self.d[n - 1] * (t - self.x[n - 1]);
        }
        // The interval [x_i, x_{i+1}) holding t.
        let i = self.x.partition_point(|&v| v <= t) - 1;
        let h = self.x[i + 1] - self.x[i];
        let s = (t - self.x[i]) / h;
        let (y0, y1, d0, d1) = (self.y[i], self.y[i + 1], self.d[i] * h, self.d[i + 1] * h);
        // Hermite basis: h00 = 2s³-3s²+1, h10 = s³-2s²+s, h01 = -2s³+3s², h11 = s³-s².
        let s2 = s * s;
        let s3 = s2 * s;
        (2.0 * s3 - 3.0 * s2 + 1.0) * y0
            + (s3 - 2.0 * s2 + s) * d0
            + (-2.0 * s3 + 3.0 * s2) * y1
            + (s3 - s2) * d1
    }

    /// Whether every point lies on one line through the origin, `y = k·x`
    /// (to 1e-12 relative), and that `k`.
    pub fn proportional(&self) -> Option<f64> {
        let (i, _) = self
            .x
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))?;
        if self.x[i] == 0.0 {
            return None;
        }
        let k = self.y[i] / self.x[i];
        let scale = self.y.iter().fold(0.0_f64, |m, v| m.max(v.abs())).max(1.0);
        self.x
            .iter()
            .zip(&self.y)
            .all(|(x, y)| (y - k * x).abs() <= 1e-12 * scale)
            .then_some(k)
    }
}

/// The Fritsch–Butland slopes with Fritsch–Carlson end conditions (module doc).
fn slopes(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let del: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
    if n == 2 {
        return vec![del[0], del[0]];
    }
    let mut d = vec![0.0; n];
    for i in 1..n - 1 {
        let (a, b) = (del[i - 1], del[i]);
        if a * b > 0.0 {
            let w1 = 2.0 * h[i] + h[i - 1];
            let w2 = h[i] + 2.0 * h[i - 1];
            d[i] = (w1 + w2) / (w1 / a + w2 / b);
        }
    }
    let end = |h0: f64, h1: f64, d0: f64, d1: f64| {
        let e = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
        if e * d0 <= 0.0 {
            0.0
        } else if d0 * d1 < 0.0 && e.abs() > 3.0 * d0.abs() {
            3.0 * d0
        } else {
            e
        }
    };
    d[0] = end(h[0], h[1], del[0], del[1]);
    d[n - 1] = end(h[n - 2], h[n - 3], del[n - 2], del[n - 3]);
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The curve passes through its points, is exact on data from a
    /// straight line, and between points of monotone data stays monotone
    /// and within the interval's end values (no overshoot).
    #[test]
    fn interpolates_without_overshoot() {
        let x = vec![-1.0, -0.3, -0.05, 0.0, 0.05, 0.1, 0.3, 1.0];
        let y = vec![-900.0, -500.0, -150.0, 0.0, 400.0, 700.0, 1100.0, 1800.0];
        let c = Curve::new(x.clone(), y.clone()).unwrap();
        for (a, b) in x.iter().zip(&y) {
            assert_eq!(c.at(*a), *b);
        }
        let mut prev = f64::NEG_INFINITY;
        for k in 0..=4000 {
            let t = -1.2 + 2.4 * k as f64 / 4000.0;
            let v = c.at(t);
            assert!(v >= prev - 1e-9, "not monotone at {t}");
            prev = v;
        }
        for w in 0..x.len() - 1 {
            for k in 0..=100 {
                let t = x[w] + (x[w + 1] - x[w]) * k as f64 / 100.0;
                let v = c.at(t);
                assert!(v >= y[w] - 1e-9 && v <= y[w + 1] + 1e-9, "overshoot at {t}");
            }
        }
        let l = Curve::line(2500.0, vec![-1.0, -0.2, 0.0, 0.4, 1.0]).unwrap();
        assert_eq!(l.proportional(), Some(2500.0));
        for t in [-1.5, -0.7, 0.01, 0.33, 2.0] {
            assert!((l.at(t) - 2500.0 * t).abs() < 1e-9, "{t}");
        }
        assert_eq!(c.proportional(), None);
    }

    /// A local extremum of the data is one of the curve (flat there), and
    /// a smooth function is reproduced to third order: halving the
    /// spacing divides the error by about 8 or more.
    #[test]
    fn converges_on_a_smooth_function() {
        let f = |t: f64| t.tanh();
        let err = |n: usize| {
            let x: Vec<f64> = (0..=n).map(|i| -2.0 + 4.0 * i as f64 / n as f64).collect();
            let y = x.iter().map(|&t| f(t)).collect();
            let c = Curve::new(x, y).unwrap();
            (0..=997)
                .map(|k| {
                    let t = -1.5 + 3.0 * k as f64 / 997.0;
                    (c.at(t) - f(t)).abs()
                })
                .fold(0.0, f64::max)
        };
        let (e1, e2) = (err(16), err(32));
        assert!(e1 / e2 > 7.0, "{e1} {e2}");
        let bump = Curve::new(vec![0.0, 1.0, 2.0], vec![0.0, 1.0, 0.0]).unwrap();
        assert!(bump.at(0.9) < 1.0 && bump.at(1.1) < 1.0);
    }

    #[test]
    fn bad_tables_are_refused() {
        assert!(Curve::new(vec![0.0, 0.0], vec![1.0, 2.0]).is_err());
        assert!(Curve::new(vec![0.0, 1.0], vec![f64::NAN, 2.0]).is_err());
        assert!(Curve::new(vec![0.0], vec![1.0]).is_err());
        assert!(Curve::new(vec![0.0, 1.0], vec![1.0]).is_err());
    }
}
