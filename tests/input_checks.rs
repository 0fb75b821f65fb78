//! The checks on hostile input, at the library level: which errors count as the user's (exit 1)
//! and which as ours (2), all-or-nothing output files, texture limits and the memory budget,
//! the whole-scene triangle budget, the linear-time parse of many materials, and the OBJ/MTL
//! refusals and normal repairs. tests/hostile_input.rs checks the same through the binary.

mod common;

use std::time::{Duration, Instant};

use ashlar::error::{exit_status, UserError};
use ashlar::limits::{ImageUse, TextureBudget};
use ashlar::raster::tessellate::{self, ViewBound};
use ashlar::scene::{Scene, Shape};
use glam::{Mat4, Vec3};
use proptest::prelude::*;

fn parse(toml: &str) -> Result<Scene, String> {
    Scene::parse(toml, "(test scene)", ashlar::assets::Source::Dir(common::root().join("assets/scenes")))
        .map_err(|e| e.to_string())
}

// ---- Exit status ----

#[test]
fn a_user_error_anywhere_in_the_chain_exits_1_and_anything_else_2() {
    let user: anyhow::Error = UserError::Message("scene.toml:3: bad".into()).into();
    assert_eq!(exit_status(&user), 1);
    assert_eq!(exit_status(&user.context("rendering")), 1, "context on top of a user error");
    let vk: anyhow::Error =
        ashlar::vk::VkError { call: "vkCreateImage", result: ashlar::vk::types::Result::ERROR_OUT_OF_DEVICE_MEMORY }
            .into();
    assert_eq!(exit_status(&vk), 2);
    assert_eq!(exit_status(&vk.context("uploading textures")), 2);
    assert_eq!(exit_status(&anyhow::anyhow!("a bug")), 2);
}

// ---- Output files ----

fn leftovers(dir: &std::path::Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("ashlar-"))
        .collect()
}

#[test]
fn a_target_of_any_valid_name_length_is_written() {
    // 244 to 255 bytes are valid names; the temporary beside them was longer than a name may be.
    let dir = common::scratch_dir("long-names");
    for len in [244, 250, 255] {
        let target = dir.join(format!("{}.png", "a".repeat(len - 4)));
        ashlar::app::output::write_file(&target, |w| std::io::Write::write_all(w, b"x").map_err(|e| e.to_string()))
            .unwrap_or_else(|e| panic!("{len} bytes: {e}"));
        assert_eq!(std::fs::read(&target).unwrap(), b"x");
        std::fs::remove_file(&target).unwrap();
    }
    assert_eq!(leftovers(&dir), Vec::<String>::new());
}

#[test]
fn a_write_that_fails_midway_leaves_the_old_file_and_no_temporary() {
    let dir = common::scratch_dir("write-fails");
    let target = dir.join("out.png");
    std::fs::write(&target, b"the old picture").unwrap();
    // As a full disk does: some bytes go out, then a write fails.
    let e = ashlar::app::output::write_file(&target, |w| {
        std::io::Write::write_all(w, &[7u8; 100_000]).unwrap();
        Err("No space left on device (os error 28)".into())
    })
    .unwrap_err()
    .to_string();
    assert!(e.contains("out.png") && e.contains("No space left"), "{e}");
    assert_eq!(std::fs::read(&target).unwrap(), b"the old picture");
    assert_eq!(leftovers(&dir), Vec::<String>::new());
    // A panic inside the writer cleans up too.
    let panicked = std::panic::catch_unwind(|| ashlar::app::output::write_file(&target, |_| panic!("encoder bug")));
    assert!(panicked.is_err());
    assert_eq!(leftovers(&dir), Vec::<String>::new());
    // And a write that succeeds replaces the file, through a symbolic link the file it names.
    let link = dir.join("link.png");
    let _ = std::fs::remove_file(&link);
    std::os::unix::fs::symlink(&target, &link).unwrap();
    ashlar::app::output::write_file(&link, |w| std::io::Write::write_all(w, b"new").map_err(|e| e.to_string()))
        .unwrap();
    assert_eq!(std::fs::read(&target).unwrap(), b"new");
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "the link is still a link");
    assert_eq!(leftovers(&dir), Vec::<String>::new());
}

#[test]
fn dev_full_is_written_in_place_and_its_error_reported() {
    let e = ashlar::app::output::write_file(std::path::Path::new("/dev/full"), |w| {
        std::io::Write::write_all(w, &[0u8; 65536]).map_err(|e| e.to_string())
    })
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("/dev/full: cannot write") && e.contains("No space left"), "{e}");
    use std::os::unix::fs::FileTypeExt;
    assert!(std::fs::metadata("/dev/full").unwrap().file_type().is_char_device(), "/dev/full was replaced");
    assert_eq!(leftovers(std::path::Path::new("/dev")), Vec::<String>::new());
}

// ---- Reading files ----

#[test]
fn what_is_not_a_regular_file_or_is_too_big_is_refused_before_it_is_read() {
    use ashlar::limits::{read_file, FileKind, MAX_SCENE_BYTES};
    let e = read_file(std::path::Path::new("/dev/zero"), FileKind::Mesh).unwrap_err().to_string();
    assert_eq!(e, "/dev/zero: cannot read mesh: a character device, not a regular file");
    let e = read_file(std::path::Path::new("/tmp"), FileKind::Image).unwrap_err().to_string();
    assert!(e.contains("a directory"), "{e}");
    let dir = common::scratch_dir("too-big");
    let big = dir.join("big.toml");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len(MAX_SCENE_BYTES + 1).unwrap(); // sparse: nothing is written
    let e = read_file(&big, FileKind::Scene).unwrap_err().to_string();
    assert!(
        e.ends_with(
            "big.toml: the scene file is 16.0 MiB (16777217 bytes), more than the limit of 16.0 MiB (16777216 bytes)"
        ),
        "{e}"
    );
    f.set_len(MAX_SCENE_BYTES).unwrap();
    assert_eq!(read_file(&big, FileKind::Scene).unwrap().len() as u64, MAX_SCENE_BYTES);
}

// ---- Textures ----

fn png(w: u32, h: u32) -> Vec<u8> {
    let mut out = std::io::Cursor::new(Vec::new());
    image::RgbaImage::new(w, h).write_to(&mut out, image::ImageFormat::Png).unwrap();
    out.into_inner()
}

#[test]
fn textures_are_checked_against_the_dimension_limits_and_the_budget_before_decoding() {
    let mut budget = TextureBudget::new(16, 8, 20 * 20 * 4 + 100);
    let e =
        ashlar::gpu::texture::decode(&png(17, 4), "wide.png", &mut budget, ImageUse::Texture).unwrap_err().to_string();
    assert_eq!(e, "wide.png: the image is 17×4, larger than the device's maxImageDimension2D of 16");
    let e =
        ashlar::gpu::texture::decode(&png(9, 9), "face.png", &mut budget, ImageUse::CubeFace).unwrap_err().to_string();
    assert_eq!(e, "face.png: the image is 9×9, larger than the device's maxImageDimensionCube of 8");
    assert_eq!(budget.left, budget.total, "refusals charge nothing");
    // An equirectangular image is resampled on the CPU: only memory limits it.
    let img = ashlar::gpu::texture::decode(&png(20, 20), "sky.png", &mut budget, ImageUse::Equirect).unwrap();
    assert_eq!(img.dimensions(), (20, 20));
    assert_eq!(budget.left, 100);
    let e =
        ashlar::gpu::texture::decode(&png(8, 8), "more.png", &mut budget, ImageUse::Texture).unwrap_err().to_string();
    assert!(e.starts_with("more.png: the image is 8×8 (256 bytes decoded), more than the 100 bytes left"), "{e}");
    assert!(e.contains("(1.6 KiB used by its other images)"), "{e}");
}

#[test]
fn a_texture_budget_follows_the_device() {
    common::with_device(|d| {
        let b = TextureBudget::for_device(d);
        assert_eq!(b.max_2d, d.properties.limits.max_image_dimension2_d);
        assert_eq!(b.max_cube, d.properties.limits.max_image_dimension_cube);
        assert!(b.total > 0 && b.total <= ashlar::limits::MAX_TEXTURE_BYTES);
    });
}

// ---- The triangle budget ----

fn spheres(n: usize) -> Vec<(Shape, Mat4)> {
    (0..n)
        .map(|i| {
            (
                Shape::Sphere,
                Mat4::from_translation(Vec3::new((i % 50) as f32 - 25.0, (i / 50) as f32 - 20.0, 0.0))
                    * Mat4::from_scale(Vec3::splat(0.4)),
            )
        })
        .collect()
}

#[test]
fn a_too_fine_error_bound_is_coarsened_to_the_triangle_budget_at_once() {
    let camera = ashlar::geometry::camera::Camera {
        eye: glam::DVec3::new(0.0, 0.0, 60.0),
        look: glam::DVec3::ZERO,
        up: glam::DVec3::Y,
        fov_y: 45.0,
        near: 0.1,
        far: 1000.0,
    };
    let view = ViewBound::new(&camera, 480, 1e-9);
    let owned = spheres(2000);
    let shapes: Vec<(&Shape, Mat4)> = owned.iter().map(|(s, m)| (s, *m)).collect();
    let count = |v: &ViewBound| shapes.iter().map(|(s, m)| tessellate::triangle_count(s, m, v)).sum::<u64>();
    // Every sphere at the most chords: 2000 × 512 × 256 × 2.
    assert_eq!(count(&view), 2000 * 262_144);
    let start = Instant::now();
    let fitted = tessellate::fit_budget(&shapes, 0, &view, 10_000_000).unwrap();
    assert!(start.elapsed() < Duration::from_secs(2), "took {:?}", start.elapsed());
    assert!(fitted.max_error_px > view.max_error_px);
    assert!(count(&fitted) <= 10_000_000);
    // The smallest bound that fits, to the three digits it is rounded up to.
    let finer = ViewBound { max_error_px: fitted.max_error_px * 0.99, ..fitted };
    assert!(count(&finer) > 10_000_000, "{} px would have fitted too", finer.max_error_px);
    // A bound that fits is left alone; meshes alone over the budget, or too many shapes, stop.
    let coarse = ViewBound::new(&camera, 480, 0.5);
    assert_eq!(tessellate::fit_budget(&shapes, 0, &coarse, 10_000_000).unwrap().max_error_px, 0.5);
    let e = tessellate::fit_budget(&shapes, 10_000_001, &view, 10_000_000).unwrap_err();
    assert!(e.contains("meshes draw 10000001 triangles"), "{e}");
    let e = tessellate::fit_budget(&shapes, 0, &view, 1000).unwrap_err();
    assert!(e.contains("at least 32000 triangles"), "{e}");
}

fn any_shape() -> impl Strategy<Value = Shape> {
    prop_oneof![
        Just(Shape::Sphere),
        Just(Shape::Plane),
        Just(Shape::Cube),
        Just(Shape::Disc),
        any::<bool>().prop_map(|caps| Shape::Cylinder { caps }),
        any::<bool>().prop_map(|caps| Shape::Cone { caps }),
        (0.2..3.0f32, 0.01..0.5f32).prop_map(|(major, minor)| Shape::Torus { major, minor }),
        (3..9usize).prop_map(|n| Shape::Polygon {
            vertices: (0..n)
                .map(|i| {
                    let a = i as f32 / n as f32 * std::f32::consts::TAU;
                    Vec3::new(a.cos(), 0.0, -a.sin())
                })
                .collect()
        }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() })]
    /// The budget counts what the tessellator makes, for every shape and any error bound.
    #[test]
    fn the_triangle_count_is_what_the_tessellator_makes(shape in any_shape(), distance in 1.5..200.0f64, error in 1e-4..10.0f32) {
        let camera = ashlar::geometry::camera::Camera { eye: glam::DVec3::new(0.0, 0.0, distance), look: glam::DVec3::ZERO, up: glam::DVec3::Y, fov_y: 45.0, near: 0.1, far: 1000.0 };
        let view = ViewBound::new(&camera, 480, error);
        let (_, mesh) = tessellate::shape_mesh(&shape, &Mat4::IDENTITY, &view).unwrap().unwrap();
        prop_assert_eq!(tessellate::triangle_count(&shape, &Mat4::IDENTITY, &view), mesh.triangle_count() as u64);
    }
}

// ---- The scene parser ----

#[test]
fn many_materials_parse_in_linear_time() {
    let scene = |n: usize| {
        let mut s = String::from("[camera]\neye = [0.0, 0.0, 4.0]\nlook = [0.0, 0.0, 0.0]\n");
        for i in 0..n {
            s += &format!("[[material]]\nname = \"m{i}\"\n");
        }
        // Objects name materials, and some take the default one.
        for i in 0..n {
            s += &format!(
                "[[object]]\nshape = \"cube\"\n{}",
                if i % 2 == 0 { format!("material = \"m{i}\"\n") } else { String::new() }
            );
        }
        s
    };
    let time = |text: &str| {
        (0..3)
            .map(|_| {
                let start = Instant::now();
                parse(text).unwrap();
                start.elapsed()
            })
            .min()
            .unwrap()
    };
    let (small, large) = (scene(15_000), scene(60_000));
    let (t_small, t_large) = (time(&small), time(&large));
    let ratio = t_large.as_secs_f64() / t_small.as_secs_f64();
    eprintln!("15k materials: {t_small:?}, 60k: {t_large:?} (×{ratio:.1} for ×4 the input)");
    // Linear is ×4; the name search per material and per object made it ×16 and more.
    assert!(ratio < 8.0, "×{ratio:.1}");
}

const CAMERA: &str = "[camera]\neye = [0.0, 0.0, 4.0]\nlook = [0.0, 0.0, 0.0]\n";

#[test]
fn a_zero_up_is_refused() {
    let e = parse(&format!("{CAMERA}up = [0.0, 0.0, 0.0]\n")).unwrap_err();
    assert_eq!(e, "(test scene):4:6: [camera] up must not be zero");
    let e = parse(&format!("{CAMERA}up = [0.0, 0.0, 1.0]\n")).unwrap_err();
    assert!(e.contains("up must not be parallel"), "{e}");
}

#[test]
fn non_finite_numbers_are_refused_with_their_key_and_line() {
    // Each passed every check and drew a wrong picture with exit 0.
    for (extra, line, key) in [
        ("shutter = [0.0, inf]\n", 4, "`shutter` = inf"),
        ("[[object]]\nshape = \"torus\"\nminor_radius = inf\n", 6, "`minor_radius` = inf"),
        (
            "[[light]]\nkind = \"area\"\nshape = \"rectangle\"\nposition = [0.0, 1.0, 0.0]\nsize = [inf, 1.0]\n",
            8,
            "`size` = inf",
        ),
        ("[[material]]\nname = \"m\"\ntexture = \"t.png\"\nuv_scale = [nan, 1.0]\n", 7, "`uv_scale` = nan"),
        (
            "[[object]]\nshape = \"polygon\"\nvertices = [[0.0, 0.0, 0.0], [1.0, nan, 0.0], [0.0, 1.0, 0.0]]\n",
            6,
            "`vertices` = nan",
        ),
        ("[[light]]\nkind = \"point\"\nposition = [0.0, -inf, 0.0]\n", 6, "`position` = -inf"),
    ] {
        let e = parse(&format!("{CAMERA}{extra}")).unwrap_err();
        assert!(e.starts_with(&format!("(test scene):{line}:")), "{extra}: {e}");
        assert!(e.ends_with(&format!("{key}: every number of a scene must be finite")), "{extra}: {e}");
    }
}

#[test]
fn camera_and_render_errors_name_their_line_and_key() {
    let e = parse(&format!("{CAMERA}fov_y = 200.0\n")).unwrap_err();
    assert_eq!(e, "(test scene):4:9: [camera] fov_y must be between 0 and 180 degrees");
    let e = parse(&format!("{CAMERA}shutter = [1.0, 0.0]\n")).unwrap_err();
    assert_eq!(e, "(test scene):4:11: [camera] shutter must be [open, close] with open ≤ close");
    let e = parse(&format!("{CAMERA}[render]\nambient = [0.1, 0.1, 0.1]\nheight = 0\n")).unwrap_err();
    assert!(e.starts_with("(test scene):6:10: [render] width and height must be"), "{e}");
    let e = parse(&format!("{CAMERA}[render]\nbackground = [0.0, -1.0, 0.0]\n")).unwrap_err();
    assert_eq!(e, "(test scene):5:14: [render] background must not be negative");
}

#[test]
fn far_follows_near_unless_given_and_near_has_an_honest_lower_bound() {
    // Large, far-away objects: a near plane past 1000 needs no far plane under reverse-Z, and
    // the standard projection's default far follows it.
    let s = parse("[camera]\neye = [0.0, 0.0, 4000.0]\nlook = [0.0, 0.0, 0.0]\nnear = 1500.0\n").unwrap();
    assert_eq!((s.camera.near, s.camera.far), (1500.0, 1.5e7));
    let e = parse(&format!("{CAMERA}near = 1500.0\nfar = 1000.0\n")).unwrap_err();
    assert_eq!(e, "(test scene):5:7: [camera] far must be beyond near");
    // The depth buffer holds near / distance: a near plane below the smallest normal 32-bit
    // float flushes to the background's depth (the raster image was empty).
    let e = parse(&format!("{CAMERA}near = 1e-38\n")).unwrap_err();
    assert!(e.starts_with("(test scene):4:8: [camera] near must be at least 1.1754944e-38"), "{e}");
    assert!(parse(&format!("{CAMERA}near = 1e-37\n")).is_ok());
}

#[test]
fn numbers_beyond_32_bit_floats_are_called_out_of_range_with_their_line() {
    let e = parse(&format!("{CAMERA}[[object]]\nshape = \"cube\"\ntranslate = [1e308, 0.0, 0.0]\n")).unwrap_err();
    assert_eq!(e, "(test scene):6:14: `translate` = 1e308 is out of range: scene numbers are 32-bit floats, at most ±3.4028235e38");
    let e = parse(&format!("{CAMERA}[[light]]\nkind = \"point\"\nposition = [0.0, 1.0, 0.0]\nintensity = -1e300\n"))
        .unwrap_err();
    assert!(e.starts_with("(test scene):7:13: `intensity` = -1e300 is out of range"), "{e}");
    // Within range but overflowing once multiplied: said as such.
    let e = parse(&format!(
        "{CAMERA}[[light]]\nkind = \"point\"\nposition = [0.0, 1.0, 0.0]\ncolor = [4.0, 1.0, 1.0]\nintensity = 3e38\n"
    ))
    .unwrap_err();
    assert!(e.contains("color × intensity overflows 32-bit floats"), "{e}");
    // Real infinities are still "not finite".
    let e = parse(&format!("{CAMERA}[[object]]\nshape = \"cube\"\ntranslate = [inf, 0.0, 0.0]\n")).unwrap_err();
    assert!(e.contains("must be finite"), "{e}");
}

#[test]
fn a_polygon_of_too_many_corners_is_refused() {
    let n = ashlar::limits::MAX_POLYGON_VERTICES + 1;
    let corners: Vec<String> = (0..n)
        .map(|i| {
            let a = i as f64 / n as f64 * std::f64::consts::TAU;
            format!("[{}, 0.0, {}]", a.cos(), -a.sin())
        })
        .collect();
    let e =
        parse(&format!("{CAMERA}[[object]]\nshape = \"polygon\"\nvertices = [{}]\n", corners.join(", "))).unwrap_err();
    assert!(e.ends_with(&format!("a polygon takes at most {} vertices, got {n}", n - 1)), "{e}");
}

#[test]
fn a_value_missing_at_the_end_of_a_cut_off_file_says_so() {
    let e = parse(&format!("{CAMERA}[[object]]\nshape =")).unwrap_err();
    assert_eq!(e, "(test scene):5:8: invalid TOML: a value is missing here");
}

// ---- OBJ and MTL ----

/// `files` written into a fresh directory; the OBJ loaded from there.
fn load_obj(name: &str, files: &[(&str, &str)]) -> Result<ashlar::geometry::obj::ObjFile, String> {
    let dir = common::scratch_dir(name);
    for (f, text) in files {
        std::fs::write(dir.join(f), text).unwrap();
    }
    ashlar::geometry::obj::load_obj_parts(&ashlar::assets::Source::Dir(dir), "m.obj", true).map_err(|e| e.to_string())
}

const QUAD: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";

#[test]
fn a_face_of_one_or_two_corners_is_refused_with_its_line() {
    for (face, n) in [("f 1 2", 2), ("f 3", 1), ("f", 0)] {
        let e = load_obj("short-face", &[("m.obj", &format!("{QUAD}f 1 2 3\n{face}\n"))]).err().unwrap();
        assert!(e.ends_with(&format!("m.obj:6: a face needs at least 3 corners, this one has {n}")), "{e}");
    }
    // A polyline is not a face: it is left out, not made a triangle.
    let file = load_obj("polyline", &[("m.obj", &format!("{QUAD}f 1 2 3\nl 1 2 3 4\n"))]).unwrap();
    assert_eq!(file.merged().triangle_count(), 1);
}

#[test]
fn face_indices_out_of_range_are_refused_with_their_line() {
    for (face, says) in [
        ("f 1 2 0", "face vertex index 0 (OBJ indices start at 1)"),
        ("f 1 2 5", "face vertex index 5 is out of range: the file has 4 vertices"),
        ("f 1 2 -5", "face vertex index -5 is out of range: 4 vertices come before it"),
        (
            "f 1 2 -9223372036854775808",
            "face vertex index -9223372036854775808 is out of range: 4 vertices come before it",
        ),
        (
            "f 1/1 2/1 3/9223372036854775807",
            "face texture coordinate index 9223372036854775807 is out of range: the file has 1 texture coordinates",
        ),
        (
            "f 1//1 2//1 3//4611686018427387904",
            "face normal index 4611686018427387904 is out of range: the file has 1 normals",
        ),
    ] {
        let e = load_obj("bad-index", &[("m.obj", &format!("{QUAD}vt 0 0\nvn 0 0 1\n{face}\n"))]).err().unwrap();
        assert!(e.ends_with(&format!("m.obj:7: {says}")), "{face}: {e}");
    }
}

#[test]
fn an_mtl_colour_of_two_numbers_is_refused_and_one_is_grey() {
    let obj = format!("mtllib m.mtl\n{QUAD}usemtl a\nf 1 2 3\n");
    let e = load_obj("short-kd", &[("m.obj", &obj), ("m.mtl", "newmtl a\nKd 0.5 0.5\n")]).err().unwrap();
    assert!(e.contains("m.mtl:2: Kd takes one number (grey) or three (r g b), got 2"), "{e}");
    assert!(
        e.starts_with(&format!("{}", common::scratch_dir("short-kd").join("m.mtl").display())),
        "the MTL's error names it first: {e}"
    );
    let grey = load_obj("grey-kd", &[("m.obj", &obj), ("m.mtl", "newmtl a\nKd 0.5\n")]).unwrap();
    assert_eq!(grey.materials[0].phong.diffuse, Some([0.5; 3]));
}

#[test]
fn a_zero_or_non_finite_normal_becomes_the_face_normal() {
    // Two triangles share vertex 1, whose normal is zero; vertex 3's is NaN. The faces point
    // different ways, so the shared corner must be split to take each face's normal.
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 0\nvn 0 0 1\nvn nan 0 0\n\
               f 1//1 2//2 3//3\nf 1//1 4//2 2//2\n";
    let mesh = load_obj("zero-normal", &[("m.obj", obj)]).unwrap().merged();
    assert_eq!(mesh.triangle_count(), 2);
    for (t, want) in mesh.indices.chunks_exact(3).zip([Vec3::Z, Vec3::Y]) {
        let n = |i: u32| Vec3::from(mesh.vertices[i as usize].normal);
        assert_eq!(n(t[0]), want, "the shared corner takes its own face's normal");
        assert!(n(t[1]).is_finite() && n(t[2]).is_finite());
    }
    let n2 = Vec3::from(mesh.vertices[mesh.indices[2] as usize].normal);
    assert_eq!(n2, Vec3::Z, "the NaN normal becomes the face normal");
    // Given normals stay as given.
    assert_eq!(Vec3::from(mesh.vertices[mesh.indices[1] as usize].normal), Vec3::Z);
}

#[test]
fn tangents_of_a_mesh_whose_faces_all_repeat_a_corner_are_refused_not_a_crash() {
    // Found by the fuzzer: mikktspace 0.3 underflows when every triangle is degenerate.
    let mesh =
        load_obj("degenerate", &[("m.obj", &format!("{QUAD}vt 0 0\nvt 1 1\nf 1/1 1/1 2/2\nf 3/2 4/1 3/2\n"))]).unwrap();
    let mut mesh = mesh.merged();
    assert!(!mesh.generate_tangents());
    // One triangle with three distinct corners is enough.
    let mut mesh =
        load_obj("one-good", &[("m.obj", &format!("{QUAD}vt 0 0\nvt 1 0\nvt 1 1\nf 1/1 1/1 2/2\nf 1/1 2/2 3/3\n"))])
            .unwrap()
            .merged();
    assert!(mesh.generate_tangents());
}
