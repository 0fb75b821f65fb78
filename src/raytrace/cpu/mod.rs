//! f64 CPU reference ray tracer: one module per shape or concept.
//!
//! Conventions shared by every shape:
//! - a ray is `P = O + sD`, `s >= 0` (the notes' form); `D` need not be unit, `t` is in units of `D`;
//! - `intersect(&self, ray, t_min, t_max)` returns the closest hit with `t_min < t < t_max`;
//! - `Hit::normal` is unit and *outward* (the side the shape's own normal points to), whichever
//!   side the ray comes from; shading flips it towards the viewer where a two-sided surface needs it.

pub mod bvh;
pub mod cylinder;
pub mod disc;
pub mod offset;
pub mod plane;
pub mod poly;
pub mod polygon;
pub mod quadratic;
pub mod ray;
pub mod real;
pub mod shapes;
pub mod sphere;
pub mod torus;
pub mod triangle;

pub use ray::{Hit, Intersect, Ray};
