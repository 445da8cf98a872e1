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
    use crate::controller::{LookupSettings, LookupTable, Switched};
    use crate::laws::testkit::{
        switching_designs as designs, switching_thresholds, thesis_vehicle,
    };
    use crate::laws::{LookupTableLaw, Passive};
    use crate::pneumatic::plant::testkit::{thesis_flow, thesis_spring};
    use crate::pneumatic::quarter::{Integrator, Valving};
    use crate::road::{Band, Course, Segment, synthesize};
    use crate::sim;
    use crate::vehicle::Suspension;

    fn lut() -> LookupTable {
        LookupTable::new(LookupSettings::default(), switching_thresholds()).unwrap()
    }

    /// Three classes, 30 s each, that make the lookup table switch, then
    /// 5 s of a class E road at 72 km/h that takes the soft passive design
    /// past the stroke.
    fn profile() -> crate::road::Profile {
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

    fn event_bits(e: &SwitchEvent) -> (usize, [u64; 7]) {
        (
            e.n,
            [
                e.deflection,
                e.ks_from,
                e.ks_to,
                e.force_step,
                e.energy_step,
                e.linear_force_step,
                e.linear_energy_step,
            ]
            .map(f64::to_bits),
        )
    }

    /// Every field of `new` is `old`'s bit for bit; the state ids differ
    /// by `id_offset` (the policy's id against the design index).
    fn assert_same_run(what: &str, old: &PneumaticRun, new: &PneumaticRun, id_offset: u8) {
        let (a, b) = (&old.history, &new.history);
        assert_eq!(a.dt.to_bits(), b.dt.to_bits(), "{what}: dt");
        assert_eq!(bits(&a.sprung_accel), bits(&b.sprung_accel), "{what}");
        assert_eq!(bits(&a.unsprung_accel), bits(&b.unsprung_accel), "{what}");
        assert_eq!(
            bits(&a.suspension_deflection),
            bits(&b.suspension_deflection),
            "{what}"
        );
        assert_eq!(bits(&a.tire_deflection), bits(&b.tire_deflection), "{what}");
        let ids: Vec<u8> = b.state.iter().map(|s| s + id_offset).collect();
        assert_eq!(a.state, ids, "{what}: state");
        assert_eq!(bits(&a.ks), bits(&b.ks), "{what}: ks");
        assert_eq!(bits(&old.p1), bits(&new.p1), "{what}: p1");
        assert_eq!(bits(&old.p2), bits(&new.p2), "{what}: p2");
        let ev = |r: &PneumaticRun| r.switches.iter().map(event_bits).collect::<Vec<_>>();
        assert_eq!(ev(old), ev(new), "{what}: switches");
        assert_eq!(
            old.damper_energy.to_bits(),
            new.damper_energy.to_bits(),
            "{what}: damper energy"
        );
        assert_eq!(old.outside_stroke, new.outside_stroke, "{what}");
    }

    /// The observer of the one loop records what `simulate_pneumatic` did:
    /// `LookupTableLaw` against `Switched` (no stiffness lag) and
    /// `laws::Passive` against `sim::Passive`, instant and flow valving,
    /// both integrators, 1 and 3 steps per sample: every field of the
    /// `PneumaticRun` bit for bit.
    #[test]
    fn the_observed_run_is_simulate_pneumatic() {
        let v = thesis_vehicle();
        let p = profile();
        for valving in [Valving::Instant, thesis_flow()] {
            for integrator in [Integrator::Exponential, Integrator::Rk4] {
                for substeps in [1, 3] {
                    let car = PneumaticCar::new(v, thesis_spring(), valving, integrator, substeps)
                        .unwrap();
                    let what = format!("{valving:?} {integrator:?} ×{substeps}");
                    let mut pol = Switched::new(lut(), designs(), p.dt, None).unwrap();
                    let old = super::super::simulate_pneumatic(&car, &p, &mut pol).unwrap();
                    let mut law = LookupTableLaw::new(lut(), designs());
                    let new = simulate_pneumatic_run(&car, &p, &mut law, &Hardware::IDEAL).unwrap();
                    assert!(old.switches.len() >= 2, "{what}: the course must switch");
                    assert_same_run(&format!("lookup, {what}"), &old, &new, 1);

                    let s = designs()[0];
                    let old =
                        super::super::simulate_pneumatic(&car, &p, &mut sim::Passive(s)).unwrap();
                    let new =
                        simulate_pneumatic_run(&car, &p, &mut Passive::new(s), &Hardware::IDEAL)
                            .unwrap();
                    assert!(
                        old.outside_stroke > 0,
                        "{what}: the course must pass the stroke"
                    );
                    assert_same_run(&format!("passive, {what}"), &old, &new, 0);
                }
            }
        }
        // Past the chambers' reach both stop with the same error.
        let car = crate::pneumatic::plant::testkit::thesis_car(v, Valving::Instant);
        let soft = Suspension::new(26400.0, 300.0).unwrap();
        let course = Course {
            segments: vec![Segment::new(2048e-6, 72.0, 20.0).unwrap()],
        };
        let p = synthesize(&course, 1e-3, Band::THESIS, 1).unwrap();
        let old = super::super::simulate_pneumatic(&car, &p, &mut sim::Passive(soft)).unwrap_err();
        let new = simulate_pneumatic_run(&car, &p, &mut Passive::new(soft), &Hardware::IDEAL)
            .unwrap_err();
        assert_eq!(old, new);
    }
}
