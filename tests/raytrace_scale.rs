//! Ray tracing at scale (issue 22): a scene of more objects than a kernel compiles in is traced
//! through the top-level BVH (src/raytrace/gpu/tlas.rs): its closest hits are the f64
//! reference's over every object, and its picture the per-object kernel's; and a scene whose
//! nodes and triangles are more than one storage buffer of the device's maxStorageBufferRange
//! holds is split over several (src/raytrace/gpu/chunks.rs), drawn as unsplit. All validated
//! (tests/common). That the BVH path and the compiled-in one draw the same picture bit for bit
//! at up to 16 objects: tests/raytrace_variants.rs (its generic kernel traverses the BVH).

mod common;

use ashlar::raytrace::cpu::sphere::Sphere;
use ashlar::raytrace::cpu::{Hit, Intersect, Ray};
use ashlar::raytrace::gpu::{self, GpuRay, TraceFlags};
use ashlar::sampling::Rng;
use common::{scene, with_device};
use glam::Vec3;

/// 300 spheres of random radii scattered in a box (overlapping, some inside others), and rays
/// through them from all sides: every GPU closest hit is the reference's, object and distance.
#[test]
fn three_hundred_spheres_hit_as_the_f64_reference() {
    let mut rng = Rng::new(22, 1);
    let mut next = || rng.next_f32();
    let mut text = String::from("[camera]\neye = [0.0, 0.0, 30.0]\nlook = [0.0, 0.0, 0.0]\n");
    let mut spheres = Vec::new();
    for id in 0..300u32 {
        let c = Vec3::new(next(), next(), next()) * 16.0 - 8.0;
        let r = 0.05 + 0.6 * next();
        text += &format!("[[object]]\nshape = \"sphere\"\ntranslate = [{}, {}, {}]\nscale = {r}\n", c.x, c.y, c.z);
        // The GPU's sphere is the f32 scene's: the reference uses the same rounded values.
        spheres.push(Sphere::new(c.as_dvec3(), f64::from(r), id));
    }
    let s = scene(&text);
    let rays: Vec<GpuRay> = (0..4000)
        .map(|_| {
            let unit = |v: Vec3| v / v.length().max(1e-3);
            let origin = unit(Vec3::new(next(), next(), next()) * 2.0 - 1.0) * 20.0;
            let target = Vec3::new(next(), next(), next()) * 16.0 - 8.0;
            GpuRay { origin, dir: target - origin, t_min: 0.0, t_max: 1e30 }
        })
        .collect();
    let gpu_hits = with_device(|d| gpu::trace_rays(d, &s, &rays, TraceFlags::default()).unwrap());
    let nearest = |r: &GpuRay| -> Option<Hit> {
        let ray = Ray::new(r.origin.as_dvec3(), r.dir.as_dvec3());
        spheres.iter().filter_map(|sp| sp.intersect(&ray, 0.0, 1e30)).min_by(|a, b| a.t.total_cmp(&b.t))
    };
    let (mut both, mut disagree, mut max_rel) = (0, 0, 0.0f64);
    for (g, r) in gpu_hits.iter().zip(&rays) {
        match (g.t >= 0.0, nearest(r)) {
            (true, Some(c)) => {
                both += 1;
                max_rel = max_rel.max((f64::from(g.t) - c.t).abs() / c.t);
                // Another object only where two surfaces are as near as the f32 error.
                if g.object != c.shape_id {
                    let other = spheres[g.object as usize].intersect(
                        &Ray::new(r.origin.as_dvec3(), r.dir.as_dvec3()),
                        0.0,
                        1e30,
                    );
                    let gap = other.map_or(f64::INFINITY, |o| (o.t - c.t).abs() / c.t);
                    assert!(
                        gap < 1e-4,
                        "ray {r:?}: object {} at {} where the reference has {} at {}",
                        g.object,
                        g.t,
                        c.shape_id,
                        c.t
                    );
                }
                assert!(g.normal.as_dvec3().dot(c.normal) > 0.99 || g.object != c.shape_id, "normal {}", g.normal);
            }
            (false, None) => {}
            _ => disagree += 1,
        }
    }
    let frac = disagree as f64 / rays.len() as f64;
    eprintln!("{both} hits in both, max relative t error {max_rel:.3e}, hit/miss disagreement {frac:.4}");
    assert!(both > rays.len() / 4, "too few hits ({both}) to compare");
    assert!(max_rel < 1e-4, "relative t error {max_rel:e}");
    assert!(frac < 0.002, "hit/miss disagreement {frac}");
}

/// Sixteen objects of every analytic kind (common::shapes::ANALYTIC and five more, with the floor) and `hidden`
/// small spheres inside the opaque ones, which no ray reaches.
fn shapes_scene(hidden: usize) -> String {
    let more: [common::shapes::Object; 5] = [
        ("cube", "b", [0.0, 0.3, -2.0], "scale = [1.0, 0.3, 0.4]\n"),
        ("sphere", "b", [-0.2, 1.6, -0.4], "scale = 0.3\n"),
        ("sphere", "a", [1.2, 1.4, 0.2], "scale = 0.25\n"),
        ("cylinder", "b", [2.8, 0.9, 1.6], "scale = [0.2, 0.9, 0.2]\nrotate = [0.0, 0.0, 30.0]\n"),
        ("sphere", "mirror", [0.0, 0.25, 2.4], "scale = 0.25\n"),
    ];
    // Inside the opaque spheres at −2.5 and −1.2 and the cube at 2.6 (radii far inside theirs).
    let insides = [[-2.5, 0.5, 0.0], [-1.2, 0.6, -1.0], [2.6, 0.5, -0.5]];
    let hidden = (0..hidden).map(|k| {
        let c: [f32; 3] = insides[k % insides.len()];
        let off = 0.05 * (k / insides.len()) as f32;
        ("sphere", "b", [c[0] + off, c[1], c[2] - off], "scale = 0.15\n")
    });
    common::shapes::scene(common::shapes::ANALYTIC.into_iter().chain(more).chain(hidden))
}

/// The same sixteen visible objects with eight hidden ones (24 objects: the top-level BVH) and
/// without (16: each object compiled in, tested in turn) draw the same picture.
#[test]
fn past_sixteen_objects_the_bvh_draws_the_per_object_kernels_picture() {
    let (few, many) = (common::scene(&shapes_scene(0)), common::scene(&shapes_scene(8)));
    assert_eq!((few.objects.len(), many.objects.len()), (16, 24));
    let opts = ashlar::raytrace::gpu::TraceOptions { spp: 4, ..Default::default() };
    let (a, b) = with_device(|d| {
        (common::trace(d, &few, 96, 72, &opts).unwrap(), common::trace(d, &many, 96, 72, &opts).unwrap())
    });
    let lit = a.pixels().filter(|p| p[0] != a.get_pixel(0, 0)[0]).count();
    assert!(lit > 96 * 72 / 4, "the objects cover the picture ({lit} pixels differ from the corner)");
    let (differing, rmse) = (common::differing(&a, &b), common::rmse(&a, &b));
    eprintln!("{differing} pixels differ, RMSE {rmse}");
    // Measured: the same picture bit for bit (the same tests of the same objects, in another
    // order only for shadow rays, whose product of transparencies rounds alike here).
    assert_eq!(differing, 0, "the BVH's picture differs from the per-object kernel's (RMSE {rmse})");
}

/// The top-level tree read from the node buffer, where it does not fit the device's
/// maxUniformBufferRange (over about 1024 objects on lavapipe; here the device is told its range
/// is 1 KiB, 32 nodes, fewer than the 24 objects' 47), draws the picture of the tree read from
/// the uniform buffer bit for bit, validation-clean.
#[test]
fn a_tree_past_the_uniform_range_is_read_from_the_node_buffer_and_draws_the_same_picture() {
    let many = common::scene(&shapes_scene(8));
    let opts = ashlar::raytrace::gpu::TraceOptions { spp: 2, ..Default::default() };
    let (mut device, counters) = common::validated_device();
    let uniform = common::trace(&device, &many, 64, 48, &opts).unwrap();
    let range = device.properties.limits.max_uniform_buffer_range;
    device.properties.limits.max_uniform_buffer_range = 1024;
    let storage = common::trace(&device, &many, 64, 48, &opts);
    device.properties.limits.max_uniform_buffer_range = range;
    drop(device);
    let storage = storage.unwrap();
    assert_eq!(counters.errors(), 0, "the validation layer reported errors (see stderr)");
    let lit = uniform.pixels().filter(|p| p[0] != uniform.get_pixel(0, 0)[0]).count();
    assert!(lit > 64 * 48 / 4, "the objects cover the picture ({lit} pixels differ from the corner)");
    let differing = common::differing(&uniform, &storage);
    assert_eq!(differing, 0, "the node buffer's picture differs (RMSE {})", common::rmse(&uniform, &storage));
}

/// An OBJ of the square [−1, 1]² at z = 0, gently waved, as a grid of `k` × `k` vertices
/// (2(k − 1)² triangles).
fn grid_obj(path: &std::path::Path, k: usize) {
    use std::io::Write;
    let mut f = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    for j in 0..k {
        for i in 0..k {
            let (x, y) = (2.0 * i as f64 / (k - 1) as f64 - 1.0, 2.0 * j as f64 / (k - 1) as f64 - 1.0);
            writeln!(f, "v {x} {y} {}", 0.1 * (3.0 * x).sin() * (2.0 * y).cos()).unwrap();
        }
    }
    for j in 0..k - 1 {
        for i in 0..k - 1 {
            let a = j * k + i + 1;
            let (b, c, d) = (a + 1, a + k + 1, a + k);
            writeln!(f, "f {a} {b} {c}\nf {a} {c} {d}").unwrap();
        }
    }
}

/// A mesh of 512 triangles and 30 spheres, on a device told its maxStorageBufferRange is 70
/// triangles (6720 bytes, 210 nodes): the triangles in 8 buffers, the nodes (the mesh's, about
/// two per leaf of two or three triangles, and the objects' 61) in more than one, bound
/// validation-clean (the layer checks against the real range) and drawing the unsplit scene's
/// picture bit for bit; and at 40 triangles a buffer, more than the 8 buffers there are: a clear
/// refusal.
#[test]
fn nodes_and_triangles_past_one_buffer_are_split_and_draw_the_same_picture() {
    let dir = common::scratch_dir("rt-split");
    grid_obj(&dir.join("grid.obj"), 17);
    let mut text = String::from(
        "[camera]\neye = [0.0, 0.0, 3.2]\nlook = [0.0, 0.0, 0.0]\nfov_y = 45.0\n\
         [[light]]\nkind = \"point\"\nposition = [0.5, 0.8, 2.0]\n\
         [[object]]\nshape = \"mesh\"\npath = \"grid.obj\"\n",
    );
    for i in 0..30 {
        let (x, y) = (-1.2 + 0.4 * (i % 7) as f32, -1.0 + 0.5 * (i / 7) as f32);
        text += &format!("[[object]]\nshape = \"sphere\"\ntranslate = [{x}, {y}, 0.3]\nscale = 0.08\n");
    }
    let scene = ashlar::scene::Scene::parse(&text, "split.toml", ashlar::assets::Source::Dir(dir)).unwrap();
    let opts = ashlar::raytrace::gpu::TraceOptions { spp: 1, ..Default::default() };
    let (mut device, counters) = common::validated_device();
    let whole = common::trace(&device, &scene, 64, 48, &opts).unwrap();
    let range = device.properties.limits.max_storage_buffer_range;
    device.properties.limits.max_storage_buffer_range = 70 * 96;
    let split = common::trace(&device, &scene, 64, 48, &opts).unwrap();
    device.properties.limits.max_storage_buffer_range = 40 * 96;
    let refused = common::trace(&device, &scene, 64, 48, &opts).expect_err("more than 8 buffers").to_string();
    device.properties.limits.max_storage_buffer_range = range;
    drop(device);
    assert_eq!(counters.errors(), 0, "the validation layer reported errors (see stderr)");
    let lit = whole.pixels().filter(|p| p[0] > 0 || p[1] > 0 || p[2] > 0).count();
    assert!(lit > 64 * 48 / 4, "the grid covers the picture's middle ({lit} pixels lit)");
    let differing = common::differing(&whole, &split);
    assert_eq!(differing, 0, "the split scene's picture differs (RMSE {})", common::rmse(&whole, &split));
    assert!(
        refused
            .contains("split.toml: its 512 triangles (49152 bytes) need more than the ray tracer's 8 storage buffers"),
        "{refused}"
    );
}
