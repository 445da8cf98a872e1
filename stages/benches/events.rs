//! Event courses against random courses: profile generation plus passive
//! simulation, with the throughput in simulated seconds so the rates read
//! as "simulated seconds per second" and compare directly. The measured
//! profile's text is generated and parsed outside the timing (the pipeline
//! reads a file once); its resampling is part of the composition.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use stages::closed_loop::run;
use stages::events::measured::{MeasuredLike, measured_like_csv};
use stages::events::{
    Bump, Chirp, Edge, EventSegment, MeasuredProfile, MeasuredShape, Part, Pothole, Shape, Step,
    Sweep, Track, compose,
};
use stages::hardware::Hardware;
use stages::iso8608::{ISO_BAND, IsoSpectrum, RandomSegment, RoadSpectrum, ThesisSpectrum};
use stages::laws::Passive;
use stages::plant::QuarterCarPlant;
use stages::road::{Band, Course, Profile, Segment, synthesize};
use stages::vehicle::{Suspension, Vehicle};
use std::hint::black_box;

const DT: f64 = 1e-3;

fn car() -> (Vehicle, Suspension) {
    (
        Vehicle::new(504.5, 45.45, 170e3).unwrap(),
        Suspension::new(26400.0, 3000.0).unwrap(),
    )
}

fn random_course() -> Course {
    Course {
        segments: vec![
            Segment::new(64e-6, 100.0, 100.0).unwrap(),
            Segment::new(256e-6, 100.0, 100.0).unwrap(),
        ],
    }
}

fn ev(s: Shape, kmh: f64, lead: f64, out: f64) -> Part {
    Part::Event(EventSegment::new(s, kmh, lead, out).unwrap())
}

/// A bump at 30 km/h, a pothole at 50 km/h and a kerb step at 10 km/h, each
/// with a 1 s lead-in and a 10 s run-out.
fn discrete_events() -> Vec<Part> {
    vec![
        ev(Shape::Bump(Bump::new(0.08, 3.7).unwrap()), 30.0, 1.0, 10.0),
        ev(
            Shape::Pothole(Pothole::new(0.05, 1.0, Edge::Rounded { length: 0.1 }).unwrap()),
            50.0,
            1.0,
            10.0,
        ),
        ev(Shape::Step(Step::new(0.1, 0.1).unwrap()), 10.0, 1.0, 10.0),
    ]
}

fn chirp(secs: f64) -> Part {
    ev(
        Shape::Chirp(Chirp::new(0.01, 0.5, 20.0, secs, Sweep::Exponential, 2.0).unwrap()),
        50.0,
        1.0,
        2.0,
    )
}

fn samples(parts: &[Part]) -> usize {
    parts.iter().map(|p| p.samples(DT)).sum()
}

/// The events of the shipped experiment — the discrete events, a 0.5–20 Hz
/// chirp over 120 s and a generated 300 m measured profile at 50 km/h —
/// the last run-out filling the course to 200 s like the random one.
fn events() -> Vec<Part> {
    let iso = IsoSpectrum::new(256e-6, 2.0, ISO_BAND.0, ISO_BAND.1).unwrap();
    let text = measured_like_csv(&MeasuredLike::new(300.0, 0.05, 0.2, iso, false, 1).unwrap());
    let measured =
        MeasuredShape::new(MeasuredProfile::parse_csv(&text).unwrap(), Track::Left).unwrap();
    let mut parts = discrete_events();
    parts.push(chirp(120.0));
    let used = samples(&parts) as f64 * DT;
    let shape = Shape::Measured(measured);
    let run = 200.0 - used - 1.0 - shape.length(50.0 / 3.6) / (50.0 / 3.6);
    parts.push(ev(shape, 50.0, 1.0, run));
    parts
}

/// Random road (60 s, then the rest) around the discrete events and a 30 s
/// chirp, exactly as many samples as the random course so both share one
/// FFT length (the transform's cost depends on the length's factors).
fn mixed() -> Vec<Part> {
    let sp = RoadSpectrum::Thesis(ThesisSpectrum::new(64e-6, Band::THESIS).unwrap());
    let mut parts = vec![Part::Random(RandomSegment::new(sp, 100.0, 60.0).unwrap())];
    parts.extend(discrete_events());
    parts.push(chirp(30.0));
    let rest = (200_000 - samples(&parts)) as f64 * DT;
    parts.push(Part::Random(RandomSegment::new(sp, 100.0, rest).unwrap()));
    parts
}

fn simulate_passive(p: &Profile) -> f64 {
    let (v, s) = car();
    let mut acc = 0.0;
    let mut plant = QuarterCarPlant::new(v, &[s], p.dt).unwrap();
    run(
        &mut plant,
        p,
        &mut Passive::new(s),
        &Hardware::IDEAL,
        |_, x| {
            let a = x.signals.outputs.sprung_accel;
            acc += a * a
        },
    )
    .unwrap();
    acc
}

fn per_simulated_second(c: &mut Criterion) {
    let course = random_course();
    let evs = events();
    assert_eq!(compose(&mixed(), DT, 1).unwrap().profile.steps(), 200_000);
    let mx = mixed();
    let secs = |p: &Profile| (p.steps() as f64 * p.dt).round() as u64;
    let cases: [(&str, u64); 3] = [
        (
            "random_200s",
            secs(&synthesize(&course, DT, Band::THESIS, 1).unwrap()),
        ),
        ("events_200s", secs(&compose(&evs, DT, 1).unwrap().profile)),
        ("mixed_200s", secs(&compose(&mx, DT, 1).unwrap().profile)),
    ];
    let mut g = c.benchmark_group("generate_and_simulate");
    g.sample_size(20);
    for (name, s) in cases {
        g.throughput(Throughput::Elements(s));
        g.bench_function(name, |b| {
            b.iter(|| {
                let p = match name {
                    "random_200s" => synthesize(&course, DT, Band::THESIS, 1).unwrap(),
                    "events_200s" => compose(&evs, DT, 1).unwrap().profile,
                    _ => compose(&mx, DT, 1).unwrap().profile,
                };
                black_box(simulate_passive(&p))
            })
        });
    }
    g.finish();
    let mut g = c.benchmark_group("generate_only");
    g.sample_size(20);
    for (name, s) in cases {
        g.throughput(Throughput::Elements(s));
        g.bench_function(name, |b| {
            b.iter(|| match name {
                "random_200s" => black_box(synthesize(&course, DT, Band::THESIS, 1).unwrap().dt),
                "events_200s" => black_box(compose(&evs, DT, 1).unwrap().profile.dt),
                _ => black_box(compose(&mx, DT, 1).unwrap().profile.dt),
            })
        });
    }
    g.finish();
}

criterion_group!(benches, per_simulated_second);
criterion_main!(benches);
