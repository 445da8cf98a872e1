//! Helpers every subject shares: the binary, scratch directories, refusals.

pub use serde_json::Value;
pub use stages::freq::SpectralGrid;
pub use stages::road::{Band, RoadInput};
pub use stages::vehicle::{QuarterCar, Suspension, Vehicle};
pub use std::path::{Path, PathBuf};
pub use std::process::{Command, Output};
pub use susplab::lake::Lake;
pub use susplab::published;

pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_susplab"))
}

pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

pub fn run_in(dir: &Path, args: &[&str]) -> Output {
    bin()
        .current_dir(dir)
        .args(["--data", "data"])
        .args(args)
        .output()
        .expect("susplab runs")
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `N computed, M cached` from a run's closing line.
pub fn counts(o: &Output) -> (usize, usize) {
    let s = stderr(o);
    let line = s
        .lines()
        .find(|l| l.contains(" computed, "))
        .unwrap_or_else(|| panic!("no summary in {s}"));
    let nums: Vec<usize> = line
        .split(|c: char| !c.is_ascii_digit())
        .filter(|t| !t.is_empty())
        .take(2)
        .map(|t| t.parse().unwrap())
        .collect();
    (nums[0], nums[1])
}

/// `plan FILE` refuses the file before anything runs: exit 2 and one
/// line of stderr holding every string of `expect` (a location, a field,
/// a limit).
pub fn assert_refused(dir: &Path, file: &Path, name: &str, expect: &[&str]) {
    let o = run_in(dir, &["plan", file.to_str().unwrap()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{name}: {e}");
    assert_eq!(e.trim_end().lines().count(), 1, "{name}: one line: {e}");
    for x in expect {
        assert!(e.contains(x), "{name}: expected {x:?} in {e}");
    }
}

/// Writes each case's experiment file (`name`, `text`) into `dir` and
/// asserts [`assert_refused`] with its expected fragments.
pub fn assert_each_refused<'a, T: AsRef<str>>(
    dir: &Path,
    cases: impl IntoIterator<Item = (&'a str, T, &'a [&'a str])>,
) {
    for (name, text, expect) in cases {
        let p = dir.join(name);
        std::fs::write(&p, text.as_ref()).unwrap();
        assert_refused(dir, &p, name, expect);
    }
}

pub fn lake_files(data: &Path) -> Vec<PathBuf> {
    let mut out = vec![];
    let Ok(stages) = std::fs::read_dir(data.join("lake")) else {
        return out;
    };
    for s in stages.flatten() {
        for f in std::fs::read_dir(s.path()).unwrap().flatten() {
            out.push(f.path());
        }
    }
    out.sort();
    out
}

pub fn write_quick_variant(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let text = std::fs::read_to_string(repo().join("experiments/quick.yaml")).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, edit(text)).unwrap();
    path
}

/// The CPU features the FFT and BLAS-like kernels choose code by at run
/// time: digests are valid per class of CPU.
pub fn cpu_class() -> String {
    #[cfg(target_arch = "x86_64")]
    {
        let f = [
            ("sse4.1", std::arch::is_x86_feature_detected!("sse4.1")),
            ("avx", std::arch::is_x86_feature_detected!("avx")),
            ("avx2", std::arch::is_x86_feature_detected!("avx2")),
            ("fma", std::arch::is_x86_feature_detected!("fma")),
            ("avx512f", std::arch::is_x86_feature_detected!("avx512f")),
        ];
        let on: Vec<&str> = f.iter().filter(|x| x.1).map(|x| x.0).collect();
        format!("x86_64 {}", on.join(" "))
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        std::env::consts::ARCH.to_string()
    }
}

/// A data folder holding a local run of the embedded `quick`.
pub fn local_quick() -> tempfile::TempDir {
    let local = tempfile::tempdir().unwrap();
    let o = run_in(local.path(), &["-q", "run"]);
    assert!(o.status.success(), "{}", stderr(&o));
    local
}

/// The text content of `svg`, after checking that its tags nest.
pub fn svg_text(svg: &str) -> Result<String, String> {
    let mut stack: Vec<String> = vec![];
    let mut text = String::new();
    let mut rest = svg;
    while let Some(lt) = rest.find('<') {
        text.push_str(&rest[..lt]);
        let gt = rest[lt..].find('>').ok_or("unclosed tag")? + lt;
        let tag = &rest[lt + 1..gt];
        rest = &rest[gt + 1..];
        if let Some(name) = tag.strip_prefix('/') {
            let open = stack.pop().ok_or(format!("stray </{name}>"))?;
            if open != name.trim() {
                return Err(format!("<{open}> closed by </{name}>"));
            }
        } else if !tag.ends_with('/') && !tag.starts_with('!') && !tag.starts_with('?') {
            stack.push(tag.split_whitespace().next().unwrap_or("").to_string());
        }
    }
    if stack.is_empty() {
        Ok(text)
    } else {
        Err(format!("unclosed {stack:?}"))
    }
}

/// `quick` with 10 s segments and a `pneumatic:` section (`extra` is the
/// section's body, indented by two spaces).
pub fn pneumatic_variant(dir: &Path, name: &str, extra: &str) -> PathBuf {
    write_quick_variant(dir, name, |t| {
        format!(
            "{}pneumatic:\n{extra}",
            t.replace("duration_s: 30", "duration_s: 10").replace(
                "name: quick",
                &format!("name: {}", name.trim_end_matches(".yaml"))
            )
        )
    })
}

/// Every file below `dir` (links followed) whose extension is `ext`,
/// sorted by path.
pub fn files_below(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut files = vec![];
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == ext) {
                files.push(p);
            }
        }
    }
    files.sort();
    files
}

/// The content hashes of every Parquet table under an experiment folder
/// (decoded values, not file bytes, which carry provenance), by stable name.
pub fn content_hashes(exp_dir: &Path) -> std::collections::BTreeMap<String, String> {
    files_below(exp_dir, "parquet")
        .into_iter()
        .map(|p| {
            let (t, _, _) = Lake::read_path(&p).unwrap();
            let name = p
                .strip_prefix(exp_dir)
                .unwrap()
                .to_string_lossy()
                .into_owned();
            (name, t.fingerprint())
        })
        .collect()
}

/// Writes the release file of a test pause point when dropped, so a
/// failing test does not leave a batch job held forever.
pub struct Release(pub PathBuf);

impl Drop for Release {
    fn drop(&mut self) {
        let _ = std::fs::write(&self.0, b"");
    }
}
