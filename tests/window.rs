//! The window under Xvfb (started here, so the test needs no display of its own): every present
//! mode for 120 frames with validation on, and a resize in the middle of a run. A validation
//! error would make ashlar exit with status 3.

mod common;

use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// An Xvfb server on a display it chose itself, stopped when dropped.
struct Xvfb {
    child: Child,
    display: String,
}

/// The window tests run one at a time: each owns its X server, and the frame loop's timings are
/// less noisy without a second window test beside it.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

impl Xvfb {
    /// `-displayfd 1`: Xvfb picks the first free display itself (it removes a lock file whose
    /// owner is dead, which a search by lock files here cannot know) and writes its number on
    /// stdout once it accepts connections. A search over a fixed range of numbers failed on a
    /// machine whose /tmp held the locks of servers killed before it.
    fn start() -> Self {
        let log = std::env::temp_dir().join(format!("ashlar-xvfb-{}.log", std::process::id()));
        let mut child = Command::new("Xvfb")
            .args(["-displayfd", "1", "-screen", "0", "1024x768x24", "-nolisten", "tcp"])
            .stdout(Stdio::piped())
            .stderr(std::fs::File::create(&log).expect("a log file for Xvfb"))
            .spawn()
            .expect("Xvfb is needed for the window tests (Debian: xvfb)");
        let stdout = child.stdout.take().unwrap();
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let mut line = String::new();
            let _ = std::io::BufRead::read_line(&mut std::io::BufReader::new(stdout), &mut line);
            let _ = tx.send(line);
        });
        let line = rx.recv_timeout(Duration::from_secs(30)).unwrap_or_default();
        match line.trim().parse::<u32>() {
            Ok(n) => Self { child, display: format!(":{n}") },
            Err(_) => {
                let _ = child.kill();
                let _ = child.wait();
                let said = std::fs::read_to_string(&log).unwrap_or_default();
                panic!("Xvfb did not start (it wrote {line:?} as its display); its log:\n{said}");
            }
        }
    }
}

impl Drop for Xvfb {
    /// SIGTERM, so that Xvfb removes its lock file and socket (SIGKILL, `Child::kill`, leaves
    /// both behind); SIGKILL only if it has not gone within five seconds.
    fn drop(&mut self) {
        // SAFETY: kill(2) on our own child's pid, which `wait` below has not yet reaped.
        unsafe { libc::kill(self.child.id() as libc::pid_t, libc::SIGTERM) };
        let start = Instant::now();
        while start.elapsed() < Duration::from_secs(5) {
            if self.child.try_wait().ok().flatten().is_some() {
                return;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn view(display: &str, args: &[&str]) -> Command {
    common::quiet_loader();
    let mut c = Command::new(env!("CARGO_BIN_EXE_ashlar"));
    c.arg("view")
        .args(args)
        .env("DISPLAY", display)
        .env_remove("WAYLAND_DISPLAY")
        .env("ASHLAR_VALIDATION", "1")
        .env("ASHLAR_CACHE_DIR", std::env::temp_dir().join("ashlar-test-cache"));
    c
}

fn shot_path(name: &str) -> String {
    let dir = common::root().join("target/window-test-output");
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    let _ = std::fs::remove_file(&p);
    p.display().to_string()
}

fn assert_not_blank(path: &str) -> image::RgbaImage {
    let img = image::open(path).unwrap_or_else(|e| panic!("{path}: {e}")).to_rgba8();
    let distinct: std::collections::HashSet<_> = img.pixels().map(|p| p.0).collect();
    assert!(distinct.len() > 100, "{path}: only {} colours", distinct.len());
    img
}

/// The `view --frames N` summary of present mode `mode` from its stderr: each part's (median,
/// p90) in ms. Panics when the block is missing or says another frame count than 120.
fn overhead_summary(stderr: &str, mode: &str) -> std::collections::HashMap<String, (f64, f64)> {
    let header = format!("frame CPU time outside the GPU's, {mode}, 120 frames");
    let mut lines = stderr.lines().skip_while(|l| !l.contains(&header));
    assert!(lines.next().is_some(), "no summary for {mode} (120 frames) in\n{stderr}");
    lines
        .map_while(|l| l.strip_prefix("ashlar:   "))
        .map(|l| {
            l.rsplit_once(' ')
                .and_then(|(a, p90)| {
                    let (name, median) = a.strip_suffix(" /")?.rsplit_once(' ')?;
                    Some((name.to_string(), (median.parse().ok()?, p90.parse().ok()?)))
                })
                .unwrap_or_else(|| panic!("unparsable summary line {l:?}"))
        })
        .collect()
}

#[test]
fn every_present_mode_and_a_resize_run_clean() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let x = Xvfb::start();
    for mode in ["fifo", "mailbox", "immediate", "fifo-relaxed"] {
        let shot = shot_path(&format!("{mode}.png"));
        let o = view(&x.display, &["--present-mode", mode, "--frames", "120", "--screenshot", &shot]).output().unwrap();
        assert!(o.status.success(), "{mode}: status {:?}\n{}", o.status, common::stderr(&o));
        let img = assert_not_blank(&shot);
        assert_eq!(img.dimensions(), (640, 480), "{mode}");
        // The frame loop's CPU time at exit, for the mode used (one the surface lacks falls
        // back to FIFO): every part with its median and p90. Measured, not asserted: no time
        // limit here.
        let err = common::stderr(&o);
        let used = if err.contains("does not offer present mode") { "fifo" } else { mode };
        let summary = overhead_summary(&err, used);
        for part in ["acquire", "record", "submit", "present", "total", "fence wait (not overhead)"] {
            let (median, p90) = summary.get(part).copied().unwrap_or_else(|| panic!("{mode}: no {part:?} in\n{err}"));
            assert!(median >= 0.0 && median <= p90 && p90.is_finite(), "{mode}: {part} {median} / {p90}");
        }
        eprintln!("{mode}: {summary:?}");
    }

    // A resize in the middle of a run: the swapchain is re-created and the last frame has the
    // new size.
    let shot = shot_path("resized.png");
    let child = view(&x.display, &["--frames", "400", "--screenshot", &shot]).stderr(Stdio::piped()).spawn().unwrap();
    let found = Command::new("xdotool")
        .args(["search", "--sync", "--name", "^ashlar"])
        .env("DISPLAY", &x.display)
        .output()
        .expect("xdotool is needed for the resize test (Debian: xdotool)");
    let id = String::from_utf8_lossy(&found.stdout).lines().next().expect("the ashlar window").to_string();
    std::thread::sleep(Duration::from_millis(500));
    let resized =
        Command::new("xdotool").args(["windowsize", &id, "420", "300"]).env("DISPLAY", &x.display).status().unwrap();
    assert!(resized.success());
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "resize run: status {:?}\n{}", o.status, common::stderr(&o));
    let img = assert_not_blank(&shot);
    assert_eq!(img.dimensions(), (420, 300));
}

/// The window's ray tracer accumulates: 8 frames of 2 jittered samples come closer to a
/// 16-sample headless render than one frame of 2 samples does (mean FLIP). Keys switch methods,
/// shading models and present modes at run time without a validation error.
#[test]
fn progressive_ray_tracing_converges_and_keys_switch_methods() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let x = Xvfb::start();
    let scene = common::root().join("tests/data/small-default.toml").display().to_string();
    let shot = shot_path("progressive.png");
    let o = view(
        &x.display,
        &[&scene, "--method", "raytrace", "--aa", "jittered", "--spp", "2", "--frames", "8", "--screenshot", &shot],
    )
    .output()
    .unwrap();
    assert!(o.status.success(), "status {:?}\n{}", o.status, common::stderr(&o));
    let progressive = assert_not_blank(&shot);

    let headless = |spp: &str, name: &str| {
        let out = shot_path(name);
        let r =
            common::ashlar(&["render", &scene, "--method", "raytrace", "--aa", "jittered", "--spp", spp, "-o", &out]);
        assert!(r.status.success(), "{}", common::stderr(&r));
        image::open(&out).unwrap().to_rgba8()
    };
    let (reference, single) = (headless("16", "rt16.png"), headless("2", "rt2.png"));
    let accumulated = common::mean_flip(&reference, &progressive, None);
    let one_frame = common::mean_flip(&reference, &single, None);
    eprintln!("FLIP vs 16 spp: 8 frames × 2 spp {accumulated:.4}, one frame of 2 spp {one_frame:.4}");
    assert!(accumulated < 0.75 * one_frame, "accumulation did not converge: {accumulated} vs {one_frame}");

    // Keys: S twice (flat, then Gouraud shading), M (ray tracing), P (next present mode).
    let shot = shot_path("keys.png");
    let child =
        view(&x.display, &[&scene, "--frames", "300", "--screenshot", &shot]).stderr(Stdio::piped()).spawn().unwrap();
    let found = Command::new("xdotool")
        .args(["search", "--sync", "--name", "^ashlar"])
        .env("DISPLAY", &x.display)
        .output()
        .unwrap();
    let id = String::from_utf8_lossy(&found.stdout).lines().next().expect("the ashlar window").to_string();
    let xdo = |args: &[&str]| {
        let ok = Command::new("xdotool").args(args).env("DISPLAY", &x.display).status().unwrap();
        assert!(ok.success(), "xdotool {args:?}");
        std::thread::sleep(Duration::from_millis(300));
    };
    xdo(&["windowfocus", "--sync", &id]);
    // P last: under MAILBOX the window runs unthrottled and could reach its frame count before
    // a later key arrived (seen once: M was lost after P).
    for key in ["s", "s", "m", "p"] {
        xdo(&["key", key]);
    }
    let o = child.wait_with_output().unwrap();
    let err = common::stderr(&o);
    assert!(o.status.success(), "status {:?}\n{err}", o.status);
    for said in ["shading flat", "shading gouraud", "present mode", "method ray tracing"] {
        assert!(err.contains(said), "no {said:?} in\n{err}");
    }
    assert_not_blank(&shot);
}

/// The window runs the same frame as `render`: with the post chain (filmic tone mapping, bloom)
/// and MSAA, its screenshot matches the headless image, and differs from the image without the
/// post chain (so the tone-mapping and bloom passes did run in the window). Validation-clean.
#[test]
fn the_window_shows_what_render_writes_with_the_post_chain() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let x = Xvfb::start();
    let scene = common::root().join("tests/data/small-default.toml").display().to_string();
    let post = ["--tonemap", "filmic", "--bloom", "0.5", "--msaa", "4"];
    let shot = shot_path("post-chain.png");
    let mut args = vec![scene.as_str(), "--frames", "10", "--screenshot", &shot];
    args.extend(post);
    let o = view(&x.display, &args).output().unwrap();
    assert!(o.status.success(), "status {:?}\n{}", o.status, common::stderr(&o));
    let window = assert_not_blank(&shot);

    let headless = |extra: &[&str], name: &str| {
        let out = shot_path(name);
        let mut args = vec!["render", scene.as_str(), "-o", &out];
        args.extend(extra);
        let r = common::ashlar(&args);
        assert!(r.status.success(), "{}", common::stderr(&r));
        image::open(&out).unwrap().to_rgba8()
    };
    let rendered = headless(&post, "post-chain-headless.png");
    let plain = headless(&[], "post-chain-plain.png");
    assert_eq!(window.dimensions(), rendered.dimensions());
    let same = common::mean_flip(&rendered, &window, None);
    let without = common::mean_flip(&plain, &window, None);
    eprintln!("window vs render: mean FLIP {same:.5}; vs render without the post chain {without:.5}");
    assert!(same < 1e-3, "the window's frame differs from render's: mean FLIP {same}");
    assert!(without > 0.02, "the window's frame looks like no post chain ran: mean FLIP {without}");
}
