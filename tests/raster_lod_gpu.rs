//! Levels of detail on the GPU (lavapipe, validation on): the window's raster path, headless
//! (`headless::render_cameras`: one load for the scene's camera, then a frame per camera with
//! the same renderer and the same per-frame `select_levels`). A unit sphere, a cylinder seen
//! side-on and a torus, flat white (ambient only, no lights, no AA, no post) on black, are seen
//! from cameras driven with the window's own `Camera::zoom` and `Camera::orbit`, from close
//! (where the load-time cut breaks the bound) to far. For each frame every pixel centre's coverage is
//! computed analytically (its ray, through the camera's exact projection in f64, against the
//! true solid) and compared with the drawn one: every pixel that differs lies within E px of the
//! analytic outline (for the torus, which has no closed-form outline, of the outline found
//! numerically from that coverage). And the triangles drawn fall with distance.
//!
//! Why the silhouette keeps the bound: it is taken at the nearest point's distance d − r, while
//! the outline lies further off. For the sphere, a mesh within s of it lies outside the sphere
//! of radius r − s, whose outline is inside by K d² / (d² − r²)^(3/2) · s, under K s / (d − r)
//! (the bound) for every d ≥ 1.2 r; the closest camera here is at 3.15 r. The torus's cut holds
//! the sum of its two circles' sagittas (its mesh's distance from the torus, either side) to the
//! bound at the nearest point's distance d − R − r, nearer than any point of its outline.

mod common;

use ashlar::geometry::camera::{perspective_reverse_z, view_matrix, Camera};
use ashlar::headless::render_cameras;
use ashlar::raster::offscreen::Drawn;
use ashlar::raster::pass::RasterOptions;
use ashlar::raytrace::cpu::ray::Ray;
use ashlar::raytrace::cpu::torus::Torus;
use ashlar::scene::{Scene, Shape};
use common::{silhouette_shape_scene, with_device};
use glam::{DMat4, DVec2, DVec3};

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

/// The shapes whose coverage is analytic, at the origin, which every camera here looks at.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Solid {
    /// The unit sphere.
    Sphere,
    /// Radius 1, y from −1 to 1, with caps; seen side-on (the eye at y = 0).
    Cylinder,
    /// About the y axis: ring (major) radius R, tube (minor) radius r.
    Torus { major: f64, minor: f64 },
}

impl Solid {
    /// The solid the scene's one object is: its radii exactly as the scene gives them.
    fn of(scene: &Scene) -> Self {
        match scene.objects[0].shape {
            Shape::Sphere => Solid::Sphere,
            Shape::Cylinder { caps: true } => Solid::Cylinder,
            Shape::Torus { major, minor } => Solid::Torus { major: major as f64, minor: minor as f64 },
            ref other => panic!("no analytic coverage for {other:?}"),
        }
    }

    /// How far outside the outline its mesh may be drawn, in pixels. An inscribed mesh (sphere,
    /// cylinder: every chord inside its circle) only by the rasterizer's snapping. The torus's
    /// mesh is not inscribed on the hole's side: there its ring chords, of circles of radius down
    /// to R − r, lie in the hole by up to sagitta(R − r, N) = (R − r)/(R + r) · sagitta(R + r, N),
    /// and the cut holds sagitta(R + r, N) to half the bound (at the nearest point's distance,
    /// which the hole is no nearer than): (R − r)/(R + r) · 0.25 px, 0.15 px for this torus.
    fn outside_px(&self) -> f64 {
        match *self {
            Solid::Torus { major, minor } => (major - minor) / (major + minor) * BOUND_PX / 2.0 + MARGIN_PX,
            Solid::Sphere | Solid::Cylinder => MARGIN_PX,
        }
    }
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

/// The centre of pixel (x, y), in pixels.
fn centre(x: u32, y: u32) -> DVec2 {
    DVec2::new(x as f64 + 0.5, y as f64 + 0.5)
}

/// The direction of the ray through the picture's point `p` (in pixels): `p` unprojected to the
/// near plane (depth 1 under reverse-Z).
fn ray_through(cam: &Camera, p: DVec2) -> DVec3 {
    let ndc = (2.0 * p / SIZE as f64 - 1.0).extend(1.0).extend(1.0);
    let p = clip(cam).inverse() * ndc;
    (p.truncate() / p.w - cam.eye).normalize()
}

/// Whether the ray through the picture's point `p` hits the true solid.
fn analytic_covers(solid: Solid, cam: &Camera, p: DVec2) -> bool {
    let (o, v) = (cam.eye, ray_through(cam, p));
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
        // The quartic (x²+y²+z²+R²−r²)² − 4R²(x²+z²) has a root t > 0, by the ray tracer's f64
        // reference solve (`Torus::roots_robust`: the line recentred at its point nearest the
        // centre and scaled into the unit ball, every coefficient O(1), the roots isolated by the
        // derivative's and bracketed). So a grazing ray counts as a hit exactly when the
        // quartic's minimum between its critical points is ≤ 0; near the tube's surface the
        // quartic is 8Rρ r (q − r) (q the distance from the ring circle, ρ from the axis), so its
        // rounding (~1e-15 in the scaled frame) moves the decision by ~1e-15 units, under 1e-9 px
        // at every camera here. `marched_covers` checks it on a lattice by another method.
        Solid::Torus { major, minor } => {
            let (roots, n) = Torus::new(DVec3::ZERO, major, minor, 0).roots_robust(&Ray::new(o, v));
            roots[..n].iter().any(|&t| t > 0.0)
        }
    }
}

/// The torus's exact signed distance: length(vec2(length(p.xz) − R, p.y)) − r.
fn torus_distance(p: DVec3, major: f64, minor: f64) -> f64 {
    DVec2::new(DVec2::new(p.x, p.z).length() - major, p.y).length() - minor
}

/// Sphere tracing's hit tolerance (units), and its most steps before it gives up.
const MARCH_EPSILON: f64 = 1e-9;
const MARCH_STEPS: usize = 2000;

/// Whether the ray through `p` hits the torus, by sphere tracing its signed distance (which is
/// 1-Lipschitz, so a step of that distance never passes the surface): `Some(false)` once the
/// ray has left the bounding sphere, `Some(true)` within `MARCH_EPSILON` of the surface (a ray
/// that misses by less, under 1e-6 px from the outline, would be called a hit), `None` when a
/// grazing ray has not decided within `MARCH_STEPS`.
fn marched_covers(major: f64, minor: f64, cam: &Camera, p: DVec2) -> Option<bool> {
    let (o, v) = (cam.eye, ray_through(cam, p));
    let mut t = 0.0;
    let far = o.length() + major + minor;
    for _ in 0..MARCH_STEPS {
        let s = torus_distance(o + t * v, major, minor);
        if s < MARCH_EPSILON {
            return Some(true);
        }
        t += s;
        if t > far {
            return Some(false);
        }
    }
    None
}

/// Directions of the outward search for the nearest change of coverage, its step and its
/// bisection's tolerance (pixels), and how far it looks.
const SEARCH_DIRECTIONS: usize = 256;
const SEARCH_STEP_PX: f64 = 1.0 / 16.0;
const SEARCH_TOLERANCE_PX: f64 = 1e-6;
const SEARCH_REACH_PX: f64 = 16.0;

/// The distance in pixels from `p` to the outline of what `covers`, negative inside, where the
/// outline has no closed form (the torus: outer and, from above, inner outline alike): along
/// each of `SEARCH_DIRECTIONS` directions, step out until coverage changes, bisect that step,
/// and take the least distance. Each direction only searches up to the best so far.
///
/// Error bound: the result is the far end of a bisected bracket that holds a change, so it
/// never lies below the true distance d (less than `SEARCH_TOLERANCE_PX`). It exceeds d by at
/// most d (1/cos(π/K) − 1) for K directions (the nearest direction is within π/K of the
/// outline's normal, and the outline is straight to that order at under a pixel: 7.5e-5 d at
/// K = 256) plus the tolerance, unless a sliver of coverage (or of a gap) thinner than the
/// step along every near direction is stepped over, which can only make it larger. So a pass
/// of "within E" is never the search's doing; and at most `SEARCH_REACH_PX`.
fn searched_distance(covers: impl Fn(DVec2) -> bool, p: DVec2) -> f64 {
    let inside = covers(p);
    let mut best = SEARCH_REACH_PX;
    for k in 0..SEARCH_DIRECTIONS {
        let angle = std::f64::consts::TAU * k as f64 / SEARCH_DIRECTIONS as f64;
        let dir = DVec2::new(angle.cos(), angle.sin());
        let mut near = 0.0;
        while near < best {
            let far = (near + SEARCH_STEP_PX).min(best);
            if covers(p + far * dir) != inside {
                let (mut a, mut b) = (near, far);
                while b - a > SEARCH_TOLERANCE_PX {
                    let m = 0.5 * (a + b);
                    if covers(p + m * dir) != inside {
                        b = m;
                    } else {
                        a = m;
                    }
                }
                best = b;
                break;
            }
            near = far;
        }
    }
    if inside {
        -best
    } else {
        best
    }
}

/// The outline of a ball of `radius` about the look point: a circle about the image centre of
/// radius K tan(asin(radius/d)), K = H / (2 tan(fov/2)) the pixels per unit of tangent (pixels
/// are square).
fn ball_radius(cam: &Camera, radius: f64) -> f64 {
    let d = (cam.eye - cam.look).length();
    SIZE as f64 / (2.0 * (cam.fov_y.to_radians() * 0.5).tan()) * (radius / d).asin().tan()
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

/// Ring-circle samples for the torus's picture extent.
const RING_SAMPLES: usize = 4096;

/// How far the torus's picture keeps from the picture's edges, in pixels. The torus is the union
/// of the balls of radius r about its ring circle; in viewing coordinates (look along +z) a
/// ball at c spans, along the picture's x, the directions between its two tangent lines from
/// the eye in the xz-plane, out to angle atan2(|c_x|, c_z) + asin(r / |(c_x, c_z)|) (and the
/// same in y). The largest over `RING_SAMPLES` ring points: smooth in φ, so the sampled
/// maximum is short of the true one by under 1e-4 px (its second derivative, ~100 px, times
/// (π/4096)²/2).
fn torus_margin(cam: &Camera, major: f64, minor: f64) -> f64 {
    let view = view_matrix(cam.eye, cam.look, cam.up);
    let k = SIZE as f64 / (2.0 * (cam.fov_y.to_radians() * 0.5).tan());
    let reach = (0..RING_SAMPLES)
        .flat_map(|i| {
            let phi = std::f64::consts::TAU * i as f64 / RING_SAMPLES as f64;
            let c = view.transform_point3(DVec3::new(major * phi.cos(), 0.0, -major * phi.sin()));
            [c.x, c.y].map(|lateral| {
                let angle = lateral.abs().atan2(c.z) + (minor / lateral.hypot(c.z)).asin();
                k * angle.tan()
            })
        })
        .fold(0.0, f64::max);
    SIZE as f64 / 2.0 - reach
}

/// The outline of `solid` at one camera.
enum Outline {
    Circle(f64),
    Polygon(Vec<DVec2>),
    /// No closed form (the torus): searched for from the coverage; `margin` as `torus_margin`.
    Searched {
        solid: Solid,
        cam: Camera,
        margin: f64,
    },
}

impl Outline {
    fn new(solid: Solid, cam: &Camera) -> Self {
        match solid {
            Solid::Sphere => Outline::Circle(ball_radius(cam, 1.0)),
            Solid::Cylinder => Outline::Polygon(cylinder_outline(cam)),
            Solid::Torus { major, minor } => {
                Outline::Searched { solid, cam: cam.clone(), margin: torus_margin(cam, major, minor) }
            }
        }
    }

    /// The distance of pixel (x, y)'s centre from the outline, in pixels, negative inside.
    fn signed_distance(&self, x: u32, y: u32) -> f64 {
        let p = centre(x, y);
        match self {
            Outline::Circle(r) => p.distance(DVec2::splat(SIZE as f64 / 2.0)) - r,
            Outline::Polygon(outline) => polygon_signed_distance(outline, p),
            Outline::Searched { solid, cam, .. } => searched_distance(|q| analytic_covers(*solid, cam, q), p),
        }
    }

    /// How far the outline keeps from the picture's edges, in pixels.
    fn margin(&self) -> f64 {
        let half = SIZE as f64 / 2.0;
        match self {
            Outline::Circle(r) => half - r,
            Outline::Searched { margin, .. } => *margin,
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
    /// none but for the rasterizer's snapping: `Solid::outside_px`).
    outside_px: f64,
    /// Lattice pixels where the torus's march did not decide (grazing rays).
    undecided: usize,
}

fn compare(drawn: &Drawn, solid: Solid, cam: &Camera) -> Mismatch {
    let img = &drawn.image;
    assert_eq!(img.dimensions(), (SIZE, SIZE));
    let outline = Outline::new(solid, cam);
    let mut m = Mismatch { worst_px: 0.0, differing: 0, outside_px: 0.0, undecided: 0 };
    for (x, y, p) in img.enumerate_pixels() {
        // No AA, no lights: a pixel is the background or the material, nothing between.
        assert!(p[0] == p[1] && p[1] == p[2] && (p[0] == 0 || p[0] == 255), "pixel ({x}, {y}) is {p:?}");
        let truth = analytic_covers(solid, cam, centre(x, y));
        let differs = truth != (p[0] == 255);
        let lattice = x % 4 == 0 && y % 4 == 0;
        // The torus's coverage against sphere tracing, where that decides (its searched outline
        // agrees with its coverage by construction).
        if let (true, Solid::Torus { major, minor }) = (lattice, solid) {
            match marched_covers(major, minor, cam, centre(x, y)) {
                Some(marched) => {
                    assert_eq!(truth, marched, "{solid:?}: pixel ({x}, {y}): the quartic and the march disagree")
                }
                None => m.undecided += 1,
            }
        }
        // The ray and the outline agree, away from it (a check of the outline's formula): at
        // every differing pixel and on a lattice of the others (the polygon costs too much for all).
        if differs || (lattice && !matches!(outline, Outline::Searched { .. })) {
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
/// which its whole outline is in the picture: 3.15 for the sphere, 4.36 for the cylinder, 3.71
/// for the torus, whose picture comes 2.25 px from the edge there, its bounding ball's 1.99 px)
/// and pitch (the torus's climbs to 0.8 rad, so that the hole shows: from above about
/// asin(r/R) = 0.25 rad), and how many times fewer triangles it must draw furthest out than
/// closest in.
const SOLIDS: [(&str, usize, f64, u64); 3] = [("sphere", 10, 0.15, 10), ("cylinder", 8, 0.0, 4), ("torus", 9, 0.2, 10)];

#[test]
fn driven_camera_keeps_the_silhouette_within_the_bound_on_the_gpu() {
    for (shape, inward, pitch, shed) in SOLIDS {
        let scene = silhouette_shape_scene(shape, LOAD_DISTANCE);
        assert_eq!(scene.camera.eye, DVec3::new(0.0, 0.0, LOAD_DISTANCE as f64));
        let solid = Solid::of(&scene);
        let path = driven_path(&scene.camera, inward, pitch);
        let close = path.iter().min_by(|a, b| distance(a).total_cmp(&distance(b))).unwrap().clone();
        let (chain, load_time) = with_device(|device| {
            let chain = render_cameras(device, &scene, SIZE, SIZE, &options(true), &path).unwrap();
            // The load-time cut alone, as a headless render makes it: at its own camera, then close.
            let cameras = [scene.camera.clone(), close.clone()];
            let load_time = render_cameras(device, &scene, SIZE, SIZE, &options(false), &cameras).unwrap();
            (chain, load_time)
        });

        let (mut steps, mut open_hole): (Vec<(f64, u64)>, usize) = (Vec::new(), 0);
        for (cam, drawn) in path.iter().zip(&chain) {
            let d = distance(cam);
            // The torus's hole shows where the ray through the picture's centre (and the hole's)
            // misses it: from above asin(r/R) = 0.25 rad.
            if matches!(solid, Solid::Torus { .. }) && !analytic_covers(solid, cam, DVec2::splat(SIZE as f64 / 2.0)) {
                open_hole += 1;
            }
            // Every frame tests the whole silhouette: the outline lies inside the picture.
            let margin = Outline::new(solid, cam).margin();
            assert!(margin > 2.0, "{shape} at {d:.2}: the outline comes {margin:.1} px from the edge");
            let m = compare(drawn, solid, cam);
            let elevation = (cam.eye.y / d).asin();
            eprintln!(
                "{shape} at {d:6.2}, elevation {elevation:5.2}: {:6} triangles, {:4} pixels differ, worst {:.4} px (outside by {:.4}){}",
                drawn.triangles,
                m.differing,
                m.worst_px,
                m.outside_px,
                if m.undecided > 0 { format!(", {} undecided by the march", m.undecided) } else { String::new() }
            );
            assert!(m.worst_px <= E_PX, "{shape} at {d:.2}: a pixel {:.4} px from the outline differs", m.worst_px);
            // The march's check is not vacuous: it decides all but the few grazing rays.
            assert!(m.undecided <= 16, "{shape} at {d:.2}: the march left {} lattice pixels undecided", m.undecided);
            assert!(m.outside_px <= solid.outside_px(), "{shape} at {d:.2}: drawn {:.4} px outside", m.outside_px);
            steps.push((d, drawn.triangles));
        }
        if matches!(solid, Solid::Torus { .. }) {
            eprintln!("{shape}: the hole shows in {open_hole} of {} frames", path.len());
            assert!(2 * open_hole >= path.len(), "{shape}: the hole shows in only {open_hole} frames");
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

/// The outline search and the torus's coverage against a closed form: seen from a point on its
/// axis the torus's outline is two circles about the picture's centre (every ray lies in a
/// plane through the axis, which cuts the tube in two discs of radius r at distance R from it;
/// from height h the rays tangent to the near one leave the axis at atan(R/h) ± asin(r/√(R²+h²))),
/// the outer one and the hole's. No GPU.
#[test]
fn the_outline_search_finds_both_circles_of_the_torus_seen_from_its_axis() {
    let scene = silhouette_shape_scene("torus", LOAD_DISTANCE);
    let solid = Solid::of(&scene);
    let Solid::Torus { major, minor } = solid else { unreachable!() };
    let h = 8.0;
    let cam = Camera { eye: DVec3::new(0.0, h, 0.0), up: DVec3::NEG_Z, ..scene.camera.clone() };
    let k = SIZE as f64 / (2.0 * (cam.fov_y.to_radians() * 0.5).tan());
    let (axis, half) = ((major / h).atan(), (minor / major.hypot(h)).asin());
    let (inner, outer) = (k * (axis - half).tan(), k * (axis + half).tan());
    let exact = |p: DVec2| {
        let rho = p.distance(DVec2::splat(SIZE as f64 / 2.0));
        (rho - outer).max(inner - rho)
    };
    let (mut searched, mut worst) = (0, 0.0f64);
    for y in 0..SIZE {
        for x in 0..SIZE {
            let (p, sd) = (centre(x, y), exact(centre(x, y)));
            if sd.abs() > 1e-6 {
                assert_eq!(analytic_covers(solid, &cam, p), sd < 0.0, "pixel ({x}, {y}) {sd} px from the circles");
            }
            // Pixel centres within a pixel of either circle, every third.
            if sd.abs() < 1.0 && (x + y) % 3 == 0 {
                let found = searched_distance(|q| analytic_covers(solid, &cam, q), p);
                // The bound of `searched_distance`, plus the circles' curvature over the small
                // angle π/K (under 1e-5 px at a radius of 30 px).
                let bound = sd.abs() * (1.0 / (std::f64::consts::PI / SEARCH_DIRECTIONS as f64).cos() - 1.0);
                // Never below the true distance (less the tolerance), above it by at most that.
                let over = found.abs() - sd.abs();
                assert!(
                    found.signum() == sd.signum() && over >= -SEARCH_TOLERANCE_PX && over <= bound + 1e-5,
                    "pixel ({x}, {y}): searched {found} px, exact {sd}"
                );
                searched += 1;
                worst = worst.max(over.abs());
            }
        }
    }
    eprintln!("circles of {inner:.2} and {outer:.2} px: {searched} pixels searched, worst error {worst:.2e} px");
    assert!(searched > 200, "{searched} pixels searched");
}
