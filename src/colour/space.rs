//! The colour spaces `ashlar color convert` knows, each with its way to and from XYZ.
//!
//! The RGB-based spaces (srgb, linear-srgb, hsv, hls) are sRGB with its own D65 white;
//! the `white` argument is the reference white of CIELAB/CIELUV/LCh (and the chromaticity
//! reported for black in xyY). No chromatic adaptation is done between the two.

use std::str::FromStr;

use super::chromaticity::{check_xy, white_xyz, xyy_to_xyz, xyz_to_xyy};
use super::hsv::{hls_to_rgb, hsv_to_rgb, rgb_to_hls, rgb_to_hsv};
use super::lab::{lab_to_xyz, xyz_to_lab};
use super::lch::{from_lch, to_lch};
use super::luv::{luv_to_xyz, xyz_to_luv};
use super::names::{find_by_name, name_of};
use super::rgb_space::{linear_srgb_to_xyz, xyz_to_linear_srgb};
use super::transfer::{srgb_decode_rgb, srgb_encode_rgb};
use super::ColourError;

/// A three-component colour space.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Space {
    /// sRGB after the transfer function, 0..1.
    Srgb,
    /// Linear sRGB (proportional to light).
    LinearSrgb,
    /// CIE XYZ, white Y = 1.
    Xyz,
    /// CIE xyY.
    Xyy,
    /// CIELAB [L*, a*, b*].
    Lab,
    /// CIELUV [L*, u*, v*].
    Luv,
    /// CIELAB in cylindrical form [L*, C*ab, h°ab].
    LchAb,
    /// CIELUV in cylindrical form [L*, C*uv, h°uv].
    LchUv,
    /// HSV of encoded sRGB [h°, s, v].
    Hsv,
    /// HLS of encoded sRGB [h°, l, s].
    Hls,
}

impl Space {
    /// Every space with its command-line name.
    pub const ALL: [(Space, &'static str); 10] = [
        (Space::Srgb, "srgb"),
        (Space::LinearSrgb, "linear-srgb"),
        (Space::Xyz, "xyz"),
        (Space::Xyy, "xyy"),
        (Space::Lab, "lab"),
        (Space::Luv, "luv"),
        (Space::LchAb, "lch-ab"),
        (Space::LchUv, "lch-uv"),
        (Space::Hsv, "hsv"),
        (Space::Hls, "hls"),
    ];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        name_of(&Self::ALL, &self)
    }

    /// Checks that `v` is a colour of this space as an input: finite; 0..1 where the space
    /// is bounded (srgb, and the s/v/l of hsv and hls); non-negative XYZ, Y, L* and C*;
    /// a valid chromaticity for xyY. Hue may be any finite angle.
    pub fn check(self, v: [f64; 3]) -> Result<[f64; 3], ColourError> {
        let fail = |reason: String| ColourError::OutOfRange { space: self.name(), reason };
        if let Some(bad) = v.iter().find(|c| !c.is_finite()) {
            return Err(fail(format!("{bad} is not a finite number")));
        }
        let unit = |i: usize, what: &str| {
            if (0.0..=1.0).contains(&v[i]) {
                Ok(())
            } else {
                Err(fail(format!("{what} = {} is outside 0..1", v[i])))
            }
        };
        let non_negative = |i: usize, what: &str| {
            if v[i] >= 0.0 {
                Ok(())
            } else {
                Err(fail(format!("{what} = {} is negative", v[i])))
            }
        };
        match self {
            Space::Srgb => (0..3).try_for_each(|i| unit(i, ["R", "G", "B"][i]))?,
            Space::LinearSrgb => {}
            Space::Xyz => (0..3).try_for_each(|i| non_negative(i, ["X", "Y", "Z"][i]))?,
            Space::Xyy => {
                non_negative(2, "Y")?;
                if v[2] > 0.0 {
                    check_xy([v[0], v[1]]).map_err(|e| fail(e.to_string()))?;
                }
            }
            Space::Lab | Space::Luv => non_negative(0, "L*")?,
            Space::LchAb | Space::LchUv => {
                non_negative(0, "L*")?;
                non_negative(1, "C*")?;
            }
            Space::Hsv => {
                unit(1, "S")?;
                unit(2, "V")?;
            }
            Space::Hls => {
                unit(1, "L")?;
                unit(2, "S")?;
            }
        }
        Ok(v)
    }

    /// This space's `v` in XYZ (white Y = 1); `white_xy` is the reference white.
    pub fn to_xyz(self, v: [f64; 3], white_xy: [f64; 2]) -> Result<[f64; 3], ColourError> {
        let white = white_xyz(white_xy)?;
        Ok(match self {
            Space::Srgb => linear_srgb_to_xyz(srgb_decode_rgb(v)),
            Space::LinearSrgb => linear_srgb_to_xyz(v),
            Space::Xyz => v,
            Space::Xyy => xyy_to_xyz(v)?,
            Space::Lab => lab_to_xyz(v, white),
            Space::Luv => luv_to_xyz(v, white),
            Space::LchAb => lab_to_xyz(from_lch(v), white),
            Space::LchUv => luv_to_xyz(from_lch(v), white),
            Space::Hsv => return Space::Srgb.to_xyz(hsv_to_rgb(v), white_xy),
            Space::Hls => return Space::Srgb.to_xyz(hls_to_rgb(v), white_xy),
        })
    }

    /// XYZ (white Y = 1) in this space; `white_xy` is the reference white.
    pub fn from_xyz(self, xyz: [f64; 3], white_xy: [f64; 2]) -> Result<[f64; 3], ColourError> {
        let white = white_xyz(white_xy)?;
        Ok(match self {
            Space::Srgb => srgb_encode_rgb(xyz_to_linear_srgb(xyz)),
            Space::LinearSrgb => xyz_to_linear_srgb(xyz),
            Space::Xyz => xyz,
            Space::Xyy => xyz_to_xyy(xyz, white_xy),
            Space::Lab => xyz_to_lab(xyz, white),
            Space::Luv => xyz_to_luv(xyz, white),
            Space::LchAb => to_lch(xyz_to_lab(xyz, white)),
            Space::LchUv => to_lch(xyz_to_luv(xyz, white)),
            Space::Hsv => rgb_to_hsv(Space::Srgb.from_xyz(xyz, white_xy)?),
            Space::Hls => rgb_to_hls(Space::Srgb.from_xyz(xyz, white_xy)?),
        })
    }
}

impl FromStr for Space {
    type Err = ColourError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        find_by_name(&Self::ALL, s).ok_or_else(|| ColourError::UnknownSpace(s.to_string()))
    }
}

/// Checks `v` as an input of `from` and converts it to `to` through XYZ. Returns
/// (result, XYZ). A result that is not finite is an error rather than a NaN.
pub fn convert(from: Space, to: Space, v: [f64; 3], white_xy: [f64; 2]) -> Result<([f64; 3], [f64; 3]), ColourError> {
    let xyz = from.to_xyz(from.check(v)?, white_xy)?;
    let out = to.from_xyz(xyz, white_xy)?;
    if out.iter().chain(&xyz).all(|c| c.is_finite()) {
        Ok((out, xyz))
    } else {
        Err(ColourError::Undefined { from: from.name(), to: to.name() })
    }
}
