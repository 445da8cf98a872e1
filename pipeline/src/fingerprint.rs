//! Node keys: what makes a stage output the same output.
//!
//! A node's key is the blake3 hash of a [`NodeKey`], a struct with one field
//! per input to the computation. The hash destructures every field, so a
//! field added later cannot silently stay out of the key.
//!
//! | field | why it is in the key |
//! |-------|----------------------|
//! | `salt` | [`SCHEME`] plus the locked versions of the numeric crates ([`NUMERIC_CRATES`]): a new hashing scheme, or an upgrade of a crate whose arithmetic reaches the outputs, changes every key |
//! | `stage` | two stages never share outputs |
//! | `version` | the stage's own version constant: bump it when its code changes results |
//! | `params` | the stage's typed `Params` in canonical JSON ([`canonical`]), less the top-level fields of its `Stage::KEY_EXCLUDES` (a source node's path, when its content hash is a parameter) |
//! | `inputs` | the keys of the nodes it reads, by role, sorted by role |
//!
//! Deliberately left out: paths, modification times, the experiment name,
//! the host, the git commit and the susplab version string (stages carry
//! their own version), and parameters the stage does not read — so a moved
//! checkout, a renamed experiment or an unrelated edit keeps the cache.
//!
//! **Canonical JSON.** [`canonical`] writes the parameter tree itself rather
//! than trusting `serde_json::to_string`, whose object order depends on a
//! feature flag (`preserve_order`) that any crate in the tree may switch on.
//! The form is that of RFC 8785 (JCS) except for numbers: object members
//! sorted by key (by UTF-16 code units, as JCS says), no whitespace, strings
//! escaped as JSON requires (`"` `\\` and control characters, the latter as
//! `\\uXXXX` or the short escapes), integers in decimal, and other numbers
//! in Rust's shortest round-trip form (`0.001`, `1e-7`, `504.5`; a float
//! with an integral value keeps a `.0`), which is stable across platforms
//! and releases. The golden key test pins the result.

use serde_json::Value;

/// Version of the key scheme.
pub const SCHEME: &str = "susplab-node-key/2";

/// Locked versions of the numeric crates, from `Cargo.lock` at build time.
pub const NUMERIC_CRATES: &str = env!("SUSPLAB_NUMERIC_CRATES");

/// The salt of every key: [`SCHEME`] and [`NUMERIC_CRATES`].
pub fn salt() -> String {
    format!("{SCHEME};{NUMERIC_CRATES}")
}

/// Everything that identifies a node's output (module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct NodeKey<'a> {
    /// Scheme salt, [`salt`].
    pub salt: &'a str,
    /// Stage name.
    pub stage: &'a str,
    /// Stage version constant.
    pub version: u32,
    /// Parameters.
    pub params: &'a Value,
    /// `(role, key)` of each input.
    pub inputs: &'a [(String, String)],
}

impl NodeKey<'_> {
    /// The 64-hex-digit blake3 hash of the key.
    pub fn hash(&self) -> String {
        let NodeKey {
            salt,
            stage,
            version,
            params,
            inputs,
        } = self;
        let mut h = blake3::Hasher::new();
        let mut field = |name: &str, value: &[u8]| {
            h.update(name.as_bytes());
            h.update(&(value.len() as u64).to_le_bytes());
            h.update(value);
        };
        field("salt", salt.as_bytes());
        field("stage", stage.as_bytes());
        field("version", &version.to_le_bytes());
        field("params", canonical(params).as_bytes());
        let mut sorted: Vec<&(String, String)> = inputs.iter().collect();
        sorted.sort();
        for (role, key) in sorted {
            field("input.role", role.as_bytes());
            field("input.key", key.as_bytes());
        }
        h.finalize().to_hex().to_string()
    }
}

/// Canonical JSON of `v` (module doc).
pub fn canonical(v: &Value) -> String {
    let mut out = String::new();
    write_canonical(v, &mut out);
    out
}

fn write_canonical(v: &Value, out: &mut String) {
    match v {
        Value::Null => out.push_str("null"),
        Value::Bool(b) => out.push_str(if *b { "true" } else { "false" }),
        Value::Number(n) => {
            if let Some(i) = n.as_u64() {
                out.push_str(&i.to_string());
            } else if let Some(i) = n.as_i64() {
                out.push_str(&i.to_string());
            } else {
                let f = n.as_f64().unwrap_or(f64::NAN);
                if f.is_finite() {
                    out.push_str(&format_float(f));
                } else {
                    out.push_str("null");
                }
            }
        }
        Value::String(s) => write_string(s, out),
        Value::Array(a) => {
            out.push('[');
            for (i, x) in a.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                write_canonical(x, out);
            }
            out.push(']');
        }
        Value::Object(m) => {
            let mut keys: Vec<&String> = m.keys().collect();
            keys.sort_by(|a, b| a.encode_utf16().cmp(b.encode_utf16()));
            out.push('{');
            for (i, k) in keys.into_iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                write_string(k, out);
                out.push(':');
                write_canonical(&m[k], out);
            }
            out.push('}');
        }
    }
}

/// Shortest round-trip form; exponent form outside [1e-5, 1e16), as
/// `{:e}` writes it, so huge and tiny values stay short.
fn format_float(f: f64) -> String {
    let a = f.abs();
    if a != 0.0 && !(1e-5..1e16).contains(&a) {
        format!("{f:e}")
    } else if f.fract() == 0.0 {
        format!("{f:.1}")
    } else {
        format!("{f}")
    }
}

fn write_string(s: &str, out: &mut String) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            '\u{08}' => out.push_str("\\b"),
            '\u{0c}' => out.push_str("\\f"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
}

/// Lists what differs between two parameter trees, as
/// `"parameter a.b changed 1 → 2"` lines (at most `limit`).
pub fn diff_params(old: &Value, new: &Value, limit: usize) -> Vec<String> {
    let mut out = Vec::new();
    walk("", old, new, &mut out, limit);
    out
}

fn walk(path: &str, old: &Value, new: &Value, out: &mut Vec<String>, limit: usize) {
    if out.len() >= limit || old == new {
        return;
    }
    match (old, new) {
        (Value::Object(a), Value::Object(b)) => {
            let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
            keys.sort();
            keys.dedup();
            for k in keys {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                match (a.get(k), b.get(k)) {
                    (Some(x), Some(y)) => walk(&p, x, y, out, limit),
                    (None, Some(y)) => out.push(format!("parameter {p} added ({})", short(y))),
                    (Some(x), None) => {
                        out.push(format!("parameter {p} removed (was {})", short(x)))
                    }
                    (None, None) => {}
                }
            }
        }
        (Value::Array(a), Value::Array(b)) if a.len() == b.len() => {
            for (i, (x, y)) in a.iter().zip(b).enumerate() {
                walk(&format!("{path}[{i}]"), x, y, out, limit);
            }
        }
        _ => out.push(format!(
            "parameter {path} changed {} → {}",
            short(old),
            short(new)
        )),
    }
}

fn short(v: &Value) -> String {
    let s = canonical(v);
    if s.chars().count() > 60 {
        format!("{}…", s.chars().take(57).collect::<String>())
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    /// The salt names the numeric crates with their locked versions (an
    /// empty list once came from a build script reading another clone's
    /// `Cargo.lock`).
    #[test]
    fn salt_names_the_numeric_crates() {
        for c in ["nalgebra=", "rustfft=", "realfft=", "polars=", "parquet="] {
            assert!(
                NUMERIC_CRATES.contains(c),
                "{c} missing from {NUMERIC_CRATES:?}"
            );
        }
    }

    #[test]
    fn key_is_stable_and_sensitive() {
        let p = json!({"b": 1.5, "a": [1, 2]});
        let inputs = vec![("road".to_string(), "ab".to_string())];
        let salt = salt();
        let k = |stage, version, params: &Value, inputs: &[(String, String)]| {
            NodeKey {
                salt: &salt,
                stage,
                version,
                params,
                inputs,
            }
            .hash()
        };
        let base = k("evaluate", 1, &p, &inputs);
        // Same content, keys written in another order: same key.
        assert_eq!(
            base,
            k("evaluate", 1, &json!({"a": [1, 2], "b": 1.5}), &inputs)
        );
        assert_ne!(base, k("evaluate", 2, &p, &inputs));
        assert_ne!(base, k("road", 1, &p, &inputs));
        assert_ne!(
            base,
            k(
                "evaluate",
                1,
                &json!({"b": 1.5000001, "a": [1, 2]}),
                &inputs
            )
        );
        assert_ne!(
            base,
            k("evaluate", 1, &p, &[("road".to_string(), "ac".to_string())])
        );
        assert_eq!(base.len(), 64);
    }

    #[test]
    fn diff_names_the_parameter() {
        let d = diff_params(
            &json!({"road": {"speed_kmh": 100}}),
            &json!({"road": {"speed_kmh": 60}}),
            5,
        );
        assert_eq!(d, vec!["parameter road.speed_kmh changed 100 → 60"]);
    }
}
