//! Values published in the thesis, for labelled comparison columns and the
//! `thresholds: published` replay option only. Nothing computed by susplab
//! is taken from here: every results column comes from a run, and these
//! numbers appear only in columns named `published*`.

/// Appendix C's thresholds \[m/s²\] per state `[C↔D, B↔C, A↔B]` (the
/// rounded values the thesis' controller uses).
pub const APPENDIX_C_THRESHOLDS: [[f64; 3]; 4] = [
    [20.4, 10.2, 5.1],
    [16.6, 8.3, 4.2],
    [15.3, 7.7, 3.9],
    [12.3, 6.2, 3.1],
];

/// Table 3-8 as published \[m/s²\], per state `[C↔D, B↔C, A↔B]`.
pub const TABLE_3_8: [[f64; 3]; 4] = [
    [20.39, 10.20, 5.10],
    [16.62, 8.31, 4.16],
    [15.30, 7.65, 3.83],
    [12.49, 6.25, 3.12],
];

/// Table 3-7 as published \[m/s²\]: (state, mass, road, value).
const TABLE_3_7: [(usize, f64, &str, f64); 12] = [
    (4, 454.5, "D", 12.48),
    (4, 454.5, "C", 6.24),
    (4, 454.5, "B", 3.12),
    (4, 454.5, "A", 2.21),
    (4, 554.5, "D", 12.49),
    (4, 554.5, "C", 6.25),
    (4, 554.5, "B", 3.12),
    (4, 554.5, "A", 2.21),
    (3, 554.5, "D", 15.30),
    (3, 554.5, "C", 7.65),
    (3, 554.5, "B", 3.83),
    (3, 554.5, "A", 2.71),
];

/// The published Table 3-7 value for (state, mass, road class), if listed.
pub fn table_3_7(state: usize, mass: f64, road: &str) -> Option<f64> {
    TABLE_3_7
        .iter()
        .find(|(s, m, r, _)| *s == state && *m == mass && *r == road)
        .map(|x| x.3)
}

/// Tables 3-3..3-5 and 3-6 as published: (mass or 0 for Table 3-6, class, ks, cs).
pub const SELECTION: [(f64, &str, f64, f64); 16] = [
    (554.5, "D", 18601.61, 1995.06),
    (554.5, "C", 22521.58, 2848.52),
    (554.5, "B", 28552.89, 3339.79),
    (554.5, "A", 35141.27, 4499.76),
    (504.5, "D", 19022.53, 2015.33),
    (504.5, "C", 22641.30, 2847.17),
    (504.5, "B", 28475.96, 3289.28),
    (504.5, "A", 34439.42, 4470.28),
    (454.5, "D", 19278.61, 2022.43),
    (454.5, "C", 22619.91, 2875.51),
    (454.5, "B", 29268.62, 3310.53),
    (454.5, "A", 35200.00, 4500.00),
    (0.0, "D", 19278.61, 2022.43),
    (0.0, "C", 22619.91, 2875.51),
    (0.0, "B", 28475.96, 3289.28),
    (0.0, "A", 35200.00, 4500.00),
];

/// Table 3-1's minimum-tire-deflection designs as published: (mass, ks, cs).
pub const TABLE_3_1_MIN_TIRE: [(f64, f64, f64); 3] = [
    (454.5, 17782.3, 2850.1),
    (504.5, 17600.0, 2894.4),
    (554.5, 17600.0, 2933.4),
];

/// The thesis' road courses (Tables 4-1..4-3, 100 s segments per the reading
/// notes): course number → [(S0, speed km/h)].
pub const COURSES: [(u32, [(f64, f64); 2]); 3] = [
    (1, [(4e-6, 100.0), (256e-6, 100.0)]),
    (2, [(45e-6, 100.0), (45e-6, 60.0)]),
    (3, [(140e-6, 100.0), (120e-6, 100.0)]),
];

/// Metric names of the three columns of Tables 4-x.
pub const TABLES_4_METRICS: [&str; 3] = [
    "sprung_accel_rms",
    "suspension_deflection_rms",
    "tire_deflection_rms",
];

/// The thesis course number whose segments equal `segments` [(S0, km/h, s)],
/// if any (durations must be 100 s).
pub fn thesis_course(segments: &[(f64, f64, f64)]) -> Option<u32> {
    COURSES.iter().find_map(|(n, segs)| {
        (segments.len() == 2
            && segments
                .iter()
                .zip(segs)
                .all(|(a, b)| a.0 == b.0 && a.1 == b.1 && a.2 == 100.0))
        .then_some(*n)
    })
}

/// One published row of Tables 4-4..4-30: (table number, course, mass_kg,
/// part, passive `[accel, susp, tire]`, semi-active `[..]`, improvement % `[..]`).
pub type Table4Row = (u32, u32, f64, &'static str, [f64; 3], [f64; 3], [f64; 3]);

/// The published row of Tables 4-x for (course, mass, part).
pub fn table_4(course: u32, mass: f64, part: &str) -> Option<&'static Table4Row> {
    TABLES_4
        .iter()
        .find(|r| r.1 == course && r.2 == mass && r.3 == part)
}

/// Published Tables 4-4..4-30: (table, course, mass_kg, part, passive [accel, susp, tire], semi-active [..], improvement % [..]).
// 1.4427 is a printed result, not an approximation of log2(e).
#[allow(clippy::approx_constant)]
pub const TABLES_4: [Table4Row; 27] = [
    (
        4,
        1,
        454.5,
        "segment_1",
        [0.3217, 0.0021, 0.0011],
        [0.3764, 0.0018, 0.0012],
        [-17.0, 14.29, -9.09],
    ),
    (
        5,
        1,
        454.5,
        "segment_2",
        [2.6649, 0.0181, 0.0089],
        [2.3944, 0.0208, 0.0091],
        [10.15, -14.92, 2.25],
    ),
    (
        6,
        1,
        454.5,
        "whole",
        [1.8839, 0.0129, 0.0063],
        [1.7138, 0.0148, 0.0065],
        [9.03, -14.73, -3.17],
    ),
    (
        7,
        1,
        504.5,
        "segment_1",
        [0.2917, 0.0022, 0.0011],
        [0.3405, 0.0018, 0.0012],
        [-16.73, 18.18, -9.09],
    ),
    (
        8,
        1,
        504.5,
        "segment_2",
        [2.402, 0.019, 0.0089],
        [2.175, 0.0218, 0.0091],
        [9.45, -14.74, -2.25],
    ),
    (
        9,
        1,
        504.5,
        "whole",
        [1.7109, 0.0135, 0.0063],
        [1.5566, 0.0154, 0.0065],
        [9.02, -14.07, -3.17],
    ),
    (
        10,
        1,
        554.5,
        "segment_1",
        [0.2672, 0.0023, 0.0011],
        [0.3112, 0.0019, 0.0012],
        [-16.47, 17.39, -9.09],
    ),
    (
        11,
        1,
        554.5,
        "segment_2",
        [2.2014, 0.0198, 0.0089],
        [1.9948, 0.0227, 0.0091],
        [9.38, -14.65, -2.25],
    ),
    (
        12,
        1,
        554.5,
        "whole",
        [1.568, 0.0141, 0.0064],
        [1.4275, 0.0161, 0.0065],
        [8.96, -14.18, -1.56],
    ),
    (
        13,
        2,
        454.5,
        "segment_1",
        [1.097, 0.0073, 0.0037],
        [1.0744, 0.0073, 0.0037],
        [2.06, 0.0, 0.0],
    ),
    (
        14,
        2,
        454.5,
        "segment_2",
        [0.9183, 0.0058, 0.0031],
        [0.9454, 0.0056, 0.0032],
        [-2.95, 3.45, -3.23],
    ),
    (
        15,
        2,
        454.5,
        "whole",
        [1.0116, 0.0066, 0.0034],
        [1.0119, 0.0065, 0.0034],
        [-0.03, 1.52, 0.0],
    ),
    (
        16,
        2,
        504.5,
        "segment_1",
        [0.993, 0.0076, 0.0037],
        [0.9723, 0.0076, 0.0037],
        [2.08, 0.0, 0.0],
    ),
    (
        17,
        2,
        504.5,
        "segment_2",
        [0.8311, 0.006, 0.0031],
        [0.8558, 0.0058, 0.0031],
        [-2.97, 3.33, 0.0],
    ),
    (
        18,
        2,
        504.5,
        "whole",
        [0.9157, 0.0068, 0.0034],
        [0.9159, 0.0068, 0.0034],
        [-0.02, 0.0, 0.0],
    ),
    (
        19,
        2,
        554.5,
        "segment_1",
        [0.9079, 0.0078, 0.0037],
        [0.8887, 0.0079, 0.0037],
        [2.11, -1.28, 0.0],
    ),
    (
        20,
        2,
        554.5,
        "segment_2",
        [0.7596, 0.0062, 0.0031],
        [0.7773, 0.0061, 0.0031],
        [-2.33, 1.61, 0.0],
    ),
    (
        21,
        2,
        554.5,
        "whole",
        [0.837, 0.0071, 0.0034],
        [0.8348, 0.007, 0.0034],
        [0.26, 1.41, 0.0],
    ),
    (
        22,
        3,
        454.5,
        "segment_1",
        [1.9125, 0.0127, 0.0065],
        [1.8007, 0.0138, 0.0066],
        [5.85, -8.66, -1.54],
    ),
    (
        23,
        3,
        454.5,
        "segment_2",
        [1.8127, 0.0121, 0.0061],
        [1.7404, 0.0125, 0.0061],
        [3.99, -3.31, 0.0],
    ),
    (
        24,
        3,
        454.5,
        "whole",
        [1.8632, 0.0124, 0.0063],
        [1.7707, 0.0132, 0.0063],
        [4.96, -6.45, 0.0],
    ),
    (
        25,
        3,
        504.5,
        "segment_1",
        [1.736, 0.0134, 0.0065],
        [1.635, 0.0145, 0.0066],
        [5.82, -8.21, -1.54],
    ),
    (
        26,
        3,
        504.5,
        "segment_2",
        [1.6442, 0.0127, 0.0061],
        [1.5769, 0.0131, 0.0061],
        [4.09, -3.15, 0.0],
    ),
    (
        27,
        3,
        504.5,
        "whole",
        [1.6907, 0.013, 0.0063],
        [1.6062, 0.0138, 0.0063],
        [5.0, -6.15, 0.0],
    ),
    (
        28,
        3,
        554.5,
        "segment_1",
        [1.5922, 0.014, 0.0065],
        [1.4999, 0.0152, 0.0066],
        [5.8, -8.57, -1.54],
    ),
    (
        29,
        3,
        554.5,
        "segment_2",
        [1.5055, 0.0132, 0.0061],
        [1.4427, 0.0137, 0.0061],
        [4.17, -3.79, 0.0],
    ),
    (
        30,
        3,
        554.5,
        "whole",
        [1.5494, 0.0136, 0.0063],
        [1.4427, 0.0145, 0.0063],
        [6.89, -6.62, 0.0],
    ),
];

/// Half a unit of the last place the thesis prints its Tables 4-x RMS
/// values to (four decimals: 0.0089, 2.6649).
pub const TABLES_4_ROUNDING: f64 = 0.5e-4;

/// The improvement \[%\] that a published passive and semi-active RMS
/// value imply, `100 (p − s) / p`, and its range `[lo, hi]` over every
/// pair of true values that rounds to them (each within
/// [`TABLES_4_ROUNDING`]): the extremes of `100 (1 − s/p)` lie at the
/// corners, `s` high with `p` low and `s` low with `p` high.
pub fn implied_improvement(passive: f64, semi: f64) -> (f64, f64, f64) {
    let r = TABLES_4_ROUNDING;
    let f = |p: f64, s: f64| 100.0 * (p - s) / p;
    let a = f(passive - r, semi + r);
    let b = f(passive + r, semi - r);
    (f(passive, semi), a.min(b), a.max(b))
}

/// Whether a published improvement \[%\] contradicts the published RMS
/// values it was computed from: outside their rounding range
/// ([`implied_improvement`]) widened by the 0.005 % the percentage itself
/// is rounded to. Table 4-5's tire column is one: +2.25 % printed for
/// 0.0089 m passive and 0.0091 m semi-active, which is −2.25 %.
pub fn improvement_contradicts(passive: f64, semi: f64, published_pct: f64) -> bool {
    let (_, lo, hi) = implied_improvement(passive, semi);
    published_pct < lo - 0.005 || published_pct > hi + 0.005
}

/// The thesis course number a course *name* refers to (`course1`..`course3`).
pub fn thesis_course_number(name: &str) -> Option<u32> {
    name.strip_prefix("course")
        .and_then(|n| n.parse().ok())
        .filter(|n| (1..=3).contains(n))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Table 4-5's tire cell: 0.0089 → 0.0091 m is −2.25 % (−3.39 to
    /// −1.12 % over values that round to them), printed +2.25 %: a
    /// contradiction; Table 4-8's same values printed −2.25 % are not.
    /// Over all 81 published cells it is the only one (each of the others
    /// lies within its rounding range).
    #[test]
    fn contradicting_published_cells() {
        let (v, lo, hi) = implied_improvement(0.0089, 0.0091);
        assert!((v + 2.2472).abs() < 1e-4, "{v}");
        assert!((lo + 100.0 * 0.0003 / 0.00885).abs() < 1e-9, "{lo}");
        assert!((hi + 100.0 * 0.0001 / 0.00895).abs() < 1e-9, "{hi}");
        assert!(improvement_contradicts(0.0089, 0.0091, 2.25));
        assert!(!improvement_contradicts(0.0089, 0.0091, -2.25));
        let found: Vec<(u32, usize)> = TABLES_4
            .iter()
            .flat_map(|r| {
                (0..3)
                    .filter(|&j| improvement_contradicts(r.4[j], r.5[j], r.6[j]))
                    .map(move |j| (r.0, j))
            })
            .collect();
        // (table, column: 0 accel, 1 suspension, 2 tire)
        assert_eq!(found, [(5, 2)]);
    }
}
