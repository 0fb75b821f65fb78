//! `shadow-offset` (stability): shadow acne against the scene's scale, 10⁻³ to 10⁴, for the
//! textbook fixed offset p + ε·n (ε = 10⁻⁴ world units) against the offset past the hit point's
//! error bound. The scenes and the count are `shadow_rays`'s: each receiver cannot
//! shadow itself, so the render whose shadow rays skip their own object is the exact reference.

use anyhow::Result;

use super::{with_tracer, Axis, ChartKind, Ctx, Results, Study};
use crate::app::study::shadow_rays::{acne_scene, count_acne, Acne, Layout, Placement, Receiver, ACNE_SIZE, RECEIVERS};
use crate::assets::Source;
use crate::raytrace::gpu::{TraceFlags, TraceOptions};

pub const STUDY: Study = Study {
    name: "shadow-offset",
    about: "stability: scene scale 1e-3…1e4, fixed ε = 1e-4 against the robust offset, acne fraction",
    full_seconds: 200,
    run,
};

const FIXED_EPSILON: f32 = 1e-4;

fn run(ctx: &mut Ctx) -> Result<Results> {
    let scales: Vec<f64> =
        if ctx.quick { vec![1e-3, 1.0, 1e2, 1e4] } else { (-3..=4).map(|e| 10f64.powi(e)).collect() };
    // The mesh receiver reads icosphere.obj, which the binary does not embed.
    let receivers: Vec<(Receiver, Layout)> = if ctx.quick {
        vec![(Receiver::Sphere, Layout::Ground), (Receiver::Plane, Layout::Object), (Receiver::Torus, Layout::Object)]
    } else {
        [Layout::Object, Layout::Ground]
            .into_iter()
            .flat_map(|l| RECEIVERS.iter().filter(|&&r| r != Receiver::Mesh).map(move |&r| (r, l)))
            .collect()
    };
    let mut r = Results::new(
        Axis::new("scene scale", "world units"),
        Axis::new("acne fraction", "lit pixels"),
        "the same render with shadow rays that skip the object they leave (exact for these receivers)",
        ChartKind::Sweep { log_y: false },
    );
    r.scene = format!(
        "app::study::shadow_rays' acne scenes, {} receivers at the origin: {}",
        receivers.len(),
        receivers.iter().map(|(r, l)| format!("{r:?} {l:?}")).collect::<Vec<_>>().join(", ")
    );
    r.size = Some([ACNE_SIZE.0, ACNE_SIZE.1]);
    let methods = [
        (
            "fixed ε = 1e-4",
            TraceOptions { flags: TraceFlags::NAIVE_OFFSET, naive_epsilon: FIXED_EPSILON, ..Default::default() },
        ),
        ("robust offset", TraceOptions::default()),
    ];
    let reference_opts = TraceOptions { flags: TraceFlags::SHADOW_SKIP_SELF, ..Default::default() };
    ctx.plan(scales.len());
    let (w, h) = ACNE_SIZE;
    with_tracer(ctx.device, |tracer| {
        for &k in &scales {
            ctx.progress(format!("scale {k:e}: {} receivers", receivers.len()));
            let mut sums = [Acne::default(); 2];
            let mut times = [0.0f64; 2];
            for &(receiver, layout) in &receivers {
                let scene = acne_scene(receiver, layout, Placement::at_origin(k), &Source::Embedded)?;
                let reference = tracer.render(ctx.device, &scene, w, h, &reference_opts)?.0;
                for (i, (_, opts)) in methods.iter().enumerate() {
                    let (image, ms) = ctx.time_trace(tracer, &scene, (w, h), opts)?;
                    let a = count_acne(&image, &reference);
                    sums[i].lit += a.lit;
                    sums[i].acne += a.acne;
                    times[i] += ms;
                }
            }
            for (i, (line, _)) in methods.iter().enumerate() {
                let n = receivers.len() as f64;
                r.push(line, k, Some(times[i] / n), sums[i].fraction(), vec![sums[i].acne as f64, sums[i].lit as f64]);
            }
        }
        Ok(())
    })?;
    r.extra.push(Axis::new("acne pixels", "count"));
    r.extra.push(Axis::new("lit pixels", "count"));
    Ok(r)
}
