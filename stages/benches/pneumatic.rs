//! The pneumatic quarter-car step (`Plant::step` of `PneumaticPlant` under
//! a design command) against the linear exact-discretisation step, both at
//! 1 ms over the same 10 000 road samples (seeded), with throughputs so
//! results read as steps per second.
//!
//! Variants of the pneumatic step (exponential integrator, one force
//! evaluation = two `powf` per step unless noted):
//! * `instant`: valves closed between instantaneous switches;
//! * `flow`: ISO 6358 valves active (a soft → stiff switch under way at the
//!   start of every batch);
//! * `flow_load_holding`: the same with the coordinated valves;
//! * `rk4_flow`: the RK4 reference integrator (four force evaluations);
//! * `powf_pair`: just the two `powf` of one force evaluation, to show
//!   where the time goes.
//!
//! Group `closed_loop_1ms`: continuous skyhook (26.4 kN/m, 1500–4500
//! N·s/m, `c_sky` 4000 N·s/m, a coefficient every step) through
//! `closed_loop::run` with ideal hardware over the same road, on the
//! pneumatic plant (`PneumaticPlant`, flow valving with load holding: the
//! coefficient path of `stages::pneumatic::plant`) and on the linear plant
//! (`QuarterCarPlant`) for comparison; plant and law built outside the
//! timing.
//!
//! Group `record_1ms`: the pipeline's `pneumatic_run` node's two runs over
//! the same road, recorded (`simulate_pneumatic_run`: the plant built from
//! the law's designs, the closed loop, the observer's pressures,
//! stiffness, switch records and damper energy), flow valving with load
//! holding: `passive_flow` (one design) and `lookup_flow` (the lookup
//! table over four designs).

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use stages::closed_loop::{Sample, run};
use stages::controller::{LookupSettings, LookupTable, Thresholds};
use stages::hardware::Hardware;
use stages::laws::{DamperRange, Law, LookupTableLaw, Passive, SkyhookContinuous};
use stages::plant::{Command, Plant, QuarterCarPlant, QuarterPlant};
use stages::pneumatic::{
    DualChamberSpring, Integrator, PneumaticCar, PneumaticPlant, PneumaticState, Valves, Valving,
    simulate_pneumatic_run,
};
use stages::road::{Band, Course, Profile, Segment, synthesize};
use stages::sim::Discrete;
use stages::vehicle::{QuarterCar, Suspension, Vehicle};
use std::hint::black_box;

const STEPS: usize = 10_000;

fn profile() -> Profile {
    let course = Course {
        segments: vec![Segment::new(256e-6, 100.0, STEPS as f64 * 1e-3).unwrap()],
    };
    synthesize(&course, 1e-3, Band::THESIS, 4).unwrap()
}

fn road() -> Vec<f64> {
    profile().elevation
}

/// The car on a soft and a stiff design, in the soft one's stationary
/// state: the first step under `Command::Design(1)` starts the switch.
fn plant(valving: Valving, integrator: Integrator) -> (PneumaticPlant, PneumaticState) {
    let v = Vehicle::new(504.5, 45.45, 170e3).unwrap();
    let car = PneumaticCar::new(
        v,
        DualChamberSpring::passenger_car(),
        valving,
        integrator,
        1,
    )
    .unwrap();
    let soft = Suspension::new(17600.0, 1500.0).unwrap();
    let stiff = Suspension::new(35200.0, 4500.0).unwrap();
    let plant = PneumaticPlant::new(&car, &[soft, stiff], 1e-3).unwrap();
    let st = plant.stationary_state(&profile(), &Command::Design(0));
    (plant, st)
}

fn steps(c: &mut Criterion) {
    let r = road();
    let mut g = c.benchmark_group("step_1ms");
    g.throughput(Throughput::Elements(STEPS as u64));

    let car = QuarterCar::new(
        Vehicle::new(504.5, 45.45, 170e3).unwrap(),
        Suspension::new(35200.0, 4500.0).unwrap(),
    );
    let d = Discrete::new(&car, 1e-3);
    g.bench_function("linear_exact", |b| {
        b.iter(|| {
            let mut x = [0.0; 4];
            for i in 0..STEPS {
                d.step(&mut x, r[i], r[i + 1]);
            }
            black_box(x)
        })
    });

    let valves = Valves::reference_set();
    let cases = [
        (
            "pneumatic_instant",
            Valving::Instant,
            Integrator::Exponential,
        ),
        (
            "pneumatic_flow",
            Valving::Flow(valves),
            Integrator::Exponential,
        ),
        (
            "pneumatic_flow_load_holding",
            Valving::Flow(valves.with_load_holding(true)),
            Integrator::Exponential,
        ),
        ("pneumatic_rk4_flow", Valving::Flow(valves), Integrator::Rk4),
    ];
    let stiff = Command::Design(1);
    for (name, valving, integrator) in cases {
        let (mut plant, start) = plant(valving, integrator);
        g.bench_function(name, |b| {
            b.iter_batched_ref(
                || start,
                |st| {
                    for i in 0..STEPS {
                        plant.step(st, r[i], r[i + 1], &stiff);
                    }
                    black_box(st.x())
                },
                BatchSize::SmallInput,
            )
        });
    }

    let ratios: Vec<f64> = (0..STEPS)
        .map(|i| 1.0 + 0.05 * (i as f64 * 1e-2).sin())
        .collect();
    g.bench_function("powf_pair", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for &q in &ratios {
                acc += black_box(q).powf(1.4) + black_box(2.0 - q).powf(1.4);
            }
            black_box(acc)
        })
    });
    g.finish();
}

/// `law` on `plant` over `p` through the closed loop (module doc).
fn bench_closed_loop<P: QuarterPlant>(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    plant: &mut P,
    law: &SkyhookContinuous,
    p: &Profile,
) {
    g.bench_function(name, |b| {
        b.iter_batched(
            || *law,
            |mut l| {
                let mut acc = 0.0;
                let sink = |_: usize, s: &Sample| {
                    acc += s.signals.outputs.sprung_accel * s.signals.outputs.sprung_accel
                };
                run(plant, p, &mut l, &Hardware::IDEAL, sink).unwrap();
                black_box(acc)
            },
            BatchSize::SmallInput,
        )
    });
}

fn closed_loop(c: &mut Criterion) {
    let p = profile();
    let v = Vehicle::new(504.5, 45.45, 170e3).unwrap();
    let range = DamperRange::new(1500.0, 4500.0).unwrap();
    let law = SkyhookContinuous::new(26400.0, range, 4000.0).unwrap();
    let mut g = c.benchmark_group("closed_loop_1ms");
    g.throughput(Throughput::Elements(p.steps() as u64));
    let car = PneumaticCar::new(
        v,
        DualChamberSpring::passenger_car(),
        Valving::Flow(Valves::reference_set().with_load_holding(true)),
        Integrator::Exponential,
        1,
    )
    .unwrap();
    let mut pneumatic = PneumaticPlant::new(&car, &law.designs(), p.dt).unwrap();
    bench_closed_loop(
        &mut g,
        "pneumatic_skyhook_continuous",
        &mut pneumatic,
        &law,
        &p,
    );
    let mut linear = QuarterCarPlant::new(v, &law.designs(), p.dt).unwrap();
    bench_closed_loop(&mut g, "linear_skyhook_continuous", &mut linear, &law, &p);
    g.finish();
}

/// The lookup table of four designs (Appendix C's settings).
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

fn record(c: &mut Criterion) {
    let p = profile();
    let v = Vehicle::new(504.5, 45.45, 170e3).unwrap();
    let mut g = c.benchmark_group("record_1ms");
    g.throughput(Throughput::Elements(p.steps() as u64));
    let car = PneumaticCar::new(
        v,
        DualChamberSpring::passenger_car(),
        Valving::Flow(Valves::reference_set().with_load_holding(true)),
        Integrator::Exponential,
        1,
    )
    .unwrap();
    let designs = [
        Suspension::new(20000.0, 2000.0).unwrap(),
        Suspension::new(22000.0, 2500.0).unwrap(),
        Suspension::new(28000.0, 3300.0).unwrap(),
        Suspension::new(35200.0, 4500.0).unwrap(),
    ];
    let hw = &Hardware::IDEAL;
    g.bench_function("passive_flow", |b| {
        b.iter(|| {
            let mut law = Passive::new(designs[2]);
            black_box(simulate_pneumatic_run(&car, &p, &mut law, hw).unwrap())
        })
    });
    g.bench_function("lookup_flow", |b| {
        b.iter_batched(
            || LookupTableLaw::new(lookup(), designs),
            |mut law| black_box(simulate_pneumatic_run(&car, &p, &mut law, hw).unwrap()),
            BatchSize::SmallInput,
        )
    });
    g.finish();
}

criterion_group!(benches, steps, closed_loop, record);
criterion_main!(benches);
