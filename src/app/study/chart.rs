//! A study's chart, drawn with plotters into a bitmap: log-log axes with their units, one line
//! per method, the device in the title, and (error against time) the Pareto front ringed.
//!
//! The text is drawn with DejaVu Sans embedded in the binary (plotters' `ab_glyph` backend), so a
//! fresh machine needs no font packages or fontconfig.

use plotters::prelude::*;
use plotters::style::FontStyle;

use super::{ChartKind, Results, TIME};
use crate::error::UserError;

const FONT: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
const SIZE: (u32, u32) = (1000, 640);
/// How a method's name ends when its point is the setting a run chose, not a fixed one: the
/// chart crosses it.
pub const CHOSEN: &str = "(chosen)";

pub(crate) fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The font is a fixed, valid file: failing to parse it is a bug.
        if plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).is_err() {
            panic!("the embedded DejaVu Sans does not parse");
        }
    });
}

pub(crate) fn fail(e: impl std::fmt::Display) -> UserError {
    UserError::Message(format!("drawing the chart failed: {e}"))
}

/// A log axis's range around `values` (the positive ones), with a margin; `floor` is where the
/// zeros are drawn (below every positive value).
fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64, f64) {
    let v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
    let pos: Vec<f64> = v.iter().copied().filter(|&x| x > 0.0).collect();
    let (lo, hi) = match (pos.iter().copied().reduce(f64::min), pos.iter().copied().reduce(f64::max)) {
        (Some(lo), Some(hi)) => (lo, hi),
        _ => (1e-6, 1.0),
    };
    let hi = if hi <= lo { lo * 10.0 } else { hi };
    let floor = if v.iter().any(|&x| x <= 0.0) { lo / 4.0 } else { lo };
    (floor / 1.6, hi * 1.6, floor)
}

/// One method's line: its name, its points and which of them are on the Pareto front.
type Line = (String, Vec<(f64, f64)>, Vec<bool>);

/// The series' points in (x, y), one list per method in order of first appearance.
fn series(
    r: &Results,
    x: impl Fn(&super::Row) -> Option<f64>,
    y: impl Fn(&super::Row) -> f64,
    floor: f64,
) -> Vec<Line> {
    let mut out: Vec<Line> = Vec::new();
    for row in &r.rows {
        let Some(xv) = x(row) else { continue };
        let y = if y(row) > 0.0 { y(row) } else { floor };
        match out.iter_mut().find(|s| s.0 == row.method) {
            Some(s) => {
                s.1.push((xv, y));
                s.2.push(row.pareto);
            }
            None => out.push((row.method.clone(), vec![(xv, y)], vec![row.pareto])),
        }
    }
    out
}

/// A log axis's ticks over [lo, hi]: every m × 10^k (m = 1..9) inside it for the light grid, and
/// the labelled ones: all of them over up to 1.2 decades, m = 1, 2, 5 up to 4 decades, powers of
/// ten beyond (more labels collide). plotters' own log key points begin at the first power of ten
/// inside the range, so an axis from 150 to 4000 would be labelled only at 1000 and 2000.
fn log_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    let decades = (hi / lo).log10();
    let labelled = |m: u32| decades <= 1.2 || m == 1 || (decades <= 4.0 && (m == 2 || m == 5));
    let (mut bold, mut light) = (Vec::new(), Vec::new());
    let mut e = lo.log10().floor() as i32;
    while 10f64.powi(e) <= hi {
        for m in 1..=9u32 {
            let v = m as f64 * 10f64.powi(e);
            if (lo..=hi).contains(&v) {
                light.push(v);
                if labelled(m) {
                    bold.push(v);
                }
            }
        }
        e += 1;
    }
    (bold, light)
}

/// A log axis's tick label (the ticks are m × 10^k, m = 1..9).
fn log_label(v: f64) -> String {
    let e = v.log10().floor();
    let m = (v / 10f64.powf(e)).round();
    if (-3.0..=4.0).contains(&e) {
        format!("{:.*}", (-e).max(0.0) as usize, m * 10f64.powf(e))
    } else {
        format!("{m}e{e}")
    }
}

/// The chart of `r` as an image.
pub fn draw(title: &str, r: &Results) -> Result<image::RgbaImage, UserError> {
    register_font();
    let time_chart = r.chart == ChartKind::TimeError;
    let log_y = r.chart != ChartKind::Sweep { log_y: false };
    let x_of = |row: &super::Row| if time_chart { row.time_ms } else { Some(row.param) };
    let x_axis = if time_chart { TIME } else { r.param };
    let (x0, x1, _) = log_range(r.rows.iter().filter_map(x_of));
    let (x_bold, x_light) = log_ticks(x0, x1);
    let (y0, y1, floor) = if log_y {
        log_range(r.rows.iter().map(|row| row.error))
    } else {
        let top = r.rows.iter().map(|row| row.error).fold(0.0, f64::max);
        (0.0, if top > 0.0 { top * 1.08 } else { 1.0 }, 0.0)
    };
    let lines = series(r, x_of, |row| row.error, floor);
    let zero_note = if log_y && r.rows.iter().any(|row| row.error <= 0.0) {
        format!("  (0 drawn at {floor:.1e})")
    } else {
        String::new()
    };
    let y_desc = r.error.label() + if log_y { " (log)" } else { "" } + &zero_note;
    let n = lines.len();

    let mut buffer = vec![255u8; (SIZE.0 * SIZE.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(fail)?;
        // The legend goes in a strip below the chart, where it hides nothing.
        let entries = n + time_chart as usize;
        let rows = entries.div_ceil(3) as u32;
        let (plot, legend) = root.split_vertically(SIZE.1 - 12 - 24 * rows);
        // With the first extra quantity beside it (`Sweep2`), the error takes the left half.
        let twin = matches!(r.chart, ChartKind::Sweep2) && !r.extra.is_empty();
        let (plot, beside) = if twin {
            let (a, b) = plot.split_horizontally(SIZE.0 / 2);
            (a, Some(b))
        } else {
            (plot.clone(), None)
        };
        // The same drawing on either y axis (plotters types them apart).
        macro_rules! plot_on {
            ($y:expr, $y_label:expr) => {
                plot_on!(&plot, title, &lines, y_desc.clone(), $y, $y_label)
            };
            ($area:expr, $caption:expr, $lines:expr, $y_desc:expr, $y:expr, $y_label:expr) => {{
                let lines: &Vec<Line> = $lines;
                let mut chart = ChartBuilder::on($area)
                    .caption($caption, ("sans-serif", if twin { 16 } else { 22 }))
                    .margin(16)
                    .x_label_area_size(48)
                    .y_label_area_size(84)
                    .build_cartesian_2d(
                        (x0..x1).log_scale().with_key_points(x_bold.clone()).with_light_points(x_light.clone()),
                        $y,
                    )
                    .map_err(fail)?;
                chart
                    .configure_mesh()
                    .light_line_style(RGBColor(238, 238, 238))
                    .x_desc(x_axis.label() + " (log)")
                    .y_desc($y_desc)
                    .label_style(("sans-serif", 15))
                    .axis_desc_style(("sans-serif", 17))
                    .y_labels(30)
                    .x_label_formatter(&|v| log_label(*v))
                    .y_label_formatter(&$y_label)
                    .draw()
                    .map_err(fail)?;
                if time_chart {
                    // The front, fastest first: a broad grey band under the lines, and rings.
                    let mut front: Vec<(f64, f64)> = lines
                        .iter()
                        .flat_map(|s| s.1.iter().zip(&s.2).filter(|(_, &p)| p).map(|(&xy, _)| xy))
                        .collect();
                    front.sort_by(|a, b| a.0.total_cmp(&b.0));
                    let grey = RGBColor(150, 150, 150);
                    chart
                        .draw_series(LineSeries::new(front.iter().copied(), grey.mix(0.35).stroke_width(10)))
                        .map_err(fail)?;
                    chart.draw_series(front.iter().map(|&p| Circle::new(p, 8, BLACK.stroke_width(2)))).map_err(fail)?;
                }
                // Earlier lines wider, so that a line another one covers still shows at its sides.
                for (i, (name, points, _)) in lines.iter().enumerate() {
                    let colour = Palette99::pick(i).mix(1.0);
                    // A setting chosen for the run (the `shadow-map` study's `auto`): a cross
                    // over its point, to find it among the fixed settings.
                    if name.ends_with(CHOSEN) {
                        chart
                            .draw_series(points.iter().map(|&p| Cross::new(p, 12, colour.stroke_width(3))))
                            .map_err(fail)?;
                    }
                    let mut sorted = points.clone();
                    if !time_chart {
                        sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
                    }
                    let width = 2 + (n - 1 - i).min(6) as u32;
                    chart
                        .draw_series(LineSeries::new(sorted.iter().copied(), colour.stroke_width(width)))
                        .map_err(fail)?;
                    chart
                        .draw_series(points.iter().map(|&p| Circle::new(p, width + 2, colour.filled())))
                        .map_err(fail)?;
                }
                if time_chart {
                    // Each point's parameter value beside it: which setting it is.
                    let labels = r.rows.iter().filter_map(|row| {
                        let y = if row.error > 0.0 { row.error } else { floor };
                        let style = ("sans-serif", 12).into_font().color(&RGBColor(60, 60, 60));
                        row.time_ms.map(|t| {
                            EmptyElement::at((t, y)) + Text::new(format!("{}", row.param as f32), (7, -15), style)
                        })
                    });
                    chart.draw_series(labels).map_err(fail)?;
                }
            }};
        }
        if log_y {
            let (y_bold, y_light) = log_ticks(y0, y1);
            plot_on!((y0..y1).log_scale().with_key_points(y_bold).with_light_points(y_light), |v: &f64| log_label(*v));
        } else {
            plot_on!(y0..y1, |v: &f64| format!("{v:.2}"));
        }
        if let Some(area) = &beside {
            // The first extra quantity against the same parameter, on a log axis.
            let (e0, e1, efloor) = log_range(r.rows.iter().filter_map(|row| row.extra.first().copied()));
            let extra = series(r, x_of, |row| row.extra.first().copied().unwrap_or(0.0), efloor);
            let caption = format!("{} against {}", r.extra[0].name, r.param.name);
            let (e_bold, e_light) = log_ticks(e0, e1);
            let y = (e0..e1).log_scale().with_key_points(e_bold).with_light_points(e_light);
            plot_on!(area, caption, &extra, r.extra[0].label() + " (log)", y, |v: &f64| log_label(*v));
        }
        let mut keys: Vec<(String, ShapeStyle)> = Vec::new();
        if time_chart {
            keys.push(("Pareto front (ringed)".into(), RGBColor(150, 150, 150).mix(0.35).stroke_width(10)));
        }
        keys.extend(lines.iter().enumerate().map(|(i, s)| (s.0.clone(), Palette99::pick(i).mix(1.0).stroke_width(3))));
        for (i, (text, style)) in keys.iter().enumerate() {
            let (x, y) = (100 + 300 * (i as i32 % 3), 8 + 24 * (i as i32 / 3));
            legend.draw(&PathElement::new(vec![(x, y + 9), (x + 28, y + 9)], *style)).map_err(fail)?;
            legend.draw(&Text::new(text.clone(), (x + 36, y), ("sans-serif", 15))).map_err(fail)?;
        }
        root.present().map_err(fail)?;
    }
    let rgb = image::RgbImage::from_raw(SIZE.0, SIZE.1, buffer).ok_or_else(|| fail("buffer size"))?;
    Ok(image::DynamicImage::ImageRgb8(rgb).to_rgba8())
}

#[cfg(test)]
mod tests {
    use super::{log_label, log_ticks};

    #[test]
    fn log_axes_are_labelled_below_their_first_power_of_ten() {
        // plotters' own key points would label this axis at 1000 and 2000 only.
        let (bold, light) = log_ticks(100.8, 4800.0);
        assert_eq!(bold, [200.0, 500.0, 1000.0, 2000.0]);
        assert_eq!(light.first(), Some(&200.0));
        assert_eq!(light.len(), 8 + 4);
        // Under 1.2 decades every tick is labelled; beyond 4 only the powers of ten.
        assert_eq!(log_ticks(0.012, 0.05).0, [0.02, 0.03, 0.04, 0.05]);
        assert_eq!(log_ticks(3e-6, 0.2).0, [1e-5, 1e-4, 1e-3, 1e-2, 0.1]);
        assert_eq!(
            [0.02, 0.5, 200.0, 3e-5, 1e6].map(log_label),
            ["0.02".to_string(), "0.5".into(), "200".into(), "3e-5".into(), "1e6".into()]
        );
    }
}
