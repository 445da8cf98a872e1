//! `html`: `report.html`, one self-contained page per experiment, readable
//! offline: the resolved experiment as YAML, the DAG by stage, every table of
//! `tables.md` (converted from the `report` stage's Markdown, so the tables
//! are laid out in one place only) with the thesis' published values
//! marked, the figures inlined as SVG (read from the `figures` and `record`
//! nodes' side outputs), the departures from the thesis, relative links to
//! every Parquet table and recording, and provenance. No network, no font
//! or script from elsewhere; a few lines of inline script sort a table by a
//! clicked column.
//!
//! A presentation stage. What a run found cached is not on the page: it is
//! a fact of one run, not of the inputs, and would make the page differ
//! between two runs of the same experiment (`susplab plan` says it for the
//! current lake). The version and commit printed are those of the binary
//! that rendered the page.

use super::record::Record;
use crate::dag::{DagBuilder, Stage};
use crate::experiment::{Experiment, ThresholdSource};
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress, Side, tagged};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::select::Rule;
use stages::thresholds::Placement;
use std::fmt::Write;

/// The stage.
pub struct Html;

/// One stage of the DAG as the page summarises it.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StageCount {
    /// Stage name.
    pub stage: String,
    /// `compute` or `presentation`.
    pub kind: String,
    /// What it computes.
    pub about: String,
    /// Its nodes in this experiment.
    pub nodes: usize,
}

/// One node: its key and the files it is published as.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NodeFiles {
    /// Node label.
    pub label: String,
    /// Stage name.
    pub stage: String,
    /// Content key.
    pub key: String,
    /// Paths below the experiment folder (the primary Parquet first).
    pub files: Vec<String>,
}

/// Parameters: everything the page shows besides its inputs.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Experiment name.
    pub experiment: String,
    /// Its description.
    pub description: String,
    /// The resolved experiment as YAML (`reference::experiment_yaml`).
    pub yaml: String,
    /// Stages and their node counts, in expansion order.
    pub stages: Vec<StageCount>,
    /// Every node before this one, with its files.
    pub nodes: Vec<NodeFiles>,
    /// Where this experiment departs from the thesis, one line each.
    pub departures: Vec<String>,
}

/// Output columns.
pub const COLUMNS: [(&str, &str); 2] = [
    ("item", "a section or figure of the page"),
    ("what", "text"),
];

/// Side output name (published as `data/experiments/<name>/report.html`).
pub const PAGE: &str = "report.html";

impl Stage for Html {
    const NAME: &'static str = "html";
    // 2: its list of items names the objective maps, improvement and road-PSD figures.
    // 3: block quotes (the reports' warnings) and `code` spans.
    const VERSION: u32 = 3;
    const KIND: Kind = Kind::Presentation;
    const ABOUT: &'static str =
        "report.html: tables, figures, YAML, files and provenance in one page";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    const SIDE_INPUTS: &'static [&'static str] = &[".svg", ".md"];
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let yaml = crate::reference::experiment_yaml(exp, None)
            .map_err(|e| FieldError::new("name", format!("the experiment does not print: {e}")))?;
        let mut stages = vec![];
        let mut nodes = vec![];
        for s in super::STAGES.iter().filter(|s| s.name != Self::NAME) {
            let ids = dag.all(s.name);
            if ids.is_empty() {
                continue;
            }
            stages.push(StageCount {
                stage: s.name.into(),
                kind: kind_name(s.kind).into(),
                about: s.about.into(),
                nodes: ids.len(),
            });
            for i in ids {
                let n = dag.node(i);
                let mut files = vec![n.stable_name()];
                if s.name == Record::NAME {
                    files.push(n.side_name("run.rrd"));
                }
                nodes.push(NodeFiles {
                    label: n.label.clone(),
                    stage: s.name.into(),
                    key: n.key.clone(),
                    files,
                });
            }
        }
        stages.push(StageCount {
            stage: Self::NAME.into(),
            kind: kind_name(Self::KIND).into(),
            about: Self::ABOUT.into(),
            nodes: 1,
        });
        // Whatever of the thesis' presentation and of the controllers'
        // the experiment has (targets may leave either out).
        let mut inputs: Vec<(String, usize)> = ["report", "figures", "controllers_report"]
            .iter()
            .filter_map(|s| dag.find(s, "").map(|i| (s.to_string(), i)))
            .collect();
        if !inputs
            .iter()
            .any(|(r, _)| r == "report" || r == "controllers_report")
        {
            return Ok(());
        }
        for i in dag.all(Record::NAME) {
            inputs.push((tagged("record", dag.variant(i)), i));
        }
        let p = Params {
            experiment: exp.name.clone(),
            description: exp.description.clone(),
            yaml,
            stages,
            nodes,
            departures: departures(exp),
        };
        dag.add::<Html>("", &p, inputs)?;
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        render(&p, inputs)
    }

    fn side_name(_variant: &str, side: &str) -> String {
        side.to_string()
    }
}

fn kind_name(k: Kind) -> &'static str {
    match k {
        Kind::Compute => "compute",
        Kind::Presentation => "presentation",
    }
}

/// Where the experiment departs from the thesis (the README's section
/// "Where susplab departs from the thesis, and why" gives the reasons).
pub fn departures(exp: &Experiment) -> Vec<String> {
    let mut out = vec![format!(
        "Monte Carlo: every Table 4-x cell is the mean over {} road seeds with its 95 % interval; the thesis drove one road per course.",
        exp.sweep.seed.count()
    )];
    out.push(match (exp.thresholds.source, exp.thresholds.placement) {
        (ThresholdSource::Published, _) => {
            "Thresholds: Appendix C's printed values (a replay of the thesis' controller).".into()
        }
        (ThresholdSource::Given, _) => {
            "Thresholds: pinned in the experiment file (thresholds.values), not derived from this run's designs.".into()
        }
        (ThresholdSource::Model, Placement::ClassBound) => "Thresholds (Table 3-8) derived from the model with the boundary road at the ISO class bound; the thesis' printed values are in the published column.".into(),
        (ThresholdSource::Model, Placement::ClassMean) => "Thresholds (Table 3-8) derived from the model at the class means (the thesis' definition); its printed values are in the published column.".into(),
    });
    let rules = &exp.selection.rules;
    out.push(if *rules == Rule::thesis() {
        "Selection (Tables 3-3..3-6): Table 3-2's targets with the weights that reproduce the thesis' own picks on the exact model.".into()
    } else if *rules == Rule::table_3_2() {
        "Selection (Tables 3-3..3-6): Table 3-2 read literally (equal weights, summed).".into()
    } else {
        "Selection (Tables 3-3..3-6): this experiment's own rules (selection.rules in the YAML above).".into()
    });
    out.push(format!(
        "Pareto sets: NSGA-II ({} × {}), checked against a dense {n} × {n} grid the thesis did not have.",
        exp.ga.population,
        exp.ga.generations,
        n = exp.grid.n
    ));
    if exp.controller.hysteresis > 0.0 {
        out.push(format!(
            "Past the thesis: {} % hysteresis on the controller thresholds.",
            100.0 * exp.controller.hysteresis
        ));
    }
    if let Some(t) = exp.controller.stiffness_lag_s {
        out.push(format!(
            "Past the thesis: a first-order lag of {t} s on every stiffness change."
        ));
    }
    out
}

/// `&`, `<`, `>` and `"` as HTML entities.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

/// Escapes `s` and turns `*text*` into `<em>text</em>`.
fn inline(s: &str) -> String {
    // `code` spans first: their text is shown as it is.
    let spans: Vec<&str> = s.split('`').collect();
    if spans.len() >= 3 {
        let paired = (spans.len() - 1) / 2 * 2;
        let mut out = String::new();
        for (i, part) in spans.iter().enumerate() {
            if i % 2 == 1 && i <= paired {
                let _ = write!(out, "<code>{}</code>", escape(part));
            } else {
                if i > paired {
                    out.push('`');
                }
                out.push_str(&emphasis(part));
            }
        }
        return out;
    }
    emphasis(s)
}

/// `*emphasis*` of escaped text.
fn emphasis(s: &str) -> String {
    let e = escape(s);
    let mut out = String::with_capacity(e.len());
    let mut parts = e.split('*');
    if let Some(first) = parts.next() {
        out.push_str(first);
    }
    let rest: Vec<&str> = parts.collect();
    // An unpaired last `*` stays as it is.
    let pairs = rest.len() / 2 * 2;
    for (i, p) in rest.iter().enumerate() {
        if i < pairs {
            out.push_str(if i % 2 == 0 { "<em>" } else { "</em>" });
        } else {
            out.push('*');
        }
        out.push_str(p);
    }
    out
}

fn cells(line: &str) -> Vec<String> {
    let t = line.trim();
    let t = t.strip_prefix('|').unwrap_or(t);
    let t = t.strip_suffix('|').unwrap_or(t);
    t.split('|').map(|c| c.trim().to_string()).collect()
}

fn is_separator(line: &str) -> bool {
    let c = cells(line);
    line.trim_start().starts_with('|')
        && !c.is_empty()
        && c.iter()
            .all(|x| !x.is_empty() && x.chars().all(|ch| matches!(ch, '-' | ':')))
}

fn numeric(cell: &str) -> bool {
    cell.chars()
        .next()
        .is_some_and(|c| c.is_ascii_digit() || matches!(c, '-' | '+' | '−' | '–'))
        && cell
            .chars()
            .all(|c| c.is_ascii_digit() || " .,-+−–[]%±e".contains(c))
}

/// The Markdown `tables.md` is written in, as HTML: headings (level
/// `n` → `h(n + shift)`), paragraphs with `*emphasis*`, and pipe tables.
/// A column whose header says "published", and a row whose first cell does,
/// carry the class `published`; numeric cells the class `num`. Tables get
/// the class `sortable`.
pub fn markdown_to_html(md: &str, shift: usize) -> String {
    let lines: Vec<&str> = md.lines().collect();
    let mut out = String::new();
    let mut para: Vec<&str> = vec![];
    let flush = |para: &mut Vec<&str>, out: &mut String| {
        if !para.is_empty() {
            let _ = writeln!(out, "<p>{}</p>", inline(&para.join(" ")));
            para.clear();
        }
    };
    let mut i = 0;
    while i < lines.len() {
        let l = lines[i].trim_end();
        if l.trim_start().starts_with('|') && lines.get(i + 1).is_some_and(|n| is_separator(n)) {
            flush(&mut para, &mut out);
            let head = cells(l);
            let published: Vec<bool> = head
                .iter()
                .map(|h| h.to_lowercase().contains("published"))
                .collect();
            out.push_str("<div class=\"scroll\"><table class=\"sortable\">\n<thead><tr>");
            for (h, p) in head.iter().zip(&published) {
                if *p {
                    let _ = write!(out, "<th class=\"published\">{}</th>", inline(h));
                } else {
                    let _ = write!(out, "<th>{}</th>", inline(h));
                }
            }
            out.push_str("</tr></thead>\n<tbody>\n");
            i += 2;
            while i < lines.len() && lines[i].trim_start().starts_with('|') {
                let row = cells(lines[i]);
                let pub_row = row
                    .first()
                    .is_some_and(|c| c.to_lowercase().contains("published"));
                out.push_str(if pub_row {
                    "<tr class=\"published\">"
                } else {
                    "<tr>"
                });
                for (k, c) in row.iter().enumerate() {
                    let mut class = vec![];
                    if published.get(k).copied().unwrap_or(false) {
                        class.push("published");
                    }
                    if numeric(c) {
                        class.push("num");
                    }
                    if class.is_empty() {
                        let _ = write!(out, "<td>{}</td>", inline(c));
                    } else {
                        let _ = write!(out, "<td class=\"{}\">{}</td>", class.join(" "), inline(c));
                    }
                }
                out.push_str("</tr>\n");
                i += 1;
            }
            out.push_str("</tbody></table></div>\n");
            continue;
        }
        let hashes = l.chars().take_while(|&c| c == '#').count();
        if hashes > 0 && l[hashes..].starts_with(' ') {
            flush(&mut para, &mut out);
            let level = (hashes + shift).min(6);
            let text = l[hashes..].trim();
            let _ = writeln!(
                out,
                "<h{level} id=\"{}\">{}</h{level}>",
                slug(text),
                inline(text)
            );
        } else if let Some(quote) = l.trim_start().strip_prefix("> ") {
            // A block quote: the reports' warnings, one per line.
            flush(&mut para, &mut out);
            let _ = writeln!(
                out,
                "<blockquote class=\"warning\">{}</blockquote>",
                inline(quote)
            );
        } else if l.trim().is_empty() {
            flush(&mut para, &mut out);
        } else {
            para.push(l.trim());
        }
        i += 1;
    }
    flush(&mut para, &mut out);
    out
}

/// An id from a heading: lowercase letters and digits, the rest `-`.
fn slug(text: &str) -> String {
    let mut s = String::new();
    for c in text.chars() {
        if c.is_ascii_alphanumeric() {
            s.push(c.to_ascii_lowercase());
        } else if !s.ends_with('-') {
            s.push('-');
        }
    }
    s.trim_matches('-').to_string()
}

/// An SVG side output, ready to inline: without an XML prologue, scaled to
/// the page's width.
fn inline_svg(bytes: &[u8]) -> Result<String, NodeError> {
    let s = std::str::from_utf8(bytes)
        .map_err(|e| NodeError::Other(format!("an SVG input is not UTF-8: {e}")))?;
    let start = s
        .find("<svg")
        .ok_or_else(|| NodeError::Other("an SVG input has no <svg> element".into()))?;
    Ok(s[start..].replacen("<svg", "<svg class=\"fig\" role=\"img\"", 1))
}

const STYLE: &str = r#"
body{font-family:sans-serif;margin:0 auto;max-width:1200px;padding:0 16px 48px;color:#222;line-height:1.4}
h1{margin-top:24px}h2{border-bottom:1px solid #ccc;padding-bottom:4px;margin-top:36px}
nav a{margin-right:12px}
blockquote.warning{margin:8px 0;padding:6px 10px;border-left:4px solid #c80;background:#fff6e5}
pre{background:#f6f6f6;padding:8px;overflow:auto;max-height:420px;font-size:12px}
.scroll{overflow-x:auto}
table{border-collapse:collapse;margin:8px 0 16px;font-size:13px}
th,td{border:1px solid #ccc;padding:3px 6px;text-align:left;vertical-align:top}
th{background:#eef1f5;cursor:pointer}
td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
th.published{background:#f3e3b5}
td.published,tr.published td{background:#fdf6e3;font-style:italic}
span.published{background:#fdf6e3;font-style:italic;border:1px solid #e0cf9a;padding:0 4px}
figure{margin:16px 0}figcaption{font-size:13px;color:#555}
svg.fig{max-width:100%;height:auto;display:block;border:1px solid #eee}
code{background:#f3f3f3;padding:0 3px}
"#;

const SCRIPT: &str = r#"
(function(){
  function num(s){var v=parseFloat(s.replace(/\u2212/g,'-'));return isNaN(v)?null:v;}
  document.querySelectorAll('table.sortable').forEach(function(t){
    var heads=t.tHead?t.tHead.rows[0].cells:[];
    Array.prototype.forEach.call(heads,function(th,i){
      th.title='Sort by this column';
      th.addEventListener('click',function(){
        var up=th.getAttribute('data-dir')!=='up';th.setAttribute('data-dir',up?'up':'down');
        var b=t.tBodies[0],rows=Array.prototype.slice.call(b.rows);
        rows.sort(function(x,y){
          var a=x.cells[i]?x.cells[i].textContent:'',c=y.cells[i]?y.cells[i].textContent:'';
          var p=num(a),q=num(c),r=(p!==null&&q!==null)?p-q:a.localeCompare(c);
          return up?r:-r;});
        rows.forEach(function(r){b.appendChild(r);});
      });
    });
  });
})();
"#;

/// Renders the page (module doc). The node's table lists its sections and
/// figures.
fn render(p: &Params, inputs: &Inputs) -> Result<Output, NodeError> {
    let md = match inputs.one("report") {
        Ok(_) => String::from_utf8_lossy(inputs.side("report", "tables.md")?).into_owned(),
        Err(_) => String::new(),
    };
    let mut items: Vec<(String, String)> = vec![];
    let mut h = String::new();
    let name = escape(&p.experiment);
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>susplab report: {name}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n"
    );
    let _ = writeln!(h, "<h1>susplab report: {name}</h1>");
    if !p.description.is_empty() {
        let _ = writeln!(h, "<p>{}</p>", escape(&p.description));
    }
    let _ = writeln!(
        h,
        "<nav><a href=\"#experiment\">Experiment</a><a href=\"#dag\">DAG</a><a href=\"#tables\">Tables</a><a href=\"#controllers\">Controllers</a><a href=\"#figures\">Figures</a><a href=\"#departures\">Departures</a><a href=\"#files\">Files and keys</a><a href=\"#provenance\">Provenance</a></nav>"
    );

    // The experiment.
    let _ = writeln!(
        h,
        "<h2 id=\"experiment\">Experiment</h2>\n<p>Every field, with the defaults filled in (what <code>susplab defaults</code> prints for the default experiment); it parses back into the same experiment.</p>\n<details><summary>The resolved experiment as YAML</summary>\n<pre>{}</pre></details>",
        escape(&p.yaml)
    );
    items.push((
        "experiment".into(),
        "the resolved experiment as YAML".into(),
    ));

    // The DAG.
    let total: usize = p.stages.iter().map(|s| s.nodes).sum();
    let _ = writeln!(
        h,
        "<h2 id=\"dag\">DAG</h2>\n<p>{total} nodes in {} stages. Which of them a run took from the cache is not on this page (it is a fact of one run, not of the results): <code>susplab plan</code> lists it for the current lake, and a run's closing line counts it.</p>\n<div class=\"scroll\"><table class=\"sortable\"><thead><tr><th>stage</th><th>kind</th><th>nodes</th><th>what it does</th></tr></thead><tbody>",
        p.stages.len()
    );
    for s in &p.stages {
        let _ = writeln!(
            h,
            "<tr><td><code>{}</code></td><td>{}</td><td class=\"num\">{}</td><td>{}</td></tr>",
            escape(&s.stage),
            escape(&s.kind),
            s.nodes,
            escape(&s.about)
        );
    }
    h.push_str("</tbody></table></div>\n");
    items.push(("dag".into(), "stages and their node counts".into()));

    // The tables, from tables.md.
    let body: String = md
        .lines()
        .skip_while(|l| l.starts_with("# ") || l.trim().is_empty())
        .collect::<Vec<_>>()
        .join("\n");
    let _ = writeln!(
        h,
        "<h2 id=\"tables\">Tables</h2>\n<p>The tables of <a href=\"tables.md\">tables.md</a>. <span class=\"published\">Shaded italic</span> cells, columns headed <em>published</em> and rows marked <em>(published)</em>, are the thesis' printed values, shown for comparison only. Click a column header to sort.</p>"
    );
    h.push_str(&markdown_to_html(&body, 1));
    items.push(("tables".into(), "every table of tables.md".into()));
    if inputs.one("controllers_report").is_ok() {
        let md = String::from_utf8_lossy(inputs.side("controllers_report", "controllers.md")?)
            .into_owned();
        let body: String = md
            .lines()
            .skip_while(|l| l.starts_with("# ") || l.trim().is_empty())
            .collect::<Vec<_>>()
            .join("\n");
        let _ = writeln!(
            h,
            "<h2 id=\"controllers\">Controllers</h2>\n<p>From <a href=\"controllers.md\">controllers.md</a> and <a href=\"controllers.parquet\">controllers.parquet</a>: every control law on the same roads as the baseline entry.</p>"
        );
        h.push_str(&markdown_to_html(&body, 1));
        items.push(("controllers".into(), "the controllers' comparison".into()));
    }

    // The figures: the design-space figures first, then each recorded run.
    let _ = writeln!(h, "<h2 id=\"figures\">Figures</h2>");
    let mut figs: Vec<(String, &[u8])> = inputs
        .sides("figures")
        .into_iter()
        .filter(|(n, _)| n.ends_with(".svg"))
        .map(|(n, b)| (super::figures::Figures::side_name("", n), b))
        .collect();
    // Pareto sets (Figs. 3-5..3-7) before their overlay (Fig. 3-8).
    figs.sort_by_key(|(n, _)| !n.contains("pareto"));
    figs.extend(
        inputs
            .sides("controllers_report")
            .into_iter()
            .filter(|(n, _)| n.ends_with(".svg"))
            .map(|(n, b)| {
                (
                    super::controllers_report::ControllersReport::side_name("", n),
                    b,
                )
            }),
    );
    for role in inputs.roles() {
        if let Some(variant) = role.strip_prefix("record@") {
            let mut sides = inputs.sides(role);
            // The time history before the road it was driven on.
            sides.sort_by_key(|(n, _)| !n.contains("timehistory"));
            for (n, b) in sides {
                if n.ends_with(".svg") {
                    figs.push((Record::side_name(variant, n), b));
                }
            }
        }
    }
    let mut shown: Vec<(&[u8], String)> = vec![];
    for (path, bytes) in figs {
        // The same road under several masses draws the same figure once.
        if let Some((_, first)) = shown.iter().find(|(b, _)| *b == bytes) {
            let _ = writeln!(
                h,
                "<p class=\"note\"><a href=\"{0}\">{0}</a>: the same figure as <a href=\"#{1}\">{2}</a>.</p>",
                escape(&path),
                slug(first),
                escape(first)
            );
            continue;
        }
        let _ = writeln!(
            h,
            "<figure id=\"{}\">\n{}\n<figcaption><a href=\"{}\">{}</a></figcaption></figure>",
            slug(&path),
            inline_svg(bytes)?,
            escape(&path),
            escape(&path)
        );
        items.push((path.clone(), "figure, inlined".into()));
        shown.push((bytes, path));
    }

    // Departures.
    let _ = writeln!(
        h,
        "<h2 id=\"departures\">Where this experiment departs from the thesis</h2>\n<ul>"
    );
    for d in &p.departures {
        let _ = writeln!(h, "<li>{}</li>", escape(d));
    }
    let _ = writeln!(
        h,
        "</ul>\n<p>The reasons are in the README's section “Where susplab departs from the thesis, and why”.</p>"
    );
    items.push(("departures".into(), "departures from the thesis".into()));

    // Files and keys.
    let _ = writeln!(
        h,
        "<h2 id=\"files\">Files and node keys</h2>\n<p>Paths relative to this page. <a href=\"manifest.json\">manifest.json</a> holds every node with its key, parameters and inputs; <a href=\"tables.md\">tables.md</a> the tables above as Markdown. Side tables (<code>states/</code>, <code>tables_4_all_metrics.parquet</code>) lie beside these files and are described in <code>docs/outputs.md</code>.</p>"
    );
    for s in &p.stages {
        let rows: Vec<&NodeFiles> = p.nodes.iter().filter(|n| n.stage == s.stage).collect();
        if rows.is_empty() {
            continue;
        }
        let _ = writeln!(
            h,
            "<details><summary><code>{}</code>: {} node(s)</summary>\n<div class=\"scroll\"><table class=\"sortable\"><thead><tr><th>node</th><th>files</th><th>key</th></tr></thead><tbody>",
            escape(&s.stage),
            rows.len()
        );
        for n in rows {
            let links: Vec<String> = n
                .files
                .iter()
                .map(|f| format!("<a href=\"{0}\">{0}</a>", escape(f)))
                .collect();
            let _ = writeln!(
                h,
                "<tr><td>{}</td><td>{}</td><td><code>{}</code></td></tr>",
                escape(&n.label),
                links.join("<br>"),
                escape(&n.key)
            );
        }
        h.push_str("</tbody></table></div></details>\n");
    }
    items.push((
        "files".into(),
        "links to every table and recording, with node keys".into(),
    ));

    // Provenance.
    let commit = env!("SUSPLAB_GIT_COMMIT");
    let _ = writeln!(
        h,
        "<h2 id=\"provenance\">Provenance</h2>\n<table><tbody><tr><th>rendered by</th><td>susplab {}</td></tr><tr><th>commit</th><td><code>{}</code></td></tr><tr><th>experiment</th><td>{name}</td></tr><tr><th>nodes</th><td>{total}; every key is listed under “Files and node keys” and in manifest.json</td></tr></tbody></table>\n<p>Every number on this page was computed by the run; each lake file carries the same provenance in its Parquet metadata (<code>susplab show FILE</code>).</p>",
        env!("CARGO_PKG_VERSION"),
        if commit.is_empty() {
            "none (built outside a git checkout)"
        } else {
            commit
        }
    );
    items.push(("provenance".into(), "version and commit".into()));

    let _ = write!(h, "<script>{SCRIPT}</script>\n</body>\n</html>\n");
    let table = Table::builder()
        .with_str("item", items.iter().map(|i| i.0.clone()))
        .with_str("what", items.iter().map(|i| i.1.clone()))
        .build()?;
    Ok(Output::table(table).with(PAGE, Side::Text(h)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_headings_and_paragraphs_convert() {
        let md = "## Table 3-3 – Selected <designs>\n\nColumns headed *published* are the thesis'.\nSecond line.\n\n| class | ks | published ks |\n|---|---|---|\n| A | 26400.00 | 26400 |\n| B & C | −1.5 [−2.0, 3.1] | – |\n\n| x | y |\n|---|---|\n| Passive (published) | 0.1 |\n";
        let h = markdown_to_html(md, 1);
        assert!(
            h.contains(
                "<h3 id=\"table-3-3-selected-designs\">Table 3-3 – Selected &lt;designs&gt;</h3>"
            ),
            "{h}"
        );
        assert!(
            h.contains("<p>Columns headed <em>published</em> are the thesis'. Second line.</p>"),
            "{h}"
        );
        assert!(
            h.contains("<th>class</th><th>ks</th><th class=\"published\">published ks</th>"),
            "{h}"
        );
        assert!(
            h.contains("<tr><td>A</td><td class=\"num\">26400.00</td><td class=\"published num\">26400</td></tr>"),
            "{h}"
        );
        assert!(
            h.contains("<td>B &amp; C</td><td class=\"num\">−1.5 [−2.0, 3.1]</td>"),
            "{h}"
        );
        assert!(
            h.contains("<tr class=\"published\"><td>Passive (published)</td>"),
            "{h}"
        );
        assert_eq!(h.matches("<table").count(), 2);
        assert_eq!(h.matches("<tr").count(), 5);
    }

    #[test]
    fn a_pipe_line_without_separator_is_text() {
        let h = markdown_to_html("| not a table\nplain *a* and *b* but *c\n", 0);
        assert!(!h.contains("<table"), "{h}");
        assert!(h.contains("<em>a</em> and <em>b</em> but *c"), "{h}");
    }

    #[test]
    fn every_table_of_a_report_converts() {
        // A fragment in the report stage's own layout (Table 4-x).
        let md = "### Table 4-4 – course1, 504.5 kg, segment_1 (20 road seeds; mean [95 % CI])\n\n| 504.5 kg | RMS sprung accel (m/s²) | improvement: accel (%) |\n|---|---|---|\n| Passive | 1.2 [1.1, 1.3] | N/A |\n| Semi-active | 1.0 [0.9, 1.1] | 15.00 [14.00, 16.00] |\n| Passive (published) | 1.25 | N/A |\n";
        let h = markdown_to_html(md, 1);
        for head in [
            "504.5 kg",
            "RMS sprung accel (m/s²)",
            "improvement: accel (%)",
        ] {
            assert!(h.contains(&format!("<th>{head}</th>")), "{head}: {h}");
        }
        assert_eq!(h.matches("class=\"published\"").count(), 1, "{h}");
    }

    #[test]
    fn svg_inlines_without_prologue() {
        let s = inline_svg(b"<?xml version=\"1.0\"?>\n<svg width=\"10\" height=\"10\"><text>m/s\xc2\xb2</text></svg>").unwrap();
        assert!(
            s.starts_with("<svg class=\"fig\" role=\"img\" width=\"10\""),
            "{s}"
        );
        assert!(inline_svg(b"<html/>").is_err());
    }

    #[test]
    fn departures_follow_the_experiment() {
        let exp = Experiment::parse(
            "name: t\nthresholds: {source: published}\ncontroller: {hysteresis: 0.1}\n",
            std::path::Path::new("t.yaml"),
        )
        .unwrap();
        let d = departures(&exp).join("\n");
        assert!(d.contains("Appendix C's printed values"), "{d}");
        assert!(d.contains("10 % hysteresis"), "{d}");
        assert!(d.contains("20 road seeds"), "{d}");
    }
}
