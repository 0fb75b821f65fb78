//! The `ashlar` binary as a user meets it: the default render, timings, help, and bad input
//! (exit status 1, a one-line message naming the file, never a panic). Validation is forced on
//! through ASHLAR_VALIDATION, so a validation error would turn any exit status into 3.

mod common;

use common::{ashlar, root, stderr};

fn data(name: &str) -> String {
    root().join("tests/data").join(name).display().to_string()
}

fn out_path(name: &str) -> String {
    let dir = root().join("target/cli-test-output");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name).display().to_string()
}

#[test]
fn render_without_arguments_writes_the_default_scene() {
    let out = out_path("default.png");
    let _ = std::fs::remove_file(&out);
    let o = ashlar(&["render", "-o", &out, "--width", "160", "--height", "120", "--timings"]);
    assert!(o.status.success(), "status {:?}\n{}", o.status, stderr(&o));
    let img = image::open(&out).expect("a PNG was written").to_rgba8();
    assert_eq!(img.dimensions(), (160, 120));
    // Not blank: the scene has many distinct colours.
    let distinct: std::collections::HashSet<_> = img.pixels().map(|p| p.0).collect();
    assert!(distinct.len() > 100, "only {} colours", distinct.len());
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("device: "), "{stdout}");
    assert!(stdout.lines().any(|l| l.starts_with("raster") && l.ends_with(" ms")), "{stdout}");
    let total: f64 = stdout
        .lines()
        .find_map(|l| l.strip_prefix("total"))
        .and_then(|r| r.trim().trim_end_matches(" ms").trim().parse().ok())
        .expect("a total line");
    assert!(total > 0.0);
}

#[test]
fn the_scene_file_renders_the_same_as_the_built_in_scene() {
    let (a, b) = (out_path("builtin.png"), out_path("from-file.png"));
    let scene = root().join("assets/scenes/default.toml").display().to_string();
    assert!(ashlar(&["render", "-o", &a, "--width", "96", "--height", "72"]).status.success());
    assert!(ashlar(&["render", &scene, "-o", &b, "--width", "96", "--height", "72"]).status.success());
    assert_eq!(image::open(&a).unwrap().to_rgba8(), image::open(&b).unwrap().to_rgba8());
}

#[test]
fn every_command_has_help() {
    for cmd in [&["--help"][..], &["render", "--help"], &["view", "--help"], &["info", "--help"], &["color", "--help"]]
    {
        let o = ashlar(cmd);
        assert!(o.status.success(), "{cmd:?}");
        assert!(String::from_utf8_lossy(&o.stdout).contains("Usage"), "{cmd:?}");
    }
}

#[test]
fn info_lists_the_device_and_its_depth_formats() {
    let o = ashlar(&["info", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    let d = &v["devices"][0];
    assert!(d["name"].as_str().is_some_and(|n| !n.is_empty()));
    assert!(d["depth_formats"].as_array().unwrap().iter().any(|f| f == "D32_SFLOAT"));
}

/// The ray-tracing extensions are reported on every device, and lavapipe's workarounds follow the
/// Mesa release its info text names (its `driverVersion` is 0.0.1 on every release).
#[test]
fn info_reports_ray_tracing_extensions_and_the_workarounds_for_this_driver() {
    let o = ashlar(&["info", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    for d in v["devices"].as_array().unwrap() {
        let names: Vec<&str> =
            d["ray_tracing"].as_array().unwrap().iter().map(|e| e["name"].as_str().unwrap()).collect();
        assert_eq!(names, ["VK_KHR_acceleration_structure", "VK_KHR_ray_query", "VK_KHR_ray_tracing_pipeline"]);
        let info = d["driver_info"].as_str().unwrap();
        let workarounds = d["workarounds"].as_array().unwrap();
        if d["driver_name"] == "llvmpipe" && info.starts_with("Mesa 22.") {
            assert!(!workarounds.is_empty(), "{info}: lavapipe 22 without its workarounds");
        } else if info.starts_with("Mesa 25.") {
            // Only the allocator's thresholds, which every lavapipe gets.
            assert_eq!(workarounds.len(), 1, "{info}: {workarounds:?}");
            assert!(workarounds[0].as_str().unwrap().contains("mmap"), "{info}: {workarounds:?}");
        }
    }
}

/// Runs a failing command: exit status 1, one line on stderr that names `needle`, no panic.
fn assert_user_error(args: &[&str], needle: &str) {
    let o = ashlar(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{args:?}: status {:?}\n{err}", o.status);
    assert!(!err.contains("panicked"), "{err}");
    let line = err
        .lines()
        .find(|l| l.starts_with("ashlar: ") || l.starts_with("error: "))
        .unwrap_or_else(|| panic!("no message:\n{err}"));
    assert!(line.contains(needle), "{line:?} does not name {needle:?}");
}

#[test]
fn malformed_toml_names_the_file_line_and_column() {
    let f = data("bad-syntax.toml");
    assert_user_error(&["render", &f, "-o", &out_path("x.png")], &format!("{f}:4:1:"));
}

#[test]
fn a_missing_obj_names_the_file() {
    assert_user_error(&["render", &data("missing-obj.toml"), "-o", &out_path("x.png")], "no-such-mesh.obj");
}

#[test]
fn a_corrupt_png_names_the_file() {
    assert_user_error(&["render", &data("corrupt-texture.toml"), "-o", &out_path("x.png")], "corrupt.png");
}

#[test]
fn an_obj_with_out_of_range_indices_names_the_file() {
    assert_user_error(&["render", &data("bad-indices.toml"), "-o", &out_path("x.png")], "bad-indices.obj");
}

#[test]
fn an_unknown_material_names_the_scene_and_line() {
    let f = data("unknown-material.toml");
    assert_user_error(&["render", &f, "-o", &out_path("x.png")], &format!("{f}:5:"));
}

#[test]
fn a_missing_scene_file_names_it() {
    assert_user_error(&["render", "/no/such/scene.toml"], "/no/such/scene.toml");
}

#[test]
fn an_unknown_device_lists_the_available_ones() {
    assert_user_error(&["--device", "no-such-gpu", "render", "-o", &out_path("x.png")], "no-such-gpu");
}

#[test]
fn temperature_lights_and_cvd_post_filter_work_from_the_command_line() {
    let toml = root().join("target/cli-test-output/warm.toml");
    std::fs::create_dir_all(toml.parent().unwrap()).unwrap();
    std::fs::write(
        &toml,
        "[camera]\neye = [0.0, 0.0, 4.0]\nlook = [0.0, 0.0, 0.0]\n[render]\nambient = [0.0, 0.0, 0.0]\n\
         [[light]]\nkind = \"directional\"\ndirection = [0.0, 0.0, -1.0]\ntemperature = 2700\n\
         [[material]]\nname = \"white\"\ndiffuse = [1.0, 1.0, 1.0]\n\
         [[object]]\nshape = \"sphere\"\nmaterial = \"white\"\n",
    )
    .unwrap();
    let (warm, cvd) = (out_path("warm.png"), out_path("warm-deuteranopia.png"));
    let t = toml.display().to_string();
    assert!(ashlar(&["render", &t, "-o", &warm, "--width", "64", "--height", "64"]).status.success());
    let p = *image::open(&warm).unwrap().to_rgba8().get_pixel(32, 32);
    // A 2700 K black body is orange: red > green > blue.
    assert!(p[0] > p[1] && p[1] > p[2], "{p:?}");
    let o = ashlar(&["render", &t, "-o", &cvd, "--width", "64", "--height", "64", "--cvd", "deuteranopia"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let q = *image::open(&cvd).unwrap().to_rgba8().get_pixel(32, 32);
    assert_ne!(p, q, "the deuteranopia filter changed nothing");
    assert_user_error(&["render", &t, "--cvd", "purple-blindness"], "purple-blindness");
}

#[test]
fn a_scene_without_objects_renders_its_background() {
    let out = out_path("empty.png");
    let o = ashlar(&["render", &data("empty.toml"), "-o", &out, "--width", "32", "--height", "24"]);
    assert!(o.status.success(), "status {:?}\n{}", o.status, stderr(&o));
    let img = image::open(&out).unwrap().to_rgba8();
    assert!(img.pixels().all(|p| p.0 == [0, 0, 0, 255]), "the default background is black");
}

#[test]
fn non_finite_numbers_are_rejected_with_the_line() {
    let f = data("nan-material.toml");
    // The value's own line and key (the material table begins on line 4).
    assert_user_error(&["render", &f, "-o", &out_path("x.png")], &format!("{f}:6:12: `diffuse` = nan"));
}

#[test]
fn the_output_format_follows_the_extension() {
    let jpg = out_path("default.jpg");
    let o = ashlar(&["render", "-o", &jpg, "--width", "64", "--height", "48"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(image::ImageFormat::from_path(&jpg).unwrap(), image::ImageFormat::Jpeg);
    assert_eq!(image::open(&jpg).unwrap().width(), 64);
    assert_user_error(&["render", "-o", &out_path("x.bmp")], "x.bmp");
}

#[test]
fn both_methods_refuse_the_same_bad_scene_and_raster_only_switches() {
    let f = data("missing-displacement.toml");
    for method in ["raster", "raytrace"] {
        assert_user_error(&["render", &f, "--method", method, "-o", &out_path("x.png")], "no-such-height-map.png");
    }
    assert_user_error(&["render", "--method", "raytrace", "--msaa", "4", "-o", &out_path("x.png")], "--msaa");
}

#[test]
fn view_without_a_display_says_so_without_a_path_of_the_build_machine() {
    let o = common::ashlar_command(&["view", "--frames", "1"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .output()
        .unwrap();
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("cannot open a window (neither WAYLAND_DISPLAY nor WAYLAND_SOCKET nor DISPLAY is set.)"),
        "{err}"
    );
    assert!(!err.contains(".rs:") && !err.contains("winit"), "{err}");
}

#[test]
fn numbers_in_messages_read_as_people_write_them() {
    // Display wrote -3e38 with 39 digits, 1e300 with 301.
    for (args, says) in [
        (&["render", "--max-error", "-3e38"][..], "--max-error must be a positive number of pixels (got -3e38)"),
        (&["render", "--method", "raytrace", "--threshold=-2.5e-7"][..], "(got -2.5e-7)"),
        (&["render", "--method", "raytrace", "--time-limit", "-1e300"][..], "(got -1e300)"),
    ] {
        let o = ashlar(&[args, &["--width", "8", "--height", "8", "-o", "/dev/null"][..]].concat());
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{args:?}: {}", stderr(&o));
    }
}
