//! The ray tracer's two backends (issue 22): the compute kernel's own two-level BVH and Vulkan's
//! acceleration structures through ray queries (src/raytrace/gpu/accel.rs,
//! shaders/include/raytrace/ray_query.glsl) draw the same picture; a mesh drawn twice is one
//! bottom-level structure; asked for on a device without the extensions (the stock Mesa 22.3
//! lavapipe), the ray-query backend is a clear error. All validated (tests/common: any message,
//! the leak report at teardown included, fails the test; tests/cleanup.rs fails each of the
//! backend's creations in turn). The ray-query tests need a device
//! with the extensions (Mesa 25's lavapipe, the one the tests run on) and say so where it lacks
//! them.

mod common;

use ashlar::raytrace::gpu::{RtBackend, TraceOptions};
use ashlar::sampling::{AaMode, Pattern};
use common::with_device;

/// Whether the device under test offers the ray-query backend; a test that needs it says so
/// and passes where it does not (a driver other than the one the suite runs on).
fn has_ray_query(device: &ashlar::vk::Device) -> bool {
    let ok = device.ray_query().is_ok();
    if !ok {
        eprintln!("skipped: {:?} lacks {}", device.name_string(), device.ray_query().unwrap_err());
    }
    ok
}

/// Every analytic kind (common::shapes::ANALYTIC), and `extra` small spheres in a row in front:
/// past 16 objects a kernel walks the compute path's top-level BVH.
fn shapes_scene(extra: usize) -> String {
    let row = (0..extra).map(|k| {
        let x = -2.4 + 4.8 * k as f32 / extra.max(2) as f32;
        ("sphere", "a", [x, 0.12, 2.6], "scale = 0.1\n")
    });
    common::shapes::scene(common::shapes::ANALYTIC.into_iter().chain(row))
}

/// `scene` traced by each backend on one validated device: (compute, ray query), or `None`
/// where the device lacks ray queries.
fn both(
    scene: &ashlar::scene::Scene,
    w: u32,
    h: u32,
    opts: &TraceOptions,
) -> Option<(image::RgbaImage, image::RgbaImage)> {
    with_device(|d| {
        if !has_ray_query(d) {
            return None;
        }
        let compute = common::trace(d, scene, w, h, &TraceOptions { backend: RtBackend::Compute, ..opts.clone() });
        let query = common::trace(d, scene, w, h, &TraceOptions { backend: RtBackend::RayQuery, ..opts.clone() });
        Some((compute.unwrap(), query.unwrap()))
    })
}

/// The analytic shapes (a torus, a cylinder and a cone among them; 31 objects, past the 16 a
/// kernel compiles in) through the acceleration structures' boxes, each tested by the compute
/// path's own exact test: the compute path's picture, bit for bit.
#[test]
fn analytic_shapes_draw_the_same_picture_through_either_backend() {
    let s = common::scene(&shapes_scene(20));
    assert_eq!(s.objects.len(), 31);
    let opts = TraceOptions { aa: AaMode::Fixed(Pattern::Jittered), spp: 4, ..Default::default() };
    let Some((compute, query)) = both(&s, 96, 72, &opts) else { return };
    let lit = compute.pixels().filter(|p| p[0] != compute.get_pixel(0, 0)[0]).count();
    assert!(lit > 96 * 72 / 4, "the objects cover the picture ({lit} pixels differ from the corner)");
    let exact = compute.pixels().zip(query.pixels()).filter(|(a, b)| a != b).count();
    eprintln!("{exact} pixels not bit for bit, RMSE {}", common::rmse(&compute, &query));
    // Measured: bit for bit (the same object tests on the same rays; only the order in which
    // the objects are found differs, and a shadow ray's product of transparencies rounds alike).
    assert_eq!(exact, 0, "the ray-query picture differs (RMSE {})", common::rmse(&compute, &query));
}

/// A mesh (the knot) drawn twice, the second rotated and scaled, among spheres: the ray-query
/// backend's triangles are the driver's test, not the compute path's, so the picture may differ
/// where a ray grazes an edge; by no more than the limits below (docs/bench.md#ray-query-backend:
/// on Mesa 25's lavapipe, whose test is watertight as the compute path's is, the same picture).
#[test]
fn a_mesh_scene_draws_the_compute_paths_picture_within_the_measured_spread() {
    let s = common::scene(&mesh_scene("../meshes/knot.obj", "../meshes/knot.obj"));
    let opts = TraceOptions { aa: AaMode::Fixed(Pattern::Jittered), spp: 4, ..Default::default() };
    let Some((compute, query)) = both(&s, 128, 96, &opts) else { return };
    let lit = compute.pixels().filter(|p| p[0] != compute.get_pixel(0, 0)[0]).count();
    assert!(lit > 128 * 96 / 6, "the meshes cover the picture ({lit} pixels differ from the corner)");
    let (rmse, flip, differing) = (
        common::rmse(&compute, &query),
        common::mean_flip(&compute, &query, None),
        common::differing(&compute, &query),
    );
    eprintln!("mesh scene: RMSE {rmse:.4} levels, mean FLIP {flip:.5}, {differing} pixels off by more than 8 levels");
    assert!(rmse < RMSE_LIMIT && flip < FLIP_LIMIT, "RMSE {rmse}, mean FLIP {flip}");
}

/// The mesh scene's limits. Measured on Mesa 25's lavapipe: RMSE 0, FLIP 0 (the same PNG); the
/// limits leave room for a driver whose triangle test rounds otherwise at a few edge pixels
/// (one pixel of the 12 288 wholly wrong is an RMSE of about 2 levels).
const RMSE_LIMIT: f64 = 2.0;
const FLIP_LIMIT: f32 = 0.002;

/// Two mesh objects (`first`, `second`: paths from assets/scenes/) and three spheres on a floor.
fn mesh_scene(first: &str, second: &str) -> String {
    format!(
        "[camera]\neye = [0.0, 1.5, 5.0]\nlook = [0.0, 0.3, 0.0]\nfov_y = 45.0\n\
         [[light]]\nkind = \"point\"\nposition = [2.0, 4.0, 3.0]\nintensity = 20.0\n\
         [[material]]\nname = \"a\"\ndiffuse = [0.8, 0.3, 0.2]\nspecular = [0.4, 0.4, 0.4]\n\
         [[object]]\nshape = \"plane\"\nscale = 4.0\n\
         [[object]]\nshape = \"mesh\"\npath = \"{first}\"\nmaterial = \"a\"\ntranslate = [-0.9, 0.6, 0.0]\nscale = 0.5\n\
         [[object]]\nshape = \"mesh\"\npath = \"{second}\"\ntranslate = [0.9, 0.6, -0.3]\nscale = [0.4, 0.6, 0.4]\nrotate = [20.0, 50.0, 0.0]\n\
         [[object]]\nshape = \"sphere\"\nmaterial = \"a\"\ntranslate = [0.0, 0.3, 1.0]\nscale = 0.3\n\
         [[object]]\nshape = \"sphere\"\ntranslate = [-1.5, 0.2, 1.2]\nscale = 0.2\n\
         [[object]]\nshape = \"sphere\"\ntranslate = [1.5, 0.2, 1.2]\nscale = 0.2\n"
    )
}

/// A mesh that lets light through and one that moves during the shutter are boxes in the
/// acceleration structures, tested by the compute path's walk of their own BVHs (a shadow ray
/// takes a mesh's transparency once, and its triangles cannot move): the compute path's
/// picture, bit for bit, with a moving sphere beside them.
#[test]
fn a_transparent_mesh_and_moving_objects_draw_the_same_picture_through_either_backend() {
    let text = mesh_scene("../meshes/knot.obj", "../meshes/knot.obj")
        .replace("[camera]\n", "[camera]\nshutter = [0.0, 1.0]\n")
        .replace(
            "[[material]]\nname = \"a\"",
            "[[material]]\nname = \"glass\"\ndiffuse = [0.3, 0.3, 0.3]\ntransparency = 0.6\n[[material]]\nname = \"a\"",
        )
        .replacen("material = \"a\"\ntranslate = [-0.9", "material = \"glass\"\ntranslate = [-0.9", 1)
        .replace("rotate = [20.0, 50.0, 0.0]\n", "rotate = [20.0, 50.0, 0.0]\nvelocity = [0.0, 0.3, 0.0]\n")
        .replace("scale = 0.3\n", "scale = 0.3\nvelocity = [0.4, 0.0, 0.0]\n");
    assert_eq!(text.matches("velocity").count(), 2, "{text}");
    assert!(text.contains("material = \"glass\"\ntranslate = [-0.9"), "{text}");
    let s = common::scene(&text);
    let opts = TraceOptions { aa: AaMode::Fixed(Pattern::Jittered), spp: 4, ..Default::default() };
    let Some((compute, query)) = both(&s, 96, 72, &opts) else { return };
    let exact = compute.pixels().zip(query.pixels()).filter(|(a, b)| a != b).count();
    eprintln!("transparent and moving: {exact} pixels not bit for bit, RMSE {}", common::rmse(&compute, &query));
    assert_eq!(exact, 0, "the ray-query picture differs (RMSE {})", common::rmse(&compute, &query));
}

/// The `-v` line saying what was built: (bottom levels, instances).
fn built(stderr: &str) -> (u32, u32) {
    let line =
        stderr.lines().find(|l| l.contains("trace: acceleration structures:")).unwrap_or_else(|| panic!("{stderr}"));
    let number_before = |word: &str| -> u32 {
        let at = line.find(word).unwrap_or_else(|| panic!("{line}"));
        line[..at].split_whitespace().last().unwrap().parse().unwrap()
    };
    (number_before(" BLAS"), number_before(" instances"))
}

/// `ashlar -v render` of a mesh scene with `--rt-backend ray-query`: the knot drawn twice is one
/// bottom level (and the boxes' one), with an instance per mesh object and one of the boxes;
/// the knot and the icosphere are two. `-v` names the backend and what it built.
#[test]
fn a_mesh_drawn_twice_is_one_bottom_level_structure() {
    if !with_device(has_ray_query) {
        return;
    }
    let dir = common::scratch_dir("rt-backend-blas");
    for mesh in ["knot.obj", "icosphere.obj"] {
        std::fs::copy(common::root().join("assets/meshes").join(mesh), dir.join(mesh)).unwrap();
    }
    let render = |first: &str, second: &str| {
        let path = dir.join(format!("{first}-{second}.toml"));
        std::fs::write(&path, mesh_scene(first, second)).unwrap();
        let out = dir.join("out.png");
        let o = common::ashlar(&[
            "-v",
            "render",
            path.to_str().unwrap(),
            "--method",
            "raytrace",
            "--rt-backend",
            "ray-query",
            "--width",
            "32",
            "--height",
            "24",
            "-o",
            out.to_str().unwrap(),
        ]);
        let stderr = common::stderr(&o);
        assert!(o.status.success(), "{stderr}");
        assert!(stderr.contains("trace: backend ray-query"), "{stderr}");
        built(&stderr)
    };
    assert_eq!(render("knot.obj", "knot.obj"), (2, 3), "one knot, the boxes; two knots and the boxes");
    assert_eq!(render("knot.obj", "icosphere.obj"), (3, 3));
}

/// On the stock Mesa 22.3 lavapipe (no VK_KHR_acceleration_structure), `--rt-backend
/// ray-query` is refused naming the extension, exit status 1 and no panic; `auto` and
/// `compute` render there.
#[test]
fn ray_query_on_a_device_without_the_extensions_is_a_clear_error() {
    let stock = std::process::Command::new(common::root().join(".ci/lavapipe-icd")).arg("--stock").output().unwrap();
    if !stock.status.success() {
        eprintln!("skipped: no stock Mesa 22.3 ICD here (.ci/setup unpacks it)");
        return;
    }
    let icd = String::from_utf8(stock.stdout).unwrap().trim().to_string();
    let out = common::scratch_dir("rt-backend-stock").join("out.png");
    let run = |backend: &str| {
        let mut command = common::ashlar_command(&[
            "render",
            "--method",
            "raytrace",
            "--rt-backend",
            backend,
            "--width",
            "32",
            "--height",
            "24",
            "-o",
            out.to_str().unwrap(),
        ]);
        command.env("VK_ICD_FILENAMES", &icd).output().unwrap()
    };
    let refused = run("ray-query");
    let stderr = common::stderr(&refused);
    assert_eq!(refused.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("--rt-backend ray-query") && stderr.contains("lacks VK_KHR_acceleration_structure"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    for backend in ["auto", "compute"] {
        let o = run(backend);
        assert!(o.status.success(), "{backend}: {}", common::stderr(&o));
    }
}
