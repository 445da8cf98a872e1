//! `selection`: one design per road class from each mass's Pareto archive
//! by the experiment's rules (Table 3-2; Tables 3-3..3-5), then one design
//! per class for every mass (Table 3-6, `stages::design::mass_invariant_pick`).
//! The D rule's cap on RMS suspension deflection is evaluated on its own
//! road (`cap_road_s0`) for every archive design.

use super::common::{NORM_COLS, ObjectivesP, extremes_from, mass_tag, objectives_of};
use super::invariance::per_mass;
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress};
use crate::table::{Table, TableError};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use stages::select::{self, Rule};
use stages::vehicle::{Suspension, Vehicle};

/// The stage.
pub struct Selection;

/// The unsprung part of the vehicle (the sprung mass comes from `masses`).
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnsprungP {
    /// Unsprung mass \[kg\].
    pub mus: f64,
    /// Tire stiffness \[N/m\].
    pub kt: f64,
}

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// One rule per class, D, C, B, A.
    pub rules: Vec<Rule>,
    /// Roughness of the D rule's cap road \[m³\].
    pub cap_road_s0: f64,
    /// Sprung masses \[kg\], in sweep order.
    pub masses: Vec<f64>,
    /// Unsprung part of the vehicle.
    pub vehicle: UnsprungP,
    /// Objective evaluation (band, speed, nodes of the cap evaluation).
    pub objectives: ObjectivesP,
    /// Pinned `[ks, cs]` for D, C, B, A (`selection.designs`), in place of
    /// the mass-invariant picks; absent (and not in the key) otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub designs: Option<[[f64; 2]; 4]>,
}

/// Output columns and units.
pub const COLUMNS: [(&str, &str); 10] = [
    ("scope", "per_mass or all_masses"),
    ("mass_kg", "kg"),
    ("class", "ISO 8608 class letter"),
    ("ks", "N/m"),
    ("cs", "N·s/m"),
    (NORM_COLS[0], "dimensionless"),
    (NORM_COLS[1], "dimensionless"),
    (NORM_COLS[2], "dimensionless"),
    (NORM_COLS[3], "dimensionless"),
    ("suspension_rms_on_cap_road_m", "m"),
];

impl Stage for Selection {
    const NAME: &'static str = "selection";
    // 2: the vehicle parameter holds the unsprung part only.
    const VERSION: u32 = 2;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str =
        "Tables 3-3..3-6: one design per class, per mass and for all masses";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let mut inputs = per_mass(dag, exp, "pareto");
        inputs.extend(per_mass(dag, exp, "extremes"));
        let p = Params {
            rules: exp.selection.rules.clone(),
            cap_road_s0: exp.selection.cap_road_s0,
            masses: exp.sweep.mass_kg.clone(),
            vehicle: UnsprungP {
                mus: exp.vehicle.unsprung_mass_kg,
                kt: exp.vehicle.tire_stiffness_n_per_m,
            },
            objectives: ObjectivesP::of(exp),
            designs: exp.selection.designs,
        };
        dag.add::<Selection>("", &p, inputs)?;
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let cap_grid = p.objectives.grid_on(p.cap_road_s0)?;
        let mut out = SelRows::default();
        // Per mass picks (Tables 3-3..3-5).
        let mut picks: Vec<Vec<(f64, f64, [f64; 4])>> = vec![];
        for &m in &p.masses {
            let v = Vehicle::new(m, p.vehicle.mus, p.vehicle.kt)?;
            let t = inputs.tagged("pareto", &mass_tag(m))?;
            let ex = extremes_from(inputs.tagged("extremes", &mass_tag(m))?)?;
            let (ks, cs) = (t.f64s("ks")?, t.f64s("cs")?);
            let raw = objectives_of(t)?;
            let norm: Vec<[f64; 4]> = raw.iter().map(|r| ex.normalise(r)).collect();
            // Every archive design on the cap road, in parallel (order kept).
            let designs: Vec<Suspension> = (0..raw.len())
                .map(|i| Suspension::new(ks[i], cs[i]))
                .collect::<Result<_, _>>()?;
            let susp: Vec<f64> = designs
                .par_chunks(64)
                .flat_map_iter(|c| cap_grid.evaluate_many(&v, c))
                .map(|m| m.suspension_deflection_rms)
                .collect();
            let mut row = vec![];
            for rule in &p.rules {
                let i = select::pick(rule, &norm, &susp).ok_or_else(|| {
                    NodeError::Other(format!(
                        "no design of the {m} kg Pareto set satisfies the class {} rule (suspension cap too tight?)",
                        rule.class
                    ))
                })?;
                out.push("per_mass", m, &rule.class, ks[i], cs[i], norm[i], susp[i]);
                row.push((ks[i], cs[i], norm[i]));
            }
            picks.push(row);
        }
        // Pinned designs stand for Table 3-6 (no mass, no normalised
        // objectives: they are not picks from this run's Pareto sets).
        if let Some(pinned) = p.designs {
            for (rule, [ks, cs]) in p.rules.iter().zip(pinned) {
                out.push(
                    "all_masses",
                    f64::NAN,
                    &rule.class,
                    ks,
                    cs,
                    [f64::NAN; 4],
                    f64::NAN,
                );
            }
            return Ok(Output::table(out.build()?));
        }
        // Mass-invariant designs (Table 3-6).
        for (ri, rule) in p.rules.iter().enumerate() {
            let handling: Vec<f64> = picks.iter().map(|row| row[ri].2[2]).collect();
            let best = stages::design::mass_invariant_pick(&handling).unwrap_or(0);
            let (ks, cs, n) = picks[best][ri];
            out.push(
                "all_masses",
                p.masses[best],
                &rule.class,
                ks,
                cs,
                n,
                f64::NAN,
            );
        }
        Ok(Output::table(out.build()?))
    }
}

#[derive(Default)]
struct SelRows {
    scope: Vec<String>,
    mass: Vec<f64>,
    class: Vec<String>,
    ks: Vec<f64>,
    cs: Vec<f64>,
    n: [Vec<f64>; 4],
    susp: Vec<f64>,
}

impl SelRows {
    #[allow(clippy::too_many_arguments)]
    fn push(&mut self, scope: &str, m: f64, class: &str, ks: f64, cs: f64, n: [f64; 4], susp: f64) {
        self.scope.push(scope.into());
        self.mass.push(m);
        self.class.push(class.into());
        self.ks.push(ks);
        self.cs.push(cs);
        for (col, v) in self.n.iter_mut().zip(n) {
            col.push(v);
        }
        self.susp.push(susp);
    }
    fn build(self) -> Result<Table, TableError> {
        let mut b = Table::builder()
            .with_str("scope", self.scope)
            .with_f64("mass_kg", self.mass)
            .with_str("class", self.class)
            .with_f64("ks", self.ks)
            .with_f64("cs", self.cs);
        for (j, c) in NORM_COLS.iter().enumerate() {
            b = b.with_f64(c, self.n[j].clone());
        }
        b.with_f64("suspension_rms_on_cap_road_m", self.susp)
            .build()
    }
}
