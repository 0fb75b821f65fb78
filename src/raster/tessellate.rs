//! Procedural shapes tessellated no finer than the picture needs.
//!
//! A circle of radius r cut into N chords deviates from its chords by at most the sagitta
//! s = r(1 − cos(π/N)). Seen from distance d with a vertical field of view fov in an image H pixels
//! high, one world unit covers H / (2 d tan(fov/2)) pixels, so the smallest N with s (in
//! pixels) under `--max-error` is N = ⌈π / acos(1 − ε/r)⌉, ε the error bound in world units.
//! The distance used is to the nearest point of the object's bounding sphere, so the bound holds
//! for every part of the object; the object-space tolerance divides by the model matrix's largest
//! scale, which no part of the object exceeds.

use glam::{Mat4, Vec2, Vec3};

use crate::error::UserError;
use crate::geometry::camera::Camera;
use crate::geometry::mesh::MeshData;
use crate::geometry::triangulate;
use crate::scene::{polygon_normal, Shape};

/// The default `--max-error`, in pixels.
pub const DEFAULT_MAX_ERROR_PX: f32 = 0.5;
/// No circle gets more chords than this (a camera inside an object would otherwise ask for an
/// unbounded number).
pub const MAX_SEGMENTS: u32 = 512;
pub const MIN_SEGMENTS: u32 = 3;

/// What the error bound is measured against.
#[derive(Clone, Copy, Debug)]
pub struct ViewBound {
    pub eye: Vec3,
    pub fov_y_degrees: f64,
    pub near: f64,
    pub image_height: u32,
    pub max_error_px: f32,
    /// The image's width, where the front end knows it (the shadow maps' `auto` resolution
    /// reads it; None: the scene's aspect ratio at `image_height`).
    pub image_width: Option<u32>,
}

impl ViewBound {
    pub fn new(camera: &Camera, image_height: u32, max_error_px: f32) -> Self {
        Self {
            eye: camera.eye.as_vec3(),
            fov_y_degrees: camera.fov_y,
            near: camera.near,
            image_height,
            max_error_px,
            image_width: None,
        }
    }

    /// The same bound, for an image `width` pixels wide.
    pub fn with_width(self, width: u32) -> Self {
        Self { image_width: Some(width), ..self }
    }

    /// Pixels per world unit at distance `d` along the view (the perspective scale H / (2 d tan(fov/2))).
    pub fn pixels_per_unit(&self, d: f64) -> f64 {
        self.image_height as f64 / (2.0 * d.max(self.near) * (self.fov_y_degrees.to_radians() * 0.5).tan())
    }

    /// The largest object-space deviation allowed for an object placed by `model` whose
    /// object-space bounding sphere (about the origin) has radius `bound`.
    pub fn object_tolerance(&self, model: &Mat4, bound: f32) -> f64 {
        let scale = max_scale(model) as f64;
        let centre = model.transform_point3(Vec3::ZERO);
        let d = (centre.distance(self.eye) as f64 - bound as f64 * scale).max(self.near);
        self.max_error_px as f64 / self.pixels_per_unit(d) / scale
    }
}

/// The longest a unit vector can become under the model's 3×3 (bounded by its largest column).
pub fn max_scale(model: &Mat4) -> f32 {
    let m = glam::Mat3::from_mat4(*model);
    m.x_axis.length().max(m.y_axis.length()).max(m.z_axis.length())
}

/// The sagitta of one of N equal chords of a circle of radius r: r(1 − cos(π/N)).
pub fn sagitta(radius: f64, n: u32) -> f64 {
    radius * (1.0 - (std::f64::consts::PI / n as f64).cos())
}

/// The fewest chords whose half-angle keeps the deviation under `tolerance`, scaled by
/// `angle_factor` (the sphere's quads are cut along diagonals √2 longer than their edges).
fn segments_for(radius: f64, tolerance: f64, angle_factor: f64) -> u32 {
    if tolerance >= radius {
        return MIN_SEGMENTS;
    }
    let half_angle = (1.0 - tolerance / radius).acos();
    let n = (angle_factor * std::f64::consts::PI / half_angle).ceil();
    (n as u32).clamp(MIN_SEGMENTS, MAX_SEGMENTS)
}

/// The fewest chords N with r(1 − cos(π/N)) ≤ tolerance.
pub fn circle_segments(radius: f64, tolerance: f64) -> u32 {
    segments_for(radius, tolerance, 1.0)
}

/// Segments around a UV sphere (with ⌈N/2⌉ rings). The flat triangles of a quad of angular size
/// 2π/N × π/⌈N/2⌉ are furthest from the sphere at the middle of their shared diagonal, whose
/// angle is up to √2 · 2π/N: so the sagitta bound is applied to π√2/N.
pub fn sphere_segments(radius: f64, tolerance: f64) -> u32 {
    segments_for(radius, tolerance, std::f64::consts::SQRT_2).max(4)
}

/// The radius of the object-space sphere about the origin that holds the shape.
fn bounding_radius(shape: &Shape) -> f32 {
    match shape {
        Shape::Cylinder { .. } | Shape::Cone { .. } | Shape::Cube => 3f32.sqrt(),
        Shape::Torus { major, minor } => major + minor,
        Shape::Polygon { vertices } => vertices.iter().map(|v| v.length()).fold(0.0, f32::max),
        _ => 1.0,
    }
}

/// How finely a procedural shape is cut: the chord counts its mesh is built with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Plan {
    Sphere(u32),
    Disc(u32),
    Cylinder(u32),
    Cone(u32),
    Torus { around: u32, tube: u32 },
    Fixed,
}

impl Plan {
    /// The chord counts, around first (the torus's tube second; 0 for the one-count shapes).
    pub fn counts(&self) -> (u32, u32) {
        match *self {
            Self::Sphere(n) | Self::Disc(n) | Self::Cylinder(n) | Self::Cone(n) => (n, 0),
            Self::Torus { around, tube } => (around, tube),
            Self::Fixed => (0, 0),
        }
    }

    /// Cut at least as finely as `other` in every count (so no coarser anywhere: the deviation
    /// bounds below never grow with a count). False across kinds.
    pub fn covers(&self, other: &Plan) -> bool {
        let ((a, b), (c, d)) = (self.counts(), other.counts());
        std::mem::discriminant(self) == std::mem::discriminant(other) && a >= c && b >= d
    }

    /// The largest object-space distance between the shape and its mesh cut by this plan,
    /// the bound [`plan`] holds under the tolerance: the sagitta of each circle (for the
    /// sphere, of the √2-longer diagonal; for the torus, the sum of its two circles').
    pub fn error(&self, shape: &Shape) -> f64 {
        match (*self, shape) {
            (Self::Sphere(n), _) => {
                1.0 - (std::f64::consts::SQRT_2 * std::f64::consts::PI / n as f64).min(std::f64::consts::PI).cos()
            }
            (Self::Disc(n) | Self::Cylinder(n) | Self::Cone(n), _) => sagitta(1.0, n),
            (Self::Torus { around, tube }, Shape::Torus { major, minor }) => {
                sagitta((major + minor) as f64, around) + sagitta(*minor as f64, tube)
            }
            _ => 0.0,
        }
    }

    /// The triangles its mesh of `shape` has (0 for an OBJ mesh).
    pub fn triangles(&self, shape: &Shape) -> u64 {
        let n = |k: u32| k as u64;
        match (*self, shape) {
            (Plan::Sphere(s), _) => 2 * n(s) * n(s.div_ceil(2)),
            (Plan::Disc(s), _) => n(s),
            (Plan::Cylinder(s), Shape::Cylinder { caps }) => 2 * n(s) + if *caps { 2 * n(s) } else { 0 },
            (Plan::Cone(s), Shape::Cone { caps }) => n(s) + if *caps { n(s) } else { 0 },
            (Plan::Torus { around, tube }, _) => 2 * n(around) * n(tube),
            (_, Shape::Plane) => 2,
            (_, Shape::Cube) => 12,
            (_, Shape::Polygon { vertices }) => vertices.len().saturating_sub(2) as u64,
            _ => 0,
        }
    }
}

/// The coarsest cut of `shape`, placed by `model`, that keeps its silhouette within `view`'s
/// bound (`Fixed` for the shapes that are not tessellated).
pub fn plan(shape: &Shape, model: &Mat4, view: &ViewBound) -> Plan {
    let tol = view.object_tolerance(model, bounding_radius(shape));
    match shape {
        Shape::Sphere => Plan::Sphere(sphere_segments(1.0, tol)),
        Shape::Disc => Plan::Disc(circle_segments(1.0, tol)),
        Shape::Cylinder { .. } => Plan::Cylinder(circle_segments(1.0, tol)),
        Shape::Cone { .. } => Plan::Cone(circle_segments(1.0, tol)),
        // Half the budget to each circle: a quad's deviation is at most the sum of the two sagittas.
        Shape::Torus { major, minor } => Plan::Torus {
            around: circle_segments((major + minor) as f64, tol * 0.5),
            tube: circle_segments(*minor as f64, tol * 0.5),
        },
        Shape::Mesh { .. } | Shape::Plane | Shape::Cube | Shape::Polygon { .. } => Plan::Fixed,
    }
}

/// The triangles [`shape_mesh`] makes for this object, without making them (0 for an OBJ mesh).
pub fn triangle_count(shape: &Shape, model: &Mat4, view: &ViewBound) -> u64 {
    plan(shape, model, view).triangles(shape)
}

/// The view to tessellate `shapes` (procedural shapes and their model matrices) for so that
/// they and `fixed` other triangles (OBJ meshes) stay within `budget` triangles: `view`
/// itself when it fits, else the same view with the smallest larger error bound that fits
/// (found by bisection: the count never grows as the bound does). An error when even the
/// coarsest tessellation, or the meshes alone, exceed the budget.
pub fn fit_budget(shapes: &[(&Shape, Mat4)], fixed: u64, view: &ViewBound, budget: u64) -> Result<ViewBound, String> {
    let count = |error: f64| {
        let v = ViewBound { max_error_px: error as f32, ..*view };
        shapes.iter().map(|(s, m)| triangle_count(s, m, &v)).sum::<u64>()
    };
    let wanted = count(view.max_error_px as f64);
    if fixed + wanted <= budget {
        return Ok(*view);
    }
    if fixed > budget {
        return Err(format!("its meshes draw {fixed} triangles, more than the budget of {budget} triangles a frame"));
    }
    // Past f32::MAX pixels of error every shape is at its fewest chords.
    let coarsest = count(f32::MAX as f64);
    if fixed + coarsest > budget {
        return Err(format!(
            "it needs at least {} triangles however coarsely its {} shapes are cut, more than the budget of {budget} triangles a frame",
            fixed + coarsest,
            shapes.len()
        ));
    }
    // Bisection in log space between a bound that does not fit and one that does.
    let (mut lo, mut hi) = ((view.max_error_px as f64).ln(), (f32::MAX as f64).ln());
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if fixed + count(mid.exp()) <= budget {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    // Rounded up to three significant digits, so that the bound the message names is the one
    // used (a larger bound never needs more triangles).
    let digits = 10f64.powi(hi.exp().log10().floor() as i32 - 2);
    let mut fitted =
        ViewBound { max_error_px: ((hi.exp() / digits).ceil() * digits).min(f32::MAX as f64) as f32, ..*view };
    // The f32 nearest that may lie just below it.
    while fixed + count(fitted.max_error_px as f64) > budget {
        fitted.max_error_px *= 1.0 + f32::EPSILON;
    }
    let used = fixed + count(fitted.max_error_px as f64);
    eprintln!(
        "ashlar: warning: --max-error {} px would need {} triangles, more than the budget of {budget}; \
         tessellating to an error bound of {} px instead ({used} triangles)",
        number(view.max_error_px),
        fixed + wanted,
        number(fitted.max_error_px),
    );
    Ok(fitted)
}

/// A number as people write it: 0.5, 1e-9.
fn number(x: f32) -> String {
    if x != 0.0 && !(1e-3..1e6).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// The mesh of an analytic shape for an object placed by `model`, tessellated for `view`;
/// `None` for shapes that are not procedural (OBJ meshes). The label names the tessellation
/// (objects with the same label share one mesh).
pub fn shape_mesh(shape: &Shape, model: &Mat4, view: &ViewBound) -> Result<Option<(String, MeshData)>, UserError> {
    plan_mesh(&plan(shape, model, view), shape)
}

/// The mesh of `shape` cut by `plan`, labelled with its counts; `None` for an OBJ mesh.
pub fn plan_mesh(plan: &Plan, shape: &Shape) -> Result<Option<(String, MeshData)>, UserError> {
    Ok(Some(match (*plan, shape) {
        (_, Shape::Mesh { .. }) => return Ok(None),
        (Plan::Sphere(n), _) => {
            (format!("sphere {n}×{}", n.div_ceil(2)), crate::geometry::mesh::sphere(n, n.div_ceil(2)))
        }
        (_, Shape::Plane) => ("plane".into(), crate::geometry::mesh::plane()),
        (_, Shape::Cube) => ("cube".into(), crate::geometry::mesh::cube()),
        (Plan::Disc(n), _) => {
            let mut m = MeshData::default();
            cap(&mut m, 0.0, Vec3::Y, n);
            (format!("disc {n}"), m)
        }
        (Plan::Cylinder(n), Shape::Cylinder { caps }) => (format!("cylinder {n} caps={caps}"), cylinder(n, *caps)),
        (Plan::Cone(n), Shape::Cone { caps }) => (format!("cone {n} caps={caps}"), cone(n, *caps)),
        (Plan::Torus { around, tube }, Shape::Torus { major, minor }) => {
            (format!("torus R={major} r={minor} {around}×{tube}"), torus(*major, *minor, around, tube))
        }
        // The corners make the label unique, so that only equal polygons share a mesh.
        (_, Shape::Polygon { vertices }) => {
            (format!("polygon of {} corners {vertices:?}", vertices.len()), polygon(vertices)?)
        }
        (plan, shape) => unreachable!("plan {plan:?} for {shape:?}"),
    }))
}

/// A point on the unit circle in the xz-plane, counter-clockwise seen from +y (as mesh::sphere).
fn around(phi: f32) -> Vec3 {
    Vec3::new(phi.cos(), 0.0, -phi.sin())
}

/// A (nu × nv)-quad grid of `f(u, v) -> (position, normal)` for u, v in [0, 1], wound so that
/// ∂P/∂v × ∂P/∂u is the front (as in mesh::sphere).
fn grid(m: &mut MeshData, nu: u32, nv: u32, f: impl Fn(f32, f32) -> (Vec3, Vec3)) {
    let base = m.vertices.len() as u32;
    for j in 0..=nv {
        for i in 0..=nu {
            let (u, v) = (i as f32 / nu as f32, j as f32 / nv as f32);
            let (p, n) = f(u, v);
            m.push(p, n, Vec2::new(u, v));
        }
    }
    let row = nu + 1;
    for j in 0..nv {
        for i in 0..nu {
            let a = base + j * row + i;
            let b = a + row;
            m.indices.extend_from_slice(&[a, b, a + 1, a + 1, b, b + 1]);
        }
    }
}

/// A disc of radius 1 at height `y` facing `normal` (±y), as a fan of n triangles.
fn cap(m: &mut MeshData, y: f32, normal: Vec3, n: u32) {
    let centre = m.push(Vec3::new(0.0, y, 0.0), normal, Vec2::splat(0.5));
    let ring: Vec<u32> = (0..=n)
        .map(|i| {
            let p = around(i as f32 / n as f32 * std::f32::consts::TAU);
            m.push(p + Vec3::Y * y, normal, Vec2::new(0.5 + 0.5 * p.x, 0.5 - 0.5 * p.z))
        })
        .collect();
    // The ring runs counter-clockwise seen from +y, so a −y cap takes its triangles reversed.
    let up = normal.y > 0.0;
    for w in ring.windows(2) {
        m.indices.extend_from_slice(&if up { [centre, w[0], w[1]] } else { [centre, w[1], w[0]] });
    }
}

fn cylinder(n: u32, caps: bool) -> MeshData {
    let mut m = MeshData::default();
    grid(&mut m, n, 1, |u, v| {
        let r = around(u * std::f32::consts::TAU);
        (r + Vec3::Y * (1.0 - 2.0 * v), r)
    });
    if caps {
        cap(&mut m, 1.0, Vec3::Y, n);
        cap(&mut m, -1.0, Vec3::NEG_Y, n);
    }
    m
}

/// Apex (0, 1, 0), base radius 1 at y = −1. The side's normal is the gradient of
/// √(x² + z²) − (1 − y)/2: (radial, ½) normalised; at the apex, the one of each triangle's middle.
fn cone(n: u32, caps: bool) -> MeshData {
    let mut m = MeshData::default();
    let normal = |phi: f32| (around(phi) + Vec3::Y * 0.5).normalize();
    for i in 0..n {
        let (u0, u1) = (i as f32 / n as f32, (i + 1) as f32 / n as f32);
        let (p0, p1) = (u0 * std::f32::consts::TAU, u1 * std::f32::consts::TAU);
        let apex = m.push(Vec3::Y, normal(0.5 * (p0 + p1)), Vec2::new(0.5 * (u0 + u1), 0.0));
        let a = m.push(around(p0) - Vec3::Y, normal(p0), Vec2::new(u0, 1.0));
        let b = m.push(around(p1) - Vec3::Y, normal(p1), Vec2::new(u1, 1.0));
        m.indices.extend_from_slice(&[apex, a, b]);
    }
    if caps {
        cap(&mut m, -1.0, Vec3::NEG_Y, n);
    }
    m
}

/// About the y axis: ((R + r cos ψ) cos φ, −r sin ψ, −(R + r cos ψ) sin φ), ψ running down the
/// outside of the tube so that the grid faces outwards.
fn torus(major: f32, minor: f32, around_n: u32, tube_n: u32) -> MeshData {
    let mut m = MeshData::default();
    grid(&mut m, around_n, tube_n, |u, v| {
        let dir = around(u * std::f32::consts::TAU);
        let psi = v * std::f32::consts::TAU;
        let n = dir * psi.cos() - Vec3::Y * psi.sin();
        (dir * major + n * minor, n)
    });
    m
}

/// A planar polygon (convex or concave, without self-intersections) by ear clipping in its
/// plane; the corners are counter-clockwise about the Newell normal by definition.
pub fn polygon(vertices: &[Vec3]) -> Result<MeshData, UserError> {
    let n = polygon_normal(vertices).normalize();
    let flat = triangulate::flatten(vertices, n, vertices[1] - vertices[0]);
    let (lo, hi) = flat.iter().fold((Vec2::MAX, Vec2::MIN), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    let size = (hi - lo).max(Vec2::splat(1e-12));
    let mut m = MeshData::default();
    for (p, q) in vertices.iter().zip(&flat) {
        let uv = (*q - lo) / size;
        m.push(*p, n, Vec2::new(uv.x, 1.0 - uv.y));
    }
    // Ear clipping assumes a polygon that does not cross itself; the scene's polygons may not
    // even touch themselves (the ray tracer's inside test would disagree with the triangles).
    let cannot = || UserError::Message("the polygon cannot be triangulated (its edges cross or overlap)".into());
    if !triangulate::is_simple(&flat) {
        return Err(cannot());
    }
    m.indices = triangulate::ear_clip(&flat).ok_or_else(cannot)?;
    Ok(m)
}
