//! A long headless render in short submissions: the samples per pixel are traced a batch at a
//! time (whole samples over the whole image), each batch its own submission, so that no
//! dispatch runs for long (a real GPU's watchdog resets a device after about 2 s), progress can
//! be shown between them, and a render can stop early at a whole number of samples per pixel:
//! at a time limit, or when interrupted (Ctrl-C). trace.comp carries each pixel's running sum and
//! random state from one batch to the next, so the batches make bit for bit the same picture,
//! however the work is split (each at most [`max_batch`] samples).

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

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

/// How far a render got: `spp` of the `of` samples per pixel asked for, and why it stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Reached {
    pub spp: u32,
    pub of: u32,
    pub stop: Stop,
    /// From the first batch's start to the stop.
    pub elapsed: Duration,
    /// What one more sample per pixel was estimated to take (the last batch's time per
    /// sample), for the message of a [`Stop::TimeLimit`].
    pub next_sample: Duration,
    /// The batches (submissions) traced.
    pub batches: u32,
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
    batches: u32,
    /// Seconds per sample per pixel, from the last batch.
    per_sample: Option<f64>,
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
        Self { spp, first, done: 0, batches: 0, per_sample: None, time_limit, fixed, splittable, max_batch }
    }

    /// At most `n` samples a batch (the device's [`max_batch`]).
    pub(super) fn with_max_batch(mut self, n: u32) -> Self {
        self.max_batch = n.max(1);
        self.first = self.first.min(self.max_batch);
        self
    }

    /// The next batch as (first sample, count), or why to stop, `elapsed` after the first
    /// batch began. The first batch always runs: an image needs one sample. Under a time limit,
    /// a batch runs only as many samples as the last batch's time per sample says end within
    /// it, and none when not even one would.
    pub(super) fn next(&mut self, interrupted: bool, elapsed: Duration) -> Result<(u32, u32), Stop> {
        if self.done >= self.spp {
            return Err(Stop::Done);
        }
        if self.done > 0 && interrupted {
            return Err(Stop::Interrupted);
        }
        if !self.splittable {
            return Ok((0, self.spp));
        }
        let left = self.spp - self.done;
        // What the batch target asks: at least one sample, however long one takes (a sample
        // that takes longer than the target is a batch of one, not a reason to stop).
        let mut count = match (self.fixed, self.per_sample) {
            (Some(n), _) => n as f64,
            (None, None) => self.first as f64,
            (None, Some(per_sample)) => (BATCH_TARGET.as_secs_f64() / per_sample).floor().max(1.0),
        };
        if let (Some(limit), Some(per_sample)) = (self.time_limit, self.per_sample) {
            let fit = ((limit.as_secs_f64() - elapsed.as_secs_f64()) / per_sample).floor();
            if fit < 1.0 {
                return Err(Stop::TimeLimit);
            }
            count = count.min(fit);
        }
        Ok((self.done, (count as u32).clamp(1, self.max_batch).min(left)))
    }

    /// `count` samples were traced in `took`.
    pub(super) fn record(&mut self, count: u32, took: Duration) {
        self.done += count;
        self.batches += 1;
        self.per_sample = Some(took.as_secs_f64() / count.max(1) as f64);
    }

    pub(super) fn done(&self) -> u32 {
        self.done
    }

    /// How far the render got when it stopped for `stop`, `elapsed` after the first batch.
    pub(super) fn reached(&self, stop: Stop, elapsed: Duration) -> Reached {
        let next_sample = Duration::from_secs_f64(self.per_sample.unwrap_or(0.0));
        Reached { spp: self.done, of: self.spp, stop, elapsed, next_sample, batches: self.batches }
    }
}

/// Whether `flag` is set (absent: never).
pub(super) fn is_set(flag: Option<&AtomicBool>) -> bool {
    flag.is_some_and(|f| f.load(Ordering::Relaxed))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The batches a planner makes when every sample takes `per_sample` (a simulated clock),
    /// under `limit`, and why it stopped, on a device that caps batches at [`MAX_BATCH`].
    fn plan_within(spp: u32, pixels: u64, per_sample: Duration, limit: Option<Duration>) -> (Vec<u32>, Stop) {
        let mut p = Planner::new(spp, pixels, true, limit, None).with_max_batch(MAX_BATCH);
        let mut batches = Vec::new();
        loop {
            let elapsed = per_sample * batches.iter().sum::<u32>();
            match p.next(false, elapsed) {
                Ok((first, count)) => {
                    assert_eq!(first, batches.iter().sum::<u32>(), "batches follow on");
                    p.record(count, per_sample * count);
                    batches.push(count);
                }
                Err(stop) => return (batches, stop),
            }
        }
    }

    fn plan(spp: u32, pixels: u64, per_sample: Duration) -> Vec<u32> {
        plan_within(spp, pixels, per_sample, None).0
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

    #[test]
    fn a_time_limit_is_honoured_whatever_a_sample_takes() {
        let s = Duration::from_secs_f64;
        // Samples longer than the batch target (0.47 s: the 16 in 7.5 s) under a
        // limit far beyond the render: every sample, one a batch. It stopped after one.
        assert_eq!(plan_within(16, 1920 * 1080, s(0.6), Some(s(100.0))), (vec![1; 16], Stop::Done));
        assert_eq!(plan_within(16, 1920 * 1080, s(0.47), Some(s(100.0))).1, Stop::Done);
        // A limit that ends mid-render: as many samples as end within it, then the stop.
        let (batches, stop) = plan_within(4096, 1920 * 1080, s(0.3), Some(s(2.0)));
        assert_eq!((batches.iter().sum::<u32>(), stop), (6, Stop::TimeLimit), "{batches:?}");
        // The first batch runs even past the limit; nothing after it.
        assert_eq!(plan_within(8, 1920 * 1080, s(3.0), Some(s(1.0))), (vec![1], Stop::TimeLimit));
    }
}
