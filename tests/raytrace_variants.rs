//! The trace kernel's variants (src/raytrace/gpu/variant.rs): a kernel specialised to a scene
//! (only its object kinds, material features, camera model, light count, area-light shapes,
//! shadow-sample count, specular term, light selection, rectangles' sampling and sampling strategy
//! compiled) renders exactly the picture of the generic kernel, bit for bit, on scenes that between them use
//! every part: meshes and textures, reflection and refraction, every analytic shape, area
//! lights, a thin lens, motion blur; and so does the build for devices without subgroup
//! arithmetic (its ray counters added per invocation). All validated (tests/common).
//!
//! One test in its own binary: it switches kernels with `ASHLAR_RT_KERNEL`, read at each render.

mod common;

use ashlar::raytrace::gpu::{AreaSampling, LightSelection, TraceOptions, Tracer};
use ashlar::scene::Scene;
use ashlar::vk::guard::Destroy;
use common::{scene, with_device};

#[test]
fn specialised_kernels_render_the_generic_kernels_picture() {
    // The generic kernel is compiled once (the tracer keeps it); each scene compiles its own.
    // (name, scene, --aa, shadow samples per area light: more than one keeps the per-light
    // sample loop that LIGHT_SAMPLES = 1 takes out, light selection, rectangles' sampling).
    let all = LightSelection::All;
    let (solid, by_area) = (AreaSampling::SolidAngle, AreaSampling::Area);
    let scenes: [(&str, Scene, &str, u32, LightSelection, AreaSampling); 11] = [
        ("built-in", Scene::builtin(), "jittered", 1, all, solid),
        ("whitted", scene(include_str!("scenes/whitted.toml")), "grid", 1, all, solid),
        ("soft", scene(include_str!("scenes/soft.toml")), "sobol", 1, all, solid),
        ("soft, 3 light samples", scene(include_str!("scenes/soft.toml")), "cmj", 3, all, solid),
        ("soft, zsobol, 2 light samples", scene(include_str!("scenes/soft.toml")), "zsobol", 2, all, solid),
        ("soft, one light", scene(include_str!("scenes/soft.toml")), "random", 2, LightSelection::One, solid),
        ("soft, by area", scene(include_str!("scenes/soft.toml")), "cmj", 1, all, by_area),
        ("dof", scene(include_str!("scenes/dof.toml")), "random", 1, all, solid),
        ("motion", scene(include_str!("scenes/motion.toml")), "poisson", 1, all, solid),
        ("shapes", scene(include_str!("scenes/procedural_shapes.toml")), "cmj", 1, all, solid),
        // Lambertian only (no k_s: the kernel without VARIANT_SPECULAR), under a rectangle light.
        ("area twin", scene(include_str!("../assets/bench/twins/area.toml")), "cmj", 1, all, solid),
    ];
    with_device(|d| {
        let tracer = Tracer::new(d).unwrap();
        for (name, s, aa, light_samples, light_selection, area_sampling) in &scenes {
            let opts = TraceOptions {
                aa: aa.parse().unwrap(),
                spp: 4,
                seed: 3,
                light_samples: *light_samples,
                light_selection: *light_selection,
                area_sampling: *area_sampling,
                ..Default::default()
            };
            let render = |kernel: Option<&str>| {
                match kernel {
                    Some(k) => std::env::set_var("ASHLAR_RT_KERNEL", k),
                    None => std::env::remove_var("ASHLAR_RT_KERNEL"),
                }
                let (img, stats) = tracer.render(d, s, 48, 36, &opts).unwrap();
                std::env::remove_var("ASHLAR_RT_KERNEL");
                (img, stats)
            };
            let (special, special_stats) = render(None);
            // The generic kernel, and the build for devices without subgroup arithmetic (its
            // ray counters added per invocation, not per subgroup).
            for kernel in ["generic", "counters"] {
                let (other, other_stats) = render(Some(kernel));
                assert_eq!(special_stats, other_stats, "{name}: ray counts of the {kernel} kernel");
                let differing = special.pixels().zip(other.pixels()).filter(|(a, b)| a != b).count();
                assert_eq!(differing, 0, "{name} ({aa}): {differing} pixels differ from the {kernel} kernel's");
            }
        }
        // SAFETY: every trace above waited for its work.
        unsafe { tracer.destroy(d) };
    });
}
