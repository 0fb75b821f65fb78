//! The TOML scene format (documented in docs/scene-format.md), parsed and checked.
//!
//! Every error names the file, and the line and column where there is one. Its area lights'
//! radiometry, which both techniques use, is [`area_light`].

pub mod area_light;
mod file;
pub mod mtl;
mod parse;
mod range;

use glam::Vec3;

use crate::assets::Source;
use crate::error::UserError;
use crate::geometry::camera::Camera;
use crate::geometry::transform::Rotation;
use crate::limits::FileKind;

/// The world distance of height 1 of a displacement or bump map, unless a material says.
pub const DEFAULT_HEIGHT_SCALE: f32 = 0.1;
/// The most lights one frame carries (the size of the light array in `shaders/include/frame.glsl`).
pub const MAX_LIGHTS: usize = crate::abi::MAX_LIGHTS as usize;
/// The deepest ray tree the ray tracer walks (`MAX_DEPTH`, the stack of `shaders/include/raytrace/ray_tree.glsl`).
pub const MAX_TRACE_DEPTH: u32 = crate::abi::MAX_DEPTH as u32;

#[derive(Clone, Debug, PartialEq)]
pub enum LightType {
    /// `direction`: the way the light travels (from the light into the scene), unit length.
    Directional { direction: Vec3 },
    /// Intensity falls off with the inverse square of the distance.
    Point { position: Vec3 },
    /// An emitter of finite extent centred at `position`: a Lambertian emitter of radiance
    /// `radiance / area` ([`crate::area_light`]), sampled over its area by the ray tracer (soft
    /// shadows).
    Area { position: Vec3, shape: AreaShape },
}

/// The extent of an area light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AreaShape {
    /// The parallelogram `position + s·u + t·v`, s, t in [−1, 1] (u, v: half-edges).
    Rectangle {
        u: Vec3,
        v: Vec3,
    },
    /// Radius `radius` in the plane through `position` with unit normal `normal`.
    Disc {
        normal: Vec3,
        radius: f32,
    },
    Sphere {
        radius: f32,
    },
}

/// Two unit vectors completing `n` (unit) to an orthonormal basis (Duff et al., "Building an
/// Orthonormal Basis, Revisited", JCGT 6(1), 2017).
pub fn basis(n: Vec3) -> (Vec3, Vec3) {
    let sign = 1f32.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x), Vec3::new(b, sign + n.y * n.y * a, -n.y))
}

#[derive(Clone, Debug, PartialEq)]
pub struct Light {
    pub ty: LightType,
    /// Linear RGB colour × intensity: I_i for a directional light, I_i·d² for a point light.
    pub radiance: Vec3,
    /// The rasterizer renders a shadow map for it (`shadows`; src/shadow/). The ray tracer
    /// always casts shadow rays.
    pub shadows: bool,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub name: String,
    pub ka: Vec3,
    pub kd: Vec3,
    pub ks: Vec3,
    pub shininess: f32,
    /// Relative to the scene's asset source.
    pub texture: Option<String>,
    pub uv_scale: [f32; 2],
    /// The rasterizer's atlas sub-rectangle (u0, v0, u1, v1); [0, 0, 1, 1] is the whole texture.
    pub uv_rect: [f32; 4],
    pub two_sided: bool,
    pub shading: crate::shading::ShadingModel,
    pub sampler: crate::filtering::SamplerDesc,
    /// Ray tracing: k_r, k_t and the index of refraction.
    pub reflectivity: f32,
    pub transparency: f32,
    pub ior: f32,
    /// Height texture (relative to the scene's source) and the world distance of height 1.
    pub displacement: Option<(String, f32)>,
    /// Bump map (relative to the scene's source) and the world height of height 1.
    pub bump: Option<(String, f32)>,
    /// Tangent-space normal map (relative to the scene's source).
    pub normal_map: Option<String>,
}

/// `[render] environment`: where the rasterizer's environment cube map comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum Environment {
    /// One equirectangular (latitude-longitude) image, converted to six faces on the CPU.
    Equirect(String),
    /// Six square faces of one size, in the order +X, −X, +Y, −Y, +Z, −Z.
    Faces([String; 6]),
}

impl Environment {
    pub fn files(&self) -> Vec<&str> {
        match self {
            Environment::Equirect(p) => vec![p.as_str()],
            Environment::Faces(f) => f.iter().map(String::as_str).collect(),
        }
    }
}

impl Material {
    /// Samples the environment cube map (reflects or refracts it) in the rasterizer.
    pub fn uses_environment(&self) -> bool {
        self.reflectivity > 0.0 || self.transparency > 0.0
    }

    /// The data texture of binding 2 of the material set, if any: the height map of
    /// displacement or bump mapping, or the normal map.
    pub fn height_map(&self) -> Option<&str> {
        self.displacement.as_ref().or(self.bump.as_ref()).map(|(p, _)| p.as_str()).or(self.normal_map.as_deref())
    }
}

#[derive(Clone, Debug, PartialEq)]
/// Every shape is given in its own object space; the object's transform places it. The ray
/// tracer intersects the analytic ones exactly (in object space); the rasterizer tessellates them.
pub enum Shape {
    /// A triangle mesh from an OBJ file.
    Mesh { path: String },
    /// Radius 1 at the origin.
    Sphere,
    /// The square [−1, 1]² in the xz-plane, normal +y.
    Plane,
    /// [−1, 1]³.
    Cube,
    /// The unit disc in the xz-plane, centre at the origin, normal +y.
    Disc,
    /// Radius 1 about the y axis, from y = −1 to y = 1.
    Cylinder { caps: bool },
    /// Apex at y = 1, base of radius 1 at y = −1, about the y axis.
    Cone { caps: bool },
    /// About the y axis, centre at the origin: (x²+y²+z²+R²−r²)² = 4R²(x²+z²).
    Torus { major: f32, minor: f32 },
    /// A planar polygon (three or more corners); its normal follows the right-hand rule.
    Polygon { vertices: Vec<Vec3> },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    pub shape: Shape,
    pub material: usize,
    pub translate: Vec3,
    pub rotate: Rotation,
    pub scale: Vec3,
    /// A mesh object without `material`: the rasterizer uses its OBJ's MTL materials, if any.
    pub use_mtl: bool,
    /// Ray tracing: the object is at `translate + velocity·t` at shutter time t.
    pub velocity: Vec3,
}

#[derive(Clone, Debug)]
pub struct Scene {
    /// Where the scene came from, for messages.
    pub origin: String,
    pub source: Source,
    pub camera: Camera,
    pub width: u32,
    pub height: u32,
    pub background: Vec3,
    pub ambient: Vec3,
    /// Ray tracing: the thin-lens camera and the shutter.
    pub lens: Lens,
    /// Ray tracing: the most levels of the ray tree.
    pub max_depth: u32,
    /// Draw the environment cube map (by default the procedural sky) where no surface is.
    pub sky: bool,
    /// The environment cube map's files; None: the procedural sky.
    pub environment: Option<Environment>,
    pub lights: Vec<Light>,
    pub materials: Vec<Material>,
    pub objects: Vec<Object>,
}

/// Ray tracing's camera model beyond the pinhole: a thin lens (Cook, Porter & Carpenter,
/// "Distributed Ray Tracing", SIGGRAPH 1984) and a shutter interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lens {
    /// Lens diameter; 0 is a pinhole.
    pub aperture: f32,
    /// Distance along the view direction of the plane in focus.
    pub focus_distance: f32,
    /// Shutter open and close times.
    pub shutter: [f32; 2],
}

pub use crate::geometry::triangulate::polygon_normal;

/// The built-in scene: `assets/scenes/default.toml`, with its assets embedded in the binary.
pub const DEFAULT_SCENE: &str = include_str!("../../assets/scenes/default.toml");

impl Scene {
    /// Every file the scene refers to (meshes, textures, height maps), each once.
    pub fn referenced_files(&self) -> Vec<&str> {
        let mut files: Vec<&str> = Vec::new();
        let mut seen = std::collections::HashSet::new();
        let meshes = self.objects.iter().filter_map(|o| match &o.shape {
            Shape::Mesh { path } => Some(path.as_str()),
            _ => None,
        });
        let maps = self.materials.iter().flat_map(|m| {
            [
                m.texture.as_deref(),
                m.displacement.as_ref().map(|d| d.0.as_str()),
                m.bump.as_ref().map(|b| b.0.as_str()),
                m.normal_map.as_deref(),
            ]
        });
        let environment = self.environment.iter().flat_map(|e| e.files());
        for f in meshes.chain(maps.flatten()).chain(environment) {
            if seen.insert(f) {
                files.push(f);
            }
        }
        files
    }

    /// Fails, naming the file, if any referenced file cannot be read: so that a scene is
    /// refused the same way whichever method renders it (each reads only what it uses).
    pub fn check_files(&self) -> Result<(), UserError> {
        let meshes: std::collections::HashSet<&str> = self
            .objects
            .iter()
            .filter_map(|o| match &o.shape {
                Shape::Mesh { path } => Some(path.as_str()),
                _ => None,
            })
            .collect();
        for f in self.referenced_files() {
            let kind = if meshes.contains(f) { FileKind::Mesh } else { FileKind::Image };
            self.source.read(f, kind)?;
        }
        Ok(())
    }
}
