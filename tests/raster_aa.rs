//! Anti-aliasing in the rasterizer (lavapipe, validation on): 4× MSAA, the sample counts the
//! device offers, and supersampling averaged in linear light.

mod common;

use ashlar::raster::pass::RasterOptions;
use ashlar::scene::Scene;
use common::{assert_gap, assert_golden, render_with, silhouette_scene, small_render, stderr};

fn render_msaa(s: &Scene, w: u32, h: u32, msaa: u32) -> image::RgbaImage {
    let options = RasterOptions { msaa, ..Default::default() };
    render_with(s, w, h, &options)
}

#[test]
fn msaa_4x_blends_edges_and_matches_its_golden() {
    let grey = |img: &image::RgbaImage| img.pixels().filter(|p| p[0] > 10 && p[0] < 245).count();
    let (one, four) =
        (render_msaa(&silhouette_scene(2.5), 128, 128, 1), render_msaa(&silhouette_scene(2.5), 128, 128, 4));
    eprintln!("edge pixels between black and white: 1× {}, 4× {}", grey(&one), grey(&four));
    assert_eq!(grey(&one), 0, "without MSAA a pixel is covered or not");
    assert!(grey(&four) > 50, "4× MSAA should give the silhouette partial-coverage pixels");
    let img = render_msaa(&Scene::builtin(), 160, 120, 4);
    assert_golden("msaa-4x", &img);
    assert_gap("4× vs 1× MSAA", &img, &render_msaa(&Scene::builtin(), 160, 120, 1), &["msaa-4x"]);
}

#[test]
fn an_msaa_count_the_device_lacks_is_a_clear_error() {
    let o = small_render(&[], &["--msaa", "4"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = small_render(&[], &["--msaa", "3"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("--msaa 3") && err.contains("offers"), "{err}");
}

#[test]
fn supersampling_averages_a_regular_grid() {
    let s = silhouette_scene(2.5);
    let ssaa = |k: u32| {
        let options = RasterOptions { ssaa: k, ..Default::default() };
        render_with(&s, 64, 64, &options)
    };
    let (one, four) = (ssaa(1), ssaa(4));
    assert_eq!(four.dimensions(), (64, 64));
    let grey = |img: &image::RgbaImage| img.pixels().filter(|p| p[0] > 10 && p[0] < 245).count();
    assert_eq!(grey(&one), 0);
    assert!(grey(&four) > 40, "4×4 supersampling should give edge pixels partial coverage: {}", grey(&four));
    // A pixel half covered is about half as bright in linear light, not in sRGB codes.
    let mid =
        four.pixels().map(|p| p[0]).filter(|&v| v > 10 && v < 245).map(|v| v as f64).sum::<f64>() / grey(&four) as f64;
    assert!(mid > 128.0, "linear-light averaging puts edge pixels above the sRGB midpoint: {mid}");
}
