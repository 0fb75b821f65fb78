//! The transforms against the notes' constructions and their defining properties.

use ashlar::geometry::camera::{notes_viewing_transform, perspective_reverse_z, view_matrix};
use ashlar::geometry::transform::{model_matrix, normal_matrix, Rotation};
use glam::{DMat4, DVec3, DVec4, Mat4, Vec3};

/// A small deterministic generator, so failures reproduce.
fn lcg(state: &mut u64) -> f64 {
    *state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    ((*state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

fn max_abs_diff(a: &DMat4, b: &DMat4) -> f64 {
    a.to_cols_array().iter().zip(b.to_cols_array()).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

#[test]
fn view_matrix_equals_the_notes_construction_up_to_scale() {
    let mut s = 42u64;
    for _ in 0..500 {
        let eye = DVec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)) * 10.0;
        let look = DVec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)) * 10.0;
        let up = DVec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s));
        let dir = look - eye;
        if dir.length() < 1e-2 || dir.normalize().cross(up.normalize()).length() < 1e-2 {
            continue;
        }
        let ours = view_matrix(eye, look, up);
        // With d = |el| the notes' S is the identity: the constructions must agree exactly.
        let notes = notes_viewing_transform(eye, look, up, dir.length());
        assert!(max_abs_diff(&ours, &notes) < 1e-9, "eye {eye} look {look} up {up}\nours {ours}\nnotes {notes}");
        // With any other d the notes' matrix is ours followed by a uniform scale d/|el|.
        let d = 2.5;
        let scaled = DMat4::from_scale(DVec3::splat(d / dir.length())) * ours;
        assert!(max_abs_diff(&scaled, &notes_viewing_transform(eye, look, up, d)) < 1e-9);
        // The notes' defining properties: e → origin, l → (0, 0, |el|) on +z, up into +y.
        assert!(ours.transform_point3(eye).length() < 1e-9);
        let l = ours.transform_point3(look);
        assert!((l - DVec3::new(0.0, 0.0, dir.length())).length() < 1e-9);
        let u = ours.transform_vector3(up);
        assert!(u.x.abs() < 1e-9 && u.y > 0.0);
    }
}

#[test]
fn view_puts_world_right_on_screen_right() {
    // Camera on +z looking at the origin: world +x must map to view +x (right of the picture).
    let v = view_matrix(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, DVec3::Y);
    assert!((v.transform_point3(DVec3::X) - DVec3::new(1.0, 0.0, 5.0)).length() < 1e-12);
}

#[test]
fn reverse_z_maps_near_to_one_and_infinity_to_zero() {
    let near = 0.1;
    let p = perspective_reverse_z(60.0, 1.5, near);
    let ndc_z = |z: f64| {
        let c = p * DVec4::new(0.3, -0.2, z, 1.0);
        c.z / c.w
    };
    assert!((ndc_z(near) - 1.0).abs() < 1e-12);
    assert!(ndc_z(1e12).abs() < 1e-12);
    assert!(ndc_z(1e300) >= 0.0);
    // Monotonic: nearer is greater (the depth test is GREATER).
    assert!(ndc_z(1.0) > ndc_z(2.0) && ndc_z(2.0) > ndc_z(100.0));
    // The notes' perspective: x' = x d / z with d = f (focal length), and Vulkan's y is down.
    let c = p * DVec4::new(1.0, 1.0, 4.0, 1.0);
    let f = 1.0 / (30f64.to_radians()).tan();
    assert!((c.x / c.w - f / 1.5 / 4.0).abs() < 1e-12);
    assert!((c.y / c.w + f / 4.0).abs() < 1e-12);
}

#[test]
fn model_matrix_scales_then_rotates_then_translates() {
    let m = model_matrix(
        Vec3::new(1.0, 2.0, 3.0),
        Rotation::AxisAngle { axis: Vec3::Z, degrees: 90.0 },
        Vec3::new(2.0, 1.0, 1.0),
    );
    // x̂ → scaled to (2,0,0) → rotated to (0,2,0) → translated to (1,4,3).
    let p = m.transform_point3(Vec3::X);
    assert!((p - Vec3::new(1.0, 4.0, 3.0)).length() < 1e-5, "{p}");
    // Euler angles apply x, then y, then z.
    let e = model_matrix(Vec3::ZERO, Rotation::Euler { degrees: Vec3::new(90.0, 90.0, 0.0) }, Vec3::ONE);
    let q = e.transform_vector3(Vec3::Y); // x-rotation: y → z; then y-rotation: z → x.
    assert!((q - Vec3::X).length() < 1e-5, "{q}");
}

#[test]
fn normal_matrix_keeps_normals_perpendicular_under_non_uniform_scale() {
    let m = model_matrix(
        Vec3::new(0.5, -1.0, 2.0),
        Rotation::Euler { degrees: Vec3::new(20.0, 35.0, -50.0) },
        Vec3::new(3.0, 0.2, 1.7),
    );
    let nm = normal_matrix(&m);
    let mut s = 7u64;
    for _ in 0..1000 {
        let n = Vec3::new(lcg(&mut s) as f32, lcg(&mut s) as f32, lcg(&mut s) as f32).normalize();
        // Any tangent perpendicular to n.
        let t = n.any_orthonormal_vector();
        let (t2, n2) = (m.transform_vector3(t), nm * n);
        assert!(t2.normalize().dot(n2.normalize()).abs() < 1e-5);
        // The naive choice (transforming the normal by the model matrix) would not be.
    }
    let naive = Mat4::from_scale(Vec3::new(3.0, 0.2, 1.0));
    let n = Vec3::new(1.0, 1.0, 0.0).normalize();
    let t = Vec3::new(1.0, -1.0, 0.0);
    assert!(naive.transform_vector3(t).normalize().dot(naive.transform_vector3(n).normalize()).abs() > 0.1);
}
