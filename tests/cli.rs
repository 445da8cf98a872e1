//! The command line's own contract: `metrics`, `show`, `status`, `gc`, `plan --against`, documented make targets, warnings after a run.

use crate::support::*;

#[test]
fn metrics_json_has_exactly_the_documented_keys() {
    let o = bin()
        .args([
            "metrics",
            "--mass-kg",
            "454.5",
            "--ks",
            "26400",
            "--cs",
            "3000",
            "--roughness",
            "4e-6",
            "--speed-kmh",
            "100",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort();
    assert_eq!(
        keys,
        [
            "natural_frequency_hz",
            "sprung_accel_rms",
            "sprung_accel_weighted_rms",
            "suspension_deflection_rms",
            "tire_deflection_rms",
            "unsprung_accel_rms"
        ]
    );
    // Against the library directly (the CLI must not post-process).
    let car = QuarterCar::new(
        Vehicle::new(454.5, 45.45, 170e3).unwrap(),
        Suspension::new(26400.0, 3000.0).unwrap(),
    );
    let m = SpectralGrid::new(
        RoadInput::new(4e-6, 100.0 / 3.6).unwrap(),
        Band::THESIS,
        SpectralGrid::DEFAULT_NODES,
    )
    .evaluate(&car);
    assert_eq!(
        v["tire_deflection_rms"].as_f64().unwrap(),
        m.tire_deflection_rms
    );
    assert_eq!(
        v["natural_frequency_hz"].as_f64().unwrap(),
        m.natural_frequency_hz
    );
}

/// Bad input: one line naming the value and the allowed range, non-zero exit.
#[test]
fn metrics_rejects_bad_input() {
    let base = [
        "metrics",
        "--mass-kg",
        "454.5",
        "--ks",
        "26400",
        "--cs",
        "3000",
        "--roughness",
        "4e-6",
        "--speed-kmh",
        "100",
    ];
    let cases: [(&str, &str, &str); 3] = [
        ("--mass-kg", "-1", "-1 kg"),
        ("--speed-kmh", "0", "0 km/h"),
        ("--roughness", "NaN", "NaN"),
    ];
    for (flag, value, shown) in cases {
        let mut args: Vec<&str> = base.to_vec();
        let i = args.iter().position(|a| *a == flag).unwrap();
        args[i + 1] = value;
        let o = bin().args(&args).output().unwrap();
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}: {e}");
        assert_eq!(e.trim().lines().count(), 1, "one line: {e}");
        assert!(
            e.contains(flag) && e.contains(shown) && e.contains("must be"),
            "{e}"
        );
    }
    let o = bin().args(base).arg("--frobnicate").output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--frobnicate"));
    assert_eq!(stderr(&o).trim().lines().count(), 1, "{}", stderr(&o));
    // A near miss keeps clap's suggestion, still on one line.
    let o = bin()
        .args(["run", "--job", "2", "x.yaml"])
        .output()
        .unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("'--job'") && e.contains("'--jobs'"), "{e}");
    assert_eq!(e.trim().lines().count(), 1, "{e}");
}

/// A run whose results no real car would give (a class-H-and-beyond road
/// at 130 km/h) ends with warnings that name the value, the limit and what
/// to check; the plain `quick` run has none.
#[test]
fn implausible_results_are_flagged_after_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "rough.yaml", |t| {
        t.replace(
            "{s0: 256.0e-6, speed_kmh: 100, duration_s: 30}",
            "{s0: 16000.0e-6, speed_kmh: 130, duration_s: 30}",
        )
    });
    let o = run_in(dir.path(), &["run", exp.to_str().unwrap()]);
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        err.lines()
            .any(|l| l.starts_with("warning: implausible result")
                && l.contains("above 1 g")
                && l.contains("check `vehicle`")),
        "{err}"
    );
    assert!(err.contains("the tyre would leave the road"), "{err}");
    let plain = write_quick_variant(dir.path(), "plain.yaml", |t| t);
    let o = run_in(dir.path(), &["run", plain.to_str().unwrap()]);
    assert!(
        o.status.success() && !stderr(&o).contains("implausible"),
        "{}",
        stderr(&o)
    );
}

/// `show`, `status` and `gc --dry-run` on a finished run.
#[test]
fn show_status_and_gc() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "q.yaml", |t| t);
    assert!(
        run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()])
            .status
            .success()
    );
    let o = run_in(
        dir.path(),
        &["show", "data/experiments/quick/tables_4.parquet"],
    );
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success() && s.contains("stage: tables") && s.contains("improvement_pct"),
        "{s}"
    );
    // Two seeds: tables.md gives means without the meaningless interval.
    let md = std::fs::read_to_string(dir.path().join("data/experiments/quick/tables.md")).unwrap();
    assert!(
        md.contains("(2 road seeds; too few for a 95 % interval: means only)")
            && md.contains("(no interval)")
            && !md.contains("road seeds; mean [95 % CI]"),
        "{md}"
    );
    // Other outputs are described, not called corrupt; node labels and
    // stage names resolve or say what to give instead.
    let o = run_in(dir.path(), &["show", "data/experiments/quick/tables.md"]);
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success() && s.contains("Markdown report") && s.contains("sections: "),
        "{s}{}",
        stderr(&o)
    );
    let label = std::fs::read_dir(dir.path().join("data/experiments/quick/evaluate"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().replace(".parquet", ""))
        .next()
        .unwrap();
    let o = run_in(dir.path(), &["show", &format!("quick/evaluate/{label}")]);
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success() && s.contains("stage: evaluate"),
        "{s}{}",
        stderr(&o)
    );
    let o = run_in(dir.path(), &["show", "evaluate"]);
    assert!(
        !o.status.success()
            && stderr(&o).contains("a stage with")
            && stderr(&o).contains("node label"),
        "{}",
        stderr(&o)
    );
    let o = run_in(dir.path(), &["status"]);
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("quick: complete: 18 nodes, 18 in the lake")
    );
    // An orphan is collected, referenced files are kept.
    let orphan = dir
        .path()
        .join("data/lake/road")
        .join(format!("{}.parquet", "0".repeat(64)));
    std::fs::write(&orphan, b"x").unwrap();
    let o = run_in(dir.path(), &["gc", "--dry-run"]);
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(
        s.contains(&"0".repeat(64)) && s.contains("would free 1 files"),
        "{s}"
    );
    assert!(orphan.exists());
    let o = run_in(dir.path(), &["gc"]);
    assert!(o.status.success() && !orphan.exists());
    assert_eq!(
        counts(&run_in(dir.path(), &["run", exp.to_str().unwrap()])).0,
        0
    );
}

/// A node this experiment never computed is explained against its last
/// computation by another experiment (same label), naming the parameter.
#[test]
fn plan_explains_against_another_experiment() {
    let dir = tempfile::tempdir().unwrap();
    let a = write_quick_variant(dir.path(), "a.yaml", |t| t);
    assert!(
        run_in(dir.path(), &["-q", "run", a.to_str().unwrap()])
            .status
            .success()
    );
    let b = write_quick_variant(dir.path(), "b.yaml", |t| {
        t.replace("name: quick", "name: other") + "vehicle:\n  tire_stiffness_n_per_m: 190000\n"
    });
    let o = run_in(dir.path(), &["plan", "--verbose", b.to_str().unwrap()]);
    let s = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        s.contains("parameter vehicle.kt changed 170000.0 → 190000.0 (against its last computation, by experiment quick)"),
        "{s}"
    );
    // Nodes the two share are cached for the new experiment already.
    assert!(
        s.lines()
            .any(|l| l.starts_with("  cached") && l.contains("road/short_s0")),
        "{s}"
    );
}

/// Every `make <target>` the README, ARCHITECTURE and the docs name is a
/// target of the Makefile (a lost target is a broken instruction).
#[test]
fn documented_make_targets_exist() {
    let makefile = std::fs::read_to_string(repo().join("Makefile")).unwrap();
    let targets: std::collections::BTreeSet<&str> = makefile
        .lines()
        .filter(|l| !l.starts_with(['\t', '#', '.', ' ']))
        .filter_map(|l| l.split_once(':').map(|(t, _)| t))
        .flat_map(|t| t.split_whitespace())
        .collect();
    let mut docs = vec![repo().join("README.md"), repo().join("ARCHITECTURE.md")];
    docs.extend(files_below(&repo().join("docs"), "md"));
    let mut missing = Vec::new();
    for doc in &docs {
        let text = std::fs::read_to_string(doc).unwrap();
        for (i, _) in text.match_indices("make ") {
            if i > 0 && text.as_bytes()[i - 1].is_ascii_alphanumeric() {
                continue;
            }
            let before = &text[..i];
            // Only code: `make x` in backticks or a line of a shell block.
            let quoted = before.ends_with('`') || before.ends_with("\n") || before.ends_with("$ ");
            if !quoted {
                continue;
            }
            let name: String = text[i + 5..]
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '-' || *c == '_')
                .collect();
            if !name.is_empty() && !name.contains('=') && !targets.contains(name.as_str()) {
                missing.push(format!("{}: make {name}", doc.display()));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "targets named but not in the Makefile: {missing:#?}"
    );
}
