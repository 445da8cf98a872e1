//! The quarter car's two invariant points, checked for every control law
//! under ideal and realistic hardware.
//!
//! **Derivation.** With the tyre linear, undamped and in contact, the two
//! bodies' equations (module doc of [`crate::vehicle`]) are
//!
//! ```text
//! ms  z̈_s  = f                      [N]   f: suspension force on the body
//! mus z̈_us = kt (z_r - z_us) - f    [N]      (spring, damper, any law)
//! ```
//!
//! and their sum no longer holds `f`:
//!
//! ```text
//! ms z̈_s + mus z̈_us = kt (z_r - z_us)                                 [N]
//! ```
//!
//! Whatever `f` does (switched, clipped, lagging, noisy, stiffness
//! changes), the steady response to `z_r = Z sin ωt` has fundamental
//! amplitudes (complex, at `ω`) `Z_s`, `Z_us` \[m\], `A_s = -ω² Z_s`
//! \[m/s²\], and the sum holds for them:
//! `-ω² (ms Z_s + mus Z_us) = kt (Z - Z_us)`.
//!
//! * At `ω₁ = √(kt/mus)` \[rad/s\] (`mus ω₁² = kt`) the `Z_us` terms cancel:
//!   `ms A_s = kt Z`, so `|A_s| = (kt/ms) Z` \[m/s²\].
//! * At `ω₂ = √(kt/(ms + mus))` write `Z_s = D + Z_us` (`D` the
//!   deflection's amplitude \[m\]): `-ω₂² ms D - ω₂² (ms + mus) Z_us =
//!   kt Z - kt Z_us`; the `Z_us` terms cancel since `(ms + mus) ω₂² = kt`,
//!   so `D = -kt Z / (ms ω₂²) = -((ms + mus)/ms) Z`, `|D| = ((ms + mus)/ms) Z`
//!   \[m\].
//!
//! For the thesis car (504.5 / 45.45 kg, `kt` 170 kN/m) `f₁ = 9.73 Hz`,
//! `f₂ = 2.80 Hz`; with `Z = 5 mm`, `|A_s| = 1.685 m/s²` and
//! `|D| = 5.450 mm`.
//!
//! **Fundamental.** Over a window of `N` samples `t_n` covering a whole
//! number `k` of periods (`N dt ≈ k·2π/ω`, to the nearest sample) the
//! component at `ω` is the projection onto `sin ωt`, `cos ωt`:
//!
//! ```text
//! a = (2/N) Σ x[n] sin ωt_n,   b = (2/N) Σ x[n] cos ωt_n,   |X| = √(a² + b²)
//! ```
//!
//! Computed here as the least-squares fit of `a sin + b cos + c` (the
//! orthogonal projection onto `{sin, cos, 1}` on the samples), whose normal
//! equations are `diag(N/2, N/2, N)` for exactly whole periods, so it is
//! the formula above without the `O(1/N)` leakage of the fraction of a
//! sample the window cannot hit, and with any mean (a mean force of a
//! nonlinear damper shifts the stroke) kept out.
//!
//! **Why it is a sharp test.** Projecting the summed equation over `T =
//! N dt` leaves only boundary terms, `(2/T)[ż e^{-iωt} + iω z e^{-iωt}]`
//! of the window's ends: in the periodic steady state the invariants hold
//! up to the road's first-order hold (the plant sees the sine linearly
//! interpolated, a fundamental `Z (1 - (ω dt)²/12 + ...)`, -0.031 % at
//! `f₁`, -0.003 % at `f₂`, both second order in `dt`). A force that leaked
//! out of the momentum balance (a force-input path that pushed one body
//! only) would show at once.
//!
//! **Left limits.** A recorded sample is the signal with the command in
//! force over the step that ends there ([`crate::closed_loop`]): where an
//! ideal damper's coefficient (or a spring) changes at sample `n`, the
//! sprung acceleration jumps there by `J = -(Δks·z_def + Δc·ż_def)/ms` and
//! the record holds the value before the jump. The sample sum then misses
//! the integral by `J·dt/2` per jump (the trapezoidal rule on each smooth
//! piece takes the average of the two limits), a bias of the record's
//! fundamental of order `dt × jumps per period` that no window removes.
//! The test therefore checks the signal's fundamental from the limits'
//! average, and the record itself where nothing jumps, and shows the
//! record's bias is first order in `dt`.
//!
//! **Decimation.** The pipeline records 100 Hz histories as every 10th
//! sample of the 1 ms run (`n = 0, 10, 20, ...`), without an anti-alias
//! filter. The same fit on those samples is compared with the full-rate
//! one (the window starts on a recorded sample).

use crate::closed_loop::{LawHistory, simulate_any_history};
use crate::estimators::testkit;
use crate::hardware::Hardware;
use crate::laws::testkit::{ANY_LAWS, all_laws, any_name, lookup_parts, realistic_hardware};
use crate::laws::{AnyLaw, LawSpec};
use crate::metrics::{lift_off_count, static_tire_load};
use crate::pneumatic::plant::testkit::{thesis_car, thesis_flow};
use crate::pneumatic::simulate_pneumatic_any;
use crate::road::{Harmonics, Profile};
use crate::vehicle::{Suspension, Vehicle};
use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;
use std::f64::consts::TAU;

/// Simulation step \[s\] (the pipeline's 1 ms).
const DT: f64 = 1e-3;
/// Road amplitude \[m\].
const Z: f64 = 5e-3;
/// Length of a run \[s\].
const SECONDS: f64 = 60.0;
/// Start of the analysis window \[s\]: the lookup laws decide first at
/// about 15 s (10.02 s window + 5 s deadband at 100 Hz).
const SETTLE: f64 = 20.0;
/// The pipeline's record rate \[Hz\].
const RECORD_HZ: f64 = 100.0;
/// Relative tolerance of the invariants.
const TOL: f64 = 0.01;

/// Every how many samples the pipeline records at step `dt` (10 at 1 ms).
fn record_every(dt: f64) -> usize {
    (1.0 / (RECORD_HZ * dt)).round() as usize
}

/// The thesis car at 504.5 kg (`kt` 170 kN/m, no tyre damping).
fn vehicle() -> Vehicle {
    testkit::vehicle(504.5)
}

/// The plant a case runs on: the invariants hold for any suspension force
/// between the bodies, so the same check serves both.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Model {
    /// The linear quarter car ([`crate::plant::QuarterCarPlant`]).
    Linear,
    /// The thesis car on its documented dual-chamber pneumatic spring
    /// (`experiments/pneumatic.yaml`: flow valving with load holding,
    /// exponential integrator, [`crate::pneumatic::PneumaticPlant`]).
    Pneumatic,
}

impl Model {
    fn name(self) -> &'static str {
        match self {
            Model::Linear => "linear",
            Model::Pneumatic => "pneumatic",
        }
    }

    fn run(self, v: &Vehicle, p: &Profile, law: &mut AnyLaw, hw: &Hardware) -> LawHistory {
        match self {
            Model::Linear => simulate_any_history(v, p, law, hw).unwrap(),
            Model::Pneumatic => {
                simulate_pneumatic_any(&thesis_car(*v, thesis_flow()), p, law, hw).unwrap()
            }
        }
    }

    /// Whether a change of the commanded spring steps the spring force at
    /// the sample: the linear car's `ks` switches at once (by `-Δks·z_def`);
    /// the pneumatic charge flows through the valves, so its force is
    /// continuous and only the damper jumps.
    fn spring_steps(self) -> bool {
        match self {
            Model::Linear => true,
            Model::Pneumatic => false,
        }
    }
}

/// Ideal hardware, and a realistic set: a 20 Hz damper, the law at
/// 500 Hz, leaky-integrated velocities (0.2 Hz leak), the stroke rate
/// low-passed at 100 Hz, noisy and biased sensors (fixed seed).
fn hardware() -> [(&'static str, Hardware); 2] {
    let real = realistic_hardware();
    [("ideal", Hardware::IDEAL), ("realistic", real)]
}

/// A pure sine road `Z sin ωt` at `f` \[Hz\] on `t_n = n dt`. Its harmonics
/// hold the one sinusoid (`Δf = f`, `k = 1`, phase 0), all
/// [`crate::sim::stationary_state`] reads, so the run starts in the linear
/// car's stationary response under the law's first command.
fn sine(f: f64, seconds: f64, dt: f64) -> Profile {
    let n = (seconds / dt).round() as usize;
    let w = TAU * f;
    Profile {
        dt,
        elevation: (0..=n).map(|i| Z * (w * i as f64 * dt).sin()).collect(),
        segment_starts: vec![0, n],
        harmonics: Harmonics {
            df: f,
            n,
            k_lo: 1,
            phases: vec![0.0],
            amplitudes: vec![vec![Z]],
            offsets: vec![0.0],
        },
    }
}

/// Amplitude of the component at `w` \[rad/s\] of `x[i]` sampled at
/// `t[i]`: least-squares fit of `a sin + b cos + c` (module doc).
fn fundamental(x: impl Iterator<Item = (f64, f64)>, w: f64) -> f64 {
    let mut g = Matrix3::<f64>::zeros();
    let mut r = Vector3::<f64>::zeros();
    for (t, v) in x {
        let (s, c) = (w * t).sin_cos();
        let phi = Vector3::new(s, c, 1.0);
        g += phi * phi.transpose();
        r += phi * v;
    }
    let p = g.lu().solve(&r).expect("a window of a few periods");
    p[0].hypot(p[1])
}

/// The analysis window `[n0, n0 + N)`: the largest whole number of periods
/// from `SETTLE` to the run's end, `n0` a recorded sample.
fn window(w: f64, steps: usize, dt: f64) -> (usize, usize) {
    let record = record_every(dt);
    let n0 = ((SETTLE / dt).round() as usize).next_multiple_of(record);
    let period = TAU / w;
    let k = (((steps - n0) as f64 * dt) / period).floor();
    let n = (k * period / dt).round() as usize;
    (n0, n.min(steps - n0))
}

/// Which invariant a case checks.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Point {
    /// `ω₁`: the sprung acceleration.
    Wheel,
    /// `ω₂`: the suspension deflection.
    Total,
}

/// One run's measurements.
#[derive(Debug, Clone)]
struct Case {
    model: Model,
    law: &'static str,
    damper: [f64; 2],
    hardware: &'static str,
    point: Point,
    /// The analytic amplitude \[m/s² or m\].
    expected: f64,
    /// The fit on the recorded samples (left limits) at the full rate.
    full: f64,
    /// The same on every 100 Hz sample, as the pipeline records them.
    decimated: f64,
    /// The full-rate fit of the average of each sample's left and right
    /// limits (the signal with the command of the step before, and of the
    /// step after); equal to `full` for a quantity without jumps.
    mid: f64,
    /// Largest tyre deflection over the run, relative to the static one.
    tyre_margin: f64,
    lift_off: usize,
    /// Samples of the window where the signal jumps (left and right
    /// limits differ), per second.
    jumps_per_s: f64,
    /// Changes of the spring over the run, and the last one's time \[s\].
    spring_changes: usize,
    last_spring_change_s: f64,
}

impl Case {
    fn err(x: f64, expected: f64) -> f64 {
        x / expected - 1.0
    }
}

fn measure(
    model: Model,
    dt: f64,
    v: &Vehicle,
    spec: &LawSpec,
    damper: [f64; 2],
    hw: (&'static str, Hardware),
    point: Point,
) -> Case {
    let (ms, mus, kt) = (v.ms(), v.mus(), v.kt());
    let (w, expected) = match point {
        Point::Wheel => ((kt / mus).sqrt(), kt / ms * Z),
        Point::Total => ((kt / (ms + mus)).sqrt(), (ms + mus) / ms * Z),
    };
    let p = sine(w / TAU, SECONDS, dt);
    let mut law = spec.build(v, Some(&lookup_parts(v))).unwrap();
    let name = any_name(&law);
    assert_eq!(name, spec.law_name(), "LawSpec::build gave another law");
    let h: LawHistory = model.run(v, &p, &mut law, &hw.1);
    let (n0, n) = window(w, p.steps(), dt);
    let x: &[f64] = match point {
        Point::Wheel => &h.sprung_accel,
        Point::Total => &h.suspension_deflection,
    };
    let right = right_limits(
        &h,
        x,
        point,
        ms,
        hw.1.damper.is_ideal(),
        model.spring_steps(),
    );
    let jumps = (n0..n0 + n).filter(|&i| right[i] != x[i]).count();
    let t = |i: usize| i as f64 * dt;
    let full = fundamental((n0..n0 + n).map(|i| (t(i), x[i])), w);
    let decimated = fundamental(
        (n0..n0 + n).step_by(record_every(dt)).map(|i| (t(i), x[i])),
        w,
    );
    let mid = fundamental((n0..n0 + n).map(|i| (t(i), 0.5 * (x[i] + right[i]))), w);
    let y_max = h.tire_deflection.iter().copied().fold(f64::MIN, f64::max);
    let changes: Vec<usize> = (1..h.ks.len())
        .filter(|&i| h.ks[i] != h.ks[i - 1])
        .collect();
    Case {
        model,
        law: name,
        damper,
        hardware: hw.0,
        point,
        expected,
        full,
        decimated,
        mid,
        tyre_margin: y_max / (static_tire_load(v) / kt),
        lift_off: lift_off_count(v, &h.tire_deflection),
        jumps_per_s: jumps as f64 / (n as f64 * dt),
        spring_changes: changes.len(),
        last_spring_change_s: changes.last().map_or(f64::NAN, |&i| t(i)),
    }
}

/// The right limits of the recorded samples `x` (left limits: the signal
/// with the spring and damper in force over the step ending at the
/// sample): the same state with the spring and damper of the step from the
/// sample. The stroke is continuous; the sprung acceleration jumps by
/// `-(Δks·z_def + Δc·ż_def)/ms` where the spring changes (if a change of
/// spring steps its force, `spring_steps`: the linear car), and where the
/// coefficient changes if the damper is ideal (a lagging damper's
/// coefficient is continuous).
fn right_limits(
    h: &LawHistory,
    x: &[f64],
    point: Point,
    ms: f64,
    ideal_damper: bool,
    spring_steps: bool,
) -> Vec<f64> {
    if point == Point::Total {
        return x.to_vec();
    }
    (0..x.len())
        .map(|i| {
            if i == 0 {
                return x[0];
            }
            let dk = if spring_steps {
                h.ks[i] - h.ks[i - 1]
            } else {
                0.0
            };
            let dc = if ideal_damper {
                h.damping[i] - h.damping[i - 1]
            } else {
                0.0
            };
            x[i] - (dk * h.suspension_deflection[i] + dc * h.stroke_vel[i]) / ms
        })
        .collect()
}

/// Every law × two damper ranges (the thesis' 1500–4500 N·s/m and the
/// wide 300–4500 N·s/m) × two hardware sets × both invariant points, at
/// step `dt` on `model`, those for which `keep(hardware, point)` holds; in
/// parallel (each run is deterministic and the order is kept).
fn cases(model: Model, dt: f64, keep: impl Fn(&str, Point) -> bool) -> Vec<Case> {
    let v = vehicle();
    let mut jobs = vec![];
    for damper in [[1500.0, 4500.0], [300.0, 4500.0]] {
        for spec in all_laws(damper) {
            for hw in hardware() {
                for point in [Point::Wheel, Point::Total] {
                    if keep(hw.0, point) {
                        jobs.push((spec, damper, hw, point));
                    }
                }
            }
        }
    }
    jobs.par_iter()
        .map(|(spec, damper, hw, point)| measure(model, dt, &v, spec, *damper, *hw, *point))
        .collect()
}

fn describe(c: &Case) -> String {
    let q = match c.point {
        Point::Wheel => "sprung acceleration amplitude at f1 [m/s²]",
        Point::Total => "suspension deflection amplitude at f2 [m]",
    };
    format!(
        "{} (damper {:?} N·s/m), {} car, {} hardware, {q}",
        c.law,
        c.damper,
        c.model.name(),
        c.hardware
    )
}

/// Every law of [`LawSpec`] under ideal and realistic hardware at both
/// invariant points, 1 ms:
///
/// * the tyre stays in compression over the whole run;
/// * the signal's fundamental, from the average of each sample's left and
///   right limits (the trapezoidal rule on the piecewise-smooth signal),
///   is within 1 % of the analytic value;
/// * the recorded samples themselves (left limits), at full rate and as
///   the 100 Hz record, are within 1 % wherever the signal does not jump
///   in the window: the deflection always, the acceleration of every law
///   with the lagging damper. Where an ideal damper's coefficient jumps,
///   the record carries a first-order bias (up to several per cent, see
///   [`recorded_bias_at_command_changes_is_first_order_in_dt`]);
/// * decimating to 100 Hz moves clipped LQR's estimate by less than
///   0.05 percentage points: its record's deficit is not aliasing;
/// * the lookup laws switch their spring during the run.
///
/// Prints the table of errors with `--nocapture`.
#[test]
fn invariant_points_hold_for_every_law() {
    check_every_law(Model::Linear);
}

/// [`invariant_points_hold_for_every_law`] on the pneumatic plant: the
/// thesis car on its documented dual-chamber spring with flow-limited
/// charge changes, the same laws, hardware, road (`Z` = 5 mm, 2.5 % of the
/// half stroke) and tolerances. The spring force is nonlinear in the
/// stroke and lags the commanded design, but it acts between the two
/// bodies, so the invariants hold as for the linear car (only the damper
/// jumps at a command change: [`Model::spring_steps`]).
#[test]
fn invariant_points_hold_on_the_pneumatic_spring() {
    check_every_law(Model::Pneumatic);
}

/// The check of [`invariant_points_hold_for_every_law`] on `model`.
fn check_every_law(model: Model) {
    let cases = cases(model, DT, |_, _| true);
    let names: Vec<&str> = all_laws([1500.0, 4500.0])
        .iter()
        .map(|l| l.law_name())
        .collect();
    let mut distinct = names.clone();
    distinct.sort_unstable();
    distinct.dedup();
    // A law added to `LawSpec` must be linked into `after` and counted in
    // `ANY_LAWS`.
    assert_eq!(
        (names.len(), distinct.len()),
        (ANY_LAWS, ANY_LAWS),
        "the chain must hold every law once: {names:?}"
    );
    assert_eq!(cases.len(), 2 * ANY_LAWS * 2 * 2);
    println!(
        "model | law | damper | hardware | point | expected | err record 1 kHz [%] | err record 100 Hz [%] | err limits' mean [%] | jumps/s | y_max/y_static | spring changes (last at s)"
    );
    for c in &cases {
        println!(
            "{} | {} | {:?} | {} | {:?} | {:.5e} | {:+.4} | {:+.4} | {:+.4} | {:.1} | {:.3} | {} ({:.2})",
            c.model.name(),
            c.law,
            c.damper,
            c.hardware,
            c.point,
            c.expected,
            100.0 * Case::err(c.full, c.expected),
            100.0 * Case::err(c.decimated, c.expected),
            100.0 * Case::err(c.mid, c.expected),
            c.jumps_per_s,
            c.tyre_margin,
            c.spring_changes,
            c.last_spring_change_s,
        );
    }
    for c in &cases {
        let what = describe(c);
        assert!(
            c.tyre_margin < 1.0 && c.lift_off == 0,
            "{what}: the tyre pulls (largest deflection {:.3} of the static one)",
            c.tyre_margin
        );
        let check = |label: &str, x: f64| {
            let e = Case::err(x, c.expected);
            assert!(
                e.abs() < TOL,
                "{what}, {label}: measured {x:.6e}, expected {:.6e} ({:+.3} %)",
                c.expected,
                100.0 * e
            );
        };
        check("mean of left and right limits at 1 kHz", c.mid);
        if c.jumps_per_s == 0.0 {
            check("record at 1 kHz", c.full);
            check("record at 100 Hz", c.decimated);
        }
        if c.law == "clipped_lqr" {
            let d = 100.0 * (c.decimated - c.full) / c.expected;
            assert!(
                d.abs() < 0.05,
                "{what}: decimation to 100 Hz moves the estimate by {d:+.4} percentage points"
            );
        }
        if c.law.starts_with("lookup") {
            assert!(
                c.spring_changes >= 1,
                "{what}: the lookup table never switched"
            );
        }
    }
}

/// Where an ideal damper's coefficient changes at a sample, the recorded
/// sprung acceleration is the left limit there (the signal with the
/// previous step's command, what a sensor reads: [`crate::closed_loop`]).
/// A jump `J` on the sampling grid makes the sample sum miss the integral
/// by `J·dt/2` (trapezoidal rule: the average of the two limits), so the
/// record's fundamental carries a bias of order `dt × (jumps per period)`
/// that no window length removes. Test: for every ideal-hardware case at
/// `f₁` where the record and the limits' mean differ by more than 0.1 % at
/// 1 ms, the difference halves (ratio within [1.5, 2.5]; the switching
/// pattern itself moves a little with the step) at 0.5 ms, while the
/// limits' mean stays within 0.1 % at both steps.
#[test]
fn recorded_bias_at_command_changes_is_first_order_in_dt() {
    let ideal_wheel = |hw: &str, p: Point| hw == "ideal" && p == Point::Wheel;
    let coarse = cases(Model::Linear, DT, ideal_wheel);
    let fine = cases(Model::Linear, 0.5 * DT, ideal_wheel);
    let mut biased = 0;
    for (a, b) in coarse.iter().zip(&fine) {
        assert_eq!((a.law, a.damper), (b.law, b.damper));
        let (ea, eb) = (Case::err(a.full, a.expected), Case::err(b.full, b.expected));
        let (ma, mb) = (Case::err(a.mid, a.expected), Case::err(b.mid, b.expected));
        println!(
            "{} {:?}: record {:+.4} % -> {:+.4} %, limits' mean {:+.4} % -> {:+.4} % (1 ms -> 0.5 ms)",
            a.law,
            a.damper,
            100.0 * ea,
            100.0 * eb,
            100.0 * ma,
            100.0 * mb
        );
        let what = describe(a);
        assert!(
            ma.abs() < 1e-3 && mb.abs() < 1e-3,
            "{what}: limits' mean {:+.4} % at 1 ms, {:+.4} % at 0.5 ms",
            100.0 * ma,
            100.0 * mb
        );
        // The jump bias alone: the record less the limits' mean.
        let (ja, jb) = (ea - ma, eb - mb);
        if ja.abs() > 1e-3 {
            biased += 1;
            let ratio = ja / jb;
            assert!(
                (1.5..=2.5).contains(&ratio),
                "{what}: jump bias {:+.4} % at 1 ms, {:+.4} % at 0.5 ms (ratio {ratio:.2})",
                100.0 * ja,
                100.0 * jb
            );
        }
    }
    assert!(biased >= 5, "only {biased} biased cases");
}

/// The corner of [`invariant_points_hold_on_a_digressive_damper`]: a soft
/// and a hard digressive setting (rebound about three times compression,
/// knee 0.1 m/s), a continuously variable valve between them, and bump and
/// rebound stops at ±0.1 m, out of reach of the 5 mm road.
pub(crate) fn digressive_corner() -> crate::corner::CornerElements {
    use crate::corner::damper::{DamperMap, Setting, TwoSlope, Variable};
    use crate::corner::stops::{StopSpring, Stops};
    let two = |low: f64, high: f64| TwoSlope {
        low_ns_per_m: low,
        high_ns_per_m: high,
        knee_m_per_s: 0.1,
    };
    let stop = StopSpring::Polynomial {
        k1_n_per_m: 2e5,
        k2_n_per_m2: 0.0,
        k3_n_per_m3: 5e8,
    };
    crate::corner::CornerElements {
        damper: Some(DamperMap {
            settings: vec![
                Setting::Digressive {
                    rebound: two(1200.0, 500.0),
                    compression: two(400.0, 250.0),
                },
                Setting::Digressive {
                    rebound: two(9000.0, 2500.0),
                    compression: two(3000.0, 1000.0),
                },
            ],
            variable: Variable::Continuous,
            reference_velocity_m_per_s: 0.3,
        }),
        stops: Some(Stops {
            travel_m: [-0.1, 0.1],
            bump: stop.clone(),
            rebound: stop,
            damping_ns_per_m: 0.0,
        }),
        mr: None,
        rear_stops: None,
        tyre: crate::corner::Tyre::Bilateral,
        max_substep_s: crate::corner::plant::DEFAULT_MAX_SUBSTEP_S,
    }
}

/// The invariant points on a nonlinear corner: every law, on both damper
/// ranges, under ideal and realistic hardware, on the thesis car with the
/// digressive damper map and the stops of [`digressive_corner`]
/// ([`crate::corner::plant::NonlinearQuarterPlant`], every step by its
/// default integrator, the exponential midpoint step in two sub-steps).
/// The damper's force is nonlinear and asymmetric, but it acts between the
/// two bodies and the tyre stays linear and in contact, so both points
/// hold within 1 % (module doc).
#[test]
fn invariant_points_hold_on_a_digressive_damper() {
    use crate::corner::plant::NonlinearQuarterPlant;
    let corner = digressive_corner();
    nonlinear_invariant_points(
        |v, d| NonlinearQuarterPlant::new(v, d, DT, &corner).unwrap(),
        None,
    );
}

/// The invariant points with an MR damper (the modified Bouc–Wen model
/// with its coil lag, [`crate::corner::plant::MrQuarterPlant`]), scaled by
/// 0.65 to about the thesis band (its equivalent coefficient 1500–4450
/// N·s/m), with the stops of [`digressive_corner`] out of reach: the
/// hysteretic force also acts between the bodies, so both points hold
/// within 1 % for every law (each design's damping clipped to the MR
/// damper's band, each request through its inverse model).
#[test]
fn invariant_points_hold_with_an_mr_damper() {
    use crate::corner::mr::MrDamper;
    use crate::corner::plant::MrQuarterPlant;
    let corner = crate::corner::CornerElements {
        damper: None,
        mr: Some(MrDamper {
            force_scale: 0.65,
            ..MrDamper::default()
        }),
        ..digressive_corner()
    };
    nonlinear_invariant_points(|v, d| MrQuarterPlant::new(v, d, DT, &corner).unwrap(), None);
}

/// With tyre enveloping (`crate::events::envelope`: a 0.25 m patch at
/// 5 m/s: the wheel-hop frequency's wavelength is 0.51 m, and the patch
/// takes 35 % of its amplitude off, 3 % of the total point's at 1.8 m), on
/// the digressive corner: both
/// invariant points hold for every law within 1 % with `Z` the amplitude
/// of the road the tyre follows, `Z·sinc(L/λ)`.
#[test]
fn invariant_points_hold_on_the_road_the_tyre_follows() {
    use crate::corner::plant::NonlinearQuarterPlant;
    let corner = digressive_corner();
    nonlinear_invariant_points(
        |v, d| NonlinearQuarterPlant::new(v, d, DT, &corner).unwrap(),
        Some((0.25, 5.0)),
    );
}

/// Every law, both damper ranges, ideal and realistic hardware, both
/// points, on the plant `make(vehicle, designs)` builds. The signal is
/// taken as the mean of its left and right limits at each sample, the
/// right limit from the plant's own equations at the sample's state with
/// the command applied from that sample (the record and the limits' mean
/// where nothing jumps).
fn nonlinear_invariant_points<P>(
    make: impl Fn(Vehicle, &[Suspension]) -> P + Sync,
    envelope: Option<(f64, f64)>,
) where
    P: crate::plant::QuarterPlant,
{
    use crate::closed_loop::run_observed;
    use crate::laws::Law;
    let v = vehicle();
    let mut jobs = vec![];
    for damper in [[1500.0, 4500.0], [300.0, 4500.0]] {
        for spec in all_laws(damper) {
            for hw in hardware() {
                for point in [Point::Wheel, Point::Total] {
                    jobs.push((spec, damper, hw, point));
                }
            }
        }
    }
    assert_eq!(jobs.len(), 2 * ANY_LAWS * 2 * 2);
    let rows: Vec<String> = jobs
        .par_iter()
        .map(|(spec, damper, hw, point)| {
            let (ms, mus, kt) = (v.ms(), v.mus(), v.kt());
            let (w, expected) = match point {
                Point::Wheel => ((kt / mus).sqrt(), kt / ms * Z),
                Point::Total => ((kt / (ms + mus)).sqrt(), (ms + mus) / ms * Z),
            };
            let mut p = sine(w / TAU, SECONDS, DT);
            // With enveloping, the tyre follows the sine averaged over the
            // patch `L` at speed `V`: `Z` becomes `Z·sinc(L/λ)`, `λ = 2πV/ω`.
            let expected = match envelope {
                None => expected,
                Some((l, v)) => {
                    use crate::events::{EventSpan, Span};
                    let n = p.steps();
                    let spans = [Span {
                        start: 0,
                        end: n,
                        event: Some(EventSpan {
                            name: "measured",
                            first: 0,
                            end: n,
                        }),
                    }];
                    p = crate::events::envelope::envelope(&p, &spans, &[v], l).unwrap();
                    let x = std::f64::consts::PI * l * w / (TAU * v);
                    expected * x.sin() / x
                }
            };
            let mut law = spec.build(&v, Some(&lookup_parts(&v))).unwrap();
            let mut plant = make(v, &law.designs());
            let (mut left, mut right, mut y_max) = (vec![], vec![], f64::MIN);
            run_observed(&mut plant, &p, &mut law, &hw.1, |n, s, plant, x| {
                let o = &s.signals.outputs;
                let after = plant.signals(x, p.elevation[n], &s.applied);
                let (l, r) = match point {
                    Point::Wheel => (o.sprung_accel, after.outputs.sprung_accel),
                    Point::Total => (o.suspension_deflection, o.suspension_deflection),
                };
                left.push(l);
                right.push(r);
                y_max = y_max.max(o.tire_deflection);
            })
            .unwrap();
            assert!(
                y_max < static_tire_load(&v) / kt,
                "{}: the tyre lifts",
                spec.law_name()
            );
            let (n0, n) = window(w, p.steps(), DT);
            let t = |i: usize| i as f64 * DT;
            let mid = fundamental((n0..n0 + n).map(|i| (t(i), 0.5 * (left[i] + right[i]))), w);
            let e = Case::err(mid, expected);
            let what = format!("{} {damper:?} {} {point:?}", spec.law_name(), hw.0);
            assert!(
                e.abs() < TOL,
                "{what}: measured {mid:.6e}, expected {expected:.6e} ({:+.3} %)",
                100.0 * e
            );
            format!("{what} | {:+.4} %", 100.0 * e)
        })
        .collect();
    for r in rows {
        println!("{r}");
    }
}
