//! The depth buffer in the rasterizer (lavapipe, validation on): z-fighting at distance by format
//! and reverse-Z, and the depth options on the command line.

mod common;

use ashlar::raster::depth::{DepthFormat, DepthMode};
use ashlar::raster::pass::RasterOptions;
use ashlar::scene::Scene;
use common::{ashlar, render_with, scene_file, small_render, stderr};

/// Two parallel quads 500 units away, tilted so that depth varies across them, the green one 2
/// units in front of the red one (drawn first).
fn far_quads_scene() -> Scene {
    scene_file("far_quads.toml")
}

/// Pixels where the red quad behind shows through the green one, and where the green one is right.
fn red_and_green_pixels(depth: DepthMode) -> (usize, usize) {
    let options = RasterOptions { depth, ..Default::default() };
    let img = render_with(&far_quads_scene(), 128, 128, &options);
    let green = img.pixels().filter(|p| p[1] > 128).count();
    assert!(green + img.pixels().filter(|p| p[0] > 128).count() > 128 * 100, "the quads should fill the view");
    (img.pixels().filter(|p| p[0] > 128).count(), green)
}

#[test]
fn d16_standard_z_fights_at_distance_and_d32f_reverse_z_does_not() {
    let mut counts = Vec::new();
    for (format, reverse_z) in
        [(DepthFormat::D16, false), (DepthFormat::D24, false), (DepthFormat::D32f, false), (DepthFormat::D32f, true)]
    {
        let (red, green) = red_and_green_pixels(DepthMode { format, reverse_z });
        eprintln!(
            "{format:?} reverse-Z {reverse_z}: {red} of {} pixels show the quad behind, {green} the one in front",
            128 * 128
        );
        counts.push((red, green));
    }
    // Mixed: both quads show, in bands where their depths round to the same value.
    assert!(counts[0].0 > 1000 && counts[0].1 > 100, "D16 standard Z should fight: {counts:?}");
    assert_eq!(counts[3].0, 0, "D32F reverse-Z should resolve the quads: {counts:?}");
}

#[test]
fn depth_options_on_the_command_line() {
    for args in [["--depth-format", "d16", "--reverse-z", "off"], ["--depth-format", "d24", "--reverse-z", "on"]] {
        let o = small_render(&[], &args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    }
    let o = ashlar(&["render", "--depth-format", "d8"]);
    assert_eq!(o.status.code(), Some(1), "an unknown format is a usage error, status 1: {}", stderr(&o));
}

/// Reverse-Z stores near / distance: a near plane so small that the farthest surface's depth is
/// below the smallest normal 32-bit float drew nothing with exit 0; now refused, with the bound.
/// A near plane past 1000 with no far plane is fine (the far plane follows near), and draws.
#[test]
fn near_is_checked_against_the_scene_and_a_large_one_needs_no_far() {
    let tiny = common::scene(
        "[camera]\neye = [0.0, 0.0, 3.0]\nlook = [0.0, 0.0, 0.0]\nnear = 1e-37\n\
         [[object]]\nshape = \"sphere\"\ntranslate = [0.0, 0.0, -1e30]\nscale = 1e29\n",
    );
    let e = common::with_device(|d| common::raster(d, &tiny, 32, 24, &Default::default()).unwrap_err().to_string());
    assert!(e.contains("[camera] near = 1e-37") && e.contains("near must be at least 1.304e-8 here"), "{e}");

    let far = common::scene(
        "[camera]\neye = [0.0, 0.0, 4000.0]\nlook = [0.0, 0.0, 0.0]\nnear = 1500.0\n[render]\nambient = [1.0, 1.0, 1.0]\n\
         [[object]]\nshape = \"sphere\"\nscale = 500.0\n",
    );
    for reverse_z in [true, false] {
        let options = RasterOptions { depth: DepthMode { reverse_z, ..Default::default() }, ..Default::default() };
        let img = render_with(&far, 32, 24, &options);
        assert!(img.get_pixel(16, 12)[0] > 100, "reverse-Z {reverse_z}: the sphere is not drawn");
    }
}
