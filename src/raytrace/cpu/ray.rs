//! Rays and hit records.

use glam::DVec3;

/// A ray `P = O + tD` (the notes' `O + sD`). `dir` need not be unit length; every `t` is in
/// units of `dir`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub origin: DVec3,
    pub dir: DVec3,
}

impl Ray {
    pub fn new(origin: DVec3, dir: DVec3) -> Self {
        Self { origin, dir }
    }

    /// The point at parameter `t`.
    pub fn at(&self, t: f64) -> DVec3 {
        self.origin + t * self.dir
    }
}

/// The closest intersection of a ray with a shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter of the hit, in units of `Ray::dir`.
    pub t: f64,
    /// Unit outward surface normal at the hit.
    pub normal: DVec3,
    /// The id of the shape that was hit (the scene's numbering).
    pub shape_id: u32,
}

/// Every shape answers the same question.
pub trait Intersect {
    /// The closest hit with `t_min < t < t_max`, if any.
    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit>;
}

/// `Some(t)` when `t` lies strictly inside the open interval `(t_min, t_max)`.
pub(crate) fn in_range(t: f64, t_min: f64, t_max: f64) -> Option<f64> {
    (t > t_min && t < t_max).then_some(t)
}

/// The hit at the first of the ascending `roots` inside `(t_min, t_max)`, with the normal
/// `normal_at(t)`: the shapes whose equations give all their roots at once.
pub fn first_hit(
    roots: &[f64],
    t_min: f64,
    t_max: f64,
    shape_id: u32,
    normal_at: impl Fn(f64) -> DVec3,
) -> Option<Hit> {
    let t = roots.iter().copied().find(|&t| t > t_min && t < t_max)?;
    Some(Hit { t, normal: normal_at(t), shape_id })
}

/// The hit with the smallest `t` among candidates.
pub fn closest(hits: impl IntoIterator<Item = Option<Hit>>) -> Option<Hit> {
    hits.into_iter().flatten().min_by(|a, b| a.t.total_cmp(&b.t))
}

/// Index of the largest component (ties: the first).
pub fn max_axis(v: DVec3) -> usize {
    if v.x >= v.y && v.x >= v.z {
        0
    } else if v.y >= v.z {
        1
    } else {
        2
    }
}
