//! `ashlar bench` as a cross-device reference, on lavapipe with validation on: the JSON report's
//! schema (docs/bench.md), the suite file, and `bench compare` on two real reports (like cases
//! compared with ratios; unlike ones refused with exit status 1).

mod common;

use std::path::{Path, PathBuf};

use common::{ashlar, stderr};
use serde_json::Value;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ashlar-bench-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A small raster bench of the built-in scene at `width`×24, as JSON in `path`.
fn bench(path: &Path, width: &str) -> Value {
    bench_with(path, width, &[])
}

/// [`bench`] with more switches.
fn bench_with(path: &Path, width: &str, extra: &[&str]) -> Value {
    let mut args = vec![
        "bench",
        "--method",
        "raster",
        "--width",
        width,
        "--height",
        "24",
        "--frames",
        "2",
        "--warmup",
        "1",
        "--json",
        path.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let out = ashlar(&args);
    assert!(out.status.success(), "bench failed: {}", stderr(&out));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn reports_follow_the_schema_and_compare_like_cases_only() {
    let dir = scratch("compare");
    let (a, b, c) = (dir.join("a.json"), dir.join("b.json"), dir.join("c.json"));
    let report = bench(&a, "32");
    bench(&b, "32");
    bench(&c, "40");

    assert_eq!(report["schema"], "ashlar-bench/1");
    for key in ["name", "type", "vendor_id", "device_id", "driver_name", "driver_info", "driver_version", "api_version"]
    {
        assert!(!report["device"][key].is_null(), "device.{key} missing: {}", report["device"]);
    }
    assert_eq!(report["build"]["ashlar_version"], env!("CARGO_PKG_VERSION"));
    assert!(report["build"]["git_commit"].as_str().is_some_and(|c| c == "unknown" || c.len() == 40));
    let case = &report["cases"][0];
    assert_eq!(case["scene"], "(built-in)");
    assert_eq!(case["scene_hash"].as_str().unwrap().len(), 16, "{case}");
    assert_eq!((case["width"].as_u64(), case["height"].as_u64()), (Some(32), Some(24)));
    assert_eq!(case["options"]["msaa"], "1");
    let pass = &case["passes"][0];
    for key in ["pass", "median_ms", "min_ms", "p90_ms"] {
        assert!(!pass[key].is_null(), "passes[0].{key} missing: {pass}");
    }
    assert!(case["total_median_ms"].as_f64().unwrap() > 0.0 && case["wall_median_ms"].as_f64().unwrap() > 0.0);
    // The shadow settings are options; the first frame draws the shadow maps and is reported on
    // its own, the steady frames reuse them (no "shadow" pass).
    assert_eq!(case["options"]["shadows"], "on", "{case}");
    // The resolution chosen from the screen, and said: a 32×24 image needs far fewer than the
    // 2048² texels a side of the old fixed default.
    let chosen = case["options"]["shadow_resolution"].as_str().unwrap();
    let n: u32 = chosen.strip_suffix(" (auto)").and_then(|n| n.parse().ok()).unwrap_or_else(|| panic!("{case}"));
    assert!(n.is_power_of_two() && n < 2048, "{case}");
    assert!(case["first"]["passes"]["shadow"].as_f64().unwrap() > 0.0, "{case}");
    assert!(case["first"]["wall_ms"].as_f64().unwrap() > 0.0, "{case}");
    let passes: Vec<&str> = case["passes"].as_array().unwrap().iter().map(|p| p["pass"].as_str().unwrap()).collect();
    assert!(!passes.contains(&"shadow"), "the steady frames draw no shadow map: {passes:?}");

    // Like cases: a table with both ratios, and a chart.
    let chart = dir.join("ab.png");
    let out =
        ashlar(&["bench", "compare", a.to_str().unwrap(), b.to_str().unwrap(), "--chart", chart.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout);
    eprintln!("{text}");
    assert!(out.status.success(), "compare failed: {}", stderr(&out));
    assert!(text.contains("B/A") && text.contains("A/B") && text.contains("(built-in)"), "{text}");
    let png = image::open(&chart).unwrap();
    assert_eq!((png.width(), png.height()), (1000, 640));

    // Another image size is other work: refused, naming both sizes.
    let out = ashlar(&["bench", "compare", a.to_str().unwrap(), c.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("unlike") && stderr(&out).contains("40×24"), "{}", stderr(&out));

    // Other shadow settings are other work: refused, naming the option.
    let off = dir.join("off.json");
    let report = bench_with(&off, "32", &["--shadows", "off"]);
    assert_eq!(report["cases"][0]["options"]["shadows"], "off");
    let out = ashlar(&["bench", "compare", a.to_str().unwrap(), off.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("shadows"), "{}", stderr(&out));

    // Another scene under the same name: refused by its content hash.
    let mut edited: Value = serde_json::from_str(&std::fs::read_to_string(&b).unwrap()).unwrap();
    edited["cases"][0]["scene_hash"] = "0123456789abcdef".into();
    let d = dir.join("d.json");
    std::fs::write(&d, serde_json::to_string(&edited).unwrap()).unwrap();
    let out = ashlar(&["bench", "compare", a.to_str().unwrap(), d.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("scene's content differs"), "{}", stderr(&out));

    // Not a report: a user error naming the file.
    let e = dir.join("e.json");
    std::fs::write(&e, "{\"schema\": \"something else\"}").unwrap();
    let out = ashlar(&["bench", "compare", a.to_str().unwrap(), e.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("e.json"), "{}", stderr(&out));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn suite_file_lists_the_cases() {
    let dir = scratch("suite");
    let sphere = common::root().join("assets/bench/sphere.toml");
    let suite = dir.join("suite.toml");
    let s = sphere.to_str().unwrap();
    std::fs::write(
        &suite,
        format!("[[case]]\nscene = {s:?}\nwidth = 32\nheight = 24\n[[case]]\nscene = {s:?}\nwidth = 48\nheight = 36\nmethod = \"raster\"\n"),
    )
    .unwrap();
    let json = dir.join("suite.json");
    let out = ashlar(&[
        "bench",
        "--suite",
        suite.to_str().unwrap(),
        "--method",
        "raster",
        "--frames",
        "1",
        "--warmup",
        "0",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let report: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let cases = report["cases"].as_array().unwrap();
    let sizes: Vec<(u64, u64)> =
        cases.iter().map(|c| (c["width"].as_u64().unwrap(), c["height"].as_u64().unwrap())).collect();
    assert_eq!(sizes, [(32, 24), (48, 36)]);
    assert_eq!(cases[0]["scene_hash"], cases[1]["scene_hash"], "one scene, one hash");

    // A suite naming a missing scene is refused, naming it, before anything is timed.
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "[[case]]\nscene = \"nowhere.toml\"\nwidth = 32\nheight = 24\n").unwrap();
    let out = ashlar(&["bench", "--suite", bad.to_str().unwrap(), "--frames", "1"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("nowhere.toml"), "{}", stderr(&out));
    let _ = std::fs::remove_dir_all(&dir);
}
