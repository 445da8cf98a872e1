//! The MR damper's loops for the documentation and the independent check
//! (`susplab docs mr-loops`, `mr-table`, `mr-fx`, `mr-fv`): the published
//! parameter set of Spencer et al. (1997, `stages::corner::mr`) under their
//! test's sine, 2.5 Hz at 15 mm, from rest with the coil settled, at three
//! voltages; the third cycle (the steady loop) at 2 kHz.

use crate::plot::{Figure, PALETTE, Panel, Series, Style};
use stages::corner::mr::{
    Loop, Mr, MrDamper, REFERENCE_FREQUENCY_HZ, REFERENCE_VELOCITY_M_PER_S, sine_loop,
};
use std::fmt::Write;

/// The commands of the loops \[V\].
pub const VOLTAGES: [f64; 3] = [0.0, 1.125, 2.25];
/// The test's sine: amplitude \[m\] and frequency \[Hz\].
pub const AMPLITUDE_M: f64 = 0.015;
/// (Spencer et al.'s test frequency.)
pub const FREQUENCY_HZ: f64 = 2.5;
/// The integrator's step \[s\] (its error at this step: `corner::mr`'s tests).
pub const DT_S: f64 = 1e-4;
const EVERY: usize = 5;

fn model() -> Mr {
    Mr::new(&MrDamper::default()).unwrap_or_else(|e| unreachable!("the published set: {e}"))
}

/// Each voltage's third cycle.
pub fn loops() -> Vec<(f64, Loop)> {
    let m = model();
    let per = (1.0 / (FREQUENCY_HZ * DT_S)).round() as usize;
    VOLTAGES
        .iter()
        .map(|&v| {
            let l = sine_loop(&m, v, AMPLITUDE_M, FREQUENCY_HZ, 3.0, DT_S);
            let r = 2 * per..=3 * per;
            let take = |x: &[f64]| x[r.clone()].iter().step_by(EVERY).copied().collect();
            (
                v,
                Loop {
                    t: take(&l.t),
                    x: take(&l.x),
                    v: take(&l.v),
                    force: take(&l.force),
                },
            )
        })
        .collect()
}

/// The loops as CSV: `voltage_v,t_s,x_m,v_m_per_s,force_n`.
pub fn csv() -> String {
    let mut s = String::from("voltage_v,t_s,x_m,v_m_per_s,force_n\n");
    for (volt, l) in loops() {
        for k in 0..l.t.len() {
            let _ = writeln!(
                s,
                "{volt},{:.6},{:.9e},{:.9e},{:.9e}",
                l.t[k], l.x[k], l.v[k], l.force[k]
            );
        }
    }
    s
}

/// Per voltage: the loop's peak force, its force where the stroke
/// passes 0 going out (the hysteresis' width at mid-stroke is twice it,
/// about), the energy dissipated per cycle and the equivalent linear
/// coefficient at the study's reference (0.3 m/s, 2.5 Hz), as Markdown.
pub fn table() -> String {
    let m = model();
    let mut s = String::from(
        "| voltage [V] | peak force [N] | force at x = 0, extending [N] | energy per cycle [J] | c_eq at 0.3 m/s, 2.5 Hz [N·s/m] |\n|---|---|---|---|---|\n",
    );
    for (volt, l) in loops() {
        let peak = l.force.iter().fold(0.0f64, |a, f| a.max(f.abs()));
        let at0 = (1..l.x.len())
            .find(|&k| l.x[k - 1] < 0.0 && l.x[k] >= 0.0)
            .map_or(f64::NAN, |k| {
                let f = -l.x[k - 1] / (l.x[k] - l.x[k - 1]);
                l.force[k - 1] + f * (l.force[k] - l.force[k - 1])
            });
        let energy: f64 = (1..l.t.len())
            .map(|k| {
                0.5 * (l.force[k] * l.v[k] + l.force[k - 1] * l.v[k - 1]) * (l.t[k] - l.t[k - 1])
            })
            .sum();
        let c = m.equivalent_coefficient(volt, REFERENCE_VELOCITY_M_PER_S, REFERENCE_FREQUENCY_HZ);
        let _ = writeln!(
            s,
            "| {volt} | {peak:.0} | {at0:.0} | {energy:.1} | {c:.0} |"
        );
    }
    s
}

/// The force–displacement (`by_velocity` false) or force–velocity loops as
/// SVG.
pub fn svg(by_velocity: bool) -> String {
    let series = loops()
        .into_iter()
        .zip(PALETTE)
        .map(|((volt, l), color)| Series {
            label: format!("{volt} V"),
            x: if by_velocity {
                l.v
            } else {
                l.x.iter().map(|x| 1e3 * x).collect()
            },
            y: l.force,
            color,
            style: Style::Line,
        })
        .collect();
    Figure {
        title: format!(
            "MR damper (Spencer et al. 1997): {}, 2.5 Hz, 15 mm",
            if by_velocity {
                "force–velocity"
            } else {
                "force–displacement"
            }
        ),
        xlabel: if by_velocity {
            "stroke rate [m/s]"
        } else {
            "stroke [mm]"
        }
        .into(),
        panels: vec![Panel {
            title: String::new(),
            ylabel: "force [N]".into(),
            series,
            legend: true,
            ..Panel::default()
        }],
        width: 760,
        panel_height: 420,
        ..Figure::default()
    }
    .svg()
}
