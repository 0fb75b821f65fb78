//! 3×3 matrix helpers (row-major `[[f64; 3]; 3]`), enough for RGB ↔ XYZ and CVD.

use super::ColourError;

/// A row-major 3×3 matrix.
pub type Mat3 = [[f64; 3]; 3];

/// `m · v`.
pub fn mul_vec(m: &Mat3, v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|r| m[r][0] * v[0] + m[r][1] * v[1] + m[r][2] * v[2])
}

/// `a · b`.
pub fn mul(a: &Mat3, b: &Mat3) -> Mat3 {
    [0, 1, 2].map(|r| [0, 1, 2].map(|c| (0..3).map(|k| a[r][k] * b[k][c]).sum()))
}

/// Determinant by cofactor expansion along the first row.
pub fn det(m: &Mat3) -> f64 {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

/// Inverse by the adjugate; singular (or nearly so, relative to the entries' size) is an error.
pub fn inverse(m: &Mat3) -> Result<Mat3, ColourError> {
    let d = det(m);
    let scale = m.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
    if !d.is_finite() || d.abs() <= 1e-12 * scale.powi(3) {
        return Err(ColourError::SingularMatrix);
    }
    // Cofactor C[i][j] from the cyclic minors; the inverse is C transposed over det.
    let c = |i: usize, j: usize| {
        let (i1, i2, j1, j2) = ((i + 1) % 3, (i + 2) % 3, (j + 1) % 3, (j + 2) % 3);
        m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1]
    };
    Ok([0, 1, 2].map(|r| [0, 1, 2].map(|col| c(col, r) / d)))
}

/// Linear interpolation `a + t (b − a)` of two matrices, element by element.
pub fn lerp(a: &Mat3, b: &Mat3, t: f64) -> Mat3 {
    [0, 1, 2].map(|r| [0, 1, 2].map(|c| a[r][c] + t * (b[r][c] - a[r][c])))
}
