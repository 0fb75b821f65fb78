//! The shading models of the notes (flat, Gouraud, Phong) and Blinn's half-vector variant, as
//! one switch. Each is a specialization of the same mesh shaders (`constant_id = 0` in
//! `shaders/include/mesh_interface.glsl`), so a scene pays only for the pipelines it uses.

use serde::Deserialize;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum ShadingModel {
    /// One normal per face (the plane of the triangle, from screen-space derivatives of the
    /// world position), lit per fragment.
    Flat,
    /// Lighting per vertex, colour interpolated: highlights between vertices are lost.
    Gouraud,
    /// Normal interpolated, lighting per fragment with (R·V)^n.
    #[default]
    Phong,
    /// As Phong, with Blinn's half-vector term (N·H)^n.
    BlinnPhong,
}

/// `--show`: the shaded picture, or an inspection of the z-buffer or the normals
/// (`SHOW` in shaders/include/mesh_interface.glsl).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Show {
    #[default]
    Shaded,
    /// View distance from the z-buffer, white at the near plane, black at 1000× near (log scale).
    Depth,
    /// The shading normal's x, y, z as red, green, blue.
    Normals,
    /// The first shadowed light's depth map in place of the scene: linear depth from the light,
    /// white near it, black where nothing was drawn; a directional light's cascades or a point
    /// or area light's six cube faces as square tiles side by side (src/raster/shadow/show.rs).
    ShadowMap,
}

impl Show {
    /// The value of the `SHOW` specialization constant (`crate::abi::SHOW_*`).
    pub fn spec_constant(self) -> u32 {
        match self {
            Self::Shaded => crate::abi::SHOW_SHADED,
            Self::Depth => crate::abi::SHOW_DEPTH,
            Self::Normals => crate::abi::SHOW_NORMALS,
            // The mesh pipelines are not drawn: the map's own pipeline draws the picture.
            Self::ShadowMap => crate::abi::SHOW_SHADED,
        }
    }
}

/// Where the fragment stage's shading normal comes from (`SURFACE` in
/// shaders/include/mesh_interface.glsl): one pipeline variant each, so that a material without a
/// bump or normal map does not pay for their lookups.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Surface {
    #[default]
    Interpolated,
    Bump,
    NormalMap,
}

impl Surface {
    /// The value of the `SURFACE` specialization constant (`crate::abi::SURFACE_*`).
    pub fn spec_constant(self) -> u32 {
        match self {
            Self::Interpolated => crate::abi::SURFACE_INTERPOLATED,
            Self::Bump => crate::abi::SURFACE_BUMP,
            Self::NormalMap => crate::abi::SURFACE_NORMAL_MAP,
        }
    }
}

impl ShadingModel {
    pub const ALL: [ShadingModel; 4] = [Self::Flat, Self::Gouraud, Self::Phong, Self::BlinnPhong];

    /// The value of the `SHADING` specialization constant (`crate::abi::SHADING_*`).
    pub fn spec_constant(self) -> u32 {
        match self {
            Self::Flat => crate::abi::SHADING_FLAT,
            Self::Gouraud => crate::abi::SHADING_GOURAUD,
            Self::Phong => crate::abi::SHADING_PHONG,
            Self::BlinnPhong => crate::abi::SHADING_BLINN_PHONG,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Self::Flat => "flat",
            Self::Gouraud => "gouraud",
            Self::Phong => "phong",
            Self::BlinnPhong => "blinn-phong",
        }
    }
}

/// The largest shininess n that the mesh pipelines evaluate as x^n by repeated squaring
/// (`POWER` in shaders/include/mesh_interface.glsl; the loop there has 10 steps).
pub const MAX_INTEGER_POWER: u32 = 1023;

/// The `POWER` specialization constant for a material's shininess n: n itself when it is a whole
/// number in 1..=[`MAX_INTEGER_POWER`], so that (R·V)^n is ⌊log2 n⌋ squarings and a multiply per
/// set bit of n, exact to rounding, instead of pow; 0 (pow) for any other n.
/// WORKAROUND(lavapipe 22.3): llvmpipe's pow is exp2 of n·log2, two polynomials
/// (docs/bench.md#integer-power).
pub fn integer_power(shininess: f32) -> u32 {
    let whole = shininess.fract() == 0.0 && (1.0..=MAX_INTEGER_POWER as f32).contains(&shininess);
    if whole {
        shininess as u32
    } else {
        0
    }
}
