//! The rasterizer's specialization constants (src/raster/specialize.rs): the data a pipeline is
//! made with puts every value at the constant_id the mesh shaders declare it at. The scene's
//! lights and the material's colours are compiled in (docs/bench.md, "Raster, fourth round"), so a
//! value at a wrong id would shade with another light's or another channel's number. Read from
//! the SPIR-V that build.rs embeds, by the constants' names.

use std::collections::HashMap;

use ashlar::gpu::frame::LightLayout;
use ashlar::raster::cull::Cull;
use ashlar::raster::specialize::{data, MaterialConstants, PipelineKey, RenderConstants, MAX_COMPILED_MATERIALS};
use ashlar::shading::{ShadingModel, Surface};

mod common;

const SCENE: &str = r#"
[camera]
eye = [0.0, 0.5, 3.0]
look = [0.0, 0.0, 0.0]
[render]
ambient = [0.05, 0.07, 0.11]
[[light]]
kind = "point"
intensity = 12.0
color = [1.0, 0.5, 0.25]
position = [-1.5, 2.5, 4.0]
[[light]]
kind = "directional"
intensity = 0.25
direction = [-1.0, -2.0, 2.0]
[[material]]
name = "m"
two_sided = true
shininess = 16.0
ambient = [0.3, 0.2, 0.1]
diffuse = [0.5, 0.4, 0.3]
specular = [0.2, 0.3, 0.4]
[[object]]
shape = "sphere"
scale = 0.9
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
        power: 16,
        cull: Cull::Back,
        mirrored: true,
        material: MaterialConstants::new(m),
    };
    let render = RenderConstants {
        show: 2,
        tess_edge_px: 8.5,
        max_level: 64.0,
        shadow_filter: 1,
        shadow_kernel: 5,
        shadow_pairs: true,
        shadow_early: false,
    };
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
        ("POWER", 16),
        ("SHADOW_FILTER", 1),
        ("SHADOW_KERNEL", 5),
        ("SHADOW_PAIRS", 1),
        ("SHADOW_EARLY", 0),
        ("MIRRORED", 1),
        ("MATERIAL_SHININESS", 16f32.to_bits()),
        ("MATERIAL_TWO_SIDED", 1),
        ("MATERIAL_COMPILED", 1),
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
    assert_eq!(expected["LIGHT0_R_Y"], 6f32.to_bits());
    assert!((f32::from_bits(expected["LIGHT1_P_X"]) + 1.0 / 3.0).abs() < 1e-6);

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

/// Nine spheres in a row under a point and a directional light, of materials m0 … m8 (a distinct
/// colour each): sphere k of `m{k mod MAX_COMPILED_MATERIALS}`, but the last of material `last`.
fn row_of_spheres(last: &str) -> String {
    let mut s = String::from(
        "[camera]\neye = [0.0, 0.0, 6.0]\nlook = [0.0, 0.0, 0.0]\nfov_y = 40.0\n[render]\nambient = [0.1, 0.1, 0.1]\n\
         [[light]]\nkind = \"point\"\nposition = [2.0, 3.0, 6.0]\nintensity = 60.0\n\
         [[light]]\nkind = \"directional\"\ndirection = [1.0, -1.0, -1.0]\nintensity = 0.4\n",
    );
    for k in 0..9 {
        let c = k as f32 / 9.0;
        s += &format!(
            "[[material]]\nname = \"m{k}\"\nambient = [{c}, 0.2, 0.5]\ndiffuse = [{c}, 0.5, 0.3]\n\
             specular = [0.3, {c}, 0.2]\nshininess = {}\n",
            8 + 4 * k
        );
    }
    for k in 0..9 {
        let material = if k == 8 { last.to_string() } else { format!("m{}", k % MAX_COMPILED_MATERIALS) };
        s += &format!(
            "[[object]]\nshape = \"sphere\"\nmaterial = \"{material}\"\ntranslate = [{}, 0.0, 0.0]\nscale = 0.4\n",
            k as f32 - 4.0
        );
    }
    s
}

#[test]
fn a_scene_of_many_materials_reads_their_colours_and_draws_the_same() {
    // As many distinct colour sets as MAX_COMPILED_MATERIALS are compiled in; one more sends
    // every draw to the uniform buffer. The keys say which.
    let view = |s: &ashlar::scene::Scene| ashlar::raster::tessellate::ViewBound::new(&s.camera, 360, 0.5);
    let keys = |toml: &str| {
        let s = common::scene(toml);
        common::with_device(|d| {
            ashlar::raster::resources::SceneData::load(&s, &view(&s), false, &mut ashlar::limits::Budget::for_device(d))
                .unwrap()
                .pipeline_keys()
        })
    };
    let (few, many) = (row_of_spheres("m0"), row_of_spheres(&format!("m{MAX_COMPILED_MATERIALS}")));
    assert!(keys(&few).iter().all(|k| k.material.colours.is_some()));
    assert!(keys(&many).iter().all(|k| k.material.colours.is_none()));
    // Both ways give the same picture of the first eight spheres (the ninth differs by design).
    let render = |toml: &str| {
        let s = common::scene(toml);
        common::with_device(|d| common::raster(d, &s, 640, 120, &Default::default()).unwrap())
    };
    let (a, b) = (render(&few), render(&many));
    // Left of the ninth sphere (x from 3.6 at z = 0): x = 3.5 seen from 6 away, fov_y 40°.
    let half_width = 6.0 * 20f64.to_radians().tan() * 640.0 / 120.0;
    let ninth = (320.0 * (1.0 + 3.5 / half_width)) as u32;
    let (mut worst, mut lit) = (0u8, 0);
    for y in 0..a.height() {
        for x in 0..ninth {
            let (p, q) = (a.get_pixel(x, y), b.get_pixel(x, y));
            worst = worst.max(p.0.iter().zip(q.0).map(|(u, v)| u.abs_diff(v)).max().unwrap());
            lit += (p.0[0] as u32 + p.0[1] as u32 + p.0[2] as u32 > 60) as u32;
        }
    }
    assert!(lit > 1000, "the spheres are in view: {lit} lit pixels");
    assert!(worst <= 1, "compiled and uniform colours differ by {worst}/255");
}
