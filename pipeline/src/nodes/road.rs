//! `road`: the spectral lines of one road realisation (reading notes §2):
//! per segment, each harmonic's index `k`, frequency, amplitude and phase,
//! with the segment's sample range. One node per (course, seed); the
//! profile itself is rebuilt from these lines by whoever needs it
//! ([`super::common::profile_from_table`]), which costs one inverse FFT. A course with
//! event segments stores the harmonics of its random parts; the events are
//! laid on by the runs (`super::events`). A course with a measured event
//! reads that file's `profile` node (the engine adds the input).

use super::common::{SegmentP, course, segments_of};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::iso8608::{self, IsoSpectrum, RandomSegment, RoadSpectrum};
use stages::road::{self, Band};

/// The stage.
pub struct Road;

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// The course's segments.
    pub course: Vec<SegmentP>,
    /// Simulation step \[s\].
    pub dt_s: f64,
    /// Temporal band of the synthesised harmonics \[Hz\].
    pub band_hz: [f64; 2],
    /// Phase seed.
    pub seed: u64,
}

/// Output columns and units.
pub const COLUMNS: [(&str, &str); 8] = [
    ("segment", "index, 0-based"),
    ("k", "harmonic index"),
    ("f_hz", "cycles per second of the DFT grid"),
    ("amplitude_m", "m"),
    ("phase_rad", "rad"),
    ("segment_start", "sample"),
    ("segment_end", "sample"),
    ("dt_s", "s"),
];

/// The variant of course `c`, seed `s`.
pub fn variant(course: &str, seed: u64) -> String {
    format!("{course}_s{seed}")
}

impl Stage for Road {
    const NAME: &'static str = "road";
    // 2: complex-to-real FFT synthesis (same profile, other rounding).
    const VERSION: u32 = 2;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str = "ISO 8608 road: spectral lines per (course, seed)";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        for c in &exp.sweep.course {
            for s in exp.sweep.seed.values() {
                let p = Params {
                    course: segments_of(exp, c),
                    dt_s: exp.simulation.dt_s,
                    band_hz: exp.objectives.band_hz,
                    seed: s,
                };
                dag.add::<Road>(variant(c, s), &p, vec![])?;
            }
        }
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let dt = p.dt_s;
        let band = Band::new(p.band_hz[0], p.band_hz[1])?;
        // A course with an event is composed (`super::events`); one with an
        // ISO 8608 segment takes the synthesis of both conventions; a
        // thesis-only course the thesis' own (bit-identical where both
        // apply, stages::iso8608).
        let prof = if super::events::has_events(&p.course) {
            super::events::road_profile(&p.course, dt, band, p.seed, inputs)?
        } else if p.course.iter().any(|s| s.iso.is_some()) {
            let c = course(&p.course)?;
            let segs = p
                .course
                .iter()
                .zip(&c.segments)
                .map(|(s, seg)| match s.iso {
                    Some((g, w, b)) => Ok(RandomSegment::new(
                        RoadSpectrum::Iso(IsoSpectrum::new(g, w, b[0], b[1])?),
                        s.speed_kmh,
                        s.duration_s,
                    )?),
                    None => Ok(RandomSegment::from_thesis(seg, band)),
                })
                .collect::<Result<Vec<_>, stages::ModelError>>()?;
            iso8608::synthesize(&segs, dt, p.seed)?
        } else {
            road::synthesize(&course(&p.course)?, dt, band, p.seed)?
        };
        let h = &prof.harmonics;
        let (mut seg, mut k, mut f, mut a, mut th, mut start, mut end) =
            (vec![], vec![], vec![], vec![], vec![], vec![], vec![]);
        for (i, amps) in h.amplitudes.iter().enumerate() {
            for (j, (&amp, &phase)) in amps.iter().zip(&h.phases).enumerate() {
                seg.push(i as i64);
                k.push((h.k_lo + j) as i64);
                f.push((h.k_lo + j) as f64 * h.df);
                a.push(amp);
                th.push(phase);
                start.push(prof.segment_starts[i] as i64);
                end.push(prof.segment_starts[i + 1] as i64);
            }
        }
        let n_rows = seg.len();
        let table = Table::builder()
            .with_i64("segment", seg)
            .with_i64("k", k)
            .with_f64("f_hz", f)
            .with_f64("amplitude_m", a)
            .with_f64("phase_rad", th)
            .with_i64("segment_start", start)
            .with_i64("segment_end", end)
            .with_f64("dt_s", vec![dt; n_rows])
            .build()?;
        Ok(Output::table(table))
    }
}
