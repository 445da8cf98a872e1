//! `thresholds`: Tables 3-7 and 3-8 — the RMS unsprung acceleration of each
//! state's design on roads at the class means (every mass), and the three
//! thresholds per state the controller uses, derived from the model at the
//! class means and at the class bounds (`stages::thresholds`), Appendix
//! C's published values for a faithful replay, or values pinned in the
//! file (`source: given`).

use super::common::{VehicleP, designs_from};
use crate::dag::{DagBuilder, Stage};
use crate::experiment::{Experiment, ThresholdSource};
use crate::published;
use crate::stage::{FieldError, Inputs, Kind, NodeError, Output, Progress};
use crate::table::Table;
use serde::{Deserialize, Serialize};
use stages::road::{Band, RoadClass};
use stages::thresholds::{self, Placement};

/// The stage.
pub struct Thresholds;

/// Where the thresholds come from and where they are derived.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpecP {
    /// `model` or `published`.
    pub source: ThresholdSource,
    /// Boundary placement of the model values.
    pub placement: Placement,
    /// Reference speed \[km/h\].
    pub speed_kmh: f64,
    /// Pinned values for `given` (absent otherwise, so the keys of the
    /// other sources do not move).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub given: Option<[[f64; 3]; 4]>,
}

/// Parameters.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Source, placement and speed.
    pub spec: SpecP,
    /// The vehicle the thresholds are derived for.
    pub vehicle: VehicleP,
    /// Band \[Hz\].
    pub band_hz: [f64; 2],
    /// Masses of Table 3-7 \[kg\].
    pub masses: Vec<f64>,
}

/// Output columns and units.
pub const COLUMNS: [(&str, &str); 8] = [
    ("table", "3-7 or 3-8"),
    ("state", "1 (D) .. 4 (A)"),
    ("mass_kg", "kg"),
    ("road", "class letter (3-7) or boundary (3-8)"),
    ("model_class_mean", "m/s²"),
    ("model_class_bound", "m/s²"),
    ("published", "m/s²"),
    ("used", "m/s²"),
];

impl Stage for Thresholds {
    const NAME: &'static str = "thresholds";
    const VERSION: u32 = 1;
    const KIND: Kind = Kind::Compute;
    const ABOUT: &'static str =
        "Tables 3-7, 3-8: unsprung RMS per state and the controller thresholds";
    const COLUMNS: &'static [(&'static str, &'static str)] = &COLUMNS;
    type Params = Params;

    fn expand(exp: &Experiment, dag: &mut DagBuilder) -> Result<(), FieldError> {
        let t = &exp.thresholds;
        let p = Params {
            spec: SpecP {
                source: t.source,
                placement: t.placement,
                speed_kmh: t.speed_kmh,
                given: t.values,
            },
            vehicle: VehicleP::of(exp, t.mass_kg),
            band_hz: exp.objectives.band_hz,
            masses: exp.sweep.mass_kg.clone(),
        };
        let selection = dag.get("selection", "");
        dag.add::<Thresholds>("", &p, vec![("selection".into(), selection)])?;
        Ok(())
    }

    fn run(p: Params, inputs: &Inputs, _progress: Progress) -> Result<Output, NodeError> {
        let v = p.vehicle.vehicle()?;
        let band = Band::new(p.band_hz[0], p.band_hz[1])?;
        let designs = designs_from(inputs.one("selection")?)?;
        let speed = p.spec.speed_kmh / 3.6;
        let mean = thresholds::derive(&v, &designs, Placement::ClassMean, speed, band);
        let bound = thresholds::derive(&v, &designs, Placement::ClassBound, speed, band);
        let model = if p.spec.placement == Placement::ClassMean {
            mean
        } else {
            bound
        };
        let used = match p.spec.source {
            ThresholdSource::Model => model,
            ThresholdSource::Published => published::APPENDIX_C_THRESHOLDS,
            ThresholdSource::Given => p.spec.given.ok_or_else(|| {
                NodeError::Other("source `given` without values (refused at load)".into())
            })?,
        };
        let mut t = (
            vec![],
            vec![],
            vec![],
            vec![],
            vec![],
            vec![],
            vec![],
            vec![],
        );
        let boundaries = ["C<->D", "B<->C", "A<->B"];
        for s in 0..4 {
            for b in 0..3 {
                t.0.push("3-8".to_string());
                t.1.push((s + 1) as i64);
                t.2.push(v.ms());
                t.3.push(boundaries[b].to_string());
                t.4.push(mean[s][b]);
                t.5.push(bound[s][b]);
                t.6.push(Some(published::TABLE_3_8[s][b]));
                t.7.push(used[s][b]);
            }
        }
        // Table 3-7: unsprung RMS per state, mass and class-mean road.
        for (s, design) in designs.iter().enumerate() {
            for &m in &p.masses {
                let vm = v.with_ms(m)?;
                for class in [RoadClass::D, RoadClass::C, RoadClass::B, RoadClass::A] {
                    let val =
                        thresholds::unsprung_rms(&vm, *design, class.geometric_mean(), speed, band);
                    t.0.push("3-7".to_string());
                    t.1.push((s + 1) as i64);
                    t.2.push(m);
                    t.3.push(class.letter().to_string());
                    t.4.push(val);
                    t.5.push(f64::NAN);
                    t.6.push(published::table_3_7(s + 1, m, class.letter()));
                    t.7.push(f64::NAN);
                }
            }
        }
        let table = Table::builder()
            .with_str("table", t.0)
            .with_i64("state", t.1)
            .with_f64("mass_kg", t.2)
            .with_str("road", t.3)
            .with_f64("model_class_mean", t.4)
            .with_f64("model_class_bound", t.5)
            .with_opt_f64("published", t.6)
            .with_f64("used", t.7)
            .build()?;
        Ok(Output::table(table))
    }
}
