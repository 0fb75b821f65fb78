//! Ray origin offsets on the CPU: the error-bounded offset (Wächter & Binder) against a naive
//! ε, measured as shadow acne.

mod common;

use ashlar::raytrace::cpu::offset::{offset_naive, offset_ray_origin};
use ashlar::raytrace::cpu::plane::plane_t;
use ashlar::raytrace::cpu::sphere::roots_stable;
use ashlar::sampling::Rng;
use common::cpu::{dv, unit};
use glam::Vec3;

// ---------------------------------------------------------------- shadow acne

/// Fractions of shadow rays that hit the surface they leave, for the naive offset with `eps`
/// and the Wächter–Binder offset, over surface points produced by `surface` (point, unit
/// normal, both f32) and a light `angle` radians above each point's tangent plane.
fn acne(
    rng: &mut Rng,
    eps: f32,
    angle: f64,
    surface: &dyn Fn(&mut Rng) -> (Vec3, Vec3),
    self_hit: &dyn Fn(Vec3, Vec3) -> bool,
) -> (f64, f64) {
    let (mut naive, mut robust, n) = (0, 0, 20_000);
    for _ in 0..n {
        let (p, normal) = surface(rng);
        let nd = normal.as_dvec3();
        let u = unit(rng);
        let tangent = (u - nd * u.dot(nd)).normalize();
        let light = (tangent * angle.cos() + nd * angle.sin()).as_vec3();
        naive += self_hit(offset_naive(p, normal, eps), light) as u32;
        robust += self_hit(offset_ray_origin(p, normal), light) as u32;
    }
    (naive as f64 / n as f64, robust as f64 / n as f64)
}

#[test]
fn robust_offset_removes_shadow_acne() {
    // A world of scale 10³ in f32: a sphere of radius 10³ and a tilted plane, lit at 1° above
    // the tangent plane. Hit points come from f32 primary rays, then re-projected onto the
    // surface as Wächter & Binder require (see `offset_ray_origin`).
    let mut rng = Rng::new(14, 0);
    let (c, r) = (Vec3::new(300.0, 1000.0, -500.0), 1000.0f32);
    let camera = Vec3::new(-200.0, 1800.0, 2500.0);
    let sphere_point = |rng: &mut Rng| loop {
        let target = c.as_dvec3() + unit(rng) * r as f64;
        let d = (target.as_vec3() - camera).normalize();
        if let Some((t, _)) = roots_stable(camera.to_array(), d.to_array(), c.to_array(), r) {
            let p = camera + t * d;
            let n = (p - c).normalize();
            return (c + r * n, n);
        }
    };
    let sphere_hit = |o: Vec3, d: Vec3| {
        roots_stable(o.to_array(), d.to_array(), c.to_array(), r).is_some_and(|(t0, t1)| t0 > 0.0 || t1 > 0.0)
    };
    let n = Vec3::new(1.0, 3.0, 2.0).normalize();
    let d = -n.dot(Vec3::new(500.0, -200.0, 800.0));
    let plane_point = |rng: &mut Rng| {
        let target = dv(rng.next_f64(), rng.next_f64(), rng.next_f64()).as_vec3() * 2000.0 - 1000.0;
        let target = target - (n.dot(target) + d) * n;
        let dir = (target - camera).normalize();
        let t = plane_t(n.to_array(), d, camera.to_array(), dir.to_array()).unwrap();
        let p = camera + t * dir;
        (p - (n.dot(p) + d) * n, n)
    };
    let plane_hit = |o: Vec3, l: Vec3| plane_t(n.to_array(), d, o.to_array(), l.to_array()).is_some_and(|t| t > 0.0);
    println!("acne: surface, eps, naive fraction, robust fraction (1° light)");
    let angle = 1f64.to_radians();
    for eps in [1e-7f32, 1e-4] {
        let s = acne(&mut rng, eps, angle, &sphere_point, &sphere_hit);
        let p = acne(&mut rng, eps, angle, &plane_point, &plane_hit);
        println!("acne: sphere {eps:e} {:.4} {:.4}", s.0, s.1);
        println!("acne: plane  {eps:e} {:.4} {:.4}", p.0, p.1);
        assert_eq!((s.1, p.1), (0.0, 0.0), "robust offset self-shadowed");
        if eps == 1e-7 {
            assert!(s.0 > 0.1 && p.0 > 0.1, "tiny epsilon did not speckle: {s:?} {p:?}");
        }
    }
}

#[test]
fn offset_moves_by_ulps_and_by_a_float_near_zero() {
    let p = Vec3::new(1000.0, -1000.0, 0.001);
    let o = offset_ray_origin(p, Vec3::new(1.0, 1.0, 1.0) / 3f32.sqrt());
    let ulp = 1000f32.next_up() - 1000.0;
    // 256/√3 → 147 ulps: up for +x, up (towards 0) for the negative y; a fixed float near 0.
    assert_eq!(o.x, 1000.0 + 147.0 * ulp);
    assert_eq!(o.y, -1000.0 + 147.0 * ulp);
    assert!((o.z - (0.001 + 1.0 / 65536.0 / 3f32.sqrt())).abs() < 1e-9);
    assert_eq!(offset_naive(p, Vec3::Y, 0.5), p + Vec3::new(0.0, 0.5, 0.0));
}
