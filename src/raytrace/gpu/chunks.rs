//! The scene's BVH nodes and triangles split over up to `STORAGE_CHUNKS` storage buffers each, so
//! that no binding is larger than the device's maxStorageBufferRange (past it a descriptor write is
//! invalid: VUID-VkWriteDescriptorSet-descriptorType-00333). Element i lies in buffer
//! i / per_chunk at i % per_chunk; both numbers are constants of the kernel's variant
//! (raytrace/bindings.glsl's NODE_CHUNK … TRI_CHUNKS), so the kernel of a scene that fits one
//! buffer reads it as before, and one that is split pays a division by a constant and a branch
//! per chunk it has.

use crate::abi::STORAGE_CHUNKS;
use crate::error::UserError;
use crate::scene::Scene;
use crate::vk::Device;

use super::abi::{GpuNode, RtTriangle};
use super::pack::{SceneData, SPECIALISED_OBJECTS};

// The triangle budget's triangles, and their BVHs' nodes (fewer than two a triangle), fit the
// buffers there are at the smallest range: a scene within the budget is refused only by a device
// that reports less, or for millions of objects (two top-level nodes each).
const _BUDGET_FITS: () = {
    // The smallest maxStorageBufferRange Vulkan allows.
    const MIN_RANGE: u64 = 1 << 27;
    let (tris, chunks) = (crate::limits::MAX_SCENE_TRIANGLES, STORAGE_CHUNKS as u64);
    assert!(tris <= MIN_RANGE / std::mem::size_of::<RtTriangle>() as u64 * chunks);
    assert!(2 * tris <= MIN_RANGE / std::mem::size_of::<GpuNode>() as u64 * chunks);
};

/// The most bytes of top-level nodes in the uniform buffer (the largest maxUniformBufferRange
/// lavapipe reports): 2047 nodes, the tree of 1024 objects.
const MAX_TOP_UNIFORM_BYTES: u32 = 1 << 16;

/// How one array is split: `chunks` buffers of `per_chunk` elements (the last may be shorter).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(in crate::raytrace) struct Split {
    /// Elements per buffer; `u32::MAX` where one buffer holds them all, so that every unsplit
    /// scene's kernel has the same constants.
    pub(in crate::raytrace) per_chunk: u32,
    pub(in crate::raytrace) chunks: u32,
}

impl Split {
    /// One buffer.
    pub(in crate::raytrace) const WHOLE: Self = Self { per_chunk: u32::MAX, chunks: 1 };

    /// `len` elements of `element` bytes in buffers of at most `range` bytes.
    fn new(what: &str, len: usize, element: usize, range: u64, origin: &str) -> Result<Self, UserError> {
        let per_chunk = (range / element as u64).min(u64::from(u32::MAX)) as usize;
        let chunks = if per_chunk == 0 { usize::MAX } else { len.div_ceil(per_chunk).max(1) };
        if chunks > STORAGE_CHUNKS as usize {
            return Err(UserError::Message(format!(
                "{origin}: its {len} {what} ({} bytes) need more than the ray tracer's {STORAGE_CHUNKS} storage buffers \
                 of the device's maxStorageBufferRange ({range} bytes)",
                len * element
            )));
        }
        Ok(if chunks == 1 { Self::WHOLE } else { Self { per_chunk: per_chunk as u32, chunks: chunks as u32 } })
    }

    /// The elements of `all` in buffer `k` (empty past the last).
    pub(in crate::raytrace) fn chunk<'a, T>(&self, all: &'a [T], k: usize) -> &'a [T] {
        let per = self.per_chunk as usize;
        let start = k.saturating_mul(per).min(all.len());
        &all[start..start.saturating_add(per).min(all.len())]
    }
}

/// The split of a scene's nodes and triangles on a device.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(in crate::raytrace) struct Chunks {
    pub(in crate::raytrace) nodes: Split,
    pub(in crate::raytrace) triangles: Split,
    /// The top-level nodes the uniform buffer of raytrace/bindings.glsl's `TopNodes` holds where
    /// the kernel walks the tree and it all fits, else 0 (read from the node buffer, or not at
    /// all by a kernel that compiles its objects in). WORKAROUND(lavapipe 25.0): llvmpipe gathers
    /// a uniform buffer's words at a per-lane index, and loads a storage buffer's lane by lane
    /// (docs/bench.md#ray-tracing-at-scale-issue-22).
    pub(in crate::raytrace) top_uniform: u32,
}

impl Chunks {
    pub(in crate::raytrace) const WHOLE: Self = Self { nodes: Split::WHOLE, triangles: Split::WHOLE, top_uniform: 0 };

    /// `data`'s split on `device`; a clear error where even `STORAGE_CHUNKS` buffers are too few
    /// (the triangle budget keeps a scene within them at the smallest range Vulkan allows).
    pub(in crate::raytrace) fn new(device: &Device, scene: &Scene, data: &SceneData) -> Result<Self, UserError> {
        let mut chunks = Self::for_range(u64::from(device.properties.limits.max_storage_buffer_range), scene, data)?;
        // The capacity is the device's, not the scene's: one kernel for every scene that fits.
        // Only a scene whose kernel walks the tree gets the buffer (a kernel forced generic on a
        // smaller one reads the node buffer: the same picture).
        let range = device.properties.limits.max_uniform_buffer_range.min(MAX_TOP_UNIFORM_BYTES);
        let capacity = range / std::mem::size_of::<GpuNode>() as u32;
        let walks_tree = data.objects.len() > SPECIALISED_OBJECTS;
        if walks_tree && data.top_nodes > 0 && data.top_nodes <= capacity as usize {
            chunks.top_uniform = capacity;
        }
        Ok(chunks)
    }

    fn for_range(range: u64, scene: &Scene, data: &SceneData) -> Result<Self, UserError> {
        let (nodes, triangles) = (data.nodes.len(), data.triangles.len());
        Ok(Self {
            nodes: Split::new("BVH nodes", nodes, std::mem::size_of::<GpuNode>(), range, &scene.origin)?,
            triangles: Split::new("triangles", triangles, std::mem::size_of::<RtTriangle>(), range, &scene.origin)?,
            top_uniform: 0,
        })
    }

    /// The specialization constants NODE_CHUNK, NODE_CHUNKS, TRI_CHUNK, TRI_CHUNKS and
    /// TOP_UNIFORM.
    pub(in crate::raytrace) fn values(&self) -> [u32; 5] {
        [self.nodes.per_chunk, self.nodes.chunks, self.triangles.per_chunk, self.triangles.chunks, self.top_uniform]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_element_is_in_one_chunk_of_at_most_the_range() {
        // 1000 elements of 96 bytes in buffers of at most 9600 − 1 bytes: 99 a buffer, 11 buffers
        // is too many; of 16000: 166 a buffer, 7 buffers (the last 4).
        assert!(Split::new("triangles", 1000, 96, 9599, "s").is_err());
        let s = Split::new("triangles", 1000, 96, 16000, "s").unwrap();
        assert_eq!((s.per_chunk, s.chunks), (166, 7));
        let all: Vec<u32> = (0..1000).collect();
        let joined: Vec<u32> = (0..STORAGE_CHUNKS as usize).flat_map(|k| s.chunk(&all, k).to_vec()).collect();
        assert_eq!(joined, all);
        assert!((0..7).all(|k| s.chunk(&all, k).len() * 96 <= 16000));
        assert_eq!(s.chunk(&all, 6).len(), 4);
        // What fits one buffer is one buffer, whatever the range.
        assert_eq!(Split::new("triangles", 1000, 96, 96000, "s").unwrap(), Split::WHOLE);
        assert_eq!(Split::new("triangles", 0, 96, 96, "s").unwrap(), Split::WHOLE);
        assert_eq!(Split::WHOLE.chunk(&all, 0), &all[..]);
        assert!(Split::WHOLE.chunk(&all, 1).is_empty());
        let e = Split::new("triangles", 1000, 96, 50, "scene.toml").unwrap_err().to_string();
        assert!(e.starts_with("scene.toml: its 1000 triangles (96000 bytes) need more than"), "{e}");
    }
}
