//! The comments' contract with docs/bench.md: a comment says why in a few lines and links the
//! measurement behind it to a heading there (`docs/bench.md#uniform-reads`), and a trick that
//! only one driver rewards is tagged `WORKAROUND(driver version):` wherever it is made, so that
//! grep finds every one when that driver changes.

use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The source files the comments are read from: Rust under `src/` and `tests/`, build.rs, and
/// every shader.
fn sources() -> Vec<(PathBuf, String)> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(&path, out);
            } else {
                out.push(path);
            }
        }
    }
    let mut files = vec![root().join("build.rs")];
    for dir in ["src", "shaders", "tests"] {
        walk(&root().join(dir), &mut files);
    }
    let shader = |p: &Path| p.starts_with(root().join("shaders"));
    files
        .into_iter()
        .filter(|p| shader(p) || p.extension().is_some_and(|e| e == "rs"))
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p, text)
        })
        .collect()
}

/// The comment part of a line (`//`, `///` and `//!` alike), if it has one.
fn comment(line: &str) -> Option<&str> {
    line.find("//").map(|i| line[i..].trim_start_matches('/').trim_start_matches('!'))
}

/// GitHub's anchor for a Markdown heading: lower case, spaces to hyphens, and every other
/// character but letters, digits, `-` and `_` dropped.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// The anchors of docs/bench.md's headings.
fn bench_anchors() -> Vec<String> {
    let text = std::fs::read_to_string(root().join("docs/bench.md")).unwrap();
    text.lines().filter_map(|l| l.strip_prefix('#')).map(|l| anchor(l.trim_start_matches('#'))).collect()
}

/// Every heading of docs/bench.md that a comment links to, with where (an empty anchor, as in
/// `docs/bench.md#…`, is no link).
fn cited_anchors() -> Vec<(String, String)> {
    let mut out = Vec::new();
    for (path, text) in sources() {
        for (n, line) in text.lines().enumerate() {
            let Some(c) = comment(line) else { continue };
            let mut rest = c;
            while let Some(i) = rest.find("docs/bench.md#") {
                rest = &rest[i + "docs/bench.md#".len()..];
                let end = rest.find(|c: char| !(c.is_alphanumeric() || c == '-' || c == '_')).unwrap_or(rest.len());
                if end > 0 {
                    out.push((rest[..end].to_string(), format!("{}:{}", path.display(), n + 1)));
                }
            }
        }
    }
    out
}

#[test]
fn the_anchor_of_a_heading_is_githubs() {
    assert_eq!(anchor(" Uniform reads"), "uniform-reads");
    assert_eq!(
        anchor(" `ashlar bench`: a reference for comparing devices"),
        "ashlar-bench-a-reference-for-comparing-devices"
    );
    assert_eq!(anchor(" spirv-opt"), "spirv-opt");
}

#[test]
fn every_measurement_a_comment_cites_is_a_heading_of_the_bench_doc() {
    let anchors = bench_anchors();
    let cited = cited_anchors();
    assert!(cited.len() >= 20, "only {} citations of docs/bench.md#…: is the scan broken?", cited.len());
    let missing: Vec<String> =
        cited.iter().filter(|(a, _)| !anchors.contains(a)).map(|(a, at)| format!("{at}: #{a}")).collect();
    assert!(missing.is_empty(), "comments cite headings docs/bench.md does not have: {missing:?}");
}

#[test]
fn every_workaround_is_tagged_alike_and_links_its_measurement() {
    let mut found = 0;
    let mut bad = Vec::new();
    for (path, text) in sources() {
        let lines: Vec<&str> = text.lines().collect();
        for (n, line) in lines.iter().enumerate() {
            let Some(c) = comment(line) else { continue };
            let Some(i) = c.find("WORKAROUND") else { continue };
            // This file's own docs name the tag; they are not a workaround.
            if path.ends_with("tests/comments.rs") {
                continue;
            }
            found += 1;
            let at = format!("{}:{}", path.display(), n + 1);
            // WORKAROUND(driver version): with the version a dotted number.
            let tag = &c[i + "WORKAROUND".len()..];
            let well_formed = tag.strip_prefix('(').and_then(|t| t.split_once("):")).is_some_and(|(inside, _)| {
                inside.split_once(' ').is_some_and(|(driver, version)| {
                    !driver.is_empty()
                        && driver.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')
                        && !version.is_empty()
                        && version.split('.').all(|p| !p.is_empty() && p.chars().all(|c| c.is_ascii_digit()))
                })
            });
            if !well_formed {
                bad.push(format!("{at}: not `WORKAROUND(driver version): …`: {}", line.trim()));
            }
            // The comment the tag is in (its run of comment lines) links the measurement.
            let is_comment = |l: &&str| l.trim_start().starts_with("//");
            let start = lines[..n].iter().rposition(|l| !is_comment(l)).map_or(0, |k| k + 1);
            let end = lines[n + 1..].iter().position(|l| !is_comment(l)).map_or(lines.len(), |k| n + 1 + k);
            if !lines[start.min(n)..end].iter().any(|l| l.contains("docs/bench.md#")) {
                bad.push(format!("{at}: no docs/bench.md#… link in its comment"));
            }
        }
    }
    assert!(found >= 10, "only {found} workarounds found: is the scan broken?");
    assert!(bad.is_empty(), "{bad:#?}");
}

/// Whether a comment reports a timing before and after: an arrow, and a number with a time
/// unit (`37.6 → 28.8 ms`, `1.5 s → 0.3 s`).
fn reports_a_timing(comment: &str) -> bool {
    let number = |s: &str| s.chars().next().is_some_and(|c| c.is_ascii_digit());
    let unit = |s: &str| matches!(s.trim_end_matches([',', ';', ')', '.', ':']), "ms" | "s");
    let words: Vec<&str> = comment.split_whitespace().collect();
    let timed = words.windows(2).any(|w| number(w[0]) && unit(w[1]))
        || words.iter().any(|w| number(w) && w.trim_end_matches([',', ';', ')', '.']).ends_with("ms"));
    comment.contains('→') && timed
}

#[test]
fn the_timing_check_tells_a_timing_from_other_arrows() {
    assert!(reports_a_timing("direct twin at 16 spp 37.6 → 28.8 ms (docs/bench.md)."));
    assert!(reports_a_timing("creation 1.5 s → 0.3 s"));
    assert!(reports_a_timing("2.42 → 2.34ms, medians of 7"));
    assert!(!reports_a_timing("f64 → f32 rounded towards -∞"));
    assert!(!reports_a_timing("5.5e-4 → 3e-6 relative error in the near root"));
    assert!(!reports_a_timing("a watchdog resets a device after about 2 s"));
}

#[test]
fn no_comment_in_src_or_shaders_reports_a_timing_before_and_after() {
    let mut found = Vec::new();
    for (path, text) in sources() {
        if path.starts_with(root().join("tests")) {
            continue;
        }
        for (n, line) in text.lines().enumerate() {
            if comment(line).is_some_and(reports_a_timing) {
                found.push(format!("{}:{}: {}", path.display(), n + 1, line.trim()));
            }
        }
    }
    assert!(found.is_empty(), "timings belong in docs/bench.md, linked from the comment: {found:#?}");
}
