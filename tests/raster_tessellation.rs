//! Tessellation in the rasterizer (lavapipe, validation on): spheres from a screen-space error
//! bound, the silhouette that bound promises, circles, ear clipping and the other procedural shapes.

mod common;

use ashlar::raster::tessellate::{sphere_segments, ViewBound};
use common::render_at_error as render;
use common::{assert_gap, assert_golden, scene_file, silhouette_scene, small_render, stderr};
use glam::{Mat4, Vec3};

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
    ViewBound {
        eye: Vec3::new(0.0, 0.0, distance),
        fov_y_degrees: 40.0,
        near: 0.1,
        image_height: height,
        max_error_px,
        image_width: None,
    }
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

#[test]
fn render_verbose_reports_triangle_counts_per_object() {
    let o = small_render(&["-v"], &["--shading", "gouraud"]);
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(err.lines().any(|l| l.contains("object 3: sphere") && l.contains("triangles")), "{err}");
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
    let tris = ashlar::geometry::triangulate::ear_clip(&concave).expect("a simple polygon has ears");
    assert_eq!(tris.len(), 3 * (concave.len() - 2));
    let mut total = 0.0;
    for t in tris.chunks(3) {
        let a = area2(&[concave[t[0] as usize], concave[t[1] as usize], concave[t[2] as usize]]);
        assert!(a > 0.0, "every triangle keeps the polygon's counter-clockwise winding");
        total += a;
    }
    assert!((total - area2(&concave)).abs() < 1e-4, "the triangles cover the polygon exactly once");
    let bow_tie = [Vec2::new(0.0, 0.0), Vec2::new(2.0, 2.0), Vec2::new(2.0, 0.0), Vec2::new(0.0, 2.0)];
    assert!(!ashlar::geometry::triangulate::is_simple(&bow_tie), "a crossing polygon is not simple");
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
    assert_eq!(ashlar::geometry::triangulate::ear_clip(&u).map(|t| t.len()), Some(18));
}

#[test]
fn procedural_shapes_golden() {
    let s = scene_file("procedural_shapes.toml");
    let fine = render(&s, 192, 128, 0.5);
    assert_golden("procedural-shapes", &fine);
    // The golden must catch a tessellation that breaks the 0.5 px bound.
    assert_gap("0.5 px vs 4 px tessellation", &fine, &render(&s, 192, 128, 4.0), &["procedural-shapes"]);
}
