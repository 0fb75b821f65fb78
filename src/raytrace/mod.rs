//! Ray tracing. `cpu` is the f64 reference (and the naive/robust method variants) that the GPU
//! compute tracer and the stability tests are compared against; `gpu` is the Vulkan compute ray
//! tracer behind `--method raytrace`.

pub mod cpu;
pub mod gpu;
