//! The parameter reference: every field of an experiment file with its
//! unit and one line of meaning, in one table ([`FIELDS`]), from which both
//! `susplab defaults` (the complete effective experiment as commented,
//! valid YAML) and `docs/experiment.md` are generated. A test holds the
//! table against the schema (every leaf of the default experiment has an
//! entry and every entry a leaf), and another holds the committed document
//! against the generator.

use crate::experiment::Experiment;
#[cfg(test)]
use crate::fields::generalise;
pub use crate::fields::{FIELDS, Field, field};
use serde_json::Value;
use std::fmt::Write;
use std::path::Path;

/// The default experiment.
pub fn default_experiment() -> Experiment {
    Experiment::parse("name: my_experiment\n", Path::new("<defaults>"))
        .unwrap_or_else(|e| panic!("the defaults do not validate: {e}"))
}

fn num(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && !(1e-3..1e7).contains(&a) {
        let s = format!("{x:e}");
        match s.split_once('e') {
            Some((m, e)) if !m.contains('.') => format!("{m}.0e{e}"),
            _ => s,
        }
    } else if x.fract() == 0.0 && a < 1e15 {
        format!("{x:.1}")
    } else {
        format!("{x}")
    }
}

fn scalar(v: &Value) -> String {
    match v {
        Value::Null => "null".into(),
        Value::Bool(b) => b.to_string(),
        Value::Number(n) => {
            if n.is_f64() {
                num(n.as_f64().unwrap_or(f64::NAN))
            } else {
                n.to_string()
            }
        }
        Value::String(s) => {
            if s.is_empty()
                || s.contains([':', '#', '"', '\''])
                || s.starts_with(['!', '&', '*', '[', '{'])
            {
                format!("{s:?}")
            } else {
                s.clone()
            }
        }
        // A selection target `{near: x}` is written in the tag form the
        // parser reads.
        Value::Object(m) if m.len() == 1 && m.contains_key("near") => {
            format!("!near {}", scalar(&m["near"]))
        }
        Value::Array(a) => format!("[{}]", a.iter().map(scalar).collect::<Vec<_>>().join(", ")),
        Value::Object(m) => format!(
            "{{{}}}",
            m.iter()
                .map(|(k, v)| format!("{k}: {}", scalar(v)))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

fn comment(out: &mut String, indent: usize, path: &str) {
    if let Some(f) = field(path) {
        let _ = writeln!(out, "{:indent$}# [{}] {}", "", f.unit, f.doc);
    }
}

/// The complete effective default experiment as commented YAML, or one
/// section of it. The text parses back into the same experiment.
pub fn defaults_yaml(section: Option<&str>) -> Result<String, String> {
    let body = experiment_yaml(&default_experiment(), section)?;
    Ok(if section.is_none() {
        format!(
            "# Every field of a susplab experiment with its default (the thesis' settings).\n# Units in brackets; write only the fields you change.\n{body}"
        )
    } else {
        body
    })
}

/// An experiment with every field resolved (defaults filled in), as
/// commented YAML, or one section of it; the form `defaults` prints. The
/// text parses back into the same experiment.
pub fn experiment_yaml(exp: &Experiment, section: Option<&str>) -> Result<String, String> {
    let v = serde_json::to_value(exp).map_err(|e| e.to_string())?;
    let Value::Object(top) = v else {
        return Err("the experiment does not serialise to a mapping".into());
    };
    if let Some(s) = section
        && !top.contains_key(s)
    {
        let names: Vec<&str> = top.keys().map(String::as_str).collect();
        return Err(format!(
            "--section {s}: no such section; the sections are {}",
            names.join(", ")
        ));
    }
    let mut out = String::new();
    let order: Vec<&str> = FIELDS
        .iter()
        .filter(|f| !f.path.contains('.'))
        .map(|f| f.path)
        .collect();
    for key in order {
        if section.is_some_and(|s| s != key) {
            continue;
        }
        let Some(val) = top.get(key) else { continue };
        comment(&mut out, 0, key);
        match val {
            Value::Object(m) if key == "courses" => {
                let _ = writeln!(out, "{key}:");
                for (name, segs) in m {
                    let _ = writeln!(out, "  {name}:");
                    for s in segs.as_array().into_iter().flatten() {
                        let _ = writeln!(out, "    - {}", scalar(s));
                    }
                }
                let _ = writeln!(
                    out,
                    "  # each segment: s0 [m³] roughness, speed_kmh [km/h], duration_s [s]"
                );
            }
            Value::Object(m) => {
                let _ = writeln!(out, "{key}:");
                for (k, v) in m {
                    let path = format!("{key}.{k}");
                    if key == "selection" && k == "rules" {
                        comment(&mut out, 2, &path);
                        let _ = writeln!(out, "  {k}:");
                        for r in v.as_array().into_iter().flatten() {
                            let _ = writeln!(out, "    - {}", scalar(r));
                        }
                        continue;
                    }
                    comment(&mut out, 2, &path);
                    let _ = writeln!(out, "  {k}: {}", scalar(v));
                }
            }
            other => {
                let _ = writeln!(out, "{key}: {}", scalar(other));
            }
        }
    }
    Ok(out)
}

/// `docs/experiment.md`, generated from [`FIELDS`] and the defaults.
pub fn markdown() -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# Experiment files\n\nGenerated from the schema by `susplab docs experiment` (a test keeps this file in step). An experiment is one YAML document; every field has a default (the thesis' setting), so a minimal file is `name: mine`. Unknown fields are errors with the nearest valid name suggested; every value is validated before anything runs, and an error names the file, the line and column, the field, the value and the allowed range.\n\n| field | unit | meaning |\n|---|---|---|"
    );
    for f in FIELDS {
        let accepted = crate::fields::range(f.path)
            .map(|r| {
                format!(
                    " (accepted: {} .. {}; outside it an error)",
                    num(r.min),
                    num(r.max)
                )
            })
            .unwrap_or_default();
        let _ = writeln!(
            out,
            "| `{}` | {} | {}{accepted} |",
            f.path,
            f.unit,
            f.doc.replace('|', "\\|")
        );
    }
    let _ = writeln!(
        out,
        "\n## The complete default experiment\n\n```yaml\n{}```",
        defaults_yaml(None).unwrap_or_default()
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn leaves(v: &Value, path: String, out: &mut Vec<String>) {
        out.push(path.clone());
        match v {
            Value::Object(m) if !(m.len() == 1 && m.contains_key("near")) => {
                for (k, x) in m {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    if path == "selection.rules[]" || path.ends_with("targets[]") {
                        out.push(p);
                        continue;
                    }
                    leaves(x, p, out);
                }
            }
            Value::Array(a) if a.iter().any(|x| x.is_object()) => {
                for x in a {
                    leaves(x, format!("{path}[]"), out);
                }
            }
            _ => {}
        }
    }

    /// Every field of the schema is documented, and every documented field
    /// exists (with a unit or a kind).
    #[test]
    fn every_field_is_documented() {
        let v = serde_json::to_value(default_experiment()).unwrap();
        let mut paths = vec![];
        leaves(&v, String::new(), &mut paths);
        // The optional sections and forms, every field given once.
        let full = Experiment::parse(
            "name: full\n\
             courses: {iso: [{gd_n0: 256.0e-6, waviness: 2, band_cycles_per_m: [0.011, 2.83], speed_kmh: 72}],\n\
             \x20 ev: [{event: bump, height_m: 0.05, length_m: 2, lead_in_s: 0.2, speed_kmh: 30, duration_s: 3},\n\
             \x20   {event: pothole, depth_m: 0.05, length_m: 1, edge: ramp, edge_length_m: 0.1, speed_kmh: 30, duration_s: 3},\n\
             \x20   {event: step, height_m: 0.1, ramp_m: 0.1, speed_kmh: 10, duration_s: 3},\n\
             \x20   {event: ramp, grade: 0.05, length_m: 2, speed_kmh: 30, duration_s: 3},\n\
             \x20   {event: chirp, amplitude_m: 0.01, f_start_hz: 1, f_end_hz: 2, sweep_s: 1, sweep: linear, taper_s: 0.1, speed_kmh: 30, duration_s: 3},\n\
             \x20   {event: measured, file: profiles/generated.csv, track: left, speed_kmh: 72, duration_s: 3}]}\n\
             sweep: {course: [iso]}\n\
             targets: [controllers]\n\
             controllers:\n  baseline: p\n  damper_ns_per_m: [300, 3000]\n  ks_n_per_m: 20000\n  mass_kg: [504.5]\n\
             \x20 hardware: {control_rate_hz: 500, damper_bandwidth_hz: 20}\n\
             \x20 laws:\n\
             \x20   - {name: p, law: passive, ks_n_per_m: 20000, cs_ns_per_m: 1500}\n\
             \x20   - {name: s, law: skyhook_continuous, damper_ns_per_m: [300, 3000], c_sky_ns_per_m: 2500}\n\
             \x20   - {name: h, law: hybrid, gain_ns_per_m: 2500, alpha: 0.5}\n\
             \x20   - {name: a, law: sh_add, crossover_hz: 1.5}\n\
             \x20   - {name: q, law: clipped_lqr, lqr: {q_accel: 1, q_tire: 1, q_stroke: 0, r: 1.0e-6}}\n\
             estimation:\n  courses: [iso]\n  mass_kg: [504.5]\n  seeds: {count: 2, start: 0}\n  loops: [closed, open]\n\
             \x20 open_loop_design: B\n  baseline: t\n  check: {duration_s: 100, seeds: 2}\n\
             \x20 sensors:\n    - {name: i, noise_rms_m_s2: 0.1, bias_mg: 10, bits: 16, range_g: 16, sample_rate_hz: 100, dropout: {start_s: 1, duration_s: 1, mode: stuck}}\n\
             \x20   - {name: d, noise_density_ug: 150}\n    - {name: f, noise_fraction_of_class_a: 0.5}\n\
             \x20 estimators:\n    - {name: t, kind: count_rule, hysteresis: 0.1, min_dwell_s: 5, known_noise: true}\n\
             robust: {mass_kg: 504.5, stochastic: {ms: {relative_normal: {sd: 0.05}}}, statistic: {quantile: {q: 0.9}}, samples: 8, seed: 1, population: 100}\n",
            // Named as if in experiments/, where the measured profile is.
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments/full.yaml"),
        )
        .unwrap();
        leaves(
            &serde_json::to_value(full).unwrap(),
            String::new(),
            &mut paths,
        );
        // The pneumatic spring and a vehicle model, which the controllers'
        // laws do not run on: their own experiment.
        let models = Experiment::parse(
            "name: models\n\
             pneumatic: {volume_factors: [1.25], ga: {nominal_mass_kg: 504.5}}\n\
             vehicle_model: {kind: full_car}\n",
            std::path::Path::new("models.yaml"),
        )
        .unwrap();
        leaves(
            &serde_json::to_value(models).unwrap(),
            String::new(),
            &mut paths,
        );
        // Sections whose leaves are documented as one line.
        paths.retain(|p| {
            !p.starts_with("controllers.hardware.sensors.")
                && !p.starts_with("robust.stochastic.")
                && !p.starts_with("robust.statistic.")
                && !p.starts_with("controllers.laws[].lqr.")
        });
        let mut have: Vec<String> = paths
            .iter()
            .filter(|p| !p.is_empty() && !p.ends_with("[]"))
            .map(|p| generalise(p))
            .collect();
        have.push("sweep.seed.count".into());
        have.push("thresholds.values".into());
        have.push("selection.designs".into());
        // The half car's lookup section is absent by default (and refused
        // on the full car of the experiment above).
        for p in ["", ".modes", ".archive_seed", ".record_seeds"] {
            have.push(format!("vehicle_model.lookup{p}"));
        }
        // Its rear law, absent by default too.
        for p in [
            "",
            ".q_accel",
            ".q_tire",
            ".q_stroke",
            ".r",
            ".damper_ns_per_m",
            ".preview_points",
        ] {
            have.push(format!("vehicle_model.lookup.rear_lqr{p}"));
        }
        have.push("sweep.seed.start".into());
        // The nonlinear corner, absent by default.
        for p in [
            "",
            ".damper",
            ".damper.settings",
            ".damper.variable",
            ".damper.reference_velocity_m_per_s",
            ".stops",
            ".stops.travel_m",
            ".stops.bump",
            ".stops.rebound",
            ".stops.damping_ns_per_m",
            ".rear_stops",
            ".tyre",
            ".max_substep_s",
            ".enveloping",
            ".enveloping.contact",
            ".enveloping.length_m",
            ".mr",
            ".mr.force_scale",
            ".mr.max_voltage_v",
            ".mr.parameters",
            ".mr.parameters.c0a_ns_per_m",
            ".mr.parameters.c0b_ns_per_m_v",
            ".mr.parameters.k0_n_per_m",
            ".mr.parameters.c1a_ns_per_m",
            ".mr.parameters.c1b_ns_per_m_v",
            ".mr.parameters.k1_n_per_m",
            ".mr.parameters.x0_m",
            ".mr.parameters.alpha_a_n_per_m",
            ".mr.parameters.alpha_b_n_per_m_v",
            ".mr.parameters.gamma_per_m2",
            ".mr.parameters.beta_per_m2",
            ".mr.parameters.a",
            ".mr.parameters.n",
            ".mr.parameters.eta_per_s",
        ] {
            have.push(format!("controllers.corner{p}"));
        }
        // Acknowledged warnings: none by default.
        for p in ["acknowledge", "acknowledge[].field", "acknowledge[].reason"] {
            have.push(p.into());
        }
        // The field sweep is skipped when empty (every shipped experiment
        // but the studies); its entries are user paths.
        for p in ["sweep.fields", "sweep.mode", "sweep.names"] {
            have.push(p.into());
        }
        have.sort();
        have.dedup();
        for p in &have {
            assert!(FIELDS.iter().any(|f| f.path == *p), "{p} is not documented");
        }
        for f in FIELDS {
            assert!(
                have.iter().any(|p| p == f.path),
                "{} is documented but not in the schema",
                f.path
            );
            assert!(!f.unit.is_empty() && !f.doc.is_empty(), "{}", f.path);
        }
    }

    /// Every physical range is of a documented field and printed with it;
    /// the defaults are inside every range.
    #[test]
    fn every_range_is_of_a_documented_field() {
        let md = markdown();
        for r in crate::fields::RANGES {
            assert!(FIELDS.iter().any(|f| f.path == r.path), "{}", r.path);
            assert!(r.min < r.max, "{}", r.path);
            let line = md
                .lines()
                .find(|l| l.starts_with(&format!("| `{}` |", r.path)))
                .unwrap();
            assert!(line.contains("(accepted: "), "{line}");
        }
    }

    /// `defaults` is valid YAML that parses back into the default
    /// experiment, section by section too.
    #[test]
    fn defaults_round_trip() {
        let text = defaults_yaml(None).unwrap();
        let back = Experiment::parse(&text, Path::new("defaults.yaml"))
            .unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(back, default_experiment());
        let sec = defaults_yaml(Some("controller")).unwrap();
        assert!(
            sec.starts_with("# [section]") && sec.contains("count_rule: 335"),
            "{sec}"
        );
        assert!(
            defaults_yaml(Some("nope"))
                .unwrap_err()
                .contains("the sections are")
        );
    }

    /// A shipped experiment, resolved and printed, parses back into itself
    /// (the YAML `report.html` shows).
    #[test]
    fn resolved_experiment_round_trips() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments/thesis_lag.yaml");
        let exp = Experiment::load(&path).unwrap();
        let text = experiment_yaml(&exp, None).unwrap();
        let back = Experiment::parse(&text, Path::new("resolved.yaml"))
            .unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(back, exp);
        assert!(!text.contains("with its default"), "{text}");
    }

    /// The committed `docs/experiment.md` and `docs/outputs.md` are the
    /// generators' output.
    #[test]
    fn docs_are_in_step() {
        for (file, text, cmd) in [
            ("experiment.md", markdown(), "experiment"),
            (
                "outputs.md",
                crate::nodes::docs::outputs_markdown(
                    &Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments"),
                ),
                "outputs",
            ),
        ] {
            let path = Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../docs")
                .join(file);
            let committed = std::fs::read_to_string(&path).unwrap_or_default();
            assert!(
                committed == text,
                "docs/{file} is out of date: run `susplab docs {cmd} > docs/{file}`"
            );
        }
    }
}
