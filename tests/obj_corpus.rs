//! The corpus of real-world-like OBJ/MTL files in tests/data/corpus (its README says what each
//! shows): every file loads, or is refused naming the file that is wrong and its line; concave
//! faces are triangulated as drawn, alike in both methods; encodings, line ends, names, paths
//! and map options as other programs write them (lavapipe, validation on, for the renders).

mod common;

use std::path::PathBuf;

use ashlar::assets::Source;
use ashlar::geometry::obj::{load_obj_parts, ObjFile};
use glam::{Vec2, Vec3};

fn corpus() -> PathBuf {
    common::root().join("tests/data/corpus")
}

fn load(name: &str) -> Result<ObjFile, String> {
    load_obj_parts(&Source::Dir(corpus()), name, true).map_err(|e| e.to_string())
}

fn triangles(f: &ObjFile) -> usize {
    f.parts.iter().map(|(_, p)| p.triangle_count()).sum()
}

#[test]
fn every_corpus_file_loads_or_is_refused_with_its_file_and_line() {
    // The triangles of each file that loads.
    let loads: &[(usize, &[&str])] = &[
        (32, &["concave-ring.obj"]),
        (4, &["l-shape.obj"]),
        (8, &["keyhole.obj"]),
        (1, &["utf8-bom.obj"]),
        (6, &["windows-paths.obj"]),
        (
            2,
            &[
                "utf16le-bom.obj",
                "latin1-names.obj",
                "crlf.obj",
                "cr-only.obj",
                "line-continuation.obj",
                "exporter-extras.obj",
                "empty-names.obj",
                "undefined-material.obj",
                "ns-zero.obj",
                "map-options.obj",
                "truncated-jpeg.obj",
            ],
        ),
    ];
    for (n, names) in loads {
        for name in *names {
            assert_eq!(load(name).map(|f| triangles(&f)), Ok(*n), "{name}");
        }
    }
    // The start of each refusal: the file that is wrong and its line. An MTL's error names the
    // MTL and its line, then the OBJ line that named it.
    let refusals = [
        ("bowtie.obj", "bowtie.obj:7: the face's edges 1 and 3 cross"),
        ("w-zero.obj", "w-zero.obj:3: v: w = 0 puts the point at infinity"),
        ("decimal-comma.obj", "decimal-comma.obj:3: v: \"1,5\" is not a number (a decimal comma?"),
        ("bad-number.obj", "bad-number.mtl:3: Ns: \"shiny\" is not a number (the MTL of "),
    ];
    for (name, says) in refusals {
        let e = load(name).err().unwrap_or_else(|| panic!("{name} loads"));
        let at = corpus().join(says.split(':').next().unwrap()).display().to_string();
        assert!(e.starts_with(&at) && e.contains(says), "{name}: {e:?} should say {says:?}");
    }
    // Every file in the folder is a case (a new one must say what it should do).
    let mut files: Vec<String> = std::fs::read_dir(corpus())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".obj"))
        .collect();
    files.sort();
    let mut listed: Vec<String> = loads
        .iter()
        .flat_map(|(_, n)| n.iter())
        .chain(refusals.iter().map(|(n, _)| n))
        .map(|n| n.to_string())
        .collect();
    listed.sort();
    assert_eq!(files, listed);
}

/// Twice the signed area of a polygon in the z = 0 plane.
fn area2(p: &[Vec2]) -> f32 {
    (0..p.len()).map(|i| p[i].perp_dot(p[(i + 1) % p.len()])).sum()
}

fn inside(q: Vec2, t: [Vec2; 3]) -> bool {
    (0..3).all(|i| (t[(i + 1) % 3] - t[i]).perp_dot(q - t[i]) > 0.0)
}

#[test]
fn concave_faces_are_ear_clipped_not_fanned() {
    // (file, the face's area, a point in its notch or hole)
    let ring_area = 0.75 * std::f32::consts::PI * 340.0 / 360.0;
    for (name, area, hole) in [
        ("concave-ring.obj", ring_area, Vec2::ZERO),
        ("l-shape.obj", 3.0, Vec2::new(1.5, 1.5)),
        ("keyhole.obj", 12.0, Vec2::new(2.0, 2.0)),
    ] {
        let mesh = load(name).unwrap().merged();
        let p = |i: u32| {
            let v = Vec3::from(mesh.vertices[i as usize].position);
            Vec2::new(v.x, v.y)
        };
        let mut total = 0.0;
        for t in mesh.indices.chunks_exact(3) {
            let tri = [p(t[0]), p(t[1]), p(t[2])];
            let a = area2(&tri);
            assert!(a >= 0.0, "{name}: a triangle turned over ({a})");
            assert!(!inside(hole, tri), "{name}: a triangle covers {hole}");
            total += 0.5 * a;
        }
        // A sixteen-chord polygon of the ring, not the ring itself: within a few percent.
        let tolerance = if name == "concave-ring.obj" { 0.05 * area } else { 1e-5 };
        assert!((total - area).abs() <= tolerance, "{name}: the triangles cover {total}, the face {area}");
    }
}

/// The ring, white (ambient only) on black, drawn by `method`.
fn ring_picture(method: &str) -> image::RgbaImage {
    let path = corpus().join("concave-ring.obj");
    let text = format!(
        "[camera]\neye = [0.0, 0.0, 3.0]\nlook = [0.0, 0.0, 0.0]\n[render]\nambient = [1.0, 1.0, 1.0]\n\
         [[material]]\nname = \"white\"\nambient = [1.0, 1.0, 1.0]\ndiffuse = [0.0, 0.0, 0.0]\n\
         [[object]]\nshape = \"mesh\"\npath = {:?}\nmaterial = \"white\"\n",
        path.display().to_string()
    );
    let scene = ashlar::scene::Scene::parse(&text, "ring", Source::Dir(corpus())).unwrap();
    common::with_device(|d| match method {
        "raster" => common::raster(d, &scene, 128, 128, &Default::default()).unwrap(),
        _ => common::trace(d, &scene, 128, 128, &Default::default()).unwrap(),
    })
}

#[test]
fn both_methods_draw_a_concave_face_alike_and_as_it_is() {
    let covered = |img: &image::RgbaImage| -> Vec<bool> { img.pixels().map(|p| p[0] > 128).collect() };
    let (raster, traced) = (covered(&ring_picture("raster")), covered(&ring_picture("raytrace")));
    // 128 px over 2·3·tan(22.5°) world units: 51.5 px a unit.
    let px = 128.0 / (6.0 * 22.5f32.to_radians().tan());
    let at = |x: f32, y: f32| ((64.0 - y * px) as usize) * 128 + (64.0 + x * px) as usize;
    for (name, c) in [("raster", &raster), ("raytrace", &traced)] {
        assert!(!c[at(0.0, 0.0)] && !c[at(0.3, 0.1)], "{name}: the ring's hole is drawn");
        assert!(!c[at(0.75, 0.0)], "{name}: the slit is drawn");
        assert!(c[at(-0.75, 0.0)] && c[at(0.0, 0.75)], "{name}: the ring itself is missing");
        let n = c.iter().filter(|&&x| x).count() as f32;
        let want = 0.75 * std::f32::consts::PI * 340.0 / 360.0 * px * px;
        assert!((n - want).abs() < 0.06 * want, "{name}: {n} pixels covered, the ring has {want}");
    }
    let differ = raster.iter().zip(&traced).filter(|(a, b)| a != b).count();
    // Only along the edges (about 500 pixels of outline): the fan filled 1300 of the hole.
    assert!(differ < 300, "{differ} pixels differ between the methods");
}

#[test]
fn encodings_and_line_ends_read_as_the_same_quad() {
    let quad = load("crlf.obj").unwrap().merged();
    assert_eq!(quad.vertices.len(), 4);
    for name in ["utf16le-bom.obj", "cr-only.obj", "line-continuation.obj", "latin1-names.obj", "exporter-extras.obj"] {
        let mesh = load(name).unwrap().merged();
        let corners = |m: &ashlar::geometry::mesh::MeshData| -> Vec<([f32; 3], [f32; 2])> {
            m.indices.iter().map(|&i| (m.vertices[i as usize].position, m.vertices[i as usize].uv)).collect()
        };
        assert_eq!(corners(&mesh), corners(&quad), "{name}");
    }
    // The BOM does not eat the first line.
    let bom = load("utf8-bom.obj").unwrap().merged();
    assert_eq!(bom.vertices[bom.indices[0] as usize].position, [-1.0, -1.0, 0.0]);
}

#[test]
fn names_are_compared_as_bytes_and_an_empty_name_is_a_name() {
    let f = load("latin1-names.obj").unwrap();
    assert_eq!(f.materials[0].name, b"Terraind\xe6k");
    assert_eq!(f.materials[0].phong.name, "Terraind\u{fffd}k", "shown with the odd byte replaced");
    assert_eq!(f.parts[0].0, Some(0), "usemtl found it byte for byte");
    let f = load("empty-names.obj").unwrap();
    assert_eq!(f.materials[0].name, b"");
    assert_eq!(f.parts[0].0, Some(0));
    assert!(f.warnings.is_empty(), "{:?}", f.warnings);
}

#[test]
fn an_undefined_usemtl_is_warned_about_with_its_line() {
    let f = load("undefined-material.obj").unwrap();
    let at = format!("{}:11: usemtl \"nowhere\"", corpus().join("undefined-material.obj").display());
    assert!(f.warnings.iter().any(|w| w.starts_with(&at)), "{:?}", f.warnings);
    assert_eq!(f.parts[0].0, None);
}

#[test]
fn texture_paths_take_backslashes_and_map_options_apply_or_are_warned_about() {
    let f = load("windows-paths.obj").unwrap();
    let paths: Vec<&str> = f.materials.iter().map(|m| m.diffuse_map.as_ref().unwrap().path.as_str()).collect();
    assert_eq!(paths, ["./SpiderTex.png", "textures/Brick.png", "SpiderTex.png"]);
    assert!(
        f.warnings.iter().any(|w| w.contains(
            "windows-paths.mtl:13: map_Kd: C:/Users/someone/Desktop/SpiderTex.png is not there; using SpiderTex.png"
        )),
        "{:?}",
        f.warnings
    );

    let f = load("map-options.obj").unwrap();
    let m = &f.materials[0];
    let map = m.diffuse_map.as_ref().unwrap();
    assert_eq!((map.scale, map.offset, map.clamp), ([2.0, 2.0], [0.5, 0.0], true));
    assert_eq!(m.bump_map.as_ref().unwrap().bump_multiplier, 0.5);
    for option in ["-mm 0 1", "-blendu off", "-imfchan l"] {
        assert!(
            f.warnings.iter().any(|w| w.contains(&format!("option `{option}` is not supported"))),
            "{option}: {:?}",
            f.warnings
        );
    }
    // The part's texture coordinates follow -s and -o: u from 0.5 to 2.5.
    let us: Vec<f32> = f.parts[0].1.vertices.iter().map(|v| v.uv[0]).collect();
    assert_eq!(us.iter().copied().fold(f32::MAX, f32::min), 0.5);
    assert_eq!(us.iter().copied().fold(f32::MIN, f32::max), 2.5);
}

/// A raster render of corpus file `obj` with its MTL materials under white ambient light.
fn with_mtl(obj: &str, w: u32, h: u32) -> image::RgbaImage {
    let text = format!(
        "[camera]\neye = [0.0, 0.0, 2.5]\nlook = [0.0, 0.0, 0.0]\nfov_y = 47.5\n[render]\nambient = [1.0, 1.0, 1.0]\n\
         [[object]]\nshape = \"mesh\"\npath = {obj:?}\n"
    );
    let scene = ashlar::scene::Scene::parse(&text, obj, Source::Dir(corpus())).unwrap();
    common::with_device(|d| common::raster(d, &scene, w, h, &Default::default()).unwrap())
}

#[test]
fn windows_texture_paths_and_clamped_offset_maps_are_drawn() {
    let img = with_mtl("windows-paths.obj", 192, 64);
    let near = |p: &image::Rgba<u8>, c: [u8; 3]| (0..3).all(|i| (p[i] as i32 - c[i] as i32).abs() < 30);
    let (red, green, blue) = ([220, 40, 40], [40, 200, 40], [40, 40, 220]);
    // Left (.\SpiderTex.png) and right (the drive path) show the two halves; the middle is green.
    for x in [38, 154] {
        assert!(near(img.get_pixel(x - 10, 32), red) && near(img.get_pixel(x + 10, 32), blue), "quad at {x}");
    }
    assert!(near(img.get_pixel(96, 32), green));
    // -s 2 -o 0.5 with -clamp on: u runs 0.5..2.5, clamped to the right, blue half: no red.
    let img = with_mtl("map-options.obj", 64, 64);
    let reds = img.pixels().filter(|p| near(p, red)).count();
    let blues = img.pixels().filter(|p| near(p, blue)).count();
    assert!(reds == 0 && blues > 1000, "{reds} red, {blues} blue pixels");
}

#[test]
fn a_cut_short_jpeg_is_warned_about_naming_it() {
    let whole = {
        let mut buf = std::io::Cursor::new(Vec::new());
        image::RgbImage::new(16, 16).write_to(&mut buf, image::ImageFormat::Jpeg).unwrap();
        buf.into_inner()
    };
    assert!(!ashlar::gpu::texture::jpeg_is_cut_short(&whole));
    assert!(ashlar::gpu::texture::jpeg_is_cut_short(&whole[..whole.len() - 2]));
    assert!(ashlar::gpu::texture::jpeg_is_cut_short(&std::fs::read(corpus().join("truncated.jpg")).unwrap()));

    let err = render_binary("truncated-jpeg.obj", &[]);
    assert!(err.contains("truncated.jpg: the JPEG ends before its end-of-image marker"), "{err}");
}

/// `ashlar GLOBAL render` of corpus file `obj` (its MTL materials, one light) through the
/// binary, which must succeed: its stderr.
fn render_binary(obj: &str, global: &[&str]) -> String {
    let dir = common::scratch_dir(&format!("corpus-{obj}"));
    let scene = dir.join("s.toml");
    let path = corpus().join(obj).display().to_string();
    let text = format!(
        "[camera]\neye = [0.0, 0.0, 3.0]\nlook = [0.0, 0.0, 0.0]\n[[light]]\nkind = \"directional\"\n\
         direction = [0.0, 0.0, -1.0]\n[[object]]\nshape = \"mesh\"\npath = {path:?}\n"
    );
    std::fs::write(&scene, text).unwrap();
    let out = dir.join("x.png");
    let mut args = global.to_vec();
    args.extend(["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--width", "32", "--height", "24"]);
    let o = common::ashlar(&args);
    let err = common::stderr(&o);
    assert!(o.status.success(), "{err}");
    err
}

#[test]
fn a_shininess_below_1_is_said_with_v() {
    let err = render_binary("ns-zero.obj", &["-v"]);
    assert!(err.contains("[dull]\": shininess 0 is below 1"), "{err}");
}
