//! Instanced draws: objects that draw the same thing (one pipeline variant, material, mesh and
//! level of detail) go into one `draw_indexed` with an instance each, and objects outside the
//! view (src/raster/frustum.rs) into none.
//!
//! Each object's record (its model and normal matrices, `ObjectPush` in src/abi/records.rs) is
//! an element of one storage buffer, written once at load, which mesh.vert reads at
//! `gl_InstanceIndex` (set 1, binding 3, the same buffer in every material's set). The scene's
//! draws are kept sorted by what they draw (`order` in src/raster/resources.rs), so the objects
//! a batch draws are consecutive records and a batch is a range of instances (`first_instance`,
//! `instance_count`), with nothing written per frame. A frame walks the draws in that order and
//! closes a batch where the next draw differs (another variant, material, mesh or level, or a
//! culled object in between): the N spheres of one radius and material draw as one batch per
//! level of detail, however many there are. The records are not per-instance vertex
//! attributes: on lavapipe seven more attributes a vertex cost more than the draws they saved
//! (docs/bench.md#many-objects-instanced-draws-and-view-culling-issue-23-third-round).
//! Instancing off (`RasterOptions::instancing`) draws the same records one instance at a time.

use crate::raster::cull::CullView;
use crate::raster::frustum::Frustum;
use crate::raster::resources::Draw;
use crate::raster::specialize::PipelineKey;

/// One instanced draw: `count` objects from draw `first` on (records `first..first + count`),
/// all drawing what `first` draws, with pipeline variant `key`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Batch {
    pub first: usize,
    pub count: u32,
    pub key: PipelineKey,
}

/// What a frame's batching did: the instanced draws it made and the objects it left out.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    pub draws: u32,
    pub culled: u32,
}

/// How a frame batches its draws.
#[derive(Clone, Copy, Debug)]
pub struct Batching<'a> {
    /// Decides each closed mesh's back-face culling (a part of its pipeline variant).
    pub cull: &'a CullView,
    /// Objects whose world box this excludes are not drawn; None draws every object.
    pub frustum: Option<&'a Frustum>,
    /// Join neighbours that draw the same thing; off, each object is a batch of one.
    pub instancing: bool,
}

/// Calls `emit` with each batch of `draws` (in order) for this frame, and counts them.
/// Allocates nothing: called per frame.
pub fn batches(draws: &[Draw], how: &Batching, mut emit: impl FnMut(Batch)) -> Counts {
    let mut counts = Counts::default();
    let mut open: Option<Batch> = None;
    let same = |a: &Draw, b: &Draw| a.material == b.material && a.mesh == b.mesh && a.level.get() == b.level.get();
    for (i, d) in draws.iter().enumerate() {
        if let (Some(f), Some(b)) = (how.frustum, d.bounds.as_ref()) {
            if f.excludes(b) {
                counts.culled += 1;
                // A gap: the records on either side are not one range.
                if let Some(b) = open.take() {
                    emit(b);
                    counts.draws += 1;
                }
                continue;
            }
        }
        let key = d.key(how.cull);
        match &mut open {
            Some(b) if how.instancing && b.key == key && same(&draws[b.first], d) => b.count += 1,
            _ => {
                if let Some(b) = open.replace(Batch { first: i, count: 1, key }) {
                    emit(b);
                    counts.draws += 1;
                }
            }
        }
    }
    if let Some(b) = open {
        emit(b);
        counts.draws += 1;
    }
    counts
}
