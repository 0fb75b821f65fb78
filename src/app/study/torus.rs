//! `torus` (stability): rays at a torus (R = 1, r = 0.25) from 2 to 10⁶ (quick) or 10⁷ of its radii away, at
//! three angles above its plane down to grazing, through each quartic solver the ray tracer has:
//! the GPU's (`raytrace/intersect.glsl` `torus_hit`: the scaled, recentred quartic, root isolation and
//! bracketed Newton, f32) and the CPU's textbook Ferrari closed form (f64), against the CPU's
//! robust solve in f64 from the same f32 rays (tests/intersect_cpu.rs checks its hits on the
//! surface). A wrong answer is a miss, a false hit, or a hit on the wrong surface.

use anyhow::Result;
use glam::{DVec3, Vec3};

use super::{Axis, ChartKind, Ctx, Results, Study};
use crate::raytrace::cpu::torus::Torus;
use crate::raytrace::cpu::Ray;
use crate::raytrace::gpu::{trace_rays, GpuRay, TraceFlags};
use crate::scene::Scene;

pub const STUDY: Study = Study {
    name: "torus",
    about: "stability: ray/torus from 2 to 1e6 radii and down to grazing, GPU f32 solver and CPU Ferrari f64, wrong answers against f64 roots",
    full_seconds: 30,
    run,
};

const MAJOR: f64 = 1.0;
const MINOR: f64 = 0.25;
const SCENE: &str = "[camera]\neye = [0.0, 0.0, 5.0]\nlook = [0.0, 0.0, 0.0]\n[[object]]\nshape = \"torus\"\nmajor_radius = 1.0\nminor_radius = 0.25\n";

/// A hit this far from the reference's, along the ray, in torus radii (R + r), is on another
/// surface, or nowhere near one (the tube is 0.4 radii across); closer, the difference is the
/// rays' own f32 rounding (an origin 10⁵ radii away is only good to ~0.01), reported apart.
const WRONG_SURFACE: f64 = 0.05;

/// The view angles above the torus's plane, in degrees, with their lines' names.
const ANGLES: [(f64, &str); 3] = [(60.0, "60°"), (10.0, "10°"), (1.0, "1° (grazing)")];

/// `n × n` rays from `distance` radii away at `elevation` degrees above the torus's plane, aimed
/// at a grid across the disc of 1.1 radii facing them: hits on both tubes, rays through the hole
/// and past the rim.
fn rays(distance: f64, elevation: f64, n: usize) -> Vec<GpuRay> {
    let (e, azimuth) = (elevation.to_radians(), 0.4f64);
    let towards = DVec3::new(e.cos() * azimuth.cos(), e.sin(), e.cos() * azimuth.sin());
    let (u, v) = crate::scene::basis(towards.as_vec3());
    let size = MAJOR + MINOR;
    let origin = (towards * distance * size).as_vec3();
    (0..n * n)
        .map(|i| {
            let s = ((i % n) as f32 + 0.5) / n as f32 * 2.0 - 1.0;
            let t = ((i / n) as f32 + 0.5) / n as f32 * 2.0 - 1.0;
            let target = (u * s + v * t) * (1.1 * size) as f32;
            GpuRay { origin, dir: target - origin, t_min: 0.0, t_max: 1e30 }
        })
        .collect()
}

/// (misses, false hits, wrong surfaces, largest error along the ray of the right hits in radii)
/// of `got` (ray parameters, `None` for a miss) against `truth`.
fn score(got: &[Option<f64>], truth: &[Option<f64>], batch: &[GpuRay]) -> (usize, usize, usize, f64) {
    let (mut misses, mut false_hits, mut wrong, mut worst) = (0, 0, 0, 0.0f64);
    for ((g, t), ray) in got.iter().zip(truth).zip(batch) {
        match (g, t) {
            (None, Some(_)) => misses += 1,
            (Some(_), None) => false_hits += 1,
            (Some(g), Some(t)) => {
                let along = (g - t).abs() * Vec3::length(ray.dir) as f64 / (MAJOR + MINOR);
                if along > WRONG_SURFACE {
                    wrong += 1;
                } else {
                    worst = worst.max(along);
                }
            }
            (None, None) => {}
        }
    }
    (misses, false_hits, wrong, worst)
}

fn run(ctx: &mut Ctx) -> Result<Results> {
    let exponents: Vec<f64> = if ctx.quick {
        vec![0.3, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    } else {
        (0..=27).map(|i| 0.3 + i as f64 * 0.25).collect()
    };
    let n = if ctx.quick { 16 } else { 48 };
    let mut r = Results::new(
        Axis::new("distance", "torus radii"),
        Axis::new("wrong answers", "fraction of rays"),
        "the CPU's robust solve (scaled quartic, isolation + bracketed Newton) in f64, from the same f32 rays; wrong: a miss, a false hit, or a hit more than 0.05 radii off",
        ChartKind::Sweep { log_y: true },
    );
    r.extra.push(Axis::new("misses", "fraction"));
    r.extra.push(Axis::new("false hits", "fraction"));
    r.extra.push(Axis::new("max error of the right hits", "radii"));
    r.scene = format!("a torus R = {MAJOR}, r = {MINOR} at the origin (the study's own)");
    let scene = Scene::parse(SCENE, "(torus study scene)", crate::assets::Source::Embedded)?;
    let torus = Torus::new(DVec3::ZERO, MAJOR, MINOR, 0);
    // Every case's rays in one GPU submission (one pipeline), then scored case by case.
    let cases: Vec<(f64, &str, f64)> =
        ANGLES.iter().flat_map(|&(angle, name)| exponents.iter().map(move |&x| (angle, name, 10f64.powf(x)))).collect();
    let batches: Vec<Vec<GpuRay>> = cases.iter().map(|&(angle, _, distance)| rays(distance, angle, n)).collect();
    ctx.plan(cases.len() + 1);
    ctx.progress(format!("the GPU solver, {} rays", batches.iter().map(Vec::len).sum::<usize>()));
    let all: Vec<GpuRay> = batches.concat();
    let hits = trace_rays(ctx.device, &scene, &all, TraceFlags::default())?;
    let mut gpu_hits = hits.iter().map(|h| (h.t >= 0.0).then_some(h.t as f64));
    for ((_, angle_name, distance), batch) in cases.iter().zip(&batches) {
        ctx.progress(format!("{angle_name} at {distance:.3e} radii"));
        let cpu_rays: Vec<Ray> = batch.iter().map(|g| Ray::new(g.origin.as_dvec3(), g.dir.as_dvec3())).collect();
        let solve = |f: fn(&Torus, &Ray, f64, f64) -> Option<crate::raytrace::cpu::Hit>| -> Vec<Option<f64>> {
            cpu_rays.iter().map(|ray| f(&torus, ray, 0.0, 1e30).map(|h| h.t)).collect()
        };
        let truth = solve(Torus::intersect_robust);
        let ferrari = solve(Torus::intersect_ferrari);
        let gpu: Vec<Option<f64>> = gpu_hits.by_ref().take(batch.len()).collect();
        for (solver, got) in [("GPU robust f32", &gpu), ("Ferrari f64", &ferrari)] {
            let (misses, false_hits, wrong, worst) = score(got, &truth, batch);
            let count = batch.len() as f64;
            r.push(
                &format!("{solver}, {angle_name}"),
                *distance,
                None,
                (misses + false_hits + wrong) as f64 / count,
                vec![misses as f64 / count, false_hits as f64 / count, worst],
            );
        }
    }
    Ok(r)
}
