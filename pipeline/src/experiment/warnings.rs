//! Plausibility warnings: values that validate but that no real car of the
//! thesis' kind has, or settings that do not fit the sweep. Unlike an
//! error, a warning can be intended (a smoke test's two seeds, a box wider
//! than a spring reaches, thresholds derived at another speed): the file
//! then says so in `acknowledge:`, with its reason.
//!
//! A check runs only on what the experiment's DAG uses ([`Uses`]): the
//! design box only where a stage searches it, the thresholds only where
//! they are derived, a course only where it is driven.
//!
//! | check | warned when | field | qualifies |
//! |---|---|---|---|
//! | body natural frequency of the passive car | outside 0.7–2.5 Hz at a swept mass | `sweep.mass_kg[i]` | all |
//! | sprung mass | outside 50 .. 20,000 kg | `sweep.mass_kg[i]` | all |
//! | unsprung/sprung mass ratio | outside 0.02 .. 0.5 | `vehicle.unsprung_mass_kg` | all |
//! | static sag `m g / ks` | above 0.35 m at the softest design and the heaviest mass | `design_space.ks_n_per_m` | designs |
//! | tire against spring | tire stiffness below the stiffest spring's | `vehicle.tire_stiffness_n_per_m` | all |
//! | roughness `s0` | outside 1e-7 .. 1e-2 m³ (classes A..H span 1e-6 .. 6.6e-2) | `courses.<c>[i].s0` | runs |
//! | a measured profile | its own checks (spacing, steps) | `courses.<c>[i].file` | runs |
//! | thresholds | derived at a mass or speed the sweep never runs | `thresholds.mass_kg`, `thresholds.speed_kmh` | thresholds, runs |
//! | seeds | fewer than 3 (no confidence interval), where roads are driven | `sweep.seed` | runs |
//! | pneumatic spring | a corner of the box it cannot reach | `design_space.ks_n_per_m` | designs |
//!
//! An acknowledgement that covers no warning of the study is itself
//! warned about by `plan` and `run` (an error under `--strict`).
//!
//! Every warning is stored with the results (the `warnings` stage's table,
//! the manifest) and printed next to the tables it qualifies ([`Scope`]).

use super::{Experiment, ThresholdSource};
use serde::{Deserialize, Serialize};

/// The stages that read the `(ks, cs)` design box: a check of the box runs
/// only when the DAG holds one of them.
pub const DESIGN_BOX_STAGES: [&str; 6] = [
    "extremes",
    "grid",
    "pareto",
    "mdof_search",
    "pneumatic_pareto",
    "robust_pareto",
];

/// The stages that derive thresholds from `thresholds:` (its mass and
/// speed): a check of them runs only when the DAG holds one of them.
pub const THRESHOLD_STAGES: [&str; 4] = [
    "thresholds",
    "mdof_lookup_design",
    "pneumatic_pareto",
    "robust_pareto",
];

/// The tables a warning qualifies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Scope {
    /// Every table of the experiment.
    All,
    /// The designs: Tables 3-1..3-6, the GA archive, the Pareto sets.
    Designs,
    /// The thresholds (Tables 3-7 and 3-8) and every run of the lookup
    /// table that uses them.
    Thresholds,
    /// Every table over road seeds: Tables 4-x and the controllers' table.
    Runs,
}

impl Scope {
    /// The name stored in the `warnings` table.
    pub fn name(self) -> &'static str {
        match self {
            Scope::All => "all",
            Scope::Designs => "designs",
            Scope::Thresholds => "thresholds",
            Scope::Runs => "runs",
        }
    }
}

/// One warning.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Warning {
    /// The dotted field path it is about (`sweep.seed`).
    pub field: String,
    /// What is implausible, with the values.
    pub message: String,
    /// The tables it qualifies.
    pub scope: Vec<Scope>,
    /// The file's reason, where `acknowledge:` expects this warning.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub acknowledged: Option<String>,
}

impl Warning {
    /// Whether it qualifies tables of `scope` (a warning of scope `All`
    /// qualifies every table).
    pub fn qualifies(&self, scope: Scope) -> bool {
        self.scope.iter().any(|&s| s == scope || s == Scope::All)
    }
}

/// An expected warning: `acknowledge: [{field: sweep.seed, reason: …}]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Acknowledgement {
    /// The field the warning names (`thresholds.speed_kmh`); a list's name
    /// (`sweep.mass_kg`) covers the warnings of all its items.
    pub field: String,
    /// Why the warning is intended; printed with it.
    pub reason: String,
}

impl Acknowledgement {
    fn covers(&self, field: &str) -> bool {
        field == self.field
            || field
                .strip_prefix(self.field.as_str())
                .is_some_and(|rest| rest.starts_with('['))
    }
}

/// What the experiment's DAG runs, for the checks to apply only to what
/// is used.
pub struct Uses<'a> {
    /// A stage of [`DESIGN_BOX_STAGES`] is in the DAG.
    pub design_box: bool,
    /// A stage of [`THRESHOLD_STAGES`] is in the DAG.
    pub thresholds: bool,
    /// Whether course `c` is driven (a road node of it is in the DAG).
    pub course: &'a dyn Fn(&str) -> bool,
    /// Road seeds are driven (the DAG has a road node).
    pub seeds: bool,
}

impl Uses<'_> {
    /// Everything used (a check of the schema alone).
    pub fn everything() -> Uses<'static> {
        Uses {
            design_box: true,
            thresholds: true,
            course: &|_| true,
            seeds: true,
        }
    }
}

impl Experiment {
    /// The plausibility warnings (module doc) of what `uses` says runs,
    /// with the file's acknowledgements applied. (An acknowledgement that
    /// covers no warning of any variant is reported by `plan` and `run`,
    /// [`Experiment::stale_acknowledgements`].)
    pub fn warnings(&self, uses: &Uses) -> Vec<Warning> {
        let mut w = self.raw_warnings(uses);
        for x in &mut w {
            if let Some(a) = self.acknowledge.iter().find(|a| a.covers(&x.field)) {
                x.acknowledged = Some(a.reason.clone());
            }
        }
        w
    }

    /// `(field, message)` of each acknowledgement that covers none of
    /// `fields` (the fields of every warning of the study, its variants
    /// included): the file expects a warning that no longer comes.
    pub fn stale_acknowledgements(&self, fields: &[&str]) -> Vec<(String, String)> {
        self.acknowledge
            .iter()
            .enumerate()
            .filter(|(_, a)| !fields.iter().any(|f| a.covers(f)))
            .map(|(i, a)| {
                (
                    format!("acknowledge[{i}].field"),
                    format!(
                        "no warning of `{}` to acknowledge: the experiment does not get it; remove the entry",
                        a.field
                    ),
                )
            })
            .collect()
    }

    fn raw_warnings(&self, uses: &Uses) -> Vec<Warning> {
        let mut w = vec![];
        let mut warn = |field: String, message: String, scope: &[Scope]| {
            w.push(Warning {
                field,
                message,
                scope: scope.to_vec(),
                acknowledged: None,
            })
        };
        let all = [Scope::All];
        let v = &self.vehicle;
        for (i, &m) in self.sweep.mass_kg.iter().enumerate() {
            if let Some(f) = self.passive_body_hz(m)
                && !(0.7..=2.5).contains(&f)
            {
                warn(
                    format!("sweep.mass_kg[{i}]"),
                    format!(
                        "the passive car's body frequency at {m} kg is {f:.2} Hz, outside the 0.7–2.5 Hz of road vehicles"
                    ),
                    &all,
                );
            }
            if !(50.0..=20_000.0).contains(&m) {
                warn(
                    format!("sweep.mass_kg[{i}]"),
                    format!(
                        "{m} kg is not the sprung mass of one corner of a road vehicle (50 .. 20,000 kg)"
                    ),
                    &all,
                );
            }
            let ratio = v.unsprung_mass_kg / m;
            if !(0.02..=0.5).contains(&ratio) {
                warn(
                    "vehicle.unsprung_mass_kg".into(),
                    format!(
                        "unsprung/sprung mass ratio {ratio:.3} at {m} kg is outside 0.02 .. 0.5"
                    ),
                    &all,
                );
            }
        }
        let ks_min = self.design_space.ks_n_per_m[0];
        if uses.design_box
            && let Some(&m_max) = self.sweep.mass_kg.iter().max_by(|a, b| a.total_cmp(b))
        {
            let sag = m_max * 9.80665 / ks_min;
            if sag > 0.35 {
                warn(
                    "design_space.ks_n_per_m".into(),
                    format!(
                        "the softest design ({ks_min} N/m) sags {sag:.2} m under {m_max} kg: more than a suspension's travel"
                    ),
                    &[Scope::Designs],
                );
            }
        }
        let ks_max = if uses.design_box {
            self.design_space.ks_n_per_m[1].max(v.passive_ks_n_per_m)
        } else {
            v.passive_ks_n_per_m
        };
        if v.tire_stiffness_n_per_m < ks_max {
            warn(
                "vehicle.tire_stiffness_n_per_m".into(),
                format!(
                    "the tire ({} N/m) is softer than the stiffest spring ({ks_max} N/m); tires are 5–10 times stiffer",
                    v.tire_stiffness_n_per_m
                ),
                &all,
            );
        }
        for (name, segs) in &self.courses {
            if !(uses.course)(name) {
                continue;
            }
            for (i, seg) in segs.iter().enumerate() {
                for m in seg.profile.iter().flat_map(|p| &p.warnings) {
                    warn(
                        format!("courses.{name}[{i}].file"),
                        m.clone(),
                        &[Scope::Runs],
                    );
                }
                if seg.event.is_none() && seg.gd_n0.is_none() && !(1e-7..=1e-2).contains(&seg.s0) {
                    warn(
                        format!("courses.{name}[{i}].s0"),
                        format!(
                            "s0 = {} m³ is outside 1e-7 .. 1e-2 m³ (class A's mean is 4e-6, H's 65536e-6)",
                            seg.s0
                        ),
                        &[Scope::Runs],
                    );
                }
            }
        }
        let t = &self.thresholds;
        let derived = uses.thresholds && t.source == ThresholdSource::Model;
        if derived && !self.sweep.mass_kg.contains(&t.mass_kg) {
            warn(
                "thresholds.mass_kg".into(),
                format!(
                    "thresholds are derived at {} kg, a mass the sweep never runs ({:?} kg)",
                    t.mass_kg, self.sweep.mass_kg
                ),
                &[Scope::Thresholds, Scope::Runs],
            );
        }
        let speeds: Vec<f64> = self
            .sweep
            .course
            .iter()
            .filter_map(|c| self.courses.get(c))
            .flatten()
            .map(|s| s.speed_kmh)
            .collect();
        if derived && !speeds.is_empty() && !speeds.contains(&t.speed_kmh) {
            warn(
                "thresholds.speed_kmh".into(),
                format!(
                    "thresholds are derived at {} km/h, a speed no swept course drives",
                    t.speed_kmh
                ),
                &[Scope::Thresholds, Scope::Runs],
            );
        }
        if uses.seeds && self.sweep.seed.count() < 3 {
            warn(
                "sweep.seed".into(),
                format!(
                    "{} road seed(s): a Monte Carlo interval from fewer than 3 seeds says little (tables show means without intervals)",
                    self.sweep.seed.count()
                ),
                &[Scope::Runs],
            );
        }
        if let Some(p) = &self.pneumatic {
            for (field, message) in p.warnings(&self.sweep.mass_kg, self.design_space.ks_n_per_m) {
                warn(field, message, &[Scope::Designs]);
            }
        }
        w
    }
}
