//! Small f64 helpers shared by the CPU-only tests (intersect_cpu*.rs, colour*.rs).

use ashlar::sampling::Rng;
use glam::DVec3;

pub fn dv(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

/// A uniformly distributed unit vector (rejection sampling in the unit ball).
pub fn unit(rng: &mut Rng) -> DVec3 {
    loop {
        let v = dv(rng.next_f64(), rng.next_f64(), rng.next_f64()) * 2.0 - 1.0;
        let l = v.length_squared();
        if l > 1e-4 && l <= 1.0 {
            return v / l.sqrt();
        }
    }
}

/// `a` and `b` agree to a relative `rel`.
pub fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300)
}

/// The largest absolute difference between corresponding components.
pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// The distance between two hues in degrees, the short way round the circle.
pub fn hue_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}
