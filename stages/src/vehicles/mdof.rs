//! Linear multi-degree-of-freedom ride models: the common core of the half
//! and full car.
//!
//! **Equations of motion** about static equilibrium, generalised
//! coordinates `q` (n of them), road inputs `r` (m wheel paths):
//!
//! ```text
//! M q'' + C q' + K q = B r
//! ```
//!
//! `M` diagonal (masses \[kg\] and inertias \[kg·m²\]), `K` \[N/m, N·m/rad\]
//! and `C` \[N·s/m, …\] symmetric, `B` the generalised force per metre of
//! each input (the tyre stiffness at its wheel; tyres have no damping, as in
//! the quarter car, reading notes §1).
//!
//! **Frequency response**: `(K − ω² M + jω C) Q(ω) = B R(ω)`, solved by LU
//! with partial pivoting at each frequency ([`Mdof::response`]).
//!
//! **Exact discretisation** (first-order hold on every input, the scheme of
//! [`crate::sim::Discrete`] for m inputs). With `x = [q; q']` (2n states),
//! `A = [[0, I], [−M⁻¹K, −M⁻¹C]]`, `G = [0; M⁻¹B]` and step `h`, the
//! `(2n + 2m)`-square exponential
//!
//! ```text
//! exp([[A h, G h, 0], [0, 0, I_m], [0, 0, 0]]) = [[Φ, Γ1, Γ2], [0, I, I], [0, 0, I]]
//! x[k+1] = Φ x[k] + Γ1 r[k] + Γ2 (r[k+1] − r[k])
//! ```
//!
//! is exact for inputs linear between samples (nalgebra's Padé
//! scaling-and-squaring `exp`).
//!
//! **Stationary start** ([`Mdof::stationary_state`]): for inputs
//! `r_j(t) = o_j + Σ_k Im(c_jk e^{jω_k t})` (their initial stretch, see
//! [`super::track::Spectrum`]) the steady response at `t = 0` is
//! `q(0) = K⁻¹ B o + Σ_k Im(Q_k)`, `q'(0) = Σ_k Im(jω_k Q_k)` with
//! `Q_k = (K − ω_k² M + jω_k C)⁻¹ B c_k`, as [`crate::sim::stationary_state`]
//! does for the quarter car.

use super::track::Spectrum;
use nalgebra::{DMatrix, DVector};
use rustfft::num_complex::Complex64;
use std::f64::consts::TAU;

/// A linear ride model `M q'' + C q' + K q = B r` (module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct Mdof {
    mass: Vec<f64>,
    k: DMatrix<f64>,
    c: DMatrix<f64>,
    input: DMatrix<f64>,
}

impl Mdof {
    /// Assembles a model from the diagonal of `M` (each > 0), `K`, `C`
    /// (n × n) and `B` (n × m). The callers (half car, full car) build these
    /// from validated parameters, so no further checks are made.
    pub fn new(mass: Vec<f64>, k: DMatrix<f64>, c: DMatrix<f64>, input: DMatrix<f64>) -> Self {
        debug_assert!(mass.iter().all(|&m| m > 0.0));
        debug_assert_eq!(k.shape(), (mass.len(), mass.len()));
        debug_assert_eq!(c.shape(), k.shape());
        debug_assert_eq!(input.nrows(), mass.len());
        Self { mass, k, c, input }
    }

    /// Number of generalised coordinates `n`.
    pub fn dofs(&self) -> usize {
        self.mass.len()
    }

    /// Number of road inputs `m`.
    pub fn inputs(&self) -> usize {
        self.input.ncols()
    }

    /// Diagonal of the mass matrix.
    pub fn mass(&self) -> &[f64] {
        &self.mass
    }

    /// Stiffness matrix `K`.
    pub fn stiffness(&self) -> &DMatrix<f64> {
        &self.k
    }

    /// Damping matrix `C`.
    pub fn damping(&self) -> &DMatrix<f64> {
        &self.c
    }

    /// Input matrix `B` \[N/m\].
    pub fn input_matrix(&self) -> &DMatrix<f64> {
        &self.input
    }

    /// Complex amplitudes `Q` of the coordinates for input amplitudes `r`
    /// (length m) at `f` \[Hz\]: `(K − ω² M + jω C) Q = B r`.
    pub fn response(&self, f: f64, r: &[Complex64]) -> DVector<Complex64> {
        let n = self.dofs();
        let w = TAU * f;
        let mut z = DMatrix::<Complex64>::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                z[(i, j)] = Complex64::new(self.k[(i, j)], w * self.c[(i, j)]);
            }
            z[(i, i)].re -= w * w * self.mass[i];
        }
        let mut rhs = DVector::<Complex64>::zeros(n);
        for i in 0..n {
            for (j, rj) in r.iter().enumerate() {
                rhs[i] += *rj * self.input[(i, j)];
            }
        }
        // K − ω²M + jωC is non-singular for a grounded, damped model; a
        // singular matrix (undamped resonance hit exactly) gives NaN, which
        // the callers' objectives map to the worst value.
        z.lu()
            .solve(&rhs)
            .unwrap_or_else(|| DVector::from_element(n, Complex64::new(f64::NAN, f64::NAN)))
    }

    /// Generalised accelerations `q'' = M⁻¹ (B r − K q − C q')` for the state
    /// `x = [q; q']` and inputs `r`, into `out` (length n).
    pub fn accelerations(&self, x: &[f64], r: &[f64], out: &mut [f64]) {
        let n = self.dofs();
        for (i, o) in out.iter_mut().enumerate().take(n) {
            let mut f = 0.0;
            for j in 0..n {
                f -= self.k[(i, j)] * x[j] + self.c[(i, j)] * x[n + j];
            }
            for (j, rj) in r.iter().enumerate() {
                f += self.input[(i, j)] * rj;
            }
            *o = f / self.mass[i];
        }
    }

    /// The exact first-order-hold discretisation at step `dt` \[s\] (module
    /// doc).
    pub fn discretise(&self, dt: f64) -> Discrete {
        let (n, m) = (self.dofs(), self.inputs());
        let ns = 2 * n;
        let size = ns + 2 * m;
        let mut big = DMatrix::<f64>::zeros(size, size);
        for i in 0..n {
            big[(i, n + i)] = dt;
            for j in 0..n {
                big[(n + i, j)] = -self.k[(i, j)] / self.mass[i] * dt;
                big[(n + i, n + j)] = -self.c[(i, j)] / self.mass[i] * dt;
            }
            for j in 0..m {
                big[(n + i, ns + j)] = self.input[(i, j)] / self.mass[i] * dt;
            }
        }
        for j in 0..m {
            big[(ns + j, ns + m + j)] = 1.0;
        }
        let e = big.exp();
        let mut cols = vec![0.0; ns * (ns + 2 * m)];
        for j in 0..ns + 2 * m {
            for i in 0..ns {
                cols[j * ns + i] = e[(i, j)];
            }
        }
        Discrete { ns, m, cols }
    }

    /// The force-input column `Γ_F = ∫_0^h exp(A s) ds · [0; M⁻¹ g]` (2n
    /// entries) at step `dt` \[s\] for a force held over the step with
    /// generalised force `g` per newton (length n): the last column of
    /// `exp([[A h, G h], [0, 0]])`, `G = [0; M⁻¹ g]` (as the quarter car's
    /// [`crate::plant`]). `x⁺ = Φ x + Γ1 r[k] + Γ2 (r[k+1] − r[k]) + Γ_F F`.
    pub fn force_column(&self, dt: f64, g: &[f64]) -> Vec<f64> {
        let n = self.dofs();
        let ns = 2 * n;
        let mut big = DMatrix::<f64>::zeros(ns + 1, ns + 1);
        for i in 0..n {
            big[(i, n + i)] = dt;
            for j in 0..n {
                big[(n + i, j)] = -self.k[(i, j)] / self.mass[i] * dt;
                big[(n + i, n + j)] = -self.c[(i, j)] / self.mass[i] * dt;
            }
            big[(n + i, ns)] = g[i] / self.mass[i] * dt;
        }
        let e = big.exp();
        (0..ns).map(|i| e[(i, ns)]).collect()
    }

    /// The stationary state `[q(0); q'(0)]` for inputs described by
    /// `spectra` (one per input, module doc). Harmonics that share one
    /// frequency grid are solved together, one LU per frequency.
    pub fn stationary_state(&self, spectra: &[&Spectrum]) -> Vec<f64> {
        let (n, m) = (self.dofs(), self.inputs());
        debug_assert_eq!(spectra.len(), m);
        let mut x = vec![0.0; 2 * n];
        // Static part: K q = B o.
        let offsets: Vec<Complex64> = spectra
            .iter()
            .map(|s| Complex64::new(s.offset, 0.0))
            .collect();
        if offsets.iter().any(|o| o.re != 0.0) {
            let q0 = self.response(0.0, &offsets);
            for i in 0..n {
                x[i] += q0[i].re;
            }
        }
        let shared = spectra.windows(2).all(|w| {
            w[0].df == w[1].df
                && w[0].k_lo == w[1].k_lo
                && w[0].amplitudes.len() == w[1].amplitudes.len()
        });
        let groups: Vec<Vec<usize>> = if shared {
            vec![(0..m).collect()]
        } else {
            (0..m).map(|j| vec![j]).collect()
        };
        let mut r = vec![Complex64::new(0.0, 0.0); m];
        for g in groups {
            let s0 = spectra[g[0]];
            for k in 0..s0.amplitudes.len() {
                let f = (s0.k_lo + k) as f64 * s0.df;
                let w = TAU * f;
                r.iter_mut().for_each(|v| *v = Complex64::new(0.0, 0.0));
                for &j in &g {
                    r[j] = spectra[j].amplitudes[k];
                }
                let q = self.response(f, &r);
                for i in 0..n {
                    x[i] += q[i].im;
                    x[n + i] += (q[i] * Complex64::new(0.0, w)).im;
                }
            }
        }
        x
    }
}

/// A model discretised at one step (module doc): `[Φ, Γ1, Γ2]` stored by
/// columns (2n × (2n + 2m)), so a step is a sum of scaled columns with no
/// dependency chain between the rows.
#[derive(Debug, Clone)]
pub struct Discrete {
    ns: usize,
    m: usize,
    cols: Vec<f64>,
}

impl Discrete {
    /// Number of states (2n).
    pub fn states(&self) -> usize {
        self.ns
    }

    /// `[Φ, Γ1, Γ2]` by columns: column `j` is entries `j·2n .. (j+1)·2n`.
    pub fn columns(&self) -> &[f64] {
        &self.cols
    }

    /// One step: `next = Φ x + Γ1 r0 + Γ2 (r1 − r0)`; `x` and `next` have
    /// length 2n, `r0`, `r1` length m.
    #[inline]
    pub fn step(&self, x: &[f64], r0: &[f64], r1: &[f64], next: &mut [f64]) {
        let (ns, m) = (self.ns, self.m);
        let next = &mut next[..ns];
        next.iter_mut().for_each(|v| *v = 0.0);
        let mut axpy = |col: usize, s: f64| {
            let c = &self.cols[col * ns..(col + 1) * ns];
            for (v, ci) in next.iter_mut().zip(c) {
                *v += ci * s;
            }
        };
        for (j, &xj) in x.iter().enumerate().take(ns) {
            axpy(j, xj);
        }
        for j in 0..m {
            axpy(ns + j, r0[j]);
            axpy(ns + m + j, r1[j] - r0[j]);
        }
    }
}

/// `[−M⁻¹K, −M⁻¹C, M⁻¹B]` by columns: `q'' = Σ_j col_j [x; r]_j` (the
/// passive car's summation, [`super::car_plant::CarPlant::passive`]).
pub(crate) fn acceleration_columns(model: &Mdof) -> Vec<Vec<f64>> {
    let (n, m) = (model.dofs(), model.inputs());
    (0..2 * n + m)
        .map(|j| {
            (0..n)
                .map(|i| {
                    let mi = model.mass[i];
                    if j < n {
                        -model.k[(i, j)] / mi
                    } else if j < 2 * n {
                        -model.c[(i, j - n)] / mi
                    } else {
                        model.input[(i, j - 2 * n)] / mi
                    }
                })
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::freq::frf;
    use crate::vehicle::{QuarterCar, Suspension, Vehicle};

    /// The quarter car as a 2-DOF `Mdof` (coordinates xs, xus; input at the
    /// tyre).
    fn quarter(ms: f64, mus: f64, kt: f64, ks: f64, cs: f64) -> Mdof {
        Mdof::new(
            vec![ms, mus],
            DMatrix::from_row_slice(2, 2, &[ks, -ks, -ks, ks + kt]),
            DMatrix::from_row_slice(2, 2, &[cs, -cs, -cs, cs]),
            DMatrix::from_row_slice(2, 1, &[0.0, kt]),
        )
    }

    /// The generic complex solve against the quarter car's closed-form FRF
    /// (thesis eq. 2.7), 0.1–30 Hz: 1e-12 relative.
    #[test]
    fn response_matches_quarter_car_frf() {
        let m = quarter(504.5, 45.45, 170e3, 26400.0, 3000.0);
        let car = QuarterCar::new(
            Vehicle::new(504.5, 45.45, 170e3).unwrap(),
            Suspension::new(26400.0, 3000.0).unwrap(),
        );
        let mut f = 0.1;
        while f < 30.0 {
            let q = m.response(f, &[Complex64::new(1.0, 0.0)]);
            let h = frf(&car, f);
            assert!((q[0] - h.xs).norm() < 1e-12 * h.xs.norm());
            assert!((q[1] - h.xus).norm() < 1e-12 * h.xus.norm());
            f *= 1.3;
        }
    }

    /// The generic discretisation against `sim::Discrete` on the same
    /// quarter car: one step from a non-trivial state with a ramp input
    /// agrees to 1e-12 of the state's size.
    #[test]
    fn discretisation_matches_quarter_car() {
        let m = quarter(454.5, 45.45, 170e3, 26400.0, 3000.0);
        let car = QuarterCar::new(
            Vehicle::new(454.5, 45.45, 170e3).unwrap(),
            Suspension::new(26400.0, 3000.0).unwrap(),
        );
        let dt = 1e-3;
        let d = m.discretise(dt);
        let q = crate::sim::Discrete::new(&car, dt);
        // generic state order [xs, xus, vs, vus]; sim's is [xs, vs, xus, vus]
        let x = [0.01, -0.02, 0.3, -0.5];
        let mut next = [0.0; 4];
        d.step(&x, &[0.004], &[0.006], &mut next);
        let mut y = [x[0], x[2], x[1], x[3]];
        q.step(&mut y, 0.004, 0.006);
        let yy = [y[0], y[2], y[1], y[3]];
        for i in 0..4 {
            assert!(
                (next[i] - yy[i]).abs() < 1e-12,
                "{i}: {} vs {}",
                next[i],
                yy[i]
            );
        }
    }
}
