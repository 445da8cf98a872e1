//! The code's own structure: import cycles between the top-level modules of
//! each crate, and the counts of plants, controller interfaces and
//! simulation loops in `stages`.

use crate::support::*;
use std::collections::{BTreeMap, BTreeSet};

type Graph = BTreeMap<String, BTreeSet<String>>;

/// A source text without its test code and comments: a `#[cfg(test)]`
/// statement (`use …;`, `mod x;`) is left out, and a `#[cfg(test)] mod x
/// { … }` block with everything after it (test modules close their
/// files); lines that are comments are dropped.
fn production_code(text: &str) -> String {
    let mut kept = String::new();
    let mut rest = text;
    while let Some(i) = rest.find("#[cfg(test)]") {
        kept.push_str(&rest[..i]);
        let after = &rest[i + 12..];
        let stmt = after.trim_start();
        let head = stmt.split(['{', ';']).next().unwrap_or("");
        let is_block = stmt[head.len()..].starts_with('{');
        if is_block && head.contains("mod ") {
            rest = "";
            break;
        }
        rest = match (is_block, after.find(';')) {
            (false, Some(j)) => &after[j + 1..],
            _ => after,
        };
    }
    kept.push_str(rest);
    kept.lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The top-level modules `crate::x` named by one source text, outside
/// comments and `#[cfg(test)]` code: `crate::x::…` and every name of a
/// group `crate::{x, y::z, …}`.
fn named_modules(text: &str) -> BTreeSet<String> {
    let code = production_code(text);
    let ident = |s: &str| -> String {
        s.trim_start()
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect()
    };
    let mut out = BTreeSet::new();
    for (i, _) in code.match_indices("crate::") {
        let rest = &code[i + 7..];
        if let Some(group) = rest.strip_prefix('{') {
            // Names at depth 0 of the group.
            let mut depth = 0usize;
            let mut start = 0usize;
            for (j, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => {
                        out.insert(ident(&group[start..j]));
                        break;
                    }
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        out.insert(ident(&group[start..j]));
                        start = j + 1;
                    }
                    _ => {}
                }
            }
        } else {
            out.insert(ident(rest));
        }
    }
    out.remove("");
    out
}

/// The files (and folders) of modules declared `#[cfg(test)] mod x;` in
/// the file `f`: test code, outside the graph.
fn test_only_children(f: &Path, text: &str) -> Vec<PathBuf> {
    let stem = f.file_stem().unwrap().to_string_lossy();
    let dir = if stem == "lib" || stem == "main" || stem == "mod" {
        f.parent().unwrap().to_path_buf()
    } else {
        f.with_extension("")
    };
    let mut out = vec![];
    let mut rest = text;
    while let Some(i) = rest.find("#[cfg(test)]") {
        rest = &rest[i + 12..];
        let decl = rest.trim_start();
        let decl = decl.strip_prefix("pub ").unwrap_or(decl);
        if let Some(m) = decl.strip_prefix("mod ") {
            let name: String = m
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            if m[name.len()..].trim_start().starts_with(';') {
                out.push(dir.join(format!("{name}.rs")));
                out.push(dir.join(&name));
            }
        }
    }
    out
}

/// The graph of a crate's top-level modules (`src/x.rs`, `src/x/…`), an
/// edge `x → y` where a file of `x` names `crate::y`; test-only module
/// files are left out.
fn module_graph(src: &Path) -> Graph {
    let mut edges = Graph::new();
    for (rel, text) in production_files(src) {
        let module = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy()
            .trim_end_matches(".rs")
            .to_string();
        if module == "lib" || module == "main" {
            continue;
        }
        let named = named_modules(&text);
        let out = edges.entry(module.clone()).or_default();
        out.extend(named.into_iter().filter(|n| *n != module));
    }
    edges
}

/// Every source file below `src` that is not a test-only module, with its
/// path relative to `src` and its full text, sorted by path.
fn production_files(src: &Path) -> Vec<(PathBuf, String)> {
    let files = files_below(src, "rs");
    let texts: Vec<(PathBuf, String)> = files
        .into_iter()
        .map(|p| {
            let t = std::fs::read_to_string(&p).unwrap();
            (p, t)
        })
        .collect();
    let test_only: Vec<PathBuf> = texts
        .iter()
        .flat_map(|(p, t)| test_only_children(p, t))
        .collect();
    let mut out: Vec<(PathBuf, String)> = texts
        .into_iter()
        .filter(|(p, _)| !test_only.iter().any(|t| p.starts_with(t)))
        .map(|(p, t)| (p.strip_prefix(src).unwrap().to_path_buf(), t))
        .collect();
    out.sort();
    out
}

/// Every cycle's modules, as the strongly connected components with more
/// than one module (Tarjan's algorithm), each sorted.
fn cycles(g: &Graph) -> Vec<Vec<String>> {
    struct T<'a> {
        g: &'a Graph,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        on: BTreeSet<&'a str>,
        out: Vec<Vec<String>>,
    }
    fn strong<'a>(t: &mut T<'a>, v: &'a str) {
        let i = t.index.len();
        t.index.insert(v, i);
        t.low.insert(v, i);
        t.stack.push(v);
        t.on.insert(v);
        for w in t.g.get(v).into_iter().flatten() {
            let w = w.as_str();
            if !t.g.contains_key(w) {
                continue;
            }
            if !t.index.contains_key(w) {
                strong(t, w);
                let lw = t.low[w];
                let lv = t.low.get_mut(v).unwrap();
                *lv = (*lv).min(lw);
            } else if t.on.contains(w) {
                let iw = t.index[w];
                let lv = t.low.get_mut(v).unwrap();
                *lv = (*lv).min(iw);
            }
        }
        if t.low[v] == t.index[v] {
            let mut c = vec![];
            while let Some(w) = t.stack.pop() {
                t.on.remove(w);
                c.push(w.to_string());
                if w == v {
                    break;
                }
            }
            if c.len() > 1 {
                c.sort();
                t.out.push(c);
            }
        }
    }
    let mut t = T {
        g,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: vec![],
        on: BTreeSet::new(),
        out: vec![],
    };
    for v in g.keys() {
        if !t.index.contains_key(v.as_str()) {
            strong(&mut t, v);
        }
    }
    t.out.sort();
    t.out
}

/// Fails on any cycle of `crate_dir`'s top-level modules that is not in
/// `known` (each a sorted module list), and on a known one that is gone
/// (so the list shrinks as cycles are removed).
fn assert_cycles(crate_dir: &str, known: &[&[&str]]) {
    let g = module_graph(&repo().join(crate_dir).join("src"));
    assert!(g.len() > 10, "{crate_dir}: too few modules read: {g:?}");
    let found = cycles(&g);
    let known: Vec<Vec<String>> = known
        .iter()
        .map(|c| c.iter().map(|s| s.to_string()).collect())
        .collect();
    let new: Vec<_> = found.iter().filter(|c| !known.contains(c)).collect();
    let gone: Vec<_> = known.iter().filter(|c| !found.contains(c)).collect();
    assert!(
        new.is_empty(),
        "{crate_dir}: import cycle(s) between modules: {}",
        new.iter()
            .map(|c| c.join(" ↔ "))
            .collect::<Vec<_>>()
            .join("; ")
    );
    assert!(
        gone.is_empty(),
        "{crate_dir}: known cycle(s) no longer there, remove them from the list: {gone:?}"
    );
}

/// The engine's module graph has no cycle: `stage` ← `dag` ← `nodes` ←
/// `exec` ← `cli`, with leaves below (module doc of `lib.rs`).
#[test]
fn pipeline_modules_import_no_cycle() {
    assert_cycles("pipeline", &[]);
}

/// The domain's module graph has no cycle (the closed loop, the laws and
/// the hardware were one, until the laws' readings moved to `hardware` and
/// the dispatch to `closed_loop::run_any`).
#[test]
fn stages_modules_import_no_cycle() {
    assert_cycles("stages", &[]);
}

/// The guard itself: a group import is read, and a cycle through it found.
#[test]
fn the_cycle_guard_sees_group_imports() {
    let n = named_modules(
        "#[cfg(test)]\nuse crate::t;\nuse crate::{a::B, c, d::{e, f}};\n// crate::z\nfn x() { crate::g::h(); }\n#[cfg(test)]\nmod tests {\n    use crate::u;\n}\n",
    );
    assert_eq!(
        n,
        ["a", "c", "d", "g"].iter().map(|s| s.to_string()).collect()
    );
    let mut g = Graph::new();
    for (a, b) in [("a", "b"), ("b", "c"), ("c", "a"), ("c", "d"), ("d", "e")] {
        g.entry(a.into()).or_default().insert(b.into());
        g.entry(b.into()).or_default();
    }
    assert_eq!(
        cycles(&g),
        vec![vec!["a".to_string(), "b".into(), "c".into()]]
    );
}

/// `file::fn` of the function enclosing byte `at` of `code` (the last
/// `fn name` before it).
fn enclosing_fn(file: &Path, code: &str, at: usize) -> String {
    let before = &code[..at];
    let name = before
        .rfind("fn ")
        .map(|i| {
            before[i + 3..]
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect::<String>()
        })
        .unwrap_or_default();
    let f = file.to_string_lossy().trim_end_matches(".rs").to_string();
    format!("{f}::{name}")
}

/// The scenario refactor's counts in `stages` (production code), printed
/// and held as a ratchet: each list is what the code has today, so a new
/// plant model passes only if it implements `Plant`, a new controller
/// interface, simulation loop or copy of the Appendix C machine fails the
/// test, and one removed must be removed from its list too (the target is
/// one controller trait and one loop plus the lock-step pair).
///
/// - **Plants**: the types that implement `Plant`, and the multi-corner
///   models (`CornerModel`) the car plant is built on; every model of the
///   project must be among them.
/// - **Controller traits**: traits with a method that turns readings into
///   a command or a state (`fn command(`, `fn decide(`, `fn update(`).
/// - **Simulation loops**: functions that read the road at the next sample
///   (`elevation[k + 1]`, `r[n + 1]`) to step a vehicle.
/// - **Appendix C**: the state machine's body (the window of counts against
///   the thresholds) is `LookupTable::push` alone; the estimators' second
///   implementation is test-only.
#[test]
fn scenario_counts() {
    let src = repo().join("stages/src");
    let files: Vec<(PathBuf, String)> = production_files(&src)
        .into_iter()
        .map(|(p, t)| (p, production_code(&t)))
        .collect();
    let squash = |t: &str| t.split_whitespace().collect::<Vec<_>>().join(" ");
    let implementors = |trait_name: &str| -> BTreeSet<String> {
        let mut out = BTreeSet::new();
        for (_, code) in &files {
            let code = squash(code);
            let pat = format!(" {trait_name} for ");
            for (i, _) in code.match_indices(&pat) {
                let head = &code[..i];
                let start = head.rfind("impl").unwrap_or(0);
                if head[start..].contains(['{', ';']) {
                    continue;
                }
                let ty: String = code[i + pat.len()..]
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect();
                out.insert(ty);
            }
        }
        out
    };
    let plants = implementors("Plant");
    let corner_models = implementors("CornerModel<4, 2>")
        .into_iter()
        .chain(implementors("CornerModel<7, 4>"))
        .collect::<BTreeSet<_>>();
    let mut traits = BTreeSet::new();
    for (file, code) in &files {
        for (i, _) in code.match_indices("pub trait ") {
            let name: String = code[i + 10..]
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            let body = &code[i..];
            let body = &body[..body.find("\n}").unwrap_or(body.len())];
            if ["fn command(", "fn command_all(", "fn decide(", "fn update("]
                .iter()
                .any(|m| body.contains(m))
            {
                traits.insert(format!(
                    "{}::{name}",
                    file.to_string_lossy().trim_end_matches(".rs")
                ));
            }
        }
    }
    let mut loops = BTreeSet::new();
    for (file, code) in &files {
        for pat in [
            "elevation[k + 1]",
            "elevation[n + 1]",
            "r[n + 1]",
            "r[k + 1]",
            "][n + 1]",
            "][k + 1]",
        ] {
            for (i, _) in code.match_indices(pat) {
                loops.insert(enclosing_fn(file, code, i));
            }
        }
    }
    let machines: Vec<String> = files
        .iter()
        .filter(|(_, c)| c.contains("count_rule") && c.contains("deadband") && c.contains("window"))
        .filter(|(_, c)| c.contains("fn push("))
        .map(|(f, _)| f.to_string_lossy().to_string())
        .collect();
    eprintln!(
        "plants ({}): {plants:?}; car models: {corner_models:?}",
        plants.len()
    );
    eprintln!("controller traits ({}): {traits:?}", traits.len());
    eprintln!("simulation loops ({}): {loops:?}", loops.len());
    eprintln!(
        "Appendix C state machines ({}): {machines:?}",
        machines.len()
    );
    let set = |v: &[&str]| {
        v.iter()
            .map(|s| s.to_string())
            .collect::<BTreeSet<String>>()
    };
    assert_eq!(
        plants,
        set(&[
            "CarPlant",
            "MrQuarterPlant",
            "NonlinearQuarterPlant",
            "PneumaticPlant",
            "QuarterCarPlant"
        ]),
        "plants"
    );
    assert_eq!(corner_models, set(&["FullCar", "HalfCar"]), "car models");
    assert_eq!(
        traits,
        set(&KNOWN_CONTROLLER_TRAITS),
        "controller traits: a new one, or one gone (then shrink the list)"
    );
    assert_eq!(
        loops,
        set(&KNOWN_LOOPS),
        "simulation loops: a new one, or one gone (then shrink the list)"
    );
    assert_eq!(machines, vec!["controller.rs".to_string()], "Appendix C");
}

/// The controller interfaces `stages` has today (target: one, `Law`):
/// `Law` (every controller of the quarter car, the thesis' lookup table
/// with its stiffness lag and the estimator-driven table among them),
/// `CornerLaws` (how the one loop reaches the commands of a plant's `C`
/// corners: every `Law` is a one-corner `CornerLaws` by a blanket impl;
/// the car adapters — one law per corner, the lookup table classifying
/// once — and the half car's rear preview law implement it) and
/// `RoadEstimator` (a roughness estimate per sample, which `EstimatorLaw`
/// turns into a command: an estimator the heuristic counts, not a
/// controller interface). The lookup table is a type with its own methods
/// (`controller::LookupTable`), no longer behind a trait of one
/// implementation.
const KNOWN_CONTROLLER_TRAITS: [&str; 3] = [
    "closed_loop::CornerLaws",
    "estimators/mod::RoadEstimator",
    "laws/mod::Law",
];
/// The simulation loops `stages` has today (target: one loop and the
/// lock-step pair): one, the step of `closed_loop::Stepper` (its sample
/// and its step), generic over a plant of `C` corners (`CornerPlant`:
/// the linear and the pneumatic quarter car as one corner, the half and
/// full car) and the laws of those corners (`CornerLaws`). Its drivers
/// (`closed_loop::run`, `run_observed`, the lock-step pair `run_pair` of
/// the thesis, and the cars' `vehicles::corners::run`, with
/// `run_passive` for the passive half and full car) only iterate it.
const KNOWN_LOOPS: [&str; 1] = ["closed_loop::step"];
