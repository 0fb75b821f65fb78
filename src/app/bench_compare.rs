//! `ashlar bench compare A.json B.json [--chart FILE.png]`: two benchmark reports (two devices,
//! drivers or builds) side by side, case by case, with the ratios B/A and A/B. Only like cases
//! are compared: the same scene content (its hash), image size, method and options; a pair that
//! differs in any of these is refused, naming what differs.

use std::path::Path;

use anyhow::Result;
use plotters::prelude::*;

use crate::app::bench::{CaseResult, Report, SCHEMA};
use crate::app::cli::BenchCompareArgs;
use crate::app::study::chart::{fail, register_font};
use crate::error::UserError;
use crate::limits::FileKind;

/// Reads a report, refusing another schema.
pub fn read(path: &Path) -> Result<Report, UserError> {
    let bytes = crate::limits::read_file(path, FileKind::Scene)?;
    let report: Report = serde_json::from_slice(&bytes).map_err(|e| {
        UserError::file(path, format!("line {} column {}: not an ashlar bench report: {e}", e.line(), e.column()))
    })?;
    if report.schema != SCHEMA {
        return Err(UserError::file(path, format!("schema '{}', expected '{SCHEMA}'", report.schema)));
    }
    Ok(report)
}

/// A case's time in ms: the GPU total where both reports' timestamps can be trusted, else the
/// CPU's wall time for both.
fn times(a: &CaseResult, b: &CaseResult) -> (f64, f64, &'static str) {
    if a.timestamps_trusted() && b.timestamps_trusted() {
        (a.total_median_ms, b.total_median_ms, "GPU")
    } else {
        (a.wall_median_ms, b.wall_median_ms, "wall")
    }
}

fn describe(c: &CaseResult) -> String {
    format!("{} ({}, {}×{})", c.scene, c.method, c.width, c.height)
}

/// The like cases of `a` and `b`, in `a`'s order. Cases of one report that the other lacks are
/// left out (and named on stderr); a case whose scene and method both have but whose work
/// differs is an error.
pub fn pair<'r>(
    a: &'r Report,
    b: &'r Report,
    a_name: &str,
    b_name: &str,
) -> Result<Vec<(&'r CaseResult, &'r CaseResult)>, UserError> {
    let mut pairs = Vec::new();
    for ca in &a.cases {
        let same = |cb: &&CaseResult| cb.scene == ca.scene && cb.method == ca.method;
        let exact = b.cases.iter().filter(same).find(|cb| (cb.width, cb.height) == (ca.width, ca.height));
        let Some(cb) = exact else {
            if let Some(cb) = b.cases.iter().find(same) {
                if !a.cases.iter().any(|x| same(&x) && (x.width, x.height) == (cb.width, cb.height)) {
                    return Err(UserError::Message(format!(
                        "{a_name} and {b_name} are unlike: {} in one, {}×{} in the other",
                        describe(ca),
                        cb.width,
                        cb.height
                    )));
                }
            }
            eprintln!("bench compare: {} is only in {a_name}", describe(ca));
            continue;
        };
        let differs = if ca.scene_hash != cb.scene_hash {
            Some(format!("the scene's content differs (hash {} against {})", ca.scene_hash, cb.scene_hash))
        } else if ca.options != cb.options {
            Some(format!("the options differ ({:?} against {:?})", ca.options, cb.options))
        } else if ca.spp != cb.spp {
            Some(format!("the samples per pixel differ ({:?} against {:?})", ca.spp, cb.spp))
        } else {
            None
        };
        if let Some(d) = differs {
            return Err(UserError::Message(format!("{a_name} and {b_name} are unlike for {}: {d}", describe(ca))));
        }
        pairs.push((ca, cb));
    }
    for cb in &b.cases {
        if !pairs.iter().any(|(_, x)| std::ptr::eq(*x, cb)) {
            eprintln!("bench compare: {} is only in {b_name}", describe(cb));
        }
    }
    if pairs.is_empty() {
        return Err(UserError::Message(format!("{a_name} and {b_name} have no case in common")));
    }
    Ok(pairs)
}

pub fn run(args: &BenchCompareArgs) -> Result<()> {
    let (a, b) = (read(&args.a)?, read(&args.b)?);
    let (an, bn) = (args.a.display().to_string(), args.b.display().to_string());
    let pairs = pair(&a, &b, &an, &bn)?;
    println!(
        "A: {an}: {} ({}, {} {}), ashlar {} {}",
        a.device.name,
        a.device.kind,
        a.device.driver_name,
        a.device.driver_info,
        a.build.ashlar_version,
        a.build.git_commit
    );
    println!(
        "B: {bn}: {} ({}, {} {}), ashlar {} {}",
        b.device.name,
        b.device.kind,
        b.device.driver_name,
        b.device.driver_info,
        b.build.ashlar_version,
        b.build.git_commit
    );
    println!(
        "{:<32} {:<9} {:>9} {:>5} {:>12} {:>12} {:>8} {:>8}",
        "scene", "method", "size", "time", "A ms", "B ms", "B/A", "A/B"
    );
    for (ca, cb) in &pairs {
        let (ta, tb, basis) = times(ca, cb);
        let size = format!("{}x{}", ca.width, ca.height);
        println!(
            "{:<32} {:<9} {:>9} {:>5} {:>12.3} {:>12.3} {:>8.3} {:>8.3}",
            tail(&ca.scene, 32),
            ca.method,
            size,
            basis,
            ta,
            tb,
            tb / ta,
            ta / tb
        );
    }
    if let Some(path) = &args.chart {
        let image = chart(&pairs, &a, &b)?;
        crate::app::output::save_image(&image, path)?;
    }
    Ok(())
}

fn tail(s: &str, n: usize) -> String {
    let count = s.chars().count();
    if count <= n {
        s.to_string()
    } else {
        format!("…{}", s.chars().skip(count - (n - 1)).collect::<String>())
    }
}

/// Both reports' times per case as bars on a log axis, A left and B right of each case.
fn chart(pairs: &[(&CaseResult, &CaseResult)], a: &Report, b: &Report) -> Result<image::RgbaImage, UserError> {
    register_font();
    let size = (1000u32, 640u32);
    let times: Vec<(f64, f64)> = pairs.iter().map(|(x, y)| (times(x, y).0, times(x, y).1)).collect();
    let lo = times.iter().flat_map(|t| [t.0, t.1]).fold(f64::INFINITY, f64::min).max(1e-6);
    let hi = times.iter().flat_map(|t| [t.0, t.1]).fold(0.0, f64::max).max(lo * 10.0);
    let labels: Vec<String> = pairs
        .iter()
        .map(|(c, _)| {
            let stem = Path::new(&c.scene).file_stem().map_or(c.scene.clone(), |s| s.to_string_lossy().into_owned());
            let method = if c.method == "raytrace" { "rt" } else { c.method.as_str() };
            format!("{stem} {method} {}x{}", c.width, c.height)
        })
        .collect();
    let mut buffer = vec![255u8; (size.0 * size.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, size).into_drawing_area();
        root.fill(&WHITE).map_err(fail)?;
        let title = format!("bench: A = {}, B = {}", a.device.name, b.device.name);
        let n = pairs.len() as f64;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(16)
            .x_label_area_size(60)
            .y_label_area_size(84)
            .build_cartesian_2d(-0.5..n - 0.5, (lo / 2.0..hi * 2.0).log_scale())
            .map_err(fail)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(pairs.len())
            .x_label_formatter(&|v| {
                let i = v.round();
                if (v - i).abs() < 1e-6 && i >= 0.0 {
                    labels.get(i as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .x_desc("case (scene, raster or rt = ray tracing, size)")
            .y_desc("median time per frame [ms] (log)")
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 16))
            .draw()
            .map_err(fail)?;
        let (ca, cb) = (RGBColor(70, 110, 200), RGBColor(220, 120, 40));
        for (i, &(ta, tb)) in times.iter().enumerate() {
            let x = i as f64;
            chart
                .draw_series([
                    Rectangle::new([(x - 0.38, lo / 2.0), (x - 0.02, ta)], ca.filled()),
                    Rectangle::new([(x + 0.02, lo / 2.0), (x + 0.38, tb)], cb.filled()),
                ])
                .map_err(fail)?;
            let style = ("sans-serif", 12).into_font();
            chart
                .draw_series([
                    EmptyElement::at((x, tb.max(ta))) + Text::new(format!("B/A {:.2}", tb / ta), (-22, -16), style)
                ])
                .map_err(fail)?;
        }
        root.draw(&Rectangle::new([(110, 60), (128, 74)], ca.filled())).map_err(fail)?;
        root.draw(&Text::new(format!("A {}", a.device.name), (134, 58), ("sans-serif", 14))).map_err(fail)?;
        root.draw(&Rectangle::new([(110, 82), (128, 96)], cb.filled())).map_err(fail)?;
        root.draw(&Text::new(format!("B {}", b.device.name), (134, 80), ("sans-serif", 14))).map_err(fail)?;
        root.present().map_err(fail)?;
    }
    let rgb = image::RgbImage::from_raw(size.0, size.1, buffer).ok_or_else(|| fail("buffer size"))?;
    Ok(image::DynamicImage::ImageRgb8(rgb).to_rgba8())
}
