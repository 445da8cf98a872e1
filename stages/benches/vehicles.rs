//! Half- and full-car kernels: frequency-domain evaluation per node, exact
//! time stepping (passive, and the corner loop with a law per corner), and
//! scrambled Sobol' sampling, with throughputs so
//! results read as rates.
//!
//! The frequency-domain kernels are measured twice: in wall time (criterion's
//! default) and in the benchmark thread's own CPU time
//! (`CLOCK_THREAD_CPUTIME_ID`), which gives the rate *per core* even when
//! other work shares the machine.

use criterion::measurement::{Measurement, ValueFormatter};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use stages::hardware::Hardware;
use stages::laws::LawSpec;
use stages::qmc::Sobol;
use stages::road::{Band, Course, RoadInput, Segment};
use stages::vehicles::car_plant::{FullCarPlant, HalfCarPlant};
use stages::vehicles::corners::{self, Classify, car_laws, plant_for};
use stages::vehicles::fullcar::{FullCar, FullCarGrid};
use stages::vehicles::halfcar::{self, HalfCar, HalfCarGrid};
use stages::vehicles::track::{Coherence, segment_speeds, synthesize_pair};
use std::hint::black_box;

/// CPU time consumed by the calling thread, in nanoseconds.
#[derive(Clone, Copy)]
struct ThreadCpuTime;

#[repr(C)]
struct Timespec {
    tv_sec: i64,
    tv_nsec: i64,
}

unsafe extern "C" {
    fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
}

/// Linux `CLOCK_THREAD_CPUTIME_ID`.
const CLOCK_THREAD_CPUTIME_ID: i32 = 3;

fn thread_cpu_ns() -> f64 {
    let mut ts = Timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec for the duration of the
    // call; clock_gettime writes only into it.
    let rc = unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID) failed");
    ts.tv_sec as f64 * 1e9 + ts.tv_nsec as f64
}

impl Measurement for ThreadCpuTime {
    type Intermediate = f64;
    type Value = f64;
    fn start(&self) -> f64 {
        thread_cpu_ns()
    }
    fn end(&self, t0: f64) -> f64 {
        thread_cpu_ns() - t0
    }
    fn add(&self, a: &f64, b: &f64) -> f64 {
        a + b
    }
    fn zero(&self) -> f64 {
        0.0
    }
    fn to_f64(&self, v: &f64) -> f64 {
        *v
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        &CpuFormatter
    }
}

struct CpuFormatter;

impl ValueFormatter for CpuFormatter {
    fn scale_values(&self, ns: f64, values: &mut [f64]) -> &'static str {
        let (f, unit) = if ns < 1e3 {
            (1.0, "ns cpu")
        } else if ns < 1e6 {
            (1e-3, "µs cpu")
        } else {
            (1e-6, "ms cpu")
        };
        values.iter_mut().for_each(|v| *v *= f);
        unit
    }
    fn scale_throughputs(&self, _typical: f64, t: &Throughput, values: &mut [f64]) -> &'static str {
        let n = match *t {
            Throughput::Elements(n) | Throughput::ElementsAndBytes { elements: n, .. } => n,
            Throughput::Bytes(n) | Throughput::BytesDecimal(n) | Throughput::Bits(n) => n,
        } as f64;
        values.iter_mut().for_each(|v| *v = n * 1e9 / *v / 1e6);
        "M/s per core"
    }
    fn scale_for_machines(&self, _values: &mut [f64]) -> &'static str {
        "ns"
    }
}

fn road() -> RoadInput {
    RoadInput::new(64e-6, 100.0 / 3.6).unwrap()
}

/// Half-car frequency-domain evaluation: every metric of one design on a
/// 4000-node grid; the throughput counts frequency points.
fn half_car_fd(c: &mut Criterion) {
    let car = HalfCar::suv();
    let grid = HalfCarGrid::new(road(), Band::THESIS, 4000, car.wheelbase()).unwrap();
    let mut g = c.benchmark_group("half_car_fd");
    g.throughput(Throughput::Elements(grid.len() as u64));
    g.bench_function("evaluate_4000_points", |b| {
        b.iter(|| black_box(grid.evaluate(black_box(&car))))
    });
    g.finish();
}

/// The same two kernels timed by the thread's CPU time.
fn fd_per_core(c: &mut Criterion<ThreadCpuTime>) {
    let half = HalfCar::suv();
    let hg = HalfCarGrid::new(road(), Band::THESIS, 4000, half.wheelbase()).unwrap();
    let full = FullCar::suv();
    let fg = FullCarGrid::for_car(
        &full,
        road(),
        Band::THESIS,
        4000,
        Coherence::Exponential { rho: 2.0 },
    )
    .unwrap();
    let mut g = c.benchmark_group("fd_per_core");
    g.throughput(Throughput::Elements(hg.len() as u64));
    g.bench_function("half_car_4000_points", |b| {
        b.iter(|| black_box(hg.evaluate(black_box(&half))))
    });
    g.bench_function("full_car_4000_points", |b| {
        b.iter(|| black_box(fg.evaluate(black_box(&full))))
    });
    g.finish();
}

fn full_car_fd(c: &mut Criterion) {
    let car = FullCar::suv();
    let grid = FullCarGrid::for_car(
        &car,
        road(),
        Band::THESIS,
        4000,
        Coherence::Exponential { rho: 2.0 },
    )
    .unwrap();
    let mut g = c.benchmark_group("full_car_fd");
    g.throughput(Throughput::Elements(grid.len() as u64));
    g.bench_function("evaluate_4000_points", |b| {
        b.iter(|| black_box(grid.evaluate(black_box(&car))))
    });
    g.finish();
}

fn time_domain(c: &mut Criterion) {
    let course = Course {
        segments: vec![Segment::new(64e-6, 100.0, 200.0).unwrap()],
    };
    let half = HalfCar::suv();
    let (f, r) = halfcar::tracks(&course, 1e-3, Band::THESIS, 1, half.wheelbase()).unwrap();
    let full = FullCar::suv();
    let pair = synthesize_pair(
        &course,
        1e-3,
        Band::THESIS,
        1,
        Coherence::Exponential { rho: 2.0 },
        1.62,
    )
    .unwrap();
    let rear = pair
        .delayed(&segment_speeds(&course), full.wheelbase())
        .unwrap();
    let mut g = c.benchmark_group("vehicles_time_domain");
    g.sample_size(10);
    g.throughput(Throughput::Elements(f.steps() as u64));
    g.bench_function("half_car_200s_1khz", |b| {
        b.iter(|| black_box(halfcar::simulate(&half, &f, &r).unwrap()))
    });
    g.bench_function("full_car_200s_1khz", |b| {
        b.iter(|| black_box(stages::vehicles::fullcar::simulate(&full, &pair, &rear).unwrap()))
    });
    // The corner loop: continuous skyhook on every corner (each designed
    // for its corner's quarter car), ideal hardware, the law every step;
    // the force-input path on every corner at every step.
    let sky = LawSpec::SkyhookContinuous {
        ks: 26400.0,
        damper: [300.0, 4500.0],
        c_sky: 4000.0,
    };
    let tracks = [&pair.left, &pair.right, &rear.left, &rear.right];
    g.bench_function("half_car_corner_loop_skyhook_200s_1khz", |b| {
        b.iter(|| {
            let mut laws = car_laws(&half, &sky, None, Classify::PerCorner, None).unwrap();
            let mut plant: HalfCarPlant = plant_for(half, &laws, 1e-3).unwrap();
            let mut sum = 0.0;
            corners::run(
                &mut plant,
                [&f, &r],
                &mut laws,
                &Hardware::IDEAL,
                |_, s, _| sum += s.acc[0],
            )
            .unwrap();
            black_box(sum)
        })
    });
    g.bench_function("full_car_corner_loop_skyhook_200s_1khz", |b| {
        b.iter(|| {
            let mut laws = car_laws(&full, &sky, None, Classify::PerCorner, None).unwrap();
            let mut plant: FullCarPlant = plant_for(full, &laws, 1e-3).unwrap();
            let mut sum = 0.0;
            corners::run(
                &mut plant,
                tracks,
                &mut laws,
                &Hardware::IDEAL,
                |_, s, _| sum += s.acc[0],
            )
            .unwrap();
            black_box(sum)
        })
    });
    g.finish();
}

fn sobol(c: &mut Criterion) {
    let s = Sobol::scrambled(6, 3).unwrap();
    let mut g = c.benchmark_group("qmc");
    g.throughput(Throughput::Elements(10_000));
    g.bench_function("owen_sobol_6d_10000_points", |b| {
        b.iter(|| black_box(s.points(10_000)))
    });
    g.finish();
}

/// The 4-variable half-car problem, NSGA-II at 100 × 100 (10 000
/// evaluations on the default 4000-node grid) with the population
/// evaluated in parallel on rayon's pool (every core of the machine).
fn half_car_ga(c: &mut Criterion) {
    use stages::ga::{Nsga2Config, nsga2_parallel};
    use stages::vehicles::problems::HalfCarProblem;
    let p = HalfCarProblem::suv(RoadInput::new(256e-6, 100.0 / 3.6).unwrap()).unwrap();
    let cfg = Nsga2Config {
        seed: 1,
        ..Nsga2Config::default()
    };
    let mut g = c.benchmark_group("half_car_ga");
    g.sample_size(10);
    g.throughput(Throughput::Elements(10_000));
    g.bench_function("nsga2_parallel_100x100", |b| {
        b.iter(|| black_box(nsga2_parallel(&p, &cfg, &mut |_| {}).unwrap()))
    });
    g.finish();
}

criterion_group!(
    benches,
    half_car_fd,
    full_car_fd,
    time_domain,
    sobol,
    half_car_ga
);
criterion_group! {
    name = per_core;
    config = Criterion::default().with_measurement(ThreadCpuTime);
    targets = fd_per_core
}
criterion_main!(benches, per_core);
