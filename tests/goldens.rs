//! The golden images' bookkeeping: every golden has a threshold set from its measured spreads
//! (`tests/golden/thresholds.toml`: across llvmpipe configurations and across machines), and
//! every threshold belongs to a golden.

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
        let floor = 1.5 * l.spread.max(l.cross_machine) + 0.001;
        assert!(
            l.spread >= 0.0 && l.cross_machine >= 0.0 && l.threshold >= floor - 1e-6,
            "{name}: threshold {} must be at least 1.5 × max(spread {}, cross_machine {}) + 0.001",
            l.threshold,
            l.spread,
            l.cross_machine
        );
    }
}
