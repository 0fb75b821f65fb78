//! From TOML text to the checked [`Scene`]: every error names the file, and the line and column
//! where there is one.

use std::path::{Path, PathBuf};

use glam::{DVec3, Vec3};

use crate::assets::Source;
use crate::error::UserError;
use crate::geometry::camera::Camera;
use crate::geometry::transform::Rotation;
use crate::limits::{FileKind, MAX_IMAGE_SIZE};

use super::file::{
    default_ior, default_ka, default_kd, default_ks, default_shininess, default_uv_rect, default_uv_scale,
    AreaShapeDef, EnvironmentDef, File, LightKind, RotateDef, ScaleDef, ShapeKind,
};
use super::range;
use super::{
    basis, polygon_normal, AreaShape, Environment, Lens, Light, LightType, Material, Object, Scene, Shape,
    DEFAULT_SCENE, MAX_LIGHTS, MAX_TRACE_DEPTH,
};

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
        let text = String::from_utf8(bytes)
            .map_err(|e| UserError::file(path, format!("cannot read scene: not UTF-8 text ({e})")))?;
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
            Some(span) if e.message().trim().is_empty() => {
                at(span.start, "invalid TOML: a value is missing here".into())
            }
            // One line: toml's messages can span several.
            Some(span) => at(span.start, e.message().trim().replace('\n', "; ")),
            None => UserError::Message(format!("{origin}: {}", e.message())),
        })?;
        if let Some(bad) = range::first_out_of_range(text) {
            let written = text.get(bad.span.clone()).unwrap_or_default();
            return Err(at(
                bad.span.start,
                if bad.value.is_finite() {
                    format!(
                        "`{}` = {:e} is out of range: scene numbers are 32-bit floats, at most ±{:e}",
                        bad.key,
                        bad.value,
                        f32::MAX
                    )
                } else {
                    format!("`{}` = {written}: every number of a scene must be finite", bad.key)
                },
            ));
        }

        // An error about a key of [camera] or [render]: at its line where the file gives it.
        let table_err = |table: &str, key: &str, m: String| match range::key_span(text, table, key) {
            Some(span) => at(span.start, format!("[{table}] {m}")),
            None => UserError::Message(format!("{origin}: [{table}] {m}")),
        };
        let c = &file.camera;
        let cam_err = |key: &str, m: &str| table_err("camera", key, m.to_string());
        if !(c.fov_y > 0.0 && c.fov_y < 180.0) {
            return Err(cam_err("fov_y", "fov_y must be between 0 and 180 degrees"));
        }
        if !(c.near > 0.0) {
            return Err(cam_err("near", "near must be positive"));
        }
        // Reverse-Z stores near / distance as a 32-bit float: below the smallest normal one the
        // near plane itself flushes to 0, the background's depth, and nothing is drawn (a
        // scene's far surfaces are checked against it when they are known: raster::scene).
        if c.near < f32::MIN_POSITIVE as f64 {
            return Err(cam_err(
                "near",
                &format!(
                    "near must be at least {:e}, the smallest normal 32-bit float (the depth buffer holds near / distance)",
                    f32::MIN_POSITIVE
                ),
            ));
        }
        // Only the standard-Z projection has a far plane; unless given, it follows near.
        let far = match c.far {
            Some(far) if !(far > c.near) => return Err(cam_err("far", "far must be beyond near")),
            Some(far) => far,
            None => c.near * super::file::DEFAULT_FAR_OVER_NEAR,
        };
        let camera = Camera {
            eye: DVec3::from(c.eye),
            look: DVec3::from(c.look),
            up: DVec3::from(c.up),
            fov_y: c.fov_y,
            near: c.near,
            far,
        };
        let view_dir = camera.look - camera.eye;
        // A zero `up` normalises to NaN, which no comparison catches.
        if !(camera.up.length() > 1e-9) {
            return Err(cam_err("up", "up must not be zero"));
        }
        if view_dir.length() < 1e-9 {
            return Err(cam_err("look", "eye and look must differ"));
        }
        if view_dir.normalize().cross(camera.up.normalize()).length() < 1e-6 {
            return Err(cam_err("up", "up must not be parallel to look − eye"));
        }
        let focus_distance = c.focus_distance.unwrap_or(view_dir.length() as f32);
        if !(c.aperture >= 0.0) {
            return Err(cam_err("aperture", "aperture must be ≥ 0"));
        }
        if !(focus_distance > 0.0) {
            return Err(cam_err("focus_distance", "focus_distance must be positive"));
        }
        if !(c.shutter[0] <= c.shutter[1]) {
            return Err(cam_err("shutter", "shutter must be [open, close] with open ≤ close"));
        }
        let lens = Lens { aperture: c.aperture, focus_distance, shutter: c.shutter };
        let r = &file.render;
        let render_err = |key: &str, m: String| table_err("render", key, m);
        for (key, colour) in [("background", r.background), ("ambient", r.ambient)] {
            if colour.iter().any(|&x| x < 0.0) {
                return Err(render_err(key, format!("{key} must not be negative")));
            }
        }
        for (key, size) in [("width", r.width), ("height", r.height)] {
            if size == 0 || size > MAX_IMAGE_SIZE {
                return Err(render_err(key, format!("width and height must be 1..={MAX_IMAGE_SIZE}")));
            }
        }
        let environment = match &r.environment {
            None => None,
            Some(EnvironmentDef::Equirect(p)) => Some(Environment::Equirect(p.clone())),
            Some(EnvironmentDef::Faces(f)) => {
                Some(Environment::Faces(f.clone().try_into().map_err(|f: Vec<String>| {
                    render_err(
                        "environment",
                        format!(
                            "environment takes one equirectangular image or six faces (+X, −X, +Y, −Y, +Z, −Z), not {}",
                            f.len()
                        ),
                    )
                })?))
            }
        };
        if r.max_depth == 0 || r.max_depth > MAX_TRACE_DEPTH {
            return Err(render_err("max_depth", format!("max_depth must be 1..={MAX_TRACE_DEPTH}")));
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
                (Some(_), Some(_)) => {
                    return Err(at(start, "give a light either `color` or `temperature`, not both".into()))
                }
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
                    position: Vec3::from(
                        def.position.ok_or_else(|| at(start, "a point light needs `position`".into()))?,
                    ),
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
                        None => {
                            return Err(at(start, "an area light needs `shape` (rectangle, disc or sphere)".into()))
                        }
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
                return Err(at(
                    start,
                    format!("color × intensity overflows 32-bit floats (intensity {:e})", def.intensity),
                ));
            }
            // `shadows` defaults to on where something can shadow something else.
            let shadows = def.shadows.unwrap_or(file.objects.len() > 1);
            lights.push(Light { ty, radiance, shadows });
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
            let sampler = crate::filtering::SamplerDesc {
                filter: def.filter,
                anisotropy: def.anisotropy.unwrap_or(crate::filtering::DEFAULT_ANISOTROPY),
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
                return Err(at(
                    m.span().start,
                    "uv_rect must be [u0, v0, u1, v1] with 0 ≤ u0 < u1 ≤ 1 and 0 ≤ v0 < v1 ≤ 1".into(),
                ));
            }
            if def.normal_map.is_some() && (def.displacement.is_some() || def.bump.is_some()) {
                return Err(at(
                    m.span().start,
                    "a material takes one of `displacement`, `bump` and `normal_map`".into(),
                ));
            }
            if def.anisotropy.is_some() && def.filter != crate::filtering::Filter::Anisotropic {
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
                        return Err(at(
                            start,
                            format!(
                                "a polygon takes at most {} vertices, got {}",
                                crate::limits::MAX_POLYGON_VERTICES,
                                v.len()
                            ),
                        ));
                    }
                    let want_three = matches!(def.shape, ShapeKind::Triangle);
                    if (want_three && v.len() != 3) || v.len() < 3 {
                        return Err(at(
                            start,
                            format!(
                                "a {} needs {} vertices, got {}",
                                if want_three { "triangle" } else { "polygon" },
                                if want_three { "exactly 3" } else { "at least 3" },
                                v.len()
                            ),
                        ));
                    }
                    let vertices: Vec<Vec3> = v.into_iter().map(Vec3::from).collect();
                    let normal = polygon_normal(&vertices);
                    if normal.length() < 1e-9 {
                        return Err(at(
                            start,
                            "the polygon's vertices are collinear, or its edges cross so that its area cancels".into(),
                        ));
                    }
                    let n = normal.normalize();
                    if vertices
                        .iter()
                        .any(|p| (*p - vertices[0]).dot(n).abs() > 1e-4 * (1.0 + (*p - vertices[0]).length()))
                    {
                        return Err(at(start, "the polygon's vertices are not in one plane".into()));
                    }
                    Shape::Polygon { vertices }
                }
            };
            let uses = |k: &str| match k {
                "caps" => def.caps.is_some() && !matches!(def.shape, ShapeKind::Cylinder | ShapeKind::Cone),
                "radii" => {
                    (def.major_radius.is_some() || def.minor_radius.is_some()) && !matches!(def.shape, ShapeKind::Torus)
                }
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
            let numbers: Vec<f32> =
                def.translate.iter().chain(&scale.to_array()).chain(&rotation_numbers).copied().collect();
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
