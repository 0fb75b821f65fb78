//! Sampled spectra and their tristimulus values, X = ∫ S(λ) x̄(λ) dλ (and Y, Z alike).

use super::cmf::{cie1931_2deg, CMF_STEP_NM};
use super::ColourError;

/// A spectral quantity (power, radiance, reflectance...) sampled at increasing wavelengths,
/// read between samples by linear interpolation and taken as zero outside them.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    samples: Vec<(f64, f64)>,
}

impl Spectrum {
    /// From `(wavelength_nm, value)` pairs with strictly increasing, finite wavelengths.
    pub fn from_samples(samples: Vec<(f64, f64)>) -> Result<Self, ColourError> {
        if samples.len() < 2 {
            return Err(ColourError::InvalidSpectrum("needs at least two samples"));
        }
        if samples.iter().any(|(l, v)| !l.is_finite() || !v.is_finite()) {
            return Err(ColourError::InvalidSpectrum("samples must be finite"));
        }
        if samples.windows(2).any(|w| w[1].0 <= w[0].0) {
            return Err(ColourError::InvalidSpectrum("wavelengths must strictly increase"));
        }
        Ok(Self { samples })
    }

    /// Samples `f(λ)` from `first_nm` to `last_nm` (inclusive) every `step_nm`.
    pub fn from_fn(first_nm: f64, last_nm: f64, step_nm: f64, f: impl Fn(f64) -> f64) -> Result<Self, ColourError> {
        let grid_ok = step_nm > 0.0 && last_nm > first_nm; // false for NaN too
        if !grid_ok {
            return Err(ColourError::InvalidSpectrum("needs first < last and a positive step"));
        }
        let n = ((last_nm - first_nm) / step_nm + 1e-9).floor() as usize;
        Self::from_samples(
            (0..=n)
                .map(|i| {
                    let l = first_nm + step_nm * i as f64;
                    (l, f(l))
                })
                .collect(),
        )
    }

    /// The samples as given.
    pub fn samples(&self) -> &[(f64, f64)] {
        &self.samples
    }

    /// The value at `wavelength_nm`, linearly interpolated; zero outside the sampled range.
    pub fn value_at(&self, wavelength_nm: f64) -> f64 {
        let s = &self.samples;
        if wavelength_nm < s[0].0 || wavelength_nm > s[s.len() - 1].0 {
            return 0.0;
        }
        let i = s.partition_point(|(l, _)| *l <= wavelength_nm).clamp(1, s.len() - 1);
        let ((l0, v0), (l1, v1)) = (s[i - 1], s[i]);
        v0 + (v1 - v0) * (wavelength_nm - l0) / (l1 - l0)
    }

    /// Tristimulus values by the CIE sum X = Σ S(λ) x̄(λ) Δλ on the 1 nm grid of the
    /// colour-matching functions (CIE 015:2004 §7.1), with the spectrum interpolated onto
    /// that grid. Unnormalised: the units are those of S times nm.
    pub fn to_xyz(&self) -> [f64; 3] {
        self.weighted_xyz(|_| 1.0)
    }

    /// `Σ S(λ) w(λ) cmf(λ) Δλ`: the one integration loop every tristimulus value goes through.
    fn weighted_xyz(&self, weight: impl Fn(f64) -> f64) -> [f64; 3] {
        cie1931_2deg().iter().fold([0.0; 3], |acc, c| {
            let s = self.value_at(c.wavelength_nm) * weight(c.wavelength_nm) * CMF_STEP_NM;
            [0, 1, 2].map(|k| acc[k] + s * c.xyz[k])
        })
    }
}

/// Scales XYZ so that Y = 1 (a light's colour without its brightness). Y = 0 stays as is.
pub fn normalise_to_unit_y(xyz: [f64; 3]) -> [f64; 3] {
    if xyz[1] == 0.0 {
        xyz
    } else {
        xyz.map(|v| v / xyz[1])
    }
}

/// Relative XYZ of a surface of spectral `reflectance` (0..1) lit by `illuminant`:
/// L(λ) = I(λ)·R(λ) as in the notes, normalised so the perfect white (R = 1) has Y = 1.
pub fn reflectance_to_xyz(reflectance: &Spectrum, illuminant: &Spectrum) -> Result<[f64; 3], ColourError> {
    let white_y = illuminant.to_xyz()[1];
    if white_y.is_nan() || white_y <= 0.0 {
        return Err(ColourError::InvalidSpectrum("the illuminant has no luminance"));
    }
    let xyz = illuminant.weighted_xyz(|l| reflectance.value_at(l));
    Ok(xyz.map(|v| v / white_y))
}
