//! Errors the user can act on (exit status 1), as opposed to internal failures (2).

use std::path::Path;

/// A problem with the user's input or system: a missing or malformed file, a device without a
/// feature. Its message is one line and names the file (and line) where there is one.
#[derive(Debug, thiserror::Error)]
pub enum UserError {
    #[error("{0}")]
    Message(String),
}

impl UserError {
    pub fn file(path: &Path, msg: impl std::fmt::Display) -> Self {
        UserError::Message(format!("{}: {msg}", path.display()))
    }
}

/// Whether `error` is the user's to act on: some error in its chain (it may carry context on
/// top) is a [`UserError`]. `ashlar` exits 1 for these and 2 for everything else (a Vulkan call
/// that failed, a bug), so that a failure of ours is not reported as the user's fault.
pub fn is_user_error(error: &anyhow::Error) -> bool {
    error.chain().any(|cause| cause.downcast_ref::<UserError>().is_some())
}

/// A render stopped by Ctrl-C after writing what it had: exit status 130 (128 + SIGINT, what a
/// shell reports for a process the signal ended).
#[derive(Debug, thiserror::Error)]
#[error("interrupted: {0}")]
pub struct Interrupted(pub String);

/// The exit status for an error: 130 an interrupt, 1 a user error, 2 an internal one.
pub fn exit_status(error: &anyhow::Error) -> u8 {
    if error.chain().any(|cause| cause.downcast_ref::<Interrupted>().is_some()) {
        130
    } else if is_user_error(error) {
        1
    } else {
        2
    }
}
