//! Frequency-domain evaluation of the quarter car: FRFs, response PSDs and
//! band RMS values.
//!
//! **FRFs** (thesis eq. 2.7 at `s = jω`, reading notes §1). With
//! `a = ks + jω cs`, `d1 = a - ω² ms`, `d2 = a + kt - ω² mus` and
//! `Δ = d1 d2 - a²`:
//!
//! ```text
//! Xs/R  = a kt / Δ           Xus/R = d1 kt / Δ
//! Z/R   = (Xs - Xus)/R = ω² ms kt / Δ        (suspension deflection)
//! Y/R   = (Xus - R)/R  = (d1 kt - Δ) / Δ     (tire deflection)
//! As/R  = -ω² Xs/R        Aus/R = -ω² Xus/R   (accelerations)
//! ```
//!
//! **Response PSDs and RMS**: `G_out(f) = |H(f)|² G_road(f)` and
//! `rms = sqrt(∫_band G_out df)`. Comfort (objective 1) is the
//! one-third-octave weighted sum `sqrt(Σ_i (W_i a_i)²)` of eq. 3.1; the
//! continuous-`Wk` weighted RMS `sqrt(∫ |Wk|² G_as df)` is also given, as the
//! frequency-domain twin of the time-domain filter.
//!
//! **Quadrature.** The band is cut at every one-third-octave band edge and at
//! the road spectrum's kink `f = Ω0 V`, so every integrand is smooth on each
//! piece; each piece gets panels of equal width in `ln f` and a 4-point
//! Gauss–Legendre rule on each panel (in `u = ln f`, `df = f du`). The road
//! PSD, the quadrature weights and the band weights are folded into one
//! [`SpectralGrid`], so evaluating a design costs about 40 flops and one
//! division per node and no transcendental function.

use crate::iso2631::{BAND_EDGES, WK_THIRD_OCTAVE, third_octave_weight_sq, wk_gain};
use crate::road::{Band, OMEGA0, RoadInput};
use crate::vehicle::QuarterCar;
use rustfft::num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Complex FRFs of every output at one frequency, per metre of road
/// elevation (displacements dimensionless, accelerations in 1/s²).
#[derive(Debug, Clone, Copy)]
pub struct Frf {
    /// Sprung displacement `Xs/R`.
    pub xs: Complex64,
    /// Unsprung displacement `Xus/R`.
    pub xus: Complex64,
    /// Suspension deflection `Z/R`.
    pub z: Complex64,
    /// Tire deflection `Y/R`.
    pub y: Complex64,
    /// Sprung acceleration `As/R` \[1/s²\].
    pub accel_s: Complex64,
    /// Unsprung acceleration `Aus/R` \[1/s²\].
    pub accel_us: Complex64,
}

/// FRFs of `car` at frequency `f` \[Hz\] (module doc for the formulas).
pub fn frf(car: &QuarterCar, f: f64) -> Frf {
    let (ms, mus, kt) = (car.vehicle.ms(), car.vehicle.mus(), car.vehicle.kt());
    let (ks, cs) = (car.suspension.ks(), car.suspension.cs());
    let w = TAU * f;
    let w2 = w * w;
    let a = Complex64::new(ks, w * cs);
    let d1 = a - w2 * ms;
    let d2 = a + kt - w2 * mus;
    let det = d1 * d2 - a * a;
    let xs = a * kt / det;
    let xus = d1 * kt / det;
    Frf {
        xs,
        xus,
        z: Complex64::new(w2 * ms * kt, 0.0) / det,
        y: (d1 * kt - det) / det,
        accel_s: -w2 * xs,
        accel_us: -w2 * xus,
    }
}

/// Frequency-domain RMS metrics of one design on one road, band-limited.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FdMetrics {
    /// Unweighted RMS sprung acceleration \[m/s²\] (Tables 4-4..4-30).
    pub sprung_accel_rms: f64,
    /// One-third-octave `Wk`-weighted RMS sprung acceleration \[m/s²\]
    /// (objective 1, eq. 3.1).
    pub sprung_accel_weighted_rms: f64,
    /// Continuous-`Wk`-weighted RMS sprung acceleration \[m/s²\].
    pub sprung_accel_wk_rms: f64,
    /// RMS suspension deflection \[m\] (objective 2).
    pub suspension_deflection_rms: f64,
    /// RMS tire deflection \[m\] (objective 3).
    pub tire_deflection_rms: f64,
    /// RMS unsprung acceleration \[m/s²\] (the controller's signal).
    pub unsprung_accel_rms: f64,
    /// Undamped sprung natural frequency \[Hz\] (objective 4).
    pub natural_frequency_hz: f64,
}

/// Quadrature nodes for one road input over one band, with the road PSD and
/// weights folded in (module doc). Build once, evaluate many designs.
#[derive(Debug, Clone)]
pub struct SpectralGrid {
    /// ω² at each node \[rad²/s²\].
    w2: Vec<f64>,
    /// ω at each node \[rad/s\].
    w: Vec<f64>,
    /// Quadrature weight × road PSD \[m²\].
    q: Vec<f64>,
    /// Third-octave weight² × quadrature weight × road PSD \[m²\].
    qt: Vec<f64>,
    /// |Wk|² × quadrature weight × road PSD \[m²\].
    qk: Vec<f64>,
    road: RoadInput,
    band: Band,
}

/// 4-point Gauss–Legendre nodes and weights on [-1, 1].
const GL4: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
];

impl SpectralGrid {
    /// Default node count: 4,000 (1,000 Gauss–Legendre panels). The RMS
    /// values converge to better than 1e-6 relative at this size (tested
    /// against a 16× finer grid).
    pub const DEFAULT_NODES: usize = 4000;

    /// Builds the grid for `road` over `band` with about `nodes` nodes.
    pub fn new(road: RoadInput, band: Band, nodes: usize) -> Self {
        let mut cuts = vec![band.lo, band.hi];
        for &(fc, _) in WK_THIRD_OCTAVE.iter() {
            cuts.push(BAND_EDGES.0 * fc);
            cuts.push(BAND_EDGES.1 * fc);
        }
        cuts.push(OMEGA0 * road.speed());
        cuts.retain(|&c| c >= band.lo && c <= band.hi);
        cuts.sort_by(f64::total_cmp);
        cuts.dedup_by(|a, b| (*a / *b - 1.0).abs() < 1e-12);
        let total = (band.hi / band.lo).ln();
        let panels_total = (nodes / 4).max(cuts.len());
        let cap = nodes.max(4 * cuts.len());
        let (mut w2, mut w, mut q, mut qt, mut qk) = (
            Vec::with_capacity(cap),
            Vec::with_capacity(cap),
            Vec::with_capacity(cap),
            Vec::with_capacity(cap),
            Vec::with_capacity(cap),
        );
        for pair in cuts.windows(2) {
            let (ua, ub) = (pair[0].ln(), pair[1].ln());
            let panels = (((ub - ua) / total) * panels_total as f64).round().max(1.0) as usize;
            let h = (ub - ua) / panels as f64;
            // Piecewise-constant third-octave weight on this piece: sample it
            // at the piece's midpoint (pieces never straddle a band edge).
            let wt = third_octave_weight_sq((0.5 * (ua + ub)).exp());
            for p in 0..panels {
                let mid = ua + (p as f64 + 0.5) * h;
                for &(x, gw) in &GL4 {
                    let u = mid + 0.5 * h * x;
                    let f = u.exp();
                    let om = TAU * f;
                    let weight = 0.5 * h * gw * f * road.psd(f);
                    w.push(om);
                    w2.push(om * om);
                    q.push(weight);
                    qt.push(weight * wt);
                    qk.push(weight * wk_gain(f).powi(2));
                }
            }
        }
        Self {
            w2,
            w,
            q,
            qt,
            qk,
            road,
            band,
        }
    }

    /// Number of quadrature nodes.
    pub fn len(&self) -> usize {
        self.w.len()
    }

    /// Whether the grid has no nodes (never, for a valid band).
    pub fn is_empty(&self) -> bool {
        self.w.is_empty()
    }

    /// The road this grid integrates against.
    pub fn road(&self) -> RoadInput {
        self.road
    }

    /// The band this grid covers.
    pub fn band(&self) -> Band {
        self.band
    }

    /// All frequency-domain metrics of `car` on this grid's road.
    pub fn evaluate(&self, car: &QuarterCar) -> FdMetrics {
        let (ms, mus, kt) = (car.vehicle.ms(), car.vehicle.mus(), car.vehicle.kt());
        let (ks, cs) = (car.suspension.ks(), car.suspension.cs());
        let [[s_as], [s_at], [s_ak], [s_z], [s_y], [s_au]] =
            sums_lanes(self, ms, mus, kt, [ks], [cs]);
        FdMetrics {
            sprung_accel_rms: s_as.sqrt(),
            sprung_accel_weighted_rms: s_at.sqrt(),
            sprung_accel_wk_rms: s_ak.sqrt(),
            suspension_deflection_rms: s_z.sqrt(),
            tire_deflection_rms: s_y.sqrt(),
            unsprung_accel_rms: s_au.sqrt(),
            natural_frequency_hz: car.sprung_natural_frequency_hz(),
        }
    }
}

/// Designs evaluated side by side by [`SpectralGrid::evaluate_many`].
const LANES: usize = 4;

/// The six integrals of the module doc for `L` designs of one vehicle at
/// once, `[s_as, s_at, s_ak, s_z, s_y, s_au]` per lane: at each node `ω`
/// the squared moduli of the sprung acceleration, suspension and tire
/// deflection and unsprung acceleration responses to the road, from the
/// closed-form 2-DOF determinant `Δ = d1 d2 − a²`, times the node's
/// weight × road PSD (and the third-octave or `Wk` weight).
///
/// Each lane is plain IEEE-754 arithmetic in a fixed order (no fused
/// multiply-add), so lane `l` of any `L` gives the same bits as `L = 1`:
/// the lanes only let the compiler keep several independent dependency
/// chains busy per node. `L = 1` is [`SpectralGrid::evaluate`]'s own kernel.
#[inline(always)]
fn sums_lanes<const L: usize>(
    g: &SpectralGrid,
    ms: f64,
    mus: f64,
    kt: f64,
    ks: [f64; L],
    cs: [f64; L],
) -> [[f64; L]; 6] {
    let kt2 = kt * kt;
    let mut acc = [[0.0f64; L]; 6];
    for i in 0..g.w.len() {
        let (w, w2, q, qt, qk) = (g.w[i], g.w2[i], g.q[i], g.qt[i], g.qk[i]);
        for l in 0..L {
            let (ks, cs) = (ks[l], cs[l]);
            let ai = w * cs;
            let d1r = ks - w2 * ms;
            let d2r = ks + kt - w2 * mus;
            let det_r = d1r * d2r - ks * ks;
            let det_i = ai * (d1r + d2r) - 2.0 * ks * ai;
            let inv = 1.0 / (det_r * det_r + det_i * det_i);
            let a2 = ks * ks + ai * ai;
            let d12 = d1r * d1r + ai * ai;
            let xs2 = a2 * kt2 * inv;
            let xus2 = d12 * kt2 * inv;
            let z2 = w2 * w2 * ms * ms * kt2 * inv;
            let yr = d1r * kt - det_r;
            let yi = ai * kt - det_i;
            let y2 = (yr * yr + yi * yi) * inv;
            let acc_s = w2 * w2 * xs2;
            acc[0][l] += acc_s * q;
            acc[1][l] += acc_s * qt;
            acc[2][l] += acc_s * qk;
            acc[3][l] += z2 * q;
            acc[4][l] += y2 * q;
            acc[5][l] += w2 * w2 * xus2 * q;
        }
    }
    acc
}

/// [`sums_lanes`] written with AVX2 intrinsics (four f64 per register).
/// Only plain vector adds, subtracts, multiplies and divides — no FMA — in
/// the scalar kernel's order, so every lane equals the scalar result bit
/// for bit.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn sums_lanes_avx2(
    g: &SpectralGrid,
    ms: f64,
    mus: f64,
    kt: f64,
    ks: [f64; LANES],
    cs: [f64; LANES],
) -> [[f64; LANES]; 6] {
    use std::arch::x86_64::*;
    let kt2 = kt * kt;
    let ksv = _mm256_set_pd(ks[3], ks[2], ks[1], ks[0]);
    let csv = _mm256_set_pd(cs[3], cs[2], cs[1], cs[0]);
    let ksks = _mm256_mul_pd(ksv, ksv);
    let (msv, musv, ktv, kt2v) = (
        _mm256_set1_pd(ms),
        _mm256_set1_pd(mus),
        _mm256_set1_pd(kt),
        _mm256_set1_pd(kt2),
    );
    let (one, two) = (_mm256_set1_pd(1.0), _mm256_set1_pd(2.0));
    let two_ks = _mm256_mul_pd(two, ksv);
    let ks_kt = _mm256_add_pd(ksv, ktv);
    let mut acc = [_mm256_setzero_pd(); 6];
    for i in 0..g.w.len() {
        let w = _mm256_set1_pd(g.w[i]);
        let w2 = _mm256_set1_pd(g.w2[i]);
        let ai = _mm256_mul_pd(w, csv);
        let d1r = _mm256_sub_pd(ksv, _mm256_mul_pd(w2, msv));
        let d2r = _mm256_sub_pd(ks_kt, _mm256_mul_pd(w2, musv));
        let det_r = _mm256_sub_pd(_mm256_mul_pd(d1r, d2r), ksks);
        let det_i = _mm256_sub_pd(
            _mm256_mul_pd(ai, _mm256_add_pd(d1r, d2r)),
            _mm256_mul_pd(two_ks, ai),
        );
        let inv = _mm256_div_pd(
            one,
            _mm256_add_pd(_mm256_mul_pd(det_r, det_r), _mm256_mul_pd(det_i, det_i)),
        );
        let aiai = _mm256_mul_pd(ai, ai);
        let a2 = _mm256_add_pd(ksks, aiai);
        let d12 = _mm256_add_pd(_mm256_mul_pd(d1r, d1r), aiai);
        let xs2 = _mm256_mul_pd(_mm256_mul_pd(a2, kt2v), inv);
        let xus2 = _mm256_mul_pd(_mm256_mul_pd(d12, kt2v), inv);
        // w2 * w2 * ms * ms * kt2 * inv, left to right as in the scalar code.
        let w4 = _mm256_mul_pd(w2, w2);
        let z2 = _mm256_mul_pd(
            _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(w4, msv), msv), kt2v),
            inv,
        );
        let yr = _mm256_sub_pd(_mm256_mul_pd(d1r, ktv), det_r);
        let yi = _mm256_sub_pd(_mm256_mul_pd(ai, ktv), det_i);
        let y2 = _mm256_mul_pd(
            _mm256_add_pd(_mm256_mul_pd(yr, yr), _mm256_mul_pd(yi, yi)),
            inv,
        );
        let acc_s = _mm256_mul_pd(w4, xs2);
        let (q, qt, qk) = (
            _mm256_set1_pd(g.q[i]),
            _mm256_set1_pd(g.qt[i]),
            _mm256_set1_pd(g.qk[i]),
        );
        acc[0] = _mm256_add_pd(acc[0], _mm256_mul_pd(acc_s, q));
        acc[1] = _mm256_add_pd(acc[1], _mm256_mul_pd(acc_s, qt));
        acc[2] = _mm256_add_pd(acc[2], _mm256_mul_pd(acc_s, qk));
        acc[3] = _mm256_add_pd(acc[3], _mm256_mul_pd(z2, q));
        acc[4] = _mm256_add_pd(acc[4], _mm256_mul_pd(y2, q));
        acc[5] = _mm256_add_pd(acc[5], _mm256_mul_pd(_mm256_mul_pd(w4, xus2), q));
    }
    let mut out = [[0.0; LANES]; 6];
    for (o, a) in out.iter_mut().zip(acc) {
        // SAFETY: `o` is four f64, exactly one unaligned 256-bit store.
        unsafe { _mm256_storeu_pd(o.as_mut_ptr(), a) };
    }
    out
}

impl SpectralGrid {
    /// [`SpectralGrid::evaluate`] for many suspensions of one vehicle:
    /// element `k` of the result is bit-identical to
    /// `self.evaluate(&QuarterCar::new(*vehicle, designs[k]))` (tested),
    /// computed four designs per pass over the nodes (with AVX2 where the
    /// CPU has it). The grid, the GA populations and the selection's cap
    /// checks evaluate thousands of designs on one grid; this is their path.
    pub fn evaluate_many(
        &self,
        vehicle: &crate::vehicle::Vehicle,
        designs: &[crate::vehicle::Suspension],
    ) -> Vec<FdMetrics> {
        let (ms, mus, kt) = (vehicle.ms(), vehicle.mus(), vehicle.kt());
        #[cfg(target_arch = "x86_64")]
        let avx2 = std::arch::is_x86_feature_detected!("avx2");
        let mut out = Vec::with_capacity(designs.len());
        for chunk in designs.chunks(LANES) {
            // A short last chunk repeats its last design in the spare lanes.
            let pick = |l: usize| chunk[l.min(chunk.len() - 1)];
            let ks = std::array::from_fn(|l| pick(l).ks());
            let cs = std::array::from_fn(|l| pick(l).cs());
            #[cfg(target_arch = "x86_64")]
            // SAFETY: AVX2 support was checked at run time just above.
            let acc = if avx2 {
                unsafe { sums_lanes_avx2(self, ms, mus, kt, ks, cs) }
            } else {
                sums_lanes(self, ms, mus, kt, ks, cs)
            };
            #[cfg(not(target_arch = "x86_64"))]
            let acc = sums_lanes(self, ms, mus, kt, ks, cs);
            for (l, &s) in chunk.iter().enumerate() {
                out.push(FdMetrics {
                    sprung_accel_rms: acc[0][l].sqrt(),
                    sprung_accel_weighted_rms: acc[1][l].sqrt(),
                    sprung_accel_wk_rms: acc[2][l].sqrt(),
                    suspension_deflection_rms: acc[3][l].sqrt(),
                    tire_deflection_rms: acc[4][l].sqrt(),
                    unsprung_accel_rms: acc[5][l].sqrt(),
                    natural_frequency_hz: QuarterCar::new(*vehicle, s)
                        .sprung_natural_frequency_hz(),
                });
            }
        }
        out
    }
}

/// Convenience: metrics of `car` on `road` over the thesis band at the
/// default grid size.
pub fn metrics(car: &QuarterCar, road: RoadInput) -> FdMetrics {
    SpectralGrid::new(road, Band::THESIS, SpectralGrid::DEFAULT_NODES).evaluate(car)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::{Suspension, Vehicle};
    use nalgebra::{SMatrix, SVector};

    fn car(ms: f64, ks: f64, cs: f64) -> QuarterCar {
        QuarterCar::new(
            Vehicle::new(ms, 45.45, 170e3).unwrap(),
            Suspension::new(ks, cs).unwrap(),
        )
    }

    /// The batched evaluator gives every design exactly the scalar
    /// kernel's bits, for full and short chunks (7 designs: 4 + 3).
    #[test]
    fn evaluate_many_is_bit_identical_to_evaluate() {
        let v = Vehicle::new(504.5, 45.45, 170e3).unwrap();
        let road = RoadInput::new(64e-6, 100.0 / 3.6).unwrap();
        let g = SpectralGrid::new(road, Band::THESIS, 4000);
        let designs: Vec<Suspension> = [
            (10e3, 500.0),
            (22e3, 2500.0),
            (35.2e3, 3000.0),
            (60e3, 300.0),
            (15e3, 4000.0),
            (47e3, 1234.5),
            (30e3, 2000.0),
        ]
        .iter()
        .map(|&(k, c)| Suspension::new(k, c).unwrap())
        .collect();
        let many = g.evaluate_many(&v, &designs);
        assert_eq!(many.len(), designs.len());
        for (s, m) in designs.iter().zip(&many) {
            let one = g.evaluate(&QuarterCar::new(v, *s));
            let bits = |m: &FdMetrics| {
                [
                    m.sprung_accel_rms,
                    m.sprung_accel_weighted_rms,
                    m.sprung_accel_wk_rms,
                    m.suspension_deflection_rms,
                    m.tire_deflection_rms,
                    m.unsprung_accel_rms,
                    m.natural_frequency_hz,
                ]
                .map(f64::to_bits)
            };
            assert_eq!(bits(m), bits(&one), "{s:?}");
        }
    }

    /// The fused evaluator against the plain complex FRF (second method):
    /// integrate |H|² G with the same nodes, 1e-10 relative.
    #[test]
    fn fused_kernel_matches_complex_frf() {
        let c = car(504.5, 22000.0, 2500.0);
        let road = RoadInput::new(64e-6, 100.0 / 3.6).unwrap();
        let g = SpectralGrid::new(road, Band::THESIS, 4000);
        let m = g.evaluate(&c);
        let mut s = [0.0; 4];
        for i in 0..g.len() {
            let h = frf(&c, g.w[i] / TAU);
            s[0] += h.accel_s.norm_sqr() * g.q[i];
            s[1] += h.z.norm_sqr() * g.q[i];
            s[2] += h.y.norm_sqr() * g.q[i];
            s[3] += h.accel_us.norm_sqr() * g.q[i];
        }
        let r = [
            m.sprung_accel_rms,
            m.suspension_deflection_rms,
            m.tire_deflection_rms,
            m.unsprung_accel_rms,
        ];
        for k in 0..4 {
            assert!(
                (r[k] / s[k].sqrt() - 1.0).abs() < 1e-10,
                "{k}: {} vs {}",
                r[k],
                s[k].sqrt()
            );
        }
    }

    /// Grid convergence: 4,000 nodes against 64,000, 1e-6 relative.
    #[test]
    fn quadrature_converged() {
        let c = car(454.5, 26400.0, 3000.0);
        let road = RoadInput::new(256e-6, 100.0 / 3.6).unwrap();
        let a = SpectralGrid::new(road, Band::THESIS, 4000).evaluate(&c);
        let b = SpectralGrid::new(road, Band::THESIS, 64000).evaluate(&c);
        for (x, y) in [
            (a.sprung_accel_rms, b.sprung_accel_rms),
            (a.sprung_accel_weighted_rms, b.sprung_accel_weighted_rms),
            (a.suspension_deflection_rms, b.suspension_deflection_rms),
            (a.tire_deflection_rms, b.tire_deflection_rms),
            (a.unsprung_accel_rms, b.unsprung_accel_rms),
        ] {
            assert!((x / y - 1.0).abs() < 1e-6, "{x} vs {y}");
        }
    }

    /// Analytic reference: for road *velocity* white noise (PSD ∝ f⁻², the
    /// ISO form with the Ω0 kink moved out of the band) the stationary
    /// covariance `P` of the state `[xs-r, vs, xus-r, vus]` solves the
    /// Lyapunov equation `A P + P Aᵀ + q B Bᵀ = 0` with `q = G_v/2`
    /// (one-sided `G_v`). Its suspension and tire deflection variances must
    /// equal the spectral integral over a band wide enough to hold all the
    /// response (1e-4–1e4 Hz). Tolerance 1e-4 relative.
    #[test]
    fn matches_lyapunov_for_white_velocity_input() {
        let c = car(454.5, 26400.0, 3000.0);
        // G(f) = S0 Ω0² V / f² holds for f <= Ω0 V: a (fictitious) speed
        // of 1e8 m/s moves the kink to 1.6e7 Hz, above the band, whose upper
        // edge 1e6 Hz leaves a tire-deflection tail below 1e-5 relative.
        let v = 1e8;
        let s0 = 1e-9;
        let road = RoadInput::new(s0, v).unwrap();
        let band = Band::new(1e-4, 1e6).unwrap();
        let m = SpectralGrid::new(road, band, 100_000).evaluate(&c);
        let gv = TAU * TAU * s0 * OMEGA0 * OMEGA0 * v; // one-sided velocity PSD
        let (ms, mus, kt, ks, cs) = (454.5, 45.45, 170e3, 26400.0, 3000.0);
        // state e = [xs - r, vs, xus - r, vus], input w = r'
        #[rustfmt::skip]
        let a = SMatrix::<f64, 4, 4>::from_row_slice(&[
            0.0, 1.0, 0.0, 0.0,
            -ks / ms, -cs / ms, ks / ms, cs / ms,
            0.0, 0.0, 0.0, 1.0,
            ks / mus, cs / mus, -(ks + kt) / mus, -cs / mus,
        ]);
        let b = SVector::<f64, 4>::new(-1.0, 0.0, -1.0, 0.0);
        let q = gv / 2.0;
        // vec(A P + P Aᵀ) = (I⊗A + A⊗I) vec(P)
        let eye = SMatrix::<f64, 4, 4>::identity();
        let kron = |x: &SMatrix<f64, 4, 4>, y: &SMatrix<f64, 4, 4>| {
            let mut k = SMatrix::<f64, 16, 16>::zeros();
            for i in 0..4 {
                for j in 0..4 {
                    for p in 0..4 {
                        for r in 0..4 {
                            k[(4 * i + p, 4 * j + r)] = x[(i, j)] * y[(p, r)];
                        }
                    }
                }
            }
            k
        };
        let lhs = kron(&eye, &a) + kron(&a, &eye);
        let rhs_m = -(b * b.transpose()) * q;
        let rhs = SVector::<f64, 16>::from_iterator(rhs_m.transpose().iter().copied());
        let p = lhs.lu().solve(&rhs).unwrap();
        let pm = SMatrix::<f64, 4, 4>::from_iterator(p.iter().copied()).transpose();
        let var_z = pm[(0, 0)] - 2.0 * pm[(0, 2)] + pm[(2, 2)];
        let var_y = pm[(2, 2)];
        assert!(
            (m.suspension_deflection_rms.powi(2) / var_z - 1.0).abs() < 1e-4,
            "z: {} vs {}",
            m.suspension_deflection_rms.powi(2),
            var_z
        );
        assert!(
            (m.tire_deflection_rms.powi(2) / var_y - 1.0).abs() < 1e-4,
            "y: {} vs {}",
            m.tire_deflection_rms.powi(2),
            var_y
        );
    }

    /// RMS values scale with sqrt(S0) (linearity).
    #[test]
    fn rms_scales_with_sqrt_roughness() {
        let c = car(504.5, 26400.0, 3000.0);
        let a = metrics(&c, RoadInput::new(16e-6, 27.0).unwrap());
        let b = metrics(&c, RoadInput::new(64e-6, 27.0).unwrap());
        assert!((b.tire_deflection_rms / a.tire_deflection_rms - 2.0).abs() < 1e-12);
        assert!((b.sprung_accel_weighted_rms / a.sprung_accel_weighted_rms - 2.0).abs() < 1e-12);
    }
}
