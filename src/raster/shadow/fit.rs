//! Where each shadow map looks from: the world → light clip matrices, fitted each frame to the
//! scene and to what the camera sees. Plain CPU maths, tested without a device.

use glam::{Mat4, Vec3, Vec4Swizzles};

use crate::geometry::camera::Camera;

/// An axis-aligned box in world space: what the scene's draws cover.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub min: Vec3,
    pub max: Vec3,
}

impl Bounds {
    pub const EMPTY: Bounds = Bounds { min: Vec3::splat(f32::INFINITY), max: Vec3::splat(f32::NEG_INFINITY) };

    pub fn add(&mut self, p: Vec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }

    pub fn is_empty(&self) -> bool {
        !(self.min.cmple(self.max).all())
    }

    pub fn corners(&self) -> [Vec3; 8] {
        let (a, b) = (self.min, self.max);
        std::array::from_fn(|i| {
            Vec3::new(
                if i & 1 == 0 { a.x } else { b.x },
                if i & 2 == 0 { a.y } else { b.y },
                if i & 4 == 0 { a.z } else { b.z },
            )
        })
    }

    /// Adds `points` under `model` (object to world).
    pub fn add_transformed(&mut self, model: &Mat4, points: impl Iterator<Item = Vec3>) {
        for p in points {
            self.add(model.transform_point3(p));
        }
    }

    /// The largest distance from `p` to the box (to its farthest corner).
    pub fn farthest_from(&self, p: Vec3) -> f32 {
        self.corners().iter().map(|c| c.distance(p)).fold(0.0, f32::max)
    }
}

/// One layer's view: its world → light clip matrix, and the world size of one texel.
#[derive(Clone, Copy, Debug)]
pub struct LayerView {
    pub clip: Mat4,
    pub texel: f32,
}

/// A cascade's slice of the view, as distances along the camera's viewing axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slice {
    pub near: f32,
    pub far: f32,
}

/// The camera's basis: eye, unit forward, right and up (screen axes), and the tangents of half
/// the field of view vertically and horizontally.
pub(super) struct Frustum {
    pub eye: Vec3,
    pub forward: Vec3,
    pub right: Vec3,
    pub up: Vec3,
    pub tan_y: f32,
    pub tan_x: f32,
}

impl Frustum {
    pub fn new(camera: &Camera, aspect: f64) -> Self {
        let eye = camera.eye.as_vec3();
        let forward = (camera.look - camera.eye).normalize().as_vec3();
        let right = forward.cross(camera.up.as_vec3()).normalize();
        let up = right.cross(forward);
        let tan_y = (camera.fov_y.to_radians() * 0.5).tan() as f32;
        Self { eye, forward, right, up, tan_y, tan_x: tan_y * aspect as f32 }
    }

    /// The eight corners of the slice of the view between two distances along `forward`.
    pub fn corners(&self, s: Slice) -> [Vec3; 8] {
        std::array::from_fn(|i| {
            let d = if i & 4 == 0 { s.near } else { s.far };
            let x = if i & 1 == 0 { -1.0 } else { 1.0 } * d * self.tan_x;
            let y = if i & 2 == 0 { -1.0 } else { 1.0 } * d * self.tan_y;
            self.eye + self.forward * d + self.right * x + self.up * y
        })
    }
}

/// Cascade `i` of `cascades`: its slice of the view, between the camera's near plane and the
/// farthest point of the scene along the viewing axis. The "practical" split (Zhang et al. 2006,
/// "Parallel-split shadow maps"): the mean of the logarithmic split n (f/n)^(i/N), which keeps a
/// texel's size on screen constant, and the uniform split n + (f − n) i/N, which keeps the near
/// cascades from being tiny.
pub fn cascade_slice(camera: &Camera, bounds: &Bounds, i: u32, cascades: u32) -> Slice {
    let frustum = Frustum::new(camera, 1.0);
    let near = camera.near as f32;
    let far = bounds.corners().iter().map(|c| (*c - frustum.eye).dot(frustum.forward)).fold(near * 2.0, f32::max);
    let n = cascades.max(1);
    let split = |i: u32| {
        if i >= n {
            return far;
        }
        let t = i as f32 / n as f32;
        0.5 * (near * (far / near).powf(t)) + 0.5 * (near + (far - near) * t)
    };
    Slice { near: split(i), far: split(i + 1) }
}

/// A directional light's orthographic view of one slice: looking along `direction`, wide enough
/// for the part of the scene inside the slice of the camera's view (the scene's box in light
/// space, intersected with the slice's), and deep enough for every caster in the scene (a caster
/// outside the view can still shadow what is in it).
pub fn directional(
    direction: Vec3,
    bounds: &Bounds,
    camera: &Camera,
    aspect: f64,
    slice: Slice,
    resolution: u32,
) -> LayerView {
    let w = window(direction, bounds, camera, aspect, slice);
    let (tx, x0) = snap(w.x0, w.x1 - w.x0, resolution);
    let (ty, y0) = snap(w.y0, w.y1 - w.y0, resolution);
    let (width, height) = (tx * resolution as f32, ty * resolution as f32);
    // look_to_rh looks down −z: the nearest point has the largest z.
    let ortho = Mat4::orthographic_rh(x0, x0 + width, y0, y0 + height, w.near, w.far);
    LayerView { clip: ortho * w.view, texel: tx.max(ty) }
}

/// The wider side of [`directional`]'s window before it is snapped, in world units: a texel of
/// a map of n texels is about this over n.
pub fn directional_extent(direction: Vec3, bounds: &Bounds, camera: &Camera, aspect: f64, slice: Slice) -> f32 {
    let w = window(direction, bounds, camera, aspect, slice);
    (w.x1 - w.x0).max(w.y1 - w.y0)
}

/// A directional map's window in light space, padded, before it is snapped to texels.
struct Window {
    view: Mat4,
    x0: f32,
    x1: f32,
    y0: f32,
    y1: f32,
    near: f32,
    far: f32,
}

fn window(direction: Vec3, bounds: &Bounds, camera: &Camera, aspect: f64, slice: Slice) -> Window {
    let d = direction.normalize();
    let centre = 0.5 * (bounds.min + bounds.max);
    // Any up that is not along the light.
    let up = if d.y.abs() < 0.99 { Vec3::Y } else { Vec3::X };
    let view = Mat4::look_to_rh(centre, d, up);
    let to_light = |p: &Vec3| (view * p.extend(1.0)).xyz();
    let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for c in bounds.corners().iter().map(to_light) {
        lo = lo.min(c);
        hi = hi.max(c);
    }
    let (mut vlo, mut vhi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for c in Frustum::new(camera, aspect).corners(slice).iter().map(to_light) {
        vlo = vlo.min(c);
        vhi = vhi.max(c);
    }
    // The sideways extent: the scene's where the view does not reach it (or misses it).
    let (x0, x1) = (lo.x.max(vlo.x), hi.x.min(vhi.x));
    let (y0, y1) = (lo.y.max(vlo.y), hi.y.min(vhi.y));
    let (x0, x1) = if x1 > x0 { (x0, x1) } else { (lo.x, hi.x) };
    let (y0, y1) = if y1 > y0 { (y0, y1) } else { (lo.y, hi.y) };
    // A margin for the PCF kernel and the normal offset at the edges, and for a flat scene.
    let extent = (x1 - x0).max(y1 - y0).max(1e-3);
    let pad = extent * 0.02;
    // The depth range is the whole box's: it does not move with the camera.
    let depth_pad = (hi.z - lo.z).max(extent) * 0.01;
    let (near, far) = (-(hi.z + depth_pad), -(lo.z - depth_pad));
    Window { view, x0: x0 - pad, x1: x1 + pad, y0: y0 - pad, y1: y1 + pad, near, far }
}

/// Steps per octave of a snapped texel size: a texel is at most 2^(1/16) (4.4 %) larger than
/// the fit asks for.
const TEXEL_STEPS: f32 = 16.0;

/// One axis of a window at least `size` wide from `lo`, on a grid that moves only in whole
/// steps (Valient 2008, "Stable rendering of cascaded shadow maps"): the texel size rounded up
/// to a power of 2^(1/TEXEL_STEPS), one texel spare for the start moved down onto a multiple of
/// it. So a camera that moves a little gives the same matrix, bit for bit, and the map need not
/// be drawn again (src/raster/shadow/pass.rs keeps the last drawn matrices). Returns the
/// texel's world size and the snapped start.
fn snap(lo: f32, size: f32, resolution: u32) -> (f32, f32) {
    let wanted = size.max(1e-6) / (resolution.max(2) - 1) as f32;
    let texel = ((wanted.log2() * TEXEL_STEPS).ceil() / TEXEL_STEPS).exp2();
    (texel, (lo / texel).floor() * texel)
}

/// The directions of a point light's six faces, in the order shadow.glsl picks them by the
/// major axis (+x −x +y −y +z −z), with an up for each.
const FACES: [(Vec3, Vec3); 6] = [
    (Vec3::X, Vec3::NEG_Y),
    (Vec3::NEG_X, Vec3::NEG_Y),
    (Vec3::Y, Vec3::Z),
    (Vec3::NEG_Y, Vec3::NEG_Z),
    (Vec3::Z, Vec3::NEG_Y),
    (Vec3::NEG_Z, Vec3::NEG_Y),
];

/// A point light's cube faces: perspective views from `position` along each axis, a little
/// wider than 90° so that a filter kernel of `margin_texels` near a face's edge still reads
/// inside it. Returns the six views, the near and far planes, and a texel's world size at unit
/// distance along the face's axis.
pub fn point_faces(
    position: Vec3,
    bounds: &Bounds,
    resolution: u32,
    margin_texels: f32,
) -> ([LayerView; 6], f32, f32, f32) {
    let far = (bounds.farthest_from(position) * 1.01).max(1e-3);
    // The near plane bounds the depth precision (standard Z): far/near stays at 2000 or below.
    let near = (far / 2000.0).max(1e-4);
    let half_tan = 1.0 + 2.0 * margin_texels / resolution as f32;
    let proj = Mat4::perspective_rh(2.0 * half_tan.atan(), 1.0, near, far);
    let texel_at_1 = 2.0 * half_tan / resolution as f32;
    let views =
        FACES.map(|(dir, up)| LayerView { clip: proj * Mat4::look_to_rh(position, dir, up), texel: texel_at_1 });
    (views, near, far, texel_at_1)
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use glam::{DVec3, Vec3Swizzles};

    /// The camera both the fit's and the resolution's tests look with.
    pub(in crate::raster::shadow) fn camera() -> Camera {
        Camera {
            eye: DVec3::new(0.0, 2.4, 6.5),
            look: DVec3::new(0.0, 0.7, 0.0),
            up: DVec3::Y,
            fov_y: 40.0,
            near: 0.1,
            far: 100.0,
        }
    }

    fn bounds() -> Bounds {
        Bounds { min: Vec3::new(-4.0, 0.0, -4.0), max: Vec3::new(4.0, 2.0, 4.0) }
    }

    fn ndc(clip: Mat4, p: Vec3) -> Vec3 {
        let c = clip * p.extend(1.0);
        c.xyz() / c.w
    }

    #[test]
    fn the_directional_view_holds_every_visible_point_of_the_scene() {
        let b = bounds();
        let cam = camera();
        let v = directional(Vec3::new(-0.4, -1.0, -0.6), &b, &cam, 4.0 / 3.0, cascade_slice(&cam, &b, 0, 1), 1024);
        // Every point of the box that the camera sees maps into the map, depth in [0, 1]; the
        // fit is tighter than the whole box (the box's corners are partly out of view).
        let view_proj = cam.projection_for(4.0 / 3.0, false) * cam.view();
        let mut seen = 0;
        for i in 0..=20 {
            for j in 0..=10 {
                for k in 0..=20 {
                    let p =
                        b.min + (b.max - b.min) * Vec3::new(i as f32, j as f32, k as f32) / Vec3::new(20.0, 10.0, 20.0);
                    let c = view_proj * p.extend(1.0);
                    if c.w <= 0.0 || (c.xy() / c.w).abs().max_element() > 1.0 {
                        continue;
                    }
                    seen += 1;
                    let q = ndc(v.clip, p);
                    assert!(q.abs().max_element() <= 1.0 && q.z >= 0.0, "{p} → {q}");
                }
            }
        }
        assert!(seen > 1000);
        let outside = b.corners().iter().filter(|c| ndc(v.clip, **c).abs().max_element() > 1.0).count();
        assert!(outside > 0, "the map is fitted to the view, not to the whole box");
        // Nearer the light is smaller depth.
        let top = ndc(v.clip, Vec3::new(0.0, 2.0, 0.0));
        let bottom = ndc(v.clip, Vec3::new(0.0, 0.0, 0.0));
        assert!(top.z < bottom.z);
    }

    #[test]
    fn a_small_camera_move_keeps_the_directional_view_and_a_large_one_moves_it() {
        let b = bounds();
        let light = Vec3::new(-0.4, -1.0, -0.6);
        let at = |dx: f64| {
            let mut cam = camera();
            cam.eye.x += dx;
            cam.look.x += dx;
            directional(light, &b, &cam, 4.0 / 3.0, cascade_slice(&cam, &b, 0, 2), 1024)
        };
        let (a, near, far) = (at(0.0), at(1e-4), at(0.5));
        assert_eq!(a.clip, near.clip, "a move far below a texel keeps the snapped window");
        assert_ne!(a.clip, far.clip, "half a unit is many texels: the window moves");
        // The window moves by whole texels: a texel's corner lands on another texel's corner.
        if a.texel == far.texel {
            let corner = |v: &LayerView| ndc(v.clip, Vec3::ZERO).xy() * 0.5 * 1024.0;
            let moved = corner(&a) - corner(&far);
            assert!((moved - moved.round()).abs().max_element() < 1e-2, "{moved}");
        }
    }

    #[test]
    fn point_faces_cover_their_axes_and_agree_on_depth_order() {
        let b = bounds();
        let pos = Vec3::new(2.5, 2.5, 2.5);
        let (faces, near, far, _) = point_faces(pos, &b, 512, 4.0);
        assert!(near > 0.0 && far > near);
        let dirs = [Vec3::X, Vec3::NEG_X, Vec3::Y, Vec3::NEG_Y, Vec3::Z, Vec3::NEG_Z];
        for (face, dir) in faces.iter().zip(dirs) {
            // A point one unit along the face's axis is at the centre of its map.
            let p = ndc(face.clip, pos + dir);
            assert!(p.xy().length() < 1e-5 && p.z > 0.0 && p.z < 1.0, "{dir}: {p}");
            // The face's corner directions (major axis ties) are inside it.
            let off = Vec3::splat(0.999);
            let corner = pos + dir + (off - off * dir.abs());
            assert!(ndc(face.clip, corner).xy().abs().max_element() < 1.0);
            // Farther along the axis is larger depth.
            assert!(ndc(face.clip, pos + 2.0 * dir).z > p.z);
        }
    }

    #[test]
    fn cascades_split_the_view_in_order_from_near_to_the_farthest_point() {
        let s: Vec<Slice> = (0..4).map(|i| cascade_slice(&camera(), &bounds(), i, 4)).collect();
        assert_eq!(s.len(), 4);
        assert_eq!(s[0].near, 0.1);
        for w in s.windows(2) {
            assert_eq!(w[0].far, w[1].near);
            assert!(w[0].far > w[0].near);
        }
        // The farthest corner of the box, (±4, 0, −4), along the viewing axis.
        let fwd = (Vec3::new(0.0, 0.7, 0.0) - Vec3::new(0.0, 2.4, 6.5)).normalize();
        let expect = (Vec3::new(4.0, 0.0, -4.0) - Vec3::new(0.0, 2.4, 6.5)).dot(fwd);
        assert!((s[3].far - expect).abs() < 1e-4);
    }
}
