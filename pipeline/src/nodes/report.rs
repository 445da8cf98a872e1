//! `tables.md`: every table in the thesis' numbering, rendered from the
//! run's own lake tables, with published values in labelled columns, and
//! the experiment's warnings (the `warnings` table) above the tables they
//! qualify. A
//! presentation stage: nothing reads it but a person.

use super::common::{mass_tag, nan_for_null};
use super::invariance::per_mass;
use super::warnings;
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::experiment::Scope;
use crate::published;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress, Side};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use std::fmt::Write;

/// Road seeds below which `tables.md` shows means without an interval:
/// with two seeds the 95 % t interval is ±12.7 s/√2 wide (it reaches below
/// zero for RMS values), with one it does not exist.
const MIN_SEEDS_FOR_CI: i64 = 3;

/// The stage.
pub struct Report;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Experiment name (the title).
    pub experiment: String,
    /// Masses \[kg\], in sweep order.
    pub masses: Vec<f64>,
    /// Why the thesis' values do not compare, when they do not
    /// ([`Experiment::thesis_mismatch`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thesis_mismatch: Option<String>,
}

impl Stage for Report {
    const NAME: &'static str = "report";
    // 2: Tables 4-x in the thesis' layout. 3: means only below three seeds.
    // 4: published cells their own row contradicts are marked. 5: the
    // experiment's warnings next to the tables they qualify.
    const VERSION: u32 = 5;
    const KIND: Kind = Kind::Presentation;
    const ABOUT: &'static str = "tables.md: every table in the thesis' numbering";
    const COLUMNS: &'static [(&'static str, &'static str)] =
        &[("section", "name of a section written")];
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        // Every table it renders must be in the DAG (targets may prune some,
        // e.g. `targets: [tables]` keeps no `invariance` or `ga_quality`).
        let singles = ["tables", "selection", "thresholds", "invariance"];
        let per_mass_ok = ["extremes", "ga_quality"].iter().all(|s| {
            exp.sweep
                .mass_kg
                .iter()
                .all(|&m| dag.find(s, &mass_tag(m)).is_some())
        });
        if !per_mass_ok || singles.iter().any(|s| dag.find(s, "").is_none()) {
            return Ok(());
        }
        let mut inputs: Vec<(String, usize)> = singles
            .iter()
            .map(|s| (s.to_string(), dag.get(s, "")))
            .collect();
        if let Some(c) = dag.find("controllers", "") {
            inputs.push(("controllers".into(), c));
        }
        inputs.extend(warnings::input(dag));
        inputs.extend(per_mass(dag, exp, "extremes"));
        inputs.extend(per_mass(dag, exp, "ga_quality"));
        let p = Params {
            experiment: exp.name.clone(),
            masses: exp.sweep.mass_kg.clone(),
            thesis_mismatch: exp.thesis_mismatch(),
        };
        dag.add::<Report>("", &p, inputs)?;
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        render(&p, inputs)
    }

    fn side_name(_variant: &str, side: &str) -> String {
        side.to_string()
    }
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map(|x| format!("{x:.digits$}"))
        .unwrap_or_else(|| "–".into())
}

/// Renders the report (module doc). The node's table lists the sections
/// written, so the report is a lake file like any other.
fn render(p: &Params, inputs: &Inputs) -> Result<Output, NodeError> {
    let name = p.experiment.as_str();
    let mut md = String::new();
    let mut sections = vec![];
    let _ = writeln!(md, "# susplab results: {name}\n");
    let _ = writeln!(
        md,
        "Every number below was computed by this run. Columns headed *published* are the thesis' values, shown for comparison only.\n"
    );
    if let Some(why) = &p.thesis_mismatch {
        let _ = writeln!(
            md,
            "**Not the thesis' car:** {why}, so Tables 4-x show none; the published columns of Tables 3-x describe the thesis' car, not this one.\n"
        );
    }
    md.push_str(&warnings::header(inputs)?);

    // Table 3-1.
    let _ = writeln!(
        md,
        "## Table 3-1 – Design values at each objective's extremes\n"
    );
    md.push_str(&warnings::notes(inputs, &[Scope::Designs])?);
    let _ = writeln!(
        md,
        "| mass (kg) | objective | extreme | value | ks (N/m) | cs (N·s/m) |\n|---|---|---|---|---|---|"
    );
    for &m in &p.masses {
        let t = inputs.tagged("extremes", &mass_tag(m))?;
        let (m, o, e, v, ks, cs) = (
            t.f64s("mass_kg")?,
            t.strs("objective")?,
            t.strs("extreme")?,
            t.f64s("value")?,
            t.f64s("ks")?,
            t.f64s("cs")?,
        );
        for i in 0..t.num_rows() {
            let _ = writeln!(
                md,
                "| {} | {} | {} | {:.5} | {:.1} | {:.1} |",
                m[i], o[i], e[i], v[i], ks[i], cs[i]
            );
        }
    }
    let _ = writeln!(
        md,
        "\nPublished minimum-tire-deflection designs: {}\n",
        published::TABLE_3_1_MIN_TIRE
            .iter()
            .map(|(m, k, c)| format!("{m} kg: {k}/{c}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    sections.push("3-1");

    // GA quality.
    let _ = writeln!(md, "## GA archive against the dense grid\n");
    let _ = writeln!(
        md,
        "| mass (kg) | archive | grid | HV archive | HV grid | rel. diff (± s.e.) | IGD | non-dominated 4 obj. | non-dominated 3 obj. |\n|---|---|---|---|---|---|---|---|---|"
    );
    for &m in &p.masses {
        let t = inputs.tagged("ga_quality", &mass_tag(m))?;
        let f = |c: &str| t.f64s(c).map(|v| v[0]);
        let i = |c: &str| t.i64s(c).map(|v| v[0]);
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.5} | {:.5} | {:+.3} % ± {:.3} % | {:.4} | {:.1} % | {:.1} % |",
            f("mass_kg")?,
            i("archive_size")?,
            i("grid_size")?,
            f("hv_archive")?,
            f("hv_grid")?,
            100.0 * f("hv_rel_diff")?,
            100.0 * f("hv_rel_diff_se")?,
            f("igd")?,
            100.0 * f("non_dominated_fraction_4")?,
            100.0 * f("non_dominated_fraction_3")?
        );
    }
    sections.push("ga");

    // Invariance.
    let inv = inputs.one("invariance")?;
    let _ = writeln!(md, "\n## Mass invariance (§3.2.5)\n");
    let _ = writeln!(
        md,
        "Largest spread of each normalised objective between the masses, same (ks, cs):\n\n| objective | where normalised handling < {} | everywhere |\n|---|---|---|",
        inv.f64s("handling_below")?[0]
    );
    for i in 0..inv.num_rows() {
        let _ = writeln!(
            md,
            "| {} | {:.4} | {:.4} |",
            inv.strs("objective")?[i],
            inv.f64s("max_spread_where_handling_below")?[i],
            inv.f64s("max_spread_everywhere")?[i]
        );
    }
    sections.push("invariance");

    // Selection.
    let sel = inputs.one("selection")?;
    let _ = writeln!(
        md,
        "\n## Tables 3-3..3-6 – Selected designs and normalised objectives\n"
    );
    md.push_str(&warnings::notes(inputs, &[Scope::Designs])?);
    let _ = writeln!(
        md,
        "| scope | mass (kg) | class | ks | cs | comfort | rattle | handling | nat. freq. | published ks | published cs |\n|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for i in 0..sel.num_rows() {
        let scope = &sel.strs("scope")?[i];
        let (m, c) = (sel.f64s("mass_kg")?[i], &sel.strs("class")?[i]);
        let pm = if scope == "all_masses" { 0.0 } else { m };
        let p = published::SELECTION.iter().find(|r| r.0 == pm && r.1 == c);
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {} | {} |",
            if scope == "all_masses" {
                "Table 3-6"
            } else {
                "per mass"
            },
            // A pinned design (selection.designs) has no mass it came from.
            if m.is_nan() {
                "pinned".to_string()
            } else {
                m.to_string()
            },
            c,
            sel.f64s("ks")?[i],
            sel.f64s("cs")?[i],
            sel.f64s("n_comfort")?[i],
            sel.f64s("n_rattle")?[i],
            sel.f64s("n_handling")?[i],
            sel.f64s("n_natural_frequency")?[i],
            opt(p.map(|r| r.2), 2),
            opt(p.map(|r| r.3), 2)
        );
    }
    sections.push("selection");

    // Thresholds.
    let th = inputs.one("thresholds")?;
    let _ = writeln!(
        md,
        "\n## Tables 3-7 and 3-8 – Unsprung RMS acceleration and thresholds (m/s²)\n"
    );
    md.push_str(&warnings::notes(inputs, &[Scope::Thresholds])?);
    let _ = writeln!(
        md,
        "| table | state | mass (kg) | road / boundary | model, class mean | model, class bound | used | published |\n|---|---|---|---|---|---|---|---|"
    );
    for i in 0..th.num_rows() {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {:.2} | {} | {} | {} |",
            th.strs("table")?[i],
            th.i64s("state")?[i],
            th.f64s("mass_kg")?[i],
            th.strs("road")?[i],
            th.f64s("model_class_mean")?[i],
            opt(
                Some(th.f64s("model_class_bound")?[i]).filter(|x| x.is_finite()),
                2
            ),
            opt(Some(th.f64s("used")?[i]).filter(|x| x.is_finite()), 2),
            opt(th.opt_f64s("published")?[i], 2)
        );
    }
    sections.push("thresholds");

    // Tables 4-x.
    let t4 = inputs.one("tables")?;
    let _ = writeln!(
        md,
        "\n## Tables 4-4..4-30 – Passive against semi-active, Monte Carlo over road seeds\n"
    );
    md.push_str(&warnings::notes(inputs, &[Scope::Thresholds, Scope::Runs])?);
    let (c, m, p, s, me) = (
        t4.strs("course")?,
        t4.f64s("mass_kg")?,
        t4.strs("part")?,
        t4.strs("suspension")?,
        t4.strs("metric")?,
    );
    let (mean, lo, hi, n) = (
        t4.f64s("mean")?,
        t4.opt_f64s("ci95_low")?,
        t4.opt_f64s("ci95_high")?,
        t4.i64s("n_seeds")?,
    );
    let (imp, publ, pimp) = (
        t4.opt_f64s("improvement_pct")?,
        t4.opt_f64s("published")?,
        t4.opt_f64s("published_improvement_pct")?,
    );
    let mut groups: Vec<(String, f64, String)> = (0..t4.num_rows())
        .map(|i| (c[i].clone(), m[i], p[i].clone()))
        .collect();
    groups.dedup();
    groups.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)).then(a.2.cmp(&b.2)));
    groups.dedup();
    let find = |gc: &str, gm: f64, gp: &str, susp: &str, metric: &str| {
        (0..t4.num_rows())
            .find(|&i| c[i] == gc && m[i] == gm && p[i] == gp && s[i] == susp && me[i] == metric)
    };
    // Fewer than three seeds: the t interval (12.7 s/√2 for two, none for
    // one) says nothing, so the cell shows the mean alone.
    let cell = |i: Option<usize>| {
        i.map(|i| match (lo[i], hi[i]) {
            (Some(l), Some(h)) if n[i] >= MIN_SEEDS_FOR_CI => {
                format!("{:.4} [{l:.4}, {h:.4}]", mean[i])
            }
            _ => format!("{:.4}", mean[i]),
        })
        .unwrap_or_else(|| "–".into())
    };
    for (gi, (gc, gm, gp)) in groups.iter().enumerate() {
        let num = published::thesis_course_number(gc).map(|cn| {
            4 + 9 * (cn - 1) as usize
                + 3 * [454.5, 504.5, 554.5]
                    .iter()
                    .position(|x| x == gm)
                    .unwrap_or(9)
                + ["segment_1", "segment_2", "whole"]
                    .iter()
                    .position(|x| x == gp)
                    .unwrap_or(9)
        });
        let title = match num {
            Some(k) if k <= 30 => format!("Table 4-{k}"),
            _ => format!("Result {}", gi + 1),
        };
        let seeds = find(gc, *gm, gp, "passive", "sprung_accel_rms")
            .map(|i| n[i])
            .unwrap_or(0);
        let how = if seeds < MIN_SEEDS_FOR_CI {
            "too few for a 95 % interval: means only"
        } else {
            "mean [95 % CI]"
        };
        let _ = writeln!(
            md,
            "### {title} – {gc}, {gm} kg, {gp} ({seeds} road seeds; {how})\n"
        );
        let _ = writeln!(
            md,
            "| {gm} kg | RMS sprung accel (m/s²) | RMS suspension defl. (m) | RMS tire defl. (m) | improvement: accel (%) | improvement: suspension (%) | improvement: tire (%) |\n|---|---|---|---|---|---|---|"
        );
        let ms = published::TABLES_4_METRICS;
        let pas: Vec<Option<usize>> = ms.iter().map(|x| find(gc, *gm, gp, "passive", x)).collect();
        let semi: Vec<Option<usize>> = ms
            .iter()
            .map(|x| find(gc, *gm, gp, "semi_active", x))
            .collect();
        let imp_cell = |i: Option<usize>| {
            i.and_then(|i| {
                imp[i].map(|v| {
                    if n[i] < MIN_SEEDS_FOR_CI {
                        return format!("{v:.2}");
                    }
                    format!(
                        "{v:.2} [{:.2}, {:.2}]",
                        t4.opt_f64s("improvement_ci95_low")
                            .ok()
                            .and_then(|c| c[i])
                            .unwrap_or(f64::NAN),
                        t4.opt_f64s("improvement_ci95_high")
                            .ok()
                            .and_then(|c| c[i])
                            .unwrap_or(f64::NAN)
                    )
                })
            })
            .unwrap_or_else(|| "–".into())
        };
        let _ = writeln!(
            md,
            "| Passive | {} | {} | {} | N/A | N/A | N/A |",
            cell(pas[0]),
            cell(pas[1]),
            cell(pas[2])
        );
        let _ = writeln!(
            md,
            "| Semi-active | {} | {} | {} | {} | {} | {} |",
            cell(semi[0]),
            cell(semi[1]),
            cell(semi[2]),
            imp_cell(semi[0]),
            imp_cell(semi[1]),
            imp_cell(semi[2])
        );
        if pas.iter().any(|i| i.and_then(|i| publ[i]).is_some()) {
            let pv = |i: Option<usize>| opt(i.and_then(|i| publ[i]), 4);
            // A published improvement its own RMS values contradict is
            // marked, and a note under the table says what they imply.
            let mut notes = Vec::new();
            let contradiction = |j: usize| {
                let (pa, se) = (pas[j]?, semi[j]?);
                let (pp, ps, pi) = (publ[pa]?, publ[se]?, pimp[se]?);
                published::improvement_contradicts(pp, ps, pi).then(|| {
                    let (v, l, h) = published::implied_improvement(pp, ps);
                    (pp, ps, pi, v, l, h)
                })
            };
            let pi = |j: usize| {
                let text = opt(semi[j].and_then(|i| pimp[i]), 2);
                if contradiction(j).is_some() {
                    format!("{text} ‡")
                } else {
                    text
                }
            };
            for (j, name) in ["RMS sprung accel", "RMS suspension defl.", "RMS tire defl."]
                .iter()
                .enumerate()
            {
                if let Some((pp, ps, pi, v, l, h)) = contradiction(j) {
                    notes.push(format!(
                        "‡ The thesis prints {pi:+.2} % for {name}, but its own values ({pp} passive, {ps} semi-active) give {v:+.2} % ({l:+.2} to {h:+.2} % for any values that round to them): the published cell contradicts its row."
                    ));
                }
            }
            let _ = writeln!(
                md,
                "| Passive (published) | {} | {} | {} | N/A | N/A | N/A |",
                pv(pas[0]),
                pv(pas[1]),
                pv(pas[2])
            );
            let _ = writeln!(
                md,
                "| Semi-active (published) | {} | {} | {} | {} | {} | {} |",
                pv(semi[0]),
                pv(semi[1]),
                pv(semi[2]),
                pi(0),
                pi(1),
                pi(2)
            );
            if !notes.is_empty() {
                let _ = writeln!(md, "\n{}", notes.join("\n"));
            }
        }
        let _ = writeln!(md);
    }
    sections.push("4-x");

    // Controller behaviour: the thesis' lookup table's rows of
    // `controllers.parquet`.
    let Ok(all) = inputs.one("controllers") else {
        let table = Table::builder().with_str("section", sections).build()?;
        return Ok(Output::table(table).with("tables.md", Side::Text(md)));
    };
    let ctl = &super::controllers::rows_of_thesis(all, true)?;
    let _ = writeln!(
        md,
        "## Controller behaviour (semi-active runs, over the road seeds)\n"
    );
    md.push_str(&warnings::notes(inputs, &[Scope::Thresholds, Scope::Runs])?);
    let _ = writeln!(
        md,
        "State switches per part, and the time from a segment's start until the controller first holds the segment's own class state (A → 4 … D → 1; NaN: never).\n"
    );
    let _ = writeln!(
        md,
        "| course | mass (kg) | part | metric | mean [95 % CI] | min | max | seeds |\n|---|---|---|---|---|---|---|---|"
    );
    let (c, m, p, me) = (
        ctl.strs("course")?,
        ctl.f64s("mass_kg")?,
        ctl.strs("part")?,
        ctl.strs("metric")?,
    );
    let (mean, lo, hi, mn, mx, n) = (
        ctl.f64s("mean")?,
        &nan_for_null(ctl.opt_f64s("ci95_low")?),
        &nan_for_null(ctl.opt_f64s("ci95_high")?),
        ctl.f64s("min")?,
        ctl.f64s("max")?,
        ctl.i64s("n_seeds")?,
    );
    for i in 0..ctl.num_rows() {
        if me[i] == "class_state" {
            continue;
        }
        let ci = if n[i] < MIN_SEEDS_FOR_CI {
            format!("{:.2} (no interval)", mean[i])
        } else {
            format!("{:.2} [{:.2}, {:.2}]", mean[i], lo[i], hi[i])
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {ci} | {:.2} | {:.2} | {} |",
            c[i], m[i], p[i], me[i], mn[i], mx[i], n[i]
        );
    }
    sections.push("controller");
    if super::controllers::rows_of_thesis(all, false)?.num_rows() > 0 {
        md.push('\n');
        md.push_str(&super::controllers_report::section(all)?);
        sections.push("controllers");
    }
    let table = Table::builder().with_str("section", sections).build()?;
    Ok(Output::table(table).with("tables.md", Side::Text(md)))
}
