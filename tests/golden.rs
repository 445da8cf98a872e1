//! Golden values: stage outputs against the digests recorded for their versions.

use crate::support::*;

/// Every node of `quick`: its stage, the stage's version and the content
/// hash of its primary output, against `tests/golden/quick_outputs.tsv`. A
/// stage whose output changed while its `VERSION` did not fails here (bump
/// the version); a deliberate change is recorded with `make golden`. The
/// digests hold for one CPU class (the FFT picks SIMD code at run time): on
/// another class the test says so and checks nothing.
#[test]
fn stage_outputs_match_their_versions() {
    let golden_path = repo().join("tests/golden/quick_outputs.tsv");
    let dir = tempfile::tempdir().unwrap();
    let exp = write_quick_variant(dir.path(), "q.yaml", |t| t);
    assert!(
        run_in(dir.path(), &["-q", "run", exp.to_str().unwrap()])
            .status
            .success()
    );
    let manifest: Value = serde_json::from_slice(
        &std::fs::read(dir.path().join("data/experiments/quick/manifest.json")).unwrap(),
    )
    .unwrap();
    let mut rows = vec![];
    for (label, n) in manifest["nodes"].as_object().unwrap() {
        let stage = n["stage"].as_str().unwrap();
        let key = n["key"].as_str().unwrap();
        let (t, _, _) = Lake::read_path(
            &dir.path()
                .join("data/lake")
                .join(stage)
                .join(format!("{key}.parquet")),
        )
        .unwrap();
        rows.push(format!(
            "{label}\t{stage}\t{}\t{}",
            n["version"],
            t.fingerprint()
        ));
    }
    let text = format!("cpu\t{}\n{}\n", cpu_class(), rows.join("\n"));
    if std::env::var_os("SUSPLAB_REFRESH_GOLDEN").is_some() {
        std::fs::create_dir_all(golden_path.parent().unwrap()).unwrap();
        std::fs::write(&golden_path, &text).unwrap();
        return;
    }
    let golden = std::fs::read_to_string(&golden_path)
        .expect("tests/golden/quick_outputs.tsv (make golden)");
    let class = golden
        .lines()
        .next()
        .unwrap_or("")
        .trim_start_matches("cpu\t")
        .to_string();
    if class != cpu_class() {
        eprintln!(
            "stage digests were recorded on `{class}`, this CPU is `{}`: not compared",
            cpu_class()
        );
        return;
    }
    let old: std::collections::BTreeMap<&str, (&str, &str, &str)> = golden
        .lines()
        .skip(1)
        .filter_map(|l| {
            let f: Vec<&str> = l.split('\t').collect();
            (f.len() == 4).then(|| (f[0], (f[1], f[2], f[3])))
        })
        .collect();
    let mut problems = vec![];
    for r in &rows {
        let f: Vec<&str> = r.split('\t').collect();
        match old.get(f[0]) {
            None => problems.push(format!("{}: new node, not in the golden file (make golden)", f[0])),
            Some((_, v, d)) if *v == f[2] && *d != f[3] => problems.push(format!(
                "{}: the output of stage {} changed but its VERSION ({v}) did not: bump it, then `make golden`",
                f[0], f[1]
            )),
            Some((_, v, d)) if *v != f[2] && *d != f[3] => {
                problems.push(format!("{}: stage {} is now version {} (was {v}): record it with `make golden`", f[0], f[1], f[2]))
            }
            _ => {}
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    assert_eq!(
        old.len(),
        rows.len(),
        "nodes removed since the golden file (make golden)"
    );
}
