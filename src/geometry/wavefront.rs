//! What OBJ and MTL files (Wavefront's formats) share as text. Real files come from many
//! programs: UTF-16 with a byte-order mark from some Windows tools, a UTF-8 BOM from others,
//! Latin-1 bytes in names and comments, CR LF or old Mac CR line ends, and long lines continued
//! with a backslash. So the text is bytes: a BOM decides the encoding (UTF-16 is decoded to
//! UTF-8, a UTF-8 BOM skipped), keywords and numbers are ASCII, and names are compared as the
//! bytes they are, shown with any byte that is not UTF-8 replaced.

use std::borrow::Cow;

/// `bytes` as UTF-8 (or an ASCII superset: any byte may remain in names and comments).
pub fn decode(bytes: Vec<u8>) -> Vec<u8> {
    let utf16 = |big: bool| {
        let units = bytes[2..].chunks(2).map(|c| {
            let pair = [c[0], *c.get(1).unwrap_or(&0)];
            if big {
                u16::from_be_bytes(pair)
            } else {
                u16::from_le_bytes(pair)
            }
        });
        char::decode_utf16(units).map(|c| c.unwrap_or(char::REPLACEMENT_CHARACTER)).collect::<String>().into_bytes()
    };
    match bytes.get(..3) {
        Some([0xEF, 0xBB, 0xBF]) => bytes[3..].to_vec(),
        _ => match bytes.get(..2) {
            Some([0xFF, 0xFE]) => utf16(false),
            Some([0xFE, 0xFF]) => utf16(true),
            _ => bytes,
        },
    }
}

/// The bytes of a name or path as text for messages (and for paths, which the file system
/// takes as text): any byte that is not UTF-8 replaced.
pub fn show(bytes: &[u8]) -> Cow<'_, str> {
    String::from_utf8_lossy(bytes)
}

/// The lines of a file, numbered from 1: ended by LF, CR LF or CR. A line whose last
/// non-blank byte is a backslash continues on the next (OBJ's rule), except in a comment; it
/// is numbered by its first line.
pub struct Lines<'a> {
    text: &'a [u8],
    pos: usize,
    number: usize,
}

impl<'a> Lines<'a> {
    pub fn new(text: &'a [u8]) -> Self {
        Self { text, pos: 0, number: 0 }
    }

    /// The next physical line, without its end.
    fn raw(&mut self) -> &'a [u8] {
        let rest = &self.text[self.pos..];
        let end = memchr::memchr2(b'\n', b'\r', rest).unwrap_or(rest.len());
        let crlf = rest.get(end) == Some(&b'\r') && rest.get(end + 1) == Some(&b'\n');
        self.pos += end
            + if end == rest.len() {
                0
            } else if crlf {
                2
            } else {
                1
            };
        self.number += 1;
        &rest[..end]
    }
}

/// The line without its continuation backslash, if it ends in one.
fn continued(line: &[u8]) -> Option<&[u8]> {
    let body = trim(line);
    (body.last() == Some(&b'\\') && body.first() != Some(&b'#')).then(|| &body[..body.len() - 1])
}

impl<'a> Iterator for Lines<'a> {
    type Item = (usize, Cow<'a, [u8]>);

    fn next(&mut self) -> Option<Self::Item> {
        if self.pos >= self.text.len() {
            return None;
        }
        let line = self.raw();
        let number = self.number;
        let Some(mut body) = continued(line) else { return Some((number, Cow::Borrowed(line))) };
        let mut joined = Vec::new();
        loop {
            joined.extend_from_slice(body);
            joined.push(b' ');
            if self.pos >= self.text.len() {
                break;
            }
            let next = self.raw();
            match continued(next) {
                Some(b) => body = b,
                None => {
                    joined.extend_from_slice(next);
                    break;
                }
            }
        }
        Some((number, Cow::Owned(joined)))
    }
}

fn is_blank(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\x0b' | b'\x0c')
}

/// `s` without blanks at either end.
pub fn trim(s: &[u8]) -> &[u8] {
    let start = s.iter().position(|&b| !is_blank(b)).unwrap_or(s.len());
    let end = s.iter().rposition(|&b| !is_blank(b)).map_or(start, |e| e + 1);
    &s[start..end]
}

/// The line's keyword and the rest of it, trimmed (a name or path may hold blanks).
pub fn keyword(line: &[u8]) -> (&[u8], &[u8]) {
    let line = trim(line);
    let end = line.iter().position(|&b| is_blank(b)).unwrap_or(line.len());
    (&line[..end], trim(&line[end..]))
}

/// The blank-separated words of `s` up to a comment (a word that starts with `#`).
pub fn words(s: &[u8]) -> impl Iterator<Item = &[u8]> {
    s.split(|&b| is_blank(b)).filter(|w| !w.is_empty()).take_while(|w| w[0] != b'#')
}

/// A word as a number, or a message saying why it is not one.
pub fn number(word: &[u8]) -> Result<f32, String> {
    let parsed = std::str::from_utf8(word).ok().and_then(|w| w.parse::<f32>().ok());
    match parsed {
        Some(x) => Ok(x),
        None if word.contains(&b',') => {
            Err(format!("{:?} is not a number (a decimal comma? OBJ and MTL use points)", show(word)))
        }
        None => Err(format!("{:?} is not a number", show(word))),
    }
}

/// Where a line is, for messages: `file:line: `.
#[derive(Clone, Copy)]
pub struct At<'a> {
    pub file: &'a str,
    pub line: usize,
}

impl At<'_> {
    pub fn error(&self, msg: impl std::fmt::Display) -> crate::error::UserError {
        crate::error::UserError::Message(self.say(msg))
    }

    pub fn say(&self, msg: impl std::fmt::Display) -> String {
        format!("{}:{}: {msg}", self.file, self.line)
    }
}

/// A path as an OBJ or MTL names it, relative to the directory of the file `from` (which is
/// relative to the scene's source): `\` is a separator too, as Windows programs write them.
pub fn beside(from: &str, path: &[u8]) -> String {
    let path = show(path).replace('\\', "/");
    let dir = std::path::Path::new(from).parent().unwrap_or(std::path::Path::new(""));
    dir.join(path).to_string_lossy().into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lines(text: &[u8]) -> Vec<(usize, Vec<u8>)> {
        Lines::new(text).map(|(n, l)| (n, l.into_owned())).collect()
    }

    #[test]
    fn every_line_end_counts_and_a_backslash_continues() {
        let want =
            vec![(1, b"a".to_vec()), (2, b"b".to_vec()), (3, b"c".to_vec()), (4, b"".to_vec()), (5, b"d".to_vec())];
        assert_eq!(lines(b"a\nb\r\nc\r\rd"), want);
        assert_eq!(lines(b"f 1 2 \\\n 3\nx"), vec![(1, b"f 1 2   3".to_vec()), (3, b"x".to_vec())]);
        assert_eq!(lines(b"# C:\\dir\\\nv 0 0 0"), vec![(1, b"# C:\\dir\\".to_vec()), (2, b"v 0 0 0".to_vec())]);
    }

    #[test]
    fn a_bom_decides_the_encoding() {
        assert_eq!(decode(b"\xEF\xBB\xBFv 1".to_vec()), b"v 1");
        let le: Vec<u8> =
            [0xFF, 0xFE].into_iter().chain("v 1 \u{e6}".encode_utf16().flat_map(u16::to_le_bytes)).collect();
        assert_eq!(decode(le), "v 1 \u{e6}".as_bytes());
        let be: Vec<u8> = [0xFE, 0xFF].into_iter().chain("f 1".encode_utf16().flat_map(u16::to_be_bytes)).collect();
        assert_eq!(decode(be), b"f 1");
        assert_eq!(decode(b"Terraind\xe6k".to_vec()), b"Terraind\xe6k", "other bytes stay as they are");
    }
}
