//! The ray tracer's sampling strategies on lavapipe with validation on: each one's golden, their
//! convergence towards a 1024-spp reference, and adaptive sampling from the command line.

mod common;

use ashlar::raytrace::gpu::TraceOptions;
use ashlar::scene::Scene;
use common::{assert_gap, assert_golden, rmse, scene, with_device};

/// Edges everywhere: a fine checkerboard and a torus, for the sampling strategies.
const EDGES: &str = include_str!("scenes/edges.toml");

const STRATEGIES: [&str; 6] = ["centre", "grid", "random", "poisson", "jittered", "adaptive"];

fn edge_render(d: &ashlar::vk::Device, s: &Scene, aa: &str, spp: u32, w: u32, h: u32) -> image::RgbaImage {
    let opts = TraceOptions { aa: aa.parse().unwrap(), spp, seed: 7, threshold: 1e-5, ..TraceOptions::default() };
    common::trace(d, s, w, h, &opts).unwrap()
}

#[test]
fn each_sampling_strategy_matches_golden() {
    let s = scene(EDGES);
    let images: Vec<image::RgbaImage> =
        with_device(|d| STRATEGIES.iter().map(|aa| edge_render(d, &s, aa, 16, 96, 72)).collect());
    for (aa, img) in STRATEGIES.iter().zip(&images) {
        assert_golden(&format!("rt-aa-{aa}"), img);
    }
    // Each strategy's golden tells it from every other strategy at the same spp.
    for i in 0..STRATEGIES.len() {
        for j in i + 1..STRATEGIES.len() {
            let (a, b) = (format!("rt-aa-{}", STRATEGIES[i]), format!("rt-aa-{}", STRATEGIES[j]));
            assert_gap(&format!("{a} vs {b}"), &images[i], &images[j], &[&a, &b]);
        }
    }
}

#[test]
fn sampling_error_falls_with_more_samples_and_jittered_beats_random() {
    let s = scene(EDGES);
    let (w, h) = (48, 36);
    let errors = with_device(|d| {
        let reference = edge_render(d, &s, "jittered", 1024, w, h);
        STRATEGIES
            .iter()
            .map(|aa| [4, 16, 64].map(|spp| rmse(&reference, &edge_render(d, &s, aa, spp, w, h))))
            .collect::<Vec<_>>()
    });
    for (aa, e) in STRATEGIES.iter().zip(&errors) {
        eprintln!("convergence {aa:>9}: RMSE vs 1024-spp jittered at 4/16/64 spp: {:.3} {:.3} {:.3}", e[0], e[1], e[2]);
    }
    for (aa, e) in STRATEGIES.iter().zip(&errors).skip(1) {
        assert!(e[2] < e[0], "{aa}: 64 spp ({}) not better than 4 ({})", e[2], e[0]);
        assert!(e[1] < e[0] * 1.05, "{aa}: 16 spp ({}) worse than 4 ({})", e[1], e[0]);
    }
    let (random16, jittered16) = (errors[2][1], errors[4][1]);
    assert!(jittered16 < random16, "jittered {jittered16} vs random {random16} at 16 spp");
}

/// The samplers beyond the notes on the GPU: correlated multi-jittered, Owen-scrambled Sobol' and
/// zsobol converge faster than jittered. RMSE (8-bit levels) against a 4096-spp jittered
/// reference of the edge scene, at 4 to 256 spp: each falls with more samples, and at 64 and 256
/// spp each is below jittered's (the shader computes the positions of src/sampling/cmj.rs,
/// sobol.rs and zsobol.rs; the stratification itself is tested on the CPU in tests/sampling.rs).
/// The slope of log RMSE against log spp is printed.
#[test]
fn samplers_beyond_the_notes_converge_faster_than_jittered() {
    let s = scene(EDGES);
    let (w, h) = (48, 36);
    let spps = [4u32, 16, 64, 256];
    let strategies = ["jittered", "cmj", "sobol", "zsobol"];
    let errors = with_device(|d| {
        let opts = TraceOptions { aa: "jittered".parse().unwrap(), spp: 4096, seed: 0x5eed, ..Default::default() };
        let reference = common::trace(d, &s, w, h, &opts).unwrap();
        strategies
            .iter()
            .map(|aa| spps.map(|spp| rmse(&reference, &edge_render(d, &s, aa, spp, w, h))))
            .collect::<Vec<_>>()
    });
    for (aa, e) in strategies.iter().zip(&errors) {
        let slope = (e[3] / e[0]).ln() / (spps[3] as f64 / spps[0] as f64).ln();
        eprintln!(
            "convergence {aa:>9}: RMSE vs 4096-spp jittered at 4/16/64/256 spp: {:.3} {:.3} {:.3} {:.3}, slope {slope:.2}",
            e[0], e[1], e[2], e[3]
        );
        assert!(e[1] < e[0] && e[2] < e[1] && e[3] < e[2], "{aa}: {e:?}");
    }
    let jittered = &errors[0];
    for (aa, e) in strategies.iter().zip(&errors).skip(1) {
        for k in [2, 3] {
            assert!(e[k] < jittered[k], "{aa} at {} spp: {} not below jittered's {}", spps[k], e[k], jittered[k]);
        }
    }
}

/// Soft shadows: a sphere and a cylinder under a rectangle and a spherical area light.
const SOFT: &str = include_str!("scenes/soft.toml");

/// RMS over `size` × `size` blocks (from pixel `offset` in each axis) of the blocks' mean error
/// (8-bit levels, all three channels): the error left after a box low-pass, which white noise
/// keeps 1/size of and blue noise less.
fn block_error(reference: &image::RgbaImage, test: &image::RgbaImage, size: u32, offset: u32) -> f64 {
    let (w, h) = ((reference.width() - offset) / size, (reference.height() - offset) / size);
    let mut sum = 0.0;
    for by in 0..h {
        for bx in 0..w {
            for c in 0..3 {
                let mut e = 0.0;
                for y in offset + by * size..offset + (by + 1) * size {
                    for x in offset + bx * size..offset + (bx + 1) * size {
                        e += test.get_pixel(x, y)[c] as f64 - reference.get_pixel(x, y)[c] as f64;
                    }
                }
                sum += (e / (size * size) as f64).powi(2);
            }
        }
    }
    (sum / (w * h * 3) as f64).sqrt()
}

/// zsobol's error is blue noise (Ahmed & Wonka 2020): at 1 and 4 spp of the soft-shadow scene,
/// against a 1024-spp CMJ reference, its per-pixel RMSE is about sobol's (each pixel's
/// variance is the same), but the error left in 4 × 4 block means (aligned with the Z order's
/// quads, and offset by 2 pixels across them) is a fraction of it, where
/// neighbouring pixels' errors cancel, and so is mean FLIP, whose contrast-sensitivity filter
/// averages neighbours the same way. Three seeds each.
#[test]
fn zsobol_error_is_blue_noise() {
    let s = scene(SOFT);
    let (w, h) = (128, 96);
    let render = |d: &ashlar::vk::Device, aa: &str, spp: u32, seed: u32| {
        let opts = TraceOptions { aa: aa.parse().unwrap(), spp, seed, ..TraceOptions::default() };
        common::trace(d, &s, w, h, &opts).unwrap()
    };
    let (reference, images) = with_device(|d| {
        let reference = render(d, "cmj", 1024, 99);
        let images: Vec<_> = [1u32, 4]
            .into_iter()
            .flat_map(|spp| (1..=3u32).map(move |seed| (spp, seed)))
            .map(|(spp, seed)| (spp, render(d, "sobol", spp, seed), render(d, "zsobol", spp, seed)))
            .collect();
        (reference, images)
    });
    // zsobol / Sobol' per seed: [RMSE, block error, offset block error, FLIP], averaged over the
    // seeds per spp.
    let mut ratios = [[0.0f64; 4]; 2];
    for (spp, sobol, zsobol) in &images {
        let [r0, r1] = [sobol, zsobol].map(|i| rmse(&reference, i));
        let [b0, b1] = [sobol, zsobol].map(|i| block_error(&reference, i, 4, 0));
        // Blocks that straddle the Z order's aligned quads: the low-pass, not the construction.
        let [s0, s1] = [sobol, zsobol].map(|i| block_error(&reference, i, 4, 2));
        let [f0, f1] = [sobol, zsobol].map(|i| ashlar::colour::compare::mean_flip(&reference, i));
        eprintln!(
            "{spp} spp: RMSE sobol {r0:.2} zsobol {r1:.2} ({:.2}); 4×4 block error {b0:.2} {b1:.2} ({:.2}), \
             offset by 2 {s0:.2} {s1:.2} ({:.2}); FLIP {f0:.4} {f1:.4} ({:.2})",
            r1 / r0,
            b1 / b0,
            s1 / s0,
            f1 / f0
        );
        let at = &mut ratios[(*spp == 4) as usize];
        for (a, r) in at.iter_mut().zip([r1 / r0, b1 / b0, s1 / s0, f1 / f0]) {
            *a += r / 3.0;
        }
    }
    // Measured (three seeds; docs/bench.md): at 1 spp RMSE 1.03-1.06, block error 0.64-0.81
    // (offset 0.80-0.87), FLIP 0.75-0.76; at 4 spp FLIP 0.83-0.92. The seeds are fixed, so the
    // bounds leave room for another driver's or CPU's roundings to move the noise, not for seeds.
    let [one, four] = ratios;
    assert!((0.9..1.15).contains(&one[0]), "1 spp: RMSE zsobol / sobol {:.2}, not about 1", one[0]);
    assert!(one[1] < 0.9, "1 spp: 4×4 block error zsobol / sobol {:.2}: no blue noise", one[1]);
    assert!(one[2] < 0.95, "1 spp: offset 4×4 block error zsobol / sobol {:.2}: no blue noise", one[2]);
    assert!(one[3] < 0.85, "1 spp: FLIP zsobol / sobol {:.2}", one[3]);
    assert!(four[3] < 0.97, "4 spp: FLIP zsobol / sobol {:.2}", four[3]);
}

#[test]
fn cli_renders_with_raytrace_and_reports_adaptive_rays() {
    let out = std::env::temp_dir().join(format!("ashlar-rt-cli-{}.png", std::process::id()));
    let o = common::ashlar(&[
        "render",
        "--method",
        "raytrace",
        "--aa",
        "adaptive",
        "--spp",
        "16",
        "--width",
        "64",
        "--height",
        "48",
        "-o",
        out.to_str().unwrap(),
    ]);
    let err = common::stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("camera rays per pixel"), "{err}");
    let img = image::open(&out).unwrap();
    assert_eq!((img.width(), img.height()), (64, 48));
    let bad = common::ashlar(&["render", "--method", "raytrace", "--aa", "bogus"]);
    assert_eq!(bad.status.code(), Some(1), "an unknown strategy is a usage error, status 1");
    let _ = std::fs::remove_file(out);
}
