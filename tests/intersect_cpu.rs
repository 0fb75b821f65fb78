//! The f64 CPU reference intersections, and the stability tests that show where the textbook
//! methods fail and the robust ones do not. Numbers are printed; run with `--nocapture`.

use ashlar::raytrace::cpu::bvh::{Bvh, BvhNode, SplitMethod};
use ashlar::raytrace::cpu::cylinder::Cylinder;
use ashlar::raytrace::cpu::disc::Disc;
use ashlar::raytrace::cpu::offset::{offset_naive, offset_ray_origin};
use ashlar::raytrace::cpu::plane::{plane_t, Plane};
use ashlar::raytrace::cpu::poly::{eval, roots_in};
use ashlar::raytrace::cpu::polygon::Polygon;
use ashlar::raytrace::cpu::scene::{any_hit, closest_hit, Shape};
use ashlar::raytrace::cpu::sphere::{roots_naive, roots_stable, Sphere};
use ashlar::raytrace::cpu::torus::Torus;
use ashlar::raytrace::cpu::triangle::Triangle;
use ashlar::raytrace::cpu::{Hit, Intersect, Ray};
use ashlar::sampling::Rng;
use glam::{DVec3, Vec3};

fn dv(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

fn unit(rng: &mut Rng) -> DVec3 {
    loop {
        let v = dv(rng.next_f64(), rng.next_f64(), rng.next_f64()) * 2.0 - 1.0;
        let l = v.length_squared();
        if l > 1e-4 && l <= 1.0 {
            return v / l.sqrt();
        }
    }
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300)
}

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

// ---------------------------------------------------------------- triangles

#[test]
fn watertight_and_moller_trumbore_agree_off_edges() {
    let mut rng = Rng::new(9, 0);
    let mut hits = 0;
    for _ in 0..20_000 {
        let tri = Triangle::new(unit(&mut rng), unit(&mut rng), unit(&mut rng), 0);
        let origin = unit(&mut rng) * 3.0;
        let ray = Ray::new(origin, unit(&mut rng) * 0.5 - origin);
        let (a, b) = (tri.intersect_watertight(&ray, 0.0, 1e9), tri.intersect_moller_trumbore(&ray, 0.0, 1e9));
        match (a, b) {
            (Some(a), Some(b)) => {
                hits += 1;
                assert!(close(a.t, b.t, 1e-9), "{} vs {}", a.t, b.t);
                assert_eq!(a.normal, b.normal);
            }
            (None, None) => {}
            _ => panic!("disagree: {a:?} {b:?} for {tri:?} {ray:?}"),
        }
    }
    assert!(hits > 2500, "{hits}");
}

/// A 16×16 heightfield of triangle pairs over [-1, 1]², vertices jittered so nothing is exact.
fn mesh(rng: &mut Rng) -> (Vec<Triangle>, Vec<Vec<DVec3>>) {
    let n = 16;
    let v: Vec<Vec<DVec3>> = (0..=n)
        .map(|i| {
            (0..=n)
                .map(|j| {
                    let jitter = |rng: &mut Rng| (rng.next_f64() - 0.5) * 0.3 / n as f64;
                    let x = -1.0 + 2.0 * j as f64 / n as f64 + jitter(rng);
                    let z = -1.0 + 2.0 * i as f64 / n as f64 + jitter(rng);
                    dv(x, 0.1 * (rng.next_f64() - 0.5), z)
                })
                .collect()
        })
        .collect();
    let mut tris = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let (a, b, c, d) = (v[i][j], v[i][j + 1], v[i + 1][j + 1], v[i + 1][j]);
            let id = tris.len() as u32;
            tris.push(Triangle::new(a, c, b, id));
            tris.push(Triangle::new(a, d, c, id + 1));
        }
    }
    (tris, v)
}

#[test]
fn rays_through_shared_edges_and_vertices_never_slip_through() {
    let mut rng = Rng::new(10, 0);
    let (tris, v) = mesh(&mut rng);
    // Targets: interior vertices, and points along interior edges (grid edges and diagonals).
    let mut targets = Vec::new();
    for i in 1..16 {
        for j in 1..16 {
            targets.push(v[i][j]);
            for (a, b) in [(v[i][j], v[i][j + 1]), (v[i][j], v[i + 1][j]), (v[i][j], v[i + 1][j + 1])] {
                for _ in 0..40 {
                    let s = rng.next_f64();
                    targets.push(a + s * (b - a));
                }
            }
        }
    }
    let mut counts = [[0usize; 4]; 2]; // [test][0, 1, 2, 3+ hits]
    for &target in &targets {
        let origin = target + dv(rng.next_f64() - 0.5, 2.0 + rng.next_f64(), rng.next_f64() - 0.5);
        let ray = Ray::new(origin, target - origin);
        let w = tris.iter().filter(|t| t.intersect_watertight(&ray, 0.0, 2.0).is_some()).count();
        let m = tris.iter().filter(|t| t.intersect_moller_trumbore(&ray, 0.0, 2.0).is_some()).count();
        counts[0][w.min(3)] += 1;
        counts[1][m.min(3)] += 1;
    }
    println!(
        "edges: {} rays; hits per ray [0, 1, 2, 3+]: watertight {:?}, möller-trumbore {:?}",
        targets.len(),
        counts[0],
        counts[1]
    );
    assert_eq!(counts[0][0], 0, "watertight let rays through");
}

// ---------------------------------------------------------------- BVH

fn soup(rng: &mut Rng, n: usize) -> Vec<Triangle> {
    (0..n)
        .map(|i| {
            let c = dv(rng.next_f64(), rng.next_f64(), rng.next_f64()) * 20.0 - 10.0;
            let size = 0.05 + 0.5 * rng.next_f64();
            Triangle::new(c + unit(rng) * size, c + unit(rng) * size, c + unit(rng) * size, i as u32)
        })
        .collect()
}

#[test]
fn bvh_node_layout_is_gpu_ready() {
    assert_eq!(std::mem::size_of::<BvhNode>(), 32);
    assert_eq!(std::mem::align_of::<BvhNode>(), 4);
    let tris = soup(&mut Rng::new(11, 0), 500);
    for method in [SplitMethod::Sah, SplitMethod::Median] {
        let bvh = Bvh::build_with(&tris, method);
        let mut seen = bvh.indices.clone();
        seen.sort_unstable();
        assert_eq!(seen, (0..500).collect::<Vec<u32>>(), "a permutation");
        // Every leaf's triangles lie inside its box; every interior node contains its children.
        let contains = |outer: &BvhNode, lo: [f32; 3], hi: [f32; 3]| {
            (0..3).all(|k| outer.min[k] <= lo[k] && hi[k] <= outer.max[k])
        };
        let mut leaf_tris = 0;
        for n in &bvh.nodes {
            let first = n.left_or_first as usize;
            if n.count == 0 {
                for c in [&bvh.nodes[first], &bvh.nodes[first + 1]] {
                    assert!(contains(n, c.min, c.max));
                }
            } else {
                leaf_tris += n.count as usize;
                for &i in &bvh.indices[first..first + n.count as usize] {
                    for p in tris[i as usize].v {
                        let p = p.to_array();
                        assert!((0..3).all(|k| n.min[k] as f64 <= p[k] && p[k] <= n.max[k] as f64));
                    }
                }
            }
        }
        assert_eq!(leaf_tris, 500);
    }
    assert!(Bvh::build(&[]).nodes.is_empty());
}

#[test]
fn bvh_traversal_equals_brute_force() {
    let mut rng = Rng::new(12, 0);
    let tris = soup(&mut rng, 3000);
    let bvh = Bvh::build(&tris);
    let mut hits = 0;
    for _ in 0..3000 {
        let origin = unit(&mut rng) * 15.0;
        let ray = Ray::new(origin, unit(&mut rng) * 8.0 - origin);
        let brute =
            tris.iter().filter_map(|t| t.intersect_watertight(&ray, 0.0, 100.0)).min_by(|a, b| a.t.total_cmp(&b.t));
        let fast = bvh.intersect(&tris, &ray, 0.0, 100.0);
        assert_eq!(fast, brute, "{ray:?}");
        hits += fast.is_some() as usize;
    }
    // Axis-parallel rays exercise the infinite reciprocal directions.
    for _ in 0..500 {
        let o = dv(rng.next_f64(), rng.next_f64(), rng.next_f64()) * 20.0 - 10.0;
        let ray = Ray::new(o - dv(0.0, 0.0, 12.0), DVec3::Z);
        let brute =
            tris.iter().filter_map(|t| t.intersect_watertight(&ray, 0.0, 100.0)).min_by(|a, b| a.t.total_cmp(&b.t));
        assert_eq!(bvh.intersect(&tris, &ray, 0.0, 100.0), brute);
    }
    assert!(hits > 400, "{hits}");
}

#[test]
fn sah_costs_less_than_a_median_split() {
    let mut rng = Rng::new(13, 0);
    // A soup with clusters, where the median split is at its worst.
    let mut tris = soup(&mut rng, 4000);
    for t in tris.iter_mut().take(3000) {
        for p in &mut t.v {
            *p = *p * 0.05 + dv(5.0, 0.0, 0.0);
        }
    }
    let sah = Bvh::build_with(&tris, SplitMethod::Sah);
    let median = Bvh::build_with(&tris, SplitMethod::Median);
    let uniform = soup(&mut rng, 4000);
    let (su, mu) = (
        Bvh::build_with(&uniform, SplitMethod::Sah).sah_cost(),
        Bvh::build_with(&uniform, SplitMethod::Median).sah_cost(),
    );
    println!(
        "bvh SAH cost: clustered soup SAH {:.2} ({} nodes) vs median {:.2} ({} nodes); uniform soup SAH {su:.2} vs median {mu:.2}",
        sah.sah_cost(),
        sah.nodes.len(),
        median.sah_cost(),
        median.nodes.len()
    );
    assert!(sah.sah_cost() < median.sah_cost());
    assert!(su < mu);
}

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
