// The records Rust and GLSL share (storage buffers, uniform blocks, push constants): the one place
// they are written. Each becomes a `#[repr(C)]` Rust struct whose every field offset and whose size
// are asserted at compile time against the std430 rules (src/abi/mod.rs), and a GLSL `struct`
// in the shaders' generated `abi.glsl` (build.rs). Shaders wrap them in their blocks, e.g.
// `layout(push_constant) uniform TracePushBlock { TracePush pc; };`. Field types are GLSL's
// (float, uint, vec2, vec3, vec4, uvec4, mat4, arrays `[T; N]`, and records defined above).
// `uniform` records (std140) keep every member 16-byte aligned and sized, where std140 and std430
// agree; mod.rs asserts that too.
abi_records! {
    /// One light of the frame (`FrameUniforms.lights`).
    std140 struct LightUniform {
        /// xyz: for a directional light the way the light travels; for a point light its position.
        /// w: LIGHT_DIRECTIONAL or LIGHT_POINT.
        position_or_direction: vec4,
        /// rgb: colour × intensity (for a point light, the intensity at unit distance).
        radiance: vec4,
        /// xyz: the unit normal of a one-sided area emitter standing in as this point light;
        /// w: 1 for one (src/scene/area_light.rs), else 0.
        emitter: vec4,
    }

    /// A light's shadow maps (`FrameUniforms.shadow_lights`; src/raster/shadow/, shadow.glsl).
    std140 struct ShadowLightUniform {
        /// x: its first layer in the shadow-map array (< 0: casts no shadow), y: its layers (one
        /// per cascade of a directional light, six cube faces of a point light); z, w: unused
        /// (the filter and PCF's n are the same for every light of a render: the specialization
        /// constants SHADOW_FILTER and SHADOW_KERNEL of shadow.glsl).
        info: ivec4,
        /// x: normal offset in texels, y: the light's radius (PCSS), z: a point light's texel
        /// world size at unit distance along a face's axis, w: its faces' near plane.
        params: vec4,
        /// Directional: the view distances where cascades 0..3 end. Point: x, the faces' far plane.
        cascade_end: vec4,
        /// Directional: the world size of one texel of each cascade.
        cascade_texel: vec4,
    }

    /// Per-frame data, set 0 binding 0 (frame.glsl): camera and lights, read by both techniques.
    std140 struct FrameUniforms {
        view: mat4,
        proj: mat4,
        camera_position: vec4,
        /// rgb: I_a.
        ambient: vec4,
        /// x: lights in use.
        light_count: uvec4,
        lights: [LightUniform; MAX_LIGHTS],
        /// The rasterizer's shadow maps: per light, and each layer's world → light clip matrix.
        shadow_lights: [ShadowLightUniform; MAX_LIGHTS],
        shadow_matrices: [mat4; MAX_SHADOW_VIEWS],
    }

    /// The rasterizer's per-object record: an element of the instance buffer, which mesh.vert
    /// reads as per-instance attributes (src/raster/instances.rs); the shadow pass pushes its
    /// model matrix.
    std430 struct ObjectPush {
        model: mat4,
        /// The normal matrix (inverse transpose of the model's 3×3), as three columns.
        normal_cols: [vec4; 3],
        /// 1 when the model matrix mirrors (negative determinant), which flips the winding (the
        /// pipeline's MIRRORED constant says the same to the shaders).
        mirrored: uint,
        pad: [uint; 3],
    }

    /// The rasterizer's push constants, per pass: the viewport's size in pixels (for the
    /// tessellation level).
    std430 struct DrawPush {
        viewport_width: uint,
        viewport_height: uint,
    }

    /// The rasterizer's material, set 1 binding 0. Its sidedness, and in a scene of few
    /// materials its colours, are compiled into its pipelines instead (src/raster/specialize.rs).
    std140 struct MaterialUniform {
        ka: vec4,
        kd: vec4,
        /// rgb: k_s, a: n.
        ks_shininess: vec4,
        /// xy: texture-coordinate scale (zw unused).
        uv_scale: vec4,
        /// x: world units the surface moves along its normal at height 1; y: the same for bump
        /// mapping (the normal bends, the surface stays); z: 1 when binding 2 is a tangent-space
        /// normal map instead.
        displacement: vec4,
        /// x: reflectivity k_r, y: transparency k_t, z: ior (mesh_env.frag).
        environment: vec4,
        /// The texture's sub-rectangle (u0, v0, u1, v1) the mesh's [0, 1]² maps to.
        uv_rect: vec4,
    }

    /// The post chain's push constants (tonemap.frag).
    std430 struct PostPush {
        /// Linear multiplier, 2^stops.
        exposure: float,
        /// 0 none (clip), 1 Reinhard, 2 filmic (ACES fit).
        tonemap: uint,
        /// Strength of the added glow; 0 turns it off.
        bloom: float,
        /// Radiance above which light blooms.
        threshold: float,
    }

    /// One object of the ray tracer's scene.
    std430 struct RtObject {
        world_to_object: mat4,
        object_to_world: mat4,
        /// The normal matrix (inverse transpose of the model's 3×3), by columns.
        normal_cols: [vec4; 3],
        /// x: kind (OBJ_*), y: material, z: first (polygon vertex / BVH node), w: count (polygon
        /// vertices) or first triangle.
        info: uvec4,
        /// Per kind: sphere-world centre + radius; torus R, r; cylinder/cone x = caps; polygon
        /// object-space plane n, d.
        params: vec4,
        /// xyz: world units per unit of shutter time (motion blur); w: the largest |coordinate|
        /// of the object in object space (its size, for spawn errors).
        velocity: vec4,
    }

    /// One material of the ray tracer's scene.
    std430 struct RtMaterial {
        ka: vec4,
        kd: vec4,
        /// rgb: k_s, a: n.
        ks_n: vec4,
        /// x: reflectivity, y: transparency, z: ior, w: texture index (< 0: none).
        rti: vec4,
        /// xy: texture-coordinate scale, z: two-sided.
        uv_scale_flags: vec4,
        /// The atlas sub-rectangle (u0, v0, u1, v1), as the rasterizer's.
        uv_rect: vec4,
        /// x: the bump map's texture index (< 0: none), y: the world height of height 1, zw: the
        /// map's texel size in texture coordinates (the step of the height's differences).
        bump: vec4,
    }

    /// A BVH node (crate::raytrace::cpu::bvh::BvhNode as plain data).
    std430 struct GpuNode {
        min_corner: vec3,
        left_or_first: uint,
        max_corner: vec3,
        count: uint,
    }

    /// A mesh triangle.
    std430 struct RtTriangle {
        /// xyz position, w: u texture coordinate.
        p: [vec4; 3],
        /// xyz vertex normal, w: v texture coordinate.
        n: [vec4; 3],
    }

    /// Per light of `frame.lights`: how to sample it over its area (area_light.rs).
    std430 struct AreaLightRecord {
        /// x: AREA_* kind, y: radius (disc, sphere).
        /// z: the lights' power distribution up to this one (cumulative), w: this light's
        /// probability in it (`--light-selection power`).
        kind_radius: vec4,
        /// Rectangle: half-edge; disc: in-plane axis × radius.
        u: vec4,
        v: vec4,
    }

    /// The ray tracer's push constants.
    std430 struct TracePush {
        width: uint,
        height: uint,
        spp: uint,
        seed: uint,
        /// The sampling strategy (AA_*).
        aa: uint,
        max_depth: uint,
        /// FLAG_* bits (TraceFlags).
        flags: uint,
        object_count: uint,
        background: vec3,
        /// The adaptive strategy's threshold.
        threshold: float,
        /// FLAG_NAIVE_OFFSET's fixed ε.
        naive_epsilon: float,
        /// Frames accumulated before this one (progressive).
        accumulated: uint,
        /// 1: write blue first (a BGRA target).
        blue_first: uint,
        /// 1: accumulate into the accumulation image (progressive).
        accumulate: uint,
        /// The thin lens's radius (0: a pinhole).
        lens_radius: float,
        focus_distance: float,
        shutter_open: float,
        shutter_close: float,
        /// A long headless render in submissions (src/raytrace/gpu/batches.rs): the first sample
        /// this one traces, how many, and BATCH_* bits.
        batch_first: uint,
        batch_count: uint,
        batch_flags: uint,
        /// Shadow samples per area light at each surface point (≥ 1), averaged.
        light_samples: uint,
    }

    /// A ray of a test batch (rays.comp).
    std430 struct RayIn {
        /// xyz; w: t_min.
        origin: vec4,
        /// xyz; w: t_max.
        dir: vec4,
    }

    /// Its closest hit.
    std430 struct HitOut {
        /// xyz: unit outward world normal; w: t (NO_HIT for a miss).
        normal_t: vec4,
        /// x: object index (0xffffffff for a miss), y: primitive.
        id: uvec4,
    }
}
