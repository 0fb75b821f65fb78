//! Levels of detail on the GPU (lavapipe, validation on): the window's raster path, headless
//! (`headless::render_cameras`: one load for the scene's camera, then a frame per camera with
//! the same renderer and the same per-frame `select_levels`). A unit sphere and a cylinder seen
//! side-on, flat white (ambient only, no lights, no AA, no post) on black, are seen from cameras
//! driven with the window's own `Camera::zoom` and `Camera::orbit`, from close (where the
//! load-time cut breaks the bound) to far. For each frame every pixel centre's coverage is
//! computed analytically (its ray, through the camera's exact projection in f64, against the
//! true solid) and compared with the drawn one: every pixel that differs lies within E px of the
//! analytic outline. And the triangles drawn fall with distance.
//!
//! Why the silhouette keeps the bound: it is taken at the nearest point's distance d − r, while
//! the outline lies further off. For the sphere, a mesh within s of it lies outside the sphere
//! of radius r − s, whose outline is inside by K d² / (d² − r²)^(3/2) · s, under K s / (d − r)
//! (the bound) for every d ≥ 1.2 r; the closest camera here is at 3.15 r.

mod common;

use ashlar::geometry::camera::{perspective_reverse_z, view_matrix, Camera};
use ashlar::headless::render_cameras;
use ashlar::raster::offscreen::Drawn;
use ashlar::raster::pass::RasterOptions;
use common::{silhouette_shape_scene, with_device};
use glam::{DMat4, DVec2, DVec3, DVec4};

const SIZE: u32 = 256;
/// The distance of the scene's camera, where the scene is loaded (and the load-time cut made).
const LOAD_DISTANCE: f32 = 16.0;
/// The tessellation bound (the default `--max-error`).
const BOUND_PX: f64 = 0.5;
/// What rasterization adds to the bound: lavapipe snaps vertices to 1/256 px (8 subpixel bits),
/// so an edge moves by at most 1/512 px, and f32 positions of a few hundred pixels round by
/// ~1e-5 px. 0.01 px is 5× the snap; the worst distances measured are in docs/raster.md.
const MARGIN_PX: f64 = 0.01;
const E_PX: f64 = BOUND_PX + MARGIN_PX;

/// The shapes whose outline is analytic, at the origin, which every camera here looks at.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Solid {
    /// The unit sphere.
    Sphere,
    /// Radius 1, y from −1 to 1, with caps; seen side-on (the eye at y = 0).
    Cylinder,
}

/// The camera's projection · view, in f64: the matrices the rasterizer uses.
fn clip(cam: &Camera) -> DMat4 {
    perspective_reverse_z(cam.fov_y, 1.0, cam.near) * view_matrix(cam.eye, cam.look, cam.up)
}

/// A world point in pixels (from the top left).
fn project(cam: &Camera, p: DVec3) -> DVec2 {
    let c = clip(cam) * p.extend(1.0);
    (c.truncate().truncate() / c.w + 1.0) * (SIZE as f64 / 2.0)
}

/// The direction of the ray through the centre of pixel (x, y): the pixel centre unprojected to
/// the near plane (depth 1 under reverse-Z).
fn pixel_ray(cam: &Camera, x: u32, y: u32) -> DVec3 {
    let ndc =
        DVec4::new(2.0 * (x as f64 + 0.5) / SIZE as f64 - 1.0, 2.0 * (y as f64 + 0.5) / SIZE as f64 - 1.0, 1.0, 1.0);
    let p = clip(cam).inverse() * ndc;
    (p.truncate() / p.w - cam.eye).normalize()
}

/// Whether that ray hits the true solid.
fn analytic_covers(solid: Solid, cam: &Camera, x: u32, y: u32) -> bool {
    let (o, v) = (cam.eye, pixel_ray(cam, x, y));
    match solid {
        // |o + t v|² = 1 has a root t > 0.
        Solid::Sphere => {
            let b = o.dot(v);
            b * b - (o.length_squared() - 1.0) >= 0.0 && b < 0.0
        }
        // The ray enters the infinite cylinder x² + z² = 1 at t > 0 with |y| ≤ 1. From an eye
        // between the caps' planes a ray reaches a cap only through the side, so that is all.
        Solid::Cylinder => {
            let (a, b, c) = (v.x * v.x + v.z * v.z, o.x * v.x + o.z * v.z, o.x * o.x + o.z * o.z - 1.0);
            let disc = b * b - a * c;
            let t = (-b - disc.max(0.0).sqrt()) / a;
            disc >= 0.0 && t > 0.0 && (o.y + t * v.y).abs() <= 1.0
        }
    }
}

/// The sphere's outline: a circle about the image centre of radius K tan(asin(1/d)),
/// K = H / (2 tan(fov/2)) the pixels per unit of tangent (pixels are square).
fn sphere_radius(cam: &Camera) -> f64 {
    let d = (cam.eye - cam.look).length();
    SIZE as f64 / (2.0 * (cam.fov_y.to_radians() * 0.5).tan()) * (1.0 / d).asin().tan()
}

/// Arc samples of the cylinder's outline: its chords' sagitta (≤ 120 px · (π/4096)²/8 < 1e-4 px)
/// is what the distance to the outline rounds by.
const ARC_SAMPLES: usize = 4096;

/// The cylinder's outline in pixels, a closed polygon. The picture of the cylinder is the convex
/// hull of its two rims' pictures: the near arc of each rim, between the points where the lines
/// from the eye touch the circle (p · e = 1 in the xz-plane: angles θ_e ± acos(1/|e|)), joined
/// by the pictures of the two vertical lines through those points (straight, exactly).
fn cylinder_outline(cam: &Camera) -> Vec<DVec2> {
    let e = DVec2::new(cam.eye.x, cam.eye.z);
    let (centre, half) = (e.y.atan2(e.x), (1.0 / e.length()).acos());
    let arc = |y: f64| {
        (0..=ARC_SAMPLES).map(move |i| {
            let phi = centre - half + 2.0 * half * i as f64 / ARC_SAMPLES as f64;
            DVec3::new(phi.cos(), y, phi.sin())
        })
    };
    let upper: Vec<DVec3> = arc(1.0).collect();
    let lower: Vec<DVec3> = arc(-1.0).collect();
    upper.into_iter().chain(lower.into_iter().rev()).map(|p| project(cam, p)).collect()
}

/// The distance from `p` to the closed polygon `outline`, negative inside (even-odd rule).
fn polygon_signed_distance(outline: &[DVec2], p: DVec2) -> f64 {
    let (mut nearest, mut inside) = (f64::MAX, false);
    for (i, &a) in outline.iter().enumerate() {
        let b = outline[(i + 1) % outline.len()];
        let t = ((p - a).dot(b - a) / (b - a).length_squared().max(1e-300)).clamp(0.0, 1.0);
        nearest = nearest.min(p.distance(a + t * (b - a)));
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x) {
            inside = !inside;
        }
    }
    if inside {
        -nearest
    } else {
        nearest
    }
}

/// The analytic outline of `solid` at one camera.
enum Outline {
    Circle(f64),
    Polygon(Vec<DVec2>),
}

impl Outline {
    fn new(solid: Solid, cam: &Camera) -> Self {
        match solid {
            Solid::Sphere => Outline::Circle(sphere_radius(cam)),
            Solid::Cylinder => Outline::Polygon(cylinder_outline(cam)),
        }
    }

    /// The distance of pixel (x, y)'s centre from the outline, in pixels, negative inside.
    fn signed_distance(&self, x: u32, y: u32) -> f64 {
        let p = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
        match self {
            Outline::Circle(r) => p.distance(DVec2::splat(SIZE as f64 / 2.0)) - r,
            Outline::Polygon(outline) => polygon_signed_distance(outline, p),
        }
    }

    /// How far the outline keeps from the picture's edges, in pixels.
    fn margin(&self) -> f64 {
        let half = SIZE as f64 / 2.0;
        match self {
            Outline::Circle(r) => half - r,
            Outline::Polygon(outline) => {
                outline.iter().map(|p| half - (*p - half).abs().max_element()).fold(f64::MAX, f64::min)
            }
        }
    }
}

/// One frame against the analytic solid.
struct Mismatch {
    /// The largest distance from the outline of a pixel whose coverage differs (0 when none).
    worst_px: f64,
    differing: usize,
    /// The largest distance outside the outline of a pixel drawn there (an inscribed mesh draws
    /// none but for the rasterizer's snapping).
    outside_px: f64,
}

fn compare(drawn: &Drawn, solid: Solid, cam: &Camera) -> Mismatch {
    let img = &drawn.image;
    assert_eq!(img.dimensions(), (SIZE, SIZE));
    let outline = Outline::new(solid, cam);
    let mut m = Mismatch { worst_px: 0.0, differing: 0, outside_px: 0.0 };
    for (x, y, p) in img.enumerate_pixels() {
        // No AA, no lights: a pixel is the background or the material, nothing between.
        assert!(p[0] == p[1] && p[1] == p[2] && (p[0] == 0 || p[0] == 255), "pixel ({x}, {y}) is {p:?}");
        let truth = analytic_covers(solid, cam, x, y);
        let differs = truth != (p[0] == 255);
        // The ray and the outline agree, away from it (a check of the outline's formula): at
        // every differing pixel and on a lattice of the others (the polygon costs too much for all).
        if differs || (x % 4 == 0 && y % 4 == 0) {
            let sd = outline.signed_distance(x, y);
            if sd.abs() > 1e-6 {
                assert_eq!(truth, sd < 0.0, "{solid:?}: pixel ({x}, {y}) {sd} px from the outline");
            }
            if differs {
                m.differing += 1;
                m.worst_px = m.worst_px.max(sd.abs());
                if !truth {
                    m.outside_px = m.outside_px.max(sd);
                }
            }
        }
    }
    m
}

fn options(levels_of_detail: bool) -> RasterOptions {
    RasterOptions { max_error_px: BOUND_PX as f32, levels_of_detail, ..Default::default() }
}

/// The window's drag and wheel: from the scene's camera, zoomed in by `inward` steps of 0.85
/// with an orbit step each frame (`pitch`ing too, for the sphere; the cylinder stays side-on),
/// then out by 14 steps of 1.25.
fn driven_path(start: &Camera, inward: usize, pitch: f64) -> Vec<Camera> {
    let mut cam = start.clone();
    let mut path = vec![cam.clone()];
    let zooms = std::iter::repeat_n(0.85, inward).chain(std::iter::repeat_n(1.25, 14));
    for (i, zoom) in zooms.enumerate() {
        cam.zoom(zoom);
        cam.orbit(0.3, if i % 8 < 4 { pitch } else { -pitch });
        path.push(cam.clone());
    }
    path
}

fn distance(cam: &Camera) -> f64 {
    (cam.eye - cam.look).length()
}

/// Each solid: its scene's shape, its path's zoom-in steps (down to the closest distance at
/// which its whole outline is in the picture: 3.15 for the sphere, 4.36 for the cylinder) and
/// pitch, and how many times fewer triangles it must draw furthest out than closest in.
const SOLIDS: [(Solid, &str, usize, f64, u64); 2] =
    [(Solid::Sphere, "sphere", 10, 0.15, 10), (Solid::Cylinder, "cylinder", 8, 0.0, 4)];

#[test]
fn driven_camera_keeps_the_silhouette_within_the_bound_on_the_gpu() {
    for (solid, shape, inward, pitch, shed) in SOLIDS {
        let scene = silhouette_shape_scene(shape, LOAD_DISTANCE);
        assert_eq!(scene.camera.eye, DVec3::new(0.0, 0.0, LOAD_DISTANCE as f64));
        let path = driven_path(&scene.camera, inward, pitch);
        let close = path.iter().min_by(|a, b| distance(a).total_cmp(&distance(b))).unwrap().clone();
        let (chain, load_time) = with_device(|device| {
            let chain = render_cameras(device, &scene, SIZE, SIZE, &options(true), &path).unwrap();
            // The load-time cut alone, as a headless render makes it: at its own camera, then close.
            let cameras = [scene.camera.clone(), close.clone()];
            let load_time = render_cameras(device, &scene, SIZE, SIZE, &options(false), &cameras).unwrap();
            (chain, load_time)
        });

        let mut steps: Vec<(f64, u64)> = Vec::new();
        for (cam, drawn) in path.iter().zip(&chain) {
            let d = distance(cam);
            // Every frame tests the whole silhouette: the outline lies inside the picture.
            let margin = Outline::new(solid, cam).margin();
            assert!(margin > 2.0, "{shape} at {d:.2}: the outline comes {margin:.1} px from the edge");
            let m = compare(drawn, solid, cam);
            eprintln!(
                "{shape} at {d:6.2}: {:6} triangles, {:4} pixels differ, worst {:.4} px (outside by {:.4})",
                drawn.triangles, m.differing, m.worst_px, m.outside_px
            );
            assert!(m.worst_px <= E_PX, "{shape} at {d:.2}: a pixel {:.4} px from the outline differs", m.worst_px);
            assert!(m.outside_px <= MARGIN_PX, "{shape} at {d:.2}: drawn {:.4} px outside", m.outside_px);
            steps.push((d, drawn.triangles));
        }
        // The levels follow the camera: never more triangles further away, far fewer far than close.
        steps.sort_by(|a, b| a.0.total_cmp(&b.0));
        for w in steps.windows(2) {
            assert!(w[1].1 <= w[0].1, "{shape}: {} triangles at {:.2} but {} at {:.2}", w[0].1, w[0].0, w[1].1, w[1].0);
        }
        let (near, far) = (steps[0], steps[steps.len() - 1]);
        eprintln!("{shape}: {} triangles at {:.2}, {} at {:.1}", near.1, near.0, far.1, far.0);
        assert!(near.1 >= shed * far.1, "{shape}: zooming out should shed triangles ({} → {})", near.1, far.1);

        // At the scene's camera the chain draws the load-time cut itself: the same triangles,
        // the same picture.
        assert_eq!(chain[0].triangles, load_time[0].triangles, "{shape}");
        assert!(chain[0].image == load_time[0].image, "{shape}: the first camera's picture changed with the chain");
        // And the check can fail: the load-time cut seen close breaks the bound.
        let m = compare(&load_time[1], solid, &close);
        eprintln!(
            "{shape}: the load-time cut ({} triangles) at {:.2}: {} pixels differ, worst {:.4} px",
            load_time[1].triangles,
            distance(&close),
            m.differing,
            m.worst_px
        );
        assert!(m.worst_px > E_PX, "{shape}: the load-time cut close up should break the bound ({:.4} px)", m.worst_px);
    }
}
