//! `road`: the spectral lines of one road realisation (reading notes §2):
//! per segment, each harmonic's index `k`, frequency, amplitude and phase,
//! with the segment's sample range. One node per (course, seed); the
//! profile itself is rebuilt from these lines by whoever needs it
//! ([`profile_from_table`]), which costs one inverse FFT. A course with
//! event segments stores the harmonics of its random parts; the events are
//! laid on by the runs (`super::events`).

use super::common::{SegmentP, course, segments_of};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::iso8608::{self, IsoSpectrum, RandomSegment, RoadSpectrum};
use stages::road::{self, Band, Harmonics};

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

    fn run(p: Params, _inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let dt = p.dt_s;
        let band = Band::new(p.band_hz[0], p.band_hz[1])?;
        // A course with an event is composed (`super::events`); one with an
        // ISO 8608 segment takes the synthesis of both conventions; a
        // thesis-only course the thesis' own (bit-identical where both
        // apply, stages::iso8608).
        let prof = if super::events::has_events(&p.course) {
            super::events::road_profile(&p.course, dt, band, p.seed)?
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

/// Rebuilds the profile of a `road` table (the inverse of the stage's
/// run), checking that the table is one the stage wrote.
pub fn profile_from_table(t: &Table) -> Result<road::Profile, NodeError> {
    let bad = |m: &str| NodeError::Other(format!("road table: {m}"));
    let dt = t
        .f64s("dt_s")?
        .first()
        .copied()
        .filter(|d| d.is_finite() && *d > 0.0)
        .ok_or_else(|| bad("empty, or no positive step"))?;
    let (seg, k, a, th) = (
        t.i64s("segment")?,
        t.i64s("k")?,
        t.f64s("amplitude_m")?,
        t.f64s("phase_rad")?,
    );
    let (start, end) = (t.i64s("segment_start")?, t.i64s("segment_end")?);
    if seg.iter().chain(k).chain(start).chain(end).any(|&v| v < 0) {
        return Err(bad("negative index"));
    }
    let nseg = seg
        .iter()
        .max()
        .map(|m| *m as usize + 1)
        .ok_or_else(|| bad("no rows"))?;
    let n = *end.iter().max().unwrap_or(&0) as usize;
    if nseg > n.max(1) {
        return Err(bad("more segments than samples"));
    }
    let k_lo = *k.first().unwrap_or(&1) as usize;
    let mut amplitudes = vec![vec![]; nseg];
    let mut phases = vec![];
    let mut starts = vec![0usize; nseg + 1];
    for i in 0..seg.len() {
        let s = seg[i] as usize;
        amplitudes[s].push(a[i]);
        if s == 0 {
            phases.push(th[i]);
        }
        starts[s] = start[i] as usize;
        starts[s + 1] = end[i] as usize;
    }
    if amplitudes.iter().any(|v| v.len() != phases.len())
        || starts.windows(2).any(|w| w[0] > w[1])
        || starts[nseg] != n
        || n < 2
        || k_lo + phases.len() > n / 2 + 1
    {
        return Err(bad(
            "segments do not hold the same harmonics over increasing sample ranges",
        ));
    }
    let h = Harmonics {
        df: 1.0 / (n as f64 * dt),
        n,
        k_lo,
        phases,
        amplitudes,
        offsets: vec![0.0; nseg],
    };
    Ok(road::render(h, dt, starts))
}
