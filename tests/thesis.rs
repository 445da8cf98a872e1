//! The thesis reproduction: published tables, the reading notes' criteria, sweeps and pinned designs.

use crate::support::*;

/// Passive rows of Tables 4-4..4-30 in the frequency domain against the
/// published values: within 5 % plus half a unit of the last printed digit
/// (4 decimals), all 81 cells; a whole course is the mean square of its two
/// equal-length segments.
#[test]
fn passive_rows_of_tables_4_4_to_4_30_match_frequency_domain() {
    let mut failures = vec![];
    let mut cells = 0;
    for row in published::TABLES_4.iter() {
        let (table, course, mass, part, pass) = (row.0, row.1, row.2, row.3, row.4);
        let segs = published::COURSES.iter().find(|c| c.0 == course).unwrap().1;
        let car = QuarterCar::new(
            Vehicle::new(mass, 45.45, 170e3).unwrap(),
            Suspension::new(26400.0, 3000.0).unwrap(),
        );
        let fd: Vec<[f64; 3]> = segs
            .iter()
            .map(|(s0, v)| {
                let m =
                    SpectralGrid::new(RoadInput::new(*s0, v / 3.6).unwrap(), Band::THESIS, 4000)
                        .evaluate(&car);
                [
                    m.sprung_accel_rms,
                    m.suspension_deflection_rms,
                    m.tire_deflection_rms,
                ]
            })
            .collect();
        let value = |j: usize| match part {
            "segment_1" => fd[0][j],
            "segment_2" => fd[1][j],
            _ => ((fd[0][j].powi(2) + fd[1][j].powi(2)) / 2.0).sqrt(),
        };
        for (j, &published_value) in pass.iter().enumerate() {
            cells += 1;
            let tol = 0.05 * published_value + 0.5e-4;
            if (value(j) - published_value).abs() > tol {
                failures.push(format!(
                    "Table 4-{table} {}: computed {:.5}, published {published_value}",
                    published::TABLES_4_METRICS[j],
                    value(j)
                ));
            }
        }
    }
    assert_eq!(cells, 81);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// An ISO 8608 segment's road has the variance of its spectrum over its
/// spatial band, and a controllers-only target runs no design stage.
#[test]
fn iso_roads_and_targets() {
    let dir = tempfile::tempdir().unwrap();
    let exp = dir.path().join("iso.yaml");
    std::fs::write(
        &exp,
        "name: iso\nvehicle: {unsprung_mass_kg: 50, tire_stiffness_n_per_m: 250000}\n\
         courses:\n  r:\n    - {gd_n0: 256.0e-6, waviness: 2, band_cycles_per_m: [0.011, 2.83], speed_kmh: 72, duration_s: 200}\n\
         sweep: {mass_kg: [400], course: [r], seed: [0]}\noutputs: {rrd_seeds: []}\ntargets: [controllers]\n\
         controllers:\n  laws:\n    - {name: p, law: passive, ks_n_per_m: 20000, cs_ns_per_m: 1500}\n",
    )
    .unwrap();
    let o = run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = dir.path().join("data/experiments/iso");
    let mut stages: Vec<String> = std::fs::read_dir(dir.path().join("data/lake"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    stages.sort();
    assert_eq!(
        stages,
        [
            "control_run",
            "controllers",
            "controllers_report",
            "html",
            "road",
            "warnings"
        ]
    );
    let page = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        page.contains("id=\"controllers\"") && page.contains("<svg"),
        "controllers section"
    );
    // The road's lines are the ISO spectrum on the DFT grid f_k = k/T:
    // A_k² / 2 = G(f_k) Δf with G(f) = Gd(f/V)/V, Gd(n) = Gd(n0)(n/n0)^-2,
    // over the temporal band V·[n_lo, n_hi] (to 1e-12). Their sum, the
    // variance, is the band integral Gd(n0) n0² (1/n_lo - 1/n_hi) up to
    // the rectangle rule's excess at the steep low edge, about
    // G(f_lo)Δf/2 relative to the integral (1.1 % here): within 1.5 %.
    let (road, _, _) = Lake::read_path(&out.join("road/r_s0.parquet")).unwrap();
    let (a, f) = (
        road.f64s("amplitude_m").unwrap(),
        road.f64s("f_hz").unwrap(),
    );
    let (v, df): (f64, f64) = (20.0, 1.0 / 200.0);
    assert!(
        (f[0] - (0.011 * v / df).ceil() * df).abs() < 1e-9,
        "first line {}",
        f[0]
    );
    assert!((f[f.len() - 1] - (2.83 * v / df).floor() * df).abs() < 1e-9);
    for (ak, fk) in a.iter().zip(f) {
        let g = 256e-6 * (fk / v / 0.1).powi(-2) / v;
        assert!(
            (ak * ak / 2.0 / (g * df) - 1.0).abs() < 1e-12,
            "line at {fk} Hz"
        );
    }
    let var: f64 = a.iter().map(|x| x * x / 2.0).sum();
    let want = 256e-6 * 0.01 * (1.0 / 0.011 - 1.0 / 2.83);
    assert!(
        (var / want - 1.0).abs() < 0.015,
        "variance {var} against {want}"
    );
}

/// Checks the reading notes' §7 criteria on an experiment's outputs;
/// returns the failures.
fn thesis_failures(exp_dir: &Path, passive_tol: f64, last_digit: f64) -> Vec<String> {
    let (t4, _, _) = Lake::read_path(&exp_dir.join("tables_4.parquet")).unwrap();
    let mut fails = vec![];
    let (susp, metric, mean, publ, imp, pimp) = (
        t4.strs("suspension").unwrap(),
        t4.strs("metric").unwrap(),
        t4.f64s("mean").unwrap(),
        t4.opt_f64s("published").unwrap(),
        t4.opt_f64s("improvement_pct").unwrap(),
        t4.opt_f64s("published_improvement_pct").unwrap(),
    );
    let (course, mass, part) = (
        t4.strs("course").unwrap(),
        t4.f64s("mass_kg").unwrap(),
        t4.strs("part").unwrap(),
    );
    let (mut passive_cells, mut sign_cells) = (0, 0);
    for i in 0..t4.num_rows() {
        let cell = format!(
            "{} {} kg {} {} {}",
            course[i], mass[i], part[i], susp[i], metric[i]
        );
        if susp[i] == "passive"
            && let Some(p) = publ[i]
        {
            passive_cells += 1;
            if (mean[i] - p).abs() > passive_tol * p + last_digit {
                fails.push(format!("{cell}: mean {:.5} vs published {p}", mean[i]));
            }
        }
        if let (Some(pi), Some(mi)) = (pimp[i], imp[i])
            && pi.abs() >= 3.0
        {
            sign_cells += 1;
            if pi.signum() != mi.signum() {
                fails.push(format!(
                    "{cell}: improvement {mi:.2} % has the wrong sign (published {pi} %)"
                ));
            }
        }
    }
    if passive_cells != 81 {
        fails.push(format!(
            "{passive_cells} passive cells with a published value, expected 81"
        ));
    }
    if sign_cells == 0 {
        fails.push("no semi-active cell was compared".into());
    }
    // The mass-invariant designs (Table 3-6) against the published ones:
    // damping within 3 %, stiffness within 2 % for C, B and A. (D's
    // published stiffness, 19278.61 N/m, is 9 % above the exact optimum of
    // its rule, which sits on the ks = 17600 N/m bound: not checked.)
    let (sel, _, _) = Lake::read_path(&exp_dir.join("selection.parquet")).unwrap();
    let (scope, class, ks, cs) = (
        sel.strs("scope").unwrap(),
        sel.strs("class").unwrap(),
        sel.f64s("ks").unwrap(),
        sel.f64s("cs").unwrap(),
    );
    for i in 0..sel.num_rows() {
        if scope[i] != "all_masses" {
            continue;
        }
        let p = published::SELECTION
            .iter()
            .find(|r| r.0 == 0.0 && r.1 == class[i])
            .unwrap();
        if (cs[i] / p.3 - 1.0).abs() > 0.03 {
            fails.push(format!(
                "Table 3-6 class {}: cs {:.1} vs published {}",
                class[i], cs[i], p.3
            ));
        }
        if class[i] != "D" && (ks[i] / p.2 - 1.0).abs() > 0.02 {
            fails.push(format!(
                "Table 3-6 class {}: ks {:.1} vs published {}",
                class[i], ks[i], p.2
            ));
        }
    }
    // Class-state entry within 30 s on the A and D segments of course 1, and
    // switch counts reported for every course.
    let mut evaluated = 0;
    for f in std::fs::read_dir(exp_dir.join("evaluate"))
        .unwrap()
        .flatten()
    {
        let (t, _, _) = Lake::read_path(&f.path()).unwrap();
        let (c, p, m, v) = (
            t.strs("course").unwrap(),
            t.strs("part").unwrap(),
            t.strs("metric").unwrap(),
            t.f64s("value").unwrap(),
        );
        let mut has_switches = false;
        for i in 0..t.num_rows() {
            has_switches |= m[i] == "switches" && p[i] == "whole";
            // NaN (never entered) fails too.
            let entered_in_time = v[i] <= 30.0;
            if c[i] == "course1" && m[i] == "time_to_class_state_s" && !entered_in_time {
                fails.push(format!(
                    "{}: {} entered its class state after {} s",
                    f.path().display(),
                    p[i],
                    v[i]
                ));
            }
        }
        if !has_switches {
            fails.push(format!("{}: no switch count", f.path().display()));
        }
        evaluated += 1;
    }
    if evaluated == 0 {
        fails.push("no evaluate outputs".into());
    }
    // The lookup table's switches over the seeds: in `controllers.parquet`
    // (entry `semi_active`), and no second table under another name.
    if exp_dir.join("controller.parquet").exists() {
        fails.push("a controller.parquet beside controllers.parquet".into());
    }
    match Lake::read_path(&exp_dir.join("controllers.parquet")) {
        Ok((c, _, _)) => {
            let (ctl, p, m) = (
                c.strs("controller").unwrap(),
                c.strs("part").unwrap(),
                c.strs("metric").unwrap(),
            );
            if !(0..c.num_rows())
                .any(|i| ctl[i] == "semi_active" && p[i] == "whole" && m[i] == "switches")
            {
                fails.push("controllers.parquet: no switch count of the lookup table".into());
            }
        }
        Err(e) => fails.push(format!("controllers.parquet: {e}")),
    }
    fails
}

/// §7 on a reduced thesis run (8 seeds, coarse reference grid, the full
/// GA): passive rows within 5 % plus half a unit of the last published digit
/// (fewer seeds scatter more), improvement signs, class-state entry within
/// 30 s, switch counts. The full run is checked by `make thesis-check`.
#[test]
fn thesis_criteria_on_a_reduced_run() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(repo().join("experiments/thesis.yaml")).unwrap();
    let text = text
        .replace("seed: {count: 20}", "seed: {count: 8}")
        .replace("n: 200", "n: 40");
    let p = dir.path().join("thesis.yaml");
    std::fs::write(&p, text).unwrap();
    let o = run_in(dir.path(), &["-q", "run", p.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let fails = thesis_failures(&dir.path().join("data/experiments/thesis"), 0.05, 0.5e-4);
    assert!(fails.is_empty(), "{}", fails.join("\n"));
}

/// The full reproduction's criteria, on the outputs of `make thesis`
/// (`make thesis-check`): §7, and the GA archive's hypervolume within 1 %
/// of the dense grid's for each mass.
#[test]
#[ignore = "reads the outputs of `make thesis`; run with `make thesis-check`"]
fn thesis_check_full_run() {
    let exp_dir = repo().join("data/experiments/thesis");
    let mut fails = thesis_failures(&exp_dir, 0.05, 0.0);
    for f in std::fs::read_dir(exp_dir.join("ga_quality"))
        .unwrap()
        .flatten()
    {
        let (t, _, _) = Lake::read_path(&f.path()).unwrap();
        let d = t.f64s("hv_rel_diff").unwrap()[0];
        if d.abs() > 0.01 {
            fails.push(format!(
                "{}: hypervolume differs from the grid's by {:.2} %",
                f.path().display(),
                100.0 * d
            ));
        }
    }
    assert!(fails.is_empty(), "{}", fails.join("\n"));
}

/// Nothing in a results column is typed in: change a vehicle parameter in
/// the experiment and every results table moves.
#[test]
fn every_table_moves_with_the_vehicle() {
    let dir = tempfile::tempdir().unwrap();
    let a = write_quick_variant(dir.path(), "a.yaml", |t| t);
    let b = write_quick_variant(dir.path(), "b.yaml", |t| {
        t.replace("name: quick", "name: quick_kt") + "vehicle:\n  tire_stiffness_n_per_m: 190000\n"
    });
    for e in [&a, &b] {
        assert!(
            run_in(dir.path(), &["-q", "run", e.to_str().unwrap()])
                .status
                .success()
        );
    }
    let read = |exp: &str, file: &str| {
        Lake::read_path(&dir.path().join("data/experiments").join(exp).join(file))
            .unwrap()
            .0
    };
    let checks: [(&str, &str); 8] = [
        ("tables_4.parquet", "mean"),
        ("selection.parquet", "ks"),
        ("thresholds.parquet", "model_class_mean"),
        ("extremes/504.5kg.parquet", "value"),
        ("grid/504.5kg.parquet", "handling_m"),
        ("pareto/504.5kg.parquet", "handling_m"),
        ("ga_quality/504.5kg.parquet", "hv_grid"),
        ("evaluate/504.5kg_short_s0.parquet", "value"),
    ];
    for (file, col) in checks {
        let (x, y) = (read("quick", file), read("quick_kt", file));
        let (x, y) = (x.f64s(col).unwrap(), y.f64s(col).unwrap());
        let n = x.len().min(y.len());
        assert!(n > 0);
        let moved = x[..n].iter().zip(&y[..n]).filter(|(p, q)| p != q).count();
        assert!(
            moved * 2 > n,
            "{file}.{col}: only {moved} of {n} values moved"
        );
    }
    let md =
        std::fs::read_to_string(dir.path().join("data/experiments/quick_kt/tables.md")).unwrap();
    assert!(md.contains("Table 3-1") && md.contains("published"));
}

/// A sweep over the tire with three values shares every node the tire
/// does not reach (the roads), says so in `plan`, publishes each variant in
/// its folder and one stacked `tables_4.parquet` with the swept column; two
/// variants compare paired (same roads).
#[test]
fn a_field_sweep_shares_nodes_and_compares_paired() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "tiresweep.yaml", |t| {
        t.replace("name: quick", "name: tiresweep").replace(
            "  seed: [0, 1]\n",
            "  seed: [0, 1, 2]\n  fields:\n    vehicle.tire_stiffness_n_per_m: [150000, 170000, 190000]\n",
        )
    });
    let e = exp.to_str().unwrap();
    let plan = run_in(dir.path(), &["plan", e]);
    let text = String::from_utf8_lossy(&plan.stdout).into_owned();
    assert!(plan.status.success(), "{}", stderr(&plan));
    assert!(
        text.contains("3 variants (sweep.fields)")
            && text.contains("4 are shared by every variant"),
        "{text}"
    );
    let run = run_in(dir.path(), &["run", e]);
    assert!(run.status.success(), "{}", stderr(&run));
    let out = dir.path().join("data/experiments/tiresweep");
    for v in ["150000", "170000", "190000"] {
        assert!(
            out.join(format!("tire_stiffness_n_per_m-{v}/tables.md"))
                .is_file(),
            "{v}"
        );
    }
    // Another tire is not the thesis' car: its report says so.
    let md = std::fs::read_to_string(out.join("tire_stiffness_n_per_m-150000/tables.md")).unwrap();
    assert!(
        md.contains(
            "**Not the thesis' car:** the thesis' published columns are left out: vehicle differ(s)"
        ),
        "{md}"
    );
    let md = std::fs::read_to_string(out.join("tire_stiffness_n_per_m-170000/tables.md")).unwrap();
    assert!(!md.contains("Not the thesis' car"), "{md}");
    let (t, _, _) = Lake::read_path(&out.join("tables_4.parquet")).unwrap();
    let mut tires: Vec<u64> = t
        .f64s("vehicle.tire_stiffness_n_per_m")
        .unwrap()
        .iter()
        .map(|x| x.to_bits())
        .collect();
    tires.sort();
    tires.dedup();
    assert_eq!(tires.len(), 3);
    let cmp = run_in(
        dir.path(),
        &[
            "compare",
            "tiresweep/tire_stiffness_n_per_m-150000",
            "tiresweep/tire_stiffness_n_per_m-190000",
            "--metric",
            "tire_deflection_rms",
        ],
    );
    let text = String::from_utf8_lossy(&cmp.stdout).into_owned();
    assert!(cmp.status.success(), "{}", stderr(&cmp));
    assert!(
        text.contains("| thesis controller | 504.5 | short | tire_deflection_rms |"),
        "{text}"
    );
    assert!(text.contains("| paired |"), "{text}");
    // A second run computes nothing.
    let again = run_in(dir.path(), &["run", e]);
    assert_eq!(counts(&again).0, 0);
}

/// Pinned designs (`selection.designs`) and thresholds (`source: given`)
/// are the ones the controller uses: the `selection` table's Table 3-6
/// rows and the `thresholds` table's `used` column are exactly the file's.
#[test]
fn pinned_designs_and_thresholds_are_used() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "pinned.yaml", |t| {
        t.replace("name: quick", "name: pinned")
            + "selection:\n  designs: [[17600, 2000], [22500, 2800], [28400, 3200], [35200, 4500]]\n\
               thresholds:\n  source: given\n  values: [[20, 10, 5], [16, 8, 4], [15, 7.5, 3.75], [12, 6, 3]]\n"
    });
    let run = run_in(dir.path(), &["run", exp.to_str().unwrap()]);
    assert!(run.status.success(), "{}", stderr(&run));
    // The run ends with its headline, where the tables are, and a word on
    // its size (two seeds).
    let err = stderr(&run);
    assert!(
        err.contains(
            "headline: improvement of the semi-active car over passive [%], whole course, 504.5 kg"
        ),
        "{err}"
    );
    assert!(
        err.contains("short      sprung_accel_rms") && err.contains("(2 seed(s): no interval)"),
        "{err}"
    );
    assert!(
        err.contains("pinned/tables.md") && err.contains("a smoke test, not a result"),
        "{err}"
    );
    let out = dir.path().join("data/experiments/pinned");
    let (sel, _, _) = Lake::read_path(&out.join("selection.parquet")).unwrap();
    let scope = sel.strs("scope").unwrap();
    let rows: Vec<(f64, f64)> = (0..sel.num_rows())
        .filter(|&i| scope[i] == "all_masses")
        .map(|i| (sel.f64s("ks").unwrap()[i], sel.f64s("cs").unwrap()[i]))
        .collect();
    assert_eq!(
        rows,
        [
            (17600.0, 2000.0),
            (22500.0, 2800.0),
            (28400.0, 3200.0),
            (35200.0, 4500.0)
        ]
    );
    let (th, _, _) = Lake::read_path(&out.join("thresholds.parquet")).unwrap();
    let table = th.strs("table").unwrap();
    let used: Vec<f64> = (0..th.num_rows())
        .filter(|&i| table[i] == "3-8")
        .map(|i| th.f64s("used").unwrap()[i])
        .collect();
    assert_eq!(
        used,
        [
            20.0, 10.0, 5.0, 16.0, 8.0, 4.0, 15.0, 7.5, 3.75, 12.0, 6.0, 3.0
        ]
    );
    let md = std::fs::read_to_string(out.join("tables.md")).unwrap();
    assert!(
        md.contains("| Table 3-6 | pinned | D | 17600.00 | 2000.00 |"),
        "{md}"
    );
}
