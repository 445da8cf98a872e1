//! Figures as SVG: stacked line, step or scatter panels with axes, ticks,
//! titles and legends, drawn with plotters' SVG backend. Text is SVG text
//! (no font files), and dense series are reduced to what the pixels can
//! show (min/max decimation for lines, one point per cell of
//! [`POINT_CELL_PX`] pixels for scatters). A panel whose values are all
//! whole numbers (a controller state) gets whole-number ticks.

/// Side of the pixel cell a scatter keeps one point of: the dots have a
/// radius of 2 px, so a 3 px grid draws the same picture as every point.
pub const POINT_CELL_PX: usize = 3;

use std::fmt::Write;

/// An RGB colour.
pub type Rgb = [u8; 3];

/// Series colours: passive, semi-active, and more.
pub const PALETTE: [Rgb; 6] = [
    [31, 119, 180],
    [214, 39, 40],
    [44, 160, 44],
    [148, 103, 189],
    [255, 127, 14],
    [23, 190, 207],
];

/// How a series is drawn.
#[derive(Clone, Copy, PartialEq)]
pub enum Style {
    /// Crosses (a few points, told apart from [`Style::Markers`]).
    Cross,
    /// Connected line.
    Line,
    /// Step line (held until the next sample).
    Step,
    /// Dots.
    Points,
    /// Large markers (a few points).
    Markers,
    /// Large markers, each with the series label written beside it (no
    /// legend entry): for a few named points that a legend could not tell
    /// apart.
    Annotated,
}

/// One series of a panel.
pub struct Series {
    /// Legend label.
    pub label: String,
    /// x values.
    pub x: Vec<f64>,
    /// y values.
    pub y: Vec<f64>,
    /// Colour.
    pub color: Rgb,
    /// Style.
    pub style: Style,
}

/// One panel: axes with a title and y label, several series.
#[derive(Default)]
pub struct Panel {
    /// Title above the panel.
    pub title: String,
    /// y-axis label.
    pub ylabel: String,
    /// The series.
    pub series: Vec<Series>,
    /// Vertical lines across the panel at these x, each with its label
    /// (empty: none) written at the top beside it (segment boundaries).
    pub vlines: Vec<(f64, String)>,
    /// Text centred above the point `(x, y)` in data coordinates (the
    /// design of a controller-state interval).
    pub notes: Vec<(f64, f64, String)>,
    /// A logarithmic y axis: values `<= 0` are not drawn, ticks at the
    /// powers of ten.
    pub log_y: bool,
    /// A legend even for a single labelled series.
    pub legend: bool,
    /// A filled map beneath the series, with its colour bar in the legend
    /// margin.
    pub map: Option<Heat>,
}

/// A scalar field on a rectangular grid, drawn as filled bands of
/// [`Heat::levels`] equal steps between its minimum and maximum (one
/// rectangle per run of equal band along a row, so a smooth field costs a
/// few rectangles per row).
pub struct Heat {
    /// Cell centres along x, ascending.
    pub xs: Vec<f64>,
    /// Cell centres along y, ascending.
    pub ys: Vec<f64>,
    /// Values, row-major: `values[iy * xs.len() + ix]`.
    pub values: Vec<f64>,
    /// Number of bands.
    pub levels: usize,
    /// Label of the colour bar (quantity and unit).
    pub label: String,
}

/// Viridis at `t` in `[0, 1]`, linear between five of its colours.
pub fn viridis(t: f64) -> Rgb {
    const STOPS: [Rgb; 5] = [
        [68, 1, 84],
        [59, 82, 139],
        [33, 145, 140],
        [94, 201, 98],
        [253, 231, 37],
    ];
    let t = t.clamp(0.0, 1.0) * 4.0;
    let i = (t.floor() as usize).min(3);
    let f = t - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    std::array::from_fn(|k| (a[k] as f64 + f * (b[k] as f64 - a[k] as f64)).round() as u8)
}

impl Heat {
    /// The value range `(lo, hi)` of the finite values.
    fn range(&self) -> (f64, f64) {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for &v in self.values.iter().filter(|v| v.is_finite()) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        (lo, hi)
    }

    /// The band of `v` in `0..levels`.
    fn band(&self, v: f64, (lo, hi): (f64, f64)) -> usize {
        let n = self.levels.max(1);
        let t = ((v - lo) / (hi - lo).max(f64::MIN_POSITIVE)) * n as f64;
        (t.floor().max(0.0) as usize).min(n - 1)
    }

    /// Colour of band `b`.
    fn color(&self, b: usize) -> Rgb {
        let n = self.levels.max(2);
        viridis(b as f64 / (n - 1) as f64)
    }

    /// Cell edges along an axis of centres `c`: midpoints, the ends
    /// extended by half a cell.
    fn edges(c: &[f64]) -> Vec<f64> {
        let n = c.len();
        let mut e = Vec::with_capacity(n + 1);
        if n == 0 {
            return e;
        }
        let half = |i: usize| if n > 1 { 0.5 * (c[i + 1] - c[i]) } else { 0.5 };
        e.push(c[0] - half(0));
        for i in 0..n - 1 {
            e.push(0.5 * (c[i] + c[i + 1]));
        }
        e.push(c[n - 1] + half(n.saturating_sub(2)));
        e
    }

    /// The rectangles `([x0, y0], [x1, y1], band)`, grouped by band.
    fn runs(&self) -> Vec<([f64; 2], [f64; 2], usize)> {
        let (nx, ny) = (self.xs.len(), self.ys.len());
        let (ex, ey) = (Self::edges(&self.xs), Self::edges(&self.ys));
        let range = self.range();
        let mut out = vec![];
        for iy in 0..ny {
            let mut ix = 0;
            while ix < nx {
                let v = self.values[iy * nx + ix];
                if !v.is_finite() {
                    ix += 1;
                    continue;
                }
                let b = self.band(v, range);
                let start = ix;
                while ix < nx && {
                    let w = self.values[iy * nx + ix];
                    w.is_finite() && self.band(w, range) == b
                } {
                    ix += 1;
                }
                out.push(([ex[start], ey[iy]], [ex[ix], ey[iy + 1]], b));
            }
        }
        out.sort_by_key(|r| r.2);
        out
    }
}

/// A figure of stacked panels sharing an x label.
#[derive(Default)]
pub struct Figure {
    /// Title.
    pub title: String,
    /// x-axis label.
    pub xlabel: String,
    /// Panels, top to bottom.
    pub panels: Vec<Panel>,
    /// Width in pixels.
    pub width: usize,
    /// Height of each panel in pixels.
    pub panel_height: usize,
    /// A logarithmic x axis (as [`Panel::log_y`]).
    pub log_x: bool,
    /// Named x ticks `(x, label)`: when given, the x axis is categorical
    /// and only these ticks are labelled.
    pub xticks: Vec<(f64, String)>,
}

/// `log10 v` on a log axis (not drawn, NaN, for `v <= 0`), else `v`.
fn axis_value(v: f64, log: bool) -> f64 {
    match (log, v > 0.0) {
        (false, _) => v,
        (true, true) => v.log10(),
        (true, false) => f64::NAN,
    }
}

/// The tick label of a log axis at `v = log10(value)`: `10` with a
/// superscript exponent at whole decades, nothing between them.
fn decade_label(v: f64) -> String {
    let k = v.round();
    if (v - k).abs() > 1e-9 {
        return String::new();
    }
    let sup: String = format!("{}", k as i64)
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            d => ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹']
                [d.to_digit(10).unwrap_or(0) as usize],
        })
        .collect();
    format!("10{sup}")
}

/// Min/max decimation of a line to `cols` columns over `[x0, x1]`: every
/// column keeps its lowest and highest sample in time order, so the drawn
/// envelope is the one of the full series at that width (the line between
/// neighbouring columns joins their extremes, within one pixel of the
/// original's path).
pub fn minmax_decimate(x: &[f64], y: &[f64], x0: f64, x1: f64, cols: usize) -> Vec<(f64, f64)> {
    let n = x.len().min(y.len());
    if n <= 2 * cols.max(1) {
        return (0..n).map(|i| (x[i], y[i])).collect();
    }
    let span = (x1 - x0).max(f64::MIN_POSITIVE);
    let col = |v: f64| (((v - x0) / span) * cols as f64).floor() as i64;
    let mut out = Vec::with_capacity(2 * cols);
    let mut i = 0;
    while i < n {
        let c = col(x[i]);
        let (mut lo, mut hi) = (i, i);
        while i < n && col(x[i]) == c {
            if y[i] < y[lo] {
                lo = i;
            }
            if y[i] > y[hi] {
                hi = i;
            }
            i += 1;
        }
        let (a, b) = (lo.min(hi), lo.max(hi));
        out.push((x[a], y[a]));
        if b != a {
            out.push((x[b], y[b]));
        }
    }
    out
}

/// A step series as corner points, keeping only the samples where the value
/// changes (and the last one).
fn step_corners(x: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    let n = x.len().min(y.len());
    let mut out = Vec::new();
    for i in 0..n {
        if i == 0 || y[i] != y[i - 1] {
            if i > 0 {
                out.push((x[i], y[i - 1]));
            }
            out.push((x[i], y[i]));
        }
    }
    if n > 1 {
        out.push((x[n - 1], y[n - 1]));
    }
    out
}

/// Points reduced to one per pixel cell of a `cols × rows` raster over the
/// given ranges: a dense scatter draws the same, at a fraction of the size.
fn pixel_points(
    x: &[f64],
    y: &[f64],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    cols: usize,
    rows: usize,
) -> Vec<(f64, f64)> {
    let mut seen = std::collections::HashSet::new();
    let (sx, sy) = ((x1 - x0).max(1e-300), (y1 - y0).max(1e-300));
    x.iter()
        .zip(y)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .filter(|(a, b)| {
            let c = (((*a - x0) / sx) * cols as f64) as i64;
            let r = (((*b - y0) / sy) * rows as f64) as i64;
            seen.insert((c, r))
        })
        .map(|(a, b)| (*a, *b))
        .collect()
}

/// Whether a series has a legend entry: a label, and not one written
/// beside its points.
fn in_legend(s: &Series) -> bool {
    !s.label.is_empty() && s.style != Style::Annotated
}

/// The range of the finite values, padded by 4 % and never empty.
fn padded_range<'a>(vals: impl Iterator<Item = &'a f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo {
        0.04 * (hi - lo)
    } else {
        lo.abs().max(1.0) * 0.05
    };
    (lo - pad, hi + pad)
}

/// Runs of `<circle>` elements that share their style, as one `<g>` holding
/// the style and bare circles (`cx`, `cy`, `r`): a third of the bytes for a
/// scatter. plotters writes one element per line, `cx`, `cy`, `r` first.
fn group_circles(svg: &str) -> String {
    let mut out = String::with_capacity(svg.len());
    let mut open: Option<&str> = None;
    for line in svg.lines() {
        let parsed = line
            .strip_prefix("<circle ")
            .and_then(|rest| rest.strip_suffix("/>"))
            .and_then(|body| {
                let mut it = body.splitn(4, ' ');
                let (a, b, c, style) = (it.next()?, it.next()?, it.next()?, it.next()?);
                (a.starts_with("cx=") && b.starts_with("cy=") && c.starts_with("r="))
                    .then_some(((a, b, c), style))
            });
        match parsed {
            Some(((a, b, c), style)) => {
                if open != Some(style) {
                    if open.is_some() {
                        out.push_str("</g>\n");
                    }
                    let _ = writeln!(out, "<g {style}>");
                    open = Some(style);
                }
                let _ = writeln!(out, "<circle {a} {b} {c}/>");
            }
            None => {
                if open.take().is_some() {
                    out.push_str("</g>\n");
                }
                out.push_str(line);
                out.push('\n');
            }
        }
    }
    if open.is_some() {
        out.push_str("</g>\n");
    }
    out
}

/// The `[lo - 0.5, hi + 0.5]` range of a panel whose finite values are all
/// whole numbers (at least one), or `None`.
fn integral_range<'a>(vals: impl Iterator<Item = &'a f64>) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &v in vals.filter(|v| v.is_finite()) {
        if v.fract() != 0.0 {
            return None;
        }
        lo = lo.min(v);
        hi = hi.max(v);
    }
    (lo.is_finite() && hi - lo <= 20.0).then_some((lo - 0.5, hi + 0.5))
}

/// Tick labels with as many decimals as the tick step needs, for an axis
/// spanning `span` with about `ticks` labels: the step plotters picks is
/// the 1-2-5 value at or above `span / ticks`.
fn tick_label(v: f64, span: f64, ticks: usize) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if span.abs() < 1e-4 || v.abs() >= 1e5 {
        return format!("{v:.2e}");
    }
    let raw = span.abs().max(1e-300) / ticks.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw * (1.0 - 1e-9))
        .unwrap_or(10.0 * mag);
    let decimals = (-step.log10().floor()).clamp(0.0, 6.0) as usize;
    let text = format!("{v:.decimals$}");
    // A tick at zero that arithmetic left at -1e-17 reads 0, not -0.0.
    if text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        "0".into()
    } else {
        text
    }
}

impl Figure {
    /// The figure as SVG with real text: titles, axis labels with their
    /// units and legends are `<text>` elements. Lines are min/max-decimated
    /// to the panel's pixel width and scatters reduced to one point per
    /// pixel, so files stay small however long the series are. The second
    /// and later series are drawn semi-transparent so overlaid traces both
    /// stay visible. Log axes plot `log10` of the values with ticks at the
    /// powers of ten.
    pub fn svg(&self) -> String {
        use plotters::prelude::*;
        use plotters::style::text_anchor::{HPos, Pos, VPos};
        let title_h = 36u32;
        let xlab_h = 26u32;
        let n = self.panels.len().max(1) as u32;
        let ph = self.panel_height as u32;
        let (w, h) = (self.width as u32, title_h + n * ph + xlab_h);
        // The series in axis coordinates (log10 on a log axis).
        let data: Vec<Vec<(Vec<f64>, Vec<f64>)>> = self
            .panels
            .iter()
            .map(|p| {
                p.series
                    .iter()
                    .map(|s| {
                        (
                            s.x.iter().map(|v| axis_value(*v, self.log_x)).collect(),
                            s.y.iter().map(|v| axis_value(*v, p.log_y)).collect(),
                        )
                    })
                    .collect()
            })
            .collect();
        let map_x: Vec<f64> = self
            .panels
            .iter()
            .filter_map(|p| p.map.as_ref())
            .flat_map(|m| Heat::edges(&m.xs))
            .collect();
        let (x0, x1) = if !map_x.is_empty() {
            let lo = map_x.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = map_x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            (lo, hi)
        } else if self.xticks.is_empty() {
            padded_range(data.iter().flat_map(|p| p.iter().flat_map(|s| s.0.iter())))
        } else {
            let lo = self
                .xticks
                .iter()
                .map(|t| t.0)
                .fold(f64::INFINITY, f64::min);
            let hi = self
                .xticks
                .iter()
                .map(|t| t.0)
                .fold(f64::NEG_INFINITY, f64::max);
            (lo - 0.6, hi + 0.6)
        };
        // Legends go in a right margin, beside the data rather than over
        // it, and every panel keeps the same margin so the x axes align;
        // it is as wide as the longest label needs.
        let legend = |p: &Panel| {
            let n = p.series.iter().filter(|s| in_legend(s)).count();
            n > 1 || (p.legend && n == 1)
        };
        let longest = self
            .panels
            .iter()
            .filter(|p| legend(p))
            .flat_map(|p| p.series.iter().filter(|s| in_legend(s)))
            .map(|s| s.label.chars().count())
            .max();
        let legend_w: u32 = match longest {
            Some(chars) => (40 + 8 * chars as u32).clamp(120, 260),
            None if self.panels.iter().any(|p| p.map.is_some()) => 120,
            None => 16,
        };
        let mut buf = String::new();
        {
            let root = SVGBackend::with_string(&mut buf, (w, h)).into_drawing_area();
            root.fill(&WHITE).expect("SVG into a string");
            let root = root
                .titled(&self.title, ("sans-serif", 22))
                .expect("SVG into a string");
            let areas = root.split_evenly((n as usize, 1));
            let last = self.panels.len().saturating_sub(1);
            for (k, (p, area)) in self.panels.iter().zip(areas.iter()).enumerate() {
                let ys = || data[k].iter().flat_map(|s| s.1.iter());
                let integral = if p.log_y { None } else { integral_range(ys()) };
                let (mut y0, mut y1) = integral.unwrap_or_else(|| padded_range(ys()));
                if let Some(m) = &p.map {
                    let e = Heat::edges(&m.ys);
                    if let (Some(a), Some(b)) = (e.first(), e.last()) {
                        (y0, y1) = (*a, *b);
                    }
                }
                // Room above the data for the labels of the vertical lines
                // and the notes.
                if p.vlines.iter().any(|v| !v.1.is_empty()) {
                    y1 += 0.18 * (y1 - y0);
                }
                if !p.notes.is_empty() {
                    y1 += if integral.is_some() {
                        0.6
                    } else {
                        0.15 * (y1 - y0)
                    };
                }
                let xlab = if k == last { 52 } else { 24 };
                let mut chart = ChartBuilder::on(area)
                    .caption(&p.title, ("sans-serif", 17))
                    .margin_left(8)
                    .margin_right(legend_w)
                    .margin_top(4)
                    .x_label_area_size(xlab)
                    .y_label_area_size(84)
                    .build_cartesian_2d(x0..x1, y0..y1)
                    .expect("SVG into a string");
                let (xs, yspan) = (x1 - x0, y1 - y0);
                let y_ticks = integral.map_or(5, |_| (y1 - y0).ceil() as usize);
                let x_ticks = if self.xticks.is_empty() {
                    10
                } else {
                    self.xticks.len() + 1
                };
                let xfmt = |v: &f64| {
                    if !self.xticks.is_empty() {
                        self.xticks
                            .iter()
                            .find(|t| (t.0 - v).abs() < 1e-6)
                            .map(|t| t.1.clone())
                            .unwrap_or_default()
                    } else if self.log_x {
                        decade_label(*v)
                    } else {
                        tick_label(*v, xs, 10)
                    }
                };
                let yfmt = |v: &f64| match integral {
                    Some((lo, hi)) if v.fract() == 0.0 && *v > lo && *v < hi => format!("{v:.0}"),
                    Some(_) => String::new(),
                    None if p.log_y => decade_label(*v),
                    None => tick_label(*v, yspan, y_ticks),
                };
                let mut mesh = chart.configure_mesh();
                mesh.light_line_style(RGBColor(235, 235, 235))
                    .max_light_lines(2)
                    .bold_line_style(RGBColor(215, 215, 215))
                    .x_labels(x_ticks)
                    .y_labels(y_ticks)
                    .x_label_formatter(&xfmt)
                    .y_label_formatter(&yfmt)
                    .y_desc(p.ylabel.as_str())
                    .axis_desc_style(("sans-serif", 15))
                    .label_style(("sans-serif", 13));
                if k == last {
                    mesh.x_desc(self.xlabel.as_str());
                }
                mesh.draw().expect("SVG into a string");
                if let Some(m) = &p.map {
                    chart
                        .draw_series(m.runs().into_iter().map(|(a, b, band)| {
                            let [r, g, bl] = m.color(band);
                            Rectangle::new(
                                [(a[0], a[1]), (b[0], b[1])],
                                RGBColor(r, g, bl).filled(),
                            )
                        }))
                        .expect("SVG into a string");
                    // The colour bar: one swatch per band, lowest at the
                    // bottom, with the band edges written beside it.
                    let (lo, hi) = m.range();
                    let n = m.levels.max(1);
                    let lx = w as i32 - legend_w as i32 + 14;
                    let (top, sw) = (30i32, 14i32);
                    area.draw(&Text::new(
                        m.label.as_str(),
                        (lx - 6, top - 18),
                        ("sans-serif", 13).into_font().color(&BLACK),
                    ))
                    .expect("SVG into a string");
                    for b in 0..n {
                        let [r, g, bl] = m.color(b);
                        let y = top + sw * (n - 1 - b) as i32;
                        area.draw(&Rectangle::new(
                            [(lx, y), (lx + 16, y + sw)],
                            RGBColor(r, g, bl).filled(),
                        ))
                        .expect("SVG into a string");
                    }
                    let span = hi - lo;
                    for b in (0..=n).step_by(n.div_ceil(5).max(1)) {
                        let v = lo + span * b as f64 / n as f64;
                        let y = top + sw * (n - b) as i32 - 6;
                        area.draw(&Text::new(
                            tick_label(v, span, 5),
                            (lx + 22, y),
                            ("sans-serif", 12).into_font().color(&BLACK),
                        ))
                        .expect("SVG into a string");
                    }
                }
                let grey = RGBColor(120, 120, 120);
                for (x, label) in &p.vlines {
                    let x = axis_value(*x, self.log_x);
                    chart
                        .draw_series(LineSeries::new(
                            [(x, y0), (x, y1)],
                            grey.mix(0.8).stroke_width(1),
                        ))
                        .expect("SVG into a string");
                    if !label.is_empty() {
                        chart
                            .draw_series(std::iter::once(Text::new(
                                format!(" {label}"),
                                (x, y1),
                                ("sans-serif", 12).into_font().color(&BLACK),
                            )))
                            .expect("SVG into a string");
                    }
                }
                let cols = (self.width.saturating_sub(100 + legend_w as usize)).max(50);
                let rows = self.panel_height.max(50);
                for (i, (s, (sx, sy))) in p.series.iter().zip(&data[k]).enumerate() {
                    let [r, g, b] = s.color;
                    let alpha = if i == 0 { 1.0 } else { 0.7 };
                    let color = RGBColor(r, g, b).mix(alpha);
                    let finite = || {
                        sx.iter()
                            .zip(sy)
                            .filter(|(a, b)| a.is_finite() && b.is_finite())
                            .map(|(a, b)| (*a, *b))
                    };
                    match s.style {
                        Style::Line => chart.draw_series(LineSeries::new(
                            minmax_decimate(sx, sy, x0, x1, cols)
                                .into_iter()
                                .filter(|(a, b)| a.is_finite() && b.is_finite()),
                            color.stroke_width(1),
                        )),
                        Style::Step => chart.draw_series(LineSeries::new(
                            step_corners(sx, sy),
                            color.stroke_width(2),
                        )),
                        Style::Points => chart.draw_series(
                            pixel_points(
                                sx,
                                sy,
                                (x0, x1),
                                (y0, y1),
                                cols / POINT_CELL_PX,
                                rows / POINT_CELL_PX,
                            )
                            .into_iter()
                            .map(|pt| Circle::new(pt, 2, color.filled())),
                        ),
                        Style::Markers => {
                            chart.draw_series(finite().map(|pt| Circle::new(pt, 6, color.filled())))
                        }
                        Style::Cross => chart.draw_series(
                            finite().map(|pt| Cross::new(pt, 5, color.stroke_width(2))),
                        ),
                        Style::Annotated => chart.draw_series(finite().map(|pt| {
                            EmptyElement::at(pt)
                                + Circle::new((0, 0), 6, color.filled())
                                + Circle::new((0, 0), 6, WHITE.stroke_width(1))
                                + Text::new(
                                    s.label.clone(),
                                    (9, -22),
                                    ("sans-serif", 16).into_font().color(&BLACK),
                                )
                        })),
                    }
                    .expect("SVG into a string");
                }
                for (x, y, text) in &p.notes {
                    let pt = (axis_value(*x, self.log_x), axis_value(*y, p.log_y));
                    chart
                        .draw_series(std::iter::once(Text::new(
                            text.clone(),
                            pt,
                            ("sans-serif", 12)
                                .into_font()
                                .color(&BLACK)
                                .pos(Pos::new(HPos::Center, VPos::Bottom)),
                        )))
                        .expect("SVG into a string");
                }
                if legend(p) {
                    let lx = w as i32 - legend_w as i32 + 14;
                    for (i, s) in p.series.iter().filter(|s| in_legend(s)).enumerate() {
                        let [r, g, b] = s.color;
                        let ly = 34 + 20 * i as i32;
                        area.draw(&Rectangle::new(
                            [(lx, ly + 3), (lx + 16, ly + 11)],
                            RGBColor(r, g, b).filled(),
                        ))
                        .expect("SVG into a string");
                        area.draw(&Text::new(
                            s.label.as_str(),
                            (lx + 22, ly),
                            ("sans-serif", 15).into_font().color(&BLACK),
                        ))
                        .expect("SVG into a string");
                    }
                }
            }
            root.present().expect("SVG into a string");
        }
        group_circles(&buf)
    }
}

#[cfg(test)]
pub(crate) mod svg_tests {
    use super::*;

    /// Checks that `s` is well-formed XML as far as tags go: every element
    /// closes in order, and returns the text content.
    pub(crate) fn well_formed_text(s: &str) -> Result<String, String> {
        let mut stack: Vec<String> = Vec::new();
        let mut text = String::new();
        let mut rest = s;
        while let Some(lt) = rest.find('<') {
            text.push_str(&rest[..lt]);
            let gt = rest[lt..].find('>').ok_or("unclosed tag")? + lt;
            let tag = &rest[lt + 1..gt];
            rest = &rest[gt + 1..];
            if tag.starts_with('?') || tag.starts_with('!') {
                continue;
            }
            if let Some(name) = tag.strip_prefix('/') {
                let open = stack.pop().ok_or(format!("stray </{name}>"))?;
                if open != name.trim() {
                    return Err(format!("<{open}> closed by </{name}>"));
                }
            } else if !tag.ends_with('/') {
                let name = tag.split_whitespace().next().unwrap_or("").to_string();
                stack.push(name);
            }
        }
        if stack.is_empty() {
            Ok(text)
        } else {
            Err(format!("unclosed {stack:?}"))
        }
    }

    #[test]
    fn svg_is_well_formed_and_carries_its_labels_as_text() {
        let x: Vec<f64> = (0..50_000).map(|i| i as f64 * 1e-3).collect();
        let y: Vec<f64> = x.iter().map(|t| (7.0 * t).sin()).collect();
        let fig = Figure {
            title: "Test figure".into(),
            xlabel: "time (s)".into(),
            panels: vec![Panel {
                title: "sprung mass acceleration".into(),
                ylabel: "acceleration (m/s²)".into(),
                series: vec![
                    Series {
                        label: "passive".into(),
                        x: x.clone(),
                        y: y.clone(),
                        color: PALETTE[0],
                        style: Style::Line,
                    },
                    Series {
                        label: "semi-active".into(),
                        x: x.clone(),
                        y,
                        color: PALETTE[1],
                        style: Style::Line,
                    },
                ],
                ..Default::default()
            }],
            width: 900,
            panel_height: 250,
            ..Default::default()
        };
        let svg = fig.svg();
        let text = well_formed_text(&svg).unwrap();
        for label in [
            "Test figure",
            "time (s)",
            "acceleration (m/s²)",
            "passive",
            "semi-active",
        ] {
            assert!(text.contains(label), "{label:?} missing from the SVG text");
        }
        assert!(svg.len() < 400_000, "{} bytes", svg.len());
    }

    /// A controller-state panel (values 1..4) is ticked 1, 2, 3, 4, not
    /// 1.00 … 4.00.
    #[test]
    fn whole_number_panels_get_whole_number_ticks() {
        let x: Vec<f64> = (0..1000).map(|i| i as f64).collect();
        let y: Vec<f64> = x.iter().map(|v| 1.0 + (v / 250.0).floor()).collect();
        let fig = Figure {
            title: "States".into(),
            xlabel: "Time (s)".into(),
            panels: vec![Panel {
                title: "Controller state".into(),
                ylabel: "State".into(),
                series: vec![Series {
                    label: "semi-active".into(),
                    x,
                    y,
                    color: PALETTE[1],
                    style: Style::Step,
                }],
                ..Default::default()
            }],
            width: 600,
            panel_height: 150,
            ..Default::default()
        };
        let text = well_formed_text(&fig.svg()).unwrap();
        let words: Vec<&str> = text.split_whitespace().collect();
        for k in ["1", "2", "3", "4"] {
            assert!(words.contains(&k), "tick {k} missing: {words:?}");
        }
        assert!(
            !words.iter().any(|w| w.contains('.')),
            "fractional tick: {words:?}"
        );
    }

    /// 40,000 scattered points: one per 3 px cell at most, drawn as bare
    /// circles inside styled groups, and well under the size of one
    /// element per point.
    #[test]
    fn dense_scatters_are_thinned_and_grouped() {
        let mut state = 12345u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let (x, y): (Vec<f64>, Vec<f64>) = (0..40_000).map(|_| (next(), next())).unzip();
        let fig = Figure {
            title: "Scatter".into(),
            xlabel: "Normalised comfort (–)".into(),
            panels: vec![Panel {
                title: "cloud".into(),
                ylabel: "Normalised rattle (–)".into(),
                series: vec![Series {
                    label: "m".into(),
                    x,
                    y,
                    color: PALETTE[0],
                    style: Style::Points,
                }],
                ..Default::default()
            }],
            width: 900,
            panel_height: 420,
            ..Default::default()
        };
        let svg = fig.svg();
        well_formed_text(&svg).unwrap();
        let circles = svg.matches("<circle").count();
        let cells = (790 / POINT_CELL_PX + 1) * (420 / POINT_CELL_PX + 1);
        assert!(circles > 1000 && circles <= cells, "{circles} circles");
        assert!(
            svg.lines()
                .filter(|l| l.starts_with("<circle"))
                .all(|l| !l.contains("fill")),
            "styled circle outside a group"
        );
        assert!(svg.len() < 60 * circles, "{} bytes", svg.len());
    }

    #[test]
    fn tick_labels_follow_the_step() {
        assert_eq!(tick_label(1.7, 0.9, 10), "1.7");
        assert_eq!(tick_label(0.0095, 0.0012, 5), "0.0095");
        assert_eq!(tick_label(-1e-17, 0.3, 5), "0");
        assert_eq!(tick_label(150.0, 200.0, 10), "150");
        assert_eq!(tick_label(2e-5, 5e-5, 5), "2.00e-5");
    }

    #[test]
    fn decimation_keeps_the_envelope() {
        let x: Vec<f64> = (0..10_000).map(|i| i as f64).collect();
        let y: Vec<f64> = x
            .iter()
            .map(|v| if *v as i64 == 5_000 { 9.0 } else { 0.0 })
            .collect();
        let d = minmax_decimate(&x, &y, 0.0, 10_000.0, 100);
        assert!(d.len() <= 400);
        assert!(d.iter().any(|p| p.1 == 9.0));
    }

    /// Decade labels of a log axis, and the ends of the colour map.
    #[test]
    fn decades_and_colours() {
        assert_eq!(decade_label(-4.0), "10⁻⁴");
        assert_eq!(decade_label(2.0), "10²");
        assert_eq!(decade_label(-3.5), "");
        assert_eq!(viridis(0.0), [68, 1, 84]);
        assert_eq!(viridis(1.0), [253, 231, 37]);
        assert_eq!(Heat::edges(&[1.0, 2.0, 4.0]), vec![0.5, 1.5, 3.0, 5.0]);
    }

    /// Vertical lines with labels, notes, a forced legend and a log axis all
    /// end up as text of a well-formed SVG.
    #[test]
    fn marks_and_log_axes_are_text() {
        let x: Vec<f64> = (1..200).map(|i| i as f64 * 0.01).collect();
        let y: Vec<f64> = x.iter().map(|v| v.powi(-2)).collect();
        let fig = Figure {
            title: "Marks".into(),
            xlabel: "n (cycles/m)".into(),
            panels: vec![Panel {
                title: "power law".into(),
                ylabel: "Gd (m³)".into(),
                series: vec![Series {
                    label: "only series".into(),
                    x,
                    y,
                    color: PALETTE[0],
                    style: Style::Line,
                }],
                vlines: vec![(0.1, "boundary one".into())],
                notes: vec![(0.5, 10.0, "a note".into())],
                log_y: true,
                legend: true,
                ..Default::default()
            }],
            width: 700,
            panel_height: 300,
            log_x: true,
            ..Default::default()
        };
        let text = well_formed_text(&fig.svg()).unwrap();
        for w in [
            "boundary one",
            "a note",
            "only series",
            "10⁻¹",
            "10⁰",
            "n (cycles/m)",
        ] {
            assert!(text.contains(w), "{w:?} missing: {text}");
        }
    }
}
