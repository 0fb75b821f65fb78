//! Ray/plane, the notes' formula: plane `P·N + d = 0`, ray `O + sD`, `s = -(d + N·O) / (N·D)`.

use glam::DVec3;

use super::ray::{in_range, Hit, Intersect, Ray};
use super::real::{dot, Real, V3};

/// An infinite plane `P·N + d = 0` with unit normal `N` (its outward side).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    pub normal: DVec3,
    pub d: f64,
    pub id: u32,
}

/// The notes' `s = -(d + N·O) / (N·D)`; `None` for a ray parallel to the plane.
/// Generic so the grazing-ray test can run it in f32. Note `d + N·O` cancels when the plane and
/// the origin are both far from the world origin; `N·(P₀ - O)` would not, but the notes' form is
/// exact for the axis-aligned planes scenes mostly use, so it is kept.
pub fn plane_t<T: Real>(normal: V3<T>, d: T, origin: V3<T>, dir: V3<T>) -> Option<T> {
    let denom = dot(normal, dir);
    (denom != T::ZERO).then(|| -(d + dot(normal, origin)) / denom)
}

impl Plane {
    /// The plane through `point` with normal `normal` (normalised here).
    pub fn from_point_normal(point: DVec3, normal: DVec3, id: u32) -> Self {
        let normal = normal.normalize();
        Self { normal, d: -normal.dot(point), id }
    }

    /// Ray parameter of the plane crossing in `(t_min, t_max)`, if any.
    pub fn t(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64> {
        let (n, o, d) = (self.normal.to_array(), ray.origin.to_array(), ray.dir.to_array());
        in_range(plane_t(n, self.d, o, d)?, t_min, t_max)
    }

    /// Signed distance of `p` from the plane (positive on the normal's side).
    pub fn distance(&self, p: DVec3) -> f64 {
        self.normal.dot(p) + self.d
    }
}

impl Intersect for Plane {
    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        Some(Hit { t: self.t(ray, t_min, t_max)?, normal: self.normal, shape_id: self.id })
    }
}
