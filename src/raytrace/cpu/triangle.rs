//! Ray/triangle: the watertight test of Woop, Benthin & Wald, "Watertight Ray/Triangle
//! Intersection", JCGT 2(1), 2013 (the renderer's), and Möller–Trumbore 1997 for comparison.

use glam::DVec3;

use super::ray::{max_axis, Hit, Intersect, Ray};

/// A triangle; its outward normal is `(v1 - v0) × (v2 - v0)` (counter-clockwise from outside).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle {
    pub v: [DVec3; 3],
    pub id: u32,
}

impl Triangle {
    pub fn new(v0: DVec3, v1: DVec3, v2: DVec3, id: u32) -> Self {
        Self { v: [v0, v1, v2], id }
    }

    /// Unit geometric normal (winding order).
    pub fn normal(&self) -> DVec3 {
        (self.v[1] - self.v[0]).cross(self.v[2] - self.v[0]).normalize()
    }

    fn hit(&self, t: f64) -> Hit {
        Hit { t, normal: self.normal(), shape_id: self.id }
    }

    /// Watertight test (Woop et al. 2013, Fig. 2 / listing in §3): translate the vertices to the
    /// ray origin, permute so the ray's dominant axis is z (swapping x and y when that component
    /// is negative, to keep the winding), shear so the ray is the +z axis, then take the 2D edge
    /// functions `U, V, W` at the origin. A shared edge gives the two triangles bit-identical
    /// edge functions of opposite sign, so a ray through it is never lost between them; an
    /// exact zero counts as inside for both (so an edge may report two hits, never none).
    pub fn intersect_watertight(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        let d = ray.dir.to_array();
        let kz = max_axis(ray.dir.abs());
        let (mut kx, mut ky) = ((kz + 1) % 3, (kz + 2) % 3);
        if d[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        let (sx, sy, sz) = (d[kx] / d[kz], d[ky] / d[kz], 1.0 / d[kz]);
        let [a, b, c] = self.v.map(|v| (v - ray.origin).to_array());
        let shear = |p: [f64; 3]| (p[kx] - sx * p[kz], p[ky] - sy * p[kz], sz * p[kz]);
        let ((ax, ay, az), (bx, by, bz), (cx, cy, cz)) = (shear(a), shear(b), shear(c));
        let u = cx * by - cy * bx;
        let v = ax * cy - ay * cx;
        let w = bx * ay - by * ax;
        // The paper recomputes U, V, W in double when one is exactly 0 in float; this reference
        // is already f64, and a residual exact zero is a genuine edge hit.
        if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
            return None;
        }
        let det = u + v + w;
        if det == 0.0 {
            return None;
        }
        // t = T / det with the test done before the division, as in the paper.
        let t_scaled = u * az + v * bz + w * cz;
        let (t_scaled, det_abs) = if det < 0.0 { (-t_scaled, -det) } else { (t_scaled, det) };
        (t_scaled > t_min * det_abs && t_scaled < t_max * det_abs).then(|| self.hit(t_scaled / det_abs))
    }

    /// Möller & Trumbore, "Fast, Minimum Storage Ray/Triangle Intersection", JGT 2(1), 1997:
    /// barycentrics by Cramer's rule. Not watertight: neighbouring triangles round their shared
    /// edge differently, so a ray exactly through it can slip through both.
    pub fn intersect_moller_trumbore(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        let e1 = self.v[1] - self.v[0];
        let e2 = self.v[2] - self.v[0];
        let p = ray.dir.cross(e2);
        let det = e1.dot(p);
        if det == 0.0 {
            return None;
        }
        let inv = 1.0 / det;
        let s = ray.origin - self.v[0];
        let u = s.dot(p) * inv;
        if !(0.0..=1.0).contains(&u) {
            return None;
        }
        let q = s.cross(e1);
        let v = ray.dir.dot(q) * inv;
        if v < 0.0 || u + v > 1.0 {
            return None;
        }
        let t = e2.dot(q) * inv;
        (t > t_min && t < t_max).then(|| self.hit(t))
    }
}

impl Intersect for Triangle {
    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        self.intersect_watertight(ray, t_min, t_max)
    }
}
