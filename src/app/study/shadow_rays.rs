//! The scenes of the ray tracer's shadow-ray stability study (issue 8), and their counts: shadow
//! acne against the scene's scale and its distance from the origin, for every shape, and light
//! leaking through thin geometry. The `shadow-offset` study charts the acne; the tests
//! (tests/raytrace_stability.rs) check both.
//!
//! **Acne.** Each scene holds one receiver, convex or planar (the torus lit along its axis, where
//! it cannot shadow itself), under a directional and a point light. Nothing can shadow it, so the
//! render whose shadow rays ignore the object they leave ([`TraceFlags::SHADOW_SKIP_SELF`]) is its
//! exact unshadowed shading, from the same camera rays and the same shading: a pixel darker than
//! that one is a shadow ray that hit the surface it left. [`Layout::Object`] is a unit-sized
//! receiver; [`Layout::Ground`] the same shape made [`GROUND`] times larger with its top through the
//! scene's centre, the radius-1000 sphere ground and its kin for every shape: there the
//! hit point's coordinates are small while the object's centre, radius and transform are large.
//!
//! **Leaks.** A ground under a light 10° above the horizon, with a closed box lying on it (a
//! step a hundredth of the scene high) and a thin slab hovering just above it: the ground in their
//! shadows, found in f64 from the camera's own rays, must show only the ambient term. An offset
//! that does not shrink with the scene (Wächter & Binder's fixed 1/65536 near the origin) starts
//! the shadow rays above the step.
//!
//! Every scene is built at unit size and then scaled by [`Placement::scale`] and moved to
//! [`Placement::centre`] (point lights' intensities grow with the square of the scale, so every
//! scale gives the same picture).

use anyhow::Result;
use glam::{DQuat, DVec2, DVec3};

use crate::assets::Source;
use crate::error::UserError;
use crate::geometry::camera::Camera;
use crate::raytrace::gpu::Tracer;
use crate::raytrace::gpu::{TraceFlags, TraceOptions};
use crate::scene::Scene;
use crate::vk::Device;

/// Image size of the acne renders.
pub const ACNE_SIZE: (u32, u32) = (64, 48);
/// Image size of the leak renders.
pub const LEAK_SIZE: (u32, u32) = (96, 72);
/// How much larger than the scene a ground receiver is (the radius-1000 sphere).
pub const GROUND: f64 = 1000.0;
/// A pixel is acne when one of its channels is more than this many levels darker than the
/// unshadowed reference (the two renders are otherwise bit for bit the same).
pub const ACNE_TOLERANCE: u8 = 2;
/// Scene scales of the study.
pub const SCALES: [f64; 5] = [1e-3, 1e-1, 1.0, 1e2, 1e4];
/// The far placement's distance from the origin, in units of the scene's scale.
pub const FAR: f64 = 1e3;

/// The receivers: every shape the ray tracer intersects, the sphere both as a world-space sphere
/// (uniform scale) and as a transformed unit sphere (an ellipsoid).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Receiver {
    Sphere,
    Ellipsoid,
    Plane,
    Disc,
    Cube,
    Cylinder,
    Cone,
    Torus,
    Polygon,
    Mesh,
}

pub const RECEIVERS: [Receiver; 10] = [
    Receiver::Sphere,
    Receiver::Ellipsoid,
    Receiver::Plane,
    Receiver::Disc,
    Receiver::Cube,
    Receiver::Cylinder,
    Receiver::Cone,
    Receiver::Torus,
    Receiver::Polygon,
    Receiver::Mesh,
];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// A receiver about one unit across at the scene's centre.
    Object,
    /// The receiver [`GROUND`] times larger, its highest point at the scene's centre.
    Ground,
}

/// Where a study scene sits: every length times `scale`, then moved by `centre`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    pub scale: f64,
    pub centre: DVec3,
}

impl Placement {
    /// At the origin.
    pub fn at_origin(scale: f64) -> Self {
        Self { scale, centre: DVec3::ZERO }
    }

    /// [`FAR`] scales from the origin, along a direction with no zero component.
    pub fn far(scale: f64) -> Self {
        Self { scale, centre: DVec3::new(0.6, 0.2, -0.77).normalize() * FAR * scale }
    }
}

/// Acne of one receiver: the pixels the lights reach in the unshadowed reference, and how many of
/// them came out darker.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Acne {
    pub lit: usize,
    pub acne: usize,
}

impl Acne {
    pub fn fraction(&self) -> f64 {
        self.acne as f64 / self.lit.max(1) as f64
    }
}

/// The ground of the leak scene in the shadows of the step and the slab, and outside them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Leak {
    /// Ground pixels well inside a shadow.
    pub shadowed: usize,
    /// Of those, how many the light reached.
    pub leaked: usize,
    /// Ground pixels well outside every shadow.
    pub open: usize,
    /// Of those, how many came out in shadow.
    pub darkened: usize,
}

/// Writes a unit-sized scene's TOML at a placement.
struct Toml {
    at: Placement,
    text: String,
}

fn vec3(v: DVec3) -> String {
    format!("[{:?}, {:?}, {:?}]", v.x, v.y, v.z)
}

impl Toml {
    fn new(at: Placement) -> Self {
        Self { at, text: String::new() }
    }

    fn point(&self, p: DVec3) -> String {
        vec3(p * self.at.scale + self.at.centre)
    }

    fn camera(&mut self, eye: DVec3, look: DVec3, up: DVec3) {
        let near = 0.01 * self.at.scale;
        let (e, l) = (self.point(eye), self.point(look));
        self.text += &format!("[camera]\neye = {e}\nlook = {l}\nup = {}\nfov_y = 40.0\nnear = {near:?}\n", vec3(up));
    }

    /// `unit_intensity` is a point light's intensity at unit scale.
    fn point_light(&mut self, position: DVec3, unit_intensity: f64) {
        let (p, i) = (self.point(position), unit_intensity * self.at.scale * self.at.scale);
        self.text += &format!("[[light]]\nkind = \"point\"\nposition = {p}\nintensity = {i:?}\n");
    }

    fn directional_light(&mut self, direction: DVec3, intensity: f64) {
        self.text +=
            &format!("[[light]]\nkind = \"directional\"\ndirection = {}\nintensity = {intensity:?}\n", vec3(direction));
    }

    /// An object scaled by `scale`, rotated by `rotate`, then moved to `translate` (unit frame),
    /// with extra keys.
    fn object(&mut self, shape: &str, translate: DVec3, rotate: DQuat, scale: DVec3, extra: &str) {
        let (axis, angle) = rotate.to_axis_angle();
        let t = self.point(translate);
        let s = vec3(scale * self.at.scale);
        self.text += &format!(
            "[[object]]\nshape = \"{shape}\"\nmaterial = \"white\"\ntranslate = {t}\nscale = {s}\nrotate = {{ axis = {}, angle = {:?} }}\n{extra}",
            vec3(axis),
            angle.to_degrees()
        );
    }

    fn scene(&self, assets: &Source) -> Result<Scene, UserError> {
        Scene::parse(&self.text, "(stability study scene)", assets.clone())
    }
}

/// The way towards the lights of the acne scenes (the torus's axis).
fn towards_lights() -> DVec3 {
    DVec3::new(0.3, 1.0, 0.4).normalize()
}

/// An L-shaped (non-convex) hexagon in the xz-plane, counter-clockwise seen from +y.
const L_SHAPE: &str = "vertices = [[-1.0, 0.0, 1.0], [1.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, -1.0]]\n";

fn axis_angle(axis: [f64; 3], degrees: f64) -> DQuat {
    DQuat::from_axis_angle(DVec3::from(axis).normalize(), degrees.to_radians())
}

/// The TOML keys of `receiver`'s shape besides its transform: (shape name, extra keys).
fn shape_keys(receiver: Receiver) -> (&'static str, String) {
    match receiver {
        Receiver::Sphere | Receiver::Ellipsoid => ("sphere", String::new()),
        Receiver::Plane => ("plane", String::new()),
        Receiver::Disc => ("disc", String::new()),
        Receiver::Cube => ("cube", String::new()),
        Receiver::Cylinder => ("cylinder", "caps = true\n".into()),
        Receiver::Cone => ("cone", "caps = true\n".into()),
        Receiver::Torus => ("torus", "major_radius = 1.0\nminor_radius = 0.3\n".into()),
        Receiver::Polygon => ("polygon", L_SHAPE.into()),
        Receiver::Mesh => ("mesh", "path = \"../meshes/icosphere.obj\"\n".into()),
    }
}

/// The receiver's transform in the unit frame: (translate, rotate, scale).
fn placement_of(receiver: Receiver, layout: Layout) -> (DVec3, DQuat, DVec3) {
    let g = GROUND;
    let id = DQuat::IDENTITY;
    // A ground: rotate, then move so that object-space point `top` (where the outward normal,
    // rotated, points straight up) lands on the scene's centre.
    let ground = |rotate: DQuat, scale: DVec3, top: DVec3| (-(rotate * (scale * top)), rotate, scale);
    match (layout, receiver) {
        (Layout::Object, Receiver::Sphere) => (DVec3::ZERO, id, DVec3::ONE),
        (Layout::Object, Receiver::Ellipsoid) => {
            (DVec3::ZERO, axis_angle([1.0, 0.0, 1.0], 25.0), DVec3::new(1.2, 0.8, 1.0))
        }
        (Layout::Object, Receiver::Plane) => (DVec3::ZERO, axis_angle([1.0, 0.0, 0.0], 20.0), DVec3::splat(1.3)),
        (Layout::Object, Receiver::Disc) => (DVec3::ZERO, axis_angle([1.0, 0.0, -0.5], 25.0), DVec3::splat(1.3)),
        (Layout::Object, Receiver::Cube) => (DVec3::ZERO, axis_angle([0.2, 1.0, 0.1], 30.0), DVec3::new(1.0, 0.7, 0.9)),
        (Layout::Object, Receiver::Cylinder) => {
            (DVec3::ZERO, axis_angle([0.0, 0.0, 1.0], 20.0), DVec3::new(0.8, 1.0, 0.8))
        }
        (Layout::Object, Receiver::Cone) => (DVec3::ZERO, axis_angle([1.0, 0.0, 0.0], 15.0), DVec3::ONE),
        // The axis along the lights: no point of the tube lit by them can see the tube again.
        (Layout::Object, Receiver::Torus) => {
            (DVec3::ZERO, DQuat::from_rotation_arc(DVec3::Y, towards_lights()), DVec3::ONE)
        }
        (Layout::Object, Receiver::Polygon) => (DVec3::ZERO, axis_angle([1.0, 0.0, 0.3], 15.0), DVec3::ONE),
        (Layout::Object, Receiver::Mesh) => (DVec3::ZERO, axis_angle([1.0, 1.0, 0.0], 30.0), DVec3::new(1.0, 0.9, 1.1)),
        (Layout::Ground, Receiver::Sphere) => ground(id, DVec3::splat(g), DVec3::Y),
        (Layout::Ground, Receiver::Ellipsoid) => {
            ground(axis_angle([0.0, 1.0, 0.0], 30.0), DVec3::new(1.5 * g, g, 0.8 * g), DVec3::Y)
        }
        // Flat shapes: the centre of the scene off the object's own centre, and tilted, so that no
        // world coordinate is exact.
        (Layout::Ground, Receiver::Plane) => {
            ground(axis_angle([1.0, 0.0, 0.5], 2.0), DVec3::splat(g), DVec3::new(-0.6, 0.0, 0.4))
        }
        (Layout::Ground, Receiver::Disc) => {
            ground(axis_angle([0.0, 0.0, 1.0], 3.0), DVec3::splat(g), DVec3::new(-0.3, 0.0, -0.2))
        }
        (Layout::Ground, Receiver::Cube) => {
            ground(axis_angle([1.0, 0.0, 1.0], 2.0), DVec3::splat(g), DVec3::new(-0.3, 1.0, 0.25))
        }
        // Lying along z: the side at z = −1 turned to face up.
        (Layout::Ground, Receiver::Cylinder) => ground(
            axis_angle([0.0, 1.0, 0.0], 10.0) * axis_angle([1.0, 0.0, 0.0], 90.0),
            DVec3::splat(g),
            DVec3::new(0.0, 0.2, -1.0),
        ),
        // The generator through (1, −1, 0) has outward normal (2, 1, 0)/√5: turned to face up.
        (Layout::Ground, Receiver::Cone) => ground(
            axis_angle([0.0, 1.0, 0.0], 10.0)
                * DQuat::from_rotation_arc(DVec3::new(2.0, 1.0, 0.0).normalize(), DVec3::Y),
            DVec3::splat(g),
            DVec3::new(0.5, 0.0, 0.0),
        ),
        // The top of the tube (major radius 1, minor 0.3).
        (Layout::Ground, Receiver::Torus) => {
            ground(axis_angle([0.0, 1.0, 0.0], 20.0), DVec3::splat(g), DVec3::new(1.0, 0.3, 0.0))
        }
        (Layout::Ground, Receiver::Polygon) => {
            ground(axis_angle([1.0, 0.0, 0.3], 2.0), DVec3::splat(g), DVec3::new(-0.5, 0.0, 0.5))
        }
        // (0, 1, 0) is a vertex of the geodesic sphere (the midpoint of an icosahedron edge).
        (Layout::Ground, Receiver::Mesh) => ground(axis_angle([0.0, 1.0, 0.0], 15.0), DVec3::splat(g), DVec3::Y),
    }
}

/// The acne scene of `receiver`: `assets` resolves the mesh (`../meshes/icosphere.obj`).
pub fn acne_scene(receiver: Receiver, layout: Layout, at: Placement, assets: &Source) -> Result<Scene, UserError> {
    let mut t = Toml::new(at);
    match layout {
        Layout::Object => t.camera(DVec3::new(0.0, 2.2, 4.2), DVec3::ZERO, DVec3::Y),
        // The view of its sphere ground.
        Layout::Ground => t.camera(DVec3::new(0.0, 2.0, 6.0), DVec3::ZERO, DVec3::Y),
    }
    t.text += "[render]\nbackground = [0.0, 0.0, 0.0]\nambient = [0.0, 0.0, 0.0]\n";
    let a = towards_lights();
    t.directional_light(-a, 0.5);
    t.point_light(6.0 * a, 20.0);
    t.text += "[[material]]\nname = \"white\"\ndiffuse = [0.8, 0.8, 0.8]\n";
    let (shape, extra) = shape_keys(receiver);
    let (translate, rotate, scale) = placement_of(receiver, layout);
    t.object(shape, translate, rotate, scale, &extra);
    t.scene(assets)
}

/// Lit pixels of `reference` (one channel above 8 levels), and those of `image` darker in a
/// channel by more than [`ACNE_TOLERANCE`].
pub fn count_acne(image: &image::RgbaImage, reference: &image::RgbaImage) -> Acne {
    let mut a = Acne::default();
    for (p, r) in image.pixels().zip(reference.pixels()) {
        if (0..3).any(|c| r[c] > 8) {
            a.lit += 1;
            a.acne += (0..3).any(|c| r[c] > p[c].saturating_add(ACNE_TOLERANCE)) as usize;
        }
    }
    a
}

/// The acne of `receiver` in `layout` at `at` (two renders at [`ACNE_SIZE`], centre sampling).
pub fn acne(
    device: &Device,
    tracer: &Tracer,
    assets: &Source,
    receiver: Receiver,
    layout: Layout,
    at: Placement,
) -> Result<Acne> {
    let scene = acne_scene(receiver, layout, at, assets)?;
    let (w, h) = ACNE_SIZE;
    let plain = TraceOptions::default();
    let reference = TraceOptions { flags: TraceFlags::SHADOW_SKIP_SELF, ..TraceOptions::default() };
    let image = tracer.render(device, &scene, w, h, &plain)?.0;
    let reference = tracer.render(device, &scene, w, h, &reference)?.0;
    Ok(count_acne(&image, &reference))
}

// ---- The leak scene (unit frame) ----

/// An axis-aligned box: centre and half-extents.
#[derive(Clone, Copy, Debug)]
struct Aabb {
    centre: DVec3,
    half: DVec3,
}

impl Aabb {
    /// The box grown by `d` (negative: shrunk) along x and z, and by `dy` along y.
    fn grown(&self, d: f64, dy: f64) -> Self {
        Self { centre: self.centre, half: self.half + DVec3::new(d, dy, d) }
    }

    /// Whether the ray o + t·d, t in (0, ∞), meets the box (the slab test, in f64).
    fn hit(&self, o: DVec3, d: DVec3) -> Option<f64> {
        let inv = d.recip();
        let t0 = (self.centre - self.half - o) * inv;
        let t1 = (self.centre + self.half - o) * inv;
        let near = t0.min(t1).max_element().max(0.0);
        let far = t0.max(t1).min_element();
        (near <= far).then_some(near)
    }
}

/// The step: a closed box a hundredth of the scene high, lying on the ground.
const STEP: Aabb = Aabb { centre: DVec3::new(0.15, 0.005, -0.135), half: DVec3::new(0.15, 0.005, 0.115) };
/// The slab: a thousandth thick, hovering half its height above the ground.
const SLAB: Aabb = Aabb { centre: DVec3::new(0.15, 0.0055, 0.135), half: DVec3::new(0.15, 0.0005, 0.115) };
/// The light's elevation above the ground, degrees.
const LEAK_ELEVATION: f64 = 10.0;
/// Ground: ambient I_a k_a = 0.1, direct k_d · 3 sin 10° = 0.417; a pixel is lit above the
/// middle, linear 0.3 (sRGB level 149).
const LEAK_LIT_LEVEL: u8 = 149;

fn leak_camera() -> Camera {
    Camera {
        eye: DVec3::new(-0.03, 0.25, 0.0),
        look: DVec3::new(-0.03, 0.0, 0.0),
        up: DVec3::X,
        fov_y: 40.0,
        near: 0.01,
        far: 100.0,
    }
}

fn leak_light() -> DVec3 {
    let e = LEAK_ELEVATION.to_radians();
    DVec3::new(-e.cos(), -e.sin(), 0.0)
}

pub fn leak_scene(at: Placement) -> Result<Scene, UserError> {
    let mut t = Toml::new(at);
    let c = leak_camera();
    t.camera(c.eye, c.look, c.up);
    t.text += "[render]\nbackground = [0.0, 0.0, 0.0]\nambient = [0.1, 0.1, 0.1]\n";
    t.directional_light(leak_light(), 3.0);
    t.text += "[[material]]\nname = \"white\"\ndiffuse = [0.8, 0.8, 0.8]\n";
    let id = DQuat::IDENTITY;
    t.object("plane", DVec3::ZERO, id, DVec3::splat(2.0), "");
    for b in [STEP, SLAB] {
        t.object("cube", b.centre, id, b.half, "");
    }
    t.scene(&Source::Embedded)
}

/// What pixel (x, y) of the leak scene sees, in f64: `Some(true)` the ground well inside a
/// shadow, `Some(false)` the ground well outside every shadow, `None` a blocker, or the ground
/// too near a shadow's edge (within a hundredth of the scene) to say.
fn leak_pixel(x: u32, y: u32) -> Option<bool> {
    let (w, h) = LEAK_SIZE;
    let cam = leak_camera();
    let d = cam.primary_dir(DVec2::new(x as f64 + 0.5, y as f64 + 0.5), DVec2::new(w as f64, h as f64));
    if d.y >= 0.0 {
        return None;
    }
    let t_ground = -cam.eye.y / d.y;
    if [STEP, SLAB].iter().any(|b| b.grown(0.01, 0.001).hit(cam.eye, d).is_some_and(|t| t < t_ground)) {
        return None;
    }
    let g = cam.eye + t_ground * d;
    let l = -leak_light();
    // Inside: the ray to the light meets a blocker shrunk by the margin (the step also a tenth
    // lower); outside: it misses them grown by it.
    let inside = STEP.grown(-0.01, -0.0005).hit(g, l).is_some() || SLAB.grown(-0.01, 0.0).hit(g, l).is_some();
    let outside = [STEP, SLAB].iter().all(|b| b.grown(0.01, 0.001).hit(g, l).is_none());
    match (inside, outside) {
        (true, _) => Some(true),
        (false, true) => Some(false),
        _ => None,
    }
}

/// Counts the leak scene's shadowed and open ground pixels in `image` (at [`LEAK_SIZE`]).
pub fn count_leak(image: &image::RgbaImage) -> Leak {
    let mut k = Leak::default();
    for (x, y, p) in image.enumerate_pixels() {
        let lit = p[1] > LEAK_LIT_LEVEL;
        match leak_pixel(x, y) {
            Some(true) => {
                k.shadowed += 1;
                k.leaked += lit as usize;
            }
            Some(false) => {
                k.open += 1;
                k.darkened += !lit as usize;
            }
            None => {}
        }
    }
    k
}

/// The leak scene at `at`, rendered ([`LEAK_SIZE`], centre sampling) and counted.
pub fn leak(device: &Device, tracer: &Tracer, at: Placement) -> Result<Leak> {
    let scene = leak_scene(at)?;
    let (w, h) = LEAK_SIZE;
    let image = tracer.render(device, &scene, w, h, &TraceOptions::default())?.0;
    Ok(count_leak(&image))
}
