//! Texture filters in the rasterizer (lavapipe, validation on): the minification error of each
//! filter against a supersampled reference, and their goldens.

mod common;

use ashlar::raster::pass::RasterOptions;
use ashlar::scene::Scene;
use common::render_at_error as render;
use common::{assert_gap, assert_golden, mean_flip, render_with, rmse, scene_file_with};

/// A checkerboard plane to the horizon, lit by ambient light only (so the picture is the texture).
fn horizon_scene(sampler: &str) -> Scene {
    scene_file_with("horizon.toml", &[("sampler", sampler)])
}

const FILTERS: [(&str, &str); 5] = [
    ("nearest-no-mipmaps", "filter = \"nearest\"\nmipmaps = false"),
    ("bilinear-no-mipmaps", "filter = \"bilinear\"\nmipmaps = false"),
    ("bilinear", "filter = \"bilinear\""),
    ("trilinear", "filter = \"trilinear\""),
    ("anisotropic", "filter = \"anisotropic\"\nanisotropy = 16.0"),
];

#[test]
fn minification_error_orders_the_filters() {
    const SIZE: u32 = 128;
    // The reference: 16×16 point samples per pixel of the unfiltered texture, averaged in
    // linear light (`--ssaa 16`).
    let options = RasterOptions { ssaa: 16, ..Default::default() };
    let reference = render_with(&horizon_scene(FILTERS[0].1), SIZE, SIZE, &options);
    let mut errors = Vec::new();
    for (name, sampler) in FILTERS {
        let img = render(&horizon_scene(sampler), SIZE, SIZE, 0.5);
        let (flip, rms) = (mean_flip(&reference, &img, None), rmse(&reference, &img));
        eprintln!("{name:<20} mean FLIP {flip:.4}  RMSE {rms:.2}");
        errors.push((name, flip, rms));
    }
    let flip = |n: &str| errors.iter().find(|e| e.0 == n).unwrap().1;
    assert!(flip("nearest-no-mipmaps") > flip("bilinear-no-mipmaps"), "{errors:?}");
    assert!(flip("bilinear-no-mipmaps") > flip("bilinear"), "{errors:?}");
    assert!(flip("bilinear") > flip("trilinear"), "{errors:?}");
    assert!(flip("trilinear") >= flip("anisotropic"), "{errors:?}");
}

#[test]
fn filter_goldens() {
    let mut images = Vec::new();
    for (name, sampler) in FILTERS {
        let img = render(&horizon_scene(sampler), 128, 128, 0.5);
        assert_golden(&format!("filter-{name}"), &img);
        images.push((name, img));
    }
    for (i, (a, x)) in images.iter().enumerate() {
        for (b, y) in &images[i + 1..] {
            let goldens = [format!("filter-{a}"), format!("filter-{b}")];
            assert_gap(&format!("{a} vs {b}"), x, y, &[&goldens[0], &goldens[1]]);
        }
    }
}
