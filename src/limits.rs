//! Bounds on what ashlar reads and builds from user input, in one place: a scene, mesh or image
//! path may name `/dev/zero`, a texture may claim to be 100000 pixels wide, and an error bound may
//! ask for billions of triangles. Each limit is refused (or, for tessellation, met by a coarser
//! bound) with a message naming the file and the limit, before any GPU object exists.

use std::io::Read;
use std::path::Path;

use crate::error::UserError;

/// The largest scene (TOML) file read: a scene of 100 000 objects is about 5 MiB.
pub const MAX_SCENE_BYTES: u64 = 16 << 20;
/// The largest OBJ file read (tobj holds several times this in memory while parsing).
pub const MAX_MESH_BYTES: u64 = 256 << 20;
/// The largest MTL file read.
pub const MAX_MTL_BYTES: u64 = 16 << 20;
/// The largest pipeline cache read (a driver's cache of every pipeline ashlar makes is a few MiB).
pub const MAX_PIPELINE_CACHE_BYTES: u64 = 256 << 20;
/// The largest image file (texture, height map, environment) read, before decoding.
pub const MAX_IMAGE_BYTES: u64 = 256 << 20;
/// The decoded RGBA8 texels of all of a scene's images together (the GPU adds a third for mip
/// levels); also capped at half the device's largest device-local heap.
pub const MAX_TEXTURE_BYTES: u64 = 2 << 30;
/// Triangles the rasterizer may draw in one frame, counting every object's mesh (shared meshes
/// once per object that draws them). A finer `--max-error` than this allows is coarsened to fit.
pub const MAX_SCENE_TRIANGLES: u64 = 10_000_000;
/// The largest image a scene may ask for (`[render]` width and height): lavapipe's and most
/// GPUs' `maxImageDimension2D`. A device with a smaller limit refuses at render time
/// ([`crate::headless::check_size`]).
pub const MAX_IMAGE_SIZE: u32 = 16384;
/// Corners of one polygon object (its triangulation and simplicity test are quadratic).
pub const MAX_POLYGON_VERTICES: usize = 1024;

/// What a file is, for its size limit and the message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileKind {
    Scene,
    Mesh,
    Material,
    Image,
    PipelineCache,
}

impl FileKind {
    pub fn max_bytes(self) -> u64 {
        match self {
            FileKind::Scene => MAX_SCENE_BYTES,
            FileKind::Mesh => MAX_MESH_BYTES,
            FileKind::Material => MAX_MTL_BYTES,
            FileKind::Image => MAX_IMAGE_BYTES,
            FileKind::PipelineCache => MAX_PIPELINE_CACHE_BYTES,
        }
    }

    fn noun(self) -> &'static str {
        match self {
            FileKind::Scene => "scene",
            FileKind::Mesh => "mesh",
            FileKind::Material => "MTL",
            FileKind::Image => "image",
            FileKind::PipelineCache => "pipeline cache",
        }
    }
}

/// Bytes in binary units, for messages.
pub fn bytes(n: u64) -> String {
    match n {
        n if n >= 1 << 30 => format!("{:.1} GiB", n as f64 / (1u64 << 30) as f64),
        n if n >= 1 << 20 => format!("{:.1} MiB", n as f64 / (1u64 << 20) as f64),
        n if n >= 1 << 10 => format!("{:.1} KiB", n as f64 / 1024.0),
        n => format!("{n} bytes"),
    }
}

fn file_type_name(t: std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if t.is_dir() {
        "a directory"
    } else if t.is_char_device() {
        "a character device"
    } else if t.is_block_device() {
        "a block device"
    } else if t.is_fifo() {
        "a named pipe"
    } else if t.is_socket() {
        "a socket"
    } else {
        "not a regular file"
    }
}

/// Reads a regular file of at most `kind.max_bytes()`. What is not a regular file (a device, a
/// pipe, a directory) is refused before it is opened, since opening a pipe blocks and reading a
/// device may never end; the read itself stops past the limit too, for files whose size the
/// system does not report (/proc) or that grow while read.
pub fn read_file(path: &Path, kind: FileKind) -> Result<Vec<u8>, UserError> {
    let limit = kind.max_bytes();
    let meta =
        std::fs::metadata(path).map_err(|e| UserError::file(path, format!("cannot read {}: {e}", kind.noun())))?;
    if !meta.is_file() {
        return Err(UserError::file(
            path,
            format!("cannot read {}: {}, not a regular file", kind.noun(), file_type_name(meta.file_type())),
        ));
    }
    let too_big = |size: String| {
        UserError::file(
            path,
            format!("the {} file is {size}, more than the limit of {} ({limit} bytes)", kind.noun(), bytes(limit)),
        )
    };
    if meta.len() > limit {
        return Err(too_big(format!("{} ({} bytes)", bytes(meta.len()), meta.len())));
    }
    let file =
        std::fs::File::open(path).map_err(|e| UserError::file(path, format!("cannot read {}: {e}", kind.noun())))?;
    let mut data = Vec::with_capacity(meta.len() as usize);
    file.take(limit + 1)
        .read_to_end(&mut data)
        .map_err(|e| UserError::file(path, format!("cannot read {}: {e}", kind.noun())))?;
    if data.len() as u64 > limit {
        return Err(too_big(format!("over {limit} bytes when read (it grew, or its size was not known)")));
    }
    Ok(data)
}

/// What an image becomes, for the dimension limit that applies to it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageUse {
    /// A 2D texture (colour, height or normal map): `maxImageDimension2D`.
    Texture,
    /// A face of the environment cube map: `maxImageDimensionCube`.
    CubeFace,
    /// An equirectangular environment, resampled to cube faces on the CPU: memory only.
    Equirect,
}

/// The device's image limits and what is left of the scene's texture memory, charged as each
/// image's header is read (before it is decoded).
#[derive(Clone, Debug)]
pub struct TextureBudget {
    pub max_2d: u32,
    pub max_cube: u32,
    /// Bytes of decoded RGBA8 texels still allowed.
    pub left: u64,
    pub total: u64,
}

impl TextureBudget {
    pub fn new(max_2d: u32, max_cube: u32, bytes: u64) -> Self {
        Self { max_2d, max_cube, left: bytes, total: bytes }
    }

    /// Checks an image of `width`×`height` used as `usage` against the limits and takes its
    /// texels from the budget; `name` is the file, for the message.
    pub fn charge(&mut self, name: &str, width: u32, height: u32, usage: ImageUse) -> Result<(), UserError> {
        let (max, limit) = match usage {
            ImageUse::Texture => (self.max_2d, "maxImageDimension2D"),
            ImageUse::CubeFace => (self.max_cube, "maxImageDimensionCube"),
            ImageUse::Equirect => (u32::MAX, ""),
        };
        if width > max || height > max {
            return Err(UserError::Message(format!(
                "{name}: the image is {width}×{height}, larger than the device's {limit} of {max}"
            )));
        }
        let need = width as u64 * height as u64 * 4;
        if need > self.left {
            let used = self.total - self.left;
            return Err(UserError::Message(format!(
                "{name}: the image is {width}×{height} ({} decoded), more than the {} left of the scene's texture memory budget of {}{}",
                bytes(need),
                bytes(self.left),
                bytes(self.total),
                if used > 0 { format!(" ({} used by its other images)", bytes(used)) } else { String::new() }
            )));
        }
        self.left -= need;
        Ok(())
    }
}

/// What one scene load may use: texture memory and the rasterizer's triangles.
#[derive(Clone, Debug)]
pub struct Budget {
    pub textures: TextureBudget,
    /// Triangles drawn a frame ([`MAX_SCENE_TRIANGLES`]).
    pub triangles: u64,
}
