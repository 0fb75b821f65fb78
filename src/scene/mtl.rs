//! An OBJ's MTL materials as the scene's materials: one conversion that both techniques use, so
//! that a mesh drawn with its MTL looks the same rasterized and ray-traced.

use std::collections::HashMap;

use glam::Vec3;

use crate::geometry::mtl::MtlMaterial;
use crate::geometry::obj::ObjFile;
use crate::geometry::wavefront;

use super::{Material, Scene, DEFAULT_HEIGHT_SCALE};

/// The scene's materials followed by the MTL materials of its OBJ files, each file's once
/// (appended the first time an object draws it with its MTL).
pub struct MtlMaterials {
    pub materials: Vec<Material>,
    base: HashMap<String, usize>,
}

impl MtlMaterials {
    pub fn new(scene: &Scene) -> Self {
        Self { materials: scene.materials.clone(), base: HashMap::new() }
    }

    /// The index of `file`'s first MTL material (the OBJ at `path`, drawn by an object whose
    /// own material is `fallback`): what the MTL leaves out comes from the first such object's.
    pub fn base(&mut self, scene: &Scene, path: &str, file: &ObjFile, fallback: usize) -> usize {
        if let Some(&b) = self.base.get(path) {
            return b;
        }
        let b = self.materials.len();
        let name = scene.source.describe(path);
        for m in &file.materials {
            let converted = mtl_material(m, &scene.materials[fallback], &name);
            self.materials.push(converted);
        }
        self.base.insert(path.to_string(), b);
        b
    }

    /// The material of each part of `file` (an MTL mesh drawn by an object of material
    /// `fallback`): its MTL material, or `fallback` for faces without one.
    pub fn of_parts(&mut self, scene: &Scene, path: &str, file: &ObjFile, fallback: usize) -> Vec<usize> {
        let base = self.base(scene, path, file, fallback);
        file.parts.iter().map(|(id, _)| id.map_or(fallback, |i| base + i)).collect()
    }
}

/// An MTL material as the notes' Phong parameters: Ka → k_a, Kd → k_d, Ks → k_s, Ns → n, map_Kd
/// → the texture (`-clamp on`: clamped), bump → the bump map (`-bm` × the default bump scale),
/// norm → the normal map. What the MTL leaves out, and the shading and sampling, come from
/// `fallback` (the object's default material, which `--shading` also sets). The MTL reader
/// checked the numbers (finite, not negative) with their lines.
fn mtl_material(m: &MtlMaterial, fallback: &Material, obj: &str) -> Material {
    let p = &m.phong;
    let rgb = |c: Option<[f32; 3]>, d: Vec3| c.map_or(d, Vec3::from);
    let mut material = Material {
        name: format!("{obj} [{}]", wavefront::show(&m.name)),
        ka: rgb(p.ambient, fallback.ka),
        kd: rgb(p.diffuse, fallback.kd),
        ks: rgb(p.specular, fallback.ks),
        shininess: p.shininess.unwrap_or(fallback.shininess),
        ..fallback.clone()
    };
    if let Some(map) = &m.diffuse_map {
        material.texture = Some(map.path.clone());
        if map.clamp {
            material.sampler.wrap = crate::filtering::Wrap::Clamp;
        }
    }
    // A map the MTL gives replaces the fallback's; a material takes one height or normal map.
    if let Some(map) = &m.bump_map {
        material.bump = Some((map.path.clone(), DEFAULT_HEIGHT_SCALE * map.bump_multiplier));
        (material.displacement, material.normal_map) = (None, None);
    } else if let Some(map) = &m.normal_map {
        material.normal_map = Some(map.path.clone());
        (material.displacement, material.bump) = (None, None);
    }
    material
}
