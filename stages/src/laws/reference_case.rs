//! The controllers' reference case, run over every fixed-spring law:
//! quarter car 400 / 50 kg, spring 20 kN/m, tire 250 kN/m, damper
//! 300–3000 N·s/m, passive soft / nominal / hard 300 / 1500 / 3000 N·s/m
//! (baseline nominal), `c_sky` 2500 N·s/m, hybrid `G` 2500 N·s/m and
//! α 0.5, SH-ADD crossover 1.5 Hz; one ISO 8608 segment `Gd(0.1) =
//! 256e-6 m³`, `w = 2`, spatial band 0.011–2.83 cycles/m, 72 km/h, 200 s,
//! the first 10 s left out of every metric; ideal sensors and damper,
//! `dt` 0.5 ms, 8 seeds.
//!
//! The road is built here from its own harmonics (ISO 8608 convention,
//! `Gd(n) = Gd(n0)·(n/n0)^-w`, `n0 = 0.1 cycle/m`; temporal
//! `G(f) = Gd(f/V)/V`, `A_k = sqrt(2 Δf G(f_k))`) and rendered by
//! [`crate::road::render`], so the case does not depend on the thesis'
//! two-slope spectrum.

use super::*;
use crate::closed_loop::simulate_any_history;
use crate::comfort::wk_weighted_stationary;
use crate::hardware::Hardware;
use crate::metrics::dynamic_tire_load_rms;
use crate::road::{Harmonics, Profile, render};
use crate::sim::rms;
use crate::vehicle::{QuarterCar, Vehicle};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;

/// An ISO 8608 single-slope profile: `gd0` \[m³\] at 0.1 cycle/m,
/// waviness `w`, spatial band `[n_lo, n_hi]` \[cycles/m\], speed `v`
/// \[m/s\], `seconds` at step `dt`, phases from `seed`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn iso8608_profile(
    gd0: f64,
    w: f64,
    n_lo: f64,
    n_hi: f64,
    v: f64,
    seconds: f64,
    dt: f64,
    seed: u64,
) -> Profile {
    let n = (seconds / dt).round() as usize;
    let df = 1.0 / (n as f64 * dt);
    let k_lo = ((n_lo * v / df).ceil() as usize).max(1);
    let k_hi = ((n_hi * v / df).floor() as usize).min(n / 2 - 1);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let phases: Vec<f64> = (k_lo..=k_hi).map(|_| rng.random::<f64>() * TAU).collect();
    let amplitudes = (k_lo..=k_hi)
        .map(|k| {
            let f = k as f64 * df;
            let g = gd0 * (f / v / 0.1).powf(-w) / v;
            (2.0 * df * g).sqrt()
        })
        .collect();
    let h = Harmonics {
        df,
        n,
        k_lo,
        phases,
        amplitudes: vec![amplitudes],
        offsets: vec![0.0],
    };
    render(h, dt, vec![0, n])
}

/// (name, law) of every fixed-spring law of the case.
fn laws(v: Vehicle) -> Vec<(&'static str, AnyLaw)> {
    let ks = 20e3;
    let r = DamperRange::new(300.0, 3000.0).unwrap();
    let s = |c| crate::vehicle::Suspension::new(ks, c).unwrap();
    vec![
        ("passive_soft", AnyLaw::from(Passive::new(s(300.0)))),
        ("passive_nominal", AnyLaw::from(Passive::new(s(1500.0)))),
        ("passive_hard", AnyLaw::from(Passive::new(s(3000.0)))),
        (
            "skyhook_on_off",
            AnyLaw::from(SkyhookOnOff::new(ks, r).unwrap()),
        ),
        (
            "skyhook_continuous",
            AnyLaw::from(SkyhookContinuous::new(ks, r, 2500.0).unwrap()),
        ),
        (
            "groundhook_on_off",
            AnyLaw::from(GroundhookOnOff::new(ks, r).unwrap()),
        ),
        (
            "hybrid",
            AnyLaw::from(Hybrid::new(ks, r, 2500.0, 0.5).unwrap()),
        ),
        ("add", AnyLaw::from(Add::new(ks, r).unwrap())),
        ("sh_add", AnyLaw::from(ShAdd::new(ks, r, 1.5).unwrap())),
        (
            "clipped_lqr",
            AnyLaw::from(
                ClippedLqr::new(v, ks, r, LqrWeights::diagonal(1.0, 1e5, 1e3, 1e-6)).unwrap(),
            ),
        ),
    ]
}

/// Weighted RMS sprung acceleration and RMS dynamic tire load after 10 s.
fn metrics(v: &Vehicle, p: &Profile, law: &mut AnyLaw) -> [f64; 2] {
    let start = QuarterCar::new(*v, law.designs()[0]);
    let h = simulate_any_history(v, p, law, &Hardware::IDEAL).unwrap();
    let skip = (10.0 / p.dt).round() as usize;
    let aw = wk_weighted_stationary(&start, p, &h.sprung_accel);
    [
        rms(&aw[skip..]),
        dynamic_tire_load_rms(v, &h.tire_deflection[skip..]),
    ]
}

/// The reference case, 8 seeds × 10 laws × 400,000 steps: improvement over
/// the nominal passive car, per seed paired, mean over seeds. Ignored: it
/// takes a few seconds and prints a table for the report; run with
/// `cargo test --release -p susplab-stages reference_case -- --ignored --nocapture`.
/// Sanity checks only (the independent figures are held outside the
/// project): skyhook-type laws improve comfort, groundhook on-off is
/// within a few percent of the hard damper on both metrics.
#[test]
#[ignore = "prints the reference case's table, a few seconds: cargo test --release -p susplab-stages reference_case -- --ignored --nocapture"]
fn reference_case() {
    let v = Vehicle::new(400.0, 50.0, 250e3).unwrap();
    let seeds = 8;
    let names: Vec<&str> = laws(v).iter().map(|l| l.0).collect();
    let mut per_seed = vec![vec![[0.0; 2]; names.len()]; seeds];
    for (seed, row) in per_seed.iter_mut().enumerate() {
        let p = iso8608_profile(256e-6, 2.0, 0.011, 2.83, 20.0, 200.0, 0.5e-3, seed as u64);
        for (i, (_, mut law)) in laws(v).into_iter().enumerate() {
            row[i] = metrics(&v, &p, &mut law);
        }
    }
    let base = 1; // passive_nominal
    println!("law | aw [m/s²] | improvement aw [%] | F_dyn rms [N] | improvement F_dyn [%]");
    let mut imp = vec![[0.0; 2]; names.len()];
    for (i, name) in names.iter().enumerate() {
        let mut mean = [0.0; 2];
        for row in &per_seed {
            for m in 0..2 {
                imp[i][m] += 100.0 * (row[base][m] - row[i][m]) / row[base][m] / seeds as f64;
                mean[m] += row[i][m] / seeds as f64;
            }
        }
        println!(
            "{name} | {:.4} | {:+.2} | {:.1} | {:+.2}",
            mean[0], imp[i][0], mean[1], imp[i][1]
        );
    }
    let idx = |n: &str| names.iter().position(|x| *x == n).unwrap();
    for law in ["skyhook_on_off", "skyhook_continuous", "sh_add"] {
        assert!(imp[idx(law)][0] > 0.0, "{law} must improve comfort");
    }
    let (g, h) = (imp[idx("groundhook_on_off")], imp[idx("passive_hard")]);
    assert!(
        (g[0] - h[0]).abs() < 10.0 && (g[1] - h[1]).abs() < 10.0,
        "{g:?} vs {h:?}"
    );
}

/// The helper's road has the ISO 8608 variance: over the full period the
/// sample variance is `Σ A_k²/2` (Parseval, 1e-9); that sum is the midpoint
/// rule of `∫ Gd(n) dn = Gd(n0) n0² (1/n_a - 1/n_b)` (`w = 2`) over the
/// cells `[(k_lo - 1/2) Δf, (k_hi + 1/2) Δf] / V` (1e-4), and within
/// `1/(2 k_lo)` ≈ 1.1 % of the nominal band's integral.
#[test]
fn iso8608_helper_has_its_variance() {
    let (v, dt) = (20.0, 0.5e-3);
    let p = iso8608_profile(256e-6, 2.0, 0.011, 2.83, v, 200.0, dt, 1);
    let e = &p.elevation[..p.steps()];
    let var = e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64;
    let parseval: f64 = p.harmonics.amplitudes[0].iter().map(|a| a * a / 2.0).sum();
    assert!((var / parseval - 1.0).abs() < 1e-9, "{var} vs {parseval}");
    let h = &p.harmonics;
    let k_hi = h.k_lo + h.amplitudes[0].len() - 1;
    let band = |a: f64, b: f64| 256e-6 * 0.01 * (1.0 / a - 1.0 / b);
    let cells = band(
        (h.k_lo as f64 - 0.5) * h.df / v,
        (k_hi as f64 + 0.5) * h.df / v,
    );
    assert!(
        (parseval / cells - 1.0).abs() < 1e-4,
        "{parseval} vs {cells}"
    );
    let nominal = band(0.011, 2.83);
    let riemann = 0.5 / h.k_lo as f64;
    assert!(
        (parseval / nominal - 1.0).abs() < 1.2 * riemann,
        "{parseval} vs {nominal}"
    );
}
