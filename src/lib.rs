//! ashlar: a low-level Vulkan renderer on `ash` that makes a graphics course real.
//!
//! One module per concept of the course notes, in layers, bottom up (docs/architecture.md draws
//! them; tests/architecture.rs ranks every module and checks that each import points down):
//! [`error`], [`limits`] and [`assets`] (user errors, the bounds on what is read, files from disk
//! or embedded); [`vk`], the thin Vulkan layer and the only code that calls Vulkan; [`abi`], the
//! Rust/GLSL interface written once; the methods that need no device ([`colour`], [`sampling`],
//! [`shading`], [`filtering`]); [`geometry`] (camera, transforms, meshes) and the checked
//! [`scene`] (with its area lights' radiometry); [`gpu`], what both techniques share on the
//! device (frames in flight, textures, samplers, the input bounds for a device); the two
//! techniques, [`raster`] (which also tessellates) and [`raytrace`] (the f64 reference `cpu`
//! below the Vulkan compute tracer `gpu`); [`headless`], the one headless entry point; and
//! [`app`], the commands, the studies and the window, on top.

// Range checks are written `!(x > 0.0)` on purpose: the negation refuses NaN as well, which
// `x <= 0.0` would let through.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::nonminimal_bool)]
// Every unsafe operation sits in a block that says why it is sound, inside unsafe fns too.
#![deny(unsafe_op_in_unsafe_fn)]
#![warn(clippy::undocumented_unsafe_blocks)]

pub mod abi;
pub mod app;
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
