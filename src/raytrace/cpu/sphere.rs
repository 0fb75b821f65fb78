//! Ray/sphere: the notes' textbook quadratic and the numerically stable form of Haines, Günther
//! & Akenine-Möller, "Precision Improvements for Ray/Sphere Intersection", Ray Tracing Gems 2019.
//!
//! Both are generic over [`Real`] so the stability tests can run them in f32 against f64.

use glam::DVec3;

use super::quadratic::{naive_roots, stable_roots};
use super::ray::{first_hit, Hit, Intersect, Ray};
use super::real::{dot, norm2_minus_sq, scale, sub, sub_scaled, Real, V3};

/// A sphere `(P - C)·(P - C) = r²`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    pub center: DVec3,
    pub radius: f64,
    pub id: u32,
}

/// The notes' roots, ascending, in units of `dir`: `a = D·D`, `b = 2D·(O - C)`,
/// `c = (O - C)² - r²`, `s = (-b ± √(b² - 4ac)) / 2a`. Inaccurate far from a small sphere (b² and
/// 4ac agree in most digits) and for the near root of a large one (`-b + √…` cancels).
pub fn roots_naive<T: Real>(origin: V3<T>, dir: V3<T>, center: V3<T>, radius: T) -> Option<(T, T)> {
    let f = sub(origin, center);
    let two = T::ONE + T::ONE;
    // The notes' c, deliberately uncompensated.
    let c = dot(f, f) - radius * radius;
    naive_roots(dot(dir, dir), two * dot(dir, f), c)
}

/// The stable roots, ascending, in units of `dir` (Haines et al. 2019, listing 7-1):
/// with `d` the unit direction and `f = O - C`, the quarter discriminant is
/// `Δ = r² - |f - (f·d)d|²` (the squared distance from the centre to the ray's line, taken from
/// a short vector instead of the difference of two large numbers), `q = -(f·d + sign(f·d)√Δ)`,
/// and the roots are `q` and `c/q` with `a = 1`.
///
/// One addition to the paper: `c = f·f - r²` is compensated ([`norm2_minus_sq`]). The paper forms
/// it plainly, which in f32 leaves a relative error of about `ε r / h` in the near root `c/q`
/// when the origin is at height `h` above a sphere of radius `r`: measured 5.5e-4 for r = 10⁴,
/// h = 1, against 3e-6 compensated (tests/intersect_cpu.rs). A GLSL port needs `fma` and
/// `precise` on the compensation so the compiler cannot re-associate it away.
pub fn roots_stable<T: Real>(origin: V3<T>, dir: V3<T>, center: V3<T>, radius: T) -> Option<(T, T)> {
    let len = dot(dir, dir).sqrt();
    let d = scale(T::ONE / len, dir);
    let f = sub(origin, center);
    let half_b = dot(f, d);
    let fd = sub_scaled(f, half_b, d);
    let quarter_disc = radius * radius - dot(fd, fd);
    let (t0, t1) = stable_roots(T::ONE, half_b, quarter_disc, norm2_minus_sq(f, radius))?;
    Some((t0 / len, t1 / len))
}

type Roots = fn(V3<f64>, V3<f64>, V3<f64>, f64) -> Option<(f64, f64)>;

impl Sphere {
    pub fn new(center: DVec3, radius: f64, id: u32) -> Self {
        Self { center, radius, id }
    }

    /// Unit outward normal at a point on the surface.
    pub fn normal_at(&self, p: DVec3) -> DVec3 {
        (p - self.center) / self.radius
    }

    /// The closest hit with the notes' textbook quadratic (comparison variant).
    pub fn intersect_naive(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        self.hit_with(roots_naive, ray, t_min, t_max)
    }

    /// The closest hit with the stable formulation (the one the renderer uses).
    pub fn intersect_stable(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        self.hit_with(roots_stable, ray, t_min, t_max)
    }

    fn hit_with(&self, roots: Roots, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        let (o, d, c) = (ray.origin.to_array(), ray.dir.to_array(), self.center.to_array());
        let (t0, t1) = roots(o, d, c, self.radius)?;
        first_hit(&[t0, t1], t_min, t_max, self.id, |t| self.normal_at(ray.at(t)))
    }
}

impl Intersect for Sphere {
    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        self.intersect_stable(ray, t_min, t_max)
    }
}
