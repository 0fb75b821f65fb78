//! The Rust/GLSL interface, in one place. The constants are written once, in `constants.rs`, and
//! the records (storage buffers, uniform blocks, push constants) once, in `records.rs`: here they
//! become Rust constants and `#[repr(C)]` structs, with every field's offset and every size
//! asserted at compile time against the std430 rules, and `build.rs` writes the same two files
//! into `abi.glsl`, which the shaders include, so the two sides cannot drift apart.

macro_rules! abi_constants {
    ($($(#[doc = $doc:literal])* $name:ident: $ty:ty = $value:expr;)*) => {
        $($(#[doc = $doc])* pub const $name: $ty = $value;)*
    };
}

include!("constants.rs");

/// `x` rounded up to a multiple of `align` (a power of two).
pub const fn round_up(x: usize, align: usize) -> usize {
    (x + align - 1) & !(align - 1)
}

/// A record's GLSL field type as its Rust type.
macro_rules! abi_ty {
    (float) => {
        f32
    };
    (uint) => {
        u32
    };
    (int) => {
        i32
    };
    (vec2) => {
        [f32; 2]
    };
    (vec3) => {
        [f32; 3]
    };
    (vec4) => {
        [f32; 4]
    };
    (uvec4) => {
        [u32; 4]
    };
    (mat4) => {
        [[f32; 4]; 4]
    };
    ([$t:tt; $n:expr]) => {
        [abi_ty!($t); $n as usize]
    };
    ($record:ident) => {
        $record
    };
}

/// std430 base alignment of a GLSL field type (GLSL 4.60 §7.6.2.2, rules 1–4, 9).
macro_rules! abi_align {
    (float) => {
        4
    };
    (uint) => {
        4
    };
    (int) => {
        4
    };
    (vec2) => {
        8
    };
    (vec3) => {
        16
    };
    (vec4) => {
        16
    };
    (uvec4) => {
        16
    };
    (mat4) => {
        16
    };
    ([$t:tt; $n:expr]) => {
        abi_align!($t)
    };
    ($record:ident) => {
        $record::STD430_ALIGN
    };
}

/// std430 size of a GLSL field type: a vec3 is 12 bytes; an array is N strides, the stride being
/// the element's size rounded up to its alignment (so `vec3[N]` strides 16).
macro_rules! abi_size {
    (vec3) => {
        12
    };
    ([$t:tt; $n:expr]) => {
        $n as usize * round_up(abi_size!($t), abi_align!($t))
    };
    ($t:tt) => {
        core::mem::size_of::<abi_ty!($t)>()
    };
}

macro_rules! abi_is_std140 {
    (std140) => {
        true
    };
    (std430) => {
        false
    };
}

macro_rules! abi_records {
    ($($(#[doc = $doc:literal])* $layout:ident struct $name:ident {
        $($(#[doc = $fdoc:literal])* $field:ident: $ty:tt),* $(,)?
    })*) => {$(
        $(#[doc = $doc])*
        #[doc = concat!("\n\nGLSL: `struct ", stringify!($name), "` in the generated `abi.glsl` (", stringify!($layout), ").")]
        #[repr(C)]
        #[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
        pub struct $name {
            $($(#[doc = $fdoc])* pub $field: abi_ty!($ty),)*
        }

        impl $name {
            /// The record's std430 alignment: its most aligned member's.
            pub const STD430_ALIGN: usize = {
                let mut a = 4;
                $(if abi_align!($ty) > a {
                    a = abi_align!($ty);
                })*
                a
            };
        }

        impl Default for $name {
            fn default() -> Self {
                bytemuck::Zeroable::zeroed()
            }
        }

        // Each field where std430 puts it, the size std430 gives; a uniform (std140) record keeps
        // every member on 16 bytes, where std140 and std430 agree.
        const _: () = {
            let mut offset = 0usize;
            $(
                offset = round_up(offset, abi_align!($ty));
                assert!(
                    core::mem::offset_of!($name, $field) == offset,
                    concat!(stringify!($name), ".", stringify!($field), ": the Rust offset is not std430's")
                );
                assert!(
                    !abi_is_std140!($layout) || (offset % 16 == 0 && abi_size!($ty) % 16 == 0),
                    concat!(stringify!($name), ".", stringify!($field), ": a std140 record's member must be 16-byte aligned and sized")
                );
                offset += abi_size!($ty);
            )*
            assert!(
                core::mem::size_of::<$name>() == round_up(offset, $name::STD430_ALIGN),
                concat!(stringify!($name), ": the Rust size is not std430's")
            );
        };
    )*};
}

include!("records.rs");
