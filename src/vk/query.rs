//! GPU timestamps around passes: the seed of the benchmark.
//!
//! Each frame in flight has its own pool, so reading one frame's results after its fence
//! signalled never waits on the GPU.

use anyhow::Result;
use ash::vk;

use super::guard::destroy_in_order;
use super::{inject, Check, Device, Recorder};
use crate::error::UserError;

pub struct PassTimer {
    pool: vk::QueryPool,
    capacity: u32,
    /// Names of the passes begun since the last reset, in order.
    passes: Vec<&'static str>,
    /// Nanoseconds per tick (`timestampPeriod`).
    period_ns: f64,
    valid_bits: u32,
}

destroy_in_order!(PassTimer { pool } without { capacity, passes, period_ns, valid_bits });

/// The GPU time of one pass, in milliseconds.
#[derive(Debug, Clone, serde::Serialize)]
pub struct PassTime {
    pub pass: &'static str,
    pub ms: f64,
}

/// One frame of a repeated run: the GPU time of each pass, and the CPU's wall-clock time from
/// the start of recording to the fence (a cross-check: the GPU times cannot exceed it by much,
/// and on a CPU device such as lavapipe the two should roughly agree).
#[derive(Debug, Clone, serde::Serialize)]
pub struct FrameTiming {
    pub passes: Vec<PassTime>,
    pub wall_ms: f64,
}

impl PassTimer {
    pub fn new(device: &Device, name: &str, max_passes: u32) -> Result<Self> {
        if device.properties.limits.timestamp_compute_and_graphics == vk::FALSE {
            return Err(UserError::Message(format!(
                "device {:?} lacks timestampComputeAndGraphics, needed for --timings",
                device.name_string()
            ))
            .into());
        }
        // SAFETY: the physical device (and surface) come from this live instance.
        let valid_bits = unsafe { device.instance.raw.get_physical_device_queue_family_properties(device.physical) }
            [device.graphics_family as usize]
            .timestamp_valid_bits;
        if valid_bits == 0 {
            return Err(UserError::Message(format!(
                "the graphics queue of {:?} has no timestamp support (timestampValidBits = 0)",
                device.name_string()
            ))
            .into());
        }
        let capacity = max_passes * 2;
        let info = vk::QueryPoolCreateInfo::default().query_type(vk::QueryType::TIMESTAMP).query_count(capacity);
        // SAFETY: a valid create info on a live device (the pool or layouts it names are alive); what it points at outlives the call.
        let pool = inject::make("vkCreateQueryPool", || unsafe { device.raw.create_query_pool(&info, None) })?;
        device.name(pool, name);
        Ok(Self {
            pool,
            capacity,
            passes: Vec::new(),
            period_ns: device.properties.limits.timestamp_period as f64,
            valid_bits,
        })
    }

    /// Recorded at the start of a frame's command buffer, before its first timed pass.
    pub fn reset(&mut self, rec: &Recorder) {
        rec.reset_query_pool(self.pool, 0, self.capacity);
        self.passes.clear();
    }

    /// The opening timestamp of `pass` ([`Recorder::timed`] scopes it).
    pub(super) fn begin(&mut self, rec: &Recorder, pass: &'static str) {
        let index = self.passes.len() as u32 * 2;
        assert!(index + 1 < self.capacity, "more passes than the timer was made for");
        self.passes.push(pass);
        rec.write_timestamp(vk::PipelineStageFlags::TOP_OF_PIPE, self.pool, index);
        // WORKAROUND(lavapipe 22.3): the driver deferred this timestamp until its next flush,
        // which came after the pass's dispatch had run; a barrier makes it flush here
        // (docs/bench.md#timestamp-barrier). Elsewhere the previous pass's closing barrier
        // already keeps the passes apart.
        if rec.device().capabilities.workarounds.deferred_timestamps {
            rec.execution_barrier();
        }
    }

    /// The closing timestamp of the pass begun last.
    pub(super) fn end(&self, rec: &Recorder) {
        let index = self.passes.len() as u32 * 2 - 1;
        // The pass's work, compute included, before its closing timestamp.
        rec.execution_barrier();
        rec.write_timestamp(vk::PipelineStageFlags::BOTTOM_OF_PIPE, self.pool, index);
    }

    /// The times of the passes recorded last; call only after that submission's fence signalled.
    pub fn read(&self, device: &Device) -> Result<Vec<PassTime>> {
        let n = self.passes.len() * 2;
        if n == 0 {
            return Ok(Vec::new());
        }
        let mut ticks = vec![0u64; n];
        // SAFETY: the caller's contract: the submission that wrote these queries has completed (its fence signalled).
        unsafe { device.raw.get_query_pool_results(self.pool, 0, &mut ticks, vk::QueryResultFlags::TYPE_64) }
            .check("vkGetQueryPoolResults")?;
        let mask = if self.valid_bits >= 64 { u64::MAX } else { (1u64 << self.valid_bits) - 1 };
        Ok(self
            .passes
            .iter()
            .enumerate()
            .map(|(i, &pass)| {
                let dt = (ticks[2 * i + 1] & mask).wrapping_sub(ticks[2 * i] & mask) & mask;
                PassTime { pass, ms: dt as f64 * self.period_ns * 1e-6 }
            })
            .collect())
    }
}
