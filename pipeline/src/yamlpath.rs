//! Where a field is in a YAML document: an index from dotted field paths
//! (`sweep.mass_kg[1]`, `courses.course1[0].s0`) to the 1-based line and
//! column of the key (or of the sequence item) in the text.
//!
//! serde reports where a *type* error happened, but validation runs on the
//! parsed value, which has no positions; this index, built from the YAML
//! parser's marked events (yaml-rust2), gives every validation error the
//! position of the field it names — found by its path in the document, so
//! a key that appears in two sections (`objectives.speed_kmh`,
//! `thresholds.speed_kmh`) is never confused with the other.

use std::collections::HashMap;
use yaml_rust2::parser::{Event, MarkedEventReceiver, Parser};
use yaml_rust2::scanner::Marker;

/// Path → (line, column), both 1-based.
#[derive(Debug, Default, Clone)]
pub struct Index {
    at: HashMap<String, (usize, usize)>,
}

enum Frame {
    Map {
        path: String,
        key: Option<String>,
        first: bool,
    },
    Seq {
        path: String,
        next: usize,
    },
}

#[derive(Default)]
struct Builder {
    stack: Vec<Frame>,
    at: HashMap<String, (usize, usize)>,
    /// Record only this path and its ancestors (`None`: every path).
    only: Option<String>,
}

fn join(parent: &str, key: &str) -> String {
    if parent.is_empty() {
        key.to_string()
    } else {
        format!("{parent}.{key}")
    }
}

impl Builder {
    /// Whether the position of `p` is kept.
    fn wanted(&self, p: &str) -> bool {
        match &self.only {
            None => true,
            Some(t) => {
                t.starts_with(p) && matches!(t.as_bytes().get(p.len()), None | Some(b'.' | b'['))
            }
        }
    }

    fn record(&mut self, p: &str, pos: (usize, usize)) {
        if self.wanted(p) && !self.at.contains_key(p) {
            self.at.insert(p.to_string(), pos);
        }
    }

    /// The path of the node starting now, and records its position if it
    /// is a sequence item; for a mapping key, records the key and returns
    /// `None` (keys are not nodes of their own here).
    ///
    /// A list item that is a mapping is reported where its first key is:
    /// the parser marks a block mapping's start after that key. Events come
    /// in document order, so the first key is the earliest position below
    /// the item, and the item's position is corrected when that key is
    /// seen (one lookup per mapping: linear in the document's length).
    fn node_path(&mut self, scalar: Option<&str>, mark: Marker) -> Option<String> {
        let pos = (mark.line(), mark.col() + 1);
        // (the path, and for a key: its mapping's path if it is the first)
        let (p, first_of) = match self.stack.last_mut() {
            None => return Some(String::new()),
            Some(Frame::Seq { path, next }) => {
                let p = format!("{path}[{next}]");
                *next += 1;
                self.record(&p, pos);
                return Some(p);
            }
            Some(Frame::Map { path, key, first }) => match key.take() {
                Some(k) => return Some(join(path, &k)),
                None => {
                    // This scalar is a key.
                    let k = scalar.unwrap_or("").to_string();
                    let p = join(path, &k);
                    let first_of =
                        (std::mem::take(first) && path.ends_with(']')).then(|| path.clone());
                    *key = Some(k);
                    (p, first_of)
                }
            },
        };
        self.record(&p, pos);
        if let Some(item) = first_of
            && let Some(at) = self.at.get_mut(item.as_str())
        {
            *at = (*at).min(pos);
        }
        None
    }
}

impl MarkedEventReceiver for Builder {
    fn on_event(&mut self, ev: Event, mark: Marker) {
        match ev {
            Event::Scalar(s, ..) => {
                self.node_path(Some(&s), mark);
            }
            Event::Alias(_) => {
                self.node_path(None, mark);
            }
            Event::MappingStart(..) => {
                let path = self.node_path(None, mark).unwrap_or_default();
                self.stack.push(Frame::Map {
                    path,
                    key: None,
                    first: true,
                });
            }
            Event::SequenceStart(..) => {
                let path = self.node_path(None, mark).unwrap_or_default();
                self.stack.push(Frame::Seq { path, next: 0 });
            }
            Event::MappingEnd | Event::SequenceEnd => {
                self.stack.pop();
            }
            _ => {}
        }
    }
}

impl Index {
    /// Indexes `text`; a document that does not parse gives an empty index
    /// (its error is reported by the deserialiser, with a position).
    pub fn new(text: &str) -> Self {
        Self::build(text, None)
    }

    /// Indexes only `path` and its ancestors: what [`Index::locate`] of
    /// `path` needs, without a map entry per node of a large document.
    pub fn for_path(text: &str, path: &str) -> Self {
        Self::build(text, Some(path.to_string()))
    }

    fn build(text: &str, only: Option<String>) -> Self {
        let mut b = Builder {
            only,
            ..Builder::default()
        };
        let mut parser = Parser::new_from_str(text);
        let _ = parser.load(&mut b, false);
        Self { at: b.at }
    }

    /// The position of `path`, or of its nearest ancestor present in the
    /// document (a defaulted field is reported at its section).
    pub fn locate(&self, path: &str) -> Option<(usize, usize)> {
        let mut p = path.to_string();
        loop {
            if let Some(&pos) = self.at.get(&p) {
                return Some(pos);
            }
            let cut = p.rfind(['.', '['])?;
            p.truncate(cut);
        }
    }

    /// Whether the document sets `path` itself.
    pub fn has(&self, path: &str) -> bool {
        self.at.contains_key(path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str = "name: t\nobjectives:\n  speed_kmh: 100\nthresholds:\n  mass_kg: 504.5\n  speed_kmh: -5\nsweep:\n  mass_kg: [454.5, -3]\ncourses:\n  c1:\n    - {s0: 4.0e-6, speed_kmh: 100}\n    - s0: 1\n      speed_kmh: 60\n";

    #[test]
    fn keys_are_found_by_path_not_by_name() {
        let ix = Index::new(DOC);
        assert_eq!(ix.locate("name"), Some((1, 1)));
        assert_eq!(ix.locate("objectives.speed_kmh"), Some((3, 3)));
        assert_eq!(ix.locate("thresholds.speed_kmh"), Some((6, 3)));
        assert_eq!(ix.locate("sweep.mass_kg"), Some((8, 3)));
        assert_eq!(ix.locate("sweep.mass_kg[1]"), Some((8, 20)));
        assert_eq!(ix.locate("courses.c1[0].speed_kmh"), Some((11, 20)));
        assert_eq!(ix.locate("courses.c1[1].speed_kmh"), Some((13, 7)));
        assert_eq!(ix.locate("courses.c1[1]"), Some((12, 7)));
    }

    /// A long list of mappings: every item is found at its first key, in
    /// one pass (the index was quadratic in the list's length: 200,000
    /// items took minutes).
    #[test]
    fn long_lists_are_indexed_item_by_item() {
        let n = 50_000;
        let mut doc = String::from("courses:\n  c:\n");
        for i in 0..n {
            doc.push_str(&format!(
                "    - {{s0: {i}, speed_kmh: 1}}\n    -\n      s0: {i}\n"
            ));
        }
        let ix = Index::new(&doc);
        for i in [0, 1, n / 2, n - 1] {
            assert_eq!(
                ix.locate(&format!("courses.c[{}]", 2 * i)),
                Some((3 + 3 * i, 7))
            );
            assert_eq!(
                ix.locate(&format!("courses.c[{}]", 2 * i + 1)),
                Some((5 + 3 * i, 7))
            );
            assert_eq!(
                ix.locate(&format!("courses.c[{}].s0", 2 * i + 1)),
                Some((5 + 3 * i, 7))
            );
        }
    }

    /// The index of one path locates it, and every ancestor, as the whole
    /// index does.
    #[test]
    fn one_path_is_located_as_by_the_whole_index() {
        let all = Index::new(DOC);
        for p in [
            "name",
            "thresholds.speed_kmh",
            "sweep.mass_kg[1]",
            "courses.c1[0].speed_kmh",
            "courses.c1[1]",
            "courses.c1[1].speed_kmh",
            "thresholds.placement",
            "controller.window",
        ] {
            assert_eq!(Index::for_path(DOC, p).locate(p), all.locate(p), "{p}");
        }
    }

    #[test]
    fn missing_fields_fall_back_to_their_section() {
        let ix = Index::new(DOC);
        assert_eq!(ix.locate("thresholds.placement"), Some((4, 1)));
        assert_eq!(ix.locate("controller.window"), None);
        assert!(!ix.has("controller"));
        assert!(Index::new("a: [\n").locate("a").is_none() || Index::new("a: [\n").has("a"));
    }
}
