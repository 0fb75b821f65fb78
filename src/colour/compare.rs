//! Image error metrics for the studies: NVIDIA FLIP's mean (Andersson et al., "FLIP: A Difference
//! Evaluator for Alternating Images", HPG 2020; perceptual, in [0, 1]) and the RMSE of linear light.

use crate::colour::srgb_decode;

fn rgb8(img: &image::RgbaImage) -> nv_flip::FlipImageRgb8 {
    let rgb: Vec<u8> = img.pixels().flat_map(|p| [p[0], p[1], p[2]]).collect();
    nv_flip::FlipImageRgb8::with_data(img.width(), img.height(), &rgb)
}

/// Mean FLIP of `test` against `reference` (both 8-bit sRGB, the same size), at FLIP's default
/// viewing conditions (67 pixels per degree).
pub fn mean_flip(reference: &image::RgbaImage, test: &image::RgbaImage) -> f64 {
    assert_eq!(reference.dimensions(), test.dimensions(), "FLIP compares images of one size");
    let error = nv_flip::flip(rgb8(reference), rgb8(test), nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    nv_flip::FlipPool::from_image(&error).mean() as f64
}

/// Root-mean-square difference of the decoded (linear) RGB values, over every channel and pixel:
/// √(Σ (a − b)² / 3N).
pub fn rmse_linear(reference: &image::RgbaImage, test: &image::RgbaImage) -> f64 {
    assert_eq!(reference.dimensions(), test.dimensions(), "RMSE compares images of one size");
    let decode: Vec<f64> = (0..=255u8).map(|v| srgb_decode(v as f64 / 255.0)).collect();
    let sum: f64 = reference
        .pixels()
        .zip(test.pixels())
        .flat_map(|(a, b)| (0..3).map(move |c| (a[c], b[c])))
        .map(|(a, b)| (decode[a as usize] - decode[b as usize]).powi(2))
        .sum();
    (sum / (3.0 * reference.width() as f64 * reference.height() as f64).max(1.0)).sqrt()
}
