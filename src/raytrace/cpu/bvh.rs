//! A bounding volume hierarchy over triangles, built on the CPU with the binned surface area
//! heuristic (Wald, "On fast Construction of SAH-based Bounding Volume Hierarchies", IEEE RT 2007)
//! into a flat array of 32-byte nodes ready for a GPU storage buffer, and an f64 reference
//! traversal.

use glam::{DVec3, Vec3A};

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

/// A box in f32 SIMD lanes, as the builder keeps them.
#[derive(Clone, Copy, Debug)]
struct Box3 {
    min: Vec3A,
    max: Vec3A,
}

impl Box3 {
    const EMPTY: Self = Self { min: Vec3A::INFINITY, max: Vec3A::NEG_INFINITY };

    fn grow(self, other: Self) -> Self {
        Self { min: self.min.min(other.min), max: self.max.max(other.max) }
    }

    fn grow_point(self, p: Vec3A) -> Self {
        Self { min: self.min.min(p), max: self.max.max(p) }
    }

    /// The surface area, summed in f64 (the SAH compares areas of very different sizes).
    fn area(self) -> f64 {
        let e = (self.max - self.min).max(Vec3A::ZERO).as_dvec3();
        2.0 * (e.x * e.y + e.y * e.z + e.z * e.x)
    }
}

/// How a build splits.
struct Input {
    method: SplitMethod,
    /// The largest leaf: [`MAX_LEAF`] for triangles, 1 for a tree of objects.
    max_leaf: usize,
}

/// One box to be placed: its bounds, centroid and index, in f32 (SIMD lanes; a triangle's box
/// is exact in f32, another box is rounded outwards first). The build partitions these records
/// themselves, not indices into them, so that each pass reads them in order
/// (docs/bench.md#bvh-build).
#[derive(Clone, Copy, Debug)]
struct Prim {
    bounds: Box3,
    centroid: Vec3A,
    index: u32,
}

/// A node's box and its centroids' box.
#[derive(Clone, Copy, Debug)]
struct Bounds {
    boxes: Box3,
    centroids: Box3,
}

fn bounds(prims: &[Prim]) -> Bounds {
    prims.iter().fold(Bounds { boxes: Box3::EMPTY, centroids: Box3::EMPTY }, |b, p| Bounds {
        boxes: b.boxes.grow(p.bounds),
        centroids: b.centroids.grow_point(p.centroid),
    })
}

/// Builds one subtree over `prims` (a slice of the whole list starting at `offset`) into
/// `nodes`, its root at `nodes[0]`, children in adjacent pairs, leaves' `left_or_first`
/// indexing the whole list.
struct Builder<'a> {
    input: &'a Input,
    prims: &'a mut [Prim],
    offset: usize,
    nodes: Vec<BvhNode>,
}

impl Builder<'_> {
    /// Fill node `node` with `prims[first..first + count]` (their bounds `b`), splitting it if
    /// the split method says so.
    fn build(&mut self, node: usize, first: usize, count: usize, b: Bounds) {
        self.nodes[node] = leaf(b.boxes, self.offset + first, count);
        let Some((mid, left, right)) = split(self.input, &mut self.prims[first..first + count], b) else {
            return;
        };
        let child = self.nodes.len();
        self.nodes.extend([BvhNode::default(); 2]);
        self.nodes[node].left_or_first = child as u32;
        self.nodes[node].count = 0;
        self.build(child, first, mid, left);
        self.build(child + 1, first + mid, count - mid, right);
    }
}

/// A leaf of `count` boxes from `first` in `b`.
fn leaf(b: Box3, first: usize, count: usize) -> BvhNode {
    BvhNode { min: b.min.to_array(), max: b.max.to_array(), left_or_first: first as u32, count: count as u32 }
}

/// Below this many boxes a subtree is built on the thread that split it (a thread costs more).
const PARALLEL_MIN: usize = 1 << 14;

/// The subtree over `prims` (bounds `b`, `offset` into the whole list), the top `threads`
/// ways in parallel: each half of a split is a subtree of its own, and the two are joined under
/// their parent ([`join`]). The tree and its layout are the ones a single thread builds: every
/// split depends only on its own boxes, and the join keeps the depth-first order of pairs.
fn subtree(input: &Input, prims: &mut [Prim], offset: usize, b: Bounds, threads: usize) -> Vec<BvhNode> {
    let count = prims.len();
    if threads > 1 && count >= PARALLEL_MIN {
        let Some((mid, left, right)) = split(input, prims, b) else {
            return vec![leaf(b.boxes, offset, count)];
        };
        let (l, r) = prims.split_at_mut(mid);
        let (ln, rn) = std::thread::scope(|s| {
            let ln = s.spawn(|| subtree(input, l, offset, left, threads / 2));
            let rn = subtree(input, r, offset + mid, right, threads - threads / 2);
            (ln.join().expect("a BVH build thread panicked"), rn)
        });
        return join(b.boxes, ln, rn);
    }
    let mut builder = Builder { input, prims, offset, nodes: Vec::with_capacity(2 * count) };
    builder.nodes.push(BvhNode::default());
    builder.build(0, 0, count, b);
    builder.nodes
}

/// The tree of box `b` whose root's children are the roots of `l` and `r`: `[root, l₀, r₀,
/// l₁.., r₁..]`, each subtree's child indices moved by where its nodes went.
fn join(b: Box3, l: Vec<BvhNode>, r: Vec<BvhNode>) -> Vec<BvhNode> {
    let mut nodes = Vec::with_capacity(l.len() + r.len() + 1);
    nodes.push(BvhNode { left_or_first: 1, count: 0, ..leaf(b, 0, 0) });
    // l's node k ≥ 1 goes to k + 2; r's node k ≥ 1 to k + |l| + 1.
    let shift = |n: &BvhNode, by: usize| {
        if n.count == 0 {
            BvhNode { left_or_first: n.left_or_first + by as u32, ..*n }
        } else {
            *n
        }
    };
    let (ls, rs) = (2, l.len() + 1);
    nodes.push(shift(&l[0], ls));
    nodes.push(shift(&r[0], rs));
    nodes.extend(l[1..].iter().map(|n| shift(n, ls)));
    nodes.extend(r[1..].iter().map(|n| shift(n, rs)));
    nodes
}

/// Partition `prims` (bounds `b`); returns the start of the right part and both parts'
/// bounds, or `None` for a leaf.
fn split(input: &Input, prims: &mut [Prim], b: Bounds) -> Option<(usize, Bounds, Bounds)> {
    let count = prims.len();
    let cb = b.centroids;
    let extent = cb.max - cb.min;
    let axis = max_axis(extent.as_dvec3());
    let halves = |prims: &[Prim], mid: usize| Some((mid, bounds(&prims[..mid]), bounds(&prims[mid..])));
    if extent[axis] <= 0.0 {
        // All centroids coincide: no spatial split exists; halve only to bound leaf size.
        return if count > input.max_leaf { halves(prims, count / 2) } else { None };
    }
    match input.method {
        SplitMethod::Median => {
            if count <= MEDIAN_LEAF.min(input.max_leaf) {
                return None;
            }
            prims.select_nth_unstable_by(count / 2, |a, b| a.centroid[axis].total_cmp(&b.centroid[axis]));
            halves(prims, count / 2)
        }
        SplitMethod::Sah => {
            let best = best_sah_bin(prims, b)?;
            let leaf_cost = count as f64;
            if best.cost >= leaf_cost && count <= input.max_leaf {
                return None;
            }
            let (axis, binner) = (best.axis, Binner::new(cb));
            let (mut mid, mut lc, mut rc) = (0, Box3::EMPTY, Box3::EMPTY);
            for i in 0..count {
                let c = prims[i].centroid;
                if binner.bin(axis, c[axis]) <= best.bin {
                    prims.swap(i, mid);
                    mid += 1;
                    lc = lc.grow_point(c);
                } else {
                    rc = rc.grow_point(c);
                }
            }
            Some((mid, Bounds { boxes: best.left, centroids: lc }, Bounds { boxes: best.right, centroids: rc }))
        }
    }
}

/// The cheapest binned split: its axis, last left bin, cost and the two sides' boxes.
struct SahSplit {
    axis: usize,
    bin: usize,
    cost: f64,
    left: Box3,
    right: Box3,
}

/// The cheapest binned split of `prims` (bounds `b`), cost in units of one triangle test
/// relative to the node: `C_trav + (A_L N_L + A_R N_R) / A`. One pass bins every axis, and the
/// sweeps give the children's boxes.
fn best_sah_bin(prims: &[Prim], b: Bounds) -> Option<SahSplit> {
    let cb = b.centroids;
    let mut bins = [[(Box3::EMPTY, 0usize); SAH_BINS]; 3];
    let live: [bool; 3] = std::array::from_fn(|axis| cb.max[axis] > cb.min[axis]);
    let binner = Binner::new(cb);
    for p in prims {
        for axis in (0..3).filter(|&a| live[a]) {
            let bin = &mut bins[axis][binner.bin(axis, p.centroid[axis])];
            *bin = (bin.0.grow(p.bounds), bin.1 + 1);
        }
    }
    let parent = b.boxes.area();
    let mut best: Option<SahSplit> = None;
    for axis in (0..3).filter(|&a| live[a]) {
        let bins = &bins[axis];
        // Sweep from the right to get every right side's box and count, then from the left.
        let mut right = [(Box3::EMPTY, 0usize); SAH_BINS];
        let mut acc = (Box3::EMPTY, 0);
        for k in (1..SAH_BINS).rev() {
            acc = (acc.0.grow(bins[k].0), acc.1 + bins[k].1);
            right[k] = acc;
        }
        let mut left = (Box3::EMPTY, 0);
        for k in 0..SAH_BINS - 1 {
            left = (left.0.grow(bins[k].0), left.1 + bins[k].1);
            let (r, nr) = right[k + 1];
            if left.1 == 0 || nr == 0 {
                continue;
            }
            let cost = TRAVERSAL_COST + (left.0.area() * left.1 as f64 + r.area() * nr as f64) / parent;
            if best.as_ref().is_none_or(|s| cost < s.cost) {
                best = Some(SahSplit { axis, bin: k, cost, left: left.0, right: r });
            }
        }
    }
    best
}

/// The bin of a centroid along each axis of a node's centroid box: a multiply, not a divide,
/// per centroid and axis (the binning pass is the build's inner loop).
struct Binner {
    lo: Vec3A,
    scale: Vec3A,
}

impl Binner {
    fn new(cb: Box3) -> Self {
        Self { lo: cb.min, scale: SAH_BINS as f32 / (cb.max - cb.min) }
    }

    fn bin(&self, axis: usize, x: f32) -> usize {
        (((x - self.lo[axis]) * self.scale[axis]) as usize).min(SAH_BINS - 1)
    }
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
    /// most `max_leaf` (`indices` then says which box each leaf holds). Built on every core
    /// (the same tree as on one: [`subtree`]).
    pub fn over_boxes(boxes: &[[DVec3; 2]], method: SplitMethod, max_leaf: usize) -> Self {
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        Self::over_boxes_on(boxes, method, max_leaf, threads)
    }

    /// [`Bvh::over_boxes`] on `threads` threads.
    pub fn over_boxes_on(boxes: &[[DVec3; 2]], method: SplitMethod, max_leaf: usize, threads: usize) -> Self {
        let outwards = |&[min, max]: &[DVec3; 2]| {
            let down = Vec3A::from_array(min.to_array().map(|x| round_f32(x, true)));
            let up = Vec3A::from_array(max.to_array().map(|x| round_f32(x, false)));
            [down, up]
        };
        Self::over_f32_boxes(boxes.iter().map(outwards), method, max_leaf, threads)
    }

    /// The SAH BVH (leaves of at most [`MAX_LEAF`]) over triangles given by their vertices in
    /// f32, as a mesh stores them: their boxes are exact in f32, so no f64 copy of the mesh is
    /// made (a 1M-triangle mesh's was 128 MB of fresh pages).
    pub fn over_f32_triangles(tris: impl ExactSizeIterator<Item = [glam::Vec3; 3]>) -> Self {
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        let boxes = tris.map(|[a, b, c]| [a.min(b).min(c).into(), a.max(b).max(c).into()]);
        Self::over_f32_boxes(boxes, SplitMethod::Sah, MAX_LEAF, threads)
    }

    fn over_f32_boxes(
        boxes: impl ExactSizeIterator<Item = [Vec3A; 2]>,
        method: SplitMethod,
        max_leaf: usize,
        threads: usize,
    ) -> Self {
        if boxes.len() == 0 {
            return Self::default();
        }
        let mut prims: Vec<Prim> = boxes
            .enumerate()
            .map(|(i, [min, max])| Prim { bounds: Box3 { min, max }, centroid: 0.5 * (min + max), index: i as u32 })
            .collect();
        let b = bounds(&prims);
        let nodes = subtree(&Input { method, max_leaf }, &mut prims, 0, b, threads);
        Self { nodes, indices: prims.iter().map(|p| p.index).collect() }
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
