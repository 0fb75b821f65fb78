//! The top level of the compute path's two-level BVH: a binned-SAH tree over the objects' world
//! boxes (the analytic shapes and the mesh instances), one object per leaf, flattened into the
//! front of the node buffer; each mesh's own triangle BVH stays below it. A kernel that does not
//! compile its objects in (more than variant.rs's `SPECIALISED_OBJECTS`) traverses it
//! (raytrace/traversal.glsl's `trace_objects`), so a ray's cost grows like the tree's depth, not
//! the object count (docs/bench.md#ray-tracing-at-scale-issue-22).

use glam::{DMat4, DVec3, Mat4, Vec3};

use crate::raytrace::cpu::bvh::{Bvh, SplitMethod};

use super::abi::GpuNode;
use super::BVH_STACK;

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

/// The top-level nodes over `boxes` (object i's world box at i): leaves of one object, whose
/// `left_or_first` is the object's index. The binned SAH, or where its tree is deeper than the
/// kernel's traversal stack, object medians (depth ⌈log₂ n⌉ + 1).
pub(in crate::raytrace) fn build(boxes: &[[DVec3; 2]]) -> Vec<GpuNode> {
    let mut bvh = Bvh::over_boxes(boxes, SplitMethod::Sah, 1);
    // A depth-first walk that pushes both children holds at most depth + 1 entries.
    if !bvh.nodes.is_empty() && bvh.depth(0) + 1 > BVH_STACK {
        bvh = Bvh::over_boxes(boxes, SplitMethod::Median, 1);
    }
    bvh.nodes
        .iter()
        .map(|n| GpuNode {
            min_corner: n.min,
            left_or_first: if n.count > 0 { bvh.indices[n.left_or_first as usize] } else { n.left_or_first },
            max_corner: n.max,
            count: n.count,
        })
        .collect()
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
        let mut seen = vec![0; boxes.len()];
        let mut stack = vec![(0usize, 1usize)];
        let mut depth = 0;
        while let Some((i, d)) = stack.pop() {
            depth = depth.max(d);
            let n = &nodes[i];
            if n.count > 0 {
                assert_eq!(n.count, 1);
                let [lo, hi] = boxes[n.left_or_first as usize];
                assert!(
                    Vec3::from(n.min_corner).as_dvec3().cmple(lo).all()
                        && Vec3::from(n.max_corner).as_dvec3().cmpge(hi).all()
                );
                seen[n.left_or_first as usize] += 1;
                continue;
            }
            for c in [n.left_or_first as usize, n.left_or_first as usize + 1] {
                let (p, k) = (&nodes[i], &nodes[c]);
                assert!((0..3).all(|a| p.min_corner[a] <= k.min_corner[a] && p.max_corner[a] >= k.max_corner[a]));
                stack.push((c, d + 1));
            }
        }
        assert!(seen.iter().all(|&s| s == 1), "each object in exactly one leaf");
        assert!(depth < BVH_STACK, "depth {depth}");
    }
}
