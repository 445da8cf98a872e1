//! The `susplab` command line.
//!
//! Exit codes: `0` success; `1` a run failed (a node's error, I/O); `2` bad
//! input (unknown flag, bad experiment file, value out of range).

use crate::dag::Dag;
use crate::exec::{self, RunOptions, Status, Workspace};
use crate::experiment::{EMBEDDED_DEFAULT, Experiment, ExperimentError};
use crate::lake::Lake;
use clap::{Parser, Subcommand};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Batch experiments for semi-active quarter-car suspensions.
#[derive(Parser, Debug)]
#[command(
    name = "susplab",
    version = env!("SUSPLAB_VERSION_LINE"),
    about = "Batch experiments for semi-active quarter-car suspensions",
    after_help = "Exit codes: 0 success, 1 a run failed (a node's error, I/O), 2 bad input (unknown flag, bad experiment file, value out of range)."
)]
pub struct Cli {
    /// Data folder (lake and experiment outputs).
    #[arg(long, global = true, default_value = "data")]
    pub data: PathBuf,
    /// Print no progress.
    #[arg(long, short, global = true)]
    pub quiet: bool,
    /// Treat plausibility warnings as errors (exit 2).
    #[arg(long, global = true)]
    pub strict: bool,
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Run an experiment (the embedded quick experiment when none is given).
    Run {
        /// Experiment file.
        experiment: Option<PathBuf>,
        /// Worker threads (default: all cores).
        #[arg(long, short)]
        jobs: Option<usize>,
        /// Recompute every node of this stage (repeatable).
        #[arg(long, value_name = "STAGE")]
        force: Vec<String>,
        /// Run only the node with this key (or unique prefix) or label; its
        /// inputs must already be in the lake.
        #[arg(long, value_name = "KEY")]
        node: Option<String>,
        /// Where the nodes run: `local` (this process) or `slurm` (one batch
        /// job per node, see docs/slurm.md).
        #[arg(long, default_value = "local", value_parser = ["local", "slurm"])]
        executor: String,
        /// Options of the Slurm executor.
        #[command(flatten)]
        slurm: SlurmArgs,
    },
    /// Run an experiment (only what is not cached) and print the path of its
    /// report.html, the one-page report with every table and figure.
    Report {
        /// Experiment file (the embedded quick experiment when none is given).
        experiment: Option<PathBuf>,
        /// Open the report with xdg-open.
        #[arg(long)]
        open: bool,
        /// Worker threads (default: all cores).
        #[arg(long, short)]
        jobs: Option<usize>,
    },
    /// Point the stable names at the lake and write the final manifest (the
    /// last job of a Slurm submission runs it).
    Publish {
        /// Experiment file.
        experiment: Option<PathBuf>,
    },
    /// Show the DAG: every node, its key, inputs, and why it is not cached.
    Plan {
        /// Experiment file.
        experiment: Option<PathBuf>,
        /// Machine-readable output.
        #[arg(long)]
        json: bool,
        /// Every node with its key, inputs and reasons (default: one line
        /// per stage).
        #[arg(long, short)]
        verbose: bool,
        /// Another experiment file: say per node what differs from it
        /// (parameters, inputs, or a node only one of them has).
        #[arg(long, value_name = "OTHER")]
        against: Option<PathBuf>,
    },
    /// Two experiments, or two variants of one field sweep, side by side:
    /// improvements over passive with intervals, and their difference
    /// (paired seed by seed where both ran the same roads).
    Compare {
        /// An experiment (file, shipped name or results folder), or
        /// `<experiment>/<variant>` of a field sweep.
        a: String,
        /// The other one.
        b: String,
        /// Metric to compare (repeatable; default: the RMS metrics).
        #[arg(long)]
        metric: Vec<String>,
        /// Part of the course (`whole` or `segment_<i>`).
        #[arg(long, default_value = "whole")]
        part: String,
    },
    /// Experiments with results, and lake totals.
    Status,
    /// Decode every lake file in full and check its values against the
    /// content hash and its provenance against its name; lists every file
    /// that fails (exit 1 if any does). `run` recomputes such a file.
    Verify,
    /// Schema, row count and provenance of a lake file; what any other
    /// output file is.
    Show {
        /// A file path (Parquet, `.rrd`, `.md`, `.svg`, ...), a node label
        /// such as `thesis/evaluate/504.5kg_course1_s0`, or a node key
        /// (prefix).
        target: String,
    },
    /// Delete lake files that no experiment's manifest references.
    Gc {
        /// List what would be deleted without deleting.
        #[arg(long)]
        dry_run: bool,
    },
    /// Frequency-domain metrics of one design on one road (0.05–30 Hz).
    Metrics(MetricsArgs),
    /// The complete default experiment as commented YAML: every field with
    /// its unit and meaning.
    Defaults {
        /// Only this section (e.g. `controller`).
        #[arg(long)]
        section: Option<String>,
    },
    /// The reference documents: `experiment` (every field,
    /// docs/experiment.md) or `outputs` (every table and column,
    /// docs/outputs.md) as Markdown; the MR damper's published loops as
    /// CSV (`mr-loops`), a Markdown table (`mr-table`) or SVG figures
    /// (`mr-fx` force–displacement, `mr-fv` force–velocity;
    /// docs/studies/mr_damper.md).
    Docs {
        /// `experiment`, `outputs`, `mr-loops`, `mr-table`, `mr-fx` or `mr-fv`.
        #[arg(value_parser = ["experiment", "outputs", "mr-loops", "mr-table", "mr-fx", "mr-fv"])]
        which: String,
    },
}

/// Options of `run --executor slurm`, passed to `sbatch`.
#[derive(clap::Args, Debug)]
pub struct SlurmArgs {
    /// Slurm partition.
    #[arg(long)]
    pub partition: Option<String>,
    /// Slurm account.
    #[arg(long)]
    pub account: Option<String>,
    /// Time limit per node job (sbatch --time).
    #[arg(long)]
    pub time: Option<String>,
    /// Memory per node job (sbatch --mem).
    #[arg(long)]
    pub mem: Option<String>,
    /// CPUs per node job (sbatch --cpus-per-task).
    #[arg(long)]
    pub cpus_per_task: Option<u32>,
    /// A further sbatch argument, as given (repeatable).
    #[arg(long, value_name = "ARG", allow_hyphen_values = true)]
    pub sbatch_arg: Vec<String>,
    /// Print the job ids and exit instead of waiting.
    #[arg(long)]
    pub no_wait: bool,
}

/// Arguments of `susplab metrics`.
#[derive(clap::Args, Debug)]
pub struct MetricsArgs {
    /// Sprung mass [kg].
    #[arg(long, allow_hyphen_values = true)]
    pub mass_kg: f64,
    /// Suspension stiffness [N/m].
    #[arg(long, allow_hyphen_values = true)]
    pub ks: f64,
    /// Suspension damping [N·s/m].
    #[arg(long, allow_hyphen_values = true)]
    pub cs: f64,
    /// Road roughness S0 [m³].
    #[arg(long, allow_hyphen_values = true)]
    pub roughness: f64,
    /// Speed [km/h].
    #[arg(long, allow_hyphen_values = true)]
    pub speed_kmh: f64,
    /// Unsprung mass [kg].
    #[arg(long, default_value_t = 45.45, allow_hyphen_values = true)]
    pub mus_kg: f64,
    /// Tire stiffness [N/m].
    #[arg(long, default_value_t = 170e3, allow_hyphen_values = true)]
    pub kt: f64,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// A failure with its exit code.
pub struct Failure {
    code: u8,
    message: String,
}

impl Failure {
    fn input(message: impl std::fmt::Display) -> Self {
        Self {
            code: 2,
            message: message.to_string(),
        }
    }
    fn run(message: impl std::fmt::Display) -> Self {
        Self {
            code: 1,
            message: message.to_string(),
        }
    }
}

impl From<ExperimentError> for Failure {
    fn from(e: ExperimentError) -> Self {
        Failure::input(e)
    }
}

/// Entry point used by `main`.
pub fn main_with(args: impl IntoIterator<Item = String>) -> ExitCode {
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) if e.use_stderr() => {
            // One line, like every other input error: clap's first
            // paragraph names the argument, its `tip:` lines suggest the
            // nearest one (`--job` → `--jobs`); the usage is a --help away.
            let text = e.render().to_string();
            let mut lines = text.lines().map(str::trim).skip_while(|l| l.is_empty());
            let mut one: Vec<&str> = lines.by_ref().take_while(|l| !l.is_empty()).collect();
            one.extend(lines.filter(|l| l.starts_with("tip:")));
            eprintln!("{} (see `susplab --help`)", one.join("; "));
            return ExitCode::from(2);
        }
        Err(e) => {
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
    };
    match dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}

/// Loads an experiment (the embedded default when none is named) and
/// expands it; every error names the file, the field's position and the
/// fix, before any stage runs.
/// Loads as [`load_text`] and prints the plausibility warnings of its
/// `warnings` nodes (the values its reports print); under `strict` one not
/// acknowledged in the file is an error. Returns them as lines for the
/// manifest.
fn load_checked(
    path: &Option<PathBuf>,
    strict: bool,
) -> Result<(Experiment, Dag, Vec<String>), Failure> {
    let (exp, dag, text, file) = load_text(path)?;
    let mut seen = std::collections::BTreeSet::new();
    let mut open = vec![];
    let mut lines = vec![];
    let mut fields = vec![];
    for node in dag.nodes.iter().filter(|n| n.stage.name == "warnings") {
        let p: crate::nodes::warnings::Params = serde_json::from_value(node.params.clone())
            .map_err(|e| Failure::run(format!("warnings node: {e}")))?;
        for w in p.warnings {
            if !seen.insert((w.field.clone(), w.message.clone())) {
                continue;
            }
            fields.push(w.field.clone());
            // A variant's own warning says which variant has it.
            let message = if node.variant.is_empty() {
                w.message.clone()
            } else {
                format!("variant `{}`: {}", node.variant, w.message)
            };
            let at = ExperimentError::at(&file, &text, w.field.clone(), message);
            match &w.acknowledged {
                Some(why) => lines.push(("note", format!("{at} (acknowledged: {why})"))),
                None => {
                    open.push(at.to_string());
                    lines.push(("warning", at.to_string()));
                }
            }
        }
    }
    let fields: Vec<&str> = fields.iter().map(String::as_str).collect();
    for (field, message) in exp.stale_acknowledgements(&fields) {
        let at = ExperimentError::at(&file, &text, field, message).to_string();
        open.push(at.clone());
        lines.push(("warning", at));
    }
    if strict && !open.is_empty() {
        return Err(Failure::input(format!(
            "{} (--strict: {} warning(s) not acknowledged in the file's `acknowledge:` in all)",
            open[0],
            open.len()
        )));
    }
    // An acknowledged warning is expected: said as a note.
    for (kind, l) in &lines {
        eprintln!("{kind}: {l}");
    }
    Ok((exp, dag, lines.into_iter().map(|(_, l)| l).collect()))
}

fn load_text(path: &Option<PathBuf>) -> Result<(Experiment, Dag, String, PathBuf), Failure> {
    // A shipped experiment may be named without its folder and extension.
    let path = path.as_ref().map(|p| {
        let shipped = Path::new("experiments").join(p).with_extension("yaml");
        if !p.exists() && p.extension().is_none() && shipped.exists() {
            shipped
        } else {
            p.clone()
        }
    });
    let (text, file) = match &path {
        Some(p) => (
            std::fs::read_to_string(p).map_err(|e| {
                Failure::input(format!(
                    "{}: cannot read the experiment file: {e}; check the path (shipped experiments are in experiments/)",
                    p.display()
                ))
            })?,
            p.clone(),
        ),
        None => (
            EMBEDDED_DEFAULT.to_string(),
            PathBuf::from("<embedded experiments/quick.yaml>"),
        ),
    };
    let exp = Experiment::parse(&text, &file)?;
    let dag = crate::nodes::build(&exp)
        .map_err(|e| Failure::from(ExperimentError::at(&file, &text, e.field, e.message)))?;
    Ok((exp, dag, text, file))
}

/// The results folder of `arg`: a folder holding published results, an
/// experiment file or shipped name (its folder under the data folder), or
/// `<experiment>/<variant>` of a field sweep.
fn results_dir(ws: &Workspace, arg: &str) -> Result<PathBuf, Failure> {
    let p = Path::new(arg);
    if p.is_dir() {
        return Ok(p.to_path_buf());
    }
    let named = ws.experiment_dir(arg);
    if named.is_dir() {
        return Ok(named);
    }
    let shipped = Path::new("experiments").join(arg).with_extension("yaml");
    let file = if p.is_file() {
        p.to_path_buf()
    } else {
        shipped
    };
    if file.is_file() {
        let exp = Experiment::load(&file).map_err(Failure::from)?;
        let dir = ws.experiment_dir(&exp.name);
        if dir.is_dir() {
            return Ok(dir);
        }
        return Err(Failure::input(format!(
            "{arg}: no results in {} yet: run it first (`susplab run {arg}`)",
            dir.display()
        )));
    }
    Err(Failure::input(format!(
        "{arg}: neither a results folder, an experiment file, nor an experiment under {} (a field sweep's variant is `<experiment>/<variant>`)",
        ws.experiment_dir("").display()
    )))
}

/// What `run` ends with: the computed headline (the controllers' or
/// events' headline file, else Tables 4-x's whole-course improvements at
/// the middle mass), where the tables and the report are, and a word when
/// the run is too small to be a result.
fn headline(ws: &Workspace, exp: &Experiment) -> Vec<String> {
    let dir = ws.experiment_dir(&exp.name);
    let mut out = vec![];
    if !exp.variants.is_empty() {
        out.push(format!(
            "variants in {}: {}; compare two with `susplab compare {}/{} {}/{}`",
            dir.display(),
            exp.variants
                .iter()
                .map(|v| v.dir.as_str())
                .collect::<Vec<_>>()
                .join(", "),
            exp.name,
            exp.variants[0].dir,
            exp.name,
            exp.variants[exp.variants.len().min(2) - 1].dir,
        ));
        return out;
    }
    for f in ["controllers_headline.md", "events_headline.md"] {
        if let Ok(t) = std::fs::read_to_string(dir.join(f)) {
            out.extend(t.lines().take(40).map(str::to_string));
        }
    }
    if out.is_empty()
        && let Ok((t, _, _)) = crate::lake::Lake::read_path(&dir.join("tables_4.parquet"))
        && let (Ok(c), Ok(m), Ok(p), Ok(su), Ok(me), Ok(imp), Ok(lo), Ok(hi), Ok(n)) = (
            t.strs("course"),
            t.f64s("mass_kg"),
            t.strs("part"),
            t.strs("suspension"),
            t.strs("metric"),
            t.opt_f64s("improvement_pct"),
            t.opt_f64s("improvement_ci95_low"),
            t.opt_f64s("improvement_ci95_high"),
            t.i64s("n_seeds"),
        )
    {
        let masses = &exp.sweep.mass_kg;
        let mid = masses[masses.len() / 2];
        out.push(format!(
            "headline: improvement of the semi-active car over passive [%], whole course, {mid} kg, mean [95 % interval]"
        ));
        for i in 0..t.num_rows() {
            if m[i] == mid && p[i] == "whole" && su[i] == "semi_active" {
                let cell = match (imp[i], lo[i], hi[i]) {
                    (Some(v), Some(a), Some(b)) if n[i] >= 3 => {
                        format!("{v:+.1} [{a:+.1}, {b:+.1}]")
                    }
                    (Some(v), _, _) => format!("{v:+.1} ({} seed(s): no interval)", n[i]),
                    _ => "—".into(),
                };
                out.push(format!("  {:<10} {:<28} {cell}", c[i], me[i]));
            }
        }
        out.extend(implausible_results(exp, &t));
    }
    for f in ["tables.md", crate::nodes::html::PAGE] {
        let p = dir.join(f);
        if p.exists() {
            out.push(format!("  {}", p.display()));
        }
    }
    if exp.sweep.seed.count() < 3 && !out.is_empty() {
        out.push(format!(
            "  ({} road seed(s): a smoke test, not a result; `make thesis` runs the reproduction)",
            exp.sweep.seed.count()
        ));
    }
    out
}

/// Results that no linear quarter car on a real road should give, each as
/// a warning line: a whole-course RMS sprung acceleration above 1 g
/// (9.81 m/s²; ISO 2631-1 calls 2 m/s² "extremely uncomfortable"), or an
/// RMS dynamic tyre deflection above half the static one,
/// `g (m_s + m_us) / k_t` — then the tyre leaves the road in a few per cent
/// of the time (Gaussian: P(x > 2σ) ≈ 2.3 %), which the linear tyre does
/// not model. Both point at the vehicle or the road, not at the controller.
fn implausible_results(exp: &Experiment, t: &crate::table::Table) -> Vec<String> {
    const G: f64 = 9.81;
    let (Ok(c), Ok(m), Ok(p), Ok(su), Ok(me), Ok(mean)) = (
        t.strs("course"),
        t.f64s("mass_kg"),
        t.strs("part"),
        t.strs("suspension"),
        t.strs("metric"),
        t.f64s("mean"),
    ) else {
        return vec![];
    };
    let v = &exp.vehicle;
    let mut out = vec![];
    for i in 0..t.num_rows() {
        if p[i] != "whole" {
            continue;
        }
        let static_defl = G * (m[i] + v.unsprung_mass_kg) / v.tire_stiffness_n_per_m;
        let why = match me[i].as_str() {
            "sprung_accel_rms" if mean[i] > G => {
                format!("RMS sprung acceleration {:.1} m/s² is above 1 g", mean[i])
            }
            "tire_deflection_rms" if mean[i] > 0.5 * static_defl => format!(
                "RMS tyre deflection {:.4} m is above half the static {:.4} m: the tyre would leave the road",
                mean[i], static_defl
            ),
            _ => continue,
        };
        out.push(format!(
            "warning: implausible result ({} kg, {}, {}): {why}; check `vehicle` and the course's `s0` (units: N/m, m³)",
            m[i], c[i], su[i]
        ));
    }
    out.truncate(6);
    out
}

fn stages_of(names: &[String]) -> Result<Vec<String>, Failure> {
    names
        .iter()
        .map(|n| {
            crate::nodes::stage(n)
                .map(|s| s.name.to_string())
                .ok_or_else(|| {
                    let all: Vec<&str> = crate::nodes::STAGES.iter().map(|s| s.name).collect();
                    Failure::input(format!(
                        "--force {n}: unknown stage; the stages are {}",
                        all.join(", ")
                    ))
                })
        })
        .collect()
}

/// `run --executor slurm`: the experiment file is passed to every job, so
/// the embedded default is written to the data folder first.
fn run_slurm(
    ws: &Workspace,
    exp: &Experiment,
    dag: &Dag,
    experiment: &Option<PathBuf>,
    warnings: &[String],
    a: SlurmArgs,
    quiet: bool,
) -> Result<(), Failure> {
    let (_, _, text, file) = load_text(experiment)?;
    let file = if experiment.is_some() {
        file
    } else {
        let p = ws.data.join("slurm").join("quick.yaml");
        if let Some(d) = p.parent() {
            std::fs::create_dir_all(d)
                .map_err(|e| Failure::run(format!("{}: {e}", d.display())))?;
        }
        crate::fsutil::write_atomic(&p, text.as_bytes())
            .map_err(|e| Failure::run(format!("{}: {e}", p.display())))?;
        p
    };
    let opts = crate::slurm::SlurmOptions {
        partition: a.partition,
        account: a.account,
        time: a.time,
        mem: a.mem,
        cpus_per_task: a.cpus_per_task,
        sbatch_args: a.sbatch_arg,
        no_wait: a.no_wait,
        quiet,
    };
    crate::slurm::submit(ws, exp, dag, &file, warnings, &opts).map_err(Failure::run)
}

fn dispatch(cli: Cli) -> Result<(), Failure> {
    let ws = Workspace::new(&cli.data);
    match cli.command {
        Command::Run {
            experiment,
            jobs,
            force,
            node,
            executor,
            slurm,
        } => {
            let (exp, dag, warnings) = load_checked(&experiment, cli.strict)?;
            let force = stages_of(&force)?;
            if executor == "slurm" {
                return run_slurm(&ws, &exp, &dag, &experiment, &warnings, slurm, cli.quiet);
            }
            let obs = crate::progress::for_stderr(cli.quiet);
            let jobs = jobs.unwrap_or(0);
            let opts = RunOptions {
                force,
                only: node,
                jobs,
                warnings,
            };
            let summary = exec::run(&ws, &exp, &dag, &opts, obs.as_ref()).map_err(Failure::run)?;
            for (label, why) in &summary.failed_verification {
                eprintln!("susplab: recomputed {label}: its lake file failed verification ({why})");
            }
            if let Some(why) = &summary.manifest_not_updated {
                eprintln!(
                    "susplab: every result was cached and is unchanged, but manifest.json could not be updated ({why}): the data folder is read-only"
                );
            }
            if !cli.quiet {
                let split: Vec<String> = summary
                    .stage_cpu_seconds
                    .iter()
                    .map(|(s, t)| format!("{s} {t:.2}s"))
                    .collect();
                let total: f64 = summary.stage_cpu_seconds.values().sum();
                let others = if summary.by_others > 0 {
                    format!(", {} computed by another run", summary.by_others)
                } else {
                    String::new()
                };
                eprintln!(
                    "susplab: {} computed, {} cached{others}; results in {}{}",
                    summary.computed,
                    summary.cached,
                    ws.experiment_dir(&exp.name).display(),
                    if split.is_empty() {
                        String::new()
                    } else {
                        format!(
                            " (cpu time per stage: {}; total {total:.2}s)",
                            split.join(", ")
                        )
                    }
                );
            }
            if !cli.quiet {
                for l in headline(&ws, &exp) {
                    eprintln!("{l}");
                }
            }
            Ok(())
        }
        Command::Report {
            experiment,
            open,
            jobs,
        } => report(&ws, &experiment, open, jobs, cli.quiet, cli.strict),
        Command::Publish { experiment } => {
            let (exp, dag, warnings) = load_checked(&experiment, cli.strict)?;
            crate::slurm::publish(&ws, &exp, &dag, &warnings).map_err(Failure::run)
        }
        Command::Plan {
            experiment,
            json,
            verbose,
            against,
        } => {
            let (exp, dag, _) = load_checked(&experiment, cli.strict)?;
            let plan = exec::plan(&ws, &exp, &dag, &[]);
            if let Some(other) = against {
                let (oexp, odag, _) = load_checked(&Some(other), cli.strict)?;
                for l in crate::planview::against(&exp.name, &dag, &oexp.name, &odag) {
                    println!("{l}");
                }
                return Ok(());
            }
            if !json && !verbose {
                for l in crate::planview::summary(&exp.name, &dag, &plan.status) {
                    println!("{l}");
                }
                return Ok(());
            }
            if json {
                let nodes: Vec<_> = dag
                    .nodes
                    .iter()
                    .zip(&plan.status)
                    .map(|(n, s)| {
                        json!({
                            "label": n.label, "stage": n.stage.name, "key": n.key,
                            "inputs": n.inputs.iter().map(|(r, i)| json!({"role": r, "key": dag.nodes[*i].key})).collect::<Vec<_>>(),
                            "cached": matches!(s, Status::Cached),
                            "reasons": match s { Status::Cached => vec![], Status::Stale(w) => w.clone() },
                        })
                    })
                    .collect();
                println!(
                    "{}",
                    serde_json::to_string_pretty(&json!({"experiment": exp.name, "nodes": nodes}))
                        .unwrap_or_default()
                );
            } else {
                let stale = plan
                    .status
                    .iter()
                    .filter(|s| matches!(s, Status::Stale(_)))
                    .count();
                println!(
                    "experiment {}: {} nodes, {} cached, {} to run",
                    exp.name,
                    dag.nodes.len(),
                    dag.nodes.len() - stale,
                    stale
                );
                for (n, s) in dag.nodes.iter().zip(&plan.status) {
                    let mut inputs: Vec<String> = n
                        .inputs
                        .iter()
                        .take(6)
                        .map(|(r, i)| format!("{r}={}", &dag.nodes[*i].key[..8]))
                        .collect();
                    if n.inputs.len() > 6 {
                        inputs.push(format!(
                            "… and {} more inputs (--json lists all)",
                            n.inputs.len() - 6
                        ));
                    }
                    match s {
                        Status::Cached => println!(
                            "  cached  {} {}  {}",
                            &n.key[..12],
                            n.label,
                            inputs.join(" ")
                        ),
                        Status::Stale(why) => {
                            println!(
                                "  run     {} {}  {}",
                                &n.key[..12],
                                n.label,
                                inputs.join(" ")
                            );
                            for w in why {
                                println!("            because {w}");
                            }
                        }
                    }
                }
            }
            Ok(())
        }
        Command::Compare { a, b, metric, part } => {
            let (da, db) = (results_dir(&ws, &a)?, results_dir(&ws, &b)?);
            let sa = crate::compare::Side::load(&da).map_err(Failure::input)?;
            let sb = crate::compare::Side::load(&db).map_err(Failure::input)?;
            let metrics: Vec<String> = if metric.is_empty() {
                crate::compare::DEFAULT_METRICS
                    .iter()
                    .map(|m| m.to_string())
                    .collect()
            } else {
                metric
            };
            let rows = crate::compare::compare(&sa, &sb, &metrics, &part);
            print!("{}", crate::compare::markdown(&sa, &sb, &rows));
            Ok(())
        }
        Command::Verify => {
            let entries = ws.lake.list().map_err(Failure::run)?;
            use rayon::prelude::*;
            let bad: Vec<(std::path::PathBuf, String)> = entries
                .par_iter()
                .filter_map(|e| {
                    ws.lake
                        .read(&e.stage, &e.key)
                        .err()
                        .map(|err| (e.path.clone(), err.to_string()))
                })
                .collect();
            for (p, why) in &bad {
                println!("FAILED {}: {why}", p.display());
            }
            println!(
                "verify: {} of {} lake files in {} check out; {} failed{}",
                entries.len() - bad.len(),
                entries.len(),
                ws.lake.lake_dir().display(),
                bad.len(),
                if bad.is_empty() {
                    ""
                } else {
                    " (the next run of an experiment that uses one recomputes it)"
                }
            );
            if bad.is_empty() {
                Ok(())
            } else {
                Err(Failure::run(format!(
                    "{} lake file(s) failed verification",
                    bad.len()
                )))
            }
        }
        Command::Status => {
            let entries = ws.lake.list().map_err(Failure::run)?;
            let bytes: u64 = entries.iter().map(|e| e.size_bytes).sum();
            println!(
                "lake {}: {} files, {:.1} MB",
                ws.lake.lake_dir().display(),
                entries.len(),
                bytes as f64 / 1e6
            );
            for m in ws.manifests() {
                let present = m
                    .nodes
                    .values()
                    .filter(|n| ws.lake.path_of(&n.stage, &n.key).exists())
                    .count();
                let state = match m.state {
                    exec::RunState::Complete if present == m.nodes.len() => "complete".to_string(),
                    exec::RunState::Complete => "incomplete (files deleted since)".to_string(),
                    exec::RunState::Failed => format!("failed ({} nodes)", m.failures.len()),
                    exec::RunState::Running => {
                        if crate::claims::process_alive(m.run.pid)
                            && m.run.host == crate::claims::host_name()
                        {
                            format!("running (pid {})", m.run.pid)
                        } else {
                            "interrupted".to_string()
                        }
                    }
                };
                println!(
                    "  {}: {state}: {} nodes, {} in the lake ({})",
                    m.experiment,
                    m.nodes.len(),
                    present,
                    ws.experiment_dir(&m.experiment).display()
                );
                for l in crate::slurm::status_lines(&ws, &m.experiment) {
                    println!("{l}");
                }
            }
            for (name, why) in ws.unreadable_manifests() {
                println!(
                    "  {name}: manifest unreadable ({why}); `gc` deletes nothing until it is rewritten (run the experiment again) or the folder is removed"
                );
            }
            Ok(())
        }
        Command::Show { target } => {
            let path = match show_target(&ws, &target)? {
                ShowTarget::Parquet(p) => p,
                ShowTarget::Other(text) => {
                    print!("{text}");
                    return Ok(());
                }
            };
            let (_, prov, info) = Lake::read_path(&path).map_err(Failure::run)?;
            println!(
                "file: {}\nrows: {}  row groups: {}  size: {} bytes",
                path.display(),
                info.rows,
                info.row_groups,
                info.size_bytes
            );
            println!("schema:\n{}", info.schema_description());
            println!(
                "provenance:\n  experiment: {}\n  stage: {}\n  key: {}\n  inputs: {}\n  susplab: {}\n  git commit: {}\n  params: {}",
                prov.experiment,
                prov.stage,
                prov.key,
                prov.input_keys.join(", "),
                prov.susplab_version,
                prov.git_commit.as_deref().unwrap_or("none recorded"),
                prov.params_json
            );
            Ok(())
        }
        Command::Gc { dry_run } => {
            let r = exec::gc(&ws, dry_run).map_err(Failure::run)?;
            for p in &r.removed {
                println!(
                    "{} {}",
                    if dry_run { "would remove" } else { "removed" },
                    p.display()
                );
            }
            if r.kept_claimed > 0 {
                println!(
                    "kept {} files of nodes a running experiment holds",
                    r.kept_claimed
                );
            }
            println!(
                "{} {} files, {:.1} MB",
                if dry_run { "would free" } else { "freed" },
                r.removed.len(),
                r.bytes as f64 / 1e6
            );
            Ok(())
        }
        Command::Metrics(a) => metrics(&a),
        Command::Defaults { section } => {
            print!(
                "{}",
                crate::reference::defaults_yaml(section.as_deref()).map_err(Failure::input)?
            );
            Ok(())
        }
        Command::Docs { which } => {
            match which.as_str() {
                "outputs" => print!(
                    "{}",
                    crate::nodes::docs::outputs_markdown(std::path::Path::new("experiments"))
                ),
                "mr-loops" => print!("{}", crate::mr_loops::csv()),
                "mr-table" => print!("{}", crate::mr_loops::table()),
                "mr-fx" => print!("{}", crate::mr_loops::svg(false)),
                "mr-fv" => print!("{}", crate::mr_loops::svg(true)),
                _ => print!("{}", crate::reference::markdown()),
            }
            Ok(())
        }
    }
}

/// What `susplab show` was pointed at.
enum ShowTarget {
    /// A Parquet file to describe with its schema and provenance.
    Parquet(PathBuf),
    /// Any other output, already described.
    Other(String),
}

/// Resolves `show`'s argument: an existing path (a non-Parquet output is
/// described by its kind, size and how to open it), a node label
/// `<experiment>/<stage>/<label>` or `<experiment>/<file>` under
/// `data/experiments/`, or a lake key prefix.
fn show_target(ws: &Workspace, target: &str) -> Result<ShowTarget, Failure> {
    let mut path = PathBuf::from(target);
    if !path.exists() {
        let under = ws.data.join("experiments");
        let label = [under.join(format!("{target}.parquet")), under.join(target)]
            .into_iter()
            .find(|p| p.is_file());
        if let Some(p) = label {
            path = p;
        } else {
            let hits: Vec<_> = ws
                .lake
                .list()
                .map_err(Failure::run)?
                .into_iter()
                .filter(|e| e.key.starts_with(target) || e.stage == target)
                .collect();
            let stages: std::collections::BTreeSet<&str> =
                hits.iter().map(|e| e.stage.as_str()).collect();
            match hits.as_slice() {
                [one] => path = one.path.clone(),
                [] => {
                    return Err(Failure::input(format!(
                        "{target}: no such file, node label (e.g. thesis/evaluate/504.5kg_course1_s0) or lake key"
                    )));
                }
                _ if stages.len() == 1 && stages.contains(target) => {
                    return Err(Failure::input(format!(
                        "{target}: a stage with {} lake files; give a node label such as <experiment>/{target}/<label> or a key prefix",
                        hits.len()
                    )));
                }
                _ => {
                    return Err(Failure::input(format!(
                        "{target}: {} lake keys start with it; give more digits",
                        hits.len()
                    )));
                }
            }
        }
    }
    let size = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let kind = match ext.as_str() {
        "parquet" => return Ok(ShowTarget::Parquet(path)),
        "rrd" => "a rerun recording (time histories); open it with `rerun FILE` (viewer 0.36)",
        "md" => "a Markdown report",
        "html" => "a self-contained HTML report; open it in a browser",
        "svg" => "an SVG figure",
        "png" => "a PNG image",
        "json" => "a JSON document",
        "yaml" | "yml" => "a YAML document",
        "csv" => "a CSV profile or table",
        _ => {
            // Unknown extension: a Parquet file under another name still
            // gets its schema; anything else is described by its size.
            let mut magic = [0u8; 4];
            let is_parquet = std::fs::File::open(&path)
                .and_then(|mut f| std::io::Read::read_exact(&mut f, &mut magic))
                .is_ok()
                && &magic == b"PAR1";
            if is_parquet {
                return Ok(ShowTarget::Parquet(path));
            }
            "a file susplab does not describe"
        }
    };
    let mut text = format!(
        "file: {}\nkind: {kind}\nsize: {size} bytes\n",
        path.display()
    );
    if matches!(ext.as_str(), "md" | "yaml" | "yml" | "csv" | "json") {
        let body = std::fs::read_to_string(&path).unwrap_or_default();
        let lines: Vec<&str> = body.lines().collect();
        text.push_str(&format!("lines: {}\n", lines.len()));
        if ext == "md" {
            let heads: Vec<&str> = lines
                .iter()
                .copied()
                .filter(|l| l.starts_with('#'))
                .collect();
            text.push_str(&format!("sections: {}\n", heads.len()));
            for h in heads.iter().take(40) {
                text.push_str(&format!("  {h}\n"));
            }
        }
    }
    Ok(ShowTarget::Other(text))
}

/// `susplab report`: runs the experiment, prints the report's path (as
/// reached through the experiment folder, so its relative links hold) and
/// opens it on request.
fn report(
    ws: &Workspace,
    experiment: &Option<PathBuf>,
    open: bool,
    jobs: Option<usize>,
    quiet: bool,
    strict: bool,
) -> Result<(), Failure> {
    let (exp, dag, warnings) = load_checked(experiment, strict)?;
    let obs = crate::progress::for_stderr(quiet);
    let opts = RunOptions {
        force: vec![],
        only: None,
        jobs: jobs.unwrap_or(0),
        warnings,
    };
    let summary = exec::run(ws, &exp, &dag, &opts, obs.as_ref()).map_err(Failure::run)?;
    if let Some(why) = &summary.manifest_not_updated {
        eprintln!(
            "susplab: every result was cached and is unchanged, but manifest.json could not be updated ({why}): the data folder is read-only"
        );
    }
    if !quiet {
        eprintln!(
            "susplab: {} computed, {} cached",
            summary.computed, summary.cached
        );
    }
    let page = ws.experiment_dir(&exp.name).join(crate::nodes::html::PAGE);
    if !page.exists() {
        return Err(Failure::run(format!(
            "{}: the run finished but wrote no report",
            page.display()
        )));
    }
    let page = std::path::absolute(&page).unwrap_or(page);
    println!("{}", page.display());
    if open {
        match std::process::Command::new("xdg-open").arg(&page).status() {
            Ok(s) if s.success() => {}
            Ok(s) => {
                eprintln!("susplab: xdg-open exited with {s}; open the file above in a browser")
            }
            Err(_) => {
                eprintln!("susplab: xdg-open is not installed; open the file above in a browser")
            }
        }
    }
    Ok(())
}

fn metrics(a: &MetricsArgs) -> Result<(), Failure> {
    use stages::{freq, road, vehicle};
    let v = vehicle::Vehicle::new(a.mass_kg, a.mus_kg, a.kt)
        .map_err(|e| Failure::input(flag_error(e)))?;
    let s = vehicle::Suspension::new(a.ks, a.cs).map_err(|e| Failure::input(flag_error(e)))?;
    stages::error::positive("speed", "speed_kmh", a.speed_kmh, "km/h")
        .map_err(|e| Failure::input(flag_error(e)))?;
    let r = road::RoadInput::new(a.roughness, a.speed_kmh / 3.6)
        .map_err(|e| Failure::input(flag_error(e)))?;
    let m = freq::metrics(&vehicle::QuarterCar::new(v, s), r);
    if a.json {
        println!(
            "{}",
            json!({
                "sprung_accel_rms": m.sprung_accel_rms,
                "sprung_accel_weighted_rms": m.sprung_accel_weighted_rms,
                "suspension_deflection_rms": m.suspension_deflection_rms,
                "tire_deflection_rms": m.tire_deflection_rms,
                "unsprung_accel_rms": m.unsprung_accel_rms,
                "natural_frequency_hz": m.natural_frequency_hz,
            })
        );
    } else {
        println!("sprung_accel_rms           {:.6} m/s^2", m.sprung_accel_rms);
        println!(
            "sprung_accel_weighted_rms  {:.6} m/s^2 (ISO 2631-1 Wk, one-third octaves)",
            m.sprung_accel_weighted_rms
        );
        println!(
            "suspension_deflection_rms  {:.6} m",
            m.suspension_deflection_rms
        );
        println!("tire_deflection_rms        {:.6} m", m.tire_deflection_rms);
        println!(
            "unsprung_accel_rms         {:.6} m/s^2",
            m.unsprung_accel_rms
        );
        println!(
            "natural_frequency_hz       {:.6} Hz",
            m.natural_frequency_hz
        );
    }
    Ok(())
}

/// Maps a domain error's symbol to the flag that carries it.
fn flag_error(e: stages::ModelError) -> String {
    let flag = match e.symbol {
        "ms" => "--mass-kg",
        "mus" => "--mus-kg",
        "kt" => "--kt",
        "ks" => "--ks",
        "cs" => "--cs",
        "S0" => "--roughness",
        _ => "--speed-kmh",
    };
    format!("{flag}: {e}")
}
