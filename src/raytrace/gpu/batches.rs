//! A long headless render in short submissions: the samples per pixel are traced a batch at a
//! time (whole samples over the whole image), each batch its own submission, so that no
//! dispatch runs for long (a real GPU's watchdog resets a device after about 2 s), progress can
//! be shown between them, and a render can stop early at a whole number of samples per pixel:
//! at a time limit, or when interrupted (Ctrl-C). trace.comp carries each pixel's running sum and
//! random state from one batch to the next, so the batches make bit for bit the same picture,
//! however the work is split (each at most [`max_batch`] samples).

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// What a submission's GPU time aims at: short enough to stay well inside a watchdog's 2 s and
/// to update a progress bar twice a second, long enough that a submission's fixed cost is small.
pub const BATCH_TARGET: Duration = Duration::from_millis(500);

/// The most samples per pixel one dispatch traces on a driver with long-loop drift, whatever the
/// time allows, so that every split gives the picture of batches of one.
/// WORKAROUND(lavapipe 22.3): an invocation whose sample loop runs longer than about 64–80
/// iterations returns other values for its later samples than the same samples traced in shorter
/// loops, cause not found (docs/bench.md#batch-cap; `Workarounds::long_sample_loops` says where it
/// applies). Elsewhere a batch is as long as [`BATCH_TARGET`] allows. (Adaptive sampling, which cannot be split, is the
/// exception: its pixels may loop up to `--spp` times.)
pub const MAX_BATCH: u32 = 64;

/// The most samples per pixel one dispatch may trace on `device`.
pub fn max_batch(device: &crate::vk::Device) -> u32 {
    if device.capabilities.workarounds.long_sample_loops {
        MAX_BATCH
    } else {
        u32::MAX
    }
}

/// How a long render may stop early and report its progress. The default runs to the end.
#[derive(Default)]
pub struct Control<'a> {
    /// Stop before a batch that would end past this much time after the first batch began (the
    /// pipeline's compile before it is not counted).
    pub time_limit: Option<Duration>,
    /// Stop before the next batch once this is set (a Ctrl-C handler sets it).
    pub interrupt: Option<&'a AtomicBool>,
    /// Called with the samples per pixel done and asked for: with 0 when sampling begins (the
    /// kernel compiled), then after each batch.
    pub progress: Option<&'a mut dyn FnMut(u32, u32)>,
    /// Every batch this many samples per pixel (at most [`max_batch`]) instead of what
    /// [`BATCH_TARGET`] asks (tests: force a split, or one dispatch for all).
    pub batch: Option<u32>,
}

/// Why a render stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// Every sample asked for was traced.
    Done,
    /// The next batch would have ended past [`Control::time_limit`].
    TimeLimit,
    /// [`Control::interrupt`] was set.
    Interrupted,
}

/// How far a render got: `spp` of the `of` samples per pixel asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Reached {
    pub spp: u32,
    pub of: u32,
    pub stop: Stop,
}

/// The first batch's work in pixels × samples: its time is the estimate for the rest. One sample
/// of a small image is mostly a submission's fixed cost (a GPU's launch latency, lavapipe's
/// per-dispatch work), so it estimates badly and costs a submission more (the 256×192 twins at
/// 4 spp in one batch instead of 1 + 3: docs/bench.md#first-batch); this many pixel-samples is 5
/// samples at 256×192 and one from 512×512 up.
pub const FIRST_BATCH_PIXEL_SAMPLES: u64 = 1 << 18;

/// Chooses each batch: [`FIRST_BATCH_PIXEL_SAMPLES`]' worth first (at least one sample; its time
/// is the first estimate), then as many samples as the last batch's time per sample says fit in
/// [`BATCH_TARGET`] and in the time left.
pub(super) struct Planner {
    spp: u32,
    /// The first batch's samples.
    first: u32,
    done: u32,
    /// Seconds per sample per pixel, from the last batch.
    per_sample: Option<f64>,
    started: Option<Instant>,
    time_limit: Option<Duration>,
    fixed: Option<u32>,
    /// Whether the render can be split at all (adaptive sampling cannot: its stopping rule
    /// needs every sample of a pixel in one invocation).
    splittable: bool,
    /// The most samples one batch traces ([`max_batch`]).
    max_batch: u32,
}

impl Planner {
    /// A render of `spp` samples per pixel over `pixels` pixels.
    pub(super) fn new(
        spp: u32,
        pixels: u64,
        splittable: bool,
        time_limit: Option<Duration>,
        fixed: Option<u32>,
    ) -> Self {
        let first = (FIRST_BATCH_PIXEL_SAMPLES / pixels.max(1)).clamp(1, u32::MAX as u64) as u32;
        let max_batch = u32::MAX;
        Self { spp, first, done: 0, per_sample: None, started: None, time_limit, fixed, splittable, max_batch }
    }

    /// At most `n` samples a batch (the device's [`max_batch`]).
    pub(super) fn with_max_batch(mut self, n: u32) -> Self {
        self.max_batch = n.max(1);
        self.first = self.first.min(self.max_batch);
        self
    }

    /// The next batch as (first sample, count), or why to stop. The first batch always runs:
    /// an image needs one sample.
    pub(super) fn next(&mut self, interrupted: bool) -> Result<(u32, u32), Stop> {
        if self.done >= self.spp {
            return Err(Stop::Done);
        }
        let started = *self.started.get_or_insert_with(Instant::now);
        if self.done > 0 && interrupted {
            return Err(Stop::Interrupted);
        }
        if !self.splittable {
            return Ok((0, self.spp));
        }
        let left = self.spp - self.done;
        let mut count = match (self.fixed, self.per_sample) {
            (Some(n), _) => n as f64,
            (None, None) => self.first as f64,
            (None, Some(per_sample)) => (BATCH_TARGET.as_secs_f64() / per_sample).floor(),
        };
        if let (Some(limit), Some(per_sample)) = (self.time_limit, self.per_sample) {
            let remaining = limit.as_secs_f64() - started.elapsed().as_secs_f64();
            count = count.min((remaining / per_sample).floor());
            if count < 1.0 {
                return Err(Stop::TimeLimit);
            }
        }
        Ok((self.done, (count.max(1.0) as u32).min(self.max_batch).min(left)))
    }

    /// `count` samples were traced in `took`.
    pub(super) fn record(&mut self, count: u32, took: Duration) {
        self.done += count;
        self.per_sample = Some(took.as_secs_f64() / count.max(1) as f64);
    }

    pub(super) fn done(&self) -> u32 {
        self.done
    }
}

/// Whether `flag` is set (absent: never).
pub(super) fn is_set(flag: Option<&AtomicBool>) -> bool {
    flag.is_some_and(|f| f.load(Ordering::Relaxed))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The batches a planner makes when every sample takes `per_sample`.
    fn plan(spp: u32, pixels: u64, per_sample: Duration) -> Vec<u32> {
        let mut p = Planner::new(spp, pixels, true, None, None).with_max_batch(MAX_BATCH);
        let mut batches = Vec::new();
        while let Ok((first, count)) = p.next(false) {
            assert_eq!(first, batches.iter().sum::<u32>(), "batches follow on");
            p.record(count, per_sample * count);
            batches.push(count);
        }
        batches
    }

    #[test]
    fn the_first_batch_is_sized_by_pixel_samples() {
        let ms = Duration::from_millis(3);
        // 256×192: 5 samples first, so 4 spp is one submission.
        assert_eq!(plan(4, 256 * 192, ms), vec![4]);
        assert_eq!(plan(64, 256 * 192, ms), vec![5, 59]);
        // From 512×512 up one sample, as before.
        assert_eq!(plan(16, 512 * 512, ms), vec![1, 15]);
        assert_eq!(plan(16, 1920 * 1080, ms), vec![1, 15]);
        // A tiny image: at most MAX_BATCH where the device caps batches.
        assert_eq!(plan(200, 8 * 8, Duration::from_micros(10)), vec![64, 64, 64, 8]);
    }

    #[test]
    fn later_batches_fill_the_target_time() {
        // 100 ms a sample: 5 per 500 ms batch after the first one.
        assert_eq!(plan(12, 1920 * 1080, Duration::from_millis(100)), vec![1, 5, 5, 1]);
    }
}
