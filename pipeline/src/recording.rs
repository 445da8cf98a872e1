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
//! then pick the `time` timeline; it shows seconds since the start of the simulation.
//!
//! # Reproducibility
//!
//! The application id and recording id come from the [`Recording`], so reruns of the same inputs
//! land in the same recording in the viewer, and no wall-clock start time is written. The bytes
//! are not identical between runs, though: Rerun stamps every chunk and row with a fresh,
//! time-based id.

use std::collections::{BTreeMap, BTreeSet};
use std::fs::{File, OpenOptions};
use std::io::{BufReader, Write as _};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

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

    for stepped in &options.stepped {
        let known = parse_entity_path(stepped).is_ok_and(|p| seen.contains(&entity_key(&p)));
        if !known {
            return Err(RecordingError::UnknownSteppedSeries {
                entity_path: stepped.clone(),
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

    let step = rerun::SeriesLines::new()
        .with_interpolation_mode(rerun::components::InterpolationMode::StepAfter);
    for stepped in &options.stepped {
        let entity_path = parse_entity_path(stepped)?;
        stream
            .log_static(entity_path, &step)
            .map_err(|e| RecordingError::rerun(path, "logging the step style for", e))?;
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

/// Distinguishes temporary files of concurrent writes from the same process.
static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Removes the temporary file unless the write got as far as renaming it.
struct TempFile {
    path: Option<PathBuf>,
}

impl Drop for TempFile {
    fn drop(&mut self) {
        if let Some(path) = self.path.take() {
            let _ = std::fs::remove_file(path);
        }
    }
}

/// Creates a hidden temporary file next to `path`, lets `write` fill it, syncs it to disk and
/// renames it over `path`. `path` only ever holds its old content or the complete new one.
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
    let dir = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    };

    let mut temp_name = std::ffi::OsString::from(".");
    temp_name.push(file_name);
    temp_name.push(format!(
        ".{}-{}.tmp",
        std::process::id(),
        TEMP_COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    let temp_path = dir.join(temp_name);

    let mut file = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&temp_path)
        .map_err(|e| RecordingError::io(&temp_path, "creating the temporary file", e))?;
    let mut guard = TempFile {
        path: Some(temp_path.clone()),
    };

    write(&mut file)
        .map_err(|e| RecordingError::io(&temp_path, "writing the temporary file", e))?;
    file.sync_all()
        .map_err(|e| RecordingError::io(&temp_path, "syncing the temporary file", e))?;
    drop(file);

    std::fs::rename(&temp_path, path)
        .map_err(|e| RecordingError::io(path, "renaming the temporary file onto", e))?;
    guard.path = None;

    // Make the rename itself durable. Best effort: some file systems refuse to sync directories,
    // and the data is already complete under its final name.
    #[cfg(unix)]
    if let Ok(dir) = File::open(dir) {
        let _ = dir.sync_all();
    }
    Ok(())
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
