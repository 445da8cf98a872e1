//! What `plan` prints: one line per stage (nodes, cached, to run and the
//! commonest reason), the sharing of a field sweep's variants, and the
//! node-by-node difference between two experiments (`plan --against`).
//! The per-node listing with keys and inputs is `plan --verbose`.

use crate::dag::Dag;
use crate::exec::Status;
use serde_json::Value;
use std::collections::BTreeMap;

/// The reason a stale node gives first, cut to its kind ("new node",
/// "parameters changed", …): the part before the first `:`.
fn reason_kind(why: &[String]) -> String {
    why.first()
        .map(|w| w.split(':').next().unwrap_or(w).trim().to_string())
        .unwrap_or_default()
}

/// `plan`'s default output (module doc).
pub fn summary(name: &str, dag: &Dag, status: &[Status]) -> Vec<String> {
    let stale = status
        .iter()
        .filter(|s| matches!(s, Status::Stale(_)))
        .count();
    let w = dag.work();
    let mut out = vec![
        format!(
            "experiment {name}: {} nodes, {} cached, {stale} to run",
            dag.nodes.len(),
            dag.nodes.len() - stale
        ),
        format!(
            "  work: {:.1} h simulated, {:.3e} objective evaluations (limits: `limits:`)",
            w.simulated_s / 3600.0,
            w.evaluations
        ),
    ];
    // Stages in DAG order, with counts and reasons.
    let mut order: Vec<&str> = vec![];
    let mut rows: BTreeMap<&str, (usize, usize, BTreeMap<String, usize>)> = BTreeMap::new();
    for (n, s) in dag.nodes.iter().zip(status) {
        let name = n.stage.name;
        if !rows.contains_key(name) {
            order.push(name);
        }
        let r = rows.entry(name).or_default();
        r.0 += 1;
        match s {
            Status::Cached => r.1 += 1,
            Status::Stale(why) => *r.2.entry(reason_kind(why)).or_default() += 1,
        }
    }
    let width = order.iter().map(|s| s.len()).max().unwrap_or(5).max(5);
    out.push(format!(
        "  {:<width$} {:>6} {:>7} {:>7}  why they run",
        "stage", "nodes", "cached", "to run"
    ));
    for st in order {
        let (n, cached, why) = &rows[st];
        let reasons: Vec<String> = why.iter().map(|(w, c)| format!("{c} {w}")).collect();
        out.push(format!(
            "  {st:<width$} {n:>6} {cached:>7} {:>7}  {}",
            n - cached,
            reasons.join("; ")
        ));
    }
    if !dag.views.is_empty() {
        let mut uses = vec![0usize; dag.nodes.len()];
        for v in &dag.views {
            for (i, _) in &v.nodes {
                uses[*i] += 1;
            }
        }
        let all = uses.iter().filter(|&&u| u == dag.views.len()).count();
        let some = uses
            .iter()
            .filter(|&&u| u > 1 && u < dag.views.len())
            .count();
        let own: usize = dag.views.iter().map(|v| v.nodes.len()).sum();
        out.push(format!(
            "  {} variants (sweep.fields) would be {own} nodes on their own: {all} are shared by every variant, {some} by some; each variant's results are in its folder: {}",
            dag.views.len(),
            dag.views
                .iter()
                .map(|v| v.dir.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    out.push("  (every node with its key, inputs and reasons: plan --verbose)".into());
    out
}

/// The leaf paths where two JSON values differ (`a.b[2]`), at most `cap`.
fn diff_paths(a: &Value, b: &Value, at: String, out: &mut Vec<String>, cap: usize) {
    if out.len() >= cap || a == b {
        return;
    }
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
            keys.sort();
            keys.dedup();
            for k in keys {
                let p = if at.is_empty() {
                    k.clone()
                } else {
                    format!("{at}.{k}")
                };
                diff_paths(
                    x.get(k).unwrap_or(&Value::Null),
                    y.get(k).unwrap_or(&Value::Null),
                    p,
                    out,
                    cap,
                );
            }
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            for (i, (u, v)) in x.iter().zip(y).enumerate() {
                diff_paths(u, v, format!("{at}[{i}]"), out, cap);
            }
        }
        _ => out.push(format!("{at}: {} → {}", short(b), short(a))),
    }
}

fn short(v: &Value) -> String {
    let t = v.to_string();
    if t.chars().count() > 40 {
        format!("{}…", t.chars().take(40).collect::<String>())
    } else {
        t
    }
}

/// `plan --against`: per node label, whether it is the same node in both
/// experiments, and if not what differs: its parameters (the paths that
/// changed, other → this), its inputs (which roles), or that only one of
/// them has it. Ends with a per-stage count.
pub fn against(name: &str, dag: &Dag, other_name: &str, other: &Dag) -> Vec<String> {
    let theirs: BTreeMap<&str, usize> = other
        .nodes
        .iter()
        .enumerate()
        .map(|(i, n)| (n.label.as_str(), i))
        .collect();
    let mine: BTreeMap<&str, usize> = dag
        .nodes
        .iter()
        .enumerate()
        .map(|(i, n)| (n.label.as_str(), i))
        .collect();
    let mut lines = vec![format!("{name} against {other_name}:")];
    let mut counts: BTreeMap<&str, [usize; 4]> = BTreeMap::new();
    for n in &dag.nodes {
        let c = counts.entry(n.stage.name).or_default();
        let Some(&j) = theirs.get(n.label.as_str()) else {
            c[3] += 1;
            lines.push(format!("  only here   {}", n.label));
            continue;
        };
        let o = &other.nodes[j];
        if o.key == n.key {
            c[0] += 1;
            continue;
        }
        let mut what = vec![];
        diff_paths(&n.params, &o.params, String::new(), &mut what, 4);
        if what.is_empty() {
            let roles: Vec<&str> = n
                .inputs
                .iter()
                .zip(&o.inputs)
                .filter(|((_, a), (_, b))| dag.nodes[*a].key != other.nodes[*b].key)
                .map(|((r, _), _)| r.as_str())
                .collect();
            c[2] += 1;
            lines.push(format!(
                "  inputs      {}: {}",
                n.label,
                if roles.is_empty() {
                    "stage version or input list".to_string()
                } else {
                    roles.join(", ")
                }
            ));
        } else {
            c[1] += 1;
            lines.push(format!("  parameters  {}: {}", n.label, what.join("; ")));
        }
    }
    for o in &other.nodes {
        if !mine.contains_key(o.label.as_str()) {
            lines.push(format!("  only there  {}", o.label));
        }
    }
    lines.push("  per stage: same / parameters differ / an input differs / only here".into());
    for (st, [same, p, i, only]) in counts {
        lines.push(format!("    {st}: {same} / {p} / {i} / {only}"));
    }
    lines
}
