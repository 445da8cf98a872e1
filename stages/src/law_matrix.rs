//! Every law on every model: the check that a controller added once runs
//! on every vehicle, or is refused with a named error, and never runs on a
//! model other than the one asked for.
//!
//! Models: the linear quarter car ([`crate::plant::QuarterCarPlant`]), the
//! pneumatic quarter car ([`crate::pneumatic::PneumaticPlant`], the thesis
//! car on its dual-chamber spring), the half car and the full car
//! ([`crate::vehicles::car_plant`], through the per-corner adapter of
//! [`crate::vehicles::corners`], each corner's law designed for that corner's
//! quarter car). Laws: every law of [`crate::laws::AnyLaw`]
//! ([`all_laws`]), on ideal hardware and on the realistic set (20 Hz
//! damper, 500 Hz control, noisy sensors with estimated velocities). The
//! road: 40 s at 72 km/h over four 10 s stretches of ISO 8608 classes C,
//! A, B, A (the lookup table first decides after 15 s: a 10 s window and a
//! 5 s dead band; a class D stretch
//! takes the pneumatic car, started in the stationary response of
//! `c_min`, past its chambers' reach, which the pneumatic run refuses). On the cars each law runs per corner and classified once (the first
//! corner's classification for all, the rear a wheelbase later).
//!
//! The rear axle's laws of [`crate::vehicles::preview`] (the clipped LQR
//! with the front road as preview, `preview`, and its no-preview twin,
//! `rear_lqr`; [`Control::RearLqr`]) are car laws: they run on the half and
//! the full car (each rear wheel previewing from the front wheel on its
//! side).
//!
//! **The expected refusals** ([`EXPECTED_REFUSALS`]): classifying once is
//! the lookup table's alone, so every other law is refused it on the half
//! and the full car; the rear laws need an axle ahead, so both quarter
//! cars refuse them; each refusal names the law and the model.
//!
//! Every law, the rear laws included, runs as a
//! [`crate::scenario::Scenario`], the one dispatch of a model and a law.
//! Each run must: finish; give finite signals at every sample; run on the
//! model asked for (the name the run's own arm reports, the plant's for a
//! car, and the number of corners the observer sees); run the law asked
//! for on every corner (the built laws' names); and, for every law but the
//! passive one, change its command on every corner at least once.

use crate::hardware::Hardware;
use crate::laws::testkit::{all_laws, realistic_hardware, thesis_vehicle};
use crate::laws::{DamperRange, LqrWeights};
use crate::plant::Command;
use crate::pneumatic::plant::testkit::{thesis_car, thesis_flow};
use crate::scenario::tests::scenario;
use crate::scenario::{Classify, Control, Model};
use crate::vehicles::fullcar::FullCar;
use crate::vehicles::halfcar::HalfCar;
use crate::vehicles::preview::RearLqr;
use crate::vehicles::track::Coherence;

/// Road length \[s\] and step \[s\].
const SECONDS: f64 = 40.0;
/// The full car's left–right coherence (as `full_tracks`).
const COHERENCE: Coherence = Coherence::Exponential { rho: 2.0 };
const DT: f64 = 1e-3;
/// The damper range of every semi-active law \[N·s/m\].
const DAMPER: [f64; 2] = [300.0, 4500.0];

/// `(model, law, classification)` pairs refused, and nothing else.
const EXPECTED_REFUSALS: &[(&str, &str, &str)] = &[
    ("half_car", "passive", "once"),
    ("half_car", "lookup_skyhook", "once"),
    ("half_car", "skyhook_on_off", "once"),
    ("half_car", "skyhook_continuous", "once"),
    ("half_car", "groundhook_on_off", "once"),
    ("half_car", "hybrid", "once"),
    ("half_car", "add", "once"),
    ("half_car", "sh_add", "once"),
    ("half_car", "clipped_lqr", "once"),
    ("full_car", "passive", "once"),
    ("full_car", "lookup_skyhook", "once"),
    ("full_car", "skyhook_on_off", "once"),
    ("full_car", "skyhook_continuous", "once"),
    ("full_car", "groundhook_on_off", "once"),
    ("full_car", "hybrid", "once"),
    ("full_car", "add", "once"),
    ("full_car", "sh_add", "once"),
    ("full_car", "clipped_lqr", "once"),
    ("quarter_car", "preview", "once"),
    ("quarter_car", "rear_lqr", "once"),
    ("pneumatic_quarter_car", "preview", "once"),
    ("pneumatic_quarter_car", "rear_lqr", "once"),
];

/// What a run reports about itself.
#[derive(Debug)]
struct Ran {
    /// The model the plant says it is.
    model: &'static str,
    /// Law name per corner.
    laws: Vec<&'static str>,
    /// Command changes per corner.
    changes: Vec<usize>,
    /// Samples run, and whether every signal was finite.
    samples: usize,
    finite: bool,
}

/// `spec` on `model` as a [`Scenario`] (the one dispatch of a model and a
/// law), over the matrix's road, and what the run says of itself.
fn through_scenario(
    model: Model,
    control: Control,
    hw: &Hardware,
    classify: Classify,
) -> Result<Ran, String> {
    let corners = model.corners();
    let s = scenario(model, control, classify, *hw, SECONDS);
    let (mut samples, mut finite) = (0, true);
    let mut changes = vec![0; corners];
    let mut last: Option<Vec<Command>> = None;
    let ran = s
        .run(|_, q| {
            assert_eq!(q.len(), corners, "corners seen");
            samples += 1;
            finite &= q.iter().all(|s| {
                let (o, q) = (&s.signals.outputs, &s.signals);
                [
                    o.sprung_accel,
                    o.unsprung_accel,
                    o.suspension_deflection,
                    o.tire_deflection,
                    q.body_vel,
                    q.wheel_vel,
                ]
                .iter()
                .all(|x| x.is_finite())
            });
            let u: Vec<Command> = q.iter().map(|s| s.applied).collect();
            if let Some(l) = &last {
                for c in 0..corners {
                    changes[c] += usize::from(changed(&l[c], &u[c]));
                }
            }
            last = Some(u);
        })
        .map_err(|e| e.to_string())?;
    Ok(Ran {
        model: ran.model,
        laws: ran.laws,
        changes,
        samples,
        finite,
    })
}

/// Whether a corner's command changed between two samples (a design, or
/// a coefficient to the bit).
fn changed(a: &Command, b: &Command) -> bool {
    match (a, b) {
        (Command::Damping { design: i, c: x }, Command::Damping { design: j, c: y }) => {
            i != j || x.to_bits() != y.to_bits()
        }
        _ => a != b,
    }
}

#[test]
fn every_law_runs_on_every_model() {
    let half = HalfCar::suv();
    let full = FullCar::suv();
    let steps = (SECONDS / DT).round() as usize;
    let mut refused = vec![];
    let mut ran = 0;
    for (hw_name, hw) in [
        ("ideal", Hardware::IDEAL),
        ("realistic", realistic_hardware()),
    ] {
        let check =
            |model: &'static str,
             law: &'static str,
             cl: &'static str,
             result: Result<Ran, String>,
             refused: &mut Vec<(&'static str, &'static str, &'static str, &'static str)>,
             ran: &mut usize| {
                match result {
                    Err(msg) => {
                        assert!(
                            msg.contains(law) && msg.contains(model),
                            "{model}/{law}/{cl}: the refusal names neither: {msg}"
                        );
                        refused.push((model, law, cl, hw_name));
                    }
                    Ok(r) => {
                        *ran += 1;
                        let what = format!("{model}/{law}/{cl}/{hw_name}");
                        assert_eq!(r.model, model, "{what} ran on another model");
                        assert!(r.laws.iter().all(|l| *l == law), "{what}: {:?}", r.laws);
                        assert_eq!(r.samples, steps, "{what}");
                        assert!(r.finite, "{what}: non-finite signals");
                        if law != "passive" {
                            assert!(
                                r.changes.iter().all(|&c| c > 0),
                                "{what}: a corner never changed its command: {:?}",
                                r.changes
                            );
                        }
                    }
                }
            };
        for spec in all_laws(DAMPER) {
            let law = spec.law_name();
            let v = thesis_vehicle();
            let law_of = Control::Law(spec);
            let pneumatic = Model::Pneumatic(thesis_car(v, thesis_flow()));
            let mut cases: Vec<(&str, &str, Result<Ran, String>)> = vec![
                (
                    "quarter_car",
                    "-",
                    through_scenario(Model::Quarter(v), law_of, &hw, Classify::PerCorner),
                ),
                (
                    "pneumatic_quarter_car",
                    "-",
                    through_scenario(pneumatic, law_of, &hw, Classify::PerCorner),
                ),
            ];
            for (cl, name) in [
                (Classify::PerCorner, "per_corner"),
                (Classify::Once, "once"),
            ] {
                cases.push((
                    "half_car",
                    name,
                    through_scenario(Model::Half(half), law_of, &hw, cl),
                ));
                cases.push((
                    "full_car",
                    name,
                    through_scenario(Model::Full(full, COHERENCE), law_of, &hw, cl),
                ));
            }
            if law == "passive" {
                // The preview law and its no-preview twin, once per hardware.
                for with in [true, false] {
                    let rear = Control::RearLqr(RearLqr {
                        weights: LqrWeights::diagonal(1.0, 1e5, 0.0, 1e-6),
                        range: DamperRange::new(DAMPER[0], DAMPER[1]).unwrap(),
                        preview: with,
                        preview_points: 8,
                    });
                    let name = rear.name();
                    let pneumatic = Model::Pneumatic(thesis_car(v, thesis_flow()));
                    for (model, m) in [
                        ("quarter_car", Model::Quarter(v)),
                        ("pneumatic_quarter_car", pneumatic),
                        ("half_car", Model::Half(half)),
                        ("full_car", Model::Full(full, COHERENCE)),
                    ] {
                        let result = through_scenario(m, rear, &hw, Classify::Once);
                        check(model, name, "once", result, &mut refused, &mut ran);
                    }
                }
            }
            for (model, cl, result) in cases {
                check(model, law, cl, result, &mut refused, &mut ran);
            }
        }
    }
    let mut got: Vec<(&str, &str, &str)> = refused
        .iter()
        .filter(|r| r.3 == "ideal")
        .map(|r| (r.0, r.1, r.2))
        .collect();
    let mut want = EXPECTED_REFUSALS.to_vec();
    got.sort();
    want.sort();
    assert_eq!(got, want, "refused pairings");
    assert_eq!(
        refused.len(),
        2 * EXPECTED_REFUSALS.len(),
        "refusals differ by hardware"
    );
    eprintln!(
        "every law on every model: {ran} runs, {} refusals (as expected)",
        refused.len()
    );
}
