//! `figures`: the thesis' design-space figures drawn from the lake — the
//! Pareto archive of every mass and its objective maps over `(ks, cs)`
//! (Figs. 3-5..3-7) and the overlay of the
//! masses' normalised sets (Fig. 3-8), and the Monte Carlo improvements
//! of Tables 4-4..4-30 per course against the thesis' published values. A
//! presentation stage: changing a plot re-renders only this node. Its
//! table lists the files it drew.

use super::common::mass_tag;
use super::invariance::{normalised_grids, per_mass};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress, Side};
use crate::table::Table;
use serde::{Deserialize, Serialize};

/// The stage.
pub struct Figures;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Masses \[kg\], in sweep order.
    pub masses: Vec<f64>,
    /// Handling bound of the overlay (normalised).
    pub handling_below: f64,
}

/// Output columns.
pub const COLUMNS: [(&str, &str); 3] = [
    ("figure", "file name"),
    ("what", "text"),
    ("bytes", "bytes"),
];

impl Stage for Figures {
    const NAME: &'static str = "figures";
    // 2: drawn from the lake by a stage of its own. 3: SVG with real text.
    // 4: scatters thinned to a 3 px grid. 5: the selected A–D designs marked.
    // 6: the Monte Carlo improvements per course; objective maps; larger letters.
    const VERSION: u32 = 7;
    const KIND: Kind = Kind::Presentation;
    const ABOUT: &'static str = "Figs. 3-5..3-8: Pareto archives, objective maps, the mass overlay; Monte Carlo improvements";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        if dag.all("pareto").is_empty() {
            return Ok(());
        }
        let mut inputs = per_mass(dag, exp, "pareto");
        inputs.extend(per_mass(dag, exp, "grid"));
        inputs.extend(per_mass(dag, exp, "extremes"));
        if let Some(sel) = dag.find("selection", "") {
            inputs.push(("selection".into(), sel));
        }
        if let Some(t) = dag.find("tables", "") {
            inputs.push(("tables".into(), t));
        }
        let p = Params {
            masses: exp.sweep.mass_kg.clone(),
            handling_below: 0.3,
        };
        dag.add::<Figures>("", &p, inputs)?;
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let mut out = Output::default();
        let mut rows: (Vec<String>, Vec<String>, Vec<i64>) = (vec![], vec![], vec![]);
        for &m in &p.masses {
            let t = inputs.tagged("pareto", &mass_tag(m))?;
            // The per-mass picks of Tables 3-3..3-5 at this mass.
            let mut picks = vec![];
            if let Ok(sel) = inputs.one("selection") {
                let (scope, mass, class, ks, cs) = (
                    sel.strs("scope")?,
                    sel.f64s("mass_kg")?,
                    sel.strs("class")?,
                    sel.f64s("ks")?,
                    sel.f64s("cs")?,
                );
                for i in 0..sel.num_rows() {
                    if scope[i] == "per_mass" && mass[i] == m {
                        picks.push((class[i].clone(), ks[i], cs[i]));
                    }
                }
            }
            let svg = crate::figures::pareto(
                &format!("Pareto set, {m} kg (GA archive, {} designs)", t.num_rows()),
                t,
                &picks,
            )?;
            let name = format!("pareto_{}.svg", mass_tag(m));
            rows.0.push(name.clone());
            rows.1.push(format!("Figs. 3-5..3-7: GA archive at {m} kg"));
            rows.2.push(svg.len() as i64);
            out.sides.push((name, Side::Bytes(svg.into_bytes())));
            let maps = crate::figures::objective_maps(
                &format!(
                    "{m} kg: objectives over (ks, cs); white: GA non-dominated designs, A–D: selected"
                ),
                inputs.tagged("grid", &mass_tag(m))?,
                t,
                &picks,
            )?;
            let name = format!("maps_{}.svg", mass_tag(m));
            rows.0.push(name.clone());
            rows.1.push(format!(
                "Figs. 3-5..3-7: objective maps over (ks, cs) at {m} kg"
            ));
            rows.2.push(maps.len() as i64);
            out.sides.push((name, Side::Bytes(maps.into_bytes())));
        }
        let norms = normalised_grids(inputs, &p.masses)?;
        let labels: Vec<String> = p.masses.iter().map(|&m| mass_tag(m)).collect();
        let svg = crate::figures::overlay(&labels, &norms, p.handling_below);
        rows.0.push("overlay.svg".into());
        rows.1
            .push("Fig. 3-8: normalised sets of all masses".into());
        rows.2.push(svg.len() as i64);
        out.sides
            .push(("overlay.svg".into(), Side::Bytes(svg.into_bytes())));
        if let Ok(t) = inputs.one("tables") {
            let mut courses: Vec<&str> = vec![];
            for c in t.strs("course")? {
                if !courses.contains(&c.as_str()) {
                    courses.push(c);
                }
            }
            for c in courses {
                let Some(svg) = crate::figures::improvements(c, t)? else {
                    continue;
                };
                let name = format!("improvements_{c}.svg");
                rows.0.push(name.clone());
                rows.1.push(format!(
                    "Tables 4-4..4-30 as a figure: Monte Carlo improvements on {c}"
                ));
                rows.2.push(svg.len() as i64);
                out.sides.push((name, Side::Bytes(svg.into_bytes())));
            }
        }
        out.table = Table::builder()
            .with_str("figure", rows.0)
            .with_str("what", rows.1)
            .with_i64("bytes", rows.2)
            .build()?;
        Ok(out)
    }

    fn stable_name(_variant: &str) -> String {
        "figures/index.parquet".into()
    }
    fn side_name(_variant: &str, side: &str) -> String {
        format!("figures/{side}")
    }
}
