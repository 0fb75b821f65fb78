//! The ray tracer's stability study on lavapipe with validation on (issue 8): shadow acne for
//! every shape against the scene's scale and distance from the origin, and light leaking through
//! thin geometry (`ashlar::app::study::shadow_rays` builds and measures the scenes).

mod common;

use ashlar::app::study::shadow_rays::{self, Layout, Placement, Receiver, RECEIVERS, SCALES};
use ashlar::assets::Source;
use ashlar::raytrace::cpu::offset::{offset_by_error, offset_ray_origin, sphere_point_error};
use ashlar::raytrace::cpu::sphere::roots_stable;
use ashlar::raytrace::gpu::Tracer;
use ashlar::sampling::Rng;
use ashlar::vk::guard::Destroy;
use common::with_device;
use glam::{DVec3, Vec3};

fn assets() -> Source {
    Source::Dir(common::root().join("assets/scenes"))
}

/// The scene: a diffuse ground made of a sphere of radius 1000 (centre y = −1000) under a
/// directional and a point light. Its hit points' y is small, the error of c + R·d is not.
#[test]
fn sphere_ground_of_radius_1000_has_no_acne() {
    let a = with_device(|d| {
        let tracer = Tracer::new(d).unwrap();
        let a = shadow_rays::acne(d, &tracer, &assets(), Receiver::Sphere, Layout::Ground, Placement::at_origin(1.0));
        // SAFETY: every render waited for its fence.
        unsafe { tracer.destroy(d) };
        a.unwrap()
    });
    eprintln!(
        "radius-1000 sphere ground: {} of {} lit pixels darker than unshadowed ({:.4})",
        a.acne,
        a.lit,
        a.fraction()
    );
    assert!(a.lit > 1000, "the ground fills the lower part of the picture: {a:?}");
    assert_eq!(a.acne, 0, "shadow acne on the sphere ground");
}

#[test]
fn no_shadow_acne_for_any_shape_scale_or_distance() {
    let results = with_device(|d| {
        let tracer = Tracer::new(d).unwrap();
        let mut out = Vec::new();
        for layout in [Layout::Object, Layout::Ground] {
            for r in RECEIVERS {
                for far in [false, true] {
                    for k in SCALES {
                        let at = if far { Placement::far(k) } else { Placement::at_origin(k) };
                        let a = shadow_rays::acne(d, &tracer, &assets(), r, layout, at).unwrap();
                        out.push((layout, r, far, k, a));
                    }
                }
            }
        }
        // SAFETY: every render waited for its fence.
        unsafe { tracer.destroy(d) };
        out
    });
    eprintln!("acne fraction (acne/lit pixels) by scale {SCALES:?}:");
    for row in results.chunks(SCALES.len()) {
        let (layout, r, far, _, _) = row[0];
        let cells: Vec<String> =
            row.iter().map(|x| format!("{:.4} ({}/{})", x.4.fraction(), x.4.acne, x.4.lit)).collect();
        eprintln!("  {layout:?} {r:?} {}: {}", if far { "far" } else { "origin" }, cells.join("  "));
    }
    let thin: Vec<_> = results.iter().filter(|x| x.4.lit < 200).collect();
    assert!(thin.is_empty(), "receivers the lights barely reach: {thin:?}");
    let bad: Vec<_> = results.iter().filter(|x| x.4.acne > 0).collect();
    assert!(bad.is_empty(), "{} of {} cases have acne: {bad:?}", bad.len(), results.len());
}

#[test]
fn thin_geometry_casts_full_shadows_at_every_scale() {
    let results = with_device(|d| {
        let tracer = Tracer::new(d).unwrap();
        let mut out = Vec::new();
        for far in [false, true] {
            for k in SCALES {
                let at = if far { Placement::far(k) } else { Placement::at_origin(k) };
                out.push((far, k, shadow_rays::leak(d, &tracer, at).unwrap()));
            }
        }
        // SAFETY: every render waited for its fence.
        unsafe { tracer.destroy(d) };
        out
    });
    for (far, k, l) in &results {
        eprintln!(
            "leak {} scale {k:e}: {} of {} shadowed ground pixels lit, {} of {} open ones dark",
            if *far { "far" } else { "origin" },
            l.leaked,
            l.shadowed,
            l.darkened,
            l.open
        );
    }
    let bad: Vec<_> =
        results.iter().filter(|x| x.2.leaked > 0 || x.2.darkened > 0 || x.2.shadowed < 500 || x.2.open < 500).collect();
    assert!(bad.is_empty(), "{bad:?}");
}

/// The CPU reference of the same failure, in f32: hit points c + R·d̂ of primary rays near the top
/// of the sphere ground, shadow rays to lights 2° to 80° above the tangent plane. Wächter &
/// Binder's offset (scaled to p's own small coordinates) leaves origins inside; the bounded one
/// never does.
#[test]
fn error_bounded_offset_clears_the_sphere_ground_where_an_ulp_offset_does_not() {
    let (c, r) = (Vec3::new(0.0, -1000.0, 0.0), 1000.0f32);
    let eye = Vec3::new(0.0, 2.0, 6.0);
    let mut rng = Rng::new(8, 2);
    let (mut ulp, mut bounded, n) = (0, 0, 20_000);
    for _ in 0..n {
        let target = Vec3::new(rng.next_f32() * 16.0 - 8.0, 0.0, rng.next_f32() * 12.0 - 10.0);
        let d = target - eye;
        let (t, _) = roots_stable(eye.to_array(), d.to_array(), c.to_array(), r).expect("a ray at the ground hits it");
        let normal = (eye + t * d - c).normalize();
        let p = c + r * normal;
        let elevation = (2.0 + 78.0 * rng.next_f64()).to_radians();
        let azimuth = std::f64::consts::TAU * rng.next_f64();
        let nd = normal.as_dvec3();
        let tangent = nd.cross(DVec3::X).normalize();
        let tangent = tangent * azimuth.cos() + nd.cross(tangent) * azimuth.sin();
        let light = (tangent * elevation.cos() + nd * elevation.sin()).as_vec3();
        let self_hit = |o: Vec3| {
            roots_stable(o.to_array(), light.to_array(), c.to_array(), r).is_some_and(|(t0, t1)| t0 > 0.0 || t1 > 0.0)
        };
        ulp += self_hit(offset_ray_origin(p, normal)) as u32;
        bounded += self_hit(offset_by_error(p, normal, sphere_point_error(c, r, p, normal))) as u32;
    }
    let (ulp, bounded) = (ulp as f64 / n as f64, bounded as f64 / n as f64);
    eprintln!("sphere ground, f32 shadow rays that hit the sphere they leave: ulp offset {ulp:.4}, error-bounded {bounded:.4}");
    assert!(ulp > 0.1, "the ulp offset was expected to fail here: {ulp}");
    assert_eq!(bounded, 0.0);
}

/// The origin is at least `err` from p along n, in exact arithmetic, whatever the rounding of
/// the sum (every coordinate is stepped one float further).
#[test]
fn error_bounded_offset_moves_at_least_the_bound() {
    let mut rng = Rng::new(9, 3);
    for _ in 0..100_000 {
        let mut v = || rng.next_f32() * 2.0 - 1.0;
        let p = Vec3::new(v(), v(), v()) * 10f32.powi((v() * 6.0) as i32);
        let n = Vec3::new(v(), v(), v()).normalize();
        let err = (v().abs() + 1e-3) * p.abs().max_element().max(1e-6) * 1e-5;
        let o = offset_by_error(p, n, err);
        let moved = (o.as_dvec3() - p.as_dvec3()).dot(n.as_dvec3());
        assert!(moved >= err as f64 * (1.0 - 1e-6), "p {p}, n {n}, err {err}: moved {moved}");
        for i in 0..3 {
            assert!(n[i] == 0.0 || (o[i] - p[i]) * n[i] > 0.0, "coordinate {i} did not move along n");
        }
    }
}
