//! CIE standard illuminants D65 and A: white points and relative spectral power.

use std::sync::OnceLock;

use super::chromaticity::xy_to_unit_xyz;
use super::data::parse_uniform_table;
use super::spectrum::Spectrum;

/// D65 white point as the sRGB standard (IEC 61966-2-1) and the notes' table give it.
/// The library uses this one wherever "D65" is asked for, so that sRGB white is exactly
/// L* = 100, a* = b* = 0.
pub const D65_XY: [f64; 2] = [0.3127, 0.3290];
/// The XYZ (Y = 1) of [`D65_XY`], the default white of CIELAB and CIELUV here.
pub fn d65_white_xyz() -> [f64; 3] {
    xy_to_unit_xyz(D65_XY)
}

/// D65 white point to 5 digits as CIE 015:2004 Table T.3 gives it (2° observer).
pub const D65_XY_CIE: [f64; 2] = [0.31271, 0.32902];
/// Illuminant A white point, CIE 015:2004 Table T.3 (2° observer).
pub const A_XY: [f64; 2] = [0.44757, 0.40745];

const D65_CSV: &str = include_str!("../../assets/data/cie_d65_5nm.csv");

/// The CIE D65 relative spectral power distribution, 300–780 nm at 5 nm (S(560) = 100),
/// dumped from colour-science 0.4.7 (BSD-3-Clause), `SDS_ILLUMINANTS['D65']`.
pub fn d65_spectrum() -> &'static Spectrum {
    static SPD: OnceLock<Spectrum> = OnceLock::new();
    SPD.get_or_init(|| {
        let (_, _, rows) = parse_uniform_table::<2>("cie_d65_5nm.csv", D65_CSV);
        Spectrum::from_samples(rows.iter().map(|r| (r[0], r[1])).collect())
            .expect("shipped D65 table is a valid spectrum")
    })
}

/// CIE illuminant A, CIE 015:2004 eq. (2.1):
/// S_A(λ) = 100 (560/λ)⁵ (e^{1.435e7/(2848·560)} − 1) / (e^{1.435e7/(2848 λ)} − 1), λ in nm.
/// The standard fixes c₂ = 1.435e-2 m·K and T = 2848 K in this formula; with today's
/// c₂ = 1.4388e-2 m·K it is a Planckian radiator at 2848 × 1.4388/1.435 ≈ 2856 K.
pub fn illuminant_a_power(wavelength_nm: f64) -> f64 {
    const C2_NM_K: f64 = 1.435e7;
    const T: f64 = 2848.0;
    100.0 * (560.0 / wavelength_nm).powi(5) * (C2_NM_K / (T * 560.0)).exp_m1()
        / (C2_NM_K / (T * wavelength_nm)).exp_m1()
}

/// Illuminant A sampled at 1 nm over the colour-matching functions' range.
pub fn illuminant_a_spectrum() -> Spectrum {
    Spectrum::from_fn(360.0, 830.0, 1.0, illuminant_a_power).expect("a fixed 1 nm grid is a valid spectrum")
}
