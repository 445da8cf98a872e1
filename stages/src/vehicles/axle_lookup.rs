//! The thesis' lookup-table controller on both axles of the half car.
//!
//! **Designs per axle** ([`select_designs`]). The thesis picks one `(ks, cs)`
//! per road class from its Pareto set with the Table 3-2 rules
//! ([`crate::select::Rule`]) over four normalised objectives: comfort,
//! rattle, handling, natural frequency. On the half car a candidate is one
//! design of the 4-D archive, `[ks_f, cs_f, ks_r, cs_r]`, with the
//! objectives of [`super::problems::HalfCarProblem`] (vibration total value
//! at the seat, worse-axle rattle, worse-axle dynamic load coefficient)
//! normalised by the given bounds (the problem's quasi-random bounds, no
//! dense grid existing in 4-D), and as fourth objective the mean of the two
//! axles' ride frequencies `f_i = sqrt(k_i/m_i)/(2π)` with
//! `k_i = ks kt/(ks + kt)` and `m_i` the axle's static share of the sprung
//! mass ([`super::halfcar::BodyModes`]), normalised between its values at
//! the box's lowest and highest `ks` on both axles. The suspension cap of a
//! rule is checked against the worse axle's RMS suspension deflection on
//! the cap road. Each class's pick gives both axles their design for that
//! state: the front axle's state `i` applies `(ks_f, cs_f)` of the class-`i`
//! pick, the rear's `(ks_r, cs_r)`; the axles switch independently, so the
//! car may run the front of one pick and the rear of another.
//!
//! **Thresholds per axle** ([`axle_thresholds`]). As
//! [`crate::thresholds::derive`] for the quarter car: per state and boundary
//! the RMS unsprung acceleration of that axle, frequency domain over the
//! band, with both axles in that state's design, on the boundary road
//! ([`crate::thresholds::boundary_roughness`]) at the reference speed, the
//! rear input delayed by `L/v` ([`super::halfcar::HalfCarGrid`]).
//!
//! **Classification** ([`Classification`]):
//!
//! - `once`: one [`crate::controller::LookupTable`] reads the front wheel's unsprung
//!   acceleration with the front thresholds; the front axle takes its state
//!   at once, the rear axle takes the state the front had when it was where
//!   the rear is now, a wheelbase back in distance (`s_j <= s_k − L`, `s`
//!   the distance driven; before the rear reaches the start, the initial
//!   state). The rear is thus switched with a preview of `L/v` (0.10 s at
//!   100 km/h on a 2.8 m wheelbase): it meets the road the classifier
//!   judged.
//! - `per_axle`: one [`crate::controller::LookupTable`] per axle, each on its own wheel's
//!   unsprung acceleration with its own thresholds.
//!
//! **Simulation** ([`simulate`]): the exact first-order-hold
//! discretisation of [`super::mdof`] for each pair of axle states in use
//! (at most 16, built on first use), switched between steps; the state
//! `[q; q']` carries over a switch (positions and velocities are
//! continuous). The run starts from the stationary state of the initial
//! designs. At each controller sample (every `round(1/(rate·dt))` steps)
//! the controllers see the unsprung accelerations of that sample, and the
//! state they return applies from that step on, as
//! [`crate::laws::LookupTableLaw`] does for the quarter car.
//!
//! **Metrics per part** ([`part_metrics`], [`LOOKUP_METRICS`]): the
//! ISO 2631-1 `Wk` (seat, vertical) and `We` (pitch) filters run over the
//! whole course from rest and are cut into parts; per part the RMS of the
//! seat `Wk`, the pitch `We`, their vibration total value
//! ([`super::weighting::vibration_total_value`]), bounce and pitch
//! accelerations, per axle the RMS suspension deflection, dynamic load
//! coefficient (`kt · RMS(tyre deflection) / static wheel load`) and
//! unsprung acceleration; and the controller's behaviour: switches per
//! axle (state changes between consecutive samples of the part), the
//! share of samples on which the axles' states disagree, and per axle the
//! share of samples in the class state of the segment's road
//! ([`crate::evaluation::class_state`]).

use super::car_plant::HalfCarPlant;
use super::corners::{self, Classify, CornerLaws, car_laws, plant_for};
use super::halfcar::{HalfCar, HalfCarGrid, HalfCarHistory, check_tracks, simulate as passive};
use super::track::Track;
use super::weighting::{WeFilter, vibration_total_value};
use crate::controller::{LookupSettings, Thresholds};
use crate::error::ModelError;
use crate::hardware::Hardware;
use crate::iso2631::WkFilter;
use crate::laws::{LawSpec, LookupParts};
use crate::plant::Command;
use crate::road::{Band, RoadInput};
use crate::select::{Rule, pick};
use crate::thresholds::{Placement, boundary_roughness};
use crate::vehicle::Suspension;
use serde::{Deserialize, Serialize};

/// How the road is classified (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Classification {
    /// No controller: the car's own (passive) suspensions.
    Passive,
    /// One classifier on the front wheel; the rear follows a wheelbase later.
    Once,
    /// One classifier per axle.
    PerAxle,
    /// Classified `once`; the rear damper a clipped LQR of the rear corner
    /// without preview ([`super::preview`]).
    RearLqr,
    /// Classified `once`; the rear damper the clipped LQR with the front
    /// axle's road as preview ([`super::preview`]).
    Preview,
}

impl Classification {
    /// The `controller` column value.
    pub fn name(self) -> &'static str {
        match self {
            Classification::Passive => "passive",
            Classification::Once => "once",
            Classification::PerAxle => "per_axle",
            Classification::RearLqr => "rear_lqr",
            Classification::Preview => "preview",
        }
    }
}

/// The designs of the four controller states per axle; index 0 is state 1
/// (the class D design), index 3 state 4 (class A).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AxleDesigns {
    /// Front axle, per wheel.
    pub front: [Suspension; 4],
    /// Rear axle, per wheel.
    pub rear: [Suspension; 4],
}

fn susp(ks: f64, cs: f64) -> Result<Suspension, ModelError> {
    Suspension::new(ks, cs)
}

/// The per-axle designs of the states D, C, B, A picked by `rules` (D
/// first) from `archive` (designs `[ks_f, cs_f, ks_r, cs_r]` with their
/// objectives `[comfort, rattle, handling]`), module doc. `bounds` are the
/// objectives' `(min, max)`, `ks_box` the box's stiffness range \[N/m\],
/// `cap_grid` the road of the rules' suspension cap. Returns the picked
/// archive index per state and the designs.
pub fn select_designs(
    base: &HalfCar,
    archive: &[([f64; 4], [f64; 3])],
    bounds: ([f64; 3], [f64; 3]),
    ks_box: (f64, f64),
    cap_grid: &HalfCarGrid,
    rules: &[Rule],
) -> Result<([usize; 4], AxleDesigns), ModelError> {
    if archive.is_empty() || rules.len() != 4 {
        return Err(ModelError {
            quantity: "selection input",
            symbol: "archive",
            value: archive.len() as f64,
            unit: "designs",
            allowed: "a non-empty archive and four rules (D, C, B, A)".into(),
        });
    }
    let ride = |x: &[f64; 4]| -> Result<f64, ModelError> {
        let m = base
            .with_suspensions(susp(x[0], x[1])?, susp(x[2], x[3])?)
            .body_modes();
        Ok(0.5 * (m.front_ride_hz + m.rear_ride_hz))
    };
    let cs = base.front().suspension.cs();
    let f_lo = ride(&[ks_box.0, cs, ks_box.0, cs])?;
    let f_hi = ride(&[ks_box.1, cs, ks_box.1, cs])?;
    let norm = |v: f64, lo: f64, hi: f64| if hi > lo { (v - lo) / (hi - lo) } else { 0.0 };
    let mut n = Vec::with_capacity(archive.len());
    let mut cap = Vec::with_capacity(archive.len());
    for (x, f) in archive {
        n.push([
            norm(f[0], bounds.0[0], bounds.1[0]),
            norm(f[1], bounds.0[1], bounds.1[1]),
            norm(f[2], bounds.0[2], bounds.1[2]),
            norm(ride(x)?, f_lo, f_hi),
        ]);
        let m = cap_grid.evaluate(&base.with_suspensions(susp(x[0], x[1])?, susp(x[2], x[3])?));
        cap.push(
            m.front
                .suspension_deflection_rms
                .max(m.rear.suspension_deflection_rms),
        );
    }
    let mut idx = [0usize; 4];
    let mut front = [base.front().suspension; 4];
    let mut rear = [base.rear().suspension; 4];
    for (s, rule) in rules.iter().enumerate() {
        let i = pick(rule, &n, &cap).ok_or_else(|| ModelError {
            quantity: "suspension cap of a selection rule",
            symbol: "max_suspension_rms_m",
            value: rule.max_suspension_rms_m.unwrap_or(f64::NAN),
            unit: "m",
            allowed: format!(
                "above the smallest worse-axle RMS suspension deflection of the archive, {:.4} m",
                cap.iter().copied().fold(f64::INFINITY, f64::min)
            ),
        })?;
        let x = archive[i].0;
        idx[s] = i;
        front[s] = susp(x[0], x[1])?;
        rear[s] = susp(x[2], x[3])?;
    }
    Ok((idx, AxleDesigns { front, rear }))
}

/// Thresholds of one axle \[m/s²\], `t[state-1] = [C↔D, B↔C, A↔B]`.
pub type StateThresholds = [[f64; 3]; 4];

/// Per-axle thresholds \[m/s²\] `(front, rear)`, `t[state-1] = [C↔D, B↔C,
/// A↔B]` (module doc), at `speed` \[m/s\] over `band` with `nodes`
/// quadrature nodes.
pub fn axle_thresholds(
    base: &HalfCar,
    designs: &AxleDesigns,
    placement: Placement,
    speed: f64,
    band: Band,
    nodes: usize,
) -> Result<(StateThresholds, StateThresholds), ModelError> {
    let s = boundary_roughness(placement);
    let grids = s
        .iter()
        .map(|&s0| HalfCarGrid::new(RoadInput::new(s0, speed)?, band, nodes, base.wheelbase()))
        .collect::<Result<Vec<_>, _>>()?;
    let (mut f, mut r) = ([[0.0; 3]; 4], [[0.0; 3]; 4]);
    for i in 0..4 {
        let car = base.with_suspensions(designs.front[i], designs.rear[i]);
        for (b, g) in grids.iter().enumerate() {
            let m = g.evaluate(&car);
            f[i][b] = m.front.unsprung_accel_rms;
            r[i][b] = m.rear.unsprung_accel_rms;
        }
    }
    Ok((f, r))
}

/// One switched run: the histories and, per sample, each axle's state
/// (1..=4; 0 throughout for the passive car).
#[derive(Debug, Clone)]
pub struct LookupRun {
    /// The histories.
    pub history: HalfCarHistory,
    /// Front axle state per sample.
    pub front_state: Vec<u8>,
    /// Rear axle state per sample.
    pub rear_state: Vec<u8>,
    /// Rear damper coefficient commanded per sample \[N·s/m\] (the rear
    /// laws of [`super::preview`]; empty otherwise).
    pub rear_damping: Vec<f64>,
}

/// The controller of a run: settings, per-axle thresholds, designs.
#[derive(Debug, Clone, Copy)]
pub struct AxleLookup {
    /// The lookup table's settings (Appendix C by default).
    pub settings: LookupSettings,
    /// Front thresholds.
    pub front: Thresholds,
    /// Rear thresholds.
    pub rear: Thresholds,
    /// Designs per state.
    pub designs: AxleDesigns,
}

/// Refuses an empty list of segment speeds \[m/s\].
pub(crate) fn check_speeds(speeds: &[f64]) -> Result<(), ModelError> {
    if speeds.is_empty() {
        return Err(ModelError {
            quantity: "number of segment speeds",
            symbol: "speeds",
            value: 0.0,
            unit: "",
            allowed: "one per segment".into(),
        });
    }
    Ok(())
}

/// Distance driven \[m\] at every sample of a track with segment speeds
/// `speeds` \[m/s\] (speed of a segment held over its steps, as
/// [`Track::delayed`]).
pub(crate) fn distances(track: &Track, speeds: &[f64]) -> Vec<f64> {
    let n = track.steps();
    let segments = track.segment_starts.len().saturating_sub(1);
    let mut s = Vec::with_capacity(n + 1);
    s.push(0.0);
    let mut seg = 0;
    for k in 0..n {
        while seg + 1 < segments && k >= track.segment_starts[seg + 1] {
            seg += 1;
        }
        s.push(s[k] + speeds[seg.min(speeds.len() - 1)] * track.dt);
    }
    s
}

/// Simulates `car` over the `front` and `rear` tracks (one time grid, the
/// rear a wheelbase later, segment speeds `speeds` \[m/s\]) under the
/// lookup table classified as `mode` (module doc), on the corner loop
/// ([`crate::vehicles::corners::run`] with the half car's [`crate::vehicles::car_plant::CarPlant`]). `Passive`
/// runs the car's own suspensions ([`super::halfcar::simulate`]) and
/// ignores `lookup`.
pub fn simulate(
    car: &HalfCar,
    lookup: &AxleLookup,
    mode: Classification,
    front: &Track,
    rear: &Track,
    speeds: &[f64],
) -> Result<LookupRun, ModelError> {
    if mode == Classification::Passive {
        let history = passive(car, front, rear)?;
        let n = history.bounce.len();
        return Ok(LookupRun {
            history,
            front_state: vec![0; n],
            rear_state: vec![0; n],
            rear_damping: vec![],
        });
    }
    if matches!(mode, Classification::RearLqr | Classification::Preview) {
        return Err(ModelError {
            quantity: "classification",
            symbol: "mode",
            value: f64::NAN,
            unit: "",
            allowed: "passive, once or per_axle (the rear laws run in vehicles::preview::simulate)"
                .into(),
        });
    }
    let dt = check_tracks(&[front, rear])?;
    check_speeds(speeds)?;
    let d = &lookup.designs;
    let parts =
        [(lookup.front, d.front), (lookup.rear, d.rear)].map(|(thresholds, designs)| LookupParts {
            settings: lookup.settings,
            thresholds,
            designs,
        });
    let classify = if mode == Classification::Once {
        Classify::Once
    } else {
        Classify::PerCorner
    };
    let distance = (mode == Classification::Once).then(|| distances(front, speeds));
    let mut laws = car_laws(car, &LawSpec::LookupTable, Some(&parts), classify, distance)?;
    run_half_car(car, &mut laws, front, rear, dt, false)
}

/// Runs `laws` on the half car `car` over `front` and `rear` (step `dt`
/// \[s\]) through the corner loop with ideal hardware, and records the
/// histories, each axle's state per sample (design + 1) and, with
/// `rear_damping`, the rear coefficient commanded per sample \[N·s/m\].
pub(crate) fn run_half_car<L: CornerLaws<2>>(
    car: &HalfCar,
    laws: &mut L,
    front: &Track,
    rear: &Track,
    dt: f64,
    rear_damping: bool,
) -> Result<LookupRun, ModelError> {
    let mut plant: HalfCarPlant = plant_for(*car, laws, dt)?;
    let n = front.steps();
    let (a, b, xs) = (car.a(), car.b(), car.seat_x());
    let mut out = LookupRun {
        history: HalfCarHistory {
            dt,
            ..Default::default()
        },
        front_state: Vec::with_capacity(n),
        rear_state: Vec::with_capacity(n),
        rear_damping: Vec::with_capacity(if rear_damping { n } else { 0 }),
    };
    corners::run(
        &mut plant,
        [front, rear],
        laws,
        &Hardware::IDEAL,
        |_, s, u| {
            out.history.push(&s.x, &s.acc, &s.road, a, b, xs);
            out.front_state.push(u[0].design() as u8 + 1);
            out.rear_state.push(u[1].design() as u8 + 1);
            if rear_damping {
                out.rear_damping.push(match u[1] {
                    Command::Damping { c, .. } => c,
                    _ => f64::NAN,
                });
            }
        },
    )?;
    Ok(out)
}

/// Metrics of [`part_metrics`], in row order within a part, with units.
pub const LOOKUP_METRICS: [(&str, &str); 17] = [
    ("seat_accel_wk_rms", "m/s²"),
    ("pitch_accel_we_rms", "rad/s²"),
    ("vibration_total_value", "m/s²"),
    ("bounce_accel_rms", "m/s²"),
    ("pitch_accel_rms", "rad/s²"),
    ("front_suspension_deflection_rms", "m"),
    ("rear_suspension_deflection_rms", "m"),
    ("front_dynamic_load_coefficient", "dimensionless"),
    ("rear_dynamic_load_coefficient", "dimensionless"),
    ("front_unsprung_accel_rms", "m/s²"),
    ("rear_unsprung_accel_rms", "m/s²"),
    ("front_switches", "count"),
    ("rear_switches", "count"),
    ("axle_disagreement_share", "fraction"),
    ("front_class_state_share", "fraction"),
    ("rear_class_state_share", "fraction"),
    ("rear_lag_samples", "samples"),
];

fn rms(x: &[f64]) -> f64 {
    crate::sim::rms(x)
}

/// The [`LOOKUP_METRICS`] of `run` on `car` over parts `[start, end)`,
/// where `class_state[k]` is the class state of sample `k`'s segment.
/// `rear_lag_samples` is the mean, over the front axle's switches in the
/// part, of the samples until the rear axle first holds the same state
/// (NaN without front switches; 0 when the rear switches first).
pub fn part_metrics(
    car: &HalfCar,
    run: &LookupRun,
    parts: &[(usize, usize)],
    class_state: &[u8],
) -> Vec<[f64; 17]> {
    let h = &run.history;
    let seat_wk = WkFilter::apply(h.dt, &h.seat_accel);
    let pitch_we = WeFilter::apply(h.dt, &h.pitch_accel);
    let (lf, lr) = car.static_wheel_loads();
    let (ktf, ktr) = (car.front().wheel.kt(), car.rear().wheel.kt());
    let (fs, rs) = (&run.front_state, &run.rear_state);
    parts
        .iter()
        .map(|&(s, e)| {
            let e = e.min(h.bounce.len());
            let len = (e - s).max(1) as f64;
            let swk = rms(&seat_wk[s..e]);
            let pwe = rms(&pitch_we[s..e]);
            let switches = |st: &[u8]| (s + 1..e).filter(|&k| st[k] != st[k - 1]).count() as f64;
            let share = |f: &dyn Fn(usize) -> bool| (s..e).filter(|&k| f(k)).count() as f64 / len;
            let mut lags = vec![];
            for k in s.max(1)..e {
                if fs[k] != fs[k - 1] {
                    let target = fs[k];
                    let lag = (k..rs.len()).find(|&i| rs[i] == target).map(|i| i - k);
                    if let Some(l) = lag {
                        lags.push(l as f64);
                    }
                }
            }
            let lag = if lags.is_empty() {
                f64::NAN
            } else {
                lags.iter().sum::<f64>() / lags.len() as f64
            };
            [
                swk,
                pwe,
                vibration_total_value(swk, pwe, 0.0),
                rms(&h.bounce_accel[s..e]),
                rms(&h.pitch_accel[s..e]),
                rms(&h.front.suspension_deflection[s..e]),
                rms(&h.rear.suspension_deflection[s..e]),
                ktf * rms(&h.front.tire_deflection[s..e]) / lf,
                ktr * rms(&h.rear.tire_deflection[s..e]) / lr,
                rms(&h.front.unsprung_accel[s..e]),
                rms(&h.rear.unsprung_accel[s..e]),
                switches(fs),
                switches(rs),
                share(&|k| fs[k] != rs[k]),
                share(&|k| fs[k] == class_state[k]),
                share(&|k| rs[k] == class_state[k]),
                lag,
            ]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::laws::testkit::switching_thresholds as thesis_thresholds;
    use crate::road::{Course, Segment};
    use crate::vehicles::halfcar::tracks;

    fn road(s0: f64, v_kmh: f64, t: f64, seed: u64) -> (Track, Track, Vec<f64>) {
        let course = Course {
            segments: vec![Segment::new(s0, v_kmh, t).unwrap()],
        };
        let (f, r) = tracks(&course, 1e-3, Band::THESIS, seed, 2.8).unwrap();
        (f, r, vec![v_kmh / 3.6])
    }

    /// With the same design in every state the switching changes nothing:
    /// the `once` and `per_axle` runs equal the passive simulator (a
    /// different stepping loop) within 1e-9 of each signal's RMS at every
    /// sample.
    #[test]
    fn equal_designs_reproduce_the_passive_car() {
        let car = HalfCar::suv();
        let p = car.front().suspension;
        let lookup = AxleLookup {
            settings: LookupSettings::default(),
            front: thesis_thresholds(),
            rear: thesis_thresholds(),
            designs: AxleDesigns {
                front: [p; 4],
                rear: [p; 4],
            },
        };
        let (f, r, v) = road(256e-6, 100.0, 20.0, 3);
        let base = simulate(&car, &lookup, Classification::Passive, &f, &r, &v).unwrap();
        for mode in [Classification::Once, Classification::PerAxle] {
            let run = simulate(&car, &lookup, mode, &f, &r, &v).unwrap();
            let (a, b) = (&run.history, &base.history);
            assert_eq!(a.bounce.len(), b.bounce.len());
            for (x, y) in [
                (&a.seat_accel, &b.seat_accel),
                (&a.pitch_accel, &b.pitch_accel),
                (
                    &a.front.suspension_deflection,
                    &b.front.suspension_deflection,
                ),
                (&a.rear.tire_deflection, &b.rear.tire_deflection),
                (&a.rear.unsprung_accel, &b.rear.unsprung_accel),
            ] {
                let scale = rms(y);
                for k in 0..x.len() {
                    assert!((x[k] - y[k]).abs() < 1e-9 * scale, "{mode:?} sample {k}");
                }
            }
        }
    }

    /// `once`: the rear state is the front state a wheelbase later. At
    /// 50 km/h on 2.8 m the delay is 2.8/13.889 = 0.2016 s, 201.6 samples
    /// at 1 ms: every front switch reaches the rear 201 or 202 samples
    /// later (distances accumulate in floating point), and the two axles
    /// disagree on exactly those samples.
    #[test]
    fn once_delays_the_rear_by_the_wheelbase() {
        let car = HalfCar::suv();
        let p = car.front().suspension;
        let soft = Suspension::new(17600.0, 1500.0).unwrap();
        // Low thresholds on a rough road: the front goes to state 1 (D).
        let t = Thresholds::new([[0.3, 0.2, 0.1]; 4]).unwrap();
        let lookup = AxleLookup {
            settings: LookupSettings::default(),
            front: t,
            rear: t,
            designs: AxleDesigns {
                front: [p, soft, p, soft],
                rear: [p, soft, p, soft],
            },
        };
        let (f, r, v) = road(256e-6, 50.0, 30.0, 5);
        let run = simulate(&car, &lookup, Classification::Once, &f, &r, &v).unwrap();
        let (fs, rs) = (&run.front_state, &run.rear_state);
        let k = (1..fs.len())
            .find(|&k| fs[k] != fs[k - 1])
            .expect("a switch");
        assert_eq!(fs[k], 1);
        let lag = (k..rs.len()).find(|&i| rs[i] == 1).unwrap() - k;
        assert!(lag == 201 || lag == 202, "lag {lag}");
        let m = part_metrics(&car, &run, &[(0, fs.len())], &vec![1; fs.len()]);
        let disagree = m[0][13] * fs.len() as f64;
        assert!((disagree - lag as f64).abs() < 0.5, "{disagree}");
        assert!((m[0][16] - lag as f64).abs() < 1e-12);
        assert_eq!(m[0][11], 1.0);
        assert_eq!(m[0][12], 1.0);
    }

    /// Decoupled case (`I_y = m a b`): each axle's thresholds equal the
    /// quarter-car thresholds ([`crate::thresholds::derive`], an
    /// independent code path) of the axle's static sprung share, within
    /// 1e-9 relative.
    #[test]
    fn thresholds_of_the_decoupled_car_are_the_quarter_cars() {
        let base = HalfCar::suv();
        let car = base
            .with_pitch_inertia(base.ms() * base.a() * base.b())
            .unwrap();
        let d = |ks, cs| Suspension::new(ks, cs).unwrap();
        let designs = AxleDesigns {
            front: [d(20e3, 4e3), d(24e3, 3e3), d(28e3, 2e3), d(34e3, 1.6e3)],
            rear: [
                d(19e3, 4.2e3),
                d(26e3, 2.5e3),
                d(30e3, 2.2e3),
                d(33e3, 1.8e3),
            ],
        };
        let v = 100.0 / 3.6;
        let (f, r) =
            axle_thresholds(&car, &designs, Placement::ClassBound, v, Band::THESIS, 2048).unwrap();
        let (mf, mr) = car.sprung_shares();
        let w = car.front().wheel;
        let qf = crate::vehicle::Vehicle::new(mf, w.mus(), w.kt()).unwrap();
        let qr = crate::vehicle::Vehicle::new(mr, w.mus(), w.kt()).unwrap();
        let tf =
            crate::thresholds::derive(&qf, &designs.front, Placement::ClassBound, v, Band::THESIS);
        let tr =
            crate::thresholds::derive(&qr, &designs.rear, Placement::ClassBound, v, Band::THESIS);
        for i in 0..4 {
            for b in 0..3 {
                assert!((f[i][b] / tf[i][b] - 1.0).abs() < 1e-9, "front {i} {b}");
                assert!((r[i][b] / tr[i][b] - 1.0).abs() < 1e-9, "rear {i} {b}");
            }
        }
    }

    /// Selection on a hand-made archive: with bounds [0, 1] the objectives
    /// are their own normalised values. Rule A (max comfort value, min
    /// rattle, max natural frequency) picks the stiff, rattle-free design
    /// 2; rule D with its 0.03 m cap and the Chebyshev min of comfort and
    /// handling picks design 0 (both 0.1) over design 1 (comfort 0, handling
    /// 0.9).
    #[test]
    fn selection_follows_the_rules() {
        let car = HalfCar::suv();
        let grid = HalfCarGrid::new(
            RoadInput::new(256e-6, 100.0 / 3.6).unwrap(),
            Band::THESIS,
            512,
            car.wheelbase(),
        )
        .unwrap();
        let archive = [
            ([20000.0, 3000.0, 21000.0, 3100.0], [0.1, 0.5, 0.1]),
            ([18000.0, 3500.0, 18000.0, 3500.0], [0.0, 0.5, 0.9]),
            ([35000.0, 4400.0, 35000.0, 4400.0], [1.0, 0.0, 0.5]),
        ];
        let (idx, d) = select_designs(
            &car,
            &archive,
            ([0.0; 3], [1.0; 3]),
            (17600.0, 35200.0),
            &grid,
            &Rule::thesis(),
        )
        .unwrap();
        assert_eq!(idx[0], 0);
        assert_eq!(idx[3], 2);
        assert_eq!(d.front[0].ks(), 20000.0);
        assert_eq!(d.rear[0].ks(), 21000.0);
        assert_eq!(d.rear[3].cs(), 4400.0);
    }
}
