//! Road estimators, the sensor model and the robust objective, with
//! throughputs so results read as samples (or cars) per second.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use stages::closed_loop::passive_history;
use stages::controller::{LookupSettings, Thresholds};
use stages::estimators::psd_fit::{PsdFit, PsdFitSettings};
use stages::estimators::rms_corrected::{RmsCorrected, RmsCorrectedSettings};
use stages::estimators::table_rule::TableRule;
use stages::estimators::{Conditions, RoadEstimator};
use stages::freq::SpectralGrid;
use stages::objectives::DesignSpace;
use stages::road::{Band, Course, RoadInput, Segment, synthesize};
use stages::robust::{Distribution, RobustProblem, RobustSpec, Stochastic, nominal_extremes};
use stages::sensors::{Sensor, SensorSpec};
use stages::thresholds::{Placement, derive};
use stages::vehicle::{Suspension, Vehicle};
use std::hint::black_box;

/// Bench inputs: the thesis' published Table 3-6 designs (D, C, B, A), used
/// only as representative settings to time the estimators, never as results.
fn designs() -> [Suspension; 4] {
    [
        Suspension::new(19278.61, 2022.43).unwrap(),
        Suspension::new(22619.91, 2875.51).unwrap(),
        Suspension::new(28475.96, 3289.28).unwrap(),
        Suspension::new(35200.0, 4500.0).unwrap(),
    ]
}

/// 1,000 s of unsprung acceleration at 100 Hz (B design, class-C road).
fn signal(v: &Vehicle) -> Vec<f64> {
    let course = Course {
        segments: vec![Segment::new(64e-6, 100.0, 1000.0).unwrap()],
    };
    let p = synthesize(&course, 1e-3, Band::THESIS, 1).unwrap();
    let h = passive_history(v, &p, designs()[2]).unwrap();
    h.unsprung_accel.iter().step_by(10).copied().collect()
}

fn estimators(c: &mut Criterion) {
    let v = Vehicle::new(504.5, 45.45, 170e3).unwrap();
    let u = signal(&v);
    let at = Conditions {
        vehicle: v,
        suspension: designs()[2],
        speed: 100.0 / 3.6,
    };
    let t = Thresholds::new(derive(
        &v,
        &designs(),
        Placement::ClassBound,
        100.0 / 3.6,
        Band::THESIS,
    ))
    .unwrap();
    let mut g = c.benchmark_group("estimators");
    g.throughput(Throughput::Elements(u.len() as u64));
    g.sample_size(10);
    g.bench_function("count_rule_100k", |b| {
        b.iter(|| {
            let mut e = TableRule::new(LookupSettings::default(), t).unwrap();
            u.iter()
                .map(|&x| e.update(Some(x), &at).state)
                .sum::<usize>()
        })
    });
    g.bench_function("rms_corrected_100k", |b| {
        b.iter(|| {
            let mut e = RmsCorrected::new(RmsCorrectedSettings::default()).unwrap();
            u.iter()
                .map(|&x| e.update(Some(x), &at).state)
                .sum::<usize>()
        })
    });
    g.bench_function("psd_fit_100k", |b| {
        b.iter(|| {
            let mut e = PsdFit::new(PsdFitSettings::default()).unwrap();
            u.iter()
                .map(|&x| e.update(Some(x), &at).state)
                .sum::<usize>()
        })
    });
    g.finish();

    let x: Vec<f64> = u.iter().flat_map(|&v| [v; 10]).collect();
    let spec = SensorSpec::mems(150.0, 10.0, 16, 16.0);
    let mut g = c.benchmark_group("sensor");
    g.throughput(Throughput::Elements(x.len() as u64));
    g.sample_size(10);
    g.bench_function("mems_1m_sim_samples", |b| {
        b.iter(|| {
            let mut s = Sensor::new(spec, 1e-3, 3).unwrap();
            x.iter()
                .enumerate()
                .filter_map(|(n, &v)| s.feed(n, v))
                .filter_map(|r| r.value)
                .sum::<f64>()
        })
    });
    g.finish();
}

fn robust(c: &mut Criterion) {
    let v = Vehicle::new(504.5, 45.45, 170e3).unwrap();
    let space = DesignSpace::new((17600.0, 35200.0), (1500.0, 4500.0)).unwrap();
    let grid = SpectralGrid::new(
        RoadInput::new(256e-6, 100.0 / 3.6).unwrap(),
        Band::THESIS,
        4000,
    );
    let ex = nominal_extremes(&v, &space, &grid);
    let spec = RobustSpec {
        stochastic: Stochastic {
            ms: Distribution::Normal { sd: 25.0 },
            kt: Distribution::RelativeUniform { half_width: 0.1 },
            cs: Distribution::RelativeUniform { half_width: 0.1 },
            ks: Distribution::RelativeNormal { sd: 0.03 },
        },
        samples: 16,
        ..Default::default()
    };
    let p = RobustProblem::new(v, space, &grid, ex, &spec).unwrap();
    let d = Suspension::new(26400.0, 3000.0).unwrap();
    let mut g = c.benchmark_group("robust");
    g.throughput(Throughput::Elements(16));
    g.bench_function("design_16_cars_4000_points", |b| {
        b.iter(|| black_box(p.robust_objectives(black_box(d))))
    });
    g.finish();
}

criterion_group!(benches, estimators, robust);
criterion_main!(benches);
