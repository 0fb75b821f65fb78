//! Origins of secondary (shadow, reflection, refraction) rays, offset off the surface so that
//! the new ray does not hit the surface it starts on ("shadow acne").
//!
//! f32, because the renderer traces in f32 on the GPU and this is its reference. The GPU moves
//! the origin past a bound on the hit point's error ([`offset_by_error`], PBRT's method, with
//! the bounds of shaders/include/raytrace/surface.glsl, e.g. [`sphere_point_error`]); Wächter & Binder's
//! ulp offset ([`offset_ray_origin`]) and the naive `p + εn` ([`offset_naive`]) are the
//! comparison methods.

use glam::Vec3;

/// Below this magnitude a coordinate is offset by a fixed float amount instead of in ulps.
const ORIGIN: f32 = 1.0 / 32.0;
/// The fixed float offset near the origin.
const FLOAT_SCALE: f32 = 1.0 / 65536.0;
/// Ulps of offset per unit of normal component.
const INT_SCALE: f32 = 256.0;

/// γ_n = n·u / (1 − n·u), u = 2⁻²⁴: a bound on the relative error of n rounded f32 operations
/// (Higham, "Accuracy and Stability of Numerical Algorithms", 2nd ed., §3.1).
pub fn gamma(n: f32) -> f32 {
    let u = f32::EPSILON * 0.5;
    n * u / (1.0 - n * u)
}

/// The next float above `x` (0 steps to the smallest normal float), as `next_float_up` in
/// raytrace/surface.glsl.
pub fn next_float_up(x: f32) -> f32 {
    if x == 0.0 {
        return f32::MIN_POSITIVE;
    }
    let bits = x.to_bits() as i32 + if x > 0.0 { 1 } else { -1 };
    f32::from_bits(bits as u32)
}

/// `p + err·n`, then each coordinate one float further along `n` (PBRT 3rd ed. §3.9.5,
/// OffsetRayOrigin): the origin is at least `err` from `p` along the unit normal `n` whatever the
/// sum's rounding. `err` bounds `p`'s distance from the surface along `n` (`offset_by_error` in
/// raytrace/surface.glsl).
pub fn offset_by_error(p: Vec3, n: Vec3, err: f32) -> Vec3 {
    let o = p + err * n;
    let step = |o: f32, n: f32| {
        if n > 0.0 {
            next_float_up(o)
        } else if n < 0.0 {
            -next_float_up(-o)
        } else {
            o
        }
    };
    Vec3::new(step(o.x, n.x), step(o.y, n.y), step(o.z, n.z))
}

/// Roundings of a shape's own arithmetic on a ray that leaves it (`SHAPE_ROUNDINGS` in
/// raytrace/surface.glsl).
pub const SHAPE_ROUNDINGS: f32 = 16.0;

/// The bound on the error, along the normal `n`, of the point `p = c + r·n` of a world-space
/// sphere (surface_at's OBJ_SPHERE_WORLD case, raytrace/surface.glsl): the sum's rounding, γ₄(|c| + |p|) per
/// coordinate, and radially γ₁₆·r for the normalisation, the product and the intersection's own
/// `o − c` and compensated `f·f − r²`.
pub fn sphere_point_error(c: Vec3, r: f32, p: Vec3, n: Vec3) -> f32 {
    n.abs().dot(gamma(4.0) * (c.abs() + p.abs())) + gamma(SHAPE_ROUNDINGS) * r
}

/// Wächter & Binder, "A Fast and Robust Method for Avoiding Self-Intersection", Ray Tracing Gems
/// 2019, ch. 6 (listing 6-1): move each coordinate of `p` by `256·n` units in the last place, so
/// the offset grows with the coordinate's own rounding error instead of being one world-scale
/// epsilon; near 0, where ulps vanish, by `n/65536`.
///
/// `n` is the unit *geometric* normal on the side the new ray leaves from (flip it for
/// transmission). The method assumes `p` is as accurate as its own magnitude allows, i.e.
/// computed from the surface (barycentrics, or re-projected onto a sphere), not as `o + t·d`
/// whose error scales with `|o|` and `t` (§6.2.2 of the chapter). Even then it fails where `p`
/// is small but was computed from large numbers (the top of a sphere of radius 1000 centred at
/// y = −1000: error ≈ 6e-5, offset 1.5e-5), and its fixed 1/65536 near the origin lifts shadow
/// rays over anything thinner in a small scene: the stability study measures both.
pub fn offset_ray_origin(p: Vec3, n: Vec3) -> Vec3 {
    let offset = |p: f32, n: f32| {
        if p.abs() < ORIGIN {
            return p + FLOAT_SCALE * n;
        }
        let ulps = (INT_SCALE * n) as i32;
        // Adding to the bit pattern moves away from 0 for positive `ulps` whatever p's sign, so
        // the sign of p decides the direction.
        let ulps = if p < 0.0 { -ulps } else { ulps };
        f32::from_bits((p.to_bits() as i32).wrapping_add(ulps) as u32)
    };
    Vec3::new(offset(p.x, n.x), offset(p.y, n.y), offset(p.z, n.z))
}

/// The naive `p + ε n` with one world-space epsilon (comparison variant): too small an ε is lost
/// in `p`'s rounding far from the origin (acne), too large a one detaches shadows from contacts.
pub fn offset_naive(p: Vec3, n: Vec3, eps: f32) -> Vec3 {
    p + eps * n
}
