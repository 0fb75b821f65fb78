//! The rasterizer's specialization constants (src/raster/specialize.rs): the data a pipeline is
//! made with puts every value at the constant_id the mesh shaders declare it at. The scene's
//! lights and the material's colours are compiled in (docs/bench.md, "Raster, fourth round"), so a
//! value at a wrong id would shade with another light's or another channel's number. Read from
//! the SPIR-V that build.rs embeds, by the constants' names.

use std::collections::HashMap;

use ashlar::gpu::frame::LightLayout;
use ashlar::raster::cull::Cull;
use ashlar::raster::specialize::{data, MaterialConstants, PipelineKey, RenderConstants};
use ashlar::shading::{ShadingModel, Surface};

mod common;

const SCENE: &str = r#"
[camera]
eye = [0.0, 0.0, 2.6]
look = [0.0, 0.0, 0.0]
[render]
ambient = [0.05, 0.07, 0.11]
[[light]]
kind = "point"
position = [2.0, 3.0, 3.0]
color = [1.0, 0.5, 0.25]
intensity = 22.0
[[light]]
kind = "directional"
direction = [1.0, -1.0, -1.0]
intensity = 0.5
[[material]]
name = "m"
ambient = [0.8, 0.3, 0.2]
diffuse = [0.64, 0.24, 0.16]
specular = [0.4, 0.15, 0.1]
shininess = 32.0
two_sided = true
[[object]]
shape = "sphere"
material = "m"
"#;

#[test]
fn every_constant_the_mesh_shaders_declare_gets_its_value() {
    let scene = common::scene(SCENE);
    let lights = LightLayout::of(&scene, 0b10);
    let m = &scene.materials[0];
    let key = PipelineKey {
        shading: ShadingModel::BlinnPhong,
        displaced: false,
        environment: false,
        textured: true,
        surface: Surface::Bump,
        power: 32,
        cull: Cull::Back,
        mirrored: true,
        material: MaterialConstants::new(m),
    };
    let render = RenderConstants { show: 2, tess_edge_px: 8.5, max_level: 64.0, shadow_filter: 1, shadow_kernel: 5 };
    let values = data(&key, &lights, &render);

    let mut expected: HashMap<String, u32> = [
        ("SHADING", ShadingModel::BlinnPhong.spec_constant()),
        ("SHOW", 2),
        ("TESS_EDGE_PX", 8.5f32.to_bits()),
        ("TESS_MAX_LEVEL", 64f32.to_bits()),
        ("TEXTURED", 1),
        ("SURFACE", Surface::Bump.spec_constant()),
        ("LIGHT_COUNT", 2),
        ("LIGHT_POINTS", 0b01),
        ("LIGHT_EMITTERS", 0),
        ("LIGHT_SHADOWED", 0b10),
        ("POWER", 32),
        ("SHADOW_FILTER", 1),
        ("SHADOW_KERNEL", 5),
        ("MIRRORED", 1),
        ("MATERIAL_SHININESS", 32f32.to_bits()),
        ("MATERIAL_TWO_SIDED", 1),
    ]
    .into_iter()
    .map(|(n, v)| (n.to_string(), v))
    .collect();
    let axes = ["X", "Y", "Z"];
    for (i, light) in lights.values.iter().enumerate() {
        for (k, field) in ["P", "R", "E"].iter().enumerate() {
            for (c, axis) in axes.iter().enumerate() {
                expected.insert(format!("LIGHT{i}_{field}_{axis}"), light[3 * k + c].to_bits());
            }
        }
    }
    for (name, v) in
        [("SCENE_AMBIENT", scene.ambient), ("MATERIAL_KA", m.ka), ("MATERIAL_KD", m.kd), ("MATERIAL_KS", m.ks)]
    {
        for (c, axis) in axes.iter().enumerate() {
            expected.insert(format!("{name}_{axis}"), v[c].to_bits());
        }
    }
    // The values themselves, so that the test is not comparing zeros: the point light's colour
    // times intensity and the directional light's unit direction.
    assert_eq!(expected["LIGHT0_R_Y"], 11f32.to_bits());
    assert!((f32::from_bits(expected["LIGHT1_P_X"]) - 3f32.sqrt().recip()).abs() < 1e-6);

    let stages = [
        ("mesh.vert", ashlar::shaders::RASTER_MESH_VERT),
        ("mesh.tesc", ashlar::shaders::RASTER_MESH_TESC),
        ("mesh.tese", ashlar::shaders::RASTER_MESH_TESE),
        ("mesh.frag", ashlar::shaders::RASTER_MESH_FRAG),
        ("mesh_env.frag", ashlar::shaders::RASTER_MESH_ENV_FRAG),
    ];
    let mut declared = HashMap::new();
    for (stage, spirv) in stages {
        for (name, id) in common::spirv::spec_ids(spirv) {
            let want =
                expected.get(&name).unwrap_or_else(|| panic!("{stage} declares {name}, which the test does not know"));
            assert!((id as usize) < values.len(), "{stage}: {name} at constant_id {id}, past the data");
            assert_eq!(values[id as usize], *want, "{stage}: {name} at constant_id {id}");
            assert_eq!(*declared.entry(name.clone()).or_insert(id), id, "{name} has two ids");
        }
    }
    // The fragment stage reads every light, the ambient light and the material.
    let missing: Vec<_> = expected.keys().filter(|n| !declared.contains_key(*n)).collect();
    assert!(missing.is_empty(), "no mesh stage declares {missing:?}");
}
