//! The `vehicle_model:` section: the half car (bounce, pitch, two wheels)
//! or the full car (bounce, pitch, roll, four wheels) of
//! `stages::vehicles`, its design problem (4 or 6 variables), the searches
//! that are compared on it (NSGA-II and scrambled Sobol' sampling at the
//! same number of evaluations), how their archives are scored
//! (hypervolume in objectives normalised by a large quasi-random sample).
//!
//! **One parameter set for both models.** The parameters are those of the
//! whole vehicle (`stages::vehicles::fullcar::FullCar::suv` by default:
//! 2018 kg sprung, 4 × the thesis' 504.5 kg corner). The half car is one
//! side of it (`FullCar::symmetric_half`: half the sprung mass and half
//! the pitch inertia, one corner per axle), so `kind` alone switches the
//! model and the dynamic index `I_y/(m a b)` is the same for both. Per
//! wheel: unsprung mass, tyre stiffness; per axle: the spring and damper
//! the design chooses (box `design_space`), and for the full car the
//! anti-roll bar (box `anti_roll_n_m_per_rad`). The design objectives are
//! evaluated on the road and band of `objectives` (`road_s0`, `speed_kmh`,
//! `band_hz`, `nodes`).
//!
//! Validation ([`VehicleModelSpec::validate`]) builds the car through the
//! domain constructors and returns `(dotted field, message)`, so a pitch
//! inertia ≤ 0, axle distances that do not sum to the wheelbase or a
//! coherence outside `[0, 1]` are one-line `file:line:col` errors before any
//! stage runs.

use super::Seeds;
use serde::{Deserialize, Serialize};
use stages::ModelError;
use stages::vehicle::Suspension;
pub use stages::vehicles::axle_lookup::Classification;
use stages::vehicles::fullcar::{FullCar, FullCarParams};
use stages::vehicles::halfcar::{Axle, HalfCar, Wheel};
use stages::vehicles::track::Coherence;

/// Which model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ModelKind {
    /// Bounce, pitch, front and rear wheel: 4 design variables.
    #[default]
    HalfCar,
    /// Bounce, pitch, roll, four wheels: 6 design variables.
    FullCar,
}

impl ModelKind {
    /// The `model` column value.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::HalfCar => "half_car",
            ModelKind::FullCar => "full_car",
        }
    }
}

/// The coherence model between the left and right tracks (full car).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum CoherenceModel {
    /// `γ = 1`: both tracks identical.
    Full,
    /// `γ = 0`: independent tracks.
    Independent,
    /// `γ` constant over frequency (`gamma`).
    Constant,
    /// `γ(n) = exp(−ρ n B)` (`rho`).
    #[default]
    Exponential,
}

/// `coherence:` of the full car's two tracks (`stages::vehicles::track`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CoherenceSpec {
    /// The model.
    pub model: CoherenceModel,
    /// `γ` of the constant model, in `[0, 1]`.
    pub gamma: f64,
    /// `ρ` of the exponential model (≥ 0).
    pub rho: f64,
}

impl Default for CoherenceSpec {
    /// Exponential with `ρ = 2`: a representative decay (no fitted value
    /// is built into the domain code; the limits are `full` and
    /// `independent`).
    fn default() -> Self {
        Self {
            model: CoherenceModel::Exponential,
            gamma: 0.5,
            rho: 2.0,
        }
    }
}

impl CoherenceSpec {
    /// The domain value.
    pub fn coherence(&self) -> Coherence {
        match self.model {
            CoherenceModel::Full => Coherence::Full,
            CoherenceModel::Independent => Coherence::Independent,
            CoherenceModel::Constant => Coherence::Constant { gamma: self.gamma },
            CoherenceModel::Exponential => Coherence::Exponential { rho: self.rho },
        }
    }
}

/// A design-search method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, PartialOrd, Ord)]
#[serde(rename_all = "snake_case")]
pub enum SearchMethod {
    /// NSGA-II (`stages::ga::nsga2_parallel`).
    Nsga2,
    /// Owen-scrambled Sobol' points (`stages::qmc::sample_problem`).
    Sobol,
}

impl SearchMethod {
    /// The `method` column value.
    pub fn name(self) -> &'static str {
        match self {
            SearchMethod::Nsga2 => "nsga2",
            SearchMethod::Sobol => "sobol",
        }
    }
}

/// `search:` — which searches run, with which seeds and budget.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SearchSpec {
    /// Methods; each runs once per seed.
    pub methods: Vec<SearchMethod>,
    /// GA seeds; the same numbers seed the Sobol' scrambles.
    pub seeds: Seeds,
    /// NSGA-II population (the other settings: `ga`).
    pub population: usize,
    /// NSGA-II generations; every method gets `population × generations`
    /// evaluations.
    pub generations: usize,
}

impl Default for SearchSpec {
    fn default() -> Self {
        Self {
            methods: vec![SearchMethod::Nsga2, SearchMethod::Sobol],
            seeds: Seeds::List(vec![1]),
            population: 100,
            generations: 100,
        }
    }
}

/// `quality:` — normalisation bounds and the hypervolume estimate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct QualitySpec {
    /// Scrambled Sobol' designs the normalisation bounds are taken over
    /// (plus the box's corners).
    pub bounds_samples: usize,
    /// Scramble seed of that sample.
    pub bounds_seed: u64,
    /// Monte Carlo samples of the hypervolume.
    pub hv_samples: usize,
    /// Seed of those samples (common to every archive).
    pub hv_seed: u64,
    /// Reference point, each normalised objective (1 = the worst value of
    /// the bounds sample).
    pub reference: f64,
}

impl Default for QualitySpec {
    fn default() -> Self {
        Self {
            bounds_samples: 16384,
            bounds_seed: 0,
            hv_samples: 200_000,
            hv_seed: 0,
            reference: 1.1,
        }
    }
}

/// The `vehicle_model:` section (module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VehicleModelSpec {
    /// `half_car` or `full_car`.
    pub kind: ModelKind,
    /// Sprung mass of the whole vehicle \[kg\].
    pub sprung_mass_kg: f64,
    /// Pitch inertia of the whole vehicle about the CG \[kg·m²\].
    pub pitch_inertia_kg_m2: f64,
    /// Roll inertia about the CG \[kg·m²\] (full car).
    pub roll_inertia_kg_m2: f64,
    /// Front axle ahead of the CG \[m\].
    pub front_axle_m: f64,
    /// Rear axle behind the CG \[m\].
    pub rear_axle_m: f64,
    /// Wheelbase \[m\]; must equal `front_axle_m + rear_axle_m`.
    pub wheelbase_m: f64,
    /// Track width \[m\] (full car).
    pub track_m: f64,
    /// Unsprung mass per wheel \[kg\].
    pub unsprung_mass_kg: f64,
    /// Tyre stiffness per wheel \[N/m\].
    pub tire_stiffness_n_per_m: f64,
    /// Seat ahead of the CG \[m\].
    pub seat_x_m: f64,
    /// Seat left of the centre line \[m\] (full car).
    pub seat_y_m: f64,
    /// CG height above the roll axis \[m\] (full car, roll gradient).
    pub roll_arm_m: f64,
    /// `[min, max]` of each axle's anti-roll bar \[N·m/rad\] (full car).
    pub anti_roll_n_m_per_rad: [f64; 2],
    /// Left–right coherence (full car).
    pub coherence: CoherenceSpec,
    /// The searches.
    pub search: SearchSpec,
    /// Their scoring.
    pub quality: QualitySpec,
    /// The lookup-table controller on both axles (half car; absent: not
    /// evaluated).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lookup: Option<LookupSpec>,
}

/// `lookup:` — the thesis' lookup-table controller on both axles of the
/// half car (`stages::vehicles::axle_lookup`): per-axle designs picked by
/// `selection.rules` from the NSGA-II archive of `archive_seed`, per-axle
/// thresholds by `thresholds.placement` at `thresholds.speed_kmh`, the
/// controller settings of `controller`, run on every course of
/// `sweep.course` and seed of `sweep.seed` against the passive car.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LookupSpec {
    /// Classifications compared with the passive car (which always runs).
    pub modes: Vec<Classification>,
    /// GA seed of the archive the designs are drawn from (default: the
    /// first of `search.seeds`).
    pub archive_seed: Option<u64>,
    /// Road seeds whose runs are recorded (`.rrd` of the body motion and
    /// wheels); none by default.
    pub record_seeds: Vec<u64>,
    /// The rear damper law of the `rear_lqr` and `preview` modes (absent:
    /// its defaults, [`super::preview::RearLqrSpec`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rear_lqr: Option<super::preview::RearLqrSpec>,
}

impl Default for LookupSpec {
    fn default() -> Self {
        Self {
            modes: vec![Classification::Once, Classification::PerAxle],
            archive_seed: None,
            record_seeds: vec![],
            rear_lqr: None,
        }
    }
}

impl LookupSpec {
    /// The archive's GA seed.
    pub fn seed(&self, search: &SearchSpec) -> u64 {
        self.archive_seed
            .unwrap_or_else(|| search.seeds.values().first().copied().unwrap_or(1))
    }
}

impl Default for VehicleModelSpec {
    /// `FullCar::suv` (its documented parameter set) as a half car.
    fn default() -> Self {
        let p = *FullCar::suv().params();
        Self {
            kind: ModelKind::HalfCar,
            sprung_mass_kg: p.ms,
            pitch_inertia_kg_m2: p.iy,
            roll_inertia_kg_m2: p.ix,
            front_axle_m: p.a,
            rear_axle_m: p.b,
            wheelbase_m: p.wheelbase,
            track_m: p.track,
            unsprung_mass_kg: p.front.wheel.mus(),
            tire_stiffness_n_per_m: p.front.wheel.kt(),
            seat_x_m: p.seat_x,
            seat_y_m: p.seat_y,
            roll_arm_m: p.roll_arm,
            anti_roll_n_m_per_rad: [0.0, 50e3],
            coherence: CoherenceSpec::default(),
            search: SearchSpec::default(),
            quality: QualitySpec::default(),
            lookup: None,
        }
    }
}

/// The field of a domain symbol.
fn field_of(symbol: &str) -> &'static str {
    match symbol {
        "ms" => "sprung_mass_kg",
        "iy" => "pitch_inertia_kg_m2",
        "ix" => "roll_inertia_kg_m2",
        "a" => "front_axle_m",
        "b" => "rear_axle_m",
        "wheelbase" => "wheelbase_m",
        "track" | "track_width" => "track_m",
        "mus" => "unsprung_mass_kg",
        "kt" => "tire_stiffness_n_per_m",
        "seat_x" => "seat_x_m",
        "seat_y" => "seat_y_m",
        "roll_arm" => "roll_arm_m",
        "anti_roll_front" | "anti_roll_rear" | "anti_roll.lo" | "anti_roll.hi" => {
            "anti_roll_n_m_per_rad"
        }
        "coherence" => "coherence.gamma",
        "coherence.rho" => "coherence.rho",
        _ => "kind",
    }
}

const AT: &str = "vehicle_model";

fn err(e: ModelError) -> (String, String) {
    (format!("{AT}.{}", field_of(e.symbol)), e.to_string())
}

impl VehicleModelSpec {
    /// The full car of these parameters with the suspensions `front`,
    /// `rear` (per wheel) and bars `anti_roll` \[N·m/rad\].
    pub fn full_car(
        &self,
        front: Suspension,
        rear: Suspension,
        anti_roll: (f64, f64),
    ) -> Result<FullCar, ModelError> {
        let wheel = Wheel::new(self.unsprung_mass_kg, self.tire_stiffness_n_per_m)?;
        FullCar::new(FullCarParams {
            ms: self.sprung_mass_kg,
            iy: self.pitch_inertia_kg_m2,
            ix: self.roll_inertia_kg_m2,
            a: self.front_axle_m,
            b: self.rear_axle_m,
            wheelbase: self.wheelbase_m,
            track: self.track_m,
            front: Axle {
                wheel,
                suspension: front,
            },
            rear: Axle {
                wheel,
                suspension: rear,
            },
            anti_roll_front: anti_roll.0,
            anti_roll_rear: anti_roll.1,
            seat_x: self.seat_x_m,
            seat_y: self.seat_y_m,
            roll_arm: self.roll_arm_m,
        })
    }

    /// The half car: one side of [`Self::full_car`].
    pub fn half_car(&self, front: Suspension, rear: Suspension) -> Result<HalfCar, ModelError> {
        Ok(self.full_car(front, rear, (0.0, 0.0))?.symmetric_half())
    }

    /// Checks the section against the rest of the experiment: the car
    /// (through the domain constructors, at the passive suspension
    /// `passive` and the bars' lower bound), the coherence, the search
    /// budget and the quality settings.
    pub fn validate(&self, passive: Suspension) -> Result<(), (String, String)> {
        let [lo, hi] = self.anti_roll_n_m_per_rad;
        if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && hi > lo) {
            return Err((
                format!("{AT}.anti_roll_n_m_per_rad"),
                format!(
                    "[{lo}, {hi}] is not a range of anti-roll stiffness: give [min, max] with 0 <= min < max (N·m/rad), e.g. [0, 50000]"
                ),
            ));
        }
        let (a, b, l) = (self.front_axle_m, self.rear_axle_m, self.wheelbase_m);
        if a.is_finite() && b.is_finite() && l > 0.0 && ((a + b) / l - 1.0).abs() > 1e-9 {
            let sum = ((a + b) * 1e9).round() / 1e9;
            return Err((
                format!("{AT}.wheelbase_m"),
                format!(
                    "wheelbase {l} m differs from front_axle_m + rear_axle_m = {a} + {b} = {sum} m: give axle distances that sum to the wheelbase (within 1e-9 relative)"
                ),
            ));
        }
        self.full_car(passive, passive, (lo, lo)).map_err(err)?;
        self.coherence.coherence().validate().map_err(err)?;
        if !(0.0..=1.0).contains(&self.coherence.gamma) {
            return Err((
                format!("{AT}.coherence.gamma"),
                format!(
                    "coherence γ = {} is outside [0, 1]: give a value from 0 (independent tracks) to 1 (identical tracks)",
                    self.coherence.gamma
                ),
            ));
        }
        if !(self.coherence.rho.is_finite() && self.coherence.rho >= 0.0) {
            return Err((
                format!("{AT}.coherence.rho"),
                format!(
                    "coherence decay ρ = {} must be finite and >= 0",
                    self.coherence.rho
                ),
            ));
        }
        let s = &self.search;
        if s.methods.is_empty() {
            return Err((
                format!("{AT}.search.methods"),
                "no search method: list nsga2, sobol or both".into(),
            ));
        }
        let mut m = s.methods.clone();
        m.sort();
        m.dedup();
        if m.len() != s.methods.len() {
            return Err((
                format!("{AT}.search.methods"),
                "a method is listed twice: list each once".into(),
            ));
        }
        if s.seeds.count() == 0 || s.seeds.count() > 1000 {
            return Err((
                format!("{AT}.search.seeds"),
                format!(
                    "{} seeds: give 1 to 1000, e.g. {{count: 10}}",
                    s.seeds.count()
                ),
            ));
        }
        if s.population < stages::ga::MIN_POPULATION {
            return Err((
                format!("{AT}.search.population"),
                format!(
                    "population {} is below the smallest NSGA-II population, {}",
                    s.population,
                    stages::ga::MIN_POPULATION
                ),
            ));
        }
        if s.generations == 0 || s.population * s.generations > 10_000_000 {
            return Err((
                format!("{AT}.search.generations"),
                format!(
                    "{} generations of {}: give at least 1 and at most 10^7 evaluations",
                    s.generations, s.population
                ),
            ));
        }
        let q = &self.quality;
        for (f, n) in [
            ("bounds_samples", q.bounds_samples),
            ("hv_samples", q.hv_samples),
        ] {
            if n == 0 || n > 1 << 24 {
                return Err((
                    format!("{AT}.quality.{f}"),
                    format!("{n} samples: give 1 to 2^24"),
                ));
            }
        }
        if !(q.reference.is_finite() && q.reference >= 1.0) {
            return Err((
                format!("{AT}.quality.reference"),
                format!(
                    "reference {} must be >= 1 (1 is the worst value of the bounds sample in every objective), e.g. 1.1",
                    q.reference
                ),
            ));
        }
        self.validate_lookup()
    }

    /// Checks `lookup` against the searches.
    fn validate_lookup(&self) -> Result<(), (String, String)> {
        let Some(l) = &self.lookup else {
            return Ok(());
        };
        let at = format!("{AT}.lookup");
        if self.kind != ModelKind::HalfCar {
            return Err((
                at.clone(),
                "the lookup-table evaluation is built for the half car: set kind: half_car or remove lookup".into(),
            ));
        }
        let mut m = l.modes.clone();
        m.sort();
        m.dedup();
        if m.is_empty() || m.len() != l.modes.len() || m.contains(&Classification::Passive) {
            return Err((
                format!("{at}.modes"),
                "list once, per_axle, rear_lqr, preview or several, each once (the passive car always runs as the baseline)".into(),
            ));
        }
        let rear = [Classification::RearLqr, Classification::Preview];
        if let Some(r) = &l.rear_lqr {
            if !m.iter().any(|x| rear.contains(x)) {
                return Err((
                    format!("{at}.rear_lqr"),
                    "the rear law runs in modes rear_lqr and preview: add one to lookup.modes or remove rear_lqr".into(),
                ));
            }
            r.validate(&format!("{at}.rear_lqr"))?;
        }
        if !self.search.methods.contains(&SearchMethod::Nsga2) {
            return Err((
                at.clone(),
                "the designs are drawn from an NSGA-II archive: add nsga2 to search.methods".into(),
            ));
        }
        let seed = l.seed(&self.search);
        if !self.search.seeds.values().contains(&seed) {
            return Err((
                format!("{at}.archive_seed"),
                format!("seed {seed} is not among search.seeds: give one of them"),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The default section is the documented SUV: its half car is
    /// `HalfCar::suv` (to rounding of the inertia product) and its full car
    /// `FullCar::suv` with bars at the lower bound.
    #[test]
    fn defaults_are_the_documented_suv() {
        let s = VehicleModelSpec::default();
        let p = Suspension::new(26400.0, 3000.0).unwrap();
        let h = s.half_car(p, p).unwrap();
        let suv = HalfCar::suv();
        assert_eq!(h.ms(), suv.ms());
        assert!((h.iy() / suv.iy() - 1.0).abs() < 1e-15);
        assert_eq!((h.a(), h.b(), h.seat_x()), (suv.a(), suv.b(), suv.seat_x()));
        let f = s.full_car(p, p, (30e3, 15e3)).unwrap();
        assert_eq!(f.params(), FullCar::suv().params());
        assert!(s.validate(p).is_ok());
    }

    /// Each bad value names its field.
    #[test]
    fn bad_values_name_their_field() {
        let p = Suspension::new(26400.0, 3000.0).unwrap();
        let field = |s: VehicleModelSpec| s.validate(p).unwrap_err().0;
        let d = VehicleModelSpec::default;
        let s = VehicleModelSpec {
            pitch_inertia_kg_m2: 0.0,
            ..d()
        };
        assert_eq!(field(s), "vehicle_model.pitch_inertia_kg_m2");
        let s = VehicleModelSpec {
            rear_axle_m: 1.5,
            ..d()
        };
        assert_eq!(field(s), "vehicle_model.wheelbase_m");
        let s = VehicleModelSpec {
            coherence: CoherenceSpec {
                model: CoherenceModel::Constant,
                gamma: 1.2,
                rho: 0.0,
            },
            ..d()
        };
        assert_eq!(field(s), "vehicle_model.coherence.gamma");
        let s = VehicleModelSpec {
            quality: QualitySpec {
                reference: 0.5,
                ..QualitySpec::default()
            },
            ..d()
        };
        assert_eq!(field(s), "vehicle_model.quality.reference");
    }
}
