//! Ray/disc: intersect the disc's plane, then test the distance from the centre (the notes).

use glam::DVec3;

use super::plane::Plane;
use super::ray::{Hit, Intersect, Ray};

/// A disc of `radius` around `center` in the plane with unit `normal` (its outward side).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disc {
    pub center: DVec3,
    pub normal: DVec3,
    pub radius: f64,
    pub id: u32,
}

impl Disc {
    /// `normal` is normalised here.
    pub fn new(center: DVec3, normal: DVec3, radius: f64, id: u32) -> Self {
        Self { center, normal: normal.normalize(), radius, id }
    }

    pub fn plane(&self) -> Plane {
        Plane::from_point_normal(self.center, self.normal, self.id)
    }
}

impl Intersect for Disc {
    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        let hit = self.plane().intersect(ray, t_min, t_max)?;
        let inside = ray.at(hit.t).distance_squared(self.center) <= self.radius * self.radius;
        inside.then_some(hit)
    }
}
