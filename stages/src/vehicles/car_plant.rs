//! The half and the full car as a [`Plant`] with one semi-active damper per
//! corner: [`CarPlant`], run by the corner loop of [`crate::vehicles::corners`].
//!
//! **Model.** The linear `M q'' + C q' + K q = B r` of [`super::mdof`] with
//! one road input per wheel (`r_i` under wheel `i`) and, at each corner
//! `i`, a suspension `(ks, cs)` acting on the stroke `z_def,i = G_i · q`
//! (`G_i` the corner's geometry row: body point minus wheel, so positive in
//! extension; [`CornerModel::stroke_rows`]). A corner's damper force
//! `F_i = c_i · ż_def,i` (N, positive resisting extension) enters the
//! generalised forces as `−F_i G_i`.
//!
//! **Commands.** One [`Command`] per corner, as on the quarter car: design
//! `j` of that corner's table (its spring and damper), or a coefficient /
//! force on top of a design's spring. Every combination of corner designs
//! in use (a *mode*) is discretised exactly once, on first use (at most
//! `Π_i designs_i` of them, 16 for a half car with four designs a corner):
//!
//! ```text
//! x⁺ = Φ_m x + Γ1_m r[n] + Γ2_m (r[n+1] − r[n]) + Σ_i Γ_F,i,m F̄_i
//! ```
//!
//! `x = [q; q']`, `[Φ, Γ1, Γ2]` the exact first-order-hold discretisation
//! of mode `m` ([`super::mdof::Mdof::discretise`]), `Γ_F,i,m` its
//! force-input column for a unit damper force at corner `i`
//! ([`super::mdof::Mdof::force_column`] with generalised force `−G_i`).
//! `F̄_i = (c_i − cs_i)·(ż_def,i + (h/2)·z̈_def,i)` is the force above the
//! design's own damper at the step's midpoint, the stroke acceleration
//! predicted from the accelerations at the start of the step with every
//! corner's coefficient in force: the quarter car's second-order
//! force-input path ([`crate::plant`]) written for `n` coordinates. With
//! every corner on a design (`F̄ = 0`) the step is the exact
//! discretisation, value for value the one [`super::axle_lookup`] steps
//! (the same columns, added in the same order).
//!
//! **Signals** ([`CarSignals`]): the state, the accelerations
//! `q'' = M⁻¹ (B r − K q − C q') − Σ_i ΔF_i M⁻¹ G_i` (`ΔF_i` the force
//! above the mode's damper; the first term is
//! [`super::mdof::Mdof::accelerations`] operation for operation), the road
//! and each corner's damper force. [`CarPlant::corner`] gives one corner's
//! view as a quarter car's [`QuarterSignals`]: body-point and wheel
//! accelerations and velocities, stroke, tyre deflection, damper and
//! suspension force; a law written for the quarter car reads it unchanged.
//!
//! **The passive car's summation** ([`CarPlant::passive`]). The passive
//! half and full car (`halfcar::simulate`, `fullcar::simulate`) have run
//! since the thesis' second wave with another order of the same sums: the
//! accelerations as `q'' = Σ_j a_j [x; r]_j` over the columns `a_j` of
//! `[−M⁻¹K, −M⁻¹C, M⁻¹B]`, and each road input added to the step as one
//! term `Γ1_j r0_j + Γ2_j Δr_j`. Both orders are exact to rounding (the
//! same linear maps); the passive plant keeps that one, so the passive
//! cars' tables are value for value those of `6494af3` (the golden
//! tests), and the design-table plant ([`CarPlant::new`]) keeps its own,
//! which the switched cars' tables were recorded with.

use super::fullcar::FullCar;
use super::halfcar::HalfCar;
use super::mdof::Mdof;
use super::track::Track;
use crate::corner::damper::{DamperModel, Shape};
use crate::corner::plant::{Resolved, delivered_cs, design_shapes, models, refused};
use crate::corner::stops::StopModel;
use crate::corner::{CornerElements, Tyre};
use crate::error::{ModelError, within};
use crate::plant::{Command, Plant, QuarterSignals};
use crate::sim::{MAX_DT, Outputs};
use crate::vehicle::{Suspension, Vehicle};
use std::cell::OnceCell;

/// A linear car with `C` suspension corners and `N` coordinates (the
/// half car: 4 and 2; the full car: 7 and 4).
pub trait CornerModel<const N: usize, const C: usize> {
    /// The model's name as the pipeline's tables spell it.
    const NAME: &'static str;
    /// Corner names, in corner order.
    const CORNERS: [&'static str; C];
    /// The model with suspension `s[i]` at corner `i`; with every corner on
    /// the car's own suspension it is the car's passive model, value for
    /// value.
    fn model_with(&self, s: &[Suspension; C]) -> Mdof;
    /// The car's own suspension at each corner.
    fn own_suspensions(&self) -> [Suspension; C];
    /// Corner geometry rows: `z_def,i = G_i · q` (module doc). Each row is
    /// a body point (the coordinates below the first wheel) minus one
    /// wheel coordinate (entry −1).
    fn stroke_rows(&self) -> [[f64; N]; C];
    /// The quarter car a corner law is designed for: the corner's static
    /// share of the sprung mass, its wheel mass and tyre stiffness.
    fn corner_vehicle(&self, corner: usize) -> Result<Vehicle, ModelError>;
    /// Longitudinal position of each corner ahead of the CG \[m\] (the rear
    /// axle negative): which corners meet the road a wheelbase later.
    fn corner_x(&self) -> [f64; C];
    /// For each corner, the corner whose wheel runs over the same road a
    /// wheelbase earlier (the front wheel on its side), if any.
    fn ahead(&self) -> [Option<usize>; C];
}

impl CornerModel<4, 2> for HalfCar {
    const NAME: &'static str = "half_car";
    const CORNERS: [&'static str; 2] = ["front", "rear"];
    fn model_with(&self, s: &[Suspension; 2]) -> Mdof {
        self.with_suspensions(s[0], s[1]).model()
    }
    fn own_suspensions(&self) -> [Suspension; 2] {
        [self.front().suspension, self.rear().suspension]
    }
    fn stroke_rows(&self) -> [[f64; 4]; 2] {
        // HalfCar::model's geometry: q = [z, θ, z_f, z_r], θ nose down.
        [[1.0, -self.a(), -1.0, 0.0], [1.0, self.b(), 0.0, -1.0]]
    }
    fn corner_vehicle(&self, corner: usize) -> Result<Vehicle, ModelError> {
        let (mf, mr) = self.sprung_shares();
        let (ms, axle) = if corner == 0 {
            (mf, self.front())
        } else {
            (mr, self.rear())
        };
        Vehicle::new(ms, axle.wheel.mus(), axle.wheel.kt())
    }
    fn corner_x(&self) -> [f64; 2] {
        [self.a(), -self.b()]
    }
    fn ahead(&self) -> [Option<usize>; 2] {
        [None, Some(0)]
    }
}

impl CornerModel<7, 4> for FullCar {
    const NAME: &'static str = "full_car";
    const CORNERS: [&'static str; 4] = super::fullcar::WHEELS;
    fn model_with(&self, s: &[Suspension; 4]) -> Mdof {
        self.corner_model(s)
    }
    fn own_suspensions(&self) -> [Suspension; 4] {
        let p = self.params();
        let (f, r) = (p.front.suspension, p.rear.suspension);
        [f, f, r, r]
    }
    fn stroke_rows(&self) -> [[f64; 7]; 4] {
        FullCar::stroke_rows(self)
    }
    fn corner_vehicle(&self, corner: usize) -> Result<Vehicle, ModelError> {
        let p = self.params();
        let (mf, mr) = self.symmetric_half().sprung_shares();
        let (ms, axle) = if corner < 2 {
            (0.5 * mf, p.front)
        } else {
            (0.5 * mr, p.rear)
        };
        Vehicle::new(ms, axle.wheel.mus(), axle.wheel.kt())
    }
    fn corner_x(&self) -> [f64; 4] {
        let p = self.params();
        [p.a, p.a, -p.b, -p.b]
    }
    fn ahead(&self) -> [Option<usize>; 4] {
        [None, None, Some(0), Some(1)]
    }
}

/// The signals of a car at one sample (module doc). `NS = 2N`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarSignals<const N: usize, const NS: usize, const C: usize> {
    /// State `[q; q']`.
    pub x: [f64; NS],
    /// Accelerations `q''`.
    pub acc: [f64; N],
    /// Road under each wheel \[m\].
    pub road: [f64; C],
    /// Damper force per corner \[N\], positive resisting extension.
    pub damper_force: [f64; C],
    /// Spring force per corner `ks_i · z_def,i` \[N\].
    pub spring_force: [f64; C],
}

/// One mode: a combination of corner designs, discretised (module doc).
#[derive(Debug, Clone)]
struct Mode<const N: usize, const NS: usize, const C: usize> {
    /// `Φ` by columns.
    phi: [[f64; NS]; NS],
    /// `Γ1` and `Γ2` by columns, one per road input.
    g1: [[f64; NS]; C],
    g2: [[f64; NS]; C],
    /// Force-input column per corner.
    gf: [[f64; NS]; C],
    /// `q''` per newton of damper force at each corner, `−G_i / m`.
    accel_f: [[f64; N]; C],
    /// Force-input column per corner for a force up on its wheel, and
    /// `q''` per newton there (the nonlinear corner's tyre correction).
    gt: [[f64; NS]; C],
    accel_w: [[f64; N]; C],
    /// `K`, `C` by rows, `B` by rows, the masses.
    k: [[f64; N]; N],
    c: [[f64; N]; N],
    b: [[f64; C]; N],
    mass: [f64; N],
    ks: [f64; C],
    cs: [f64; C],
    /// `[−M⁻¹K, −M⁻¹C]` by columns (over `x`) and `M⁻¹B` by columns (over
    /// `r`): the passive car's summation (module doc).
    acc_x: [[f64; N]; NS],
    acc_r: [[f64; N]; C],
}

/// The order of the plant's sums (module doc): the design table's, or the
/// passive car's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Summation {
    /// Accelerations from the generalised forces, inputs added one column
    /// at a time ([`CarPlant::new`]).
    Forces,
    /// Accelerations by the columns of `[−M⁻¹K, −M⁻¹C, M⁻¹B]`, each input
    /// added as one term ([`CarPlant::passive`]).
    Columns,
}

/// The half or full car with a design table per corner, stepped by
/// commands per corner (module doc).
#[derive(Debug, Clone)]
pub struct CarPlant<M, const N: usize, const NS: usize, const C: usize> {
    car: M,
    dt: f64,
    rows: [[f64; N]; C],
    wheel: [usize; C],
    designs: [Vec<Suspension>; C],
    modes: Vec<OnceCell<Box<Mode<N, NS, C>>>>,
    summation: Summation,
    /// The nonlinear corners, if any ([`CarPlant::with_corner`]).
    nl: Option<Box<Nonlinear<N, NS, C>>>,
}

/// One corner's nonlinear elements on a car ([`CarPlant::with_corner`]).
#[derive(Debug, Clone)]
struct CornerNl {
    damper: Option<DamperModel>,
    /// Each design's characteristic (a nonlinear map only).
    shapes: Vec<Shape>,
    stops: Option<StopModel>,
    f_static: f64,
    kt: f64,
}

/// A car's nonlinear corners and the modes at the integrator's sub-step.
#[derive(Debug, Clone)]
struct Nonlinear<const N: usize, const NS: usize, const C: usize> {
    corners: Vec<CornerNl>,
    unilateral: bool,
    linear_damper: bool,
    substeps: usize,
    sub_modes: Vec<OnceCell<Box<Mode<N, NS, C>>>>,
}

/// The half car's plant: 4 coordinates, 2 corners.
pub type HalfCarPlant = CarPlant<HalfCar, 4, 8, 2>;
/// The full car's plant: 7 coordinates, 4 corners.
pub type FullCarPlant = CarPlant<FullCar, 7, 14, 4>;

/// Most modes a plant may hold (`Π_i designs_i`).
pub const MAX_MODES: usize = 4096;

impl<M: CornerModel<N, C>, const N: usize, const NS: usize, const C: usize> CarPlant<M, N, NS, C> {
    /// `car` with design table `designs[i]` at corner `i`, discretised at
    /// step `dt` \[s\] on first use of each mode.
    pub fn new(car: M, designs: [Vec<Suspension>; C], dt: f64) -> Result<Self, ModelError> {
        assert_eq!(NS, 2 * N, "NS must be 2N");
        let dt = within("time step", "dt", dt, "s", 1e-6, MAX_DT)?;
        let mut count = 1usize;
        for d in &designs {
            if d.is_empty() {
                return Err(ModelError {
                    quantity: "number of designs of a corner",
                    symbol: "designs",
                    value: 0.0,
                    unit: "",
                    allowed: "at least one".into(),
                });
            }
            count = count.saturating_mul(d.len());
        }
        if count > MAX_MODES {
            return Err(ModelError {
                quantity: "number of design combinations of a car",
                symbol: "designs",
                value: count as f64,
                unit: "",
                allowed: format!("at most {MAX_MODES}"),
            });
        }
        let rows = car.stroke_rows();
        let wheel = rows.map(|g| {
            g.iter()
                .rposition(|&v| v == -1.0)
                .unwrap_or_else(|| unreachable!("a stroke row names its wheel"))
        });
        Ok(Self {
            car,
            dt,
            rows,
            wheel,
            designs,
            modes: (0..count).map(|_| OnceCell::new()).collect(),
            summation: Summation::Forces,
            nl: None,
        })
    }

    /// `car` on its own suspensions (one design a corner: the passive car),
    /// with the passive car's summation (module doc).
    pub fn passive(car: M, dt: f64) -> Result<Self, ModelError> {
        let own = car.own_suspensions().map(|s| vec![s]);
        let mut plant = Self::new(car, own, dt)?;
        plant.summation = Summation::Columns;
        Ok(plant)
    }

    /// The car.
    pub fn car(&self) -> &M {
        &self.car
    }

    /// The number of designs of corner `corner`.
    pub fn designs(&self, corner: usize) -> usize {
        self.designs[corner].len()
    }

    /// Design `i` of corner `corner`.
    pub fn design(&self, corner: usize, i: usize) -> Suspension {
        self.designs[corner][i]
    }

    /// The wheel coordinate of each corner.
    pub fn wheel_dofs(&self) -> [usize; C] {
        self.wheel
    }

    fn mode_index(&self, u: &[Command; C]) -> usize {
        let mut idx = 0;
        for (c, cmd) in u.iter().enumerate() {
            idx = idx * self.designs[c].len() + cmd.design();
        }
        idx
    }

    fn mode(&self, u: &[Command; C]) -> &Mode<N, NS, C> {
        let idx = self.mode_index(u);
        self.modes[idx].get_or_init(|| {
            let s: [Suspension; C] = std::array::from_fn(|c| self.designs[c][u[c].design()]);
            Box::new(self.build(&s))
        })
    }

    fn build(&self, s: &[Suspension; C]) -> Mode<N, NS, C> {
        self.build_at(s, self.dt)
    }

    /// Mode `s` discretised at step `dt` \[s\].
    fn build_at(&self, s: &[Suspension; C], dt: f64) -> Mode<N, NS, C> {
        let model = self.car.model_with(s);
        let disc = model.discretise(dt);
        let cols = disc.columns();
        let col = |j: usize| -> [f64; NS] { std::array::from_fn(|i| cols[j * NS + i]) };
        // `0.0 − v`, not `−v`: a zero entry stays +0.0.
        let neg = self.rows.map(|g| g.map(|v| 0.0 - v));
        let gf = neg.map(|g| {
            let f = model.force_column(dt, &g);
            std::array::from_fn(|i| f[i])
        });
        let unit = self
            .wheel
            .map(|w| std::array::from_fn::<f64, N, _>(|i| if i == w { 1.0 } else { 0.0 }));
        let gt = unit.map(|g| {
            let f = model.force_column(dt, &g);
            std::array::from_fn(|i| f[i])
        });
        let accel_w = unit.map(|g| std::array::from_fn(|i| g[i] / model.mass()[i]));
        let accel_f = neg.map(|g| std::array::from_fn(|i| g[i] / model.mass()[i]));
        let cols = super::mdof::acceleration_columns(&model);
        let acc_col = |j: usize| -> [f64; N] { std::array::from_fn(|i| cols[j][i]) };
        Mode {
            phi: std::array::from_fn(col),
            g1: std::array::from_fn(|j| col(NS + j)),
            g2: std::array::from_fn(|j| col(NS + C + j)),
            gf,
            accel_f,
            gt,
            accel_w,
            k: std::array::from_fn(|i| std::array::from_fn(|j| model.stiffness()[(i, j)])),
            c: std::array::from_fn(|i| std::array::from_fn(|j| model.damping()[(i, j)])),
            b: std::array::from_fn(|i| std::array::from_fn(|j| model.input_matrix()[(i, j)])),
            mass: std::array::from_fn(|i| model.mass()[i]),
            ks: s.map(|d| d.ks()),
            cs: s.map(|d| d.cs()),
            acc_x: std::array::from_fn(acc_col),
            acc_r: std::array::from_fn(|j| acc_col(NS + j)),
        }
    }

    #[inline(always)]
    fn dot(g: &[f64; N], v: &[f64]) -> f64 {
        let mut s = 0.0;
        for (gi, vi) in g.iter().zip(v) {
            s += gi * vi;
        }
        s
    }

    /// The generalised forces of the mode before the division by the
    /// masses (`B r − K q − C q'`, [`Mdof::accelerations`]' order).
    #[inline(always)]
    fn forces(m: &Mode<N, NS, C>, x: &[f64; NS], r: &[f64; C]) -> [f64; N] {
        std::array::from_fn(|i| {
            let mut f = 0.0;
            for j in 0..N {
                f -= m.k[i][j] * x[j] + m.c[i][j] * x[N + j];
            }
            for (j, rj) in r.iter().enumerate() {
                f += m.b[i][j] * rj;
            }
            f
        })
    }

    /// The force above the mode's damper at each corner for command `u`
    /// at state `x` (N), and whether any is non-zero.
    #[inline(always)]
    fn extra(&self, m: &Mode<N, NS, C>, x: &[f64; NS], u: &[Command; C]) -> ([f64; C], bool) {
        let mut any = false;
        let f = std::array::from_fn(|c| match u[c] {
            Command::Design(_) => 0.0,
            Command::Damping { c: coeff, .. } => {
                any = true;
                (coeff - m.cs[c]) * Self::dot(&self.rows[c], &x[N..])
            }
            Command::Force { force, .. } => {
                any = true;
                force
            }
            Command::Spring { .. } => unreachable!("{NO_SPRING}"),
        });
        (f, any)
    }

    /// Accelerations under command `u` (module doc).
    #[inline(always)]
    fn accelerations(
        &self,
        m: &Mode<N, NS, C>,
        x: &[f64; NS],
        r: &[f64; C],
        u: &[Command; C],
    ) -> [f64; N] {
        let (extra, any) = self.extra(m, x, u);
        if self.summation == Summation::Columns && !any {
            let mut a = [0.0; N];
            for (col, v) in m.acc_x.iter().zip(x).chain(m.acc_r.iter().zip(r)) {
                for (ai, ci) in a.iter_mut().zip(col) {
                    *ai += ci * v;
                }
            }
            return a;
        }
        let f = Self::forces(m, x, r);
        let mut a: [f64; N] = std::array::from_fn(|i| f[i] / m.mass[i]);
        if any {
            for (e, col) in extra.iter().zip(&m.accel_f) {
                for (ai, ci) in a.iter_mut().zip(col) {
                    *ai += ci * e;
                }
            }
        }
        a
    }

    /// Corner `c`'s view of `s` as a quarter car's signals (module doc).
    #[inline]
    pub fn corner(&self, s: &CarSignals<N, NS, C>, c: usize) -> QuarterSignals {
        let g = &self.rows[c];
        let w = self.wheel[c];
        let body = |v: &[f64]| {
            let mut b = 0.0;
            for (j, (gj, vj)) in g.iter().zip(v).enumerate() {
                if j != w {
                    b += gj * vj;
                }
            }
            b
        };
        let stroke = Self::dot(g, &s.x[..N]);
        QuarterSignals {
            outputs: Outputs {
                sprung_accel: body(&s.acc),
                unsprung_accel: s.acc[w],
                suspension_deflection: stroke,
                tire_deflection: s.x[w] - s.road[c],
            },
            body_vel: body(&s.x[N..]),
            wheel_vel: s.x[N + w],
            damper_force: s.damper_force[c],
            suspension_force: -s.spring_force[c] - s.damper_force[c],
        }
    }

    /// The stationary state for the tracks' initial stretches with `u` in
    /// force (a coefficient command starts in the response of a damper at
    /// that coefficient).
    pub fn stationary_state(&self, tracks: &[&Track; C], u: &[Command; C]) -> [f64; NS] {
        let spectra: Vec<_> = tracks.iter().map(|t| &t.initial).collect();
        let s: [Suspension; C] = std::array::from_fn(|c| {
            let d = self.designs[c][u[c].design()];
            match u[c] {
                Command::Damping { c: coeff, .. } if coeff.is_finite() && coeff >= 0.0 => {
                    Suspension::new(d.ks(), coeff).unwrap_or(d)
                }
                _ => d,
            }
        });
        let x = self.car.model_with(&s).stationary_state(&spectra);
        std::array::from_fn(|i| x[i])
    }
}

/// The nonlinear corner on a car: the elements of [`crate::corner`] at
/// every corner, each corner's tyre with its own static load (its quarter
/// car's `(m_s + m_us)·g`, [`CornerModel::corner_vehicle`]). The steps are
/// the quarter car's ([`crate::corner::plant`]) written for `n`
/// coordinates: where every element is linear over a step, the exact step
/// of the mode; otherwise the exponential midpoint step in sub-steps, the
/// forces the modes leave out (each corner's damper beyond its linear
/// coefficient and its stops, between body point and wheel; the unilateral
/// tyre's correction, on the wheel) held at each sub-step's predicted
/// midpoint.
impl<M: CornerModel<N, C>, const N: usize, const NS: usize, const C: usize> CarPlant<M, N, NS, C> {
    /// The plant with the nonlinear `elements` at every corner (before its
    /// first step): each design's damping becomes what the map delivers
    /// for it (its equivalent coefficient for a nonlinear map).
    pub fn with_corner(mut self, elements: &CornerElements) -> Result<Self, ModelError> {
        if elements.mr.is_some() {
            return Err(ModelError {
                quantity: "MR damper",
                symbol: "mr",
                value: f64::NAN,
                unit: "",
                allowed: "the quarter car (the MR damper's state is not yet carried per corner \
                          on the half and full car)"
                    .into(),
            });
        }
        let (damper, stops) = models(elements)?;
        let rear_stops = match &elements.rear_stops {
            Some(st) => Some(StopModel::new(st).map_err(|e| refused(e.under("rear_stops")))?),
            None => None,
        };
        let mut corners = Vec::with_capacity(C);
        for (c, ahead) in self.car.ahead().into_iter().enumerate() {
            let v = self.car.corner_vehicle(c)?;
            let shapes = design_shapes(damper.as_ref(), &self.designs[c]);
            for d in self.designs[c].iter_mut() {
                *d = Suspension::new(d.ks(), delivered_cs(damper.as_ref(), d.cs()))?;
            }
            corners.push(CornerNl {
                damper: damper.clone(),
                shapes,
                stops: match (&rear_stops, ahead) {
                    (Some(r), Some(_)) => Some(r.clone()),
                    _ => stops.clone(),
                },
                f_static: crate::shock::static_tire_load(&v),
                kt: v.kt(),
            });
        }
        self.modes = (0..self.modes.len()).map(|_| OnceCell::new()).collect();
        let substeps = (self.dt / elements.max_substep_s).ceil().max(1.0) as usize;
        self.nl = Some(Box::new(Nonlinear {
            corners,
            unilateral: elements.tyre == Tyre::Unilateral,
            linear_damper: damper.as_ref().is_none_or(|m| m.lines().is_some()),
            substeps,
            sub_modes: (0..self.modes.len()).map(|_| OnceCell::new()).collect(),
        }));
        Ok(self)
    }

    fn sub_mode<'a>(&'a self, nl: &'a Nonlinear<N, NS, C>, u: &[Command; C]) -> &'a Mode<N, NS, C> {
        let idx = self.mode_index(u);
        nl.sub_modes[idx].get_or_init(|| {
            let s: [Suspension; C] = std::array::from_fn(|c| self.designs[c][u[c].design()]);
            Box::new(self.build_at(&s, self.dt / nl.substeps as f64))
        })
    }

    /// The commands as the linear car takes them: a requested coefficient
    /// as a linear map delivers it.
    fn as_linear(nl: &Nonlinear<N, NS, C>, u: &[Command; C]) -> [Command; C] {
        std::array::from_fn(|c| match (u[c], &nl.corners[c].damper) {
            (Command::Damping { design, c: k }, Some(m)) => Command::Damping {
                design,
                c: m.linear_coefficient(k).unwrap_or(k),
            },
            (w, _) => w,
        })
    }

    /// Whether every corner's stops are free and every tyre in compression.
    fn in_region(&self, nl: &Nonlinear<N, NS, C>, x: &[f64; NS], r: &[f64; C]) -> bool {
        (0..C).all(|c| {
            let k = &nl.corners[c];
            k.stops
                .as_ref()
                .is_none_or(|st| st.free(Self::dot(&self.rows[c], &x[..N])))
                && (!nl.unilateral || k.f_static + k.kt * (r[c] - x[self.wheel[c]]) > 0.0)
        })
    }

    /// Each corner's damper law over a step under `u`.
    fn resolve<'a>(
        nl: &'a Nonlinear<N, NS, C>,
        m: &Mode<N, NS, C>,
        u: &[Command; C],
    ) -> [Resolved<'a>; C] {
        std::array::from_fn(|c| {
            let k = &nl.corners[c];
            match (&k.damper, nl.linear_damper) {
                (Some(map), false) => match u[c] {
                    Command::Design(i) | Command::Spring { design: i, .. } => {
                        Resolved::Shape(&k.shapes[i], 0.0)
                    }
                    Command::Damping { c: coeff, .. } => Resolved::Request(map, coeff),
                    Command::Force { design, force } => Resolved::Shape(&k.shapes[design], force),
                },
                _ => match Self::as_linear(nl, u)[c] {
                    Command::Damping { c: coeff, .. } => Resolved::Line(coeff, 0.0),
                    Command::Force { force, .. } => Resolved::Line(m.cs[c], force),
                    _ => Resolved::Line(m.cs[c], 0.0),
                },
            }
        })
    }

    /// Per corner: the damper's force, the force between body point and
    /// wheel that mode `m` leaves out (the damper's beyond `cs·v`, the
    /// stops') and the tyre's correction on the wheel \[N\].
    #[inline]
    fn nl_forces(
        &self,
        nl: &Nonlinear<N, NS, C>,
        m: &Mode<N, NS, C>,
        d: &[Resolved<'_>; C],
        x: &[f64; NS],
        r: &[f64; C],
    ) -> ([f64; C], [f64; C], [f64; C]) {
        let mut damper = [0.0; C];
        let mut between = [0.0; C];
        let mut wheel = [0.0; C];
        for c in 0..C {
            let g = &self.rows[c];
            let (s, v) = (Self::dot(g, &x[..N]), Self::dot(g, &x[N..]));
            let k = &nl.corners[c];
            damper[c] = d[c].at(v);
            between[c] =
                damper[c] - m.cs[c] * v + k.stops.as_ref().map_or(0.0, |st| st.force(s, v));
            if nl.unilateral {
                let lin = k.kt * (r[c] - x[self.wheel[c]]);
                wheel[c] = (k.f_static + lin).max(0.0) - k.f_static - lin;
            }
        }
        (damper, between, wheel)
    }

    /// Accelerations with the nonlinear corners' forces.
    #[inline]
    fn nl_accelerations(
        m: &Mode<N, NS, C>,
        x: &[f64; NS],
        r: &[f64; C],
        between: &[f64; C],
        wheel: &[f64; C],
    ) -> [f64; N] {
        let f = Self::forces(m, x, r);
        let mut a: [f64; N] = std::array::from_fn(|i| f[i] / m.mass[i]);
        for c in 0..C {
            for ((ai, f), w) in a.iter_mut().zip(&m.accel_f[c]).zip(&m.accel_w[c]) {
                *ai += f * between[c] + w * wheel[c];
            }
        }
        a
    }

    /// One step by the exponential midpoint method (the impl's doc).
    fn nl_step(
        &self,
        nl: &Nonlinear<N, NS, C>,
        x: &mut [f64; NS],
        r0: [f64; C],
        r1: [f64; C],
        u: &[Command; C],
    ) {
        let m = self.sub_mode(nl, u);
        let d = Self::resolve(nl, m, u);
        let steps = nl.substeps;
        let h = self.dt / steps as f64;
        let at = |t: f64| -> [f64; C] { std::array::from_fn(|c| r0[c] + (r1[c] - r0[c]) * t) };
        for j in 0..steps {
            let (ra, rm, rb) = (
                at(j as f64 / steps as f64),
                at((j as f64 + 0.5) / steps as f64),
                at((j + 1) as f64 / steps as f64),
            );
            let (_, between, wheel) = self.nl_forces(nl, m, &d, x, &ra);
            let acc = Self::nl_accelerations(m, x, &ra, &between, &wheel);
            let mut xm = *x;
            for i in 0..N {
                xm[i] += 0.5 * h * x[N + i];
                xm[N + i] += 0.5 * h * acc[i];
            }
            let (_, between, wheel) = self.nl_forces(nl, m, &d, &xm, &rm);
            let mut next = [0.0; NS];
            for (col, &xj) in m.phi.iter().zip(x.iter()) {
                for (v, ci) in next.iter_mut().zip(col) {
                    *v += ci * xj;
                }
            }
            for c in 0..C {
                let dr = rb[c] - ra[c];
                for ((v, g1), g2) in next.iter_mut().zip(&m.g1[c]).zip(&m.g2[c]) {
                    *v += g1 * ra[c] + g2 * dr;
                }
                for ((v, gf), gt) in next.iter_mut().zip(&m.gf[c]).zip(&m.gt[c]) {
                    *v += gf * between[c] + gt * wheel[c];
                }
            }
            *x = next;
        }
    }

    /// The signals with the nonlinear corners' forces (the spring force
    /// of a corner includes its stops').
    fn nl_signals(
        &self,
        nl: &Nonlinear<N, NS, C>,
        x: &[f64; NS],
        r: [f64; C],
        u: &[Command; C],
    ) -> CarSignals<N, NS, C> {
        let m = self.sub_mode(nl, u);
        let d = Self::resolve(nl, m, u);
        let (damper, between, wheel) = self.nl_forces(nl, m, &d, x, &r);
        let acc = Self::nl_accelerations(m, x, &r, &between, &wheel);
        let spring_force = std::array::from_fn(|c| {
            let g = &self.rows[c];
            let (s, v) = (Self::dot(g, &x[..N]), Self::dot(g, &x[N..]));
            m.ks[c] * s
                + nl.corners[c]
                    .stops
                    .as_ref()
                    .map_or(0.0, |st| st.force(s, v))
        });
        CarSignals {
            x: *x,
            acc,
            road: r,
            damper_force: damper,
            spring_force,
        }
    }
}

/// Why a car plant never sees [`Command::Spring`]: its modes are its
/// designs' combinations, and the corner loop refuses a law that commands
/// a stiffness between designs before the first step.
const NO_SPRING: &str = "a spring command on a car plant (the corner loop refuses it)";

impl<M: CornerModel<N, C>, const N: usize, const NS: usize, const C: usize> Plant
    for CarPlant<M, N, NS, C>
{
    type State = [f64; NS];
    type Road = [f64; C];
    type Command = [Command; C];
    type Signals = CarSignals<N, NS, C>;

    fn dt(&self) -> f64 {
        self.dt
    }

    #[inline]
    fn signals(&self, x: &[f64; NS], r: [f64; C], u: &[Command; C]) -> CarSignals<N, NS, C> {
        if let Some(nl) = &self.nl {
            if !(nl.linear_damper && self.in_region(nl, x, &r)) {
                return self.nl_signals(nl, x, r, u);
            }
            return self.linear_signals(x, r, &Self::as_linear(nl, u));
        }
        self.linear_signals(x, r, u)
    }

    #[inline]
    fn step(&mut self, x: &mut [f64; NS], r0: [f64; C], r1: [f64; C], u: &[Command; C]) {
        if let Some(nl) = &self.nl {
            if nl.linear_damper && self.in_region(nl, x, &r0) {
                let start = *x;
                self.linear_step(x, r0, r1, &Self::as_linear(nl, u));
                if self.in_region(nl, x, &r1) {
                    return;
                }
                *x = start;
            }
            return self.nl_step(nl, x, r0, r1, u);
        }
        self.linear_step(x, r0, r1, u)
    }
}

impl<M: CornerModel<N, C>, const N: usize, const NS: usize, const C: usize> CarPlant<M, N, NS, C> {
    /// The linear car's signals (module doc).
    #[inline]
    fn linear_signals(&self, x: &[f64; NS], r: [f64; C], u: &[Command; C]) -> CarSignals<N, NS, C> {
        let m = self.mode(u);
        let acc = self.accelerations(m, x, &r, u);
        let (extra, _) = self.extra(m, x, u);
        let damper_force =
            std::array::from_fn(|c| m.cs[c] * Self::dot(&self.rows[c], &x[N..]) + extra[c]);
        let spring_force = std::array::from_fn(|c| m.ks[c] * Self::dot(&self.rows[c], &x[..N]));
        CarSignals {
            x: *x,
            acc,
            road: r,
            damper_force,
            spring_force,
        }
    }

    /// The linear car's step (module doc).
    #[inline]
    fn linear_step(&self, x: &mut [f64; NS], r0: [f64; C], r1: [f64; C], u: &[Command; C]) {
        let m = self.mode(u);
        let (extra, any) = self.extra(m, x, u);
        // F̄ at the step's midpoint (module doc), before x moves.
        let fbar: [f64; C] = if any {
            let acc = self.accelerations(m, x, &r0, u);
            let half = 0.5 * self.dt;
            std::array::from_fn(|c| match u[c] {
                Command::Design(_) => 0.0,
                Command::Damping { c: coeff, .. } => {
                    let g = &self.rows[c];
                    (coeff - m.cs[c]) * (Self::dot(g, &x[N..]) + half * Self::dot(g, &acc))
                }
                Command::Force { .. } => extra[c],
                Command::Spring { .. } => unreachable!("{NO_SPRING}"),
            })
        } else {
            [0.0; C]
        };
        // The exact step, in [`super::mdof::Discrete::step`]'s order.
        let mut next = [0.0; NS];
        for (col, &xj) in m.phi.iter().zip(x.iter()) {
            for (v, ci) in next.iter_mut().zip(col) {
                *v += ci * xj;
            }
        }
        for j in 0..C {
            let dr = r1[j] - r0[j];
            if self.summation == Summation::Columns {
                for ((v, c1), c2) in next.iter_mut().zip(&m.g1[j]).zip(&m.g2[j]) {
                    *v += c1 * r0[j] + c2 * dr;
                }
                continue;
            }
            for (v, ci) in next.iter_mut().zip(&m.g1[j]) {
                *v += ci * r0[j];
            }
            for (v, ci) in next.iter_mut().zip(&m.g2[j]) {
                *v += ci * dr;
            }
        }
        if any {
            for (col, f) in m.gf.iter().zip(fbar) {
                for (v, ci) in next.iter_mut().zip(col) {
                    *v += ci * f;
                }
            }
        }
        *x = next;
    }
}

/// Roads and fixtures of the corner tests ([`crate::vehicles::corners`], the law
/// matrix).
#[cfg(test)]
pub(crate) mod testkit {
    use super::CornerModel;
    use crate::error::ModelError;
    use crate::road::{Band, Course, Segment};
    use crate::vehicle::{Suspension, Vehicle};
    use crate::vehicles::mdof::Mdof;
    use nalgebra::DMatrix;

    /// The quarter car as a one-corner car (coordinates `[z_s, z_us]`,
    /// its own suspension the thesis' 26.4 kN/m, 3 kN·s/m).
    #[derive(Debug, Clone, Copy)]
    pub(crate) struct QuarterCorner(pub Vehicle);

    impl CornerModel<2, 1> for QuarterCorner {
        const NAME: &'static str = "quarter_car";
        const CORNERS: [&'static str; 1] = ["corner"];
        fn model_with(&self, s: &[Suspension; 1]) -> Mdof {
            let (v, ks, cs) = (self.0, s[0].ks(), s[0].cs());
            Mdof::new(
                vec![v.ms(), v.mus()],
                DMatrix::from_row_slice(2, 2, &[ks, -ks, -ks, ks + v.kt()]),
                DMatrix::from_row_slice(2, 2, &[cs, -cs, -cs, cs]),
                DMatrix::from_row_slice(2, 1, &[0.0, v.kt()]),
            )
        }
        fn own_suspensions(&self) -> [Suspension; 1] {
            [Suspension::new(26400.0, 3000.0).unwrap()]
        }
        fn stroke_rows(&self) -> [[f64; 2]; 1] {
            [[1.0, -1.0]]
        }
        fn corner_vehicle(&self, _c: usize) -> Result<Vehicle, ModelError> {
            Ok(self.0)
        }
        fn corner_x(&self) -> [f64; 1] {
            [0.0]
        }
        fn ahead(&self) -> [Option<usize>; 1] {
            [None]
        }
    }
    use crate::vehicles::fullcar::FullCar;
    use crate::vehicles::halfcar::tracks;
    use crate::vehicles::track::{Coherence, Track, TrackPair, segment_speeds, synthesize_pair};

    /// A course of `seconds` at 72 km/h in four equal stretches of ISO
    /// 8608 classes C, A, B, A, so road-classifying laws switch (the lookup
    /// table first decides after 15 s: give it 10 s a stretch).
    pub(crate) fn course(seconds: f64) -> Course {
        Course {
            segments: [256e-6, 16e-6, 64e-6, 16e-6]
                .iter()
                .map(|&g| Segment::new(g, 72.0, seconds / 4.0).unwrap())
                .collect(),
        }
    }

    /// Front and rear tracks of the half car with wheelbase `l` \[m\].
    pub(crate) fn half_tracks(seconds: f64, dt: f64, l: f64, seed: u64) -> (Track, Track) {
        tracks(&course(seconds), dt, Band::THESIS, seed, l).unwrap()
    }

    /// The full car's four tracks (LF, RF, LR, RR): left and right with an
    /// exponential coherence, the rear a wheelbase later.
    pub(crate) fn full_tracks(seconds: f64, dt: f64, car: &FullCar, seed: u64) -> [Track; 4] {
        let c = course(seconds);
        let p = car.params();
        let front = synthesize_pair(
            &c,
            dt,
            Band::THESIS,
            seed,
            Coherence::Exponential { rho: 2.0 },
            p.track,
        )
        .unwrap();
        let rear: TrackPair = front.delayed(&segment_speeds(&c), p.wheelbase).unwrap();
        [front.left, front.right, rear.left, rear.right]
    }
}

#[cfg(test)]
mod tests {
    use super::testkit::{full_tracks, half_tracks};
    use super::*;
    use crate::sim::rms;
    use crate::vehicles::track::TrackPair;
    use crate::vehicles::{fullcar, halfcar};

    fn close(a: &[f64], b: &[f64], tol: f64, what: &str) {
        assert_eq!(a.len(), b.len(), "{what}");
        let scale = rms(b);
        let worst = a
            .iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(worst <= tol * scale, "{what}: {worst:e} vs rms {scale:e}");
    }

    /// Runs `plant` under fixed commands `u` from its stationary state.
    fn hold<M: CornerModel<N, C>, const N: usize, const NS: usize, const C: usize>(
        plant: &mut CarPlant<M, N, NS, C>,
        tracks: [&Track; C],
        u: [Command; C],
    ) -> Vec<CarSignals<N, NS, C>> {
        let mut x = plant.stationary_state(&tracks, &u);
        let n = tracks[0].steps();
        let mut out = Vec::with_capacity(n);
        for k in 0..n {
            let r0 = tracks.map(|t| t.elevation[k]);
            let r1 = tracks.map(|t| t.elevation[k + 1]);
            out.push(plant.signals(&x, r0, &u));
            plant.step(&mut x, r0, r1, &u);
        }
        out
    }

    /// The passive half and full car on the design-table plant (one design
    /// a corner, the forces' summation) equal the passive simulators
    /// ([`halfcar::simulate`], [`fullcar::simulate`]: the passive plant's
    /// column summation, module doc) within 1e-9 of each signal's RMS, at
    /// every sample of a 12 s road: bounce and pitch accelerations, every
    /// corner's stroke, tyre deflection and wheel acceleration (through the
    /// corner view). The two orders of one sum, not one code twice: they
    /// differ in the last bits (asserted).
    #[test]
    fn passive_cars_match_the_passive_simulators() {
        let car = HalfCar::suv();
        let (f, r) = half_tracks(12.0, 1e-3, car.wheelbase(), 3);
        let want = halfcar::simulate(&car, &f, &r).unwrap();
        let own = car.own_suspensions().map(|s| vec![s]);
        let mut plant: HalfCarPlant = CarPlant::new(car, own, 1e-3).unwrap();
        let got = hold(&mut plant, [&f, &r], [Command::Design(0); 2]);
        assert!(
            got.iter()
                .zip(&want.bounce_accel)
                .any(|(g, w)| g.acc[0] != *w),
            "two summations, not one"
        );
        let col = |g: &dyn Fn(&CarSignals<4, 8, 2>) -> f64| got.iter().map(g).collect::<Vec<_>>();
        close(
            &col(&|s| s.acc[0]),
            &want.bounce_accel,
            1e-9,
            "bounce accel",
        );
        close(&col(&|s| s.acc[1]), &want.pitch_accel, 1e-9, "pitch accel");
        for (c, axle) in [&want.front, &want.rear].into_iter().enumerate() {
            let view = |g: &dyn Fn(&QuarterSignals) -> f64| {
                got.iter()
                    .map(|s| g(&plant.corner(s, c)))
                    .collect::<Vec<_>>()
            };
            close(
                &view(&|q| q.outputs.suspension_deflection),
                &axle.suspension_deflection,
                1e-9,
                "stroke",
            );
            close(
                &view(&|q| q.outputs.tire_deflection),
                &axle.tire_deflection,
                1e-9,
                "tyre",
            );
            close(
                &view(&|q| q.outputs.unsprung_accel),
                &axle.unsprung_accel,
                1e-9,
                "wheel accel",
            );
            close(
                &view(&|q| q.outputs.sprung_accel),
                &axle.body_accel,
                1e-9,
                "body point accel",
            );
        }

        let car = FullCar::suv();
        let t = full_tracks(12.0, 1e-3, &car, 5);
        let want = fullcar::simulate(
            &car,
            &TrackPair {
                left: t[0].clone(),
                right: t[1].clone(),
            },
            &TrackPair {
                left: t[2].clone(),
                right: t[3].clone(),
            },
        )
        .unwrap();
        let own = car.own_suspensions().map(|s| vec![s]);
        let mut plant: FullCarPlant = CarPlant::new(car, own, 1e-3).unwrap();
        let got = hold(
            &mut plant,
            [&t[0], &t[1], &t[2], &t[3]],
            [Command::Design(0); 4],
        );
        let col = |i: usize| got.iter().map(|s| s.acc[i]).collect::<Vec<_>>();
        close(&col(0), &want.bounce_accel, 1e-9, "bounce accel");
        close(&col(1), &want.pitch_accel, 1e-9, "pitch accel");
        close(&col(2), &want.roll_accel, 1e-9, "roll accel");
        for (c, w) in want.wheels.iter().enumerate() {
            let view = |g: &dyn Fn(&QuarterSignals) -> f64| {
                got.iter()
                    .map(|s| g(&plant.corner(s, c)))
                    .collect::<Vec<_>>()
            };
            close(
                &view(&|q| q.outputs.suspension_deflection),
                &w.suspension_deflection,
                1e-9,
                "stroke",
            );
            close(
                &view(&|q| q.outputs.tire_deflection),
                &w.tire_deflection,
                1e-9,
                "tyre",
            );
            close(
                &view(&|q| q.outputs.sprung_accel),
                &w.body_accel,
                1e-9,
                "body point accel",
            );
        }
    }

    /// The force-input path is second order: every corner of the half car
    /// holding `c = 2.5 cs` by a coefficient command on the `(ks, cs)`
    /// design, against the exact discretisation of `(ks, 2.5 cs)`; the
    /// largest bounce-acceleration error over a 6 s road falls by a factor
    /// in [3, 5] when `h` halves (1 ms → 0.5 ms; ≈ 4 for second order), and
    /// is below 1 % of the signal's RMS at 1 ms.
    #[test]
    fn coefficient_path_is_second_order() {
        let car = HalfCar::suv();
        let own = car.own_suspensions();
        let stiff = own.map(|s| Suspension::new(s.ks(), 2.5 * s.cs()).unwrap());
        let err = |dt: f64| {
            let (f, r) = half_tracks(6.0, dt, car.wheelbase(), 9);
            let mut exact: HalfCarPlant = CarPlant::new(car, stiff.map(|s| vec![s]), dt).unwrap();
            let mut path: HalfCarPlant = CarPlant::new(car, own.map(|s| vec![s]), dt).unwrap();
            let u = std::array::from_fn(|c| Command::Damping {
                design: 0,
                c: stiff[c].cs(),
            });
            let want = hold(&mut exact, [&f, &r], [Command::Design(0); 2]);
            let got = hold(&mut path, [&f, &r], u);
            let a: Vec<f64> = want.iter().map(|s| s.acc[0]).collect();
            let worst = want
                .iter()
                .zip(&got)
                .map(|(w, g)| (w.acc[0] - g.acc[0]).abs())
                .fold(0.0, f64::max);
            (worst, rms(&a))
        };
        let (e1, scale) = err(1e-3);
        let (e2, _) = err(0.5e-3);
        let ratio = e1 / e2;
        assert!(e1 < 0.01 * scale, "error {e1:e} vs rms {scale:e}");
        assert!((3.0..=5.0).contains(&ratio), "ratio {ratio}");
    }

    /// Modes are built on first use only, and a table too large is refused.
    #[test]
    fn modes_are_built_on_use_and_bounded() {
        let car = HalfCar::suv();
        let s = car.own_suspensions()[0];
        let plant: HalfCarPlant = CarPlant::new(car, [vec![s; 4], vec![s; 4]], 1e-3).unwrap();
        assert_eq!(plant.modes.len(), 16);
        assert!(plant.modes.iter().all(|m| m.get().is_none()));
        let x = [0.0; 8];
        plant.signals(&x, [0.0; 2], &[Command::Design(1), Command::Design(3)]);
        assert_eq!(plant.modes.iter().filter(|m| m.get().is_some()).count(), 1);
        assert!(plant.modes[4 + 3].get().is_some());
        let full = FullCar::suv();
        let e = FullCarPlant::new(full, std::array::from_fn(|_| vec![s; 9]), 1e-3).unwrap_err();
        assert_eq!(e.symbol, "designs");
    }
}
