//! The nonlinear corner: what a real suspension corner adds to the
//! thesis' linear one, chosen per experiment ([`CornerElements`]).
//!
//! - a damper's force–velocity characteristic per setting, with its own
//!   rebound and compression branch ([`damper`]);
//! - or an MR damper: the modified Bouc–Wen model with its coil's lag
//!   ([`mr`]), on the quarter car ([`plant::MrQuarterPlant`]);
//! - bump and rebound stops past a free travel ([`stops`]);
//! - a tyre that leaves the road ([`Tyre::Unilateral`]): the tyre force
//!   is `F_t = max(0, F_static + k_t·(z_r − z_us))` \[N\], `F_static` the
//!   static wheel load (`(m_s + m_us)·g` on the quarter car,
//!   [`crate::shock::static_tire_load`]); while it would be negative the
//!   wheel is airborne and the tyre exerts nothing. The thesis' tyre is
//!   [`Tyre::Bilateral`] (`F_t = F_static + k_t·(z_r − z_us)`, which goes
//!   into tension when the wheel lifts).
//!
//! [`CornerElements::default`] is the thesis' corner (linear damper, no
//! stops, bilateral tyre); with it, or with elements that stay linear
//! over a step, the plant steps the linear car's exact discretisation, so
//! results do not move ([`plant::NonlinearQuarterPlant`]). The integrator
//! of the nonlinear steps is in [`plant`].

pub mod curve;
pub mod damper;
pub mod mr;
pub mod plant;
pub mod stops;

use serde::{Deserialize, Serialize};

/// The tyre's contact with the road (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Tyre {
    /// The thesis' tyre: a linear spring in tension and compression.
    #[default]
    Bilateral,
    /// A tyre that pushes only: the wheel leaves the road.
    Unilateral,
}

fn default_substep() -> f64 {
    plant::DEFAULT_MAX_SUBSTEP_S
}

fn is_default_substep(v: &f64) -> bool {
    *v == plant::DEFAULT_MAX_SUBSTEP_S
}

/// A corner's elements (module doc). Every field is optional; the default
/// is the thesis' linear corner.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CornerElements {
    /// The damper's characteristics per setting (the law's own linear
    /// damper if absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damper: Option<damper::DamperMap>,
    /// An MR damper instead of a map (quarter car only); absent if not.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mr: Option<mr::MrDamper>,
    /// Bump and rebound stops (none if absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stops: Option<stops::Stops>,
    /// The rear axle's stops on the half and full car, where they differ
    /// from the front's (`stops` if absent); refused on a quarter car.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rear_stops: Option<stops::Stops>,
    /// The tyre's contact.
    #[serde(default)]
    pub tyre: Tyre,
    /// Longest sub-step of the nonlinear integrator \[s\].
    #[serde(
        default = "default_substep",
        skip_serializing_if = "is_default_substep"
    )]
    pub max_substep_s: f64,
}

impl Default for CornerElements {
    fn default() -> Self {
        Self {
            damper: None,
            mr: None,
            stops: None,
            rear_stops: None,
            tyre: Tyre::Bilateral,
            max_substep_s: plant::DEFAULT_MAX_SUBSTEP_S,
        }
    }
}

impl CornerElements {
    /// The stops of a corner: the rear axle's where given, on a corner
    /// behind another (`rear`), else `stops`.
    pub fn stops_at(&self, rear: bool) -> Option<&stops::Stops> {
        match (&self.rear_stops, rear) {
            (Some(r), true) => Some(r),
            _ => self.stops.as_ref(),
        }
    }

    /// Whether the corner is the thesis' linear one.
    pub fn is_linear(&self) -> bool {
        self.damper.is_none()
            && self.mr.is_none()
            && self.stops.is_none()
            && self.rear_stops.is_none()
            && self.tyre == Tyre::Bilateral
    }

    /// Validates every element, naming the first bad field relative to the
    /// corner (`damper.settings[1].force_n[3]`, `stops.travel_m`).
    pub fn validate(&self) -> Result<(), CornerError> {
        if let Some(d) = &self.damper {
            damper::DamperModel::new(d).map_err(|e| e.under("damper"))?;
        }
        if let Some(m) = &self.mr {
            if self.damper.is_some() {
                return Err(CornerError {
                    field: "mr".into(),
                    message: "a corner has one damper: give `damper` (a map) or `mr` (an MR \
                              damper), not both"
                        .into(),
                });
            }
            mr::Mr::check(m).map_err(|e| e.under("mr"))?;
        }
        if let Some(s) = &self.stops {
            stops::StopModel::new(s).map_err(|e| e.under("stops"))?;
        }
        if let Some(s) = &self.rear_stops {
            stops::StopModel::new(s).map_err(|e| e.under("rear_stops"))?;
        }
        let h = self.max_substep_s;
        if !(h.is_finite() && h > 0.0) {
            return Err(CornerError {
                field: "max_substep_s".into(),
                message: format!("{h} s: the integrator's longest sub-step must be > 0"),
            });
        }
        Ok(())
    }
}

/// A corner element refused, naming its field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct CornerError {
    /// The field, relative to the element that was validated.
    pub field: String,
    /// What is wrong and how to fix it.
    pub message: String,
}

impl CornerError {
    /// The same error with its field under `parent`.
    pub fn under(mut self, parent: &str) -> Self {
        self.field = format!("{parent}.{}", self.field);
        self
    }
}
