//! The thesis' figures, drawn from a stage's own data: Pareto sets
//! (Figs. 3-5..3-7), their overlay (Fig. 3-8), time histories with the
//! controller state (Figs. 4-3..4-11) and road profiles (Appendix D), as
//! SVG (see `plot::Figure::svg`).

use crate::plot::{Figure, PALETTE, Panel, Series, Style};
use crate::stage::NodeError;
use crate::table::Table;
use stages::road::Profile;
use stages::sim::History;

/// Every `step`-th sample, for plotting.
fn thin(v: &[f64], step: usize) -> Vec<f64> {
    v.iter().step_by(step).copied().collect()
}

/// Figs. 4-3..4-11: sprung and unsprung acceleration, suspension and tire
/// deflection, passive and semi-active, and the controller state.
pub fn time_history(title: &str, dt: f64, hp: &History, hs: &History) -> String {
    let step = 1;
    let t: Vec<f64> = (0..hp.sprung_accel.len())
        .step_by(step)
        .map(|i| i as f64 * dt)
        .collect();
    let pair = |title: &str, unit: &str, a: &[f64], b: &[f64]| Panel {
        title: title.into(),
        ylabel: unit.into(),
        series: vec![
            Series {
                label: "passive".into(),
                x: t.clone(),
                y: thin(a, step),
                color: PALETTE[0],
                style: Style::Line,
            },
            Series {
                label: "semi-active".into(),
                x: t.clone(),
                y: thin(b, step),
                color: PALETTE[1],
                style: Style::Line,
            },
        ],
    };
    Figure {
        title: format!("Time history: {title}"),
        xlabel: "Time (s)".into(),
        panels: vec![
            pair(
                "Sprung mass acceleration",
                "Acceleration (m/s²)",
                &hp.sprung_accel,
                &hs.sprung_accel,
            ),
            pair(
                "Unsprung mass acceleration",
                "Acceleration (m/s²)",
                &hp.unsprung_accel,
                &hs.unsprung_accel,
            ),
            pair(
                "Suspension deflection",
                "Deflection (m)",
                &hp.suspension_deflection,
                &hs.suspension_deflection,
            ),
            pair(
                "Tire deflection",
                "Deflection (m)",
                &hp.tire_deflection,
                &hs.tire_deflection,
            ),
            Panel {
                title: "Controller state (1 = D … 4 = A)".into(),
                ylabel: "State".into(),
                series: vec![Series {
                    label: "semi-active".into(),
                    x: t.clone(),
                    y: hs.state.iter().step_by(step).map(|&s| s as f64).collect(),
                    color: PALETTE[1],
                    style: Style::Step,
                }],
            },
        ],
        width: 1100,
        panel_height: 150,
    }
    .svg()
}

/// Appendix D: road elevation against distance.
pub fn road_profile(title: &str, dt: f64, prof: &Profile, speeds: &[f64]) -> String {
    let mut x = Vec::with_capacity(prof.steps());
    let mut pos = 0.0;
    for (i, w) in prof.segment_starts.windows(2).enumerate() {
        let v = speeds.get(i).copied().unwrap_or(1.0);
        for _ in w[0]..w[1] {
            x.push(pos);
            pos += v * dt;
        }
    }
    let step = 1;
    Figure {
        title: format!("Road profile: {title}"),
        xlabel: "Distance (m)".into(),
        panels: vec![Panel {
            title: "Elevation".into(),
            ylabel: "Elevation (m)".into(),
            series: vec![Series {
                label: "road".into(),
                x: thin(&x, step),
                y: thin(&prof.elevation[..x.len()], step),
                color: PALETTE[2],
                style: Style::Line,
            }],
        }],
        width: 1100,
        panel_height: 260,
    }
    .svg()
}

/// Figs. 3-5..3-7 as projections of the GA archive: suspension and tire
/// deflection against ride comfort.
///
/// `picks` are the selected designs `(class, ks, cs)`: each is marked with
/// its class letter at the archive design nearest to it in relative
/// `(ks, cs)` (the selection picks archive designs, so the match is exact
/// for a per-mass pick).
pub fn pareto(title: &str, t: &Table, picks: &[(String, f64, f64)]) -> Result<String, NodeError> {
    let (c, r, h) = (
        t.f64s("comfort_m_s2")?,
        t.f64s("rattle_m")?,
        t.f64s("handling_m")?,
    );
    let (ks, cs) = (t.f64s("ks")?, t.f64s("cs")?);
    let nearest = |k: f64, d: f64| {
        (0..ks.len()).min_by(|&i, &j| {
            let e = |i: usize| ((ks[i] - k) / k).abs() + ((cs[i] - d) / d).abs();
            e(i).total_cmp(&e(j))
        })
    };
    let marks: Vec<(String, usize)> = picks
        .iter()
        .filter_map(|(class, k, d)| nearest(*k, *d).map(|i| (class.clone(), i)))
        .collect();
    let pts = |y: &[f64], label: &str, color| {
        let mut v = vec![Series {
            label: label.into(),
            x: c.to_vec(),
            y: y.to_vec(),
            color,
            style: Style::Points,
        }];
        for (class, i) in &marks {
            v.push(Series {
                label: class.clone(),
                x: vec![c[*i]],
                y: vec![y[*i]],
                color: [0, 0, 0],
                style: Style::Annotated,
            });
        }
        v
    };
    Ok(Figure {
        title: title.into(),
        xlabel: "Comfort: RMS weighted sprung acceleration (m/s²)".into(),
        panels: vec![
            Panel {
                title: "Rattle against comfort (A–D: the designs selected at this mass)".into(),
                ylabel: "RMS suspension deflection (m)".into(),
                series: pts(r, "archive", PALETTE[0]),
            },
            Panel {
                title: "Handling against comfort".into(),
                ylabel: "RMS tire deflection (m)".into(),
                series: pts(h, "archive", PALETTE[1]),
            },
        ],
        width: 900,
        panel_height: 260,
    }
    .svg())
}

/// Fig. 3-8: normalised rattle against normalised comfort for every grid
/// design whose normalised handling is below `below`, one colour per mass.
pub fn overlay(masses: &[String], norms: &[Vec<[f64; 4]>], below: f64) -> String {
    let series = masses
        .iter()
        .zip(norms)
        .enumerate()
        .map(|(i, (m, n))| {
            let inside: Vec<&[f64; 4]> = n.iter().filter(|v| v[2] < below).collect();
            Series {
                label: m.clone(),
                x: inside.iter().map(|v| v[0]).collect(),
                y: inside.iter().map(|v| v[1]).collect(),
                color: PALETTE[i % PALETTE.len()],
                style: Style::Points,
            }
        })
        .collect();
    Figure {
        title: format!("Normalised sets of all masses where handling < {below} (Fig. 3-8)"),
        xlabel: "Normalised comfort (–)".into(),
        panels: vec![Panel {
            title: "Normalised rattle against normalised comfort".into(),
            ylabel: "Normalised rattle (–)".into(),
            series,
        }],
        width: 900,
        panel_height: 420,
    }
    .svg()
}
