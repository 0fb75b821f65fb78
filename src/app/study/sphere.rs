//! `sphere` (stability): a unit sphere seen from 1 to 10⁷ radii, the notes' textbook quadratic
//! against the stable form (Haines et al., Ray Tracing Gems 2019, ch. 7), both in f32 on the GPU
//! (`rays.comp`), against the stable root in f64 on the CPU from the same f32 rays.

use anyhow::Result;
use glam::{DVec3, Vec3};

use super::{Axis, ChartKind, Ctx, Results, Study};
use crate::raytrace::cpu::sphere::Sphere;
use crate::raytrace::cpu::Ray;
use crate::raytrace::gpu::{trace_rays, GpuRay, TraceFlags};
use crate::scene::Scene;

pub const STUDY: Study = Study {
    name: "sphere",
    about: "stability: ray/sphere from 1 to 1e7 radii, naive against stable quadratic (f32, GPU), relative error in t",
    full_seconds: 20,
    run,
};

const SCENE: &str = "[camera]\neye = [0.0, 0.0, 5.0]\nlook = [0.0, 0.0, 0.0]\n[[object]]\nshape = \"sphere\"\n";

/// `n` rays from `distance` radii away, along a direction with no zero component, aimed at
/// points within half a radius of the centre (across the disc facing them): every one hits.
fn rays(distance: f64, n: usize) -> Vec<GpuRay> {
    let towards = DVec3::new(0.3, 0.5, 0.81).normalize();
    let (u, v) = crate::scene::basis(towards.as_vec3());
    let origin = (towards * distance).as_vec3();
    (0..n)
        .map(|i| {
            let a = (i as f32 + 0.5) / n as f32 * std::f32::consts::TAU;
            let rho = 0.5 * ((i % 7) as f32 + 1.0) / 7.0;
            let target = (u * a.cos() + v * a.sin()) * rho;
            GpuRay { origin, dir: target - origin, t_min: 0.0, t_max: 1e30 }
        })
        .collect()
}

fn run(ctx: &mut Ctx) -> Result<Results> {
    let exponents: Vec<f64> = if ctx.quick {
        vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]
    } else {
        (0..=28).map(|i| i as f64 * 0.25).collect()
    };
    let n = if ctx.quick { 64 } else { 256 };
    let mut r = Results::new(
        Axis::new("distance", "radii"),
        Axis::new("max relative error in t", "fraction"),
        "the stable root in f64 on the CPU, from the same f32 rays (a miss counts as error 1)",
        ChartKind::Sweep { log_y: true },
    );
    r.extra.push(Axis::new("max error along the ray", "radii"));
    r.extra.push(Axis::new("misses", "fraction"));
    r.scene = "a unit sphere at the origin (world-space sphere)".into();
    let scene = Scene::parse(SCENE, "(sphere study scene)", crate::assets::Source::Embedded)?;
    let sphere = Sphere::new(DVec3::ZERO, 1.0, 0);
    ctx.plan(exponents.len() * 2);
    for &x in &exponents {
        let distance = 10f64.powf(x);
        let batch = rays(distance, n);
        let reference: Vec<Option<f64>> = batch
            .iter()
            .map(|g| sphere.intersect_stable(&Ray::new(g.origin.as_dvec3(), g.dir.as_dvec3()), 0.0, 1e30).map(|h| h.t))
            .collect();
        for (line, flags) in [("naive (notes' quadratic)", TraceFlags::NAIVE_SPHERE), ("stable", TraceFlags::default())]
        {
            ctx.progress(format!("{line} at {distance:.3e} radii"));
            let hits = trace_rays(ctx.device, &scene, &batch, flags)?;
            let (mut rel, mut radii, mut misses) = (0.0f64, 0.0f64, 0usize);
            for ((h, t), ray) in hits.iter().zip(&reference).zip(&batch) {
                let Some(t) = *t else { continue };
                let err = if h.t < 0.0 {
                    misses += 1;
                    t
                } else {
                    (h.t as f64 - t).abs()
                };
                rel = rel.max(err / t);
                radii = radii.max(err * Vec3::length(ray.dir) as f64);
            }
            r.push(line, distance, None, rel, vec![radii, misses as f64 / batch.len() as f64]);
        }
    }
    Ok(r)
}
