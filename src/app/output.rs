//! Files ashlar writes (images, benchmark reports): all or nothing. The bytes go to a temporary
//! file beside the target (a rename is atomic only within one file system), every write, the
//! flush and the sync are checked, and only then is it renamed into place; on any failure the
//! temporary file is removed and the target is left as it was. A target that exists and is not
//! a regular file (`/dev/stdout`, a pipe, `/dev/full`) cannot be replaced by a rename: it is
//! written in place, with every write checked all the same.

use std::fs::{File, OpenOptions};
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use crate::error::UserError;

/// Removes the temporary file unless disarmed: on every error path, and on a panic.
struct Temporary(Option<PathBuf>);

impl Drop for Temporary {
    fn drop(&mut self) {
        if let Some(p) = self.0.take() {
            let _ = std::fs::remove_file(p);
        }
    }
}

/// The longest file name (in bytes) the file systems ashlar writes to take: Linux's NAME_MAX.
const MAX_NAME_BYTES: usize = 255;

/// A name beside `target` that no other file has: `.NAME.ashlar-PID-N.tmp`, with NAME cut short
/// where the whole would be longer than a file name may be (a target's name of 244 to 255 bytes
/// is valid, and its temporary name must be too).
fn temporary_beside(target: &Path) -> Result<(File, PathBuf), std::io::Error> {
    use std::os::unix::ffi::{OsStrExt, OsStringExt};
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = target.file_name().map_or(&b"output"[..], |n| n.as_bytes());
    let mut attempt = 0;
    loop {
        let suffix = format!(".ashlar-{}-{attempt}.tmp", std::process::id());
        let keep = name.len().min(MAX_NAME_BYTES - 1 - suffix.len());
        let temporary = [b".", &name[..keep], suffix.as_bytes()].concat();
        let path = dir.join(std::ffi::OsString::from_vec(temporary));
        match OpenOptions::new().write(true).create_new(true).open(&path) {
            Ok(f) => return Ok((f, path)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && attempt < 100 => attempt += 1,
            Err(e) => return Err(e),
        }
    }
}

/// Writes `target` with `write`, which gets a buffered writer (seekable, as image encoders want).
/// A failure of any step is a [`UserError`] naming the file (a full disk, a read-only directory,
/// a missing directory are the user's to fix), and leaves no temporary file.
pub fn write_file<F>(target: &Path, write: F) -> Result<(), UserError>
where
    F: FnOnce(&mut BufWriter<File>) -> Result<(), String>,
{
    let fail = |what: &str, e: &dyn std::fmt::Display| UserError::file(target, format!("cannot {what}: {e}"));
    let existing = std::fs::metadata(target).ok();
    if existing.as_ref().is_some_and(|m| m.is_dir()) {
        return Err(UserError::file(target, "cannot write: it is a directory"));
    }
    if existing.as_ref().is_some_and(|m| !m.is_file()) {
        let file = OpenOptions::new().write(true).open(target).map_err(|e| fail("open for writing", &e))?;
        return finish(file, write).map_err(|e| fail("write", &e));
    }
    // Through a symbolic link, replace the file it points to, not the link.
    let target_file = if existing.is_some() {
        std::fs::canonicalize(target).unwrap_or_else(|_| target.to_path_buf())
    } else {
        target.to_path_buf()
    };
    let (file, path) = temporary_beside(&target_file).map_err(|e| fail("create a temporary file beside it", &e))?;
    let mut temporary = Temporary(Some(path.clone()));
    if let Some(m) = &existing {
        let _ = file.set_permissions(m.permissions());
    }
    finish(file, write).map_err(|e| fail("write", &e))?;
    std::fs::rename(&path, &target_file).map_err(|e| fail("move the written file into place", &e))?;
    temporary.0 = None;
    Ok(())
}

/// Runs `write`, flushes the buffer and syncs the file: the sync reports what a failed write-back
/// (a full disk, a lost network file system) would otherwise only tell `close`, whose error the
/// standard library ignores.
fn finish<F>(file: File, write: F) -> Result<(), String>
where
    F: FnOnce(&mut BufWriter<File>) -> Result<(), String>,
{
    let mut w = BufWriter::new(file);
    write(&mut w)?;
    let file = w.into_inner().map_err(|e| e.error().to_string())?;
    // Devices and pipes cannot be synced (EINVAL); their writes were checked already.
    if file.metadata().is_ok_and(|m| m.is_file()) {
        file.sync_all().map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// Writes PNG or JPEG by the file's extension (no extension: PNG), all or nothing
/// ([`write_file`]).
pub fn save_image(image: &image::RgbaImage, path: &std::path::Path) -> Result<(), UserError> {
    use image::buffer::ConvertBuffer;
    let ext = path.extension().map(|e| e.to_string_lossy().to_lowercase());
    let encoded = |e: image::ImageError| match e {
        image::ImageError::IoError(e) => e.to_string(),
        e => format!("encoding the image failed: {e}"),
    };
    match ext.as_deref() {
        None | Some("png") => write_file(path, |w| image.write_to(w, image::ImageFormat::Png).map_err(encoded)),
        // JPEG has no alpha channel.
        Some("jpg") | Some("jpeg") => {
            let rgb: image::RgbImage = image.convert();
            write_file(path, |w| rgb.write_to(w, image::ImageFormat::Jpeg).map_err(encoded))
        }
        Some(other) => Err(UserError::file(path, format!("cannot write .{other} images: use .png or .jpg"))),
    }
}
