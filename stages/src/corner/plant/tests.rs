//! The nonlinear corner's plant against independent values: the exact
//! linear car (bit for bit where it applies, and as the limit of the
//! integrator), a stop's own table, conservation of energy, free fall.

use super::Integrator;
use super::*;
use crate::closed_loop::{LawHistory, plant_any_history};
use crate::corner::damper::{DamperMap, Setting, Variable};
use crate::corner::stops::{StopSpring, Stops};
use crate::estimators::testkit;
use crate::hardware::Hardware;
use crate::laws::Law;
use crate::laws::testkit::{all_laws, lookup_parts};
use crate::road::{Band, Course, Segment, synthesize};
use crate::shock::STANDARD_GRAVITY;

const DT: f64 = 1e-3;

fn car() -> Vehicle {
    testkit::vehicle(504.5)
}

fn road(seconds: f64, seed: u64) -> Profile {
    let course = Course {
        segments: vec![Segment::new(256e-6, 72.0, seconds).unwrap()],
    };
    synthesize(&course, DT, Band::THESIS, seed).unwrap()
}

fn lines(c: &[f64]) -> DamperMap {
    DamperMap {
        settings: c
            .iter()
            .map(|&c| Setting::Linear { c_ns_per_m: c })
            .collect(),
        variable: Variable::Continuous,
        reference_velocity_m_per_s: 0.3,
    }
}

fn same(a: &LawHistory, b: &LawHistory) -> bool {
    a.sprung_accel == b.sprung_accel
        && a.unsprung_accel == b.unsprung_accel
        && a.suspension_deflection == b.suspension_deflection
        && a.tire_deflection == b.tire_deflection
        && a.damper_force == b.damper_force
        && a.damping == b.damping
        && a.design == b.design
}

/// With the thesis' corner, and with a damper map of two lines equal to a
/// law's `c_min` and `c_max` (stops far out of reach, bilateral tyre),
/// every law's run is the linear car's, bit for bit, on a 10 s road; a
/// one-line map at the passive damping is the passive car.
#[test]
fn linear_elements_take_the_exact_path_bit_for_bit() {
    let v = car();
    let p = road(10.0, 3);
    let far = Stops {
        travel_m: [-0.5, 0.5],
        bump: StopSpring::Polynomial {
            k1_n_per_m: 1e6,
            k2_n_per_m2: 0.0,
            k3_n_per_m3: 0.0,
        },
        rebound: StopSpring::Polynomial {
            k1_n_per_m: 1e6,
            k2_n_per_m2: 0.0,
            k3_n_per_m3: 0.0,
        },
        damping_ns_per_m: 0.0,
    };
    for damper in [[1500.0, 4500.0], [300.0, 4500.0]] {
        for spec in all_laws(damper) {
            let parts = lookup_parts(&v);
            let mut law = spec.build(&v, Some(&parts)).unwrap();
            let designs = law.designs();
            let mut lin = QuarterCarPlant::new(v, &designs, DT).unwrap();
            let base = plant_any_history(&mut lin, &p, &mut law, &Hardware::IDEAL).unwrap();
            let mut corners = vec![CornerElements::default()];
            if !spec.needs_lookup() {
                corners.push(CornerElements {
                    damper: Some(lines(&damper)),
                    stops: Some(far.clone()),
                    ..CornerElements::default()
                });
            }
            for c in corners {
                let mut law = spec.build(&v, Some(&parts)).unwrap();
                let mut nl = NonlinearQuarterPlant::new(v, &designs, DT, &c).unwrap();
                let h = plant_any_history(&mut nl, &p, &mut law, &Hardware::IDEAL).unwrap();
                assert!(same(&base, &h), "{} {damper:?} {c:?}", spec.law_name());
                assert_eq!(nl.integrated_steps(), 0);
            }
        }
    }
    let passive = Suspension::new(26400.0, 3000.0).unwrap();
    let spec = crate::laws::LawSpec::Passive {
        ks: passive.ks(),
        cs: passive.cs(),
    };
    let mut law = spec.build(&v, None).unwrap();
    let mut lin = QuarterCarPlant::new(v, &[passive], DT).unwrap();
    let base = plant_any_history(&mut lin, &p, &mut law, &Hardware::IDEAL).unwrap();
    let one = CornerElements {
        damper: Some(lines(&[3000.0])),
        ..CornerElements::default()
    };
    let mut nl = NonlinearQuarterPlant::new(v, &[passive], DT, &one).unwrap();
    let h = plant_any_history(&mut nl, &p, &mut law, &Hardware::IDEAL).unwrap();
    assert!(same(&base, &h));
}

/// The state after `seconds` of the passive car on `p` by `plant`.
fn end_state<P: Plant<State = [f64; 4], Road = f64, Command = Command>>(
    plant: &mut P,
    p: &Profile,
    x0: [f64; 4],
    u: Command,
) -> [f64; 4] {
    let mut x = x0;
    for n in 0..p.steps() {
        plant.step(&mut x, p.elevation[n], p.elevation[n + 1], &u);
    }
    x
}

fn distance(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// RK4 converges to the exact solution of the linear car as its sub-step
/// shrinks, at fourth order: on a linear corner forced through RK4, halving the sub-step divides the error after 5 s of road
/// against the exact discretisation by 16 ± 4, for a design and for a
/// requested coefficient.
#[test]
fn rk4_is_fourth_order_against_the_exact_linear_car() {
    let v = car();
    let p = road(5.0, 11);
    let d = [Suspension::new(26400.0, 1500.0).unwrap()];
    let mut exact = QuarterCarPlant::new(v, &d, DT).unwrap();
    let x0 = [0.0; 4];
    let reference = end_state(&mut exact, &p, x0, Command::Design(0));
    let mut errs = vec![];
    for m in [1, 2, 4] {
        let mut nl = NonlinearQuarterPlant::new(v, &d, DT, &CornerElements::default())
            .unwrap()
            .integrating(Integrator::Rk4, m);
        errs.push(distance(
            &end_state(&mut nl, &p, x0, Command::Design(0)),
            &reference,
        ));
    }
    for w in errs.windows(2) {
        let ratio = w[0] / w[1];
        assert!((12.0..20.0).contains(&ratio), "{errs:?}");
    }
}

/// The exponential midpoint step adds only what the design's linear car
/// leaves out: on a linear corner it is the exact discretisation, bit for
/// bit, whatever its sub-step count.
#[test]
fn the_exponential_step_is_exact_on_a_linear_corner() {
    let v = car();
    let p = road(5.0, 11);
    let d = [Suspension::new(26400.0, 1500.0).unwrap()];
    let mut exact = QuarterCarPlant::new(v, &d, DT).unwrap();
    let reference = end_state(&mut exact, &p, [0.0; 4], Command::Design(0));
    let mut nl = NonlinearQuarterPlant::new(v, &d, DT, &CornerElements::default())
        .unwrap()
        .integrating(Integrator::ExponentialMidpoint, 1);
    assert_eq!(
        end_state(&mut nl, &p, [0.0; 4], Command::Design(0)),
        reference
    );
    assert!(nl.integrated_steps() > 0);
}

/// The exponential midpoint step against a second method: on the
/// digressive damper of the invariant-point test (stops out of reach, the
/// tyre bilateral: the forces smooth but for the knees), over 5 s of a
/// rough road, the error against RK4 at 1/64 of the step falls with every
/// halving of the sub-step, at an observed order of 2 ± 0.5 over four
/// halvings.
#[test]
fn the_exponential_step_is_second_order_against_rk4() {
    let v = car();
    let corner = crate::invariant_points::digressive_corner();
    let mut p = road(5.0, 2);
    for z in &mut p.elevation {
        *z *= 2.0;
    }
    let d = [Suspension::new(26400.0, 3000.0).unwrap()];
    let run = |method: Integrator, m: usize| {
        let mut nl = NonlinearQuarterPlant::new(v, &d, DT, &corner)
            .unwrap()
            .integrating(method, m);
        end_state(&mut nl, &p, [0.0; 4], Command::Design(0))
    };
    let reference = run(Integrator::Rk4, 64);
    let errs: Vec<f64> = [1, 2, 4, 8, 16]
        .iter()
        .map(|&m| distance(&run(Integrator::ExponentialMidpoint, m), &reference))
        .collect();
    println!("{errs:?}");
    for w in errs.windows(2) {
        assert!(w[0] / w[1] > 2.0, "{errs:?}");
    }
    let order = (errs[0] / errs[4]).log2() / 4.0;
    assert!((1.5..2.5).contains(&order), "order {order}: {errs:?}");
}

/// On a nonlinear corner (digressive damper, stops reached, tyre leaving
/// the road) both integrators converge: against RK4 at 1/256 of the step,
/// the error falls more than fourfold with every quartering of the
/// sub-step (at least first order where the forces have a kink: a stop's
/// first contact, a lift-off, a knee).
#[test]
fn nonlinear_steps_converge_as_the_sub_step_shrinks() {
    let v = car();
    let mut corner = crate::invariant_points::digressive_corner();
    corner.stops.as_mut().unwrap().travel_m = [-0.01, 0.01];
    corner.tyre = Tyre::Unilateral;
    let mut p = road(3.0, 5);
    for z in &mut p.elevation {
        *z *= 4.0;
    }
    let d = [Suspension::new(26400.0, 3000.0).unwrap()];
    let run = |method: Integrator, m: usize| {
        let mut nl = NonlinearQuarterPlant::new(v, &d, DT, &corner)
            .unwrap()
            .integrating(method, m);
        end_state(&mut nl, &p, [0.0; 4], Command::Design(0))
    };
    let reference = run(Integrator::Rk4, 256);
    for method in [Integrator::ExponentialMidpoint, Integrator::Rk4] {
        let errs: Vec<f64> = [1, 4, 16]
            .iter()
            .map(|&m| distance(&run(method, m), &reference))
            .collect();
        println!("{method:?} {errs:?}");
        for w in errs.windows(2) {
            assert!(w[0] / w[1] > 4.0, "{method:?} {errs:?}");
        }
    }
    let mut nl = NonlinearQuarterPlant::new(v, &d, DT, &corner).unwrap();
    end_state(&mut nl, &p, [0.0; 4], Command::Design(0));
    assert!(nl.integrated_steps() > 0);
}

fn bump_table() -> (Vec<f64>, Vec<f64>) {
    (
        vec![0.0, 0.005, 0.01, 0.02, 0.03],
        vec![0.0, 300.0, 1000.0, 4000.0, 10000.0],
    )
}

/// A quasi-static push through the bump stop gives its table back: a
/// force between the bodies ramped over 60 s from 0 to 14 kN (heavily
/// damped, wheel on a flat road) holds the body where
/// `k_s·|s| + F_stop = F`, so `F − k_s·|s|` read at each table deflection
/// is the table's force, within 1 % of the largest.
#[test]
fn a_quasi_static_push_gives_the_stop_table_back() {
    let v = car();
    let (d, f) = bump_table();
    let corner = CornerElements {
        stops: Some(Stops {
            travel_m: [-0.05, 0.08],
            bump: StopSpring::Table {
                deflection_m: d.clone(),
                force_n: f.clone(),
            },
            rebound: StopSpring::Polynomial {
                k1_n_per_m: 1e5,
                k2_n_per_m2: 0.0,
                k3_n_per_m3: 0.0,
            },
            damping_ns_per_m: 0.0,
        }),
        ..CornerElements::default()
    };
    let ks = 26400.0;
    let design = [Suspension::new(ks, 20000.0).unwrap()];
    let mut plant = NonlinearQuarterPlant::new(v, &design, DT, &corner).unwrap();
    let (t_end, f_end) = (60.0, 14000.0);
    let steps = (t_end / DT) as usize;
    let mut x = [0.0; 4];
    let mut seen: Vec<(f64, f64)> = vec![];
    for n in 0..steps {
        let push = f_end * n as f64 / steps as f64;
        let u = Command::Force {
            design: 0,
            force: push,
        };
        plant.step(&mut x, 0.0, 0.0, &u);
        let s = x[0] - x[2];
        if s < -0.05 {
            seen.push((-0.05 - s, push - ks * (-s)));
        }
    }
    for (&dj, &fj) in d.iter().zip(&f).skip(1) {
        let (_, got) = seen
            .iter()
            .min_by(|a, b| (a.0 - dj).abs().total_cmp(&(b.0 - dj).abs()))
            .unwrap();
        assert!(
            (got - fj).abs() < 0.01 * 10000.0,
            "at {dj} m: {got} N, table {fj} N"
        );
    }
}

/// Energy is conserved, to the integrator's order, in a bounce through
/// both stops with no road input and no damping anywhere (damper, stops,
/// tyre): from the body lifted 0.12 m with the stops at −0.04 / +0.05 m,
/// kinetic plus spring, tyre and stop energy stays within 1e-4 of its
/// start over 3 s, and the drift falls at least tenfold when the sub-step
/// is halved twice.
#[test]
fn energy_is_conserved_through_both_stops() {
    let v = car();
    let stop = StopSpring::Polynomial {
        k1_n_per_m: 1e5,
        k2_n_per_m2: 0.0,
        k3_n_per_m3: 1e8,
    };
    let corner = CornerElements {
        stops: Some(Stops {
            travel_m: [-0.04, 0.05],
            bump: stop.clone(),
            rebound: stop,
            damping_ns_per_m: 0.0,
        }),
        ..CornerElements::default()
    };
    let ks = 26400.0;
    let design = [Suspension::new(ks, 0.0).unwrap()];
    let stops = StopModel::new(corner.stops.as_ref().unwrap()).unwrap();
    let energy = |x: &[f64; 4]| {
        let s = x[0] - x[2];
        0.5 * v.ms() * x[1] * x[1]
            + 0.5 * v.mus() * x[3] * x[3]
            + 0.5 * ks * s * s
            + 0.5 * v.kt() * x[2] * x[2]
            + stops.energy(s)
    };
    let drift = |method: Integrator, m: usize| {
        let mut plant = NonlinearQuarterPlant::new(v, &design, DT, &corner)
            .unwrap()
            .integrating(method, m);
        let mut x = [0.12, 0.0, 0.0, 0.0];
        let e0 = energy(&x);
        let (mut worst, mut hit) = (0.0_f64, [false; 2]);
        for _ in 0..3000 {
            plant.step(&mut x, 0.0, 0.0, &Command::Design(0));
            worst = worst.max((energy(&x) / e0 - 1.0).abs());
            let s = x[0] - x[2];
            hit[0] |= s < -0.04;
            hit[1] |= s > 0.05;
        }
        assert_eq!(hit, [true, true], "the bounce must reach both stops");
        worst
    };
    let (d1, d4) = (drift(Integrator::Rk4, 1), drift(Integrator::Rk4, 4));
    assert!(d4 < 1e-4, "{d1} {d4}");
    assert!(d1 / d4 > 10.0, "{d1} {d4}");
    let e = Integrator::ExponentialMidpoint;
    let (d1, d4) = (drift(e, 1), drift(e, 4));
    println!("exponential midpoint: {d1} {d4}");
    assert!(d4 < 1e-3, "{d1} {d4}");
    assert!(d1 / d4 > 6.0, "{d1} {d4}");
}

/// A car dropped from 0.1 m above its ride height falls freely until the
/// tyre meets the road: at every airborne sample
/// `m_s·z̈_s + m_us·z̈_us = −(m_s + m_us)·g` (to 1e-9 relative) and the
/// centre of mass follows `z_cm(0) − g t²/2`: to 1e-9 m by RK4 (exact for
/// a constant acceleration), to 1e-6 m by the default exponential step
/// (which holds the tyre's correction at each sub-step's midpoint); the
/// wheel alone does not fall at `g` (its spring pushes it down faster at
/// first). Then the wheel lands.
#[test]
fn a_dropped_car_falls_freely_until_it_lands() {
    for (method, tol) in [
        (Integrator::Rk4, 1e-9),
        (Integrator::ExponentialMidpoint, 1e-6),
    ] {
        drop_test(method, tol);
    }
}

fn drop_test(method: Integrator, tol: f64) {
    let v = car();
    let corner = CornerElements {
        tyre: Tyre::Unilateral,
        ..CornerElements::default()
    };
    let design = [Suspension::new(26400.0, 1500.0).unwrap()];
    let mut plant = NonlinearQuarterPlant::new(v, &design, DT, &corner)
        .unwrap()
        .integrating(method, 2);
    let watch = CornerWatch::new(&v, &corner, false).unwrap();
    let (ms, mus, g) = (v.ms(), v.mus(), STANDARD_GRAVITY);
    let mut x = [0.1, 0.0, 0.1, 0.0];
    let zcm0 = (ms * x[0] + mus * x[2]) / (ms + mus);
    let u = Command::Design(0);
    let first = plant.signals(&x, 0.0, &u);
    assert!((first.outputs.unsprung_accel + g).abs() > 1.0);
    let (mut airborne, mut landed) = (0, false);
    for n in 0..2000 {
        let s = plant.signals(&x, 0.0, &u);
        if watch.airborne(s.outputs.tire_deflection) && !landed {
            airborne += 1;
            let total = ms * s.outputs.sprung_accel + mus * s.outputs.unsprung_accel;
            assert!((total / (-(ms + mus) * g) - 1.0).abs() < 1e-9, "{total}");
            let t = n as f64 * DT;
            let zcm = (ms * x[0] + mus * x[2]) / (ms + mus);
            let e = (zcm - (zcm0 - 0.5 * g * t * t)).abs();
            assert!(e < tol, "{method:?} at {t} s: {e}");
        } else {
            landed = true;
        }
        plant.step(&mut x, 0.0, 0.0, &u);
    }
    assert!(airborne > 20 && landed, "{airborne}");
}

/// A road with a pothole of `depth` and length 1 m, its edges ramped over
/// `ramp` \[m\], driven at `speed` \[m/s\] for 4 s.
fn pothole(depth: f64, ramp: f64, speed: f64) -> Vec<f64> {
    let n = (4.0 / DT) as usize;
    (0..=n)
        .map(|i| {
            let x = i as f64 * DT * speed - 5.0;
            let down = if ramp == 0.0 {
                if x >= 0.0 { 1.0 } else { 0.0 }
            } else {
                (x / ramp).clamp(0.0, 1.0)
            };
            let up = if ramp == 0.0 {
                if x >= 1.0 + ramp { 1.0 } else { 0.0 }
            } else {
                ((x - 1.0 - ramp) / ramp).clamp(0.0, 1.0)
            };
            -depth * (down - up)
        })
        .collect()
}

/// A sharp-edged pothole deeper than the tyre's static deflection
/// `F_static/k_t` (2.1 times it) at 10 m/s lifts the wheel: a time
/// airborne above 10 ms on the unilateral tyre, which never pulls (its load is never
/// negative); the same pothole with its edges ramped over 2 m, at 2 m/s,
/// keeps the wheel on the road.
#[test]
fn a_sharp_pothole_lifts_the_wheel_a_ramped_one_does_not() {
    let v = car();
    let corner = CornerElements {
        tyre: Tyre::Unilateral,
        ..CornerElements::default()
    };
    let design = [Suspension::new(26400.0, 3000.0).unwrap()];
    let watch = CornerWatch::new(&v, &corner, false).unwrap();
    let depth = 2.1 * crate::shock::static_tire_load(&v) / v.kt();
    let airborne = |r: Vec<f64>| {
        let mut plant = NonlinearQuarterPlant::new(v, &design, DT, &corner).unwrap();
        let mut x = [0.0; 4];
        let u = Command::Design(0);
        let mut t = 0.0;
        for n in 0..r.len() - 1 {
            plant.step(&mut x, r[n], r[n + 1], &u);
            let s = plant.signals(&x, r[n + 1], &u);
            assert!(watch.tyre_load(s.outputs.tire_deflection) >= 0.0);
            if watch.airborne(s.outputs.tire_deflection) {
                t += DT;
            }
        }
        t
    };
    let sharp = airborne(pothole(depth, 0.0, 10.0));
    let ramped = airborne(pothole(depth, 2.0, 2.0));
    assert!(sharp > 0.01, "{sharp}");
    assert_eq!(ramped, 0.0);
}
