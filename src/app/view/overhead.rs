//! The frame loop's CPU time outside the GPU's: per frame, the time spent acquiring the image,
//! recording the commands, submitting and presenting (`Instant` around each), and apart from
//! them the frame-in-flight fence wait (the CPU waiting for the GPU, not overhead). Kept per
//! present mode in rings whose memory is reserved when the window opens: recording a frame
//! allocates nothing. At exit [`Overhead::summary`] gives the median and p90 of each part.

use std::time::Instant;

use crate::vk::types as vk;

use crate::app::bench::percentile;
use crate::vk::convert::present_mode_name;

/// The parts of a frame, in the order the frame loop does them ([`Clock::part`]'s indices).
pub const PARTS: [&str; 4] = ["acquire", "record", "submit", "present"];
pub const ACQUIRE: usize = 0;
pub const RECORD: usize = 1;
pub const SUBMIT: usize = 2;
pub const PRESENT: usize = 3;

/// The frames a ring keeps per present mode: the last ones (a long interactive run keeps its
/// latest frames, `--frames N` up to this many).
const RING: usize = 16_384;

/// One frame's times, in ms.
#[derive(Clone, Copy, Debug, Default)]
pub struct Sample {
    /// The frame-in-flight fence wait (not overhead).
    pub fence: f64,
    /// `PARTS`, in order.
    pub parts: [f64; 4],
}

impl Sample {
    /// The overhead: the sum of the parts.
    pub fn total(&self) -> f64 {
        self.parts.iter().sum()
    }
}

/// A frame's clock: `lap` at the end of each part.
pub struct Clock {
    last: Instant,
    pub sample: Sample,
}

impl Clock {
    pub fn start() -> Self {
        Self { last: Instant::now(), sample: Sample::default() }
    }

    fn lap(&mut self) -> f64 {
        let now = Instant::now();
        let ms = (now - self.last).as_secs_f64() * 1e3;
        self.last = now;
        ms
    }

    /// Ends the fence wait.
    pub fn fence(&mut self) {
        self.sample.fence = self.lap();
    }

    /// Ends a stretch of part `i` of [`PARTS`] (a part may come in more than one stretch).
    pub fn part(&mut self, i: usize) {
        self.sample.parts[i] += self.lap();
    }
}

struct Ring {
    mode: vk::PresentModeKHR,
    samples: Vec<Sample>,
    /// Where the next sample goes once the ring is full.
    next: usize,
    /// Frames recorded in this mode (more than the ring holds in a long run).
    frames: u64,
}

/// The samples of every present mode the window used.
pub struct Overhead {
    rings: Vec<Ring>,
    capacity: usize,
}

impl Overhead {
    /// Rings for each of `modes`, each holding up to `frames` samples (at most [`RING`]),
    /// allocated now.
    pub fn new(modes: &[vk::PresentModeKHR], frames: Option<u64>) -> Self {
        let capacity = frames.map_or(RING, |n| (n as usize).clamp(1, RING));
        let rings = modes
            .iter()
            .map(|&mode| Ring { mode, samples: Vec::with_capacity(capacity), next: 0, frames: 0 })
            .collect();
        Self { rings, capacity }
    }

    /// Records one presented frame in `mode` (without allocating: the rings are full-sized).
    pub fn record(&mut self, mode: vk::PresentModeKHR, sample: Sample) {
        let capacity = self.capacity;
        let Some(ring) = self.rings.iter_mut().find(|r| r.mode == mode) else { return };
        if ring.samples.len() < capacity {
            ring.samples.push(sample);
        } else {
            ring.samples[ring.next] = sample;
            ring.next = (ring.next + 1) % capacity;
        }
        ring.frames += 1;
    }

    /// The summary printed at exit: per mode used, the median and p90 of each part, of their
    /// total, and of the fence wait, in ms.
    pub fn summary(&self) -> String {
        let mut out = String::new();
        for ring in self.rings.iter().filter(|r| !r.samples.is_empty()) {
            let stat = |f: &dyn Fn(&Sample) -> f64| {
                let mut v: Vec<f64> = ring.samples.iter().map(f).collect();
                v.sort_by(f64::total_cmp);
                (percentile(&v, 0.5), percentile(&v, 0.9))
            };
            out += &format!(
                "frame CPU time outside the GPU's, {}, {} frames ({} kept), median / p90 ms:\n",
                present_mode_name(ring.mode),
                ring.frames,
                ring.samples.len()
            );
            for (i, name) in PARTS.iter().enumerate() {
                let (m, p) = stat(&|s| s.parts[i]);
                out += &format!("  {name} {m:.3} / {p:.3}\n");
            }
            let (m, p) = stat(&Sample::total);
            out += &format!("  total {m:.3} / {p:.3}\n");
            let (m, p) = stat(&|s| s.fence);
            out += &format!("  fence wait (not overhead) {m:.3} / {p:.3}\n");
        }
        out
    }
}
