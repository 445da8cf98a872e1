//! What a run of the pneumatic quarter car records beyond the loop's
//! samples ([`PneumaticRun`]), observed on the one loop
//! ([`crate::closed_loop::run_observed`] on a [`PneumaticPlant`]): the
//! [`PneumaticObserver`] sees every sample with the plant's state there
//! and keeps what the pipeline's `pneumatic_run` node writes.
//!
//! **Per sample `n`** (the state `(x, Π)` the sample's signals come from,
//! before the step from `n`; `i` the design the applied command names):
//!
//! * the loop's outputs (sprung and unsprung acceleration, suspension
//!   deflection `z`, tyre deflection) and `i` as the state id
//!   ([`crate::sim::History`]'s fields, so the evaluation's part metrics
//!   apply);
//! * the chamber pressures `p1`, `p2` at `(z, Π)`
//!   ([`PneumaticState::pressures`]);
//! * `ks`: the small-signal stiffness at ride height of the charge in
//!   force over the step from `n` ([`PneumaticPlant::charge_over_step`]),
//!   `k(0, Π) = n p1(0) A1²/V1(0) + n p2(0) A2²/V2(0)`
//!   ([`super::DualChamberSpring::ride_height_stiffness`]): with
//!   [`super::Valving::Instant`] the commanded design's, with
//!   [`super::Valving::Flow`] it lags the design while the valves drive the
//!   charge (the loop's own [`crate::closed_loop::Sample::ks`] is the
//!   commanded design's);
//! * a [`SwitchEvent`] where the command changes the spring
//!   ([`PneumaticPlant::changes_spring`], section below);
//! * one count in `outside_stroke` when `|z|` exceeds half the stroke
//!   ([`super::DualChamberSpring::within_stroke`]).
//!
//! At the end, the damper energy of the state the run ends in
//! ([`PneumaticState::damper_energy`]: `∫ F_d ż_def dt`, trapezoidal rule
//! on the integration steps).
//!
//! ## Switch records
//!
//! At every change of the commanded `ks` a [`SwitchEvent`] records, at the
//! deflection `z` of that instant, the force step and the stored-energy
//! step of switching the air content at once to the new design,
//! `F(z, Π*) - F(z, Π)` and `E(z, Π*) - E(z, Π)`
//! ([`super::DualChamberSpring::potential`]), beside the linear spring's
//! `-Δk z` and `½ Δk z²`. With [`super::Valving::Instant`] that is the
//! step applied; with [`super::Valving::Flow`] it is the step an instant
//! switch would have applied there.

use super::PneumaticError;
use super::plant::{PneumaticPlant, PneumaticState};
use super::quarter::PneumaticCar;
use crate::closed_loop::{Sample, run_observed};
use crate::hardware::Hardware;
use crate::laws::Law;
use crate::plant::QuarterPlant;
use crate::road::Profile;
use crate::sim::History;

/// What a change of commanded stiffness does to the spring (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwitchEvent {
    /// Sample index of the decision.
    pub n: usize,
    /// Suspension deflection at the decision \[m\].
    pub deflection: f64,
    /// Design stiffness before \[N/m\].
    pub ks_from: f64,
    /// Design stiffness after \[N/m\].
    pub ks_to: f64,
    /// `F(z, Π*) - F(z, Π)` \[N\].
    pub force_step: f64,
    /// `E(z, Π*) - E(z, Π)` \[J\].
    pub energy_step: f64,
    /// Linear spring: `-(ks_to - ks_from) z` \[N\].
    pub linear_force_step: f64,
    /// Linear spring: `½ (ks_to - ks_from) z²` \[J\].
    pub linear_energy_step: f64,
}

/// Everything a pneumatic run records (module doc).
#[derive(Debug, Clone, Default)]
pub struct PneumaticRun {
    /// Outputs per sample; `state` is the index of the design in force over
    /// the step from each sample, `ks` the ride-height small-signal
    /// stiffness of the charge in force during that step (it lags the
    /// design with [`super::Valving::Flow`]).
    pub history: History,
    /// Bore-side pressure per sample \[Pa\].
    pub p1: Vec<f64>,
    /// Rod-side pressure per sample \[Pa\].
    pub p2: Vec<f64>,
    /// One record per change of commanded stiffness.
    pub switches: Vec<SwitchEvent>,
    /// Energy dissipated by the damper over the run, `∫ F_d (vs - vus) dt`
    /// \[J\], `F_d = c (vs - vus)` (trapezoidal rule on the integration
    /// steps, [`PneumaticState::damper_energy`]).
    pub damper_energy: f64,
    /// Samples at which the deflection was outside the stroke (no end stop
    /// is modelled: the count says how often one would have been hit).
    pub outside_stroke: usize,
}

/// Builds a [`PneumaticRun`] from the samples of
/// [`crate::closed_loop::run_observed`] on a [`PneumaticPlant`] (module
/// doc): [`Self::observe`] is the loop's sink, [`Self::finish`] takes the
/// state the run ends in.
#[derive(Debug, Clone)]
pub struct PneumaticObserver {
    run: PneumaticRun,
}

impl PneumaticObserver {
    /// An empty record at sample period `dt` \[s\] with room for `steps`
    /// samples.
    pub fn new(dt: f64, steps: usize) -> Self {
        Self {
            run: PneumaticRun {
                history: History {
                    dt,
                    sprung_accel: Vec::with_capacity(steps),
                    unsprung_accel: Vec::with_capacity(steps),
                    suspension_deflection: Vec::with_capacity(steps),
                    tire_deflection: Vec::with_capacity(steps),
                    state: Vec::with_capacity(steps),
                    ks: Vec::with_capacity(steps),
                },
                p1: Vec::with_capacity(steps),
                p2: Vec::with_capacity(steps),
                ..PneumaticRun::default()
            },
        }
    }

    /// Records sample `n` of a run on `plant`, `st` the state its signals
    /// come from (before the step from `n`).
    #[inline]
    pub fn observe(&mut self, n: usize, s: &Sample, plant: &PneumaticPlant, st: &PneumaticState) {
        let out = &s.signals.outputs;
        let spring = &plant.car().spring;
        let i = s.applied.design();
        if !spring.within_stroke(out.suspension_deflection) {
            self.run.outside_stroke += 1;
        }
        if let Some(ev) = switch_event(plant, st, i, n) {
            self.run.switches.push(ev);
        }
        let (p1, p2) = st.pressures();
        let h = &mut self.run.history;
        h.sprung_accel.push(out.sprung_accel);
        h.unsprung_accel.push(out.unsprung_accel);
        h.suspension_deflection.push(out.suspension_deflection);
        h.tire_deflection.push(out.tire_deflection);
        h.state.push(i as u8);
        h.ks.push(spring.ride_height_stiffness(&plant.charge_over_step(st, i)));
        self.run.p1.push(p1);
        self.run.p2.push(p2);
    }

    /// The record, with the damper energy of `last`, the state the run
    /// ends in.
    pub fn finish(mut self, last: &PneumaticState) -> PneumaticRun {
        self.run.damper_energy = last.damper_energy();
        self.run
    }
}

/// The record of commanding design `i` at `st` (sample `n`), if that
/// changes the spring (module doc): at `z` with the charge `Π` of `st`
/// and the target `Π*` of design `i`, `ΔF = F(z, Π*) - F(z, Π)`,
/// `ΔE = E(z, Π*) - E(z, Π)`, and the linear `-Δk z`, `½ Δk z²`.
fn switch_event(
    plant: &PneumaticPlant,
    st: &PneumaticState,
    i: usize,
    n: usize,
) -> Option<SwitchEvent> {
    if !plant.changes_spring(st, i) {
        return None;
    }
    let spring = &plant.car().spring;
    let (new, old) = (plant.design_charge(i), st.charge());
    let z = st.deflection();
    let (ks_from, ks_to) = (plant.design(st.design()).ks(), plant.design(i).ks());
    let dk = ks_to - ks_from;
    Some(SwitchEvent {
        n,
        deflection: z,
        ks_from,
        ks_to,
        force_step: spring.force_at(&new, z) - st.spring_force(),
        energy_step: spring.potential(&new, z) - spring.potential(&old, z),
        linear_force_step: -dk * z,
        linear_energy_step: 0.5 * dk * z * z,
    })
}

/// Runs `law` on `car` over `profile` through `hardware` (the plant built
/// from the law's designs at the profile's step,
/// [`crate::closed_loop::run_observed`]) and records the [`PneumaticRun`]
/// (module doc). Errors: the plant's ([`PneumaticPlant::new`]: the step,
/// a design out of the spring's reach), the loop's own, among them a
/// deflection at which a chamber volume vanishes
/// ([`PneumaticPlant`]'s `admits`).
pub fn simulate_pneumatic_run<L: Law + ?Sized>(
    car: &PneumaticCar,
    profile: &Profile,
    law: &mut L,
    hardware: &Hardware,
) -> Result<PneumaticRun, PneumaticError> {
    let mut plant = PneumaticPlant::new(car, &law.designs(), profile.dt)?;
    let mut obs = PneumaticObserver::new(profile.dt, profile.steps());
    let last = run_observed(&mut plant, profile, law, hardware, |n, s, p, st| {
        obs.observe(n, s, p, st)
    })?;
    Ok(obs.finish(&last))
}

/// The switch records of a linear run, from its stiffness and deflection
/// per sample (e.g. [`crate::closed_loop::LawHistory`]'s `ks` and
/// `suspension_deflection`): one per sample `n >= 1` whose stiffness
/// differs from the previous sample's, at the deflection recorded there,
/// with the linear spring's `-Δk z` and `½ Δk z²` in both the linear and
/// the pneumatic fields (the spring is linear).
pub fn linear_switch_events(ks: &[f64], suspension_deflection: &[f64]) -> Vec<SwitchEvent> {
    let mut out = Vec::new();
    for n in 1..ks.len() {
        let (k0, k1) = (ks[n - 1], ks[n]);
        if k1 != k0 {
            let z = suspension_deflection[n];
            let dk = k1 - k0;
            let (f, e) = (-dk * z, 0.5 * dk * z * z);
            out.push(SwitchEvent {
                n,
                deflection: z,
                ks_from: k0,
                ks_to: k1,
                force_step: f,
                energy_step: e,
                linear_force_step: f,
                linear_energy_step: e,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closed_loop::LawHistory;
    use crate::controller::{LookupSettings, LookupTable};
    use crate::laws::testkit::{
        switching_designs as designs, switching_thresholds, thesis_vehicle,
    };
    use crate::laws::{LookupTableLaw, Passive};
    use crate::pneumatic::plant::testkit::{thesis_flow, thesis_spring};
    use crate::pneumatic::quarter::{Integrator, Valving};
    use crate::pneumatic::simulate_pneumatic_law;
    use crate::pneumatic::spring::Charge;
    use crate::road::{Band, Course, Segment, synthesize};

    /// Three classes, 30 s each, that make the lookup table switch, then
    /// 5 s of a class E road at 72 km/h that takes the soft passive design
    /// past the stroke.
    fn profile() -> Profile {
        let course = Course {
            segments: vec![
                Segment::new(16e-6, 100.0, 30.0).unwrap(),
                Segment::new(1024e-6, 100.0, 30.0).unwrap(),
                Segment::new(64e-6, 100.0, 30.0).unwrap(),
                Segment::new(1024e-6, 72.0, 5.0).unwrap(),
            ],
        };
        synthesize(&course, 1e-3, Band::THESIS, 3).unwrap()
    }

    fn bits(a: &[f64]) -> Vec<u64> {
        a.iter().map(|x| x.to_bits()).collect()
    }

    /// The record of `law` on `car` over `p` against the loop's own samples
    /// `h` of the same law on the same plant and against the spring (the
    /// test below); returns the damper energy's deviation from the
    /// trapezoidal rule on the samples.
    fn check(
        what: &str,
        car: &PneumaticCar,
        p: &Profile,
        run: &PneumaticRun,
        h: &LawHistory,
    ) -> f64 {
        let spring = car.spring;
        let ms = car.vehicle.ms();
        let n_samples = p.steps();
        let r = &run.history;
        // The loop's samples, the state ids the designs in force.
        assert_eq!(r.dt.to_bits(), p.dt.to_bits(), "{what}");
        assert_eq!(bits(&r.sprung_accel), bits(&h.sprung_accel), "{what}");
        assert_eq!(bits(&r.unsprung_accel), bits(&h.unsprung_accel), "{what}");
        assert_eq!(
            bits(&r.suspension_deflection),
            bits(&h.suspension_deflection),
            "{what}"
        );
        assert_eq!(bits(&r.tire_deflection), bits(&h.tire_deflection), "{what}");
        assert_eq!(r.state, h.design, "{what}");
        assert_eq!(
            (r.ks.len(), run.p1.len(), run.p2.len()),
            (n_samples, n_samples, n_samples)
        );
        let sched = |ks: f64| spring.schedule(ks, ms).unwrap().charge();
        // One switch record where the loop's stiffness changes.
        let changes: Vec<usize> = (1..n_samples).filter(|&n| h.ks[n] != h.ks[n - 1]).collect();
        let at: Vec<usize> = run.switches.iter().map(|e| e.n).collect();
        assert_eq!(at, changes, "{what}");
        for e in &run.switches {
            let n = e.n;
            let z = h.suspension_deflection[n];
            assert_eq!(
                [e.deflection, e.ks_from, e.ks_to].map(f64::to_bits),
                [z, h.ks[n - 1], h.ks[n]].map(f64::to_bits),
                "{what}: {e:?}"
            );
            let dk = e.ks_to - e.ks_from;
            assert_eq!(e.linear_force_step, -dk * z);
            assert_eq!(e.linear_energy_step, 0.5 * dk * z * z);
            // F(z, Π*) - F(z, Π), the force before from the recorded
            // pressures.
            let before = spring.force(run.p1[n], run.p2[n]);
            assert_eq!(
                e.force_step,
                spring.force_at(&sched(e.ks_to), z) - before,
                "{what}"
            );
        }
        let rh = |c: &Charge| spring.ride_height_stiffness(c);
        let designs_ks: Vec<f64> = h.ks.iter().map(|k| rh(&sched(*k))).collect();
        if car.valving == Valving::Instant {
            // The charge is the schedule of the design in force: pressures
            // at the recorded deflection, the stiffness of the commanded
            // design's schedule, the energy step between two schedules.
            for n in 1..n_samples {
                let z = h.suspension_deflection[n];
                let (p1, p2) = spring.pressures(&sched(h.ks[n - 1]), z);
                assert_eq!(
                    [run.p1[n], run.p2[n]].map(f64::to_bits),
                    [p1, p2].map(f64::to_bits)
                );
            }
            assert_eq!(bits(&r.ks), bits(&designs_ks), "{what}");
            for e in &run.switches {
                let (to, from) = (sched(e.ks_to), sched(e.ks_from));
                let de =
                    spring.potential(&to, e.deflection) - spring.potential(&from, e.deflection);
                assert_eq!(e.energy_step, de, "{what}");
            }
        } else {
            // The charges `Π_i = p_i (V_i(z)/V_i(0))^n` from the recorded
            // pressures, and the stiffness, stay within the designs'
            // schedules (to rounding).
            let span = |xs: &mut dyn Iterator<Item = f64>| {
                xs.fold((f64::MAX, f64::MIN), |(l, u), x| (l.min(x), u.max(x)))
            };
            let inside =
                |x: f64, (l, u): (f64, f64)| x >= l * (1.0 - 1e-12) && x <= u * (1.0 + 1e-12);
            let targets: Vec<Charge> = h.ks.iter().map(|k| sched(*k)).collect();
            let (s1, s2) = (
                span(&mut targets.iter().map(|c| c.pi1)),
                span(&mut targets.iter().map(|c| c.pi2)),
            );
            let (v10, v20) = spring.ride_height_volumes();
            for n in 0..n_samples {
                let (v1, v2) = spring.volumes(h.suspension_deflection[n]);
                let c1 = run.p1[n] * (v1 / v10).powf(spring.n());
                let c2 = run.p2[n] * (v2 / v20).powf(spring.n());
                assert!(inside(c1, s1) && inside(c2, s2), "{what}: {n}");
            }
            let sk = span(&mut designs_ks.iter().copied());
            assert!(r.ks.iter().all(|k| inside(*k, sk)), "{what}");
            // 0.1 s after a switch (none in between) more than a quarter of
            // the stiffness' way from the design left to the one commanded
            // is still to go (ride-height stiffnesses of their schedules;
            // found: 0.64 and 0.41 of it).
            let ends = run.switches.iter().skip(1).map(|e| e.n).chain([n_samples]);
            for (e, end) in run.switches.iter().zip(ends) {
                let n = e.n + 100;
                if n < end {
                    let (from, to) = (designs_ks[e.n - 1], designs_ks[e.n]);
                    let left = (r.ks[n] - to) / (from - to);
                    assert!(left > 0.25, "{what}: {left} of the way left at {n}");
                }
            }
        }
        // Past the stroke: |z| above half the stroke.
        let outside = h
            .suspension_deflection
            .iter()
            .filter(|z| z.abs() > 0.5 * spring.stroke())
            .count();
        assert_eq!(run.outside_stroke, outside, "{what}");
        // Damper energy: the trapezoidal rule on the samples,
        // Σ ½ dt c_n (ż_n² + ż_{n+1}²) (the last step's end is not a sample).
        let trapezoid: f64 = (0..n_samples - 1)
            .map(|n| {
                0.5 * p.dt * h.damping[n] * (h.stroke_vel[n].powi(2) + h.stroke_vel[n + 1].powi(2))
            })
            .sum();
        (run.damper_energy / trapezoid - 1.0).abs()
    }

    /// The record agrees with the loop's own samples (the same law's
    /// `LawHistory` from the same loop on the same plant) and with the
    /// spring, for the lookup table on a course that makes it switch and a
    /// soft passive design that passes the stroke, instant and flow
    /// valving, both integrators, 1 and 3 steps per sample:
    /// * the outputs bit for bit, the state ids the designs in force;
    /// * one switch record at every change of the loop's `ks`, at its
    ///   deflection and stiffnesses, with `-Δk z`, `½ Δk z²` and
    ///   `F(z, Π*) - F(z, Π)` (the force before from the recorded
    ///   pressures);
    /// * instant valving: the pressures those of the schedule of the design
    ///   in force at the recorded deflection, `ks` the ride-height stiffness
    ///   of the commanded design's schedule and the energy step
    ///   `E(z, Π*_to) - E(z, Π*_from)`, bit for bit;
    /// * flow valving: the charges `p_i (V_i(z)/V_i(0))^n` from the recorded
    ///   pressures and `ks` within the range of the designs' schedules (to
    ///   1e-12), `ks` 0.1 s after a switch still more than a quarter of its
    ///   way from the design left;
    /// * `outside_stroke` the samples with `|z|` above half the stroke
    ///   (some for the passive design);
    /// * the damper energy within 1e-4 of the trapezoidal rule on the
    ///   samples, `Σ ½ dt c_n (ż_n² + ż_(n+1)²)` over the loop's coefficient
    ///   and stroke rate (found: 1.7e-5, the share of the last step, whose
    ///   end is no sample).
    #[test]
    fn the_record_agrees_with_the_loop_and_the_spring() {
        let v = thesis_vehicle();
        let p = profile();
        let lut = || LookupTable::new(LookupSettings::default(), switching_thresholds()).unwrap();
        let mut worst = 0.0f64;
        for valving in [Valving::Instant, thesis_flow()] {
            for integrator in [Integrator::Exponential, Integrator::Rk4] {
                for substeps in [1, 3] {
                    let car = PneumaticCar::new(v, thesis_spring(), valving, integrator, substeps)
                        .unwrap();
                    let name = if valving == Valving::Instant {
                        "instant"
                    } else {
                        "flow"
                    };
                    let what = format!("{name} {integrator:?} ×{substeps}");
                    let hw = &Hardware::IDEAL;
                    let run = simulate_pneumatic_run(
                        &car,
                        &p,
                        &mut LookupTableLaw::new(lut(), designs()),
                        hw,
                    )
                    .unwrap();
                    let h = simulate_pneumatic_law(
                        &car,
                        &p,
                        &mut LookupTableLaw::new(lut(), designs()),
                        hw,
                    )
                    .unwrap();
                    assert!(run.switches.len() >= 2, "{what}: the course must switch");
                    worst = worst.max(check(&format!("lookup, {what}"), &car, &p, &run, &h));

                    let s = designs()[0];
                    let run = simulate_pneumatic_run(&car, &p, &mut Passive::new(s), hw).unwrap();
                    let h = simulate_pneumatic_law(&car, &p, &mut Passive::new(s), hw).unwrap();
                    assert!(run.switches.is_empty() && run.outside_stroke > 0, "{what}");
                    worst = worst.max(check(&format!("passive, {what}"), &car, &p, &run, &h));
                }
            }
        }
        println!("damper energy against the trapezoidal rule on the samples: {worst:.2e}");
        assert!(worst < 1e-4, "damper energy {worst:e}");
    }
}
