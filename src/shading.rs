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
}

impl Show {
    /// The value of the `SHOW` specialization constant (`crate::abi::SHOW_*`).
    pub fn spec_constant(self) -> u32 {
        match self {
            Self::Shaded => crate::abi::SHOW_SHADED,
            Self::Depth => crate::abi::SHOW_DEPTH,
            Self::Normals => crate::abi::SHOW_NORMALS,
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
