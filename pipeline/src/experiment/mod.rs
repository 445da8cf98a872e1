//! Experiment files: the YAML schema, loading with located errors, and
//! validation into domain values.
//!
//! An experiment is one YAML document (`experiments/*.yaml`). Every section
//! has defaults (the thesis' settings), unknown fields are rejected with the
//! nearest valid name suggested, and every number is validated by the domain
//! constructors in `stages`, so an error names the file, the field, the
//! value and the allowed range. The `sweep:` section lists the values to
//! expand as a cartesian product (sprung mass × course × road seed); see
//! [`crate::dag`] for the expansion.

use serde::{Deserialize, Serialize};
use stages::controller::LookupSettings;
use stages::ga::Nsga2Config;
use stages::road::{Band, Segment};
use stages::select::Rule;
use stages::thresholds::Placement;
use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

pub mod controllers;
pub mod corner;
pub mod estimation;
pub mod events;
pub mod robust;
pub mod variants;
pub use controllers::{ControllerEntry, ControllersSpec, LawKind};
#[cfg(test)]
mod field_walk;
pub mod pneumatic;
pub mod preview;
pub mod vehicle_model;
pub mod warnings;
use stages::laws::LawSpec;
pub use variants::{SweepMode, Variant};
pub use vehicle_model::VehicleModelSpec;
pub use warnings::{Acknowledgement, Scope, Warning};

/// A located problem with an experiment file.
#[derive(Debug, Clone, PartialEq)]
pub struct ExperimentError {
    /// The file.
    pub file: PathBuf,
    /// 1-based line and column, where known.
    pub location: Option<(usize, usize)>,
    /// The dotted field path, where known (e.g. `sweep.mass_kg[1]`).
    pub field: Option<String>,
    /// What is wrong and how to fix it.
    pub message: String,
}

impl fmt::Display for ExperimentError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some((l, c)) = self.location {
            write!(f, ":{l}:{c}")?;
        }
        write!(f, ": ")?;
        if let Some(field) = &self.field {
            write!(f, "field `{field}`: ")?;
        }
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for ExperimentError {}

impl ExperimentError {
    /// An error of `field` (a dotted path), located in `text` by that path.
    pub fn at(path: &Path, text: &str, field: String, message: String) -> Self {
        Self {
            file: path.to_path_buf(),
            // A field the file leaves at its default, in a section it does
            // not write either, is added at the top level: line 1.
            location: Some(
                crate::yamlpath::Index::for_path(text, &field)
                    .locate(&field)
                    .unwrap_or((1, 1)),
            ),
            field: Some(field),
            message,
        }
    }
}

/// Most nodes one experiment may expand to. Past it, `plan` and `run`
/// refuse the experiment at load time (a sweep of 10⁸ seeds would
/// otherwise take minutes to plan and gigabytes to hold).
pub const NODE_LIMIT: usize = 200_000;

/// Most samples one course may have at the simulation step (2²⁴ ≈ 16.8
/// million: 4.7 h at 1 kHz). A run holds a few arrays of this length per
/// worker; past it the experiment is refused at load time.
pub const MAX_COURSE_SAMPLES: f64 = 16_777_216.0;

/// The whole experiment file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Experiment {
    /// Name: the folder under `data/experiments/`. Letters, digits, `-`, `_`.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Fixed vehicle parameters and the passive baseline.
    #[serde(default)]
    pub vehicle: VehicleSpec,
    /// The `(ks, cs)` design box.
    #[serde(default)]
    pub design_space: DesignSpaceSpec,
    /// How the objectives are evaluated.
    #[serde(default)]
    pub objectives: ObjectivesSpec,
    /// Time-domain settings.
    #[serde(default)]
    pub simulation: SimulationSpec,
    /// Named road courses.
    #[serde(default = "default_courses")]
    pub courses: BTreeMap<String, Vec<SegmentSpec>>,
    /// The genetic algorithm.
    #[serde(default)]
    pub ga: GaSpec,
    /// The dense reference grid.
    #[serde(default)]
    pub grid: GridSpec,
    /// Trade-off selection rules (Table 3-2 by default).
    #[serde(default)]
    pub selection: SelectionSpec,
    /// Controller thresholds.
    #[serde(default)]
    pub thresholds: ThresholdSpec,
    /// The lookup-table controller.
    #[serde(default)]
    pub controller: ControllerSpec,
    /// What to write besides the Parquet tables.
    #[serde(default)]
    pub outputs: OutputSpec,
    /// The most work the experiment may ask for (raise it for a study
    /// meant to be larger).
    #[serde(default)]
    pub limits: LimitsSpec,
    /// Values to expand as a cartesian product.
    #[serde(default)]
    pub sweep: SweepSpec,
    /// Control laws compared on the sweep's roads (none by default).
    #[serde(default, skip_serializing_if = "controllers_empty")]
    pub controllers: ControllersSpec,
    /// The half or full car, its design searches and their scoring (none
    /// by default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vehicle_model: Option<VehicleModelSpec>,
    /// The dual-chamber pneumatic spring and its studies (none by default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pneumatic: Option<pneumatic::PneumaticSpec>,
    /// Road estimators under sensor faults, speeds and loads (none by
    /// default; `experiment::estimation`).
    #[serde(default, skip_serializing_if = "estimation_empty")]
    pub estimation: estimation::EstimationSpec,
    /// Robust designs under stochastic car parameters (none by default;
    /// `experiment::robust`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robust: Option<robust::RobustDesignSpec>,
    /// Stages whose results are wanted; the DAG keeps only them, what they
    /// read, and the presentation nodes of what is kept (empty: every
    /// stage).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub targets: Vec<String>,
    /// Plausibility warnings the file expects, each with its reason
    /// ([`warnings`]): `--strict` accepts them and the reports print them
    /// with the reason.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub acknowledge: Vec<Acknowledgement>,
    /// The variants of `sweep.fields`, expanded at load (empty without a
    /// field sweep); see [`variants`].
    #[serde(skip)]
    pub variants: Vec<Variant>,
}

fn controllers_empty(c: &ControllersSpec) -> bool {
    *c == ControllersSpec::default()
}

fn estimation_empty(c: &estimation::EstimationSpec) -> bool {
    *c == estimation::EstimationSpec::default()
}

/// Vehicle parameters \[SI\].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VehicleSpec {
    /// Unsprung mass \[kg\].
    pub unsprung_mass_kg: f64,
    /// Tire stiffness \[N/m\].
    pub tire_stiffness_n_per_m: f64,
    /// Passive baseline stiffness \[N/m\].
    pub passive_ks_n_per_m: f64,
    /// Passive baseline damping \[N·s/m\].
    pub passive_cs_ns_per_m: f64,
}

impl Default for VehicleSpec {
    fn default() -> Self {
        Self {
            unsprung_mass_kg: 45.45,
            tire_stiffness_n_per_m: 170e3,
            passive_ks_n_per_m: 26400.0,
            passive_cs_ns_per_m: 3000.0,
        }
    }
}

/// The design box.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DesignSpaceSpec {
    /// `[min, max]` stiffness \[N/m\].
    pub ks_n_per_m: [f64; 2],
    /// `[min, max]` damping \[N·s/m\].
    pub cs_ns_per_m: [f64; 2],
}

impl Default for DesignSpaceSpec {
    fn default() -> Self {
        Self {
            ks_n_per_m: [17600.0, 35200.0],
            cs_ns_per_m: [1500.0, 4500.0],
        }
    }
}

/// Objective evaluation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ObjectivesSpec {
    /// `[lo, hi]` band \[Hz\].
    pub band_hz: [f64; 2],
    /// Roughness of the road the GA optimises on \[m³\] (normalised
    /// objectives make the class immaterial; the D rule's suspension cap is
    /// evaluated on road D regardless).
    pub road_s0: f64,
    /// Speed \[km/h\].
    pub speed_kmh: f64,
    /// Quadrature nodes per evaluation.
    pub nodes: usize,
}

impl Default for ObjectivesSpec {
    fn default() -> Self {
        Self {
            band_hz: [0.05, 30.0],
            road_s0: 256e-6,
            speed_kmh: 100.0,
            nodes: 4000,
        }
    }
}

/// Time-domain settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationSpec {
    /// Step \[s\].
    pub dt_s: f64,
}

impl Default for SimulationSpec {
    fn default() -> Self {
        Self { dt_s: 1e-3 }
    }
}

/// One course segment: in the thesis' convention (`s0`, two slopes, the
/// temporal band `objectives.band_hz`) or in ISO 8608's (`gd_n0` at
/// `n0 = 0.1` cycle/m, waviness `w`, a spatial band in cycles/m); see
/// `stages::iso8608` for both and their conversion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentSpec {
    /// Roughness `S0 = S(1/2π cycle/m)` \[m³\] (thesis convention); NaN
    /// for an ISO 8608 segment ([`SegmentSpec::class_s0`] gives its
    /// equivalent).
    #[serde(default = "nan", skip_serializing_if = "is_nan")]
    pub s0: f64,
    /// ISO 8608 `Gd(n0)` \[m³\] at `n0 = 0.1` cycle/m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gd_n0: Option<f64>,
    /// ISO 8608 waviness `w` (2 by default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub waviness: Option<f64>,
    /// ISO 8608 spatial band \[cycles/m\] (0.011–2.83 by default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub band_cycles_per_m: Option<[f64; 2]>,
    /// Speed \[km/h\].
    pub speed_kmh: f64,
    /// Duration \[s\] (100 by default, reading notes §2).
    #[serde(default = "default_duration")]
    pub duration_s: f64,
    // Event segments (`events`): every field below is absent on a random
    // segment and skipped when absent, so random courses serialise as
    // before.
    /// Event kind: bump, pothole, step, ramp, chirp or measured.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub event: Option<events::EventKind>,
    /// Bump or step height \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height_m: Option<f64>,
    /// Pothole depth \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth_m: Option<f64>,
    /// Bump, pothole or ramp length \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_m: Option<f64>,
    /// Pothole edge: sharp, ramp or rounded (default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub edge: Option<events::EdgeKind>,
    /// Pothole edge length \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub edge_length_m: Option<f64>,
    /// Step ramp length \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ramp_m: Option<f64>,
    /// Ramp grade (rise over run).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grade: Option<f64>,
    /// Chirp amplitude \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude_m: Option<f64>,
    /// Chirp start frequency \[Hz\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub f_start_hz: Option<f64>,
    /// Chirp end frequency \[Hz\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub f_end_hz: Option<f64>,
    /// Chirp sweep duration \[s\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep_s: Option<f64>,
    /// Chirp sweep law: linear or exponential (default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<events::SweepKind>,
    /// Chirp taper at each end \[s\] (0 by default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub taper_s: Option<f64>,
    /// Measured profile file, relative to the experiment file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// Measured profile track: left (default) or right.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub track: Option<events::TrackKind>,
    /// Flat lead-in before the event \[s\] (0.5 by default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lead_in_s: Option<f64>,
    /// The measured profile, read at load time (never serialised).
    #[serde(skip)]
    pub profile: Option<events::LoadedProfile>,
}

fn default_duration() -> f64 {
    100.0
}

fn nan() -> f64 {
    f64::NAN
}

fn is_nan(x: &f64) -> bool {
    x.is_nan()
}

impl SegmentSpec {
    /// The ISO 8608 spectrum of an ISO-form segment: `(Gd(n0), w, [n_lo,
    /// n_hi])`; `None` for a thesis-form one.
    pub fn iso(&self) -> Option<(f64, f64, [f64; 2])> {
        let (lo, hi) = stages::iso8608::ISO_BAND;
        self.gd_n0.map(|g| {
            (
                g,
                self.waviness.unwrap_or(2.0),
                self.band_cycles_per_m.unwrap_or([lo, hi]),
            )
        })
    }

    /// The thesis-convention roughness of the segment: `s0`, or for an
    /// ISO 8608 segment the `S0` whose spectrum matches `Gd` at `1/2π`
    /// cycle/m (`stages::iso8608::s0_from_gd_n0`), which places it in a
    /// road class.
    pub fn class_s0(&self) -> f64 {
        match self.iso() {
            Some((g, w, _)) => stages::iso8608::s0_from_gd_n0(g, w),
            None => self.s0,
        }
    }

    /// Checks that exactly one convention is given; an error names what
    /// is wrong or missing.
    fn resolve(&mut self) -> Result<(), String> {
        match (self.iso(), self.s0.is_nan()) {
            (None, true) => Err("give the roughness: s0 (thesis convention, m³) or gd_n0 (ISO 8608, m³ at 0.1 cycle/m)".into()),
            (Some(_), false) => Err("give s0 (thesis convention) or gd_n0 (ISO 8608), not both".into()),
            (None, false) => {
                if self.waviness.is_some() || self.band_cycles_per_m.is_some() {
                    Err("waviness and band_cycles_per_m belong to an ISO 8608 segment: give gd_n0 instead of s0".into())
                } else {
                    Ok(())
                }
            }
            (Some((g, w, b)), true) => {
                stages::iso8608::IsoSpectrum::new(g, w, b[0], b[1]).map_err(|e| e.to_string())?;
                Ok(())
            }
        }
    }
}

/// The thesis' three courses (Tables 4-1..4-3).
pub fn default_courses() -> BTreeMap<String, Vec<SegmentSpec>> {
    let seg = |s0: f64, v: f64| events::random_segment(s0, v, 100.0);
    BTreeMap::from([
        (
            "course1".to_string(),
            vec![seg(4e-6, 100.0), seg(256e-6, 100.0)],
        ),
        (
            "course2".to_string(),
            vec![seg(45e-6, 100.0), seg(45e-6, 60.0)],
        ),
        (
            "course3".to_string(),
            vec![seg(140e-6, 100.0), seg(120e-6, 100.0)],
        ),
    ])
}

/// GA settings (pymoo's defaults).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GaSpec {
    /// Population size.
    pub population: usize,
    /// Generations.
    pub generations: usize,
    /// SBX distribution index.
    pub sbx_eta: f64,
    /// Crossover probability per pair.
    pub crossover_prob: f64,
    /// Polynomial-mutation distribution index.
    pub mutation_eta: f64,
    /// Seed.
    pub seed: u64,
    /// Monte Carlo samples for the hypervolume estimate.
    pub hv_samples: usize,
}

impl Default for GaSpec {
    fn default() -> Self {
        let d = Nsga2Config::default();
        Self {
            population: d.population,
            generations: d.generations,
            sbx_eta: d.sbx_eta,
            crossover_prob: d.crossover_prob,
            mutation_eta: d.mutation_eta,
            seed: 1,
            hv_samples: 50_000,
        }
    }
}

/// Dense grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GridSpec {
    /// Points per axis.
    pub n: usize,
}

impl Default for GridSpec {
    fn default() -> Self {
        Self { n: 200 }
    }
}

/// Selection rules.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SelectionSpec {
    /// One rule per class, D, C, B, A in that order.
    pub rules: Vec<Rule>,
    /// Road class whose mean roughness the D rule's suspension cap uses.
    pub cap_road_s0: f64,
    /// Pinned designs `[ks N/m, cs N·s/m]` for the controller states D, C,
    /// B, A (in that order), used in place of the mass-invariant picks of
    /// Table 3-6; the per-mass picks are still made and reported.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub designs: Option<[[f64; 2]; 4]>,
}

impl Default for SelectionSpec {
    fn default() -> Self {
        Self {
            rules: Rule::thesis(),
            cap_road_s0: 256e-6,
            designs: None,
        }
    }
}

/// Where thresholds come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ThresholdSource {
    /// Derived from the model (default).
    Model,
    /// Appendix C's published values, for a faithful replay.
    Published,
    /// The values written in `thresholds.values`: pinned, so a study can
    /// vary the design space without moving the thresholds.
    Given,
}

/// Threshold settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ThresholdSpec {
    /// `model` or `published`.
    pub source: ThresholdSource,
    /// Boundary placement for `model`: `class_bound` or `class_mean`.
    pub placement: Placement,
    /// Sprung mass the thresholds are derived at \[kg\].
    pub mass_kg: f64,
    /// Reference speed \[km/h\].
    pub speed_kmh: f64,
    /// The thresholds for `source: given` \[m/s²\]: per controller state
    /// 1 (D) .. 4 (A), the unsprung RMS at the boundaries `[C↔D, B↔C,
    /// A↔B]` (Table 3-8's layout).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub values: Option<[[f64; 3]; 4]>,
}

impl Default for ThresholdSpec {
    fn default() -> Self {
        Self {
            source: ThresholdSource::Model,
            placement: Placement::ClassBound,
            mass_kg: 504.5,
            speed_kmh: 100.0,
            values: None,
        }
    }
}

/// Controller settings (Appendix C). Timing is given in seconds and
/// fractions (`window_s`, `count_fraction`, `deadband_s`); the sample
/// counts at the controller rate (`window`, `count_rule`, `deadband`) are
/// derived from them and shown beside them. An experiment may give the
/// counts instead (or both, if they agree); `count_fraction` then keeps
/// the count rule at its share of a changed window.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerSpec {
    /// Rate of the unsprung acceleration samples \[Hz\].
    pub sample_rate_hz: f64,
    /// Moving window \[s\] (10.02).
    pub window_s: Option<f64>,
    /// Share of the window above a threshold that says "rougher" (335/1002).
    pub count_fraction: Option<f64>,
    /// Time per decision \[s\] (5).
    pub deadband_s: Option<f64>,
    /// Window in samples (derived).
    pub window: Option<usize>,
    /// Count rule in samples (derived).
    pub count_rule: Option<usize>,
    /// Samples per decision (derived).
    pub deadband: Option<usize>,
    /// Initial state, 1..=4 (3).
    pub initial_state: usize,
    /// Relative hysteresis on the thresholds, in [0, 1) (0: the thesis).
    pub hysteresis: f64,
    /// Optional first-order lag of the stiffness change \[s\].
    pub stiffness_lag_s: Option<f64>,
}

impl Default for ControllerSpec {
    fn default() -> Self {
        let d = LookupSettings::default();
        Self {
            sample_rate_hz: d.sample_rate_hz,
            window_s: None,
            count_fraction: None,
            deadband_s: None,
            window: None,
            count_rule: None,
            deadband: None,
            initial_state: d.initial_state,
            hysteresis: d.hysteresis,
            stiffness_lag_s: None,
        }
    }
}

impl ControllerSpec {
    /// Fills the seconds and the sample counts from each other (module
    /// doc); an error names the field that disagrees.
    pub fn resolve(&mut self) -> Result<(), (String, String)> {
        let rate = self.sample_rate_hz;
        stages::error::positive("controller sample rate", "sample_rate_hz", rate, "Hz")
            .map_err(|e| ("controller.sample_rate_hz".to_string(), e.to_string()))?;
        let d = LookupSettings::default();
        let samples = |name: &str,
                       secs: Option<f64>,
                       count: Option<usize>,
                       default: usize|
         -> Result<usize, (String, String)> {
            match (secs, count) {
                (None, None) => Ok(default),
                (None, Some(c)) => Ok(c),
                (Some(t), c) => {
                    if !(t.is_finite() && t > 0.0) {
                        return Err((
                            format!("controller.{name}_s"),
                            format!("{name}_s = {t} s: give a positive time in seconds"),
                        ));
                    }
                    let derived = (t * rate).round() as usize;
                    match c {
                        Some(c) if c != derived => Err((
                            format!("controller.{name}"),
                            format!(
                                "{name} = {c} samples disagrees with {name}_s = {t} s at {rate} Hz ({derived} samples): give one of them"
                            ),
                        )),
                        _ => Ok(derived),
                    }
                }
            }
        };
        let window = samples("window", self.window_s, self.window, d.window)?;
        let deadband = samples("deadband", self.deadband_s, self.deadband, d.deadband)?;
        let default_fraction = d.count_rule as f64 / d.window as f64;
        let count_rule = match (self.count_fraction, self.count_rule) {
            (Some(f), c) => {
                if !(f > 0.0 && f <= 1.0) {
                    return Err((
                        "controller.count_fraction".into(),
                        format!("count_fraction = {f}: give a share of the window in (0, 1]"),
                    ));
                }
                let derived = (f * window as f64).round() as usize;
                match c {
                    Some(c) if (c as f64 - f * window as f64).abs() > 0.5 => {
                        return Err((
                            "controller.count_rule".into(),
                            format!(
                                "count_rule = {c} samples disagrees with count_fraction = {f} of a {window}-sample window ({derived} samples): give one of them"
                            ),
                        ));
                    }
                    Some(c) => c,
                    None => derived,
                }
            }
            (None, Some(c)) => c,
            (None, None) => (default_fraction * window as f64).round() as usize,
        };
        self.window = Some(window);
        self.deadband = Some(deadband);
        self.count_rule = Some(count_rule);
        self.window_s = Some(window as f64 / rate);
        self.deadband_s = Some(deadband as f64 / rate);
        self.count_fraction = Some(count_rule as f64 / window.max(1) as f64);
        Ok(())
    }

    /// The controller's settings in samples (after [`ControllerSpec::resolve`]).
    pub fn lookup(&self) -> LookupSettings {
        let d = LookupSettings::default();
        LookupSettings {
            sample_rate_hz: self.sample_rate_hz,
            window: self.window.unwrap_or(d.window),
            count_rule: self.count_rule.unwrap_or(d.count_rule),
            deadband: self.deadband.unwrap_or(d.deadband),
            initial_state: self.initial_state,
            hysteresis: self.hysteresis,
        }
    }
}

/// Outputs besides Parquet.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSpec {
    /// Road seeds whose runs are recorded as `.rrd` time histories.
    pub rrd_seeds: Vec<u64>,
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self { rrd_seeds: vec![0] }
    }
}

/// The most work one experiment may ask for, counted from its DAG before
/// anything runs ([`crate::dag::Work`]): a study past either is refused at
/// load, naming the total and the field that raises it. The defaults are
/// far above every shipped experiment (the largest, `road_estimation`,
/// simulates 167 h; `range_study` evaluates 4.5e5 designs) and above a
/// 50,000-run study of 200 s courses (2,800 h).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LimitsSpec {
    /// Time-domain seconds simulated, summed over every run \[s\].
    pub simulated_s: f64,
    /// Objective evaluations (GA individuals × generations, grid points,
    /// robust samples).
    pub evaluations: f64,
}

impl Default for LimitsSpec {
    fn default() -> Self {
        Self {
            simulated_s: 3.6e7,
            evaluations: 1.0e8,
        }
    }
}

/// Seeds as a list or as a range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Seeds {
    /// Explicit seeds.
    List(Vec<u64>),
    /// `count` seeds from `start`.
    Range {
        /// Number of seeds.
        count: u64,
        /// First seed.
        #[serde(default)]
        start: u64,
    },
}

impl Seeds {
    /// How many seeds, without listing them.
    pub fn count(&self) -> u64 {
        match self {
            Seeds::List(v) => v.len() as u64,
            Seeds::Range { count, .. } => *count,
        }
    }

    /// Whether `seed` is one of them, without listing them.
    pub fn contains(&self, seed: u64) -> bool {
        match self {
            Seeds::List(v) => v.contains(&seed),
            Seeds::Range { count, start } => seed >= *start && seed - start < *count,
        }
    }

    /// The seeds in order.
    pub fn values(&self) -> Vec<u64> {
        match self {
            Seeds::List(v) => v.clone(),
            Seeds::Range { count, start } => (*start..start + count).collect(),
        }
    }
}

/// Refuses the second of two equal entries of the list at `path` (an
/// expanded list with a repeat would make one node twice), naming both
/// positions. One pass with a map of the entries seen, so a long list costs
/// linear time; `key` gives an entry's identity (an `f64` by its bits).
fn repeated<T: std::fmt::Debug, K: std::hash::Hash + Eq>(
    path: &str,
    items: &[T],
    key: impl Fn(&T) -> K,
) -> Result<(), (String, String)> {
    let mut seen = std::collections::HashMap::with_capacity(items.len());
    for (j, b) in items.iter().enumerate() {
        if let Some(i) = seen.insert(key(b), j) {
            return Err((
                format!("{path}[{j}]"),
                format!(
                    "{b:?} repeats {path}[{i}]: each entry must be distinct (the same node would be made twice); remove one"
                ),
            ));
        }
    }
    Ok(())
}

/// The cartesian sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SweepSpec {
    /// Sprung masses \[kg\].
    pub mass_kg: Vec<f64>,
    /// Course names (keys of `courses`).
    pub course: Vec<String>,
    /// Road seeds.
    pub seed: Seeds,
    /// Any other field to vary: dotted path → values, one variant per
    /// combination ([`variants`]).
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub fields: BTreeMap<String, Vec<serde_json::Value>>,
    /// How the lists of `fields` combine.
    #[serde(skip_serializing_if = "is_cartesian")]
    pub mode: SweepMode,
    /// Folder names of the variants, in expansion order (default: derived
    /// from the values).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub names: Vec<String>,
}

fn is_cartesian(m: &SweepMode) -> bool {
    *m == SweepMode::Cartesian
}

impl Default for SweepSpec {
    fn default() -> Self {
        Self {
            mass_kg: vec![454.5, 504.5, 554.5],
            course: vec!["course1".into(), "course2".into(), "course3".into()],
            seed: Seeds::Range {
                count: 20,
                start: 0,
            },
            fields: BTreeMap::new(),
            mode: SweepMode::Cartesian,
            names: vec![],
        }
    }
}

/// The experiment compiled into the repository, run when none is named.
pub const EMBEDDED_DEFAULT: &str = include_str!("../../../experiments/quick.yaml");

impl Experiment {
    /// Reads and validates an experiment file.
    pub fn load(path: &Path) -> Result<Experiment, ExperimentError> {
        let text = std::fs::read_to_string(path).map_err(|e| ExperimentError {
            file: path.to_path_buf(),
            location: None,
            field: None,
            message: format!("cannot read the experiment file: {e}; check the path (shipped experiments are in experiments/)"),
        })?;
        Self::parse(&text, path)
    }

    /// Parses and validates experiment text; `path` names it in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Experiment, ExperimentError> {
        // No field takes NaN or an infinity (none means null); refused
        // where it is written, before serde turns one into a number that
        // would pass a range check (NaN compares false) or a JSON null.
        // (Only a text that can write one is walked: a second parse of a
        // large file costs as much as the first.)
        let lower = text.to_ascii_lowercase();
        if (lower.contains("nan") || lower.contains("inf"))
            && let Ok(doc) = serde_yaml_ng::from_str::<serde_yaml_ng::Value>(text)
            && let Some((field, x)) = non_finite_at(&doc, String::new())
        {
            return Err(ExperimentError::at(
                path,
                text,
                field,
                format!(
                    "{x} is not a finite number: give a number, or null where the field may be absent"
                ),
            ));
        }
        let mut exp: Experiment = serde_yaml_ng::from_str(text).map_err(|e| {
            let location = e.location().map(|l| (l.line(), l.column()));
            ExperimentError {
                file: path.to_path_buf(),
                location,
                field: None,
                message: explain_yaml_error(&e.to_string()),
            }
        })?;
        exp.load_profiles(path)
            .and_then(|()| exp.read_corner_files(path))
            .and_then(|()| exp.resolve_segments())
            .and_then(|()| exp.controller.resolve())
            .and_then(|()| exp.validate())
            .and_then(|()| exp.check_ranges())
            .map_err(|(field, message)| ExperimentError::at(path, text, field, message))?;
        exp.variants = variants::expand(&exp, text, path)?;
        Ok(exp)
    }

    /// Reads the measured profiles of event segments, relative to the
    /// folder of the experiment file `path`.
    fn load_profiles(&mut self, path: &Path) -> Result<(), (String, String)> {
        let base = path.parent().unwrap_or(Path::new(""));
        for (name, segs) in self.courses.iter_mut() {
            for (i, s) in segs.iter_mut().enumerate() {
                s.profile = events::load_profile(s, base)
                    .map_err(|m| (format!("courses.{name}[{i}].file"), m))?;
            }
        }
        Ok(())
    }

    /// Reads the damper-map CSVs of `controllers.corner`, relative to the
    /// folder of the experiment file `path`.
    fn read_corner_files(&mut self, path: &Path) -> Result<(), (String, String)> {
        let base = path.parent().unwrap_or(Path::new(""));
        match &mut self.controllers.corner {
            Some(c) => c.read_files(base),
            None => Ok(()),
        }
    }

    /// Resolves the course segments (ISO 8608 form to a class roughness;
    /// event segments checked for their fields).
    fn resolve_segments(&mut self) -> Result<(), (String, String)> {
        for (name, segs) in self.courses.iter_mut() {
            for (i, s) in segs.iter_mut().enumerate() {
                events::check_fields(s)
                    .map_err(|(f, m)| (format!("courses.{name}[{i}].{f}"), m))?;
                if s.event.is_some() {
                    continue;
                }
                s.resolve().map_err(|m| {
                    let f = if s.gd_n0.is_some() { "gd_n0" } else { "s0" };
                    (format!("courses.{name}[{i}].{f}"), m)
                })?;
            }
        }
        Ok(())
    }

    /// The controller entries resolved to laws, in file order, with their
    /// names (after validation every entry resolves).
    pub fn controller_laws(&self) -> Result<Vec<(String, LawSpec)>, (String, String)> {
        let c = &self.controllers;
        let ks = c.ks_n_per_m.unwrap_or(self.vehicle.passive_ks_n_per_m);
        let damper = c.damper_ns_per_m.unwrap_or(self.design_space.cs_ns_per_m);
        c.laws
            .iter()
            .enumerate()
            .map(|(i, e)| {
                e.resolve(&format!("controllers.laws[{i}]"), ks, damper)
                    .map(|l| (e.name.clone(), l))
            })
            .collect()
    }

    /// The sprung masses the controllers run at.
    pub fn controller_masses(&self) -> Vec<f64> {
        self.controllers
            .mass_kg
            .clone()
            .unwrap_or_else(|| self.sweep.mass_kg.clone())
    }

    /// The name of the controllers' baseline entry.
    pub fn controller_baseline(&self) -> Option<String> {
        let c = &self.controllers;
        c.baseline.clone().or_else(|| {
            c.laws
                .iter()
                .find(|e| e.law == LawKind::Passive)
                .map(|e| e.name.clone())
        })
    }

    /// Checks the `controllers` section: names, baseline, every law's
    /// parameters, the hardware and the metric settings.
    fn validate_controllers(&self) -> Result<(), (String, String)> {
        let c = &self.controllers;
        if c.laws.is_empty() {
            return Ok(());
        }
        let err = |f: String, e: stages::ModelError| (f, e.to_string());
        c.metrics
            .validate()
            .map_err(|e| err(format!("controllers.metrics.{}", e.symbol), e))?;
        let hw = c
            .hardware
            .hardware()
            .map_err(|e| err("controllers.hardware".into(), e))?;
        hw.decimation(self.simulation.dt_s)
            .map_err(|e| err("controllers.hardware.control_rate_hz".into(), e))?;
        let laws = self.controller_laws()?;
        // Settling that leaves no sample of some course would write an
        // empty comparison table.
        let settle = c.metrics.settle_s;
        if !laws.is_empty() && settle > 0.0 {
            for name in &self.sweep.course {
                let Some(segs) = self.courses.get(name) else {
                    continue;
                };
                let total: f64 = segs.iter().map(|s| s.duration_s).sum();
                if settle >= total {
                    return Err((
                        "controllers.metrics.settle_s".into(),
                        format!(
                            "{settle} s: course {name:?} lasts {total} s, so no sample would be left to measure and controllers.parquet would have no rows; give a settling time shorter than every course the controllers run on"
                        ),
                    ));
                }
            }
        }
        if let Some(corner) = &c.corner {
            corner.validate(c.metrics.rattle_space_m)?;
            if corner.rear_stops.is_some() && self.vehicle_model.is_none() {
                return Err((
                    "controllers.corner.rear_stops".into(),
                    "the quarter car has one corner and no rear axle: give its stops as controllers.corner.stops, or run the laws on a half or full car (vehicle_model)".into(),
                ));
            }
            if let corner::Enveloping::MovingAverage { length_m } = corner.enveloping {
                if !(length_m.is_finite() && length_m > 0.0) {
                    return Err((
                        "controllers.corner.enveloping.length_m".into(),
                        format!(
                            "{length_m} m: the tyre's contact patch must be a length > 0 (0.25 m in the IRI procedure); for point contact give enveloping: {{contact: point}}"
                        ),
                    ));
                }
                for name in &self.sweep.course {
                    let Some(segs) = self.courses.get(name) else {
                        continue;
                    };
                    for (i, sg) in segs.iter().enumerate() {
                        let Some(kind) = &sg.event else { continue };
                        let kind = format!("{kind:?}").to_lowercase();
                        let along = sg.speed_kmh / 3.6 * sg.duration_s;
                        if stages::events::envelope::ENVELOPED.contains(&kind.as_str())
                            && length_m > along
                        {
                            return Err((
                                "controllers.corner.enveloping.length_m".into(),
                                format!(
                                    "{length_m} m: longer than the {kind} segment it envelops (courses.{name}[{i}]: {along:.2} m at {} km/h over {} s); give a patch of a tyre's contact length (about 0.1-0.3 m)",
                                    sg.speed_kmh, sg.duration_s
                                ),
                            ));
                        }
                    }
                }
            }
            if corner.mr.is_some() && self.vehicle_model.is_some() {
                return Err((
                    "controllers.corner.mr".into(),
                    "the MR damper runs on the quarter car only (its internal state is not yet carried per corner of the half and full car): remove vehicle_model to run it on the quarter car, or give the car a damper map (controllers.corner.damper)".into(),
                ));
            }
        }
        // On a car (`vehicle_model`) the laws run per corner, each built for
        // its corner's quarter car; what that path cannot carry is refused
        // here rather than run on something else.
        if let (Some(vm), Some((name, law))) = (&self.vehicle_model, laws.first()) {
            let model = vm.kind.name();
            if let Some((i, (name, law))) =
                laws.iter().enumerate().find(|(_, (_, l))| l.needs_lookup())
            {
                return Err((
                    format!("controllers.laws[{i}]"),
                    format!(
                        "law {} ({name:?}) on the {model}: a lookup-table law needs each axle's designs and thresholds, which the controllers section does not design for a car; run the lookup table on the half car through vehicle_model.lookup.modes, or remove the entry",
                        law.law_name()
                    ),
                ));
            }
            if self.controllers.mass_kg.is_some() {
                return Err((
                    "controllers.mass_kg".into(),
                    format!(
                        "the laws run on the {model} at its own mass (vehicle_model.sprung_mass_kg); remove controllers.mass_kg"
                    ),
                ));
            }
            if let Some(course) = self.sweep.course.iter().find(|c| {
                self.courses
                    .get(*c)
                    .is_some_and(|segs| segs.iter().any(|s| s.event.is_some()))
            }) {
                return Err((
                    "sweep.course".into(),
                    format!(
                        "course {course:?} has road events, which the laws of controllers.laws ({name:?}, law {}) do not run over on the {model} yet (its shock metrics and events report take one corner); sweep only courses without events, or run the events on the quarter car in an experiment without vehicle_model",
                        law.law_name()
                    ),
                ));
            }
        }
        if let (Some(_), Some((name, law))) = (&self.pneumatic, laws.first()) {
            return Err((
                "controllers.laws[0]".into(),
                format!(
                    "law {} ({name:?}): the controllers section does not drive the pneumatic spring yet (every law runs on it in stages::pneumatic::PneumaticPlant, but which dead-volume factor the laws get and the spring's reach of their designs are not checked at load), so they would run on the linear spring instead; run them in an experiment without the pneumatic section",
                    law.law_name()
                ),
            ));
        }
        if let Some(ms) = &self.controllers.mass_kg {
            repeated("controllers.mass_kg", ms, |m| m.to_bits())?;
        }
        for (i, m) in self.controller_masses().iter().enumerate() {
            if !self.sweep.mass_kg.contains(m) {
                return Err((
                    format!("controllers.mass_kg[{i}]"),
                    format!(
                        "{m} kg is not in sweep.mass_kg {:?}: the controllers run on the sweep's masses",
                        self.sweep.mass_kg
                    ),
                ));
            }
        }
        let v = &self.vehicle;
        let m = self.controller_masses().first().copied().unwrap_or(504.5);
        let car = stages::vehicle::Vehicle::new(m, v.unsprung_mass_kg, v.tire_stiffness_n_per_m)
            .map_err(|e| err("vehicle".into(), e))?;
        let mut seen = std::collections::BTreeSet::new();
        for (i, (name, law)) in laws.iter().enumerate() {
            let at = format!("controllers.laws[{i}]");
            if name.is_empty()
                || !name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
            {
                return Err((
                    format!("{at}.name"),
                    format!(
                        "{name:?} is not a valid controller name: use letters, digits, '-' and '_' only"
                    ),
                ));
            }
            if !seen.insert(name.clone()) {
                return Err((
                    format!("{at}.name"),
                    format!("controller {name:?} is listed twice: give each entry its own name"),
                ));
            }
            if name == controllers::THESIS_ENTRY {
                return Err((
                    format!("{at}.name"),
                    format!(
                        "{name:?} names the thesis pipeline's lookup table in controllers.parquet: give this entry another name"
                    ),
                ));
            }
            law.validate(&car, self.controller.lookup())
                .map_err(|x| (controllers::field_of_symbol(&at, x.symbol), x.to_string()))?;
            if law.needs_lookup() && self.controller.stiffness_lag_s.is_some() {
                return Err((
                    format!("{at}.law"),
                    format!(
                        "law {} runs without a stiffness lag; remove controller.stiffness_lag_s or compare the lagged table through the thesis tables",
                        law.law_name()
                    ),
                ));
            }
        }
        let base = self.controller_baseline().ok_or_else(|| {
            (
                "controllers.baseline".to_string(),
                "no passive entry to compare with: add one, e.g. {name: passive, law: passive, cs_ns_per_m: 1500}".to_string(),
            )
        })?;
        match c.laws.iter().find(|e| e.name == base) {
            Some(e) if e.law == LawKind::Passive => Ok(()),
            Some(_) => Err((
                "controllers.baseline".into(),
                format!("the baseline {base:?} is not a passive entry: name one of law passive"),
            )),
            None => Err((
                "controllers.baseline".into(),
                format!(
                    "unknown controller {base:?}: the entries are {}",
                    c.laws
                        .iter()
                        .map(|e| e.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )),
        }
    }

    /// Checks every value the schema cannot: ranges, references, emptiness.
    fn validate(&self) -> Result<(), (String, String)> {
        let err = |f: &str, e: stages::ModelError| (f.to_string(), e.to_string());
        if self.name.is_empty()
            || !self
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
        {
            return Err((
                "name".into(),
                format!(
                    "{:?} is not a valid experiment name: use letters, digits, '-' and '_' only",
                    self.name
                ),
            ));
        }
        let v = &self.vehicle;
        stages::vehicle::Vehicle::new(1.0, v.unsprung_mass_kg, v.tire_stiffness_n_per_m)
            .map_err(|e| err(&format!("vehicle.{}", field_of(&e)), e))?;
        stages::vehicle::Suspension::new(v.passive_ks_n_per_m, v.passive_cs_ns_per_m)
            .map_err(|e| err("vehicle.passive", e))?;
        let d = &self.design_space;
        stages::objectives::DesignSpace::new(
            (d.ks_n_per_m[0], d.ks_n_per_m[1]),
            (d.cs_ns_per_m[0], d.cs_ns_per_m[1]),
        )
        .map_err(|e| err("design_space", e))?;
        let o = &self.objectives;
        Band::new(o.band_hz[0], o.band_hz[1]).map_err(|e| err("objectives.band_hz", e))?;
        stages::road::RoadInput::new(o.road_s0, o.speed_kmh / 3.6)
            .map_err(|e| err("objectives", e))?;
        if o.nodes < 100 {
            return Err((
                "objectives.nodes".into(),
                format!(
                    "{} is too few quadrature nodes: use at least 100 (default 4000)",
                    o.nodes
                ),
            ));
        }
        stages::error::within(
            "time step",
            "dt_s",
            self.simulation.dt_s,
            "s",
            1e-5,
            stages::sim::MAX_DT,
        )
        .map_err(|e| err("simulation.dt_s", e))?;
        for (name, segs) in &self.courses {
            if segs.is_empty() {
                return Err((
                    format!("courses.{name}"),
                    "a course needs at least one segment".into(),
                ));
            }
            for (i, s) in segs.iter().enumerate() {
                if s.event.is_some() {
                    events::check(s, self.simulation.dt_s)
                        .map_err(|(f, m)| (format!("courses.{name}[{i}].{f}"), m))?;
                    continue;
                }
                Segment::new(s.class_s0(), s.speed_kmh, s.duration_s)
                    .map_err(|e| err(&format!("courses.{name}[{i}].{}", field_of(&e)), e))?;
            }
        }
        for name in &self.sweep.course {
            if let Some(segs) = self.courses.get(name) {
                let samples: f64 = segs
                    .iter()
                    .map(|s| s.duration_s / self.simulation.dt_s)
                    .sum();
                if samples > MAX_COURSE_SAMPLES {
                    let total: f64 = segs.iter().map(|s| s.duration_s).sum();
                    return Err((
                        format!("courses.{name}"),
                        format!(
                            "the course lasts {total} s, {samples:.3e} samples at dt_s = {} s: the limit is {MAX_COURSE_SAMPLES:.0} samples per course; shorten it or split it into courses",
                            self.simulation.dt_s
                        ),
                    ));
                }
            }
        }
        let g = &self.ga;
        self.nsga2_config()
            .validate()
            .map_err(|e| ("ga".to_string(), e.to_string()))?;
        if g.hv_samples < 1000 {
            return Err((
                "ga.hv_samples".into(),
                format!("{} samples are too few: use at least 1000", g.hv_samples),
            ));
        }
        if self.grid.n < 3 {
            return Err((
                "grid.n".into(),
                format!(
                    "{} points per axis are too few: use at least 3",
                    self.grid.n
                ),
            ));
        }
        if self.selection.rules.len() != 4 {
            return Err((
                "selection.rules".into(),
                format!(
                    "{} rules given: exactly four are needed, for classes D, C, B and A in that order",
                    self.selection.rules.len()
                ),
            ));
        }
        if let Some(d) = &self.selection.designs {
            for (i, [ks, cs]) in d.iter().enumerate() {
                stages::vehicle::Suspension::new(*ks, *cs).map_err(|e| {
                    (
                        format!("selection.designs[{i}]"),
                        format!("{e} (each design is [ks in N/m, cs in N·s/m], for D, C, B, A in that order)"),
                    )
                })?;
            }
        }
        let t = &self.thresholds;
        stages::vehicle::Vehicle::new(t.mass_kg, v.unsprung_mass_kg, v.tire_stiffness_n_per_m)
            .map_err(|e| err("thresholds.mass_kg", e))?;
        stages::error::positive("threshold speed", "speed_kmh", t.speed_kmh, "km/h")
            .map_err(|e| err("thresholds.speed_kmh", e))?;
        match (t.source, &t.values) {
            (ThresholdSource::Given, None) => {
                return Err((
                    "thresholds.source".into(),
                    "`given` needs thresholds.values: four rows (states 1 (D) .. 4 (A)) of three boundaries [C↔D, B↔C, A↔B] in m/s², e.g. the thresholds.parquet `used` column of an earlier run".into(),
                ));
            }
            (ThresholdSource::Model | ThresholdSource::Published, Some(_)) => {
                return Err((
                    "thresholds.values".into(),
                    "values are used only with `source: given`: set it, or remove the values"
                        .into(),
                ));
            }
            (_, Some(rows)) => {
                for (i, r) in rows.iter().enumerate() {
                    for (j, &x) in r.iter().enumerate() {
                        if !(x.is_finite() && x > 0.0) {
                            return Err((
                                format!("thresholds.values[{i}][{j}]"),
                                format!(
                                    "{x} m/s²: a threshold is a positive unsprung RMS acceleration"
                                ),
                            ));
                        }
                    }
                    if !(r[0] > r[1] && r[1] > r[2]) {
                        return Err((
                            format!("thresholds.values[{i}]"),
                            format!(
                                "{r:?}: the boundaries [C↔D, B↔C, A↔B] must decrease (a rougher road shakes the wheel more)"
                            ),
                        ));
                    }
                }
            }
            _ => {}
        }
        if let Some(tau) = self.controller.stiffness_lag_s {
            stages::error::positive("stiffness lag", "stiffness_lag_s", tau, "s")
                .map_err(|e| err("controller.stiffness_lag_s", e))?;
        }
        let s = &self.sweep;
        repeated("sweep.mass_kg", &s.mass_kg, |m| m.to_bits())?;
        repeated("sweep.course", &s.course, String::clone)?;
        if let Seeds::List(seeds) = &s.seed {
            repeated("sweep.seed", seeds, |&x| x)?;
        }
        repeated("outputs.rrd_seeds", &self.outputs.rrd_seeds, |&x| x)?;
        repeated("acknowledge", &self.acknowledge, |a| a.field.clone())?;
        if let Some(i) = self
            .acknowledge
            .iter()
            .position(|a| a.field.trim().is_empty() || a.reason.trim().is_empty())
        {
            return Err((
                format!("acknowledge[{i}]"),
                "an acknowledgement names the warned field and says why the warning is intended: give both `field` and `reason`".into(),
            ));
        }
        // A recording seed the sweep never drives records nothing.
        if let Some(i) = self
            .outputs
            .rrd_seeds
            .iter()
            .position(|&r| !s.seed.contains(r))
        {
            return Err((
                format!("outputs.rrd_seeds[{i}]"),
                format!(
                    "seed {} is not a road seed of sweep.seed, so nothing would be recorded: give seeds the sweep runs (e.g. [0]) or [] for no recording",
                    self.outputs.rrd_seeds[i]
                ),
            ));
        }
        if s.mass_kg.is_empty() {
            return Err((
                "sweep.mass_kg".into(),
                "the sweep is empty: list at least one sprung mass, e.g. [504.5]".into(),
            ));
        }
        for (i, &m) in s.mass_kg.iter().enumerate() {
            stages::vehicle::Vehicle::new(m, v.unsprung_mass_kg, v.tire_stiffness_n_per_m)
                .map_err(|e| err(&format!("sweep.mass_kg[{i}]"), e))?;
        }
        if s.course.is_empty() {
            return Err((
                "sweep.course".into(),
                "the sweep is empty: list at least one course name".into(),
            ));
        }
        for (i, c) in s.course.iter().enumerate() {
            if !self.courses.contains_key(c) {
                let names: Vec<&str> = self.courses.keys().map(String::as_str).collect();
                return Err((
                    format!("sweep.course[{i}]"),
                    format!(
                        "unknown course {c:?}: the courses defined are {}",
                        names.join(", ")
                    ),
                ));
            }
        }
        let runs = (s.seed.count() as f64) * (s.mass_kg.len() as f64) * (s.course.len() as f64);
        if runs > NODE_LIMIT as f64 / 2.0 {
            return Err((
                "sweep.seed".into(),
                format!(
                    "{} seeds × {} masses × {} courses = {runs:.0} runs: the limit is {} nodes per experiment (about {} runs); split the sweep into several experiments",
                    s.seed.count(),
                    s.mass_kg.len(),
                    s.course.len(),
                    NODE_LIMIT,
                    NODE_LIMIT / 2
                ),
            ));
        }
        if s.seed.count() == 0 {
            return Err((
                "sweep.seed".into(),
                "the sweep is empty: give at least one seed, e.g. {count: 20}".into(),
            ));
        }
        self.validate_controllers()?;
        if let Some(p) = &self.pneumatic {
            p.validate(&s.mass_kg, v.passive_ks_n_per_m)?;
        }
        self.validate_vehicle_model()?;
        self.validate_estimation()
    }

    /// Checks the `vehicle_model` section, if any
    /// ([`VehicleModelSpec::validate`]).
    fn validate_vehicle_model(&self) -> Result<(), (String, String)> {
        let Some(vm) = &self.vehicle_model else {
            return Ok(());
        };
        let v = &self.vehicle;
        let passive = stages::vehicle::Suspension::new(v.passive_ks_n_per_m, v.passive_cs_ns_per_m)
            .map_err(|e| ("vehicle.passive_ks_n_per_m".to_string(), e.to_string()))?;
        vm.validate(passive)?;
        if vm.lookup.is_some() && self.controller.stiffness_lag_s.is_some() {
            return Err((
                "vehicle_model.lookup".to_string(),
                format!(
                    "the {} runs its lookup table without a stiffness lag (its plant holds the designs' stiffnesses only), while controller.stiffness_lag_s lags the quarter car's: remove controller.stiffness_lag_s, or run the lagged table in an experiment of its own without vehicle_model",
                    vm.kind.name()
                ),
            ));
        }
        Ok(())
    }

    /// Why the thesis' published Tables 4-x do not compare with this
    /// experiment's, if they do not: a vehicle, design space or band other
    /// than the thesis' (`None`: they compare where a course's segments
    /// are the thesis' own).
    pub fn thesis_mismatch(&self) -> Option<String> {
        let mut why = vec![];
        if self.vehicle != VehicleSpec::default() {
            why.push("vehicle");
        }
        if self.design_space != DesignSpaceSpec::default() {
            why.push("design_space");
        }
        if self.objectives.band_hz != ObjectivesSpec::default().band_hz {
            why.push("objectives.band_hz");
        }
        (!why.is_empty()).then(|| {
            format!(
                "the thesis' published columns are left out: {} differ(s) from the thesis'",
                why.join(", ")
            )
        })
    }

    /// The courses the estimators drive (`estimation.courses`, default
    /// `sweep.course`).
    pub fn estimation_courses(&self) -> Vec<String> {
        let e = &self.estimation;
        if e.courses.is_empty() {
            self.sweep.course.clone()
        } else {
            e.courses.clone()
        }
    }

    /// The estimators' sprung masses (default `sweep.mass_kg`).
    pub fn estimation_masses(&self) -> Vec<f64> {
        let e = &self.estimation;
        if e.mass_kg.is_empty() {
            self.sweep.mass_kg.clone()
        } else {
            e.mass_kg.clone()
        }
    }

    /// The estimators' seeds (default `sweep.seed`).
    pub fn estimation_seeds(&self) -> Vec<u64> {
        self.estimation
            .seeds
            .as_ref()
            .unwrap_or(&self.sweep.seed)
            .values()
    }

    fn validate_estimation(&self) -> Result<(), (String, String)> {
        let e = &self.estimation;
        if let Some(r) = &self.robust {
            r.validate(&self.sweep.mass_kg)?;
            r.validate_reach(
                self.vehicle.tire_stiffness_n_per_m,
                self.design_space.ks_n_per_m[0],
                self.design_space.cs_ns_per_m[0],
            )?;
        }
        e.validate(self.simulation.dt_s)?;
        if e.is_empty() {
            return Ok(());
        }
        let v = &self.vehicle;
        for (i, &m) in self.estimation_masses().iter().enumerate() {
            stages::vehicle::Vehicle::new(m, v.unsprung_mass_kg, v.tire_stiffness_n_per_m)
                .map_err(|x| (format!("estimation.mass_kg[{i}]"), x.to_string()))?;
        }
        let courses = self.estimation_courses();
        for (i, c) in courses.iter().enumerate() {
            let Some(segs) = self.courses.get(c) else {
                let names: Vec<&str> = self.courses.keys().map(String::as_str).collect();
                return Err((
                    format!("estimation.courses[{i}]"),
                    format!(
                        "unknown course {c:?}: the courses defined are {}",
                        names.join(", ")
                    ),
                ));
            };
            if segs.iter().any(|s| s.iso().is_some()) && !e.speeds_kmh.is_empty() {
                return Err((
                    format!("estimation.courses[{i}]"),
                    format!(
                        "course {c:?} has ISO 8608 segments, whose band is spatial: drive it at its own speeds (speeds_kmh: [])"
                    ),
                ));
            }
        }
        let speeds = e.speeds_kmh.len().max(1);
        // Counted, not listed: a seed range is checked before any list of
        // it is built (`{count: 1e12}` would be 8 TB).
        let seeds = e.seeds.as_ref().unwrap_or(&self.sweep.seed).count();
        let runs = [
            e.estimators.len(),
            e.sensors().len(),
            e.loops().len(),
            speeds,
            self.estimation_masses().len(),
            courses.len(),
        ]
        .iter()
        .fold(seeds as f64, |n, &k| n * k as f64);
        if runs > estimation::MAX_RUNS as f64 {
            return Err((
                "estimation.estimators".into(),
                format!(
                    "{runs:.0} estimation runs (estimators × sensors × loops × speeds × masses × courses × seeds): the limit is {}; split the study",
                    estimation::MAX_RUNS
                ),
            ));
        }
        if seeds == 0 {
            return Err((
                "estimation.seeds".into(),
                "no seeds: give at least one, e.g. {count: 4}".into(),
            ));
        }
        Ok(())
    }

    /// The passive quarter car's body (sprung) natural frequency \[Hz\] at
    /// sprung mass `m` (`None` where the car does not validate).
    pub fn passive_body_hz(&self, m: f64) -> Option<f64> {
        use stages::vehicle::{QuarterCar, Suspension, Vehicle};
        let v = &self.vehicle;
        let car = Vehicle::new(m, v.unsprung_mass_kg, v.tire_stiffness_n_per_m).ok()?;
        let s = Suspension::new(v.passive_ks_n_per_m, v.passive_cs_ns_per_m).ok()?;
        Some(QuarterCar::new(car, s).sprung_natural_frequency_hz())
    }

    /// Every number against its field's physical range
    /// ([`crate::fields::RANGES`]), and the passive car's body mode at
    /// every swept mass against 0.1 .. 50 Hz: a value far outside is a
    /// unit slip or a typo, refused at load with the range and the likely
    /// slip (the plausibility warnings flag what is merely unusual).
    fn check_ranges(&self) -> Result<(), (String, String)> {
        fn walk(v: &serde_json::Value, path: &str, out: &mut Result<(), (String, String)>) {
            if out.is_err() {
                return;
            }
            match v {
                serde_json::Value::Object(m) => {
                    for (k, x) in m {
                        let p = if path.is_empty() {
                            k.clone()
                        } else {
                            format!("{path}.{k}")
                        };
                        walk(x, &p, out);
                    }
                }
                serde_json::Value::Array(a) => {
                    for (i, x) in a.iter().enumerate() {
                        walk(x, &format!("{path}[{i}]"), out);
                    }
                }
                serde_json::Value::Number(n) => {
                    let Some(x) = n.as_f64() else { return };
                    if let Some(r) = crate::fields::range(&crate::fields::generalise(path))
                        && !(r.min..=r.max).contains(&x)
                    {
                        *out = Err((
                            path.to_string(),
                            format!(
                                "{x} is outside the physical range {} .. {} of {}: check the unit",
                                r.min, r.max, r.hint
                            ),
                        ));
                    }
                }
                _ => {}
            }
        }
        let json = serde_json::to_value(self).map_err(|e| {
            (
                "name".to_string(),
                format!("the experiment does not serialise: {e}"),
            )
        })?;
        let mut out = Ok(());
        walk(&json, "", &mut out);
        out?;
        for (i, &m) in self.sweep.mass_kg.iter().enumerate() {
            if let Some(f) = self.passive_body_hz(m)
                && !(0.1..=50.0).contains(&f)
            {
                return Err((
                    format!("sweep.mass_kg[{i}]"),
                    format!(
                        "the passive car's body mode at {m} kg is {f:.3} Hz, outside 0.1 .. 50 Hz (road vehicles: 0.7 .. 2.5 Hz): check the units of the mass and of vehicle.passive_ks_n_per_m"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The GA configuration.
    pub fn nsga2_config(&self) -> Nsga2Config {
        let g = &self.ga;
        Nsga2Config {
            population: g.population,
            generations: g.generations,
            sbx_eta: g.sbx_eta,
            crossover_prob: g.crossover_prob,
            mutation_eta: g.mutation_eta,
            mutation_prob: None,
            seed: g.seed,
        }
    }
}

/// The path and value of the first NaN or infinity in `v` (document order).
fn non_finite_at(v: &serde_yaml_ng::Value, path: String) -> Option<(String, f64)> {
    use serde_yaml_ng::Value as Y;
    match v {
        Y::Number(n) => n.as_f64().filter(|x| !x.is_finite()).map(|x| (path, x)),
        Y::Sequence(items) => items
            .iter()
            .enumerate()
            .find_map(|(i, x)| non_finite_at(x, format!("{path}[{i}]"))),
        Y::Mapping(m) => m.iter().find_map(|(k, x)| {
            let key = match k {
                Y::String(s) => s.clone(),
                other => serde_yaml_ng::to_string(other)
                    .unwrap_or_default()
                    .trim()
                    .to_string(),
            };
            let p = if path.is_empty() {
                key
            } else {
                format!("{path}.{key}")
            };
            non_finite_at(x, p)
        }),
        Y::Tagged(t) => non_finite_at(&t.value, path),
        _ => None,
    }
}

fn field_of(e: &stages::ModelError) -> &'static str {
    e.symbol
}

/// Rewrites serde's messages into ones that say how to fix the file. For an
/// unknown field, suggests the nearest of the section's own fields (serde
/// lists them), or says which section a field of that name belongs to.
fn explain_yaml_error(msg: &str) -> String {
    let msg = msg.split(" at line ").next().unwrap_or(msg);
    if let Some(at) = msg.find("unknown field `")
        && let rest = &msg[at + "unknown field `".len()..]
        && let Some(end) = rest.find('`')
    {
        let bad = &rest[..end];
        let context = msg[..at].trim_end_matches(": ").trim();
        // serde's list of the fields this section does have.
        let own: Vec<&str> = rest[end + 1..].split('`').skip(1).step_by(2).collect();
        let nearest = own
            .iter()
            .map(|k| (strsim::damerau_levenshtein(bad, k), *k))
            .min()
            .filter(|(d, k)| *d <= 3.max(k.len() / 4));
        let sprung = matches!(bad, "sprung_mass_kg" | "ms" | "mass_kg" | "sprung_mass");
        let hint = if let (true, Some(home)) = (sprung, elsewhere(bad)) {
            format!("; {home}")
        } else if let Some((_, k)) = nearest {
            format!("; did you mean `{k}`?")
        } else if let Some(home) = elsewhere(bad) {
            format!("; {home}")
        } else if own.is_empty() {
            String::new()
        } else {
            format!(
                "; this section's fields are {}",
                own.iter()
                    .map(|k| format!("`{k}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        };
        let context = if context.is_empty() {
            String::new()
        } else {
            format!("in `{context}`: ")
        };
        return format!("{context}unknown field `{bad}`{hint}");
    }
    if msg.contains("untagged enum Seeds") {
        return "`sweep.seed` must be a list of seeds, e.g. [0, 1, 2], or a range, e.g. {count: 20, start: 0}".into();
    }
    if msg.contains("untagged enum") {
        return msg.replace(
            "data did not match any variant of untagged enum",
            "this value has none of the accepted forms of",
        );
    }
    msg.to_string()
}

/// Where a field of this name lives, if in another section.
fn elsewhere(name: &str) -> Option<String> {
    if matches!(name, "sprung_mass_kg" | "ms" | "mass_kg" | "sprung_mass") {
        return Some(
            "the sprung mass is set by `sweep.mass_kg` (a list: every mass is a variant)".into(),
        );
    }
    let homes: Vec<&str> = crate::fields::FIELDS
        .iter()
        .filter(|f| f.path.rsplit('.').next() == Some(name))
        .map(|f| f.path)
        .collect();
    (!homes.is_empty()).then(|| {
        format!(
            "`{name}` is a field of {}",
            homes
                .iter()
                .map(|h| format!("`{h}`"))
                .collect::<Vec<_>>()
                .join(" and ")
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(s: &str) -> Result<Experiment, ExperimentError> {
        Experiment::parse(s, Path::new("x.yaml"))
    }

    #[test]
    fn defaults_are_the_thesis() {
        let e = parse("name: t\n").unwrap();
        assert_eq!(e.sweep.mass_kg, vec![454.5, 504.5, 554.5]);
        assert_eq!(e.sweep.seed.values().len(), 20);
        assert_eq!(e.courses.len(), 3);
    }

    /// The thesis' published values compare only with the thesis' car,
    /// box and band.
    #[test]
    fn published_values_need_the_thesis_car() {
        assert_eq!(parse("name: t\n").unwrap().thesis_mismatch(), None);
        let e = parse("name: t\nvehicle:\n  tire_stiffness_n_per_m: 150000\ndesign_space:\n  cs_ns_per_m: [1000, 4500]\n").unwrap();
        let why = e.thesis_mismatch().unwrap();
        assert!(why.contains("vehicle, design_space"), "{why}");
    }

    #[test]
    fn unknown_field_suggests_nearest() {
        let e = parse("name: t\nvehicle:\n  unsprung_mas_kg: 40\n").unwrap_err();
        assert!(e.message.contains("did you mean `unsprung_mass_kg`"), "{e}");
        assert_eq!(e.location.map(|l| l.0), Some(3), "{e}");
    }

    #[test]
    fn negative_mass_names_field() {
        let e = parse("name: t\nsweep:\n  mass_kg: [454.5, -3]\n").unwrap_err();
        assert_eq!(e.field.as_deref(), Some("sweep.mass_kg[1]"));
        assert!(e.message.contains("-3 kg"), "{e}");
        assert!(e.location.is_some());
    }

    #[test]
    fn empty_sweep_and_wrong_type() {
        let e = parse("name: t\nsweep:\n  course: []\n").unwrap_err();
        assert!(e.message.contains("empty"), "{e}");
        let e = parse("name: t\ngrid:\n  n: many\n").unwrap_err();
        assert!(e.location.is_some(), "{e}");
        let e = parse("name: t\n  bad: [\n").unwrap_err();
        assert!(e.location.is_some(), "{e}");
    }

    #[test]
    fn embedded_default_is_valid() {
        parse(EMBEDDED_DEFAULT).unwrap();
    }

    /// Every shipped experiment parses and validates.
    #[test]
    fn shipped_experiments_are_valid() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments");
        let mut n = 0;
        for f in std::fs::read_dir(dir).unwrap().flatten() {
            if f.path().extension().is_some_and(|e| e == "yaml") {
                Experiment::load(&f.path()).unwrap_or_else(|e| panic!("{e}"));
                n += 1;
            }
        }
        assert!(n >= 4, "{n} experiments");
    }
}
