//! The HDR post chain in the rasterizer (lavapipe, validation on): tone mapping and bloom.

mod common;

use ashlar::raster::pass::RasterOptions;
use ashlar::scene::Scene;
use common::{assert_gap, assert_golden, mean_flip, render_with, scene_file};

/// A sphere and floor under a point light strong enough to push the floor far beyond 1.
fn bright_scene() -> Scene {
    scene_file("bright.toml")
}

fn render_post(post: Option<ashlar::raster::post::PostOptions>) -> image::RgbaImage {
    let options = RasterOptions { post, ..Default::default() };
    render_with(&bright_scene(), 160, 120, &options)
}

#[test]
fn hdr_post_chain_tone_maps_and_blooms() {
    use ashlar::raster::post::{PostOptions, Tonemap};
    let ldr = render_post(None);
    let clipped = render_post(Some(PostOptions::default()));
    // Through the HDR image with no curve is the LDR picture (up to half-float rounding).
    let flip = mean_flip(&ldr, &clipped, None);
    assert!(flip < 0.005, "HDR + clip should equal the direct LDR render: mean FLIP {flip}");
    let saturated = |img: &image::RgbaImage| img.pixels().filter(|p| p[0] == 255 && p[1] == 255).count();
    let reinhard = render_post(Some(PostOptions { tonemap: Tonemap::Reinhard, ..Default::default() }));
    eprintln!("saturated pixels: clipped {}, Reinhard {}", saturated(&clipped), saturated(&reinhard));
    assert!(saturated(&clipped) > 500, "the light should overexpose the floor when clipped");
    assert!(saturated(&reinhard) < saturated(&clipped) / 10, "Reinhard keeps the floor below white");
    let filmic = render_post(Some(PostOptions { tonemap: Tonemap::Filmic, ..Default::default() }));
    assert_golden("post-filmic", &filmic);
    assert_gap("filmic vs Reinhard", &filmic, &reinhard, &["post-filmic"]);
    let bloom =
        render_post(Some(PostOptions { tonemap: Tonemap::Filmic, exposure: -1.0, bloom: 0.8, bloom_threshold: 1.0 }));
    assert_golden("post-filmic-bloom", &bloom);
    // Above the sphere (dark background), bloom adds light that the unbloomed picture lacks.
    let dim = render_post(Some(PostOptions { tonemap: Tonemap::Filmic, exposure: -1.0, ..Default::default() }));
    let glow = |img: &image::RgbaImage| (30..50).map(|y| img.get_pixel(88, y)[0] as u32).sum::<u32>();
    eprintln!("glow above the sphere: {} with bloom, {} without", glow(&bloom), glow(&dim));
    assert!(glow(&bloom) > glow(&dim) + 20, "bloom should spill light past the sphere's edge");
    assert_gap("bloom vs none", &bloom, &dim, &["post-filmic-bloom"]);
}
