//! Where a scene's files come from: a directory (the scene file's own), or the binary itself
//! for the built-in scene, so that `ashlar render` needs no files at all.

use std::path::PathBuf;

use crate::error::UserError;
use crate::limits::FileKind;

#[derive(Clone, Debug)]
pub enum Source {
    Dir(PathBuf),
    Embedded,
}

/// The files of the built-in scene, by their path relative to `assets/scenes/`.
const EMBEDDED: &[(&str, &[u8])] = &[
    ("../meshes/knot.obj", include_bytes!("../assets/meshes/knot.obj")),
    ("../textures/checker.png", include_bytes!("../assets/textures/checker.png")),
    ("../textures/marble.png", include_bytes!("../assets/textures/marble.png")),
];

impl Source {
    /// How a path reads in messages.
    pub fn describe(&self, rel: &str) -> String {
        match self {
            Source::Dir(d) => d.join(rel).display().to_string(),
            Source::Embedded => format!("(built-in) assets/scenes/{rel}"),
        }
    }

    /// Whether the file is there (a regular file or not: [`Source::read`] says what is wrong).
    pub fn exists(&self, rel: &str) -> bool {
        match self {
            Source::Dir(d) => d.join(rel).exists(),
            Source::Embedded => EMBEDDED.iter().any(|(name, _)| *name == rel),
        }
    }

    /// The file's bytes; from a directory, only a regular file within `kind`'s size limit.
    pub fn read(&self, rel: &str, kind: FileKind) -> Result<Vec<u8>, UserError> {
        match self {
            Source::Dir(d) => crate::limits::read_file(&d.join(rel), kind),
            Source::Embedded => EMBEDDED
                .iter()
                .find(|(name, _)| *name == rel)
                .map(|(_, bytes)| bytes.to_vec())
                .ok_or_else(|| UserError::Message(format!("{}: not among the built-in assets", self.describe(rel)))),
        }
    }
}
