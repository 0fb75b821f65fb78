//! Ray/polygon: intersect the polygon's plane, then test whether the point is inside (the notes).

use glam::{DVec2, DVec3};

use super::plane::Plane;
use super::ray::{max_axis, Hit, Intersect, Ray};

/// A planar simple polygon (convex or not). Its outward normal follows the vertex order
/// (counter-clockwise seen from the outside).
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    pub vertices: Vec<DVec3>,
    pub plane: Plane,
}

impl Polygon {
    /// Panics with fewer than 3 vertices or zero area. The plane normal is Newell's (robust for
    /// nearly collinear or slightly non-planar vertices), through the vertices' centroid.
    pub fn new(vertices: Vec<DVec3>, id: u32) -> Self {
        assert!(vertices.len() >= 3, "a polygon needs at least 3 vertices");
        let n = vertices.len();
        let newell: DVec3 = (0..n).map(|i| vertices[i].cross(vertices[(i + 1) % n])).sum();
        assert!(newell.length_squared() > 0.0, "degenerate polygon");
        let centroid = vertices.iter().copied().sum::<DVec3>() / n as f64;
        let plane = Plane::from_point_normal(centroid, newell, id);
        Self { vertices, plane }
    }

    /// Even-odd (crossing number) test of a point of the plane, in the 2D projection that drops
    /// the normal's dominant axis (which keeps the projected area largest).
    pub fn contains(&self, p: DVec3) -> bool {
        let drop = max_axis(self.plane.normal.abs());
        let project = |v: DVec3| match drop {
            0 => DVec2::new(v.y, v.z),
            1 => DVec2::new(v.z, v.x),
            _ => DVec2::new(v.x, v.y),
        };
        let q = project(p);
        let n = self.vertices.len();
        let mut inside = false;
        for i in 0..n {
            let (a, b) = (project(self.vertices[i]), project(self.vertices[(i + 1) % n]));
            // Half-open in y so a vertex exactly at q.y is counted once.
            if (a.y > q.y) != (b.y > q.y) {
                let x = a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y);
                if x > q.x {
                    inside = !inside;
                }
            }
        }
        inside
    }
}

impl Intersect for Polygon {
    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        let hit = self.plane.intersect(ray, t_min, t_max)?;
        self.contains(ray.at(hit.t)).then_some(hit)
    }
}
