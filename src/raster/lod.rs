//! Levels of detail: each procedural shape is cut at load time into a chain of levels, chord
//! counts in powers of two from `MIN_SEGMENTS` to `MAX_SEGMENTS` plus the exact cut each object
//! needs for the first camera, all in one vertex / index buffer; each frame every object draws
//! the coarsest level that keeps its screen-space sagitta within the bound for that frame's
//! camera ([`choose`], the same `object_tolerance` as the first tessellation). Nothing is
//! allocated per frame: a frame only picks another index range and vertex offset.
//!
//! Why the exact levels: with them the first camera's choice is today's exact N, so a headless
//! render (one camera) draws the very triangles it drew before the chain existed.
//!
//! Spacing: level k+1 has twice level k's chords, so the coarsest level that covers the exact N
//! has fewer than 2N chords (its coarser neighbour has fewer than N): under 2× the minimal
//! triangles for a shape cut along one circle (disc, cylinder, cone), under 4× (plus the
//! rounding of one chord) for one cut along two (sphere, torus). Memory is a geometric series:
//! a chain holds under 4/3 of its finest level's vertices for the sphere (each level a quarter
//! of the next), about 2× for the one-circle shapes (2.02× for the cylinder, whose levels each
//! have a few fixed vertices) and under 2× for the torus (whose last levels double the tube
//! alone). Measured in tests/raster_lod.rs; the numbers are in docs/raster.md.

use crate::geometry::mesh::MeshData;
use crate::raster::tessellate::{
    circle_segments, plan, plan_mesh, sagitta, Plan, ViewBound, MAX_SEGMENTS, MIN_SEGMENTS,
};
use crate::scene::Shape;

/// One level: its cut and where its triangles lie in the chain's buffers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Level {
    pub plan: Plan,
    pub first_index: u32,
    pub index_count: u32,
    /// Added to each index (the level's indices count from its own first vertex).
    pub vertex_offset: i32,
    pub vertex_count: u32,
}

/// The label of the chain `shape`'s objects share (one per shape and its parameters), or
/// `None` for a shape that is not cut by a chord count (OBJ meshes, planes, cubes, polygons).
pub fn chain_label(shape: &Shape) -> Option<String> {
    Some(match shape {
        Shape::Sphere => "sphere levels".into(),
        Shape::Disc => "disc levels".into(),
        Shape::Cylinder { caps } => format!("cylinder caps={caps} levels"),
        Shape::Cone { caps } => format!("cone caps={caps} levels"),
        Shape::Torus { major, minor } => format!("torus R={major} r={minor} levels"),
        Shape::Mesh { .. } | Shape::Plane | Shape::Cube | Shape::Polygon { .. } => return None,
    })
}

/// The power-of-two cuts of `shape` whose chord counts are at most `finest` (≤ MAX_SEGMENTS),
/// coarsest first. The torus's tube gets the fewest chords whose sagitta is within its ring's,
/// as the first tessellation splits the tolerance between them; after the ring reaches
/// `finest`, the tube keeps doubling until it does too, so the last level covers any cut.
pub fn power_plans(shape: &Shape, finest: u32) -> Vec<Plan> {
    let finest = finest.clamp(MIN_SEGMENTS, MAX_SEGMENTS);
    let counts: Vec<u32> = std::iter::once(MIN_SEGMENTS)
        .chain((2..).map(|k| 1u32 << k).take_while(|&n| n <= finest))
        .chain((finest > MIN_SEGMENTS && !finest.is_power_of_two()).then_some(finest))
        .collect();
    match shape {
        Shape::Sphere => counts.into_iter().filter(|&n| n >= 4).map(Plan::Sphere).collect(),
        Shape::Disc => counts.into_iter().map(Plan::Disc).collect(),
        Shape::Cylinder { .. } => counts.into_iter().map(Plan::Cylinder).collect(),
        Shape::Cone { .. } => counts.into_iter().map(Plan::Cone).collect(),
        Shape::Torus { major, minor } => {
            let ring = (major + minor) as f64;
            let mut out: Vec<Plan> = Vec::new();
            let mut n = MIN_SEGMENTS as u64;
            loop {
                let around = (n.min(finest as u64)) as u32;
                let tube = circle_segments(*minor as f64, sagitta(ring, n.min(u32::MAX as u64) as u32)).min(finest);
                let plan = Plan::Torus { around, tube };
                if out.last() != Some(&plan) {
                    out.push(plan);
                }
                if around == finest && tube == finest || n > 1 << 40 {
                    break;
                }
                n = if n == MIN_SEGMENTS as u64 { 4 } else { n * 2 };
            }
            out
        }
        Shape::Mesh { .. } | Shape::Plane | Shape::Cube | Shape::Polygon { .. } => Vec::new(),
    }
}

/// A shape's levels in one mesh, coarsest (fewest triangles) first.
#[derive(Default)]
pub struct Chain {
    pub mesh: MeshData,
    pub levels: Vec<Level>,
}

impl Chain {
    /// The power-of-two levels of `shape` up to `finest` chords.
    pub fn new(shape: &Shape, finest: u32) -> Self {
        let mut chain = Self { mesh: MeshData::default(), levels: Vec::new() };
        for plan in power_plans(shape, finest) {
            chain.add(shape, plan);
        }
        chain
    }

    /// The level cut by `plan`, appended (after the levels already there) if it is new; its index.
    pub fn add(&mut self, shape: &Shape, plan: Plan) -> usize {
        if let Some(i) = self.levels.iter().position(|l| l.plan == plan) {
            return i;
        }
        let (_, data) = plan_mesh(&plan, shape)
            .expect("only polygons fail to tessellate, and they have no chain")
            .expect("a chained shape is procedural");
        let level = Level {
            plan,
            first_index: self.mesh.indices.len() as u32,
            index_count: data.indices.len() as u32,
            vertex_offset: self.mesh.vertices.len() as i32,
            vertex_count: data.vertices.len() as u32,
        };
        self.mesh.vertices.extend_from_slice(&data.vertices);
        self.mesh.indices.extend_from_slice(&data.indices);
        // Kept sorted by triangles (the order of the buffers does not matter), so that the first
        // level that covers a cut is the coarsest.
        let at = self.levels.partition_point(|l| l.index_count <= level.index_count);
        self.levels.insert(at, level);
        at
    }
}

/// The coarsest of `levels` (sorted coarsest first) cut at least as finely as `wanted` in
/// every count, so within the bound `wanted` was planned for; the finest when none is (a chain
/// cut short by the triangle budget).
pub fn choose(levels: &[Level], wanted: &Plan) -> usize {
    levels.iter().position(|l| l.plan.covers(wanted)).unwrap_or(levels.len().saturating_sub(1))
}

/// The finest power of two (≤ MAX_SEGMENTS) the chains of `shapes` may reach with their
/// power-of-two levels holding no more than `budget` triangles in all (each distinct chain
/// counted once): the chains are memory made at load, held to the frame's triangle budget.
pub fn finest_within(shapes: &[&Shape], budget: u64) -> u32 {
    let mut distinct: Vec<(String, &Shape)> = Vec::new();
    for s in shapes {
        if let Some(label) = chain_label(s) {
            if !distinct.iter().any(|(l, _)| *l == label) {
                distinct.push((label, s));
            }
        }
    }
    let stored = |finest: u32| -> u64 {
        distinct.iter().map(|(_, s)| power_plans(s, finest).iter().map(|p| p.triangles(s)).sum::<u64>()).sum()
    };
    let mut finest = MAX_SEGMENTS;
    while finest > 4 && stored(finest) > budget {
        finest /= 2;
    }
    finest
}

/// The level of `levels` an object of `shape` placed by `model` draws for `view`: the window's
/// and the headless renderer's per-frame choice ([`choose`] of the cut [`plan`] asks for).
pub fn level_for(levels: &[Level], shape: &Shape, model: &glam::Mat4, view: &ViewBound) -> usize {
    choose(levels, &plan(shape, model, view))
}
