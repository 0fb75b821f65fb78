//! RGB colour spaces defined by primaries and a white point, and their XYZ matrices.

use std::sync::OnceLock;

use super::chromaticity::white_xyz;
use super::matrix::{inverse, mul_vec, Mat3};
use super::ColourError;

/// An additive RGB space: the xy chromaticities of its three primaries and of its white
/// (the colour of R = G = B = 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RgbSpace {
    pub red: [f64; 2],
    pub green: [f64; 2],
    pub blue: [f64; 2],
    pub white: [f64; 2],
}

/// sRGB (IEC 61966-2-1): Rec. 709 primaries and D65, as in the notes' table.
pub const SRGB: RgbSpace =
    RgbSpace { red: [0.6400, 0.3300], green: [0.3000, 0.6000], blue: [0.1500, 0.0600], white: [0.3127, 0.3290] };

impl RgbSpace {
    /// The linear RGB → XYZ matrix, derived (SMPTE RP 177): the columns are the primaries'
    /// XYZ (x/y, 1, z/y), each scaled by S so that R = G = B = 1 gives the white with Y = 1,
    /// where S solves [columns] · S = white XYZ.
    pub fn rgb_to_xyz_matrix(&self) -> Result<Mat3, ColourError> {
        let cols = [self.red, self.green, self.blue].map(white_xyz);
        let mut p = [[0.0; 3]; 3];
        for (c, col) in cols.into_iter().enumerate() {
            let col = col?;
            (0..3).for_each(|r| p[r][c] = col[r]);
        }
        let s = mul_vec(&inverse(&p)?, white_xyz(self.white)?);
        Ok([0, 1, 2].map(|r| [0, 1, 2].map(|c| p[r][c] * s[c])))
    }

    /// The XYZ → linear RGB matrix, the inverse of [`RgbSpace::rgb_to_xyz_matrix`].
    pub fn xyz_to_rgb_matrix(&self) -> Result<Mat3, ColourError> {
        inverse(&self.rgb_to_xyz_matrix()?)
    }
}

/// sRGB's (linear RGB → XYZ, XYZ → linear RGB) matrices, derived once.
fn srgb_matrices() -> &'static (Mat3, Mat3) {
    static M: OnceLock<(Mat3, Mat3)> = OnceLock::new();
    M.get_or_init(|| {
        let to_xyz = SRGB.rgb_to_xyz_matrix().expect("sRGB primaries are not collinear");
        let to_rgb = inverse(&to_xyz).expect("sRGB matrix is invertible");
        (to_xyz, to_rgb)
    })
}

/// The derived linear sRGB → XYZ matrix.
pub fn srgb_to_xyz_matrix() -> &'static Mat3 {
    &srgb_matrices().0
}

/// The derived XYZ → linear sRGB matrix.
pub fn xyz_to_srgb_matrix() -> &'static Mat3 {
    &srgb_matrices().1
}

/// Linear sRGB → XYZ (white Y = 1).
pub fn linear_srgb_to_xyz(rgb: [f64; 3]) -> [f64; 3] {
    mul_vec(srgb_to_xyz_matrix(), rgb)
}

/// XYZ → linear sRGB; outside the gamut some components leave 0..1.
pub fn xyz_to_linear_srgb(xyz: [f64; 3]) -> [f64; 3] {
    mul_vec(xyz_to_srgb_matrix(), xyz)
}
