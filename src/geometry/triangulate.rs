//! Planar polygons as triangles: Newell's normal, the polygon projected into its own plane, and
//! ear clipping there. One triangulator for the scene's `polygon` shape (which must be simple)
//! and for the faces of OBJ files (which may touch themselves, as a face with a hole bridged to
//! its outline does, but must not cross themselves).

use glam::{Vec2, Vec3};

/// Newell's normal of a polygon: robust for any planar polygon, its length twice the area.
pub fn polygon_normal(vertices: &[Vec3]) -> Vec3 {
    let mut n = Vec3::ZERO;
    for (i, a) in vertices.iter().enumerate() {
        let b = vertices[(i + 1) % vertices.len()];
        n += Vec3::new((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    n
}

/// `vertices` in the plane through the first one perpendicular to `normal` (unit): u along
/// `u_dir` (a direction not parallel to `normal`) and v = normal × u, which makes the polygon
/// counter-clockwise when `normal` is its Newell normal.
pub fn flatten(vertices: &[Vec3], normal: Vec3, u_dir: Vec3) -> Vec<Vec2> {
    let origin = vertices[0];
    let u_axis = u_dir.reject_from_normalized(normal).normalize_or(normal.any_orthonormal_vector());
    let v_axis = normal.cross(u_axis);
    vertices.iter().map(|p| Vec2::new((*p - origin).dot(u_axis), (*p - origin).dot(v_axis))).collect()
}

fn cross2(a: Vec2, b: Vec2) -> f32 {
    a.x * b.y - a.y * b.x
}

/// Whether `q` lies inside or on the triangle (a, b, c), counter-clockwise.
fn in_triangle(q: Vec2, a: Vec2, b: Vec2, c: Vec2) -> bool {
    cross2(b - a, q - a) >= 0.0 && cross2(c - b, q - b) >= 0.0 && cross2(a - c, q - c) >= 0.0
}

/// Ear clipping of a counter-clockwise polygon that does not cross itself: repeatedly cut off a
/// convex corner whose triangle holds no other corner. A corner at the same place as one of the
/// ear's (where a bridge to a hole leaves and returns) does not block it. Only the corners that
/// were reflex to begin with can lie in an ear (clipping never makes a convex corner reflex), so
/// only they are tested: a convex polygon takes linear time. None when no ear is found (a
/// polygon whose edges cross).
pub fn ear_clip(points: &[Vec2]) -> Option<Vec<u32>> {
    let n = points.len();
    if n < 3 {
        return None;
    }
    let p = |i: u32| points[i as usize];
    let mut left: Vec<u32> = (0..n as u32).collect();
    let turn = |a: u32, b: u32, c: u32| cross2(p(b) - p(a), p(c) - p(b));
    let mut reflex: Vec<u32> = (0..n)
        .filter(|&i| turn(((i + n - 1) % n) as u32, i as u32, ((i + 1) % n) as u32) <= 0.0)
        .map(|i| i as u32)
        .collect();
    let mut out = Vec::with_capacity(3 * (n - 2));
    // Where the search for the next ear starts: just before the last one cut.
    let mut start = 0;
    while left.len() > 3 {
        let k = left.len();
        let is_ear = |i: usize| {
            let (a, b, c) = (left[(i + k - 1) % k], left[i], left[(i + 1) % k]);
            turn(a, b, c) > 0.0
                && reflex.iter().all(|&o| {
                    let q = p(o);
                    o == a
                        || o == b
                        || o == c
                        || q == p(a)
                        || q == p(b)
                        || q == p(c)
                        || !in_triangle(q, p(a), p(b), p(c))
                })
        };
        let ear = (0..k).map(|j| (start + j) % k).find(|&i| is_ear(i))?;
        let (a, b, c) = (left[(ear + k - 1) % k], left[ear], left[(ear + 1) % k]);
        out.extend_from_slice(&[a, b, c]);
        left.remove(ear);
        reflex.retain(|&o| o != b);
        start = ear.saturating_sub(1) % (k - 1);
    }
    out.extend_from_slice(&left);
    Some(out)
}

/// Whether segments ab and cd meet (touch or cross); with `proper`, only whether they cross at
/// one point inside both.
fn segments_meet(a: Vec2, b: Vec2, c: Vec2, d: Vec2, proper: bool) -> bool {
    let side = |o: Vec2, q: Vec2, r: Vec2| cross2(q - o, r - o);
    let (d1, d2) = (side(a, b, c), side(a, b, d));
    let (d3, d4) = (side(c, d, a), side(c, d, b));
    if proper {
        return d1 * d2 < 0.0 && d3 * d4 < 0.0;
    }
    if d1 == 0.0 && d2 == 0.0 {
        // Collinear: they meet only if their extents along the line overlap.
        let t = |q: Vec2| (q - a).dot(b - a);
        let (lo, hi) = (t(c).min(t(d)), t(c).max(t(d)));
        return hi >= 0.0 && lo <= (b - a).length_squared();
    }
    d1 * d2 <= 0.0 && d3 * d4 <= 0.0
}

/// The first two non-adjacent edges (by their first corner) of the closed polygon that meet, or
/// with `proper`, that cross each other.
fn meeting_edges(p: &[Vec2], proper: bool) -> Option<(usize, usize)> {
    let n = p.len();
    for i in 0..n {
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue; // the closing edge is adjacent to the first
            }
            if segments_meet(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n], proper) {
                return Some((i, j));
            }
        }
    }
    None
}

/// Whether no two non-adjacent edges of the closed polygon touch or cross.
pub fn is_simple(p: &[Vec2]) -> bool {
    meeting_edges(p, false).is_none()
}

/// Why a face cannot be triangulated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaceError {
    /// Edges `.0` and `.1` (numbered from 1 by their first corner) cross.
    Crossing(usize, usize),
    /// A concave face of more corners than the caller allows (the tests are quadratic).
    TooManyCorners,
    /// Its edges never cross, and still no ear was found (rounding in a nearly degenerate face).
    NoEar,
}

/// The triangles of one face (an OBJ `f` line) of `corners` positions, as indices into them
/// appended to `out`, counter-clockwise about its Newell normal as the corners are. A convex
/// face is a fan; a concave one is ear-clipped in its plane (a fan would overlap itself there).
/// A face whose corners are all on one line (no area) is a fan of empty triangles, as it was
/// written. A face whose edges cross is refused, and a concave one of more than `max_concave`
/// corners. On [`FaceError::NoEar`], `out` holds the fan.
pub fn face(corners: &[Vec3], max_concave: usize, out: &mut Vec<u32>) -> Result<(), FaceError> {
    let n = corners.len();
    let fan = |out: &mut Vec<u32>| out.extend((1..n as u32 - 1).flat_map(|i| [0, i, i + 1]));
    let origin = corners[0];
    let length2 = |c: &Vec3| (*c - origin).length_squared();
    let far = corners.iter().copied().max_by(|a, b| length2(a).total_cmp(&length2(b))).unwrap_or(origin) - origin;
    // The largest area any corner spans with the farthest: zero only when all are collinear.
    let (spread, widest) = corners
        .iter()
        .map(|c| ((*c - origin).cross(far).length(), *c - origin))
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap_or((0.0, Vec3::ZERO));
    let size = far.length_squared();
    if n == 3 || !(spread > 1e-6 * size) {
        fan(out);
        return Ok(());
    }
    let newell = polygon_normal(corners);
    if !(newell.length() > 1e-6 * size) {
        // Corners that span an area while their signed areas cancel: a figure of eight.
        let flat = flatten(corners, far.cross(widest).normalize(), far);
        let (i, j) = meeting_edges(&flat, true).unwrap_or((0, n / 2));
        return Err(FaceError::Crossing(i + 1, j + 1));
    }
    let normal = newell.normalize();
    // Convex: every turn left about the normal, and the turns add up to one revolution (a
    // star's add up to more; a quad whose turns are all left is convex).
    let turn = |i: usize| {
        let (a, b, c) = (corners[(i + n - 1) % n], corners[i], corners[(i + 1) % n]);
        ((b - a).cross(c - b).dot(normal), (b - a).dot(c - b))
    };
    if (0..n).all(|i| turn(i).0 >= 0.0)
        && (n == 4 || ((0..n).map(|i| turn(i).0.atan2(turn(i).1)).sum::<f32>() - std::f32::consts::TAU).abs() < 1e-3)
    {
        fan(out);
        return Ok(());
    }
    if n > max_concave {
        return Err(FaceError::TooManyCorners);
    }
    let flat = flatten(corners, normal, far);
    if let Some((i, j)) = meeting_edges(&flat, true) {
        return Err(FaceError::Crossing(i + 1, j + 1));
    }
    match ear_clip(&flat) {
        Some(t) => {
            out.extend(t);
            Ok(())
        }
        None => {
            fan(out);
            Err(FaceError::NoEar)
        }
    }
}
