//! Long ray-traced renders: the samples per pixel in batches (one submission each) give the
//! single dispatch's picture bit for bit; `--time-limit` stops at a whole number of samples and
//! says what stopped it; Ctrl-C (or SIGTERM) writes the samples so far and exits 130, and with
//! adaptive sampling says that its pass ends first; the progress bar shows on a
//! terminal only, and not with `-q`. All validated (tests/common).

mod common;

use std::io::{BufRead, BufReader};
use std::process::Stdio;

use ashlar::raytrace::gpu::{max_batch, Control, Stop, TraceOptions, Tracer};
use ashlar::sampling::{AaMode, Pattern};
use ashlar::vk::guard::Destroy;
use common::{ashlar, ashlar_command, ashlar_in_terminal, scene, scratch_dir, stderr, with_device};

/// Every strategy that draws random numbers per sample (jittered, random, Poisson) or orders
/// its strata by the sample count (grid), or hashes the sample index (cmj, sobol, zsobol), on scenes whose samples draw more of them (area lights:
/// a point of the emitter; a thin lens: a point of the lens): split into batches of 1 and of 3
/// samples (3 does not divide 8, so the last batch is short), the picture and the ray counts
/// are those of one dispatch of all 8 samples. Without the random state carried between
/// submissions (each batch reseeded), the split pictures differ.
#[test]
fn batches_give_the_single_dispatch_picture_bit_for_bit() {
    let scenes = [scene(include_str!("scenes/soft.toml")), scene(include_str!("scenes/dof.toml"))];
    let strategies = [
        Pattern::Jittered,
        Pattern::Random,
        Pattern::Poisson,
        Pattern::Grid,
        Pattern::Cmj,
        Pattern::Sobol,
        Pattern::ZSobol,
    ];
    with_device(|d| {
        let tracer = Tracer::new(d).unwrap();
        for (scene, name) in scenes.iter().zip(["soft", "dof"]) {
            for pattern in strategies {
                let opts = TraceOptions { aa: AaMode::Fixed(pattern), spp: 8, seed: 5, ..Default::default() };
                let render = |batch| {
                    let mut control = Control { batch: Some(batch), ..Default::default() };
                    tracer.render_controlled(d, scene, 40, 30, &opts, &mut control).unwrap()
                };
                let (whole, whole_stats, whole_reached) = render(8);
                assert_eq!((whole_reached.spp, whole_reached.stop), (8, Stop::Done));
                assert_eq!(whole_stats.camera_rays, 8 * 40 * 30);
                for batch in [1, 3] {
                    let (split, stats, reached) = render(batch);
                    assert_eq!((reached.spp, reached.stop), (8, Stop::Done));
                    assert_eq!(stats, whole_stats, "{name}, {pattern:?}, batches of {batch}: ray counts");
                    let differing = whole.pixels().zip(split.pixels()).filter(|(a, b)| a != b).count();
                    assert_eq!(differing, 0, "{name}, {pattern:?}, batches of {batch}: {differing} pixels differ");
                }
            }
        }
        // SAFETY: every trace above waited for its work.
        unsafe { tracer.destroy(d) };
    });
}

/// The ray counters past their slots: a workgroup adds to slot `id % STATS_SLOTS`, so an image of
/// more 8 × 8 workgroups than slots (17 × 13 = 221, no multiple of 64) still counts every camera
/// ray exactly, whole and in batches of one sample, and between one and three rays per camera
/// ray in all (the soft scene's two area lights, one shadow ray each where a surface faces them).
#[test]
fn ray_counts_are_exact_over_more_workgroups_than_counter_slots() {
    let scene = scene(include_str!("scenes/soft.toml"));
    let (w, h) = (136u32, 104u32);
    assert!((w / 8) * (h / 8) > ashlar::abi::STATS_SLOTS);
    with_device(|d| {
        let tracer = Tracer::new(d).unwrap();
        let opts = TraceOptions { aa: AaMode::Fixed(Pattern::Cmj), spp: 2, seed: 1, ..Default::default() };
        let counts: Vec<_> = [None, Some(1)]
            .into_iter()
            .map(|batch| {
                let mut control = Control { batch, ..Default::default() };
                tracer.render_controlled(d, &scene, w, h, &opts, &mut control).unwrap().1
            })
            .collect();
        // SAFETY: every trace above waited for its work.
        unsafe { tracer.destroy(d) };
        for stats in &counts {
            assert_eq!(stats.camera_rays, 2 * (w * h) as u64, "{stats:?}");
            assert!(stats.all_rays > stats.camera_rays && stats.all_rays <= 3 * stats.camera_rays, "{stats:?}");
        }
        assert_eq!(counts[0], counts[1], "whole and in batches of one");
    });
}

/// On lavapipe 22.3, past about 64 samples in one invocation's loop the compiled kernel returns
/// other values for the later samples (docs/bench.md#batch-cap: the built-in scene at 64×48 and
/// 325 spp in one dispatch differs from batches of one in 429 pixels), so there no dispatch
/// traces more than 64 (`max_batch`); Mesa 25 has no such drift and no cap. Either way batches
/// of one, of 7, the planner's own (as many as fit in its time target) and one batch of all 325
/// make the same picture, and no batch is longer than the device allows. On a device without the
/// cap the batch of all 325 is one dispatch, so this also checks the driver has no drift.
#[test]
fn long_renders_in_batches_agree_bit_for_bit_and_respect_the_devices_cap() {
    let scene = ashlar::scene::Scene::builtin();
    with_device(|d| {
        let tracer = Tracer::new(d).unwrap();
        let cap = max_batch(d);
        let opts = TraceOptions { aa: AaMode::Fixed(Pattern::Random), spp: 325, seed: 3, ..Default::default() };
        let render = |batch| {
            let mut done = vec![0u32];
            let mut progress = |n: u32, _of: u32| done.push(n);
            let mut control = Control { batch, progress: Some(&mut progress), ..Default::default() };
            let image = tracer.render_controlled(d, &scene, 64, 48, &opts, &mut control).unwrap().0;
            let batches: Vec<u32> = done.windows(2).map(|w| w[1] - w[0]).filter(|&n| n > 0).collect();
            (image, batches)
        };
        let (ones, _) = render(Some(1));
        for batch in [Some(7), None, Some(325)] {
            let (other, batches) = render(batch);
            let differing = ones.pixels().zip(other.pixels()).filter(|(a, b)| a != b).count();
            assert_eq!(differing, 0, "batches of {batch:?} against batches of one: {differing} pixels differ");
            assert_eq!(batches.iter().sum::<u32>(), 325, "{batch:?}: {batches:?}");
            assert!(batches.iter().all(|&n| n <= cap), "{batch:?}: batches {batches:?} past the cap {cap}");
            if batch == Some(325) && cap >= 325 {
                assert_eq!(batches, [325], "one batch of all the samples where the device has no cap");
            }
        }
        // SAFETY: every trace above waited for its work.
        unsafe { tracer.destroy(d) };
    });
}

/// The pixels of a PNG that ashlar wrote.
fn pixels(path: &std::path::Path) -> image::RgbaImage {
    image::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())).to_rgba8()
}

/// `N` in "... N of M samples per pixel" on stderr, after `marker`.
fn samples_reached(err: &str, marker: &str) -> (u32, u32) {
    let line = err.lines().find(|l| l.contains(marker)).unwrap_or_else(|| panic!("no {marker:?} line in:\n{err}"));
    let words: Vec<&str> = line.split_whitespace().collect();
    let of = words.iter().position(|w| *w == "of").unwrap_or_else(|| panic!("no count in {line:?}"));
    (words[of - 1].parse().unwrap(), words[of + 1].parse().unwrap())
}

// `--aa random` draws each sample's position from the pixel's own stream whatever the sample
// count, so the first N samples of a 4096-sample render are exactly an N-sample render: the
// image an early stop writes can be checked against that, pixel for pixel.
const LONG: [&str; 10] =
    ["render", "--method", "raytrace", "--aa", "random", "--spp", "4096", "--width", "64", "--height"];

/// A LONG render stopped early said on stderr (after `marker`) that it reached N of its 4096
/// samples, and wrote `image`: that image is, pixel for pixel, a plain N-sample render.
fn assert_is_the_mean_of_its_samples(err: &str, marker: &str, image: &std::path::Path, dir: &std::path::Path) {
    let (n, of) = samples_reached(err, marker);
    assert_eq!(of, 4096);
    assert!((1..4096).contains(&n), "{err}");
    let exact = dir.join("exact.png");
    let mut args = LONG.to_vec();
    args.extend(["48", "-o", exact.to_str().unwrap()]);
    let spp = n.to_string();
    args[6] = &spp;
    let run = ashlar(&args);
    assert!(run.status.success(), "{}", stderr(&run));
    assert_eq!(pixels(image), pixels(&exact), "the image of {marker:?} is not the mean of its {n} samples");
}

#[test]
fn time_limit_stops_at_a_whole_sample_count_and_says_how_many() {
    let dir = scratch_dir("time-limit");
    let out = dir.join("limited.png");
    let mut args = LONG.to_vec();
    args.extend(["48", "--time-limit", "2", "-o", out.to_str().unwrap()]);
    let run = ashlar(&args);
    let err = stderr(&run);
    assert!(run.status.success(), "{err}");
    assert_is_the_mean_of_its_samples(&err, "time limit 2 s: stopped at", &out, &dir);
    assert!(err.contains("would have ended past it"), "the message says what stopped it: {err}");
}

#[test]
fn time_limit_is_checked() {
    for (extra, says) in [
        (&["--time-limit", "0"][..], "--time-limit must be a positive number of seconds"),
        (&["--time-limit", "-3"][..], "--time-limit must be a positive number of seconds"),
        (&["--time-limit", "nan"][..], "--time-limit must be a positive number of seconds"),
        // Numbers as people write them, not 300 digits.
        (&["--time-limit", "-1e300"][..], "(got -1e300)"),
        (&["--time-limit", "2", "--aa", "adaptive"][..], "cannot stop --aa adaptive"),
    ] {
        let mut args = vec!["render", "--method", "raytrace", "--width", "8", "--height", "8", "-o", "/dev/null"];
        args.extend(extra);
        let run = ashlar(&args);
        assert_eq!(run.status.code(), Some(1), "{extra:?}: {}", stderr(&run));
        assert!(stderr(&run).contains(says), "{extra:?}: {}", stderr(&run));
    }
    // A limit longer than a Duration holds is no limit, not an error.
    let run = ashlar(&[
        "render",
        "--method",
        "raytrace",
        "--time-limit",
        "1e300",
        "--width",
        "8",
        "--height",
        "8",
        "-o",
        "/dev/null",
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    let run = ashlar(&["render", "--time-limit", "2", "--width", "8", "--height", "8", "-o", "/dev/null"]);
    assert_eq!(run.status.code(), Some(1));
    assert!(stderr(&run).contains("--time-limit applies to --method raytrace"), "{}", stderr(&run));
}

/// Runs `ashlar ARGS -v`, sends `signal` half a second after sampling begins (-v says when the
/// kernel's first dispatch is done), and returns its exit status and stderr.
fn signalled(args: &[&str], signal: &str) -> (Option<i32>, String) {
    let mut args = args.to_vec();
    args.push("-v");
    let mut child = ashlar_command(&args).stderr(Stdio::piped()).spawn().expect("running ashlar");
    let mut err = String::new();
    let mut lines = BufReader::new(child.stderr.take().unwrap()).lines();
    for line in lines.by_ref() {
        let line = line.unwrap();
        err += &line;
        err += "\n";
        if line.contains("trace: first dispatch") {
            break;
        }
    }
    std::thread::sleep(std::time::Duration::from_millis(500));
    let kill = std::process::Command::new("kill").args([signal, &child.id().to_string()]).status().unwrap();
    assert!(kill.success());
    for line in lines {
        err += &line.unwrap();
        err += "\n";
    }
    (child.wait().unwrap().code(), err)
}

/// SIGTERM (a service manager's stop, `timeout`) is taken as the first Ctrl-C.
#[test]
fn ctrl_c_or_sigterm_writes_the_samples_so_far_and_exits_130() {
    for signal in ["-INT", "-TERM"] {
        let dir = scratch_dir(&format!("interrupt{signal}"));
        let out = dir.join("interrupted.png");
        let mut args = LONG.to_vec();
        args.extend(["48", "-o", out.to_str().unwrap()]);
        let (status, err) = signalled(&args, signal);
        assert_eq!(status, Some(130), "{signal}: {err}");
        assert_is_the_mean_of_its_samples(&err, "interrupted: wrote", &out, &dir);
    }
}

#[test]
fn ctrl_c_with_adaptive_sampling_says_it_finishes_its_pass_and_writes_it() {
    let out = scratch_dir("interrupt-adaptive").join("adaptive.png");
    let mut args: Vec<&str> =
        "render --method raytrace --aa adaptive --spp 1024 --threshold 0 --width 64 --height 48 -o"
            .split(' ')
            .collect();
    args.push(out.to_str().unwrap());
    let (status, err) = signalled(&args, "-INT");
    assert_eq!(status, Some(130), "{err}");
    assert!(err.contains("adaptive traces all of a pixel's samples in one pass"), "said when the signal came: {err}");
    assert!(err.contains("interrupted: wrote"), "{err}");
    assert_eq!(pixels(&out).dimensions(), (64, 48));
}

/// On a terminal the bar shows (its "N/M spp"); with -q it does not, and neither does it when
/// stderr is a pipe.
#[test]
fn progress_bar_on_a_terminal_only_and_quiet_with_q() {
    let dir = scratch_dir("quiet");
    let out = dir.join("out.png");
    let base = ["render", "--method", "raytrace", "--aa", "random", "--spp", "48", "--width", "64", "--height", "48"];
    let with = |extra: &[&'static str]| {
        let mut args = base.to_vec();
        args.extend(extra);
        args.extend(["-o", out.to_str().unwrap()]);
        args
    };
    let shown = ashlar_in_terminal(&with(&[]));
    let text = String::from_utf8_lossy(&shown.stdout).into_owned();
    assert!(shown.status.success(), "{text}");
    assert!(text.contains("/48 spp"), "no progress bar on the terminal:\n{text}");

    let quiet = ashlar_in_terminal(&with(&["-q"]));
    let text = String::from_utf8_lossy(&quiet.stdout).into_owned();
    assert!(quiet.status.success(), "{text}");
    assert!(!text.contains("spp"), "-q still drew:\n{text}");

    let piped = ashlar(&with(&[]));
    assert!(piped.status.success(), "{}", stderr(&piped));
    assert!(!stderr(&piped).contains("spp"), "a bar on a pipe:\n{}", stderr(&piped));
}
