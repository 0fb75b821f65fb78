//! View-frustum culling on the CPU: an object whose world box lies wholly outside one of the
//! camera's clipping planes puts no fragment on screen, so its draw is left out of the frame.
//!
//! The planes are the projection's (src/geometry/camera.rs): in viewing coordinates (x right, y
//! up, z along the view) a point is inside when |x| ≤ z·t·a and |y| ≤ z·t (t = tan(fov_y / 2), a
//! the aspect), z ≥ near and, with standard Z, z ≤ far (reverse-Z has no far plane). Each plane's
//! inward normal in world space comes from the camera's basis, and a box is outside a plane when
//! its corner farthest along that normal is behind it: a test that never culls what the
//! rasterizer would draw (it may keep a box that is outside the frustum only near a corner,
//! which costs a draw, never a pixel).

use glam::DVec3;

use crate::geometry::camera::Camera;
use crate::raster::cull::Bounds;

/// A plane `normal · p + offset ≥ 0` on its inside.
#[derive(Clone, Copy, Debug)]
struct Plane {
    normal: DVec3,
    offset: f64,
}

impl Plane {
    /// Through `point` with inward `normal` (not necessarily unit).
    fn through(point: DVec3, normal: DVec3) -> Self {
        let normal = normal.normalize();
        Self { normal, offset: -normal.dot(point) }
    }

    /// The signed distance of `b`'s corner farthest along the normal.
    fn farthest(&self, b: &Bounds) -> f64 {
        let (min, max) = (b.min.as_dvec3(), b.max.as_dvec3());
        let corner = DVec3::select(self.normal.cmpge(DVec3::ZERO), max, min);
        self.normal.dot(corner) + self.offset
    }
}

/// The clipping planes of one frame's camera, in world space.
#[derive(Clone, Copy, Debug)]
pub struct Frustum {
    planes: [Plane; 6],
    /// Four sides and the near plane, and the far plane with standard Z.
    count: usize,
}

impl Frustum {
    /// The frustum `camera` projects with at `aspect` (width / height); `reverse_z`: the infinite
    /// projection, which has no far plane.
    pub fn new(camera: &Camera, aspect: f64, reverse_z: bool) -> Self {
        let [forward, right, up] = crate::geometry::camera::viewing_basis(camera.eye, camera.look, camera.up);
        let t = (camera.fov_y.to_radians() * 0.5).tan();
        let eye = camera.eye;
        let side = |n: DVec3| Plane::through(eye, n);
        let planes = [
            side(right + forward * (t * aspect)),
            side(-right + forward * (t * aspect)),
            side(up + forward * t),
            side(-up + forward * t),
            Plane::through(eye + forward * camera.near, forward),
            Plane::through(eye + forward * camera.far, -forward),
        ];
        Self { planes, count: if reverse_z { 5 } else { 6 } }
    }

    /// Whether `b` lies wholly behind one of the planes. A margin of a millionth of the box's
    /// size (and of its distance from the eye) keeps a box that touches a plane, where f32
    /// rounding of the GPU's clip could still put a fragment.
    pub fn excludes(&self, b: &Bounds) -> bool {
        let size = (b.max - b.min).as_dvec3().length();
        self.planes[..self.count].iter().any(|p| {
            let margin = 1e-6 * (size + p.offset.abs() + p.normal.dot(b.min.as_dvec3()).abs());
            p.farthest(b) < -margin
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn camera() -> Camera {
        Camera { eye: DVec3::new(0.0, 0.0, 5.0), look: DVec3::ZERO, up: DVec3::Y, fov_y: 60.0, near: 0.1, far: 20.0 }
    }

    /// The box of a ball of radius `r` about `c`.
    fn ball(c: DVec3, r: f64) -> Bounds {
        Bounds { min: (c - DVec3::splat(r)).as_vec3(), max: (c + DVec3::splat(r)).as_vec3() }
    }

    #[test]
    fn a_box_just_outside_a_side_is_excluded_and_one_partly_inside_is_not() {
        // The camera at z = 5 looks down −z: the left plane is x = −s·(5 − z), s = t·a the
        // slope (t = tan 30°, a = 2). The corner of a ball's box (radius r, centre (x, 0, 0))
        // farthest inside that plane is (x + r, ·, −r), where the plane is at −s·(5 + r): the
        // box is wholly outside when x + r < −s·(5 + r), and a hair more crosses it.
        let (aspect, r) = (2.0, 0.25);
        let f = Frustum::new(&camera(), aspect, true);
        let t = (30f64).to_radians().tan();
        let slope = t * aspect;
        let edge = -slope * (5.0 + r) - r;
        assert!(f.excludes(&ball(DVec3::new(edge - 1e-3, 0.0, 0.0), r)), "just outside the left plane");
        assert!(!f.excludes(&ball(DVec3::new(edge + 1e-3, 0.0, 0.0), r)), "a corner just inside");
        assert!(!f.excludes(&ball(DVec3::new(-5.0 * slope, 0.0, 0.0), r)), "across the plane: partly inside");
        assert!(!f.excludes(&ball(DVec3::ZERO, r)), "in the middle");
        // The same on the right, bottom and top (there the slope is t alone).
        assert!(f.excludes(&ball(DVec3::new(-edge + 1e-3, 0.0, 0.0), r)));
        assert!(!f.excludes(&ball(DVec3::new(-edge - 1e-3, 0.0, 0.0), r)));
        let vertical = -t * (5.0 + r) - r;
        assert!(f.excludes(&ball(DVec3::new(0.0, vertical - 1e-3, 0.0), r)));
        assert!(!f.excludes(&ball(DVec3::new(0.0, vertical + 1e-3, 0.0), r)));
        assert!(f.excludes(&ball(DVec3::new(0.0, -vertical + 1e-3, 0.0), r)));
        assert!(!f.excludes(&ball(DVec3::new(0.0, -vertical - 1e-3, 0.0), r)));
    }

    #[test]
    fn near_and_far_planes() {
        let c = camera();
        // Behind the eye, and wholly before the near plane (z = 5 − 0.1).
        let reverse = Frustum::new(&c, 1.0, true);
        assert!(reverse.excludes(&ball(DVec3::new(0.0, 0.0, 7.0), 0.5)));
        assert!(reverse.excludes(&ball(DVec3::new(0.0, 0.0, 4.95 + 0.01), 0.01)));
        assert!(!reverse.excludes(&ball(DVec3::new(0.0, 0.0, 4.85), 0.1)), "crosses the near plane");
        // Past the far plane (z = 5 − 20): only standard Z has one.
        let beyond = ball(DVec3::new(0.0, 0.0, -16.0), 0.5);
        assert!(!reverse.excludes(&beyond), "reverse-Z: no far plane");
        let standard = Frustum::new(&c, 1.0, false);
        assert!(standard.excludes(&beyond));
        assert!(!standard.excludes(&ball(DVec3::new(0.0, 0.0, -14.8), 0.5)), "crosses the far plane");
    }

    #[test]
    fn agrees_with_the_projection_on_points() {
        // A tiny box about a point is kept exactly when the point projects inside the clip
        // volume (within the margin): sampled over a grid that straddles every side.
        let c = Camera { eye: DVec3::new(1.0, 2.0, 3.0), look: DVec3::new(-0.5, 0.2, 0.1), ..camera() };
        let aspect = 16.0 / 9.0;
        let f = Frustum::new(&c, aspect, false);
        let clip = c.projection_for(aspect, false).as_dmat4() * c.view().as_dmat4();
        let mut both = [0; 2];
        for i in 0..40 {
            for j in 0..40 {
                for k in 0..10 {
                    let p = DVec3::new(-8.0 + 0.41 * i as f64, -8.0 + 0.41 * j as f64, -20.0 + 2.3 * k as f64);
                    let q = clip * p.extend(1.0);
                    let b = Bounds { min: p.as_vec3() - Vec3::splat(1e-4), max: p.as_vec3() + Vec3::splat(1e-4) };
                    // Inside the clip volume (Vulkan's depth 0..1), or outside it by 1% of w.
                    let inside = q.w > 0.0 && q.x.abs() < q.w && q.y.abs() < q.w && q.z > 0.0 && q.z < q.w;
                    let outside = q.w <= 0.0
                        || q.x.abs() > 1.01 * q.w
                        || q.y.abs() > 1.01 * q.w
                        || q.z < -0.01 * q.w
                        || q.z > 1.01 * q.w;
                    if inside {
                        assert!(!f.excludes(&b), "{p} projects inside but was excluded");
                    } else if outside {
                        assert!(f.excludes(&b), "{p} projects outside but was kept");
                    }
                    both[inside as usize] += 1;
                }
            }
        }
        assert!(both[0] > 100 && both[1] > 100, "the grid straddles the frustum: {both:?}");
    }
}
