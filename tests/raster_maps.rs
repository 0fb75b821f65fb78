//! Normal mapping with MikkTSpace tangents in the rasterizer (lavapipe, validation on).

mod common;

use ashlar::scene::Scene;
use common::{assert_gap, assert_golden, mean_flip, render_default, scratch_dir};
use glam::Vec3;

/// A normal as an RGB8 texel of a tangent-space normal map.
fn texel(n: Vec3) -> image::Rgba<u8> {
    let n = n.normalize();
    let e = |c: f32| ((c * 0.5 + 0.5) * 255.0).round() as u8;
    image::Rgba([e(n.x), e(n.y), e(n.z), 255])
}

/// A sphere and a plane under a directional light from `light_dir` (the direction it travels),
/// both with `material_keys` added to their material; files resolve from `dir`.
fn maps_scene(dir: &std::path::Path, material_keys: &str, light_dir: [f32; 3]) -> Scene {
    let light_dir = format!("{}, {}, {}", light_dir[0], light_dir[1], light_dir[2]);
    let toml = common::scene_text_with("maps.toml", &[("light_dir", &light_dir), ("material_keys", material_keys)]);
    Scene::parse(&toml, "(test scene)", ashlar::assets::Source::Dir(dir.to_path_buf())).unwrap()
}

/// A 4 × 4 grid of hemispherical bumps: the normal of a dome over each cell.
fn bumps_map(size: u32) -> image::RgbaImage {
    let cell = size as f32 / 4.0;
    image::RgbaImage::from_fn(size, size, |x, y| {
        let (u, v) = (((x as f32 + 0.5) % cell) / cell * 2.0 - 1.0, ((y as f32 + 0.5) % cell) / cell * 2.0 - 1.0);
        let r2 = u * u + v * v;
        if r2 >= 0.8 {
            texel(Vec3::Z)
        } else {
            // Image rows grow downwards; the map's green points up the image.
            texel(Vec3::new(u, -v, (1.0 - r2).sqrt()))
        }
    })
}

const LIGHT: [f32; 3] = [-0.5, -0.7, -0.4];

#[test]
fn flat_normal_map_matches_no_normal_map() {
    let dir = scratch_dir("maps-flat");
    image::RgbaImage::from_pixel(16, 16, image::Rgba([128, 128, 255, 255])).save(dir.join("flat.png")).unwrap();
    let plain = render_default(&maps_scene(&dir, "", LIGHT), 128, 96);
    let flat = render_default(&maps_scene(&dir, "normal_map = \"flat.png\"", LIGHT), 128, 96);
    let flip = mean_flip(&plain, &flat, None);
    eprintln!("flat normal map vs none: mean FLIP {flip:.5}");
    assert!(flip < 0.005, "mean FLIP {flip}");
}

#[test]
fn normal_map_tilts_follow_the_tangent_frame() {
    // Constant maps tilted along +u (red) and up the image (green, towards −v) on the plane,
    // whose u runs along +X and v along +Z: lit from +X, the +red tilt is brighter than −red;
    // lit from −Z, the +green tilt is brighter than −green.
    let dir = scratch_dir("maps-tilt");
    let maps = [
        ("px", Vec3::new(0.6, 0.0, 0.8)),
        ("nx", Vec3::new(-0.6, 0.0, 0.8)),
        ("pg", Vec3::new(0.0, 0.6, 0.8)),
        ("ng", Vec3::new(0.0, -0.6, 0.8)),
    ];
    for (name, n) in maps {
        image::RgbaImage::from_pixel(8, 8, texel(n)).save(dir.join(format!("{name}.png"))).unwrap();
    }
    // A pixel of the plane in front of the sphere (bottom middle of the image). Lit from −Z it
    // lies in the sphere's shadow, so shadow maps are off: the check is the tangent frame's.
    let no_shadows = ashlar::raster::pass::RasterOptions {
        shadow: ashlar::raster::shadow::ShadowOptions::off(),
        ..Default::default()
    };
    let at = |map: &str, light: [f32; 3]| {
        let s = maps_scene(&dir, &format!("normal_map = \"{map}.png\""), light);
        let img = common::with_device(|d| common::raster(d, &s, 128, 96, &no_shadows).unwrap());
        let p = img.get_pixel(64, 78);
        p[0] as i32 + p[1] as i32 + p[2] as i32
    };
    let from_px = [-1.0, -0.4, 0.0];
    let from_nz = [0.0, -0.4, 1.0];
    let (px, nx) = (at("px", from_px), at("nx", from_px));
    let (pg, ng) = (at("pg", from_nz), at("ng", from_nz));
    eprintln!("lit from +X: +red {px}, −red {nx}; lit from −Z: +green {pg}, −green {ng}");
    assert!(px > nx + 60, "+u tilt faces a light from +X: {px} vs {nx}");
    assert!(pg > ng + 60, "+green tilt faces a light from −Z: {pg} vs {ng}");
}

#[test]
fn normal_map_golden() {
    let dir = scratch_dir("maps-golden");
    bumps_map(128).save(dir.join("bumps.png")).unwrap();
    let img = render_default(&maps_scene(&dir, "normal_map = \"bumps.png\"\nuv_scale = [2.0, 2.0]", LIGHT), 160, 120);
    assert_golden("normal-map", &img);
    let flat = render_default(&maps_scene(&dir, "uv_scale = [2.0, 2.0]", LIGHT), 160, 120);
    assert_gap("normal-mapped vs flat", &img, &flat, &["normal-map"]);
}

#[test]
fn normal_map_with_bump_is_refused() {
    let dir = scratch_dir("maps-both");
    let toml = "[camera]\neye = [0.0, 0.0, 1.0]\nlook = [0.0, 0.0, 0.0]\n[[material]]\nname = \"m\"\nnormal_map = \"a.png\"\nbump = \"b.png\"\n";
    let e = Scene::parse(toml, "(test scene)", ashlar::assets::Source::Dir(dir)).unwrap_err().to_string();
    assert!(e.contains("normal_map"), "{e}");
}

// ---- Texture atlas ----

/// Four 64 × 64 tiles of clashing colours, each with detail up to its edges, so that any
/// bleeding between neighbours in the atlas shows.
fn atlas_tiles() -> Vec<image::RgbaImage> {
    let colours = [[220u8, 30, 30], [30, 200, 40], [40, 60, 230], [240, 230, 40]];
    colours
        .iter()
        .enumerate()
        .map(|(i, c)| {
            image::RgbaImage::from_fn(64, 64, |x, y| {
                let on = match i {
                    0 => (x / 8 + y / 8) % 2 == 0,
                    1 => (x / 4) % 2 == 0,
                    2 => (y / 4) % 2 == 0,
                    _ => (x + y) / 8 % 2 == 0,
                };
                if on {
                    image::Rgba([c[0], c[1], c[2], 255])
                } else {
                    image::Rgba([c[0] / 4, c[1] / 4, c[2] / 4, 255])
                }
            })
        })
        .collect()
}

/// The shipped atlas (assets/textures/atlas.png): the four tiles in 2 × 2 cells of 80 × 80 with
/// 8-texel gutters replicated from the tile edges. `ASHLAR_BLESS=1` rewrites it.
fn shipped_atlas() -> (image::RgbaImage, Vec<[f32; 4]>) {
    ashlar::gpu::texture::atlas(&atlas_tiles(), 2, 8)
}

#[test]
fn shipped_atlas_is_the_generated_one() {
    let (img, rects) = shipped_atlas();
    assert_eq!(img.dimensions(), (160, 160));
    assert_eq!(rects[0], [0.05, 0.05, 0.45, 0.45]);
    assert_eq!(rects[3], [0.55, 0.55, 0.95, 0.95]);
    // The gutter replicates the tile's edge texels.
    assert_eq!(img.get_pixel(0, 0), atlas_tiles()[0].get_pixel(0, 0));
    assert_eq!(img.get_pixel(79, 20), atlas_tiles()[0].get_pixel(63, 12));
    let path = common::root().join("assets/textures/atlas.png");
    if std::env::var_os("ASHLAR_BLESS").is_some() {
        img.save(&path).unwrap();
    }
    let shipped = image::open(&path).expect("assets/textures/atlas.png").to_rgba8();
    assert!(shipped == img, "assets/textures/atlas.png differs from texture::atlas of the tiles");
}

/// Four quads side by side, each showing one tile with trilinear filtering, from `eye`: through
/// the atlas (uv_rect) or through the tile's own texture (clamped at its edges, as the gutter is).
fn tiles_scene(dir: &std::path::Path, atlas: Option<(&str, &[[f32; 4]])>, eye: [f32; 3]) -> Scene {
    let rects = shipped_atlas().1;
    let mut toml = format!(
        "[camera]\neye = [{}, {}, {}]\nlook = [0.0, 0.0, 0.0]\nfov_y = 45.0\n[render]\nbackground = [0.5, 0.5, 0.5]\n",
        eye[0], eye[1], eye[2]
    );
    for i in 0..rects.len() {
        let texture = if let Some((file, rects)) = atlas {
            let r = rects[i];
            format!("texture = \"{file}\"\nuv_rect = [{}, {}, {}, {}]", r[0], r[1], r[2], r[3])
        } else {
            format!("texture = \"tile{i}.png\"\nwrap = \"clamp\"")
        };
        toml += &format!("[[material]]\nname = \"t{i}\"\nambient = [1.0, 1.0, 1.0]\ndiffuse = [0.0, 0.0, 0.0]\nfilter = \"trilinear\"\n{texture}\n");
        toml += &format!(
            "[[object]]\nshape = \"plane\"\nmaterial = \"t{i}\"\ntranslate = [{}, 0.0, 0.0]\n",
            -3.0 + 2.0 * i as f32
        );
    }
    Scene::parse(&toml, "(test scene)", ashlar::assets::Source::Dir(dir.to_path_buf())).unwrap()
}

#[test]
fn atlas_tiles_do_not_bleed_under_trilinear_filtering() {
    let dir = scratch_dir("maps-atlas");
    let (img, rects) = shipped_atlas();
    img.save(dir.join("atlas.png")).unwrap();
    // The control: the same tiles packed without gutters, which bleed.
    let (bare, bare_rects) = ashlar::gpu::texture::atlas(&atlas_tiles(), 2, 0);
    bare.save(dir.join("bare.png")).unwrap();
    for (i, t) in atlas_tiles().iter().enumerate() {
        t.save(dir.join(format!("tile{i}.png"))).unwrap();
    }
    // Two distances, the quads seen obliquely so several mip levels mix. Measured on lavapipe:
    // with the gutters, worst channel difference 14 (near) and 12 (far), mean FLIP 0.0011 and
    // 0.0005 (mip levels of a 160² atlas and of a 64² tile are not filtered from identical
    // texel blocks below level 3); packed without gutters, 46 and 47, which the bound catches.
    for (eye, name) in [([0.0, 3.0, 6.0], "near"), ([0.0, 4.0, 10.0], "far")] {
        let a = render_default(&tiles_scene(&dir, Some(("atlas.png", &rects)), eye), 192, 64);
        let b = render_default(&tiles_scene(&dir, None, eye), 192, 64);
        let c = render_default(&tiles_scene(&dir, Some(("bare.png", &bare_rects)), eye), 192, 64);
        let worst_of = |a: &image::RgbaImage| {
            a.pixels()
                .zip(b.pixels())
                .map(|(p, q)| (0..3).map(|c| (p[c] as i32 - q[c] as i32).abs()).max().unwrap())
                .max()
                .unwrap()
        };
        let (flip, worst) = (mean_flip(&b, &a, None), worst_of(&a));
        let (bare_flip, bare_worst) = (mean_flip(&b, &c, None), worst_of(&c));
        eprintln!(
            "{name}: atlas vs separate tiles: mean FLIP {flip:.5}, worst channel difference {worst}; without gutters {bare_flip:.5}, {bare_worst}"
        );
        assert!(flip < 0.01, "{name}: mean FLIP {flip}");
        assert!(worst <= 20, "{name}: worst channel difference {worst}");
        assert!(bare_worst > 30, "{name}: the control without gutters should bleed: {bare_worst}");
    }
}

#[test]
fn bad_uv_rect_is_refused() {
    for rect in ["[0.5, 0.0, 0.5, 1.0]", "[0.0, 0.0, 1.5, 1.0]", "[-0.1, 0.0, 0.5, 0.5]", "[0.0, 0.6, 1.0, 0.2]"] {
        let toml = format!(
            "[camera]\neye = [0.0, 0.0, 1.0]\nlook = [0.0, 0.0, 0.0]\n[[material]]\nname = \"m\"\nuv_rect = {rect}\n"
        );
        let e = Scene::parse(&toml, "(test scene)", ashlar::assets::Source::Embedded).unwrap_err().to_string();
        assert!(e.contains("uv_rect") && e.contains(":4:"), "{rect}: {e}");
    }
}
