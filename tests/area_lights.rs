//! Area lights as Lambertian emitters (issue 8), on lavapipe with validation on: the ray tracer's
//! estimate against closed forms (a disc's on-axis irradiance E = πL sin²θ, the point-to-
//! rectangle form factor parallel and perpendicular, a sphere's E = I cos β / d²), the small-light
//! limit, and the rasterizer's point-light stand-in.
//!
//! The receiver is a diffuse ground (k_d = 0.5, no ambient, no specular) seen straight down, so a
//! pixel's linear value is k_d·E, E the irradiance in the model's units (`color × intensity`
//! per unit area at unit distance, as for a point light).

mod common;

use ashlar::colour::transfer::{srgb_decode, srgb_encode};
use ashlar::raytrace::gpu::{self, GpuRay, TraceOptions};
use ashlar::raytrace::gpu::{AreaSampling, Tracer};
use ashlar::sampling::{AaMode, Pattern};
use ashlar::scene::area_light;
use ashlar::scene::Scene;
use ashlar::vk::guard::Destroy;
use common::{scene, with_device};
use glam::{DVec2, DVec3, Vec3};
use std::f64::consts::PI;

const KD: f64 = 0.5;
/// The closed-form renders: 32×32 pixels, jittered, this many samples (one light sample each).
const SIZE: u32 = 32;
const SPP: u32 = 1024;

// ---- Closed forms, in f64 (the contour integral is ashlar::scene::area_light's) ----

/// A point under a corner of a parallel a × b rectangle at distance c (Howell's catalogue of
/// configuration factors, B-1 as a differential element).
fn parallel_corner(a: f64, b: f64, c: f64) -> f64 {
    let (x, y) = (a / c, b / c);
    let (sx, sy) = ((1.0 + x * x).sqrt(), (1.0 + y * y).sqrt());
    (x / sx * (y / sx).atan() + y / sy * (x / sy).atan()) / (2.0 * PI)
}

/// A point in a plane perpendicular to an a (away from that plane) × b (along it) rectangle,
/// at distance c from the rectangle's plane, opposite one of its corners (Howell B-3).
fn perpendicular_corner(a: f64, b: f64, c: f64) -> f64 {
    let (x, y) = (a / b, c / b);
    let r = (x * x + y * y).sqrt();
    ((1.0 / y).atan() - y / r * (1.0 / r).atan()) / (2.0 * PI)
}

#[test]
fn contour_integral_matches_the_classic_form_factors() {
    let (a, b, c) = (0.7, 1.3, 0.9);
    let par = area_light::polygon_form_factor(
        DVec3::ZERO,
        DVec3::Z,
        &[DVec3::new(0.0, 0.0, c), DVec3::new(a, 0.0, c), DVec3::new(a, b, c), DVec3::new(0.0, b, c)],
    );
    let perp = area_light::polygon_form_factor(
        DVec3::ZERO,
        DVec3::Z,
        &[DVec3::new(c, 0.0, 0.0), DVec3::new(c, b, 0.0), DVec3::new(c, b, a), DVec3::new(c, 0.0, a)],
    );
    assert!((par - parallel_corner(a, b, c)).abs() < 1e-12, "{par} {}", parallel_corner(a, b, c));
    assert!((perp - perpendicular_corner(a, b, c)).abs() < 1e-12, "{perp} {}", perpendicular_corner(a, b, c));
    // A disc as a 4096-gon, on its axis: sin²θ.
    let (r, h) = (0.5, 1.0);
    let disc: Vec<DVec3> = (0..4096)
        .map(|i| {
            let t = 2.0 * PI * i as f64 / 4096.0;
            DVec3::new(r * t.cos(), h, r * t.sin())
        })
        .collect();
    let f = area_light::polygon_form_factor(DVec3::ZERO, DVec3::Y, &disc);
    assert!((f / (r * r / (r * r + h * h)) - 1.0).abs() < 1e-6, "{f}");
}

// ---- Measuring the ray tracer ----

/// A ground under one light (TOML lines of a `[[light]]` table), seen from `eye` straight down.
fn ground_scene(light: &str, eye: DVec3, up: [f64; 3], fov: f64) -> Scene {
    scene(&format!(
        "[camera]\neye = [{}, {}, {}]\nlook = [{}, 0.0, {}]\nup = [{}, {}, {}]\nfov_y = {fov:?}\n\
         [render]\nbackground = [0.0, 0.0, 0.0]\nambient = [0.0, 0.0, 0.0]\n\
         [[light]]\n{light}\n\
         [[material]]\nname = \"ground\"\nambient = [0.0, 0.0, 0.0]\ndiffuse = [{KD:?}, {KD:?}, {KD:?}]\n\
         [[object]]\nshape = \"plane\"\nmaterial = \"ground\"\nscale = 20.0\n",
        eye.x, eye.y, eye.z, eye.x, eye.z, up[0], up[1], up[2]
    ))
}

/// The ground point each pixel centre sees (the camera's own rays, `Camera::primary_dir`).
fn ground_point(s: &Scene, x: u32, y: u32, size: (u32, u32)) -> DVec3 {
    let c = &s.camera;
    let d = c.primary_dir(DVec2::new(x as f64 + 0.5, y as f64 + 0.5), DVec2::new(size.0 as f64, size.1 as f64));
    c.eye + (-c.eye.y / d.y) * d
}

fn linear(v: u8) -> f64 {
    srgb_decode(v as f64 / 255.0)
}

/// The estimate against the truth over an image: mean and RMS relative error of k_d·E where the
/// truth is at least 0.05 (below, 8-bit steps are several per cent), and the largest absolute
/// error where it is less.
#[derive(Debug)]
struct Errors {
    mean: f64,
    rms: f64,
    dark_max: f64,
    pixels: usize,
}

fn errors(s: &Scene, img: &image::RgbaImage, irradiance: impl Fn(DVec3) -> f64) -> Errors {
    let size = img.dimensions();
    let (mut sum, mut sq, mut n, mut dark_max) = (0.0, 0.0, 0usize, 0.0f64);
    for (x, y, p) in img.enumerate_pixels() {
        let truth = KD * area_light::ground_pixel_mean(&s.camera, x, y, size, &irradiance);
        let got = linear(p[1]);
        if truth >= 0.05 {
            let rel = got / truth - 1.0;
            sum += rel;
            sq += rel * rel;
            n += 1;
        } else {
            dark_max = dark_max.max((got - truth).abs());
        }
    }
    Errors { mean: sum / n.max(1) as f64, rms: (sq / n.max(1) as f64).sqrt(), dark_max, pixels: n }
}

fn render_all(scenes: &[&Scene], spp: u32) -> Vec<image::RgbaImage> {
    render_sampled(scenes, spp, AreaSampling::default())
}

fn render_sampled(scenes: &[&Scene], spp: u32, area_sampling: AreaSampling) -> Vec<image::RgbaImage> {
    let opts =
        TraceOptions { aa: AaMode::Fixed(Pattern::Jittered), spp, seed: 11, area_sampling, ..TraceOptions::default() };
    with_device(|d| {
        let tracer = Tracer::new(d).unwrap();
        let out = scenes.iter().map(|s| tracer.render(d, s, SIZE, SIZE, &opts).unwrap().0).collect();
        // SAFETY: every render waited for its fence.
        unsafe { tracer.destroy(d) };
        out
    })
}

/// `L` of the scene's only light.
fn radiance(s: &Scene) -> f64 {
    area_light::radiance(&s.lights[0]).expect("an area light").y as f64
}

fn report(name: &str, e: &Errors) {
    eprintln!(
        "{name}: {SPP} spp, {} pixels: mean relative error {:+.4}, RMS {:.4}; dark pixels' largest absolute error {:.4}",
        e.pixels, e.mean, e.rms, e.dark_max
    );
}

fn assert_close(name: &str, e: &Errors) {
    report(name, e);
    assert!(e.pixels > 300, "{name}: too few lit pixels");
    // The bias (what the old point-light samples got wrong by 13–14%) within 1%, the noise of
    // 256 one-sample estimates within 6%, and darkness dark.
    assert!(e.mean.abs() < 0.01 && e.rms < 0.06 && e.dark_max < 0.01, "{name}: {e:?}");
}

/// A disc light of radius 0.5 facing down from height 1: on its axis E = πL sin²θ, sin²θ = R²/(R² + h²).
#[test]
fn disc_light_matches_its_closed_form_irradiance() {
    let (r, h) = (0.5, 1.0);
    let s = ground_scene(
        "kind = \"area\"\nshape = \"disc\"\nposition = [0.0, 1.0, 0.0]\nradius = 0.5\nnormal = [0.0, -1.0, 0.0]\nintensity = 1.2",
        DVec3::new(0.0, 3.0, 0.0),
        [0.0, 0.0, -1.0],
        40.0,
    );
    let img = &render_all(&[&s], SPP)[0];
    let l = radiance(&s);
    assert!((l - 1.2 / (PI * r * r)).abs() < 1e-6);
    // On the axis: the four pixels around the image centre, whose points are within 0.05 of it
    // (E falls by 0.2% there).
    let on_axis = PI * l * r * r / (r * r + h * h);
    let c = SIZE / 2;
    let got: f64 = [(c - 1, c - 1), (c, c - 1), (c - 1, c), (c, c)]
        .iter()
        .map(|&(x, y)| linear(img.get_pixel(x, y)[1]))
        .sum::<f64>()
        / 4.0;
    eprintln!(
        "disc on its axis: E = πL sin²θ = {on_axis:.5}, measured {:.5} ({:+.4})",
        got / KD,
        got / KD / on_axis - 1.0
    );
    assert!((got / KD / on_axis - 1.0).abs() < 0.03);
    // Everywhere: the disc as a 4096-gon.
    let disc: Vec<DVec3> = (0..4096)
        .map(|i| {
            let t = 2.0 * PI * i as f64 / 4096.0;
            DVec3::new(r * t.cos(), h, r * t.sin())
        })
        .collect();
    assert_close("disc light", &errors(&s, img, |p| area_light::polygon_irradiance(l, &disc, -DVec3::Y, p)));
}

/// Rectangles: 1 × 0.6 facing down from height 0.8 (parallel to the ground), and 1 × 0.8 on edge
/// (perpendicular), facing +x from y = 0.25 to 1.05: the ground behind it gets nothing. Sampled
/// by solid angle (the default) and by area, both unbiased; by solid angle with less noise.
#[test]
fn rectangle_lights_match_the_point_to_rectangle_form_factor() {
    let parallel = ground_scene(
        "kind = \"area\"\nshape = \"rectangle\"\nposition = [0.0, 0.8, 0.0]\nsize = [1.0, 0.6]\nnormal = [0.0, -1.0, 0.0]\nintensity = 1.0",
        DVec3::new(0.0, 3.0, 0.0),
        [0.0, 0.0, -1.0],
        40.0,
    );
    let perpendicular = ground_scene(
        "kind = \"area\"\nshape = \"rectangle\"\nposition = [0.0, 0.65, 0.0]\nsize = [1.0, 0.8]\nnormal = [1.0, 0.0, 0.0]\nintensity = 1.0",
        DVec3::new(0.45, 3.0, 0.0),
        [1.0, 0.0, 0.0],
        40.0,
    );
    let truth = |s: &Scene| {
        let (verts, front) = area_light::rectangle_corners(&s.lights[0]).expect("a rectangle light");
        let l = radiance(s);
        assert!((l - 1.0 / (verts[1].distance(verts[0]) * verts[2].distance(verts[1]))).abs() < 1e-5, "L = I / (w·h)");
        move |p: DVec3| area_light::polygon_irradiance(l, &verts, front, p)
    };
    for sampling in [AreaSampling::SolidAngle, AreaSampling::Area] {
        let imgs = render_sampled(&[&parallel, &perpendicular], SPP, sampling);
        for (name, s, img) in
            [("parallel rectangle", &parallel, &imgs[0]), ("perpendicular rectangle", &perpendicular, &imgs[1])]
        {
            assert_close(&format!("{name} ({sampling:?})"), &errors(s, img, truth(s)));
        }
        // The perpendicular one lights only its front: the left of the picture (x < 0) is black.
        let behind =
            imgs[1].enumerate_pixels().filter(|(x, y, _)| ground_point(&perpendicular, *x, *y, (SIZE, SIZE)).x < -0.02);
        let (n, lit) = behind.fold((0, 0), |(n, lit), (_, _, p)| (n + 1, lit + (p[1] > 0) as usize));
        assert!(n > 50 && lit == 0, "{sampling:?}: {lit} of {n} pixels behind the emitter are lit");
    }
    // At 16 samples the noise shows: by solid angle the estimate has no 1/r² or emitter cosine
    // where the light is unoccluded.
    let rms = |sampling| {
        let img = &render_sampled(&[&parallel], 16, sampling)[0];
        errors(&parallel, img, truth(&parallel)).rms
    };
    let (solid, area) = (rms(AreaSampling::SolidAngle), rms(AreaSampling::Area));
    eprintln!("parallel rectangle, 16 spp: RMS relative error {solid:.4} by solid angle, {area:.4} by area");
    assert!(solid < 0.7 * area, "solid-angle sampling should be less noisy: {solid:.4} against {area:.4}");
}

/// A sphere light wholly above the receiver's horizon lights it exactly as a point light of the
/// same I at its centre: E = L·π sin²α cos β = I cos β / d² (sin α = R/d, L = I/(πR²)).
#[test]
fn sphere_light_matches_its_closed_form_irradiance() {
    let s = ground_scene(
        "kind = \"area\"\nshape = \"sphere\"\nposition = [0.3, 1.2, 0.0]\nradius = 0.6\nintensity = 1.0",
        DVec3::new(0.0, 3.0, 0.0),
        [0.0, 0.0, -1.0],
        50.0,
    );
    let img = &render_all(&[&s], SPP)[0];
    let c = DVec3::new(0.3, 1.2, 0.0);
    assert_close(
        "sphere light",
        &errors(&s, img, |p| {
            let d = c - p;
            d.y / d.length() / d.length_squared()
        }),
    );
}

// ---- The small-light limit ----

/// Tiny rectangle and disc lights, tilted, over the soft-shadow scene (no ambient): each pixel
/// is the point light's at the centre times max(0, cos θ) from the emitter's normal, at the
/// surface point the pixel sees (the GPU's own hit of the pixel's centre ray).
#[test]
fn tiny_one_sided_lights_are_point_lights_with_the_emitters_cosine() {
    let base = include_str!("scenes/soft.toml").replace("ambient = [0.08, 0.08, 0.08]", "ambient = [0.0, 0.0, 0.0]");
    let sphere_light = base.find("[[light]]\nkind = \"area\"\nshape = \"sphere\"").unwrap();
    let end = base[sphere_light..].find("[[material]]").unwrap() + sphere_light;
    let base = format!("{}{}", &base[..sphere_light], &base[end..]);
    let normal = Vec3::new(0.5, -1.0, 0.3).normalize();
    let n = format!("normal = [{}, {}, {}]\n", normal.x, normal.y, normal.z);
    let rect = base.replace("size = [2.0, 1.0]\nnormal = [0.0, -1.0, 0.0]\n", &format!("size = [1e-5, 1e-5]\n{n}"));
    let disc = base
        .replace("shape = \"rectangle\"", "shape = \"disc\"")
        .replace("size = [2.0, 1.0]\nnormal = [0.0, -1.0, 0.0]\n", &format!("radius = 1e-5\n{n}"));
    let point = base
        .replace("kind = \"area\"\nshape = \"rectangle\"", "kind = \"point\"")
        .replace("size = [2.0, 1.0]\nnormal = [0.0, -1.0, 0.0]\n", "");
    let (w, h) = (96u32, 72u32);
    let point_scene = scene(&point);
    let (imgs, hits) = with_device(|d| {
        let o = TraceOptions::default();
        let imgs: Vec<_> =
            [&rect, &disc, &point].iter().map(|t| common::trace(d, &scene(t), w, h, &o).unwrap()).collect();
        let c = &point_scene.camera;
        let rays: Vec<GpuRay> = (0..w * h)
            .map(|i| GpuRay {
                origin: c.eye.as_vec3(),
                dir: c
                    .primary_dir(DVec2::new((i % w) as f64 + 0.5, (i / w) as f64 + 0.5), DVec2::new(w as f64, h as f64))
                    .as_vec3(),
                t_min: 0.0,
                t_max: 1e30,
            })
            .collect();
        let hits = gpu::trace_rays(d, &point_scene, &rays, Default::default()).unwrap();
        (imgs, (rays, hits))
    });
    let light = Vec3::new(-1.0, 4.0, 1.0);
    for (name, img) in [("rectangle", &imgs[0]), ("disc", &imgs[1])] {
        let (mut compared, mut off) = (0, 0);
        for (i, (ray, hit)) in hits.0.iter().zip(&hits.1).enumerate() {
            let (x, y) = (i as u32 % w, i as u32 / w);
            let p = imgs[2].get_pixel(x, y);
            if hit.t < 0.0 || p.0[..3].contains(&255) {
                continue;
            }
            let at = ray.origin + hit.t * ray.dir;
            let cos = normal.dot((at - light).normalize()).max(0.0) as f64;
            let want: Vec<f64> = (0..3).map(|c| 255.0 * srgb_encode(cos * linear(p[c]))).collect();
            let got = img.get_pixel(x, y);
            compared += 1;
            off += (0..3).any(|c| (got[c] as f64 - want[c]).abs() > 2.5) as usize;
        }
        eprintln!("tiny {name} light vs point light × cos θ_e: {off} of {compared} pixels off by more than 2 levels");
        assert!(compared > 4000 && off <= 3, "{name}: {off} of {compared}");
    }
}

// ---- The rasterizer's stand-in ----

/// The rasterizer lights with a point light at the emitter's centre carrying its far-field
/// intensity: I·max(0, cos θ) for a rectangle or disc (here tilted, so the cosine varies over the
/// ground), I for a sphere.
#[test]
fn rasterizer_stand_in_carries_the_emitters_cosine_lobe() {
    let light_at = "position = [0.2, 1.0, -0.1]\nintensity = 1.0";
    let normal = DVec3::new(0.6, -1.0, 0.2).normalize();
    let n = format!("normal = [{}, {}, {}]", normal.x, normal.y, normal.z);
    let eye = DVec3::new(0.0, 3.0, 0.0);
    let up = [0.0, 0.0, -1.0];
    let point = ground_scene(&format!("kind = \"point\"\n{light_at}"), eye, up, 60.0);
    let rect = ground_scene(
        &format!("kind = \"area\"\nshape = \"rectangle\"\nsize = [0.4, 0.3]\n{n}\n{light_at}"),
        eye,
        up,
        60.0,
    );
    let disc =
        ground_scene(&format!("kind = \"area\"\nshape = \"disc\"\nradius = 0.3\n{n}\n{light_at}"), eye, up, 60.0);
    let sphere = ground_scene(&format!("kind = \"area\"\nshape = \"sphere\"\nradius = 0.3\n{light_at}"), eye, up, 60.0);
    let (w, h) = (64u32, 64u32);
    let [p, r, d, s] = [&point, &rect, &disc, &sphere].map(|sc| common::render_default(sc, w, h));
    assert!(s == p, "a sphere's stand-in is the plain point light");
    for (name, img) in [("rectangle", &r), ("disc", &d)] {
        let mut off = 0;
        for (x, y, got) in img.enumerate_pixels() {
            let at = ground_point(&point, x, y, (w, h));
            let cos = normal.dot((at - DVec3::new(0.2, 1.0, -0.1)).normalize()).max(0.0);
            let want = 255.0 * srgb_encode(cos * linear(p.get_pixel(x, y)[1]));
            off += (((got[1] as f64) - want).abs() > 2.5 && y > 0 && x > 0 && x < w - 1 && y < h - 1) as usize;
        }
        eprintln!(
            "raster {name} stand-in vs point light × cos θ_e: {off} of {} pixels off by more than 2 levels",
            w * h
        );
        assert_eq!(off, 0, "{name}");
    }
}
