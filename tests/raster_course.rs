//! The rasterizer's course on lavapipe with validation on: shading models, tessellation from a
//! screen-space error bound, texture filters, and their golden images.

mod common;

use ashlar::raster::depth::{DepthFormat, DepthMode};
use ashlar::raster::pass::RasterOptions;
use ashlar::raster::tessellate::{sphere_segments, ViewBound};
use ashlar::scene::Scene;
use ashlar::shading::ShadingModel;
use common::{ashlar, assert_gap, assert_golden, mean_flip, scene, stderr, with_device};
use glam::{Mat4, Vec3};

fn render(s: &Scene, w: u32, h: u32, max_error_px: f32) -> image::RgbaImage {
    render_with(s, w, h, &RasterOptions { max_error_px, ..Default::default() })
}

/// A validated headless render of `s` with `options`.
fn render_with(s: &Scene, w: u32, h: u32, options: &RasterOptions) -> image::RgbaImage {
    with_device(|d| common::raster(d, s, w, h, options).unwrap())
}

fn with_shading(mut s: Scene, model: ShadingModel) -> Scene {
    s.materials.iter_mut().for_each(|m| m.shading = model);
    s
}

/// A material lit by the ambient term alone (k_a = `rgb`, k_d = 0), so the picture shows its colour
/// or texture unshaded; `extra` adds keys.
fn unlit(name: &str, rgb: &str, extra: &str) -> String {
    format!("[[material]]\nname = \"{name}\"\nambient = [{rgb}]\ndiffuse = [0.0, 0.0, 0.0]\n{extra}\n")
}

// ---- Tessellation ----

/// The largest distance between the unit sphere and a mesh whose vertices lie on it: for each
/// triangle, 1 − (its distance to the centre). That distance is reached at the foot of the
/// perpendicular from the centre (the circumcentre, as the corners are equidistant) when it lies
/// inside the triangle, else at the middle of an edge.
fn sphere_mesh_error(m: &ashlar::geometry::mesh::MeshData) -> f64 {
    let p = |i: u32| Vec3::from(m.vertices[i as usize].position).as_dvec3();
    let mut worst = 0.0f64;
    for t in m.indices.chunks_exact(3) {
        let (a, b, c) = (p(t[0]), p(t[1]), p(t[2]));
        let n = (b - a).cross(c - a);
        if n.length() < 1e-12 {
            continue;
        }
        let n = n.normalize();
        let foot = n * n.dot(a);
        let inside = [(a, b), (b, c), (c, a)].iter().all(|(u, v)| (*v - *u).cross(foot - *u).dot(n) >= -1e-12);
        let nearest = if inside {
            foot.length()
        } else {
            [(a, b), (b, c), (c, a)].iter().map(|(u, v)| ((*u + *v) * 0.5).length()).fold(f64::MAX, f64::min)
        };
        worst = worst.max(1.0 - nearest);
    }
    worst
}

fn view_from(distance: f32, height: u32, max_error_px: f32) -> ViewBound {
    ViewBound { eye: Vec3::new(0.0, 0.0, distance), fov_y_degrees: 40.0, near: 0.1, image_height: height, max_error_px }
}

#[test]
fn far_sphere_gets_few_triangles_and_near_one_many() {
    let tol = |d: f32| view_from(d, 480, 0.5).object_tolerance(&Mat4::IDENTITY, 1.0);
    let (near, far) = (sphere_segments(1.0, tol(3.0)), sphere_segments(1.0, tol(60.0)));
    let tris = |n: u32| ashlar::geometry::mesh::sphere(n, n.div_ceil(2)).triangle_count();
    eprintln!(
        "near (d = 3): {near} segments, {} triangles; far (d = 60): {far} segments, {} triangles",
        tris(near),
        tris(far)
    );
    assert!(tris(far) <= 300, "a far sphere should be coarse: {} triangles", tris(far));
    assert!(tris(near) >= 10 * tris(far), "a near sphere should be much finer: {} vs {}", tris(near), tris(far));
}

#[test]
fn sphere_tessellation_meets_the_bound_within_twice_the_minimum() {
    for (d, e) in [(2.5f32, 0.5f32), (4.0, 0.5), (10.0, 0.5), (30.0, 0.25), (6.0, 2.0), (100.0, 0.5)] {
        let view = view_from(d, 480, e);
        let tol = view.object_tolerance(&Mat4::IDENTITY, 1.0);
        let chosen = sphere_segments(1.0, tol);
        let error = |n: u32| sphere_mesh_error(&ashlar::geometry::mesh::sphere(n, n.div_ceil(2)));
        // Measured against the nearest point of the sphere, as the renderer bounds it.
        let ppu = view.pixels_per_unit((d - 1.0) as f64);
        assert!(
            error(chosen) * ppu <= e as f64 + 1e-9,
            "d {d}: {chosen} segments err {} px > {e}",
            error(chosen) * ppu
        );
        let minimum = (4..=chosen).find(|&n| error(n) * ppu <= e as f64).unwrap();
        eprintln!("d {d}, e {e}: chosen {chosen}, minimum {minimum}, error {:.3} px", error(chosen) * ppu);
        assert!(chosen <= 2 * minimum, "d {d}: {chosen} segments, but {minimum} meet the bound");
    }
}

/// A white sphere (ambient only) at the centre of a black 128×128 picture, the camera at
/// distance `d`.
fn silhouette_scene(d: f32) -> Scene {
    scene(&format!(
        r#"
        [camera]
        eye = [0.0, 0.0, {d}]
        look = [0.0, 0.0, 0.0]
        fov_y = 40.0
        [render]
        ambient = [1.0, 1.0, 1.0]
        {}
        [[object]]
        shape = "sphere"
        material = "white"
        "#,
        unlit("white", "1.0, 1.0, 1.0", "")
    ))
}

/// The largest distance, in pixels, by which the rendered silhouette falls inside the analytic
/// one (the disc of radius H/2 · tan(asin(1/d)) / tan(fov/2)), and the number of pixels drawn
/// outside it.
fn silhouette_deviation(img: &image::RgbaImage, d: f32) -> (f64, usize) {
    let h = img.height() as f64;
    let radius = h / 2.0 * (1.0 / d as f64).asin().tan() / 20f64.to_radians().tan();
    let (mut inside_gap, mut outside) = (0.0f64, 0usize);
    for (x, y, p) in img.enumerate_pixels() {
        let r = ((x as f64 + 0.5 - h / 2.0).powi(2) + (y as f64 + 0.5 - h / 2.0).powi(2)).sqrt();
        let covered = p[0] > 128;
        if !covered && r < radius {
            inside_gap = inside_gap.max(radius - r);
        }
        if covered && r > radius + 0.01 {
            outside += 1;
        }
    }
    (inside_gap, outside)
}

#[test]
fn tessellated_sphere_silhouette_matches_the_analytic_disc_within_max_error() {
    for d in [2.5f32, 6.0] {
        let img = render(&silhouette_scene(d), 128, 128, 0.5);
        let (gap, outside) = silhouette_deviation(&img, d);
        eprintln!("d {d}: silhouette inside by up to {gap:.3} px, {outside} pixels outside");
        assert!(gap <= 0.5 + 1e-3, "d {d}: the silhouette falls {gap:.3} px inside the true one");
        assert_eq!(outside, 0, "an inscribed mesh never covers pixels outside the true silhouette");
    }
    // And the measure can fail: a coarse bound shows a coarse silhouette.
    let img = render(&silhouette_scene(2.5), 128, 128, 6.0);
    let (gap, _) = silhouette_deviation(&img, 2.5);
    assert!(gap > 1.0, "with --max-error 6 the silhouette should be visibly polygonal (gap {gap:.3})");
}

/// `ashlar GLOBAL.. render --width 64 --height 48 -o (temp) ARGS..` on the built-in scene.
fn small_render(global: &[&str], args: &[&str]) -> std::process::Output {
    let out = std::env::temp_dir().join(format!("ashlar-raster-course-{}.png", std::process::id()));
    let mut all: Vec<&str> = global.to_vec();
    all.extend_from_slice(&["render", "--width", "64", "--height", "48", "-o", out.to_str().unwrap()]);
    all.extend_from_slice(args);
    ashlar(&all)
}

#[test]
fn render_verbose_reports_triangle_counts_per_object() {
    let o = small_render(&["-v"], &["--shading", "gouraud"]);
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(err.lines().any(|l| l.contains("object 3: sphere") && l.contains("triangles")), "{err}");
}

// ---- Shading models ----

/// A sphere coarse enough that its quads are wide, with a sharp highlight aimed at the middle of
/// the quad facing the camera (between vertices).
fn highlight_scene() -> Scene {
    scene(include_str!("scenes/highlight.toml"))
}

#[test]
fn phong_shows_a_highlight_between_vertices_that_gouraud_loses() {
    let s = highlight_scene();
    let max_error = 3.0;
    // The sphere faces the camera at φ = 3π/2, θ = π/2: between vertices when N ≡ 2 (mod 4).
    let tol = ViewBound::new(&s.camera, 128, max_error).object_tolerance(&Mat4::IDENTITY, 1.0);
    let n = sphere_segments(1.0, tol);
    assert_eq!(n % 4, 2, "{n} segments put a vertex at the highlight; the test needs N ≡ 2 mod 4");
    let phong = render(&with_shading(s.clone(), ShadingModel::Phong), 128, 128, max_error);
    let gouraud = render(&with_shading(s, ShadingModel::Gouraud), 128, 128, max_error);
    let (p, g) = (phong.get_pixel(64, 64), gouraud.get_pixel(64, 64));
    eprintln!("{n} segments; centre pixel: Phong {p:?}, Gouraud {g:?}");
    assert!(p[1] > 200, "Phong should show the white highlight at the centre: {p:?}");
    assert!(g[1] < 40, "Gouraud should miss it (no vertex is near it): {g:?}");
    assert!(g[0] > 60, "Gouraud still shows the diffuse red there: {g:?}");
}

#[test]
fn flat_shading_gives_one_colour_per_face() {
    let s = with_shading(highlight_scene(), ShadingModel::Flat);
    let img = render(&s, 128, 128, 3.0);
    // Two pixels well inside the quad facing the camera (≈ 12 px wide here) see the same normal;
    // under a directional light and ambient 0 only the view vector differs, which moves the
    // diffuse term not at all.
    let (a, b) = (img.get_pixel(62, 63), img.get_pixel(66, 65));
    assert_eq!(a[0], b[0], "flat shading: one diffuse colour per face ({a:?} vs {b:?})");
    let smooth = render(&with_shading(highlight_scene(), ShadingModel::Phong), 128, 128, 3.0);
    let (c, e) = (smooth.get_pixel(50, 64), smooth.get_pixel(58, 64));
    assert_ne!(c[0], e[0], "Phong shading varies within a face");
}

#[test]
fn shading_model_goldens() {
    let mut images = Vec::new();
    for model in ShadingModel::ALL {
        let s = with_shading(Scene::builtin(), model);
        let img = render(&s, 160, 120, 0.5);
        assert_golden(&format!("shading-{}", model.name()), &img);
        images.push(img);
    }
    // The goldens' thresholds must tell the models apart, or a wrong model would pass.
    for i in 0..images.len() {
        for j in i + 1..images.len() {
            let (a, b) = (ShadingModel::ALL[i].name(), ShadingModel::ALL[j].name());
            let goldens = [format!("shading-{a}"), format!("shading-{b}")];
            assert_gap(&format!("{a} vs {b}"), &images[i], &images[j], &[&goldens[0], &goldens[1]]);
        }
    }
}

#[test]
fn a_bad_shading_name_is_an_error_with_its_line() {
    let dir = std::env::temp_dir().join("ashlar-raster-course-bad");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.toml");
    std::fs::write(
        &path,
        "[camera]\neye = [0, 0, 5]\nlook = [0, 0, 0]\n[[material]]\nname = \"m\"\nshading = \"toon\"\n",
    )
    .unwrap();
    let o = ashlar(&["render", path.to_str().unwrap(), "-o", dir.join("x.png").to_str().unwrap()]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("bad.toml:6") && err.contains("toon"), "{err}");
}

// ---- Texture filters ----

/// A checkerboard plane to the horizon, lit by ambient light only (so the picture is the texture).
fn horizon_scene(sampler: &str) -> Scene {
    scene(&format!(
        r#"
        [camera]
        eye = [0.0, 1.0, 0.0]
        look = [0.0, 0.75, -10.0]
        fov_y = 50.0
        [render]
        ambient = [1.0, 1.0, 1.0]
        background = [0.0, 0.0, 0.0]
        {}
        [[object]]
        shape = "plane"
        material = "checker"
        scale = [400.0, 1.0, 400.0]
        "#,
        unlit(
            "checker",
            "1.0, 1.0, 1.0",
            &format!("texture = \"../textures/checker.png\"\nuv_scale = [100.0, 100.0]\n{sampler}")
        )
    ))
}

const FILTERS: [(&str, &str); 5] = [
    ("nearest-no-mipmaps", "filter = \"nearest\"\nmipmaps = false"),
    ("bilinear-no-mipmaps", "filter = \"bilinear\"\nmipmaps = false"),
    ("bilinear", "filter = \"bilinear\""),
    ("trilinear", "filter = \"trilinear\""),
    ("anisotropic", "filter = \"anisotropic\"\nanisotropy = 16.0"),
];

fn rmse(a: &image::RgbaImage, b: &image::RgbaImage) -> f64 {
    let sum: f64 = a.as_raw().iter().zip(b.as_raw()).map(|(x, y)| (*x as f64 - *y as f64).powi(2)).sum();
    (sum / a.as_raw().len() as f64).sqrt()
}

#[test]
fn minification_error_orders_the_filters() {
    const SIZE: u32 = 128;
    // The reference: 16×16 point samples per pixel of the unfiltered texture, averaged in
    // linear light (`--ssaa 16`).
    let options = RasterOptions { ssaa: 16, ..Default::default() };
    let reference = render_with(&horizon_scene(FILTERS[0].1), SIZE, SIZE, &options);
    let mut errors = Vec::new();
    for (name, sampler) in FILTERS {
        let img = render(&horizon_scene(sampler), SIZE, SIZE, 0.5);
        let (flip, rms) = (mean_flip(&reference, &img, None), rmse(&reference, &img));
        eprintln!("{name:<20} mean FLIP {flip:.4}  RMSE {rms:.2}");
        errors.push((name, flip, rms));
    }
    let flip = |n: &str| errors.iter().find(|e| e.0 == n).unwrap().1;
    assert!(flip("nearest-no-mipmaps") > flip("bilinear-no-mipmaps"), "{errors:?}");
    assert!(flip("bilinear-no-mipmaps") > flip("bilinear"), "{errors:?}");
    assert!(flip("bilinear") > flip("trilinear"), "{errors:?}");
    assert!(flip("trilinear") >= flip("anisotropic"), "{errors:?}");
}

#[test]
fn filter_goldens() {
    let mut images = Vec::new();
    for (name, sampler) in FILTERS {
        let img = render(&horizon_scene(sampler), 128, 128, 0.5);
        assert_golden(&format!("filter-{name}"), &img);
        images.push((name, img));
    }
    for (i, (a, x)) in images.iter().enumerate() {
        for (b, y) in &images[i + 1..] {
            let goldens = [format!("filter-{a}"), format!("filter-{b}")];
            assert_gap(&format!("{a} vs {b}"), x, y, &[&goldens[0], &goldens[1]]);
        }
    }
}

// ---- Depth ----

/// Two parallel quads 500 units away, tilted so that depth varies across them, the green one 2
/// units in front of the red one (drawn first).
fn far_quads_scene() -> Scene {
    let quad = |name: &str, z: f32| {
        format!(
            "[[object]]\nshape = \"plane\"\nmaterial = \"{name}\"\ntranslate = [0.0, 0.0, {z}]\nrotate = [60.0, 0.0, 0.0]\nscale = 300.0\n"
        )
    };
    scene(&format!(
        r#"
        [camera]
        eye = [0.0, 0.0, 0.0]
        look = [0.0, 0.0, -1.0]
        fov_y = 30.0
        near = 0.1
        far = 1000.0
        [render]
        ambient = [1.0, 1.0, 1.0]
        {}
        {}
        {}
        {}
        "#,
        unlit("red", "1.0, 0.0, 0.0", ""),
        unlit("green", "0.0, 1.0, 0.0", ""),
        quad("red", -502.0),
        quad("green", -500.0)
    ))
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

// ---- MSAA ----

fn render_msaa(s: &Scene, w: u32, h: u32, msaa: u32) -> image::RgbaImage {
    let options = RasterOptions { msaa, ..Default::default() };
    render_with(s, w, h, &options)
}

#[test]
fn msaa_4x_blends_edges_and_matches_its_golden() {
    let grey = |img: &image::RgbaImage| img.pixels().filter(|p| p[0] > 10 && p[0] < 245).count();
    let (one, four) =
        (render_msaa(&silhouette_scene(2.5), 128, 128, 1), render_msaa(&silhouette_scene(2.5), 128, 128, 4));
    eprintln!("edge pixels between black and white: 1× {}, 4× {}", grey(&one), grey(&four));
    assert_eq!(grey(&one), 0, "without MSAA a pixel is covered or not");
    assert!(grey(&four) > 50, "4× MSAA should give the silhouette partial-coverage pixels");
    let img = render_msaa(&Scene::builtin(), 160, 120, 4);
    assert_golden("msaa-4x", &img);
    assert_gap("4× vs 1× MSAA", &img, &render_msaa(&Scene::builtin(), 160, 120, 1), &["msaa-4x"]);
}

#[test]
fn an_msaa_count_the_device_lacks_is_a_clear_error() {
    let o = small_render(&[], &["--msaa", "4"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = small_render(&[], &["--msaa", "3"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("--msaa 3") && err.contains("offers"), "{err}");
}

// ---- The other procedural shapes ----

#[test]
fn circle_segments_are_the_fewest_that_meet_the_sagitta_bound() {
    use ashlar::raster::tessellate::{circle_segments, sagitta};
    for (r, tol) in [(1.0, 0.001), (1.0, 0.01), (2.5, 0.003), (0.3, 0.0005), (1.0, 0.2)] {
        let n = circle_segments(r, tol);
        assert!(sagitta(r, n) <= tol, "r {r}: {n} chords deviate {} > {tol}", sagitta(r, n));
        assert!(n == 3 || sagitta(r, n - 1) > tol, "r {r}: {} chords would already do", n - 1);
    }
}

fn area2(p: &[glam::Vec2]) -> f32 {
    (0..p.len()).map(|i| p[i].perp_dot(p[(i + 1) % p.len()])).sum()
}

#[test]
fn ear_clipping_triangulates_concave_polygons_and_rejects_crossing_ones() {
    use glam::Vec2;
    let concave =
        [Vec2::new(0.0, 0.0), Vec2::new(4.0, 0.0), Vec2::new(4.0, 3.0), Vec2::new(2.0, 1.0), Vec2::new(0.0, 3.0)];
    let tris = ashlar::raster::tessellate::ear_clip(&concave).expect("a simple polygon has ears");
    assert_eq!(tris.len(), 3 * (concave.len() - 2));
    let mut total = 0.0;
    for t in tris.chunks(3) {
        let a = area2(&[concave[t[0] as usize], concave[t[1] as usize], concave[t[2] as usize]]);
        assert!(a > 0.0, "every triangle keeps the polygon's counter-clockwise winding");
        total += a;
    }
    assert!((total - area2(&concave)).abs() < 1e-4, "the triangles cover the polygon exactly once");
    let bow_tie = [Vec2::new(0.0, 0.0), Vec2::new(2.0, 2.0), Vec2::new(2.0, 0.0), Vec2::new(0.0, 2.0)];
    assert!(ashlar::raster::tessellate::ear_clip(&bow_tie).is_none(), "a crossing polygon cannot be triangulated");
    // Two collinear edges that do not meet (the bottom of a U) are fine.
    let u = [
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(1.0, 2.0),
        Vec2::new(2.0, 2.0),
        Vec2::new(2.0, 0.0),
        Vec2::new(3.0, 0.0),
        Vec2::new(3.0, 3.0),
        Vec2::new(0.0, 3.0),
    ];
    assert_eq!(ashlar::raster::tessellate::ear_clip(&u).map(|t| t.len()), Some(18));
}

#[test]
fn procedural_shapes_golden() {
    let s = scene(
        r#"
        [camera]
        eye = [0.0, 3.0, 9.0]
        look = [0.0, -0.5, 0.0]
        fov_y = 45.0
        [[light]]
        kind = "directional"
        direction = [-0.5, -1.0, -0.7]
        [[material]]
        name = "m"
        ambient = [0.3, 0.3, 0.3]
        diffuse = [0.7, 0.6, 0.5]
        specular = [0.5, 0.5, 0.5]
        two_sided = true
        [[object]]
        shape = "cylinder"
        material = "m"
        translate = [-3.0, 0.0, 0.0]
        [[object]]
        shape = "cone"
        material = "m"
        [[object]]
        shape = "torus"
        material = "m"
        major_radius = 1.0
        minor_radius = 0.3
        translate = [3.0, 0.0, 0.0]
        rotate = [60.0, 0.0, 0.0]
        [[object]]
        shape = "disc"
        material = "m"
        translate = [-3.0, -2.0, 2.0]
        [[object]]
        shape = "polygon"
        material = "m"
        vertices = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [2.0, 2.0, 0.0], [1.0, 0.7, 0.0], [0.0, 2.0, 0.0]]
        translate = [1.0, -2.5, 2.0]
        "#,
    );
    let fine = render(&s, 192, 128, 0.5);
    assert_golden("procedural-shapes", &fine);
    // The golden must catch a tessellation that breaks the 0.5 px bound.
    assert_gap("0.5 px vs 4 px tessellation", &fine, &render(&s, 192, 128, 4.0), &["procedural-shapes"]);
}

// ---- Inspection views ----

#[test]
fn show_normals_and_depth() {
    use ashlar::shading::Show;
    let s = Scene::builtin();
    let view = |show: Show, reverse_z: bool| {
        let options =
            RasterOptions { show, depth: DepthMode { format: DepthFormat::D32f, reverse_z }, ..Default::default() };
        render_with(&s, 160, 120, &options)
    };
    let normals = view(Show::Normals, true);
    // The floor's normal is +y: (0.5, 1, 0.5) as a colour.
    let floor = normals.get_pixel(80, 115);
    assert_eq!(floor[1], 255, "{floor:?}");
    assert!((floor[0] as i32 - 128).abs() <= 4 && (floor[2] as i32 - 128).abs() <= 4, "{floor:?}");
    let (reverse, standard) = (view(Show::Depth, true), view(Show::Depth, false));
    let (near, far) = (reverse.get_pixel(80, 115)[0], reverse.get_pixel(80, 62)[0]);
    assert!(near > far + 5, "nearer floor is brighter: {near} vs {far}");
    // The same distances, whichever way the z-buffer stores them.
    for (a, b) in reverse.pixels().zip(standard.pixels()) {
        assert!((a[0] as i32 - b[0] as i32).abs() <= 3, "{a:?} vs {b:?}");
    }
}

// ---- HDR and the post chain ----

/// A sphere and floor under a point light strong enough to push the floor far beyond 1.
fn bright_scene() -> Scene {
    scene(include_str!("scenes/bright.toml"))
}

fn render_post(post: Option<ashlar::raster::post::PostOptions>) -> image::RgbaImage {
    let options = RasterOptions { post, ..Default::default() };
    render_with(&bright_scene(), 160, 120, &options)
}

#[test]
fn hdr_post_chain_tone_maps_and_blooms() {
    use ashlar::raster::post::{PostOptions, Tonemap};
    let ldr = render_post(None);
    let clipped = render_post(Some(PostOptions::default()));
    // Through the HDR image with no curve is the LDR picture (up to half-float rounding).
    let flip = mean_flip(&ldr, &clipped, None);
    assert!(flip < 0.005, "HDR + clip should equal the direct LDR render: mean FLIP {flip}");
    let saturated = |img: &image::RgbaImage| img.pixels().filter(|p| p[0] == 255 && p[1] == 255).count();
    let reinhard = render_post(Some(PostOptions { tonemap: Tonemap::Reinhard, ..Default::default() }));
    eprintln!("saturated pixels: clipped {}, Reinhard {}", saturated(&clipped), saturated(&reinhard));
    assert!(saturated(&clipped) > 500, "the light should overexpose the floor when clipped");
    assert!(saturated(&reinhard) < saturated(&clipped) / 10, "Reinhard keeps the floor below white");
    let filmic = render_post(Some(PostOptions { tonemap: Tonemap::Filmic, ..Default::default() }));
    assert_golden("post-filmic", &filmic);
    assert_gap("filmic vs Reinhard", &filmic, &reinhard, &["post-filmic"]);
    let bloom =
        render_post(Some(PostOptions { tonemap: Tonemap::Filmic, exposure: -1.0, bloom: 0.8, bloom_threshold: 1.0 }));
    assert_golden("post-filmic-bloom", &bloom);
    // Above the sphere (dark background), bloom adds light that the unbloomed picture lacks.
    let dim = render_post(Some(PostOptions { tonemap: Tonemap::Filmic, exposure: -1.0, ..Default::default() }));
    let glow = |img: &image::RgbaImage| (30..50).map(|y| img.get_pixel(88, y)[0] as u32).sum::<u32>();
    eprintln!("glow above the sphere: {} with bloom, {} without", glow(&bloom), glow(&dim));
    assert!(glow(&bloom) > glow(&dim) + 20, "bloom should spill light past the sphere's edge");
    assert_gap("bloom vs none", &bloom, &dim, &["post-filmic-bloom"]);
}

#[test]
fn supersampling_averages_a_regular_grid() {
    let s = silhouette_scene(2.5);
    let ssaa = |k: u32| {
        let options = RasterOptions { ssaa: k, ..Default::default() };
        render_with(&s, 64, 64, &options)
    };
    let (one, four) = (ssaa(1), ssaa(4));
    assert_eq!(four.dimensions(), (64, 64));
    let grey = |img: &image::RgbaImage| img.pixels().filter(|p| p[0] > 10 && p[0] < 245).count();
    assert_eq!(grey(&one), 0);
    assert!(grey(&four) > 40, "4×4 supersampling should give edge pixels partial coverage: {}", grey(&four));
    // A pixel half covered is about half as bright in linear light, not in sRGB codes.
    let mid =
        four.pixels().map(|p| p[0]).filter(|&v| v > 10 && v < 245).map(|v| v as f64).sum::<f64>() / grey(&four) as f64;
    assert!(mid > 128.0, "linear-light averaging puts edge pixels above the sRGB midpoint: {mid}");
}

// ---- OBJ with MTL ----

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

const QUADS_MTL: &str =
    "newmtl red\nKa 1 0 0\nKd 0 0 0\nKs 0 0 0\n\nnewmtl checker\nKa 1 1 1\nKd 0 0 0\nmap_Kd checker.png\n";

fn mtl_scene(dir: &std::path::Path, material: &str) -> Scene {
    let text = format!(
        "[camera]\neye = [0.0, 0.0, 3.0]\nlook = [0.0, 0.0, 0.0]\n[render]\nambient = [1.0, 1.0, 1.0]\n\
         {}\n[[object]]\nshape = \"mesh\"\npath = \"quads.obj\"\n{material}\n",
        unlit("grey", "0.5, 0.5, 0.5", "")
    );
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

#[test]
fn a_missing_mtl_is_an_error_naming_it() {
    let dir = mtl_dir("missing", QUADS_MTL);
    std::fs::remove_file(dir.join("quads.mtl")).unwrap();
    let s = mtl_scene(&dir, "");
    let err = with_device(|d| common::raster(d, &s, 32, 32, &RasterOptions::default()).unwrap_err().to_string());
    assert!(err.contains("quads.mtl"), "{err}");
}

// ---- Displacement mapping ----

/// Writes the height field `h(u, v)` ∈ [0, 1] (sampled at texel centres) as a `size`² grey PNG
/// `name` in a temporary directory, and parses `text` with that directory as its source.
fn scene_with_height_map(name: &str, size: u32, h: impl Fn(f32, f32) -> f32, text: &str) -> Scene {
    let dir = std::env::temp_dir().join(format!("ashlar-height-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let at = |i: u32| (i as f32 + 0.5) / size as f32;
    let img = image::RgbaImage::from_fn(size, size, |x, y| {
        let v = (h(at(x), at(y)).clamp(0.0, 1.0) * 255.0).round() as u8;
        image::Rgba([v, v, v, 255])
    });
    img.save(dir.join(name)).unwrap();
    Scene::parse(text, name, ashlar::assets::Source::Dir(dir)).unwrap()
}

/// A plane seen from low down, displaced by a smooth bump h = exp(−8 r²) (r from the texture's
/// centre) written to a temporary height map; `edge_px` is the tessellation target.
fn displaced_render(displaced: bool, edge_px: f32) -> image::RgbaImage {
    let displacement =
        if displaced { "displacement = \"bump.png\"\ndisplacement_scale = 0.8\nwrap = \"clamp\"" } else { "" };
    let text = format!(
        "[camera]\neye = [0.0, 0.6, 4.0]\nlook = [0.0, 0.3, 0.0]\nfov_y = 45.0\n\
         [[light]]\nkind = \"directional\"\ndirection = [-0.5, -1.0, -0.3]\n\
         [[material]]\nname = \"m\"\nambient = [0.2, 0.2, 0.2]\ndiffuse = [0.7, 0.7, 0.8]\n{displacement}\n\
         [[object]]\nshape = \"plane\"\nmaterial = \"m\"\nscale = [2.0, 1.0, 2.0]\n"
    );
    let bump = |u: f32, v: f32| (-32.0 * ((u - 0.5).powi(2) + (v - 0.5).powi(2))).exp();
    let s = scene_with_height_map("bump.png", 128, bump, &text);
    let options = RasterOptions { tess_edge_px: edge_px, ..Default::default() };
    render_with(&s, 160, 120, &options)
}

#[test]
fn displacement_raises_the_surface_and_follows_the_edge_target() {
    let covered = |img: &image::RgbaImage| img.pixels().filter(|p| p[0] > 0).count();
    let (flat, fine, coarse) =
        (displaced_render(false, 8.0), displaced_render(true, 4.0), displaced_render(true, 64.0));
    eprintln!(
        "covered pixels: flat {}, displaced (4 px edges) {}, (64 px edges) {}",
        covered(&flat),
        covered(&fine),
        covered(&coarse)
    );
    // The bump rises above the plane's far edge, so more of the picture is covered.
    assert!(covered(&fine) > covered(&flat) + 300, "the bump should rise above the plane");
    // Coarse tessellation samples the bump at few points: a visibly different silhouette.
    // Coarse tessellation is a visibly different silhouette, and the golden must tell it.
    assert_golden("displacement", &fine);
    assert_gap("4 px vs 64 px edges", &fine, &coarse, &["displacement"]);
}

// ---- Bump mapping ----

/// A plane seen from straight above, lit from +x, with ripples h = ½ + ½ sin(8πu) bumped into it
/// (or not); returns the picture and the scene's half-width in world units at the plane.
fn bumped_render(bumped: bool) -> image::RgbaImage {
    let bump = if bumped { "bump = \"ripples.png\"\nbump_scale = 0.1" } else { "" };
    let text = format!(
        "[camera]\neye = [0.0, 5.0, 0.0]\nlook = [0.0, 0.0, 0.0]\nup = [0.0, 0.0, -1.0]\nfov_y = 45.0\n\
         [render]\nambient = [0.0, 0.0, 0.0]\n\
         [[light]]\nkind = \"directional\"\ndirection = [-1.0, -1.0, 0.0]\n\
         [[material]]\nname = \"m\"\ndiffuse = [0.8, 0.8, 0.8]\n{bump}\n\
         [[object]]\nshape = \"plane\"\nmaterial = \"m\"\nscale = [2.0, 1.0, 2.0]\n"
    );
    let ripples = |u: f32, _| 0.5 + 0.5 * (8.0 * std::f32::consts::PI * u).sin();
    let s = scene_with_height_map("ripples.png", 256, ripples, &text);
    render(&s, 128, 128, 0.5)
}

#[test]
fn bump_mapping_shades_ripples_facing_the_light_brighter() {
    let column_means = |img: &image::RgbaImage| -> Vec<f64> {
        // Columns 10..118 lie on the plane (|x| < 1.9 of its 2).
        (10..118).map(|x| (32..96).map(|y| img.get_pixel(x, y)[0] as f64).sum::<f64>() / 64.0).collect()
    };
    let (flat, bumped) = (column_means(&bumped_render(false)), column_means(&bumped_render(true)));
    let spread = |v: &[f64]| v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min);
    eprintln!("column brightness spread: flat {:.1}, bumped {:.1}", spread(&flat), spread(&bumped));
    assert!(spread(&flat) < 2.0 && spread(&bumped) > 20.0);
    // Where h falls towards +x the surface tilts towards the light: brighter. Column → world x
    // → u, and the slope's sign is that of cos(8πu).
    let half_width = 5.0 * 22.5f64.to_radians().tan();
    let mut agree = 0;
    let mut counted = 0;
    for (px, b) in bumped.iter().enumerate() {
        let x = ((px as f64 + 10.5) / 64.0 - 1.0) * half_width;
        let slope = (8.0 * std::f64::consts::PI * (x + 2.0) / 4.0).cos();
        if slope.abs() > 0.7 {
            counted += 1;
            agree += ((slope < 0.0) == (*b > flat[px])) as usize;
        }
    }
    assert!(agree * 10 > counted * 9, "bumps should face the light where h falls: {agree} of {counted}");
    let bumped = bumped_render(true);
    assert_golden("bump", &bumped);
    assert_gap("bumped vs flat", &bumped, &bumped_render(false), &["bump"]);
}

// ---- Environment: the procedural sky cube map ----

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
const SKY_SCENE: &str = r#"
        [camera]
        eye = [0.0, 0.0, 0.0]
        look = [0.4, 0.3, -0.8]
        fov_y = 60.0
        [render]
        background = [1.0, 0.0, 1.0]
        sky = true
        [[light]]
        kind = "directional"
        direction = [0.4, 0.3, -0.8]
        [[material]]
        name = "m"
        diffuse = [0.7, 0.2, 0.1]
        [[object]]
        shape = "sphere"
        material = "m"
        translate = [0.8, 0.6, -1.6]
        scale = 0.3
        "#;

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
