//! Headless rendering on lavapipe with validation on: golden images, and pixel values checked
//! against the notes' lighting formula computed by hand.

mod common;

use ashlar::colour::srgb_encode;
use common::{assert_gap, assert_golden, scene, with_device};

fn render(toml: &str, w: u32, h: u32) -> image::RgbaImage {
    let s = scene(toml);
    with_device(|d| common::raster(d, &s, w, h, &Default::default()).unwrap())
}

/// The 8-bit sRGB code of a linear value, as the colour attachment stores it.
fn code(linear: f64) -> i32 {
    (srgb_encode(linear) * 255.0).round() as i32
}

fn assert_px(img: &image::RgbaImage, x: u32, y: u32, rgb: [i32; 3], tol: i32) {
    let p = img.get_pixel(x, y);
    for c in 0..3 {
        assert!((p[c] as i32 - rgb[c]).abs() <= tol, "pixel ({x},{y}) = {:?}, expected {rgb:?} ± {tol}", p.0);
    }
}

/// A 2×2 plane seen from straight above (or below), lit by `light`.
fn plane_scene(eye_y: f64, light: &str, material_extra: &str) -> String {
    let eye_y = eye_y.to_string();
    common::scene_text_with(
        "plane_above.toml",
        &[("eye_y", &eye_y), ("light", light), ("material_extra", material_extra)],
    )
}

const SUN_DOWN: &str = "[[light]]\nkind = \"directional\"\ndirection = [0.0, -1.0, 0.0]\nintensity = 1.0";
const SUN_UP: &str = "[[light]]\nkind = \"directional\"\ndirection = [0.0, 1.0, 0.0]\nintensity = 1.0";

#[test]
fn default_scene_matches_golden() {
    let s = ashlar::scene::Scene::builtin();
    // Without shadow maps (`--shadows off`): the notes' shading alone, the picture from before them.
    let off = ashlar::raster::pass::RasterOptions {
        shadow: ashlar::raster::shadow::ShadowOptions::off(),
        ..Default::default()
    };
    let img = with_device(|d| common::raster(d, &s, 256, 192, &off).unwrap());
    assert_golden("default", &img);
    // The golden tells the scene's per-fragment shading from per-vertex (Gouraud) shading.
    let mut gouraud = s.clone();
    gouraud.materials.iter_mut().for_each(|m| m.shading = ashlar::shading::ShadingModel::Gouraud);
    let other = with_device(|d| common::raster(d, &gouraud, 256, 192, &off).unwrap());
    assert_gap("Phong vs Gouraud", &img, &other, &["default"]);
    // With them (the default: both lights cast shadows), and the two goldens apart.
    let shadowed = with_device(|d| common::raster(d, &s, 256, 192, &Default::default()).unwrap());
    assert_golden("default-shadows", &shadowed);
    assert_gap("shadows vs none", &shadowed, &img, &["default", "default-shadows"]);
}

#[test]
fn directional_light_gives_the_notes_phong_value_gamma_encoded() {
    // I = I_a k_a + I_i k_d (L·N) = 0.1·0.5 + 1·0.5·1 = 0.55, stored sRGB-encoded.
    let img = render(&plane_scene(5.0, SUN_DOWN, ""), 64, 64);
    let v = code(0.55);
    assert_px(&img, 32, 32, [v, v, v], 1);
}

#[test]
fn point_light_falls_off_with_the_inverse_square() {
    // A point light 2 above the centre with intensity 2: I_i = 2 / 2² = 0.5, L·N = 1 at the
    // centre; I = 0.05 + 0.5·0.5 = 0.3.
    let light = "[[light]]\nkind = \"point\"\nposition = [0.0, 2.0, 0.0]\nintensity = 2.0";
    let img = render(&plane_scene(5.0, light, ""), 64, 64);
    let v = code(0.3);
    assert_px(&img, 32, 32, [v, v, v], 1);
}

#[test]
fn one_sided_back_is_dark_and_two_sided_back_is_lit() {
    // Seen from below with the light below: a one-sided plane shows only its ambient term, a
    // two-sided one is lit on the side the light falls on.
    let one = render(&plane_scene(-5.0, SUN_UP, ""), 64, 64);
    let a = code(0.05);
    assert_px(&one, 32, 32, [a, a, a], 1);
    let two = render(&plane_scene(-5.0, SUN_UP, "two_sided = true"), 64, 64);
    let lit = code(0.55);
    assert_px(&two, 32, 32, [lit, lit, lit], 1);
    // And from above with the light below, both sides' rule says: dark.
    let top = render(&plane_scene(5.0, SUN_UP, "two_sided = true"), 64, 64);
    assert_px(&top, 32, 32, [a, a, a], 1);
}

#[test]
fn nearer_surface_wins_the_depth_test_whatever_the_draw_order() {
    for order in [["near", "far"], ["far", "near"]] {
        let object = |which: &str| match which {
            "near" => "[[object]]\nshape = \"cube\"\nmaterial = \"red\"\ntranslate = [0.0, 0.0, 1.0]\nscale = 0.5\n",
            _ => "[[object]]\nshape = \"sphere\"\nmaterial = \"blue\"\ntranslate = [0.0, 0.0, -2.0]\nscale = 1.5\n",
        };
        let objects = format!("{}{}", object(order[0]), object(order[1]));
        let toml = common::scene_text_with("depth_order.toml", &[("objects", &objects)]);
        let img = render(&toml, 64, 64);
        let red = code(0.8);
        assert_px(&img, 32, 32, [red, 0, 0], 1);
        // Outside the cube, the sphere shows.
        assert_px(&img, 32, 20, [0, 0, red], 1);
    }
}

#[test]
fn textures_are_decoded_filtered_and_encoded_in_srgb() {
    // One checker square (32 texels of the 256² texture) magnified: its centre shows the
    // texel's colour unchanged, through sRGB decode, trilinear filtering and sRGB encode.
    let toml = &common::scene_text_with("checker_magnified.toml", &[]);
    let img = render(toml, 64, 64);
    let texels = image::open(common::root().join("assets/textures/checker.png")).unwrap().to_rgba8();
    // The plane spans 16 units over the texture (u along +x, v along +z), so the camera, looking
    // at the world origin, sees texel (144, 144), the middle of checker square (4, 4), and no
    // more than ±3 texels around it.
    let t = texels.get_pixel(144, 144);
    assert_px(&img, 32, 32, [t[0] as i32, t[1] as i32, t[2] as i32], 2);
}
