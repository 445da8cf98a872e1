//! Event segments of a course: a `bump`, `pothole`, `step`, `ramp`,
//! `chirp` or `measured` profile driven at the segment's speed, in the
//! same list as the random segments and mixed freely with them:
//!
//! ```yaml
//! courses:
//!   speed_bump:
//!     - {event: bump, height_m: 0.08, length_m: 3.7, speed_kmh: 30, duration_s: 6}
//!   mixed:
//!     - {s0: 64.0e-6, speed_kmh: 50, duration_s: 20}
//!     - {event: step, height_m: 0.1, ramp_m: 0.05, speed_kmh: 10, duration_s: 4}
//!     - {event: measured, file: profiles/generated.csv, speed_kmh: 50, duration_s: 8}
//! ```
//!
//! Each segment lasts `duration_s`: a flat lead-in of `lead_in_s` (0.5 s by
//! default), the shape over its length `L` at the speed `V` (`L/V`
//! seconds), then flat road at the shape's end level for the rest
//! (`duration_s − lead_in_s − L/V >= 0`, checked). The shapes and their
//! formulas are those of `stages::events::shapes` (bump: half-cosine; pothole:
//! depth, length, sharp/ramp/rounded edges; step: height over a ramp length;
//! ramp: grade over a length; chirp: swept sine of amplitude `A` from
//! `f_start_hz` to `f_end_hz` over `sweep_s` seconds, linear or
//! exponential, with a taper) and `stages::events::measured` (a CSV of
//! distance and elevation, resampled with its anti-alias filter).
//!
//! A measured profile's `file` is read when the experiment is loaded,
//! relative to the experiment file's folder; its content hash (blake3 of
//! the bytes) and its points enter the key of every node that drives it,
//! its path does not (a moved file with the same bytes computes nothing
//! again). A file that cannot be read or parsed is a load-time error with
//! the file's own line number; elevations that look like millimetres are a
//! warning (`--strict`: an error).

use super::SegmentSpec;
use serde::{Deserialize, Serialize};
use stages::ModelError;
use stages::events::{
    Bump, Chirp, Edge, EventSegment, MeasuredProfile, MeasuredShape, Pothole, Ramp, Shape, Step,
    Sweep, Track,
};
use std::path::{Path, PathBuf};

/// The kinds of event segment (`event:`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EventKind {
    /// Half-cosine bump: `height_m`, `length_m`.
    Bump,
    /// Pothole: `depth_m`, `length_m`, `edge`, `edge_length_m`.
    Pothole,
    /// Ramped step (a kerb): `height_m`, `ramp_m`.
    Step,
    /// Grade change: `grade`, `length_m`.
    Ramp,
    /// Swept sine: `amplitude_m`, `f_start_hz`, `f_end_hz`, `sweep_s`,
    /// `sweep`, `taper_s`.
    Chirp,
    /// A measured profile: `file`, `track`.
    Measured,
}

/// The names of [`EventKind`], in the order errors list them.
pub const KINDS: [&str; 6] = ["bump", "pothole", "step", "ramp", "chirp", "measured"];

/// A pothole's edge (`edge:`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EdgeKind {
    /// Vertical (one time step long on the sample grid).
    Sharp,
    /// Linear over `edge_length_m`.
    Ramp,
    /// Half-cosine over `edge_length_m` (the default).
    Rounded,
}

/// A chirp's sweep law (`sweep:`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SweepKind {
    /// Frequency linear in time.
    Linear,
    /// Equal time per octave (the default).
    Exponential,
}

/// The elevation column of a measured profile (`track:`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrackKind {
    /// The second column (the default).
    Left,
    /// The third column.
    Right,
}

/// Lead-in before the shape when `lead_in_s` is not given \[s\].
pub const DEFAULT_LEAD_IN_S: f64 = 0.5;

/// A measured profile read at load time: its outline (for the load-time
/// checks), the file it came from, its content hash, and its
/// plausibility warnings.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedProfile {
    /// The chosen track's first and last point ([`outline`]: the length
    /// the load-time checks read; the points are the `profile` node's).
    pub outline: std::sync::Arc<MeasuredProfile>,
    /// The file, resolved inside the experiment's folder.
    pub path: std::path::PathBuf,
    /// What the nodes that drive it name: the file's hash and the track.
    pub data: DataFile,
    /// The warnings, each naming its line.
    pub warnings: Vec<String>,
}

/// A data file as node parameters name it: the blake3 hash of its bytes
/// (hex) and the part of it used (a measured profile's track). Never its
/// path: a moved or renamed file with the same bytes keeps every key. The
/// engine gives a node whose parameters hold a `data_file` the file's own
/// node as an input (`crate::dag::DagBuilder::add`, the `profile` stage),
/// so the file is read once and its content is in the key once.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DataFile {
    /// blake3 of the file's bytes, hex.
    pub blake3: String,
    /// The elevation column used.
    pub track: TrackKind,
}

impl DataFile {
    /// The variant of its `profile` node, and (as `data@<variant>`) the
    /// input role of the nodes that read it.
    pub fn variant(&self) -> String {
        let t = match self.track {
            TrackKind::Left => "left",
            TrackKind::Right => "right",
        };
        format!("{}_{t}", &self.blake3[..self.blake3.len().min(16)])
    }
}

/// One event as a node parameter: its shape and lead-in (speed and
/// duration are the segment's). Everything the course depends on, and
/// nothing else: a measured profile is its points and its file's hash,
/// not its path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EventP {
    /// The shape.
    pub shape: ShapeP,
    /// Flat lead-in \[s\].
    pub lead_in_s: f64,
}

/// An event shape with its parameters (SI units, as in the file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ShapeP {
    /// Half-cosine bump.
    Bump {
        /// Height \[m\].
        height_m: f64,
        /// Length \[m\].
        length_m: f64,
    },
    /// Pothole.
    Pothole {
        /// Depth \[m\].
        depth_m: f64,
        /// Length, edges included \[m\].
        length_m: f64,
        /// Edge shape.
        edge: EdgeKind,
        /// Edge length \[m\] (0 for a sharp edge).
        edge_length_m: f64,
    },
    /// Ramped step.
    Step {
        /// Height \[m\] (negative: a step down).
        height_m: f64,
        /// Ramp length \[m\].
        ramp_m: f64,
    },
    /// Grade change.
    Ramp {
        /// Grade (rise over run).
        grade: f64,
        /// Length \[m\].
        length_m: f64,
    },
    /// Swept sine.
    Chirp {
        /// Amplitude \[m\].
        amplitude_m: f64,
        /// Start frequency \[Hz\].
        f_start_hz: f64,
        /// End frequency \[Hz\].
        f_end_hz: f64,
        /// Sweep duration \[s\].
        sweep_s: f64,
        /// Sweep law.
        sweep: SweepKind,
        /// Taper at each end \[s\].
        taper_s: f64,
    },
    /// Measured profile: the file and track it is read from (its points
    /// are the `profile` node's table).
    Measured {
        /// The file's hash and track.
        data_file: DataFile,
    },
}

impl ShapeP {
    /// The shape's name, as `stages::events::Shape::name` gives it.
    pub fn name(&self) -> &'static str {
        match self {
            ShapeP::Bump { .. } => "bump",
            ShapeP::Pothole { .. } => "pothole",
            ShapeP::Step { .. } => "step",
            ShapeP::Ramp { .. } => "ramp",
            ShapeP::Chirp { .. } => "chirp",
            ShapeP::Measured { .. } => "measured",
        }
    }

    /// The domain shape (validated by its constructor); `measured` gives a
    /// measured shape's points, read from its file's node (moved in).
    pub fn shape(&self, measured: Option<MeasuredProfile>) -> Result<Shape, ModelError> {
        Ok(match self {
            ShapeP::Bump { height_m, length_m } => Shape::Bump(Bump::new(*height_m, *length_m)?),
            ShapeP::Pothole {
                depth_m,
                length_m,
                edge,
                edge_length_m,
            } => {
                let e = match edge {
                    EdgeKind::Sharp => Edge::Sharp,
                    EdgeKind::Ramp => Edge::Ramp {
                        length: *edge_length_m,
                    },
                    EdgeKind::Rounded => Edge::Rounded {
                        length: *edge_length_m,
                    },
                };
                Shape::Pothole(Pothole::new(*depth_m, *length_m, e)?)
            }
            ShapeP::Step { height_m, ramp_m } => Shape::Step(Step::new(*height_m, *ramp_m)?),
            ShapeP::Ramp { grade, length_m } => Shape::Ramp(Ramp::new(*grade, *length_m)?),
            ShapeP::Chirp {
                amplitude_m,
                f_start_hz,
                f_end_hz,
                sweep_s,
                sweep,
                taper_s,
            } => {
                let law = match sweep {
                    SweepKind::Linear => Sweep::Linear,
                    SweepKind::Exponential => Sweep::Exponential,
                };
                Shape::Chirp(Chirp::new(
                    *amplitude_m,
                    *f_start_hz,
                    *f_end_hz,
                    *sweep_s,
                    law,
                    *taper_s,
                )?)
            }
            ShapeP::Measured { data_file } => {
                let p = measured.ok_or_else(|| ModelError {
                    quantity: "measured profile",
                    symbol: "file",
                    value: 0.0,
                    unit: "",
                    allowed: format!("the points of data file {}", data_file.variant()),
                })?;
                Shape::Measured(MeasuredShape::new(p, Track::Left)?)
            }
        })
    }
}

impl EventP {
    /// The event segment at `speed_kmh` \[km/h\] lasting `duration_s` \[s\]
    /// in all: the run-out is what the lead-in and the shape leave (an
    /// error naming `duration_s` when they leave less than nothing).
    /// `measured`: a measured shape's points ([`ShapeP::shape`]).
    pub fn segment(
        &self,
        speed_kmh: f64,
        duration_s: f64,
        measured: Option<MeasuredProfile>,
    ) -> Result<EventSegment, ModelError> {
        let shape = self.shape.shape(measured)?;
        let probe = EventSegment::new(shape, speed_kmh, self.lead_in_s, 0.0)?;
        let needed = probe.duration();
        if duration_s.is_nan() || duration_s < needed {
            return Err(ModelError {
                quantity: "event segment duration",
                symbol: "duration_s",
                value: duration_s,
                unit: "s",
                allowed: format!(
                    "at least lead_in_s + L/V = {needed:.4} s (the shape must complete inside its segment; add a run-out for the response to settle)"
                ),
            });
        }
        EventSegment::new(
            probe.into_shape(),
            speed_kmh,
            self.lead_in_s,
            duration_s - needed,
        )
    }
}

/// The fields each kind takes, besides `event`, `speed_kmh`, `duration_s`
/// and `lead_in_s`.
fn own_fields(kind: EventKind) -> &'static [&'static str] {
    match kind {
        EventKind::Bump => &["height_m", "length_m"],
        EventKind::Pothole => &["depth_m", "length_m", "edge", "edge_length_m"],
        EventKind::Step => &["height_m", "ramp_m"],
        EventKind::Ramp => &["grade", "length_m"],
        EventKind::Chirp => &[
            "amplitude_m",
            "f_start_hz",
            "f_end_hz",
            "sweep_s",
            "sweep",
            "taper_s",
        ],
        EventKind::Measured => &["file", "track"],
    }
}

/// The event-only fields given on `s`, by name.
fn given(s: &SegmentSpec) -> Vec<&'static str> {
    let f = |name, present: bool| present.then_some(name);
    [
        f("height_m", s.height_m.is_some()),
        f("depth_m", s.depth_m.is_some()),
        f("length_m", s.length_m.is_some()),
        f("edge", s.edge.is_some()),
        f("edge_length_m", s.edge_length_m.is_some()),
        f("ramp_m", s.ramp_m.is_some()),
        f("grade", s.grade.is_some()),
        f("amplitude_m", s.amplitude_m.is_some()),
        f("f_start_hz", s.f_start_hz.is_some()),
        f("f_end_hz", s.f_end_hz.is_some()),
        f("sweep_s", s.sweep_s.is_some()),
        f("sweep", s.sweep.is_some()),
        f("taper_s", s.taper_s.is_some()),
        f("file", s.file.is_some()),
        f("track", s.track.is_some()),
        f("lead_in_s", s.lead_in_s.is_some()),
    ]
    .into_iter()
    .flatten()
    .collect()
}

/// A problem with one field of a segment: (field name, message).
type Problem = (String, String);

/// Checks the fields of segment `s`: an event segment has its kind's
/// fields and no roughness; a random one no event field. `(field, message)`
/// relative to the segment.
pub fn check_fields(s: &SegmentSpec) -> Result<(), Problem> {
    let Some(kind) = s.event else {
        return match given(s).first() {
            Some(f) => Err((
                (*f).to_string(),
                format!(
                    "`{f}` belongs to an event segment: add `event:` (one of {}) or remove it",
                    KINDS.join(", ")
                ),
            )),
            None => Ok(()),
        };
    };
    let name = KINDS[kind as usize];
    if !s.s0.is_nan() || s.gd_n0.is_some() || s.waviness.is_some() || s.band_cycles_per_m.is_some()
    {
        let f = if s.s0.is_nan() { "gd_n0" } else { "s0" };
        return Err((
            f.into(),
            format!(
                "a {name} segment is an event and has no roughness: put the random road in its own segment before or after it"
            ),
        ));
    }
    let own = own_fields(kind);
    for f in given(s) {
        if f != "lead_in_s" && !own.contains(&f) {
            return Err((
                f.into(),
                format!(
                    "`{f}` does not belong to a {name} segment: its fields are {}, lead_in_s, speed_kmh, duration_s",
                    own.join(", ")
                ),
            ));
        }
    }
    Ok(())
}

/// The node parameter of event segment `s` (after [`check_fields`] and,
/// for a measured one, [`load_profile`]); `(field, message)` names a
/// missing field.
pub fn event_p(s: &SegmentSpec) -> Result<Option<EventP>, Problem> {
    let Some(kind) = s.event else {
        return Ok(None);
    };
    let name = KINDS[kind as usize];
    let need = |v: Option<f64>, f: &str| {
        v.ok_or_else(|| {
            (
                f.to_string(),
                format!(
                    "a {name} segment needs `{f}`; its fields are {}",
                    own_fields(kind).join(", ")
                ),
            )
        })
    };
    let shape = match kind {
        EventKind::Bump => ShapeP::Bump {
            height_m: need(s.height_m, "height_m")?,
            length_m: need(s.length_m, "length_m")?,
        },
        EventKind::Pothole => {
            let edge = s.edge.unwrap_or(EdgeKind::Rounded);
            let edge_length_m = match edge {
                EdgeKind::Sharp => {
                    if s.edge_length_m.is_some() {
                        return Err((
                            "edge_length_m".into(),
                            "a sharp edge has no length: remove edge_length_m or give edge: ramp or rounded".into(),
                        ));
                    }
                    0.0
                }
                _ => need(s.edge_length_m, "edge_length_m")?,
            };
            ShapeP::Pothole {
                depth_m: need(s.depth_m, "depth_m")?,
                length_m: need(s.length_m, "length_m")?,
                edge,
                edge_length_m,
            }
        }
        EventKind::Step => ShapeP::Step {
            height_m: need(s.height_m, "height_m")?,
            ramp_m: need(s.ramp_m, "ramp_m")?,
        },
        EventKind::Ramp => ShapeP::Ramp {
            grade: need(s.grade, "grade")?,
            length_m: need(s.length_m, "length_m")?,
        },
        EventKind::Chirp => ShapeP::Chirp {
            amplitude_m: need(s.amplitude_m, "amplitude_m")?,
            f_start_hz: need(s.f_start_hz, "f_start_hz")?,
            f_end_hz: need(s.f_end_hz, "f_end_hz")?,
            sweep_s: need(s.sweep_s, "sweep_s")?,
            sweep: s.sweep.unwrap_or(SweepKind::Exponential),
            taper_s: s.taper_s.unwrap_or(0.0),
        },
        EventKind::Measured => {
            let p = s.profile.as_ref().ok_or_else(|| {
                (
                    "file".to_string(),
                    "a measured segment needs `file`: a CSV of distance_m, elevation_m[, right_elevation_m], relative to the experiment file".to_string(),
                )
            })?;
            ShapeP::Measured {
                data_file: p.data.clone(),
            }
        }
    };
    Ok(Some(EventP {
        shape,
        lead_in_s: s.lead_in_s.unwrap_or(DEFAULT_LEAD_IN_S),
    }))
}

/// The segment field a stages symbol refers to (the chirp's `duration_s`
/// is its `sweep_s`; the speed and duration are the segment's own).
fn field_of_symbol(kind: EventKind, symbol: &str) -> String {
    match (kind, symbol) {
        (EventKind::Chirp, "duration_s") => "sweep_s".into(),
        (_, "run_out_s") | (_, "segment_starts") => "duration_s".into(),
        (_, s) => s.into(),
    }
}

/// Validates event segment `s` at step `dt_s` \[s\]: its shape's values
/// (the stages constructors), the duration it needs, a chirp sweeping
/// upwards and below the Nyquist frequency, a bump of positive height.
pub fn check(s: &SegmentSpec, dt_s: f64) -> Result<(), Problem> {
    let Some(kind) = s.event else {
        return Ok(());
    };
    let Some(e) = event_p(s)? else {
        return Ok(());
    };
    match e.shape {
        ShapeP::Bump { height_m, .. } if height_m.is_finite() && height_m <= 0.0 => {
            return Err((
                "height_m".into(),
                format!(
                    "a bump's height must be positive, not {height_m} m: for a dip use a pothole (depth_m)"
                ),
            ));
        }
        ShapeP::Chirp {
            f_start_hz,
            f_end_hz,
            ..
        } if f_end_hz <= f_start_hz => {
            return Err((
                "f_end_hz".into(),
                format!(
                    "the chirp must sweep upwards: f_end_hz ({f_end_hz} Hz) must exceed f_start_hz ({f_start_hz} Hz)"
                ),
            ));
        }
        ShapeP::Chirp { f_end_hz, .. } if f_end_hz >= 0.5 / dt_s => {
            return Err((
                "f_end_hz".into(),
                format!(
                    "{f_end_hz} Hz is not below the Nyquist frequency 1/(2 dt) = {} Hz of simulation.dt_s = {dt_s} s: lower f_end_hz or dt_s",
                    0.5 / dt_s
                ),
            ));
        }
        _ => {}
    }
    e.segment(
        s.speed_kmh,
        s.duration_s,
        s.profile.as_ref().map(|p| (*p.outline).clone()),
    )
    .map(|_| ())
    .map_err(|x| (field_of_symbol(kind, x.symbol), x.to_string()))
}

/// Largest data file an experiment may name \[bytes\] (256 MiB): a measured
/// profile of a few kilometres at millimetre spacing is tens of MB.
pub const MAX_DATA_FILE_BYTES: u64 = 256 * 1024 * 1024;

/// Folders besides the experiment's own from which `file:` may read:
/// `SUSPLAB_DATA_FILES`, a `:`-separated list the user sets (an experiment
/// file cannot widen its own reach).
pub const DATA_FILES_ENV: &str = "SUSPLAB_DATA_FILES";

/// The path of data file `file` named by an experiment in folder `base`,
/// refused unless it is a regular file of at most [`MAX_DATA_FILE_BYTES`]
/// inside `base` or a folder of [`DATA_FILES_ENV`] once every `..` and
/// symbolic link is resolved (`/etc/passwd`, `../../x`, `/dev/zero` and a
/// link out of the folder are all refused, before anything is read).
pub fn confined(base: &Path, file: &str) -> Result<PathBuf, String> {
    let joined = base.join(file);
    let path = std::fs::canonicalize(&joined).map_err(|e| {
        format!(
            "cannot read the data file {}: {e}; `file` is relative to the experiment file's folder",
            joined.display()
        )
    })?;
    let folder = |p: &Path| {
        std::fs::canonicalize(if p.as_os_str().is_empty() {
            Path::new(".")
        } else {
            p
        })
    };
    let mut roots: Vec<PathBuf> = folder(base).into_iter().collect();
    if let Some(extra) = std::env::var_os(DATA_FILES_ENV) {
        roots.extend(std::env::split_paths(&extra).filter_map(|p| folder(&p).ok()));
    }
    if !roots.iter().any(|r| path.starts_with(r)) {
        return Err(format!(
            "the data file {} is outside the experiment's folder {}: put it there (or below it) and name it relative to the experiment file, or allow its folder with {DATA_FILES_ENV}=<folder>",
            path.display(),
            roots
                .first()
                .map_or_else(|| base.display().to_string(), |r| r.display().to_string())
        ));
    }
    let meta = std::fs::metadata(&path)
        .map_err(|e| format!("cannot read the data file {}: {e}", path.display()))?;
    if !meta.is_file() {
        return Err(format!(
            "the data file {} is not a regular file: name a comma-separated text file",
            path.display()
        ));
    }
    if meta.len() > MAX_DATA_FILE_BYTES {
        return Err(format!(
            "the data file {} holds {} bytes, more than the {MAX_DATA_FILE_BYTES} bytes a data file may hold: shorten or thin the profile",
            path.display(),
            meta.len()
        ));
    }
    Ok(path)
}

/// Reads the measured profile of segment `s` (a `file` relative to
/// `base`, the experiment file's folder) and keeps its chosen track;
/// the message names the path and, for a bad file, its line.
pub fn load_profile(s: &SegmentSpec, base: &Path) -> Result<Option<LoadedProfile>, String> {
    if s.event != Some(EventKind::Measured) {
        return Ok(None);
    }
    let Some(file) = &s.file else {
        return Ok(None);
    };
    let path = confined(base, file)?;
    let bytes = std::fs::read(&path).map_err(|e| {
        format!(
            "cannot read the profile file {}: {e}; `file` is relative to the experiment file's folder",
            path.display()
        )
    })?;
    let blake3 = blake3::hash(&bytes).to_hex().to_string();
    let text = String::from_utf8(bytes).map_err(|e| {
        format!(
            "profile file {}: not UTF-8 text ({e}); write it as comma-separated text",
            path.display()
        )
    })?;
    let p = MeasuredProfile::parse_csv(&text)
        .map_err(|e| format!("profile file {}: {e}", path.display()))?;
    drop(text);
    // A profile shorter than a metre is no road measurement: most likely
    // its distances are in km (1000 times too short), refused here.
    let d = p.distance();
    let span = d.last().copied().unwrap_or(0.0) - d.first().copied().unwrap_or(0.0);
    if span < 1.0 {
        return Err(format!(
            "profile file {} spans {span} m of road over {} samples: distances must be in metres (a file in km spans 1000 times less); convert the first column",
            path.display(),
            d.len()
        ));
    }
    let track = match s.track.unwrap_or(TrackKind::Left) {
        TrackKind::Left => Track::Left,
        TrackKind::Right => Track::Right,
    };
    let track_kind = s.track.unwrap_or(TrackKind::Left);
    let warnings = p
        .warnings()
        .iter()
        .filter(|w| w.track == track)
        .map(|w| format!("profile file {}: {w}", path.display()))
        .collect();
    let one = p.into_track(track).ok_or_else(|| {
        format!(
            "profile file {} has one elevation column: remove `track: right` or add a third column",
            path.display()
        )
    })?;
    Ok(Some(LoadedProfile {
        outline: outline(&one),
        data: DataFile {
            blake3,
            track: track_kind,
        },
        path,
        warnings,
    }))
}

/// The first and last point of `p`: a profile of the same length, which
/// is all the load-time check of an event segment's duration reads (the
/// shape lasts `L/V`); the points themselves are the `profile` node's.
fn outline(p: &MeasuredProfile) -> std::sync::Arc<MeasuredProfile> {
    let (d, z) = (p.distance(), p.track(Track::Left).unwrap_or_default());
    let ends = |v: &[f64]| vec![v[0], v[v.len() - 1]];
    std::sync::Arc::new(
        MeasuredProfile::new(ends(d), ends(z), None)
            .unwrap_or_else(|_| unreachable!("two points of a checked profile")),
    )
}

/// Track `track` of `p` as a one-track profile (the left column of what
/// a measured shape drives), its columns moved.
pub fn one_track(p: MeasuredProfile, track: TrackKind) -> Result<MeasuredProfile, String> {
    let t = match track {
        TrackKind::Left => Track::Left,
        TrackKind::Right => Track::Right,
    };
    p.into_track(t).ok_or_else(|| {
        "one elevation column: remove `track: right` or add a third column".to_string()
    })
}

/// A random segment of the thesis' convention (no event fields).
pub fn random_segment(s0: f64, speed_kmh: f64, duration_s: f64) -> SegmentSpec {
    SegmentSpec {
        s0,
        gd_n0: None,
        waviness: None,
        band_cycles_per_m: None,
        speed_kmh,
        duration_s,
        event: None,
        height_m: None,
        depth_m: None,
        length_m: None,
        edge: None,
        edge_length_m: None,
        ramp_m: None,
        grade: None,
        amplitude_m: None,
        f_start_hz: None,
        f_end_hz: None,
        sweep_s: None,
        sweep: None,
        taper_s: None,
        file: None,
        track: None,
        lead_in_s: None,
        profile: None,
    }
}

#[cfg(test)]
mod tests {
    use stages::events::measured::{MeasuredLike, measured_like_csv};
    use stages::iso8608::{ISO_BAND, IsoSpectrum};

    /// The generator of `experiments/profiles/generated.csv`: 25 m of an
    /// ISO 8608 class C road (`Gd(n0) = 256e-6` m³, w = 2, 0.011–2.83
    /// cycles/m) at a mean spacing of 10 mm with 30 % jitter, seed 8608,
    /// by `stages::events::measured::measured_like_csv` (ISO 8608 synthesis
    /// summed at the points).
    fn generated() -> String {
        let sp = IsoSpectrum::new(256e-6, 2.0, ISO_BAND.0, ISO_BAND.1).unwrap();
        measured_like_csv(&MeasuredLike::new(25.0, 0.01, 0.3, sp, false, 8608).unwrap())
    }

    /// The shipped profile is the generator's output byte for byte
    /// (`make events-profile` rewrites it: `SUSPLAB_WRITE_PROFILE=1`).
    #[test]
    fn shipped_profile_is_generated() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../experiments/profiles/generated.csv"
        );
        let text = generated();
        if std::env::var_os("SUSPLAB_WRITE_PROFILE").is_some() {
            std::fs::write(path, &text).unwrap();
        }
        let shipped = std::fs::read_to_string(path).unwrap_or_default();
        assert!(
            shipped == text,
            "{path} is not the generator's output: run `make events-profile`"
        );
    }
}
