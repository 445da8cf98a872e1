//! `record`: time histories of the recorded runs (`outputs.rrd_seeds`),
//! re-simulated from the same inputs as their `evaluate` node (the
//! simulation is deterministic and costs milliseconds; storing every run's
//! history is not worth its disk). Writes, per run, the histories at
//! 100 Hz as Parquet, a rerun recording (`.rrd`) and the Figs. 4-3..4-11
//! style time-history and road figures. A presentation stage: changing
//! `rrd_seeds` or a plot re-runs only these nodes.

use super::common::SegmentP;
use super::evaluate::{self, params_of};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::Experiment;
use crate::figures::{SegmentMark, SegmentSpectrum};
use crate::recording::{Recording, Series, View, WriteOptions};
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress, Side};
use crate::table::Table;
use serde::{Deserialize, Serialize};

/// The stage.
pub struct Record;

/// Parameters: the run's, and the recording rate.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// The evaluate node's parameters.
    pub run: evaluate::Params,
    /// Rate of the stored histories \[Hz\].
    pub rate_hz: f64,
    /// Temporal band of the road's harmonics \[Hz\] (`objectives.band_hz`),
    /// the band the road-PSD figure compares over.
    pub band_hz: [f64; 2],
}

/// Output columns of the history table and their units.
pub const COLUMNS: [(&str, &str); 13] = [
    ("time_s", "s"),
    ("road_m", "m"),
    ("passive_sprung_accel", "m/s²"),
    ("passive_unsprung_accel", "m/s²"),
    ("passive_suspension_deflection", "m"),
    ("passive_tire_deflection", "m"),
    ("semi_active_sprung_accel", "m/s²"),
    ("semi_active_unsprung_accel", "m/s²"),
    ("semi_active_suspension_deflection", "m"),
    ("semi_active_tire_deflection", "m"),
    ("controller_state", "1 (D) .. 4 (A)"),
    ("ks", "N/m"),
    ("cs", "N·s/m"),
];

impl Stage for Record {
    const NAME: &'static str = "record";
    // 2: figures as SVG. 3: whole-number ticks on the state axis. 4: the recording's
    // layout and name (the table is unchanged). 5: running RMS, segment boundaries
    // and designs in the time-history figure; the road-PSD figure (table unchanged).
    const VERSION: u32 = 5;
    const KIND: Kind = Kind::Presentation;
    const ABOUT: &'static str = "time histories of the recorded seeds: Parquet, .rrd, figures";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let seeds = exp.sweep.seed.values();
        for &m in &exp.sweep.mass_kg {
            for c in &exp.sweep.course {
                for &s in exp.outputs.rrd_seeds.iter().filter(|s| seeds.contains(s)) {
                    if dag.find("evaluate", &evaluate::variant(m, c, s)).is_none() {
                        continue;
                    }
                    let p = Params {
                        run: params_of(exp, m, c, s),
                        rate_hz: 100.0,
                        band_hz: exp.objectives.band_hz,
                    };
                    let inputs = evaluate::inputs_of(dag, c, s);
                    dag.add::<Record>(evaluate::variant(m, c, s), &p, inputs)?;
                }
            }
        }
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, progress: Progress) -> Result<Output, NodeError> {
        let (prof, run) = evaluate::simulate(&p.run, inputs, progress)?;
        let (hp, hs) = (&run.passive, &run.semi_active);
        let dt = prof.dt;
        let step = ((1.0 / (p.rate_hz * dt)).round() as usize).max(1);
        let idx: Vec<usize> = (0..hp.sprung_accel.len()).step_by(step).collect();
        let pick = |v: &[f64]| idx.iter().map(|&i| v[i]).collect::<Vec<f64>>();
        let time: Vec<f64> = idx.iter().map(|&i| i as f64 * dt).collect();
        let cs_of = |state: u8| -> f64 {
            // The semi-active damping in force: the design of the state.
            inputs
                .one("selection")
                .ok()
                .and_then(|t| super::common::designs_from(t).ok())
                .map(|d| d[(state.clamp(1, 4) - 1) as usize].cs())
                .unwrap_or(f64::NAN)
        };
        let designs_cs: Vec<f64> = (1..=4u8).map(cs_of).collect();
        let designs: Option<[(f64, f64); 4]> = inputs
            .one("selection")
            .ok()
            .and_then(|t| super::common::designs_from(t).ok())
            .map(|d| std::array::from_fn(|i| (d[i].ks(), d[i].cs())));
        let mut b = Table::builder()
            .with_f64("time_s", time.clone())
            .with_f64("road_m", pick(&prof.elevation));
        for (name, h) in [("passive", hp), ("semi_active", hs)] {
            b = b
                .with_f64(&format!("{name}_sprung_accel"), pick(&h.sprung_accel))
                .with_f64(&format!("{name}_unsprung_accel"), pick(&h.unsprung_accel))
                .with_f64(
                    &format!("{name}_suspension_deflection"),
                    pick(&h.suspension_deflection),
                )
                .with_f64(&format!("{name}_tire_deflection"), pick(&h.tire_deflection));
        }
        let table = b
            .with_i64(
                "controller_state",
                idx.iter().map(|&i| hs.state[i] as i64).collect(),
            )
            .with_f64("ks", pick(&hs.ks))
            .with_f64(
                "cs",
                idx.iter()
                    .map(|&i| designs_cs[(hs.state[i].clamp(1, 4) - 1) as usize])
                    .collect(),
            )
            .build()?;

        let v = &p.run;
        let id = format!("{}kg_{}_s{}", v.mass_kg, v.course, v.seed);
        let mut series = vec![Series::new("road/elevation", pick(&prof.elevation))];
        for (name, h) in [("passive", hp), ("semi_active", hs)] {
            series.push(Series::new(
                format!("{name}/sprung_accel"),
                pick(&h.sprung_accel),
            ));
            series.push(Series::new(
                format!("{name}/unsprung_accel"),
                pick(&h.unsprung_accel),
            ));
            series.push(Series::new(
                format!("{name}/suspension_deflection"),
                pick(&h.suspension_deflection),
            ));
            series.push(Series::new(
                format!("{name}/tire_deflection"),
                pick(&h.tire_deflection),
            ));
        }
        series.push(Series::from_states(
            "semi_active/controller_state",
            idx.iter().map(|&i| hs.state[i]),
        ));
        series.push(Series::new("semi_active/ks", pick(&hs.ks)));
        let rec = Recording {
            application_id: "susplab".into(),
            recording_id: id,
            time_s: time,
            series,
        };
        // One panel per signal with both cars overlaid, the controller beneath, the road last.
        let mut views: Vec<View> = ["sprung_accel", "unsprung_accel", "suspension_deflection"]
            .into_iter()
            .chain(["tire_deflection"])
            .map(|sig| {
                View::new(
                    sig,
                    [format!("passive/{sig}"), format!("semi_active/{sig}")],
                )
            })
            .collect();
        views.push(View::new(
            "controller_state",
            ["semi_active/controller_state"],
        ));
        views.push(View::new("ks", ["semi_active/ks"]));
        views.push(View::new("road", ["road/elevation"]));
        let opts = WriteOptions {
            stepped: vec!["semi_active/controller_state".into()],
            views,
        };
        let title = format!("{}, {} kg, seed {}", v.course, v.mass_kg, v.seed);
        let marks: Vec<SegmentMark> = v
            .segments
            .iter()
            .zip(&prof.segment_starts)
            .enumerate()
            .map(|(i, (seg, &start))| SegmentMark {
                t: start as f64 * dt,
                label: segment_label(i, seg),
            })
            .collect();
        let th = crate::figures::time_history(&title, dt, hp, hs, &marks, designs);
        let band = stages::road::Band::new(p.band_hz[0], p.band_hz[1])?;
        let spectra = v
            .segments
            .iter()
            .enumerate()
            .map(|(i, seg)| segment_spectrum(i, seg, band))
            .collect::<Result<Vec<_>, NodeError>>()?;
        let psd = crate::figures::road_psd(
            &format!("{} road, seed {}", v.course, v.seed),
            &prof,
            &spectra,
        );
        let speeds: Vec<f64> = v.segments.iter().map(|s| s.speed_kmh / 3.6).collect();
        let road = crate::figures::road_profile(
            &format!("{} road, seed {}", v.course, v.seed),
            dt,
            &prof,
            &speeds,
        );
        Ok(Output::table(table)
            .with("run.rrd", Side::Recording(rec, opts))
            .with("timehistory.svg", Side::Bytes(th.into_bytes()))
            .with("road.svg", Side::Bytes(road.into_bytes()))
            .with("roadpsd.svg", Side::Bytes(psd.into_bytes())))
    }

    fn stable_name(variant: &str) -> String {
        format!("timehistory/{variant}.parquet")
    }
    fn side_name(variant: &str, side: &str) -> String {
        match side {
            "run.rrd" => format!("rrd/{variant}.rrd"),
            other => format!("figures/{variant}_{other}"),
        }
    }
}

/// `"<i>: class C, 100 km/h"` (thesis class of `S0`, or `event`), the
/// label of segment `i` (from 0) in the figures.
fn segment_label(i: usize, seg: &SegmentP) -> String {
    let what = if seg.event.is_some() {
        "event".to_string()
    } else {
        format!("class {}", stages::road::RoadClass::of(seg.s0).letter())
    };
    format!("{}: {what}, {} km/h", i + 1, seg.speed_kmh)
}

/// The spectrum segment `i` was synthesised from (`None` for an event).
fn segment_spectrum(
    i: usize,
    seg: &SegmentP,
    band: stages::road::Band,
) -> Result<Option<SegmentSpectrum>, NodeError> {
    use stages::iso8608::{IsoSpectrum, RoadSpectrum, ThesisSpectrum};
    if seg.event.is_some() {
        return Ok(None);
    }
    let spectrum = match seg.iso {
        Some((g, w, b)) => RoadSpectrum::Iso(IsoSpectrum::new(g, w, b[0], b[1])?),
        None => RoadSpectrum::Thesis(ThesisSpectrum::new(seg.s0, band)?),
    };
    let form = match seg.iso {
        Some((g, w, _)) => format!("Gd(n0) = {:.1}e-6 m³, w = {w}", g * 1e6),
        None => format!("S0 = {:.0}e-6 m³", seg.s0 * 1e6),
    };
    Ok(Some(SegmentSpectrum {
        title: format!("Segment {}: {form}, {} km/h", i + 1, seg.speed_kmh),
        speed: seg.speed_kmh / 3.6,
        spectrum,
    }))
}
