//! The packed scene as Vulkan acceleration structures, for the ray-query backend
//! (raytrace/ray_query.glsl): a bottom level of triangles per distinct mesh (a mesh drawn twice
//! is one bottom level and two instances, each with its object's transform and its object's
//! index as custom index), and one bottom level of boxes in world space, box i object i's
//! (tlas.rs's world box, swept over its motion), which the kernel tests with the compute path's
//! own exact intersection functions. A mesh that moves or lets light through is a box too: its
//! test is then the compute path's walk of its own BVH, which handles both.

use anyhow::Result;

use crate::abi::OBJ_MESH;
use crate::error::UserError;
use crate::vk::acceleration::{build, BottomGeometry, InstanceDesc, SceneStructures};
use crate::vk::Device;

use super::pack::SceneData;

/// The largest custom index an instance holds (24 bits).
const MAX_INDEX: usize = 1 << 24;

/// Whether object `o` is traced as its mesh's triangles (opaque and still); else as its box.
fn as_triangles(data: &SceneData, o: &crate::abi::RtObject) -> bool {
    let opaque = data.materials.get(o.info[1] as usize).is_none_or(|m| m.rti[1] == 0.0);
    o.info[0] == OBJ_MESH && opaque && o.velocity[..3].iter().all(|&v| v == 0.0)
}

/// The structures of `data` on `device`, built and compacted there.
pub(in crate::raytrace) fn scene_structures(device: &Device, data: &SceneData) -> Result<SceneStructures> {
    if data.objects.len() > MAX_INDEX {
        return Err(UserError::Message(format!(
            "--rt-backend ray-query: {} objects, more than an instance's custom index holds ({MAX_INDEX})",
            data.objects.len()
        ))
        .into());
    }
    // Each mesh's triangles: from its first triangle (info.w) to the next mesh's.
    let mut starts: Vec<u32> = data.objects.iter().filter(|o| o.info[0] == OBJ_MESH).map(|o| o.info[3]).collect();
    starts.sort_unstable();
    starts.dedup();
    let end = |start: u32| {
        let next = starts.iter().find(|&&s| s > start).copied();
        next.unwrap_or(data.triangles.len() as u32)
    };
    let used: Vec<u32> = data
        .objects
        .iter()
        .filter(|o| as_triangles(data, o))
        .map(|o| o.info[3])
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    let positions: Vec<Vec<[f32; 3]>> = used
        .iter()
        .map(|&start| {
            data.triangles[start as usize..end(start) as usize]
                .iter()
                .flat_map(|t| t.p.map(|p| [p[0], p[1], p[2]]))
                .collect()
        })
        .collect();
    // A mesh traced as triangles keeps its box index with a box of no size at its centre, not
    // the spec's inactive box (min x NaN). WORKAROUND(lavapipe 25.0): with one NaN box in the
    // bottom level, most of the other boxes were never reported
    // (docs/bench.md#ray-query-backend). A ray through the point would test the mesh's own BVH,
    // which finds the same surface.
    let point = |[lo, hi]: &[glam::DVec3; 2]| {
        let c = ((*lo + *hi) * 0.5).as_vec3();
        [c.x, c.y, c.z, c.x, c.y, c.z]
    };
    let boxes: Vec<[f32; 6]> = data
        .objects
        .iter()
        .zip(&data.boxes)
        .map(|(o, b @ [lo, hi])| {
            if as_triangles(data, o) {
                point(b)
            } else {
                [lo.x as f32, lo.y as f32, lo.z as f32, hi.x as f32, hi.y as f32, hi.z as f32]
            }
        })
        .collect();
    let any_box = data.objects.iter().any(|o| !as_triangles(data, o));
    let mut bottoms: Vec<BottomGeometry> = positions.iter().map(|p| BottomGeometry::Triangles(p)).collect();
    let mut instances: Vec<InstanceDesc> = data
        .objects
        .iter()
        .enumerate()
        .filter(|(_, o)| as_triangles(data, o))
        .map(|(i, o)| {
            let m = o.object_to_world;
            // Column-major to the instance's three rows.
            let row = |r: usize| [m[0][r], m[1][r], m[2][r], m[3][r]];
            InstanceDesc {
                transform: [row(0), row(1), row(2)],
                custom_index: i as u32,
                bottom: used.binary_search(&o.info[3]).expect("every traced mesh has its bottom level"),
            }
        })
        .collect();
    if any_box {
        instances.push(InstanceDesc {
            transform: [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]],
            custom_index: 0,
            bottom: bottoms.len(),
        });
        bottoms.push(BottomGeometry::Boxes(&boxes));
    }
    build(device, &bottoms, &instances)
}
