//! In-process fuzzing on stable Rust (`cargo fuzz` needs nightly): proptest strategies that
//! generate *structured* hostile input for the scene parser, the OBJ/MTL loader and the image
//! decoder, and the check each case must pass: no panic, and a refusal is a one-line
//! [`UserError`] that names the file. `tests/fuzz.rs` runs a short round in the suite;
//! `examples/fuzz.rs` runs a long one on demand and reports its figures.
//!
//! The strategies, by input: [`values`] (numbers and TOML values), [`scene_toml`] (scene
//! documents), [`mesh_text`] (OBJ and MTL), [`image`] (image bytes). This file holds the cases
//! and the check.
#![allow(dead_code)]

pub mod image;
mod mesh_text;
mod scene_toml;
mod values;

use std::path::{Path, PathBuf};

use ashlar::error::UserError;
use ashlar::limits::{Budget, ImageUse, TextureBudget};
use proptest::prelude::*;

use image::{encoded_image, image_bytes};
use mesh_text::{mtl_text, obj_text};
use scene_toml::{scene_toml, Mode};

#[derive(Clone, Debug)]
pub enum Case {
    /// A scene and the files it may name (`m.obj`, `m.mtl`, `t.png`), loaded as the rasterizer
    /// loads it, with `max_error` px and a small triangle budget.
    Scene { toml: String, obj: Vec<u8>, mtl: Vec<u8>, png: Vec<u8>, max_error: f32 },
    /// An OBJ and its MTL, loaded with its materials, and the ray tracer's BVH built over it.
    Obj { obj: Vec<u8>, mtl: Vec<u8> },
    /// Image bytes decoded as a texture, a cube face or an equirectangular environment.
    Image { bytes: Vec<u8>, usage: ImageUse },
}

/// A scene case: half clean (a document of the right types, a good OBJ, MTL and PNG), half hostile.
pub fn scene_case() -> BoxedStrategy<Case> {
    let max_error = prop_oneof![4 => Just(0.5f32), 1 => prop::sample::select(vec![1e-9f32, 1e-3, 10.0, 1e30])];
    let clean = (
        scene_toml(Mode::Clean),
        prop_oneof![3 => Just(GOOD_OBJ.as_bytes().to_vec()), 1 => obj_text()],
        Just(GOOD_MTL.as_bytes().to_vec()),
        encoded_image(),
    );
    let hostile = (scene_toml(Mode::Hostile), obj_text(), mtl_text(), image_bytes());
    (prop_oneof![clean, hostile], max_error)
        .prop_map(|((toml, obj, mtl, png), max_error)| Case::Scene { toml, obj, mtl, png, max_error })
        .boxed()
}

/// A unit quad with UVs and normals in two MTL materials (one textured).
const GOOD_OBJ: &str =
    "mtllib m.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n\
    usemtl a\nf 1/1/1 2/2/1 3/3/1\nusemtl b\nf 1/1/1 3/3/1 4/4/1\n";
const GOOD_MTL: &str = "newmtl a\nKd 0.8 0.2 0.2\nnewmtl b\nKd 0.2 0.8 0.2\nmap_Kd t.png\n";

pub fn obj_case() -> BoxedStrategy<Case> {
    (obj_text(), mtl_text()).prop_map(|(obj, mtl)| Case::Obj { obj, mtl }).boxed()
}

pub fn image_case() -> BoxedStrategy<Case> {
    let usage = prop::sample::select(vec![ImageUse::Texture, ImageUse::CubeFace, ImageUse::Equirect]);
    (image_bytes(), usage).prop_map(|(bytes, usage)| Case::Image { bytes, usage }).boxed()
}

/// The texture limits of the runs: lavapipe's image dimensions, and a budget small enough that
/// a case cannot make the fuzzer itself hold gigabytes.
pub const FUZZ_TEXTURE_BYTES: u64 = 64 << 20;
/// A triangle budget that keeps every case's tessellation quick.
pub const FUZZ_TRIANGLES: u64 = 200_000;

fn budget() -> Budget {
    Budget { textures: TextureBudget::new(16384, 16384, FUZZ_TEXTURE_BYTES), triangles: FUZZ_TRIANGLES }
}

/// What a case came to (a refusal with its message).
#[derive(Debug, PartialEq, Eq)]
pub enum Outcome {
    Accepted,
    Refused(String),
}

/// Runs `case` with its files in `dir`. `Err` when a refusal breaks the rules: more than one
/// line, or a message that does not name the file.
pub fn run_case(case: &Case, dir: &Path) -> Result<Outcome, String> {
    let named = |e: UserError, file: &str| {
        let m = e.to_string();
        if m.is_empty() || m.contains('\n') {
            Err(format!("refusal is not one line: {m:?}"))
        } else if m.trim_end().ends_with(':') {
            Err(format!("refusal names the place but says nothing: {m:?}"))
        } else if !m.contains(file) {
            Err(format!("refusal does not name {file:?}: {m:?}"))
        } else {
            Ok(Outcome::Refused(m))
        }
    };
    let dir_name = dir.display().to_string();
    match case {
        Case::Scene { toml, obj, mtl, png, max_error } => {
            write(dir, &[("scene.toml", toml.as_bytes()), ("m.obj", obj), ("m.mtl", mtl), ("t.png", png)]);
            let loaded = ashlar::scene::Scene::load(&dir.join("scene.toml")).and_then(|scene| {
                let height = scene.height.min(4096);
                let view = ashlar::raster::tessellate::ViewBound::new(&scene.camera, height, *max_error);
                let mut budget = budget();
                // With the levels of detail: the window's load, the one that makes the most.
                ashlar::raster::resources::SceneData::load(&scene, &view, true, &mut budget)?;
                scene.check_files()?;
                if scene.sky || scene.environment.is_some() {
                    ashlar::raster::sky::environment_faces(&scene, &mut budget.textures)?;
                }
                Ok(())
            });
            match loaded {
                Ok(()) => Ok(Outcome::Accepted),
                Err(e) => named(e, &dir_name),
            }
        }
        Case::Obj { obj, mtl } => {
            write(dir, &[("m.obj", obj), ("m.mtl", mtl), ("t.png", b"")]);
            let source = ashlar::assets::Source::Dir(dir.to_path_buf());
            match ashlar::geometry::obj::load_obj_parts(&source, "m.obj", true) {
                Ok(file) => {
                    let mesh = file.merged();
                    check_mesh(&mesh)?;
                    let v = |i: u32| glam::DVec3::from(glam::Vec3::from(mesh.vertices[i as usize].position));
                    let tris: Vec<_> = mesh
                        .indices
                        .chunks_exact(3)
                        .enumerate()
                        .map(|(k, t)| {
                            ashlar::raytrace::cpu::triangle::Triangle::new(v(t[0]), v(t[1]), v(t[2]), k as u32)
                        })
                        .collect();
                    ashlar::raytrace::cpu::bvh::Bvh::build(&tris);
                    Ok(Outcome::Accepted)
                }
                Err(e) => named(e, &dir_name),
            }
        }
        Case::Image { bytes, usage } => {
            let mut budget = TextureBudget::new(16384, 16384, FUZZ_TEXTURE_BYTES);
            match ashlar::gpu::texture::decode(bytes, "fuzz-image.png", &mut budget, *usage) {
                Ok(img) => {
                    let spent = budget.total - budget.left;
                    if spent != img.width() as u64 * img.height() as u64 * 4 {
                        return Err(format!("charged {spent} bytes for a {}×{} image", img.width(), img.height()));
                    }
                    Ok(Outcome::Accepted)
                }
                Err(e) => named(e, "fuzz-image.png"),
            }
        }
    }
}

/// What an accepted mesh promises the renderers: indices in range, whole triangles, finite
/// positions, and unit-length-able normals (a zero one was replaced by the face normal) except
/// on triangles of no area.
fn check_mesh(mesh: &ashlar::geometry::mesh::MeshData) -> Result<(), String> {
    if !mesh.indices.len().is_multiple_of(3) {
        return Err(format!("{} indices is not whole triangles", mesh.indices.len()));
    }
    if let Some(i) = mesh.indices.iter().find(|&&i| i as usize >= mesh.vertices.len()) {
        return Err(format!("index {i} of {} vertices", mesh.vertices.len()));
    }
    for t in mesh.indices.chunks_exact(3) {
        let p = |i: u32| glam::Vec3::from(mesh.vertices[i as usize].position);
        if !(p(t[0]).is_finite() && p(t[1]).is_finite() && p(t[2]).is_finite()) {
            return Err("a non-finite position was accepted".into());
        }
        let area = (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0]));
        let has_area = area.try_normalize().is_some();
        for &i in t {
            let n = glam::Vec3::from(mesh.vertices[i as usize].normal);
            if has_area && n.try_normalize().is_none() {
                return Err(format!("vertex {i} of a triangle with area has the normal {n}"));
            }
        }
    }
    Ok(())
}

fn write(dir: &Path, files: &[(&str, &[u8])]) {
    for (name, bytes) in files {
        std::fs::write(dir.join(name), bytes).expect("writing a fuzz case");
    }
}

/// A fresh scratch directory for one runner.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ashlar-fuzz-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a scratch directory");
    dir
}

/// The peak resident set of this process, in KiB (VmHWM).
pub fn peak_rss_kib() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines().find_map(|l| {
                l.strip_prefix("VmHWM:").map(|v| v.trim().trim_end_matches("kB").trim().parse().unwrap_or(0))
            })
        })
        .unwrap_or(0)
}
