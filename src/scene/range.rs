//! Numbers the renderer cannot compute with: TOML's `inf` and `nan`, and numbers too large for
//! the 32-bit floats it computes with (TOML numbers are f64, and serde turns 1e308 into an f32
//! infinity without a word). This walk over the document finds the first, with its line and key,
//! before any field is checked, so that none can pass a check by comparing false (NaN) or draw a
//! wrong picture (an infinite shutter, radius or size). Also where a key of a table stands
//! ([`key_span`]), for the messages of checks made after parsing.

use std::ops::Range;

use serde::de::{Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use toml::Spanned;

/// The first number that is not finite or is out of range: its key (the innermost table key
/// above it) and place.
pub struct OutOfRange {
    pub key: String,
    pub value: f64,
    pub span: Range<usize>,
}

/// Not finite, or beyond ±f32::MAX.
fn out_of_range(x: f64) -> bool {
    !(x.abs() <= f32::MAX as f64)
}

/// A value of the document, reduced to what the walk needs.
enum Node {
    Float(f64),
    /// A table, an array or a non-float scalar, with the first offender inside it.
    Other(Option<OutOfRange>),
}

struct NodeVisitor;

impl<'de> Visitor<'de> for NodeVisitor {
    type Value = Node;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("any TOML value")
    }

    fn visit_f64<E>(self, v: f64) -> Result<Node, E> {
        Ok(Node::Float(v))
    }
    fn visit_i64<E>(self, _: i64) -> Result<Node, E> {
        Ok(Node::Other(None))
    }
    fn visit_u64<E>(self, _: u64) -> Result<Node, E> {
        Ok(Node::Other(None))
    }
    fn visit_bool<E>(self, _: bool) -> Result<Node, E> {
        Ok(Node::Other(None))
    }
    fn visit_str<E>(self, _: &str) -> Result<Node, E> {
        Ok(Node::Other(None))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Node, A::Error> {
        let mut found = None;
        while let Some(item) = seq.next_element::<Spanned<Node>>()? {
            found = found.or_else(|| offender(item, ""));
        }
        Ok(Node::Other(found))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Node, A::Error> {
        let mut found = None;
        while let Some(key) = map.next_key::<String>()? {
            let value = map.next_value::<Spanned<Node>>()?;
            found = found.or_else(|| offender(value, &key));
        }
        Ok(Node::Other(found))
    }
}

/// The offender in `item`, named by `key` unless something deeper already named it.
fn offender(item: Spanned<Node>, key: &str) -> Option<OutOfRange> {
    let span = item.span();
    match item.into_inner() {
        Node::Float(value) if out_of_range(value) => Some(OutOfRange { key: key.to_string(), value, span }),
        Node::Float(_) => None,
        Node::Other(found) => {
            found.map(|f| if f.key.is_empty() { OutOfRange { key: key.to_string(), ..f } } else { f })
        }
    }
}

impl<'de> Deserialize<'de> for Node {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(NodeVisitor)
    }
}

/// The first number in the document that is not finite or beyond the range of a 32-bit float,
/// if any. `text` must already have parsed as TOML (a parse error here is not reported again).
pub fn first_out_of_range(text: &str) -> Option<OutOfRange> {
    match toml::from_str::<Node>(text) {
        Ok(Node::Other(found)) => found,
        _ => None,
    }
}

/// The keys of the tables `[camera]` and `[render]`, with their values' places.
#[derive(serde::Deserialize)]
struct Tables {
    #[serde(default)]
    camera: std::collections::HashMap<String, Spanned<serde::de::IgnoredAny>>,
    #[serde(default)]
    render: std::collections::HashMap<String, Spanned<serde::de::IgnoredAny>>,
}

/// Where the value of `key` in `[table]` (camera or render) stands, if the document gives it.
/// Parsed again only for a message, so a scene that is right pays nothing for it.
pub fn key_span(text: &str, table: &str, key: &str) -> Option<Range<usize>> {
    let tables: Tables = toml::from_str(text).ok()?;
    let keys = if table == "camera" { tables.camera } else { tables.render };
    keys.get(key).map(Spanned::span)
}
