//! A damper's force–velocity characteristics per setting: measured tables
//! or a parametric digressive form, each with its own rebound and
//! compression branch, and how a law's command becomes a force.
//!
//! **Conventions.** `v = ż_def = ż_s − ż_us` \[m/s\] is the stroke velocity,
//! positive in extension (rebound); `F` \[N\] is the damper force, positive
//! when it resists extension, so a damper dissipates (`F·v ≥ 0`). Settings
//! are listed from the softest to the hardest.
//!
//! **Forms of a setting** ([`Setting`]):
//! - `linear`: `F = c·v`.
//! - `digressive`: per direction a slope below a knee velocity and another
//!   above it, `F = sgn(v)·(c_low·|v|)` for `|v| ≤ v_knee`, else
//!   `sgn(v)·(c_low·v_knee + c_high·(|v| − v_knee))` (the two-slope
//!   characteristic of a passenger-car damper with a blow-off valve).
//! - `table`: measured points `(v_i, F_i)` over both directions, through
//!   `(0, 0)` (added if the table leaves it out), interpolated monotonically
//!   ([`super::curve`]). Past its last point a table keeps its end slope;
//!   a force that would change sign there is held at zero.
//!
//! **Equivalent linear coefficient** of a setting at stroke-velocity
//! amplitude `V`: the `c` that dissipates the same energy per cycle of a
//! sinusoidal stroke `v = V cos θ`,
//!
//! ```text
//! c_eq(V) = (1 / (π V)) ∫_0^{2π} F(V cos θ) cos θ dθ
//! ```
//!
//! (for `F = c·v` it is `c`), taken by the midpoint rule over 4096 points
//! ([`DamperMap::reference_velocity_m_per_s`], 0.3 m/s by default: the
//! order of a passenger car's stroke-velocity amplitude on a class-B to
//! class-C road).
//!
//! **What a law gets** ([`DamperModel`]):
//! - `Design(i)` (the on-off laws' soft and hard design, the lookup
//!   table's states, a passive design): the setting whose equivalent
//!   coefficient equals the design's `cs`. A `continuous` damper (a
//!   continuously variable valve) blends the two settings around it,
//!   `F = (1 − λ)F_k(v) + λ F_{k+1}(v)` with `λ` linear in `c_eq`; a
//!   `discrete` one takes the setting of the nearest `c_eq`. Below the
//!   softest setting the softest, above the hardest the hardest.
//! - `Damping{c}` (continuous skyhook, hybrid, clipped LQR, a lagging
//!   damper): the force `c·v` asked at the present stroke velocity, and
//!   the damper delivers the nearest force it can produce at that `v`: a
//!   `continuous` damper anything between its softest and hardest curve
//!   (the request clipped to `[F_soft(v), F_hard(v)]`), a `discrete` one
//!   the nearest of its settings' forces.
//! - `Force{force}` (check-only laws): the design's force plus `force`.
//!
//! A map whose every setting is a line (`F = c_k·v` in both directions) is
//! linear: the plant then runs the linear car's exact discretisation with
//! each design's `cs` and each requested `c` replaced by what the damper
//! delivers (clipped to `[c_soft, c_hard]`, or the nearest `c_k`), so a
//! map of two lines equal to a law's `c_min` and `c_max` changes nothing.

use super::CornerError;
use super::curve::Curve;
use serde::{Deserialize, Serialize};

/// One setting's characteristic (module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "form", rename_all = "snake_case", deny_unknown_fields)]
pub enum Setting {
    /// `F = c·v`.
    Linear {
        /// Coefficient \[N·s/m\].
        c_ns_per_m: f64,
    },
    /// Two slopes per direction.
    Digressive {
        /// The rebound (extension, `v > 0`) branch.
        rebound: TwoSlope,
        /// The compression (`v < 0`) branch, as magnitudes.
        compression: TwoSlope,
    },
    /// Measured points over both directions.
    Table {
        /// Stroke velocities \[m/s\], strictly increasing, both signs.
        velocity_m_per_s: Vec<f64>,
        /// Forces \[N\], of the sign of their velocity.
        force_n: Vec<f64>,
    },
}

/// One branch of a digressive setting (module doc), as magnitudes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TwoSlope {
    /// Slope below the knee \[N·s/m\].
    pub low_ns_per_m: f64,
    /// Slope above the knee \[N·s/m\].
    pub high_ns_per_m: f64,
    /// Knee velocity \[m/s\].
    pub knee_m_per_s: f64,
}

impl TwoSlope {
    #[inline]
    fn at(&self, speed: f64) -> f64 {
        if speed <= self.knee_m_per_s {
            self.low_ns_per_m * speed
        } else {
            self.low_ns_per_m * self.knee_m_per_s + self.high_ns_per_m * (speed - self.knee_m_per_s)
        }
    }
}

/// How a damper reaches forces between its settings (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Variable {
    /// Any force between the softest and the hardest curve.
    #[default]
    Continuous,
    /// Only the settings' own curves.
    Discrete,
}

fn default_reference() -> f64 {
    0.3
}

/// A damper map: its settings, softest first (module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DamperMap {
    /// The settings, softest first.
    pub settings: Vec<Setting>,
    /// Continuous or discrete settings.
    #[serde(default)]
    pub variable: Variable,
    /// Stroke-velocity amplitude of the equivalent coefficient \[m/s\].
    #[serde(default = "default_reference")]
    pub reference_velocity_m_per_s: f64,
}

/// One setting, or a design's blend of two, ready to evaluate: `F(v)`.
#[derive(Debug, Clone)]
pub enum Shape {
    /// `c·v`.
    Line(f64),
    /// Rebound and compression two-slope branches.
    Two(TwoSlope, TwoSlope),
    /// A monotone table.
    Table(Curve),
    /// `(1 − λ)·a + λ·b`.
    Blend(Box<Shape>, Box<Shape>, f64),
}

impl Shape {
    #[inline]
    pub fn at(&self, v: f64) -> f64 {
        match self {
            Shape::Line(c) => c * v,
            Shape::Two(r, c) => {
                if v >= 0.0 {
                    r.at(v)
                } else {
                    -c.at(-v)
                }
            }
            Shape::Table(t) => {
                let f = t.at(v);
                if v >= 0.0 { f.max(0.0) } else { f.min(0.0) }
            }
            Shape::Blend(a, b, l) => (1.0 - l) * a.at(v) + l * b.at(v),
        }
    }

    fn line(&self) -> Option<f64> {
        match self {
            Shape::Line(c) => Some(*c),
            Shape::Two(r, c) => {
                let same = r.low_ns_per_m == r.high_ns_per_m
                    && c.low_ns_per_m == c.high_ns_per_m
                    && r.low_ns_per_m == c.low_ns_per_m;
                same.then_some(r.low_ns_per_m)
            }
            Shape::Table(t) => t.proportional(),
            Shape::Blend(..) => None,
        }
    }

    /// Velocities where the shape bends (for the ordering check).
    fn breaks(&self) -> Vec<f64> {
        match self {
            Shape::Line(_) => vec![],
            Shape::Two(r, c) => vec![r.knee_m_per_s, -c.knee_m_per_s],
            Shape::Table(t) => t.xs().to_vec(),
            Shape::Blend(a, b, _) => [a.breaks(), b.breaks()].concat(),
        }
    }
}

/// What a design index delivers (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Delivery {
    /// Setting `k` blended with `k + 1` by `λ` (`λ = 0`: setting `k` alone).
    Blend {
        /// The softer setting.
        k: usize,
        /// Weight of the harder one.
        lambda: f64,
    },
}

/// A validated damper map (module doc).
#[derive(Debug, Clone)]
pub struct DamperModel {
    shapes: Vec<Shape>,
    variable: Variable,
    /// Each setting's equivalent coefficient, increasing.
    c_eq: Vec<f64>,
    /// Every setting's slope, if every setting is a line.
    lines: Option<Vec<f64>>,
}

fn err(field: String, message: String) -> CornerError {
    CornerError { field, message }
}

fn finite(field: String, v: f64) -> Result<f64, CornerError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(err(field, format!("{v} is not a finite number")))
    }
}

impl DamperModel {
    /// Validates `map` (fields named relative to the map: `settings[1].force_n`).
    pub fn new(map: &DamperMap) -> Result<Self, CornerError> {
        if map.settings.is_empty() {
            return Err(err(
                "settings".into(),
                "a damper map needs at least one setting, softest first".into(),
            ));
        }
        let v_ref = finite(
            "reference_velocity_m_per_s".into(),
            map.reference_velocity_m_per_s,
        )?;
        if v_ref <= 0.0 {
            return Err(err(
                "reference_velocity_m_per_s".into(),
                format!("{v_ref} m/s: the reference stroke velocity must be > 0"),
            ));
        }
        let mut shapes = Vec::with_capacity(map.settings.len());
        for (i, s) in map.settings.iter().enumerate() {
            shapes.push(shape(i, s)?);
        }
        // Softer never harder: |F_k(v)| <= |F_{k+1}(v)| at every bend of
        // either curve, between bends and on a wide grid of speeds.
        let mut probe: Vec<f64> = (0..=120)
            .map(|j| 1e-3 * 10f64.powf(j as f64 * 3.5 / 120.0))
            .flat_map(|v| [v, -v])
            .collect();
        for s in &shapes {
            let b = s.breaks();
            probe.extend(&b);
            probe.extend(b.windows(2).map(|w| 0.5 * (w[0] + w[1])));
        }
        for k in 1..shapes.len() {
            for &v in &probe {
                let (soft, hard) = (shapes[k - 1].at(v).abs(), shapes[k].at(v).abs());
                if soft > hard * (1.0 + 1e-9) + 1e-9 {
                    return Err(err(
                        format!("settings[{}]", k - 1),
                        format!(
                            "setting {} is harder than the stiffer setting {k} at {v:.3} m/s \
                             ({soft:.1} N against {hard:.1} N): list the settings softest first, \
                             each at least as hard as the one before it at every velocity",
                            k - 1
                        ),
                    ));
                }
            }
        }
        let lines: Option<Vec<f64>> = shapes.iter().map(Shape::line).collect();
        let c_eq = match &lines {
            Some(l) => l.clone(),
            None => shapes.iter().map(|s| equivalent(s, v_ref)).collect(),
        };
        Ok(Self {
            shapes,
            variable: map.variable,
            c_eq,
            lines,
        })
    }

    /// The slope of every setting, if every setting is a line.
    pub fn lines(&self) -> Option<&[f64]> {
        self.lines.as_deref()
    }

    /// Each setting's equivalent linear coefficient \[N·s/m\] (module doc).
    pub fn equivalent_coefficients(&self) -> &[f64] {
        &self.c_eq
    }

    /// The number of settings.
    pub fn settings(&self) -> usize {
        self.shapes.len()
    }

    /// Setting `k`'s force at stroke velocity `v` \[N\].
    #[inline]
    pub fn setting_force(&self, k: usize, v: f64) -> f64 {
        self.shapes[k].at(v)
    }

    /// What a design of damping `cs` \[N·s/m\] delivers (module doc).
    pub fn delivery(&self, cs: f64) -> Delivery {
        let c = &self.c_eq;
        let last = c.len() - 1;
        if cs <= c[0] {
            return Delivery::Blend { k: 0, lambda: 0.0 };
        }
        if cs >= c[last] {
            return Delivery::Blend {
                k: last,
                lambda: 0.0,
            };
        }
        let k = c.partition_point(|&x| x <= cs) - 1;
        let span = c[k + 1] - c[k];
        let lambda = if span > 0.0 { (cs - c[k]) / span } else { 0.0 };
        match self.variable {
            Variable::Continuous => Delivery::Blend { k, lambda },
            Variable::Discrete => Delivery::Blend {
                k: if lambda > 0.5 { k + 1 } else { k },
                lambda: 0.0,
            },
        }
    }

    /// The characteristic of delivery `d` as one shape: a setting, or the
    /// blend of two, collapsed to one two-slope or linear shape where both
    /// are of that form with the same knees (the same `F(v)`, one
    /// evaluation).
    pub fn shape(&self, d: Delivery) -> Shape {
        let Delivery::Blend { k, lambda } = d;
        if lambda == 0.0 {
            return self.shapes[k].clone();
        }
        let mix = |a: f64, b: f64| (1.0 - lambda) * a + lambda * b;
        let two = |a: &TwoSlope, b: &TwoSlope| TwoSlope {
            low_ns_per_m: mix(a.low_ns_per_m, b.low_ns_per_m),
            high_ns_per_m: mix(a.high_ns_per_m, b.high_ns_per_m),
            knee_m_per_s: a.knee_m_per_s,
        };
        match (&self.shapes[k], &self.shapes[k + 1]) {
            (Shape::Line(a), Shape::Line(b)) => Shape::Line(mix(*a, *b)),
            (Shape::Two(ar, ac), Shape::Two(br, bc))
                if ar.knee_m_per_s == br.knee_m_per_s && ac.knee_m_per_s == bc.knee_m_per_s =>
            {
                Shape::Two(two(ar, br), two(ac, bc))
            }
            (a, b) => Shape::Blend(Box::new(a.clone()), Box::new(b.clone()), lambda),
        }
    }

    /// The force of delivery `d` at `v` \[N\].
    #[inline]
    pub fn delivered(&self, d: Delivery, v: f64) -> f64 {
        let Delivery::Blend { k, lambda } = d;
        let f = self.shapes[k].at(v);
        if lambda == 0.0 {
            f
        } else {
            (1.0 - lambda) * f + lambda * self.shapes[k + 1].at(v)
        }
    }

    /// The force delivered for a request `f_req` \[N\] at `v` (module doc).
    #[inline]
    pub fn nearest(&self, f_req: f64, v: f64) -> f64 {
        let last = self.shapes.len() - 1;
        match self.variable {
            Variable::Continuous => {
                let (a, b) = (self.shapes[0].at(v), self.shapes[last].at(v));
                f_req.clamp(a.min(b), a.max(b))
            }
            Variable::Discrete => {
                let mut best = self.shapes[0].at(v);
                for s in &self.shapes[1..] {
                    let f = s.at(v);
                    if (f - f_req).abs() < (best - f_req).abs() {
                        best = f;
                    }
                }
                best
            }
        }
    }

    /// What a linear map delivers for a requested coefficient `c`: clipped
    /// to the band (continuous) or the nearest setting's slope (discrete).
    pub fn linear_coefficient(&self, c: f64) -> Option<f64> {
        let l = self.lines.as_ref()?;
        let last = l.len() - 1;
        Some(match self.variable {
            Variable::Continuous => c.clamp(l[0], l[last]),
            Variable::Discrete => *l
                .iter()
                .min_by(|a, b| (*a - c).abs().total_cmp(&(*b - c).abs()))
                .unwrap_or(&l[0]),
        })
    }
}

/// `c_eq(V)` by the midpoint rule over 4096 points (module doc).
fn equivalent(s: &Shape, v_ref: f64) -> f64 {
    const N: usize = 4096;
    let h = std::f64::consts::TAU / N as f64;
    let sum: f64 = (0..N)
        .map(|j| {
            let c = ((j as f64 + 0.5) * h).cos();
            s.at(v_ref * c) * c
        })
        .sum();
    sum * h / (std::f64::consts::PI * v_ref)
}

fn shape(i: usize, s: &Setting) -> Result<Shape, CornerError> {
    let at = |f: &str| format!("settings[{i}].{f}");
    Ok(match s {
        Setting::Linear { c_ns_per_m } => {
            let c = finite(at("c_ns_per_m"), *c_ns_per_m)?;
            if c < 0.0 {
                return Err(err(
                    at("c_ns_per_m"),
                    format!(
                        "{c} N·s/m: a damper's coefficient must be >= 0 (F·v < 0 would add energy)"
                    ),
                ));
            }
            Shape::Line(c)
        }
        Setting::Digressive {
            rebound,
            compression,
        } => {
            for (side, b) in [("rebound", rebound), ("compression", compression)] {
                for (f, v) in [
                    ("low_ns_per_m", b.low_ns_per_m),
                    ("high_ns_per_m", b.high_ns_per_m),
                    ("knee_m_per_s", b.knee_m_per_s),
                ] {
                    let v = finite(at(&format!("{side}.{f}")), v)?;
                    if v < 0.0 {
                        return Err(err(
                            at(&format!("{side}.{f}")),
                            format!(
                                "{v}: slopes and knees are magnitudes, >= 0 (a negative slope makes F·v < 0, a damper that adds energy)"
                            ),
                        ));
                    }
                }
            }
            Shape::Two(*rebound, *compression)
        }
        Setting::Table {
            velocity_m_per_s,
            force_n,
        } => {
            if velocity_m_per_s.len() != force_n.len() {
                return Err(err(
                    at("force_n"),
                    format!(
                        "{} forces for {} velocities: give one force per velocity",
                        force_n.len(),
                        velocity_m_per_s.len()
                    ),
                ));
            }
            for (j, (&v, &f)) in velocity_m_per_s.iter().zip(force_n).enumerate() {
                finite(at(&format!("velocity_m_per_s[{j}]")), v)?;
                finite(at(&format!("force_n[{j}]")), f)?;
                if f * v < 0.0 || (v == 0.0 && f != 0.0) {
                    return Err(err(
                        at(&format!("force_n[{j}]")),
                        format!(
                            "{f} N at {v} m/s: a damper's force has the sign of its stroke velocity \
                             (positive in rebound, negative in compression, zero at rest); \
                             F·v < 0 would add energy"
                        ),
                    ));
                }
                if j > 0 && v <= velocity_m_per_s[j - 1] {
                    return Err(err(
                        at(&format!("velocity_m_per_s[{j}]")),
                        format!(
                            "{v} m/s after {} m/s: velocities must be strictly increasing \
                             (compression first, negative, then rebound)",
                            velocity_m_per_s[j - 1]
                        ),
                    ));
                }
            }
            let (lo, hi) = (
                velocity_m_per_s.first().copied().unwrap_or(0.0),
                velocity_m_per_s.last().copied().unwrap_or(0.0),
            );
            if lo >= 0.0 || hi <= 0.0 {
                return Err(err(
                    at("velocity_m_per_s"),
                    "a table needs points in compression (v < 0) and in rebound (v > 0)".into(),
                ));
            }
            let (mut x, mut y) = (velocity_m_per_s.clone(), force_n.clone());
            if !x.contains(&0.0) {
                let j = x.partition_point(|&v| v < 0.0);
                x.insert(j, 0.0);
                y.insert(j, 0.0);
            }
            Shape::Table(Curve::new(x, y).map_err(|e| err(at("velocity_m_per_s"), e.to_string()))?)
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two(low: f64, high: f64, knee: f64) -> TwoSlope {
        TwoSlope {
            low_ns_per_m: low,
            high_ns_per_m: high,
            knee_m_per_s: knee,
        }
    }

    fn map(settings: Vec<Setting>) -> DamperMap {
        DamperMap {
            settings,
            variable: Variable::Continuous,
            reference_velocity_m_per_s: 0.3,
        }
    }

    /// The equivalent coefficient against a second method: the energy of
    /// one cycle `∮ F dx` integrated in time by Simpson's rule on a stroke
    /// `x = X sin ωt`, divided by the linear damper's `π c ω X²`; 1e-6
    /// relative. A line's is its slope.
    #[test]
    fn equivalent_coefficient_is_equal_energy_per_cycle() {
        let m = DamperModel::new(&map(vec![Setting::Digressive {
            rebound: two(6000.0, 1500.0, 0.1),
            compression: two(2000.0, 600.0, 0.1),
        }]))
        .unwrap();
        let (v_amp, w) = (0.3, 2.0 * std::f64::consts::PI * 1.5);
        let x_amp = v_amp / w;
        let n = 20_000;
        let period = 2.0 * std::f64::consts::PI / w;
        let h = period / n as f64;
        let power = |t: f64| {
            let v = v_amp * (w * t).cos();
            m.setting_force(0, v) * v
        };
        let mut e = power(0.0) + power(period);
        for j in 1..n {
            e += power(j as f64 * h) * if j % 2 == 1 { 4.0 } else { 2.0 };
        }
        e *= h / 3.0;
        let c = e / (std::f64::consts::PI * w * x_amp * x_amp);
        let got = m.equivalent_coefficients()[0];
        assert!((got - c).abs() < 1e-6 * c, "{got} {c}");
        let l = DamperModel::new(&map(vec![Setting::Linear { c_ns_per_m: 2500.0 }])).unwrap();
        assert_eq!(l.equivalent_coefficients(), &[2500.0]);
        assert_eq!(l.lines(), Some(&[2500.0][..]));
    }

    /// A design between two settings blends them by its coefficient; a
    /// request outside the band is clipped to the nearest curve.
    #[test]
    fn commands_become_forces() {
        let m = DamperModel::new(&map(vec![
            Setting::Linear { c_ns_per_m: 1000.0 },
            Setting::Linear { c_ns_per_m: 3000.0 },
        ]))
        .unwrap();
        let d = m.delivery(1500.0);
        assert_eq!(d, Delivery::Blend { k: 0, lambda: 0.25 });
        assert!((m.delivered(d, 0.2) - 300.0).abs() < 1e-12);
        assert_eq!(m.delivery(500.0), Delivery::Blend { k: 0, lambda: 0.0 });
        assert_eq!(m.delivery(9000.0), Delivery::Blend { k: 1, lambda: 0.0 });
        assert_eq!(m.nearest(5000.0 * 0.2, 0.2), 600.0);
        assert_eq!(m.nearest(100.0 * -0.2, -0.2), -200.0);
        assert_eq!(m.nearest(2000.0 * 0.2, 0.2), 400.0);
        assert_eq!(m.linear_coefficient(4000.0), Some(3000.0));
        let mut disc = map(vec![
            Setting::Linear { c_ns_per_m: 1000.0 },
            Setting::Linear { c_ns_per_m: 3000.0 },
        ]);
        disc.variable = Variable::Discrete;
        let m = DamperModel::new(&disc).unwrap();
        assert_eq!(m.nearest(2100.0 * 0.2, 0.2), 600.0);
        assert_eq!(m.delivery(1900.0), Delivery::Blend { k: 0, lambda: 0.0 });
        assert_eq!(m.linear_coefficient(2100.0), Some(3000.0));
    }

    #[test]
    fn bad_maps_name_their_field() {
        let f = |s: Vec<Setting>| DamperModel::new(&map(s)).unwrap_err().field;
        let table = |v: Vec<f64>, f: Vec<f64>| Setting::Table {
            velocity_m_per_s: v,
            force_n: f,
        };
        assert_eq!(
            f(vec![table(vec![-1.0, 0.5, 0.2], vec![-100.0, 50.0, 80.0])]),
            "settings[0].velocity_m_per_s[2]"
        );
        assert_eq!(
            f(vec![table(vec![-1.0, 0.5], vec![100.0, 50.0])]),
            "settings[0].force_n[0]"
        );
        assert_eq!(
            f(vec![table(vec![-1.0, 0.5], vec![-100.0, f64::NAN])]),
            "settings[0].force_n[1]"
        );
        assert_eq!(
            f(vec![
                Setting::Linear { c_ns_per_m: 3000.0 },
                Setting::Linear { c_ns_per_m: 1000.0 }
            ]),
            "settings[0]"
        );
        assert_eq!(
            f(vec![Setting::Linear { c_ns_per_m: -1.0 }]),
            "settings[0].c_ns_per_m"
        );
    }
}
