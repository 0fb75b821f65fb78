//! The golden images' bookkeeping: every golden has a threshold set from a measured spread
//! (`tests/golden/thresholds.toml`), and every threshold belongs to a golden.

mod common;

#[test]
fn every_golden_has_a_threshold_above_its_measured_spread() {
    let limits = common::golden_limits();
    let dir = common::root().join("tests/golden");
    let mut pngs: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "png").then(|| p.file_stem().unwrap().to_string_lossy().into_owned())
        })
        .collect();
    pngs.sort();
    let named: Vec<String> = limits.keys().cloned().collect();
    assert_eq!(pngs, named, "tests/golden/*.png and the entries of thresholds.toml must match");
    for (name, l) in &limits {
        assert!(
            l.spread >= 0.0 && l.threshold > l.spread,
            "{name}: threshold {} must exceed the spread {}",
            l.threshold,
            l.spread
        );
    }
}
