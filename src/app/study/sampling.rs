//! `sampling`: the ray tracer's sub-pixel strategies (`--aa`) at 1 to 256 samples per pixel,
//! against one render of 1024 jittered samples with another seed.

use anyhow::Result;

use super::{with_tracer, Axis, ChartKind, Ctx, Results, Study};
use crate::colour::compare::mean_flip;
use crate::raytrace::gpu::TraceOptions;
use crate::sampling::{AaMode, Pattern};

pub const STUDY: Study = Study {
    name: "sampling",
    about: "ray tracing: every --aa strategy × spp, mean FLIP against 1024 jittered spp",
    full_seconds: 900,
    run,
};

/// Every `--aa` strategy: each pattern (the notes' and those beyond them, CMJ, Sobol' and
/// zsobol), then adaptive.
fn strategies() -> impl Iterator<Item = (&'static str, AaMode)> {
    Pattern::ALL.into_iter().map(|p| (p.name(), AaMode::Fixed(p))).chain([("adaptive", AaMode::Adaptive)])
}

/// The reference's seed, unlike any measured render's (0), so its noise is independent of theirs.
pub const REFERENCE_SEED: u32 = 0x5eed;

fn run(ctx: &mut Ctx) -> Result<Results> {
    let (scene_name, scene) = ctx.scene_or_builtin();
    let (size, spps, reference_spp): ((u32, u32), &[u32], u32) =
        if ctx.quick { ((80, 60), &[1, 4, 16], 256) } else { ((160, 120), &[1, 4, 16, 64, 256], 1024) };
    let mut r = Results::new(
        Axis::new("samples per pixel", "1/pixel"),
        Axis::new("mean FLIP", "0..1"),
        format!("jittered, {reference_spp} spp, seed {REFERENCE_SEED}, same size"),
        ChartKind::TimeError,
    );
    r.scene = scene_name;
    r.size = Some([size.0, size.1]);
    // Centre sampling ignores the count: one measurement.
    let cases: Vec<(&str, AaMode, u32)> = strategies()
        .flat_map(|(name, aa)| {
            let counts: &[u32] = if name == "centre" { &[1] } else { spps };
            counts.iter().map(move |&spp| (name, aa, spp))
        })
        .collect();
    ctx.plan(cases.len() + 1);
    with_tracer(ctx.device, |tracer| {
        ctx.progress(format!("reference: jittered {reference_spp} spp"));
        let reference_opts = TraceOptions {
            aa: AaMode::Fixed(Pattern::Jittered),
            spp: reference_spp,
            seed: REFERENCE_SEED,
            ..Default::default()
        };
        let reference = tracer.render(ctx.device, &scene, size.0, size.1, &reference_opts)?.0;
        for &(name, aa, spp) in &cases {
            ctx.progress(format!("{name} {spp} spp"));
            let opts = TraceOptions { aa, spp, ..Default::default() };
            let (image, ms) = ctx.time_trace(tracer, &scene, size, &opts)?;
            r.push(name, spp as f64, Some(ms), mean_flip(&reference, &image), vec![]);
        }
        Ok(())
    })?;
    Ok(r)
}
