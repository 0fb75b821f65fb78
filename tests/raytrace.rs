//! The GPU ray tracer on lavapipe with validation on: its intersections against the f64 CPU
//! reference and the stability cases where the textbook methods fail (shadow acne included).
//! Goldens and sampling: raytrace_whitted.rs, raytrace_sampling.rs, raytrace_distributed.rs.

mod common;

use ashlar::raytrace::cpu::bvh::Bvh;
use ashlar::raytrace::cpu::cylinder::Cylinder;
use ashlar::raytrace::cpu::disc::Disc;
use ashlar::raytrace::cpu::plane::Plane;
use ashlar::raytrace::cpu::polygon::Polygon;
use ashlar::raytrace::cpu::sphere::Sphere;
use ashlar::raytrace::cpu::torus::Torus;
use ashlar::raytrace::cpu::triangle::Triangle;
use ashlar::raytrace::cpu::{Hit, Intersect, Ray};
use ashlar::raytrace::gpu::{self, GpuHit, GpuRay, TraceFlags, TraceOptions};
use ashlar::sampling::Rng;
use ashlar::scene::Scene;
use common::{differing, scene, with_device};
use glam::{DVec3, Vec3};

const CAMERA: &str = "[camera]\neye = [0.0, 0.0, 5.0]\nlook = [0.0, 0.0, 0.0]\n";

/// A scene of one object (TOML lines of an `[[object]]` table).
fn one_object(object: &str) -> Scene {
    scene(&format!("{CAMERA}\n[[object]]\n{object}\n"))
}

/// `n` rays from random points on a sphere of radius `from` about `centre`, aimed at random
/// points within `spread` of it (so most hit, some graze, some miss), in f32 as the GPU gets them.
fn random_rays(n: usize, centre: Vec3, from: f32, spread: f32, seed: u64) -> Vec<GpuRay> {
    let mut rng = Rng::new(seed, 1);
    let mut unit = || {
        let v = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 - 1.0;
        v / v.length().max(1e-3)
    };
    (0..n)
        .map(|_| {
            let origin = centre + unit() * from;
            let target = centre + unit() * spread;
            GpuRay { origin, dir: target - origin, t_min: 0.0, t_max: 1e30 }
        })
        .collect()
}

fn cpu_ray(r: &GpuRay) -> Ray {
    Ray::new(r.origin.as_dvec3(), r.dir.as_dvec3())
}

/// Compares GPU hits with the reference: the largest relative error in t over rays both hit,
/// and the fraction of rays where only one of them hit (silhouette grazes).
fn compare(name: &str, gpu: &[GpuHit], cpu: &[Option<Hit>]) -> (f64, f64) {
    let mut max_rel = 0.0f64;
    let mut disagree = 0;
    let mut both = 0;
    for (g, c) in gpu.iter().zip(cpu) {
        match (g.t >= 0.0, c) {
            (true, Some(c)) => {
                both += 1;
                max_rel = max_rel.max((g.t as f64 - c.t).abs() / c.t.abs());
                let n = g.normal.as_dvec3();
                assert!(n.dot(c.normal) > 0.99, "{name}: GPU normal {n} vs CPU {}", c.normal);
            }
            (false, None) => {}
            _ => disagree += 1,
        }
    }
    let frac = disagree as f64 / gpu.len() as f64;
    eprintln!("{name}: {both} hits in both, max relative t error {max_rel:.3e}, hit/miss disagreement {frac:.4}");
    assert!(both > gpu.len() / 8, "{name}: too few hits ({both}) to compare");
    (max_rel, frac)
}

fn check_shape(d: &ashlar::vk::Device, name: &str, object: &str, cpu: &dyn Fn(&Ray) -> Option<Hit>, spread: f32) {
    let s = one_object(object);
    let rays = random_rays(2000, Vec3::new(0.3, -0.2, 0.1), 6.0, spread, name.len() as u64);
    let gpu_hits = gpu::trace_rays(d, &s, &rays, TraceFlags::default()).unwrap();
    let cpu_hits: Vec<Option<Hit>> = rays.iter().map(|r| cpu(&cpu_ray(r))).collect();
    let (max_rel, frac) = compare(name, &gpu_hits, &cpu_hits);
    assert!(max_rel < 1e-4, "{name}: relative t error {max_rel:e}");
    assert!(frac < 0.005, "{name}: hit/miss disagreement {frac}");
}

#[test]
fn gpu_intersections_match_f64_reference_per_shape() {
    let c = DVec3::new(0.3, -0.2, 0.1);
    with_device(|d| {
        let sphere = Sphere::new(c, 1.2, 0);
        check_shape(
            d,
            "sphere",
            "shape = \"sphere\"\ntranslate = [0.3, -0.2, 0.1]\nscale = 1.2",
            &|r| sphere.intersect(r, 0.0, 1e30),
            1.5,
        );
        let plane = Plane::from_point_normal(c, DVec3::Y, 0);
        check_shape(
            d,
            "plane",
            "shape = \"plane\"\ntranslate = [0.3, -0.2, 0.1]\nscale = 100.0",
            &|r| plane.intersect(r, 0.0, 1e30),
            2.0,
        );
        let disc = Disc::new(c, DVec3::Y, 1.5, 0);
        check_shape(
            d,
            "disc",
            "shape = \"disc\"\ntranslate = [0.3, -0.2, 0.1]\nscale = 1.5",
            &|r| disc.intersect(r, 0.0, 1e30),
            2.0,
        );
        // A non-uniform scale: the object-space (ellipsoid) path. Reference: the unit sphere hit
        // by the ray mapped through the inverse scale in f64 (t is the same parameter).
        let scale = DVec3::new(1.5, 0.7, 1.0);
        let unit = Sphere::new(DVec3::ZERO, 1.0, 0);
        let ellipsoid = |r: &Ray| {
            let h = unit.intersect(&Ray::new((r.origin - c) / scale, r.dir / scale), 0.0, 1e30)?;
            Some(Hit { normal: (h.normal / scale).normalize(), ..h })
        };
        check_shape(
            d,
            "ellipsoid",
            "shape = \"sphere\"\ntranslate = [0.3, -0.2, 0.1]\nscale = [1.5, 0.7, 1.0]",
            &ellipsoid,
            1.5,
        );
        // The cube [−1, 1]³ scaled by 0.8: the slab test in f64.
        let cube = |r: &Ray| {
            let (o, inv) = ((r.origin - c) / 0.8, r.dir.recip() * 0.8);
            let (t0, t1) = ((-DVec3::ONE - o) * inv, (DVec3::ONE - o) * inv);
            let (near, far) = (t0.min(t1).max_element(), t0.max(t1).min_element());
            let t = if near > 0.0 { near } else { far };
            (near <= far && t > 0.0).then(|| {
                let p = o + t * r.dir / 0.8;
                let k = ashlar::raytrace::cpu::ray::max_axis(p.abs());
                let mut n = DVec3::ZERO;
                n[k] = p[k].signum();
                Hit { t, normal: n, shape_id: 0 }
            })
        };
        check_shape(d, "cube", "shape = \"cube\"\ntranslate = [0.3, -0.2, 0.1]\nscale = 0.8", &cube, 1.2);
        let cyl = Cylinder::new(c - DVec3::Y, c + DVec3::Y, 1.0, 0);
        check_shape(
            d,
            "cylinder",
            "shape = \"cylinder\"\ntranslate = [0.3, -0.2, 0.1]",
            &|r| cyl.intersect(r, 0.0, 1e30),
            1.5,
        );
        let torus = Torus::new(c, 1.0, 0.3, 0);
        check_shape(
            d,
            "torus",
            "shape = \"torus\"\nmajor_radius = 1.0\nminor_radius = 0.3\ntranslate = [0.3, -0.2, 0.1]",
            &|r| torus.intersect(r, 0.0, 1e30),
            1.3,
        );
        let verts = [[-0.7, -0.2, -1.0], [1.6, -0.2, -0.6], [1.2, -0.2, 1.3], [0.3, -0.2, 0.4], [-0.9, -0.2, 1.0]];
        let poly = Polygon::new(verts.iter().map(|v| DVec3::from(*v)).collect(), 0);
        let vlist: Vec<String> = verts.iter().map(|v| format!("[{}, {}, {}]", v[0], v[1], v[2])).collect();
        check_shape(
            d,
            "polygon",
            &format!("shape = \"polygon\"\nvertices = [{}]", vlist.join(", ")),
            &|r| poly.intersect(r, 0.0, 1e30),
            1.5,
        );
        let mesh = ashlar::geometry::obj::load_obj(
            &ashlar::assets::Source::Dir(common::root().join("assets/scenes")),
            "../meshes/knot.obj",
        )
        .unwrap();
        let p = |i: u32| DVec3::from(Vec3::from(mesh.vertices[i as usize].position));
        let tris: Vec<Triangle> =
            mesh.indices.chunks_exact(3).map(|t| Triangle::new(p(t[0]), p(t[1]), p(t[2]), 0)).collect();
        let bvh = Bvh::build(&tris);
        // The knot's centre is near the origin; its rays aim at the middle.
        check_shape(
            d,
            "mesh (knot, BVH)",
            "shape = \"mesh\"\npath = \"../meshes/knot.obj\"",
            &|r| bvh.intersect(&tris, r, 0.0, 1e30),
            1.0,
        );
    });
}

/// Relative t errors of the naive and stable GPU sphere against the f64 reference, and the
/// same errors as distances along the ray in units of the radius.
fn sphere_errors(d: &ashlar::vk::Device, object: &str, sphere: Sphere, rays: &[GpuRay]) -> ([f64; 2], [f64; 2]) {
    let s = one_object(object);
    let reference: Vec<Option<Hit>> = rays.iter().map(|r| sphere.intersect_stable(&cpu_ray(r), 0.0, 1e30)).collect();
    let (mut rel, mut radii) = ([0.0f64; 2], [0.0f64; 2]);
    for (k, flags) in [TraceFlags::NAIVE_SPHERE, TraceFlags::default()].into_iter().enumerate() {
        let hits = gpu::trace_rays(d, &s, rays, flags).unwrap();
        for ((h, r), ray) in hits.iter().zip(&reference).zip(rays) {
            let r = r.expect("reference hit");
            let err = if h.t < 0.0 { r.t } else { (h.t as f64 - r.t).abs() };
            rel[k] = rel[k].max(err / r.t);
            radii[k] = radii[k].max(err * ray.dir.length() as f64 / sphere.radius);
        }
    }
    (rel, radii)
}

#[test]
fn stable_sphere_survives_where_the_textbook_quadratic_fails() {
    with_device(|d| {
        // A unit sphere seen from 10⁴ radii.
        let far: Vec<GpuRay> = (0..64)
            .map(|i| {
                let a = i as f32 / 64.0 * std::f32::consts::TAU;
                let target = Vec3::new(0.5 * a.cos(), 0.5 * a.sin(), 0.0);
                let origin = Vec3::new(0.0, 0.0, 1e4);
                GpuRay { origin, dir: target - origin, t_min: 0.0, t_max: 1e30 }
            })
            .collect();
        // The textbook form loses the sphere entirely here: in f32, c = |f|² − r² = 10⁸ − 1 rounds
        // to 10⁸ and b² − 4ac to 0, so every ray "grazes" at the sphere's centre distance. The
        // relative error in t is then r/|f| ≈ 1e-4 (the whole radius), not more: t is ~10⁴ radii.
        let ([naive, stable], [naive_r, stable_r]) =
            sphere_errors(d, "shape = \"sphere\"", Sphere::new(DVec3::ZERO, 1.0, 0), &far);
        eprintln!(
            "unit sphere from 1e4: max rel t error naive {naive:.3e}, stable {stable:.3e}; \
             in radii: naive {naive_r:.3e}, stable {stable_r:.3e}"
        );
        assert!(stable < 1e-6, "stable: {stable:e}");
        assert!(naive > 1e3 * stable && naive_r > 0.5, "naive should fail: {naive:e} ({naive_r} radii)");

        // A sphere of radius 10⁴ seen from 1 unit above its surface, rays down and slanted.
        let near: Vec<GpuRay> = (0..64)
            .map(|i| {
                let a = i as f32 / 64.0 * std::f32::consts::TAU;
                let origin = Vec3::new(0.0, 1e4 + 1.0, 0.0);
                let dir = Vec3::new(0.5 * a.cos(), -1.0, 0.5 * a.sin());
                GpuRay { origin, dir, t_min: 0.0, t_max: 1e30 }
            })
            .collect();
        let ([naive, stable], _) =
            sphere_errors(d, "shape = \"sphere\"\nscale = 10000.0", Sphere::new(DVec3::ZERO, 1e4, 0), &near);
        eprintln!("radius-1e4 sphere from its surface: max rel t error naive {naive:.3e}, stable {stable:.3e}");
        assert!(stable < 1e-4, "stable: {stable:e}");
        assert!(naive > 100.0 * stable, "naive should be far worse: {naive:e} vs {stable:e}");
    });
}

#[test]
fn grazing_rays_on_a_plane_stay_accurate() {
    with_device(|d| {
        let s = one_object("shape = \"plane\"\nscale = 1000.0");
        let plane = Plane::from_point_normal(DVec3::ZERO, DVec3::Y, 0);
        // From height 1, at angles 10⁻¹ … 10⁻³ rad above the plane: hits 10 … 10³ away, inside
        // the square of half-size 1000.
        let rays: Vec<GpuRay> = (0..48)
            .map(|i| {
                let angle = 10f32.powf(-1.0 - 2.0 * i as f32 / 47.0);
                let az = i as f32 * 0.37;
                let dir = Vec3::new(az.cos() * angle.cos(), -angle.sin(), az.sin() * angle.cos());
                GpuRay { origin: Vec3::new(0.0, 1.0, 0.0), dir, t_min: 0.0, t_max: 1e30 }
            })
            .collect();
        let hits = gpu::trace_rays(d, &s, &rays, TraceFlags::default()).unwrap();
        let mut worst = 0.0f64;
        for (h, r) in hits.iter().zip(&rays) {
            let c = plane.intersect(&cpu_ray(r), 0.0, 1e30).unwrap();
            assert!(h.t > 0.0, "grazing ray missed the plane (reference t = {})", c.t);
            worst = worst.max((h.t as f64 - c.t).abs() / c.t);
        }
        eprintln!("grazing rays on a plane (angles 1e-1..1e-3 rad): max rel t error {worst:.3e}");
        assert!(worst < 1e-5, "{worst:e}");
    });
}

#[test]
fn rays_along_the_torus_axis_pass_through_the_hole() {
    with_device(|d| {
        let s = one_object("shape = \"torus\"\nmajor_radius = 1.0\nminor_radius = 0.25");
        let torus = Torus::new(DVec3::ZERO, 1.0, 0.25, 0);
        let mut rng = Rng::new(5, 5);
        // From 10 (and 1000) above, nearly along −y, through points of the hole (ρ < 0.6; the tube starts at 0.75).
        let rays: Vec<GpuRay> = (0..512)
            .map(|i| {
                let height = if i % 2 == 0 { 10.0 } else { 1000.0 };
                let rho = 0.6 * rng.next_f32();
                let a = rng.next_f32() * std::f32::consts::TAU;
                let origin = Vec3::new(rho * a.cos(), height, rho * a.sin());
                let tilt = 1e-4 * (rng.next_f32() - 0.5);
                GpuRay { origin, dir: Vec3::new(tilt, -1.0, -tilt), t_min: 0.0, t_max: 1e30 }
            })
            .collect();
        for r in &rays {
            assert!(torus.intersect(&cpu_ray(r), 0.0, 1e30).is_none(), "the reference says the ray hits");
        }
        let hits = gpu::trace_rays(d, &s, &rays, TraceFlags::default()).unwrap();
        let false_hits = hits.iter().filter(|h| h.t >= 0.0).count();
        eprintln!("rays along the torus axis: {false_hits} false hits of {}", rays.len());
        assert_eq!(false_hits, 0);
    });
}

/// Far from the origin, where a world-space ε is below the coordinates' ulps: a large sphere
/// poking out of a large plane, lit by a directional light 3° above the horizon.
const ACNE: &str = include_str!("scenes/acne.toml");

#[test]
fn robust_offset_has_no_shadow_acne_where_a_tiny_epsilon_does() {
    let s = scene(ACNE);
    let (reference, robust, naive) = with_device(|d| {
        let render = |flags| {
            let opts = TraceOptions { flags, naive_epsilon: 1e-6, ..TraceOptions::default() };
            common::trace(d, &s, 128, 96, &opts).unwrap()
        };
        (render(TraceFlags::SHADOW_SKIP_SELF), render(TraceFlags::default()), render(TraceFlags::NAIVE_OFFSET))
    });
    let n = (128 * 96) as f64;
    let (bad_robust, bad_naive) = (differing(&reference, &robust) as f64 / n, differing(&reference, &naive) as f64 / n);
    eprintln!("shadow acne: speckled pixels robust {bad_robust:.4}, naive ε=1e-6 {bad_naive:.4}");
    let failures = common::root().join("target/golden-failures");
    let _ = std::fs::create_dir_all(&failures);
    let _ = naive.save(failures.join("acne-naive.png"));
    let _ = robust.save(failures.join("acne-robust.png"));
    // The speckle sits on the sphere (its hit points o + t·d are off the surface by ulps of 10³);
    // the plane is intersected in object space, whose transform rounds most of its near-surface
    // origins to exactly y = 0 (t = 0, not a hit), so it speckles rarely even with ε.
    assert!(bad_robust < 0.001, "robust offset speckles {bad_robust}");
    assert!(bad_naive > 0.01, "tiny epsilon should speckle: {bad_naive}");
}

/// A cylinder and a cone lit from above and in front, behind a disc listed first (the reported
/// scene): their lit sides are in no shadow at all, so every pixel there is plain Phong.
const QUADRIC_ACNE: &str = include_str!("scenes/quadric_acne.toml");

/// Isolated dark pixels: much darker (below 70%) than both horizontal neighbours, which are lit.
fn speckles(img: &image::RgbaImage, x0: u32, x1: u32, y0: u32, y1: u32) -> usize {
    let lum = |x: u32, y: u32| {
        let p = img.get_pixel(x, y);
        0.2126 * p[0] as f32 + 0.7152 * p[1] as f32 + 0.0722 * p[2] as f32
    };
    let mut n = 0;
    for y in y0..y1 {
        for x in x0.max(1)..x1.min(img.width() - 1) {
            let (l, c, r) = (lum(x - 1, y), lum(x, y), lum(x + 1, y));
            if l > 40.0 && r > 40.0 && c < 0.7 * l.min(r) {
                n += 1;
            }
        }
    }
    n
}

#[test]
fn cylinder_and_cone_sides_have_no_shadow_acne() {
    let s = scene(QUADRIC_ACNE);
    let (robust, reference) = with_device(|d| {
        let render = |flags| {
            let opts = TraceOptions { flags, ..TraceOptions::default() };
            common::trace(d, &s, 160, 120, &opts).unwrap()
        };
        (render(TraceFlags::default()), render(TraceFlags::SHADOW_SKIP_SELF))
    });
    let failures = common::root().join("target/golden-failures");
    let _ = std::fs::create_dir_all(&failures);
    let _ = robust.save(failures.join("quadric-acne.png"));
    let _ = reference.save(failures.join("quadric-acne-reference.png"));
    let (w, h) = (robust.width(), robust.height());
    let (dots, dots_ref) = (speckles(&robust, 0, w, 0, h), speckles(&reference, 0, w, 0, h));
    let differ = differing(&reference, &robust);
    eprintln!("cylinder/cone acne: {dots} isolated dark pixels (reference {dots_ref}), {differ} pixels differ from the skip-self reference");
    assert_eq!(dots_ref, 0, "the skip-self reference itself speckles");
    assert_eq!(dots, 0, "isolated dark pixels on the cylinder and cone");
    assert!(differ <= 2, "{differ} pixels differ from the skip-self reference");
}
