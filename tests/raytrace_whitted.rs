//! Whitted-style ray tracing on lavapipe with validation on: the classic scene's golden,
//! agreement with the rasterizer on a diffuse scene, and invisible index-1 glass.

mod common;

use ashlar::raytrace::gpu::TraceOptions;
use ashlar::sampling::{AaMode, Pattern};
use ashlar::scene::Scene;
use common::{assert_gap, assert_golden, differing, mean_flip, scene, with_device};

fn whitted() -> Scene {
    scene(include_str!("scenes/whitted.toml"))
}

#[test]
fn whitted_scene_matches_golden() {
    let s = whitted();
    let img = with_device(|d| {
        let opts = TraceOptions { aa: AaMode::Fixed(Pattern::Jittered), spp: 4, seed: 1, ..TraceOptions::default() };
        common::trace(d, &s, 256, 192, &opts).unwrap()
    });
    assert_golden("rt-whitted", &img);
    // The golden tells glass (n = 1.5) from water (n = 1.33) in the refracting sphere.
    let water = scene(&include_str!("scenes/whitted.toml").replace("ior = 1.5", "ior = 1.33"));
    let other = with_device(|d| {
        let opts = TraceOptions { aa: AaMode::Fixed(Pattern::Jittered), spp: 4, seed: 1, ..TraceOptions::default() };
        common::trace(d, &water, 256, 192, &opts).unwrap()
    });
    assert_gap("glass vs water", &img, &other, &["rt-whitted"]);
}

/// Two diffuse spheres on a plane, the point light at the eye.
const SPHERES: &str = include_str!("scenes/spheres.toml");

/// The stated agreement of the two methods on a diffuse scene (the light sits at the eye, so
/// the ray tracer's shadows hide behind the objects): mean FLIP at most this.
const RASTER_RAYTRACE_FLIP: f32 = 0.03;

#[test]
fn raster_and_ray_traced_diffuse_scenes_agree() {
    let s = scene(SPHERES);
    let (raster, traced) = with_device(|d| {
        let raster = common::raster(d, &s, 192, 144, &Default::default()).unwrap();
        let traced = common::trace(d, &s, 192, 144, &TraceOptions::default()).unwrap();
        (raster, traced)
    });
    let flip = mean_flip(&raster, &traced, Some(&common::root().join("target/golden-failures/raster-vs-rt.flip.png")));
    eprintln!("raster vs ray-traced diffuse scene: mean FLIP {flip:.5} (stated bound {RASTER_RAYTRACE_FLIP})");
    assert!(flip <= RASTER_RAYTRACE_FLIP);
}

#[test]
fn glass_of_index_one_without_reflection_is_invisible() {
    let base = SPHERES.replace("\n[[object]]\nshape = \"plane\"", "\n[[material]]\nname = \"air\"\nambient = [0.0, 0.0, 0.0]\ndiffuse = [0.0, 0.0, 0.0]\ntransparency = 1.0\nior = 1.0\n[[object]]\nshape = \"plane\"");
    let with_glass = format!(
        "{base}\n[[object]]\nshape = \"sphere\"\nmaterial = \"air\"\ntranslate = [0.0, 0.8, 1.5]\nscale = 0.7\n"
    );
    let (a, b) = with_device(|d| {
        let opts = TraceOptions::default();
        (
            common::trace(d, &scene(&base), 128, 96, &opts).unwrap(),
            common::trace(d, &scene(&with_glass), 128, 96, &opts).unwrap(),
        )
    });
    let flip = mean_flip(&a, &b, None);
    let diff = differing(&a, &b);
    eprintln!("invisible glass: mean FLIP {flip:.5}, {diff} pixels differ by more than 8 levels");
    assert!(flip < 0.005 && diff == 0, "ior-1 glass is visible: FLIP {flip}, {diff} pixels");
}
