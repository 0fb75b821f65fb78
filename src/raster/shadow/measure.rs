//! How a shadow map's shadows are judged against the ray tracer's exact shadow rays, on the CPU
//! from 8-bit pictures (tests/shadows.rs and the `shadow-map` study share these).
//!
//! A pixel is "shadowed" when it is darker than the same scene rasterized with `--shadows off`
//! (the unshadowed picture, which the ray tracer matches pixel for pixel where nothing is in
//! shadow: the same Phong terms at the same pixel centres). Comparing masks this way needs no
//! threshold on the shading itself.

use crate::error::UserError;
use crate::scene::Scene;

/// A grey 4 × 4 ground and a blue sphere of radius 0.5 at `sphere`, seen from `eye` towards
/// `look`, lit by `light` (a `[[light]]` table's keys), every length × `k` but the light's:
/// the shadow measurements' scene (tests/shadows.rs, the `shadow-bias` study).
pub fn ground_and_sphere(
    light: &str,
    sphere: [f64; 3],
    eye: [f64; 3],
    look: [f64; 3],
    k: f64,
) -> Result<Scene, UserError> {
    let v = |p: [f64; 3]| format!("[{}, {}, {}]", p[0] * k, p[1] * k, p[2] * k);
    let text = format!(
        r#"
        [camera]
        eye = {eye}
        look = {look}
        fov_y = 45.0
        near = {near}
        [render]
        ambient = [0.1, 0.1, 0.1]
        [[light]]
        {light}
        [[material]]
        name = "ground"
        ambient = [1.0, 1.0, 1.0]
        diffuse = [0.8, 0.8, 0.8]
        specular = [0.0, 0.0, 0.0]
        [[material]]
        name = "blue"
        ambient = [0.1, 0.1, 1.0]
        diffuse = [0.1, 0.1, 0.8]
        specular = [0.0, 0.0, 0.0]
        [[object]]
        shape = "plane"
        material = "ground"
        scale = [{g}, 1.0, {g}]
        [[object]]
        shape = "sphere"
        material = "blue"
        translate = {sphere}
        scale = {r}
        "#,
        eye = v(eye),
        look = v(look),
        near = 0.1 * k,
        g = 4.0 * k,
        sphere = v(sphere),
        r = 0.5 * k,
    );
    Scene::parse(&text, "(shadow measurement scene)", crate::assets::Source::Embedded)
}

/// The bias measurements' two scenes (the `shadow-bias` study, tests/shadows.rs), every length
/// × `k`: a plane lit by a directional light at grazing incidence (10°; a far-off sphere, out
/// of the picture, makes two objects), or a sphere resting on it in low light.
pub fn bias_scene(grazing: bool, k: f64) -> Result<Scene, UserError> {
    let light = |d: &str| format!("kind = \"directional\"\ndirection = {d}\nintensity = 1.0\nshadows = true");
    if grazing {
        ground_and_sphere(&light("[-0.98, -0.1736, 0.1]"), [0.0, 0.5, -30.0], [0.0, 2.0, 6.0], [0.0; 3], k)
    } else {
        // Low (about 24° up), as evening light: a constant bias large enough for the grazing
        // plane lifts this shadow off the contact by bias / sin(elevation).
        ground_and_sphere(&light("[-0.9, -0.4, 0.15]"), [0.0, 0.5, 0.0], [0.0, 3.0, 5.0], [0.0, 0.4, 0.0], k)
    }
}

/// Which pixels of a picture are shadowed (row major).
#[derive(Clone, Debug, PartialEq)]
pub struct Mask {
    pub width: u32,
    pub height: u32,
    pub bits: Vec<bool>,
}

impl Mask {
    /// Pixels of `img` darker than `unshadowed` by more than a few 8-bit steps (6) in some
    /// channel: a margin over the two renderers' rounding, far below any shadow's darkening.
    pub fn shadowed(img: &image::RgbaImage, unshadowed: &image::RgbaImage) -> Self {
        let bits =
            img.pixels().zip(unshadowed.pixels()).map(|(a, b)| (0..3).any(|c| a[c] as i32 + 6 < b[c] as i32)).collect();
        Self { width: img.width(), height: img.height(), bits }
    }

    /// Only the pixels of `self` where `keep` holds for the unshadowed picture's pixel.
    pub fn only(mut self, unshadowed: &image::RgbaImage, keep: impl Fn(&image::Rgba<u8>) -> bool) -> Self {
        for (m, p) in self.bits.iter_mut().zip(unshadowed.pixels()) {
            *m = *m && keep(p);
        }
        self
    }

    pub fn count(&self) -> usize {
        self.bits.iter().filter(|m| **m).count()
    }

    fn at(&self, x: u32, y: u32) -> bool {
        self.bits[(y * self.width + x) as usize]
    }

    /// Whether (x, y) has a neighbour within `r` pixels (8-connected) of the other value: the
    /// mask's boundary, where a shadow map's texels and the ray tracer's exact edge may disagree.
    pub fn near_edge(&self, x: u32, y: u32, r: i32) -> bool {
        let v = self.at(x, y);
        (-r..=r).any(|dy| {
            (-r..=r).any(|dx| {
                let (nx, ny) = (x as i32 + dx, y as i32 + dy);
                nx >= 0
                    && ny >= 0
                    && nx < self.width as i32
                    && ny < self.height as i32
                    && self.at(nx as u32, ny as u32) != v
            })
        })
    }

    /// Pixels away from this (the reference's) edges, more than one pixel, where `pick(reference,
    /// test)` holds.
    fn count_off_edge(&self, test: &Mask, pick: impl Fn(bool, bool) -> bool) -> usize {
        (0..self.height)
            .flat_map(|y| (0..self.width).map(move |x| (x, y)))
            .filter(|&(x, y)| pick(self.at(x, y), test.at(x, y)) && !self.near_edge(x, y, 1))
            .count()
    }

    /// How many pixels `test` disagrees with this reference on, away from its edges.
    pub fn mismatch(&self, test: &Mask) -> usize {
        self.count_off_edge(test, |r, t| r != t)
    }

    /// Light leaks ("peter-panning"): pixels this reference shadows and `test` lights, away
    /// from its edges: the gap between an object's contact and its shadow, in pixels.
    pub fn leaks(&self, test: &Mask) -> usize {
        self.count_off_edge(test, |r, t| r && !t)
    }
}
