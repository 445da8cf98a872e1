//! Physics kernels: frequency-domain evaluation, exact time stepping, road
//! synthesis and the GA, with throughputs so results read as rates.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use stages::freq::SpectralGrid;
use stages::objectives;
use stages::road::{Band, Course, RoadInput, Segment, synthesize};
use stages::sim::{Passive, simulate};
use stages::vehicle::{QuarterCar, Suspension, Vehicle};
use std::hint::black_box;

fn car() -> QuarterCar {
    QuarterCar::new(
        Vehicle::new(504.5, 45.45, 170e3).unwrap(),
        Suspension::new(26400.0, 3000.0).unwrap(),
    )
}

fn frequency_domain(c: &mut Criterion) {
    let grid = SpectralGrid::new(
        RoadInput::new(64e-6, 100.0 / 3.6).unwrap(),
        Band::THESIS,
        4000,
    );
    let mut g = c.benchmark_group("frequency_domain");
    g.throughput(Throughput::Elements(grid.len() as u64));
    g.bench_function("design_4000_points", |b| {
        b.iter(|| black_box(grid.evaluate(black_box(&car()))))
    });
    // 200 designs (one row of the thesis' reference grid) through the
    // four-lane batched kernel; throughput counts design × node pairs.
    let v = car().vehicle;
    let row: Vec<Suspension> = (0..200)
        .map(|j| Suspension::new(26400.0, 300.0 + 20.0 * j as f64).unwrap())
        .collect();
    g.throughput(Throughput::Elements((grid.len() * row.len()) as u64));
    g.bench_function("many_200_designs_4000_points", |b| {
        b.iter(|| black_box(grid.evaluate_many(&v, black_box(&row))))
    });
    g.finish();
}

fn time_domain(c: &mut Criterion) {
    let course = Course {
        segments: vec![
            Segment::new(64e-6, 100.0, 100.0).unwrap(),
            Segment::new(256e-6, 100.0, 100.0).unwrap(),
        ],
    };
    let p = synthesize(&course, 1e-3, Band::THESIS, 1).unwrap();
    let v = car().vehicle;
    let s = car().suspension;
    let mut g = c.benchmark_group("time_domain");
    g.throughput(Throughput::Elements(p.steps() as u64));
    g.bench_function("course_200s_1khz", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            simulate(&v, &p, &mut Passive(s), |_, o, _, _| {
                acc += o.sprung_accel * o.sprung_accel
            })
            .unwrap();
            black_box(acc)
        })
    });
    g.finish();
}

fn road_synthesis(c: &mut Criterion) {
    let n = 1usize << 20;
    let course = Course {
        segments: vec![Segment::new(64e-6, 100.0, n as f64 * 1e-3).unwrap()],
    };
    let mut g = c.benchmark_group("road");
    g.throughput(Throughput::Elements(n as u64));
    g.sample_size(20);
    g.bench_function("synthesize_2pow20", |b| {
        b.iter(|| black_box(synthesize(&course, 1e-3, Band::THESIS, 3).unwrap()))
    });
    g.finish();
}

fn ga(c: &mut Criterion) {
    let grid = SpectralGrid::new(
        RoadInput::new(256e-6, 100.0 / 3.6).unwrap(),
        Band::THESIS,
        4000,
    );
    let space = objectives::DesignSpace::new((17600.0, 35200.0), (1500.0, 4500.0)).unwrap();
    let p = stages::design::DesignProblem {
        vehicle: car().vehicle,
        space,
        grid: &grid,
    };
    let cfg = stages::ga::Nsga2Config {
        seed: 1,
        ..Default::default()
    };
    let mut g = c.benchmark_group("ga");
    g.sample_size(10);
    g.throughput(Throughput::Elements(10_000));
    g.bench_function("nsga2_100x100_4000_points", |b| {
        b.iter(|| black_box(stages::ga::nsga2(&p, &cfg, &mut |_| {}).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, frequency_domain, time_domain, road_synthesis, ga);
criterion_main!(benches);
