//! `profile`: a measured road profile read from its data file once, as a
//! content-addressed node. One node per (file content, track) that the
//! experiment's courses name (`courses.<name>[i].file`, `track`); its key
//! is the blake3 hash of the file's bytes and the track, never the path,
//! so the same bytes under another name or folder are the same node.
//! Every node whose parameters name the file (an event segment's
//! `data_file`) reads this node's table: the engine adds the input
//! (`crate::dag::DagBuilder::add`), so a profile used by a thousand runs is
//! in the lake once and in no node's parameters.
//!
//! The run re-reads the file at the path the experiment resolved (inside
//! its folder, size-checked at load), checks that its bytes still hash to
//! the key's hash (a file edited since the experiment was loaded is an
//! error naming it, not a silently different road), parses it as at load
//! and keeps the chosen track.

use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::experiment::events::{DataFile, MAX_DATA_FILE_BYTES, one_track};
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::events::MeasuredProfile;

/// The stage.
pub struct Profile;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// The file's hash and the track used (not named `data_file`: that
    /// name is how a node says it reads a file's node).
    pub content: DataFile,
    /// Where the file is (left out of the key: [`Stage::KEY_EXCLUDES`]).
    pub file: String,
}

/// Output columns and units.
pub const COLUMNS: [(&str, &str); 2] = [
    ("distance_m", "m along the road"),
    ("elevation_m", "m, the chosen track"),
];

impl Stage for Profile {
    const NAME: &'static str = "profile";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str =
        "a measured profile's chosen track, read once from its data file, keyed by its content";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    const KEY_EXCLUDES: &'static [&'static str] = &["file"];
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        for segs in exp.courses.values() {
            for p in segs.iter().filter_map(|s| s.profile.as_ref()) {
                let v = p.data.variant();
                if dag.find(Self::NAME, &v).is_none() {
                    let params = Params {
                        content: p.data.clone(),
                        file: p.path.to_string_lossy().into_owned(),
                    };
                    dag.add::<Profile>(v, &params, vec![])?;
                }
            }
        }
        Ok(())
    }

    fn run(p: Params, _inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let path = std::path::Path::new(&p.file);
        let err = |m: String| NodeError::Other(format!("profile file {}: {m}", path.display()));
        let len = std::fs::metadata(path)
            .map_err(|e| err(format!("{e}")))?
            .len();
        if len > MAX_DATA_FILE_BYTES {
            return Err(err(format!(
                "{len} bytes, more than the {MAX_DATA_FILE_BYTES} a data file may hold"
            )));
        }
        let bytes = std::fs::read(path).map_err(|e| err(format!("{e}")))?;
        let hash = blake3::hash(&bytes).to_hex().to_string();
        if hash != p.content.blake3 {
            return Err(err(format!(
                "its content changed since the experiment was loaded (blake3 {hash}, the experiment's {}): run the experiment again to use the new file",
                p.content.blake3
            )));
        }
        let text = String::from_utf8(bytes).map_err(|e| err(format!("not UTF-8 text ({e})")))?;
        let all = MeasuredProfile::parse_csv(&text).map_err(|e| err(e.to_string()))?;
        drop(text);
        let (distance, elevation, _) = one_track(all, p.content.track).map_err(err)?.into_columns();
        Ok(Output::table(
            Table::builder()
                .with_f64("distance_m", distance)
                .with_f64("elevation_m", elevation)
                .build()?,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::events::TrackKind;

    fn run_on(dir: &std::path::Path, text: &str, blake3: String) -> Result<Output, NodeError> {
        let f = dir.join("p.csv");
        std::fs::write(&f, text).unwrap();
        let p = Params {
            content: DataFile {
                blake3,
                track: TrackKind::Left,
            },
            file: f.to_string_lossy().into_owned(),
        };
        Profile::run(p, &Inputs::new(&[]), &|_, _| {})
    }

    /// The node reads the track it is keyed by; a file whose bytes no
    /// longer hash to the key (edited after the experiment was loaded) is
    /// an error naming the file and saying what to do, not another road.
    #[test]
    fn reads_its_file_and_refuses_changed_bytes() {
        let dir = tempfile::tempdir().unwrap();
        let text = "0,0.0\n1,0.01\n2,0.0\n3,-0.01\n4,0.0\n";
        let hash = blake3::hash(text.as_bytes()).to_hex().to_string();
        let out = run_on(dir.path(), text, hash.clone()).unwrap();
        assert_eq!(
            out.table.f64s("distance_m").unwrap(),
            &[0.0, 1.0, 2.0, 3.0, 4.0]
        );
        assert_eq!(out.table.f64s("elevation_m").unwrap()[1], 0.01);
        let e = run_on(dir.path(), "0,0.0\n1,0.02\n2,0.0\n3,-0.01\n4,0.0\n", hash)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("p.csv") && e.contains("changed since the experiment was loaded"),
            "{e}"
        );
    }
}
