//! Golden values: every node of a small experiment per study, its decoded
//! values against the copy committed in `tests/golden/values/<study>.tsv`.
//!
//! What is compared, per node (its primary table and every side table):
//! the stage, the stage's `VERSION`, the row count, and per column its type,
//! a BLAKE3 digest of the values' bits and the values themselves — every
//! value when the table has at most [`ALL_ROWS`] rows, otherwise a summary
//! (count, sum, min, max, nine values at evenly spaced rows, and the sum of
//! `|x|` over each of [`BLOCKS`] blocks of rows), which moves when a value
//! moves by more than the tolerance times its block's sum.
//!
//! * On the CPU class the file was recorded on (first line), the digests
//!   must match: identical decoded values, bit for bit.
//! * On another class (the FFT and the frequency kernel pick SIMD code at
//!   run time, so the last bits may differ) every number must lie within
//!   [`RTOL`] relative (or [`ATOL`] absolute) of the recorded value, and
//!   labels, flags and row counts must be equal.
//!
//! A changed output whose stage kept its `VERSION` fails ("bump it"); a
//! deliberate change is recorded with `make golden` after the bump. The
//! values were first recorded from a build of `6494af3`, before the
//! scenario refactor (`SUSPLAB_GOLDEN_BIN=<that binary> make golden`).
//! `make golden-all` compares the full shipped experiments' published
//! tables against a build of another commit (`tests/golden/all.sh`).

use crate::support::*;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use susplab::table::{ColumnData, Table};

/// Tables up to this many rows are stored value by value.
const ALL_ROWS: usize = 200;
/// Across CPU classes: relative tolerance on every number.
const RTOL: f64 = 1e-6;
/// Across CPU classes: absolute tolerance, for values that are zero here.
const ATOL: f64 = 1e-12;
/// Strings longer than this (SVG, Markdown) are stored as length + digest.
const LONG_STR: usize = 120;

/// One recorded column.
#[derive(Debug, Clone, PartialEq)]
struct Col {
    ty: String,
    digest: String,
    /// `all` or `summary`.
    form: String,
    values: Vec<String>,
}

/// One recorded table (a node's primary output or one of its sides).
#[derive(Debug, Clone, PartialEq)]
struct Tab {
    stage: String,
    version: String,
    rows: usize,
    cols: BTreeMap<String, Col>,
}

fn f(x: f64) -> String {
    format!("{x:?}")
}

fn digest_f64(h: &mut blake3::Hasher, x: Option<f64>) {
    match x {
        Some(x) => {
            h.update(&[1]);
            h.update(&x.to_bits().to_le_bytes());
        }
        None => {
            h.update(&[0]);
        }
    }
}

/// The record of one decoded column.
fn record(data: &ColumnData) -> Col {
    let n = data.len();
    let mut h = blake3::Hasher::new();
    let picks: Vec<usize> = if n == 0 {
        vec![]
    } else {
        (0..9).map(|i| i * (n - 1) / 8).collect()
    };
    let (ty, all, summary): (&str, Vec<String>, Vec<String>) = match data {
        ColumnData::F64(v) => {
            let o: Vec<Option<f64>> = v.iter().map(|x| Some(*x)).collect();
            let (a, s) = numbers(&o, &picks, &mut h);
            ("f64", a, s)
        }
        ColumnData::OptF64(v) => {
            let (a, s) = numbers(v, &picks, &mut h);
            ("f64?", a, s)
        }
        ColumnData::I64(v) => {
            for x in v {
                h.update(&x.to_le_bytes());
            }
            let a: Vec<String> = v.iter().map(|x| x.to_string()).collect();
            let mut s = vec![
                v.len().to_string(),
                v.iter().map(|x| *x as i128).sum::<i128>().to_string(),
                v.iter().min().map_or("~".into(), |x| x.to_string()),
                v.iter().max().map_or("~".into(), |x| x.to_string()),
            ];
            s.extend(picks.iter().map(|&i| v[i].to_string()));
            ("i64", a, s)
        }
        ColumnData::Bool(v) => {
            for x in v {
                h.update(&[*x as u8]);
            }
            let a: Vec<String> = v.iter().map(|x| x.to_string()).collect();
            let mut s = vec![
                v.len().to_string(),
                v.iter().filter(|x| **x).count().to_string(),
            ];
            s.extend(picks.iter().map(|&i| v[i].to_string()));
            ("bool", a, s)
        }
        ColumnData::Str(v) => {
            for x in v {
                h.update(&(x.len() as u64).to_le_bytes());
                h.update(x.as_bytes());
            }
            let show = |x: &String| {
                if x.len() > LONG_STR {
                    format!(
                        "<{} bytes {}>",
                        x.len(),
                        &blake3::hash(x.as_bytes()).to_hex()[..16]
                    )
                } else {
                    serde_json::to_string(x).unwrap()
                }
            };
            let a: Vec<String> = v.iter().map(show).collect();
            let distinct: std::collections::BTreeSet<&String> = v.iter().collect();
            let mut s = vec![v.len().to_string(), distinct.len().to_string()];
            s.extend(picks.iter().map(|&i| show(&v[i])));
            ("str", a, s)
        }
    };
    let (form, values) = if n <= ALL_ROWS {
        ("all", all)
    } else {
        ("summary", summary)
    };
    Col {
        ty: ty.into(),
        digest: h.finalize().to_hex()[..32].to_string(),
        form: form.into(),
        values,
    }
}

/// Row blocks of a summarised column: each block's sum of `|x|` is stored,
/// so a change of one value moves its block's sum by as much (no
/// cancellation), relative to a block rather than the whole column.
const BLOCKS: usize = 32;

/// Every value, and the summary: count, nulls, non-finite values, sum,
/// min, max (over the finite values), the picked rows, then per block of
/// rows the sum of `|x|` over its finite values.
fn numbers(
    v: &[Option<f64>],
    picks: &[usize],
    h: &mut blake3::Hasher,
) -> (Vec<String>, Vec<String>) {
    for x in v {
        digest_f64(h, *x);
    }
    let show = |x: &Option<f64>| x.map_or("~".to_string(), f);
    let all = v.iter().map(show).collect();
    let finite = |x: &&Option<f64>| x.is_some_and(|x| x.is_finite());
    let fin: Vec<f64> = v.iter().filter(finite).flatten().copied().collect();
    let mut s = vec![
        v.len().to_string(),
        v.iter().filter(|x| x.is_none()).count().to_string(),
        v.iter()
            .flatten()
            .filter(|x| !x.is_finite())
            .count()
            .to_string(),
        f(fin.iter().sum()),
        f(fin.iter().copied().fold(f64::INFINITY, f64::min)),
        f(fin.iter().copied().fold(f64::NEG_INFINITY, f64::max)),
    ];
    s.extend(picks.iter().map(|&i| show(&v[i])));
    let n = v.len();
    for b in 0..BLOCKS.min(n) {
        let rows = &v[b * n / BLOCKS.min(n)..(b + 1) * n / BLOCKS.min(n)];
        s.push(f(rows
            .iter()
            .filter(finite)
            .flatten()
            .map(|x| x.abs())
            .sum()));
    }
    (all, s)
}

fn tab(stage: &str, version: &str, t: &Table) -> Tab {
    Tab {
        stage: stage.into(),
        version: version.into(),
        rows: t.num_rows(),
        cols: t
            .columns()
            .iter()
            .map(|c| (c.name.clone(), record(&c.data)))
            .collect(),
    }
}

/// Runs `tests/golden/experiments/<study>.yaml` in a scratch folder and
/// records every node's tables, keyed `<label>` (primary) and
/// `<label>#<side>` (side tables).
/// Every node's decoded tables (primary and side) of a golden study's run,
/// and the Parquet files its experiment folder publishes (paths relative to
/// `data/experiments/g_<study>/`).
fn observe(study: &str) -> (BTreeMap<String, Tab>, Vec<String>) {
    let dir = tempfile::tempdir().unwrap();
    let exp = repo().join(format!("tests/golden/experiments/{study}.yaml"));
    let data = dir.path().join("data");
    // `SUSPLAB_GOLDEN_BIN` runs another build (e.g. one of the commit the
    // values were first recorded from) instead of this one.
    let mut cmd = match std::env::var_os("SUSPLAB_GOLDEN_BIN") {
        Some(b) => Command::new(b),
        None => bin(),
    };
    // The events study reads the shipped profile in `experiments/`, outside
    // its own folder: allowed explicitly, as a user would.
    let o = cmd
        .current_dir(dir.path())
        .env("SUSPLAB_DATA_FILES", repo().join("experiments"))
        .args([
            "-q",
            "--data",
            data.to_str().unwrap(),
            "run",
            exp.to_str().unwrap(),
        ])
        .output()
        .expect("susplab runs");
    assert!(o.status.success(), "{study}: {}", stderr(&o));
    let name = format!("g_{study}");
    let manifest: Value = serde_json::from_slice(
        &std::fs::read(data.join(format!("experiments/{name}/manifest.json"))).unwrap(),
    )
    .unwrap();
    let mut out = BTreeMap::new();
    for (label, n) in manifest["nodes"].as_object().unwrap() {
        let stage = n["stage"].as_str().unwrap();
        let key = n["key"].as_str().unwrap();
        let version = n["version"].to_string();
        let dir = data.join("lake").join(stage);
        let primary = dir.join(format!("{key}.parquet"));
        let (t, _, _) = Lake::read_path(&primary).unwrap_or_else(|e| panic!("{label}: {e}"));
        out.insert(label.clone(), tab(stage, &version, &t));
        let prefix = format!("{key}.");
        let mut sides: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap()
            .flatten()
            .map(|e| e.path())
            .filter(|p| {
                let f = p.file_name().unwrap().to_string_lossy();
                f.starts_with(&prefix) && f.ends_with(".parquet") && *p != primary
            })
            .collect();
        sides.sort();
        for p in sides {
            let f = p.file_name().unwrap().to_string_lossy().to_string();
            let side = f[prefix.len()..].trim_end_matches(".parquet").to_string();
            let (t, _, _) = Lake::read_path(&p).unwrap_or_else(|e| panic!("{label}#{side}: {e}"));
            out.insert(format!("{label}#{side}"), tab(stage, &version, &t));
        }
    }
    let root = data.join(format!("experiments/{name}"));
    let published = files_below(&root, "parquet")
        .iter()
        .map(|p| {
            p.strip_prefix(&root)
                .unwrap()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    (out, published)
}

/// The file names `docs/outputs.md` gives each stage: its primary table's
/// (one or two forms, "`a` or `b`") and its side tables'.
fn documented_paths() -> BTreeMap<String, (Vec<String>, Vec<String>)> {
    let text = std::fs::read_to_string(repo().join("docs/outputs.md")).unwrap();
    let ticked = |s: &str| -> Vec<String> {
        s.split('`')
            .enumerate()
            .filter(|(i, _)| i % 2 == 1)
            .map(|(_, t)| t.to_string())
            .collect()
    };
    let mut out: BTreeMap<String, (Vec<String>, Vec<String>)> = BTreeMap::new();
    let mut stage = String::new();
    for line in text.lines() {
        if let Some(h) = line.strip_prefix("## `") {
            let (name, rest) = h.split_once('`').unwrap();
            stage = name.to_string();
            let files = rest
                .split_once(" — ")
                .map(|(_, f)| ticked(f))
                .unwrap_or_default();
            out.entry(stage.clone()).or_default().0.extend(files);
        } else if let Some(h) = line.strip_prefix("### side table ") {
            let files = h
                .split_once(" — ")
                .map(|(_, f)| ticked(f))
                .unwrap_or_default();
            out.entry(stage.clone()).or_default().1.extend(files);
        }
    }
    out
}

/// The promise of `docs/outputs.md` about file names, on one study's run:
/// every file the experiment folder publishes is named there for a stage
/// the run has, and every stage (and side table) the run wrote has a
/// documented name that exists.
fn misnamed_paths(observed: &BTreeMap<String, Tab>, published: &[String]) -> Vec<String> {
    let docs = documented_paths();
    let mut out = vec![];
    // A field sweep's named variants publish under `<sweep variant>/`.
    let forms = |f: &str| -> Vec<String> {
        let mut v = vec![f.to_string()];
        if let Some((_, rest)) = f.split_once('/') {
            v.push(rest.to_string());
        }
        v
    };
    let published: Vec<Vec<String>> = published.iter().map(|f| forms(f)).collect();
    let hit = |t: &str, f: &[String]| f.iter().any(|g| matches_template(t, g));
    let named = |templates: &[String]| -> bool {
        templates
            .iter()
            .any(|t| published.iter().any(|f| hit(t, f)))
    };
    let mut stages: BTreeMap<&str, bool> = BTreeMap::new();
    for (label, t) in observed {
        let side = label.contains('#');
        let e = stages.entry(t.stage.as_str()).or_default();
        *e |= side;
    }
    for (stage, has_sides) in &stages {
        let Some((primary, sides)) = docs.get(*stage) else {
            out.push(format!("stage {stage}: no section in docs/outputs.md"));
            continue;
        };
        if !named(primary) {
            out.push(format!(
                "stage {stage}: docs/outputs.md names {primary:?}, none of which the run published"
            ));
        }
        if *has_sides && !named(sides) {
            out.push(format!(
                "stage {stage}: docs/outputs.md names side tables {sides:?}, none of which the run published"
            ));
        }
    }
    for f in &published {
        let known = stages.keys().any(|s| {
            docs.get(*s)
                .is_some_and(|(p, sd)| p.iter().chain(sd).any(|t| hit(t, f)))
        });
        if !known {
            out.push(format!(
                "{}: published, but docs/outputs.md names no such file for the run's stages",
                f[0]
            ));
        }
    }
    out
}

fn render(cpu: &str, tabs: &BTreeMap<String, Tab>) -> String {
    let mut s = format!("cpu\t{cpu}\n");
    for (label, t) in tabs {
        let _ = writeln!(s, "node\t{label}\t{}\t{}\t{}", t.stage, t.version, t.rows);
        for (name, c) in &t.cols {
            let _ = writeln!(
                s,
                "col\t{label}\t{name}\t{}\t{}\t{}\t{}",
                c.ty,
                c.digest,
                c.form,
                c.values.join("\t")
            );
        }
    }
    s
}

fn parse(text: &str) -> (String, BTreeMap<String, Tab>) {
    let mut lines = text.lines();
    let cpu = lines
        .next()
        .unwrap_or("")
        .trim_start_matches("cpu\t")
        .to_string();
    let mut tabs: BTreeMap<String, Tab> = BTreeMap::new();
    for l in lines {
        let f: Vec<&str> = l.split('\t').collect();
        match f[0] {
            "node" => {
                tabs.insert(
                    f[1].into(),
                    Tab {
                        stage: f[2].into(),
                        version: f[3].into(),
                        rows: f[4].parse().unwrap(),
                        cols: BTreeMap::new(),
                    },
                );
            }
            "col" => {
                let c = Col {
                    ty: f[3].into(),
                    digest: f[4].into(),
                    form: f[5].into(),
                    values: f[6..]
                        .iter()
                        .map(|s| s.to_string())
                        .filter(|s| !s.is_empty())
                        .collect(),
                };
                tabs.get_mut(f[1]).unwrap().cols.insert(f[2].into(), c);
            }
            _ => panic!("golden file: unexpected line {l:?}"),
        }
    }
    (cpu, tabs)
}

/// Whether two recorded values agree across CPU classes.
fn close(a: &str, b: &str) -> bool {
    if a == b {
        return true;
    }
    match (a.parse::<f64>(), b.parse::<f64>()) {
        (Ok(x), Ok(y)) if !x.is_nan() && !y.is_nan() => {
            x == y || (x - y).abs() <= RTOL * x.abs().max(y.abs()) + ATOL
        }
        _ => false,
    }
}

/// The differences between a recorded and an observed table; `exact`
/// compares digests (same CPU class), else values within tolerance.
fn differences(old: &Tab, new: &Tab, exact: bool) -> Vec<String> {
    let mut d = vec![];
    if old.rows != new.rows {
        d.push(format!("{} rows, was {}", new.rows, old.rows));
    }
    for (name, c) in &new.cols {
        let Some(o) = old.cols.get(name) else {
            d.push(format!("new column `{name}`"));
            continue;
        };
        if o.ty != c.ty {
            d.push(format!("`{name}` is {}, was {}", c.ty, o.ty));
        } else if exact {
            if o.digest != c.digest {
                let at = o.values.iter().zip(&c.values).position(|(a, b)| a != b);
                d.push(match at {
                    Some(i) => format!(
                        "`{name}` ({}) [{i}]: {} (was {})",
                        c.form, c.values[i], o.values[i]
                    ),
                    None => format!("`{name}`: values changed (digest)"),
                });
            }
        } else if o.values.len() != c.values.len()
            || o.values.iter().zip(&c.values).any(|(a, b)| !close(a, b))
        {
            let i = o
                .values
                .iter()
                .zip(&c.values)
                .position(|(a, b)| !close(a, b))
                .unwrap_or(0);
            d.push(format!(
                "`{name}` ({}) [{i}]: {} (was {}), beyond {RTOL:e} relative",
                c.form,
                c.values.get(i).map_or("-", |s| s.as_str()),
                o.values.get(i).map_or("-", |s| s.as_str())
            ));
        }
    }
    for name in old.cols.keys() {
        if !new.cols.contains_key(name) {
            d.push(format!("column `{name}` is gone"));
        }
    }
    d
}

/// Every column a node writes, in its primary table and its side tables, is documented for its stage
/// (`STAGES[..].columns`, from which `docs/outputs.md` is generated) with
/// a unit: the promise of `docs/outputs.md`, checked on every study.
fn undocumented_columns(observed: &BTreeMap<String, Tab>) -> Vec<String> {
    let mut out = vec![];
    for (label, t) in observed {
        let (label, side) = match label.split_once('#') {
            Some((l, s)) => (l, Some(s)),
            None => (label.as_str(), None),
        };
        let Some(stage) = susplab::nodes::STAGES.iter().find(|s| s.name == t.stage) else {
            out.push(format!(
                "{label}: stage {} is not in the dispatch table",
                t.stage
            ));
            continue;
        };
        // `variants` stacks another stage's table (`variants/<stage>`):
        // its columns are that stage's too.
        let stacked = (t.stage == "variants")
            .then(|| label.strip_prefix("variants/"))
            .flatten()
            .and_then(|s| susplab::nodes::STAGES.iter().find(|e| e.name == s));
        let documented: Vec<&(&str, &str)> = match side {
            None => stage
                .columns
                .iter()
                .chain(stacked.into_iter().flat_map(|e| e.columns.iter()))
                .collect(),
            Some(side) => match stage
                .side_tables
                .iter()
                .find(|t| t.side.trim_end_matches(".parquet") == side)
            {
                Some(t) => t.columns.iter().collect(),
                None => {
                    out.push(format!(
                        "{label}: side table `{side}` of stage {} is not declared in its SIDE_TABLES",
                        t.stage
                    ));
                    continue;
                }
            },
        };
        for c in t.cols.keys() {
            match documented.iter().find(|(n, _)| matches_template(n, c)) {
                None => out.push(format!(
                    "{label}: column `{c}` of stage {} is not documented",
                    t.stage
                )),
                Some((_, u)) if u.trim().is_empty() => out.push(format!(
                    "{label}: column `{c}` of stage {} has no unit",
                    t.stage
                )),
                Some(_) => {}
            }
        }
    }
    out
}

/// Whether column `c` is named by `doc`, where each `<…>` in `doc` stands
/// for any non-empty text (`<controller>__<signal>` names
/// `add__sprung_accel`).
fn matches_template(doc: &str, c: &str) -> bool {
    // Literal pieces between placeholders, in order.
    let mut pieces = vec![];
    let mut rest = doc;
    let mut leading = true;
    loop {
        match rest.find('<') {
            Some(i) => {
                pieces.push((rest[..i].to_string(), leading));
                let Some(j) = rest[i..].find('>') else {
                    return doc == c;
                };
                rest = &rest[i + j + 1..];
                leading = false;
            }
            None => {
                pieces.push((rest.to_string(), leading));
                break;
            }
        }
    }
    if pieces.len() == 1 {
        return doc == c;
    }
    // Greedy left-to-right match with a non-empty gap per placeholder.
    let mut at = 0usize;
    let last = pieces.len() - 1;
    for (k, (lit, first)) in pieces.iter().enumerate() {
        if *first {
            if !c.starts_with(lit.as_str()) {
                return false;
            }
            at = lit.len();
        } else if k == last {
            return c.len() > at && c[at + 1..].ends_with(lit.as_str()) && c.len() - lit.len() > at;
        } else {
            match c.get(at + 1..).and_then(|r| r.find(lit.as_str())) {
                Some(i) => at = at + 1 + i + lit.len(),
                None => return false,
            }
        }
    }
    true
}

fn check(study: &str) {
    let path = repo().join(format!("tests/golden/values/{study}.tsv"));
    let (observed, published) = observe(study);
    let undocumented = undocumented_columns(&observed);
    assert!(
        undocumented.is_empty(),
        "golden {study}: columns missing from docs/outputs.md:\n{}",
        undocumented.join("\n")
    );
    let misnamed = misnamed_paths(&observed, &published);
    assert!(
        misnamed.is_empty(),
        "golden {study}: file names in docs/outputs.md:\n{}",
        misnamed.join("\n")
    );
    let cpu = cpu_class();
    if std::env::var_os("SUSPLAB_REFRESH_GOLDEN").is_some() {
        // Say what the refresh moves: stage versions, and values.
        if let Ok(text) = std::fs::read_to_string(&path) {
            let (class, golden) = parse(&text);
            for (label, new) in &observed {
                match golden.get(label) {
                    None => eprintln!("golden {study}: {label}: new node (stage {})", new.stage),
                    Some(old) => {
                        let moved = !differences(old, new, class == cpu).is_empty();
                        if old.version != new.version {
                            eprintln!(
                                "golden {study}: {label}: stage {} version {} -> {}{}",
                                new.stage,
                                old.version,
                                new.version,
                                if moved {
                                    ", values moved"
                                } else {
                                    ", values kept"
                                }
                            );
                        } else if moved {
                            eprintln!(
                                "golden {study}: {label}: values moved, stage {} kept version {}",
                                new.stage, new.version
                            );
                        }
                    }
                }
            }
            for label in golden.keys().filter(|l| !observed.contains_key(*l)) {
                eprintln!("golden {study}: {label}: node gone");
            }
        }
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, render(&cpu, &observed)).unwrap();
        eprintln!("golden: recorded {}", path.display());
        return;
    }
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (record it with `make golden`)", path.display()));
    let (class, golden) = parse(&text);
    let exact = class == cpu;
    if !exact {
        eprintln!(
            "golden {study}: recorded on `{class}`, this CPU is `{cpu}`: values compared within {RTOL:e} relative"
        );
    }
    let mut problems = vec![];
    for (label, new) in &observed {
        let Some(old) = golden.get(label) else {
            problems.push(format!(
                "{label}: new node, not in the golden file (make golden)"
            ));
            continue;
        };
        let d = differences(old, new, exact);
        if d.is_empty() {
            continue;
        }
        let why = if old.version == new.version {
            format!(
                "the output of stage {} changed but its VERSION ({}) did not: bump it, then `make golden`",
                new.stage, new.version
            )
        } else {
            format!(
                "stage {} is now version {} (was {}): record it with `make golden`",
                new.stage, new.version, old.version
            )
        };
        problems.push(format!("{label}: {why}\n    {}", d.join("\n    ")));
    }
    for label in golden.keys() {
        if !observed.contains_key(label) {
            problems.push(format!("{label}: node gone since the golden file"));
        }
    }
    assert!(
        problems.is_empty(),
        "golden {study} ({}):\n{}",
        path.display(),
        problems.join("\n")
    );
}

macro_rules! golden {
    ($($study:ident),* $(,)?) => {
        $(
            #[test]
            fn $study() {
                check(stringify!($study));
            }
        )*
    };
}

golden!(
    thesis,
    controllers,
    controllers_reference,
    pneumatic,
    heavy_vehicle,
    half_car,
    full_car,
    full_car_laws,
    real_damper,
    full_car_corner,
    events_hardware,
    estimation,
    robust,
    events,
    range_study,
);

/// Documented column templates: `<…>` stands for any non-empty text.
#[test]
fn column_templates_match() {
    assert!(matches_template(
        "<controller>__<signal>",
        "add__sprung_accel"
    ));
    assert!(matches_template("<controller>__design", "sky__design"));
    assert!(!matches_template("<controller>__design", "__design"));
    assert!(matches_template("road_<wheel>_m", "road_LF_m"));
    assert!(!matches_template("road_<wheel>_m", "road__m"));
    assert!(!matches_template("road_<wheel>_m", "road_LF_x"));
    assert!(matches_template("time_s", "time_s"));
    assert!(!matches_template("time_s", "time"));
}

/// The comparison itself: a moved value is caught exactly on one class and
/// beyond the tolerance on another, and a move inside the tolerance is
/// accepted only across classes.
#[test]
fn golden_comparison_catches_a_moved_value() {
    let t = |x: f64| {
        let t = Table::builder()
            .with_f64("v", vec![1.0, x, 3.0])
            .with_str("s", ["a", "b", "c"].into_iter().map(String::from))
            .build()
            .unwrap();
        tab("s", "1", &t)
    };
    let base = t(2.0);
    assert!(differences(&base, &t(2.0), true).is_empty());
    let nudged = t(2.0 * (1.0 + 1e-9));
    assert_eq!(differences(&base, &nudged, true).len(), 1);
    assert!(differences(&base, &nudged, false).is_empty());
    let moved = t(2.0 * (1.0 + 1e-5));
    assert_eq!(differences(&base, &moved, false).len(), 1);
    // A round trip through the file keeps every record.
    let mut m = BTreeMap::new();
    m.insert("n".to_string(), moved.clone());
    let (cpu, back) = parse(&render("class", &m));
    assert_eq!(cpu, "class");
    assert_eq!(back["n"], moved);
    // Large tables are summarised, and a moved value still moves the summary.
    let big = |x: f64| {
        let mut v: Vec<f64> = (0..1000).map(|i| i as f64).collect();
        v[500] = x;
        tab(
            "s",
            "1",
            &Table::builder().with_f64("v", v).build().unwrap(),
        )
    };
    assert_eq!(big(500.0).cols["v"].form, "summary");
    assert_eq!(differences(&big(500.0), &big(500.1), false).len(), 1);
}
