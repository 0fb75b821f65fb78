//! The top level of the compute path's two-level BVH: a binned-SAH tree over the objects' world
//! boxes (the analytic shapes and the mesh instances), one object per leaf, flattened into the
//! front of the node buffer; each mesh's own triangle BVH stays below it. A kernel that does not
//! compile its objects in (more than pack.rs's `SPECIALISED_OBJECTS`) traverses it
//! (raytrace/traversal.glsl's `trace_objects`), so a ray's cost grows like the tree's depth, not
//! the object count (docs/bench.md#ray-tracing-at-scale-issue-22).

use glam::{DMat4, DVec3, Mat4, Vec3};

use crate::raytrace::cpu::bvh::{Bvh, SplitMethod};

use super::abi::GpuNode;
use crate::abi::{TLAS_END, TLAS_LEAF};

/// The deepest top-level tree kept from the SAH. The walk has no stack, so depth is not a limit
/// of the kernel's, but the SAH can chain boxes that grow geometrically one inside the next,
/// and a ray down a chain visits every node of it.
const MAX_DEPTH: usize = 32;

/// The world box of an object whose object-space box is `[lo, hi]` under `model`, swept over its
/// motion `velocity · t` for t in `times` (the shutter's ends, and 0 where rays are traced at
/// rest), widened so that the f32 ray transform and object
/// tests never find a hit outside it (a relative 1e-5 of its size and distance from the origin,
/// far above their few ulps).
pub(in crate::raytrace) fn world_box(lo: Vec3, hi: Vec3, model: Mat4, velocity: Vec3, times: &[f32]) -> [DVec3; 2] {
    let m: DMat4 = model.as_dmat4();
    let (lo, hi) = (lo.as_dvec3(), hi.as_dvec3());
    let (mut min, mut max) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    for corner in 0..8 {
        let pick = |bit: usize, a: f64, b: f64| if corner & bit != 0 { b } else { a };
        let p = DVec3::new(pick(1, lo.x, hi.x), pick(2, lo.y, hi.y), pick(4, lo.z, hi.z));
        let w = m.transform_point3(p);
        for &t in times {
            let moved = w + velocity.as_dvec3() * f64::from(t);
            (min, max) = (min.min(moved), max.max(moved));
        }
    }
    let pad = 1e-5 * (min.abs().max(max.abs()).max_element() + (max - min).max_element());
    [min - DVec3::splat(pad), max + DVec3::splat(pad)]
}

/// The top-level nodes over `boxes` (object i's world box at i), threaded for a traversal
/// without a stack: in depth-first order (a node's first child right after it), each node's
/// `count` is the node to go to once its subtree is done or missed (its skip link,
/// [`TLAS_END`] past the last), with [`TLAS_LEAF`] set on a leaf, whose `left_or_first` is its one
/// object's index. WORKAROUND(lavapipe 25.0): a stack indexed per lane lives in scratch memory,
/// and each push and pop is a scatter or gather lane by lane
/// (docs/bench.md#ray-tracing-at-scale-issue-22). The binned SAH, or where its tree is deeper
/// than [`MAX_DEPTH`], object medians (depth ⌈log₂ n⌉ + 1).
pub(in crate::raytrace) fn build(boxes: &[[DVec3; 2]]) -> Vec<GpuNode> {
    let mut bvh = Bvh::over_boxes(boxes, SplitMethod::Sah, 1);
    if !bvh.nodes.is_empty() && bvh.depth(0) > MAX_DEPTH {
        bvh = Bvh::over_boxes(boxes, SplitMethod::Median, 1);
    }
    if bvh.nodes.is_empty() {
        return Vec::new();
    }
    // Subtree sizes, children after parents in `bvh.nodes`: filled from the back.
    let mut size = vec![1u32; bvh.nodes.len()];
    for i in (0..bvh.nodes.len()).rev() {
        let n = &bvh.nodes[i];
        if n.count == 0 {
            let l = n.left_or_first as usize;
            size[i] = 1 + size[l] + size[l + 1];
        }
    }
    let mut out = vec![<GpuNode as bytemuck::Zeroable>::zeroed(); bvh.nodes.len()];
    // (node of bvh, its place in `out`, its skip link)
    let mut todo = vec![(0usize, 0u32, TLAS_END)];
    while let Some((i, at, skip)) = todo.pop() {
        let n = &bvh.nodes[i];
        let leaf = n.count > 0;
        out[at as usize] = GpuNode {
            min_corner: n.min,
            left_or_first: if leaf { bvh.indices[n.left_or_first as usize] } else { 0 },
            max_corner: n.max,
            count: skip | if leaf { TLAS_LEAF } else { 0 },
        };
        if !leaf {
            let l = n.left_or_first as usize;
            let right = at + 1 + size[l];
            todo.push((l + 1, right, skip));
            todo.push((l, at + 1, right));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_object_is_in_one_leaf_inside_its_parents_box() {
        // A row of boxes growing geometrically: the SAH's worst case for depth.
        let boxes: Vec<[DVec3; 2]> = (0..3000)
            .map(|i| {
                let x = 1.01f64.powi(i);
                [DVec3::new(x, 0.0, 0.0), DVec3::new(x + 0.5, 1.0, 1.0)]
            })
            .collect();
        let nodes = build(&boxes);
        let skip = |n: &GpuNode| n.count & !TLAS_LEAF;
        assert_eq!(skip(&nodes[0]), TLAS_END, "the root's subtree is the whole tree");
        let mut seen = vec![0; boxes.len()];
        // Where the subtree of each node above the current one ends.
        let mut above: Vec<u32> = vec![];
        let mut depth = 0;
        for (i, n) in nodes.iter().enumerate() {
            let i = i as u32;
            while above.last().is_some_and(|&end| end <= i) {
                above.pop();
            }
            depth = depth.max(above.len() + 1);
            let end = if skip(n) == TLAS_END { nodes.len() as u32 } else { skip(n) };
            if let Some(&parent_end) = above.last() {
                assert!(end <= parent_end, "node {i}'s subtree ends inside its parent's");
            }
            assert!(end > i, "node {i} skips forward");
            if n.count & TLAS_LEAF != 0 {
                // A leaf skips to the next node: entering everything visits each node once.
                assert_eq!(end, i + 1);
                let [lo, hi] = boxes[n.left_or_first as usize];
                assert!(
                    Vec3::from(n.min_corner).as_dvec3().cmple(lo).all()
                        && Vec3::from(n.max_corner).as_dvec3().cmpge(hi).all()
                );
                seen[n.left_or_first as usize] += 1;
                continue;
            }
            assert!(end >= i + 3, "an inner node has two children");
            for k in &nodes[i as usize + 1..end as usize] {
                assert!((0..3).all(|a| n.min_corner[a] <= k.min_corner[a] && n.max_corner[a] >= k.max_corner[a]));
            }
            above.push(end);
        }
        assert!(seen.iter().all(|&s| s == 1), "each object in exactly one leaf");
        assert!(depth <= MAX_DEPTH, "depth {depth}");
    }
}
