//! The stages, one module each, and the dispatch table the engine knows
//! them by.
//!
//! | stage | kind | nodes | inputs | output |
//! |-------|------|-------|--------|--------|
//! | `profile` | compute | measured profile file × track | — (the file, keyed by its content) | distances and elevations of the track |
//! | `road` | compute | course × seed | profile (courses with a measured event) | spectral lines of the road |
//! | `grid` | compute | mass | — | dense `(ks, cs)` grid with raw objectives |
//! | `extremes` | compute | mass | grid | Table 3-1 |
//! | `pareto` | compute | mass | — | NSGA-II archive of non-dominated designs |
//! | `ga_quality` | compute | mass | grid, extremes, pareto | hypervolume, IGD, non-dominated fractions |
//! | `invariance` | compute | 1 | grid@m, extremes@m | §3.2.5 mass-invariance check |
//! | `selection` | compute | 1 | pareto@m, extremes@m | Tables 3-3..3-6 |
//! | `thresholds` | compute | 1 | selection | Tables 3-7, 3-8 |
//! | `evaluate` | compute | mass × course × seed | road, selection, thresholds | per-run RMS metrics, passive and semi-active |
//! | `tables` | compute | 1 | evaluate@run | Tables 4-4..4-30 with Monte Carlo intervals |
//! | `control_run` | compute | controller × mass × course × seed | road (selection, thresholds for the lookup laws) | one law's metrics per part |
//! | `controllers` | compute | 1 | run@controller@run, evaluate@run | every law against the baseline, and the thesis' lookup table (switches, time to the class state): means, intervals, extremes, paired improvements |
//! | `pneumatic_schedule` | compute | 1 | selection | chamber pressures, ride height, stiffness check per design × mass × volume factor |
//! | `pneumatic_transitions` | compute | 1 | selection | flow-limited switch between every pair of designs, best-fit lag |
//! | `pneumatic_run` | compute | volume factor × mass × course × seed | road, selection, thresholds | passive and semi-active on the pneumatic spring: metrics per part, switch records |
//! | `pneumatic_deviation` | compute | 1 | evaluate@run, run@factor@run | deviation of each Tables 4-x cell from the linear spring, with intervals |
//! | `pneumatic_pareto` | compute | lookup table (single, load per mass) | — (adds `selection`, `thresholds` variants) | NSGA-II with the spring's reach (and the road-friendly body mode) as a constraint |
//! | `pneumatic_mass_table` | compute | 1 | single@run, load@run (adds `evaluate` variants) | mass-scheduled lookup table against the single-mass one, paired intervals |
//! | `figures` | presentation | 1 | pareto@m, grid@m, extremes@m (selection, tables) | Figs. 3-5..3-8, Monte Carlo improvements per course |
//! | `record` | presentation | mass × course × recorded seed | road, selection, thresholds | time histories: Parquet, `.rrd`, figures |
//! | `report` | presentation | 1 | tables, controllers, selection, thresholds, invariance, extremes@m, ga_quality@m | `tables.md` |
//! | `controllers_report` | presentation | 1 | controllers | `controllers.md`, trade-off figures |
//! | `control_record` | presentation | mass × course × recorded seed | road (selection, thresholds) | every controller's time histories: Parquet, `.rrd` |
//! | `mdof_search` | compute | model × method × seed | — | half/full-car archive of non-dominated designs (NSGA-II or scrambled Sobol') |
//! | `mdof_bounds` | compute | model | — | objective bounds from a scrambled Sobol' sample and the box corners |
//! | `mdof_quality` | compute | model | mdof_bounds, archive@search | hypervolume with Monte Carlo error, NSGA-II minus Sobol' over seeds |
//! | `mdof_lookup_design` | compute | 1 | archive (NSGA-II), mdof_bounds | half-car lookup table: per-axle designs and thresholds |
//! | `mdof_lookup_run` | compute | classification × course × seed | road (mdof_lookup_design) | half car passive, classified once or per axle: metrics per part |
//! | `mdof_lookup` | compute | 1 | run@classification@run | each classification against the passive car: means, intervals, paired improvements |
//! | `mdof_lookup_record` | presentation | course × recorded seed | road (mdof_lookup_design) | half car body motion, wheel hop and axle states of every classification: Parquet, `.rrd` |
//! | `full_car_record` | presentation | course × recorded seed (full car) | — | the passive full car's bounce, pitch and roll beside the four wheels on two coherent tracks: Parquet, `.rrd` |
//! | `mdof_lookup_report` | presentation | 1 | mdof_lookup_design, mdof_lookup | `half_car_lookup.md` |
//! | `mdof_report` | presentation | model | mdof_bounds, mdof_quality | `<model>.md` |
//! | `pneumatic_report` | presentation | 1 | pneumatic_schedule, pneumatic_transitions, pneumatic_deviation, pneumatic_mass_table, designs@table | `pneumatic.md` |
//! | `estimation_run` | compute | estimator × sensor × loop × speed × mass × course × seed | road, selection (thresholds for `count_rule`) | ride metrics, switches, detection delays, confusion shares |
//! | `estimation_summary` | compute | 1 | run@estimator@sensor@loop@run | every estimator against the thesis' controller: means, intervals, paired differences |
//! | `estimation_check` | compute | 1 | selection | `rms_corrected` on stationary roads: bias and window spread against the analytic value |
//! | `robust_pareto` | compute | 1 | extremes@m | NSGA-II on the robust objectives; adds `selection/robust` and `thresholds/robust` |
//! | `robust_evaluate` | compute | 1 | selection, selection/robust | nominal against robust designs on perturbed cars: worst-case objectives with intervals |
//! | `estimation_report` | presentation | 1 | estimation_summary, estimation_check | `estimation.md` |
//! | `html` | presentation | 1 | report, figures, record@run (their `.md` and `.svg` side outputs) | `report.html` (keep it last: it lists every stage before it) |
//!
//! **Targets.** An experiment's `targets` (compute stage names) keep only
//! the nodes of those stages and everything they read; the presentation
//! stages expand after that and draw what is kept ([`build`]). A
//! controller study without lookup laws then runs no GA.
//!
//! **Adding a stage** is one new module implementing
//! [`crate::stage::Stage`] and one line in [`STAGES`], after the stages it
//! reads. Nothing else in the engine names it.

pub mod common;
pub mod control_record;
pub mod control_run;
pub mod controllers;
pub mod controllers_report;
pub mod docs;
pub mod estimation_check;
pub mod estimation_report;
pub mod estimation_run;
pub mod estimation_summary;
pub mod evaluate;
pub mod events;
pub mod events_report;
pub mod extremes;
pub mod figures;
pub mod full_car_record;
pub mod ga_quality;
pub mod grid;
pub mod html;
pub mod invariance;
pub mod mdof_bounds;
pub mod mdof_lookup;
pub mod mdof_lookup_design;
pub mod mdof_lookup_record;
pub mod mdof_lookup_report;
pub mod mdof_lookup_run;
pub mod mdof_quality;
pub mod mdof_report;
pub mod mdof_search;
pub mod pareto;
pub mod pneumatic_deviation;
pub mod pneumatic_mass_table;
pub mod pneumatic_pareto;
pub mod pneumatic_report;
pub mod pneumatic_run;
pub mod pneumatic_schedule;
pub mod pneumatic_transitions;
pub mod profile;
pub mod record;
pub mod report;
pub mod road;
pub mod robust_evaluate;
pub mod robust_pareto;
pub mod selection;
pub mod tables;
pub mod thresholds;
pub mod variants;
pub mod warnings;

use crate::dag::{Dag, DagBuilder};
use crate::dag::{StageEntry, entry};
use crate::experiment::Experiment;
use crate::stage::{FieldError, Kind};

/// Every stage, in expansion order (a stage after the stages it reads).
pub static STAGES: [StageEntry; 45] = [
    entry::<profile::Profile>(),
    entry::<road::Road>(),
    entry::<grid::Grid>(),
    entry::<extremes::Extremes>(),
    entry::<pareto::Pareto>(),
    entry::<ga_quality::GaQuality>(),
    entry::<invariance::Invariance>(),
    entry::<selection::Selection>(),
    entry::<thresholds::Thresholds>(),
    entry::<evaluate::Evaluate>(),
    entry::<tables::Tables>(),
    entry::<control_run::ControlRun>(),
    entry::<controllers::Controllers>(),
    entry::<variants::Variants>(),
    entry::<mdof_search::MdofSearch>(),
    entry::<mdof_bounds::MdofBounds>(),
    entry::<mdof_quality::MdofQuality>(),
    entry::<mdof_lookup_design::MdofLookupDesign>(),
    entry::<mdof_lookup_run::MdofLookupRun>(),
    entry::<mdof_lookup::MdofLookup>(),
    entry::<pneumatic_schedule::PneumaticSchedule>(),
    entry::<pneumatic_transitions::PneumaticTransitions>(),
    entry::<pneumatic_run::PneumaticRunStage>(),
    entry::<pneumatic_deviation::PneumaticDeviation>(),
    entry::<pneumatic_pareto::PneumaticPareto>(),
    entry::<pneumatic_mass_table::PneumaticMassTable>(),
    entry::<estimation_run::EstimationRun>(),
    entry::<estimation_summary::EstimationSummary>(),
    entry::<estimation_check::EstimationCheck>(),
    entry::<robust_pareto::RobustPareto>(),
    entry::<robust_evaluate::RobustEvaluate>(),
    entry::<warnings::Warnings>(),
    entry::<figures::Figures>(),
    entry::<record::Record>(),
    entry::<report::Report>(),
    entry::<controllers_report::ControllersReport>(),
    entry::<control_record::ControlRecord>(),
    entry::<mdof_report::MdofReport>(),
    entry::<mdof_lookup_record::MdofLookupRecord>(),
    entry::<full_car_record::FullCarRecord>(),
    entry::<mdof_lookup_report::MdofLookupReport>(),
    entry::<pneumatic_report::PneumaticReport>(),
    entry::<events_report::EventsReport>(),
    entry::<estimation_report::EstimationReport>(),
    entry::<html::Html>(),
];

/// The stage called `name`.
pub fn stage(name: &str) -> Option<&'static StageEntry> {
    STAGES.iter().find(|s| s.name == name)
}

/// Expands `exp` into its DAG. A field sweep (`sweep.fields`) expands
/// every variant on its own ([`build_one`]) and merges them by node key:
/// a node no swept value reaches is one node for all variants (its label
/// unprefixed), any other is labelled with its variant's folder; each
/// variant's nodes are recorded as a [`crate::dag::View`] and published in
/// its folder. One `variants` node per single-node compute stage then
/// stacks that stage's tables with the swept values as columns.
pub fn build(exp: &Experiment) -> Result<Dag, FieldError> {
    let dag = build_study(exp)?;
    within_limits(exp, &dag)?;
    Ok(dag)
}

/// The study's total work against `limits:` (refused past either).
fn within_limits(exp: &Experiment, dag: &Dag) -> Result<(), FieldError> {
    let w = dag.work();
    let l = &exp.limits;
    if w.simulated_s > l.simulated_s {
        return Err(FieldError::new(
            "limits.simulated_s",
            format!(
                "the experiment simulates {:.3e} s ({:.0} h) over {} nodes, past the limit of {:.3e} s: fewer seeds, courses or laws, or raise limits.simulated_s if a study this large is meant",
                w.simulated_s,
                w.simulated_s / 3600.0,
                dag.nodes.len(),
                l.simulated_s
            ),
        ));
    }
    if w.evaluations > l.evaluations {
        return Err(FieldError::new(
            "limits.evaluations",
            format!(
                "the experiment evaluates {:.3e} designs (GA individuals × generations, grid points, robust samples) over {} nodes, past the limit of {:.3e}: a smaller search, or raise limits.evaluations if a study this large is meant",
                w.evaluations,
                dag.nodes.len(),
                l.evaluations
            ),
        ));
    }
    Ok(())
}

fn build_study(exp: &Experiment) -> Result<Dag, FieldError> {
    if exp.variants.is_empty() {
        return build_one(exp);
    }
    let mut dags = vec![];
    for v in &exp.variants {
        dags.push(build_one(&v.exp).map_err(|e| {
            FieldError::new(
                "sweep.fields",
                format!("variant `{}`: field `{}`: {}", v.label, e.field, e.message),
            )
        })?);
    }
    let mut count: std::collections::HashMap<String, usize> = Default::default();
    for d in &dags {
        let mut keys: Vec<&str> = d.nodes.iter().map(|n| n.key.as_str()).collect();
        keys.sort_unstable();
        keys.dedup();
        for k in keys {
            *count.entry(k.to_string()).or_default() += 1;
        }
    }
    let everywhere = |k: &str| count.get(k) == Some(&dags.len());
    let mut b = DagBuilder::new(&STAGES);
    // Per variant: (stage, union index) of its single-node compute stages.
    let mut singles: Vec<Vec<(&'static str, usize)>> = vec![];
    for (v, d) in exp.variants.iter().zip(&dags) {
        let own: Vec<(&'static str, usize)> = d
            .nodes
            .iter()
            .enumerate()
            .filter(|(_, n)| n.variant.is_empty() && n.stage.kind == Kind::Compute)
            .map(|(i, n)| (n.stage.name, i))
            .collect();
        let map = b.absorb(d.clone(), &v.dir, &everywhere);
        singles.push(own.into_iter().map(|(s, i)| (s, map[i])).collect());
    }
    let fields: Vec<String> = exp.sweep.fields.keys().cloned().collect();
    for &(stage, _) in &singles[0] {
        let picks: Option<Vec<usize>> = singles
            .iter()
            .map(|own| own.iter().find(|(s, _)| *s == stage).map(|(_, i)| *i))
            .collect();
        let Some(picks) = picks else { continue };
        let rows = exp
            .variants
            .iter()
            .map(|v| {
                (
                    v.dir.clone(),
                    v.label.clone(),
                    v.values.iter().map(|(_, x)| x.clone()).collect(),
                )
            })
            .collect();
        let inputs = exp
            .variants
            .iter()
            .zip(&picks)
            .map(|(v, &i)| (crate::stage::tagged("variant", &v.dir), i))
            .collect();
        let p = variants::Params {
            stage: stage.to_string(),
            fields: fields.clone(),
            rows,
        };
        b.add::<variants::Variants>(stage, &p, inputs)?;
    }
    Ok(b.finish())
}

/// Expands one experiment (no field sweep) into its DAG: every compute
/// stage's `expand`, in table order; then, if the experiment names
/// `targets`, only the target stages' nodes and what they read are kept;
/// then every presentation stage expands over what is kept (each draws
/// only what exists). Errors name the experiment field a stage refused.
pub fn build_one(exp: &Experiment) -> Result<Dag, FieldError> {
    let mut b = DagBuilder::new(&STAGES);
    let (compute, presentation): (Vec<&StageEntry>, Vec<&StageEntry>) =
        STAGES.iter().partition(|s| s.kind == Kind::Compute);
    for s in &compute {
        (s.expand)(exp, &mut b)?;
    }
    if !exp.targets.is_empty() {
        let keep = targeted(exp, b.nodes())?;
        b.retain(&keep);
    }
    for s in &presentation {
        (s.expand)(exp, &mut b)?;
    }
    Ok(b.finish())
}

/// Which nodes the experiment's `targets` keep: theirs and their
/// ancestors (module doc).
fn targeted(exp: &Experiment, nodes: &[crate::dag::Node]) -> Result<Vec<bool>, FieldError> {
    let mut keep = vec![false; nodes.len()];
    for (i, t) in exp.targets.iter().enumerate() {
        let field = format!("targets[{i}]");
        let Some(entry) = stage(t) else {
            let names: Vec<&str> = STAGES
                .iter()
                .filter(|s| s.kind == Kind::Compute)
                .map(|s| s.name)
                .collect();
            return Err(FieldError::new(
                field,
                format!(
                    "unknown stage {t:?}: the compute stages are {}",
                    names.join(", ")
                ),
            ));
        };
        if entry.kind != Kind::Compute {
            return Err(FieldError::new(
                field,
                format!(
                    "{t:?} is a presentation stage: name the compute stages you want; their presentation follows"
                ),
            ));
        }
        let mut any = false;
        for (j, n) in nodes.iter().enumerate() {
            if n.stage.name == entry.name {
                keep[j] = true;
                any = true;
            }
        }
        if !any {
            return Err(FieldError::new(
                field,
                format!(
                    "stage {t:?} has no nodes in this experiment (e.g. `controllers` needs controllers.laws)"
                ),
            ));
        }
    }
    // Inputs precede their readers: one backward pass keeps every ancestor.
    for i in (0..nodes.len()).rev() {
        if keep[i] {
            for &(_, j) in &nodes[i].inputs {
                keep[j] = true;
            }
        }
    }
    Ok(keep)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn dag(text: &str) -> Dag {
        build(&Experiment::parse(text, Path::new("t.yaml")).unwrap()).unwrap()
    }

    #[test]
    fn thesis_dag_shape() {
        let d = dag("name: t\n");
        let count = |s: &str| d.nodes.iter().filter(|n| n.stage.name == s).count();
        assert_eq!(count("road"), 60);
        assert_eq!(count("evaluate"), 180);
        assert_eq!(count("grid"), 3);
        assert_eq!(count("record"), 9);
        let mut labels: Vec<&str> = d.nodes.iter().map(|n| n.label.as_str()).collect();
        labels.sort();
        labels.dedup();
        assert_eq!(labels.len(), d.nodes.len());
        let mut keys: Vec<&str> = d.nodes.iter().map(|n| n.key.as_str()).collect();
        keys.sort();
        keys.dedup();
        assert_eq!(keys.len(), d.nodes.len());
    }

    /// Stage names are unique and every stage expands at least one node
    /// for the default experiment with the shipped controllers section.
    #[test]
    fn dispatch_table_is_complete() {
        let d = dag(&format!(
            "name: t\nsweep:\n  fields:\n    vehicle.tire_stiffness_n_per_m: [150000, 170000]\n{CONTROLLERS}{ESTIMATION}"
        ));
        // The half car's own stages, and the pneumatic spring's (the
        // controllers' laws beside the pneumatic spring are refused).
        let h = dag(
            "name: t\nvehicle_model: {kind: half_car, lookup: {record_seeds: [0]}}\npneumatic: {ga: {}}\n",
        );
        // `events_report` expands only over a course with an event,
        // `full_car_record` only for the full car.
        let e = dag(&format!(
            "name: t\ncourses: {{b: [{{event: bump, height_m: 0.05, length_m: 2, speed_kmh: 30, duration_s: 3}}]}}\nsweep: {{course: [b]}}\n{CONTROLLERS}"
        ));
        let f = dag("name: t\nvehicle_model: {kind: full_car}\n");
        // `profile` expands only over a measured profile's file.
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("p.csv"), "0,0\n10,0.01\n20,0\n").unwrap();
        let path = dir.path().join("m.yaml");
        let m = build(
            &Experiment::parse(
                "name: m\ncourses: {m: [{event: measured, file: p.csv, speed_kmh: 36, duration_s: 3}]}\nsweep: {course: [m]}\n",
                &path,
            )
            .unwrap(),
        )
        .unwrap();
        for (i, s) in STAGES.iter().enumerate() {
            assert!(
                STAGES[..i].iter().all(|o| o.name != s.name),
                "{} twice",
                s.name
            );
            assert!(
                d.nodes
                    .iter()
                    .chain(&h.nodes)
                    .chain(&e.nodes)
                    .chain(&f.nodes)
                    .chain(&m.nodes)
                    .any(|n| n.stage.name == s.name),
                "{} expands nothing",
                s.name
            );
        }
    }

    /// A field sweep over the tire shares every node the tire does not
    /// reach (the roads) and publishes each variant's nodes under their own
    /// names; the stacked tables are one node per single-node stage.
    #[test]
    fn a_field_sweep_shares_what_it_does_not_reach() {
        let one = dag("name: t\n");
        let d = dag(
            "name: t\nsweep:\n  fields:\n    vehicle.tire_stiffness_n_per_m: [150000, 170000, 190000]\n",
        );
        let roads = |d: &Dag| d.nodes.iter().filter(|n| n.stage.name == "road").count();
        assert_eq!(roads(&d), roads(&one));
        assert!(d.nodes.iter().any(|n| n.label == "road/course1_s0"));
        assert_eq!(d.views.len(), 3);
        assert_eq!(d.views[1].dir, "tire_stiffness_n_per_m-170000");
        for v in &d.views {
            assert_eq!(v.nodes.len(), one.nodes.len());
        }
        let ev = d
            .nodes
            .iter()
            .filter(|n| n.stage.name == "evaluate")
            .count();
        assert_eq!(
            ev,
            3 * one
                .nodes
                .iter()
                .filter(|n| n.stage.name == "evaluate")
                .count()
        );
        assert!(
            d.by_label("evaluate/tire_stiffness_n_per_m-150000/504.5kg_course1_s0")
                .is_some()
        );
        let stacked = d.by_label("variants/tables").unwrap();
        assert_eq!(d.nodes[stacked].stable_name(), "tables_4.parquet");
        assert_eq!(d.nodes[stacked].inputs.len(), 3);
        // The variant of the file's own value is the unswept experiment.
        let same =
            dag("name: t\nsweep:\n  fields:\n    vehicle.tire_stiffness_n_per_m: [170000]\n");
        let mut a: Vec<&str> = one.nodes.iter().map(|n| n.key.as_str()).collect();
        let mut b: Vec<&str> = same
            .nodes
            .iter()
            .filter(|n| n.stage.name != "variants")
            .map(|n| n.key.as_str())
            .collect();
        a.sort();
        b.sort();
        assert_eq!(a, b);
    }
    const ESTIMATION: &str = "estimation:\n  estimators: [{name: t, kind: count_rule}]\n  check: {}\nrobust: {samples: 4}\n";

    const CONTROLLERS: &str = "controllers:\n  laws:\n    - {name: p, law: passive, cs_ns_per_m: 3000}\n    - {name: t, law: lookup_table}\n    - {name: s, law: skyhook_on_off}\n";

    /// A controllers section adds nodes and moves no thesis node's key.
    #[test]
    fn controllers_leave_the_thesis_keys_alone() {
        let a = dag("name: t\n");
        let b = dag(&format!("name: t\n{CONTROLLERS}"));
        // (`controllers.parquet` gains the laws' rows beside the thesis'
        // lookup table; the report and its page show them: their keys move.)
        for n in a
            .nodes
            .iter()
            .filter(|n| !matches!(n.stage.name, "html" | "report" | "controllers"))
        {
            let j = b.by_label(&n.label).unwrap();
            assert_eq!(b.nodes[j].key, n.key, "{}", n.label);
        }
        let runs = b
            .nodes
            .iter()
            .filter(|n| n.stage.name == "control_run")
            .count();
        assert_eq!(runs, 3 * 3 * 3 * 20);
        // Only the lookup law reads the thesis' selection.
        let reads_selection = b
            .nodes
            .iter()
            .filter(|n| {
                n.stage.name == "control_run" && n.inputs.iter().any(|(r, _)| r == "selection")
            })
            .count();
        assert_eq!(reads_selection, 3 * 3 * 20);
    }

    /// Targets keep what they read and the presentation of it, nothing
    /// else; without a lookup law no design stage runs.
    #[test]
    fn targets_prune_the_dag() {
        let d = dag(
            "name: t\ntargets: [controllers]\ncontrollers:\n  laws:\n    - {name: p, law: passive, cs_ns_per_m: 3000}\n    - {name: s, law: skyhook_on_off}\n",
        );
        let mut stages: Vec<&str> = d.nodes.iter().map(|n| n.stage.name).collect();
        stages.dedup();
        assert_eq!(
            stages,
            [
                "road",
                "control_run",
                "controllers",
                "warnings",
                "controllers_report",
                "control_record",
                "html"
            ]
        );
        for (i, n) in d.nodes.iter().enumerate() {
            assert!(n.inputs.iter().all(|(_, j)| *j < i), "{}", n.label);
        }
        let d = dag(&format!("name: t\ntargets: [controllers]\n{CONTROLLERS}"));
        assert!(d.nodes.iter().any(|n| n.stage.name == "selection"));
        assert!(!d.nodes.iter().any(|n| n.stage.name == "evaluate"));
        let e = build(
            &Experiment::parse("name: t\ntargets: [controlers]\n", Path::new("t.yaml")).unwrap(),
        )
        .unwrap_err();
        assert!(e.message.contains("unknown stage"), "{}", e.message);
        assert_eq!(e.field, "targets[0]");
    }

    /// Presentation never feeds a result.
    #[test]
    fn no_compute_node_reads_presentation() {
        let d = dag("name: t\n");
        for n in &d.nodes {
            if n.stage.kind == Kind::Compute {
                for (role, j) in &n.inputs {
                    assert_eq!(
                        d.nodes[*j].stage.kind,
                        Kind::Compute,
                        "{} reads {role}",
                        n.label
                    );
                }
            }
        }
    }

    /// Changing the simulation step changes roads and everything
    /// downstream of them (`figures` draws the Monte Carlo improvements of
    /// `tables`), and nothing else.
    #[test]
    fn edit_invalidates_downstream_only() {
        let a = dag("name: t\n");
        let b = dag("name: t\nsimulation: {dt_s: 0.0005}\n");
        for (x, y) in a.nodes.iter().zip(&b.nodes) {
            let downstream = matches!(
                x.stage.name,
                "road"
                    | "evaluate"
                    | "tables"
                    | "controllers"
                    | "record"
                    | "report"
                    | "figures"
                    | "html"
            );
            assert_eq!(x.key != y.key, downstream, "{}", x.label);
        }
    }

    /// Changing which seeds are recorded changes only recording nodes (and
    /// the page that shows them).
    #[test]
    fn rrd_seeds_touch_only_recordings() {
        let a = dag("name: t\n");
        let b = dag("name: t\noutputs: {rrd_seeds: [1, 2]}\n");
        let keys = |d: &Dag, stage: &str| -> Vec<String> {
            d.nodes
                .iter()
                .filter(|n| n.stage.name != stage && n.stage.name != "html")
                .map(|n| n.key.clone())
                .collect()
        };
        assert_eq!(keys(&a, "record"), keys(&b, "record"));
        assert_ne!(
            a.nodes.iter().filter(|n| n.stage.name == "record").count(),
            b.nodes.iter().filter(|n| n.stage.name == "record").count()
        );
    }

    /// Node keys of the embedded default, pinned: an accidental change of
    /// the canonical form, the key struct or a stage's parameters shows up
    /// here. A deliberate change (new params, a version bump, a numeric
    /// crate upgrade, which enters the salt) updates these literals.
    #[test]
    fn node_keys_are_pinned() {
        let d = dag(crate::experiment::EMBEDDED_DEFAULT);
        let key = |label: &str| d.nodes[d.by_label(label).unwrap()].key.clone();
        let pinned = [
            (
                "road/short_s0",
                "dab8f102edc294bbf29bf13b4c6364827f50c48e63cb150d9cfe08846ce57c23",
            ),
            (
                "grid/504.5kg",
                "f5e79e0caedc8ec5b9d0fac09febb155b3d02e8ffad655057b263cd21cafdf7a",
            ),
            (
                "selection",
                "28feb1323362d12e6b5bdafb14daa1e895e13a20c20c5ddc80dcb7878113decb",
            ),
            (
                "evaluate/504.5kg_short_s1",
                "f39c319ad2309d603350597473297e9aa236ca628123076fcedebc51ded7e0ea",
            ),
            (
                "report",
                "5fa4d6f0e717fc9e4c877eab9c001e52cdc3a287cf1d9008071a6c0cd54c25fc",
            ),
        ];
        let got: Vec<(String, String)> = pinned
            .iter()
            .map(|(l, _)| (l.to_string(), key(l)))
            .collect();
        let want: Vec<(String, String)> = pinned
            .iter()
            .map(|(l, k)| (l.to_string(), k.to_string()))
            .collect();
        assert_eq!(got, want);
    }

    /// The canonical form of a parameter tree, pinned as text.
    #[test]
    fn canonical_json_is_pinned() {
        let v = serde_json::json!({"b": [1, 2.5, -0.125], "a": {"z": 1e-7, "y": 26400.0, "x": "é\"\n"}, "B": null, "c": true});
        assert_eq!(
            crate::fingerprint::canonical(&v),
            r#"{"B":null,"a":{"x":"é\"\n","y":26400.0,"z":1e-7},"b":[1,2.5,-0.125],"c":true}"#
        );
    }
}
