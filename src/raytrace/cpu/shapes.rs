//! Brute-force closest hit over a list of shapes: the reference a GPU "trace a batch of rays,
//! write t, normal and id" pass is compared with.

use super::cylinder::Cylinder;
use super::disc::Disc;
use super::plane::Plane;
use super::polygon::Polygon;
use super::ray::{closest, Hit, Intersect, Ray};
use super::sphere::Sphere;
use super::torus::Torus;
use super::triangle::Triangle;

/// Every analytic shape; each carries its own `id`, reported in [`Hit::shape_id`].
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Plane(Plane),
    Disc(Disc),
    Polygon(Polygon),
    Sphere(Sphere),
    Cylinder(Cylinder),
    Torus(Torus),
    Triangle(Triangle),
}

impl Intersect for Shape {
    /// Each shape's renderer variant: stable sphere, robust torus, watertight triangle.
    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        match self {
            Shape::Plane(s) => s.intersect(ray, t_min, t_max),
            Shape::Disc(s) => s.intersect(ray, t_min, t_max),
            Shape::Polygon(s) => s.intersect(ray, t_min, t_max),
            Shape::Sphere(s) => s.intersect(ray, t_min, t_max),
            Shape::Cylinder(s) => s.intersect(ray, t_min, t_max),
            Shape::Torus(s) => s.intersect(ray, t_min, t_max),
            Shape::Triangle(s) => s.intersect(ray, t_min, t_max),
        }
    }
}

/// The closest hit over all shapes in `(t_min, t_max)`.
pub fn closest_hit(shapes: &[Shape], ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
    closest(shapes.iter().map(|s| s.intersect(ray, t_min, t_max)))
}

/// Whether anything lies in `(t_min, t_max)` (shadow rays: set `t_max` to the light's distance).
pub fn any_hit(shapes: &[Shape], ray: &Ray, t_min: f64, t_max: f64) -> bool {
    shapes.iter().any(|s| s.intersect(ray, t_min, t_max).is_some())
}
