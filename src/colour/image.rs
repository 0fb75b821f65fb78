//! Post-processing of rendered 8-bit sRGB images on the CPU.

use crate::colour::{srgb_decode, Cvd};

/// Replaces every pixel by what an observer with `cvd` sees: decode to linear sRGB, apply the
/// deficiency model (which is defined on linear RGB), clip to the gamut, encode again.
pub fn apply_cvd(image: &mut image::RgbaImage, cvd: &Cvd) {
    // 256 decoded values cover every 8-bit input; the model itself runs per pixel.
    let decode: Vec<f64> = (0..=255u8).map(|v| srgb_decode(v as f64 / 255.0)).collect();
    for p in image.pixels_mut() {
        let linear = [decode[p[0] as usize], decode[p[1] as usize], decode[p[2] as usize]];
        let seen = cvd.simulate_linear(linear);
        for c in 0..3 {
            let encoded = crate::colour::srgb_encode(seen[c].clamp(0.0, 1.0));
            p[c] = (encoded * 255.0).round() as u8;
        }
    }
}

/// The notes' regular-grid supersampling, second half: each `k`×`k` block of a picture rendered
/// at k times the size becomes one pixel, the mean of its samples in linear light (averaging the
/// sRGB codes would darken edges).
pub fn box_downsample(image: &image::RgbaImage, k: u32) -> image::RgbaImage {
    let decode: Vec<f64> = (0..=255u8).map(|v| srgb_decode(v as f64 / 255.0)).collect();
    let n = (k * k) as f64;
    image::RgbaImage::from_fn(image.width() / k, image.height() / k, |x, y| {
        let mut sum = [0.0f64; 4];
        for j in 0..k {
            for i in 0..k {
                let p = image.get_pixel(x * k + i, y * k + j);
                for c in 0..3 {
                    sum[c] += decode[p[c] as usize];
                }
                sum[3] += p[3] as f64;
            }
        }
        let encode = |s: f64| (crate::colour::srgb_encode((s / n).clamp(0.0, 1.0)) * 255.0).round() as u8;
        image::Rgba([encode(sum[0]), encode(sum[1]), encode(sum[2]), (sum[3] / n).round() as u8])
    })
}
