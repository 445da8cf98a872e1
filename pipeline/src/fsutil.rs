//! Crash-safe file replacement, in one place ([`replace_with`]): the lake's
//! Parquet files, recordings, claims, manifests, side outputs and figures,
//! and the stable-name links.

use std::fs::{self, File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

static COUNTER: AtomicU64 = AtomicU64::new(0);

fn temp_name(path: &Path) -> std::path::PathBuf {
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let name = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.{n}.tmp", std::process::id()))
}

/// Removes a temporary file unless disarmed (the rename took it).
struct Temp(Option<PathBuf>);

impl Drop for Temp {
    fn drop(&mut self) {
        if let Some(p) = self.0.take() {
            let _ = fs::remove_file(p);
        }
    }
}

/// The one crash-safe replacement of a file, for the lake, the recordings,
/// the claims, the figures and every other output: `write` fills a fresh
/// hidden file `.<stem>.<tag>.<counter>.tmp` in `path`'s directory
/// (created exclusively; `tag` names the writer, e.g. its pid), which is
/// synced, renamed over `path`, and the directory synced so the rename
/// survives a crash. Readers see the old file or the new one, never a
/// partial one; on any error the temporary file is removed and `path` is
/// untouched. A file system that cannot sync a directory (`EINVAL`) is
/// accepted: the data is complete under its final name.
pub fn replace_with(
    path: &Path,
    stem: &str,
    tag: &str,
    write: impl FnOnce(&mut File) -> io::Result<()>,
) -> io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let (tmp, mut file) = loop {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp = dir.join(format!(".{stem}.{tag}.{n}.tmp"));
        match OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(f) => break (tmp, f),
            // A leftover of an earlier writer with the same tag: next counter.
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    };
    let mut guard = Temp(Some(tmp.clone()));
    write(&mut file)?;
    file.sync_all()?;
    drop(file);
    fs::rename(&tmp, path)?;
    guard.0 = None;
    sync_dir(dir)
}

/// Makes a directory's entries durable (module doc of [`replace_with`]).
pub fn sync_dir(dir: &Path) -> io::Result<()> {
    #[cfg(unix)]
    {
        match File::open(dir).and_then(|d| d.sync_all()) {
            Err(e) if e.kind() == io::ErrorKind::InvalidInput => Ok(()),
            r => r,
        }
    }
    #[cfg(not(unix))]
    {
        let _ = dir;
        Ok(())
    }
}

/// Writes `bytes` to `path` atomically ([`replace_with`], the temporary
/// file named after `path`'s own name and this process), creating the
/// directory if needed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    if let Some(dir) = path.parent() {
        fs::create_dir_all(dir)?;
    }
    let name = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    replace_with(path, &name, &std::process::id().to_string(), |f| {
        f.write_all(bytes)
    })
}

/// Points the symlink `link` at `target` (relative), replacing any previous
/// link atomically (a temporary link renamed over it).
pub fn link_atomic(target: &Path, link: &Path) -> io::Result<()> {
    let dir = link
        .parent()
        .ok_or_else(|| io::Error::other("link has no parent"))?;
    fs::create_dir_all(dir)?;
    let rel = relative(target, dir);
    if fs::read_link(link).is_ok_and(|cur| cur == rel) {
        return Ok(());
    }
    let tmp = temp_name(link);
    #[cfg(unix)]
    std::os::unix::fs::symlink(&rel, &tmp)?;
    #[cfg(not(unix))]
    fs::copy(target, &tmp).map(|_| ())?;
    fs::rename(&tmp, link).inspect_err(|_| {
        let _ = fs::remove_file(&tmp);
    })
}

/// `target` relative to directory `from` (both under one root).
fn relative(target: &Path, from: &Path) -> std::path::PathBuf {
    let t: Vec<_> = target.components().collect();
    let f: Vec<_> = from.components().collect();
    let common = t.iter().zip(&f).take_while(|(a, b)| a == b).count();
    let mut out = std::path::PathBuf::new();
    for _ in common..f.len() {
        out.push("..");
    }
    for c in &t[common..] {
        out.push(c);
    }
    out
}
