//! The thesis' figures, drawn from a stage's own data: Pareto sets
//! (Figs. 3-5..3-7), their overlay (Fig. 3-8), time histories with the
//! controller state (Figs. 4-3..4-11) and road profiles (Appendix D), as
//! SVG (see `plot::Figure::svg`).

use crate::plot::{Figure, PALETTE, Panel, Series, Style};
use crate::stage::NodeError;
use crate::table::Table;
use stages::iso8608::{self, RoadSpectrum};
use stages::road::Profile;
use stages::signal::{self, running_rms};
use stages::sim::History;

/// Every `step`-th sample, for plotting.
fn thin(v: &[f64], step: usize) -> Vec<f64> {
    v.iter().step_by(step).copied().collect()
}

/// Window of the running RMS drawn under the raw traces \[s\].
pub const RMS_WINDOW_S: f64 = 1.0;

/// Points a running-RMS curve is drawn with: it is smooth over its window,
/// so about one per pixel column is plenty.
const RMS_POINTS: usize = 500;

/// A segment of the course as the time-history figure marks it: its start
/// \[s\] and its label.
pub struct SegmentMark {
    /// Start time \[s\].
    pub t: f64,
    /// Label written beside its boundary line.
    pub label: String,
}

/// The label of the design `(ks, cs)` \[N/m, N·s/m\] of state letter `class`.
pub fn design_label(class: &str, ks: f64, cs: f64) -> String {
    format!("{class}: {:.1} kN/m, {:.2} kN·s/m", ks / 1e3, cs / 1e3)
}

/// Figs. 4-3..4-11: sprung and unsprung acceleration, suspension and tire
/// deflection, passive and semi-active overlaid, each with its running RMS
/// ([`stages::signal::running_rms`], trailing window of [`RMS_WINDOW_S`])
/// beneath so that both stay visible, and the controller state at the
/// bottom. Segment boundaries are vertical lines in every panel, labelled
/// in the first; each controller-state interval wide enough is labelled
/// with its design `(ks, cs)` (`designs[state - 1]`, states 1 = D … 4 = A).
pub fn time_history(
    title: &str,
    dt: f64,
    hp: &History,
    hs: &History,
    segments: &[SegmentMark],
    designs: Option<[(f64, f64); 4]>,
) -> String {
    let n = hp.sprung_accel.len();
    let t: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
    let window = (RMS_WINDOW_S / dt).round().max(1.0) as usize;
    let rms_step = n.div_ceil(RMS_POINTS).max(1);
    let t_rms = thin(&t, rms_step);
    let lines = |labelled: bool| -> Vec<(f64, String)> {
        segments
            .iter()
            .map(|s| {
                (
                    s.t,
                    if labelled {
                        s.label.clone()
                    } else {
                        String::new()
                    },
                )
            })
            .collect()
    };
    let raw = |first: bool, title: &str, unit: &str, a: &[f64], b: &[f64]| Panel {
        title: title.into(),
        ylabel: unit.into(),
        series: vec![
            Series {
                label: "passive".into(),
                x: t.clone(),
                y: a.to_vec(),
                color: PALETTE[0],
                style: Style::Line,
            },
            Series {
                label: "semi-active".into(),
                x: t.clone(),
                y: b.to_vec(),
                color: PALETTE[1],
                style: Style::Line,
            },
        ],
        vlines: lines(first),
        ..Default::default()
    };
    let rms = |title: &str, unit: &str, a: &[f64], b: &[f64]| Panel {
        title: format!("{title}: running RMS, {RMS_WINDOW_S} s trailing window"),
        ylabel: format!("RMS {unit}"),
        series: vec![
            Series {
                label: format!("passive, {RMS_WINDOW_S} s RMS"),
                x: t_rms.clone(),
                y: thin(&running_rms(a, window), rms_step),
                color: PALETTE[0],
                style: Style::Line,
            },
            Series {
                label: format!("semi-active, {RMS_WINDOW_S} s RMS"),
                x: t_rms.clone(),
                y: thin(&running_rms(b, window), rms_step),
                color: PALETTE[1],
                style: Style::Line,
            },
        ],
        vlines: lines(false),
        ..Default::default()
    };
    let signals: [(&str, &str, &[f64], &[f64]); 4] = [
        (
            "Sprung mass acceleration",
            "acceleration (m/s²)",
            &hp.sprung_accel,
            &hs.sprung_accel,
        ),
        (
            "Unsprung mass acceleration",
            "acceleration (m/s²)",
            &hp.unsprung_accel,
            &hs.unsprung_accel,
        ),
        (
            "Suspension deflection",
            "deflection (m)",
            &hp.suspension_deflection,
            &hs.suspension_deflection,
        ),
        (
            "Tire deflection",
            "deflection (m)",
            &hp.tire_deflection,
            &hs.tire_deflection,
        ),
    ];
    let mut panels = vec![];
    for (i, (name, unit, a, b)) in signals.into_iter().enumerate() {
        let mut cap = unit.to_string();
        if let Some(c) = cap.get_mut(0..1) {
            c.make_ascii_uppercase();
        }
        panels.push(raw(i == 0, name, &cap, a, b));
        panels.push(rms(name, unit, a, b));
    }
    // The controller's state intervals, each labelled with its design
    // where the interval is wide enough for the text (the plot area is
    // about `WIDTH - 220` px wide).
    let span = (n as f64 * dt).max(dt);
    let px_per_s = (WIDTH - 220) as f64 / span;
    let mut notes = vec![];
    let mut start = 0usize;
    for i in 1..=hs.state.len() {
        if i < hs.state.len() && hs.state[i] == hs.state[start] {
            continue;
        }
        let s = hs.state[start].clamp(1, 4);
        let letter = ["D", "C", "B", "A"][(s - 1) as usize];
        let width_px = (i - start) as f64 * dt * px_per_s;
        let full = designs.map(|d| {
            let (ks, cs) = d[(s - 1) as usize];
            design_label(letter, ks, cs)
        });
        let text = match full {
            Some(f) if width_px >= 7.0 * f.chars().count() as f64 + 8.0 => Some(f),
            _ if width_px >= 16.0 => Some(letter.to_string()),
            _ => None,
        };
        if let Some(text) = text {
            let mid = (start + i) as f64 * 0.5 * dt;
            notes.push((mid, s as f64 + 0.08, text));
        }
        start = i;
    }
    panels.push(Panel {
        title:
            "Controller state (1 = D … 4 = A), intervals labelled with the design in force (ks, cs)"
                .into(),
        ylabel: "State".into(),
        series: vec![Series {
            label: "semi-active".into(),
            x: t.clone(),
            y: hs.state.iter().map(|&s| s as f64).collect(),
            color: PALETTE[1],
            style: Style::Step,
        }],
        vlines: lines(false),
        notes,
        ..Default::default()
    });
    Figure {
        title: format!("Time history: {title}"),
        xlabel: "Time (s)".into(),
        panels,
        width: WIDTH,
        panel_height: 150,
        ..Default::default()
    }
    .svg()
}

/// Width of the time-history and road figures \[px\].
const WIDTH: usize = 1100;

/// Appendix D: road elevation against distance, segment boundaries marked.
pub fn road_profile(title: &str, dt: f64, prof: &Profile, speeds: &[f64]) -> String {
    let mut x = Vec::with_capacity(prof.steps());
    let mut starts = vec![];
    let mut pos = 0.0;
    for (i, w) in prof.segment_starts.windows(2).enumerate() {
        let v = speeds.get(i).copied().unwrap_or(1.0);
        starts.push((pos, format!("segment {}", i + 1)));
        for _ in w[0]..w[1] {
            x.push(pos);
            pos += v * dt;
        }
    }
    Figure {
        title: format!("Road profile: {title}"),
        xlabel: "Distance (m)".into(),
        panels: vec![Panel {
            title: "Elevation".into(),
            ylabel: "Elevation (m)".into(),
            series: vec![Series {
                label: "road".into(),
                x: x.clone(),
                y: prof.elevation[..x.len()].to_vec(),
                color: PALETTE[2],
                style: Style::Line,
            }],
            vlines: starts,
            ..Default::default()
        }],
        width: WIDTH,
        panel_height: 260,
        ..Default::default()
    }
    .svg()
}

/// One random segment of a course as the road-PSD figure shows it.
pub struct SegmentSpectrum {
    /// Panel title (number, speed, classes).
    pub title: String,
    /// Speed \[m/s\].
    pub speed: f64,
    /// The spectrum it was synthesised from.
    pub spectrum: RoadSpectrum,
}

/// Welch bins averaged per decade of `n` in the road-PSD figure.
pub const PSD_BINS_PER_DECADE: f64 = 30.0;

/// Appendix D: per random segment, the spatial PSD of the synthesised
/// elevation ([`stages::signal::spatial_welch`], Hann windows of the
/// largest power of two up to a quarter of the segment, 50 % overlap, then
/// averaged in [`PSD_BINS_PER_DECADE`] log-spaced bins per decade), the
/// spectrum it was drawn from, and the ISO 8608 line
/// `Gd(n) = Gd(n0) (n/n0)^-2` of the segment's ISO class (`Gd(n0)` its
/// geometric mean, [`iso8608::iso_geometric_mean`]), over the spatial band
/// the segment carries. `segs[i]` is `None` for an event segment (no PSD).
pub fn road_psd(title: &str, prof: &Profile, segs: &[Option<SegmentSpectrum>]) -> String {
    let dt = prof.dt;
    let mut panels = vec![];
    for (i, seg) in segs.iter().enumerate() {
        let (Some(seg), Some(w)) = (seg, prof.segment_starts.get(i..i + 2)) else {
            continue;
        };
        let x = &prof.elevation[w[0]..w[1]];
        let nper = (x.len() / 4).max(4);
        let nper = 1usize << (usize::BITS - 1 - nper.leading_zeros());
        let (n, gd) = signal::spatial_welch(x, dt, seg.speed, nper);
        let (lo, hi) = seg.spectrum.spatial_band(seg.speed);
        let inside: (Vec<f64>, Vec<f64>) = n
            .iter()
            .zip(&gd)
            .filter(|(a, _)| **a >= lo && **a <= hi)
            .map(|(a, b)| (*a, *b))
            .unzip();
        let binned = signal::log_bin_mean(&inside.0, &inside.1, PSD_BINS_PER_DECADE);
        if binned.is_empty() {
            continue;
        }
        let nb: Vec<f64> = binned.iter().map(|p| p.0).collect();
        let target: Vec<f64> = nb.iter().map(|&v| seg.spectrum.spatial_psd(v)).collect();
        let class = iso8608::iso_class_of(iso8608::gd_n0_from_s0(
            match seg.spectrum {
                RoadSpectrum::Thesis(t) => t.s0(),
                RoadSpectrum::Iso(s) => iso8608::s0_from_gd_n0(s.gd_n0(), 2.0),
            },
            2.0,
        ));
        let g0 = iso8608::iso_geometric_mean(class);
        let ends = [nb[0], nb[nb.len() - 1]];
        panels.push(Panel {
            title: format!(
                "{}; ISO 8608 class {}: Gd(n) = {:.0}e-6 m³ (n/{})^-2",
                seg.title,
                class.letter(),
                g0 * 1e6,
                iso8608::N0
            ),
            ylabel: "Gd (m³)".into(),
            series: vec![
                Series {
                    label: "Welch estimate".into(),
                    x: nb.clone(),
                    y: binned.iter().map(|p| p.1).collect(),
                    color: PALETTE[0],
                    style: Style::Line,
                },
                Series {
                    label: "target spectrum".into(),
                    x: nb.clone(),
                    y: target,
                    color: PALETTE[1],
                    style: Style::Line,
                },
                Series {
                    label: format!("ISO 8608 class {}", class.letter()),
                    x: ends.to_vec(),
                    y: ends
                        .iter()
                        .map(|&v| g0 * (v / iso8608::N0).powi(-2))
                        .collect(),
                    color: [90, 90, 90],
                    style: Style::Line,
                },
            ],
            log_y: true,
            ..Default::default()
        });
    }
    Figure {
        title: format!("Road PSD: {title}"),
        xlabel: "Spatial frequency n (cycles/m)".into(),
        panels,
        width: WIDTH,
        panel_height: 220,
        log_x: true,
        ..Default::default()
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
                ..Default::default()
            },
            Panel {
                title: "Handling against comfort".into(),
                ylabel: "RMS tire deflection (m)".into(),
                series: pts(h, "archive", PALETTE[1]),
                ..Default::default()
            },
        ],
        width: 900,
        panel_height: 260,
        ..Default::default()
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
            ..Default::default()
        }],
        width: 900,
        panel_height: 420,
        ..Default::default()
    }
    .svg()
}

/// Names of the three Tables 4-x metrics in the improvement figure.
const METRIC_TITLES: [(&str, &str); 3] = [
    (
        "sprung_accel_rms",
        "Ride comfort: RMS sprung mass acceleration",
    ),
    (
        "suspension_deflection_rms",
        "Rattle space: RMS suspension deflection",
    ),
    ("tire_deflection_rms", "Road holding: RMS tire deflection"),
];

/// Tables 4-4..4-30 of `course` as a figure: per metric, the semi-active
/// car's improvement over the passive one \[%\] per part of the course and
/// mass, the Monte Carlo mean (a dot) with its 95 % interval (a bar), and
/// the thesis' published value beside it (a cross, "thesis (published)")
/// where the table carries one. `t` is the `tables` stage's table; `None`
/// when it holds no improvement of `course`.
pub fn improvements(course: &str, t: &Table) -> Result<Option<String>, NodeError> {
    let (co, mass, part, susp, metric) = (
        t.strs("course")?,
        t.f64s("mass_kg")?,
        t.strs("part")?,
        t.strs("suspension")?,
        t.strs("metric")?,
    );
    let (imp, lo, hi, publ) = (
        t.opt_f64s("improvement_pct")?,
        t.opt_f64s("improvement_ci95_low")?,
        t.opt_f64s("improvement_ci95_high")?,
        t.opt_f64s("published_improvement_pct")?,
    );
    let rows: Vec<usize> = (0..t.num_rows())
        .filter(|&i| co[i] == course && susp[i] == "semi_active" && imp[i].is_some())
        .collect();
    if rows.is_empty() {
        return Ok(None);
    }
    // Parts in course order (segment_1, segment_2, ..., whole last).
    let mut parts: Vec<&str> = vec![];
    for &i in &rows {
        if !parts.contains(&part[i].as_str()) {
            parts.push(&part[i]);
        }
    }
    parts.sort_by_key(|p| {
        p.strip_prefix("segment_")
            .and_then(|n| n.parse::<usize>().ok())
            .unwrap_or(usize::MAX)
    });
    let mut masses: Vec<f64> = vec![];
    for &i in &rows {
        if !masses.contains(&mass[i]) {
            masses.push(mass[i]);
        }
    }
    masses.sort_by(f64::total_cmp);
    let nm = masses.len() as f64;
    let offset = |mi: usize| (mi as f64 - (nm - 1.0) / 2.0) * 0.6 / nm.max(1.0);
    let mut panels = vec![];
    for (name, title) in METRIC_TITLES {
        let mut series = vec![];
        let mut published = (vec![], vec![]);
        for (mi, &m) in masses.iter().enumerate() {
            let color = PALETTE[mi % PALETTE.len()];
            let mut dots = (vec![], vec![]);
            for &i in rows.iter().filter(|&&i| metric[i] == name && mass[i] == m) {
                let Some(k) = parts.iter().position(|p| *p == part[i]) else {
                    continue;
                };
                let x = 1.0 + k as f64 + offset(mi);
                let y = imp[i].unwrap_or(f64::NAN);
                dots.0.push(x - 0.03);
                dots.1.push(y);
                if let (Some(a), Some(b)) = (lo[i], hi[i]) {
                    series.push(Series {
                        label: String::new(),
                        x: vec![x - 0.03, x - 0.03],
                        y: vec![a, b],
                        color,
                        style: Style::Line,
                    });
                }
                if let Some(v) = publ[i] {
                    published.0.push(x + 0.05);
                    published.1.push(v);
                }
            }
            series.push(Series {
                label: format!("{m} kg, 95 % interval"),
                x: dots.0,
                y: dots.1,
                color,
                style: Style::Markers,
            });
        }
        if !published.0.is_empty() {
            series.push(Series {
                label: "thesis (published)".into(),
                x: published.0,
                y: published.1,
                color: [0, 0, 0],
                style: Style::Cross,
            });
        }
        panels.push(Panel {
            title: format!("{title} (dots: mean over the seeds, bars: 95 % interval)"),
            ylabel: "Improvement (%)".into(),
            series,
            legend: true,
            ..Default::default()
        });
    }
    let xticks = parts
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let label = match p.strip_prefix("segment_") {
                Some(n) => format!("segment {n}"),
                None => (*p).to_string(),
            };
            (1.0 + k as f64, label)
        })
        .collect();
    Ok(Some(
        Figure {
            title: format!("Semi-active against passive, {course}: Monte Carlo improvement"),
            xlabel: "Part of the course".into(),
            panels,
            width: 1000,
            panel_height: 240,
            xticks,
            ..Default::default()
        }
        .svg(),
    ))
}

/// Largest number of cells along each axis of a drawn objective map: the
/// grid is sampled every `ceil(n / MAP_CELLS)`-th value per axis.
pub const MAP_CELLS: usize = 70;

/// Cells (ks, cs) of the lattice on which the objective maps thin the
/// archive's dots: about 4 × 8 pixels per cell at the figure's size.
pub const DOT_LATTICE: (f64, f64) = (100.0, 30.0);

/// Bands of equal width between an objective's minimum and maximum in the
/// maps.
pub const MAP_LEVELS: usize = 12;

/// Figs. 3-5..3-7 as maps: each objective (comfort, rattle, handling) over
/// `(ks, cs)` from the reference grid `grid` (filled bands, colour bar
/// beside), the GA archive's non-dominated designs `archive` (white dots)
/// and the selected designs `picks` `(class, ks, cs)` marked with their
/// letters. `ks` is drawn in kN/m, `cs` in kN·s/m.
pub fn objective_maps(
    title: &str,
    grid: &Table,
    archive: &Table,
    picks: &[(String, f64, f64)],
) -> Result<String, NodeError> {
    let (gk, gc) = (grid.f64s("ks")?, grid.f64s("cs")?);
    let axis = |v: &[f64]| {
        let mut u: Vec<f64> = v.to_vec();
        u.sort_by(f64::total_cmp);
        u.dedup();
        u
    };
    let (uk, uc) = (axis(gk), axis(gc));
    let stride = |n: usize| n.div_ceil(MAP_CELLS).max(1);
    let (sk, sc) = (stride(uk.len()), stride(uc.len()));
    let xs: Vec<f64> = uk.iter().step_by(sk).copied().collect();
    let ys: Vec<f64> = uc.iter().step_by(sc).copied().collect();
    let find = |u: &[f64], v: f64| u.binary_search_by(|p| p.total_cmp(&v)).ok();
    let (ak, ac) = (archive.f64s("ks")?, archive.f64s("cs")?);
    // The archive's designs, one dot per cell of a DOT_LATTICE over the box:
    // a 10,000-design archive would otherwise be most of the file, and dots
    // closer than a pixel or two are one dot to the eye.
    let (klo, khi) = (uk[0], uk[uk.len() - 1]);
    let (clo, chi) = (uc[0], uc[uc.len() - 1]);
    let mut seen = std::collections::HashSet::new();
    let (dk, dc): (Vec<f64>, Vec<f64>) = ak
        .iter()
        .zip(ac)
        .filter(|&(&k, &c)| {
            let cell = |v: f64, lo: f64, hi: f64, n: f64| {
                ((v - lo) / (hi - lo).max(f64::MIN_POSITIVE) * n).floor() as i64
            };
            seen.insert((
                cell(k, klo, khi, DOT_LATTICE.0),
                cell(c, clo, chi, DOT_LATTICE.1),
            ))
        })
        .map(|(k, c)| (k / 1e3, c / 1e3))
        .unzip();
    let names = [
        (
            "comfort_m_s2",
            "Comfort: RMS weighted sprung acceleration",
            "m/s²",
        ),
        ("rattle_m", "Rattle: RMS suspension deflection", "m"),
        ("handling_m", "Handling: RMS tire deflection", "m"),
    ];
    let mut panels = vec![];
    for (col, what, unit) in names {
        let v = grid.f64s(col)?;
        let mut values = vec![f64::NAN; xs.len() * ys.len()];
        for i in 0..v.len() {
            let (Some(ik), Some(ic)) = (find(&uk, gk[i]), find(&uc, gc[i])) else {
                continue;
            };
            if ik % sk == 0 && ic % sc == 0 {
                values[(ic / sc) * xs.len() + ik / sk] = v[i];
            }
        }
        let mut series = vec![Series {
            label: String::new(),
            x: dk.clone(),
            y: dc.clone(),
            color: [255, 255, 255],
            style: Style::Points,
        }];
        for (class, k, c) in picks {
            series.push(Series {
                label: class.clone(),
                x: vec![k / 1e3],
                y: vec![c / 1e3],
                color: [215, 25, 28],
                style: Style::Annotated,
            });
        }
        panels.push(Panel {
            title: format!("{what} ({unit})"),
            ylabel: "cs (kN·s/m)".into(),
            series,
            map: Some(crate::plot::Heat {
                xs: xs.iter().map(|k| k / 1e3).collect(),
                ys: ys.iter().map(|c| c / 1e3).collect(),
                values,
                levels: MAP_LEVELS,
                label: unit.into(),
            }),
            ..Default::default()
        });
    }
    Ok(Figure {
        title: title.into(),
        xlabel: "ks (kN/m)".into(),
        panels,
        width: 900,
        panel_height: 300,
        ..Default::default()
    }
    .svg())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::svg_tests::well_formed_text;

    fn assert_text(svg: &str, want: &[&str]) {
        let text = well_formed_text(svg).unwrap();
        for w in want {
            assert!(text.contains(w), "{w:?} missing from the SVG text");
        }
    }

    fn history(n: usize, gain: f64) -> History {
        let s =
            |f: f64| -> Vec<f64> { (0..n).map(|i| gain * (f * i as f64 * 1e-3).sin()).collect() };
        History {
            dt: 1e-3,
            sprung_accel: s(7.0),
            unsprung_accel: s(60.0),
            suspension_deflection: s(3.0).iter().map(|v| v * 0.01).collect(),
            tire_deflection: s(40.0).iter().map(|v| v * 0.003).collect(),
            state: (0..n).map(|i| if i < n / 2 { 2 } else { 4 }).collect(),
            ks: vec![26_400.0; n],
        }
    }

    /// 60 s at 1 kHz: the figure parses, carries its axis labels, the
    /// running RMS' window in the legend, the segment labels and the
    /// designs of the state intervals as text, and stays under 400 kB.
    #[test]
    fn time_history_marks_rms_segments_and_designs() {
        let n = 60_000;
        let marks = [
            SegmentMark {
                t: 0.0,
                label: "1: class A, 100 km/h".into(),
            },
            SegmentMark {
                t: 30.0,
                label: "2: class D, 100 km/h".into(),
            },
        ];
        let designs = [
            (20_000.0, 1_600.0),
            (24_000.0, 2_200.0),
            (28_000.0, 3_000.0),
            (34_000.0, 4_400.0),
        ];
        let svg = time_history(
            "test",
            1e-3,
            &history(n, 1.0),
            &history(n, 0.8),
            &marks,
            Some(designs),
        );
        assert_text(
            &svg,
            &[
                "Time (s)",
                "Acceleration (m/s²)",
                "RMS deflection (m)",
                "passive, 1 s RMS",
                "semi-active, 1 s RMS",
                "1 s trailing window",
                "1: class A, 100 km/h",
                "2: class D, 100 km/h",
                &design_label("C", 24_000.0, 2_200.0),
                &design_label("A", 34_000.0, 4_400.0),
                "Controller state",
            ],
        );
        assert!(svg.len() < 400_000, "{} bytes", svg.len());
    }

    /// A two-segment road: one panel per segment with the Welch estimate,
    /// the target and the ISO 8608 class line, decades as tick labels.
    #[test]
    fn road_psd_shows_the_iso_line() {
        use stages::road::{Band, Course, Segment, synthesize};
        let c = Course {
            segments: vec![
                Segment::new(16e-6, 72.0, 60.0).unwrap(),
                Segment::new(256e-6, 72.0, 60.0).unwrap(),
            ],
        };
        let prof = synthesize(&c, 5e-3, Band::THESIS, 3).unwrap();
        let spec = |s0: f64| {
            Some(SegmentSpectrum {
                title: format!("S0 = {s0}"),
                speed: 20.0,
                spectrum: RoadSpectrum::Thesis(
                    iso8608::ThesisSpectrum::new(s0, Band::THESIS).unwrap(),
                ),
            })
        };
        let svg = road_psd("test", &prof, &[spec(16e-6), spec(256e-6)]);
        assert_text(
            &svg,
            &[
                "Spatial frequency n (cycles/m)",
                "Gd (m³)",
                "Welch estimate",
                "target spectrum",
                "ISO 8608 class B",
                "ISO 8608 class D",
                "10⁻",
            ],
        );
        assert!(svg.len() < 100_000, "{} bytes", svg.len());
    }

    /// Improvements with intervals and the published column labelled.
    #[test]
    fn improvements_carry_the_published_values() {
        let parts = ["segment_1", "whole"];
        let metrics = [
            "sprung_accel_rms",
            "suspension_deflection_rms",
            "tire_deflection_rms",
        ];
        let mut rows: (Vec<String>, Vec<String>, Vec<f64>) = (vec![], vec![], vec![]);
        for p in parts {
            for m in metrics {
                rows.0.push(p.into());
                rows.1.push(m.into());
                rows.2.push(5.0);
            }
        }
        let n = rows.0.len();
        let t = Table::builder()
            .with_str("course", vec!["course1".to_string(); n])
            .with_f64("mass_kg", vec![504.5; n])
            .with_str("part", rows.0)
            .with_str("suspension", vec!["semi_active".to_string(); n])
            .with_str("metric", rows.1)
            .with_opt_f64("improvement_pct", rows.2.iter().map(|v| Some(*v)).collect())
            .with_opt_f64("improvement_ci95_low", vec![Some(2.0); n])
            .with_opt_f64("improvement_ci95_high", vec![Some(8.0); n])
            .with_opt_f64("published_improvement_pct", vec![Some(6.5); n])
            .build()
            .unwrap();
        let svg = improvements("course1", &t).unwrap().unwrap();
        assert_text(
            &svg,
            &[
                "Improvement (%)",
                "thesis (published)",
                "504.5 kg, 95 % interval",
                "segment 1",
                "whole",
                "Road holding",
            ],
        );
        assert!(improvements("course2", &t).unwrap().is_none());
    }

    /// A 30 × 30 grid: the maps parse, carry their axes and the letters,
    /// and draw far fewer rectangles than cells.
    #[test]
    fn objective_maps_mark_the_designs() {
        let mut g: (Vec<f64>, Vec<f64>) = (vec![], vec![]);
        for i in 0..30 {
            for j in 0..30 {
                g.0.push(17_600.0 + 600.0 * i as f64);
                g.1.push(1_500.0 + 100.0 * j as f64);
            }
        }
        let f = |a: f64, b: f64| a / 1e4 + b / 1e3;
        let grid = Table::builder()
            .with_f64("ks", g.0.clone())
            .with_f64("cs", g.1.clone())
            .with_f64(
                "comfort_m_s2",
                g.0.iter().zip(&g.1).map(|(a, b)| f(*a, *b)).collect(),
            )
            .with_f64("rattle_m", g.1.iter().map(|b| 0.05 - b * 1e-5).collect())
            .with_f64("handling_m", g.0.iter().map(|a| a * 1e-7).collect())
            .build()
            .unwrap();
        let archive = Table::builder()
            .with_f64("ks", vec![20_000.0, 30_000.0])
            .with_f64("cs", vec![2_000.0, 3_000.0])
            .build()
            .unwrap();
        let picks = [
            ("A".to_string(), 30_000.0, 3_000.0),
            ("D".to_string(), 20_000.0, 2_000.0),
        ];
        let svg = objective_maps("maps", &grid, &archive, &picks).unwrap();
        assert_text(
            &svg,
            &["ks (kN/m)", "cs (kN·s/m)", "A", "D", "m/s²", "Handling"],
        );
        let rects = svg.matches("<rect").count();
        assert!(rects < 3 * 30 * 30 / 2, "{rects} rectangles");
    }
}
