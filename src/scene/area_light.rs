//! Area lights as Lambertian emitters: uniform radiance `L` over the emitter, one-sided for a
//! rectangle or a disc (towards its normal), outwards for a sphere.
//!
//! `color × intensity` (the scene's `I`) keeps the meaning it has for a point light in the
//! limit of a small emitter seen along its normal: `L = I / A`, with `A` the area the emitter
//! shows face-on ([`AreaShape::area`]: w·h, πr², and πr² for a sphere, its silhouette). Far away,
//! a rectangle or disc then radiates `J(θ) = L·A·cos θ = I cos θ` at angle θ from its normal
//! (Lambert's cosine law) and a sphere `L·πr² = I` in every direction.
//!
//! The ray tracer samples the emitter (shaders/include/raytrace/area_light.glsl, `area_sample`); the
//! rasterizer lights with a point light at the centre carrying that same far-field intensity,
//! `I·max(0, cos θ)` for a one-sided emitter and `I` for a sphere ([`stand_in_lobe`], applied by
//! `light_at` in shaders/include/frame.glsl), so both give the emitter's power (πI one-sided, 4πI
//! for a sphere) and agree far from it.

use std::f64::consts::PI;

use glam::{DVec2, DVec3, Vec3};

use super::{basis, AreaShape, Light, LightType};
use crate::geometry::camera::Camera;

impl AreaShape {
    /// The area the emitter shows face-on: `L = I / A`. For a sphere its silhouette πr², not its
    /// surface 4πr², so that a small sphere lights like a point light of the same `I` from every
    /// side.
    pub fn area(&self) -> f32 {
        match *self {
            AreaShape::Rectangle { u, v } => 4.0 * u.cross(v).length(),
            AreaShape::Disc { radius, .. } | AreaShape::Sphere { radius } => std::f32::consts::PI * radius * radius,
        }
    }

    /// The unit normal a one-sided emitter faces (a sphere has none).
    pub fn facing(&self) -> Option<Vec3> {
        match *self {
            // The scene builds u, v from `basis(normal)`, whose u × v is the normal.
            AreaShape::Rectangle { u, v } => Some(u.cross(v).normalize()),
            AreaShape::Disc { normal, .. } => Some(normal),
            AreaShape::Sphere { .. } => None,
        }
    }
}

/// The emitter's radiance `L = color × intensity / A` (in the scene's units), for area lights.
pub fn radiance(light: &Light) -> Option<Vec3> {
    match light.ty {
        LightType::Area { shape, .. } => Some(light.radiance / shape.area()),
        _ => None,
    }
}

/// The `emitter` field of the light's uniform (`Light` in frame.glsl): xyz the normal of a
/// one-sided emitter, w 1 when `light_at` is to weigh the light by `max(0, cos θ)` from it.
pub fn stand_in_lobe(light: &Light) -> [f32; 4] {
    match light.ty {
        LightType::Area { shape, .. } => shape.facing().map_or([0.0; 4], |n| n.extend(1.0).to_array()),
        _ => [0.0; 4],
    }
}

/// The ray tracer's sampling record of one light (`AreaLightRecord`, src/abi/records.rs): kind 0 (not an
/// area light), 1 rectangle (u, v half-edges), 2 disc (u, v: an orthonormal basis of its plane
/// times the radius), 3 sphere (radius).
pub fn sampling_record(light: &Light) -> [[f32; 4]; 3] {
    let v4 = |v: Vec3| v.extend(0.0).to_array();
    match light.ty {
        LightType::Area { shape: AreaShape::Rectangle { u, v }, .. } => {
            [[crate::abi::AREA_RECTANGLE, 0.0, 0.0, 0.0], v4(u), v4(v)]
        }
        LightType::Area { shape: AreaShape::Disc { normal, radius }, .. } => {
            let (u, v) = basis(normal);
            [[crate::abi::AREA_DISC, radius, 0.0, 0.0], v4(u * radius), v4(v * radius)]
        }
        LightType::Area { shape: AreaShape::Sphere { radius }, .. } => {
            [[crate::abi::AREA_SPHERE, radius, 0.0, 0.0], [0.0; 4], [0.0; 4]]
        }
        _ => [[crate::abi::AREA_NONE, 0.0, 0.0, 0.0], [0.0; 4], [0.0; 4]],
    }
}

/// The light's power as the luminance of the flux it sends into a scene of bounding radius
/// `scene_radius` (what `--light-selection power` chooses lights by): 4πI for a point light and
/// a sphere emitter, πI for a one-sided rectangle or disc (module docs), and for a directional
/// light its irradiance over the scene's cross-section, πr²E (PBRT's power light sampler).
pub fn power(light: &Light, scene_radius: f32) -> f32 {
    let y = crate::colour::luma::relative_luminance(light.radiance.as_dvec3().to_array()) as f32;
    let pi = std::f32::consts::PI;
    y * match light.ty {
        LightType::Point { .. } | LightType::Area { shape: AreaShape::Sphere { .. }, .. } => 4.0 * pi,
        LightType::Area { .. } => pi,
        LightType::Directional { .. } => pi * scene_radius * scene_radius,
    }
}

// ---- Closed forms, in f64 (the tests' and the `area-light` study's truth) ----

/// Lambert's contour integral for the form factor from a differential area at p (unit normal n)
/// to a planar polygon wholly above its horizon (Baum, Rushmeier & Winget, "Improving Radiosity
/// Solutions Through the Use of Analytically Determined Form-Factors", SIGGRAPH 1989, eq. 4):
/// F = (1/2π) |Σᵢ γᵢ n·(rᵢ × rᵢ₊₁)/|rᵢ × rᵢ₊₁||, rᵢ = vᵢ − p, γᵢ the angle between rᵢ and rᵢ₊₁.
pub fn polygon_form_factor(p: DVec3, n: DVec3, verts: &[DVec3]) -> f64 {
    let mut sum = 0.0;
    for (i, v) in verts.iter().enumerate() {
        let (a, b) = (*v - p, verts[(i + 1) % verts.len()] - p);
        let c = a.cross(b);
        sum += c.length().atan2(a.dot(b)) * n.dot(c) / c.length();
    }
    sum.abs() / (2.0 * PI)
}

/// The irradiance πL·F at ground point p (normal +y) of a Lambertian emitter of radiance `l`
/// with corners `verts`, its front towards `front`; 0 where p is behind it.
pub fn polygon_irradiance(l: f64, verts: &[DVec3], front: DVec3, p: DVec3) -> f64 {
    if (p - verts[0]).dot(front) <= 0.0 {
        return 0.0;
    }
    PI * l * polygon_form_factor(p, DVec3::Y, verts)
}

/// The corners of a rectangle light, counter-clockwise about its front, and its front: `None`
/// for any other light.
pub fn rectangle_corners(light: &Light) -> Option<([DVec3; 4], DVec3)> {
    match light.ty {
        LightType::Area { position, shape: AreaShape::Rectangle { u, v } } => {
            let (c, u, v) = (position.as_dvec3(), u.as_dvec3(), v.as_dvec3());
            Some(([c - u - v, c + u - v, c + u + v, c - u + v], u.cross(v).normalize()))
        }
        _ => None,
    }
}

/// The mean of `f` over the points of the ground y = 0 that pixel (x, y) of `camera` covers
/// (8 × 8 points, the camera's own rays): what a render averaging the pixel converges to where
/// `f` curves within one.
pub fn ground_pixel_mean(camera: &Camera, x: u32, y: u32, size: (u32, u32), f: &impl Fn(DVec3) -> f64) -> f64 {
    let mut sum = 0.0;
    for i in 0..64 {
        let sub =
            DVec2::new(x as f64 + (i % 8) as f64 / 8.0 + 1.0 / 16.0, y as f64 + (i / 8) as f64 / 8.0 + 1.0 / 16.0);
        let d = camera.primary_dir(sub, DVec2::new(size.0 as f64, size.1 as f64));
        sum += f(camera.eye + (-camera.eye.y / d.y) * d);
    }
    sum / 64.0
}
