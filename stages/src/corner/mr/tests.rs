use super::*;

fn spencer() -> Mr {
    Mr::new(&MrDamper::default()).unwrap()
}

/// The full equations of the module doc by classical RK4 in time (the
/// second method), along `x = X sin ωt`, from rest at `volt`.
fn rk4_loop(p: &MrParameters, volt: f64, amp: f64, f: f64, t_end: f64, dt: f64) -> Vec<(f64, f64)> {
    let w = 2.0 * std::f64::consts::PI * f;
    let path = |t: f64| (amp * (w * t).sin(), amp * w * (w * t).cos());
    let rhs = |t: f64, s: [f64; 3]| -> [f64; 3] {
        let (x, v) = path(t);
        let [y, z, u] = s;
        let alpha = p.alpha_a_n_per_m + p.alpha_b_n_per_m_v * u;
        let c0 = p.c0a_ns_per_m + p.c0b_ns_per_m_v * u;
        let c1 = p.c1a_ns_per_m + p.c1b_ns_per_m_v * u;
        let yd = (alpha * z + c0 * v + p.k0_n_per_m * (x - y)) / (c0 + c1);
        let q = v - yd;
        let zd = -p.gamma_per_m2 * q.abs() * z * z.abs() - p.beta_per_m2 * q * z * z + p.a * q;
        [yd, zd, -p.eta_per_s * (u - volt)]
    };
    let force = |t: f64, s: [f64; 3]| {
        let (x, _) = path(t);
        let c1 = p.c1a_ns_per_m + p.c1b_ns_per_m_v * s[2];
        c1 * rhs(t, s)[0] + p.k1_n_per_m * (x - p.x0_m)
    };
    let mut s = [0.0, 0.0, volt];
    let n = (t_end / dt).round() as usize;
    let mut out = vec![(0.0, force(0.0, s))];
    for k in 0..n {
        let t = k as f64 * dt;
        let add = |a: [f64; 3], b: [f64; 3], h: f64| std::array::from_fn(|i| a[i] + h * b[i]);
        let k1 = rhs(t, s);
        let k2 = rhs(t + 0.5 * dt, add(s, k1, 0.5 * dt));
        let k3 = rhs(t + 0.5 * dt, add(s, k2, 0.5 * dt));
        let k4 = rhs(t + dt, add(s, k3, dt));
        for i in 0..3 {
            s[i] += dt / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        out.push(((k + 1) as f64 * dt, force((k + 1) as f64 * dt, s)));
    }
    out
}

/// `dz/dq = A − β z² − γ sgn(dq) z|z|` by RK4 in `q` with a fine step.
fn hysteresis_rk4(p: &MrParameters, z0: f64, dq: f64) -> f64 {
    let n = 20_000;
    let h = dq / n as f64;
    let sg = dq.signum();
    let g = |z: f64| p.a - p.beta_per_m2 * z * z - p.gamma_per_m2 * sg * z * z.abs();
    let mut z = z0;
    for _ in 0..n {
        let k1 = g(z);
        let k2 = g(z + 0.5 * h * k1);
        let k3 = g(z + 0.5 * h * k2);
        let k4 = g(z + h * k3);
        z += h / 6.0 * (k1 + 2.0 * (k2 + k3) + k4);
    }
    z
}

#[test]
fn the_hysteretic_arc_is_the_riccati_equations_solution() {
    // Every arc kind: with the motion, against it up to z = 0 and on, and
    // β ≠ γ both ways (tanh, linear and tan arcs), against RK4 in q.
    let zs = |p: &MrParameters| (p.a / (p.beta_per_m2 + p.gamma_per_m2)).sqrt();
    for (beta, gamma) in [(3.63e6, 3.63e6), (5e6, 2e6), (2e6, 5e6)] {
        let p = MrParameters {
            beta_per_m2: beta,
            gamma_per_m2: gamma,
            ..MrParameters::SPENCER_1997
        };
        let s = zs(&p);
        for z0 in [-0.99 * s, -0.5 * s, 0.0, 0.3 * s, 0.95 * s] {
            for dq in [-2e-4, -1e-5, -3e-6, 2e-6, 1e-5, 5e-4] {
                let (z, slope) = hysteresis(&p, z0, dq);
                let want = hysteresis_rk4(&p, z0, dq);
                assert!(
                    (z - want).abs() <= 1e-9 * s,
                    "β {beta} γ {gamma} z0 {z0} dq {dq}: {z} vs {want}"
                );
                let g = p.a - p.beta_per_m2 * z * z - p.gamma_per_m2 * dq.signum() * z * z.abs();
                assert!((slope - g).abs() <= 1e-9 * p.a, "{slope} vs {g}");
            }
        }
    }
}

#[test]
fn the_loops_agree_with_rk4_on_the_full_equations() {
    // Spencer et al.'s test: 2.5 Hz, 15 mm, at 0, 1.125 and 2.25 V; the
    // second method is RK4 in time on (y, z, u) at 1 µs (stable: the
    // fastest rate, ~ 2·(β+γ)·|ẋ−ẏ|·|z|, is under 3·10⁴ s⁻¹ here).
    let m = spencer();
    for volt in [0.0, 1.125, 2.25] {
        let lp = sine_loop(&m, volt, 0.015, 2.5, 2.0, 1e-4);
        let reference = rk4_loop(m.parameters(), volt, 0.015, 2.5, 0.8, 1e-6);
        let peak = reference.iter().map(|r| r.1.abs()).fold(0.0, f64::max);
        let mut worst: f64 = 0.0;
        for (k, f) in lp.force.iter().enumerate() {
            let want = reference[k * 100].1;
            worst = worst.max((f - want).abs());
        }
        assert!(
            worst <= 0.005 * peak,
            "{volt} V: worst {worst} N of peak {peak} N"
        );
    }
}

#[test]
fn the_force_converges_at_second_order_as_the_step_halves() {
    // The force along the 2.5 Hz, 15 mm loop at 1.5 V, against the same
    // integrator at a step 64 times finer: the ratio of successive errors
    // (max over the second cycle) is about 4.
    let m = spencer();
    let run = |dt: f64| sine_loop(&m, 1.5, 0.015, 2.5, 2.0, dt);
    let fine = run(1e-3 / 256.0);
    let err = |dt: f64| {
        let l = run(dt);
        let every = (dt / (1e-3 / 256.0)).round() as usize;
        let half = l.force.len() / 2;
        (half..l.force.len())
            .map(|k| (l.force[k] - fine.force[k * every]).abs())
            .fold(0.0, f64::max)
    };
    let e: Vec<f64> = [1e-3, 5e-4, 2.5e-4, 1.25e-4]
        .iter()
        .map(|&d| err(d))
        .collect();
    for w in e.windows(2) {
        let ratio = w[0] / w[1];
        assert!((3.0..6.0).contains(&ratio), "errors {e:?}: ratio {ratio}");
    }
}

#[test]
fn the_coil_follows_a_first_order_lag() {
    // A step from 0 to 2 V at rest: u(t) = 2 (1 − e^{−ηt}) at every step.
    let m = spencer();
    let eta = m.parameters().eta_per_s;
    let mut s = m.rest(0.0, 0.0);
    let dt = 1e-3;
    for k in 1..=40 {
        m.advance(&mut s, (0.0, 0.0), (0.0, 0.0), 2.0, dt);
        let want = 2.0 * (1.0 - (-eta * k as f64 * dt).exp());
        assert!((s.u - want).abs() <= 1e-12, "{k}: {} vs {want}", s.u);
    }
}

#[test]
fn the_damper_dissipates_more_at_a_higher_voltage_and_scales_with_kappa() {
    let m = spencer();
    let [lo, hi] = m.band();
    assert!(lo > 0.0 && hi > 2.5 * lo, "{lo} {hi}");
    // κ multiplies the force and the equivalent coefficient exactly.
    let half = Mr::new(&MrDamper {
        force_scale: 0.5,
        ..MrDamper::default()
    })
    .unwrap();
    let [l2, h2] = half.band();
    assert!((l2 - 0.5 * lo).abs() <= 1e-9 * lo && (h2 - 0.5 * hi).abs() <= 1e-9 * hi);
    // Every loop dissipates.
    for volt in [0.0, 1.0, 2.25] {
        let l = sine_loop(&m, volt, 0.015, 2.5, 2.0, 1e-4);
        let n = l.t.len();
        let w: f64 = (n / 2..n - 1)
            .map(|k| 0.5 * (l.force[k] * l.v[k] + l.force[k + 1] * l.v[k + 1]) * 1e-4)
            .sum();
        assert!(w > 0.0, "{volt} V: {w} J");
    }
}

#[test]
fn the_inverse_model_meets_a_request_inside_the_band_and_clips_outside() {
    let m = spencer();
    // A state mid-loop.
    let l = sine_loop(&m, 1.0, 0.015, 2.5, 1.0, 1e-4);
    let mut s = m.rest(0.0, 1.0);
    let mut prev = (l.x[0], l.v[0]);
    for k in 1..300 {
        m.advance(&mut s, prev, (l.x[k], l.v[k]), 1.0, 1e-4);
        prev = (l.x[k], l.v[k]);
    }
    let (x, v) = prev;
    let f = |u: f64| m.force(&MrState { u, ..s }, x, v);
    let (lo, hi) = (f(0.0), f(m.max_voltage()));
    let mid = 0.5 * (lo + hi);
    let u = m.voltage_for_force(&s, x, v, mid);
    assert!((f(u) - mid).abs() <= 0.01 * (hi - lo), "{} vs {mid}", f(u));
    assert_eq!(m.voltage_for_force(&s, x, v, lo - 100.0 * lo.signum()), 0.0);
    assert_eq!(m.voltage_for_force(&s, x, v, 10.0 * hi), m.max_voltage());
    // A design's voltage gives its coefficient back.
    let [c_lo, c_hi] = m.band();
    let cs = 0.5 * (c_lo + c_hi);
    let volt = m.voltage_for_design(cs);
    let c = m.equivalent_coefficient(volt, REFERENCE_VELOCITY_M_PER_S, REFERENCE_FREQUENCY_HZ);
    assert!((c - cs).abs() <= 0.01 * cs, "{c} vs {cs}");
}

#[test]
fn parameters_outside_their_range_are_refused_by_name() {
    let bad = |p: MrParameters| {
        Mr::new(&MrDamper {
            parameters: p,
            ..MrDamper::default()
        })
        .unwrap_err()
        .field
    };
    let s = MrParameters::SPENCER_1997;
    assert_eq!(bad(MrParameters { n: 1.5, ..s }), "parameters.n");
    assert_eq!(
        bad(MrParameters {
            c0a_ns_per_m: -1.0,
            ..s
        }),
        "parameters.c0a_ns_per_m"
    );
    assert_eq!(
        bad(MrParameters {
            eta_per_s: 0.0,
            ..s
        }),
        "parameters.eta_per_s"
    );
    assert_eq!(
        bad(MrParameters {
            alpha_b_n_per_m_v: f64::NAN,
            ..s
        }),
        "parameters.alpha_b_n_per_m_v"
    );
    assert_eq!(
        bad(MrParameters {
            beta_per_m2: -4e6,
            ..s
        }),
        "parameters.beta_per_m2"
    );
    let e = Mr::new(&MrDamper {
        force_scale: 0.0,
        ..MrDamper::default()
    })
    .unwrap_err();
    assert_eq!(e.field, "force_scale");
}
