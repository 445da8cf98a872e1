//! `controllers.corner`: the nonlinear corner the controllers' laws run
//! on (`stages::corner`): a damper map per setting, bump and rebound
//! stops, a unilateral tyre, the same at every corner of the quarter, half
//! or full car (`vehicle_model`). Absent, the laws run on the thesis'
//! linear corner and nothing in the run or its keys changes.
//!
//! ```yaml
//! controllers:
//!   corner:
//!     damper:
//!       variable: continuous            # or discrete
//!       reference_velocity_m_per_s: 0.3 # of the equivalent coefficient
//!       settings:                       # softest first
//!         - {form: digressive, rebound: {low_ns_per_m: 4500, high_ns_per_m: 1200, knee_m_per_s: 0.1},
//!            compression: {low_ns_per_m: 1500, high_ns_per_m: 500, knee_m_per_s: 0.1}}
//!         - {form: table, velocity_m_per_s: [-1, -0.1, 0.1, 1], force_n: [-900, -300, 800, 2500]}
//!         - {form: csv, file: hard.csv}  # two columns: velocity_m_per_s, force_n
//!         - {form: linear, c_ns_per_m: 3000}
//!     stops:
//!       travel_m: [-0.08, 0.06]         # bump, rebound; default ±metrics.rattle_space_m
//!       bump: {form: polynomial, k1_n_per_m: 2.0e5, k3_n_per_m3: 5.0e8}
//!       rebound: {form: table, deflection_m: [0, 0.01, 0.02], force_n: [0, 2000, 8000]}
//!       damping_ns_per_m: 500
//!     rear_stops: {...}                 # half and full car: the rear axle's (default: stops)
//!     tyre: unilateral                  # or bilateral (the thesis')
//!     enveloping: {contact: moving_average, length_m: 0.25}  # or {contact: point}
//!     mr:                               # instead of `damper`: an MR damper (quarter car)
//!       force_scale: 0.65               # κ on every force parameter (1)
//!       max_voltage_v: 2.25             # the driver's highest voltage
//!       parameters: {...}               # all 14, SI (default: Spencer et al. 1997)
//! ```
//!
//! `enveloping`: the road the tyre follows over the short obstacles (bump,
//! pothole, step) and measured profiles (`stages::events::envelope`): with
//! the section present, the 250 mm moving average of the IRI procedure
//! unless `{contact: point}` is given; random road and the chirp always
//! take point contact. A run's key carries the length only where its
//! course holds an enveloped event, so random-road runs do not move.
//!
//! A `csv` setting is read at load from a file inside the experiment's
//! folder (the rules of a measured profile's file, at most
//! [`MAX_MAP_BYTES`]); its points go into the runs' keys, so the same
//! points under another file name recompute nothing and other points make
//! new runs.

use super::events::confined;
use serde::{Deserialize, Serialize};
use stages::corner::damper::{DamperMap, Setting, TwoSlope, Variable};
use stages::corner::mr::MrDamper;
use stages::corner::stops::{StopSpring, Stops};
use stages::corner::{CornerElements, Tyre};
use std::path::Path;

/// Largest damper-map CSV \[bytes\] (a measured map is a few hundred points).
pub const MAX_MAP_BYTES: u64 = 1024 * 1024;

/// The section (module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CornerSpec {
    /// The damper's settings (the laws' linear damper if absent).
    #[serde(default)]
    pub damper: Option<DamperSpec>,
    /// Bump and rebound stops (none if absent).
    #[serde(default)]
    pub stops: Option<StopsSpec>,
    /// The tyre's contact over the short obstacles (module doc).
    #[serde(default)]
    pub enveloping: Enveloping,
    /// An MR damper instead of a map (`stages::corner::mr`; quarter car).
    #[serde(default)]
    pub mr: Option<MrDamper>,
    /// The rear axle's stops on the half and full car (default: `stops`).
    #[serde(default)]
    pub rear_stops: Option<StopsSpec>,
    /// The tyre's contact.
    #[serde(default)]
    pub tyre: Tyre,
    /// The integrator's longest sub-step \[s\].
    #[serde(default = "default_substep")]
    pub max_substep_s: f64,
    /// The CSV settings' points, read at load (one entry per setting;
    /// `None` for a setting given in the file).
    #[serde(skip)]
    pub read: Vec<Option<Setting>>,
}

/// The tyre's contact over the short obstacles (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "contact", rename_all = "snake_case", deny_unknown_fields)]
pub enum Enveloping {
    /// The contact point follows the profile.
    Point,
    /// The moving average over the contact patch.
    MovingAverage {
        /// The patch's length \[m\].
        length_m: f64,
    },
}

impl Default for Enveloping {
    fn default() -> Self {
        Enveloping::MovingAverage { length_m: 0.25 }
    }
}

impl Enveloping {
    /// The patch length \[m\], or `None` for point contact.
    pub fn length(&self) -> Option<f64> {
        match self {
            Enveloping::Point => None,
            Enveloping::MovingAverage { length_m } => Some(*length_m),
        }
    }
}

fn default_substep() -> f64 {
    stages::corner::plant::DEFAULT_MAX_SUBSTEP_S
}

fn default_reference() -> f64 {
    0.3
}

/// `controllers.corner.damper`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DamperSpec {
    /// Softest first.
    pub settings: Vec<SettingSpec>,
    /// Continuous or discrete.
    #[serde(default)]
    pub variable: Variable,
    /// Stroke-velocity amplitude of the equivalent coefficient \[m/s\].
    #[serde(default = "default_reference")]
    pub reference_velocity_m_per_s: f64,
}

/// One setting: a form of `stages::corner::damper::Setting`, or a CSV.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "form", rename_all = "snake_case", deny_unknown_fields)]
pub enum SettingSpec {
    /// `F = c·v`.
    Linear {
        /// \[N·s/m\].
        c_ns_per_m: f64,
    },
    /// Two slopes per direction.
    Digressive {
        /// Rebound branch.
        rebound: TwoSlope,
        /// Compression branch (magnitudes).
        compression: TwoSlope,
    },
    /// Measured points.
    Table {
        /// \[m/s\], strictly increasing.
        velocity_m_per_s: Vec<f64>,
        /// \[N\].
        force_n: Vec<f64>,
    },
    /// Measured points in a CSV file (module doc).
    Csv {
        /// Relative to the experiment file's folder.
        file: String,
    },
}

/// `controllers.corner.stops`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StopsSpec {
    /// `[bump, rebound]` stroke where the stops are met \[m\] (default
    /// `[-r, r]`, `r` = `controllers.metrics.rattle_space_m`).
    #[serde(default)]
    pub travel_m: Option<[f64; 2]>,
    /// The bump stop's spring.
    pub bump: StopSpring,
    /// The rebound stop's spring.
    pub rebound: StopSpring,
    /// Damping while engaged \[N·s/m\].
    #[serde(default)]
    pub damping_ns_per_m: f64,
}

impl StopsSpec {
    /// The stops, the travel defaulting to `±rattle` \[m\].
    fn stops(&self, rattle: f64) -> Stops {
        Stops {
            travel_m: self.travel_m.unwrap_or([-rattle, rattle]),
            bump: self.bump.clone(),
            rebound: self.rebound.clone(),
            damping_ns_per_m: self.damping_ns_per_m,
        }
    }
}

impl CornerSpec {
    /// Reads the CSV settings relative to `base` (the experiment file's
    /// folder); errors name the setting's `file` field.
    pub fn read_files(&mut self, base: &Path) -> Result<(), (String, String)> {
        self.read.clear();
        let Some(d) = &self.damper else {
            return Ok(());
        };
        for (i, s) in d.settings.iter().enumerate() {
            let SettingSpec::Csv { file } = s else {
                self.read.push(None);
                continue;
            };
            let field = format!("controllers.corner.damper.settings[{i}].file");
            let path = confined(base, file).map_err(|m| (field.clone(), m))?;
            let size = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
            if size > MAX_MAP_BYTES {
                return Err((
                    field,
                    format!(
                        "the damper map {} holds {size} bytes, more than the {MAX_MAP_BYTES} a map may hold: thin it to the points that shape the curve",
                        path.display()
                    ),
                ));
            }
            let text = std::fs::read_to_string(&path).map_err(|e| {
                (
                    field.clone(),
                    format!("cannot read {}: {e}", path.display()),
                )
            })?;
            let (v, f) = parse_map(&text)
                .map_err(|m| (field.clone(), format!("damper map {}: {m}", path.display())))?;
            self.read.push(Some(Setting::Table {
                velocity_m_per_s: v,
                force_n: f,
            }));
        }
        Ok(())
    }

    /// The corner's elements, the stops' travel defaulting to `±rattle`
    /// \[m\] (CSV settings read by [`CornerSpec::read_files`]).
    pub fn elements(&self, rattle: f64) -> CornerElements {
        CornerElements {
            damper: self.damper.as_ref().map(|d| DamperMap {
                settings: d
                    .settings
                    .iter()
                    .enumerate()
                    .map(|(i, s)| match s {
                        SettingSpec::Linear { c_ns_per_m } => Setting::Linear {
                            c_ns_per_m: *c_ns_per_m,
                        },
                        SettingSpec::Digressive {
                            rebound,
                            compression,
                        } => Setting::Digressive {
                            rebound: *rebound,
                            compression: *compression,
                        },
                        SettingSpec::Table {
                            velocity_m_per_s,
                            force_n,
                        } => Setting::Table {
                            velocity_m_per_s: velocity_m_per_s.clone(),
                            force_n: force_n.clone(),
                        },
                        SettingSpec::Csv { .. } => {
                            self.read
                                .get(i)
                                .cloned()
                                .flatten()
                                .unwrap_or(Setting::Table {
                                    velocity_m_per_s: vec![],
                                    force_n: vec![],
                                })
                        }
                    })
                    .collect(),
                variable: d.variable,
                reference_velocity_m_per_s: d.reference_velocity_m_per_s,
            }),
            mr: self.mr,
            stops: self.stops.as_ref().map(|s| s.stops(rattle)),
            rear_stops: self.rear_stops.as_ref().map(|s| s.stops(rattle)),
            tyre: self.tyre,
            max_substep_s: self.max_substep_s,
        }
    }

    /// Validates the elements; the field is the section's
    /// (`controllers.corner.damper.settings[1].force_n[2]`).
    pub fn validate(&self, rattle: f64) -> Result<(), (String, String)> {
        self.elements(rattle)
            .validate()
            .map_err(|e| (format!("controllers.corner.{}", e.field), e.message))?;
        // The MR damper's voltage table too (a damper no harder at a higher
        // voltage cannot be commanded): the parameters alone pass above.
        if let Some(m) = &self.mr {
            stages::corner::mr::Mr::new(m)
                .map_err(|e| (format!("controllers.corner.mr.{}", e.field), e.message))?;
        }
        Ok(())
    }
}

/// A damper map's CSV: `velocity_m_per_s,force_n` per line, an optional
/// header line, `#` comments and blank lines skipped; the message names
/// the line.
pub fn parse_map(text: &str) -> Result<(Vec<f64>, Vec<f64>), String> {
    let (mut v, mut f) = (vec![], vec![]);
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cols: Vec<&str> = line.split(',').map(str::trim).collect();
        let nums: Option<Vec<f64>> = cols.iter().map(|c| c.parse::<f64>().ok()).collect();
        match (nums, v.is_empty() && f.is_empty()) {
            (Some(n), _) if n.len() == 2 => {
                v.push(n[0]);
                f.push(n[1]);
            }
            (None, true) if cols.len() == 2 => continue, // the header
            _ => {
                return Err(format!(
                    "line {}: {line:?} is not two numbers `velocity_m_per_s,force_n`",
                    i + 1
                ));
            }
        }
    }
    if v.len() < 2 {
        return Err(
            "fewer than two points: give one velocity_m_per_s,force_n pair per line".into(),
        );
    }
    Ok((v, f))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_map_csv_parses_with_header_and_comments() {
        let (v, f) =
            parse_map("# shock dyno\nvelocity_m_per_s,force_n\n-0.5,-800\n\n0.5, 2400\n").unwrap();
        assert_eq!(v, vec![-0.5, 0.5]);
        assert_eq!(f, vec![-800.0, 2400.0]);
        let e = parse_map("v,f\n-0.5,-800\n0.5;2400\n").unwrap_err();
        assert!(e.contains("line 3"), "{e}");
    }
}
