//! Control laws on the closed-loop simulator against the passive car on
//! the same loop (`passive_kernel`: `closed_loop::run` with `laws::Passive`,
//! the law inlined): time per simulated step,
//! ideal sensors and damper, the law at every step, on the reference car
//! (400 / 50 kg, 20 kN/m, 250 kN/m, 300–3000 N·s/m) over 20 s of a class D
//! road at 72 km/h, 2 kHz. Group `laws`: each law as an `AnyLaw` run by
//! `closed_loop::run_any` (one dispatch per run, the loop compiled for the law), the
//! way an experiment runner holds a law chosen at run time; group
//! `laws_dyn`: the same laws through `&mut dyn Law` (a virtual call per
//! step), for comparison. The plant and the law are built outside the timing.

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use stages::closed_loop::{run, run_any};
use stages::controller::{LookupSettings, LookupTable, Thresholds};
use stages::hardware::Hardware;
use stages::laws::{
    Add, AnyLaw, ClippedLqr, DamperRange, GroundhookOnOff, Hybrid, Law, LookupSkyhook,
    LookupTableLaw, LqrWeights, Passive, ShAdd, SkyhookContinuous, SkyhookOnOff,
};
use stages::plant::QuarterCarPlant;
use stages::road::{Band, Course, Profile, Segment, synthesize};
use stages::vehicle::{Suspension, Vehicle};
use std::hint::black_box;

fn vehicle() -> Vehicle {
    Vehicle::new(400.0, 50.0, 250e3).unwrap()
}

fn profile() -> Profile {
    let course = Course {
        segments: vec![Segment::new(256e-6, 72.0, 20.0).unwrap()],
    };
    synthesize(&course, 0.5e-3, Band::THESIS, 1).unwrap()
}

fn lookup() -> LookupTable {
    let t = Thresholds::new([
        [20.0, 10.0, 5.0],
        [16.0, 8.0, 4.0],
        [15.0, 7.5, 3.75],
        [12.0, 6.0, 3.0],
    ])
    .unwrap();
    LookupTable::new(LookupSettings::default(), t).unwrap()
}

fn table() -> [Suspension; 4] {
    [
        Suspension::new(20000.0, 1500.0).unwrap(),
        Suspension::new(22000.0, 2000.0).unwrap(),
        Suspension::new(26000.0, 2500.0).unwrap(),
        Suspension::new(30000.0, 3000.0).unwrap(),
    ]
}

type Group<'a> = criterion::BenchmarkGroup<'a, criterion::measurement::WallTime>;

fn bench_law(g: &mut Group<'_>, name: &str, law: &AnyLaw, p: &Profile, dynamic: bool) {
    let mut plant = QuarterCarPlant::new(vehicle(), &law.designs(), p.dt).unwrap();
    g.bench_function(name, |b| {
        b.iter_batched(
            || law.clone(),
            |mut l| {
                let mut acc = 0.0;
                let sink = |_: usize, s: &stages::closed_loop::Sample| {
                    acc += s.signals.outputs.sprung_accel * s.signals.outputs.sprung_accel
                };
                if dynamic {
                    let l: &mut dyn Law = &mut l;
                    run(&mut plant, p, l, &Hardware::IDEAL, sink).unwrap();
                } else {
                    run_any(&mut plant, p, &mut l, &Hardware::IDEAL, sink).unwrap();
                }
                black_box(acc)
            },
            BatchSize::SmallInput,
        )
    });
}

fn all_laws() -> Vec<(&'static str, AnyLaw)> {
    let v = vehicle();
    let ks = 20e3;
    let r = DamperRange::new(300.0, 3000.0).unwrap();
    let nominal = Suspension::new(ks, 1500.0).unwrap();
    let lqr = LqrWeights::diagonal(1.0, 1e5, 1e3, 1e-6);
    vec![
        ("passive", Passive::new(nominal).into()),
        (
            "lookup_table",
            LookupTableLaw::new(lookup(), table()).into(),
        ),
        ("skyhook_on_off", SkyhookOnOff::new(ks, r).unwrap().into()),
        (
            "skyhook_continuous",
            SkyhookContinuous::new(ks, r, 2500.0).unwrap().into(),
        ),
        (
            "groundhook_on_off",
            GroundhookOnOff::new(ks, r).unwrap().into(),
        ),
        ("hybrid", Hybrid::new(ks, r, 2500.0, 0.5).unwrap().into()),
        ("add", Add::new(ks, r).unwrap().into()),
        ("sh_add", ShAdd::new(ks, r, 1.5).unwrap().into()),
        (
            "clipped_lqr",
            ClippedLqr::new(v, ks, r, lqr).unwrap().into(),
        ),
        (
            "lookup_skyhook",
            LookupSkyhook::new(lookup(), table(), r, 2500.0)
                .unwrap()
                .into(),
        ),
    ]
}

fn laws(c: &mut Criterion) {
    let p = profile();
    let v = vehicle();
    let nominal = Suspension::new(20e3, 1500.0).unwrap();
    for (group, dynamic) in [("laws", false), ("laws_dyn", true)] {
        let mut g = c.benchmark_group(group);
        g.throughput(Throughput::Elements(p.steps() as u64));
        g.bench_function("passive_kernel", |b| {
            b.iter(|| {
                let mut acc = 0.0;
                let mut plant = QuarterCarPlant::new(v, &[nominal], p.dt).unwrap();
                run(
                    &mut plant,
                    &p,
                    &mut Passive::new(nominal),
                    &Hardware::IDEAL,
                    |_, x| {
                        let a = x.signals.outputs.sprung_accel;
                        acc += a * a
                    },
                )
                .unwrap();
                black_box(acc)
            })
        });
        for (name, law) in all_laws() {
            bench_law(&mut g, name, &law, &p, dynamic);
        }
        g.finish();
    }
}

criterion_group!(benches, laws);
criterion_main!(benches);
