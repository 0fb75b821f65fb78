//! Hostile and unbounded input through the `ashlar` binary (validation forced on, so a Vulkan
//! error would show as exit 3): output files that cannot be written, devices and oversized files
//! as input, textures beyond the device's limits, error bounds that ask for billions of
//! triangles, and scenes that used to render a wrong picture with exit 0. Each must end at once
//! in exit 1 with one line naming the file, or succeed; none may hang or panic.

mod common;
#[path = "fuzz_support/mod.rs"]
mod fuzz_support;

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::{scratch_dir, stderr};

/// `ashlar ARGS` as common::ashlar runs it, killed (and the test failed) after `limit`.
fn ashlar_within(args: &[&str], limit: Duration) -> Output {
    common::quiet_loader();
    let mut child = Command::new(env!("CARGO_BIN_EXE_ashlar"))
        .args(args)
        .env("ASHLAR_VALIDATION", "1")
        .env("ASHLAR_CACHE_DIR", std::env::temp_dir().join("ashlar-test-cache"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("running ashlar");
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            let out = child.wait_with_output().unwrap();
            panic!("{args:?} did not finish in {limit:?}\n{}", stderr(&out));
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    child.wait_with_output().unwrap()
}

/// Exit 1, no panic, and the first message line contains every one of `needles`.
fn assert_refused(o: &Output, needles: &[&str]) -> String {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(1), "status {:?}\n{err}", o.status);
    assert!(!err.contains("panicked"), "{err}");
    let line = err
        .lines()
        .find(|l| l.starts_with("ashlar: ") || l.starts_with("error: "))
        .unwrap_or_else(|| panic!("no message:\n{err}"))
        .to_string();
    for n in needles {
        assert!(line.contains(n), "{line:?} does not say {n:?}");
    }
    line
}

fn write(dir: &Path, name: &str, bytes: impl AsRef<[u8]>) -> String {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p.display().to_string()
}

const MINUTE: Duration = Duration::from_secs(60);
const SMALL: [&str; 4] = ["--width", "32", "--height", "24"];

fn render(scene: &str, extra: &[&str], out: &Path) -> Output {
    let out = out.display().to_string();
    let mut args = vec!["render", scene, "-o", &out];
    args.extend_from_slice(&SMALL);
    args.extend_from_slice(extra);
    ashlar_within(&args, MINUTE)
}

const CAMERA: &str = "[camera]\neye = [0.0, 0.0, 4.0]\nlook = [0.0, 0.0, 0.0]\n";
const SUN: &str = "[[light]]\nkind = \"directional\"\ndirection = [0.0, 0.0, -1.0]\n";

// ---- 5. Exit codes and output files ----

#[test]
fn writing_to_dev_full_fails_with_exit_1_and_leaves_no_temporary_file() {
    let o = ashlar_within(&["render", "-o", "/dev/full", "--width", "64", "--height", "48"], MINUTE);
    assert_refused(&o, &["/dev/full", "No space left on device"]);
    let stray: Vec<_> = std::fs::read_dir("/dev")
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name())
        .filter(|n| n.to_string_lossy().contains("ashlar-"))
        .collect();
    assert!(stray.is_empty(), "left behind in /dev: {stray:?}");
    use std::os::unix::fs::FileTypeExt;
    assert!(std::fs::metadata("/dev/full").unwrap().file_type().is_char_device(), "/dev/full is still the device");
}

#[test]
fn a_written_image_replaces_the_old_file_with_nothing_left_beside_it() {
    let dir = scratch_dir("replace-output");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for name in ["out.png", "out.jpg"] {
        let out = dir.join(name);
        std::fs::write(&out, b"not an image").unwrap();
        let o = ashlar_within(&["render", "-o", &out.display().to_string(), "--width", "64", "--height", "48"], MINUTE);
        assert!(o.status.success(), "{}", stderr(&o));
        assert_eq!(image::open(&out).unwrap().width(), 64);
    }
    let mut names: Vec<String> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    assert_eq!(names, ["out.jpg", "out.png"]);
}

#[test]
fn user_errors_outside_scenes_still_exit_1() {
    // A colour command's bad argument, and a device that is not there.
    assert_refused(&ashlar_within(&["color", "blackbody", "warm"], MINUTE), &["'warm' is not a finite number"]);
    let out = scratch_dir("no-device").join("x.png").display().to_string();
    assert_refused(
        &ashlar_within(&["--device", "no-such-gpu", "render", "-o", &out], MINUTE),
        &["--device \"no-such-gpu\" matches no device"],
    );
}

#[test]
fn no_vulkan_driver_is_the_systems_to_fix_exit_1() {
    common::quiet_loader();
    let o = Command::new(env!("CARGO_BIN_EXE_ashlar"))
        .args(["render", "-o", &scratch_dir("no-driver").join("x.png").display().to_string()])
        .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
        .output()
        .unwrap();
    assert_refused(&o, &["no Vulkan driver found", "ERROR_INCOMPATIBLE_DRIVER"]);
}

// ---- 6. Unbounded input ----

#[test]
fn a_device_or_pipe_as_scene_mesh_or_texture_is_refused_at_once() {
    let dir = scratch_dir("devices");
    let fifo = dir.join("pipe.toml");
    let _ = std::fs::remove_file(&fifo);
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let out = dir.join("x.png");
    // Reading /dev/zero never ends; opening a pipe with no writer blocks.
    assert_refused(&render("/dev/zero", &[], &out), &["/dev/zero", "a character device, not a regular file"]);
    assert_refused(&render(&fifo.display().to_string(), &[], &out), &["pipe.toml", "a named pipe, not a regular file"]);
    let mesh = write(&dir, "mesh.toml", format!("{CAMERA}[[object]]\nshape = \"mesh\"\npath = \"/dev/zero\"\n"));
    let texture = write(&dir, "texture.toml", format!("{CAMERA}[[material]]\nname = \"t\"\ntexture = \"/dev/zero\"\n[[object]]\nshape = \"cube\"\nmaterial = \"t\"\n"));
    for method in ["raster", "raytrace"] {
        assert_refused(&render(&mesh, &["--method", method], &out), &["/dev/zero", "cannot read mesh"]);
        assert_refused(&render(&texture, &["--method", method], &out), &["/dev/zero", "cannot read image"]);
    }
}

#[test]
fn a_file_over_its_limit_is_refused_naming_the_limit() {
    let dir = scratch_dir("over-limit");
    let scene = dir.join("huge.toml");
    // Sparse: one byte past the limit costs no disk.
    std::fs::File::create(&scene).unwrap().set_len(ashlar::limits::MAX_SCENE_BYTES + 1).unwrap();
    assert_refused(
        &render(&scene.display().to_string(), &[], &dir.join("x.png")),
        &["huge.toml", "(16777217 bytes), more than the limit of 16.0 MiB (16777216 bytes)"],
    );
    std::fs::File::create(dir.join("huge.obj")).unwrap().set_len(ashlar::limits::MAX_MESH_BYTES + 1).unwrap();
    let s = write(&dir, "mesh.toml", format!("{CAMERA}[[object]]\nshape = \"mesh\"\npath = \"huge.obj\"\n"));
    assert_refused(
        &render(&s, &[], &dir.join("x.png")),
        &[
            "huge.obj",
            "the mesh file is 256.0 MiB (268435457 bytes), more than the limit of 256.0 MiB (268435456 bytes)",
        ],
    );
}

/// A PNG of `w`×`h` grey texels (RGB, 8 bits), zlib-compressed by the `image` encoder.
fn png(w: u32, h: u32) -> Vec<u8> {
    let mut out = std::io::Cursor::new(Vec::new());
    image::RgbImage::from_pixel(w, h, image::Rgb([128, 128, 128])).write_to(&mut out, image::ImageFormat::Png).unwrap();
    out.into_inner()
}

#[test]
fn a_texture_larger_than_the_device_allows_is_refused_before_any_gpu_object() {
    let dir = scratch_dir("wide-texture");
    write(&dir, "wide.png", png(16385, 4));
    let s = write(&dir, "wide.toml", format!("{CAMERA}{SUN}[[material]]\nname = \"t\"\ntexture = \"wide.png\"\n[[object]]\nshape = \"cube\"\nmaterial = \"t\"\n"));
    for method in ["raster", "raytrace"] {
        // Before: it reached vkCreateImage (VUID-VkImageCreateInfo-extent-02252), exit 3 here.
        let o = render(&s, &["--method", method], &dir.join("x.png"));
        assert_refused(&o, &["wide.png", "16385×4", "maxImageDimension2D of 16384"]);
        assert!(!stderr(&o).contains("VUID"), "{}", stderr(&o));
    }
}

#[test]
fn a_cube_face_larger_than_the_device_allows_is_refused_from_its_header() {
    let dir = scratch_dir("big-face");
    let max = common::with_device(|d| d.properties.limits.max_image_dimension_cube);
    // Only the header is read: the image data is cut short.
    let mut face = png(max + 1, 1);
    face[16..20].copy_from_slice(&(max + 1).to_be_bytes());
    face[20..24].copy_from_slice(&(max + 1).to_be_bytes());
    let crc = fuzz_support::image::crc32(&face[12..29]);
    face[29..33].copy_from_slice(&crc.to_be_bytes());
    write(&dir, "face.png", &face);
    let faces = ["\"face.png\""; 6].join(", ");
    let s = write(&dir, "env.toml", format!("{CAMERA}[render]\nsky = true\nenvironment = [{faces}]\n"));
    let side = format!("{0}×{0}", max + 1);
    assert_refused(
        &render(&s, &[], &dir.join("x.png")),
        &["face.png", &side, &format!("maxImageDimensionCube of {max}")],
    );
}

#[test]
fn an_error_bound_that_asks_for_too_many_triangles_is_coarsened_with_a_warning() {
    let dir = scratch_dir("many-spheres");
    let mut toml = format!("[camera]\neye = [0.0, 0.0, 60.0]\nlook = [0.0, 0.0, 0.0]\n{SUN}");
    for i in 0..2000 {
        toml += &format!(
            "[[object]]\nshape = \"sphere\"\ntranslate = [{}.0, {}.0, 0.0]\nscale = 0.4\n",
            i % 50 - 25,
            i / 50 - 20
        );
    }
    let s = write(&dir, "spheres.toml", toml);
    // Before: 2000 × 262144 triangles, minutes of work without a word.
    let start = Instant::now();
    let o = render(&s, &["--max-error", "1e-9"], &dir.join("spheres.png"));
    eprintln!("2000 spheres at --max-error 1e-9: {:?}", start.elapsed());
    assert!(o.status.success(), "{}", stderr(&o));
    let warning = stderr(&o).lines().find(|l| l.contains("warning")).map(str::to_string).expect("a warning");
    assert!(
        warning.contains("--max-error 1e-9 px would need 524288000 triangles, more than the budget of 10000000"),
        "{warning}"
    );
    let used: u64 = warning.rsplit('(').next().unwrap().split(' ').next().unwrap().parse().unwrap();
    assert!(used <= ashlar::limits::MAX_SCENE_TRIANGLES, "{warning}");
    let bound: f32 = warning
        .split("error bound of ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|b| b.parse().ok())
        .expect(&warning);
    assert!(bound > 1e-9 && bound < 0.5, "{warning}");
}

// ---- 7. Wrong pictures with exit 0 ----

#[test]
fn a_zero_up_is_refused_by_both_methods() {
    let dir = scratch_dir("zero-up");
    let s = write(&dir, "up.toml", format!("{CAMERA}up = [0.0, 0.0, 0.0]\n{SUN}[[object]]\nshape = \"sphere\"\n"));
    for method in ["raster", "raytrace"] {
        assert_refused(
            &render(&s, &["--method", method], &dir.join("x.png")),
            &["up.toml", "[camera] up must not be zero"],
        );
    }
}

#[test]
fn a_face_of_two_corners_is_refused_with_file_and_line() {
    let dir = scratch_dir("two-corner-face");
    write(&dir, "m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2\n");
    let s = write(&dir, "m.toml", format!("{CAMERA}{SUN}[[object]]\nshape = \"mesh\"\npath = \"m.obj\"\n"));
    for method in ["raster", "raytrace"] {
        assert_refused(
            &render(&s, &["--method", method], &dir.join("x.png")),
            &["m.obj:5: a face needs at least 3 corners, this one has 2"],
        );
    }
}

#[test]
fn a_short_mtl_colour_is_refused_not_a_crash() {
    // tobj 4.0 panicked on `Kd 0.5` (exit 2, "a bug"); one number is grey (the MTL spec), two
    // are the file's fault.
    let dir = scratch_dir("short-kd");
    write(&dir, "m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
    write(&dir, "m.mtl", "newmtl a\nKd 0.5 0.5\n");
    let s = write(&dir, "m.toml", format!("{CAMERA}{SUN}[[object]]\nshape = \"mesh\"\npath = \"m.obj\"\n"));
    assert_refused(
        &render(&s, &[], &dir.join("x.png")),
        &["m.mtl:2: Kd takes one number (grey) or three (r g b), got 2"],
    );
}

#[test]
fn numbers_that_overflow_say_so() {
    let dir = scratch_dir("overflow");
    let translate =
        write(&dir, "t.toml", format!("{CAMERA}{SUN}[[object]]\nshape = \"cube\"\ntranslate = [1e308, 0.0, 0.0]\n"));
    assert_refused(
        &render(&translate, &[], &dir.join("x.png")),
        &["t.toml:9:14:", "`translate` = 1e308 is out of range", "32-bit"],
    );
    let intensity = write(
        &dir,
        "i.toml",
        format!("{CAMERA}[[light]]\nkind = \"directional\"\ndirection = [0.0, 0.0, -1.0]\nintensity = 1e308\n"),
    );
    assert_refused(
        &render(&intensity, &[], &dir.join("x.png")),
        &["i.toml:7:13:", "`intensity` = 1e308 is out of range"],
    );
    let o = ashlar_within(&["render", "--max-error", "1e-300", "-o", &dir.join("x.png").display().to_string()], MINUTE);
    let line = assert_refused(&o, &["--max-error", "1e-300 is too small for a 32-bit float"]);
    assert!(!line.contains("got 0"), "{line}");
}

/// A unit quad facing the camera whose OBJ normals are all `vn 0 0 0`.
const ZERO_NORMAL_QUAD: &str = "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvn 0 0 0\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n";

#[test]
fn a_zero_obj_normal_is_shaded_with_the_face_normal_by_both_methods() {
    let dir = scratch_dir("zero-normal");
    write(&dir, "quad.obj", ZERO_NORMAL_QUAD);
    let toml = format!(
        "[camera]\neye = [0.0, 0.0, 3.0]\nlook = [0.0, 0.0, 0.0]\nfov_y = 60.0\n[render]\nambient = [0.0, 0.0, 0.0]\n{SUN}\
         [[material]]\nname = \"m\"\ndiffuse = [0.5, 0.5, 0.5]\nambient = [0.0, 0.0, 0.0]\n\
         [[object]]\nshape = \"mesh\"\npath = \"quad.obj\"\nmaterial = \"m\"\n"
    );
    let scene = ashlar::scene::Scene::parse(&toml, "(zero normals)", ashlar::assets::Source::Dir(dir.clone())).unwrap();
    let (raster, traced) = common::with_device(|d| {
        let r = common::raster(d, &scene, 32, 32, &Default::default()).unwrap();
        let t = common::trace(d, &scene, 32, 32, &Default::default()).unwrap();
        (r, t)
    });
    // N = +z (the face normal), L·N = 1: I = k_d I_i = 0.5, stored sRGB-encoded (188).
    let want = (ashlar::colour::srgb_encode(0.5) * 255.0).round() as i32;
    for (name, img) in [("raster", &raster), ("raytrace", &traced)] {
        let p = img.get_pixel(16, 16);
        for c in 0..3 {
            assert!((p[c] as i32 - want).abs() <= 2, "{name}: centre {:?}, want {want}", p.0);
        }
    }
}
