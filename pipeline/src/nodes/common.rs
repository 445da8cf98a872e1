//! Parameter pieces several stages share, and readers that turn lake
//! tables back into domain values (validated: a table that does not hold
//! what its stage writes is an error, never a panic).

use crate::experiment::Experiment;
use crate::stage::NodeError;
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::controller::Thresholds;
use stages::freq::SpectralGrid;
use stages::objectives::{self, DenseGrid, DesignSpace, Extremes};
use stages::road::{Band, Course, RoadInput, Segment};
use stages::vehicle::{Suspension, Vehicle};

/// The vehicle: masses \[kg\] and tire stiffness \[N/m\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleP {
    /// Sprung mass \[kg\].
    pub ms: f64,
    /// Unsprung mass \[kg\].
    pub mus: f64,
    /// Tire stiffness \[N/m\].
    pub kt: f64,
}

impl VehicleP {
    /// The experiment's vehicle with sprung mass `ms`.
    pub fn of(exp: &Experiment, ms: f64) -> Self {
        Self {
            ms,
            mus: exp.vehicle.unsprung_mass_kg,
            kt: exp.vehicle.tire_stiffness_n_per_m,
        }
    }
    /// The validated domain value.
    pub fn vehicle(&self) -> Result<Vehicle, NodeError> {
        Ok(Vehicle::new(self.ms, self.mus, self.kt)?)
    }
}

/// The `(ks, cs)` box: `[min, max]` in N/m and N·s/m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignBoxP {
    /// Stiffness range \[N/m\].
    pub ks: [f64; 2],
    /// Damping range \[N·s/m\].
    pub cs: [f64; 2],
}

impl DesignBoxP {
    /// The experiment's design box.
    pub fn of(exp: &Experiment) -> Self {
        Self {
            ks: exp.design_space.ks_n_per_m,
            cs: exp.design_space.cs_ns_per_m,
        }
    }
    /// The validated domain value.
    pub fn space(&self) -> Result<DesignSpace, NodeError> {
        Ok(DesignSpace::new(
            (self.ks[0], self.ks[1]),
            (self.cs[0], self.cs[1]),
        )?)
    }
}

/// How the objectives are evaluated (thesis §3.2.2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectivesP {
    /// Band \[Hz\].
    pub band_hz: [f64; 2],
    /// Road roughness S0 \[m³\].
    pub road_s0: f64,
    /// Speed \[km/h\].
    pub speed_kmh: f64,
    /// Quadrature nodes.
    pub nodes: usize,
}

impl ObjectivesP {
    /// The experiment's objective settings.
    pub fn of(exp: &Experiment) -> Self {
        let o = &exp.objectives;
        Self {
            band_hz: o.band_hz,
            road_s0: o.road_s0,
            speed_kmh: o.speed_kmh,
            nodes: o.nodes,
        }
    }
    /// The band.
    pub fn band(&self) -> Result<Band, NodeError> {
        Ok(Band::new(self.band_hz[0], self.band_hz[1])?)
    }
    /// The quadrature grid on road `s0` (the objective road by default).
    pub fn grid_on(&self, s0: f64) -> Result<SpectralGrid, NodeError> {
        Ok(SpectralGrid::new(
            RoadInput::new(s0, self.speed_kmh / 3.6)?,
            self.band()?,
            self.nodes,
        ))
    }
    /// The quadrature grid on the objective road.
    pub fn grid(&self) -> Result<SpectralGrid, NodeError> {
        self.grid_on(self.road_s0)
    }
}

/// One course segment: roughness \[m³\], speed \[km/h\], duration \[s\];
/// or an event (`event`, see `crate::experiment::events`) at that speed
/// for that duration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentP {
    /// Roughness S0 \[m³\] (thesis convention; for an ISO 8608 segment
    /// the equivalent that gives its road class).
    pub s0: f64,
    /// The ISO 8608 spectrum `(Gd(n0) [m³], w, [n_lo, n_hi] [cycles/m])`
    /// of an ISO-form segment (absent for a thesis-form one, so the keys
    /// of thesis courses do not move).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub iso: Option<(f64, f64, [f64; 2])>,
    /// Speed \[km/h\].
    pub speed_kmh: f64,
    /// Duration \[s\].
    pub duration_s: f64,
    /// The event of an event segment (`s0` is then 0); absent on a random
    /// segment, so the keys of random courses do not move.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub event: Option<crate::experiment::events::EventP>,
}

/// The segments of course `name` of the experiment.
pub fn segments_of(exp: &Experiment, name: &str) -> Vec<SegmentP> {
    exp.courses
        .get(name)
        .map(|segs| {
            segs.iter()
                .map(|s| {
                    // Validated at load: an event segment resolves.
                    let event = crate::experiment::events::event_p(s).ok().flatten();
                    SegmentP {
                        s0: if event.is_some() { 0.0 } else { s.class_s0() },
                        iso: s.iso(),
                        speed_kmh: s.speed_kmh,
                        duration_s: s.duration_s,
                        event,
                    }
                })
                .collect()
        })
        .unwrap_or_default()
}

/// The validated course of random segments (an event course is composed
/// by `super::events`).
pub fn course(segs: &[SegmentP]) -> Result<Course, NodeError> {
    Ok(Course {
        segments: segs
            .iter()
            .map(|s| Segment::new(s.s0, s.speed_kmh, s.duration_s))
            .collect::<Result<_, _>>()?,
    })
}

/// A design `(ks, cs)` \[N/m, N·s/m\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignP {
    /// Stiffness \[N/m\].
    pub ks: f64,
    /// Damping \[N·s/m\].
    pub cs: f64,
}

impl DesignP {
    /// The validated domain value.
    pub fn suspension(&self) -> Result<Suspension, NodeError> {
        Ok(Suspension::new(self.ks, self.cs)?)
    }
}

/// The tag of a sprung mass in variants and input roles: `504.5kg`.
pub fn mass_tag(m: f64) -> String {
    format!("{m}kg")
}

/// Raw objective columns of `grid` and `pareto`, in the order of
/// `stages::objectives::NAMES`: comfort (m/s², weighted RMS sprung
/// acceleration), rattle (m, RMS suspension deflection), handling (m, RMS
/// tire deflection), natural frequency (Hz).
pub const OBJ_COLS: [&str; 4] = [
    "comfort_m_s2",
    "rattle_m",
    "handling_m",
    "natural_frequency_hz",
];

/// Normalised objective columns (dimensionless, 0 best … 1 worst except
/// natural frequency, where 1 is the highest).
pub const NORM_COLS: [&str; 4] = ["n_comfort", "n_rattle", "n_handling", "n_natural_frequency"];

/// Raw objectives of each row of a `grid` or `pareto` table.
pub fn objectives_of(t: &Table) -> Result<Vec<[f64; 4]>, NodeError> {
    let cols: Vec<&[f64]> = OBJ_COLS
        .iter()
        .map(|c| t.f64s(c))
        .collect::<Result<_, _>>()?;
    Ok((0..t.num_rows())
        .map(|i| [cols[0][i], cols[1][i], cols[2][i], cols[3][i]])
        .collect())
}

/// The dense grid of a `grid` table.
pub fn dense_from(t: &Table) -> Result<DenseGrid, NodeError> {
    Ok(DenseGrid {
        ks: t.f64s("ks")?.to_vec(),
        cs: t.f64s("cs")?.to_vec(),
        objectives: objectives_of(t)?,
    })
}

/// The extremes of an `extremes` table (Table 3-1).
pub fn extremes_from(t: &Table) -> Result<Extremes, NodeError> {
    let (obj, kind, val, ks, cs) = (
        t.strs("objective")?,
        t.strs("extreme")?,
        t.f64s("value")?,
        t.f64s("ks")?,
        t.f64s("cs")?,
    );
    let mut ex = Extremes {
        min: [0.0; 4],
        max: [0.0; 4],
        argmin: [(0.0, 0.0); 4],
        argmax: [(0.0, 0.0); 4],
    };
    let mut seen = [[false; 2]; 4];
    for i in 0..t.num_rows() {
        let j = objectives::NAMES
            .iter()
            .position(|n| *n == obj[i])
            .ok_or_else(|| NodeError::Other(format!("unknown objective {}", obj[i])))?;
        match kind[i].as_str() {
            "min" => {
                ex.min[j] = val[i];
                ex.argmin[j] = (ks[i], cs[i]);
                seen[j][0] = true;
            }
            "max" => {
                ex.max[j] = val[i];
                ex.argmax[j] = (ks[i], cs[i]);
                seen[j][1] = true;
            }
            other => {
                return Err(NodeError::Other(format!(
                    "extremes table: extreme {other:?} is neither min nor max"
                )));
            }
        }
    }
    if seen.iter().flatten().any(|s| !s) {
        return Err(NodeError::Other(
            "extremes table lacks a min or max of some objective".into(),
        ));
    }
    Ok(ex)
}

/// The controller's designs `[state 1 (D), 2 (C), 3 (B), 4 (A)]` from a
/// `selection` table (its mass-invariant rows, Table 3-6).
pub fn designs_from(t: &Table) -> Result<[Suspension; 4], NodeError> {
    let (scope, class, ks, cs) = (
        t.strs("scope")?,
        t.strs("class")?,
        t.f64s("ks")?,
        t.f64s("cs")?,
    );
    let mut d = [None; 4];
    for i in 0..t.num_rows() {
        if scope[i] != "all_masses" {
            continue;
        }
        let state = match class[i].as_str() {
            "D" => 0,
            "C" => 1,
            "B" => 2,
            "A" => 3,
            other => {
                return Err(NodeError::Other(format!(
                    "selection class {other:?} is not one of D, C, B, A"
                )));
            }
        };
        d[state] = Some(Suspension::new(ks[i], cs[i])?);
    }
    let get =
        |i: usize| d[i].ok_or_else(|| NodeError::Other("selection lacks a class design".into()));
    Ok([get(0)?, get(1)?, get(2)?, get(3)?])
}

/// The thresholds the controller uses, from a `thresholds` table (its
/// Table 3-8 rows, `used` column, three per state in boundary order).
pub fn thresholds_from(t: &Table) -> Result<Thresholds, NodeError> {
    let (tab, state, used) = (t.strs("table")?, t.i64s("state")?, t.f64s("used")?);
    let mut th = [[0.0; 3]; 4];
    let mut k = [0usize; 4];
    for i in 0..t.num_rows() {
        if tab[i] == "3-8" {
            let s = usize::try_from(state[i] - 1)
                .ok()
                .filter(|s| *s < 4)
                .ok_or_else(|| {
                    NodeError::Other(format!("thresholds table: state {} is not 1..4", state[i]))
                })?;
            if k[s] >= 3 {
                return Err(NodeError::Other(format!(
                    "thresholds table: more than three thresholds for state {}",
                    s + 1
                )));
            }
            th[s][k[s]] = used[i];
            k[s] += 1;
        }
    }
    if k != [3; 4] {
        return Err(NodeError::Other(
            "thresholds table: each state needs three thresholds".into(),
        ));
    }
    Ok(Thresholds::new(th)?)
}

/// An interval column read back as numbers: null cells ("not reported",
/// fewer than three seeds) as NaN, for renderers that test `is_finite`.
pub fn nan_for_null(col: &[Option<f64>]) -> Vec<f64> {
    col.iter().map(|x| x.unwrap_or(f64::NAN)).collect()
}

/// Rebuilds the profile of a `road` table (the inverse of the `road`
/// stage's run), checking that the table is one the stage wrote. Here, not
/// in `road`, because `events` reads it and `road` reads `events`.
pub fn profile_from_table(t: &Table) -> Result<stages::road::Profile, NodeError> {
    let bad = |m: &str| NodeError::Other(format!("road table: {m}"));
    let dt = t
        .f64s("dt_s")?
        .first()
        .copied()
        .filter(|d| d.is_finite() && *d > 0.0)
        .ok_or_else(|| bad("empty, or no positive step"))?;
    let (seg, k, a, th) = (
        t.i64s("segment")?,
        t.i64s("k")?,
        t.f64s("amplitude_m")?,
        t.f64s("phase_rad")?,
    );
    let (start, end) = (t.i64s("segment_start")?, t.i64s("segment_end")?);
    if seg.iter().chain(k).chain(start).chain(end).any(|&v| v < 0) {
        return Err(bad("negative index"));
    }
    let nseg = seg
        .iter()
        .max()
        .map(|m| *m as usize + 1)
        .ok_or_else(|| bad("no rows"))?;
    let n = *end.iter().max().unwrap_or(&0) as usize;
    if nseg > n.max(1) {
        return Err(bad("more segments than samples"));
    }
    let k_lo = *k.first().unwrap_or(&1) as usize;
    let mut amplitudes = vec![vec![]; nseg];
    let mut phases = vec![];
    let mut starts = vec![0usize; nseg + 1];
    for i in 0..seg.len() {
        let s = seg[i] as usize;
        amplitudes[s].push(a[i]);
        if s == 0 {
            phases.push(th[i]);
        }
        starts[s] = start[i] as usize;
        starts[s + 1] = end[i] as usize;
    }
    if amplitudes.iter().any(|v| v.len() != phases.len())
        || starts.windows(2).any(|w| w[0] > w[1])
        || starts[nseg] != n
        || n < 2
        || k_lo + phases.len() > n / 2 + 1
    {
        return Err(bad(
            "segments do not hold the same harmonics over increasing sample ranges",
        ));
    }
    let h = stages::road::Harmonics {
        df: 1.0 / (n as f64 * dt),
        n,
        k_lo,
        phases,
        amplitudes,
        offsets: vec![0.0; nseg],
    };
    Ok(stages::road::render(h, dt, starts))
}
