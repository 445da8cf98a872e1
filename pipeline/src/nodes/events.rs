//! Courses with event segments (`crate::experiment::events`), for the
//! stages that drive roads: `road` composes them (`stages::events::compose`)
//! and stores the random parts' harmonics as it does for any course; the
//! runs rebuild the random parts from that table and lay the events on top
//! (`stages::events::add_events`) from the segments in their own keys, so
//! the course they drive is the composed one bit for bit. A course of
//! random segments only never comes here: its table, its profile and its
//! keys are those of before.
//!
//! A course of events only has no harmonic; its table then holds one line
//! of zero amplitude per segment, which carries the step and the sample
//! ranges and renders to zero elevation.
//!
//! The shock metrics of `control_run` (`stages::shock`, per part) are
//! taken here too: [`shock_rows`].

use super::common::SegmentP;
use super::common::profile_from_table;
use crate::experiment::events::{DataFile, ShapeP};
use crate::stage::{Inputs, NodeError};
use stages::closed_loop::LawHistory;
use stages::evaluation;
use stages::events::{
    ComposedCourse, EventSegment, MeasuredProfile, Part, Span, add_events, compose,
};
use stages::iso8608::{IsoSpectrum, RandomSegment, RoadSpectrum};
use stages::road::{Band, Profile, Segment};
use stages::shock::{
    PART_SHOCK_METRICS, SETTLING_FRACTION, SETTLING_METRIC, part_shock, settling_time,
};
use stages::vehicle::Vehicle;

/// Whether the course has an event segment.
pub fn has_events(segs: &[SegmentP]) -> bool {
    segs.iter().any(|s| s.event.is_some())
}

/// Each segment's event (`None` for a random one), validated; a measured
/// one's points from its data file's node among `inputs`
/// ([`measured_points`]).
fn events_of(segs: &[SegmentP], inputs: &Inputs) -> Result<Vec<Option<EventSegment>>, NodeError> {
    segs.iter()
        .map(|s| match &s.event {
            Some(e) => {
                let points = match &e.shape {
                    ShapeP::Measured { data_file } => Some(measured_points(inputs, data_file)?),
                    _ => None,
                };
                Ok(Some(e.segment(s.speed_kmh, s.duration_s, points)?))
            }
            None => Ok(None),
        })
        .collect()
}

/// The points of `data_file`, from the table of its `profile` node: the
/// input `data@<variant>` the engine gives every node whose parameters
/// name the file (`crate::dag::DagBuilder::add`).
pub fn measured_points(
    inputs: &Inputs,
    data_file: &DataFile,
) -> Result<MeasuredProfile, NodeError> {
    let t = inputs.one(&format!("data@{}", data_file.variant()))?;
    let (d, z) = (t.f64s("distance_m")?, t.f64s("elevation_m")?);
    MeasuredProfile::new(d.to_vec(), z.to_vec(), None)
        .map_err(|e| NodeError::Other(format!("profile table {}: {e}", data_file.variant())))
}

/// The course's parts, random segments in their convention (thesis form
/// over the temporal `band`).
fn parts_of(segs: &[SegmentP], band: Band, inputs: &Inputs) -> Result<Vec<Part>, NodeError> {
    segs.iter()
        .zip(events_of(segs, inputs)?)
        .map(|(s, e)| {
            Ok(match (e, s.iso) {
                (Some(e), _) => Part::Event(e),
                (None, Some((g, w, b))) => Part::Random(RandomSegment::new(
                    RoadSpectrum::Iso(IsoSpectrum::new(g, w, b[0], b[1])?),
                    s.speed_kmh,
                    s.duration_s,
                )?),
                (None, None) => Part::Random(RandomSegment::from_thesis(
                    &Segment::new(s.s0, s.speed_kmh, s.duration_s)?,
                    band,
                )),
            })
        })
        .collect()
}

/// The `road` stage's profile of an event course: the composed course,
/// with one zero harmonic when it has none (module doc).
pub fn road_profile(
    segs: &[SegmentP],
    dt: f64,
    band: Band,
    seed: u64,
    inputs: &Inputs,
) -> Result<Profile, NodeError> {
    let c = compose(&parts_of(segs, band, inputs)?, dt, seed)?;
    let mut prof = c.profile;
    let h = &mut prof.harmonics;
    if h.phases.is_empty() {
        h.phases = vec![0.0];
        h.amplitudes.iter_mut().for_each(|a| *a = vec![0.0]);
    }
    Ok(prof)
}

/// The course a run drives: the profile of its `road` input's table, with
/// the events of `segs` laid on it (a measured one's points from its data
/// file's input), and each part's span. For a random course this is
/// [`profile_from_table`] unchanged (spans without events).
pub fn course_profile(
    inputs: &Inputs,
    segs: &[SegmentP],
) -> Result<(Profile, Vec<Span>), NodeError> {
    let prof = profile_from_table(inputs.one("road")?)?;
    if !has_events(segs) {
        let st = &prof.segment_starts;
        let spans = st
            .windows(2)
            .map(|w| Span {
                start: w[0],
                end: w[1],
                event: None,
            })
            .collect();
        return Ok((prof, spans));
    }
    let events = events_of(segs, inputs)?;
    let refs: Vec<Option<&EventSegment>> = events.iter().map(Option::as_ref).collect();
    let ComposedCourse { profile, spans } = add_events(prof, &refs).map_err(|e| {
        NodeError::Other(format!(
            "road table does not match the course's segments ({e}); the table is not this course's"
        ))
    })?;
    Ok((profile, spans))
}

/// The road the tyre follows (`stages::events::envelope`): `prof` with its
/// enveloped parts averaged over `envelope_m` \[m\] at each part's speed;
/// `prof` itself for point contact.
pub fn followed(
    prof: Profile,
    spans: &[Span],
    segs: &[SegmentP],
    envelope_m: Option<f64>,
) -> Result<Profile, NodeError> {
    let Some(length) = envelope_m else {
        return Ok(prof);
    };
    let speeds: Vec<f64> = segs.iter().map(|s| s.speed_kmh / 3.6).collect();
    stages::events::envelope::envelope(&prof, spans, &speeds, length)
        .map_err(|e| NodeError::Other(format!("tyre enveloping: {e}")))
}

/// The shock rows of a run, `(part, metric, value, unit)` in part order:
/// the [`PART_SHOCK_METRICS`] of every part (`a_w` the Wk-weighted sprung
/// acceleration over the whole course), and for a segment part that is an
/// event whose end lies inside the part, its [`SETTLING_METRIC`].
pub fn shock_rows(
    vehicle: &Vehicle,
    a_w: &[f64],
    h: &LawHistory,
    parts: &[evaluation::Part],
    spans: &[Span],
) -> Result<Vec<(String, &'static str, f64, &'static str)>, NodeError> {
    let mut rows = vec![];
    for p in parts {
        let r = p.start..p.end;
        let m = part_shock(
            vehicle,
            &a_w[r.clone()],
            &h.sprung_accel[r.clone()],
            &h.suspension_deflection[r.clone()],
            &h.tire_deflection[r.clone()],
            h.dt,
        )?;
        for ((name, unit), v) in PART_SHOCK_METRICS.iter().zip(m) {
            rows.push((p.name.clone(), *name, v, *unit));
        }
        // `segment_<i>` is span i − 1 (`evaluation::parts`).
        let span = p
            .name
            .strip_prefix("segment_")
            .and_then(|i| i.parse::<usize>().ok())
            .and_then(|i| spans.get(i.wrapping_sub(1)));
        if let Some(ev) = span.and_then(|s| s.event)
            && (p.start..=p.end).contains(&ev.end)
        {
            let t = settling_time(
                &h.sprung_accel[r.clone()],
                h.dt,
                ev.end - p.start,
                SETTLING_FRACTION,
            )
            .unwrap_or(f64::NAN);
            rows.push((p.name.clone(), SETTLING_METRIC.0, t, SETTLING_METRIC.1));
        }
    }
    Ok(rows)
}
