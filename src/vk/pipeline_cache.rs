//! A `VkPipelineCache` saved to disk and reused by the next run on the same device *and the same
//! driver configuration*.
//!
//! The file lives in `$ASHLAR_CACHE_DIR`, else `$XDG_CACHE_HOME/ashlar`, else `~/.cache/ashlar`.
//! The Vulkan header (vendor, device, pipeline-cache UUID) is not enough to tell two
//! configurations apart: lavapipe reports one UUID whatever llvmpipe's vector width, CPU caps or
//! thread count, and the code it would load can differ between them. So every file is keyed by
//! a [`configuration_key`] (the UUID, the driver version and, for a CPU device, the host CPU and
//! every driver-tuning variable), in its name and in an ashlar header before the driver's data.
//! A file that does not match, or that the driver refuses, is dropped with a `-v` line: a cache
//! is an optimisation, never a reason to fail.

use std::path::PathBuf;

use anyhow::Result;
use ash::vk;

use super::guard::Destroy;
use super::{inject, Device};

/// The ashlar header: magic, then the configuration key (little-endian).
const MAGIC: &[u8; 8] = b"ASHLARPC";
const HEADER_LEN: usize = 16;

pub struct PipelineCache {
    pub raw: vk::PipelineCache,
    path: Option<PathBuf>,
    key: u64,
}

fn cache_dir() -> Option<PathBuf> {
    if let Some(d) = std::env::var_os("ASHLAR_CACHE_DIR") {
        return Some(PathBuf::from(d));
    }
    if let Some(d) = std::env::var_os("XDG_CACHE_HOME") {
        return Some(PathBuf::from(d).join("ashlar"));
    }
    std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache").join("ashlar"))
}

/// FNV-1a, 64 bits: stable across runs and Rust versions (std's hasher promises neither).
fn fnv1a(bytes: &[u8], mut h: u64) -> u64 {
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// Environment variables that change what a software driver compiles (llvmpipe / lavapipe:
/// `LP_*`, `GALLIUM_*` such as `GALLIUM_OVERRIDE_CPU_CAPS`, `DRAW_*`; Mesa-wide `MESA_*`).
fn driver_variables() -> Vec<(String, String)> {
    let mut vars: Vec<(String, String)> = std::env::vars()
        .filter(|(k, _)| ["LP_", "GALLIUM_", "DRAW_", "MESA_"].iter().any(|p| k.starts_with(p)))
        .collect();
    vars.sort();
    vars
}

/// The host CPU as a JIT compiler sees it: model name and feature flags (Linux), else the
/// architecture and the features std detects.
fn host_cpu() -> String {
    if let Ok(info) = std::fs::read_to_string("/proc/cpuinfo") {
        let field = |name: &str| info.lines().find(|l| l.starts_with(name)).unwrap_or_default().to_string();
        return format!("{}\n{}", field("model name"), field("flags"));
    }
    std::env::consts::ARCH.to_string()
}

/// What a cached pipeline depends on besides the Vulkan header: the pipeline-cache UUID, the
/// driver version and, for a CPU device (whose driver JIT-compiles for this host and reads its
/// tuning from the environment), the host CPU and the driver's variables.
pub fn configuration_key(props: &vk::PhysicalDeviceProperties) -> u64 {
    let mut h = fnv1a(&props.pipeline_cache_uuid, 0xcbf2_9ce4_8422_2325);
    h = fnv1a(&props.driver_version.to_le_bytes(), h);
    h = fnv1a(&props.vendor_id.to_le_bytes(), h);
    h = fnv1a(&props.device_id.to_le_bytes(), h);
    if props.device_type == vk::PhysicalDeviceType::CPU {
        h = fnv1a(host_cpu().as_bytes(), h);
        for (k, v) in driver_variables() {
            h = fnv1a(format!("{k}={v}\n").as_bytes(), h);
        }
    }
    h
}

/// Whether `data` starts with a version-one header for this very device (Vulkan spec,
/// "Pipeline Cache Header": length, version, vendorID, deviceID, pipelineCacheUUID).
fn header_matches(data: &[u8], props: &vk::PhysicalDeviceProperties) -> bool {
    if data.len() < 32 {
        return false;
    }
    let word = |i: usize| u32::from_le_bytes(data[i..i + 4].try_into().unwrap());
    word(0) >= 32
        && word(4) == vk::PipelineCacheHeaderVersion::ONE.as_raw() as u32
        && word(8) == props.vendor_id
        && word(12) == props.device_id
        && data[16..32] == props.pipeline_cache_uuid
}

/// The driver's data in a cache file written for configuration `key`, or why it is not usable.
pub fn driver_data<'a>(
    file: &'a [u8],
    key: u64,
    props: &vk::PhysicalDeviceProperties,
) -> Result<&'a [u8], &'static str> {
    if file.len() < HEADER_LEN || &file[..8] != MAGIC {
        return Err("not an ashlar pipeline cache");
    }
    if file[8..16] != key.to_le_bytes() {
        return Err("written under another driver configuration");
    }
    let data = &file[HEADER_LEN..];
    if !header_matches(data, props) {
        return Err("its Vulkan header is for another device");
    }
    Ok(data)
}

impl PipelineCache {
    pub fn new(device: &Device) -> Result<Self> {
        let p = &device.properties;
        let key = configuration_key(p);
        let path = cache_dir()
            .map(|d| d.join(format!("pipeline-cache-{:04x}-{:04x}-{key:016x}.bin", p.vendor_id, p.device_id)));
        // Read like every file ashlar reads: a regular file within its limit (a link to
        // /dev/zero was read until the kernel killed the process; a pipe there blocked forever).
        // No file is the first run's case; any other problem drops it with a -v line.
        let file = path.as_ref().filter(|p| std::fs::symlink_metadata(p).is_ok()).and_then(|p| {
            crate::limits::read_file(p, crate::limits::FileKind::PipelineCache)
                .inspect_err(|e| crate::verbose!("pipeline cache dropped: {e}"))
                .ok()
        });
        let initial = match (&file, &path) {
            (Some(file), Some(path)) => match driver_data(file, key, p) {
                Ok(data) => data,
                Err(why) => {
                    crate::verbose!("pipeline cache {} dropped: {why}", path.display());
                    &[]
                }
            },
            _ => &[],
        };
        let create = |data: &[u8]| {
            let info = vk::PipelineCacheCreateInfo::default().initial_data(data);
            // SAFETY: a valid create info on a live device (the pool or layouts it names are alive); what it points at outlives the call.
            inject::make("vkCreatePipelineCache", || unsafe { device.raw.create_pipeline_cache(&info, None) })
        };
        let raw = match create(initial) {
            Ok(raw) => {
                crate::verbose!(
                    "pipeline cache: {}",
                    if initial.is_empty() { "empty".to_string() } else { format!("{} bytes reused", initial.len()) }
                );
                raw
            }
            // The driver refused the data (a driver may validate more than the header): start
            // empty rather than fail the run.
            Err(e) if !initial.is_empty() => {
                crate::verbose!("pipeline cache dropped: the driver refused it ({e}); starting empty");
                create(&[])?
            }
            Err(e) => return Err(e.into()),
        };
        device.name(raw, "pipeline cache");
        Ok(Self { raw, path, key })
    }
}

/// Writes the cache to disk (best effort: a read-only home must not fail a render), then frees it.
impl Destroy for PipelineCache {
    unsafe fn destroy(self, device: &Device) {
        // SAFETY: the cache is alive (it is freed below).
        if let (Some(path), Ok(data)) = (&self.path, unsafe { device.raw.get_pipeline_cache_data(self.raw) }) {
            let written = path.parent().map(std::fs::create_dir_all).transpose().and_then(|_| {
                let mut file = Vec::with_capacity(HEADER_LEN + data.len());
                file.extend_from_slice(MAGIC);
                file.extend_from_slice(&self.key.to_le_bytes());
                file.extend_from_slice(&data);
                // Write then rename, so that a concurrent run never reads half a file.
                let tmp = path.with_extension(format!("tmp{}", std::process::id()));
                std::fs::write(&tmp, &file).and_then(|_| std::fs::rename(&tmp, path)).inspect_err(|_| {
                    let _ = std::fs::remove_file(&tmp);
                })
            });
            if let Err(e) = written {
                crate::verbose!("pipeline cache not saved to {}: {e}", path.display());
            }
        }
        // SAFETY: the caller's contract: no pipeline creation uses the cache any more.
        unsafe { device.raw.destroy_pipeline_cache(self.raw, None) };
        inject::freed(vk::ObjectType::PIPELINE_CACHE);
    }
}
