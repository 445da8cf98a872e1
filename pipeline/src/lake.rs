//! The content-addressed Parquet lake: where every stage's output [`Table`]
//! is stored, under a key the caller derives from the stage's inputs.
//!
//! # Layout
//!
//! ```text
//! <root>/lake/<stage>/<key>.parquet                      a stage output
//! <root>/lake/<stage>/.<key>.<pid>.<counter>.tmp         a write in progress (or a leftover)
//! ```
//!
//! `<stage>` is the stage name (ASCII letters, digits, `_` and `-`) and
//! `<key>` the 64-hex-digit blake3 hash the caller computed for this output
//! (this module never computes keys; it only checks their form). Because the
//! key is a hash of everything that determines the output, a file that exists
//! and is valid never needs recomputing, and two writers of the same key write
//! the same bytes.
//!
//! # Atomicity
//!
//! [`Lake::write`] encodes the whole file in memory, writes it to a fresh temp
//! file in the destination directory (created with `O_EXCL`, named after the
//! key, the process id and a per-process counter), `fsync`s it, renames it
//! over the final name and `fsync`s the directory. Readers therefore see
//! either no file or a complete one, never a partial one, and concurrent
//! writers of the same key (threads or processes) cannot clobber each other:
//! each rename atomically installs a complete file with identical content.
//! A crash can leave a temp file behind; [`Lake::list`] never reports temp
//! files as outputs, and [`Lake::temp_files`] lists them (with the writer's
//! pid) so a garbage collector can remove those whose writer is gone.
//!
//! # Provenance
//!
//! Each file carries its [`Provenance`] in the Parquet footer's key-value
//! metadata, next to the `ARROW:schema` entry the arrow writer adds (so
//! pyarrow, pandas and polars see the exact arrow types):
//!
//! | key                    | value                                                  |
//! |------------------------|--------------------------------------------------------|
//! | `susplab.format`       | `1`, the layout version of this metadata               |
//! | `susplab.experiment`   | experiment name                                        |
//! | `susplab.stage`        | stage name (equals the directory name)                 |
//! | `susplab.key`          | the content key (equals the file name)                 |
//! | `susplab.params`       | the stage parameters, JSON, stored verbatim            |
//! | `susplab.inputs`       | JSON array of the input keys                           |
//! | `susplab.version`      | susplab version that wrote the file                    |
//! | `susplab.git_commit`   | git commit of the writer (absent when unknown)         |
//! | `susplab.content_hash` | [`Table::fingerprint`] of the stored table             |
//!
//! The content hash lets [`Lake::read`] detect damage that Parquet itself
//! cannot (Snappy has no checksum, so a flipped bit inside a value would
//! otherwise go unnoticed).
//!
//! # Determinism
//!
//! The same table and provenance always give byte-identical files: the writer
//! properties are fixed (Snappy compression, at most [`ROW_GROUP_ROWS`] rows
//! per row group, page-level statistics, dictionary encoding, Parquet format
//! 1.0), `created_by` is `susplab <version>` rather than the Parquet library's
//! own string, and nothing time-dependent is written.
//!
//! # Validation
//!
//! [`Lake::read`] decodes every row group and checks the row count, the
//! content hash and that the metadata's stage and key match the path.
//! [`Lake::is_valid`] is the planner's cheap check: footer, provenance and
//! schema only. Any truncated, garbled or mismatched file is reported as
//! [`LakeError::Corrupt`], whose message names the file and says it can be
//! deleted to be recomputed; the Parquet reader is additionally run under
//! `catch_unwind`, so even a reader bug on hostile bytes becomes an error
//! rather than a crash.

use std::fs::{self, File};
use std::io::{self, Write};
use std::panic::{self, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use parquet::arrow::ArrowWriter;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::basic::Compression;
use parquet::errors::ParquetError;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::{EnabledStatistics, WriterProperties, WriterVersion};

use crate::table::{ColumnType, Table, TableError};

/// Maximum rows per Parquet row group (a fixed writer property).
pub const ROW_GROUP_ROWS: usize = 64 * 1024;
/// Rows per record batch when decoding.
const READ_BATCH_ROWS: usize = 8192;

/// Version of the `susplab.*` metadata layout.
pub const FORMAT_VERSION: &str = "1";
pub const META_FORMAT: &str = "susplab.format";
pub const META_EXPERIMENT: &str = "susplab.experiment";
pub const META_STAGE: &str = "susplab.stage";
pub const META_KEY: &str = "susplab.key";
pub const META_PARAMS: &str = "susplab.params";
pub const META_INPUTS: &str = "susplab.inputs";
pub const META_VERSION: &str = "susplab.version";
pub const META_GIT_COMMIT: &str = "susplab.git_commit";
pub const META_CONTENT_HASH: &str = "susplab.content_hash";

/// Where a stored table came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Provenance {
    /// Name of the experiment that produced it.
    pub experiment: String,
    /// Stage name; also the lake subdirectory.
    pub stage: String,
    /// 64-hex-digit content key; also the file name.
    pub key: String,
    /// The stage parameters as JSON (stored verbatim; must parse).
    pub params_json: String,
    /// Keys of the lake files this output was computed from.
    pub input_keys: Vec<String>,
    /// susplab version of the writer.
    pub susplab_version: String,
    /// Git commit of the writer, when known.
    pub git_commit: Option<String>,
}

/// What [`Lake::read_path`] learned about a file besides its content.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FileInfo {
    /// Number of rows.
    pub rows: usize,
    /// Number of Parquet row groups.
    pub row_groups: usize,
    /// `(name, type)` of every column, in order.
    pub columns: Vec<(String, ColumnType)>,
    /// File size in bytes.
    pub size_bytes: u64,
    /// The footer's `created_by`.
    pub created_by: Option<String>,
}

impl FileInfo {
    /// The schema as `name: type, name: type` (types as in
    /// [`ColumnType::name`]).
    pub fn schema_description(&self) -> String {
        self.columns
            .iter()
            .map(|(n, t)| format!("{n}: {t}"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// One stored output, as found by [`Lake::list`].
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub struct LakeEntry {
    pub stage: String,
    pub key: String,
    pub path: PathBuf,
    pub size_bytes: u64,
}

/// A leftover (or in-progress) temp file, as found by [`Lake::temp_files`].
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub struct TempFile {
    pub path: PathBuf,
    pub stage: String,
    /// The key being written, when the name has the expected form.
    pub key: Option<String>,
    /// The writer's process id, when the name has the expected form. A
    /// garbage collector should leave files of live processes alone.
    pub pid: Option<u32>,
}

/// Errors from the lake. Every message names the file concerned.
#[derive(Debug, thiserror::Error)]
pub enum LakeError {
    #[error("lake I/O error on {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: io::Error,
    },
    #[error("could not encode the Parquet file {path}: {source}")]
    Parquet {
        path: PathBuf,
        #[source]
        source: ParquetError,
    },
    #[error(
        "corrupt lake file {path}: {reason}. Delete it or rerun: \
         it will be recomputed"
    )]
    Corrupt { path: PathBuf, reason: String },
    #[error("lake file {path} does not exist")]
    Missing { path: PathBuf },
    #[error("invalid {what} `{value}` for the lake: {reason}")]
    InvalidName {
        what: &'static str,
        value: String,
        reason: &'static str,
    },
    #[error("cannot store {stage}/{key}: {reason}")]
    InvalidProvenance {
        stage: String,
        key: String,
        reason: String,
    },
    #[error("cannot store the table as {path}: {source}")]
    Table {
        path: PathBuf,
        #[source]
        source: TableError,
    },
}

fn io_err(path: &Path) -> impl FnOnce(io::Error) -> LakeError + '_ {
    move |source| LakeError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn corrupt(path: &Path, reason: impl Into<String>) -> LakeError {
    LakeError::Corrupt {
        path: path.to_path_buf(),
        reason: reason.into(),
    }
}

/// Checks a stage name: 1–128 ASCII letters, digits, `_` or `-`.
pub fn validate_stage(stage: &str) -> Result<(), LakeError> {
    let bad = |reason| LakeError::InvalidName {
        what: "stage name",
        value: stage.to_string(),
        reason,
    };
    if stage.is_empty() || stage.len() > 128 {
        return Err(bad("it must have 1 to 128 characters"));
    }
    if !stage
        .bytes()
        .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-')
    {
        return Err(bad("only ASCII letters, digits, `_` and `-` are allowed"));
    }
    Ok(())
}

/// Checks a content key: exactly 64 lowercase hex digits.
pub fn validate_key(key: &str) -> Result<(), LakeError> {
    if is_key(key) {
        Ok(())
    } else {
        Err(LakeError::InvalidName {
            what: "key",
            value: key.to_string(),
            reason: "a key is exactly 64 lowercase hex digits (a blake3 hash)",
        })
    }
}

fn is_key(s: &str) -> bool {
    s.len() == 64
        && s.bytes()
            .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
}

/// The content-addressed Parquet lake under one root directory.
#[derive(Debug, Clone)]
pub struct Lake {
    root: PathBuf,
}

impl Lake {
    /// A lake under `root` (files go to `<root>/lake/...`). Nothing is
    /// created until the first write.
    pub fn new(root: impl Into<PathBuf>) -> Self {
        Lake { root: root.into() }
    }

    /// The root given to [`Lake::new`].
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// `<root>/lake`.
    pub fn lake_dir(&self) -> PathBuf {
        self.root.join("lake")
    }

    /// `<root>/lake/<stage>/<key>.parquet` (names are not checked here).
    pub fn path_of(&self, stage: &str, key: &str) -> PathBuf {
        self.lake_dir().join(stage).join(format!("{key}.parquet"))
    }

    /// Encodes `table` with `prov` into the bytes of a lake file. Pure and
    /// deterministic; [`Lake::write`] stores exactly these bytes.
    pub fn encode(table: &Table, prov: &Provenance) -> Result<Vec<u8>, LakeError> {
        let label = PathBuf::from(format!("{}/{}.parquet", prov.stage, prov.key));
        encode_as(table, prov, &label)
    }

    /// Stores `table` as `<root>/lake/<prov.stage>/<prov.key>.parquet`,
    /// atomically (see the module docs), and returns the final path. An
    /// existing file of the same key is replaced.
    pub fn write(&self, table: &Table, prov: &Provenance) -> Result<PathBuf, LakeError> {
        validate_stage(&prov.stage)?;
        validate_key(&prov.key)?;
        let final_path = self.path_of(&prov.stage, &prov.key);
        let bytes = encode_as(table, prov, &final_path)?;
        let dir = self.lake_dir().join(&prov.stage);
        self.ensure_dir(&dir)?;

        // `.<key>.<pid>.<counter>.tmp` while it is written (module doc).
        crate::fsutil::replace_with(
            &final_path,
            &prov.key,
            &std::process::id().to_string(),
            |f| f.write_all(&bytes),
        )
        .map_err(io_err(&final_path))?;
        Ok(final_path)
    }

    /// Creates `<root>/lake/<stage>` if needed, making the new directory
    /// entries durable.
    fn ensure_dir(&self, dir: &Path) -> Result<(), LakeError> {
        if dir.is_dir() {
            return Ok(());
        }
        fs::create_dir_all(dir).map_err(io_err(dir))?;
        let lake = self.lake_dir();
        sync_dir(&lake)?;
        if let Some(parent) = lake.parent()
            && !parent.as_os_str().is_empty()
        {
            sync_dir(parent)?;
        }
        Ok(())
    }

    /// Reads `<stage>/<key>` and validates it fully: the file must decode
    /// completely, its content hash must match, and its provenance must name
    /// this stage and key. A missing file is [`LakeError::Missing`]; a bad
    /// one is [`LakeError::Corrupt`].
    pub fn read(&self, stage: &str, key: &str) -> Result<(Table, Provenance), LakeError> {
        validate_stage(stage)?;
        validate_key(key)?;
        let path = self.path_of(stage, key);
        let (table, prov, _info) = Lake::read_path(&path)?;
        check_identity(&path, &prov, stage, key)?;
        Ok((table, prov))
    }

    /// The planner's cheap check of `<stage>/<key>`: `Ok(false)` when there
    /// is no such file, `Ok(true)` when its footer parses, its provenance is
    /// complete and names this stage and key, and its schema has only
    /// supported types; otherwise `Err(Corrupt)`. Data pages are not decoded.
    pub fn is_valid(&self, stage: &str, key: &str) -> Result<bool, LakeError> {
        validate_stage(stage)?;
        validate_key(key)?;
        let path = self.path_of(stage, key);
        match fs::symlink_metadata(&path) {
            Ok(_) => {}
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(false),
            Err(e) => return Err(io_err(&path)(e)),
        }
        let file = open(&path)?;
        let (_, prov, _) = guarded(&path, || decode(&path, file, false))?;
        check_identity(&path, &prov, stage, key)?;
        Ok(true)
    }

    /// Reads and fully validates any lake-format file (decodes all row
    /// groups, checks the row count and content hash). Unlike
    /// [`Lake::read`] it does not compare the provenance with the file name,
    /// so it also works on copies under other names.
    pub fn read_path(path: &Path) -> Result<(Table, Provenance, FileInfo), LakeError> {
        let file = open(path)?;
        let (table, prov, info) = guarded(path, || decode(path, file, true))?;
        // `decode` with full = true always returns a table.
        let table = table.ok_or_else(|| corrupt(path, "internal: table not decoded"))?;
        Ok((table, prov, info))
    }

    /// Every stored output as `(stage, key, path, size)`, sorted by stage and
    /// key. Temp files and files whose names are not `<64-hex>.parquet` are
    /// skipped (see [`Lake::temp_files`]). An absent lake gives an empty list.
    pub fn list(&self) -> Result<Vec<LakeEntry>, LakeError> {
        let mut out = Vec::new();
        for (stage, dir) in self.stage_dirs()? {
            for entry in read_dir(&dir)? {
                let entry = entry.map_err(io_err(&dir))?;
                let name = entry.file_name();
                let Some(name) = name.to_str() else { continue };
                let Some(key) = name.strip_suffix(".parquet") else {
                    continue;
                };
                if !is_key(key) {
                    continue;
                }
                let path = entry.path();
                let meta = entry.metadata().map_err(io_err(&path))?;
                if !meta.is_file() {
                    continue;
                }
                out.push(LakeEntry {
                    stage: stage.clone(),
                    key: key.to_string(),
                    path,
                    size_bytes: meta.len(),
                });
            }
        }
        out.sort();
        Ok(out)
    }

    /// Temp files left in the lake (by crashed writers, or by writers still
    /// running), sorted by path.
    pub fn temp_files(&self) -> Result<Vec<TempFile>, LakeError> {
        let mut out = Vec::new();
        for (stage, dir) in self.stage_dirs()? {
            for entry in read_dir(&dir)? {
                let entry = entry.map_err(io_err(&dir))?;
                let name = entry.file_name();
                let Some(name) = name.to_str() else { continue };
                let Some(inner) = name.strip_prefix('.').and_then(|n| n.strip_suffix(".tmp"))
                else {
                    continue;
                };
                // inner = <key>.<pid>.<counter>
                let parts: Vec<&str> = inner.split('.').collect();
                let (key, pid) = match parts.as_slice() {
                    [key, pid, counter]
                        if is_key(key) && counter.bytes().all(|b| b.is_ascii_digit()) =>
                    {
                        (Some(key.to_string()), pid.parse::<u32>().ok())
                    }
                    _ => (None, None),
                };
                out.push(TempFile {
                    path: entry.path(),
                    stage: stage.clone(),
                    key,
                    pid,
                });
            }
        }
        out.sort();
        Ok(out)
    }

    /// `(stage, dir)` for every valid stage directory.
    fn stage_dirs(&self) -> Result<Vec<(String, PathBuf)>, LakeError> {
        let lake = self.lake_dir();
        let entries = match fs::read_dir(&lake) {
            Ok(e) => e,
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Vec::new()),
            Err(e) => return Err(io_err(&lake)(e)),
        };
        let mut out = Vec::new();
        for entry in entries {
            let entry = entry.map_err(io_err(&lake))?;
            let Some(stage) = entry.file_name().to_str().map(str::to_string) else {
                continue;
            };
            if validate_stage(&stage).is_err() {
                continue;
            }
            let path = entry.path();
            if path.is_dir() {
                out.push((stage, path));
            }
        }
        out.sort();
        Ok(out)
    }
}

/// [`Lake::encode`], naming `label` in error messages.
fn encode_as(table: &Table, prov: &Provenance, label: &Path) -> Result<Vec<u8>, LakeError> {
    validate_stage(&prov.stage)?;
    validate_key(&prov.key)?;
    let invalid = |reason: String| LakeError::InvalidProvenance {
        stage: prov.stage.clone(),
        key: prov.key.clone(),
        reason,
    };
    if let Err(e) = serde_json::from_str::<serde_json::Value>(&prov.params_json) {
        return Err(invalid(format!("params_json is not valid JSON: {e}")));
    }
    if table.num_columns() == 0 {
        return Err(invalid(
            "a table without columns cannot be stored as Parquet".to_string(),
        ));
    }

    let batch = table.to_record_batch().map_err(|source| LakeError::Table {
        path: label.to_path_buf(),
        source,
    })?;
    let inputs = serde_json::to_string(&prov.input_keys)
        .map_err(|e| invalid(format!("cannot serialise input keys: {e}")))?;
    let mut kv = vec![
        KeyValue::new(META_FORMAT.to_string(), FORMAT_VERSION.to_string()),
        KeyValue::new(META_EXPERIMENT.to_string(), prov.experiment.clone()),
        KeyValue::new(META_STAGE.to_string(), prov.stage.clone()),
        KeyValue::new(META_KEY.to_string(), prov.key.clone()),
        KeyValue::new(META_PARAMS.to_string(), prov.params_json.clone()),
        KeyValue::new(META_INPUTS.to_string(), inputs),
        KeyValue::new(META_VERSION.to_string(), prov.susplab_version.clone()),
    ];
    if let Some(commit) = &prov.git_commit {
        kv.push(KeyValue::new(META_GIT_COMMIT.to_string(), commit.clone()));
    }
    kv.push(KeyValue::new(
        META_CONTENT_HASH.to_string(),
        table.fingerprint(),
    ));

    let props = WriterProperties::builder()
        .set_writer_version(WriterVersion::PARQUET_1_0)
        .set_compression(Compression::SNAPPY)
        .set_max_row_group_row_count(Some(ROW_GROUP_ROWS))
        .set_max_row_group_bytes(None)
        .set_statistics_enabled(EnabledStatistics::Page)
        .set_dictionary_enabled(true)
        .set_created_by(format!("susplab {}", prov.susplab_version))
        .set_key_value_metadata(Some(kv))
        .build();
    let pq = |source| LakeError::Parquet {
        path: label.to_path_buf(),
        source,
    };
    let mut writer = ArrowWriter::try_new(Vec::new(), batch.schema(), Some(props)).map_err(pq)?;
    writer.write(&batch).map_err(pq)?;
    writer.into_inner().map_err(pq)
}

fn read_dir(dir: &Path) -> Result<fs::ReadDir, LakeError> {
    fs::read_dir(dir).map_err(io_err(dir))
}

fn open(path: &Path) -> Result<File, LakeError> {
    File::open(path).map_err(|e| {
        if e.kind() == io::ErrorKind::NotFound {
            LakeError::Missing {
                path: path.to_path_buf(),
            }
        } else {
            io_err(path)(e)
        }
    })
}

/// Makes a directory's entries durable ([`crate::fsutil::sync_dir`]).
fn sync_dir(dir: &Path) -> Result<(), LakeError> {
    crate::fsutil::sync_dir(dir).map_err(io_err(dir))
}

/// Runs `f`, turning a panic (e.g. inside the Parquet reader on hostile
/// bytes) into [`LakeError::Corrupt`].
fn guarded<T>(path: &Path, f: impl FnOnce() -> Result<T, LakeError>) -> Result<T, LakeError> {
    match panic::catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => {
            let msg = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".to_string());
            Err(corrupt(
                path,
                format!("the Parquet reader failed on it ({msg})"),
            ))
        }
    }
}

fn check_identity(path: &Path, prov: &Provenance, stage: &str, key: &str) -> Result<(), LakeError> {
    if prov.key != key {
        return Err(corrupt(
            path,
            format!(
                "its file name says key {key} but its metadata says {}; \
                 it was probably renamed or copied by hand",
                prov.key
            ),
        ));
    }
    if prov.stage != stage {
        return Err(corrupt(
            path,
            format!(
                "it lies in the directory of stage `{stage}` but its metadata \
                 says stage `{}`",
                prov.stage
            ),
        ));
    }
    Ok(())
}

/// Parses the footer and provenance and, when `full`, decodes all data.
fn decode(
    path: &Path,
    file: File,
    full: bool,
) -> Result<(Option<Table>, Provenance, FileInfo), LakeError> {
    let size_bytes = file.metadata().map_err(io_err(path))?.len();
    let builder = ParquetRecordBatchReaderBuilder::try_new(file)
        .map_err(|e| corrupt(path, format!("not a readable Parquet file ({e})")))?;
    let metadata = builder.metadata().clone();
    let file_meta = metadata.file_metadata();
    let kv = file_meta.key_value_metadata();
    let get = |name: &str| -> Option<&str> {
        kv.and_then(|kv| {
            kv.iter()
                .find(|e| e.key == name)
                .and_then(|e| e.value.as_deref())
        })
    };
    let need = |name: &str| -> Result<String, LakeError> {
        get(name).map(str::to_string).ok_or_else(|| {
            corrupt(
                path,
                format!(
                    "its metadata has no `{name}`, so it is not a susplab lake \
                     file (or was written by an incompatible version)"
                ),
            )
        })
    };

    let params_json = need(META_PARAMS)?;
    if let Err(e) = serde_json::from_str::<serde_json::Value>(&params_json) {
        return Err(corrupt(
            path,
            format!("`{META_PARAMS}` is not valid JSON ({e})"),
        ));
    }
    let inputs = need(META_INPUTS)?;
    let input_keys: Vec<String> = serde_json::from_str(&inputs).map_err(|e| {
        corrupt(
            path,
            format!("`{META_INPUTS}` is not a JSON array of strings ({e})"),
        )
    })?;
    let prov = Provenance {
        experiment: need(META_EXPERIMENT)?,
        stage: need(META_STAGE)?,
        key: need(META_KEY)?,
        params_json,
        input_keys,
        susplab_version: need(META_VERSION)?,
        git_commit: get(META_GIT_COMMIT).map(str::to_string),
    };

    let schema = builder.schema().clone();
    let empty = Table::from_record_batches(&schema, &[])
        .map_err(|e| corrupt(path, format!("its schema is not a susplab table ({e})")))?;
    let footer_rows = usize::try_from(file_meta.num_rows())
        .map_err(|_| corrupt(path, "the footer gives a negative row count"))?;
    let mut info = FileInfo {
        rows: footer_rows,
        row_groups: metadata.num_row_groups(),
        columns: empty.schema(),
        size_bytes,
        created_by: file_meta.created_by().map(str::to_string),
    };
    if !full {
        return Ok((None, prov, info));
    }

    let reader = builder
        .with_batch_size(READ_BATCH_ROWS)
        .build()
        .map_err(|e| corrupt(path, format!("cannot start decoding ({e})")))?;
    // Batch by batch into a table sized from the footer: the decoded
    // batches are not all held beside the table (a long table would be
    // in memory twice).
    let mut table = empty;
    table.reserve_rows(footer_rows);
    for batch in reader {
        let batch =
            batch.map_err(|e| corrupt(path, format!("a row group does not decode ({e})")))?;
        let part = Table::from_record_batches(&schema, std::slice::from_ref(&batch))
            .map_err(|e| corrupt(path, format!("its data is not a susplab table ({e})")))?;
        drop(batch);
        table
            .append(&part)
            .map_err(|e| corrupt(path, format!("its data is not a susplab table ({e})")))?;
    }
    if table.num_rows() != footer_rows {
        return Err(corrupt(
            path,
            format!(
                "the footer promises {footer_rows} rows but {} decoded",
                table.num_rows()
            ),
        ));
    }
    if let Some(expected) = get(META_CONTENT_HASH) {
        let actual = table.fingerprint();
        if actual != expected {
            return Err(corrupt(
                path,
                format!(
                    "its data does not match its content hash (stored {expected}, \
                     computed {actual})"
                ),
            ));
        }
    }
    info.rows = table.num_rows();
    Ok((Some(table), prov, info))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::{Column, ColumnData};

    const KEY_A: &str = "0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef";
    const KEY_B: &str = "fedcba9876543210fedcba9876543210fedcba9876543210fedcba9876543210";

    fn table() -> Table {
        let n = 300;
        Table::builder()
            .with_str(
                "controller",
                (0..n).map(|i| ["passive", "skyhook", "lqr"][i % 3]),
            )
            .with_i64("seed", (0..n as i64).collect())
            .with_f64(
                "rms",
                (0..n)
                    .map(|i| if i == 7 { f64::NAN } else { (i as f64).sin() })
                    .collect(),
            )
            .with_opt_f64(
                "published",
                (0..n)
                    .map(|i| {
                        if i % 4 == 0 {
                            Some(i as f64 * 0.5)
                        } else {
                            None
                        }
                    })
                    .collect(),
            )
            .with_bool("stable", (0..n).map(|i| i % 5 != 0).collect())
            .build()
            .unwrap()
    }

    fn prov(stage: &str, key: &str) -> Provenance {
        Provenance {
            experiment: "smoke".to_string(),
            stage: stage.to_string(),
            key: key.to_string(),
            params_json: r#"{"speed_mps":20,"roads":["A","B"]}"#.to_string(),
            input_keys: vec![KEY_B.to_string()],
            susplab_version: "0.1.0".to_string(),
            git_commit: Some("abc123".to_string()),
        }
    }

    fn no_temp_files(dir: &Path) {
        for entry in fs::read_dir(dir).unwrap() {
            let name = entry.unwrap().file_name().into_string().unwrap();
            assert!(!name.ends_with(".tmp"), "temp file left behind: {name}");
        }
    }

    #[test]
    fn round_trip_with_provenance() {
        let dir = tempfile::tempdir().unwrap();
        let lake = Lake::new(dir.path());
        let t = table();
        let p = prov("simulate", KEY_A);
        let path = lake.write(&t, &p).unwrap();
        assert_eq!(
            path,
            dir.path()
                .join("lake/simulate")
                .join(format!("{KEY_A}.parquet"))
        );
        assert_eq!(path, lake.path_of("simulate", KEY_A));

        let (back, back_prov) = lake.read("simulate", KEY_A).unwrap();
        assert_eq!(back, t);
        assert_eq!(back_prov, p);

        let (_, _, info) = Lake::read_path(&path).unwrap();
        assert_eq!(info.rows, 300);
        assert_eq!(info.row_groups, 1);
        assert_eq!(
            info.schema_description(),
            "controller: str, seed: i64, rms: f64, published: f64?, stable: bool"
        );
        assert_eq!(info.size_bytes, fs::metadata(&path).unwrap().len());
        assert_eq!(info.created_by.as_deref(), Some("susplab 0.1.0"));
        assert!(lake.is_valid("simulate", KEY_A).unwrap());
        assert!(!lake.is_valid("simulate", KEY_B).unwrap());
        assert!(!lake.is_valid("other", KEY_A).unwrap());
        no_temp_files(path.parent().unwrap());
    }

    #[test]
    fn provenance_without_commit_and_metadata_keys() {
        let dir = tempfile::tempdir().unwrap();
        let lake = Lake::new(dir.path());
        let mut p = prov("simulate", KEY_A);
        p.git_commit = None;
        p.input_keys.clear();
        let path = lake.write(&table(), &p).unwrap();
        let (_, back) = lake.read("simulate", KEY_A).unwrap();
        assert_eq!(back, p);

        let file = File::open(&path).unwrap();
        let builder = ParquetRecordBatchReaderBuilder::try_new(file).unwrap();
        let keys: Vec<String> = builder
            .metadata()
            .file_metadata()
            .key_value_metadata()
            .unwrap()
            .iter()
            .map(|kv| kv.key.clone())
            .collect();
        for k in [
            META_EXPERIMENT,
            META_STAGE,
            META_KEY,
            META_PARAMS,
            META_INPUTS,
            META_VERSION,
            META_CONTENT_HASH,
            "ARROW:schema",
        ] {
            assert!(keys.iter().any(|x| x == k), "missing {k} in {keys:?}");
        }
        assert!(!keys.iter().any(|x| x == META_GIT_COMMIT));
    }

    #[test]
    fn rewrite_is_byte_identical() {
        let d1 = tempfile::tempdir().unwrap();
        let d2 = tempfile::tempdir().unwrap();
        let (l1, l2) = (Lake::new(d1.path()), Lake::new(d2.path()));
        let p = prov("simulate", KEY_A);
        let a = fs::read(l1.write(&table(), &p).unwrap()).unwrap();
        let b = fs::read(l2.write(&table(), &p).unwrap()).unwrap();
        // Overwriting in place gives the same bytes too.
        let c = fs::read(l1.write(&table(), &p).unwrap()).unwrap();
        assert_eq!(a, b);
        assert_eq!(a, c);
        assert_eq!(a, Lake::encode(&table(), &p).unwrap());
        assert_eq!(&a[..4], b"PAR1");
        // Different provenance, different bytes.
        let mut p2 = p.clone();
        p2.params_json = "{}".to_string();
        assert_ne!(a, Lake::encode(&table(), &p2).unwrap());
    }

    #[test]
    fn many_row_groups_and_empty_tables() {
        let dir = tempfile::tempdir().unwrap();
        let lake = Lake::new(dir.path());
        let n = ROW_GROUP_ROWS * 2 + 5;
        let big = Table::builder()
            .with_f64("x", (0..n).map(|i| i as f64 * 0.25).collect())
            .build()
            .unwrap();
        let p = prov("big", KEY_A);
        let path = lake.write(&big, &p).unwrap();
        let (back, _, info) = Lake::read_path(&path).unwrap();
        assert_eq!(info.row_groups, 3);
        assert_eq!(back, big);

        let empty = Table::builder()
            .with_f64("x", vec![])
            .with_str("s", Vec::<String>::new())
            .with_opt_f64("o", vec![])
            .build()
            .unwrap();
        let p = prov("empty", KEY_B);
        lake.write(&empty, &p).unwrap();
        let (back, _) = lake.read("empty", KEY_B).unwrap();
        assert_eq!(back, empty);
        assert_eq!(back.num_rows(), 0);

        let err = lake.write(&Table::new(), &p).unwrap_err();
        assert!(matches!(err, LakeError::InvalidProvenance { .. }), "{err}");
    }

    #[test]
    fn bad_names_and_params_are_rejected() {
        let dir = tempfile::tempdir().unwrap();
        let lake = Lake::new(dir.path());
        for (stage, key) in [
            ("../evil", KEY_A),
            ("", KEY_A),
            ("a/b", KEY_A),
            ("ok", "abc"),
            ("ok", &KEY_A.to_uppercase()),
            ("ok", "../../../../etc/passwd"),
        ] {
            let err = lake.write(&table(), &prov(stage, key)).unwrap_err();
            assert!(matches!(err, LakeError::InvalidName { .. }), "{err}");
            assert!(lake.read(stage, key).is_err());
            assert!(lake.is_valid(stage, key).is_err());
        }
        let mut p = prov("ok", KEY_A);
        p.params_json = "{not json".to_string();
        let err = lake.write(&table(), &p).unwrap_err();
        assert!(matches!(err, LakeError::InvalidProvenance { .. }), "{err}");
        assert!(!dir.path().join("lake/ok").exists() || lake.list().unwrap().is_empty());
    }

    #[test]
    fn missing_file() {
        let dir = tempfile::tempdir().unwrap();
        let lake = Lake::new(dir.path());
        assert!(!lake.is_valid("simulate", KEY_A).unwrap());
        let err = lake.read("simulate", KEY_A).unwrap_err();
        assert!(matches!(err, LakeError::Missing { .. }), "{err}");
        assert!(lake.list().unwrap().is_empty());
        assert!(lake.temp_files().unwrap().is_empty());
    }

    fn assert_corrupt(lake: &Lake, stage: &str, key: &str, what: &str) {
        match lake.read(stage, key) {
            Err(LakeError::Corrupt { path, reason }) => {
                assert_eq!(path, lake.path_of(stage, key), "{what}");
                assert!(!reason.is_empty());
            }
            other => panic!("{what}: expected Corrupt from read, got {other:?}"),
        }
        let err = LakeError::Corrupt {
            path: lake.path_of(stage, key),
            reason: "x".into(),
        };
        assert!(err.to_string().contains("it will be recomputed"));
    }

    #[test]
    fn damaged_files_are_corrupt_not_panics() {
        let dir = tempfile::tempdir().unwrap();
        let lake = Lake::new(dir.path());
        let p = prov("simulate", KEY_A);
        let path = lake.write(&table(), &p).unwrap();
        let good = fs::read(&path).unwrap();

        let garbage: Vec<u8> = (0..good.len()).map(|i| (i * 7919 % 251) as u8).collect();
        let mut bad_magic = good.clone();
        let end = bad_magic.len();
        bad_magic[end - 1] = b'X';
        let cases: Vec<(&str, Vec<u8>)> = vec![
            ("half", good[..good.len() / 2].to_vec()),
            ("ten bytes", good[..10].to_vec()),
            ("zero bytes", Vec::new()),
            ("garbage", garbage),
            ("garbage with magic", {
                let mut g = vec![0xA5u8; 200];
                g[..4].copy_from_slice(b"PAR1");
                let n = g.len();
                g[n - 4..].copy_from_slice(b"PAR1");
                g
            }),
            ("bad tail magic", bad_magic),
            ("last byte cut", good[..good.len() - 1].to_vec()),
        ];
        for (what, bytes) in cases {
            fs::write(&path, &bytes).unwrap();
            assert_corrupt(&lake, "simulate", KEY_A, what);
            match lake.is_valid("simulate", KEY_A) {
                Err(LakeError::Corrupt { .. }) => {}
                other => panic!("{what}: expected Corrupt from is_valid, got {other:?}"),
            }
            assert!(matches!(
                Lake::read_path(&path),
                Err(LakeError::Corrupt { .. })
            ));
        }
    }

    #[test]
    fn damaged_data_page_is_detected_by_full_read() {
        let dir = tempfile::tempdir().unwrap();
        let lake = Lake::new(dir.path());
        let t = Table::builder()
            .with_f64("x", (0..1000).map(|i| (i as f64).sqrt()).collect())
            .build()
            .unwrap();
        let path = lake.write(&t, &prov("simulate", KEY_A)).unwrap();
        let mut bytes = fs::read(&path).unwrap();
        // The last byte of the column chunk belongs to a data page's payload.
        let (start, len) = {
            let b = ParquetRecordBatchReaderBuilder::try_new(File::open(&path).unwrap()).unwrap();
            b.metadata().row_group(0).column(0).byte_range()
        };
        let at = (start + len - 1) as usize;
        bytes[at] ^= 0x40;
        fs::write(&path, &bytes).unwrap();
        // The footer is intact, so the cheap check passes...
        assert!(lake.is_valid("simulate", KEY_A).unwrap());
        // ...but the full read notices.
        assert_corrupt(&lake, "simulate", KEY_A, "flipped data bit");
    }

    #[test]
    fn renamed_file_is_a_key_mismatch() {
        let dir = tempfile::tempdir().unwrap();
        let lake = Lake::new(dir.path());
        let path = lake.write(&table(), &prov("simulate", KEY_A)).unwrap();
        let renamed = lake.path_of("simulate", KEY_B);
        fs::rename(&path, &renamed).unwrap();
        assert_corrupt(&lake, "simulate", KEY_B, "renamed");
        let err = lake.is_valid("simulate", KEY_B).unwrap_err();
        assert!(err.to_string().contains(KEY_A), "{err}");
        // read_path does not care about the name.
        assert!(Lake::read_path(&renamed).is_ok());

        // Moved to another stage's directory: key matches, stage does not.
        fs::remove_file(&renamed).unwrap();
        let right = lake.write(&table(), &prov("simulate", KEY_B)).unwrap();
        fs::create_dir_all(dir.path().join("lake/other")).unwrap();
        fs::rename(&right, lake.path_of("other", KEY_B)).unwrap();
        assert_corrupt(&lake, "other", KEY_B, "moved stage");
    }

    #[test]
    fn non_lake_parquet_is_corrupt() {
        // A valid Parquet file without susplab metadata.
        let dir = tempfile::tempdir().unwrap();
        let lake = Lake::new(dir.path());
        let path = lake.path_of("simulate", KEY_A);
        fs::create_dir_all(path.parent().unwrap()).unwrap();
        let batch = table().to_record_batch().unwrap();
        let mut w =
            ArrowWriter::try_new(File::create(&path).unwrap(), batch.schema(), None).unwrap();
        w.write(&batch).unwrap();
        w.close().unwrap();
        assert_corrupt(&lake, "simulate", KEY_A, "no metadata");
        assert!(lake.is_valid("simulate", KEY_A).is_err());
    }

    #[test]
    fn list_skips_temp_files_and_strays() {
        let dir = tempfile::tempdir().unwrap();
        let lake = Lake::new(dir.path());
        lake.write(&table(), &prov("simulate", KEY_B)).unwrap();
        lake.write(&table(), &prov("simulate", KEY_A)).unwrap();
        lake.write(&table(), &prov("aggregate", KEY_A)).unwrap();
        let sim = dir.path().join("lake/simulate");
        no_temp_files(&sim);
        no_temp_files(&dir.path().join("lake/aggregate"));
        // A crashed writer's leftover and some strays.
        fs::write(sim.join(format!(".{KEY_A}.4242.0.tmp")), b"partial").unwrap();
        fs::write(sim.join(".weird.tmp"), b"x").unwrap();
        fs::write(sim.join("notes.txt"), b"x").unwrap();
        fs::write(sim.join("short.parquet"), b"x").unwrap();
        fs::create_dir_all(dir.path().join("lake/.hidden")).unwrap();

        let entries = lake.list().unwrap();
        let names: Vec<(&str, &str)> = entries
            .iter()
            .map(|e| (e.stage.as_str(), e.key.as_str()))
            .collect();
        assert_eq!(
            names,
            vec![
                ("aggregate", KEY_A),
                ("simulate", KEY_A),
                ("simulate", KEY_B)
            ]
        );
        for e in &entries {
            assert_eq!(e.path, lake.path_of(&e.stage, &e.key));
            assert!(e.size_bytes > 0);
        }

        let temps = lake.temp_files().unwrap();
        assert_eq!(temps.len(), 2);
        let t = temps.iter().find(|t| t.key.is_some()).unwrap();
        assert_eq!(t.key.as_deref(), Some(KEY_A));
        assert_eq!(t.pid, Some(4242));
        assert_eq!(t.stage, "simulate");
        let weird = temps.iter().find(|t| t.key.is_none()).unwrap();
        assert_eq!(weird.pid, None);
    }

    #[test]
    fn concurrent_writers_of_one_key() {
        let dir = tempfile::tempdir().unwrap();
        let lake = Lake::new(dir.path());
        let t = table();
        let p = prov("simulate", KEY_A);
        std::thread::scope(|s| {
            for _ in 0..4 {
                s.spawn(|| {
                    for _ in 0..5 {
                        lake.write(&t, &p).unwrap();
                        // Whatever is there is always complete.
                        let (back, _) = lake.read("simulate", KEY_A).unwrap();
                        assert_eq!(back, t);
                    }
                });
            }
        });
        assert!(lake.temp_files().unwrap().is_empty());
        assert_eq!(lake.list().unwrap().len(), 1);
    }

    #[test]
    fn columns_survive_the_lake_exactly() {
        // Variant preservation: a nullable column with no nulls is still OptF64.
        let dir = tempfile::tempdir().unwrap();
        let lake = Lake::new(dir.path());
        let t = Table::from_columns(vec![
            Column::new("full", ColumnData::OptF64(vec![Some(1.0), Some(-0.0)])),
            Column::new(
                "z",
                ColumnData::F64(vec![-0.0, f64::from_bits(0x7ff0_0000_0000_0001)]),
            ),
        ])
        .unwrap();
        lake.write(&t, &prov("simulate", KEY_A)).unwrap();
        let (back, _) = lake.read("simulate", KEY_A).unwrap();
        assert_eq!(back, t);
        assert_eq!(back.f64s("z").unwrap()[1].to_bits(), 0x7ff0_0000_0000_0001);
    }

    /// Writes a small data dir (lake + `experiments/` copies and symlinks)
    /// and runs `tests/python/read_lake.py` on it (or the script named by
    /// `SUSPLAB_READ_LAKE_PY`). Needs python3 with polars, pandas and
    /// pyarrow: `cargo test -- --ignored python_reader`.
    #[test]
    #[ignore = "needs python3 with polars, pandas, pyarrow (make pydeps): cargo test -p susplab --lib -- --ignored python_reader"]
    fn python_reader_accepts_lake_files() {
        let dir = tempfile::tempdir().unwrap();
        let lake = Lake::new(dir.path());
        let a = lake.write(&table(), &prov("simulate", KEY_A)).unwrap();
        let b = lake.write(&table(), &prov("aggregate", KEY_B)).unwrap();
        let exp = dir.path().join("experiments/smoke");
        fs::create_dir_all(&exp).unwrap();
        fs::copy(&a, exp.join("simulate.parquet")).unwrap();
        #[cfg(unix)]
        std::os::unix::fs::symlink(&b, exp.join("aggregate.parquet")).unwrap();
        let script = std::env::var_os("SUSPLAB_READ_LAKE_PY")
            .map(PathBuf::from)
            .unwrap_or_else(|| {
                Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/python/read_lake.py")
            });
        let out = std::process::Command::new("python3")
            .arg(&script)
            .arg(dir.path())
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "{stdout}\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(
            stdout.lines().any(|l| l.trim() == "2 passed, 0 failed"),
            "{stdout}"
        );
    }
}
