//! `mdof_lookup_design`: the lookup-table controller of the half car's two
//! axles (`stages::vehicles::axle_lookup`): the design of each state per
//! axle, picked by `selection.rules` (Table 3-2 style) from the NSGA-II
//! archive of `vehicle_model.lookup.archive_seed` in objectives normalised
//! by `mdof_bounds`, and each axle's thresholds per state (RMS unsprung
//! acceleration on the boundary roads of `thresholds.placement` at
//! `thresholds.speed_kmh`). One node per experiment; eight rows (state ×
//! axle).

use super::mdof_bounds::bounds_from;
use super::mdof_search::{ProblemP, archive_objectives, archive_variables};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::experiment::vehicle_model::SearchMethod;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::controller::Thresholds;
use stages::road::RoadInput;
use stages::select::Rule;
use stages::thresholds::Placement;
use stages::vehicle::Suspension;
use stages::vehicles::axle_lookup::{AxleDesigns, axle_thresholds, select_designs};
use stages::vehicles::fullcar::FullCar;
use stages::vehicles::halfcar::{HalfCar, HalfCarGrid};

/// The stage.
pub struct MdofLookupDesign;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// The design problem (car, box, objective road).
    pub problem: ProblemP,
    /// One rule per class, D, C, B, A.
    pub rules: Vec<Rule>,
    /// Road of the rules' suspension cap \[m³\].
    pub cap_road_s0: f64,
    /// Boundary roads of the thresholds.
    pub placement: Placement,
    /// Speed of the thresholds \[km/h\].
    pub speed_kmh: f64,
}

/// Output columns and units.
pub const COLUMNS: [(&str, &str); 11] = [
    ("model", "half_car"),
    ("state", "controller state 1..4"),
    ("class", "road class of the state's design: D, C, B, A"),
    ("axle", "front or rear"),
    (
        "archive_design",
        "index of the picked design in the archive",
    ),
    ("ks_n_per_m", "N/m"),
    ("cs_ns_per_m", "N·s/m"),
    ("threshold_cd", "m/s²"),
    ("threshold_bc", "m/s²"),
    ("threshold_ab", "m/s²"),
    ("unit", "unit of the thresholds"),
];

/// The class label of state `i` (1-based).
const CLASSES: [&str; 4] = ["D", "C", "B", "A"];

/// Reads the designs and per-axle thresholds back.
pub fn lookup_from(t: &Table) -> Result<(AxleDesigns, Thresholds, Thresholds), NodeError> {
    let (state, axle) = (t.i64s("state")?, t.strs("axle")?);
    let (ks, cs) = (t.f64s("ks_n_per_m")?, t.f64s("cs_ns_per_m")?);
    let th = [
        t.f64s("threshold_cd")?,
        t.f64s("threshold_bc")?,
        t.f64s("threshold_ab")?,
    ];
    let p = Suspension::new(26400.0, 3000.0)?;
    let mut d = AxleDesigns {
        front: [p; 4],
        rear: [p; 4],
    };
    let (mut tf, mut tr) = ([[0.0; 3]; 4], [[0.0; 3]; 4]);
    for i in 0..t.num_rows() {
        let s = (state[i] - 1).clamp(0, 3) as usize;
        let sus = Suspension::new(ks[i], cs[i])?;
        let row = [th[0][i], th[1][i], th[2][i]];
        if axle[i] == "front" {
            d.front[s] = sus;
            tf[s] = row;
        } else {
            d.rear[s] = sus;
            tr[s] = row;
        }
    }
    Ok((d, Thresholds::new(tf)?, Thresholds::new(tr)?))
}

/// The variant (the model).
pub const VARIANT: &str = "half_car";

/// The half car of a problem.
pub fn half_car(p: &ProblemP) -> Result<HalfCar, NodeError> {
    Ok(FullCar::new(p.car)?.symmetric_half())
}

impl Stage for MdofLookupDesign {
    const NAME: &'static str = "mdof_lookup_design";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str =
        "half-car lookup table: per-axle designs from the 4-D archive, per-axle thresholds";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let Some(vm) = &exp.vehicle_model else {
            return Ok(());
        };
        let Some(l) = &vm.lookup else {
            return Ok(());
        };
        let problem = ProblemP::of(exp, vm)?;
        let seed = l.seed(&vm.search);
        let archive = dag.get(
            "mdof_search",
            &super::mdof_search::variant(problem.model(), SearchMethod::Nsga2, seed),
        );
        let bounds = dag.get("mdof_bounds", problem.model());
        let p = Params {
            problem,
            rules: exp.selection.rules.clone(),
            cap_road_s0: exp.selection.cap_road_s0,
            placement: exp.thresholds.placement,
            speed_kmh: exp.thresholds.speed_kmh,
        };
        dag.add::<MdofLookupDesign>(
            VARIANT,
            &p,
            vec![("archive".into(), archive), ("bounds".into(), bounds)],
        )?;
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let car = half_car(&p.problem)?;
        let a = inputs.one("archive")?;
        let (xs, fs) = (archive_variables(a)?, archive_objectives(a)?);
        let archive: Vec<([f64; 4], [f64; 3])> = xs
            .iter()
            .zip(&fs)
            .filter(|(x, f)| x.len() == 4 && f.len() == 3)
            .map(|(x, f)| ([x[0], x[1], x[2], x[3]], [f[0], f[1], f[2]]))
            .collect();
        let (lo, hi) = bounds_from(inputs.one("bounds")?)?;
        if lo.len() != 3 || hi.len() != 3 {
            return Err(NodeError::Other(format!(
                "bounds of {} objectives: the half car has 3",
                lo.len()
            )));
        }
        let o = &p.problem.objectives;
        let band = o.band()?;
        let cap = HalfCarGrid::new(
            RoadInput::new(p.cap_road_s0, o.speed_kmh / 3.6)?,
            band,
            o.nodes,
            car.wheelbase(),
        )?;
        let b = &p.problem.design_box;
        let (idx, d) = select_designs(
            &car,
            &archive,
            ([lo[0], lo[1], lo[2]], [hi[0], hi[1], hi[2]]),
            (b.ks[0], b.ks[1]),
            &cap,
            &p.rules,
        )?;
        let (tf, tr) = axle_thresholds(&car, &d, p.placement, p.speed_kmh / 3.6, band, o.nodes)?;
        let mut rows = vec![];
        for s in 0..4 {
            rows.push((s, "front", d.front[s], tf[s]));
            rows.push((s, "rear", d.rear[s], tr[s]));
        }
        let n = rows.len();
        Ok(Output::table(
            Table::builder()
                .with_str("model", vec![VARIANT.to_string(); n])
                .with_i64("state", rows.iter().map(|r| r.0 as i64 + 1).collect())
                .with_str("class", rows.iter().map(|r| CLASSES[r.0].to_string()))
                .with_str("axle", rows.iter().map(|r| r.1.to_string()))
                .with_i64(
                    "archive_design",
                    rows.iter().map(|r| idx[r.0] as i64).collect(),
                )
                .with_f64("ks_n_per_m", rows.iter().map(|r| r.2.ks()).collect())
                .with_f64("cs_ns_per_m", rows.iter().map(|r| r.2.cs()).collect())
                .with_f64("threshold_cd", rows.iter().map(|r| r.3[0]).collect())
                .with_f64("threshold_bc", rows.iter().map(|r| r.3[1]).collect())
                .with_f64("threshold_ab", rows.iter().map(|r| r.3[2]).collect())
                .with_str("unit", vec!["m/s²".to_string(); n])
                .build()?,
        ))
    }
}
