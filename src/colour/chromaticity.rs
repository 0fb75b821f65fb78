//! Chromaticity coordinates: CIE xyY (1931), u′v′ (CIE 1976 UCS) and uv (CIE 1960 UCS).

use super::ColourError;

/// Checks that `xy` can be the chromaticity of a colour: finite, x ≥ 0, y > 0, x + y ≤ 1.
pub fn check_xy(xy: [f64; 2]) -> Result<[f64; 2], ColourError> {
    let [x, y] = xy;
    let reason = if !x.is_finite() || !y.is_finite() {
        "not finite"
    } else if x < 0.0 || y <= 0.0 {
        "needs x >= 0 and y > 0"
    } else if x + y > 1.0 {
        "needs x + y <= 1"
    } else {
        return Ok(xy);
    };
    Err(ColourError::InvalidChromaticity { x, y, reason })
}

/// XYZ → xyY with x = X/(X+Y+Z), y = Y/(X+Y+Z). Black (X+Y+Z = 0) has no chromaticity;
/// it is given `black_xy` (usually the white point) so that it round-trips.
pub fn xyz_to_xyy(xyz: [f64; 3], black_xy: [f64; 2]) -> [f64; 3] {
    let sum = xyz[0] + xyz[1] + xyz[2];
    if sum == 0.0 {
        return [black_xy[0], black_xy[1], xyz[1]];
    }
    [xyz[0] / sum, xyz[1] / sum, xyz[1]]
}

/// xyY → XYZ: X = xY/y, Z = (1 − x − y)Y/y. y = 0 is only allowed for black.
pub fn xyy_to_xyz(xyy: [f64; 3]) -> Result<[f64; 3], ColourError> {
    let [x, y, big_y] = xyy;
    if y == 0.0 {
        if big_y == 0.0 {
            return Ok([0.0; 3]);
        }
        return Err(ColourError::InvalidChromaticity { x, y, reason: "y = 0 with non-zero luminance" });
    }
    Ok([x * big_y / y, big_y, (1.0 - x - y) * big_y / y])
}

/// The XYZ of a white of chromaticity `xy`, scaled to Y = 1 (the library's convention;
/// the notes' Xn = 95.047, Yn = 100 is the same white scaled by 100).
pub fn white_xyz(xy: [f64; 2]) -> Result<[f64; 3], ColourError> {
    Ok(xy_to_unit_xyz(check_xy(xy)?))
}

/// XYZ with Y = 1 of a chromaticity already known to have y > 0 (a constant, a checked
/// value): [x/y, 1, (1 − x − y)/y].
pub fn xy_to_unit_xyz(xy: [f64; 2]) -> [f64; 3] {
    let [x, y] = xy;
    [x / y, 1.0, (1.0 - x - y) / y]
}

/// XYZ → u′v′: u′ = 4X/(X+15Y+3Z), v′ = 9Y/(X+15Y+3Z). `None` where the denominator is 0
/// (black).
pub fn xyz_to_uv_prime(xyz: [f64; 3]) -> Option<[f64; 2]> {
    let d = xyz[0] + 15.0 * xyz[1] + 3.0 * xyz[2];
    (d != 0.0).then(|| [4.0 * xyz[0] / d, 9.0 * xyz[1] / d])
}

/// xy → u′v′: u′ = 4x/(−2x+12y+3), v′ = 9y/(−2x+12y+3) (the notes' second form).
pub fn xy_to_uv_prime(xy: [f64; 2]) -> [f64; 2] {
    let d = -2.0 * xy[0] + 12.0 * xy[1] + 3.0;
    [4.0 * xy[0] / d, 9.0 * xy[1] / d]
}

/// u′v′ → xy: x = 9u′/(6u′−16v′+12), y = 4v′/(6u′−16v′+12).
pub fn uv_prime_to_xy(uv: [f64; 2]) -> [f64; 2] {
    let d = 6.0 * uv[0] - 16.0 * uv[1] + 12.0;
    [9.0 * uv[0] / d, 4.0 * uv[1] / d]
}

/// xy → CIE 1960 uv (u = u′, v = 2v′/3), the space in which CIE 015 measures the distance
/// to the Planckian locus for the correlated colour temperature.
pub fn xy_to_uv1960(xy: [f64; 2]) -> [f64; 2] {
    let [u, v] = xy_to_uv_prime(xy);
    [u, v * 2.0 / 3.0]
}
