//! CIE 1976 L*u*v* (CIELUV, CIE 015:2004 §8.2.2) relative to a white, white Y = 1:
//! u* = 13 L* (u′ − u′n), v* = 13 L* (v′ − v′n).

use super::chromaticity::xyz_to_uv_prime;
use super::lab::{lightness, lightness_inverse};

/// XYZ → [L*, u*, v*] relative to `white` (its XYZ). Black gives [0, 0, 0].
pub fn xyz_to_luv(xyz: [f64; 3], white: [f64; 3]) -> [f64; 3] {
    let l = lightness(xyz[1] / white[1]);
    match (xyz_to_uv_prime(xyz), xyz_to_uv_prime(white)) {
        (Some(uv), Some(uvn)) => [l, 13.0 * l * (uv[0] - uvn[0]), 13.0 * l * (uv[1] - uvn[1])],
        _ => [l, 0.0, 0.0],
    }
}

/// [L*, u*, v*] → XYZ relative to `white`: u′, v′ back from u*, v*, then
/// X = Y·9u′/(4v′), Z = Y·(12 − 3u′ − 20v′)/(4v′). L* = 0 is black.
pub fn luv_to_xyz(luv: [f64; 3], white: [f64; 3]) -> [f64; 3] {
    let [l, u, v] = luv;
    let (Some(uvn), true) = (xyz_to_uv_prime(white), l != 0.0) else {
        return [0.0; 3];
    };
    let up = u / (13.0 * l) + uvn[0];
    let vp = v / (13.0 * l) + uvn[1];
    let y = white[1] * lightness_inverse(l);
    [y * 9.0 * up / (4.0 * vp), y, y * (12.0 - 3.0 * up - 20.0 * vp) / (4.0 * vp)]
}
