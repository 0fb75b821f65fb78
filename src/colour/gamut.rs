//! The sRGB gamut: whether a colour is inside it, and two ways of bringing one inside.

use super::illuminant::d65_white_xyz;
use super::lab::{lab_to_xyz, xyz_to_lab};
use super::lch::{from_lch, to_lch};
use super::rgb_space::xyz_to_linear_srgb;

/// Slack allowed on each linear component when testing gamut membership, so colours that
/// are on the boundary up to rounding (e.g. after a round trip) count as inside.
pub const GAMUT_TOLERANCE: f64 = 1e-9;

/// Whether linear sRGB components all lie in 0..=1 (within [`GAMUT_TOLERANCE`]).
pub fn linear_rgb_in_gamut(rgb: [f64; 3]) -> bool {
    rgb.iter().all(|c| (-GAMUT_TOLERANCE..=1.0 + GAMUT_TOLERANCE).contains(c))
}

/// Whether an XYZ colour (white Y = 1) can be shown on an sRGB display.
pub fn is_in_srgb_gamut(xyz: [f64; 3]) -> bool {
    linear_rgb_in_gamut(xyz_to_linear_srgb(xyz))
}

/// Plain clipping: linear sRGB with each component clamped to 0..=1. Cheap, but shifts
/// hue and lightness of saturated colours.
pub fn clip_to_srgb(xyz: [f64; 3]) -> [f64; 3] {
    xyz_to_linear_srgb(xyz).map(|c| c.clamp(0.0, 1.0))
}

/// Gamut mapping that keeps CIELAB lightness L* and hue h_ab and reduces chroma C*ab
/// (D65 white) until the colour fits, by bisection; returns linear sRGB in 0..=1.
/// L* above 100 or below 0 cannot be kept and is clamped first (to white or black).
/// CIELAB hue lines are not perfectly constant-perceived-hue (blues drift purple), the
/// usual caveat of this simple method.
pub fn map_to_srgb_gamut(xyz: [f64; 3]) -> [f64; 3] {
    if is_in_srgb_gamut(xyz) {
        return xyz_to_linear_srgb(xyz).map(|c| c.clamp(0.0, 1.0));
    }
    let white = d65_white_xyz();
    let [l, c, h] = to_lch(xyz_to_lab(xyz, white));
    let l = l.clamp(0.0, 100.0);
    let rgb_at = |chroma: f64| xyz_to_linear_srgb(lab_to_xyz(from_lch([l, chroma, h]), white));
    // At chroma 0 the colour is the grey of lightness L*, always inside; find the largest
    // chroma still inside (for sRGB the boundary is crossed once along such a line).
    let (mut lo, mut hi) = (0.0, c);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if linear_rgb_in_gamut(rgb_at(mid)) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    rgb_at(lo).map(|v| v.clamp(0.0, 1.0))
}
