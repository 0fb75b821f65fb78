//! Many objects (issue 23): objects that draw the same thing go into one instanced draw, and
//! objects outside the view frustum are not drawn (src/raster/instances.rs, frustum.rs), on
//! lavapipe with validation and synchronization validation on. The picture is the one a draw
//! per object, none left out, gives, bit for bit; the draws are one per distinct (material,
//! level of detail) and the objects outside are counted as culled.

mod common;

use std::collections::HashSet;

use ashlar::geometry::transform::model_matrix;
use ashlar::headless::render_cameras;
use ashlar::raster::offscreen::Drawn;
use ashlar::raster::pass::RasterOptions;
use ashlar::raster::shadow::ShadowOptions;
use ashlar::raster::tessellate::{plan, ViewBound};
use ashlar::scene::{Scene, Shape};
use common::{scene, with_device};
use glam::DVec3;

const W: u32 = 320;
const H: u32 = 180;
const EYE: [f64; 3] = [0.0, 1.2, 4.5];
const LOOK: [f64; 3] = [0.0, 0.5, 0.0];
const FOV: f64 = 40.0;

/// Where the spheres are: a k×k grid on the ground (as ../shared/peers/scenes.py lays out its
/// N spheres), materials cycling over three; `extra`: more spheres, of material "outside".
fn spheres(k: usize, extra: &[(DVec3, f64)]) -> String {
    let mut t = format!(
        "[camera]\neye = {EYE:?}\nlook = {LOOK:?}\nup = [0.0, 1.0, 0.0]\nfov_y = {FOV}\nnear = 0.05\n\
         [render]\nbackground = [0.0, 0.0, 0.0]\nambient = [0.05, 0.05, 0.05]\n\
         [[light]]\nkind = \"directional\"\ndirection = [-0.4, -1.0, -0.3]\nintensity = 0.8\n\
         [[light]]\nkind = \"point\"\nposition = [1.5, 2.5, 2.0]\nintensity = 4.0\n\
         [[material]]\nname = \"ground\"\ndiffuse = [0.7, 0.7, 0.7]\n\
         [[material]]\nname = \"c0\"\ndiffuse = [0.8, 0.2, 0.2]\n\
         [[material]]\nname = \"c1\"\ndiffuse = [0.2, 0.3, 0.8]\n\
         [[material]]\nname = \"c2\"\ndiffuse = [0.2, 0.7, 0.2]\nspecular = [0.3, 0.3, 0.3]\nshininess = 20.0\n\
         [[material]]\nname = \"outside\"\ndiffuse = [0.9, 0.9, 0.1]\n\
         [[object]]\nshape = \"plane\"\nmaterial = \"ground\"\nscale = [60.0, 1.0, 60.0]\n"
    );
    let s = 3.0 / k as f64;
    let r = (0.35 * s).min(0.5);
    for i in 0..k * k {
        let (row, col) = (i / k, i % k);
        let (x, z) = (-1.5 + s * (col as f64 + 0.5), -1.5 + s * (row as f64 + 0.5));
        t += &format!(
            "[[object]]\nshape = \"sphere\"\nmaterial = \"c{}\"\ntranslate = [{x}, {r}, {z}]\nscale = {r}\n",
            i % 3
        );
    }
    for (c, r) in extra {
        t += &format!(
            "[[object]]\nshape = \"sphere\"\nmaterial = \"outside\"\ntranslate = [{}, {}, {}]\nscale = {r}\n",
            c.x, c.y, c.z
        );
    }
    t
}

fn options(instancing: bool, view_culling: bool) -> RasterOptions {
    // The shadow pass draws every object, whatever the view: off, to keep to the scene pass.
    let shadow = ShadowOptions { enabled: false, ..Default::default() };
    RasterOptions { shadow, instancing, view_culling, ..Default::default() }
}

fn frame(s: &Scene, options: &RasterOptions) -> Drawn {
    let mut drawn = with_device(|d| render_cameras(d, s, W, H, options, std::slice::from_ref(&s.camera)).unwrap());
    drawn.pop().unwrap()
}

/// The point at `depth` along the view on the frustum's left plane (the camera's basis as
/// src/geometry/camera.rs builds it, x to the right of the picture).
fn on_left_plane(depth: f64) -> DVec3 {
    let (eye, look) = (DVec3::from(EYE), DVec3::from(LOOK));
    let forward = (look - eye).normalize();
    let right = forward.cross(DVec3::Y).normalize();
    let half_width = depth * (FOV.to_radians() * 0.5).tan() * W as f64 / H as f64;
    eye + forward * depth - right * half_width
}

#[test]
fn instanced_and_culled_frame_equals_a_draw_per_object() {
    // 64 spheres on the ground; one behind the eye and one far to the left, both outside the
    // view; one whose centre is on the left plane (half inside, so drawn).
    let behind = (DVec3::new(0.0, 1.0, 7.0), 0.2);
    let left = (DVec3::new(-40.0, 0.5, 0.0), 0.5);
    let straddling = (on_left_plane(3.0), 0.15);
    let s = scene(&spheres(8, &[behind, left, straddling]));
    let objects = s.objects.len() as u64;

    let plain = frame(&s, &options(false, false));
    let culled = frame(&s, &options(false, true));
    let batched = frame(&s, &options(true, true));

    // The straddling sphere shows: the picture without it differs.
    let without = frame(&scene(&spheres(8, &[behind, left])), &options(false, false));
    let differ = |a: &Drawn, b: &Drawn| a.image.pixels().zip(b.image.pixels()).filter(|(p, q)| p != q).count();
    assert!(differ(&plain, &without) > 20, "the half-inside sphere covers pixels");

    assert_eq!(differ(&plain, &culled), 0, "leaving out the objects outside the view changes no pixel");
    assert_eq!(differ(&plain, &batched), 0, "instanced draws give the picture of a draw per object");

    // A draw per object, then the two outside left out, then one per (material, level).
    assert_eq!((plain.draws, plain.culled), (objects, 0));
    assert_eq!((culled.draws, culled.culled), (objects - 2, 2));
    let view = ViewBound::new(&s.camera, H, RasterOptions::default().max_error_px);
    // The grid's spheres and the straddling one (the last; the two before it are outside).
    let n = s.objects.len();
    let distinct: HashSet<_> = s.objects[1..n - 3]
        .iter()
        .chain(&s.objects[n - 1..])
        .map(|o| {
            (o.material, format!("{:?}", plan(&Shape::Sphere, &model_matrix(o.translate, o.rotate, o.scale), &view)))
        })
        .collect();
    assert_eq!(batched.culled, 2);
    assert_eq!(batched.draws, distinct.len() as u64 + 1, "one per material and level, and the ground");
    assert!(batched.draws * 4 < objects, "{} draws for {objects} objects", batched.draws);
}

#[test]
fn identical_spheres_are_a_handful_of_draws() {
    // 256 spheres of one radius: however many, one draw per material and level of detail.
    let s = scene(&spheres(16, &[]));
    let batched = frame(&s, &options(true, true));
    let plain = frame(&s, &options(false, false));
    assert_eq!(plain.draws, 257);
    assert!(batched.draws <= 1 + 3 * 12, "{} draws", batched.draws);
    assert!(batched.draws >= 4, "the ground and three materials at least: {}", batched.draws);
    assert_eq!(batched.culled, 0, "the grid is in view");
    assert_eq!(batched.image, plain.image);
}
