//! Ray/torus: a quartic.
//!
//! The torus has major radius `R` (centre to tube centre) and minor radius `r` (tube), centred at
//! `center` with its axis along **y**: `(x² + y² + z² + R² - r²)² = 4R²(x² + z²)` in local
//! coordinates. The notes write `4R²(x² + y²)`, i.e. the axis along z; y is used because the
//! renderer is y-up, so a torus lies flat on a ground plane `y = const` like a ring on a table.
//!
//! Two solvers:
//! - [`Torus::intersect_robust`] (the renderer's): move the ray origin to the point of the ray's
//!   line closest to the centre and scale by `1/(R + r)`, so the torus fits the unit sphere, the
//!   cubic coefficient vanishes and every coefficient is O(1); all real roots then lie in
//!   `[-1, 1]` (searched slightly beyond), found by isolation and bracketed Newton
//!   ([`super::poly`], Yuksel 2022).
//! - [`Torus::intersect_ferrari`]: the textbook closed form (Ferrari with Cardano's resolvent
//!   cubic) on the unscaled quartic in `t`, for comparison. Seen from far away its coefficients
//!   span many orders of magnitude and it invents roots (false hits in the hole) or loses them.

use glam::DVec3;

use super::poly::{roots_in, MAX_DEGREE};
use super::quadratic::naive_roots;
use super::ray::{first_hit, Hit, Intersect, Ray};

/// Half-width of the root search interval in the scaled frame (the torus spans [-1, 1]).
const SEARCH: f64 = 1.0 + 1.0 / 64.0;

/// A torus around the y-axis through `center`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Torus {
    pub center: DVec3,
    /// `R`, centre to tube centre.
    pub major: f64,
    /// `r`, tube radius (`r < R`: a ring torus with a hole).
    pub minor: f64,
    pub id: u32,
}

/// The quartic `Σ c[i] tⁱ` (ascending powers) for the local ray `o + t d` (no unit length
/// needed). With `g = |o + td|² + R² - r²` and `ρ² = (o_x + t d_x)² + (o_z + t d_z)²`, it is
/// `g² - 4R²ρ²`; negative inside the tube, positive outside.
pub fn quartic(o: DVec3, d: DVec3, major: f64, minor: f64) -> [f64; 5] {
    let (a, b, m) = (d.dot(d), o.dot(d), o.dot(o) + major * major - minor * minor);
    let r4 = 4.0 * major * major;
    let (dxz, oxz, odxz) = (d.x * d.x + d.z * d.z, o.x * o.x + o.z * o.z, o.x * d.x + o.z * d.z);
    [m * m - r4 * oxz, 4.0 * b * m - 2.0 * r4 * odxz, 2.0 * a * m + 4.0 * b * b - r4 * dxz, 4.0 * a * b, a * a]
}

impl Torus {
    pub fn new(center: DVec3, major: f64, minor: f64, id: u32) -> Self {
        Self { center, major, minor, id }
    }

    /// Unit outward normal at a point on the surface: away from the nearest tube-centre point.
    pub fn normal_at(&self, p: DVec3) -> DVec3 {
        let q = p - self.center;
        let ring = DVec3::new(q.x, 0.0, q.z).normalize_or_zero() * self.major;
        (q - ring).normalize()
    }

    /// All ray parameters (units of `ray.dir`) where the ray's line meets the torus, ascending:
    /// the robust solve.
    pub fn roots_robust(&self, ray: &Ray) -> ([f64; MAX_DEGREE], usize) {
        let len = ray.dir.length();
        let d = ray.dir / len;
        let o = ray.origin - self.center;
        let t_closest = -o.dot(d);
        let scale = 1.0 / (self.major + self.minor);
        let local = (o + t_closest * d) * scale;
        let mut roots = [0.0; MAX_DEGREE];
        // The torus lies in the unit ball; a line that misses the ball misses the torus.
        if local.length_squared() > 1.0 {
            return (roots, 0);
        }
        let c = quartic(local, d, self.major * scale, self.minor * scale);
        // Every root is within [-1, 1]; the outer equator's are exactly at ±1, so search a little
        // beyond, where the quartic is positive (outside the tube) and cannot add roots.
        let n = roots_in(&c, -SEARCH, SEARCH, &mut roots);
        for u in &mut roots[..n] {
            *u = (t_closest + *u / scale) / len;
        }
        (roots, n)
    }

    /// All ray parameters where the line meets the torus, by the textbook closed form on the
    /// unscaled quartic (comparison variant), ascending.
    pub fn roots_ferrari(&self, ray: &Ray) -> ([f64; MAX_DEGREE], usize) {
        let c = quartic(ray.origin - self.center, ray.dir, self.major, self.minor);
        ferrari(c)
    }

    /// The closest hit with the robust solve (the renderer's).
    pub fn intersect_robust(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        let (roots, n) = self.roots_robust(ray);
        first_hit(&roots[..n], t_min, t_max, self.id, |t| self.normal_at(ray.at(t)))
    }

    /// The closest hit with the textbook Ferrari solve (comparison variant).
    pub fn intersect_ferrari(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        let (roots, n) = self.roots_ferrari(ray);
        first_hit(&roots[..n], t_min, t_max, self.id, |t| self.normal_at(ray.at(t)))
    }
}

impl Intersect for Torus {
    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        self.intersect_robust(ray, t_min, t_max)
    }
}

/// The largest real root of the monic cubic `x³ + a x² + b x + c` by Cardano / Viète's
/// trigonometric form (textbook, as Ferrari's resolvent needs).
fn cubic_largest_root(a: f64, b: f64, c: f64) -> f64 {
    let p = b - a * a / 3.0;
    let q = 2.0 * a * a * a / 27.0 - a * b / 3.0 + c;
    let disc = q * q / 4.0 + p * p * p / 27.0;
    let z = if disc > 0.0 {
        let s = disc.sqrt();
        (-q / 2.0 + s).cbrt() + (-q / 2.0 - s).cbrt()
    } else {
        let rho = (-p / 3.0).sqrt();
        let cos_phi = (-q / 2.0 / (rho * rho * rho)).clamp(-1.0, 1.0);
        2.0 * rho * (cos_phi.acos() / 3.0).cos()
    };
    z - a / 3.0
}

/// Real roots of `Σ c[i] tⁱ` by Ferrari's method, ascending (textbook; unstable by design).
/// Depress `t = y - b/4` to `y⁴ + p y² + q y + r`, take a positive root `m` of the resolvent
/// `m³ + p m² + (p²/4 - r) m - q²/8 = 0`, then with `s = √(2m)` the quartic factors into
/// `y² ∓ s y + p/2 + m ± q/(2s)`.
pub fn ferrari(c: [f64; 5]) -> ([f64; MAX_DEGREE], usize) {
    let (b, cc, d, e) = (c[3] / c[4], c[2] / c[4], c[1] / c[4], c[0] / c[4]);
    let p = cc - 3.0 * b * b / 8.0;
    let q = d - b * cc / 2.0 + b * b * b / 8.0;
    let r = e - b * d / 4.0 + b * b * cc / 16.0 - 3.0 * b * b * b * b / 256.0;
    let mut ys = Vec::with_capacity(4);
    if q == 0.0 {
        // Biquadratic: z = y².
        if let Some((z0, z1)) = naive_roots(1.0, p, r) {
            for z in [z0, z1].into_iter().filter(|&z| z >= 0.0) {
                ys.extend([-z.sqrt(), z.sqrt()]);
            }
        }
    } else {
        let m = cubic_largest_root(p, p * p / 4.0 - r, -q * q / 8.0);
        if m > 0.0 {
            let s = (2.0 * m).sqrt();
            for k in [1.0, -1.0] {
                if let Some((y0, y1)) = naive_roots(1.0, -k * s, p / 2.0 + m + k * q / (2.0 * s)) {
                    ys.extend([y0, y1]);
                }
            }
        }
    }
    let mut roots = [0.0; MAX_DEGREE];
    let mut ts: Vec<f64> = ys.into_iter().map(|y| y - b / 4.0).collect();
    ts.sort_by(f64::total_cmp);
    roots[..ts.len()].copy_from_slice(&ts);
    (roots, ts.len())
}
