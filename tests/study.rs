//! `ashlar study --quick` on lavapipe with validation on: every study writes its CSV (units in the
//! header), its JSON (device, driver, build, reference) and its chart, and the measurements show
//! the facts each study exists to show: error falls with spp, with a smaller `--max-error` and
//! with more MSAA samples; the stable sphere stays below the textbook one beyond 10³ radii;
//! mipmaps and anisotropy cut minification aliasing; more shadow rays per light cut the area
//! light's noise; the GPU's torus solver holds where Ferrari's closed form fails.

mod common;

use std::collections::BTreeMap;
use std::path::Path;

use common::{ashlar, stderr};
use serde_json::Value;

const STUDIES: [&str; 13] = [
    "sampling",
    "raster-aa",
    "methods",
    "tessellation",
    "filtering",
    "area-light",
    "sphere",
    "torus",
    "shadow-offset",
    "depth",
    "cct",
    "shadow-map",
    "shadow-bias",
];

/// (method, parameter) → error, in the order written.
fn rows(json: &Value) -> Vec<(String, f64, f64)> {
    json["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            (r["method"].as_str().unwrap().to_string(), r["param"].as_f64().unwrap(), r["error"].as_f64().unwrap())
        })
        .collect()
}

/// One method's errors by parameter.
fn line(json: &Value, method: &str) -> BTreeMap<u64, f64> {
    let line: BTreeMap<u64, f64> =
        rows(json).into_iter().filter(|r| r.0 == method).map(|(_, p, e)| (p.to_bits(), e)).collect();
    assert!(!line.is_empty(), "no rows for {method}");
    line
}

fn error_at(json: &Value, method: &str, param: f64) -> f64 {
    *line(json, method).get(&param.to_bits()).unwrap_or_else(|| panic!("{method} has no row at {param}"))
}

fn read(dir: &Path, name: &str) -> Value {
    let path = dir.join(format!("{name}.json"));
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))).unwrap()
}

#[test]
fn quick_studies_write_their_files_and_show_the_expected_trades() {
    let dir = std::env::temp_dir().join(format!("ashlar-study-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let started = std::time::Instant::now();
    let out = ashlar(&["study", "--quick", "--out", dir.to_str().unwrap()]);
    let seconds = started.elapsed().as_secs_f64();
    eprintln!("ashlar study --quick: {seconds:.0} s\n{}", stderr(&out));
    assert!(out.status.success(), "ashlar study --quick failed ({:?})", out.status);
    assert!(stderr(&out).contains("study sampling: [1/"), "no progress line");

    for name in STUDIES {
        let csv = std::fs::read_to_string(dir.join(format!("{name}.csv"))).unwrap();
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(header[0], "method", "{name}: {header:?}");
        assert_eq!(header[2], "time [ms]", "{name}: {header:?}");
        assert!(
            header[1..header.len() - 1].iter().all(|h| h.ends_with(']')),
            "{name}: a column without a unit: {header:?}"
        );
        let json = read(&dir, name);
        assert_eq!(lines.count(), json["rows"].as_array().unwrap().len(), "{name}: CSV and JSON rows differ");
        assert!(json["device"]["name"].as_str().is_some_and(|d| !d.is_empty()), "{name}: no device");
        assert!(json["device"]["driver_name"].is_string() && json["device"]["api_version"].is_string(), "{name}");
        assert_eq!(json["build"]["ashlar_version"], env!("CARGO_PKG_VERSION"), "{name}");
        assert!(json["reference"].as_str().is_some_and(|r| !r.is_empty()), "{name}: no reference");
        let png = image::open(dir.join(format!("{name}.png"))).unwrap_or_else(|e| panic!("{name}.png: {e}"));
        assert_eq!((png.width(), png.height()), (1000, 640), "{name}.png");
        // A chart is more than a blank page: lines in several colours.
        let colours: std::collections::HashSet<[u8; 4]> = png.to_rgba8().pixels().map(|p| p.0).collect();
        assert!(colours.len() > 20, "{name}.png has {} colours", colours.len());
    }

    // sampling: every strategy but centre gets better with more samples.
    let sampling = read(&dir, "sampling");
    for method in ["grid", "random", "poisson", "jittered", "adaptive"] {
        let (e1, e4, e16) =
            (error_at(&sampling, method, 1.0), error_at(&sampling, method, 4.0), error_at(&sampling, method, 16.0));
        eprintln!("sampling {method}: mean FLIP {e1:.4} (1 spp) {e4:.4} (4) {e16:.4} (16)");
        assert!(e1 > e4 && e4 > e16, "{method}: error does not fall with spp: {e1} {e4} {e16}");
    }

    // tessellation: a finer bound is closer to the analytic shapes, and costs triangles.
    let tess = read(&dir, "tessellation");
    let t: Vec<(f64, f64, f64)> = tess["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| (r["param"].as_f64().unwrap(), r["error"].as_f64().unwrap(), r["extra"][0].as_f64().unwrap()))
        .collect();
    eprintln!("tessellation (max error px, mean FLIP, triangles): {t:?}");
    for w in t.windows(2) {
        assert!(w[0].0 > w[1].0, "bounds in decreasing order");
        assert!(w[1].1 < w[0].1, "error does not fall with a smaller --max-error: {w:?}");
        assert!(w[1].2 > w[0].2, "a finer bound should cost triangles: {w:?}");
    }

    // raster-aa: MSAA 4 beats no MSAA, and supersampling falls with every step.
    let aa = read(&dir, "raster-aa");
    let (m1, m4) = (error_at(&aa, "MSAA", 1.0), error_at(&aa, "MSAA", 4.0));
    eprintln!("raster-aa: MSAA 1 {m1:.4}, MSAA 4 {m4:.4}; SSAA {:?}", line(&aa, "SSAA").values().collect::<Vec<_>>());
    assert!(m4 < m1, "MSAA 4 ({m4}) is no better than 1 ({m1})");
    let ssaa: Vec<f64> = [1.0, 4.0, 9.0, 16.0].iter().map(|&n| error_at(&aa, "SSAA", n)).collect();
    assert!(ssaa.windows(2).all(|w| w[1] < w[0]), "SSAA error does not fall with k: {ssaa:?}");

    // sphere: the stable form below the textbook one from 10³ to 10⁶ radii. (At 10⁷ radii an f32
    // direction cannot aim within a unit sphere's radius, ε·10⁷ ≈ 1, and both fail.)
    let sphere = read(&dir, "sphere");
    for d in [1e3, 1e4, 1e5, 1e6] {
        let (naive, stable) = (error_at(&sphere, "naive (notes' quadratic)", d), error_at(&sphere, "stable", d));
        eprintln!("sphere at {d:e} radii: relative t error naive {naive:.3e}, stable {stable:.3e}");
        assert!(stable < naive, "at {d:e} radii the stable sphere ({stable}) is not below the naive one ({naive})");
        assert!(stable < 1e-5, "stable at {d:e} radii: {stable}");
    }

    // shadow-offset: the robust offset never makes acne; ε = 1e-4 does in a scene 10⁴ large.
    let offset = read(&dir, "shadow-offset");
    assert!(line(&offset, "robust offset").values().all(|&e| e == 0.0), "acne with the robust offset");
    assert!(error_at(&offset, "fixed ε = 1e-4", 1e4) > 0.01, "the fixed offset should fail at scale 1e4");

    // shadow-map: every filter's error against the ray tracer falls from 256 to 1024 texels
    // (quick), and every shadowed setting is closer to it than no shadows at all.
    let shadow = read(&dir, "shadow-map");
    let off = error_at(&shadow, "shadows off", 256.0);
    for method in ["hard", "PCF 3x3", "PCSS", "PCF 3x3, 2 cascades", "PCF 3x3, 4 cascades"] {
        let (e256, e1024) = (error_at(&shadow, method, 256.0), error_at(&shadow, method, 1024.0));
        eprintln!("shadow-map {method}: mean FLIP {e256:.4} (256) {e1024:.4} (1024), shadows off {off:.4}");
        assert!(e1024 < e256, "{method}: error grows with resolution: {e256} {e1024}");
        assert!(e256 < off, "{method}: no closer than no shadows ({e256} against {off})");
    }
    // shadow-bias: a constant bias of 16 leaves acne over the grazing plane at every scale, where
    // slope-scaled bias with normal offset has none; a constant bias large enough lifts the
    // resting sphere's shadow off its contact.
    let bias = read(&dir, "shadow-bias");
    for scale in ["1e-2", "1e2"] {
        let acne = |m: &str| error_at(&bias, &format!("{m}: acne, scale {scale}"), 16.0);
        let (constant, slope) = (acne("constant only"), acne("slope + normal offset"));
        eprintln!("shadow-bias scale {scale}, bias 16: acne pixels constant {constant}, slope + normal {slope}");
        assert!(
            constant > 1000.0 && slope == 0.0,
            "scale {scale}: acne {constant} (constant), {slope} (slope + normal)"
        );
        let gap = error_at(&bias, &format!("constant only: gap, scale {scale}"), 4194304.0);
        assert!(gap > 10.0, "scale {scale}: a constant bias of 4e6 should lift the shadow ({gap} pixels)");
    }

    // depth: planes 10% of the distance apart always resolve; 32-bit float reverse-Z resolves
    // what standard 24-bit cannot.
    let depth = read(&dir, "depth");
    for (method, _, e) in rows(&depth).iter().filter(|r| r.1 == 0.1) {
        assert_eq!(*e, 0.0, "{method}: planes 10% apart fight");
    }
    assert!(error_at(&depth, "D32F reverse-Z near 0.1", 1e-5) < error_at(&depth, "D24 standard near 0.1", 1e-5));

    // cct: the search is exact to a millikelvin; McCamy's cubic is off by hundreds at 25000 K.
    let cct = read(&dir, "cct");
    assert!(line(&cct, "search on the locus").values().all(|&e| e < 1e-3), "the CCT search is off");
    let mccamy = line(&cct, "McCamy 1992");
    assert!(*mccamy.values().last().unwrap() > 100.0, "McCamy at 25000 K: {mccamy:?}");
    filtering_area_light_and_torus(&dir);
    let _ = std::fs::remove_dir_all(&dir);
}

/// One row's `extra[i]` (a band's error, a count).
fn extra_at(json: &Value, method: &str, param: f64, i: usize) -> f64 {
    let row =
        json["rows"].as_array().unwrap().iter().find(|r| r["method"] == method && r["param"].as_f64() == Some(param));
    row.unwrap_or_else(|| panic!("{method} has no row at {param}"))["extra"][i].as_f64().unwrap()
}

fn filtering_area_light_and_torus(dir: &Path) {
    // filtering, against 256 point samples a pixel of the unfiltered texture: without mipmaps,
    // nearest and bilinear alias where the texture is minified (lavapipe, 96²: mean FLIP 0.082
    // and 0.061 against trilinear's 0.042; at 16–64 texels a pixel 0.239 against 0.184);
    // anisotropic ×16 beats trilinear where the footprint is long (Mesa 25: 0.037 against 0.088
    // at 4–16 texels a pixel, 0.084 against 0.184 at 16–64), and ×16 beats ×4 there. Past 64
    // texels a pixel the footprint is longer than 16 samples reach, and Mesa 25 under-filters
    // it (0.071 against trilinear's 0.064: docs/studies.md#filtering), so that band is shown, not
    // asserted.
    let f = read(dir, "filtering");
    let trilinear = error_at(&f, "trilinear", 1.0);
    let band = |m: &str, p: f64, i: usize| extra_at(&f, m, p, i);
    for m in ["nearest, no mipmaps", "bilinear, no mipmaps"] {
        let (e, far) = (error_at(&f, m, 1.0), band(m, 1.0, 2));
        eprintln!("filtering {m}: mean FLIP {e:.4} (trilinear {trilinear:.4}), at 16-64 texels/px {far:.4}");
        assert!(e > 1.3 * trilinear, "{m} ({e}) should alias well above trilinear ({trilinear})");
        assert!(far > 1.2 * band("trilinear", 1.0, 2), "{m} at 16-64 texels/px: {far}");
    }
    for (i, texels) in [(1, "4-16"), (2, "16-64"), (3, "64+")] {
        let (x16, x4, tri) = (band("anisotropic", 16.0, i), band("anisotropic", 4.0, i), band("trilinear", 1.0, i));
        eprintln!("filtering at {texels} texels/px: anisotropic ×16 {x16:.4}, ×4 {x4:.4}, trilinear {tri:.4}");
        if i < 3 {
            assert!(x16 < 0.8 * tri, "anisotropic ×16 ({x16}) should beat trilinear ({tri}) at {texels} texels/px");
            assert!(x16 <= x4, "anisotropic ×16 ({x16}) should be no worse than ×4 ({x4}) at {texels} texels/px");
        }
    }

    // area-light: the error falls with camera samples and with shadow samples per light.
    let a = read(dir, "area-light");
    let lines = ["1 shadow ray per light", "4 shadow rays per light", "16 shadow rays per light"];
    for (i, l) in lines.iter().enumerate() {
        let e: Vec<f64> = [1.0, 4.0, 16.0].iter().map(|&spp| error_at(&a, l, spp)).collect();
        eprintln!("area-light {l}: relative RMSE at 1, 4, 16 spp {e:?}");
        assert!(e.windows(2).all(|w| w[1] < 0.8 * w[0]), "{l}: error does not fall with spp: {e:?}");
        if i > 0 {
            let fewer = error_at(&a, lines[i - 1], 1.0);
            assert!(e[0] < 0.8 * fewer, "{l} at 1 spp ({}) is no better than {} ({fewer})", e[0], lines[i - 1]);
        }
    }

    // torus: the GPU's solver gets at most one of the 256 rays wrong (a silhouette ray) to 10⁴
    // radii at every angle, down to grazing (lavapipe, quick: none to 10⁵, 5–7 % at 10⁶);
    // Ferrari's closed form, in f64, gets more than 5 % wrong at 10⁴ radii (lavapipe: 66–76 %).
    let t = read(dir, "torus");
    for angle in ["60°", "10°", "1° (grazing)"] {
        for d in [1.9952623149688795, 10.0, 100.0, 1000.0, 1e4] {
            let gpu = error_at(&t, &format!("GPU robust f32, {angle}"), d);
            assert!(gpu <= 1.0 / 256.0, "GPU at {angle}, {d} radii: {gpu} of the rays wrong");
        }
        let ferrari = error_at(&t, &format!("Ferrari f64, {angle}"), 1e4);
        eprintln!("torus at 1e4 radii, {angle}: Ferrari wrong {ferrari:.3}");
        assert!(ferrari > 0.05, "Ferrari at {angle}, 1e4 radii: {ferrari}");
    }
}

/// The global `--device` picks the study's device, and the JSON names it; an unknown one is
/// refused by name.
#[test]
fn study_runs_on_the_chosen_device_and_names_it() {
    let dir = std::env::temp_dir().join(format!("ashlar-study-device-{}", std::process::id()));
    let out = ashlar(&["--device", "llvmpipe", "study", "cct", "--quick", "--out", dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    let json = read(&dir, "cct");
    assert!(json["device"]["name"].as_str().unwrap().contains("llvmpipe"), "{}", json["device"]);
    let out = ashlar(&["study", "cct", "--quick", "--device", "no-such-gpu", "--out", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("no-such-gpu"), "{}", stderr(&out));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn study_names_are_listed_and_unknown_ones_refused() {
    let out = ashlar(&["study", "--list"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for name in STUDIES {
        assert!(text.lines().any(|l| l.starts_with(name)), "--list lacks {name}:\n{text}");
    }
    let out = ashlar(&["study", "samplng", "--quick"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("unknown study 'samplng'"), "{}", stderr(&out));
}
