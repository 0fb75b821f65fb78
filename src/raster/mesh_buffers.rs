//! The scene's meshes on the GPU, packed into a few shared buffers: one vertex and one index
//! buffer per block of at most [`MAX_BLOCK_BYTES`], each mesh's levels offset into its block. A
//! buffer per mesh made an OBJ of 60 000 materials (a part each) take minutes to set up: two
//! allocations, two staging buffers and two waited submissions a part, and gpu-allocator's
//! free-list search grows with every allocation in a memory block. A frame binds a block's
//! buffers once, not per draw.

use anyhow::Result;

use crate::geometry::mesh::{MeshData, Vertex};
use crate::raster::lod::Level;
use crate::vk::guard::{destroy_in_order, Guard};
use crate::vk::record::RenderPass;
use crate::vk::types as vk;
use crate::vk::{Buffer, Device};

/// The most bytes of vertices (or of indices) one block holds: far from the buffer limits of
/// every device, and one staging copy of it is a bounded transient cost.
pub const MAX_BLOCK_BYTES: usize = 256 << 20;

/// One vertex and one index buffer that several meshes share.
pub struct MeshBlock {
    pub vertices: Buffer,
    pub indices: Buffer,
}

destroy_in_order!(MeshBlock { indices, vertices });

pub struct GpuMesh {
    /// The block whose buffers hold it.
    pub block: usize,
    /// What a draw may draw of the block, coarsest first: a procedural shape's chain of levels
    /// of detail (src/raster/lod.rs), or the whole mesh as its one level, offset into the block.
    pub levels: Vec<Level>,
    pub label: String,
}

/// What is being gathered into the next block.
#[derive(Default)]
struct Gathering {
    vertices: Vec<Vertex>,
    indices: Vec<u32>,
}

impl Gathering {
    fn upload(&mut self, device: &Device, index: usize) -> Result<MeshBlock> {
        let name = |what: &str| format!("scene meshes (block {index}) {what}");
        let vertices = Guard::new(
            device,
            Buffer::device_local_with(
                device,
                &name("vertices"),
                vk::BufferUsageFlags::VERTEX_BUFFER,
                &std::mem::take(&mut self.vertices),
            )?,
        );
        let indices = Buffer::device_local_with(
            device,
            &name("indices"),
            vk::BufferUsageFlags::INDEX_BUFFER,
            &std::mem::take(&mut self.indices),
        )?;
        Ok(MeshBlock { vertices: vertices.disarm(), indices })
    }
}

/// Uploads `meshes` (label, data, levels within the data) into blocks. On failure, whatever
/// was created is freed before the error returns.
pub fn upload(
    device: &Device,
    meshes: impl IntoIterator<Item = (String, MeshData, Vec<Level>)>,
) -> Result<(Vec<MeshBlock>, Vec<GpuMesh>)> {
    let mut blocks = Guard::new(device, Vec::new());
    let mut out = Vec::new();
    let mut next = Gathering::default();
    let size = |v: usize, i: usize| (v * std::mem::size_of::<Vertex>()).max(i * 4);
    for (label, data, levels) in meshes {
        // A mesh starts a new block where it would overfill this one (a mesh larger than a
        // block has one of its own).
        let fills = size(next.vertices.len() + data.vertices.len(), next.indices.len() + data.indices.len());
        if fills > MAX_BLOCK_BYTES && !next.indices.is_empty() {
            let index = blocks.len();
            blocks.push(next.upload(device, index)?);
        }
        let (base_vertex, base_index) = (next.vertices.len() as i32, next.indices.len() as u32);
        next.vertices.extend_from_slice(&data.vertices);
        next.indices.extend_from_slice(&data.indices);
        let levels = levels
            .into_iter()
            .map(|l| Level {
                first_index: l.first_index + base_index,
                vertex_offset: l.vertex_offset + base_vertex,
                ..l
            })
            .collect();
        out.push(GpuMesh { block: blocks.len(), levels, label });
    }
    if !next.indices.is_empty() || blocks.is_empty() {
        let index = blocks.len();
        blocks.push(next.upload(device, index)?);
    }
    Ok((blocks.disarm(), out))
}

/// Binds the buffers of `block` unless `bound` says they are bound already (draws of meshes in
/// one block bind them once).
pub fn bind(pass: &RenderPass, blocks: &[MeshBlock], block: usize, bound: &mut Option<usize>) {
    if *bound == Some(block) {
        return;
    }
    let b = &blocks[block];
    pass.bind_vertex_buffers(0, [(&b.vertices, 0)]);
    pass.bind_index_buffer(&b.indices, 0, vk::IndexType::UINT32);
    *bound = Some(block);
}
