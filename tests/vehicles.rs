//! The half and the full car: search, lookup table on both axles, preview, recordings.

use crate::support::*;

/// A reduced half-car run (NSGA-II 12 × 5 and Sobol' at the same 60
/// evaluations, two seeds, a 256-design bounds sample) writes the
/// archives, the bounds, the quality table and the report, every table
/// with its `model` column; the Sobol' archive's evaluations equal the
/// GA's; each hypervolume lies in the reference box with a positive Monte
/// Carlo error; the paired differences average to the summary row.
#[test]
fn half_car_reduced_run_writes_archive_and_quality() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("hc.yaml");
    std::fs::write(
        &p,
        "name: hc\ntargets: [mdof_quality]\nobjectives: {nodes: 400}\nvehicle_model:\n  kind: half_car\n  search: {seeds: [1, 2], population: 12, generations: 5}\n  quality: {bounds_samples: 256, hv_samples: 20000}\n",
    )
    .unwrap();
    let o = run_in(dir.path(), &["-q", "run", p.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/hc");
    let read = |rel: &str| {
        let (t, _, _) = Lake::read_path(&out.join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"));
        assert!(
            t.num_rows() > 0 && t.strs("model").unwrap().iter().all(|v| v == "half_car"),
            "{rel}"
        );
        t
    };
    for method in ["nsga2", "sobol"] {
        for seed in [1, 2] {
            let a = read(&format!("mdof_search/half_car_{method}_s{seed}.parquet"));
            let names = a.strs("name").unwrap();
            for n in ["ks_front", "cs_rear", "comfort", "handling", "olley_ratio"] {
                assert!(names.iter().any(|x| x == n), "{method}: {n}");
            }
            let ev = names.iter().position(|n| n == "evaluations").unwrap();
            assert_eq!(a.f64s("value").unwrap()[ev], 60.0, "{method} s{seed}");
        }
    }
    read("mdof_bounds/half_car.parquet");
    let q = read("mdof_quality/half_car.parquet");
    let (seed, metric, value, se) = (
        q.i64s("seed").unwrap(),
        q.strs("metric").unwrap(),
        q.f64s("value").unwrap(),
        q.f64s("mc_std_error").unwrap(),
    );
    let mut diffs = vec![];
    let mut summary = None;
    for i in 0..q.num_rows() {
        let (s, k, v) = (seed[i], metric[i].as_str(), value[i]);
        if k == "hypervolume" && s > 0 {
            assert!(v > 0.0 && v <= 1.1f64.powi(3), "{s}: {v}");
            assert!(se[i] > 0.0);
        }
        if k == "hv_difference" {
            if s > 0 {
                diffs.push(v);
            } else {
                summary = Some(v);
            }
        }
    }
    assert_eq!(diffs.len(), 2);
    let mean = (diffs[0] + diffs[1]) / 2.0;
    assert!((summary.unwrap() - mean).abs() < 1e-15);
    let md = std::fs::read_to_string(out.join("half_car.md")).unwrap();
    assert!(md.contains("HV(NSGA-II) − HV(Sobol')"), "{md}");
}

/// A reduced lookup-table run on the half car (NSGA-II 24 × 6 archive,
/// one 2 × 20 s course from class A to class D at 100 and 60 km/h, two
/// road seeds, one recorded): the design table holds both axles' four
/// states, each picked from the archive, with thresholds decreasing C↔D >
/// B↔C > A↔B; the summary pairs `once` and `per_axle` with the passive car
/// on both seeds (`n_seeds` 2), the passive car's improvement is 0, the
/// controller counts have no improvement; `once` switches the rear as
/// often as the front with a lag of about `L/v` (0.1 s at 100 km/h, 0.168 s
/// at 60 km/h: between 100 and 170 samples); the recording holds every
/// classification's bounce, pitch and wheel hop.
#[test]
fn half_car_lookup_reduced_run() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("hl.yaml");
    std::fs::write(
        &p,
        "name: hl\ntargets: [mdof_lookup]\nobjectives: {nodes: 400}\n\
         courses:\n  ad:\n    - {s0: 4.0e-6, speed_kmh: 100, duration_s: 20}\n    - {s0: 256.0e-6, speed_kmh: 60, duration_s: 20}\n\
         sweep: {mass_kg: [504.5], course: [ad], seed: [0, 1]}\n\
         vehicle_model:\n  kind: half_car\n  search: {methods: [nsga2], seeds: [1], population: 24, generations: 6}\n  quality: {bounds_samples: 256, hv_samples: 2000}\n  lookup: {modes: [once, per_axle], record_seeds: [0]}\n",
    )
    .unwrap();
    let o = run_in(dir.path(), &["-q", "run", p.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/hl");
    let (d, _, _) = Lake::read_path(&out.join("mdof_lookup_design/half_car.parquet")).unwrap();
    assert_eq!(d.num_rows(), 8);
    let (cd, bc, ab) = (
        d.f64s("threshold_cd").unwrap(),
        d.f64s("threshold_bc").unwrap(),
        d.f64s("threshold_ab").unwrap(),
    );
    for i in 0..8 {
        assert!(cd[i] > bc[i] && bc[i] > ab[i] && ab[i] > 0.0, "row {i}");
    }
    let (a, _, _) = Lake::read_path(&out.join("mdof_search/half_car_nsga2_s1.parquet")).unwrap();
    let size = a
        .strs("name")
        .unwrap()
        .iter()
        .position(|n| n == "archive_size")
        .unwrap();
    let size = a.f64s("value").unwrap()[size] as i64;
    assert!(
        d.i64s("archive_design")
            .unwrap()
            .iter()
            .all(|&i| (0..size).contains(&i))
    );
    let (t, _, _) = Lake::read_path(&out.join("mdof_lookup.parquet")).unwrap();
    assert!(t.strs("model").unwrap().iter().all(|m| m == "half_car"));
    let (ctl, part, met) = (
        t.strs("controller").unwrap(),
        t.strs("part").unwrap(),
        t.strs("metric").unwrap(),
    );
    let (mean, n, imp) = (
        t.f64s("mean").unwrap(),
        t.i64s("n_seeds").unwrap(),
        t.opt_f64s("improvement_pct").unwrap(),
    );
    let row = |c: &str, m: &str| {
        (0..t.num_rows())
            .find(|&i| ctl[i] == c && part[i] == "whole" && met[i] == m)
            .unwrap_or_else(|| panic!("{c} {m}"))
    };
    for c in ["passive", "once", "per_axle"] {
        let i = row(c, "vibration_total_value");
        assert_eq!(n[i], 2, "{c}");
        assert!(imp[i].is_some(), "{c}");
    }
    assert_eq!(imp[row("passive", "seat_accel_wk_rms")], Some(0.0));
    let i = row("once", "front_switches");
    assert!(imp[i].is_none());
    assert_eq!(mean[i], mean[row("once", "rear_switches")]);
    if mean[i] > 0.0 {
        let lag = mean[row("once", "rear_lag_samples")];
        assert!((100.0..=170.0).contains(&lag), "lag {lag}");
    }
    let rrd = out.join("rrd/half_car_ad_s0.rrd");
    let rows = susplab::recording::rrd_row_counts(&rrd).unwrap();
    for e in [
        "bounce/passive",
        "pitch/once",
        "front_wheel_hop/per_axle",
        "rear_state/once",
    ] {
        assert!(rows.keys().any(|k| k.contains(e)), "{e}: {rows:?}");
    }
}

/// The rear law with and without preview on the thesis' three courses,
/// reduced (NSGA-II 24 × 6 archive, three road seeds — the fewest with
/// an interval — one recorded): the
/// summary pairs `rear_lqr` and `preview` with the passive car and, as
/// `preview_vs_rear_lqr`, the preview with its twin on the same roads
/// (`n_seeds` 3, an improvement with its interval on every course and
/// ride metric); the mean commanded rear coefficient lies in the default
/// range [300, 4500] N·s/m; `half_car_lookup.md` has the preview line per
/// course; the recording holds the rear coefficient of both laws. The
/// paired improvements are printed (the sign is a result, not asserted).
#[test]
fn half_car_preview_reduced_run() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("hp.yaml");
    std::fs::write(
        &p,
        "name: hp\ntargets: [mdof_lookup]\nobjectives: {nodes: 400}\n\
         sweep: {mass_kg: [504.5], seed: [0, 1, 2]}\n\
         vehicle_model:\n  kind: half_car\n  search: {methods: [nsga2], seeds: [1], population: 24, generations: 6}\n  quality: {bounds_samples: 256, hv_samples: 2000}\n  lookup: {modes: [rear_lqr, preview], record_seeds: [0]}\n",
    )
    .unwrap();
    let o = run_in(dir.path(), &["-q", "run", p.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/hp");
    let (t, _, _) = Lake::read_path(&out.join("mdof_lookup.parquet")).unwrap();
    let (ctl, course, part, met) = (
        t.strs("controller").unwrap(),
        t.strs("course").unwrap(),
        t.strs("part").unwrap(),
        t.strs("metric").unwrap(),
    );
    let (mean, n, imp, lo, hi) = (
        t.f64s("mean").unwrap(),
        t.i64s("n_seeds").unwrap(),
        t.opt_f64s("improvement_pct").unwrap(),
        t.opt_f64s("improvement_ci95_low").unwrap(),
        t.opt_f64s("improvement_ci95_high").unwrap(),
    );
    let row = |c: &str, co: &str, m: &str| {
        (0..t.num_rows())
            .find(|&i| ctl[i] == c && course[i] == co && part[i] == "whole" && met[i] == m)
            .unwrap_or_else(|| panic!("{c} {co} {m}"))
    };
    for co in ["course1", "course2", "course3"] {
        for c in ["rear_lqr", "preview"] {
            let i = row(c, co, "vibration_total_value");
            assert_eq!(n[i], 3);
            assert!(imp[i].is_some(), "{c} {co}");
            let i = row(c, co, "rear_damping_mean");
            assert!((300.0..=4500.0).contains(&mean[i]), "{c} {co}: {}", mean[i]);
        }
        for m in [
            "vibration_total_value",
            "pitch_accel_we_rms",
            "rear_suspension_deflection_rms",
            "rear_dynamic_load_coefficient",
        ] {
            let i = row("preview_vs_rear_lqr", co, m);
            assert_eq!(n[i], 3);
            let (x, a, b) = (imp[i].unwrap(), lo[i].unwrap(), hi[i].unwrap());
            assert!(a <= x && x <= b && x.is_finite(), "{co} {m}");
            eprintln!("preview vs rear_lqr {co} {m}: {x:+.2} [{a:+.2}, {b:+.2}] %");
        }
    }
    let md = std::fs::read_to_string(out.join("half_car_lookup.md")).unwrap();
    assert_eq!(
        md.matches("Preview against its no-preview twin").count(),
        3,
        "{md}"
    );
    let rows =
        susplab::recording::rrd_row_counts(&out.join("rrd/half_car_course1_s0.rrd")).unwrap();
    for e in [
        "rear_damping/preview",
        "rear_damping/rear_lqr",
        "bounce/passive",
    ] {
        assert!(rows.keys().any(|k| k.contains(e)), "{e}: {rows:?}");
    }
}

/// The full car's time histories: on a course of two segments (one seed)
/// the recording holds bounce, pitch, roll, their accelerations and the
/// seat beside every wheel's signals, in Parquet and in a decodable `.rrd`.
/// The documented car is laterally symmetric, so on fully correlated tracks
/// it does not roll (|roll| below 1e-12 rad while the body bounces by
/// millimetres), and on the exponential coherence model it does.
#[test]
fn full_car_records_body_motion_and_wheels() {
    let dir = tempfile::tempdir().unwrap();
    let mut roll_rms = vec![];
    for (name, coherence) in [
        ("fc_full", "{model: full}"),
        ("fc_exp", "{model: exponential, rho: 2.0}"),
    ] {
        let p = dir.path().join(format!("{name}.yaml"));
        std::fs::write(
            &p,
            format!(
                "name: {name}\ntargets: [mdof_bounds]\ncourses:\n  two:\n    - {{s0: 16.0e-6, speed_kmh: 72, duration_s: 10}}\n    - {{s0: 64.0e-6, speed_kmh: 50, duration_s: 10}}\nsweep: {{course: [two], seed: [0]}}\nvehicle_model:\n  kind: full_car\n  coherence: {coherence}\n  quality: {{bounds_samples: 64, hv_samples: 1000}}\n"
            ),
        )
        .unwrap();
        let o = run_in(dir.path(), &["-q", "run", p.to_str().unwrap()]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let out = dir.path().join("data/experiments").join(name);
        let (t, _, _) = Lake::read_path(&out.join("full_car/timehistory/two_s0.parquet")).unwrap();
        assert_eq!(t.num_rows(), 2000, "20 s at 100 Hz");
        for c in [
            "time_s",
            "road_LF_m",
            "road_RR_m",
            "bounce",
            "pitch",
            "roll",
        ] {
            assert!(t.column(c).is_some(), "{name}: {c}");
        }
        for w in ["LF", "RF", "LR", "RR"] {
            for s in ["suspension_deflection", "tire_deflection", "unsprung_accel"] {
                assert!(t.column(&format!("{w}__{s}")).is_some(), "{name}: {w} {s}");
            }
        }
        let rms = |c: &str| {
            let v = t.f64s(c).unwrap();
            (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
        };
        assert!(rms("bounce") > 1e-3, "{name}: bounce {}", rms("bounce"));
        roll_rms.push(rms("roll"));
        let rows =
            susplab::recording::rrd_row_counts(&out.join("rrd/full_car_two_s0.rrd")).unwrap();
        for e in [
            "body/roll",
            "body/seat_accel",
            "tire_deflection/LF",
            "road/RR",
        ] {
            assert!(rows.keys().any(|k| k.contains(e)), "{name}: {e}: {rows:?}");
        }
    }
    assert!(roll_rms[0] < 1e-12, "full coherence: roll {}", roll_rms[0]);
    assert!(
        roll_rms[1] > 1e-4,
        "exponential coherence: roll {}",
        roll_rms[1]
    );
}

/// The laws of `controllers.laws` run per corner on the half car
/// (`vehicle_model`), and the passive law there is the passive half car:
/// the front and rear corners' stroke and wheel-acceleration RMS of the
/// `passive` entry (`control_run`, through `stages::scenario` on the
/// given road) equal, within 1e-9 relative, the passive car's per-axle
/// values that `mdof_lookup_run` computes by its own path on the same
/// `road` node. Every run table names the model and its corners.
#[test]
fn controllers_run_per_corner_on_the_half_car_as_its_passive_car_does() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("hc.yaml");
    std::fs::write(
        &p,
        "name: hc\ntargets: [mdof_lookup, controllers]\nobjectives: {nodes: 400}\n\
         courses:\n  ad:\n    - {s0: 4.0e-6, speed_kmh: 100, duration_s: 10}\n    - {s0: 256.0e-6, speed_kmh: 60, duration_s: 10}\n\
         sweep: {mass_kg: [504.5], course: [ad], seed: [0, 1]}\noutputs: {rrd_seeds: []}\n\
         vehicle_model:\n  kind: half_car\n  search: {methods: [nsga2], seeds: [1], population: 12, generations: 3}\n  quality: {bounds_samples: 64, hv_samples: 1000}\n  lookup: {modes: [once], record_seeds: []}\n\
         controllers:\n  baseline: passive\n  metrics: {settle_s: 0}\n  laws:\n    - {name: passive, law: passive, cs_ns_per_m: 3000}\n    - {name: sh_add, law: sh_add, crossover_hz: 1.5}\n",
    )
    .unwrap();
    let o = run_in(dir.path(), &["-q", "run", p.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/hc");
    for seed in [0, 1] {
        let (c, _, _) = Lake::read_path(
            // The car's own mass (vehicle_model.sprung_mass_kg) names the run.
            &out.join(format!("control_run/passive_2018kg_ad_s{seed}.parquet")),
        )
        .unwrap();
        let (m, _, _) =
            Lake::read_path(&out.join(format!("mdof_lookup_run/passive_ad_s{seed}.parquet")))
                .unwrap();
        assert!(c.strs("model").unwrap().iter().all(|m| m == "half_car"));
        let corners: std::collections::BTreeSet<&str> = c
            .strs("corner")
            .unwrap()
            .iter()
            .map(|s| s.as_str())
            .collect();
        assert_eq!(corners, ["front", "rear"].into_iter().collect());
        let value = |t: &susplab::table::Table, corner: Option<&str>, metric: &str| -> f64 {
            let (pt, me, v) = (
                t.strs("part").unwrap(),
                t.strs("metric").unwrap(),
                t.f64s("value").unwrap(),
            );
            let co = corner.map(|_| t.strs("corner").unwrap());
            (0..t.num_rows())
                .find(|&i| {
                    pt[i] == "whole"
                        && me[i] == metric
                        && co.is_none_or(|co| Some(co[i].as_str()) == corner)
                })
                .map(|i| v[i])
                .unwrap_or_else(|| panic!("no row {corner:?} {metric}"))
        };
        for axle in ["front", "rear"] {
            for metric in ["suspension_deflection_rms", "unsprung_accel_rms"] {
                let a = value(&c, Some(axle), metric);
                let b = value(&m, None, &format!("{axle}_{metric}"));
                assert!(
                    (a - b).abs() <= 1e-9 * b.abs() && b > 0.0,
                    "seed {seed}, {axle} {metric}: control_run {a}, mdof_lookup_run {b}"
                );
            }
        }
    }
    let (t, _, _) = Lake::read_path(&out.join("controllers.parquet")).unwrap();
    let model = t.strs("model").unwrap();
    assert!(model.iter().all(|m| m == "half_car"), "{model:?}");
}
