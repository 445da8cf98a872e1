//! The nonlinear corner's cost beside the linear kernel: time per
//! simulated step of a whole closed-loop run (`closed_loop::run_any`,
//! ideal hardware, the law at every step) on the thesis car at 504.5 kg
//! over 20 s of a class C road at 72 km/h, 1 kHz, for three laws and three
//! plants:
//! - `linear`: `plant::QuarterCarPlant`, today's exact discretisation;
//! - `exact_path`: `corner::plant::NonlinearQuarterPlant` with linear
//!   elements (a map of lines, stops out of reach, bilateral tyre): the
//!   same exact step behind the region check;
//! - `nonlinear`: the same plant with `experiments/real_damper.yaml`'s
//!   corner (asymmetric digressive map, stops, unilateral tyre): every
//!   step the exponential midpoint step in two 0.5 ms sub-steps;
//! - `mr`: `corner::plant::MrQuarterPlant`, the MR damper of
//!   `experiments/events_hardware.yaml` (κ = 0.65) with the same stops and
//!   tyre: every step integrated, the damper advanced twice a sub-step.
//!
//! And `mr_build`: building an MR damper (its 13-point voltage table of
//! steady cycles).

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use stages::closed_loop::run_any;
use stages::corner::CornerElements;
use stages::corner::damper::{DamperMap, Setting, TwoSlope, Variable};
use stages::corner::mr::{Mr, MrDamper};
use stages::corner::plant::{MrQuarterPlant, NonlinearQuarterPlant};
use stages::corner::stops::{StopSpring, Stops};
use stages::hardware::Hardware;
use stages::laws::{AnyLaw, DamperRange, Law, Passive, ShAdd, SkyhookContinuous};
use stages::plant::{QuarterCarPlant, QuarterPlant};
use stages::road::{Band, Course, Profile, Segment, synthesize};
use stages::vehicle::{Suspension, Vehicle};
use std::hint::black_box;

fn vehicle() -> Vehicle {
    Vehicle::new(504.5, 45.45, 170e3).unwrap()
}

fn profile() -> Profile {
    let course = Course {
        segments: vec![Segment::new(256e-6, 72.0, 20.0).unwrap()],
    };
    synthesize(&course, 1e-3, Band::THESIS, 1).unwrap()
}

fn two(low: f64, high: f64) -> TwoSlope {
    TwoSlope {
        low_ns_per_m: low,
        high_ns_per_m: high,
        knee_m_per_s: 0.1,
    }
}

fn stops(travel: [f64; 2]) -> Stops {
    Stops {
        travel_m: travel,
        bump: StopSpring::Polynomial {
            k1_n_per_m: 5e4,
            k2_n_per_m2: 0.0,
            k3_n_per_m3: 5e8,
        },
        rebound: StopSpring::Polynomial {
            k1_n_per_m: 2e5,
            k2_n_per_m2: 0.0,
            k3_n_per_m3: 1e9,
        },
        damping_ns_per_m: 500.0,
    }
}

fn corners() -> [(&'static str, Option<CornerElements>); 4] {
    let linear = CornerElements {
        damper: Some(DamperMap {
            settings: vec![
                Setting::Linear { c_ns_per_m: 1500.0 },
                Setting::Linear { c_ns_per_m: 4500.0 },
            ],
            variable: Variable::Continuous,
            reference_velocity_m_per_s: 0.3,
        }),
        stops: Some(stops([-0.5, 0.5])),
        ..CornerElements::default()
    };
    let real = CornerElements {
        damper: Some(DamperMap {
            settings: vec![
                Setting::Digressive {
                    rebound: two(3800.0, 1140.0),
                    compression: two(1270.0, 380.0),
                },
                Setting::Digressive {
                    rebound: two(11400.0, 3420.0),
                    compression: two(3800.0, 1140.0),
                },
            ],
            variable: Variable::Continuous,
            reference_velocity_m_per_s: 0.3,
        }),
        stops: Some(stops([-0.08, 0.1])),
        tyre: stages::corner::Tyre::Unilateral,
        ..CornerElements::default()
    };
    let mr = CornerElements {
        damper: None,
        mr: Some(MrDamper {
            force_scale: 0.65,
            ..MrDamper::default()
        }),
        ..real.clone()
    };
    [
        ("linear", None),
        ("exact_path", Some(linear)),
        ("nonlinear", Some(real)),
        ("mr", Some(mr)),
    ]
}

fn laws() -> Vec<(&'static str, AnyLaw)> {
    let ks = 26400.0;
    let r = DamperRange::new(1500.0, 4500.0).unwrap();
    vec![
        (
            "passive",
            Passive::new(Suspension::new(ks, 3000.0).unwrap()).into(),
        ),
        ("sh_add", ShAdd::new(ks, r, 1.5).unwrap().into()),
        (
            "skyhook_continuous",
            SkyhookContinuous::new(ks, r, 4000.0).unwrap().into(),
        ),
    ]
}

type Group<'a> = criterion::BenchmarkGroup<'a, criterion::measurement::WallTime>;

/// One run of `law` on `plant` over `p`, timed.
fn bench_one<P: QuarterPlant>(
    g: &mut Group<'_>,
    name: &str,
    mut plant: P,
    law: &AnyLaw,
    p: &Profile,
) {
    g.bench_function(name, |b| {
        b.iter_batched(
            || law.clone(),
            |mut l| {
                let mut acc = 0.0;
                run_any(&mut plant, p, &mut l, &Hardware::IDEAL, |_, s| {
                    acc += s.signals.outputs.sprung_accel.powi(2)
                })
                .unwrap();
                black_box(acc)
            },
            BatchSize::SmallInput,
        )
    });
}

fn bench(c: &mut Criterion) {
    let p = profile();
    let v = vehicle();
    let mut g = c.benchmark_group("corner");
    g.throughput(Throughput::Elements(p.steps() as u64));
    g.sample_size(20);
    for (law_name, law) in laws() {
        for (corner_name, corner) in corners() {
            let name = format!("{law_name}/{corner_name}");
            match &corner {
                None => {
                    let plant = QuarterCarPlant::new(v, &law.designs(), p.dt).unwrap();
                    bench_one(&mut g, &name, plant, &law, &p);
                }
                Some(el) if el.mr.is_some() => {
                    let plant = MrQuarterPlant::new(v, &law.designs(), p.dt, el).unwrap();
                    bench_one(&mut g, &name, plant, &law, &p);
                }
                Some(el) => {
                    let plant = NonlinearQuarterPlant::new(v, &law.designs(), p.dt, el).unwrap();
                    bench_one(&mut g, &name, plant, &law, &p);
                }
            }
        }
    }
    g.finish();
    let spec = MrDamper {
        force_scale: 0.65,
        ..MrDamper::default()
    };
    c.bench_function("corner/mr_build", |b| {
        b.iter(|| Mr::new(black_box(&spec)).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
