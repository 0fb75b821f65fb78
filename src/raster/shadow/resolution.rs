//! How many texels a side the shadow maps get, and how many cascades a directional light gets,
//! when `--shadow-resolution` is `auto` (the default): enough that a shadow texel covers about
//! one pixel of the receivers it falls on, and no more (issue 23: a 160×120 render drew 2048²
//! maps). Plain CPU maths from the camera, the image size and the receivers' boxes, tested
//! without a device.
//!
//! A pixel at distance d along the view covers 2 d tan(fov_y / 2) / H of world (H: the image's
//! height in pixels), the same size the tessellation bound uses (src/raster/tessellate.rs).
//! - A directional map (or cascade) is one window of the scene of width W in light space (the
//!   fit in `fit::directional`), so a map of n texels has texels of W / n: n = W over the pixel
//!   at the nearest receiver the window holds (the receivers' part of the slice of the view).
//! - A point or area light's cube face of n texels spans 2 tan(45°) at unit distance, so a texel
//!   at a receiver z along the face's axis is 2 z / n: n = 2 z over the pixel there, at the
//!   receiver where that is largest (a ratio of a convex function to a linear one: at a corner
//!   of what the camera sees of some receiver).
//!
//! Every light's maps are layers of one image, so they share the largest light's n, rounded to
//! the nearest power of two and clamped to [`MIN_RESOLUTION`] and the device. The cascade count is the one
//! (1..=4) that asks for the fewest texels in all (layers × n²): cascades pay where the view's
//! depth range is wide, since a near cascade's window is small.

use glam::{Vec3, Vec4};

use super::fit::{self, Bounds, Frustum, Slice};
use crate::geometry::camera::Camera;
use crate::scene::{LightType, Scene};

/// The least auto resolution: below it the filter's kernel and the normal offset, a few texels
/// each, are a large part of the map.
pub const MIN_RESOLUTION: u32 = 64;

/// The most cascades a directional light may have (`--shadow-cascades`).
pub const MAX_CASCADES: u32 = 4;

/// The largest auto resolution: the least maxImageDimension2D that Vulkan guarantees. A larger
/// device limit (16384 on lavapipe) would allow layers of a GiB, whose first frame costs seconds
/// on a CPU driver for texels that only the nearest receivers' pixels use; `--shadow-resolution`
/// can still ask for them.
pub const MAX_AUTO_RESOLUTION: u32 = 4096;

/// What the picture is rendered for: its camera and its size in pixels.
#[derive(Clone, Copy, Debug)]
pub struct Screen<'a> {
    pub camera: &'a Camera,
    pub width: u32,
    pub height: u32,
}

impl Screen<'_> {
    fn aspect(&self) -> f64 {
        self.width.max(1) as f64 / self.height.max(1) as f64
    }

    /// The world size of one pixel at distance `d` along the viewing axis.
    fn pixel(&self, d: f32) -> f32 {
        let d = d.max(self.camera.near as f32);
        2.0 * d * (self.camera.fov_y.to_radians() * 0.5).tan() as f32 / self.height.max(1) as f32
    }
}

/// The device's bounds on the maps: `maxImageDimension2D`, the bytes the whole array may take,
/// and how many layers fit in all.
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    pub max_dimension: u32,
    pub max_bytes: u64,
    pub max_layers: u32,
}

impl Limits {
    /// The largest power of two that `layers` layers of 32-bit depth may have.
    fn largest(&self, layers: u32) -> u32 {
        let mut n = prev_pow2(self.max_dimension.clamp(1, MAX_AUTO_RESOLUTION));
        while n > MIN_RESOLUTION && n as u64 * n as u64 * 4 * layers.max(1) as u64 > self.max_bytes {
            n /= 2;
        }
        n
    }
}

/// What was chosen (or forced).
#[derive(Clone, Debug, PartialEq)]
pub struct Choice {
    /// Texels along each side of every layer.
    pub resolution: u32,
    /// A directional light's cascades.
    pub cascades: u32,
    /// Chosen from the screen (false: `--shadow-resolution N`).
    pub auto: bool,
    /// Per scene light, the texels a side it asked for before rounding and clamping (None: no
    /// shadow; with a forced resolution nothing is asked).
    pub wanted: Vec<Option<f32>>,
}

impl std::fmt::Display for Choice {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        let n = self.resolution;
        write!(f, "{n}×{n}, {} cascade(s)", self.cascades)?;
        if !self.auto {
            return write!(f, " (--shadow-resolution)");
        }
        write!(f, " (auto: a texel per pixel of the receivers; asked")?;
        for (i, w) in self.wanted.iter().enumerate() {
            if let Some(w) = w {
                write!(f, " light {i} {w:.0}")?;
            }
        }
        write!(f, ")")
    }
}

/// The shadowed lights' kinds, by scene index (None: no shadow maps).
#[derive(Clone, Copy, Debug)]
pub enum Shadowed {
    Directional(Vec3),
    Point(Vec3),
}

/// The scene's lights that get shadow maps under `casts(i)`.
pub fn shadowed(scene: &Scene, casts: impl Fn(usize) -> bool) -> Vec<Option<Shadowed>> {
    let light = |(i, l): (usize, &crate::scene::Light)| {
        casts(i).then_some(match l.ty {
            LightType::Directional { direction } => Shadowed::Directional(direction),
            LightType::Point { position } | LightType::Area { position, .. } => Shadowed::Point(position),
        })
    };
    scene.lights.iter().enumerate().map(light).collect()
}

/// The resolution and cascade count for `lights` (from [`shadowed`]) over `bounds` (the whole
/// scene, what the maps fit) and `receivers` (each draw's box), seen from `screen`.
/// `resolution`, `cascades`: the forced values (None: auto); a forced resolution with the
/// cascades left to choose keeps one cascade.
pub fn choose(
    lights: &[Option<Shadowed>],
    bounds: &Bounds,
    receivers: &[Bounds],
    screen: &Screen,
    resolution: Option<u32>,
    cascades: Option<u32>,
    limits: &Limits,
) -> Choice {
    if let Some(resolution) = resolution {
        let wanted = vec![None; lights.len()];
        return Choice { resolution, cascades: cascades.unwrap_or(1), auto: false, wanted };
    }
    let seen = visible_corners(receivers, screen);
    let points = lights.iter().filter(|l| matches!(l, Some(Shadowed::Point(_)))).count() as u32;
    let directionals = lights.iter().filter(|l| matches!(l, Some(Shadowed::Directional(_)))).count() as u32;
    let point_need = |p: Vec3| point_need(p, &seen, screen);
    let dir_need = |d: Vec3, c: u32| directional_need(d, bounds, &seen, screen, c);
    let need_of = |c: u32| -> Vec<Option<f32>> {
        let each = |l: &Option<Shadowed>| match *l {
            Some(Shadowed::Point(p)) => Some(point_need(p)),
            Some(Shadowed::Directional(d)) => Some(dir_need(d, c)),
            None => None,
        };
        lights.iter().map(each).collect()
    };
    let largest = |wanted: &[Option<f32>]| wanted.iter().flatten().fold(1.0f32, |a, &b| a.max(b));
    let layers = |c: u32| 6 * points + c * directionals;
    // The count that needs the fewest texels in all; the fewer cascades on a tie.
    let counts: Vec<u32> = match cascades {
        Some(c) => vec![c],
        None if directionals == 0 => vec![1],
        None => (1..=MAX_CASCADES).filter(|&c| layers(c) <= limits.max_layers).collect(),
    };
    let cost = |c: u32| layers(c) as f32 * largest(&need_of(c)).powi(2);
    let best = counts.iter().copied().fold(None, |best: Option<u32>, c| match best {
        Some(b) if cost(b) <= cost(c) * 1.0001 => Some(b),
        _ => Some(c),
    });
    let c = best.unwrap_or(1);
    let wanted = need_of(c);
    let resolution = round_pow2(largest(&wanted)).clamp(MIN_RESOLUTION, limits.largest(layers(c)).max(MIN_RESOLUTION));
    Choice { resolution, cascades: c, auto: true, wanted }
}

/// The texels a side a point light's cube faces need: 2 z over the pixel at the receiver where
/// that is largest (z: the receiver's distance along its face's axis).
fn point_need(light: Vec3, seen: &[(Vec3, f32)], screen: &Screen) -> f32 {
    seen.iter().map(|&(p, d)| 2.0 * (p - light).abs().max_element() / screen.pixel(d)).fold(0.0, f32::max)
}

/// The texels a side `cascades` cascades of a directional light need: per cascade, its window's
/// width over the pixel at the nearest receiver in its slice of the view; the largest of them.
fn directional_need(direction: Vec3, bounds: &Bounds, seen: &[(Vec3, f32)], screen: &Screen, cascades: u32) -> f32 {
    let Some((nearest, farthest)) = seen.iter().map(|s| (s.1, s.1)).reduce(|a, b| (a.0.min(b.0), a.1.max(b.1))) else {
        return 0.0;
    };
    (0..cascades)
        .map(|c| {
            let slice = fit::cascade_slice(screen.camera, bounds, c, cascades);
            if slice.near > farthest || slice.far < nearest {
                return 0.0;
            }
            let extent = fit::directional_extent(direction, bounds, screen.camera, screen.aspect(), slice);
            extent / screen.pixel(nearest.max(slice.near))
        })
        .fold(0.0, f32::max)
}

/// The corners of what the camera sees of each box, with their distances along the viewing
/// axis (see [`seen_faces`]).
pub fn visible_corners(boxes: &[Bounds], screen: &Screen) -> Vec<(Vec3, f32)> {
    let f = Frustum::new(screen.camera, screen.aspect());
    let mut out = Vec::new();
    for b in boxes {
        seen_faces(b, &f, screen.camera.near as f32, |p| {
            out.extend(p.iter().map(|&v| (v, (v - f.eye).dot(f.forward))))
        });
    }
    out
}

/// What the camera sees of box `b`, a convex polygon at a time (to `each`): each face clipped by
/// the view's near plane and its four sides (the projection has no far plane), and the near
/// plane's rectangle clipped by the box (a camera inside a box sees it from the near plane on).
fn seen_faces(b: &Bounds, f: &Frustum, near: f32, mut each: impl FnMut(&[Vec3])) {
    if b.is_empty() {
        return;
    }
    let plane = |n: Vec3, at: Vec3| n.extend(-n.dot(at));
    let view = [
        plane(f.forward, f.eye + f.forward * near),
        plane(f.forward * f.tan_x - f.right, f.eye),
        plane(f.forward * f.tan_x + f.right, f.eye),
        plane(f.forward * f.tan_y - f.up, f.eye),
        plane(f.forward * f.tan_y + f.up, f.eye),
    ];
    let c = b.corners();
    const FACES: [[usize; 4]; 6] = [[0, 2, 6, 4], [1, 3, 7, 5], [0, 1, 5, 4], [2, 3, 7, 6], [0, 1, 3, 2], [4, 5, 7, 6]];
    for face in FACES {
        each(clip(Polygon::of(face.map(|i| c[i])), &view).vertices());
    }
    let sides = [
        plane(Vec3::X, b.min),
        plane(Vec3::NEG_X, b.max),
        plane(Vec3::Y, b.min),
        plane(Vec3::NEG_Y, b.max),
        plane(Vec3::Z, b.min),
        plane(Vec3::NEG_Z, b.max),
    ];
    let r = f.corners(Slice { near, far: near });
    each(clip(Polygon::of([r[0], r[1], r[3], r[2]]), &sides).vertices());
}

/// A convex polygon of up to 16 vertices (a quad cut by six planes has at most ten): clipping
/// a box per draw allocates nothing per face.
#[derive(Clone, Copy)]
struct Polygon {
    v: [Vec3; 16],
    n: usize,
}

impl Polygon {
    fn of(quad: [Vec3; 4]) -> Self {
        let mut v = [Vec3::ZERO; 16];
        v[..4].copy_from_slice(&quad);
        Self { v, n: 4 }
    }

    fn vertices(&self) -> &[Vec3] {
        &self.v[..self.n]
    }

    fn push(&mut self, p: Vec3) {
        if self.n < self.v.len() {
            self.v[self.n] = p;
            self.n += 1;
        }
    }
}

/// Sutherland–Hodgman: `polygon` cut by each plane (kept where n·p + w ≥ 0; a slack of a
/// millionth of the polygon's size keeps a face that lies in a plane).
fn clip(mut polygon: Polygon, planes: &[Vec4]) -> Polygon {
    for p in planes {
        if polygon.n == 0 {
            break;
        }
        let scale = polygon.vertices().iter().map(|v| v.abs().max_element()).fold(1.0, f32::max);
        let side = |v: Vec3| p.truncate().dot(v) + p.w + 1e-6 * scale;
        let mut next = Polygon { v: [Vec3::ZERO; 16], n: 0 };
        let vs = polygon.vertices();
        for (i, &a) in vs.iter().enumerate() {
            let b = vs[(i + 1) % vs.len()];
            let (sa, sb) = (side(a), side(b));
            if sa >= 0.0 {
                next.push(a);
            }
            if (sa >= 0.0) != (sb >= 0.0) {
                next.push(a + (b - a) * (sa / (sa - sb)));
            }
        }
        polygon = next;
    }
    polygon
}

/// The power of two nearest `x` on a log scale (at most 2^31): a texel between 0.71 and 1.41
/// pixels. Rounding up instead doubles the texels a side for half the cases; the `shadow-map`
/// study weighs the two (docs/bench.md#resolution-from-the-screen).
fn round_pow2(x: f32) -> u32 {
    1u32 << x.max(1.0).log2().round().min(31.0) as u32
}

fn prev_pow2(x: u32) -> u32 {
    1 << (31 - x.leading_zeros())
}

#[cfg(test)]
mod tests {
    use super::super::fit::tests::camera;
    use super::*;
    use glam::DVec3;

    const LIMITS: Limits = Limits { max_dimension: 16384, max_bytes: u64::MAX, max_layers: 32 };

    fn ground() -> Bounds {
        Bounds { min: Vec3::new(-4.0, 0.0, -4.0), max: Vec3::new(4.0, 0.0, 4.0) }
    }

    fn sphere() -> Bounds {
        Bounds { min: Vec3::new(-0.5, 0.0, -0.5), max: Vec3::new(0.5, 1.0, 0.5) }
    }

    fn all(receivers: &[Bounds]) -> Bounds {
        let mut b = Bounds::EMPTY;
        receivers.iter().for_each(|r| r.corners().iter().for_each(|&c| b.add(c)));
        b
    }

    fn pick(lights: &[Option<Shadowed>], w: u32, h: u32, cascades: Option<u32>) -> Choice {
        let cam = camera();
        let receivers = [ground(), sphere()];
        let screen = Screen { camera: &cam, width: w, height: h };
        choose(lights, &all(&receivers), &receivers, &screen, None, cascades, &LIMITS)
    }

    const SUN: Shadowed = Shadowed::Directional(Vec3::new(-0.4, -1.0, -0.6));
    const BULB: Shadowed = Shadowed::Point(Vec3::new(2.5, 2.5, 2.5));

    #[test]
    fn the_visible_corners_are_in_the_view_and_the_plane_is_cut_at_its_edges() {
        let cam = camera();
        let screen = Screen { camera: &cam, width: 640, height: 480 };
        let seen = visible_corners(&[ground()], &screen);
        assert!(seen.len() >= 3);
        let view_proj = cam.projection_for(4.0 / 3.0, false) * cam.view();
        for (p, d) in &seen {
            let c = view_proj * p.extend(1.0);
            assert!(c.w > 0.0 && (c.truncate() / c.w).truncate().abs().max_element() <= 1.0 + 1e-3, "{p}");
            assert!(*d >= 0.1 - 1e-4);
        }
        // The nearest visible point of the ground is where the view's bottom edge meets it:
        // from the eye at height 2.4, 20° + the camera's tilt below the horizon.
        let tilt = (1.7f32 / 6.5).atan();
        let bottom = tilt + 20f32.to_radians();
        let along = 2.4 / bottom.tan();
        let nearest = seen.iter().map(|s| s.1).fold(f32::INFINITY, f32::min);
        let expect = along * tilt.cos() + 2.4 * tilt.sin();
        assert!((nearest - expect).abs() < 1e-3 * expect, "{nearest} against {expect}");
        // A box behind the camera is not seen.
        let behind = Bounds { min: Vec3::new(-1.0, 0.0, 8.0), max: Vec3::new(1.0, 1.0, 9.0) };
        assert!(visible_corners(&[behind], &screen).is_empty());
    }

    #[test]
    fn twice_the_image_asks_twice_the_texels_up_to_the_clamp() {
        for lights in [[Some(SUN), None], [None, Some(BULB)]] {
            let small = pick(&lights, 320, 240, Some(1));
            let large = pick(&lights, 640, 480, Some(1));
            let w = |c: &Choice| c.wanted.iter().flatten().copied().fold(0.0, f32::max);
            assert!((w(&large) / w(&small) - 2.0).abs() < 1e-3, "{small} {large}");
            assert_eq!(large.resolution, 2 * small.resolution, "{small} {large}");
        }
        // Past the device's largest image, the largest.
        let cam = camera();
        let limits = Limits { max_dimension: 1024, max_bytes: u64::MAX, max_layers: 32 };
        let screen = Screen { camera: &cam, width: 8192, height: 6144 };
        let b = [ground(), sphere()];
        let c = choose(&[Some(SUN)], &all(&b), &b, &screen, None, Some(1), &limits);
        assert_eq!(c.resolution, 1024);
        // And the bytes: 7 layers of 1024² (28 MiB) do not fit in 16 MiB, 512² do.
        let limits = Limits { max_dimension: 16384, max_bytes: 16 << 20, max_layers: 32 };
        let c = choose(&[Some(SUN), Some(BULB)], &all(&b), &b, &screen, None, Some(1), &limits);
        assert_eq!(c.resolution, 512);
        // A tiny image gets the least.
        let screen = Screen { camera: &cam, width: 8, height: 6 };
        let c = choose(&[Some(SUN)], &all(&b), &b, &screen, None, Some(1), &LIMITS);
        assert_eq!(c.resolution, MIN_RESOLUTION);
    }

    #[test]
    fn wider_only_sees_more_of_the_scene_at_the_same_pixel_size() {
        // The field of view is vertical: a wider image shows more, each pixel the same size, so
        // a directional window grows with what it holds, by at most the width's factor.
        let narrow = pick(&[Some(SUN)], 320, 480, Some(1));
        let wide = pick(&[Some(SUN)], 640, 480, Some(1));
        let w = |c: &Choice| c.wanted[0].unwrap();
        assert!(w(&wide) > w(&narrow) && w(&wide) <= 2.0 * w(&narrow) + 1e-3, "{narrow} {wide}");
    }

    #[test]
    fn a_directional_texel_is_the_nearest_receivers_pixel() {
        let c = pick(&[Some(SUN)], 640, 480, Some(1));
        let cam = camera();
        let receivers = [ground(), sphere()];
        let screen = Screen { camera: &cam, width: 640, height: 480 };
        let nearest = visible_corners(&receivers, &screen).iter().map(|s| s.1).fold(f32::INFINITY, f32::min);
        let slice = fit::cascade_slice(&cam, &all(&receivers), 0, 1);
        let extent = fit::directional_extent(SUN_DIR, &all(&receivers), &cam, 4.0 / 3.0, slice);
        let texel = extent / c.wanted[0].unwrap();
        let pixel = 2.0 * nearest * 20f32.to_radians().tan() / 480.0;
        assert!((texel / pixel - 1.0).abs() < 1e-4, "{texel} {pixel}");
        // Rounded to the nearest power of two on a log scale.
        let (r, w) = (c.resolution as f32, c.wanted[0].unwrap());
        assert!(c.resolution.is_power_of_two() && r / w <= 2f32.sqrt() + 1e-3 && w / r <= 2f32.sqrt() + 1e-3, "{c}");
    }
    const SUN_DIR: Vec3 = Vec3::new(-0.4, -1.0, -0.6);

    #[test]
    fn a_point_light_nearer_its_receivers_asks_fewer_texels() {
        let far = pick(&[Some(Shadowed::Point(Vec3::new(2.5, 6.0, 2.5)))], 640, 480, None);
        let near = pick(&[Some(Shadowed::Point(Vec3::new(0.0, 1.5, 0.0)))], 640, 480, None);
        assert!(near.wanted[0].unwrap() < far.wanted[0].unwrap(), "{near} {far}");
        assert_eq!(near.cascades, 1, "no directional light: one cascade, unused");
    }

    #[test]
    fn cascades_are_chosen_where_they_need_fewer_texels_in_all() {
        // A long ground seen at a grazing angle: the near cascade's window is small and the far
        // cascades' pixels large, so more cascades need fewer texels than one.
        let cam = Camera { eye: DVec3::new(0.0, 1.0, 40.0), look: DVec3::new(0.0, 0.0, 0.0), ..camera() };
        let long = [Bounds { min: Vec3::new(-40.0, 0.0, -40.0), max: Vec3::new(40.0, 0.0, 40.0) }];
        let screen = Screen { camera: &cam, width: 640, height: 480 };
        let pick = |c| choose(&[Some(SUN)], &long[0], &long, &screen, None, c, &LIMITS);
        let cost = |c: &Choice| c.cascades as f32 * c.wanted[0].unwrap().powi(2);
        let auto = pick(None);
        assert!(auto.cascades > 1, "{auto}");
        for n in 1..=MAX_CASCADES {
            assert!(cost(&auto) <= cost(&pick(Some(n))) * 1.0001, "{auto} against {n}");
        }
        // With a point light's cube beside it (the built-in scene's lights), whose faces ask for
        // more than one cascade of this short view: more cascades only add layers.
        let short = super::tests::pick(&[Some(SUN), Some(BULB)], 640, 480, None);
        assert_eq!(short.cascades, 1, "{short}");
        // Out of layers: fewer cascades.
        let tight = choose(&[Some(SUN)], &long[0], &long, &screen, None, None, &Limits { max_layers: 1, ..LIMITS });
        assert_eq!(tight.cascades, 1);
    }

    #[test]
    fn a_forced_resolution_is_kept_with_one_cascade() {
        let cam = camera();
        let screen = Screen { camera: &cam, width: 160, height: 120 };
        let b = [ground()];
        let c = choose(&[Some(SUN)], &b[0], &b, &screen, Some(2048), None, &LIMITS);
        assert_eq!((c.resolution, c.cascades, c.auto), (2048, 1, false));
        let auto = choose(&[Some(SUN)], &b[0], &b, &screen, None, None, &LIMITS);
        assert!(auto.resolution < 2048, "{auto}");
    }
}
