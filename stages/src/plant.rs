//! The vehicle model as a [`Plant`] stepped in time, the [`Command`] a
//! controller hands it, and the first plant: today's exact linear quarter
//! car ([`QuarterCarPlant`]).
//!
//! **The trait.** A plant owns a state `x`, reads a road input `r` and a
//! command `u`, and advances one fixed step `h`:
//! `x[n+1] = step(x[n], r[n], r[n+1], u[n])`; at every sample it reports the
//! physical signals a sensor could see (`signals(x[n], r[n], u[n-1])`, with
//! the command that was in force over the step that just ended, so a
//! controller never sees the acceleration it is about to cause).
//!
//! **Why associated types.** The models that will implement [`Plant`]
//! differ in every dimension: the linear and an integrated nonlinear
//! quarter car have 4 (or a few more) states, one road track and one
//! damper; a half car has 4–6 states, two wheel tracks and two dampers; a
//! full car 7–14 states, four tracks and four dampers. Associated types let
//! each model name its own fixed-size arrays (`[f64; 4]`, `[f64; 2]`,
//! `[Command; 4]`, ...) so every step stays on the stack, is monomorphised
//! and needs no run-time size check, while one generic simulator loop
//! serves all models with the same road and command shapes. A single
//! const-generic trait (`Plant<const N: usize>`) cannot express the
//! derived sizes (`2N` for a Hamiltonian, `N` tracks of `M` states) on
//! stable Rust, and `Vec`-based states would put an allocation and a length
//! check into a 10 ns kernel.
//!
//! **Commands.** A controller either picks one of a fixed table of designs
//! `(ks_i, cs_i)` by index ([`Command::Design`]: the lookup table, on-off
//! laws), or sets a damper coefficient or force on top of a design's spring
//! ([`Command::Damping`], [`Command::Force`]: fast laws). Both run on the
//! same loop. A law whose stiffness moves between its designs' (the
//! thesis' switched car under a first-order stiffness lag) commands
//! [`Command::Spring`]: a design's damping with a stiffness of its own,
//! which a plant that holds any stiffness ([`QuarterPlant::holds_any_stiffness`])
//! discretises exactly on first use; the loop refuses such a law on any
//! other plant.
//!
//! **The linear quarter car** (state `x = [xs, vs, xus, vus]`, see
//! [`crate::sim`] for `A`, `B`). Every design of its table is discretised
//! once, exactly, with a first-order hold on the road (the 6×6 exponential
//! of [`crate::sim::Discrete`], the very same code as the thesis'
//! simulator), and is reached by index in O(1):
//!
//! ```text
//! Design(i):  x⁺ = Φ_i x + Γ1_i r[n] + Γ2_i (r[n+1] - r[n])
//! ```
//!
//! **Force-input path.** A coefficient `c` that changes every step cannot
//! be discretised exactly at each step (a 6×6 matrix exponential costs
//! some thousand times a step). The damper force is split into the part the design's own
//! damper `cs_i` produces, which stays inside `Φ_i`, and the rest
//! `F̄ = (c - cs_i)·ż_def`, which enters as a force input held over the
//! step:
//!
//! ```text
//! x⁺ = Φ_i x + Γ1_i r[n] + Γ2_i (r[n+1] - r[n]) + Γ_F,i F̄
//! Γ_F,i = ∫_0^h exp(A_i s) ds · b_F,   b_F = [0, -1/ms, 0, 1/mus]ᵀ
//! ```
//!
//! (`F = c·ż_def` pulls the body down and the wheel up in extension,
//! `ż_def = vs - vus`.) `Γ_F` is the last column of the 5×5 exponential
//! `exp([[A_i h, b_F h], [0, 0]])`. For fixed-spring laws the design is
//! `(ks, c_min)`, so `F̄` is the damper force above `c_min`, as in the
//! literature's force-input form.
//!
//! *Which value of `F̄` is held.* Holding `F̄` at its start-of-step value
//! `(c - cs_i)·ż_def[n]` is first order in `h`. We hold instead the force
//! at the step's midpoint, with the stroke rate predicted from the
//! accelerations at the start of the step (with `c` in force):
//! `F̄ = (c - cs_i)·(ż_def[n] + (h/2)·z̈_def[n⁺])`. Since
//! `∫_0^h e^{A(h-s)} b_F (s - h/2) ds = O(h³)`, this makes the step's
//! error `O(h³)` and the path second order in `h` for a coefficient held
//! over the step, at the cost of six flops (test: halving `h` divides the
//! error against the exact discretisation by ≈ 4). With `F̄ = 0`
//! (`c = cs_i`) the path is the exact discretisation. A [`Command::Force`]
//! (a force prescribed in parallel with the design's damper, used only by
//! check-only laws) is `F̄` itself, held over the step as commanded.
//!
//! The signals at the end of a coefficient step report the damper force
//! `c·ż_def` of the held coefficient, the physical damper the path
//! approximates.
//!
//! *Stability.* The path treats `F̄` explicitly: the step is stable while
//! `h·|c - cs_i|/m_e` stays well below 1, `m_e = ms·mus/(ms + mus)`. For
//! the reference car (400/50 kg, 300–3000 N·s/m, `h` = 0.5 ms) it is 0.03;
//! for the thesis car at 4500 N·s/m and 1 ms, 0.11.

use crate::error::{ModelError, within};
use crate::road::Profile;
use crate::sim::{Discrete, MAX_DT, Outputs, stationary_state};
use crate::vehicle::{QuarterCar, Suspension, Vehicle};
use nalgebra::SMatrix;

/// A vehicle model stepped in time by a road input and a command (module
/// doc). One value of `Self` holds the model's parameters and any
/// per-command cache; the state is a separate value so one plant can run
/// many simulations.
pub trait Plant {
    /// The state vector (e.g. `[f64; 4]` for the quarter car).
    type State: Copy;
    /// Road elevation(s) at one instant \[m\] (one per wheel track).
    type Road: Copy;
    /// What a controller commands for one step (one per damper).
    type Command: Copy;
    /// The physical signals at one sample, before any sensor model.
    type Signals: Copy;

    /// Time step `h` \[s\] the plant was discretised for.
    fn dt(&self) -> f64;

    /// Signals at a sample with state `x` and road `r`, with command `u`
    /// the one in force over the step that ended at this sample.
    fn signals(&self, x: &Self::State, r: Self::Road, u: &Self::Command) -> Self::Signals;

    /// Advances `x` by one step from road `r0` to `r1` (linear in between)
    /// under command `u`.
    fn step(&mut self, x: &mut Self::State, r0: Self::Road, r1: Self::Road, u: &Self::Command);
}

/// A controller's command for one step of a quarter-car plant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Command {
    /// Design `i` of the plant's table, exactly discretised: its stiffness
    /// and its damping.
    Design(usize),
    /// The stiffness of design `design` with damper coefficient `c`
    /// \[N·s/m\]; the damper force is `F = c·ż_def` (force-input path).
    Damping {
        /// Index of the design whose spring (and base damping) is used.
        design: usize,
        /// Damper coefficient \[N·s/m\].
        c: f64,
    },
    /// Design `design` (spring and damper `cs`) plus a prescribed force
    /// `force` \[N\] in parallel with its damper (positive in the sense of
    /// `c·ż_def`), held over the step: the damper force is
    /// `cs·ż_def + force`. Only check-only laws use it, since a semi-active
    /// damper cannot produce an arbitrary force.
    Force {
        /// Index of the design whose spring (and base damping) is used.
        design: usize,
        /// Force in parallel with the design's damper \[N\].
        force: f64,
    },
    /// The damping of design `design` with stiffness `ks` \[N/m\] (a
    /// spring on its way between two designs' stiffnesses), exactly
    /// discretised as a design of its own. Only plants that
    /// [`QuarterPlant::holds_any_stiffness`] accept it; laws that command
    /// it say so ([`crate::laws::Law::commands_spring`]).
    Spring {
        /// Index of the design whose damping is used.
        design: usize,
        /// Stiffness in force \[N/m\].
        ks: f64,
    },
}

impl Command {
    /// The index of the design whose spring the command uses.
    #[inline]
    pub fn design(&self) -> usize {
        match *self {
            Command::Design(i) => i,
            Command::Damping { design, .. }
            | Command::Force { design, .. }
            | Command::Spring { design, .. } => design,
        }
    }
}

/// Physical signals of a quarter car at one sample.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct QuarterSignals {
    /// Sprung and unsprung acceleration, suspension and tire deflection
    /// (the thesis simulator's outputs, same formulas).
    pub outputs: Outputs,
    /// Body velocity `ż_s = vs` \[m/s\].
    pub body_vel: f64,
    /// Wheel velocity `ż_us = vus` \[m/s\].
    pub wheel_vel: f64,
    /// Damper force `F` \[N\], positive when it resists extension
    /// (`F = c·ż_def` for a coefficient).
    pub damper_force: f64,
    /// Suspension force on the body `f = ks (z_us - z_s) - F` \[N\]
    /// (`outputs.sprung_accel = f / ms`).
    pub suspension_force: f64,
}

impl QuarterSignals {
    /// Stroke rate `ż_def = ż_s - ż_us` \[m/s\].
    #[inline]
    pub fn stroke_vel(&self) -> f64 {
        self.body_vel - self.wheel_vel
    }
}

/// The part of a quarter-car plant the closed loop needs beyond [`Plant`]:
/// its design table and its stationary start. An integrated nonlinear
/// quarter car implements the same trait.
pub trait QuarterPlant: Plant<Road = f64, Command = Command, Signals = QuarterSignals> {
    /// The number of designs in the table.
    fn designs(&self) -> usize;
    /// Sprung mass `ms` \[kg\] (the body accelerometer reads
    /// `suspension_force / ms`).
    fn sprung_mass(&self) -> f64;
    /// Design `i` of the table.
    fn design(&self, i: usize) -> Suspension;
    /// The state at `t = 0` for a start in the stationary response to the
    /// profile's first segment, with `u` in force.
    fn stationary_state(&self, profile: &Profile, u: &Command) -> Self::State;
    /// Whether the model holds at a sample with `signals`: the closed loop
    /// stops at the first sample it refuses, with this error, rather than
    /// run on with values the model does not describe (the pneumatic
    /// spring past a chamber's reach). The linear car holds everywhere.
    #[inline(always)]
    fn admits(&self, signals: &QuarterSignals) -> Result<(), ModelError> {
        let _ = signals;
        Ok(())
    }
    /// Whether the plant accepts [`Command::Spring`], a stiffness between
    /// its designs' (the linear car does; a plant that does not gets no
    /// such command: the loop refuses the law first).
    fn holds_any_stiffness(&self) -> bool {
        false
    }
    /// The stiffness a command holds \[N/m\]: its design's, or a
    /// [`Command::Spring`]'s own.
    #[inline(always)]
    fn stiffness(&self, u: &Command) -> f64 {
        match *u {
            Command::Spring { ks, .. } => ks,
            _ => self.design(u.design()).ks(),
        }
    }
}

/// One design of [`QuarterCarPlant`]: its exact discretisation and the
/// force-input column.
#[derive(Debug, Clone, Copy)]
struct DesignModel {
    exact: Discrete,
    gf: [f64; 4],
    ks: f64,
    cs: f64,
    suspension: Suspension,
    /// `(h/2)(1/ms + 1/mus)·ks` of the midpoint prediction.
    half_ks_m: f64,
}

/// Today's exact linear quarter car as a [`Plant`] (module doc).
#[derive(Debug, Clone)]
pub struct QuarterCarPlant {
    vehicle: Vehicle,
    dt: f64,
    /// `(h/2)(1/ms + 1/mus)` of the midpoint prediction.
    half_m: f64,
    /// `(h/2)·kt/mus` of the midpoint prediction.
    half_kt_mus: f64,
    designs: Vec<DesignModel>,
    /// The exact discretisations of [`Command::Spring`]'s met so far, each
    /// `(design, ks)` once, in the order met.
    springs: Vec<SpringModel>,
    /// The index in `springs` of the last one stepped (a lagging spring
    /// holds each value for a controller tick: the search runs only when
    /// it moves).
    last_spring: usize,
}

/// One [`Command::Spring`] of [`QuarterCarPlant`]: design `design`'s
/// damping with stiffness `ks` and its exact discretisation.
#[derive(Debug, Clone, Copy)]
struct SpringModel {
    design: usize,
    ks: f64,
    exact: Discrete,
}

/// The force-input column `Γ_F = ∫_0^h exp(A s) ds · b_F` of `car` at step
/// `dt`, from the 5×5 exponential `exp([[A h, b_F h], [0, 0]])` (module doc).
pub fn force_input_column(car: &QuarterCar, dt: f64) -> [f64; 4] {
    let (ms, mus, kt) = (car.vehicle.ms(), car.vehicle.mus(), car.vehicle.kt());
    let (ks, cs) = (car.suspension.ks(), car.suspension.cs());
    let a = [
        [0.0, 1.0, 0.0, 0.0],
        [-ks / ms, -cs / ms, ks / ms, cs / ms],
        [0.0, 0.0, 0.0, 1.0],
        [ks / mus, cs / mus, -(ks + kt) / mus, -cs / mus],
    ];
    let bf = [0.0, -1.0 / ms, 0.0, 1.0 / mus];
    let mut m = SMatrix::<f64, 5, 5>::zeros();
    for i in 0..4 {
        for j in 0..4 {
            m[(i, j)] = a[i][j] * dt;
        }
        m[(i, 4)] = bf[i] * dt;
    }
    let e = m.exp();
    std::array::from_fn(|i| e[(i, 4)])
}

/// Largest design table [`QuarterCarPlant`] accepts (design ids are
/// recorded as `u8`).
pub const MAX_DESIGNS: usize = 256;

impl QuarterCarPlant {
    /// Discretises every design of `designs` for `vehicle` at step `dt`
    /// \[s\] (`1e-6 <= dt <= 2e-3`, [`crate::sim::MAX_DT`]); the table must
    /// hold 1 to 256 designs.
    pub fn new(vehicle: Vehicle, designs: &[Suspension], dt: f64) -> Result<Self, ModelError> {
        let dt = within("time step", "dt", dt, "s", 1e-6, MAX_DT)?;
        if designs.is_empty() || designs.len() > MAX_DESIGNS {
            return Err(ModelError {
                quantity: "number of designs of a plant",
                symbol: "designs",
                value: designs.len() as f64,
                unit: "",
                allowed: format!("an integer in [1, {MAX_DESIGNS}]"),
            });
        }
        let half_m = 0.5 * dt * (1.0 / vehicle.ms() + 1.0 / vehicle.mus());
        let designs = designs
            .iter()
            .map(|&s| {
                let car = QuarterCar::new(vehicle, s);
                DesignModel {
                    exact: Discrete::new(&car, dt),
                    gf: force_input_column(&car, dt),
                    ks: s.ks(),
                    cs: s.cs(),
                    suspension: s,
                    half_ks_m: half_m * s.ks(),
                }
            })
            .collect();
        Ok(Self {
            vehicle,
            dt,
            half_m,
            half_kt_mus: 0.5 * dt * vehicle.kt() / vehicle.mus(),
            designs,
            springs: Vec::new(),
            last_spring: 0,
        })
    }

    /// The exact discretisation of design `design`'s damping with
    /// stiffness `ks`, made on first use (the 6×6 exponential of
    /// [`Discrete::new`], as for a design): the thesis simulator's cache of
    /// settings, keyed by the pair.
    #[inline]
    fn spring(&mut self, design: usize, ks: f64) -> &Discrete {
        let hit = |m: &SpringModel| m.design == design && m.ks.to_bits() == ks.to_bits();
        if !self.springs.get(self.last_spring).is_some_and(hit) {
            self.last_spring = match self.springs.iter().position(hit) {
                Some(i) => i,
                None => {
                    let cs = self.designs[design].cs;
                    let s = Suspension::new(ks, cs).unwrap_or(self.designs[design].suspension);
                    self.springs.push(SpringModel {
                        design,
                        ks,
                        exact: Discrete::new(&QuarterCar::new(self.vehicle, s), self.dt),
                    });
                    self.springs.len() - 1
                }
            };
        }
        &self.springs[self.last_spring].exact
    }

    /// The vehicle (masses and tire).
    pub fn vehicle(&self) -> Vehicle {
        self.vehicle
    }
}

impl Plant for QuarterCarPlant {
    type State = [f64; 4];
    type Road = f64;
    type Command = Command;
    type Signals = QuarterSignals;

    fn dt(&self) -> f64 {
        self.dt
    }

    /// The thesis simulator's outputs (the formulas of [`crate::sim`]; for a
    /// [`Command::Design`] or [`Command::Spring`] bit for bit the thesis
    /// simulator's arithmetic, `ks (xus - xs) + cs (vus - vs)`) plus the
    /// velocities and the damper force.
    #[inline(always)]
    fn signals(&self, x: &[f64; 4], r: f64, u: &Command) -> QuarterSignals {
        let v = &self.vehicle;
        let (ks, fd) = match *u {
            Command::Design(i) => {
                let d = &self.designs[i];
                (d.ks, d.cs * (x[1] - x[3]))
            }
            Command::Damping { design, c } => (self.designs[design].ks, c * (x[1] - x[3])),
            Command::Force { design, force } => {
                let d = &self.designs[design];
                (d.ks, d.cs * (x[1] - x[3]) + force)
            }
            Command::Spring { design, ks } => (ks, self.designs[design].cs * (x[1] - x[3])),
        };
        // cs·(vus - vs) = -(cs·(vs - vus)) exactly, so this is the thesis
        // simulator's `ks (xus - xs) + cs (vus - vs)` to the bit.
        let f_susp = ks * (x[2] - x[0]) - fd;
        QuarterSignals {
            outputs: Outputs {
                sprung_accel: f_susp / v.ms(),
                unsprung_accel: (v.kt() * (r - x[2]) - f_susp) / v.mus(),
                suspension_deflection: x[0] - x[2],
                tire_deflection: x[2] - r,
            },
            body_vel: x[1],
            wheel_vel: x[3],
            damper_force: fd,
            suspension_force: f_susp,
        }
    }

    #[inline(always)]
    fn step(&mut self, x: &mut [f64; 4], r0: f64, r1: f64, u: &Command) {
        let fbar = match *u {
            Command::Design(i) => {
                self.designs[i].exact.step(x, r0, r1);
                return;
            }
            Command::Damping { design, c } => {
                let d = &self.designs[design];
                // Midpoint stroke rate from the accelerations at t_n⁺ with
                // `c` in force (module doc): with f = ks (xus - xs) - c ż,
                // (h/2)(z̈_s - z̈_us) = (h/2)[(1/ms + 1/mus) f - (kt/mus)(r - xus)],
                // so F̄ = (c - cs)(a - b c) with a, b free of `c`: the
                // products that wait for the law are as few as possible.
                let zd = x[1] - x[3];
                let a = zd + (d.half_ks_m * (x[2] - x[0]) - self.half_kt_mus * (r0 - x[2]));
                let b = self.half_m * zd;
                let (dc, mid) = (c - d.cs, a - b * c);
                d.exact.step(x, r0, r1);
                for (xi, g) in x.iter_mut().zip(&d.gf) {
                    *xi += (g * dc) * mid;
                }
                return;
            }
            Command::Force { force, .. } => force,
            Command::Spring { design, ks } => {
                self.spring(design, ks).step(x, r0, r1);
                return;
            }
        };
        let d = &self.designs[u.design()];
        d.exact.step(x, r0, r1);
        for (xi, g) in x.iter_mut().zip(&d.gf) {
            *xi += g * fbar;
        }
    }
}

impl QuarterPlant for QuarterCarPlant {
    fn designs(&self) -> usize {
        self.designs.len()
    }

    fn sprung_mass(&self) -> f64 {
        self.vehicle.ms()
    }

    fn holds_any_stiffness(&self) -> bool {
        true
    }

    #[inline(always)]
    fn design(&self, i: usize) -> Suspension {
        self.designs[i].suspension
    }

    /// [`crate::sim::stationary_state`] of the linear car with the
    /// command's stiffness and damping (the design itself for a force
    /// command); rest if the profile has no harmonics.
    fn stationary_state(&self, profile: &Profile, u: &Command) -> [f64; 4] {
        let d = self.design(u.design());
        let s = match *u {
            Command::Damping { c, .. } if c.is_finite() && c >= 0.0 => {
                Suspension::new(d.ks(), c).unwrap_or(d)
            }
            Command::Spring { ks, .. } => Suspension::new(ks, d.cs()).unwrap_or(d),
            _ => d,
        };
        stationary_state(&QuarterCar::new(self.vehicle, s), profile).unwrap_or([0.0; 4])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::{Band, Course, Segment, synthesize};
    use crate::sim::rms;

    fn vehicle() -> Vehicle {
        Vehicle::new(400.0, 50.0, 250e3).unwrap()
    }

    fn profile(dt: f64, seconds: f64, seed: u64) -> Profile {
        let course = Course {
            segments: vec![Segment::new(256e-6, 72.0, seconds).unwrap()],
        };
        synthesize(&course, dt, Band::THESIS, seed).unwrap()
    }

    /// `Γ_F` against a second method: `A⁻¹ (Φ - I) b_F` (valid since `A` is
    /// invertible for `ks, kt > 0`), 1e-10 relative to its largest entry.
    #[test]
    fn force_column_matches_closed_form() {
        let car = QuarterCar::new(vehicle(), Suspension::new(20e3, 300.0).unwrap());
        let dt = 1e-3;
        let g = force_input_column(&car, dt);
        let (ms, mus, kt) = (400.0, 50.0, 250e3);
        let (ks, cs) = (20e3, 300.0);
        #[rustfmt::skip]
        let a = SMatrix::<f64, 4, 4>::from_row_slice(&[
            0.0, 1.0, 0.0, 0.0,
            -ks / ms, -cs / ms, ks / ms, cs / ms,
            0.0, 0.0, 0.0, 1.0,
            ks / mus, cs / mus, -(ks + kt) / mus, -cs / mus,
        ]);
        let phi = (a * dt).exp();
        let bf = nalgebra::SVector::<f64, 4>::new(0.0, -1.0 / ms, 0.0, 1.0 / mus);
        let expect = a.lu().solve(&((phi - SMatrix::identity()) * bf)).unwrap();
        let scale = expect.amax();
        for i in 0..4 {
            assert!(
                (g[i] - expect[i]).abs() < 1e-10 * scale,
                "{i}: {} vs {}",
                g[i],
                expect[i]
            );
        }
    }

    /// Force-input path with a coefficient held at `c` against the exact
    /// discretisation of `(ks, c)`: the suspension deflection's largest
    /// deviation over 10 s, relative to its RMS, falls by ≈ 4 when `h` is
    /// halved (second order, module doc; measured 6.1e-4 -> 1.5e-4), and
    /// is below 1e-3 at 1 ms.
    #[test]
    fn force_path_converges_second_order() {
        let v = vehicle();
        let base = Suspension::new(20e3, 300.0).unwrap();
        let target = Suspension::new(20e3, 3000.0).unwrap();
        let err = |dt: f64| {
            let p = profile(dt, 10.0, 4);
            let mut exact = QuarterCarPlant::new(v, &[target], dt).unwrap();
            let mut forced = QuarterCarPlant::new(v, &[base], dt).unwrap();
            let (ue, uf) = (
                Command::Design(0),
                Command::Damping {
                    design: 0,
                    c: 3000.0,
                },
            );
            let mut xe = exact.stationary_state(&p, &ue);
            let mut xf = forced.stationary_state(&p, &uf);
            assert_eq!(xe, xf);
            let (mut worst, mut z) = (0.0f64, Vec::with_capacity(p.steps()));
            for n in 0..p.steps() {
                z.push(xe[0] - xe[2]);
                worst = worst.max(((xe[0] - xe[2]) - (xf[0] - xf[2])).abs());
                let (r0, r1) = (p.elevation[n], p.elevation[n + 1]);
                exact.step(&mut xe, r0, r1, &ue);
                forced.step(&mut xf, r0, r1, &uf);
            }
            worst / rms(&z)
        };
        let (e1, e2) = (err(1e-3), err(0.5e-3));
        let order = (e1 / e2).log2();
        assert!(e1 < 1e-3, "error at 1 ms: {e1:e}");
        assert!(
            order > 1.8 && order < 2.2,
            "order {order}: {e1:e} -> {e2:e}"
        );
    }

    #[test]
    fn rejects_bad_tables_and_steps() {
        let s = Suspension::new(20e3, 300.0).unwrap();
        assert_eq!(
            QuarterCarPlant::new(vehicle(), &[], 1e-3)
                .unwrap_err()
                .symbol,
            "designs"
        );
        assert_eq!(
            QuarterCarPlant::new(vehicle(), &[s], 5e-3)
                .unwrap_err()
                .symbol,
            "dt"
        );
    }
}
