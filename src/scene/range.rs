//! Numbers too large for the 32-bit floats the renderer computes with. TOML numbers are f64, and
//! serde turns 1e308 into an f32 infinity without a word, so the scene's own checks would call
//! it "not finite"; this walk over the document finds such a number first, with its line and key.

use std::ops::Range;

use serde::de::{Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use toml::Spanned;

/// The first out-of-range number: its key (the innermost table key above it) and place.
pub struct OutOfRange {
    pub key: String,
    pub value: f64,
    pub span: Range<usize>,
}

/// Finite, but beyond ±f32::MAX.
fn out_of_range(x: f64) -> bool {
    x.is_finite() && x.abs() > f32::MAX as f64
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

/// The first number in the document beyond the range of a 32-bit float, if any. `text` must
/// already have parsed as TOML (a parse error here is not reported again).
pub fn first_out_of_range(text: &str) -> Option<OutOfRange> {
    match toml::from_str::<Node>(text) {
        Ok(Node::Other(found)) => found,
        _ => None,
    }
}
