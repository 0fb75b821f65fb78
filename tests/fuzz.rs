//! A short round of in-process fuzzing (a few seconds): generated scenes, OBJ/MTL files and
//! image bytes (tests/fuzz_support) must never panic, and every refusal must be a one-line user
//! error naming the file. `cargo run --release --example fuzz -- --cases 1000000` is the long run.

#[path = "fuzz_support/mod.rs"]
mod fuzz_support;

use std::time::{Duration, Instant};

use fuzz_support::{run_case, scratch, Case};
use proptest::strategy::Strategy;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestRunner};

/// The slowest a single case may be (a hang, or work that grows with hostile input, is a bug).
const MAX_CASE: Duration = Duration::from_secs(10);

fn fuzz(name: &str, cases: u32, strategy: impl Strategy<Value = Case>) {
    let dir = scratch(name);
    // A fixed seed in the suite, so that every CI run tries the same cases (PROPTEST_RNG_SEED
    // picks others); the long run (examples/fuzz.rs) draws fresh ones.
    let defaults = Config::default();
    let rng_seed =
        if std::env::var_os("PROPTEST_RNG_SEED").is_some() { defaults.rng_seed } else { RngSeed::Fixed(0x0a5b_1a7e) };
    let mut runner = TestRunner::new(Config { cases, failure_persistence: None, rng_seed, ..defaults });
    // `run` takes a `Fn`: the figures are kept in cells.
    let slowest = std::cell::Cell::new(Duration::ZERO);
    let refused = std::cell::Cell::new(0u32);
    let result = runner.run(&strategy, |case| {
        let start = Instant::now();
        let outcome = run_case(&case, &dir).map_err(TestCaseError::fail)?;
        let took = start.elapsed();
        slowest.set(slowest.get().max(took));
        refused.set(refused.get() + matches!(outcome, fuzz_support::Outcome::Refused(_)) as u32);
        if took > MAX_CASE {
            return Err(TestCaseError::fail(format!("the case took {took:?}")));
        }
        Ok(())
    });
    let _ = std::fs::remove_dir_all(&dir);
    let (slowest, refused) = (slowest.get(), refused.get());
    eprintln!(
        "{name}: {cases} cases, {refused} refused, slowest {slowest:?}, peak RSS {} MiB",
        fuzz_support::peak_rss_kib() / 1024
    );
    if let Err(e) = result {
        panic!("{name}: {e}");
    }
    // Memory stays bounded: the texture and triangle budgets of the cases cap what one can take.
    assert!(fuzz_support::peak_rss_kib() < MAX_RSS_KIB, "peak RSS {} MiB", fuzz_support::peak_rss_kib() / 1024);
}

/// Peak resident memory of the whole test binary (its three tests share it).
const MAX_RSS_KIB: u64 = 1 << 20;

#[test]
fn generated_scenes_never_panic_and_refusals_name_the_file() {
    fuzz("scene", 200, fuzz_support::scene_case());
}

#[test]
fn generated_obj_and_mtl_files_never_panic_and_refusals_name_the_file() {
    fuzz("obj", 400, fuzz_support::obj_case());
}

#[test]
fn generated_image_bytes_never_panic_and_refusals_name_the_file() {
    fuzz("image", 400, fuzz_support::image_case());
}
