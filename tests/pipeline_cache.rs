//! The on-disk pipeline cache: reused under the same driver configuration, never read under
//! another (lavapipe's pipeline-cache UUID is the same whatever llvmpipe's settings), and a bad
//! file is dropped with a `-v` line instead of failing the run.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// `ashlar -v render` of a small scene with validation on, the cache in `dir`, and `env` set.
fn render(dir: &Path, env: &[(&str, &str)]) -> Output {
    common::quiet_loader();
    let out = std::env::temp_dir().join(format!("ashlar-pc-{}.png", std::process::id()));
    let scene = common::root().join("tests/data/small-default.toml");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_ashlar"));
    cmd.args(["-v", "render"]).arg(scene).args(["--width", "32", "--height", "24", "-o"]).arg(&out);
    cmd.env("ASHLAR_VALIDATION", "1").env("ASHLAR_CACHE_DIR", dir);
    for (k, v) in env {
        cmd.env(k, v);
    }
    let o = cmd.output().expect("running ashlar");
    let _ = std::fs::remove_file(&out);
    o
}

fn cache_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| d.map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "bin")).collect())
        .unwrap_or_default();
    files.sort();
    files
}

fn cache_line(o: &Output) -> String {
    let err = common::stderr(o);
    assert!(o.status.success(), "render failed: {err}");
    err.lines().filter(|l| l.contains("pipeline cache")).collect::<Vec<_>>().join("\n")
}

#[test]
fn a_cache_is_reused_under_the_same_configuration_only() {
    let dir = common::scratch_dir("pc-config");
    let first = cache_line(&render(&dir, &[("LP_NUM_THREADS", "2")]));
    assert!(first.contains("empty"), "a fresh directory has no cache: {first}");
    assert_eq!(cache_files(&dir).len(), 1, "the run saved its cache");

    let again = cache_line(&render(&dir, &[("LP_NUM_THREADS", "2")]));
    assert!(again.contains("bytes reused"), "the same configuration reuses it: {again}");

    // Another llvmpipe setting: the driver's UUID is unchanged, but the cache must not be read.
    let other = cache_line(&render(&dir, &[("LP_NUM_THREADS", "1")]));
    assert!(other.contains("empty"), "another configuration starts empty: {other}");
    assert_eq!(cache_files(&dir).len(), 2, "each configuration keeps its own file");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_damaged_cache_is_dropped_not_fatal() {
    let dir = common::scratch_dir("pc-damaged");
    cache_line(&render(&dir, &[]));
    let file = cache_files(&dir).pop().expect("a cache file");
    let good = std::fs::read(&file).unwrap();

    // Not an ashlar cache at all.
    std::fs::write(&file, b"garbage that is no pipeline cache").unwrap();
    let line = cache_line(&render(&dir, &[]));
    assert!(line.contains("dropped: not an ashlar pipeline cache"), "{line}");

    // The right ashlar header, a Vulkan header for another device.
    let mut foreign = good.clone();
    foreign[16 + 8] ^= 0xff; // vendorID
    std::fs::write(&file, &foreign).unwrap();
    let line = cache_line(&render(&dir, &[]));
    assert!(line.contains("dropped: its Vulkan header is for another device"), "{line}");

    // A valid header followed by garbage: the driver may take or refuse it, the run goes on.
    let mut truncated = good[..good.len().min(48)].to_vec();
    truncated.extend_from_slice(&[0xa5; 64]);
    std::fs::write(&file, &truncated).unwrap();
    cache_line(&render(&dir, &[]));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_cache_that_is_a_device_or_a_pipe_is_dropped_at_once() {
    // A link to /dev/zero was read until the kernel killed the process; a FIFO hung forever.
    let dir = common::scratch_dir("pc-special");
    cache_line(&render(&dir, &[]));
    let file = cache_files(&dir).pop().expect("a cache file");
    std::fs::remove_file(&file).unwrap();
    std::os::unix::fs::symlink("/dev/zero", &file).unwrap();
    let start = std::time::Instant::now();
    let line = cache_line(&render(&dir, &[]));
    assert!(line.contains("pipeline cache dropped") && line.contains("a character device"), "{line}");
    assert!(start.elapsed() < std::time::Duration::from_secs(60));

    std::fs::remove_file(&file).unwrap();
    let made = Command::new("mkfifo").arg(&file).status().unwrap();
    assert!(made.success());
    let line = cache_line(&render(&dir, &[]));
    assert!(line.contains("pipeline cache dropped") && line.contains("a named pipe"), "{line}");
    std::fs::remove_dir_all(&dir).unwrap();
}
