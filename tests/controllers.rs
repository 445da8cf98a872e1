//! Controllers side by side, and the thesis' lookup table among them.

use crate::support::*;

/// `quick` with a controllers section: every law on the same roads, the
/// summary paired against the baseline, its report and recording; the
/// baseline's own improvement is 0 and a law equal to the baseline in all
/// but name computes nothing new.
#[test]
fn controllers_run_on_the_same_roads() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "c.yaml", |t| {
        t + "controllers:\n  baseline: base\n  metrics: {settle_s: 5}\n  laws:\n    - {name: base, law: passive, cs_ns_per_m: 3000}\n    - {name: same, law: passive, cs_ns_per_m: 3000}\n    - {name: table, law: lookup_table}\n    - {name: sky, law: skyhook_continuous, c_sky_ns_per_m: 4000}\n"
    });
    let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/quick");
    let (t, _, _) = Lake::read_path(&out.join("controllers.parquet")).unwrap();
    let (ctl, part, metric) = (
        t.strs("controller").unwrap(),
        t.strs("part").unwrap(),
        t.strs("metric").unwrap(),
    );
    let (imp, n) = (
        t.opt_f64s("improvement_pct").unwrap(),
        t.i64s("n_seeds").unwrap(),
    );
    let mean = t.f64s("mean").unwrap();
    let row = |c: &str, m: &str| {
        (0..t.num_rows())
            .find(|&i| ctl[i] == c && part[i] == "whole" && metric[i] == m)
            .unwrap_or_else(|| panic!("no row {c} {m}"))
    };
    for c in ["base", "same", "table", "sky"] {
        assert_eq!(n[row(c, "sprung_accel_weighted_rms")], 2, "{c}");
    }
    assert_eq!(imp[row("base", "sprung_accel_weighted_rms")], Some(0.0));
    assert_eq!(imp[row("same", "dynamic_tire_load_ratio")], Some(0.0));
    // Skyhook on this road is better for comfort than the firm passive car.
    let sky = imp[row("sky", "sprung_accel_weighted_rms")].unwrap();
    assert!(sky > 5.0, "skyhook comfort improvement {sky} %");
    // The lookup table switches its spring; the passive car never does.
    assert!(mean[row("table", "stiffness_switches")] >= 1.0);
    assert_eq!(mean[row("base", "stiffness_switches")], 0.0);
    // Parts start after the settling time: the first segment is 25 s long.
    assert!(part.iter().any(|p| p == "segment_1"));
    let md = std::fs::read_to_string(out.join("controllers.md")).unwrap();
    assert!(md.contains("| sky | skyhook_continuous | 2 |"), "{md}");
    let tables = std::fs::read_to_string(out.join("tables.md")).unwrap();
    assert!(
        tables.contains("## Controllers against the baseline")
            && tables.contains("| sky | skyhook_continuous | 2 |"),
        "tables.md carries the controllers' section"
    );
    let svg = std::fs::read_to_string(out.join("controllers/trade_off_short_504.5kg.svg")).unwrap();
    assert!(
        svg.contains("dynamic tire load ratio") && svg.contains("\nsky\n</text>"),
        "labels as text"
    );
    let rrd = out.join("rrd/controllers_504.5kg_short_s0.rrd");
    let counts = susplab::recording::rrd_row_counts(&rrd).unwrap();
    for e in [
        "sprung_accel/sky",
        "dynamic_tire_load/table",
        "ks/table",
        "road/elevation",
    ] {
        assert_eq!(counts.get(e).copied(), Some(6000), "{e}: {counts:?}");
    }
    let layout = susplab::recording::rrd_layout(&rrd).unwrap();
    assert_eq!(
        layout.recording_name.as_deref(),
        Some("controllers_504.5kg_short_s0")
    );
    assert_eq!(
        layout.views[0].series,
        [
            "sprung_accel/base",
            "sprung_accel/same",
            "sprung_accel/table",
            "sprung_accel/sky"
        ]
    );
    // `same` is `base` under another name: its runs share base's keys.
    let o = run_in(dir.path(), &["plan", "--json", exp.to_str().unwrap()]);
    let plan: Value = serde_json::from_slice(&o.stdout).unwrap();
    let key = |label: &str| {
        plan["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .find(|n| n["label"] == label)
            .map(|n| n["key"].clone())
            .unwrap()
    };
    assert_eq!(
        key("control_run/same_504.5kg_short_s1"),
        key("control_run/base_504.5kg_short_s1")
    );
}

/// With no sensor noise and the experiment's own thresholds (derived or
/// published, whichever it names), the `count_rule` road estimator in
/// closed loop is the thesis' controller: on every shipped experiment that
/// runs the controller (`evaluate` nodes), every course and mass, road
/// seed 0, the same state runs as `evaluate`'s side output and
/// bit-identical ride metrics and switch counts. Each experiment runs
/// pruned to `evaluate` and `estimation_run`, with its `estimation`
/// section replaced by the count rule behind an ideal sensor at the
/// courses' own speeds, in one data folder (shared nodes run once).
#[test]
fn count_rule_is_the_controller_on_every_shipped_experiment() {
    let dir = tempfile::tempdir().unwrap();
    let exps = repo().join("experiments");
    // The measured profile of the event courses is relative to the file.
    std::os::unix::fs::symlink(exps.join("profiles"), dir.path().join("profiles")).unwrap();
    let mut names: Vec<String> = std::fs::read_dir(&exps)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".yaml"))
        .collect();
    names.sort();
    let mut checked: Vec<(String, usize, usize)> = Vec::new();
    for file in &names {
        let text = std::fs::read_to_string(exps.join(file)).unwrap();
        let mut doc: serde_yaml_ng::Value = serde_yaml_ng::from_str(&text).unwrap();
        let m = doc.as_mapping_mut().unwrap();
        // Only experiments whose own targets reach the thesis' controller.
        if let Some(t) = m.get("targets") {
            let t: Vec<String> = serde_yaml_ng::from_value(t.clone()).unwrap();
            let reaches = [
                "evaluate",
                "controller",
                "tables",
                "report",
                "record",
                "figures",
            ];
            if !t.iter().any(|x| reaches.contains(&x.as_str())) {
                continue;
            }
        }
        let name = m.get("name").unwrap().as_str().unwrap().to_string();
        let y = |s: &str| serde_yaml_ng::from_str::<serde_yaml_ng::Value>(s).unwrap();
        m.insert(y("targets"), y("[evaluate, estimation_run]"));
        m.insert(
            y("estimation"),
            y("{loops: [closed], sensors: [{name: ideal}], estimators: [{name: thesis, kind: count_rule}], seeds: [0]}"),
        );
        let sweep = m
            .entry(y("sweep"))
            .or_insert_with(|| y("{}"))
            .as_mapping_mut()
            .unwrap();
        sweep.insert(y("seed"), y("[0]"));
        m.entry(y("outputs"))
            .or_insert_with(|| y("{}"))
            .as_mapping_mut()
            .unwrap()
            .insert(y("rrd_seeds"), y("[]"));
        let variant = dir.path().join(file);
        std::fs::write(&variant, serde_yaml_ng::to_string(&doc).unwrap()).unwrap();
        let o = run_in(dir.path(), &["-q", "run", variant.to_str().unwrap()]);
        assert!(o.status.success(), "{file}: {}", stderr(&o));
        let out = dir.path().join("data/experiments").join(&name);
        let read = |p: &Path| Lake::read_path(p).unwrap().0;
        let mut runs = 0;
        let mut values = 0;
        // A field sweep publishes each variant in its own folder.
        let mut roots = vec![out.clone()];
        for e in std::fs::read_dir(&out).unwrap() {
            let p = e.unwrap().path();
            if p.join("states").is_dir() {
                roots.push(p);
            }
        }
        let states: Vec<(PathBuf, PathBuf)> = roots
            .iter()
            .filter(|r| r.join("states").is_dir())
            .flat_map(|r| {
                std::fs::read_dir(r.join("states"))
                    .unwrap()
                    .map(move |e| (r.clone(), e.unwrap().path()))
            })
            .collect();
        for (out, path) in states {
            let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
            // evaluate's own runs are <mass>kg_<course>_s0; other stages'
            // variants (another table's designs and thresholds, e.g. the
            // pneumatic mass-scheduled table's) are prefixed and have no
            // estimation twin.
            if !stem.starts_with(|c: char| c.is_ascii_digit()) {
                continue;
            }
            let a = read(&path);
            let b = read(
                &out.join("estimation_states")
                    .join(format!("thesis_ideal_closed_own_{stem}.parquet")),
            );
            assert_eq!(
                a.i64s("state").unwrap(),
                b.i64s("state").unwrap(),
                "{file}: {stem}"
            );
            assert_eq!(
                a.f64s("t_start_s").unwrap(),
                b.f64s("t_start_s").unwrap(),
                "{file}: {stem}"
            );
            let ev = read(&out.join("evaluate").join(format!("{stem}.parquet")));
            let run = read(
                &out.join("estimation_run")
                    .join(format!("thesis_ideal_closed_own_{stem}.parquet")),
            );
            let (ep, es, em, evv) = (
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
                let Some(j) = (0..run.num_rows()).find(|&j| rp[j] == ep[i] && rm[j] == em[i])
                else {
                    continue;
                };
                assert_eq!(
                    rv[j].map(f64::to_bits),
                    Some(evv[i].to_bits()),
                    "{file}: {stem}: {} {}",
                    ep[i],
                    em[i]
                );
                values += 1;
            }
            runs += 1;
        }
        assert!(runs > 0, "{file}: no evaluate run");
        checked.push((file.clone(), runs, values));
    }
    eprintln!("count rule against the controller: {checked:?}");
    let files: Vec<&str> = checked.iter().map(|c| c.0.as_str()).collect();
    for f in [
        "thesis.yaml",
        "thesis_lag.yaml",
        "thesis_hysteresis.yaml",
        "thesis_published.yaml",
    ] {
        assert!(files.contains(&f), "{f} was not checked: {files:?}");
    }
}

/// Per (course, mass, part, metric) of the semi-active car's controller
/// metrics in the `evaluate` runs of `out`: the per-seed values.
fn thesis_controller_values(
    out: &Path,
) -> std::collections::BTreeMap<(String, u64, String, String), Vec<f64>> {
    let mut by: std::collections::BTreeMap<(String, u64, String, String), Vec<f64>> =
        Default::default();
    for f in std::fs::read_dir(out.join("evaluate")).unwrap().flatten() {
        let (t, _, _) = Lake::read_path(&f.path()).unwrap();
        let (c, m, p, su, me, v) = (
            t.strs("course").unwrap(),
            t.f64s("mass_kg").unwrap(),
            t.strs("part").unwrap(),
            t.strs("suspension").unwrap(),
            t.strs("metric").unwrap(),
            t.f64s("value").unwrap(),
        );
        for i in 0..t.num_rows() {
            if su[i] == "semi_active"
                && ["switches", "time_to_class_state_s", "class_state"].contains(&me[i].as_str())
            {
                by.entry((c[i].clone(), m[i].to_bits(), p[i].clone(), me[i].clone()))
                    .or_default()
                    .push(v[i]);
            }
        }
    }
    by
}

/// The thesis pipeline's lookup table is published once, in
/// `controllers.parquet` (no `controller.parquet`): entry `semi_active`,
/// law `lookup_table`, no baseline. Its statistics are recomputed here from
/// the `evaluate` per-seed rows: mean `Σx/n`; 95 % interval
/// `± t_{0.975,1} s/√2` with `t = 12.706204736174707` (two seeds, sample
/// `s`); `min` over the seeds with a value; `max` NaN when a seed never
/// reached the state. Tolerance 1e-12 relative.
#[test]
fn thesis_lookup_table_is_published_in_controllers_parquet() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "q.yaml", |t| t);
    let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/quick");
    assert!(!out.join("controller.parquet").exists());
    let mut names = vec![];
    let mut stack = vec![dir.path().join("data")];
    while let Some(d) = stack.pop() {
        for f in std::fs::read_dir(&d).unwrap().flatten() {
            if f.path().is_dir() {
                stack.push(f.path());
            }
            names.push(f.file_name().to_string_lossy().into_owned());
        }
    }
    assert!(
        !names
            .iter()
            .any(|n| n == "controller.parquet" || n == "controller")
    );
    let (t, _, _) = Lake::read_path(&out.join("controllers.parquet")).unwrap();
    let (ctl, law, course, mass, part, metric) = (
        t.strs("controller").unwrap(),
        t.strs("law").unwrap(),
        t.strs("course").unwrap(),
        t.f64s("mass_kg").unwrap(),
        t.strs("part").unwrap(),
        t.strs("metric").unwrap(),
    );
    let (mean, lo, hi, mn, mx, n) = (
        t.f64s("mean").unwrap(),
        t.opt_f64s("ci95_low").unwrap(),
        t.opt_f64s("ci95_high").unwrap(),
        t.f64s("min").unwrap(),
        t.f64s("max").unwrap(),
        t.i64s("n_seeds").unwrap(),
    );
    let (base, imp, model, unit) = (
        t.opt_f64s("baseline").unwrap(),
        t.opt_f64s("improvement_pct").unwrap(),
        t.strs("model").unwrap(),
        t.strs("unit").unwrap(),
    );
    let want = thesis_controller_values(&out);
    assert_eq!(t.num_rows(), want.len(), "one row per group, nothing else");
    let close =
        |a: f64, b: f64| (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-12 * (1.0 + b.abs());
    let mut nan_max = 0;
    for i in 0..t.num_rows() {
        assert_eq!(
            (ctl[i].as_str(), law[i].as_str()),
            ("semi_active", "lookup_table")
        );
        assert_eq!(model[i], "quarter_car");
        assert_eq!((base[i], imp[i]), (None, None), "no baseline");
        let key = (
            course[i].clone(),
            mass[i].to_bits(),
            part[i].clone(),
            metric[i].clone(),
        );
        let xs = &want[&key];
        assert_eq!(xs.len(), 2);
        assert_eq!(n[i], 2);
        let m = xs.iter().sum::<f64>() / 2.0;
        assert!(close(mean[i], m), "{key:?}: mean {} vs {m}", mean[i]);
        // Two seeds: no interval (fewer than three).
        assert_eq!((lo[i], hi[i]), (None, None), "{key:?}");
        let finite: Vec<f64> = xs.iter().copied().filter(|x| !x.is_nan()).collect();
        let want_min = finite.iter().copied().fold(f64::NAN, f64::min);
        let want_max = if finite.len() < xs.len() {
            f64::NAN
        } else {
            finite.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        };
        assert!(
            close(mn[i], want_min),
            "{key:?}: min {} vs {want_min}",
            mn[i]
        );
        assert!(
            close(mx[i], want_max),
            "{key:?}: max {} vs {want_max}",
            mx[i]
        );
        nan_max += mx[i].is_nan() as usize;
        let u = match metric[i].as_str() {
            "switches" => "count",
            "time_to_class_state_s" => "s",
            _ => "state 1..4",
        };
        assert_eq!(unit[i], u);
    }
    eprintln!(
        "thesis lookup-table rows: {}, max NaN: {nan_max}",
        t.num_rows()
    );
    let md = std::fs::read_to_string(out.join("tables.md")).unwrap();
    assert!(md.contains("## Controller behaviour"), "{md}");
    assert!(!md.contains("## Controllers against the baseline"), "{md}");
    assert!(
        !out.join("controllers.md").exists(),
        "no laws, no controllers.md"
    );
}

/// An experiment with the thesis pipeline and a `controllers:` section has
/// one `controllers.parquet` with both row sets; the `lookup_table` law
/// carries the thesis rows' metrics, and with the default (ideal) hardware
/// it switches exactly as the thesis' semi-active car on the same roads.
/// An entry may not take the thesis' entry name.
#[test]
fn thesis_and_laws_share_one_controllers_table() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "c.yaml", |t| {
        t + "controllers:\n  laws:\n    - {name: base, law: passive, cs_ns_per_m: 3000}\n    - {name: table, law: lookup_table}\n"
    });
    let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/quick");
    assert!(!out.join("controller.parquet").exists());
    let (t, _, _) = Lake::read_path(&out.join("controllers.parquet")).unwrap();
    let (ctl, law, part, metric, mean) = (
        t.strs("controller").unwrap(),
        t.strs("law").unwrap(),
        t.strs("part").unwrap(),
        t.strs("metric").unwrap(),
        t.f64s("mean").unwrap(),
    );
    let mut entries: Vec<(&str, &str)> = (0..t.num_rows())
        .map(|i| (ctl[i].as_str(), law[i].as_str()))
        .collect();
    entries.dedup();
    assert_eq!(
        entries,
        [
            ("base", "passive"),
            ("table", "lookup_table"),
            ("semi_active", "lookup_table")
        ]
    );
    let metrics_of = |c: &str| {
        let mut m: Vec<(&str, &str)> = (0..t.num_rows())
            .filter(|&i| ctl[i] == c)
            .map(|i| (part[i].as_str(), metric[i].as_str()))
            .filter(|(_, m)| ["switches", "time_to_class_state_s", "class_state"].contains(m))
            .collect();
        m.sort();
        m
    };
    assert_eq!(metrics_of("table"), metrics_of("semi_active"));
    assert!(metrics_of("base").is_empty(), "a passive law has no states");
    for (p, m) in metrics_of("semi_active") {
        let at = |c: &str| {
            (0..t.num_rows())
                .find(|&i| ctl[i] == c && part[i] == p && metric[i] == m)
                .map(|i| mean[i])
                .unwrap()
        };
        let (a, b) = (at("table"), at("semi_active"));
        assert!(
            a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
            "{p} {m}: {a} vs {b}"
        );
    }
    let md = std::fs::read_to_string(out.join("controllers.md")).unwrap();
    assert!(!md.contains("semi_active"), "{md}");
    let tables = std::fs::read_to_string(out.join("tables.md")).unwrap();
    assert!(
        tables.contains("## Controller behaviour")
            && tables.contains("## Controllers against the baseline")
    );

    let bad = write_quick_variant(dir.path(), "bad.yaml", |t| {
        t + "controllers:\n  laws:\n    - {name: base, law: passive, cs_ns_per_m: 3000}\n    - {name: semi_active, law: lookup_table}\n"
    });
    let o = run_in(dir.path(), &["plan", bad.to_str().unwrap()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("bad.yaml:") && e.contains("controllers.laws[1].name"),
        "{e}"
    );
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
}

/// `compare` on two variants of a sweep of an experiment with a
/// `controllers:` section: the paired table, each law against the
/// baseline entry named in the run (read from its manifest), and each
/// side's mean improvement equal to the `improvement_pct` of that
/// variant's `controllers.parquet` (the same per-seed formula, printed to
/// 0.1 %).
#[test]
fn compare_pairs_two_variants_of_a_controllers_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "cs.yaml", |t| {
        t.replace("name: quick", "name: csweep")
            .replace("seed: [0, 1]", "seed: [0, 1, 2]\n  names: [soft, stiff]\n  fields:\n    vehicle.tire_stiffness_n_per_m: [150000, 190000]")
            + "targets: [controllers]\ncontrollers:\n  baseline: base\n  metrics: {settle_s: 5}\n  laws:\n    - {name: base, law: passive, cs_ns_per_m: 3000}\n    - {name: sky, law: skyhook_on_off}\n"
    });
    let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let cmp = run_in(
        dir.path(),
        &[
            "compare",
            "csweep/soft",
            "csweep/stiff",
            "--metric",
            "sprung_accel_rms",
        ],
    );
    let text = String::from_utf8_lossy(&cmp.stdout).into_owned();
    assert!(cmp.status.success(), "{}", stderr(&cmp));
    assert!(text.contains("entry `base`"), "{text}");
    let row = text
        .lines()
        .find(|l| l.starts_with("| sky | 504.5 | short | sprung_accel_rms |"))
        .unwrap_or_else(|| panic!("no skyhook row: {text}"));
    assert!(row.ends_with("| paired |"), "{row}");
    assert!(
        !text.contains("| base |"),
        "the baseline is not compared with itself: {text}"
    );
    let cells: Vec<&str> = row.split('|').map(str::trim).collect();
    for (variant, cell) in [("soft", cells[5]), ("stiff", cells[6])] {
        let shown: f64 = cell.split_whitespace().next().unwrap().parse().unwrap();
        let (t, _, _) = Lake::read_path(
            &dir.path()
                .join("data/experiments/csweep")
                .join(variant)
                .join("controllers.parquet"),
        )
        .unwrap();
        let (c, p, m, imp) = (
            t.strs("controller").unwrap(),
            t.strs("part").unwrap(),
            t.strs("metric").unwrap(),
            t.opt_f64s("improvement_pct").unwrap(),
        );
        let i = (0..t.num_rows())
            .find(|&i| c[i] == "sky" && p[i] == "whole" && m[i] == "sprung_accel_rms")
            .unwrap();
        let want = imp[i].unwrap();
        assert!(
            (shown - want).abs() <= 0.051,
            "{variant}: {shown} against {want}"
        );
    }
}

/// `controllers.corner` with linear elements runs the thesis' corner
/// value for value: a damper map of two lines equal to the laws' `c_min`
/// and `c_max` (1500 and 4500 N·s/m), with stops far out of reach and the
/// bilateral tyre, gives every run table of the corner-free variant, bit
/// for bit (decoded values), for a passive, an on-off, a continuous and
/// the clipped-LQR law; stops within reach and the unilateral tyre give
/// other values.
#[test]
fn a_damper_map_of_the_laws_own_lines_changes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let lines = "{damper: {settings: [{form: linear, c_ns_per_m: 1500}, {form: linear, c_ns_per_m: 4500}]}, stops: {travel_m: [-0.5, 0.5], bump: {form: polynomial, k1_n_per_m: 1.0e5}, rebound: {form: polynomial, k1_n_per_m: 1.0e5}}}";
    let near = "{stops: {travel_m: [-0.01, 0.01], bump: {form: polynomial, k1_n_per_m: 1.0e5}, rebound: {form: polynomial, k1_n_per_m: 1.0e5}}, tyre: unilateral}";
    let exp = write_quick_variant(dir.path(), "corner.yaml", |t| {
        t.replace("name: quick", "name: corner")
            .replace(
                "seed: [0, 1]",
                &format!("seed: [0, 1]\n  names: [none, lines, near]\n  fields:\n    controllers.corner: [null, {lines}, {near}]"),
            )
            + "targets: [controllers]\ncontrollers:\n  baseline: base\n  damper_ns_per_m: [1500, 4500]\n  metrics: {settle_s: 2}\n  laws:\n    - {name: base, law: passive, cs_ns_per_m: 3000}\n    - {name: sky, law: skyhook_on_off}\n    - {name: skyc, law: skyhook_continuous, c_sky_ns_per_m: 4000}\n    - {name: lqr, law: clipped_lqr, lqr: {q_accel: 1, q_tire: 1.0e5, q_stroke: 0, r: 1.0e-6}}\n"
    });
    let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    // Each run's (part, metric, value bits) rows, those a corner adds
    // (`control_run::CORNER_METRICS`) aside.
    let rows = |v: &str| {
        let folder = dir
            .path()
            .join("data/experiments/corner")
            .join(v)
            .join("control_run");
        files_below(&folder, "parquet")
            .into_iter()
            .map(|f| {
                let (t, _, _) = Lake::read_path(&f).unwrap();
                let (p, m, x) = (
                    t.strs("part").unwrap(),
                    t.strs("metric").unwrap(),
                    t.f64s("value").unwrap(),
                );
                let kept: Vec<(String, String, u64)> = (0..t.num_rows())
                    .filter(|&i| {
                        !["time_airborne_s", "stop_contact_s", "stop_force_peak_n"]
                            .contains(&m[i].as_str())
                    })
                    .map(|i| (p[i].clone(), m[i].clone(), x[i].to_bits()))
                    .collect();
                (f.file_name().unwrap().to_string_lossy().into_owned(), kept)
            })
            .collect::<std::collections::BTreeMap<_, _>>()
    };
    let (none, lines, near) = (rows("none"), rows("lines"), rows("near"));
    assert_eq!(none.len(), 4 * 2, "{:?}", none.keys());
    assert!(none == lines, "a map of the laws' own lines moved a value");
    for (name, r) in &none {
        assert_ne!(
            near.get(name),
            Some(r),
            "{name}: the stops within reach changed nothing"
        );
    }
}
