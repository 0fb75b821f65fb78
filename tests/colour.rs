//! Tests of `ashlar::colour` against published values, round trips and invariants.

use ashlar::app::color::{evaluate, parse_numbers, parse_white, ColorArgs, Report};
use ashlar::colour::blackbody::{
    blackbody_xy, light_rgb_from_temperature, planck_radiance, wien_peak_wavelength_m, C2,
};
use ashlar::colour::cct::{cct, mccamy_cct};
use ashlar::colour::chromaticity::{
    uv_prime_to_xy, white_xyz, xy_to_uv1960, xy_to_uv_prime, xyz_to_uv_prime, xyz_to_xyy,
};
use ashlar::colour::cmf::{cie1931_2deg, cmf_at};
use ashlar::colour::cvd::{Cvd, CvdKind};
use ashlar::colour::delta_e::{ciede2000, delta_e_76};
use ashlar::colour::gamut::{clip_to_srgb, is_in_srgb_gamut, linear_rgb_in_gamut, map_to_srgb_gamut};
use ashlar::colour::hsv::{hls_to_rgb, hsv_to_rgb, rgb_to_hls, rgb_to_hsv};
use ashlar::colour::illuminant::{d65_spectrum, d65_white_xyz, illuminant_a_spectrum, A_XY, D65_XY, D65_XY_CIE};
use ashlar::colour::lab::xyz_to_lab;
use ashlar::colour::lch::to_lch;
use ashlar::colour::luma::{luma, relative_luminance};
use ashlar::colour::matrix::{inverse, Mat3};
use ashlar::colour::rgb_space::{linear_srgb_to_xyz, srgb_to_xyz_matrix, xyz_to_srgb_matrix};
use ashlar::colour::space::{convert, Space};
use ashlar::colour::spectrum::Spectrum;
use ashlar::colour::transfer::{gamma_decode, gamma_encode, srgb_decode, srgb_encode};
use ashlar::colour::ColourError;
use clap::Parser;
use proptest::prelude::*;

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

fn xy_of(xyz: [f64; 3]) -> [f64; 2] {
    let s = xyz[0] + xyz[1] + xyz[2];
    [xyz[0] / s, xyz[1] / s]
}

// ---------------------------------------------------------------- CIEDE2000

/// Sharma, Wu & Dalal (2005), "The CIEDE2000 color-difference formula: implementation
/// notes, supplementary test data, and mathematical observations", Color Research &
/// Application 30(1):21–30, Table 1: (L1, a1, b1, L2, a2, b2, ΔE00) for the 34 pairs.
#[rustfmt::skip]
const SHARMA_2005: [[f64; 7]; 34] = [
    [50.0000,   2.6772, -79.7751, 50.0000,   0.0000, -82.7485,  2.0425],
    [50.0000,   3.1571, -77.2803, 50.0000,   0.0000, -82.7485,  2.8615],
    [50.0000,   2.8361, -74.0200, 50.0000,   0.0000, -82.7485,  3.4412],
    [50.0000,  -1.3802, -84.2814, 50.0000,   0.0000, -82.7485,  1.0000],
    [50.0000,  -1.1848, -84.8006, 50.0000,   0.0000, -82.7485,  1.0000],
    [50.0000,  -0.9009, -85.5211, 50.0000,   0.0000, -82.7485,  1.0000],
    [50.0000,   0.0000,   0.0000, 50.0000,  -1.0000,   2.0000,  2.3669],
    [50.0000,  -1.0000,   2.0000, 50.0000,   0.0000,   0.0000,  2.3669],
    [50.0000,   2.4900,  -0.0010, 50.0000,  -2.4900,   0.0009,  7.1792],
    [50.0000,   2.4900,  -0.0010, 50.0000,  -2.4900,   0.0010,  7.1792],
    [50.0000,   2.4900,  -0.0010, 50.0000,  -2.4900,   0.0011,  7.2195],
    [50.0000,   2.4900,  -0.0010, 50.0000,  -2.4900,   0.0012,  7.2195],
    [50.0000,  -0.0010,   2.4900, 50.0000,   0.0009,  -2.4900,  4.8045],
    [50.0000,  -0.0010,   2.4900, 50.0000,   0.0010,  -2.4900,  4.8045],
    [50.0000,  -0.0010,   2.4900, 50.0000,   0.0011,  -2.4900,  4.7461],
    [50.0000,   2.5000,   0.0000, 50.0000,   0.0000,  -2.5000,  4.3065],
    [50.0000,   2.5000,   0.0000, 73.0000,  25.0000, -18.0000, 27.1492],
    [50.0000,   2.5000,   0.0000, 61.0000,  -5.0000,  29.0000, 22.8977],
    [50.0000,   2.5000,   0.0000, 56.0000, -27.0000,  -3.0000, 31.9030],
    [50.0000,   2.5000,   0.0000, 58.0000,  24.0000,  15.0000, 19.4535],
    [50.0000,   2.5000,   0.0000, 50.0000,   3.1736,   0.5854,  1.0000],
    [50.0000,   2.5000,   0.0000, 50.0000,   3.2972,   0.0000,  1.0000],
    [50.0000,   2.5000,   0.0000, 50.0000,   1.8634,   0.5757,  1.0000],
    [50.0000,   2.5000,   0.0000, 50.0000,   3.2592,   0.3350,  1.0000],
    [60.2574, -34.0099,  36.2677, 60.4626, -34.1751,  39.4387,  1.2644],
    [63.0109, -31.0961,  -5.8663, 62.8187, -29.7946,  -4.0864,  1.2630],
    [61.2901,   3.7196,  -5.3901, 61.4292,   2.2480,  -4.9620,  1.8731],
    [35.0831, -44.1164,   3.7933, 35.0232, -40.0716,   1.5901,  1.8645],
    [22.7233,  20.0904, -46.6940, 23.0331,  14.9730, -42.5619,  2.0373],
    [36.4612,  47.8580,  18.3852, 36.2715,  50.5065,  21.2231,  1.4146],
    [90.8027,  -2.0831,   1.4410, 91.1528,  -1.6435,   0.0447,  1.4441],
    [90.9257,  -0.5406,  -0.9208, 88.6381,  -0.8985,  -0.7239,  1.5381],
    [ 6.7747,  -0.2908,  -2.4247,  5.8714,  -0.0985,  -2.2286,  0.6377],
    [ 2.0776,   0.0795,  -1.1350,  0.9033,  -0.0636,  -0.5514,  0.9082],
];

#[test]
fn ciede2000_matches_sharma_wu_dalal_34_pairs() {
    let mut worst = (0.0f64, 0usize);
    for (i, p) in SHARMA_2005.iter().enumerate() {
        let (lab1, lab2) = ([p[0], p[1], p[2]], [p[3], p[4], p[5]]);
        let de = ciede2000(lab1, lab2);
        let err = (de - p[6]).abs();
        assert!(err <= 1e-4, "pair {}: got {de:.6}, published {}", i + 1, p[6]);
        // The formula is symmetric in its two colours.
        assert!((ciede2000(lab2, lab1) - de).abs() < 1e-12, "pair {} asymmetric", i + 1);
        if err > worst.0 {
            worst = (err, i + 1);
        }
    }
    eprintln!("CIEDE2000: max deviation from Sharma et al. over 34 pairs = {:.2e} (pair {})", worst.0, worst.1);
}

#[test]
fn delta_e_76_is_euclidean() {
    assert_eq!(delta_e_76([50.0, 0.0, 0.0], [50.0, 3.0, 4.0]), 5.0);
    assert_eq!(ciede2000([40.0, 10.0, -5.0], [40.0, 10.0, -5.0]), 0.0);
}

// ---------------------------------------------------------------- transfer, luma

#[test]
fn srgb_encode_of_18_percent_grey() {
    assert!((srgb_encode(0.18) - 0.461_356_1).abs() < 1e-7, "{}", srgb_encode(0.18));
    assert!((srgb_decode(0.461_356_1) - 0.18).abs() < 1e-7);
    // The two segments and their ends.
    assert_eq!(srgb_encode(0.0), 0.0);
    assert!((srgb_encode(1.0) - 1.0).abs() < 1e-15);
    assert!((srgb_encode(0.002) - 0.02584).abs() < 1e-12);
    // Extended range: odd symmetry.
    assert_eq!(srgb_encode(-0.18), -srgb_encode(0.18));
}

#[test]
fn srgb_transfer_round_trips_across_the_knee() {
    for i in 0..=20_000 {
        let e = -0.5 + 2.0 * i as f64 / 20_000.0;
        assert!((srgb_encode(srgb_decode(e)) - e).abs() < 1e-12, "encoded {e}");
        assert!((srgb_decode(srgb_encode(e)) - e).abs() < 1e-12, "linear {e}");
    }
    // Densely around the knee, where the standard's constants meet only to 3e-8.
    for i in 0..=2000 {
        let e = 0.0404 + 1e-7 * i as f64;
        assert!((srgb_encode(srgb_decode(e)) - e).abs() < 1e-12, "encoded {e}");
    }
}

#[test]
fn power_gamma_round_trips() {
    for g in [1.8, 2.2, 2.4] {
        for v in [0.0, 0.01, 0.5, 1.0, 2.0, -0.3] {
            assert!((gamma_decode(gamma_encode(v, g), g) - v).abs() < 1e-14);
        }
    }
    assert!((gamma_decode(0.5, 2.2) - 0.5f64.powf(2.2)).abs() < 1e-15);
}

#[test]
fn luma_and_relative_luminance_differ() {
    // The notes' warning: same weights, different quantities. Mid-grey in code values is
    // luma 0.5 but only 21% of white's luminance.
    let grey = [0.5; 3];
    assert!((luma(grey) - 0.5).abs() < 1e-12);
    let y = relative_luminance(grey.map(srgb_decode));
    assert!((y - 0.214_041).abs() < 1e-6, "{y}");
    assert!((relative_luminance([1.0; 3]) - 1.0).abs() < 1e-12);
    // The derived luminance weights round to the notes' 0.2126/0.7152/0.0722.
    for (k, w) in [0.2126, 0.7152, 0.0722].into_iter().enumerate() {
        let mut e = [0.0; 3];
        e[k] = 1.0;
        assert!((relative_luminance(e) - w).abs() < 5e-5);
    }
}

// ---------------------------------------------------------------- CMFs, spectra, illuminants

#[test]
fn cmf_table_shape_and_published_check_values() {
    let t = cie1931_2deg();
    assert_eq!(t.len(), 471);
    assert_eq!((t[0].wavelength_nm, t[470].wavelength_nm), (360.0, 830.0));
    // CIE 015:2004 Table T.4 (1 nm CIE 1931 2°): 555 nm and 600 nm.
    let at555 = cmf_at(555.0);
    let at600 = cmf_at(600.0);
    assert!(max_abs_diff(&at555, &[0.512_050_1, 1.0, 0.005_749_999]) < 1e-12, "{at555:?}");
    assert!(max_abs_diff(&at600, &[1.0622, 0.631, 0.0008]) < 1e-12, "{at600:?}");
    // ȳ peaks at 555 nm with value 1 (it is V(λ)).
    let peak = t.iter().max_by(|a, b| a.xyz[1].total_cmp(&b.xyz[1])).unwrap();
    assert_eq!(peak.wavelength_nm, 555.0);
    // Interpolation between rows and zero outside the table.
    let mid = cmf_at(555.5);
    let (a, b) = (cmf_at(555.0), cmf_at(556.0));
    assert!(max_abs_diff(&mid, &[0, 1, 2].map(|k| (a[k] + b[k]) / 2.0)) < 1e-15);
    assert_eq!(cmf_at(300.0), [0.0; 3]);
    assert_eq!(cmf_at(900.0), [0.0; 3]);
}

#[test]
fn equal_energy_spectrum_is_near_one_third() {
    let e = Spectrum::from_fn(360.0, 830.0, 1.0, |_| 1.0).unwrap();
    let xy = xy_of(e.to_xyz());
    assert!(max_abs_diff(&xy, &[1.0 / 3.0; 2]) < 2e-4, "{xy:?}");
}

#[test]
fn spectrum_rejects_bad_samples() {
    assert!(Spectrum::from_samples(vec![(500.0, 1.0)]).is_err());
    assert!(Spectrum::from_samples(vec![(500.0, 1.0), (400.0, 1.0)]).is_err());
    assert!(Spectrum::from_samples(vec![(400.0, f64::NAN), (500.0, 1.0)]).is_err());
    let s = Spectrum::from_samples(vec![(400.0, 0.0), (500.0, 1.0)]).unwrap();
    assert_eq!(s.value_at(450.0), 0.5);
    assert_eq!(s.value_at(600.0), 0.0);
}

#[test]
fn d65_spectrum_gives_published_white_and_the_notes_xn_zn() {
    let xyz = d65_spectrum().to_xyz();
    let xy = xy_of(xyz);
    // CIE 015:2004 Table T.3: D65 (2°) x = 0.31271, y = 0.32902.
    assert!(max_abs_diff(&xy, &D65_XY_CIE) < 5e-5, "{xy:?}");
    // The notes' Xn = 95.047, Zn = 108.883 for Yn = 100 (ASTM E308).
    let (xn, zn) = (100.0 * xyz[0] / xyz[1], 100.0 * xyz[2] / xyz[1]);
    assert!((xn - 95.047).abs() < 0.01 && (zn - 108.883).abs() < 0.01, "{xn} {zn}");
    // Its CCT: D65 is nominally 6504 K. This xy, from the 5 nm table interpolated to 1 nm,
    // is 1.6e-5 off the CIE's in x, which moves the CCT by about 1 K (6502.6 K here).
    let t = cct(xy).unwrap().kelvin;
    eprintln!("D65 from its spectrum: xy {xy:?}, CCT {t:.2} K");
    assert!((t - 6504.0).abs() < 2.0, "D65 CCT {t}");
}

#[test]
fn d65_white_point_cct_is_6504() {
    for xy in [D65_XY, D65_XY_CIE] {
        let c = cct(xy).unwrap();
        eprintln!("D65 {xy:?}: CCT {:.3} K, Duv {:+.5}", c.kelvin, c.duv);
        assert!((c.kelvin - 6504.0).abs() < 1.0);
        // D65 lies above the locus (greener), by Duv ≈ +0.0032.
        assert!((c.duv - 0.0032).abs() < 0.0002, "{}", c.duv);
    }
}

#[test]
fn illuminant_a_is_planckian_at_2856_k() {
    let xy = xy_of(illuminant_a_spectrum().to_xyz());
    assert!(max_abs_diff(&xy, &A_XY) < 5e-5, "{xy:?}");
    // A is Planck's law with c2 = 1.435e-2 at 2848 K: with CODATA c2 that is this:
    let expected = 2848.0 * C2 / 1.435e-2;
    let c = cct(xy).unwrap();
    assert!((c.kelvin - expected).abs() < 0.1, "{} vs {expected}", c.kelvin);
    assert!(c.duv.abs() < 1e-6);
}

// ---------------------------------------------------------------- black body

#[test]
fn planck_peak_agrees_with_wien_and_total_with_stefan_boltzmann() {
    for t in [1000.0, 3000.0, 5778.0, 10000.0] {
        let peak = wien_peak_wavelength_m(t);
        let l0 = planck_radiance(peak, t);
        assert!(l0 > planck_radiance(peak * 1.001, t) && l0 > planck_radiance(peak * 0.999, t));
    }
    // ∫ π L dλ = σ T⁴, σ = 5.670374419e-8 W m⁻² K⁻⁴ (CODATA 2018): checks c1, c2 together.
    let t = 5000.0;
    let n = 200_000;
    let (lo, hi) = (50e-9f64.ln(), 1e-3f64.ln());
    let total: f64 = (0..n)
        .map(|i| {
            let l = (lo + (hi - lo) * (i as f64 + 0.5) / n as f64).exp();
            std::f64::consts::PI * planck_radiance(l, t) * l * (hi - lo) / n as f64
        })
        .sum();
    let sigma_t4 = 5.670_374_419e-8 * t.powi(4);
    assert!((total / sigma_t4 - 1.0).abs() < 1e-6, "{}", total / sigma_t4);
}

#[test]
fn planckian_locus_matches_published_chromaticities() {
    // Planckian locus, CIE 1931 2° (Wyszecki & Stiles, Color Science, 2nd ed., Table 1(3.3.4)),
    // to the 4 digits printed.
    for (t, x, y) in
        [(2000.0, 0.5267, 0.4133), (3000.0, 0.4369, 0.4041), (5000.0, 0.3451, 0.3516), (6500.0, 0.3135, 0.3236)]
    {
        let xy = blackbody_xy(t).unwrap();
        assert!(max_abs_diff(&xy, &[x, y]) < 1e-4, "{t} K: {xy:?}");
    }
    assert!(matches!(blackbody_xy(999.0), Err(ColourError::TemperatureOutOfRange(_))));
    assert!(blackbody_xy(100_000.0).is_ok());
    assert!(blackbody_xy(f64::NAN).is_err());
}

#[test]
fn light_rgb_from_temperature_has_unit_luminance() {
    for t in [1000.0, 1500.0, 2700.0, 4000.0, 6500.0, 10000.0, 40000.0, 100000.0] {
        let rgb = light_rgb_from_temperature(t).unwrap();
        assert!(rgb.iter().all(|c| *c >= 0.0), "{t}: {rgb:?}");
        assert!((relative_luminance(rgb) - 1.0).abs() < 1e-12, "{t}: {rgb:?}");
    }
    // In gamut above ~1900 K: no clipping, so the chromaticity is the black body's.
    let rgb = light_rgb_from_temperature(2700.0).unwrap();
    let xy = xy_of(linear_srgb_to_xyz(rgb));
    assert!(max_abs_diff(&xy, &blackbody_xy(2700.0).unwrap()) < 1e-12);
    // 1000 K is outside the gamut: blue is clipped to 0.
    assert_eq!(light_rgb_from_temperature(1000.0).unwrap()[2], 0.0);
    // 6500 K is within 5% of white; warmer is redder.
    let w = light_rgb_from_temperature(6500.0).unwrap();
    assert!(w.iter().all(|c| (c - 1.0).abs() < 0.05), "{w:?}");
    let (a, b) = (light_rgb_from_temperature(2700.0).unwrap(), light_rgb_from_temperature(5000.0).unwrap());
    assert!(a[0] / a[2] > b[0] / b[2]);
    assert!(light_rgb_from_temperature(500.0).is_err());
}

// ---------------------------------------------------------------- CCT

/// A chromaticity offset from the locus at `t` by `duv` along the normal, in CIE 1960 uv.
fn off_locus(t: f64, duv: f64) -> [f64; 2] {
    let m = 1e6 / t;
    let p = xy_to_uv1960(blackbody_xy(1e6 / m).unwrap());
    let q = xy_to_uv1960(blackbody_xy(1e6 / (m + 1e-4)).unwrap());
    let (du, dv) = (q[0] - p[0], q[1] - p[1]);
    let n = (du * du + dv * dv).sqrt();
    // Left of the direction of increasing mired is "above" (positive Duv).
    let (u, v) = (p[0] - dv / n * duv, p[1] + du / n * duv);
    uv_prime_to_xy([u, v * 1.5])
}

#[test]
fn cct_recovers_planckian_temperatures_and_measures_mccamy() {
    let (mut worst, mut worst_mccamy) = ((0.0f64, 0.0), (0.0f64, 0.0));
    let mut t = 2000.0;
    while t <= 20000.0 {
        let xy = blackbody_xy(t).unwrap();
        let c = cct(xy).unwrap();
        let err = (c.kelvin - t).abs();
        assert!(err < 0.5, "{t} K recovered as {}", c.kelvin);
        assert!(c.duv.abs() < 1e-9);
        if err > worst.0 {
            worst = (err, t);
        }
        let m = (mccamy_cct(xy).unwrap() - t).abs();
        if m > worst_mccamy.0 {
            worst_mccamy = (m, t);
        }
        t += 10.0;
    }
    eprintln!("CCT search: max |error| over 2000–20000 K (10 K steps) = {:.2e} K at {} K", worst.0, worst.1);
    eprintln!("McCamy cubic: max |error| over 2000–20000 K = {:.1} K at {} K", worst_mccamy.0, worst_mccamy.1);
    // McCamy fails badly at high temperature: measured 2883 K at 20000 K (see
    // docs/colour.md). Bound it from both sides so a changed formula shows.
    assert!(worst_mccamy.0 > 2800.0 && worst_mccamy.0 < 3000.0, "{worst_mccamy:?}");
}

#[test]
fn mccamy_is_good_to_about_10_k_between_2856_and_6504() {
    let mut worst = 0.0f64;
    for t in (2856..=6504).step_by(4) {
        let t = t as f64;
        worst = worst.max((mccamy_cct(blackbody_xy(t).unwrap()).unwrap() - t).abs());
    }
    eprintln!("McCamy cubic: max |error| over 2856–6504 K = {worst:.2} K");
    // Measured 10.1 K (near 3600 K) against the integrated locus.
    assert!(worst < 11.0, "{worst}");
}

#[test]
fn cct_finds_temperature_and_duv_off_the_locus() {
    for t in [2000.0, 2700.0, 4000.0, 6500.0, 10000.0, 20000.0] {
        // Far above the locus at low temperature is outside the spectrum locus (x + y > 1).
        let above = if t < 4000.0 { 0.005 } else { 0.02 };
        for duv in [-0.03, -0.01, above] {
            let c = cct(off_locus(t, duv)).unwrap();
            assert!((c.kelvin - t).abs() < 0.5, "{t} {duv}: {}", c.kelvin);
            assert!((c.duv - duv).abs() < 1e-6, "{t} {duv}: duv {}", c.duv);
        }
    }
    // Nothing to find far from the locus's range.
    assert!(cct([0.7, 0.29]).is_err());
    assert!(cct([0.2, 0.0]).is_err());
}

// ---------------------------------------------------------------- RGB space

#[test]
fn derived_srgb_matrix_against_the_notes() {
    // The notes' (and IEC 61966-2-1's) XYZ → sRGB matrix, printed to 4 decimals.
    let notes: Mat3 = [[3.2406, -1.5372, -0.4986], [-0.9689, 1.8758, 0.0415], [0.0557, -0.2040, 1.0570]];
    let round4 = |m: &Mat3| m.map(|r| r.map(|v| (v * 1e4).round() / 1e4));
    // The standard obtained its matrix by inverting the RGB → XYZ matrix rounded to 4
    // digits. Our derived forward matrix rounds to that one exactly ...
    let forward_4: Mat3 = [[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722], [0.0193, 0.1192, 0.9505]];
    assert_eq!(round4(srgb_to_xyz_matrix()), forward_4);
    // ... and inverting that rounded matrix gives the notes' matrix to every printed digit.
    assert_eq!(round4(&inverse(&forward_4).unwrap()), notes);
    // The exact inverse of the derived matrix differs from the notes in the 4th decimal
    // (3.2410 vs 3.2406: the rounding above), so it matches only to that.
    let derived = xyz_to_srgb_matrix();
    let diff = max_abs_diff(derived.as_flattened(), notes.as_flattened());
    eprintln!("derived XYZ→sRGB vs notes: max |difference| = {diff:.2e}");
    assert!(diff < 5e-4, "{derived:?}");
    // White maps to white.
    let w = ashlar::colour::xyz_to_linear_srgb(d65_white_xyz());
    assert!(max_abs_diff(&w, &[1.0; 3]) < 1e-12);
}

#[test]
fn u_prime_v_prime_of_d65() {
    // CIE 015:2004: D65 u' = 0.1978, v' = 0.4683.
    let uv = xy_to_uv_prime(D65_XY_CIE);
    assert!(max_abs_diff(&uv, &[0.1978, 0.4683]) < 5e-5, "{uv:?}");
    assert!(max_abs_diff(&uv_prime_to_xy(uv), &D65_XY_CIE) < 1e-15);
    let from_xyz = xyz_to_uv_prime(white_xyz(D65_XY_CIE).unwrap()).unwrap();
    assert!(max_abs_diff(&from_xyz, &uv) < 1e-15);
    assert_eq!(xyz_to_uv_prime([0.0; 3]), None);
}

// ---------------------------------------------------------------- round trips

const SPACES_BEYOND_GAMUT: [Space; 8] =
    [Space::Srgb, Space::LinearSrgb, Space::Xyz, Space::Xyy, Space::Lab, Space::Luv, Space::LchAb, Space::LchUv];

fn round_trip_error(space: Space, xyz: [f64; 3], white: [f64; 2]) -> f64 {
    let v = space.from_xyz(xyz, white).unwrap();
    let back = space.to_xyz(v, white).unwrap();
    max_abs_diff(&back, &xyz)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Every space to XYZ and back, for linear sRGB colours inside and well outside the
    /// gamut (components −0.3..1.3), under D65 and under A.
    #[test]
    fn every_space_round_trips_through_xyz(
        r in -0.3f64..1.3, g in -0.3f64..1.3, b in -0.3f64..1.3, use_a in any::<bool>()
    ) {
        let xyz = linear_srgb_to_xyz([r, g, b]);
        // CIELUV divides by X + 15Y + 3Z and by L*: keep away from where they vanish,
        // which only happens for non-physical (negative-luminance) colours.
        let d = xyz[0] + 15.0 * xyz[1] + 3.0 * xyz[2];
        prop_assume!(d.abs() > 1e-3 && xyz[1].abs() > 1e-4);
        let white = if use_a { A_XY } else { D65_XY };
        for space in SPACES_BEYOND_GAMUT {
            let e = round_trip_error(space, xyz, white);
            prop_assert!(e < 1e-9, "{:?}: error {e:e} for {xyz:?}", space);
        }
    }

    /// HSV and HLS are defined on display RGB in 0..1: round trips through XYZ there.
    #[test]
    fn hsv_hls_round_trip_through_xyz(r in 0.0f64..=1.0, g in 0.0f64..=1.0, b in 0.0f64..=1.0) {
        let xyz = linear_srgb_to_xyz([r, g, b].map(srgb_decode));
        for space in [Space::Hsv, Space::Hls] {
            let e = round_trip_error(space, xyz, D65_XY);
            prop_assert!(e < 1e-9, "{:?}: error {e:e}", space);
        }
    }

    #[test]
    fn rgb_to_hsv_hls_and_back(r in 0.0f64..=1.0, g in 0.0f64..=1.0, b in 0.0f64..=1.0) {
        let rgb = [r, g, b];
        prop_assert!(max_abs_diff(&hsv_to_rgb(rgb_to_hsv(rgb)), &rgb) < 1e-12);
        prop_assert!(max_abs_diff(&hls_to_rgb(rgb_to_hls(rgb)), &rgb) < 1e-12);
    }

    /// HSV/HLS → RGB → HSV/HLS, where hue and saturation are defined (chroma > 0, and
    /// not black or white); hue is compared on the circle.
    #[test]
    fn hsv_hls_to_rgb_and_back(h in 0.0f64..360.0, s in 0.01f64..=1.0, t in 0.01f64..=0.99) {
        let hsv = [h, s, t];
        let back = rgb_to_hsv(hsv_to_rgb(hsv));
        prop_assert!(hue_diff(back[0], h) < 1e-12 * 360.0 / (s * t), "{back:?} vs {hsv:?}");
        prop_assert!(max_abs_diff(&back[1..], &hsv[1..]) < 1e-12, "{back:?} vs {hsv:?}");
        let hls = [h, t, s];
        let back = rgb_to_hls(hls_to_rgb(hls));
        let chroma = (1.0 - (2.0 * t - 1.0).abs()) * s;
        prop_assert!(hue_diff(back[0], h) < 1e-12 * 360.0 / chroma, "{back:?} vs {hls:?}");
        prop_assert!(max_abs_diff(&back[1..], &hls[1..]) < 1e-12, "{back:?} vs {hls:?}");
    }

    /// Mapped colours are in gamut and keep L* and hue; in-gamut colours are unchanged.
    #[test]
    fn gamut_mapping_keeps_lightness_and_hue(
        r in -0.5f64..1.5, g in -0.5f64..1.5, b in -0.5f64..1.5
    ) {
        let xyz = linear_srgb_to_xyz([r, g, b]);
        let white = d65_white_xyz();
        let lch = to_lch(xyz_to_lab(xyz, white));
        prop_assume!(lch[0] > 0.5 && lch[0] < 99.5);
        let mapped = map_to_srgb_gamut(xyz);
        prop_assert!(linear_rgb_in_gamut(mapped));
        prop_assert!(linear_rgb_in_gamut(clip_to_srgb(xyz)));
        let mlch = to_lch(xyz_to_lab(linear_srgb_to_xyz(mapped), white));
        prop_assert!((mlch[0] - lch[0]).abs() < 1e-6, "L {mlch:?} vs {lch:?}");
        prop_assert!(mlch[1] <= lch[1] + 1e-6);
        if mlch[1] > 1e-3 {
            prop_assert!(hue_diff(mlch[2], lch[2]) < 1e-4, "h {mlch:?} vs {lch:?}");
        }
        if is_in_srgb_gamut(xyz) {
            prop_assert!(max_abs_diff(&mapped, &[r, g, b]) < 1e-9);
        }
    }
}

fn hue_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

#[test]
fn hsv_hls_known_values() {
    assert_eq!(rgb_to_hsv([1.0, 0.0, 0.0]), [0.0, 1.0, 1.0]);
    assert_eq!(rgb_to_hsv([0.0, 1.0, 0.0]), [120.0, 1.0, 1.0]);
    assert_eq!(rgb_to_hsv([0.0, 0.0, 0.5]), [240.0, 1.0, 0.5]);
    assert_eq!(rgb_to_hsv([1.0, 0.0, 1.0]), [300.0, 1.0, 1.0]);
    assert_eq!(rgb_to_hls([1.0, 1.0, 0.0]), [60.0, 0.5, 1.0]);
    assert_eq!(rgb_to_hls([0.5, 0.5, 0.5]), [0.0, 0.5, 0.0]);
    assert_eq!(rgb_to_hls([1.0; 3]), [0.0, 1.0, 0.0]);
    assert_eq!(rgb_to_hsv([0.0; 3]), [0.0, 0.0, 0.0]);
    assert_eq!(hsv_to_rgb([360.0, 1.0, 1.0]), [1.0, 0.0, 0.0]);
}

#[test]
fn lab_and_lch_known_values() {
    let white = d65_white_xyz();
    let lab = xyz_to_lab(white, white);
    assert!(max_abs_diff(&lab, &[100.0, 0.0, 0.0]) < 1e-12);
    // sRGB red in CIELAB (D65 = 0.3127, 0.3290): L* 53.24, a* 80.09, b* 67.20.
    let red = xyz_to_lab(linear_srgb_to_xyz([1.0, 0.0, 0.0]), white);
    assert!(max_abs_diff(&red, &[53.2371, 80.0901, 67.2033]) < 1e-3, "{red:?}");
    // Hue uses atan2, so the quadrant is kept (the notes' arctan(b/a) would not).
    assert!((to_lch([50.0, -10.0, -10.0])[2] - 225.0).abs() < 1e-12);
    assert!((to_lch([50.0, 10.0, -10.0])[2] - 315.0).abs() < 1e-12);
    // Below the cube-root knee the linear segment gives the notes' (29/3)³ Y.
    let dark = xyz_to_lab([0.001 * white[0], 0.001, 0.001 * white[2]], white);
    assert!((dark[0] - (29.0f64 / 3.0).powi(3) * 0.001).abs() < 1e-12);
}

#[test]
fn xyy_of_black_is_the_white() {
    assert_eq!(xyz_to_xyy([0.0; 3], D65_XY), [0.3127, 0.3290, 0.0]);
}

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

// ---------------------------------------------------------------- CLI

#[derive(Parser)]
struct TestCli {
    #[command(flatten)]
    args: ColorArgs,
}

fn cli(argv: &[&str]) -> anyhow::Result<Report> {
    let parsed = TestCli::try_parse_from(std::iter::once("color").chain(argv.iter().copied()))?;
    evaluate(&parsed.args.command)
}

fn one_line_error(argv: &[&str]) -> String {
    let e = format!("{:#}", cli(argv).unwrap_err());
    assert!(!e.contains('\n'), "multi-line error: {e}");
    e
}

#[test]
fn cli_convert() {
    let Report::Convert(r) = cli(&["convert", "--from", "srgb", "--to", "lab", "1", "1", "1"]).unwrap() else {
        panic!("wrong report")
    };
    assert!(max_abs_diff(&r.output, &[100.0, 0.0, 0.0]) < 1e-9);
    // Negative values and the global --json flag after them.
    let parsed =
        TestCli::try_parse_from(["color", "convert", "--from", "lab", "--to", "srgb", "50", "-20", "-30", "--json"])
            .unwrap();
    assert!(parsed.args.json);
    let Report::Convert(r) = evaluate(&parsed.args.command).unwrap() else { panic!("wrong report") };
    assert!(!r.in_srgb_gamut);
    let json = serde_json::to_value(Report::Convert(r)).unwrap();
    assert_eq!(json["to"], "srgb");
    // Every pair of spaces converts a mid colour.
    for (from, _) in Space::ALL {
        let v = to_space(from, [0.4, 0.5, 0.3]);
        for (to, to_name) in Space::ALL {
            let (out, _) = convert(from, to, v, D65_XY).unwrap();
            let expected = to_space(to, [0.4, 0.5, 0.3]);
            let close = if matches!(to, Space::Hsv | Space::Hls | Space::LchAb | Space::LchUv) {
                (out[0] - expected[0]).abs() < 1e-6 || hue_diff(out[0], expected[0]) < 1e-6
            } else {
                true
            };
            assert!(close && max_abs_diff(&out[1..], &expected[1..]) < 1e-6, "{to_name}");
        }
    }
    // The white option.
    assert_eq!(parse_white("a").unwrap(), A_XY);
    assert_eq!(parse_white("0.3457,0.3585").unwrap(), [0.3457, 0.3585]);
}

fn to_space(space: Space, srgb: [f64; 3]) -> [f64; 3] {
    space.from_xyz(Space::Srgb.to_xyz(srgb, D65_XY).unwrap(), D65_XY).unwrap()
}

#[test]
fn cli_other_commands() {
    let Report::Blackbody(r) = cli(&["blackbody", "6500"]).unwrap() else { panic!() };
    assert!(r.in_srgb_gamut && max_abs_diff(&r.xy, &[0.3135, 0.3236]) < 1e-4);
    let Report::Cct(r) = cli(&["cct", "0.31271", "0.32902"]).unwrap() else { panic!() };
    assert!((r.accurate.kelvin - 6504.0).abs() < 1.0 && r.meaningful);
    assert!((r.difference_kelvin - (r.mccamy_kelvin - r.accurate.kelvin)).abs() < 1e-12);
    let Report::DeltaE(r) = cli(&["delta-e", "50", "2.6772", "-79.7751", "50", "0", "-82.7485"]).unwrap() else {
        panic!()
    };
    assert!((r.delta_e - 2.0425).abs() < 1e-4);
    let Report::DeltaE(r) = cli(&["delta-e", "50", "0", "0", "50", "3", "4", "--formula", "76"]).unwrap() else {
        panic!()
    };
    assert_eq!(r.delta_e, 5.0);
    let Report::Cvd(r) = cli(&["cvd", "protanomaly:0.6", "1", "1", "1"]).unwrap() else { panic!() };
    assert!(max_abs_diff(&r.output_srgb, &[1.0; 3]) < 1e-5);
}

#[test]
fn cli_errors_are_one_line() {
    let cases: [(&[&str], &str); 12] = [
        (&["convert", "--from", "rgb", "--to", "lab", "1", "1", "1"], "unknown colour space 'rgb'"),
        (&["convert", "--from", "srgb", "--to", "lab", "1", "1"], "expected 3 values"),
        (&["convert", "--from", "srgb", "--to", "lab", "1", "1", "1.5"], "outside 0..1"),
        (&["convert", "--from", "srgb", "--to", "lab", "1", "x", "1"], "'x' is not a finite number"),
        (&["convert", "--from", "xyz", "--to", "lab", "1", "-1", "1"], "negative"),
        (&["convert", "--from", "xyy", "--to", "lab", "0.8", "0.5", "1"], "x + y <= 1"),
        (&["convert", "--from", "lab", "--to", "srgb", "--white", "0.3,x", "50", "0", "0"], "--white"),
        (&["blackbody", "500"], "outside the supported range"),
        (&["blackbody", "inf"], "not a finite number"),
        (&["cct", "0.9", "0.05"], "chromaticity"),
        (&["delta-e", "50", "0", "0", "50", "0", "0", "--formula", "94"], "expected 76 or 2000"),
        (&["cvd", "redblind", "1", "1", "1"], "unknown colour-vision deficiency"),
    ];
    for (argv, needle) in cases {
        let e = one_line_error(argv);
        assert!(e.contains(needle), "{argv:?}: '{e}' lacks '{needle}'");
    }
    assert!(parse_numbers::<2>(&["1".into(), "nan".into()], "X Y").is_err());
}
