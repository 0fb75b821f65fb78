//! ashlar: a low-level Vulkan renderer on `ash` that makes a graphics course real.
//!
//! One module per concept of the course notes, in layers (docs/architecture.md draws them):
//! [`vk`], the thin Vulkan layer; the methods that need no device ([`colour`], [`sampling`],
//! [`shading`], [`area_light`]), the checked [`scene`] and its [`geometry`] (camera, transforms,
//! meshes, tessellation); [`gpu`], what both techniques share on the device (the Rust/GLSL ABI,
//! frames in flight, textures, samplers); the two techniques, [`raster`] and [`raytrace`]; and
//! [`app`], the commands and the window on top.

// Range checks are written `!(x > 0.0)` on purpose: the negation refuses NaN as well, which
// `x <= 0.0` would let through.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::nonminimal_bool)]

pub mod abi;
pub mod app;
pub mod area_light;
pub mod assets;
pub mod colour;
pub mod error;
pub mod filtering;
pub mod geometry;
pub mod gpu;
pub mod headless;
pub mod limits;
pub mod raster;
pub mod raytrace;
pub mod sampling;
pub mod scene;
pub mod shading;
pub mod vk;

/// SPIR-V of every shader under `shaders/`, compiled and validated by build.rs.
pub mod shaders {
    include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
}

use std::sync::atomic::{AtomicBool, Ordering};

static VERBOSE: AtomicBool = AtomicBool::new(false);

pub fn set_verbose(on: bool) {
    VERBOSE.store(on, Ordering::Relaxed);
}

pub fn is_verbose() -> bool {
    VERBOSE.load(Ordering::Relaxed)
}

/// `eprintln!` when `-v` was given.
#[macro_export]
macro_rules! verbose {
    ($($arg:tt)*) => {
        if $crate::is_verbose() {
            eprintln!("ashlar: {}", format!($($arg)*));
        }
    };
}
