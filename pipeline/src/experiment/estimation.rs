//! The `estimation:` section: road estimators run behind a faulty
//! unsprung accelerometer over courses whose class changes at known times,
//! at several speeds and sprung masses, in closed loop (the estimator
//! switches the designs) and in open loop (one fixed design).
//!
//! ```yaml
//! estimation:
//!   courses: [classes]              # names in `courses:` (default: sweep.course)
//!   speeds_kmh: [40, 70, 100, 130]  # each course driven at each speed (empty: its own speeds)
//!   mass_kg: [454.5, 554.5]         # sprung masses (default: sweep.mass_kg)
//!   seeds: {count: 4}               # road and sensor-noise seeds (default: sweep.seed)
//!   loops: [closed, open]
//!   open_loop_design: B             # the fixed design of open-loop runs
//!   baseline: thesis                # the entry that stands for the thesis' controller
//!   sensors:
//!     - {name: ideal}
//!     - {name: half_a, noise_fraction_of_class_a: 0.5}
//!     - {name: mems, noise_density_ug: 150, bias_mg: 10, bits: 16, range_g: 16}
//!   estimators:
//!     - {name: thesis, kind: count_rule}
//!     - {name: rms, kind: rms_corrected, hysteresis: 0.25, min_dwell_s: 10}
//!   check: {duration_s: 300, seeds: 4}
//! ```
//!
//! Every number is validated at load time, so an error names the field
//! with its `file:line:column`.

use super::Seeds;
use serde::{Deserialize, Serialize};
use stages::sensors::{DropoutMode, Noise, Quantiser, STANDARD_GRAVITY, SensorSpec};

/// Most estimation runs (estimators × sensors × loops × speeds × masses ×
/// courses × seeds) one experiment may hold.
pub const MAX_RUNS: usize = 20_000;

/// Which estimator an entry runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EstimatorKind {
    /// The thesis' count rule (Appendix C), with the experiment's
    /// `controller` settings and the pipeline's thresholds.
    CountRule,
    /// Windowed mean square ÷ the model gain at design, speed and mass.
    RmsCorrected,
    /// Welch periodogram ÷ the model FRF, fitted to the ISO 8608 shape.
    PsdFit,
}

/// Closed loop (the estimate picks the design) or open loop (one design).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, PartialOrd, Ord)]
#[serde(rename_all = "snake_case")]
pub enum LoopKind {
    /// The estimator's state selects the design.
    Closed,
    /// `open_loop_design` throughout.
    Open,
}

impl LoopKind {
    /// The name used in tables.
    pub fn name(self) -> &'static str {
        match self {
            LoopKind::Closed => "closed",
            LoopKind::Open => "open",
        }
    }
}

/// A road class whose design is meant (`A` … `D`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum DesignClass {
    /// Class A design (state 4).
    A,
    /// Class B design (state 3).
    B,
    /// Class C design (state 2).
    C,
    /// Class D design (state 1).
    D,
}

impl DesignClass {
    /// Controller state of the class: A → 4 … D → 1.
    pub fn state(self) -> usize {
        match self {
            DesignClass::A => 4,
            DesignClass::B => 3,
            DesignClass::C => 2,
            DesignClass::D => 1,
        }
    }
}

/// One estimator entry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EstimatorEntry {
    /// Name: a column value of the outputs. Letters, digits, `_`, `-`.
    pub name: String,
    /// Which estimator.
    pub kind: EstimatorKind,
    /// Relative hysteresis: on the thresholds for `count_rule` (the
    /// thesis' rule, in [0, 1)), on the ISO class bounds of `S0` for the
    /// others (in [0, 0.6)).
    #[serde(default)]
    pub hysteresis: f64,
    /// Minimum time between switches \[s\] (>= 0).
    #[serde(default)]
    pub min_dwell_s: f64,
    /// Whether `rms_corrected` / `psd_fit` are told the sensor's noise
    /// variance (true).
    #[serde(default = "yes")]
    pub known_noise: bool,
}

fn yes() -> bool {
    true
}

/// A dropout of the sensor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DropoutSpec {
    /// Start \[s\].
    pub start_s: f64,
    /// Duration \[s\].
    pub duration_s: f64,
    /// `stuck` or `missing`.
    pub mode: DropoutMode,
}

/// One sensor case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorCase {
    /// Name: a column value of the outputs.
    pub name: String,
    /// White noise RMS \[m/s²\] at the output rate.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise_rms_m_s2: Option<f64>,
    /// White noise density \[µg/√Hz\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise_density_ug: Option<f64>,
    /// White noise RMS as a fraction of the class-A signal RMS (the A
    /// design on the class-A mean road at the run's speed and mass).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise_fraction_of_class_a: Option<f64>,
    /// Constant bias \[mg\].
    #[serde(default)]
    pub bias_mg: f64,
    /// Quantiser resolution \[bits\] (with `range_g`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bits: Option<u32>,
    /// Quantiser full scale ±\[g\] (with `bits`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range_g: Option<f64>,
    /// Output rate \[Hz\].
    #[serde(default = "hundred")]
    pub sample_rate_hz: f64,
    /// Optional dropout.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dropout: Option<DropoutSpec>,
}

fn hundred() -> f64 {
    100.0
}

impl SensorCase {
    /// The sensor with an absolute noise RMS `sigma_a` \[m/s²\] standing in
    /// for `noise_fraction_of_class_a` (ignored otherwise).
    pub fn spec(&self, class_a_rms: f64) -> SensorSpec {
        let noise = match (
            self.noise_rms_m_s2,
            self.noise_density_ug,
            self.noise_fraction_of_class_a,
        ) {
            (Some(s), _, _) => Noise::Rms(s),
            (_, Some(d), _) => Noise::Density(d * 1e-6 * STANDARD_GRAVITY),
            (_, _, Some(f)) => Noise::Rms(f * class_a_rms),
            _ => Noise::None,
        };
        SensorSpec {
            sample_rate_hz: self.sample_rate_hz,
            noise,
            bias: self.bias_mg * 1e-3 * STANDARD_GRAVITY,
            quantiser: match (self.bits, self.range_g) {
                (Some(bits), Some(r)) => Some(Quantiser {
                    bits,
                    range: r * STANDARD_GRAVITY,
                }),
                _ => None,
            },
            dropout: self.dropout.map(|d| stages::sensors::Dropout {
                start_s: d.start_s,
                duration_s: d.duration_s,
                mode: d.mode,
            }),
        }
    }
}

/// The open-loop check of `rms_corrected` on stationary roads.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CheckSpec {
    /// Length of each stationary run \[s\].
    pub duration_s: f64,
    /// Road seeds per case.
    pub seeds: u64,
}

impl Default for CheckSpec {
    fn default() -> Self {
        Self {
            duration_s: 300.0,
            seeds: 4,
        }
    }
}

/// The `estimation:` section (module doc). No estimators: nothing runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct EstimationSpec {
    /// Courses of `courses:` (default: `sweep.course`).
    pub courses: Vec<String>,
    /// Speeds \[km/h\] each course is driven at (empty: its own speeds).
    pub speeds_kmh: Vec<f64>,
    /// Sprung masses \[kg\] (default: `sweep.mass_kg`).
    pub mass_kg: Vec<f64>,
    /// Road and sensor-noise seeds (default: `sweep.seed`).
    pub seeds: Option<Seeds>,
    /// Loops (default: closed).
    pub loops: Vec<LoopKind>,
    /// The design of open-loop runs (B).
    pub open_loop_design: Option<DesignClass>,
    /// Entry standing for the thesis' controller (default: the first
    /// `count_rule` entry).
    pub baseline: Option<String>,
    /// Sensor cases (default: one ideal sensor).
    pub sensors: Vec<SensorCase>,
    /// Estimators.
    pub estimators: Vec<EstimatorEntry>,
    /// The open-loop check of `rms_corrected` (none: not run).
    pub check: Option<CheckSpec>,
}

/// A field error: `(dotted path, message)`.
pub type FieldErr = (String, String);

fn valid_name(s: &str) -> bool {
    !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

impl EstimationSpec {
    /// Whether the section asks for anything.
    pub fn is_empty(&self) -> bool {
        self.estimators.is_empty()
    }

    /// The loops, defaulted.
    pub fn loops(&self) -> Vec<LoopKind> {
        if self.loops.is_empty() {
            vec![LoopKind::Closed]
        } else {
            self.loops.clone()
        }
    }

    /// The sensor cases, defaulted.
    pub fn sensors(&self) -> Vec<SensorCase> {
        if self.sensors.is_empty() {
            vec![SensorCase {
                name: "ideal".into(),
                noise_rms_m_s2: None,
                noise_density_ug: None,
                noise_fraction_of_class_a: None,
                bias_mg: 0.0,
                bits: None,
                range_g: None,
                sample_rate_hz: 100.0,
                dropout: None,
            }]
        } else {
            self.sensors.clone()
        }
    }

    /// The baseline entry's name, defaulted.
    pub fn baseline(&self) -> Option<String> {
        self.baseline.clone().or_else(|| {
            self.estimators
                .iter()
                .find(|e| e.kind == EstimatorKind::CountRule)
                .map(|e| e.name.clone())
        })
    }

    /// Checks the section on its own (names, ranges); the experiment
    /// checks courses and masses against the rest of the file.
    pub fn validate(&self, dt: f64) -> Result<(), FieldErr> {
        if self.is_empty() {
            return Ok(());
        }
        let mut seen = std::collections::BTreeSet::new();
        for (i, e) in self.estimators.iter().enumerate() {
            let at = format!("estimation.estimators[{i}]");
            if !valid_name(&e.name) {
                return Err((
                    format!("{at}.name"),
                    format!(
                        "{:?} is not a valid estimator name: use letters, digits, '-' and '_' only",
                        e.name
                    ),
                ));
            }
            if !seen.insert(e.name.clone()) {
                return Err((
                    format!("{at}.name"),
                    format!(
                        "estimator {:?} is listed twice: give each entry its own name",
                        e.name
                    ),
                ));
            }
            if !(e.min_dwell_s.is_finite() && e.min_dwell_s >= 0.0) {
                return Err((
                    format!("{at}.min_dwell_s"),
                    format!(
                        "min_dwell_s = {} s: a minimum dwell is a time >= 0 s (0: none), e.g. 10",
                        e.min_dwell_s
                    ),
                ));
            }
            let hi = if e.kind == EstimatorKind::CountRule {
                1.0
            } else {
                0.6
            };
            if !(e.hysteresis >= 0.0 && e.hysteresis < hi) {
                return Err((
                    format!("{at}.hysteresis"),
                    format!(
                        "hysteresis = {}: give a relative hysteresis in [0, {hi}) (0: none), e.g. 0.25",
                        e.hysteresis
                    ),
                ));
            }
        }
        if let Some(b) = self.baseline()
            && !self.estimators.iter().any(|e| e.name == b)
        {
            return Err((
                "estimation.baseline".into(),
                format!(
                    "unknown estimator {b:?}: the entries are {}",
                    self.estimators
                        .iter()
                        .map(|e| e.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        }
        let mut seen = std::collections::BTreeSet::new();
        for (i, s) in self.sensors.iter().enumerate() {
            let at = format!("estimation.sensors[{i}]");
            if !valid_name(&s.name) {
                return Err((
                    format!("{at}.name"),
                    format!(
                        "{:?} is not a valid sensor name: use letters, digits, '-' and '_' only",
                        s.name
                    ),
                ));
            }
            if !seen.insert(s.name.clone()) {
                return Err((
                    format!("{at}.name"),
                    format!(
                        "sensor {:?} is listed twice: give each case its own name",
                        s.name
                    ),
                ));
            }
            let forms = [
                s.noise_rms_m_s2.map(|v| ("noise_rms_m_s2", v, "m/s²")),
                s.noise_density_ug
                    .map(|v| ("noise_density_ug", v, "µg/√Hz")),
                s.noise_fraction_of_class_a
                    .map(|v| ("noise_fraction_of_class_a", v, "of the class-A RMS")),
            ];
            let given: Vec<_> = forms.iter().flatten().collect();
            if given.len() > 1 {
                return Err((
                    format!("{at}.{}", given[1].0),
                    format!(
                        "give one noise form, not both {} and {}",
                        given[0].0, given[1].0
                    ),
                ));
            }
            if let Some((f, v, unit)) = given.first()
                && !(v.is_finite() && *v >= 0.0)
            {
                return Err((
                    format!("{at}.{f}"),
                    format!("{f} = {v} {unit}: noise is a size >= 0 (0: none)"),
                ));
            }
            if s.bits.is_some() != s.range_g.is_some() {
                return Err((
                    format!("{at}.{}", if s.bits.is_some() { "range_g" } else { "bits" }),
                    "a quantiser needs both bits and range_g (e.g. bits: 16, range_g: 16)".into(),
                ));
            }
            s.spec(1.0).validate(dt).map_err(|e| {
                let f = match e.symbol {
                    "sensor.sample_rate_hz" => "sample_rate_hz",
                    "sensor.bias" => "bias_mg",
                    "sensor.quantiser.bits" => "bits",
                    "sensor.quantiser.range" => "range_g",
                    s if s.starts_with("sensor.dropout") => "dropout",
                    _ => "name",
                };
                (format!("{at}.{f}"), e.to_string())
            })?;
        }
        for (i, &v) in self.speeds_kmh.iter().enumerate() {
            if !(v.is_finite() && v > 0.0) {
                return Err((
                    format!("estimation.speeds_kmh[{i}]"),
                    format!("{v} km/h: give a positive speed"),
                ));
            }
        }
        if let Some(c) = self.check {
            if !(c.duration_s.is_finite() && c.duration_s >= 20.0 && c.duration_s <= 3600.0) {
                return Err((
                    "estimation.check.duration_s".into(),
                    format!(
                        "{} s: a stationary run of 20 .. 3600 s holds the 10 s window many times",
                        c.duration_s
                    ),
                ));
            }
            if c.seeds == 0 || c.seeds > 100 {
                return Err((
                    "estimation.check.seeds".into(),
                    format!("{} seeds: give 1 .. 100", c.seeds),
                ));
            }
        }
        Ok(())
    }
}
