//! # Past the quarter car: half car, full car and their design problems
//!
//! The thesis' future work asks for a full-vehicle model and objectives for
//! it. This module family builds, on the quarter car's conventions (SI
//! units, static equilibrium, no tyre damping, the thesis' ISO 8608 road
//! and 0.05–30 Hz band, exact first-order-hold stepping, stationary start):
//!
//! | module | owns |
//! |---|---|
//! | [`mdof`] | the linear `M q'' + C q' + K q = B r` core: complex FRF solve, exact discretisation, stationary state, the stepping loop |
//! | [`track`] | wheel-path inputs: the rear axle's copy a wheelbase later *in distance*, a right track with a stated coherence to the left |
//! | [`spectral`] | the quarter car's quadrature nodes with the `Wk` and `We` weights |
//! | [`weighting`] | ISO 2631-1 rotational weighting `We`, seat multiplying factors, vibration total value |
//! | [`halfcar`] | bounce, pitch and two wheels: parameters, fused frequency-domain kernel, time domain, body modes |
//! | [`fullcar`] | bounce, pitch, roll and four wheels with anti-roll bars: symmetric/antisymmetric frequency-domain kernel, general cross-spectral evaluation, time domain |
//! | [`car_plant`] | the half and full car as a [`crate::plant::Plant`] with a design table and a command per corner (the corner loop of [`corners`] runs it) |
//! | [`corners`] | the closed loop of a car with several corners: one sensor set and damper per corner, quarter-car laws lifted per corner or classifying the road once |
//! | [`axle_lookup`] | the lookup-table controller on both axles of the half car: per-axle designs from the 4-D archive, per-axle thresholds, classification once (rear a wheelbase later) or per axle |
//! | [`preview`] | the rear axle's damper as a clipped LQR of the rear corner with the front axle's road as preview (and its no-preview twin); the rear damper's force-input path |
//! | [`problems`] | the 4-variable half-car and 6-variable full-car design problems for [`crate::ga`] |
//!
//! Axes after ISO 8855: `x` forward, `y` left, `z` up; pitch `θ` positive
//! nose down, roll `φ` positive left side up. The scrambled quasi-random
//! sampling for the GA comparison is [`crate::qmc`].

pub mod axle_lookup;
pub mod car_plant;
pub mod corners;
pub mod fullcar;
pub mod halfcar;
pub mod mdof;
pub mod preview;
pub mod problems;
pub mod spectral;
pub mod track;
pub mod weighting;
