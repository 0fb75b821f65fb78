//! Levels of detail (src/raster/lod.rs): the camera is driven with the window's own operations
//! (`Camera::orbit`, `Camera::zoom`) and each frame's level is chosen by the code the window's
//! frame calls (`lod::level_for`). For a sphere, a torus and a cylinder, placed off the look
//! point so that orbiting changes their distance too:
//! - the silhouette error of the chosen level, computed analytically (its sagitta in pixels at
//!   the distance of the object's nearest point), stays within the 0.5 px bound at every step;
//! - the triangles never grow as the object moves away, and stay within what the level spacing
//!   allows of the fewest that meet the bound (the exact cut for that camera);
//! - for the first camera the chosen level is the exact cut (what a headless render draws).

use ashlar::geometry::camera::Camera;
use ashlar::geometry::transform::model_matrix;
use ashlar::geometry::transform::Rotation;
use ashlar::raster::lod::{self, Chain};
use ashlar::raster::tessellate::{max_scale, plan, Plan, ViewBound, MAX_SEGMENTS};
use ashlar::scene::Shape;
use glam::{DVec3, Mat4, Vec3};

const HEIGHT: u32 = 480;
const BOUND_PX: f32 = 0.5;

fn shapes() -> [(&'static str, Shape, f32); 3] {
    [
        ("sphere", Shape::Sphere, 1.0),
        ("torus", Shape::Torus { major: 1.0, minor: 0.35 }, 1.35),
        ("cylinder", Shape::Cylinder { caps: true }, 3f32.sqrt()),
    ]
}

/// The scene's camera of the tests: 6 units from the look point, 40° field of view.
fn camera() -> Camera {
    Camera { eye: DVec3::new(0.0, 1.0, 6.0), look: DVec3::ZERO, up: DVec3::Y, fov_y: 40.0, near: 0.05, far: 100.0 }
}

/// The object's screen-space silhouette error at this camera: its cut's object-space
/// deviation (`Plan::error`: the sagitta of each circle) times the model's scale, in pixels
/// at the distance of the object's nearest point (as the bound is defined).
fn error_px(view: &ViewBound, shape: &Shape, cut: &Plan, model: &Mat4, bound: f32) -> f64 {
    let scale = max_scale(model) as f64;
    let d = (model.transform_point3(Vec3::ZERO).distance(view.eye) as f64 - bound as f64 * scale).max(view.near);
    cut.error(shape) * scale * view.pixels_per_unit(d)
}

/// The chord counts of the exact cut are the fewest that meet the bound; the chosen level's
/// may exceed them by the level spacing: each count under twice the exact one (its coarser
/// neighbour has half its chords and fails), the torus's tube up to one chord more (it is
/// rounded up from its ring's sagitta).
fn within_spacing(chosen: &Plan, exact: &Plan) -> bool {
    let ((a, b), (c, d)) = (chosen.counts(), exact.counts());
    a < 2 * c.max(2) && b <= 2 * d + 1
}

#[test]
fn driven_camera_keeps_the_bound_with_fewer_triangles_further_away() {
    for (name, shape, bound) in shapes() {
        let model = model_matrix(
            Vec3::new(1.5, 0.0, 0.0),
            Rotation::Euler { degrees: Vec3::new(0.0, 30.0, 0.0) },
            Vec3::splat(0.8),
        );
        let mut cam = camera();
        let first = ViewBound::new(&cam, HEIGHT, BOUND_PX);
        let mut chain = Chain::new(&shape, MAX_SEGMENTS);
        chain.add(&shape, plan(&shape, &model, &first));
        // The first camera draws its exact cut.
        let level = lod::level_for(&chain.levels, &shape, &model, &first);
        assert_eq!(chain.levels[level].plan, plan(&shape, &model, &first), "{name}: first camera");

        // (distance to the object, triangles), zooming in to 1.3 units then out to 300, with an
        // orbit step each frame as a left-drag makes it.
        let mut steps: Vec<(f64, u64)> = Vec::new();
        let mut worst_ratio = 0.0f64;
        let mut worst_px = 0.0f64;
        let zooms = std::iter::repeat_n(0.9, 30).chain(std::iter::repeat_n(1.1, 75));
        for (i, zoom) in zooms.enumerate() {
            cam.zoom(zoom);
            cam.orbit(0.07, if i % 20 < 10 { 0.02 } else { -0.02 });
            let view = ViewBound::new(&cam, HEIGHT, BOUND_PX);
            let level = &chain.levels[lod::level_for(&chain.levels, &shape, &model, &view)];
            let exact = plan(&shape, &model, &view);
            let px = error_px(&view, &shape, &level.plan, &model, bound);
            let distance = model.transform_point3(Vec3::ZERO).distance(view.eye) as f64;
            // Unless even the finest level is too coarse (the camera inside the bound's reach).
            if exact.counts().0 < MAX_SEGMENTS && exact.counts().1 < MAX_SEGMENTS {
                assert!(px <= BOUND_PX as f64 + 1e-9, "{name} at {distance:.2}: {:?} errs {px:.4} px", level.plan);
            }
            assert!(level.plan.covers(&exact), "{name} at {distance:.2}: {:?} is coarser than {exact:?}", level.plan);
            assert!(within_spacing(&level.plan, &exact), "{name} at {distance:.2}: {:?} for {exact:?}", level.plan);
            let triangles = level.index_count as u64 / 3;
            worst_ratio = worst_ratio.max(triangles as f64 / exact.triangles(&shape) as f64);
            worst_px = worst_px.max(px);
            steps.push((distance, triangles));
        }
        steps.sort_by(|a, b| a.0.total_cmp(&b.0));
        for w in steps.windows(2) {
            assert!(w[1].1 <= w[0].1, "{name}: {} triangles at {:.3} but {} at {:.3}", w[0].1, w[0].0, w[1].1, w[1].0);
        }
        let (near, far) = (steps[0], steps[steps.len() - 1]);
        eprintln!(
            "{name}: {} levels; {} triangles at {:.2}, {} at {:.1}; worst error {worst_px:.3} px; \
             at most {worst_ratio:.2}× the exact cut's triangles",
            chain.levels.len(),
            near.1,
            near.0,
            far.1,
            far.0
        );
        assert!(near.1 >= 20 * far.1, "{name}: zooming out should shed triangles ({} → {})", near.1, far.1);
        // The spacing's bound on triangles: 2× for a shape cut along one circle, 4× (and the
        // tube's extra chord) along two.
        let allowed = if matches!(shape, Shape::Cylinder { .. }) { 2.0 } else { 4.0 * 1.1 };
        assert!(worst_ratio <= allowed, "{name}: {worst_ratio:.2}× the fewest triangles");
    }
}

/// The chain's memory: a geometric series, under 4/3 of the finest level's vertices for the
/// sphere (each level a quarter of the next) and under 2× for the cylinder (a half) and the
/// torus (a quarter while both counts double, a half once only its tube does).
#[test]
fn a_chain_holds_under_twice_its_finest_level() {
    for (name, shape, _) in shapes() {
        let chain = Chain::new(&shape, MAX_SEGMENTS);
        let finest = chain.levels.last().unwrap();
        let all = chain.mesh.vertices.len() as f64;
        let ratio = all / finest.vertex_count as f64;
        let bytes = chain.mesh.vertices.len() * std::mem::size_of::<ashlar::geometry::mesh::Vertex>();
        eprintln!(
            "{name}: {} levels, {} vertices ({:.2} MiB) = {ratio:.3}× the finest level's {}",
            chain.levels.len(),
            all,
            bytes as f64 / (1 << 20) as f64,
            finest.vertex_count
        );
        // The doubling's 2×, plus for the cylinder each level's fixed vertices (the seam's
        // repeat, the caps' centres: 6 a level) and its coarsest level of 3 chords.
        let limit = if matches!(shape, Shape::Sphere) { 4.0 / 3.0 + 0.05 } else { 2.05 };
        assert!(ratio < limit, "{name}: the chain holds {ratio:.3}× its finest level");
        // Coarsest first, and each level finer than the one before.
        for w in chain.levels.windows(2) {
            assert!(w[1].plan.covers(&w[0].plan) && w[1].index_count > w[0].index_count, "{name}: {w:?}");
        }
    }
}
