//! What the mesh pipelines compile in: the specialization constants of
//! shaders/include/mesh_interface.glsl, shadow.glsl and scene_constants.glsl, one `u32` per
//! constant_id. Per pipeline key: the shading model, what the material samples, its sidedness
//! and (in a scene of few materials) its colours, and whether the draw mirrors; per scene: the
//! lights' kinds and values and the ambient light; per renderer: the options.
//!
//! Values, not only kinds. WORKAROUND(lavapipe 22.3): llvmpipe loads each uniform word a fragment
//! shader reads with a per-lane gather and a bounds test (it cannot assume that lane 0 is live
//! there), and flat inputs from the vertex stage cost it per triangle instead
//! (docs/bench.md#fragment-uniforms). A scene's lights and materials are fixed for the life of
//! its renderer; the camera, which moves, stays a uniform.

use crate::vk::types as vk;

use crate::gpu::frame::LightLayout;
use crate::raster::cull::Cull;
use crate::scene::{Material, MAX_LIGHTS};
use crate::shading::{ShadingModel, Surface};

/// The first constant_id of the lights' values, 9 per light (scene_constants.glsl).
const LIGHT_VALUES: usize = 16;
/// The scene's ambient light I_a, after the lights.
const AMBIENT: usize = LIGHT_VALUES + 9 * MAX_LIGHTS;
/// The material's constants ([`MaterialConstants`]), after the ambient light.
const MATERIAL_VALUES: usize = AMBIENT + 3;

/// What distinguishes the mesh pipelines from each other.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct PipelineKey {
    pub shading: ShadingModel,
    /// Through the tessellation stages, displaced by a height map.
    pub displaced: bool,
    /// Reflects or refracts the environment cube map (mesh_env.frag, set 2).
    pub environment: bool,
    /// Samples an albedo texture (`TEXTURED`).
    pub textured: bool,
    /// Where the shading normal comes from (`SURFACE`).
    pub surface: Surface,
    /// The material's shininess as a whole exponent, or 0 (`POWER`, `shading::integer_power`).
    pub power: u32,
    /// The faces it culls (src/raster/cull.rs): chosen per frame for a closed mesh.
    pub cull: Cull,
    /// The draw's model matrix mirrors (`MIRRORED`).
    pub mirrored: bool,
    /// What it compiles in of its material ([`MaterialConstants`]).
    pub material: MaterialConstants,
}

/// What every pipeline of a renderer compiles in of its options (`RasterOptions`) and device.
pub struct RenderConstants {
    pub show: u32,
    pub tess_edge_px: f32,
    /// The device's largest tessellation level.
    pub max_level: f32,
    pub shadow_filter: u32,
    pub shadow_kernel: u32,
    /// PCF one bilinear comparison per pair of texels (`SHADOW_PAIRS`).
    pub shadow_pairs: bool,
    /// PCSS's blocker search stops early where a sparse subset agrees (`SHADOW_EARLY`).
    pub shadow_early: bool,
}

/// The most distinct material colour sets a scene's pipelines compile in: each is a fragment
/// shader the driver compiles on its own at start-up. A scene with more reads every material's
/// colours from its uniform buffer, one shader for them all: 12 uniform words per fragment
/// instead of 3 (docs/bench.md#fragment-uniforms weighs the two).
pub const MAX_COMPILED_MATERIALS: usize = 4;

/// What a pipeline compiles in of its material (MATERIAL_* in scene_constants.glsl): whether it
/// is two-sided, and k_a, k_d, k_s and the shininess n (as f32 bits) unless the scene has more
/// than [`MAX_COMPILED_MATERIALS`] of them (`colours` None: the uniform buffer's). Materials alike
/// share it, and with it their pipelines.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord)]
pub struct MaterialConstants {
    pub colours: Option<[u32; 10]>,
    pub two_sided: bool,
}

impl MaterialConstants {
    pub fn new(m: &Material) -> Self {
        let mut c = [0; 10];
        let values = m.ka.to_array().into_iter().chain(m.kd.to_array()).chain(m.ks.to_array()).chain([m.shininess]);
        for (c, v) in c.iter_mut().zip(values) {
            *c = v.to_bits();
        }
        Self { colours: Some(c), two_sided: m.two_sided }
    }

    /// Keeps the colours out of every pipeline when there are more than
    /// [`MAX_COMPILED_MATERIALS`] distinct ones.
    pub fn limit(all: &mut [MaterialConstants]) {
        let distinct: std::collections::BTreeSet<_> = all.iter().map(|m| m.colours).collect();
        if distinct.len() > MAX_COMPILED_MATERIALS {
            all.iter_mut().for_each(|m| m.colours = None);
        }
    }
}

/// The specialization data of `key`'s pipeline for a scene with `lights`, indexed by
/// constant_id.
pub fn data(key: &PipelineKey, lights: &LightLayout, render: &RenderConstants) -> Vec<u32> {
    let mut v = vec![
        key.shading.spec_constant(),
        render.show,
        render.tess_edge_px.to_bits(),
        render.max_level.to_bits(),
        key.textured as u32,
        key.surface.spec_constant(),
        lights.count,
        lights.points,
        lights.emitters,
        lights.shadowed,
        key.power,
        render.shadow_filter,
        render.shadow_kernel,
        key.mirrored as u32,
        render.shadow_pairs as u32,
        render.shadow_early as u32,
    ];
    debug_assert_eq!(v.len(), LIGHT_VALUES);
    v.extend(lights.values.as_flattened().iter().map(|x| x.to_bits()));
    v.extend(lights.ambient.map(f32::to_bits));
    debug_assert_eq!(v.len(), MATERIAL_VALUES);
    v.extend(key.material.colours.unwrap_or_default());
    v.push(key.material.two_sided as u32);
    v.push(key.material.colours.is_some() as u32);
    v
}

/// The map entries of [`data`]: constant_id i at byte 4 i.
pub fn entries(len: usize) -> Vec<vk::SpecializationMapEntry> {
    (0..len as u32).map(|i| vk::SpecializationMapEntry { constant_id: i, offset: 4 * i, size: 4 }).collect()
}
