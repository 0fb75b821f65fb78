//! OBJ meshes with MTL materials in the rasterizer and the ray tracer (lavapipe, validation on).

mod common;

use ashlar::raster::pass::RasterOptions;
use ashlar::scene::Scene;
use common::render_at_error as render;
use common::{scene_text_with, with_device};

/// A directory with two quads in one OBJ, one per MTL material (a red one and a textured one),
/// and a scene that draws it with and without its own material.
fn mtl_dir(tag: &str, mtl: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("ashlar-mtl-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let obj = "mtllib quads.mtl\n\
        v -2 -1 0\nv 0 -1 0\nv 0 1 0\nv -2 1 0\nv 0 -1 0\nv 2 -1 0\nv 2 1 0\nv 0 1 0\n\
        vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n\
        usemtl red\nf 1/1 2/2 3/3 4/4\nusemtl checker\nf 5/1 6/2 7/3 8/4\n";
    std::fs::write(dir.join("quads.obj"), obj).unwrap();
    std::fs::write(dir.join("quads.mtl"), mtl).unwrap();
    std::fs::copy(common::root().join("assets/textures/checker.png"), dir.join("checker.png")).unwrap();
    dir
}

/// The most the two methods' pictures of the quads may differ: measured 3.33 levels RMSE and
/// 1693 pixels (all on the checker's edges) on Mesa 22.3 and 25 alike, the margin for another
/// driver's filtering. The ray tracer in its default grey instead is an RMSE of over 50.
const RT_RMSE: f64 = 5.0;
const RT_DIFFER: usize = 2500;

const QUADS_MTL: &str =
    "newmtl red\nKa 1 0 0\nKd 0 0 0\nKs 0 0 0\n\nnewmtl checker\nKa 1 1 1\nKd 0 0 0\nmap_Kd checker.png\n";

fn mtl_scene(dir: &std::path::Path, material: &str) -> Scene {
    let text = scene_text_with("mtl_quads.toml", &[("material", material)]);
    Scene::parse(&text, "mtl test", ashlar::assets::Source::Dir(dir.to_path_buf())).unwrap()
}

#[test]
fn obj_mtl_materials_map_to_phong_parameters_and_textures() {
    let dir = mtl_dir("ok", QUADS_MTL);
    let img = render(&mtl_scene(&dir, ""), 128, 96, 0.5);
    let (left, right) = (img.get_pixel(40, 48), img.get_pixel(88, 48));
    assert_eq!(left.0, [255, 0, 0, 255], "Ka 1 0 0 under white ambient light");
    assert_ne!(right.0, left.0);
    // map_Kd: the right quad shows both colours of the checker texture.
    for c in [[214, 206, 190], [52, 60, 82]] {
        let near = |p: &image::Rgba<u8>| c.iter().zip(p.0).all(|(a, b)| (*a - b as i32).abs() <= 12);
        let n =
            (0..96).flat_map(|y| (70..110).map(move |x| (x, y))).filter(|&(x, y)| near(img.get_pixel(x, y))).count();
        assert!(n > 100, "map_Kd: only {n} pixels of {c:?}");
    }
    // With `material` given, the MTL is not used.
    let img = render(&mtl_scene(&dir, "material = \"grey\""), 128, 96, 0.5);
    assert_eq!(img.get_pixel(40, 48), img.get_pixel(88, 48));
}

/// The ray tracer draws an OBJ's MTL materials as the rasterizer does (one conversion,
/// src/scene/mtl.rs): each quad in its own material, the checker from map_Kd, and `material`
/// overriding the MTL. Ambient light only, so the two differ only where their sampling does (the
/// rasterizer filters the texture by its footprint, the ray tracer samples level 0, once at each
/// pixel's centre) and at the quads' edges.
#[test]
fn the_ray_tracer_draws_obj_mtl_materials_as_the_rasterizer_does() {
    let dir = mtl_dir("rt", QUADS_MTL);
    let (w, h) = (256, 192);
    let s = mtl_scene(&dir, "");
    let (raster, traced) = with_device(|d| {
        let options = RasterOptions { max_error_px: 0.5, ..Default::default() };
        (common::raster(d, &s, w, h, &options).unwrap(), common::trace(d, &s, w, h, &Default::default()).unwrap())
    });
    assert_eq!(traced.get_pixel(80, 96).0, [255, 0, 0, 255], "Ka 1 0 0 under white ambient light");
    let (rmse, differ) = (common::rmse(&raster, &traced), common::differing(&raster, &traced));
    eprintln!("raster against ray-traced: RMSE {rmse:.2} levels, {differ} pixels differ");
    assert!(rmse < RT_RMSE && differ < RT_DIFFER, "RMSE {rmse:.2}, {differ} pixels differ");
    // With `material` given, the MTL is not used.
    let plain = with_device(|d| common::trace(d, &mtl_scene(&dir, "material = \"grey\""), w, h, &Default::default()));
    let plain = plain.unwrap();
    assert_eq!(plain.get_pixel(80, 96), plain.get_pixel(176, 96));
}

#[test]
fn a_missing_mtl_is_an_error_naming_it() {
    let dir = mtl_dir("missing", QUADS_MTL);
    std::fs::remove_file(dir.join("quads.mtl")).unwrap();
    let s = mtl_scene(&dir, "");
    let err = with_device(|d| common::raster(d, &s, 32, 32, &RasterOptions::default()).unwrap_err().to_string());
    assert!(err.contains("quads.mtl"), "{err}");
}

/// An OBJ of `n` triangles, each with an MTL material of its own, in a fresh directory, and a
/// scene that draws it with its MTL materials.
fn many_materials(n: usize) -> Scene {
    let dir = common::scratch_dir(&format!("mtl-many-{n}"));
    let (mut obj, mut mtl) = (String::from("mtllib m.mtl\n"), String::new());
    for i in 0..n {
        let (x, y) = ((i % 100) as f32 * 0.02 - 1.0, (i / 100) as f32 * 0.02 - 1.0);
        obj += &format!("v {x} {y} 0\nv {} {y} 0\nv {x} {} 0\n", x + 0.02, y + 0.02);
        mtl += &format!("newmtl m{i}\nKa {} 0.5 0.5\n", (i % 10) as f32 / 10.0);
    }
    for i in 0..n {
        obj += &format!("usemtl m{i}\nf {} {} {}\n", 3 * i + 1, 3 * i + 2, 3 * i + 3);
    }
    std::fs::write(dir.join("m.obj"), obj).unwrap();
    std::fs::write(dir.join("m.mtl"), mtl).unwrap();
    let text =
        "[camera]\neye = [0.0, 0.0, 3.0]\nlook = [0.0, 0.0, 0.0]\n[[object]]\nshape = \"mesh\"\npath = \"m.obj\"\n";
    Scene::parse(text, "many materials", ashlar::assets::Source::Dir(dir)).unwrap()
}

/// An OBJ of 60 000 MTL materials, a face each, took 4 minutes to set up in the rasterizer: a
/// buffer pair, two staging buffers and two waited submissions per part, in an allocator whose
/// search grew with every allocation (quadratic: 15.9 s at 20 000). Linear now: ×4 the
/// materials is about ×4 the time (the quadratic setup made it ×11 between these two).
#[test]
fn many_mtl_materials_set_up_in_linear_time() {
    let (small, large) = (many_materials(5_000), many_materials(20_000));
    let time = |s: &Scene| {
        with_device(|d| {
            (0..2)
                .map(|_| {
                    let start = std::time::Instant::now();
                    common::raster(d, s, 32, 24, &RasterOptions::default()).unwrap();
                    start.elapsed()
                })
                .min()
                .unwrap()
        })
    };
    let (t_small, t_large) = (time(&small), time(&large));
    let ratio = t_large.as_secs_f64() / t_small.as_secs_f64();
    eprintln!("5k MTL materials: {t_small:?}, 20k: {t_large:?} (×{ratio:.1} for ×4 the input)");
    assert!(ratio < 8.0, "×{ratio:.1}");
}

/// An OBJ of `n` quads in a row, each with an MTL material whose map_Kd is a texture of one
/// colour of its own, under white ambient light; and the quads' colours.
fn textured_quads(n: usize) -> (Scene, Vec<[u8; 3]>) {
    let dir = common::scratch_dir(&format!("mtl-textures-{n}"));
    let (mut obj, mut mtl, mut colours) =
        (String::from("mtllib t.mtl\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"), String::new(), Vec::new());
    for i in 0..n {
        let x = i as f32 * 2.0 / n as f32 - 1.0;
        let x1 = x + 2.0 / n as f32;
        obj += &format!("v {x} -0.5 0\nv {x1} -0.5 0\nv {x1} 0.5 0\nv {x} 0.5 0\n");
        let c = [(37 * i % 256) as u8, (255 - 23 * i % 256) as u8, (91 * i % 256) as u8];
        image::RgbImage::from_pixel(2, 2, image::Rgb(c)).save(dir.join(format!("t{i}.png"))).unwrap();
        mtl += &format!("newmtl m{i}\nKa 1 1 1\nKd 0 0 0\nKs 0 0 0\nmap_Kd t{i}.png\n");
        colours.push(c);
    }
    for i in 0..n {
        let v = 4 * i + 1;
        obj += &format!("usemtl m{i}\nf {v}/1 {}/2 {}/3 {}/4\n", v + 1, v + 2, v + 3);
    }
    std::fs::write(dir.join("t.obj"), obj).unwrap();
    std::fs::write(dir.join("t.mtl"), mtl).unwrap();
    let text = "[camera]\neye = [0.0, 0.0, 2.0]\nlook = [0.0, 0.0, 0.0]\n[render]\nambient = [1.0, 1.0, 1.0]\n\
        [[object]]\nshape = \"mesh\"\npath = \"t.obj\"\n";
    (Scene::parse(text, "textured quads", ashlar::assets::Source::Dir(dir)).unwrap(), colours)
}

/// Every distinct texture the ray tracer takes (MAX_TEXTURES, 16) is sampled where its material
/// is, in both methods alike (each quad's centre, where both sample the texture's one colour);
/// one more is refused with the limit named, while the rasterizer still draws it.
#[test]
fn the_ray_tracer_samples_as_many_textures_as_the_array_holds_and_refuses_more() {
    let (s, colours) = textured_quads(16);
    let (w, h) = (256, 64);
    let (raster, traced) = with_device(|d| {
        (
            common::raster(d, &s, w, h, &RasterOptions::default()).unwrap(),
            common::trace(d, &s, w, h, &Default::default()).unwrap(),
        )
    });
    let centre_of = |i: usize| {
        // The quads span x in [-1, 1] at the look point; project each centre to a pixel.
        let ndc = ((i as f32 + 0.5) * 2.0 / 16.0 - 1.0)
            / (2.0 * (s.camera.fov_y.to_radians() as f32 / 2.0).tan() * w as f32 / h as f32);
        (((ndc + 1.0) * 0.5 * w as f32) as u32, h / 2)
    };
    for (i, c) in colours.iter().enumerate() {
        let (x, y) = centre_of(i);
        for (name, img) in [("raster", &raster), ("ray tracer", &traced)] {
            let p = img.get_pixel(x, y).0;
            assert!(
                c.iter().zip(p).all(|(a, b)| a.abs_diff(b) <= 1),
                "{name}: quad {i} at {x}: {p:?}, its texture is {c:?}"
            );
        }
    }
    let (s, _) = textured_quads(17);
    let e = with_device(|d| common::trace(d, &s, 64, 16, &Default::default()).unwrap_err().to_string());
    assert!(e.contains("at most 16 distinct textures"), "{e}");
    with_device(|d| common::raster(d, &s, 64, 16, &RasterOptions::default()).unwrap());
}
