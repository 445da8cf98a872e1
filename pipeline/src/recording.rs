//! Rerun recordings (`.rrd` files) of simulated time histories.
//!
//! This module owns everything susplab does with the Rerun SDK:
//!
//! * the in-memory shape of a recording ([`Recording`], a shared `time` timeline plus a list of
//!   scalar [`Series`]) and its validation (every series must have one value per time stamp,
//!   entity paths must be plain and unique, time stamps finite);
//! * encoding it with the Rerun SDK and writing it to disk atomically ([`write_rrd`],
//!   [`write_rrd_with`]): the bytes go to a hidden temporary file in the destination directory,
//!   which is synced and then renamed over the destination, so a reader (or a crash) never sees a
//!   half-written `.rrd` where a good one is expected;
//! * reading a file back with Rerun's own decoder to count the rows logged per entity path
//!   ([`rrd_row_counts`]), which the tests and `susplab show` use; a cut-off file is an error
//!   there, not a shorter recording.
//!
//! Each series is logged with a single columnar `send_columns` call on a duration timeline named
//! [`TIMELINE`] (`time`), in seconds, so even 200,000 samples × a dozen series take a fraction of a
//! second. Discrete signals such as the controller state (values 1.0 to 4.0) are ordinary
//! series; list their entity paths in [`WriteOptions::stepped`] to have the viewer draw them as a
//! staircase instead of interpolating between states.
//!
//! # Opening a file
//!
//! susplab does not embed a viewer. Install the Rerun viewer of the same minor version as the SDK
//! used here (0.36, e.g. `pip install rerun-sdk==0.36.*` or `cargo install rerun-cli --version
//! ^0.36`) and run
//!
//! ```text
//! rerun path/to/FILE.rrd
//! ```
//!
//! The `time` timeline shows seconds since the start of the simulation. A recording written
//! with [`WriteOptions::views`] carries its layout (a blueprint, [`View`]): time-series panels
//! stacked top to bottom, the runs of a signal overlaid in distinct colours, the panels' time
//! axes linked. The viewer keeps one layout per application id, so recordings of different
//! shapes use different application ids. The recording is listed under its recording id.
//! [`rrd_layout`] reads the layout and name back.
//!
//! # Reproducibility
//!
//! The application id and recording id come from the [`Recording`], so reruns of the same inputs
//! land in the same recording in the viewer, and no wall-clock start time is written. The bytes
//! are not identical between runs, though: Rerun stamps every chunk and row with a fresh,
//! time-based id.

use std::collections::{BTreeMap, BTreeSet};
use std::fs::File;
use std::io::{BufReader, Write as _};
use std::path::{Path, PathBuf};

use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};

/// Name of the timeline every series is logged on: a duration timeline, in seconds.
pub const TIMELINE: &str = "time";

/// One scalar time series: an entity path such as `passive/sprung_accel` and its samples (one per time stamp).
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Rerun entity path, e.g. `passive/sprung_accel`: parts made of letters, digits, `_`, `-`
    /// and `.`, separated by `/` (a leading `/` is accepted and ignored).
    pub entity_path: String,
    /// One value per entry of [`Recording::time_s`].
    pub values: Vec<f64>,
}

impl Series {
    /// A series from an entity path and its samples.
    pub fn new(entity_path: impl Into<String>, values: Vec<f64>) -> Self {
        Self {
            entity_path: entity_path.into(),
            values,
        }
    }

    /// A discrete-state series (for instance the controller state, numbered 1 to 4), stored as
    /// scalars like any other series. Pass its entity path in [`WriteOptions::stepped`] as well
    /// to have the viewer draw it as a staircase.
    pub fn from_states(
        entity_path: impl Into<String>,
        states: impl IntoIterator<Item = u8>,
    ) -> Self {
        Self::new(entity_path, states.into_iter().map(f64::from).collect())
    }
}

/// A whole recording: a shared `time` timeline in seconds and the series logged on it.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// Rerun application id (the viewer groups recordings by it), e.g. `susplab`. Must not be empty.
    pub application_id: String,
    /// Rerun recording id; keep it fixed for a given set of inputs. Must not be empty.
    pub recording_id: String,
    /// Time stamps in seconds, shared by every series. Must be finite.
    pub time_s: Vec<f64>,
    /// The series to log, each with one value per time stamp.
    pub series: Vec<Series>,
}

/// How [`write_rrd_with`] presents the series in the viewer.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct WriteOptions {
    /// Entity paths of series holding discrete states (e.g. the controller state, 1.0 to 4.0).
    /// The viewer draws them as step lines, holding each value until the next sample, instead
    /// of drawing slopes between states. Each must name a series of the recording.
    pub stepped: Vec<String>,
    /// The viewer layout: time-series panels stacked top to bottom in this order, their time
    /// axes linked. Empty: no layout is written and the viewer arranges the series itself.
    pub views: Vec<View>,
}

/// One panel of the viewer layout: a time-series plot of several series overlaid.
///
/// Each series is drawn in its own colour (by its place in the panel; translucent where several
/// overlap) and labelled in the
/// legend by the parts of its entity path that the panel's series do not all share, so
/// `passive/sprung_accel` and `semi_active/sprung_accel` read `passive` and `semi_active`.
/// A series listed in several panels takes its colour and label from the first.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct View {
    /// The panel's title, e.g. `sprung_accel`.
    pub title: String,
    /// Entity paths of the series shown; each must name a series of the recording.
    pub series: Vec<String>,
}

impl View {
    /// A panel titled `title` showing `series`.
    pub fn new(
        title: impl Into<String>,
        series: impl IntoIterator<Item = impl Into<String>>,
    ) -> Self {
        Self {
            title: title.into(),
            series: series.into_iter().map(Into::into).collect(),
        }
    }
}

/// The layout and name stored in an `.rrd` file, as read back by [`rrd_layout`].
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Layout {
    /// The recording's display name (its recording id), if one was written.
    pub recording_name: Option<String>,
    /// The panels of the layout, top to bottom.
    pub views: Vec<View>,
    /// Whether the time axes of all panels are linked.
    pub linked_time_axes: bool,
}

/// Everything that can go wrong writing or reading a recording.
#[derive(Debug, thiserror::Error)]
pub enum RecordingError {
    /// A series does not have exactly one value per time stamp.
    #[error(
        "series `{entity_path}` has {values_len} values but the `time` timeline has {time_len} stamps"
    )]
    LengthMismatch {
        /// Entity path of the offending series.
        entity_path: String,
        /// Number of values in the series.
        values_len: usize,
        /// Number of time stamps in the recording.
        time_len: usize,
    },

    /// An entity path is not a plain Rerun entity path.
    #[error("`{entity_path}` is not a plain entity path: {reason}")]
    InvalidEntityPath {
        /// The entity path as given.
        entity_path: String,
        /// What is wrong with it.
        reason: String,
    },

    /// Two series share an entity path (their rows would be merged in the file).
    #[error("entity path `{entity_path}` is used by more than one series")]
    DuplicateEntityPath {
        /// The shared entity path.
        entity_path: String,
    },

    /// [`WriteOptions::stepped`] names an entity path that no series has.
    #[error("stepped series `{entity_path}` is not one of the recording's series")]
    UnknownSteppedSeries {
        /// The entity path as given in the options.
        entity_path: String,
    },

    /// A [`View`] of [`WriteOptions::views`] names an entity path that no series has.
    #[error("view `{view}` shows `{entity_path}`, which is not one of the recording's series")]
    UnknownViewSeries {
        /// Title of the view.
        view: String,
        /// The entity path as given in the view.
        entity_path: String,
    },

    /// A time stamp is NaN or infinite.
    #[error("time stamp #{index} is {value}, not a finite number of seconds")]
    NonFiniteTime {
        /// Index into [`Recording::time_s`].
        index: usize,
        /// The offending value.
        value: f64,
    },

    /// The application or recording id is empty.
    #[error("the recording's {field} is empty")]
    EmptyId {
        /// `application_id` or `recording_id`.
        field: &'static str,
    },

    /// The Rerun SDK failed to build, encode or decode the recording.
    #[error("rerun failed {action} `{}`", path.display())]
    Rerun {
        /// The `.rrd` file being written or read.
        path: PathBuf,
        /// What was being done, e.g. "encoding".
        action: &'static str,
        /// The SDK's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync + 'static>,
    },

    /// An `.rrd` file is cut off or was written without a footer.
    #[error("`{}` is not a complete .rrd file: {detail}", path.display())]
    Incomplete {
        /// The file that was read.
        path: PathBuf,
        /// What is missing.
        detail: String,
    },

    /// A file-system operation failed.
    #[error("I/O error {action} `{}`", path.display())]
    Io {
        /// The file or directory involved.
        path: PathBuf,
        /// What was being done, e.g. "renaming the temporary file onto".
        action: &'static str,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
}

impl RecordingError {
    fn rerun(
        path: &Path,
        action: &'static str,
        source: impl Into<Box<dyn std::error::Error + Send + Sync + 'static>>,
    ) -> Self {
        Self::Rerun {
            path: path.to_path_buf(),
            action,
            source: source.into(),
        }
    }

    fn io(path: &Path, action: &'static str, source: std::io::Error) -> Self {
        Self::Io {
            path: path.to_path_buf(),
            action,
            source,
        }
    }
}

/// Writes `rec` to `path` atomically: to a temporary file in the same directory, flushed, then renamed over `path`, so a crash never leaves a half-written .rrd where a good one is expected.
///
/// The recording is validated before anything touches the disk; on any error `path` is left as
/// it was and the temporary file is removed. Same as [`write_rrd_with`] with default options.
///
/// # Errors
///
/// [`RecordingError::LengthMismatch`] if a series does not have one value per time stamp, the
/// other validation variants for bad ids, entity paths or time stamps,
/// [`RecordingError::Rerun`] if the SDK fails to encode, and [`RecordingError::Io`] if the
/// temporary file cannot be written, synced or renamed.
pub fn write_rrd(path: &Path, rec: &Recording) -> Result<(), RecordingError> {
    write_rrd_with(path, rec, &WriteOptions::default())
}

/// [`write_rrd`] with presentation options, e.g. step lines for the controller state.
///
/// # Errors
///
/// As [`write_rrd`], plus [`RecordingError::UnknownSteppedSeries`] if
/// [`WriteOptions::stepped`] names an entity path that no series has.
pub fn write_rrd_with(
    path: &Path,
    rec: &Recording,
    options: &WriteOptions,
) -> Result<(), RecordingError> {
    let entity_paths = validate(rec, options)?;
    let bytes = encode(path, rec, &entity_paths, options)?;
    write_atomically(path, |file| file.write_all(&bytes))
}

/// Decodes an .rrd file and returns, per entity path, the number of rows (time stamps) logged for it. Used by tests and by `susplab show`.
///
/// Keys are entity paths without the leading `/`, i.e. as they are written in [`Series`].
/// Only temporal rows of recordings are counted: static data (such as the step-line style of
/// [`WriteOptions::stepped`]) and blueprints are not. Entities that were logged with zero rows
/// do not appear.
///
/// The file must be complete: it must end with Rerun's stream footer, and the chunk manifest in
/// that footer must list exactly the chunks that were decoded. Rerun's decoder alone stops
/// quietly at the end of a cut-off file, which would make a half-written file look like a
/// shorter recording.
///
/// # Errors
///
/// [`RecordingError::Io`] if the file cannot be read, [`RecordingError::Rerun`] if it is not a
/// decodable `.rrd` stream, and [`RecordingError::Incomplete`] if it is cut off or lacks a footer.
pub fn rrd_row_counts(path: &Path) -> Result<BTreeMap<String, usize>, RecordingError> {
    let mut file = File::open(path).map_err(|e| RecordingError::io(path, "opening", e))?;
    check_stream_footer(path, &mut file)?;
    let mut messages = DecoderApp::decode_eager(BufReader::new(file))
        .map_err(|e| RecordingError::rerun(path, "opening the rrd stream of", e))?;

    let mut counts = BTreeMap::new();
    let mut chunks_read = 0_usize;
    for message in messages.by_ref() {
        let message = message.map_err(|e| RecordingError::rerun(path, "decoding", e))?;
        let LogMsg::ArrowMsg(store_id, arrow_msg) = message else {
            continue;
        };
        if !store_id.is_recording() {
            continue;
        }
        chunks_read += 1;
        let chunk = Chunk::from_arrow_msg(&arrow_msg)
            .map_err(|e| RecordingError::rerun(path, "decoding a chunk of", e))?;
        if chunk.is_static() || chunk.num_rows() == 0 {
            continue;
        }
        *counts.entry(entity_key(chunk.entity_path())).or_insert(0) += chunk.num_rows();
    }

    // Each row of a manifest describes one chunk of its store.
    let manifests = messages
        .rrd_manifests()
        .map_err(|e| RecordingError::rerun(path, "reading the footer of", e))?;
    let chunks_listed: usize = manifests
        .iter()
        .filter(|manifest| manifest.store_id.is_recording())
        .map(|manifest| manifest.data.num_rows())
        .sum();
    if chunks_listed != chunks_read {
        return Err(RecordingError::Incomplete {
            path: path.to_path_buf(),
            detail: format!(
                "its footer lists {chunks_listed} recording chunks but {chunks_read} were read"
            ),
        });
    }
    Ok(counts)
}

/// Checks that `file` ends with an RRD stream footer (written last, after every chunk), then
/// rewinds it.
fn check_stream_footer(path: &Path, file: &mut File) -> Result<(), RecordingError> {
    use rerun::external::re_log_encoding::StreamFooter;
    use rerun::external::re_log_encoding::rrd::Decodable as _;
    use std::io::{Read as _, Seek as _, SeekFrom};

    let read_error = |e| RecordingError::io(path, "reading", e);
    let len = file.metadata().map_err(read_error)?.len();
    let footer_len = StreamFooter::ENCODED_SIZE_BYTES;
    let mut tail = vec![0_u8; footer_len];
    let found = if len >= footer_len as u64 {
        file.seek(SeekFrom::End(-(footer_len as i64)))
            .map_err(read_error)?;
        file.read_exact(&mut tail).map_err(read_error)?;
        StreamFooter::from_rrd_bytes(&tail).map_err(|e| e.to_string())
    } else {
        Err(format!("it is only {len} bytes long"))
    };
    if let Err(reason) = found {
        return Err(RecordingError::Incomplete {
            path: path.to_path_buf(),
            detail: format!("no RRD stream footer at its end ({reason})"),
        });
    }
    file.seek(SeekFrom::Start(0)).map_err(read_error)?;
    Ok(())
}

/// The form of an entity path used as a key: Rerun's display form without the leading `/`.
fn entity_key(path: &rerun::EntityPath) -> String {
    let shown = path.to_string();
    match shown.strip_prefix('/') {
        Some(rest) => rest.to_owned(),
        None => shown,
    }
}

/// Checks the recording and the options; returns the parsed entity path of each series.
fn validate(
    rec: &Recording,
    options: &WriteOptions,
) -> Result<Vec<rerun::EntityPath>, RecordingError> {
    if rec.application_id.is_empty() {
        return Err(RecordingError::EmptyId {
            field: "application_id",
        });
    }
    if rec.recording_id.is_empty() {
        return Err(RecordingError::EmptyId {
            field: "recording_id",
        });
    }
    if let Some((index, &value)) = rec.time_s.iter().enumerate().find(|(_, t)| !t.is_finite()) {
        return Err(RecordingError::NonFiniteTime { index, value });
    }

    let mut seen = BTreeSet::new();
    let mut parsed = Vec::with_capacity(rec.series.len());
    for series in &rec.series {
        let entity_path = parse_entity_path(&series.entity_path)?;
        if !seen.insert(entity_key(&entity_path)) {
            return Err(RecordingError::DuplicateEntityPath {
                entity_path: series.entity_path.clone(),
            });
        }
        if series.values.len() != rec.time_s.len() {
            return Err(RecordingError::LengthMismatch {
                entity_path: series.entity_path.clone(),
                values_len: series.values.len(),
                time_len: rec.time_s.len(),
            });
        }
        parsed.push(entity_path);
    }

    let known =
        |given: &str| parse_entity_path(given).is_ok_and(|p| seen.contains(&entity_key(&p)));
    for stepped in &options.stepped {
        if !known(stepped) {
            return Err(RecordingError::UnknownSteppedSeries {
                entity_path: stepped.clone(),
            });
        }
    }
    for view in &options.views {
        if let Some(missing) = view.series.iter().find(|s| !known(s)) {
            return Err(RecordingError::UnknownViewSeries {
                view: view.title.clone(),
                entity_path: missing.clone(),
            });
        }
    }
    Ok(parsed)
}

/// Parses an entity path strictly and insists that it needs no escaping, so that the keys of
/// [`rrd_row_counts`] are exactly the paths the caller wrote.
fn parse_entity_path(given: &str) -> Result<rerun::EntityPath, RecordingError> {
    let invalid = |reason: String| RecordingError::InvalidEntityPath {
        entity_path: given.to_owned(),
        reason,
    };
    let bare = given.strip_prefix('/').unwrap_or(given);
    if bare.is_empty() {
        return Err(invalid("it names the root entity".to_owned()));
    }
    let parsed = rerun::EntityPath::parse_strict(given).map_err(|e| invalid(e.to_string()))?;
    let key = entity_key(&parsed);
    if key != bare {
        return Err(invalid(format!(
            "rerun would store it as `{key}`; use only letters, digits, `_`, `-` and `.` between slashes"
        )));
    }
    Ok(parsed)
}

/// Logs the recording into an in-memory Rerun stream and returns the encoded `.rrd` bytes.
///
/// Encoding in memory (rather than through the SDK's file sink, whose background writer only
/// logs its I/O errors) means every failure surfaces here as an error.
fn encode(
    path: &Path,
    rec: &Recording,
    entity_paths: &[rerun::EntityPath],
    options: &WriteOptions,
) -> Result<Vec<u8>, RecordingError> {
    let application_id = rerun::ApplicationId::try_new(rec.application_id.as_str())
        .map_err(|e| RecordingError::rerun(path, "accepting the application id for", e))?;

    // A fixed recording id also stops the SDK from sending its properties chunk, which would
    // carry the wall-clock start time.
    let (stream, storage) = rerun::RecordingStreamBuilder::new(application_id)
        .recording_id(rec.recording_id.as_str())
        .enabled(true) // ignore the RERUN environment variable: the file must be written
        .memory()
        .map_err(|e| RecordingError::rerun(path, "starting a recording stream for", e))?;

    if !rec.time_s.is_empty() {
        let time = rerun::TimeColumn::new_duration_secs(TIMELINE, rec.time_s.iter().copied());
        for (series, entity_path) in rec.series.iter().zip(entity_paths) {
            let columns = rerun::Scalars::new(series.values.iter().copied())
                .columns_of_unit_batches()
                .map_err(|e| RecordingError::rerun(path, "serialising a series for", e))?;
            stream
                .send_columns(entity_path.clone(), [time.clone()], columns)
                .map_err(|e| RecordingError::rerun(path, "logging a series for", e))?;
        }
    }

    // The display name: without it the viewer lists the recording as `<unknown>`. Logged as a
    // static property, so no start time comes with it.
    stream
        .send_recording_name(rec.recording_id.as_str())
        .map_err(|e| RecordingError::rerun(path, "naming the recording of", e))?;

    for (key, style) in series_styles(options) {
        let entity_path = parse_entity_path(&key)?;
        stream
            .log_static(entity_path, &style)
            .map_err(|e| RecordingError::rerun(path, "logging the line style for", e))?;
    }
    if !options.views.is_empty() {
        send_layout(path, &stream, rec, &options.views)?;
    }

    stream
        .flush_blocking()
        .map_err(|e| RecordingError::rerun(path, "flushing the recording stream for", e))?;
    let bytes = storage
        .drain_as_bytes()
        .map_err(|e| RecordingError::rerun(path, "encoding", e))?;
    drop(storage);
    drop(stream);
    Ok(bytes)
}

/// Line colours of the series of a view, by their place in it (Tableau 10: distinct on the
/// viewer's dark background).
const PALETTE: [(u8, u8, u8); 10] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (127, 127, 127),
    (188, 189, 34),
    (23, 190, 207),
];

/// The static line style of each styled series, by entity key: step lines for
/// [`WriteOptions::stepped`]; colour and legend label from the first view listing it.
fn series_styles(options: &WriteOptions) -> BTreeMap<String, rerun::SeriesLines> {
    let key_of = |given: &str| given.strip_prefix('/').unwrap_or(given).to_owned();
    let mut styles: BTreeMap<String, rerun::SeriesLines> = BTreeMap::new();
    for stepped in &options.stepped {
        let style = styles.entry(key_of(stepped)).or_default();
        *style = std::mem::take(style)
            .with_interpolation_mode(rerun::components::InterpolationMode::StepAfter);
    }
    let mut coloured = BTreeSet::new();
    for view in &options.views {
        let keys: Vec<String> = view.series.iter().map(|s| key_of(s)).collect();
        let shared: BTreeSet<&str> = keys
            .first()
            .map(|first| {
                first
                    .split('/')
                    .filter(|part| keys.iter().all(|k| k.split('/').any(|p| p == *part)))
                    .collect()
            })
            .unwrap_or_default();
        for (i, key) in keys.iter().enumerate() {
            if !coloured.insert(key.clone()) {
                continue;
            }
            let own: Vec<&str> = key.split('/').filter(|p| !shared.contains(p)).collect();
            let label = if own.is_empty() {
                key.clone()
            } else {
                own.join("/")
            };
            let (r, g, b) = PALETTE[i % PALETTE.len()];
            // Overlaid lines are translucent, so one run does not hide another.
            let alpha = if keys.len() > 1 { 170 } else { 255 };
            let style = styles.entry(key.clone()).or_default();
            *style = std::mem::take(style)
                .with_colors([rerun::Color::from_unmultiplied_rgba(r, g, b, alpha)])
                .with_names([label]);
        }
    }
    styles
}

/// A fixed id for the `index`-th element of a recording's layout, so that rewriting a
/// recording writes the same layout: an FNV-1a hash of the recording id and the index.
fn layout_id(recording_id: &str, index: usize) -> rerun::external::uuid::Uuid {
    let hash = |seed: u64| {
        let bytes = recording_id.bytes().chain(index.to_le_bytes());
        bytes.fold(seed, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
        })
    };
    let (hi, lo) = (hash(0xcbf2_9ce4_8422_2325), hash(0x8422_2325_cbf2_9ce4));
    rerun::external::uuid::Uuid::from_u64_pair(hi, lo)
}

/// Writes the viewer layout of `views` into a blueprint store sent along with the recording,
/// and tells the viewer to use it for the application: one time-series view per [`View`],
/// stacked in a vertical container, every view's time axis linked to the others'; the time
/// panel on the `time` timeline and, like the selection panel, collapsed to leave the plots
/// the room.
///
/// The Rust SDK's own blueprint builder (`rerun::blueprint`) cannot set a view's time axis, so
/// the blueprint archetypes are logged directly, the way that builder logs them.
fn send_layout(
    path: &Path,
    stream: &rerun::RecordingStream,
    rec: &Recording,
    views: &[View],
) -> Result<(), RecordingError> {
    use rerun::external::re_log_types::BlueprintActivationCommand;
    use rerun::external::re_sdk_types::blueprint::archetypes as bp;
    use rerun::external::re_sdk_types::blueprint::components as bpc;

    let error =
        |e: rerun::RecordingStreamError| RecordingError::rerun(path, "writing the layout of", e);
    let application_id = rerun::ApplicationId::try_new(rec.application_id.as_str())
        .map_err(|e| RecordingError::rerun(path, "accepting the application id for", e))?;
    let (layout, storage) = rerun::RecordingStreamBuilder::new(application_id)
        .recording_id(format!("{}_layout", rec.recording_id))
        .blueprint()
        .enabled(true)
        .memory()
        .map_err(error)?;
    // The viewer reads blueprint data on this timeline.
    layout.set_time_sequence("blueprint", 0);

    let mut contents = Vec::with_capacity(views.len());
    for (i, view) in views.iter().enumerate() {
        let view_path = format!("view/{}", layout_id(&rec.recording_id, i + 1));
        let queries = view.series.iter().map(|s| {
            let key = s.strip_prefix('/').unwrap_or(s);
            bpc::QueryExpression(format!("+ /{key}").into())
        });
        layout
            .log(
                format!("{view_path}/ViewContents"),
                &bp::ViewContents::new(queries),
            )
            .map_err(error)?;
        let blueprint = bp::ViewBlueprint::new(bpc::ViewClass("TimeSeries".into()))
            .with_display_name(view.title.as_str())
            .with_space_origin("/");
        layout.log(view_path.as_str(), &blueprint).map_err(error)?;
        let axis = bp::TimeAxis::new().with_link(bpc::LinkAxis::LinkToGlobal);
        layout
            .log(format!("{view_path}/TimeAxis"), &axis)
            .map_err(error)?;
        contents.push(bpc::IncludedContent(format!("/{view_path}").into()));
    }
    let root = layout_id(&rec.recording_id, 0);
    let container =
        bp::ContainerBlueprint::new(bpc::ContainerKind::Vertical).with_contents(contents);
    layout
        .log(format!("container/{root}"), &container)
        .map_err(error)?;
    let viewport = bp::ViewportBlueprint::new()
        .with_root_container(bpc::RootContainer(root.into()))
        .with_auto_layout(false)
        .with_auto_views(false);
    layout.log("viewport", &viewport).map_err(error)?;
    let time_panel = bp::TimePanelBlueprint::new()
        .with_state(bpc::PanelState::Collapsed)
        .with_timeline(bpc::TimelineName(TIMELINE.into()));
    layout.log("time_panel", &time_panel).map_err(error)?;
    let selection_panel = bp::PanelBlueprint::new().with_state(bpc::PanelState::Collapsed);
    layout
        .log("selection_panel", &selection_panel)
        .map_err(error)?;

    let messages = storage.take();
    let Some(info) = layout.store_info() else {
        return Err(RecordingError::rerun(
            path,
            "writing the layout of",
            "the blueprint stream has no store id",
        ));
    };
    stream.send_blueprint(
        messages,
        BlueprintActivationCommand {
            blueprint_id: info.store_id.clone(),
            make_active: true,
            make_default: true,
        },
    );
    Ok(())
}

/// Reads back the layout and display name written with an `.rrd` file by
/// [`write_rrd_with`]: the recording's name, and the views of the root container in order,
/// each with its title and the entity paths its contents include. Used by the tests.
///
/// # Errors
///
/// [`RecordingError::Io`] if the file cannot be read and [`RecordingError::Rerun`] if it is
/// not a decodable `.rrd` stream or its layout cannot be read.
pub fn rrd_layout(path: &Path) -> Result<Layout, RecordingError> {
    use rerun::external::re_sdk_types::archetypes::RecordingInfo;
    use rerun::external::re_sdk_types::blueprint::archetypes as bp;
    use rerun::external::re_sdk_types::blueprint::components as bpc;
    use rerun::external::re_sdk_types::components::Name;

    let file = File::open(path).map_err(|e| RecordingError::io(path, "opening", e))?;
    let messages = DecoderApp::decode_eager(BufReader::new(file))
        .map_err(|e| RecordingError::rerun(path, "opening the rrd stream of", e))?;

    let mut layout = Layout::default();
    let mut titles: BTreeMap<String, String> = BTreeMap::new();
    let mut queries: BTreeMap<String, Vec<String>> = BTreeMap::new();
    let mut containers: BTreeMap<String, Vec<String>> = BTreeMap::new();
    let mut linked = BTreeSet::new();
    let mut root = None;
    for message in messages {
        let message = message.map_err(|e| RecordingError::rerun(path, "decoding", e))?;
        let LogMsg::ArrowMsg(store_id, arrow_msg) = message else {
            continue;
        };
        let chunk = Chunk::from_arrow_msg(&arrow_msg)
            .map_err(|e| RecordingError::rerun(path, "decoding a chunk of", e))?;
        let entity = entity_key(chunk.entity_path());
        let strings = |descriptor: rerun::ComponentDescriptor| -> Vec<String> {
            chunk
                .iter_component::<Name>(descriptor.component)
                .flat_map(|row| {
                    row.iter()
                        .map(|n| n.as_str().to_owned())
                        .collect::<Vec<_>>()
                })
                .collect()
        };
        if store_id.is_recording() {
            if entity == "__properties"
                && let Some(name) = strings(RecordingInfo::descriptor_name()).pop()
            {
                layout.recording_name = Some(name);
            }
            continue;
        }
        if let Some(view) = entity.strip_suffix("/ViewContents") {
            let found = chunk
                .iter_component::<bpc::QueryExpression>(
                    bp::ViewContents::descriptor_query().component,
                )
                .flat_map(|row| {
                    row.iter()
                        .map(|q| q.0.as_str().to_owned())
                        .collect::<Vec<_>>()
                });
            queries.entry(view.to_owned()).or_default().extend(found);
        } else if let Some(view) = entity.strip_suffix("/TimeAxis") {
            let link = chunk
                .iter_component::<bpc::LinkAxis>(bp::TimeAxis::descriptor_link().component)
                .flat_map(|row| row.to_vec())
                .last();
            if link == Some(bpc::LinkAxis::LinkToGlobal) {
                linked.insert(view.to_owned());
            }
        } else if entity.starts_with("view/") {
            if let Some(title) = strings(bp::ViewBlueprint::descriptor_display_name()).pop() {
                titles.insert(entity, title);
            }
        } else if entity.starts_with("container/") {
            let children = chunk
                .iter_component::<bpc::IncludedContent>(
                    bp::ContainerBlueprint::descriptor_contents().component,
                )
                .flat_map(|row| {
                    row.iter()
                        .map(|c| c.0.as_str().trim_start_matches('/').to_owned())
                        .collect::<Vec<_>>()
                });
            containers.entry(entity).or_default().extend(children);
        } else if entity == "viewport" {
            let found = chunk
                .iter_component::<bpc::RootContainer>(
                    bp::ViewportBlueprint::descriptor_root_container().component,
                )
                .flat_map(|row| row.to_vec())
                .last();
            if let Some(id) = found {
                root = Some(format!(
                    "container/{}",
                    rerun::external::uuid::Uuid::from(id.0)
                ));
            }
        }
    }

    let children = root.and_then(|r| containers.remove(&r)).unwrap_or_default();
    for child in &children {
        let series = queries
            .get(child)
            .into_iter()
            .flatten()
            .filter_map(|q| q.strip_prefix("+ ").or(Some(q.as_str())))
            .map(|q| q.strip_prefix('/').unwrap_or(q).to_owned())
            .collect();
        let title = titles.get(child).cloned().unwrap_or_default();
        layout.views.push(View { title, series });
    }
    layout.linked_time_axes = !children.is_empty() && children.iter().all(|c| linked.contains(c));
    Ok(layout)
}

/// Writes `path` through `write` atomically ([`crate::fsutil::replace_with`]): `path` only
/// ever holds its old content or the complete new one.
fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut File) -> std::io::Result<()>,
) -> Result<(), RecordingError> {
    let Some(file_name) = path.file_name() else {
        return Err(RecordingError::io(
            path,
            "writing",
            std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "the path does not name a file",
            ),
        ));
    };
    crate::fsutil::replace_with(
        path,
        &file_name.to_string_lossy(),
        &std::process::id().to_string(),
        write,
    )
    .map_err(|e| RecordingError::io(path, "writing", e))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_recording(n: usize, names: &[&str]) -> Recording {
        let dt = 1e-3;
        Recording {
            application_id: "susplab_test".to_owned(),
            recording_id: "recording-test".to_owned(),
            time_s: (0..n).map(|i| i as f64 * dt).collect(),
            series: names
                .iter()
                .enumerate()
                .map(|(k, name)| {
                    let values = (0..n).map(|i| ((i * (k + 1)) as f64 * dt).sin()).collect();
                    Series::new(*name, values)
                })
                .collect(),
        }
    }

    fn dir_entries(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn written_file_decodes_to_the_rows_logged() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.rrd");
        let names = [
            "passive/sprung_accel",
            "passive/suspension_travel",
            "passive/tyre_load",
        ];
        write_rrd(&path, &sample_recording(1_000, &names)).unwrap();

        let counts = rrd_row_counts(&path).unwrap();
        let expected: BTreeMap<String, usize> =
            names.iter().map(|name| (name.to_string(), 1_000)).collect();
        assert_eq!(counts, expected);
    }

    #[test]
    fn rows_are_on_a_duration_timeline_named_time() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.rrd");
        let rec = sample_recording(10, &["a/x"]);
        write_rrd(&path, &rec).unwrap();

        let file = BufReader::new(File::open(&path).unwrap());
        let mut chunks = 0;
        for message in DecoderApp::decode_eager(file).unwrap() {
            let LogMsg::ArrowMsg(store_id, arrow_msg) = message.unwrap() else {
                continue;
            };
            assert_eq!(store_id.recording_id().as_str(), "recording-test");
            assert_eq!(store_id.application_id().as_str(), "susplab_test");
            let chunk = Chunk::from_arrow_msg(&arrow_msg).unwrap();
            if chunk.is_static() {
                // The recording's name, a static property.
                assert_eq!(entity_key(chunk.entity_path()), "__properties");
                continue;
            }
            let names: Vec<String> = chunk
                .timelines()
                .keys()
                .map(|name| name.as_str().to_owned())
                .collect();
            assert_eq!(names, [TIMELINE]);
            let column = &chunk.timelines()[&rerun::TimelineName::from_static_str(TIMELINE)];
            assert_eq!(column.timeline().typ(), rerun::time::TimeType::DurationNs);
            let nanos: Vec<i64> = column.times_raw().to_vec();
            assert_eq!(nanos, (0..10).map(|i| i * 1_000_000).collect::<Vec<i64>>());
            chunks += 1;
        }
        assert_eq!(chunks, 1);
    }

    #[test]
    fn length_mismatch_names_the_entity_path() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.rrd");
        let mut rec = sample_recording(100, &["passive/sprung_accel", "active/sprung_accel"]);
        rec.series[1].values.pop();

        let err = write_rrd(&path, &rec).unwrap_err();
        match &err {
            RecordingError::LengthMismatch {
                entity_path,
                values_len,
                time_len,
            } => {
                assert_eq!(entity_path, "active/sprung_accel");
                assert_eq!((*values_len, *time_len), (99, 100));
            }
            other => panic!("expected a length mismatch, got {other:?}"),
        }
        let message = err.to_string();
        assert!(message.contains("active/sprung_accel"), "{message}");
        assert!(
            message.contains("99") && message.contains("100"),
            "{message}"
        );
        assert!(dir_entries(dir.path()).is_empty(), "nothing may be written");
    }

    #[test]
    fn invalid_inputs_are_rejected_before_writing() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.rrd");

        let mut rec = sample_recording(5, &["a/x", "a/x"]);
        assert!(matches!(
            write_rrd(&path, &rec),
            Err(RecordingError::DuplicateEntityPath { entity_path }) if entity_path == "a/x"
        ));

        rec.series[1].entity_path = "a/needs escaping".to_owned();
        assert!(matches!(
            write_rrd(&path, &rec),
            Err(RecordingError::InvalidEntityPath { entity_path, .. })
                if entity_path == "a/needs escaping"
        ));

        rec.series.pop();
        rec.time_s[3] = f64::NAN;
        assert!(matches!(
            write_rrd(&path, &rec),
            Err(RecordingError::NonFiniteTime { index: 3, .. })
        ));

        let rec = sample_recording(5, &["a/x"]);
        let options = WriteOptions {
            stepped: vec!["a/missing".to_owned()],
            ..WriteOptions::default()
        };
        assert!(matches!(
            write_rrd_with(&path, &rec, &options),
            Err(RecordingError::UnknownSteppedSeries { entity_path }) if entity_path == "a/missing"
        ));

        let mut rec = sample_recording(5, &["a/x"]);
        rec.recording_id.clear();
        assert!(matches!(
            write_rrd(&path, &rec),
            Err(RecordingError::EmptyId {
                field: "recording_id"
            })
        ));
        assert!(dir_entries(dir.path()).is_empty());
    }

    #[test]
    fn target_appears_only_when_the_write_completes() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.rrd");

        write_atomically(&path, |file| {
            file.write_all(b"first half")?;
            assert!(!path.exists(), "target visible before the write completed");
            let entries = dir_entries(dir.path());
            assert_eq!(entries.len(), 1, "{entries:?}");
            assert!(entries[0].starts_with(".run.rrd.") && entries[0].ends_with(".tmp"));
            file.write_all(b", second half")
        })
        .unwrap();

        assert_eq!(std::fs::read(&path).unwrap(), b"first half, second half");
        assert_eq!(dir_entries(dir.path()), ["run.rrd"]);
    }

    #[test]
    fn failed_write_keeps_the_old_file_and_leaves_no_temp_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.rrd");
        std::fs::write(&path, b"good old recording").unwrap();

        let err = write_atomically(&path, |file| {
            file.write_all(b"partial")?;
            assert_eq!(std::fs::read(&path).unwrap(), b"good old recording");
            Err(std::io::Error::other("simulated crash"))
        })
        .unwrap_err();

        assert!(matches!(err, RecordingError::Io { .. }), "{err:?}");
        assert_eq!(std::fs::read(&path).unwrap(), b"good old recording");
        assert_eq!(dir_entries(dir.path()), ["run.rrd"]);
    }

    #[test]
    fn rewrite_replaces_the_file_and_leaves_no_temp_files() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.rrd");
        write_rrd(&path, &sample_recording(50, &["a/x", "a/y"])).unwrap();
        write_rrd(&path, &sample_recording(70, &["a/x"])).unwrap();

        assert_eq!(dir_entries(dir.path()), ["run.rrd"]);
        let counts = rrd_row_counts(&path).unwrap();
        assert_eq!(counts, BTreeMap::from([("a/x".to_owned(), 70)]));
    }

    #[test]
    fn controller_state_can_be_logged_as_a_stepped_series() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.rrd");
        let mut rec = sample_recording(8, &["active/sprung_accel"]);
        rec.series.push(Series::from_states(
            "active/controller_state",
            [1, 1, 2, 3, 4, 4, 3, 1],
        ));
        assert_eq!(rec.series[1].values[4], 4.0);
        let options = WriteOptions {
            stepped: vec!["active/controller_state".to_owned()],
            ..WriteOptions::default()
        };
        write_rrd_with(&path, &rec, &options).unwrap();

        // The static style row is not counted: only the time stamps are.
        let counts = rrd_row_counts(&path).unwrap();
        assert_eq!(counts["active/controller_state"], 8);
        assert_eq!(counts["active/sprung_accel"], 8);

        // The style is stored as static data on the controller-state entity only.
        let wanted = rerun::SeriesLines::descriptor_interpolation_mode();
        let mut styled = Vec::new();
        let file = BufReader::new(File::open(&path).unwrap());
        for message in DecoderApp::decode_eager(file).unwrap() {
            let LogMsg::ArrowMsg(_, arrow_msg) = message.unwrap() else {
                continue;
            };
            let chunk = Chunk::from_arrow_msg(&arrow_msg).unwrap();
            if chunk.component_descriptors().any(|d| *d == wanted) {
                assert!(chunk.is_static());
                styled.push(entity_key(chunk.entity_path()));
            }
        }
        assert_eq!(styled, ["active/controller_state"]);
    }

    #[test]
    fn layout_and_name_decode_back() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.rrd");
        let mut rec = sample_recording(
            20,
            &[
                "passive/sprung_accel",
                "semi_active/sprung_accel",
                "semi_active/controller_state",
                "road/elevation",
            ],
        );
        rec.recording_id = "504.5kg_course1_s0".to_owned();
        let views = vec![
            View::new(
                "sprung_accel",
                ["passive/sprung_accel", "semi_active/sprung_accel"],
            ),
            View::new("controller_state", ["semi_active/controller_state"]),
            View::new("road", ["/road/elevation"]),
        ];
        let options = WriteOptions {
            stepped: vec!["semi_active/controller_state".to_owned()],
            views: views.clone(),
        };
        write_rrd_with(&path, &rec, &options).unwrap();

        let layout = rrd_layout(&path).unwrap();
        assert_eq!(layout.recording_name.as_deref(), Some("504.5kg_course1_s0"));
        let mut expected = views;
        expected[2].series = vec!["road/elevation".to_owned()];
        assert_eq!(layout.views, expected);
        assert!(layout.linked_time_axes);
        // The layout is not data: the row counts are those of the series alone.
        let counts = rrd_row_counts(&path).unwrap();
        assert_eq!(counts.len(), 4);
        assert!(counts.values().all(|&n| n == 20), "{counts:?}");

        // Distinct colours within a view, labels without the shared signal name.
        let styles = series_styles(&options);
        let names = |key: &str| {
            styles[key]
                .names
                .as_ref()
                .map(|batch| format!("{:?}", batch.array))
                .unwrap_or_default()
        };
        assert!(names("passive/sprung_accel").contains("\"passive\""));
        assert!(names("semi_active/sprung_accel").contains("\"semi_active\""));
        assert!(names("road/elevation").contains("\"road/elevation\""));
        assert_ne!(
            styles["passive/sprung_accel"].colors,
            styles["semi_active/sprung_accel"].colors
        );
        assert!(
            styles["semi_active/controller_state"]
                .interpolation_mode
                .is_some()
        );

        // Without views no layout is written; the name still is.
        write_rrd(&path, &rec).unwrap();
        let layout = rrd_layout(&path).unwrap();
        assert!(layout.views.is_empty() && !layout.linked_time_axes);
        assert_eq!(layout.recording_name.as_deref(), Some("504.5kg_course1_s0"));
    }

    #[test]
    fn views_must_name_series_of_the_recording() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.rrd");
        let rec = sample_recording(5, &["a/x"]);
        let options = WriteOptions {
            views: vec![View::new("x and y", ["a/x", "a/y"])],
            ..WriteOptions::default()
        };
        let err = write_rrd_with(&path, &rec, &options).unwrap_err();
        assert!(
            matches!(&err, RecordingError::UnknownViewSeries { view, entity_path }
                if view == "x and y" && entity_path == "a/y"),
            "{err:?}"
        );
        assert!(dir_entries(dir.path()).is_empty());
    }

    #[test]
    fn empty_recordings_are_complete_files() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("empty.rrd");
        write_rrd(&path, &sample_recording(0, &["a/x"])).unwrap();
        assert!(rrd_row_counts(&path).unwrap().is_empty());
        write_rrd(&path, &sample_recording(10, &[])).unwrap();
        assert!(rrd_row_counts(&path).unwrap().is_empty());
    }

    #[test]
    fn large_recording_round_trips() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("big.rrd");
        let names: Vec<String> = (0..12).map(|k| format!("big/series_{k}")).collect();
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        write_rrd(&path, &sample_recording(200_000, &names)).unwrap();

        let counts = rrd_row_counts(&path).unwrap();
        assert_eq!(counts.len(), 12);
        assert!(counts.values().all(|&n| n == 200_000), "{counts:?}");
    }

    #[test]
    fn missing_truncated_or_corrupt_files_are_reported_with_their_path() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("missing.rrd");
        let err = rrd_row_counts(&missing).unwrap_err();
        assert!(
            matches!(&err, RecordingError::Io { path, .. } if *path == missing),
            "{err:?}"
        );

        // The decoder alone would return the chunks before the cut without complaint.
        let good = dir.path().join("good.rrd");
        write_rrd(&good, &sample_recording(1_000, &["a/x", "a/y", "a/z"])).unwrap();
        let bytes = std::fs::read(&good).unwrap();
        for cut in [bytes.len() - 1, bytes.len() - 40, bytes.len() / 2, 10] {
            let truncated = dir.path().join(format!("cut-{cut}.rrd"));
            std::fs::write(&truncated, &bytes[..cut]).unwrap();
            let err = rrd_row_counts(&truncated).unwrap_err();
            assert!(
                matches!(&err, RecordingError::Incomplete { path, .. } if *path == truncated),
                "cut at {cut}: {err:?}"
            );
        }

        let corrupt = dir.path().join("corrupt.rrd");
        let mut damaged = bytes.clone();
        damaged[..4].copy_from_slice(b"XXXX"); // the stream header's magic bytes
        std::fs::write(&corrupt, &damaged).unwrap();
        let err = rrd_row_counts(&corrupt).unwrap_err();
        assert!(
            matches!(&err, RecordingError::Rerun { path, .. } if *path == corrupt),
            "{err:?}"
        );
        assert!(err.to_string().contains("corrupt.rrd"));
    }
}
