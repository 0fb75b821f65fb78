//! Shadow maps in the rasterizer (issue 13), on lavapipe with validation on: the shadow falls
//! where the ray tracer's shadow rays put it, a lit plane at grazing light has no acne, and an
//! object resting on the ground has no gap between it and its shadow at the default bias.
//!
//! A pixel is "shadowed" when it is darker than the same scene rasterized with `--shadows off`
//! (src/raster/shadow/measure.rs says why that needs no threshold on the shading).

mod common;

use ashlar::raster::pass::RasterOptions;
use ashlar::raster::shadow::measure::{bias_scene, ground_and_sphere, Mask};
use ashlar::raster::shadow::{ShadowFilter, ShadowOptions};
use ashlar::raytrace::gpu::TraceOptions;
use ashlar::scene::Scene;
use common::with_device;

const W: u32 = 160;
const H: u32 = 120;

/// A grey ground (4 × 4) and a blue sphere of radius 0.5 at `sphere`, lit by `light` (a
/// `[[light]]` table's keys): ashlar::raster::shadow::measure's scene at scale 1.
fn sphere_at(light: &str, sphere: [f64; 3]) -> Scene {
    ground_and_sphere(light, sphere, [0.0, 3.0, 5.0], [0.0, 0.4, 0.0], 1.0).unwrap()
}

/// The sphere above the ground's centre at height `sphere_y`.
fn sphere_over_plane(light: &str, sphere_y: f64) -> Scene {
    sphere_at(light, [0.0, sphere_y, 0.0])
}

const DIRECTIONAL: &str = r#"
    kind = "directional"
    direction = [-0.5, -1.0, -0.3]
    intensity = 1.0
"#;

const POINT: &str = r#"
    kind = "point"
    position = [1.2, 3.0, 0.8]
    intensity = 10.0
"#;

fn raster(d: &ashlar::vk::Device, s: &Scene, shadow: ShadowOptions) -> image::RgbaImage {
    let options = RasterOptions { shadow, ..Default::default() };
    common::raster(d, s, W, H, &options).unwrap()
}

fn traced(d: &ashlar::vk::Device, s: &Scene) -> image::RgbaImage {
    common::trace(d, s, W, H, &TraceOptions::default()).unwrap()
}

/// The shadowed pixels of `img` (ashlar::raster::shadow::measure: darker than `unshadowed`).
fn shadow_mask(img: &image::RgbaImage, unshadowed: &image::RgbaImage) -> Mask {
    Mask::shadowed(img, unshadowed)
}

/// Only the grey ground's pixels of `mask` (the unshadowed picture's grey ones), the rest false.
/// The sphere is left out: near its terminator a tessellated sphere's facets that face away
/// from the light while their interpolated normals still face it are shadowed by the facets
/// in front (the "shadow terminator" problem of shadow maps on meshes), where the ray tracer's
/// exact sphere is lit; that is a known failure of the method, not a misplaced shadow.
fn on_ground(mask: Mask, unshadowed: &image::RgbaImage) -> Mask {
    mask.only(unshadowed, |p| (p[0] as i32 - p[2] as i32).abs() < 4)
}

/// How many pixels the two masks disagree on away from the reference's shadow edges (more than
/// one pixel from them), and how many pixels the reference shadows.
fn mask_mismatch(reference: &Mask, test: &Mask) -> (usize, usize) {
    (reference.mismatch(test), reference.count())
}

/// The shadow of a sphere over a plane, from a directional and from a point light (a cube map's
/// faces), falls on the same pixels of the ground in the rasterizer as in the ray tracer, up to
/// one pixel at its edges, with hard and PCF filtering. Without shadow maps (the rasterizer before them, and
/// `--shadows off` now) it fails: no pixel is shadowed.
#[test]
fn a_shadow_falls_where_the_ray_tracer_puts_it() {
    with_device(|d| {
        for (name, light) in [("directional", DIRECTIONAL), ("point", POINT)] {
            let s = sphere_over_plane(light, 1.0);
            let off = raster(d, &s, ShadowOptions::off());
            let reference = on_ground(shadow_mask(&traced(d, &s), &off), &off);
            let shadowed = reference.count();
            assert!(shadowed > 150, "{name}: the ray tracer's shadow covers {shadowed} pixels");
            let (wrong, _) = mask_mismatch(&reference, &shadow_mask(&off, &off));
            assert!(wrong > 150, "{name}: without shadow maps the masks must differ ({wrong})");
            for filter in [ShadowFilter::Hard, ShadowFilter::Pcf] {
                let img = raster(d, &s, ShadowOptions { filter, ..Default::default() });
                let (wrong, of) = mask_mismatch(&reference, &on_ground(shadow_mask(&img, &off), &off));
                eprintln!("{name} {filter:?}: {wrong} pixels off by more than one pixel (of {of} shadowed)");
                assert_eq!(wrong, 0, "{name} {filter:?}: the shadow map's shadow is not where the ray tracer's is");
            }
        }
    });
}

/// A plane lit at grazing incidence (10° above the horizon) by a directional light that casts
/// shadows: no pixel of it is darker than without shadow maps, at shadow-map resolutions from
/// 256 to 4096. The same light with every bias off (constant, slope-scaled, normal offset)
/// shows acne on a large part of the plane, so the check can see it.
#[test]
fn no_acne_on_a_lit_plane_at_grazing_light() {
    // The `shadow-bias` study's grazing scene at scale 1: the sphere is far off to the side (out
    // of the picture) so that the scene has two objects; `shadows = true` says so anyway.
    let s = bias_scene(true, 1.0).unwrap();
    with_device(|d| {
        let off = raster(d, &s, ShadowOptions::off());
        let lit = off.pixels().filter(|p| p[0] > 30).count();
        assert!(lit > (W * H / 3) as usize, "the plane fills much of the picture ({lit} pixels)");
        for resolution in [256, 1024, 4096] {
            let img = raster(d, &s, ShadowOptions { resolution: Some(resolution), ..Default::default() });
            let acne = shadow_mask(&img, &off).count();
            eprintln!("resolution {resolution}: {acne} acne pixels");
            assert_eq!(acne, 0, "resolution {resolution}: the lit plane shadows itself");
        }
        let unbiased = ShadowOptions { constant_bias: 0.0, slope_bias: 0.0, normal_offset: 0.0, ..Default::default() };
        let acne = shadow_mask(&raster(d, &s, unbiased), &off).count();
        eprintln!("no bias: {acne} acne pixels");
        assert!(acne > lit / 10, "without bias the plane should show acne ({acne} of {lit} pixels)");
    });
}

/// A sphere resting on the ground (touching it at one point) casts a shadow that reaches the
/// contact point: every pixel of the ground that the ray tracer shadows is shadowed by the
/// rasterizer too, at the default bias, but for the edges (one pixel), from a directional and a
/// point light. An exaggerated normal offset (8 texels at a 256-texel map) lifts the shadow off
/// the contact ("peter-panning"), which the check sees.
#[test]
fn an_object_resting_on_the_ground_has_no_visible_gap() {
    with_device(|d| {
        for (name, light) in [("directional", DIRECTIONAL), ("point", POINT)] {
            let s = sphere_over_plane(light, 0.5);
            let off = raster(d, &s, ShadowOptions::off());
            let reference = shadow_mask(&traced(d, &s), &off);
            let img = raster(d, &s, ShadowOptions::default());
            let mask = shadow_mask(&img, &off);
            // Light leaks: pixels the ray tracer shadows and the rasterizer lights.
            let leaks = |mask: &Mask| reference.leaks(mask);
            let leaked = leaks(&mask);
            eprintln!("{name}: {leaked} leaking pixels at the default bias");
            assert_eq!(leaked, 0, "{name}: light leaks between the sphere and its shadow");
            let lifted =
                ShadowOptions { resolution: Some(256), normal_offset: 8.0, slope_bias: 50.0, ..Default::default() };
            let leaked = leaks(&shadow_mask(&raster(d, &s, lifted), &off));
            eprintln!("{name}: {leaked} leaking pixels with an exaggerated bias");
            assert!(leaked > 5, "{name}: an exaggerated bias should show a gap ({leaked} pixels)");
        }
    });
}

/// Bad shadow switches and keys are user errors (exit 1) that name what is wrong, never a
/// panic: an even PCF kernel, a cascade count out of range, a shadow switch given to the ray
/// tracer, a `shadows` key that is not a boolean (with its file and line), and more shadowed point lights
/// than the shadow-map array holds (naming the scene file).
#[test]
fn bad_shadow_input_is_a_user_error() {
    let refused = |args: &[&str], needle: &str| {
        let o = common::ashlar(args);
        let err = common::stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {needle:?} not in {err}");
    };
    let out = std::env::temp_dir().join(format!("ashlar-shadow-bad-{}.png", std::process::id()));
    let out = out.to_str().unwrap();
    refused(&["render", "-o", out, "--shadow-kernel", "4"], "--shadow-kernel must be odd");
    refused(&["render", "-o", out, "--shadow-cascades", "5"], "--shadow-cascades must be 1..=4");
    refused(
        &["render", "-o", out, "--method", "raytrace", "--shadow-filter", "hard"],
        "--shadow-filter applies to --method raster",
    );
    let dir = common::scratch_dir("shadow-bad");
    let bad_key = dir.join("bad_key.toml");
    std::fs::write(&bad_key, "[camera]\neye = [0, 1, 5]\nlook = [0, 0, 0]\n[[light]]\nkind = \"point\"\nposition = [0, 3, 0]\nshadows = \"yes\"\n").unwrap();
    refused(&["render", bad_key.to_str().unwrap(), "-o", out], "bad_key.toml:7:");
    let many = dir.join("many.toml");
    let lights: String = (0..6).map(|i| format!("[[light]]\nkind = \"point\"\nposition = [{i}, 3, 0]\n")).collect();
    std::fs::write(
        &many,
        format!("[camera]\neye = [0, 1, 5]\nlook = [0, 0, 0]\n{lights}[[material]]\nname = \"m\"\n[[object]]\nshape = \"plane\"\nmaterial = \"m\"\n[[object]]\nshape = \"sphere\"\nmaterial = \"m\"\n"),
    )
    .unwrap();
    refused(
        &["render", many.to_str().unwrap(), "-o", out],
        "many.toml: the lights with `shadows` on need 36 shadow maps",
    );
    assert!(!std::path::Path::new(out).exists(), "a refused render writes nothing");
}

/// `--show shadow-map` draws the first shadowed light's depth maps, validation-clean: from a
/// directional light (one cascade, then four) and from a point light (six cube faces), the
/// picture is not uniform, and the sphere's footprint is in it: moving the sphere 1 sideways
/// (within the ground's bounding box, so the maps' fit is the same) changes many of its pixels.
#[test]
fn show_shadow_map_draws_the_map() {
    use ashlar::shading::Show;
    with_device(|d| {
        for (name, light, cascades) in
            [("directional", DIRECTIONAL, 1), ("directional", DIRECTIONAL, 4), ("point", POINT, 1)]
        {
            let shadow = ShadowOptions { cascades: Some(cascades), ..Default::default() };
            let options = RasterOptions { show: Show::ShadowMap, shadow, ..Default::default() };
            let map = common::raster(d, &sphere_over_plane(light, 1.0), W, H, &options).unwrap();
            let greys: std::collections::BTreeSet<u8> = map.pixels().map(|p| p[0]).collect();
            let (lo, hi) = (*greys.first().unwrap(), *greys.last().unwrap());
            eprintln!("{name}, {cascades} cascade(s): {} grey levels, {lo}..{hi}", greys.len());
            assert!(
                greys.len() > 20 && hi - lo > 100,
                "{name}: the map is nearly uniform ({} levels, {lo}..{hi})",
                greys.len()
            );
            let moved = common::raster(d, &sphere_at(light, [1.0, 1.0, 0.0]), W, H, &options).unwrap();
            let differ = map.pixels().zip(moved.pixels()).filter(|(a, b)| a[0].abs_diff(b[0]) > 8).count();
            eprintln!("{name}, {cascades} cascade(s): the sphere changes {differ} pixels of the map");
            assert!(differ > 100, "{name}: the sphere's footprint is not in the map ({differ} pixels)");
        }
    });
}

/// `--show shadow-map` on a scene where no light casts a shadow (one object: `shadows` defaults
/// off; or `--shadows off`) is a user error that says so, not a black picture.
#[test]
fn show_shadow_map_without_a_shadowed_light_is_a_user_error() {
    let dir = common::scratch_dir("shadow-show");
    let one = dir.join("one_object.toml");
    std::fs::write(&one, "[camera]\neye = [0, 1, 5]\nlook = [0, 0, 0]\n[[light]]\nkind = \"point\"\nposition = [0, 3, 0]\n[[material]]\nname = \"m\"\n[[object]]\nshape = \"sphere\"\nmaterial = \"m\"\n").unwrap();
    let out = dir.join("out.png");
    let out = out.to_str().unwrap();
    for args in [
        vec!["render", one.to_str().unwrap(), "--show", "shadow-map", "-o", out],
        vec!["render", "--shadows", "off", "--show", "shadow-map", "-o", out],
    ] {
        let o = common::ashlar(&args);
        let err = common::stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains("--show shadow-map: no light of"), "{args:?}: {err}");
        assert!(!std::path::Path::new(out).exists(), "a refused render writes nothing");
    }
}

/// Maps that the device cannot hold (six 16384² faces of a point light are 6 GiB; lavapipe
/// allocates at most 2 GiB at once) are refused before anything is allocated, with the size,
/// the limit and what fits; the failed allocation was exit 2, "internal error".
#[test]
fn shadow_maps_larger_than_the_device_allows_are_refused_with_size_and_limit() {
    let scene = sphere_over_plane(POINT, 0.5);
    let shadow = ShadowOptions { resolution: Some(16384), ..Default::default() };
    with_device(|d| {
        let e = common::raster(d, &scene, 32, 24, &RasterOptions { shadow, ..Default::default() });
        if d.max_allocation() < 6 << 30 {
            let e = e.unwrap_err();
            assert!(ashlar::error::is_user_error(&e), "{e:#}");
            let e = e.to_string();
            assert!(e.contains("(6 layers of 16384², 32-bit depth) take 6.0 GiB") && e.contains(" fits"), "{e}");
        }
    });
}

/// Peak resident memory (KiB) and exit status of `ashlar ARGS` on the Vulkan driver of ICD
/// manifest `icd` (None: the one the tests run on), its stderr in `log`. The child's own rusage,
/// so that tests running beside it do not count.
// The child is reaped by wait4 (which gives its rusage), not by Child::wait.
#[allow(clippy::zombie_processes)]
fn peak_rss_kib(icd: Option<&str>, args: &[&str], log: &std::path::Path) -> (u64, i32) {
    let mut command = common::ashlar_command(args);
    if let Some(icd) = icd {
        command.env("VK_ICD_FILENAMES", icd);
    }
    let child =
        command.stdout(std::process::Stdio::null()).stderr(std::fs::File::create(log).unwrap()).spawn().unwrap();
    // SAFETY: rusage is plain integers, for which all zeroes is a valid value.
    let (mut status, mut usage) = (0, unsafe { std::mem::zeroed::<libc::rusage>() });
    // SAFETY: the child is ours and not yet waited for; both out-pointers are valid.
    let pid = unsafe { libc::wait4(child.id() as i32, &mut status, 0, &mut usage) };
    assert_eq!(pid, child.id() as i32);
    (usage.ru_maxrss as u64, libc::WEXITSTATUS(status))
}

/// 1000 small spheres under a point light: the shadow maps' draws must not cost memory per
/// object beyond what the scene needs. On Mesa 22.3's lavapipe every bind of a draw's material
/// set compiled its fragment shader anew (about 600 KB each: 60 000 spheres reached 24 GB), so
/// the scene pass binds set 1 only when the material changes. Run on the driver under test and
/// on the stock Mesa 22.3 that .ci/setup unpacks beside it, where the defect was.
#[test]
fn many_objects_with_shadows_take_no_memory_per_draw_beyond_the_scene() {
    let dir = common::scratch_dir("many-spheres");
    let mut scene = String::from(
        "[camera]\neye = [0.0, 30.0, 80.0]\nlook = [0.0, 0.0, 0.0]\n[[light]]\nkind = \"point\"\nposition = [0.0, 40.0, 0.0]\nintensity = 2000.0\n",
    );
    for i in 0..1000 {
        let (x, z) = ((i % 40) as f32 * 2.0 - 40.0, (i / 40) as f32 * 2.0 - 25.0);
        scene += &format!("[[object]]\nshape = \"sphere\"\ntranslate = [{x}, 0.0, {z}]\nscale = 0.3\n");
    }
    let path = dir.join("spheres.toml");
    std::fs::write(&path, scene).unwrap();
    let out = dir.join("x.png");
    // Small maps (six of 256², 1.5 MiB), so that what the maps take does not hide what the draws do.
    let args = [
        "render",
        path.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--width",
        "160",
        "--height",
        "120",
        "--shadow-resolution",
        "256",
    ];
    let stock = std::process::Command::new(common::root().join(".ci/lavapipe-icd")).arg("--stock").output().unwrap();
    let mut icds = vec![None];
    if stock.status.success() {
        icds.push(Some(String::from_utf8(stock.stdout).unwrap().trim().to_string()));
    }
    for icd in icds.iter().map(Option::as_deref) {
        let log = dir.join("stderr.txt");
        let (on, status) = peak_rss_kib(icd, &args, &log);
        assert_eq!(status, 0, "{icd:?}: {}", std::fs::read_to_string(&log).unwrap_or_default());
        let (off, _) = peak_rss_kib(icd, &[&args[..], &["--shadows", "off"]].concat(), &log);
        eprintln!("{icd:?}: 1000 spheres, peak RSS {} MiB with shadows, {} MiB without", on / 1024, off / 1024);
        // 600 KB a sphere made it 600 MB more; the recorded draws themselves take some KB each.
        assert!(on < off + 64 * 1024, "{icd:?}: {} MiB with shadows, {} MiB without", on / 1024, off / 1024);
    }
}
