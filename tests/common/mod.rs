//! Shared test plumbing: a validated headless device per test, the check that validation stayed
//! silent (including the leak report at teardown), golden-image comparison with NVIDIA FLIP, and
//! running the `ashlar` binary.
#![allow(dead_code)]

pub mod cpu;
pub mod shapes;
pub mod spirv;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::Arc;

use ashlar::vk::{Device, DeviceRequest, Instance, ValidationCounters};

/// A lavapipe (or other) device with the validation layer and synchronization validation on.
pub fn validated_device() -> (Device, Arc<ValidationCounters>) {
    quiet_loader();
    let instance = Instance::new(true, &[]).expect("a Vulkan instance with VK_LAYER_KHRONOS_validation");
    let counters = instance.counters.clone();
    let device = Device::new(instance, &DeviceRequest::default()).expect("a Vulkan device");
    (device, counters)
}

/// Runs `f` on a validated device, drops the device, then fails on any validation error
/// reported at any time, teardown included.
pub fn with_device<T>(f: impl FnOnce(&Device) -> T) -> T {
    let (device, counters) = validated_device();
    let out = f(&device);
    drop(device);
    assert_eq!(counters.errors(), 0, "the validation layer reported errors (see stderr)");
    out
}

/// The loader prints noise without XDG_RUNTIME_DIR; give it a private one.
pub fn quiet_loader() {
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        let dir = std::env::temp_dir().join(format!("ashlar-xdg-{}", std::process::id()));
        let _ = std::fs::create_dir_all(&dir);
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let _ = std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700));
        }
        std::env::set_var("XDG_RUNTIME_DIR", dir);
    }
}

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs the built `ashlar` binary with validation forced on through the environment.
pub fn ashlar(args: &[&str]) -> Output {
    ashlar_command(args).output().expect("running ashlar")
}

/// [`ashlar`] not yet run: for a test that must act while it runs (send it a signal).
pub fn ashlar_command(args: &[&str]) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_ashlar"));
    command.args(args).envs(ashlar_env());
    command
}

/// [`ashlar`] with a terminal for its stdin, stdout and stderr (a pseudo-terminal through
/// util-linux's `script`): what it wrote to the terminal, both streams together, is the
/// output's stdout, and the exit status is ashlar's.
pub fn ashlar_in_terminal(args: &[&str]) -> Output {
    let line: Vec<String> = std::iter::once(env!("CARGO_BIN_EXE_ashlar"))
        .chain(args.iter().copied())
        .map(|a| format!("'{}'", a.replace('\'', r"'\''")))
        .collect();
    Command::new("script")
        .args(["--quiet", "--return", "--command", &line.join(" "), "/dev/null"])
        .envs(ashlar_env())
        .output()
        .expect("running ashlar under script(1)")
}

/// What every run of the binary gets: validation on, and a pipeline cache of the tests' own.
fn ashlar_env() -> [(&'static str, std::ffi::OsString); 2] {
    quiet_loader();
    [("ASHLAR_VALIDATION", "1".into()), ("ASHLAR_CACHE_DIR", std::env::temp_dir().join("ashlar-test-cache").into())]
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// One golden's entry in `tests/golden/thresholds.toml`: the spread measured for it and the
/// threshold its test allows (that file says how both were set).
#[derive(serde::Deserialize)]
pub struct GoldenLimit {
    /// The largest mean FLIP over the llvmpipe configurations of the blessing machine.
    pub spread: f32,
    /// The largest mean FLIP measured between two machines of this kind.
    pub cross_machine: f32,
    pub threshold: f32,
}

/// Every golden's limits, from `tests/golden/thresholds.toml`.
pub fn golden_limits() -> std::collections::BTreeMap<String, GoldenLimit> {
    let path = root().join("tests/golden/thresholds.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The mean-FLIP threshold of golden `name`. A golden without an entry fails: every threshold
/// comes from a measured spread.
pub fn golden_threshold(name: &str) -> f32 {
    golden_limits()
        .get(name)
        .unwrap_or_else(|| panic!("golden {name} has no entry in tests/golden/thresholds.toml (measure its spread with .ci/golden-spread)"))
        .threshold
}

/// Compares `actual` with `tests/golden/NAME.png` by mean FLIP (perceptual error in [0, 1])
/// against the golden's threshold in `tests/golden/thresholds.toml`. A missing golden fails. On
/// failure, the actual image and the FLIP error map are written to
/// `target/golden-failures/NAME.{actual,flip}.png`. `.ci/golden-spread` reads the line printed
/// before the check.
pub fn assert_golden(name: &str, actual: &image::RgbaImage) {
    let max_mean_flip = golden_threshold(name);
    let golden_path = root().join("tests/golden").join(format!("{name}.png"));
    let failures = root().join("target/golden-failures");
    let save_actual = || {
        std::fs::create_dir_all(&failures).unwrap();
        let p = failures.join(format!("{name}.actual.png"));
        actual.save(&p).unwrap();
        p
    };
    if std::env::var_os("ASHLAR_BLESS").is_some() {
        actual.save(&golden_path).unwrap();
        eprintln!("blessed {}", golden_path.display());
        return;
    }
    let golden = match image::open(&golden_path) {
        Ok(g) => g.to_rgba8(),
        Err(e) => {
            let p = save_actual();
            panic!("golden {} missing or unreadable ({e}); actual written to {}", golden_path.display(), p.display());
        }
    };
    assert_eq!(golden.dimensions(), actual.dimensions(), "golden {name} has another size");
    let mean = mean_flip(&golden, actual, Some(&failures.join(format!("{name}.flip.png"))));
    eprintln!("{name}: mean FLIP {mean:.5} (threshold {max_mean_flip})");
    if mean > max_mean_flip {
        let p = save_actual();
        panic!("{name}: mean FLIP {mean:.5} > {max_mean_flip}; actual in {}", p.display());
    }
}

/// The check that makes a golden worth having: `variant` (a render the golden must not accept:
/// another model, filter, sample count) is further from `image` than twice the larger of the
/// two goldens' thresholds, so half the gap still separates them.
pub fn assert_gap(what: &str, image: &image::RgbaImage, variant: &image::RgbaImage, goldens: &[&str]) {
    let flip = mean_flip(image, variant, None);
    let threshold = goldens.iter().map(|g| golden_threshold(g)).fold(0.0, f32::max);
    eprintln!("{what}: mean FLIP {flip:.4} (gap needed {:.4})", 2.0 * threshold);
    assert!(flip > 2.0 * threshold, "{what}: the golden cannot tell them apart (mean FLIP {flip} ≤ 2 × {threshold})");
}

fn rgb8(img: &image::RgbaImage) -> nv_flip::FlipImageRgb8 {
    let rgb: Vec<u8> = img.pixels().flat_map(|p| [p[0], p[1], p[2]]).collect();
    nv_flip::FlipImageRgb8::with_data(img.width(), img.height(), &rgb)
}

/// Mean FLIP between two sRGB images; writes the error map (magma) to `map` when given.
pub fn mean_flip(reference: &image::RgbaImage, test: &image::RgbaImage, map: Option<&Path>) -> f32 {
    let error = nv_flip::flip(rgb8(reference), rgb8(test), nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let mean = nv_flip::FlipPool::from_image(&error).mean();
    if let Some(map) = map {
        if let Some(dir) = map.parent() {
            let _ = std::fs::create_dir_all(dir);
        }
        let rgb = error.apply_color_lut(&nv_flip::magma_lut());
        let _ = image::RgbImage::from_raw(rgb.width(), rgb.height(), rgb.to_vec()).map(|i| i.save(map));
    }
    mean
}

/// A small scene from inline TOML; relative paths resolve from `assets/scenes/`.
pub fn scene(toml: &str) -> ashlar::scene::Scene {
    parse_scene(toml, "(test scene)")
}

/// `text`, named `name` in its errors, with relative paths resolving from `assets/scenes/`.
fn parse_scene(text: &str, name: &str) -> ashlar::scene::Scene {
    ashlar::scene::Scene::parse(text, name, ashlar::assets::Source::Dir(root().join("assets/scenes")))
        .unwrap_or_else(|e| panic!("test scene {name} parses: {e:#}"))
}

/// The text of `tests/scenes/NAME` with each `{KEY}` placeholder replaced by its value. The
/// file's first comment line names its placeholders without braces (a comment is replaced in
/// too). A key the file lacks fails, so a renamed placeholder cannot be skipped silently.
pub fn scene_text_with(name: &str, values: &[(&str, &str)]) -> String {
    let path = root().join("tests/scenes").join(name);
    let mut text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    for (key, value) in values {
        let placeholder = format!("{{{key}}}");
        assert!(text.contains(&placeholder), "{}: no {placeholder} to fill", path.display());
        text = text.replace(&placeholder, value);
    }
    text
}

/// The scene `tests/scenes/NAME`; relative paths resolve from `assets/scenes/`, as for [`scene`].
pub fn scene_file(name: &str) -> ashlar::scene::Scene {
    scene_file_with(name, &[])
}

/// The scene `tests/scenes/NAME` with its placeholders filled (see [`scene_text_with`]).
pub fn scene_file_with(name: &str, values: &[(&str, &str)]) -> ashlar::scene::Scene {
    parse_scene(&scene_text_with(name, values), &format!("tests/scenes/{name}"))
}

/// A headless raster render of `s` through the one entry point, `ashlar::headless::render`.
pub fn raster(
    d: &ashlar::vk::Device,
    s: &ashlar::scene::Scene,
    w: u32,
    h: u32,
    options: &ashlar::raster::pass::RasterOptions,
) -> anyhow::Result<image::RgbaImage> {
    let request = ashlar::headless::Request::new(s, w, h, ashlar::headless::Method::Raster(*options));
    Ok(ashlar::headless::render(d, &request)?.image)
}

/// A headless ray-traced render of `s` through the one entry point.
pub fn trace(
    d: &ashlar::vk::Device,
    s: &ashlar::scene::Scene,
    w: u32,
    h: u32,
    opts: &ashlar::raytrace::gpu::TraceOptions,
) -> anyhow::Result<image::RgbaImage> {
    Ok(ashlar::headless::render(d, &ashlar::headless::Request::raytrace(s, w, h, opts))?.image)
}

/// A validated headless raster render of `s` with `options`.
pub fn render_with(
    s: &ashlar::scene::Scene,
    w: u32,
    h: u32,
    options: &ashlar::raster::pass::RasterOptions,
) -> image::RgbaImage {
    with_device(|d| raster(d, s, w, h, options).unwrap())
}

/// A validated headless raster render of `s`, tessellated to `max_error_px`.
pub fn render_at_error(s: &ashlar::scene::Scene, w: u32, h: u32, max_error_px: f32) -> image::RgbaImage {
    render_with(s, w, h, &ashlar::raster::pass::RasterOptions { max_error_px, ..Default::default() })
}

/// `ashlar GLOBAL.. render --width 64 --height 48 -o (temp) ARGS..` on the built-in scene.
pub fn small_render(global: &[&str], args: &[&str]) -> Output {
    let out = std::env::temp_dir().join(format!("ashlar-small-render-{}.png", std::process::id()));
    let mut all: Vec<&str> = global.to_vec();
    all.extend_from_slice(&["render", "--width", "64", "--height", "48", "-o", out.to_str().unwrap()]);
    all.extend_from_slice(args);
    ashlar(&all)
}

/// A white sphere (ambient only) at the centre of a black picture, the camera at distance `d`.
pub fn silhouette_scene(d: f32) -> ashlar::scene::Scene {
    silhouette_shape_scene("sphere", d)
}

/// [`silhouette_scene`] with another shape (`shape = "..."` in the scene file).
pub fn silhouette_shape_scene(shape: &str, d: f32) -> ashlar::scene::Scene {
    scene_file_with("silhouette.toml", &[("distance", &d.to_string()), ("shape", shape)])
}

/// Root-mean-square difference of two images in 8-bit sRGB levels (alpha left out).
pub fn rmse(a: &image::RgbaImage, b: &image::RgbaImage) -> f64 {
    let sum: f64 =
        a.pixels().zip(b.pixels()).flat_map(|(p, q)| (0..3).map(move |c| (p[c] as f64 - q[c] as f64).powi(2))).sum();
    (sum / (a.width() * a.height() * 3) as f64).sqrt()
}

/// Pixels where two images differ by more than 8 levels in any channel.
pub fn differing(a: &image::RgbaImage, b: &image::RgbaImage) -> usize {
    a.pixels().zip(b.pixels()).filter(|(p, q)| (0..3).any(|c| (p[c] as i32 - q[c] as i32).abs() > 8)).count()
}

/// A validated headless render of `s` with the default raster options.
pub fn render_default(s: &ashlar::scene::Scene, w: u32, h: u32) -> image::RgbaImage {
    with_device(|d| raster(d, s, w, h, &Default::default()).unwrap())
}

/// A fresh directory for files a test writes (images a scene then reads).
pub fn scratch_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ashlar-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
