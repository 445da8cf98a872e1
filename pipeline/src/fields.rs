//! The table of every experiment field with its unit and meaning: the one
//! source of `susplab defaults`, `docs/experiment.md` and the "did you
//! mean" of the experiment loader (see [`crate::reference`]).

/// One documented field. `path` uses `<name>` for a map key chosen by the
/// user (course names) and `[]` for the items of a list.
#[derive(Debug, Clone, Copy)]
pub struct Field {
    /// Dotted path.
    pub path: &'static str,
    /// Unit, or `dimensionless`, or what the value is (`name`, `count`).
    pub unit: &'static str,
    /// One line of meaning.
    pub doc: &'static str,
}

const fn f(path: &'static str, unit: &'static str, doc: &'static str) -> Field {
    Field { path, unit, doc }
}

/// Every field (module doc), in the order `defaults` prints them.
pub const FIELDS: &[Field] = &[
    f(
        "name",
        "name",
        "folder under data/experiments/; letters, digits, '-' and '_'",
    ),
    f("description", "text", "free text, shown in the report"),
    f(
        "vehicle",
        "section",
        "the quarter car's fixed parameters and its passive baseline (sprung masses: sweep.mass_kg)",
    ),
    f("vehicle.unsprung_mass_kg", "kg", "unsprung (wheel) mass"),
    f(
        "vehicle.tire_stiffness_n_per_m",
        "N/m",
        "tire vertical stiffness (tire damping is zero)",
    ),
    f(
        "vehicle.passive_ks_n_per_m",
        "N/m",
        "stiffness of the passive baseline car",
    ),
    f(
        "vehicle.passive_cs_ns_per_m",
        "N·s/m",
        "damping of the passive baseline car",
    ),
    f(
        "design_space",
        "section",
        "the (ks, cs) box the GA and the grid search",
    ),
    f(
        "design_space.ks_n_per_m",
        "N/m",
        "[min, max] suspension stiffness",
    ),
    f(
        "design_space.cs_ns_per_m",
        "N·s/m",
        "[min, max] suspension damping",
    ),
    f(
        "objectives",
        "section",
        "how the four objectives are evaluated in the frequency domain",
    ),
    f(
        "objectives.band_hz",
        "Hz",
        "[low, high] temporal band of every RMS and of the synthesised roads",
    ),
    f(
        "objectives.road_s0",
        "m³",
        "roughness S0 of the road the GA optimises on (normalised objectives make it immaterial)",
    ),
    f("objectives.speed_kmh", "km/h", "speed of that road"),
    f(
        "objectives.nodes",
        "count",
        "Gauss–Legendre quadrature nodes per evaluation (at least 100)",
    ),
    f("simulation", "section", "time-domain settings"),
    f(
        "simulation.dt_s",
        "s",
        "integration step (exact first-order-hold discretisation); 1e-5 .. 2e-3",
    ),
    f(
        "courses",
        "section",
        "named road courses: ordered segments, continuous at the joins",
    ),
    f(
        "courses.<name>",
        "list",
        "the segments of one course, in order",
    ),
    f(
        "courses.<name>[].s0",
        "m³",
        "roughness S0 at Ω0 = 1/(2π) cycle/m, thesis convention: class means A 4e-6, B 16e-6, C 64e-6, D 256e-6",
    ),
    f(
        "courses.<name>[].gd_n0",
        "m³",
        "ISO 8608 form instead of s0: displacement PSD Gd(n0) at n0 = 0.1 cycle/m (class A 16e-6, B 64e-6, C 256e-6, D 1024e-6 geometric means)",
    ),
    f(
        "courses.<name>[].waviness",
        "dimensionless",
        "ISO 8608 waviness w, Gd(n) = Gd(n0)(n/n0)^-w (2 by default)",
    ),
    f(
        "courses.<name>[].band_cycles_per_m",
        "cycle/m",
        "ISO 8608 spatial band [n_lo, n_hi] ([0.011, 2.83] by default); the temporal band is speed × this",
    ),
    f(
        "courses.<name>[].speed_kmh",
        "km/h",
        "speed over the segment",
    ),
    f(
        "courses.<name>[].duration_s",
        "s",
        "duration of the segment (100 by default)",
    ),
    // Event segments (experiment::events).
    f(
        "courses.<name>[].event",
        "name",
        "an event segment instead of random road: bump, pothole, step, ramp, chirp or measured; lead-in, shape, then flat road until duration_s",
    ),
    f(
        "courses.<name>[].height_m",
        "m",
        "bump height (> 0) or step height (negative: a step down)",
    ),
    f("courses.<name>[].depth_m", "m", "pothole depth (0 .. 1]"),
    f(
        "courses.<name>[].length_m",
        "m",
        "bump, pothole (edges included) or ramp length",
    ),
    f(
        "courses.<name>[].edge",
        "name",
        "pothole edge: sharp, ramp or rounded (default)",
    ),
    f(
        "courses.<name>[].edge_length_m",
        "m",
        "pothole edge length (ramp or rounded; at most half the length)",
    ),
    f(
        "courses.<name>[].ramp_m",
        "m",
        "horizontal length over which a step rises (keeps the input finite)",
    ),
    f(
        "courses.<name>[].grade",
        "dimensionless",
        "ramp grade, rise over run (|g| <= 0.3)",
    ),
    f(
        "courses.<name>[].amplitude_m",
        "m",
        "chirp amplitude (0 .. 0.5]",
    ),
    f("courses.<name>[].f_start_hz", "Hz", "chirp start frequency"),
    f(
        "courses.<name>[].f_end_hz",
        "Hz",
        "chirp end frequency (above f_start_hz, below 1/(2 dt_s))",
    ),
    f("courses.<name>[].sweep_s", "s", "chirp sweep duration"),
    f(
        "courses.<name>[].sweep",
        "name",
        "chirp sweep law: linear or exponential (default)",
    ),
    f(
        "courses.<name>[].taper_s",
        "s",
        "chirp sin² taper at each end (0 by default)",
    ),
    f(
        "courses.<name>[].file",
        "path",
        "measured profile CSV (distance_m, elevation_m[, right_elevation_m]), relative to the experiment file and inside its folder (or a folder of SUSPLAB_DATA_FILES), at most 256 MiB; its content hash is in the key",
    ),
    f(
        "courses.<name>[].track",
        "name",
        "measured profile column: left (default) or right",
    ),
    f(
        "courses.<name>[].lead_in_s",
        "s",
        "flat road before the event (0.5 by default)",
    ),
    f("ga", "section", "NSGA-II (pymoo's defaults)"),
    f("ga.population", "count", "population size"),
    f("ga.generations", "count", "generations"),
    f(
        "ga.sbx_eta",
        "dimensionless",
        "SBX crossover distribution index",
    ),
    f(
        "ga.crossover_prob",
        "probability",
        "crossover probability per pair",
    ),
    f(
        "ga.mutation_eta",
        "dimensionless",
        "polynomial mutation distribution index",
    ),
    f(
        "ga.seed",
        "seed",
        "random seed of the GA and of the hypervolume samples",
    ),
    f(
        "ga.hv_samples",
        "count",
        "Monte Carlo samples of the hypervolume estimate (at least 1000)",
    ),
    f(
        "grid",
        "section",
        "the dense reference grid over the design box",
    ),
    f("grid.n", "count", "points per axis (n × n designs)"),
    f(
        "selection",
        "section",
        "trade-off selection of one design per road class (Table 3-2)",
    ),
    f(
        "selection.rules",
        "list",
        "four rules, for classes D, C, B and A in that order",
    ),
    f(
        "selection.rules[].class",
        "class letter",
        "the road class the rule picks for",
    ),
    f(
        "selection.rules[].targets",
        "targets",
        "[comfort, rattle, handling, natural frequency]: each min, max, ignore or !near x (x normalised, in [0, 1])",
    ),
    f(
        "selection.rules[].weights",
        "dimensionless",
        "weights of the four penalties",
    ),
    f(
        "selection.rules[].max_suspension_rms_m",
        "m",
        "optional cap on RMS suspension deflection on the cap road (null: none)",
    ),
    f(
        "selection.rules[].combine",
        "sum | max",
        "weighted sum of penalties, or their maximum (objectives in tandem)",
    ),
    f(
        "selection.cap_road_s0",
        "m³",
        "roughness of the road the cap is evaluated on",
    ),
    f(
        "selection.designs",
        "[N/m, N·s/m]",
        "pinned [ks, cs] for the states D, C, B, A, used instead of Table 3-6's picks (absent: picked from the Pareto sets)",
    ),
    f(
        "thresholds",
        "section",
        "the controller's thresholds (Tables 3-7, 3-8)",
    ),
    f(
        "thresholds.source",
        "model | published | given",
        "derived from the model, Appendix C's printed values, or thresholds.values (pinned)",
    ),
    f(
        "thresholds.values",
        "m/s²",
        "with source: given, per state 1 (D) .. 4 (A) the unsprung RMS at the boundaries [C↔D, B↔C, A↔B]",
    ),
    f(
        "thresholds.placement",
        "class_bound | class_mean",
        "boundary road of a derived threshold: the ISO class bound, or the class mean (the thesis)",
    ),
    f(
        "thresholds.mass_kg",
        "kg",
        "sprung mass the thresholds are derived at",
    ),
    f("thresholds.speed_kmh", "km/h", "speed they are derived at"),
    f(
        "controller",
        "section",
        "the lookup-table controller (Appendix C)",
    ),
    f(
        "controller.sample_rate_hz",
        "Hz",
        "rate at which the unsprung acceleration is sampled",
    ),
    f(
        "controller.window_s",
        "s",
        "moving window of the last samples (10.02 s: 1002 samples at 100 Hz); also the window of the spectral road estimators (rms_corrected, psd_fit) at their sensor's rate",
    ),
    f(
        "controller.count_fraction",
        "fraction",
        "share of the window above a threshold that says 'rougher' (335/1002 ≈ 1/3: P(|u| > σ) for Gaussian u)",
    ),
    f(
        "controller.deadband_s",
        "s",
        "time between decisions (5 s); also the spectral road estimators' decision period",
    ),
    f(
        "controller.window",
        "samples",
        "the window in samples at the controller rate (derived from window_s; give one or the other)",
    ),
    f(
        "controller.count_rule",
        "samples",
        "the count rule in samples (derived from count_fraction and the window)",
    ),
    f(
        "controller.deadband",
        "samples",
        "samples per decision (derived from deadband_s)",
    ),
    f(
        "controller.initial_state",
        "state",
        "state at the start: 1 (D design) .. 4 (A design)",
    ),
    f(
        "controller.hysteresis",
        "fraction",
        "relative hysteresis on the thresholds, in [0, 1) (0: the thesis)",
    ),
    f(
        "controller.stiffness_lag_s",
        "s",
        "first-order time constant of stiffness changes (null: instantaneous)",
    ),
    f("outputs", "section", "what is written besides the tables"),
    f(
        "outputs.rrd_seeds",
        "seeds",
        "road seeds whose runs are recorded (time-history Parquet, .rrd, figures)",
    ),
    f(
        "sweep",
        "section",
        "the values expanded as a cartesian product mass × course × seed",
    ),
    f("sweep.mass_kg", "kg", "sprung masses"),
    f("sweep.course", "names", "courses to run (keys of courses)"),
    f(
        "sweep.seed",
        "seeds",
        "road seeds: a list, or {count: N, start: S}",
    ),
    f("sweep.seed.count", "count", "number of seeds"),
    f("sweep.seed.start", "seed", "first seed"),
    f(
        "sweep.fields",
        "map",
        "any other field to vary: dotted path (as in this listing, `[i]` for a list item) → list of values; each combination is a variant with its own folder",
    ),
    f(
        "sweep.mode",
        "name",
        "how the lists of sweep.fields combine: cartesian (every combination) or zip (the i-th values together)",
    ),
    f(
        "sweep.names",
        "names",
        "folder names of the variants, in expansion order (default: derived from the values)",
    ),
    f(
        "targets",
        "stage names",
        "keep only these stages' nodes, what they read and their presentation (empty: every stage)",
    ),
    f(
        "limits",
        "section",
        "the most work the experiment may ask for, counted before anything runs (raise it for a larger study)",
    ),
    f(
        "limits.simulated_s",
        "s",
        "time-domain seconds simulated, summed over every run",
    ),
    f(
        "limits.evaluations",
        "count",
        "objective evaluations: GA individuals × generations, grid points, robust samples",
    ),
    f(
        "acknowledge",
        "list",
        "plausibility warnings the file expects: `--strict` accepts them and the reports print them with the reason (empty: none)",
    ),
    f(
        "acknowledge[].field",
        "field path",
        "the field the warning names (`sweep.seed`); a list's name covers all its items",
    ),
    f(
        "acknowledge[].reason",
        "text",
        "why the warning is intended; printed with it",
    ),
    f(
        "controllers",
        "section",
        "control laws compared on the sweep's roads, seed by seed, against a passive baseline",
    ),
    f(
        "controllers.baseline",
        "name",
        "the passive entry improvements are measured against (default: the first passive entry)",
    ),
    f(
        "controllers.damper_ns_per_m",
        "N·s/m",
        "default damper range [c_min, c_max] (default: design_space.cs_ns_per_m)",
    ),
    f(
        "controllers.ks_n_per_m",
        "N/m",
        "default fixed spring of the fixed-spring laws (default: vehicle.passive_ks_n_per_m)",
    ),
    f(
        "controllers.mass_kg",
        "kg",
        "sprung masses the laws run at, each one of sweep.mass_kg (default: all of them)",
    ),
    f(
        "controllers.metrics",
        "section",
        "how the metrics are taken",
    ),
    f(
        "controllers.metrics.settle_s",
        "s",
        "seconds at the start of every course left out of every metric (0)",
    ),
    f(
        "controllers.metrics.rattle_space_m",
        "m",
        "stroke beyond which a sample counts as a rattle-space exceedance (0.1)",
    ),
    f(
        "controllers.metrics.switch_threshold_ns_per_m",
        "N·s/m",
        "a change of the damper coefficient above this counts as a switch (10)",
    ),
    f(
        "controllers.hardware",
        "section",
        "damper dynamics, sensors, control rate (default: ideal, the law at every step)",
    ),
    f(
        "controllers.hardware.control_rate_hz",
        "Hz",
        "control rate: the simulation rate divided by a whole number (null: every step)",
    ),
    f(
        "controllers.hardware.damper_bandwidth_hz",
        "Hz",
        "bandwidth of the damper's first-order lag (0: ideal)",
    ),
    f(
        "controllers.hardware.sensors",
        "section",
        "body_accel, wheel_accel, stroke: {noise_rms, bias}; velocity: ideal | filtered; leak_hz; stroke_rate_cutoff_hz; seed",
    ),
    f(
        "controllers.corner",
        "section",
        "the nonlinear corner the laws run on, at every corner of the quarter, half or full car (default: the thesis' linear corner): damper, stops, tyre",
    ),
    f(
        "controllers.corner.damper",
        "section",
        "the damper's characteristic per setting (default: each law's own linear damper)",
    ),
    f(
        "controllers.corner.damper.settings",
        "list",
        "softest first: {form: linear, c_ns_per_m} | {form: digressive, rebound, compression: {low_ns_per_m, high_ns_per_m, knee_m_per_s}} | {form: table, velocity_m_per_s, force_n} | {form: csv, file}",
    ),
    f(
        "controllers.corner.damper.variable",
        "name",
        "continuous (any force between the softest and hardest curve) or discrete (the settings' curves only) (continuous)",
    ),
    f(
        "controllers.corner.damper.reference_velocity_m_per_s",
        "m/s",
        "stroke-velocity amplitude of the equivalent linear coefficient that matches a design's cs to a curve (0.3)",
    ),
    f(
        "controllers.corner.stops",
        "section",
        "bump and rebound stops (default: none)",
    ),
    f(
        "controllers.corner.stops.travel_m",
        "m",
        "[bump, rebound] stroke from the static ride position where the stops are met, bump negative (default: ±controllers.metrics.rattle_space_m)",
    ),
    f(
        "controllers.corner.stops.bump",
        "section",
        "{form: polynomial, k1_n_per_m, k2_n_per_m2, k3_n_per_m3} or {form: table, deflection_m, force_n}",
    ),
    f("controllers.corner.stops.rebound", "section", "as bump"),
    f(
        "controllers.corner.stops.damping_ns_per_m",
        "N·s/m",
        "damping while a stop is engaged (0)",
    ),
    f(
        "controllers.corner.rear_stops",
        "section",
        "half and full car: the rear axle's stops, as stops (default: stops; refused on the quarter car)",
    ),
    f(
        "controllers.corner.enveloping",
        "section",
        "the road the tyre follows over the short obstacles (bump, pothole, step) and measured profiles: {contact: moving_average, length_m} or {contact: point}; random road and the chirp are always followed at a point (default with the section: the 0.25 m moving average of the IRI procedure)",
    ),
    f(
        "controllers.corner.enveloping.contact",
        "name",
        "moving_average (the profile averaged over the contact patch) or point",
    ),
    f(
        "controllers.corner.enveloping.length_m",
        "m",
        "the contact patch's length, > 0 and at most its segment's length (0.25)",
    ),
    f(
        "controllers.corner.mr",
        "section",
        "an MR damper instead of a map: the modified Bouc–Wen model with coil lag (Spencer et al. 1997), quarter car only; refused beside damper and with vehicle_model (default: none)",
    ),
    f(
        "controllers.corner.mr.force_scale",
        "-",
        "κ, the factor on every force parameter (c0a, c0b, c1a, c1b, k0, k1, αa, αb): the same loops κ times the force, to scale the damper to a car's band (1)",
    ),
    f(
        "controllers.corner.mr.max_voltage_v",
        "V",
        "the highest voltage the driver gives; a law's hard design and a saturated request get it (2.25, the top of the published identification)",
    ),
    f(
        "controllers.corner.mr.parameters",
        "section",
        "the model's 14 parameters in SI, all given when the section is (default: Spencer et al. 1997, Table 1)",
    ),
    f(
        "controllers.corner.mr.parameters.c0a_ns_per_m",
        "N·s/m",
        "c0 at 0 V (2100)",
    ),
    f(
        "controllers.corner.mr.parameters.c0b_ns_per_m_v",
        "N·s/(m·V)",
        "c0's growth per volt (350)",
    ),
    f(
        "controllers.corner.mr.parameters.k0_n_per_m",
        "N/m",
        "k0, the stiffness at high velocity (4690)",
    ),
    f(
        "controllers.corner.mr.parameters.c1a_ns_per_m",
        "N·s/m",
        "c1 at 0 V, the viscous roll-off at low velocity (28300)",
    ),
    f(
        "controllers.corner.mr.parameters.c1b_ns_per_m_v",
        "N·s/(m·V)",
        "c1's growth per volt (295)",
    ),
    f(
        "controllers.corner.mr.parameters.k1_n_per_m",
        "N/m",
        "k1, the accumulator's stiffness (500)",
    ),
    f(
        "controllers.corner.mr.parameters.x0_m",
        "m",
        "x0, the accumulator's initial displacement; its preload is part of the static balance (0.143)",
    ),
    f(
        "controllers.corner.mr.parameters.alpha_a_n_per_m",
        "N/m",
        "α at 0 V, the hysteretic force's scale (14000)",
    ),
    f(
        "controllers.corner.mr.parameters.alpha_b_n_per_m_v",
        "N/(m·V)",
        "α's growth per volt (69500)",
    ),
    f(
        "controllers.corner.mr.parameters.gamma_per_m2",
        "1/m²",
        "γ, >= 0 (3.63e6)",
    ),
    f(
        "controllers.corner.mr.parameters.beta_per_m2",
        "1/m²",
        "β, with β + γ > 0 (3.63e6)",
    ),
    f("controllers.corner.mr.parameters.a", "-", "A, > 0 (301)"),
    f("controllers.corner.mr.parameters.n", "-", "n: 2 only (2)"),
    f(
        "controllers.corner.mr.parameters.eta_per_s",
        "1/s",
        "η, the coil's first-order lag rate (190)",
    ),
    f(
        "controllers.corner.tyre",
        "name",
        "bilateral (the thesis': pulls in tension) or unilateral (leaves the road) (bilateral)",
    ),
    f(
        "controllers.corner.max_substep_s",
        "s",
        "longest sub-step of the nonlinear integrator (0.0005)",
    ),
    f(
        "controllers.laws",
        "list",
        "the entries: {name, law, parameters}; law one of passive, lookup_table, skyhook_on_off, skyhook_continuous, groundhook_on_off, hybrid, add, sh_add, clipped_lqr, lookup_skyhook",
    ),
    f(
        "controllers.laws[].name",
        "name",
        "entry name (a column value; not semi_active, the thesis pipeline's lookup table in controllers.parquet)",
    ),
    f("controllers.laws[].law", "name", "which law"),
    f(
        "controllers.laws[].ks_n_per_m",
        "N/m",
        "fixed spring of this entry",
    ),
    f(
        "controllers.laws[].cs_ns_per_m",
        "N·s/m",
        "damping of a passive entry",
    ),
    f(
        "controllers.laws[].damper_ns_per_m",
        "N·s/m",
        "damper range [c_min, c_max] of this entry",
    ),
    f(
        "controllers.laws[].c_sky_ns_per_m",
        "N·s/m",
        "skyhook gain (skyhook_continuous, lookup_skyhook)",
    ),
    f("controllers.laws[].gain_ns_per_m", "N·s/m", "hybrid gain G"),
    f(
        "controllers.laws[].alpha",
        "dimensionless",
        "hybrid blend α in [0, 1] (1: skyhook, 0: groundhook)",
    ),
    f(
        "controllers.laws[].crossover_hz",
        "Hz",
        "SH-ADD crossover frequency (α = 2π f)",
    ),
    f(
        "controllers.laws[].lqr",
        "section",
        "clipped-LQR weights {q_accel, q_tire, q_stroke or q: 3×3, r}: Q ⪰ 0 on (body accel, tire deflection, stroke), r > 0 on force",
    ),
    f(
        "vehicle_model",
        "section",
        "half or full car (whole-vehicle parameters; the half car is one side), its 4- or 6-variable design searches and their hypervolume scoring; absent by default",
    ),
    f("vehicle_model.kind", "name", "half_car or full_car"),
    f(
        "vehicle_model.sprung_mass_kg",
        "kg",
        "sprung mass of the whole vehicle",
    ),
    f(
        "vehicle_model.pitch_inertia_kg_m2",
        "kg·m²",
        "pitch inertia of the whole vehicle about the CG (> 0)",
    ),
    f(
        "vehicle_model.roll_inertia_kg_m2",
        "kg·m²",
        "roll inertia about the CG (full car, > 0)",
    ),
    f(
        "vehicle_model.front_axle_m",
        "m",
        "front axle ahead of the CG",
    ),
    f("vehicle_model.rear_axle_m", "m", "rear axle behind the CG"),
    f(
        "vehicle_model.wheelbase_m",
        "m",
        "wheelbase; must equal front_axle_m + rear_axle_m",
    ),
    f("vehicle_model.track_m", "m", "track width (full car)"),
    f(
        "vehicle_model.unsprung_mass_kg",
        "kg",
        "unsprung mass per wheel",
    ),
    f(
        "vehicle_model.tire_stiffness_n_per_m",
        "N/m",
        "tire stiffness per wheel",
    ),
    f("vehicle_model.seat_x_m", "m", "seat ahead of the CG"),
    f(
        "vehicle_model.seat_y_m",
        "m",
        "seat left of the centre line (full car)",
    ),
    f(
        "vehicle_model.roll_arm_m",
        "m",
        "CG height above the roll axis (full car, roll gradient)",
    ),
    f(
        "vehicle_model.anti_roll_n_m_per_rad",
        "N·m/rad",
        "[min, max] of each axle's anti-roll bar (full-car design variables)",
    ),
    f(
        "vehicle_model.coherence",
        "section",
        "left-right track coherence of the full car",
    ),
    f(
        "vehicle_model.coherence.model",
        "name",
        "full (identical tracks), independent, constant (gamma) or exponential (rho)",
    ),
    f(
        "vehicle_model.coherence.gamma",
        "dimensionless",
        "coherence of the constant model, in [0, 1]",
    ),
    f(
        "vehicle_model.coherence.rho",
        "dimensionless",
        "decay of the exponential model γ = exp(−ρ n B), >= 0",
    ),
    f("vehicle_model.search", "section", "the design searches"),
    f(
        "vehicle_model.search.methods",
        "list",
        "nsga2 and/or sobol (scrambled Sobol' at the same evaluations)",
    ),
    f(
        "vehicle_model.search.seeds",
        "list",
        "GA seeds, also the Sobol' scramble seeds: a list or {count, start}",
    ),
    f(
        "vehicle_model.search.population",
        "count",
        "NSGA-II population",
    ),
    f(
        "vehicle_model.search.generations",
        "count",
        "NSGA-II generations (population × generations evaluations per search)",
    ),
    f(
        "vehicle_model.quality",
        "section",
        "normalisation bounds and hypervolume",
    ),
    f(
        "vehicle_model.quality.bounds_samples",
        "count",
        "scrambled Sobol' designs the normalisation bounds are taken over (plus the box corners)",
    ),
    f(
        "vehicle_model.quality.bounds_seed",
        "seed",
        "scramble seed of the bounds sample",
    ),
    f(
        "vehicle_model.quality.hv_samples",
        "count",
        "Monte Carlo samples of the hypervolume (shared by every archive)",
    ),
    f(
        "vehicle_model.quality.hv_seed",
        "seed",
        "seed of the hypervolume samples",
    ),
    f(
        "vehicle_model.quality.reference",
        "dimensionless",
        "reference point in every normalised objective (>= 1; 1 = worst value of the bounds sample)",
    ),
    f(
        "vehicle_model.lookup",
        "section",
        "the lookup-table controller on both axles of the half car against the passive car, on every course and seed of sweep (designs by selection.rules from the NSGA-II archive, thresholds by thresholds.placement and speed_kmh, settings of controller); absent: not run",
    ),
    f(
        "vehicle_model.lookup.modes",
        "names",
        "once (one classifier on the front wheel, the rear switched a wheelbase later), per_axle (one classifier per axle), rear_lqr (once, the rear damper a clipped LQR of the rear corner), preview (as rear_lqr plus the front axle's road over the wheelbase as preview), or several",
    ),
    f(
        "vehicle_model.lookup.archive_seed",
        "seed",
        "GA seed of the NSGA-II archive the designs are drawn from (default: the first of search.seeds)",
    ),
    f(
        "vehicle_model.lookup.record_seeds",
        "seeds",
        "road seeds whose runs are recorded as .rrd (body bounce, pitch, wheels, axle states); none by default",
    ),
    f(
        "vehicle_model.lookup.rear_lqr",
        "section",
        "the rear damper law of modes rear_lqr and preview (stages::vehicles::preview): LQR weights of the rear corner, damper range, previewed stretches; absent: these defaults",
    ),
    f(
        "vehicle_model.lookup.rear_lqr.q_accel",
        "1/(m/s²)²",
        "LQR weight on the rear body-point acceleration squared (>= 0)",
    ),
    f(
        "vehicle_model.lookup.rear_lqr.q_tire",
        "1/m²",
        "LQR weight on the rear tyre deflection squared (>= 0)",
    ),
    f(
        "vehicle_model.lookup.rear_lqr.q_stroke",
        "1/m²",
        "LQR weight on the rear stroke squared (>= 0)",
    ),
    f(
        "vehicle_model.lookup.rear_lqr.r",
        "1/N²",
        "LQR weight on the controllable force squared (> 0)",
    ),
    f(
        "vehicle_model.lookup.rear_lqr.damper_ns_per_m",
        "N·s/m",
        "rear damper range [c_min, c_max], 0 <= c_min < c_max; the car is discretised at c_min and the rest enters as a held force",
    ),
    f(
        "vehicle_model.lookup.rear_lqr.preview_points",
        "count",
        "stretches of the previewed wheelbase in the feedforward sum (1..=1000; 28 is 0.1 m on 2.8 m)",
    ),
    f(
        "pneumatic",
        "section",
        "the dual-chamber pneumatic spring in place of the linear ks (absent: none; {} is the documented passenger-car spring): pressure schedule, transitions, nonlinear Tables 4-x, volume sweep",
    ),
    f("pneumatic.a1_m2", "m²", "bore-side piston area A1"),
    f(
        "pneumatic.a2_m2",
        "m²",
        "rod-side (annulus) piston area A2, 0 < A2 <= A1 (rod area A1 - A2)",
    ),
    f(
        "pneumatic.v1_dead_m3",
        "m³",
        "bore-side dead volume (reservoir included), > 0",
    ),
    f("pneumatic.v2_dead_m3", "m³", "rod-side dead volume, > 0"),
    f(
        "pneumatic.stroke_m",
        "m",
        "stroke; ride height is mid-stroke",
    ),
    f(
        "pneumatic.n",
        "dimensionless",
        "polytropic index of p V^n = const, in [1, 1.4] (isothermal .. adiabatic)",
    ),
    f(
        "pneumatic.p_ambient_pa",
        "Pa",
        "ambient pressure (absolute)",
    ),
    f(
        "pneumatic.p_supply_pa",
        "Pa",
        "supply pressure (absolute), above the ambient",
    ),
    f(
        "pneumatic.valving",
        "name",
        "flow (ISO 6358 valves, the air's own lag) or instant (charges jump at the decision)",
    ),
    f(
        "pneumatic.supply_conductance_m3_per_s_pa",
        "m³/(s·Pa)",
        "sonic conductance C of each supply valve (1 dm³/(s·bar) = 1e-8)",
    ),
    f(
        "pneumatic.exhaust_conductance_m3_per_s_pa",
        "m³/(s·Pa)",
        "sonic conductance C of each exhaust valve",
    ),
    f(
        "pneumatic.critical_ratio",
        "dimensionless",
        "critical pressure ratio b of the valves, in [0, 1)",
    ),
    f(
        "pneumatic.air_temperature_k",
        "K",
        "temperature of the air flowing",
    ),
    f(
        "pneumatic.valve_band",
        "dimensionless",
        "relative charge error at which a valve is fully open, in (0, 1]",
    ),
    f(
        "pneumatic.load_holding",
        "bool",
        "drive both chambers along the line of load-carrying charges",
    ),
    f(
        "pneumatic.substeps",
        "count",
        "integration steps per road sample (1 .. 1000)",
    ),
    f(
        "pneumatic.transition_duration_s",
        "s",
        "length of each rig transition record",
    ),
    f(
        "pneumatic.transition_dt_s",
        "s",
        "sample period of the rig transitions",
    ),
    f(
        "pneumatic.pressure_sensor_sd_pa",
        "Pa",
        "standard deviation of each pressure sensor, for the error of the load estimate",
    ),
    f(
        "pneumatic.volume_factors",
        "dimensionless",
        "both dead volumes × each factor, run beside × 1 (the volume sweep)",
    ),
    f(
        "pneumatic.ga",
        "section",
        "NSGA-II with the spring's reach as a constraint (constrained domination): one lookup table per sprung mass and one at the nominal mass, both evaluated on the same roads (absent: none)",
    ),
    f(
        "pneumatic.ga.volume_factor",
        "dimensionless",
        "dead volumes × this factor for the spring whose reach constrains the GA (default 1)",
    ),
    f(
        "pneumatic.ga.road_friendly",
        "bool",
        "also require the EU 96/53/EC body mode (damped frequency <= 2.0 Hz, damping ratio >= 0.2) at the heaviest load each table serves: every mass for the single table, its own for a per-load one (default false)",
    ),
    f(
        "pneumatic.ga.nominal_mass_kg",
        "kg",
        "mass the single-mass table is designed at, one of sweep.mass_kg (default: the middle one)",
    ),
    f(
        "estimation",
        "section",
        "road estimators behind a faulty accelerometer, over class changes at known times, at several speeds and masses, closed and open loop",
    ),
    f(
        "estimation.courses",
        "names",
        "courses of `courses:` the estimators drive (default: sweep.course)",
    ),
    f(
        "estimation.speeds_kmh",
        "km/h",
        "each course is driven with every segment at each of these speeds (empty: its own speeds)",
    ),
    f(
        "estimation.mass_kg",
        "kg",
        "sprung masses (default: sweep.mass_kg); the designs and thresholds stay the pipeline's",
    ),
    f(
        "estimation.seeds",
        "seeds",
        "road and sensor-noise seeds: a list or {count, start} (default: sweep.seed)",
    ),
    f("estimation.seeds.count", "count", "number of seeds"),
    f("estimation.seeds.start", "seed", "first seed"),
    f(
        "estimation.loops",
        "names",
        "closed (the estimate picks the design) and/or open (open_loop_design throughout) (default: [closed])",
    ),
    f(
        "estimation.open_loop_design",
        "name",
        "A, B, C or D: the selected design driven in open loop (B)",
    ),
    f(
        "estimation.baseline",
        "name",
        "the estimator entry that stands for the thesis' controller (default: the first count_rule)",
    ),
    f(
        "estimation.sensors",
        "list",
        "sensor cases of the unsprung accelerometer (default: one ideal sensor at 100 Hz)",
    ),
    f(
        "estimation.sensors[].name",
        "name",
        "case name (a column value)",
    ),
    f(
        "estimation.sensors[].noise_rms_m_s2",
        "m/s²",
        "white noise RMS at the output rate (>= 0)",
    ),
    f(
        "estimation.sensors[].noise_density_ug",
        "µg/√Hz",
        "white noise density as data sheets give it; RMS = density · √(rate / 2)",
    ),
    f(
        "estimation.sensors[].noise_fraction_of_class_a",
        "dimensionless",
        "white noise RMS as a fraction of the class-A signal RMS (A design, class-A mean road, the run's speed and mass)",
    ),
    f("estimation.sensors[].bias_mg", "mg", "constant bias (0)"),
    f(
        "estimation.sensors[].bits",
        "bits",
        "quantiser resolution (with range_g; none: not quantised)",
    ),
    f(
        "estimation.sensors[].range_g",
        "g",
        "quantiser full scale ±range_g (with bits)",
    ),
    f(
        "estimation.sensors[].sample_rate_hz",
        "Hz",
        "output rate: the simulation rate divided by a whole number (100)",
    ),
    f(
        "estimation.sensors[].dropout",
        "section",
        "a dropout {start_s, duration_s, mode: stuck | missing}",
    ),
    f(
        "estimation.sensors[].dropout.start_s",
        "s",
        "start of the dropout",
    ),
    f(
        "estimation.sensors[].dropout.duration_s",
        "s",
        "length of the dropout",
    ),
    f(
        "estimation.sensors[].dropout.mode",
        "name",
        "stuck (holds the last output) or missing (no samples)",
    ),
    f(
        "estimation.estimators",
        "list",
        "the entries: {name, kind, hysteresis, min_dwell_s, known_noise}; kind one of count_rule, rms_corrected, psd_fit",
    ),
    f(
        "estimation.estimators[].name",
        "name",
        "entry name (a column value)",
    ),
    f(
        "estimation.estimators[].kind",
        "name",
        "count_rule (the thesis' Appendix C with the controller's settings and the pipeline's thresholds), rms_corrected or psd_fit",
    ),
    f(
        "estimation.estimators[].hysteresis",
        "dimensionless",
        "relative hysteresis: on the thresholds for count_rule (0: controller.hysteresis), on the ISO class bounds of S0 otherwise, in [0, 0.6)",
    ),
    f(
        "estimation.estimators[].min_dwell_s",
        "s",
        "minimum time between switches (>= 0; 0: none)",
    ),
    f(
        "estimation.estimators[].known_noise",
        "bool",
        "whether rms_corrected / psd_fit subtract the sensor's noise variance (true)",
    ),
    f(
        "estimation.check",
        "section",
        "the open-loop check of rms_corrected on stationary roads (none: not run)",
    ),
    f(
        "estimation.check.duration_s",
        "s",
        "length of each stationary run, 20 .. 3600 (300)",
    ),
    f(
        "estimation.check.seeds",
        "count",
        "road seeds per (speed, mass, design), 1 .. 100 (4)",
    ),
    f(
        "robust",
        "section",
        "robust designs: the GA on a robust statistic over perturbed cars, selection and thresholds rebuilt from that Pareto set, nominal against robust on a perturbed population",
    ),
    f(
        "robust.mass_kg",
        "kg",
        "sprung mass of the robust GA, one of sweep.mass_kg (its extremes normalise the objectives)",
    ),
    f(
        "robust.stochastic",
        "section",
        "ms (sprung mass, kg), kt (tire stiffness, N/m), cs (damper tolerance, N·s/m), ks (spring rate, N/m): each fixed | {normal: {sd}} | {uniform: {half_width}} | {relative_normal: {sd}} | {relative_uniform: {half_width}}",
    ),
    f(
        "robust.statistic",
        "section",
        "{mean_plus_k_sigma: {k}} (k >= 0) or {quantile: {q}} (0 <= q <= 1) over the samples of a design",
    ),
    f(
        "robust.samples",
        "count",
        "perturbed cars per design in the GA (common random numbers), 1 .. 1024 (16)",
    ),
    f(
        "robust.seed",
        "seed",
        "seed of the GA's samples; the comparison population uses seed + 1 (0)",
    ),
    f(
        "robust.population",
        "count",
        "perturbed cars of the nominal-against-robust comparison, 10 .. 100000 (500)",
    ),
];

/// The entry of a concrete path (`courses.course1[0].s0` matches
/// `courses.<name>[].s0`).
pub fn field(path: &str) -> Option<&'static Field> {
    let g = generalise(path);
    FIELDS.iter().find(|f| f.path == g)
}

/// `courses.x[3].s0` → `courses.<name>[].s0`.
pub fn generalise(path: &str) -> String {
    let mut out = String::new();
    let mut in_index = false;
    for c in path.chars() {
        match c {
            '[' => {
                in_index = true;
                out.push_str("[]");
            }
            ']' => in_index = false,
            _ if in_index => {}
            _ => out.push(c),
        }
    }
    if let Some(rest) = out.strip_prefix("courses.") {
        let tail = rest.find(['.', '[']).map(|i| &rest[i..]).unwrap_or("");
        return format!("courses.<name>{tail}");
    }
    out
}

/// A field's physical range: a value outside it is no vehicle's and no
/// road's (most often a unit slip: a stiffness in kN/m, a mass in tonnes,
/// a speed in m/s read as km/h), so it is an error at load, not a
/// warning. The ranges are wide on purpose: the plausibility warnings
/// ([`crate::experiment::warnings`]) flag what is merely unusual inside
/// them.
#[derive(Debug, Clone, Copy)]
pub struct Range {
    /// Field path as in [`FIELDS`] (a list's items share it).
    pub path: &'static str,
    /// Smallest accepted value, in the field's unit.
    pub min: f64,
    /// Largest accepted value.
    pub max: f64,
    /// The likely slip, said in the error.
    pub hint: &'static str,
}

const fn r(path: &'static str, min: f64, max: f64, hint: &'static str) -> Range {
    Range {
        path,
        min,
        max,
        hint,
    }
}

const SPRUNG: &str = "a corner's sprung mass in kg (a mass in tonnes?)";
const SPRING: &str = "a stiffness in N/m (a value in kN/m?)";
const DAMPER: &str = "a damping rate in N·s/m (a value in kN·s/m?)";
const SPEED: &str = "a speed in km/h (a value in m/s is 3.6 times smaller)";

/// Every field with a physical range (module doc of [`Range`]).
pub const RANGES: &[Range] = &[
    r("sweep.mass_kg", 10.0, 100_000.0, SPRUNG),
    r("thresholds.mass_kg", 10.0, 100_000.0, SPRUNG),
    r("controllers.mass_kg", 10.0, 100_000.0, SPRUNG),
    r("estimation.mass_kg", 10.0, 100_000.0, SPRUNG),
    r("robust.mass_kg", 10.0, 100_000.0, SPRUNG),
    r("pneumatic.ga.nominal_mass_kg", 10.0, 100_000.0, SPRUNG),
    r(
        "vehicle.unsprung_mass_kg",
        1.0,
        10_000.0,
        "a wheel's mass in kg",
    ),
    r(
        "vehicle_model.unsprung_mass_kg",
        1.0,
        10_000.0,
        "a wheel's mass in kg",
    ),
    r(
        "vehicle_model.sprung_mass_kg",
        20.0,
        400_000.0,
        "a vehicle's sprung mass in kg (a mass in tonnes?)",
    ),
    r(
        "vehicle_model.pitch_inertia_kg_m2",
        1.0,
        1.0e8,
        "an inertia in kg·m²",
    ),
    r(
        "vehicle_model.roll_inertia_kg_m2",
        1.0,
        1.0e8,
        "an inertia in kg·m²",
    ),
    r(
        "vehicle_model.wheelbase_m",
        0.3,
        30.0,
        "a wheelbase in m (a value in mm or km?)",
    ),
    r(
        "vehicle_model.track_m",
        0.3,
        10.0,
        "a track width in m (a value in mm or km?)",
    ),
    r(
        "vehicle.tire_stiffness_n_per_m",
        1.0e4,
        1.0e8,
        "a tire's stiffness in N/m (a value in kN/m?)",
    ),
    r(
        "vehicle_model.tire_stiffness_n_per_m",
        1.0e4,
        1.0e8,
        "a tire's stiffness in N/m (a value in kN/m?)",
    ),
    r("vehicle.passive_ks_n_per_m", 500.0, 1.0e8, SPRING),
    r("design_space.ks_n_per_m", 500.0, 1.0e8, SPRING),
    r("controllers.ks_n_per_m", 500.0, 1.0e8, SPRING),
    r("controllers.laws[].ks_n_per_m", 500.0, 1.0e8, SPRING),
    r("vehicle.passive_cs_ns_per_m", 10.0, 1.0e6, DAMPER),
    r("design_space.cs_ns_per_m", 10.0, 1.0e6, DAMPER),
    r("controllers.damper_ns_per_m", 10.0, 1.0e6, DAMPER),
    r("controllers.laws[].cs_ns_per_m", 10.0, 1.0e6, DAMPER),
    r("controllers.laws[].damper_ns_per_m", 10.0, 1.0e6, DAMPER),
    r("controllers.laws[].c_sky_ns_per_m", 0.0, 1.0e6, DAMPER),
    r("controllers.laws[].gain_ns_per_m", 0.0, 1.0e6, DAMPER),
    r(
        "vehicle_model.lookup.rear_lqr.damper_ns_per_m",
        10.0,
        1.0e6,
        DAMPER,
    ),
    r("objectives.speed_kmh", 1.0, 500.0, SPEED),
    r("courses.<name>[].speed_kmh", 1.0, 500.0, SPEED),
    r("thresholds.speed_kmh", 1.0, 500.0, SPEED),
    r("estimation.speeds_kmh", 1.0, 500.0, SPEED),
    r(
        "pneumatic.air_temperature_k",
        150.0,
        500.0,
        "a temperature in kelvin (a value in °C?)",
    ),
    r(
        "pneumatic.p_ambient_pa",
        1.0e3,
        1.0e6,
        "a pressure in Pa (a value in bar or kPa?)",
    ),
    r(
        "pneumatic.p_supply_pa",
        1.0e4,
        1.0e8,
        "a pressure in Pa (a value in bar or kPa?)",
    ),
    r(
        "limits.simulated_s",
        1.0,
        1.0e12,
        "a limit in simulated seconds",
    ),
    r(
        "limits.evaluations",
        1.0,
        1.0e15,
        "a limit in objective evaluations",
    ),
];

/// The physical range of the field at the generalised `path` (a list's
/// items, `design_space.ks_n_per_m[]`, share their list's range).
pub fn range(path: &str) -> Option<&'static Range> {
    let own = path.strip_suffix("[]").unwrap_or(path);
    RANGES.iter().find(|r| r.path == path || r.path == own)
}
