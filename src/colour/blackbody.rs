//! Black-body (Planckian) radiation: Planck's law, Wien's law, the Planckian locus, and
//! the light colour the renderer uses for `temperature = K`.

use super::luma::relative_luminance;
use super::rgb_space::xyz_to_linear_srgb;
use super::spectrum::{normalise_to_unit_y, Spectrum};
use super::ColourError;

/// Planck constant h, J·s (exact in the 2019 SI; CODATA 2018).
pub const PLANCK_H: f64 = 6.626_070_15e-34;
/// Speed of light in vacuum c, m/s (exact).
pub const SPEED_OF_LIGHT_C: f64 = 299_792_458.0;
/// Boltzmann constant k, J/K (exact in the 2019 SI; CODATA 2018).
pub const BOLTZMANN_K: f64 = 1.380_649e-23;
/// First radiation constant for spectral radiance, c₁L = 2hc², W·m²·sr⁻¹.
pub const C1L: f64 = 2.0 * PLANCK_H * SPEED_OF_LIGHT_C * SPEED_OF_LIGHT_C;
/// Second radiation constant c₂ = hc/k ≈ 1.438777e-2 m·K (CODATA 2018). Used throughout.
pub const C2: f64 = PLANCK_H * SPEED_OF_LIGHT_C / BOLTZMANN_K;
/// c₂ as fixed by ITS-90 (1.4388e-2 m·K), which CIE 015 uses for nominal temperatures.
/// It differs from [`C2`] by 1.6 ppm, i.e. about 0.01 K at 6500 K, so it is only named.
pub const C2_ITS90: f64 = 1.4388e-2;
/// Wien's displacement constant b, m·K (CODATA 2018). The notes write Wien's law as
/// "W = λ_max T": W is this constant, λ_max = b/T.
pub const WIEN_B: f64 = 2.897_771_955e-3;

/// Lowest temperature the locus functions accept, K.
pub const MIN_KELVIN: f64 = 1000.0;
/// Highest temperature the locus functions accept, K.
pub const MAX_KELVIN: f64 = 100_000.0;

/// Planck's law: spectral radiance of a black body, W·sr⁻¹·m⁻³ (per metre of wavelength),
/// L(λ, T) = c₁L / λ⁵ / (e^{c₂/(λT)} − 1). `exp_m1` keeps precision where c₂/(λT) is small.
pub fn planck_radiance(wavelength_m: f64, kelvin: f64) -> f64 {
    C1L / wavelength_m.powi(5) / (C2 / (wavelength_m * kelvin)).exp_m1()
}

/// Wavelength of peak spectral radiance per unit wavelength, m (Wien: λ_max = b/T).
pub fn wien_peak_wavelength_m(kelvin: f64) -> f64 {
    WIEN_B / kelvin
}

fn check_kelvin(kelvin: f64) -> Result<f64, ColourError> {
    if (MIN_KELVIN..=MAX_KELVIN).contains(&kelvin) {
        Ok(kelvin)
    } else {
        Err(ColourError::TemperatureOutOfRange(kelvin))
    }
}

/// The black body's spectral radiance over the CMF range, 1 nm steps, in W·sr⁻¹·m⁻²·nm⁻¹.
pub fn blackbody_spectrum(kelvin: f64) -> Result<Spectrum, ColourError> {
    check_kelvin(kelvin)?;
    Spectrum::from_fn(360.0, 830.0, 1.0, |nm| planck_radiance(nm * 1e-9, kelvin) * 1e-9)
}

/// XYZ of a black body normalised to Y = 1.
pub fn blackbody_xyz(kelvin: f64) -> Result<[f64; 3], ColourError> {
    Ok(normalise_to_unit_y(blackbody_spectrum(kelvin)?.to_xyz()))
}

/// Chromaticity xy of a black body at `kelvin` (1000–100000 K): the Planckian locus,
/// integrated from Planck's law and the CIE 1931 2° functions at 1 nm.
pub fn blackbody_xy(kelvin: f64) -> Result<[f64; 2], ColourError> {
    let [x, y, z] = blackbody_xyz(kelvin)?;
    let sum = x + y + z;
    Ok([x / sum, y / sum])
}

/// The colour of a light at `kelvin`: the black body's chromaticity in linear sRGB,
/// normalised to unit luminance (Y = 1).
///
/// Below about 1900 K the locus leaves the sRGB triangle (blue goes negative; it stays
/// inside up to 100000 K): such a negative component is clipped to 0 and the colour
/// renormalised to Y = 1 again, which keeps the hue roughly and the luminance exactly.
/// Components above 1 are kept: a light's colour is a scene-linear radiance, not a
/// display value.
pub fn light_rgb_from_temperature(kelvin: f64) -> Result<[f64; 3], ColourError> {
    let rgb = xyz_to_linear_srgb(blackbody_xyz(kelvin)?).map(|c| c.max(0.0));
    let y = relative_luminance(rgb);
    Ok(rgb.map(|c| c / y))
}
