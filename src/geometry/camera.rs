//! The viewing transform (eye / look / up) and the perspective projection.
//!
//! ashlar's world is right-handed, as OBJ files are. The notes' viewing coordinates are
//! left-handed (x right, y up, z into the screen), so the notes' construction, applied to a
//! right-handed world, yields a mirror image; the viewing transform here is therefore
//! `F · R3 · R2 · R1 · T` with `F = diag(−1, 1, 1)` the handedness flip (the notes' S is left out:
//! a uniform scale of view space changes nothing after the perspective divide but the near plane).

use glam::{DMat4, DVec3, DVec4, Mat4};

/// Flip of the x axis: right-handed world to the notes' left-handed viewing coordinates.
const HANDEDNESS_FLIP: DMat4 = DMat4::from_cols(
    DVec4::new(-1.0, 0.0, 0.0, 0.0),
    DVec4::new(0.0, 1.0, 0.0, 0.0),
    DVec4::new(0.0, 0.0, 1.0, 0.0),
    DVec4::new(0.0, 0.0, 0.0, 1.0),
);

/// World → viewing coordinates: the eye goes to the origin, the look point onto +z, and the up
/// vector into the upper half of the yz-plane; x is to the right of the picture.
///
/// Built directly from an orthonormal basis; equal to the notes' product of rotations (see
/// [`notes_viewing_transform`] and the test that compares them).
pub fn view_matrix(eye: DVec3, look: DVec3, up: DVec3) -> DMat4 {
    let [forward, right, true_up] = viewing_basis(eye, look, up);
    // Rows are the viewing axes expressed in world coordinates.
    DMat4::from_cols(
        DVec4::new(right.x, true_up.x, forward.x, 0.0),
        DVec4::new(right.y, true_up.y, forward.y, 0.0),
        DVec4::new(right.z, true_up.z, forward.z, 0.0),
        DVec4::new(-right.dot(eye), -true_up.dot(eye), -forward.dot(eye), 1.0),
    )
}

/// The viewing axes in world coordinates, unit and orthogonal: forward (towards the look point),
/// screen-right (forward × up, in a right-handed world) and the true up (right × forward).
pub fn viewing_basis(eye: DVec3, look: DVec3, up: DVec3) -> [DVec3; 3] {
    let forward = (look - eye).normalize();
    let right = forward.cross(up).normalize();
    [forward, right, right.cross(forward)]
}

/// The notes' construction, step by step: `M = R3 · R2 · R1 · S · T`, with `d` the distance to the
/// screen centre (S scales |el| to d), followed by the handedness flip described above.
///
/// The notes give each angle as an arccos, which loses its sign (it is right only when the
/// component being zeroed is positive); the angles here are `atan2`s, which are right in every
/// quadrant and equal the notes' values where those are right.
pub fn notes_viewing_transform(eye: DVec3, look: DVec3, up: DVec3, d: f64) -> DMat4 {
    let t = DMat4::from_translation(-eye);
    let s = DMat4::from_scale(DVec3::splat(d / (look - eye).length()));
    let l2 = (s * t).transform_point3(look);

    // R1 about y (the notes' sign convention): zero the x of l''.
    let theta = l2.x.atan2(l2.z);
    let (st, ct) = theta.sin_cos();
    let r1 = DMat4::from_cols(
        DVec4::new(ct, 0.0, st, 0.0),
        DVec4::new(0.0, 1.0, 0.0, 0.0),
        DVec4::new(-st, 0.0, ct, 0.0),
        DVec4::W,
    );
    let l3 = r1.transform_point3(l2);

    // R2 about x: zero the y of l'''.
    let phi = l3.y.atan2(l3.z);
    let (sp, cp) = phi.sin_cos();
    let r2 = DMat4::from_cols(DVec4::X, DVec4::new(0.0, cp, sp, 0.0), DVec4::new(0.0, -sp, cp, 0.0), DVec4::W);

    // R3 about z: bring the up vector into the positive-y half of the yz-plane.
    let u4 = (r2 * r1).transform_vector3(up);
    let psi = u4.x.atan2(u4.y);
    let (ss, cs) = psi.sin_cos();
    let r3 = DMat4::from_cols(DVec4::new(cs, ss, 0.0, 0.0), DVec4::new(-ss, cs, 0.0, 0.0), DVec4::Z, DVec4::W);
    HANDEDNESS_FLIP * r3 * r2 * r1 * s * t
}

/// Perspective projection to Vulkan clip space with reverse-Z and an infinite far plane.
///
/// The notes project with x' = x d / z and keep 1/z for the z-buffer; this is that idea made
/// exact: depth = near / z, so the near plane maps to 1 and infinity to 0. Stored in floating
/// point (D32_SFLOAT), near/z spreads precision evenly in log-space, which is why reverse-Z
/// beats the standard mapping at distance. Vulkan's y points down, hence the −f.
pub fn perspective_reverse_z(fov_y_degrees: f64, aspect: f64, near: f64) -> DMat4 {
    let f = 1.0 / (fov_y_degrees.to_radians() * 0.5).tan();
    DMat4::from_cols(
        DVec4::new(f / aspect, 0.0, 0.0, 0.0),
        DVec4::new(0.0, -f, 0.0, 0.0),
        DVec4::new(0.0, 0.0, 0.0, 1.0),
        DVec4::new(0.0, 0.0, near, 0.0),
    )
}

/// The standard perspective projection with a finite far plane: depth = f(z − n) / (z(f − n)),
/// 0 at the near plane and 1 at the far one, kept where LESS. Its precision piles up near the
/// eye (depth is hyperbolic in z), which is what makes distant surfaces fight in a fixed-point
/// buffer; [`perspective_reverse_z`] is the remedy.
pub fn perspective_standard(fov_y_degrees: f64, aspect: f64, near: f64, far: f64) -> DMat4 {
    let f = 1.0 / (fov_y_degrees.to_radians() * 0.5).tan();
    let a = far / (far - near);
    DMat4::from_cols(
        DVec4::new(f / aspect, 0.0, 0.0, 0.0),
        DVec4::new(0.0, -f, 0.0, 0.0),
        DVec4::new(0.0, 0.0, a, 1.0),
        DVec4::new(0.0, 0.0, -a * near, 0.0),
    )
}

/// A camera as the scene gives it; `orbit` and `zoom` serve the window's mouse controls.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    pub eye: DVec3,
    pub look: DVec3,
    pub up: DVec3,
    pub fov_y: f64,
    pub near: f64,
    /// Only the standard-Z projection uses it.
    pub far: f64,
}

impl Camera {
    pub fn view(&self) -> Mat4 {
        view_matrix(self.eye, self.look, self.up).as_mat4()
    }

    pub fn projection(&self, aspect: f64) -> Mat4 {
        perspective_reverse_z(self.fov_y, aspect, self.near).as_mat4()
    }

    /// The projection for the depth mode in use: reverse-Z (infinite far) or standard (finite far).
    pub fn projection_for(&self, aspect: f64, reverse_z: bool) -> Mat4 {
        if reverse_z {
            self.projection(aspect)
        } else {
            perspective_standard(self.fov_y, aspect, self.near, self.far).as_mat4()
        }
    }

    /// The ray tracer's camera ray through `pixel` (in pixels from the top left, of an image of
    /// `size`): raytrace/camera.glsl's `camera_dir`, in f64, for tests that need to know what each pixel sees.
    /// Its forward component is 1 (the image plane is at unit distance).
    pub fn primary_dir(&self, pixel: glam::DVec2, size: glam::DVec2) -> DVec3 {
        let [forward, right, up] = viewing_basis(self.eye, self.look, self.up);
        let f = 1.0 / (self.fov_y.to_radians() * 0.5).tan();
        let ndc = glam::DVec2::new(2.0 * pixel.x / size.x - 1.0, 1.0 - 2.0 * pixel.y / size.y);
        forward + ndc.x * (size.x / size.y) / f * right + ndc.y / f * up
    }

    /// Turns the eye about the look point: `yaw` about the up vector, `pitch` about the
    /// screen-right axis, in radians. Pitch stops short of the poles, where up and the view
    /// direction would become parallel.
    pub fn orbit(&mut self, yaw: f64, pitch: f64) {
        let up = self.up.normalize();
        let offset = self.eye - self.look;
        let offset = glam::DQuat::from_axis_angle(up, -yaw) * offset;
        let right = offset.cross(up).normalize();
        let elevation = offset.normalize().dot(up).clamp(-1.0, 1.0).asin();
        let limit = 89f64.to_radians();
        let pitch = (elevation + pitch).clamp(-limit, limit) - elevation;
        self.eye = self.look + glam::DQuat::from_axis_angle(right, pitch) * offset;
    }

    /// Moves the eye towards (factor < 1) or away from (> 1) the look point.
    pub fn zoom(&mut self, factor: f64) {
        let offset = (self.eye - self.look) * factor;
        if offset.length() > self.near * 2.0 {
            self.eye = self.look + offset;
        }
    }
}
