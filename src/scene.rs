//! The TOML scene format (documented in docs/scene-format.md), parsed and checked.
//!
//! Every error names the file, and the line and column where there is one.

use std::path::{Path, PathBuf};

use glam::{DVec3, Vec3};
use serde::Deserialize;
use toml::Spanned;

use crate::assets::Source;
use crate::camera::Camera;
use crate::error::UserError;
use crate::limits::FileKind;
use crate::transform::Rotation;

mod range;

/// The most lights one frame carries (the size of the light array in `shaders/include/frame.glsl`).
pub const MAX_LIGHTS: usize = 8;
/// The deepest ray tree the ray tracer walks (`MAX_DEPTH` in `shaders/raytrace/trace.comp`).
pub const MAX_TRACE_DEPTH: u32 = 16;

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct File {
    camera: CameraDef,
    #[serde(default)]
    render: RenderDef,
    #[serde(default, rename = "light")]
    lights: Vec<Spanned<LightDef>>,
    #[serde(default, rename = "material")]
    materials: Vec<Spanned<MaterialDef>>,
    #[serde(default, rename = "object")]
    objects: Vec<Spanned<ObjectDef>>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct CameraDef {
    eye: [f64; 3],
    look: [f64; 3],
    #[serde(default = "default_up")]
    up: [f64; 3],
    #[serde(default = "default_fov")]
    fov_y: f64,
    #[serde(default = "default_near")]
    near: f64,
    /// The far plane of the standard-Z projection (`--reverse-z off`); reverse-Z needs none.
    #[serde(default = "default_far")]
    far: f64,
    /// Ray tracing, thin lens: the diameter of the lens (0: a pinhole, everything sharp).
    #[serde(default)]
    aperture: f32,
    /// Ray tracing, thin lens: the distance along the view direction that is in focus
    /// (default: |look − eye|).
    focus_distance: Option<f32>,
    /// Ray tracing, motion blur: the shutter interval [open, close], in the units of `velocity`.
    #[serde(default)]
    shutter: [f32; 2],
}
fn default_far() -> f64 {
    1000.0
}
fn default_up() -> [f64; 3] {
    [0.0, 1.0, 0.0]
}
fn default_fov() -> f64 {
    45.0
}
fn default_near() -> f64 {
    0.1
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct RenderDef {
    #[serde(default = "default_width")]
    width: u32,
    #[serde(default = "default_height")]
    height: u32,
    #[serde(default)]
    background: [f32; 3],
    #[serde(default = "default_ambient")]
    ambient: [f32; 3],
    /// Ray tracing: the most bounces of a ray tree (camera ray = depth 1).
    #[serde(default = "default_max_depth")]
    max_depth: u32,
    /// The rasterizer draws its procedural sky cube map behind the scene (src/sky.rs).
    #[serde(default)]
    sky: bool,
    /// The rasterizer's environment cube map from files: an equirectangular image or six faces.
    environment: Option<EnvironmentDef>,
}

#[derive(Deserialize, Debug)]
#[serde(untagged)]
enum EnvironmentDef {
    Equirect(String),
    Faces(Vec<String>),
}
fn default_max_depth() -> u32 {
    5
}
fn default_width() -> u32 {
    640
}
fn default_height() -> u32 {
    480
}
fn default_ambient() -> [f32; 3] {
    [0.1, 0.1, 0.1]
}
impl Default for RenderDef {
    fn default() -> Self {
        Self {
            width: default_width(),
            height: default_height(),
            background: [0.0; 3],
            ambient: default_ambient(),
            max_depth: default_max_depth(),
            sky: false,
            environment: None,
        }
    }
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields, rename_all = "lowercase")]
enum LightKind {
    Directional,
    Point,
    /// Ray tracing: an emitting rectangle, disc or sphere (`shape`); the rasterizer lights with
    /// a point light at its centre.
    Area,
}

#[derive(Deserialize, Debug, Clone, Copy)]
#[serde(deny_unknown_fields, rename_all = "lowercase")]
enum AreaShapeDef {
    Rectangle,
    Disc,
    Sphere,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct LightDef {
    kind: LightKind,
    direction: Option<[f32; 3]>,
    position: Option<[f32; 3]>,
    color: Option<[f32; 3]>,
    /// Kelvin: the colour of a black body at this temperature, at unit luminance.
    temperature: Option<f64>,
    #[serde(default = "one")]
    intensity: f32,
    /// Area lights: which emitter.
    shape: Option<AreaShapeDef>,
    /// Area rectangle: full width and height.
    size: Option<[f32; 2]>,
    /// Area disc and sphere: the radius.
    radius: Option<f32>,
    /// Area rectangle and disc: the way the emitter faces (default straight down).
    normal: Option<[f32; 3]>,
}
fn one() -> f32 {
    1.0
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct MaterialDef {
    name: String,
    #[serde(default = "default_ka")]
    ambient: [f32; 3],
    #[serde(default = "default_kd")]
    diffuse: [f32; 3],
    #[serde(default = "default_ks")]
    specular: [f32; 3],
    #[serde(default = "default_shininess")]
    shininess: f32,
    texture: Option<String>,
    #[serde(default = "default_uv_scale")]
    uv_scale: [f32; 2],
    /// A texture atlas's sub-rectangle [u0, v0, u1, v1] that the mesh's [0, 1]² UVs map to.
    #[serde(default = "default_uv_rect")]
    uv_rect: [f32; 4],
    #[serde(default)]
    two_sided: bool,
    /// The rasterizer's shading model (src/shading.rs).
    #[serde(default)]
    shading: crate::shading::ShadingModel,
    /// Texture sampling (src/sampler.rs).
    #[serde(default)]
    filter: crate::sampler::Filter,
    anisotropy: Option<f32>,
    #[serde(default = "yes")]
    mipmaps: bool,
    #[serde(default)]
    wrap: crate::sampler::Wrap,
    /// Ray tracing: the fraction of light mirrored, k_r.
    #[serde(default)]
    reflectivity: f32,
    /// Ray tracing: the fraction of light transmitted, k_t.
    #[serde(default)]
    transparency: f32,
    /// Ray tracing: the index of refraction (relative to the surrounding medium).
    #[serde(default = "default_ior")]
    ior: f32,
    /// A height texture that displaces the surface along its normal (tessellation shaders).
    displacement: Option<String>,
    #[serde(default = "default_displacement_scale")]
    displacement_scale: f32,
    /// A height texture that only bends the shading normal (bump mapping).
    bump: Option<String>,
    #[serde(default = "default_displacement_scale")]
    bump_scale: f32,
    /// A tangent-space normal map (RGB), with MikkTSpace tangents.
    normal_map: Option<String>,
}
fn default_displacement_scale() -> f32 {
    0.1
}
fn default_ior() -> f32 {
    1.0
}
fn yes() -> bool {
    true
}
fn default_ka() -> [f32; 3] {
    [1.0, 1.0, 1.0]
}
fn default_kd() -> [f32; 3] {
    [0.8, 0.8, 0.8]
}
fn default_ks() -> [f32; 3] {
    [0.0, 0.0, 0.0]
}
fn default_shininess() -> f32 {
    32.0
}
fn default_uv_rect() -> [f32; 4] {
    [0.0, 0.0, 1.0, 1.0]
}
fn default_uv_scale() -> [f32; 2] {
    [1.0, 1.0]
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields, rename_all = "lowercase")]
enum ShapeKind {
    Mesh,
    Sphere,
    Plane,
    Cube,
    Disc,
    Cylinder,
    Cone,
    Torus,
    Polygon,
    Triangle,
}

#[derive(Deserialize, Debug)]
#[serde(untagged, expecting = "`{ axis = [x, y, z], angle = degrees }` or Euler degrees `[rx, ry, rz]`")]
enum RotateDef {
    AxisAngle { axis: [f32; 3], angle: f32 },
    Euler([f32; 3]),
}

#[derive(Deserialize, Debug)]
#[serde(untagged, expecting = "a number or `[sx, sy, sz]`")]
enum ScaleDef {
    Uniform(f32),
    PerAxis([f32; 3]),
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct ObjectDef {
    shape: ShapeKind,
    path: Option<String>,
    /// Cylinder and cone: whether the ends are closed.
    caps: Option<bool>,
    /// Torus: the distance from the centre to the middle of the tube (R).
    major_radius: Option<f32>,
    /// Torus: the radius of the tube (r).
    minor_radius: Option<f32>,
    /// Polygon and triangle: the corners, in order (counter-clockwise seen from the front).
    vertices: Option<Vec<[f32; 3]>>,
    material: Option<String>,
    #[serde(default)]
    translate: [f32; 3],
    rotate: Option<RotateDef>,
    scale: Option<ScaleDef>,
    /// Ray tracing, motion blur: world units per unit of shutter time.
    #[serde(default)]
    velocity: [f32; 3],
}

// ---- The checked scene, as the renderer uses it ----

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
    Rectangle { u: Vec3, v: Vec3 },
    /// Radius `radius` in the plane through `position` with unit normal `normal`.
    Disc { normal: Vec3, radius: f32 },
    Sphere { radius: f32 },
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
    pub sampler: crate::sampler::SamplerDesc,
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

/// Newell's normal of a polygon: robust for any planar polygon, its length twice the area.
pub fn polygon_normal(vertices: &[Vec3]) -> Vec3 {
    let mut n = Vec3::ZERO;
    for (i, a) in vertices.iter().enumerate() {
        let b = vertices[(i + 1) % vertices.len()];
        n += Vec3::new((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    n
}

/// The built-in scene: `assets/scenes/default.toml`, with its assets embedded in the binary.
pub const DEFAULT_SCENE: &str = include_str!("../assets/scenes/default.toml");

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
            [m.texture.as_deref(), m.displacement.as_ref().map(|d| d.0.as_str()), m.bump.as_ref().map(|b| b.0.as_str()), m.normal_map.as_deref()]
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
        let meshes: std::collections::HashSet<&str> = self.objects.iter().filter_map(|o| match &o.shape {
            Shape::Mesh { path } => Some(path.as_str()),
            _ => None,
        }).collect();
        for f in self.referenced_files() {
            let kind = if meshes.contains(f) { FileKind::Mesh } else { FileKind::Image };
            self.source.read(f, kind)?;
        }
        Ok(())
    }
}

fn finite<T: Copy + Into<f64>>(values: &[T]) -> bool {
    values.iter().all(|&x| x.into().is_finite())
}

/// Line and column (1-based) of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rfind('\n').map_or(before.len(), |nl| before.len() - nl - 1) + 1;
    (line, col)
}

impl Scene {
    pub fn load(path: &Path) -> Result<Self, UserError> {
        let bytes = crate::limits::read_file(path, FileKind::Scene)?;
        let text = String::from_utf8(bytes).map_err(|e| UserError::file(path, format!("cannot read scene: not UTF-8 text ({e})")))?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_else(|| PathBuf::from("."));
        Self::parse(&text, &path.display().to_string(), Source::Dir(dir))
    }

    pub fn builtin() -> Self {
        Self::parse(DEFAULT_SCENE, "(built-in default scene)", Source::Embedded).expect("the built-in scene is valid")
    }

    pub fn parse(text: &str, origin: &str, source: Source) -> Result<Self, UserError> {
        let at = |offset: usize, msg: String| {
            let (line, col) = line_col(text, offset);
            UserError::Message(format!("{origin}:{line}:{col}: {msg}"))
        };
        let file: File = toml::from_str(text).map_err(|e| match e.span() {
            // toml leaves the message empty where a value is missing (`key =` at the end).
            Some(span) if e.message().trim().is_empty() => at(span.start, "invalid TOML: a value is missing here".into()),
            // One line: toml's messages can span several.
            Some(span) => at(span.start, e.message().trim().replace('\n', "; ")),
            None => UserError::Message(format!("{origin}: {}", e.message())),
        })?;
        if let Some(bad) = range::first_out_of_range(text) {
            return Err(at(bad.span.start, format!(
                "`{}` = {:e} is out of range: scene numbers are 32-bit floats, at most ±{:e}",
                bad.key, bad.value, f32::MAX
            )));
        }

        let c = &file.camera;
        let camera = Camera {
            eye: DVec3::from(c.eye),
            look: DVec3::from(c.look),
            up: DVec3::from(c.up),
            fov_y: c.fov_y,
            near: c.near,
            far: c.far,
        };
        let cam_err = |m: &str| UserError::Message(format!("{origin}: [camera] {m}"));
        // TOML has `nan` and `inf`; no number in a scene may be either.
        if !finite(&[c.eye, c.look, c.up].concat()) || !c.fov_y.is_finite() || !c.near.is_finite() || !c.far.is_finite() {
            return Err(cam_err("every number must be finite"));
        }
        if !(camera.fov_y > 0.0 && camera.fov_y < 180.0) {
            return Err(cam_err("fov_y must be between 0 and 180 degrees"));
        }
        if !(camera.near > 0.0) {
            return Err(cam_err("near must be positive"));
        }
        if !(camera.far > camera.near && camera.far.is_finite()) {
            return Err(cam_err("far must be finite and beyond near"));
        }
        let view_dir = camera.look - camera.eye;
        // A zero `up` normalises to NaN, which no comparison catches.
        if !(camera.up.length() > 1e-9) {
            return Err(cam_err("up must not be zero"));
        }
        if view_dir.length() < 1e-9 || view_dir.normalize().cross(camera.up.normalize()).length() < 1e-6 {
            return Err(cam_err("eye and look must differ, and up must not be parallel to look − eye"));
        }
        let focus_distance = c.focus_distance.unwrap_or(view_dir.length() as f32);
        if !(c.aperture >= 0.0 && c.aperture.is_finite()) || !(focus_distance > 0.0 && focus_distance.is_finite()) {
            return Err(cam_err("aperture must be ≥ 0 and focus_distance > 0"));
        }
        if !(c.shutter[0] <= c.shutter[1]) {
            return Err(cam_err("shutter must be [open, close] with open ≤ close"));
        }
        let lens = Lens { aperture: c.aperture, focus_distance, shutter: c.shutter };
        let r = &file.render;
        if !finite(&[r.background, r.ambient].concat()) || r.background.iter().chain(&r.ambient).any(|&x| x < 0.0) {
            return Err(UserError::Message(format!("{origin}: [render] background and ambient must be finite and not negative")));
        }
        if r.width == 0 || r.height == 0 || r.width > 16384 || r.height > 16384 {
            return Err(UserError::Message(format!("{origin}: [render] width and height must be 1..=16384")));
        }
        let environment = match &r.environment {
            None => None,
            Some(EnvironmentDef::Equirect(p)) => Some(Environment::Equirect(p.clone())),
            Some(EnvironmentDef::Faces(f)) => Some(Environment::Faces(f.clone().try_into().map_err(|f: Vec<String>| {
                UserError::Message(format!(
                    "{origin}: [render] environment takes one equirectangular image or six faces (+X, −X, +Y, −Y, +Z, −Z), not {}",
                    f.len()
                ))
            })?)),
        };
        if r.max_depth == 0 || r.max_depth > MAX_TRACE_DEPTH {
            return Err(UserError::Message(format!("{origin}: [render] max_depth must be 1..={MAX_TRACE_DEPTH}")));
        }

        if file.lights.len() > MAX_LIGHTS {
            let span = file.lights[MAX_LIGHTS].span();
            return Err(at(span.start, format!("at most {MAX_LIGHTS} lights are supported")));
        }
        let mut lights = Vec::new();
        for l in &file.lights {
            let start = l.span().start;
            let def = l.get_ref();
            let colour = match (def.color, def.temperature) {
                (Some(_), Some(_)) => return Err(at(start, "give a light either `color` or `temperature`, not both".into())),
                (Some(c), None) => Vec3::from(c),
                (None, Some(k)) => {
                    let rgb = crate::colour::light_rgb_from_temperature(k).map_err(|e| at(start, e.to_string()))?;
                    Vec3::new(rgb[0] as f32, rgb[1] as f32, rgb[2] as f32)
                }
                (None, None) => Vec3::ONE,
            };
            let given = [def.direction, def.position, def.color].into_iter().flatten().flatten();
            if !finite(&given.collect::<Vec<f32>>()) || !def.intensity.is_finite() || !colour.is_finite() {
                return Err(at(start, "every number of a light must be finite".into()));
            }
            if def.intensity < 0.0 || colour.min_element() < 0.0 {
                return Err(at(start, "light colour and intensity must not be negative".into()));
            }
            let ty = match def.kind {
                LightKind::Directional => {
                    let d = def.direction.ok_or_else(|| at(start, "a directional light needs `direction`".into()))?;
                    let d = Vec3::from(d);
                    if d.length() < 1e-6 {
                        return Err(at(start, "`direction` must not be zero".into()));
                    }
                    LightType::Directional { direction: d.normalize() }
                }
                LightKind::Point => LightType::Point {
                    position: Vec3::from(def.position.ok_or_else(|| at(start, "a point light needs `position`".into()))?),
                },
                LightKind::Area => {
                    let position =
                        Vec3::from(def.position.ok_or_else(|| at(start, "an area light needs `position`".into()))?);
                    let normal = Vec3::from(def.normal.unwrap_or([0.0, -1.0, 0.0]));
                    if !(normal.length() > 1e-6) {
                        return Err(at(start, "`normal` must not be zero".into()));
                    }
                    let normal = normal.normalize();
                    let radius = || match def.radius {
                        Some(r) if r > 0.0 && r.is_finite() => Ok(r),
                        _ => Err(at(start, "this area light needs a positive `radius`".into())),
                    };
                    let shape = match def.shape {
                        None => return Err(at(start, "an area light needs `shape` (rectangle, disc or sphere)".into())),
                        Some(AreaShapeDef::Rectangle) => {
                            let [w, h] = def.size.ok_or_else(|| at(start, "a rectangle light needs `size`".into()))?;
                            if !(w > 0.0 && h > 0.0) {
                                return Err(at(start, "`size` must be positive".into()));
                            }
                            let (u, v) = basis(normal);
                            AreaShape::Rectangle { u: u * (0.5 * w), v: v * (0.5 * h) }
                        }
                        Some(AreaShapeDef::Disc) => AreaShape::Disc { normal, radius: radius()? },
                        Some(AreaShapeDef::Sphere) => AreaShape::Sphere { radius: radius()? },
                    };
                    LightType::Area { position, shape }
                }
            };
            let area = matches!(def.kind, LightKind::Area);
            if !area && (def.shape.is_some() || def.size.is_some() || def.radius.is_some() || def.normal.is_some()) {
                return Err(at(start, "`shape`, `size`, `radius` and `normal` apply to area lights only".into()));
            }
            let radiance = colour * def.intensity;
            if !radiance.is_finite() {
                return Err(at(start, format!("color × intensity overflows 32-bit floats (intensity {:e})", def.intensity)));
            }
            lights.push(Light { ty, radiance });
        }

        let mut materials: Vec<Material> = Vec::new();
        // Names to indices: a linear search per material (and per object) made parsing quadratic.
        let mut by_name: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
        for m in &file.materials {
            let def = m.get_ref();
            if by_name.insert(def.name.clone(), materials.len()).is_some() {
                return Err(at(m.span().start, format!("material {:?} is defined twice", def.name)));
            }
            let constants = [def.ambient, def.diffuse, def.specular].concat();
            if !finite(&constants) || !def.shininess.is_finite() {
                return Err(at(m.span().start, "every number of a material must be finite".into()));
            }
            if constants.iter().any(|&x| x < 0.0) {
                return Err(at(m.span().start, "ambient, diffuse and specular must not be negative".into()));
            }
            if def.shininess < 0.0 {
                return Err(at(m.span().start, "shininess must not be negative".into()));
            }
            let sampler = crate::sampler::SamplerDesc {
                filter: def.filter,
                anisotropy: def.anisotropy.unwrap_or(crate::sampler::DEFAULT_ANISOTROPY),
                mipmaps: def.mipmaps,
                wrap: def.wrap,
            };
            if def.anisotropy.is_some_and(|a| !(a >= 1.0)) {
                return Err(at(m.span().start, "anisotropy must be at least 1".into()));
            }
            if !def.displacement_scale.is_finite() || !def.bump_scale.is_finite() {
                return Err(at(m.span().start, "displacement_scale and bump_scale must be finite numbers".into()));
            }
            if def.displacement.is_some() && def.bump.is_some() {
                return Err(at(m.span().start, "a material takes `displacement` or `bump`, not both".into()));
            }
            let r = def.uv_rect;
            let in_order = |lo: f32, hi: f32| (0.0..=1.0).contains(&lo) && lo < hi && hi <= 1.0;
            if !finite(&r) || !in_order(r[0], r[2]) || !in_order(r[1], r[3]) {
                return Err(at(m.span().start, "uv_rect must be [u0, v0, u1, v1] with 0 ≤ u0 < u1 ≤ 1 and 0 ≤ v0 < v1 ≤ 1".into()));
            }
            if def.normal_map.is_some() && (def.displacement.is_some() || def.bump.is_some()) {
                return Err(at(m.span().start, "a material takes one of `displacement`, `bump` and `normal_map`".into()));
            }
            if def.anisotropy.is_some() && def.filter != crate::sampler::Filter::Anisotropic {
                return Err(at(m.span().start, "`anisotropy` needs filter = \"anisotropic\"".into()));
            }
            if !(0.0..=1.0).contains(&def.reflectivity) || !(0.0..=1.0).contains(&def.transparency) {
                return Err(at(m.span().start, "reflectivity and transparency must be in [0, 1]".into()));
            }
            if !(def.ior > 0.0 && def.ior.is_finite()) {
                return Err(at(m.span().start, "ior must be positive".into()));
            }
            materials.push(Material {
                name: def.name.clone(),
                ka: def.ambient.into(),
                kd: def.diffuse.into(),
                ks: def.specular.into(),
                shininess: def.shininess,
                texture: def.texture.clone(),
                uv_scale: def.uv_scale,
                uv_rect: def.uv_rect,
                two_sided: def.two_sided,
                shading: def.shading,
                sampler,
                reflectivity: def.reflectivity,
                transparency: def.transparency,
                ior: def.ior,
                displacement: def.displacement.clone().map(|p| (p, def.displacement_scale)),
                bump: def.bump.clone().map(|p| (p, def.bump_scale)),
                normal_map: def.normal_map.clone(),
            });
        }

        let mut objects = Vec::new();
        for o in &file.objects {
            let start = o.span().start;
            let def = o.get_ref();
            let shape = match def.shape {
                ShapeKind::Mesh => Shape::Mesh {
                    path: def.path.clone().ok_or_else(|| at(start, "a mesh object needs `path`".into()))?,
                },
                ShapeKind::Sphere => Shape::Sphere,
                ShapeKind::Plane => Shape::Plane,
                ShapeKind::Cube => Shape::Cube,
                ShapeKind::Disc => Shape::Disc,
                ShapeKind::Cylinder => Shape::Cylinder { caps: def.caps.unwrap_or(true) },
                ShapeKind::Cone => Shape::Cone { caps: def.caps.unwrap_or(true) },
                ShapeKind::Torus => {
                    let major = def.major_radius.unwrap_or(1.0);
                    let minor = def.minor_radius.unwrap_or(0.25);
                    if !(major > 0.0 && minor > 0.0) {
                        return Err(at(start, "torus radii must be positive".into()));
                    }
                    Shape::Torus { major, minor }
                }
                ShapeKind::Polygon | ShapeKind::Triangle => {
                    let v = def.vertices.clone().ok_or_else(|| at(start, "a polygon needs `vertices`".into()))?;
                    if v.len() > crate::limits::MAX_POLYGON_VERTICES {
                        return Err(at(start, format!("a polygon takes at most {} vertices, got {}", crate::limits::MAX_POLYGON_VERTICES, v.len())));
                    }
                    let want_three = matches!(def.shape, ShapeKind::Triangle);
                    if (want_three && v.len() != 3) || v.len() < 3 {
                        return Err(at(start, format!("a {} needs {} vertices, got {}",
                            if want_three { "triangle" } else { "polygon" }, if want_three { "exactly 3" } else { "at least 3" }, v.len())));
                    }
                    let vertices: Vec<Vec3> = v.into_iter().map(Vec3::from).collect();
                    let normal = polygon_normal(&vertices);
                    if normal.length() < 1e-9 {
                        return Err(at(start, "the polygon's vertices are collinear, or its edges cross so that its area cancels".into()));
                    }
                    let n = normal.normalize();
                    if vertices.iter().any(|p| (*p - vertices[0]).dot(n).abs() > 1e-4 * (1.0 + (*p - vertices[0]).length())) {
                        return Err(at(start, "the polygon's vertices are not in one plane".into()));
                    }
                    Shape::Polygon { vertices }
                }
            };
            let uses = |k: &str| match k {
                "caps" => def.caps.is_some() && !matches!(def.shape, ShapeKind::Cylinder | ShapeKind::Cone),
                "radii" => (def.major_radius.is_some() || def.minor_radius.is_some()) && !matches!(def.shape, ShapeKind::Torus),
                "vertices" => def.vertices.is_some() && !matches!(def.shape, ShapeKind::Polygon | ShapeKind::Triangle),
                "path" => def.path.is_some() && !matches!(def.shape, ShapeKind::Mesh),
                _ => false,
            };
            if let Some(k) = ["caps", "radii", "vertices", "path"].into_iter().find(|k| uses(k)) {
                return Err(at(start, format!("`{k}` does not apply to this shape")));
            }
            let material = match &def.material {
                Some(name) => *by_name.get(name).ok_or_else(|| at(start, format!("unknown material {name:?}")))?,
                None => {
                    // An object without a material gets a plain grey one, made only if needed.
                    if let Some(&i) = by_name.get("(default)") {
                        i
                    } else {
                        by_name.insert("(default)".into(), materials.len());
                        materials.push(Material {
                            name: "(default)".into(),
                            ka: default_ka().into(),
                            kd: default_kd().into(),
                            ks: default_ks().into(),
                            shininess: default_shininess(),
                            texture: None,
                            uv_scale: default_uv_scale(),
                            uv_rect: default_uv_rect(),
                            two_sided: false,
                            shading: Default::default(),
                            sampler: Default::default(),
                            reflectivity: 0.0,
                            transparency: 0.0,
                            ior: default_ior(),
                            displacement: None,
                            bump: None,
                            normal_map: None,
                        });
                        materials.len() - 1
                    }
                }
            };
            let rotate = match def.rotate {
                None => Rotation::Euler { degrees: Vec3::ZERO },
                Some(RotateDef::Euler(d)) => Rotation::Euler { degrees: d.into() },
                Some(RotateDef::AxisAngle { axis, angle }) => {
                    if Vec3::from(axis).length() < 1e-6 {
                        return Err(at(start, "rotation axis must not be zero".into()));
                    }
                    Rotation::AxisAngle { axis: axis.into(), degrees: angle }
                }
            };
            let scale = match def.scale {
                None => Vec3::ONE,
                Some(ScaleDef::Uniform(s)) => Vec3::splat(s),
                Some(ScaleDef::PerAxis(s)) => s.into(),
            };
            let rotation_numbers = match def.rotate {
                Some(RotateDef::AxisAngle { axis, angle }) => vec![axis[0], axis[1], axis[2], angle],
                Some(RotateDef::Euler(d)) => d.to_vec(),
                None => Vec::new(),
            };
            let numbers: Vec<f32> = def.translate.iter().chain(&scale.to_array()).chain(&rotation_numbers).copied().collect();
            if !finite(&numbers) {
                return Err(at(start, "translate, rotate and scale must be finite".into()));
            }
            if scale.abs().min_element() < 1e-12 {
                return Err(at(start, "scale must not be zero on any axis".into()));
            }
            let use_mtl = def.material.is_none() && matches!(def.shape, ShapeKind::Mesh);
            if def.velocity.iter().any(|v| !v.is_finite()) {
                return Err(at(start, "velocity must be finite".into()));
            }
            objects.push(Object {
                shape,
                material,
                translate: def.translate.into(),
                rotate,
                scale,
                velocity: def.velocity.into(),
                use_mtl,
            });
        }

        Ok(Scene {
            origin: origin.to_string(),
            source,
            camera,
            width: r.width,
            height: r.height,
            background: r.background.into(),
            sky: r.sky,
            environment,
            ambient: r.ambient.into(),
            lens,
            max_depth: r.max_depth,
            lights,
            materials,
            objects,
        })
    }
}
