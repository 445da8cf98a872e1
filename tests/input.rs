//! Bad input: every section of an experiment file refused at load with file, line and column, before anything runs.

use crate::support::*;

/// Inputs that cannot run are refused at load time (exit 2, one line with
/// file:line:column, the field, the value and the limit), before any node.
#[test]
fn impossible_inputs_are_refused_before_anything_runs() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &str, &[&str]); 5] = [
        (
            "long.yaml",
            "name: x\ncourses:\n  c:\n    - {s0: 1.0e-5, speed_kmh: 50, duration_s: 1.0e9}\nsweep:\n  course: [c]\n",
            &["long.yaml:3:3", "courses.c", "16777216 samples"],
        ),
        (
            "count.yaml",
            "name: x\ncontroller:\n  window: 100\n  count_rule: 335\n",
            &["count.yaml:4:3", "controller.count_rule", "335", "[1, 100]"],
        ),
        (
            "hyst.yaml",
            "name: x\ncontroller:\n  hysteresis: 1.0\n",
            &["hyst.yaml:3:3", "controller.hysteresis", "[0, 1)"],
        ),
        (
            "seeds.yaml",
            "name: x\nsweep:\n  seed: {count: 100000000}\n",
            &["seeds.yaml:3:3", "sweep.seed", "limit"],
        ),
        (
            "twice.yaml",
            "name: x\nobjectives:\n  speed_kmh: 100\nthresholds:\n  speed_kmh: -5\n",
            &["twice.yaml:5:3", "thresholds.speed_kmh", "-5"],
        ),
    ];
    for (name, text, expect) in cases {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        let o = run_in(dir.path(), &["plan", "--verbose", p.to_str().unwrap()]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{name}: one line: {e}");
        for x in expect {
            assert!(e.contains(x), "{name}: expected {x:?} in {e}");
        }
        let o = run_in(dir.path(), &["-q", "run", p.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{name}");
        assert!(
            !dir.path().join("data/lake").exists(),
            "{name}: nothing ran"
        );
    }
}

/// Every bad controller entry is refused before anything runs, in one line
/// naming the file, line and column, the field and the allowed values.
#[test]
fn controller_laws_refuse_bad_parameters() {
    let dir = tempfile::tempdir().unwrap();
    let head = "name: x\ncontrollers:\n  laws:\n    - {name: p, law: passive, cs_ns_per_m: 3000}\n";
    let cases: [(&str, &str, &[&str]); 9] = [
        (
            "law.yaml",
            "    - {name: b, law: skyhok}\n",
            &["law.yaml:5:", "skyhook_on_off"],
        ),
        (
            "gain.yaml",
            "    - {name: b, law: skyhook_continuous, c_sky_ns_per_m: 0}\n",
            &[
                "gain.yaml:5:",
                "controllers.laws[1].c_sky_ns_per_m",
                "c_sky",
            ],
        ),
        (
            "range.yaml",
            "    - {name: b, law: add, damper_ns_per_m: [3000, 300]}\n",
            &[
                "range.yaml:5:",
                "controllers.laws[1].damper_ns_per_m",
                "greater than c_min",
            ],
        ),
        (
            "cross.yaml",
            "    - {name: b, law: sh_add, crossover_hz: -1}\n",
            &[
                "cross.yaml:5:",
                "controllers.laws[1].crossover_hz",
                "crossover",
            ],
        ),
        (
            "r.yaml",
            "    - {name: b, law: clipped_lqr, lqr: {q_accel: 1, q_tire: 1, r: 0}}\n",
            &["r.yaml:5:", "controllers.laws[1].lqr", "lqr.r"],
        ),
        (
            "q.yaml",
            "    - {name: b, law: clipped_lqr, lqr: {q: [[1, 0, 0], [0, -1, 0], [0, 0, 1]], r: 1.0e-6}}\n",
            &[
                "q.yaml:5:",
                "controllers.laws[1].lqr",
                "positive semi-definite",
            ],
        ),
        (
            "missing.yaml",
            "    - {name: b, law: hybrid, gain_ns_per_m: 2500}\n",
            &[
                "missing.yaml:5:",
                "controllers.laws[1].alpha",
                "needs alpha",
            ],
        ),
        (
            "stray.yaml",
            "    - {name: b, law: add, c_sky_ns_per_m: 2500}\n",
            &["stray.yaml:5:", "takes no c_sky_ns_per_m"],
        ),
        (
            "twice.yaml",
            "    - {name: p, law: add}\n",
            &["twice.yaml:5:", "controllers.laws[1].name", "listed twice"],
        ),
    ];
    for (name, entry, expect) in cases {
        let p = dir.path().join(name);
        std::fs::write(&p, format!("{head}{entry}")).unwrap();
        let o = run_in(dir.path(), &["plan", "--verbose", p.to_str().unwrap()]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{name}: one line: {e}");
        for x in expect {
            assert!(e.contains(x), "{name}: expected {x:?} in {e}");
        }
    }
    assert!(!dir.path().join("data/lake").exists(), "nothing ran");
}

/// The refusals above, every file of `tests/mistakes/` that is an error,
/// and an error in the last item of a 50,000-item list each take under a
/// second, in a process limited to 4 GiB of address space (a sweep of 10⁸
/// seeds once took more than 20 s to plan; `estimation.seeds: {count:
/// 1e12}` allocated 8 TB; the `line:column` index was quadratic). Timed,
/// so not in the default suite: `make check-timing` (run by `.ci/run`).
#[test]
#[ignore = "timed; run with `make check-timing`"]
fn impossible_inputs_are_refused_in_under_a_second() {
    let dir = tempfile::tempdir().unwrap();
    let mut files = vec![];
    for (i, text) in [
        "name: x\nsweep:\n  seed: {count: 100000000}\n".to_string(),
        "name: x\ncourses:\n  c:\n    - {s0: 1.0e-5, speed_kmh: 50, duration_s: 1.0e9}\nsweep:\n  course: [c]\n".to_string(),
        "name: x\ncontroller:\n  window: 100\n  count_rule: 335\n".to_string(),
        "name: x\ncontroller:\n  hysteresis: 1.0\n".to_string(),
        format!(
            "name: x\ncourses:\n  c:\n{}    - {{s0: -1, speed_kmh: 50, duration_s: 1}}\nsweep:\n  course: [c]\n",
            "    - {s0: 1.0e-5, speed_kmh: 50, duration_s: 1}\n".repeat(50_000)
        ),
    ]
    .iter()
    .enumerate()
    {
        let p = dir.path().join(format!("x{i}.yaml"));
        std::fs::write(&p, text).unwrap();
        files.push(p);
    }
    for f in files_below(&repo().join("tests/mistakes"), "yaml") {
        if std::fs::read_to_string(&f)
            .unwrap()
            .contains("# kind: error")
        {
            files.push(f);
        }
    }
    for f in &files {
        let t0 = std::time::Instant::now();
        let o = std::process::Command::new("sh")
            .current_dir(dir.path())
            .args(["-c", "ulimit -v 4194304 && exec \"$0\" \"$@\""])
            .arg(env!("CARGO_BIN_EXE_susplab"))
            .args(["--data", "data", "plan", "--verbose", f.to_str().unwrap()])
            .output()
            .unwrap();
        let secs = t0.elapsed().as_secs_f64();
        assert_eq!(o.status.code(), Some(2), "{}: {}", f.display(), stderr(&o));
        assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
        assert!(secs < 1.0, "{secs:.3} s for {}", f.display());
    }
}

/// Bad experiment files: one clear error each, with file, line and column
/// where they exist, exit code 2, and the lake untouched.
#[test]
fn bad_experiment_files_are_reported_and_change_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let good = write_quick_variant(dir.path(), "good.yaml", |t| t);
    assert!(
        run_in(dir.path(), &["run", good.to_str().unwrap()])
            .status
            .success()
    );
    let snapshot = lake_files(&dir.path().join("data"));
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        (
            "syntax.yaml",
            "name: x\nga: [1, 2\n".into(),
            vec!["syntax.yaml:"],
        ),
        (
            "unknown.yaml",
            "name: x\nvehicle:\n  unsprung_mas_kg: 40\n".into(),
            vec!["unknown.yaml:3:", "did you mean `unsprung_mass_kg`"],
        ),
        (
            "type.yaml",
            "name: x\ngrid:\n  n: many\n".into(),
            vec!["type.yaml:3:"],
        ),
        (
            "negative.yaml",
            "name: x\nsweep:\n  mass_kg: [-5]\n".into(),
            vec!["negative.yaml:3:", "sweep.mass_kg[0]", "-5 kg", "must be"],
        ),
        (
            "empty.yaml",
            "name: x\nsweep:\n  seed: []\n".into(),
            vec!["empty.yaml", "sweep.seed", "empty"],
        ),
    ];
    for (name, text, expect) in cases {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        let o = run_in(dir.path(), &["run", p.to_str().unwrap()]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {e}");
        for x in expect {
            assert!(e.contains(x), "{name}: expected {x:?} in {e}");
        }
    }
    let o = run_in(dir.path(), &["run", "missing.yaml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("missing.yaml") && stderr(&o).contains("cannot read"));
    assert_eq!(lake_files(&dir.path().join("data")), snapshot);
}

/// Every file of `tests/mistakes/` is a mistake a newcomer makes, with the
/// one-line message it must get (`# expect:`) and whether it is an error
/// (exit 2 before any stage runs, with `file:line:col`) or a plausibility
/// warning (printed; an error under `--strict`).
#[test]
fn newcomer_mistakes_get_their_one_line_message() {
    let corpus = repo().join("tests/mistakes");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&corpus)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    files.sort();
    assert!(files.len() >= 15, "{}", files.len());
    let dir = tempfile::tempdir().unwrap();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let header = |k: &str| {
            text.lines()
                .find_map(|l| l.strip_prefix(&format!("# {k}: ")))
                .unwrap_or_else(|| panic!("{}: no `# {k}:` line", f.display()))
                .to_string()
        };
        let (kind, expect) = (header("kind"), header("expect"));
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        let file = f.to_str().unwrap();
        let o = run_in(dir.path(), &["plan", file]);
        let err = stderr(&o);
        match kind.as_str() {
            "error" => {
                assert_eq!(o.status.code(), Some(2), "{name}: {err}");
                let lines: Vec<&str> = err.lines().filter(|l| !l.starts_with("warning")).collect();
                assert_eq!(lines.len(), 1, "{name}: one line: {err}");
                assert!(
                    lines[0].contains(&expect),
                    "{name}: want {expect:?} in {err}"
                );
                let at = lines[0].split(&format!("{name}:")).nth(1).unwrap_or("");
                let loc: Vec<&str> = at.splitn(3, ':').collect();
                assert!(
                    loc.len() == 3
                        && loc[0].parse::<usize>().is_ok()
                        && loc[1].parse::<usize>().is_ok(),
                    "{name}: no file:line:col in {err}"
                );
            }
            "warning" => {
                assert!(o.status.success(), "{name}: {err}");
                assert!(
                    err.lines()
                        .any(|l| l.starts_with("warning:") && l.contains(&expect)),
                    "{name}: want warning {expect:?} in {err}"
                );
                let strict = run_in(dir.path(), &["--strict", "plan", file]);
                assert_eq!(strict.status.code(), Some(2), "{name} --strict");
            }
            k => panic!("{name}: kind {k}"),
        }
    }
    // None reached a stage.
    assert!(lake_files(&dir.path().join("data")).is_empty());
}

/// The shipped half- and full-car experiments load and validate (`plan`
/// exits 0 and lists their search nodes, and no thesis stage).
#[test]
fn vehicle_model_experiments_validate() {
    let dir = tempfile::tempdir().unwrap();
    for (file, model, searches) in [
        ("half_car.yaml", "half_car", 2),
        ("full_car.yaml", "full_car", 2),
        ("half_car_compare.yaml", "half_car", 20),
        ("full_car_compare.yaml", "full_car", 20),
    ] {
        let p = repo().join("experiments").join(file);
        let o = run_in(dir.path(), &["plan", p.to_str().unwrap(), "--json"]);
        assert!(o.status.success(), "{file}: {}", stderr(&o));
        let plan = String::from_utf8_lossy(&o.stdout);
        assert_eq!(
            plan.matches(&format!("mdof_search/{model}_")).count(),
            searches,
            "{file}"
        );
        assert!(plan.contains(&format!("mdof_quality/{model}")), "{file}");
        assert!(
            !plan.contains("\"evaluate/"),
            "{file}: thesis stages pruned"
        );
    }
    assert!(!dir.path().join("data/lake").exists(), "nothing ran");
}

/// Each bad vehicle_model value is one line naming file:line:column, the
/// field and the fix, exit 2, before anything runs.
#[test]
fn vehicle_model_refuses_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let head = "name: x\ntargets: [mdof_quality]\nvehicle_model:\n  kind: full_car\n";
    let cases: [(&str, &str, &[&str]); 5] = [
        (
            "inertia.yaml",
            "  pitch_inertia_kg_m2: 0\n",
            &[
                "inertia.yaml:5:3",
                "vehicle_model.pitch_inertia_kg_m2",
                "pitch inertia",
            ],
        ),
        (
            "negative.yaml",
            "  pitch_inertia_kg_m2: -10\n",
            &["negative.yaml:5:3", "vehicle_model.pitch_inertia_kg_m2"],
        ),
        (
            "axles.yaml",
            "  front_axle_m: 1.2\n  rear_axle_m: 1.4\n  wheelbase_m: 2.8\n",
            &[
                "axles.yaml:7:3",
                "vehicle_model.wheelbase_m",
                "1.2 + 1.4 = 2.6 m",
            ],
        ),
        (
            "gamma.yaml",
            "  coherence: {model: constant, gamma: 1.5}\n",
            &["gamma.yaml:5:", "vehicle_model.coherence.gamma", "[0, 1]"],
        ),
        (
            "kind.yaml",
            "  seat_x_m: 0.3\n  kindd: half_car\n",
            &["kind.yaml:6:", "kindd"],
        ),
    ];
    assert_each_refused(
        dir.path(),
        cases.map(|(name, body, expect)| (name, format!("{head}{body}"), expect)),
    );
    assert!(!dir.path().join("data/lake").exists(), "nothing ran");
}

/// The shipped pneumatic experiments validate and expand.
#[test]
fn pneumatic_experiments_validate() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["pneumatic.yaml", "heavy_vehicle.yaml"] {
        let p = repo().join("experiments").join(name);
        if name == "heavy_vehicle.yaml" && !p.exists() {
            continue;
        }
        let o = run_in(dir.path(), &["plan", p.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(0), "{name}: {}", stderr(&o));
        let plan = String::from_utf8_lossy(&o.stdout).into_owned();
        assert!(plan.contains("pneumatic_schedule"), "{name}");
    }
}

/// Each bad value of the section is refused before anything runs, in one
/// line naming the file, line and column and the field: a volume <= 0, `n`
/// outside [1, 1.4], a supply below the ambient, a volume factor <= 0, and
/// a design the spring cannot reach (the passive one, known at load).
#[test]
fn pneumatic_bad_inputs_are_located() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &str, &[&str]); 5] = [
        (
            "vol.yaml",
            "  v1_dead_m3: 0\n",
            &[":2", "pneumatic.v1_dead_m3", "m^3"],
        ),
        ("n.yaml", "  n: 1.5\n", &["pneumatic.n", "[1, 1.4]"]),
        (
            "supply.yaml",
            "  p_supply_pa: 90000\n",
            &["pneumatic.p_supply_pa", "above the ambient"],
        ),
        (
            "factor.yaml",
            "  volume_factors: [1.25, -1]\n",
            &["pneumatic.volume_factors[1]", "> 0"],
        ),
        (
            "reach.yaml",
            "  p_supply_pa: 800000\n",
            &[
                "field `pneumatic`",
                "out of the spring's reach",
                "reaches ks in",
            ],
        ),
    ];
    for (name, body, expect) in cases {
        let p = pneumatic_variant(dir.path(), name, body);
        let text = std::fs::read_to_string(&p).unwrap();
        let line = text.lines().count();
        let o = run_in(dir.path(), &["plan", p.to_str().unwrap()]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{name}: one line: {e}");
        // The section is the file's last two lines: the error points into it.
        let at_value = format!("{name}:{line}:");
        let at_section = format!("{name}:{}:1", line - 1);
        assert!(
            e.contains(&at_value) || e.contains(&at_section),
            "{name}: expected {at_value} or {at_section} in {e}"
        );
        for x in expect.iter().filter(|x| !x.starts_with(':')) {
            assert!(e.contains(x), "{name}: expected {x:?} in {e}");
        }
        let o = run_in(dir.path(), &["-q", "run", p.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{name}");
        assert!(
            !dir.path().join("data/lake").exists(),
            "{name}: nothing ran"
        );
    }
}

/// Bad `pneumatic.ga` values are refused at load in one located line.
#[test]
fn pneumatic_ga_bad_inputs_are_located() {
    let dir = tempfile::tempdir().unwrap();
    for (name, body, field) in [
        (
            "gavol.yaml",
            "  ga:\n    volume_factor: 0\n",
            "pneumatic.ga.volume_factor",
        ),
        (
            "ganom.yaml",
            "  ga:\n    nominal_mass_kg: 700\n",
            "pneumatic.ga.nominal_mass_kg",
        ),
    ] {
        let p = pneumatic_variant(dir.path(), name, body);
        let line = std::fs::read_to_string(&p).unwrap().lines().count();
        let o = run_in(dir.path(), &["plan", p.to_str().unwrap()]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{name}: {e}");
        assert!(e.contains(&format!("{name}:{line}:")), "{name}: {e}");
        assert!(e.contains(field), "{name}: {e}");
    }
}

/// The shipped events experiment loads and plans: every law on every event
/// course, its measured profile read relative to the experiment file.
#[test]
fn events_experiment_validates() {
    let dir = tempfile::tempdir().unwrap();
    let exp = repo().join("experiments/events.yaml");
    let o = run_in(dir.path(), &["plan", "--json", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let plan: Value = serde_json::from_slice(&o.stdout).unwrap();
    let labels: Vec<&str> = plan["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|n| n["label"].as_str())
        .collect();
    for c in [
        "speed_bump",
        "pothole",
        "kerb_step",
        "chirp",
        "measured",
        "mixed",
    ] {
        for law in ["passive", "lookup_table", "clipped_lqr", "wide_sh_add"] {
            let l = format!("control_run/{law}_504.5kg_{c}_s0");
            assert!(labels.contains(&l.as_str()), "no {l}");
        }
        let rec = format!("control_record/504.5kg_{c}_s0");
        assert!(labels.contains(&rec.as_str()), "no {rec}");
    }
    assert!(labels.contains(&"events_report"));
}

/// Bad event segments and bad profile files are refused before anything
/// runs, in one line naming file:line:col, the field and the fix; a bad
/// profile file's message carries the file's own line number.
#[test]
fn bad_events_are_refused_in_one_line() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("bad.csv"),
        "distance_m,elevation_m\n0,0\n1,0.01\n0.5,0\n2,0\n",
    )
    .unwrap();
    let seg = |s: &str| format!("name: x\ncourses:\n  c:\n    - {s}\nsweep:\n  course: [c]\n");
    let cases: [(&str, String, &[&str]); 6] = [
        (
            "neg.yaml",
            seg("{event: bump, height_m: 0.08, length_m: -3, speed_kmh: 30, duration_s: 6}"),
            &["neg.yaml:4:37", "courses.c[0].length_m", "-3", "> 0"],
        ),
        (
            "kind.yaml",
            seg("{event: bumpp, height_m: 0.08, speed_kmh: 30}"),
            &[
                "kind.yaml:4:",
                "bumpp",
                "`bump`",
                "`pothole`",
                "`chirp`",
                "`measured`",
            ],
        ),
        (
            "chirp.yaml",
            seg(
                "{event: chirp, amplitude_m: 0.01, f_start_hz: 5, f_end_hz: 2, sweep_s: 10, speed_kmh: 30, duration_s: 12}",
            ),
            &[
                "chirp.yaml:4:",
                "courses.c[0].f_end_hz",
                "must exceed f_start_hz",
            ],
        ),
        (
            "csv.yaml",
            seg("{event: measured, file: bad.csv, speed_kmh: 30, duration_s: 6}"),
            &[
                "csv.yaml:4:25",
                "courses.c[0].file",
                "bad.csv: line 4",
                "increase strictly",
            ],
        ),
        (
            "short.yaml",
            seg("{event: bump, height_m: 0.08, length_m: 3.7, speed_kmh: 30, duration_s: 0.5}"),
            &["short.yaml:4:", "courses.c[0].duration_s", "0.9440 s"],
        ),
        (
            "stray.yaml",
            seg("{s0: 1.0e-5, depth_m: 0.1, speed_kmh: 30, duration_s: 6}"),
            &["stray.yaml:4:", "courses.c[0].depth_m", "add `event:`"],
        ),
    ];
    for (name, text, expect) in cases {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        let o = run_in(dir.path(), &["-q", "run", p.to_str().unwrap()]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{name}: one line: {e}");
        for x in expect {
            assert!(e.contains(x), "{name}: expected {x:?} in {e}");
        }
        assert!(
            !dir.path().join("data/lake").exists(),
            "{name}: nothing ran"
        );
    }
}

/// A data file outside the experiment's folder is refused at load with
/// `file:line:column`, before anything is read: an absolute path
/// (`/etc/passwd`), a `..` escape, a device (`/dev/zero`) and a symbolic
/// link out of the folder; `SUSPLAB_DATA_FILES` allows a folder the user
/// names, and a file inside the experiment's folder loads.
#[test]
fn data_files_stay_inside_the_experiments_folder() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("exp");
    let outside = root.path().join("elsewhere");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::create_dir_all(&outside).unwrap();
    let csv = "distance_m,elevation_m\n0,0\n1,0.001\n2,0\n3,0.001\n4,0\n";
    std::fs::write(outside.join("road.csv"), csv).unwrap();
    std::fs::write(dir.join("road.csv"), csv).unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(outside.join("road.csv"), dir.join("link.csv")).unwrap();
    let seg = |f: &str| {
        format!(
            "name: x\ncourses:\n  c:\n    - {{event: measured, file: {f}, speed_kmh: 30, duration_s: 2}}\nsweep:\n  course: [c]\n"
        )
    };
    let outside_msg: &[&str] = &[
        "courses.c[0].file",
        "outside the experiment's folder",
        "SUSPLAB_DATA_FILES",
    ];
    let passwd = seg("/etc/passwd");
    let escape = seg("../elsewhere/road.csv");
    let device = seg("/dev/zero");
    let link = seg("link.csv");
    let mut cases: Vec<(&str, &String, &[&str])> = vec![
        ("passwd.yaml", &passwd, outside_msg),
        ("escape.yaml", &escape, outside_msg),
        ("device.yaml", &device, outside_msg),
    ];
    if cfg!(unix) {
        cases.push(("link.yaml", &link, outside_msg));
    }
    for (name, text, expect) in &cases {
        std::fs::write(dir.join(name), text.as_str()).unwrap();
        assert_refused(&dir, &dir.join(name), name, expect);
        let e = stderr(&run_in(&dir, &["plan", dir.join(name).to_str().unwrap()]));
        assert!(
            e.contains(&format!("{name}:4:")),
            "{name}: file:line:column in {e}"
        );
    }
    // Inside the folder: loads (plan exits 0).
    std::fs::write(dir.join("inside.yaml"), seg("road.csv")).unwrap();
    let o = run_in(
        &dir,
        &["-q", "plan", dir.join("inside.yaml").to_str().unwrap()],
    );
    assert_eq!(o.status.code(), Some(0), "inside: {}", stderr(&o));
    // A folder the user allows.
    let o = bin()
        .current_dir(&dir)
        .env("SUSPLAB_DATA_FILES", &outside)
        .args(["-q", "plan", dir.join("escape.yaml").to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "allowed: {}", stderr(&o));
}

/// A profile in millimetres by mistake is a warning naming its file and
/// line; `--strict` makes it an error before anything runs.
#[test]
fn millimetre_profiles_are_flagged() {
    let dir = tempfile::tempdir().unwrap();
    let csv: String = (0..=200)
        .map(|i| {
            let x = i as f64 * 0.05;
            format!(
                "{x:.2},{:.3}\n",
                10.0 * (std::f64::consts::TAU * x / 2.5).sin()
            )
        })
        .collect();
    std::fs::write(dir.path().join("mm.csv"), csv).unwrap();
    let exp = dir.path().join("mm.yaml");
    std::fs::write(
        &exp,
        "name: mm\ncourses:\n  c:\n    - {event: measured, file: mm.csv, speed_kmh: 36, duration_s: 2}\nsweep:\n  course: [c]\n",
    )
    .unwrap();
    let o = run_in(dir.path(), &["plan", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("courses.c[0].file") && e.contains("mm.csv: line ") && e.contains("millimetres"),
        "{e}"
    );
    let o = run_in(
        dir.path(),
        &["--strict", "-q", "run", exp.to_str().unwrap()],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!dir.path().join("data/lake").exists());
}

/// The road-estimation experiments load, and each bad estimation input
/// is refused before anything runs in one line naming file:line:column
/// and the field.
#[test]
fn estimation_experiments_validate_and_bad_inputs_are_located() {
    let dir = tempfile::tempdir().unwrap();
    for f in ["road_estimation.yaml", "road_estimation_reduced.yaml"] {
        let p = repo().join("experiments").join(f);
        let o = run_in(dir.path(), &["plan", p.to_str().unwrap()]);
        assert!(o.status.success(), "{f}: {}", stderr(&o));
    }
    let head = "name: x\nestimation:\n  estimators:\n    - {name: t, kind: count_rule}\n";
    let cases: [(&str, String, &[&str]); 4] = [
        (
            "noise.yaml",
            format!(
                "{head}  sensors:\n    - {{name: ideal}}\n    - {{name: bad, noise_rms_m_s2: -0.1}}\n"
            ),
            &[
                "noise.yaml:7:19",
                "estimation.sensors[1].noise_rms_m_s2",
                "-0.1",
            ],
        ),
        (
            "dwell.yaml",
            "name: x\nestimation:\n  estimators:\n    - {name: t, kind: count_rule}\n    - {name: r, kind: rms_corrected, min_dwell_s: -2}\n".into(),
            &["dwell.yaml:5:38", "estimation.estimators[1].min_dwell_s", "-2"],
        ),
        (
            "hyst.yaml",
            "name: x\nestimation:\n  estimators:\n    - {name: r, kind: rms_corrected, hysteresis: 0.7}\n".into(),
            &["hyst.yaml:4:38", "estimation.estimators[0].hysteresis", "[0, 0.6)"],
        ),
        (
            "course.yaml",
            format!("{head}  courses: [nowhere]\n"),
            &["course.yaml:5:13", "estimation.courses[0]", "unknown course"],
        ),
    ];
    assert_each_refused(dir.path(), cases);
    assert!(!dir.path().join("data/lake").exists(), "nothing ran");
}

/// The lookup section's bad values are one line naming file:line:column
/// and the field, exit 2, before anything runs: the full car, a mode
/// listed twice, an archive seed the search does not run.
#[test]
fn half_car_lookup_refuses_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &str, &[&str]); 3] = [
        (
            "full.yaml",
            "  kind: full_car\n  lookup: {modes: [once]}\n",
            &["full.yaml:6:3", "vehicle_model.lookup", "half_car"],
        ),
        (
            "twice.yaml",
            "  kind: half_car\n  lookup:\n    modes: [once, once]\n",
            &["twice.yaml:7:5", "vehicle_model.lookup.modes"],
        ),
        (
            "seed.yaml",
            "  kind: half_car\n  lookup:\n    archive_seed: 7\n",
            &[
                "seed.yaml:7:5",
                "vehicle_model.lookup.archive_seed",
                "search.seeds",
            ],
        ),
    ];
    assert_each_refused(
        dir.path(),
        cases.map(|(name, body, expect)| {
            (
                name,
                format!(
                    "name: x\ntargets: [mdof_lookup]\nsweep: {{seed: [0]}}\nvehicle_model:\n{body}"
                ),
                expect,
            )
        }),
    );
    assert!(!dir.path().join("data/lake").exists(), "nothing ran");
}

/// The rear law's bad values are one line naming file:line:column and the
/// field, exit 2, before anything runs: a force weight of 0, a negative
/// tyre weight, a damper range upside down, settings without a rear mode.
#[test]
fn half_car_preview_refuses_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &str, &[&str]); 4] = [
        (
            "r.yaml",
            "  lookup:\n    modes: [preview]\n    rear_lqr:\n      r: 0\n",
            &["r.yaml:9:7", "vehicle_model.lookup.rear_lqr.r", "> 0"],
        ),
        (
            "q.yaml",
            "  lookup:\n    modes: [rear_lqr]\n    rear_lqr: {q_tire: -1}\n",
            &["q.yaml:", "vehicle_model.lookup.rear_lqr.q_tire", ">= 0"],
        ),
        (
            "c.yaml",
            "  lookup:\n    modes: [preview]\n    rear_lqr: {damper_ns_per_m: [3000, 300]}\n",
            &[
                "c.yaml:",
                "vehicle_model.lookup.rear_lqr.damper_ns_per_m",
                "c_min",
            ],
        ),
        (
            "m.yaml",
            "  lookup:\n    modes: [once]\n    rear_lqr: {r: 1.0e-6}\n",
            &[
                "m.yaml:8:5",
                "vehicle_model.lookup.rear_lqr",
                "lookup.modes",
            ],
        ),
    ];
    assert_each_refused(
        dir.path(),
        cases.map(|(name, body, expect)| {
            (
                name,
                format!(
                    "name: x\ntargets: [mdof_lookup]\nsweep: {{seed: [0]}}\nvehicle_model:\n  kind: half_car\n{body}"
                ),
                expect,
            )
        }),
    );
    assert!(!dir.path().join("data/lake").exists(), "nothing ran");
}

/// The controllers' laws run per corner on a half or full car, but not
/// what that path cannot carry: a lookup-table law (refused at its entry,
/// naming law and model and where the car's table runs), courses with
/// road events (refused at `sweep.course`); and not on the pneumatic
/// spring (refused at the first law's entry) rather than silently on the
/// linear spring.
#[test]
fn controllers_on_a_model_they_cannot_drive_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let laws = "controllers:\n  laws:\n    - {name: p, law: passive, cs_ns_per_m: 3000}\n    - {name: t, law: lookup_table}\n";
    let plain = "controllers:\n  laws:\n    - {name: p, law: passive, cs_ns_per_m: 3000}\n    - {name: sky, law: skyhook_on_off}\n";
    let events = "courses:\n  bump:\n    - {s0: 4.0e-6, speed_kmh: 50, duration_s: 5}\n    - {event: bump, height_m: 0.08, length_m: 3.7, speed_kmh: 30, lead_in_s: 0.5, duration_s: 6}\nsweep: {course: [bump], seed: [0]}\n";
    let cases: [(&str, String, &[&str]); 4] = [
        (
            "half.yaml",
            format!("name: x\nsweep: {{seed: [0]}}\nvehicle_model:\n  kind: half_car\n{laws}"),
            &[
                "half.yaml:8:7",
                "controllers.laws[1]",
                "lookup_table",
                "half_car",
                "vehicle_model.lookup.modes",
            ],
        ),
        (
            "full.yaml",
            format!("name: x\nsweep: {{seed: [0]}}\nvehicle_model:\n  kind: full_car\n{laws}"),
            &["full.yaml:8:7", "lookup_table", "full_car"],
        ),
        (
            "events.yaml",
            format!("name: x\n{events}vehicle_model:\n  kind: full_car\n{plain}"),
            &["sweep.course", "\"bump\"", "road events", "full_car"],
        ),
        (
            "pneu.yaml",
            format!("name: x\nsweep: {{seed: [0]}}\npneumatic: {{}}\n{plain}"),
            &["pneu.yaml:6:7", "pneumatic spring", "linear spring"],
        ),
    ];
    assert_each_refused(dir.path(), cases);
}

/// Every shipped experiment passes `plan --strict`: its warnings are
/// either absent or acknowledged in the file with a reason.
#[test]
fn every_shipped_experiment_passes_strict() {
    let dir = tempfile::tempdir().unwrap();
    let files = files_below(&repo().join("experiments"), "yaml");
    assert!(files.len() >= 18, "{}", files.len());
    for f in files
        .iter()
        .filter(|f| !f.starts_with(repo().join("experiments/profiles")))
    {
        let o = run_in(dir.path(), &["plan", "--strict", f.to_str().unwrap()]);
        assert!(o.status.success(), "{}: {}", f.display(), stderr(&o));
    }
}

/// A warning is stored with the results and printed next to the tables it
/// qualifies: `quick`'s two seeds, acknowledged in the file, are a row of
/// `warnings.parquet` with the reason, a note above Tables 4-x (not above
/// Table 3-1, which no seed qualifies) and a block quote in `report.html`.
/// Without the acknowledgement `--strict` refuses the file and the row
/// says so; an acknowledgement of a warning that does not come is itself
/// warned about.
#[test]
fn warnings_are_stored_and_printed_next_to_their_tables() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "quick.yaml", |t| t);
    let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/quick");
    let (t, _, _) = Lake::read_path(&out.join("warnings.parquet")).unwrap();
    assert_eq!(t.num_rows(), 1);
    assert_eq!(t.strs("field").unwrap()[0], "sweep.seed");
    assert_eq!(t.strs("scope").unwrap()[0], "runs");
    assert!(t.bools("acknowledged").unwrap()[0]);
    assert!(t.strs("reason").unwrap()[0].contains("smoke test"));
    let md = std::fs::read_to_string(out.join("tables.md")).unwrap();
    let section = |title: &str| {
        let at = md.find(title).unwrap_or_else(|| panic!("no {title}"));
        let rest = &md[at + title.len()..];
        rest[..rest.find("\n## ").unwrap_or(rest.len())].to_string()
    };
    let note = "> *Warning, acknowledged:* `sweep.seed`: 2 road seed(s)";
    assert!(section("## Tables 4-4..4-30").contains(note), "{md}");
    assert!(!section("## Table 3-1").contains("> *Warning"), "{md}");
    assert!(md.contains("*Warnings:* 1 about this experiment's input, 1 of them acknowledged"));
    let page = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        page.contains(
            "<blockquote class=\"warning\"><em>Warning, acknowledged:</em> <code>sweep.seed</code>"
        ),
        "no warning in report.html"
    );
    // Not acknowledged: refused under --strict, stored as such.
    let bare = write_quick_variant(dir.path(), "bare.yaml", |t| {
        let t = t.replace("name: quick", "name: bare");
        t[..t.find("acknowledge:").unwrap()].to_string()
    });
    let o = run_in(dir.path(), &["plan", "--strict", bare.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("field `sweep.seed`: 2 road seed(s)"),
        "{}",
        stderr(&o)
    );
    let o = run_in(dir.path(), &["-q", "run", bare.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (t, _, _) =
        Lake::read_path(&dir.path().join("data/experiments/bare/warnings.parquet")).unwrap();
    assert_eq!(
        (t.num_rows(), t.bools("acknowledged").unwrap()[0]),
        (1, false)
    );
    // Three seeds: the acknowledgement has nothing left to acknowledge.
    let stale = write_quick_variant(dir.path(), "stale.yaml", |t| {
        t.replace("seed: [0, 1]", "seed: [0, 1, 2]")
    });
    let o = run_in(dir.path(), &["plan", "--strict", stale.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o)
            .contains("field `acknowledge[0].field`: no warning of `sweep.seed` to acknowledge"),
        "{}",
        stderr(&o)
    );
}

/// The total work is counted before anything runs: `plan` prints it, a
/// study past `limits:` is refused naming its total, and raising the limit
/// in the file accepts the same study.
#[test]
fn total_work_has_a_limit_the_file_can_raise() {
    let dir = tempfile::tempdir().unwrap();
    let big = repo().join("tests/mistakes/half_car_search_of_a_billion.yaml");
    let text = std::fs::read_to_string(&big).unwrap();
    let o = run_in(dir.path(), &["plan", big.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("evaluates 1.000e10 designs"),
        "{}",
        stderr(&o)
    );
    let raised = dir.path().join("raised.yaml");
    std::fs::write(&raised, format!("{text}limits: {{evaluations: 2.0e10}}\n")).unwrap();
    let o = run_in(dir.path(), &["plan", raised.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        out.contains("work: 20.0 h simulated, 1.000e10 objective evaluations"),
        "{out}"
    );
    let quick = repo().join("experiments/quick.yaml");
    let o = run_in(dir.path(), &["plan", quick.to_str().unwrap()]);
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    // quick: 2 seeds × 60 s × (passive + switched) = 240 s; the GA
    // 24 × (12 + 1) = 312 and the grid 25² = 625 evaluations.
    assert!(
        out.contains("work: 0.1 h simulated, 9.370e2 objective evaluations"),
        "{out}"
    );
}

/// A damper setting from a CSV of measured points is an input like a
/// measured profile: read at load from the experiment's folder, its points
/// in the runs' keys. The same points under another file name keep every
/// key; other points move the runs' keys (and no road's); a file outside
/// the folder, or one that is not two numbers a line, is refused naming
/// the setting's `file` field.
#[test]
fn a_damper_map_csv_is_content_addressed() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let pts = "velocity_m_per_s,force_n\n-1,-1500\n-0.1,-300\n0.1,900\n1,3000\n";
    std::fs::write(d.join("a.csv"), pts).unwrap();
    std::fs::write(d.join("b.csv"), pts).unwrap();
    std::fs::write(d.join("c.csv"), pts.replace("900", "950")).unwrap();
    std::fs::write(d.join("bad.csv"), "v,f\n-1,-1500\n0.5;900\n").unwrap();
    let exp = |csv: &str| {
        let p = d.join(format!("e_{}.yaml", csv.replace(['/', '.'], "_")));
        std::fs::write(
            &p,
            format!(
                "name: csvt\ncourses:\n  short:\n    - {{s0: 64.0e-6, speed_kmh: 72, duration_s: 5}}\nsweep:\n  course: [short]\n  seed: [0, 1, 2]\ntargets: [controllers]\ncontrollers:\n  baseline: base\n  corner:\n    damper:\n      settings:\n        - {{form: csv, file: {csv}}}\n  laws:\n    - {{name: base, law: passive, cs_ns_per_m: 3000}}\n"
            ),
        )
        .unwrap();
        p
    };
    let keys = |csv: &str| {
        let o = run_in(d, &["plan", "--json", exp(csv).to_str().unwrap()]);
        assert!(o.status.success(), "{csv}: {}", stderr(&o));
        let plan: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        plan["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| {
                (
                    n["label"].as_str().unwrap().to_string(),
                    n["key"].as_str().unwrap().to_string(),
                )
            })
            .collect::<std::collections::BTreeMap<_, _>>()
    };
    let (mut a, mut b, c) = (keys("a.csv"), keys("b.csv"), keys("c.csv"));
    // The report shows the experiment file's text, which names the file.
    a.remove("html");
    b.remove("html");
    assert_eq!(a, b, "the same points under another name");
    let runs: Vec<&String> = a.keys().filter(|l| l.starts_with("control_run/")).collect();
    assert_eq!(runs.len(), 9, "3 masses × 3 seeds: {runs:?}");
    for (label, key) in &a {
        let moved = c[label] != *key;
        if label.starts_with("road/") {
            assert!(!moved, "{label}: other points moved a road");
        }
        if label.starts_with("control_run/") || label.starts_with("control_record/") {
            assert!(moved, "{label}: other points kept a run's key");
        }
    }
    for (csv, expect) in [
        ("../outside.csv", "cannot read the data file"),
        ("bad.csv", "line 3"),
    ] {
        let o = run_in(d, &["plan", exp(csv).to_str().unwrap()]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{csv}: {e}");
        assert!(
            e.contains("controllers.corner.damper.settings[0].file") && e.contains(expect),
            "{csv}: {e}"
        );
    }
}
