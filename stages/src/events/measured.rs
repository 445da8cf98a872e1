//! Measured road profiles: the CSV text format, its typed errors with the
//! text's own line numbers, a plausibility check for millimetres, the
//! anti-aliased resampling onto the simulation grid, and a generator of
//! deterministic "measured-like" profile text.
//!
//! **Format.** UTF-8 text, one point per line, comma-separated:
//! `distance_m, elevation_m[, right_elevation_m]` — distance along the road
//! \[m\], strictly increasing, any spacing; elevation of the left (or only)
//! track \[m\]; optionally the right track \[m\]. The first non-blank,
//! non-comment line may be a header (it is one when any of its fields is not
//! a number); lines starting with `#` and blank lines are skipped; fields
//! may carry surrounding spaces; a byte-order mark is ignored. Every data
//! line has the same column count, 2 or 3.
//!
//! **Plausibility** ([`MeasuredProfile::warnings`]). Elevations written in
//! millimetres by mistake are a thousand times too large. The rule, per
//! track: remove the least-squares straight line `a + b x` (datum and
//! grade), then warn when the residual's RMS exceeds 0.1 m or its largest
//! magnitude exceeds 0.5 m. Paved roads stay well inside: an ISO 8608 class
//! E road (`Gd(n0) = 4096e-6` m³, w = 2) over 0.011–2.83 cycles/m has an RMS
//! of 0.06 m, class C 0.015 m, while the same roads in millimetres read
//! 15–60 "m". Off-road classes F–H can trip the rule, which is why it warns
//! and does not refuse.
//!
//! **Resampling** ([`AntiAlias`]). The simulator needs the profile at the
//! spacing `Δx = V dt` of its samples, whose Nyquist frequency is
//! `n_N = 1/(2Δx)` cycles/m. The points are joined linearly (the profile
//! `z_lin(x)`, held at its end values outside the file). Where the file is
//! at least as coarse as the output (median spacing `h >= Δx`) nothing can
//! alias and `z_lin` is sampled directly. Otherwise, with
//! `m = ceil(Δx/h)` and `δ = Δx/m`, the output value at `x` is the
//! low-pass
//!
//! ```text
//! F(x) = Σ_{j=−H..H} c_j z_lin(x − j δ),   H = 16 m
//! c_j ∝ w_j sin(2π ν_c j)/(π j),  ν_c = 0.375/m cycles per δ  (cut-off 0.75 n_N)
//! w_j = 0.42 + 0.5 cos(π j/H) + 0.08 cos(2π j/H)              (Blackman window)
//! ```
//!
//! normalised to `Σ c_j = 1` (levels are kept). Linear phase, no delay; gain
//! within 0.1 % of 1 up to `0.5 n_N`, below −60 dB from `n_N` on (both
//! tested; the Blackman window's nominal stopband is near −74 dB), so
//! nothing above the output Nyquist folds back into the simulated band.
//! Within `H δ` (about 16 output samples) of the file's ends the held end
//! values enter the filter.

use crate::error::{ModelError, positive, within};
use crate::iso8608::IsoSpectrum;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{PI, TAU};
use std::fmt::Write as _;

/// Which elevation column a segment drives on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Track {
    /// The second column (the only track of a two-column file).
    Left,
    /// The third column.
    Right,
}

/// A bad profile text or point list. `line` is the text's own 1-based line
/// number; for a profile built in memory ([`MeasuredProfile::new`]) it
/// counts points from 1.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProfileError {
    /// A line with neither 2 nor 3 columns.
    #[error(
        "line {line}: {found} column(s); a profile line has 2 or 3 comma-separated columns: distance_m, elevation_m[, right_elevation_m]"
    )]
    ColumnCount {
        /// Line number.
        line: usize,
        /// Columns found.
        found: usize,
    },
    /// A line whose column count differs from the first data line's.
    #[error(
        "line {line}: {found} columns, but line {first_line} has {expected}; every line needs the same columns"
    )]
    InconsistentColumns {
        /// Line number.
        line: usize,
        /// Columns found.
        found: usize,
        /// Columns of the first data line.
        expected: usize,
        /// The first data line.
        first_line: usize,
    },
    /// A field that is not a number (and not on a header line).
    #[error("line {line}, column {column}: `{text}` is not a number")]
    NotANumber {
        /// Line number.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The field as written.
        text: String,
    },
    /// NaN or an infinity.
    #[error(
        "line {line}, column {column}: {value} is not finite; every value must be a finite number"
    )]
    NonFinite {
        /// Line number.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The value read.
        value: f64,
    },
    /// A distance not greater than the one before it.
    #[error(
        "line {line}: distance {distance} m is not greater than {previous} m on line {previous_line}; distances must increase strictly"
    )]
    DistanceNotIncreasing {
        /// Line number.
        line: usize,
        /// Its distance \[m\].
        distance: f64,
        /// The previous point's distance \[m\].
        previous: f64,
        /// The previous point's line.
        previous_line: usize,
    },
    /// Fewer than two points.
    #[error("line {line}: the profile ends after {found} data point(s); it needs at least 2")]
    TooFewPoints {
        /// The last line of the text (1 for an empty text).
        line: usize,
        /// Points found.
        found: usize,
    },
    /// In-memory columns of different lengths.
    #[error("the elevation columns have {found} points but the distance column has {expected}")]
    LengthMismatch {
        /// Points in an elevation column.
        found: usize,
        /// Points in the distance column.
        expected: usize,
    },
}

impl ProfileError {
    /// The line (or point) number the error refers to, if any.
    pub fn line(&self) -> Option<usize> {
        match self {
            ProfileError::ColumnCount { line, .. }
            | ProfileError::InconsistentColumns { line, .. }
            | ProfileError::NotANumber { line, .. }
            | ProfileError::NonFinite { line, .. }
            | ProfileError::DistanceNotIncreasing { line, .. }
            | ProfileError::TooFewPoints { line, .. } => Some(*line),
            ProfileError::LengthMismatch { .. } => None,
        }
    }
}

/// A plausibility warning: the track's elevations look like millimetres
/// (module doc for the rule).
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileWarning {
    /// Line (or point number) of the largest detrended elevation.
    pub line: usize,
    /// The track concerned.
    pub track: Track,
    /// RMS of the detrended elevation \[m as read\].
    pub rms: f64,
    /// Largest |detrended elevation| \[m as read\].
    pub peak: f64,
}

impl std::fmt::Display for ProfileWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "line {}: the {} track's elevations look like millimetres (after removing the grade: RMS {:.3} m, peak {:.3} m; a road profile in metres stays below 0.1 m RMS and 0.5 m peak); convert them to metres",
            self.line,
            match self.track {
                Track::Left => "left",
                Track::Right => "right",
            },
            self.rms,
            self.peak
        )
    }
}

/// RMS above which a detrended track looks like millimetres \[m\].
pub const MM_RMS_LIMIT: f64 = 0.1;
/// Peak above which a detrended track looks like millimetres \[m\].
pub const MM_PEAK_LIMIT: f64 = 0.5;

/// A measured profile: distances and one or two elevation tracks.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredProfile {
    distance: Vec<f64>,
    left: Vec<f64>,
    right: Option<Vec<f64>>,
    /// The source line of each point, when parsed from text (`None`:
    /// point `i` is line `i + 1`, as [`Self::new`] counts).
    lines: Option<Vec<usize>>,
}

/// Checks one point against the format's rules.
fn check_point(
    line: usize,
    values: &[f64],
    prev: Option<(f64, usize)>,
) -> Result<(), ProfileError> {
    for (c, &v) in values.iter().enumerate() {
        if !v.is_finite() {
            return Err(ProfileError::NonFinite {
                line,
                column: c + 1,
                value: v,
            });
        }
    }
    if let Some((previous, previous_line)) = prev
        && values[0] <= previous
    {
        return Err(ProfileError::DistanceNotIncreasing {
            line,
            distance: values[0],
            previous,
            previous_line,
        });
    }
    Ok(())
}

impl MeasuredProfile {
    /// Builds a profile from columns, with the rules of the text format
    /// (finite values, distance strictly increasing, at least two points,
    /// equal lengths); error line numbers count points from 1.
    pub fn new(
        distance: Vec<f64>,
        left: Vec<f64>,
        right: Option<Vec<f64>>,
    ) -> Result<Self, ProfileError> {
        for col in std::iter::once(&left).chain(right.as_ref()) {
            if col.len() != distance.len() {
                return Err(ProfileError::LengthMismatch {
                    found: col.len(),
                    expected: distance.len(),
                });
            }
        }
        for i in 0..distance.len() {
            let v = [distance[i], left[i], right.as_ref().map_or(0.0, |r| r[i])];
            let prev = (i > 0).then(|| (distance[i - 1], i));
            check_point(i + 1, &v[..2 + usize::from(right.is_some())], prev)?;
        }
        if distance.len() < 2 {
            return Err(ProfileError::TooFewPoints {
                line: distance.len().max(1),
                found: distance.len(),
            });
        }
        Ok(Self {
            distance,
            left,
            right,
            lines: None,
        })
    }

    /// The profile of one track (`track` as its left one), its columns
    /// moved, not copied; `None` for a missing right track.
    pub fn into_track(self, track: Track) -> Option<Self> {
        let left = match track {
            Track::Left => self.left,
            Track::Right => self.right?,
        };
        Some(Self {
            distance: self.distance,
            left,
            right: None,
            lines: self.lines,
        })
    }

    /// The columns `(distance, left, right)`, moved out.
    pub fn into_columns(self) -> (Vec<f64>, Vec<f64>, Option<Vec<f64>>) {
        (self.distance, self.left, self.right)
    }

    /// Parses the CSV text format (module doc). Returns the first error
    /// met, in line order.
    pub fn parse_csv(text: &str) -> Result<Self, ProfileError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        // One pass to size the columns: a long profile is not grown by
        // doubling (which would hold up to twice its points).
        let rows = text.bytes().filter(|&b| b == b'\n').count() + 1;
        let (mut distance, mut left, mut right) = (
            Vec::with_capacity(rows),
            Vec::with_capacity(rows),
            Vec::new(),
        );
        let mut lines = Vec::with_capacity(rows);
        // (columns, line) of the first data or header line
        let mut layout: Option<(usize, usize)> = None;
        let mut seen_content = false;
        let mut last_line = 1;
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            last_line = line;
            let t = raw.trim();
            if t.is_empty() || t.starts_with('#') {
                continue;
            }
            let fields: Vec<&str> = t.split(',').map(str::trim).collect();
            let first_content = !seen_content;
            seen_content = true;
            if !(2..=3).contains(&fields.len()) {
                return Err(ProfileError::ColumnCount {
                    line,
                    found: fields.len(),
                });
            }
            let parsed: Vec<Result<f64, _>> = fields.iter().map(|f| f.parse::<f64>()).collect();
            if first_content && parsed.iter().any(Result::is_err) {
                layout = Some((fields.len(), line));
                continue; // header
            }
            match layout {
                Some((expected, first_line)) if expected != fields.len() => {
                    return Err(ProfileError::InconsistentColumns {
                        line,
                        found: fields.len(),
                        expected,
                        first_line,
                    });
                }
                None => layout = Some((fields.len(), line)),
                _ => {}
            }
            let mut values = Vec::with_capacity(3);
            for (c, (p, f)) in parsed.into_iter().zip(&fields).enumerate() {
                match p {
                    Ok(v) => values.push(v),
                    Err(_) => {
                        return Err(ProfileError::NotANumber {
                            line,
                            column: c + 1,
                            text: (*f).to_string(),
                        });
                    }
                }
            }
            let prev = distance.last().map(|&d| (d, *lines.last().unwrap_or(&0)));
            check_point(line, &values, prev)?;
            distance.push(values[0]);
            left.push(values[1]);
            if let Some(&r) = values.get(2) {
                if right.capacity() == 0 {
                    right.reserve_exact(rows);
                }
                right.push(r);
            }
            lines.push(line);
        }
        if distance.len() < 2 {
            return Err(ProfileError::TooFewPoints {
                line: last_line,
                found: distance.len(),
            });
        }
        let right = (!right.is_empty()).then_some(right);
        Ok(Self {
            distance,
            left,
            right,
            lines: Some(lines),
        })
    }

    /// Writes the text format: a header `distance_m,elevation_m[,right_elevation_m]`
    /// and every value in Rust's shortest round-trip form, so
    /// [`Self::parse_csv`] gives back the same bits.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("distance_m,elevation_m");
        if self.right.is_some() {
            s.push_str(",right_elevation_m");
        }
        s.push('\n');
        for i in 0..self.distance.len() {
            let _ = write!(s, "{},{}", self.distance[i], self.left[i]);
            if let Some(r) = &self.right {
                let _ = write!(s, ",{}", r[i]);
            }
            s.push('\n');
        }
        s
    }

    /// Distances \[m\].
    pub fn distance(&self) -> &[f64] {
        &self.distance
    }
    /// Elevations of `track` \[m\], `None` for a missing right track.
    pub fn track(&self, track: Track) -> Option<&[f64]> {
        match track {
            Track::Left => Some(&self.left),
            Track::Right => self.right.as_deref(),
        }
    }
    /// Source line of point `i` (from 1).
    pub fn line(&self, i: usize) -> usize {
        self.lines.as_ref().map_or(i + 1, |l| l[i])
    }
    /// Length from the first to the last point \[m\].
    pub fn length(&self) -> f64 {
        self.distance[self.distance.len() - 1] - self.distance[0]
    }

    /// Plausibility warnings (module doc for the rule), one per track that
    /// looks like millimetres.
    pub fn warnings(&self) -> Vec<ProfileWarning> {
        let x = &self.distance;
        let n = x.len() as f64;
        let mx = x.iter().sum::<f64>() / n;
        let sxx: f64 = x.iter().map(|v| (v - mx).powi(2)).sum();
        let mut out = vec![];
        for (track, z) in [
            (Track::Left, Some(&self.left)),
            (Track::Right, self.right.as_ref()),
        ] {
            let Some(z) = z else { continue };
            let mz = z.iter().sum::<f64>() / n;
            let b = x
                .iter()
                .zip(z)
                .map(|(a, c)| (a - mx) * (c - mz))
                .sum::<f64>()
                / sxx;
            let (mut ss, mut peak, mut at) = (0.0, 0.0f64, 0usize);
            for (i, (a, c)) in x.iter().zip(z).enumerate() {
                let r = (c - mz - b * (a - mx)).abs();
                ss += r * r;
                if r > peak {
                    peak = r;
                    at = i;
                }
            }
            let rms = (ss / n).sqrt();
            if rms > MM_RMS_LIMIT || peak > MM_PEAK_LIMIT {
                out.push(ProfileWarning {
                    line: self.line(at),
                    track,
                    rms,
                    peak,
                });
            }
        }
        out
    }
}

/// The anti-alias resampler of the module doc for an output spacing `Δx`.
#[derive(Debug, Clone)]
pub struct AntiAlias {
    m: usize,
    delta: f64,
    taps: Vec<f64>,
}

impl AntiAlias {
    /// Designs the filter for input points of median spacing `input_h`
    /// \[m\] and output spacing `output_dx` \[m\] (both > 0).
    pub fn new(input_h: f64, output_dx: f64) -> Self {
        let m = ((output_dx / input_h) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
        let delta = output_dx / m as f64;
        if m == 1 {
            return Self {
                m,
                delta,
                taps: vec![1.0],
            };
        }
        let h = 16 * m;
        let nu = 0.375 / m as f64;
        let mut taps: Vec<f64> = (0..=2 * h)
            .map(|i| {
                let j = i as f64 - h as f64;
                let w = 0.42 + 0.5 * (PI * j / h as f64).cos() + 0.08 * (TAU * j / h as f64).cos();
                let sinc = if j == 0.0 {
                    2.0 * nu
                } else {
                    (TAU * nu * j).sin() / (PI * j)
                };
                w * sinc
            })
            .collect();
        let sum: f64 = taps.iter().sum();
        taps.iter_mut().for_each(|c| *c /= sum);
        Self { m, delta, taps }
    }

    /// The oversampling factor `m` (1: no filter).
    pub fn factor(&self) -> usize {
        self.m
    }

    /// Gain of the filter at spatial frequency `n` \[cycles/m\]:
    /// `Σ c_j cos(2π n j δ)` (real: the taps are symmetric).
    pub fn gain(&self, n: f64) -> f64 {
        let h = (self.taps.len() / 2) as f64;
        self.taps
            .iter()
            .enumerate()
            .map(|(i, c)| c * (TAU * n * (i as f64 - h) * self.delta).cos())
            .sum()
    }

    /// `F(x)` at each of `positions` \[m\] (ascending) for the points
    /// `(x, z)` (module doc).
    pub fn apply(&self, x: &[f64], z: &[f64], positions: &[f64]) -> Vec<f64> {
        let h = (self.taps.len() / 2) as f64;
        let mut seg = 0usize;
        positions
            .iter()
            .map(|&p| {
                let lowest = p - h * self.delta;
                seg = locate(x, lowest, seg);
                let mut k = seg;
                self.taps
                    .iter()
                    .enumerate()
                    .map(|(i, c)| {
                        // ascending arguments: j runs from +H down to −H
                        let q = lowest + i as f64 * self.delta;
                        while k + 1 < x.len() && x[k + 1] <= q {
                            k += 1;
                        }
                        c * lerp(x, z, k, q)
                    })
                    .sum()
            })
            .collect()
    }
}

/// Index `k` with `x[k] <= q < x[k+1]` (clamped), searching from `hint`
/// forwards when `q` is ahead of it and by bisection otherwise.
fn locate(x: &[f64], q: f64, hint: usize) -> usize {
    if hint < x.len() && x[hint] <= q {
        let mut k = hint;
        // a short walk first (ascending positions), then bisection
        for _ in 0..8 {
            if k + 1 < x.len() && x[k + 1] <= q {
                k += 1;
            } else {
                return k;
            }
        }
    }
    x.partition_point(|v| *v <= q).saturating_sub(1)
}

/// `z_lin(q)` on segment `k`, held at the end values outside the points.
#[inline]
fn lerp(x: &[f64], z: &[f64], k: usize, q: f64) -> f64 {
    if q <= x[0] {
        return z[0];
    }
    if k + 1 >= x.len() {
        return z[z.len() - 1];
    }
    let u = (q - x[k]) / (x[k + 1] - x[k]);
    z[k] + u * (z[k + 1] - z[k])
}

/// A measured profile used as an event: the track driven, relative to its
/// filtered level at its first point.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredShape {
    profile: MeasuredProfile,
    track: Track,
}

impl MeasuredShape {
    /// `track` must exist in `profile`.
    pub fn new(profile: MeasuredProfile, track: Track) -> Result<Self, ModelError> {
        if profile.track(track).is_none() {
            return Err(ModelError {
                quantity: "elevation tracks of the measured profile",
                symbol: "track",
                value: 1.0,
                unit: "",
                allowed: "2 for `track: right` (the profile has only a left track)".into(),
            });
        }
        Ok(Self { profile, track })
    }
    /// Length \[m\].
    pub fn length(&self) -> f64 {
        self.profile.length()
    }
    /// The profile.
    pub fn profile(&self) -> &MeasuredProfile {
        &self.profile
    }
    /// `r(s) = F(x0 + s) − F(x0)` at each `s` in `offsets` (ascending,
    /// clamped to `[0, L]`) for the output spacing `output_dx` \[m\], `F`
    /// the anti-aliased profile (module doc). Also returns the end level
    /// `F(x_end) − F(x0)`.
    pub fn sample(&self, output_dx: f64, offsets: &[f64]) -> (Vec<f64>, f64) {
        let x = self.profile.distance();
        let z = self.profile.track(self.track).unwrap_or(&self.profile.left);
        let mut gaps: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
        gaps.sort_by(f64::total_cmp);
        let filt = AntiAlias::new(gaps[gaps.len() / 2], output_dx);
        let (x0, len) = (x[0], self.length());
        let mut pos: Vec<f64> = Vec::with_capacity(offsets.len() + 2);
        pos.push(x0);
        pos.extend(offsets.iter().map(|s| x0 + s.clamp(0.0, len)));
        pos.push(x0 + len);
        let f = filt.apply(x, z, &pos);
        let base = f[0];
        let end = f[f.len() - 1] - base;
        (f[1..f.len() - 1].iter().map(|v| v - base).collect(), end)
    }
}

/// Parameters of a generated "measured-like" profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasuredLike {
    /// Profile length \[m\].
    pub length: f64,
    /// Mean point spacing \[m\].
    pub spacing: f64,
    /// Relative spacing jitter `j`: each gap is `spacing (1 + j (2u − 1))`,
    /// `u` uniform on `[0, 1)`.
    pub jitter: f64,
    /// The roughness, in the ISO 8608 convention.
    pub spectrum: IsoSpectrum,
    /// Whether to write an independent right track.
    pub right_track: bool,
    /// Seed of the spacings and phases.
    pub seed: u64,
}

impl MeasuredLike {
    /// `length_m` > 0, `spacing_m` > 0, `jitter` in [0, 0.9], the smallest
    /// gap `spacing (1 − jitter)` at least 1 mm (so the 0.1 mm distances
    /// written stay strictly increasing).
    pub fn new(
        length_m: f64,
        spacing_m: f64,
        jitter: f64,
        spectrum: IsoSpectrum,
        right_track: bool,
        seed: u64,
    ) -> Result<Self, ModelError> {
        positive("profile length", "length_m", length_m, "m")?;
        positive("point spacing", "spacing_m", spacing_m, "m")?;
        within("spacing jitter", "jitter", jitter, "", 0.0, 0.9)?;
        if spacing_m * (1.0 - jitter) < 1e-3 {
            return Err(ModelError {
                quantity: "point spacing",
                symbol: "spacing_m",
                value: spacing_m,
                unit: "m",
                allowed: format!("at least 1 mm / (1 − jitter) = {} m", 1e-3 / (1.0 - jitter)),
            });
        }
        Ok(Self {
            length: length_m,
            spacing: spacing_m,
            jitter,
            spectrum,
            right_track,
            seed,
        })
    }
}

/// Generates profile text in the format of the module doc: points from
/// `x = 0` with jittered gaps up to `length`, each track the sum
/// `z(x) = Σ_k A_k sin(2π k Δn x + θ_k)`, `Δn = 1/length`, over the
/// harmonics `k Δn` in the spectrum's spatial band, `A_k = sqrt(2 Δn Gd(k Δn))`
/// (the synthesis of [`crate::road`] in space, summed directly at the
/// irregular points: `O(points × harmonics)`, meant for files of a few
/// thousand points). Draws from one ChaCha8 stream seeded by `seed`, in
/// order: the gaps, the left phases, the right phases. Distances are
/// written to 0.1 mm, elevations to 1 µm, under a header line and a
/// comment naming the generator's parameters.
pub fn measured_like_csv(spec: &MeasuredLike) -> String {
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let mut x = vec![0.0];
    loop {
        let gap = spec.spacing * (1.0 + spec.jitter * (2.0 * rng.random::<f64>() - 1.0));
        let next = x[x.len() - 1] + gap;
        if next > spec.length {
            break;
        }
        x.push(next);
    }
    let dn = 1.0 / spec.length;
    let (n_lo, n_hi) = spec.spectrum.spatial_band();
    let (k_lo, k_hi) = (
        ((n_lo / dn).ceil() as usize).max(1),
        (n_hi / dn).floor() as usize,
    );
    let amps: Vec<f64> = (k_lo..=k_hi)
        .map(|k| (2.0 * dn * spec.spectrum.psd(k as f64 * dn)).sqrt())
        .collect();
    let track = |rng: &mut ChaCha8Rng| -> Vec<f64> {
        let th: Vec<f64> = amps.iter().map(|_| rng.random::<f64>() * TAU).collect();
        x.iter()
            .map(|&xi| {
                amps.iter()
                    .zip(&th)
                    .enumerate()
                    .map(|(j, (a, t))| a * (TAU * (k_lo + j) as f64 * dn * xi + t).sin())
                    .sum()
            })
            .collect()
    };
    let left = track(&mut rng);
    let right = spec.right_track.then(|| track(&mut rng));
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# generated profile: Gd(0.1) = {:e} m^3, w = {}, band {}-{} cycles/m, seed {}",
        spec.spectrum.gd_n0(),
        spec.spectrum.waviness(),
        n_lo,
        n_hi,
        spec.seed
    );
    s.push_str(if right.is_some() {
        "distance_m,elevation_m,right_elevation_m\n"
    } else {
        "distance_m,elevation_m\n"
    });
    for i in 0..x.len() {
        let _ = write!(s, "{:.4},{:.6}", x[i], left[i]);
        if let Some(r) = &right {
            let _ = write!(s, ",{:.6}", r[i]);
        }
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::iso8608::ISO_BAND;

    fn spec(right: bool) -> MeasuredLike {
        let s = IsoSpectrum::new(256e-6, 2.0, ISO_BAND.0, ISO_BAND.1).unwrap();
        MeasuredLike::new(60.0, 0.05, 0.3, s, right, 5).unwrap()
    }

    /// Header, comments, blank lines, spaces, BOM and three columns parse;
    /// values and source lines are kept.
    #[test]
    fn parses_the_format() {
        let t = "\u{feff}# a comment\ndistance (m), left, right\n\n0, 0.001, 0.002\n 0.25 ,-0.003,0\n0.6,0.004,1e-3\n";
        let p = MeasuredProfile::parse_csv(t).unwrap();
        assert_eq!(p.distance(), &[0.0, 0.25, 0.6]);
        assert_eq!(p.track(Track::Left).unwrap(), &[0.001, -0.003, 0.004]);
        assert_eq!(p.track(Track::Right).unwrap(), &[0.002, 0.0, 0.001]);
        assert_eq!((p.line(0), p.line(1), p.line(2)), (4, 5, 6));
        let two = MeasuredProfile::parse_csv("0,0\n1,0.01").unwrap();
        assert!(two.track(Track::Right).is_none());
        assert!(two.warnings().is_empty());
    }

    /// Each import error, with the text's own line number in its message.
    #[test]
    fn import_errors_name_their_line() {
        let cases: [(&str, usize, &str); 8] = [
            (
                "x,z\n0,0\n1,0\n1,0.1\n",
                4,
                "not greater than 1 m on line 3",
            ),
            (
                "0,0\n# c\n2,0\n1.5,0\n",
                4,
                "not greater than 2 m on line 3",
            ),
            ("0,0\n1,NaN\n2,0\n", 2, "not finite"),
            ("0,0\n1,inf\n", 2, "column 2"),
            ("distance,z\n0,0\n", 2, "after 1 data point"),
            ("", 1, "after 0 data point"),
            ("0,0\n1,0,0\n", 2, "but line 1 has 2"),
            ("0,0,0,0\n", 1, "4 column(s)"),
        ];
        for (text, line, msg) in cases {
            let e = MeasuredProfile::parse_csv(text).unwrap_err();
            assert_eq!(e.line(), Some(line), "{text:?}: {e}");
            let s = e.to_string();
            assert!(s.starts_with(&format!("line {line}")), "{s}");
            assert!(s.contains(msg), "{text:?}: {s}");
            assert!(!s.contains('\n'));
        }
        let e = MeasuredProfile::parse_csv("0,0\n1,abc\n").unwrap_err();
        assert!(
            matches!(
                e,
                ProfileError::NotANumber {
                    line: 2,
                    column: 2,
                    ..
                }
            ),
            "{e}"
        );
        let e = MeasuredProfile::new(vec![0.0, 0.0], vec![0.0, 0.0], None).unwrap_err();
        assert_eq!(e.line(), Some(2));
    }

    /// The millimetre rule: the generated class C profile passes; the same
    /// values ×1000 warn (RMS rule), a single 0.7 m spike among 100 points warns (peak rule)
    /// on its own line, and a steep but straight grade does not warn.
    #[test]
    fn millimetre_warning() {
        let good = MeasuredProfile::parse_csv(&measured_like_csv(&spec(true))).unwrap();
        assert!(good.warnings().is_empty());
        let z: Vec<f64> = good
            .track(Track::Left)
            .unwrap()
            .iter()
            .map(|v| v * 1e3)
            .collect();
        let mm = MeasuredProfile::new(good.distance().to_vec(), z, None).unwrap();
        let w = mm.warnings();
        assert_eq!(w.len(), 1);
        assert!(w[0].rms > MM_RMS_LIMIT, "{}", w[0]);
        let text: String = (0..100)
            .map(|i| format!("{i},{}\n", if i == 2 { 0.7 } else { 0.0 }))
            .collect();
        let w = MeasuredProfile::parse_csv(&text).unwrap().warnings();
        assert_eq!(w.len(), 1);
        assert_eq!(w[0].line, 3);
        assert!(
            w[0].rms < MM_RMS_LIMIT && w[0].peak > MM_PEAK_LIMIT,
            "{}",
            w[0]
        );
        assert!(w[0].to_string().starts_with("line 3: the left track"));
        let grade: Vec<f64> = (0..100).map(|i| 0.08 * i as f64).collect();
        let d: Vec<f64> = (0..100).map(|i| i as f64).collect();
        assert!(
            MeasuredProfile::new(d, grade, None)
                .unwrap()
                .warnings()
                .is_empty()
        );
    }

    /// Generated text round-trips: it parses without warnings, its points
    /// equal the direct sum to the written precision (5e-7 m) at the
    /// parsed distances, the same seed gives the same text, and writing the
    /// parsed profile back and parsing again gives the same bits.
    #[test]
    fn generated_profile_round_trips() {
        let sp = spec(true);
        let text = measured_like_csv(&sp);
        assert_eq!(text, measured_like_csv(&sp));
        let p = MeasuredProfile::parse_csv(&text).unwrap();
        assert!(p.warnings().is_empty());
        let n = p.distance().len();
        assert!((n as f64 - 60.0 / 0.05).abs() < 40.0, "{n} points");
        // Rebuild the left track at the parsed (rounded) distances.
        let dn = 1.0 / sp.length;
        let (k_lo, k_hi) = (
            (ISO_BAND.0 / dn).ceil() as usize,
            (ISO_BAND.1 / dn).floor() as usize,
        );
        let mut rng = ChaCha8Rng::seed_from_u64(sp.seed);
        for _ in 0..n {
            let _ = rng.random::<f64>(); // the gaps (one more draw ends the loop)
        }
        let th: Vec<f64> = (k_lo..=k_hi).map(|_| rng.random::<f64>() * TAU).collect();
        let mut worst = 0.0f64;
        for (x, z) in p.distance().iter().zip(p.track(Track::Left).unwrap()) {
            let d: f64 = (k_lo..=k_hi)
                .zip(&th)
                .map(|(k, t)| {
                    (2.0 * dn * sp.spectrum.psd(k as f64 * dn)).sqrt()
                        * (TAU * k as f64 * dn * x + t).sin()
                })
                .sum();
            // distance rounding (≤ 5e-5 m) times the slope, plus 5e-7 m
            worst = worst.max((d - z).abs());
        }
        assert!(worst < 1e-5, "worst {worst:e}");
        let again = MeasuredProfile::parse_csv(&p.to_csv()).unwrap();
        assert_eq!(again.distance(), p.distance());
        assert_eq!(again.track(Track::Right), p.track(Track::Right));
    }

    /// The anti-alias filter: gain within 0.1 % of 1 up to half the output
    /// Nyquist and below 1e-3 (−60 dB) from the Nyquist frequency up to
    /// 1/δ − n_N (its first image); in the time domain a sine at 0.4 n_N
    /// comes through within 0.2 % and one at 1.3 n_N (which plain sampling
    /// would fold to 0.7 n_N at full amplitude) below 1e-3 of its amplitude.
    #[test]
    fn anti_alias_filter_passes_below_and_stops_above_nyquist() {
        let (h, dx) = (1e-3, 0.02); // 1 mm points, 20 mm output
        let f = AntiAlias::new(h, dx);
        assert_eq!(f.factor(), 20);
        let nyq = 0.5 / dx;
        for i in 0..=50 {
            let n = 0.5 * nyq * i as f64 / 50.0;
            assert!((f.gain(n) - 1.0).abs() < 1e-3, "n {n}: {}", f.gain(n));
        }
        for i in 0..=400 {
            let n = nyq + (1.0 / f.delta - 2.0 * nyq) * i as f64 / 400.0;
            assert!(f.gain(n).abs() < 1e-3, "n {n}: {}", f.gain(n));
        }
        let x: Vec<f64> = (0..=20_000).map(|i| i as f64 * h).collect();
        let pos: Vec<f64> = (200..800).map(|j| j as f64 * dx).collect();
        for (ratio, lo, hi) in [(0.4, 0.998, 1.002), (1.3, 0.0, 1e-3)] {
            let n = ratio * nyq;
            let z: Vec<f64> = x.iter().map(|v| (TAU * n * v).sin()).collect();
            let out = f.apply(&x, &z, &pos);
            let amp = (2.0 * out.iter().map(|v| v * v).sum::<f64>() / out.len() as f64).sqrt();
            assert!(amp >= lo && amp <= hi, "{ratio} n_N: amplitude {amp}");
            let naive: Vec<f64> = pos.iter().map(|p| (TAU * n * p).sin()).collect();
            let naive_amp =
                (2.0 * naive.iter().map(|v| v * v).sum::<f64>() / naive.len() as f64).sqrt();
            assert!(
                naive_amp > 0.95,
                "plain sampling keeps the alias: {naive_amp}"
            );
        }
        // Coarser points than the output: no filter, plain interpolation.
        assert_eq!(AntiAlias::new(0.05, 0.02).factor(), 1);
    }

    #[test]
    fn rejects_missing_right_track_and_bad_generator() {
        let p = MeasuredProfile::parse_csv("0,0\n1,0\n").unwrap();
        assert_eq!(
            MeasuredShape::new(p, Track::Right).unwrap_err().symbol,
            "track"
        );
        let s = IsoSpectrum::new(256e-6, 2.0, 0.011, 2.83).unwrap();
        assert_eq!(
            MeasuredLike::new(10.0, 1e-3, 0.5, s, false, 0)
                .unwrap_err()
                .symbol,
            "spacing_m"
        );
    }
}
