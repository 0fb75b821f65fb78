//! The ray tracer's stability study on lavapipe with validation on (issue 8): shadow acne for
//! every shape against the scene's scale and distance from the origin, and light leaking through
//! thin geometry (`ashlar::raytrace::stability` builds and measures the scenes).

mod common;

use ashlar::assets::Source;
use ashlar::raytrace::stability::{self, Layout, Placement, Receiver, RECEIVERS, SCALES};
use ashlar::raytrace::tracer::Tracer;
use common::with_device;

fn assets() -> Source {
    Source::Dir(common::root().join("assets/scenes"))
}

/// The scene: a diffuse ground made of a sphere of radius 1000 (centre y = −1000) under a
/// directional and a point light. Its hit points' y is small, the error of c + R·d is not.
#[test]
fn sphere_ground_of_radius_1000_has_no_acne() {
    let a = with_device(|d| {
        let tracer = Tracer::new(d).unwrap();
        let a = stability::acne(d, &tracer, &assets(), Receiver::Sphere, Layout::Ground, Placement::at_origin(1.0));
        tracer.destroy(d);
        a.unwrap()
    });
    eprintln!("radius-1000 sphere ground: {} of {} lit pixels darker than unshadowed ({:.4})", a.acne, a.lit, a.fraction());
    assert!(a.lit > 1000, "the ground fills the lower part of the picture: {a:?}");
    assert_eq!(a.acne, 0, "shadow acne on the sphere ground");
}

#[test]
fn no_shadow_acne_for_any_shape_scale_or_distance() {
    let results = with_device(|d| {
        let tracer = Tracer::new(d).unwrap();
        let mut out = Vec::new();
        for layout in [Layout::Object, Layout::Ground] {
            for r in RECEIVERS {
                for far in [false, true] {
                    for k in SCALES {
                        let at = if far { Placement::far(k) } else { Placement::at_origin(k) };
                        let a = stability::acne(d, &tracer, &assets(), r, layout, at).unwrap();
                        out.push((layout, r, far, k, a));
                    }
                }
            }
        }
        tracer.destroy(d);
        out
    });
    eprintln!("acne fraction (acne/lit pixels) by scale {SCALES:?}:");
    for row in results.chunks(SCALES.len()) {
        let (layout, r, far, _, _) = row[0];
        let cells: Vec<String> = row.iter().map(|x| format!("{:.4} ({}/{})", x.4.fraction(), x.4.acne, x.4.lit)).collect();
        eprintln!("  {layout:?} {r:?} {}: {}", if far { "far" } else { "origin" }, cells.join("  "));
    }
    let thin: Vec<_> = results.iter().filter(|x| x.4.lit < 200).collect();
    assert!(thin.is_empty(), "receivers the lights barely reach: {thin:?}");
    let bad: Vec<_> = results.iter().filter(|x| x.4.acne > 0).collect();
    assert!(bad.is_empty(), "{} of {} cases have acne: {bad:?}", bad.len(), results.len());
}

#[test]
fn thin_geometry_casts_full_shadows_at_every_scale() {
    let results = with_device(|d| {
        let tracer = Tracer::new(d).unwrap();
        let mut out = Vec::new();
        for far in [false, true] {
            for k in SCALES {
                let at = if far { Placement::far(k) } else { Placement::at_origin(k) };
                out.push((far, k, stability::leak(d, &tracer, at).unwrap()));
            }
        }
        tracer.destroy(d);
        out
    });
    for (far, k, l) in &results {
        eprintln!(
            "leak {} scale {k:e}: {} of {} shadowed ground pixels lit, {} of {} open ones dark",
            if *far { "far" } else { "origin" },
            l.leaked,
            l.shadowed,
            l.darkened,
            l.open
        );
    }
    let bad: Vec<_> = results.iter().filter(|x| x.2.leaked > 0 || x.2.darkened > 0 || x.2.shadowed < 500 || x.2.open < 500).collect();
    assert!(bad.is_empty(), "{bad:?}");
}
