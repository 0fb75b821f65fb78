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

/// `--light-selection power`: one light per camera sample chosen in proportion to its power,
/// its term over its probability. Among one bright and seven dim point lights (a hundredth of its
/// intensity each), choosing uniformly spends seven samples in eight on lights that barely
/// matter; by power, the bright one takes nearly all. At 4 samples a pixel, by power the picture
/// is nearer all lights' (uniformly, half the pixels see the bright light at twice its light,
/// clipped, and half not at all); at 32, where the choice's stratification gives every light its
/// share, both have all lights' mean (unbiased).
#[test]
fn choosing_a_light_by_power_is_unbiased_and_less_noisy_among_unequal_lights() {
    let mut text = include_str!("../assets/bench/twins/direct.toml").to_string();
    let first = text.find("[[light]]").unwrap();
    let end = text.find("[[material]]").unwrap();
    let mut lights = String::from("[[light]]\nkind = \"point\"\nposition = [2.0, 3.0, 2.0]\nintensity = 6.0\n\n");
    for i in 0..7 {
        let x = -3.0 + i as f32;
        lights += &format!("[[light]]\nkind = \"point\"\nposition = [{x:.1}, 2.5, -1.0]\nintensity = 0.06\n\n");
    }
    text.replace_range(first..end, &lights);
    let s = scene(&text);
    assert_eq!(s.lights.len(), 8);
    let opts = |light_selection, spp| TraceOptions {
        aa: AaMode::Fixed(Pattern::Cmj),
        spp,
        seed: 1,
        light_selection,
        ..TraceOptions::default()
    };
    let renders = with_device(|d| {
        let tracer = Tracer::new(d).unwrap();
        let mut out = Vec::new();
        for spp in [4, 32] {
            for l in [LightSelection::All, LightSelection::One, LightSelection::Power] {
                out.push(tracer.render(d, &s, 96, 72, &opts(l, spp)).unwrap().0);
            }
        }
        // SAFETY: every render above waited for its work.
        unsafe { tracer.destroy(d) };
        out
    });
    let [all, one, power, all32, one32, power32] = &renders[..] else { unreachable!() };
    let (one_noise, power_noise) = (rmse(one, all), rmse(power, all));
    let sum = |img: &image::RgbaImage| img.pixels().map(|p| p[0] as f64 + p[1] as f64 + p[2] as f64).sum::<f64>();
    let (one_bias, power_bias) = (sum(one32) / sum(all32) - 1.0, sum(power32) / sum(all32) - 1.0);
    eprintln!(
        "4 spp: RMSE from all lights uniformly {one_noise:.2}, by power {power_noise:.2}; \
         32 spp: means uniformly {one_bias:+.4}, by power {power_bias:+.4} of all lights'"
    );
    assert!(power_noise < 0.5 * one_noise, "by power {power_noise:.2} from all lights, uniformly {one_noise:.2}");
    assert!(one_bias.abs() < 0.01 && power_bias.abs() < 0.01, "means {one_bias:+.4}, {power_bias:+.4} off all lights'");
}
