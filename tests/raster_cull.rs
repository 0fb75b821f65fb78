//! Culling where it cannot change the picture (src/cull.rs), and the mesh pipelines'
//! specialisation per material and per scene lights (issue 10, raster speed).

mod common;

use ashlar::geometry::camera::Camera;
use ashlar::geometry::mesh::{MeshData, Vertex};
use ashlar::gpu::frame::LightLayout;
use ashlar::limits::Budget;
use ashlar::raster::cull::{closed_outward, Bounds, Cull, CullView};
use ashlar::raster::depth::DepthMode;
use ashlar::raster::pass::RasterOptions;
use ashlar::raster::resources::SceneData;
use ashlar::raster::tessellate::{shape_mesh, ViewBound};
use ashlar::scene::Shape;
use ashlar::shading::Surface;
use common::{scene, with_device};
use glam::{DVec3, Mat4, Vec3};

/// The peer's UV sphere as uv_sphere_obj.py writes it (counter-clockwise from outside): (n+1)²
/// vertices, the seam and the poles repeated, so that closing it takes welding (sin 2π is not 0
/// in floating point).
fn uv_sphere(n: u32) -> MeshData {
    let mut m = MeshData::default();
    for a in 0..=n {
        for b in 0..=n {
            let (la, lo) = (std::f32::consts::PI * a as f32 / n as f32, std::f32::consts::TAU * b as f32 / n as f32);
            let p = [la.sin() * lo.cos(), la.cos(), la.sin() * lo.sin()];
            m.vertices.push(Vertex { position: p, normal: p, uv: [0.0; 2], tangent: [0.0; 4] });
        }
    }
    for a in 0..n {
        for b in 0..n {
            let k0 = a * (n + 1) + b;
            let k1 = k0 + n + 1;
            m.indices.extend([k0, k0 + 1, k1, k0 + 1, k1 + 1, k1]);
        }
    }
    m
}

fn camera(eye: DVec3) -> Camera {
    Camera { eye, look: DVec3::ZERO, up: DVec3::Y, fov_y: 45.0, near: 0.1, far: 100.0 }
}

#[test]
fn closed_meshes_are_told_from_open_and_inside_out_ones() {
    let sphere = uv_sphere(32);
    assert!(closed_outward(&sphere), "the peer's UV sphere, welded at its seam and poles, is closed");
    let mut inside_out = sphere.clone();
    inside_out.indices.chunks_exact_mut(3).for_each(|t| t.swap(1, 2));
    assert!(!closed_outward(&inside_out), "wound inwards: its front faces are the inside");
    let mut holed = sphere.clone();
    // A triangle away from the poles (where some are degenerate).
    let at = 6 * (16 * 32 + 3);
    holed.indices.drain(at..at + 3);
    assert!(!closed_outward(&holed), "one triangle missing opens it");
    assert!(!closed_outward(&MeshData::default()));

    // The procedural shapes, tessellated as a scene would.
    let view = ViewBound::new(&camera(DVec3::new(0.0, 0.0, 5.0)), 480, 0.5);
    for (shape, closed) in [
        (Shape::Sphere, true),
        (Shape::Cube, true),
        (Shape::Torus { major: 1.0, minor: 0.3 }, true),
        (Shape::Cylinder { caps: true }, true),
        (Shape::Cone { caps: true }, true),
        (Shape::Cylinder { caps: false }, false),
        (Shape::Cone { caps: false }, false),
        (Shape::Plane, false),
        (Shape::Disc, false),
    ] {
        let (label, mesh) = shape_mesh(&shape, &Mat4::IDENTITY, &view).unwrap().unwrap();
        assert_eq!(closed_outward(&mesh), closed, "{label}");
    }
}

#[test]
fn the_far_side_is_culled_only_from_outside_and_unclipped() {
    let unit = Bounds { min: Vec3::splat(-1.0), max: Vec3::splat(1.0) };
    let outside = CullView::new(&camera(DVec3::new(0.0, 0.0, 2.6)), 16.0 / 9.0, true);
    assert_eq!(outside.cull(Some(&unit), false), Cull::Back);
    // A mirroring model reverses the winding: its inside faces are the counter-clockwise ones.
    assert_eq!(outside.cull(Some(&unit), true), Cull::Front);
    // An open mesh (no bounds) is never culled.
    assert_eq!(outside.cull(None, false), Cull::None);
    // The eye inside the box: it may be inside the solid.
    let inside = CullView::new(&camera(DVec3::new(0.0, 0.0, 0.5)), 16.0 / 9.0, true);
    assert_eq!(inside.cull(Some(&unit), false), Cull::None);
    // Outside, but the near plane's rectangle (reach 0.1·√(1 + t²(1 + a²)) ≈ 0.1·1.28 here)
    // reaches into the box: the near plane may cut it open.
    let grazing = CullView::new(&camera(DVec3::new(0.0, 0.0, 1.1)), 16.0 / 9.0, true);
    assert_eq!(grazing.cull(Some(&unit), false), Cull::None);
    let clear = CullView::new(&camera(DVec3::new(0.0, 0.0, 1.2)), 16.0 / 9.0, true);
    assert_eq!(clear.cull(Some(&unit), false), Cull::Back);
    // Standard Z: a far plane that may cut the box's far side keeps it.
    let mut near_far = camera(DVec3::new(0.0, 0.0, 2.6));
    near_far.far = 3.0;
    assert_eq!(CullView::new(&near_far, 1.0, false).cull(Some(&unit), false), Cull::None);
    assert_eq!(CullView::new(&near_far, 1.0, true).cull(Some(&unit), false), Cull::Back);
}

const LIT: &str = r#"
[camera]
eye = [0.0, 0.0, 2.6]
look = [0.0, 0.0, 0.0]
fov_y = 45.0
[render]
background = [0.0, 0.0, 1.0]
[[light]]
kind = "point"
position = [2.0, 3.0, 3.0]
intensity = 22.0
[[light]]
kind = "directional"
direction = [1.0, -1.0, -1.0]
intensity = 0.5
[[material]]
name = "m"
diffuse = [0.64, 0.24, 0.16]
specular = [0.4, 0.15, 0.1]
shininess = 32.0
two_sided = true
"#;

#[test]
fn pipelines_are_made_for_what_the_draws_use() {
    let s = scene(&format!(
        "{LIT}[[material]]\nname = \"t\"\ntexture = \"../textures/checker.png\"\n\
         [[object]]\nshape = \"sphere\"\nmaterial = \"m\"\n[[object]]\nshape = \"plane\"\nmaterial = \"t\"\ntranslate = [0.0, -1.5, 0.0]\n"
    ));
    let view = ViewBound::new(&s.camera, 480, 0.5);
    let data = with_device(|d| SceneData::load(&s, &view, false, &mut Budget::for_device(d)).unwrap());
    let keys = data.pipeline_keys();
    let summary: Vec<_> = keys.iter().map(|k| (k.textured, k.surface, k.cull)).collect();
    // The sphere: plain, closed (both cull variants); the plane: textured, open.
    assert_eq!(
        summary,
        [
            (false, Surface::Interpolated, Cull::None),
            (false, Surface::Interpolated, Cull::Back),
            (true, Surface::Interpolated, Cull::None)
        ]
    );
    // The lights: light 0 a point light, light 1 directional, no emitter; the shadow plan's
    // mask is kept to the scene's lights.
    let lights = LightLayout::of(&s, 0b1111);
    assert_eq!((lights.count, lights.points, lights.emitters, lights.shadowed), (2, 0b01, 0, 0b11));
    // Their values as the pipelines compile them in: the point light's position and intensity,
    // the directional light's unit direction, white light; nothing for the lights it lacks.
    let r = 0.5 / 3f32.sqrt();
    assert_eq!(lights.values[0], [2.0, 3.0, 3.0, 22.0, 22.0, 22.0, 0.0, 0.0, 0.0]);
    let d = lights.values[1];
    assert!((d[0] - 2.0 * r).abs() < 1e-6 && (d[1] + 2.0 * r).abs() < 1e-6 && (d[2] + 2.0 * r).abs() < 1e-6, "{d:?}");
    assert_eq!(d[3..6], [0.5; 3]);
    assert!(lights.values[2..].iter().all(|v| v == &[0.0; 9]));
}

/// A render of `s` at 320×180 with standard Z (so that the far plane can be moved).
fn render_standard_z(s: &ashlar::scene::Scene) -> image::RgbaImage {
    let options = RasterOptions { depth: DepthMode { reverse_z: false, ..Default::default() }, ..Default::default() };
    with_device(|d| common::raster(d, s, 320, 180, &options).unwrap())
}

#[test]
fn culling_leaves_the_picture_as_it_was() {
    // The same sphere culled (far plane at 100) and not (far plane at 3: it may cut the box, so
    // nothing is culled, though it cuts only the hidden far side). Only the silhouette's fold,
    // where the far side's triangles meet the near side's at equal depth and z-fight, may differ:
    // there the unculled draw can show a far-side pixel, which culling rightly removes.
    let mut s = scene(&format!("{LIT}[[object]]\nshape = \"sphere\"\nmaterial = \"m\"\n"));
    s.camera.far = 100.0;
    let culled = render_standard_z(&s);
    s.camera.far = 3.0;
    let unculled = render_standard_z(&s);
    let differing = culled.pixels().zip(unculled.pixels()).filter(|(a, b)| a != b).count();
    let covered = culled.pixels().filter(|p| p.0 != [0, 0, 255, 255]).count();
    assert!(covered > 5000, "the mesh covers {covered} pixels");
    assert!(differing * 500 < covered, "{differing} of {covered} pixels differ");
}

#[test]
fn a_closed_mesh_seen_from_inside_is_drawn() {
    // The eye inside a closed sphere: every face it sees is a back face. Culled naively, the
    // picture would be the blue background.
    let s = scene(&format!("{LIT}[[object]]\nshape = \"sphere\"\nmaterial = \"m\"\nscale = [4.0, 4.0, 4.0]\n"));
    let image = common::render_default(&s, 64, 36);
    let background = image.pixels().filter(|p| p.0 == [0, 0, 255, 255]).count();
    assert_eq!(background, 0, "the sphere's inside fills the view");
}
