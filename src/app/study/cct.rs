//! `cct`: correlated colour temperature of points on the Planckian locus, 1000 to 25000 K, by
//! McCamy's cubic and by the search on the integrated locus (`colour::cct`), against the
//! temperature each point was made from (its exact CCT). On the CPU; no device needed.

use std::time::Instant;

use anyhow::Result;

use super::{Axis, ChartKind, Ctx, Results, Study};
use crate::colour::{blackbody_xy, cct, mccamy_cct};

pub const STUDY: Study = Study {
    name: "cct",
    about: "colour: CCT of black bodies 1000…25000 K, McCamy against the locus search, error in K",
    full_seconds: 10,
    run,
};

fn run(ctx: &mut Ctx) -> Result<Results> {
    let n = if ctx.quick { 12 } else { 48 };
    let repeats = if ctx.quick { 5 } else { 50 };
    // Just inside the locus table's 1000 K end, where the search refuses an end point.
    let (lo, hi) = (1050f64, 25000f64);
    let temperatures: Vec<f64> = (0..n).map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64)).collect();
    let mut r = Results::new(
        Axis::new("temperature", "K"),
        Axis::new("|CCT error|", "K"),
        "the black body's own temperature (the exact CCT of a point on the locus, xy from the integrated CIE 1931 CMFs)",
        ChartKind::Sweep { log_y: true },
    );
    r.extra.push(Axis::new("CPU time per call", "µs"));
    r.scene = "points on the Planckian locus".into();
    r.on_cpu = true;
    ctx.plan(temperatures.len());
    type Method = fn([f64; 2]) -> Result<f64, crate::colour::ColourError>;
    let methods: [(&str, Method); 2] =
        [("McCamy 1992", mccamy_cct), ("search on the locus", |xy| cct(xy).map(|c| c.kelvin))];
    for &t in &temperatures {
        ctx.progress(format!("{t:.0} K"));
        let xy = blackbody_xy(t)?;
        for (line, f) in methods {
            let start = Instant::now();
            let mut k = 0.0;
            for _ in 0..repeats {
                k = f(std::hint::black_box(xy))?;
            }
            let us = start.elapsed().as_secs_f64() * 1e6 / repeats as f64;
            r.push(line, t, None, (k - t).abs(), vec![us]);
        }
    }
    Ok(r)
}
