//! The shadow maps' defaults of issue 23 on lavapipe with validation on: the resolution chosen
//! from the screen (src/raster/shadow/resolution.rs) draws the built-in scene as the old fixed
//! 2048² did, within its golden's threshold, with fewer texels; PCSS's blocker search that stops
//! early (shadow.glsl `SHADOW_EARLY`) draws what the full search does, within a threshold set
//! from the measured difference (docs/bench.md#pcss-early-exit).

mod common;

use ashlar::headless::{self, Method, Request};
use ashlar::raster::pass::RasterOptions;
use ashlar::raster::shadow::measure::ground_and_sphere;
use ashlar::raster::shadow::resolution::Choice;
use ashlar::raster::shadow::{ShadowFilter, ShadowOptions};
use ashlar::scene::Scene;
use common::{mean_flip, with_device};

fn render(d: &ashlar::vk::Device, s: &Scene, w: u32, h: u32, shadow: ShadowOptions) -> (image::RgbaImage, Choice) {
    let options = RasterOptions { shadow, ..Default::default() };
    let r = headless::render(d, &Request::new(s, w, h, Method::Raster(options))).unwrap();
    (r.image, r.shadow.expect("a light casts a shadow"))
}

/// The built-in scene at the golden's size (256×192): `auto` chooses fewer texels than 2048
/// and its picture is within the `default-shadows` golden's threshold of the 2048² one (the
/// bound within which a picture counts as unchanged), while 64² maps are not: the measure sees
/// a resolution that is too low.
#[test]
fn the_auto_resolution_draws_the_built_in_scene_as_2048_did() {
    let s = Scene::builtin();
    let threshold = common::golden_threshold("default-shadows");
    with_device(|d| {
        let fixed = |r| ShadowOptions { resolution: Some(r), ..Default::default() };
        let (auto, chosen) = render(d, &s, 256, 192, ShadowOptions::default());
        let (full, forced) = render(d, &s, 256, 192, fixed(2048));
        let (coarse, _) = render(d, &s, 256, 192, fixed(64));
        eprintln!("auto chose {chosen}; 2048 fixed: {forced}");
        assert!(chosen.auto && !forced.auto);
        assert!(chosen.resolution < 2048, "{chosen}");
        assert_eq!(forced.resolution, 2048);
        let (near, far) = (mean_flip(&full, &auto, None), mean_flip(&full, &coarse, None));
        eprintln!("mean FLIP against 2048²: auto {near:.5}, 64² {far:.5} (threshold {threshold})");
        assert!(near < threshold, "auto ({chosen}) is {near} from 2048², past {threshold}");
        assert!(far > threshold, "64² is only {far} from 2048²: the comparison sees nothing");
    });
}

/// A disc light over a sphere on the ground: PCSS with the early exit draws the full search's
/// picture within the threshold, and both are far from PCF's (the scene's penumbra is PCSS's).
#[test]
fn the_pcss_early_exit_draws_what_the_full_search_does() {
    let light = r#"
        kind = "area"
        shape = "disc"
        position = [1.2, 3.0, 0.8]
        radius = 0.6
        intensity = 10.0
    "#;
    let s = ground_and_sphere(light, [0.0, 0.8, 0.0], [0.0, 3.0, 5.0], [0.0, 0.4, 0.0], 1.0).unwrap();
    with_device(|d| {
        let pcss = |early| ShadowOptions { filter: ShadowFilter::Pcss, pcss_early: early, ..Default::default() };
        let (early, _) = render(d, &s, 320, 240, pcss(true));
        let (full, _) = render(d, &s, 320, 240, pcss(false));
        let (pcf, _) = render(d, &s, 320, 240, ShadowOptions::default());
        let differ = common::differing(&early, &full);
        let (gap, apart) = (mean_flip(&full, &early, None), mean_flip(&full, &pcf, None));
        eprintln!(
            "PCSS early exit against the full search: mean FLIP {gap:.5}, {differ} pixels differ; PCF {apart:.5}"
        );
        assert!(gap < PCSS_EARLY_FLIP, "the early exit is {gap} from the full search");
        assert!(apart > 2.0 * PCSS_EARLY_FLIP, "PCF is only {apart} from PCSS: the scene has no penumbra to test");
    });
}

/// Five times the largest mean FLIP measured between the two searches, for other llvmpipe
/// configurations' few pixels more (docs/bench.md#pcss-early-exit); PCF is sixty times as far.
const PCSS_EARLY_FLIP: f32 = 0.0005;
