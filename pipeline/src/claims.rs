//! Claims: "this node is being computed, by whom, until when".
//!
//! Before a node runs, its runner claims the node's key by creating
//! `data/claims/<key>.claim`, a small JSON file naming the host, the
//! process id, the batch job id (when `SLURM_JOB_ID` is set) and a lease
//! expiry. While the node runs, a heartbeat renews the lease every third of
//! its length. `gc` never deletes a file whose key holds a live claim, and a
//! second runner that finds a node claimed waits for the lake file (or for
//! the claim to end) instead of computing it again.
//!
//! **What the filesystem must provide** — and nothing more, so the lake can
//! live on NFS: atomic `link(2)` that fails when the name exists (the claim
//! is made by writing a private temporary file and hard-linking it to the
//! claim name; hard links are atomic on NFSv3 and later, where `O_EXCL`
//! historically was not), atomic `rename(2)` within a directory (renewals
//! and every lake write), and modification-independent content (leases
//! are wall-clock times written into the file, so clocks of the hosts must
//! agree to well within a lease). No `flock`/`fcntl` lock is used.
//!
//! **A claim is dead** when its lease has expired, or when it was made on
//! this host by a process that no longer exists (checked with `kill(pid,
//! 0)`), so a crashed run's nodes can be taken over at once on the same
//! machine and after one lease elsewhere. Taking a dead claim over removes
//! it and claims afresh; two runners racing for the same dead claim can
//! both win, which costs one duplicate computation of identical bytes
//! (outputs are written atomically) and never a wrong result.

use serde::{Deserialize, Serialize};
use std::collections::HashSet;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, SystemTime, UNIX_EPOCH};

/// Default lease.
pub const LEASE: Duration = Duration::from_secs(60);

/// What a claim file holds.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ClaimInfo {
    /// Node key.
    pub key: String,
    /// Node label, for people.
    pub label: String,
    /// Host name of the claimant.
    pub host: String,
    /// Its process id.
    pub pid: u32,
    /// Its batch job id, if any.
    pub job_id: Option<String>,
    /// Lease expiry, milliseconds since the Unix epoch.
    pub expires_unix_ms: u64,
}

impl ClaimInfo {
    /// Whether the claimant may still be computing (module doc).
    pub fn is_live(&self, now_ms: u64) -> bool {
        if now_ms > self.expires_unix_ms {
            return false;
        }
        if self.host == host_name() {
            return process_alive(self.pid);
        }
        true
    }
}

/// The claims folder of a data folder, and this process' identity.
#[derive(Debug, Clone)]
pub struct Claims {
    dir: PathBuf,
    host: String,
    pid: u32,
    job_id: Option<String>,
    lease: Duration,
}

/// The result of trying to claim a node.
#[derive(Debug)]
pub enum Attempt {
    /// This process holds the claim now.
    Claimed,
    /// Another live runner holds it.
    Held(ClaimInfo),
}

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Milliseconds since the Unix epoch.
pub fn now_ms() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_millis() as u64)
        .unwrap_or(0)
}

impl Claims {
    /// Claims under `data/claims`, with the default lease (or
    /// `SUSPLAB_LEASE_S` seconds, for tests of expiry).
    pub fn new(data: &Path) -> Self {
        let lease = std::env::var("SUSPLAB_LEASE_S")
            .ok()
            .and_then(|s| s.parse::<f64>().ok())
            .filter(|s| *s > 0.0)
            .map(Duration::from_secs_f64)
            .unwrap_or(LEASE);
        Self {
            dir: data.join("claims"),
            host: host_name(),
            pid: std::process::id(),
            job_id: std::env::var("SLURM_JOB_ID").ok().filter(|s| !s.is_empty()),
            lease,
        }
    }

    /// The lease length.
    pub fn lease(&self) -> Duration {
        self.lease
    }

    fn path(&self, key: &str) -> PathBuf {
        self.dir.join(format!("{key}.claim"))
    }

    fn info(&self, key: &str, label: &str) -> ClaimInfo {
        ClaimInfo {
            key: key.to_string(),
            label: label.to_string(),
            host: self.host.clone(),
            pid: self.pid,
            job_id: self.job_id.clone(),
            expires_unix_ms: now_ms() + self.lease.as_millis() as u64,
        }
    }

    fn temp(&self, key: &str) -> PathBuf {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        self.dir
            .join(format!(".{key}.{}.{}.{n}.tmp", self.host, self.pid))
    }

    fn write_temp(&self, key: &str, label: &str) -> io::Result<PathBuf> {
        std::fs::create_dir_all(&self.dir)?;
        let tmp = self.temp(key);
        let bytes = serde_json::to_vec(&self.info(key, label)).map_err(io::Error::other)?;
        std::fs::write(&tmp, bytes)?;
        Ok(tmp)
    }

    /// Reads the claim of `key`, if there is one.
    pub fn read(&self, key: &str) -> Option<ClaimInfo> {
        std::fs::read(self.path(key))
            .ok()
            .and_then(|b| serde_json::from_slice(&b).ok())
    }

    /// Tries to claim `key` (module doc): claims it if it is free or its
    /// claim is dead; reports the holder otherwise.
    pub fn try_claim(&self, key: &str, label: &str) -> io::Result<Attempt> {
        for _ in 0..3 {
            let tmp = self.write_temp(key, label)?;
            let linked = std::fs::hard_link(&tmp, self.path(key));
            let _ = std::fs::remove_file(&tmp);
            match linked {
                Ok(()) => return Ok(Attempt::Claimed),
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists => {
                    match self.read(key) {
                        Some(info) if info.is_live(now_ms()) => {
                            if info.host == self.host && info.pid == self.pid {
                                // Ours already (a node retried in-process).
                                return Ok(Attempt::Claimed);
                            }
                            return Ok(Attempt::Held(info));
                        }
                        // Dead, or unreadable (being replaced): take it over.
                        _ => {
                            let _ = std::fs::remove_file(self.path(key));
                        }
                    }
                }
                Err(e) => return Err(e),
            }
        }
        Err(io::Error::other(format!(
            "could not claim node {label}: its claim file keeps changing"
        )))
    }

    /// Extends the lease of a claim this process holds.
    pub fn renew(&self, key: &str, label: &str) -> io::Result<()> {
        match self.read(key) {
            Some(info) if info.host == self.host && info.pid == self.pid => {
                let bytes = serde_json::to_vec(&self.info(key, label)).map_err(io::Error::other)?;
                crate::fsutil::replace_with(
                    &self.path(key),
                    key,
                    &format!("{}.{}", self.host, self.pid),
                    |f| std::io::Write::write_all(f, &bytes),
                )
            }
            _ => Ok(()),
        }
    }

    /// Drops a claim this process holds.
    pub fn release(&self, key: &str) {
        if let Some(info) = self.read(key)
            && info.host == self.host
            && info.pid == self.pid
        {
            let _ = std::fs::remove_file(self.path(key));
        }
    }

    /// Keys with a live claim, by anyone.
    pub fn live_keys(&self) -> HashSet<String> {
        let now = now_ms();
        let Ok(rd) = std::fs::read_dir(&self.dir) else {
            return HashSet::new();
        };
        rd.flatten()
            .filter_map(|e| {
                let name = e.file_name().to_string_lossy().into_owned();
                let key = name.strip_suffix(".claim")?.to_string();
                let info = self.read(&key)?;
                info.is_live(now).then_some(key)
            })
            .collect()
    }

    /// Claim files that exist but do not read as a claim (what `gc` must
    /// not guess about). A claim appears complete (it is linked from a
    /// finished temporary), so a torn one is not a write in progress.
    pub fn unreadable(&self) -> Vec<PathBuf> {
        let Ok(rd) = std::fs::read_dir(&self.dir) else {
            return vec![];
        };
        let mut out: Vec<PathBuf> = rd
            .flatten()
            .filter_map(|e| {
                let name = e.file_name().to_string_lossy().into_owned();
                let key = name.strip_suffix(".claim")?.to_string();
                // Read twice: a claim renewed between the listing and the
                // read is not a doubt.
                (self.read(&key).is_none() && e.path().exists() && self.read(&key).is_none())
                    .then(|| e.path())
            })
            .collect();
        out.sort();
        out
    }

    /// Removes dead claim files and stale temporaries; returns how many.
    pub fn sweep(&self) -> usize {
        let now = now_ms();
        let Ok(rd) = std::fs::read_dir(&self.dir) else {
            return 0;
        };
        let mut n = 0;
        for e in rd.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            let dead = if let Some(key) = name.strip_suffix(".claim") {
                self.read(key).is_none_or(|i| !i.is_live(now))
            } else {
                name.ends_with(".tmp")
                    && e.metadata()
                        .and_then(|m| m.modified())
                        .ok()
                        .and_then(|t| t.elapsed().ok())
                        .is_some_and(|age| age > self.lease)
            };
            if dead && std::fs::remove_file(e.path()).is_ok() {
                n += 1;
            }
        }
        n
    }
}

/// This host's name (`/proc/sys/kernel/hostname`, `HOSTNAME`, or
/// `localhost`).
pub fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_else(|| "localhost".into())
}

/// Whether process `pid` exists on this host.
pub fn process_alive(pid: u32) -> bool {
    #[cfg(unix)]
    {
        // SAFETY: signal 0 performs the permission and existence check only.
        let r = unsafe { libc::kill(pid as libc::pid_t, 0) };
        // EPERM (exists, not ours) also means alive.
        r == 0 || std::io::Error::last_os_error().raw_os_error() == Some(libc::EPERM)
    }
    #[cfg(not(unix))]
    {
        let _ = pid;
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn claim_hold_release_and_takeover() {
        let dir = tempfile::tempdir().unwrap();
        let a = Claims::new(dir.path());
        let key = "ab".repeat(32);
        assert!(matches!(a.try_claim(&key, "n").unwrap(), Attempt::Claimed));
        assert!(a.live_keys().contains(&key));
        // Another identity on the same host with a live pid (ours) sees it held.
        let mut b = a.clone();
        b.pid = a.pid + 1_000_000; // no such process, but it is the claimant that matters
        match b.try_claim(&key, "n").unwrap() {
            Attempt::Held(info) => assert_eq!(info.pid, a.pid),
            Attempt::Claimed => panic!("claimed twice"),
        }
        a.renew(&key, "n").unwrap();
        a.release(&key);
        assert!(a.read(&key).is_none());
        // A claim of a dead process on this host is taken over at once.
        assert!(matches!(b.try_claim(&key, "n").unwrap(), Attempt::Claimed));
        assert!(
            !b.read(&key).unwrap().is_live(now_ms()),
            "pid does not exist"
        );
        assert!(matches!(a.try_claim(&key, "n").unwrap(), Attempt::Claimed));
        assert_eq!(a.read(&key).unwrap().pid, a.pid);
        // An expired lease is dead even for a live process elsewhere.
        let mut info = a.read(&key).unwrap();
        info.host = "elsewhere".into();
        info.expires_unix_ms = now_ms() - 1;
        assert!(!info.is_live(now_ms()));
        info.expires_unix_ms = now_ms() + 10_000;
        assert!(info.is_live(now_ms()));
        assert_eq!(a.sweep(), 0);
    }
}
