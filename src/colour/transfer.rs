//! Transfer functions between linear values and gamma-encoded ("gamma-corrected") values.

/// Encoded values at or below this are on the linear segment of the sRGB curve.
/// IEC 61966-2-1 prints 0.04045; we use 12.92 × 0.0031308 = 0.040449936 (6e-8 lower) so
/// that decoding is the exact inverse of encoding on both sides of the knee.
const SRGB_ENCODED_KNEE: f64 = 12.92 * SRGB_LINEAR_KNEE;
const SRGB_LINEAR_KNEE: f64 = 0.003_130_8;
/// The `a` of the notes' formula (left undefined there): 0.055.
const SRGB_A: f64 = 0.055;

/// Applies `f` to |v| and restores the sign, so the curves extend to negative
/// (out-of-gamut) values as in scRGB/extended sRGB, and round-trip there too.
fn odd(v: f64, f: impl Fn(f64) -> f64) -> f64 {
    f(v.abs()).copysign(v)
}

/// sRGB encoding of one linear component: 12.92 C below 0.0031308, else 1.055 C^(1/2.4) − 0.055.
pub fn srgb_encode(linear: f64) -> f64 {
    odd(linear, |c| if c <= SRGB_LINEAR_KNEE { 12.92 * c } else { (1.0 + SRGB_A) * c.powf(1.0 / 2.4) - SRGB_A })
}

/// sRGB decoding of one encoded component, the inverse of [`srgb_encode`].
pub fn srgb_decode(encoded: f64) -> f64 {
    odd(encoded, |e| if e <= SRGB_ENCODED_KNEE { e / 12.92 } else { ((e + SRGB_A) / (1.0 + SRGB_A)).powf(2.4) })
}

/// [`srgb_encode`] on each component.
pub fn srgb_encode_rgb(linear: [f64; 3]) -> [f64; 3] {
    linear.map(srgb_encode)
}

/// [`srgb_decode`] on each component.
pub fn srgb_decode_rgb(encoded: [f64; 3]) -> [f64; 3] {
    encoded.map(srgb_decode)
}

/// A pure power law, the notes' R = a·(R′)^γ with a = 1: linear = encoded^γ.
pub fn gamma_decode(encoded: f64, gamma: f64) -> f64 {
    odd(encoded, |e| e.powf(gamma))
}

/// The inverse of [`gamma_decode`]: encoded = linear^(1/γ).
pub fn gamma_encode(linear: f64, gamma: f64) -> f64 {
    odd(linear, |c| c.powf(1.0 / gamma))
}
