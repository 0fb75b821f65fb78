//! Correlated colour temperature (CCT): the temperature of the black body whose
//! chromaticity is nearest, in the CIE 1960 uv diagram, to the given one (CIE 015:2004 §9.5).

use std::sync::OnceLock;

use super::blackbody::{blackbody_xy, MAX_KELVIN, MIN_KELVIN};
use super::chromaticity::{check_xy, xy_to_uv1960};
use super::ColourError;

/// A correlated colour temperature and the signed distance from the locus.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Cct {
    /// Temperature of the nearest black body, K.
    pub kelvin: f64,
    /// Distance from the Planckian locus in CIE 1960 uv, positive above it (greener),
    /// negative below (pinker). CIE 015 calls a CCT meaningless beyond |Duv| = 0.05.
    pub duv: f64,
}

/// |Duv| beyond which CIE 015:2004 says a CCT should not be quoted.
pub const MAX_MEANINGFUL_DUV: f64 = 0.05;

const MIRED_STEP: f64 = 1.0;

fn locus_uv(mired: f64) -> [f64; 2] {
    // Only called with mireds inside [1e6/MAX_KELVIN, 1e6/MIN_KELVIN], so always Ok.
    blackbody_xy(1e6 / mired).map_or([f64::NAN; 2], xy_to_uv1960)
}

fn mired_range() -> (f64, f64) {
    (1e6 / MAX_KELVIN, 1e6 / MIN_KELVIN)
}

/// The locus tabulated every mired (10 to 1000), computed once, for the coarse search.
fn locus_table() -> &'static [(f64, [f64; 2])] {
    static TABLE: OnceLock<Vec<(f64, [f64; 2])>> = OnceLock::new();
    TABLE.get_or_init(|| {
        let (lo, hi) = mired_range();
        let n = ((hi - lo) / MIRED_STEP).round() as usize;
        (0..=n)
            .map(|i| {
                let m = lo + MIRED_STEP * i as f64;
                (m, locus_uv(m))
            })
            .collect()
    })
}

fn dist2(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)
}

/// CCT by direct minimisation of the uv distance to the exactly integrated locus:
/// a scan of the 1-mired table brackets the minimum, then golden-section search on the
/// reciprocal temperature (in which the locus is nearly uniformly parametrised) narrows it
/// to 1e-9 mired — far below the 0.001 mired that 0.5 K is at 20000 K. This is the
/// "search on the locus" alternative to Robertson's tables, with none of their
/// interpolation error. Errors if the nearest point is an end of 1000–100000 K.
pub fn cct(xy: [f64; 2]) -> Result<Cct, ColourError> {
    let xy = check_xy(xy)?;
    let p = xy_to_uv1960(xy);
    let table = locus_table();
    let (best, _) = table.iter().enumerate().map(|(i, (_, uv))| (i, dist2(p, *uv))).fold((0, f64::INFINITY), |a, b| {
        if b.1 < a.1 {
            b
        } else {
            a
        }
    });
    if best == 0 || best == table.len() - 1 {
        return Err(ColourError::CctOutOfRange { x: xy[0], y: xy[1] });
    }
    let f = |m: f64| dist2(p, locus_uv(m));
    let mired = golden_section_min(f, table[best - 1].0, table[best + 1].0, 1e-9);
    let on_locus = locus_uv(mired);
    // Sign of Duv: side of the locus, from the cross product of its direction of
    // increasing mired (towards red) with the offset of the point.
    let ahead = locus_uv(mired + 1e-3);
    let (t, d) = ([ahead[0] - on_locus[0], ahead[1] - on_locus[1]], [p[0] - on_locus[0], p[1] - on_locus[1]]);
    let side = if t[0] * d[1] - t[1] * d[0] >= 0.0 { 1.0 } else { -1.0 };
    Ok(Cct { kelvin: 1e6 / mired, duv: side * dist2(p, on_locus).sqrt() })
}

/// Minimum of a unimodal `f` on [a, b] by golden-section search, to an interval of `tol`.
fn golden_section_min(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64, tol: f64) -> f64 {
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let (mut c, mut d) = (b - r * (b - a), a + r * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    while b - a > tol {
        if fc < fd {
            (b, d, fd) = (d, c, fc);
            c = b - r * (b - a);
            fc = f(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + r * (b - a);
            fd = f(d);
        }
    }
    (a + b) / 2.0
}

/// McCamy's cubic approximation (McCamy 1992, Color Res. Appl. 17(2):142–144):
/// n = (x − 0.3320)/(y − 0.1858), CCT = −449n³ + 3525n² − 6823.3n + 5520.33.
/// Fast; against the integrated locus it is off by up to 10 K from 2856 K to 6504 K
/// (worst near 3600 K) and by 2900 K at 20000 K (measured in tests/colour.rs).
pub fn mccamy_cct(xy: [f64; 2]) -> Result<f64, ColourError> {
    let [x, y] = check_xy(xy)?;
    let n = (x - 0.3320) / (y - 0.1858);
    let t = ((-449.0 * n + 3525.0) * n - 6823.3) * n + 5520.33;
    if t.is_finite() && t > 0.0 {
        Ok(t)
    } else {
        Err(ColourError::CctOutOfRange { x, y })
    }
}
