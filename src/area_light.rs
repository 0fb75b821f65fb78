//! Area lights as Lambertian emitters: uniform radiance `L` over the emitter, one-sided for a
//! rectangle or a disc (towards its normal), outwards for a sphere.
//!
//! `color × intensity` (the scene's `I`) keeps the meaning it has for a point light in the
//! limit of a small emitter seen along its normal: `L = I / A`, with `A` the area the emitter
//! shows face-on ([`AreaShape::area`]: w·h, πr², and πr² for a sphere, its silhouette). Far away,
//! a rectangle or disc then radiates `J(θ) = L·A·cos θ = I cos θ` at angle θ from its normal
//! (Lambert's cosine law) and a sphere `L·πr² = I` in every direction.
//!
//! The ray tracer samples the emitter (shaders/raytrace/trace.comp, `area_sample`); the
//! rasterizer lights with a point light at the centre carrying that same far-field intensity,
//! `I·max(0, cos θ)` for a one-sided emitter and `I` for a sphere ([`stand_in_lobe`], applied by
//! `light_at` in shaders/include/frame.glsl), so both give the emitter's power (πI one-sided, 4πI
//! for a sphere) and agree far from it.

use glam::Vec3;

use crate::scene::{basis, AreaShape, Light, LightType};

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
