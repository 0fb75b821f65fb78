//! The f64 CPU reference for meshes: watertight triangle intersection against Möller–Trumbore,
//! and the BVH (its GPU layout, traversal against brute force, SAH against a median split).

mod common;

use ashlar::raytrace::cpu::bvh::{Bvh, BvhNode, SplitMethod};
use ashlar::raytrace::cpu::triangle::Triangle;
use ashlar::raytrace::cpu::Ray;
use ashlar::sampling::Rng;
use common::cpu::{close, dv, unit};
use glam::DVec3;

// ---------------------------------------------------------------- triangles

#[test]
fn watertight_and_moller_trumbore_agree_off_edges() {
    let mut rng = Rng::new(9, 0);
    let mut hits = 0;
    for _ in 0..20_000 {
        let tri = Triangle::new(unit(&mut rng), unit(&mut rng), unit(&mut rng), 0);
        let origin = unit(&mut rng) * 3.0;
        let ray = Ray::new(origin, unit(&mut rng) * 0.5 - origin);
        let (a, b) = (tri.intersect_watertight(&ray, 0.0, 1e9), tri.intersect_moller_trumbore(&ray, 0.0, 1e9));
        match (a, b) {
            (Some(a), Some(b)) => {
                hits += 1;
                assert!(close(a.t, b.t, 1e-9), "{} vs {}", a.t, b.t);
                assert_eq!(a.normal, b.normal);
            }
            (None, None) => {}
            _ => panic!("disagree: {a:?} {b:?} for {tri:?} {ray:?}"),
        }
    }
    assert!(hits > 2500, "{hits}");
}

/// A 16×16 heightfield of triangle pairs over [-1, 1]², vertices jittered so nothing is exact.
fn mesh(rng: &mut Rng) -> (Vec<Triangle>, Vec<Vec<DVec3>>) {
    let n = 16;
    let v: Vec<Vec<DVec3>> = (0..=n)
        .map(|i| {
            (0..=n)
                .map(|j| {
                    let jitter = |rng: &mut Rng| (rng.next_f64() - 0.5) * 0.3 / n as f64;
                    let x = -1.0 + 2.0 * j as f64 / n as f64 + jitter(rng);
                    let z = -1.0 + 2.0 * i as f64 / n as f64 + jitter(rng);
                    dv(x, 0.1 * (rng.next_f64() - 0.5), z)
                })
                .collect()
        })
        .collect();
    let mut tris = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let (a, b, c, d) = (v[i][j], v[i][j + 1], v[i + 1][j + 1], v[i + 1][j]);
            let id = tris.len() as u32;
            tris.push(Triangle::new(a, c, b, id));
            tris.push(Triangle::new(a, d, c, id + 1));
        }
    }
    (tris, v)
}

#[test]
fn rays_through_shared_edges_and_vertices_never_slip_through() {
    let mut rng = Rng::new(10, 0);
    let (tris, v) = mesh(&mut rng);
    // Targets: interior vertices, and points along interior edges (grid edges and diagonals).
    let mut targets = Vec::new();
    for i in 1..16 {
        for j in 1..16 {
            targets.push(v[i][j]);
            for (a, b) in [(v[i][j], v[i][j + 1]), (v[i][j], v[i + 1][j]), (v[i][j], v[i + 1][j + 1])] {
                for _ in 0..40 {
                    let s = rng.next_f64();
                    targets.push(a + s * (b - a));
                }
            }
        }
    }
    let mut counts = [[0usize; 4]; 2]; // [test][0, 1, 2, 3+ hits]
    for &target in &targets {
        let origin = target + dv(rng.next_f64() - 0.5, 2.0 + rng.next_f64(), rng.next_f64() - 0.5);
        let ray = Ray::new(origin, target - origin);
        let w = tris.iter().filter(|t| t.intersect_watertight(&ray, 0.0, 2.0).is_some()).count();
        let m = tris.iter().filter(|t| t.intersect_moller_trumbore(&ray, 0.0, 2.0).is_some()).count();
        counts[0][w.min(3)] += 1;
        counts[1][m.min(3)] += 1;
    }
    println!(
        "edges: {} rays; hits per ray [0, 1, 2, 3+]: watertight {:?}, möller-trumbore {:?}",
        targets.len(),
        counts[0],
        counts[1]
    );
    assert_eq!(counts[0][0], 0, "watertight let rays through");
}

// ---------------------------------------------------------------- BVH

fn soup(rng: &mut Rng, n: usize) -> Vec<Triangle> {
    (0..n)
        .map(|i| {
            let c = dv(rng.next_f64(), rng.next_f64(), rng.next_f64()) * 20.0 - 10.0;
            let size = 0.05 + 0.5 * rng.next_f64();
            Triangle::new(c + unit(rng) * size, c + unit(rng) * size, c + unit(rng) * size, i as u32)
        })
        .collect()
}

#[test]
fn bvh_node_layout_is_gpu_ready() {
    assert_eq!(std::mem::size_of::<BvhNode>(), 32);
    assert_eq!(std::mem::align_of::<BvhNode>(), 4);
    let tris = soup(&mut Rng::new(11, 0), 500);
    for method in [SplitMethod::Sah, SplitMethod::Median] {
        let bvh = Bvh::build_with(&tris, method);
        let mut seen = bvh.indices.clone();
        seen.sort_unstable();
        assert_eq!(seen, (0..500).collect::<Vec<u32>>(), "a permutation");
        // Every leaf's triangles lie inside its box; every interior node contains its children.
        let contains = |outer: &BvhNode, lo: [f32; 3], hi: [f32; 3]| {
            (0..3).all(|k| outer.min[k] <= lo[k] && hi[k] <= outer.max[k])
        };
        let mut leaf_tris = 0;
        for n in &bvh.nodes {
            let first = n.left_or_first as usize;
            if n.count == 0 {
                for c in [&bvh.nodes[first], &bvh.nodes[first + 1]] {
                    assert!(contains(n, c.min, c.max));
                }
            } else {
                leaf_tris += n.count as usize;
                for &i in &bvh.indices[first..first + n.count as usize] {
                    for p in tris[i as usize].v {
                        let p = p.to_array();
                        assert!((0..3).all(|k| n.min[k] as f64 <= p[k] && p[k] <= n.max[k] as f64));
                    }
                }
            }
        }
        assert_eq!(leaf_tris, 500);
    }
    assert!(Bvh::build(&[]).nodes.is_empty());
}

#[test]
fn bvh_traversal_equals_brute_force() {
    let mut rng = Rng::new(12, 0);
    let tris = soup(&mut rng, 3000);
    let bvh = Bvh::build(&tris);
    let mut hits = 0;
    for _ in 0..3000 {
        let origin = unit(&mut rng) * 15.0;
        let ray = Ray::new(origin, unit(&mut rng) * 8.0 - origin);
        let brute =
            tris.iter().filter_map(|t| t.intersect_watertight(&ray, 0.0, 100.0)).min_by(|a, b| a.t.total_cmp(&b.t));
        let fast = bvh.intersect(&tris, &ray, 0.0, 100.0);
        assert_eq!(fast, brute, "{ray:?}");
        hits += fast.is_some() as usize;
    }
    // Axis-parallel rays exercise the infinite reciprocal directions.
    for _ in 0..500 {
        let o = dv(rng.next_f64(), rng.next_f64(), rng.next_f64()) * 20.0 - 10.0;
        let ray = Ray::new(o - dv(0.0, 0.0, 12.0), DVec3::Z);
        let brute =
            tris.iter().filter_map(|t| t.intersect_watertight(&ray, 0.0, 100.0)).min_by(|a, b| a.t.total_cmp(&b.t));
        assert_eq!(bvh.intersect(&tris, &ray, 0.0, 100.0), brute);
    }
    assert!(hits > 400, "{hits}");
}

#[test]
fn sah_costs_less_than_a_median_split() {
    let mut rng = Rng::new(13, 0);
    // A soup with clusters, where the median split is at its worst.
    let mut tris = soup(&mut rng, 4000);
    for t in tris.iter_mut().take(3000) {
        for p in &mut t.v {
            *p = *p * 0.05 + dv(5.0, 0.0, 0.0);
        }
    }
    let sah = Bvh::build_with(&tris, SplitMethod::Sah);
    let median = Bvh::build_with(&tris, SplitMethod::Median);
    let uniform = soup(&mut rng, 4000);
    let (su, mu) = (
        Bvh::build_with(&uniform, SplitMethod::Sah).sah_cost(),
        Bvh::build_with(&uniform, SplitMethod::Median).sah_cost(),
    );
    println!(
        "bvh SAH cost: clustered soup SAH {:.2} ({} nodes) vs median {:.2} ({} nodes); uniform soup SAH {su:.2} vs median {mu:.2}",
        sah.sah_cost(),
        sah.nodes.len(),
        median.sah_cost(),
        median.nodes.len()
    );
    assert!(sah.sah_cost() < median.sah_cost());
    assert!(su < mu);
}

/// A build on several threads (each half of a top split a subtree of its own, joined under their
/// parent: 100k boxes, above the builder's PARALLEL_MIN of 16k, split several levels down in
/// parallel) is the tree one thread builds, node for node and in the same layout, since every
/// split depends only on its own boxes and the join keeps the depth-first order of pairs.
#[test]
fn a_parallel_bvh_build_is_the_single_threaded_tree() {
    let tris = soup(&mut Rng::new(14, 0), 100_000);
    let boxes: Vec<[DVec3; 2]> =
        tris.iter().map(|t| [t.v[0].min(t.v[1]).min(t.v[2]), t.v[0].max(t.v[1]).max(t.v[2])]).collect();
    let build = |threads| Bvh::over_boxes_on(&boxes, SplitMethod::Sah, ashlar::raytrace::cpu::bvh::MAX_LEAF, threads);
    let one = build(1);
    let mut seen = one.indices.clone();
    seen.sort_unstable();
    assert_eq!(seen, (0..100_000).collect::<Vec<u32>>());
    assert!(one.nodes.len() > 100_000);
    for threads in [2, 3, 8] {
        assert!(build(threads) == one, "{threads} threads: another tree");
    }
}
