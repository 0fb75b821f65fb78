//! Ray/finite cylinder with caps, the notes' equations: axis `p₁ → p₂`, unit axis `v_a`,
//! side `(q - p₁ - (v_a·(q - p₁))v_a)² = r²` with `v_a·(q - p₁) > 0` and `v_a·(q - p₂) < 0`, and
//! the two caps `v_a·(q - pᵢ) = 0, |q - pᵢ|² < r²`. (The notes write `p_a` in the side equation;
//! any point of the axis works, `p₁` is used.)

use glam::DVec3;

use super::disc::Disc;
use super::quadratic::stable_roots;
use super::ray::{closest, Hit, Intersect, Ray};

/// A closed cylinder from `p1` to `p2` of `radius`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cylinder {
    pub p1: DVec3,
    pub p2: DVec3,
    pub radius: f64,
    pub id: u32,
}

impl Cylinder {
    pub fn new(p1: DVec3, p2: DVec3, radius: f64, id: u32) -> Self {
        Self { p1, p2, radius, id }
    }

    fn axis(&self) -> DVec3 {
        (self.p2 - self.p1).normalize()
    }

    /// The bottom (at `p1`, facing away from `p2`) and top caps.
    pub fn caps(&self) -> [Disc; 2] {
        let va = self.axis();
        [Disc::new(self.p1, -va, self.radius, self.id), Disc::new(self.p2, va, self.radius, self.id)]
    }

    /// The closest hit on the curved side only. The side equation is a quadratic in `t` with
    /// `A = D - (D·v_a)v_a`, `B = Δp - (Δp·v_a)v_a`, `Δp = O - p₁`: `A² t² + 2(A·B) t + B² - r² = 0`,
    /// solved in the stable form.
    pub fn intersect_side(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        let va = self.axis();
        let height = self.p1.distance(self.p2);
        let reject = |v: DVec3| v - v.dot(va) * va;
        let (a_vec, b_vec) = (reject(ray.dir), reject(ray.origin - self.p1));
        let a = a_vec.length_squared();
        if a == 0.0 {
            return None; // parallel to the axis: only the caps can be hit
        }
        let half_b = a_vec.dot(b_vec);
        let c = b_vec.length_squared() - self.radius * self.radius;
        let (t0, t1) = stable_roots(a, half_b, half_b * half_b - a * c, c)?;
        [t0, t1].into_iter().find_map(|t| {
            let along = (ray.at(t) - self.p1).dot(va);
            (t > t_min && t < t_max && along > 0.0 && along < height).then(|| Hit {
                t,
                normal: reject(ray.at(t) - self.p1).normalize(),
                shape_id: self.id,
            })
        })
    }
}

impl Intersect for Cylinder {
    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        let [bottom, top] = self.caps();
        closest([
            self.intersect_side(ray, t_min, t_max),
            bottom.intersect(ray, t_min, t_max),
            top.intersect(ray, t_min, t_max),
        ])
    }
}
