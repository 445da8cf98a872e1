//! # NSGA-II: elitist multi-objective genetic algorithm
//!
//! A real-coded implementation of NSGA-II (Deb et al. 2002) for box-bounded
//! problems. **All objectives are minimised**; callers negate what they
//! maximise.
//!
//! ## Algorithm
//!
//! 1. *Initialisation.* `N` designs drawn uniformly in the bounds, evaluated,
//!    and ranked as below (generation 1).
//! 2. *Ranking.* Fast non-dominated sorting
//!    ([`crate::pareto::non_dominated_sort`]: Deb's fronts, computed by
//!    ENS-SS) gives each design its front index (rank, 0 = best). With
//!    constraints ([`Problem::constraint_violation`]) the ranking follows
//!    Deb's constrained domination (Deb 2000; Deb et al. 2002, §VI): the
//!    feasible designs (violation 0) are sorted into fronts as above, and
//!    after the last of them come the infeasible ones, one front per
//!    distinct violation in increasing order. So a feasible design beats an
//!    infeasible one, of two infeasible designs the smaller violation wins,
//!    and of two feasible ones Pareto dominance decides; the tournament's
//!    rank comparison below applies exactly this order. Within a
//!    front the crowding distance ([`crowding_distance`]) measures how
//!    isolated a design is: per objective, the front is sorted, the two
//!    extremes get `+∞`, every other design adds the gap between its
//!    neighbours divided by the front's range in that objective.
//! 3. *Selection.* Binary tournaments under the crowded-comparison order:
//!    lower rank wins; equal ranks go to the larger crowding distance;
//!    remaining ties are broken by a fair coin. Competitors are drawn by
//!    walking through fresh random permutations of the population, so every
//!    design enters the same number of tournaments (Deb's scheme).
//! 4. *Variation.* Each pair of winners mates with probability
//!    `crossover_prob` by simulated binary crossover (SBX, Deb & Agrawal
//!    1995) with distribution index `sbx_eta`, in the bounded form of Deb's
//!    reference code and pymoo: each variable is crossed with probability
//!    [`SBX_VARIABLE_PROB`] and the two child values are exchanged with
//!    probability [`SBX_SWAP_PROB`]. Otherwise the children are copies of the
//!    parents. Every child then undergoes bounded polynomial mutation
//!    (Deb & Goyal 1996, in the form used by Deb's code and pymoo) with
//!    distribution index `mutation_eta`, each variable mutating with
//!    probability `mutation_prob` (default `1/n_vars`).
//!    Children identical (bit for bit) to a current population member or to
//!    an earlier child are discarded and mating is repeated, as pymoo's
//!    duplicate elimination does, up to [`MAX_MATING_ATTEMPTS`] rounds.
//! 5. *Survival.* Parents and children (`N + N`) are ranked together and the
//!    best `N` kept front by front; the front that does not fit whole is cut
//!    by descending crowding distance ((μ + λ) elitism).
//! 6. Repeat 3–5 until `generations` generations have been evaluated.
//!
//! `generations` counts the initial population as generation 1, as pymoo's
//! `n_gen` does, so a run evaluates at most `population × generations`
//! designs.
//!
//! Besides the final population, the run keeps an **archive** of every
//! non-dominated feasible design it evaluated (see
//! [`Nsga2Result::archive`]).
//!
//! A problem without constraints (the default violation 0 everywhere) runs
//! through exactly the unconstrained code path: same ranking, same random
//! draws, bit-identical results.
//!
//! ## Operators
//!
//! For parents `y₁ < y₂` of one variable with bounds `[l, u]`, `δ = y₂ − y₁`,
//! `η = sbx_eta` and one uniform `ρ ∈ [0, 1)`, SBX forms
//!
//! `β = 1 + 2 (y₁ − l)/δ` (for child 1) or `1 + 2 (u − y₂)/δ` (child 2),
//! `α = 2 − β^−(η+1)`,
//! `β_q = (ρα)^(1/(η+1))` if `ρ ≤ 1/α`, else `(1/(2 − ρα))^(1/(η+1))`,
//!
//! `c₁ = ½[(y₁ + y₂) − β_q δ]`, `c₂ = ½[(y₁ + y₂) + β_q δ]`, each clipped to
//! `[l, u]`. Far from the bounds `α → 2` and `β_q` follows the SBX spread
//! density `½(η+1)β^η` (`β ≤ 1`), `½(η+1)β^−(η+2)` (`β > 1`). Variables whose
//! parents differ by at most `1e-14` are not crossed.
//!
//! Polynomial mutation of `x ∈ [l, u]` with `η = mutation_eta`,
//! `δ₁ = (x − l)/(u − l)`, `δ₂ = (u − x)/(u − l)` and uniform `ρ`:
//!
//! `δ_q = [2ρ + (1 − 2ρ)(1 − δ₁)^(η+1)]^(1/(η+1)) − 1` if `ρ ≤ ½`,
//! `δ_q = 1 − [2(1 − ρ) + 2(ρ − ½)(1 − δ₂)^(η+1)]^(1/(η+1))` otherwise,
//!
//! `x' = clip(x + δ_q (u − l), l, u)`; the bound terms make the perturbation
//! land inside `[l, u]` without piling up on the bounds.
//!
//! ## Defaults (pymoo's `NSGA2`)
//!
//! | parameter | default |
//! |---|---|
//! | population `N` (= offspring per generation) | 100 |
//! | generations (including the initial one) | 100 |
//! | SBX distribution index `sbx_eta` | 15 |
//! | crossover probability per pair `crossover_prob` | 0.9 |
//! | per-variable SBX / exchange probabilities | 0.5 / 0.5 (constants) |
//! | polynomial mutation index `mutation_eta` | 20 |
//! | per-variable mutation probability `mutation_prob` | `None` = `1/n_vars` |
//! | seed | 0 |
//!
//! ## Determinism
//!
//! All randomness comes from one `ChaCha8Rng::seed_from_u64(seed)` stream
//! consumed in a fixed order, and the evaluation is single-threaded: the same
//! problem, configuration and seed give bit-identical results (on a given
//! platform; `powf` comes from the platform's maths library).
//!
//! Non-finite bounds are rejected. `NaN` objective values are replaced by
//! `+∞` (the worst value) before ranking and archiving, so a failing design
//! can never look good.
//!
//! ## References
//!
//! * K. Deb, A. Pratap, S. Agarwal, T. Meyarivan (2002), "A fast and elitist
//!   multiobjective genetic algorithm: NSGA-II", *IEEE Trans. Evol. Comput.*
//!   6(2), 182–197.
//! * K. Deb, R. B. Agrawal (1995), "Simulated binary crossover for continuous
//!   search space", *Complex Systems* 9(2), 115–148.
//! * K. Deb, M. Goyal (1996), "A combined genetic adaptive search (GeneAS)
//!   for engineering design", *Computer Science and Informatics* 26(4),
//!   30–45.
//! * J. Blank, K. Deb (2020), "pymoo: multi-objective optimization in
//!   Python", *IEEE Access* 8, 89497–89509 (defaults and bounded operators).
//! * A. Guttman (1984), "R-trees: a dynamic index structure for spatial
//!   searching", *SIGMOD '84*, 47–57 (the blocked archive).
//! * K. Deb (2000), "An efficient constraint handling method for genetic
//!   algorithms", *Comput. Methods Appl. Mech. Engrg.* 186, 311–338
//!   (constrained domination).
//! * T. T. Binh, U. Korn (1997), "MOBES: a multiobjective evolution
//!   strategy for constrained optimization problems", *Proc. 3rd Int. Conf.
//!   Genetic Algorithms (Mendel 97)*, 176–182 (the constrained test
//!   problem).
//! * E. Zitzler, K. Deb, L. Thiele (2000), "Comparison of multiobjective
//!   evolutionary algorithms: empirical results", *Evol. Comput.* 8(2),
//!   173–195 (the ZDT test problems used in the tests).

use std::collections::HashSet;
use std::hash::{BuildHasherDefault, Hasher};

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::pareto::fast_non_dominated_sort;

/// A box-bounded multi-objective minimisation problem.
///
/// `Sync` so that callers may share one problem between threads running
/// independent optimisations; [`nsga2`] itself evaluates sequentially.
pub trait Problem: Sync {
    /// Number of decision variables (must be ≥ 1).
    fn n_vars(&self) -> usize;
    /// Number of objectives (must be ≥ 1).
    fn n_objs(&self) -> usize;
    /// Lower and upper bound per variable.
    fn bounds(&self) -> (Vec<f64>, Vec<f64>);
    /// Objective values (all minimised) of design `x` into `out` (len n_objs).
    ///
    /// Must be deterministic: the archive treats two bit-identical designs as
    /// one.
    fn evaluate(&self, x: &[f64], out: &mut [f64]);
    /// Objective values of several designs: `out[k]` (len n_objs) for
    /// `xs[k]`. Must give exactly what [`Problem::evaluate`] gives design by
    /// design; a problem overrides it when evaluating designs together is
    /// faster (several designs per pass over a frequency grid). The GA calls
    /// it with chunks of [`BATCH`] designs.
    fn evaluate_batch(&self, xs: &[Vec<f64>], out: &mut [Vec<f64>]) {
        for (x, o) in xs.iter().zip(out.iter_mut()) {
            self.evaluate(x, o);
        }
    }
    /// Total constraint violation of design `x`: 0 when `x` is feasible,
    /// otherwise a positive measure of how far it is from feasibility (e.g.
    /// the sum of `max(0, g_j(x))` over constraints `g_j <= 0`). Values
    /// `<= 0` count as feasible, `NaN` as `+∞`. The default has no
    /// constraints.
    fn constraint_violation(&self, _x: &[f64]) -> f64 {
        0.0
    }
}

/// Probability that SBX crosses a given variable of a mating pair
/// (Deb's reference code; pymoo's `prob_var`).
pub const SBX_VARIABLE_PROB: f64 = 0.5;

/// Probability that SBX exchanges the two child values of a crossed variable
/// (Deb's reference code; pymoo's `prob_bin`).
pub const SBX_SWAP_PROB: f64 = 0.5;

/// Parents closer than this in a variable are not crossed in it.
pub const SBX_MIN_PARENT_GAP: f64 = 1e-14;

/// Smallest accepted population.
pub const MIN_POPULATION: usize = 4;

/// Mating rounds per generation before giving up on filling the offspring
/// batch with designs not already present (pymoo's `n_max_iterations`).
/// Falling short only happens for degenerate settings (e.g. both
/// probabilities zero); the generation then continues with fewer children.
pub const MAX_MATING_ATTEMPTS: usize = 100;

/// NSGA-II settings; see the module documentation for their meaning.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Nsga2Config {
    /// Population size `N`, also the number of offspring per generation.
    /// At least [`MIN_POPULATION`]; odd sizes are fine (the second child of
    /// the last pair is dropped).
    pub population: usize,
    /// Number of generations including the initial population (≥ 1), as
    /// pymoo's `n_gen`.
    pub generations: usize,
    /// SBX distribution index `η_c` (> 0, finite); larger keeps children
    /// closer to their parents.
    pub sbx_eta: f64,
    /// Probability in `[0, 1]` that a selected pair is crossed at all.
    pub crossover_prob: f64,
    /// Polynomial-mutation distribution index `η_m` (> 0, finite).
    pub mutation_eta: f64,
    /// Per-variable mutation probability in `[0, 1]`; `None` means
    /// `1 / n_vars`.
    pub mutation_prob: Option<f64>,
    /// Seed of the `ChaCha8Rng` stream.
    pub seed: u64,
}

impl Default for Nsga2Config {
    /// pymoo's defaults: 100 designs, 100 generations, SBX η = 15 with
    /// probability 0.9, polynomial mutation η = 20 with probability
    /// `1/n_vars`, seed 0.
    fn default() -> Self {
        Self {
            population: 100,
            generations: 100,
            sbx_eta: 15.0,
            crossover_prob: 0.9,
            mutation_eta: 20.0,
            mutation_prob: None,
            seed: 0,
        }
    }
}

impl Nsga2Config {
    /// Checks the settings that do not depend on the problem.
    pub fn validate(&self) -> Result<(), GaError> {
        if self.population < MIN_POPULATION {
            return Err(GaError::PopulationTooSmall {
                population: self.population,
                min: MIN_POPULATION,
            });
        }
        if self.generations == 0 {
            return Err(GaError::NoGenerations);
        }
        for (name, value) in [
            ("sbx_eta", self.sbx_eta),
            ("mutation_eta", self.mutation_eta),
        ] {
            if !value.is_finite() || value <= 0.0 {
                return Err(GaError::InvalidEta { name, value });
            }
        }
        let probs = [
            ("crossover_prob", Some(self.crossover_prob)),
            ("mutation_prob", self.mutation_prob),
        ];
        for (name, value) in probs {
            if let Some(value) = value
                && !(0.0..=1.0).contains(&value)
            {
                return Err(GaError::InvalidProbability { name, value });
            }
        }
        Ok(())
    }
}

/// One evaluated design.
#[derive(Clone, Debug, PartialEq)]
pub struct Individual {
    /// Decision variables, within the problem's bounds.
    pub x: Vec<f64>,
    /// Objective values (minimised; `NaN` replaced by `+∞`).
    pub f: Vec<f64>,
}

/// Progress report passed to the observer after every generation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GenerationReport {
    /// Generations completed, `1..=generations` (1 = initial population).
    pub generation: usize,
    /// Total generations of the run.
    pub generations: usize,
    /// Designs evaluated so far.
    pub evaluations: usize,
    /// Current size of the non-dominated archive.
    pub archive_len: usize,
}

/// Outcome of [`nsga2`].
#[derive(Clone, Debug, PartialEq)]
pub struct Nsga2Result {
    /// Every non-dominated feasible design evaluated during the whole run
    /// (not only the last population), bit-identical designs kept once,
    /// sorted lexicographically by `x` (IEEE total order). Empty if no
    /// feasible design was ever evaluated.
    pub archive: Vec<Individual>,
    /// Final population, in survival order: by rank, best first.
    pub population: Vec<Individual>,
    /// Constraint violation of each final population member (0 = feasible).
    pub population_violation: Vec<f64>,
    /// Number of objective evaluations performed.
    pub evaluations: usize,
}

/// Invalid configuration or problem definition.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GaError {
    /// `population` below [`MIN_POPULATION`].
    #[error("population must be at least {min}, got {population}")]
    PopulationTooSmall {
        /// Requested size.
        population: usize,
        /// Minimum accepted.
        min: usize,
    },
    /// `generations == 0`.
    #[error("generations must be at least 1 (the initial population)")]
    NoGenerations,
    /// A distribution index that is not finite and positive.
    #[error("{name} must be finite and > 0, got {value}")]
    InvalidEta {
        /// Field name.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// A probability outside `[0, 1]` (or `NaN`).
    #[error("{name} must lie in [0, 1], got {value}")]
    InvalidProbability {
        /// Field name.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// The problem has no decision variables.
    #[error("the problem has no decision variables")]
    NoVariables,
    /// The problem has no objectives.
    #[error("the problem has no objectives")]
    NoObjectives,
    /// `bounds()` returned vectors of the wrong length.
    #[error("bounds have lengths {lower} (lower) and {upper} (upper), expected {expected}")]
    BoundsLength {
        /// `n_vars()`.
        expected: usize,
        /// Length of the lower-bound vector.
        lower: usize,
        /// Length of the upper-bound vector.
        upper: usize,
    },
    /// A variable's bounds are not finite with `lower < upper` (and a
    /// finite width `upper − lower`).
    #[error("variable {index}: bounds [{lower}, {upper}] must be finite with lower < upper")]
    InvalidBounds {
        /// Variable index.
        index: usize,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
}

/// Crowding distance of each point of one front (Deb et al. 2002, §III-B):
///
/// `CD_i = Σ_m (f_m[next_m(i)] − f_m[prev_m(i)]) / (max f_m − min f_m)`,
///
/// where `prev_m(i)`, `next_m(i)` are the neighbours of `i` when the front is
/// sorted by objective `m` (ties by index). The first and last point of each
/// sorting get `+∞`; objectives with zero or non-finite range add nothing.
/// Fronts of one or two points are all `+∞`. Cost `O(m n log n)`.
pub fn crowding_distance(front: &[Vec<f64>]) -> Vec<f64> {
    let refs: Vec<&[f64]> = front.iter().map(Vec::as_slice).collect();
    crowding(&refs)
}

fn crowding(front: &[&[f64]]) -> Vec<f64> {
    let n = front.len();
    if n <= 2 {
        return vec![f64::INFINITY; n];
    }
    let mut dist = vec![0.0; n];
    let mut idx: Vec<usize> = (0..n).collect();
    for (j, _) in front[0].iter().enumerate() {
        idx.sort_by(|&a, &b| front[a][j].total_cmp(&front[b][j]).then(a.cmp(&b)));
        dist[idx[0]] = f64::INFINITY;
        dist[idx[n - 1]] = f64::INFINITY;
        let span = front[idx[n - 1]][j] - front[idx[0]][j];
        if !span.is_finite() || span <= 0.0 {
            continue;
        }
        for w in idx.windows(3) {
            dist[w[1]] += (front[w[2]][j] - front[w[0]][j]) / span;
        }
    }
    dist
}

/// Runs NSGA-II on `problem` (see the module documentation), calling
/// `observer` after every generation, the initial one included.
///
/// # Errors
///
/// [`GaError`] if the configuration is invalid ([`Nsga2Config::validate`]),
/// the problem has no variables or objectives, or its bounds are not finite
/// with `lower < upper` for every variable.
///
/// # Cost
///
/// `population × generations` evaluations. Per generation: at most
/// `O(m N²)` dominance tests for the ranking (usually far fewer),
/// `O(N n_vars)` random draws and powers for the operators, and for an
/// archive of `A` designs about `N · A / 24` box tests plus a scan of the
/// members of the blocks near each new design. With a trivial objective
/// function, 100 × 100 takes about 20 ms on ZDT1 and about 40 ms on a
/// 4-objective problem whose archive keeps all 10 000 designs (opt-level 2,
/// one core of a loaded 2-core machine).
pub fn nsga2<P: Problem + ?Sized>(
    problem: &P,
    config: &Nsga2Config,
    observer: &mut dyn FnMut(&GenerationReport),
) -> Result<Nsga2Result, GaError> {
    run_nsga2(problem, config, observer, false)
}

/// [`nsga2`] with each generation's designs evaluated in parallel (rayon's
/// global pool). The random stream, the order of the evaluated batch and
/// every later step are those of [`nsga2`], so for a deterministic problem
/// the result is bit-identical to it whatever the number of threads
/// (tested). Worth it when one evaluation costs far more than the
/// scheduling (the half and full car's frequency-domain objectives, tens of
/// microseconds each).
pub fn nsga2_parallel<P: Problem + ?Sized>(
    problem: &P,
    config: &Nsga2Config,
    observer: &mut dyn FnMut(&GenerationReport),
) -> Result<Nsga2Result, GaError> {
    run_nsga2(problem, config, observer, true)
}

fn run_nsga2<P: Problem + ?Sized>(
    problem: &P,
    config: &Nsga2Config,
    observer: &mut dyn FnMut(&GenerationReport),
    parallel: bool,
) -> Result<Nsga2Result, GaError> {
    config.validate()?;
    let n_vars = problem.n_vars();
    if n_vars == 0 {
        return Err(GaError::NoVariables);
    }
    let n_objs = problem.n_objs();
    if n_objs == 0 {
        return Err(GaError::NoObjectives);
    }
    let (lower, upper) = problem.bounds();
    if lower.len() != n_vars || upper.len() != n_vars {
        return Err(GaError::BoundsLength {
            expected: n_vars,
            lower: lower.len(),
            upper: upper.len(),
        });
    }
    for (index, (&lo, &hi)) in lower.iter().zip(&upper).enumerate() {
        if !lo.is_finite() || !hi.is_finite() || lo >= hi || !(hi - lo).is_finite() {
            return Err(GaError::InvalidBounds {
                index,
                lower: lo,
                upper: hi,
            });
        }
    }
    let ops = Operators {
        lower,
        upper,
        sbx_eta: config.sbx_eta,
        crossover_prob: config.crossover_prob,
        mutation_eta: config.mutation_eta,
        mutation_prob: config.mutation_prob.unwrap_or(1.0 / n_vars as f64),
    };
    let n = config.population;
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let mut evaluations = 0usize;

    let initial: Vec<Vec<f64>> = (0..n)
        .map(|_| {
            ops.lower
                .iter()
                .zip(&ops.upper)
                .map(|(lo, hi)| lo + (hi - lo) * rng.random::<f64>())
                .collect()
        })
        .collect();
    let batch = evaluate_all(problem, initial, &mut evaluations, parallel);
    let mut archive = Archive::new(n_objs);
    archive.merge(&batch);
    let mut population = survive(batch, n);
    observer(&GenerationReport {
        generation: 1,
        generations: config.generations,
        evaluations,
        archive_len: archive.len(),
    });

    for generation in 2..=config.generations {
        let children = ops.offspring(&population, n, &mut rng);
        let batch = evaluate_all(problem, children, &mut evaluations, parallel);
        archive.merge(&batch);
        let mut pool: Vec<(Individual, f64)> = population
            .into_iter()
            .map(|r| (r.ind, r.violation))
            .collect();
        pool.extend(batch);
        population = survive(pool, n);
        observer(&GenerationReport {
            generation,
            generations: config.generations,
            evaluations,
            archive_len: archive.len(),
        });
    }

    Ok(Nsga2Result {
        archive: archive.into_sorted(),
        population_violation: population.iter().map(|r| r.violation).collect(),
        population: population.into_iter().map(|r| r.ind).collect(),
        evaluations,
    })
}

/// Designs per [`Problem::evaluate_batch`] call: a multiple of the
/// frequency kernel's four lanes, small enough that a population of 100
/// still spreads over both cores.
pub const BATCH: usize = 8;

/// Evaluates `xs` in order, replacing `NaN` objectives by `+∞`; pairs each
/// design with its constraint violation (`<= 0` → 0, `NaN` → `+∞`).
fn evaluate_all<P: Problem + ?Sized>(
    problem: &P,
    xs: Vec<Vec<f64>>,
    evaluations: &mut usize,
    parallel: bool,
) -> Vec<(Individual, f64)> {
    *evaluations += xs.len();
    let chunks: Vec<Vec<Vec<f64>>> = xs.chunks(BATCH).map(<[_]>::to_vec).collect();
    if parallel {
        use rayon::prelude::*;
        return chunks
            .into_par_iter()
            .flat_map_iter(|c| evaluate_chunk(problem, c))
            .collect();
    }
    chunks
        .into_iter()
        .flat_map(|c| evaluate_chunk(problem, c))
        .collect()
}

/// One chunk of [`evaluate_all`].
fn evaluate_chunk<P: Problem + ?Sized>(problem: &P, xs: Vec<Vec<f64>>) -> Vec<(Individual, f64)> {
    let mut fs = vec![vec![0.0; problem.n_objs()]; xs.len()];
    problem.evaluate_batch(&xs, &mut fs);
    xs.into_iter()
        .zip(fs)
        .map(|(x, mut f)| {
            for v in &mut f {
                if v.is_nan() {
                    *v = f64::INFINITY;
                }
            }
            let cv = problem.constraint_violation(&x);
            let cv = if cv.is_nan() {
                f64::INFINITY
            } else if cv > 0.0 {
                cv
            } else {
                0.0
            };
            (Individual { x, f }, cv)
        })
        .collect()
}

// ---------------------------------------------------------------------------
// Selection, survival
// ---------------------------------------------------------------------------

/// A population member with its rank (front index), crowding distance and
/// constraint violation.
struct Ranked {
    ind: Individual,
    rank: usize,
    crowding: f64,
    violation: f64,
}

/// Fronts of `pool` under constrained domination (module doc): the
/// feasible members' non-dominated fronts, then one front per distinct
/// violation of the infeasible members, increasing. With no infeasible
/// member this is exactly `fast_non_dominated_sort` of the whole pool.
fn constrained_fronts(pool: &[(Individual, f64)]) -> Vec<Vec<usize>> {
    let feasible: Vec<usize> = (0..pool.len()).filter(|&i| pool[i].1 == 0.0).collect();
    let fs: Vec<&[f64]> = feasible.iter().map(|&i| pool[i].0.f.as_slice()).collect();
    let mut fronts: Vec<Vec<usize>> = fast_non_dominated_sort(&fs)
        .into_iter()
        .map(|front| front.into_iter().map(|k| feasible[k]).collect())
        .collect();
    fronts.retain(|f| !f.is_empty());
    let mut infeasible: Vec<usize> = (0..pool.len()).filter(|&i| pool[i].1 != 0.0).collect();
    infeasible.sort_by(|&a, &b| pool[a].1.total_cmp(&pool[b].1).then(a.cmp(&b)));
    for i in infeasible {
        match fronts.last_mut() {
            Some(last) if pool[last[0]].1 == pool[i].1 && pool[i].1 != 0.0 => last.push(i),
            _ => fronts.push(vec![i]),
        }
    }
    fronts
}

/// Elitist survival: ranks `pool` (constrained domination), keeps the best
/// `n` front by front and cuts the overflowing front by descending crowding
/// distance (ties by position).
fn survive(pool: Vec<(Individual, f64)>, n: usize) -> Vec<Ranked> {
    let mut chosen: Vec<(usize, usize, f64)> = Vec::with_capacity(n);
    {
        let fs: Vec<&[f64]> = pool.iter().map(|c| c.0.f.as_slice()).collect();
        for (rank, front) in constrained_fronts(&pool).iter().enumerate() {
            let room = n - chosen.len();
            if room == 0 {
                break;
            }
            let front_f: Vec<&[f64]> = front.iter().map(|&i| fs[i]).collect();
            let cd = crowding(&front_f);
            if front.len() <= room {
                chosen.extend(front.iter().zip(&cd).map(|(&i, &c)| (i, rank, c)));
            } else {
                let mut order: Vec<usize> = (0..front.len()).collect();
                order.sort_by(|&a, &b| cd[b].total_cmp(&cd[a]).then(a.cmp(&b)));
                chosen.extend(order[..room].iter().map(|&k| (front[k], rank, cd[k])));
            }
        }
    }
    let mut slots: Vec<Option<(Individual, f64)>> = pool.into_iter().map(Some).collect();
    chosen
        .into_iter()
        .map(|(i, rank, crowding)| {
            let (ind, violation) = slots[i].take().expect("survivor chosen twice");
            Ranked {
                ind,
                rank,
                crowding,
                violation,
            }
        })
        .collect()
}

/// Crowded-comparison binary tournament between members `a` and `b`. The
/// ranks already encode constrained domination (feasible fronts first,
/// infeasible ones by increasing violation), so comparing them is Deb's
/// constrained tournament; no extra draw is made.
fn tournament(pop: &[Ranked], a: usize, b: usize, rng: &mut ChaCha8Rng) -> usize {
    let (pa, pb) = (&pop[a], &pop[b]);
    if pa.rank != pb.rank {
        return if pa.rank < pb.rank { a } else { b };
    }
    if pa.crowding > pb.crowding {
        a
    } else if pb.crowding > pa.crowding {
        b
    } else if rng.random::<f64>() < 0.5 {
        a
    } else {
        b
    }
}

/// `count` tournament competitors: consecutive Fisher–Yates permutations of
/// `0..n`, concatenated and truncated.
fn competitors(n: usize, count: usize, rng: &mut ChaCha8Rng) -> Vec<usize> {
    let mut out = Vec::with_capacity(count + n);
    while out.len() < count {
        let start = out.len();
        out.extend(0..n);
        let perm = &mut out[start..];
        for i in (1..perm.len()).rev() {
            let j = rng.random_range(0..=i);
            perm.swap(i, j);
        }
    }
    out.truncate(count);
    out
}

fn bit_pattern(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

/// Multiply–rotate hash for the bit patterns of designs (only set
/// membership is used, so the hash affects speed, never results).
#[derive(Default)]
struct PatternHasher(u64);

impl Hasher for PatternHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            word[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(word));
        }
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(26) ^ v).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    }
    fn write_usize(&mut self, v: usize) {
        self.write_u64(v as u64);
    }
}

type PatternSet = HashSet<Vec<u64>, BuildHasherDefault<PatternHasher>>;

// ---------------------------------------------------------------------------
// Variation operators
// ---------------------------------------------------------------------------

struct Operators {
    lower: Vec<f64>,
    upper: Vec<f64>,
    sbx_eta: f64,
    crossover_prob: f64,
    mutation_eta: f64,
    mutation_prob: f64,
}

impl Operators {
    /// Up to `count` new designs by tournament selection, SBX and polynomial
    /// mutation, none bit-identical to a population member or to each other.
    fn offspring(&self, pop: &[Ranked], count: usize, rng: &mut ChaCha8Rng) -> Vec<Vec<f64>> {
        let mut seen: PatternSet = pop.iter().map(|r| bit_pattern(&r.ind.x)).collect();
        let mut out: Vec<Vec<f64>> = Vec::with_capacity(count);
        'rounds: for _ in 0..MAX_MATING_ATTEMPTS {
            let need = count - out.len();
            if need == 0 {
                break;
            }
            let matings = need.div_ceil(2);
            let comp = competitors(pop.len(), 4 * matings, rng);
            for c in comp.chunks_exact(4) {
                let p1 = &pop[tournament(pop, c[0], c[1], rng)].ind.x;
                let p2 = &pop[tournament(pop, c[2], c[3], rng)].ind.x;
                let (mut c1, mut c2) = if rng.random::<f64>() < self.crossover_prob {
                    self.sbx(p1, p2, rng)
                } else {
                    (p1.clone(), p2.clone())
                };
                self.mutate(&mut c1, rng);
                self.mutate(&mut c2, rng);
                for child in [c1, c2] {
                    if seen.insert(bit_pattern(&child)) {
                        out.push(child);
                        if out.len() == count {
                            break 'rounds;
                        }
                    }
                }
            }
        }
        out
    }

    /// Bounded SBX of two parents (per-variable crossing and exchange).
    fn sbx(&self, p1: &[f64], p2: &[f64], rng: &mut ChaCha8Rng) -> (Vec<f64>, Vec<f64>) {
        let mut c1 = p1.to_vec();
        let mut c2 = p2.to_vec();
        for i in 0..p1.len() {
            if rng.random::<f64>() >= SBX_VARIABLE_PROB {
                continue;
            }
            let (a, b) = (p1[i], p2[i]);
            if (a - b).abs() <= SBX_MIN_PARENT_GAP {
                continue;
            }
            let (y1, y2) = if a < b { (a, b) } else { (b, a) };
            let rho = rng.random::<f64>();
            let (lo, hi) = (self.lower[i], self.upper[i]);
            let (v1, v2) = sbx_values(y1, y2, lo, hi, self.sbx_eta, rho);
            let (v1, v2) = if rng.random::<f64>() < SBX_SWAP_PROB {
                (v2, v1)
            } else {
                (v1, v2)
            };
            c1[i] = v1.clamp(lo, hi);
            c2[i] = v2.clamp(lo, hi);
        }
        (c1, c2)
    }

    /// Bounded polynomial mutation in place.
    fn mutate(&self, x: &mut [f64], rng: &mut ChaCha8Rng) {
        for (i, xi) in x.iter_mut().enumerate() {
            if rng.random::<f64>() >= self.mutation_prob {
                continue;
            }
            let rho = rng.random::<f64>();
            *xi = polynomial_mutation_value(
                *xi,
                self.lower[i],
                self.upper[i],
                self.mutation_eta,
                rho,
            );
        }
    }
}

/// SBX children `(c₁, c₂)` (unclipped) of parents `y₁ < y₂` in `[lo, hi]`
/// for the uniform draw `rho` (formulas in the module documentation).
fn sbx_values(y1: f64, y2: f64, lo: f64, hi: f64, eta: f64, rho: f64) -> (f64, f64) {
    let delta = y2 - y1;
    let inv = 1.0 / (eta + 1.0);
    let spread = |beta: f64| {
        let alpha = 2.0 - beta.powf(-(eta + 1.0));
        if rho <= 1.0 / alpha {
            (rho * alpha).powf(inv)
        } else {
            (1.0 / (2.0 - rho * alpha)).powf(inv)
        }
    };
    let mid = y1 + y2;
    let c1 = 0.5 * (mid - spread(1.0 + 2.0 * (y1 - lo) / delta) * delta);
    let c2 = 0.5 * (mid + spread(1.0 + 2.0 * (hi - y2) / delta) * delta);
    (c1, c2)
}

/// Bounded polynomial mutation of `x ∈ [lo, hi]` for the uniform draw `rho`
/// (formula in the module documentation), clipped to the bounds.
fn polynomial_mutation_value(x: f64, lo: f64, hi: f64, eta: f64, rho: f64) -> f64 {
    let width = hi - lo;
    let inv = 1.0 / (eta + 1.0);
    let dq = if rho <= 0.5 {
        let d1 = (x - lo) / width;
        let v = 2.0 * rho + (1.0 - 2.0 * rho) * (1.0 - d1).powf(eta + 1.0);
        v.powf(inv) - 1.0
    } else {
        let d2 = (hi - x) / width;
        let v = 2.0 * (1.0 - rho) + 2.0 * (rho - 0.5) * (1.0 - d2).powf(eta + 1.0);
        1.0 - v.powf(inv)
    };
    (x + dq * width).clamp(lo, hi)
}

// ---------------------------------------------------------------------------
// Archive of all non-dominated evaluated designs
// ---------------------------------------------------------------------------

/// A block splits in two when it grows past this many members.
const BLOCK_SPLIT: usize = 48;

/// A group of archive members that are close in objective space, with
/// their objectives stored column-wise (`cols[j][k] == members[k].f[j]`).
struct Block {
    members: Vec<Individual>,
    cols: Vec<Vec<f64>>,
}

/// Mutually non-dominated designs, grouped into spatial blocks with
/// bounding boxes (the leaf level of an R-tree, Guttman 1984).
///
/// Offering a design `c` costs one vectorisable pass over the block boxes
/// per question plus a pass over the members of the blocks whose box can
/// matter:
///
/// * a member `a ≤ c` can only sit in a block whose minimum corner is `≤ c`;
/// * a member `a ≥ c` can only sit in a block whose maximum corner is `≥ c`.
///
/// On a front, both conditions hold only for blocks near `c`, so the work
/// grows with the number of blocks and the block size rather than with the
/// archive size. A new member joins the block whose box grows least
/// (enlargement summed over objectives, each scaled by the archive's range
/// in it); a block past [`BLOCK_SPLIT`] members is cut at the median of its
/// widest (scaled) objective; boxes are recomputed when members leave.
struct Archive {
    blocks: Vec<Block>,
    /// Block boxes, column-wise: `lo[j][b]`, `hi[j][b]`.
    lo: Vec<Vec<f64>>,
    hi: Vec<Vec<f64>>,
    /// Range of all objective values ever archived (for scaling only).
    span_lo: Vec<f64>,
    span_hi: Vec<f64>,
    len: usize,
    /// Scratch masks over blocks and over one block's members.
    mask: Vec<bool>,
    inner: Vec<bool>,
    cost: Vec<f64>,
}

/// `mask[k] = ∀j: cols[j][k] ≤ f[j]` (or `≥` when `below` is false), over
/// the first `n` entries of every column.
fn box_mask(cols: &[Vec<f64>], f: &[f64], n: usize, below: bool, mask: &mut Vec<bool>) {
    mask.clear();
    mask.resize(n, true);
    for (col, &v) in cols.iter().zip(f) {
        if below {
            for (m, &a) in mask.iter_mut().zip(&col[..n]) {
                *m &= a <= v;
            }
        } else {
            for (m, &a) in mask.iter_mut().zip(&col[..n]) {
                *m &= a >= v;
            }
        }
    }
}

impl Block {
    fn bounds(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.cols.iter().map(|c| {
            c.iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                    (l.min(v), h.max(v))
                })
        })
    }

    fn push(&mut self, ind: Individual) {
        for (col, &v) in self.cols.iter_mut().zip(&ind.f) {
            col.push(v);
        }
        self.members.push(ind);
    }

    fn swap_remove(&mut self, k: usize) {
        for col in &mut self.cols {
            col.swap_remove(k);
        }
        self.members.swap_remove(k);
    }
}

impl Archive {
    fn new(n_objs: usize) -> Self {
        Self {
            blocks: Vec::new(),
            lo: vec![Vec::new(); n_objs],
            hi: vec![Vec::new(); n_objs],
            span_lo: vec![f64::INFINITY; n_objs],
            span_hi: vec![f64::NEG_INFINITY; n_objs],
            len: 0,
            mask: Vec::new(),
            inner: Vec::new(),
            cost: Vec::new(),
        }
    }

    fn len(&self) -> usize {
        self.len
    }

    /// Offers every feasible design of a batch, in order.
    fn merge(&mut self, batch: &[(Individual, f64)]) {
        for (ind, violation) in batch {
            if *violation == 0.0 {
                self.offer(ind);
            }
        }
    }

    /// Adds `ind` unless a member dominates it or is the same design, and
    /// drops the members it dominates. Returns whether it was added.
    fn offer(&mut self, ind: &Individual) -> bool {
        let f = &ind.f;
        let nb = self.blocks.len();
        let mut mask = std::mem::take(&mut self.mask);
        let mut inner = std::mem::take(&mut self.inner);

        // 1. Rejected if some member a ≤ c is a dominator or the same design.
        box_mask(&self.lo, f, nb, true, &mut mask);
        let mut rejected = false;
        'blocks: for b in (0..nb).filter(|&b| mask[b]) {
            let block = &self.blocks[b];
            box_mask(&block.cols, f, block.members.len(), true, &mut inner);
            for k in (0..inner.len()).filter(|&k| inner[k]) {
                let a = &block.members[k];
                if a.f.iter().zip(f).any(|(x, y)| x < y) || same_design(a, ind) {
                    rejected = true;
                    break 'blocks;
                }
            }
        }

        // 2. Drop members a ≥ c with a ≠ c (dominated by c).
        let mut emptied = false;
        if !rejected {
            box_mask(&self.hi, f, nb, false, &mut mask);
            for b in (0..nb).filter(|&b| mask[b]) {
                let block = &mut self.blocks[b];
                let before = block.members.len();
                box_mask(&block.cols, f, before, false, &mut inner);
                for k in (0..before).rev() {
                    if inner[k] && block.members[k].f.iter().zip(f).any(|(x, y)| x > y) {
                        block.swap_remove(k);
                    }
                }
                let removed = before - block.members.len();
                if removed > 0 {
                    self.len -= removed;
                    emptied |= block.members.is_empty();
                    self.refresh_box(b);
                }
            }
        }
        self.mask = mask;
        self.inner = inner;
        if rejected {
            return false;
        }
        if emptied {
            self.drop_empty_blocks();
        }

        // 3. Insert into the block whose box grows least.
        for (j, &v) in f.iter().enumerate() {
            self.span_lo[j] = self.span_lo[j].min(v);
            self.span_hi[j] = self.span_hi[j].max(v);
        }
        let target = self.least_enlargement(f);
        let b = match target {
            Some(b) => b,
            None => {
                self.blocks.push(Block {
                    members: Vec::new(),
                    cols: vec![Vec::new(); f.len()],
                });
                for j in 0..f.len() {
                    self.lo[j].push(f64::INFINITY);
                    self.hi[j].push(f64::NEG_INFINITY);
                }
                0
            }
        };
        self.blocks[b].push(ind.clone());
        self.len += 1;
        for (j, &v) in f.iter().enumerate() {
            self.lo[j][b] = self.lo[j][b].min(v);
            self.hi[j][b] = self.hi[j][b].max(v);
        }
        if self.blocks[b].members.len() > BLOCK_SPLIT {
            self.split(b);
        }
        true
    }

    /// Scale of objective `j` for comparing box sizes across objectives.
    fn scale(&self, j: usize) -> f64 {
        let s = self.span_hi[j] - self.span_lo[j];
        if s.is_finite() && s > 0.0 {
            1.0 / s
        } else {
            0.0
        }
    }

    /// The block whose box grows least, in objectives scaled by
    /// [`Self::scale`], if `f` joined it (first such block on ties).
    fn least_enlargement(&mut self, f: &[f64]) -> Option<usize> {
        let nb = self.blocks.len();
        let mut cost = std::mem::take(&mut self.cost);
        cost.clear();
        cost.resize(nb, 0.0);
        for (j, &v) in f.iter().enumerate() {
            let w = self.scale(j);
            if w == 0.0 {
                continue;
            }
            for ((c, &l), &h) in cost.iter_mut().zip(&self.lo[j]).zip(&self.hi[j]) {
                *c += w * ((l - v).max(0.0) + (v - h).max(0.0));
            }
        }
        let mut best: Option<(usize, f64)> = None;
        for (b, &c) in cost.iter().enumerate() {
            if best.is_none_or(|(_, bc)| c < bc) {
                best = Some((b, c));
            }
        }
        self.cost = cost;
        best.map(|(b, _)| b)
    }

    fn refresh_box(&mut self, b: usize) {
        let bounds: Vec<(f64, f64)> = self.blocks[b].bounds().collect();
        for (j, (l, h)) in bounds.into_iter().enumerate() {
            self.lo[j][b] = l;
            self.hi[j][b] = h;
        }
    }

    fn drop_empty_blocks(&mut self) {
        let keep: Vec<bool> = self.blocks.iter().map(|b| !b.members.is_empty()).collect();
        let mut it = keep.iter();
        self.blocks.retain(|_| *it.next().unwrap());
        for col in self.lo.iter_mut().chain(self.hi.iter_mut()) {
            let mut it = keep.iter();
            col.retain(|_| *it.next().unwrap());
        }
    }

    /// Cuts block `b` at the median of its widest scaled objective.
    fn split(&mut self, b: usize) {
        let m = self.lo.len();
        let axis = (0..m)
            .map(|j| (j, (self.hi[j][b] - self.lo[j][b]) * self.scale(j)))
            .max_by(|x, y| x.1.total_cmp(&y.1).then(y.0.cmp(&x.0)))
            .map_or(0, |(j, _)| j);
        let old = std::mem::replace(
            &mut self.blocks[b],
            Block {
                members: Vec::new(),
                cols: vec![Vec::new(); m],
            },
        );
        let mut members = old.members;
        members.sort_by(|x, y| {
            x.f[axis]
                .total_cmp(&y.f[axis])
                .then_with(|| lex_total(&x.x, &y.x))
        });
        let upper = members.split_off(members.len() / 2);
        let mut second = Block {
            members: Vec::new(),
            cols: vec![Vec::new(); m],
        };
        for ind in members {
            self.blocks[b].push(ind);
        }
        for ind in upper {
            second.push(ind);
        }
        self.blocks.push(second);
        for j in 0..m {
            self.lo[j].push(0.0);
            self.hi[j].push(0.0);
        }
        self.refresh_box(b);
        self.refresh_box(self.blocks.len() - 1);
    }

    /// Members sorted lexicographically by `x` (IEEE total order).
    fn into_sorted(self) -> Vec<Individual> {
        let mut members: Vec<Individual> =
            self.blocks.into_iter().flat_map(|b| b.members).collect();
        members.sort_by(|a, b| lex_total(&a.x, &b.x).then_with(|| lex_total(&a.f, &b.f)));
        members
    }
}

fn same_design(a: &Individual, b: &Individual) -> bool {
    a.x.len() == b.x.len()
        && a.x
            .iter()
            .zip(&b.x)
            .all(|(p, q)| p.to_bits() == q.to_bits())
}

fn lex_total(a: &[f64], b: &[f64]) -> std::cmp::Ordering {
    a.iter()
        .zip(b)
        .map(|(x, y)| x.total_cmp(y))
        .find(|o| o.is_ne())
        .unwrap_or_else(|| a.len().cmp(&b.len()))
}

// ---------------------------------------------------------------------------
// Tests
// ---------------------------------------------------------------------------

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pareto::{dominates, hypervolume_exact, igd, non_dominated_indices};
    use std::sync::Mutex;

    /// ZDT1 (Zitzler, Deb & Thiele 2000): f₁ = x₁,
    /// g = 1 + 9 Σ_{i≥2} x_i / (n − 1), f₂ = g (1 − √(f₁/g)); front g = 1,
    /// f₂ = 1 − √f₁.
    struct Zdt1 {
        n: usize,
    }

    impl Problem for Zdt1 {
        fn n_vars(&self) -> usize {
            self.n
        }
        fn n_objs(&self) -> usize {
            2
        }
        fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
            (vec![0.0; self.n], vec![1.0; self.n])
        }
        fn evaluate(&self, x: &[f64], out: &mut [f64]) {
            let g = 1.0 + 9.0 * x[1..].iter().sum::<f64>() / (self.n - 1) as f64;
            out[0] = x[0];
            out[1] = g * (1.0 - (x[0] / g).sqrt());
        }
    }

    /// Four objectives on a hyperplane: f = (x₁, x₂, x₃, 3 − x₁ − x₂ − x₃).
    /// No design dominates another, so the archive keeps every distinct
    /// design evaluated: the archive's worst case.
    struct Hyperplane4;

    impl Problem for Hyperplane4 {
        fn n_vars(&self) -> usize {
            3
        }
        fn n_objs(&self) -> usize {
            4
        }
        fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
            (vec![0.0; 3], vec![1.0; 3])
        }
        fn evaluate(&self, x: &[f64], out: &mut [f64]) {
            out[..3].copy_from_slice(x);
            out[3] = 3.0 - x[0] - x[1] - x[2];
        }
    }

    /// DTLZ2 with `m` objectives and `m + 9` variables (front: unit sphere
    /// in the positive orthant).
    struct Dtlz2 {
        m: usize,
    }

    impl Problem for Dtlz2 {
        fn n_vars(&self) -> usize {
            self.m + 9
        }
        fn n_objs(&self) -> usize {
            self.m
        }
        fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
            (vec![0.0; self.m + 9], vec![1.0; self.m + 9])
        }
        fn evaluate(&self, x: &[f64], out: &mut [f64]) {
            let m = self.m;
            let g: f64 = x[m - 1..].iter().map(|v| (v - 0.5) * (v - 0.5)).sum();
            let half_pi = std::f64::consts::FRAC_PI_2;
            for (i, o) in out.iter_mut().enumerate() {
                let mut v = 1.0 + g;
                for xj in &x[..m - 1 - i] {
                    v *= (xj * half_pi).cos();
                }
                if i > 0 {
                    v *= (x[m - 1 - i] * half_pi).sin();
                }
                *o = v;
            }
        }
    }

    /// Records every evaluation of the wrapped problem.
    struct Recording<P> {
        inner: P,
        log: Mutex<Vec<Individual>>,
    }

    impl<P: Problem> Problem for Recording<P> {
        fn n_vars(&self) -> usize {
            self.inner.n_vars()
        }
        fn n_objs(&self) -> usize {
            self.inner.n_objs()
        }
        fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
            self.inner.bounds()
        }
        fn evaluate(&self, x: &[f64], out: &mut [f64]) {
            self.inner.evaluate(x, out);
            self.log.lock().unwrap().push(Individual {
                x: x.to_vec(),
                f: out.to_vec(),
            });
        }
    }

    fn run<P: Problem>(p: &P, cfg: &Nsga2Config) -> Nsga2Result {
        nsga2(p, cfg, &mut |_| {}).expect("valid configuration")
    }

    fn objectives(inds: &[Individual]) -> Vec<Vec<f64>> {
        inds.iter().map(|i| i.f.clone()).collect()
    }

    /// The parallel evaluation changes nothing: archive, final population
    /// and evaluation count equal the sequential run's bit for bit, on a
    /// 4-thread pool and on one thread.
    #[test]
    fn parallel_evaluation_is_bit_identical() {
        let problem = Zdt1 { n: 12 };
        let cfg = Nsga2Config {
            population: 40,
            generations: 30,
            seed: 7,
            ..Nsga2Config::default()
        };
        let seq = nsga2(&problem, &cfg, &mut |_| {}).unwrap();
        for threads in [4, 1] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let par = pool.install(|| nsga2_parallel(&problem, &cfg, &mut |_| {}).unwrap());
            assert_eq!(par, seq, "{threads} threads");
        }
    }

    #[test]
    fn zdt1_converges_to_the_analytic_front() {
        // NSGA-II defaults, 250 generations (pymoo's ZDT1 benchmark setting).
        // Reference front: 1000 points f₂ = 1 − √f₁, f₁ = k/999.
        // Tolerances: IGD < 0.01 (pymoo reaches about 0.005); hypervolume
        // w.r.t. (1.1, 1.1) within 1 % of the analytic
        // HV* = ∫₀¹ (1.1 − (1 − √f₁)) df₁ + 0.1 · 1.1 = 0.1 + 2/3 + 0.11
        //     = 1.1² − 1/3 ≈ 0.876667.
        let problem = Zdt1 { n: 30 };
        let cfg = Nsga2Config {
            generations: 250,
            ..Nsga2Config::default()
        };
        let mut reports = Vec::new();
        let res = nsga2(&problem, &cfg, &mut |r| reports.push(*r)).unwrap();

        let reference: Vec<Vec<f64>> = (0..1000)
            .map(|k| {
                let f1 = k as f64 / 999.0;
                vec![f1, 1.0 - f1.sqrt()]
            })
            .collect();
        let archive_f = objectives(&res.archive);
        let pop_f = objectives(&res.population);
        let pop_front: Vec<Vec<f64>> = non_dominated_indices(&pop_f)
            .into_iter()
            .map(|i| pop_f[i].clone())
            .collect();
        let igd_archive = igd(&archive_f, &reference);
        let igd_pop = igd(&pop_front, &reference);
        assert!(igd_archive < 0.01, "archive IGD {igd_archive}");
        assert!(igd_pop < 0.01, "population IGD {igd_pop}");

        let hv_true = 1.1 * 1.1 - 1.0 / 3.0;
        let hv = hypervolume_exact(&archive_f, &[1.1, 1.1]);
        assert!(hv <= hv_true + 1e-12);
        assert!(
            (hv_true - hv) / hv_true < 0.01,
            "archive HV {hv} vs {hv_true}"
        );
        let hv_pop = hypervolume_exact(&pop_front, &[1.1, 1.1]);
        assert!(
            (hv_true - hv_pop) / hv_true < 0.01,
            "population HV {hv_pop}"
        );

        assert_eq!(reports.len(), 250);
        assert_eq!(reports[0].evaluations, 100);
        assert_eq!(reports.last().unwrap().evaluations, res.evaluations);
        assert!(res.evaluations <= 250 * 100 && res.evaluations > 249 * 100 - 100);
        for (k, r) in reports.iter().enumerate() {
            assert_eq!(r.generation, k + 1);
            assert_eq!(r.generations, 250);
        }
        assert_eq!(reports.last().unwrap().archive_len, res.archive.len());
        assert_eq!(res.population.len(), 100);
    }

    #[test]
    fn archive_equals_non_dominated_set_of_all_evaluations() {
        // Independent reference: the brute-force non-dominated subset of
        // every design the problem was asked to evaluate, bit-identical
        // designs counted once. Exact equality (bitwise).
        fn check<P: Problem>(inner: P, cfg: Nsga2Config) {
            let p = Recording {
                inner,
                log: Mutex::new(Vec::new()),
            };
            let res = run(&p, &cfg);
            let log = p.log.into_inner().unwrap();
            assert_eq!(log.len(), res.evaluations);
            let mut expected: Vec<Individual> = Vec::new();
            for (i, a) in log.iter().enumerate() {
                let dominated = log.iter().any(|b| dominates(&b.f, &a.f));
                let earlier_copy = log[..i].iter().any(|b| same_design(a, b));
                if !dominated && !earlier_copy {
                    expected.push(a.clone());
                }
            }
            expected.sort_by(|a, b| lex_total(&a.x, &b.x));
            assert_eq!(res.archive.len(), expected.len());
            for (got, want) in res.archive.iter().zip(&expected) {
                assert!(same_design(got, want));
                assert_eq!(bit_pattern(&got.f), bit_pattern(&want.f));
            }
            // Every final population member is in the archive or dominated
            // by an archive member.
            for ind in &res.population {
                assert!(
                    res.archive
                        .iter()
                        .any(|a| same_design(a, ind) || dominates(&a.f, &ind.f))
                );
            }
        }
        let small = |seed| Nsga2Config {
            population: 24,
            generations: 40,
            seed,
            ..Nsga2Config::default()
        };
        check(Zdt1 { n: 5 }, small(1)); // many ties in f₁ = x₁ at the bounds
        check(Dtlz2 { m: 3 }, small(2));
        check(Hyperplane4, small(3));
        check(
            Zdt1 { n: 3 },
            Nsga2Config {
                population: 9, // odd
                generations: 30,
                crossover_prob: 0.0,
                mutation_prob: Some(1.0),
                seed: 4,
                ..Nsga2Config::default()
            },
        );
    }

    #[test]
    fn same_seed_same_bits_different_seed_different() {
        let problem = Dtlz2 { m: 3 };
        let cfg = Nsga2Config {
            population: 40,
            generations: 30,
            seed: 11,
            ..Nsga2Config::default()
        };
        let a = run(&problem, &cfg);
        let b = run(&problem, &cfg);
        assert_eq!(a.archive.len(), b.archive.len());
        for (p, q) in a.archive.iter().zip(&b.archive) {
            assert_eq!(bit_pattern(&p.x), bit_pattern(&q.x));
            assert_eq!(bit_pattern(&p.f), bit_pattern(&q.f));
        }
        assert_eq!(a, b);
        let c = run(&problem, &Nsga2Config { seed: 12, ..cfg });
        assert_ne!(a.archive, c.archive);
        assert_ne!(a.population, c.population);
    }

    #[test]
    fn config_validation() {
        let p = Zdt1 { n: 3 };
        let bad = |cfg: Nsga2Config| nsga2(&p, &cfg, &mut |_| {}).unwrap_err();
        let d = Nsga2Config::default();
        assert_eq!(
            bad(Nsga2Config {
                population: 3,
                ..d.clone()
            }),
            GaError::PopulationTooSmall {
                population: 3,
                min: 4
            }
        );
        assert_eq!(
            bad(Nsga2Config {
                generations: 0,
                ..d.clone()
            }),
            GaError::NoGenerations
        );
        for eta in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                bad(Nsga2Config {
                    sbx_eta: eta,
                    ..d.clone()
                }),
                GaError::InvalidEta {
                    name: "sbx_eta",
                    ..
                }
            ));
            assert!(matches!(
                bad(Nsga2Config {
                    mutation_eta: eta,
                    ..d.clone()
                }),
                GaError::InvalidEta {
                    name: "mutation_eta",
                    ..
                }
            ));
        }
        for prob in [-0.1, 1.5, f64::NAN] {
            assert!(matches!(
                bad(Nsga2Config {
                    crossover_prob: prob,
                    ..d.clone()
                }),
                GaError::InvalidProbability {
                    name: "crossover_prob",
                    ..
                }
            ));
            assert!(matches!(
                bad(Nsga2Config {
                    mutation_prob: Some(prob),
                    ..d.clone()
                }),
                GaError::InvalidProbability {
                    name: "mutation_prob",
                    ..
                }
            ));
        }
        // Edge probabilities are valid.
        let ok = Nsga2Config {
            population: 4,
            generations: 2,
            crossover_prob: 1.0,
            mutation_prob: Some(0.0),
            ..d.clone()
        };
        assert!(nsga2(&p, &ok, &mut |_| {}).is_ok());
        assert_eq!(Nsga2Config::default().validate(), Ok(()));

        struct Custom {
            n: usize,
            m: usize,
            lo: Vec<f64>,
            hi: Vec<f64>,
        }
        impl Problem for Custom {
            fn n_vars(&self) -> usize {
                self.n
            }
            fn n_objs(&self) -> usize {
                self.m
            }
            fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
                (self.lo.clone(), self.hi.clone())
            }
            fn evaluate(&self, _: &[f64], out: &mut [f64]) {
                out.fill(0.0);
            }
        }
        let err = |c: Custom| nsga2(&c, &d, &mut |_| {}).unwrap_err();
        let custom = |n, m, lo: &[f64], hi: &[f64]| Custom {
            n,
            m,
            lo: lo.to_vec(),
            hi: hi.to_vec(),
        };
        assert_eq!(err(custom(0, 2, &[], &[])), GaError::NoVariables);
        assert_eq!(err(custom(1, 0, &[0.0], &[1.0])), GaError::NoObjectives);
        assert_eq!(
            err(custom(2, 2, &[0.0], &[1.0, 1.0])),
            GaError::BoundsLength {
                expected: 2,
                lower: 1,
                upper: 2
            }
        );
        assert_eq!(
            err(custom(2, 2, &[0.0, 1.0], &[1.0, 1.0])),
            GaError::InvalidBounds {
                index: 1,
                lower: 1.0,
                upper: 1.0
            }
        );
        assert!(matches!(
            err(custom(1, 2, &[f64::NEG_INFINITY], &[1.0])),
            GaError::InvalidBounds { index: 0, .. }
        ));
        // Display is informative.
        assert_eq!(
            GaError::PopulationTooSmall {
                population: 3,
                min: 4
            }
            .to_string(),
            "population must be at least 4, got 3"
        );
    }

    #[test]
    fn config_serde_roundtrip_shape() {
        // The config is plain data: Clone + PartialEq, defaults as documented.
        let d = Nsga2Config::default();
        assert_eq!(
            (d.population, d.generations, d.sbx_eta, d.crossover_prob),
            (100, 100, 15.0, 0.9)
        );
        assert_eq!((d.mutation_eta, d.mutation_prob, d.seed), (20.0, None, 0));
        assert_eq!(d.clone(), d);
    }

    #[test]
    fn sbx_spread_factor_distribution() {
        // Far from the bounds α → 2 and both children share
        // β_q = |c₂ − c₁| / |y₂ − y₁|, whose CDF is ½ b^(η+1) for b ≤ 1
        // (Deb & Agrawal 1995). With ρ on a fine uniform grid the empirical
        // CDF must match within 0.002 (grid resolution plus the α ≠ 2 error,
        // β^−(η+1) ≈ 500^−16 here).
        let eta = 15.0;
        let n = 100_000;
        let (y1, y2) = (0.499, 0.501);
        let mut below = [0usize; 3];
        let cuts = [0.8, 0.9, 1.0];
        for k in 0..n {
            let rho = (k as f64 + 0.5) / n as f64;
            let (c1, c2) = sbx_values(y1, y2, 0.0, 1.0, eta, rho);
            assert!((0.0..=1.0).contains(&c1) && (0.0..=1.0).contains(&c2));
            let beta = (c2 - c1) / (y2 - y1);
            for (b, cnt) in cuts.iter().zip(below.iter_mut()) {
                if beta <= *b {
                    *cnt += 1;
                }
            }
        }
        for (b, cnt) in cuts.iter().zip(below) {
            let expected = 0.5 * b.powf(eta + 1.0);
            let got = cnt as f64 / n as f64;
            assert!(
                (got - expected).abs() < 2e-3,
                "β ≤ {b}: {got} vs {expected}"
            );
        }
        // At a bound (y₁ = lo) child 1 can only contract towards y₁.
        for k in 0..1000 {
            let rho = (k as f64 + 0.5) / 1000.0;
            let (c1, c2) = sbx_values(0.0, 0.2, 0.0, 1.0, eta, rho);
            assert!((0.0..=0.1 + 1e-12).contains(&c1), "c1 = {c1}");
            assert!((0.1 - 1e-12..=1.0).contains(&c2), "c2 = {c2}");
        }
    }

    #[test]
    fn polynomial_mutation_distribution() {
        // For x = 0.5 in [0, 1] the left branch gives
        // P(δ_q ≤ −t) = ((1 − t)^(η+1) − c) / (2 (1 − c)), c = 0.5^(η+1),
        // by inverting δ_q(ρ). Checked on a fine ρ grid within 2e-3, plus
        // symmetry of the right branch and bounds at the edges.
        let eta = 20.0;
        let n = 100_000;
        let c = 0.5f64.powf(eta + 1.0);
        for t in [0.02, 0.05, 0.1] {
            let mut left = 0usize;
            let mut right = 0usize;
            for k in 0..n {
                let rho = (k as f64 + 0.5) / n as f64;
                let y = polynomial_mutation_value(0.5, 0.0, 1.0, eta, rho);
                if y - 0.5 <= -t {
                    left += 1;
                }
                if y - 0.5 >= t {
                    right += 1;
                }
            }
            let expected = ((1.0 - t).powf(eta + 1.0) - c) / (2.0 * (1.0 - c));
            for got in [left, right] {
                let got = got as f64 / n as f64;
                assert!(
                    (got - expected).abs() < 2e-3,
                    "t = {t}: {got} vs {expected}"
                );
            }
        }
        for k in 0..1000 {
            let rho = k as f64 / 1000.0;
            for x in [0.0, 1e-9, 0.3, 1.0 - 1e-9, 1.0] {
                let y = polynomial_mutation_value(x, 0.0, 1.0, eta, rho);
                assert!((0.0..=1.0).contains(&y));
            }
        }
    }

    #[test]
    fn crowding_distance_small_case() {
        // Hand computation: sorted by f₁: a(0), b(1), c(3); ranges 3 and 3.
        // b: (3 − 0)/3 + (3 − 0)/3 = 2 (f₂ order c, b, a: b between 3 and 0).
        let front = vec![vec![0.0, 3.0], vec![1.0, 2.0], vec![3.0, 0.0]];
        let cd = crowding_distance(&front);
        assert!(cd[0].is_infinite() && cd[2].is_infinite());
        assert!((cd[1] - 2.0).abs() < 1e-15);
        assert!(
            crowding_distance(&front[..2])
                .iter()
                .all(|v| v.is_infinite())
        );
    }

    #[test]
    fn nan_objectives_are_treated_as_worst() {
        struct Half;
        impl Problem for Half {
            fn n_vars(&self) -> usize {
                2
            }
            fn n_objs(&self) -> usize {
                2
            }
            fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
                (vec![0.0; 2], vec![1.0; 2])
            }
            fn evaluate(&self, x: &[f64], out: &mut [f64]) {
                out[0] = x[0];
                out[1] = if x[1] > 0.5 {
                    f64::NAN
                } else {
                    1.0 - x[0] + x[1]
                };
            }
        }
        let res = run(
            &Half,
            &Nsga2Config {
                population: 20,
                generations: 20,
                ..Nsga2Config::default()
            },
        );
        assert!(
            res.archive
                .iter()
                .all(|i| i.f.iter().all(|v| v.is_finite()))
        );
    }

    /// FNV-1a over the bits of archive, population and evaluation count.
    fn result_hash(res: &Nsga2Result) -> u64 {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        let mut eat = |v: u64| {
            for b in v.to_le_bytes() {
                h ^= b as u64;
                h = h.wrapping_mul(0x100_0000_01b3);
            }
        };
        for ind in res.archive.iter().chain(&res.population) {
            for v in ind.x.iter().chain(&ind.f) {
                eat(v.to_bits());
            }
        }
        eat(res.evaluations as u64);
        h
    }

    /// Pins the unconstrained path: the hashes were recorded on this code
    /// before constraint handling was added (same platform maths library;
    /// `powf` enters through the operators). A problem that states a zero
    /// or negative violation explicitly must give the same bits as the
    /// default, so constraint support costs existing problems nothing, not
    /// even a random draw.
    #[test]
    fn unconstrained_runs_are_bit_identical_to_recorded() {
        struct Explicit(Zdt1, f64);
        impl Problem for Explicit {
            fn n_vars(&self) -> usize {
                self.0.n_vars()
            }
            fn n_objs(&self) -> usize {
                2
            }
            fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
                self.0.bounds()
            }
            fn evaluate(&self, x: &[f64], out: &mut [f64]) {
                self.0.evaluate(x, out)
            }
            fn constraint_violation(&self, _x: &[f64]) -> f64 {
                self.1
            }
        }
        let a = Nsga2Config {
            population: 24,
            generations: 40,
            seed: 1,
            ..Nsga2Config::default()
        };
        let b = Nsga2Config {
            population: 9,
            generations: 30,
            crossover_prob: 0.0,
            mutation_prob: Some(1.0),
            seed: 4,
            ..Nsga2Config::default()
        };
        let cases = [
            (5, a, 0x32c6_1266_db95_cf1b_u64, 81, 960),
            (3, b, 0xcb68_5cad_781c_5987_u64, 22, 270),
        ];
        for (n, cfg, hash, archive, evaluations) in cases {
            let plain = run(&Zdt1 { n }, &cfg);
            assert_eq!(
                (result_hash(&plain), plain.archive.len(), plain.evaluations),
                (hash, archive, evaluations)
            );
            assert!(plain.population_violation.iter().all(|&v| v == 0.0));
            for cv in [0.0, -1.0, -0.0] {
                let explicit = run(&Explicit(Zdt1 { n }, cv), &cfg);
                assert_eq!(explicit, plain);
            }
        }
    }

    /// Binh & Korn (1997): min f₁ = 4x² + 4y², f₂ = (x − 5)² + (y − 5)² on
    /// x ∈ [0, 5], y ∈ [0, 3], subject to (x − 5)² + y² ≤ 25 and
    /// (x − 8)² + (y + 3)² ≥ 7.7. Violation: the sum of the amounts by
    /// which the two are broken. The final archive and population are
    /// feasible, and the archive spans the known front: f₁ from 0 to
    /// ≈ 136 (the design (5, 3)), f₂ from ≈ 4 to 50.
    #[test]
    fn constrained_binh_korn_archive_is_feasible() {
        struct BinhKorn;
        impl BinhKorn {
            fn violation(x: &[f64]) -> f64 {
                let g1 = (x[0] - 5.0).powi(2) + x[1] * x[1] - 25.0;
                let g2 = 7.7 - (x[0] - 8.0).powi(2) - (x[1] + 3.0).powi(2);
                g1.max(0.0) + g2.max(0.0)
            }
        }
        impl Problem for BinhKorn {
            fn n_vars(&self) -> usize {
                2
            }
            fn n_objs(&self) -> usize {
                2
            }
            fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
                (vec![0.0, 0.0], vec![5.0, 3.0])
            }
            fn evaluate(&self, x: &[f64], out: &mut [f64]) {
                out[0] = 4.0 * x[0] * x[0] + 4.0 * x[1] * x[1];
                out[1] = (x[0] - 5.0).powi(2) + (x[1] - 5.0).powi(2);
            }
            fn constraint_violation(&self, x: &[f64]) -> f64 {
                Self::violation(x)
            }
        }
        let res = run(
            &BinhKorn,
            &Nsga2Config {
                population: 60,
                generations: 60,
                seed: 3,
                ..Nsga2Config::default()
            },
        );
        assert!(res.archive.len() > 50);
        assert!(res.archive.iter().all(|i| BinhKorn::violation(&i.x) == 0.0));
        assert!(res.population_violation.iter().all(|&v| v == 0.0));
        let f1_max = res.archive.iter().map(|i| i.f[0]).fold(0.0, f64::max);
        let f2_min = res
            .archive
            .iter()
            .map(|i| i.f[1])
            .fold(f64::INFINITY, f64::min);
        assert!(f1_max > 120.0 && f2_min < 5.0, "{f1_max} {f2_min}");
    }

    /// A feasible region far smaller than the box, which the initial
    /// population mostly misses: ZDT1 (n = 5) with `0.40 <= x₁ <= 0.45`
    /// as a constraint (violation = distance outside). Every archived
    /// design is feasible and lies near the true front f₂ = 1 − √f₁ over
    /// that strip (IGD < 0.01 against 200 front points).
    #[test]
    fn constrained_strip_is_found_and_kept() {
        struct Strip(Zdt1);
        impl Problem for Strip {
            fn n_vars(&self) -> usize {
                self.0.n_vars()
            }
            fn n_objs(&self) -> usize {
                2
            }
            fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
                self.0.bounds()
            }
            fn evaluate(&self, x: &[f64], out: &mut [f64]) {
                self.0.evaluate(x, out)
            }
            fn constraint_violation(&self, x: &[f64]) -> f64 {
                (0.40 - x[0]).max(0.0) + (x[0] - 0.45).max(0.0)
            }
        }
        let res = run(
            &Strip(Zdt1 { n: 5 }),
            &Nsga2Config {
                population: 40,
                generations: 120,
                seed: 9,
                ..Nsga2Config::default()
            },
        );
        assert!(!res.archive.is_empty());
        assert!(res.archive.iter().all(|i| (0.40..=0.45).contains(&i.x[0])));
        let reference: Vec<Vec<f64>> = (0..200)
            .map(|k| {
                let f1 = 0.40 + 0.05 * k as f64 / 199.0;
                vec![f1, 1.0 - f1.sqrt()]
            })
            .collect();
        let d = igd(&objectives(&res.archive), &reference);
        assert!(d < 0.01, "IGD {d}");
    }

    /// Constrained fronts by hand: feasible designs in Pareto fronts first,
    /// then infeasible ones grouped by equal violation, increasing.
    #[test]
    fn constrained_fronts_order() {
        let ind = |f: [f64; 2]| Individual {
            x: vec![0.0],
            f: f.to_vec(),
        };
        let pool = vec![
            (ind([0.0, 0.0]), 2.0), // infeasible, best objectives
            (ind([1.0, 1.0]), 0.0), // feasible, front 0
            (ind([2.0, 2.0]), 0.0), // feasible, dominated: front 1
            (ind([0.5, 3.0]), 0.0), // feasible, front 0
            (ind([9.0, 9.0]), 0.5), // infeasible, small violation
            (ind([0.1, 0.1]), 2.0), // same violation as 0
            (ind([5.0, 5.0]), f64::INFINITY),
        ];
        let fronts = constrained_fronts(&pool);
        assert_eq!(
            fronts,
            vec![vec![1, 3], vec![2], vec![4], vec![0, 5], vec![6]]
        );
        let survivors = survive(pool, 4);
        let ranks: Vec<usize> = survivors.iter().map(|r| r.rank).collect();
        assert_eq!(ranks, vec![0, 0, 1, 2]);
        assert_eq!(survivors[3].violation, 0.5);
    }

    #[test]
    fn hyperplane4_100x100_archive_is_fast() {
        // Worst case for the archive: all 10 000 designs non-dominated.
        // Bound generous for loaded machines; measured ≈ 40 ms at
        // opt-level 2.
        let cfg = Nsga2Config::default();
        let t = std::time::Instant::now();
        let res = run(&Hyperplane4, &cfg);
        let elapsed = t.elapsed();
        assert_eq!(res.archive.len(), res.evaluations);
        assert!(res.evaluations > 9_900);
        assert!(elapsed.as_secs_f64() < 1.0, "took {elapsed:?}");
    }
}
