//! ashlar: a low-level Vulkan renderer on `ash` that makes a graphics course real.
//!
//! One module per concept of the course notes (`camera`, `transform`, `mesh`, `texture`,
//! `depth`, `raster`, `swapchain`, `colour`, `raytrace`, `sampling`, ...), over a thin Vulkan
//! layer in [`vk`].

// Range checks are written `!(x > 0.0)` on purpose: the negation refuses NaN as well, which
// `x <= 0.0` would let through.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::nonminimal_bool)]

pub mod abi;
pub mod app;
pub mod area_light;
pub mod assets;
pub mod bench;
pub mod camera;
pub mod cli;
pub mod colour;
pub mod depth;
pub mod error;
pub mod frame;
pub mod gpu_scene;
pub mod hdr;
pub mod info;
pub mod limits;
pub mod mesh;
pub mod offscreen;
pub mod output;
pub mod pass;
pub mod post;
pub mod raster;
pub mod raytrace;
pub mod readback;
pub mod renderer;
pub mod sampler;
pub mod sampling;
pub mod scene;
pub mod session;
pub mod shading;
pub mod shadow;
pub mod sky;
pub mod swapchain;
pub mod targets;
pub mod tessellate;
pub mod texture;
pub mod transform;
pub mod view;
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
