//! Which trace kernel a scene and render get: the one place that maps them to the
//! specialization constants of raytrace/bindings.glsl (constant_id 0–19), as src/raster/pass.rs does for
//! the rasterizer. A kernel that carries every object kind, material feature and camera model
//! pays for all of them on every ray (on lavapipe, even behind a test that skips them:
//! docs/bench.md#masked-branches); a specialised one neither compiles nor runs what the scene
//! does not use.
//!
//! A specialised kernel draws the same random numbers as the generic one (a feature is left out
//! only when it would draw none: the lens without an aperture, the shutter without an interval),
//! so both render the same picture; `ASHLAR_RT_KERNEL=generic` picks the generic kernel, for
//! measuring what specialisation buys (docs/bench.md#kernel-variants).

use crate::vk::types as vk;

use crate::abi::{
    AREA_NONE, VARIANT_BATCHES, VARIANT_BUMP, VARIANT_DYNAMIC, VARIANT_LENS, VARIANT_MOTION, VARIANT_NAIVE_OFFSET,
    VARIANT_NAIVE_SPHERE, VARIANT_ONE_LIGHT, VARIANT_PROGRESSIVE, VARIANT_SECONDARY, VARIANT_SKIP_SELF,
    VARIANT_SOLID_ANGLE, VARIANT_SPECULAR, VARIANT_TEXTURES, VARIANT_TRANSPARENT,
};

use super::abi::Push;
use super::chunks::Chunks;
use super::pack::{SceneData, SPECIALISED_OBJECTS};

/// What the kernel keeps per pixel from one of its dispatches to the next.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(in crate::raytrace) enum Carry {
    /// Nothing: the render is one dispatch (one sample, adaptive sampling, or an image too
    /// large to carry).
    Nothing,
    /// A headless render's running sums and random states, from batch to batch
    /// ([`super::batches`]).
    Batches,
    /// The window's accumulation, from frame to frame.
    Progressive,
}

/// The specialization constants' values, in constant_id order (raytrace/bindings.glsl).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(in crate::raytrace) struct Variant {
    /// Bit `OBJ_*` for each object kind present.
    pub(in crate::raytrace) kinds: u32,
    /// `VARIANT_*` bits.
    pub(in crate::raytrace) features: u32,
    /// The light count, or `VARIANT_DYNAMIC`.
    pub(in crate::raytrace) lights: u32,
    /// Bit i: light i is an area light.
    pub(in crate::raytrace) area_lights: u32,
    /// `AA_*`, or `VARIANT_DYNAMIC`.
    pub(in crate::raytrace) aa: u32,
    /// The object count, or `VARIANT_DYNAMIC`.
    pub(in crate::raytrace) objects: u32,
    /// Object i's kind (`OBJ_*`) in bits 4i..4i+3, objects 0–15; read only with a constant
    /// object count of at most `abi::KNOWN_KINDS`.
    pub(in crate::raytrace) object_kinds: u64,
    /// Area light i's shape (`AREA_*` as 1–3) in bits 2i..2i+1, lights 0–15; 0: at run time.
    pub(in crate::raytrace) area_shapes: u32,
    /// Shadow samples per area light, or `VARIANT_DYNAMIC`.
    pub(in crate::raytrace) light_samples: u32,
    /// Samples per pixel, or `VARIANT_DYNAMIC` (CMJ's columns for it, and for it × the light
    /// samples, follow: [`Variant::values`]).
    pub(in crate::raytrace) spp: u32,
    /// `KNOWN_MATERIALS` where the scene has at most that many materials (read from the
    /// uniform buffer), else `VARIANT_DYNAMIC` (one value for all such scenes, so that they share
    /// a kernel).
    pub(in crate::raytrace) materials: u32,
    /// The distinct textures the kernel samples, rounded up to a power of two (at most
    /// `MAX_TEXTURES`).
    pub(in crate::raytrace) textures: u32,
    /// Not a constant but which build of trace.comp: the one that adds its ray counters per
    /// invocation (NO_SUBGROUP_ARITHMETIC), as a device without subgroup arithmetic gets.
    pub(in crate::raytrace) per_invocation_counters: bool,
    /// Not a constant but which build of trace.comp: the one built with RAY_QUERY, which
    /// traces through the scene's acceleration structures (raytrace/ray_query.glsl). Its objects
    /// are found per lane, so it has no compiled-in objects (`objects` is dynamic).
    pub(in crate::raytrace) ray_query: bool,
    /// How the nodes and triangles are split over storage buffers: not a choice but the
    /// scene's buffers on the device, which every kernel, the generic one too, reads.
    pub(in crate::raytrace) chunks: Chunks,
}

/// How many specialization constants the trace kernel has.
const CONSTANTS: usize = 20;

/// Every `OBJ_*` fits the table's 4 bits.
const _KIND_BITS_FIT: () = assert!(crate::abi::OBJ_CUBE < 16 && crate::abi::OBJ_MESH < 16);

/// Every `AREA_*` shape code fits AREA_SHAPES' 2 bits.
const _AREA_BITS_FIT: () = assert!(crate::abi::AREA_SPHERE as u32 <= 3 && crate::abi::AREA_NONE as u32 == 0);

impl Variant {
    /// Everything compiled, counts and strategy read at run time: the kernel as it was before
    /// specialisation, and the default values of the constants.
    pub(in crate::raytrace) const GENERIC: Self = Self {
        kinds: u32::MAX,
        features: u32::MAX,
        lights: VARIANT_DYNAMIC,
        area_lights: u32::MAX,
        aa: VARIANT_DYNAMIC,
        objects: VARIANT_DYNAMIC,
        object_kinds: 0,
        area_shapes: 0,
        light_samples: VARIANT_DYNAMIC,
        spp: VARIANT_DYNAMIC,
        materials: VARIANT_DYNAMIC,
        textures: crate::abi::MAX_TEXTURES as u32,
        per_invocation_counters: false,
        ray_query: false,
        chunks: Chunks::WHOLE,
    };

    /// The smallest kernel that renders `data` with `push` exactly as the generic one does;
    /// the generic kernel under `ASHLAR_RT_KERNEL=generic`, or generic in the named parts only
    /// (`ASHLAR_RT_KERNEL=kinds,features,lights,aa,objects`, any of them), to measure what each
    /// part of the specialisation buys; `counters` picks the per-invocation counters' build.
    pub(in crate::raytrace) fn choose(
        data: &SceneData,
        chunks: Chunks,
        push: &Push,
        carry: Carry,
        ray_query: bool,
    ) -> Self {
        let mut v = Self::for_scene(data, chunks, push, carry, ray_query);
        let Ok(generic) = std::env::var("ASHLAR_RT_KERNEL") else { return v };
        for part in generic.split(',').map(str::trim) {
            let g = Self::GENERIC;
            match part {
                "generic" => v = Self { chunks, ray_query, ..g },
                "kinds" => v.kinds = g.kinds,
                "features" => v.features = g.features,
                "lights" => {
                    (v.lights, v.area_lights, v.area_shapes, v.light_samples) =
                        (g.lights, g.area_lights, g.area_shapes, g.light_samples)
                }
                "aa" => (v.aa, v.spp) = (g.aa, g.spp),
                "objects" => {
                    (v.objects, v.object_kinds, v.materials, v.textures) =
                        (g.objects, g.object_kinds, g.materials, g.textures)
                }
                "counters" => v.per_invocation_counters = true,
                _ => crate::verbose!("trace: ASHLAR_RT_KERNEL: ignoring unknown part {part:?}"),
            }
        }
        v
    }

    /// [`Variant::choose`] without the override.
    pub(in crate::raytrace) fn for_scene(
        data: &SceneData,
        chunks: Chunks,
        push: &Push,
        carry: Carry,
        ray_query: bool,
    ) -> Self {
        // One record per light of the frame uniforms.
        let lights = data.area_lights.len();
        let kinds = data.objects.iter().fold(0, |k, o| k | 1u32 << o.info[0]);
        let used: Vec<_> = {
            let mut m: Vec<u32> = data.objects.iter().map(|o| o.info[1]).collect();
            m.sort_unstable();
            m.dedup();
            m.into_iter().filter_map(|i| data.materials.get(i as usize)).collect()
        };
        let flag = |on: bool, bit: u32| if on { bit } else { 0 };
        let moving = data.objects.iter().any(|o| o.velocity[..3].iter().any(|&v| v != 0.0));
        let features = flag(used.iter().any(|m| m.rti[3] >= 0.0 || m.bump[0] >= 0.0), VARIANT_TEXTURES)
            | flag(used.iter().any(|m| m.bump[0] >= 0.0), VARIANT_BUMP)
            | flag(used.iter().any(|m| m.rti[0] > 0.0 || m.rti[1] > 0.0) && push.max_depth > 1, VARIANT_SECONDARY)
            | flag(used.iter().any(|m| m.rti[1] > 0.0), VARIANT_TRANSPARENT)
            | flag(used.iter().any(|m| m.ks_n[..3].iter().any(|&k| k != 0.0)), VARIANT_SPECULAR)
            | flag(push.lens_radius > 0.0, VARIANT_LENS)
            | flag(moving || push.shutter_close > push.shutter_open, VARIANT_MOTION)
            | flag(push.flags & crate::abi::FLAG_NAIVE_SPHERE != 0, VARIANT_NAIVE_SPHERE)
            | flag(push.flags & crate::abi::FLAG_NAIVE_OFFSET != 0, VARIANT_NAIVE_OFFSET)
            | flag(push.flags & crate::abi::FLAG_SHADOW_SKIP_SELF != 0, VARIANT_SKIP_SELF)
            // With one light, one_light() is false: the same path as all.
            | flag(push.flags & crate::abi::FLAG_ONE_LIGHT != 0 && lights > 1, VARIANT_ONE_LIGHT)
            | flag(
                push.flags & crate::abi::FLAG_AREA_BY_AREA == 0
                    && data.area_lights.iter().any(|a| a.kind_radius[0] == crate::abi::AREA_RECTANGLE),
                VARIANT_SOLID_ANGLE,
            )
            | flag(carry == Carry::Batches, VARIANT_BATCHES)
            | flag(carry == Carry::Progressive, VARIANT_PROGRESSIVE);
        let area_lights =
            data.area_lights
                .iter()
                .enumerate()
                .fold(0, |m, (i, a)| if a.kind_radius[0] != AREA_NONE { m | 1 << i } else { m });
        // AREA_* codes 1–3 fit 2 bits (_AREA_BITS_FIT); past light 15 the kernel reads the shape.
        let area_shapes =
            data.area_lights.iter().take(16).enumerate().fold(0, |m, (i, a)| m | (a.kind_radius[0] as u32) << (2 * i));
        // OBJ_* fit 4 bits (_KIND_BITS_FIT).
        let specialised = data.objects.len() <= SPECIALISED_OBJECTS && !ray_query;
        let object_kinds = if specialised {
            data.objects.iter().enumerate().fold(0u64, |t, (i, o)| t | u64::from(o.info[0]) << (4 * i))
        } else {
            0
        };
        Self {
            kinds,
            features,
            lights: lights as u32,
            area_lights,
            aa: push.aa,
            // Past SPECIALISED_OBJECTS a run-time count: the top-level BVH.
            objects: if specialised { data.objects.len() as u32 } else { VARIANT_DYNAMIC },
            object_kinds,
            area_shapes,
            light_samples: push.light_samples,
            spp: push.spp.max(1),
            materials: if data.materials.len() <= crate::abi::KNOWN_MATERIALS as usize {
                crate::abi::KNOWN_MATERIALS
            } else {
                VARIANT_DYNAMIC
            },
            textures: (data.images.len() as u32).next_power_of_two(),
            per_invocation_counters: false,
            ray_query,
            // Chunks::new gives the tree a uniform buffer only where the kernel walks it.
            chunks,
        }
    }

    fn values(&self) -> [u32; CONSTANTS] {
        let (lo, hi) = (self.object_kinds as u32, (self.object_kinds >> 32) as u32);
        // CMJ_M and CMJ_M_LIGHT: `cmj::grid`'s columns of counts known here, else at run time.
        let columns = |n: &[u32]| {
            if n.contains(&VARIANT_DYNAMIC) {
                VARIANT_DYNAMIC
            } else {
                crate::sampling::cmj::grid(n.iter().product()).0
            }
        };
        let [node_chunk, node_chunks, tri_chunk, tri_chunks, top_uniform] = self.chunks.values();
        [
            self.kinds,
            self.features,
            self.lights,
            self.area_lights,
            self.aa,
            self.objects,
            lo,
            hi,
            self.area_shapes,
            self.light_samples,
            self.spp,
            columns(&[self.spp]),
            columns(&[self.spp, self.light_samples]),
            self.materials,
            node_chunk,
            node_chunks,
            tri_chunk,
            tri_chunks,
            top_uniform,
            self.textures,
        ]
    }

    /// The constants as `SpecializationInfo` needs them: the map (constant_id i at byte 4·i) and
    /// the data.
    pub(in crate::raytrace) fn specialization(&self) -> (Vec<vk::SpecializationMapEntry>, Vec<u8>) {
        let entries = (0..CONSTANTS as u32)
            .map(|i| vk::SpecializationMapEntry { constant_id: i, offset: 4 * i, size: 4 })
            .collect();
        (entries, bytemuck::cast_slice(&self.values()).to_vec())
    }
}
