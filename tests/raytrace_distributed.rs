//! Distributed ray tracing (Cook, Porter & Carpenter 1984) on lavapipe with validation on: a thin
//! lens, a shutter interval and area lights, each against its golden and its limiting case; and
//! one light per sample against the sum over all lights.

mod common;

use ashlar::raytrace::gpu::{LightSelection, TraceOptions, TraceStats, Tracer};
use ashlar::sampling::{AaMode, Pattern};
use ashlar::vk::guard::Destroy;
use common::{assert_gap, assert_golden, differing, rmse, scene, with_device};

/// Distributed ray tracing (Cook, Porter & Carpenter 1984): a thin lens and a shutter interval.
#[test]
fn depth_of_field_and_motion_blur_match_goldens() {
    let (dof, motion) = (scene(include_str!("scenes/dof.toml")), scene(include_str!("scenes/motion.toml")));
    let opts = TraceOptions { aa: AaMode::Fixed(Pattern::Jittered), spp: 32, seed: 3, ..TraceOptions::default() };
    let (a, b) = with_device(|d| {
        (common::trace(d, &dof, 128, 96, &opts).unwrap(), common::trace(d, &motion, 128, 96, &opts).unwrap())
    });
    assert_golden("rt-dof", &a);
    assert_golden("rt-motion-blur", &b);
    // Each golden tells its effect from the same scene without it: a pinhole, a still sphere.
    let (pinhole, still) = (
        scene(&include_str!("scenes/dof.toml").replace("aperture = 0.4", "aperture = 0.0")),
        scene(&include_str!("scenes/motion.toml").replace("velocity = [1.2, 0.0, 0.0]", "velocity = [0.0, 0.0, 0.0]")),
    );
    let (c, e) = with_device(|d| {
        (common::trace(d, &pinhole, 128, 96, &opts).unwrap(), common::trace(d, &still, 128, 96, &opts).unwrap())
    });
    assert_gap("thin lens vs pinhole", &a, &c, &["rt-dof"]);
    assert_gap("moving vs still", &b, &e, &["rt-motion-blur"]);
}

/// Aperture 0 is the pinhole camera: the same image as no lens keys at all.
#[test]
fn zero_aperture_is_the_pinhole_camera() {
    let still = scene(include_str!("scenes/dof.toml").replace("aperture = 0.4", "aperture = 0.0").as_str());
    let plain = scene(
        include_str!("scenes/dof.toml").replace("aperture = 0.4\n", "").replace("focus_distance = 5.5\n", "").as_str(),
    );
    let opts = TraceOptions::default();
    let (a, b) = with_device(|d| {
        (common::trace(d, &still, 64, 48, &opts).unwrap(), common::trace(d, &plain, 64, 48, &opts).unwrap())
    });
    assert_eq!(differing(&a, &b), 0);
}

#[test]
fn area_lights_give_soft_shadows_matching_golden() {
    let s = scene(include_str!("scenes/soft.toml"));
    let opts = TraceOptions { aa: AaMode::Fixed(Pattern::Jittered), spp: 32, seed: 3, ..TraceOptions::default() };
    let img = with_device(|d| common::trace(d, &s, 128, 96, &opts).unwrap());
    assert_golden("rt-soft-shadows", &img);
    // The golden tells the area lights from a tenth of their size (near-hard shadows).
    let small = scene(
        &include_str!("scenes/soft.toml")
            .replace("size = [2.0, 1.0]", "size = [0.2, 0.1]")
            .replace("radius = 0.4", "radius = 0.04"),
    );
    let hard = with_device(|d| common::trace(d, &small, 128, 96, &opts).unwrap());
    assert_gap("area lights vs a tenth their size", &img, &hard, &["rt-soft-shadows"]);
}

/// An area light shrunk to a point is the point light at its centre (hard shadows). For the
/// sphere, an isotropic emitter, exactly; a one-sided emitter (the scene's rectangle) is the point
/// light times its cosine lobe (tests/area_lights.rs), so it is left out here.
#[test]
fn tiny_area_light_is_a_point_light() {
    let full = include_str!("scenes/soft.toml");
    let rect = full.find("[[light]]\nkind = \"area\"\nshape = \"rectangle\"").unwrap();
    let next = rect + 1 + full[rect + 1..].find("[[light]]").unwrap();
    let base = format!("{}{}", &full[..rect], &full[next..]);
    let area = base.replace("radius = 0.4", "radius = 1e-5");
    let point = base.replace("kind = \"area\"\nshape = \"sphere\"", "kind = \"point\"").replace("radius = 0.4\n", "");
    let (a, b) = with_device(|d| {
        let o = TraceOptions::default();
        (common::trace(d, &scene(&area), 96, 72, &o).unwrap(), common::trace(d, &scene(&point), 96, 72, &o).unwrap())
    });
    let diff = differing(&a, &b);
    eprintln!("tiny area light vs point light: {diff} pixels differ by more than 8 levels");
    assert!(diff <= 2, "{diff}");
}

/// `--light-selection one` (Mitsuba's `direct`): one light per camera sample, chosen uniformly
/// and weighted by the light count, is an unbiased estimate of the sum over the lights with one
/// shadow ray instead of one per light. On the direct twin (a directional and a point light):
/// its distance from the all-lights render is its own noise (two seeds of it differ by about
/// √2 times that), where a missing or wrong weight would darken or brighten every lit pixel.
#[test]
fn one_light_per_sample_estimates_the_sum_over_all_lights() {
    let twin = scene(include_str!("../assets/bench/twins/direct.toml"));
    let opts = |light_selection, seed| TraceOptions {
        aa: AaMode::Fixed(Pattern::Cmj),
        spp: 16,
        seed,
        light_selection,
        ..TraceOptions::default()
    };
    let ((all, all_stats), (one, one_stats), (other, _)) = with_device(|d| {
        let tracer = Tracer::new(d).unwrap();
        let out = (
            tracer.render(d, &twin, 96, 72, &opts(LightSelection::All, 1)).unwrap(),
            tracer.render(d, &twin, 96, 72, &opts(LightSelection::One, 1)).unwrap(),
            tracer.render(d, &twin, 96, 72, &opts(LightSelection::One, 2)).unwrap(),
        );
        // SAFETY: every render above waited for its work.
        unsafe { tracer.destroy(d) };
        out
    });
    let sum = |img: &image::RgbaImage| img.pixels().map(|p| p[0] as f64 + p[1] as f64 + p[2] as f64).sum::<f64>();
    let (bias, noise, seeds) = (sum(&one) / sum(&all) - 1.0, rmse(&one, &all), rmse(&one, &other));
    eprintln!("one light: mean {bias:+.4} of all's, RMSE {noise:.3} from all, {seeds:.3} between seeds");
    assert!(bias.abs() < 0.01, "one light's mean is {bias:+.4} off the sum over all lights");
    assert!(
        noise > 0.0 && noise <= seeds,
        "one light is {noise:.3} from all lights, more than its own noise ({seeds:.3})"
    );
    // At most one shadow ray per camera ray (no secondary rays here), where all lights take two.
    let shadow = |s: &TraceStats| s.all_rays - s.camera_rays;
    assert_eq!(all_stats.camera_rays, one_stats.camera_rays);
    assert!(shadow(&one_stats) <= one_stats.camera_rays, "one light: {one_stats:?}");
    assert!(shadow(&all_stats) > all_stats.camera_rays, "all lights: {all_stats:?}");
}
