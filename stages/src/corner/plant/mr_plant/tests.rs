//! The MR quarter car: convergence of its step, every law running on it,
//! and what it refuses.

use super::*;
use crate::closed_loop::{plant_any_history, run_observed};
use crate::corner::mr::MrDamper;
use crate::corner::{CornerElements, Tyre};
use crate::estimators::testkit;
use crate::hardware::Hardware;
use crate::laws::testkit::{all_laws, lookup_parts};
use crate::laws::{DamperRange, Law, Passive, SkyhookContinuous};
use crate::road::{Band, Course, Segment, synthesize};

const DT: f64 = 1e-3;

fn corner() -> CornerElements {
    CornerElements {
        mr: Some(MrDamper {
            force_scale: 0.65,
            ..MrDamper::default()
        }),
        ..CornerElements::default()
    }
}

fn road(seconds: f64, seed: u64, gain: f64) -> Profile {
    let course = Course {
        segments: vec![Segment::new(256e-6, 72.0, seconds).unwrap()],
    };
    let mut p = synthesize(&course, DT, Band::THESIS, seed).unwrap();
    for z in &mut p.elevation {
        *z *= gain;
    }
    p
}

/// The end state of `law` over `p` on the MR car in `m` sub-steps.
fn end(
    law: &mut dyn FnMut() -> crate::laws::AnyLaw,
    p: &Profile,
    el: &CornerElements,
    m: usize,
) -> MrCornerState {
    let v = testkit::vehicle(504.5);
    let mut law = law();
    let mut plant = MrQuarterPlant::new(v, &law.designs(), DT, el)
        .unwrap()
        .with_substeps(m);
    run_observed(&mut plant, p, &mut law, &Hardware::IDEAL, |_, _, _, _| {}).unwrap()
}

fn distance(a: &MrCornerState, b: &MrCornerState) -> f64 {
    let d: f64 = a.car.iter().zip(&b.car).map(|(x, y)| (x - y).powi(2)).sum();
    d.sqrt()
}

/// The MR car's state after 3 s of a rough road converges as the
/// sub-step shrinks, for a passive design (fixed voltage) and for
/// continuous skyhook (a request through the inverse model each step):
/// against 64 sub-steps, every halving of the sub-step divides the error
/// by more than 2, and from 2 to 8 sub-steps the observed order is above
/// 1.5 (near 2 where the forces are smooth; the reversals of the damper's
/// relative motion are kinks the midpoint rule crosses).
#[test]
fn the_mr_car_converges_as_the_sub_step_shrinks() {
    let p = road(3.0, 4, 2.0);
    let el = CornerElements {
        tyre: Tyre::Unilateral,
        ..corner()
    };
    let ks = 26400.0;
    let r = DamperRange::new(1500.0, 4500.0).unwrap();
    let mut passive = || Passive::new(Suspension::new(ks, 3000.0).unwrap()).into();
    let mut sky = || SkyhookContinuous::new(ks, r, 4000.0).unwrap().into();
    for (name, law) in [
        (
            "passive",
            &mut passive as &mut dyn FnMut() -> crate::laws::AnyLaw,
        ),
        ("skyhook_continuous", &mut sky),
    ] {
        let reference = end(law, &p, &el, 64);
        let errs: Vec<f64> = [1, 2, 4, 8]
            .iter()
            .map(|&m| distance(&end(law, &p, &el, m), &reference))
            .collect();
        println!("{name} {errs:?}");
        for w in errs.windows(2) {
            assert!(w[0] / w[1] > 2.0, "{name}: {errs:?}");
        }
        let order = (errs[1] / errs[3]).log2() / 2.0;
        assert!(order > 1.5, "{name}: order {order}, {errs:?}");
    }
}

/// Every law runs on the MR car (both damper ranges, each design clipped
/// to the damper's band), its records finite and its damper force
/// dissipative on average.
#[test]
fn every_law_runs_on_the_mr_car() {
    let v = testkit::vehicle(504.5);
    let p = road(5.0, 1, 1.0);
    for damper in [[1500.0, 4500.0], [300.0, 4500.0]] {
        for spec in all_laws(damper) {
            let mut law = spec.build(&v, Some(&lookup_parts(&v))).unwrap();
            let mut plant = MrQuarterPlant::new(v, &law.designs(), DT, &corner()).unwrap();
            let h = plant_any_history(&mut plant, &p, &mut law, &Hardware::IDEAL).unwrap();
            assert!(
                h.sprung_accel.iter().all(|a| a.is_finite()),
                "{}",
                spec.law_name()
            );
            let power: f64 = h
                .damper_force
                .iter()
                .zip(&h.stroke_vel)
                .map(|(f, v)| f * v)
                .sum();
            assert!(power > 0.0, "{}: {power}", spec.law_name());
        }
    }
}

/// The MR damper is refused where it is not carried: beside a damper map,
/// on the half and full car, on the map's plant.
#[test]
fn the_mr_damper_is_refused_where_it_is_not_carried() {
    let both = CornerElements {
        damper: Some(crate::invariant_points::digressive_corner().damper.unwrap()),
        ..corner()
    };
    assert_eq!(both.validate().unwrap_err().field, "mr");
    let v = testkit::vehicle(504.5);
    let d = [Suspension::new(26400.0, 3000.0).unwrap()];
    assert!(NonlinearQuarterPlant::new(v, &d, DT, &corner()).is_err());
}
