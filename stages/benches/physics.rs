//! Physics kernels: frequency-domain evaluation, exact time stepping, road
//! synthesis and the GA, with throughputs so results read as rates.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use stages::closed_loop::run;
use stages::controller::{LookupSettings, Thresholds};
use stages::evaluation::{SemiActive, part_metrics_pair, parts, simulate_pair};
use stages::freq::SpectralGrid;
use stages::hardware::Hardware;
use stages::laws::Passive;
use stages::objectives;
use stages::plant::QuarterCarPlant;
use stages::road::{Band, Course, RoadInput, Segment, synthesize};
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
    let mut plant = QuarterCarPlant::new(v, &[s], p.dt).unwrap();
    g.bench_function("course_200s_1khz", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            run(
                &mut plant,
                &p,
                &mut Passive::new(s),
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
    // One node of the thesis' `evaluate`: the passive and the lookup-table
    // car in lock step over a 200 s course (100 s of class A, then 100 s of
    // class D, 100 km/h), every history recorded; then the metrics of the
    // pair (ISO 2631 Wk weighting and RMS per part). The designs and
    // thresholds are inputs only, of the order of the thesis' (a switch
    // from state 4 to state 1 half-way).
    let thesis = Course {
        segments: vec![
            Segment::new(4e-6, 100.0, 100.0).unwrap(),
            Segment::new(256e-6, 100.0, 100.0).unwrap(),
        ],
    };
    let p = synthesize(&thesis, 1e-3, Band::THESIS, 1).unwrap();
    let v = Vehicle::new(504.5, 45.45, 170e3).unwrap();
    let design = |ks: f64, cs: f64| Suspension::new(ks, cs).unwrap();
    let semi = SemiActive {
        lookup: LookupSettings::default(),
        thresholds: Thresholds::new([
            [20.0, 10.0, 5.0],
            [16.0, 8.0, 4.0],
            [15.0, 7.5, 3.75],
            [12.0, 6.0, 3.0],
        ])
        .unwrap(),
        designs: [
            design(40000.0, 3500.0),
            design(30000.0, 2500.0),
            design(22000.0, 1800.0),
            design(15000.0, 1200.0),
        ],
        stiffness_lag_s: None,
    };
    g.throughput(Throughput::Elements(2 * p.steps() as u64));
    g.bench_function("thesis_pair_200s_1khz", |b| {
        b.iter(|| black_box(simulate_pair(&v, s, &semi, &p, &mut |_, _| {}).unwrap()))
    });
    let run = simulate_pair(&v, s, &semi, &p, &mut |_, _| {}).unwrap();
    let parts = parts(&p);
    g.bench_function("thesis_pair_metrics_200s_1khz", |b| {
        b.iter(|| black_box(part_metrics_pair(&run.passive, &run.semi_active, &parts)))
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
