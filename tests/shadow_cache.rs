//! Shadow maps kept across frames (issue 23), on lavapipe with validation and synchronization
//! validation on: a still camera draws the maps in its first frame only and every later frame
//! gives the same picture bit for bit; a camera move draws again only the cascades whose snapped
//! window moved (not the point light's cube), and that frame is the picture a fresh renderer
//! gives at the new camera, bit for bit.

mod common;

use ashlar::geometry::camera::Camera;
use ashlar::headless::render_cameras;
use ashlar::raster::pass::RasterOptions;
use ashlar::raster::shadow::measure::ground_and_sphere;
use ashlar::raster::shadow::ShadowOptions;
use ashlar::scene::Scene;
use common::with_device;

const W: u32 = 160;
const H: u32 = 120;
const CASCADES: u32 = 2;
/// The directional light's cascades and the point light's six cube faces.
const LAYERS: u32 = CASCADES + 6;

/// A sphere over the ground, lit by a directional light (cascaded) and a point light, both
/// casting shadows.
fn scene() -> Scene {
    let lights = r#"
        kind = "directional"
        direction = [-0.5, -1.0, -0.3]
        intensity = 0.6
        [[light]]
        kind = "point"
        position = [1.2, 3.0, 0.8]
        intensity = 6.0
    "#;
    ground_and_sphere(lights, [0.0, 1.0, 0.0], [0.0, 3.0, 5.0], [0.0, 0.4, 0.0], 1.0).unwrap()
}

fn options(enabled: bool) -> RasterOptions {
    let shadow = ShadowOptions { enabled, cascades: Some(CASCADES), ..Default::default() };
    RasterOptions { shadow, ..Default::default() }
}

/// The scene's camera moved sideways by `dx` (eye and target together).
fn moved(s: &Scene, dx: f64) -> Camera {
    let mut c = s.camera.clone();
    c.eye.x += dx;
    c.look.x += dx;
    c
}

/// Pixels that differ at all between two images of one size.
fn differing(a: &image::RgbaImage, b: &image::RgbaImage) -> usize {
    assert_eq!(a.dimensions(), b.dimensions());
    a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count()
}

#[test]
fn a_still_camera_draws_the_shadow_maps_once_and_keeps_the_picture() {
    let s = scene();
    with_device(|d| {
        let frames = render_cameras(d, &s, W, H, &options(true), &vec![s.camera.clone(); 4]).unwrap();
        let layers: Vec<u32> = frames.iter().map(|f| f.shadow_layers).collect();
        assert_eq!(layers, [LAYERS, 0, 0, 0], "the first frame draws every layer, the later ones none");
        // One draw per object in each layer drawn, and one per object in the scene pass.
        assert_eq!(frames[0].draws, 2 + 2 * LAYERS as u64);
        assert_eq!(frames[3].draws, 2);
        for (i, f) in frames.iter().enumerate().skip(1) {
            assert_eq!(differing(&frames[0].image, &f.image), 0, "frame {} differs from frame 1", i + 1);
        }
        // The kept maps still shadow: the last frame is not the picture without shadows.
        let off = render_cameras(d, &s, W, H, &options(false), std::slice::from_ref(&s.camera)).unwrap();
        let shadowed = differing(&off[0].image, &frames[3].image);
        eprintln!("{shadowed} pixels differ from the picture without shadows");
        assert!(shadowed > 200, "the reused maps shadow nothing ({shadowed} pixels)");
    });
}

#[test]
fn a_camera_move_draws_again_only_the_cascades_it_moved() {
    let s = scene();
    let far = moved(&s, 0.4);
    with_device(|d| {
        let cameras = [s.camera.clone(), moved(&s, 1e-5), far.clone(), far.clone()];
        let frames = render_cameras(d, &s, W, H, &options(true), &cameras).unwrap();
        let layers: Vec<u32> = frames.iter().map(|f| f.shadow_layers).collect();
        eprintln!("layers drawn per frame: {layers:?}");
        assert_eq!(layers[0], LAYERS);
        assert_eq!(layers[1], 0, "a move far below a texel keeps every snapped window");
        assert!((1..=CASCADES).contains(&layers[2]), "a large move redraws some cascades, not the cube");
        assert_eq!(layers[3], 0, "the moved camera, still, draws nothing again");
        // The frame after the move is what a renderer that never saw the old camera draws there.
        let fresh = render_cameras(d, &s, W, H, &options(true), std::slice::from_ref(&far)).unwrap();
        assert_eq!(fresh[0].shadow_layers, LAYERS);
        for i in [2, 3] {
            let n = differing(&fresh[0].image, &frames[i].image);
            assert_eq!(n, 0, "frame {} after the move: {n} pixels differ from a fresh render", i + 1);
        }
        // And the move changed the picture, so the comparison can see stale maps.
        assert!(differing(&frames[0].image, &frames[2].image) > 100);
    });
}
