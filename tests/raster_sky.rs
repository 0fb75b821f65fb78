//! The procedural sky cube map in the rasterizer (lavapipe, validation on).

mod common;

use ashlar::raster::depth::{DepthFormat, DepthMode};
use ashlar::raster::pass::RasterOptions;
use common::{assert_gap, assert_golden, render_with, scene};
use glam::Vec3;

#[test]
fn cube_map_faces_cover_every_direction_once() {
    use ashlar::raster::sky::face_direction;
    // Each face's centre is its axis, and its corners are shared with neighbouring faces.
    let axes = [Vec3::X, Vec3::NEG_X, Vec3::Y, Vec3::NEG_Y, Vec3::Z, Vec3::NEG_Z];
    for (face, axis) in axes.iter().enumerate() {
        assert!(face_direction(face, 0.5, 0.5).distance(*axis) < 1e-6, "face {face}");
        // The major axis of every texel of the face is the face's own.
        for (s, t) in [(0.01, 0.01), (0.99, 0.01), (0.01, 0.99), (0.99, 0.99)] {
            let d = face_direction(face, s, t);
            let major = d.abs().max_element();
            assert!((d.dot(*axis) - major).abs() < 1e-6, "face {face} at ({s}, {t}): {d}");
        }
    }
}

/// Looking towards the sun, a little above the horizon, with a sphere in front.
const SKY_SCENE: &str = include_str!("scenes/sky.toml");

#[test]
fn skybox_shows_the_sky_behind_the_scene() {
    let s = scene(SKY_SCENE);
    for reverse_z in [true, false] {
        let options = RasterOptions { depth: DepthMode { format: DepthFormat::D32f, reverse_z }, ..Default::default() };
        let img = render_with(&s, 128, 96, &options);
        assert!(img.pixels().all(|p| !(p[0] > 250 && p[1] < 5 && p[2] > 250)), "the clear colour must not show");
        let top = img.get_pixel(10, 2);
        assert!(top[2] > top[0] + 30, "the sky above is blue: {top:?}");
        let centre = img.get_pixel(64, 48);
        assert!(centre[0] > centre[2], "the sphere is drawn over the sky: {centre:?}");
        // The sun (sky_radiance's, towards (0.4, 0.45, −0.8)) sits just behind the sphere: its
        // glow rims it, brighter than the sky further out.
        let (rim, away) = (img.get_pixel(64, 30), img.get_pixel(20, 30));
        assert!(rim[0] as u32 + rim[1] as u32 > away[0] as u32 + away[1] as u32 + 40, "{rim:?} vs {away:?}");
        if reverse_z {
            assert_golden("sky", &img);
            // The golden resolves the sky's direction to a degree: the camera turned by 1.1°.
            let turned = scene(&SKY_SCENE.replace("look = [0.4, 0.3, -0.8]", "look = [0.42, 0.3, -0.8]"));
            assert_gap("sky vs camera turned 1.1°", &img, &render_with(&turned, 128, 96, &options), &["sky"]);
        }
    }
}
