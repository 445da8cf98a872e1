//! A fast damper law on the half car's rear axle: a clipped LQR of the rear
//! corner with the front axle's measured road as preview of the road the
//! rear wheel meets a wheelbase later. [`PreviewLaws`] runs it on any car
//! with corners behind others (on the full car each rear wheel previews
//! from the front wheel on its side); the formulas below are the half
//! car's, each rear corner of a full car being its own such corner.
//!
//! **Rear corner.** The law is designed on the rear corner as a quarter car
//! ([`crate::laws::clipped_lqr`]): sprung mass the rear's static share
//! `m_r = ms a/L` ([`HalfCar::sprung_shares`]), the rear wheel, the rear
//! spring `ks_r` of the rear axle's current lookup-table state, the
//! damper's minimum `c_min` always present and a controllable force `u`
//! acting like the damper force. State `x = [z_def, ż_s, y, ż_us]` (stroke
//! at the rear, body velocity at the rear point `ż + b θ̇`, tyre deflection
//! `y = z_ur − r_r`, rear wheel velocity), road velocity `w = ṙ_r` as the
//! disturbance:
//!
//! ```text
//! ẋ = A x + B u + E w,   E = [0, 0, −1, 0]ᵀ
//! J = ∫ oᵀ W o + R u² dt,   o = [z̈_s, y, z_def] = C x + D u
//! ```
//!
//! with `A, B, C, D` of [`crate::laws::clipped_lqr`]; the cross term is
//! removed as there (`R̃ = R + DᵀWD`, `N = CᵀWD`) and `P` is the
//! stabilising Riccati solution ([`crate::riccati::care`]),
//! `K = R̃⁻¹(BᵀP + Nᵀ)`, `A_c = A − B K`.
//!
//! **Preview.** With `w` known over `[t, t + T]` (and of zero mean beyond,
//! white road velocity), the optimal control adds to `−K x` the
//! feedforward (Tomizuka, "Optimum linear preview control with
//! application to vehicle suspension — revisited", J. Dyn. Sys. Meas.
//! Control 98(3), 1976, 309–315; Hać, "Optimal linear preview control of
//! active vehicle suspension", Vehicle System Dynamics 21(3), 1992,
//! 167–195; Hać & Youn, "Optimal semi-active suspension with preview based
//! on a quarter car model", J. Vib. Acoust. 114, 1992, 84–92, and their
//! half-car wheelbase preview, Vehicle System Dynamics 22, 1993):
//!
//! ```text
//! u_ff(t) = −R̃⁻¹ Bᵀ ∫_0^T exp(A_cᵀ σ) P E ṙ(t + σ) dσ
//! ```
//!
//! (costate `λ = 2(P x + g)`, `−ġ = A_cᵀ g + P E w`; the cross term
//! cancels through the Riccati equation). On the half car the front wheel
//! has been over the rear wheel's next wheelbase `L` of road, so the
//! preview is the distance `L`, `T = L/v`. In distance, with the `n_p`
//! previewed points `d_j = s_r + j L/n_p` (`s_r` the rear wheel's distance
//! driven) and `ṙ dσ = dr`:
//!
//! ```text
//! u_ff ≈ Σ_{j<n_p} w_j (r(d_{j+1}) − r(d_j)),   w_j = −R̃⁻¹ Bᵀ exp(A_cᵀ σ_j) P E,
//! σ_j = (j + ½) (L/n_p)/v
//! ```
//!
//! (midpoint rule per stretch), so a change of speed only changes the
//! weights `w_j` (kept per segment speed and rear spring); the road samples
//! are taken in distance, as the `once` classification does
//! ([`super::axle_lookup`]). `r(d)` is the front road interpolated linearly
//! in distance between the front's samples up to now (the interpolation of
//! [`super::track::Track::delayed`], so at `d_0 = s_r` it is the rear
//! wheel's road); before the start (`d < 0`, not measured) it is the first
//! sample, so unmeasured stretches add nothing.
//!
//! **Measured front road.** Ideal: the front wheel's absolute position
//! minus its tyre deflection, `r_f = z_uf − (z_uf − r_f)`, which needs an
//! absolute wheel-position reference (a double-integrated front wheel
//! accelerometer with a drift filter, or a body accelerometer with the
//! front stroke sensor) and a tyre-deflection sensor or observer; the law
//! takes the front track's value. The rear corner's state is also ideal
//! (stroke, body and wheel velocities, tyre deflection: the clipped LQR's
//! ideal case).
//!
//! **Law** (every simulation step, a fast law): `F = c_min ż_def − K x +
//! u_ff` formed as the clipped LQR does (`F = Σ k̃_i x_i + u_ff`,
//! `k̃ = −[k0, k1 − c_min, k2, k3 + c_min]`), `c = clip(F/ż_def)` where
//! `F·ż_def > 0`, else `c_min` ([`DamperRange::realise`]). With
//! `u_ff = 0` (`preview: false`, the no-preview twin) it is the plain
//! [`ClippedLqr`] of the rear corner. The front axle and the rear spring
//! follow the lookup table classified `once`
//! ([`super::axle_lookup::Classification::Once`]); the rear damper is the
//! law's.
//!
//! **Force-input path** (the half car's plant, [`super::car_plant`], run by
//! the corner loop, [`super::corners`], with [`PreviewLaws`]). The half car
//! is discretised exactly at the rear damper's minimum ([`super::mdof::Mdof::discretise`]); the rest
//! of the rear damper force `F̄ = (c − c_min)·ż_def` enters as a force
//! held over the step, generalised force `g_F = [−1, −b, 0, 1]` per newton
//! (body pulled down at the rear point, wheel up, in extension):
//!
//! ```text
//! x⁺ = Φ(c_min) x + Γ1 r[k] + Γ2 (r[k+1] − r[k]) + Γ_F F̄
//! Γ_F = ∫_0^h exp(A s) ds · [0; M⁻¹ g_F]     ([`super::mdof::Mdof::force_column`])
//! ```
//!
//! As the quarter car's plant ([`crate::plant`]) the value held is the
//! force at the step's midpoint, the stroke rate predicted from the
//! accelerations at the start of the step with `c` in force,
//! `F̄ = (c − c_min)(ż_def + (h/2) z̈_def)`, which makes the path second
//! order in `h` (test: halving `h` divides the error by about 4). With
//! `F̄ ≡ 0` it is the passive half car with the rear damper at `c_min`. The
//! accelerations reported at sample `k` carry the coefficient in force over
//! the step that ended there (as the plant's signals do).

use super::axle_lookup::{AxleLookup, LookupRun, check_speeds, distances, run_half_car};
use super::car_plant::CornerModel;
use super::corners::{ClassifyOnce, CornerLaws};
use super::halfcar::{HalfCar, check_tracks};
use super::track::Track;
use crate::controller::LookupTable;
use crate::error::ModelError;
use crate::hardware::Measured;
use crate::laws::clipped_lqr::{LqrWeights, active_model, lqr_gain};
use crate::laws::{ClippedLqr, DamperRange, LookupTableLaw};
use crate::plant::Command;
use crate::riccati::care;
use crate::vehicle::{Suspension, Vehicle};
use nalgebra::{DMatrix, Matrix4, Vector4};
use serde::{Deserialize, Serialize};

/// The rear law's settings (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RearLqr {
    /// LQR cost weights of the rear corner.
    pub weights: LqrWeights,
    /// Rear damper range \[N·s/m\].
    pub range: DamperRange,
    /// Whether the feedforward over the previewed road is applied.
    pub preview: bool,
    /// Number of previewed stretches `n_p` over the wheelbase (>= 1).
    pub preview_points: usize,
}

/// The clipped LQR of one rear corner with its preview feedforward
/// (module doc).
#[derive(Debug, Clone)]
pub struct CornerLqr {
    gain: [f64; 4],
    force_gain: [f64; 4],
    range: DamperRange,
    /// `A_cᵀ`.
    act: Matrix4<f64>,
    /// `P E`.
    pe: Vector4<f64>,
    /// `R̃⁻¹ Bᵀ`.
    rb: Vector4<f64>,
}

impl CornerLqr {
    /// The corner `vehicle` (its sprung share, wheel mass, tyre) with
    /// spring `ks` \[N/m\], damper `range` and `weights` (validated).
    pub fn new(
        vehicle: Vehicle,
        ks: f64,
        range: DamperRange,
        weights: LqrWeights,
    ) -> Result<Self, ModelError> {
        let c0 = range.c_min();
        let gain = lqr_gain(&vehicle, ks, c0, &weights)?;
        let [a, b, c, d] = active_model(&vehicle, ks, c0);
        let w = DMatrix::from_fn(3, 3, |i, j| weights.q[i][j]);
        let q = c.transpose() * &w * &c;
        let n = c.transpose() * &w * &d;
        let rt = weights.r + (d.transpose() * &w * &d)[(0, 0)];
        let a_t = &a - &b * n.transpose() / rt;
        let q_t = &q - &n * n.transpose() / rt;
        let q_t = (&q_t + q_t.transpose()) * 0.5;
        let p = care(&a_t, &b, &q_t, &DMatrix::from_element(1, 1, rt))?;
        let k = DMatrix::from_row_slice(1, 4, &gain);
        let ac = &a - &b * &k;
        Ok(Self {
            gain,
            force_gain: [-gain[0], c0 - gain[1], -gain[2], -(gain[3] + c0)],
            range,
            act: Matrix4::from_fn(|i, j| ac[(j, i)]),
            // E = [0, 0, -1, 0]: P E is minus P's third column.
            pe: Vector4::from_fn(|i, _| -p[(i, 2)]),
            rb: Vector4::from_fn(|i, _| b[(i, 0)] / rt),
        })
    }

    /// The state-feedback gain `K` (as [`ClippedLqr::gain`]).
    pub fn gain(&self) -> [f64; 4] {
        self.gain
    }

    /// The feedforward weights `w_j` \[N/m\] of `n` stretches over the
    /// preview time `horizon` \[s\] (module doc): `w_j = −R̃⁻¹ Bᵀ
    /// exp(A_cᵀ σ_j) P E`, `σ_j = (j + ½) horizon/n`.
    pub fn preview_weights(&self, horizon: f64, n: usize) -> Vec<f64> {
        let h = horizon / n.max(1) as f64;
        let full = (self.act * h).exp();
        let mut v = (self.act * (0.5 * h)).exp() * self.pe;
        (0..n)
            .map(|_| {
                let w = -self.rb.dot(&v);
                v = full * v;
                w
            })
            .collect()
    }

    /// The commanded coefficient \[N·s/m\] for the corner state `x =
    /// [z_def, ż_s, y, ż_us]`, stroke rate `zd` \[m/s\] and feedforward
    /// force `ff` \[N\] (module doc; the sum is grouped as
    /// [`ClippedLqr`]'s).
    #[inline]
    pub fn command(&self, x: [f64; 4], zd: f64, ff: f64) -> f64 {
        let k = &self.force_gain;
        let f = (k[0] * x[0] + k[1] * x[1]) + (k[2] * x[2] + k[3] * x[3]) + ff;
        self.range.realise(f, zd)
    }
}

/// The front road `r(d)` \[m\] at distance `d` \[m\] from the samples
/// `elev[0..=upto]` at distances `dist[0..=upto]` (module doc: linear in
/// distance as [`Track::delayed`]; `elev[0]` before the start). Reads no
/// sample after `upto`.
pub fn road_at(dist: &[f64], elev: &[f64], upto: usize, d: f64) -> f64 {
    if d < 0.0 {
        return elev[0];
    }
    let j = dist[..=upto].partition_point(|&s| s <= d).saturating_sub(1);
    if j >= upto {
        return elev[upto];
    }
    let alpha = (d - dist[j]) / (dist[j + 1] - dist[j]);
    elev[j] + alpha * (elev[j + 1] - elev[j])
}

/// The previewed road at step `k`: `out[j] = r(s_k − L + j L/n)`,
/// `j = 0..=n` (`n = out.len() − 1`), from the front samples up to `k`
/// (module doc). `out[0]` is the rear wheel's road now, `out[n]` the
/// front's.
pub fn previewed(dist: &[f64], elev: &[f64], k: usize, wheelbase: f64, out: &mut [f64]) {
    let n = out.len().saturating_sub(1).max(1) as f64;
    let s_r = dist[k] - wheelbase;
    for (j, o) in out.iter_mut().enumerate() {
        *o = road_at(dist, elev, k, s_r + j as f64 * wheelbase / n);
    }
}

/// The laws of this module (module doc) for the corner loop
/// ([`super::corners::run`]) on a car with `C` corners: the lookup table
/// classified once on corner 0 drives the front corners' designs at once
/// and every rear corner's spring a wheelbase later; each rear corner's
/// damper is its clipped LQR (designed for that corner's quarter car) of
/// the rear spring in force, with the feedforward over the road its front
/// corner on the same side has measured when `preview` is set. On the half
/// car the rear corner follows the front; on the full car each rear wheel
/// the front wheel on its side ([`CornerModel::ahead`]).
#[derive(Debug, Clone)]
pub struct PreviewLaws<const C: usize> {
    /// The springs: the lookup table classified once on corner 0, the rear
    /// corners a wheelbase later (rear designs at `c_min`).
    springs: ClassifyOnce<C>,
    /// Per rear corner (in corner order): its index, the corner ahead of
    /// it, its laws (one per rear state) and their feedforward weights.
    rears: Vec<RearCorner>,
    law: RearLqr,
    segment_starts: Vec<usize>,
    speeds: Vec<f64>,
    segment: usize,
    readings: [Measured; C],
    ahead: Vec<f64>,
}

/// One rear corner of [`PreviewLaws`].
#[derive(Debug, Clone)]
struct RearCorner {
    corner: usize,
    laws: Vec<CornerLqr>,
    weights: Vec<Option<Vec<f64>>>,
    /// The road its front corner measured \[m\] (module doc).
    road: Vec<f64>,
}

impl<const C: usize> PreviewLaws<C> {
    /// The laws of `law` on `car` under `lookup` (front and rear axle
    /// designs and thresholds) over `tracks` (one per corner, one time
    /// grid) with segment speeds `speeds` \[m/s\]. Refused: a car with no
    /// corner behind another, a law without previewed stretches.
    pub fn new<M: CornerModel<N, C>, const N: usize>(
        car: &M,
        lookup: &AxleLookup,
        law: &RearLqr,
        tracks: [&Track; C],
        speeds: &[f64],
    ) -> Result<Self, ModelError> {
        check_speeds(speeds)?;
        if law.preview_points == 0 {
            return Err(ModelError {
                quantity: "number of previewed stretches",
                symbol: "preview_points",
                value: 0.0,
                unit: "",
                allowed: "at least 1".into(),
            });
        }
        let ahead = car.ahead();
        let x = car.corner_x();
        let d = &lookup.designs;
        let c0 = law.range.c_min();
        let rear_min = d
            .rear
            .iter()
            .map(|s| Suspension::new(s.ks(), c0))
            .collect::<Result<Vec<_>, _>>()?;
        let segments = tracks[0].segment_starts.len().saturating_sub(1).max(1);
        let mut rears = vec![];
        let mut wheelbase = f64::NAN;
        for (c, a) in ahead.iter().enumerate() {
            let Some(f) = *a else { continue };
            let corner = car.corner_vehicle(c)?;
            rears.push(RearCorner {
                corner: c,
                laws: d
                    .rear
                    .iter()
                    .map(|s| CornerLqr::new(corner, s.ks(), law.range, law.weights))
                    .collect::<Result<Vec<_>, _>>()?,
                weights: vec![None; 4 * segments],
                road: tracks[f].elevation.clone(),
            });
            wheelbase = x[f] - x[c];
        }
        if rears.is_empty() {
            return Err(no_axle_ahead("the rear laws (rear_lqr, preview)", M::NAME));
        }
        let lut = LookupTable::new(lookup.settings, lookup.front)?;
        Ok(Self {
            springs: ClassifyOnce::new(
                LookupTableLaw::new(lut, d.front),
                std::array::from_fn(|c| match ahead[c] {
                    None => d.front.to_vec(),
                    Some(_) => rear_min.clone(),
                }),
                std::array::from_fn(|c| ahead[c].is_some()),
                distances(tracks[0], speeds),
                wheelbase,
            ),
            rears,
            law: *law,
            segment_starts: tracks[0].segment_starts.clone(),
            speeds: speeds.to_vec(),
            segment: 0,
            readings: [Measured::default(); C],
            ahead: vec![0.0; law.preview_points + 1],
        })
    }
}

impl<const C: usize> CornerLaws<C> for PreviewLaws<C> {
    fn designs_of(&self, corner: usize) -> Vec<Suspension> {
        self.springs.designs_of(corner)
    }
    fn start_all(&mut self, period: f64) -> Result<[Command; C], ModelError> {
        let mut out = self.springs.start_all(period)?;
        let initial = out[0].design();
        self.segment = 0;
        for r in &self.rears {
            out[r.corner] = Command::Damping {
                design: initial,
                c: self.law.range.c_min(),
            };
        }
        Ok(out)
    }
    #[inline]
    fn command_all(&mut self, tick: usize, m: &[Measured; C], out: &mut [Command; C]) {
        self.springs.command_all(tick, m, out);
        self.readings = *m;
    }
    fn spring_commanded(&self) -> bool {
        self.springs.spring_commanded()
    }
    /// The rear springs a wheelbase later and the rear dampers (module
    /// doc), from the rear readings of this sample.
    fn follow(&mut self, n: usize, out: &mut [Command; C]) {
        let segments = self.segment_starts.len().saturating_sub(1).max(1);
        while self.segment + 1 < segments && n >= self.segment_starts[self.segment + 1] {
            self.segment += 1;
        }
        let sr = self.springs.behind_state(n);
        let l = self.springs.wheelbase();
        let seg = self.segment;
        let v = self.speeds[seg.min(self.speeds.len() - 1)];
        let np = self.law.preview_points;
        for r in &mut self.rears {
            let m = &self.readings[r.corner];
            let x = [m.stroke, m.body_vel, m.tire_deflection, m.wheel_vel];
            let ff = if self.law.preview {
                let laws = &r.laws;
                let w = r.weights[sr * segments + seg]
                    .get_or_insert_with(|| laws[sr].preview_weights(l / v, np));
                previewed(self.springs.distance(), &r.road, n, l, &mut self.ahead);
                w.iter()
                    .zip(self.ahead.windows(2))
                    .map(|(wj, r)| wj * (r[1] - r[0]))
                    .sum()
            } else {
                0.0
            };
            out[r.corner] = Command::Damping {
                design: sr,
                c: r.laws[sr].command(x, m.stroke_vel, ff),
            };
        }
    }
}

/// The refusal of `what` (a rear law, or the rear laws) on `model`, which
/// has no corner behind another.
pub(crate) fn no_axle_ahead(what: &str, model: &str) -> ModelError {
    ModelError {
        quantity: "corners behind another corner",
        symbol: "preview",
        value: 0.0,
        unit: "",
        allowed: format!("at least one for {what}: the {model} has no axle behind another"),
    }
}

/// Simulates `car` under the lookup table classified once on the front
/// axle (the rear spring switched a wheelbase later, as
/// [`super::axle_lookup::simulate`] does for `once`) with the rear damper
/// driven by `law` (module doc), over `front` and `rear` (one time grid,
/// the rear the front's track a wheelbase later in distance), segment
/// speeds `speeds` \[m/s\]: [`PreviewLaws`] on the half car's
/// [`super::car_plant::HalfCarPlant`] through the corner loop. The run's `rear_damping`
/// holds the commanded rear coefficient per sample.
pub fn simulate(
    car: &HalfCar,
    lookup: &AxleLookup,
    law: &RearLqr,
    front: &Track,
    rear: &Track,
    speeds: &[f64],
) -> Result<LookupRun, ModelError> {
    let dt = check_tracks(&[front, rear])?;
    let mut laws = PreviewLaws::new(car, lookup, law, [front, rear], speeds)?;
    run_half_car(car, &mut laws, front, rear, dt, true)
}

/// The plain clipped LQR of the rear corner of `car` with rear spring `ks`
/// \[N/m\] (the no-preview twin's law, an independent code path for tests
/// and checks).
pub fn plain_rear_lqr(
    car: &HalfCar,
    ks: f64,
    range: DamperRange,
    weights: LqrWeights,
) -> Result<ClippedLqr, ModelError> {
    let (_, mr) = car.sprung_shares();
    let w = car.rear().wheel;
    ClippedLqr::new(Vehicle::new(mr, w.mus(), w.kt())?, ks, range, weights)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::{LookupSettings, Thresholds};
    use crate::laws::{Law, Measured};
    use crate::plant::Command;
    use crate::plant::Plant;
    use crate::road::{Band, Course, Segment};
    use crate::vehicles::axle_lookup::AxleDesigns;
    use crate::vehicles::car_plant::HalfCarPlant;
    use crate::vehicles::halfcar::{simulate as passive, tracks};
    use crate::vehicles::track::segment_speeds;

    fn weights() -> LqrWeights {
        LqrWeights::diagonal(1.0, 1e5, 0.0, 1e-6)
    }

    fn range() -> DamperRange {
        DamperRange::new(300.0, 4500.0).unwrap()
    }

    fn road(v_kmh: f64, t: f64, seed: u64) -> (Track, Track, Vec<f64>) {
        let course = Course {
            segments: vec![Segment::new(64e-6, v_kmh, t).unwrap()],
        };
        let (f, r) = tracks(&course, 1e-3, Band::THESIS, seed, 2.8).unwrap();
        (f, r, segment_speeds(&course))
    }

    fn rms(x: &[f64]) -> f64 {
        crate::sim::rms(x)
    }

    /// With `F̄ ≡ 0` the force-input path is the passive half car with the
    /// rear damper at `c_min` ([`super::super::halfcar::simulate`], the
    /// fixed-size loop): every sample of bounce, pitch, the rear stroke and
    /// the accelerations within 1e-12 of the signal's RMS.
    #[test]
    fn zero_force_is_the_passive_car_at_c_min() {
        let base = HalfCar::suv();
        let car = base.with_suspensions(
            base.front().suspension,
            Suspension::new(base.rear().suspension.ks(), 300.0).unwrap(),
        );
        let (f, r, _) = road(100.0, 5.0, 2);
        let p = passive(&car, &f, &r).unwrap();
        // The rear on a coefficient equal to its design's: F̄ = 0.
        let mut plant: HalfCarPlant = HalfCarPlant::passive(car, 1e-3).unwrap();
        let u = [
            Command::Design(0),
            Command::Damping {
                design: 0,
                c: 300.0,
            },
        ];
        let mut x = plant.stationary_state(&[&f, &r], &u);
        let (sb, sp, sd, sa) = (
            rms(&p.bounce),
            rms(&p.pitch),
            rms(&p.rear.suspension_deflection),
            rms(&p.bounce_accel),
        );
        for k in 0..f.steps() {
            let r0 = [f.elevation[k], r.elevation[k]];
            let r1 = [f.elevation[k + 1], r.elevation[k + 1]];
            let acc = plant.signals(&x, r0, &u).acc;
            assert!((x[0] - p.bounce[k]).abs() < 1e-12 * sb, "bounce {k}");
            assert!((x[1] - p.pitch[k]).abs() < 1e-12 * sp, "pitch {k}");
            let z = x[0] + car.b() * x[1] - x[3];
            assert!((z - p.rear.suspension_deflection[k]).abs() < 1e-12 * sd);
            assert!((acc[0] - p.bounce_accel[k]).abs() < 1e-12 * sa, "acc {k}");
            plant.step(&mut x, r0, r1, &u);
        }
    }

    /// Convergence of the force-input path in `h`: a rear damper force
    /// `F(t) = 800 sin(2π·3t) + 400 sin(2π·11t)` N on the car at rest on a
    /// flat road, held over each step at its midpoint value, against an
    /// independent reference (classical RK4 of `ẋ = A x + [0; M⁻¹g_F] F(t)`
    /// at h = 1/64 ms). Over 1 s the worst state error relative to the
    /// state's size falls by 3.6–4.4 per halving of `h` (second order;
    /// measured 3.8e-3, 9.5e-4, 2.4e-4 at 2, 1, 0.5 ms) and is below 1.5e-3
    /// at 1 ms.
    #[test]
    fn force_path_converges_in_dt() {
        let car = HalfCar::suv();
        let model = car.model();
        let (n, ms) = (4usize, model.mass().to_vec());
        let force = |t: f64| {
            800.0 * (std::f64::consts::TAU * 3.0 * t).sin()
                + 400.0 * (std::f64::consts::TAU * 11.0 * t).sin()
        };
        let g = [-1.0, -car.b(), 0.0, 1.0];
        let deriv = |x: &[f64; 8], t: f64| -> [f64; 8] {
            let mut q = [0.0; 4];
            model.accelerations(x, &[0.0, 0.0], &mut q);
            let f = force(t);
            let mut d = [0.0; 8];
            for i in 0..n {
                d[i] = x[n + i];
                d[n + i] = q[i] + g[i] / ms[i] * f;
            }
            d
        };
        let t_end: f64 = 1.0;
        let reference = {
            let h = 1e-3 / 64.0;
            let mut x = [0.0; 8];
            let steps = (t_end / h).round() as usize;
            for s in 0..steps {
                let t = s as f64 * h;
                let k1 = deriv(&x, t);
                let add = |x: &[f64; 8], k: &[f64; 8], c: f64| -> [f64; 8] {
                    std::array::from_fn(|i| x[i] + c * k[i])
                };
                let k2 = deriv(&add(&x, &k1, h / 2.0), t + h / 2.0);
                let k3 = deriv(&add(&x, &k2, h / 2.0), t + h / 2.0);
                let k4 = deriv(&add(&x, &k3, h), t + h);
                x = std::array::from_fn(|i| {
                    x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
                });
            }
            x
        };
        let scale = reference.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let error = |h: f64| {
            let mut plant: HalfCarPlant = HalfCarPlant::passive(car, h).unwrap();
            let mut x = [0.0; 8];
            let steps = (t_end / h).round() as usize;
            for s in 0..steps {
                let f = force((s as f64 + 0.5) * h);
                let u = [
                    Command::Design(0),
                    Command::Force {
                        design: 0,
                        force: f,
                    },
                ];
                plant.step(&mut x, [0.0, 0.0], [0.0, 0.0], &u);
            }
            (0..8).fold(0.0f64, |m, i| m.max((x[i] - reference[i]).abs())) / scale
        };
        let (e2, e1, e05) = (error(2e-3), error(1e-3), error(0.5e-3));
        assert!(e1 < 1.5e-3, "{e1}");
        for (big, small) in [(e2, e1), (e1, e05)] {
            let ratio = big / small;
            assert!((3.6..=4.4).contains(&ratio), "{big} / {small} = {ratio}");
        }
    }

    /// The no-preview law is the plain clipped LQR of the rear corner
    /// ([`ClippedLqr`] with the ideal tyre deflection, an independent code
    /// path): on 2000 pseudo-random corner states and the four rear springs
    /// the coefficients are equal (1e-12 relative), and the gains equal.
    #[test]
    fn no_preview_twin_is_the_plain_clipped_lqr() {
        let car = HalfCar::suv();
        let (_, mr) = car.sprung_shares();
        let w = car.rear().wheel;
        let v = Vehicle::new(mr, w.mus(), w.kt()).unwrap();
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for ks in [17600.0, 22000.0, 26400.0, 35200.0] {
            let mine = CornerLqr::new(v, ks, range(), weights()).unwrap();
            let mut plain = plain_rear_lqr(&car, ks, range(), weights()).unwrap();
            assert_eq!(mine.gain(), plain.gain());
            plain.start(1e-3).unwrap();
            for _ in 0..2000 {
                let x = [0.04 * rnd(), 0.6 * rnd(), 0.004 * rnd(), 1.2 * rnd()];
                let zd = x[1] - x[3];
                let m = Measured {
                    stroke: x[0],
                    stroke_vel: zd,
                    body_vel: x[1],
                    wheel_vel: x[3],
                    tire_deflection: x[2],
                    ..Default::default()
                };
                let Command::Damping { c, .. } = plain.command(0, &m) else {
                    panic!()
                };
                let c2 = mine.command(x, zd, 0.0);
                assert!((c - c2).abs() <= 1e-12 * c, "{c} vs {c2}");
            }
        }
    }

    /// The no-preview run is the plain clipped LQR of the rear corner in
    /// the quarter-car closed loop ([`crate::closed_loop`], ideal hardware,
    /// the law at every step: another plant, stepping and law): on the
    /// decoupled half car (`I_y = m a b`, so the rear body point moves as
    /// the rear quarter car) with one design in every state, over 10 s of
    /// class C road at 100 km/h, the rear stroke and tyre deflection agree
    /// within 1e-6 of their RMS at every sample and the commanded
    /// coefficients within 1e-6 relative on at least 99.9 % of the samples
    /// (the clip jumps where the stroke rate changes sign).
    #[test]
    fn no_preview_run_is_the_quarter_car_clipped_lqr() {
        let base = HalfCar::suv();
        let car = base
            .with_pitch_inertia(base.ms() * base.a() * base.b())
            .unwrap();
        let p = car.rear().suspension;
        let lookup = AxleLookup {
            settings: LookupSettings::default(),
            front: Thresholds::new([[20.0, 10.0, 5.0]; 4]).unwrap(),
            rear: Thresholds::new([[20.0, 10.0, 5.0]; 4]).unwrap(),
            designs: AxleDesigns {
                front: [car.front().suspension; 4],
                rear: [p; 4],
            },
        };
        let course = Course {
            segments: vec![Segment::new(256e-6 / 4.0, 100.0, 10.0).unwrap()],
        };
        let (f, r) = tracks(&course, 1e-3, Band::THESIS, 6, car.wheelbase()).unwrap();
        let law = RearLqr {
            weights: weights(),
            range: range(),
            preview: false,
            preview_points: 28,
        };
        let run = simulate(&car, &lookup, &law, &f, &r, &segment_speeds(&course)).unwrap();
        let (_, mr) = car.sprung_shares();
        let w = car.rear().wheel;
        let v = Vehicle::new(mr, w.mus(), w.kt()).unwrap();
        let mut q = plain_rear_lqr(&car, p.ks(), range(), weights()).unwrap();
        let h = crate::closed_loop::simulate_law_history(
            &v,
            &r.to_profile(),
            &mut q,
            &crate::hardware::Hardware::IDEAL,
        )
        .unwrap();
        let hr = &run.history.rear;
        assert_eq!(
            h.suspension_deflection.len(),
            hr.suspension_deflection.len()
        );
        let (sd, st) = (rms(&h.suspension_deflection), rms(&h.tire_deflection));
        let mut same = 0usize;
        for k in 0..hr.suspension_deflection.len() {
            assert!(
                (hr.suspension_deflection[k] - h.suspension_deflection[k]).abs() < 1e-6 * sd,
                "stroke {k}"
            );
            assert!(
                (hr.tire_deflection[k] - h.tire_deflection[k]).abs() < 1e-6 * st,
                "tyre {k}"
            );
            if (run.rear_damping[k] - h.damping[k]).abs() <= 1e-6 * h.damping[k] {
                same += 1;
            }
        }
        let share = same as f64 / hr.suspension_deflection.len() as f64;
        assert!(share >= 0.999, "{share}");
    }

    /// The previewed samples are the rear wheel's road: at 28 m/s and 1 ms
    /// the wheelbase of 2.8 m is 100 steps, so with 25 stretches the point
    /// `j` at step `k` is where the rear wheel is at step `k + 4j`; the
    /// previewed value equals the rear track ([`Track::delayed`], a
    /// wheelbase later) there within 1e-9 of its RMS (distances accumulate
    /// in floating point), for every `k` whose preview lies on the course.
    /// The last point is the front's sample now (causal), within the same
    /// tolerance.
    #[test]
    fn preview_is_the_rear_road_a_wheelbase_later() {
        let (f, r, v) = road(28.0 * 3.6, 4.0, 9);
        let dist = distances(&f, &v);
        let scale = rms(&r.elevation);
        let mut out = vec![0.0; 26];
        let n = f.steps();
        let mut checked = 0;
        for k in (150..n - 100).step_by(7) {
            previewed(&dist, &f.elevation, k, 2.8, &mut out);
            assert!((out[25] - f.elevation[k]).abs() < 1e-9 * scale);
            for (j, o) in out.iter().enumerate() {
                let e = (o - r.elevation[k + 4 * j]).abs();
                assert!(e < 1e-9 * scale, "k {k} j {j}: {e}");
                checked += 1;
            }
        }
        assert!(checked > 10_000);
    }

    /// Preview lowers the cost the LQR minimises: the active (unclipped)
    /// rear corner, stepped exactly with `u` and `ṙ` held over each 1 ms
    /// step (the road is linear between samples), on 20 s of class B road
    /// at 100 km/h. The cost `∫ oᵀWo + R u² dt` with the feedforward over
    /// 0.1 s of preview is below 0.6 of the plain LQR's (measured 0.48).
    #[test]
    fn preview_lowers_the_lqr_cost() {
        let car = HalfCar::suv();
        let (_, mr) = car.sprung_shares();
        let wh = car.rear().wheel;
        let v = Vehicle::new(mr, wh.mus(), wh.kt()).unwrap();
        let (ks, c0) = (26400.0, 300.0);
        let lq = CornerLqr::new(v, ks, range(), weights()).unwrap();
        let [a, b, c, d] = active_model(&v, ks, c0);
        let dt = 1e-3;
        // exp([[A, B, E], 0]·dt): columns of Φ, Γ_u, Γ_w.
        let mut big = DMatrix::<f64>::zeros(6, 6);
        for i in 0..4 {
            for j in 0..4 {
                big[(i, j)] = a[(i, j)] * dt;
            }
            big[(i, 4)] = b[(i, 0)] * dt;
        }
        big[(2, 5)] = -dt;
        let e = big.exp();
        let course = Course {
            segments: vec![Segment::new(64e-6, 100.0, 20.0).unwrap()],
        };
        let (f, _) = tracks(&course, dt, Band::THESIS, 4, 2.8).unwrap();
        let speed = 100.0 / 3.6;
        let dist = distances(&f, &segment_speeds(&course));
        let np = 40;
        let wts = lq.preview_weights(2.8 / speed, np);
        assert!(wts.iter().all(|w| w.is_finite()), "{wts:?}");
        let wm = DMatrix::from_fn(3, 3, |i, j| weights().q[i][j]);
        let cost = |preview: bool| {
            // The corner on the rear track: the front's samples, the rear
            // wheel a wheelbase behind.
            let mut x = DMatrix::<f64>::zeros(4, 1);
            let mut ahead = vec![0.0; np + 1];
            let mut j = 0.0;
            let k0 = 200; // the rear wheel is on the measured road
            for k in k0..f.steps() {
                previewed(&dist, &f.elevation, k, 2.8, &mut ahead);
                let ff: f64 = if preview {
                    wts.iter()
                        .zip(ahead.windows(2))
                        .map(|(w, r)| w * (r[1] - r[0]))
                        .sum()
                } else {
                    0.0
                };
                let kx: f64 = (0..4).map(|i| lq.gain()[i] * x[(i, 0)]).sum();
                let u = -kx + ff;
                let o = &c * &x + &d * u;
                j += ((o.transpose() * &wm * &o)[(0, 0)] + weights().r * u * u) * dt;
                // the rear road over this step: the preview's first stretch
                let mut next = [0.0; 2];
                previewed(&dist, &f.elevation, k + 1, 2.8, &mut next);
                let w = (next[0] - ahead[0]) / dt;
                let xn = DMatrix::from_fn(4, 1, |i, _| {
                    (0..4).map(|m| e[(i, m)] * x[(m, 0)]).sum::<f64>()
                        + e[(i, 4)] * u
                        + e[(i, 5)] * w
                });
                x = xn;
            }
            j
        };
        let (plain, with) = (cost(false), cost(true));
        assert!(with < 0.6 * plain, "{with} vs {plain}");
    }

    /// End to end on the SUV half car with one design in every state: the
    /// preview and no-preview runs keep the rear coefficient in its range,
    /// both command more than `c_min` part of the time, and they differ.
    #[test]
    fn runs_stay_in_range() {
        let car = HalfCar::suv();
        let p = car.front().suspension;
        let t = Thresholds::new([[20.0, 10.0, 5.0]; 4]).unwrap();
        let lookup = AxleLookup {
            settings: LookupSettings::default(),
            front: t,
            rear: t,
            designs: AxleDesigns {
                front: [p; 4],
                rear: [p; 4],
            },
        };
        let (f, r, v) = road(100.0, 5.0, 3);
        let mut law = RearLqr {
            weights: weights(),
            range: range(),
            preview: false,
            preview_points: 28,
        };
        let plain = simulate(&car, &lookup, &law, &f, &r, &v).unwrap();
        law.preview = true;
        let with = simulate(&car, &lookup, &law, &f, &r, &v).unwrap();
        for run in [&plain, &with] {
            assert_eq!(run.rear_damping.len(), f.steps());
            assert!(
                run.rear_damping
                    .iter()
                    .all(|c| (300.0..=4500.0).contains(c))
            );
            assert!(run.rear_damping.iter().any(|&c| c > 300.0));
        }
        assert_ne!(plain.rear_damping, with.rear_damping);
    }
}
