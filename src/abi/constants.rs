// The constants Rust and GLSL share: the one place they are written. Each becomes a Rust `pub
// const` (src/abi/mod.rs) and a `#define` in the shaders' generated `abi.glsl` (build.rs); the
// type decides the GLSL literal (i32 `8`, u32 `8u`, f32 `1.0`).
abi_constants! {
    /// The most lights one frame carries: the light array of frame.glsl.
    MAX_LIGHTS: i32 = 8;
    /// `Light.position_or_direction.w`: a directional light.
    LIGHT_DIRECTIONAL: f32 = 0.0;
    /// `Light.position_or_direction.w`: a point light.
    LIGHT_POINT: f32 = 1.0;

    /// The rasterizer's shading models (specialization constant `SHADING`).
    SHADING_FLAT: u32 = 0;
    SHADING_GOURAUD: u32 = 1;
    SHADING_PHONG: u32 = 2;
    SHADING_BLINN_PHONG: u32 = 3;
    /// What the fragment stage writes (specialization constant `SHOW`).
    SHOW_SHADED: u32 = 0;
    SHOW_DEPTH: u32 = 1;
    SHOW_NORMALS: u32 = 2;
    /// Where the fragment stage's shading normal comes from (specialization constant `SURFACE`):
    /// the interpolated vertex normal, bent by a bump map, or read from a normal map.
    SURFACE_INTERPOLATED: u32 = 0;
    SURFACE_BUMP: u32 = 1;
    SURFACE_NORMAL_MAP: u32 = 2;

    /// The ray tracer's object kinds (`RtObject.info.x`).
    OBJ_SPHERE: u32 = 0;
    OBJ_SPHERE_WORLD: u32 = 1;
    OBJ_PLANE: u32 = 2;
    OBJ_DISC: u32 = 3;
    OBJ_CYLINDER: u32 = 4;
    OBJ_CONE: u32 = 5;
    OBJ_TORUS: u32 = 6;
    OBJ_POLYGON: u32 = 7;
    OBJ_MESH: u32 = 8;
    OBJ_CUBE: u32 = 9;

    /// The ray tracer's test variants (`Push.mode.z` bits).
    FLAG_NAIVE_SPHERE: u32 = 1;
    FLAG_NAIVE_OFFSET: u32 = 2;
    FLAG_SHADOW_SKIP_SELF: u32 = 4;
    /// One light per camera sample, chosen uniformly (`--light-selection one`), instead of all.
    FLAG_ONE_LIGHT: u32 = 8;
    /// Rectangle lights sampled by area (`--area-sampling area`), not by solid angle.
    FLAG_AREA_BY_AREA: u32 = 16;
    /// With FLAG_ONE_LIGHT, the light chosen in proportion to its power
    /// (`AreaLightRecord.kind_radius.zw`), not uniformly (`--light-selection power`).
    FLAG_LIGHT_POWER: u32 = 32;

    /// The sampling strategies (`Push.mode.x`).
    AA_CENTRE: u32 = 0;
    AA_GRID: u32 = 1;
    AA_RANDOM: u32 = 2;
    AA_POISSON: u32 = 3;
    AA_JITTERED: u32 = 4;
    AA_ADAPTIVE: u32 = 5;
    /// Correlated multi-jittered (Kensler 2013) and Owen-scrambled Sobol' (Burley 2020).
    AA_CMJ: u32 = 6;
    AA_SOBOL: u32 = 7;
    /// Sobol' shared by the image's pixels in Z order (Ahmed & Wonka 2020), and the side of its
    /// tiles in bits (src/sampling/zsobol.rs).
    AA_ZSOBOL: u32 = 8;
    ZSOBOL_TILE_BITS: u32 = 8;

    /// The trace kernel's ray counters: `STATS_SLOTS` pairs (camera rays, all rays), one per
    /// 64-byte line of `STATS_SLOT_WORDS` words, a workgroup adding to slot `id % STATS_SLOTS`
    /// (trace.comp's note on them); the host sums the slots.
    STATS_SLOTS: u32 = 64;
    STATS_SLOT_WORDS: u32 = 16;

    /// The trace kernel's variant (specialization constants of raytrace/bindings.glsl, chosen per scene
    /// by src/raytrace/gpu/variant.rs): `FEATURES` bits for code a scene may not need. A scene
    /// without the feature neither compiles nor runs its code.
    VARIANT_TEXTURES: u32 = 1;
    /// Reflected and refracted rays (some material has k_r or k_t above 0).
    VARIANT_SECONDARY: u32 = 2;
    /// Shadow rays through transparent objects (some material has k_t above 0).
    VARIANT_TRANSPARENT: u32 = 4;
    VARIANT_LENS: u32 = 8;
    /// Moving objects and a shutter interval.
    VARIANT_MOTION: u32 = 16;
    /// The test comparisons of `FLAG_*`, each only where the render asks for it.
    VARIANT_NAIVE_SPHERE: u32 = 32;
    VARIANT_NAIVE_OFFSET: u32 = 64;
    VARIANT_SKIP_SELF: u32 = 128;
    /// Phong's specular term (some material has k_s above 0): a Lambertian scene pays for no
    /// reflection vector and no c^n.
    VARIANT_SPECULAR: u32 = 256;
    /// FLAG_ONE_LIGHT's path (asked for, and more than one light).
    VARIANT_ONE_LIGHT: u32 = 512;
    /// A headless render split into batches: the running sums and random states are carried
    /// from one submission to the next (`BATCH_*`).
    VARIANT_BATCHES: u32 = 1024;
    /// The window's progressive accumulation (`Push.accumulate`).
    VARIANT_PROGRESSIVE: u32 = 2048;
    /// A rectangle light sampled by solid angle (some light is a rectangle, and
    /// FLAG_AREA_BY_AREA is not asked).
    VARIANT_SOLID_ANGLE: u32 = 4096;
    /// Bump mapping (some material has a bump map of a scale other than 0).
    VARIANT_BUMP: u32 = 8192;
    /// A `LIGHTS`, `OBJECTS` or `AA` specialization constant left to the push constants and
    /// frame uniforms (the generic kernel; rays.comp).
    VARIANT_DYNAMIC: u32 = 0xffffffff;

    /// A headless render in several submissions (`Push.batch.z` bits): this one continues the
    /// pixel's sum and random stream from the last (carry in) and leaves them for the next
    /// (carry out).
    BATCH_CARRY_IN: u32 = 1;
    BATCH_CARRY_OUT: u32 = 2;

    /// How an area light is sampled (`AreaLight.kind_radius.x`).
    AREA_NONE: f32 = 0.0;
    AREA_RECTANGLE: f32 = 1.0;
    AREA_DISC: f32 = 2.0;
    AREA_SPHERE: f32 = 3.0;

    /// Distinct albedo textures one ray-traced scene may use: the least maxPerStageDescriptorSamplers
    /// Vulkan lets a device have, so that every device takes the texture array (the trace
    /// kernel samples no other texture).
    MAX_TEXTURES: i32 = 16;
    /// Up to this many objects a specialised trace kernel knows each one's kind (raytrace/bindings.glsl's
    /// OBJECT_KINDS_LO / _HI) and reads their records from the scene's uniform buffer.
    KNOWN_KINDS: u32 = 16;
    /// Up to this many materials a specialised trace kernel reads them from the scene's uniform
    /// buffer (raytrace/bindings.glsl's MATERIALS).
    KNOWN_MATERIALS: u32 = 32;
    /// Poisson-disc patterns uploaded per render; each pixel picks one by a hash.
    POISSON_PATTERNS: u32 = 64;
    /// The BVH traversal stack of raytrace/traversal.glsl: a deeper BVH is refused.
    BVH_STACK: i32 = 32;
    /// A top-level BVH node's `count` (src/raytrace/gpu/tlas.rs): this bit on a leaf, the rest its
    /// skip link, this value past the last node.
    TLAS_LEAF: u32 = 0x8000_0000;
    TLAS_END: u32 = 0x7fff_ffff;
    /// The storage buffers the ray tracer's BVH nodes, and as many its triangles, are split over
    /// (src/raytrace/gpu/chunks.rs), none larger than the device's maxStorageBufferRange.
    STORAGE_CHUNKS: u32 = 8;
    /// The deepest ray tree the ray tracer walks.
    MAX_DEPTH: i32 = 16;

    /// Shadow maps (src/shadow/, shaders/include/shadow.glsl): the most shadow-map layers one
    /// frame carries (a directional light takes one per cascade, a point or area light six).
    MAX_SHADOW_VIEWS: i32 = 32;
    /// How the shadow maps are filtered (`--shadow-filter`): the specialization constant
    /// `SHADOW_FILTER` (shadow.glsl).
    SHADOW_HARD: i32 = 0;
    SHADOW_PCF: i32 = 1;
    SHADOW_PCSS: i32 = 2;
}
