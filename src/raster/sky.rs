//! Environment mapping: the scene's environment cube map, either one the project makes itself (a
//! procedural sky: a zenith-to-horizon gradient, a darker ground and a sun) or loaded from files
//! (`[render] environment`: six faces, or an equirectangular image converted on the CPU),
//! uploaded as a six-layer cube image; the skybox that shows it behind the scene
//! (`[render] sky = true`); reflective and refractive materials sample it (mesh_env.frag).

use anyhow::Result;
use glam::Vec3;

use crate::error::UserError;
use crate::filtering::{Filter, SamplerDesc, Wrap};
use crate::gpu::texture::Texture;
use crate::limits::{FileKind, ImageUse, TextureBudget};
use crate::raster::depth::DepthMode;
use crate::scene::{Environment as EnvironmentFiles, Scene};
use crate::vk::guard::{destroy_in_order, Guard};
use crate::vk::types as vk;
use crate::vk::{descriptors, pipeline, Device, RenderPass};

/// Texels along a cube face's edge.
pub const FACE_SIZE: u32 = 128;

/// The direction through texel centre (s, t) ∈ [0, 1]² of cube face `face` (+X, −X, +Y, −Y, +Z,
/// −Z): the inverse of the Vulkan spec's cube-map face selection table (sc, tc per face).
pub fn face_direction(face: usize, s: f32, t: f32) -> Vec3 {
    let (sc, tc) = (2.0 * s - 1.0, 2.0 * t - 1.0);
    let d = match face {
        0 => Vec3::new(1.0, -tc, -sc),
        1 => Vec3::new(-1.0, -tc, sc),
        2 => Vec3::new(sc, 1.0, tc),
        3 => Vec3::new(sc, -1.0, -tc),
        4 => Vec3::new(sc, -tc, 1.0),
        _ => Vec3::new(-sc, -tc, -1.0),
    };
    d.normalize()
}

/// The procedural sky's linear radiance towards `d` (unit): blue at the zenith fading to a pale
/// horizon, a darker ground below, and a sun with a glow.
pub fn sky_radiance(d: Vec3) -> Vec3 {
    let sun = Vec3::new(0.4, 0.45, -0.8).normalize();
    let base = if d.y >= 0.0 {
        Vec3::new(0.75, 0.85, 0.95).lerp(Vec3::new(0.12, 0.3, 0.7), d.y.sqrt())
    } else {
        Vec3::new(0.35, 0.32, 0.3).lerp(Vec3::new(0.1, 0.09, 0.08), (-d.y).sqrt())
    };
    let c = d.dot(sun).max(0.0);
    let disc = if c > 0.9995 { Vec3::splat(1.0) } else { Vec3::ZERO };
    base + Vec3::new(1.0, 0.9, 0.7) * c.powf(300.0) * 0.6 + disc
}

/// The six faces as sRGB RGBA8, stacked top to bottom in face order.
pub fn sky_faces() -> image::RgbaImage {
    let at = |i: u32| (i as f32 + 0.5) / FACE_SIZE as f32;
    image::RgbaImage::from_fn(FACE_SIZE, 6 * FACE_SIZE, |x, y| {
        let c = sky_radiance(face_direction((y / FACE_SIZE) as usize, at(x), at(y % FACE_SIZE)));
        let e = |v: f32| (crate::colour::srgb_encode(v.clamp(0.0, 1.0) as f64) * 255.0).round() as u8;
        image::Rgba([e(c.x), e(c.y), e(c.z), 255])
    })
}

/// The direction at (u, v) ∈ [0, 1]² of an equirectangular image (u across, v down): longitude
/// φ = 2π u − π from −Z (the image's centre column looks along −Z, u = ¾ along +X), and the
/// polar angle θ = π v from +Y at the top row to −Y at the bottom.
pub fn equirect_direction(u: f32, v: f32) -> Vec3 {
    let phi = (2.0 * u - 1.0) * std::f32::consts::PI;
    let theta = v * std::f32::consts::PI;
    Vec3::new(theta.sin() * phi.sin(), theta.cos(), -theta.sin() * phi.cos())
}

/// Where direction `d` (unit) falls in an equirectangular image, as (u, v) ∈ [0, 1]²: the
/// inverse of [`equirect_direction`].
pub fn equirect_uv(d: Vec3) -> (f32, f32) {
    let phi = d.x.atan2(-d.z);
    let theta = d.y.clamp(-1.0, 1.0).acos();
    (phi / std::f32::consts::TAU + 0.5, theta / std::f32::consts::PI)
}

/// Six `size`² cube faces (stacked, face order) resampled from an equirectangular sRGB image:
/// bilinear in linear light, wrapping around in longitude and clamped at the poles.
pub fn equirect_to_faces(img: &image::RgbaImage, size: u32) -> image::RgbaImage {
    let (w, h) = (img.width() as i64, img.height() as i64);
    let lin = |p: &image::Rgba<u8>| {
        Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32)
            .to_array()
            .map(|c| crate::colour::srgb_decode(c as f64 / 255.0) as f32)
    };
    let linear: Vec<Vec3> = img.pixels().map(|p| Vec3::from(lin(p))).collect();
    let at = |x: i64, y: i64| linear[(y.clamp(0, h - 1) * w + x.rem_euclid(w)) as usize];
    let texel = |i: u32| (i as f32 + 0.5) / size as f32;
    image::RgbaImage::from_fn(size, 6 * size, |x, y| {
        let (u, v) = equirect_uv(face_direction((y / size) as usize, texel(x), texel(y % size)));
        let (fx, fy) = (u * w as f32 - 0.5, v * h as f32 - 0.5);
        let (x0, y0) = (fx.floor() as i64, fy.floor() as i64);
        let (tx, ty) = (fx - x0 as f32, fy - y0 as f32);
        let top = at(x0, y0).lerp(at(x0 + 1, y0), tx);
        let bottom = at(x0, y0 + 1).lerp(at(x0 + 1, y0 + 1), tx);
        let c = top.lerp(bottom, ty);
        let e = |v: f32| (crate::colour::srgb_encode(v.clamp(0.0, 1.0) as f64) * 255.0).round() as u8;
        image::Rgba([e(c.x), e(c.y), e(c.z), 255])
    })
}

/// The scene's environment as six stacked sRGB faces: its files if `[render] environment`
/// names them, else the procedural sky. A missing or undecodable file, faces that are not
/// square or not all one size, are errors naming the file.
pub fn environment_faces(scene: &Scene, budget: &mut TextureBudget) -> Result<image::RgbaImage, UserError> {
    let mut load = |path: &str, usage| {
        let name = scene.source.describe(path);
        Ok::<_, UserError>((
            crate::gpu::texture::decode(&scene.source.read(path, FileKind::Image)?, &name, budget, usage)?,
            name,
        ))
    };
    match &scene.environment {
        None => Ok(sky_faces()),
        Some(EnvironmentFiles::Equirect(path)) => {
            let (img, name) = load(path, ImageUse::Equirect)?;
            if img.width() < 4 || img.height() < 2 {
                return Err(UserError::Message(format!(
                    "{name}: an equirectangular environment needs at least 4×2 pixels"
                )));
            }
            // A face spans a quarter of the longitudes: as many texels as a quarter of the width.
            Ok(equirect_to_faces(&img, (img.width() / 4).clamp(1, 1024)))
        }
        Some(EnvironmentFiles::Faces(paths)) => {
            let mut faces = Vec::new();
            for path in paths {
                let (img, name) = load(path, ImageUse::CubeFace)?;
                if img.width() != img.height() {
                    return Err(UserError::Message(format!(
                        "{name}: a cube face must be square, not {}×{}",
                        img.width(),
                        img.height()
                    )));
                }
                if let Some((first, first_name)) =
                    faces.first().map(|(i, n): &(image::RgbaImage, String)| (i.width(), n.clone()))
                {
                    if img.width() != first {
                        return Err(UserError::Message(format!(
                            "{name}: cube faces must be one size: {0}×{0}, but {first_name} is {first}×{first}",
                            img.width()
                        )));
                    }
                }
                faces.push((img, name));
            }
            let size = faces[0].0.width();
            let mut stacked = image::RgbaImage::new(size, 6 * size);
            for (i, (img, _)) in faces.iter().enumerate() {
                image::imageops::replace(&mut stacked, img, 0, (i as u32 * size) as i64);
            }
            Ok(stacked)
        }
    }
}

/// The environment cube map on the GPU, with its sampler and a descriptor set (its own layout)
/// that the skybox and the reflecting materials' pipelines bind; made only when a scene uses it.
pub struct Environment {
    cube: Texture,
    pub set_layout: vk::DescriptorSetLayout,
    pool: vk::DescriptorPool,
    pub set: vk::DescriptorSet,
}

destroy_in_order!(Environment { pool, set_layout, cube } without { set });

impl Environment {
    /// `faces` from [`environment_faces`].
    pub fn new(device: &Device, faces: &image::RgbaImage) -> Result<Self> {
        let cube = Guard::new(device, Texture::cube_from_faces(device, "environment cube map", faces)?);
        let sampler =
            SamplerDesc { filter: Filter::Trilinear, wrap: Wrap::Clamp, ..Default::default() }.sampler(device)?;
        let (set_layout, pool, set) =
            descriptors::single_image_set(device, "environment", vk::ShaderStageFlags::FRAGMENT)?;
        descriptors::Writes::new(set).sampled(0, cube.image.view, sampler).submit(device);
        Ok(Self { cube: cube.disarm(), set_layout, pool, set })
    }
}

/// The skybox: a pipeline that draws the environment where no surface is.
pub struct Sky {
    layout: vk::PipelineLayout,
    pipeline: vk::Pipeline,
}

destroy_in_order!(Sky { pipeline, layout });

impl Sky {
    /// The skybox pipeline for `render_pass` (the scene pass, with its sample count and depth
    /// mode); set 0 is the frame's (`frame_layout`), set 1 the environment's.
    pub fn new(
        device: &Device,
        cache: vk::PipelineCache,
        render_pass: vk::RenderPass,
        frame_layout: vk::DescriptorSetLayout,
        environment: &Environment,
        samples: vk::SampleCountFlags,
        depth: DepthMode,
    ) -> Result<Self> {
        let layout = Guard::new(
            device,
            pipeline::layout(device, "sky pipeline layout", &[frame_layout, environment.set_layout], &[])?,
        );
        let pipeline = sky_pipeline(device, cache, render_pass, *layout, samples, depth)?;
        Ok(Self { layout: layout.disarm(), pipeline })
    }

    /// Inside the scene pass, after the objects (the depth test keeps it behind them).
    pub fn record(&self, pass: &RenderPass, frame_set: vk::DescriptorSet, environment: &Environment) {
        let graphics = vk::PipelineBindPoint::GRAPHICS;
        pass.bind_pipeline(graphics, self.pipeline);
        pass.bind_descriptor_sets(graphics, self.layout, 0, &[frame_set, environment.set]);
        pass.draw(3, 1, 0, 0);
    }
}

fn sky_pipeline(
    device: &Device,
    cache: vk::PipelineCache,
    render_pass: vk::RenderPass,
    layout: vk::PipelineLayout,
    samples: vk::SampleCountFlags,
    depth: DepthMode,
) -> Result<vk::Pipeline> {
    // Scoped: the modules are freed once the pipeline exists (or failed), the vertex one too
    // when the fragment one fails.
    let vert = Guard::new(device, pipeline::shader_module(device, "raster/sky.vert", crate::shaders::RASTER_SKY_VERT)?);
    let frag = Guard::new(device, pipeline::shader_module(device, "raster/sky.frag", crate::shaders::RASTER_SKY_FRAG)?);
    let far = [if depth.reverse_z { 0.0f32 } else { 1.0 }];
    let entries = [vk::SpecializationMapEntry { constant_id: 0, offset: 0, size: 4 }];
    let spec = vk::SpecializationInfo::default().map_entries(&entries).data(bytemuck::cast_slice(&far));
    let stages = [
        vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::VERTEX)
            .module(*vert)
            .name(c"main")
            .specialization_info(&spec),
        vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::FRAGMENT)
            .module(*frag)
            .name(c"main")
            .specialization_info(&spec),
    ];
    // Drawn where the depth buffer still holds the cleared far value, and leaves it so.
    let compare = if depth.reverse_z { vk::CompareOp::GREATER_OR_EQUAL } else { vk::CompareOp::LESS_OR_EQUAL };
    let depth_state = vk::PipelineDepthStencilStateCreateInfo::default()
        .depth_test_enable(true)
        .depth_write_enable(false)
        .depth_compare_op(compare);
    pipeline::fullscreen(device, cache, render_pass, layout, &stages, samples, Some(&depth_state), "sky pipeline")
}
