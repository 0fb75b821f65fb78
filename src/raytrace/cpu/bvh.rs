//! A bounding volume hierarchy over triangles, built on the CPU with the binned surface area
//! heuristic (Wald, "On fast Construction of SAH-based Bounding Volume Hierarchies", IEEE RT 2007)
//! into a flat array of 32-byte nodes ready for a GPU storage buffer, and an f64 reference
//! traversal.

use glam::DVec3;

use super::ray::{max_axis, Hit, Ray};
use super::triangle::Triangle;

/// One node, laid out for a std430 storage buffer (two 16-byte rows).
/// `count == 0`: interior, children at `left_or_first` and `left_or_first + 1`.
/// `count > 0`: leaf of the triangles `indices[left_or_first .. left_or_first + count]`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BvhNode {
    pub min: [f32; 3],
    pub left_or_first: u32,
    pub max: [f32; 3],
    pub count: u32,
}

/// How a node's triangles are divided between its children.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SplitMethod {
    /// Binned SAH over centroids ([`SAH_BINS`] bins per axis), leaf when splitting costs more.
    Sah,
    /// Object median on the widest centroid axis down to [`MEDIAN_LEAF`] triangles (comparison).
    Median,
}

/// SAH cost of visiting a node, relative to one triangle test (the usual 1:1 model).
pub const TRAVERSAL_COST: f64 = 1.0;
/// Bins per axis of the binned SAH.
pub const SAH_BINS: usize = 16;
/// Largest SAH leaf (split even when the SAH says not to, bounding per-leaf GPU work).
pub const MAX_LEAF: usize = 8;
/// Leaf size of the median builder.
pub const MEDIAN_LEAF: usize = 4;

/// The flat BVH: `nodes[0]` is the root (absent for no triangles); `indices` permutes the
/// triangle list so every leaf's triangles are contiguous.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Bvh {
    pub nodes: Vec<BvhNode>,
    pub indices: Vec<u32>,
}

#[derive(Clone, Copy, Debug)]
struct Aabb {
    min: DVec3,
    max: DVec3,
}

impl Aabb {
    const EMPTY: Self = Self { min: DVec3::INFINITY, max: DVec3::NEG_INFINITY };

    fn grow(self, other: Self) -> Self {
        Self { min: self.min.min(other.min), max: self.max.max(other.max) }
    }

    fn grow_point(self, p: DVec3) -> Self {
        self.grow(Self { min: p, max: p })
    }

    fn area(self) -> f64 {
        let e = (self.max - self.min).max(DVec3::ZERO);
        2.0 * (e.x * e.y + e.y * e.z + e.z * e.x)
    }
}

fn triangle_box(t: &Triangle) -> Aabb {
    t.v.iter().fold(Aabb::EMPTY, |b, &p| b.grow_point(p))
}

/// f64 → f32 rounded towards -∞ (`down`) or +∞, so the stored box always contains the f64 one.
fn round_f32(x: f64, down: bool) -> f32 {
    let f = x as f32;
    match (down, (f as f64).partial_cmp(&x)) {
        (true, Some(std::cmp::Ordering::Greater)) => f.next_down(),
        (false, Some(std::cmp::Ordering::Less)) => f.next_up(),
        _ => f,
    }
}

fn node_box(n: &BvhNode) -> Aabb {
    Aabb { min: DVec3::from(n.min.map(f64::from)), max: DVec3::from(n.max.map(f64::from)) }
}

struct Builder {
    boxes: Vec<Aabb>,
    centroids: Vec<DVec3>,
    indices: Vec<u32>,
    nodes: Vec<BvhNode>,
    method: SplitMethod,
    /// The largest leaf: [`MAX_LEAF`] for triangles, 1 for a tree of objects.
    max_leaf: usize,
}

impl Builder {
    fn bounds(&self, range: std::ops::Range<usize>) -> (Aabb, Aabb) {
        self.indices[range].iter().fold((Aabb::EMPTY, Aabb::EMPTY), |(b, c), &i| {
            let i = i as usize;
            (b.grow(self.boxes[i]), c.grow_point(self.centroids[i]))
        })
    }

    /// Fill node `node` with the triangles `indices[first..first + count]`, splitting it if the
    /// split method says so.
    fn build(&mut self, node: usize, first: usize, count: usize) {
        let (bounds, centroid_bounds) = self.bounds(first..first + count);
        self.nodes[node] = BvhNode {
            min: bounds.min.to_array().map(|x| round_f32(x, true)),
            max: bounds.max.to_array().map(|x| round_f32(x, false)),
            left_or_first: first as u32,
            count: count as u32,
        };
        let Some(mid) = self.split(first, count, centroid_bounds) else {
            return;
        };
        let left = self.nodes.len();
        self.nodes.extend([BvhNode::default(); 2]);
        self.nodes[node].left_or_first = left as u32;
        self.nodes[node].count = 0;
        self.build(left, first, mid - first);
        self.build(left + 1, mid, first + count - mid);
    }

    /// Partition `indices[first..first + count]`; returns the start of the right half, or `None`
    /// for a leaf.
    fn split(&mut self, first: usize, count: usize, cb: Aabb) -> Option<usize> {
        let extent = cb.max - cb.min;
        let axis = max_axis(extent);
        let range = first..first + count;
        if extent[axis] <= 0.0 {
            // All centroids coincide: no spatial split exists; halve only to bound leaf size.
            return (count > self.max_leaf).then_some(first + count / 2);
        }
        match self.method {
            SplitMethod::Median => {
                if count <= MEDIAN_LEAF.min(self.max_leaf) {
                    return None;
                }
                let c = &self.centroids;
                self.indices[range]
                    .select_nth_unstable_by(count / 2, |&a, &b| c[a as usize][axis].total_cmp(&c[b as usize][axis]));
                Some(first + count / 2)
            }
            SplitMethod::Sah => {
                let (axis, bin, cost) = self.best_sah_bin(first, count, cb)?;
                let leaf_cost = count as f64;
                if cost >= leaf_cost && count <= self.max_leaf {
                    return None;
                }
                let bin_of = |c: DVec3| sah_bin(c[axis], cb.min[axis], cb.max[axis]);
                let (centroids, idx) = (&self.centroids, &mut self.indices[range]);
                let mut mid = 0;
                for i in 0..count {
                    if bin_of(centroids[idx[i] as usize]) <= bin {
                        idx.swap(i, mid);
                        mid += 1;
                    }
                }
                Some(first + mid)
            }
        }
    }

    /// The cheapest binned split `(axis, last left bin, cost)`, cost in units of one triangle
    /// test relative to the node: `C_trav + (A_L N_L + A_R N_R) / A`.
    fn best_sah_bin(&self, first: usize, count: usize, cb: Aabb) -> Option<(usize, usize, f64)> {
        let mut best: Option<(usize, usize, f64)> = None;
        let (parent, _) = self.bounds(first..first + count);
        for axis in 0..3 {
            if cb.max[axis] <= cb.min[axis] {
                continue;
            }
            let mut bins = [(Aabb::EMPTY, 0usize); SAH_BINS];
            for &i in &self.indices[first..first + count] {
                let b = sah_bin(self.centroids[i as usize][axis], cb.min[axis], cb.max[axis]);
                bins[b].0 = bins[b].0.grow(self.boxes[i as usize]);
                bins[b].1 += 1;
            }
            // Sweep from the right to get every right-side area and count, then from the left.
            let mut right = [(0.0, 0usize); SAH_BINS];
            let mut acc = (Aabb::EMPTY, 0);
            for b in (1..SAH_BINS).rev() {
                acc = (acc.0.grow(bins[b].0), acc.1 + bins[b].1);
                right[b] = (acc.0.area(), acc.1);
            }
            let mut left = (Aabb::EMPTY, 0);
            for b in 0..SAH_BINS - 1 {
                left = (left.0.grow(bins[b].0), left.1 + bins[b].1);
                let (ar, nr) = right[b + 1];
                if left.1 == 0 || nr == 0 {
                    continue;
                }
                let cost = TRAVERSAL_COST + (left.0.area() * left.1 as f64 + ar * nr as f64) / parent.area();
                if best.is_none_or(|(_, _, c)| cost < c) {
                    best = Some((axis, b, cost));
                }
            }
        }
        best
    }
}

fn sah_bin(x: f64, lo: f64, hi: f64) -> usize {
    (((x - lo) / (hi - lo) * SAH_BINS as f64) as usize).min(SAH_BINS - 1)
}

impl Bvh {
    /// Build with the binned SAH.
    pub fn build(tris: &[Triangle]) -> Self {
        Self::build_with(tris, SplitMethod::Sah)
    }

    pub fn build_with(tris: &[Triangle], method: SplitMethod) -> Self {
        let boxes: Vec<[DVec3; 2]> = tris.iter().map(triangle_box).map(|b| [b.min, b.max]).collect();
        Self::over_boxes(&boxes, method, MAX_LEAF)
    }

    /// A BVH over boxes `[min, max]` (triangles', or objects' for a top-level tree), leaves of at
    /// most `max_leaf` (`indices` then says which box each leaf holds).
    pub fn over_boxes(boxes: &[[DVec3; 2]], method: SplitMethod, max_leaf: usize) -> Self {
        let boxes: Vec<Aabb> = boxes.iter().map(|&[min, max]| Aabb { min, max }).collect();
        let centroids = boxes.iter().map(|b| 0.5 * (b.min + b.max)).collect();
        let n = boxes.len();
        let mut builder = Builder {
            boxes,
            centroids,
            indices: (0..n as u32).collect(),
            nodes: Vec::with_capacity(2 * n),
            method,
            max_leaf,
        };
        if n > 0 {
            builder.nodes.push(BvhNode::default());
            builder.build(0, 0, n);
        }
        Self { nodes: builder.nodes, indices: builder.indices }
    }

    /// Depth of the tree below `node` (a leaf is 1; a depth-first walk that pushes both children
    /// holds at most depth + 1 entries).
    pub fn depth(&self, node: usize) -> usize {
        let n = &self.nodes[node];
        if n.count > 0 {
            return 1;
        }
        let l = n.left_or_first as usize;
        1 + self.depth(l).max(self.depth(l + 1))
    }

    /// The SAH cost of the tree (expected cost of a random ray that hits the root box, in units
    /// of one triangle test): `Σ_interior C_trav A(n)/A(root) + Σ_leaf count A(n)/A(root)`.
    pub fn sah_cost(&self) -> f64 {
        let Some(root) = self.nodes.first() else {
            return 0.0;
        };
        let root_area = node_box(root).area();
        self.nodes
            .iter()
            .map(|n| {
                let weight = if n.count == 0 { TRAVERSAL_COST } else { n.count as f64 };
                weight * node_box(n).area() / root_area
            })
            .sum()
    }

    /// The closest hit over `tris` (the list the BVH was built from), watertight test.
    pub fn intersect(&self, tris: &[Triangle], ray: &Ray, t_min: f64, mut t_max: f64) -> Option<Hit> {
        if self.nodes.is_empty() {
            return None;
        }
        let inv = ray.dir.recip();
        let mut best = None;
        // A Vec, not a fixed array: SAH trees of pathological inputs can be deep.
        let mut stack = vec![0usize];
        while let Some(index) = stack.pop() {
            let node = &self.nodes[index];
            if slab(node, ray.origin, inv, t_min, t_max).is_none() {
                continue;
            }
            let first = node.left_or_first as usize;
            if node.count > 0 {
                for &i in &self.indices[first..first + node.count as usize] {
                    if let Some(h) = tris[i as usize].intersect_watertight(ray, t_min, t_max) {
                        t_max = h.t;
                        best = Some(h);
                    }
                }
                continue;
            }
            // Push the farther child first so the nearer one is visited first.
            let (l, r) = (&self.nodes[first], &self.nodes[first + 1]);
            let (tl, tr) = (slab(l, ray.origin, inv, t_min, t_max), slab(r, ray.origin, inv, t_min, t_max));
            let near_first = tl.unwrap_or(f64::INFINITY) <= tr.unwrap_or(f64::INFINITY);
            let order = if near_first { [first + 1, first] } else { [first, first + 1] };
            stack.extend(order);
        }
        best
    }
}

/// Ray/box slab test; the entry distance if the ray meets the box in `(t_min, t_max)`. The exit
/// distance is widened by `1 + 2γ₃` (Ize, "Robust BVH Ray Traversal", JCGT 2(2), 2013) so that
/// rounding never culls a box the ray touches. An axis the ray is parallel to is a pure
/// inside/outside test (its products would be `0 · ∞ = NaN` for an origin on the slab plane).
fn slab(n: &BvhNode, o: DVec3, inv: DVec3, t_min: f64, t_max: f64) -> Option<f64> {
    let b = node_box(n);
    let gamma3 = 3.0 * f64::EPSILON / 2.0 / (1.0 - 3.0 * f64::EPSILON / 2.0);
    let (mut near, mut far) = (t_min, t_max);
    for k in 0..3 {
        if inv[k].is_infinite() {
            if o[k] < b.min[k] || o[k] > b.max[k] {
                return None;
            }
            continue;
        }
        let (t0, t1) = ((b.min[k] - o[k]) * inv[k], (b.max[k] - o[k]) * inv[k]);
        near = near.max(t0.min(t1));
        far = far.min(t0.max(t1) * (1.0 + 2.0 * gamma3));
    }
    (near <= far).then_some(near)
}
