//! Signal summaries drawn in the figures: a running RMS of a time history
//! and the spatial PSD of a road segment, with log-spaced averaging of a
//! spectrum for plotting.
//!
//! **Running RMS** (trailing window of `m` samples):
//!
//! ```text
//! r_n = sqrt( (1/m_n) Σ_{j = n-m_n+1}^{n} x_j² ),   m_n = min(m, n + 1)
//! ```
//!
//! so the first `m - 1` values use the samples there are (a growing window).
//! Computed from prefix sums of `x²`, `O(N)`.
//!
//! **Spatial PSD** of a segment driven at speed `V` \[m/s\]: the Welch
//! estimate `G(f)` \[m²/Hz\] of [`crate::road::welch_psd`] (Hann windows of
//! `L` samples, 50 % overlap, one-sided, each window's mean removed), mapped
//! to spatial frequency with `n = f / V` \[cycles/m\] and
//!
//! ```text
//! Gd(n) = V G(V n)      [m³ = m²/(cycles/m)],   so that   Gd(n) dn = G(f) df,
//! ```
//!
//! the inverse of the thesis' `S(f) = S(Ω)/V` (reading notes §2). By
//! Parseval, `Σ_b Gd(n_b) Δn` with `Δn = 1/(L dt V)` is the variance of the
//! segment, less what lies below the first bin `1/(L dt)` Hz (tested).
//!
//! **Log-binned mean** for drawing: the estimate's bins are averaged in bins
//! of equal width in `log10 n` (the arithmetic mean of `Gd` and of `n` over
//! the Welch bins falling in each), which keeps the level and the slope and
//! reduces the Welch scatter at high `n` where many bins fall in one.

use crate::road::welch_psd;

/// Trailing running RMS of `x` over `window` samples (module doc); a window
/// of 0 is taken as 1.
pub fn running_rms(x: &[f64], window: usize) -> Vec<f64> {
    let m = window.max(1);
    let mut prefix = Vec::with_capacity(x.len() + 1);
    prefix.push(0.0f64);
    let mut acc = 0.0f64;
    for v in x {
        acc += v * v;
        prefix.push(acc);
    }
    (0..x.len())
        .map(|n| {
            let lo = (n + 1).saturating_sub(m);
            let count = (n + 1 - lo) as f64;
            ((prefix[n + 1] - prefix[lo]) / count).max(0.0).sqrt()
        })
        .collect()
}

/// Welch spatial PSD of `x` sampled every `dt` \[s\] at speed `speed`
/// \[m/s\], windows of `nperseg` samples (module doc). Returns
/// `(n [cycles/m], Gd(n) [m³])` for the bins `1..nperseg/2`; empty when `x`
/// is shorter than one window.
pub fn spatial_welch(x: &[f64], dt: f64, speed: f64, nperseg: usize) -> (Vec<f64>, Vec<f64>) {
    if x.len() < nperseg || nperseg < 4 {
        return (vec![], vec![]);
    }
    let (f, g) = welch_psd(x, dt, nperseg);
    let n = f.iter().map(|f| f / speed).collect();
    let gd = g.iter().map(|g| g * speed).collect();
    (n, gd)
}

/// Averages `(x, y)` in bins of `1 / per_decade` decade of `x` (module
/// doc): one `(mean x, mean y)` per non-empty bin, in order. Points with
/// `x <= 0` or a non-finite value are dropped.
pub fn log_bin_mean(x: &[f64], y: &[f64], per_decade: f64) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = vec![];
    let mut cur: Option<(i64, f64, f64, usize)> = None;
    for (&a, &b) in x.iter().zip(y) {
        if !(a > 0.0 && a.is_finite() && b.is_finite()) {
            continue;
        }
        let bin = (a.log10() * per_decade).floor() as i64;
        match cur.as_mut() {
            Some((k, sx, sy, c)) if *k == bin => {
                *sx += a;
                *sy += b;
                *c += 1;
            }
            _ => {
                if let Some((_, sx, sy, c)) = cur.take() {
                    out.push((sx / c as f64, sy / c as f64));
                }
                cur = Some((bin, a, b, 1));
            }
        }
    }
    if let Some((_, sx, sy, c)) = cur {
        out.push((sx / c as f64, sy / c as f64));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// A sine of amplitude 2 with a window of exactly 10 periods: every
    /// full-window value is 2/√2 (1e-9 relative); a point inside the first
    /// window equals the direct mean over the samples there (1e-12).
    #[test]
    fn running_rms_of_a_sine() {
        let per = 100usize;
        let x: Vec<f64> = (0..5_000)
            .map(|i| 2.0 * (TAU * i as f64 / per as f64 + 0.3).sin())
            .collect();
        let r = running_rms(&x, 10 * per);
        for v in &r[10 * per..] {
            assert!((v / 2f64.sqrt() - 1.0).abs() < 1e-9, "{v}");
        }
        let direct = (x[..37].iter().map(|v| v * v).sum::<f64>() / 37.0).sqrt();
        assert!((r[36] / direct - 1.0).abs() < 1e-12);
        assert_eq!(running_rms(&[3.0, -4.0], 0), vec![3.0, 4.0]);
    }

    /// Parseval: the integral of the Welch spatial PSD of 40 sinusoids of
    /// random phase and frequency (all well above the first bin) equals
    /// their variance Σ A²/2 within 1 %; the PSD of one sinusoid of
    /// temporal frequency f0 peaks at n = f0 / V.
    #[test]
    fn spatial_welch_keeps_the_variance() {
        let (dt, speed, nper) = (1e-2, 25.0, 1024usize);
        let mut state = 99u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let comps: Vec<(f64, f64, f64)> = (0..40)
            .map(|_| (0.5 + next(), 1.0 + 30.0 * next(), TAU * next()))
            .collect();
        let x: Vec<f64> = (0..200_000)
            .map(|i| {
                let t = i as f64 * dt;
                comps
                    .iter()
                    .map(|(a, f, th)| a * (TAU * f * t + th).sin())
                    .sum()
            })
            .collect();
        let variance: f64 = comps.iter().map(|(a, _, _)| a * a / 2.0).sum();
        let (n, gd) = spatial_welch(&x, dt, speed, nper);
        let dn = 1.0 / (nper as f64 * dt * speed);
        assert!((n[1] - n[0] - dn).abs() < 1e-12);
        let integral: f64 = gd.iter().sum::<f64>() * dn;
        assert!(
            (integral / variance - 1.0).abs() < 0.01,
            "{integral} vs {variance}"
        );
        let one: Vec<f64> = (0..50_000)
            .map(|i| (TAU * 10.0 * i as f64 * dt).sin())
            .collect();
        let (n, gd) = spatial_welch(&one, dt, speed, nper);
        let peak = (0..gd.len())
            .max_by(|&a, &b| gd[a].total_cmp(&gd[b]))
            .unwrap();
        assert!((n[peak] - 10.0 / speed).abs() <= dn, "{}", n[peak]);
        assert!(spatial_welch(&one[..100], dt, speed, nper).0.is_empty());
    }

    /// Bins of a tenth of a decade: a power law `y = x^-2` sampled on a
    /// linear grid keeps its slope (fit within 0.02) and the bin means lie
    /// inside their bins.
    #[test]
    fn log_bins_keep_a_power_law() {
        let x: Vec<f64> = (1..10_000).map(|i| i as f64 * 1e-3).collect();
        let y: Vec<f64> = x.iter().map(|v| v.powi(-2)).collect();
        let b = log_bin_mean(&x, &y, 10.0);
        // Forty decade-tenths, less the lowest ones no grid point falls in.
        assert!((35..=40).contains(&b.len()), "{}", b.len());
        let (p, q) = (b[5], b[b.len() - 2]);
        let slope = (q.1.ln() - p.1.ln()) / (q.0.ln() - p.0.ln());
        assert!((slope + 2.0).abs() < 0.02, "{slope}");
        assert!(b.windows(2).all(|w| w[1].0 > w[0].0));
    }
}
