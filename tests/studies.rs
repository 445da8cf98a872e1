//! The pneumatic spring, road events, road estimation and robust designs, each on a reduced run.

use crate::support::*;

/// A reduced pneumatic run at pipeline level (20 s course, two seeds):
/// the documented spring's schedule holds every selected design at ride
/// height with its stiffness (eq. 3 and the central difference within
/// 0.5 %) and the report is written; a spring with volumes so large that it
/// is nearly linear, with instantaneous charge changes, reproduces the
/// linear `evaluate` numbers within 1 % on every Tables 4-x metric, part
/// and suspension (found: below 1e-4 %).
#[test]
fn pneumatic_reduced_run_checks_schedule_and_linear_limit() {
    let dir = tempfile::tempdir().unwrap();
    let p = pneumatic_variant(dir.path(), "pn_doc.yaml", "  volume_factors: [1.25]\n");
    let o = run_in(dir.path(), &["-q", "run", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/pn_doc");
    let (t, _, _) = Lake::read_path(&out.join("pneumatic_schedule.parquet")).unwrap();
    let ok = t.bools("feasible").unwrap();
    let design = t.strs("design").unwrap();
    let factor = t.f64s("volume_factor").unwrap();
    assert_eq!(t.num_rows(), 2 * 5);
    for i in 0..t.num_rows() {
        assert!(
            ok[i],
            "{} × {}: {}",
            design[i],
            factor[i],
            t.strs("reason").unwrap()[i]
        );
        for col in ["stiffness_error_pct", "stiffness_fd_error_pct"] {
            let e = t.opt_f64s(col).unwrap()[i].unwrap();
            assert!(e.abs() < 0.5, "{col} {} × {}: {e} %", design[i], factor[i]);
        }
    }
    let md = std::fs::read_to_string(out.join("pneumatic/pneumatic.md")).unwrap();
    for s in [
        "Pressure schedule",
        "Transitions",
        "Deviation",
        "Switch records",
        "Volume sweep",
    ] {
        assert!(md.contains(s), "{s} missing from pneumatic.md");
    }
    let (tr, _, _) = Lake::read_path(&out.join("pneumatic_transitions.parquet")).unwrap();
    assert_eq!(tr.num_rows(), 12);
    assert!(
        tr.opt_f64s("tau_fit_s")
            .unwrap()
            .iter()
            .all(|x| x.is_some_and(|t| t > 0.0))
    );

    let p = pneumatic_variant(
        dir.path(),
        "pn_lin.yaml",
        "  a1_m2: 0.2\n  a2_m2: 0.198\n  v1_dead_m3: 20\n  v2_dead_m3: 20\n  stroke_m: 0.5\n  p_supply_pa: 2.0e7\n  valving: instant\n",
    );
    let o = run_in(dir.path(), &["-q", "run", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/pn_lin");
    let (d, _, _) = Lake::read_path(&out.join("pneumatic_deviation.parquet")).unwrap();
    let metric = d.strs("metric").unwrap();
    let dev = d.f64s("deviation_pct").unwrap();
    let mut checked = 0;
    for i in 0..d.num_rows() {
        if stages::evaluation::METRICS
            .iter()
            .any(|(m, _)| *m == metric[i])
        {
            assert!(dev[i].abs() < 1.0, "{}: {} %", metric[i], dev[i]);
            checked += 1;
        }
    }
    // 5 metrics × 3 parts × 2 suspensions.
    assert_eq!(checked, 30);
}

/// `pneumatic.ga` at two masses (454.5 and 554.5 kg) on the spring with
/// volumes × 2, whose reach at 554.5 kg (below 26.7 kN/m) cuts into the
/// design box: every archived design of the constrained GA has a pressure
/// schedule within [ambient, supply] at each mass its table serves
/// (checked here with the spring's own `schedule`, not the GA's violation),
/// while the unconstrained `pareto` archive leaves the reach; the
/// mass-table comparison pairs both tables' runs on the same roads, and its
/// means are the published `evaluate` variants' own numbers (recomputed
/// here to 1e-12).
#[test]
fn pneumatic_constrained_ga_and_mass_table() {
    let dir = tempfile::tempdir().unwrap();
    let p = write_quick_variant(dir.path(), "pn_ga.yaml", |t| {
        format!(
            "{}pneumatic:\n  ga:\n    volume_factor: 2.0\n",
            t.replace("duration_s: 30", "duration_s: 10")
                .replace("mass_kg: [504.5]", "mass_kg: [454.5, 554.5]")
                .replace("name: quick", "name: pn_ga")
        )
    });
    let o = run_in(dir.path(), &["-q", "run", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/pn_ga");
    let base = stages::pneumatic::DualChamberSpring::passenger_car();
    let sp = *base.params();
    let spring = base
        .with_dead_volumes(2.0 * sp.v1_dead, 2.0 * sp.v2_dead)
        .unwrap();
    let masses = [454.5, 554.5];
    for (file, at) in [
        ("single", &masses[..]),
        ("load_454.5kg", &masses[..1]),
        ("load_554.5kg", &masses[1..]),
    ] {
        let (t, _, _) =
            Lake::read_path(&out.join(format!("pneumatic_pareto/{file}.parquet"))).unwrap();
        assert!(t.num_rows() > 0, "{file}");
        for &ks in t.f64s("ks").unwrap() {
            for &m in at {
                assert!(spring.schedule(ks, m).is_ok(), "{file}: {ks} N/m at {m} kg");
            }
        }
    }
    let (free, _, _) = Lake::read_path(&out.join("pareto/554.5kg.parquet")).unwrap();
    assert!(
        free.f64s("ks")
            .unwrap()
            .iter()
            .any(|&ks| spring.schedule(ks, 554.5).is_err()),
        "the unconstrained archive leaves the reach"
    );
    let (t, _, _) = Lake::read_path(&out.join("pneumatic_mass_table.parquet")).unwrap();
    // 2 masses × 1 course × 3 parts × (5 metrics + DLC).
    assert_eq!(t.num_rows(), 2 * 3 * 6);
    assert!(t.i64s("n_seeds").unwrap().iter().all(|&n| n == 2));
    assert!(
        t.f64s("wrong_table_probability")
            .unwrap()
            .iter()
            .all(|&x| x < 1e-6)
    );
    let (m, pt, me, sched) = (
        t.f64s("mass_kg").unwrap(),
        t.strs("part").unwrap(),
        t.strs("metric").unwrap(),
        t.f64s("scheduled_mean").unwrap(),
    );
    let i = (0..t.num_rows())
        .find(|&i| m[i] == 554.5 && pt[i] == "whole" && me[i] == "sprung_accel_rms")
        .unwrap();
    let mut vals = vec![];
    for seed in [0, 1] {
        let (e, _, _) = Lake::read_path(&out.join(format!(
            "evaluate/pneumatic_load_554.5kg_short_s{seed}.parquet"
        )))
        .unwrap();
        let (pt, su, me, v) = (
            e.strs("part").unwrap(),
            e.strs("suspension").unwrap(),
            e.strs("metric").unwrap(),
            e.f64s("value").unwrap(),
        );
        vals.extend((0..e.num_rows()).filter_map(|j| {
            (pt[j] == "whole" && su[j] == "semi_active" && me[j] == "sprung_accel_rms")
                .then_some(v[j])
        }));
    }
    assert_eq!(vals.len(), 2);
    assert!((sched[i] - (vals[0] + vals[1]) / 2.0).abs() < 1e-12);
    let md = std::fs::read_to_string(out.join("pneumatic/pneumatic.md")).unwrap();
    assert!(md.contains("Constrained GA"), "{md}");
    assert!(md.contains("| load_554.5kg |"), "{md}");
}

/// A reduced events experiment (no lookup law, so no GA): the shock
/// metrics are in the controllers table for every law and event course,
/// the settling time only on event segments; `events.md` and its headline
/// are written. Pipeline-level physics: a bump at 1 km/h is quasi-static
/// (`|x_s − r| = |z + y| <= 1 %` of the height in the recorded 100 Hz
/// histories, the check of `stages::events::tests::slow_bump_is_quasi_static`
/// through the whole pipeline); the superposition of two bumps is checked
/// at stage level only (`stages::events::tests::two_bumps_superpose`).
/// The measured profile's bytes are in the key: a changed comment line
/// makes its runs stale and no other.
#[test]
fn reduced_events_run_has_shock_metrics() {
    let dir = tempfile::tempdir().unwrap();
    let csv: String = std::iter::once("distance_m,elevation_m\n".to_string())
        .chain((0..=100).map(|i| {
            let x = i as f64 * 0.05;
            format!(
                "{x:.2},{:.6}\n",
                0.01 * (std::f64::consts::TAU * x / 2.5).sin()
            )
        }))
        .collect();
    std::fs::create_dir(dir.path().join("profiles")).unwrap();
    std::fs::write(dir.path().join("profiles/p.csv"), &csv).unwrap();
    let exp = dir.path().join("ev.yaml");
    std::fs::write(
        &exp,
        "name: ev\ncourses:\n\
         \x20 bump: [{event: bump, height_m: 0.08, length_m: 3.7, speed_kmh: 30, lead_in_s: 0.2, duration_s: 3}]\n\
         \x20 slow: [{event: bump, height_m: 0.08, length_m: 3.0, speed_kmh: 1, lead_in_s: 0.2, duration_s: 13}]\n\
         \x20 step: [{event: step, height_m: 0.1, ramp_m: 0.05, speed_kmh: 10, duration_s: 3}]\n\
         \x20 meas: [{event: measured, file: profiles/p.csv, speed_kmh: 36, duration_s: 2}]\n\
         \x20 mixed:\n\
         \x20   - {s0: 64.0e-6, speed_kmh: 50, duration_s: 3}\n\
         \x20   - {event: pothole, depth_m: 0.05, length_m: 0.6, edge_length_m: 0.1, speed_kmh: 50, duration_s: 2}\n\
         sweep: {mass_kg: [504.5], course: [bump, slow, step, meas, mixed], seed: [0]}\n\
         outputs: {rrd_seeds: [0]}\ntargets: [controllers]\n\
         controllers:\n  laws:\n    - {name: p, law: passive, cs_ns_per_m: 3000}\n\
         \x20   - {name: sky, law: skyhook_continuous, c_sky_ns_per_m: 4000}\n",
    )
    .unwrap();
    let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/ev");
    let (t, _, _) = Lake::read_path(&out.join("controllers.parquet")).unwrap();
    let (ctl, course, part, metric, unit, mean) = (
        t.strs("controller").unwrap(),
        t.strs("course").unwrap(),
        t.strs("part").unwrap(),
        t.strs("metric").unwrap(),
        t.strs("unit").unwrap(),
        t.f64s("mean").unwrap(),
    );
    let get = |c: &str, co: &str, pt: &str, m: &str| {
        (0..t.num_rows())
            .find(|&i| ctl[i] == c && course[i] == co && part[i] == pt && metric[i] == m)
            .map(|i| (mean[i], unit[i].as_str()))
    };
    let shock = [
        ("vdv", "m/s^1.75"),
        ("mtvv", "m/s²"),
        ("mtvv_ratio", "1"),
        ("vdv_ratio", "1"),
        ("rms_insufficient", "flag"),
        ("peak_sprung_accel", "m/s²"),
        ("peak_stroke", "m"),
        ("min_tire_load", "N"),
    ];
    for c in ["p", "sky"] {
        for (co, pt) in [
            ("bump", "segment_1"),
            ("step", "segment_1"),
            ("meas", "segment_1"),
            ("mixed", "segment_2"),
        ] {
            for (m, u) in shock {
                let (v, got) = get(c, co, pt, m).unwrap_or_else(|| panic!("{c} {co} {pt} {m}"));
                assert_eq!(got, u, "{m}");
                assert!(v.is_finite(), "{c} {co} {m} = {v}");
            }
            let (ts, _) = get(c, co, pt, "settling_time_s").unwrap();
            assert!(ts.is_finite() && ts >= 0.0, "{c} {co} settling {ts}");
            assert!(get(c, co, "whole", "vdv").is_some());
        }
        // a random segment has the ISO metrics but no settling time
        assert!(get(c, "mixed", "segment_1", "vdv").is_some());
        assert!(get(c, "mixed", "segment_1", "settling_time_s").is_none());
        // a shock in a quiet record: the RMS is not enough (§6.3.3)
        assert_eq!(
            get(c, "bump", "segment_1", "rms_insufficient").unwrap().0,
            1.0
        );
    }
    // The flag is the §6.3.3 rule on the two ratios (one seed: the mean
    // is the value).
    for c in ["p", "sky"] {
        for co in ["bump", "step", "meas", "mixed"] {
            let v = |m: &str| get(c, co, "whole", m).unwrap().0;
            let rule = v("mtvv_ratio") > 1.5 || v("vdv_ratio") > 1.75;
            assert_eq!(
                v("rms_insufficient"),
                if rule { 1.0 } else { 0.0 },
                "{c} {co}"
            );
        }
    }
    let md = std::fs::read_to_string(out.join("events.md")).unwrap();
    assert!(md.contains("## bump, 504.5 kg (segment_1)") && md.contains("| sky |"));
    let head = std::fs::read_to_string(out.join("events_headline.md")).unwrap();
    assert!(head.contains("| sky |"), "{head}");
    // Quasi-static at 1 km/h, on the recorded histories.
    let (h, _, _) =
        Lake::read_path(&out.join("controllers/timehistory/504.5kg_slow_s0.parquet")).unwrap();
    let (z, load) = (
        h.f64s("p__suspension_deflection").unwrap(),
        h.f64s("p__dynamic_tire_load").unwrap(),
    );
    let worst = z
        .iter()
        .zip(load)
        .map(|(z, f)| (z - f / 170e3).abs())
        .fold(0.0, f64::max);
    assert!(worst <= 0.01 * 0.08, "max |xs - r| = {worst:e} m");
    // The profile's bytes are in the key; its path is not.
    let keys = || {
        let o = run_in(dir.path(), &["plan", "--json", exp.to_str().unwrap()]);
        let plan: Value = serde_json::from_slice(&o.stdout).unwrap();
        plan["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| (n["label"].as_str().unwrap().to_string(), n["key"].clone()))
            .collect::<std::collections::BTreeMap<_, _>>()
    };
    let before = keys();
    std::fs::write(
        dir.path().join("profiles/p.csv"),
        format!("# edited\n{csv}"),
    )
    .unwrap();
    let after = keys();
    for (label, k) in &before {
        // The file's node is named by its content: other bytes, another node.
        let Some(now) = after.get(label) else {
            assert!(label.starts_with("profile/"), "{label} is gone");
            continue;
        };
        let moved = now != k;
        let measured = label.contains("meas_s0")
            || ["controllers", "controllers_report", "events_report", "html"]
                .contains(&label.as_str());
        assert_eq!(moved, measured, "{label}");
    }
}

/// The reduced road-estimation benchmark (experiments/
/// road_estimation_reduced.yaml) end to end. With an ideal sensor, in
/// closed loop at the course's own speed, the count rule with the
/// pipeline's thresholds reproduces the thesis' controller of the same
/// experiment exactly: the same state runs as `evaluate`'s, the same
/// switches as the thesis' lookup table in `controllers.parquet`, and bit-identical ride metrics. In open
/// loop on stationary roads `rms_corrected` is unbiased within 5 % at
/// every speed, mass and design of the benchmark.
#[test]
fn reduced_estimation_benchmark() {
    let dir = tempfile::tempdir().unwrap();
    let exp = repo().join("experiments/road_estimation_reduced.yaml");
    let t0 = std::time::Instant::now();
    let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    eprintln!(
        "reduced estimation benchmark: {:.1} s",
        t0.elapsed().as_secs_f64()
    );
    let out = dir.path().join("data/experiments/road_estimation_reduced");
    let read = |p: &str| Lake::read_path(&out.join(p)).unwrap().0;
    let ctl = read("controllers.parquet");
    let mut compared = 0;
    for m in ["454.5", "554.5"] {
        let mut switches = 0.0;
        for s in [0, 1] {
            let ev = read(&format!("evaluate/{m}kg_classes_s{s}.parquet"));
            let run = read(&format!(
                "estimation_run/thesis_ideal_closed_100kmh_{m}kg_classes_s{s}.parquet"
            ));
            let a = read(&format!("states/{m}kg_classes_s{s}.parquet"));
            let b = read(&format!(
                "estimation_states/thesis_ideal_closed_100kmh_{m}kg_classes_s{s}.parquet"
            ));
            assert_eq!(a.i64s("state").unwrap(), b.i64s("state").unwrap());
            assert_eq!(a.f64s("t_start_s").unwrap(), b.f64s("t_start_s").unwrap());
            assert!(
                a.num_rows() > 3,
                "the controller switches: {}",
                a.num_rows()
            );
            let (ep, es, em, ev_) = (
                ev.strs("part").unwrap(),
                ev.strs("suspension").unwrap(),
                ev.strs("metric").unwrap(),
                ev.f64s("value").unwrap(),
            );
            let (rp, rm, rv) = (
                run.strs("part").unwrap(),
                run.strs("metric").unwrap(),
                run.opt_f64s("value").unwrap(),
            );
            for i in 0..ev.num_rows() {
                if es[i] != "semi_active" || em[i] == "time_to_class_state_s" {
                    continue;
                }
                let j = (0..run.num_rows())
                    .find(|&j| rp[j] == ep[i] && rm[j] == em[i])
                    .unwrap_or_else(|| panic!("no {} {} in the estimation run", ep[i], em[i]));
                assert_eq!(
                    rv[j].map(f64::to_bits),
                    Some(ev_[i].to_bits()),
                    "{m} kg seed {s}: {} {}",
                    ep[i],
                    em[i]
                );
                compared += 1;
            }
            let j = (0..run.num_rows())
                .find(|&j| rp[j] == "whole" && rm[j] == "switches")
                .unwrap();
            switches += rv[j].unwrap();
        }
        // The thesis' lookup table's mean switches over the seeds of that mass.
        let (cc, cm, cp, cme, cv) = (
            ctl.strs("controller").unwrap(),
            ctl.f64s("mass_kg").unwrap(),
            ctl.strs("part").unwrap(),
            ctl.strs("metric").unwrap(),
            ctl.f64s("mean").unwrap(),
        );
        let i = (0..ctl.num_rows())
            .find(|&i| {
                cc[i] == "semi_active"
                    && cm[i].to_string() == m
                    && cp[i] == "whole"
                    && cme[i] == "switches"
            })
            .expect("controller row");
        assert_eq!(cv[i], switches / 2.0, "{m} kg: controller switches");
    }
    assert!(compared >= 4 * 6 * 5, "{compared} values compared");
    let check = read("estimation_check.parquet");
    let bias = check.f64s("bias_pct").unwrap();
    assert_eq!(check.num_rows(), 2 * 2 * 4);
    for (i, b) in bias.iter().enumerate() {
        assert!(b.abs() < 5.0, "row {i}: bias {b} %");
    }
    assert!(check.bools("unbiased").unwrap().iter().all(|&u| u));
    let md = std::fs::read_to_string(out.join("estimation.md")).unwrap();
    assert!(md.contains("## Where the thesis' controller flips"), "{md}");
    let sum = read("estimation_summary.parquet");
    assert!(sum.num_rows() > 0);
}

/// Robust designs on the quick experiment: bad stochastic inputs are
/// located one-line errors; a small robust study rebuilds the selection
/// and thresholds from the robust Pareto set as their own variants and
/// compares nominal and robust designs on the perturbed population.
#[test]
fn robust_designs_validate_and_run() {
    let dir = tempfile::tempdir().unwrap();
    let p = repo().join("experiments/robust_design.yaml");
    let o = run_in(dir.path(), &["plan", p.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let cases: [(&str, &str, &[&str]); 2] = [
        (
            "spread.yaml",
            "name: x\nsweep: {mass_kg: [504.5]}\nrobust:\n  stochastic:\n    ms: {relative_normal: {sd: -0.1}}\n",
            &["spread.yaml:5:5", "robust.stochastic.ms", "-0.1"],
        ),
        (
            "samples.yaml",
            "name: x\nsweep: {mass_kg: [504.5]}\nrobust:\n  samples: 5000\n",
            &["samples.yaml:4:3", "robust.samples", "limit is 1024"],
        ),
    ];
    assert_each_refused(dir.path(), cases);
    let exp = write_quick_variant(dir.path(), "r.yaml", |t| {
        t + "targets: [robust_evaluate, thresholds]\nrobust:\n  mass_kg: 504.5\n  stochastic:\n    ms: {relative_normal: {sd: 0.08}}\n    cs: {relative_uniform: {half_width: 0.15}}\n  samples: 4\n  population: 200\n"
    });
    let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/quick");
    for f in [
        "selection/robust.parquet",
        "thresholds/robust.parquet",
        "selection.parquet",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    let (t, _, _) = Lake::read_path(&out.join("robust_evaluate.parquet")).unwrap();
    assert_eq!(t.num_rows(), 2 * 4 * 4);
    let (w, lo, hi) = (
        t.f64s("worst").unwrap(),
        t.f64s("worst_ci95_low").unwrap(),
        t.f64s("worst_ci95_high").unwrap(),
    );
    for i in 0..t.num_rows() {
        assert!(lo[i] <= w[i] && w[i] <= hi[i], "row {i}");
    }
    assert!(t.i64s("n_cars").unwrap().iter().all(|&n| n == 200));
}

/// `controller.window_s` and `controller.deadband_s` reach every road
/// estimator, the spectral ones (`rms_corrected`, `psd_fit`) at their
/// sensor's rate as well as the count rule: a changed window moves the
/// key of every estimation run and no other run's, and the run with it
/// decides otherwise (another detection delay), where it was once used by
/// the count rule alone.
#[test]
fn the_controller_window_reaches_every_road_estimator() {
    let dir = tempfile::tempdir().unwrap();
    let text = |window: &str| {
        format!(
            "name: w\n{window}ga: {{population: 16, generations: 4, hv_samples: 2000}}\ngrid: {{n: 9}}\nobjectives: {{nodes: 400}}\n\
             courses:\n  ab:\n    - {{s0: 4.0e-6, speed_kmh: 100, duration_s: 25}}\n    - {{s0: 256.0e-6, speed_kmh: 100, duration_s: 25}}\n\
             sweep: {{mass_kg: [504.5], course: [ab], seed: [0]}}\noutputs: {{rrd_seeds: []}}\ntargets: [estimation_summary]\n\
             estimation:\n  speeds_kmh: [100]\n  loops: [closed]\n  sensors: [{{name: ideal}}]\n  estimators:\n    - {{name: counts, kind: count_rule}}\n    - {{name: rms, kind: rms_corrected}}\n    - {{name: psd, kind: psd_fit}}\n"
        )
    };
    let plan = |name: &str, body: String| {
        let p = dir.path().join(name);
        std::fs::write(&p, body).unwrap();
        let o = run_in(dir.path(), &["plan", "--json", p.to_str().unwrap()]);
        assert!(o.status.success(), "{}", stderr(&o));
        let plan: Value = serde_json::from_slice(&o.stdout).unwrap();
        let keys: std::collections::BTreeMap<String, Value> = plan["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| (n["label"].as_str().unwrap().to_string(), n["key"].clone()))
            .collect();
        (p, keys)
    };
    let (thesis, before) = plan("thesis.yaml", text(""));
    let (short, after) = plan("short.yaml", text("controller: {window_s: 5.0}\n"));
    let runs: Vec<&String> = before
        .keys()
        .filter(|l| l.starts_with("estimation_run/"))
        .collect();
    assert_eq!(runs.len(), 3, "{runs:?}");
    for (label, k) in &before {
        let moved = after.get(label) != Some(k);
        if label.starts_with("estimation_run/") {
            assert!(moved, "{label} kept its key");
        } else if ![
            "estimation_summary",
            "estimation_report",
            "warnings",
            "html",
        ]
        .contains(&label.as_str())
        {
            // The design stages and the roads do not read the window.
            assert!(!moved, "{label} moved");
        }
    }
    let delay = |exp: &Path, name: &str| -> Vec<f64> {
        let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
        assert!(o.status.success(), "{}", stderr(&o));
        let (t, _, _) = Lake::read_path(&dir.path().join(format!(
            "data/experiments/w/estimation_run/{name}_ideal_closed_100kmh_504.5kg_ab_s0.parquet"
        )))
        .unwrap();
        let (m, v) = (t.strs("metric").unwrap(), t.opt_f64s("value").unwrap());
        (0..t.num_rows())
            .filter(|&i| m[i].starts_with("detection_delay"))
            .map(|i| v[i].unwrap_or(f64::NAN))
            .collect()
    };
    for name in ["rms", "psd"] {
        let (a, b) = (delay(&thesis, name), delay(&short, name));
        assert!(!a.is_empty());
        assert!(
            a.iter().zip(&b).any(|(x, y)| x.to_bits() != y.to_bits()),
            "{name}: the same detection delays with a 5 s window: {a:?}"
        );
    }
}

/// The MR damper's published loops (`susplab docs mr-loops`: Spencer et
/// al.'s parameters, 2.5 Hz, 15 mm, at 0, 1.125 and 2.25 V) against the
/// same equations integrated by scipy's implicit Radau IIA method at tight
/// tolerances (`tests/python/mr_radau.py`): every force within 0.05 % of
/// the loop's peak.
#[test]
#[ignore = "needs python3 with scipy (make pydeps): make test-external"]
fn mr_loops_agree_with_scipy_radau() {
    let loops = bin().args(["docs", "mr-loops"]).output().unwrap();
    assert!(loops.status.success(), "{}", stderr(&loops));
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("loops.csv");
    std::fs::write(&csv, &loops.stdout).unwrap();
    let o = std::process::Command::new("python3")
        .arg(repo().join("tests/python/mr_radau.py"))
        .arg(&csv)
        .output()
        .expect("python3 on PATH");
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{out}\n{}", stderr(&o));
    assert!(out.contains("3 passed, 0 failed"), "{out}");
}
