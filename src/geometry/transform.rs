//! Model transforms: scale, then rotate, then translate (the notes' order), and the normal
//! matrix.

use glam::{Mat3, Mat4, Quat, Vec3};

/// A rotation as the scene file gives it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rotation {
    /// Degrees about a (not necessarily unit) axis.
    AxisAngle { axis: Vec3, degrees: f32 },
    /// Degrees about x, then y, then z (fixed axes): R = Rz · Ry · Rx.
    Euler { degrees: Vec3 },
}

impl Rotation {
    pub fn quat(&self) -> Quat {
        match *self {
            Rotation::AxisAngle { axis, degrees } => Quat::from_axis_angle(axis.normalize(), degrees.to_radians()),
            Rotation::Euler { degrees } => {
                let r = degrees * std::f32::consts::PI / 180.0;
                Quat::from_rotation_z(r.z) * Quat::from_rotation_y(r.y) * Quat::from_rotation_x(r.x)
            }
        }
    }
}

/// M = T · R · S: applied to a point, scale first, then rotate, then translate.
pub fn model_matrix(translate: Vec3, rotate: Rotation, scale: Vec3) -> Mat4 {
    Mat4::from_translation(translate) * Mat4::from_quat(rotate.quat()) * Mat4::from_scale(scale)
}

/// The inverse transpose of the model's upper 3×3: it keeps normals perpendicular to surfaces
/// under non-uniform scale (if t·n = 0 then (Mt)·((M⁻¹)ᵀn) = tᵀMᵀ(M⁻¹)ᵀn = tᵀn = 0).
pub fn normal_matrix(model: &Mat4) -> Mat3 {
    Mat3::from_mat4(*model).inverse().transpose()
}
