//! `vehicle_model.lookup.rear_lqr:` — the rear axle's fast damper law of
//! the half car (`stages::vehicles::preview`): a clipped LQR of the rear
//! corner, with (`preview` mode) or without (`rear_lqr` mode) the front
//! axle's measured road as preview of the next wheelbase. The settings are
//! shared by both modes, so the pair differs only in the feedforward.
//! Validation returns `(dotted field, message)`, so a force weight ≤ 0, a
//! negative output weight, a damper range with `c_max <= c_min` or no
//! previewed stretch is a one-line `file:line:col` error before any stage
//! runs.

use serde::{Deserialize, Serialize};
use stages::laws::{DamperRange, LqrWeights};
use stages::vehicles::preview::RearLqr;

/// The rear law's settings (defaults: the `wide_clipped_lqr` weights of
/// `experiments/controllers.yaml`, the wide damper range).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RearLqrSpec {
    /// Weight on the rear body-point acceleration² \[1/(m/s²)²\].
    pub q_accel: f64,
    /// Weight on the rear tyre deflection² \[1/m²\].
    pub q_tire: f64,
    /// Weight on the rear stroke² \[1/m²\].
    pub q_stroke: f64,
    /// Force weight \[1/N²\], > 0.
    pub r: f64,
    /// Rear damper range `[c_min, c_max]` \[N·s/m\].
    pub damper_ns_per_m: [f64; 2],
    /// Previewed stretches over the wheelbase (1..=1000).
    pub preview_points: usize,
}

impl Default for RearLqrSpec {
    fn default() -> Self {
        Self {
            q_accel: 1.0,
            q_tire: 1e5,
            q_stroke: 0.0,
            r: 1e-6,
            damper_ns_per_m: [300.0, 4500.0],
            preview_points: 28,
        }
    }
}

impl RearLqrSpec {
    /// Checks the settings; `at` is the section's dotted path.
    pub fn validate(&self, at: &str) -> Result<(), (String, String)> {
        for (name, v) in [
            ("q_accel", self.q_accel),
            ("q_tire", self.q_tire),
            ("q_stroke", self.q_stroke),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err((
                    format!("{at}.{name}"),
                    format!("weight {v} must be finite and >= 0, e.g. 0 to leave the output out"),
                ));
            }
        }
        if !(self.r.is_finite() && self.r > 0.0) {
            return Err((
                format!("{at}.r"),
                format!(
                    "force weight {} must be > 0 [1/N^2] (the LQR needs a cost on the force), e.g. 1.0e-6",
                    self.r
                ),
            ));
        }
        let [lo, hi] = self.damper_ns_per_m;
        if let Err(e) = DamperRange::new(lo, hi) {
            return Err((
                format!("{at}.damper_ns_per_m"),
                format!("{e}: give [c_min, c_max] with 0 <= c_min < c_max, e.g. [300, 4500]"),
            ));
        }
        if !(1..=1000).contains(&self.preview_points) {
            return Err((
                format!("{at}.preview_points"),
                format!(
                    "{} previewed stretches: give 1 to 1000 (28 is 0.1 m on a 2.8 m wheelbase)",
                    self.preview_points
                ),
            ));
        }
        Ok(())
    }

    /// The law (validated settings), with or without the feedforward.
    pub fn law(&self, preview: bool) -> RearLqr {
        let [lo, hi] = self.damper_ns_per_m;
        RearLqr {
            weights: LqrWeights::diagonal(self.q_accel, self.q_tire, self.q_stroke, self.r),
            range: DamperRange::new(lo, hi).unwrap_or_else(|_| {
                DamperRange::new(300.0, 4500.0).unwrap_or_else(|_| unreachable!())
            }),
            preview,
            preview_points: self.preview_points,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each bad value names its field; the defaults pass and give the
    /// documented law.
    #[test]
    fn bad_values_name_their_field() {
        let at = "vehicle_model.lookup.rear_lqr";
        let d = RearLqrSpec::default;
        assert!(d().validate(at).is_ok());
        let field = |s: RearLqrSpec| s.validate(at).unwrap_err().0;
        assert_eq!(field(RearLqrSpec { r: 0.0, ..d() }), format!("{at}.r"));
        assert_eq!(field(RearLqrSpec { r: -1.0, ..d() }), format!("{at}.r"));
        assert_eq!(
            field(RearLqrSpec {
                q_tire: -1.0,
                ..d()
            }),
            format!("{at}.q_tire")
        );
        assert_eq!(
            field(RearLqrSpec {
                damper_ns_per_m: [3000.0, 300.0],
                ..d()
            }),
            format!("{at}.damper_ns_per_m")
        );
        assert_eq!(
            field(RearLqrSpec {
                preview_points: 0,
                ..d()
            }),
            format!("{at}.preview_points")
        );
        let l = d().law(true);
        assert!(l.preview && l.preview_points == 28);
        assert_eq!(l.range.c_max(), 4500.0);
        assert_eq!(l.weights.r, 1e-6);
    }
}
