//! Colour science from the course notes' colour chapter, in f64 and without Vulkan:
//! CIE 1931 colour matching, black bodies and colour temperature, chromaticity, RGB
//! spaces derived from primaries, transfer functions, HSV/HLS, CIELAB/CIELUV, colour
//! differences, colour-vision deficiency and gamut handling. `ashlar color` is `app::color`.
//!
//! Conventions: XYZ is relative with the white's Y = 1 (the notes' Yn = 100 scaled by
//! 1/100); "linear" RGB is proportional to light, "encoded" RGB is after the transfer
//! function; hue angles are degrees in [0, 360).

pub mod blackbody;
pub mod cct;
pub mod chromaticity;
pub mod cmf;
pub mod compare;
pub mod cvd;
mod data;
pub mod delta_e;
pub mod error;
pub mod gamut;
pub mod hsv;
pub mod illuminant;
pub mod image;
pub mod lab;
pub mod lch;
pub mod luma;
pub mod luv;
pub mod matrix;
pub(crate) mod names;
pub mod rgb_space;
pub mod space;
pub mod spectrum;
pub mod transfer;

pub use blackbody::{blackbody_xy, light_rgb_from_temperature, planck_radiance};
pub use cct::{cct, mccamy_cct, Cct};
pub use cvd::{Cvd, CvdKind};
pub use error::ColourError;
pub use rgb_space::{linear_srgb_to_xyz, xyz_to_linear_srgb, RgbSpace, SRGB};
pub use transfer::{srgb_decode, srgb_encode};
