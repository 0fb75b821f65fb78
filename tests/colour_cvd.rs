//! Colour-vision deficiency simulation (`ashlar::colour::cvd`): identity and dichromat limits,
//! greys kept, the published matrices, and parsing.

mod common;

use ashlar::colour::cvd::{Cvd, CvdKind};
use ashlar::colour::delta_e::ciede2000;
use ashlar::colour::illuminant::d65_white_xyz;
use ashlar::colour::lab::xyz_to_lab;
use ashlar::colour::rgb_space::linear_srgb_to_xyz;
use ashlar::colour::ColourError;
use common::cpu::max_abs_diff;

// ---------------------------------------------------------------- CVD

const ANOMALIES: [CvdKind; 3] = [CvdKind::Protanomaly, CvdKind::Deuteranomaly, CvdKind::Tritanomaly];
const DICHROMACIES: [CvdKind; 3] = [CvdKind::Protanopia, CvdKind::Deuteranopia, CvdKind::Tritanopia];

#[test]
fn cvd_severity_zero_is_identity_and_one_is_the_dichromat() {
    let colours = [[0.2, 0.5, 0.7], [1.0, 0.0, 0.0], [0.0, 0.3, 0.1]];
    for (anomaly, dichromat) in ANOMALIES.into_iter().zip(DICHROMACIES) {
        let zero = Cvd { kind: anomaly, severity: 0.0 };
        let full = Cvd { kind: anomaly, severity: 1.0 };
        let di = Cvd { kind: dichromat, severity: 1.0 };
        for c in colours {
            assert!(max_abs_diff(&zero.simulate_linear(c), &c) < 1e-12);
            assert_eq!(full.simulate_linear(c), di.simulate_linear(c));
        }
    }
}

#[test]
fn cvd_keeps_white_and_greys() {
    for kind in ANOMALIES.into_iter().chain(DICHROMACIES) {
        for severity in [0.0, 0.25, 0.6, 1.0] {
            let cvd = Cvd { kind, severity };
            for g in [1.0, 0.5, 0.18] {
                let out = cvd.simulate_linear([g; 3]);
                // The published matrices are rounded to 6 decimals: rows sum to 1 ± 2e-6.
                assert!(max_abs_diff(&out, &[g; 3]) < 5e-6, "{kind:?} {severity}: {out:?}");
            }
        }
    }
}

#[test]
fn cvd_matches_published_matrix_and_interpolates() {
    // Machado et al. 2009, protanopia (severity 1.0), first row.
    let m = Cvd { kind: CvdKind::Protanopia, severity: 1.0 }.matrix();
    assert_eq!(m[0], [0.152286, 1.052583, -0.204868]);
    // Deuteranomaly 0.6, first row, from the published table.
    let m = Cvd { kind: CvdKind::Deuteranomaly, severity: 0.6 }.matrix();
    assert!(max_abs_diff(&m[0], &[0.498864, 0.674741, -0.173604]) < 1e-12, "{m:?}");
    // Between tabulated severities: the average of the neighbours.
    let c = [0.3, 0.6, 0.1];
    let at = |s: f64| Cvd { kind: CvdKind::Tritanomaly, severity: s }.simulate_linear(c);
    let (a, b, mid) = (at(0.5), at(0.6), at(0.55));
    assert!(max_abs_diff(&mid, &[0, 1, 2].map(|k| (a[k] + b[k]) / 2.0)) < 1e-12);
    // Red and green become hard to tell apart for a deuteranope: their difference shrinks.
    let d = Cvd { kind: CvdKind::Deuteranopia, severity: 1.0 };
    let (r, g) = (d.simulate_linear([0.8, 0.2, 0.1]), d.simulate_linear([0.2, 0.5, 0.1]));
    let before = ciede2000(lab_of([0.8, 0.2, 0.1]), lab_of([0.2, 0.5, 0.1]));
    let after = ciede2000(lab_of(r), lab_of(g));
    assert!(after < 0.5 * before, "{before} -> {after}");
}

fn lab_of(linear: [f64; 3]) -> [f64; 3] {
    xyz_to_lab(linear_srgb_to_xyz(linear), d65_white_xyz())
}

#[test]
fn cvd_parsing() {
    let p = |s: &str| s.parse::<Cvd>();
    assert_eq!(p("deuteranopia").unwrap(), Cvd { kind: CvdKind::Deuteranopia, severity: 1.0 });
    assert_eq!(p("protanomaly:0.6").unwrap(), Cvd { kind: CvdKind::Protanomaly, severity: 0.6 });
    assert_eq!(p("Tritanomaly").unwrap().severity, 1.0);
    for bad in ["protanomaly:1.5", "protanomaly:-0.1", "protanomaly:x", "protanomaly:nan"] {
        let e = p(bad).unwrap_err();
        assert!(matches!(e, ColourError::InvalidSeverity(_)), "{bad}: {e}");
    }
    let e = p("deuteranopia:0.5").unwrap_err().to_string();
    assert!(e.contains("deuteranomaly:S"), "{e}");
    let e = p("greenblind").unwrap_err().to_string();
    assert!(e.contains("unknown colour-vision deficiency 'greenblind'"), "{e}");
}
