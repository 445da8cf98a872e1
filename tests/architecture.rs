//! The code's own structure: import cycles between the top-level modules of
//! each crate.

use crate::support::*;
use std::collections::{BTreeMap, BTreeSet};

type Graph = BTreeMap<String, BTreeSet<String>>;

/// The top-level modules `crate::x` named by one source text, outside
/// comments and `#[cfg(test)]` code: `crate::x::…` and every name of a
/// group `crate::{x, y::z, …}`.
fn named_modules(text: &str) -> BTreeSet<String> {
    // Test code: a `#[cfg(test)]` statement (`use …;`, `mod x;`) is left
    // out, and a `#[cfg(test)] mod x { … }` block with everything after it
    // (test modules close their files).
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
    let code: String = kept
        .lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n");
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
    let mut files = vec![];
    let mut stack = vec![src.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                files.push(p);
            }
        }
    }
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
    let mut edges = Graph::new();
    for (p, text) in &texts {
        if test_only.iter().any(|t| p.starts_with(t)) {
            continue;
        }
        let rel = p.strip_prefix(src).unwrap();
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
        let named = named_modules(text);
        let out = edges.entry(module.clone()).or_default();
        out.extend(named.into_iter().filter(|n| *n != module));
    }
    edges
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
