//! The f64 CPU reference intersections of the analytic shapes (plane, disc, polygon, sphere,
//! cylinder, torus, a scene of them), and the stability tests that show where the textbook
//! methods fail and the robust ones do not. Triangles and the BVH: intersect_cpu_mesh.rs; ray
//! offsets and shadow acne: intersect_cpu_offset.rs. Numbers are printed; run with `--nocapture`.

mod common;

use ashlar::raytrace::cpu::cylinder::Cylinder;
use ashlar::raytrace::cpu::disc::Disc;
use ashlar::raytrace::cpu::plane::{plane_t, Plane};
use ashlar::raytrace::cpu::poly::{eval, roots_in};
use ashlar::raytrace::cpu::polygon::Polygon;
use ashlar::raytrace::cpu::shapes::{any_hit, closest_hit, Shape};
use ashlar::raytrace::cpu::sphere::{roots_naive, roots_stable, Sphere};
use ashlar::raytrace::cpu::torus::Torus;
use ashlar::raytrace::cpu::triangle::Triangle;
use ashlar::raytrace::cpu::{Hit, Intersect, Ray};
use ashlar::sampling::Rng;
use common::cpu::{close, dv, unit};
use glam::DVec3;

// ---------------------------------------------------------------- plane, disc, polygon

#[test]
fn plane_uses_the_notes_formula() {
    let p = Plane::from_point_normal(dv(0.0, 2.0, 0.0), dv(0.0, 3.0, 0.0), 7);
    assert_eq!((p.normal, p.d), (DVec3::Y, -2.0));
    let ray = Ray::new(dv(1.0, 5.0, 1.0), dv(0.0, -2.0, 0.0));
    // s = -(d + N·O) / (N·D) = -(-2 + 5) / -2 = 1.5
    let hit = p.intersect(&ray, 0.0, f64::INFINITY).unwrap();
    assert_eq!(hit, Hit { t: 1.5, normal: DVec3::Y, shape_id: 7 });
    assert_eq!(p.intersect(&ray, 0.0, 1.5), None, "t_max is exclusive");
    assert_eq!(p.intersect(&Ray::new(ray.origin, DVec3::X), 0.0, 1e9), None, "parallel");
    assert_eq!(p.intersect(&Ray::new(ray.origin, DVec3::Y), 0.0, 1e9), None, "behind");
    // From below: the normal stays outward (+y).
    let below = Ray::new(dv(0.0, -1.0, 0.0), DVec3::Y);
    assert_eq!(p.intersect(&below, 0.0, 9.0).unwrap().normal, DVec3::Y);
}

#[test]
fn grazing_rays_on_a_plane_stay_accurate_in_f32() {
    // y = 0 plane, rays from height 1 at grazing angles down to 1e-4 rad: t = 1/sin(angle).
    // N·D is the ray's own y component, so no cancellation: f32 stays within a few ulps.
    let mut worst: f64 = 0.0;
    for k in 0..200 {
        let angle = 1e-4 * 1.05f64.powi(k);
        let d64 = dv(angle.cos(), -angle.sin(), 0.0);
        let (o32, d32) = ([0.0f32, 1.0, 0.0], d64.as_vec3().to_array());
        let truth = plane_t([0.0, 1.0, 0.0], 0.0, [0.0, 1.0, 0.0], d32.map(f64::from)).unwrap();
        let t32 = plane_t([0.0f32, 1.0, 0.0], 0.0, o32, d32).unwrap() as f64;
        worst = worst.max((t32 - truth).abs() / truth);
        // The hit point lies on the plane to within the f32 rounding of o + t·d.
        let y = o32[1] + t32 as f32 * d32[1];
        assert!(y.abs() <= 2.0 * f32::EPSILON, "angle {angle}: y = {y}");
    }
    println!("plane grazing: largest f32 relative t error {worst:.2e}");
    assert!(worst < 4.0 * f32::EPSILON as f64);
}

#[test]
fn disc_hits_inside_its_radius_only() {
    let disc = Disc::new(dv(1.0, 1.0, 1.0), dv(0.0, 0.0, 2.0), 0.5, 3);
    let down = dv(0.0, 0.0, -1.0);
    let at = |x: f64| disc.intersect(&Ray::new(dv(1.0 + x, 1.0, 5.0), down), 0.0, 1e9);
    assert_eq!(at(0.49).map(|h| (h.t, h.normal, h.shape_id)), Some((4.0, DVec3::Z, 3)));
    assert!(at(0.51).is_none());
    assert!(at(-0.49).is_some());
}

#[test]
fn polygon_tests_inside_for_convex_and_concave_shapes() {
    // An L shape in the plane z = 2, counter-clockwise seen from +z.
    let l = Polygon::new(
        vec![
            dv(0.0, 0.0, 2.0),
            dv(2.0, 0.0, 2.0),
            dv(2.0, 1.0, 2.0),
            dv(1.0, 1.0, 2.0),
            dv(1.0, 2.0, 2.0),
            dv(0.0, 2.0, 2.0),
        ],
        9,
    );
    assert!(close(l.plane.normal.z, 1.0, 1e-15));
    let hit = |x: f64, y: f64| l.intersect(&Ray::new(dv(x, y, 0.0), DVec3::Z), 0.0, 1e9);
    for (x, y, inside) in [
        (0.5, 0.5, true),
        (1.5, 0.5, true),
        (0.5, 1.5, true),
        (1.5, 1.5, false), // the notch
        (2.5, 0.5, false),
        (-0.1, 1.0, false),
    ] {
        assert_eq!(hit(x, y).is_some(), inside, "({x}, {y})");
    }
    let h = hit(0.5, 0.5).unwrap();
    assert_eq!((h.t, h.shape_id), (2.0, 9));
    // A tilted triangle-shaped polygon agrees with the triangle test.
    let mut rng = Rng::new(4, 4);
    let v = [unit(&mut rng), unit(&mut rng), unit(&mut rng)];
    let poly = Polygon::new(v.to_vec(), 1);
    let tri = Triangle::new(v[0], v[1], v[2], 1);
    for _ in 0..2000 {
        let ray = Ray::new(unit(&mut rng) * 3.0, unit(&mut rng));
        let (a, b) = (poly.intersect(&ray, 0.0, 1e9), tri.intersect(&ray, 0.0, 1e9));
        assert_eq!(a.is_some(), b.is_some());
        if let (Some(a), Some(b)) = (a, b) {
            assert!(close(a.t, b.t, 1e-12) && a.normal.dot(b.normal) > 1.0 - 1e-12);
        }
    }
}

// ---------------------------------------------------------------- sphere

#[test]
fn sphere_variants_agree_in_f64_on_ordinary_rays() {
    let s = Sphere::new(dv(1.0, -2.0, 0.5), 1.5, 4);
    let mut rng = Rng::new(1, 1);
    let (mut hits, mut worst) = (0, 0.0f64);
    for _ in 0..10_000 {
        let origin = s.center + unit(&mut rng) * (0.5 + 5.0 * rng.next_f64());
        let ray = Ray::new(origin, unit(&mut rng) * (0.1 + rng.next_f64()));
        let (a, b) = (s.intersect_naive(&ray, 0.0, 1e9), s.intersect_stable(&ray, 0.0, 1e9));
        assert_eq!(a.is_some(), b.is_some());
        if let (Some(a), Some(b)) = (a, b) {
            hits += 1;
            worst = worst.max((a.t - b.t).abs() / b.t);
            assert!(close(ray.at(b.t).distance(s.center), 1.5, 1e-12));
            assert!(close(b.normal.length(), 1.0, 1e-12) && b.shape_id == 4);
        }
    }
    assert!(hits > 2000, "{hits}");
    assert!(worst < 1e-9, "{worst}");
    // From inside, the hit is the far root, normal outward.
    let h = s.intersect(&Ray::new(s.center, DVec3::X), 0.0, 9.0).unwrap();
    assert!(close(h.t, 1.5, 1e-15) && h.normal == DVec3::X);
}

/// A sphere root solver in f32: origin, direction, centre, radius.
type Roots32 = fn([f32; 3], [f32; 3], [f32; 3], f32) -> Option<(f32, f32)>;

/// Largest relative error of the f32 near root against the f64 truth on the same (f32) inputs,
/// and how many rays the f32 variant missed or got with a wrong sign.
fn sphere_f32_errors(roots: Roots32, rays: &[([f32; 3], [f32; 3])], center: [f32; 3], radius: f32) -> (f64, usize) {
    let (mut worst, mut lost) = (0.0f64, 0);
    for &(o, d) in rays {
        let w = |v: [f32; 3]| v.map(f64::from);
        let truth = roots_stable(w(o), w(d), w(center), radius as f64).expect("truth hits").0;
        match roots(o, d, center, radius) {
            Some((t, _)) if t > 0.0 => worst = worst.max((t as f64 - truth).abs() / truth),
            _ => lost += 1,
        }
    }
    (worst, lost)
}

fn report_sphere(name: &str, rays: &[([f32; 3], [f32; 3])], center: [f32; 3], radius: f32) -> [(f64, usize); 2] {
    let naive = sphere_f32_errors(roots_naive::<f32>, rays, center, radius);
    let stable = sphere_f32_errors(roots_stable::<f32>, rays, center, radius);
    println!(
        "sphere {name}: {} rays; f32 naive worst rel t error {:.2e} ({} lost), stable {:.2e} ({} lost)",
        rays.len(),
        naive.0,
        naive.1,
        stable.0,
        stable.1
    );
    [naive, stable]
}

#[test]
fn unit_sphere_from_ten_thousand_radii() {
    // A unit sphere off the origin, seen from 10⁴ radii: b² and 4ac agree in ~8 digits, so the
    // naive discriminant (and with it t) is mostly rounding noise in f32.
    let mut rng = Rng::new(2, 0);
    let center = [3.0f32, -1.0, 2.0];
    let c = DVec3::from(center.map(f64::from));
    let mut rays = Vec::new();
    while rays.len() < 2000 {
        let origin = (c + unit(&mut rng) * 1e4).as_vec3();
        // Aim at a point of the sphere's cross-section within 0.95 of the radius.
        let target = c + unit(&mut rng) * 0.95 * rng.next_f64().sqrt();
        let dir = (target - origin.as_dvec3()).normalize().as_vec3();
        rays.push((origin.to_array(), dir.to_array()));
    }
    let [naive, stable] = report_sphere("r=1 at 1e4", &rays, center, 1.0);
    assert!(naive.0 > 1e-3 || naive.1 > 100, "naive unexpectedly accurate: {naive:?}");
    assert_eq!(stable.1, 0);
    assert!(stable.0 < 1e-4, "{stable:?}");
}

#[test]
fn large_sphere_from_its_surface() {
    // A sphere of radius 10⁴, the origin at height h above its surface, looking down at it:
    // the near root -b - √(b² - 4ac) cancels in the naive form, worse the closer the origin.
    let mut rng = Rng::new(3, 0);
    let (center, radius) = ([0.0f32; 3], 1e4f32);
    let mut naive_worst = 0.0f64;
    for height in [10.0, 1.0, 0.1, 0.01] {
        let mut rays = Vec::new();
        while rays.len() < 2000 {
            let up = unit(&mut rng);
            let origin = (up * (1e4 + height)).as_vec3();
            let dir = unit(&mut rng);
            let dir = if dir.dot(up) > 0.0 { -dir } else { dir };
            if dir.dot(up) > -0.1 {
                continue; // too grazing to be sure of a hit
            }
            rays.push((origin.to_array(), dir.as_vec3().to_array()));
        }
        let name = format!("r=1e4 from height {height}");
        let [naive, stable] = report_sphere(&name, &rays, center, radius);
        naive_worst = naive_worst.max(naive.0);
        assert_eq!(stable.1, 0);
        assert!(stable.0 < 1e-4, "{stable:?}");
    }
    assert!(naive_worst > 1e-2, "naive unexpectedly accurate: {naive_worst}");
}

// ---------------------------------------------------------------- cylinder

#[test]
fn cylinder_side_and_caps() {
    let cyl = Cylinder::new(dv(0.0, 1.0, 0.0), dv(0.0, 3.0, 0.0), 0.5, 5);
    let hit = |o: DVec3, d: DVec3| cyl.intersect(&Ray::new(o, d), 0.0, 1e9);
    // Side, from -x at mid height.
    let h = hit(dv(-2.0, 2.0, 0.0), DVec3::X).unwrap();
    assert!(close(h.t, 1.5, 1e-15) && h.normal.distance(-DVec3::X) < 1e-15 && h.shape_id == 5);
    // Above the top and below the bottom: miss.
    assert!(hit(dv(-2.0, 3.01, 0.0), DVec3::X).is_none());
    assert!(hit(dv(-2.0, 0.99, 0.0), DVec3::X).is_none());
    // Down the axis: the top cap, normal +y; up from below: the bottom cap, normal -y.
    let h = hit(dv(0.2, 10.0, 0.1), -DVec3::Y).unwrap();
    assert!(close(h.t, 7.0, 1e-15) && h.normal == DVec3::Y);
    let h = hit(dv(0.2, -1.0, 0.1), DVec3::Y).unwrap();
    assert!(close(h.t, 2.0, 1e-15) && h.normal == -DVec3::Y);
    // Outside the radius, along the axis: miss.
    assert!(hit(dv(0.51, 10.0, 0.0), -DVec3::Y).is_none());
    // From inside: the far wall.
    let h = hit(dv(0.0, 2.0, 0.0), DVec3::Z).unwrap();
    assert!(close(h.t, 0.5, 1e-15) && h.normal.distance(DVec3::Z) < 1e-15);
    // Random rays: every hit lies on the closed surface, normals unit.
    let mut rng = Rng::new(8, 0);
    let mut hits = 0;
    for _ in 0..5000 {
        let origin = unit(&mut rng) * 4.0 + dv(0.0, 2.0, 0.0);
        let ray = Ray::new(origin, unit(&mut rng) * 0.8 + dv(0.0, 2.0, 0.0) - origin);
        if let Some(h) = cyl.intersect(&ray, 0.0, 1e9) {
            hits += 1;
            let p = ray.at(h.t);
            let rho = (p.x * p.x + p.z * p.z).sqrt();
            let on_side = (rho - 0.5).abs() < 1e-12 && (1.0..=3.0).contains(&p.y);
            let on_cap = ((p.y - 1.0).abs() < 1e-12 || (p.y - 3.0).abs() < 1e-12) && rho <= 0.5;
            assert!(on_side || on_cap, "{p}");
            assert!(close(h.normal.length(), 1.0, 1e-12));
        }
    }
    assert!(hits > 2500, "{hits}");
}

// ---------------------------------------------------------------- torus

const R: f64 = 1.0;
const TUBE: f64 = 0.25;

/// Distance of a point from the torus surface (around the y-axis through `c`).
fn torus_distance(p: DVec3, c: DVec3, major: f64, minor: f64) -> f64 {
    let q = p - c;
    let rho = (q.x * q.x + q.z * q.z).sqrt();
    ((rho - major).powi(2) + q.y * q.y).sqrt() - minor
}

#[test]
fn polynomial_roots_are_bracketed_and_sorted() {
    // (x + 0.3)(x - 0.1)(x - 0.7)(x - 0.75) expanded, ascending powers.
    let r = [-0.3, 0.1, 0.7, 0.75];
    let mut c = [1.0, 0.0, 0.0, 0.0, 0.0];
    for (k, &root) in r.iter().enumerate() {
        for i in (0..=k + 1).rev() {
            c[i] = if i > 0 { c[i - 1] } else { 0.0 } - root * if i <= k { c[i] } else { 0.0 };
        }
    }
    let mut out = [0.0; 4];
    let n = roots_in(&c, -1.0, 1.0, &mut out);
    assert_eq!(n, 4, "{out:?} from {c:?}");
    for (got, want) in out.iter().zip(r) {
        assert!((got - want).abs() < 1e-14, "{got} vs {want}");
    }
    assert!(eval(&c, 0.5).abs() > 0.0);
    // Only the roots inside the interval.
    assert_eq!(roots_in(&c, 0.0, 0.72, &mut out), 2);
    // No real roots: x⁴ + 1.
    assert_eq!(roots_in(&[1.0, 0.0, 0.0, 0.0, 1.0], -1.0, 1.0, &mut out), 0);
}

#[test]
fn torus_hits_are_exact_on_axis_aligned_rays() {
    let t = Torus::new(dv(0.5, -1.0, 2.0), R, TUBE, 6);
    // Along x through the centre: x = -1.25, -0.75, 0.75, 1.25 relative to the centre.
    let ray = Ray::new(t.center + dv(-10.0, 0.0, 0.0), DVec3::X);
    for (roots, name) in [(t.roots_robust(&ray), "robust"), (t.roots_ferrari(&ray), "ferrari")] {
        assert_eq!(roots.1, 4, "{name}");
        for (got, want) in roots.0.iter().zip([8.75, 9.25, 10.75, 11.25]) {
            assert!(close(*got, want, 1e-12), "{name}: {got} vs {want}");
        }
    }
    let h = t.intersect(&ray, 0.0, 1e9).unwrap();
    assert!(h.normal.distance(-DVec3::X) < 1e-12 && h.shape_id == 6);
    // Down through the tube's centre circle: y = ±r, normals ±y.
    let ray = Ray::new(t.center + dv(0.0, 5.0, -R), -DVec3::Y * 2.0);
    let (roots, n) = t.roots_robust(&ray);
    assert_eq!(n, 2);
    assert!(close(roots[0], (5.0 - TUBE) / 2.0, 1e-12) && close(roots[1], (5.0 + TUBE) / 2.0, 1e-12));
    assert!(t.intersect(&ray, 0.0, 1e9).unwrap().normal.distance(DVec3::Y) < 1e-12);
}

#[test]
fn torus_random_hits_lie_on_the_surface() {
    let t = Torus::new(dv(0.0, 0.0, 0.0), R, TUBE, 1);
    let mut rng = Rng::new(6, 0);
    let (mut hits, mut worst, mut disagree) = (0, 0.0f64, 0);
    for _ in 0..20_000 {
        let origin = unit(&mut rng) * 3.0;
        let ray = Ray::new(origin, unit(&mut rng) * 1.2 - origin);
        let robust = t.intersect_robust(&ray, 0.0, 1e9);
        if let Some(h) = robust {
            hits += 1;
            worst = worst.max(torus_distance(ray.at(h.t), t.center, R, TUBE).abs());
            let p = ray.at(h.t);
            // The normal is the gradient of the distance field (central differences).
            let grad = |axis: DVec3| {
                let f = |q: DVec3| torus_distance(q, t.center, R, TUBE);
                f(p + 1e-6 * axis) - f(p - 1e-6 * axis)
            };
            let g = dv(grad(DVec3::X), grad(DVec3::Y), grad(DVec3::Z)).normalize();
            assert!(h.normal.dot(g) > 1.0 - 1e-8, "normal {} vs {g}", h.normal);
        }
        // Close up, the closed form works too: the two solvers agree.
        let ferrari = t.intersect_ferrari(&ray, 0.0, 1e9);
        match (robust, ferrari) {
            (Some(a), Some(b)) if close(a.t, b.t, 1e-6) => {}
            (None, None) => {}
            _ => disagree += 1,
        }
    }
    println!("torus close-up: {hits} hits of 20000, surface distance ≤ {worst:.1e}, ferrari disagrees on {disagree}");
    assert!(hits > 6000, "{hits}");
    assert!(worst < 1e-12, "{worst}");
    assert!(disagree < 20, "{disagree}");
}

#[test]
fn torus_silhouettes_are_sharp() {
    for (distance, center) in [(10.0, DVec3::ZERO), (1e4, dv(3.0, -2.0, 1.0))] {
        let t = Torus::new(center, R, TUBE, 2);
        let margin = 1e-7;
        let rays = |s: f64| {
            [
                // Outer equator: rays along x at z = ±(R + r)·s.
                Ray::new(center + dv(-distance, 0.0, (R + TUBE) * s), DVec3::X),
                // Top of the tube: rays along x at y = r·s over the ring.
                Ray::new(center + dv(-distance, TUBE * s, 0.0), DVec3::X),
                // Inner equator: rays down y at ρ = (R - r)/s, inside it is the hole.
                Ray::new(center + dv((R - TUBE) / s, distance, 0.0), -DVec3::Y),
            ]
        };
        for ray in rays(1.0 - margin) {
            assert!(t.intersect_robust(&ray, 0.0, 1e9).is_some(), "inside silhouette at {distance}: {ray:?}");
        }
        for ray in rays(1.0 + margin) {
            assert!(t.intersect_robust(&ray, 0.0, 1e9).is_none(), "outside silhouette at {distance}: {ray:?}");
        }
    }
}

/// Rays nearly along the axis that cross the plane of the torus well inside the hole
/// (ρ < 0.9(R - r)), from `distance` above: none can hit.
fn axis_rays(rng: &mut Rng, center: DVec3, minor: f64, distance: f64, n: usize) -> Vec<Ray> {
    let hole = 0.9 * (R - minor);
    let disc = |rng: &mut Rng| loop {
        let (x, z) = (2.0 * rng.next_f64() - 1.0, 2.0 * rng.next_f64() - 1.0);
        if x * x + z * z < 1.0 {
            return dv(x, 0.0, z) * hole;
        }
    };
    (0..n)
        .map(|_| {
            let (start, cross) = (disc(rng), disc(rng));
            let origin = center + start + dv(0.0, distance, 0.0);
            Ray::new(origin, center + cross - origin)
        })
        .collect()
}

#[test]
fn rays_through_the_hole_give_no_false_hits() {
    let mut rng = Rng::new(7, 0);
    println!("torus hole: minor, distance, rays, robust false hits, ferrari false hits");
    let mut ferrari_total = 0;
    for minor in [0.25, 0.9] {
        for distance in [1e1, 1e2, 1e3, 1e4, 1e5] {
            let t = Torus::new(dv(0.5, 0.25, -0.5), R, minor, 3);
            let rays = axis_rays(&mut rng, t.center, minor, distance, 2000);
            let count = |f: &dyn Fn(&Ray) -> Option<Hit>| rays.iter().filter(|r| f(r).is_some()).count();
            let robust = count(&|r| t.intersect_robust(r, 0.0, f64::INFINITY));
            let ferrari = count(&|r| t.intersect_ferrari(r, 0.0, f64::INFINITY));
            println!("torus hole: {minor} {distance:.0e} {} {robust} {ferrari}", rays.len());
            assert_eq!(robust, 0, "minor {minor} distance {distance}");
            ferrari_total += ferrari;
        }
    }
    assert!(ferrari_total > 0, "the closed form was expected to fail from far away");
}

// ---------------------------------------------------------------- scene

#[test]
fn scene_closest_hit_is_the_minimum_over_shapes() {
    let mut rng = Rng::new(15, 0);
    let shapes = vec![
        Shape::Plane(Plane::from_point_normal(dv(0.0, -2.0, 0.0), DVec3::Y, 0)),
        Shape::Disc(Disc::new(dv(2.0, 0.0, 0.0), dv(1.0, 1.0, 0.0), 0.7, 1)),
        Shape::Polygon(Polygon::new(vec![dv(-2.0, 0.0, -1.0), dv(-1.0, 0.0, -1.0), dv(-1.5, 1.0, -1.0)], 2)),
        Shape::Sphere(Sphere::new(dv(0.0, 0.0, 0.0), 0.8, 3)),
        Shape::Cylinder(Cylinder::new(dv(0.0, -1.0, 2.0), dv(0.0, 1.0, 2.0), 0.4, 4)),
        Shape::Torus(Torus::new(dv(0.0, 1.5, 0.0), 1.5, 0.3, 5)),
        Shape::Triangle(Triangle::new(dv(1.0, 1.0, 1.0), dv(2.0, 1.0, 1.0), dv(1.0, 2.0, 1.0), 6)),
    ];
    let mut seen = [0usize; 7];
    for _ in 0..20_000 {
        let ray = Ray::new(unit(&mut rng) * 5.0, unit(&mut rng) - unit(&mut rng) * 0.5);
        let hit = closest_hit(&shapes, &ray, 1e-9, 1e9);
        let each: Vec<Hit> = shapes.iter().filter_map(|s| s.intersect(&ray, 1e-9, 1e9)).collect();
        let min = each.iter().map(|h| h.t).fold(f64::INFINITY, f64::min);
        assert_eq!(hit.map(|h| h.t), (min.is_finite()).then_some(min));
        assert_eq!(any_hit(&shapes, &ray, 1e-9, 1e9), hit.is_some());
        if let Some(h) = hit {
            seen[h.shape_id as usize] += 1;
            assert!(close(h.normal.length(), 1.0, 1e-9));
        }
    }
    println!("scene: closest-hit counts per shape id {seen:?}");
    assert!(seen.iter().all(|&n| n > 0), "{seen:?}");
}
