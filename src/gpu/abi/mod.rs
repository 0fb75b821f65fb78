//! The Rust/GLSL interface, in one place. The constants are written once, in
//! `src/abi/constants.rs`: here they become Rust constants, and `build.rs` writes the same file
//! into `abi.glsl`, which the shaders include, so the two sides cannot drift apart. (The std430
//! records are mirrored by hand next to their GLSL, with size asserts.)

macro_rules! abi_constants {
    ($($(#[doc = $doc:literal])* $name:ident: $ty:ty = $value:expr;)*) => {
        $($(#[doc = $doc])* pub const $name: $ty = $value;)*
    };
}

include!("constants.rs");
