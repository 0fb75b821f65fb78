//! The long fuzzing run, on demand (the suite's tests/fuzz.rs runs a short one):
//!
//!     nice cargo run --release --example fuzz -- --cases 1000000 [--target all|scene|obj|image] [--seed N] [--reasons]
//!     cargo run --example fuzz -- --replay target/fuzz-failures/scene-170574
//!
//! Generates cases with the strategies of tests/fuzz_support, runs each in-process, and reports
//! cases run, accepted and refused, panics, rule breaks (a refusal that is not a one-line message
//! naming the file), the slowest case and the peak resident set (VmHWM). A case that panics or
//! breaks a rule is saved under target/fuzz-failures/; a case that runs past --hang-secs stops
//! the run with its files left in the scratch directory.

#[path = "../tests/fuzz_support/mod.rs"]
mod fuzz_support;

use std::collections::HashMap;
use std::io::Write;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use fuzz_support::{run_case, Case, Outcome};
use proptest::strategy::{BoxedStrategy, Strategy, ValueTree};
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

struct Args {
    cases: u64,
    targets: Vec<&'static str>,
    seed: u64,
    reasons: bool,
    hang_secs: u64,
}

fn args() -> Args {
    let mut a = Args { cases: 10_000, targets: vec!["scene", "obj", "image"], seed: 1, reasons: false, hang_secs: 60 };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || it.next().unwrap_or_else(|| panic!("{flag} needs a value"));
        match flag.as_str() {
            "--cases" => a.cases = value().parse().expect("--cases N"),
            "--seed" => a.seed = value().parse().expect("--seed N"),
            "--hang-secs" => a.hang_secs = value().parse().expect("--hang-secs N"),
            "--target" => {
                a.targets = match value().as_str() {
                    "all" => vec!["scene", "obj", "image"],
                    "scene" => vec!["scene"],
                    "obj" => vec!["obj"],
                    "image" => vec!["image"],
                    t => panic!("unknown target {t}"),
                }
            }
            "--reasons" => a.reasons = true,
            f => panic!(
                "unknown option {f} (--cases N, --target all|scene|obj|image, --seed N, --hang-secs N, --reasons)"
            ),
        }
    }
    a
}

fn strategy(target: &str) -> BoxedStrategy<Case> {
    match target {
        "scene" => fuzz_support::scene_case(),
        "obj" => fuzz_support::obj_case(),
        _ => fuzz_support::image_case(),
    }
}

/// A refusal's kind: its message without the file names and numbers.
fn reason(message: &str, dir: &str) -> String {
    let m = message.replace(dir, "DIR");
    let m = m.split_once(": ").map_or(m.as_str(), |(_, rest)| rest).to_string();
    m.chars().map(|c| if c.is_ascii_digit() { '#' } else { c }).take(90).collect()
}

fn save(case: &Case, target: &str, index: u64, why: &str) {
    let dir =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/fuzz-failures").join(format!("{target}-{index}"));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("why.txt"), why).unwrap();
    match case {
        Case::Scene { toml, obj, mtl, png, max_error } => {
            std::fs::write(dir.join("scene.toml"), toml).unwrap();
            std::fs::write(dir.join("m.obj"), obj).unwrap();
            std::fs::write(dir.join("m.mtl"), mtl).unwrap();
            std::fs::write(dir.join("t.png"), png).unwrap();
            std::fs::write(dir.join("max_error.txt"), max_error.to_string()).unwrap();
        }
        Case::Obj { obj, mtl } => {
            std::fs::write(dir.join("m.obj"), obj).unwrap();
            std::fs::write(dir.join("m.mtl"), mtl).unwrap();
        }
        Case::Image { bytes, usage } => {
            std::fs::write(dir.join("image.bin"), bytes).unwrap();
            std::fs::write(dir.join("usage.txt"), format!("{usage:?}")).unwrap();
        }
    }
    eprintln!("saved to {}", dir.display());
}

/// `--replay DIR`: runs a case saved under target/fuzz-failures/ again and prints what it did.
fn replay(dir: &std::path::Path) -> ! {
    let read = |f: &str| std::fs::read(dir.join(f)).unwrap_or_default();
    let case = if dir.join("scene.toml").exists() {
        let max_error = String::from_utf8(read("max_error.txt")).unwrap().trim().parse().unwrap();
        Case::Scene {
            toml: String::from_utf8(read("scene.toml")).unwrap(),
            obj: read("m.obj"),
            mtl: read("m.mtl"),
            png: read("t.png"),
            max_error,
        }
    } else if dir.join("m.obj").exists() {
        Case::Obj { obj: read("m.obj"), mtl: read("m.mtl") }
    } else {
        let usage = match String::from_utf8(read("usage.txt")).unwrap().trim() {
            "CubeFace" => ashlar::limits::ImageUse::CubeFace,
            "Equirect" => ashlar::limits::ImageUse::Equirect,
            _ => ashlar::limits::ImageUse::Texture,
        };
        Case::Image { bytes: read("image.bin"), usage }
    };
    let scratch = fuzz_support::scratch("replay");
    let result = std::panic::catch_unwind(|| run_case(&case, &scratch));
    let _ = std::fs::remove_dir_all(&scratch);
    println!("{result:?}");
    std::process::exit(if matches!(result, Ok(Ok(_))) { 0 } else { 1 });
}

fn main() {
    if let Some(dir) = std::env::args().skip_while(|a| a != "--replay").nth(1) {
        replay(std::path::Path::new(&dir));
    }
    let args = args();
    let dir = fuzz_support::scratch("long");
    let dir_name = dir.display().to_string();
    // The watchdog: a case that runs too long is a hang; its files are in the scratch directory.
    let started = Instant::now();
    let case_start = Arc::new(AtomicU64::new(u64::MAX));
    {
        let (case_start, hang, dir) = (case_start.clone(), args.hang_secs * 1000, dir_name.clone());
        std::thread::spawn(move || loop {
            std::thread::sleep(Duration::from_millis(500));
            let s = case_start.load(Ordering::Relaxed);
            let now = started.elapsed().as_millis() as u64;
            if s != u64::MAX && now.saturating_sub(s) > hang {
                eprintln!("HANG: a case has run for more than {} s; its files are in {dir}", hang / 1000);
                std::process::exit(3);
            }
        });
    }

    let seed: Vec<u8> = (0..32).map(|i| (args.seed >> (8 * (i % 8))) as u8 ^ i as u8).collect();
    let mut runner = TestRunner::new_with_rng(Config::default(), TestRng::from_seed(RngAlgorithm::ChaCha, &seed));
    let strategies: Vec<(&str, BoxedStrategy<Case>)> = args.targets.iter().map(|t| (*t, strategy(t))).collect();
    #[derive(Default)]
    struct Tally {
        cases: u64,
        accepted: u64,
        refused: u64,
        panics: u64,
        broken: u64,
        slowest: Duration,
        total: Duration,
    }
    // Panics are counted, and their message kept, rather than printed as they happen.
    let last_panic: Arc<Mutex<String>> = Arc::default();
    {
        let last_panic = last_panic.clone();
        std::panic::set_hook(Box::new(move |info| *last_panic.lock().unwrap() = info.to_string()));
    }
    let mut tallies: HashMap<&str, Tally> = HashMap::new();
    let mut reasons: HashMap<String, u64> = HashMap::new();
    let mut last_report = Instant::now();
    for i in 0..args.cases {
        let (target, strategy) = &strategies[(i % strategies.len() as u64) as usize];
        let case = strategy.new_tree(&mut runner).expect("a case").current();
        case_start.store(started.elapsed().as_millis() as u64, Ordering::Relaxed);
        let t0 = Instant::now();
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run_case(&case, &dir)));
        let took = t0.elapsed();
        case_start.store(u64::MAX, Ordering::Relaxed);
        let tally = tallies.entry(target).or_default();
        tally.cases += 1;
        tally.total += took;
        tally.slowest = tally.slowest.max(took);
        match result {
            Ok(Ok(Outcome::Accepted)) => tally.accepted += 1,
            Ok(Ok(Outcome::Refused(message))) => {
                tally.refused += 1;
                if args.reasons {
                    *reasons.entry(format!("{target}: {}", reason(&message, &dir_name))).or_default() += 1;
                }
            }
            Ok(Err(why)) => {
                tally.broken += 1;
                eprintln!("RULE BROKEN ({target} case {i}): {why}");
                save(&case, target, i, &why);
            }
            Err(_) => {
                tally.panics += 1;
                let why = last_panic.lock().unwrap().clone();
                eprintln!("PANIC ({target} case {i}): {why}");
                save(&case, target, i, &why);
            }
        }
        if last_report.elapsed() > Duration::from_secs(60) {
            last_report = Instant::now();
            eprintln!(
                "… {} cases in {:.0} s, peak RSS {} MiB",
                i + 1,
                started.elapsed().as_secs_f64(),
                fuzz_support::peak_rss_kib() / 1024
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);

    let mut out = std::io::stdout().lock();
    writeln!(out, "seed {}, {} cases in {:.1} s", args.seed, args.cases, started.elapsed().as_secs_f64()).unwrap();
    for t in &args.targets {
        if let Some(t) = tallies.get(t).map(|x| (t, x)) {
            let (name, x) = t;
            writeln!(
                out,
                "{name:<6} cases {:>8}  accepted {:>8}  refused {:>8}  panics {}  rule breaks {}  slowest {:.1} ms  mean {:.3} ms",
                x.cases,
                x.accepted,
                x.refused,
                x.panics,
                x.broken,
                x.slowest.as_secs_f64() * 1e3,
                x.total.as_secs_f64() * 1e3 / x.cases.max(1) as f64
            )
            .unwrap();
        }
    }
    writeln!(out, "peak RSS (VmHWM) {} MiB", fuzz_support::peak_rss_kib() / 1024).unwrap();
    if args.reasons {
        let mut v: Vec<_> = reasons.into_iter().collect();
        v.sort_by_key(|(_, n)| std::cmp::Reverse(*n));
        for (r, n) in v.iter().take(40) {
            writeln!(out, "{n:>8}  {r}").unwrap();
        }
    }
    let failed: u64 = tallies.values().map(|t| t.panics + t.broken).sum();
    std::process::exit(if failed > 0 { 1 } else { 0 });
}
