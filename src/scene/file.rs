//! The scene file's TOML shape: serde types with their defaults, exactly as written. `parse`
//! checks them and builds the model the renderers use.

use serde::Deserialize;
use toml::Spanned;

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct File {
    pub(super) camera: CameraDef,
    #[serde(default)]
    pub(super) render: RenderDef,
    #[serde(default, rename = "light")]
    pub(super) lights: Vec<Spanned<LightDef>>,
    #[serde(default, rename = "material")]
    pub(super) materials: Vec<Spanned<MaterialDef>>,
    #[serde(default, rename = "object")]
    pub(super) objects: Vec<Spanned<ObjectDef>>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct CameraDef {
    pub(super) eye: [f64; 3],
    pub(super) look: [f64; 3],
    #[serde(default = "default_up")]
    pub(super) up: [f64; 3],
    #[serde(default = "default_fov")]
    pub(super) fov_y: f64,
    #[serde(default = "default_near")]
    pub(super) near: f64,
    /// The far plane of the standard-Z projection (`--reverse-z off`); reverse-Z needs none.
    /// Default: [`DEFAULT_FAR_OVER_NEAR`] × near.
    pub(super) far: Option<f64>,
    /// Ray tracing, thin lens: the diameter of the lens (0: a pinhole, everything sharp).
    #[serde(default)]
    pub(super) aperture: f32,
    /// Ray tracing, thin lens: the distance along the view direction that is in focus
    /// (default: |look − eye|).
    pub(super) focus_distance: Option<f32>,
    /// Ray tracing, motion blur: the shutter interval [open, close], in the units of `velocity`.
    #[serde(default)]
    pub(super) shutter: [f32; 2],
}
/// The standard-Z far plane unless a scene gives one: 10⁴ × near (1000 at the default near of
/// 0.1), so that the depth range follows the scene's scale.
pub(super) const DEFAULT_FAR_OVER_NEAR: f64 = 1e4;
pub(super) fn default_up() -> [f64; 3] {
    [0.0, 1.0, 0.0]
}
pub(super) fn default_fov() -> f64 {
    45.0
}
pub(super) fn default_near() -> f64 {
    0.1
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct RenderDef {
    #[serde(default = "default_width")]
    pub(super) width: u32,
    #[serde(default = "default_height")]
    pub(super) height: u32,
    #[serde(default)]
    pub(super) background: [f32; 3],
    #[serde(default = "default_ambient")]
    pub(super) ambient: [f32; 3],
    /// Ray tracing: the most bounces of a ray tree (camera ray = depth 1).
    #[serde(default = "default_max_depth")]
    pub(super) max_depth: u32,
    /// The rasterizer draws its procedural sky cube map behind the scene (src/raster/sky.rs).
    #[serde(default)]
    pub(super) sky: bool,
    /// The rasterizer's environment cube map from files: an equirectangular image or six faces.
    pub(super) environment: Option<EnvironmentDef>,
}

#[derive(Deserialize, Debug)]
#[serde(untagged)]
pub(super) enum EnvironmentDef {
    Equirect(String),
    Faces(Vec<String>),
}
pub(super) fn default_max_depth() -> u32 {
    5
}
pub(super) fn default_width() -> u32 {
    640
}
pub(super) fn default_height() -> u32 {
    480
}
pub(super) fn default_ambient() -> [f32; 3] {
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
pub(super) enum LightKind {
    Directional,
    Point,
    /// Ray tracing: an emitting rectangle, disc or sphere (`shape`); the rasterizer lights with
    /// a point light at its centre.
    Area,
}

#[derive(Deserialize, Debug, Clone, Copy)]
#[serde(deny_unknown_fields, rename_all = "lowercase")]
pub(super) enum AreaShapeDef {
    Rectangle,
    Disc,
    Sphere,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct LightDef {
    pub(super) kind: LightKind,
    pub(super) direction: Option<[f32; 3]>,
    pub(super) position: Option<[f32; 3]>,
    pub(super) color: Option<[f32; 3]>,
    /// Kelvin: the colour of a black body at this temperature, at unit luminance.
    pub(super) temperature: Option<f64>,
    #[serde(default = "one")]
    pub(super) intensity: f32,
    /// Area lights: which emitter.
    pub(super) shape: Option<AreaShapeDef>,
    /// Area rectangle: full width and height.
    pub(super) size: Option<[f32; 2]>,
    /// Area disc and sphere: the radius.
    pub(super) radius: Option<f32>,
    /// Area rectangle and disc: the way the emitter faces (default straight down).
    pub(super) normal: Option<[f32; 3]>,
    /// The rasterizer: whether this light casts shadow-mapped shadows (default: when the scene
    /// has more than one object).
    pub(super) shadows: Option<bool>,
}
pub(super) fn one() -> f32 {
    1.0
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct MaterialDef {
    pub(super) name: String,
    #[serde(default = "default_ka")]
    pub(super) ambient: [f32; 3],
    #[serde(default = "default_kd")]
    pub(super) diffuse: [f32; 3],
    #[serde(default = "default_ks")]
    pub(super) specular: [f32; 3],
    #[serde(default = "default_shininess")]
    pub(super) shininess: f32,
    pub(super) texture: Option<String>,
    #[serde(default = "default_uv_scale")]
    pub(super) uv_scale: [f32; 2],
    /// A texture atlas's sub-rectangle [u0, v0, u1, v1] that the mesh's [0, 1]² UVs map to.
    #[serde(default = "default_uv_rect")]
    pub(super) uv_rect: [f32; 4],
    #[serde(default)]
    pub(super) two_sided: bool,
    /// The rasterizer's shading model (src/shading.rs).
    #[serde(default)]
    pub(super) shading: crate::shading::ShadingModel,
    /// Texture sampling (src/gpu/sampler.rs).
    #[serde(default)]
    pub(super) filter: crate::filtering::Filter,
    pub(super) anisotropy: Option<f32>,
    #[serde(default = "yes")]
    pub(super) mipmaps: bool,
    #[serde(default)]
    pub(super) wrap: crate::filtering::Wrap,
    /// Ray tracing: the fraction of light mirrored, k_r.
    #[serde(default)]
    pub(super) reflectivity: f32,
    /// Ray tracing: the fraction of light transmitted, k_t.
    #[serde(default)]
    pub(super) transparency: f32,
    /// Ray tracing: the index of refraction (relative to the surrounding medium).
    #[serde(default = "default_ior")]
    pub(super) ior: f32,
    /// A height texture that displaces the surface along its normal (tessellation shaders).
    pub(super) displacement: Option<String>,
    #[serde(default = "default_displacement_scale")]
    pub(super) displacement_scale: f32,
    /// A height texture that only bends the shading normal (bump mapping).
    pub(super) bump: Option<String>,
    #[serde(default = "default_displacement_scale")]
    pub(super) bump_scale: f32,
    /// A tangent-space normal map (RGB), with MikkTSpace tangents.
    pub(super) normal_map: Option<String>,
}
pub(super) fn default_displacement_scale() -> f32 {
    super::DEFAULT_HEIGHT_SCALE
}
pub(super) fn default_ior() -> f32 {
    1.0
}
pub(super) fn yes() -> bool {
    true
}
pub(super) fn default_ka() -> [f32; 3] {
    [1.0, 1.0, 1.0]
}
pub(super) fn default_kd() -> [f32; 3] {
    [0.8, 0.8, 0.8]
}
pub(super) fn default_ks() -> [f32; 3] {
    [0.0, 0.0, 0.0]
}
pub(super) fn default_shininess() -> f32 {
    32.0
}
pub(super) fn default_uv_rect() -> [f32; 4] {
    [0.0, 0.0, 1.0, 1.0]
}
pub(super) fn default_uv_scale() -> [f32; 2] {
    [1.0, 1.0]
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields, rename_all = "lowercase")]
pub(super) enum ShapeKind {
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
pub(super) enum RotateDef {
    AxisAngle { axis: [f32; 3], angle: f32 },
    Euler([f32; 3]),
}

#[derive(Deserialize, Debug)]
#[serde(untagged, expecting = "a number or `[sx, sy, sz]`")]
pub(super) enum ScaleDef {
    Uniform(f32),
    PerAxis([f32; 3]),
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct ObjectDef {
    pub(super) shape: ShapeKind,
    pub(super) path: Option<String>,
    /// Cylinder and cone: whether the ends are closed.
    pub(super) caps: Option<bool>,
    /// Torus: the distance from the centre to the middle of the tube (R).
    pub(super) major_radius: Option<f32>,
    /// Torus: the radius of the tube (r).
    pub(super) minor_radius: Option<f32>,
    /// Polygon and triangle: the corners, in order (counter-clockwise seen from the front).
    pub(super) vertices: Option<Vec<[f32; 3]>>,
    pub(super) material: Option<String>,
    #[serde(default)]
    pub(super) translate: [f32; 3],
    pub(super) rotate: Option<RotateDef>,
    pub(super) scale: Option<ScaleDef>,
    /// Ray tracing, motion blur: world units per unit of shutter time.
    #[serde(default)]
    pub(super) velocity: [f32; 3],
}
